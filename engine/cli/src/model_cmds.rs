//! `engine check`, `engine equations` and `engine run`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use clap::Args;
use engine::diag::Error;
use signal_hook::consts::{SIGINT, SIGTERM};

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Model file (.yaml, .yml, .vdl or .urdf)
    pub model: PathBuf,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

pub fn check(a: &CheckArgs) -> Result<(), Error> {
    let m = engine::pipeline::load_model(&a.model, &a.set)?;
    print!("{}", engine::describe::check_text(&m));
    print_warnings(&m.warnings);
    Ok(())
}

/// Plausibility warnings on stderr, `file:line:col: warning: message`.
fn print_warnings(warnings: &[engine::diag::Diagnostic]) {
    for w in warnings {
        match w.location.prefix() {
            Some(p) => eprintln!("{p}: warning: {}", w.message),
            None => eprintln!("warning: {}", w.message),
        }
    }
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
    let m = engine::pipeline::load_model(&a.model, &a.set)?;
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
    /// Rerun at a tenth of the tolerances and report the change of every analysis figure
    /// (accuracy.md beside the report)
    #[arg(long)]
    pub check_accuracy: bool,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// A flag set by Ctrl-C or SIGTERM, which the run checks at every output time. A second
/// signal ends the process at once (exit code 130), for a run stuck where it does not check.
fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [SIGINT, SIGTERM] {
        // the shutdown goes first: on the first signal the flag is not yet set
        let ok = signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag))
            .and_then(|_| signal_hook::flag::register(sig, Arc::clone(&flag)));
        if let Err(e) = ok {
            eprintln!("warning: Ctrl-C will end the run without its summary: {e}");
        }
    }
    flag
}

pub fn run(a: &RunArgs) -> Result<(), Error> {
    let opts = engine::pipeline::RunOptions {
        model: a.model.clone(),
        set: a.set.clone(),
        out_dir: a.out.clone(),
        duration: a.duration,
        integrator: a.integrator.clone(),
        rtol: a.rtol,
        atol: a.atol,
        progress: !a.quiet && std::io::stderr().is_terminal(),
        interrupt: Some(interrupt_flag()),
    };
    let o = match engine::pipeline::run_model(&opts) {
        Ok(o) => o,
        Err(f) => {
            print_warnings(&f.warnings);
            match &f.partial_report {
                Some(Ok(report)) if !a.quiet => {
                    eprintln!("report of the partial run: {}", report.display());
                }
                Some(Err(pe)) => eprintln!("post-processing of the partial run failed: {pe}"),
                _ => {}
            }
            return Err(f.error);
        }
    };
    print_warnings(&o.model.warnings);
    let accuracy = if a.check_accuracy {
        Some(engine::accuracy::check_accuracy(&opts, &o)?)
    } else {
        None
    };
    if a.quiet {
        return Ok(());
    }
    let (m, r) = (&o.model, &o.run);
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
    if let Some(pp) = &o.post {
        crate::analyze::print_results(&pp.results);
        println!(
            "post-processing in {:.3} s: {} files",
            pp.wall_time_s,
            pp.files.len()
        );
        println!("report: {}", pp.report_path.display());
    }
    if let Some(c) = accuracy {
        let [(r, at), (r2, at2)] = c.tolerances;
        let e = engine::accuracy::short_e;
        println!(
            "\ntolerance check: the run (rtol {}, atol {}) against a rerun at rtol {}, atol {}:\n",
            e(r),
            e(at),
            e(r2),
            e(at2)
        );
        print!("{}", c.table());
        let sensitive = c.sensitive();
        if sensitive.is_empty() {
            println!(
                "every figure changes by at most {} %",
                engine::accuracy::SENSITIVE_PERCENT
            );
        } else {
            println!(
                "{} of {} figures change by more than {} %: tighten --rtol/--atol for them",
                sensitive.len(),
                c.rows.len(),
                engine::accuracy::SENSITIVE_PERCENT
            );
        }
        println!("tolerance check: {}", c.report_path.display());
    }
    Ok(())
}
