//! The contact of one wheelset with its two rails as one compiled function of the wheelset's
//! motion relative to the track: [`WheelsetContactFn`].
//!
//! The wheel–rail element ([`super::element`]) builds the kinematics relative to the track
//! and the vertical load in the expression graph, and gets from this function the
//! generalised contact forces on the wheelset and every contact quantity it reports. The
//! function evaluates natively what would otherwise be interpreted graph instructions (about
//! 80 per wheelset in the right-hand side, 490 in the Jacobian), and supplies its Jacobian
//! block exactly. Two kernels compute it:
//! - `hand_derived`, for profile-based Hertz contact without normal damping and Kalker's
//!   linear law, saturated or not (most models): partials derived by hand, through each
//!   contact's intermediates (load, creepages) to the few inputs each depends on, both
//!   contacts side by side in SIMD lanes, and only the rows the model's Jacobian reads
//!   ([`ExternalFn::eval_rows`](crate::expr::ExternalFn::eval_rows));
//! - the generic `WheelsetContactFn::outputs`, for every configuration (precomputed
//!   mechanics tables, normal damping, FASTSIM, Polach): a forward-mode gradient ([`Grad`])
//!   over those of its 11 inputs that vary in the model, for the arithmetic, with the costly
//!   parts — Hertz's elliptic integrals, the quasi-static loads' Newton solve, the creep law —
//!   differentiated on their own few inputs and chained in ([`KernelScalar::lift`]). A test
//!   checks that both give the same values and partials.
//!
//! The formulation is the element's (see its module documentation and NOTATION.md,
//! "Wheel–rail contact element").
//!
//! The parts: [`layout`] (inputs, outputs and the rows of partials asked for), [`grad`] (the
//! generic kernel's scalar), `adapters` (Hertz's shape, the quasi-static loads and the creep
//! laws as functions of their own inputs, differentiated with num-dual), `kernel` (the
//! generic kernel), `hand_derived`, and `function` ([`WheelsetContactFn`] itself).

mod adapters;
mod function;
pub mod grad;
mod hand_derived;
mod kernel;
pub mod layout;
#[cfg(test)]
mod tests;

pub use self::function::WheelsetContactFn;
pub use self::grad::{Grad, KernelScalar};
pub use self::layout::{WHEEL_QUANTITIES, input, output, wheel_output};
