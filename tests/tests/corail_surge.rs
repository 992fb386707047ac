//! What the seed's choice of degrees of freedom does to bogie pitch. The Corail
//! (`models/corail.yaml`, Touati et al. 2018's 27 DOF) holds its bogie frames and wheelsets in
//! x; `models/examples/corail_surge.yaml` frees them. The frame's pitch mode is checked against
//! a hand calculation of the frame alone on its springs, with the car body and the wheelsets
//! held (M, K written out below, their eigenvalues computed here):
//!
//! - frame in pitch θ only (x held): K = 4 k1x h² + 4 k1z c² + 2 k2x h_s² + K_g, with the
//!   primary springs' frame points h = h_f − r0 below and ±c from the frame's centre of gravity
//!   and the secondary springs' frame points h_s = h2 − h_f above it: a point (r_x, r_z) of the
//!   frame moves by x + θ r_z longitudinally and −θ r_x − r_z θ²/2 vertically (rotation about y
//!   to second order), so the static loads add K_g = Σ F_z r_z = −(W_c/2) h_s − (W_c/2 + W_f) h
//!   (the car body's half weight pressing down from above, the primary springs carrying it and
//!   the frame from below);
//! - frame in surge x and pitch θ: K = [[4 k1x + 2 k2x, −4 k1x h + 2 k2x h_s], [·, the
//!   above]], M = diag(m_f, I_fy); the pitch mode is the eigenvector dominated by θ.
//!
//! The engine's modes are those of the whole vehicle (car body, both bogies, the damping):
//! the frame pitch mode is compared in undamped natural frequency |λ|/2π, within 1 %, chosen
//! before the comparison: the secondary springs couple the frame to the car body (k2x is 0.3 %
//! of the longitudinal stiffness, the vertical springs sit at the frame's centre and give
//! pitch nothing to first order) and the primary vertical dampers move |λ| by far less.
//! With the wheelsets free in x as well (the shipped variant), the wheelsets' surge on their
//! creep forces joins in; that mode is reported beside the others, not checked by hand.

use engine::stability::linear_modes;
use engine_tests::repo_path;
use nalgebra::{DMatrix, SymmetricEigen};

// ---- models/corail.yaml (the MBV1 substitutes of its Y 32 bogie, lines of that file)
const M_F: f64 = 2615.0; // frame mass [kg]
const I_FY: f64 = 1476.0; // frame pitch inertia [kg m²]
const H_F: f64 = 0.60; // frame CoG above rail [m]
const R0: f64 = 0.445; // wheel radius: the primary springs' frame points are at r0 [m]
const C: f64 = 2.56 / 2.0; // half wheelbase [m]
const H2: f64 = 0.8275; // secondary suspension height above rail [m]
const K1X: f64 = 31.391e6; // primary longitudinal, per axlebox [N/m]
const K1Z: f64 = 1.220e6; // primary vertical, per axlebox [N/m]
const K2X: f64 = 160e3; // secondary longitudinal, per side [N/m]
const M_C: f64 = 32000.0; // car-body mass [kg]
/// Standard gravity (3rd CGPM 1901); the model sets no other.
const G: f64 = 9.80665;

/// The hand frame's pitch frequency [Hz]: pitch alone, or surge and pitch.
fn hand_pitch_hz(surge: bool) -> f64 {
    let h = H_F - R0;
    let hs = H2 - H_F;
    let k_g = -0.5 * M_C * G * hs - (0.5 * M_C + M_F) * G * h;
    let k_theta = 4.0 * K1X * h * h + 4.0 * K1Z * C * C + 2.0 * K2X * hs * hs + k_g;
    if !surge {
        return (k_theta / I_FY).sqrt() / (2.0 * std::f64::consts::PI);
    }
    let kxt = -4.0 * K1X * h + 2.0 * K2X * hs;
    let k = DMatrix::from_row_slice(2, 2, &[4.0 * K1X + 2.0 * K2X, kxt, kxt, k_theta]);
    // mass-normalised: M^-1/2 K M^-1/2
    let s = [1.0 / M_F.sqrt(), 1.0 / I_FY.sqrt()];
    let a = DMatrix::from_fn(2, 2, |i, j| s[i] * k[(i, j)] * s[j]);
    let e = SymmetricEigen::new(a);
    // the eigenvector with the larger pitch component (in physical coordinates)
    let k_pitch = (0..2)
        .max_by(|&p, &q| {
            let r = |m: usize| {
                (e.eigenvectors[(1, m)] * s[1]).abs() / (e.eigenvectors[(0, m)] * s[0]).abs()
            };
            r(p).total_cmp(&r(q))
        })
        .unwrap();
    e.eigenvalues[k_pitch].sqrt() / (2.0 * std::f64::consts::PI)
}

/// The engine's oscillatory modes led by the front frame's pitch: (natural, damped) [Hz].
fn engine_pitch_hz(model: &engine::model::Model) -> Vec<(f64, f64)> {
    let modes = linear_modes(model).unwrap().modes;
    modes
        .iter()
        .filter(|m| {
            m.is_oscillatory()
                && m.participation
                    .first()
                    .is_some_and(|p| p.name.ends_with(".frame.pitch"))
        })
        .map(|m| (m.natural_frequency_hz, m.damped_frequency_hz))
        .collect()
}

fn check(model: &engine::model::Model, surge: bool, what: &str) -> f64 {
    let hand = hand_pitch_hz(surge);
    let eng = engine_pitch_hz(model);
    assert!(!eng.is_empty(), "{what}: no frame pitch mode");
    println!("{what}: hand {hand:.3} Hz, engine (natural, damped) {eng:.3?} Hz");
    for (fn_, _) in &eng {
        assert!(
            (fn_ - hand).abs() < 0.01 * hand,
            "{what}: engine {fn_:.4} Hz against hand {hand:.4} Hz"
        );
    }
    eng[0].0
}

#[test]
fn bogie_pitch_with_and_without_surge_matches_the_hand_frame() {
    let seed = engine::pipeline::load_model(&repo_path("models/corail.yaml"), &[]).unwrap();
    assert_eq!(seed.ndof(), 27);
    let held = check(&seed, false, "27 DOF (frames held in x)");

    let text = std::fs::read_to_string(repo_path("models/corail.yaml")).unwrap();
    let frames_free = text.replace(
        "        position: [x, 0, h_f]\n        free: [y, z, roll, pitch, yaw]",
        "        position: [x, 0, h_f]\n        free: [x, y, z, roll, pitch, yaw]",
    );
    assert_ne!(frames_free, text);
    let m = engine_tests::compile_text(&frames_free).unwrap();
    assert_eq!(m.ndof(), 29);
    let free = check(&m, true, "frames free in x");
    // holding the frames in x stiffens their pitch by the longitudinal springs' 4 k1x h²
    assert!(held > 1.15 * free, "{held} Hz held, {free} Hz free");

    // the shipped variant: frames and wheelsets free in x
    let surge =
        engine::pipeline::load_model(&repo_path("models/examples/corail_surge.yaml"), &[]).unwrap();
    assert_eq!(surge.ndof(), 33);
    let eng = engine_pitch_hz(&surge);
    println!("frames and wheelsets free in x: engine (natural, damped) {eng:.3?} Hz");
    assert!(!eng.is_empty());
}
