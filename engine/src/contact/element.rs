//! The wheel–rail contact element: a wheelset on two rails.
//!
//! It wires contact geometry (a [`ContactTable`] over the wheelset's lateral displacement
//! relative to the track) and contact mechanics (Hertz and a creep-force law) into the
//! equations of motion, as graph nodes so that the Jacobian stays exact: table columns are
//! interpolation nodes with derivatives, the Hertz constant, the quasi-static normal loads and
//! the creep laws are external functions that report their partial derivatives (dual numbers).
//!
//! Per wheel `i` (s_i = +1 left, −1 right), with the wheelset's coordinates relative to the
//! track (`y_r = y − y_a`, `z_r = z − z_v`, `φ_r = φ − φ_t`) and the table at `y_r`:
//! - lateral arm of the contact `l_i = y_c,i − y_r`, rolling radius `r_i`, contact angle `γ_i`
//!   (track frame, roll included), normal `n_i = (0, −s_i sin γ_i, cos γ_i)` (force of the
//!   rail on the wheel), lateral tangent `t_i = (0, cos γ_i, s_i sin γ_i)`;
//! - normal force: **elastic** — Hertz `N_i = K_H,i δn_i^{3/2}` from the approach
//!   `δn_i = [(z_tab − z_r) − (φ_r − φ_tab) l_i] cos γ_i` (the rigid-contact pose of the table
//!   is where both wheels just touch); **track** — the wheelset's vertical is prescribed by
//!   the track and the loads solve `Σ N_i cos γ_i = m a_z − F_z` (its vertical equilibrium with
//!   every other force on it), distributed by the same Hertz law around a common approach, so
//!   the roll stays a dynamic coordinate; the vertical components of the creep forces are left
//!   out of that balance (small on the tread; they make the loads approximate in flange
//!   contact);
//! - material velocity of the wheel at the contact, spin Ω about the axle (first order, the
//!   longitudinal offset of the contact of a yawed wheel included):
//!   `v_x = V + ẋ − (Ω + θ̇) r_i − ψ̇ l_i`, `v_y = ẏ_r + (φ̇_r − Ω ψ) r_i`, `v_z = ż_r + φ̇_r l_i`;
//!   creepages `ξx = v_x/V`, `ξy = (v_y cos γ_i + s_i v_z sin γ_i)/V`, spin
//!   `φ_i = [−s_i (Ω + θ̇) sin γ_i + (ψ̇ + Ω φ_r) cos γ_i]/V` (contact-mechanics.md §5;
//!   NOTATION.md, contact mechanics);
//! - force on the wheelset `F_i = Fx x̂ + Fy t_i + N_i n_i` at `(0, l_i, −(r_i − φ_r l_i))` from
//!   its centre, plus the spin moment `Mz n_i`.
//!
//! Outputs per wheel: N, creep forces, creepages, contact position, Y (lateral force of the
//! wheel on the rail, positive outward), Q (vertical), Y/Q; per axle ΣY. Events stop the run
//! on derailment (Y/Q above the limit), lift-off and leaving the table's range.

use std::sync::Arc;

use nalgebra::{Const, SVector, U1};
use num_dual::{Derivative, DualSVec64};

use super::creep_force::{ContactMechanics, CreepInput};
use super::hertz::{HertzTable, Material};
use super::kalker::KalkerCoefficients;
use super::table::ContactTable;
use crate::diag::Error;
use crate::expr::{ExternalFn, NodeId, TableFn, TableKind};
use crate::mechanics::elements::{
    Attachment, ElementChannel, ElementEvent, Emitted, ForceElement, fmt_num,
};
use crate::mechanics::{Assembly, BodyId, BodyRef};
use crate::spec::Coord;

/// How the normal contact is modelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalContact {
    /// Hertz from the penetration; the wheelset's vertical (and roll) coordinates are free.
    Elastic,
    /// The wheelset's vertical follows the track; the total load comes from its vertical
    /// equilibrium. `z_acc` is the prescribed vertical acceleration.
    Track { z_acc: NodeId },
}

/// A column of a contact table as a function of the lateral displacement [m]: monotone
/// piecewise-cubic Hermite interpolation (PCHIP, Fritsch & Carlson 1980, SIAM J. Numer. Anal.
/// 17(2):238–246) on the table's uniform grid, linear extrapolation beyond it.
///
/// PCHIP is C¹, so creep and normal forces — and the Jacobian — are continuous as the contact
/// moves over the grid (linear interpolation makes the Jacobian jump at every node, which
/// forces implicit integrators into many rejected steps), and it does not overshoot at the
/// jumps of the contact point (tread to flange), where a cubic spline would ring.
#[derive(Debug)]
pub struct ColumnTable {
    name: String,
    y0: f64,
    dy: f64,
    values: Vec<f64>,
    /// Derivatives at the nodes.
    slopes: Vec<f64>,
}

