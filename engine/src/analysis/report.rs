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

/// How a channel is shown: the quantity it measures, the display unit and the factor from
/// its SI unit (m → mm, N → kN, rad → mrad; the CSV files keep SI).
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    /// "lateral displacement", "normal force", "acceleration"…
    pub quantity: String,
    /// The unit as shown ("mm", "kN", "m/s²").
    pub unit: String,
    /// Display value = factor × SI value.
    pub factor: f64,
}

/// The display of channel `name` measured in `unit` (the unit of `channels.csv`): the
/// quantity from the unit and the channel's last name part (`front.ws1.y`: lateral
/// displacement; `ws_ay`: lateral acceleration; `left.N`: normal force).
pub fn display(name: &str, unit: &str) -> Display {
    let last = name.rsplit('.').next().unwrap_or(name);
    let tail = last.rsplit('_').next().unwrap_or(last);
    let direction = |c: &str| match c {
        "x" | "ax" | "vx" | "x_rel" => Some("longitudinal"),
        "y" | "ay" | "vy" | "y_rel" => Some("lateral"),
        "z" | "az" | "vz" | "z_rel" => Some("vertical"),
        _ => None,
    };
    let dir = direction(last).or_else(|| direction(tail));
    let angle = |c: &str| match c {
        "roll" | "roll_rel" => Some("roll"),
        "pitch" => Some("pitch"),
        "yaw" => Some("yaw"),
        _ => None,
    };
    let with_dir = |q: &str| dir.map_or_else(|| q.to_string(), |d| format!("{d} {q}"));
    let (quantity, shown, factor) = match unit {
        "m" => (with_dir("displacement"), "mm", 1e3),
        "m/s" => (with_dir("velocity"), "m/s", 1.0),
        "m/s^2" => (with_dir("acceleration"), "m/s²", 1.0),
        "rad" => (
            angle(last).map_or("angle".to_string(), |a| format!("{a} angle")),
            "mrad",
            1e3,
        ),
        "rad/s" => (
            angle(last).map_or("angular velocity".to_string(), |a| format!("{a} rate")),
            "mrad/s",
            1e3,
        ),
        "rad/s^2" => ("angular acceleration".to_string(), "rad/s²", 1.0),
        "N" => (
            match last {
                "N" => "normal force".to_string(),
                "Q" => "vertical force Q".to_string(),
                "Y" => "lateral force Y".to_string(),
                "sum_Y" => "track shifting force ΣY".to_string(),
                "Fx" => "longitudinal creep force".to_string(),
                "Fy" => "lateral creep force".to_string(),
                _ => with_dir("force"),
            },
            "kN",
            1e-3,
        ),
        "N m" => ("moment".to_string(), "kN m", 1e-3),
        "" | "-" => ("value".to_string(), "", 1.0),
        u => ("value".to_string(), u, 1.0),
    };
    Display {
        quantity,
        unit: shown.to_string(),
        factor,
    }
}

/// An axis label "quantity [unit]" for channels shown alike: their common quantity, else
/// the quantity the unit measures.
fn axis_label(displays: &[Display]) -> String {
    let Some(first) = displays.first() else {
        return "value".into();
    };
    let quantity = if displays.iter().all(|d| d.quantity == first.quantity) {
        first.quantity.clone()
    } else {
        // the words they share at the end: "lateral displacement" and "vertical displacement"
        // are displacements
        let words: Vec<Vec<&str>> = displays
            .iter()
            .map(|d| d.quantity.split(' ').collect())
            .collect();
        let mut common: Vec<&str> = Vec::new();
        for k in 1..=words.iter().map(Vec::len).min().unwrap_or(0) {
            let w = words[0][words[0].len() - k];
            if words.iter().all(|v| v[v.len() - k] == w) {
                common.insert(0, w);
            } else {
                break;
            }
        }
        if common.is_empty() {
            "value".into()
        } else {
            common.join(" ")
        }
    };
    if first.unit.is_empty() {
        quantity
    } else {
        format!("{quantity} [{}]", first.unit)
    }
}

