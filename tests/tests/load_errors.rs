//! The bad-input catalogue: every kind of bad input file, in every format the engine reads,
//! ends with `file:line:col: message` pointing at the key or value to fix, exit code 2, and
//! never a panic. One table per format: what is wrong, the files written into a fresh
//! directory (the first is the one read), where the error must point (the file alone for a
//! problem of the whole file) and words of the message. The last test renders every
//! diagnostic as on a terminal, also with multi-byte text and a byte-order mark around the
//! error.

// Test inputs are built with `format!` for readability; the names compared are the
// catalogue's own lower-case file names.
#![allow(
    clippy::format_push_string,
    clippy::format_collect,
    clippy::case_sensitive_file_extension_comparisons
)]

use std::panic::AssertUnwindSafe;
use std::path::Path;

use engine::diag::{Error, Location};

// ---------------------------------------------------------------------------------------------
// The harness

/// One bad input.
#[derive(Clone)]
struct Case {
    what: &'static str,
    /// File names and contents; the first file is the one given to the reader.
    files: Vec<(&'static str, Vec<u8>)>,
    /// `name:line:col`, or `name` for a problem of the whole file.
    at: String,
    /// Words the message must hold.
    phrase: &'static str,
}

fn case(
    what: &'static str,
    name: &'static str,
    text: impl Into<Vec<u8>>,
    at: &str,
    phrase: &'static str,
) -> Case {
    Case {
        what,
        files: vec![(name, text.into())],
        at: at.to_string(),
        phrase,
    }
}

impl Case {
    /// A further file written beside the first.
    fn with(mut self, name: &'static str, text: impl Into<Vec<u8>>) -> Self {
        self.files.push((name, text.into()));
        self
    }
}

type Reader = fn(&Path) -> Result<(), Error>;

/// Write the case's files into a fresh directory and read the first; the error, or what went
/// wrong instead.
fn error_of(c: &Case, read: Reader) -> Result<(tempfile::TempDir, Error), String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    for (name, text) in &c.files {
        std::fs::write(dir.path().join(name), text).map_err(|e| e.to_string())?;
    }
    let path = dir.path().join(c.files[0].0);
    match std::panic::catch_unwind(AssertUnwindSafe(|| read(&path))) {
        Err(_) => Err("the reader panicked".into()),
        Ok(Ok(())) => Err("the input was accepted".into()),
        Ok(Err(e)) => Ok((dir, e)),
    }
}

/// `dir/name:line:col`, the location prefix the message must begin with.
fn expected_prefix(dir: &Path, at: &str) -> String {
    let (name, rest) = at.split_once(':').map_or((at, ""), |(n, r)| (n, r));
    let path = dir.join(name).display().to_string();
    if rest.is_empty() {
        path
    } else {
        format!("{path}:{rest}")
    }
}

/// Check one case; `Err` describes the failure.
fn check(c: &Case, read: Reader) -> Result<String, String> {
    let (dir, e) = error_of(c, read)?;
    let msg = e.to_string();
    if e.exit_code() != 2 {
        return Err(format!("exit code {} instead of 2: {msg}", e.exit_code()));
    }
    let prefix = expected_prefix(dir.path(), &c.at);
    let Some(rest) = msg.strip_prefix(&prefix) else {
        return Err(format!("expected the location {}: {msg}", c.at));
    };
    if !rest.starts_with(": ") {
        return Err(format!("expected the location {} exactly: {msg}", c.at));
    }
    if msg.matches("did you mean").count() > 1 {
        return Err(format!("more than one suggestion: {msg}"));
    }
    if !msg.contains(c.phrase) {
        return Err(format!("expected '{}' in: {msg}", c.phrase));
    }
    Ok(msg.replace(&dir.path().display().to_string(), "DIR"))
}

