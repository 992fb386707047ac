//! A bump stop: free play, then a force given by a piecewise-linear table of compression
//! beyond the clearance (or a constant stiffness), acting symmetrically in both directions
//! along one axis.
//!
//! With deflection `d` along the axis and clearance `c`, the tension-positive force is
//! `F = T(d − c) − T(−d − c)` where `T(e) = 0` for `e ≤ 0`. The potential is the table's
//! integral, so the element conserves energy exactly.

use std::sync::Arc;

use crate::diag::Error;
use crate::expr::{TableKind, table::PiecewiseLinear};
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, Emitted, ForceElement, apply_pair, axial_channels, dot_const, fmt_num,
    relative_motion,
};

#[derive(Debug, Clone)]
pub struct BumpStop {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    pub direction: [f64; 3],
    pub clearance: f64,
    /// Force against compression beyond the clearance; starts at (0, 0).
    pub table: Arc<PiecewiseLinear>,
    pub points: usize,
}

impl ForceElement for BumpStop {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "bump_stop"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        format!(
            "clearance ±{} m along {}, force table of {} points",
            fmt_num(self.clearance),
            super::fmt3(self.direction),
            self.points
        )
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, _) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let t = asm.g.add_table(self.table.clone());
        let c = asm.g.constant(self.clearance);
        // compression beyond the clearance on each side
        let e_pos = asm.g.sub(d, c);
        let nd = asm.g.neg(d);
        let e_neg = asm.g.sub(nd, c);
        let zero = asm.g.zero();
        let side = |asm: &mut Assembly, e| {
            let f = asm.g.table_eval(t, TableKind::Value, e);
            let w = asm.g.table_eval(t, TableKind::Integral, e);
            (asm.g.select(e, f, zero), asm.g.select(e, w, zero))
        };
        let (fp, wp) = side(asm, e_pos);
        let (fn_, wn) = side(asm, e_neg);
        let force = asm.g.sub(fp, fn_);
        let potential = asm.g.add(wp, wn);
        let f = [
            asm.g.scale(u[0], force),
            asm.g.scale(u[1], force),
            asm.g.scale(u[2], force),
        ];
        apply_pair(asm, self.from, self.to, f);
        let channels = axial_channels(asm, u, force, d);
        Ok(Emitted {
            potential,
            absorbed_power: zero,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
