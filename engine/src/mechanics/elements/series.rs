//! A damper with an end stiffness in series, along one direction (e.g. a yaw damper with its
//! rubber mounts).
//!
//! The damper's own elongation `z` is an internal first-order state. The force through both
//! parts is `F = k (d − z) = c ż`, so `ż = k (d − z) / c`. The spring stores
//! `½ k (d − z)²`; the damper absorbs `c ż² = F² / c`.

use crate::diag::Error;
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, Emitted, ForceElement, apply_pair, axial_channels, dot_const, fmt_num,
    relative_motion,
};

#[derive(Debug, Clone)]
pub struct SeriesSpringDamper {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    /// Unit direction in the track frame.
    pub direction: [f64; 3],
    pub stiffness: f64,
    pub damping: f64,
}

impl ForceElement for SeriesSpringDamper {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "series_spring_damper"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        format!(
            "k = {} N/m in series with c = {} N s/m along {}",
            fmt_num(self.stiffness),
            fmt_num(self.damping),
            super::fmt3(self.direction)
        )
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, _) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let (k_state, z) = asm.add_internal_state(format!("{}.damper", self.name));
        let stretch = asm.g.sub(d, z);
        let force = asm.g.scale(self.stiffness, stretch);
        let rate = asm.g.scale(1.0 / self.damping, force);
        asm.set_internal_rate(k_state, rate);
        let f = [
            asm.g.scale(u[0], force),
            asm.g.scale(u[1], force),
            asm.g.scale(u[2], force),
        ];
        apply_pair(asm, self.from, self.to, f);
        let s2 = asm.g.square(stretch);
        let potential = asm.g.scale(0.5 * self.stiffness, s2);
        let f2 = asm.g.square(force);
        let absorbed_power = asm.g.scale(1.0 / self.damping, f2);
        let channels = axial_channels(asm, u, force, d);
        Ok(Emitted {
            potential,
            absorbed_power,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
