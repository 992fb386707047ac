//! `engine contact` and `engine conicity`: parse arguments (lengths with an optional unit,
//! `1435mm`, `1.435m`, `0.445 m`; a bare number in the flag's documented unit) into the
//! library's options (SI) and print its report. All the work is in
//! `engine::contact::command`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use engine::contact::command::{
    ConicityOptions, ContactOptions, DeltaRSource, ProfileOptions, ProfileSource,
    parse_inclination, parse_range, run_conicity_command, run_contact_command,
};
use engine::contact::conicity::{ConicityMethod, DeltaRConvention};
use engine::contact::profile_io::ProfileFormat;
use engine::diag::{Error, Location};

/// Profile file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// By extension: .prw/.prr SIMPACK, .ban/.whl MiniProf, else a Y–Z table.
    Auto,
    /// Y–Z table in mm, y < 0 toward the flange/gauge face, z up.
    Yz,
    Simpack,
    Miniprof,
}

impl From<FormatArg> for ProfileFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Auto => ProfileFormat::Auto,
            FormatArg::Yz => ProfileFormat::YzUp,
            FormatArg::Simpack => ProfileFormat::Simpack,
            FormatArg::Miniprof => ProfileFormat::MiniProf,
        }
    }
}

/// The wheel/rail pair and the track.
#[derive(Args, Debug)]
pub struct ProfileArgs {
    /// Wheel profile of both wheels: S1002, or a file (.csv/.dat Y–Z, .prw SIMPACK, .whl MiniProf).
    #[arg(long, default_value = "S1002")]
    wheel: String,
    /// Left wheel profile (overrides --wheel).
    #[arg(long)]
    wheel_left: Option<String>,
    /// Right wheel profile (overrides --wheel).
    #[arg(long)]
    wheel_right: Option<String>,
    /// Rail profile of both rails: 54E1, 60E1, or a file (.csv/.dat Y–Z, .prr SIMPACK, .ban MiniProf).
    #[arg(long, default_value = "54E1")]
    rail: String,
    /// Left rail profile (overrides --rail).
    #[arg(long)]
    rail_left: Option<String>,
    /// Right rail profile (overrides --rail).
    #[arg(long)]
    rail_right: Option<String>,
    /// Format of wheel profile files.
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    wheel_format: FormatArg,
    /// Format of rail profile files.
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    rail_format: FormatArg,
    /// Flip the lateral axis of wheel profile files.
    #[arg(long)]
    mirror_wheel: bool,
    /// Flip the lateral axis of rail profile files.
    #[arg(long)]
    mirror_rail: bool,
    /// Rail inclination toward the track centre: 1:20, 1:30, 1:40, none, or an angle like 0.05rad.
    #[arg(long, default_value = "1:20")]
    inclination: String,
    /// Track gauge, measured --gauge-depth below the top of the rails: a length with a unit
    /// (1435mm, 1.435m), a bare number is in mm.
    #[arg(long, default_value = "1435mm", value_name = "LENGTH", num_args = 1..=2)]
    gauge: Vec<String>,
    /// Depth below the rail top at which the gauge is measured: a length with a unit (14mm),
    /// a bare number is in mm.
    #[arg(long, default_value = "14mm", value_name = "LENGTH", num_args = 1..=2)]
    gauge_depth: Vec<String>,
    /// The rail files are already placed in the centred wheel's profile frame (as EN 15302
    /// Annex D gives its rail); --gauge and --inclination are then not used.
    #[arg(long)]
    rail_in_wheel_frame: bool,
    /// Distance between the flange backs: a length with a unit (1360mm, 1.36m), a bare number
    /// is in mm.
    #[arg(long, default_value = "1360mm", value_name = "LENGTH", num_args = 1..=2)]
    flange_back: Vec<String>,
    /// Nominal rolling radius at the taping line of both wheels: a length with a unit (445mm,
    /// 0.445m), a bare number is in m.
    #[arg(long, default_value = "0.445m", value_name = "LENGTH", num_args = 1..=2)]
    radius: Vec<String>,
    /// Nominal rolling radius of the left wheel (overrides --radius): a length with a unit, a
    /// bare number is in m.
    #[arg(long, value_name = "LENGTH", num_args = 1..=2)]
    radius_left: Option<Vec<String>>,
    /// Nominal rolling radius of the right wheel (overrides --radius): a length with a unit, a
    /// bare number is in m.
    #[arg(long, value_name = "LENGTH", num_args = 1..=2)]
    radius_right: Option<Vec<String>>,
    /// Keep the wheelset level and lower each wheel on its own (no roll).
    #[arg(long)]
    no_roll: bool,
    /// Yaw angle of the wheelset: an angle with a unit (2mrad, 0.002rad, 0.1deg), a bare
    /// number is in mrad.
    #[arg(long, default_value = "0mrad", value_name = "ANGLE", num_args = 1..=2, allow_negative_numbers = true)]
    yaw: Vec<String>,
    /// Smoothing half-width for profiles read from files: a length with a unit (1mm), a bare
    /// number is in mm.
    #[arg(long, default_value = "1mm", value_name = "LENGTH", num_args = 1..=2)]
    smoothing: Vec<String>,
    /// Lateral displacements of the wheelset, start:step:end (y > 0 toward the left rail), in
    /// mm; a unit at the end applies to the whole range (-0.015:0.0001:0.015m), a unit on one
    /// value to that value.
    #[arg(long, default_value = "-15:0.1:15", allow_hyphen_values = true)]
    y_range: String,
}

