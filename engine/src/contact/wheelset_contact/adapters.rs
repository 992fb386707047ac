//! The costly parts of the wheelset contact as functions of their own few inputs, with
//! their partials (from num-dual or by hand): Hertz's shape, the quasi-static loads and the
//! creep laws. The kernels chain those partials into the wheelset's inputs.

use nalgebra::{Const, SVector, U1};
use num_dual::{Derivative, DualSVec64};

use crate::contact::creep_force::{ContactMechanics, CreepInput};
use crate::contact::hertz::{HertzTable, Material};
use crate::contact::kalker::KalkerCoefficients;
use crate::expr::ExternalFn;

/// Seed dual numbers with the unit directions of `x`.
pub(super) fn seeded<const N: usize>(x: [f64; N]) -> [DualSVec64<N>; N] {
    std::array::from_fn(|i| {
        DualSVec64::new(x[i], Derivative::derivative_generic(Const::<N>, U1, i))
    })
}

pub(super) fn gradient<const N: usize>(d: DualSVec64<N>) -> [f64; N] {
    let v: SVector<f64, N> = d.eps.unwrap_generic(Const::<N>, U1);
    v.into()
}

/// Hertz's contact shape from the relative curvatures: inputs [A, B], outputs
/// [K_H, m_x, m_y, c] — the constant of N = K_H δ^{3/2} and the ellipse factors
/// `a = m_x (c N)^{1/3}`, `b = m_y (c N)^{1/3}` ([`HertzShape::ellipse_factors`](crate::contact::hertz::HertzShape::ellipse_factors)),
/// so that the shape (elliptic integrals of A/B) is computed once per contact and evaluation,
/// for the normal load and for the creep forces.
#[derive(Debug)]
pub(super) struct HertzShapeFn {
    pub(super) material: Material,
}

impl HertzShapeFn {
    fn outputs<D: num_dual::DualNum<Primitive = f64> + Copy>(&self, a: D, b: D) -> [D; 4] {
        match HertzTable::global().shape(a, b) {
            Ok(s) => {
                let (mx, my, c) = s.ellipse_factors(&self.material);
                [s.hertz_constant(&self.material), mx, my, c]
            }
            Err(_) => [D::from(f64::NAN); 4],
        }
    }
}

impl ExternalFn for HertzShapeFn {
    fn name(&self) -> &'static str {
        "hertz_shape"
    }
    fn n_in(&self) -> usize {
        2
    }
    fn n_out(&self) -> usize {
        4
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        match jac {
            None => out.copy_from_slice(&self.outputs(x[0], x[1])),
            Some(j) => {
                let v = seeded([x[0], x[1]]);
                for (o, d) in self.outputs(v[0], v[1]).iter().enumerate() {
                    out[o] = d.re;
                    j[2 * o..2 * o + 2].copy_from_slice(&gradient(*d));
                }
                if out[0].is_nan() {
                    // curvatures outside Hertz theory: no partials either
                    j.fill(f64::NAN);
                }
            }
        }
    }
}

/// u^{3/2} for u ≥ 0, as u √u: several times cheaper than `powf`, the same to an ulp.
#[inline]
fn pow15(u: f64) -> f64 {
    u * u.sqrt()
}

/// u^{2/3} for u ≥ 0, as ∛u²: a cube root is several times cheaper than `powf`.
#[inline]
fn pow23(u: f64) -> f64 {
    let c = u.cbrt();
    c * c
}

/// ∛u for finite u > 0 to about 1e-14 relative, enough for the quasi-static solve's starting
/// point: the exponent divided by three in the bit pattern (within about 3 %) and two Halley
/// steps, each cubing the error. A few times cheaper than `f64::cbrt`, which is a software
/// routine here; other u go to it.
#[inline]
pub(super) fn cbrt_fast(u: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&u) {
        return u.cbrt();
    }
    // a third of the biased exponent and mantissa bits, re-biased: (1023 − 1023/3)·2^52 less
    // about 0.03·2^52, which centres the guess's error (within 3.2 % over all u, measured)
    let mut x = f64::from_bits(u.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let x3 = x * x * x;
        x *= (x3 + 2.0 * u) / (2.0 * x3 + u);
    }
    x
}

/// Normal loads of a wheelset whose vertical is prescribed: inputs
/// [Q, Δ_L, Δ_R, K_L, K_R, c_L, c_R], outputs [N_L, N_R], with N_i = K_i max(δ0 + Δ_i, 0)^{3/2}
/// and the common approach δ0 solving Σ c_i N_i = Q (c_i = cos γ_i).
#[derive(Debug)]
pub(super) struct QuasiStaticNormalFn;

impl QuasiStaticNormalFn {
    fn loads(q: f64, d: [f64; 2], k: [f64; 2], c: [f64; 2], d0: f64) -> (f64, f64) {
        let mut f = -q;
        let mut df = 0.0;
        for i in 0..2 {
            let u = (d0 + d[i]).max(0.0);
            f += c[i] * k[i] * pow15(u);
            df += c[i] * k[i] * 1.5 * u.sqrt();
        }
        (f, df)
    }

