//! An air spring with a surge reservoir behind an orifice, linear (Nishimura's model).
//!
//! Along its axis `u` the air spring is the standard three-parameter model of an airbag
//! with an auxiliary reservoir (H. Oda, S. Nishimura, *Vibration of air suspension bogies
//! and their design*, Bulletin of the JSME 13(55), 1970; its use in rail vehicle codes and
//! the identification of its parameters: M. Presthus, *Derivation of air spring model
//! parameters for train simulation*, MSc thesis, Luleå University of Technology, 2002):
//!
//! - the area stiffness `K_a` (the change of the effective area with the height; it may be
//!   negative) in parallel with
//! - the bag's volume stiffness `K_b` in series with the reservoir's volume stiffness `K_r`
//!   and the orifice (surge-pipe) damping `c` in parallel.
//!
//! With `z` the part of the deflection taken by the reservoir branch (an internal state) and
//! `d` the deflection along the axis, the tension-positive force is
//! `F = K_a d + K_b (d − z)` with `c ż = K_b (d − z) − K_r z`. The dynamic stiffness
//! therefore rises from `K_a + K_b K_r / (K_b + K_r)` (slow motion, the air flows between bag
//! and reservoir) to `K_a + K_b` (fast motion, the orifice closes the reservoir off). Without
//! a reservoir the air spring is the spring `K_a + K_b`. Across the axis the bellows is an
//! isotropic shear spring `k_h`, and a preload (the static load) is a constant force.
//!
//! Energy: `½ K_a d² + ½ K_b (d − z)² + ½ K_r z² + ½ k_h |d_⊥|² − p · d` stored, `c ż²`
//! absorbed by the orifice.

use crate::coords::{Coord, Quantity};
use crate::diag::Error;
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, ElementChannel, Emitted, ForceElement, apply_pair, dot_const, fmt_num,
    relative_motion,
};

/// The surge reservoir behind the orifice.
#[derive(Debug, Clone, Copy)]
pub struct Reservoir {
    /// Volume stiffness of the reservoir K_r [N/m].
    pub stiffness: f64,
    /// Orifice damping c [N s/m].
    pub damping: f64,
}

#[derive(Debug, Clone)]
pub struct AirSpring {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    /// Unit axis in the track frame.
    pub direction: [f64; 3],
    /// Area stiffness K_a [N/m].
    pub area_stiffness: f64,
    /// Volume stiffness of the bag K_b [N/m].
    pub bag_stiffness: f64,
    pub reservoir: Option<Reservoir>,
    /// Shear stiffness across the axis k_h [N/m].
    pub shear_stiffness: f64,
    /// Force on the `to` body at zero deflection, track frame [N].
    pub preload: [f64; 3],
}

impl AirSpring {
    /// Axial stiffness for slow motion (air flowing freely to the reservoir) [N/m].
    pub fn static_stiffness(&self) -> f64 {
        match self.reservoir {
            None => self.area_stiffness + self.bag_stiffness,
            Some(r) => {
                self.area_stiffness
                    + self.bag_stiffness * r.stiffness / (self.bag_stiffness + r.stiffness)
            }
        }
    }
}

impl ForceElement for AirSpring {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "air_spring"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        let reservoir = match self.reservoir {
            None => "no reservoir".to_string(),
            Some(r) => format!(
                "reservoir K_r = {} N/m behind c = {} N s/m",
                fmt_num(r.stiffness),
                fmt_num(r.damping)
            ),
        };
        format!(
            "air spring along {}: K_a = {} N/m, bag K_b = {} N/m, {reservoir} (axial \
             stiffness {} N/m slow, {} N/m fast), shear {} N/m, preload {} N",
            super::fmt3(self.direction),
            fmt_num(self.area_stiffness),
            fmt_num(self.bag_stiffness),
            fmt_num(self.static_stiffness()),
            fmt_num(self.area_stiffness + self.bag_stiffness),
            fmt_num(self.shear_stiffness),
            super::fmt3(self.preload)
        )
    }
    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let u = self.direction;
        let (d3, _) = relative_motion(asm, self.from, self.to);
        let d = dot_const(asm, u, d3);
        let area = asm.g.scale(self.area_stiffness, d);
        let d2 = asm.g.square(d);
        let mut potential = asm.g.scale(0.5 * self.area_stiffness, d2);
        let mut absorbed_power = asm.g.zero();
        let mut extra = Vec::new();
        let bag = match self.reservoir {
            None => {
                let w = asm.g.scale(0.5 * self.bag_stiffness, d2);
                potential = asm.g.add(potential, w);
                asm.g.scale(self.bag_stiffness, d)
            }
            Some(r) => {
                let (k, z) = asm.add_internal_state(format!("{}.reservoir", self.name));
                let stretch = asm.g.sub(d, z);
                let bag = asm.g.scale(self.bag_stiffness, stretch);
                let spring = asm.g.scale(r.stiffness, z);
                let orifice = asm.g.sub(bag, spring);
                let rate = asm.g.scale(1.0 / r.damping, orifice);
                asm.set_internal_rate(k, rate);
                let s2 = asm.g.square(stretch);
                let z2 = asm.g.square(z);
                let w = asm
                    .g
                    .linear_combination(&[(0.5 * self.bag_stiffness, s2), (0.5 * r.stiffness, z2)]);
                potential = asm.g.add(potential, w);
                let o2 = asm.g.square(orifice);
                absorbed_power = asm.g.scale(1.0 / r.damping, o2);
                extra.push(ElementChannel::named("orifice_force", "N", orifice));
                bag
            }
        };
        let axial = asm.g.add(area, bag);
        // shear across the axis: k_h (d − (d·u) u)
        let across: [_; 3] = std::array::from_fn(|k| {
            let along = asm.g.scale(u[k], d);
            asm.g.sub(d3[k], along)
        });
        let f: [_; 3] = std::array::from_fn(|k| {
            let shear = asm.g.scale(self.shear_stiffness, across[k]);
            let ax = asm.g.scale(u[k], axial);
            let total = asm.g.add(ax, shear);
            let p = asm.g.constant(self.preload[k]);
            asm.g.sub(total, p)
        });
        if self.shear_stiffness != 0.0 {
            let sq: Vec<_> = across.iter().map(|&a| asm.g.square(a)).collect();
            let s = asm.g.sum(&sq);
            let w = asm.g.scale(0.5 * self.shear_stiffness, s);
            potential = asm.g.add(potential, w);
        }
        // the preload's work: the force −p on `to` is constant
        let pw = asm.g.linear_combination(&[
            (-self.preload[0], d3[0]),
            (-self.preload[1], d3[1]),
            (-self.preload[2], d3[2]),
        ]);
        potential = asm.g.add(potential, pw);
        apply_pair(asm, self.from, self.to, f);
        let mut channels = Vec::new();
        for (k, c) in [Coord::X, Coord::Y, Coord::Z].into_iter().enumerate() {
            if u[k] != 0.0 || self.shear_stiffness != 0.0 || self.preload[k] != 0.0 {
                channels.push(ElementChannel::of(Quantity::Force, c, f[k]));
                channels.push(ElementChannel::of(Quantity::Deflection, c, d3[k]));
            }
        }
        channels.extend(extra);
        Ok(Emitted {
            potential,
            absorbed_power,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
