//! The tolerance self-check of `engine run --check-accuracy`: the run is repeated with the
//! same integrator at a tenth of its relative and absolute tolerances, and every analysis
//! figure of the two runs is compared. A figure that moves by more than
//! [`SENSITIVE_PERCENT`] is limited by the tolerances; the others are converged to about
//! their change (an integrator's global error shrinks with its tolerance, so the change
//! estimates the error of the looser run).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::analysis::AnalysisResults;
use crate::analysis::report::markdown_table;
use crate::diag::Error;
use crate::output::write_atomic;
use crate::pipeline::{RunOptions, RunOutcome, run_model};

/// A relative change above this [%] marks a figure as limited by the tolerances.
pub const SENSITIVE_PERCENT: f64 = 1.0;

/// One analysis figure: what it is, its unit and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub name: String,
    pub unit: &'static str,
    pub value: f64,
}

/// Every figure of an analysis: per spectrum its strongest peak and RMS, per comfort point
/// W_z and N_MV, per axle the largest Y/Q, ΣY and wheel unloading.
pub fn figures(res: &AnalysisResults) -> Vec<Figure> {
    let mut out = Vec::new();
    let mut push = |name: String, unit: &'static str, value: f64| {
        out.push(Figure { name, unit, value });
    };
    for s in &res.spectra {
        if let Some(p) = s.peaks.first() {
            push(format!("{}: strongest PSD peak", s.name), "Hz", p.frequency);
        }
        // RMS from the spectrum: the signal after the analysis' low-pass
        push(format!("{}: RMS", s.name), "SI", s.psd.total_power().sqrt());
    }
    for c in &res.comfort {
        if let Some(w) = c.wz_lateral {
            push(format!("{}: W_z lateral", c.point), "-", w);
        }
        if let Some(w) = c.wz_vertical {
            push(format!("{}: W_z vertical", c.point), "-", w);
        }
        push(format!("{}: N_MV", c.point), "-", c.mean.n_mv);
    }
    for a in &res.safety {
        push(format!("{}: (Y/Q) max", a.label), "-", a.yq_max());
        push(
            format!("{}: (ΣY) max", a.label),
            "kN",
            a.sum_y.max_abs() / 1e3,
        );
        push(
            format!("{}: ΔQ/Q0 unloading", a.label),
            "-",
            a.unloading_max(),
        );
    }
    out
}

/// The comparison of a run with its rerun at a tenth of the tolerances.
#[derive(Debug, Clone)]
pub struct AccuracyCheck {
    /// Tolerances (rtol, atol) of the run and of the rerun.
    pub tolerances: [(f64, f64); 2],
    pub integrator: String,
    /// Each figure of the run with its value in the rerun.
    pub rows: Vec<(Figure, Option<f64>)>,
    /// `accuracy.md` and the rerun's directory.
    pub report_path: PathBuf,
    pub rerun_dir: PathBuf,
}

impl AccuracyCheck {
    /// Relative change [%] of a row (`None` when the rerun lacks the figure or it is zero).
    pub fn change_percent(run: f64, rerun: Option<f64>) -> Option<f64> {
        let b = rerun?;
        let scale = b.abs().max(run.abs());
        (scale > 0.0).then(|| 100.0 * (b - run).abs() / scale)
    }

    /// The figures whose change exceeds [`SENSITIVE_PERCENT`].
    pub fn sensitive(&self) -> Vec<&Figure> {
        self.rows
            .iter()
            .filter(|(f, b)| {
                Self::change_percent(f.value, *b).is_none_or(|c| c > SENSITIVE_PERCENT)
            })
            .map(|(f, _)| f)
            .collect()
    }

    /// The Markdown table of the comparison.
    pub fn table(&self) -> String {
        let [(r1, a1), (r2, a2)] = self.tolerances;
        let header = [
            "figure",
            "unit",
            &format!("rtol {}, atol {}", short_e(r1), short_e(a1)),
            &format!("rtol {}, atol {}", short_e(r2), short_e(a2)),
            "change [%]",
        ];
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|(f, b)| {
                vec![
                    f.name.clone(),
                    f.unit.to_string(),
                    format!("{:.5}", f.value),
                    b.map_or("missing".into(), |b| format!("{b:.5}")),
                    Self::change_percent(f.value, *b).map_or("-".into(), |c| format!("{c:.3}")),
                ]
            })
            .collect();
        let header: Vec<&str> = header.iter().map(AsRef::as_ref).collect();
        markdown_table(&header, &rows)
    }
}

