//! Sizes taken from the input are checked before anything is allocated or looped over: each
//! value typed in the wrong unit is an input error (exit code 2) at its `file:line:col`,
//! naming the value and the limit, instead of an allocation failure, a panic or a hang.

use std::time::Instant;

use engine_tests::{compile_text, repo_path};

fn shipped(rel: &str) -> String {
    std::fs::read_to_string(repo_path(rel)).unwrap()
}

/// The error of a model text: an input error at `line` whose message holds every word.
fn assert_input_error(text: &str, line: usize, words: &[&str]) {
    let t0 = Instant::now();
    let Err(e) = compile_text(text) else {
        panic!("the model was accepted")
    };
    assert!(t0.elapsed().as_secs() < 10, "took {:?}", t0.elapsed());
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2, "{msg}");
    assert!(msg.starts_with(&format!("model.yaml:{line}:")), "{msg}");
    for w in words {
        assert!(msg.contains(w), "'{w}' missing in: {msg}");
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn a_huge_duration_or_output_rate_is_refused_with_the_limit() {
    let base = shipped("models/examples/wheelset.yaml");
    let m = base.replace("  duration: 3\n", "  duration: 1e9\n");
    assert_input_error(&m, line_of(&m, "duration: 1e9"), &["duration 1e9 s", "1e7"]);
    let m = base.replace("  output_rate: 500\n", "  output_rate: 2e12\n");
    assert_input_error(
        &m,
        line_of(&m, "output_rate: 2e12"),
        &["output_rate 2e12 Hz", "1e7"],
    );
    // not an integration failure: an input error before the run
    let m = base.replace("  output_rate: 500\n", "  output_rate: 1e308\n");
    assert_input_error(
        &m,
        line_of(&m, "output_rate: 1e308"),
        &["output_rate 1e308 Hz", "output rows", "1e7"],
    );
    // infinities are not durations
    let m = base.replace("  duration: 3\n", "  duration: 1e308 * 10\n");
    assert_input_error(&m, line_of(&m, "duration: 1e308"), &["inf"]);
    // the default rate (100 Hz) with a long duration
    let m = base
        .replace("  output_rate: 500\n", "")
        .replace("  duration: 3\n", "  duration: 2e5\n");
    assert_input_error(&m, line_of(&m, "duration: 2e5"), &["200000", "1e7"]);
}

#[test]
fn a_huge_synthetic_track_is_refused_with_the_limit() {
    let base = shipped("models/corail.yaml");
    let old = "  length: run_in + section + 4 * (a + c) + 20 + 1";
    assert!(base.contains(old));
    let m = base.replace(old, "  length: 1e9");
    assert_input_error(
        &m,
        line_of(&m, "length: 1e9"),
        &["length 1e9 m", "samples", "1e7"],
    );
    let m = base.replace("  dx: 0.25 ", "  dx: 1e-9 ");
    assert_input_error(&m, line_of(&m, old), &["dx 1e-9 m", "samples", "1e7"]);
}

#[test]
fn a_huge_lateral_contact_grid_is_refused_with_the_limit() {
    let base = shipped("models/examples/wheelset.yaml");
    let anchor = "    radius: r0\n";
    // a step in mm instead of m, and a step so small that the position count overflows
    for (extra, words) in [
        ("    y_step: 1e-9\n", &["positions", "1e5"][..]),
        ("    y_step: 1e-300\n", &["positions", "1e5"][..]),
        ("    y_max: 15\n", &["positions", "1e5"][..]),
    ] {
        let m = base.replace(anchor, &format!("{anchor}{extra}"));
        assert_input_error(&m, line_of(&m, "type: wheel_rail") - 1, words);
    }
}

#[test]
fn analytic_profiles_out_of_range_are_refused() {
    let base = shipped("models/examples/wheelset.yaml");
    let m = base.replace("wheel: S1002 ", "wheel: cone(1e9) ");
    assert_input_error(
        &m,
        line_of(&m, "type: wheel_rail") - 1,
        &["cone(1e9)", "below"],
    );
    let m = base.replace("rail: 54E1 ", "rail: knife_edge(300) ");
    assert_input_error(
        &m,
        line_of(&m, "type: wheel_rail") - 1,
        &["knife_edge(300)", "at most 1 m"],
    );
}

#[test]
fn a_profile_in_the_wrong_unit_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    // the shipped 54E1 head with its coordinates in µm instead of mm
    let text = shipped("models/profiles/rail_54E1_variantA_EN13674_head_uncanted.csv");
    let t = engine::textdata::Table::parse(std::path::Path::new("r.csv"), &text).unwrap();
    let header = t.header.clone().unwrap().join(",");
    let mut csv = format!("{header}\n");
    for r in &t.rows {
        let row: Vec<String> = r.iter().map(|v| format!("{}", v * 1000.0)).collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    let p = dir.path().join("rail_um.csv");
    std::fs::write(&p, csv).unwrap();
    let t0 = Instant::now();
    let e = engine::contact::profile_io::read_rail(
        &p,
        engine::contact::profile_io::ProfileFormat::Auto,
    )
    .and_then(|r| {
        r.place(
            (1.0_f64 / 20.0).atan(),
            engine::contact::profile::RailPlacement::Gauge {
                half_gauge: 0.7175,
                depth: 0.014,
            },
            &engine::contact::profile::FitOptions::rail(),
        )
    })
    .unwrap_err();
    assert!(t0.elapsed().as_secs() < 10);
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2, "{msg}");
    assert!(msg.contains("rail_um.csv:"), "{msg}");
    assert!(msg.contains("1000 mm") && msg.contains("unit"), "{msg}");
    // the line of the first point too far out (the file has a header on line 1... after its
    // comments): a line number, not just the file
    let loc = msg.split(": ").next().unwrap();
    assert!(loc.matches(':').count() >= 2, "{msg}");
}

