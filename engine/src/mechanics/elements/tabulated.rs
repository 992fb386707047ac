//! A spring and damper given by tables along one direction: a force–deflection curve, or a
//! loading and an unloading curve (hysteresis), and a force–velocity curve, all piecewise
//! linear (extrapolated with their end slopes).
//!
//! Sign convention as for every element: `d` is the deflection of the `to` point relative
//! to the `from` point along the direction, the forces are tension-positive (a table row
//! `[0.01, 2000]` pulls the points together with 2 kN at 10 mm of elongation).
//!
//! Hysteresis: with a loading curve `U(d)` (followed while `d` increases) above an unloading
//! curve `L(d)` (followed while it decreases), the force is the elastic backbone
//! `(U + L) / 2` plus a dry-friction force of slip force `(U − L) / 2` (Dahl's law, see
//! [`super::friction`]). After a reversal the force leaves one curve with the transition
//! stiffness `k_s` and joins the other within a slip of order `(U − L) / (2 k_s)`; a full
//! cycle between `±A` encloses the area between the curves, as measured loops do. This
//! decomposition into an elastic and a friction part is the one of Berg's rubber and
//! friction spring models (M. Berg, *A non-linear rubber spring model for rail vehicle
//! dynamics analysis*, Vehicle System Dynamics 30, 1998).
//!
//! Energy: the backbone's potential is the exact integral of the tables; the friction part
//! stores `F_f² / (2 k_s)` and absorbs `|v| F_f² / F_c`; the damper table absorbs `F_v v`.

use std::sync::Arc;

use crate::diag::Error;
use crate::expr::{BinOp, TableKind, table::PiecewiseLinear};
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, ElementChannel, Emitted, ForceElement, apply_pair, axial_channels, dot_const,
    fmt_num, relative_motion,
};
use super::friction::dahl_force;

/// Loading and unloading curves with the transition stiffness between them.
#[derive(Debug, Clone)]
pub struct Hysteresis {
    pub unloading: Arc<PiecewiseLinear>,
    /// Transition (stick) stiffness after a reversal [N/m].
    pub stick_stiffness: f64,
    /// Smallest half-width of the loop over the tabulated range [N] (> 0).
    pub min_half_width: f64,
}

#[derive(Debug, Clone)]
pub struct Tabulated {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    pub direction: [f64; 3],
    /// Force–deflection curve (the loading curve when there is hysteresis).
    pub deflection: Option<Arc<PiecewiseLinear>>,
    pub hysteresis: Option<Hysteresis>,
    /// Force–velocity curve of the damper.
    pub velocity: Option<Arc<PiecewiseLinear>>,
    /// Number of points of each table, for the description.
    pub points: [usize; 3],
}

impl ForceElement for Tabulated {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "tabulated"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        let mut parts = Vec::new();
        if self.deflection.is_some() {
            parts.push(match &self.hysteresis {
                None => format!("force–deflection table of {} points", self.points[0]),
                Some(h) => format!(
                    "loading curve of {} points, unloading curve of {} points (transition \
                     stiffness {} N/m)",
                    self.points[0],
                    self.points[1],
                    fmt_num(h.stick_stiffness)
                ),
            });
        }
        if self.velocity.is_some() {
            parts.push(format!("force–velocity table of {} points", self.points[2]));
        }
        format!("{} along {}", parts.join(", "), super::fmt3(self.direction))
    }
    fn stuck_at_rest(&self) -> Option<(f64, f64)> {
        let h = self.hysteresis.as_ref()?;
        Some((h.stick_stiffness, h.min_half_width / h.stick_stiffness))
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, v3) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let v = dot_const(asm, u, v3);
        let mut force = asm.g.zero();
        let mut potential = asm.g.zero();
        let mut absorbed_power = asm.g.zero();
        let mut extra = Vec::new();
        if let Some(up) = &self.deflection {
            let tu = asm.g.add_table(up.clone());
            let fu = asm.g.table_eval(tu, TableKind::Value, d);
            let wu = asm.g.table_eval(tu, TableKind::Integral, d);
            match &self.hysteresis {
                None => {
                    force = fu;
                    potential = wu;
                }
                Some(h) => {
                    let tl = asm.g.add_table(h.unloading.clone());
                    let fl = asm.g.table_eval(tl, TableKind::Value, d);
                    let wl = asm.g.table_eval(tl, TableKind::Integral, d);
                    let sum = asm.g.add(fu, fl);
                    let backbone = asm.g.scale(0.5, sum);
                    let wsum = asm.g.add(wu, wl);
                    let wb = asm.g.scale(0.5, wsum);
                    let diff = asm.g.sub(fu, fl);
                    let half = asm.g.scale(0.5, diff);
                    // outside the tabulated range the curves may meet: keep a loop
                    let floor = asm.g.constant(1e-3 * h.min_half_width);
                    let fc = asm.g.binary(BinOp::Max, half, floor);
                    let (ff, stored, absorbed) = dahl_force(
                        asm,
                        format!("{}.hysteresis", self.name),
                        v,
                        fc,
                        h.stick_stiffness,
                    );
                    force = asm.g.add(backbone, ff);
                    potential = asm.g.add(wb, stored);
                    absorbed_power = absorbed;
                    extra.push(ElementChannel::named("hysteresis_force", "N", ff));
                }
            }
        }
        if let Some(tab) = &self.velocity {
            let tv = asm.g.add_table(tab.clone());
            let fv = asm.g.table_eval(tv, TableKind::Value, v);
            force = asm.g.add(force, fv);
            let p = asm.g.mul(fv, v);
            absorbed_power = asm.g.add(absorbed_power, p);
            extra.push(ElementChannel::named("damper_force", "N", fv));
        }
        let f = [
            asm.g.scale(u[0], force),
            asm.g.scale(u[1], force),
            asm.g.scale(u[2], force),
        ];
        apply_pair(asm, self.from, self.to, f);
        let mut channels = axial_channels(asm, u, force, d);
        channels.extend(extra);
        Ok(Emitted {
            potential,
            absorbed_power,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
