//! Cost of the linear stability analysis: one linearisation (static equilibrium + dense
//! Jacobian from the tapes) and eigen-analysis of the single wheelset of Touati et al. 2018
//! (`models/examples/wheelset.yaml`, 3 degrees of freedom), its compilation, and a full speed
//! sweep 50:10:300 km/h with the critical-speed bisection of
//! `models/examples/suspended_wheelset_conical.yaml` (one compilation per speed).

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::analysis::modes::ScanOptions;
use engine::stability::{linearise, modes_of, parse_speeds_kmh, speed_scan};

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../models/examples")
        .join(name)
}

fn bench(c: &mut Criterion) {
    let spec = engine::load::load_model(&model_path("wheelset.yaml")).unwrap();
    let model = engine::compile::compile(&spec).unwrap();
    c.bench_function("stability_wheelset_linearise_and_modes", |b| {
        b.iter(|| {
            let lin = linearise(&model).unwrap();
            std::hint::black_box(modes_of(&lin).unwrap())
        });
    });
    c.bench_function("stability_wheelset_compile", |b| {
        b.iter(|| std::hint::black_box(engine::compile::compile(&spec).unwrap()));
    });
    let sw = engine::load::load_model(&model_path("suspended_wheelset_conical.yaml")).unwrap();
    let speeds = parse_speeds_kmh("50:10:300").unwrap();
    let mut g = c.benchmark_group("stability_sweep");
    g.sample_size(10);
    g.bench_function("suspended_wheelset_50_10_300_kmh", |b| {
        b.iter(|| std::hint::black_box(speed_scan(&sw, &speeds, &ScanOptions::default()).unwrap()));
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
