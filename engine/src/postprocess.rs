//! Post-processing after `engine run`: the model's `analysis:` section applied to the run's
//! `channels.csv`, written next to it with a `report.md` that begins with the model summary
//! and the run statistics.
//!
//! What it does not do: compute any analysis itself ([`crate::analysis`] does), or run the
//! simulation ([`crate::simulate`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::analysis::{AnalysisConfig, AnalysisResults, Channels, analyze, report};
use crate::diag::Error;
use crate::model::{CoordKind, Model};
use crate::output::write_atomic;
use crate::simulate::RunReport;

/// What post-processing produced.
#[derive(Debug)]
pub struct PostProcessed {
    pub results: AnalysisResults,
    pub files: Vec<PathBuf>,
    pub report_path: PathBuf,
    /// Wall time of reading, analysing and writing [s].
    pub wall_time_s: f64,
}

/// The configuration as the run uses it: the model's section, with the running speed filled in
/// for the safety evaluation's travelled distance when the section gives neither, for the
/// time plots' distance axis, and the flange clearance of each wheel–rail contact's wheelset
/// for the channels of its lateral displacement (`<wheelset>.y`, `<contact>.y_rel`) that
/// the section does not give.
pub fn effective_config(model: &Model) -> Option<AnalysisConfig> {
    let mut cfg = model.analysis.clone()?;
    if let Some(s) = &mut cfg.safety
        && s.distance_channel.is_none()
        && s.speed.is_none()
    {
        s.speed = Some(model.speed);
    }
    if cfg.speed.is_none() && model.speed > 0.0 && model.speed.is_finite() {
        cfg.speed = Some(model.speed);
    }
    for e in &model.elements {
        let Some((ws, clearance)) = e.element.flange_clearance() else {
            continue;
        };
        let body = model.bodies.iter().find(|b| b.id == ws).map(|b| &b.name);
        let names = [
            body.map(|b| format!("{b}.y")),
            Some(format!("{}.y_rel", e.element.name())),
        ];
        for n in names.into_iter().flatten() {
            if model.channels.iter().any(|c| c.name == n) {
                cfg.flange_clearance.entry(n).or_insert(clearance);
            }
        }
    }
    Some(cfg)
}

