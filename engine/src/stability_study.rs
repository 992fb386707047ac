//! The `engine stability` study: the linear modes at the model's speed, a speed sweep with the
//! linear critical speed, and optionally a nonlinear critical speed from a run stepped down in
//! speed; its tables as text, and `modes.csv`, `scan.csv`, `damping.svg`, `stability.md` (and
//! `ramp.csv`) in the output directory. The command line only maps its flags to
//! [`StudyOptions`] and prints what [`run_study`] reports.

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::analysis::modes::ScanOptions;
use crate::analysis::report::{markdown_table, modes_table};
use crate::diag::{Error, Location};
use crate::output::plot::{Plot, Series, Style};
use crate::output::write_atomic;
use crate::stability::{SpeedSweep, SweepPoint, csv_cell, modes_csv};

/// What to study (units as on the command line: speeds in km/h).
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// The model file.
    pub model: PathBuf,
    /// Parameter overrides `name=value`.
    pub set: Vec<String>,
    /// Speeds of the sweep [km/h]: `start:step:end`, `a,b,c` or one value.
    pub speeds: String,
    /// Oscillatory modes below this damped frequency are not candidates for hunting [Hz].
    pub min_frequency: f64,
    /// Output directory (default `out/<model file stem>/stability`).
    pub out: Option<PathBuf>,
    /// Speeds of the nonlinear ramp [km/h], `lo:step:hi`, run from hi to lo.
    pub ramp: Option<String>,
    /// Simulated time per ramp speed [s].
    pub dwell: f64,
    /// Coordinate measured in the ramp (default: the first lateral coordinate).
    pub coordinate: Option<String>,
    /// Amplitude below which the oscillation has collapsed [m or rad].
    pub threshold: f64,
}

fn bad(msg: impl Into<String>) -> Error {
    Error::input(Location::None, msg)
}

fn scan_rows(points: &[SweepPoint]) -> Vec<Vec<String>> {
    points
        .iter()
        .map(|p| {
            vec![
                format!("{:.1}", p.point.speed * 3.6),
                format!("{:.3}", p.point.speed),
                format!("{:.5}", p.point.damping_ratio),
                format!("{:.4}", p.point.frequency_hz),
                p.dominant.join(", "),
            ]
        })
        .collect()
}

fn scan_csv(sweep: &SpeedSweep) -> String {
    let mut s =
        String::from("speed [km/h],speed [m/s],least_damping_ratio [-],frequency [Hz],dominant\n");
    for p in &sweep.points {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e},{}",
            p.point.speed * 3.6,
            p.point.speed,
            p.point.damping_ratio,
            p.point.frequency_hz,
            csv_cell(&p.dominant.join(" "))
        );
    }
    s
}

fn critical_text(sweep: &SpeedSweep) -> String {
    match (&sweep.critical, sweep.unstable_at_first_speed) {
        (Some(c), _) => format!(
            "linear critical speed {:.2} km/h ({:.3} m/s), hunting frequency {:.3} Hz ({})",
            c.point.speed * 3.6,
            c.point.speed,
            c.point.frequency_hz,
            c.dominant.join(", ")
        ),
        (None, true) => format!(
            "no linear critical speed: the least-damped mode is already unstable at the first speed ({:.1} km/h)",
            sweep.points[0].point.speed * 3.6
        ),
        (None, false) => format!(
            "no linear critical speed up to {:.1} km/h: every scanned speed is stable",
            sweep.points[sweep.points.len() - 1].point.speed * 3.6
        ),
    }
}

