//! Contact geometry and conicity benchmarks: a full S1002/54E1 contact
//! table (301 positions, with roll) and a 65-amplitude conicity curve from a Δr table.
//!
//! Run: `cargo bench -p engine --bench contact_geometry`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::contact::conicity::{ConicityMethod, equivalent_conicity};
use engine::contact::geometry::{ContactGeometry, ContactSetup};
use engine::contact::table::{ContactTable, LateralGrid};

fn setup(roll: bool) -> ContactSetup {
    let mut s = ContactSetup::s1002_on_54e1_1in20();
    s.roll = roll;
    s
}

fn benches(c: &mut Criterion) {
    let grid = LateralGrid::new(-0.015, 0.015, 1e-4).unwrap();
    let g_roll = ContactGeometry::new(&setup(true)).unwrap();
    let g_flat = ContactGeometry::new(&setup(false)).unwrap();
    c.bench_function("contact table S1002/54E1 1:20, 301 positions, roll", |b| {
        b.iter(|| ContactTable::compute(black_box(&g_roll), black_box(&grid)).unwrap());
    });
    c.bench_function(
        "contact table S1002/54E1 1:20, 301 positions, no roll",
        |b| {
            b.iter(|| ContactTable::compute(black_box(&g_flat), black_box(&grid)).unwrap());
        },
    );
    c.bench_function("set-up: S1002 and 54E1 profiles, placement", |b| {
        b.iter(|| {
            let s = setup(true);
            ContactGeometry::new(black_box(&s)).unwrap()
        });
    });
    let table = ContactTable::compute(&g_roll, &grid).unwrap();
    let dr = table.delta_r_function().unwrap();
    let amps: Vec<f64> = (0..65).map(|k| 1e-3 + 1e-4 * f64::from(k)).collect();
    c.bench_function("conicity curve, 65 amplitudes 1.0-7.4 mm, harmonic", |b| {
        b.iter(|| {
            equivalent_conicity(black_box(&dr), black_box(&amps), ConicityMethod::Harmonic).unwrap()
        });
    });
    c.bench_function(
        "conicity curve, 65 amplitudes 1.0-7.4 mm, regression",
        |b| {
            b.iter(|| {
                equivalent_conicity(black_box(&dr), black_box(&amps), ConicityMethod::Regression)
                    .unwrap()
            });
        },
    );
}

criterion_group!(contact, benches);
criterion_main!(contact);
