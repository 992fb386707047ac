//! Creep-force laws: tangential forces and spin moment on the wheel at one contact, from
//! the contact ellipse, the normal force, the creepages and the friction coefficient.
//!
//! Laws, selectable per contact element ([`CreepLaw`]):
//! - Kalker's linear theory (the law of Touati et al. 2018): Fx = −f11 ξx, Fy = −f22 ξy − f23 φ,
//!   Mz = f23 ξy − f33 φ (Kalker 1967; form of CONTACT `m_hertz.f90`);
//! - linear with Johnson–Vermeulen saturation (1964): the cubic of the resultant of the
//!   creepage forces without spin (JV's theory has no spin, so φ is ignored and Mz = 0);
//! - linear with Shen–Hedrick–Elkins saturation (1983): the same cubic applied to the
//!   resultant of Kalker's Fx, Fy including the f23 φ term; Fx, Fy and Mz are scaled by the
//!   same ratio (as VTCM_simulation does; other codes leave Mz unscaled);
//! - FASTSIM (Kalker 1982, see [`super::fastsim`]);
//! - Polach's method (1999; reduction factors k_A, k_S of 2005), a closed-form saturation of
//!   the linear theory with a lateral force from spin and Mz = 0, following the structure of
//!   Polach's published FORTRAN listing (see `polach`; not checked against the paper itself).
//!
//! Known limitation of the saturated linear laws: near saturation the exact theory's spin
//! moment changes sign (CONTACT cases: Mz < 0 where Kalker's f23 ξy term gives Mz > 0);
//! scaling the linear Mz (SHE) keeps the linear sign. FASTSIM follows the exact theory there.
//!
//! Signs and frame (NOTATION.md, "Contact mechanics"): contact frame C, creepages of the
//! wheel relative to the rail, forces on the wheel. All laws are generic over a `num_dual`
//! scalar; [`ContactMechanics::contact_with_jacobian`] gives value and exact Jacobian.
//!
//! It does not compute creepages from body motion or contact geometry (the wheel–rail
//! element does), nor normal forces from penetrations.

use std::f64::consts::PI;

use nalgebra::{Const, SVector, U1};
use num_dual::{Derivative, DualNum, DualSVec64};

use super::fastsim::{FastsimGrid, Flexibilities, fastsim};
use super::hertz::{HertzContact, HertzError, HertzTable, Material};
use super::kalker::{KalkerCoefficients, KalkerTable};
pub use super::tangential::CreepForces;

/// Parameters of Polach's method (Polach 2005, "Creep forces in simulations of traction
/// vehicles running on adhesion limit", Wear 258:992–1000).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolachParams {
    /// Reduction factor k_A of the stiffness in the adhesion area (1 = Kalker's theory).
    pub k_adhesion: f64,
    /// Reduction factor k_S of the stiffness in the slip area (≤ k_A).
    pub k_slip: f64,
}

impl Default for PolachParams {
    /// k_A = k_S = 1: Polach's original method (Polach 1999), saturation of Kalker's
    /// linear theory without the extension for wet or contaminated rails.
    fn default() -> Self {
        Self {
            k_adhesion: 1.0,
            k_slip: 1.0,
        }
    }
}

/// A creep-force law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CreepLaw {
    /// Kalker's linear theory, unbounded (as in Touati et al. 2018).
    KalkerLinear,
    /// Kalker linear without spin, Johnson–Vermeulen cubic saturation at μN.
    JohnsonVermeulen,
    /// Kalker linear with spin, Shen–Hedrick–Elkins saturation at μN.
    ShenHedrickElkins,
    /// Kalker's simplified theory on a grid.
    Fastsim(FastsimGrid),
    /// Polach's method with spin.
    Polach(PolachParams),
}

/// Inputs of a creep-force law at one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepInput<D> {
    /// Normal force N [N] (≤ 0: no contact, zero forces).
    pub normal_force: D,
    /// Semi-axis along the rolling direction a [m].
    pub a: D,
    /// Lateral semi-axis b [m].
    pub b: D,
    /// Longitudinal creepage ξx [-].
    pub xi_x: D,
    /// Lateral creepage ξy [-].
    pub xi_y: D,
    /// Spin creepage φ [1/m].
    pub phi: D,
    /// Friction coefficient μ [-].
    pub mu: D,
}

