//! Exact rotations against analytic mechanics: the geometric stiffness of static loads on
//! rotated bodies, large rotations, and the gyroscopic couple (NOTATION.md, body coordinates
//! and kinematics; spinning bodies). The references are written out here from first
//! principles, independently of the engine's assembly.
//!
//! - `kinematics.pendulum.compound`, `kinematics.pendulum.inverted`
//!   (`models/examples/pendulum.yaml`): a bob of mass m and roll inertia J on a stiff
//!   three-axis pivot spring k at a point s L above its centre of gravity (s = +1 hanging,
//!   −1 standing on it, held by a roll spring k_r). Rotated by φ, that point moves sideways by
//!   −s L sin φ and rises by s L (cos φ − 1), so with the static load m g of the pivot, the
//!   potential is ½ k (y − s L φ)² + ½ (k_r + s m g L) φ² to second order: M = diag(m, J),
//!   K = [[k, −k s L], [−k s L, k L² + k_r + s m g L]]. The engine's sway frequency (its
//!   linearisation at the static equilibrium) against the lower eigenvalue of that matrix
//!   pair (1e-6, the same model), and against the compound pendulum on a rigid pin,
//!   ω² = (s m g L + k_r)/(J + m L²) (any mechanics text), within 1e-4: the pivot's
//!   flexibility shifts it by about ω²/ω_pivot² ≈ 2e-5.
//! - `kinematics.pendulum.large_swing`: the bob released from 60° without damping, over five
//!   periods (BDF, rtol 1e-10): the period from the zero crossings of the roll against the
//!   exact period of a rigid compound pendulum, T = 4 √((J + m L²)/(m g L)) K(sin(θ0/2)) with K
//!   the complete elliptic integral of the first kind (by the arithmetic–geometric mean,
//!   Abramowitz & Stegun 17.6), within 1e-4; and the total energy (kinetic, springs,
//!   gravity) constant within 1e-6 of the swing's energy m g L (1 − cos θ0).
//! - `kinematics.sway.mbv1` (`models/examples/sway.yaml`): the MBV1 car body on its four
//!   secondary springs (lateral k_y, vertical k_z per spring, b from the centre line, h below
//!   the centre of gravity) over fixed bogies: the two-degree-of-freedom sway model
//!   M = diag(m, J_x), K = [[4 k_y, 4 k_y h], [4 k_y h, 4 k_y h² + 4 k_z b² − m g h]], whose
//!   eigenvalues are the lower and upper sway (Wickens 2003; Garg & Dukkipati 1984; the m g h
//!   term from the static load of springs below the centre of gravity). Within 1e-6 for the
//!   engine's exact rotations; the engine's first-order rotations
//!   (`Kinematics::Linear`) against the same matrices without −m g h, also within 1e-6.
//! - `kinematics.gyroscopic.resal` (`models/examples/gyroscope.yaml`): a wheelset spinning at Ω
//!   with spin inertia I_y, yawed at the constant rate r and free in roll against a roll
//!   spring k_r with a damper. Its angular momentum I_y Ω along the axle turns at r; Resal's
//!   theorem gives the moment I_y Ω r cos φ about the roll axis, balanced in the steady state
//!   by k_r φ. The roll after 3 s (the transient decays as e^{−13 t}) against I_y Ω r / k_r,
//!   within 1e-5 (cos φ ≈ 1 − 6e-7 here).

use std::f64::consts::PI;

use engine::diag::Error;
use engine::mechanics::Kinematics;
use engine::model::Model;
use engine::simulate::{sample, start_state};
use engine::stability::linear_modes;
use solvers::{Method, Settings};

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::repo_path;
use crate::signals::{total_energy, zero_crossings};

/// Standard gravity (3rd CGPM 1901), the engine's default; the models set no other.
const G: f64 = 9.80665;

// ---- models/examples/pendulum.yaml
const M_BOB: f64 = 100.0;
const J_BOB: f64 = 2.0;
const L_PIVOT: f64 = 0.5;
const K_PIVOT: f64 = 1e8;

// ---- models/examples/sway.yaml (MBV1, Iwnicki 1998 Table 1)
const M_C: f64 = 32000.0;
const J_C: f64 = 56800.0;
const H_SWAY: f64 = 1.80 - 0.8275;
const B2: f64 = 1.0;
const K2Y: f64 = 160e3;
const K2Z: f64 = 430e3;

// ---- models/examples/gyroscope.yaml
const I_Y: f64 = 112.0;
const OMEGA: f64 = 100.0;
const R_YAW: f64 = 0.1;
const K_ROLL: f64 = 1e6;

fn numerical(m: impl Into<String>) -> Error {
    Error::Numerical(m.into())
}

fn compile(rel: &str, set: &[(&str, &str)], kinematics: Kinematics) -> Result<Model, Error> {
    let mut spec = engine::load::load_model(&repo_path(rel))?;
    for (n, v) in set {
        spec.set_parameter(n, v)?;
    }
    spec.kinematics = kinematics;
    engine::compile::compile(&spec)
}

