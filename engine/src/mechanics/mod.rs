//! Rigid bodies in the track-following frame and the assembly of generalised forces.
//!
//! Kinematics are first-order in the rotations (see `NOTATION.md`): a point at body
//! coordinates `r` (from the centre of gravity) is displaced from its nominal position by
//! `u + θ × r`, where `u` = (x, y, z) and `θ` = (roll, pitch, yaw) are the body's coordinates.
//! Because this map is linear in the coordinates, a force `f` at `r` does virtual work
//! through `f` on `u` and `r × f` on `θ`, and springs derived from a potential conserve energy
//! exactly. Force elements (in [`elements`]) use [`Assembly`] to read point motions and to
//! apply forces; they never see the state vector.

pub mod elements;
pub mod track_input;

use track_input::TrackNodes;

use crate::expr::graph::Node;
use crate::expr::{Graph, NodeId, UnOp};

/// Index of a body in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub u32);

impl BodyId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a free coordinate (degree of freedom).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DofId(pub u32);

impl DofId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a force element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(pub u32);

impl ElementId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of an output channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChannelId(pub u32);

/// A body, or the track frame ("ground").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyRef {
    Ground,
    Body(BodyId),
}

/// How a body's rotation moves its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kinematics {
    /// The rotation matrix R = Rz(ψ) Ry(θ) Rx(φ) of the body's angles (NOTATION.md): a point
    /// at body coordinates r moves by u + (R − I) r, its velocity is u̇ + ω × R r with ω the
    /// angular velocity of the angle rates, and a force f there acts on the angles by virtual
    /// work, Gᵀ (R r × f), G the map from angle rates to ω. Preloaded springs away from a
    /// body's centre of gravity then give their geometric stiffness (the m g h of a car body
    /// on its springs).
    #[default]
    Exact,
    /// First-order rotations: u + θ × r, moments r × f about fixed arms. The linearisation
    /// of [`Kinematics::Exact`] without the second-order (geometric) terms; for comparison.
    Linear,
}

/// A body's rotation matrix R (track frame from body frame) and the entries of the map G
/// from its angle rates (φ̇, θ̇, ψ̇) to its angular velocity in the track frame, as graph
/// nodes: G's columns are (cψ cθ, sψ cθ, −sθ), (−sψ, cψ, 0) and (0, 0, 1).
#[derive(Debug, Clone, Copy)]
struct Orientation {
    r: [[NodeId; 3]; 3],
    /// cψ cθ, sψ cθ, sθ, cψ, sψ.
    cpct: NodeId,
    spct: NodeId,
    st: NodeId,
    cp: NodeId,
    sp: NodeId,
}

/// The motion of one body's six coordinates as graph nodes.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    /// Coordinate values (x, y, z, roll, pitch, yaw) relative to the nominal position.
    pub pos: [NodeId; 6],
    pub vel: [NodeId; 6],
}

/// An internal first-order state of an element (e.g. the damper of a series spring–damper).
#[derive(Debug, Clone)]
pub struct InternalState {
    pub name: String,
    pub element: ElementId,
    pub rate: Option<NodeId>,
    /// Held at its start value (zero) by the static equilibrium search: a state that rest
    /// leaves undetermined (the force of a stuck friction element).
    pub held_at_rest: bool,
}

/// Collects the generalised forces emitted by force elements.
#[derive(Debug)]
pub struct Assembly<'a> {
    pub g: &'a mut Graph,
    motion: &'a [BodyMotion],
    /// The motion as the suspension sees it: a spinning body (a wheelset) turns inside its
    /// bearings, so its pitch (the spin perturbation) moves no attachment point.
    suspended: Vec<BodyMotion>,
    /// Per body: it spins, and the suspension takes no moment about its axle.
    bearing: Vec<bool>,
    kinematics: Kinematics,
    /// Per body, built when a point of it is first used ([`Kinematics::Exact`]).
    orientation: Vec<Option<Orientation>>,
    /// Per body, moments about its centre of gravity in the track frame
    /// ([`Kinematics::Exact`]): summed, then mapped onto the angles once, Gᵀ Σ m.
    moments: Vec<[Vec<NodeId>; 3]>,
    /// Generalised force terms per body and coordinate.
    forces: Vec<[Vec<NodeId>; 6]>,
    internal: Vec<InternalState>,
    first_internal_var: usize,
    current: ElementId,
    track: TrackNodes,
}

