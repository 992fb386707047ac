//! [`compare`]: the reference, its check and every compared run, timed.

use std::path::PathBuf;

use solvers::{Control, Failure, Method, Settings as SolverSettings, Stats};

use super::measure::{ChannelInfo, Errors, channel_values, choose_channels, measure};
use super::options::{
    CompareOptions, Reference, Timing, arg_error, atol_ratio, default_reference,
    rk4_stability_step, settings_for,
};
use crate::diag::Error;
use crate::model::Model;
use crate::ode::ModelOde;

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    Completed,
    /// The run failed (step-size collapse, step limit, non-finite state...) with this message.
    Failed(String),
}

impl RunStatus {
    pub fn text(&self) -> String {
        match self {
            RunStatus::Completed => "completed".into(),
            RunStatus::Failed(m) => format!("failed: {m}"),
        }
    }
}

/// One compared run.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub method: Method,
    pub tolerance: f64,
    pub settings: SolverSettings,
    /// Work counters of the (first) run.
    pub stats: Stats,
    /// Median wall time of the repeats [s].
    pub wall_time_s: f64,
    pub repeats: usize,
    pub status: RunStatus,
    /// `None` for a failed run.
    pub errors: Option<Errors>,
}

impl RunResult {
    /// Whether the error is at or below the reference's own resolution.
    pub fn at_reference_resolution(&self, resolution: f64) -> bool {
        self.errors
            .as_ref()
            .is_some_and(|e| e.max_error <= resolution)
    }
}

/// The reference run and its self-check.
#[derive(Debug, Clone)]
pub struct ReferenceRun {
    pub reference: Reference,
    pub stats: Stats,
    /// The reference method at ten times the reference tolerances.
    pub check: Reference,
    /// Errors of the check run against the reference: the reference resolution.
    pub check_errors: Errors,
}

/// The result of [`compare`].
#[derive(Debug, Clone)]
pub struct Comparison {
    pub model_name: String,
    pub model_file: PathBuf,
    pub duration: f64,
    pub output_interval: f64,
    pub outputs: usize,
    pub nstates: usize,
    pub atol_ratio: f64,
    /// `h_stab` of the rk4 mapping [s].
    pub rk4_stability_step: f64,
    pub reference: ReferenceRun,
    pub channels: Vec<ChannelInfo>,
    pub runs: Vec<RunResult>,
}

/// The states of one integration at the output times, with how it ended.
pub(super) struct Trajectory {
    /// `outputs × nstates`, row-major; only the first `delivered` rows are filled.
    states: Vec<f64>,
    delivered: usize,
    result: Result<Stats, Failure>,
}

/// Integrate once, copying the state at every output time into a preallocated buffer.
pub(super) fn integrate_once(
    model: &Model,
    method: Method,
    y0: &[f64],
    times: &[f64],
    settings: &SolverSettings,
    states: &mut Vec<f64>,
) -> (usize, Result<Stats, Failure>) {
    let n = y0.len();
    states.resize(times.len() * n, 0.0);
    let mut ode = ModelOde::new(model);
    let mut k = 0usize;
    let result = solvers::integrate(
        &mut ode,
        method,
        times[0],
        y0,
        times,
        settings,
        &mut |_, y| {
            states[k * n..(k + 1) * n].copy_from_slice(y);
            k += 1;
            Control::Continue
        },
    );
    (k, result)
}

/// Integrate, repeating a completed run until the repeats add up to the timing budget.
/// Returns the trajectory of the first run, the median wall time and the number of repeats.
pub(super) fn integrate_timed(
    model: &Model,
    method: Method,
    y0: &[f64],
    times: &[f64],
    settings: &SolverSettings,
    timing: Timing,
) -> (Trajectory, f64, usize) {
    let mut states = Vec::new();
    let (delivered, result) = integrate_once(model, method, y0, times, settings, &mut states);
    let first_wall = match &result {
        Ok(s) => s.wall_time_s,
        Err(f) => f.stats.wall_time_s,
    };
    let mut walls = vec![first_wall];
    if result.is_ok() {
        // Repeats write into a scratch buffer; their work counters are the same by determinism.
        let mut scratch = Vec::with_capacity(states.len());
        let mut total = first_wall;
        while total < timing.min_total_s && walls.len() < timing.max_repeats.max(1) {
            let (_, r) = integrate_once(model, method, y0, times, settings, &mut scratch);
            let w = match r {
                Ok(s) => s.wall_time_s,
                Err(f) => f.stats.wall_time_s,
            };
            walls.push(w);
            total += w;
        }
    }
    let repeats = walls.len();
    (
        Trajectory {
            states,
            delivered,
            result,
        },
        median(&mut walls),
        repeats,
    )
}