    /// δ0 by safeguarded Newton (the residual is increasing and convex where loaded).
    pub(super) fn solve(q: f64, d: [f64; 2], k: [f64; 2], c: [f64; 2]) -> f64 {
        let w = [c[0] * k[0], c[1] * k[1]];
        let ck = w[0] + w[1];
        // bracket: at lo both wheels are unloaded; the upper end, where one wheel alone
        // carries the load, is only needed (and computed) if Newton leaves the bracket
        let mut lo = -d[0].max(d[1]);
        let mut hi = f64::INFINITY;
        let upper = || -d[0].min(d[1]) + pow23(q / w[0].min(w[1]).max(1e-300));
        // Start from the expansion in the offsets' spread about their stiffness-weighted mean
        // D̄: with s = δ0 + D̄ and e_i = Δ_i − D̄ (Σ w_i e_i = 0),
        // Σ w_i (s + e_i)^{3/2} = W s^{3/2} + (3/8) s^{-1/2} Σ w_i e_i² + O(e³), so
        // s ≈ s0 − Σ w_i e_i² / (4 W s0), s0 = (Q/W)^{2/3}: a residual of third order.
        let mean = (w[0] * d[0] + w[1] * d[1]) / ck;
        let s0 = {
            let c = cbrt_fast(q / ck);
            c * c
        };
        let spread = w[0] * (d[0] - mean).powi(2) + w[1] * (d[1] - mean).powi(2);
        let mut x = s0 - spread / (4.0 * ck * s0) - mean;
        if !(x > lo) {
            hi = upper();
            x = 0.5 * (lo + hi);
        }
        for _ in 0..100 {
            let (f, df) = Self::loads(q, d, k, c, x);
            if f.abs() <= 1e-13 * q {
                break;
            }
            if f > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let newton = if df > 0.0 { x - f / df } else { f64::NAN };
            if newton > lo && newton < hi && f.abs() <= 1e-7 * q {
                // Newton's next residual is f''f²/(2f'²) ≈ f²/(6Q) for this residual
                // (N ∝ δ^{3/2}): below 2e-15 Q, inside the tolerance without evaluating it
                x = newton;
                break;
            }
            x = if newton > lo && newton < hi {
                newton
            } else {
                if hi == f64::INFINITY {
                    hi = upper();
                }
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-16 * (1.0 + x.abs()) {
                break;
            }
        }
        x
    }
}

impl ExternalFn for QuasiStaticNormalFn {
    fn name(&self) -> &'static str {
        "quasi_static_normal_loads"
    }
    fn n_in(&self) -> usize {
        7
    }
    fn n_out(&self) -> usize {
        2
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        let x: [f64; 7] = std::array::from_fn(|i| x[i]);
        let (n, _) = Self::evaluate(&x, jac);
        out.copy_from_slice(&n);
    }
}

impl QuasiStaticNormalFn {
    /// The loads [N_L, N_R] and the approaches u_i = max(δ0 + Δ_i, 0) that give them
    /// (N_i = K_i u_i^{3/2}); with `jac` the loads' partials, row-major 2 × 7.
    pub(super) fn evaluate(x: &[f64; 7], jac: Option<&mut [f64]>) -> ([f64; 2], [f64; 2]) {
        let q = x[0];
        let d = [x[1], x[2]];
        let k = [x[3], x[4]];
        let c = [x[5], x[6]];
        if !(q > 0.0) {
            // no load to carry: the wheelset lifts off (an event stops the run)
            if let Some(j) = jac {
                j.fill(0.0);
            }
            return ([0.0; 2], [0.0; 2]);
        }
        let d0 = Self::solve(q, d, k, c);
        let u = [(d0 + d[0]).max(0.0), (d0 + d[1]).max(0.0)];
        let su = [u[0].sqrt(), u[1].sqrt()];
        let u15 = [u[0] * su[0], u[1] * su[1]]; // pow15
        let n = [k[0] * u15[0], k[1] * u15[1]];
        let Some(j) = jac else { return (n, u) };
        // implicit function theorem on f(δ0, x) = Σ c_i K_i u_i^{3/2} − Q = 0
        let s = [1.5 * k[0] * su[0], 1.5 * k[1] * su[1]]; // ∂N_i/∂δ0
        let df_dd0 = c[0] * s[0] + c[1] * s[1];
        // ∂f/∂x for x = [Q, Δ_L, Δ_R, K_L, K_R, c_L, c_R]
        let df = [
            -1.0,
            c[0] * s[0],
            c[1] * s[1],
            c[0] * u15[0],
            c[1] * u15[1],
            n[0],
            n[1],
        ];
        let inv = if df_dd0 > 0.0 { 1.0 / df_dd0 } else { 0.0 };
        let dd0 = df.map(|v| -v * inv);
        for i in 0..2 {
            for m in 0..7 {
                j[i * 7 + m] = s[i] * dd0[m];
            }
            j[i * 7 + 1 + i] += s[i];
            j[i * 7 + 3 + i] += u15[i];
        }
        (n, u)
    }
}