impl ColumnTable {
    pub fn new(name: impl Into<String>, y0: f64, dy: f64, values: Vec<f64>) -> Self {
        let n = values.len();
        let delta: Vec<f64> = values.windows(2).map(|w| (w[1] - w[0]) / dy).collect();
        let mut slopes = vec![0.0; n];
        if n == 2 {
            slopes = vec![delta[0]; 2];
        } else if n > 2 {
            for k in 1..n - 1 {
                let (a, b) = (delta[k - 1], delta[k]);
                // harmonic mean of same-sign secants, zero at a local extremum
                slopes[k] = if a * b > 0.0 {
                    2.0 * a * b / (a + b)
                } else {
                    0.0
                };
            }
            // one-sided three-point ends, limited to keep monotonicity
            let end = |d0: f64, d1: f64| {
                let m = 1.5 * d0 - 0.5 * d1;
                if m * d0 <= 0.0 {
                    0.0
                } else if d0 * d1 <= 0.0 && m.abs() > 3.0 * d0.abs() {
                    3.0 * d0
                } else {
                    m
                }
            };
            slopes[0] = end(delta[0], delta[1]);
            slopes[n - 1] = end(delta[n - 2], delta[n - 3]);
        }
        Self {
            name: name.into(),
            y0,
            dy,
            values,
            slopes,
        }
    }

    fn segment(&self, y: f64) -> (usize, f64) {
        let n = self.values.len();
        let u = (y - self.y0) / self.dy;
        // `as usize` truncates, which is the floor here (u ≥ 0 after the max; NaN gives 0):
        // `f64::floor` is a libm call on the baseline x86-64 target
        let k = (u.max(0.0) as usize).min(n - 2);
        (k, u - k as f64)
    }
}

impl TableFn for ColumnTable {
    fn name(&self) -> &str {
        &self.name
    }
    fn eval(&self, y: f64, kind: TableKind) -> f64 {
        let (k, t) = self.segment(y);
        self.eval_in(k, t, kind)
    }
    fn eval_kinds(&self, y: f64, kinds: &[TableKind], out: &mut [f64]) {
        let (k, t) = self.segment(y);
        for (o, kind) in out.iter_mut().zip(kinds) {
            *o = self.eval_in(k, t, *kind);
        }
    }
}

impl ColumnTable {
    /// The quantity `kind` at `t` of segment `k` (as [`ColumnTable::segment`] gives them).
    #[inline]
    fn eval_in(&self, k: usize, t: f64, kind: TableKind) -> f64 {
        let n = self.values.len();
        // linear extrapolation with the end slopes
        if !(0.0..=1.0).contains(&t) {
            let (i, dt) = if t < 0.0 {
                (0, t * self.dy)
            } else {
                (n - 1, (t - 1.0) * self.dy)
            };
            return match kind {
                TableKind::Value => self.values[i] + self.slopes[i] * dt,
                TableKind::D1 => self.slopes[i],
                TableKind::D2 | TableKind::D3 => 0.0,
                TableKind::Integral => f64::NAN,
            };
        }
        let h = self.dy;
        let (p0, p1) = (self.values[k], self.values[k + 1]);
        let (m0, m1) = (self.slopes[k] * h, self.slopes[k + 1] * h);
        // cubic Hermite basis on t ∈ [0, 1]
        match kind {
            TableKind::Value => {
                let t2 = t * t;
                let t3 = t2 * t;
                (2.0 * t3 - 3.0 * t2 + 1.0) * p0
                    + (t3 - 2.0 * t2 + t) * m0
                    + (-2.0 * t3 + 3.0 * t2) * p1
                    + (t3 - t2) * m1
            }
            TableKind::D1 => {
                let t2 = t * t;
                ((6.0 * t2 - 6.0 * t) * p0
                    + (3.0 * t2 - 4.0 * t + 1.0) * m0
                    + (-6.0 * t2 + 6.0 * t) * p1
                    + (3.0 * t2 - 2.0 * t) * m1)
                    / h
            }
            TableKind::D2 => {
                ((12.0 * t - 6.0) * p0
                    + (6.0 * t - 4.0) * m0
                    + (-12.0 * t + 6.0) * p1
                    + (6.0 * t - 2.0) * m1)
                    / (h * h)
            }
            TableKind::D3 => (12.0 * p0 + 6.0 * m0 - 12.0 * p1 + 6.0 * m1) / (h * h * h),
            TableKind::Integral => f64::NAN,
        }
    }
}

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
        // the common approach of equal offsets at the stiffness-weighted mean offset: its
        // residual is second order in the offsets' spread
        let mut x = pow23(q / ck) - (w[0] * d[0] + w[1] * d[1]) / ck;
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
        let q = x[0];
        let d = [x[1], x[2]];
        let k = [x[3], x[4]];
        let c = [x[5], x[6]];
        if !(q > 0.0) {
            // no load to carry: the wheelset lifts off (an event stops the run)
            out.fill(0.0);
            if let Some(j) = jac {
                j.fill(0.0);
            }
            return;
        }
        let d0 = Self::solve(q, d, k, c);
        let u = [(d0 + d[0]).max(0.0), (d0 + d[1]).max(0.0)];
        for i in 0..2 {
            out[i] = k[i] * pow15(u[i]);
        }
        let Some(j) = jac else { return };
        // implicit function theorem on f(δ0, x) = Σ c_i K_i u_i^{3/2} − Q = 0
        let s = [1.5 * k[0] * u[0].sqrt(), 1.5 * k[1] * u[1].sqrt()]; // ∂N_i/∂δ0
        let df_dd0 = c[0] * s[0] + c[1] * s[1];
        // ∂f/∂x for x = [Q, Δ_L, Δ_R, K_L, K_R, c_L, c_R]
        let df = [
            -1.0,
            c[0] * s[0],
            c[1] * s[1],
            c[0] * pow15(u[0]),
            c[1] * pow15(u[1]),
            out[0],
            out[1],
        ];
        for i in 0..2 {
            for m in 0..7 {
                let dd0 = if df_dd0 > 0.0 { -df[m] / df_dd0 } else { 0.0 };
                let mut v = s[i] * dd0;
                if m == 1 + i {
                    v += s[i];
                }
                if m == 3 + i {
                    v += pow15(u[i]);
                }
                j[i * 7 + m] = v;
            }
        }
    }
}