/// `a × b` for graph vectors.
fn cross_nodes(g: &mut Graph, a: [NodeId; 3], b: [NodeId; 3]) -> [NodeId; 3] {
    let mut c = |i: usize, j: usize| {
        let x = g.mul(a[i], b[j]);
        let y = g.mul(a[j], b[i]);
        g.sub(x, y)
    };
    [c(1, 2), c(2, 0), c(0, 1)]
}

/// `θ × r` for graph `θ` and constant `r`.
fn cross_node_const(g: &mut Graph, a: [NodeId; 3], r: [f64; 3]) -> [NodeId; 3] {
    // (a_y r_z − a_z r_y, a_z r_x − a_x r_z, a_x r_y − a_y r_x)
    [
        g.linear_combination(&[(r[2], a[1]), (-r[1], a[2])]),
        g.linear_combination(&[(r[0], a[2]), (-r[2], a[0])]),
        g.linear_combination(&[(r[1], a[0]), (-r[0], a[1])]),
    ]
}

impl<'a> Assembly<'a> {
    /// An assembly over bodies with the given motions; internal states are numbered from
    /// state index `first_internal_var`. `spinning[b]`: body `b` spins about its lateral
    /// axis in bearings (a wheelset), so that its pitch coordinate is the spin perturbation:
    /// the wheel–rail contact sees it ([`Self::coordinates`]), the suspension does not
    /// (points, rotations and moments of [`Self::displacement`] … [`Self::apply_torque`]).
    pub fn new(
        g: &'a mut Graph,
        motion: &'a [BodyMotion],
        spinning: &[bool],
        kinematics: Kinematics,
        first_internal_var: usize,
        track: TrackNodes,
    ) -> Self {
        let zero = g.zero();
        let bearing: Vec<bool> = (0..motion.len())
            .map(|b| spinning.get(b).copied().unwrap_or(false))
            .collect();
        let suspended = motion
            .iter()
            .zip(&bearing)
            .map(|(m, &spins)| {
                let mut m = *m;
                if spins {
                    m.pos[4] = zero;
                    m.vel[4] = zero;
                }
                m
            })
            .collect();
        Self {
            g,
            motion,
            suspended,
            bearing,
            kinematics,
            orientation: vec![None; motion.len()],
            moments: (0..motion.len()).map(|_| Default::default()).collect(),
            forces: (0..motion.len()).map(|_| Default::default()).collect(),
            internal: Vec::new(),
            first_internal_var,
            current: ElementId(0),
            track,
        }
    }

    /// The coordinates of a body (values and velocities as nodes).
    pub fn coordinates(&self, b: BodyId) -> BodyMotion {
        self.motion[b.index()]
    }

    /// The track inputs of the model (a perfect track if it has none).
    pub fn track(&self) -> &TrackNodes {
        &self.track
    }

    /// The sum of the generalised forces applied so far to one coordinate of a body.
    pub fn force_sum(&mut self, b: BodyId, coord: usize) -> NodeId {
        let terms = self.forces[b.index()][coord].clone();
        self.g.sum(&terms)
    }

    /// Apply force `f` at a point whose body coordinates are themselves nodes (a contact
    /// point that moves over the wheel).
    pub fn apply_force_at(&mut self, b: BodyRef, r: [NodeId; 3], f: [NodeId; 3]) {
        let BodyRef::Body(id) = b else { return };
        let cross = |g: &mut Graph, a: NodeId, b: NodeId, c: NodeId, d: NodeId| {
            let x = g.mul(a, b);
            let y = g.mul(c, d);
            g.sub(x, y)
        };
        let m = [
            cross(self.g, r[1], f[2], r[2], f[1]),
            cross(self.g, r[2], f[0], r[0], f[2]),
            cross(self.g, r[0], f[1], r[1], f[0]),
        ];
        let q = &mut self.forces[id.index()];
        for k in 0..3 {
            q[k].push(f[k]);
            q[k + 3].push(m[k]);
        }
    }

    /// Set the element whose contributions follow (for naming internal states).
    pub fn begin_element(&mut self, id: ElementId) {
        self.current = id;
    }

    fn zero3(&mut self) -> [NodeId; 3] {
        let z = self.g.zero();
        [z, z, z]
    }