/// Creep forces and the contact ellipse: inputs [N, m_x, m_y, c, ξx, ξy, φ] (the ellipse
/// factors of [`HertzShapeFn`]), outputs [Fx, Fy, Mz, a, b] with Hertz's
/// `a = m_x (c N)^{1/3}`, `b = m_y (c N)^{1/3}`. The creepages are multiplied by
/// `creep_scale` before the law sees them (a factor on every creep coefficient of the linear
/// and saturated-linear laws).
#[derive(Debug)]
pub(super) struct CreepFn<'a> {
    pub(super) mechanics: &'a ContactMechanics,
    pub(super) friction: f64,
    pub(super) creep_scale: f64,
}

impl CreepFn<'_> {
    fn forces<D: num_dual::DualNum<Primitive = f64> + Copy>(&self, x: [D; 7]) -> [D; 5] {
        if !(x[0].re() > 0.0) {
            // no load: no ellipse and no creep forces (Hertz's contact "none")
            return [D::zero(); 5];
        }
        let alpha = (x[0] * x[3]).cbrt();
        let (a, b) = (x[1] * alpha, x[2] * alpha);
        let k = self.creep_scale;
        let f = self.mechanics.creep_forces(&CreepInput {
            normal_force: x[0],
            a,
            b,
            xi_x: x[4] * k,
            xi_y: x[5] * k,
            phi: x[6] * k,
            mu: D::from(self.friction),
        });
        [f.fx, f.fy, f.mz, a, b]
    }
}

impl ExternalFn for CreepFn<'_> {
    fn name(&self) -> &'static str {
        "creep_forces"
    }
    fn n_in(&self) -> usize {
        7
    }
    fn n_out(&self) -> usize {
        5
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        let xs: [f64; 7] = std::array::from_fn(|i| x[i]);
        match jac {
            None => out.copy_from_slice(&self.forces(xs)),
            Some(j) => {
                for (o, d) in self.forces(seeded(xs)).iter().enumerate() {
                    out[o] = d.re;
                    j[o * 7..o * 7 + 7].copy_from_slice(&gradient(*d));
                }
            }
        }
    }
}

/// Creep forces with the contact mechanics of a precomputed table: inputs
/// [N, N0, a0, b0, C11, C22, C23, ξx, ξy, φ], outputs [Fx, Fy, Mz, a, b]. The ellipse is the
/// tabulated one scaled by Hertz's (N/N0)^{1/3} (a/b, hence C11…C23, do not change with the
/// load); the creep law gets the tabulated coefficients. No spin moment: such a table has no
/// C33 (DYTSI leaves the spin moment out, `WheelSetComponent::SHE`).
#[derive(Debug)]
pub(super) struct TabulatedCreepFn<'a> {
    pub(super) mechanics: &'a ContactMechanics,
    pub(super) friction: f64,
    pub(super) creep_scale: f64,
}

impl TabulatedCreepFn<'_> {
    fn forces<D: num_dual::DualNum<Primitive = f64> + Copy>(&self, x: [D; 10]) -> [D; 5] {
        let zero = D::zero();
        if x[0].re() <= 0.0 || x[1].re() <= 0.0 {
            return [zero; 5];
        }
        let ratio = (x[0] / x[1]).cbrt();
        let (a, b) = (x[2] * ratio, x[3] * ratio);
        let k = self.creep_scale;
        let inp = CreepInput {
            normal_force: x[0],
            a,
            b,
            xi_x: x[7] * k,
            xi_y: x[8] * k,
            phi: x[9] * k,
            mu: D::from(self.friction),
        };
        let c = KalkerCoefficients {
            c11: x[4],
            c22: x[5],
            c23: x[6],
            c33: zero,
        };
        let f = self.mechanics.creep_forces_with_coefficients(&inp, &c);
        [f.fx, f.fy, zero, a, b]
    }
}

impl ExternalFn for TabulatedCreepFn<'_> {
    fn name(&self) -> &'static str {
        "creep_forces_tabulated"
    }
    fn n_in(&self) -> usize {
        10
    }
    fn n_out(&self) -> usize {
        5
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        let xs: [f64; 10] = std::array::from_fn(|i| x[i]);
        match jac {
            None => out.copy_from_slice(&self.forces(xs)),
            Some(j) => {
                let r = self.forces(seeded(xs));
                for (o, d) in r.iter().enumerate() {
                    out[o] = d.re;
                    j[o * 10..o * 10 + 10].copy_from_slice(&gradient(*d));
                }
            }
        }
    }
}
