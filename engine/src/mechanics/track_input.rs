//! The track as graph inputs: rail positions under a point that runs along the track.
//!
//! A point at nominal longitudinal position `x` in the track frame is at distance
//! `s = s0 + V t + x` along the track (the leading wheelset, with the largest `x`, meets a
//! feature first). The rail irregularities of [`crate::track::rails`] become table nodes of
//! `s`, so their time derivatives (`d/dt = V d/ds`) and the Jacobian stay exact. A model
//! without a track runs on a perfect track: every input is zero.
//!
//! Combinations (common practice, `docs/sources.md` \[Track synthesis\]; y left, z up):
//! alignment `y_a = (y_L + y_R)/2`, level `z_v = (z_L + z_R)/2`, cross level as a roll angle
//! `φ_t = (z_L − z_R)/(2 b0)` with b0 the half contact-point base, gauge deviation
//! `Δg = y_L − y_R`.

use std::cell::Cell;
use std::sync::{Arc, OnceLock};

use crate::expr::{Graph, NodeId, TableFn, TableId, TableKind};
use crate::track::rails::{RailIrregularities, RunIn};

/// Which rail coordinate a table evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RailCoord {
    YLeft,
    ZLeft,
    YRight,
    ZRight,
}

impl RailCoord {
    /// (right rail, vertical) as [`RailIrregularities::eval_one`] takes them.
    fn side_and_direction(self) -> (bool, bool) {
        match self {
            RailCoord::YLeft => (false, false),
            RailCoord::ZLeft => (false, true),
            RailCoord::YRight => (true, false),
            RailCoord::ZRight => (true, true),
        }
    }
}

/// The run-in of a track, known once every point that reads the track is placed (it starts
/// at the leading one): set by [`TrackNodes::finish`] before the model is evaluated.
type RunInCell = Arc<OnceLock<Option<RunIn>>>;

/// One rail coordinate as a function of the distance s.
#[derive(Debug)]
struct RailTable {
    rails: Arc<RailIrregularities>,
    which: RailCoord,
    name: &'static str,
    run_in: RunInCell,
}

impl RailTable {
    #[inline]
    fn sample(&self, s: f64) -> crate::interp::Sample {
        let (right, vertical) = self.which.side_and_direction();
        let p = self.rails.eval_one(s, right, vertical);
        match self.run_in.get() {
            Some(Some(r)) => r.apply(s, p),
            _ => p,
        }
    }
}

impl TableFn for RailTable {
    fn name(&self) -> &str {
        self.name
    }
    fn eval(&self, s: f64, kind: TableKind) -> f64 {
        pick(self.sample(s), kind)
    }
    fn eval_kinds(&self, s: f64, kinds: &[TableKind], out: &mut [f64]) {
        // one spline evaluation gives the position and both derivatives
        let p = self.sample(s);
        for (o, k) in out.iter_mut().zip(kinds) {
            *o = pick(p, *k);
        }
    }
}

/// A rail table with its irregularity multiplied by a factor: the track of a continuation
/// from the ideal track ([`crate::model::Model::on_scaled_track`]).
#[derive(Debug)]
struct ScaledRail {
    inner: Arc<dyn TableFn>,
    factor: f64,
}

impl TableFn for ScaledRail {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn eval(&self, s: f64, kind: TableKind) -> f64 {
        self.factor * self.inner.eval(s, kind)
    }
    fn eval_kinds(&self, s: f64, kinds: &[TableKind], out: &mut [f64]) {
        self.inner.eval_kinds(s, kinds, out);
        for o in out {
            *o *= self.factor;
        }
    }
}

/// Rail table `inner` with its values and derivatives times `factor`.
pub fn scaled_rail(inner: &Arc<dyn TableFn>, factor: f64) -> Arc<dyn TableFn> {
    Arc::new(ScaledRail {
        inner: Arc::clone(inner),
        factor,
    })
}

fn pick(p: crate::interp::Sample, kind: TableKind) -> f64 {
    match kind {
        TableKind::Value => p.value,
        TableKind::D1 => p.d1,
        TableKind::D2 => p.d2,
        // Third derivatives are never needed: accelerations of prescribed inputs are
        // second derivatives in time and do not depend on the state.
        TableKind::D3 | TableKind::Integral => f64::NAN,
    }
}

/// A rail of the ideal track: every quantity zero (as a perfect track's inputs are), and the
/// quantities [`pick`] leaves undefined undefined.
#[derive(Debug)]
struct IdealRail {
    name: String,
}

impl TableFn for IdealRail {
    fn name(&self) -> &str {
        &self.name
    }
    fn eval(&self, _s: f64, kind: TableKind) -> f64 {
        match kind {
            TableKind::Value | TableKind::D1 | TableKind::D2 => 0.0,
            TableKind::D3 | TableKind::Integral => f64::NAN,
        }
    }
}

/// The table that replaces rail table `name` for the ideal track
/// ([`crate::model::Model::on_ideal_track`]).
pub fn ideal_rail(name: &str) -> Arc<dyn TableFn> {
    Arc::new(IdealRail {
        name: name.to_string(),
    })
}

