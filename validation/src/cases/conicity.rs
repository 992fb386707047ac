//! Analytic cases of contact geometry and equivalent conicity.
//!
//! - `conicity.cone_knife_edge.no_roll`: a pure cone of conicity λ on knife-edge rails through
//!   the engine's contact search: Δr = 2λy exactly, hence tan γe = λ at every amplitude
//!   (Klingel's cone; docs/sources.md \[Klingel 1883\]).
//! - `conicity.cone_knife_edge.roll`: the same with wheelset roll, against the first-order
//!   closed form tan γe = λk/(k(1 + λ²) − λ(r0' + λd)) of the two knife-edge contact
//!   conditions (k: knife-edge distance from the track centre, d: taping-line distance,
//!   r0' = r0 + ρ√(1 + λ²) for a crown of radius ρ; derivation in
//!   `engine/tests/contact_geometry.rs`, `validation/contact_geometry.md` §4). Tolerance: the
//!   neglected second-order terms, relative (ŷ/k)² ≈ 1e-4 at 7 mm, taken as 1e-4 of λ.
//! - `conicity.dead_band_cone`: Δr = 0 for |y| < a0 and a cone outside has the closed-form
//!   harmonic linearisation tan γe = λ/(1 + 2a0/(π(ŷ − a0)))² (free flight across the band
//!   plus two harmonic arcs; `engine::contact::conicity` tests).

use std::f64::consts::PI;

use engine::contact::conicity::{ConicityMethod, DeltaRFunction, equivalent_conicity};
use engine::contact::geometry::{ContactGeometry, ContactSetup, LEFT};
use engine::contact::profile::{RailProfile, WheelProfile};
use engine::contact::table::{ContactTable, LateralGrid};
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};

/// Cone conicity, wheel radius [m], knife-edge crown radius [m].
const LAMBDA: f64 = 0.05;
const R0: f64 = 0.46;
const RHO: f64 = 0.2e-3;

fn cone_on_knife_edge(roll: bool) -> Result<Outcome, Error> {
    let mut setup = ContactSetup::symmetric(
        WheelProfile::cone(LAMBDA, -0.060, 0.060),
        RailProfile::knife_edge(RHO),
        0.0,
        1.435,
        1.360,
        R0,
    );
    // the knife edge is a 0.2 mm crown: resample it finely
    setup.rail_fit.spacing = 2e-6;
    setup.roll = roll;
    let g = ContactGeometry::new(&setup)?;
    let t = ContactTable::compute(&g, &LateralGrid::new(-0.008, 0.008, 2e-4)?)?;
    let expected = if roll {
        let k = g.rails[LEFT].top[0];
        let d = g.taping_line[LEFT];
        let r0e = R0 + RHO * (1.0 + LAMBDA * LAMBDA).sqrt();
        LAMBDA * k / (k * (1.0 + LAMBDA * LAMBDA) - LAMBDA * (r0e + LAMBDA * d))
    } else {
        LAMBDA
    };
    let tolerance = if roll {
        Tolerance::Absolute(1e-4 * LAMBDA)
    } else {
        // exact up to rounding
        Tolerance::Relative(1e-9)
    };
    let mut checks = Vec::new();
    if !roll {
        let worst = (0..t.len())
            .map(|i| (t.delta_r[i] - 2.0 * LAMBDA * t.y[i]).abs())
            .fold(0.0, f64::max);
        checks.push(
            Check::new(
                "max |Δr − 2λy| over y = −8…8 mm",
                worst * 1e3,
                0.0,
                Tolerance::Absolute(1e-9),
                "mm",
            )
            .with_note("exact without roll: rounding only"),
        );
    }
    let amps: Vec<f64> = (1..=35).map(|k| f64::from(k) * 2e-4).collect();
    for p in equivalent_conicity(&t.delta_r_function()?, &amps, ConicityMethod::Harmonic)? {
        checks.push(Check::new(
            format!("tan γe at ŷ = {:.1} mm", p.amplitude * 1e3),
            p.tan_gamma_e,
            expected,
            tolerance,
            "-",
        ));
    }
    let text = if roll {
        format!(
            "with roll the rolling cones have a higher effective conicity: first-order {expected:.5} for λ = {LAMBDA}"
        )
    } else {
        format!(
            "λ = {LAMBDA}, r0 = {R0} m, knife edges of crown radius {} mm",
            RHO * 1e3
        )
    };
    Ok(Outcome::from(checks).with_note(text))
}

fn dead_band_cone() -> Result<Outcome, Error> {
    let (lambda, a0) = (0.25, 1e-3);
    let h = 1e-4;
    let y: Vec<f64> = (0..=200).map(|i| -0.01 + h * f64::from(i)).collect();
    let dr: Vec<f64> = y
        .iter()
        .map(|&v| {
            if v.abs() <= a0 {
                0.0
            } else {
                2.0 * lambda * (v - a0 * v.signum())
            }
        })
        .collect();
    let f = DeltaRFunction::new(y, dr)?;
    let amps: Vec<f64> = (1..=30).map(|k| a0 + f64::from(k) * 2.1e-4).collect();
    let checks = equivalent_conicity(&f, &amps, ConicityMethod::Harmonic)?
        .iter()
        .map(|p| {
            let exact = lambda / (1.0 + 2.0 * a0 / (PI * (p.amplitude - a0))).powi(2);
            Check::new(
                format!("tan γe at ŷ = {:.2} mm", p.amplitude * 1e3),
                p.tan_gamma_e,
                exact,
                // quadrature of the engine's integration method: exact to rounding
                Tolerance::Relative(1e-8),
                "-",
            )
        })
        .collect::<Vec<_>>();
    Ok(Outcome::from(checks).with_note(format!(
        "cone λ = {lambda} outside a dead band |y| < {} mm, Δr sampled every 0.1 mm",
        a0 * 1e3
    )))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "conicity.cone_knife_edge.no_roll",
            "Cone on knife-edge rails, no roll: tan γe = λ at every amplitude",
            "Klingel's cone: Δr = 2λy, tan γe = λ (analytic; Klingel 1883, docs/sources.md)",
            || cone_on_knife_edge(false),
        ),
        Case::new(
            "conicity.cone_knife_edge.roll",
            "Cone on knife-edge rails with roll: first-order closed form",
            "analytic, two knife-edge contact conditions to first order \
             (validation/contact_geometry.md §4)",
            || cone_on_knife_edge(true),
        ),
        Case::new(
            "conicity.dead_band_cone",
            "Dead-band cone: closed-form harmonic linearisation",
            "analytic: tan γe = λ/(1 + 2a0/(π(ŷ − a0)))² (free flight plus two harmonic arcs)",
            dead_band_cone,
        ),
    ]
}