/// How the run ended: its statistics, or the message of the failure that stopped it.
#[derive(Debug, Clone, Copy)]
pub enum RunEnd<'a> {
    Completed(&'a RunReport),
    Failed(&'a str),
}

/// Markdown: model summary and run statistics.
pub fn run_preamble(model: &Model, end: RunEnd<'_>) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# {} — simulation report\n", model.name);
    if let Some(d) = &model.description {
        let _ = writeln!(md, "{}\n", d.trim());
    }
    let _ = writeln!(md, "## Model\n");
    let free = model.dofs.len();
    let prescribed = model
        .bodies
        .iter()
        .flat_map(|b| b.coords.iter())
        .filter(|c| matches!(c, CoordKind::Prescribed { .. }))
        .count();
    let _ = writeln!(
        md,
        "- file: `{}`\n- {} bodies, {free} degrees of freedom, {prescribed} prescribed coordinates, {} internal states, {} force elements\n- speed {:.3} m/s ({:.1} km/h), gravity {} m/s²\n",
        model.path.display(),
        model.bodies.len(),
        model.internal.len(),
        model.elements.len(),
        model.speed,
        model.speed * 3.6,
        model.gravity
    );
    let mut rows = Vec::new();
    for b in &model.bodies {
        let coords: Vec<&str> = model
            .dofs
            .iter()
            .filter(|d| d.body == b.id)
            .map(|d| d.coord.name())
            .collect();
        rows.push(vec![
            b.name.clone(),
            format!("{}", b.mass),
            if coords.is_empty() {
                "—".to_string()
            } else {
                coords.join(", ")
            },
        ]);
    }
    md.push_str(&report::markdown_table(
        &["body", "mass [kg]", "degrees of freedom"],
        &rows,
    ));
    md.push('\n');
    let _ = writeln!(md, "## Run\n");
    let run = match end {
        RunEnd::Completed(r) => r,
        RunEnd::Failed(msg) => {
            let _ = writeln!(
                md,
                "**The run stopped early**; the analyses below cover the results written until then.\n\n```text\n{}\n```\n",
                msg.trim()
            );
            return md;
        }
    };
    let s = &run.stats;
    let rt = if s.wall_time_s > 0.0 {
        run.simulated_time / s.wall_time_s
    } else {
        f64::INFINITY
    };
    let _ = writeln!(
        md,
        "- integrator {} (rtol {:e}, atol {:e}): {} steps ({} rejected), {} rhs and {} Jacobian evaluations, {} factorisations\n- simulated {:.3} s in {:.3} s of integration ({rt:.0}× real time); {} samples",
        run.method,
        run.rtol,
        run.atol,
        s.steps,
        s.rejected_steps,
        s.rhs_evaluations,
        s.jacobian_evaluations,
        s.factorisations,
        run.simulated_time,
        s.wall_time_s,
        run.samples
    );
    if let Some(eq) = &run.equilibrium {
        let _ = writeln!(
            md,
            "- static equilibrium in {} Newton iterations (residual {:.1e})",
            eq.iterations, eq.residual
        );
    }
    md.push('\n');
    md
}

/// The file of a results directory holding the run's sections of `report.md`.
pub const RUN_REPORT: &str = "report_run.md";

/// A run's results analysed, before the report is written.
#[derive(Debug)]
pub struct Analysed {
    pub config: AnalysisConfig,
    pub channels: Channels,
    pub results: AnalysisResults,
    /// Wall time of reading and analysing [s].
    pub wall_time_s: f64,
}

/// Read the `channels.csv` written in `out_dir` and apply the model's analysis to it;
/// `None` when the model has no `analysis:` section.
pub fn analyse(model: &Model, out_dir: &Path) -> Result<Option<Analysed>, Error> {
    let Some(config) = effective_config(model) else {
        return Ok(None);
    };
    let t0 = Instant::now();
    let channels = Channels::read(&out_dir.join("channels.csv"))?;
    let results = analyze(&channels, &config)?;
    Ok(Some(Analysed {
        config,
        channels,
        results,
        wall_time_s: t0.elapsed().as_secs_f64(),
    }))
}

/// Write an analysis next to the run's results in `out_dir`: `analysis.json`,
/// [`RUN_REPORT`], the tables and figures and `report.md`. `extra_markdown` goes into the
/// report after the run statistics (`engine run` puts the linear modes there).
pub fn write_report(
    model: &Model,
    end: RunEnd<'_>,
    out_dir: &Path,
    analysed: Analysed,
    extra_markdown: Option<&str>,
) -> Result<PostProcessed, Error> {
    let t0 = Instant::now();
    let Analysed {
        config: cfg,
        channels,
        results,
        wall_time_s,
    } = analysed;
    // the configuration beside the results, so that `engine analyze DIR` repeats the analysis
    let json = serde_json::to_string_pretty(&cfg).expect("the configuration serialises");
    let cfg_path = out_dir.join("analysis.json");
    write_atomic(&cfg_path, json.as_bytes())?;
    // the run's part of the report (model, run statistics, modes) beside the results too, so
    // that `engine analyze DIR` rewrites the analysis sections and keeps it
    let preamble = run_preamble(model, end) + extra_markdown.unwrap_or("");
    let preamble_path = out_dir.join(RUN_REPORT);
    write_atomic(&preamble_path, preamble.as_bytes())?;
    let mut files = vec![cfg_path, preamble_path];
    files.extend(report::write_outputs(
        out_dir, &channels, &results, &cfg, &preamble,
    )?);
    Ok(PostProcessed {
        results,
        files,
        report_path: out_dir.join("report.md"),
        wall_time_s: wall_time_s + t0.elapsed().as_secs_f64(),
    })
}

/// Apply the model's analysis to the run written in `out_dir` (completed, or stopped early
/// with its results kept) and write the report ([`analyse`], then [`write_report`]); `None`
/// when the model has no `analysis:` section.
pub fn post_process(
    model: &Model,
    end: RunEnd<'_>,
    out_dir: &Path,
    extra_markdown: Option<&str>,
) -> Result<Option<PostProcessed>, Error> {
    analyse(model, out_dir)?
        .map(|a| write_report(model, end, out_dir, a, extra_markdown))
        .transpose()
}