/// Inputs of a full contact evaluation: Hertz from the curvatures, then the creep law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput<D> {
    /// Normal force N [N].
    pub normal_force: D,
    /// Relative curvature in the rolling direction A = ½(1/R_wx + 1/R_rx) [1/m].
    pub a_curv: D,
    /// Relative curvature across B = ½(1/R_wy + 1/R_ry) [1/m].
    pub b_curv: D,
    pub xi_x: D,
    pub xi_y: D,
    pub phi: D,
    pub mu: D,
}

/// Number of inputs of [`ContactInput`] (columns of the Jacobians).
pub const NINPUT: usize = 7;

impl<D: Copy> ContactInput<D> {
    /// Inputs in the order of the Jacobian columns: N, A, B, ξx, ξy, φ, μ.
    pub fn to_array(&self) -> [D; NINPUT] {
        [
            self.normal_force,
            self.a_curv,
            self.b_curv,
            self.xi_x,
            self.xi_y,
            self.phi,
            self.mu,
        ]
    }
    pub fn from_array(x: [D; NINPUT]) -> Self {
        Self {
            normal_force: x[0],
            a_curv: x[1],
            b_curv: x[2],
            xi_x: x[3],
            xi_y: x[4],
            phi: x[5],
            mu: x[6],
        }
    }
}

/// Result of a full contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactResult<D> {
    pub hertz: HertzContact<D>,
    pub forces: CreepForces<D>,
}

/// Value and Jacobian of a contact evaluation; columns are N, A, B, ξx, ξy, φ, μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactJacobian {
    pub value: ContactResult<f64>,
    /// Rows Fx, Fy, Mz.
    pub d_forces: [[f64; NINPUT]; 3],
    /// Rows a, b, approach δ, normal stiffness.
    pub d_hertz: [[f64; NINPUT]; 4],
}

/// A creep law with its material and Kalker table, built once per contact element.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactMechanics {
    law: CreepLaw,
    material: Material,
    kalker: KalkerTable,
}

/// The saturation cubic F/(μN) = u − u²/3 + u³/27 for u ≤ 3, else 1, returned as the ratio
/// ε = F_sat/F0 with u = F0/(μN) (Johnson & Vermeulen 1964; Shen, Hedrick & Elkins 1983).
/// `f0_sq` is F0²; at F0 = 0 exactly ε = 1 with zero derivative (the true limit), which
/// avoids the infinite derivative of √F0² there.
#[inline]
fn saturation_ratio<D: DualNum<Primitive = f64> + Copy>(f0_sq: D, limit: D) -> D {
    if f0_sq.re() <= 0.0 {
        return D::one();
    }
    let u = f0_sq.sqrt() / limit;
    if u.re() <= 3.0 {
        D::one() - u / 3.0 + u * u / 27.0
    } else {
        u.recip()
    }
}

/// Polach's saturation divided by its argument, sat(κ)/κ as a function of κ², with
/// sat(κ) = (2/π)[k_A κ/(1+(k_A κ)²) + atan(k_S κ)] (Polach 1999 eq. 7 with the reduction
/// factors of Polach 2005 eq. 9). Even in κ, so smooth at κ = 0 where it is (2/π)(k_A + k_S).
fn polach_ratio<D: DualNum<Primitive = f64> + Copy>(kappa2: D, p: &PolachParams) -> D {
    let ka2 = kappa2 * (p.k_adhesion * p.k_adhesion);
    let atan_over = if kappa2.re() > 0.0 {
        let kappa = kappa2.sqrt();
        (kappa * p.k_slip).atan() / kappa
    } else {
        D::from(p.k_slip)
    };
    ((ka2 + 1.0).recip() * p.k_adhesion + atan_over) * (2.0 / PI)
}

impl ContactMechanics {
    pub fn new(law: CreepLaw, material: Material) -> Self {
        Self {
            law,
            material,
            kalker: KalkerTable::new(material.poisson),
        }
    }

    pub fn law(&self) -> &CreepLaw {
        &self.law
    }
    pub fn material(&self) -> &Material {
        &self.material
    }
    pub fn kalker(&self) -> &KalkerTable {
        &self.kalker
    }

    /// Creep forces on the wheel in the contact frame for a given contact ellipse.
    #[inline]
    pub fn creep_forces<D: DualNum<Primitive = f64> + Copy>(
        &self,
        inp: &CreepInput<D>,
    ) -> CreepForces<D> {
        let (a, b) = (inp.a, inp.b);
        if inp.normal_force.re() <= 0.0 || a.re() <= 0.0 || b.re() <= 0.0 {
            return CreepForces::zero();
        }
        self.creep_forces_with_coefficients(inp, &self.kalker.coefficients(a, b))
    }

