//! The `engine contact` and `engine conicity` commands on the shipped profiles and reference
//! tables, and their errors for bad input (exit code 2, `file:line:col: message`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo(rel: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../")).join(rel)
}

/// A fresh output directory for one test.
fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("engine-contact-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn engine(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_engine"))
        .args(args)
        .output()
        .expect("run engine")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn contact_s1002_on_54e1_writes_the_table_and_plots() {
    let out = out_dir("contact");
    let o = engine(&[
        "contact",
        "--wheel",
        "S1002",
        "--rail",
        "54E1",
        "--inclination",
        "1:20",
        "--gauge",
        "1435",
        "--flange-back",
        "1360",
        "--radius",
        "0.445",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let stdout = text(&o.stdout);
    assert!(stdout.contains("301 positions"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("contact_table.csv")).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    for col in [
        "y_mm",
        "delta_r_mm",
        "roll_rad",
        "gamma_left_rad",
        "gamma_right_rad",
        "contact_wheel_left_mm",
        "contact_wheel_right_mm",
        "contact_rail_left_mm",
        "contact_rail_right_mm",
    ] {
        assert!(header.split(',').any(|h| h == col), "missing {col}");
    }
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 302);
    for f in [
        "delta_r.svg",
        "contact_angles.svg",
        "contact_points_left.svg",
    ] {
        let s = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            s.starts_with("<svg") && s.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn contact_on_shipped_simpack_and_miniprof_files() {
    let out = out_dir("simpack");
    let wheel = repo("models/profiles/MBench_S1002_v3.prw");
    for rail in [
        "models/profiles/MBench_UIC60_v3.prr",
        "models/profiles/MBench_UIC60_v3.ban",
    ] {
        let o = engine(&[
            "contact",
            "--wheel",
            wheel.to_str().unwrap(),
            "--rail",
            repo(rail).to_str().unwrap(),
            "--inclination",
            "none",
            "--radius",
            "0.46",
            "--y-range",
            "-10:0.5:10",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{rail}: {}", text(&o.stderr));
        assert!(text(&o.stdout).contains("41 positions"));
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn conicity_from_an_en15302_delta_r_table() {
    let out = out_dir("conicity");
    let dr = repo("validation/data/en15302/E1_delta_r.csv");
    let o = engine(&[
        "conicity",
        "--delta-r",
        dr.to_str().unwrap(),
        "--delta-r-convention",
        "en15302",
        "--amplitudes",
        "1:0.5:6",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("conicity.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 11);
    // EN 15302 Annex E, E1 at 3 mm: 0.188
    let at3 = rows.iter().find(|r| (r[0] - 3.0).abs() < 1e-9).unwrap()[1];
    assert!((at3 - 0.188).abs() < 0.002, "{at3}");
    assert!(out.join("conicity.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn conicity_from_profiles_uses_the_contact_search() {
    let out = out_dir("conicity-profiles");
    let o = engine(&[
        "conicity",
        "--wheel",
        "S1002",
        "--rail",
        "54E1",
        "--inclination",
        "1:40",
        "--amplitudes",
        "3",
        "--no-roll",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // S1002 on 54E1 at 1:40 without roll: ≈ 0.195 at 3 mm (an independent no-roll computation,
    // 0.295 / 0.235 / 0.195 / 0.178 at 1–4 mm; docs/sources.md [EN 15302])
    let csv = std::fs::read_to_string(out.join("conicity.csv")).unwrap();
    let v: f64 = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((v - 0.195).abs() < 0.02, "{v}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn too_short_delta_r_table_is_an_input_error() {
    let out = out_dir("short");
    let dr = repo("validation/data/en15302/E1_delta_r.csv");
    let o = engine(&[
        "conicity",
        "--delta-r",
        dr.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("E1_delta_r.csv: the Δr table covers y = -6.80 … 6.80 mm, too short"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_profile_files_name_the_line() {
    let out = out_dir("bad");
    let full = std::fs::read_to_string(repo("models/profiles/MBench_UIC60_v3.prr")).unwrap();
    let bad = out.join("bad.prr");
    std::fs::write(&bad, full.replacen("3.8510726E+01", "3.85l0726E+01", 1)).unwrap();
    let o = engine(&[
        "contact",
        "--rail",
        bad.to_str().unwrap(),
        "--inclination",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("bad.prr:43:") && e.contains("'3.85l0726E+01' is not a number"),
        "{e}"
    );
    // a truncated file
    let cut: String = full.lines().take(120).collect::<Vec<_>>().join("\n");
    let f = out.join("cut.prr");
    std::fs::write(&f, cut).unwrap();
    let o = engine(&[
        "contact",
        "--rail",
        f.to_str().unwrap(),
        "--inclination",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("truncated"), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn profiles_that_never_touch_and_bad_arguments() {
    let out = out_dir("apart");
    let o = engine(&["contact", "--gauge", "1900", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("never touch"),
        "{}",
        text(&o.stderr)
    );
    let o = engine(&[
        "contact",
        "--inclination",
        "steep",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--inclination"),
        "{}",
        text(&o.stderr)
    );
    let o = engine(&["contact", "--radius", "445", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("metres"), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&out);
}

/// Lengths take an explicit unit; a bare number keeps the flag's documented unit (m for the
/// radii, mm for the other lengths), so `--radius 445mm` and `--radius 0.445` are one set-up.
#[test]
fn lengths_with_units_give_the_same_table_as_bare_numbers() {
    let table = |name: &str, extra: &[&str]| {
        let out = out_dir(name);
        let mut args = vec!["contact", "--no-plots", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = engine(&args);
        assert!(o.status.success(), "{extra:?}: {}", text(&o.stderr));
        let csv = std::fs::read_to_string(out.join("contact_table.csv")).unwrap();
        let _ = std::fs::remove_dir_all(&out);
        csv
    };
    let bare = table("units-bare", &["--radius", "0.445"]);
    assert_eq!(table("units-mm", &["--radius", "445mm"]), bare);
    assert_eq!(
        table(
            "units-words",
            &[
                "--radius",
                "0.445",
                "m",
                "--gauge",
                "1.435m",
                "--flange-back",
                "1360 mm",
                "--gauge-depth",
                "14",
                "--y-range",
                "-0.015:0.0001:0.015m",
            ]
        ),
        bare
    );
    assert_ne!(table("units-other", &["--radius", "460mm"]), bare);
}

/// A length with a unit the command does not know is an input error (exit code 2) that lists
/// the accepted units and the unit of a bare number.
#[test]
fn unknown_length_unit_lists_the_accepted_units() {
    let out = out_dir("bad-unit");
    for args in [
        ["--gauge", "1435", "furlongs"],
        ["--gauge", "1435furlongs", "--no-roll"],
    ] {
        let mut all = vec!["contact", "--no-plots", "--out", out.to_str().unwrap()];
        all.extend_from_slice(&args);
        let o = engine(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = text(&o.stderr);
        assert!(err.contains("--gauge") && err.contains("furlongs"), "{err}");
        assert!(err.contains("mm, cm, m or um"), "{err}");
        assert!(err.contains("bare number is in mm"), "{err}");
    }
    let o = engine(&[
        "conicity",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--amplitudes",
        "1:0.5:3yd",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("mm, cm, m or um"),
        "{}",
        text(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// Every length and angle flag of `engine contact` and `engine conicity` says in its help
/// which unit a bare number takes.
#[test]
fn help_states_the_unit_of_every_quantity() {
    for cmd in ["contact", "conicity"] {
        let o = engine(&[cmd, "--help"]);
        assert!(o.status.success());
        let help = text(&o.stdout);
        for flag in [
            "--gauge ",
            "--gauge-depth",
            "--flange-back",
            "--radius ",
            "--radius-left",
            "--radius-right",
            "--smoothing",
            "--y-range",
        ] {
            let at = help
                .find(flag)
                .unwrap_or_else(|| panic!("{cmd}: no {flag}"));
            let next = help[at + 2..]
                .find("\n      --")
                .map_or(help.len(), |i| at + 2 + i);
            let text = &help[at..next];
            assert!(
                text.contains("in mm") || text.contains("is in m"),
                "{cmd} {flag}: {text}"
            );
        }
        assert!(help.contains("is in mrad"), "{cmd}: --yaw");
    }
}

/// A rail or wheel name that is neither built in nor a file lists the built-in profiles.
#[test]
fn an_unknown_profile_name_lists_the_built_in_ones() {
    let out = out_dir("unknown_profile");
    let o = engine(&["contact", "--rail", "UIC60", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("'UIC60' is neither a built-in rail profile nor a file")
            && e.contains("built-in rail profiles: 54E1, 60E1, knife_edge(ρ)"),
        "{e}"
    );
    let o = engine(&[
        "contact",
        "--wheel",
        "S1003",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("built-in wheel profiles: S1002, cone(λ)"),
        "{}",
        text(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The engine's own contact table (whose secondary-contact columns hold NaN where there is no
/// secondary contact) is a valid Δr table for `engine conicity --delta-r`.
#[test]
fn conicity_reads_the_contact_table_that_engine_contact_writes() {
    let out = out_dir("own_table");
    let o = engine(&["contact", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let table = out.join("contact_table.csv");
    assert!(std::fs::read_to_string(&table).unwrap().contains("NaN"));
    let conicity = out.join("conicity");
    let o = engine(&[
        "conicity",
        "--delta-r",
        table.to_str().unwrap(),
        "--amplitudes",
        "1:1:6",
        "--out",
        conicity.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(conicity.join("conicity.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
