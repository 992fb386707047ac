//! The engine core on the shipped vertical models, against analytic solutions.
//!
//! - `core.quarter_car.frequencies`: `models/examples/quarter_car.yaml` without damping,
//!   started along each analytic mode shape; the frequency measured from the zero crossings of
//!   a free-vibration run (BDF) against the undamped natural frequencies of the 2-DOF system
//!   det(K − ω²M) = 0 (any vibration text, e.g. Meirovitch, *Fundamentals of Vibrations*,
//!   §5.2), within 0.5 %.
//! - `core.quarter_car.log_decrement`: with damping, started in the car-body bounce mode; the
//!   logarithmic decrement over three periods against δ = 2πσ/ω_d of that mode's analytic
//!   eigenvalue λ = −σ + iω_d, within 1 %.
//! - `core.vertical_car.modes`: `models/examples/vertical_car.yaml` without damping; the
//!   eigenvalues of the engine's symbolic Jacobian at the static equilibrium against the
//!   hand calculation, which MBV1's fore–aft symmetry splits into bounce (car body with both
//!   frames in phase), pitch (car body with the frames in anti-phase) and frame pitch. The
//!   pitch stiffnesses include the geometric stiffness of the springs' static loads: a body
//!   turned by θ lowers a point r_z above its centre of gravity by r_z θ²/2 (exact rotation,
//!   R = Ry(θ)), so the static forces F_z on it at such points add Σ F_z r_z to its pitch
//!   stiffness (the m g h of a body carried by springs below its centre of gravity: car body
//!   −W_c (h_c − h_s); frame −(W_c/2)(h_s − h_f) − (W_c/2 + W_f)(h_f − r0) per bogie, with the
//!   secondary loads pressing down on it from above and the primary carrying it from below).
//! - `core.quarter_car.energy`: undamped, without gravity, over 100 periods of the body
//!   mode: the energy reported by the elements stays constant to 1e-6 (relative).
//!
//! Parameters: Manchester Benchmark Vehicle 1 (Iwnicki 1998, VSD 30(3–4):295–313), as in the
//! model files (Table 1, docs/sources.md \[Iwnicki 1998\]). The analytic values are computed
//! here from those numbers, independently of the engine's assembly.

use std::f64::consts::PI;

use engine::analysis::modes::{compute_modes, second_order_state_matrix};
use engine::diag::Error;
use engine::model::Model;
use engine::simulate::{Samples, sample, static_equilibrium};
use faer::Mat;
use solvers::{Method, Settings};

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::repo_path;

// MBV1 (Iwnicki 1998 Table 1, docs/sources.md): car body 32 t, Iyy 1.97e6 kg m²; bogie frame
// 2615 kg, Iyy 1476 kg m²; primary 1.22 MN/m and 4 kN s/m per axlebox; secondary 430 kN/m and
// 20 kN s/m per side; bogie-centre half-distance 9.5 m; half wheelbase 1.28 m.
const M_CARBODY: f64 = 32000.0;
const I_CARBODY: f64 = 1.97e6;
const M_FRAME: f64 = 2615.0;
const I_FRAME: f64 = 1476.0;
const K_PRIMARY: f64 = 1.22e6;
const C_PRIMARY: f64 = 4e3;
const K_SECONDARY: f64 = 430e3;
const C_SECONDARY: f64 = 20e3;
const A_BOGIE: f64 = 9.5;
const C_WHEELBASE: f64 = 1.28;
// heights above rail [m]: car-body and frame centres of gravity, secondary suspension, wheel
// centre (vertical_car.yaml)
const H_CARBODY: f64 = 1.80;
const H_SECONDARY: f64 = 0.8275;
const H_FRAME: f64 = 0.60;
const R0: f64 = 0.46;

// The quarter car: a quarter of the car body on one secondary spring, half a frame on the two
// axleboxes of one side (quarter_car.yaml).
const MS: f64 = M_CARBODY / 4.0;
const MU: f64 = M_FRAME / 2.0;
const KS: f64 = K_SECONDARY;
const CS: f64 = C_SECONDARY;
const KP: f64 = 2.0 * K_PRIMARY;
const CP: f64 = 2.0 * C_PRIMARY;

fn numerical(e: impl std::fmt::Display) -> Error {
    Error::Numerical(e.to_string())
}

/// Load and compile a shipped model with parameter overrides.
fn compile(rel: &str, set: &[(&str, &str)]) -> Result<Model, Error> {
    let mut spec = engine::load::load_model(&repo_path(rel))?;
    for (n, v) in set {
        spec.set_parameter(n, v)?;
    }
    engine::compile::compile(&spec)
}