    /// Displacement from its nominal position of the point at body coordinates `r`.
    pub fn displacement(&mut self, b: BodyRef, r: [f64; 3]) -> [NodeId; 3] {
        match b {
            BodyRef::Ground => self.zero3(),
            BodyRef::Body(id) => {
                let m = self.suspended[id.index()];
                let rot = if self.kinematics == Kinematics::Exact {
                    // (R − I) r
                    let rho = self.rotated(id, r);
                    std::array::from_fn(|k| {
                        let c = self.g.constant(-r[k]);
                        self.g.add(rho[k], c)
                    })
                } else {
                    cross_node_const(self.g, [m.pos[3], m.pos[4], m.pos[5]], r)
                };
                [
                    self.g.add(m.pos[0], rot[0]),
                    self.g.add(m.pos[1], rot[1]),
                    self.g.add(m.pos[2], rot[2]),
                ]
            }
        }
    }

    /// Displacement of the point `to` relative to the point `from` (each a body and body
    /// coordinates), from their nominal relative position: `displacement(to) −
    /// displacement(from)`. With [`Kinematics::Exact`] it is formed as
    /// `(u_t + R_t r_t) − (u_f + R_f r_f) − (r_t − r_f)`, the two nominal offsets in one
    /// constant (one sum fewer per component than subtracting each from its point).
    pub fn relative_displacement(
        &mut self,
        from: (BodyRef, [f64; 3]),
        to: (BodyRef, [f64; 3]),
    ) -> [NodeId; 3] {
        if self.kinematics == Kinematics::Linear {
            let dt = self.displacement(to.0, to.1);
            let df = self.displacement(from.0, from.1);
            return std::array::from_fn(|k| self.g.sub(dt[k], df[k]));
        }
        // a point's position u + R r and its nominal position r (0 and 0 for the ground,
        // which does not move: the graph folds the zeros away)
        let mut position = |b: BodyRef, r: [f64; 3]| -> ([NodeId; 3], [f64; 3]) {
            let BodyRef::Body(id) = b else {
                return (self.zero3(), [0.0; 3]);
            };
            let u = self.suspended[id.index()].pos;
            let rho = self.rotated(id, r);
            (std::array::from_fn(|k| self.g.add(u[k], rho[k])), r)
        };
        let ((pt, rt), (pf, rf)) = (position(to.0, to.1), position(from.0, from.1));
        std::array::from_fn(|k| {
            let moved = self.g.sub(pt[k], pf[k]);
            let nominal = self.g.constant(rf[k] - rt[k]);
            self.g.add(moved, nominal)
        })
    }

    /// Velocity of the point at body coordinates `r` (relative to the track frame).
    pub fn velocity(&mut self, b: BodyRef, r: [f64; 3]) -> [NodeId; 3] {
        match b {
            BodyRef::Ground => self.zero3(),
            BodyRef::Body(id) => {
                let m = self.suspended[id.index()];
                let rot = if self.kinematics == Kinematics::Exact {
                    // ω × R r
                    let rho = self.rotated(id, r);
                    let w = self.omega(id);
                    cross_nodes(self.g, w, rho)
                } else {
                    cross_node_const(self.g, [m.vel[3], m.vel[4], m.vel[5]], r)
                };
                [
                    self.g.add(m.vel[0], rot[0]),
                    self.g.add(m.vel[1], rot[1]),
                    self.g.add(m.vel[2], rot[2]),
                ]
            }
        }
    }

    /// Rotation (roll, pitch, yaw) of a body.
    pub fn rotation(&mut self, b: BodyRef) -> [NodeId; 3] {
        match b {
            BodyRef::Ground => self.zero3(),
            BodyRef::Body(id) => {
                let m = self.suspended[id.index()];
                [m.pos[3], m.pos[4], m.pos[5]]
            }
        }
    }

    /// Angular velocity of a body.
    pub fn angular_velocity(&mut self, b: BodyRef) -> [NodeId; 3] {
        match b {
            BodyRef::Ground => self.zero3(),
            BodyRef::Body(id) => {
                let m = self.suspended[id.index()];
                [m.vel[3], m.vel[4], m.vel[5]]
            }
        }
    }

