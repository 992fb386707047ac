//! DYTSI's RSGEO contact table (`validation/data/dytsi/RSGEO_1o40.dat`, the table of the
//! Cooperrider model `models/cooperrider.yaml`) against physics: the interpretation of its
//! columns (`engine::contact::dytsi`, read by position as DYTSI does) is checked with
//! quantities the table does not state together.
//!
//! - `dytsi.rsgeo_table`, at the centred position y = 0:
//!   - rolling radius (column 7) against the nominal wheel radius r0 = 0.425 m of DYTSI's
//!     input (a worn or measured profile pair rolls within a millimetre of it);
//!   - lateral contact position (column 6) against DYTSI's half contact distance a = 0.75 m
//!     (within 10 mm: the contact lies on the tread);
//!   - the vertical components of both wheels' normal forces, 2 N0 cos δ (columns 2, 3, the
//!     other wheel being the mirror image), against the static axle load of DYTSI's
//!     Cooperrider masses, (m_c + 2 m_f + 4 m_w) g/4 with g = 9.81 m/s² (0.5 %);
//!   - Kalker's C11, C22, C23 (columns 8–10) against Kalker's table (the engine's
//!     `contact::kalker`, Kalker 1990 Table E.3) at the tabulated a/b, ν = 0.27 (DYTSI's shear
//!     modulus formula implies it): 3 %, the spread of the table's three digits and its
//!     interpolation in ν;
//!   - the penetration q0 (column 12) against Hertz's approach for the tabulated semi-axes and
//!     normal force (the engine's `contact::hertz`: the curvature ratio that gives the
//!     tabulated a/b, then δ = r_δ α² (A+B) with α from the major semi-axis), E = 2.1e11 Pa,
//!     ν = 0.27: 3 % (the table's material is not documented; ν from 0.25 to 0.3 moves
//!     E* by ±1.5 %).

use engine::contact::dytsi::RsgeoTable;
use engine::contact::hertz::{HertzTable, Material};
use engine::contact::kalker::KalkerTable;
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::data_path;

/// DYTSI's Cooperrider masses (CooperriderOrthogonalModel.cpp): car body, frame, wheelset [kg].
const MASSES: [f64; 3] = [44388.0, 2918.9, 1022.0];

/// Hertz approach for an ellipse with semi-axes `a` (rolling), `b` under `n`, by finding the
/// relative curvatures that give the ellipse.
fn hertz_approach(a: f64, b: f64, n: f64, mat: &Material) -> Result<f64, Error> {
    let table = HertzTable::global();
    let k = a.min(b) / a.max(b);
    // the major axis along y (a < b) means A > B: A = t, B = 1 − t with t ∈ [0.5, 1)
    let shape = |t: f64| {
        let (ac, bc) = if a < b { (t, 1.0 - t) } else { (1.0 - t, t) };
        table
            .shape(ac, bc)
            .map_err(|e| Error::Numerical(format!("Hertz shape: {e}")))
    };
    let (mut lo, mut hi) = (0.5, 1.0 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if shape(mid)?.ratio > k {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let s = shape(0.5 * (lo + hi))?;
    let alpha = a.max(b) / s.m;
    // α³ = 3N/(4E*(A+B)) fixes the curvature sum; δ = r_δ α² (A+B)
    let sum = 3.0 * n / (4.0 * mat.contact_modulus() * alpha.powi(3));
    Ok(s.r_delta * alpha * alpha * sum)
}

fn rsgeo_table() -> Result<Outcome, Error> {
    let t = RsgeoTable::read(&data_path("dytsi/RSGEO_1o40.dat"))?;
    let i0 =
        t.y.iter()
            .position(|y| y.abs() < 0.5 * t.step)
            .ok_or_else(|| Error::Numerical("no row at y = 0".into()))?;
    let g = 9.81;
    let axle_load = (MASSES[0] + 2.0 * MASSES[1] + 4.0 * MASSES[2]) * g / 4.0;
    let nu = 0.27;
    let kalker = KalkerTable::new(nu).coefficients(t.semi_a[i0], t.semi_b[i0]);
    let mat = Material::new(2.1e11, nu).map_err(|e| Error::Numerical(e.0))?;
    let approach = hertz_approach(t.semi_a[i0], t.semi_b[i0], t.normal[i0], &mat)?;
    let checks = vec![
        Check::new(
            "rolling radius at y = 0 vs r0 of DYTSI's input",
            t.radius[i0],
            0.425,
            Tolerance::Absolute(1e-3),
            "m",
        ),
        Check::new(
            "lateral contact position at y = 0 vs a = 0.75 m",
            t.arm[i0],
            0.75,
            Tolerance::Absolute(0.01),
            "m",
        ),
        Check::new(
            "2 N0 cos δ at y = 0 vs static axle load of DYTSI's masses",
            2.0 * t.normal[i0] * t.gamma[i0].cos(),
            axle_load,
            Tolerance::Relative(0.005),
            "N",
        ),
        Check::new(
            "C11 at y = 0 vs Kalker's table at the tabulated a/b, ν = 0.27",
            t.c11[i0],
            kalker.c11,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "C22 at y = 0 vs Kalker's table",
            t.c22[i0],
            kalker.c22,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "C23 at y = 0 vs Kalker's table",
            t.c23[i0],
            kalker.c23,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "penetration at y = 0 vs Hertz approach of the tabulated ellipse and load",
            t.penetration[i0],
            approach,
            Tolerance::Relative(0.03),
            "m",
        ),
    ];
    Ok(Outcome::from(checks).with_note(format!(
        "table y = {} … {} m in {} m steps; a/b = {:.4} at y = 0",
        t.y[0],
        t.y[t.y.len() - 1],
        t.step,
        t.semi_a[i0] / t.semi_b[i0]
    )))
}

pub fn cases() -> Vec<Case> {
    vec![Case::new(
        "dytsi.rsgeo_table",
        "DYTSI's RSGEO contact table 1o40: columns against physics at y = 0",
        "DYTSI (daniele-bigoni/dytsi 8c3d600, LGPL-3.0) input/RSGEO/1o40/RSGEO.dat and \
         inputTransient-Cooperrider.xml (validation/data/dytsi/); Kalker (1990) Table E.3; \
         Hertz (Johnson 1985, ch. 4)",
        rsgeo_table,
    )]
}
