//! Track geometry records: the CSV format of EN 13848-1 parameters keyed by distance, its
//! reader and writer, twist, and the per-rail combination of the channels.
//!
//! File format (one header line, `#` comments allowed, values in mm, distance in m):
//! `distance_m` and any non-empty subset of `longitudinal_level_left_mm`,
//! `longitudinal_level_right_mm`, `alignment_left_mm`, `alignment_right_mm`, `gauge_mm`
//! (deviation from nominal, positive wide) and `cross_level_mm` (left rail minus right rail
//! over the nominal contact base, positive when the left rail is higher). Signs follow the
//! engine frame (NOTATION.md): level positive up, alignment positive to the left.
//! Values are converted to metres once, at load, exactly on the decimal text, so that
//! reading and writing a record round-trips bit for bit.
//!
//! The record must be sampled at a constant step (the filters and the spectral analysis work
//! on a uniform grid); a gap or an irregular step is an input error naming its line.
//! This module does not filter or interpolate; see [`super::filter`] and
//! [`super::rails::RailIrregularities`].

use std::path::Path;

use crate::diag::{Error, Location};
use crate::output::{push_f64, push_f64_scaled, write_atomic};
use crate::textdata::Table;

/// The EN 13848-1 parameters a record may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    LevelLeft,
    LevelRight,
    AlignmentLeft,
    AlignmentRight,
    Gauge,
    CrossLevel,
}

impl Channel {
    /// All channels, in the column order of the file format.
    pub const ALL: [Channel; 6] = [
        Channel::LevelLeft,
        Channel::LevelRight,
        Channel::AlignmentLeft,
        Channel::AlignmentRight,
        Channel::Gauge,
        Channel::CrossLevel,
    ];

    /// The documented CSV column name (values in mm).
    pub fn column_name(self) -> &'static str {
        match self {
            Channel::LevelLeft => "longitudinal_level_left_mm",
            Channel::LevelRight => "longitudinal_level_right_mm",
            Channel::AlignmentLeft => "alignment_left_mm",
            Channel::AlignmentRight => "alignment_right_mm",
            Channel::Gauge => "gauge_mm",
            Channel::CrossLevel => "cross_level_mm",
        }
    }

    pub fn from_column_name(name: &str) -> Option<Channel> {
        Channel::ALL
            .into_iter()
            .find(|c| c.column_name().eq_ignore_ascii_case(name))
    }

    /// A short label for plots and tables.
    pub fn label(self) -> &'static str {
        match self {
            Channel::LevelLeft => "longitudinal level left",
            Channel::LevelRight => "longitudinal level right",
            Channel::AlignmentLeft => "alignment left",
            Channel::AlignmentRight => "alignment right",
            Channel::Gauge => "gauge deviation",
            Channel::CrossLevel => "cross level",
        }
    }

    /// Whether the channel is a lateral quantity (alignment, gauge) rather than a vertical one.
    pub fn is_lateral(self) -> bool {
        matches!(
            self,
            Channel::AlignmentLeft | Channel::AlignmentRight | Channel::Gauge
        )
    }

    fn index(self) -> usize {
        Channel::ALL.iter().position(|&c| c == self).unwrap_or(0)
    }
}

/// The distance column name.
pub const DISTANCE_COLUMN: &str = "distance_m";

/// Relative tolerance on the sampling step: a step differing from the first one by more than
/// this fraction is a gap or an irregular sampling.
const STEP_TOL: f64 = 1e-3;

/// A track geometry record on a uniform distance grid, SI units (m).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackRecord {
    /// Distance along the track \[m\], strictly increasing at a constant step.
    distance: Vec<f64>,
    /// Channels present, indexed like [`Channel::ALL`], in metres.
    channels: [Option<Vec<f64>>; 6],
}

impl TrackRecord {
    /// A record with no channel yet on the grid `s0 + i·dx`, `i < n`.
    pub fn on_grid(s0: f64, dx: f64, n: usize) -> Self {
        Self {
            distance: (0..n).map(|i| s0 + dx * i as f64).collect(),
            channels: Default::default(),
        }
    }

    /// A record from distances (checked: at least 2, finite, strictly increasing, uniform step).
    pub fn new(distance: Vec<f64>) -> Result<Self, String> {
        check_grid(&distance).map_err(|(_, msg)| msg)?;
        Ok(Self {
            distance,
            channels: Default::default(),
        })
    }

    /// Set (or replace) a channel \[m\]. Panics if the length differs from the distance grid.
    pub fn set(&mut self, channel: Channel, values: Vec<f64>) {
        assert_eq!(values.len(), self.distance.len(), "channel length");
        self.channels[channel.index()] = Some(values);
    }

