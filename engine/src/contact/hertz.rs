//! Hertz theory of the elliptic contact patch between wheel and rail.
//!
//! From the normal load and the two relative principal curvatures of the undeformed surfaces,
//! this module computes the semi-axes of the contact ellipse, the approach of distant points,
//! the normal contact stiffness and the peak pressure (K.L. Johnson, *Contact Mechanics*,
//! 1985, ch. 4). The ellipse eccentricity is found from Hertz's elliptic-integral relation,
//! solved to machine precision; the complete elliptic integrals come from the
//! arithmetic–geometric mean ([`hertz_shape`], [`hertz_ellipse`]). [`HertzTable`] holds the
//! same solution tabulated once (cubic Hermite in −ln(1−cos θ), within 1e-10 of the direct
//! solution) for the per-contact hot path. Every function is generic over a `num_dual` scalar so that
//! calling it with dual numbers gives exact first derivatives (the Jacobian) with respect to
//! the inputs, and calling it with `f64` costs nothing extra.
//!
//! It does not find contact points or curvatures (the contact geometry does) and knows
//! nothing about tangential forces (`creep_force`, `fastsim`). Both bodies are taken of the
//! same material, as for steel on steel.

use std::f64::consts::PI;
use std::fmt;

use num_dual::{Dual64, DualNum};

/// Elastic constants of wheel and rail (the same material for both bodies).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E [Pa].
    pub young: f64,
    /// Poisson's ratio ν [-].
    pub poisson: f64,
    /// Shear modulus G [Pa], used by Kalker's theory.
    pub shear: f64,
}

/// Why a [`Material`] could not be built (the loader turns this into a diagnostic).
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidMaterial(pub String);

impl fmt::Display for InvalidMaterial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InvalidMaterial {}

impl Material {
    /// An isotropic material from E and ν, with G = E / (2(1+ν)).
    pub fn new(young: f64, poisson: f64) -> Result<Self, InvalidMaterial> {
        Self::check(young, poisson)?;
        Ok(Self {
            young,
            poisson,
            shear: young / (2.0 * (1.0 + poisson)),
        })
    }

    /// An isotropic material from G and ν (as data sets such as CONTACT's give them), with
    /// E = 2G(1+ν).
    pub fn from_shear(shear: f64, poisson: f64) -> Result<Self, InvalidMaterial> {
        Self::new(2.0 * shear * (1.0 + poisson), poisson)
    }

    /// Wheel and rail steel: E = 2.1e11 Pa, ν = 0.3 (the common textbook choice,
    /// `docs/sources.md` \[Johnson 1985\], material data).
    pub fn steel() -> Self {
        Self {
            young: 2.1e11,
            poisson: 0.3,
            shear: 2.1e11 / 2.6,
        }
    }

    fn check(young: f64, poisson: f64) -> Result<(), InvalidMaterial> {
        if !(young.is_finite() && young > 0.0) {
            return Err(InvalidMaterial(format!(
                "Young's modulus must be positive, got {young} Pa"
            )));
        }
        if !(0.0..0.5).contains(&poisson) {
            return Err(InvalidMaterial(format!(
                "Poisson's ratio must lie in [0, 0.5), got {poisson}"
            )));
        }
        Ok(())
    }

    /// Contact modulus E* with 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 for two equal bodies
    /// (Johnson 1985, eq. 4.22).
    pub fn contact_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 - self.poisson * self.poisson))
    }
}

/// Why Hertz theory cannot be applied to the given curvatures.
#[derive(Debug, Clone, PartialEq)]
pub enum HertzError {
    /// A relative principal curvature is not positive: the surfaces do not form a point
    /// contact (they are conformal or touch along a line).
    NotPointContact { a_curv: f64, b_curv: f64 },
}

impl fmt::Display for HertzError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HertzError::NotPointContact { a_curv, b_curv } => write!(
                f,
                "Hertz contact needs positive relative curvatures, got A = {a_curv} 1/m, \
                 B = {b_curv} 1/m (conformal or line contact)"
            ),
        }
    }
}

impl std::error::Error for HertzError {}