/// The unit of a PSD of a signal in `unit`: "mm²/Hz", "(m/s²)²/Hz".
fn psd_unit(unit: &str) -> String {
    if unit.is_empty() {
        "1/Hz".into()
    } else if unit.chars().all(char::is_alphabetic) {
        format!("{unit}²/Hz")
    } else {
        format!("({unit})²/Hz")
    }
}

/// Dash patterns and colours of the reference lines, one per reference name.
const REFERENCE_STYLES: [(&str, &str); 4] = [
    ("#444444", "8,4"),
    ("#b03060", "3,3"),
    ("#2f6f4f", "10,3,2,3"),
    ("#7f5fbf", "5,5"),
];

/// The names of the references, each once, in order of appearance.
fn reference_names(refs: &[ReferenceComparison]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for r in refs {
        for (n, _) in &r.values {
            if !names.contains(&n.as_str()) {
                names.push(n);
            }
        }
    }
    names
}

/// A log–log PSD figure of several channels with their peaks marked, the published peak
/// frequencies of `refs` (those of its channels) as dashed vertical lines, the frequencies
/// outside the peak search shaded, and the PSD range fitted to the search band, in whole
/// decades: from three times the band's largest value (room for the labels) down to its
/// smallest, but not lower than four decades under the largest (rounded down to a decade),
/// so the low-pass roll-off does not squash it.
pub fn psd_plot(
    title: &str,
    spectra: &[&ChannelSpectrum],
    refs: &[ReferenceComparison],
    f_max: f64,
    peak_max_hz: f64,
) -> Plot {
    let displays: Vec<Display> = spectra.iter().map(|s| display(&s.name, &s.unit)).collect();
    let y_label = match displays.first() {
        Some(d) => {
            let q = axis_label(&displays);
            let q = q.split(" [").next().unwrap_or(&q).to_string();
            format!("PSD of {q} [{}]", psd_unit(&d.unit))
        }
        None => "PSD".to_string(),
    };
    let mut p = Plot::new(title, "frequency [Hz]", y_label).log_x().log_y();
    let mut band = (f64::INFINITY, 0.0f64);
    let mut f_lo = f64::INFINITY;
    let mut f_min_search = f64::INFINITY;
    let mut peaks: Vec<(f64, f64, f64)> = Vec::new();
    for (s, d) in spectra.iter().zip(&displays) {
        let f2 = d.factor * d.factor;
        let keep: Vec<usize> = (1..s.psd.frequency.len())
            .filter(|&k| s.psd.frequency[k] <= f_max)
            .collect();
        let x: Vec<f64> = keep.iter().map(|&k| s.psd.frequency[k]).collect();
        let y: Vec<f64> = keep.iter().map(|&k| f2 * s.psd.density[k]).collect();
        for (f, v) in x.iter().zip(&y) {
            if *f >= s.peak_min_hz && *f <= peak_max_hz && *v > 0.0 {
                band = (band.0.min(*v), band.1.max(*v));
            }
        }
        f_lo = f_lo.min(x.first().copied().unwrap_or(f_lo));
        f_min_search = f_min_search.min(s.peak_min_hz);
        p.push(Series::new(s.name.clone(), x, y));
        for pk in &s.peaks {
            peaks.push((pk.frequency, f2 * pk.density, pk.prominence));
        }
    }
    // the strongest peaks get their labels placed first
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (f, v, _) in &peaks {
        p.annotate(*f, *v, format!("{f:.2} Hz"));
    }
    let names = reference_names(refs);
    for r in refs {
        if !spectra.iter().any(|s| s.name == r.channel) {
            continue;
        }
        for (name, v) in &r.values {
            let k = names.iter().position(|n| n == name).unwrap_or(0);
            let (color, dash) = REFERENCE_STYLES[k % REFERENCE_STYLES.len()];
            p.vlines.push(crate::output::plot::RefLine {
                at: *v,
                label: name.clone(),
                tag: format!("{v:.2}"),
                color: color.into(),
                dash: dash.into(),
            });
        }
    }
    if f_lo.is_finite() && f_lo < f_max {
        p = p.x_range(f_lo, f_max);
        if f_min_search > f_lo {
            p.shade(f_lo, f_min_search, "no peak search");
        }
        if peak_max_hz < f_max {
            p.shade(peak_max_hz, f_max, "no peak search");
        }
    }
    if band.1 > 0.0 {
        // whole decades: from the band's smallest value, at most four decades under its
        // largest, to at least three times the largest (room for the labels)
        let lo = (0.5 * band.0).max(band.1 * 1e-4);
        let lo = 10f64.powf(lo.log10().floor());
        let hi = 10f64.powf((3.0 * band.1).log10().ceil());
        p = p.y_range(lo, hi);
    }
    p
}

