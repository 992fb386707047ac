//! The work behind `engine contact` and `engine conicity`: build a wheelset/track set-up from
//! profile names or files, compute the contact table or the conicity curve, write CSV files and
//! SVG plots, and return a report the CLI prints. The CLI only parses arguments (lengths and
//! angles with a unit, or bare numbers in each flag's documented unit) into these options (SI)
//! and prints the report.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::conicity::{
    ConicityMethod, ConicityPoint, DeltaRConvention, DeltaRFunction, equivalent_conicity,
};
use super::geometry::{ContactGeometry, ContactSetup, LEFT, RIGHT, RailPosition, SIDE_NAMES};
use super::profile::{DEFAULT_MAX_ANGLE_DEG, FitOptions, RailProfile, WheelProfile};
use super::profile_io::{ProfileFormat, ReadOptions, read_rail_with, read_wheel_with};
use super::table::{ContactTable, LateralGrid};
use crate::diag::{Error, Location};
use crate::output::plot::{Plot, Series, Style};
use crate::output::write_csv;

/// A wheel or rail profile: a built-in name or a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ProfileSource {
    /// `S1002` (wheel); `54E1`, `60E1` (rails).
    Named(String),
    File(PathBuf),
}

impl ProfileSource {
    /// A built-in name (case-insensitive) or else a path.
    pub fn parse(s: &str) -> Self {
        let lower = s.trim().to_ascii_lowercase();
        if analytic_parameter(&lower, "cone").is_some()
            || analytic_parameter(&lower, "knife_edge").is_some()
        {
            return Self::Named(lower);
        }
        match s.to_ascii_uppercase().as_str() {
            "S1002" | "54E1" | "60E1" => Self::Named(s.to_ascii_uppercase()),
            _ => Self::File(PathBuf::from(s)),
        }
    }
}

/// The built-in wheel profiles, as a model file or the command line names them.
pub const BUILTIN_WHEELS: &[&str] = &["S1002", "cone(λ)"];
/// The built-in rail profiles.
pub const BUILTIN_RAILS: &[&str] = &["54E1", "60E1", "knife_edge(ρ)"];

/// The built-in profiles of `what` ("wheel" or "rail").
pub fn builtin_profiles(what: &str) -> &'static [&'static str] {
    if what == "wheel" {
        BUILTIN_WHEELS
    } else {
        BUILTIN_RAILS
    }
}

/// The message for a profile written as a bare name (no directory, no extension) that is
/// neither built in nor an existing file; `None` otherwise (a missing or unreadable file is
/// then reported by its reader). `given` is the text as written, `what` "wheel" or "rail".
pub fn unknown_profile(given: &str, path: &Path, what: &str) -> Option<String> {
    // a text with a directory or an extension is meant as a path: its reader says it is missing
    let looks_like_a_name = !given.contains(['/', '\\', '.']);
    if path.exists() || !looks_like_a_name {
        return None;
    }
    let builtins = builtin_profiles(what);
    // the parametric profiles are matched by their function name
    let names: Vec<&str> = builtins
        .iter()
        .map(|b| b.split('(').next().unwrap_or(b))
        .collect();
    // the UIC names of the rails EN 13674-1 renamed
    let renamed = match given
        .to_ascii_uppercase()
        .replace([' ', '_', '-'], "")
        .as_str()
    {
        "UIC60" if what == "rail" => Some("60E1"),
        "UIC54" if what == "rail" => Some("54E1"),
        _ => None,
    };
    let hint = renamed
        .map(|r| format!("; did you mean '{r}' (the EN 13674-1 name of {given})?"))
        .or_else(|| {
            crate::diag::closest(given, &names)
                .and_then(|n| builtins.iter().find(|b| b.starts_with(n)))
                .map(|b| format!("; did you mean '{b}'?"))
        })
        .unwrap_or_default();
    Some(format!(
        "'{given}' is neither a built-in {what} profile nor a file ({} not found); built-in {what} \
         profiles: {}{hint}",
        path.display(),
        builtins.join(", ")
    ))
}

