//! The errors of a run against the reference (see the module documentation of [`super`]).

use super::options::arg_error;
use crate::diag::Error;
use crate::model::Model;

/// Error of one channel against the reference, in the channel's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelError {
    pub max_abs: f64,
    pub rms_abs: f64,
}

/// The error measures of a run against the reference (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Errors {
    /// One per chosen channel, in the order of [`Comparison::channels`].
    pub channels: Vec<ChannelError>,
    /// Largest normalised channel error.
    pub max_error: f64,
    /// RMS over channels and times of the normalised channel error.
    pub rms_error: f64,
    /// Largest state error relative to the state's peak magnitude.
    pub state_error: f64,
}

/// A chosen channel and its reference scale.
#[derive(Debug, Clone)]
pub struct ChannelInfo {
    /// Index into the model's channels.
    pub index: usize,
    pub name: String,
    pub unit: String,
    /// RMS of the reference channel over time (in its unit).
    pub reference_rms: f64,
    /// The divisor used for the normalised errors (`reference_rms`, or 1 if that is zero).
    pub scale: f64,
}

/// The chosen channels' values at every output time, `outputs × channels` row-major.
pub(super) fn channel_values(
    model: &Model,
    times: &[f64],
    states: &[f64],
    chosen: &[usize],
) -> Vec<f64> {
    let n = model.nstates();
    let mut data = model.data();
    let mut all = vec![0.0; model.channels.len()];
    let mut out = Vec::with_capacity(times.len() * chosen.len());
    for (k, &t) in times.iter().enumerate() {
        model.eval_channels(&mut data, t, &states[k * n..(k + 1) * n], &mut all);
        out.extend(chosen.iter().map(|&c| all[c]));
    }
    out
}

/// The measures of the module documentation, of `values`/`states` against the reference.
pub(super) fn measure(
    values: &[f64],
    states: &[f64],
    ref_values: &[f64],
    ref_states: &[f64],
    channels: &[ChannelInfo],
    state_scale: &[f64],
) -> Errors {
    let nc = channels.len();
    let nt = ref_values.len().checked_div(nc).unwrap_or(0);
    let mut per = vec![
        ChannelError {
            max_abs: 0.0,
            rms_abs: 0.0
        };
        nc
    ];
    for k in 0..nt {
        for (c, e) in per.iter_mut().enumerate() {
            let d = (values[k * nc + c] - ref_values[k * nc + c]).abs();
            // NaN must not be hidden by max()
            e.max_abs = if d.is_nan() { d } else { e.max_abs.max(d) };
            e.rms_abs += d * d;
        }
    }
    for e in &mut per {
        e.rms_abs = (e.rms_abs / nt.max(1) as f64).sqrt();
    }
    let mut max_error = 0.0_f64;
    let mut sum_sq = 0.0;
    for (e, ch) in per.iter().zip(channels) {
        let m = e.max_abs / ch.scale;
        max_error = if m.is_nan() { m } else { max_error.max(m) };
        sum_sq += (e.rms_abs / ch.scale).powi(2);
    }
    let rms_error = (sum_sq / nc.max(1) as f64).sqrt();
    let ns = state_scale.len();
    let mut state_error = 0.0_f64;
    for (k, (a, b)) in states.iter().zip(ref_states).enumerate() {
        let d = (a - b).abs() / state_scale[k % ns];
        state_error = if d.is_nan() { d } else { state_error.max(d) };
    }
    Errors {
        channels: per,
        max_error,
        rms_error,
        state_error,
    }
}

/// Resolve channel names to indices (all channels when `names` is empty).
pub(super) fn choose_channels(model: &Model, names: &[String]) -> Result<Vec<usize>, Error> {
    if names.is_empty() {
        return Ok((0..model.channels.len()).collect());
    }
    names
        .iter()
        .map(|name| {
            let name = name.trim();
            model
                .channels
                .iter()
                .position(|c| c.name == name || c.header() == name)
                .ok_or_else(|| {
                    let known: Vec<&str> = model.channels.iter().map(|c| c.name.as_str()).collect();
                    arg_error(format!(
                        "unknown channel '{name}' (the model's channels are {})",
                        known.join(", ")
                    ))
                })
        })
        .collect()
}