/// Creep forces and the contact ellipse: inputs [N, m_x, m_y, c, ξx, ξy, φ] (the ellipse
/// factors of [`HertzShapeFn`]), outputs [Fx, Fy, Mz, a, b] with Hertz's
/// `a = m_x (c N)^{1/3}`, `b = m_y (c N)^{1/3}`. The creepages are multiplied by
/// `creep_scale` before the law sees them (a factor on every creep coefficient of the linear
/// and saturated-linear laws).
#[derive(Debug)]
struct CreepFn {
    mechanics: Arc<ContactMechanics>,
    friction: f64,
    creep_scale: f64,
}

impl CreepFn {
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

impl ExternalFn for CreepFn {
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
struct TabulatedCreepFn {
    mechanics: Arc<ContactMechanics>,
    friction: f64,
    creep_scale: f64,
}

impl TabulatedCreepFn {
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

impl ExternalFn for TabulatedCreepFn {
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

/// Columns of a contact table shared by the wheel–rail elements that use it.
#[derive(Debug, Clone)]
pub struct TableColumns {
    pub roll: Arc<ColumnTable>,
    pub z: Arc<ColumnTable>,
    /// Per wheel `[left, right]`.
    pub radius: [Arc<ColumnTable>; 2],
    pub gamma: [Arc<ColumnTable>; 2],
    pub y_contact: [Arc<ColumnTable>; 2],
    pub curvature_rolling: [Arc<ColumnTable>; 2],
    pub curvature_lateral: [Arc<ColumnTable>; 2],
    pub y_range: (f64, f64),
    /// Largest contact angle of each wheel in the table [rad] (the flange angle).
    pub max_gamma: [f64; 2],
    /// Nominal rolling radii [m].
    pub nominal_radius: [f64; 2],
    /// Contact mechanics tabulated with the geometry (a DYTSI RSGEO table): then the Hertz
    /// constant, the ellipse and Kalker's coefficients come from these columns instead of
    /// Hertz and Kalker from the curvatures (which such a table does not have).
    pub tabulated: Option<TabulatedColumns>,
}

/// Per-wheel contact mechanics of a precomputed table (`[left, right]`), at the tabulated
/// quasi-static state: normal force N0 [N] with its approach q0 [m] (so K = N0/q0^{3/2}),
/// ellipse semi-axes a0 (rolling direction), b0 [m] at N0, Kalker's C11, C22, C23 [-].
#[derive(Debug, Clone)]
pub struct TabulatedColumns {
    pub normal: [Arc<ColumnTable>; 2],
    pub penetration: [Arc<ColumnTable>; 2],
    pub semi_a: [Arc<ColumnTable>; 2],
    pub semi_b: [Arc<ColumnTable>; 2],
    pub c11: [Arc<ColumnTable>; 2],
    pub c22: [Arc<ColumnTable>; 2],
    pub c23: [Arc<ColumnTable>; 2],
}

impl TableColumns {
    pub fn new(t: &ContactTable) -> Self {
        let y0 = t.grid.y(0);
        let dy = if t.grid.n > 1 {
            t.grid.y(1) - t.grid.y(0)
        } else {
            1.0
        };
        let col = |name: &str, v: &[f64]| Arc::new(ColumnTable::new(name, y0, dy, v.to_vec()));
        let side = ["left", "right"];
        let per = |f: &dyn Fn(usize) -> Arc<ColumnTable>| [f(0), f(1)];
        let max_gamma = [0, 1].map(|i| {
            t.wheels[i]
                .gamma
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        });
        Self {
            roll: col("contact_roll", &t.roll),
            z: col("contact_z", &t.z),
            radius: per(&|i| col(&format!("radius_{}", side[i]), &t.wheels[i].radius)),
            gamma: per(&|i| col(&format!("gamma_{}", side[i]), &t.wheels[i].gamma)),
            y_contact: per(&|i| col(&format!("y_contact_{}", side[i]), &t.wheels[i].y_track)),
            curvature_rolling: per(&|i| {
                col(
                    &format!("curvature_rolling_{}", side[i]),
                    &t.wheels[i].curvature_rolling,
                )
            }),
            curvature_lateral: per(&|i| {
                let v: Vec<f64> = t.wheels[i]
                    .curvature_wheel
                    .iter()
                    .zip(&t.wheels[i].curvature_rail)
                    .map(|(w, r)| w + r)
                    .collect();
                col(&format!("curvature_lateral_{}", side[i]), &v)
            }),
            y_range: (t.grid.y(0), t.grid.y_max()),
            max_gamma,
            nominal_radius: t.info.radius,
            tabulated: None,
        }
    }
}

/// The smallest relative lateral curvature B [1/m] passed to Hertz: near-conformal contact
/// (B → 0) is outside Hertz theory; the contact is then treated as a very elongated ellipse.
const B_MIN: f64 = 1e-3;

/// A wheel–rail contact element.
#[derive(Debug)]
pub struct WheelRail {
    pub name: String,
    pub wheelset: BodyId,
    pub wheelset_mass: f64,
    /// Nominal longitudinal position of the wheelset [m] (where it samples the track).
    pub x: f64,
    pub columns: TableColumns,
    pub mechanics: Arc<ContactMechanics>,
    pub material: Material,
    pub friction: f64,
    pub normal: NormalContact,
    pub speed: f64,
    /// Spin of the wheelset about its axle [rad/s].
    pub spin: f64,
    /// Y/Q limit that stops the run, if any.
    pub yq_limit: Option<f64>,
    pub stop_on_lift_off: bool,
    pub law_name: String,
    /// Tangential (creep) forces on; off, only the normal forces act (the seed's "null creep
    /// forces" case).
    pub creep_forces: bool,
    /// Normal contact damping [N s/m]: a force −c δ̇n along each contact normal (the wheel
    /// cannot be pulled: the total normal force stays ≥ 0).
    pub normal_damping: f64,
    /// Degrees of freedom of the model (to form total time derivatives of positions).
    pub ndof: usize,
    /// Factor on the creepages passed to the creep law (1 for the physical contact).
    pub creep_scale: f64,
}

impl ForceElement for WheelRail {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "wheel_rail"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (
            Attachment {
                body: BodyRef::Ground,
                r: [self.x, 0.0, 0.0],
            },
            Attachment {
                body: BodyRef::Body(self.wheelset),
                r: [0.0; 3],
            },
        )
    }
    fn emit_last(&self) -> bool {
        // the track-following normal contact balances every other force on the wheelset
        true
    }
    fn spins_body(&self) -> Option<(BodyId, f64)> {
        Some((self.wheelset, self.spin))
    }
    fn describe(&self) -> String {
        format!(
            "{} creep, μ = {}, {} normal contact, table y ∈ [{}, {}] mm, V = {} m/s, Ω = {} rad/s{}{}",
            self.law_name,
            fmt_num(self.friction),
            match self.normal {
                NormalContact::Elastic => "elastic",
                NormalContact::Track { .. } => "track-following",
            },
            fmt_num(self.columns.y_range.0 * 1e3),
            fmt_num(self.columns.y_range.1 * 1e3),
            fmt_num(self.speed),
            fmt_num(self.spin),
            self.yq_limit
                .map_or_else(String::new, |l| format!(", Y/Q limit {}", fmt_num(l))),
            if self.creep_scale == 1.0 {
                String::new()
            } else {
                format!(", creep coefficients ×{}", fmt_num(self.creep_scale))
            }
        )
    }

    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        use crate::expr::{BinOp, UnOp};
        if self.speed <= 0.0 {
            return Err(Error::input(
                crate::diag::Location::None,
                format!(
                    "wheel–rail element '{}' needs a positive running speed",
                    self.name
                ),
            ));
        }
        let ws = self.wheelset;
        let m = asm.coordinates(ws);
        // every other vertical force on the wheelset (gravity and suspension: this element is
        // emitted after them), for the track-following normal contact
        let fz_other = asm.force_sum(ws, Coord::Z.index());
        let track = asm.track().clone();
        let track = track.at(asm.g, self.x);
        let g = &mut *asm.g;
        let v = self.speed;
        let om = self.spin;
        let diff_t = |g: &mut crate::expr::Graph, n| {
            g.diff_time(n).map_err(|e| Error::Numerical(e.to_string()))
        };

