//! Readers for measured and exchanged wheel and rail profiles: plain Y–Z tables (CSV or
//! whitespace), SIMPACK `.prw` (wheel) / `.prr` (rail), MiniProf `.ban` (rail) / `.whl` (wheel).
//!
//! Each reader turns the file's own conventions into the canonical orientation of `profile`
//! (wheel: `[s, f]`, s from the taping line, > 0 toward the field side, f the radius increase;
//! rail: `[v, z]`, v > 0 toward the field side, z up), in metres, keeping each point's source
//! line so that later errors (a profile that folds back, a truncated file) name the line. The
//! conventions assumed for each format are listed on [`ProfileFormat`]; `mirror` flips the
//! lateral axis for files written the other way round. Readers do no smoothing (see `profile`).

use std::path::Path;

use super::profile::{EN13715_FLANGE_BACK, FitOptions, ProfilePoints, RailProfile, WheelProfile};
use crate::diag::{Error, Location};
use crate::textdata::Table;

/// A profile file format and the conventions assumed for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProfileFormat {
    /// By file extension: `.prw`/`.prr` SIMPACK, `.ban`/`.whl` MiniProf, anything else Y–Z.
    #[default]
    Auto,
    /// Plain Y–Z table in mm (CSV or whitespace, `#` comments, optional header): lateral y < 0
    /// toward the flange (wheel) or gauge face (rail), z up; for a wheel z = −(radius increase)
    /// with z = 0 at the taping line (the frame of EN 15302 Annex D). With a header, columns
    /// `y_mm|s_mm|y|s` and `z_mm|z|z_up_mm`, or `f_mm` (radius increase, wheels), are used.
    YzUp,
    /// SIMPACK `.prw`/`.prr`: points between `point.begin` and `point.end`, header keys
    /// `units.len.f`, `shift.y/z`, `bound.*`, `mirror.y/z`, `inversion` applied in SIMPACK's
    /// order; after them y < 0 toward the flange / gauge face and z positive downward (for a
    /// wheel: the radius increase). `rotate` must be 0.
    Simpack,
    /// MiniProf `.ban`/`.whl`: `key=value` header (or the old `MINIPROF` header), a blank line,
    /// then points in mm; `"`, `!` and `%` start comments; `ColumnDef` gives the X and Y columns.
    /// `.ban` (rail): X > 0 toward the gauge face, Y downward (as in the Manchester benchmark
    /// rail). `.whl` (wheel): X from the flange back toward the field side with the taping line
    /// at X = 70 mm (EN 13715), Y = radius increase.
    MiniProf,
}

/// Which profile a file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    Wheel,
    Rail,
}

/// How to read a profile file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadOptions {
    pub format: ProfileFormat,
    /// Flip the lateral axis after the format's own conventions.
    pub mirror: bool,
    /// Smoothing and resampling.
    pub fit: FitOptions,
    /// Flange-back position of a wheel profile, from the taping line [m].
    pub flange_back: f64,
}

impl ReadOptions {
    pub fn wheel(format: ProfileFormat) -> Self {
        Self {
            format,
            mirror: false,
            fit: FitOptions::wheel(),
            flange_back: EN13715_FLANGE_BACK,
        }
    }
    pub fn rail(format: ProfileFormat) -> Self {
        Self {
            format,
            mirror: false,
            fit: FitOptions::rail(),
            flange_back: EN13715_FLANGE_BACK,
        }
    }
}

/// Read a wheel profile file.
pub fn read_wheel(path: &Path, format: ProfileFormat) -> Result<WheelProfile, Error> {
    read_wheel_with(path, &ReadOptions::wheel(format))
}

/// Read a rail profile file.
pub fn read_rail(path: &Path, format: ProfileFormat) -> Result<RailProfile, Error> {
    read_rail_with(path, &ReadOptions::rail(format))
}

pub fn read_wheel_with(path: &Path, opt: &ReadOptions) -> Result<WheelProfile, Error> {
    let pts = read_points(path, ProfileKind::Wheel, opt)?;
    WheelProfile::from_points(file_stem(path), &pts, opt.flange_back, &opt.fit)
}

