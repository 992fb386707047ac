//! Kalker's linear theory of rolling contact: the creepage and spin coefficients C11, C22,
//! C23, C33 of an elliptic Hertzian contact against its semi-axis ratio and Poisson's ratio,
//! and the creep coefficients f11 = G c² C11, f22 = G c² C22, f23 = G c³ C23,
//! f33 = G c⁴ C33 with c = √(ab).
//!
//! Sources (see `validation/data/kalker/*.source.txt`):
//! - C11, C22, C23 for ν = 0, 0.25, 0.5: Kalker (1990), *Three-Dimensional Elastic Bodies in
//!   Rolling Contact*, Table E.3, as transcribed in CONTACT `m_hertz.f90` (`linrol`).
//!   Interpolation follows CONTACT: linear in g = min(a/b, b/a) between rows, parabolic in ν
//!   on 1/C through ν = 0, 0.25, 0.5; for g < 0.1 CONTACT's slender-ellipse asymptotes.
//! - C33 for ν = 0.3 only (single secondary source, VTCM_simulation). It is used for every ν
//!   (the ν-dependence of C33 is not available to us); below a/b = 0.1 it follows the
//!   strip-theory asymptote π²/(16(1−ν)g) at ν = 0.3; above a/b = 10 it is held at its
//!   a/b = 10 value, because the published asymptote for that side disagrees with the table
//!   by 60 % at a/b = 10 (see the tests).
//!
//! It does not compute forces (`creep_force`) nor the contact ellipse (`hertz`).

use std::f64::consts::PI;

use num_dual::DualNum;

/// Poisson's ratios of the columns of Kalker's Table E.3.
const NU_COLUMNS: [f64; 3] = [0.0, 0.25, 0.5];

/// Rows of each side of the table: g = 0.1, 0.2, …, 1.0.
const NROW: usize = 10;

/// Kalker (1990) Table E.3 (via CONTACT `m_hertz.f90`), side a ≤ b, rows g = a/b = 0.1…1,
/// columns ν = 0, 0.25, 0.5. C23(a/b = 0.8, ν = 0.25) = 1.25 (not CONTACT `usetab_table`'s
/// typo 1.15).
const C11_AB: [[f64; 3]; NROW] = [
    [2.51, 3.31, 4.85],
    [2.59, 3.37, 4.81],
    [2.68, 3.44, 4.80],
    [2.78, 3.53, 4.82],
    [2.88, 3.62, 4.83],
    [2.98, 3.72, 4.91],
    [3.09, 3.81, 4.97],
    [3.19, 3.91, 5.05],
    [3.29, 4.01, 5.12],
    [3.40, 4.12, 5.20],
];
// 3.14 below is a table value, not π.
#[allow(clippy::approx_constant)]
const C22_AB: [[f64; 3]; NROW] = [
    [2.51, 2.52, 2.53],
    [2.59, 2.63, 2.66],
    [2.68, 2.75, 2.81],
    [2.78, 2.88, 2.98],
    [2.88, 3.01, 3.14],
    [2.98, 3.14, 3.31],
    [3.09, 3.28, 3.48],
    [3.19, 3.41, 3.65],
    [3.29, 3.54, 3.82],
    [3.40, 3.67, 3.98],
];
const C23_AB: [[f64; 3]; NROW] = [
    [0.334, 0.473, 0.731],
    [0.483, 0.603, 0.809],
    [0.607, 0.715, 0.889],
    [0.720, 0.823, 0.977],
    [0.827, 0.929, 1.07],
    [0.930, 1.03, 1.18],
    [1.03, 1.14, 1.29],
    [1.13, 1.25, 1.40],
    [1.23, 1.36, 1.51],
    [1.33, 1.47, 1.63],
];
/// Same table, side a > b, rows g = b/a = 0.1…1 (a/b = 10…1).
const C11_BA: [[f64; 3]; NROW] = [
    [10.7, 11.7, 12.9],
    [6.96, 7.78, 8.82],
    [5.57, 6.34, 7.34],
    [4.84, 5.57, 6.57],
    [4.37, 5.10, 6.11],
    [4.06, 4.78, 5.80],
    [3.82, 4.54, 5.58],
    [3.65, 4.36, 5.42],
    [3.51, 4.22, 5.30],
    [3.40, 4.12, 5.20],
];
const C22_BA: [[f64; 3]; NROW] = [
    [10.7, 12.8, 16.0],
    [6.96, 8.14, 9.79],
    [5.57, 6.40, 7.51],
    [4.84, 5.48, 6.31],
    [4.37, 4.90, 5.56],
    [4.06, 4.50, 5.04],
    [3.82, 4.21, 4.67],
    [3.65, 3.99, 4.39],
    [3.51, 3.81, 4.16],
    [3.40, 3.67, 3.98],
];
const C23_BA: [[f64; 3]; NROW] = [
    [12.2, 14.6, 18.0],
    [5.72, 6.63, 7.89],
    [3.79, 4.32, 5.01],
    [2.88, 3.24, 3.70],
    [2.35, 2.62, 2.96],
    [2.01, 2.23, 2.50],
    [1.76, 1.95, 2.18],
    [1.58, 1.75, 1.94],
    [1.44, 1.59, 1.77],
    [1.33, 1.47, 1.63],
];
/// C33 at ν = 0.3 (VTCM_simulation `wheel_rail_contact.py`, secondary source), side a ≤ b,
/// rows g = a/b = 0.1…1, and side a > b, rows g = b/a = 0.1…1.
const C33_AB_NU03: [f64; NROW] = [
    8.964, 4.548, 3.112, 2.410, 1.988, 1.716, 1.520, 1.380, 1.270, 1.184,
];
const C33_BA_NU03: [f64; NROW] = [
    0.4664, 0.549, 0.6284, 0.7074, 0.7852, 0.8638, 0.9424, 1.0228, 1.100, 1.184,
];
/// Poisson's ratio of the C33 table.
const C33_TABLE_NU: f64 = 0.3;