        // wheelset relative to the track
        let y_r = g.sub(m.pos[1], track.alignment);
        let z_r = g.sub(m.pos[2], track.level);
        let phi_r = g.sub(m.pos[3], track.roll);
        let psi = m.pos[5];
        let dya = diff_t(g, track.alignment)?;
        let dza = diff_t(g, track.level)?;
        let dpa = diff_t(g, track.roll)?;
        let ydot = g.sub(m.vel[1], dya);
        let zdot = g.sub(m.vel[2], dza);
        let phidot = g.sub(m.vel[3], dpa);
        let (xdot, thetadot, psidot) = (m.vel[0], m.vel[4], m.vel[5]);

        // table lookups at the relative lateral displacement
        let c = &self.columns;
        let tab = |g: &mut crate::expr::Graph, t: &Arc<ColumnTable>, arg| {
            let id = g.add_table(Arc::clone(t) as Arc<dyn TableFn>);
            g.table_eval(id, TableKind::Value, arg)
        };
        let roll_tab = tab(g, &c.roll, y_r);
        let z_tab = tab(g, &c.z, y_r);
        let hertz_fn = g.add_func(Arc::new(HertzShapeFn {
            material: self.material,
        }));
        let creep_fn = g.add_func(Arc::new(CreepFn {
            mechanics: Arc::clone(&self.mechanics),
            friction: self.friction,
            creep_scale: self.creep_scale,
        }));
        let tab_creep_fn = self.columns.tabulated.as_ref().map(|_| {
            g.add_func(Arc::new(TabulatedCreepFn {
                mechanics: Arc::clone(&self.mechanics),
                friction: self.friction,
                creep_scale: self.creep_scale,
            }))
        });

