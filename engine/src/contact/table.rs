//! The contact table: the rigid contact geometry of a wheelset on a uniform grid of lateral
//! displacements, as columns the dynamics can build interpolating table nodes from; its CSV
//! export, and its import so that a precomputed table can stand in for profiles.
//!
//! Columns are `Vec<f64>` on the grid `y_i = y_min + i·step` (SI units in memory; the CSV
//! uses mm for lengths and 1/m for curvatures, with the unit in each column name). Each wheel
//! has a [`WheelColumns`]; flags mark two-point contact (a secondary gap minimum within the
//! threshold) and jumps of the contact point (between grid points i−1 and i the contact moved to
//! another part of the profile, so Δr, γ and the contact positions are discontinuous there:
//! interpolate piecewise).
//!
//! This module does not compute conicity (see `conicity`) and draws nothing.

use std::fmt::Write as _;
use std::path::Path;

use super::conicity::DeltaRFunction;
use super::geometry::{ContactGeometry, LEFT, RIGHT, RailPosition, SIDE_NAMES, SearchState};
use crate::diag::{Error, Location};
use crate::output::{push_f64, write_atomic};
use crate::textdata::Table;

/// Most positions of a lateral grid: 10⁵ (±50 mm in 1 µm steps). Each position is a contact
/// search and a row of every column, so a range or step typed in the wrong unit is refused
/// before the table is allocated.
pub const MAX_LATERAL_POSITIONS: f64 = 1e5;

/// A uniform grid of lateral displacements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralGrid {
    /// First displacement [m].
    pub y_min: f64,
    /// Step [m].
    pub step: f64,
    /// Number of positions.
    pub n: usize,
}

impl LateralGrid {
    /// From `min` to `max` (inclusive) in steps of `step` [m]; `(max − min)/step` must be a whole
    /// number (to 1e-6).
    pub fn new(min: f64, max: f64, step: f64) -> Result<Self, Error> {
        let bad = |m: String| Error::input(Location::None, m);
        if !(step.is_finite() && step > 0.0) {
            return Err(bad(format!(
                "lateral step {} mm must be positive",
                step * 1e3
            )));
        }
        if !(min.is_finite() && max.is_finite() && max > min) {
            return Err(bad(format!(
                "lateral range {} … {} mm must increase",
                min * 1e3,
                max * 1e3
            )));
        }
        let k = (max - min) / step;
        if !(k < MAX_LATERAL_POSITIONS) {
            return Err(bad(format!(
                "lateral range {} … {} mm in steps of {} mm has {k:.3e} positions; at most {MAX_LATERAL_POSITIONS:.0e} are allowed (are the units metres?)",
                min * 1e3,
                max * 1e3,
                step * 1e3
            )));
        }
        if k.round() < 1.0 {
            return Err(bad(format!(
                "lateral range {} … {} mm is shorter than one {} mm step: a table needs two positions",
                min * 1e3,
                max * 1e3,
                step * 1e3
            )));
        }
        if (k - k.round()).abs() > 1e-6 {
            return Err(bad(format!(
                "lateral range {} … {} mm is not a whole number of {} mm steps",
                min * 1e3,
                max * 1e3,
                step * 1e3
            )));
        }
        Ok(Self {
            y_min: min,
            step,
            n: k.round() as usize + 1,
        })
    }

    /// Displacement of position `i` [m].
    pub fn y(&self, i: usize) -> f64 {
        self.y_min + self.step * i as f64
    }
    pub fn y_max(&self) -> f64 {
        self.y(self.n - 1)
    }
    /// All displacements [m].
    pub fn values(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.y(i)).collect()
    }
}