/// Everything that defines the profile pair and the track, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileOptions {
    /// Wheel profiles `[left, right]`.
    pub wheel: [ProfileSource; 2],
    /// Rail profiles `[left, right]`.
    pub rail: [ProfileSource; 2],
    pub wheel_format: ProfileFormat,
    pub rail_format: ProfileFormat,
    /// Flip the lateral axis of profile files.
    pub mirror_wheel: bool,
    pub mirror_rail: bool,
    /// Rail inclination [rad].
    pub inclination: f64,
    /// Gauge [m] measured `gauge_depth` below the rail tops, or `None` for rail files given in
    /// the centred wheel's frame (EN 15302 Annex D).
    pub gauge: Option<f64>,
    pub gauge_depth: f64,
    /// Flange-back spacing [m].
    pub flange_back: f64,
    /// Nominal rolling radii `[left, right]` [m].
    pub radius: [f64; 2],
    /// Include wheelset roll.
    pub roll: bool,
    /// Yaw angle [rad].
    pub yaw: f64,
    /// Smoothing half-width for profile files [m].
    pub smoothing: f64,
}

impl Default for ProfileOptions {
    /// The set-up of Touati et al. 2018: S1002 on 54E1, 1:20, gauge 1435 mm, flange backs 1360 mm,
    /// r0 = 0.445 m (Touati et al. 2018, Table 1 and §2).
    fn default() -> Self {
        Self {
            wheel: [
                ProfileSource::Named("S1002".into()),
                ProfileSource::Named("S1002".into()),
            ],
            rail: [
                ProfileSource::Named("54E1".into()),
                ProfileSource::Named("54E1".into()),
            ],
            wheel_format: ProfileFormat::Auto,
            rail_format: ProfileFormat::Auto,
            mirror_wheel: false,
            mirror_rail: false,
            inclination: (1.0_f64 / 20.0).atan(),
            gauge: Some(1.435),
            gauge_depth: 0.014,
            flange_back: 1.360,
            radius: [0.445; 2],
            roll: true,
            yaw: 0.0,
            smoothing: FitOptions::wheel().window,
        }
    }
}

/// Largest crown radius of a knife-edge rail [m] (rail crowns are 0.3 m at most).
const MAX_KNIFE_EDGE_RADIUS: f64 = 1.0;

/// The parameter of an analytic profile written `name(value)`, e.g. `cone(0.05)`.
fn analytic_parameter(s: &str, name: &str) -> Option<f64> {
    let inner = s
        .strip_prefix(name)?
        .trim()
        .strip_prefix('(')?
        .strip_suffix(')')?;
    inner
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
}

impl ProfileOptions {
    fn wheel_profile(&self, src: &ProfileSource) -> Result<WheelProfile, Error> {
        match src {
            ProfileSource::Named(n) if n == "S1002" => Ok(WheelProfile::s1002()),
            // a pure cone of conicity λ, ±60 mm about the taping line (analytic checks)
            ProfileSource::Named(n) if analytic_parameter(n, "cone").is_some() => {
                let lambda = analytic_parameter(n, "cone").unwrap_or_default();
                // a steeper cone has no running band at all (its grid would be empty)
                let steepest = FitOptions::wheel().max_angle.tan();
                if lambda >= steepest {
                    return Err(Error::input(
                        Location::None,
                        format!(
                            "{n}: the conicity must be below {steepest:.2} (tan {DEFAULT_MAX_ANGLE_DEG}°, the steepest running surface)"
                        ),
                    ));
                }
                Ok(WheelProfile::cone(lambda, -0.060, 0.060))
            }
            ProfileSource::Named(n) => Err(Error::input(
                Location::None,
                format!("'{n}' is a rail profile; built-in wheel profiles: S1002"),
            )),
            ProfileSource::File(p) => {
                if let Some(m) = unknown_profile(&p.to_string_lossy(), p, "wheel") {
                    return Err(Error::input(Location::None, m));
                }
                let mut o = ReadOptions::wheel(self.wheel_format);
                o.mirror = self.mirror_wheel;
                o.fit.window = self.smoothing;
                read_wheel_with(p, &o)
            }
        }
    }