        let dphi = g.sub(phi_r, roll_tab);
        let dz = g.sub(z_tab, z_r);
        let zero = g.zero();
        let side = ["left", "right"];
        let mut r = [zero; 2];
        let mut l = [zero; 2];
        let mut cg = [zero; 2];
        let mut sg = [zero; 2];
        let mut gamma = [zero; 2];
        let mut yc = [zero; 2];
        let mut a_curv = [zero; 2];
        let mut b_curv = [zero; 2];
        // Hertz's ellipse factors m_x, m_y, c
        let mut ellipse = [[zero; 3]; 2];
        let mut k = [zero; 2];
        let mut approach = [zero; 2];
        // N0, a0, b0, C11, C22, C23 per wheel when the mechanics are tabulated
        let mut tab_mech = [[zero; 6]; 2];
        for i in 0..2 {
            r[i] = tab(g, &c.radius[i], y_r);
            gamma[i] = tab(g, &c.gamma[i], y_r);
            yc[i] = tab(g, &c.y_contact[i], y_r);
            l[i] = g.sub(yc[i], y_r);
            cg[i] = g.unary(UnOp::Cos, gamma[i]);
            sg[i] = g.unary(UnOp::Sin, gamma[i]);
            if let Some(tm) = &c.tabulated {
                // tabulated mechanics: K = N0/q0^{3/2} (Hertz through the tabulated state)
                let n0 = tab(g, &tm.normal[i], y_r);
                let q0 = tab(g, &tm.penetration[i], y_r);
                let p = g.constant(1.5);
                let q15 = g.binary(BinOp::Pow, q0, p);
                k[i] = g.div(n0, q15);
                tab_mech[i] = [
                    n0,
                    tab(g, &tm.semi_a[i], y_r),
                    tab(g, &tm.semi_b[i], y_r),
                    tab(g, &tm.c11[i], y_r),
                    tab(g, &tm.c22[i], y_r),
                    tab(g, &tm.c23[i], y_r),
                ];
            } else {
                let kr = tab(g, &c.curvature_rolling[i], y_r);
                let kl = tab(g, &c.curvature_lateral[i], y_r);
                a_curv[i] = g.scale(0.5, kr);
                let b_raw = g.scale(0.5, kl);
                let bmin = g.constant(B_MIN);
                b_curv[i] = g.binary(BinOp::Max, b_raw, bmin);
                let call = g.call_site(hertz_fn, vec![a_curv[i], b_curv[i]]);
                k[i] = g.call_output(call, 0);
                ellipse[i] = [
                    g.call_output(call, 1),
                    g.call_output(call, 2),
                    g.call_output(call, 3),
                ];
            }
            // approach along the normal: δn = [(z_tab − z_r) − (φ_r − φ_tab) l] cos γ
            let tilt = g.mul(dphi, l[i]);
            let dv = g.sub(dz, tilt);
            approach[i] = g.mul(dv, cg[i]);
        }

