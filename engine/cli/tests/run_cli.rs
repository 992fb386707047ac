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