    pub fn with(mut self, channel: Channel, values: Vec<f64>) -> Self {
        self.set(channel, values);
        self
    }

    pub fn remove(&mut self, channel: Channel) -> Option<Vec<f64>> {
        self.channels[channel.index()].take()
    }

    /// A channel \[m\], if present.
    pub fn get(&self, channel: Channel) -> Option<&[f64]> {
        self.channels[channel.index()].as_deref()
    }

    /// The channels present, in file order.
    pub fn channels(&self) -> impl Iterator<Item = (Channel, &[f64])> {
        Channel::ALL
            .into_iter()
            .filter_map(|c| self.get(c).map(|v| (c, v)))
    }

    pub fn distance(&self) -> &[f64] {
        &self.distance
    }
    pub fn len(&self) -> usize {
        self.distance.len()
    }
    pub fn is_empty(&self) -> bool {
        self.distance.is_empty()
    }
    /// The sampling step \[m\] (mean step over the record).
    pub fn dx(&self) -> f64 {
        let n = self.distance.len();
        (self.distance[n - 1] - self.distance[0]) / (n - 1) as f64
    }

    /// Apply `f` to every channel present (same grid).
    pub fn map_channels(&self, mut f: impl FnMut(Channel, &[f64]) -> Vec<f64>) -> TrackRecord {
        let mut out = TrackRecord {
            distance: self.distance.clone(),
            channels: Default::default(),
        };
        for (c, v) in self.channels() {
            out.set(c, f(c, v));
        }
        out
    }

