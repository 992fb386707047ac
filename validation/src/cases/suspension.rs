//! The suspension elements beyond linear springs and dampers — dry friction, tabulated
//! springs and dampers with hysteresis, the air spring — against closed-form mechanics
//! written out here, independently of the engine's elements.
//!
//! - `friction.den_hartog.coulomb_decay` (`models/examples/friction_oscillator.yaml`): a mass
//!   m on a spring k against the slip force F_c, released from rest at y0. Between reversals
//!   the motion is a half cycle of the undamped oscillator about ±δ, δ = F_c / k (the side
//!   that opposes the motion), so successive extrema follow a_{j+1} = −a_j + 2 δ sign(a_j)
//!   until |a| ≤ δ, where the mass sticks, and every half cycle lasts π √(m/k) (J. P. Den
//!   Hartog, *Mechanical Vibrations*, 4th ed., 1956, § 8.2). Checks: the mean decrement per
//!   half cycle against 2 δ and the mean half period against π √(m/k), within 1 % (Dahl's
//!   pre-sliding, F_c / k_s = δ / 1000 per reversal, moves both by about 0.1 %; the extrema
//!   are read from velocity zero crossings of 1 kHz samples, 0.5 ms in 314 ms); the rest
//!   position against the last hand extremum, within 0.1 mm (5 % of the dead band δ).
//! - `friction.den_hartog.hysteresis_curves` (`models/examples/hysteresis_oscillator.yaml`):
//!   the same oscillator as one tabulated element whose loading and unloading curves are
//!   k y ± F_c; the same checks and tolerances.
//! - `friction.dahl.constant_rate` (the friction oscillator with a 10¹² kg mass moving at v0
//!   and no spring): from rest, Dahl's law dF/dt = k_s (v − |v| F / F_c) at constant v > 0
//!   integrates to F = F_c (1 − exp(−k_s v t / F_c)) (Dahl 1968). The friction force at five
//!   times over five slip lengths, within 1e-5 F_c (the mass slows by 5e-10 of v0).
//! - `tabulated.two_stage_spring` (`models/examples/two_stage_spring.yaml`): a mass on a
//!   two-stage spring table (k1 to the compression d1, k2 beyond) and a force–velocity table
//!   of slope c0 around zero. Static compression d1 + (m g − k1 d1) / k2 within 1e-9, and the
//!   oscillation about it, ω = √(k2 / m), ζ = c0 / (2 √(k2 m)), within 1e-6 (the tables are
//!   exactly linear there).
//! - `air_spring.nishimura` (`models/examples/air_spring_mass.yaml`): a mass on an air spring
//!   (area stiffness K_a, bag K_b, reservoir K_r behind the orifice damping c, shear k_h) with
//!   a payload above its preload. The static deflection is the payload's weight over the slow
//!   stiffness K_a + K_b K_r / (K_b + K_r); vertically, m s² z + K_a z + K_b (z − w) = 0 with
//!   c ẇ = K_b (z − w) − K_r w gives the cubic
//!   m c s³ + m (K_b + K_r) s² + c (K_a + K_b) s + K_a (K_b + K_r) + K_b K_r = 0, whose complex
//!   pair is the bounce and whose real root the reservoir's relaxation; laterally
//!   ω² = k_h / m. All within 1e-6 (the same linear model, roots found here by Newton).

use std::f64::consts::PI;

use engine::diag::Error;
use engine::model::Model;
use engine::simulate::{sample, start_state};
use engine::stability::linear_modes;
use solvers::{Method, Settings};

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::repo_path;
use crate::signals::zero_crossings;

/// Standard gravity (3rd CGPM 1901), the engine's default; the models set no other.
const G: f64 = 9.80665;

// ---- models/examples/friction_oscillator.yaml and hysteresis_oscillator.yaml
const M_OSC: f64 = 1000.0;
const K_OSC: f64 = 100e3;
const F_C: f64 = 200.0;
const Y0: f64 = 0.051;

