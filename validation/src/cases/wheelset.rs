//! Wheelset and bogie dynamics on wheel–rail contact. Empty for now; where the related cases
//! are:
//!
//! - Klingel and the linear critical speed are `stability.*` (validation/src/cases/stability.rs).
//! - The single wheelset of Touati et al. 2018 (Table 1, section 2; 5 mm initial lateral
//!   displacement with and without creep forces, figures 19–20) is
//!   `touati2018.section2.single_wheelset` (validation/src/cases/touati2018.rs).

use crate::case::Case;

pub fn cases() -> Vec<Case> {
    Vec::new()
}