impl From<HertzError> for crate::diag::Error {
    fn from(e: HertzError) -> Self {
        crate::diag::Error::Numerical(e.to_string())
    }
}

/// Complete elliptic integrals K(e) and E(e) of modulus e, given the complementary modulus
/// k = √(1−e²) ∈ (0, 1] (for a Hertz ellipse k is the ratio of the semi-axes, minor/major).
///
/// Arithmetic–geometric mean (Abramowitz & Stegun 1964, 17.6.1–17.6.4):
/// a₀ = 1, g₀ = k, c₀² = e²; aₙ₊₁ = (aₙ+gₙ)/2, gₙ₊₁ = √(aₙgₙ), cₙ₊₁ = (aₙ−gₙ)/2;
/// K = π/(2a_N), E = K (1 − Σ 2ⁿ⁻¹ cₙ²). Also returns S' = Σ_{n≥1} 2ⁿ⁻¹ cₙ², the part of the
/// sum that the eccentricity relation needs without cancellation.
fn elliptic_k_e<D: DualNum<Primitive = f64> + Copy>(k: D) -> (D, D, D) {
    let mut a = D::one();
    let mut g = k;
    let e2 = D::one() - k * k;
    let mut weight = 0.5;
    let mut sum_tail = D::zero();
    // Quadratic convergence: once cₙ ≤ 1e-9 aₙ, aₙ₊₁ is within cₙ²/(4a) ≈ 1e-19 of the limit
    // and later terms of the sum are below 1e-18: stop there (5–7 iterations for k ≥ 1e-6).
    for _ in 0..40 {
        let c = (a - g) * 0.5;
        let a_next = (a + g) * 0.5;
        g = (a * g).sqrt();
        a = a_next;
        weight *= 2.0;
        sum_tail += c * c * weight;
        if c.re().abs() <= 1e-9 * a.re() {
            break;
        }
    }
    let kk = D::from(PI) / (a * 2.0);
    let s = e2 * 0.5 + sum_tail;
    (kk, kk * (D::one() - s), sum_tail)
}

/// The eccentricity relation of Hertz theory, ρ(k) = (B−A)/(A+B) for a ratio k = b/a ≤ 1 of
/// the semi-axes (Johnson 1985, eqs. 4.39–4.41):
/// ρ = [(1/k²+1)E − 2K] / [(1/k²−1)E], written as ρ = (m S − 2S')/(m (1−S)) with m = 1−k²,
/// S = m/2 + S' to avoid the cancellation of the textbook form near k = 1.
fn eccentricity_relation<D: DualNum<Primitive = f64> + Copy>(k: D) -> (D, D, D) {
    let (kk, ee, s_tail) = elliptic_k_e(k);
    let m = D::one() - k * k;
    let s = m * 0.5 + s_tail;
    let rho = if m.re() == 0.0 {
        // Circle: ρ = 0 with dρ/dk = −3/4 (series ρ ≈ 3e²/8 of the relation).
        (k - 1.0) * (-0.75)
    } else {
        (m * s - s_tail * 2.0) / (m * (D::one() - s))
    };
    (rho, kk, ee)
}

/// Shape of a Hertz contact: everything that depends on the curvatures only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzShape<D> {
    /// Sum of the relative curvatures A + B [1/m].
    pub curvature_sum: D,
    /// Ratio of the semi-axes, minor/major (k ≤ 1).
    pub ratio: D,
    /// Hertz coefficients m (major axis) and n (minor axis): semi-axes m·α and n·α.
    pub m: D,
    pub n: D,
    /// Approach coefficient r_δ = 2K/(π m): δ = r_δ α² (A+B).
    pub r_delta: D,
    /// Whether the major axis lies along the rolling direction x (A ≤ B).
    pub major_along_x: bool,
}

/// Hertz contact patch and normal stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact<D> {
    /// Semi-axis along the rolling direction x of the contact frame [m].
    pub a: D,
    /// Semi-axis across (y of the contact frame) [m].
    pub b: D,
    /// Approach of distant points of the two bodies δ [m].
    pub approach: D,
    /// Normal contact stiffness dN/dδ = 3N/(2δ) [N/m].
    pub stiffness: D,
    /// Peak pressure p₀ = 3N/(2πab) [Pa].
    pub max_pressure: D,
}

