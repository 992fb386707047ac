//! The result set of a run, `channels.csv` with its `summary.json`, and how a reader tells
//! whether a results directory holds a complete set.
//!
//! The writer ([`crate::simulate::run_from`]) streams the channels to a temporary file while
//! the previous set stays untouched, then switches: `summary.json` with `"status": "running"`
//! and the writer's `pid`, the channels file renamed into place, `summary.json` with the final
//! status. Every step is a rename, so a process killed at any moment leaves either the previous
//! set or a summary that says what happened. The summary identifies its channels file by row
//! count, size and FNV-1a hash ([`ChannelsId`]), so a pair that does not belong together is
//! detected ([`inspect`]).

use std::io::Read as _;
use std::path::Path;

use serde_json::{Value, json};

use crate::diag::{Error, Location};

/// The channels file of a results directory.
pub const CHANNELS: &str = "channels.csv";
/// The summary file of a results directory.
pub const SUMMARY: &str = "summary.json";

/// FNV-1a, 64 bits: a fixed, simple hash of the channels file's bytes (not cryptographic: it
/// detects a file that belongs to another run, not a forged one).
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    pub fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// The hash as 16 hexadecimal digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// What identifies a channels file: its data rows (after the header), bytes and hash.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelsId {
    pub rows: usize,
    pub bytes: u64,
    pub fnv1a64: String,
}

impl ChannelsId {
    /// The identity of the file at `path` as it is on disk.
    pub fn of_file(path: &Path) -> std::io::Result<Self> {
        let mut f = std::fs::File::open(path)?;
        let mut hash = Fnv1a::default();
        let (mut bytes, mut lines) = (0u64, 0usize);
        let mut buf = vec![0u8; 1 << 16];
        loop {
            let n = f.read(&mut buf)?;
            if n == 0 {
                break;
            }
            hash.update(&buf[..n]);
            bytes += n as u64;
            // a line count of a 64 KiB buffer does not justify a dependency
            #[allow(clippy::naive_bytecount)]
            {
                lines += buf[..n].iter().filter(|&&b| b == b'\n').count();
            }
        }
        Ok(Self {
            rows: lines.saturating_sub(1),
            bytes,
            fnv1a64: hash.hex(),
        })
    }

    /// The `channels` entry of the summary.
    pub fn to_json(&self) -> Value {
        json!({
            "file": CHANNELS,
            "rows": self.rows,
            "bytes": self.bytes,
            "fnv1a64": self.fnv1a64,
        })
    }

    fn from_json(v: &Value) -> Option<Self> {
        Some(Self {
            rows: usize::try_from(v.get("rows")?.as_u64()?).ok()?,
            bytes: v.get("bytes")?.as_u64()?,
            fnv1a64: v.get("fnv1a64")?.as_str()?.to_string(),
        })
    }
}

/// A new run identifier: 16 hexadecimal digits from the clock, the process id and the
/// standard library's per-process random hash keys.
pub fn new_run_id() -> String {
    use std::hash::{BuildHasher as _, Hasher as _};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    h.write_u128(now);
    h.write_u32(std::process::id());
    format!("{:016x}", h.finish())
}

/// What a results directory holds, as far as [`inspect`] accepts it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SetState {
    /// No `summary.json`: the channels were not written by `engine run` (nothing to check).
    Unchecked,
    /// A completed run whose channels match its summary.
    Completed { run_id: String },
    /// A run that stopped early, with the rows written until then matching its summary:
    /// `status` is `interrupted`, `failed: …`, or `interrupted` for a run that ended without
    /// finishing its summary.
    Stopped { run_id: String, status: String },
}