/// Kalker's coefficients C11, C22, C23, C33 (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients<D> {
    pub c11: D,
    pub c22: D,
    pub c23: D,
    pub c33: D,
}

/// Creep coefficients of linear theory: f11, f22 [N], f23 [N·m], f33 [N·m²].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepCoefficients<D> {
    pub f11: D,
    pub f22: D,
    pub f23: D,
    pub f33: D,
}

/// Kalker's table evaluated once at one Poisson's ratio; cheap to query per contact.
#[derive(Debug, Clone, PartialEq)]
pub struct KalkerTable {
    poisson: f64,
    /// Rows g = a/b = 0.1…1: C11, C22, C23, C33.
    ab: [[f64; 4]; NROW],
    /// Rows g = b/a = 0.1…1: C11, C22, C23, C33.
    ba: [[f64; 4]; NROW],
}

/// Parabola through (ν_i, 1/C_i), i = 0, 1, 2, evaluated at ν (CONTACT `linrol`).
fn interpolate_in_nu(c: [f64; 3], nu: f64) -> f64 {
    let [n0, n1, n2] = NU_COLUMNS;
    let l0 = (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2));
    let l1 = (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2));
    let l2 = (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1));
    1.0 / (l0 / c[0] + l1 / c[1] + l2 / c[2])
}

impl KalkerTable {
    /// The table at Poisson's ratio `poisson` ∈ [0, 0.5].
    pub fn new(poisson: f64) -> Self {
        let nu = poisson.clamp(0.0, 0.5);
        let mut ab = [[0.0; 4]; NROW];
        let mut ba = [[0.0; 4]; NROW];
        for i in 0..NROW {
            ab[i] = [
                interpolate_in_nu(C11_AB[i], nu),
                interpolate_in_nu(C22_AB[i], nu),
                interpolate_in_nu(C23_AB[i], nu),
                C33_AB_NU03[i],
            ];
            ba[i] = [
                interpolate_in_nu(C11_BA[i], nu),
                interpolate_in_nu(C22_BA[i], nu),
                interpolate_in_nu(C23_BA[i], nu),
                C33_BA_NU03[i],
            ];
        }
        Self {
            poisson: nu,
            ab,
            ba,
        }
    }

    /// Poisson's ratio of this table.
    pub fn poisson(&self) -> f64 {
        self.poisson
    }

    /// C11, C22, C23, C33 for semi-axes a (rolling direction) and b (lateral), any unit.
    /// Inside the table (0.1 ≤ a/b ≤ 10) linear in g = min(a/b, b/a) on the active row
    /// interval, so derivatives follow that interval.
    #[inline]
    pub fn coefficients<D: DualNum<Primitive = f64> + Copy>(
        &self,
        a: D,
        b: D,
    ) -> KalkerCoefficients<D> {
        let a_le_b = a.re() <= b.re();
        let g = if a_le_b { a / b } else { b / a };
        if g.re() < 0.1 {
            return self.asymptotic(g, a_le_b);
        }
        let rows = if a_le_b { &self.ab } else { &self.ba };
        // Rows are at g = 0.1 (i+1); the last interval also takes g = 1.
        // g ≥ 0.1 here: the truncating cast is the floor (and no libm call)
        let i = (((g.re() - 0.1) * 10.0) as usize).min(NROW - 2);
        let t = (g - 0.1 * (i + 1) as f64) * 10.0;
        let lerp = |j: usize| t * (rows[i + 1][j] - rows[i][j]) + rows[i][j];
        KalkerCoefficients {
            c11: lerp(0),
            c22: lerp(1),
            c23: lerp(2),
            c33: lerp(3),
        }
    }

