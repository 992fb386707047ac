//! Linear spring–damper: per-direction translational and rotational stiffness and damping in
//! an element frame, with an optional preload.
//!
//! With `R` the element frame (columns = element axes in the track frame), the local
//! deflection is `d_e = Rᵀ d` and the tension-positive force `f_e = K d_e + C ḋ_e − p_e`,
//! where `p_e` is the preload (force on the `to` body at zero deflection). The potential is
//! `½ d_eᵀ K d_e − p_e·d_e`; the damper absorbs `ḋ_eᵀ C ḋ_e`. Rotational terms act on the
//! relative rotation `θ_to − θ_from` in the same way (small angles).

use std::fmt::Write as _;

use crate::coords::{Coord, Quantity};
use crate::diag::Error;
use crate::expr::NodeId;
use crate::mechanics::Assembly;

use super::force_element::{
    Attachment, ElementChannel, Emitted, ForceElement, apply_pair, fmt3, relative_motion,
};

#[derive(Debug, Clone)]
pub struct SpringDamper {
    pub name: String,
    pub from: Attachment,
    pub to: Attachment,
    /// Element axes in the track frame (columns).
    pub frame: [[f64; 3]; 3],
    pub stiffness: [f64; 3],
    pub damping: [f64; 3],
    pub rotational_stiffness: [f64; 3],
    pub rotational_damping: [f64; 3],
    /// Force on the `to` body at zero deflection, element frame [N].
    pub preload: [f64; 3],
}

/// `Rᵀ a` for the element frame `R` (columns are axes).
fn to_local(asm: &mut Assembly, r: &[[f64; 3]; 3], a: [NodeId; 3]) -> [NodeId; 3] {
    std::array::from_fn(|i| {
        asm.g
            .linear_combination(&[(r[0][i], a[0]), (r[1][i], a[1]), (r[2][i], a[2])])
    })
}

/// `R a` (local → track frame).
fn to_track(asm: &mut Assembly, r: &[[f64; 3]; 3], a: [NodeId; 3]) -> [NodeId; 3] {
    std::array::from_fn(|i| {
        asm.g
            .linear_combination(&[(r[i][0], a[0]), (r[i][1], a[1]), (r[i][2], a[2])])
    })
}

impl SpringDamper {
    /// Force, potential and absorbed power of one set of three directions.
    fn law(
        asm: &mut Assembly,
        d: [NodeId; 3],
        v: [NodeId; 3],
        k: [f64; 3],
        c: [f64; 3],
        p: [f64; 3],
    ) -> ([NodeId; 3], NodeId, NodeId) {
        let mut f = [asm.g.zero(); 3];
        let mut pot = Vec::new();
        let mut pow = Vec::new();
        for i in 0..3 {
            let kd = asm.g.scale(k[i], d[i]);
            let cv = asm.g.scale(c[i], v[i]);
            let s = asm.g.add(kd, cv);
            let pc = asm.g.constant(p[i]);
            f[i] = asm.g.sub(s, pc);
            // ½ k d² − p d
            let dd = asm.g.square(d[i]);
            let e = asm.g.scale(0.5 * k[i], dd);
            let pd = asm.g.scale(p[i], d[i]);
            pot.push(asm.g.sub(e, pd));
            let vv = asm.g.square(v[i]);
            pow.push(asm.g.scale(c[i], vv));
        }
        let pot = asm.g.sum(&pot);
        let pow = asm.g.sum(&pow);
        (f, pot, pow)
    }
}

impl ForceElement for SpringDamper {
    fn name(&self) -> &str {
        &self.name
    }
    fn type_name(&self) -> &'static str {
        "spring_damper"
    }
    fn attachments(&self) -> (Attachment, Attachment) {
        (self.from, self.to)
    }
    fn describe(&self) -> String {
        let mut s = format!(
            "k = {} N/m, c = {} N s/m",
            fmt3(self.stiffness),
            fmt3(self.damping)
        );
        if self.rotational_stiffness != [0.0; 3] || self.rotational_damping != [0.0; 3] {
            let _ = write!(
                s,
                ", k_rot = {} N m/rad, c_rot = {} N m s/rad",
                fmt3(self.rotational_stiffness),
                fmt3(self.rotational_damping)
            );
        }
        if self.preload != [0.0; 3] {
            let _ = write!(s, ", preload = {} N", fmt3(self.preload));
        }
        s
    }

    fn emit(&self, asm: &mut Assembly) -> Result<Emitted, Error> {
        let (d, v) = relative_motion(asm, self.from, self.to);
        let dl = to_local(asm, &self.frame, d);
        let vl = to_local(asm, &self.frame, v);
        let (fl, pot_t, pow_t) = Self::law(asm, dl, vl, self.stiffness, self.damping, self.preload);
        let f = to_track(asm, &self.frame, fl);
        apply_pair(asm, self.from, self.to, f);

        let mut pot = pot_t;
        let mut pow = pow_t;
        let mut channels = Vec::new();
        for (i, c) in [Coord::X, Coord::Y, Coord::Z].into_iter().enumerate() {
            channels.push(ElementChannel::of(Quantity::Force, c, fl[i]));
            channels.push(ElementChannel::of(Quantity::Deflection, c, dl[i]));
        }
        let rotational =
            self.rotational_stiffness != [0.0; 3] || self.rotational_damping != [0.0; 3];
        if rotational {
            let rt = asm.rotation(self.to.body);
            let rf = asm.rotation(self.from.body);
            let wt = asm.angular_velocity(self.to.body);
            let wf = asm.angular_velocity(self.from.body);
            let a: [NodeId; 3] = std::array::from_fn(|k| asm.g.sub(rt[k], rf[k]));
            let w: [NodeId; 3] = std::array::from_fn(|k| asm.g.sub(wt[k], wf[k]));
            let al = to_local(asm, &self.frame, a);
            let wl = to_local(asm, &self.frame, w);
            let (ml, pot_r, pow_r) = Self::law(
                asm,
                al,
                wl,
                self.rotational_stiffness,
                self.rotational_damping,
                [0.0; 3],
            );
            let m = to_track(asm, &self.frame, ml);
            let neg = [asm.g.neg(m[0]), asm.g.neg(m[1]), asm.g.neg(m[2])];
            asm.apply_torque(self.to.body, neg);
            asm.apply_torque(self.from.body, m);
            pot = asm.g.add(pot, pot_r);
            pow = asm.g.add(pow, pow_r);
            for (i, c) in [Coord::Roll, Coord::Pitch, Coord::Yaw]
                .into_iter()
                .enumerate()
            {
                channels.push(ElementChannel::of(Quantity::Force, c, ml[i]));
                channels.push(ElementChannel::of(Quantity::Deflection, c, al[i]));
            }
        }
        Ok(Emitted {
            potential: pot,
            absorbed_power: pow,
            channels,
            events: Vec::new(),
            guesses: Vec::new(),
        })
    }
}