// ---- models/examples/two_stage_spring.yaml
const M_TS: f64 = 1500.0;
const K1: f64 = 200e3;
const K2: f64 = 800e3;
const D1: f64 = 0.04;
const C0: f64 = 20e3;

// ---- models/examples/air_spring_mass.yaml
const M_NOMINAL: f64 = 10000.0;
const PAYLOAD: f64 = 1000.0;
const K_A: f64 = 50e3;
const K_B: f64 = 600e3;
const K_R: f64 = 300e3;
const C_OR: f64 = 30e3;
const K_H: f64 = 150e3;

fn numerical(m: impl Into<String>) -> Error {
    Error::Numerical(m.into())
}

fn compile(rel: &str, set: &[(&str, String)]) -> Result<Model, Error> {
    let mut spec = engine::load::load_model(&repo_path(rel))?;
    for (n, v) in set {
        spec.set_parameter(n, v)?;
    }
    engine::compile::compile(&spec)
}

fn dof(model: &Model, name: &str) -> Result<usize, Error> {
    model
        .dofs
        .iter()
        .position(|d| d.name == name)
        .ok_or_else(|| numerical(format!("no coordinate {name}")))
}

/// Den Hartog's extrema of the Coulomb oscillator from `y0`: every reversal, then the rest
/// position (the last entry).
fn coulomb_extrema(y0: f64, delta: f64) -> Vec<f64> {
    let mut a = vec![y0];
    while a.last().expect("non-empty").abs() > delta {
        let x = *a.last().expect("non-empty");
        a.push(-x + 2.0 * delta * x.signum());
    }
    a
}

