//! [`WheelsetContactFn`]: the external function of the graph, which evaluates by the
//! hand-derived kernel where it applies and by the generic one otherwise.

use std::sync::Arc;

use super::grad::{Grad, KernelScalar};
use super::layout::{NIN, NOUT, Rows, WHEEL_QUANTITIES, output};
use crate::contact::columns::TableColumns;
use crate::contact::creep_force::ContactMechanics;
use crate::contact::hertz::Material;
use crate::expr::ExternalFn;

/// The contact of one wheelset with its rails (inputs [`input`], outputs [`output`]).
#[derive(Debug)]
pub struct WheelsetContactFn {
    pub columns: TableColumns,
    pub mechanics: Arc<ContactMechanics>,
    pub material: Material,
    pub friction: f64,
    pub creep_scale: f64,
    /// Elastic normal contact (Hertz from the approach); otherwise the loads carry the load
    /// input (track-following).
    pub elastic: bool,
    pub creep_forces: bool,
    pub normal_damping: f64,
    /// Running speed [m/s].
    pub speed: f64,
    /// Spin of the wheelset about its axle [rad/s].
    pub spin: f64,
    /// The inputs that vary in the model. The partials with respect to the others (constant
    /// in the graph, so never read) are not needed: the generic kernel's gradient is only as
    /// wide as the varying inputs and reports the others as zero; the hand-derived kernel,
    /// which follows each partial's own inputs, computes them all.
    pub varying: [bool; NIN],
}

impl WheelsetContactFn {
    fn varying_count(&self) -> usize {
        self.varying.iter().filter(|v| **v).count()
    }

    /// Outputs and partials with the gradient over the `N` ≥ varying inputs.
    fn jacobian<const N: usize>(&self, xs: &[f64; NIN], out: &mut [f64], j: &mut [f64]) {
        // the varying inputs, in order: input idx[p] is the gradient's component p
        let mut idx = [0; N];
        let mut n = 0;
        for (i, v) in self.varying.iter().enumerate() {
            if *v {
                idx[n] = i;
                n += 1;
            }
        }
        let mut x: [Grad<N>; NIN] = xs.map(Grad::constant);
        for (p, &i) in idx[..n].iter().enumerate() {
            x[i] = Grad::seed(xs[i], p);
        }
        let mut o = [Grad::constant(0.0); NOUT];
        self.outputs(&x, &mut o);
        j.fill(0.0);
        for (k, d) in o.iter().enumerate() {
            out[k] = d.v;
            let row = &mut j[k * NIN..(k + 1) * NIN];
            for (p, &i) in idx[..n].iter().enumerate() {
                row[i] = d.d[p];
            }
        }
    }
}

impl ExternalFn for WheelsetContactFn {
    fn name(&self) -> &'static str {
        "wheelset_contact"
    }
    fn output_name(&self, k: usize) -> Option<String> {
        const GENERALISED: [&str; 6] = ["F_x", "F_y", "F_z", "M_roll", "M_pitch", "M_yaw"];
        let per = WHEEL_QUANTITIES.len();
        Some(match k {
            k if k < output::WHEEL => GENERALISED[k].to_string(),
            k if k < output::SUM_Y => {
                let w = (k - output::WHEEL) / per;
                let q = WHEEL_QUANTITIES[(k - output::WHEEL) % per].0;
                format!("{}.{q}", ["left", "right"][w])
            }
            output::SUM_Y => "sum_Y".into(),
            output::ROLL_TABLE => "roll_table".into(),
            output::Z_TABLE => "z_table".into(),
            k if k < NOUT => format!("K_H.{}", ["left", "right"][k - output::HERTZ_CONSTANT]),
            _ => return None,
        })
    }
    fn input_name(&self, k: usize) -> Option<String> {
        const NAMES: [&str; NIN] = [
            "y",
            "z",
            "roll",
            "yaw",
            "y_dot",
            "z_dot",
            "roll_dot",
            "x_dot",
            "pitch_dot",
            "yaw_dot",
            "load",
        ];
        NAMES.get(k).map(ToString::to_string)
    }
    fn n_in(&self) -> usize {
        NIN
    }
    fn n_out(&self) -> usize {
        NOUT
    }
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>) {
        let xs: [f64; NIN] = std::array::from_fn(|i| x[i]);
        if self.has_hand_derived() {
            match jac {
                None => self.hand_derived::<false>(&xs, out, &mut [], Rows::ALL),
                Some(j) => self.hand_derived::<true>(&xs, out, j, Rows::ALL),
            }
        } else {
            self.eval_generic(&xs, out, jac);
        }
    }
    fn eval_rows(&self, x: &[f64], out: &mut [f64], jac: &mut [f64], rows: &[bool]) {
        if self.has_hand_derived() {
            let xs: [f64; NIN] = std::array::from_fn(|i| x[i]);
            self.hand_derived::<true>(&xs, out, jac, Rows::asked(rows));
        } else {
            self.eval(x, out, Some(jac));
        }
    }
}

impl WheelsetContactFn {
    /// [`ExternalFn::eval`] by the generic kernel ([`Self::outputs`]), for every
    /// configuration.
    pub(super) fn eval_generic(&self, xs: &[f64; NIN], out: &mut [f64], jac: Option<&mut [f64]>) {
        match jac {
            None => {
                let mut o = [0.0; NOUT];
                self.outputs(xs, &mut o);
                out.copy_from_slice(&o);
            }
            // the gradient over the varying inputs only: 7 of the 11 for a wheelset whose
            // vertical follows the track
            Some(j) => match self.varying_count() {
                0..=7 => self.jacobian::<7>(xs, out, j),
                8 | 9 => self.jacobian::<9>(xs, out, j),
                _ => self.jacobian::<NIN>(xs, out, j),
            },
        }
    }
}
