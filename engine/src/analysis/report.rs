//! Output of the analyses: CSV tables, log–log PSD plots with the peaks marked, and a markdown
//! report section.
//!
//! What it does: writes `psd.csv`, `peaks.csv`, `comfort.csv`, `safety.csv` (the last two only
//! when those analyses ran), one `psd_<name>.svg` per figure and `report.md` into a directory;
//! formats markdown tables, including the modes table of [`super::modes`].
//!
//! What it does not do: compute anything; the model summary, run statistics and the
//! comparison with published values belong to the caller's report, which can include this section.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::modes::Mode;
use super::{
    AnalysisConfig, AnalysisResults, ChannelSpectrum, Channels, PsdPlotConfig, ReferenceComparison,
};
use crate::diag::Error;
use crate::output::plot::{Plot, Series};
use crate::output::{csv_string, write_atomic};

/// A markdown table.
pub fn markdown_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| {} |", header.join(" | "));
    let _ = writeln!(
        s,
        "|{}|",
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for r in rows {
        let _ = writeln!(s, "| {} |", r.join(" | "));
    }
    s
}

/// A CSV cell: quoted when it holds a comma or a quote.
fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn csv_rows(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(","));
        s.push('\n');
    }
    s
}

/// The modes as a markdown table: frequency, damping, and the coordinates with at least
/// `threshold` participation (at most `max_coordinates`).
pub fn modes_table(modes: &[Mode], threshold: f64, max_coordinates: usize) -> String {
    let rows: Vec<Vec<String>> = modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let dom: Vec<String> = m
                .dominant(threshold)
                .take(max_coordinates)
                .map(|p| format!("{} {:.2}∠{:.0}°", p.name, p.magnitude, p.phase_deg))
                .collect();
            vec![
                (i + 1).to_string(),
                format!("{:.4}", m.natural_frequency_hz),
                format!("{:.4}", m.damped_frequency_hz),
                format!("{:.4}", m.damping_ratio),
                format!("{:.4} {:+.4}i", m.eigenvalue.re, m.eigenvalue.im),
                dom.join(", "),
            ]
        })
        .collect();
    markdown_table(
        &[
            "mode",
            "f_n [Hz]",
            "f_d [Hz]",
            "ζ",
            "λ [1/s]",
            "dominant coordinates (amplitude ∠ phase)",
        ],
        &rows,
    )
}

/// File-name slug of a title.
fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_string()
}

/// A log–log PSD figure of several channels with their peaks marked.
pub fn psd_plot(title: &str, spectra: &[&ChannelSpectrum], f_max: f64) -> Plot {
    let unit = spectra.first().map_or(String::new(), |s| s.unit.clone());
    let mut p = Plot::new(
        title,
        "frequency [Hz]",
        if unit.is_empty() {
            "PSD [1/Hz]".to_string()
        } else {
            format!("PSD [({unit})²/Hz]")
        },
    )
    .log_x()
    .log_y();
    let mut top = 0.0f64;
    let mut f_lo = f64::INFINITY;
    for s in spectra {
        let keep: Vec<usize> = (1..s.psd.frequency.len())
            .filter(|&k| s.psd.frequency[k] <= f_max)
            .collect();
        let x: Vec<f64> = keep.iter().map(|&k| s.psd.frequency[k]).collect();
        let y: Vec<f64> = keep.iter().map(|&k| s.psd.density[k]).collect();
        top = y.iter().copied().fold(top, f64::max);
        f_lo = f_lo.min(x.first().copied().unwrap_or(f_lo));
        p.push(Series::new(s.name.clone(), x, y));
        for pk in &s.peaks {
            p.annotate(pk.frequency, pk.density, format!("{:.2} Hz", pk.frequency));
        }
    }
    if top > 0.0 && f_lo.is_finite() {
        // eight decades below the maximum: the low-passed tail would squash the plot otherwise
        p = p.y_range(top * 1e-8, top * 3.0).x_range(f_lo, f_max);
    }
    p
}

/// A time-history figure of several channels.
pub fn time_plot(title: &str, ch: &Channels, names: &[String]) -> Plot {
    let unit = names
        .first()
        .and_then(|n| ch.index(n))
        .map_or(String::new(), |i| ch.units[i].clone());
    let mut p = Plot::new(
        title,
        "time [s]",
        if unit.is_empty() {
            "value".to_string()
        } else {
            format!("[{unit}]")
        },
    );
    for n in names {
        if let Some(i) = ch.index(n) {
            p.push(Series::new(n.clone(), ch.time.clone(), ch.data[i].clone()));
        }
    }
    p
}

