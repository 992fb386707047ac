//! A user force law along one direction: the tension-positive force is an expression of the
//! deflection `d` [m], its rate `v` [m/s] and time `t`, lowered into the graph by the
//! compiler (so its Jacobian is exact).
//!
//! The element's potential is not known in general: it reports zero potential and all of its
//! power `F v` as absorbed, which keeps the energy balance exact.

use std::fmt;
use std::sync::Arc;

use crate::diag::Error;
use crate::expr::{Graph, NodeId};
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, Emitted, ForceElement, apply_pair, axial_channels, dot_const, relative_motion,
};

/// Builds the force node from the deflection and rate nodes.
pub type LawBuilder = dyn Fn(&mut Graph, NodeId, NodeId) -> Result<NodeId, Error> + Send + Sync;

#[derive(Clone)]
pub struct ForceLaw {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    pub direction: [f64; 3],
    pub text: String,
    pub law: Arc<LawBuilder>,
}

impl fmt::Debug for ForceLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ForceLaw")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("law", &self.text)
            .finish_non_exhaustive()
    }
}

impl ForceElement for ForceLaw {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "force_law"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        format!(
            "F(d, v, t) = {} along {}",
            self.text,
            super::fmt3(self.direction)
        )
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, v3) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let v = dot_const(asm, u, v3);
        let force = (self.law)(asm.g, d, v)?;
        let f = [
            asm.g.scale(u[0], force),
            asm.g.scale(u[1], force),
            asm.g.scale(u[2], force),
        ];
        apply_pair(asm, self.from, self.to, f);
        let absorbed_power = asm.g.mul(force, v);
        let potential = asm.g.zero();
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