/// What the time plots know besides the channels: the running speed (for the distance axis),
/// the run-in left out of the analyses (shaded) and the flange clearances by channel.
#[derive(Debug, Clone, Default)]
pub struct TimeContext<'a> {
    pub speed: Option<f64>,
    pub run_in_s: f64,
    pub flange_clearance: Option<&'a std::collections::BTreeMap<String, f64>>,
}

/// A time-history figure of several channels, in display units ([`display`]), over the
/// whole record (the time axis ends with it), with the distance run on top when the speed is
/// known, the run-in shaded and ± the flange clearance of wheelset channels.
pub fn time_plot(title: &str, ch: &Channels, names: &[String], ctx: &TimeContext<'_>) -> Plot {
    let found: Vec<(usize, &String)> = names
        .iter()
        .filter_map(|n| ch.index(n).map(|i| (i, n)))
        .collect();
    let displays: Vec<Display> = found
        .iter()
        .map(|(i, n)| display(n, &ch.units[*i]))
        .collect();
    // channels in another unit than the first are labelled with theirs
    let first_unit = displays.first().map(|d| d.unit.clone()).unwrap_or_default();
    let same: Vec<Display> = displays
        .iter()
        .filter(|d| d.unit == first_unit)
        .cloned()
        .collect();
    let mut p = Plot::new(title, "time [s]", axis_label(&same));
    for ((i, n), d) in found.iter().zip(&displays) {
        let label = if d.unit == first_unit {
            (*n).clone()
        } else {
            format!("{n} [{}]", d.unit)
        };
        let y: Vec<f64> = ch.data[*i].iter().map(|v| d.factor * v).collect();
        p.push(Series::new(label, ch.time.clone(), y));
    }
    let (t0, t1) = (ch.time[0], ch.time[ch.time.len() - 1]);
    if t1 > t0 {
        p = p.x_range(t0, t1);
        if let Some(v) = ctx.speed.filter(|v| *v > 0.0 && v.is_finite()) {
            p = if v * t1 >= 10e3 {
                p.secondary_x("distance [km]", v / 1e3)
            } else {
                p.secondary_x("distance [m]", v)
            };
        }
        if ctx.run_in_s > 0.0 {
            p.shade(t0, (t0 + ctx.run_in_s).min(t1), "run-in (not analysed)");
        }
    }
    if let Some(map) = ctx.flange_clearance {
        let mut shown: Vec<f64> = Vec::new();
        for ((_, n), d) in found.iter().zip(&displays) {
            if let Some(c) = map.get(*n) {
                let c = d.factor * c;
                if shown.iter().any(|s| (s - c).abs() <= 1e-9 * c) {
                    continue;
                }
                shown.push(c);
                let label = format!("flange clearance ±{c:.1} {}", d.unit);
                p.hline(c, label.clone(), format!("+{c:.1} {}", d.unit), "#c03030");
                p.hline(-c, label, format!("−{c:.1} {}", d.unit), "#c03030");
            }
        }
    }
    p
}

