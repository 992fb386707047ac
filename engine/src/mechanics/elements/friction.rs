//! Dry friction along one direction, with Dahl's model of the pre-sliding stiffness.
//!
//! The friction force `F` is an internal state obeying Dahl's law with exponent 1
//! (P. R. Dahl, *A solid friction model*, Aerospace Corp. TOR-0158(3107-18)-1, 1968; and
//! *Solid friction damping of mechanical vibrations*, AIAA J. 14(12), 1976):
//!
//! `dF/dt = k_s (v − |v| F / F_c)`
//!
//! with `v` the rate of the deflection, `k_s` the stick (pre-sliding) stiffness and `F_c`
//! the slip force. From rest, `F` grows with slope `k_s` and approaches `±F_c` exponentially
//! over a slip displacement of order `F_c / k_s`: a Coulomb slider with a stiff, smooth
//! transition instead of the discontinuous sign function, so that implicit integrators and
//! the exact Jacobian keep working. For strokes much longer than `F_c / k_s` the element
//! dissipates `4 F_c A` per cycle of amplitude `A`, as Coulomb friction does.
//!
//! The slip force is a constant part plus a load-proportional part (wedge and Lenoir-link
//! dampers, leaf springs): `F_c = F_0 + μ max(0, N)`, with the normal load
//! `N = N_0 + k_n d_n` from the deflection `d_n` of the same attachment points along the
//! normal direction (the load of the spring that presses the friction faces together).
//!
//! Energy: the pre-sliding spring stores `F² / (2 k_s)`; the slider absorbs
//! `F v − d/dt (F² / 2 k_s) = |v| F² / F_c ≥ 0`, so the energy balance stays exact.
//!
//! The friction force starts at zero and is held there by the static equilibrium search (at
//! rest the law leaves it undetermined). A linearisation at rest sees the element stuck: a
//! spring of stiffness `k_s` (`stuck_at_rest`).

use crate::diag::Error;
use crate::expr::{BinOp, NodeId, UnOp};
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, ElementChannel, Emitted, ForceElement, apply_pair, axial_channels, dot_const,
    fmt_num, relative_motion,
};

/// The load that presses the friction faces together: `N = preload + stiffness · d_n`.
#[derive(Debug, Clone, Copy)]
pub struct NormalLoad {
    /// Unit direction in the track frame along which `d_n` is measured.
    pub direction: [f64; 3],
    /// [N/m]
    pub stiffness: f64,
    /// [N]
    pub preload: f64,
}

#[derive(Debug, Clone)]
pub struct Friction {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    /// Unit sliding direction in the track frame.
    pub direction: [f64; 3],
    /// Constant part of the slip force F_0 [N].
    pub slip_force: f64,
    /// Friction coefficient μ on the normal load.
    pub coefficient: f64,
    pub normal: Option<NormalLoad>,
    /// Pre-sliding stiffness k_s [N/m].
    pub stick_stiffness: f64,
}

impl Friction {
    /// The slip force at the nominal position [N].
    pub fn nominal_slip_force(&self) -> f64 {
        self.slip_force + self.coefficient * self.normal.map_or(0.0, |n| n.preload.max(0.0))
    }
}

/// Dahl's friction state along a deflection rate `v`, with slip-force node `fc` (> 0) and
/// stick stiffness `k_s`: returns the force node, the energy stored in the pre-sliding
/// spring and the power absorbed by sliding.
pub(crate) fn dahl_force(
    asm: &mut Assembly,
    name: String,
    v: NodeId,
    fc: NodeId,
    k_s: f64,
) -> (NodeId, NodeId, NodeId) {
    let (k, f) = asm.add_internal_state_held(name);
    let av = asm.g.unary(UnOp::Abs, v);
    let ratio = asm.g.div(f, fc);
    let slide = asm.g.mul(av, ratio);
    let net = asm.g.sub(v, slide);
    let rate = asm.g.scale(k_s, net);
    asm.set_internal_rate(k, rate);
    let f2 = asm.g.square(f);
    let stored = asm.g.scale(0.5 / k_s, f2);
    let absorbed = asm.g.mul(slide, f);
    (f, stored, absorbed)
}

impl ForceElement for Friction {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "friction"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        let load = match self.normal {
            None => String::new(),
            Some(n) => format!(
                " + μ = {} × (N0 = {} N + {} N/m × deflection along {})",
                fmt_num(self.coefficient),
                fmt_num(n.preload),
                fmt_num(n.stiffness),
                super::fmt3(n.direction)
            ),
        };
        format!(
            "Dahl friction along {}: slip force {} N{load}, stick stiffness {} N/m (slip \
             displacement {} m)",
            super::fmt3(self.direction),
            fmt_num(self.slip_force),
            fmt_num(self.stick_stiffness),
            fmt_num(self.nominal_slip_force() / self.stick_stiffness)
        )
    }
    fn stuck_at_rest(&self) -> Option<(f64, f64)> {
        Some((
            self.stick_stiffness,
            self.nominal_slip_force() / self.stick_stiffness,
        ))
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, v3) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let v = dot_const(asm, u, v3);
        let f0 = asm.g.constant(self.slip_force);
        let fc = match self.normal {
            None => f0,
            Some(n) => {
                let dn = dot_const(asm, n.direction, d3);
                let p = asm.g.constant(n.preload);
                let kd = asm.g.scale(n.stiffness, dn);
                let load = asm.g.add(p, kd);
                let zero = asm.g.zero();
                let pressed = asm.g.binary(BinOp::Max, load, zero);
                let mu = asm.g.scale(self.coefficient, pressed);
                asm.g.add(f0, mu)
            }
        };
        // a floor keeps the law defined when a load-proportional slip force vanishes (the
        // faces open): the force then relaxes to zero within a tiny slip
        let floor = asm.g.constant(1e-6 * self.nominal_slip_force().max(1.0));
        let fc = asm.g.binary(BinOp::Max, fc, floor);
        let (force, potential, absorbed_power) = dahl_force(
            asm,
            format!("{}.force", self.name),
            v,
            fc,
            self.stick_stiffness,
        );
        let f = [
            asm.g.scale(u[0], force),
            asm.g.scale(u[1], force),
            asm.g.scale(u[2], force),
        ];
        apply_pair(asm, self.from, self.to, f);
        let mut channels = axial_channels(asm, u, force, d);
        channels.push(ElementChannel::named("slip_force", "N", fc));
        Ok(Emitted {
            potential,
            absorbed_power,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