impl<D: DualNum<Primitive = f64> + Copy> HertzContact<D> {
    /// No contact (zero or tensile normal force): every quantity is zero.
    pub fn none() -> Self {
        Self {
            a: D::zero(),
            b: D::zero(),
            approach: D::zero(),
            stiffness: D::zero(),
            max_pressure: D::zero(),
        }
    }
}

/// Solve ρ(k) = rho for k ∈ (0, 1] in `f64`, returning k and the values and derivatives
/// (with respect to k) of ρ, K and E there.
///
/// Newton's method on H(u) = ln(1 − ρ(eᵘ)) − ln(1 − rho), u = ln k, which is close to linear
/// both for slender ellipses (1 − ρ ∝ k² ln(4/k)) and near the circle (1 − ρ ≈ 1 − 3(1−k)/4),
/// safeguarded by bisection. It stops at |ρ(k) − rho| ≤ 1e-10 (1 − rho): the final dual step
/// of [`hertz_shape`] is one more Newton step, which leaves an error of order 1e-20.
fn solve_ratio(rho: f64) -> (f64, Dual64, Dual64, Dual64) {
    let eval = |k: f64| eccentricity_relation(Dual64::from(k).derivative());
    if rho <= 0.0 {
        let (r, kk, ee) = eval(1.0);
        return (1.0, r, kk, ee);
    }
    let target = (1.0 - rho).ln();
    // Bracket in u = ln k: ρ decreases from 1 (k→0) to 0 (k=1). k = 1e-9 is a/b = 1e9.
    let (mut lo, mut hi) = ((1e-9f64).ln(), 0.0f64);
    // Initial guess b/a ≈ (A/B)^(2/3) (Greenwood's approximation; A/B = (1−ρ)/(1+ρ)).
    let mut u = (((1.0 - rho) / (1.0 + rho)).powf(2.0 / 3.0))
        .ln()
        .clamp(lo, hi);
    let mut k = u.exp();
    let mut out = eval(k);
    for _ in 0..60 {
        let r = out.0.re - rho;
        if r.abs() <= 1e-10 * (1.0 - rho) {
            break;
        }
        if r > 0.0 {
            lo = u; // ρ too large: k too small
        } else {
            hi = u;
        }
        let h = (1.0 - out.0.re).ln() - target;
        let dh_du = -out.0.eps * k / (1.0 - out.0.re);
        let mut step = -h / dh_du;
        if !(step.is_finite() && (lo..=hi).contains(&(u + step))) {
            step = 0.5 * (lo + hi) - u;
        }
        u += step;
        k = u.exp();
        out = eval(k);
        if hi - lo < 1e-15 {
            break;
        }
    }
    (k, out.0, out.1, out.2)
}

/// Hertz shape coefficients from the relative principal curvatures
/// A = ½(1/R_wx + 1/R_rx) (rolling direction) and B = ½(1/R_wy + 1/R_ry) (lateral), in 1/m.
///
/// The semi-axis ratio solves cos θ = |B−A|/(A+B) = ρ(k) (Johnson 1985, eq. 4.41) to machine
/// precision; its derivatives follow from the implicit-function theorem, dk = dρ/ρ'(k), so
/// dual-number inputs give exact first derivatives (not second derivatives).
pub fn hertz_shape<D: DualNum<Primitive = f64> + Copy>(
    a_curv: D,
    b_curv: D,
) -> Result<HertzShape<D>, HertzError> {
    let (ar, br) = (a_curv.re(), b_curv.re());
    check_curvatures(ar, br)?;
    let sum = a_curv + b_curv;
    let major_along_x = ar <= br;
    let rho = if major_along_x {
        (b_curv - a_curv) / sum
    } else {
        (a_curv - b_curv) / sum
    };
    let [k, m, n, r_delta] = shape_from_rho(rho);
    Ok(HertzShape {
        curvature_sum: sum,
        ratio: k,
        m,
        n,
        r_delta,
        major_along_x,
    })
}