/// Statistics of one channel over the analysed part of the record (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelStats {
    pub name: String,
    pub unit: String,
    pub mean: f64,
    /// Root mean square of the values.
    pub rms: f64,
    /// Standard deviation: the RMS about the mean.
    pub std: f64,
    pub min: f64,
    pub max: f64,
    /// Largest magnitude.
    pub max_abs: f64,
}

/// Mean, RMS, standard deviation and extremes of a signal.
pub fn channel_stats(name: &str, unit: &str, x: &[f64]) -> ChannelStats {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    let ms = x.iter().map(|v| v * v).sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    ChannelStats {
        name: name.to_string(),
        unit: unit.to_string(),
        mean,
        rms: ms.sqrt(),
        std: var.sqrt(),
        min,
        max,
        max_abs: min.abs().max(max.abs()),
    }
}

/// Every channel the analysis used, in the order: PSD channels, time plots, comfort points,
/// safety axles.
fn analysed_channels(res: &AnalysisResults, cfg: &AnalysisConfig) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut add = |c: &str| {
        if !out.iter().any(|o| o == c) {
            out.push(c.to_string());
        }
    };
    for s in &res.spectra {
        add(&s.name);
    }
    for t in &cfg.time_plots {
        for c in &t.channels {
            add(c);
        }
    }
    for p in &cfg.comfort {
        for c in [&p.x, &p.y, &p.z].into_iter().flatten() {
            add(c);
        }
    }
    if let Some(sc) = &cfg.safety {
        for a in &sc.axles {
            for c in [&a.y_left, &a.q_left, &a.y_right, &a.q_right] {
                add(c);
            }
        }
    }
    out
}