/// Write every output of `res` into `dir`, with `preamble` (markdown: the caller's model
/// summary and run statistics) at the top of `report.md`; returns the files written.
pub fn write_outputs(
    dir: &Path,
    ch: &Channels,
    res: &AnalysisResults,
    cfg: &AnalysisConfig,
    preamble: &str,
) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    let mut put = |name: &str, text: String| -> Result<(), Error> {
        let p = dir.join(name);
        write_atomic(&p, text.as_bytes())?;
        written.push(p);
        Ok(())
    };

    // psd.csv: one frequency column shared by all channels (same fs and segment length)
    if let Some(first) = res.spectra.first() {
        let mut header = vec!["frequency [Hz]".to_string()];
        let mut cols: Vec<&[f64]> = vec![&first.psd.frequency];
        for s in &res.spectra {
            header.push(if s.unit.is_empty() {
                format!("{} [1/Hz]", s.name)
            } else {
                format!("{} [({})^2/Hz]", s.name, s.unit)
            });
            cols.push(&s.psd.density);
        }
        put("psd.csv", csv_string(&header, &cols))?;
        let rows: Vec<Vec<String>> = res
            .spectra
            .iter()
            .flat_map(|s| {
                s.peaks.iter().enumerate().map(move |(k, p)| {
                    vec![
                        s.name.clone(),
                        (k + 1).to_string(),
                        format!("{:?}", p.frequency),
                        format!("{:?}", p.density),
                        format!("{:?}", s.peak_min_hz),
                    ]
                })
            })
            .collect();
        put(
            "peaks.csv",
            csv_rows(
                &[
                    "channel",
                    "rank",
                    "frequency [Hz]",
                    "psd [unit^2/Hz]",
                    "lower limit [Hz]",
                ],
                &rows,
            ),
        )?;
    }

    let comfort_rows: Vec<Vec<String>> = res
        .comfort
        .iter()
        .map(|c| {
            let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.4}"));
            let p95 = |a: &Option<super::comfort::AxisComfort>| opt(a.as_ref().map(|a| a.p95));
            vec![
                c.point.clone(),
                opt(c.wz_lateral),
                opt(c.wz_vertical),
                format!("{:.4}", c.mean.n_mv),
                p95(&c.mean.x),
                p95(&c.mean.y),
                p95(&c.mean.z),
                format!("{}", c.mean.duration_s),
            ]
        })
        .collect();
    let comfort_header = [
        "point",
        "Wz lateral",
        "Wz vertical",
        "N_MV",
        "a_XP95 [m/s^2]",
        "a_YP95 [m/s^2]",
        "a_ZP95 [m/s^2]",
        "evaluated [s]",
    ];
    if !comfort_rows.is_empty() {
        put("comfort.csv", csv_rows(&comfort_header, &comfort_rows))?;
    }

    let safety_rows: Vec<Vec<String>> = res
        .safety
        .iter()
        .map(|a| {
            vec![
                a.label.clone(),
                format!("{:.4}", a.yq_left.max_abs()),
                format!("{:.4}", a.yq_right.max_abs()),
                format!("{:.4}", a.nadal),
                format!("{:.3}", a.sum_y.max_abs() / 1e3),
                format!("{:.3}", a.prudhomme / 1e3),
                format!("{:.4}", a.unloading_max()),
            ]
        })
        .collect();
    let safety_header = [
        "axle",
        "(Y/Q)_2m left",
        "(Y/Q)_2m right",
        "Nadal limit",
        "(ΣY)_2m [kN]",
        "Prud'homme limit [kN]",
        "max ΔQ/Q0 unloading",
    ];
    if !safety_rows.is_empty() {
        put("safety.csv", csv_rows(&safety_header, &safety_rows))?;
    }

    // figures
    let f_max = cfg
        .lowpass_hz
        .map_or(0.5 * res.fs, |f| (2.0 * f).min(0.5 * res.fs));
    let plots: Vec<PsdPlotConfig> = if cfg.plots.is_empty() {
        res.spectra
            .iter()
            .map(|s| PsdPlotConfig {
                title: format!("PSD of {}", s.name),
                file: Some(slug(&s.name)),
                channels: vec![s.name.clone()],
            })
            .collect()
    } else {
        cfg.plots.clone()
    };
    let mut figures = Vec::new();
    for pc in &plots {
        let spectra: Vec<&ChannelSpectrum> = pc
            .channels
            .iter()
            .filter_map(|c| res.spectra.iter().find(|s| s.name == *c))
            .collect();
        let file = format!(
            "psd_{}.svg",
            pc.file.clone().unwrap_or_else(|| slug(&pc.title))
        );
        put(&file, psd_plot(&pc.title, &spectra, f_max).to_svg())?;
        figures.push((pc.title.clone(), file));
    }

    let mut time_figures = Vec::new();
    for tp in &cfg.time_plots {
        let file = format!(
            "time_{}.svg",
            tp.file.clone().unwrap_or_else(|| slug(&tp.title))
        );
        put(&file, time_plot(&tp.title, ch, &tp.channels).to_svg())?;
        time_figures.push((tp.title.clone(), file));
    }

    let reference_rows = reference_rows(&res.references);
    let reference_header = [
        "signal",
        "channel",
        "this model [Hz]",
        "reference",
        "reference [Hz]",
        "difference",
    ];
    if !reference_rows.is_empty() {
        put(
            "references.csv",
            csv_rows(&reference_header, &reference_rows),
        )?;
    }

    // report.md
    let mut md = preamble.to_string();
    if !time_figures.is_empty() {
        let _ = writeln!(md, "## Time histories\n");
        for (title, file) in &time_figures {
            let _ = writeln!(md, "![{title}]({file})\n");
        }
    }
    if !reference_rows.is_empty() {
        let _ = writeln!(
            md,
            "## Comparison with published peak frequencies\n\nThe strongest PSD peak of each channel above its lower limit, against the references; difference = (model − reference)/reference.\n"
        );
        md.push_str(&markdown_table(&reference_header, &reference_rows));
        md.push('\n');
        let mut sources: Vec<&str> = res
            .references
            .iter()
            .filter_map(|r| r.source.as_deref())
            .collect();
        sources.dedup();
        for s in sources {
            let _ = writeln!(md, "Source: {s}\n");
        }
    }
    if !cfg.report_notes.is_empty() {
        let _ = writeln!(md, "## About this model\n");
        for n in &cfg.report_notes {
            let _ = writeln!(md, "- {}", n.trim());
        }
        md.push('\n');
    }
    let _ = writeln!(md, "## Post-processing\n");
    let _ = writeln!(
        md,
        "{:.1} s of results at {:.1} Hz. PSD by Welch: {:?} window, {} s segments, {:.0} % overlap, {:?} detrending{}.\n",
        res.duration_s,
        res.fs,
        cfg.psd.window,
        cfg.psd.segment_s,
        100.0 * cfg.psd.overlap,
        cfg.psd.detrend,
        cfg.lowpass_hz.map_or(String::new(), |f| format!(
            ", after a zero-phase Butterworth low-pass at {f} Hz (order {} per pass)",
            cfg.lowpass_order
        )),
    );
    if !res.spectra.is_empty() {
        let _ = writeln!(md, "### PSD peaks\n");
        let rows: Vec<Vec<String>> = res
            .spectra
            .iter()
            .map(|s| {
                vec![
                    s.name.clone(),
                    format!("{}", s.peak_min_hz),
                    s.peaks
                        .iter()
                        .map(|p| format!("{:.2}", p.frequency))
                        .collect::<Vec<_>>()
                        .join(", "),
                ]
            })
            .collect();
        md.push_str(&markdown_table(
            &[
                "channel",
                "peaks above [Hz]",
                "peak frequencies [Hz], strongest first",
            ],
            &rows,
        ));
        md.push('\n');
        for (title, file) in &figures {
            let _ = writeln!(md, "![{title}]({file})\n");
        }
    }
    if !comfort_rows.is_empty() {
        let _ = writeln!(
            md,
            "### Ride comfort\n\nSperling W_z (spectral form, 0.5–30 Hz) and EN 12299 N_MV (standard method; W_d for x, y; {}).\n",
            super::comfort::Weighting::wb(cfg.wb_variant).name
        );
        md.push_str(&markdown_table(&comfort_header, &comfort_rows));
        md.push('\n');
    }
    if !safety_rows.is_empty() {
        let _ = writeln!(
            md,
            "### Running safety\n\nForces low-passed at {} Hz, {} m sliding mean every {} m, {} % percentiles (the larger magnitude of the two tails is shown). Nadal limit {}; Prud'homme with α = {}; the EN 14363 Y/Q limit for R ≥ 250 m is 0.8.\n",
            cfg.safety.as_ref().map_or(20.0, |s| s.settings.lowpass_hz),
            cfg.safety.as_ref().map_or(2.0, |s| s.settings.window_m),
            cfg.safety.as_ref().map_or(0.5, |s| s.settings.step_m),
            cfg.safety.as_ref().map_or(99.85, |s| s.settings.percentile),
            nadal_text(&res.safety),
            cfg.safety
                .as_ref()
                .map_or(1.0, |s| s.settings.prudhomme_alpha),
        );
        md.push_str(&markdown_table(&safety_header, &safety_rows));
        md.push('\n');
    }
    if !res.notes.is_empty() {
        let _ = writeln!(md, "### Notes\n");
        for n in &res.notes {
            let _ = writeln!(md, "- {n}");
        }
        md.push('\n');
    }
    put("report.md", md)?;
    Ok(written)
}