pub fn read_rail_with(path: &Path, opt: &ReadOptions) -> Result<RailProfile, Error> {
    let pts = read_points(path, ProfileKind::Rail, opt)?;
    Ok(RailProfile::from_points(
        file_stem(path),
        pts,
        opt.fit.window,
    ))
}

fn file_stem(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// The format a path's extension implies.
pub fn format_of(path: &Path) -> ProfileFormat {
    match path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .as_deref()
    {
        Some("prw" | "prr") => ProfileFormat::Simpack,
        Some("ban" | "whl") => ProfileFormat::MiniProf,
        _ => ProfileFormat::YzUp,
    }
}

/// Read profile points in the canonical orientation, ordered by increasing lateral coordinate.
pub fn read_points(
    path: &Path,
    kind: ProfileKind,
    opt: &ReadOptions,
) -> Result<ProfilePoints, Error> {
    let text = crate::diag::read_text(path)?;
    let format = match opt.format {
        ProfileFormat::Auto => format_of(path),
        f => f,
    };
    let mut pts = match format {
        ProfileFormat::YzUp | ProfileFormat::Auto => parse_yz(path, &text, kind)?,
        ProfileFormat::Simpack => parse_simpack(path, &text, kind)?,
        ProfileFormat::MiniProf => parse_miniprof(path, &text, kind)?,
    };
    if opt.mirror {
        for p in &mut pts.points {
            p[0] = -p[0];
        }
    }
    // order along increasing lateral coordinate
    if pts.points.len() >= 2 && pts.points[0][0] > pts.points[pts.points.len() - 1][0] {
        pts.points.reverse();
        pts.lines.reverse();
    }
    if pts.points.len() < 8 {
        return Err(Error::input(
            Location::file(path),
            format!(
                "a profile needs at least 8 points, found {}",
                pts.points.len()
            ),
        ));
    }
    Ok(pts)
}

/// Plain Y–Z tables, through the engine's numeric table reader.
fn parse_yz(path: &Path, text: &str, kind: ProfileKind) -> Result<ProfilePoints, Error> {
    let t = Table::parse(path, text)?;
    let find = |names: &[&str]| names.iter().find_map(|n| t.find_column(n));
    let (jy, jz, radius_increase) = if t.header.is_some() {
        let jy = find(&["y_mm", "s_mm", "y", "s"]);
        let jf = if kind == ProfileKind::Wheel {
            find(&["f_mm"])
        } else {
            None
        };
        let jz = find(&["z_mm", "z", "z_up_mm"]);
        match (jy, jf, jz) {
            (Some(y), Some(f), _) => (y, f, true),
            (Some(y), None, Some(z)) => (y, z, false),
            _ => {
                return Err(Error::input(
                    Location::line(path, t.header_line),
                    format!(
                        "a profile table needs a lateral column (y_mm or s_mm) and a vertical one (z_mm, z_up_mm{}); found: {}",
                        if kind == ProfileKind::Wheel {
                            " or F_mm"
                        } else {
                            ""
                        },
                        t.header.as_ref().map(|h| h.join(", ")).unwrap_or_default()
                    ),
                ));
            }
        }
    } else {
        (0, 1, false)
    };
    if t.ncols() < 2 {
        return Err(Error::input(
            Location::file(path),
            "a profile table needs two columns: lateral y and vertical z [mm]",
        ));
    }
    let mut points = Vec::with_capacity(t.nrows());
    for r in &t.rows {
        let (y, z) = (r[jy] * 1e-3, r[jz] * 1e-3);
        // a wheel's z up is minus its radius increase
        let flip = kind == ProfileKind::Wheel && !radius_increase;
        points.push([y, if flip { -z } else { z }]);
    }
    Ok(ProfilePoints {
        path: path.to_path_buf(),
        points,
        lines: t.row_lines.clone(),
    })
}

/// Parse the numbers of a data line; `Err(column)` for the first field that is not a number.
fn numbers(line: &str) -> Result<Vec<f64>, (usize, String)> {
    let mut out = Vec::new();
    for (col, field) in fields_at(line) {
        let v: f64 = field
            .replace(['D', 'd'], "E")
            .parse()
            .map_err(|_| (col, field.to_string()))?;
        if !v.is_finite() {
            return Err((col, field.to_string()));
        }
        out.push(v);
    }
    Ok(out)
}

/// The fields of a data line (separated by whitespace, `,` or `;`) with their byte offsets.
fn fields_at(line: &str) -> impl Iterator<Item = (usize, &str)> {
    line.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|f| !f.is_empty())
        .map(move |f| ((f.as_ptr() as usize) - (line.as_ptr() as usize), f))
}