fn arg_error(msg: impl Into<String>) -> Error {
    Error::input(Location::None, msg)
}

/// A unit and its size in the SI unit as a fraction `num / den` (`1435mm` is 1435 / 1000 m,
/// the same double as `1.435`).
type Unit = (&'static str, f64, f64);
/// Length units accepted on the command line, in metres.
const LENGTH_UNITS: [Unit; 4] = [
    ("mm", 1.0, 1e3),
    ("cm", 1.0, 1e2),
    ("m", 1.0, 1.0),
    ("um", 1.0, 1e6),
];
/// Angle units accepted on the command line, in radians.
const ANGLE_UNITS: [Unit; 4] = [
    ("mrad", 1.0, 1e3),
    ("urad", 1.0, 1e6),
    ("rad", 1.0, 1.0),
    ("deg", std::f64::consts::PI, 180.0),
];

/// The accepted unit names, for error messages ("mm, cm, m or um").
fn unit_list(units: &[Unit]) -> String {
    let names: Vec<&str> = units.iter().map(|u| u.0).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// Split `text` into its number and its unit suffix (possibly empty), both trimmed.
fn split_unit(text: &str) -> (&str, &str) {
    let t = text.trim();
    let at = t
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphabetic() || *c == 'µ')
        .last()
        .map_or(t.len(), |(i, _)| i);
    (t[..at].trim(), t[at..].trim())
}

/// A quantity given as `1435`, `1435mm`, `1.435 m` or in two words (`--gauge 1435 mm`), in
/// the SI unit of `units`; a bare number is in `bare` (one of `units`).
fn parse_quantity(flag: &str, words: &[String], units: &[Unit], bare: &str) -> Result<f64, Error> {
    let text = words.join(" ");
    let (number, unit) = split_unit(&text);
    let unit = if unit.is_empty() { bare } else { unit };
    let unit = if unit.contains('µ') {
        unit.replace('µ', "u")
    } else {
        unit.to_string()
    };
    let scale = units
        .iter()
        .find(|u| u.0 == unit)
        .map(|u| (u.1, u.2))
        .ok_or_else(|| {
            arg_error(format!(
                "--{flag} '{text}': unknown unit '{unit}'; accepted units: {} (a bare number is \
                 in {bare})",
                unit_list(units)
            ))
        })?;
    number
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .map(|v| v * scale.0 / scale.1)
        .ok_or_else(|| {
            arg_error(format!(
                "--{flag} '{text}': '{number}' is not a number (e.g. 1435mm, 0.445m; a bare \
                 number is in {bare})"
            ))
        })
}

/// A length flag [m]; a bare number is in `bare`.
fn length(flag: &str, words: &[String], bare: &str) -> Result<f64, Error> {
    parse_quantity(flag, words, &LENGTH_UNITS, bare)
}

/// A range or list of lengths (`-15:0.1:15`, `1,2,3`, `1:0.1:7.5mm`, `0.001:0.0001:0.0075m`)
/// rewritten in mm for the library's range parser: a unit at the end of the text applies to
/// every value without its own, a bare text is in mm.
fn lengths_in_mm(flag: &str, text: &str) -> Result<String, Error> {
    let last = text.rsplit([':', ',']).next().unwrap_or("");
    let (_, trailing) = split_unit(last);
    let default = if trailing.is_empty() { "mm" } else { trailing };
    let mut out = String::new();
    let mut rest = text;
    loop {
        let end = rest.find([':', ',']).unwrap_or(rest.len());
        let part = &rest[..end];
        let m = parse_quantity(flag, &[part.to_string()], &LENGTH_UNITS, default)?;
        let (number, unit) = split_unit(part);
        if unit == "mm" || (unit.is_empty() && default == "mm") {
            out.push_str(number); // already in mm: the text as given
        } else {
            out.push_str(&(m * 1e3).to_string());
        }
        if end == rest.len() {
            break;
        }
        out.push_str(&rest[end..=end]);
        rest = &rest[end + 1..];
    }
    Ok(out)
}

impl ProfileArgs {
    fn options(&self) -> Result<ProfileOptions, Error> {
        let pick =
            |one: &Option<String>, both: &str| ProfileSource::parse(one.as_deref().unwrap_or(both));
        let inclination = if self.rail_in_wheel_frame {
            0.0
        } else {
            parse_inclination(&self.inclination)
                .map_err(|m| arg_error(format!("--inclination {m}")))?
        };
        Ok(ProfileOptions {
            wheel: [
                pick(&self.wheel_left, &self.wheel),
                pick(&self.wheel_right, &self.wheel),
            ],
            rail: [
                pick(&self.rail_left, &self.rail),
                pick(&self.rail_right, &self.rail),
            ],
            wheel_format: self.wheel_format.into(),
            rail_format: self.rail_format.into(),
            mirror_wheel: self.mirror_wheel,
            mirror_rail: self.mirror_rail,
            inclination,
            gauge: if self.rail_in_wheel_frame {
                None
            } else {
                Some(length("gauge", &self.gauge, "mm")?)
            },
            gauge_depth: length("gauge-depth", &self.gauge_depth, "mm")?,
            flange_back: length("flange-back", &self.flange_back, "mm")?,
            radius: [
                length(
                    "radius-left",
                    self.radius_left.as_ref().unwrap_or(&self.radius),
                    "m",
                )?,
                length(
                    "radius-right",
                    self.radius_right.as_ref().unwrap_or(&self.radius),
                    "m",
                )?,
            ],
            roll: !self.no_roll,
            yaw: parse_quantity("yaw", &self.yaw, &ANGLE_UNITS, "mrad")?,
            smoothing: length("smoothing", &self.smoothing, "mm")?,
        })
    }

    /// (min, max, step) [m] of --y-range.
    fn y_range(&self) -> Result<(f64, f64, f64), Error> {
        let in_mm = lengths_in_mm("y-range", &self.y_range)?;
        let parts: Vec<&str> = in_mm.split(':').collect();
        let bad = || {
            arg_error(format!(
                "--y-range '{}': expected start:step:end in mm, e.g. -15:0.1:15",
                self.y_range
            ))
        };
        if parts.len() != 3 {
            return Err(bad());
        }
        let v: Vec<f64> = parts
            .iter()
            .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        Ok((v[0] * 1e-3, v[2] * 1e-3, v[1] * 1e-3))
    }
}

/// Arguments of `engine contact`.
#[derive(Args, Debug)]
pub struct ContactArgs {
    #[command(flatten)]
    profiles: ProfileArgs,
    /// Output directory for contact_table.csv and the plots.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Write the CSV only, no plots.
    #[arg(long)]
    no_plots: bool,
}

/// Δr sign conventions of a table file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConventionArg {
    /// y > 0 toward the left rail, Δr = r_left − r_right (the engine's, and contact_table.csv's).
    Engine,
    /// y > 0 toward the right rail, Δr = r_right − r_left (EN 15302 Annex E tables).
    En15302,
}