    /// The body's rotation matrix and angle-rate map (as the suspension sees the body).
    fn orientation_of(&mut self, id: BodyId) -> Orientation {
        if let Some(o) = self.orientation[id.index()] {
            return o;
        }
        let m = self.suspended[id.index()];
        let g = &mut *self.g;
        let (sf, cf) = (g.unary(UnOp::Sin, m.pos[3]), g.unary(UnOp::Cos, m.pos[3]));
        let (st, ct) = (g.unary(UnOp::Sin, m.pos[4]), g.unary(UnOp::Cos, m.pos[4]));
        let (sp, cp) = (g.unary(UnOp::Sin, m.pos[5]), g.unary(UnOp::Cos, m.pos[5]));
        let mut mul = |a: NodeId, b: NodeId| g.mul(a, b);
        // R = Rz(ψ) Ry(θ) Rx(φ)
        let (cpct, spct) = (mul(cp, ct), mul(sp, ct));
        let (cpst, spst) = (mul(cp, st), mul(sp, st));
        let (ctsf, ctcf) = (mul(ct, sf), mul(ct, cf));
        let (cpst_sf, spcf) = (mul(cpst, sf), mul(sp, cf));
        let (cpst_cf, spsf) = (mul(cpst, cf), mul(sp, sf));
        let (spst_sf, cpcf) = (mul(spst, sf), mul(cp, cf));
        let (spst_cf, cpsf) = (mul(spst, cf), mul(cp, sf));
        let r = [
            [cpct, g.sub(cpst_sf, spcf), g.add(cpst_cf, spsf)],
            [spct, g.add(spst_sf, cpcf), g.sub(spst_cf, cpsf)],
            [g.neg(st), ctsf, ctcf],
        ];
        let o = Orientation {
            r,
            cpct,
            spct,
            st,
            cp,
            sp,
        };
        self.orientation[id.index()] = Some(o);
        o
    }

    /// R r for constant body coordinates r.
    fn rotated(&mut self, id: BodyId, r: [f64; 3]) -> [NodeId; 3] {
        let o = self.orientation_of(id);
        std::array::from_fn(|i| {
            // a negated entry (−sθ, and −sψ cφ, −cψ sφ at zero pitch) as a negated coefficient
            let terms: Vec<(f64, NodeId)> = (0..3)
                .map(|j| match *self.g.node(o.r[i][j]) {
                    Node::Unary(UnOp::Neg, x) => (-r[j], x),
                    _ => (r[j], o.r[i][j]),
                })
                .collect();
            self.g.linear_combination(&terms)
        })
    }

    /// The angular velocity in the track frame, ω = G (φ̇, θ̇, ψ̇) = φ̇ Rz Ry x̂ + θ̇ Rz ŷ + ψ̇ ẑ
    /// (G's negative entries as differences, not negations).
    fn omega(&mut self, id: BodyId) -> [NodeId; 3] {
        let o = self.orientation_of(id);
        let [dphi, dtheta, dpsi] = [3, 4, 5].map(|k| self.suspended[id.index()].vel[k]);
        let g = &mut *self.g;
        let mut mul = |a: NodeId, b: NodeId| g.mul(a, b);
        let (a, b) = (mul(o.cpct, dphi), mul(o.sp, dtheta));
        let (c, d) = (mul(o.spct, dphi), mul(o.cp, dtheta));
        let e = mul(o.st, dphi);
        [g.sub(a, b), g.add(c, d), g.sub(dpsi, e)]
    }

    /// A moment about the centre of gravity (track frame) as generalised forces on the
    /// angles: Gᵀ m.
    fn on_angles(&mut self, id: BodyId, m: [NodeId; 3]) -> [NodeId; 3] {
        let o = self.orientation_of(id);
        let g = &mut *self.g;
        let mut mul = |a: NodeId, b: NodeId| g.mul(a, b);
        let (a, b, c) = (mul(o.cpct, m[0]), mul(o.spct, m[1]), mul(o.st, m[2]));
        let (d, e) = (mul(o.cp, m[1]), mul(o.sp, m[0]));
        let ab = g.add(a, b);
        [g.sub(ab, c), g.sub(d, e), m[2]]
    }