    /// As [`creep_forces`](Self::creep_forces), with Kalker's coefficients C11, C22, C23, C33
    /// given instead of taken from Kalker's table at a/b (e.g. tabulated with a precomputed
    /// contact table; [`crate::contact::dytsi`]).
    pub fn creep_forces_with_coefficients<D: DualNum<Primitive = f64> + Copy>(
        &self,
        inp: &CreepInput<D>,
        c: &KalkerCoefficients<D>,
    ) -> CreepForces<D> {
        let (a, b) = (inp.a, inp.b);
        if inp.normal_force.re() <= 0.0 || a.re() <= 0.0 || b.re() <= 0.0 {
            return CreepForces::zero();
        }
        let g = self.material.shear;
        let limit = inp.mu * inp.normal_force;
        let dimensional = || c.dimensional(a, b, g);
        match &self.law {
            CreepLaw::KalkerLinear => {
                let f = dimensional();
                CreepForces {
                    fx: -f.f11 * inp.xi_x,
                    fy: -f.f22 * inp.xi_y - f.f23 * inp.phi,
                    mz: f.f23 * inp.xi_y - f.f33 * inp.phi,
                }
            }
            CreepLaw::JohnsonVermeulen => {
                if limit.re() <= 0.0 {
                    return CreepForces::zero();
                }
                let f = dimensional();
                let fx = -f.f11 * inp.xi_x;
                let fy = -f.f22 * inp.xi_y;
                let eps = saturation_ratio(fx * fx + fy * fy, limit);
                CreepForces {
                    fx: fx * eps,
                    fy: fy * eps,
                    mz: D::zero(),
                }
            }
            CreepLaw::ShenHedrickElkins => {
                if limit.re() <= 0.0 {
                    return CreepForces::zero();
                }
                let f = dimensional();
                let fx = -f.f11 * inp.xi_x;
                let fy = -f.f22 * inp.xi_y - f.f23 * inp.phi;
                let mz = f.f23 * inp.xi_y - f.f33 * inp.phi;
                let eps = saturation_ratio(fx * fx + fy * fy, limit);
                CreepForces {
                    fx: fx * eps,
                    fy: fy * eps,
                    mz: mz * eps,
                }
            }
            CreepLaw::Fastsim(grid) => {
                let flex = Flexibilities::from_kalker(a, b, g, c);
                fastsim(limit, a, b, inp.xi_x, inp.xi_y, inp.phi, &flex, grid)
            }
            CreepLaw::Polach(p) => self.polach(inp, limit, p, c),
        }
    }