/// Index of the coordinate named `name` (e.g. "sprung.z").
fn dof(model: &Model, name: &str) -> Result<usize, Error> {
    (0..model.ndof())
        .find(|&i| model.state_name(i) == name)
        .ok_or_else(|| numerical(format!("{}: no coordinate {name}", model.name)))
}

fn tight() -> Settings {
    Settings {
        rtol: 1e-10,
        atol: 1e-13,
        ..Settings::default()
    }
}

fn run(model: &Model, y0: &[f64], duration: f64, n: usize) -> Result<Samples, Error> {
    let times: Vec<f64> = (0..=n).map(|k| k as f64 * duration / n as f64).collect();
    sample(model, y0, &times, Method::Bdf, &tight()).map_err(numerical)
}

/// Times of upward zero crossings, interpolated linearly between samples.
fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| x[k - 1] < 0.0 && x[k] >= 0.0)
        .map(|k| t[k - 1] + x[k - 1] / (x[k - 1] - x[k]) * (t[k] - t[k - 1]))
        .collect()
}

/// Positive local maxima, refined by the parabola through the three samples around each.
fn maxima(x: &[f64]) -> Vec<f64> {
    (1..x.len().saturating_sub(1))
        .filter(|&k| x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0.0)
        .map(|k| {
            let (a, b, c) = (x[k - 1], x[k], x[k + 1]);
            let den = a - 2.0 * b + c;
            let d = if den == 0.0 { 0.0 } else { 0.5 * (a - c) / den };
            b - 0.25 * (a - c) * d
        })
        .collect()
}

/// Undamped natural angular frequencies of the quarter car with the mode shapes
/// (unsprung/sprung amplitude): det(K − ω²M) = 0, K = [[ks, −ks], [−ks, ks + kp]],
/// M = diag(ms, mu).
fn quarter_car_modes() -> [(f64, f64); 2] {
    let a = MS * MU;
    let b = -(KS * MU + (KS + KP) * MS);
    let c = KS * KP;
    let disc = (b * b - 4.0 * a * c).sqrt();
    [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)].map(|w2| (w2.sqrt(), (KS - w2 * MS) / KS))
}

fn quarter_car_frequencies() -> Result<Outcome, Error> {
    let m = compile(
        "models/examples/quarter_car.yaml",
        &[("c_secondary", "0"), ("c_primary", "0")],
    )?;
    let (zs, zu) = (dof(&m, "sprung.z")?, dof(&m, "unsprung.z")?);
    let eq = static_equilibrium(&m)?;
    let mut checks = Vec::new();
    for ((omega, ratio), name) in quarter_car_modes()
        .into_iter()
        .zip(["car-body bounce", "wheel hop"])
    {
        let f = omega / (2.0 * PI);
        // a 10 mm offset along the mode shape: a single-frequency free vibration
        let mut y0 = eq.state.clone();
        y0[zs] += 0.01;
        y0[zu] += 0.01 * ratio;
        let s = run(&m, &y0, 20.0 / f, 4000)?;
        let z: Vec<f64> = s.states.iter().map(|y| y[zs] - eq.state[zs]).collect();
        let c = upward_crossings(&s.times, &z);
        if c.len() < 2 {
            return Err(numerical(format!("{name}: {} zero crossings", c.len())));
        }
        let measured = (c.len() - 1) as f64 / (c[c.len() - 1] - c[0]);
        checks.push(
            Check::new(
                format!("{name} frequency (free vibration)"),
                measured,
                f,
                Tolerance::Relative(0.005),
                "Hz",
            )
            .with_note(format!("{} zero crossings over 20 periods", c.len())),
        );
    }
    Ok(Outcome::from(checks).with_note(
        "quarter of MBV1: 8000 kg on 430 kN/m over 1307.5 kg on 2 × 1.22 MN/m, undamped",
    ))
}