/// Per-wheel columns of a contact table (one entry per grid position).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WheelColumns {
    /// Rolling radius [m].
    pub radius: Vec<f64>,
    /// Contact angle [rad] (NOTATION.md: positive when the surface rises toward the flange).
    pub gamma: Vec<f64>,
    /// Contact position on the wheel profile, from the taping line, > 0 toward the field side [m].
    pub wheel_s: Vec<f64>,
    /// Contact position on the rail profile (own frame), > 0 toward the field side [m].
    pub rail_v: Vec<f64>,
    /// Contact point in the track frame: lateral y_T, height z_T, longitudinal x_T [m].
    pub y_track: Vec<f64>,
    pub z_track: Vec<f64>,
    pub x_track: Vec<f64>,
    /// Lateral curvature of the wheel profile at the contact [1/m], positive convex.
    pub curvature_wheel: Vec<f64>,
    /// Lateral curvature of the rail profile at the contact [1/m], positive convex.
    pub curvature_rail: Vec<f64>,
    /// Rolling-direction curvature of the wheel, cos δ / r [1/m].
    pub curvature_rolling: Vec<f64>,
    /// Secondary contact: vertical gap [m], positions [m], radius [m], angle [rad]; NaN if none.
    pub gap2: Vec<f64>,
    pub wheel_s2: Vec<f64>,
    pub rail_v2: Vec<f64>,
    pub radius2: Vec<f64>,
    pub gamma2: Vec<f64>,
    /// A secondary contact lies within the two-point threshold.
    pub two_point: Vec<bool>,
    /// The contact point jumped between the previous position and this one.
    pub jump: Vec<bool>,
}

impl WheelColumns {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            radius: v(),
            gamma: v(),
            wheel_s: v(),
            rail_v: v(),
            y_track: v(),
            z_track: v(),
            x_track: v(),
            curvature_wheel: v(),
            curvature_rail: v(),
            curvature_rolling: v(),
            gap2: v(),
            wheel_s2: v(),
            rail_v2: v(),
            radius2: v(),
            gamma2: v(),
            two_point: Vec::with_capacity(n),
            jump: Vec::with_capacity(n),
        }
    }
}

/// What a table was computed from (written as `# key = value` lines in the CSV).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactTableInfo {
    /// Profile names `[left, right]`.
    pub wheel: [String; 2],
    pub rail: [String; 2],
    /// Rail inclination [rad].
    pub inclination: f64,
    /// Gauge [m] and the depth it is measured at [m]; NaN when the rails were given in the
    /// wheel frame.
    pub gauge: f64,
    pub gauge_depth: f64,
    /// Flange-back spacing [m].
    pub flange_back_spacing: f64,
    /// Nominal rolling radii `[left, right]` [m].
    pub radius: [f64; 2],
    /// Distance of each taping line from the wheelset centre `[left, right]` [m].
    pub taping_line: [f64; 2],
    /// Whether the wheelset rolls so that both wheels touch.
    pub roll: bool,
    /// Yaw angle [rad].
    pub yaw: f64,
    /// Height of the wheelset centre above the rail tops at y = 0 [m]; `z` is relative to it.
    pub z_centred: f64,
    /// Two-point threshold [m].
    pub two_point_gap: f64,
}

/// The contact table over the lateral displacement.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactTable {
    pub info: ContactTableInfo,
    pub grid: LateralGrid,
    /// Lateral displacement y [m], > 0 toward the left rail.
    pub y: Vec<f64>,
    /// Wheelset roll φ [rad], positive with the left wheel up.
    pub roll: Vec<f64>,
    /// Change of the wheelset centre height from the centred position [m].
    pub z: Vec<f64>,
    /// Rolling-radius difference r_left − r_right [m].
    pub delta_r: Vec<f64>,
    /// Per-wheel columns `[left, right]`.
    pub wheels: [WheelColumns; 2],
}

