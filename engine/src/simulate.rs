//! Running a model: static equilibrium, time integration, results on disk.
//!
//! A run starts from the static equilibrium under gravity (Newton on the assembled
//! equations with all velocities zero, at t = 0) unless the model asks for its nominal
//! position, adds the model's initial offsets, integrates with the chosen method and streams
//! the output channels to `channels.csv` at the output rate. The channels go to a temporary
//! file while the previous results stay in place, and are switched in with `summary.json`
//! when the integration ends ([`crate::output::results`] tells the protocol), also when it
//! fails or is interrupted, so the results up to the failure are kept; the failure message
//! names the time, the offending states and elements.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::{DMatrix, DVector};
use serde_json::{Value, json};
use solvers::{Control, Failure, FailureKind, Method, Settings as SolverSettings, Stats};

use crate::diag::Error;
use crate::model::Model;
use crate::ode::ModelOde;
use crate::output::results::{self, ChannelsId, Fnv1a};
use crate::output::{push_f64, remove_stale_temporaries, temporary_path, write_atomic};
use crate::spec::StartKind;

/// Result of the static-equilibrium search.
#[derive(Debug, Clone)]
pub struct Equilibrium {
    /// The full state (velocities zero, except the steady spin perturbation rates of free
    /// wheelset pitch coordinates).
    pub state: Vec<f64>,
    pub iterations: usize,
    /// Largest |acceleration| or internal rate left [SI].
    pub residual: f64,
}

/// Solve for the static equilibrium at t = 0 with all velocities zero (a free wheelset
/// pitch, the spin perturbation, takes its steady rate instead: [`steady_spin_rates`]).
///
/// Unknowns are the positions and internal states; the residual is the accelerations and
/// internal rates. Newton steps use the model's exact Jacobian; the linear systems are
/// solved by SVD so that coordinates with no restoring force (a free rigid-body mode) keep
/// their value instead of making the step singular.
pub fn static_equilibrium(model: &Model) -> Result<Equilibrium, Error> {
    let zero = vec![0.0; model.nstates()];
    match equilibrium_with(model, &zero, &[]) {
        Err(Error::Numerical(direct)) if model.has_track() => {
            continuation(model, &zero).map_err(|e| match e {
                Error::Numerical(m) => {
                    Error::Numerical(format!("{m} (Newton from the nominal position: {direct})"))
                }
                other => other,
            })
        }
        other => other,
    }
}

/// The static equilibrium on the track at t = 0 by continuation from the ideal track: the
/// irregularities are scaled from 0 to 1 in steps that shrink where Newton fails and grow
/// where it converges, each step starting from the previous equilibrium. Used when Newton
/// from the nominal position finds none (irregularities of several millimetres under every
/// wheelset put the start far from the nominal position, and the contact geometry of real
/// profiles is far from linear there).
fn continuation(model: &Model, start: &[f64]) -> Result<Equilibrium, Error> {
    let ideal = model.on_scaled_track(0.0).expect("a model with a track");
    let mut eq = equilibrium_with(&ideal, start, &[]).map_err(|e| match e {
        Error::Numerical(m) => Error::Numerical(format!("on the ideal track: {m}")),
        other => other,
    })?;
    let mut iterations = eq.iterations;
    let (mut done, mut step) = (0.0_f64, 0.25_f64);
    // the smallest step tried before giving up: 1e-4 of the irregularities
    const MIN_STEP: f64 = 1e-4;
    while done < 1.0 {
        let next = (done + step).min(1.0);
        let scaled;
        let m = if next >= 1.0 {
            model
        } else {
            scaled = model.on_scaled_track(next).expect("a model with a track");
            &scaled
        };
        match newton(m, &eq.state, &[], false) {
            Ok(e) => {
                iterations += e.iterations;
                eq = e;
                done = next;
                step = (2.0 * step).min(0.5);
            }
            Err(Error::Numerical(msg)) => {
                step *= 0.25;
                if step < MIN_STEP {
                    return Err(Error::Numerical(format!(
                        "no static equilibrium on the irregular track at the start: a \
                         continuation from the ideal track reached {:.2} % of the \
                         irregularities, then {msg}; a run-in (`track: {{run_in: 50}}`, the \
                         default) starts the vehicle on the ideal track",
                        100.0 * done
                    )));
                }
            }
            Err(e) => return Err(e),
        }
    }
    eq.iterations = iterations;
    Ok(eq)
}