    /// Polach's method (O. Polach, "A fast wheel–rail forces calculation computer code",
    /// VSD 33 Suppl.:728–739, 1999, with its FORTRAN listing as transcribed in a public
    /// Cython conversion; reduction factors k_A, k_S of Polach 2005, Wear 258:992–1000):
    /// - creepage with spin s_C = √(ξx² + s_yC²), s_yC = ξy + φa if |ξy + φa| > |ξy|, else ξy
    ///   (the conversion has the inequality reversed, which would give pure spin no force);
    /// - F = μN sat(ε), ε = (π/4) G a b c_jj s_C/(μN), c_jj = √((C11 ξx/s)² + (C22 ξy/s)²),
    ///   s = √(ξx² + ξy²); Fx = −F ξx/s_C, Fy = −F ξy/s_C + F_yS;
    /// - F_yS = −(9/16) a μN K_S K_M φ/s_C, K_S = 1 + 6.3(1 − e^(−a/b)),
    ///   ε_M = (8/3) G b √(ab) C23 |s_yC|/(K_S μN), K_M = ε_M(−d³/3 + d²/2 − 1/6) + (1−d²)^(3/2)/3,
    ///   d = (ε_M² − 1)/(ε_M² + 1); Mz = 0.
    ///
    /// Written in ratio form (sat(ε)/ε, K_M/ε_M), which is smooth at zero creepage: there the
    /// Jacobian takes the axis values (f11, f22 and f23, as Kalker's linear theory).
    fn polach<D: DualNum<Primitive = f64> + Copy>(
        &self,
        inp: &CreepInput<D>,
        limit: D,
        p: &PolachParams,
        c: &KalkerCoefficients<D>,
    ) -> CreepForces<D> {
        if limit.re() <= 0.0 {
            return CreepForces::zero();
        }
        let (a, b) = (inp.a, inp.b);
        let g = self.material.shear;
        let (xi_x, xi_y, phi) = (inp.xi_x, inp.xi_y, inp.phi);
        let ab = a * b;
        let syc = if (xi_y + phi * a).re().abs() > xi_y.re().abs() {
            xi_y + phi * a
        } else {
            xi_y
        };
        let sc2 = xi_x * xi_x + syc * syc;
        let s2 = xi_x * xi_x + xi_y * xi_y;
        // F ξx/s_C = μN (sat(ε)/ε)(ε/s_C) ξx with ε/s_C = (π/4) G a b c_jj/(μN).
        let k_eps = ab * (PI * g / 4.0) / limit;
        let gain = |c_jj2: D| {
            polach_ratio(k_eps * k_eps * c_jj2 * sc2, p) * c_jj2.sqrt() * ab * (PI * g / 4.0)
        };
        let (gain_x, gain_y) = if s2.re() > 0.0 {
            let c_jj2 = (xi_x * xi_x * c.c11 * c.c11 + xi_y * xi_y * c.c22 * c.c22) / s2;
            let g = gain(c_jj2);
            (g, g)
        } else {
            // No creepage: the direction is undefined; take the axis values.
            (gain(c.c11 * c.c11), gain(c.c22 * c.c22))
        };
        let fx = -gain_x * xi_x;
        let mut fy = -gain_y * xi_y;
        // F_yS = −(9/16) a μN K_S (K_M/ε_M) ε_M φ/s_C = −(3/2) f23 (K_M/ε_M)(|s_yC|/s_C) φ.
        let k_s = (-(a / b)).exp() * (-6.3) + 7.3;
        let k_m = ab.sqrt() * b * c.c23 * (8.0 * g / 3.0) / (k_s * limit);
        let e2 = syc * syc * k_m * k_m;
        let d = (e2 - 1.0) / (e2 + 1.0);
        let km_over_eps = -d * d * d / 3.0 + d * d / 2.0 - 1.0 / 6.0
            + e2 * (8.0 / 3.0) / ((e2 + 1.0) * (e2 + 1.0) * (e2 + 1.0));
        let syc_over_sc = if sc2.re() == 0.0 {
            // No creepage at all: the pure-spin axis value, so that ∂Fy/∂φ = −f23.
            D::one()
        } else if syc.re() == 0.0 {
            // ξy = φ = 0 with ξx ≠ 0: the ratio grows like |φ|, the term like φ|φ|.
            D::zero()
        } else {
            (syc * syc / sc2).sqrt()
        };
        let f23 = ab * ab.sqrt() * c.c23 * g;
        fy -= f23 * km_over_eps * syc_over_sc * phi * 1.5;
        CreepForces {
            fx,
            fy,
            mz: D::zero(),
        }
    }

    /// Hertz ellipse from the curvatures, then the creep law.
    #[inline]
    pub fn contact<D: DualNum<Primitive = f64> + Copy>(
        &self,
        inp: &ContactInput<D>,
    ) -> Result<ContactResult<D>, HertzError> {
        // Tabulated Hertz shape (≤ 1e-10 from the direct solution, see `hertz::HertzTable`).
        let hertz = HertzTable::global()
            .shape(inp.a_curv, inp.b_curv)?
            .contact(inp.normal_force, &self.material);
        let forces = self.creep_forces(&CreepInput {
            normal_force: inp.normal_force,
            a: hertz.a,
            b: hertz.b,
            xi_x: inp.xi_x,
            xi_y: inp.xi_y,
            phi: inp.phi,
            mu: inp.mu,
        });
        Ok(ContactResult { hertz, forces })
    }