impl ContactTable {
    /// Compute the table on `grid` (positions solved in order, each warm-started from the
    /// previous one).
    pub fn compute(geometry: &ContactGeometry, grid: &LateralGrid) -> Result<Self, Error> {
        let setup = &geometry.setup;
        let centred = geometry.solve(0.0)?;
        let n = grid.n;
        let mut t = Self {
            info: ContactTableInfo {
                wheel: [setup.wheels[0].name.clone(), setup.wheels[1].name.clone()],
                rail: [setup.rails[0].name.clone(), setup.rails[1].name.clone()],
                inclination: setup.inclination,
                gauge: match setup.rail_position {
                    RailPosition::Gauge { gauge, .. } => gauge,
                    RailPosition::WheelFrame => f64::NAN,
                },
                gauge_depth: match setup.rail_position {
                    RailPosition::Gauge { depth, .. } => depth,
                    RailPosition::WheelFrame => f64::NAN,
                },
                flange_back_spacing: setup.flange_back_spacing,
                radius: setup.radius,
                taping_line: geometry.taping_line,
                roll: setup.roll,
                yaw: setup.yaw,
                z_centred: centred.z,
                two_point_gap: geometry.two_point_gap(),
            },
            grid: *grid,
            y: Vec::with_capacity(n),
            roll: Vec::with_capacity(n),
            z: Vec::with_capacity(n),
            delta_r: Vec::with_capacity(n),
            wheels: [
                WheelColumns::with_capacity(n),
                WheelColumns::with_capacity(n),
            ],
        };
        let mut state = SearchState::default();
        let mut prev: Option<(f64, [f64; 2])> = None;
        for i in 0..n {
            let y = grid.y(i);
            let c = geometry.solve_with(y, &mut state)?;
            t.y.push(y);
            t.roll.push(c.roll);
            t.z.push(c.z - centred.z);
            t.delta_r.push(c.delta_r());
            for k in [LEFT, RIGHT] {
                let w = &c.wheels[k];
                let col = &mut t.wheels[k];
                col.radius.push(w.radius);
                col.gamma.push(w.gamma);
                col.wheel_s.push(w.wheel_s);
                col.rail_v.push(w.rail_v);
                col.y_track.push(w.y_track);
                col.z_track.push(w.z_track);
                col.x_track.push(w.x_track);
                col.curvature_wheel.push(w.curvature_wheel);
                col.curvature_rail.push(w.curvature_rail);
                col.curvature_rolling.push(w.curvature_rolling);
                let s2 = w.secondary;
                col.gap2.push(s2.map_or(f64::NAN, |s| s.gap));
                col.wheel_s2.push(s2.map_or(f64::NAN, |s| s.wheel_s));
                col.rail_v2.push(s2.map_or(f64::NAN, |s| s.rail_v));
                col.radius2.push(s2.map_or(f64::NAN, |s| s.radius));
                col.gamma2.push(s2.map_or(f64::NAN, |s| s.gamma));
                col.two_point
                    .push(s2.is_some_and(|s| s.gap < geometry.two_point_gap()));
                let jumped = match prev {
                    Some((y0, s0)) if (w.wheel_s - s0[k]).abs() > JUMP_MIN => {
                        is_jump(geometry, k, (y0, s0[k]), (y, w.wheel_s), &state)?
                    }
                    _ => false,
                };
                col.jump.push(jumped);
            }
            prev = Some((y, [c.wheels[LEFT].wheel_s, c.wheels[RIGHT].wheel_s]));
        }
        Ok(t)
    }

    /// Number of positions.
    pub fn len(&self) -> usize {
        self.y.len()
    }
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// The Δr function of the table, for the conicity.
    pub fn delta_r_function(&self) -> Result<DeltaRFunction, Error> {
        DeltaRFunction::new(self.y.clone(), self.delta_r.clone())
    }

    /// Indices i where the contact point of either wheel jumped between i−1 and i.
    pub fn jumps(&self) -> Vec<usize> {
        (0..self.len())
            .filter(|&i| self.wheels[LEFT].jump[i] || self.wheels[RIGHT].jump[i])
            .collect()
    }

    /// The table as CSV text: `# key = value` header lines, then the columns.
    pub fn to_csv(&self) -> String {
        let cols = self.columns();
        let mut s = String::with_capacity(64 * cols.len() * (self.len() + 4));
        let i = &self.info;
        let _ = writeln!(
            s,
            "# contact table (engine contact): rigid wheel-rail contact geometry over the lateral displacement y"
        );
        let _ = writeln!(
            s,
            "# frames: y > 0 toward the left rail; delta_r = r_left - r_right; roll > 0 lifts the left wheel; gamma > 0 where the surface rises toward the flange; contact_wheel = profile s from the taping line, > 0 toward the field side; contact_rail = rail profile frame, > 0 toward the field side; contact_y/z = track frame; gap2/contact2 = secondary local minimum (NaN if none); jump = contact point jumped since the previous row"
        );
        let kv = |s: &mut String, k: &str, v: String| {
            let _ = writeln!(s, "# {k} = {v}");
        };
        kv(&mut s, "wheel_left", i.wheel[LEFT].clone());
        kv(&mut s, "wheel_right", i.wheel[RIGHT].clone());
        kv(&mut s, "rail_left", i.rail[LEFT].clone());
        kv(&mut s, "rail_right", i.rail[RIGHT].clone());
        kv(&mut s, "inclination_rad", format!("{:?}", i.inclination));
        kv(&mut s, "gauge_mm", format!("{:?}", i.gauge * 1e3));
        kv(
            &mut s,
            "gauge_depth_mm",
            format!("{:?}", i.gauge_depth * 1e3),
        );
        kv(
            &mut s,
            "flange_back_mm",
            format!("{:?}", i.flange_back_spacing * 1e3),
        );
        kv(&mut s, "radius_left_m", format!("{:?}", i.radius[LEFT]));
        kv(&mut s, "radius_right_m", format!("{:?}", i.radius[RIGHT]));
        kv(
            &mut s,
            "taping_line_left_mm",
            format!("{:?}", i.taping_line[LEFT] * 1e3),
        );
        kv(
            &mut s,
            "taping_line_right_mm",
            format!("{:?}", i.taping_line[RIGHT] * 1e3),
        );
        kv(&mut s, "roll", i.roll.to_string());
        kv(&mut s, "yaw_rad", format!("{:?}", i.yaw));
        kv(&mut s, "z_centred_mm", format!("{:?}", i.z_centred * 1e3));
        kv(
            &mut s,
            "two_point_gap_mm",
            format!("{:?}", i.two_point_gap * 1e3),
        );
        let names: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
        s.push_str(&names.join(","));
        s.push('\n');
        for r in 0..self.len() {
            for (j, (_, v)) in cols.iter().enumerate() {
                if j > 0 {
                    s.push(',');
                }
                if v[r].is_nan() {
                    s.push_str("NaN");
                } else {
                    push_f64(&mut s, v[r]);
                }
            }
            s.push('\n');
        }
        s
    }

