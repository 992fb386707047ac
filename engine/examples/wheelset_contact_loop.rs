//! The wheelset contact kernel of the `contact_mechanics` bench in a loop, for instruction
//! counts, which unlike times do not depend on what else the machine is doing:
//!
//! ```text
//! cargo build --release -p engine --example wheelset_contact_loop
//! valgrind --tool=callgrind target/release/examples/wheelset_contact_loop MODE 20000
//! ```
//!
//! MODE: `value`, `jac` (every row of partials), `rows` (the generalised forces' rows, as a
//! model's Jacobian reads them), or `none` (the set-up alone, to subtract).
use std::hint::black_box;

use engine::contact::creep_force::{ContactMechanics, CreepLaw};
use engine::contact::element::TableColumns;
use engine::contact::geometry::{ContactGeometry, ContactSetup};
use engine::contact::hertz::Material;
use engine::contact::table::{ContactTable, LateralGrid};
use engine::contact::wheelset_contact::{WheelsetContactFn, input, output};
use engine::expr::ExternalFn;

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let n: usize = std::env::args()
        .nth(2)
        .map_or(100_000, |s| s.parse().unwrap());
    let setup = ContactSetup::s1002_on_54e1_1in20();
    let g = ContactGeometry::new(&setup).unwrap();
    let table = ContactTable::compute(&g, &LateralGrid::new(-0.01, 0.01, 0.0001).unwrap()).unwrap();
    let material = Material::steel();
    let f = WheelsetContactFn {
        columns: TableColumns::new(&table),
        mechanics: std::sync::Arc::new(ContactMechanics::new(
            CreepLaw::ShenHedrickElkins,
            material,
        )),
        material,
        friction: 0.4,
        creep_scale: 1.0,
        elastic: false,
        creep_forces: true,
        normal_damping: 0.0,
        speed: 31.7,
        spin: 31.7 / 0.445,
        varying: std::array::from_fn(|i| {
            ![input::Z, input::Z_DOT, input::X_DOT, input::PITCH_DOT].contains(&i)
        }),
    };
    let mut x = [0.0; input::COUNT];
    x[input::Y] = 2.3e-3;
    x[input::Y_DOT] = 0.05;
    x[input::ROLL_DOT] = 0.02;
    x[input::YAW] = 1.5e-3;
    x[input::YAW_DOT] = 0.03;
    x[input::LOAD] = 110e3;
    let mut out = vec![0.0; output::COUNT];
    f.eval(&x, &mut out, None);
    x[input::ROLL] = out[output::ROLL_TABLE] + 1e-5;
    let mut jac = vec![0.0; output::COUNT * input::COUNT];
    let rows: Vec<bool> = (0..output::COUNT).map(|k| k < output::WHEEL).collect();
    let mut s = 0.0;
    for _ in 0..n {
        match mode.as_str() {
            "value" => f.eval(black_box(&x), &mut out, None),
            "jac" => f.eval(black_box(&x), &mut out, Some(&mut jac)),
            "rows" => f.eval_rows(black_box(&x), &mut out, &mut jac, &rows),
            _ => {}
        }
        s += out[1] + jac[7];
    }
    println!("{s}");
}