/// Check the curvatures of a point contact.
fn check_curvatures(a_curv: f64, b_curv: f64) -> Result<(), HertzError> {
    if a_curv > 0.0 && b_curv > 0.0 && a_curv.is_finite() && b_curv.is_finite() {
        Ok(())
    } else {
        Err(HertzError::NotPointContact { a_curv, b_curv })
    }
}

/// Ratio k, coefficients m, n and r_δ for ρ = cos θ = |B−A|/(A+B) ∈ [0, 1).
fn shape_from_rho<D: DualNum<Primitive = f64> + Copy>(rho: D) -> [D; 4] {
    let (k0, rho0, kk0, ee0) = solve_ratio(rho.re());
    // One Newton step in the dual type carries the derivatives: k = k0 + (ρ − ρ(k0))/ρ'(k0).
    let dk = (rho - rho0.re) / rho0.eps;
    let k = dk + k0;
    // K(k), E(k) to first order around the converged k0 (exact first derivatives).
    let kk = dk * kk0.eps + kk0.re;
    let ee = dk * ee0.eps + ee0.re;
    // m = [2E/(πk²)]^(1/3), n = [2Ek/π]^(1/3), r_δ = 2K/(πm) (Johnson 1985, eqs. 4.36–4.40
    // rewritten with k = b/a; header of validation/data/kalker/hertz_m_n_vs_theta_computed.csv).
    let m = (ee * 2.0 / (k * k * PI)).cbrt();
    let n = (ee * k * (2.0 / PI)).cbrt();
    let r_delta = kk * 2.0 / (m * PI);
    [k, m, n, r_delta]
}

/// Grid of [`HertzTable`] in s = −ln(1 − ρ): two uniform segments, finer near the circle
/// (s → 0) where the coefficients have large fourth derivatives (d⁴k/ds⁴ ≈ 55). Beyond
/// `TABLE_S_MAX` (ρ = 1 − 4.5e-5, a/b ≈ 400) the relation is solved directly.
const TABLE_S_SPLIT: f64 = 2.0;
const TABLE_S_MAX: f64 = 10.0;
const TABLE_N_NEAR: usize = 400;
const TABLE_N_FAR: usize = 600;

/// Node i of the table grid.
fn table_node(i: usize) -> f64 {
    if i <= TABLE_N_NEAR {
        TABLE_S_SPLIT * i as f64 / TABLE_N_NEAR as f64
    } else {
        TABLE_S_SPLIT
            + (TABLE_S_MAX - TABLE_S_SPLIT) * (i - TABLE_N_NEAR) as f64 / TABLE_N_FAR as f64
    }
}

/// The shape coefficients k, m, n, r_δ tabulated once against s = −ln(1 − ρ) from the exact
/// solution of the eccentricity relation (values and exact s-derivatives at the nodes), and
/// interpolated by cubic Hermite polynomials: the per-contact fast path of [`hertz_shape`].
/// Interpolation error ≤ 1e-10 relative (tested against the direct solution); the derivatives
/// are those of the interpolant, hence consistent with the values (first derivatives only,
/// like the direct solution).
#[derive(Debug, Clone, PartialEq)]
pub struct HertzTable {
    /// Per interval and coefficient, the cubic c0 + c1 t + c2 t² + c3 t³ in t ∈ [0, 1].
    cubics: Vec<[[f64; 4]; 4]>,
}

impl HertzTable {
    /// Compute the table (1000 direct solutions, about a millisecond).
    pub fn new() -> Self {
        let node = |i: usize, h: f64| {
            let s = Dual64::from(table_node(i)).derivative();
            let rho = Dual64::from(1.0) - (-s).exp();
            shape_from_rho(rho).map(|v| (v.re, v.eps * h))
        };
        let n = TABLE_N_NEAR + TABLE_N_FAR;
        let mut cubics = Vec::with_capacity(n);
        for i in 0..n {
            let h = table_node(i + 1) - table_node(i);
            let (y0, y1) = (node(i, h), node(i + 1, h));
            cubics.push(std::array::from_fn(|j| {
                // Hermite cubic through (y0, h y0') and (y1, h y1') in t ∈ [0, 1].
                let ((y0, d0), (y1, d1)) = (y0[j], y1[j]);
                [
                    y0,
                    d0,
                    3.0 * (y1 - y0) - 2.0 * d0 - d1,
                    2.0 * (y0 - y1) + d0 + d1,
                ]
            }));
        }
        Self { cubics }
    }