    /// Write the CSV atomically.
    pub fn write_csv(&self, path: &Path) -> Result<(), Error> {
        write_atomic(path, self.to_csv().as_bytes())
    }

    /// Columns in CSV order: name and values in the CSV's units.
    fn columns(&self) -> Vec<(String, Vec<f64>)> {
        let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<_>>();
        let id = <[f64]>::to_vec;
        let flag = |v: &[bool]| {
            v.iter()
                .map(|&b| f64::from(u8::from(b)))
                .collect::<Vec<_>>()
        };
        let [l, r] = &self.wheels;
        let mut c: Vec<(String, Vec<f64>)> = vec![
            ("y_mm".into(), mm(&self.y)),
            ("delta_r_mm".into(), mm(&self.delta_r)),
            ("roll_rad".into(), id(&self.roll)),
            ("gamma_left_rad".into(), id(&l.gamma)),
            ("gamma_right_rad".into(), id(&r.gamma)),
            ("contact_wheel_left_mm".into(), mm(&l.wheel_s)),
            ("contact_wheel_right_mm".into(), mm(&r.wheel_s)),
            ("contact_rail_left_mm".into(), mm(&l.rail_v)),
            ("contact_rail_right_mm".into(), mm(&r.rail_v)),
            ("z_mm".into(), mm(&self.z)),
        ];
        for (k, w) in [(LEFT, l), (RIGHT, r)] {
            let side = SIDE_NAMES[k];
            c.push((format!("r_{side}_mm"), mm(&w.radius)));
            c.push((format!("contact_y_{side}_mm"), mm(&w.y_track)));
            c.push((format!("contact_z_{side}_mm"), mm(&w.z_track)));
            c.push((format!("contact_x_{side}_mm"), mm(&w.x_track)));
            c.push((format!("kappa_wheel_{side}_per_m"), id(&w.curvature_wheel)));
            c.push((format!("kappa_rail_{side}_per_m"), id(&w.curvature_rail)));
            c.push((
                format!("kappa_rolling_{side}_per_m"),
                id(&w.curvature_rolling),
            ));
            c.push((format!("gap2_{side}_mm"), mm(&w.gap2)));
            c.push((format!("contact2_wheel_{side}_mm"), mm(&w.wheel_s2)));
            c.push((format!("contact2_rail_{side}_mm"), mm(&w.rail_v2)));
            c.push((format!("r2_{side}_mm"), mm(&w.radius2)));
            c.push((format!("gamma2_{side}_rad"), id(&w.gamma2)));
            c.push((format!("two_point_{side}"), flag(&w.two_point)));
            c.push((format!("jump_{side}"), flag(&w.jump)));
        }
        c
    }