    /// Slender-ellipse asymptotes for g < 0.1 (CONTACT `linrol`, see
    /// `kalker_C11_C22_C23_table.csv.source.txt`); Λ = ln(16/g²).
    fn asymptotic<D: DualNum<Primitive = f64> + Copy>(
        &self,
        g: D,
        a_le_b: bool,
    ) -> KalkerCoefficients<D> {
        let nu = self.poisson;
        let ln4 = 4f64.ln();
        if a_le_b {
            // a ≪ b: the 2-D (Carter) limits; C23 from CONTACT; C33 from strip theory,
            // C33 = π²/(16(1−ν)g) (integrating the 2-D longitudinal coefficient over strips).
            let ln16g = (g.recip() * 16.0).ln();
            KalkerCoefficients {
                c11: D::from(PI * PI / (4.0 * (1.0 - nu))),
                c22: D::from(PI * PI / 4.0),
                c23: g.sqrt() * (PI / (3.0 * (1.0 - nu))) * ((ln16g - 5.0) * nu + 1.0),
                c33: g.recip() * (PI * PI / (16.0 * (1.0 - C33_TABLE_NU))),
            }
        } else {
            // a ≫ b (g = b/a).
            let lam = (g * g).recip().ln() + 16f64.ln();
            let l2 = lam - 2.0 * nu;
            let w = lam * (1.0 - nu) + 2.0 * nu;
            KalkerCoefficients {
                c11: (l2 * g).recip() * (2.0 * PI) * (l2.recip() * (3.0 - ln4) + 1.0),
                c22: (g * w).recip() * (2.0 * PI) * (w.recip() * ((1.0 - nu) * (3.0 - ln4)) + 1.0),
                c23: (g * g.sqrt() * (lam * (1.0 - nu) - 2.0 + 4.0 * nu) * 3.0).recip()
                    * (2.0 * PI),
                // Held at its a/b = 10 value (see the module header).
                c33: D::from(self.ba[0][3]),
            }
        }
    }

    /// Creep coefficients f11 = G c² C11, f22 = G c² C22, f23 = G c³ C23, f33 = G c⁴ C33 with
    /// c = √(ab), for semi-axes a, b [m] and shear modulus G [Pa] (Kalker 1967; Kalker 1990).
    #[inline]
    pub fn creep_coefficients<D: DualNum<Primitive = f64> + Copy>(
        &self,
        a: D,
        b: D,
        shear: f64,
    ) -> CreepCoefficients<D> {
        self.coefficients(a, b).dimensional(a, b, shear)
    }
}

impl<D: DualNum<Primitive = f64> + Copy> KalkerCoefficients<D> {
    /// f11 = G c² C11, f22 = G c² C22, f23 = G c³ C23, f33 = G c⁴ C33 with c = √(ab), for
    /// semi-axes a, b [m] and shear modulus G [Pa] (Kalker 1967; `docs/sources.md`
    /// \[Kalker 1967\]).
    #[inline]
    pub fn dimensional(&self, a: D, b: D, shear: f64) -> CreepCoefficients<D> {
        let c2 = a * b;
        let c1 = c2.sqrt();
        CreepCoefficients {
            f11: c2 * self.c11 * shear,
            f22: c2 * self.c22 * shear,
            f23: c2 * c1 * self.c23 * shear,
            f33: c2 * c2 * self.c33 * shear,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE_E3: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../validation/data/kalker/kalker_C11_C22_C23_table.csv"
    );
    const TABLE_NU03: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../validation/data/kalker/kalker_nu0.3_with_C33.csv"
    );