/// Run a table: every case is checked, and all failures are reported together.
fn run_table(format: &str, cases: &[Case], read: Reader) {
    let mut failures = Vec::new();
    for c in cases {
        match check(c, read) {
            Ok(msg) => println!("{format}: {}: {msg}", c.what),
            Err(why) => failures.push(format!("{format}: {}: {why}", c.what)),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// `text` with the first `marker` replaced by the byte `bad` (not UTF-8 on its own).
fn bad_byte(text: &str, marker: &str, bad: u8) -> Vec<u8> {
    let at = text.find(marker).expect("the marker is in the text");
    let mut out = text.as_bytes()[..at].to_vec();
    out.push(bad);
    out.extend_from_slice(&text.as_bytes()[at + marker.len()..]);
    out
}

// ---------------------------------------------------------------------------------------------
// The readers, as the commands call them

fn model(p: &Path) -> Result<(), Error> {
    engine::pipeline::load_model(p, &[]).map(|_| ())
}

fn track_record(p: &Path) -> Result<(), Error> {
    engine::track::record::TrackRecord::read(p).map(|_| ())
}

/// A wheel or a rail profile, by its name (`rail…`, `.prr`, `.ban`: a rail).
fn profile(p: &Path) -> Result<(), Error> {
    use engine::contact::profile_io::{ProfileFormat, read_rail, read_wheel};
    let name = p.file_name().unwrap_or_default().to_string_lossy();
    if name.starts_with("rail") || name.ends_with(".prr") || name.ends_with(".ban") {
        read_rail(p, ProfileFormat::Auto).map(|_| ())
    } else {
        read_wheel(p, ProfileFormat::Auto).map(|_| ())
    }
}

/// `engine conicity --delta-r FILE --amplitudes 1:1:3`.
fn delta_r(p: &Path) -> Result<(), Error> {
    use engine::contact::conicity::{
        ConicityMethod, DeltaRConvention, DeltaRFunction, equivalent_conicity,
    };
    let dr = DeltaRFunction::read(p, DeltaRConvention::Engine)?;
    equivalent_conicity(&dr, &[1e-3, 2e-3, 3e-3], ConicityMethod::Harmonic).map(|_| ())
}

fn dytsi(p: &Path) -> Result<(), Error> {
    engine::contact::dytsi::RsgeoTable::read(p).map(|_| ())
}

/// `engine analyze DIR --config FILE` on a results directory whose `channels.csv` holds the
/// channels `a` and `b`.
fn analysis_config(p: &Path) -> Result<(), Error> {
    use engine::analysis::{AnalysisConfig, Channels, analyze};
    let cfg = AnalysisConfig::read(p)?;
    let csv = p.with_file_name("channels.csv");
    let mut text = String::from("time [s],a [m],b [N]\n");
    for i in 0..400 {
        let t = f64::from(i) / 100.0;
        text.push_str(&format!(
            "{t},{},{}\n",
            (3.0 * t).sin(),
            1e4 + (5.0 * t).cos()
        ));
    }
    std::fs::write(&csv, text).expect("channels.csv");
    let channels = Channels::read(&csv)?;
    cfg.check_channels(p, &channels)?;
    analyze(&channels, &cfg).map(|_| ())
}

// ---------------------------------------------------------------------------------------------
// YAML model files

const BASE: &str = "name: m
parameters:
  k: 1e5
bodies:
  - name: a
    mass: 100
    free: [z]
elements:
  - {name: s, type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]}
";

/// A wheelset on S1002 / 54E1.
const WHEELSET: &str = "name: w
speed: 30
bodies:
  - name: ws
    mass: 1500
    inertia: [800, 100, 800]
    position: [0, 0, 0.46]
    free: [y, yaw]
    spin: 30 / 0.46
elements:
  - name: contact
    type: wheel_rail
    wheelset: ws
    wheel: S1002
    rail: 54E1
    inclination: \"1:40\"
    radius: 0.46
";

/// A wheel profile (y, z up in mm) that reads without error.
fn wheel_csv() -> String {
    let mut s = String::from("y_mm,z_mm\n");
    for k in -6..=8 {
        let y = 5 * k;
        s.push_str(&format!("{y},{}\n", -0.05 * f64::from(y)));
    }
    s
}

/// One case per row (kept on one line each).
#[rustfmt::skip]
fn yaml_cases() -> Vec<Case> {
    let m = |what, text: String, at: &str, phrase| case(what, "model.yaml", text, at, phrase);
    let r = |from: &str, to: &str| BASE.replace(from, to);
    let after = |extra: &str| format!("{BASE}{extra}");
    let wheelset = |from: &str, to: &str| WHEELSET.replace(from, to);
    vec![
        m("syntax error", "name: m\nbodies: [\n  {name: a, mass: 1\n".into(), "model.yaml:3:3", "unclosed"),
        m("unknown key", r("    free: [z]", "    free: [z]\n    colour: red"), "model.yaml:8:5", "unknown field 'colour'"),
        m("unknown key at the top level", after("colour: red\n"), "model.yaml:10:1", "unknown field 'colour'"),
        m("wrong type", r("mass: 100", "mass: true"), "model.yaml:6:11", "wrong type"),
        m("wrong type (list for a number)", r("mass: 100", "mass: [1, 2]"), "model.yaml:6:11", "wrong type"),
        m("wrong type (text for a list)", r("free: [z]", "free: z"), "model.yaml:7:11", "wrong type: expected a list"),
        m("missing field", r("    mass: 100\n", ""), "model.yaml:5:5", "missing field 'mass'"),
        m("unknown body", r("to: a,", "to: b,"), "model.yaml:9:54", "unknown body 'b' (use 'ground' for the track); did you mean 'a'?"),
        m("unknown body after a multi-byte name", r("{name: s,", "{name: ×,").replace("to: a,", "to: b,"), "model.yaml:9:54", "unknown body 'b'"),
        m("unknown parameter", r("[0, 0, k]", "[0, 0, 2 * k_primary]"), "model.yaml:9:79", "unknown name 'k_primary'"),
        m("duplicate body", format!("{BASE}  - {{name: s2, type: spring_damper, from: ground, to: a, stiffness: [0, 0, 1]}}\n").replace("    free: [z]\n", "    free: [z]\n  - name: a\n    mass: 3\n"), "model.yaml:8:11", "body 'a' is defined twice"),
        m("duplicate element", after("  - {name: s, type: spring_damper, from: ground, to: a, stiffness: [0, 0, 1]}\n"), "model.yaml:10:12", "element 's' is defined twice"),
        m("duplicate parameter key", r("  k: 1e5\n", "  k: 1e5\n  k: 2e5\n"), "model.yaml:4:3", "duplicate"),
        m("non-positive mass", r("mass: 100", "mass: -100"), "model.yaml:6:11", "must be positive"),
        m("zero mass", r("mass: 100", "mass: k - 1e5"), "model.yaml:6:11", "must be positive"),
        m("mass that is not finite", r("mass: 100", "mass: 1e308 * 10"), "model.yaml:6:11", "evaluates to inf"),
        m("inertia not positive definite", r("    free: [z]", "    inertia: [1, -2, 3]\n    free: [z, roll]"), "model.yaml:7:14", "not positive definite"),
        m("inertia tensor not positive definite", r("    free: [z]", "    inertia: {xx: 1, yy: 1, zz: 1, xy: 5}\n    free: [z, roll]"), "model.yaml:7:14", "not positive definite"),
        m("rotating body without inertia", r("free: [z]", "free: [z, yaw]"), "model.yaml:5:5", "needs an 'inertia'"),
        m("vector of the wrong length", r("stiffness: [0, 0, k]", "stiffness: [0, k]"), "model.yaml:9:68", "3"),
        m("prescribed coordinate without an input", r("    free: [z]", "    free: [z]\n    prescribed: {y: }"), "model.yaml:8:18", "empty value"),
        m("prescribed coordinate with an empty input", r("    free: [z]", "    free: [z]\n    prescribed: {y: \"\"}"), "model.yaml:8:21", "empty expression"),
        m("prescribed motion depending on the state", r("    free: [z]", "    free: [z]\n    prescribed: {y: \"k * z\"}"), "model.yaml:8:26", "unknown name 'z'"),
        m("expression that does not parse", r("k: 1e5", "k: \"2 * * 3\""), "model.yaml:3:11", "expected"),
        m("expression nested too deep", r("k: 1e5", &format!("k: \"{}1\"", "1 + ".repeat(600))), "model.yaml:3:7", "nested deeper"),
        m("unknown function", r("k: 1e5", "k: \"sine(2)\""), "model.yaml:3:7", "unknown function 'sine'"),
        m("parameter cycle", r("k: 1e5", "k: 2 * j\n  j: k + 1"), "model.yaml:3:3", "depends on itself"),
        m("unknown coordinate", r("free: [z]", "free: [z, w]"), "model.yaml:7:15", "unknown coordinate 'w'"),
        m("unknown element type", r("type: spring_damper", "type: spring"), "model.yaml:9:21", "unknown element type 'spring' (expected spring_damper"),
        m("misspelt element type", r("type: spring_damper", "type: spring_dampr"), "model.yaml:9:21", "did you mean 'spring_damper'?"),
        m("unknown element type after a multi-byte name", r("{name: s, type: spring_damper", "{name: \"é×µ\", type: sprng"), "model.yaml:9:25", "unknown element type 'sprng'"),
        m("field of another element type", r("stiffness: [0, 0, k]", "stiffness: [0, 0, k], clearance: 0.1"), "model.yaml:9:79", "'clearance' is not a field of a spring_damper"),
        m("wheel-rail field on a spring", r("stiffness: [0, 0, k]", "stiffness: [0, 0, k], creep_scale: 0.5"), "model.yaml:9:79", "'creep_scale' is not a field of a spring_damper"),
        m("normal damping on a spring", r("stiffness: [0, 0, k]", "stiffness: [0, 0, k], normal_damping: 1e3"), "model.yaml:9:79", "'normal_damping' is not a field of a spring_damper"),
        m("friction without a stick stiffness", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: friction, from: ground, to: a, direction: z, slip_force: 100"), "model.yaml:9:5", "needs 'stick_stiffness'"),
        m("friction without a slip force", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: friction, from: ground, to: a, direction: z, stick_stiffness: 1e6"), "model.yaml:9:5", "no slip force at its nominal position"),
        m("friction with a negative stick stiffness", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: friction, from: ground, to: a, direction: z, slip_force: 100, stick_stiffness: -1e6"), "model.yaml:9:100", "must be positive"),
        m("friction with a normal load and no coefficient", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: friction, from: ground, to: a, direction: z, normal_preload: 1e3, stick_stiffness: 1e6"), "model.yaml:9:82", "no friction coefficient"),
        m("tabulated without a table", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: tabulated, from: ground, to: a, direction: z"), "model.yaml:9:5", "needs a 'force_deflection' or a 'force_velocity' table"),
        m("tabulated with decreasing deflections", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: tabulated, from: ground, to: a, direction: z, force_deflection: [[0, 0], [-0.1, 1e3]]"), "model.yaml:9:95", "must increase strictly"),
        m("tabulated unloading above loading", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: tabulated, from: ground, to: a, direction: z, force_deflection: [[0, 0], [0.1, 1e3]], unloading: [[0, 10], [0.1, 900]], stick_stiffness: 1e6"), "model.yaml:9:90", "must lie above the unloading curve"),
        m("tabulated unloading without a stick stiffness", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: tabulated, from: ground, to: a, direction: z, force_deflection: [[0, 0], [0.1, 1e3]], unloading: [[0, -10], [0.1, 900]]"), "model.yaml:9:118", "needs 'stick_stiffness'"),
        m("air spring reservoir without orifice", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: air_spring, from: ground, to: a, bag_stiffness: 1e5, reservoir_stiffness: 5e4"), "model.yaml:9:95", "no 'orifice_damping'"),
        m("air spring without a bag", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: air_spring, from: ground, to: a, area_stiffness: 1e5"), "model.yaml:9:5", "needs 'bag_stiffness'"),
        m("unknown template", after("instances:\n  - {name: f, template: bogy}\n"), "model.yaml:11:25", "unknown template 'bogy'"),
        m("unknown output element", after("outputs:\n  - {element: q, quantity: force, direction: z}\n"), "model.yaml:11:15", "unknown element 'q'"),
        m("unknown output quantity", after("outputs:\n  - {body: a, quantity: jerk, direction: z}\n"), "model.yaml:11:25", "unknown quantity 'jerk'"),
        m("initial condition on a fixed coordinate", after("initial:\n  a.x: 0.1\n"), "model.yaml:11:3", "not a free coordinate"),
        m("unknown integrator", after("simulation:\n  integrator: euler\n"), "model.yaml:11:15", "unknown integrator 'euler' (expected one of bdf"),
        m("misspelt integrator", after("simulation:\n  integrator: dopri\n"), "model.yaml:11:15", "did you mean 'dopri5'?"),
        m("negative duration", after("simulation:\n  duration: -1\n"), "model.yaml:11:13", "must be a positive number"),
        m("force law with an unknown name", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: force_law, from: ground, to: a, direction: z, force: \"k * x\""), "model.yaml:9:79", "unknown name 'x'"),
        m("zero direction", r("type: spring_damper, from: ground, to: a, stiffness: [0, 0, k]", "type: force_law, from: ground, to: a, direction: [0, 0, 0], force: \"k * d\""), "model.yaml:9:64", "non-zero vector"),
        m("reserved parameter name", r("k: 1e5", "k: 1e5\n  t: 3"), "model.yaml:4:3", "reserved"),
        m("alias to an unknown anchor", r("mass: 100", "mass: *m"), "model.yaml:6:11", "anchor"),
        m("analysis naming a channel the model does not write", after("outputs:\n  - {body: a, quantity: displacement, direction: z}\nanalysis:\n  channels: [a.zz]\n"), "model.yaml:13:14", "names channel 'a.zz', which the model does not write (its channels: a.z); did you mean 'a.z'?"),
        m("unknown wheel profile", wheelset("wheel: S1002", "wheel: S1003"), "model.yaml:14:12", "'S1003' is neither a built-in wheel profile nor a file"),
        m("unknown wheel profile: the built-in ones and the closest", wheelset("wheel: S1002", "wheel: S1003"), "model.yaml:14:12", "built-in wheel profiles: S1002, cone(λ); did you mean 'S1002'?"),
        m("rail under its old UIC name", wheelset("rail: 54E1", "rail: UIC60"), "model.yaml:15:11", "did you mean '60E1'"),
        m("misspelt creep law", format!("{WHEELSET}    creep: fastsm\n"), "model.yaml:18:12", "unknown creep law 'fastsm' (expected kalker_linear, johnson_vermeulen, shen_hedrick_elkins, fastsim, polach or none); did you mean 'fastsim'?"),
        m("gauge in millimetres", format!("{WHEELSET}    gauge: 1435\n"), "model.yaml:18:12", "in metres"),
        case("wheel profile file with a bad number", "model.yaml", wheelset("wheel: S1002", "wheel: wheel.csv"), "wheel.csv:4:5", "'abc' is not a number")
            .with("wheel.csv", wheel_csv().replace("-20,1\n", "-20,abc\n")),
        case("text that is not UTF-8 (Latin-1)", "model.yaml", bad_byte(&r("mass: 100", "mass: 10\u{e9}0"), "\u{e9}", 0xe9), "model.yaml:6:13", "not UTF-8"),
        case("bad byte after multi-byte characters", "model.yaml", bad_byte(&r("name: m", "name: µ×\u{ff}"), "\u{ff}", 0xff), "model.yaml:1:9", "not UTF-8"),
        m("brackets nested too deep", r("k: 1e5", &format!("k: {}", "[".repeat(5000))), "model.yaml:3:261", "recursion limit"),
        m("empty file", String::new(), "model.yaml", "empty"),
    ]
}

#[test]
fn yaml_model_errors_are_located() {
    run_table("yaml", &yaml_cases(), model);
}

// ---------------------------------------------------------------------------------------------
// The vehicle description language (.vdl)

const VDL: &str = "model m
parameters { k = 1e5 }
body a {
  mass 100
  free [z]
}
spring_damper s from ground to a {
  stiffness [0, 0, k]
}
";

const VDL_WHEELSET: &str = "model w
speed = 30
body ws { mass 1500 inertia [800, 100, 800] position [0, 0, 0.46] free [y, yaw] spin 30 / 0.46 }
wheel_rail contact on ws { wheel S1002 rail 54E1 inclination 1:40 radius 0.46 }
";

/// One case per row (kept on one line each).
#[rustfmt::skip]
fn vdl_cases() -> Vec<Case> {
    let m = |what, text: String, at: &str, phrase| case(what, "model.vdl", text, at, phrase);
    let r = |from: &str, to: &str| VDL.replace(from, to);
    let after = |extra: &str| format!("{VDL}{extra}");
    let ws = |from: &str, to: &str| VDL_WHEELSET.replace(from, to);
    vec![
        m("syntax error", r("[0, 0, k]", "[0, 0 k]"), "model.vdl:8:19", "expected"),
        m("unknown key", r("  free [z]", "  free [z]\n  colour 3"), "model.vdl:6:3", "'colour' is not a key of a body"),
        m("unknown body", r("to a {", "to b {"), "model.vdl:7:32", "unknown body 'b' (use 'ground' for the track); did you mean 'a'?"),
        m("unknown parameter", r("[0, 0, k]", "[0, 0, k2]"), "model.vdl:8:20", "unknown name 'k2'"),
        m("missing field", r("  mass 100\n", ""), "model.vdl:3:1", "needs a 'mass'"),
        m("key given twice", r("  mass 100\n", "  mass 100\n  mass 2\n"), "model.vdl:5:3", "given twice"),
        m("wrong kind of value", r("mass 100", "mass [1, 2]"), "model.vdl:4:8", "found a list"),
        m("unknown coordinate", r("free [z]", "free [z, w]"), "model.vdl:5:12", "unknown coordinate 'w'"),
        m("misspelt element type", r("spring_damper s", "sprng_damper s"), "model.vdl:7:1", "did you mean 'spring_damper'?"),
        m("misspelt integrator", after("simulation { integrator dopri }\n"), "model.vdl:10:25", "unknown integrator 'dopri' (expected one of bdf"),
        m("expression that does not parse", r("k = 1e5", "k = 2 * * 3"), "model.vdl:2:22", "expected"),
        m("loop with too many passes", after("for i in 1..100000000 { }\n"), "model.vdl:10:10", "at most"),
        m("unknown name after multi-byte text", after("description \"× µ é\" speed = kk\n"), "model.vdl:10:29", "unknown name 'kk'"),
        m("unknown output quantity", after("output body a jerk z\n"), "model.vdl:10:15", "unknown quantity 'jerk'"),
        m("unknown wheel profile", ws("S1002", "S1003"), "model.vdl:4:34", "did you mean 'S1002'?"),
        m("misspelt creep law", ws("radius 0.46", "radius 0.46 creep polak"), "model.vdl:4:85", "did you mean 'polach'?"),
        m("unknown wheelset body", ws("on ws", "on wz"), "model.vdl:4:23", "unknown body 'wz'"),
        case("text that is not UTF-8", "model.vdl", bad_byte(&r("k = 1e5 }", "k = 1e5 } # caf\u{e9}"), "\u{e9}", 0xe9), "model.vdl:2:29", "not UTF-8"),
        m("brackets nested too deep", r("k = 1e5", &format!("k = {}", "(".repeat(5000))), "model.vdl:2:81", "nested deeper than 64 levels"),
        m("empty file", String::new(), "model.vdl", "empty"),
    ]
}

#[test]
fn vdl_model_errors_are_located() {
    run_table("vdl", &vdl_cases(), model);
}

// ---------------------------------------------------------------------------------------------
// URDF and its side file

const URDF: &str = r#"<?xml version="1.0"?>
<robot name="car">
  <link name="track"/>
  <link name="body">
    <inertial>
      <mass value="100"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>
    </inertial>
  </link>
  <joint name="bounce" type="prismatic">
    <origin xyz="0 0 1.5"/>
    <parent link="track"/>
    <child link="body"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
"#;

const SIDE: &str = "name: car
elements:
  - {name: s, type: spring_damper, from: ground, to: body, stiffness: [0, 0, 1e5]}
";

/// One case per row (kept on one line each).
#[rustfmt::skip]
fn urdf_cases() -> Vec<Case> {
    let u = |what, text: String, at: &str, phrase| {
        case(what, "car.urdf", text, at, phrase).with("car.urdf.yaml", SIDE)
    };
    let r = |from: &str, to: &str| URDF.replace(from, to);
    let side = |what, text: String, at: &str, phrase| {
        case(what, "car.urdf", URDF, at, phrase).with("car.urdf.yaml", text)
    };
    let second_body = "  <link name=\"frame\">\n    <inertial><mass value=\"50\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n";
    vec![
        u("end tag that does not match", r("  </joint>\n", ""), "car.urdf:15:1", "well-formed"),
        u("root element never closed", r("</robot>\n", ""), "car.urdf:16:1", "never closed"),
        u("syntax error after multi-byte text", r("<link name=\"track\"/>", "<link name=\"×é\" =/>"), "car.urdf:3:19", "well-formed"),
        u("mass that is not a number", r("\"100\"", "\"heavy\""), "car.urdf:6:20", "'heavy' is not a number"),
        u("negative mass", r("\"100\"", "\"-100\""), "car.urdf:6:20", "mass must be positive"),
        u("origin with two numbers", r("0 0 1.5", "0 1.5"), "car.urdf:11:18", "needs 3 number(s)"),
        u("misspelt joint type", r("prismatic", "prismatc"), "car.urdf:10:30", "unknown joint type 'prismatc' (expected one of revolute"),
        u("misspelt joint type after multi-byte text", r("name=\"bounce\" type=\"prismatic\"", "name=\"fédé\" type=\"prismatc\""), "car.urdf:10:28", "did you mean 'prismatic'?"),
        u("joint without a type", r(" type=\"prismatic\"", ""), "car.urdf:10:3", "needs a 'type'"),
        u("unknown parent link", r("parent link=\"track\"", "parent link=\"trak\""), "car.urdf:12:19", "unknown parent link 'trak'; did you mean 'track'?"),
        u("unknown child link", r("child link=\"body\"", "child link=\"bdy\""), "car.urdf:13:18", "unknown child link 'bdy'; did you mean 'body'?"),
        u("axis not along an axis of the track frame", r("axis xyz=\"0 0 1\"", "axis xyz=\"0 1 1\""), "car.urdf:14:16", "axis must lie along"),
        u("root link with a mass", r("<link name=\"track\"/>", "<link name=\"track\"><inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"), "car.urdf:3:3", "track frame"),
        u("inertial without an inertia", r("<link name=\"track\"/>", "<link name=\"track\"><inertial><mass value=\"5\"/></inertial></link>"), "car.urdf:3:22", "<inertial> lacks its <inertia> element"),
        u("inertia without izz", r(" izz=\"3\"", ""), "car.urdf:7:7", "needs the attribute 'izz'"),
        u("two root links", r("  <link name=\"track\"/>\n", "  <link name=\"track\"/>\n  <link name=\"spare\"/>\n"), "car.urdf:4:3", "one root link"),
        u("joint between two bodies", r("  <joint name=\"bounce\"", &format!("{second_body}  <joint name=\"hinge\" type=\"revolute\"><parent link=\"body\"/><child link=\"frame\"/><axis xyz=\"0 1 0\"/></joint>\n  <joint name=\"bounce\"")), "car.urdf:13:3", "no kinematic constraints"),
        case("text that is not UTF-8", "car.urdf", bad_byte(&r("<link name=\"track\"/>", "<link name=\"track\"/> <!-- caf\u{e9} -->"), "\u{e9}", 0xe9), "car.urdf:3:32", "not UTF-8").with("car.urdf.yaml", SIDE),
        u("elements nested too deep", r("<link name=\"body\">", &format!("<link name=\"body\">{}{}", "<a>".repeat(100_000), "</a>".repeat(100_000))), "car.urdf:4:207", "nested deeper than 64"),
        u("empty file", String::new(), "car.urdf", "empty"),
        side("side file: unknown body", SIDE.replace("to: body", "to: bdy"), "car.urdf.yaml:3:54", "unknown body 'bdy' (use 'ground' for the track); did you mean 'body'?"),
        side("side file: syntax error", "name: car\nelements: [\n".into(), "car.urdf.yaml:2:11", "unclosed"),
        side("side file: a body the URDF defines", "name: car\nbodies:\n  - {name: body, mass: 1}\n".into(), "car.urdf.yaml:3:12", "body 'body' is defined twice"),
        side("side file: unknown key", format!("{SIDE}colour: red\n"), "car.urdf.yaml:4:1", "unknown field 'colour'"),
    ]
}

#[test]
fn urdf_model_errors_are_located() {
    run_table("urdf", &urdf_cases(), model);
}

// ---------------------------------------------------------------------------------------------
// Track records (CSV)

const TRACK: &str = "# a record
distance_m,longitudinal_level_left_mm,alignment_left_mm
0.0,1.0,0.5
0.25,1.1,0.4
0.5,1.2,0.3
0.75,1.3,0.2
1.0,1.4,0.1
";

/// One case per row (kept on one line each).
#[rustfmt::skip]
fn track_cases() -> Vec<Case> {
    let t = |what, text: String, at: &str, phrase| case(what, "track.csv", text, at, phrase);
    let r = |from: &str, to: &str| TRACK.replace(from, to);
    let without_distance: String = TRACK
        .lines()
        .map(|l| match l.split_once(',') {
            Some((_, rest)) if !l.starts_with('#') => format!("{rest}\n"),
            _ => format!("{l}\n"),
        })
        .collect();
    vec![
        t("two rows swapped", r("0.25,1.1,0.4\n0.5,1.2,0.3\n", "0.5,1.2,0.3\n0.25,1.1,0.4\n"), "track.csv:5:1", "0.25 follows 0.5 (are these two rows swapped?)"),
        t("a gap", r("0.5,1.2,0.3\n", ""), "track.csv:5:1", "gap in the record"),
        t("an irregular step", r("0.5,1.2", "0.45,1.2"), "track.csv:5:1", "irregular sampling"),
        t("a cell that is not a number", r("0.5,1.2,0.3", "0.5,1.2,abc"), "track.csv:5:9", "'abc' is not a number"),
        t("a cell after a non-breaking space", r("0.5,1.2,0.3", "0.5,\u{a0}1.2,abc"), "track.csv:5:10", "'abc' is not a number"),
        t("a cell that is not finite", r("0.5,1.2,0.3", "0.5,nan,0.3"), "track.csv:5:5", "not a finite number"),
        t("a row missing a cell", r("0.5,1.2,0.3", "0.5,1.2"), "track.csv:5:8", "expected 3 columns, found 2"),
        t("a row with a cell too many", r("0.5,1.2,0.3", "0.5,1.2,0.3,9"), "track.csv:5:13", "expected 3 columns, found 4"),
        t("no distance column", without_distance, "track.csv:2:1", "missing column 'distance_m'"),
        t("misspelt distance column", r("distance_m,", "distance,"), "track.csv:2:1", "unknown column 'distance' (expected distance_m and any of longitudinal_level_left_mm, longitudinal_level_right_mm, alignment_left_mm, alignment_right_mm, gauge_mm, cross_level_mm); did you mean 'distance_m'?"),
        t("misspelt geometry column", r("alignment_left_mm", "alignement_left_mm"), "track.csv:2:39", "unknown column 'alignement_left_mm' (expected distance_m and any of longitudinal_level_left_mm, longitudinal_level_right_mm, alignment_left_mm, alignment_right_mm, gauge_mm, cross_level_mm); did you mean 'alignment_left_mm'?"),
        t("a column twice", r("alignment_left_mm", "longitudinal_level_left_mm"), "track.csv:2:39", "column 'longitudinal_level_left_mm' appears twice"),
        t("no header line", r("distance_m,longitudinal_level_left_mm,alignment_left_mm\n", ""), "track.csv:2:1", "needs a header line"),
        t("a single row", "distance_m,gauge_mm\n0.0,1.0\n".into(), "track.csv:2:1", "at least 2 rows"),
        case("text that is not UTF-8", "track.csv", bad_byte(&r("# a record", "# a récord"), "é", 0xe9), "track.csv:1:6", "not UTF-8"),
        t("a header and no rows", "distance_m,gauge_mm\n".into(), "track.csv", "no data rows"),
    ]
}

#[test]
fn track_record_errors_are_located() {
    run_table("track", &track_cases(), track_record);
}

// ---------------------------------------------------------------------------------------------
// Profiles: Y–Z tables (CSV, whitespace), SIMPACK .prw/.prr, MiniProf .ban/.whl

/// A SIMPACK wheel profile: the points on lines 9 to 23, `point.end` on line 24.
fn prw() -> String {
    let mut s = String::from(
        "! a wheel\n  header.begin\n    type          =  1\n  header.end\n  spline.begin\n    units.len.f    = 1000\n    rotate         = 0\n    point.begin\n",
    );
    for k in -6..=8 {
        let y = 5.0 * f64::from(k);
        s.push_str(&format!("      {y:.1}  {:.2}\n", 0.05 * y.abs()));
    }
    s.push_str("    point.end\n  spline.end\n");
    s
}

/// A MiniProf rail profile: the points on lines 5 to 17.
fn ban() -> String {
    let mut s = String::from("Filename=rail.ban\nXYPoints=13\nColumnDef=X,Y\n\n");
    for k in -6..=6 {
        let x = 5.0 * f64::from(k);
        s.push_str(&format!("{x:.1} {:.2}\n", x * x / 200.0));
    }
    s
}

/// A MiniProf wheel profile: X from the flange back, the points on lines 5 to 19.
fn whl() -> String {
    let mut s = String::from("Format=MiniProf\nColumnDef=X,Y\nXYPoints=15\n\n");
    for k in -6..=8_i32 {
        let x = 70.0 + 5.0 * f64::from(k);
        s.push_str(&format!("{x:.1} {:.2}\n", 0.05 * f64::from(k.abs())));
    }
    s
}

/// One case per row.
#[rustfmt::skip]
fn profile_cases() -> Vec<Case> {
    let w = wheel_csv();
    let wr = |from: &str, to: &str| w.replace(from, to);
    let p = prw();
    let pr = |from: &str, to: &str| p.replace(from, to);
    let b = ban();
    let br = |from: &str, to: &str| b.replace(from, to);
    vec![
        case("a minus sign that is not ASCII", "wheel.csv", wr("-10,0.5", "\u{2212}10,0.5"), "wheel.csv:6:1", "'\u{2212}10' is not a number"),
        case("a cell after a non-breaking space", "wheel.csv", wr("-10,0.5", "\u{a0}-10,abc"), "wheel.csv:6:6", "'abc' is not a number"),
        case("no vertical column", "wheel.csv", wr("y_mm,z_mm", "y_mm,height"), "wheel.csv:1:1", "a profile table needs a lateral column (y_mm or s_mm) and a vertical one"),
        case("a row with three values", "wheel.csv", wr("-10,0.5", "-10,0.5,7"), "wheel.csv:6:9", "expected 2 columns, found 3"),
        case("a row with one value", "wheel.csv", wr("-10,0.5", "-10"), "wheel.csv:6:4", "expected 2 columns, found 1"),
        case("a profile that folds back", "wheel.csv", wr("5,-0.25", "-7,-0.25"), "wheel.csv:9:1", "not monotone"),
        case("a point in micrometres", "wheel.csv", wr("40,-2", "40000,-2"), "wheel.csv:16:1", "more than 1000 mm"),
        case("a bad number after a tab", "wheel.dat", w.replace("y_mm,z_mm\n", "").replace(',', "\t").replace("-20\t1", "-20\tx"), "wheel.dat:3:5", "'x' is not a number"),
        case("text that is not UTF-8", "wheel.csv", bad_byte(&format!("# profil mesuré\n{w}"), "é", 0xe9), "wheel.csv:1:15", "not UTF-8"),
        case("too few points", "wheel.csv", "y_mm,z_mm\n0,0\n1,0\n2,0\n".to_string(), "wheel.csv", "at least 8 points"),
        case("SIMPACK: a length unit that is not a number", "wheel.prw", pr("= 1000", "= abc"), "wheel.prw:6:22", "units.len.f: 'abc' is not a number"),
        case("SIMPACK: a negative length unit", "wheel.prw", pr("= 1000", "= -1"), "wheel.prw:6:22", "units.len.f must be positive"),
        case("SIMPACK: a rotation", "wheel.prw", pr("rotate         = 0", "rotate         = 0.1"), "wheel.prw:7:22", "'rotate' is not supported"),
        case("SIMPACK: a rail file read as a wheel", "wheel.prw", pr("=  1", "=  0"), "wheel.prw:3:22", "this is a SIMPACK rail profile (type = 0), but a wheel profile was asked for"),
        case("SIMPACK: a point with one value", "wheel.prw", pr("      -30.0  1.50", "      -30.0"), "wheel.prw:9:12", "found 1 values"),
        case("SIMPACK: a point that is not a number", "wheel.prw", pr("      -30.0  1.50", "      -30.0  x"), "wheel.prw:9:14", "'x' is not a number"),
        case("SIMPACK: a point after multi-byte text", "wheel.prw", pr("      -30.0  1.50", "\u{a0}\u{a0}    -30.0  x"), "wheel.prw:9:14", "'x' is not a number"),
        case("SIMPACK: no point.end", "wheel.prw", pr("    point.end\n  spline.end\n", ""), "wheel.prw:24:1", "no point.end"),
        case("SIMPACK: a second point list", "wheel.prw", format!("{p}    point.begin\n      1 2\n    point.end\n"), "wheel.prw:26:5", "a second point.begin"),
        case("MiniProf: a count that is not a number", "rail.ban", br("XYPoints=13", "XYPoints=abc"), "rail.ban:2:10", "XYPoints: 'abc' is not a count"),
        case("MiniProf: fewer points than announced", "rail.ban", br("XYPoints=13", "XYPoints=100"), "rail.ban:2:10", "the header announces 100 points but the file holds 13"),
        case("MiniProf: columns without X", "rail.ban", br("ColumnDef=X,Y", "ColumnDef=A,B"), "rail.ban:3:11", "must name the X and Y columns"),
        case("MiniProf: a header line among the points", "rail.ban", br("-25.0 3.12\n", "-25.0 3.12\nTilt=0\n"), "rail.ban:7:1", "a header line (key=value) among the profile points"),
        case("MiniProf: a point that is not a number", "rail.ban", br("-25.0 3.12", "-25.0 x"), "rail.ban:6:7", "'x' is not a number"),
        case("MiniProf: a point with one value", "rail.ban", br("-25.0 3.12", "-25.0"), "rail.ban:6:6", "needs X and Y; found 1 value(s)"),
        case("MiniProf: a wheel point that is not a number", "wheel.whl", whl().replace("45.0 0.25", "45.0 O.25"), "wheel.whl:6:6", "'O.25' is not a number"),
    ]
}

#[test]
fn profile_errors_are_located() {
    run_table("profile", &profile_cases(), profile);
}

// ---------------------------------------------------------------------------------------------
// Δr tables (`engine conicity --delta-r`)

/// Δr = 0.4 y on y = −6 … 6 mm: y = −6 on line 2, y = 0 on line 8.
fn delta_r_csv() -> String {
    let mut s = String::from("y_mm,delta_r_mm\n");
    for y in -6..=6 {
        s.push_str(&format!("{y},{:.1}\n", 0.4 * f64::from(y)));
    }
    s
}

/// One case per row.
#[rustfmt::skip]
fn delta_r_cases() -> Vec<Case> {
    let d = delta_r_csv();
    let r = |from: &str, to: &str| d.replace(from, to);
    let swapped_columns: String = d
        .lines()
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            format!("{b},{a}\n")
        })
        .collect();
    let short: String = d.lines().filter(|l| !l.starts_with("-6") && !l.starts_with("-5") && !l.starts_with("-4") && !l.starts_with("-3")).map(|l| format!("{l}\n")).collect();
    vec![
        case("two rows swapped", "dr.csv", r("-5,-2.0\n-4,-1.6\n", "-4,-1.6\n-5,-2.0\n"), "dr.csv:4:1", "y_mm must increase strictly: -5 follows -4"),
        case("two rows swapped, y in the second column", "dr.csv", swapped_columns.replace("-2.0,-5\n-1.6,-4\n", "-1.6,-4\n-2.0,-5\n"), "dr.csv:4:6", "y_mm must increase strictly: -5 follows -4"),
        case("a cell that is not a number", "dr.csv", r("-5,-2.0", "-5,abc"), "dr.csv:3:4", "'abc' is not a number"),
        case("a Fortran exponent without digits", "dr.csv", r("-5,-2.0", "-5,-2.0D+"), "dr.csv:3:4", "'-2.0D+' is not a number"),
        case("a value that is not finite", "dr.csv", r("-5,-2.0", "-5,nan"), "dr.csv:3:4", "not a finite number"),
        case("a row with three values", "dr.csv", r("-5,-2.0", "-5,-2.0,1"), "dr.csv:3:9", "expected 2 columns, found 3"),
        case("a misnamed column", "dr.csv", r("delta_r_mm", "dr_mm"), "dr.csv:1:1", "missing column 'delta_r_mm' (found: y_mm, dr_mm)"),
        case("one column without a header", "dr.csv", "-6\n-5\n-4\n0\n4\n".to_string(), "dr.csv:1:3", "a Δr table needs two columns"),
        case("text that is not UTF-8", "dr.csv", bad_byte(&format!("# Δr mesuré\n{d}"), "é", 0xe9), "dr.csv:1:11", "not UTF-8"),
        case("too short for the amplitudes", "dr.csv", short, "dr.csv", "too short for an amplitude of 3.00 mm"),
        case("a header and no rows", "dr.csv", "y_mm,delta_r_mm\n".to_string(), "dr.csv", "no data rows"),
    ]
}

#[test]
fn delta_r_errors_are_located() {
    run_table("delta_r", &delta_r_cases(), delta_r);
}

// ---------------------------------------------------------------------------------------------
// DYTSI RSGEO contact tables

/// Five rows of validation/data/dytsi/RSGEO_1o40.dat around y = 0 (lines 3 to 7).
const RSGEO: &str = "#
\"rh(51)\"\t\"Normalforce\"\t\"DATAN(TANDJA(1,1))\"\t\"a(1,1)\"\t\"b(1,1)\"\t\"BJA(2,1,1)+0,75\"\t\"R0J(1,1)\"\t\"c11\"\t\"c22\"\t\"c23\"\t\"BJA(3,1,1)\"\t\"Penetration\"\t\"BJA(2,1,1)+0.75+rh(51)\"
-2.0000000000e-05 6.6661351394e+04 1.4101686000e-02 5.9521300000e-03 6.6564800000e-03 7.5633940030e-01 4.2488230000e-01 4.1240793588e+00 3.5624569980e+00 1.3697861290e+00 -5.9237179000e-05 7.0132600000e-05 0.0000000000e+00
-1.0000000000e-05 6.6661292537e+04 1.4164155000e-02 5.9520100000e-03 6.6545600000e-03 7.5632001350e-01 4.2488260000e-01 4.1243446924e+00 3.5627627253e+00 1.3700516708e+00 -5.9146688000e-05 7.0120000000e-05 0.0000000000e+00
-5.2499441000e-16 6.6661236634e+04 1.4223235000e-02 5.9518500000e-03 6.6525600000e-03 7.5630064180e-01 4.2488290000e-01 4.1245652728e+00 3.5631048463e+00 1.3703218869e+00 -5.9055891000e-05 7.0107700000e-05 0.0000000000e+00
1.0000000000e-05 6.6661183709e+04 1.4278942000e-02 5.9516500000e-03 6.6505000000e-03 7.5628128500e-01 4.2488319000e-01 4.1248203089e+00 3.5634421167e+00 1.3705954480e+00 -5.8964814000e-05 7.0095900000e-05 0.0000000000e+00
2.0000000000e-05 6.6661133785e+04 1.4331292000e-02 5.9514200000e-03 6.6484200000e-03 7.5626194330e-01 4.2488349000e-01 4.1250475000e+00 3.5637470924e+00 1.3708662396e+00 -5.8873480000e-05 7.0084900000e-05 0.0000000000e+00
";

/// One case per row.
#[rustfmt::skip]
fn dytsi_cases() -> Vec<Case> {
    let t = |what, text: String, at: &str, phrase| case(what, "RSGEO.dat", text, at, phrase);
    let r = |from: &str, to: &str| RSGEO.replace(from, to);
    let header = RSGEO.lines().nth(1).unwrap();
    vec![
        t("no '#' line first", r("#\n", "x\n"), "RSGEO.dat:1:1", "starts with a line beginning with '#'"),
        t("numbers for the header", r(header, "1 2 3 4 5 6 7 8 9 10 11 12 13"), "RSGEO.dat:2:1", "found the number '1'"),
        t("a header of two names", r(header, "\"rh(51)\"\t\"Normalforce\""), "RSGEO.dat:2:1", "this header names 2"),
        t("a row with a value missing", r(" 7.0120000000e-05 0.0000000000e+00", " 7.0120000000e-05"), "RSGEO.dat:4:206", "expected 13 values as in the header, found 12"),
        t("a value that is not a number", r("6.6661292537e+04", "abc"), "RSGEO.dat:4:19", "'abc' is not a number"),
        t("a value after a non-breaking space", r("-1.0000000000e-05 6.6661292537e+04", "\u{a0}-1.0000000000e-05 abc"), "RSGEO.dat:4:20", "'abc' is not a number"),
        t("a negative normal force", r("6.6661292537e+04", "-6.6661292537e+04"), "RSGEO.dat:4:19", "the normal force must be positive"),
        t("a contact angle beyond pi/2", r("1.4164155000e-02", "2.0000000000e+00"), "RSGEO.dat:4:36", "contact angle 2 rad is not between -pi/2 and pi/2"),
        t("a lateral grid that is not uniform", r("1.0000000000e-05 6.6661183709e+04", "1.5000000000e-05 6.6661183709e+04"), "RSGEO.dat:6:1", "must be a uniform grid"),
        t("a displacement in mm", r("\n2.0000000000e-05", "\n  2.0000000000e+01"), "RSGEO.dat:7:3", "outside ±1 m (is the unit m?)"),
        t("a second table block", format!("{RSGEO}#\n"), "RSGEO.dat:8:1", "a second table block"),
        case("text that is not UTF-8", "RSGEO.dat", bad_byte(&r("Normalforce", "Normalkräft"), "ä", 0xe4), "RSGEO.dat:2:19", "not UTF-8"),
        t("an empty file", String::new(), "RSGEO.dat", "empty"),
    ]
}

#[test]
fn dytsi_errors_are_located() {
    run_table("dytsi", &dytsi_cases(), dytsi);
}

// ---------------------------------------------------------------------------------------------
// Analysis configuration files (`engine analyze --config`)

const ANALYSIS: &str = "channels: [a, b]
lowpass_hz: 5
lowpass_order: 4
psd: {segment_s: 2, overlap: 0.5}
peak_count: 2
time_plots:
  - {title: \"a and b\", channels: [a, b]}
";

/// One case per row.
#[rustfmt::skip]
fn analysis_cases() -> Vec<Case> {
    let a = |what, text: String, at: &str, phrase| case(what, "analysis.yaml", text, at, phrase);
    let r = |from: &str, to: &str| ANALYSIS.replace(from, to);
    let j = |what, text: &str, at: &str, phrase| case(what, "analysis.json", text, at, phrase);
    vec![
        a("syntax error", r("[a, b]\n", "[a, b\n"), "analysis.yaml:1:11", "unclosed"),
        a("misspelt key", r("lowpass_hz", "lowpas_hz"), "analysis.yaml:2:1", "unknown field 'lowpas_hz', expected one of"),
        a("misspelt key with a suggestion", r("peak_count", "peak_cont"), "analysis.yaml:5:1", "did you mean 'peak_count'?"),
        a("wrong type", r("peak_count: 2", "peak_count: many"), "analysis.yaml:5:13", "wrong type"),
        a("unknown window", r("overlap: 0.5}", "overlap: 0.5, window: hanning}"), "analysis.yaml:4:43", "unknown variant 'hanning'"),
        a("filter order zero", r("lowpass_order: 4", "lowpass_order: 0"), "analysis.yaml:3:16", "lowpass_order must be between 1 and 20 (found 0)"),
        a("low-pass cut-off zero", r("lowpass_hz: 5", "lowpass_hz: 0"), "analysis.yaml:2:13", "lowpass_hz must be a positive frequency in Hz (found 0)"),
        a("overlap of a whole segment", r("overlap: 0.5", "overlap: 1.5"), "analysis.yaml:4:30", "psd.overlap must be at least 0 and below 1 (found 1.5)"),
        a("negative segment", r("segment_s: 2", "segment_s: -1"), "analysis.yaml:4:18", "psd.segment_s must be a positive time in s (found -1)"),
        a("negative run-in", format!("{ANALYSIS}run_in_s: -1\n"), "analysis.yaml:8:11", "run_in_s must be a non-negative time in s (found -1)"),
        a("a channel the results do not hold", r("channels: [a, b]", "channels: [a, c]"), "analysis.yaml:1:15", "channels names channel 'c', which channels.csv does not hold (its channels: a, b)"),
        a("a misspelt channel in a plot", r("channels: [a, b]}", "channels: [a, bb]}"), "analysis.yaml:7:38", "time plot 'a and b' names channel 'bb', which channels.csv does not hold (its channels: a, b); did you mean 'b'?"),
        a("a channel after multi-byte text", r("{title: \"a and b\", channels: [a, b]}", "{title: \"µ × é\", channels: [a, c]}"), "analysis.yaml:7:36", "names channel 'c'"),
        case("text that is not UTF-8", "analysis.yaml", bad_byte(&format!("{ANALYSIS}report_notes: [\"mesuré\"]\n"), "é", 0xe9), "analysis.yaml:8:22", "not UTF-8"),
        j("JSON: syntax error", "{\"channels\": [\"a\", \"b\"],, \"lowpass_hz\": 5}", "analysis.json:1:25", "key must be a string"),
        j("JSON: misspelt key", "{\"lowpas_hz\": 5}", "analysis.json:1:2", "unknown field 'lowpas_hz', expected one of"),
        j("JSON: wrong type", "{\"peak_count\": \"many\"}", "analysis.json:1:16", "wrong type"),
        j("JSON: filter order zero", "{\"channels\": [\"a\"], \"lowpass_order\": 0}", "analysis.json:1:38", "lowpass_order must be between 1 and 20 (found 0)"),
        j("JSON: brackets nested where a name belongs", &format!("{{\"channels\": {}", "[".repeat(200)), "analysis.json:1:15", "wrong type: sequence, expected a string"),
        j("JSON: a map where a number belongs", "{\"peak_count\": {\"a\": 1}}", "analysis.json:1:16", "wrong type: map"),
        j("JSON: wrong type in a list", "{\"channels\": [\"a\", 3]}", "analysis.json:1:20", "wrong type: integer '3', expected a string"),
    ]
}

#[test]
fn analysis_config_errors_are_located() {
    run_table("analysis", &analysis_cases(), analysis_config);
}

// ---------------------------------------------------------------------------------------------
// Every diagnostic rendered as on a terminal, with multi-byte text around the error

/// Every table of the catalogue with its reader.
fn catalogue() -> Vec<(&'static str, Vec<Case>, Reader)> {
    vec![
        ("yaml", yaml_cases(), model),
        ("vdl", vdl_cases(), model),
        ("urdf", urdf_cases(), model),
        ("track", track_cases(), track_record),
        ("profile", profile_cases(), profile),
        ("delta_r", delta_r_cases(), delta_r),
        ("dytsi", dytsi_cases(), dytsi),
        ("analysis", analysis_cases(), analysis_config),
    ]
}

/// How a file may carry a comment of multi-byte text: on a line of its own before the error,
/// after the error on its line, both or neither.
fn comments(format: &str, file: &str) -> (Option<&'static str>, Option<&'static str>) {
    let ext = file.rsplit('.').next().unwrap_or("");
    match ext {
        "yaml" | "vdl" => (Some("# × µ é"), Some(" # × µ é")),
        "urdf" => (Some("<!-- × µ é -->"), Some(" <!-- × µ é -->")),
        "prw" | "prr" => (Some("! × µ é"), Some(" ! × µ é")),
        // a line holding only a comment ends a MiniProf header
        "ban" | "whl" => (None, Some(" % × µ é")),
        "json" => (None, None),
        "dat" if format == "dytsi" => (None, None),
        // the table reader's comments are whole lines
        _ => (Some("# × µ é"), None),
    }
}

/// `name`, and the line and column of `name:line:col`.
fn parse_at(at: &str) -> (&str, Option<(usize, usize)>) {
    let mut parts = at.splitn(3, ':');
    let name = parts.next().unwrap_or(at);
    let line = parts.next().and_then(|l| l.parse().ok());
    let col = parts.next().and_then(|c| c.parse().ok());
    (name, line.zip(col))
}

/// The byte range of line `line` (one-based, without its newline) of `text`.
fn line_range(text: &[u8], line: usize) -> Option<(usize, usize)> {
    let mut start = 0;
    for _ in 1..line {
        start += text[start..].iter().position(|&b| b == b'\n')? + 1;
    }
    let len = text[start..]
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(text.len() - start);
    let end = if text[..start + len].ends_with(b"\r") {
        start + len - 1
    } else {
        start + len
    };
    Some((start, end))
}

/// The case with a byte-order mark, a comment line before the error and a comment after it,
/// each where the format allows one, and where the error must then point.
fn variants(format: &str, c: &Case) -> Vec<(&'static str, Case)> {
    let (name, pos) = parse_at(&c.at);
    let Some(fi) = c.files.iter().position(|(n, _)| *n == name) else {
        return Vec::new();
    };
    let with = |text: Vec<u8>, at: String| Case {
        what: c.what,
        files: c
            .files
            .iter()
            .enumerate()
            .map(|(i, (n, t))| (*n, if i == fi { text.clone() } else { t.clone() }))
            .collect(),
        at,
        phrase: c.phrase,
    };
    let text = &c.files[fi].1;
    let mut out = Vec::new();
    let mut bom = "\u{feff}".as_bytes().to_vec();
    bom.extend_from_slice(text);
    out.push(("a byte-order mark", with(bom, c.at.clone())));
    let Some((line, col)) = pos else {
        return out;
    };
    let (before, after) = comments(format, name);
    if let (Some(comment), Some((start, _))) = (before, line_range(text, line))
        // the XML declaration comes first
        && !(name.ends_with(".urdf") && line == 1)
    {
        let mut t = text[..start].to_vec();
        t.extend_from_slice(comment.as_bytes());
        t.push(b'\n');
        t.extend_from_slice(&text[start..]);
        out.push((
            "a comment line before",
            with(t, format!("{name}:{}:{col}", line + 1)),
        ));
    }
    // not after the end of the file, which the comment would move
    if let (Some(comment), Some((start, end))) = (after, line_range(text, line))
        && start < text.len()
        && (!name.ends_with(".urdf") || text[..end].ends_with(b">"))
    {
        let mut t = text[..end].to_vec();
        t.extend_from_slice(comment.as_bytes());
        t.extend_from_slice(&text[end..]);
        out.push(("a comment after", with(t, c.at.clone())));
    }
    out
}

/// The terminal rendering holds the location and, for a model file, the line with a caret
/// under the column.
fn check_render(c: &Case, dir: &Path, e: &Error) -> Result<(), String> {
    let rendered = std::panic::catch_unwind(AssertUnwindSafe(|| e.render()))
        .map_err(|_| "rendering panicked".to_string())?;
    let prefix = expected_prefix(dir, &c.at);
    if !rendered.contains(&prefix) {
        return Err(format!("the rendering lacks {}: {rendered}", c.at));
    }
    let (name, pos) = parse_at(&c.at);
    let (Error::Input(d), Some((line, col))) = (e, pos) else {
        return Ok(());
    };
    if !matches!(d.location, Location::Span { .. }) {
        return Ok(());
    }
    let lines: Vec<&str> = rendered.lines().collect();
    let tag = format!("{line} | ");
    let Some(i) = lines.iter().position(|l| l.starts_with(&tag)) else {
        return Err(format!("no source line in: {rendered}"));
    };
    let text = &c.files.iter().find(|(n, _)| *n == name).unwrap().1;
    let (s, t) = line_range(text, line).unwrap_or((0, 0));
    let source = String::from_utf8_lossy(&text[s..t]);
    let source = source.trim_start_matches('\u{feff}');
    if lines[i][tag.len()..] != *source {
        return Err(format!("the snippet is not line {line}: {rendered}"));
    }
    let gutter = " ".repeat(line.to_string().len());
    let caret = lines
        .get(i + 1)
        .and_then(|l| l.strip_prefix(&format!("{gutter} | ")))
        .unwrap_or("");
    let lead = caret.chars().take_while(|&ch| ch == ' ').count();
    if lead + 1 != col || !caret[lead..].starts_with('^') {
        return Err(format!("the caret is not under column {col}: {rendered}"));
    }
    Ok(())
}

#[test]
fn every_diagnostic_renders_with_multibyte_text_around_the_error() {
    let mut failures = Vec::new();
    let mut rendered = 0;
    let catalogue = catalogue();
    let total: usize = catalogue.iter().map(|(_, cases, _)| cases.len()).sum();
    println!("{total} cases in the catalogue");
    for (format, cases, read) in catalogue {
        for c in &cases {
            let mut all = vec![("as written", c.clone())];
            all.extend(variants(format, c));
            for (how, v) in all {
                let outcome = check(&v, read).and_then(|_| {
                    let (dir, e) = error_of(&v, read)?;
                    check_render(&v, dir.path(), &e)
                });
                match outcome {
                    Ok(()) => rendered += 1,
                    Err(why) => failures.push(format!("{format}: {} ({how}): {why}", c.what)),
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} renderings failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    println!("{rendered} diagnostics rendered");
}
