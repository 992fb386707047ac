//! Writing results: atomic file writes, CSV tables and SVG plots.
//!
//! Files are written to a temporary file in the target directory and renamed, so a reader never
//! sees a half-written file and an interrupted run leaves the previous complete file in place.
//! Temporary names carry the writer's process id ([`temporary_path`]), so that a later run can
//! tell the leftovers of a killed process from a live one's ([`remove_stale_temporaries`]).

pub mod plot;
pub mod results;

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::diag::Error;

/// Write `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d)
            .map_err(|e| Error::io(format!("cannot create directory {}", d.display()), e))?;
    }
    let tmp = temporary_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(format!("cannot write {}", path.display()), e)
    })
}

/// The temporary file `path` is written to before it is renamed into place:
/// `.NAME.PID.tmp` beside it, hidden and tagged with this process's id.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// The process id a [`temporary_path`] file name is tagged with.
pub fn temporary_owner(file_name: &str) -> Option<u32> {
    let stem = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (_, pid) = stem.rsplit_once('.')?;
    pid.parse().ok()
}

/// Whether process `pid` is running. Where that cannot be told (no `/proc`), every process
/// counts as running, so that nothing a live run writes is removed.
pub fn process_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Remove the temporary files in `dir` left by processes that have ended (a run killed before
/// it could clean up); returns how many were removed.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let own = std::process::id();
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = temporary_owner(&name.to_string_lossy()) else {
            continue;
        };
        if pid != own
            && !process_alive(pid)
            && e.file_type().is_ok_and(|t| t.is_file())
            && std::fs::remove_file(e.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

/// Format a CSV table from a header and columns of equal length (shortest-round-trip floats).
pub fn csv_string(header: &[String], columns: &[&[f64]]) -> String {
    let n = columns.first().map_or(0, |c| c.len());
    let mut s = String::with_capacity(16 * n * columns.len().max(1) + 64);
    s.push_str(&header.join(","));
    s.push('\n');
    for i in 0..n {
        for (j, c) in columns.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            push_f64(&mut s, c[i]);
        }
        s.push('\n');
    }
    s
}

/// Append a float in Rust's shortest round-trip form (exact when read back).
pub fn push_f64(s: &mut String, v: f64) {
    use std::fmt::Write as _;
    let _ = write!(s, "{v:?}");
}

/// Append `v · 10^pow10` as a decimal, shifting the decimal point of `v`'s shortest
/// round-trip form (no rounding), so that reading it back with the inverse shift
/// ([`crate::textdata::Table::read_scaled`]) gives `v` bit for bit. Used for unit conversion at
/// write time (m → mm with `pow10 = 3`).
pub fn push_f64_scaled(s: &mut String, v: f64, pow10: i32) {
    if pow10 == 0 || v == 0.0 || !v.is_finite() {
        push_f64(s, v);
        return;
    }
    let text = format!("{v:e}");
    let (mantissa, exp) = text.split_once('e').expect("`{:e}` always has an exponent");
    let exp: i32 = exp.parse().expect("`{:e}` writes an integer exponent");
    let (sign, mantissa) = mantissa
        .strip_prefix('-')
        .map_or(("", mantissa), |m| ("-", m));
    // Digits d1 d2 ... with value 0.d1d2... × 10^point.
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let point = exp + pow10 + 1;
    let ndig = digits.len() as i32;
    s.push_str(sign);
    if (-6..=0).contains(&point) {
        s.push_str("0.");
        s.push_str(&"0".repeat((-point) as usize));
        s.push_str(&digits);
    } else if point > 0 && point < ndig {
        s.push_str(&digits[..point as usize]);
        s.push('.');
        s.push_str(&digits[point as usize..]);
    } else if point >= ndig && point <= 17 {
        s.push_str(&digits);
        s.push_str(&"0".repeat((point - ndig) as usize));
        s.push_str(".0");
    } else {
        use std::fmt::Write as _;
        s.push_str(&digits[..1]);
        if ndig > 1 {
            s.push('.');
            s.push_str(&digits[1..]);
        }
        let _ = write!(s, "e{}", point - 1);
    }
}

/// Write a CSV table atomically.
pub fn write_csv(path: &Path, header: &[String], columns: &[&[f64]]) -> Result<(), Error> {
    write_atomic(path, csv_string(header, columns).as_bytes())
}

/// `s` with `&`, `<` and `>` escaped, for text in SVG and HTML.
pub(crate) fn escape_markup(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_floats_exactly() {
        let x = [0.1, 1.0 / 3.0, -2.5e-12];
        let s = csv_string(&["a [m]".to_string()], &[&x]);
        let back: Vec<f64> = s.lines().skip(1).map(|l| l.parse().unwrap()).collect();
        assert_eq!(back, x);
    }

    #[test]
    fn scaled_writes_read_back_exactly() {
        let cases = [
            (0.001234, "1.234"),
            (-1.5e-9, "-0.0000015"),
            (2.0, "2000.0"),
            (1.0 / 3.0, "333.3333333333333"),
            (1e20, "1e23"),
            (-7e-12, "-7e-9"),
        ];
        for (v, text) in cases {
            let mut s = String::new();
            push_f64_scaled(&mut s, v, 3);
            assert_eq!(s, text);
            let t = crate::textdata::Table::parse_scaled(
                Path::new("x.csv"),
                &format!("z_mm\n{s}\n"),
                |_| -3,
            )
            .unwrap();
            assert_eq!(t.rows[0][0], v, "{s}");
        }
    }

    #[test]
    fn atomic_write_creates_dirs_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/f.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let leftovers = std::fs::read_dir(p.parent().unwrap()).unwrap().count();
        assert_eq!(leftovers, 1);
    }

    #[test]
    fn a_failed_atomic_write_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        // a directory in the way makes the rename fail after the temporary was written
        let p = dir.path().join("summary.json");
        std::fs::create_dir(&p).unwrap();
        assert!(write_atomic(&p, b"{}").is_err());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn stale_temporaries_of_ended_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let own = temporary_path(&dir.path().join("channels.csv"));
        assert_eq!(
            temporary_owner(&own.file_name().unwrap().to_string_lossy()),
            Some(std::process::id())
        );
        std::fs::write(&own, "x").unwrap();
        // a pid above the kernel's limit (2^22) never runs
        let dead = dir.path().join(".channels.csv.99999999.tmp");
        std::fs::write(&dead, "x").unwrap();
        let other = dir.path().join("notes.tmp");
        std::fs::write(&other, "x").unwrap();
        assert_eq!(remove_stale_temporaries(dir.path()), 1);
        assert!(own.exists() && other.exists() && !dead.exists());
    }
}
