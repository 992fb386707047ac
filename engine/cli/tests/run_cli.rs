//! `engine run` prints where its report is, last, and writes it there.

mod common;

use common::{engine, text};

#[test]
fn run_prints_the_report_path_last() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wheelset");
    let o = engine(&[
        "run",
        "models/examples/wheelset.yaml",
        "--duration",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    let last = said.lines().last().unwrap_or_default();
    let report = out.join("report.md");
    assert_eq!(last, format!("report: {}", report.display()), "{said}");
    assert!(report.is_file());
}

/// `--check-accuracy` reruns at a tenth of the tolerances and reports every analysis figure
/// of the run beside the rerun's: the freight wagon, whose friction and flange contacts make
/// some figures sensitive, with its report saying how its friction is linearised and where
/// Nadal's limit comes from.
#[test]
fn check_accuracy_compares_every_figure_with_a_tighter_rerun() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("wagon");
    let o = engine(&[
        "run",
        "models/freight_wagon.yaml",
        "--duration",
        "8",
        "--check-accuracy",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let said = text(&o.stdout);
    assert!(
        said.contains("tolerance check: the run (rtol 1e-6, atol 1e-7) against a rerun at rtol 1e-7, atol 1e-8"),
        "{said}"
    );
    let md = std::fs::read_to_string(out.join("accuracy.md")).unwrap();
    // 4 spectra × (peak, RMS) + 2 comfort points × 3 + 2 axles × 3
    let rows = md
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| figure"))
        .count();
    assert_eq!(rows, 20, "{md}");
    for figure in [
        "front.ws: (Y/Q) max",
        "floor front: N_MV",
        "floor_front_az: RMS",
    ] {
        assert!(md.contains(figure), "{figure} missing:\n{md}");
    }
    assert!(out.join("accuracy_check").join("channels.csv").is_file());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("12 elements with dry friction"), "{report}");
    assert!(
        report.contains("and μ = 0.36 (the contact element's)"),
        "{report}"
    );
}