/// A number to four significant digits, without an exponent in the usual range.
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{v:.3e}").replace('-', "−");
    }
    let decimals = (3 - e).max(0) as usize;
    format!("{v:.decimals$}").replace('-', "−")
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
                        format!("{:?}", p.prominence),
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
                    "prominence [decades]",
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
    let peak_max = cfg
        .peak_max_hz
        .or(cfg.lowpass_hz)
        .unwrap_or(0.5 * res.fs)
        .min(0.5 * res.fs);
    let mut svgs: Vec<(String, String)> = Vec::new();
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
        let svg = psd_plot(&pc.title, &spectra, &res.references, f_max, peak_max).to_svg();
        put(&file, svg.clone())?;
        svgs.push((file.clone(), svg));
        figures.push((pc.title.clone(), file));
    }

    let ctx = TimeContext {
        speed: cfg.speed.or(cfg.safety.as_ref().and_then(|s| s.speed)),
        run_in_s: cfg.run_in_s.unwrap_or(0.0),
        flange_clearance: Some(&cfg.flange_clearance),
    };
    let mut time_figures = Vec::new();
    for tp in &cfg.time_plots {
        let file = format!(
            "time_{}.svg",
            tp.file.clone().unwrap_or_else(|| slug(&tp.title))
        );
        let svg = time_plot(&tp.title, ch, &tp.channels, &ctx).to_svg();
        put(&file, svg.clone())?;
        svgs.push((file.clone(), svg));
        time_figures.push((tp.title.clone(), file));
    }

    // statistics of every analysed channel, after the run-in as the analyses
    let analysed = ch.after(ctx.run_in_s).unwrap_or_else(|| ch.clone());
    let stats: Vec<ChannelStats> = analysed_channels(res, cfg)
        .iter()
        .filter_map(|n| {
            analysed
                .index(n)
                .map(|i| channel_stats(n, &analysed.units[i], &analysed.data[i]))
        })
        .collect();
    let (s0, s1) = (analysed.time[0], analysed.time[analysed.time.len() - 1]);
    if !stats.is_empty() {
        let rows: Vec<Vec<String>> = stats
            .iter()
            .map(|c| {
                let mut r = vec![c.name.clone(), c.unit.clone()];
                r.extend(
                    [c.mean, c.rms, c.std, c.max_abs, c.min, c.max]
                        .iter()
                        .map(|v| format!("{v:?}")),
                );
                r
            })
            .collect();
        put(
            "statistics.csv",
            csv_rows(
                &[
                    "channel", "unit", "mean", "rms", "std", "max_abs", "min", "max",
                ],
                &rows,
            ),
        )?;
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
        let mut about = vec!["The whole record, in display units".to_string()];
        if ctx.run_in_s > 0.0 {
            about.push(format!(
                "the first {:.2} s (the run-in, left out of the analyses) shaded",
                ctx.run_in_s
            ));
        }
        if let Some(v) = ctx.speed {
            about.push(format!("the distance run at {:.1} km/h on top", 3.6 * v));
        }
        let shown: Vec<String> = cfg
            .flange_clearance
            .iter()
            .filter(|(c, _)| cfg.time_plots.iter().any(|t| t.channels.contains(c)))
            .map(|(c, v)| format!("{c} ±{:.1} mm", 1e3 * v))
            .collect();
        if !shown.is_empty() {
            about.push(format!(
                "the flange clearance dashed ({}: the lateral displacement at which the contact reaches the flange)",
                shown.join(", ")
            ));
        }
        let _ = writeln!(md, "{}.\n", about.join("; "));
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
                        .map(|p| format!("{:.2} ({:.1})", p.frequency, p.prominence))
                        .collect::<Vec<_>>()
                        .join(", "),
                ]
            })
            .collect();
        let _ = writeln!(
            md,
            "Local maxima between the lower limit and {peak_max} Hz, at most {} per channel, at least {} % of the strongest and at least {} decades prominent (their rise above the higher of the valleys that separate them from higher parts of the spectrum). Figures: the published frequencies dashed, the frequencies outside the peak search shaded.\n",
            cfg.peak_count,
            100.0 * cfg.peak_min_relative,
            cfg.peak_prominence
        );
        md.push_str(&markdown_table(
            &[
                "channel",
                "peaks above [Hz]",
                "peak frequencies [Hz] (prominence [decades]), strongest first",
            ],
            &rows,
        ));
        md.push('\n');
        for (title, file) in &figures {
            let _ = writeln!(md, "![{title}]({file})\n");
        }
    }
    if !stats.is_empty() {
        let _ = writeln!(
            md,
            "### Channel statistics\n\nEvery analysed channel from {s0:.2} s to {s1:.2} s{}, unfiltered, in display units (the CSV files keep SI units); σ is the RMS about the mean.\n",
            if ctx.run_in_s > 0.0 {
                " (after the run-in)"
            } else {
                ""
            }
        );
        let rows: Vec<Vec<String>> = stats
            .iter()
            .map(|c| {
                let d = display(&c.name, &c.unit);
                let mut r = vec![c.name.clone(), d.quantity.clone(), d.unit.clone()];
                r.extend(
                    [c.mean, c.rms, c.std, c.max_abs, c.min, c.max]
                        .iter()
                        // rounding noise of a zero mean shows as 0
                        .map(|v| {
                            if v.abs() <= 1e-9 * c.max_abs {
                                "0".to_string()
                            } else {
                                sig4(d.factor * v)
                            }
                        }),
                );
                r
            })
            .collect();
        md.push_str(&markdown_table(
            &[
                "channel", "quantity", "unit", "mean", "RMS", "σ", "max abs", "min", "max",
            ],
            &rows,
        ));
        md.push('\n');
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
    let html = super::report_html::render(&md, &|src: &str| {
        svgs.iter()
            .find(|(f, _)| f == src)
            .map(|(_, svg)| svg.clone())
            .or_else(|| {
                // a figure the caller's sections name, written beside the report
                let p = dir.join(src);
                let svg = Path::new(src)
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
                (svg && !src.contains(['/', '\\']))
                    .then(|| std::fs::read_to_string(p).ok())
                    .flatten()
            })
    });
    put("report.md", md)?;
    put("report.html", html)?;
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
            [
                "psd.csv",
                "peaks.csv",
                "psd_bogie1_y.svg",
                "statistics.csv",
                "report.md",
                "report.html"
            ]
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
        // a displacement PSD in mm²/Hz
        assert!(
            svg.contains(">PSD of lateral displacement [mm²/Hz]<"),
            "{svg}"
        );
        // statistics in mm in the report: a sine of 1 m amplitude has an RMS of 707.1 mm
        assert!(
            md.contains(
                "| bogie1.y | lateral displacement | mm | 0 | 707.0 | 707.0 | 1000 | −1000 | 1000 |"
            ),
            "{md}"
        );
        let stats = std::fs::read_to_string(dir.path().join("statistics.csv")).unwrap();
        let rms: f64 = stats
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(3)
            .unwrap()
            .parse()
            .unwrap();
        assert!((rms - 0.5f64.sqrt()).abs() < 1e-3, "{stats}");
        let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
        assert!(html.contains("<svg") && html.contains("<figcaption>PSD of bogie1.y</figcaption>"));
    }

    #[test]
    fn display_units_and_quantities() {
        let d = display("front.ws1.y", "m");
        assert_eq!(
            (d.quantity.as_str(), d.unit.as_str(), d.factor),
            ("lateral displacement", "mm", 1e3)
        );
        assert_eq!(
            display("front.contact1.y_rel", "m").quantity,
            "lateral displacement"
        );
        assert_eq!(display("carbody.z", "m").quantity, "vertical displacement");
        let a = display("ws_ay", "m/s^2");
        assert_eq!(
            (a.quantity.as_str(), a.unit.as_str()),
            ("lateral acceleration", "m/s²")
        );
        let f = display("front.contact1.left.N", "N");
        assert_eq!(
            (f.quantity.as_str(), f.unit.as_str(), f.factor),
            ("normal force", "kN", 1e-3)
        );
        let r = display("carbody.roll", "rad");
        assert_eq!(
            (r.quantity.as_str(), r.unit.as_str()),
            ("roll angle", "mrad")
        );
        assert_eq!(display("x", "").unit, "");
        // mixed quantities share their common words
        let l = axis_label(&[display("a.y", "m"), display("a.z", "m")]);
        assert_eq!(l, "displacement [mm]");
        assert_eq!(psd_unit("mm"), "mm²/Hz");
        assert_eq!(psd_unit("m/s²"), "(m/s²)²/Hz");
        assert_eq!(sig4(0.012345), "0.01235");
        assert_eq!(sig4(-55123.4), "−55123");
        assert_eq!(sig4(1.5e-7), "1.500e−7");
    }

    fn sine_channels(dir: &Path, fs: f64, seconds: u32) -> Channels {
        let n = seconds * fs as u32 + 1;
        let t: Vec<f64> = (0..n).map(|i| f64::from(i) / fs).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 4e-3 * (2.0 * std::f64::consts::PI * 1.3 * t).sin())
            .collect();
        let n: Vec<f64> = t
            .iter()
            .map(|t| 55e3 + 2e3 * (2.0 * std::f64::consts::PI * 3.0 * t).sin())
            .collect();
        crate::output::write_csv(
            &dir.join("channels.csv"),
            &["time [s]".into(), "ws.y [m]".into(), "c.left.N [N]".into()],
            &[&t, &y, &n],
        )
        .unwrap();
        Channels::read(&dir.join("channels.csv")).unwrap()
    }

    /// Time plots: display units, the time axis ending with the record, the distance on top,
    /// the run-in shaded, ± the flange clearance on the wheelset channel only.
    #[test]
    fn time_plot_units_axes_and_flange_clearance() {
        let dir = tempfile::tempdir().unwrap();
        let ch = sine_channels(dir.path(), 100.0, 37);
        let map: std::collections::BTreeMap<String, f64> = [("ws.y".to_string(), 6.3e-3)].into();
        let ctx = TimeContext {
            speed: Some(30.0),
            run_in_s: 2.0,
            flange_clearance: Some(&map),
        };
        let p = time_plot("lateral", &ch, &["ws.y".into()], &ctx);
        assert_eq!(p.y_label, "lateral displacement [mm]");
        assert_eq!(p.x_range, Some((0.0, 37.0)));
        let top = p.series[0].y.iter().copied().fold(0.0, f64::max);
        assert!((top - 4.0).abs() < 0.01, "{top}");
        assert_eq!(p.hlines.len(), 2);
        assert_eq!((p.hlines[0].at, p.hlines[1].at), (6.3, -6.3));
        assert_eq!(p.hlines[0].label, "flange clearance ±6.3 mm");
        assert_eq!(p.shades.len(), 1);
        let svg = p.to_svg();
        assert!(
            svg.contains(">distance [m]<") && svg.contains(">1000<"),
            "{svg}"
        );
        let q = time_plot("loads", &ch, &["c.left.N".into()], &ctx);
        assert_eq!(q.y_label, "normal force [kN]");
        assert!(q.hlines.is_empty());
        let ctx_far = TimeContext {
            speed: Some(300.0),
            ..ctx
        };
        assert!(
            time_plot("far", &ch, &["ws.y".into()], &ctx_far)
                .to_svg()
                .contains(">distance [km]<")
        );
    }

    /// The PSD's range fits the peak-search band, not the low-pass roll-off: a spectrum that
    /// falls by twelve decades above the band gets a y axis of a few decades.
    #[test]
    fn psd_range_fits_the_search_band_and_references_are_drawn() {
        let frequency: Vec<f64> = (0..=200).map(|k| 0.1 * f64::from(k)).collect();
        let density: Vec<f64> = frequency
            .iter()
            .map(|&f| {
                if f <= 10.0 {
                    1e-2 / (1.0 + ((f - 3.0) / 0.5).powi(2)) + 1e-4
                } else {
                    1e-14
                }
            })
            .collect();
        let psd = super::super::psd::Psd {
            frequency,
            density,
            nperseg: 2000,
            nsegments: 10,
            fs: 200.0,
        };
        let peaks = super::super::psd::find_peaks(&psd, 0.5, 10.0, 3, 0.3);
        let s = ChannelSpectrum {
            name: "ws_ay".into(),
            unit: "m/s^2".into(),
            psd,
            peaks,
            peak_min_hz: 0.5,
        };
        let refs = vec![ReferenceComparison {
            label: "wheelset lateral".into(),
            channel: "ws_ay".into(),
            model_hz: Some(3.0),
            peak_min_hz: 0.5,
            values: vec![("measured".into(), 4.93), ("modelled".into(), 4.38)],
            source: None,
        }];
        let p = psd_plot("PSD", &[&s], &refs, 20.0, 10.0);
        let (lo, hi) = p.y_range.unwrap();
        assert_eq!((lo, hi), (1e-5, 0.1));
        assert_eq!(p.y_label, "PSD of lateral acceleration [(m/s²)²/Hz]");
        assert_eq!(p.vlines.len(), 2);
        assert_eq!(p.vlines[0].tag, "4.93");
        assert_ne!(p.vlines[0].dash, p.vlines[1].dash);
        assert_eq!(p.annotations.len(), 1);
        // a reference of another channel is not drawn
        let other = psd_plot(
            "PSD",
            &[&s],
            &[ReferenceComparison {
                channel: "x".into(),
                ..refs[0].clone()
            }],
            20.0,
            10.0,
        );
        assert!(other.vlines.is_empty());
    }
}
