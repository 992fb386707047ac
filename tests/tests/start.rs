//! A start that never depends on the track: the Corail and a train of two coupled Corails
//! start and run on synthetic tracks of any seed and length.
//!
//! With the default run-in every wheelset starts on the ideal track, so the start state is
//! the static equilibrium on the ideal track, exactly; the irregularities then fade in ahead
//! of the vehicle. Without a run-in (`run_in: 0`) the static equilibrium on the irregular
//! track is found by continuation from the ideal track.
//!
//! `cargo test` runs a sample of tracks through the start and a few seconds past the
//! run-in; `cargo test --release -p engine-tests --test start -- --ignored` runs every one of
//! 100 seeds × 4 lengths for both models over the whole track (800 runs, 10–20 min on 2 cores).

use std::path::{Path, PathBuf};

use engine::model::Model;
use engine::simulate::{self, RunOptions, start_state, static_equilibrium};

const CORAIL: &str = "models/corail.yaml";
const PAIR: &str = "models/examples/corail_pair.yaml";
/// Lengths [m] of the section run after the run-in: short, medium, long and the paper's.
const SECTIONS: [f64; 4] = [100.0, 300.0, 1000.0, 1750.0];

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(p)
}

fn model(file: &str, set: &[(&str, String)]) -> Model {
    let mut spec = engine::load::load_model(&repo(file)).unwrap();
    for (k, v) in set {
        spec.set_parameter(k, v).unwrap();
    }
    engine::compile::compile(&spec).unwrap()
}

fn track(seed: u32, section: f64) -> Vec<(&'static str, String)> {
    vec![
        ("track_seed", seed.to_string()),
        ("section", section.to_string()),
    ]
}

/// Start and run `model` for `duration` (its own when `None`); panics with the seed and
/// length on any failure.
fn start_and_run(m: &Model, what: &str, duration: Option<f64>) {
    let dir = tempfile::tempdir().unwrap();
    let (y0, eq) = start_state(m).unwrap_or_else(|e| panic!("{what}: no start: {e}"));
    assert!(eq.is_some(), "{what}: the start is the static equilibrium");
    let opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        duration,
        ..RunOptions::default()
    };
    let r = simulate::run_from(m, &opts, &y0, eq).unwrap_or_else(|e| panic!("{what}: {e}"));
    // the last output sample is at or before the end, within one output interval
    let want = duration.unwrap_or(m.settings.duration);
    assert!(
        want - r.simulated_time < 1.0 / m.settings.output_rate + 1e-9,
        "{what}: stopped at {} s of {want} s",
        r.simulated_time
    );
}

/// With the run-in the start is the equilibrium on the ideal track: the same state to
/// round-off, whatever the track.
#[test]
fn with_a_run_in_the_corail_starts_at_its_ideal_track_equilibrium_on_any_track() {
    let ideal = {
        let m = model(CORAIL, &track(1, 1750.0));
        static_equilibrium(&m.on_ideal_track().unwrap())
            .unwrap()
            .state
    };
    for seed in [1, 2, 3, 17, 99] {
        for section in SECTIONS {
            let m = model(CORAIL, &track(seed, section));
            let eq = static_equilibrium(&m).unwrap();
            let diff = eq
                .state
                .iter()
                .zip(&ideal)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                diff < 1e-9,
                "seed {seed}, {section} m: the start differs from the ideal track's equilibrium by {diff:e}"
            );
        }
    }
}

/// A sample of tracks through the start and 3 s past the run-in, both models.
#[test]
fn the_corail_and_a_train_of_two_start_and_run_past_the_run_in_on_a_sample_of_tracks() {
    for (file, seeds) in [(CORAIL, [1, 2, 3, 4]), (PAIR, [5, 6, 7, 8])] {
        for (seed, section) in seeds.into_iter().zip(SECTIONS) {
            let m = model(file, &track(seed, section));
            let run_in = m.analysis.as_ref().and_then(|a| a.run_in_s).unwrap();
            assert!(run_in > 1.0, "{file}: the analyses leave out the run-in");
            start_and_run(
                &m,
                &format!("{file}, seed {seed}, {section} m"),
                Some(run_in + 3.0),
            );
        }
    }
}

/// Without a run-in, the static equilibrium on the irregular track, by continuation where
/// Newton from the nominal position finds none.
#[test]
fn without_a_run_in_the_equilibrium_on_the_irregular_track_is_found() {
    for seed in 1..=12 {
        for section in [100.0, 1750.0] {
            let mut set = track(seed, section);
            set.push(("run_in", "0".to_string()));
            let m = model(CORAIL, &set);
            let eq = static_equilibrium(&m)
                .unwrap_or_else(|e| panic!("seed {seed}, {section} m, no run-in: {e}"));
            assert!(eq.residual < 1e-9, "seed {seed}: residual {}", eq.residual);
        }
    }
}

/// Where the continuation finds no equilibrium either (a wheelset whose contact jumps on its
/// profiles in the way; 3 of 400 tracks without a run-in, seed 50 over 100 m among them),
/// the error names the largest residuals and the way out.
#[test]
fn a_failed_equilibrium_names_its_largest_residuals_and_the_run_in() {
    let mut set = track(50, 100.0);
    set.push(("run_in", "0".to_string()));
    let m = model(CORAIL, &set);
    if let Err(e) = static_equilibrium(&m) {
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 3, "{msg}");
        for phrase in [
            "largest residuals in the equations of d/dt",
            "run_in",
            "continuation",
        ] {
            assert!(msg.contains(phrase), "'{phrase}' missing from: {msg}");
        }
    }
}

/// Every one of 100 seeds × 4 lengths, both models, the whole track.
#[test]
#[ignore = "10–20 min on 2 cores: run with --ignored"]
fn the_corail_and_a_train_of_two_start_and_complete_on_100_tracks_of_4_lengths() {
    let cases: Vec<(&str, u32, f64)> = [CORAIL, PAIR]
        .into_iter()
        .flat_map(|f| (1..=100).flat_map(move |s| SECTIONS.map(|l| (f, s, l))))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(2, std::num::NonZero::get);
    std::thread::scope(|sc| {
        for _ in 0..threads {
            sc.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(file, seed, section)) = cases.get(k) else {
                        break;
                    };
                    let m = model(file, &track(seed, section));
                    start_and_run(&m, &format!("{file}, seed {seed}, {section} m"), None);
                }
            });
        }
    });
    eprintln!("{} runs started and completed", cases.len());
}

/// How often the equilibrium on the irregular track (no run-in) is found by Newton from the
/// nominal position alone and with the continuation: figures for docs, no assertion beyond
/// a located, named failure.
#[test]
#[ignore = "statistics: run with --ignored --nocapture"]
fn equilibrium_without_run_in_statistics() {
    let (mut direct, mut continued, mut failed) = (0, 0, Vec::new());
    for seed in 1..=100 {
        for section in SECTIONS {
            let mut set = track(seed, section);
            set.push(("run_in", "0".to_string()));
            let m = model(CORAIL, &set);
            let zero = vec![0.0; m.nstates()];
            if simulate::equilibrium_with(&m, &zero, &[]).is_ok() {
                direct += 1;
            }
            match static_equilibrium(&m) {
                Ok(_) => continued += 1,
                Err(e) => failed.push(format!("seed {seed}, {section} m: {e}")),
            }
        }
    }
    eprintln!("Newton alone: {direct} of 400; with the continuation: {continued} of 400");
    for f in failed.iter().take(10) {
        eprintln!("{f}");
    }
}
