//! Force elements behind one trait.
//!
//! Each element emits its forces into an [`Assembly`] and reports, as graph nodes, its
//! potential energy and the power it absorbs from the system (dissipation for dampers; for a
//! user force law, all of its power). With the kinetic energy and gravity these give an
//! energy balance that is a correctness test for every element:
//! `d/dt (T + Σ V) = −Σ P_absorbed` for a model without prescribed motion.
//!
//! Sign convention for all elements: the element force is *tension-positive* along the
//! deflection `d = (displacement of the 'to' point) − (displacement of the 'from' point)`;
//! the force on the `to` body is `−f`, on the `from` body `+f`.

mod air_spring;
mod bump_stop;
mod force_element;
mod force_law;
mod friction;
mod series;
mod spring_damper;
mod tabulated;
mod torsion;

pub use air_spring::{AirSpring, Reservoir};
pub use bump_stop::BumpStop;
pub(crate) use force_element::fmt_num;
pub use force_element::{Attachment, ElementChannel, ElementEvent, Emitted, ForceElement, fmt3};
pub use force_law::{ForceLaw, LawBuilder};
pub use friction::{Friction, NormalLoad};
pub use series::SeriesSpringDamper;
pub use spring_damper::SpringDamper;
pub use tabulated::{Hysteresis, Tabulated};
pub use torsion::Torsion;