    fn rail_profile(&self, src: &ProfileSource) -> Result<RailProfile, Error> {
        match src {
            ProfileSource::Named(n) if n == "54E1" => Ok(RailProfile::rail_54e1()),
            ProfileSource::Named(n) if n == "60E1" => Ok(RailProfile::rail_60e1()),
            // a knife-edge rail with a crown of radius ρ [m] (analytic checks)
            ProfileSource::Named(n) if analytic_parameter(n, "knife_edge").is_some() => {
                let rho = analytic_parameter(n, "knife_edge").unwrap_or_default();
                // the crown is drawn every 0.01 mm: a radius in mm instead of m would
                // allocate billions of points
                if rho > MAX_KNIFE_EDGE_RADIUS {
                    return Err(Error::input(
                        Location::None,
                        format!(
                            "{n}: the crown radius is in metres and at most {MAX_KNIFE_EDGE_RADIUS} m"
                        ),
                    ));
                }
                Ok(RailProfile::knife_edge(rho))
            }
            ProfileSource::Named(n) => Err(Error::input(
                Location::None,
                format!("'{n}' is a wheel profile; built-in rail profiles: 54E1, 60E1"),
            )),
            ProfileSource::File(p) => {
                if let Some(m) = unknown_profile(&p.to_string_lossy(), p, "rail") {
                    return Err(Error::input(Location::None, m));
                }
                let mut o = ReadOptions::rail(self.rail_format);
                o.mirror = self.mirror_rail;
                o.fit.window = self.smoothing;
                read_rail_with(p, &o)
            }
        }
    }

    /// Read the profiles and assemble the contact set-up.
    pub fn setup(&self) -> Result<ContactSetup, Error> {
        let wl = self.wheel_profile(&self.wheel[LEFT])?;
        let wr = if self.wheel[RIGHT] == self.wheel[LEFT] {
            wl.clone()
        } else {
            self.wheel_profile(&self.wheel[RIGHT])?
        };
        let rl = self.rail_profile(&self.rail[LEFT])?;
        let rr = if self.rail[RIGHT] == self.rail[LEFT] {
            rl.clone()
        } else {
            self.rail_profile(&self.rail[RIGHT])?
        };
        let mut rail_fit = FitOptions::rail();
        rail_fit.window = self.smoothing;
        for (what, v) in [
            ("flange-back spacing", self.flange_back),
            ("gauge depth", self.gauge_depth),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    Location::None,
                    format!("{what} must be positive"),
                ));
            }
        }
        if let Some(g) = self.gauge
            && !(g > 1.0 && g < 2.0)
        {
            return Err(Error::input(
                Location::None,
                format!("gauge {} mm is not plausible (1000–2000 mm)", g * 1e3),
            ));
        }
        Ok(ContactSetup {
            wheels: [wl, wr],
            radius: self.radius,
            flange_back_spacing: self.flange_back,
            rails: [rl, rr],
            inclination: self.inclination,
            rail_position: self.gauge.map_or(RailPosition::WheelFrame, |gauge| {
                RailPosition::Gauge {
                    gauge,
                    depth: self.gauge_depth,
                }
            }),
            roll: self.roll,
            yaw: self.yaw,
            two_point_gap: super::geometry::DEFAULT_TWO_POINT_GAP,
            rail_fit,
        })
    }
}

/// Options of `engine contact`.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactOptions {
    pub profiles: ProfileOptions,
    /// Lateral range and step [m].
    pub y_min: f64,
    pub y_max: f64,
    pub y_step: f64,
    /// Output directory (created if needed).
    pub out: PathBuf,
    /// Write the SVG plots too.
    pub plots: bool,
}