fn coulomb_decay(rel: &str) -> Result<Outcome, Error> {
    let m = compile(rel, &[])?;
    let iy = dof(&m, "mass.y")?;
    let n = m.ndof();
    let (y0, _) = start_state(&m)?;
    let t_end = 6.0;
    let times: Vec<f64> = (0..=6000).map(|k| t_end * f64::from(k) / 6000.0).collect();
    let settings = Settings {
        rtol: 1e-8,
        atol: 1e-11,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the oscillator stopped: {f:?}")))?;
    let y: Vec<f64> = s.states.iter().map(|x| x[iy]).collect();
    let v: Vec<f64> = s.states.iter().map(|x| x[n + iy]).collect();
    let delta = F_C / K_OSC;
    let hand = coulomb_extrema(Y0, delta);
    // the sliding reversals: the hand sequence without its start and its rest position
    let reversals = hand.len() - 2;
    let tc = zero_crossings(&s.times, &v);
    if tc.len() < reversals {
        return Err(numerical(format!(
            "{} reversals, Den Hartog predicts {reversals}",
            tc.len()
        )));
    }
    let at = |t: f64| {
        let k = s
            .times
            .partition_point(|&x| x <= t)
            .clamp(1, s.times.len() - 1);
        let w = (t - s.times[k - 1]) / (s.times[k] - s.times[k - 1]);
        y[k - 1] + w * (y[k] - y[k - 1])
    };
    let ext: Vec<f64> = tc[..reversals].iter().map(|&t| at(t)).collect();
    let decrement = (ext[0].abs() - ext[reversals - 1].abs()) / (reversals - 1) as f64;
    let half_period = (tc[reversals - 1] - tc[0]) / (reversals - 1) as f64;
    let rest = *y.last().expect("samples");
    Ok(Outcome::from(vec![
        Check::new(
            "amplitude decrement per half cycle vs 2 F_c / k",
            decrement,
            2.0 * delta,
            Tolerance::Relative(0.01),
            "m",
        )
        .with_note(format!(
            "{reversals} reversals from {:.1} mm to {:.2} mm",
            1e3 * ext[0],
            1e3 * ext[reversals - 1]
        )),
        Check::new(
            "half period between reversals vs π √(m/k)",
            half_period,
            PI * (M_OSC / K_OSC).sqrt(),
            Tolerance::Relative(0.01),
            "s",
        ),
        Check::new(
            "rest position vs Den Hartog's last extremum",
            rest,
            *hand.last().expect("non-empty"),
            Tolerance::Absolute(1e-4),
            "m",
        )
        .with_note(format!("dead band ±{:.1} mm", 1e3 * delta)),
    ]))
}

fn friction_decay() -> Result<Outcome, Error> {
    coulomb_decay("models/examples/friction_oscillator.yaml")
}

fn hysteresis_decay() -> Result<Outcome, Error> {
    coulomb_decay("models/examples/hysteresis_oscillator.yaml")
}

fn dahl_constant_rate() -> Result<Outcome, Error> {
    let (fc, ks, v0) = (1000.0, 1e6, 0.01);
    let set = [
        ("m", "1e12".to_string()),
        ("k", "0".to_string()),
        ("F_c", format!("{fc}")),
        ("k_s", format!("{ks}")),
        ("y0", "0".to_string()),
        ("v0", format!("{v0}")),
    ];
    let m = compile("models/examples/friction_oscillator.yaml", &set)?;
    let k_force = 2 * m.ndof();
    let (y0, _) = start_state(&m)?;
    let slip = fc / (ks * v0);
    let times: Vec<f64> = [0.0, 0.5, 1.0, 2.0, 3.0, 5.0].map(|x| x * slip).to_vec();
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-12,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the stroke stopped: {f:?}")))?;
    let checks: Vec<Check> = times
        .iter()
        .zip(&s.states)
        .skip(1)
        .map(|(&t, x)| {
            Check::new(
                format!("friction force at t = {:.1} F_c / (k_s v0)", t / slip),
                x[k_force],
                fc * (1.0 - (-ks * v0 * t / fc).exp()),
                Tolerance::Absolute(1e-5 * fc),
                "N",
            )
        })
        .collect();
    Ok(Outcome::from(checks))
}

fn two_stage() -> Result<Outcome, Error> {
    let m = compile("models/examples/two_stage_spring.yaml", &[])?;
    let iz = dof(&m, "mass.z")?;
    let lm = linear_modes(&m)?;
    let z = lm.lin.state[iz];
    let mode = lm
        .modes
        .iter()
        .find(|md| md.is_oscillatory())
        .ok_or_else(|| numerical("no oscillatory mode"))?;
    let w = (K2 / M_TS).sqrt();
    Ok(Outcome::from(vec![
        Check::new(
            "static compression vs d1 + (m g − k1 d1) / k2",
            -z,
            D1 + (M_TS * G - K1 * D1) / K2,
            Tolerance::Relative(1e-9),
            "m",
        ),
        Check::new(
            "natural frequency vs √(k2 / m)",
            mode.natural_frequency_hz,
            w / (2.0 * PI),
            Tolerance::Relative(1e-6),
            "Hz",
        ),
        Check::new(
            "damping ratio vs c0 / (2 √(k2 m))",
            mode.damping_ratio,
            C0 / (2.0 * (K2 * M_TS).sqrt()),
            Tolerance::Relative(1e-6),
            "-",
        ),
    ]))
}

/// Roots of the air spring's vertical cubic a3 s³ + a2 s² + a1 s + a0: the real root by
/// Newton from 0 (the polynomial is monotonic there: all coefficients positive), the pair
/// from the deflated quadratic.
fn air_spring_roots(m: f64) -> (f64, (f64, f64)) {
    let a3 = m * C_OR;
    let a2 = m * (K_B + K_R);
    let a1 = C_OR * (K_A + K_B);
    let a0 = K_A * (K_B + K_R) + K_B * K_R;
    let p = |s: f64| ((a3 * s + a2) * s + a1) * s + a0;
    let dp = |s: f64| (3.0 * a3 * s + 2.0 * a2) * s + a1;
    // the real root lies below −a0/a1's neighbourhood; Newton from a bracket's end
    let mut s = -(K_B + K_R) / C_OR;
    for _ in 0..100 {
        let step = p(s) / dp(s);
        s -= step;
        if step.abs() < 1e-15 * s.abs() {
            break;
        }
    }
    // a3 (s − r)(s² + b s + c): b = a2/a3 + r, c = a1/a3 + r b
    let b = a2 / a3 + s;
    let c = a1 / a3 + s * b;
    (s, (b, c))
}

fn air_spring() -> Result<Outcome, Error> {
    let m = compile("models/examples/air_spring_mass.yaml", &[])?;
    let iz = dof(&m, "body.z")?;
    let mass = M_NOMINAL + PAYLOAD;
    let lm = linear_modes(&m)?;
    let k_slow = K_A + K_B * K_R / (K_B + K_R);
    let (real, (b, c)) = air_spring_roots(mass);
    let wn = c.sqrt();
    // the oscillatory mode whose largest participation is the coordinate `name`
    let led_by = |name: &str| {
        lm.modes
            .iter()
            .find(|md| {
                md.is_oscillatory() && md.participation.first().is_some_and(|p| p.name == name)
            })
            .ok_or_else(|| numerical(format!("no oscillatory mode led by {name}")))
    };
    let bounce = led_by("body.z")?;
    let sway = led_by("body.y")?;
    let relax = lm
        .modes
        .iter()
        .filter(|md| !md.is_oscillatory())
        .map(|md| md.eigenvalue.re)
        .min_by(|p, q| (p - real).abs().total_cmp(&(q - real).abs()))
        .ok_or_else(|| numerical("no real mode"))?;
    Ok(Outcome::from(vec![
        Check::new(
            "static deflection under the payload vs its weight / (K_a + K_b K_r / (K_b + K_r))",
            -lm.lin.state[iz],
            PAYLOAD * G / k_slow,
            Tolerance::Relative(1e-9),
            "m",
        ),
        Check::new(
            "bounce natural frequency vs the cubic's complex pair",
            bounce.natural_frequency_hz,
            wn / (2.0 * PI),
            Tolerance::Relative(1e-6),
            "Hz",
        )
        .with_note(format!(
            "between the slow {:.3} Hz and the fast {:.3} Hz of an undamped mass",
            (k_slow / mass).sqrt() / (2.0 * PI),
            ((K_A + K_B) / mass).sqrt() / (2.0 * PI)
        )),
        Check::new(
            "bounce damping ratio vs the cubic's complex pair",
            bounce.damping_ratio,
            b / (2.0 * wn),
            Tolerance::Relative(1e-6),
            "-",
        ),
        Check::new(
            "reservoir relaxation rate vs the cubic's real root",
            relax,
            real,
            Tolerance::Relative(1e-6),
            "1/s",
        ),
        Check::new(
            "lateral frequency vs √(k_h / m)",
            sway.natural_frequency_hz,
            (K_H / mass).sqrt() / (2.0 * PI),
            Tolerance::Relative(1e-6),
            "Hz",
        ),
    ]))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "friction.den_hartog.coulomb_decay",
            "Coulomb oscillator with a Dahl friction element: linear decay and dead band",
            "Den Hartog, Mechanical Vibrations (1956) § 8.2: extrema fall by 2 F_c / k per \
             half cycle at the undamped period",
            friction_decay,
        ),
        Case::new(
            "friction.den_hartog.hysteresis_curves",
            "Coulomb oscillator from a tabulated element's loading and unloading curves",
            "Den Hartog, Mechanical Vibrations (1956) § 8.2, with the curves k y ± F_c",
            hysteresis_decay,
        ),
        Case::new(
            "friction.dahl.constant_rate",
            "Dahl's friction force under a constant sliding rate",
            "Dahl (1968): F = F_c (1 − exp(−k_s v t / F_c))",
            dahl_constant_rate,
        ),
        Case::new(
            "tabulated.two_stage_spring",
            "Two-stage spring and blow-off damper tables: static load and oscillation",
            "analytic: the second stage's slope and the damper's slope at rest",
            two_stage,
        ),
        Case::new(
            "air_spring.nishimura",
            "Air spring with a surge reservoir: static deflection, bounce, relaxation, shear",
            "Oda & Nishimura (1970) air-spring model: the cubic of a mass on it, solved by hand",
            air_spring,
        ),
    ]
}
