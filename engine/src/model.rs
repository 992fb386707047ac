//! The compiled model (immutable, cross-indexed) and the per-run workspace.
//!
//! [`Model`] is what the compiler makes of a specification: bodies with typed ids, the DOF
//! table, force elements with their emitted nodes, and the equations of motion as graph nodes
//! compiled into tapes (right-hand side, Jacobian values in a fixed sparsity pattern, output
//! channels, energies). [`Data`] holds the buffers one run (or one thread) evaluates into;
//! nothing is allocated after it is created.

use std::path::PathBuf;
use std::sync::Arc;

use solvers::{Method, SparsityPattern};

use crate::expr::{Graph, NodeId, TableId, Tape, TapeBuffer};
use crate::mechanics::elements::{Emitted, ForceElement};
use crate::mechanics::{BodyId, DofId, InternalState};
use crate::spec::{Coord, StartKind};

/// How one coordinate of a body moves.
#[derive(Debug, Clone)]
pub enum CoordKind {
    Fixed,
    Free(DofId),
    /// Prescribed by an input; its value, velocity and acceleration as nodes of time.
    Prescribed {
        text: String,
        pos: NodeId,
        vel: NodeId,
        acc: NodeId,
    },
}

/// A rigid body.
#[derive(Debug, Clone)]
pub struct Body {
    pub id: BodyId,
    pub name: String,
    pub mass: f64,
    /// Inertia tensor about the centre of gravity, body axes [kg m²].
    pub inertia: [[f64; 3]; 3],
    /// Nominal position of the centre of gravity in the track frame [m].
    pub position: [f64; 3],
    /// Nominal spin about the lateral axis [rad/s].
    pub spin: f64,
    pub coords: [CoordKind; 6],
}

/// A degree of freedom: a free coordinate of a body.
#[derive(Debug, Clone)]
pub struct Dof {
    pub body: BodyId,
    pub coord: Coord,
    /// `<body>.<coordinate>`.
    pub name: String,
}

impl Dof {
    /// Unit of the coordinate.
    pub fn unit(&self) -> &'static str {
        if self.coord.is_rotation() { "rad" } else { "m" }
    }
}

/// A force element with what it emitted.
#[derive(Debug, Clone)]
pub struct ElementEntry {
    /// Shared, so that a model can be copied with other track inputs
    /// ([`Model::on_ideal_track`]).
    pub element: Arc<dyn ForceElement>,
    pub emitted: Emitted,
    /// Where the model file defines it (for warnings about it).
    pub loc: crate::diag::Location,
}

/// An output channel.
#[derive(Debug, Clone)]
pub struct Channel {
    pub name: String,
    pub unit: String,
    pub node: NodeId,
}

impl Channel {
    /// The CSV column header, `name [unit]`.
    pub fn header(&self) -> String {
        format!("{} [{}]", self.name, self.unit)
    }
}

/// Energy nodes for balance checks.
#[derive(Debug, Clone, Copy)]
pub struct Energy {
    pub kinetic: NodeId,
    /// Elements' potential energy plus gravity.
    pub potential: NodeId,
    /// Total power absorbed by the elements.
    pub absorbed_power: NodeId,
}

/// A condition that stops a run when its value becomes positive.
#[derive(Debug, Clone)]
pub struct ModelEvent {
    /// The element it belongs to.
    pub element: String,
    /// What happens ("lift-off of the left wheel").
    pub name: String,
    pub node: NodeId,
}

/// Simulation settings, resolved.
#[derive(Debug, Clone)]
pub struct Settings {
    pub duration: f64,
    pub output_rate: f64,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_step: Option<f64>,
    pub start: StartKind,
}

/// Most output rows a run may ask for: 10⁷ rows (a day at 100 Hz, or 100 s at 100 kHz). The
/// output times are allocated before the run and every row is written to `channels.csv`
/// (tens of bytes per channel), so a duration or rate typed in the wrong unit must be refused
/// before anything is allocated.
pub const MAX_OUTPUT_ROWS: f64 = 1e7;

