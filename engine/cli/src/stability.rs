//! `engine stability`: modes at the model's speed, a speed sweep with the linear critical
//! speed, and optionally a nonlinear critical speed from a run stepped down in speed. The study
//! is the library's (`engine::stability_study`); this maps the flags and prints.

use std::path::PathBuf;

use clap::Args;
use engine::diag::Error;
use engine::stability_study::{StudyOptions, run_study};

#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// Model file (.yaml)
    pub model: PathBuf,
    /// Speeds of the sweep [km/h]: start:step:end, a,b,c or one value
    #[arg(long, default_value = "50:10:300")]
    pub speeds: String,
    /// Oscillatory modes below this damped frequency are not candidates for hunting [Hz]
    #[arg(long, default_value_t = 0.1)]
    pub min_frequency: f64,
    /// Output directory [default: out/<model name>/stability]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a model parameter: --set name=value (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Nonlinear critical speed: run stepped down through these speeds [km/h] (lo:step:hi,
    /// run from hi to lo), the first from the model's start state (its `initial:` offsets),
    /// each further one from the last state of the previous one
    #[arg(long)]
    pub ramp: Option<String>,
    /// Simulated time per ramp speed [s]
    #[arg(long, default_value_t = 8.0)]
    pub dwell: f64,
    /// Coordinate measured in the ramp [default: the first lateral coordinate, `<body>.y`]
    #[arg(long)]
    pub coordinate: Option<String>,
    /// Amplitude below which the oscillation has collapsed [m or rad]
    #[arg(long, default_value_t = 1e-3)]
    pub threshold: f64,
}

pub fn run(a: &StabilityArgs) -> Result<(), Error> {
    let o = StudyOptions {
        model: a.model.clone(),
        set: a.set.clone(),
        speeds: a.speeds.clone(),
        min_frequency: a.min_frequency,
        out: a.out.clone(),
        ramp: a.ramp.clone(),
        dwell: a.dwell,
        coordinate: a.coordinate.clone(),
        threshold: a.threshold,
    };
    run_study(&o, &mut |text| print!("{text}"))?;
    Ok(())
}
