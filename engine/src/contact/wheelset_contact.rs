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
//!   ([`ExternalFn::eval_rows`]);
//! - the generic `WheelsetContactFn::outputs`, for every configuration (precomputed
//!   mechanics tables, normal damping, FASTSIM, Polach): a forward-mode gradient ([`Grad`])
//!   over those of its 11 inputs that vary in the model, for the arithmetic, with the costly
//!   parts — Hertz's elliptic integrals, the quasi-static loads' Newton solve, the creep law —
//!   differentiated on their own few inputs and chained in ([`KernelScalar::lift`]). A test
//!   checks that both give the same values and partials.
//!
//! The formulation is the element's (see its module documentation and NOTATION.md,
//! "Wheel–rail contact element").

mod hand_derived;

use self::hand_derived::Rows;

use std::sync::Arc;

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use nalgebra::{Const, SVector, U1};
use num_dual::{Derivative, DualSVec64};

use super::creep_force::{ContactMechanics, CreepInput};
use super::element::{ColumnTable, TableColumns};
use super::hertz::{HertzTable, Material};
use super::kalker::KalkerCoefficients;
use crate::expr::{ExternalFn, TableKind};

/// Seed dual numbers with the unit directions of `x`.
fn seeded<const N: usize>(x: [f64; N]) -> [DualSVec64<N>; N] {
    std::array::from_fn(|i| {
        DualSVec64::new(x[i], Derivative::derivative_generic(Const::<N>, U1, i))
    })
}

fn gradient<const N: usize>(d: DualSVec64<N>) -> [f64; N] {
    let v: SVector<f64, N> = d.eps.unwrap_generic(Const::<N>, U1);
    v.into()
}

