//! The result every creep-force law of [`super::creep_force`] returns, FASTSIM's
//! ([`super::fastsim`]) included: the tangential forces of one contact.

use num_dual::DualNum;

/// Tangential forces Fx, Fy [N] and spin moment Mz [N·m] on the wheel, in the contact frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepForces<D> {
    pub fx: D,
    pub fy: D,
    pub mz: D,
}

impl<D: DualNum<Primitive = f64> + Copy> CreepForces<D> {
    pub fn zero() -> Self {
        Self {
            fx: D::zero(),
            fy: D::zero(),
            mz: D::zero(),
        }
    }
}