/// Check the result set in `dir`: the summary's status and whether `channels.csv` is the file
/// the summary names. A set being written by a live run, or a channels file that is not the
/// summary's, is an error (exit code 2) naming what was found; a set from a run that stopped
/// early is returned as [`SetState::Stopped`] for the caller to warn about.
pub fn inspect(dir: &Path) -> Result<SetState, Error> {
    let summary_path = dir.join(SUMMARY);
    let text = match std::fs::read_to_string(&summary_path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(SetState::Unchecked),
        Err(e) => {
            return Err(Error::io(
                format!("cannot read {}", summary_path.display()),
                e,
            ));
        }
    };
    let refuse = |msg: String| Err(Error::input(Location::file(&summary_path), msg));
    let Ok(summary) = serde_json::from_str::<Value>(&text) else {
        return refuse("not valid JSON; run the model again".into());
    };
    let run_id = summary["run_id"].as_str().unwrap_or("").to_string();
    let mut status = summary["status"].as_str().unwrap_or("").to_string();
    if status == "running" {
        let pid = summary["pid"].as_u64().and_then(|p| u32::try_from(p).ok());
        match pid {
            Some(p) if p != std::process::id() && super::process_alive(p) => {
                return refuse(format!(
                    "the results are being written by a run (process {p}); try again when it has finished"
                ));
            }
            _ => "interrupted (the run ended before finishing its summary)".clone_into(&mut status),
        }
    }
    if let Some(expected) = summary.get("channels").and_then(ChannelsId::from_json) {
        let channels_path = dir.join(CHANNELS);
        let found = match ChannelsId::of_file(&channels_path) {
            Ok(id) => id,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return refuse(format!(
                    "status {status}, and there is no {CHANNELS}; run the model again"
                ));
            }
            Err(e) => {
                return Err(Error::io(
                    format!("cannot read {}", channels_path.display()),
                    e,
                ));
            }
        };
        if found != expected {
            return refuse(format!(
                "status {status}, and {CHANNELS} is not the file of this run ({} rows, {} bytes, \
                 FNV-1a {} where the summary names {} rows, {} bytes, FNV-1a {}); run the model again",
                found.rows,
                found.bytes,
                found.fnv1a64,
                expected.rows,
                expected.bytes,
                expected.fnv1a64
            ));
        }
    }
    Ok(if status == "completed" {
        SetState::Completed { run_id }
    } else {
        SetState::Stopped { run_id, status }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_reference_values() {
        let hex = |s: &[u8]| {
            let mut h = Fnv1a::default();
            h.update(s);
            h.hex()
        };
        assert_eq!(hex(b""), "cbf29ce484222325");
        assert_eq!(hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(hex(b"foobar"), "85944171f73967e8");
    }

    fn set(dir: &Path, channels: &str, status: &str, extra: &[(&str, Value)]) {
        std::fs::write(dir.join(CHANNELS), channels).unwrap();
        let mut s = json!({"run_id": "r1", "status": status});
        s["channels"] = ChannelsId::of_file(&dir.join(CHANNELS)).unwrap().to_json();
        for (k, v) in extra {
            s[*k] = v.clone();
        }
        std::fs::write(dir.join(SUMMARY), s.to_string()).unwrap();
    }

    #[test]
    fn a_consistent_set_is_accepted_and_a_changed_channels_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        assert_eq!(inspect(d).unwrap(), SetState::Unchecked);
        set(d, "time [s],x [m]\n0.0,1.0\n0.1,2.0\n", "completed", &[]);
        assert_eq!(
            inspect(d).unwrap(),
            SetState::Completed {
                run_id: "r1".into()
            }
        );
        assert_eq!(ChannelsId::of_file(&d.join(CHANNELS)).unwrap().rows, 2);
        std::fs::write(d.join(CHANNELS), "time [s],x [m]\n0.0,1.0\n0.1,2.5\n").unwrap();
        let e = inspect(d).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("not the file of this run"), "{e}");
    }

    #[test]
    fn a_stale_running_summary_reads_as_interrupted_and_a_live_one_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let csv = "time [s],x [m]\n0.0,1.0\n";
        set(d, csv, "running", &[("pid", json!(99_999_999))]);
        match inspect(d).unwrap() {
            SetState::Stopped { status, .. } => assert!(status.starts_with("interrupted")),
            other => panic!("{other:?}"),
        }
        // the parent of this test process is alive
        let parent = std::fs::read_to_string("/proc/self/stat")
            .ok()
            .and_then(|s| {
                s.rsplit(')')
                    .next()?
                    .split_whitespace()
                    .nth(1)?
                    .parse::<u32>()
                    .ok()
            });
        if let Some(ppid) = parent {
            set(d, csv, "running", &[("pid", json!(ppid))]);
            let e = inspect(d).unwrap_err();
            assert!(e.to_string().contains("being written"), "{e}");
        }
    }
}