    /// Creep forces and their exact Jacobian with respect to the inputs of [`CreepInput`]
    /// (columns N, a, b, ξx, ξy, φ, μ; rows Fx, Fy, Mz), for an ellipse computed elsewhere.
    pub fn creep_forces_with_jacobian(
        &self,
        inp: &CreepInput<f64>,
    ) -> (CreepForces<f64>, [[f64; NINPUT]; 3]) {
        let x = [
            inp.normal_force,
            inp.a,
            inp.b,
            inp.xi_x,
            inp.xi_y,
            inp.phi,
            inp.mu,
        ];
        let v = seeded(x);
        let f = self.creep_forces(&CreepInput {
            normal_force: v[0],
            a: v[1],
            b: v[2],
            xi_x: v[3],
            xi_y: v[4],
            phi: v[5],
            mu: v[6],
        });
        (
            CreepForces {
                fx: f.fx.re,
                fy: f.fy.re,
                mz: f.mz.re,
            },
            [gradient_of(f.fx), gradient_of(f.fy), gradient_of(f.mz)],
        )
    }

    /// Value and exact Jacobian with respect to all inputs (forward-mode dual numbers).
    pub fn contact_with_jacobian(
        &self,
        inp: &ContactInput<f64>,
    ) -> Result<ContactJacobian, HertzError> {
        let r = self.contact(&ContactInput::from_array(seeded(inp.to_array())))?;
        let grad = gradient_of;
        let (h, f) = (r.hertz, r.forces);
        Ok(ContactJacobian {
            value: ContactResult {
                hertz: HertzContact {
                    a: h.a.re,
                    b: h.b.re,
                    approach: h.approach.re,
                    stiffness: h.stiffness.re,
                    max_pressure: h.max_pressure.re,
                },
                forces: CreepForces {
                    fx: f.fx.re,
                    fy: f.fy.re,
                    mz: f.mz.re,
                },
            },
            d_forces: [grad(f.fx), grad(f.fy), grad(f.mz)],
            d_hertz: [grad(h.a), grad(h.b), grad(h.approach), grad(h.stiffness)],
        })
    }
}

/// Dual numbers seeded with the unit directions of the inputs.
fn seeded(x: [f64; NINPUT]) -> [DualSVec64<NINPUT>; NINPUT] {
    std::array::from_fn(|i| {
        DualSVec64::new(x[i], Derivative::derivative_generic(Const::<NINPUT>, U1, i))
    })
}

/// The gradient carried by a seeded dual number.
fn gradient_of(d: DualSVec64<NINPUT>) -> [f64; NINPUT] {
    let v: SVector<f64, NINPUT> = d.eps.unwrap_generic(Const::<NINPUT>, U1);
    v.into()
}

/// One-off evaluation of a creep law. Builds Kalker's table at the material's ν on every
/// call (about as costly as the law itself): in a simulation, build a [`ContactMechanics`]
/// once per contact element and call [`ContactMechanics::creep_forces`].
pub fn creep_forces<D: DualNum<Primitive = f64> + Copy>(
    law: &CreepLaw,
    mat: &Material,
    inp: &CreepInput<D>,
) -> CreepForces<D> {
    ContactMechanics::new(*law, *mat).creep_forces(inp)
}

