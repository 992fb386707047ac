//! A results directory is never corrupt: `engine run` killed at random moments (SIGKILL, which
//! it cannot catch) leaves either the previous complete set or a set whose `summary.json`
//! says how the run ended, with a `channels.csv` of whole rows that matches it; Ctrl-C stops
//! a run with the rows so far; a summary that cannot be written keeps the previous channels.

mod common;

use std::collections::HashSet;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{engine, repo, text};

const MODEL: &str = "models/corail.yaml";

fn spawn_run(out: &Path, duration: &str) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_engine"))
        .args(["run", MODEL, "--duration", duration, "--quiet", "--out"])
        .arg(out)
        .current_dir(repo())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("engine starts")
}

/// FNV-1a, 64 bits, as the summary documents it.
fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// A small random generator (xorshift64*), seeded from the clock or `KILL_SEED`.
struct Rng(u64);

impl Rng {
    fn new() -> Self {
        let seed = std::env::var("KILL_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| {
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .unwrap()
                    .as_nanos() as u64
            });
        Self(seed | 1)
    }
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn names(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

/// The process id a temporary file `.NAME.PID.tmp` is tagged with.
fn tmp_owner(name: &str) -> Option<u32> {
    let stem = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    stem.rsplit_once('.')?.1.parse().ok()
}

/// Every line of `csv` is whole: a header, then rows of as many numbers, the last one ended.
fn assert_whole_rows(csv: &[u8], ctx: &str) {
    let csv = std::str::from_utf8(csv).unwrap_or_else(|e| panic!("{ctx}: not UTF-8: {e}"));
    assert!(csv.ends_with('\n'), "{ctx}: the last line is cut");
    let mut lines = csv.lines();
    let ncol = lines.next().expect("header").split(',').count();
    for (i, l) in lines.enumerate() {
        let fields: Vec<&str> = l.split(',').collect();
        assert_eq!(
            fields.len(),
            ncol,
            "{ctx}: row {} has {} fields",
            i + 1,
            fields.len()
        );
        for f in fields {
            assert!(f.parse::<f64>().is_ok(), "{ctx}: row {}: '{f}'", i + 1);
        }
    }
}

/// What a results directory holds: the summary (if any) and the channels file's hash.
struct Set {
    summary: Option<serde_json::Value>,
    channels: Option<String>,
}

/// Check the invariants of a results directory after a kill. `before` is the channels hash
/// there before this run started, `killed` every process killed so far (all ended).
#[allow(clippy::naive_bytecount)] // a test counting lines needs no dependency
fn check_set(dir: &Path, before: Option<&str>, killed: &HashSet<u32>, ctx: &str) -> Set {
    for n in names(dir) {
        if Path::new(&n).extension().is_some_and(|e| e == "tmp") {
            let owner = tmp_owner(&n).unwrap_or_else(|| panic!("{ctx}: stray {n}"));
            assert!(
                killed.contains(&owner),
                "{ctx}: {n} does not belong to a killed run"
            );
        }
    }
    let channels = std::fs::read(dir.join("channels.csv")).ok();
    if let Some(c) = &channels {
        assert_whole_rows(c, ctx);
    }
    let hash = channels.as_deref().map(fnv1a64);
    let Ok(text) = std::fs::read_to_string(dir.join("summary.json")) else {
        assert!(
            channels.is_none(),
            "{ctx}: channels.csv without summary.json"
        );
        return Set {
            summary: None,
            channels: None,
        };
    };
    let s: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{ctx}: summary.json: {e}"));
    let status = s["status"].as_str().unwrap_or_else(|| panic!("{ctx}: {s}"));
    let named = s["channels"]["fnv1a64"].as_str();
    let matches = channels.as_ref().is_some_and(|c| {
        named == hash.as_deref()
            && s["channels"]["bytes"] == c.len()
            && s["channels"]["rows"] == c.iter().filter(|&&b| b == b'\n').count() - 1
            && s["channels"]["rows"] == s["samples"]
    });
    if status == "running" {
        // killed while switching: the summary names the killed writer, and the channels are
        // either still the previous ones or already the new ones it names
        let pid = s["pid"].as_u64().unwrap_or_else(|| panic!("{ctx}: {s}")) as u32;
        assert!(killed.contains(&pid), "{ctx}: running, pid {pid}");
        assert!(
            matches || (hash.is_some() && hash.as_deref() == before) || channels.is_none(),
            "{ctx}: running summary beside channels of neither run"
        );
    } else {
        assert!(
            status == "completed" || status == "interrupted" || status.starts_with("failed"),
            "{ctx}: status {status}"
        );
        assert!(
            matches,
            "{ctx}: {status} summary does not name channels.csv: {s}"
        );
        assert!(s["run_id"].as_str().is_some_and(|r| r.len() == 16), "{ctx}");
    }
    Set {
        summary: Some(s),
        channels: hash,
    }
}

#[test]
fn a_run_killed_at_random_moments_leaves_a_complete_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("corail");
    // a different duration each run, so that the channels of two runs differ
    let duration = |k: usize| format!("{}", 10 + k % 5);
    // a first, complete run times the runs and is the previous set of the first kill
    let t0 = Instant::now();
    let first = spawn_run(&out, &duration(0)).wait_with_output().unwrap();
    let wall = t0.elapsed().as_secs_f64();
    assert!(first.status.success(), "{}", text(&first.stderr));
    let mut rng = Rng::new();
    let seed = rng.0;
    let mut killed = HashSet::new();
    let mut before = check_set(&out, None, &killed, "first run").channels;
    let mut seen = HashSet::new();
    let trials = 8;
    for trial in 0..trials {
        let delay = 1.1 * wall * rng.unit();
        let mut child = spawn_run(&out, &duration(trial + 1));
        std::thread::sleep(Duration::from_secs_f64(delay));
        // SIGKILL, unless the run has already ended
        let _ = child.kill();
        let status = child.wait().unwrap();
        killed.insert(child.id());
        let ctx = format!("trial {trial} (seed {seed}), killed after {delay:.3} s of ~{wall:.3} s");
        let set = check_set(&out, before.as_deref(), &killed, &ctx);
        let state = set.summary.as_ref().map_or("none".to_string(), |s| {
            s["status"].as_str().unwrap_or("").to_string()
        });
        seen.insert(if status.success() {
            "finished".to_string()
        } else if set.channels.is_some() && set.channels == before {
            format!("previous set ({state})")
        } else {
            format!("new set ({state})")
        });
        // the reader's side: a finished set is analysed; a set left mid-switch is refused,
        // unless its channels are already the ones its summary names (then a warning)
        let a = engine(&["analyze", out.to_str().unwrap()]);
        let err = text(&a.stderr);
        let switched = set
            .summary
            .as_ref()
            .is_some_and(|s| s["channels"]["fnv1a64"].as_str() == set.channels.as_deref());
        if state == "running" && !switched {
            assert_eq!(a.status.code(), Some(2), "{ctx}: {err}");
            assert!(err.contains("not the file of this run"), "{ctx}: {err}");
        } else {
            assert!(a.status.success(), "{ctx}: analyze on {state}: {err}");
            assert_eq!(
                state != "completed",
                err.contains("did not complete"),
                "{ctx}: {err}"
            );
        }
        before = set.channels;
    }
    // a run that is not killed removes the leftovers of the killed ones
    let last = spawn_run(&out, &duration(trials + 1))
        .wait_with_output()
        .unwrap();
    assert!(last.status.success(), "{}", text(&last.stderr));
    let set = check_set(&out, before.as_deref(), &killed, "last run");
    assert_eq!(set.summary.unwrap()["status"], "completed");
    let hidden: Vec<String> = names(&out)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "left behind: {hidden:?}");
    // what the kills left, to see the spread: the previous set, the new one (killed in the
    // post-processing, or mid-switch: running), or the run had finished
    eprintln!("{trials} kills (seed {seed}, runs of {wall:.2} s): {seen:?}");
}