/// Hertz's contact shape from the relative curvatures: inputs [A, B], outputs
/// [K_H, m_x, m_y, c] — the constant of N = K_H δ^{3/2} and the ellipse factors
/// `a = m_x (c N)^{1/3}`, `b = m_y (c N)^{1/3}` ([`super::hertz::HertzShape::ellipse_factors`]),
/// so that the shape (elliptic integrals of A/B) is computed once per contact and evaluation,
/// for the normal load and for the creep forces.
#[derive(Debug)]
struct HertzShapeFn {
    material: Material,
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
fn cbrt_fast(u: f64) -> f64 {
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
struct QuasiStaticNormalFn;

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
    fn solve(q: f64, d: [f64; 2], k: [f64; 2], c: [f64; 2]) -> f64 {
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
    fn evaluate(x: &[f64; 7], jac: Option<&mut [f64]>) -> ([f64; 2], [f64; 2]) {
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
struct CreepFn<'a> {
    mechanics: &'a ContactMechanics,
    friction: f64,
    creep_scale: f64,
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
struct TabulatedCreepFn<'a> {
    mechanics: &'a ContactMechanics,
    friction: f64,
    creep_scale: f64,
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

/// The smallest relative lateral curvature B [1/m] passed to Hertz: near-conformal contact
/// (B → 0) is outside Hertz theory; the contact is then treated as a very elongated ellipse.
const B_MIN: f64 = 1e-3;

/// Inputs of [`WheelsetContactFn`]: the wheelset's motion relative to the track (`y − y_a`,
/// `z − z_v`, `φ − φ_t` and their rates), its yaw, its absolute longitudinal, pitch and yaw
/// rates, and the vertical load the rails carry (track-following normal contact; unused by
/// the elastic one).
pub mod input {
    pub const Y: usize = 0;
    pub const Z: usize = 1;
    pub const ROLL: usize = 2;
    pub const YAW: usize = 3;
    pub const Y_DOT: usize = 4;
    pub const Z_DOT: usize = 5;
    pub const ROLL_DOT: usize = 6;
    pub const X_DOT: usize = 7;
    pub const PITCH_DOT: usize = 8;
    pub const YAW_DOT: usize = 9;
    pub const LOAD: usize = 10;
    pub const COUNT: usize = 11;
}

/// Outputs of [`WheelsetContactFn`].
pub mod output {
    /// Generalised forces on the wheelset, x, y, z, roll, pitch, yaw (track frame, at its
    /// centre: both wheels' forces, their moments and the spin moments).
    pub const GENERALISED: usize = 0;
    /// The first of each wheel's quantities ([`super::WHEEL_QUANTITIES`]), left then right.
    pub const WHEEL: usize = 6;
    pub const SUM_Y: usize = WHEEL + 2 * super::WHEEL_QUANTITIES.len();
    /// The table's wheelset roll and height at the lateral displacement.
    pub const ROLL_TABLE: usize = SUM_Y + 1;
    pub const Z_TABLE: usize = SUM_Y + 2;
    /// Hertz constants K_H of the two wheels [N/m^{3/2}].
    pub const HERTZ_CONSTANT: usize = SUM_Y + 3;
    pub const COUNT: usize = SUM_Y + 5;
}

/// Per wheel, in output order: name and unit.
pub const WHEEL_QUANTITIES: [(&str, &str); 16] = [
    ("N", "N"),
    ("Fx", "N"),
    ("Fy", "N"),
    ("Mz", "N m"),
    ("xi_x", "-"),
    ("xi_y", "-"),
    ("spin", "1/m"),
    ("Y", "N"),
    ("Q", "N"),
    ("YQ", "-"),
    ("radius", "m"),
    ("gamma", "rad"),
    ("contact_y", "m"),
    ("a", "m"),
    ("b", "m"),
    ("approach", "m"),
];

/// Index of wheel `i`'s quantity `name` among the outputs.
pub fn wheel_output(i: usize, name: &str) -> usize {
    let k = WHEEL_QUANTITIES
        .iter()
        .position(|(n, _)| *n == name)
        .expect("a wheel quantity");
    output::WHEEL + i * WHEEL_QUANTITIES.len() + k
}

const NIN: usize = input::COUNT;
const NOUT: usize = output::COUNT;

/// A scalar the kernel computes with: `f64` for values, [`Grad`] for values with their
/// gradient over the kernel's inputs.
pub trait KernelScalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
{
    const DERIVATIVES: bool;
    fn constant(v: f64) -> Self;
    fn re(&self) -> f64;
    fn sqrt(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn powf(self, p: f64) -> Self;
    /// The scalar of a quantity with value `v` and partials `grad` with respect to `args`
    /// (the chain rule through a sub-function evaluated on its own inputs).
    fn lift(v: f64, grad: &[f64], args: &[Self]) -> Self;
}

impl KernelScalar for f64 {
    const DERIVATIVES: bool = false;
    #[inline]
    fn constant(v: f64) -> Self {
        v
    }
    #[inline]
    fn re(&self) -> f64 {
        *self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    #[inline]
    fn lift(v: f64, _: &[f64], _: &[Self]) -> Self {
        v
    }
}

/// A value with its gradient over `N` of the kernel's [`input`]s, those that are not
/// constant in the model (forward mode, dense: the kernel's quantities depend on most of
/// them, and a fixed array keeps every operation a short loop the compiler vectorises).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grad<const N: usize> {
    pub v: f64,
    pub d: [f64; N],
}

impl<const N: usize> Grad<N> {
    /// The `i`-th varying input with value `v`.
    fn seed(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Self { v, d }
    }
    #[inline]
    fn chain(self, v: f64, dv: f64) -> Self {
        Self {
            v,
            d: self.d.map(|x| x * dv),
        }
    }
}

impl<const N: usize> Add for Grad<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}
impl<const N: usize> Sub for Grad<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}
// the product rule adds
#[allow(clippy::suspicious_arithmetic_impl)]
impl<const N: usize> Mul for Grad<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}
impl<const N: usize> Div for Grad<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        Self {
            v,
            d: std::array::from_fn(|k| (self.d[k] - v * o.d[k]) * inv),
        }
    }
}
impl<const N: usize> Neg for Grad<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const N: usize> Add<f64> for Grad<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl<const N: usize> Mul<f64> for Grad<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Self {
            v: self.v * o,
            d: self.d.map(|x| x * o),
        }
    }
}
impl<const N: usize> AddAssign for Grad<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<const N: usize> KernelScalar for Grad<N> {
    const DERIVATIVES: bool = true;
    #[inline]
    fn constant(v: f64) -> Self {
        Self { v, d: [0.0; N] }
    }
    #[inline]
    fn re(&self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let r = self.v.powf(p);
        self.chain(r, p * self.v.powf(p - 1.0))
    }
    #[inline]
    fn lift(v: f64, grad: &[f64], args: &[Self]) -> Self {
        let mut d = [0.0; N];
        for (g, a) in grad.iter().zip(args) {
            for k in 0..N {
                d[k] += g * a.d[k];
            }
        }
        Self { v, d }
    }
}

/// `f` at `args`: values, and with derivatives the partials chained to the kernel's inputs.
#[inline]
fn call<D: KernelScalar, const K: usize, const M: usize>(
    f: &dyn ExternalFn,
    args: [D; K],
) -> [D; M] {
    let x: [f64; K] = args.map(|a| a.re());
    let mut out = [0.0; M];
    if D::DERIVATIVES {
        let mut jac = [0.0; 64];
        f.eval(&x, &mut out, Some(&mut jac[..K * M]));
        std::array::from_fn(|o| D::lift(out[o], &jac[o * K..o * K + K], &args))
    } else {
        f.eval(&x, &mut out, None);
        out.map(D::constant)
    }
}