    /// Rows of a Kalker CSV: (side "a/b" or "b/a", numeric fields after the first column).
    fn read_rows(path: &str) -> Vec<(String, Vec<f64>)> {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("ratio_type") && !l.is_empty())
            .map(|l| {
                let mut it = l.split(',');
                let side = it.next().unwrap().to_string();
                (side, it.map(|v| v.trim().parse().unwrap()).collect())
            })
            .collect()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn kalker1990_table_e3_transcribed_from_the_data_file() {
        let rows = read_rows(TABLE_E3);
        assert_eq!(rows.len(), 2 * NROW);
        for (side, v) in &rows {
            let g = v[0];
            let i = (g * 10.0).round() as usize - 1;
            let (c11, c22, c23) = if side == "a/b" {
                (C11_AB[i], C22_AB[i], C23_AB[i])
            } else {
                (C11_BA[i], C22_BA[i], C23_BA[i])
            };
            assert_eq!([v[2], v[3], v[4]], c11, "{side} {g}");
            assert_eq!([v[5], v[6], v[7]], c22, "{side} {g}");
            assert_eq!([v[8], v[9], v[10]], c23, "{side} {g}");
        }
        // The documented typo is not ours.
        assert_eq!(C23_AB[7][1], 1.25);
    }

    #[test]
    fn table_is_reproduced_at_its_grid_points() {
        for (k, nu) in NU_COLUMNS.iter().enumerate() {
            let t = KalkerTable::new(*nu);
            for i in 0..NROW {
                let g = 0.1 * (i + 1) as f64;
                let c = t.coefficients::<f64>(g, 1.0);
                assert!(rel(c.c11, C11_AB[i][k]) < 1e-12 && rel(c.c23, C23_AB[i][k]) < 1e-12);
                let c = t.coefficients::<f64>(1.0, g);
                assert!(rel(c.c22, C22_BA[i][k]) < 1e-12 && rel(c.c23, C23_BA[i][k]) < 1e-12);
            }
        }
    }

    #[test]
    fn nu03_secondary_table_against_contact_interpolation() {
        // The ν = 0.3 file is linear in ν; CONTACT's rule (parabolic in 1/C) differs by up to
        // 2.5 % (docs/sources.md [Kalker 1990]), largest at C23, a/b = 0.1: 0.5117 vs 0.5246.
        let t = KalkerTable::new(0.3);
        let mut worst: f64 = 0.0;
        for (side, v) in read_rows(TABLE_NU03) {
            let g = v[0];
            let i = (g * 10.0).round() as usize - 1;
            let (a, b) = if side == "a/b" { (g, 1.0) } else { (1.0, g) };
            let c = t.coefficients::<f64>(a, b);
            for (got, want) in [(c.c11, v[2]), (c.c22, v[3]), (c.c23, v[4])] {
                worst = worst.max(rel(got, want));
            }
            // C33 is taken from this file as it is.
            let c33 = if side == "a/b" {
                C33_AB_NU03[i]
            } else {
                C33_BA_NU03[i]
            };
            assert_eq!(c33, v[5]);
            assert!(rel(c.c33, v[5]) < 1e-12);
        }
        assert!(worst < 0.026, "{worst}");
        let c = t.coefficients::<f64>(0.1, 1.0);
        assert!((c.c23 - 0.5117).abs() < 5e-5, "{}", c.c23);
    }

    #[test]
    fn slender_asymptotes_meet_the_table_at_g_0_1() {
        // The asymptotes are exact only as g → 0; at g = 0.1 they should be close to the
        // table (a few per cent), which checks both the formulas and the table ends.
        for nu in NU_COLUMNS {
            let t = KalkerTable::new(nu);
            for a_le_b in [true, false] {
                let tab = t.coefficients::<f64>(
                    if a_le_b { 0.1 } else { 1.0 },
                    if a_le_b { 1.0 } else { 0.1 },
                );
                let asy = t.asymptotic::<f64>(0.1, a_le_b);
                for (x, y, name) in [
                    (asy.c11, tab.c11, "C11"),
                    (asy.c22, tab.c22, "C22"),
                    (asy.c23, tab.c23, "C23"),
                ] {
                    assert!(rel(x, y) < 0.06, "nu {nu} a<=b {a_le_b} {name}: {x} vs {y}");
                }
            }
        }
    }

    #[test]
    fn c33_strip_theory_limit_cross_checks_the_secondary_table() {
        // Strip theory gives C33 → π²/(16(1−ν)g) as g = a/b → 0 (independent of the C33
        // source). The ν = 0.3 table must approach it: ratio table/asymptote → 1 as g falls.
        let asy = |g: f64| PI * PI / (16.0 * 0.7 * g);
        let r: Vec<f64> = (0..4)
            .map(|i| C33_AB_NU03[i] / asy(0.1 * (i + 1) as f64))
            .collect();
        assert!(r.windows(2).all(|w| w[0] < w[1]), "{r:?}");
        assert!(r[0] > 1.0 && r[0] < 1.02, "{r:?}");
    }