/// Check that `duration` [s] at `output_rate` [Hz] stays within [`MAX_OUTPUT_ROWS`]; the
/// message names both values and the limit.
pub fn check_output_rows(duration: f64, output_rate: f64) -> Result<(), String> {
    let rows = duration * output_rate;
    if rows <= MAX_OUTPUT_ROWS {
        Ok(())
    } else {
        let (d, r) = (
            crate::diag::fmt_value(duration),
            crate::diag::fmt_value(output_rate),
        );
        Err(format!(
            "duration {d} s at output_rate {r} Hz asks for {} output rows; at most {MAX_OUTPUT_ROWS:.0e} are allowed (are the units s and Hz?)",
            crate::diag::fmt_value(rows)
        ))
    }
}

/// The compiled, immutable model.
#[derive(Debug, Clone)]
pub struct Model {
    pub name: String,
    pub path: PathBuf,
    pub description: Option<String>,
    pub gravity: f64,
    pub speed: f64,
    pub bodies: Vec<Body>,
    pub dofs: Vec<Dof>,
    pub internal: Vec<InternalState>,
    pub elements: Vec<ElementEntry>,
    pub graph: Graph,
    /// Right-hand side `y' = f(y, t)`, one node per state.
    pub rhs: Vec<NodeId>,
    pub rhs_tape: Tape,
    pub jac_pattern: SparsityPattern,
    /// Jacobian entries in pattern order.
    pub jac_nodes: Vec<NodeId>,
    pub jac_tape: Tape,
    pub channels: Vec<Channel>,
    pub channel_tape: Tape,
    pub energy: Energy,
    pub energy_tape: Tape,
    pub events: Vec<ModelEvent>,
    pub event_tape: Tape,
    /// Predicted values of some positions (state index, node), used to start the search for
    /// the static equilibrium.
    pub guesses: Vec<(usize, NodeId)>,
    pub guess_tape: Tape,
    pub settings: Settings,
    /// Initial offsets added to the start state: (state index, value).
    pub initial: Vec<(usize, f64)>,
    /// Post-processing after `engine run` (the model's `analysis:` section).
    pub analysis: Option<crate::analysis::AnalysisConfig>,
    /// The rail tables of the model's `track:` section (none on a perfect track).
    pub track_tables: Vec<TableId>,
    /// Values that are legal but implausible (printed by `check` and `run`, never fatal).
    pub warnings: Vec<crate::diag::Diagnostic>,
}