/// A quantity of a contact-table column at the lateral displacement `y` (segment `k`, local
/// `t`): its value (`TableKind::Value`) or slope (`TableKind::D1`); with derivatives, lifted
/// with the next derivative of the column.
#[inline]
fn column_at<D: KernelScalar>(c: &ColumnTable, (k, t): (usize, f64), kind: TableKind, y: D) -> D {
    let v = c.eval_in(k, t, kind);
    if D::DERIVATIVES {
        let next = match kind {
            TableKind::Value => TableKind::D1,
            _ => TableKind::D2,
        };
        D::lift(v, &[c.eval_in(k, t, next)], &[y])
    } else {
        D::constant(v)
    }
}

/// A contact-table column's value at `y`.
#[inline]
fn column<D: KernelScalar>(c: &ColumnTable, at: (usize, f64), y: D) -> D {
    column_at(c, at, TableKind::Value, y)
}

/// A contact-table column's slope at `y`.
#[inline]
fn column_slope<D: KernelScalar>(c: &ColumnTable, at: (usize, f64), y: D) -> D {
    column_at(c, at, TableKind::D1, y)
}

/// The contact of one wheelset with its rails (inputs [`input`], outputs [`output`]).
#[derive(Debug)]
pub struct WheelsetContactFn {
    pub columns: TableColumns,
    pub mechanics: Arc<ContactMechanics>,
    pub material: Material,
    pub friction: f64,
    pub creep_scale: f64,
    /// Elastic normal contact (Hertz from the approach); otherwise the loads carry the load
    /// input (track-following).
    pub elastic: bool,
    pub creep_forces: bool,
    pub normal_damping: f64,
    /// Running speed [m/s].
    pub speed: f64,
    /// Spin of the wheelset about its axle [rad/s].
    pub spin: f64,
    /// The inputs that vary in the model. The partials with respect to the others (constant
    /// in the graph, so never read) are not needed: the generic kernel's gradient is only as
    /// wide as the varying inputs and reports the others as zero; the hand-derived kernel,
    /// which follows each partial's own inputs, computes them all.
    pub varying: [bool; NIN],
}

