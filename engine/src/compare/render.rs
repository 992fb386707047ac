//! A [`Comparison`] as a text table, `compare.csv`, `compare.json` and the work–precision and
//! error–tolerance plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::json;
use solvers::Method;

use super::measure::Errors;
use super::run::Comparison;
use crate::diag::Error;
use crate::output::plot::{Plot, Series, Style};
use crate::output::{push_f64, write_atomic};

/// Quote a CSV field if it needs it (RFC 4180).
pub(super) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

pub(super) fn opt_f64(s: &mut String, v: Option<f64>) {
    if let Some(v) = v {
        push_f64(s, v);
    }
}

/// The files [`Comparison::write`] produced.
#[derive(Debug, Clone)]
pub struct Written {
    pub csv: PathBuf,
    pub json: PathBuf,
    pub work_precision: PathBuf,
    pub error_vs_tolerance: PathBuf,
}

impl Comparison {
    /// The reference resolution: the normalised max error of the reference check.
    pub fn reference_resolution(&self) -> f64 {
        self.reference.check_errors.max_error
    }

    /// One line describing the reference, for the table, the plot and the JSON.
    pub fn reference_text(&self) -> String {
        let r = &self.reference.reference;
        format!("{} at rtol {:e}, atol {:e}", r.method, r.rtol, r.atol)
    }