/// How Nadal's limit was set: the flange angle and μ of each axle, and where they differ
/// from the axle's contact element (which stops a run on its own Y/Q limit), both.
fn nadal_text(axles: &[super::safety::AxleSafety]) -> String {
    let mut parts: Vec<String> = Vec::new();
    for a in axles {
        let (mu, beta) = a.nadal_inputs;
        let mut t = format!("for {beta:.1}° and μ = {mu}");
        match a.contact {
            Some(c) if c == a.nadal_inputs => t.push_str(" (the contact element's)"),
            Some((cmu, cbeta)) => {
                let _ = write!(
                    t,
                    " (set in the analysis; the contact element has {cbeta:.1}° and μ = {cmu})"
                );
            }
            None => t.push_str(" (defaults: no contact element found for the axle)"),
        }
        if !parts.contains(&t) {
            parts.push(t);
        }
    }
    if parts.len() == 1 {
        parts.remove(0)
    } else {
        axles
            .iter()
            .map(|a| {
                format!(
                    "{}: {}°, μ = {}",
                    a.label, a.nadal_inputs.1, a.nadal_inputs.0
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

fn reference_rows(refs: &[ReferenceComparison]) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for r in refs {
        for ((name, v), d) in r.values.iter().zip(r.relative_differences()) {
            rows.push(vec![
                r.label.clone(),
                r.channel.clone(),
                r.model_hz
                    .map_or_else(|| "no peak".to_string(), |m| format!("{m:.2}")),
                name.clone(),
                format!("{v:.2}"),
                d.map_or_else(String::new, |d| format!("{:+.1} %", 100.0 * d)),
            ]);
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_slugs() {
        let t = markdown_table(&["a", "b"], &[vec!["1".into(), "2".into()]]);
        assert_eq!(t, "| a | b |\n|---|---|\n| 1 | 2 |\n");
        assert_eq!(slug("Wheelset 1 — lateral (y)"), "wheelset_1_lateral_y");
        assert_eq!(cell("a,b"), "\"a,b\"");
    }

    #[test]
    fn write_outputs_produces_the_files_and_a_report() {
        let dir = tempfile::tempdir().unwrap();
        let fs = 100.0;
        let n = 40 * 100 + 1;
        let t: Vec<f64> = (0..n).map(|i| f64::from(i) / fs).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 4.3 * t).sin())
            .collect();
        crate::output::write_csv(
            &dir.path().join("channels.csv"),
            &["time [s]".into(), "bogie1.y [m]".into()],
            &[&t, &y],
        )
        .unwrap();
        let ch = super::super::Channels::read(&dir.path().join("channels.csv")).unwrap();
        let cfg = AnalysisConfig::default();
        let res = super::super::analyze(&ch, &cfg).unwrap();
        let files = write_outputs(dir.path(), &ch, &res, &cfg, "").unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            ["psd.csv", "peaks.csv", "psd_bogie1_y.svg", "report.md"]
        );
        let peaks = std::fs::read_to_string(dir.path().join("peaks.csv")).unwrap();
        let f: f64 = peaks
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(2)
            .unwrap()
            .parse()
            .unwrap();
        assert!((f - 4.3).abs() < 0.01, "{peaks}");
        let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
        assert!(md.contains("| bogie1.y | 0.5 | 4.30"), "{md}");
        assert!(md.contains("![PSD of bogie1.y](psd_bogie1_y.svg)"));
        let svg = std::fs::read_to_string(dir.path().join("psd_bogie1_y.svg")).unwrap();
        assert!(svg.contains("4.30 Hz"));
    }
}
