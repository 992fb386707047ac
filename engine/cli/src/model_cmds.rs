//! `engine check`, `engine equations` and `engine run`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use engine::diag::Error;
use solvers::Method;

/// Load a model file of any supported format with its parameter overrides `name=value`,
/// without compiling it.
pub fn load_spec(path: &Path, set: &[String]) -> Result<engine::spec::Spec, Error> {
    let mut spec = engine::load::load_model(path)?;
    for s in set {
        let Some((name, value)) = s.split_once('=') else {
            return Err(Error::input(
                engine::diag::Location::None,
                format!("--set expects name=value, found '{s}'"),
            ));
        };
        spec.set_parameter(name.trim(), value.trim())?;
    }
    Ok(spec)
}

/// Load and compile a model file of any supported format, with parameter overrides
/// `name=value`.
pub fn load(path: &Path, set: &[String]) -> Result<engine::model::Model, Error> {
    engine::compile::compile(&load_spec(path, set)?)
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Model file (.yaml, .yml, .vdl or .urdf)
    pub model: PathBuf,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

pub fn check(a: &CheckArgs) -> Result<(), Error> {
    let m = load(&a.model, &a.set)?;
    print!("{}", engine::describe::check_text(&m));
    Ok(())
}

#[derive(Args, Debug)]
pub struct EquationsArgs {
    /// Model file (.yaml, .yml, .vdl or .urdf)
    pub model: PathBuf,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

pub fn equations(a: &EquationsArgs) -> Result<(), Error> {
    let m = load(&a.model, &a.set)?;
    print!("{}", engine::describe::equations_text(&m));
    Ok(())
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Model file (.yaml, .yml, .vdl or .urdf)
    pub model: PathBuf,
    /// Output directory [default: out/<model name>]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Simulated duration [s], overriding the model's
    #[arg(long)]
    pub duration: Option<f64>,
    /// Integration method: bdf, esdirk34, tr-bdf2, dopri5, rk4, gen-alpha
    #[arg(long)]
    pub integrator: Option<String>,
    /// Relative tolerance
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance
    #[arg(long)]
    pub atol: Option<f64>,
    /// No progress bar and no summary on the terminal
    #[arg(long)]
    pub quiet: bool,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

pub fn parse_method(name: &str) -> Result<Method, Error> {
    Method::parse(name).ok_or_else(|| {
        Error::input(
            engine::diag::Location::None,
            format!(
                "unknown integrator '{name}' (expected one of {})",
                Method::NAMES.join(", ")
            ),
        )
    })
}

fn positive(v: Option<f64>, what: &str) -> Result<Option<f64>, Error> {
    match v {
        Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::input(
            engine::diag::Location::None,
            format!("--{what} must be a positive number (found {x})"),
        )),
        other => Ok(other),
    }
}

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let spec = load_spec(&a.model, &a.set)?;
    let m = engine::compile::compile(&spec)?;
    let stem = a
        .model
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let out_dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(stem));
    let opts = engine::simulate::RunOptions {
        out_dir: out_dir.clone(),
        duration: positive(a.duration, "duration")?,
        method: a.integrator.as_deref().map(parse_method).transpose()?,
        rtol: positive(a.rtol, "rtol")?,
        atol: positive(a.atol, "atol")?,
        progress: !a.quiet && std::io::stderr().is_terminal(),
    };
    let r = match engine::simulate::run(&m, &opts) {
        Ok(r) => r,
        Err(e @ Error::Numerical(_)) => {
            // the results written until the failure are kept: analyse and plot them too
            let msg = e.to_string();
            if out_dir.join("channels.csv").is_file() {
                match engine::postprocess::post_process(
                    &m,
                    engine::postprocess::RunEnd::Failed(&msg),
                    &out_dir,
                    None,
                ) {
                    Ok(Some(pp)) if !a.quiet => {
                        eprintln!("report of the partial run: {}", pp.report_path.display());
                    }
                    Ok(_) => {}
                    Err(pe) => eprintln!("post-processing of the partial run failed: {pe}"),
                }
            }
            return Err(e);
        }
        Err(e) => return Err(e),
    };
    if !a.quiet {
        let rt = if r.stats.wall_time_s > 0.0 {
            r.simulated_time / r.stats.wall_time_s
        } else {
            f64::INFINITY
        };
        println!(
            "{}: {} degrees of freedom, {} (rtol {:e}, atol {:e}): {} steps ({} rejected), {} rhs and {} Jacobian evaluations",
            m.name,
            m.ndof(),
            r.method,
            r.rtol,
            r.atol,
            r.stats.steps,
            r.stats.rejected_steps,
            r.stats.rhs_evaluations,
            r.stats.jacobian_evaluations
        );
        println!(
            "simulated {:.3} s in {:.3} s of integration ({rt:.0}x real time); {} samples",
            r.simulated_time, r.stats.wall_time_s, r.samples
        );
        if let Some(eq) = &r.equilibrium {
            println!(
                "static equilibrium in {} Newton iterations (residual {:.1e})",
                eq.iterations, eq.residual
            );
        }
        println!(
            "results: {} and {}",
            r.channels_path.display(),
            r.summary_path.display()
        );
    }
    let modes = if engine::postprocess::effective_config(&m).is_some() {
        Some(linear_modes_section(spec, &out_dir))
    } else {
        None
    };
    if let Some(pp) = engine::postprocess::post_process(
        &m,
        engine::postprocess::RunEnd::Completed(&r),
        &out_dir,
        modes.as_deref(),
    )? && !a.quiet
    {
        crate::analyze::print_results(&pp.results);
        println!(
            "post-processing in {:.3} s: {} files, report {}",
            pp.wall_time_s,
            pp.files.len(),
            pp.report_path.display()
        );
    }
    Ok(())
}

/// The report's modes section: the model linearised at its static equilibrium on the ideal
/// tangent track, as `engine stability` does (the track's irregularities would move the
/// equilibrium off centre), with `modes.csv` written beside the results. A model that cannot
/// be linearised gets a note instead: the run itself has succeeded.
fn linear_modes_section(mut spec: engine::spec::Spec, out_dir: &Path) -> String {
    let modes = (|| -> Result<_, Error> {
        let without_track = spec.track.take().is_some();
        let model = engine::compile::compile(&spec)?;
        let lin = engine::stability::linearise(&model)?;
        let modes = engine::stability::modes_of(&lin)?;
        engine::output::write_atomic(
            &out_dir.join("modes.csv"),
            crate::stability::modes_csv(&modes).as_bytes(),
        )?;
        Ok((modes, without_track, model.speed))
    })();
    match modes {
        Ok((modes, without_track, speed)) => format!(
            "## Linear modes\n\nEigenvalues of the Jacobian at the static equilibrium at {:.1} \
             km/h{} (`engine stability` for a speed sweep and the critical speed; also `modes.csv`):\n\n{}\n",
            speed * 3.6,
            if without_track {
                ", on the ideal tangent track (the irregularities left out)"
            } else {
                ""
            },
            engine::analysis::report::modes_table(&modes, 0.1, 4)
        ),
        Err(e) => format!("## Linear modes\n\nNot computed: {e}\n\n"),
    }
}