pub(super) fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Run the comparison (see the module documentation).
pub fn compare(model: &Model, opts: &CompareOptions) -> Result<Comparison, Error> {
    if opts.methods.is_empty() || opts.tolerances.is_empty() {
        return Err(arg_error(
            "nothing to compare: no integrators or no tolerances",
        ));
    }
    let chosen = choose_channels(model, &opts.channels)?;
    if chosen.is_empty() {
        return Err(arg_error(format!(
            "{} has no output channels to compare",
            model.path.display()
        )));
    }
    let duration = opts.duration.unwrap_or(model.settings.duration);
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(arg_error(format!(
            "duration must be a positive number (found {duration})"
        )));
    }
    crate::model::check_output_rows(duration, model.settings.output_rate).map_err(arg_error)?;
    let dt = 1.0 / model.settings.output_rate;
    let nout = (duration / dt + 1e-9).floor() as usize + 1;
    if nout < 2 {
        return Err(arg_error(format!(
            "duration {duration} s is shorter than one output interval ({dt} s)"
        )));
    }
    let times: Vec<f64> = (0..nout).map(|k| k as f64 * dt).collect();
    let (y0, _) = crate::simulate::start_state(model)?;
    let n = model.nstates();

    // The reference run, and the same method at ten times its tolerances as a check.
    let reference = opts.reference.unwrap_or_else(|| default_reference(model));
    let stability_step = rk4_stability_step(model, &y0, dt);
    let ref_settings = SolverSettings {
        atol: reference.atol,
        ..settings_for(model, reference.method, reference.rtol, stability_step)
    };
    let mut ref_states = Vec::new();
    let (ref_delivered, ref_result) = integrate_once(
        model,
        reference.method,
        &y0,
        &times,
        &ref_settings,
        &mut ref_states,
    );
    let ref_stats = match ref_result {
        Ok(s) if ref_delivered == nout => s,
        Ok(_) => {
            return Err(Error::Numerical(format!(
                "the reference run ({} at rtol {:e}) delivered {ref_delivered} of {nout} outputs",
                reference.method, reference.rtol
            )));
        }
        Err(f) => {
            return Err(Error::Numerical(format!(
                "the reference run ({} at rtol {:e}, atol {:e}) failed: {f}; choose another with --reference METHOD:TOL",
                reference.method, reference.rtol, reference.atol
            )));
        }
    };
    let ref_values = channel_values(model, &times, &ref_states, &chosen);
    let nc = chosen.len();
    let channels: Vec<ChannelInfo> = chosen
        .iter()
        .enumerate()
        .map(|(c, &idx)| {
            let ms = (0..nout)
                .map(|k| ref_values[k * nc + c].powi(2))
                .sum::<f64>()
                / nout as f64;
            let rms = ms.sqrt();
            ChannelInfo {
                index: idx,
                name: model.channels[idx].name.clone(),
                unit: model.channels[idx].unit.clone(),
                reference_rms: rms,
                scale: if rms > 0.0 && rms.is_finite() {
                    rms
                } else {
                    1.0
                },
            }
        })
        .collect();
    let floor = atol_ratio(model);
    let state_scale: Vec<f64> = (0..n)
        .map(|i| {
            let peak = (0..nout)
                .map(|k| ref_states[k * n + i].abs())
                .fold(0.0, f64::max);
            peak + floor
        })
        .collect();

    let run_one = |method: Method, settings: &SolverSettings, timing: Timing| {
        let (traj, wall, repeats) = integrate_timed(model, method, &y0, &times, settings, timing);
        let (stats, status) = match &traj.result {
            Ok(s) if traj.delivered == nout => (s.clone(), RunStatus::Completed),
            Ok(s) => (
                s.clone(),
                RunStatus::Failed(format!("delivered {} of {nout} outputs", traj.delivered)),
            ),
            Err(f) => (f.stats.clone(), RunStatus::Failed(f.to_string())),
        };
        let errors = (status == RunStatus::Completed).then(|| {
            let values = channel_values(model, &times, &traj.states, &chosen);
            measure(
                &values,
                &traj.states,
                &ref_values,
                &ref_states,
                &channels,
                &state_scale,
            )
        });
        (stats, wall, repeats, status, errors)
    };

    let check = Reference {
        method: reference.method,
        rtol: 10.0 * reference.rtol,
        atol: 10.0 * reference.atol,
    };
    let check_settings = SolverSettings {
        atol: check.atol,
        ..settings_for(model, check.method, check.rtol, stability_step)
    };
    let untimed = Timing {
        min_total_s: 0.0,
        max_repeats: 1,
    };
    let (_, _, _, check_status, check_errors) = run_one(check.method, &check_settings, untimed);
    let Some(check_errors) = check_errors else {
        return Err(Error::Numerical(format!(
            "the reference check ({} at rtol {:e}) did not complete: {}",
            check.method,
            check.rtol,
            check_status.text()
        )));
    };

    let mut runs = Vec::with_capacity(opts.methods.len() * opts.tolerances.len());
    for &method in &opts.methods {
        for &tol in &opts.tolerances {
            let mut settings = settings_for(model, method, tol, stability_step);
            if let Some(m) = opts.max_steps {
                settings.max_steps = m;
            }
            let (stats, wall, repeats, status, errors) = run_one(method, &settings, opts.timing);
            runs.push(RunResult {
                method,
                tolerance: tol,
                settings,
                stats,
                wall_time_s: wall,
                repeats,
                status,
                errors,
            });
        }
    }

    Ok(Comparison {
        model_name: model.name.clone(),
        model_file: model.path.clone(),
        duration: times[nout - 1],
        output_interval: dt,
        outputs: nout,
        nstates: n,
        atol_ratio: floor,
        rk4_stability_step: stability_step,
        reference: ReferenceRun {
            reference,
            stats: ref_stats,
            check,
            check_errors,
        },
        channels,
        runs,
    })
}