/// The static equilibrium with some positions held at their values in `start` (the
/// coordinates a model displaces initially): the other positions and the internal states
/// settle, starting from `start`.
pub fn equilibrium_with(
    model: &Model,
    start: &[f64],
    held: &[usize],
) -> Result<Equilibrium, Error> {
    newton(model, start, held, true)
}

/// Newton on the static equations from `start`; `predict`: first replace the coordinates
/// elements can predict by their prediction (off when `start` is already an equilibrium
/// nearby, as in a continuation).
fn newton(
    model: &Model,
    start: &[f64],
    held: &[usize],
    predict: bool,
) -> Result<Equilibrium, Error> {
    let n = model.ndof();
    let ns = model.nstates();
    let spin_rates = steady_spin_rates(model, held);
    // internal states that rest leaves undetermined (stuck friction) stay at their start
    let settles = |i: &usize| !model.internal[i - 2 * n].held_at_rest;
    let unknown: Vec<usize> = (0..n)
        .filter(|i| !held.contains(i))
        .map(|i| if spin_rates.contains(&i) { n + i } else { i })
        .chain((2 * n..ns).filter(settles))
        .collect();
    let rows: Vec<usize> = (n..2 * n)
        .filter(|r| !held.contains(&(r - n)))
        .chain((2 * n..ns).filter(settles))
        .collect();
    let nu = unknown.len();
    let mut y = start.to_vec();
    for (i, v) in y[n..2 * n].iter_mut().enumerate() {
        if !spin_rates.contains(&i) {
            *v = 0.0;
        }
    }
    let mut data = model.data();
    let mut f = vec![0.0; ns];
    let mut jac = vec![0.0; model.jac_pattern.nnz()];
    let residual = |y: &[f64], data: &mut crate::model::Data, f: &mut [f64]| -> f64 {
        model.eval_rhs(data, 0.0, y, f);
        rows.iter().map(|&r| f[r].abs()).fold(0.0, f64::max)
    };
    // start the coordinates that elements can predict (a wheelset's roll on its contact
    // geometry) from their prediction: the residual can be flat far from it
    if predict && !model.guesses.is_empty() {
        let mut g = vec![0.0; model.guesses.len()];
        for _ in 0..3 {
            model.eval_guesses(&mut data, 0.0, &y, &mut g);
            for (k, &(i, _)) in model.guesses.iter().enumerate() {
                if unknown.contains(&i) && g[k].is_finite() {
                    y[i] = g[k];
                }
            }
        }
    }
    let mut res = residual(&y, &mut data, &mut f);
    let mut it = 0;
    // column of each unknown state in the reduced system
    let mut col_of = vec![usize::MAX; ns];
    for (k, &u) in unknown.iter().enumerate() {
        col_of[u] = k;
    }
    let mut row_of = vec![usize::MAX; ns];
    for (k, &r) in rows.iter().enumerate() {
        row_of[r] = k;
    }
    let tol = 1e-12 * (1.0 + model.gravity);
    while res > tol && it < 50 && nu > 0 {
        it += 1;
        model.eval_jacobian(&mut data, 0.0, &y, &mut jac);
        let mut a = DMatrix::<f64>::zeros(rows.len(), nu);
        let p = &model.jac_pattern;
        for c in 0..ns {
            if col_of[c] == usize::MAX {
                continue;
            }
            for k in p.col_ptr[c]..p.col_ptr[c + 1] {
                let r = p.row_idx[k];
                if row_of[r] != usize::MAX {
                    // nalgebra's SVD never returns on a NaN or infinite entry: stop here
                    if !jac[k].is_finite() {
                        return Err(Error::Numerical(format!(
                            "static equilibrium: the Jacobian entry of the equation of {} with respect to {} is {} at Newton iteration {it}",
                            model.state_name(r),
                            model.state_name(c),
                            jac[k]
                        )));
                    }
                    a[(row_of[r], col_of[c])] = jac[k];
                }
            }
        }
        let b = DVector::from_iterator(rows.len(), rows.iter().map(|&r| -f[r]));
        // an iteration limit as well, so that no matrix can make the SVD loop for ever
        let svd = a
            .try_svd(true, true, f64::EPSILON, 1000 * (nu + rows.len()))
            .ok_or_else(|| {
                Error::Numerical(format!(
                    "static equilibrium: the SVD of the Jacobian did not converge at Newton iteration {it}"
                ))
            })?;
        let smax = svd.singular_values.max();
        let dx = svd
            .solve(&b, 1e-12 * smax.max(f64::MIN_POSITIVE))
            .map_err(|e| Error::Numerical(format!("static equilibrium: {e}")))?;
        // backtracking line search on the residual
        let mut step = 1.0;
        let y0 = y.clone();
        let mut improved = false;
        loop {
            for (k, &u) in unknown.iter().enumerate() {
                y[u] = y0[u] + step * dx[k];
            }
            let r = residual(&y, &mut data, &mut f);
            if r < res {
                res = r;
                improved = true;
                break;
            }
            if step < 1e-6 {
                break;
            }
            step *= 0.5;
        }
        if !improved {
            // no descent along the Newton direction: keep the best state and report below
            y = y0;
            res = residual(&y, &mut data, &mut f);
            break;
        }
    }
    if res.is_nan() || res > tol.max(1e-9) {
        let mut worst = rows.clone();
        worst.sort_by(|a, b| f[*b].abs().total_cmp(&f[*a].abs()));
        let list: Vec<String> = worst
            .iter()
            .take(3)
            .map(|&r| format!("{} ({:.3e})", model.state_name(r), f[r]))
            .collect();
        return Err(Error::Numerical(format!(
            "no static equilibrium found after {it} Newton iterations: largest residual {res:.3e}; largest residuals in the equations of {}",
            list.join(", ")
        )));
    }
    Ok(Equilibrium {
        state: y,
        iterations: it,
        residual: res,
    })
}