impl Default for ContactOptions {
    fn default() -> Self {
        Self {
            profiles: ProfileOptions::default(),
            y_min: -0.015,
            y_max: 0.015,
            y_step: 1e-4,
            out: PathBuf::from("."),
            plots: true,
        }
    }
}

/// What `engine contact` computed and wrote.
#[derive(Debug, Clone)]
pub struct ContactReport {
    pub table: ContactTable,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Conicity (integration method) at 1…6 mm where the table covers it.
    pub conicity: Vec<ConicityPoint>,
}

impl ContactReport {
    /// A few lines for the terminal.
    pub fn summary(&self) -> String {
        let t = &self.table;
        let i = &t.info;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "contact table: {} positions, y = {:.2} … {:.2} mm in steps of {:.3} mm",
            t.len(),
            t.grid.y_min * 1e3,
            t.grid.y_max() * 1e3,
            t.grid.step * 1e3
        );
        let _ = writeln!(
            s,
            "  wheels {} / {} (left / right), rails {} / {}, inclination {:.5} rad, gauge {}, flange backs {:.1} mm, r0 {:.4} / {:.4} m, roll {}",
            i.wheel[LEFT],
            i.wheel[RIGHT],
            i.rail[LEFT],
            i.rail[RIGHT],
            i.inclination,
            if i.gauge.is_nan() {
                "as in the rail files (wheel frame)".to_string()
            } else {
                format!(
                    "{:.2} mm at {:.1} mm depth",
                    i.gauge * 1e3,
                    i.gauge_depth * 1e3
                )
            },
            i.flange_back_spacing * 1e3,
            i.radius[LEFT],
            i.radius[RIGHT],
            if i.roll { "included" } else { "excluded" }
        );
        let c = t.len() / 2;
        let _ = writeln!(
            s,
            "  at y = {:.2} mm: contact at s = {:.2} mm on the left wheel, {:.2} mm on the left rail; γ = {:.4} rad",
            t.y[c] * 1e3,
            t.wheels[LEFT].wheel_s[c] * 1e3,
            t.wheels[LEFT].rail_v[c] * 1e3,
            t.wheels[LEFT].gamma[c]
        );
        for k in [LEFT, RIGHT] {
            let j: Vec<String> = (0..t.len())
                .filter(|&n| t.wheels[k].jump[n])
                .map(|n| format!("{:.2}", 0.5 * (t.y[n - 1] + t.y[n]) * 1e3))
                .collect();
            if !j.is_empty() {
                let _ = writeln!(
                    s,
                    "  {} contact point jumps near y = {} mm",
                    SIDE_NAMES[k],
                    j.join(", ")
                );
            }
        }
        if !self.conicity.is_empty() {
            let v: Vec<String> = self
                .conicity
                .iter()
                .map(|p| format!("{:.0} mm: {:.4}", p.amplitude * 1e3, p.tan_gamma_e))
                .collect();
            let _ = writeln!(
                s,
                "  equivalent conicity (EN 15302 integration): {}",
                v.join(", ")
            );
        }
        for f in &self.files {
            let _ = writeln!(s, "  wrote {}", f.display());
        }
        s
    }
}

/// `engine contact`: the contact table, its CSV and plots.
pub fn run_contact_command(opts: &ContactOptions) -> Result<ContactReport, Error> {
    let setup = opts.profiles.setup()?;
    let geometry = ContactGeometry::new(&setup)?;
    let grid = LateralGrid::new(opts.y_min, opts.y_max, opts.y_step)?;
    let table = ContactTable::compute(&geometry, &grid)?;
    let mut files = Vec::new();
    let csv = opts.out.join("contact_table.csv");
    table.write_csv(&csv)?;
    files.push(csv);
    if opts.plots {
        files.extend(write_contact_plots(&geometry, &table, &opts.out)?);
    }
    let dr = table.delta_r_function()?;
    let amax = dr.max_amplitude();
    let amps: Vec<f64> = (1..=6)
        .map(|k| f64::from(k) * 1e-3)
        .filter(|&a| a <= amax)
        .collect();
    // a Δr without oscillation (e.g. cylindrical wheels) has no conicity to show
    let conicity = equivalent_conicity(&dr, &amps, ConicityMethod::Harmonic).unwrap_or_default();
    Ok(ContactReport {
        table,
        files,
        conicity,
    })
}