        // normal forces, and the quantity whose sign change means lift-off
        let mut normal = [zero; 2];
        let mut lift: Vec<(String, NodeId)> = Vec::new();
        match self.normal {
            NormalContact::Elastic => {
                let p = g.constant(1.5);
                for i in 0..2 {
                    let u = g.binary(BinOp::Max, approach[i], zero);
                    let u15 = g.binary(BinOp::Pow, u, p);
                    normal[i] = g.mul(k[i], u15);
                    lift.push((format!("{} wheel", side[i]), g.neg(approach[i])));
                }
            }
            NormalContact::Track { z_acc } => {
                // Σ N_i cos γ_i = m a_z − F_z(other forces)
                let ma = g.scale(self.wheelset_mass, z_acc);
                let q = g.sub(ma, fz_other);
                // relative approaches Δ_i = −(φ_r − φ_tab) l_i cos γ_i around a common one
                let mut d = [zero; 2];
                for i in 0..2 {
                    let t = g.mul(dphi, l[i]);
                    let tc = g.mul(t, cg[i]);
                    d[i] = g.neg(tc);
                }
                let f = g.add_func(Arc::new(QuasiStaticNormalFn));
                let call = g.call_site(f, vec![q, d[0], d[1], k[0], k[1], cg[0], cg[1]]);
                normal = [g.call_output(call, 0), g.call_output(call, 1)];
                lift.push(("wheelset".to_string(), g.neg(q)));
                // a wheel is off the rail when its load vanishes
                let one = g.one();
                for i in 0..2 {
                    lift.push((format!("{} wheel", side[i]), g.sub(one, normal[i])));
                }
            }
        }

        // normal damping on the rate of approach (total time derivative of the approach)
        if self.normal_damping > 0.0 {
            for i in 0..2 {
                let rate = g
                    .total_time_derivative(approach[i], self.ndof)
                    .map_err(|e| Error::Numerical(e.to_string()))?;
                let fd = g.scale(self.normal_damping, rate);
                let n = g.add(normal[i], fd);
                normal[i] = g.binary(BinOp::Max, n, zero);
            }
        }

