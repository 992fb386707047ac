//! The wheelset contact kernel of the `contact_mechanics` bench and of the instruction-count
//! example (`examples/wheelset_contact_loop.rs`), at its benchmark state.

use engine::contact::creep_force::{ContactMechanics, CreepLaw};
use engine::contact::element::TableColumns;
use engine::contact::geometry::{ContactGeometry, ContactSetup};
use engine::contact::hertz::Material;
use engine::contact::table::{ContactTable, LateralGrid};
use engine::contact::wheelset_contact::{WheelsetContactFn, input, output};
use engine::expr::ExternalFn;

/// The contact of an S1002 wheelset on 54E1 rails at 1:20, SHE creep, 114 km/h, and an input
/// on the tread: 2.3 mm off centre, moving (every creepage non-zero, partly saturated),
/// rolled by 10 µrad from the table's roll.
pub fn kernel_and_state() -> (WheelsetContactFn, [f64; input::COUNT]) {
    let setup = ContactSetup::s1002_on_54e1_1in20();
    let g = ContactGeometry::new(&setup).expect("geometry");
    let table = ContactTable::compute(&g, &LateralGrid::new(-0.01, 0.01, 0.0001).expect("grid"))
        .expect("table");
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
        // a wheelset whose vertical follows the track and that neither pitches nor moves
        // longitudinally (the Corail's): its height, vertical, longitudinal and pitch rates
        // are constant zeros in the graph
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
    (f, x)
}