/// The track's contribution to a model's graph.
#[derive(Debug, Clone)]
pub struct TrackNodes {
    tables: Option<[TableId; 4]>,
    /// Length of the run-in [m] (0: none) and the cell its start goes into.
    run_in_length: f64,
    run_in: RunInCell,
    /// The smallest and largest x of the points placed on the track so far [m].
    reach: Cell<Option<(f64, f64)>>,
    /// Distance of the track-frame origin at t = 0 [m].
    pub start: f64,
    /// Running speed [m/s].
    pub speed: f64,
    /// Half the contact-point base for the cross-level angle [m].
    pub half_base: f64,
}

/// Track inputs under one point: values as nodes of time.
#[derive(Debug, Clone, Copy)]
pub struct TrackAt {
    /// Rail lateral and vertical positions `[left, right]` [m].
    pub y: [NodeId; 2],
    pub z: [NodeId; 2],
    /// Alignment, level [m] and cross-level roll angle [rad].
    pub alignment: NodeId,
    pub level: NodeId,
    pub roll: NodeId,
    /// Direction of the alignment dy_a/ds [rad] (yaw of the track centre line).
    pub yaw: NodeId,
}

impl TrackNodes {
    /// A perfect track.
    pub fn perfect(speed: f64) -> Self {
        Self {
            tables: None,
            run_in_length: 0.0,
            run_in: Arc::new(OnceLock::new()),
            reach: Cell::new(None),
            start: 0.0,
            speed,
            half_base: 0.75,
        }
    }

    /// Register the rails of a track in `g`, with a run-in of `run_in_length` [m] ahead of
    /// the leading point (0: none).
    pub fn new(
        g: &mut Graph,
        rails: &Arc<RailIrregularities>,
        start: f64,
        speed: f64,
        half_base: f64,
        run_in_length: f64,
    ) -> Self {
        let run_in: RunInCell = Arc::new(OnceLock::new());
        let mut reg = |which, name| {
            g.add_table(Arc::new(RailTable {
                rails: Arc::clone(rails),
                which,
                name,
                run_in: Arc::clone(&run_in),
            }))
        };
        let tables = [
            reg(RailCoord::YLeft, "rail_y_left"),
            reg(RailCoord::ZLeft, "rail_z_left"),
            reg(RailCoord::YRight, "rail_y_right"),
            reg(RailCoord::ZRight, "rail_z_right"),
        ];
        Self {
            tables: Some(tables),
            run_in_length,
            run_in,
            reach: Cell::new(None),
            start,
            speed,
            half_base,
        }
    }

    /// Fix the run-in once every point that reads the track is placed: it starts at the
    /// leading point's distance at t = 0, so that all of them start on the ideal track.
    /// Returns the time [s] until the last point has passed it (`None`: no run-in).
    pub fn finish(&self) -> Option<f64> {
        let (lo, hi) = self.reach.get()?;
        if self.tables.is_none() || self.run_in_length <= 0.0 {
            let _ = self.run_in.set(None);
            return None;
        }
        let r = RunIn {
            begin: self.start + hi,
            length: self.run_in_length,
        };
        let _ = self.run_in.set(Some(r));
        Some((hi - lo + self.run_in_length) / self.speed)
    }

    pub fn is_perfect(&self) -> bool {
        self.tables.is_none()
    }

    /// The rail tables registered in the graph (none for a perfect track).
    pub fn tables(&self) -> &[TableId] {
        self.tables.as_ref().map_or(&[], |t| t.as_slice())
    }

    /// The track under a point at nominal longitudinal position `x` [m].
    pub fn at(&self, g: &mut Graph, x: f64) -> TrackAt {
        self.reach.set(Some(match self.reach.get() {
            None => (x, x),
            Some((lo, hi)) => (lo.min(x), hi.max(x)),
        }));
        let zero = g.zero();
        let Some(t) = self.tables else {
            return TrackAt {
                y: [zero; 2],
                z: [zero; 2],
                alignment: zero,
                level: zero,
                roll: zero,
                yaw: zero,
            };
        };
        let time = g.time();
        let vt = g.scale(self.speed, time);
        let s0 = g.constant(self.start + x);
        let s = g.add(s0, vt);
        let y = [
            g.table_eval(t[0], TableKind::Value, s),
            g.table_eval(t[2], TableKind::Value, s),
        ];
        let z = [
            g.table_eval(t[1], TableKind::Value, s),
            g.table_eval(t[3], TableKind::Value, s),
        ];
        let ys = g.add(y[0], y[1]);
        let alignment = g.scale(0.5, ys);
        let zs = g.add(z[0], z[1]);
        let level = g.scale(0.5, zs);
        let dz = g.sub(z[0], z[1]);
        let roll = g.scale(0.5 / self.half_base, dz);
        let dyl = g.table_eval(t[0], TableKind::D1, s);
        let dyr = g.table_eval(t[2], TableKind::D1, s);
        let dys = g.add(dyl, dyr);
        let yaw = g.scale(0.5, dys);
        TrackAt {
            y,
            z,
            alignment,
            level,
            roll,
            yaw,
        }
    }
}