    /// Read a table written by [`write_csv`](Self::write_csv) (or any CSV with at least the
    /// columns `y_mm, delta_r_mm, roll_rad, gamma_left_rad, gamma_right_rad,
    /// contact_wheel_left_mm, contact_wheel_right_mm, contact_rail_left_mm,
    /// contact_rail_right_mm, r_left_mm, r_right_mm` on a uniform y grid). Missing optional
    /// columns become NaN (numbers) or false (flags).
    pub fn read_csv(path: &Path) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse_csv(path, &text)
    }

    /// As [`read_csv`](Self::read_csv), from text (`path` names it in messages).
    pub fn parse_csv(path: &Path, text: &str) -> Result<Self, Error> {
        // `NaN` marks a missing secondary contact; the numeric reader refuses non-finite
        // values, so blank them (same width, so columns in messages stay right) and put them
        // back after parsing
        let (masked, nan_at) = mask_nan_fields(text);
        let t = Table::parse(path, &masked)?;
        let header_line = t.header_line;
        if t.header.is_none() {
            return Err(Error::input(
                Location::file(path),
                "a contact table needs a header line with column names",
            ));
        }
        let col = |name: &str| -> Result<Vec<f64>, Error> {
            let j = t.find_column(name);
            let mut v = t.column_named(name)?;
            if let Some(j) = j {
                for (i, line) in t.row_lines.iter().enumerate() {
                    if nan_at.contains(&(*line, j)) {
                        v[i] = f64::NAN;
                    }
                }
            }
            Ok(v)
        };
        let opt = |name: &str| -> Result<Vec<f64>, Error> {
            if t.find_column(name).is_some() {
                col(name)
            } else {
                Ok(vec![f64::NAN; t.nrows()])
            }
        };
        let m = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-3).collect::<Vec<_>>();
        let y = m(col("y_mm")?);
        if y.len() < 2 {
            return Err(Error::input(
                Location::file(path),
                "a contact table needs at least 2 rows",
            ));
        }
        // a wheelset's lateral displacement is tens of mm: beyond ±1 m the grid (whose
        // positions are y_min + i·step) loses its step to rounding
        if let Some(i) = y.iter().position(|v| !(v.abs() <= 1.0)) {
            return Err(Error::input(
                Location::line(path, t.row_lines[i]),
                format!(
                    "y_mm {} lies outside ±1000 mm (is the unit mm?)",
                    y[i] * 1e3
                ),
            ));
        }
        // the grid must be uniform
        let step = (y[y.len() - 1] - y[0]) / (y.len() - 1) as f64;
        if !(step >= MIN_TABLE_STEP) {
            return Err(Error::input(
                Location::line(path, t.row_lines[1]),
                format!(
                    "y_mm must increase in steps of at least {} mm",
                    MIN_TABLE_STEP * 1e3
                ),
            ));
        }
        for (i, v) in y.iter().enumerate() {
            let expect = y[0] + step * i as f64;
            if !((v - expect).abs() <= 1e-3 * step) {
                return Err(Error::input(
                    Location::line(path, t.row_lines[i]),
                    format!(
                        "y_mm must be a uniform grid: {} found where {} was expected (step {} mm)",
                        v * 1e3,
                        expect * 1e3,
                        step * 1e3
                    ),
                ));
            }
        }
        let meta = parse_meta(text);
        let getf = |k: &str, scale: f64| {
            meta.iter()
                .find(|(a, _)| a == k)
                .and_then(|(_, v)| v.parse::<f64>().ok())
                .map_or(f64::NAN, |v| v * scale)
        };
        let gets = |k: &str| {
            meta.iter()
                .find(|(a, _)| a == k)
                .map_or_else(|| "unknown".to_string(), |(_, v)| v.clone())
        };
        let mut wheels = [WheelColumns::default(), WheelColumns::default()];
        for (k, w) in wheels.iter_mut().enumerate() {
            let side = SIDE_NAMES[k];
            w.radius = m(col(&format!("r_{side}_mm"))?);
            w.gamma = col(&format!("gamma_{side}_rad"))?;
            w.wheel_s = m(col(&format!("contact_wheel_{side}_mm"))?);
            w.rail_v = m(col(&format!("contact_rail_{side}_mm"))?);
            w.y_track = m(opt(&format!("contact_y_{side}_mm"))?);
            w.z_track = m(opt(&format!("contact_z_{side}_mm"))?);
            w.x_track = m(opt(&format!("contact_x_{side}_mm"))?);
            w.curvature_wheel = opt(&format!("kappa_wheel_{side}_per_m"))?;
            w.curvature_rail = opt(&format!("kappa_rail_{side}_per_m"))?;
            w.curvature_rolling = opt(&format!("kappa_rolling_{side}_per_m"))?;
            w.gap2 = m(opt(&format!("gap2_{side}_mm"))?);
            w.wheel_s2 = m(opt(&format!("contact2_wheel_{side}_mm"))?);
            w.rail_v2 = m(opt(&format!("contact2_rail_{side}_mm"))?);
            w.radius2 = m(opt(&format!("r2_{side}_mm"))?);
            w.gamma2 = opt(&format!("gamma2_{side}_rad"))?;
            let flag = |name: String| -> Result<Vec<bool>, Error> {
                Ok(opt(&name)?.iter().map(|&v| v == 1.0).collect())
            };
            w.two_point = flag(format!("two_point_{side}"))?;
            w.jump = flag(format!("jump_{side}"))?;
        }
        let _ = header_line;
        let n = y.len();
        Ok(Self {
            info: ContactTableInfo {
                wheel: [gets("wheel_left"), gets("wheel_right")],
                rail: [gets("rail_left"), gets("rail_right")],
                inclination: getf("inclination_rad", 1.0),
                gauge: getf("gauge_mm", 1e-3),
                gauge_depth: getf("gauge_depth_mm", 1e-3),
                flange_back_spacing: getf("flange_back_mm", 1e-3),
                radius: [getf("radius_left_m", 1.0), getf("radius_right_m", 1.0)],
                taping_line: [
                    getf("taping_line_left_mm", 1e-3),
                    getf("taping_line_right_mm", 1e-3),
                ],
                roll: gets("roll") != "false",
                yaw: getf("yaw_rad", 1.0),
                z_centred: getf("z_centred_mm", 1e-3),
                two_point_gap: getf("two_point_gap_mm", 1e-3),
            },
            grid: LateralGrid {
                y_min: y[0],
                step,
                n,
            },
            delta_r: m(col("delta_r_mm")?),
            roll: col("roll_rad")?,
            z: m(opt("z_mm")?),
            y,
            wheels,
        })
    }
}