/// Byte offsets of the fields of a data line, as [`numbers`] splits it.
fn numbers_at(line: &str) -> Vec<usize> {
    fields_at(line).map(|(at, _)| at).collect()
}

/// The end of a file: after its last character.
fn end_of(path: &Path, text: &str) -> Location {
    let last = text.rfind('\n').map_or(0, |i| i + 1);
    Location::line_col(
        path,
        text.matches('\n').count() + 1,
        text[last..].chars().count() + 1,
    )
}

/// The one-based column (in characters) of `part`, a sub-slice of the line `raw`, plus the
/// byte offset `extra` inside it.
fn col_in(raw: &str, part: &str, extra: usize) -> usize {
    let start = (part.as_ptr() as usize).saturating_sub(raw.as_ptr() as usize) + extra;
    let mut b = start.min(raw.len());
    while !raw.is_char_boundary(b) {
        b -= 1;
    }
    raw[..b].chars().count() + 1
}

/// The column just after the text of `body` (a sub-slice of `raw`): where a missing value goes.
fn end_col(raw: &str, body: &str) -> usize {
    col_in(raw, body, body.trim_end().len())
}

/// `body` is a sub-slice of `raw`; `col` a byte offset in `body`.
fn bad_number(path: &Path, line: usize, raw: &str, body: &str, col: usize, field: &str) -> Error {
    Error::input(
        Location::line_col(path, line, col_in(raw, body, col)),
        format!("'{field}' is not a number"),
    )
}

