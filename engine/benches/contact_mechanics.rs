//! Contact mechanics benchmarks: one Hertz + Kalker-linear-with-saturation evaluation with its
//! Jacobian (target: part of a ≤ 200 ns wheel–rail contact evaluation), and one FASTSIM
//! evaluation (target ≤ 10 µs at a typical discretisation); and the whole
//! wheel–rail element of a wheelset model as the engine evaluates it.

mod common;
#[path = "common/wheelset_contact.rs"]
mod wheelset_kernel;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::contact::creep_force::{
    ContactInput, ContactMechanics, CreepInput, CreepLaw, PolachParams,
};
use engine::contact::fastsim::FastsimGrid;
use engine::contact::hertz::{Material, hertz_ellipse};

/// A partly saturated tread contact (Corail wheel of the Hertz worked example,
/// `docs/sources.md` \[Johnson 1985\]).
fn input() -> ContactInput<f64> {
    ContactInput {
        normal_force: 51.5e3,
        a_curv: 1.124,
        b_curv: 1.667,
        xi_x: 8e-4,
        xi_y: -6e-4,
        phi: 0.3,
        mu: 0.35,
    }
}

fn creep_input() -> CreepInput<f64> {
    CreepInput {
        normal_force: 51.5e3,
        a: 5.65e-3,
        b: 4.34e-3,
        xi_x: 8e-4,
        xi_y: -6e-4,
        phi: 0.3,
        mu: 0.35,
    }
}

fn bench(c: &mut Criterion) {
    let mat = Material::steel();
    let inp = input();

    c.bench_function("hertz_f64", |b| {
        b.iter(|| hertz_ellipse(black_box(inp.normal_force), inp.a_curv, inp.b_curv, &mat));
    });

    for (name, law) in [
        ("shen_hedrick_elkins", CreepLaw::ShenHedrickElkins),
        ("johnson_vermeulen", CreepLaw::JohnsonVermeulen),
        ("polach", CreepLaw::Polach(PolachParams::default())),
    ] {
        let m = ContactMechanics::new(law, mat);
        c.bench_function(&format!("hertz+{name}_f64"), |b| {
            b.iter(|| m.contact(black_box(&inp)));
        });
        c.bench_function(&format!("hertz+{name}_with_jacobian"), |b| {
            b.iter(|| m.contact_with_jacobian(black_box(&inp)));
        });
    }

    for n in [10, 20, 40] {
        let m = ContactMechanics::new(CreepLaw::Fastsim(FastsimGrid::uniform(n, n)), mat);
        let ci = creep_input();
        c.bench_function(&format!("fastsim_{n}x{n}_f64"), |b| {
            b.iter(|| m.creep_forces(black_box(&ci)));
        });
        c.bench_function(&format!("hertz+fastsim_{n}x{n}_with_jacobian"), |b| {
            b.iter(|| m.contact_with_jacobian(black_box(&inp)));
        });
    }
}

/// The whole wheel–rail element as the engine evaluates it: the suspended S1002/54E1
/// wheelset (one `wheel_rail` element = two contacts: table lookups, Hertz, quasi-static loads,
/// Kalker with Shen–Hedrick–Elkins saturation, creepages, forces and their Jacobian, plus
/// four axlebox springs and gravity), right-hand side and Jacobian values at a displaced state.
fn bench_element(c: &mut Criterion) {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../models/examples/suspended_wheelset_s1002.yaml");
    let spec = engine::load::load_model(&p).expect("model loads");
    let m = engine::compile::compile(&spec).expect("model compiles");
    let eq = engine::simulate::static_equilibrium(&m).expect("equilibrium");
    let mut y = eq.state.clone();
    y[0] += 0.002; // 2 mm lateral: off the centre, on the tread
    let nd = m.ndof();
    y[nd] = 0.01; // lateral velocity: non-zero creepages
    let mut data = m.data();
    let mut f = vec![0.0; m.nstates()];
    let mut j = vec![0.0; m.jac_pattern.nnz()];
    c.bench_function("wheelset_element rhs", |b| {
        let mut t = common::new_time_each_call(0.1);
        b.iter(|| m.eval_rhs(&mut data, black_box(t()), black_box(&y), &mut f));
    });
    c.bench_function("wheelset_element jacobian", |b| {
        let mut t = common::new_time_each_call(0.1);
        b.iter(|| m.eval_jacobian(&mut data, black_box(t()), black_box(&y), &mut j));
    });
}

/// The contact of both wheels of a wheelset as the element evaluates it (`WheelsetContactFn`:
/// table lookups at the lateral displacement, Hertz's shape, the quasi-static normal loads,
/// creepages, Kalker linear with Shen–Hedrick–Elkins saturation, the forces on the wheelset)
/// — value only, with its whole Jacobian block (43 outputs × 11 inputs), and with the rows of
/// the generalised forces, which a model's Jacobian reads: the ≤ 200 ns target of "one
/// wheel–rail contact evaluation" is for half of it.
fn bench_contact_kernel(c: &mut Criterion) {
    use engine::contact::wheelset_contact::{input, output};
    use engine::expr::ExternalFn;
    let (f, x) = wheelset_kernel::kernel_and_state();
    let mut out = vec![0.0; output::COUNT];
    let mut jac = vec![0.0; output::COUNT * input::COUNT];
    c.bench_function("wheelset_contact two wheels, value", |b| {
        b.iter(|| f.eval(black_box(&x), &mut out, None));
    });
    c.bench_function("wheelset_contact two wheels, with jacobian", |b| {
        b.iter(|| f.eval(black_box(&x), &mut out, Some(&mut jac)));
    });
    // the rows a model's Jacobian reads: those of the generalised forces
    let rows: Vec<bool> = (0..output::COUNT).map(|k| k < output::WHEEL).collect();
    c.bench_function(
        "wheelset_contact two wheels, with the forces' jacobian",
        |b| {
            b.iter(|| f.eval_rows(black_box(&x), &mut out, &mut jac, &rows));
        },
    );
}

criterion_group!(benches, bench, bench_element, bench_contact_kernel);
criterion_main!(benches);