    /// The CSV header: the fixed columns, then two per chosen channel.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> = [
            "integrator",
            "tolerance",
            "rtol",
            "atol",
            "fixed_step_s",
            "steps",
            "rejected_steps",
            "rhs_evaluations",
            "jacobian_evaluations",
            "factorisations",
            "wall_time_s",
            "timing_repeats",
            "max_error",
            "rms_error",
            "state_error",
            "at_reference_resolution",
            "status",
        ]
        .iter()
        .map(|s| (*s).to_string())
        .collect();
        for c in &self.channels {
            h.push(format!("max_abs_error {} [{}]", c.name, c.unit));
            h.push(format!("rms_abs_error {} [{}]", c.name, c.unit));
        }
        h
    }

    /// `compare.csv`: one row per run; error cells are empty for failed runs.
    pub fn csv(&self) -> String {
        let header: Vec<String> = self.csv_header().iter().map(|h| csv_field(h)).collect();
        let mut s = header.join(",");
        s.push('\n');
        let res = self.reference_resolution();
        for r in &self.runs {
            let st = &r.stats;
            s.push_str(r.method.name());
            s.push(',');
            push_f64(&mut s, r.tolerance);
            s.push(',');
            push_f64(&mut s, r.settings.rtol);
            s.push(',');
            push_f64(&mut s, r.settings.atol);
            s.push(',');
            opt_f64(&mut s, r.settings.fixed_step);
            let _ = write!(
                s,
                ",{},{},{},{},{},",
                st.steps,
                st.rejected_steps,
                st.rhs_evaluations,
                st.jacobian_evaluations,
                st.factorisations
            );
            push_f64(&mut s, r.wall_time_s);
            let _ = write!(s, ",{},", r.repeats);
            let e = r.errors.as_ref();
            opt_f64(&mut s, e.map(|e| e.max_error));
            s.push(',');
            opt_f64(&mut s, e.map(|e| e.rms_error));
            s.push(',');
            opt_f64(&mut s, e.map(|e| e.state_error));
            s.push(',');
            if e.is_some() {
                s.push_str(if r.at_reference_resolution(res) {
                    "true"
                } else {
                    "false"
                });
            }
            s.push(',');
            s.push_str(&csv_field(&r.status.text()));
            for c in 0..self.channels.len() {
                let ce = e.map(|e| e.channels[c]);
                s.push(',');
                opt_f64(&mut s, ce.map(|c| c.max_abs));
                s.push(',');
                opt_f64(&mut s, ce.map(|c| c.rms_abs));
            }
            s.push('\n');
        }
        s
    }

    /// `compare.json`: the set-up (reference, mapping, channel scales) and every run.
    pub fn json(&self) -> serde_json::Value {
        let rr = &self.reference;
        let errors_json = |e: &Errors| {
            json!({
                "max_error": e.max_error,
                "rms_error": e.rms_error,
                "state_error": e.state_error,
                "channels": self.channels.iter().zip(&e.channels).map(|(c, ce)| json!({
                    "name": c.name, "max_abs": ce.max_abs, "rms_abs": ce.rms_abs,
                })).collect::<Vec<_>>(),
            })
        };
        let runs: Vec<serde_json::Value> = self
            .runs
            .iter()
            .map(|r| {
                json!({
                    "integrator": r.method.name(),
                    "tolerance": r.tolerance,
                    "rtol": r.settings.rtol,
                    "atol": r.settings.atol,
                    "fixed_step_s": r.settings.fixed_step,
                    "steps": r.stats.steps,
                    "rejected_steps": r.stats.rejected_steps,
                    "rhs_evaluations": r.stats.rhs_evaluations,
                    "jacobian_evaluations": r.stats.jacobian_evaluations,
                    "factorisations": r.stats.factorisations,
                    "wall_time_s": r.wall_time_s,
                    "timing_repeats": r.repeats,
                    "status": r.status.text(),
                    "errors": r.errors.as_ref().map(errors_json),
                })
            })
            .collect();
        json!({
            "model": self.model_name,
            "model_file": self.model_file.display().to_string(),
            "states": self.nstates,
            "duration_s": self.duration,
            "output_interval_s": self.output_interval,
            "outputs": self.outputs,
            "reference": {
                "integrator": rr.reference.method.name(),
                "rtol": rr.reference.rtol,
                "atol": rr.reference.atol,
                "steps": rr.stats.steps,
                "wall_time_s": rr.stats.wall_time_s,
                "check": {
                    "integrator": rr.check.method.name(),
                    "rtol": rr.check.rtol,
                    "atol": rr.check.atol,
                    "errors": errors_json(&rr.check_errors),
                },
            },
            "tolerance_mapping": {
                "error_controlled": format!("rtol = tol, atol = tol * {:e} (the model's atol/rtol)", self.atol_ratio),
                "rk4": format!("fixed step h = tol^(1/4) * h_stab, h_stab = 2*sqrt(2)/spectral radius of the Jacobian at the start state = {:e} s", self.rk4_stability_step),
                "gen-alpha": "own error control at rtol = tol (not a fixed step)",
            },
            "error_measures": {
                "max_error": "max over channels of max_t |y - y_ref| / rms_t(y_ref)",
                "rms_error": "sqrt(mean over channels of (rms_t(y - y_ref) / rms_t(y_ref))^2)",
                "state_error": format!("max over states and t of |y_i - y_ref,i| / (max_t |y_ref,i| + {:e})", self.atol_ratio),
                "wall_time_s": "median of repeated runs (integration only)",
            },
            "channels": self.channels.iter().map(|c| json!({
                "name": c.name, "unit": c.unit, "reference_rms": c.reference_rms, "normalised_by": c.scale,
            })).collect::<Vec<_>>(),
            "runs": runs,
        })
    }

    /// The plotted points of one method: (wall time, tolerance, max error) of its completed
    /// runs with a positive, finite error.
    fn points(&self, method: Method) -> Vec<(f64, f64, f64)> {
        self.runs
            .iter()
            .filter(|r| r.method == method)
            .filter_map(|r| {
                let e = r.errors.as_ref()?.max_error;
                (e > 0.0 && e.is_finite() && r.wall_time_s > 0.0).then_some((
                    r.wall_time_s,
                    r.tolerance,
                    e,
                ))
            })
            .collect()
    }

    fn methods(&self) -> Vec<Method> {
        let mut m: Vec<Method> = Vec::new();
        for r in &self.runs {
            if !m.contains(&r.method) {
                m.push(r.method);
            }
        }
        m
    }

    /// The log–log work–precision plot: normalised max error against median wall time, one
    /// line with markers per method (failed runs left out), and the reference resolution as
    /// a dashed line.
    pub fn work_precision_plot(&self) -> Plot {
        let mut p = Plot::new(
            format!(
                "Work–precision: {} ({} s); reference {}",
                self.model_name,
                self.duration,
                self.reference_text()
            ),
            "wall time [s] (median of repeats)",
            "max error (normalised by the reference channel RMS)",
        )
        .log_x()
        .log_y();
        let mut tmin = f64::INFINITY;
        let mut tmax = 0.0_f64;
        for m in self.methods() {
            let pts = self.points(m);
            for &(t, _, _) in &pts {
                tmin = tmin.min(t);
                tmax = tmax.max(t);
            }
            p.push(
                Series::new(
                    m.name(),
                    pts.iter().map(|p| p.0).collect(),
                    pts.iter().map(|p| p.2).collect(),
                )
                .style(Style::LineMarkers),
            );
        }
        let res = self.reference_resolution();
        if tmin <= tmax && res > 0.0 && res.is_finite() {
            p.push(
                Series::new("reference resolution", vec![tmin, tmax], vec![res, res])
                    .style(Style::Dashed)
                    .color("#777"),
            );
        }
        p
    }

    /// Normalised max error against tolerance, one line per method, with the line
    /// error = tolerance for reference (tolerance proportionality).
    pub fn error_vs_tolerance_plot(&self) -> Plot {
        let mut p = Plot::new(
            format!(
                "Error against tolerance: {}; reference {}",
                self.model_name,
                self.reference_text()
            ),
            "tolerance",
            "max error (normalised by the reference channel RMS)",
        )
        .log_x()
        .log_y();
        let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
        for m in self.methods() {
            let pts = self.points(m);
            for &(_, _, e) in &pts {
                lo = lo.min(e);
                hi = hi.max(e);
            }
            p.push(
                Series::new(
                    m.name(),
                    pts.iter().map(|p| p.1).collect(),
                    pts.iter().map(|p| p.2).collect(),
                )
                .style(Style::LineMarkers),
            );
        }
        let (tmin, tmax) = self
            .runs
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), r| {
                (a.min(r.tolerance), b.max(r.tolerance))
            });
        if tmin <= tmax {
            p.push(
                Series::new("error = tolerance", vec![tmin, tmax], vec![tmin, tmax])
                    .style(Style::Dashed)
                    .color("#777"),
            );
            lo = lo.min(tmin);
            hi = hi.max(tmax);
        }
        if lo <= hi {
            // The lines rise to the right, where the legend is: leave empty decades above.
            let (a, b) = (lo.log10().floor(), hi.log10().ceil());
            let extra = (0.5 * (b - a)).ceil().max(1.0);
            p = p.y_range(10f64.powf(a), 10f64.powf(b + extra));
        }
        p
    }

    /// The text table printed by `engine compare`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let rr = &self.reference;
        let _ = writeln!(
            s,
            "{}: {} states, {} s, {} outputs every {} s",
            self.model_name, self.nstates, self.duration, self.outputs, self.output_interval
        );
        let _ = writeln!(
            s,
            "reference: {} ({} steps); reference resolution (same method at 10x the tolerances): max error {:.2e}",
            self.reference_text(),
            rr.stats.steps,
            self.reference_resolution()
        );
        let names: Vec<String> = self.channels.iter().map(|c| c.name.clone()).collect();
        let _ = writeln!(s, "channels: {}", names.join(", "));
        let _ = writeln!(
            s,
            "tolerance: rtol = tol, atol = tol * {:e}; rk4: h = tol^(1/4) * {:.3e} s (2*sqrt(2)/spectral radius); gen-alpha: error-controlled",
            self.atol_ratio, self.rk4_stability_step
        );
        let _ = writeln!(
            s,
            "errors normalised by each reference channel's RMS; wall time = median of repeats (integration only)"
        );
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:<10} {:>7} {:>8} {:>6} {:>9} {:>7} {:>7} {:>11} {:>10} {:>10} {:>10}  status",
            "integrator",
            "tol",
            "steps",
            "rej",
            "rhs",
            "jac",
            "fact",
            "wall [ms]",
            "max err",
            "rms err",
            "state err"
        );
        let res = self.reference_resolution();
        for r in &self.runs {
            let st = &r.stats;
            let (me, re, se) = r.errors.as_ref().map_or_else(
                || ("-".to_string(), "-".to_string(), "-".to_string()),
                |e| {
                    let flag = if r.at_reference_resolution(res) {
                        "*"
                    } else {
                        ""
                    };
                    (
                        format!("{:.2e}{flag}", e.max_error),
                        format!("{:.2e}", e.rms_error),
                        format!("{:.2e}", e.state_error),
                    )
                },
            );
            let _ = writeln!(
                s,
                "{:<10} {:>7.0e} {:>8} {:>6} {:>9} {:>7} {:>7} {:>11.3} {:>10} {:>10} {:>10}  {}",
                r.method.name(),
                r.tolerance,
                st.steps,
                st.rejected_steps,
                st.rhs_evaluations,
                st.jacobian_evaluations,
                st.factorisations,
                1e3 * r.wall_time_s,
                me,
                re,
                se,
                r.status.text()
            );
        }
        if self.runs.iter().any(|r| r.at_reference_resolution(res)) {
            let _ = writeln!(
                s,
                "* at or below the reference resolution: the error is not resolved by this reference"
            );
        }
        s
    }

    /// Write `compare.csv`, `compare.json`, `work_precision.svg` and
    /// `error_vs_tolerance.svg` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<Written, Error> {
        let w = Written {
            csv: dir.join("compare.csv"),
            json: dir.join("compare.json"),
            work_precision: dir.join("work_precision.svg"),
            error_vs_tolerance: dir.join("error_vs_tolerance.svg"),
        };
        write_atomic(&w.csv, self.csv().as_bytes())?;
        let text = serde_json::to_string_pretty(&self.json()).expect("comparison serialises");
        write_atomic(&w.json, format!("{text}\n").as_bytes())?;
        self.work_precision_plot().write_svg(&w.work_precision)?;
        self.error_vs_tolerance_plot()
            .write_svg(&w.error_vs_tolerance)?;
        Ok(w)
    }
}