impl WheelsetContactFn {
    fn outputs<D: KernelScalar>(&self, x: &[D; NIN], out: &mut [D; NOUT]) {
        let [
            y_r,
            z_r,
            phi_r,
            psi,
            ydot,
            zdot,
            phidot,
            xdot,
            thetadot,
            psidot,
            load,
        ] = *x;
        let c = &self.columns;
        let zero = D::constant(0.0);
        // every column of a contact table shares its grid
        let at = c.roll.segment(y_r.re());
        let roll_tab = column(&c.roll, at, y_r);
        let z_tab = column(&c.z, at, y_r);
        let dphi = phi_r - roll_tab;
        let dz = z_tab - z_r;

        let hertz = HertzShapeFn {
            material: self.material,
        };
        let mut r = [zero; 2];
        let mut l = [zero; 2];
        let mut gamma = [zero; 2];
        let mut yc = [zero; 2];
        let mut cg = [zero; 2];
        let mut sg = [zero; 2];
        let mut k = [zero; 2];
        // Hertz's ellipse factors m_x, m_y, c, or the tabulated N0, a0, b0, C11, C22, C23
        let mut ellipse = [[zero; 3]; 2];
        let mut tab_mech = [[zero; 6]; 2];
        let mut approach = [zero; 2];
        for i in 0..2 {
            r[i] = column(&c.radius[i], at, y_r);
            gamma[i] = column(&c.gamma[i], at, y_r);
            yc[i] = column(&c.y_contact[i], at, y_r);
            l[i] = yc[i] - y_r;
            (sg[i], cg[i]) = gamma[i].sin_cos();
            if let Some(tm) = &c.tabulated {
                // tabulated mechanics: K = N0/q0^{3/2} (Hertz through the tabulated state)
                let n0 = column(&tm.normal[i], at, y_r);
                let q0 = column(&tm.penetration[i], at, y_r);
                k[i] = n0 / q0.powf(1.5);
                tab_mech[i] = [
                    n0,
                    column(&tm.semi_a[i], at, y_r),
                    column(&tm.semi_b[i], at, y_r),
                    column(&tm.c11[i], at, y_r),
                    column(&tm.c22[i], at, y_r),
                    column(&tm.c23[i], at, y_r),
                ];
            } else {
                let a_curv = column(&c.curvature_rolling[i], at, y_r) * 0.5;
                let b_raw = column(&c.curvature_lateral[i], at, y_r) * 0.5;
                let b_curv = if b_raw.re() > B_MIN {
                    b_raw
                } else {
                    D::constant(B_MIN)
                };
                let [kh, mx, my, cc] = call::<D, 2, 4>(&hertz, [a_curv, b_curv]);
                k[i] = kh;
                ellipse[i] = [mx, my, cc];
            }
            // approach along the normal: δn = [(z_tab − z_r) − (φ_r − φ_tab) l] cos γ
            approach[i] = (dz - dphi * l[i]) * cg[i];
        }

        let mut normal = [zero; 2];
        if self.elastic {
            for i in 0..2 {
                let u = approach[i];
                normal[i] = if u.re() > 0.0 {
                    k[i] * (u * u.sqrt())
                } else {
                    zero
                };
            }
        } else {
            // Σ N_i cos γ_i = load, around a common approach with offsets
            // Δ_i = −(φ_r − φ_tab) l_i cos γ_i
            let d = [0, 1].map(|i| -(dphi * l[i] * cg[i]));
            normal = call::<D, 7, 2>(
                &QuasiStaticNormalFn,
                [load, d[0], d[1], k[0], k[1], cg[0], cg[1]],
            );
        }
        if self.normal_damping > 0.0 {
            // −c δ̇n along the normal, δ̇n the total time derivative of the approach:
            // ∂δ/∂y_r ẏ_r + ∂δ/∂z_r ż_r + ∂δ/∂φ_r φ̇_r
            let droll = column_slope(&c.roll, at, y_r);
            let dztab = column_slope(&c.z, at, y_r);
            for i in 0..2 {
                let dyc = column_slope(&c.y_contact[i], at, y_r);
                let dgamma = column_slope(&c.gamma[i], at, y_r);
                let dl = dyc - D::constant(1.0);
                let d_dy = (dztab + droll * l[i] - dphi * dl) * cg[i]
                    - (dz - dphi * l[i]) * sg[i] * dgamma;
                let rate = d_dy * ydot - cg[i] * zdot - l[i] * cg[i] * phidot;
                let n = normal[i] + rate * self.normal_damping;
                normal[i] = if n.re() > 0.0 { n } else { zero };
            }
        }

        // creepages, creep forces and the forces on the wheelset
        let (v, om) = (self.speed, self.spin);
        let inv_v = 1.0 / v;
        let omega_x = phidot - psi * om;
        let omega_y = thetadot + om;
        let omega_z = psidot + phi_r * om;
        let mut force = [zero; 6];
        let mut fy_sum = zero;
        let tab_creep = TabulatedCreepFn {
            mechanics: &self.mechanics,
            friction: self.friction,
            creep_scale: self.creep_scale,
        };
        let creep = CreepFn {
            mechanics: &self.mechanics,
            friction: self.friction,
            creep_scale: self.creep_scale,
        };
        for i in 0..2 {
            let si = if i == 0 { 1.0 } else { -1.0 };
            // material velocity of the wheel at the contact
            let vx = xdot + v - omega_y * r[i] - psidot * l[i];
            let vy = ydot + omega_x * r[i];
            let vz = zdot + phidot * l[i];
            let xi_x = vx * inv_v;
            let xi_y = (vy * cg[i] + vz * sg[i] * si) * inv_v;
            let spin = (omega_y * sg[i] * (-si) + omega_z * cg[i]) * inv_v;
            let [fx, fy, mz, semi_a, semi_b] = if c.tabulated.is_some() {
                let [n0, a0, b0, c11, c22, c23] = tab_mech[i];
                call::<D, 10, 5>(
                    &tab_creep,
                    [normal[i], n0, a0, b0, c11, c22, c23, xi_x, xi_y, spin],
                )
            } else {
                let [mx, my, cc] = ellipse[i];
                call::<D, 7, 5>(&creep, [normal[i], mx, my, cc, xi_x, xi_y, spin])
            };
            let (fx, fy, mz) = if self.creep_forces {
                (fx, fy, mz)
            } else {
                (zero, zero, zero)
            };
            // force of the rail on the wheel in the track frame: Fx x̂ + Fy t + N n
            let fy_t = fy * cg[i] - normal[i] * sg[i] * si;
            let fz_t = fy * sg[i] * si + normal[i] * cg[i];
            // at the contact point (0, l, −(r − φ_r l)) from the wheelset centre, with the spin
            // moment Mz n about the normal n = (0, −s sin γ, cos γ)
            let arm_z = -(r[i] - phi_r * l[i]);
            force[0] += fx;
            force[1] += fy_t;
            force[2] += fz_t;
            force[3] += l[i] * fz_t - arm_z * fy_t;
            force[4] += arm_z * fx - mz * sg[i] * si;
            force[5] += mz * cg[i] - l[i] * fx;
            fy_sum += fy_t;
            // Y: lateral force of the wheel on the rail, positive outward (away from the
            // track centre); Q: its vertical force on the rail; Y/Q with Q clamped at 1 N
            let y_force = -fy_t * si;
            let q_force = fz_t;
            let yq = y_force
                / if q_force.re() > Q_SMALL {
                    q_force
                } else {
                    D::constant(Q_SMALL)
                };
            let base = output::WHEEL + i * WHEEL_QUANTITIES.len();
            out[base..base + WHEEL_QUANTITIES.len()].copy_from_slice(&[
                normal[i],
                fx,
                fy,
                mz,
                xi_x,
                xi_y,
                spin,
                y_force,
                q_force,
                yq,
                r[i],
                gamma[i],
                yc[i],
                semi_a,
                semi_b,
                approach[i],
            ]);
        }
        out[..6].copy_from_slice(&force);
        out[output::SUM_Y] = -fy_sum;
        out[output::ROLL_TABLE] = roll_tab;
        out[output::Z_TABLE] = z_tab;
        out[output::HERTZ_CONSTANT] = k[0];
        out[output::HERTZ_CONSTANT + 1] = k[1];
    }
}