    /// The process-wide table, computed on first use.
    pub fn global() -> &'static HertzTable {
        static TABLE: std::sync::OnceLock<HertzTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(HertzTable::new)
    }

    /// Same as [`hertz_shape`], interpolated (direct solution beyond the table).
    #[inline]
    pub fn shape<D: DualNum<Primitive = f64> + Copy>(
        &self,
        a_curv: D,
        b_curv: D,
    ) -> Result<HertzShape<D>, HertzError> {
        check_curvatures(a_curv.re(), b_curv.re())?;
        let sum = a_curv + b_curv;
        let major_along_x = a_curv.re() <= b_curv.re();
        // 1 − ρ = 2 min(A, B)/(A+B), without cancellation.
        let one_minus_rho = if major_along_x { a_curv } else { b_curv } * 2.0 / sum;
        let s = -one_minus_rho.ln();
        let [k, m, n, r_delta] = if s.re() < TABLE_S_MAX {
            let (i, t) = if s.re() < TABLE_S_SPLIT {
                let scale = TABLE_N_NEAR as f64 / TABLE_S_SPLIT;
                let i = ((s.re() * scale).max(0.0) as usize).min(TABLE_N_NEAR - 1);
                (i, s * scale - i as f64)
            } else {
                let scale = TABLE_N_FAR as f64 / (TABLE_S_MAX - TABLE_S_SPLIT);
                let x = (s.re() - TABLE_S_SPLIT) * scale;
                let j = (x.max(0.0) as usize).min(TABLE_N_FAR - 1);
                (TABLE_N_NEAR + j, (s - TABLE_S_SPLIT) * scale - j as f64)
            };
            // Cubic and its slope in f64 at the real part, then one first-order dual step:
            // exact first derivatives at a quarter of the dual arithmetic of Horner in D.
            let c = &self.cubics[i];
            let t0 = t.re();
            let dt = t - t0;
            std::array::from_fn(|j| {
                let [c0, c1, c2, c3] = c[j];
                let value = t0 * (t0 * (t0 * c3 + c2) + c1) + c0;
                let slope = t0 * (t0 * 3.0 * c3 + 2.0 * c2) + c1;
                dt * slope + value
            })
        } else {
            shape_from_rho(D::one() - one_minus_rho)
        };
        Ok(HertzShape {
            curvature_sum: sum,
            ratio: k,
            m,
            n,
            r_delta,
            major_along_x,
        })
    }
}

impl Default for HertzTable {
    fn default() -> Self {
        Self::new()
    }
}

impl<D: DualNum<Primitive = f64> + Copy> HertzShape<D> {
    /// The contact under normal force `normal_force` [N]; zero or tension gives
    /// [`HertzContact::none`].
    #[inline]
    pub fn contact(&self, normal_force: D, mat: &Material) -> HertzContact<D> {
        if normal_force.re() <= 0.0 {
            return HertzContact::none();
        }
        // α = [3N/(4E*(A+B))]^(1/3); a = mα, b = nα (Johnson 1985, eq. 4.36).
        let alpha =
            (normal_force * 3.0 / (self.curvature_sum * (4.0 * mat.contact_modulus()))).cbrt();
        let major = self.m * alpha;
        let minor = self.n * alpha;
        let (a, b) = if self.major_along_x {
            (major, minor)
        } else {
            (minor, major)
        };
        // δ = r_δ α² (A+B); k_N = dN/dδ = 3N/(2δ) since N ∝ δ^(3/2) (Johnson 1985, eq. 4.37).
        let approach = self.r_delta * alpha * alpha * self.curvature_sum;
        HertzContact {
            a,
            b,
            approach,
            stiffness: normal_force * 1.5 / approach,
            max_pressure: normal_force * 1.5 / (a * b * PI),
        }
    }