#[test]
fn the_safety_evaluation_at_an_extreme_speed_ends_with_an_error() {
    use engine::analysis::{AnalysisConfig, AxleChannels, Channels, SafetyConfig, analyze};
    let n = 1000;
    let mut rows = Vec::new();
    for i in 0..n {
        let t = f64::from(i) / 100.0;
        rows.push(vec![t, 1e3 * t.sin(), 5e4, -1e3 * t.sin(), 5e4]);
    }
    let header = ["time [s]", "yl [N]", "ql [N]", "yr [N]", "qr [N]"];
    let table = engine::textdata::Table {
        path: "channels.csv".into(),
        header: Some(header.iter().map(|s| (*s).to_string()).collect()),
        rows,
        row_lines: (2..n as usize + 2).collect(),
        header_line: 1,
    };
    let ch = Channels::from_table(&table).unwrap();
    let cfg = |speed: f64| AnalysisConfig {
        channels: vec!["yl".into()],
        safety: Some(SafetyConfig {
            axles: vec![AxleChannels {
                name: "ws1".into(),
                y_left: "yl".into(),
                q_left: "ql".into(),
                y_right: "yr".into(),
                q_right: "qr".into(),
                q0: None,
                contact: None,
            }],
            distance_channel: None,
            speed: Some(speed),
            settings: engine::analysis::safety::SafetySettings::default(),
        }),
        ..AnalysisConfig::default()
    };
    // a plausible speed works
    analyze(&ch, &cfg(50.0)).unwrap();
    for speed in [1e6, 1e12, 1e300] {
        let t0 = Instant::now();
        let e = analyze(&ch, &cfg(speed)).unwrap_err();
        assert!(
            t0.elapsed().as_secs() < 10,
            "speed {speed}: {:?}",
            t0.elapsed()
        );
        let msg = e.to_string();
        assert_eq!(e.exit_code(), 2, "{msg}");
        assert!(msg.contains("windows") && msg.contains("1e7"), "{msg}");
    }
}