/// Conicity methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// EN 15302 Annex B: integration of the kinematic equation (harmonic linearisation).
    Harmonic,
    /// EN 15302 Annex C: linear regression of Δr over the oscillation.
    Regression,
}

/// Arguments of `engine conicity`.
#[derive(Args, Debug)]
pub struct ConicityArgs {
    /// A Δr table (columns y_mm, delta_r_mm) instead of a profile pair.
    #[arg(long)]
    delta_r: Option<PathBuf>,
    /// Sign convention of the --delta-r file (the conicity does not depend on it).
    #[arg(long, value_enum, default_value_t = ConventionArg::Engine)]
    delta_r_convention: ConventionArg,
    #[command(flatten)]
    profiles: ProfileArgs,
    /// Amplitudes, start:step:end or a comma list, in mm; a unit at the end applies to all
    /// (1:0.1:7.5mm, 0.001,0.003m), a unit on one value to that value.
    #[arg(long, default_value = "1:0.1:7.5")]
    amplitudes: String,
    /// Conicity method.
    #[arg(long, value_enum, default_value_t = MethodArg::Harmonic)]
    method: MethodArg,
    /// Output directory for conicity.csv and conicity.svg.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Write the CSV only, no plot.
    #[arg(long)]
    no_plots: bool,
}

