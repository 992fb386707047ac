//! DYTSI's RSGEO contact table (`RSGEO.dat`): a precomputed wheel–rail contact table of the
//! open-source DYTSI code (D. Bigoni, DTU, <https://github.com/daniele-bigoni/dytsi>,
//! LGPL-3.0), read as a second format of the `contact_table` path of the `wheel_rail` element.
//!
//! **Format** (DYTSI's reader `src/Application/Input/RSGEOTableReader.cpp` and the column enum
//! of `src/GeneralModel/RSGEOTable.h`, commit 8c3d600): a line starting with `#`, a header line
//! of quoted column names, then one whitespace-separated row per lateral displacement of the
//! wheelset on a uniform grid. DYTSI reads the columns by position:
//!
//! | # | header | meaning (SI) |
//! |---|---|---|
//! | 1 | `rh(51)` | lateral displacement y of the wheelset toward this wheel's flange [m] |
//! | 2 | `Normalforce` | normal force N0 of the quasi-static state at y [N] |
//! | 3 | `DATAN(TANDJA(1,1))` | contact angle δ [rad] |
//! | 4, 5 | `a(1,1)`, `b(1,1)` | contact-ellipse semi-axes at N0, a along the rolling direction [m] |
//! | 6 | `BJA(2,1,1)+0,75` | lateral position of the contact from the wheelset centre [m] |
//! | 7 | `R0J(1,1)` | rolling radius [m] |
//! | 8–10 | `c11`, `c22`, `c23` | Kalker's coefficients at the ellipse's a/b [-] |
//! | 11 | `BJA(3,1,1)` | vertical position of the contact [m] (not used, as in DYTSI) |
//! | 12 | `Penetration` | normal approach q0 that carries N0 [m] |
//! | 13 | `BJA(2,1,1)+0.75+rh(51)` | (DYTSI overwrites it at run time; not used) |
//!
//! The table describes one wheel; the other is its mirror image (DYTSI's `find_rsgeodata`
//! evaluates the left wheel at y and the right one at −y). So the grid must contain y = 0 and
//! both wheels are built on the symmetric part of it.
//!
//! **How the element uses it** (as DYTSI's `WheelSetComponent`): the normal force is Hertzian
//! around the tabulated state, N = N0 (1 + Δq/q0)^{3/2} = K δ^{3/2} with K = N0/q0^{3/2}; the
//! ellipse scales as (N/N0)^{1/3}; the creep forces use the tabulated C11, C22, C23 and no spin
//! moment (the table has no C33). The table has no profile curvatures, so our own Hertz and
//! Kalker from curvatures cannot be used with it. DYTSI measures the wheelset's vertical
//! position and roll from the table's quasi-static pose at y, which the table does not give:
//! the reader defines the table's height and roll columns so that at zero height and roll the
//! approach of each wheel along its normal equals the tabulated q0 (two equations per row:
//! (z + φ l_i) cos γ_i = q0_i), which gives DYTSI's normal forces to first order.

use std::path::Path;
use std::sync::Arc;

use super::columns::{ColumnTable, TableColumns, TabulatedColumns};
use crate::diag::{Error, Location};

/// Number of columns DYTSI's contact forces use (the 13th is not used).
const NEEDED_COLUMNS: usize = 12;

/// The columns of a DYTSI RSGEO table, SI units, one entry per row of the file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RsgeoTable {
    /// Lateral displacement of the wheelset toward this wheel's flange [m], uniform.
    pub y: Vec<f64>,
    /// Grid step [m].
    pub step: f64,
    /// Normal force N0 [N].
    pub normal: Vec<f64>,
    /// Contact angle δ [rad].
    pub gamma: Vec<f64>,
    /// Contact-ellipse semi-axes at N0: a (rolling direction), b [m].
    pub semi_a: Vec<f64>,
    pub semi_b: Vec<f64>,
    /// Lateral position of the contact from the wheelset centre [m] (> 0 outward).
    pub arm: Vec<f64>,
    /// Rolling radius [m].
    pub radius: Vec<f64>,
    /// Kalker's coefficients [-].
    pub c11: Vec<f64>,
    pub c22: Vec<f64>,
    pub c23: Vec<f64>,
    /// Vertical position of the contact [m] (read, not used by the element).
    pub z_contact: Vec<f64>,
    /// Normal approach q0 at N0 [m].
    pub penetration: Vec<f64>,
    /// One-based source line of each row.
    pub row_lines: Vec<usize>,
}

