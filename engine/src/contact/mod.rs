//! Wheel–rail contact: geometry from profiles and contact mechanics, kept apart as in
//! Vollebregt's CONTACT (`m_wr_profiles`, `m_wr_locatecp` for geometry; `m_hertz`, `m_solvpt`
//! for mechanics; `docs/sources.md` \[CONTACT\]). Geometry gives contact points, angles, radii and curvatures —
//! no forces; mechanics gives forces from the contact patch and the creepages — no wheelsets.
//! The wheel–rail element wires the two into the equations of motion.
//!
//! Geometry:
//! - [`grid`]: the C² grid functions all profile curves are stored as;
//! - [`profile`]: S1002 (EN 13715), 54E1/60E1 (EN 13674-1), point profiles with smoothing,
//!   rail inclination and gauge;
//! - [`profile_io`]: readers for Y–Z CSV, SIMPACK `.prw`/`.prr`, MiniProf `.ban`/`.whl`;
//! - [`geometry`]: the rigid contact search of a wheelset on a track;
//! - [`table`]: the contact table over the lateral displacement, CSV export and import;
//! - [`dytsi`]: DYTSI's RSGEO contact table (geometry and contact mechanics), read as a
//!   precomputed table;
//! - [`conicity`]: equivalent conicity per EN 15302 (harmonic linearisation, regression);
//! - [`command`]: the work behind `engine contact` and `engine conicity`.
//!
//! Mechanics:
//! - [`hertz`]: the Hertz ellipse, approach and normal stiffness;
//! - [`kalker`]: Kalker's linear-theory coefficients;
//! - [`creep_force`]: creep-force laws (Kalker linear, saturated, FASTSIM, Polach);
//! - [`fastsim`]: Kalker's simplified theory.

pub mod columns;
pub mod command;
pub mod conicity;
pub mod creep_force;
pub mod dytsi;
pub mod element;
pub mod fastsim;
pub mod geometry;
pub mod grid;
pub mod hertz;
pub mod kalker;
pub mod profile;
pub mod profile_io;
pub mod table;
pub mod tangential;
pub mod wheelset_contact;