pub fn run_contact(a: &ContactArgs) -> Result<(), Error> {
    let (y_min, y_max, y_step) = a.profiles.y_range()?;
    let opts = ContactOptions {
        profiles: a.profiles.options()?,
        y_min,
        y_max,
        y_step,
        out: a.out.clone(),
        plots: !a.no_plots,
    };
    let report = run_contact_command(&opts)?;
    print!("{}", report.summary());
    Ok(())
}

pub fn run_conicity(a: &ConicityArgs) -> Result<(), Error> {
    let source = if let Some(path) = &a.delta_r {
        DeltaRSource::File {
            path: path.clone(),
            convention: match a.delta_r_convention {
                ConventionArg::Engine => DeltaRConvention::Engine,
                ConventionArg::En15302 => DeltaRConvention::En15302,
            },
        }
    } else {
        let (y_min, y_max, y_step) = a.profiles.y_range()?;
        DeltaRSource::Profiles {
            profiles: Box::new(a.profiles.options()?),
            y_min,
            y_max,
            y_step,
        }
    };
    let amplitudes = parse_range(&lengths_in_mm("amplitudes", &a.amplitudes)?)
        .map_err(|m| arg_error(format!("--amplitudes {m}")))?
        .into_iter()
        .map(|v| v * 1e-3)
        .collect();
    let opts = ConicityOptions {
        source,
        amplitudes,
        method: match a.method {
            MethodArg::Harmonic => ConicityMethod::Harmonic,
            MethodArg::Regression => ConicityMethod::Regression,
        },
        out: a.out.clone(),
        plots: !a.no_plots,
    };
    let report = run_conicity_command(&opts)?;
    print!("{}", report.summary());
    Ok(())
}
