//! The Cooperrider car with DYTSI's RSGEO contact table (`models/cooperrider.yaml`) through the
//! real CLI: it compiles with its 35 degrees of freedom (the wheelsets' spin perturbation free), runs briefly from its static
//! equilibrium with the wheel loads of the car's weight, and a broken table is reported at its
//! line and column with exit code 2.

mod common;

use common::{engine, repo, text};

/// DYTSI's Cooperrider masses (CooperriderOrthogonalModel.cpp) and g of the model [kg, m/s²].
const AXLE_LOAD: f64 = (44388.0 + 2.0 * 2918.9 + 4.0 * 1022.0) * 9.81 / 4.0;

#[test]
fn check_reports_the_degrees_of_freedom() {
    let o = engine(&["check", "models/cooperrider.yaml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("35 degrees of freedom"), "{out}");
}

#[test]
fn a_short_run_starts_from_the_weight_on_the_wheels() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let o = engine(&[
        "run",
        "models/cooperrider.yaml",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "0.02",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["dof"], 35);
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let col = |name: &str| {
        let j = header
            .iter()
            .position(|h| h.starts_with(name))
            .unwrap_or_else(|| panic!("no channel {name} in {header:?}"));
        first[j]
    };
    // the leading wheelset, 0.1 mm off centre, carries a quarter of the car: the vertical
    // components differ from N by 1 − cos γ ≈ 1e-4
    let sum = col("front.contact1.left.N ") + col("front.contact1.right.N ");
    assert!(
        (sum - AXLE_LOAD).abs() < 1e-3 * AXLE_LOAD,
        "{sum} N vs {AXLE_LOAD} N"
    );
    // the third wheelset starts 8 mm to the left: its left wheel runs near the flange root
    assert!(col("rear.contact1.left.gamma ") > 0.1);
}

#[test]
fn a_broken_table_is_reported_at_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let table =
        std::fs::read_to_string(repo().join("validation/data/dytsi/RSGEO_1o40.dat")).unwrap();
    // line 5 is the third row; its second field starts in column 19
    let mut lines: Vec<String> = table.lines().map(str::to_string).collect();
    lines[4].replace_range(18..19, "x");
    let bad = dir.path().join("bad.dat");
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let model = std::fs::read_to_string(repo().join("models/cooperrider.yaml"))
        .unwrap()
        .replace(
            "../validation/data/dytsi/RSGEO_1o40.dat",
            bad.to_str().unwrap(),
        );
    let m = dir.path().join("m.yaml");
    std::fs::write(&m, model).unwrap();
    let o = engine(&["check", m.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains(&format!("{}:5:19: '", bad.display())) && err.contains("is not a number"),
        "{err}"
    );
}