impl RsgeoTable {
    /// Read a table file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse(path, &text)
    }

    /// Parse table text (`path` names it in messages).
    pub fn parse(path: &Path, text: &str) -> Result<Self, Error> {
        let at = |line: usize, col: usize, m: String| {
            Error::input(Location::line_col(path, line, col), m)
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
        // the '#' line that opens the table block
        let opening = lines.by_ref().find(|(_, l)| !l.trim().is_empty());
        match opening {
            Some((_, l)) if l.trim_start().starts_with('#') => {}
            Some((n, l)) => {
                return Err(at(
                    n,
                    1 + l.chars().count() - l.trim_start().chars().count(),
                    "a DYTSI RSGEO table starts with a line beginning with '#'".into(),
                ));
            }
            None => {
                return Err(Error::input(
                    Location::file(path),
                    "the contact table is empty",
                ));
            }
        }
        // the header of column names
        let Some((hline, header)) = lines.next() else {
            return Err(Error::input(
                Location::file(path),
                "a DYTSI RSGEO table needs a header line of column names after the '#' line",
            ));
        };
        let names = fields(header);
        if let Some(&(c, f)) = names.iter().find(|(_, f)| f.parse::<f64>().is_ok()) {
            return Err(at(
                hline,
                c,
                format!(
                    "expected the header of quoted column names after the '#' line, found the number '{f}'"
                ),
            ));
        }
        let ncol = names.len();
        if ncol < NEEDED_COLUMNS {
            return Err(at(
                hline,
                1,
                format!(
                    "a DYTSI RSGEO table has at least {NEEDED_COLUMNS} columns (y, N, angle, a, b, lateral position, radius, c11, c22, c23, vertical position, penetration); this header names {ncol}"
                ),
            ));
        }
        let mut t = Self::default();
        for (n, line) in lines {
            let trimmed = line.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            if trimmed.starts_with('#') {
                return Err(at(
                    n,
                    1 + line.chars().count() - trimmed.chars().count(),
                    "a second table block: DYTSI tables with several contact points per wheel are not supported".into(),
                ));
            }
            let f = fields(line);
            if f.len() != ncol {
                let col = f
                    .get(ncol)
                    .map_or(line.trim_end().chars().count() + 1, |x| x.0);
                return Err(at(
                    n,
                    col,
                    format!("expected {ncol} values as in the header, found {}", f.len()),
                ));
            }
            let mut v = [0.0; NEEDED_COLUMNS];
            for (j, (c, s)) in f.iter().take(NEEDED_COLUMNS).enumerate() {
                v[j] = match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => x,
                    _ => return Err(at(n, *c, format!("'{s}' is not a number"))),
                };
            }
            // physical range of the columns the element uses
            for (j, what) in [
                (1, "the normal force"),
                (3, "the semi-axis a"),
                (4, "the semi-axis b"),
                (6, "the rolling radius"),
                (11, "the penetration"),
            ] {
                if v[j] <= 0.0 {
                    return Err(at(
                        n,
                        f[j].0,
                        format!(
                            "{what} must be positive (found {}); tables with contact-free rows are not supported",
                            v[j]
                        ),
                    ));
                }
            }
            if v[2].abs() >= std::f64::consts::FRAC_PI_2 {
                return Err(at(
                    n,
                    f[2].0,
                    format!("contact angle {} rad is not between -pi/2 and pi/2", v[2]),
                ));
            }
            t.y.push(v[0]);
            t.normal.push(v[1]);
            t.gamma.push(v[2]);
            t.semi_a.push(v[3]);
            t.semi_b.push(v[4]);
            t.arm.push(v[5]);
            t.radius.push(v[6]);
            t.c11.push(v[7]);
            t.c22.push(v[8]);
            t.c23.push(v[9]);
            t.z_contact.push(v[10]);
            t.penetration.push(v[11]);
            t.row_lines.push(n);
        }
        let n = t.y.len();
        if n < 3 {
            return Err(Error::input(
                Location::file(path),
                format!("a contact table needs at least 3 rows, found {n}"),
            ));
        }
        // a uniform grid, increasing
        // a wheelset's lateral displacement is tens of mm: beyond ±1 m the grid (whose
        // positions are y_0 + i·step) loses its step to rounding
        // the column of a row's lateral displacement (its first value)
        let y_col = |line: usize| {
            fields(text.lines().nth(line - 1).unwrap_or(""))
                .first()
                .map_or(1, |x| x.0)
        };
        if let Some(i) = t.y.iter().position(|v| !(v.abs() <= 1.0)) {
            return Err(at(
                t.row_lines[i],
                y_col(t.row_lines[i]),
                format!(
                    "lateral displacement {} m lies outside ±1 m (is the unit m?)",
                    t.y[i]
                ),
            ));
        }
        let step = (t.y[n - 1] - t.y[0]) / (n - 1) as f64;
        if !(step >= super::table::MIN_TABLE_STEP) {
            return Err(at(
                t.row_lines[1],
                y_col(t.row_lines[1]),
                format!(
                    "the lateral displacement (first column) must increase in steps of at least {} m",
                    super::table::MIN_TABLE_STEP
                ),
            ));
        }
        for (i, (&y, &line)) in t.y.iter().zip(&t.row_lines).enumerate() {
            let expect = t.y[0] + step * i as f64;
            if !((y - expect).abs() <= 1e-3 * step) {
                return Err(at(
                    line,
                    y_col(line),
                    format!(
                        "the lateral displacement must be a uniform grid: {y} m found where {expect} m was expected (step {step} m)"
                    ),
                ));
            }
        }
        t.step = step;
        // y = 0 on a node, with rows on both sides (the other wheel is the mirror image)
        let k0 = -t.y[0] / step;
        if t.y[0] >= 0.0 || t.y[n - 1] <= 0.0 || (k0 - k0.round()).abs() > 1e-3 {
            return Err(Error::input(
                Location::file(path),
                format!(
                    "the lateral displacements {} … {} m must contain y = 0 on a grid point: the other wheel is this one mirrored",
                    t.y[0],
                    t.y[n - 1]
                ),
            ));
        }
        Ok(t)
    }

    /// Index of the row at y = 0.
    fn zero_index(&self) -> usize {
        (-self.y[0] / self.step).round() as usize
    }

    /// Largest |y| [m] with rows at both +y and −y.
    pub fn symmetric_half_range(&self) -> f64 {
        let i0 = self.zero_index();
        let k = i0.min(self.y.len() - 1 - i0);
        k as f64 * self.step
    }

    /// The element's table columns for a wheelset: the left wheel at y, the right one at −y,
    /// on the symmetric part of the grid.
    pub fn columns(&self) -> TableColumns {
        let i0 = self.zero_index();
        let kmax = i0.min(self.y.len() - 1 - i0) as isize;
        let h = self.step;
        let y0 = -(kmax as f64) * h;
        let n = (2 * kmax + 1) as usize;
        // row of wheel `side` (0 left, 1 right) at grid point k ∈ −kmax..=kmax
        let row = |side: usize, k: isize| -> usize {
            let s = if side == 0 { 1 } else { -1 };
            (i0 as isize + s * k) as usize
        };
        let sign = [1.0, -1.0];
        let per_wheel = |f: &dyn Fn(usize, usize, f64) -> f64| -> [Vec<f64>; 2] {
            [0, 1].map(|side| {
                (-kmax..=kmax)
                    .map(|k| f(side, row(side, k), k as f64 * h))
                    .collect()
            })
        };
        let radius = per_wheel(&|_, j, _| self.radius[j]);
        let gamma = per_wheel(&|_, j, _| self.gamma[j]);
        let arm = per_wheel(&|side, j, _| sign[side] * self.arm[j]);
        let y_contact = per_wheel(&|side, j, y| y + sign[side] * self.arm[j]);
        // height and roll of the table's pose: (z + φ l_i) cos γ_i = q0_i for both wheels
        let mut z = Vec::with_capacity(n);
        let mut roll = Vec::with_capacity(n);
        for (k, (&l_left, &l_right)) in arm[0].iter().zip(&arm[1]).enumerate() {
            let p = [0, 1].map(|s| self.penetration[row(s, k as isize - kmax)] / gamma[s][k].cos());
            let phi = (p[0] - p[1]) / (l_left - l_right);
            roll.push(phi);
            z.push(p[0] - phi * l_left);
        }
        let side = ["left", "right"];
        let col = |name: String, v: Vec<f64>| Arc::new(ColumnTable::new(name, y0, h, v));
        let cols = |what: &str, v: [Vec<f64>; 2]| -> [Arc<ColumnTable>; 2] {
            let [l, r] = v;
            [
                col(format!("{what}_{}", side[0]), l),
                col(format!("{what}_{}", side[1]), r),
            ]
        };
        let nan = || [vec![f64::NAN; n], vec![f64::NAN; n]];
        let max_gamma = [0, 1].map(|s| gamma[s].iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let r0 = self.radius[i0];
        TableColumns {
            roll: col("contact_roll".into(), roll),
            z: col("contact_z".into(), z),
            radius: cols("radius", radius),
            gamma: cols("gamma", gamma),
            y_contact: cols("y_contact", y_contact),
            curvature_rolling: cols("curvature_rolling", nan()),
            curvature_lateral: cols("curvature_lateral", nan()),
            y_range: (y0, kmax as f64 * h),
            max_gamma,
            nominal_radius: [r0, r0],
            tabulated: Some(TabulatedColumns {
                normal: cols("normal_ref", per_wheel(&|_, j, _| self.normal[j])),
                penetration: cols("penetration_ref", per_wheel(&|_, j, _| self.penetration[j])),
                semi_a: cols("semi_a_ref", per_wheel(&|_, j, _| self.semi_a[j])),
                semi_b: cols("semi_b_ref", per_wheel(&|_, j, _| self.semi_b[j])),
                c11: cols("c11", per_wheel(&|_, j, _| self.c11[j])),
                c22: cols("c22", per_wheel(&|_, j, _| self.c22[j])),
                c23: cols("c23", per_wheel(&|_, j, _| self.c23[j])),
            }),
            packed: std::sync::Arc::default(),
        }
        .with_packed()
    }
}