    /// The gyroscopic moment of a body spinning at Ω about its own lateral axis with
    /// angular momentum h = I_yy Ω: −h ω × (R ŷ), applied to its angles (NOTATION.md). With
    /// [`Kinematics::Linear`], M_roll = h ψ̇ and M_yaw = −h φ̇.
    pub fn apply_gyroscopic(&mut self, id: BodyId, h: f64) {
        let v = self.suspended[id.index()].vel;
        let q = if self.kinematics == Kinematics::Exact && self.bearing[id.index()] {
            // In bearings the suspended pitch is zero, R = Rz(ψ) Rx(φ), ω = (cψ φ̇, sψ φ̇, ψ̇),
            // and Gᵀ(−h ω × R ŷ) reduces to (h cos φ ψ̇, h sin φ φ̇, −h cos φ φ̇), exactly
            // (the pitch component goes to the bearings)
            let phi = self.suspended[id.index()].pos[3];
            let cos = self.g.unary(UnOp::Cos, phi);
            let hc = self.g.scale(h, cos);
            let zero = self.g.zero();
            let roll = self.g.mul(hc, v[5]);
            let yaw = self.g.mul(hc, v[3]);
            [roll, zero, self.g.neg(yaw)]
        } else if self.kinematics == Kinematics::Exact {
            let o = self.orientation_of(id);
            let axle = [o.r[0][1], o.r[1][1], o.r[2][1]];
            let w = self.omega(id);
            let c = cross_nodes(self.g, w, axle);
            let m = [
                self.g.scale(-h, c[0]),
                self.g.scale(-h, c[1]),
                self.g.scale(-h, c[2]),
            ];
            self.on_angles(id, m)
        } else {
            let zero = self.g.zero();
            [self.g.scale(h, v[5]), zero, self.g.scale(-h, v[3])]
        };
        // the spin's own axis takes nothing (the moment is normal to it; its bearings)
        self.apply_torque(BodyRef::Body(id), q);
    }

    /// Apply force `f` (track-frame components) at body coordinates `r`.
    pub fn apply_force(&mut self, b: BodyRef, r: [f64; 3], f: [NodeId; 3]) {
        self.apply_signed_force(b, r, f, false);
    }

    /// Apply the reaction `−f` at body coordinates `r` (an element's force on its `to`
    /// body).
    pub fn apply_reaction(&mut self, b: BodyRef, r: [f64; 3], f: [NodeId; 3]) {
        self.apply_signed_force(b, r, f, true);
    }

    /// `f`, or `−f` if `negate`, at body coordinates `r`.
    fn apply_signed_force(&mut self, b: BodyRef, r: [f64; 3], f: [NodeId; 3], negate: bool) {
        let BodyRef::Body(id) = b else { return };
        let signed = |g: &mut Graph, x: NodeId| if negate { g.neg(x) } else { x };
        for (k, fk) in f.into_iter().enumerate() {
            let fk = signed(self.g, fk);
            self.forces[id.index()][k].push(fk);
        }
        if self.kinematics == Kinematics::Exact {
            // the moment R r × f about the centre of gravity; on the angles by virtual work,
            // Gᵀ of the body's summed moments ([`Self::finish`]). A reaction's moment is
            // that of f negated, which folds into its differences (−(a − b) = b − a): no
            // negation is evaluated
            let rho = self.rotated(id, r);
            let moment = cross_nodes(self.g, rho, f);
            for (k, mk) in moment.into_iter().enumerate() {
                let mk = signed(self.g, mk);
                self.moments[id.index()][k].push(mk);
            }
        } else {
            // moment r × f
            let f = f.map(|x| signed(self.g, x));
            let m = [
                self.g.linear_combination(&[(r[1], f[2]), (-r[2], f[1])]),
                self.g.linear_combination(&[(r[2], f[0]), (-r[0], f[2])]),
                self.g.linear_combination(&[(r[0], f[1]), (-r[1], f[0])]),
            ];
            self.apply_torque(b, m);
        }
    }

    /// Apply generalised torques `m` to the angles (track-frame moments with first-order
    /// rotations); a spinning body takes none about its axle (its bearings do).
    pub fn apply_torque(&mut self, b: BodyRef, m: [NodeId; 3]) {
        let BodyRef::Body(id) = b else { return };
        let bearing = self.bearing[id.index()];
        let q = &mut self.forces[id.index()];
        for k in 0..3 {
            if !(bearing && k == 1) {
                q[k + 3].push(m[k]);
            }
        }
    }

