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

use crate::expr::{Graph, NodeId};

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
    /// Generalised force terms per body and coordinate.
    forces: Vec<[Vec<NodeId>; 6]>,
    internal: Vec<InternalState>,
    first_internal_var: usize,
    current: ElementId,
    track: TrackNodes,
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
                let rot = cross_node_const(self.g, [m.pos[3], m.pos[4], m.pos[5]], r);
                [
                    self.g.add(m.pos[0], rot[0]),
                    self.g.add(m.pos[1], rot[1]),
                    self.g.add(m.pos[2], rot[2]),
                ]
            }
        }
    }

    /// Velocity of the point at body coordinates `r` (relative to the track frame).
    pub fn velocity(&mut self, b: BodyRef, r: [f64; 3]) -> [NodeId; 3] {
        match b {
            BodyRef::Ground => self.zero3(),
            BodyRef::Body(id) => {
                let m = self.suspended[id.index()];
                let rot = cross_node_const(self.g, [m.vel[3], m.vel[4], m.vel[5]], r);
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

    /// Apply force `f` (track-frame components) at body coordinates `r`.
    pub fn apply_force(&mut self, b: BodyRef, r: [f64; 3], f: [NodeId; 3]) {
        let BodyRef::Body(id) = b else { return };
        // moment r × f
        let m = [
            self.g.linear_combination(&[(r[1], f[2]), (-r[2], f[1])]),
            self.g.linear_combination(&[(r[2], f[0]), (-r[0], f[2])]),
            self.g.linear_combination(&[(r[0], f[1]), (-r[1], f[0])]),
        ];
        let bearing = self.bearing[id.index()];
        let q = &mut self.forces[id.index()];
        for k in 0..3 {
            q[k].push(f[k]);
            // the moment about a spinning axle goes to the bearing, not to the spin
            if !(bearing && k == 1) {
                q[k + 3].push(m[k]);
            }
        }
    }

    /// Apply a moment `m` (track-frame components); a spinning body takes none about its
    /// axle (its bearings do).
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
        let k = self.internal.len();
        self.internal.push(InternalState {
            name: name.into(),
            element: self.current,
            rate: None,
        });
        let node = self.g.var(self.first_internal_var + k);
        (k, node)
    }

    /// Set the time derivative of internal state `k`.
    pub fn set_internal_rate(&mut self, k: usize, rate: NodeId) {
        self.internal[k].rate = Some(rate);
    }

    /// Finish: the summed generalised force per body and coordinate, and the internal states.
    pub fn finish(self) -> (Vec<[NodeId; 6]>, Vec<InternalState>) {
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