fn quarter_car_log_decrement() -> Result<Outcome, Error> {
    let m = compile("models/examples/quarter_car.yaml", &[])?;
    let (zs, zu) = (dof(&m, "sprung.z")?, dof(&m, "unsprung.z")?);
    let eq = static_equilibrium(&m)?;
    // the analytic damped modes of M q'' + C q' + K q = 0, q = [zs, zu]
    let mass = Mat::from_fn(2, 2, |i, j| {
        if i != j {
            0.0
        } else if i == 0 {
            MS
        } else {
            MU
        }
    });
    let stiff = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => KS,
        (1, 1) => KS + KP,
        _ => -KS,
    });
    let damp = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => CS,
        (1, 1) => CS + CP,
        _ => -CS,
    });
    let a = second_order_state_matrix(mass.as_ref(), damp.as_ref(), stiff.as_ref())?;
    let names: Vec<String> = ["zs", "zu", "vs", "vu"].map(String::from).to_vec();
    let modes = compute_modes(a.as_ref(), &names)?;
    // car-body bounce: the oscillatory mode of lowest frequency
    let bounce = modes
        .iter()
        .filter(|md| md.is_oscillatory())
        .min_by(|p, q| p.damped_frequency_hz.total_cmp(&q.damped_frequency_hz))
        .ok_or_else(|| numerical("no oscillatory mode"))?;
    let (sigma, wd) = (-bounce.eigenvalue.re, bounce.eigenvalue.im);
    let delta = 2.0 * PI * sigma / wd;
    // start in that mode alone: x0 = Re(v e^{−i arg v_zs}) scaled to 10 mm
    let v = &bounce.shape;
    let rot = v[0].conj() / v[0].norm();
    let scale = 0.01 / v[0].norm();
    let mut y0 = eq.state.clone();
    let (vs, vu) = (m.ndof() + zs, m.ndof() + zu);
    for (state, k) in [(zs, 0), (zu, 1), (vs, 2), (vu, 3)] {
        y0[state] += (v[k] * rot).re * scale;
    }
    let s = run(&m, &y0, 6.0 * 2.0 * PI / wd, 3000)?;
    let z: Vec<f64> = s.states.iter().map(|y| y[zs] - eq.state[zs]).collect();
    let p = maxima(&z);
    if p.len() < 4 {
        return Err(numerical(format!("{} maxima in 6 periods", p.len())));
    }
    let measured = (p[0] / p[3]).ln() / 3.0;
    Ok(Outcome::from(vec![
        Check::new(
            "car-body bounce logarithmic decrement (free vibration, 3 periods)",
            measured,
            delta,
            Tolerance::Relative(0.01),
            "-",
        )
        .with_note(format!(
            "analytic mode: {:.4} Hz damped, ζ = {:.4}",
            wd / (2.0 * PI),
            bounce.damping_ratio
        )),
    ])
    .with_note("quarter of MBV1 with its dampers: 20 kN s/m secondary, 2 × 4 kN s/m primary"))
}

/// Angular frequencies of a 2-DOF system diag(m1, m2), [[k11, k12], [k12, k22]].
pub(crate) fn two_dof(m1: f64, m2: f64, k11: f64, k12: f64, k22: f64) -> [f64; 2] {
    let a = m1 * m2;
    let b = -(k11 * m2 + k22 * m1);
    let c = k11 * k22 - k12 * k12;
    let d = (b * b - 4.0 * a * c).sqrt();
    [((-b - d) / (2.0 * a)).sqrt(), ((-b + d) / (2.0 * a)).sqrt()]
}