#[test]
fn ctrl_c_keeps_the_rows_so_far_as_an_interrupted_set() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("corail");
    let child = spawn_run(&out, "100");
    // wait until the integration writes its rows
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let tmp = out.join(format!(".channels.csv.{}.tmp", child.id()));
        if std::fs::metadata(&tmp).is_ok_and(|m| m.len() > 1_000_000) {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "no rows written: {:?}",
            names(&out)
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = Command::new("sh")
        .args(["-c", &format!("kill -INT {}", child.id())])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at t ="), "{err}");
    let set = check_set(&out, None, &HashSet::new(), "after Ctrl-C");
    let s = set.summary.unwrap();
    assert_eq!(s["status"], "interrupted", "{s}");
    let t = s["simulated_time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < 100.0, "{s}");
    let hidden: Vec<String> = names(&out)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "left behind: {hidden:?}");
    // the reader is told the set is partial
    let a = engine(&["analyze", out.to_str().unwrap(), "--segment", "1"]);
    assert!(a.status.success(), "{}", text(&a.stderr));
    assert!(
        text(&a.stderr).contains("status interrupted"),
        "{}",
        text(&a.stderr)
    );
}

#[test]
fn a_summary_that_cannot_be_written_keeps_the_previous_channels() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("vc");
    let run = |duration: &str| {
        engine(&[
            "run",
            "models/examples/vertical_car.yaml",
            "--duration",
            duration,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = run("1");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let old = std::fs::read(out.join("channels.csv")).unwrap();
    // a directory where the summary goes: the new summary cannot be renamed into place
    std::fs::remove_file(out.join("summary.json")).unwrap();
    std::fs::create_dir(out.join("summary.json")).unwrap();
    let o = run("2");
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("summary.json"), "{err}");
    assert_eq!(
        std::fs::read(out.join("channels.csv")).unwrap(),
        old,
        "the new channels.csv was switched in without its summary"
    );
    let left: Vec<String> = names(&out)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn analyze_refuses_channels_that_are_not_the_summarys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("vc");
    let o = engine(&[
        "run",
        "models/examples/vertical_car.yaml",
        "--duration",
        "1",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let a = engine(&["analyze", out.to_str().unwrap()]);
    assert!(a.status.success(), "{}", text(&a.stderr));
    // the channels of another run (here: one row fewer) beside this summary
    let csv = std::fs::read_to_string(out.join("channels.csv")).unwrap();
    let cut = csv.trim_end().rsplit_once('\n').unwrap().0.to_string() + "\n";
    std::fs::write(out.join("channels.csv"), cut).unwrap();
    let a = engine(&["analyze", out.to_str().unwrap()]);
    let err = text(&a.stderr);
    assert_eq!(a.status.code(), Some(2), "{err}");
    assert!(
        err.contains("summary.json") && err.contains("not the file of this run"),
        "{err}"
    );
}
