//! A contact table in the columns the wheel–rail element evaluates: each quantity of
//! [`ContactTable`] as a C¹ function of the wheelset's lateral displacement relative to the
//! track ([`ColumnTable`]), grouped per wheel ([`TableColumns`]), with the precomputed
//! mechanics of a tabulated contact ([`TabulatedColumns`]) and one interleaved copy for the
//! hand-derived kernel ([`PackedColumns`]).

use std::sync::Arc;

use super::table::ContactTable;
use crate::expr::{TableFn, TableKind};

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

    pub(super) fn segment(&self, y: f64) -> (usize, f64) {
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
    pub(super) fn eval_in(&self, k: usize, t: f64, kind: TableKind) -> f64 {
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

/// Columns of a contact table shared by the wheel–rail elements that use it. All columns share
/// one grid (the wheelset contact locates the lateral displacement once for all of them).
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
    /// The geometry columns' cubics, segment by segment ([`TableColumns::packed_at`]).
    pub packed: Arc<PackedColumns>,
}

/// The geometry columns of a table in [`PACKED_ORDER`], as the polynomial coefficients of
/// each segment's cubic, `[c0, c1, c2, c3]` in the local t ∈ [0, 1], all columns of a segment
/// side by side: the wheelset contact reads one block of memory and evaluates each column by
/// Horner's rule instead of the Hermite basis.
#[derive(Debug, Clone, Default)]
pub struct PackedColumns {
    coef: Vec<[f64; 4]>,
    dy: f64,
}

/// How many columns [`PackedColumns`] holds: the roll and height of the wheelset, then per
/// wheel (left, right) the rolling radius, contact angle, contact position, and the rolling
/// and lateral relative curvatures.
pub const PACKED: usize = 12;

/// Index of wheel `i`'s first column in [`PackedColumns`]; its columns follow in the order
/// radius, gamma, y_contact, curvature_rolling, curvature_lateral.
pub const fn packed_wheel(i: usize) -> usize {
    2 + 5 * i
}

impl PackedColumns {
    fn new(cols: [&ColumnTable; PACKED]) -> Self {
        let n = cols[0].values.len();
        let dy = cols[0].dy;
        let mut coef = Vec::with_capacity(n.saturating_sub(1) * PACKED);
        for k in 0..n.saturating_sub(1) {
            for c in &cols {
                // the Hermite cubic in the monomial basis
                let (p0, p1) = (c.values[k], c.values[k + 1]);
                let (m0, m1) = (c.slopes[k] * dy, c.slopes[k + 1] * dy);
                coef.push([
                    p0,
                    m0,
                    3.0 * (p1 - p0) - 2.0 * m0 - m1,
                    2.0 * (p0 - p1) + m0 + m1,
                ]);
            }
        }
        Self { coef, dy }
    }
}

impl TableColumns {
    /// The flange clearance [m]: the smaller lateral displacement, to either side, at which
    /// the wheel on that side has its contact on the flange, taken as its contact angle
    /// reaching half the table's largest (the flange angle). `None` when neither wheel gets
    /// there within the table.
    pub fn flange_clearance(&self) -> Option<f64> {
        use crate::expr::TableFn as _;
        use crate::expr::graph::TableKind;
        const STEP: f64 = 1e-5;
        let side = |k: usize, sign: f64| -> Option<f64> {
            let limit = if sign > 0.0 {
                self.y_range.1
            } else {
                -self.y_range.0
            };
            let half = 0.5 * self.max_gamma[k];
            if !(half > 0.0) {
                return None;
            }
            let n = (limit / STEP).floor().max(0.0) as usize;
            (0..=n)
                .map(|i| i as f64 * STEP)
                .find(|y| self.gamma[k].eval(sign * y, TableKind::Value) >= half)
        };
        match (side(0, 1.0), side(1, -1.0)) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
    /// The mean rolling radius of the two contacts with the wheelset centred on the ideal
    /// track (y = 0) [m]: the radius at which it rolls without longitudinal creepage.
    pub fn centred_rolling_radius(&self) -> f64 {
        0.5 * (self.radius[0].eval(0.0, TableKind::Value)
            + self.radius[1].eval(0.0, TableKind::Value))
    }

    /// The columns [`PackedColumns`] holds, in its order.
    fn packed_order(&self) -> [&ColumnTable; PACKED] {
        let w = |i: usize| {
            [
                &*self.radius[i],
                &*self.gamma[i],
                &*self.y_contact[i],
                &*self.curvature_rolling[i],
                &*self.curvature_lateral[i],
            ]
        };
        let [l, r] = [w(0), w(1)];
        [
            &*self.roll,
            &*self.z,
            l[0],
            l[1],
            l[2],
            l[3],
            l[4],
            r[0],
            r[1],
            r[2],
            r[3],
            r[4],
        ]
    }

    pub(super) fn with_packed(mut self) -> Self {
        self.packed = Arc::new(PackedColumns::new(self.packed_order()));
        self
    }

    /// The packed columns' values and, with `SLOPES`, their slopes (else 0) at segment `k`,
    /// local `t` (as `ColumnTable::segment` locates them); beyond the table's ends, the columns' linear
    /// extrapolation.
    #[inline]
    pub fn packed_at<const SLOPES: bool>(&self, (k, t): (usize, f64)) -> [(f64, f64); PACKED] {
        let p = &self.packed;
        match p.coef.get(k * PACKED..(k + 1) * PACKED) {
            Some(seg) if (0.0..=1.0).contains(&t) => {
                let inv = 1.0 / p.dy;
                std::array::from_fn(|c| {
                    let [c0, c1, c2, c3] = seg[c];
                    let v = ((c3 * t + c2) * t + c1) * t + c0;
                    let d = if SLOPES {
                        ((3.0 * c3 * t + 2.0 * c2) * t + c1) * inv
                    } else {
                        0.0
                    };
                    (v, d)
                })
            }
            _ => self.packed_order().map(|c| {
                let v = c.eval_in(k, t, TableKind::Value);
                let d = if SLOPES {
                    c.eval_in(k, t, TableKind::D1)
                } else {
                    0.0
                };
                (v, d)
            }),
        }
    }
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
            packed: Arc::default(),
        }
        .with_packed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn packed_columns_equal_the_columns() {
        use crate::contact::geometry::{ContactGeometry, ContactSetup};
        use crate::contact::table::{ContactTable, LateralGrid};
        let g = ContactGeometry::new(&ContactSetup::s1002_on_54e1_1in20()).unwrap();
        let table =
            ContactTable::compute(&g, &LateralGrid::new(-0.008, 0.008, 0.0005).unwrap()).unwrap();
        let c = TableColumns::new(&table);
        let order = c.packed_order();
        // inside, on the nodes and beyond both ends
        for i in -130..=130 {
            let y = 1e-4 * f64::from(i) + 1.3e-6;
            let at = c.roll.segment(y);
            let (with, without) = (c.packed_at::<true>(at), c.packed_at::<false>(at));
            for (k, col) in order.iter().enumerate() {
                let (v, d) = (col.eval(y, TableKind::Value), col.eval(y, TableKind::D1));
                let scale = v.abs().max(d.abs() * 1e-3).max(1e-300);
                assert!(
                    (with[k].0 - v).abs() <= 1e-13 * scale,
                    "{} at {y}",
                    col.name
                );
                assert!(
                    (with[k].1 - d).abs() <= 1e-10 * scale / 1e-3,
                    "{} at {y}",
                    col.name
                );
                assert_eq!((without[k].0, without[k].1), (with[k].0, 0.0));
            }
        }
    }
}
