//! The wheel–rail contact element: a wheelset on two rails.
//!
//! It wires contact geometry (a [`ContactTable`](super::table::ContactTable) over the
//! wheelset's lateral displacement relative to the track) and contact mechanics (Hertz and a
//! creep-force law) into the equations of motion. The graph holds the wheelset's motion
//! relative to the track and the vertical load; one external function of those,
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
//!   `φ_i = [−s_i (Ω + θ̇) sin γ_i + (ψ̇ + Ω φ_r) cos γ_i]/V` (linear wheelset
//!   creepages, `docs/sources.md` \[Kalker 1967\]; NOTATION.md, contact mechanics);
//! - force on the wheelset `F_i = Fx x̂ + Fy t_i + N_i n_i` at `(0, l_i, −(r_i − φ_r l_i))` from
//!   its centre, plus the spin moment `Mz n_i`.
//!
//! Outputs per wheel: N, creep forces, creepages, contact position, Y (lateral force of the
//! wheel on the rail, positive outward), Q (vertical), Y/Q; per axle ΣY. Events stop the run
//! on derailment (Y/Q above the limit), lift-off and leaving the table's range.

use std::sync::Arc;

pub use super::columns::{
    ColumnTable, PACKED, PackedColumns, TableColumns, TabulatedColumns, packed_wheel,
};
use super::creep_force::ContactMechanics;
use super::hertz::Material;
use crate::coords::Coord;
use crate::diag::Error;
use crate::expr::NodeId;
use crate::mechanics::elements::{
    Attachment, ElementChannel, ElementEvent, Emitted, ForceElement, fmt_num,
};
use crate::mechanics::{Assembly, BodyId, BodyRef};

/// How the normal contact is modelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalContact {
    /// Hertz from the penetration; the wheelset's vertical (and roll) coordinates are free.
    Elastic,
    /// The wheelset's vertical follows the track; the total load comes from its vertical
    /// equilibrium. `z_acc` is the prescribed vertical acceleration.
    Track { z_acc: NodeId },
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
    /// Tangential (creep) forces on; off, only the normal forces act (the "null creep
    /// forces" case of Touati et al. 2018).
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
    fn nadal_parameters(&self) -> Option<(f64, f64)> {
        Some((
            self.friction,
            self.columns.max_gamma[0].min(self.columns.max_gamma[1]),
        ))
    }
    fn flange_clearance(&self) -> Option<(BodyId, f64)> {
        self.columns.flange_clearance().map(|c| (self.wheelset, c))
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
