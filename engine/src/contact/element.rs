//! The wheel–rail contact element: a wheelset on two rails.
//!
//! It wires contact geometry (a [`ContactTable`] over the wheelset's lateral displacement
//! relative to the track) and contact mechanics (Hertz and a creep-force law) into the
//! equations of motion. The graph holds the wheelset's motion relative to the track and the
//! vertical load; one external function of those,
//! [`WheelsetContactFn`](super::wheelset_contact::WheelsetContactFn), evaluates the contact of
//! both wheels natively and reports its exact partial derivatives, so that the Jacobian stays
//! exact.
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

use super::creep_force::ContactMechanics;
use super::hertz::Material;
use super::table::ContactTable;
use crate::diag::Error;
use crate::expr::{NodeId, TableFn, TableKind};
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
        use super::wheelset_contact::{
            WHEEL_QUANTITIES, WheelsetContactFn, input, output, wheel_output,
        };
        use crate::expr::BinOp;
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
        let diff_t = |g: &mut crate::expr::Graph, n| {
            g.diff_time(n).map_err(|e| Error::Numerical(e.to_string()))
        };

        // the wheelset relative to the track, and the load the rails carry
        let y_r = g.sub(m.pos[1], track.alignment);
        let z_r = g.sub(m.pos[2], track.level);
        let phi_r = g.sub(m.pos[3], track.roll);
        let dya = diff_t(g, track.alignment)?;
        let dza = diff_t(g, track.level)?;
        let dpa = diff_t(g, track.roll)?;
        let mut x = [g.zero(); input::COUNT];
        x[input::Y] = y_r;
        x[input::Z] = z_r;
        x[input::ROLL] = phi_r;
        x[input::YAW] = m.pos[5];
        x[input::Y_DOT] = g.sub(m.vel[1], dya);
        x[input::Z_DOT] = g.sub(m.vel[2], dza);
        x[input::ROLL_DOT] = g.sub(m.vel[3], dpa);
        x[input::X_DOT] = m.vel[0];
        x[input::PITCH_DOT] = m.vel[4];
        x[input::YAW_DOT] = m.vel[5];
        // Σ N_i cos γ_i = m a_z − F_z(other forces)
        let load = match self.normal {
            NormalContact::Elastic => None,
            NormalContact::Track { z_acc } => {
                let ma = g.scale(self.wheelset_mass, z_acc);
                let q = g.sub(ma, fz_other);
                x[input::LOAD] = q;
                Some(q)
            }
        };
        let contact = g.add_func(Arc::new(WheelsetContactFn {
            columns: self.columns.clone(),
            mechanics: Arc::clone(&self.mechanics),
            material: self.material,
            friction: self.friction,
            creep_scale: self.creep_scale,
            elastic: matches!(self.normal, NormalContact::Elastic),
            creep_forces: self.creep_forces,
            normal_damping: self.normal_damping,
            speed: self.speed,
            spin: self.spin,
            varying: x.map(|n| g.const_value(n).is_none()),
        }));
        let call = g.call_site(contact, x.to_vec());
        let out = |g: &mut crate::expr::Graph, k: usize| g.call_output(call, k);

        let side = ["left", "right"];
        let mut channels: Vec<ElementChannel> = Vec::new();
        let mut events: Vec<ElementEvent> = Vec::new();
        let mut lift: Vec<(String, NodeId)> = Vec::new();
        if let Some(q) = load {
            lift.push(("wheelset".to_string(), g.neg(q)));
        }
        for (i, name) in side.iter().enumerate() {
            for (k, (ch, unit)) in WHEEL_QUANTITIES.iter().enumerate() {
                let node = out(g, output::WHEEL + i * WHEEL_QUANTITIES.len() + k);
                channels.push(ElementChannel::named(format!("{name}.{ch}"), *unit, node));
            }
            if let Some(lim) = self.yq_limit {
                let yq = out(g, wheel_output(i, "YQ"));
                let over = g.constant(lim);
                let value = g.sub(yq, over);
                events.push(ElementEvent {
                    name: format!("derailment quotient Y/Q of the {name} wheel above {lim:.3}"),
                    value,
                });
            }
            // a wheel is off the rail when its approach (elastic) or its load (track) vanishes
            let off = match self.normal {
                NormalContact::Elastic => {
                    let a = out(g, wheel_output(i, "approach"));
                    g.neg(a)
                }
                NormalContact::Track { .. } => {
                    let n = out(g, wheel_output(i, "N"));
                    let one = g.one();
                    g.sub(one, n)
                }
            };
            lift.push((format!("{name} wheel"), off));
        }
        let sum_y = out(g, output::SUM_Y);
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
        let (lo, hi) = self.columns.y_range;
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

        // the generalised forces on the wheelset, and the power they deliver to it
        let generalised: Vec<NodeId> = (0..6).map(|k| out(g, output::GENERALISED + k)).collect();
        let power_terms: Vec<NodeId> = (0..6).map(|k| g.mul(generalised[k], m.vel[k])).collect();
        let delivered = g.sum(&power_terms);
        let absorbed_power = g.neg(delivered);
        for (k, f) in generalised.into_iter().enumerate() {
            asm.apply_generalized(ws, k, f);
        }

        let g = &mut *asm.g;
        let potential = g.zero();
        // the wheelset rests on its contact geometry: roll φ_t + φ_tab(y_r), and for elastic
        // contact the height z_v + z_tab(y_r)
        let roll_tab = g.call_output(call, output::ROLL_TABLE);
        let mut guesses = vec![(ws, Coord::Roll.index(), g.add(track.roll, roll_tab))];
        if matches!(self.normal, NormalContact::Elastic) {
            // Not at the touching height itself: Hertz's N = K δ^{3/2} has zero stiffness at
            // δ = 0, which leaves Newton without a direction. Start from the approach that
            // carries the wheelset's vertical load Q = −F_z(other forces) on both wheels,
            // δ = (Q / (K_L + K_R))^{2/3}.
            let q = g.neg(fz_other);
            let zero = g.zero();
            let q = g.binary(BinOp::Max, q, zero);
            let k = [0, 1].map(|i| g.call_output(call, output::HERTZ_CONSTANT + i));
            let ksum = g.add(k[0], k[1]);
            let ratio = g.div(q, ksum);
            let p = g.constant(2.0 / 3.0);
            let delta = g.binary(BinOp::Pow, ratio, p);
            let z_tab = g.call_output(call, output::Z_TABLE);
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
        use crate::contact::table::LateralGrid;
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
