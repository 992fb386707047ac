//! Engine core on the shipped vertical-plane car: it stays at its static
//! equilibrium on a perfect track, and its car-body bounce and pitch frequencies (with the
//! bogie modes) match a hand calculation.
//!
//! Hand calculation: by the fore–aft symmetry of MBV1 the undamped vertical-plane motion
//! splits exactly into (i) bounce — car body z with both frames in phase: masses (M, 2 m_b),
//! stiffness [[4 k_s, −4 k_s], [−4 k_s, 4 k_s + 8 k_p]]; (ii) pitch — car body θ with the
//! frames in anti-phase ζ: masses (I, 2 m_b), stiffness [[4 k_s a², 4 k_s a],
//! [4 k_s a, 4 k_s + 8 k_p]]; (iii) frame pitch: ω² = 4 k_p c² / I_b, twice. The pitch
//! stiffnesses carry the geometric stiffness of the springs' static loads (exact rotations,
//! NOTATION.md): Σ F_z r_z over the forces on a body at heights r_z from its centre of
//! gravity, −W (h_c − h_s) for the car body, −(W/2)(h_s − h_b) − (W/2 + W_b)(h_b − r0) per
//! frame.

use engine::simulate::{sample, static_equilibrium};
use engine_tests::{compile_with, repo_path};
use solvers::{Method, Settings};

const M: f64 = 32000.0;
const I: f64 = 1.97e6;
const MB: f64 = 2615.0;
const IB: f64 = 1476.0;
const KS: f64 = 430e3;
const KP: f64 = 1.22e6;
const A: f64 = 9.5;
const C: f64 = 1.28;
// heights above rail [m]: car body, secondary suspension, frame, wheel centre
const H_C: f64 = 1.80;
const H_S: f64 = 0.8275;
const H_B: f64 = 0.60;
const R0: f64 = 0.46;

fn path() -> std::path::PathBuf {
    repo_path("models/examples/vertical_car.yaml")
}

/// Angular frequencies of a 2-DOF system diag(m1, m2), [[k11, k12], [k12, k22]].
fn two_dof(m1: f64, m2: f64, k11: f64, k12: f64, k22: f64) -> [f64; 2] {
    let a = m1 * m2;
    let b = -(k11 * m2 + k22 * m1);
    let c = k11 * k22 - k12 * k12;
    let d = (b * b - 4.0 * a * c).sqrt();
    [((-b - d) / (2.0 * a)).sqrt(), ((-b + d) / (2.0 * a)).sqrt()]
}

#[test]
fn vertical_car_stays_at_static_equilibrium_on_perfect_track() {
    let m = compile_with(&path(), &[]);
    assert_eq!(m.ndof(), 6);
    let eq = static_equilibrium(&m).unwrap();
    let times: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
    let s = sample(&m, &eq.state, &times, Method::Bdf, &Settings::default()).unwrap();
    let n = m.ndof();
    let y_eq = &eq.state;
    let drift = s
        .states
        .iter()
        .flat_map(|y| (0..n).map(move |i| (y[i] - y_eq[i]).abs()))
        .fold(0.0, f64::max);
    println!("largest drift over 10 s: {drift:.2e} (m or rad)");
    assert!(drift < 1e-9, "drift {drift}");
}

#[test]
fn vertical_car_bounce_and_pitch_frequencies_match_hand_calculation() {
    let m = compile_with(&path(), &[("c_primary", "0"), ("c_secondary", "0")]);
    let eq = static_equilibrium(&m).unwrap();
    // eigenvalues of the engine's symbolic Jacobian at the equilibrium
    let ns = m.nstates();
    let mut data = m.data();
    let mut vals = vec![0.0; m.jac_pattern.nnz()];
    m.eval_jacobian(&mut data, 0.0, &eq.state, &mut vals);
    let mut jac = nalgebra::DMatrix::<f64>::zeros(ns, ns);
    for c in 0..ns {
        for k in m.jac_pattern.col_ptr[c]..m.jac_pattern.col_ptr[c + 1] {
            jac[(m.jac_pattern.row_idx[k], c)] = vals[k];
        }
    }
    let mut engine_w: Vec<f64> = jac
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| l.im)
        .collect();
    engine_w.sort_by(f64::total_cmp);

    let bounce = two_dof(M, 2.0 * MB, 4.0 * KS, -4.0 * KS, 4.0 * KS + 8.0 * KP);
    let (w, wb) = (M * m.gravity, MB * m.gravity);
    let kg_carbody = -w * (H_C - H_S);
    let kg_frame = -0.5 * w * (H_S - H_B) - (0.5 * w + wb) * (H_B - R0);
    let pitch = two_dof(
        I,
        2.0 * MB,
        4.0 * KS * A * A + kg_carbody,
        4.0 * KS * A,
        4.0 * KS + 8.0 * KP,
    );
    let frame_pitch = ((4.0 * KP * C * C + kg_frame) / IB).sqrt();
    let mut hand = vec![
        bounce[0],
        bounce[1],
        pitch[0],
        pitch[1],
        frame_pitch,
        frame_pitch,
    ];
    hand.sort_by(f64::total_cmp);
    let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
    println!(
        "car-body bounce {:.4} Hz, pitch {:.4} Hz (hand); engine modes {:?} Hz",
        hz(bounce[0]),
        hz(pitch[0]),
        engine_w
            .iter()
            .map(|w| (hz(*w) * 1e4).round() / 1e4)
            .collect::<Vec<_>>()
    );
    assert_eq!(engine_w.len(), 6);
    for (e, h) in engine_w.iter().zip(&hand) {
        assert!(
            (e - h).abs() < 1e-8 * h,
            "engine {} Hz vs hand {} Hz",
            hz(*e),
            hz(*h)
        );
    }
    // the same bounce frequency is seen in a free-vibration run
    let mut y0 = eq.state.clone();
    y0[0] += 0.01;
    let times: Vec<f64> = (0..=4000).map(|k| k as f64 * 0.005).collect();
    let s = sample(
        &m,
        &y0,
        &times,
        Method::Bdf,
        &Settings {
            rtol: 1e-10,
            atol: 1e-13,
            ..Settings::default()
        },
    )
    .unwrap();
    let z: Vec<f64> = s.channel(0).iter().map(|v| v - eq.state[0]).collect();
    // the bogie-bounce content is small; the crossings follow the car-body bounce
    let c = engine_tests::upward_crossings(&s.times, &z);
    let f = (c.len() - 1) as f64 / (c[c.len() - 1] - c[0]);
    println!("free vibration: {f:.4} Hz");
    assert!(
        (f - hz(bounce[0])).abs() < 0.005 * hz(bounce[0]),
        "{f} vs {}",
        hz(bounce[0])
    );
}
