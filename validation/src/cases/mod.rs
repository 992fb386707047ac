//! The validation cases, one module per family, and the registry of all of them.
//!
//! | module | ids | what |
//! |---|---|---|
//! | [`en15302`] | `en15302.annex_e.*`, `en15302.annex_d.*` | EN 15302 Annex E cases, Annex D chain |
//! | [`touati2018`] | `touati2018.*` | Touati et al. 2018: its Table 2, section-2 single wheelset, section-4 PSD peaks |
//! | [`conicity`] | `conicity.*` | analytic contact-geometry and conicity cases |
//! | [`contact_mechanics`] | `contact.*` | Hertz, Kalker, FASTSIM, saturation |
//! | [`track`] | `track.*` | spectra, synthesis, chord transfer function |
//! | [`core`] | `core.*` | quarter car and vertical car against analytic solutions |
//! | [`safety`] | `safety.*` | Nadal's limit |
//! | [`wheelset`] | `wheelset.*` | wheelset dynamics (to come) |
//! | [`stability`] | `stability.*` | Klingel's kinematic wavelength, critical speed of a suspended wheelset |
//! | [`dytsi`] | `dytsi.*` | DYTSI's RSGEO contact table and the Cooperrider transient against DYTSI's output |
//! | [`kinematics`] | `kinematics.*` | exact rotations: pendulums, sway with m g h, large swings, the gyroscopic couple |
//! | [`suspension`] | `friction.*`, `tabulated.*`, `air_spring.*` | dry friction, tabulated springs and dampers with hysteresis, the air spring |
//!
//! A new family is a module with a `cases()` function, added to [`all_cases`].

pub mod conicity;
pub mod contact_mechanics;
pub mod core;
pub mod dytsi;
pub mod en15302;
pub mod kinematics;
pub mod safety;
pub mod stability;
pub mod suspension;
pub mod touati2018;
pub mod track;
pub mod wheelset;

use crate::case::Case;

/// Every validation case of the project, in the order of the report.
pub fn all_cases() -> Vec<Case> {
    let mut v = Vec::new();
    v.extend(en15302::cases());
    v.extend(touati2018::cases());
    v.extend(conicity::cases());
    v.extend(contact_mechanics::cases());
    v.extend(wheelset::cases());
    v.extend(stability::cases());
    v.extend(track::cases());
    v.extend(core::cases());
    v.extend(kinematics::cases());
    v.extend(suspension::cases());
    v.extend(safety::cases());
    v.extend(dytsi::cases());
    v
}
