//! Reading numeric text tables: CSV or whitespace-separated columns, `#` comments, an optional
//! header line. Every value remembers its line so that errors say `file:line:col`.
//!
//! This is the one reader for the engine's data files (profiles, Δr tables, track records,
//! spectra). It knows nothing about what the columns mean.

use std::path::{Path, PathBuf};

use crate::diag::{Error, Location};

/// A numeric table read from a text file.
#[derive(Debug, Clone)]
pub struct Table {
    pub path: PathBuf,
    /// Column names from the header line, if the file has one.
    pub header: Option<Vec<String>>,
    /// Rows of values; all rows have the same length.
    pub rows: Vec<Vec<f64>>,
    /// One-based source line of each row.
    pub row_lines: Vec<usize>,
    /// One-based line of the header (0 if none).
    pub header_line: usize,
}

/// How fields are separated on a line.
fn split_fields(line: &str) -> Vec<(usize, &str)> {
    let sep: Option<char> = if line.contains(',') {
        Some(',')
    } else if line.contains(';') {
        Some(';')
    } else {
        None
    };
    let mut out = Vec::new();
    if let Some(c) = sep {
        let mut start = 0;
        for field in line.split(c) {
            let trimmed = field.trim();
            let lead = field.len() - field.trim_start().len();
            out.push((start + lead, trimmed));
            start += field.len() + 1;
        }
    } else {
        let mut in_field = None;
        for (i, ch) in line.char_indices() {
            if ch.is_whitespace() {
                if let Some(s) = in_field.take() {
                    out.push((s, &line[s..i]));
                }
            } else if in_field.is_none() {
                in_field = Some(i);
            }
        }
        if let Some(s) = in_field {
            out.push((s, &line[s..]));
        }
    }
    out
}

/// One-based columns (in characters) of the fields of a line, as the reader splits it.
pub fn field_columns(line: &str) -> Vec<usize> {
    let line = line.trim_end_matches('\r');
    split_fields(line)
        .iter()
        .map(|(b, _)| line[..*b].chars().count() + 1)
        .collect()
}

/// The location of field `j` of line `lineno` (one-based) of `text`; past the last field, the
/// end of the line (where the missing field belongs).
pub fn field_location(path: &Path, text: &str, lineno: usize, j: usize) -> Location {
    let line = text
        .lines()
        .nth(lineno.saturating_sub(1))
        .unwrap_or("")
        .trim_end_matches('\r');
    let col = field_columns(line)
        .get(j)
        .copied()
        .unwrap_or_else(|| line.trim_end().chars().count() + 1);
    Location::line_col(path, lineno, col)
}

fn parse_number(s: &str, pow10: i32) -> Option<f64> {
    // Accept Fortran-style exponents (1.0D+03) that some railway tools write.
    let special = s.contains(['n', 'N', 'i', 'I']);
    let fortran = s.contains(['D', 'd']) && !special;
    if pow10 == 0 || special {
        return if fortran {
            s.replace(['D', 'd'], "E").parse().ok()
        } else {
            s.parse().ok()
        };
    }
    let s = if fortran {
        s.replace(['D', 'd'], "E")
    } else {
        s.to_string()
    };
    // Scale by 10^pow10 on the decimal text, before rounding to f64, so that a unit conversion
    // at load is exact: the value is the correctly rounded scaled decimal.
    let (mantissa, exp) = match s.find(['e', 'E']) {
        Some(k) => (&s[..k], s[k + 1..].parse::<i32>().ok()?),
        None => (s.as_str(), 0),
    };
    if mantissa.is_empty() || mantissa.contains(['e', 'E']) {
        return None;
    }
    format!("{mantissa}e{}", exp.checked_add(pow10)?)
        .parse()
        .ok()
}

