//! The [`ForceElement`] trait, what an element emits besides its forces, and the helpers the
//! elements share (attachments, relative motion, channels, descriptions).

use std::fmt;

use crate::coords::{Coord, Quantity};
use crate::diag::Error;
use crate::expr::NodeId;

use crate::mechanics::{Assembly, BodyRef};

/// An attachment point: a body (or the ground) and a point in body coordinates [m].
#[derive(Debug, Clone, Copy)]
pub struct Attachment {
    pub body: BodyRef,
    pub r: [f64; 3],
}

/// A quantity an element can output as a channel: a force or deflection component (named
/// `<quantity>.<direction>`, e.g. `force.z`), or an element-specific quantity (`left.Q`).
#[derive(Debug, Clone)]
pub struct ElementChannel {
    pub quantity: Option<Quantity>,
    pub direction: Option<Coord>,
    pub name: String,
    pub unit: String,
    pub node: NodeId,
}

impl ElementChannel {
    /// A force or deflection component.
    pub fn of(quantity: Quantity, direction: Coord, node: NodeId) -> Self {
        let unit = match (quantity, direction.is_rotation()) {
            (Quantity::Force, false) => "N",
            (Quantity::Force, true) => "N m",
            (_, false) => "m",
            (_, true) => "rad",
        };
        Self {
            quantity: Some(quantity),
            direction: Some(direction),
            name: format!("{}.{}", quantity.name(), direction.name()),
            unit: unit.to_string(),
            node,
        }
    }

    /// An element-specific quantity.
    pub fn named(name: impl Into<String>, unit: impl Into<String>, node: NodeId) -> Self {
        Self {
            quantity: None,
            direction: None,
            name: name.into(),
            unit: unit.into(),
            node,
        }
    }

    /// Whether this is a force (for failure diagnostics and static summaries).
    pub fn is_force(&self) -> bool {
        self.quantity == Some(Quantity::Force)
    }
}

/// A condition that stops a run when its value becomes positive (derailment, lift-off).
#[derive(Debug, Clone)]
pub struct ElementEvent {
    /// What happened, for the message ("lift-off of the left wheel").
    pub name: String,
    pub value: NodeId,
}

/// What an element contributes besides its forces.
#[derive(Debug, Clone)]
pub struct Emitted {
    /// Potential energy [J].
    pub potential: NodeId,
    /// Power absorbed from the system [W] (≥ 0 for dampers).
    pub absorbed_power: NodeId,
    pub channels: Vec<ElementChannel>,
    pub events: Vec<ElementEvent>,
    /// Predicted values of body coordinates (body, coordinate index, node) that help the
    /// search for the static equilibrium start where the element's forces are meaningful.
    pub guesses: Vec<(crate::mechanics::BodyId, usize, NodeId)>,
}

/// A force element.
pub trait ForceElement: fmt::Debug + Send + Sync {
    fn name(&self) -> &str;
    fn type_name(&self) -> &'static str;
    /// The attachment points (from, to).
    fn attachments(&self) -> (Attachment, Attachment);
    /// Emit forces into the assembly and report energy, power and channels.
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error>;
    /// One line describing the element's parameters, for `engine check`.
    fn describe(&self) -> String;
    /// Whether the element must be emitted after all others (it reads the forces they apply,
    /// as the track-following wheel–rail contact does for its vertical balance).
    fn emit_last(&self) -> bool {
        false
    }
    /// A body this element makes spin about its lateral axis, with the rate [rad/s] (a
    /// wheel–rail contact rolls its wheelset at V/r0 unless the model gives a spin).
    fn spins_body(&self) -> Option<(crate::mechanics::BodyId, f64)> {
        None
    }
    /// For an element that a linearisation at rest sees stuck (dry friction): its stick
    /// stiffness [N/m] and the slip displacement [m] below which that holds. The linear
    /// analyses say so.
    fn stuck_at_rest(&self) -> Option<(f64, f64)> {
        None
    }
    /// For a wheel–rail contact: its friction coefficient and the flange angle [rad] (the
    /// largest contact angle of its table), the inputs of Nadal's limit, so that the safety
    /// analysis uses the same values as the contact.
    fn nadal_parameters(&self) -> Option<(f64, f64)> {
        None
    }
    /// The wheelset whose lateral play this element knows, with the flange clearance [m]
    /// (a wheel–rail contact, from its contact table), for the report's plots.
    fn flange_clearance(&self) -> Option<(crate::mechanics::BodyId, f64)> {
        None
    }
}

/// Apply the tension-positive force vector `f` of an element: `−f` on `to`, `+f` on `from`.
pub(crate) fn apply_pair(asm: &mut Assembly, from: Attachment, to: Attachment, f: [NodeId; 3]) {
    asm.apply_reaction(to.body, to.r, f);
    asm.apply_force(from.body, from.r, f);
}

/// Relative displacement and velocity of the two attachment points (`to − from`).
pub(crate) fn relative_motion(
    asm: &mut Assembly,
    from: Attachment,
    to: Attachment,
) -> ([NodeId; 3], [NodeId; 3]) {
    let d = asm.relative_displacement((from.body, from.r), (to.body, to.r));
    let vt = asm.velocity(to.body, to.r);
    let vf = asm.velocity(from.body, from.r);
    let v = std::array::from_fn(|k| asm.g.sub(vt[k], vf[k]));
    (d, v)
}

/// `u · a` for constant `u`.
pub(crate) fn dot_const(asm: &mut Assembly, u: [f64; 3], a: [NodeId; 3]) -> NodeId {
    asm.g
        .linear_combination(&[(u[0], a[0]), (u[1], a[1]), (u[2], a[2])])
}

/// Channels of a one-dimensional element acting along `u`: force and deflection components
/// in the track frame.
pub(crate) fn axial_channels(
    asm: &mut Assembly,
    u: [f64; 3],
    force: NodeId,
    deflection: NodeId,
) -> Vec<ElementChannel> {
    let mut out = Vec::new();
    for (k, c) in [Coord::X, Coord::Y, Coord::Z].into_iter().enumerate() {
        if u[k] != 0.0 {
            let f = asm.g.scale(u[k], force);
            out.push(ElementChannel::of(Quantity::Force, c, f));
            let d = asm.g.scale(u[k], deflection);
            out.push(ElementChannel::of(Quantity::Deflection, c, d));
        }
    }
    out
}

/// Format a vector for descriptions.
pub fn fmt3(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", fmt_num(v[0]), fmt_num(v[1]), fmt_num(v[2]))
}

pub(crate) fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.4e}")
    } else {
        format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}