impl Model {
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// What a linearisation at rest makes of elements that behave differently in motion:
    /// dry friction (and hysteresis) is stuck at rest, a spring of its stick stiffness. One
    /// sentence for the linear analyses, or none.
    pub fn linearisation_notes(&self) -> Vec<String> {
        let stuck: Vec<(&str, f64, f64)> = self
            .elements
            .iter()
            .filter_map(|e| {
                e.element
                    .stuck_at_rest()
                    .map(|(k, slip)| (e.element.name(), k, slip))
            })
            .collect();
        if stuck.is_empty() {
            return Vec::new();
        }
        let range = |v: Vec<f64>, scale: f64| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min) * scale;
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max) * scale;
            if hi - lo <= 1e-9 * hi.abs() {
                format!("{lo:.3}")
            } else {
                format!("{lo:.3}-{hi:.3}")
            }
        };
        let names: Vec<&str> = stuck.iter().map(|s| s.0).collect();
        let (one, them) = if stuck.len() == 1 {
            (
                format!("element '{}' with dry friction is", names[0]),
                "its",
            )
        } else {
            (
                format!(
                    "{} elements with dry friction ({}) are",
                    stuck.len(),
                    names.join(", ")
                ),
                "their",
            )
        };
        vec![format!(
            "{one} linearised stuck, as springs of {them} stick \
             stiffness ({} MN/m): the linear results hold for motions across {} below {them} \
             slip displacements ({} mm); larger motions slide, which only a time simulation \
             shows",
            range(stuck.iter().map(|s| s.1).collect(), 1e-6),
            if stuck.len() == 1 { "it" } else { "them" },
            range(stuck.iter().map(|s| s.2).collect(), 1e3),
        )]
    }

    /// Whether the model runs on a track with irregularities (a `track:` section).
    pub fn has_track(&self) -> bool {
        !self.track_tables.is_empty()
    }

    /// This model on the ideal tangent track: a copy whose rail tables evaluate to zero, with
    /// the same graph, sparsity pattern and tapes otherwise. Linearising it gives the modes
    /// of the vehicle without compiling the model again (the rails enter only as tables of
    /// the distance run, which depend on time alone). `None` when the model has no track.
    pub fn on_ideal_track(&self) -> Option<Model> {
        self.with_rails(|old| crate::mechanics::track_input::ideal_rail(old.name()))
    }

    /// This model with its track irregularities times `factor` (the same graph and tapes):
    /// the steps of a continuation from the ideal track (`factor` 0) to the model's track
    /// (1). `None` when the model has no track.
    pub fn on_scaled_track(&self, factor: f64) -> Option<Model> {
        self.with_rails(|old| crate::mechanics::track_input::scaled_rail(old, factor))
    }

    /// A copy with every rail table replaced by `new(old)`.
    fn with_rails(
        &self,
        new: impl Fn(&Arc<dyn crate::expr::TableFn>) -> Arc<dyn crate::expr::TableFn>,
    ) -> Option<Model> {
        if !self.has_track() {
            return None;
        }
        let mut m = self.clone();
        for &id in &self.track_tables {
            let old = Arc::clone(self.graph.table(id));
            let replacement = new(&old);
            m.graph.replace_table(id, Arc::clone(&replacement));
            for tape in [
                &mut m.rhs_tape,
                &mut m.jac_tape,
                &mut m.channel_tape,
                &mut m.energy_tape,
                &mut m.event_tape,
                &mut m.guess_tape,
            ] {
                tape.replace_table(&old, &replacement);
            }
        }
        Some(m)
    }

    pub fn nstates(&self) -> usize {
        2 * self.dofs.len() + self.internal.len()
    }

    /// Name of state `i`: `<dof>` for positions, `d/dt <dof>` for velocities, the internal
    /// state's name otherwise.
    pub fn state_name(&self, i: usize) -> String {
        let n = self.ndof();
        if i < n {
            self.dofs[i].name.clone()
        } else if i < 2 * n {
            format!("d/dt {}", self.dofs[i - n].name)
        } else {
            self.internal[i - 2 * n].name.clone()
        }
    }

    /// A fresh workspace for runs of this model.
    pub fn data(&self) -> Data {
        Data {
            rhs: self.rhs_tape.buffer(),
            rhs_at: (f64::NAN, Vec::new()),
            jac: self.jac_tape.buffer(),
            channels: self.channel_tape.buffer(),
            energy: self.energy_tape.buffer(),
            events: self.event_tape.buffer(),
            guesses: self.guess_tape.buffer(),
            event_values: vec![0.0; self.events.len()],
        }
    }

    /// Evaluate the right-hand side.
    pub fn eval_rhs(&self, data: &mut Data, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.rhs_tape.eval(&mut data.rhs, y, t, dydt);
        if !self.events.is_empty() {
            data.rhs_at.0 = t;
            data.rhs_at.1.clear();
            data.rhs_at.1.extend_from_slice(y);
        }
    }

    /// Evaluate the Jacobian values in pattern order.
    pub fn eval_jacobian(&self, data: &mut Data, t: f64, y: &[f64], values: &mut [f64]) {
        self.jac_tape.eval(&mut data.jac, y, t, values);
    }

    /// Evaluate the output channels.
    pub fn eval_channels(&self, data: &mut Data, t: f64, y: &[f64], out: &mut [f64]) {
        self.channel_tape.eval(&mut data.channels, y, t, out);
    }

    /// The first event whose condition holds at this state, with its value.
    pub fn triggered_event(&self, data: &mut Data, t: f64, y: &[f64]) -> Option<(usize, f64)> {
        if self.events.is_empty() {
            return None;
        }
        let mut vals = std::mem::take(&mut data.event_values);
        // bit for bit the state of the last right-hand side (the FSAL stage of an explicit
        // step): its tape computed the event functions too
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let (t_rhs, y_rhs) = &data.rhs_at;
        if same(*t_rhs, t)
            && y_rhs.len() == y.len()
            && y_rhs.iter().zip(y).all(|(a, b)| same(*a, *b))
        {
            let n = self.nstates();
            for (k, v) in vals.iter_mut().enumerate() {
                *v = self.rhs_tape.output(&data.rhs, n + k);
            }
        } else {
            self.event_tape.eval(&mut data.events, y, t, &mut vals);
        }
        let hit = vals.iter().position(|v| *v > 0.0).map(|k| (k, vals[k]));
        data.event_values = vals;
        hit
    }

    /// Evaluate the predicted positions of [`Model::guesses`].
    pub fn eval_guesses(&self, data: &mut Data, t: f64, y: &[f64], out: &mut [f64]) {
        self.guess_tape.eval(&mut data.guesses, y, t, out);
    }

    /// Kinetic energy, potential energy and absorbed power.
    pub fn eval_energy(&self, data: &mut Data, t: f64, y: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        self.energy_tape.eval(&mut data.energy, y, t, &mut out);
        out
    }
}