    /// Read a record file; errors name the file and line.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse(path, &text)
    }

    /// Parse a record from text; `path` is used in messages only.
    pub fn parse(path: &Path, text: &str) -> Result<Self, Error> {
        // mm → m on the decimal text (exact), distance stays in m.
        let table = Table::parse_scaled(path, text, |h| {
            if Channel::from_column_name(h).is_some() {
                -3
            } else {
                0
            }
        })?;
        let Some(header) = table.header.clone() else {
            return Err(Error::input(
                Location::line(path, table.row_lines[0]),
                format!(
                    "a track record needs a header line naming its columns: {DISTANCE_COLUMN} and any of {}",
                    channel_names()
                ),
            ));
        };
        let hline = table.header_line;
        // the header's names at their own columns
        let at = |j: usize| crate::textdata::field_location(path, text, hline, j);
        let mut distance_col = None;
        let mut cols: Vec<(Channel, usize)> = Vec::new();
        for (j, name) in header.iter().enumerate() {
            if name.eq_ignore_ascii_case(DISTANCE_COLUMN) {
                if distance_col.replace(j).is_some() {
                    return Err(Error::input(
                        at(j),
                        format!("column '{name}' appears twice"),
                    ));
                }
            } else if let Some(c) = Channel::from_column_name(name) {
                if cols.iter().any(|&(k, _)| k == c) {
                    return Err(Error::input(
                        at(j),
                        format!("column '{name}' appears twice"),
                    ));
                }
                cols.push((c, j));
            } else {
                let mut known = vec![DISTANCE_COLUMN];
                known.extend(Channel::ALL.iter().map(|c| c.column_name()));
                let hint = crate::diag::closest(name, &known)
                    .map(|k| format!("; did you mean '{k}'?"))
                    .unwrap_or_default();
                return Err(Error::input(
                    at(j),
                    format!(
                        "unknown column '{name}' (expected {DISTANCE_COLUMN} and any of {}){hint}",
                        channel_names()
                    ),
                ));
            }
        }
        let Some(dcol) = distance_col else {
            return Err(Error::input(
                Location::line(path, hline),
                format!("missing column '{DISTANCE_COLUMN}' (distance along the track in m)"),
            ));
        };
        if cols.is_empty() {
            return Err(Error::input(
                Location::line(path, hline),
                format!("no geometry column: expected any of {}", channel_names()),
            ));
        }
        let distance = table.column(dcol);
        if let Err((k, msg)) = check_grid(&distance) {
            // at the distance of the offending row
            let loc = match table.row_lines.get(k) {
                Some(&line) => crate::textdata::field_location(path, text, line, dcol),
                None => Location::line(path, hline),
            };
            return Err(Error::input(loc, msg));
        }
        let mut rec = TrackRecord {
            distance,
            channels: Default::default(),
        };
        for (c, j) in cols {
            rec.set(c, table.column(j));
        }
        Ok(rec)
    }

    /// The record as CSV text (mm, exact inverse of the reader's conversion).
    pub fn to_csv_string(&self) -> String {
        let present: Vec<(Channel, &[f64])> = self.channels().collect();
        let mut s = String::with_capacity(24 * (present.len() + 1) * self.len() + 128);
        s.push_str(DISTANCE_COLUMN);
        for (c, _) in &present {
            s.push(',');
            s.push_str(c.column_name());
        }
        s.push('\n');
        for (i, &d) in self.distance.iter().enumerate() {
            push_f64(&mut s, d);
            for (_, v) in &present {
                s.push(',');
                push_f64_scaled(&mut s, v[i], 3);
            }
            s.push('\n');
        }
        s
    }

    /// Write the record atomically, with optional `#` comment lines first (provenance).
    pub fn write(&self, path: &Path, comments: &[String]) -> Result<(), Error> {
        let mut s = String::new();
        for c in comments {
            for line in c.lines() {
                s.push_str("# ");
                s.push_str(line);
                s.push('\n');
            }
        }
        s.push_str(&self.to_csv_string());
        write_atomic(path, s.as_bytes())
    }

    /// The cross level \[m\]: the channel if present, else the difference of the two
    /// longitudinal levels (EN 13848-1 defines cross level as the height difference of the
    /// running tables; with per-rail levels this is `z_L − z_R`).
    pub fn cross_level(&self) -> Option<Vec<f64>> {
        if let Some(c) = self.get(Channel::CrossLevel) {
            return Some(c.to_vec());
        }
        let (l, r) = (
            self.get(Channel::LevelLeft)?,
            self.get(Channel::LevelRight)?,
        );
        Some(l.iter().zip(r).map(|(a, b)| a - b).collect())
    }

    /// Twist over the base `base` \[m\] (EN 13848-1: the algebraic difference of two cross
    /// levels a base apart, here divided by the base, so dimensionless; ×1000 gives mm/m).
    /// Returns `(distance, twist)` for the points `s ≥ s_first + base`, with the rear cross
    /// level interpolated linearly when the base is not a multiple of the step.
    pub fn twist(&self, base: f64) -> Result<(Vec<f64>, Vec<f64>), String> {
        let c = self
            .cross_level()
            .ok_or("twist needs the cross level, or both longitudinal levels")?;
        if !(base > 0.0 && base.is_finite()) {
            return Err(format!("twist base must be positive, got {base}"));
        }
        let s0 = self.distance[0];
        let dx = self.dx();
        let shift = base / dx;
        let (mut s_out, mut t_out) = (Vec::new(), Vec::new());
        for (i, &s) in self.distance.iter().enumerate() {
            let back = i as f64 - shift;
            if back < -1e-9 {
                continue;
            }
            // Linear interpolation of c at s − base on the uniform grid.
            let k = (back.floor().max(0.0) as usize).min(self.len() - 1);
            let f = (back - k as f64).clamp(0.0, 1.0);
            let c_back = if k + 1 < self.len() {
                c[k] * (1.0 - f) + c[k + 1] * f
            } else {
                c[k]
            };
            s_out.push(s);
            t_out.push((c[i] - c_back) / base);
        }
        if s_out.is_empty() {
            return Err(format!(
                "the record ({} m from {s0} m) is shorter than the twist base {base} m",
                self.distance[self.len() - 1] - s0
            ));
        }
        Ok((s_out, t_out))
    }
}