/// Plots like figures 5–7 of Touati et al. 2018: contact points on the profiles, Δr and the contact
/// angles over y.
fn write_contact_plots(
    geometry: &ContactGeometry,
    t: &ContactTable,
    out: &Path,
) -> Result<Vec<PathBuf>, Error> {
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let y = mm(&t.y);
    let mut files = Vec::new();

    let dr = Plot::new(
        "Rolling-radius difference",
        "lateral displacement y [mm]",
        "Δr = r_left − r_right [mm]",
    )
    .with(Series::new("Δr", y.clone(), mm(&t.delta_r)));
    let p = out.join("delta_r.svg");
    dr.write_svg(&p)?;
    files.push(p);

    let ga = Plot::new(
        "Contact angles",
        "lateral displacement y [mm]",
        "contact angle γ [rad]",
    )
    .with(Series::new("left", y.clone(), t.wheels[LEFT].gamma.clone()))
    .with(Series::new("right", y.clone(), t.wheels[RIGHT].gamma.clone()).style(Style::Dashed));
    let p = out.join("contact_angles.svg");
    ga.write_svg(&p)?;
    files.push(p);

    let ro = Plot::new(
        "Rolling radii and roll angle",
        "lateral displacement y [mm]",
        "r − r0 [mm]; roll × 10³ [rad]",
    )
    .with(Series::new(
        "r_left − r0",
        y.clone(),
        t.wheels[LEFT]
            .radius
            .iter()
            .map(|r| (r - t.info.radius[LEFT]) * 1e3)
            .collect(),
    ))
    .with(Series::new(
        "r_right − r0",
        y.clone(),
        t.wheels[RIGHT]
            .radius
            .iter()
            .map(|r| (r - t.info.radius[RIGHT]) * 1e3)
            .collect(),
    ))
    .with(
        Series::new(
            "roll × 10³",
            y.clone(),
            t.roll.iter().map(|r| r * 1e3).collect(),
        )
        .style(Style::Dashed),
    );
    let p = out.join("rolling_radii.svg");
    ro.write_svg(&p)?;
    files.push(p);

    for k in [LEFT, RIGHT] {
        let p = out.join(format!("contact_points_{}.svg", SIDE_NAMES[k]));
        contact_point_plot(geometry, t, k).write_svg(&p)?;
        files.push(p);
    }
    Ok(files)
}