/// A small positive load [N] below which Y/Q is not meaningful (its denominator is clamped).
const Q_SMALL: f64 = 1.0;

impl WheelsetContactFn {
    fn varying_count(&self) -> usize {
        self.varying.iter().filter(|v| **v).count()
    }

    /// Outputs and partials with the gradient over the `N` ≥ varying inputs.
    fn jacobian<const N: usize>(&self, xs: &[f64; NIN], out: &mut [f64], j: &mut [f64]) {
        // the varying inputs, in order: input idx[p] is the gradient's component p
        let mut idx = [0; N];
        let mut n = 0;
        for (i, v) in self.varying.iter().enumerate() {
            if *v {
                idx[n] = i;
                n += 1;
            }
        }
        let mut x: [Grad<N>; NIN] = xs.map(Grad::constant);
        for (p, &i) in idx[..n].iter().enumerate() {
            x[i] = Grad::seed(xs[i], p);
        }
        let mut o = [Grad::constant(0.0); NOUT];
        self.outputs(&x, &mut o);
        j.fill(0.0);
        for (k, d) in o.iter().enumerate() {
            out[k] = d.v;
            let row = &mut j[k * NIN..(k + 1) * NIN];
            for (p, &i) in idx[..n].iter().enumerate() {
                row[i] = d.d[p];
            }
        }
    }
}

impl ExternalFn for WheelsetContactFn {
    fn name(&self) -> &'static str {
        "wheelset_contact"
    }
    fn output_name(&self, k: usize) -> Option<String> {
        const GENERALISED: [&str; 6] = ["F_x", "F_y", "F_z", "M_roll", "M_pitch", "M_yaw"];
        let per = WHEEL_QUANTITIES.len();
        Some(match k {
            k if k < output::WHEEL => GENERALISED[k].to_string(),
            k if k < output::SUM_Y => {
                let w = (k - output::WHEEL) / per;
                let q = WHEEL_QUANTITIES[(k - output::WHEEL) % per].0;
                format!("{}.{q}", ["left", "right"][w])
            }
            output::SUM_Y => "sum_Y".into(),
            output::ROLL_TABLE => "roll_table".into(),
            output::Z_TABLE => "z_table".into(),
            k if k < NOUT => format!("K_H.{}", ["left", "right"][k - output::HERTZ_CONSTANT]),
            _ => return None,
        })
    }
    fn input_name(&self, k: usize) -> Option<String> {
        const NAMES: [&str; NIN] = [
            "y",
            "z",
            "roll",
            "yaw",
            "y_dot",
            "z_dot",
            "roll_dot",
            "x_dot",
            "pitch_dot",
            "yaw_dot",
            "load",
        ];
        NAMES.get(k).map(ToString::to_string)
    }
    fn n_in(&self) -> usize {
        NIN
    }
    fn n_out(&self) -> usize {
        NOUT
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        let xs: [f64; NIN] = std::array::from_fn(|i| x[i]);
        if self.has_hand_derived() {
            match jac {
                None => self.hand_derived::<false>(&xs, out, &mut [], Rows::ALL),
                Some(j) => self.hand_derived::<true>(&xs, out, j, Rows::ALL),
            }
        } else {
            self.eval_generic(&xs, out, jac);
        }
    }
    fn eval_rows(&self, x: &[f64], out: &mut [f64], jac: &mut [f64], rows: &[bool]) {
        if self.has_hand_derived() {
            let xs: [f64; NIN] = std::array::from_fn(|i| x[i]);
            self.hand_derived::<true>(&xs, out, jac, Rows::asked(rows));
        } else {
            self.eval(x, out, Some(jac));
        }
    }
}