/// The spin perturbations of the steady state: the free pitch coordinates of spinning bodies
/// (wheelsets) that no force depends on, only their rate (the creepages). Their angle is
/// cyclic and stays where it starts; their rate is an unknown of the equilibrium instead, so
/// that the wheelset turns at the speed where the longitudinal creep forces leave no torque
/// about its axle (on a wheelset displaced sideways, the two wheels roll on different radii).
/// Held coordinates keep their rate.
fn steady_spin_rates(model: &Model, held: &[usize]) -> Vec<usize> {
    let n = model.ndof();
    let p = &model.jac_pattern;
    let force_rows = |c: usize| (p.col_ptr[c]..p.col_ptr[c + 1]).any(|k| p.row_idx[k] >= n);
    (0..n)
        .filter(|&i| {
            let d = &model.dofs[i];
            d.coord == crate::coords::Coord::Pitch
                && model.bodies[d.body.index()].spin != 0.0
                && !held.contains(&i)
                && !force_rows(i)
                && force_rows(n + i)
        })
        .collect()
}

/// Options of a run, overriding the model's simulation settings.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub duration: Option<f64>,
    pub method: Option<Method>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// Show a progress bar on the terminal.
    pub progress: bool,
    /// Set (by a signal handler) to stop the run at the next output time: the rows written
    /// until then are kept with the status `interrupted` ([`Error::Interrupted`]).
    pub interrupt: Option<Arc<AtomicBool>>,
}

/// What a completed run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub stats: Stats,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub simulated_time: f64,
    pub samples: usize,
    pub equilibrium: Option<Equilibrium>,
    pub channels_path: PathBuf,
    pub summary_path: PathBuf,
}

