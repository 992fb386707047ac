//! The real `engine` binary on shipped models: check, equations, run, and the exit codes and
//! messages of bad input and numerical failure.

mod common;

use common::{engine, model_text, text, write_model};

#[test]
fn check_reports_the_dof_table() {
    let o = engine(&["check", "models/examples/quarter_car.yaml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("2 degrees of freedom"), "{out}");
    assert!(out.contains("sprung.z"), "{out}");
    let o = engine(&["check", "models/examples/vertical_car.yaml"]);
    assert!(text(&o.stdout).contains("6 degrees of freedom"));
}

#[test]
fn equations_prints_the_assembled_equations_and_jacobian_size() {
    let o = engine(&["equations", "models/examples/quarter_car.yaml"]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    assert!(out.contains("d²/dt² sprung.z ="), "{out}");
    assert!(out.contains("Jacobian: 4 x 4 with 10 non-zeros"), "{out}");
}

#[test]
fn equations_name_the_wheelset_contact_outputs() {
    let o = engine(&["equations", "models/examples/wheelset.yaml"]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    // the lateral equation is the contact's generalised lateral force over the mass
    let lateral = out
        .lines()
        .find(|l| l.contains("d²/dt² ws.y ="))
        .expect("lateral equation");
    assert!(lateral.contains("wheelset_contact.F_y(ws.y, "), "{lateral}");
    assert!(out.contains("wheelset_contact.M_yaw("), "{out}");
}

#[test]
fn run_writes_channels_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("qc");
    let o = engine(&[
        "run",
        "models/examples/quarter_car.yaml",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(o.stdout.is_empty(), "--quiet prints nothing");
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time [s],sprung.z [m],unsprung.z [m],sprung.z.acceleration [m/s^2],secondary.force.z [N]"
    );
    assert_eq!(
        csv.lines().count(),
        1 + 201,
        "1 s at 200 Hz, both ends included"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "model",
        "dof",
        "integrator",
        "rtol",
        "atol",
        "steps",
        "rejected_steps",
        "rhs_evaluations",
        "jacobian_evaluations",
        "wall_time_s",
        "simulated_time_s",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}: {summary}");
    }
    assert_eq!(summary["dof"], 2);
    assert_eq!(summary["simulated_time_s"], 1.0);
    // no temporary files are left behind
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn run_accepts_integrator_tolerances_and_parameter_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let o = engine(&[
        "run",
        "models/examples/vertical_car.yaml",
        "--out",
        dir.path().to_str().unwrap(),
        "--duration",
        "0.5",
        "--integrator",
        "bdf",
        "--rtol",
        "1e-5",
        "--atol",
        "1e-8",
        "--set",
        "c_secondary=10e3",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("6 degrees of freedom"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["rtol"], 1e-5);
    assert_eq!(summary["atol"], 1e-8);
    assert_eq!(summary["integrator"], "bdf");
}

#[test]
fn bad_model_exits_with_code_2_and_file_line_col() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.yaml");
    std::fs::write(&p, "name: bad\nbodies:\n  - name: a\n    mass: -1\n").unwrap();
    let o = engine(&["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("bad.yaml:4:11: mass of body 'a' must be positive"),
        "{err}"
    );
    let o = engine(&[
        "run",
        "models/examples/quarter_car.yaml",
        "--integrator",
        "euler",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = engine(&["check", "does/not/exist.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("does/not/exist.yaml"));
}

#[test]
fn numerical_failure_names_time_and_states_and_keeps_results() {
    // a negative stiffness makes the body run away exponentially until it overflows
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("unstable.yaml");
    std::fs::write(
        &p,
        "name: unstable\nbodies:\n  - {name: a, mass: 1, free: [z]}\nelements:\n  - {name: s, type: spring_damper, from: ground, to: a, stiffness: [0, 0, -1e4]}\nsimulation: {duration: 100, start: nominal}\ninitial: {a.z: 0.001}\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = engine(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(err.contains("integration ended at t ="), "{err}");
    assert!(err.contains("a.z"), "{err}");
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    assert!(
        csv.lines().count() > 2,
        "results before the failure are kept"
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("failed"), "{summary}");
}

/// A case built to derail. The single wheelset of Touati et al. 2018 (shipped model), centred,
/// is pushed sideways by a force ramped up to 20 kN over 1 s — far above what its own
/// 19.6 kN weight can hold. Against its flange it tips and its right wheel unloads: that
/// wheel's Y/Q = Y/N (0.7 at most while both wheels carry load) passes Nadal's limit (flange
/// angle of the profile, μ = 0.4) within a millisecond as N falls toward lift-off, near
/// t = 0.41 s. The run must stop there with a message naming the element, the wheel and the
/// limit, exit code 3, and keep the results up to the stop.
#[test]
fn derailment_event_stops_a_wheelset_pushed_onto_its_flange() {
    let (dir, p) = write_model("derail.yaml", &derailing_wheelset());
    let out = dir.path().join("out");
    let o = engine(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("contact: derailment quotient Y/Q of the right wheel above"),
        "{err}"
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"status\": \"failed: stopped at t =") && summary.contains("derailment"),
        "{summary}"
    );
    // the results up to the stop are kept, and the last sample is close to the limit
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| h.starts_with("contact.right.YQ"))
        .unwrap_or_else(|| panic!("no Y/Q channel in {header:?}"));
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(csv.lines().count() > 10, "results before the stop are kept");
    // kept up to the stop: the last sample lies within one output interval (2 ms) of it, still
    // below the limit the message quotes (the quotient rises from 0.42 to it within that
    // interval)
    let stop: f64 = err
        .split("integration ended at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no stop time in {err}"));
    assert!(
        last[0] > 0.05 && stop - last[0] <= 0.002 + 1e-9,
        "stopped at t = {stop}, last sample at t = {}",
        last[0]
    );
    let limit: f64 = err
        .split("right wheel above ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no limit in {err}"));
    assert!(last[col] < limit, "Y/Q {} at the last sample", last[col]);
}

/// The shipped single wheelset, centred, pushed sideways by a force ramp of 20 kN over 1 s: it climbs
/// onto its flange and a model event stops the run near t = 0.41 s.
fn derailing_wheelset() -> String {
    let shipped = model_text("models/examples/wheelset.yaml");
    let push = "\n  - {name: push, type: force_law, from: ground, to: ws, direction: y, \
                force: \"20000 * min(t / 1.0, 1)\"}\n\noutputs:";
    assert!(shipped.contains("\noutputs:") && shipped.contains("  ws.y: 0.005\n"));
    shipped
        .replacen("\noutputs:", push, 1)
        .replacen("  ws.y: 0.005\n", "  ws.y: 0\n", 1)
}

/// A model event stops every integrator alike — the same event, at the same
/// time to within a step (events are checked at the end of each accepted step, so a method
/// stops at most one of its steps after the crossing; the steps here are well below 1 ms).
#[test]
fn derailment_event_stops_every_integrator_at_the_same_place() {
    let (dir, p) = write_model("derail.yaml", &derailing_wheelset());
    let mut stops = Vec::new();
    for method in ["bdf", "esdirk34", "tr-bdf2", "dopri5", "rk4", "gen-alpha"] {
        let out = dir.path().join(method);
        let o = engine(&[
            "run",
            p.to_str().unwrap(),
            "--integrator",
            method,
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{method}: {err}");
        // the right wheel unloads as the wheelset climbs: its Y/Q = Y/N rises without bound
        // as N falls, and its lift-off follows within a fraction of a millisecond; a method
        // stepping across both sees the lift-off first (the explicit ones here), the others the
        // quotient, both of the same wheel at the same moment
        assert!(
            err.contains("contact: derailment quotient Y/Q of the right wheel above")
                || err.contains("contact: lift-off of the right wheel"),
            "{method}: {err}"
        );
        let t: f64 = err
            .split("integration ended at t = ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{method}: no stop time in {err}"));
        stops.push((method, t));
    }
    let first = stops.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    let last = stops.iter().map(|s| s.1).fold(0.0, f64::max);
    assert!(first > 0.25 && last - first < 1e-3, "{stops:?}");
}

#[test]
fn normal_damping_with_track_following_contact_is_a_clear_error() {
    // the shipped single wheelset (normal: track) with a damper on the approach: its loads come from the
    // vertical equilibrium, which that damper would break (it unloaded wheels before)
    let src = model_text("models/examples/wheelset.yaml");
    let line = src
        .lines()
        .position(|l| l.trim_start().starts_with("normal: track"))
        .expect("the shipped single wheelset has a track-following contact");
    let mut lines: Vec<&str> = src.lines().collect();
    lines.insert(line + 1, "    normal_damping: 3e4");
    let (_dir, p) = write_model("damped.yaml", &lines.join("\n"));
    let o = engine(&["check", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    let at = format!(
        "damped.yaml:{}:21: normal_damping acts on the elastic normal contact",
        line + 2
    );
    assert!(err.contains(&at), "{err}");
}

#[test]
fn elastic_contact_wheelset_without_suspension_finds_its_static_equilibrium() {
    // the Klingel wheelset with its vertical free on Hertzian contact: Newton used to start
    // at the touching height, where Hertz has no stiffness, and stopped at once
    let src = model_text("models/examples/klingel_wheelset.yaml");
    let elastic = src
        .replace("free: [y, roll, yaw]", "free: [y, z, roll, yaw]")
        .replace("    prescribed: {z: track}\n", "")
        .replace("normal: track ", "normal: elastic");
    assert_ne!(elastic, src);
    let (dir, p) = write_model("elastic.yaml", &elastic);
    let out = dir.path().join("out");
    let o = engine(&[
        "run",
        p.to_str().unwrap(),
        "--duration",
        "0.2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let said = text(&o.stdout) + &text(&o.stderr);
    assert!(said.contains("static equilibrium in"), "{said}");
}

/// The report of a run holds the modes table (the model linearised at its
/// static equilibrium on the ideal track), and `modes.csv` is written beside the results.
#[test]
fn run_report_has_the_linear_modes_of_the_corail() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("corail");
    let o = engine(&[
        "run",
        "models/corail.yaml",
        "--duration",
        "0.5",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Linear modes"), "{report}");
    assert!(report.contains("on the ideal tangent track"), "{report}");
    let csv = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    assert!(csv.starts_with("mode,natural_frequency [Hz]"), "{csv}");
    // 27 degrees of freedom: 54 states, one row per real mode or conjugate pair
    let rows = csv.lines().count() - 1;
    assert!((27..=54).contains(&rows), "{rows} modes");
    // the car body's lateral modes near 0.4 Hz are among them (engine stability: 0.41 Hz)
    assert!(
        csv.lines().skip(1).any(|l| l.contains("carbody.y")),
        "{csv}"
    );
    // `engine analyze` on the results rewrites the analysis and keeps the run's sections
    let o = engine(&["analyze", out.to_str().unwrap(), "--segment", "0.25"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let again = std::fs::read_to_string(out.join("report.md")).unwrap();
    for section in ["## Model", "## Run", "## Linear modes", "### PSD peaks"] {
        assert!(
            again.contains(section),
            "{section} missing after analyze:\n{again}"
        );
    }
    assert_ne!(
        again, report,
        "the analysis was redone with another segment length"
    );
}

#[test]
fn check_warns_of_longitudinal_creep_on_a_perfect_track_and_names_the_element() {
    // the shipped Corail rolls on its contacts: no static creep
    let o = engine(&["check", "models/corail.yaml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(!err.contains("longitudinal creep"), "{err}");
    // a spin from a radius the S1002/54E1 contact does not roll on: 1 − 0.44477/0.46 ≈ 3.3e-2
    let m = model_text("models/corail.yaml");
    assert!(m.contains("spin: rolling"));
    let (_dir, p) = write_model("corail.yaml", &m.replace("spin: rolling", "spin: V / 0.46"));
    let o = engine(&["check", p.to_str().unwrap()]);
    assert!(
        o.status.success(),
        "a warning is not an error: {}",
        text(&o.stderr)
    );
    let err = text(&o.stderr);
    for name in [
        "front.contact1",
        "front.contact2",
        "rear.contact1",
        "rear.contact2",
    ] {
        let line = err
            .lines()
            .find(|l| l.contains(&format!("wheel_rail '{name}'")))
            .unwrap_or_else(|| panic!("no warning for {name}: {err}"));
        assert!(
            line.contains("corail.yaml:") && line.contains(": warning: "),
            "{line}"
        );
        assert!(line.contains("creepage 3.31"), "{line}");
        assert!(line.contains("V / Ω = 0.46000 m"), "{line}");
    }
}