/// The per-run workspace: evaluation buffers of the model's tapes.
#[derive(Debug, Clone)]
pub struct Data {
    rhs: TapeBuffer,
    /// The time and state of the last right-hand side evaluation, whose tape buffer then
    /// holds the event functions at that state too.
    rhs_at: (f64, Vec<f64>),
    jac: TapeBuffer,
    channels: TapeBuffer,
    energy: TapeBuffer,
    events: TapeBuffer,
    event_values: Vec<f64>,
    guesses: TapeBuffer,
}

#[cfg(test)]
mod tests {
    /// The event functions read from the right-hand side's tape at its state are those the
    /// event tape computes; at any other state the event tape is evaluated.
    #[test]
    fn events_from_the_right_hand_side_equal_the_event_tape() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../models/examples/wheelset.yaml");
        let spec = crate::load::load_model(&p).expect("model loads");
        let m = crate::compile::compile(&spec).expect("model compiles");
        assert!(
            !m.events.is_empty(),
            "the wheelset has derailment and lift-off events"
        );
        let mut y = crate::simulate::static_equilibrium(&m)
            .expect("equilibrium")
            .state;
        y[0] += 0.003;
        y[m.ndof()] = 0.02;
        let t = 0.37;
        let mut f = vec![0.0; m.nstates()];

        let mut fresh = m.data();
        m.triggered_event(&mut fresh, t, &y);
        let from_event_tape = fresh.event_values.clone();

        let mut data = m.data();
        m.eval_rhs(&mut data, t, &y, &mut f);
        m.triggered_event(&mut data, t, &y);
        assert_eq!(data.event_values, from_event_tape);
        // another state than the last right-hand side's: the event tape, not stale values
        let mut y2 = y.clone();
        y2[0] += 1e-3;
        m.triggered_event(&mut data, t, &y2);
        let mut fresh2 = m.data();
        m.triggered_event(&mut fresh2, t, &y2);
        assert_eq!(data.event_values, fresh2.event_values);
        assert_ne!(data.event_values, from_event_tape);
    }
}
