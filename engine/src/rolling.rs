//! Rolling consistency: a wheelset on a perfect track rolls without longitudinal creep.
//!
//! At the static equilibrium on the ideal track (no irregularities, no cant, tangent) every
//! wheel rolls at `V − Ω r`, `r` the rolling radius of its contact. A spin `Ω` that does not
//! match the contact's rolling radius leaves a constant longitudinal creepage
//! `ξx = 1 − Ω r / V` (NOTATION.md, contact mechanics), which unsaturated Kalker creep turns
//! into a constant longitudinal force of `f11 ξx` per wheel: a static yaw couple on the
//! wheelset that shifts its yaw dynamics and the linear critical speed. A creep force on a
//! perfect track is a modelling error, so [`static_creep_warnings`] names every wheel that
//! carries one.

use crate::diag::Diagnostic;
use crate::model::Model;
use crate::simulate::static_equilibrium;

/// A longitudinal creepage above this at the static equilibrium on the ideal track is worth a
/// warning: the centred S1002/54E1 contact rolls 0.08 mm below its taping-line radius, which
/// gives 1.8e-4; numerical noise of the equilibrium is below 1e-10.
pub const CREEPAGE_LIMIT: f64 = 1e-5;
/// A longitudinal creep force above this fraction of the wheel load is worth a warning
/// (independent of the creep law's stiffness, for saturated laws).
pub const FORCE_FRACTION_LIMIT: f64 = 0.01;

/// Warnings for the wheels that carry longitudinal creep at the static equilibrium on the
/// ideal track, located at their wheel–rail element. None when the model has no wheel–rail
/// element or no equilibrium (the run then reports the failure itself).
pub fn static_creep_warnings(model: &Model) -> Vec<Diagnostic> {
    let wheel_rails: Vec<usize> = (0..model.elements.len())
        .filter(|&i| model.elements[i].element.spins_body().is_some())
        .collect();
    if wheel_rails.is_empty() {
        return Vec::new();
    }
    let ideal = model.on_ideal_track();
    let m = ideal.as_ref().unwrap_or(model);
    let Ok(eq) = static_equilibrium(m) else {
        return Vec::new();
    };
    let value = |e: usize, name: &str| {
        m.elements[e]
            .emitted
            .channels
            .iter()
            .find(|c| c.name == name)
            .map(|c| m.graph.eval(c.node, &eq.state, 0.0))
    };
    let mut out = Vec::new();
    for e in wheel_rails {
        let entry = &m.elements[e];
        let Some((body, spin)) = entry.element.spins_body() else {
            continue;
        };
        // both wheels in one warning: the larger creepage and force
        let mut worst: Option<(f64, f64, f64)> = None;
        for side in ["left", "right"] {
            let (Some(xi), Some(fx), Some(n)) = (
                value(e, &format!("{side}.xi_x")),
                value(e, &format!("{side}.Fx")),
                value(e, &format!("{side}.N")),
            ) else {
                continue;
            };
            let fraction = if n > 0.0 { fx.abs() / n } else { 0.0 };
            if (xi.abs() > CREEPAGE_LIMIT || fraction > FORCE_FRACTION_LIMIT)
                && worst.is_none_or(|(w, _, _)| xi.abs() > w.abs())
            {
                worst = Some((xi, fx, fraction));
            }
        }
        if let Some((xi, fx, fraction)) = worst {
            // ξx = 1 − Ω r / V: the radius the contact rolls on
            let r_spin = model.speed / spin;
            let r_contact = (1.0 - xi) * r_spin;
            out.push(Diagnostic::new(
                entry.loc.clone(),
                format!(
                    "wheel_rail '{}' carries longitudinal creep on the ideal track: creepage \
                     {xi:.3e} and creep force {:.2} kN ({:.1} % of the wheel load) at the static \
                     equilibrium; wheelset '{}' spins at {spin:.4} rad/s, rolling at V / Ω = \
                     {r_spin:.5} m, while its contact rolls on {r_contact:.5} m; leave `spin:` \
                     out (or write `spin: rolling`) to roll on the contact",
                    entry.element.name(),
                    fx * 1e-3,
                    100.0 * fraction,
                    m.bodies[body.index()].name,
                ),
            ));
        }
    }
    out
}