/// Whitespace-separated fields with their one-based columns.
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    // columns count characters, not bytes
    let col = |b: usize| line[..b].chars().count() + 1;
    for (i, ch) in line.char_indices() {
        if ch.is_whitespace() {
            if let Some(s) = start.take() {
                out.push((col(s), &line[s..i]));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push((col(s), &line[s..]));
    }
    out
}

/// Whether a file is read as a DYTSI RSGEO table: by its extension `.dat` (DYTSI's name for
/// it, `RSGEO.dat`); contact tables of `engine contact` are `.csv`.
pub fn is_rsgeo_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("dat"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{TableFn, TableKind};

    /// Five rows of the shipped table around y = 0 (validation/data/dytsi/RSGEO_1o40.dat,
    /// lines 1701–1705: y = −2e-5 … 2e-5 m), with its '#' line and header.
    const SAMPLE: &str = "#\n\"rh(51)\"\t\"Normalforce\"\t\"DATAN(TANDJA(1,1))\"\t\"a(1,1)\"\t\"b(1,1)\"\t\"BJA(2,1,1)+0,75\"\t\"R0J(1,1)\"\t\"c11\"\t\"c22\"\t\"c23\"\t\"BJA(3,1,1)\"\t\"Penetration\"\t\"BJA(2,1,1)+0.75+rh(51)\"\n\
-2.0000000000e-05 6.6661351394e+04 1.4101686000e-02 5.9521300000e-03 6.6564800000e-03 7.5633940030e-01 4.2488230000e-01 4.1240793588e+00 3.5624569980e+00 1.3697861290e+00 -5.9237179000e-05 7.0132600000e-05 0.0000000000e+00\n\
-1.0000000000e-05 6.6661292537e+04 1.4164155000e-02 5.9520100000e-03 6.6545600000e-03 7.5632001350e-01 4.2488260000e-01 4.1243446924e+00 3.5627627253e+00 1.3700516708e+00 -5.9146688000e-05 7.0120000000e-05 0.0000000000e+00\n\
-5.2499441000e-16 6.6661236634e+04 1.4223235000e-02 5.9518500000e-03 6.6525600000e-03 7.5630064180e-01 4.2488290000e-01 4.1245652728e+00 3.5631048463e+00 1.3703218869e+00 -5.9055891000e-05 7.0107700000e-05 0.0000000000e+00\n\
1.0000000000e-05 6.6661183709e+04 1.4278942000e-02 5.9516500000e-03 6.6505000000e-03 7.5628128500e-01 4.2488319000e-01 4.1248203089e+00 3.5634421167e+00 1.3705954480e+00 -5.8964814000e-05 7.0095900000e-05 0.0000000000e+00\n\
2.0000000000e-05 6.6661133785e+04 1.4331292000e-02 5.9514200000e-03 6.6484200000e-03 7.5626194330e-01 4.2488349000e-01 4.1250475000e+00 3.5637470924e+00 1.3708662396e+00 -5.8873480000e-05 7.0084900000e-05 0.0000000000e+00\n";

    fn parse(text: &str) -> Result<RsgeoTable, Error> {
        RsgeoTable::parse(Path::new("t.dat"), text)
    }

    #[test]
    fn reads_the_columns_by_position() {
        let t = parse(SAMPLE).unwrap();
        assert_eq!(t.y.len(), 5);
        assert!((t.step - 1e-5).abs() < 1e-15);
        assert_eq!(t.row_lines, vec![3, 4, 5, 6, 7]);
        assert_eq!(t.normal[2], 6.6661236634e4);
        assert_eq!(t.gamma[2], 1.4223235e-2);
        assert_eq!((t.semi_a[2], t.semi_b[2]), (5.95185e-3, 6.65256e-3));
        assert_eq!(t.arm[2], 7.563006418e-1);
        assert_eq!(t.radius[2], 4.248829e-1);
        assert_eq!(
            (t.c11[2], t.c22[2], t.c23[2]),
            (4.1245652728, 3.5631048463, 1.3703218869)
        );
        assert_eq!(t.penetration[2], 7.01077e-5);
        assert!((t.symmetric_half_range() - 2e-5).abs() < 1e-15);
    }

    #[test]
    fn the_right_wheel_is_the_left_one_mirrored_and_the_pose_gives_the_tabulated_approach() {
        let t = parse(SAMPLE).unwrap();
        let c = t.columns();
        let m = c.tabulated.as_ref().unwrap();
        let at = |f: &Arc<ColumnTable>, y: f64| f.eval(y, TableKind::Value);
        // left at y = +1e-5 is row 4, right at y = +1e-5 is row 2 (y = −1e-5)
        assert_eq!(at(&c.radius[0], 1e-5), t.radius[3]);
        assert_eq!(at(&c.radius[1], 1e-5), t.radius[1]);
        assert_eq!(at(&m.normal[1], -2e-5), t.normal[4]);
        // lateral contact positions in the track frame: y ± arm
        assert!((at(&c.y_contact[0], 1e-5) - (1e-5 + t.arm[3])).abs() < 1e-15);
        assert!((at(&c.y_contact[1], 1e-5) - (1e-5 - t.arm[1])).abs() < 1e-15);
        // at zero height and roll each wheel's approach along its normal is q0
        for k in 0..5 {
            let y = (k as f64 - 2.0) * 1e-5;
            let (z, phi) = (at(&c.z, y), at(&c.roll, y));
            for w in 0..2 {
                let l = at(&c.y_contact[w], y) - y;
                let approach = (z + phi * l) * at(&c.gamma[w], y).cos();
                let q0 = at(&m.penetration[w], y);
                assert!(
                    (approach - q0).abs() < 1e-18,
                    "k {k} wheel {w}: {approach} vs {q0}"
                );
            }
        }
        // centred: symmetric, no roll
        assert!(at(&c.roll, 0.0).abs() < 1e-18);
        assert_eq!(c.nominal_radius, [t.radius[2]; 2]);
        assert_eq!(c.y_range, (-2e-5, 2e-5));
    }

    #[test]
    fn bad_tables_name_line_and_column() {
        let err = |text: &str| parse(text).unwrap_err().to_string();
        // no '#' line
        let e = err(&SAMPLE[2..]);
        assert!(
            e.starts_with("t.dat:1:1: a DYTSI RSGEO table starts with"),
            "{e}"
        );
        // a number that is not one: row 3 (line 5), second field
        let bad = SAMPLE.replace("6.6661236634e+04", "6.66x1236634e+4");
        let e = err(&bad);
        assert_eq!(e, "t.dat:5:19: '6.66x1236634e+4' is not a number");
        // a missing value
        let bad = SAMPLE.replace(" 0.0000000000e+00\n1.0000", "\n1.0000");
        let e = err(&bad);
        assert!(
            e.starts_with("t.dat:5:")
                && e.contains("expected 13 values as in the header, found 12"),
            "{e}"
        );
        // a non-positive normal force
        let bad = SAMPLE.replace("6.6661292537e+04", "-6.666129254e+04");
        let e = err(&bad);
        assert!(
            e.starts_with("t.dat:4:19: the normal force must be positive"),
            "{e}"
        );
        // a non-uniform grid
        let bad = SAMPLE.replace(
            "\n1.0000000000e-05 6.6661183709",
            "\n1.2000000000e-05 6.6661183709",
        );
        let e = err(&bad);
        assert!(
            e.starts_with("t.dat:6:1: the lateral displacement must be a uniform grid"),
            "{e}"
        );
        // a header with too few names
        let mut lines: Vec<&str> = SAMPLE.lines().collect();
        lines[1] = "\"rh(51)\" \"Normalforce\"";
        let e = err(&lines.join("\n"));
        assert!(
            e.starts_with("t.dat:2:1: a DYTSI RSGEO table has at least 12 columns"),
            "{e}"
        );
        // a second block
        let e = err(&format!("{SAMPLE}#\n"));
        assert!(e.starts_with("t.dat:8:1: a second table block"), "{e}");
        // no y = 0
        let shifted: String = SAMPLE.replace("-5.2499441000e-16", "3.0000000000e-05");
        assert!(err(&shifted).contains("uniform grid") || err(&shifted).contains("y = 0"));
    }

    #[test]
    fn only_dat_files_are_rsgeo_tables() {
        assert!(is_rsgeo_path(Path::new("a/RSGEO.dat")));
        assert!(!is_rsgeo_path(Path::new("contact_table.csv")));
    }
}
