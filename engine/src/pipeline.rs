//! `engine run` end to end, as named stages: load → compile → equilibrium → integrate →
//! analyse → linear modes → report.
//!
//! [`run_model`] is the one entry point the command calls: it loads the model file with its
//! parameter overrides, compiles it once, finds the start state, integrates (streaming
//! `channels.csv`, writing `summary.json`), applies the model's `analysis:` section, adds
//! the linear modes of the same compiled model on the ideal track
//! ([`crate::model::Model::on_ideal_track`]) and writes `report.md`. The result names the
//! files written and times every stage. [`load_spec`] and [`load_model`] are the loaders
//! the other model commands share.
//!
//! What it does not do: print anything (the command prints what it returns), or any of the
//! stages' work itself ([`crate::simulate`], [`crate::postprocess`], [`crate::stability`]).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::diag::{Error, Location};
use crate::model::Model;
use crate::postprocess::{self, PostProcessed, RunEnd};
use crate::simulate::{self, RunReport};
use crate::spec::Spec;
use crate::stability;

/// Load a model file of any supported format with its parameter overrides `name=value`,
/// without compiling it.
pub fn load_spec(path: &Path, set: &[String]) -> Result<Spec, Error> {
    let mut spec = crate::load::load_model(path)?;
    for s in set {
        let Some((name, value)) = s.split_once('=') else {
            return Err(Error::input(
                Location::None,
                format!("--set expects name=value, found '{s}'"),
            ));
        };
        spec.set_parameter(name.trim(), value.trim())?;
    }
    Ok(spec)
}

/// Load and compile a model file of any supported format, with parameter overrides
/// `name=value`.
pub fn load_model(path: &Path, set: &[String]) -> Result<Model, Error> {
    let mut model = crate::compile::compile(&load_spec(path, set)?)?;
    let rolling = crate::rolling::static_creep_warnings(&model);
    model.warnings.extend(rolling);
    Ok(model)
}

/// The default output directory of a model file: `out/<file stem>`.
pub fn default_out_dir(model_file: &Path) -> PathBuf {
    let stem = model_file
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}

/// A stage of [`run_model`], in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Load,
    Compile,
    Equilibrium,
    Integrate,
    Analyse,
    LinearModes,
    Report,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Load => "load",
            Stage::Compile => "compile",
            Stage::Equilibrium => "equilibrium",
            Stage::Integrate => "integrate",
            Stage::Analyse => "analyse",
            Stage::LinearModes => "linear modes",
            Stage::Report => "report",
        }
    }
}

/// The wall time of one stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageTime {
    pub stage: Stage,
    pub wall_time_s: f64,
}

#[derive(Debug, Default)]
struct Stages(Vec<StageTime>);

impl Stages {
    fn time<T>(&mut self, stage: Stage, f: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let r = f();
        self.0.push(StageTime {
            stage,
            wall_time_s: t0.elapsed().as_secs_f64(),
        });
        r
    }
}

/// What to run: the model file, its overrides and the options of `engine run` (each `None`
/// keeps the model's setting).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Model file (.yaml, .yml, .vdl or .urdf).
    pub model: PathBuf,
    /// Parameter overrides `name=value`.
    pub set: Vec<String>,
    /// Output directory [default: [`default_out_dir`]].
    pub out_dir: Option<PathBuf>,
    /// Simulated duration [s].
    pub duration: Option<f64>,
    /// Integrator name (see [`solvers::Method::NAMES`]).
    pub integrator: Option<String>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    /// Show a progress bar on the terminal.
    pub progress: bool,
    /// Set (by a signal handler) to stop the run: see [`simulate::RunOptions::interrupt`].
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// What a completed [`run_model`] produced.
#[derive(Debug)]
pub struct RunOutcome {
    /// The compiled model.
    pub model: Model,
    pub out_dir: PathBuf,
    /// The integration: statistics, `channels.csv` and `summary.json`.
    pub run: RunReport,
    /// The analysis and `report.md` (`None` when the model has no `analysis:` section).
    pub post: Option<PostProcessed>,
    /// `modes.csv`, when the linear modes were computed.
    pub modes_path: Option<PathBuf>,
    /// Every stage run, in order, with its wall time.
    pub stages: Vec<StageTime>,
    /// How many times the model was compiled (one).
    pub compilations: usize,
}

impl RunOutcome {
    /// `report.md`, when the model has an `analysis:` section.
    pub fn report_path(&self) -> Option<&Path> {
        self.post.as_ref().map(|p| p.report_path.as_path())
    }
}

/// A [`run_model`] that failed.
#[derive(Debug)]
pub struct RunFailure {
    pub error: Error,
    /// The stages run, the failed one last.
    pub stages: Vec<StageTime>,
    /// When the simulation failed numerically with results written: the report of the
    /// partial run, or why post-processing it failed (`None` without an `analysis:` section).
    pub partial_report: Option<Result<PathBuf, Error>>,
    /// The model's plausibility warnings, when it compiled.
    pub warnings: Vec<crate::diag::Diagnostic>,
}

impl From<RunFailure> for Error {
    fn from(f: RunFailure) -> Self {
        f.error
    }
}

fn positive(v: Option<f64>, what: &str) -> Result<Option<f64>, Error> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::input(
            Location::None,
            format!("--{what} must be a positive number (found {x})"),
        )),
        other => Ok(other),
    }
}

pub use crate::ode::parse_method;

impl RunOptions {
    fn simulate_options(&self, out_dir: &Path) -> Result<simulate::RunOptions, Error> {
        Ok(simulate::RunOptions {
            out_dir: out_dir.to_path_buf(),
            duration: positive(self.duration, "duration")?,
            method: self.integrator.as_deref().map(parse_method).transpose()?,
            rtol: positive(self.rtol, "rtol")?,
            atol: positive(self.atol, "atol")?,
            progress: self.progress,
            interrupt: self.interrupt.clone(),
        })
    }
}

