//! A model runs over a track record file and over a generated track: the wheelset's
//! prescribed vertical follows the record's mean level at the wheelset's position, and a sprung
//! mass on it responds.

use engine::simulate::{sample, start_state};
use engine_tests::{compile_text, repo_path};
use solvers::{Method, Settings as SolverSettings};

const V: f64 = 25.0;

fn model(track: &str) -> String {
    format!(
        r"
name: track_follower
speed: {V}
bodies:
  - {{name: ws, mass: 1500, position: [2.0, 0, 0.46], prescribed: {{z: track}}}}
  - {{name: frame, mass: 2600, position: [2.0, 0, 0.8], free: [z]}}
elements:
  - {{name: primary, type: spring_damper, from: ws, to: frame,
     stiffness: [0, 0, 2.4e6], damping: [0, 0, 8e3]}}
outputs:
  - {{body: ws, quantity: displacement, direction: z}}
  - {{body: frame, quantity: displacement, direction: z}}
track:
{track}
simulation: {{duration: 2, output_rate: 100, integrator: bdf, rtol: 1e-8, atol: 1e-10}}
"
    )
}

fn run(text: &str) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let m = compile_text(text).unwrap_or_else(|e| panic!("{}", e.render()));
    let (y0, _) = start_state(&m).unwrap();
    let times: Vec<f64> = (0..=200).map(|k| f64::from(k) * 0.01).collect();
    let s = sample(
        &m,
        &y0,
        &times,
        Method::Bdf,
        &SolverSettings {
            rtol: 1e-8,
            atol: 1e-10,
            ..SolverSettings::default()
        },
    )
    .unwrap_or_else(|f| panic!("{f:?}"));
    (s.times.clone(), s.channel(0), s.channel(1))
}

#[test]
fn wheelset_follows_a_record_file_at_its_nodes() {
    let record = repo_path("models/tracks/german_high_200m_seed1.csv");
    let text = model(&format!(
        "  record: {}\n  start: 10\n  taper: 0\n  run_in: 0",
        record.display()
    ));
    let (t, z_ws, z_frame) = run(&text);
    // the record's mean level [m] at each node, read independently of the engine
    let csv = std::fs::read_to_string(&record).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("distance"))
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let mut compared = 0;
    for (k, &tk) in t.iter().enumerate() {
        // the wheelset at x = 2 m samples s = start + V t + x; V t lands on the 0.25 m nodes
        let s = 10.0 + V * tk + 2.0;
        let i = (s / 0.25).round() as usize;
        assert!((rows[i][0] - s).abs() < 1e-9);
        let level = 0.5 * (rows[i][1] + rows[i][2]) * 1e-3;
        assert!(
            (z_ws[k] - level).abs() < 1e-9,
            "t = {tk}: wheelset z {} vs record level {level}",
            z_ws[k]
        );
        compared += 1;
    }
    assert_eq!(compared, 201);
    // the frame is excited: it moves by a fraction of the level's spread
    let spread = |x: &[f64]| {
        x.iter().copied().fold(f64::MIN, f64::max) - x.iter().copied().fold(f64::MAX, f64::min)
    };
    assert!(
        spread(&z_frame) > 0.1 * spread(&z_ws),
        "frame does not respond"
    );
}

#[test]
fn a_generated_track_is_reproducible_and_excites_the_model() {
    let text =
        model("  spectrum: german-low\n  seed: 3\n  length: 200\n  band: [3, 70]\n  start: 20");
    let (_, a_ws, a_frame) = run(&text);
    let (_, b_ws, _) = run(&text);
    assert_eq!(a_ws, b_ws, "same seed, same track");
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    // German low, 3–70 m: level irregularities of the order of a millimetre
    assert!(rms(&a_ws) > 1e-5 && rms(&a_ws) < 1e-2, "rms {}", rms(&a_ws));
    assert!(rms(&a_frame) > 0.0);
    let other =
        model("  spectrum: german-low\n  seed: 4\n  length: 200\n  band: [3, 70]\n  start: 20");
    let (_, c_ws, _) = run(&other);
    assert_ne!(a_ws, c_ws, "another seed, another track");
}