/// Natural frequencies [Hz] of M = diag(m1, m2), K = [[k11, k12], [k12, k22]], ascending.
fn two_dof_hz(m1: f64, m2: f64, k11: f64, k12: f64, k22: f64) -> [f64; 2] {
    super::core::two_dof(m1, m2, k11, k12, k22).map(|w| w / (2.0 * PI))
}

/// The engine's oscillatory natural frequencies [Hz], ascending, with their two largest
/// participations.
fn engine_modes(model: &Model) -> Result<Vec<(f64, String)>, Error> {
    let modes = linear_modes(model)?.modes;
    let mut out: Vec<(f64, String)> = modes
        .iter()
        .filter(|m| m.is_oscillatory())
        .map(|m| {
            let names: Vec<&str> = m
                .participation
                .iter()
                .take(2)
                .map(|p| p.name.as_str())
                .collect();
            (m.natural_frequency_hz, names.join(", "))
        })
        .collect();
    out.sort_by(|p, q| p.0.total_cmp(&q.0));
    Ok(out)
}

fn pendulum_case(side: f64, k_roll: f64) -> Result<Outcome, Error> {
    let set = [
        ("side", &*format!("{side}")),
        ("k_roll", &*format!("{k_roll}")),
    ];
    let m = compile("models/examples/pendulum.yaml", &set, Kinematics::Exact)?;
    let modes = engine_modes(&m)?;
    let (f_engine, shape) = modes
        .first()
        .cloned()
        .ok_or_else(|| numerical("the pendulum has no oscillatory mode"))?;
    let l = side * L_PIVOT;
    let hand = two_dof_hz(
        M_BOB,
        J_BOB,
        K_PIVOT,
        -K_PIVOT * l,
        K_PIVOT * L_PIVOT * L_PIVOT + k_roll + M_BOB * G * l,
    )[0];
    let pin = ((M_BOB * G * l + k_roll) / (J_BOB + M_BOB * L_PIVOT * L_PIVOT)).sqrt() / (2.0 * PI);
    Ok(Outcome::from(vec![
        Check::new(
            "sway frequency vs the 2-DOF pendulum on its pivot spring",
            f_engine,
            hand,
            Tolerance::Relative(1e-6),
            "Hz",
        )
        .with_note(format!("engine mode: {shape}")),
        Check::new(
            "sway frequency vs the compound pendulum on a rigid pin",
            f_engine,
            pin,
            Tolerance::Relative(1e-4),
            "Hz",
        ),
    ]))
}

fn compound() -> Result<Outcome, Error> {
    pendulum_case(1.0, 0.0)
}

fn inverted() -> Result<Outcome, Error> {
    // a roll spring of three times the toppling moment m g L holds it up (twice would give
    // the hanging pendulum's frequency again)
    pendulum_case(-1.0, 3.0 * M_BOB * G * L_PIVOT)
}

/// The complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        a = an;
        b = bn;
    }
    PI / (2.0 * a)
}

fn large_swing() -> Result<Outcome, Error> {
    let theta0 = PI / 3.0;
    let m = compile(
        "models/examples/pendulum.yaml",
        &[("phi0", &format!("{theta0:.17}"))],
        Kinematics::Exact,
    )?;
    let ip = J_BOB + M_BOB * L_PIVOT * L_PIVOT;
    let period = 4.0 * (ip / (M_BOB * G * L_PIVOT)).sqrt() * elliptic_k((theta0 / 2.0).sin());
    let (y0, _) = start_state(&m)?;
    let iroll = m
        .dofs
        .iter()
        .position(|d| d.name == "bob.roll")
        .ok_or_else(|| numerical("no bob.roll"))?;
    let n = 4000;
    let times: Vec<f64> = (0..=n)
        .map(|k| 5.0 * period * f64::from(k) / f64::from(n))
        .collect();
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-13,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the large swing stopped: {f:?}")))?;
    let roll: Vec<f64> = s.states.iter().map(|y| y[iroll]).collect();
    let crossings = zero_crossings(&s.times, &roll);
    if crossings.len() < 4 {
        return Err(numerical(format!(
            "{} zero crossings in five periods",
            crossings.len()
        )));
    }
    let measured =
        2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let energy = total_energy(&m, &s.states);
    let swing = M_BOB * G * L_PIVOT * (1.0 - theta0.cos());
    let drift = energy
        .iter()
        .map(|e| (e - energy[0]).abs())
        .fold(0.0, f64::max)
        / swing;
    Ok(Outcome::from(vec![
        Check::new(
            "period of a 60° swing vs the rigid compound pendulum (elliptic integral)",
            measured,
            period,
            Tolerance::Relative(1e-4),
            "s",
        )
        .with_note(format!(
            "{} zero crossings; the small-swing period is {:.5} s",
            crossings.len(),
            2.0 * PI * (ip / (M_BOB * G * L_PIVOT)).sqrt()
        )),
        Check::new(
            "largest energy drift over five periods / m g L (1 − cos θ0)",
            drift,
            0.0,
            Tolerance::Absolute(1e-6),
            "-",
        )
        .with_note("BDF at rtol 1e-10 without damping; its numerical dissipation is the drift"),
    ]))
}

