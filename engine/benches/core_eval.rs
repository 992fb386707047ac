//! Evaluation cost of the assembled equations: right-hand side and Jacobian of the shipped
//! vertical car, and a whole 10 s BDF run of it.

mod common;

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};

fn model(rel: &str) -> engine::model::Model {
    model_with(rel, engine::mechanics::Kinematics::Exact)
}

fn model_with(rel: &str, kinematics: engine::mechanics::Kinematics) -> engine::model::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel);
    let mut spec = engine::load::load_model(&p).expect("model loads");
    spec.kinematics = kinematics;
    engine::compile::compile(&spec).expect("model compiles")
}

fn bench_eval(c: &mut Criterion) {
    let m = model("models/examples/vertical_car.yaml");
    let eq = engine::simulate::static_equilibrium(&m).unwrap();
    let mut y = eq.state.clone();
    y[0] += 0.01;
    let mut data = m.data();
    let mut f = vec![0.0; m.nstates()];
    let mut j = vec![0.0; m.jac_pattern.nnz()];
    c.bench_function("vertical_car rhs", |b| {
        let mut t = common::new_time_each_call(0.1);
        b.iter(|| m.eval_rhs(&mut data, black_box(t()), black_box(&y), &mut f));
    });
    c.bench_function("vertical_car jacobian", |b| {
        let mut t = common::new_time_each_call(0.1);
        b.iter(|| m.eval_jacobian(&mut data, black_box(t()), black_box(&y), &mut j));
    });
    c.bench_function("vertical_car compile", |b| {
        b.iter(|| model(black_box("models/examples/vertical_car.yaml")));
    });
    let times: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
    let settings = solvers::Settings {
        rtol: 1e-6,
        atol: 1e-9,
        ..solvers::Settings::default()
    };
    c.bench_function("vertical_car 10 s bdf", |b| {
        b.iter(|| {
            engine::simulate::sample(&m, &y, &times, solvers::Method::Bdf, &settings).unwrap()
        });
    });
}

/// The Corail (27 DOF, eight wheel–rail contacts on S1002/54E1, track irregularities): the
/// three evaluations an implicit step makes — right-hand side, Jacobian values and the event
/// functions checked after every accepted step — at a state off the equilibrium, each at a new
/// time (so the track inputs, which a run reuses between evaluations at one time, are
/// computed every time: the worst case). The right-hand side and Jacobian also with
/// first-order rotations (`Kinematics::Linear`), the cost of the exact rotations beside them.
fn bench_corail(c: &mut Criterion) {
    let linear = model_with("models/corail.yaml", engine::mechanics::Kinematics::Linear);
    let m = model("models/corail.yaml");
    let eq = engine::simulate::static_equilibrium(&m).unwrap();
    let mut y = eq.state.clone();
    let nd = m.ndof();
    for (i, v) in y.iter_mut().enumerate().skip(nd) {
        *v = 1e-3 * (i as f64).sin(); // small velocities: non-zero creepages
    }
    let mut data = m.data();
    let mut f = vec![0.0; m.nstates()];
    let mut j = vec![0.0; m.jac_pattern.nnz()];
    c.bench_function("corail rhs", |b| {
        let mut t = common::new_time_each_call(1.0);
        b.iter(|| m.eval_rhs(&mut data, black_box(t()), black_box(&y), &mut f));
    });
    c.bench_function("corail jacobian", |b| {
        let mut t = common::new_time_each_call(1.0);
        b.iter(|| m.eval_jacobian(&mut data, black_box(t()), black_box(&y), &mut j));
    });
    {
        let eq = engine::simulate::static_equilibrium(&linear).unwrap();
        let mut y = eq.state.clone();
        for (i, v) in y.iter_mut().enumerate().skip(nd) {
            *v = 1e-3 * (i as f64).sin();
        }
        let mut data = linear.data();
        let mut f = vec![0.0; linear.nstates()];
        let mut j = vec![0.0; linear.jac_pattern.nnz()];
        c.bench_function("corail rhs (first-order rotations)", |b| {
            let mut t = common::new_time_each_call(1.0);
            b.iter(|| linear.eval_rhs(&mut data, black_box(t()), black_box(&y), &mut f));
        });
        c.bench_function("corail jacobian (first-order rotations)", |b| {
            let mut t = common::new_time_each_call(1.0);
            b.iter(|| linear.eval_jacobian(&mut data, black_box(t()), black_box(&y), &mut j));
        });
    }
    c.bench_function("corail events", |b| {
        let mut t = common::new_time_each_call(1.0);
        b.iter(|| m.triggered_event(&mut data, black_box(t()), black_box(&y)));
    });
}

criterion_group!(benches, bench_eval, bench_corail);
criterion_main!(benches);