/// SIMPACK `.prw`/`.prr`.
fn parse_simpack(path: &Path, text: &str, kind: ProfileKind) -> Result<ProfilePoints, Error> {
    // key, value, line and column of the value
    let mut keys: Vec<(String, String, usize, usize)> = Vec::new();
    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut lines = Vec::new();
    let mut state = 0u8; // 0 before points, 1 inside, 2 after point.end
    let mut begin_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        let body = raw.split('!').next().unwrap_or("").trim_end_matches('\r');
        let trimmed = body.trim();
        if trimmed.is_empty() {
            continue;
        }
        match state {
            0 | 2 => {
                if trimmed.eq_ignore_ascii_case("point.begin") {
                    if state == 2 {
                        return Err(Error::input(
                            Location::line_col(path, lineno, col_in(raw, trimmed, 0)),
                            "a second point.begin: only one profile per file is supported",
                        ));
                    }
                    state = 1;
                    begin_line = lineno;
                } else if let Some((k, v)) = trimmed.split_once('=') {
                    let v = v.trim();
                    keys.push((
                        k.trim().to_ascii_lowercase(),
                        v.to_string(),
                        lineno,
                        col_in(raw, v, 0),
                    ));
                }
            }
            _ => {
                if trimmed.eq_ignore_ascii_case("point.end") {
                    state = 2;
                    continue;
                }
                let v = numbers(trimmed)
                    .map_err(|(c, f)| bad_number(path, lineno, raw, trimmed, c, &f))?;
                if v.len() < 2 || v.len() > 3 {
                    // at the value too many, or where the missing one goes
                    let col = match numbers_at(trimmed).get(3) {
                        Some(&at) => col_in(raw, trimmed, at),
                        None => end_col(raw, trimmed),
                    };
                    return Err(Error::input(
                        Location::line_col(path, lineno, col),
                        format!(
                            "a SIMPACK point line holds y, z and an optional weight; found {} values",
                            v.len()
                        ),
                    ));
                }
                points.push([v[0], v[1]]);
                lines.push(lineno);
            }
        }
    }
    match state {
        0 => {
            return Err(Error::input(
                Location::file(path),
                "no point.begin … point.end section: not a SIMPACK profile file",
            ));
        }
        1 => {
            // at the end of the file, where point.end is missing
            return Err(Error::input(
                end_of(path, text),
                format!(
                    "the file ends inside the point list opened at line {begin_line} (no point.end): truncated file"
                ),
            ));
        }
        _ => {}
    }
    let key = |k: &str| keys.iter().find(|(a, _, _, _)| a == k);
    // where the value of a key is written
    let at = |k: &str| {
        key(k).map_or_else(
            || Location::file(path),
            |(_, _, l, c)| Location::line_col(path, *l, *c),
        )
    };
    let num = |k: &str, default: f64| -> Result<f64, Error> {
        match key(k) {
            None => Ok(default),
            Some((_, v, _, _)) => {
                let v = v.trim_matches('\'').trim();
                v.replace(['D', 'd'], "E")
                    .parse::<f64>()
                    .map_err(|_| Error::input(at(k), format!("{k}: '{v}' is not a number")))
            }
        }
    };
    // the header's profile type (the first `type` key: 0 rail, 1 wheel) must match
    if let Some((_, v, _, _)) = key("type")
        && let Ok(t) = v.parse::<i64>()
        && (t == 0 || t == 1)
    {
        let want = i64::from(kind == ProfileKind::Wheel);
        if t != want {
            return Err(Error::input(
                at("type"),
                format!(
                    "this is a SIMPACK {} profile (type = {t}), but a {} profile was asked for",
                    if t == 1 { "wheel" } else { "rail" },
                    if kind == ProfileKind::Wheel {
                        "wheel"
                    } else {
                        "rail"
                    }
                ),
            ));
        }
    }
    let unit = num("units.len.f", 1.0)?;
    if !(unit > 0.0 && unit.is_finite()) {
        return Err(Error::input(
            at("units.len.f"),
            format!("units.len.f must be positive (found {unit})"),
        ));
    }
    let (sy, sz) = (num("shift.y", 0.0)?, num("shift.z", 0.0)?);
    if num("rotate", 0.0)? != 0.0 {
        return Err(Error::input(
            at("rotate"),
            "SIMPACK 'rotate' is not supported: give the points unrotated (rail inclination is a track parameter)",
        ));
    }
    let (bymin, bymax) = (num("bound.y.min", 1.0)?, num("bound.y.max", 0.0)?);
    let (bzmin, bzmax) = (num("bound.z.min", 1.0)?, num("bound.z.max", 0.0)?);
    let mirror_y = num("mirror.y", 0.0)? != 0.0;
    let mirror_z = num("mirror.z", 0.0)? != 0.0;
    let invert = num("inversion", 0.0)? != 0.0;
    // SIMPACK's processing order: shift, (rotate), bounds, mirror, inversion
    let mut out = Vec::with_capacity(points.len());
    let mut out_lines = Vec::with_capacity(points.len());
    for (p, l) in points.iter().zip(&lines) {
        let (mut y, mut z) = (p[0] + sy, p[1] + sz);
        if bymin < bymax && !(bymin..=bymax).contains(&y) {
            continue;
        }
        if bzmin < bzmax && !(bzmin..=bzmax).contains(&z) {
            continue;
        }
        if mirror_y {
            y = -y;
        }
        if mirror_z {
            z = -z;
        }
        // to metres; z positive down in SIMPACK's profile frame
        let (y, z) = (y / unit, z / unit);
        out.push(match kind {
            ProfileKind::Wheel => [y, z],
            ProfileKind::Rail => [y, -z],
        });
        out_lines.push(*l);
    }
    if invert {
        out.reverse();
        out_lines.reverse();
    }
    Ok(ProfilePoints {
        path: path.to_path_buf(),
        points: out,
        lines: out_lines,
    })
}

