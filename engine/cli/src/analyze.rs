//! `engine analyze RESULTS_DIR`: post-process a results directory (PSD and peaks, comfort,
//! safety) and write the tables, plots and report section next to the results.

use std::path::{Path, PathBuf};

use clap::Args;
use engine::analysis::{AnalysisConfig, Channels, analyze, report};
use engine::diag::{Error, Location};
use engine::output::results::{self, SetState};

/// Post-process a results directory: PSDs with peaks, ride comfort, running safety.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Directory holding `channels.csv` (written by `engine run`).
    pub results_dir: PathBuf,
    /// Analysis configuration (JSON or YAML). Default: `analysis.yaml`, `analysis.yml` or
    /// `analysis.json` in RESULTS_DIR if present, else the built-in defaults.
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// Where to write the outputs (default: RESULTS_DIR).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Channels to analyse, comma-separated (overrides the configuration).
    #[arg(long, value_delimiter = ',')]
    pub channels: Option<Vec<String>>,
    /// Low-pass cut-off before the PSD [Hz] (overrides the configuration).
    #[arg(long, conflicts_with = "no_lowpass")]
    pub lowpass: Option<f64>,
    /// Do not low-pass before the PSD.
    #[arg(long)]
    pub no_lowpass: bool,
    /// Lower frequency limit of the peak search [Hz].
    #[arg(long)]
    pub peak_min: Option<f64>,
    /// Welch segment length [s].
    #[arg(long)]
    pub segment: Option<f64>,
}

fn default_config(dir: &Path) -> Option<PathBuf> {
    ["analysis.yaml", "analysis.yml", "analysis.json"]
        .iter()
        .map(|n| dir.join(n))
        .find(|p| p.is_file())
}

pub fn run(args: &AnalyzeArgs) -> Result<(), Error> {
    let dir = &args.results_dir;
    if !dir.is_dir() {
        return Err(Error::input(
            Location::file(dir),
            "results directory does not exist",
        ));
    }
    let config_path = args.config.clone().or_else(|| default_config(dir));
    let mut cfg = match &config_path {
        Some(p) => AnalysisConfig::read(p)?,
        None => AnalysisConfig::default(),
    };
    if let Some(c) = &args.channels {
        cfg.channels.clone_from(c);
    }
    if let Some(f) = args.lowpass {
        cfg.lowpass_hz = Some(f);
    }
    if args.no_lowpass {
        cfg.lowpass_hz = None;
    }
    if let Some(f) = args.peak_min {
        cfg.peak_min_hz = f;
    }
    if let Some(s) = args.segment {
        cfg.psd.segment_s = s;
    }
    // a set still being written, or channels that are not the summary's, are refused; the
    // rows of a run that stopped early are valid data (the run analyses them itself)
    if let SetState::Stopped { status, .. } = results::inspect(dir)? {
        eprintln!(
            "warning: {}: the run did not complete (status {status}); analysing the rows it wrote",
            dir.join(results::SUMMARY).display()
        );
    }
    let channels = Channels::read(&dir.join(results::CHANNELS))?;
    // a channel the configuration file names is reported there
    if let Some(p) = &config_path
        && args.channels.is_none()
    {
        cfg.check_channels(p, &channels)?;
    }
    let res = analyze(&channels, &cfg)?;
    let out = args.out.as_deref().unwrap_or(dir);
    // the sections `engine run` wrote about the model and the run are kept
    let preamble = std::fs::read_to_string(dir.join(engine::postprocess::RUN_REPORT))
        .unwrap_or_else(|_| "# Post-processing report\n\n".to_string());
    let files = report::write_outputs(out, &channels, &res, &cfg, &preamble)?;
    print_results(&res);
    println!("wrote {} files to {}", files.len(), out.display());
    Ok(())
}

/// Print the peaks, comfort, safety and reference comparison of an analysis.
pub fn print_results(res: &engine::analysis::AnalysisResults) {
    for s in &res.spectra {
        let peaks: Vec<String> = s
            .peaks
            .iter()
            .map(|p| format!("{:.2}", p.frequency))
            .collect();
        println!(
            "{:<32} peaks above {} Hz: {} Hz",
            s.name,
            s.peak_min_hz,
            peaks.join(", ")
        );
    }
    for c in &res.comfort {
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}"));
        println!(
            "{:<32} Wz lateral {}  Wz vertical {}  N_MV {:.2}",
            c.point,
            opt(c.wz_lateral),
            opt(c.wz_vertical),
            c.mean.n_mv
        );
    }
    for a in &res.safety {
        println!(
            "{:<32} Y/Q {:.3} (Nadal {:.3})  ΣY {:.1} kN (Prud'homme {:.1} kN)  ΔQ/Q0 {:.3}",
            a.label,
            a.yq_max(),
            a.nadal,
            a.sum_y.max_abs() / 1e3,
            a.prudhomme / 1e3,
            a.unloading_max()
        );
    }
    for r in &res.references {
        for ((name, v), d) in r.values.iter().zip(r.relative_differences()) {
            println!(
                "{:<32} peak {} Hz vs {name} {v:.2} Hz ({})",
                r.label,
                r.model_hz.map_or("-".into(), |m| format!("{m:.2}")),
                d.map_or(String::new(), |d| format!("{:+.1} %", 100.0 * d))
            );
        }
    }
    for n in &res.notes {
        println!("note: {n}");
    }
}