    /// The ellipse as a function of the normal force N at this shape: `(m_x, m_y, c)` with
    /// semi-axes `a = m_x (c N)^(1/3)` (along x) and `b = m_y (c N)^(1/3)`, i.e. the m, n of
    /// [`HertzShape::contact`] in the rolling and lateral directions and c = 3/(4E*(A+B))
    /// (Johnson 1985, eq. 4.36): what a caller needs to follow the load without recomputing
    /// the shape.
    pub fn ellipse_factors(&self, mat: &Material) -> (D, D, D) {
        let c = (self.curvature_sum * (4.0 * mat.contact_modulus())).recip() * 3.0;
        if self.major_along_x {
            (self.m, self.n, c)
        } else {
            (self.n, self.m, c)
        }
    }

    /// Hertz constant K_H of N = K_H δ^(3/2) [N/m^(3/2)], for contact from a penetration:
    /// K_H = 4E* / (3 r_δ^(3/2) (A+B)^(1/2)) (from δ = r_δ α² (A+B), Johnson 1985 eq. 4.37).
    pub fn hertz_constant(&self, mat: &Material) -> D {
        let r = self.r_delta;
        (r * r * r * self.curvature_sum).sqrt().recip() * (4.0 * mat.contact_modulus() / 3.0)
    }
}