    /// Add a generalised force directly to one coordinate (gravity, gyroscopic terms).
    pub fn apply_generalized(&mut self, b: BodyId, coord: usize, f: NodeId) {
        self.forces[b.index()][coord].push(f);
    }

    /// Create an internal first-order state; returns its value node.
    pub fn add_internal_state(&mut self, name: impl Into<String>) -> (usize, NodeId) {
        self.internal_state(name.into(), false)
    }

    /// An internal state the static equilibrium holds at zero (see
    /// [`InternalState::held_at_rest`]).
    pub fn add_internal_state_held(&mut self, name: impl Into<String>) -> (usize, NodeId) {
        self.internal_state(name.into(), true)
    }

    fn internal_state(&mut self, name: String, held_at_rest: bool) -> (usize, NodeId) {
        let k = self.internal.len();
        self.internal.push(InternalState {
            name,
            element: self.current,
            rate: None,
            held_at_rest,
        });
        let node = self.g.var(self.first_internal_var + k);
        (k, node)
    }

    /// Set the time derivative of internal state `k`.
    pub fn set_internal_rate(&mut self, k: usize, rate: NodeId) {
        self.internal[k].rate = Some(rate);
    }

    /// Finish: the summed generalised force per body and coordinate, and the internal states.
    pub fn finish(mut self) -> (Vec<[NodeId; 6]>, Vec<InternalState>) {
        for b in 0..self.motion.len() {
            if self.moments[b].iter().all(Vec::is_empty) {
                continue;
            }
            let id = BodyId(u32::try_from(b).expect("body count fits u32"));
            let per = std::mem::take(&mut self.moments[b]);
            let m: [NodeId; 3] = std::array::from_fn(|k| self.g.sum(&per[k]));
            let q = self.on_angles(id, m);
            self.apply_torque(BodyRef::Body(id), q);
        }
        let g = self.g;
        let q = self
            .forces
            .iter()
            .map(|per| std::array::from_fn(|k| g.sum(&per[k])))
            .collect();
        (q, self.internal)
    }

    /// Number of internal states created so far.
    pub fn ninternal(&self) -> usize {
        self.internal.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body in bearings (its suspended pitch zero) takes the gyroscopic moment in closed
    /// form; the general map Gᵀ(−h ω × R ŷ) of a body without bearings, at zero pitch, gives
    /// the same roll and yaw moments (and the pitch moment h sin φ φ̇ that bearings take).
    #[test]
    fn gyroscopic_closed_form_in_bearings_matches_the_general_map() {
        let mut g = Graph::new();
        let zero = g.zero();
        let body = |g: &mut Graph| {
            let mut pos: [NodeId; 6] = std::array::from_fn(|k| g.var(k));
            let mut vel: [NodeId; 6] = std::array::from_fn(|k| g.var(6 + k));
            pos[4] = zero;
            vel[4] = zero;
            BodyMotion { pos, vel }
        };
        let motion = [body(&mut g), body(&mut g)];
        let h = 1234.5;
        let mut asm = Assembly::new(
            &mut g,
            &motion,
            &[true, false],
            Kinematics::Exact,
            12,
            TrackNodes::perfect(30.0),
        );
        asm.apply_gyroscopic(BodyId(0), h);
        asm.apply_gyroscopic(BodyId(1), h);
        let (q, _) = asm.finish();
        for y in [
            [
                0.0, 0.0, 0.0, 0.01, 0.0, -0.02, 0.0, 0.0, 0.0, 0.3, 0.0, -0.7,
            ],
            [0.0, 0.0, 0.0, -0.4, 0.0, 1.1, 0.0, 0.0, 0.0, -2.0, 0.0, 0.5],
        ] {
            let (phi, dphi, dpsi) = (y[3], y[9], y[11]);
            let at = |n: NodeId| g.eval(n, &y, 0.0);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * h;
            assert!(close(at(q[0][3]), h * phi.cos() * dpsi));
            assert!(close(at(q[0][5]), -h * phi.cos() * dphi));
            assert_eq!(at(q[0][4]), 0.0);
            assert!(close(at(q[1][3]), at(q[0][3])));
            assert!(close(at(q[1][5]), at(q[0][5])));
            assert!(close(at(q[1][4]), h * phi.sin() * dphi));
        }
    }
}
