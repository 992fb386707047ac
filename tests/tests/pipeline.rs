//! `engine::pipeline`: `engine run` end to end as stages, with the model compiled once and
//! its linear modes taken from the same compiled model on the ideal track.

use engine::pipeline::{RunOptions, Stage, run_model};
use engine_tests::repo_path;

fn corail_run(out: &std::path::Path) -> engine::pipeline::RunOutcome {
    run_model(&RunOptions {
        model: repo_path("models/corail.yaml"),
        duration: Some(0.3),
        out_dir: Some(out.to_path_buf()),
        ..RunOptions::default()
    })
    .unwrap_or_else(|f| panic!("{}", f.error.render()))
}

#[test]
fn run_compiles_the_model_once_through_every_stage() {
    let dir = tempfile::tempdir().unwrap();
    let o = corail_run(dir.path());
    // counted in `compile::compile` itself, so any further compilation on the way (of the
    // model without its track, for the modes) would show here
    assert_eq!(o.compilations, 1, "{:?}", o.stages);
    let stages: Vec<Stage> = o.stages.iter().map(|s| s.stage).collect();
    assert_eq!(
        stages,
        [
            Stage::Load,
            Stage::Compile,
            Stage::Equilibrium,
            Stage::Integrate,
            Stage::Analyse,
            Stage::LinearModes,
            Stage::Report
        ]
    );
    assert!(o.stages.iter().all(|s| s.wall_time_s >= 0.0));
    let report =
        std::fs::read_to_string(o.report_path().expect("the Corail has an analysis")).unwrap();
    assert!(report.contains("## Linear modes"), "{report}");
    assert!(report.contains("on the ideal tangent track"), "{report}");
    assert_eq!(o.modes_path, Some(dir.path().join("modes.csv")));
    assert!(o.run.channels_path.is_file() && o.run.summary_path.is_file());
}

#[test]
fn the_compile_counter_counts_every_compilation_on_its_thread() {
    let before = engine::compile::compilations_on_this_thread();
    let spec =
        engine::pipeline::load_spec(&repo_path("models/examples/wheelset.yaml"), &[]).unwrap();
    engine::compile::compile(&spec).unwrap();
    engine::compile::compile(&spec).unwrap();
    assert_eq!(engine::compile::compilations_on_this_thread() - before, 2);
}

/// The copy of a compiled model with zero rails linearises as the model compiled without its
/// `track:` section does.
#[test]
fn the_ideal_track_copy_linearises_like_the_model_compiled_without_its_track() {
    let spec = engine::pipeline::load_spec(&repo_path("models/corail.yaml"), &[]).unwrap();
    let model = engine::compile::compile(&spec).unwrap();
    assert!(model.has_track());
    let lm = engine::stability::linear_modes(&model).unwrap();
    assert!(lm.without_track);

    let mut without = spec.clone();
    without.track = None;
    let perfect = engine::compile::compile(&without).unwrap();
    assert!(!perfect.has_track() && perfect.on_ideal_track().is_none());
    let lin = engine::stability::linearise(&perfect).unwrap();

    assert_eq!(lm.lin.iterations, lin.iterations);
    let scale = lin.state.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in lm.lin.state.iter().zip(&lin.state) {
        assert!((a - b).abs() <= 1e-12 * scale.max(1e-3), "{a} vs {b}");
    }
    let (n, m) = (lin.a.nrows(), lin.a.ncols());
    assert_eq!((lm.lin.a.nrows(), lm.lin.a.ncols()), (n, m));
    let mut max = 0.0f64;
    let mut diff = 0.0f64;
    for i in 0..n {
        for j in 0..m {
            max = max.max(lin.a[(i, j)].abs());
            diff = diff.max((lm.lin.a[(i, j)] - lin.a[(i, j)]).abs());
        }
    }
    assert!(
        diff <= 1e-9 * max,
        "state matrices differ by {diff} (largest entry {max})"
    );
    // and the model on its track without a run-in is another one: the rails are not zero
    // under the wheels (with the run-in they are, at the start)
    let no_run_in =
        engine::pipeline::load_spec(&repo_path("models/corail.yaml"), &["run_in=0".to_string()])
            .unwrap();
    let on_track =
        engine::stability::linearise(&engine::compile::compile(&no_run_in).unwrap()).unwrap();
    assert_ne!(on_track.state, lm.lin.state);
}