/// Smallest lateral step of a contact table read from a file [m] (1 nm; tables use 0.1 mm).
pub const MIN_TABLE_STEP: f64 = 1e-9;

/// Contact points that move less than this on the wheel between two grid points are never
/// called a jump [m].
const JUMP_MIN: f64 = 5e-4;

/// Whether the contact point on wheel `k` moves discontinuously between `a` and `b` (each
/// `(y, s)`): halve the interval six times, following the half with the larger move. A
/// continuous motion shrinks with the interval (to 1/64 of the total); a jump stays in one
/// half, so more than a quarter of the total move left in the last sub-interval is a jump.
fn is_jump(
    geometry: &ContactGeometry,
    k: usize,
    a: (f64, f64),
    b: (f64, f64),
    state: &SearchState,
) -> Result<bool, Error> {
    let total = (b.1 - a.1).abs();
    let (mut a, mut b) = (a, b);
    let mut st = state.clone();
    for _ in 0..6 {
        let ym = 0.5 * (a.0 + b.0);
        let sm = geometry.solve_with(ym, &mut st)?.wheels[k].wheel_s;
        if (sm - a.1).abs() >= (b.1 - sm).abs() {
            b = (ym, sm);
        } else {
            a = (ym, sm);
        }
    }
    Ok((b.1 - a.1).abs() > 0.25 * total)
}

/// Replace CSV fields that read `NaN` by blanks of the same width; return the (line, field)
/// positions (one-based line, zero-based field).
fn mask_nan_fields(text: &str) -> (String, Vec<(usize, usize)>) {
    let mut out = String::with_capacity(text.len());
    let mut at = Vec::new();
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if line.trim_start().starts_with('#') || !line.contains(',') {
            out.push_str(line);
            continue;
        }
        let body = line.trim_end_matches(['\n', '\r']);
        let tail = &line[body.len()..];
        for (j, field) in body.split(',').enumerate() {
            if j > 0 {
                out.push(',');
            }
            if field.trim().eq_ignore_ascii_case("nan") {
                at.push((i + 1, j));
                // a zero padded to the field's width keeps later columns in place
                out.push('0');
                out.push_str(&" ".repeat(field.len().saturating_sub(1)));
            } else {
                out.push_str(field);
            }
        }
        out.push_str(tail);
    }
    (out, at)
}

