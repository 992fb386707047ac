//! Wall time per simulated second of every integrator on the shipped vertical car: 10 s from
//! the start state of `engine run` at the model's output rate, with the tolerance mapping of
//! `engine compare` at tol = 1e-6 (rtol 1e-6, atol 1e-9; rk4 at its mapped fixed step).
//! Divide the reported time per iteration by 10 for the time per simulated second. The
//! observer does nothing, so only the integration is measured.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::compare::{DEFAULT_METHODS, rk4_stability_step, settings_for};
use solvers::{Control, Method};

fn bench_integrators(c: &mut Criterion) {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/examples/vertical_car.yaml");
    let spec = engine::load::load_model(&p).expect("model loads");
    let model = engine::compile::compile(&spec).expect("model compiles");
    let (y0, _) = engine::simulate::start_state(&model).expect("start state");
    let dt = 1.0 / model.settings.output_rate;
    let times: Vec<f64> = (0..=2000).map(|k| f64::from(k) * dt).collect();
    assert!(
        (times[2000] - 10.0).abs() < 1e-9,
        "10 s at the model's 200 Hz"
    );
    let h_stab = rk4_stability_step(&model, &y0, dt);
    let mut group = c.benchmark_group("vertical_car 10 s tol 1e-6");
    group.sample_size(20);
    for name in DEFAULT_METHODS {
        let method = Method::parse(name).expect("method name");
        let settings = settings_for(&model, method, 1e-6, h_stab);
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut ode = engine::ode::ModelOde::new(&model);
                solvers::integrate(
                    &mut ode,
                    method,
                    0.0,
                    black_box(&y0),
                    &times,
                    &settings,
                    &mut |_, _| Control::Continue,
                )
                .expect("run completes")
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_integrators);
criterion_main!(benches);