        // creepages, creep forces and the forces on the wheelset
        let inv_v = 1.0 / v;
        let mut channels: Vec<ElementChannel> = Vec::new();
        let mut forces: Vec<([NodeId; 3], [NodeId; 3], [NodeId; 3])> = Vec::new(); // (F, arm, M)
        let mut y_lat = [zero; 2];
        let mut events: Vec<ElementEvent> = Vec::new();
        let omega_x = {
            let t = g.scale(om, psi);
            g.sub(phidot, t)
        };
        let spin_axis = g.constant(om);
        let omega_y = g.add(spin_axis, thetadot);
        let omega_z = {
            let t = g.scale(om, phi_r);
            g.add(psidot, t)
        };
        for i in 0..2 {
            let si = if i == 0 { 1.0 } else { -1.0 };
            // material velocity of the wheel at the contact
            let wr = g.mul(omega_y, r[i]);
            let pl = g.mul(psidot, l[i]);
            let vx = {
                let a = g.constant(v);
                let b = g.add(a, xdot);
                let c1 = g.sub(b, wr);
                g.sub(c1, pl)
            };
            let vy = {
                let a = g.mul(omega_x, r[i]);
                g.add(ydot, a)
            };
            let vz = {
                let a = g.mul(phidot, l[i]);
                g.add(zdot, a)
            };
            let xi_x = g.scale(inv_v, vx);
            let xi_y = {
                let a = g.mul(vy, cg[i]);
                let b = g.mul(vz, sg[i]);
                let b = g.scale(si, b);
                let s = g.add(a, b);
                g.scale(inv_v, s)
            };
            let spin = {
                let a = g.mul(omega_y, sg[i]);
                let a = g.scale(-si, a);
                let b = g.mul(omega_z, cg[i]);
                let s = g.add(a, b);
                g.scale(inv_v, s)
            };
            let call = if let Some(f) = tab_creep_fn {
                let [n0, a0, b0, c11, c22, c23] = tab_mech[i];
                g.call_site(
                    f,
                    vec![normal[i], n0, a0, b0, c11, c22, c23, xi_x, xi_y, spin],
                )
            } else {
                let [mx, my, c] = ellipse[i];
                g.call_site(creep_fn, vec![normal[i], mx, my, c, xi_x, xi_y, spin])
            };
            let semi_a = g.call_output(call, 3);
            let semi_b = g.call_output(call, 4);
            let (fx, fy, mz) = if self.creep_forces {
                (
                    g.call_output(call, 0),
                    g.call_output(call, 1),
                    g.call_output(call, 2),
                )
            } else {
                (zero, zero, zero)
            };
            // force of the rail on the wheel in the track frame: Fx x̂ + Fy t + N n
            let fy_t = {
                let a = g.mul(fy, cg[i]);
                let b = g.mul(normal[i], sg[i]);
                let b = g.scale(si, b);
                g.sub(a, b)
            };
            let fz_t = {
                let a = g.mul(fy, sg[i]);
                let a = g.scale(si, a);
                let b = g.mul(normal[i], cg[i]);
                g.add(a, b)
            };
            // spin moment about the normal n = (0, −s sin γ, cos γ)
            let my = {
                let a = g.mul(mz, sg[i]);
                g.scale(-si, a)
            };
            let mzz = g.mul(mz, cg[i]);
            // contact point from the wheelset centre: (0, l, −(r − φ_r l))
            let arm_z = {
                let pl = g.mul(phi_r, l[i]);
                let a = g.sub(r[i], pl);
                g.neg(a)
            };
            forces.push(([fx, fy_t, fz_t], [zero, l[i], arm_z], [zero, my, mzz]));
            y_lat[i] = fy_t;
            // Y: lateral force of the wheel on the rail, positive outward (away from the track
            // centre); Q: vertical force of the wheel on the rail
            let y_force = {
                let a = g.neg(fy_t);
                g.scale(si, a)
            };
            let q_force = fz_t;
            let yq = {
                let small = g_small(g);
                let safe = g.binary(BinOp::Max, q_force, small);
                g.div(y_force, safe)
            };
            let name = side[i];
            for (ch, unit, node) in [
                ("N", "N", normal[i]),
                ("Fx", "N", fx),
                ("Fy", "N", fy),
                ("Mz", "N m", mz),
                ("xi_x", "-", xi_x),
                ("xi_y", "-", xi_y),
                ("spin", "1/m", spin),
                ("Y", "N", y_force),
                ("Q", "N", q_force),
                ("YQ", "-", yq),
                ("radius", "m", r[i]),
                ("gamma", "rad", gamma[i]),
                ("contact_y", "m", yc[i]),
                ("a", "m", semi_a),
                ("b", "m", semi_b),
                ("approach", "m", approach[i]),
            ] {
                channels.push(ElementChannel::named(format!("{name}.{ch}"), unit, node));
            }
            if let Some(lim) = self.yq_limit {
                let over = g.constant(lim);
                let value = g.sub(yq, over);
                events.push(ElementEvent {
                    name: format!("derailment quotient Y/Q of the {name} wheel above {lim:.3}"),
                    value,
                });
            }
        }
        let sum = g.add(y_lat[0], y_lat[1]);
        let sum_y = g.neg(sum);
        channels.push(ElementChannel::named("sum_Y", "N", sum_y));
        channels.push(ElementChannel::named("y_rel", "m", y_r));
        channels.push(ElementChannel::named("roll_rel", "rad", phi_r));
        if self.stop_on_lift_off {
            for (what, value) in lift {
                events.push(ElementEvent {
                    name: format!("lift-off of the {what}"),
                    value,
                });
            }
        }
        // leaving the table's range (the wheel climbs beyond what the table describes)
        let (lo, hi) = c.y_range;
        let above = {
            let h = g.constant(hi);
            g.sub(y_r, h)
        };
        let below = {
            let l0 = g.constant(lo);
            g.sub(l0, y_r)
        };
        let out_of_range = g.binary(BinOp::Max, above, below);
        events.push(ElementEvent {
            name: format!(
                "lateral displacement outside the contact table [{:.1}, {:.1}] mm",
                lo * 1e3,
                hi * 1e3
            ),
            value: out_of_range,
        });