/// `# key = value` lines of the header.
fn parse_meta(text: &str) -> Vec<(String, String)> {
    text.lines()
        .map_while(|l| l.trim_start().strip_prefix('#'))
        .filter_map(|l| {
            let (k, v) = l.split_once('=')?;
            let k = k.trim();
            (!k.contains(' ')).then(|| (k.to_string(), v.trim().to_string()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::geometry::ContactSetup;

    fn small_table() -> ContactTable {
        let setup = ContactSetup::s1002_on_54e1_1in20();
        let g = ContactGeometry::new(&setup).unwrap();
        ContactTable::compute(&g, &LateralGrid::new(-0.007, 0.007, 0.0005).unwrap()).unwrap()
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let t = small_table();
        assert_eq!(t.len(), 29);
        let text = t.to_csv();
        let back = ContactTable::parse_csv(Path::new("t.csv"), &text).unwrap();
        // floats are written in shortest round-trip form; mm ↔ m scaling may move the last bit
        for (a, b) in t.delta_r.iter().zip(&back.delta_r) {
            assert!((a - b).abs() <= 1e-18, "{a} {b}");
        }
        for k in 0..2 {
            let (a, b) = (&t.wheels[k], &back.wheels[k]);
            assert_eq!(a.jump, b.jump);
            assert_eq!(a.two_point, b.two_point);
            for (x, y) in a.gap2.iter().zip(&b.gap2) {
                assert!(x.is_nan() == y.is_nan() && (x.is_nan() || (x - y).abs() < 1e-18));
            }
            for (x, y) in a.gamma.iter().zip(&b.gamma) {
                assert_eq!(x, y);
            }
        }
        assert_eq!(back.info.wheel, t.info.wheel);
        assert!((back.info.z_centred - t.info.z_centred).abs() < 1e-15);
        assert!(back.info.roll);
        assert_eq!(back.grid.n, t.grid.n);
    }

    #[test]
    fn table_flags_the_jump_to_flange_contact() {
        let t = small_table();
        // the left wheel jumps from tread to flange root between 5 and 6 mm, the right one
        // symmetrically; nothing jumps on the tread
        let jumps = t.jumps();
        assert!(!jumps.is_empty());
        for &i in &jumps {
            assert!(t.y[i].abs() > 0.0049, "jump at y = {}", t.y[i]);
        }
        // the same jumps on both wheels, mirrored: left between i−1 and i ↔ right between
        // n−1−i and n−i
        let n = t.len();
        for i in 1..n {
            assert_eq!(
                t.wheels[LEFT].jump[i],
                t.wheels[RIGHT].jump[n - i],
                "i = {i}"
            );
        }
        let i = jumps.iter().copied().find(|&i| t.y[i] > 0.0).unwrap();
        assert!(t.wheels[LEFT].jump[i]);
        assert!(t.wheels[LEFT].wheel_s[i] < -0.015 && t.wheels[LEFT].wheel_s[i - 1] > 0.0);
    }

    #[test]
    fn bad_table_files_name_line_and_column() {
        let t = small_table();
        let text = t.to_csv();
        // a missing required column
        let hdr = text.lines().find(|l| l.starts_with("y_mm")).unwrap();
        let broken = text.replace(hdr, &hdr.replace("gamma_left_rad", "gamma_l"));
        let e = ContactTable::parse_csv(Path::new("t.csv"), &broken).unwrap_err();
        assert!(
            e.to_string().contains("missing column 'gamma_left_rad'"),
            "{e}"
        );
        // a non-uniform grid
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let first = lines.iter().position(|l| l.starts_with("y_mm")).unwrap() + 3;
        let fields: Vec<&str> = lines[first].split(',').collect();
        let mut f2: Vec<String> = fields.iter().map(|s| (*s).to_string()).collect();
        f2[0] = "-5.9".into();
        lines[first] = f2.join(",");
        let e = ContactTable::parse_csv(Path::new("t.csv"), &lines.join("\n")).unwrap_err();
        assert!(
            e.to_string().starts_with(&format!(
                "t.csv:{}:1: y_mm must be a uniform grid",
                first + 1
            )),
            "{e}"
        );
        // a bad number keeps its column despite NaN fields before it
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let row = lines
            .iter()
            .position(|l| !l.starts_with('#') && l.contains("NaN"))
            .unwrap();
        let col = lines[row].rfind(',').unwrap();
        lines[row].replace_range(col + 1.., "x");
        let e = ContactTable::parse_csv(Path::new("t.csv"), &lines.join("\n")).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("t.csv:{}:{}: 'x' is not a number", row + 1, col + 2)
        );
    }
}