/// Rerun `opts` (whose run gave `outcome`) at a tenth of the tolerances in
/// `<out>/accuracy_check/`, compare every analysis figure and write `<out>/accuracy.md`.
pub fn check_accuracy(opts: &RunOptions, outcome: &RunOutcome) -> Result<AccuracyCheck, Error> {
    let Some(post) = &outcome.post else {
        return Err(Error::input(
            crate::diag::Location::None,
            "--check-accuracy compares the analysis figures of two runs: the model has no \
             `analysis:` section",
        ));
    };
    let run = &outcome.run;
    let rerun_dir = outcome.out_dir.join("accuracy_check");
    let tight = RunOptions {
        out_dir: Some(rerun_dir.clone()),
        integrator: Some(run.method.name().to_string()),
        rtol: Some(run.rtol / 10.0),
        atol: Some(run.atol / 10.0),
        progress: false,
        ..opts.clone()
    };
    let second = run_model(&tight).map_err(|f| match f.error {
        Error::Numerical(m) => Error::Numerical(format!(
            "the rerun at a tenth of the tolerances failed: {m}"
        )),
        other => other,
    })?;
    let Some(post2) = &second.post else {
        return Err(Error::Numerical("the rerun wrote no analysis".into()));
    };
    let later = figures(&post2.results);
    let rows = figures(&post.results)
        .into_iter()
        .map(|f| {
            let b = later.iter().find(|g| g.name == f.name).map(|g| g.value);
            (f, b)
        })
        .collect();
    let check = AccuracyCheck {
        tolerances: [(run.rtol, run.atol), (second.run.rtol, second.run.atol)],
        integrator: run.method.name().to_string(),
        rows,
        report_path: outcome.out_dir.join("accuracy.md"),
        rerun_dir,
    };
    write_atomic(
        &check.report_path,
        markdown(&check, &outcome.model.name).as_bytes(),
    )?;
    Ok(check)
}

fn markdown(c: &AccuracyCheck, model: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Tolerance check of {model}\n\nThe run ({}, rtol {}, atol {}) repeated at a tenth \
         of its tolerances; its results are in `{}`. A change above {SENSITIVE_PERCENT} % \
         means the tolerances limit that figure: run at the tighter tolerances (`--rtol`, \
         `--atol`) for it. RMS values are in the channel's SI unit, after the analysis' \
         low-pass.\n",
        c.integrator,
        short_e(c.tolerances[0].0),
        short_e(c.tolerances[0].1),
        relative(&c.rerun_dir)
    );
    md.push_str(&c.table());
    let sensitive = c.sensitive();
    let _ = writeln!(
        md,
        "\n{}",
        if sensitive.is_empty() {
            format!("Every figure changes by at most {SENSITIVE_PERCENT} %.")
        } else {
            format!(
                "{} of {} figures change by more than {SENSITIVE_PERCENT} %: {}.",
                sensitive.len(),
                c.rows.len(),
                sensitive
                    .iter()
                    .map(|f| f.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    md
}

/// A tolerance in short scientific notation: 1e-6, 2.5e-7.
pub fn short_e(x: f64) -> String {
    let s = format!("{x:.3e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        None => s,
    }
}

fn relative(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn change_is_relative_to_the_larger_magnitude() {
        let c = AccuracyCheck::change_percent(1.0, Some(1.01)).unwrap();
        assert!((c - 100.0 * 0.01 / 1.01).abs() < 1e-12, "{c}");
        assert_eq!(AccuracyCheck::change_percent(0.0, Some(0.0)), None);
        assert_eq!(AccuracyCheck::change_percent(1.0, None), None);
        assert_eq!(short_e(1.0000000000000002e-6), "1e-6");
        assert_eq!(short_e(2.5e-7), "2.5e-7");
    }
}
