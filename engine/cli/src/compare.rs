//! `engine compare`: every integrator at every tolerance against a reference run.
//!
//! Maps the arguments to [`engine::compare::CompareOptions`], prints the library's table and
//! writes `compare.csv`, `compare.json`, `work_precision.svg` and `error_vs_tolerance.svg`.

use std::path::PathBuf;

use clap::Args;
use engine::compare::{self, CompareOptions, Timing};
use engine::diag::{Error, Location};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Model file (.yaml)
    pub model: PathBuf,
    /// Integrators to compare, comma-separated
    #[arg(long, default_value = "bdf,esdirk34,tr-bdf2,dopri5,rk4,gen-alpha")]
    pub integrators: String,
    /// Tolerances: A:B for every decade from A to B, or a comma-separated list
    #[arg(long, default_value = compare::DEFAULT_TOLERANCES)]
    pub tolerances: String,
    /// Channels to measure, comma-separated [default: all channels]
    #[arg(long)]
    pub channels: Option<String>,
    /// Reference run METHOD:TOL (atol = TOL x the model's atol/rtol) [default: bdf:1e-10]
    #[arg(long, value_name = "METHOD:TOL")]
    pub reference: Option<String>,
    /// Simulated duration [s], overriding the model's
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output directory [default: out/<model name>/compare]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Step limit of each compared run (not of the reference); a run that reaches it is
    /// recorded as failed
    #[arg(long)]
    pub max_steps: Option<usize>,
    /// Repeat each run until the repeats add up to this wall time [s]; the median is reported
    #[arg(long, default_value_t = 0.05)]
    pub min_wall_time: f64,
    /// Print nothing on success
    #[arg(long)]
    pub quiet: bool,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

fn bad(msg: String) -> Error {
    Error::input(Location::None, msg)
}

pub fn run(a: &CompareArgs) -> Result<(), Error> {
    let m = engine::pipeline::load_model(&a.model, &a.set)?;
    if let Some(d) = a.duration
        && !(d > 0.0 && d.is_finite())
    {
        return Err(bad(format!(
            "--duration must be a positive number (found {d})"
        )));
    }
    if !(a.min_wall_time >= 0.0 && a.min_wall_time.is_finite()) {
        return Err(bad(format!(
            "--min-wall-time must be a non-negative number (found {})",
            a.min_wall_time
        )));
    }
    if a.max_steps == Some(0) {
        return Err(bad("--max-steps must be at least 1".into()));
    }
    let opts = CompareOptions {
        methods: compare::parse_methods(&a.integrators)?,
        tolerances: compare::parse_tolerances(&a.tolerances)?,
        channels: a.channels.as_deref().map_or_else(Vec::new, |c| {
            c.split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect()
        }),
        reference: a
            .reference
            .as_deref()
            .map(|r| compare::parse_reference(&m, r))
            .transpose()?,
        duration: a.duration,
        max_steps: a.max_steps,
        timing: Timing {
            min_total_s: a.min_wall_time,
            ..Timing::default()
        },
    };
    let out_dir = a.out.clone().unwrap_or_else(|| {
        let stem = a
            .model
            .file_stem()
            .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out").join(stem).join("compare")
    });
    let c = compare::compare(&m, &opts)?;
    let w = c.write(&out_dir)?;
    if !a.quiet {
        print!("{}", c.table());
        println!(
            "results: {}, {}, {} and {}",
            w.csv.display(),
            w.json.display(),
            w.work_precision.display(),
            w.error_vs_tolerance.display()
        );
    }
    Ok(())
}