/// Wheel (centred, lifted by a fixed offset for legibility) and rail profiles with the contact
/// points of every position joined by lines, in side-local track coordinates.
fn contact_point_plot(geometry: &ContactGeometry, t: &ContactTable, k: usize) -> Plot {
    const LIFT: f64 = 10.0; // mm
    let rail = &geometry.rails[k];
    let w = &geometry.setup.wheels[k];
    let d = geometry.taping_line[k];
    let r0 = geometry.setup.radius[k];
    // height of the wheel at the centred position, in side-local coordinates
    let zc = t.info.z_centred;
    let wheel_at = |s: f64, f: f64| [(d + s) * 1e3, (zc - r0 - f) * 1e3 + LIFT];
    let mut p = Plot::new(
        format!(
            "Contact points, {} wheel and rail (wheel lifted by {LIFT} mm)",
            SIDE_NAMES[k]
        ),
        "distance from the track centre |y| [mm]",
        "height [mm]",
    );
    p.equal_aspect = true;
    p.height = 600.0;
    let (band_lo, band_hi) = (rail.height.x_min(), rail.height.x_max());
    let rail_pts: Vec<&[f64; 2]> = rail
        .outline
        .iter()
        .filter(|q| q[0] >= band_lo - 0.003 && q[0] <= band_hi + 0.003 && q[1] > -0.03)
        .collect();
    p.push(
        Series::new(
            format!("rail {}", rail.name),
            rail_pts.iter().map(|q| q[0] * 1e3).collect(),
            rail_pts.iter().map(|q| q[1] * 1e3).collect(),
        )
        .color("#444"),
    );
    let wheel_pts: Vec<[f64; 2]> = w
        .outline
        .iter()
        .map(|q| wheel_at(q[0], q[1]))
        .filter(|q| q[1] < 40.0 + LIFT)
        .collect();
    p.push(
        Series::new(
            format!("wheel {}", w.name),
            wheel_pts.iter().map(|q| q[0]).collect(),
            wheel_pts.iter().map(|q| q[1]).collect(),
        )
        .color("#1f77b4"),
    );
    // one line per position from the rail contact to the wheel contact, every position shown
    // with markers at both ends, lines thinned to about 60
    let col = &t.wheels[k];
    let every = (t.len() / 60).max(1);
    let (mut rx, mut rz, mut wx, mut wz) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..t.len() {
        let eta = col.y_track[i].abs();
        let (a, b) = (eta * 1e3, col.z_track[i] * 1e3);
        let f = w.radius_increase.value(col.wheel_s[i]);
        let q = wheel_at(col.wheel_s[i], f);
        rx.push(a);
        rz.push(b);
        wx.push(q[0]);
        wz.push(q[1]);
        if i % every == 0 {
            p.push(Series::new("", vec![a, q[0]], vec![b, q[1]]).color("#bbb"));
        }
    }
    p.push(
        Series::new("contact on rail", rx, rz)
            .style(Style::Markers)
            .color("#d62728"),
    );
    p.push(
        Series::new("contact on wheel", wx, wz)
            .style(Style::Markers)
            .color("#2ca02c"),
    );
    p
}

/// Where `engine conicity` takes Δr from.
#[derive(Debug, Clone, PartialEq)]
pub enum DeltaRSource {
    /// A Δr table file.
    File {
        path: PathBuf,
        convention: DeltaRConvention,
    },
    /// A profile pair through the contact search, on the given lateral grid [m].
    Profiles {
        profiles: Box<ProfileOptions>,
        y_min: f64,
        y_max: f64,
        y_step: f64,
    },
}

/// Options of `engine conicity`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConicityOptions {
    pub source: DeltaRSource,
    /// Amplitudes [m].
    pub amplitudes: Vec<f64>,
    pub method: ConicityMethod,
    pub out: PathBuf,
    pub plots: bool,
}

/// What `engine conicity` computed and wrote.
#[derive(Debug, Clone)]
pub struct ConicityReport {
    pub points: Vec<ConicityPoint>,
    pub method: ConicityMethod,
    pub files: Vec<PathBuf>,
    /// Where Δr came from, for the printout.
    pub source: String,
}

impl ConicityReport {
    /// The table for the terminal.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "equivalent conicity ({}) from {}",
            match self.method {
                ConicityMethod::Harmonic => "EN 15302 Annex B, integration",
                ConicityMethod::Regression => "EN 15302 Annex C, linear regression",
            },
            self.source
        );
        let _ = writeln!(s, "amplitude_mm  tan_gamma_e");
        for p in &self.points {
            let _ = writeln!(s, "{:12.3}  {:.5}", p.amplitude * 1e3, p.tan_gamma_e);
        }
        for f in &self.files {
            let _ = writeln!(s, "wrote {}", f.display());
        }
        s
    }
}