/// Run the study; `say` receives each block of text as soon as it is computed (the modes
/// before the sweep, the sweep before the ramp). Returns the output directory.
pub fn run_study(o: &StudyOptions, say: &mut dyn FnMut(&str)) -> Result<PathBuf, Error> {
    let speeds =
        crate::stability::parse_speeds_kmh(&o.speeds).map_err(|m| bad(format!("--speeds: {m}")))?;
    if !(o.min_frequency.is_finite() && o.min_frequency >= 0.0) {
        return Err(bad(format!(
            "--min-frequency must be a non-negative number of Hz (found {})",
            o.min_frequency
        )));
    }
    let ramp = o
        .ramp
        .as_deref()
        .map(|r| {
            crate::stability::parse_speeds_kmh(r)
                .map(|mut v| {
                    v.reverse();
                    v
                })
                .map_err(|m| bad(format!("--ramp: {m}")))
        })
        .transpose()?;
    for (name, v) in [("dwell", o.dwell), ("threshold", o.threshold)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(format!(
                "--{name} must be a positive number (found {v})"
            )));
        }
    }
    let spec = crate::pipeline::load_spec(&o.model, &o.set)?;
    // Linear stability is about the vehicle on the ideal tangent track: the irregularities of a
    // `track:` section would move the equilibrium off centre (the nonlinear ramp keeps them).
    let mut linear_spec = spec.clone();
    let without_track = linear_spec.track.take().is_some();
    let model = crate::compile::compile(&linear_spec)?;
    let stem = o
        .model
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let out = o
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(stem).join("stability"));
    std::fs::create_dir_all(&out)
        .map_err(|e| Error::io(format!("cannot create {}", out.display()), e))?;

    let lin = crate::stability::linearise(&model)?;
    let modes = crate::stability::modes_of(&lin)?;
    let table = modes_table(&modes, 0.1, 4);
    say(&format!(
        "{}: {} degrees of freedom, {} states, linearised at the static equilibrium ({} Newton iterations) at {:.2} km/h\n",
        model.name,
        model.ndof(),
        model.nstates(),
        lin.iterations,
        model.speed * 3.6,
    ));
    say("\n");
    say(&table);

    let opts = ScanOptions {
        min_frequency_hz: o.min_frequency,
        ..ScanOptions::default()
    };
    if without_track {
        say(
            "note: linearised on the ideal tangent track; the model's track irregularities are left out\n",
        );
    }
    for n in model.linearisation_notes() {
        say(&format!("warning: {n}\n"));
    }
    let sweep = crate::stability::speed_scan(&linear_spec, &speeds, &opts)?;
    let header = [
        "speed [km/h]",
        "speed [m/s]",
        "least ζ",
        "f [Hz]",
        "dominant coordinates",
    ];
    let scan_table = markdown_table(&header, &scan_rows(&sweep.points));
    let crit = critical_text(&sweep);
    say("\n");
    say(&scan_table);
    say("\n");
    say(&format!("{crit}\n"));

    // files
    let put = |name: &str, text: &str| write_atomic(&out.join(name), text.as_bytes());
    put("modes.csv", &modes_csv(&modes))?;
    put("scan.csv", &scan_csv(&sweep))?;
    let x: Vec<f64> = sweep.points.iter().map(|p| p.point.speed * 3.6).collect();
    let z: Vec<f64> = sweep.points.iter().map(|p| p.point.damping_ratio).collect();
    let mut plot = Plot::new(
        format!("{}: least-damped oscillatory mode", model.name),
        "speed [km/h]",
        "damping ratio ζ [-]",
    )
    .with(Series::new("least ζ", x.clone(), z).style(Style::LineMarkers))
    .with(
        Series::new("ζ = 0", vec![x[0], x[x.len() - 1]], vec![0.0, 0.0])
            .style(Style::Dashed)
            .color("#777777"),
    );
    if let Some(c) = &sweep.critical {
        plot.annotate(
            c.point.speed * 3.6,
            0.0,
            format!(
                "{:.1} km/h, {:.2} Hz",
                c.point.speed * 3.6,
                c.point.frequency_hz
            ),
        );
    }
    plot.write_svg(&out.join("damping.svg"))?;
    let mut md = String::new();
    let _ = writeln!(md, "# Linear stability of {}\n", model.name);
    let _ = writeln!(
        md,
        "Model file `{}`; {} degrees of freedom, {} states. State matrix A = ∂f/∂y of y' = f(t, y) \
         from the symbolic Jacobian at the static equilibrium (NOTATION.md, Linearisation).\n",
        o.model.display(),
        model.ndof(),
        model.nstates()
    );
    let _ = writeln!(md, "## Modes at {:.2} km/h\n", model.speed * 3.6);
    md.push_str(&table);
    let _ = writeln!(
        md,
        "\n## Speed sweep\n\nLeast-damped oscillatory mode (damped frequency ≥ {} Hz) per speed; \
         the crossing of ζ = 0 refined by bisection ({} linearisations).\n",
        o.min_frequency, sweep.evaluations
    );
    md.push_str(&scan_table);
    let _ = writeln!(md, "\n**{crit}**\n\n![damping ratio vs speed](damping.svg)");
    if let Some(speeds) = ramp {
        let coordinate = o.coordinate.clone().unwrap_or_else(|| {
            model
                .dofs
                .iter()
                .find(|d| matches!(d.coord, crate::coords::Coord::Y))
                .map_or_else(|| model.dofs[0].name.clone(), |d| d.name.clone())
        });
        let opts = crate::stability::RampOptions {
            speeds,
            dwell: o.dwell,
            coordinate: coordinate.clone(),
            threshold: o.threshold,
            method: model.settings.method,
            rtol: model.settings.rtol,
            atol: model.settings.atol,
        };
        let r = crate::stability::stepped_ramp(&spec, &opts)?;
        let rows: Vec<Vec<String>> = r
            .steps
            .iter()
            .map(|s| {
                vec![
                    format!("{:.1}", s.speed * 3.6),
                    format!("{:.4e}", s.amplitude),
                    format!("{:.3}", s.trend),
                ]
            })
            .collect();
        let t = markdown_table(
            &[
                "speed [km/h]",
                &format!("amplitude of {coordinate}"),
                "last / middle third",
            ],
            &rows,
        );
        let verdict = match (r.sustained_down_to, r.collapsed_at) {
            (Some(lo), Some(c)) => format!(
                "nonlinear critical speed between {:.1} and {:.1} km/h: the oscillation of {coordinate} is sustained down to {:.1} km/h and collapses at {:.1} km/h",
                c * 3.6,
                lo * 3.6,
                lo * 3.6,
                c * 3.6
            ),
            (Some(lo), None) => format!(
                "the oscillation of {coordinate} is sustained at every ramp speed, down to {:.1} km/h: the nonlinear critical speed is lower",
                lo * 3.6
            ),
            (None, _) => format!(
                "no sustained oscillation of {coordinate} at the first ramp speed ({:.1} km/h): start higher or disturb more",
                opts.speeds[0] * 3.6
            ),
        };
        say("\n");
        say(&t);
        say("\n");
        say(&format!("{verdict}\n"));
        let _ = writeln!(
            md,
            "\n## Nonlinear critical speed (stepped ramp)\n\n{} s per speed, from the model's start state (its `initial:` offsets) at the first speed; amplitude = half the peak-to-peak excursion over the last third of each step; collapsed below {} or when it falls below {} of the middle third's.\n",
            o.dwell,
            o.threshold,
            crate::stability::MIN_SUSTAINED_TREND
        );
        md.push_str(&t);
        let _ = writeln!(md, "\n**{verdict}**");
        let mut csv = String::from("speed [km/h],amplitude,trend\n");
        for s in &r.steps {
            let _ = writeln!(csv, "{:e},{:e},{:e}", s.speed * 3.6, s.amplitude, s.trend);
        }
        put("ramp.csv", &csv)?;
    }
    put("stability.md", &md)?;
    say(&format!(
        "results: {}/{{modes.csv, scan.csv, damping.svg, stability.md}}\n",
        out.display(),
    ));
    Ok(out)
}
