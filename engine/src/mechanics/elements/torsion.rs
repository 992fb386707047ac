//! A torsional spring–damper on the relative rotation of two bodies about one axis (an
//! anti-roll bar between a bogie and the car body).
//!
//! `M = k Δ + c Δ̇` with `Δ = θ_to − θ_from` about the axis; `−M` acts on `to`, `+M` on
//! `from`. Potential `½ k Δ²`; absorbed power `c Δ̇²`.

use crate::coords::{Coord, Quantity};
use crate::diag::Error;
use crate::mechanics::Assembly;

use super::force_element::{Attachment, ElementChannel, Emitted, ForceElement, fmt_num};

#[derive(Debug, Clone)]
pub struct Torsion {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    pub axis: Coord,
    pub stiffness: f64,
    pub damping: f64,
}

impl ForceElement for Torsion {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "torsion"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        format!(
            "k = {} N m/rad, c = {} N m s/rad about {}",
            fmt_num(self.stiffness),
            fmt_num(self.damping),
            self.axis.name()
        )
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let i = self.axis.index() - 3;
        let rt = asm.rotation(self.to.body)[i];
        let rf = asm.rotation(self.from.body)[i];
        let wt = asm.angular_velocity(self.to.body)[i];
        let wf = asm.angular_velocity(self.from.body)[i];
        let delta = asm.g.sub(rt, rf);
        let rate = asm.g.sub(wt, wf);
        let kd = asm.g.scale(self.stiffness, delta);
        let cw = asm.g.scale(self.damping, rate);
        let m = asm.g.add(kd, cw);
        let zero = asm.g.zero();
        let mut on_from = [zero; 3];
        on_from[i] = m;
        let neg = asm.g.neg(m);
        let mut on_to = [zero; 3];
        on_to[i] = neg;
        asm.apply_torque(self.to.body, on_to);
        asm.apply_torque(self.from.body, on_from);
        let d2 = asm.g.square(delta);
        let potential = asm.g.scale(0.5 * self.stiffness, d2);
        let w2 = asm.g.square(rate);
        let absorbed_power = asm.g.scale(self.damping, w2);
        Ok(Emitted {
            potential,
            absorbed_power,
            channels: vec![
                ElementChannel::of(Quantity::Force, self.axis, m),
                ElementChannel::of(Quantity::Deflection, self.axis, delta),
            ],
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