impl WheelsetContactFn {
    /// [`ExternalFn::eval`] by the generic kernel ([`Self::outputs`]), for every
    /// configuration.
    fn eval_generic(&self, xs: &[f64; NIN], out: &mut [f64], jac: Option<&mut [f64]>) {
        match jac {
            None => {
                let mut o = [0.0; NOUT];
                self.outputs(xs, &mut o);
                out.copy_from_slice(&o);
            }
            // the gradient over the varying inputs only: 7 of the 11 for a wheelset whose
            // vertical follows the track
            Some(j) => match self.varying_count() {
                0..=7 => self.jacobian::<7>(xs, out, j),
                8 | 9 => self.jacobian::<9>(xs, out, j),
                _ => self.jacobian::<NIN>(xs, out, j),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quasi_static_loads_balance_the_vertical_load_and_have_exact_derivatives() {
        let f = QuasiStaticNormalFn;
        let x = [110e3, 2e-5, -3e-5, 9e10, 8e10, 0.999, 0.998];
        let mut out = [0.0; 2];
        let mut jac = [0.0; 14];
        f.eval(&x, &mut out, Some(&mut jac));
        let total = x[5] * out[0] + x[6] * out[1];
        assert!((total - x[0]).abs() < 1e-9 * x[0], "{total}");
        assert!(
            out[0] > out[1],
            "the left wheel (larger approach offset, stiffer) carries more"
        );
        for m in 0..7 {
            let h = 1e-6 * x[m].abs().max(1e-9);
            let mut xp = x;
            let mut xm = x;
            xp[m] += h;
            xm[m] -= h;
            let mut op = [0.0; 2];
            let mut om = [0.0; 2];
            f.eval(&xp, &mut op, None);
            f.eval(&xm, &mut om, None);
            for i in 0..2 {
                let fd = (op[i] - om[i]) / (2.0 * h);
                let exact = jac[i * 7 + m];
                assert!(
                    (fd - exact).abs() <= 1e-5 * fd.abs().max(exact.abs()).max(1e-3),
                    "∂N{i}/∂x{m}: {exact} vs {fd}"
                );
            }
        }
    }

    /// The kernel on the S1002 / 54E1 table of the contact-table tests, with SHE creep.
    fn kernel(elastic: bool, normal_damping: f64) -> WheelsetContactFn {
        use crate::contact::creep_force::CreepLaw;
        use crate::contact::geometry::{ContactGeometry, ContactSetup};
        use crate::contact::table::{ContactTable, LateralGrid};
        let setup = ContactSetup::s1002_on_54e1_1in20();
        let g = ContactGeometry::new(&setup).unwrap();
        let table =
            ContactTable::compute(&g, &LateralGrid::new(-0.007, 0.007, 0.0005).unwrap()).unwrap();
        let material = Material::steel();
        WheelsetContactFn {
            columns: TableColumns::new(&table),
            mechanics: Arc::new(ContactMechanics::new(CreepLaw::ShenHedrickElkins, material)),
            material,
            friction: 0.4,
            creep_scale: 1.0,
            elastic,
            creep_forces: true,
            normal_damping,
            speed: 30.0,
            spin: 30.0 / 0.445,
            varying: [true; NIN],
        }
    }

    #[test]
    fn wheelset_contact_jacobian_matches_central_differences() {
        // on the tread, 2.3 mm off centre, moving: every creepage non-zero, partly saturated
        let mut x = [0.0; NIN];
        x[input::Y] = 2.3e-3;
        x[input::YAW] = 1.5e-3;
        x[input::Y_DOT] = 0.05;
        x[input::Z_DOT] = 0.01;
        x[input::ROLL_DOT] = 0.02;
        x[input::X_DOT] = 0.003;
        x[input::PITCH_DOT] = -0.4;
        x[input::YAW_DOT] = 0.03;
        for (elastic, damping) in [(false, 0.0), (true, 0.0), (true, 2e5)] {
            let f = kernel(elastic, damping);
            let mut x = x;
            // rolled by 10 µrad from the table's roll at y (both wheels stay loaded), and for
            // the elastic contact lowered by 0.1 mm from the table's height
            let mut o = [0.0; NOUT];
            f.eval(&x, &mut o, None);
            x[input::ROLL] = o[output::ROLL_TABLE] + 1e-5;
            if elastic {
                x[input::Z] = o[output::Z_TABLE] - 1.1e-4;
            } else {
                x[input::LOAD] = 110e3;
            }
            let mut out = [0.0; NOUT];
            let mut jac = vec![0.0; NOUT * NIN];
            f.eval(&x, &mut out, Some(&mut jac));
            let mut value_only = [0.0; NOUT];
            f.eval(&x, &mut value_only, None);
            for k in 0..NOUT {
                assert!(
                    (out[k] - value_only[k]).abs() <= 1e-12 * out[k].abs(),
                    "output {k}: {} with derivatives, {} without",
                    out[k],
                    value_only[k]
                );
            }
            // with fewer varying inputs (the narrower gradient), the same partials
            let mut narrow = kernel(elastic, damping);
            for i in [input::X_DOT, input::PITCH_DOT, input::LOAD, input::Z] {
                narrow.varying[i] = false;
            }
            let (mut out_n, mut jac_n) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
            narrow.eval_generic(&x, &mut out_n, Some(&mut jac_n));
            f.eval_generic(&x, &mut out, Some(&mut jac));
            for k in 0..NOUT {
                assert_eq!(out_n[k], out[k], "output {k}");
                for m in 0..NIN {
                    let (a, b) = (jac_n[k * NIN + m], jac[k * NIN + m]);
                    if narrow.varying[m] {
                        assert!((a - b).abs() <= 1e-12 * b.abs(), "∂{k}/∂{m}: {a} vs {b}");
                    } else {
                        assert_eq!(a, 0.0);
                    }
                }
            }
            let n_left = out[wheel_output(0, "N")];
            assert!(n_left > 20e3, "loaded: {n_left}");
            for m in 0..NIN {
                let h = if m <= input::YAW { 1e-8 } else { 1e-6 };
                let (mut xp, mut xm) = (x, x);
                xp[m] += h;
                xm[m] -= h;
                let (mut op, mut om) = ([0.0; NOUT], [0.0; NOUT]);
                f.eval(&xp, &mut op, None);
                f.eval(&xm, &mut om, None);
                for k in 0..NOUT {
                    let fd = (op[k] - om[k]) / (2.0 * h);
                    let exact = jac[k * NIN + m];
                    let scale = fd.abs().max(exact.abs()).max(1e-6 * out[k].abs() / h);
                    assert!(
                        (fd - exact).abs() <= 1e-4 * scale + 1e-9,
                        "elastic {elastic}, damping {damping}: ∂out{k}/∂in{m} = {exact}, \
                         central difference {fd}"
                    );
                }
            }
        }
    }

    #[test]
    fn hand_derived_kernel_equals_the_generic_one() {
        use crate::contact::creep_force::CreepLaw;
        let laws = [
            CreepLaw::KalkerLinear,
            CreepLaw::JohnsonVermeulen,
            CreepLaw::ShenHedrickElkins,
        ];
        // on the tread, on the flange root, one wheel nearly unloaded, fully saturated, one
        // wheel lifted (the kernel computes both wheels side by side: each takes its own
        // branches)
        let states: [(f64, f64, f64, f64); 5] = [
            (2.3e-3, 1e-5, 0.05, 1.0),
            (6.4e-3, -2e-5, -0.08, 1.0),
            (-4.1e-3, 3.5e-4, 0.02, 1.0),
            (1.2e-3, 5e-6, 0.6, 4.0),
            (1.5e-3, 4e-3, 0.03, 1.0),
        ];
        let mut checked = 0;
        for elastic in [false, true] {
            for law in laws {
                for creep_forces in [true, false] {
                    for &(y, roll_offset, ydot, scale) in &states {
                        let mut f = kernel(elastic, 0.0);
                        f.mechanics = Arc::new(ContactMechanics::new(law, f.material));
                        f.creep_forces = creep_forces;
                        f.creep_scale = scale;
                        assert!(f.has_hand_derived());
                        let mut x = [0.0; NIN];
                        x[input::Y] = y;
                        x[input::YAW] = -2e-3;
                        x[input::Y_DOT] = ydot;
                        x[input::Z_DOT] = -0.01;
                        x[input::ROLL_DOT] = 0.03;
                        x[input::X_DOT] = 0.002;
                        x[input::PITCH_DOT] = 0.3;
                        x[input::YAW_DOT] = -0.02;
                        let mut o = [0.0; NOUT];
                        f.eval_generic(&x, &mut o, None);
                        x[input::ROLL] = o[output::ROLL_TABLE] + roll_offset;
                        if elastic {
                            x[input::Z] = o[output::Z_TABLE] - 1.1e-4;
                        } else {
                            x[input::LOAD] = 110e3;
                        }
                        let (mut og, mut jg) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
                        let (mut oh, mut jh) = ([0.0; NOUT], vec![0.0; NOUT * NIN]);
                        let mut ov = [0.0; NOUT];
                        f.eval_generic(&x, &mut og, Some(&mut jg));
                        if roll_offset > 1e-3 {
                            let loads = [0, 1].map(|i| og[wheel_output(i, "N")]);
                            assert!(
                                loads.iter().filter(|n| **n == 0.0).count() == 1,
                                "one wheel lifted: {loads:?}"
                            );
                        }
                        f.hand_derived::<true>(&x, &mut oh, &mut jh, Rows::ALL);
                        f.hand_derived::<false>(&x, &mut ov, &mut [], Rows::ALL);
                        // the rows asked for alone (the Corail's: lateral force, roll and
                        // yaw moments), the same; the others untouched
                        let mut jf = vec![f64::NAN; NOUT * NIN];
                        let mut asked = vec![false; NOUT];
                        for k in [1, 3, 5] {
                            asked[k] = true;
                        }
                        f.hand_derived::<true>(&x, &mut [0.0; NOUT], &mut jf, Rows::asked(&asked));
                        for (k, (a, b)) in jf.chunks(NIN).zip(jh.chunks(NIN)).enumerate() {
                            if asked[k] {
                                assert_eq!(a, b, "row {k}");
                            } else {
                                assert!(a.iter().all(|v| v.is_nan()), "row {k} untouched");
                            }
                        }
                        let case = format!(
                            "elastic {elastic}, {law:?}, creep {creep_forces}, y {y}, scale {scale}"
                        );
                        for k in 0..NOUT {
                            let name = f.output_name(k).unwrap();
                            let tol = 1e-12 * og[k].abs().max(1e-300);
                            assert!(
                                (oh[k] - og[k]).abs() <= tol,
                                "{case}: {name} {} vs {}",
                                oh[k],
                                og[k]
                            );
                            // the dual numbers round differently from f64 (a/b as a·(1/b))
                            assert!(
                                (ov[k] - oh[k]).abs() <= 1e-14 * oh[k].abs(),
                                "{case}: {name} without partials {} vs {}",
                                ov[k],
                                oh[k]
                            );
                            let row = &jg[k * NIN..(k + 1) * NIN];
                            // identically constant outputs (ΣN cos γ = Q) have partials
                            // of rounding size, from cancelling terms of the output's size
                            let scale = row.iter().fold(og[k].abs(), |m, v| m.max(v.abs()));
                            for m in 0..NIN {
                                let (a, b) = (jh[k * NIN + m], row[m]);
                                assert!(
                                    (a - b).abs() <= 1e-9 * scale,
                                    "{case}: ∂{name}/∂{} = {a}, generic {b}",
                                    f.input_name(m).unwrap()
                                );
                            }
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 60);
    }

    #[test]
    fn fast_cube_root_is_within_1e_14() {
        let mut u = 1e-300;
        while u < 1e300 {
            for f in [1.0, 1.37, 2.0, 3.1, 7.9] {
                let v = u * f;
                let (fast, exact) = (cbrt_fast(v), v.cbrt());
                assert!(
                    (fast - exact).abs() <= 1e-14 * exact,
                    "{v}: {fast} vs {exact}"
                );
            }
            u *= 10.0;
        }
        assert_eq!(cbrt_fast(0.0), 0.0);
        assert!(cbrt_fast(f64::NAN).is_nan());
    }

    #[test]
    fn every_output_and_input_has_its_own_name() {
        let f = kernel(false, 0.0);
        let names: Vec<String> = (0..NOUT).map(|k| f.output_name(k).unwrap()).collect();
        let unique: std::collections::HashSet<&String> = names.iter().collect();
        assert_eq!(unique.len(), NOUT, "{names:?}");
        assert_eq!(names[wheel_output(1, "YQ")], "right.YQ");
        assert_eq!(names[output::HERTZ_CONSTANT + 1], "K_H.right");
        assert!(f.output_name(NOUT).is_none());
        assert_eq!(f.input_name(input::LOAD).as_deref(), Some("load"));
        assert!(f.input_name(NIN).is_none());
    }

    #[test]
    fn quasi_static_loads_carry_the_load_to_the_solver_tolerance() {
        // from equal offsets to one wheel nearly unloaded: the common approach here is about
        // (Q/ΣcK)^{2/3} ≈ 85 µm, the offsets up to ±80 µm around it
        let f = QuasiStaticNormalFn;
        for k in 0..=40 {
            let spread = 2e-6 * f64::from(k);
            let x = [110e3, spread, -spread, 9e10, 8e10, 0.999, 0.998];
            let mut out = [0.0; 2];
            f.eval(&x, &mut out, None);
            let total = x[5] * out[0] + x[6] * out[1];
            assert!(
                (total - x[0]).abs() <= 2e-13 * x[0],
                "offsets ±{spread}: {total} for {}",
                x[0]
            );
        }
    }
}