        // power delivered to the wheelset by the contact: F·(u̇ + ω×arm) + M·ω
        let mut power_terms = Vec::new();
        let w = [m.vel[3], m.vel[4], m.vel[5]];
        let u = [m.vel[0], m.vel[1], m.vel[2]];
        for (f, arm, mm) in &forces {
            // ω × arm
            let wxa = [
                {
                    let a = g.mul(w[1], arm[2]);
                    let b = g.mul(w[2], arm[1]);
                    g.sub(a, b)
                },
                {
                    let a = g.mul(w[2], arm[0]);
                    let b = g.mul(w[0], arm[2]);
                    g.sub(a, b)
                },
                {
                    let a = g.mul(w[0], arm[1]);
                    let b = g.mul(w[1], arm[0]);
                    g.sub(a, b)
                },
            ];
            for j in 0..3 {
                let vel = g.add(u[j], wxa[j]);
                power_terms.push(g.mul(f[j], vel));
                power_terms.push(g.mul(mm[j], w[j]));
            }
        }
        let delivered = g.sum(&power_terms);
        let absorbed_power = g.neg(delivered);

        for (f, arm, mm) in forces {
            asm.apply_force_at(BodyRef::Body(ws), arm, f);
            asm.apply_torque(BodyRef::Body(ws), mm);
        }
        let potential = asm.g.zero();
        // the wheelset rests on its contact geometry: roll φ_t + φ_tab(y_r), and for elastic
        // contact the height z_v + z_tab(y_r)
        let mut guesses = vec![(ws, Coord::Roll.index(), asm.g.add(track.roll, roll_tab))];
        if matches!(self.normal, NormalContact::Elastic) {
            // Not at the touching height itself: Hertz's N = K δ^{3/2} has zero stiffness at
            // δ = 0, which leaves Newton without a direction. Start from the approach that
            // carries the wheelset's vertical load Q = −F_z(other forces) on both wheels,
            // δ = (Q / (K_L + K_R))^{2/3}.
            let g = &mut *asm.g;
            let q = g.neg(fz_other);
            let zero = g.zero();
            let q = g.binary(BinOp::Max, q, zero);
            let ksum = g.add(k[0], k[1]);
            let ratio = g.div(q, ksum);
            let p = g.constant(2.0 / 3.0);
            let delta = g.binary(BinOp::Pow, ratio, p);
            let touch = g.add(track.level, z_tab);
            let z = g.sub(touch, delta);
            guesses.push((ws, Coord::Z.index(), z));
        }
        Ok(Emitted {
            potential,
            absorbed_power,
            channels,
            events,
            guesses,
        })
    }
}

/// A small positive load [N] below which Y/Q is not meaningful (its denominator is clamped).
fn g_small(g: &mut crate::expr::Graph) -> NodeId {
    g.constant(1.0)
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

    #[test]
    fn column_tables_interpolate_monotonically_with_exact_derivatives() {
        let v = vec![0.0, 1.0, 4.0, 5.0, 5.0, 5.0, 30.0];
        let t = ColumnTable::new("c", -1.0, 0.5, v.clone());
        // through the nodes
        for (k, &x) in v.iter().enumerate() {
            let y = -1.0 + 0.5 * k as f64;
            assert!((t.eval(y, TableKind::Value) - x).abs() < 1e-12);
        }
        // no overshoot: between nodes the values stay within the neighbours
        for i in 0..600 {
            let y = -1.0 + 3.0 * f64::from(i) / 600.0;
            let k = (((y + 1.0) / 0.5).floor() as usize).min(5);
            let val = t.eval(y, TableKind::Value);
            let (lo, hi) = (v[k].min(v[k + 1]), v[k].max(v[k + 1]));
            assert!(
                val >= lo - 1e-12 && val <= hi + 1e-12,
                "{y}: {val} outside [{lo}, {hi}]"
            );
            // derivatives against central differences (inside a segment: the second
            // derivative jumps at the nodes)
            let h = 1e-6;
            let off_node = ((y + 1.0) / 0.5 - ((y + 1.0) / 0.5).round()).abs() > 1e-4;
            if off_node {
                let fd =
                    (t.eval(y + h, TableKind::Value) - t.eval(y - h, TableKind::Value)) / (2.0 * h);
                assert!(
                    (fd - t.eval(y, TableKind::D1)).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{y}"
                );
            }
        }
        // C1 at a node, linear beyond the ends
        let d_left = t.eval(-0.5 - 1e-9, TableKind::D1);
        let d_right = t.eval(-0.5 + 1e-9, TableKind::D1);
        assert!((d_left - d_right).abs() < 1e-6);
        let s_end = t.eval(2.0, TableKind::D1);
        assert!((t.eval(2.5, TableKind::Value) - (30.0 + 0.5 * s_end)).abs() < 1e-9);
    }
}