/// The start state of a run: the static equilibrium (or the nominal position), with the
/// model's initial offsets. A position offset displaces its coordinate from the equilibrium
/// and holds it there while the other coordinates settle statically (a wheelset moved 5 mm
/// sideways rolls onto its contact geometry; a lifted car body stretches its suspension);
/// velocity offsets are added last.
pub fn start_state(model: &Model) -> Result<(Vec<f64>, Option<Equilibrium>), Error> {
    let n = model.ndof();
    let (mut y, eq) = match model.settings.start {
        StartKind::Equilibrium => {
            let eq = static_equilibrium(model)?;
            (eq.state.clone(), Some(eq))
        }
        StartKind::Nominal => (vec![0.0; model.nstates()], None),
    };
    let held: Vec<usize> = model
        .initial
        .iter()
        .filter(|(i, _)| *i < n)
        .map(|(i, _)| *i)
        .collect();
    for &(i, v) in &model.initial {
        if i < n {
            y[i] += v;
        }
    }
    if eq.is_some() && !held.is_empty() {
        y = equilibrium_with(model, &y, &held)?.state;
    }
    for &(i, v) in &model.initial {
        if i >= n {
            y[i] += v;
        }
    }
    Ok((y, eq))
}

/// Describe the state at a failure: non-finite or largest states and element forces.
pub fn diagnose(model: &Model, t: f64, y: &[f64]) -> String {
    let mut s = String::new();
    let bad: Vec<usize> = (0..y.len()).filter(|&i| !y[i].is_finite()).collect();
    if bad.is_empty() {
        let mut idx: Vec<usize> = (0..y.len()).collect();
        idx.sort_by(|a, b| y[*b].abs().total_cmp(&y[*a].abs()));
        let list: Vec<String> = idx
            .iter()
            .take(3)
            .map(|&i| format!("{} = {:.4e}", model.state_name(i), y[i]))
            .collect();
        let _ = write!(s, "largest states: {}", list.join(", "));
    } else {
        let list: Vec<String> = bad.iter().take(5).map(|&i| model.state_name(i)).collect();
        let _ = write!(s, "non-finite states: {}", list.join(", "));
    }
    // element forces at that state (from the graph, slow but only on failure)
    let mut worst: Vec<(String, f64)> = Vec::new();
    for e in &model.elements {
        for ch in &e.emitted.channels {
            let v = model.graph.eval(ch.node, y, t);
            if ch.is_force() && v != 0.0 {
                worst.push((
                    format!(
                        "{} ({} {})",
                        e.element.name(),
                        e.element.type_name(),
                        ch.name
                    ),
                    v,
                ));
            }
        }
    }
    let nonfinite: Vec<&(String, f64)> = worst.iter().filter(|(_, v)| !v.is_finite()).collect();
    if !nonfinite.is_empty() {
        let list: Vec<&str> = nonfinite.iter().take(5).map(|(n, _)| n.as_str()).collect();
        let _ = write!(s, "; non-finite element forces: {}", list.join(", "));
    } else if !worst.is_empty() {
        worst.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let list: Vec<String> = worst
            .iter()
            .take(3)
            .map(|(n, v)| format!("{n} = {v:.4e} N"))
            .collect();
        let _ = write!(s, "; largest element forces: {}", list.join(", "));
    }
    s
}

/// Streams channel rows to a temporary CSV file beside `channels.csv`, counting and hashing
/// them for the summary. [`ChannelWriter::commit`] renames it into place; dropped uncommitted
/// (an error, a panic), it removes the temporary file.
struct ChannelWriter {
    tmp: PathBuf,
    path: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
    line: String,
    hash: Fnv1a,
    bytes: u64,
    rows: usize,
    committed: bool,
}

impl ChannelWriter {
    fn create(path: &Path, header: &[String]) -> Result<Self, Error> {
        let tmp = temporary_path(path);
        let f = std::fs::File::create(&tmp)
            .map_err(|e| Error::io(format!("cannot write {}", tmp.display()), e))?;
        let mut w = Self {
            tmp,
            path: path.to_path_buf(),
            file: Some(std::io::BufWriter::new(f)),
            line: header.join(","),
            hash: Fnv1a::default(),
            bytes: 0,
            rows: 0,
            committed: false,
        };
        w.line.push('\n');
        w.write_line()
            .map_err(|e| Error::io("cannot write channels", e))?;
        Ok(w)
    }