fn sway() -> Result<Outcome, Error> {
    let mut checks = Vec::new();
    let (ky, kz, h) = (4.0 * K2Y, 4.0 * K2Z, H_SWAY);
    for (kinematics, gravity_term) in [(Kinematics::Exact, true), (Kinematics::Linear, false)] {
        let m = compile("models/examples/sway.yaml", &[], kinematics)?;
        let modes = engine_modes(&m)?;
        let sway: Vec<&(f64, String)> = modes
            .iter()
            .filter(|(_, shape)| shape.contains("carbody.roll") || shape.contains("carbody.y"))
            .collect();
        if sway.len() < 2 {
            return Err(numerical(format!("{kinematics:?}: sway modes {modes:?}")));
        }
        let kg = if gravity_term { -M_C * G * h } else { 0.0 };
        let hand = two_dof_hz(M_C, J_C, ky, ky * h, ky * h * h + kz * B2 * B2 + kg);
        let what = if gravity_term {
            "exact rotations vs the sway model with −m g h"
        } else {
            "first-order rotations vs the sway model without −m g h"
        };
        for (k, name) in ["lower sway", "upper sway"].into_iter().enumerate() {
            checks.push(
                Check::new(
                    format!("{name}: {what}"),
                    sway[k].0,
                    hand[k],
                    Tolerance::Relative(1e-6),
                    "Hz",
                )
                .with_note(format!("engine mode: {}", sway[k].1)),
            );
        }
    }
    let with = two_dof_hz(
        M_C,
        J_C,
        ky,
        ky * h,
        ky * h * h + kz * B2 * B2 - M_C * G * h,
    );
    let without = two_dof_hz(M_C, J_C, ky, ky * h, ky * h * h + kz * B2 * B2);
    Ok(Outcome::from(checks).with_note(format!(
        "the car body's weight on springs {h:.4} m below its centre of gravity lowers the sway \
         by {:.1} % (lower) and {:.1} % (upper)",
        100.0 * (1.0 - with[0] / without[0]),
        100.0 * (1.0 - with[1] / without[1])
    )))
}

fn gyroscopic() -> Result<Outcome, Error> {
    let m = compile("models/examples/gyroscope.yaml", &[], Kinematics::Exact)?;
    let (y0, _) = start_state(&m)?;
    let times = [0.0, 3.0];
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-14,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the gyroscope stopped: {f:?}")))?;
    let iroll = m
        .dofs
        .iter()
        .position(|d| d.name == "ws.roll")
        .ok_or_else(|| numerical("no ws.roll"))?;
    let phi = s.states[1][iroll];
    Ok(Outcome::from(vec![
        Check::new(
            "steady roll under the yaw rate vs I_y Ω r / k_roll",
            phi,
            I_Y * OMEGA * R_YAW / K_ROLL,
            Tolerance::Relative(1e-5),
            "rad",
        )
        .with_note(
            "positive: the couple I_y Ω ψ̇ turns the spinning axle towards +roll (NOTATION.md)",
        ),
    ]))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "kinematics.pendulum.compound",
            "Compound pendulum on a stiff pivot spring: sway frequency with the m g L term",
            "analytic: the 2-DOF pendulum on its pivot spring and the compound pendulum on a \
             rigid pin (ω² = m g L / (J + m L²))",
            compound,
        ),
        Case::new(
            "kinematics.pendulum.inverted",
            "Inverted pendulum on a pivot spring held by a roll spring: sway frequency with −m g L",
            "analytic: ω² = (k_r − m g L) / (J + m L²) on a rigid pin, and the 2-DOF model on \
             its pivot spring",
            inverted,
        ),
        Case::new(
            "kinematics.pendulum.large_swing",
            "Compound pendulum released from 60°: period and energy over five swings",
            "analytic: T = 4 √(I_p / (m g L)) K(sin(θ0/2)), K by the arithmetic–geometric mean \
             (Abramowitz & Stegun 1964, 17.6); energy conservation",
            large_swing,
        ),
        Case::new(
            "kinematics.sway.mbv1",
            "MBV1 car body on its secondary suspension: lower and upper sway with the gravity term",
            "the 2-DOF sway model with −m g h (Wickens 2003; Garg & Dukkipati 1984); \
             Manchester Benchmark Vehicle 1 (Iwnicki 1998, Table 1)",
            sway,
        ),
        Case::new(
            "kinematics.gyroscopic.resal",
            "Gyroscopic couple of a spinning wheelset under a yaw rate: I_y Ω ψ̇",
            "Resal's theorem: the moment that turns the angular momentum I_y Ω about the yaw \
             axis at the rate r is I_y Ω r (any rigid-body text); MBV1 wheelset inertias",
            gyroscopic,
        ),
    ]
}