    #[test]
    fn c33_secondary_table_is_the_linear_nu_mix_of_kalkers_nu025_column() {
        // Kalker's ν = 0.25 C33 column for a/b = 0.1…1 (textbook values quoted in
        // docs/sources.md [Kalker 1990], a source independent of the ν = 0.3 file).
        // The ν = 0.3 file's C11–C23 are 0.8·C(0.25) + 0.2·C(0.5); if its C33 was built the
        // same way, C(0.5) = 5·C(0.3) − 4·C(0.25) must come out as a table of 3-digit values,
        // decreasing in a/b and approaching the strip limit π²/(16·0.5·g) as g → 0.
        let nu025 = [8.28, 4.27, 2.96, 2.32, 1.93, 1.68, 1.50, 1.37, 1.27, 1.19];
        let implied: Vec<f64> = (0..NROW)
            .map(|i| 5.0 * C33_AB_NU03[i] - 4.0 * nu025[i])
            .collect();
        for x in &implied {
            assert!(
                (x * 100.0 - (x * 100.0).round()).abs() < 1e-9,
                "{implied:?}"
            );
        }
        assert!(implied.windows(2).all(|w| w[0] > w[1]), "{implied:?}");
        let strip = PI * PI / (16.0 * 0.5 * 0.1);
        assert!(rel(implied[0], strip) < 0.06, "{} vs {strip}", implied[0]);
    }

    #[test]
    fn c33_published_asymptote_for_long_ellipses_disagrees_with_the_table() {
        // The a/b > 10 asymptote quoted with the C33 table,
        // C33 = (π/4)[1 − (νΛ−2)/((1−ν)Λ−2+4ν)], gives 0.747 at b/a = 0.1 against the
        // table's 0.4664: not used (C33 is held at the table end instead).
        let (nu, g) = (0.3, 0.1f64);
        let lam = (16.0 / (g * g)).ln();
        let quoted = PI / 4.0 * (1.0 - (nu * lam - 2.0) / ((1.0 - nu) * lam - 2.0 + 4.0 * nu));
        assert!(rel(quoted, C33_BA_NU03[0]) > 0.5);
        let t = KalkerTable::new(0.3);
        assert_eq!(t.coefficients::<f64>(1.0, 0.05).c33, C33_BA_NU03[0]);
    }

    #[test]
    fn corail_static_wheel_worked_example_coefficients() {
        // Worked example (docs/sources.md [Johnson 1985]): a = 5.65 mm, b = 4.34 mm → C33 ≈ 1.00
        // (ν = 0.3 table, linear in the ratio); C11 4.63, C22 4.14, C23 1.85 from the ν = 0.3 (linear-in-ν) table.
        let t = KalkerTable::new(0.3);
        let c = t.coefficients::<f64>(5.65e-3, 4.34e-3);
        assert!((c.c33 - 1.00).abs() < 0.005, "{}", c.c33);
        // CONTACT's ν rule gives values within 1 % of those.
        assert!(rel(c.c11, 4.63) < 0.01 && rel(c.c22, 4.14) < 0.01 && rel(c.c23, 1.85) < 0.01);
        let f = t.creep_coefficients::<f64>(5.65e-3, 4.34e-3, 8.08e10);
        assert!(rel(f.f33, 48.5) < 0.01, "{}", f.f33);
    }

    #[test]
    fn dual_derivatives_of_creep_coefficients() {
        use num_dual::{DualSVec64, gradient};
        let t = KalkerTable::new(0.28);
        // Points off the table rows: at a row the derivative is one-sided (interval kink).
        for x0 in [
            [7.257e-3, 5.155e-3],
            [3e-3, 6.3e-3],
            [1e-3, 20e-3],
            [20e-3, 1e-3],
            [6.3e-3, 3e-3],
        ] {
            for out in 0..4 {
                let (_, g) = gradient(
                    |v: nalgebra::SVector<DualSVec64<2>, 2>| {
                        let f = t.creep_coefficients(v[0], v[1], 8.2e10);
                        [f.f11, f.f22, f.f23, f.f33][out]
                    },
                    &nalgebra::SVector::from(x0),
                );
                let f = |a: f64, b: f64| {
                    let f = t.creep_coefficients(a, b, 8.2e10);
                    [f.f11, f.f22, f.f23, f.f33][out]
                };
                let h = 1e-9;
                let fa = (f(x0[0] + h, x0[1]) - f(x0[0] - h, x0[1])) / (2.0 * h);
                let fb = (f(x0[0], x0[1] + h) - f(x0[0], x0[1] - h)) / (2.0 * h);
                assert!(rel(g[0], fa) < 1e-5 && rel(g[1], fb) < 1e-5, "{x0:?} {out}");
            }
        }
    }
}