/// Contact ellipse, approach and stiffness from the normal force [N] and the relative
/// curvatures A (rolling direction) and B (lateral) [1/m]. See [`hertz_shape`].
pub fn hertz_ellipse<D: DualNum<Primitive = f64> + Copy>(
    normal_force: D,
    a_curv: D,
    b_curv: D,
    mat: &Material,
) -> Result<HertzContact<D>, HertzError> {
    Ok(hertz_shape(a_curv, b_curv)?.contact(normal_force, mat))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::textdata::Table;
    use num_dual::{DualSVec64, first_derivative, gradient};
    use std::path::Path;

    const HERTZ_TABLE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../validation/data/kalker/hertz_m_n_vs_theta_computed.csv"
    );

    /// (A, B) with A ≤ B for a given θ: cos θ = (B−A)/(A+B) with A+B = 1.
    fn curvatures(theta_deg: f64) -> (f64, f64) {
        let c = theta_deg.to_radians().cos();
        ((1.0 - c) / 2.0, f64::midpoint(1.0, c))
    }

    #[test]
    fn elliptic_integrals_known_values() {
        // K(0) = E(0) = π/2; K(1/√2) = Γ(1/4)²/(4√π) = 1.854074677301372,
        // E(1/√2) = 1.350643881047675 (Abramowitz & Stegun 1964, table 17.1, m = 0.5).
        let (k0, e0, _) = elliptic_k_e::<f64>(1.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        let (k, e, _) = elliptic_k_e::<f64>(0.5f64.sqrt());
        assert!((k - 1.854074677301372).abs() < 1e-14, "{k}");
        assert!((e - 1.350643881047675).abs() < 1e-14, "{e}");
    }

    #[test]
    fn johnson1985_ch4_m_n_against_computed_table() {
        let t = Table::read(Path::new(HERTZ_TABLE)).unwrap();
        let theta = t.column_named("theta_deg").unwrap();
        let cols: Vec<Vec<f64>> = ["k_b_over_a", "m", "n", "r_delta", "K_e", "E_e"]
            .iter()
            .map(|c| t.column_named(c).unwrap())
            .collect();
        for i in 0..theta.len() {
            let (a, b) = curvatures(theta[i]);
            let s = hertz_shape::<f64>(a, b).unwrap();
            let (kk, ee, _) = elliptic_k_e::<f64>(s.ratio);
            let got = [s.ratio, s.m, s.n, s.r_delta, kk, ee];
            for (j, &g) in got.iter().enumerate() {
                let want = cols[j][i];
                // The file is printed with 6 significant digits.
                assert!(
                    (g - want).abs() <= 6e-6 * want.abs(),
                    "theta {} column {j}: {g} vs {want}",
                    theta[i]
                );
            }
        }
    }

    #[test]
    fn johnson1985_spot_checks() {
        // Widely quoted table values (data/kalker/hertz_m_n_vs_theta_computed.csv.source.txt).
        for (theta, m, n) in [(30.0, 2.731, 0.493), (60.0, 1.486, 0.717), (90.0, 1.0, 1.0)] {
            let (a, b) = curvatures(theta);
            let s = hertz_shape::<f64>(a, b).unwrap();
            assert!(
                (s.m - m).abs() < 5e-4 && (s.n - n).abs() < 5e-4,
                "{theta}: {s:?}"
            );
        }
    }

    #[test]
    fn table_interpolation_matches_the_direct_solution() {
        // Midpoints and quarter points of the intervals, where Hermite errors peak.
        let table = HertzTable::global();
        let mut worst: f64 = 0.0;
        for i in 0..4000 {
            let s = (f64::from(i) + 0.5) * TABLE_S_MAX / 4000.0;
            let one_minus_rho = (-s).exp();
            let (a, b) = (one_minus_rho / 2.0, 1.0 - one_minus_rho / 2.0);
            let d = hertz_shape::<f64>(a, b).unwrap();
            let t = table.shape::<f64>(a, b).unwrap();
            for (x, y) in [
                (t.ratio, d.ratio),
                (t.m, d.m),
                (t.n, d.n),
                (t.r_delta, d.r_delta),
            ] {
                worst = worst.max((x - y).abs() / y);
            }
        }
        assert!(worst < 1e-10, "{worst}");
        // Beyond the table: direct solution.
        let t = table.shape::<f64>(1e-7, 1.0).unwrap();
        let d = hertz_shape::<f64>(1e-7, 1.0).unwrap();
        assert_eq!(t.m, d.m);
    }

    #[test]
    fn table_derivatives_match_the_direct_solution() {
        use num_dual::Dual64;
        let table = HertzTable::global();
        for (a, b) in [(1.124, 1.667), (1.0, 1.0001), (3.0, 1.0), (0.05, 10.0)] {
            let seed = |x: f64| Dual64::from(x).derivative();
            let d = hertz_shape(seed(a), Dual64::from(b)).unwrap();
            let t = table.shape(seed(a), Dual64::from(b)).unwrap();
            for (x, y) in [(t.m, d.m), (t.n, d.n), (t.r_delta, d.r_delta)] {
                // Relative to the natural scale of a slope, value / input.
                let scale = y.eps.abs().max(y.re / a);
                assert!((x.eps - y.eps).abs() < 1e-7 * scale, "{x:?} {y:?}");
            }
        }
    }

    #[test]
    fn sphere_on_plane_matches_closed_form() {
        // Equal curvatures: a = b = (3NR/(4E*))^(1/3), δ = a²/R (Johnson 1985, eq. 4.22-4.23).
        let mat = Material::steel();
        let r = 0.3;
        let n = 10e3;
        let c = hertz_ellipse::<f64>(n, 0.5 / r, 0.5 / r, &mat).unwrap();
        let a = (3.0 * n * r / (4.0 * mat.contact_modulus())).cbrt();
        assert!((c.a - a).abs() < 1e-12 * a && (c.b - a).abs() < 1e-12 * a);
        assert!((c.approach - a * a / r).abs() < 1e-12 * a * a / r);
    }

    #[test]
    fn corail_static_wheel_worked_example() {
        // Worked example (computed; docs/sources.md [Johnson 1985]): N = 51.5 kN, r0 = 0.445 m,
        // cone, rail crown R300.
        let mat = Material::steel();
        let n = 42e3 * 9.81 / 8.0;
        let a_curv = 0.5 / 0.445;
        let b_curv = 0.5 / 0.300;
        let c = hertz_ellipse::<f64>(n, a_curv, b_curv, &mat).unwrap();
        // Quoted to 3 significant digits: a 5.65 mm, b 4.34 mm, δ 67.3 µm, k_N 1.15e9 N/m.
        assert!((c.a * 1e3 - 5.65).abs() < 0.006, "{}", c.a);
        assert!((c.b * 1e3 - 4.34).abs() < 0.006, "{}", c.b);
        assert!((c.approach * 1e6 - 67.3).abs() < 0.06, "{}", c.approach);
        assert!((c.stiffness / 1e9 - 1.15).abs() < 0.006, "{}", c.stiffness);
    }

    #[test]
    fn hertz_constant_reproduces_the_load() {
        let mat = Material::steel();
        let s = hertz_shape::<f64>(1.124, 1.667).unwrap();
        let c = s.contact(51.5e3, &mat);
        let n = s.hertz_constant(&mat) * c.approach.powf(1.5);
        assert!((n - 51.5e3).abs() < 1e-8 * 51.5e3, "{n}");
    }

    #[test]
    fn major_axis_follows_the_smaller_curvature() {
        let mat = Material::steel();
        let c1 = hertz_ellipse::<f64>(1e4, 1.0, 3.0, &mat).unwrap();
        let c2 = hertz_ellipse::<f64>(1e4, 3.0, 1.0, &mat).unwrap();
        assert!(c1.a > c1.b);
        assert!((c1.a - c2.b).abs() < 1e-15 && (c1.b - c2.a).abs() < 1e-15);
    }

    #[test]
    fn slender_and_near_circular_ellipses_solve() {
        for rho in [0.0, 1e-14, 1e-9, 1e-4, 0.5, 0.99, 0.999_99, 0.999_999_9] {
            let (a, b) = ((1.0 - rho) / 2.0, f64::midpoint(1.0, rho));
            let s = hertz_shape::<f64>(a, b).unwrap();
            let (r, _, _) = eccentricity_relation::<f64>(s.ratio);
            assert!((r - rho).abs() < 1e-12, "rho {rho}: {r}");
        }
    }

    #[test]
    fn no_point_contact_is_an_error_not_a_panic() {
        let mat = Material::steel();
        assert!(hertz_ellipse::<f64>(1e4, 1.0, 0.0, &mat).is_err());
        assert!(hertz_ellipse::<f64>(1e4, -1.0, 2.0, &mat).is_err());
        assert!(hertz_ellipse::<f64>(1e4, f64::NAN, 2.0, &mat).is_err());
        let none = hertz_ellipse::<f64>(-5.0, 1.0, 2.0, &mat).unwrap();
        assert_eq!(none.a, 0.0);
        assert!(Material::new(2e11, 0.5).is_err() && Material::new(-1.0, 0.3).is_err());
    }

    #[test]
    fn dual_gradient_matches_central_differences() {
        let mat = Material::steel();
        let x0 = [51.5e3, 1.124, 1.667];
        let f = |x: [f64; 3]| {
            let c = hertz_ellipse::<f64>(x[0], x[1], x[2], &mat).unwrap();
            [c.a, c.b, c.approach, c.stiffness]
        };
        for out in 0..4 {
            let (_, g) = gradient(
                |v: nalgebra::SVector<DualSVec64<3>, 3>| {
                    let c = hertz_ellipse(v[0], v[1], v[2], &mat).unwrap();
                    [c.a, c.b, c.approach, c.stiffness][out]
                },
                &nalgebra::SVector::from(x0),
            );
            for i in 0..3 {
                let h = 1e-6 * x0[i];
                let (mut xp, mut xm) = (x0, x0);
                xp[i] += h;
                xm[i] -= h;
                let fd = (f(xp)[out] - f(xm)[out]) / (2.0 * h);
                assert!(
                    (g[i] - fd).abs() <= 1e-6 * fd.abs().max(1e-12 * f(x0)[out] / x0[i]),
                    "d out{out}/d x{i}: dual {} vs fd {fd}",
                    g[i]
                );
            }
        }
    }

    #[test]
    fn dual_derivative_at_a_circle_follows_the_a_le_b_branch() {
        // At A = B the ratio has a kink; the derivative along B is the one of the B ≥ A side.
        let mat = Material::steel();
        let a_of_b = |b: f64| hertz_ellipse::<f64>(1e4, 1.0, b, &mat).unwrap().a;
        let (_, da) = first_derivative(
            |b: num_dual::Dual64| {
                hertz_ellipse(num_dual::Dual64::from(1e4), 1.0.into(), b, &mat)
                    .unwrap()
                    .a
            },
            1.0,
        );
        let h = 1e-7;
        let fd = (a_of_b(1.0 + h) - a_of_b(1.0)) / h;
        assert!((da - fd).abs() < 1e-5 * fd.abs(), "{da} vs {fd}");
    }
}