/// Run a model file end to end (see the module documentation).
///
/// A numerical failure of the simulation keeps the results written until then: they are
/// analysed and reported too ([`RunFailure::partial_report`]) before the error is returned.
pub fn run_model(opts: &RunOptions) -> Result<RunOutcome, RunFailure> {
    let compilations_before = crate::compile::compilations_on_this_thread();
    let mut stages = Stages::default();
    let mut warnings = Vec::new();
    macro_rules! fail {
        ($e:expr) => {
            RunFailure {
                error: $e,
                stages: std::mem::take(&mut stages.0),
                partial_report: None,
                warnings: std::mem::take(&mut warnings),
            }
        };
    }
    let spec = stages
        .time(Stage::Load, || load_spec(&opts.model, &opts.set))
        .map_err(|e| fail!(e))?;
    let mut model = stages
        .time(Stage::Compile, || crate::compile::compile(&spec))
        .map_err(|e| fail!(e))?;
    let rolling = crate::rolling::static_creep_warnings(&model);
    model.warnings.extend(rolling);
    warnings.clone_from(&model.warnings);
    drop(spec);
    let out_dir = opts
        .out_dir
        .clone()
        .unwrap_or_else(|| default_out_dir(&opts.model));
    let sim = opts.simulate_options(&out_dir).map_err(|e| fail!(e))?;
    if let Some(d) = sim.duration {
        crate::model::check_output_rows(d, model.settings.output_rate)
            .map_err(|m| fail!(Error::input(Location::None, format!("--duration: {m}"))))?;
    }
    let simulated = stages
        .time(Stage::Equilibrium, || simulate::start_state(&model))
        .and_then(|(y0, eq)| {
            stages.time(Stage::Integrate, || {
                simulate::run_from(&model, &sim, &y0, eq)
            })
        });
    let run = match simulated {
        Ok(r) => r,
        Err(e @ Error::Numerical(_)) => {
            // the results written until the failure are kept: analyse and plot them too
            let msg = e.to_string();
            let partial_report = if out_dir.join("channels.csv").is_file() {
                report_partial(&model, &msg, &out_dir, &mut stages)
            } else {
                None
            };
            return Err(RunFailure {
                error: e,
                stages: stages.0,
                partial_report,
                warnings,
            });
        }
        Err(e) => return Err(fail!(e)),
    };
    if sim
        .interrupt
        .as_ref()
        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
    {
        return Err(fail!(Error::Interrupted(format!(
            "interrupted after the integration: the results in {} are complete, the report was not written",
            out_dir.display()
        ))));
    }
    let analysed = stages
        .time(Stage::Analyse, || postprocess::analyse(&model, &out_dir))
        .map_err(|e| fail!(e))?;
    let mut modes_path = None;
    let post = match analysed {
        None => None,
        Some(analysed) => {
            let section = stages.time(Stage::LinearModes, || {
                linear_modes_section(&model, &out_dir, &mut modes_path)
            });
            let written = stages.time(Stage::Report, || {
                postprocess::write_report(
                    &model,
                    RunEnd::Completed(&run),
                    &out_dir,
                    analysed,
                    Some(&section),
                )
            });
            Some(written.map_err(|e| fail!(e))?)
        }
    };
    Ok(RunOutcome {
        model,
        out_dir,
        run,
        post,
        modes_path,
        stages: stages.0,
        compilations: crate::compile::compilations_on_this_thread() - compilations_before,
    })
}

/// Analyse and report a run that stopped early with message `msg`.
fn report_partial(
    model: &Model,
    msg: &str,
    out_dir: &Path,
    stages: &mut Stages,
) -> Option<Result<PathBuf, Error>> {
    let analysed = match stages.time(Stage::Analyse, || postprocess::analyse(model, out_dir)) {
        Ok(a) => a?,
        Err(e) => return Some(Err(e)),
    };
    Some(
        stages
            .time(Stage::Report, || {
                postprocess::write_report(model, RunEnd::Failed(msg), out_dir, analysed, None)
            })
            .map(|p| p.report_path),
    )
}

/// The report's modes section: the model linearised at its static equilibrium on the ideal
/// tangent track, as `engine stability` does (the track's irregularities would move the
/// equilibrium off centre), with `modes.csv` written beside the results. A model that cannot
/// be linearised gets a note instead: the run itself has succeeded.
fn linear_modes_section(model: &Model, out_dir: &Path, modes_path: &mut Option<PathBuf>) -> String {
    let modes = (|| -> Result<_, Error> {
        let lm = stability::linear_modes(model)?;
        let path = out_dir.join("modes.csv");
        crate::output::write_atomic(&path, stability::modes_csv(&lm.modes).as_bytes())?;
        *modes_path = Some(path);
        Ok(lm)
    })();
    match modes {
        Ok(lm) => {
            format!(
                "## Linear modes\n\nEigenvalues of the Jacobian at the static equilibrium at {:.1} \
             km/h{} (`engine stability` for a speed sweep and the critical speed; also `modes.csv`):\n\n{}\n",
                model.speed * 3.6,
                if lm.without_track {
                    ", on the ideal tangent track (the irregularities left out)"
                } else {
                    ""
                },
                crate::analysis::report::modes_table(&lm.modes, 0.1, 4)
            ) + &model
                .linearisation_notes()
                .iter()
                .fold(String::new(), |mut s, n| {
                    s.push_str("Note: ");
                    s.push_str(n);
                    s.push_str(".\n\n");
                    s
                })
        }
        Err(e) => format!("## Linear modes\n\nNot computed: {e}\n\n"),
    }
}