    fn write_line(&mut self) -> std::io::Result<()> {
        let file = self.file.as_mut().ok_or(std::io::ErrorKind::BrokenPipe)?;
        file.write_all(self.line.as_bytes())?;
        self.hash.update(self.line.as_bytes());
        self.bytes += self.line.len() as u64;
        Ok(())
    }

    fn row(&mut self, t: f64, values: &[f64]) -> std::io::Result<()> {
        self.line.clear();
        push_f64(&mut self.line, t);
        for v in values {
            self.line.push(',');
            push_f64(&mut self.line, *v);
        }
        self.line.push('\n');
        self.write_line()?;
        self.rows += 1;
        Ok(())
    }

    /// Flush the rows to disk (still under the temporary name) and say what was written.
    fn complete(&mut self) -> Result<ChannelsId, Error> {
        let synced = match self.file.take() {
            Some(f) => f
                .into_inner()
                .map_err(std::io::IntoInnerError::into_error)
                .and_then(|f| f.sync_all()),
            None => Ok(()),
        };
        synced.map_err(|e| Error::io(format!("cannot write {}", self.tmp.display()), e))?;
        Ok(ChannelsId {
            rows: self.rows,
            bytes: self.bytes,
            fnv1a64: self.hash.hex(),
        })
    }

    /// Rename the completed file into place.
    fn commit(mut self) -> Result<(), Error> {
        std::fs::rename(&self.tmp, &self.path)
            .map_err(|e| Error::io(format!("cannot write {}", self.path.display()), e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for ChannelWriter {
    fn drop(&mut self) {
        self.file = None;
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Run a model and write `channels.csv` and `summary.json` into `opts.out_dir`.
pub fn run(model: &Model, opts: &RunOptions) -> Result<RunReport, Error> {
    let (y0, equilibrium) = start_state(model)?;
    run_from(model, opts, &y0, equilibrium)
}

/// As [`run`], from a start state already found by [`start_state`] (its equilibrium, if
/// any, goes into the summary).
pub fn run_from(
    model: &Model,
    opts: &RunOptions,
    y0: &[f64],
    equilibrium: Option<Equilibrium>,
) -> Result<RunReport, Error> {
    let st = &model.settings;
    let duration = opts.duration.unwrap_or(st.duration);
    let method = opts.method.unwrap_or(st.method);
    let rtol = opts.rtol.unwrap_or(st.rtol);
    let atol = opts.atol.unwrap_or(st.atol);

    let dt = 1.0 / st.output_rate;
    let nout = (duration / dt + 1e-9).floor() as usize + 1;
    let times: Vec<f64> = (0..nout).map(|k| k as f64 * dt).collect();

    let stop = opts.interrupt.as_deref();
    if stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
        return Err(Error::Interrupted(format!(
            "interrupted before the integration; the results in {} are unchanged",
            opts.out_dir.display()
        )));
    }
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::io(format!("cannot create {}", dir.display()), e))?;
    // the leftovers of runs killed before they could clean up
    remove_stale_temporaries(dir);
    let channels_path = dir.join(results::CHANNELS);
    let summary_path = dir.join(results::SUMMARY);
    let mut header = vec!["time [s]".to_string()];
    header.extend(model.channels.iter().map(crate::model::Channel::header));
    let mut writer = ChannelWriter::create(&channels_path, &header)?;

    let mut settings = SolverSettings {
        rtol,
        atol,
        max_step: st.max_step,
        ..SolverSettings::default()
    };
    if matches!(method, Method::Rk4) {
        // the fixed-step method defaults to a tenth of the output interval
        settings.fixed_step = Some(dt / 10.0);
    }

    let bar = opts.progress.then(|| {
        let b = indicatif::ProgressBar::new((duration * 1000.0).round() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {msg} simulated, {elapsed} elapsed, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });

    let mut ode = ModelOde::new(model);
    let mut values = vec![0.0; model.channels.len()];
    let mut chan_data = model.data();
    let mut io_error: Option<std::io::Error> = None;
    let mut samples = 0;
    let mut last_t = 0.0;
    let mut interrupted = false;
    let result = solvers::integrate(&mut ode, method, 0.0, y0, &times, &settings, &mut |t, y| {
        model.eval_channels(&mut chan_data, t, y, &mut values);
        if let Err(e) = writer.row(t, &values) {
            io_error = Some(e);
            return Control::Stop("cannot write channels".into());
        }
        samples += 1;
        last_t = t;
        if let Some(b) = &bar {
            b.set_position((t * 1000.0).round() as u64);
            b.set_message(format!("{t:.2} s"));
        }
        if stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
            interrupted = true;
            return Control::Stop("interrupted".into());
        }
        Control::Continue
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(e) = io_error {
        // the previous results stay; dropping the writer removes its temporary file
        return Err(Error::io("cannot write channels", e));
    }
    let channels = writer.complete()?;

    let (stats, failure): (Stats, Option<Failure>) = match result {
        Ok(s) => (s, None),
        Err(f) => (f.stats.clone(), Some(f)),
    };
    let status = match &failure {
        None => "completed".to_string(),
        Some(_) if interrupted => "interrupted".to_string(),
        Some(f) => format!("failed: {f}"),
    };
    let mut summary = json!({
        "run_id": results::new_run_id(),
        "channels": channels.to_json(),
        "model": model.name,
        "model_file": model.path.display().to_string(),
        "dof": model.ndof(),
        "states": model.nstates(),
        "integrator": method.name(),
        "rtol": rtol,
        "atol": atol,
        "steps": stats.steps,
        "rejected_steps": stats.rejected_steps,
        "rhs_evaluations": stats.rhs_evaluations,
        "jacobian_evaluations": stats.jacobian_evaluations,
        "factorisations": stats.factorisations,
        "wall_time_s": stats.wall_time_s,
        "simulated_time_s": last_t,
        "requested_duration_s": duration,
        "output_rate_hz": st.output_rate,
        "samples": samples,
        "status": status,
        "jacobian_nonzeros": model.jac_pattern.nnz(),
    });
    if let Some(eq) = &equilibrium {
        summary["static_equilibrium"] = static_summary(model, eq);
    }
    commit_results(dir, writer, summary)?;

    if interrupted {
        return Err(Error::Interrupted(format!(
            "interrupted at t = {last_t:.6} s; the results up to then are in {}",
            dir.display()
        )));
    }
    if let Some(f) = failure {
        let detail = diagnose(model, f.t, &f.y);
        let mut kind = match &f.kind {
            FailureKind::Stopped(r) => format!("stopped: {r}"),
            _ => f.to_string(),
        };
        if let Some(i) = f.worst_component {
            let _ = write!(kind, " ({})", model.state_name(i));
        }
        return Err(Error::Numerical(format!(
            "integration ended at t = {:.6} s ({kind}); {detail}; results up to t = {last_t:.6} s are in {}",
            f.t,
            opts.out_dir.display()
        )));
    }
    Ok(RunReport {
        stats,
        method,
        rtol,
        atol,
        simulated_time: last_t,
        samples,
        equilibrium,
        channels_path,
        summary_path,
    })
}

/// Switch a new result set in (the protocol of [`crate::output::results`]): `summary.json`
/// saying `running` with this process's id, the channels file renamed into place, then
/// `summary.json` with the run's status. A failure before the rename keeps the previous set
/// whole; one after it leaves a `running` summary, read as interrupted once this process ends.
fn commit_results(dir: &Path, writer: ChannelWriter, mut summary: Value) -> Result<(), Error> {
    let path = dir.join(results::SUMMARY);
    let write = |s: &Value| {
        let text = serde_json::to_string_pretty(s).expect("summary serialises");
        write_atomic(&path, format!("{text}\n").as_bytes())
    };
    let status = summary["status"].take();
    summary["status"] = json!("running");
    summary["pid"] = json!(std::process::id());
    write(&summary)?;
    writer.commit()?;
    // the report of the previous results no longer describes these
    let _ = std::fs::remove_file(dir.join("report.md"));
    summary["status"] = status;
    if let Some(m) = summary.as_object_mut() {
        m.remove("pid");
    }
    write(&summary)
}

/// Static element forces and coordinates at the equilibrium, for the summary.
pub fn static_summary(model: &Model, eq: &Equilibrium) -> serde_json::Value {
    let mut forces = serde_json::Map::new();
    for e in &model.elements {
        let mut m = serde_json::Map::new();
        for ch in &e.emitted.channels {
            if ch.is_force() {
                m.insert(
                    ch.name.clone(),
                    json!(model.graph.eval(ch.node, &eq.state, 0.0)),
                );
            }
        }
        forces.insert(e.element.name().to_string(), serde_json::Value::Object(m));
    }
    let mut coords = serde_json::Map::new();
    for (i, d) in model.dofs.iter().enumerate() {
        coords.insert(d.name.clone(), json!(eq.state[i]));
    }
    json!({
        "iterations": eq.iterations,
        "residual": eq.residual,
        "coordinates": coords,
        "element_forces": forces,
    })
}

/// Channel samples of a run kept in memory.
#[derive(Debug, Clone)]
pub struct Samples {
    pub times: Vec<f64>,
    /// One row of channel values per time.
    pub rows: Vec<Vec<f64>>,
    /// The full state at each time.
    pub states: Vec<Vec<f64>>,
    pub stats: Stats,
}

impl Samples {
    /// The values of channel `k` over time.
    pub fn channel(&self, k: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// Integrate from `y0` and keep the channels and states at `times` in memory (for tests,
/// comparisons and analyses; `run` streams to disk instead).
pub fn sample(
    model: &Model,
    y0: &[f64],
    times: &[f64],
    method: Method,
    settings: &SolverSettings,
) -> Result<Samples, Box<Failure>> {
    let mut ode = ModelOde::new(model);
    let mut data = model.data();
    let mut out = Samples {
        times: Vec::with_capacity(times.len()),
        rows: Vec::with_capacity(times.len()),
        states: Vec::with_capacity(times.len()),
        stats: Stats::default(),
    };
    let mut values = vec![0.0; model.channels.len()];
    let stats = solvers::integrate(
        &mut ode,
        method,
        times[0],
        y0,
        times,
        settings,
        &mut |t, y| {
            model.eval_channels(&mut data, t, y, &mut values);
            out.times.push(t);
            out.rows.push(values.clone());
            out.states.push(y.to_vec());
            Control::Continue
        },
    )?;
    out.stats = stats;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compile(text: &str) -> Model {
        let src = crate::diag::SourceFile::new("model.yaml", text.to_string());
        let spec = crate::load::yaml::parse(&src).unwrap_or_else(|e| panic!("{}", e.render()));
        crate::compile::compile(&spec).unwrap_or_else(|e| panic!("{}", e.render()))
    }

    /// A Jacobian entry that is NaN while the residual is finite (here d/dd of sqrt(|d|) at
    /// d = 0, sign(0) / (2 sqrt(0)) = 0 · ∞) used to make the SVD of the Newton step loop for
    /// ever (nalgebra's `svd` has no iteration limit); the search now stops at once and names
    /// the equation and the coordinate.
    #[test]
    fn a_nan_jacobian_in_the_static_equilibrium_is_an_error_not_a_hang() {
        let m = compile(
            "name: m
bodies:
  - name: a
    mass: 100
    free: [z]
elements:
  - {name: s, type: force_law, from: ground, to: a, direction: z, force: \"1e5 * d + 10 * sqrt(abs(d))\"}
",
        );
        let e = static_equilibrium(&m).expect_err("the Jacobian is NaN at d = 0");
        let msg = e.to_string();
        assert!(
            msg.contains("static equilibrium")
                && msg.contains("NaN")
                && msg.contains("with respect to a.z"),
            "{msg}"
        );
    }
}