/// `engine conicity`: tan γe over the amplitudes, CSV and plot.
pub fn run_conicity_command(opts: &ConicityOptions) -> Result<ConicityReport, Error> {
    let (dr, source) = match &opts.source {
        DeltaRSource::File { path, convention } => (
            DeltaRFunction::read(path, *convention)?,
            format!("the Δr table {}", path.display()),
        ),
        DeltaRSource::Profiles {
            profiles,
            y_min,
            y_max,
            y_step,
        } => {
            let setup = profiles.setup()?;
            let g = ContactGeometry::new(&setup)?;
            let t = ContactTable::compute(&g, &LateralGrid::new(*y_min, *y_max, *y_step)?)?;
            let name = format!(
                "{} on {}, inclination {:.5} rad, roll {}",
                t.info.wheel[LEFT],
                t.info.rail[LEFT],
                t.info.inclination,
                if t.info.roll { "included" } else { "excluded" }
            );
            (t.delta_r_function()?, name)
        }
    };
    let points = equivalent_conicity(&dr, &opts.amplitudes, opts.method)?;
    let mut files = Vec::new();
    let amp: Vec<f64> = points.iter().map(|p| p.amplitude * 1e3).collect();
    let tg: Vec<f64> = points.iter().map(|p| p.tan_gamma_e).collect();
    let csv = opts.out.join("conicity.csv");
    write_csv(
        &csv,
        &["amplitude_mm".to_string(), "tan_gamma_e".to_string()],
        &[&amp, &tg],
    )?;
    files.push(csv);
    if opts.plots {
        let p = Plot::new(
            "Equivalent conicity (EN 15302)",
            "amplitude ŷ [mm]",
            "tan γe [-]",
        )
        .with(Series::new("tan γe", amp, tg).style(Style::LineMarkers));
        let f = opts.out.join("conicity.svg");
        p.write_svg(&f)?;
        files.push(f);
    }
    Ok(ConicityReport {
        points,
        method: opts.method,
        files,
        source,
    })
}

/// Parse `start:step:end` (inclusive) or a comma list, in the caller's unit; values must be
/// finite and increasing.
pub fn parse_range(s: &str) -> Result<Vec<f64>, String> {
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{}' is not a number", t.trim()))
    };
    let parts: Vec<&str> = s.split(':').collect();
    let v = match parts.len() {
        1 => s.split(',').map(num).collect::<Result<Vec<_>, _>>()?,
        3 => {
            let (a, h, b) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
            if h <= 0.0 || b < a {
                return Err(format!(
                    "'{s}': expected start:step:end with step > 0 and end ≥ start"
                ));
            }
            let n = ((b - a) / h + 1e-9).floor() as usize;
            if n > 1_000_000 {
                return Err(format!("'{s}' has too many values"));
            }
            (0..=n).map(|i| a + h * i as f64).collect()
        }
        _ => {
            return Err(format!(
                "'{s}': expected start:step:end or a comma-separated list"
            ));
        }
    };
    if v.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("'{s}': values must increase"));
    }
    Ok(v)
}

