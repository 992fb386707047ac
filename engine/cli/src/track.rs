//! `engine track generate|stats|filter|chord`: argument parsing over `engine::track::commands`.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use engine::diag::{Error, Location};
use engine::track::commands::{
    chord_record, filter_record, generate_record, generation_comments, invert_chord_record,
    plot_psd, plot_record, record_irregularities, spectrum_from_arg, stats_report,
};
use engine::track::{BandSpec, Chord, SynthesisOptions, TrackRecord};

#[derive(Args, Debug)]
pub struct TrackArgs {
    #[command(subcommand)]
    command: TrackCommand,
}

#[derive(Subcommand, Debug)]
enum TrackCommand {
    /// Generate a synthetic track record from an irregularity spectrum.
    Generate(GenerateArgs),
    /// Standard deviation and peaks per section, optionally in a band.
    Stats(StatsArgs),
    /// Zero-phase band-pass of every channel by wavelength.
    Filter(FilterArgs),
    /// Apply a chord measuring system to a record, or reconstruct the track from chord data.
    Chord(ChordArgs),
}

#[derive(Args, Debug)]
struct GenerateArgs {
    /// german-low, german-high, fra-1 … fra-6, tbt3352, or a spectrum table file
    #[arg(long)]
    spectrum: String,
    /// Track length [m]
    #[arg(long)]
    length: f64,
    /// Sampling interval [m]
    #[arg(long, default_value_t = 0.25)]
    dx: f64,
    /// Wavelength band of the harmonics, min:max [m] or D1/D2/D3 (default: the spectrum's
    /// validity band within 4·dx … length)
    #[arg(long)]
    band: Option<String>,
    /// Seed of the random phases (xoshiro256**): the same seed gives the same track
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Distance of the first sample [m]
    #[arg(long, default_value_t = 0.0)]
    start: f64,
    /// Output record (CSV: distance_m in m, irregularity columns in mm)
    #[arg(long)]
    out: PathBuf,
    /// SVG plot of the channels against distance
    #[arg(long)]
    plot: Option<PathBuf>,
    /// SVG plot of the PSD against the target spectrum
    #[arg(long)]
    psd_plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct StatsArgs {
    /// Track record (CSV: distance_m in m, irregularity columns in mm)
    file: PathBuf,
    /// Filter to a band first: D1, D2, D3 or min:max [m]; several bands separated by commas
    /// (e.g. D1,D2,D3) give one report each, and the plots use the first
    #[arg(long)]
    band: Option<String>,
    /// Section length [m]
    #[arg(long, default_value_t = 200.0)]
    section: f64,
    /// Base of the twist [m] (EN 13848-1: typically 2–20 m)
    #[arg(long, default_value_t = 3.0)]
    twist_base: f64,
    /// SVG plot of the PSD of the record
    #[arg(long)]
    psd_plot: Option<PathBuf>,
    /// Target spectrum drawn on the PSD plot
    #[arg(long)]
    spectrum: Option<String>,
    /// SVG plot of the (filtered) channels against distance
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct FilterArgs {
    /// Track record (CSV: distance_m in m, irregularity columns in mm)
    file: PathBuf,
    /// D1, D2, D3 or min:max [m]
    #[arg(long)]
    band: String,
    /// Output record (CSV: distance_m in m, irregularity columns in mm)
    #[arg(long)]
    out: PathBuf,
    /// SVG plot of the filtered channels
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct ChordArgs {
    /// Track record (CSV: distance_m in m, irregularity columns in mm)
    file: PathBuf,
    /// Chord arms rear:front [m] about the measuring point
    #[arg(long, default_value = "5:5")]
    chord: String,
    /// Reconstruct the track from chord measurements instead (needs --band)
    #[arg(long)]
    invert: bool,
    /// Band of the reconstruction, D1, D2, D3 or min:max [m]
    #[arg(long)]
    band: Option<String>,
    /// Smallest chord gain |H| accepted inside the band when inverting
    #[arg(long, default_value_t = 0.3)]
    min_gain: f64,
    /// Output record (CSV: distance_m in m, irregularity columns in mm)
    #[arg(long)]
    out: PathBuf,
    /// SVG plot of the output channels
    #[arg(long)]
    plot: Option<PathBuf>,
}

fn arg_error(msg: String) -> Error {
    Error::input(Location::None, msg)
}

fn band(arg: &str) -> Result<BandSpec, Error> {
    BandSpec::parse(arg).map_err(arg_error)
}

pub fn run(args: TrackArgs) -> Result<(), Error> {
    match args.command {
        TrackCommand::Generate(a) => generate(&a),
        TrackCommand::Stats(a) => stats(&a),
        TrackCommand::Filter(a) => filter(&a),
        TrackCommand::Chord(a) => chord(&a),
    }
}

fn generate(a: &GenerateArgs) -> Result<(), Error> {
    let spectrum = spectrum_from_arg(&a.spectrum)?;
    // A named band resolves to one set of limits for all channels (D3: 70–200 m).
    let band = a
        .band
        .as_deref()
        .map(band)
        .transpose()?
        .map(|b| b.limits(true));
    let opts = SynthesisOptions {
        length: a.length,
        dx: a.dx,
        band,
        seed: a.seed,
        start: a.start,
    };
    let rec = generate_record(&spectrum, &opts)?;
    rec.write(&a.out, &generation_comments(&spectrum, &opts))?;
    let used = opts.effective_band(&spectrum).map_err(arg_error)?;
    let valid = spectrum.validity();
    if used.min < valid.min || used.max > valid.max {
        eprintln!(
            "note: the band {used} reaches outside the wavelengths {valid} the {} spectrum is stated for",
            spectrum.name()
        );
    }
    println!(
        "wrote {} ({} samples, {} spectrum, band {used}, seed {})",
        a.out.display(),
        rec.len(),
        spectrum.name(),
        a.seed
    );
    for (ch, x) in record_irregularities(&rec) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let target = spectrum.band_variance(ch, used).sqrt();
        println!(
            "  {:<12} sigma {:.3} mm (spectrum over the band: {:.3} mm)",
            ch.name(),
            1e3 * sd,
            1e3 * target
        );
    }
    if let Some(p) = &a.plot {
        plot_record(&rec, &format!("synthetic track, {}", spectrum.name()), p)?;
    }
    if let Some(p) = &a.psd_plot {
        plot_psd(&rec, Some(&spectrum), Some(used), p)?;
    }
    Ok(())
}

fn stats(a: &StatsArgs) -> Result<(), Error> {
    let rec = TrackRecord::read(&a.file)?;
    let bands: Vec<BandSpec> = match a.band.as_deref() {
        Some(list) => list.split(',').map(band).collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    // a report's problems come from this record with these options: name the file
    let in_file = |e: Error| match e {
        Error::Input(d) if d.location.prefix().is_none() => Error::input(
            engine::diag::Location::file(&a.file),
            format!(
                "{} (--twist-base {} m, --section {} m)",
                d.message, a.twist_base, a.section
            ),
        ),
        other => other,
    };
    if bands.is_empty() {
        print!(
            "{}",
            stats_report(&rec, None, a.section, a.twist_base).map_err(in_file)?
        );
    }
    for (k, b) in bands.iter().enumerate() {
        if k > 0 {
            println!();
        }
        print!(
            "{}",
            stats_report(&rec, Some(*b), a.section, a.twist_base).map_err(in_file)?
        );
    }
    let band = bands.first().copied();
    let target = a.spectrum.as_deref().map(spectrum_from_arg).transpose()?;
    if let Some(p) = &a.psd_plot {
        plot_psd(&rec, target.as_ref(), band.map(|b| b.limits(true)), p)?;
    }
    if let Some(p) = &a.plot {
        let shown = match band {
            Some(b) => filter_record(&rec, b),
            None => rec,
        };
        plot_record(&shown, &a.file.display().to_string(), p)?;
    }
    Ok(())
}

fn filter(a: &FilterArgs) -> Result<(), Error> {
    let rec = TrackRecord::read(&a.file)?;
    let b = band(&a.band)?;
    let out = filter_record(&rec, b);
    out.write(
        &a.out,
        &[format!(
            "{} band-passed to {b} (zero-phase Butterworth, 4th order per pass, -3 dB at the edges)",
            a.file.display()
        )],
    )?;
    println!("wrote {}", a.out.display());
    if let Some(p) = &a.plot {
        plot_record(&out, &format!("{} filtered to {b}", a.file.display()), p)?;
    }
    Ok(())
}

fn chord(a: &ChordArgs) -> Result<(), Error> {
    let rec = TrackRecord::read(&a.file)?;
    let c = Chord::parse(&a.chord).map_err(arg_error)?;
    let (out, what) = if a.invert {
        let b = a
            .band
            .as_deref()
            .ok_or_else(|| arg_error("--invert needs --band (e.g. 6:30)".into()))
            .and_then(band)?
            .limits(true);
        (
            invert_chord_record(&rec, c, b, a.min_gain)?,
            format!(
                "reconstructed from {}:{} m chord data in {b}",
                c.rear, c.front
            ),
        )
    } else {
        (
            chord_record(&rec, c),
            format!("as measured by a {}:{} m chord", c.rear, c.front),
        )
    };
    out.write(&a.out, &[format!("{} {what}", a.file.display())])?;
    println!("wrote {} ({what})", a.out.display());
    if let Some(p) = &a.plot {
        plot_record(&out, &format!("{} {what}", a.file.display()), p)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser, Debug)]
    struct Wrapper {
        #[command(subcommand)]
        command: TrackCommand,
    }

    fn track(args: &[&str]) -> Result<(), Error> {
        let w = Wrapper::try_parse_from(std::iter::once("track").chain(args.iter().copied()))
            .expect("arguments parse");
        run(TrackArgs { command: w.command })
    }

    fn scratch(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("engine-track-cli-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn the_documented_commands_run_end_to_end() {
        let d = scratch("e2e");
        let p = |f: &str| d.join(f).display().to_string();
        track(&[
            "generate",
            "--spectrum",
            "german-low",
            "--length",
            "1750",
            "--dx",
            "0.25",
            "--band",
            "3:70",
            "--seed",
            "1",
            "--out",
            &p("track.csv"),
            "--plot",
            &p("track.svg"),
            "--psd-plot",
            &p("psd.svg"),
        ])
        .unwrap();
        let rec = TrackRecord::read(&d.join("track.csv")).unwrap();
        assert_eq!(rec.len(), 7001);
        track(&[
            "stats",
            &p("track.csv"),
            "--band",
            "D1,D2,D3",
            "--psd-plot",
            &p("s.svg"),
            "--spectrum",
            "german-low",
        ])
        .unwrap();
        track(&[
            "filter",
            &p("track.csv"),
            "--band",
            "3:70",
            "--out",
            &p("f.csv"),
        ])
        .unwrap();
        track(&[
            "chord",
            &p("track.csv"),
            "--chord",
            "5:5",
            "--out",
            &p("c.csv"),
        ])
        .unwrap();
        track(&[
            "chord",
            &p("c.csv"),
            "--invert",
            "--band",
            "6:30",
            "--out",
            &p("i.csv"),
        ])
        .unwrap();
        for f in ["track.svg", "psd.svg", "s.svg", "f.csv", "c.csv", "i.csv"] {
            assert!(d.join(f).is_file(), "{f}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn bad_input_is_reported_with_file_and_line() {
        let d = scratch("bad");
        let bad = d.join("bad.csv");
        std::fs::write(&bad, "distance_m,gauge_mm\n0,1\n0.25,2\n0.5,NaN\n").unwrap();
        let e = track(&["stats", &bad.display().to_string()]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.to_string()
                .ends_with("bad.csv:4:5: value 'NaN' is not a finite number"),
            "{e}"
        );
        let e = track(&[
            "generate",
            "--spectrum",
            "german-mid",
            "--length",
            "100",
            "--out",
            "x.csv",
        ])
        .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.to_string().contains("unknown spectrum 'german-mid'"),
            "{e}"
        );
        let e = track(&[
            "filter",
            &bad.display().to_string(),
            "--band",
            "70:3",
            "--out",
            "y.csv",
        ])
        .unwrap_err();
        assert_eq!(e.exit_code(), 2);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