fn vertical_car_modes() -> Result<Outcome, Error> {
    let m = compile(
        "models/examples/vertical_car.yaml",
        &[("c_primary", "0"), ("c_secondary", "0")],
    )?;
    let eq = static_equilibrium(&m)?;
    // the engine's symbolic Jacobian at the equilibrium, as a dense state matrix
    let ns = m.nstates();
    let mut data = m.data();
    let mut vals = vec![0.0; m.jac_pattern.nnz()];
    m.eval_jacobian(&mut data, 0.0, &eq.state, &mut vals);
    let mut a = Mat::<f64>::zeros(ns, ns);
    let p = &m.jac_pattern;
    for c in 0..ns {
        for k in p.col_ptr[c]..p.col_ptr[c + 1] {
            a[(p.row_idx[k], c)] = vals[k];
        }
    }
    let names: Vec<String> = (0..ns).map(|i| m.state_name(i)).collect();
    let mut engine_w: Vec<f64> = compute_modes(a.as_ref(), &names)?
        .iter()
        .filter(|md| md.is_oscillatory())
        .map(|md| 2.0 * PI * md.damped_frequency_hz)
        .collect();
    engine_w.sort_by(f64::total_cmp);

    // hand calculation (module header): per bogie 2 k_s over the car body, 4 k_p under the frame
    let (ks4, kp8) = (4.0 * K_SECONDARY, 8.0 * K_PRIMARY);
    let bounce = two_dof(M_CARBODY, 2.0 * M_FRAME, ks4, -ks4, ks4 + kp8);
    // geometric stiffness of the static loads (module header); the model's gravity
    let (w_c, w_f) = (M_CARBODY * m.gravity, M_FRAME * m.gravity);
    let kg_carbody = -w_c * (H_CARBODY - H_SECONDARY);
    let kg_frame = -0.5 * w_c * (H_SECONDARY - H_FRAME) - (0.5 * w_c + w_f) * (H_FRAME - R0);
    let pitch = two_dof(
        I_CARBODY,
        2.0 * M_FRAME,
        ks4 * A_BOGIE * A_BOGIE + kg_carbody,
        ks4 * A_BOGIE,
        ks4 + kp8,
    );
    let frame_pitch = ((4.0 * K_PRIMARY * C_WHEELBASE * C_WHEELBASE + kg_frame) / I_FRAME).sqrt();
    let mut hand = [
        (bounce[0], "car-body bounce"),
        (bounce[1], "bogie bounce, in phase"),
        (pitch[0], "car-body pitch"),
        (pitch[1], "bogie bounce, anti-phase"),
        (frame_pitch, "bogie-frame pitch (1st)"),
        (frame_pitch, "bogie-frame pitch (2nd)"),
    ];
    hand.sort_by(|p, q| p.0.total_cmp(&q.0));
    if engine_w.len() != hand.len() {
        return Err(numerical(format!(
            "{} oscillatory modes, the hand calculation has {}",
            engine_w.len(),
            hand.len()
        )));
    }
    let checks = engine_w
        .iter()
        .zip(&hand)
        .map(|(e, (h, name))| {
            Check::new(
                format!("{name} frequency (eigenvalue)"),
                e / (2.0 * PI),
                h / (2.0 * PI),
                // the same linear model: agreement to the eigensolver's precision
                Tolerance::Relative(1e-8),
                "Hz",
            )
        })
        .collect::<Vec<_>>();
    Ok(Outcome::from(checks)
        .with_note("MBV1 in the vertical plane, undamped, linearised at the static equilibrium"))
}

fn quarter_car_energy() -> Result<Outcome, Error> {
    let mut spec = engine::load::load_model(&repo_path("models/examples/quarter_car.yaml"))?;
    spec.set_parameter("c_secondary", "0")?;
    spec.set_parameter("c_primary", "0")?;
    spec.gravity = Some(engine::spec::ExprSrc::synthetic("0"));
    let m = engine::compile::compile(&spec)?;
    let zs = dof(&m, "sprung.z")?;
    let period = 2.0 * PI / quarter_car_modes()[0].0;
    let mut y0 = vec![0.0; m.nstates()];
    y0[zs] = 0.01;
    let times: Vec<f64> = (0..=2000)
        .map(|k| f64::from(k) * 100.0 * period / 2000.0)
        .collect();
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-14,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings).map_err(numerical)?;
    let energy = crate::signals::total_energy(&m, &s.states);
    let worst = energy
        .iter()
        .map(|e| ((e - energy[0]) / energy[0]).abs())
        .fold(0.0, f64::max);
    Ok(Outcome::from(vec![
        Check::new(
            "largest relative energy drift over 100 periods",
            worst,
            0.0,
            Tolerance::Absolute(1e-6),
            "-",
        )
        .with_note("BDF at rtol 1e-10; its numerical dissipation is the drift"),
    ]))
}

pub fn cases() -> Vec<Case> {
    let mbv1 = "Manchester Benchmark Vehicle 1 (Iwnicki 1998, VSD 30(3–4):295–313), \
                Table 1; docs/sources.md [Iwnicki 1998]";
    vec![
        Case::new(
            "core.quarter_car.frequencies",
            "Quarter car: undamped natural frequencies against the analytic 2-DOF solution",
            format!("analytic det(K − ω²M) = 0; {mbv1}"),
            quarter_car_frequencies,
        ),
        Case::new(
            "core.quarter_car.log_decrement",
            "Quarter car: logarithmic decrement of the car-body bounce",
            format!("analytic damped eigenvalue, δ = 2πσ/ω_d; {mbv1}"),
            quarter_car_log_decrement,
        ),
        Case::new(
            "core.vertical_car.modes",
            "Vertical car: bounce, pitch and bogie modes against the hand calculation",
            format!("hand calculation by fore–aft symmetry; {mbv1}"),
            vertical_car_modes,
        ),
        Case::new(
            "core.quarter_car.energy",
            "Quarter car: energy conservation of an undamped, unforced run",
            "analytic: d(T + V)/dt = 0 without damping and forcing; relative drift within 1e-6",
            quarter_car_energy,
        ),
    ]
}