impl Table {
    /// Read a table from a file. `min_columns` rows with fewer columns are errors.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse(path, &text)
    }

    /// Parse a table from text; `path` is used in messages only.
    pub fn parse(path: &Path, text: &str) -> Result<Self, Error> {
        Self::parse_scaled(path, text, |_| 0)
    }

    /// Read a table whose columns are converted at load by powers of ten (e.g. mm → m with
    /// `-3`), chosen per header name by `pow10`. The shift is applied to the decimal text, so
    /// a value written with [`crate::output::push_f64_scaled`] by the inverse power reads back
    /// bit for bit.
    pub fn read_scaled(path: &Path, pow10: impl Fn(&str) -> i32) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse_scaled(path, &text, pow10)
    }

    /// [`Table::parse`] with the per-column decimal scaling of [`Table::read_scaled`]
    /// (columns of a file without header are not scaled).
    pub fn parse_scaled(
        path: &Path,
        text: &str,
        pow10: impl Fn(&str) -> i32,
    ) -> Result<Self, Error> {
        Self::parse_impl(path, text, pow10, &|_, _| true)
    }

    /// Read a table in which only the columns named in `needed` (by header; without a header,
    /// the first `needed.len()` columns) must hold finite numbers: other columns may hold NaN
    /// or infinities, as the engine's own tables do where a quantity does not exist (e.g. the
    /// secondary contact of `contact_table.csv`).
    pub fn read_needing(path: &Path, needed: &[&str]) -> Result<Self, Error> {
        let text = crate::diag::read_text(path)?;
        Self::parse_needing(path, &text, needed)
    }

    /// [`Table::read_needing`] from text.
    pub fn parse_needing(path: &Path, text: &str, needed: &[&str]) -> Result<Self, Error> {
        Self::parse_impl(path, text, |_| 0, &|name, j| match name {
            Some(n) => needed.contains(&n),
            None => j < needed.len(),
        })
    }

    /// The parser; `finite(name, column)` says whether a column must hold finite numbers.
    fn parse_impl(
        path: &Path,
        text: &str,
        pow10: impl Fn(&str) -> i32,
        finite: &dyn Fn(Option<&str>, usize) -> bool,
    ) -> Result<Self, Error> {
        let mut scale: Vec<i32> = Vec::new();
        let mut header = None;
        let mut header_line = 0;
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut row_lines = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let lineno = i + 1;
            let line = raw.trim_end_matches('\r');
            let trimmed = line.trim_start();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let fields = split_fields(line);
            let numeric: Vec<Option<f64>> = fields
                .iter()
                .enumerate()
                .map(|(j, (_, f))| parse_number(f, scale.get(j).copied().unwrap_or(0)))
                .collect();
            if rows.is_empty() && header.is_none() && numeric.iter().any(Option::is_none) {
                let names = fields
                    .iter()
                    .map(|(_, f)| f.to_string())
                    .collect::<Vec<_>>();
                scale = names.iter().map(|n| pow10(n)).collect();
                header = Some(names);
                header_line = lineno;
                continue;
            }
            let ncol = header
                .as_ref()
                .map_or_else(|| rows.first().map_or(fields.len(), Vec::len), Vec::len);
            if fields.len() != ncol {
                // at the first field too many, or at the end of a line that lacks some
                return Err(Error::input(
                    field_location(path, text, lineno, ncol),
                    format!("expected {ncol} columns, found {}", fields.len()),
                ));
            }
            let mut row = Vec::with_capacity(ncol);
            for (j, ((byte, f), v)) in fields.iter().zip(&numeric).enumerate() {
                let name = header.as_ref().and_then(|h| h.get(j)).map(String::as_str);
                // columns count characters, not bytes
                let col = line[..*byte].chars().count();
                match v {
                    Some(v) if v.is_finite() || !finite(name, j) => row.push(*v),
                    Some(_) => {
                        return Err(Error::input(
                            Location::line_col(path, lineno, col + 1),
                            format!("value '{f}' is not a finite number"),
                        ));
                    }
                    None => {
                        return Err(Error::input(
                            Location::line_col(path, lineno, col + 1),
                            if f.is_empty() {
                                "missing value".to_string()
                            } else {
                                format!("'{f}' is not a number")
                            },
                        ));
                    }
                }
            }
            rows.push(row);
            row_lines.push(lineno);
        }
        if rows.is_empty() {
            return Err(Error::input(
                Location::file(path),
                "the file holds no data rows",
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            header,
            rows,
            row_lines,
            header_line,
        })
    }

    pub fn ncols(&self) -> usize {
        self.rows[0].len()
    }

    pub fn nrows(&self) -> usize {
        self.rows.len()
    }

    /// The values of column `j`.
    pub fn column(&self, j: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r[j]).collect()
    }

    /// Index of a named column (case-insensitive), if the file has a header.
    pub fn find_column(&self, name: &str) -> Option<usize> {
        self.header
            .as_ref()?
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
    }

    /// The values of a named column, or an error naming the header line.
    pub fn column_named(&self, name: &str) -> Result<Vec<f64>, Error> {
        match self.find_column(name) {
            Some(j) => Ok(self.column(j)),
            None => Err(Error::input(
                Location::line(&self.path, self.header_line.max(1)),
                match &self.header {
                    Some(h) => format!("missing column '{name}' (found: {})", h.join(", ")),
                    None => format!("missing column '{name}': the file has no header line"),
                },
            )),
        }
    }

    /// Check that column `j` is strictly increasing; the error names the first offending line.
    pub fn require_increasing(&self, j: usize, what: &str) -> Result<(), Error> {
        for k in 1..self.rows.len() {
            if self.rows[k][j] <= self.rows[k - 1][j] {
                return Err(Error::input(
                    Location::line(&self.path, self.row_lines[k]),
                    format!(
                        "{what} must increase strictly: {} follows {}",
                        self.rows[k][j],
                        self.rows[k - 1][j]
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_csv_with_comments_and_header() {
        let t = Table::parse(
            Path::new("a.csv"),
            "# comment\ny_mm,delta_r_mm\n-1.0, 0.5\n0,0\n1,-0.5\n",
        )
        .unwrap();
        assert_eq!(t.header.as_ref().unwrap()[1], "delta_r_mm");
        assert_eq!(t.nrows(), 3);
        assert_eq!(t.column_named("DELTA_R_MM").unwrap(), vec![0.5, 0.0, -0.5]);
        assert_eq!(t.row_lines, vec![3, 4, 5]);
    }

    #[test]
    fn reads_whitespace_without_header_and_fortran_exponents() {
        let t = Table::parse(Path::new("p.dat"), "  1.0  2.0D+00\n\t3 4\n").unwrap();
        assert!(t.header.is_none());
        assert_eq!(t.rows, vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = Table::parse(Path::new("p.csv"), "a,b\n1,2\n3,x\n").unwrap_err();
        assert_eq!(e.to_string(), "p.csv:3:3: 'x' is not a number");
        // a missing value at the end of the line, one too many at itself
        let e = Table::parse(Path::new("p.csv"), "a,b\n1,2\n3\n").unwrap_err();
        assert_eq!(e.to_string(), "p.csv:3:2: expected 2 columns, found 1");
        let e = Table::parse(Path::new("p.csv"), "a,b\n1,2\n3,4, 5\n").unwrap_err();
        assert_eq!(e.to_string(), "p.csv:3:6: expected 2 columns, found 3");
        // columns count characters: a non-breaking space before a field is one column
        let e = Table::parse(Path::new("p.csv"), "a,b\n1,2\n\u{a0}3,x\n").unwrap_err();
        assert_eq!(e.to_string(), "p.csv:3:4: 'x' is not a number");
        let e = Table::parse(Path::new("p.csv"), "a,b\n1,NaN\n").unwrap_err();
        assert!(e.to_string().starts_with("p.csv:2:3:"), "{e}");
        let t = Table::parse(Path::new("p.csv"), "a,b\n1,2\n1,3\n").unwrap();
        let e = t.require_increasing(0, "distance").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("p.csv:3:1: distance must increase"),
            "{e}"
        );
        assert!(Table::parse(Path::new("e.csv"), "# only\n").is_err());
        // a column that is not needed may hold NaN; a needed one may not
        let t = Table::parse_needing(Path::new("p.csv"), "a,b\n1,NaN\n2,3\n", &["a"]).unwrap();
        assert!(t.rows[0][1].is_nan() && t.rows[1][1] == 3.0);
        let e = Table::parse_needing(Path::new("p.csv"), "a,b\n1,2\nNaN,3\n", &["a"]).unwrap_err();
        assert!(e.to_string().starts_with("p.csv:3:1: value 'NaN'"), "{e}");
        let e = Table::parse_needing(Path::new("p.csv"), "1,2\n3,inf\n", &["a", "b"]).unwrap_err();
        assert!(e.to_string().contains("not a finite number"), "{e}");
    }

    #[test]
    fn decimal_scaling_at_load_is_exact() {
        let t = Table::parse_scaled(
            Path::new("r.csv"),
            "d_m,z_mm\n1.5,0.3\n2,-1.25e2\n3,7D-1\n",
            |h| if h.ends_with("_mm") { -3 } else { 0 },
        )
        .unwrap();
        assert_eq!(t.column(0), vec![1.5, 2.0, 3.0]);
        // Exactly the decimals 0.3e-3, -1.25e-1, 7e-4 rounded once (not 0.3 / 1000).
        assert_eq!(t.column(1), vec![0.0003, -0.125, 0.0007]);
        let e = Table::parse_scaled(Path::new("r.csv"), "a_mm\n1e\n", |_| -3).unwrap_err();
        assert_eq!(e.to_string(), "r.csv:2:1: '1e' is not a number");
    }
}
