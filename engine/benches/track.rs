//! Track synthesis and filtering speed (target: 10 km at 0.25 m generated and
//! band-filtered in ≤ 50 ms), and the cost of one rail-input evaluation for the dynamics.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use engine::track::commands::filter_record;
use engine::track::spectra::GermanLevel;
use engine::track::{
    BandPass, BandSpec, Irregularity, RailIrregularities, RailOptions, Spectrum, SynthesisOptions,
    WavelengthBand, generate, synthesize,
};

fn ten_km(seed: u64) -> SynthesisOptions {
    SynthesisOptions {
        length: 10_000.0,
        dx: 0.25,
        band: Some(WavelengthBand {
            min: 1.0,
            max: 200.0,
        }),
        seed,
        start: 0.0,
    }
}

fn bench(c: &mut Criterion) {
    let spectrum = Spectrum::German(GermanLevel::Low);
    let band = BandSpec::parse("3:70").unwrap();
    let mut g = c.benchmark_group("track_10km_dx0.25");
    g.sample_size(20);
    g.bench_function("generate_record_4_channels", |b| {
        b.iter(|| generate(&spectrum, black_box(&ten_km(1))).unwrap());
    });
    g.bench_function("generate_and_band_filter_record_6_channels", |b| {
        b.iter(|| {
            let rec = generate(&spectrum, black_box(&ten_km(1))).unwrap();
            filter_record(&rec, band)
        });
    });
    let rec = generate(&spectrum, &ten_km(1)).unwrap();
    g.bench_function("band_filter_record_6_channels", |b| {
        b.iter(|| filter_record(black_box(&rec), band));
    });
    let irr = synthesize(&spectrum, &ten_km(2)).unwrap();
    let v = irr.get(Irregularity::Vertical).unwrap();
    let bp = BandPass::new(band.limits(false));
    g.bench_function("band_filter_one_channel", |b| {
        b.iter(|| bp.apply(black_box(v), 0.25));
    });
    g.bench_function("rails_from_record_splines", |b| {
        b.iter(|| RailIrregularities::from_record(black_box(&rec), &RailOptions::default()));
    });
    g.finish();

    let rails = RailIrregularities::from_record(&rec, &RailOptions::default()).unwrap();
    c.bench_function("rails_eval_at_time_4_wheelsets", |b| {
        let mut out = [engine::track::RailSample::default(); 4];
        let mut t = 0.0;
        b.iter(|| {
            t += 1e-3;
            if t > 200.0 {
                t = 0.0;
            }
            rails.eval_wheelsets(
                black_box(t),
                31.67,
                &[1000.0, 997.5, 981.5, 979.0],
                &mut out,
            );
            out[3].right.z.d2
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