#[cfg(test)]
mod tests {
    use super::*;
    const CONTACT_CASES: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../validation/data/kalker/creep_force_reference_cases_CONTACT.csv"
    );

    fn steel() -> Material {
        Material::steel()
    }

    fn all_laws() -> Vec<CreepLaw> {
        vec![
            CreepLaw::KalkerLinear,
            CreepLaw::JohnsonVermeulen,
            CreepLaw::ShenHedrickElkins,
            CreepLaw::Fastsim(FastsimGrid::default()),
            CreepLaw::Polach(PolachParams::default()),
        ]
    }

    fn saturated_laws() -> Vec<CreepLaw> {
        all_laws().into_iter().skip(1).collect()
    }

    /// A tread contact like the Corail wheel of the Hertz worked example, `docs/sources.md`
    /// \[Johnson 1985\] (N = 51.5 kN, r0 = 0.445 m, cone on a R300 crown).
    fn tread(xi_x: f64, xi_y: f64, phi: f64) -> CreepInput<f64> {
        CreepInput {
            normal_force: 51.5e3,
            a: 5.65e-3,
            b: 4.34e-3,
            xi_x,
            xi_y,
            phi,
            mu: 0.4,
        }
    }

    #[test]
    fn pure_spin_sign_agrees_with_the_slip_field() {
        // φ > 0 (wheel turning anticlockwise about the normal relative to the rail): the
        // slip field (−φy, φx) builds lateral traction −φ(a²−x²)/(2L) < 0 from the leading
        // edge, so Fy < 0, and Mz < 0 (NOTATION.md). FASTSIM integrates that field directly;
        // every law must agree with it in sign.
        // Johnson–Vermeulen ignores spin by definition.
        for law in all_laws() {
            if matches!(law, CreepLaw::JohnsonVermeulen) {
                continue;
            }
            let m = ContactMechanics::new(law, steel());
            let f = m.creep_forces(&tread(0.0, 0.0, 0.05));
            assert!(f.fy < 0.0, "{law:?}: {f:?}");
            if !matches!(law, CreepLaw::Polach(_)) {
                assert!(f.mz < 0.0, "{law:?}: {f:?}");
            }
        }
    }

    #[test]
    fn yawed_wheelset_is_pushed_along_its_heading() {
        // linear wheelset creepages (docs/sources.md [Kalker 1967]): ψ > 0, ẏ = 0, y = 0, V > 0 on cones of conicity γ:
        // ξx = 0, ξy = −ψ on both wheels, φ = ∓γ/r0 (left/right). The creep force must push
        // the wheelset along its heading: Fy > 0 on both wheels.
        let (psi, gamma, r0) = (5e-3, 0.05, 0.445);
        for law in all_laws() {
            let m = ContactMechanics::new(law, steel());
            for phi in [-gamma / r0, gamma / r0] {
                let f = m.creep_forces(&tread(0.0, -psi, phi));
                assert!(f.fy > 0.0, "{law:?} phi {phi}: {f:?}");
            }
        }
    }

    #[test]
    fn small_creepage_every_law_tends_to_kalker_linear() {
        let lin = ContactMechanics::new(CreepLaw::KalkerLinear, steel());
        for law in saturated_laws() {
            let m = ContactMechanics::new(law, steel());
            let no_spin = matches!(law, CreepLaw::JohnsonVermeulen);
            for (xx, xy, phi) in [(1e-6, 0.0, 0.0), (0.0, 1e-6, 0.0), (0.0, 0.0, 1e-4)] {
                if no_spin && phi != 0.0 {
                    continue;
                }
                let r = lin.creep_forces(&tread(xx, xy, phi));
                let f = m.creep_forces(&tread(xx, xy, phi));
                // FASTSIM: 20 × 20 grid discretisation error (see fastsim tests).
                let tol = if matches!(law, CreepLaw::Fastsim(_)) {
                    0.01
                } else {
                    1e-3
                };
                let scale = r.fx.abs().max(r.fy.abs());
                assert!(
                    (f.fx - r.fx).abs() < tol * scale && (f.fy - r.fy).abs() < tol * scale,
                    "{law:?} ({xx},{xy},{phi}): {f:?} vs {r:?}"
                );
            }
        }
    }

    #[test]
    fn saturation_tends_to_mu_n_for_every_saturated_law() {
        for law in saturated_laws() {
            let m = ContactMechanics::new(law, steel());
            for (xx, xy, phi) in [
                (0.5, 0.0, 0.0),
                (0.0, -0.5, 0.0),
                (0.3, 0.4, 0.0),
                (0.2, 0.2, 2.0),
            ] {
                let inp = tread(xx, xy, phi);
                let f = m.creep_forces(&inp);
                let t = f.fx.hypot(f.fy) / (inp.mu * inp.normal_force);
                let (tol, want) = match law {
                    CreepLaw::Fastsim(_) => (0.01, 1.0),
                    // Polach's method splits μN along (ξx, ξy)/s_C, with s_C including the
                    // spin's ξy + φa: with spin its resultant tends to μN·s/s_C, not μN.
                    CreepLaw::Polach(_) => {
                        let syc = if (xy + phi * inp.a).abs() > xy.abs() {
                            xy + phi * inp.a
                        } else {
                            xy
                        };
                        (1e-3, xx.hypot(xy) / xx.hypot(syc))
                    }
                    _ => (1e-12, 1.0),
                };
                assert!(
                    (t - want).abs() < tol,
                    "{law:?} ({xx},{xy},{phi}): {t} vs {want}"
                );
            }
            // Never above the friction limit along a sweep. For FASTSIM the limit is the
            // grid's quadrature of the traction bound (Kalker's 2/π normalisation), which
            // exceeds 1 by O(h²): take it from a full-slip evaluation.
            let full = m.creep_forces(&tread(1e3, 0.0, 0.0));
            let top = (-full.fx / (0.4 * 51.5e3)).max(1.0);
            for i in 0..200 {
                let s = 1e-5 * 1.06f64.powi(i);
                let inp = tread(s, -0.7 * s, 10.0 * s);
                let f = m.creep_forces(&inp);
                let t = f.fx.hypot(f.fy) / (inp.mu * inp.normal_force);
                assert!(t <= top * (1.0 + 1e-12), "{law:?} s {s}: {t} > {top}");
            }
        }
    }

    #[test]
    fn jacobian_matches_central_differences_for_every_law() {
        let inp = ContactInput {
            normal_force: 51.5e3,
            a_curv: 1.124,
            b_curv: 1.667,
            xi_x: 8e-4,
            xi_y: -6e-4,
            phi: 0.3,
            mu: 0.35,
        };
        for law in all_laws() {
            let m = ContactMechanics::new(law, steel());
            let j = m.contact_with_jacobian(&inp).unwrap();
            let x0 = inp.to_array();
            for i in 0..NINPUT {
                let h = 1e-6 * x0[i].abs();
                let (mut xp, mut xm) = (x0, x0);
                xp[i] += h;
                xm[i] -= h;
                let rp = m.contact(&ContactInput::from_array(xp)).unwrap();
                let rm = m.contact(&ContactInput::from_array(xm)).unwrap();
                let (hp, hm, h0) = (rp.hertz, rm.hertz, j.value.hertz);
                let hertz_fd = [
                    (hp.a - hm.a, h0.a),
                    (hp.b - hm.b, h0.b),
                    (hp.approach - hm.approach, h0.approach),
                    (hp.stiffness - hm.stiffness, h0.stiffness),
                ];
                for (o, (diff, v)) in hertz_fd.iter().enumerate() {
                    let fd = diff / (2.0 * h);
                    let s = (v / x0[i]).abs();
                    assert!(
                        (j.d_hertz[o][i] - fd).abs() < 1e-5 * s,
                        "hertz row {o} col {i}"
                    );
                }
                let (fp, fm) = (rp.forces, rm.forces);
                let fd = [
                    (fp.fx - fm.fx) / (2.0 * h),
                    (fp.fy - fm.fy) / (2.0 * h),
                    (fp.mz - fm.mz) / (2.0 * h),
                ];
                let v = j.value.forces;
                let scale = [v.fx, v.fy, v.mz];
                for o in 0..3 {
                    // Relative to the output over the input, the natural scale of a slope.
                    let s = (scale[o] / x0[i]).abs().max(1e-9);
                    assert!(
                        (j.d_forces[o][i] - fd[o]).abs() < 1e-5 * s,
                        "{law:?} d{o}/d{i}: {} vs {fd:?}",
                        j.d_forces[o][i]
                    );
                }
            }
        }
    }

    #[test]
    fn creep_jacobian_agrees_with_the_contact_jacobian() {
        // Chain rule: d/dN of the full contact = ∂/∂N + ∂/∂a da/dN + ∂/∂b db/dN.
        let inp = ContactInput {
            normal_force: 51.5e3,
            a_curv: 1.124,
            b_curv: 1.667,
            xi_x: 8e-4,
            xi_y: -6e-4,
            phi: 0.3,
            mu: 0.35,
        };
        let m = ContactMechanics::new(CreepLaw::ShenHedrickElkins, steel());
        let j = m.contact_with_jacobian(&inp).unwrap();
        let h = j.value.hertz;
        let (f, jc) = m.creep_forces_with_jacobian(&CreepInput {
            normal_force: inp.normal_force,
            a: h.a,
            b: h.b,
            xi_x: inp.xi_x,
            xi_y: inp.xi_y,
            phi: inp.phi,
            mu: inp.mu,
        });
        assert_eq!(f, j.value.forces);
        for (o, (row, full)) in jc.iter().zip(&j.d_forces).enumerate() {
            let chained = row[0] + row[1] * j.d_hertz[0][0] + row[2] * j.d_hertz[1][0];
            assert!((chained - full[0]).abs() < 1e-9 * chained.abs(), "row {o}");
            assert_eq!(row[3], full[3]);
        }
    }

    #[test]
    fn jacobian_at_zero_creepage_is_the_linear_theory() {
        let inp = ContactInput {
            normal_force: 51.5e3,
            a_curv: 1.124,
            b_curv: 1.667,
            xi_x: 0.0,
            xi_y: 0.0,
            phi: 0.0,
            mu: 0.4,
        };
        let lin = ContactMechanics::new(CreepLaw::KalkerLinear, steel());
        let jl = lin.contact_with_jacobian(&inp).unwrap();
        for law in [
            CreepLaw::ShenHedrickElkins,
            CreepLaw::Polach(PolachParams::default()),
        ] {
            let j = ContactMechanics::new(law, steel())
                .contact_with_jacobian(&inp)
                .unwrap();
            for (o, i) in [(0, 3), (1, 4), (1, 5)] {
                let (got, want) = (j.d_forces[o][i], jl.d_forces[o][i]);
                assert!(
                    got.is_finite() && (got - want).abs() < 1e-9 * want.abs(),
                    "{law:?}"
                );
            }
        }
    }

    #[test]
    fn no_load_or_no_friction_gives_no_force() {
        for law in all_laws() {
            let m = ContactMechanics::new(law, steel());
            let mut inp = tread(1e-3, 1e-3, 0.1);
            inp.normal_force = 0.0;
            assert_eq!(m.creep_forces(&inp), CreepForces::zero());
            if !matches!(law, CreepLaw::KalkerLinear) {
                let mut inp = tread(1e-3, 1e-3, 0.1);
                inp.mu = 0.0;
                assert_eq!(m.creep_forces(&inp), CreepForces::zero());
            }
        }
    }

    /// CONTACT (exact theory) creep forces as quoted in criogenox/C_Normal_Tangential_Railway_
    /// Contact: (case, inputs, Fx, Fy, Mz) for G = 82 GPa, ν = 0.28, μ = 0.3, a = 7.257 mm,
    /// b = 5.155 mm.
    fn contact_cases() -> Vec<(usize, CreepInput<f64>, [f64; 3])> {
        // The first and last columns are text, which `Table` does not take: parse by hand.
        let text = std::fs::read_to_string(CONTACT_CASES).unwrap();
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("case"))
            .enumerate()
            .map(|(i, l)| {
                let v: Vec<&str> = l.split(',').collect();
                let num = |k: usize| v[k].parse::<f64>().unwrap_or(f64::NAN);
                let inp = CreepInput {
                    normal_force: num(4),
                    a: 7.257e-3,
                    b: 5.155e-3,
                    xi_x: num(1),
                    xi_y: num(2),
                    // rad/mm → rad/m, converted once here.
                    phi: num(3) * 1e3,
                    mu: 0.3,
                };
                (i, inp, [num(5), num(6), num(7)])
            })
            .collect()
    }

    #[test]
    fn contact_exact_theory_cases_fastsim_within_its_known_accuracy() {
        // FASTSIM approximates the exact theory; its total-force error is commonly put at up
        // to about 20 % (Kalker 1990, ch. 5; Vollebregt & Wilders 2011, FASTSIM2) — not
        // verified against those texts here. We assert the sign of each component and the
        // resultant within 20 %, and print every law's differences for the report.
        let mat = Material::from_shear(82e9, 0.28).unwrap();
        let fast = ContactMechanics::new(CreepLaw::Fastsim(FastsimGrid::uniform(50, 50)), mat);
        for (i, inp, want) in contact_cases() {
            let f = fast.creep_forces(&inp);
            assert!(
                f.fx * want[0] > 0.0 && f.fy * want[1] > 0.0,
                "case {i}: {f:?}"
            );
            let (r, rw) = (f.fx.hypot(f.fy), want[0].hypot(want[1]));
            println!(
                "case {i} FASTSIM 50x50: Fx {:+.1}%, Fy {:+.1}%, |F| {:+.1}%, Mz {:.3} vs {:.3}",
                100.0 * (f.fx / want[0] - 1.0),
                100.0 * (f.fy / want[1] - 1.0),
                100.0 * (r / rw - 1.0),
                f.mz,
                want[2]
            );
            assert!((r - rw).abs() < 0.2 * rw, "case {i}: |F| {r} vs {rw}");
            for law in all_laws() {
                let f = ContactMechanics::new(law, mat).creep_forces(&inp);
                println!(
                    "case {i} {:<40} Fx {:>9.0} ({:+6.1}%)  Fy {:>9.0} ({:+6.1}%)  Mz {:>7.3} (CONTACT {:>7.3})",
                    format!("{law:?}").chars().take(40).collect::<String>(),
                    f.fx,
                    100.0 * (f.fx / want[0] - 1.0),
                    f.fy,
                    100.0 * (f.fy / want[1] - 1.0),
                    f.mz,
                    want[2]
                );
            }
        }
    }
}
