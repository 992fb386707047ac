//! Post-processing cost on the Corail-sized case: 55 s at 200 Hz (the 1750 m of Touati et al.
//! 2018 at 114 km/h), 27 channels; and the modes of a 54-state matrix (27 degrees of freedom).

use std::f64::consts::PI;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::analysis::comfort::{WbVariant, mean_comfort, sperling_wz};
use engine::analysis::modes::{compute_modes, second_order_state_matrix};
use engine::analysis::psd::{WelchConfig, find_peaks, welch};
use engine::analysis::signal::{Band, butterworth};

fn signal(n: usize, fs: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (2.0 * PI * 4.38 * t).sin()
                + 0.5 * (2.0 * PI * 1.1 * t).sin()
                + 0.1 * (2.0 * PI * 17.0 * t).sin()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let fs = 200.0;
    let x = signal(55 * 200 + 1, fs);
    let lp = butterworth(4, Band::LowPass(10.0), fs).unwrap();
    let cfg = WelchConfig::default();
    c.bench_function("lowpass_filtfilt_55s_200Hz", |b| {
        b.iter(|| lp.filtfilt(&x));
    });
    c.bench_function("welch_55s_200Hz", |b| {
        b.iter(|| welch(&x, fs, &cfg).unwrap());
    });
    c.bench_function("psd_with_lowpass_and_peaks_27_channels", |b| {
        b.iter(|| {
            for _ in 0..27 {
                let p = welch(&lp.filtfilt(&x), fs, &cfg).unwrap();
                std::hint::black_box(find_peaks(&p, 0.5, 10.0, 3, 0.3));
            }
        });
    });
    c.bench_function("comfort_point_nmv_and_sperling", |b| {
        b.iter(|| {
            let m = mean_comfort(None, Some(&x), Some(&x), fs, WbVariant::En12299Codes).unwrap();
            let s =
                sperling_wz(&x, fs, engine::analysis::comfort::Direction::Lateral, &cfg).unwrap();
            std::hint::black_box((m, s))
        });
    });
    // a 27-DOF chain of masses, springs and dampers: 54 states
    let n = 27;
    let m = faer::Mat::from_fn(n, n, |i, j| {
        if i == j {
            1000.0 + 10.0 * i as f64
        } else {
            0.0
        }
    });
    let k = faer::Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
        0 => 2.0e6,
        1 => -1.0e6,
        _ => 0.0,
    });
    let cm = faer::Mat::from_fn(n, n, |i, j| 1e-3 * k[(i, j)]);
    let a = second_order_state_matrix(m.as_ref(), cm.as_ref(), k.as_ref()).unwrap();
    let names: Vec<String> = (0..n).map(|i| format!("q{i}")).collect();
    c.bench_function("modes_54_states", |b| {
        b.iter(|| compute_modes(a.as_ref(), &names).unwrap());
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