/// MiniProf `.ban`/`.whl`.
fn parse_miniprof(path: &Path, text: &str, kind: ProfileKind) -> Result<ProfilePoints, Error> {
    let mut in_data = false;
    let mut seen_header = false;
    // value, line and column of the value
    let mut column_def: Option<(String, usize, usize)> = None;
    let mut announced: Option<(usize, usize, usize)> = None;
    // values, line and the column after the last value
    let mut rows: Vec<(Vec<f64>, usize, usize)> = Vec::new();
    let mut commented = 0usize;
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        // comments start at ", ! or % (as eve70a/CONTACT read_miniprof.m reads them)
        let cut = raw.find(['"', '!', '%']).unwrap_or(raw.len());
        let body = raw[..cut].trim_end_matches('\r');
        let trimmed = body.trim();
        if !in_data {
            // the header ends at its first blank line
            if trimmed.is_empty() {
                in_data = seen_header;
                continue;
            }
            seen_header = true;
            if let Some((k, v)) = trimmed.split_once('=') {
                let k = k.trim().to_ascii_lowercase();
                let v = v.trim();
                let col = col_in(raw, v, 0);
                if k == "columndef" {
                    column_def = Some((v.to_string(), lineno, col));
                } else if k == "xypoints" {
                    let n = v.parse::<usize>().map_err(|_| {
                        Error::input(
                            Location::line_col(path, lineno, col),
                            format!("XYPoints: '{v}' is not a count"),
                        )
                    })?;
                    announced = Some((n, lineno, col));
                }
            }
            continue;
        }
        if trimmed.is_empty() {
            // a point commented out still counts toward XYPoints
            if cut < raw.len() && numbers(raw[cut + 1..].trim()).is_ok_and(|v| v.len() >= 2) {
                commented += 1;
            }
            continue;
        }
        if trimmed.contains('=') {
            return Err(Error::input(
                Location::line_col(path, lineno, col_in(raw, trimmed, 0)),
                "a header line (key=value) among the profile points",
            ));
        }
        let v = numbers(trimmed).map_err(|(c, f)| bad_number(path, lineno, raw, trimmed, c, &f))?;
        if v.len() < 2 {
            return Err(Error::input(
                Location::line_col(path, lineno, end_col(raw, trimmed)),
                format!("a profile point needs X and Y; found {} value(s)", v.len()),
            ));
        }
        rows.push((v, lineno, end_col(raw, trimmed)));
    }
    if rows.is_empty() {
        return Err(Error::input(
            Location::file(path),
            "no profile points found (MiniProf data follow the header after a blank line)",
        ));
    }
    if let Some((n, l, c)) = announced
        && rows.len() + commented < n
    {
        return Err(Error::input(
            Location::line_col(path, l, c),
            format!(
                "the header announces {n} points but the file holds {}: truncated file",
                rows.len() + commented
            ),
        ));
    }
    // column positions of X and Y
    let (jx, jy) = match &column_def {
        None => (0, 1),
        Some((def, l, c)) => {
            let cols: Vec<String> = def
                .split(',')
                .map(|c| c.trim().to_ascii_uppercase())
                .collect();
            match (
                cols.iter().position(|c| c == "X"),
                cols.iter().position(|c| c == "Y"),
            ) {
                (Some(x), Some(y)) => (x, y),
                _ => {
                    return Err(Error::input(
                        Location::line_col(path, *l, *c),
                        format!("ColumnDef '{def}' must name the X and Y columns"),
                    ));
                }
            }
        }
    };
    let mut points = Vec::with_capacity(rows.len());
    let mut lines = Vec::with_capacity(rows.len());
    for (v, l, end) in &rows {
        if v.len() <= jx.max(jy) {
            return Err(Error::input(
                Location::line_col(path, *l, *end),
                format!(
                    "expected at least {} values (ColumnDef), found {}",
                    jx.max(jy) + 1,
                    v.len()
                ),
            ));
        }
        let (x, y) = (v[jx] * 1e-3, v[jy] * 1e-3);
        points.push(match kind {
            // X from the flange back, taping line at 70 mm; Y = radius increase
            ProfileKind::Wheel => [x - 0.070, y],
            // X toward the gauge face, Y down
            ProfileKind::Rail => [-x, -y],
        });
        lines.push(*l);
    }
    Ok(ProfilePoints {
        path: path.to_path_buf(),
        points,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::profile::{RailPlacement, s1002_radius_increase};

    const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../validation/data/");

    fn p(rel: &str) -> std::path::PathBuf {
        Path::new(DATA).join(rel)
    }

    #[test]
    fn simpack_wheel_is_s1002() {
        // MBench_S1002_v3.prw holds S1002 mirrored; after its flags it must match the analytic
        // definition (to 1.6e-6 mm per the data README)
        let pts = read_points(
            &p("profiles/MBench_S1002_v3.prw"),
            ProfileKind::Wheel,
            &ReadOptions::wheel(ProfileFormat::Auto),
        )
        .unwrap();
        assert!(pts.points.len() > 390);
        let mut worst = 0.0_f64;
        for q in &pts.points {
            worst = worst.max((q[1] - s1002_radius_increase(q[0])[0]).abs());
        }
        assert!(worst < 2e-9, "{worst}");
        assert!(pts.points[0][0] < -0.069 && pts.points[pts.points.len() - 1][0] > 0.059);
        // and the fitted profile follows it
        let w = read_wheel(&p("profiles/MBench_S1002_v3.prw"), ProfileFormat::Auto).unwrap();
        for s in [-0.045, -0.02, 0.0, 0.012, 0.04] {
            let d = w.radius_increase.value(s) - s1002_radius_increase(s)[0];
            assert!(d.abs() < 2e-7, "at {s}: {d}");
        }
    }

    #[test]
    fn simpack_and_miniprof_rails_agree() {
        let prr = read_points(
            &p("profiles/MBench_UIC60_v3.prr"),
            ProfileKind::Rail,
            &ReadOptions::rail(ProfileFormat::Auto),
        )
        .unwrap();
        let ban = read_points(
            &p("profiles/MBench_UIC60_v3.ban"),
            ProfileKind::Rail,
            &ReadOptions::rail(ProfileFormat::Auto),
        )
        .unwrap();
        // the .ban has 19 end points commented out with "
        assert_eq!(prr.points.len(), 495);
        assert_eq!(ban.points.len(), 476);
        // every .ban point lies on the .prr polyline
        for q in &ban.points {
            let d = prr
                .points
                .windows(2)
                .map(|w| seg_dist(*q, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9, "{q:?}: {d}");
        }
        // gauge side at v < 0, top near v = 0, z up
        let top = prr
            .points
            .iter()
            .copied()
            .max_by(|a, b| a[1].total_cmp(&b[1]))
            .unwrap();
        assert!(top[0].abs() < 1e-3 && top[1].abs() < 1e-6, "{top:?}");
        assert!(prr.points[0][0] < -0.043 && prr.points[0][1] < -0.03);
        // placed with cant 0 it is a usable rail
        let rail = read_rail(&p("profiles/MBench_UIC60_v3.prr"), ProfileFormat::Auto).unwrap();
        rail.place(
            0.0,
            RailPlacement::Gauge {
                half_gauge: 0.7175,
                depth: 0.014,
            },
            &FitOptions::rail(),
        )
        .unwrap();
    }

    fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / (dx * dx + dz * dz)).clamp(0.0, 1.0);
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dz)
    }

    #[test]
    fn yz_tables_with_and_without_header() {
        // the sampled S1002 with header S_mm, F_mm, z_up_mm, dF_dS: the F_mm column is used
        let w = read_points(
            &p("profiles/S1002_sampled_0p1mm.csv"),
            ProfileKind::Wheel,
            &ReadOptions::wheel(ProfileFormat::Auto),
        )
        .unwrap();
        let k = w
            .points
            .iter()
            .position(|q| (q[0] + 0.055).abs() < 1e-9)
            .unwrap();
        assert!((w.points[k][1] - 0.028).abs() < 1e-8);
        // Annex D wheel A: no header, z up (flange tip z = −28 mm)
        let a = read_points(
            &p("en15302/wheel_R-UIC519-A.dat"),
            ProfileKind::Wheel,
            &ReadOptions::wheel(ProfileFormat::Auto),
        )
        .unwrap();
        let tip = a
            .points
            .iter()
            .copied()
            .max_by(|x, y| x[1].total_cmp(&y[1]))
            .unwrap();
        assert!(
            (tip[1] - 0.028).abs() < 1e-6 && (tip[0] + 0.055).abs() < 2e-4,
            "{tip:?}"
        );
    }

    #[test]
    fn old_style_miniprof_wheel() {
        // the old MINIPROF layout (as in eve70a/CONTACT testbank .whl files): 7 header lines, a
        // blank line, then X Y N rows with X from the flange back and Y the radius increase;
        // here filled with S1002 so the result can be checked
        use std::fmt::Write as _;
        let dir = tempfile::tempdir().unwrap();
        let mut t = String::from(
            "MINIPROF 101 148 1994 3 24\ns1002.prd\nStock.......:\nCar Number..:\nAxle Number.:\nWheel ID....:\n32.50 28.00 10.80  (Sd/Sh/qR)\n\n",
        );
        for k in 0..=520 {
            let x = 2.0 + 0.25 * f64::from(k);
            let f = s1002_radius_increase((x - 70.0) * 1e-3)[0] * 1e3;
            let _ = writeln!(t, "{x:.2} {f:.4} 0.000");
        }
        let f = write(&dir, "s1002.whl", &t);
        let w = read_wheel(&f, ProfileFormat::Auto).unwrap();
        for s in [-0.05, -0.03, 0.0, 0.02, 0.05] {
            let d = w.radius_increase.value(s) - s1002_radius_increase(s)[0];
            assert!(d.abs() < 2e-7, "at {s}: {d}");
        }
        let (lo, hi) = w.band();
        assert!(lo < -0.06 && hi > 0.06, "{lo} {hi}");
    }

    fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        f
    }

    #[test]
    fn bad_profile_files_name_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        // SIMPACK file cut inside the point list
        let full = std::fs::read_to_string(p("profiles/MBench_UIC60_v3.prr")).unwrap();
        let cut: String = full.lines().take(200).collect::<Vec<_>>().join("\n");
        let f = write(&dir, "cut.prr", &cut);
        let e = read_rail(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert!(
            // the end of the file: after the last character of line 200
            e.contains("cut.prr:200:29:") && e.contains("truncated"),
            "{e}"
        );
        // a malformed number
        let bad = full.replacen("-4.3704898E+01", "-4.37O4898E+01", 1);
        let f = write(&dir, "bad.prr", &bad);
        let e = read_rail(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert!(
            e.contains("bad.prr:43:1: '-4.37O4898E+01' is not a number"),
            "{e}"
        );
        // a wheel file given as rail
        let e = read_rail(&p("profiles/MBench_S1002_v3.prw"), ProfileFormat::Auto)
            .unwrap_err()
            .to_string();
        assert!(e.contains("wheel profile (type = 1)"), "{e}");
        // MiniProf with fewer points than announced
        let ban = std::fs::read_to_string(p("profiles/MBench_UIC60_v3.ban")).unwrap();
        let cut: String = ban.lines().take(300).collect::<Vec<_>>().join("\n");
        let f = write(&dir, "cut.ban", &cut);
        let e = read_rail(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert!(
            // the announced count
            e.contains("cut.ban:7:10:") && e.contains("announces 495 points"),
            "{e}"
        );
        // a wheel whose tread folds back (two points swapped)
        let mut lines: Vec<String> = (0..100)
            .map(|i| {
                let s = -20.0 + 0.5 * f64::from(i);
                format!("{s} {}", 0.05 * s)
            })
            .collect();
        lines.swap(40, 41);
        let f = write(&dir, "fold.csv", &lines.join("\n"));
        let e = read_wheel(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert!(
            e.contains("fold.csv:41:1:") && e.contains("not monotone"),
            "{e}"
        );
        // too few points, and text in a Y–Z file
        let f = write(&dir, "short.csv", "0 0\n1 0.1\n2 0.2\n");
        let e = read_wheel(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert!(e.contains("at least 8 points"), "{e}");
        let f = write(&dir, "text.csv", "y_mm,z_mm\n0,0\n1,abc\n");
        let e = read_wheel(&f, ProfileFormat::Auto).unwrap_err().to_string();
        assert_eq!(e, format!("{}:3:3: 'abc' is not a number", f.display()));
        // a rail that never reaches 14 mm below its top cannot be placed by gauge
        use std::fmt::Write as _;
        let mut flat = String::new();
        for i in 0..40 {
            let y = f64::from(i) - 20.0;
            let _ = writeln!(flat, "{y} {}", -0.01 * y * y);
        }
        let f = write(&dir, "flat.csv", &flat);
        let r = read_rail(&f, ProfileFormat::Auto).unwrap();
        let e = r
            .place(
                0.0,
                RailPlacement::Gauge {
                    half_gauge: 0.7175,
                    depth: 0.014,
                },
                &FitOptions::rail(),
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not reach 14.0 mm below its top"), "{e}");
    }
}