/// Parse a rail inclination: `1:20`, `1/40`, `none`/`0`, or an angle in radians (`0.05rad`).
pub fn parse_inclination(s: &str) -> Result<f64, String> {
    let t = s.trim().to_ascii_lowercase();
    if t == "none" || t == "0" {
        return Ok(0.0);
    }
    if let Some(r) = t.strip_suffix("rad") {
        return r
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && v.abs() < 0.5)
            .ok_or_else(|| format!("'{s}' is not an angle in radians below 0.5"));
    }
    let (a, b) = t
        .split_once(':')
        .or_else(|| t.split_once('/'))
        .ok_or_else(|| {
            format!("'{s}': expected 1:20, 1:30, 1:40, none or an angle like 0.05rad")
        })?;
    let (a, b): (f64, f64) = (
        a.trim()
            .parse()
            .map_err(|_| format!("'{s}' is not a ratio"))?,
        b.trim()
            .parse()
            .map_err(|_| format!("'{s}' is not a ratio"))?,
    );
    if !(a >= 0.0 && b > 0.0 && a / b < 0.5) {
        return Err(format!(
            "'{s}': the inclination must be a small positive ratio"
        ));
    }
    // an inclination 1:n is a rotation by atan(1/n) (1:20 → atan(0.05); EN 13674-1 rails,
    // docs/sources.md)
    Ok((a / b).atan())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_inclinations() {
        let v = parse_range("1:0.1:7.5").unwrap();
        assert_eq!(v.len(), 66);
        assert!((v[65] - 7.5).abs() < 1e-12);
        assert_eq!(parse_range("1,2,3.5").unwrap(), vec![1.0, 2.0, 3.5]);
        assert!(parse_range("3,2").is_err());
        assert!(parse_range("1:0:2").is_err());
        assert!(parse_range("a:1:2").unwrap_err().contains("'a'"));
        assert!((parse_inclination("1:20").unwrap() - 0.05_f64.atan()).abs() < 1e-15);
        assert!((parse_inclination("1/40").unwrap() - 0.025_f64.atan()).abs() < 1e-15);
        assert_eq!(parse_inclination("none").unwrap(), 0.0);
        assert_eq!(parse_inclination("0.05rad").unwrap(), 0.05);
        assert!(parse_inclination("steep").is_err());
    }

    #[test]
    fn contact_command_writes_table_and_plots() {
        let dir = tempfile::tempdir().unwrap();
        let opts = ContactOptions {
            y_min: -0.006,
            y_max: 0.006,
            y_step: 5e-4,
            out: dir.path().to_path_buf(),
            ..ContactOptions::default()
        };
        let r = run_contact_command(&opts).unwrap();
        assert_eq!(r.table.len(), 25);
        for name in [
            "contact_table.csv",
            "delta_r.svg",
            "contact_angles.svg",
            "rolling_radii.svg",
            "contact_points_left.svg",
            "contact_points_right.svg",
        ] {
            let f = dir.path().join(name);
            assert!(f.exists(), "{name}");
        }
        let s = r.summary();
        assert!(
            s.contains("25 positions") && s.contains("jumps near"),
            "{s}"
        );
        let back = ContactTable::read_csv(&dir.path().join("contact_table.csv")).unwrap();
        assert_eq!(back.len(), 25);
    }

    #[test]
    fn conicity_command_from_a_table_file_and_its_errors() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("dr.csv");
        std::fs::write(&f, "y_mm,delta_r_mm\n-3,-0.6\n0,0\n3,0.6\n").unwrap();
        let mut opts = ConicityOptions {
            source: DeltaRSource::File {
                path: f.clone(),
                convention: DeltaRConvention::Engine,
            },
            amplitudes: vec![1e-3, 2e-3],
            method: ConicityMethod::Harmonic,
            out: dir.path().to_path_buf(),
            plots: true,
        };
        let r = run_conicity_command(&opts).unwrap();
        assert!((r.points[0].tan_gamma_e - 0.1).abs() < 1e-12);
        let csv = std::fs::read_to_string(dir.path().join("conicity.csv")).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows[0], "amplitude_mm,tan_gamma_e");
        let v: f64 = rows[1].split(',').nth(1).unwrap().parse().unwrap();
        assert!(
            rows[1].starts_with("1.0,") && (v - 0.1).abs() < 1e-12,
            "{csv}"
        );
        opts.amplitudes = vec![1e-3, 4e-3];
        let e = run_conicity_command(&opts).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("{}: the Δr table covers", f.display())),
            "{e}"
        );
    }

    #[test]
    fn wrong_profile_names_are_input_errors() {
        let mut p = ProfileOptions::default();
        p.wheel[LEFT] = ProfileSource::parse("54e1");
        let e = p.setup().unwrap_err();
        assert!(e.to_string().contains("is a rail profile"), "{e}");
        let mut p = ProfileOptions::default();
        p.rail[RIGHT] = ProfileSource::parse("no/such/rail.prr");
        let e = p.setup().unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.to_string()
                .starts_with("no/such/rail.prr: cannot read file"),
            "{e}"
        );
    }
}