fn channel_names() -> String {
    Channel::ALL
        .iter()
        .map(|c| c.column_name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Check a distance grid; on failure return the offending index and a message.
fn check_grid(d: &[f64]) -> Result<(), (usize, String)> {
    if d.len() < 2 {
        return Err((0, "a track record needs at least 2 rows".to_string()));
    }
    if let Some(k) = d.iter().position(|v| !v.is_finite()) {
        return Err((k, format!("distance {} is not a finite number", d[k])));
    }
    // order first, so that two swapped rows are reported as such and not as a gap before them
    for k in 1..d.len() {
        if d[k] <= d[k - 1] {
            return Err((
                k,
                format!(
                    "distance must increase strictly: {} follows {}{}",
                    d[k],
                    d[k - 1],
                    if k + 1 < d.len() && d[k + 1] > d[k - 1] {
                        " (are these two rows swapped?)"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    let dx = d[1] - d[0];
    for k in 1..d.len() {
        let step = d[k] - d[k - 1];
        if (step - dx).abs() > STEP_TOL * dx {
            let what = if step > dx {
                "gap in the record"
            } else {
                "irregular sampling"
            };
            return Err((
                k,
                format!(
                    "{what}: distance steps from {} to {} ({step} m) where the record is sampled every {dx} m; resample to a constant step",
                    d[k - 1],
                    d[k]
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TrackRecord, Error> {
        TrackRecord::parse(Path::new("rec.csv"), text)
    }

    #[test]
    fn reads_any_subset_of_channels_in_metres() {
        let r = parse(
            "# from the EM120\ndistance_m,cross_level_mm,ALIGNMENT_LEFT_MM\n0,1.5,-2\n0.25,1.25,0.5\n0.5,0,0\n",
        )
        .unwrap();
        assert_eq!(r.len(), 3);
        assert_eq!(r.dx(), 0.25);
        assert_eq!(r.get(Channel::CrossLevel).unwrap(), &[0.0015, 0.00125, 0.0]);
        assert_eq!(
            r.get(Channel::AlignmentLeft).unwrap(),
            &[-0.002, 0.0005, 0.0]
        );
        assert!(r.get(Channel::Gauge).is_none());
    }

    #[test]
    fn reading_and_writing_a_record_round_trips_exactly() {
        // Arbitrary full-precision values (not short decimals) in memory → file → memory.
        let n = 500;
        let mut rec = TrackRecord::on_grid(53_250.0, 0.25, n);
        for (k, c) in Channel::ALL.into_iter().enumerate() {
            let v = (0..n)
                .map(|i| 1e-3 * ((i as f64) * 0.37 + k as f64).sin() / 3.0)
                .collect();
            rec.set(c, v);
        }
        let text = rec.to_csv_string();
        let back = parse(&text).unwrap();
        assert_eq!(back, rec);
        // And file → memory → file is byte-identical.
        assert_eq!(back.to_csv_string(), text);
    }

    #[test]
    fn twist_of_a_linear_cross_level_ramp() {
        // Cross level rising 1 mm per metre: twist over any base is 1 mm/m.
        let n = 41;
        let rec = TrackRecord::on_grid(0.0, 0.25, n).with(
            Channel::CrossLevel,
            (0..n).map(|i| 1e-3 * 0.25 * i as f64).collect(),
        );
        let (s, t) = rec.twist(3.1).unwrap();
        assert_eq!(s[0], 3.25);
        assert!(t.iter().all(|v| (v - 1e-3).abs() < 1e-12), "{t:?}");
        // From the two levels when the cross level is absent.
        let rec2 = TrackRecord::on_grid(0.0, 1.0, 4)
            .with(Channel::LevelLeft, vec![0.0, 0.001, 0.002, 0.003])
            .with(Channel::LevelRight, vec![0.0; 4]);
        let (_, t2) = rec2.twist(2.0).unwrap();
        assert_eq!(t2.len(), 2);
        assert!((t2[0] - 1e-3).abs() < 1e-15);
        assert!(rec2.twist(10.0).is_err());
    }

    #[test]
    fn bad_records_are_errors_with_line_numbers() {
        let cases: [(&str, &str); 10] = [
            (
                "distance_m,level_mm\n0,1\n",
                "rec.csv:1:12: unknown column 'level_mm'",
            ),
            (
                "longitudinal_level_left_mm,gauge_mm\n0,1\n",
                "rec.csv:1:1: missing column 'distance_m'",
            ),
            ("distance_m\n0\n1\n", "rec.csv:1:1: no geometry column"),
            (
                "#c\ndistance_m,gauge_mm\n0,1\n1,2\n0.5,3\n",
                "rec.csv:5:1: distance must increase strictly: 0.5 follows 1",
            ),
            (
                "distance_m,gauge_mm\n0,1\n1,NaN\n",
                "rec.csv:3:3: value 'NaN' is not a finite number",
            ),
            (
                "distance_m,gauge_mm\n0,1\n1,2\n2,3\n7,3\n",
                "rec.csv:5:1: gap in the record: distance steps from 2 to 7",
            ),
            (
                "distance_m,gauge_mm\n0,1\n1,2\n3,3\n2,3\n4,3\n",
                "rec.csv:5:1: distance must increase strictly: 2 follows 3 (are these two rows swapped?)",
            ),
            (
                "distance_m,gauge_mm\n0,1\n1,\n",
                "rec.csv:3:3: missing value",
            ),
            (
                "0,1\n1,2\n",
                "rec.csv:1:1: a track record needs a header line",
            ),
            (
                "distance_m,gauge_mm,gauge_mm\n0,1,1\n1,2,2\n",
                "rec.csv:1:21: column 'gauge_mm' appears twice",
            ),
        ];
        for (text, expected) in cases {
            let e = parse(text).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(
                e.to_string().starts_with(expected),
                "{e}\nexpected: {expected}"
            );
        }
    }
}
