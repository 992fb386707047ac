//! No input makes a reader panic, crash or hang: property tests that mutate the shipped files
//! (byte flips, deleted / duplicated / swapped lines, inserted tokens such as `1e308`, `nan`,
//! deep nesting, multi-byte characters, a byte-order mark or bytes that are not UTF-8,
//! truncation) and feed them to each reader in-process. Every error must be an input error
//! located in a file (`file:line:col`, or the file itself for whole-file problems); model
//! files also go through the compiler, where most sizes and grids are evaluated.
//!
//! `FUZZ_CASES=N` sets the number of cases per reader (the default keeps `cargo test` short);
//! `FUZZ_SEED=S` changes the random sequence. Inputs that ever failed are kept in
//! `tests/fuzz_corpus/<reader>/` and replayed by `fuzz_corpus_replays_without_panic`.

use std::fmt::Write as _;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use engine::diag::{Error, Location};
use engine_tests::repo_path;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

// ---------------------------------------------------------------------------------------------
// Mutations

/// Tokens that readers get wrong: extreme and special numbers, empty values, deep nesting,
/// multi-byte characters, a byte-order mark, bytes that are not UTF-8, separators.
const TOKENS: &[&[u8]] = &[
    b"1e308",
    b"-1e308",
    b"1e9",
    b"2e12",
    b"1e-300",
    b"5e-324",
    b"-0",
    b"0",
    b"-1",
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"",
    b"99999999999999999999999",
    b"[[[[[[[[[[[[",
    b"{{{{{{{{",
    b"((((((((((((",
    "×".as_bytes(),
    "µ".as_bytes(),
    "é".as_bytes(),
    "\u{feff}".as_bytes(),
    b"\xff\xfe",
    b"\xc3",
    b"\n",
    b"\r\n",
    b",",
    b";",
    b":",
    b"- ",
    b"#",
    b"\"",
    b"'",
    b"=",
    b"\t",
    b"*",
    b"/",
    b"^",
    b"!",
    b"%",
    b"point.begin",
    b"point.end",
    b"1D+999",
    b"0x10",
    b"1e",
    b"~",
    b"null",
    b"&a",
    b"*a",
    b"!!binary",
    b"<robot>",
    b"</link>",
    b"cone(1e9)",
    b"cone(0.05)",
    b"knife_edge(1e9)",
    b"knife_edge(1e-300)",
    b"S1002",
    b"54E1",
    // plausible numbers, so that mutated files also get past the readers' checks
    b"1",
    b"0.5",
    b"-2.5",
    b"1000",
    b"1e-3",
    b"12345.678",
];

/// Keys of model files, data-file headers and configurations whose values size grids, tables,
/// runs and loops: inserted with a token as their value.
const KEYS: &[&str] = &[
    "duration",
    "output_rate",
    "max_step",
    "rtol",
    "atol",
    "length",
    "dx",
    "taper",
    "start",
    "half_base",
    "seed",
    "band",
    "y_max",
    "y_step",
    "inclination",
    "gauge",
    "flange_back",
    "radius",
    "speed",
    "spin",
    "friction",
    "mass",
    "position",
    "wheel",
    "rail",
    "window_m",
    "step_m",
    "lowpass_hz",
    "lowpass_order",
    "segment_s",
    "peak_count",
    "units.len.f",
    "shift.y",
    "bound.y.min",
    "XYPoints",
    "ColumnDef",
];

/// Far deeper nesting than any file needs, to find recursion without a limit.
fn deep_nesting(open: u8, n: usize) -> Vec<u8> {
    vec![open; n]
}

/// A position in a collection of any length: a fraction of it in 64-bit fixed point (shrinks
/// toward the first item).
#[derive(Debug, Clone, Copy)]
struct Pick(u64);

impl Pick {
    fn index(self, len: usize) -> usize {
        ((len as u128 * u128::from(self.0)) >> 64) as usize
    }
}

fn pick() -> impl Strategy<Value = Pick> {
    any::<u64>().prop_map(Pick)
}

#[derive(Debug, Clone)]
enum Mutation {
    FlipBit(Pick, u8),
    SetByte(Pick, u8),
    DeleteLine(Pick),
    DuplicateLine(Pick),
    SwapLines(Pick, Pick),
    InsertToken(Pick, Pick),
    /// Replace the k-th number of the text (where most sizes and grids come from).
    ReplaceNumber(Pick, Pick),
    /// Replace the value after the k-th `key:` / `key =` / `key ` separator.
    ReplaceValue(Pick, Pick),
    DeleteRange(Pick, u16),
    /// Insert a line `key<sep>token` after a line, with that line's indentation.
    InsertKey(Pick, Pick, Pick, u8),
    InsertDeep(Pick, u8, u16),
    Truncate(Pick),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => (pick(), 0u8..8).prop_map(|(i, b)| Mutation::FlipBit(i, b)),
        1 => (pick(), any::<u8>()).prop_map(|(i, b)| Mutation::SetByte(i, b)),
        1 => pick().prop_map(Mutation::DeleteLine),
        1 => pick().prop_map(Mutation::DuplicateLine),
        1 => (pick(), pick()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        1 => (pick(), pick()).prop_map(|(a, t)| Mutation::InsertToken(a, t)),
        3 => (pick(), pick()).prop_map(|(a, t)| Mutation::ReplaceNumber(a, t)),
        2 => (pick(), pick()).prop_map(|(a, t)| Mutation::ReplaceValue(a, t)),
        1 => (pick(), 1u16..200).prop_map(|(a, n)| Mutation::DeleteRange(a, n)),
        1 => (pick(), 0u8..4, 1u16..3000).prop_map(|(a, k, n)| Mutation::InsertDeep(a, k, n)),
        1 => pick().prop_map(Mutation::Truncate),
        3 => (pick(), pick(), pick(), 0u8..3).prop_map(|(l, k, t, sep)| Mutation::InsertKey(l, k, t, sep)),
    ]
}

fn line_ranges(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        out.push((start, text.len()));
    }
    out
}

/// Byte ranges of the numbers in a text (a digit, with the sign, point and exponent around it).
fn number_ranges(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() {
            let mut s = i;
            while s > 0 && matches!(text[s - 1], b'-' | b'+' | b'.') {
                s -= 1;
            }
            let mut e = i;
            while e < text.len()
                && (text[e].is_ascii_digit()
                    || matches!(text[e], b'.' | b'e' | b'E')
                    || (matches!(text[e], b'-' | b'+') && matches!(text[e - 1], b'e' | b'E')))
            {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of values after a separator (`key: value`, `key = value`, `key value`).
fn value_ranges(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (s, e) in line_ranges(text) {
        let line = &text[s..e];
        if let Some(k) = line.iter().position(|&b| matches!(b, b':' | b'=' | b' ')) {
            let mut v = k + 1;
            while v < line.len() && line[v] == b' ' {
                v += 1;
            }
            let end = line
                .iter()
                .skip(v)
                .position(|&b| matches!(b, b',' | b'}' | b']' | b'\n' | b'\r' | b'#' | b';'))
                .map_or(line.len(), |p| v + p);
            if end > v {
                out.push((s + v, s + end));
            }
        }
    }
    out
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let n = text.len();
    let token = |t: &Pick| TOKENS[t.index(TOKENS.len())].to_vec();
    match m {
        Mutation::FlipBit(i, b) if n > 0 => text[i.index(n)] ^= 1 << b,
        Mutation::SetByte(i, b) if n > 0 => text[i.index(n)] = *b,
        Mutation::DeleteLine(i) => {
            let l = line_ranges(text);
            if !l.is_empty() {
                let (s, e) = l[i.index(l.len())];
                text.drain(s..e);
            }
        }
        Mutation::DuplicateLine(i) => {
            let l = line_ranges(text);
            if !l.is_empty() {
                let (s, e) = l[i.index(l.len())];
                let line = text[s..e].to_vec();
                text.splice(e..e, line);
            }
        }
        Mutation::SwapLines(a, b) => {
            let l = line_ranges(text);
            if l.len() >= 2 {
                let (mut x, mut y) = (l[a.index(l.len())], l[b.index(l.len())]);
                if x.0 > y.0 {
                    std::mem::swap(&mut x, &mut y);
                }
                if x != y {
                    let (lx, ly) = (text[x.0..x.1].to_vec(), text[y.0..y.1].to_vec());
                    text.splice(y.0..y.1, lx);
                    text.splice(x.0..x.1, ly);
                }
            }
        }
        Mutation::InsertToken(at, t) => {
            let p = at.index(n + 1);
            text.splice(p..p, token(t));
        }
        Mutation::ReplaceNumber(k, t) | Mutation::ReplaceValue(k, t) => {
            let r = if matches!(m, Mutation::ReplaceNumber(..)) {
                number_ranges(text)
            } else {
                value_ranges(text)
            };
            if !r.is_empty() {
                let (s, e) = r[k.index(r.len())];
                text.splice(s..e, token(t));
            }
        }
        Mutation::DeleteRange(at, len) if n > 0 => {
            let s = at.index(n);
            let e = (s + usize::from(*len)).min(n);
            text.drain(s..e);
        }
        Mutation::InsertDeep(at, k, len) => {
            let open = [b'[', b'{', b'(', b'-'][usize::from(*k) % 4];
            let p = at.index(n + 1);
            text.splice(p..p, deep_nesting(open, usize::from(*len)));
        }
        Mutation::Truncate(at) => text.truncate(at.index(n + 1)),
        Mutation::InsertKey(l, k, t, sep) => {
            let lines = line_ranges(text);
            let (indent, at) = match lines.get(l.index(lines.len().max(1))) {
                Some(&(s, e)) => {
                    let w = text[s..e].iter().take_while(|&&b| b == b' ').count();
                    (w, e)
                }
                None => (0, n),
            };
            let mut line = vec![b' '; indent];
            line.extend_from_slice(KEYS[k.index(KEYS.len())].as_bytes());
            line.extend_from_slice([&b": "[..], b" ", b" = "][usize::from(*sep) % 3]);
            line.extend(token(t));
            line.push(b'\n');
            if at > 0 && text.get(at - 1) != Some(&b'\n') {
                line.insert(0, b'\n');
            }
            text.splice(at..at, line);
        }
        _ => {}
    }
}

// ---------------------------------------------------------------------------------------------
// The files: a copy of the shipped models, profiles, tracks and tables, so that the relative
// paths inside model files resolve next to a mutated file without touching the repository.

struct Tree {
    root: PathBuf,
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

fn tree() -> &'static Tree {
    static TREE: OnceLock<Tree> = OnceLock::new();
    TREE.get_or_init(|| {
        // under the target directory (not a temporary directory that disappears): the input a
        // crash leaves behind is the last file written there
        let root =
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        copy_dir(&repo_path("models"), &root.join("models"));
        copy_dir(
            &repo_path("validation/data/dytsi"),
            &root.join("validation/data/dytsi"),
        );
        copy_dir(
            &repo_path("validation/data/en15302"),
            &root.join("validation/data/en15302"),
        );
        Tree { root }
    })
}

fn cases(default: u32) -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// One input longer than this is reported as a hang (the readers take milliseconds).
const CASE_LIMIT: Duration = Duration::from_secs(20);

/// Check an error: no I/O errors, numerical errors only where `numerical` allows them (the
/// compiler and the analysis evaluate values), and input errors located in a file.
fn check_error(e: &Error, numerical: bool) -> Result<(), String> {
    match e {
        Error::Input(d) => match &d.location {
            Location::None => Err(format!("input error without a location: {}", d.message)),
            Location::File(p) | Location::Line { path: p, .. } if p.as_os_str().is_empty() => {
                Err(format!("input error with an empty path: {}", d.message))
            }
            _ => {
                let msg = e.to_string();
                // the one-line form begins with the location; rendering must not panic
                let _ = e.render();
                if d.location.prefix().is_some_and(|p| msg.starts_with(&p)) {
                    Ok(())
                } else {
                    Err(format!("message does not begin with its location: {msg}"))
                }
            }
        },
        Error::Numerical(m) if numerical => {
            let _ = m;
            Ok(())
        }
        other => Err(format!("unexpected error kind: {other}")),
    }
}

/// What one reader does with a file, and which errors it may give besides located input errors.
type ReaderFn = fn(&Path) -> Result<(), Error>;

struct Reader {
    name: &'static str,
    /// Seed files, relative to the copied tree.
    seeds: Vec<PathBuf>,
    /// Numerical errors are allowed (compilation, analysis).
    numerical: bool,
    read: ReaderFn,
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// Where reader `reader` writes a mutated copy of `seed`: beside it, so that its relative
/// paths resolve, under a name of its own (readers run in parallel).
fn fuzz_path(reader: &str, seed: &Path) -> PathBuf {
    let name = seed.file_name().unwrap().to_string_lossy();
    // keep the whole extension (`.urdf.yaml` stays a side file's name)
    seed.with_file_name(format!("fuzz_{reader}_{name}"))
}

/// Run one input through a reader: no panic, no hang, every error located.
fn run_one(r: &Reader, path: &Path) -> Result<(), String> {
    run_counted(r, path, &mut Counts::default())
}

/// Outcomes of a run, for the summary line (so that a harness whose inputs all fail early
/// shows it).
#[derive(Debug, Default)]
struct Counts {
    accepted: u64,
    rejected: u64,
    /// Errors located at a whole file rather than a line.
    whole_file: u64,
}

fn run_counted(r: &Reader, path: &Path, counts: &mut Counts) -> Result<(), String> {
    let t0 = Instant::now();
    let out = std::panic::catch_unwind(AssertUnwindSafe(|| (r.read)(path)));
    let dt = t0.elapsed();
    match &out {
        Ok(Ok(())) => counts.accepted += 1,
        Ok(Err(e)) => {
            counts.rejected += 1;
            if let Error::Input(d) = e
                && matches!(d.location, Location::File(_))
            {
                counts.whole_file += 1;
            }
        }
        Err(_) => {}
    }
    let res = match out {
        Err(p) => Err(format!("panicked: {}", panic_message(&*p))),
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => check_error(&e, r.numerical),
    };
    if res.is_ok() && dt > CASE_LIMIT {
        return Err(format!("took {dt:?} (more than {CASE_LIMIT:?})"));
    }
    res
}

fn fuzz(r: &Reader, default_cases: u32) {
    let tree = tree();
    let seeds: Vec<(PathBuf, Vec<u8>)> = r
        .seeds
        .iter()
        .map(|s| {
            let p = tree.root.join(s);
            let text = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p, text)
        })
        .collect();
    let n = cases(default_cases);
    let seed: u64 = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..8 + r.name.len().min(24)].copy_from_slice(&r.name.as_bytes()[..r.name.len().min(24)]);
    let config = Config {
        cases: n,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key));
    let failures = tree.root.join("failures");
    let strategy = (pick(), prop::collection::vec(mutation(), 1..5));
    let t0 = Instant::now();
    let counts = std::cell::RefCell::new(Counts::default());
    let result = runner.run(&strategy, |(which, muts)| {
        let (seed_path, text) = &seeds[which.index(seeds.len())];
        let mut bytes = text.clone();
        for m in &muts {
            apply(&mut bytes, m);
        }
        let path = fuzz_path(r.name, seed_path);
        std::fs::write(&path, &bytes).unwrap();
        let res = run_counted(r, &path, &mut counts.borrow_mut());
        if let Err(msg) = &res {
            // the latest failing input is the smallest one found so far
            std::fs::create_dir_all(&failures).unwrap();
            let keep = failures.join(format!(
                "{}--{}",
                r.name,
                seed_path.file_name().unwrap().to_string_lossy()
            ));
            std::fs::write(&keep, &bytes).unwrap();
            return Err(TestCaseError::fail(format!(
                "{}: {msg} (input kept in {})",
                r.name,
                keep.display()
            )));
        }
        Ok(())
    });
    let c = counts.borrow();
    eprintln!(
        "fuzz {}: {n} inputs in {:.1} s ({} accepted, {} rejected, {} of them at a whole file)",
        r.name,
        t0.elapsed().as_secs_f64(),
        c.accepted,
        c.rejected,
        c.whole_file
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}

// ---------------------------------------------------------------------------------------------
// The readers

fn models_with(ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["models", "models/examples"] {
        let mut v: Vec<PathBuf> = std::fs::read_dir(repo_path(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                p.extension().is_some_and(|e| e == ext)
                    && !p.to_string_lossy().ends_with(".urdf.yaml")
            })
            .map(|p| Path::new(dir).join(p.file_name().unwrap()))
            .collect();
        v.sort();
        out.extend(v);
    }
    out
}

fn compile_spec(spec: Result<engine::spec::Spec, Error>) -> Result<(), Error> {
    engine::compile::compile(&spec?).map(|_| ())
}

fn yaml_reader() -> Reader {
    Reader {
        name: "yaml",
        seeds: models_with("yaml"),
        numerical: true,
        read: |p| compile_spec(engine::load::yaml::load(p)),
    }
}

fn vdl_reader() -> Reader {
    Reader {
        name: "vdl",
        seeds: models_with("vdl"),
        numerical: true,
        read: |p| compile_spec(engine::load::dsl::load(p)),
    }
}

fn urdf_reader() -> Reader {
    Reader {
        name: "urdf",
        seeds: vec!["models/examples/quarter_car.urdf".into()],
        numerical: true,
        read: |p| {
            // the side file of the shipped model beside the mutated URDF
            let side = engine::load::urdf::side_file(p);
            if !side.exists() {
                std::fs::copy(p.with_file_name("quarter_car.urdf.yaml"), &side).unwrap();
            }
            compile_spec(engine::load::urdf::load(p))
        },
    }
}

fn urdf_side_reader() -> Reader {
    Reader {
        name: "urdf_side",
        seeds: vec!["models/examples/quarter_car.urdf.yaml".into()],
        numerical: true,
        read: |side| {
            // `X.urdf.yaml` is the side file of `X.urdf`
            let urdf = side.with_extension("");
            if !urdf.exists() {
                std::fs::copy(urdf.with_file_name("quarter_car.urdf"), &urdf).unwrap();
            }
            compile_spec(engine::load::urdf::load(&urdf))
        },
    }
}

fn track_reader() -> Reader {
    Reader {
        name: "track_record",
        seeds: vec!["models/tracks/german_high_200m_seed1.csv".into()],
        numerical: false,
        read: |p| engine::track::record::TrackRecord::read(p).map(|_| ()),
    }
}

/// A small wheelset on the profiles read, through the contact search (where the profiles'
/// grids are built and evaluated).
fn contact_of(wheel: Option<&Path>, rail: Option<&Path>) -> Result<(), Error> {
    use engine::contact::command::{ProfileOptions, ProfileSource};
    use engine::contact::geometry::ContactGeometry;
    use engine::contact::table::{ContactTable, LateralGrid};
    let w = wheel.map_or_else(
        || ProfileSource::Named("S1002".into()),
        |p| ProfileSource::File(p.into()),
    );
    let r = rail.map_or_else(
        || ProfileSource::Named("54E1".into()),
        |p| ProfileSource::File(p.into()),
    );
    let opts = ProfileOptions {
        wheel: [w.clone(), w],
        rail: [r.clone(), r],
        ..ProfileOptions::default()
    };
    let setup = opts.setup()?;
    let g = ContactGeometry::new(&setup)?;
    ContactTable::compute(&g, &LateralGrid::new(-0.006, 0.006, 0.002)?)?;
    Ok(())
}

fn wheel_reader() -> Reader {
    Reader {
        name: "wheel_profile",
        seeds: vec![
            "models/profiles/S1002_sampled_0p1mm.csv".into(),
            "models/profiles/MBench_S1002_v3.prw".into(),
            "models/profiles/fuzz_seed_S1002.whl".into(),
        ],
        numerical: false,
        read: |p| {
            engine::contact::profile_io::read_wheel(
                p,
                engine::contact::profile_io::ProfileFormat::Auto,
            )?;
            // the contact search's errors concern the pair of profiles and the lateral range
            // (as `engine contact` reports them): only the absence of panics is checked there
            let _ = contact_of(Some(p), None);
            Ok(())
        },
    }
}

fn rail_reader() -> Reader {
    Reader {
        name: "rail_profile",
        seeds: vec![
            "models/profiles/rail_54E1_variantA_EN13674_head_uncanted.csv".into(),
            "models/profiles/rail_60E1_variantA_EN13674_head_uncanted.csv".into(),
            "models/profiles/rail_UIC60_variantB_MBench_head_uncanted.csv".into(),
            "models/profiles/MBench_UIC60_v3.prr".into(),
            "models/profiles/MBench_UIC60_v3.ban".into(),
        ],
        numerical: false,
        read: |p| {
            engine::contact::profile_io::read_rail(
                p,
                engine::contact::profile_io::ProfileFormat::Auto,
            )?;
            let _ = contact_of(None, Some(p));
            Ok(())
        },
    }
}

fn delta_r_reader() -> Reader {
    use engine::contact::conicity::{
        ConicityMethod, DeltaRConvention, DeltaRFunction, equivalent_conicity,
    };
    let mut seeds: Vec<PathBuf> = (1..=9)
        .map(|k| PathBuf::from(format!("validation/data/en15302/E{k}_delta_r.csv")))
        .filter(|p| repo_path(&p.to_string_lossy()).exists())
        .collect();
    seeds.push("models/fuzz_seed_contact_table.csv".into());
    Reader {
        name: "delta_r",
        seeds,
        numerical: false,
        read: |p| {
            for conv in [DeltaRConvention::Engine, DeltaRConvention::En15302] {
                let dr = DeltaRFunction::read(p, conv)?;
                for m in [ConicityMethod::Harmonic, ConicityMethod::Regression] {
                    // amplitudes beyond the table are located errors, not panics
                    let _ = equivalent_conicity(&dr, &[1e-3, 3e-3, 6e-3], m).map_err(|e| {
                        check_error(&e, false).map_err(|m| panic!("equivalent conicity: {m}"))
                    });
                }
            }
            Ok(())
        },
    }
}

fn contact_table_reader() -> Reader {
    Reader {
        name: "contact_table",
        seeds: vec!["models/fuzz_seed_contact_table.csv".into()],
        numerical: false,
        read: |p| {
            let t = engine::contact::table::ContactTable::read_csv(p)?;
            evaluate(&engine::contact::columns::TableColumns::new(&t));
            Ok(())
        },
    }
}

fn dytsi_reader() -> Reader {
    Reader {
        name: "dytsi",
        seeds: vec!["validation/data/dytsi/RSGEO_1o40.dat".into()],
        numerical: false,
        read: |p| {
            let t = engine::contact::dytsi::RsgeoTable::read(p)?;
            evaluate(&t.columns());
            Ok(())
        },
    }
}

/// Evaluate a table's columns as the wheel–rail element does, inside and beyond its range
/// (where an index past the end of the columns would panic).
fn evaluate(c: &engine::contact::columns::TableColumns) {
    use engine::expr::{TableFn, TableKind};
    let (lo, hi) = c.y_range;
    for y in [
        lo,
        hi,
        0.5 * (lo + hi),
        lo - 1e-3,
        hi + 1e-3,
        f64::NAN,
        1e300,
        -1e300,
    ] {
        for col in [&c.roll, &c.z, &c.radius[0], &c.gamma[1]] {
            for kind in [TableKind::Value, TableKind::D1] {
                let _ = col.eval(y, kind);
            }
        }
    }
}

/// Short synthetic channels holding every name a configuration refers to.
fn channels_for(cfg: &engine::analysis::AnalysisConfig) -> engine::analysis::Channels {
    let mut names: Vec<String> = cfg
        .channel_references()
        .iter()
        .map(|(n, _)| (*n).to_string())
        .collect();
    names.sort();
    names.dedup();
    let n = 400;
    let fs = 100.0;
    let rows = (0..n)
        .map(|i| {
            let t = f64::from(i) / fs;
            let mut r = vec![t];
            r.extend((0..names.len()).map(|k| 1e4 + 1e3 * (t * (3.0 + k as f64)).sin()));
            r
        })
        .collect();
    let mut header = vec!["time [s]".to_string()];
    header.extend(names);
    let t = engine::textdata::Table {
        path: "channels.csv".into(),
        header: Some(header),
        rows,
        row_lines: (2..n as usize + 2).collect(),
        header_line: 1,
    };
    engine::analysis::Channels::from_table(&t).expect("synthetic channels")
}

fn analysis_reader() -> Reader {
    Reader {
        name: "analysis_config",
        seeds: vec![
            "models/fuzz_seed_analysis_corail.yaml".into(),
            "models/fuzz_seed_analysis_manchester.yaml".into(),
            "models/fuzz_seed_analysis_wheelset.json".into(),
        ],
        numerical: true,
        read: |p| {
            let cfg = engine::analysis::AnalysisConfig::read(p)?;
            let ch = channels_for(&cfg);
            // the analysis's own errors come from the configuration's values (no position
            // in the file is known there), so only their absence of panics and hangs is checked
            let _ = engine::analysis::analyze(&ch, &cfg);
            Ok(())
        },
    }
}

/// The corail model's `analysis:` section (PSDs, comfort and safety on named channels).
fn corail_analysis() -> &'static engine::analysis::AnalysisConfig {
    static CFG: OnceLock<engine::analysis::AnalysisConfig> = OnceLock::new();
    CFG.get_or_init(|| {
        let spec = engine::load::yaml::load(&repo_path("models/corail.yaml")).unwrap();
        spec.analysis.expect("corail has an analysis section").value
    })
}

fn channels_reader() -> Reader {
    Reader {
        name: "channels",
        seeds: vec!["models/fuzz_seed_channels.csv".into()],
        numerical: true,
        read: |p| {
            let ch = engine::analysis::Channels::read(p)?;
            // as `engine analyze` runs on it; the analysis's errors carry no position
            let _ = engine::analysis::analyze(&ch, corail_analysis());
            Ok(())
        },
    }
}

/// Seeds that the repository does not ship as files: a wheel in MiniProf `.whl`, a contact
/// table as `engine contact` writes it, and the `analysis:` sections of models as
/// configuration files.
fn write_generated_seeds() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        let root = &tree().root;
        // .whl: X from the flange back (taping line at 70 mm), Y the radius increase
        let csv =
            engine::textdata::Table::read(&repo_path("models/profiles/S1002_sampled_0p1mm.csv"))
                .unwrap();
        let js = csv.find_column("S_mm").unwrap();
        let jf = csv.find_column("F_mm").unwrap();
        let mut whl = String::from("Format=MiniProf\nColumnDef=X,Y\nXYPoints=");
        let pts: Vec<_> = csv.rows.iter().step_by(5).collect();
        let _ = write!(whl, "{}\n\n", pts.len());
        for r in pts {
            let _ = writeln!(whl, "{:.4} {:.4}", r[js] + 70.0, r[jf]);
        }
        std::fs::write(root.join("models/profiles/fuzz_seed_S1002.whl"), whl).unwrap();
        // contact table of S1002 on 54E1 on a coarse grid
        let setup = engine::contact::command::ProfileOptions::default()
            .setup()
            .unwrap();
        let g = engine::contact::geometry::ContactGeometry::new(&setup).unwrap();
        let grid = engine::contact::table::LateralGrid::new(-0.008, 0.008, 0.0005).unwrap();
        let t = engine::contact::table::ContactTable::compute(&g, &grid).unwrap();
        std::fs::write(root.join("models/fuzz_seed_contact_table.csv"), t.to_csv()).unwrap();
        // `channels.csv` of a run with every channel the corail analysis names
        let ch = channels_for(corail_analysis());
        let mut csv = String::from("time [s]");
        for n in &ch.names {
            let _ = write!(csv, ",{n} [N]");
        }
        csv.push('\n');
        for (i, t) in ch.time.iter().enumerate() {
            let _ = write!(csv, "{t}");
            for d in &ch.data {
                let _ = write!(csv, ",{}", d[i]);
            }
            csv.push('\n');
        }
        std::fs::write(root.join("models/fuzz_seed_channels.csv"), csv).unwrap();
        // analysis sections
        for (model, out) in [
            ("models/corail.yaml", "fuzz_seed_analysis_corail.yaml"),
            (
                "models/manchester_vehicle1.yaml",
                "fuzz_seed_analysis_manchester.yaml",
            ),
        ] {
            let text = std::fs::read_to_string(repo_path(model)).unwrap();
            std::fs::write(root.join("models").join(out), analysis_section(&text)).unwrap();
        }
        let spec = engine::load::yaml::load(&repo_path("models/examples/wheelset.yaml")).unwrap();
        let cfg = spec
            .analysis
            .expect("the wheelset has an analysis section")
            .value;
        std::fs::write(
            root.join("models/fuzz_seed_analysis_wheelset.json"),
            serde_json::to_string_pretty(&cfg).unwrap(),
        )
        .unwrap();
    });
}

/// The `analysis:` block of a YAML model, de-indented into a configuration file of its own.
fn analysis_section(model: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for line in model.lines() {
        if inside {
            if !line.is_empty() && !line.starts_with(' ') && !line.starts_with('#') {
                break;
            }
            out.push_str(line.strip_prefix("  ").unwrap_or(line));
            out.push('\n');
        } else if line.starts_with("analysis:") {
            inside = true;
        }
    }
    assert!(!out.trim().is_empty(), "no analysis section");
    out
}

fn all_readers() -> Vec<Reader> {
    vec![
        yaml_reader(),
        vdl_reader(),
        urdf_reader(),
        urdf_side_reader(),
        track_reader(),
        wheel_reader(),
        rail_reader(),
        delta_r_reader(),
        contact_table_reader(),
        dytsi_reader(),
        analysis_reader(),
        channels_reader(),
    ]
}

fn fuzz_reader(name: &str, default_cases: u32) {
    write_generated_seeds();
    let r = all_readers().into_iter().find(|r| r.name == name).unwrap();
    fuzz(&r, default_cases);
}

#[test]
fn fuzz_yaml_models() {
    fuzz_reader("yaml", 1500);
}

#[test]
fn fuzz_vdl_models() {
    fuzz_reader("vdl", 1500);
}

#[test]
fn fuzz_urdf_models() {
    fuzz_reader("urdf", 800);
}

#[test]
fn fuzz_urdf_side_files() {
    fuzz_reader("urdf_side", 800);
}

#[test]
fn fuzz_track_records() {
    fuzz_reader("track_record", 500);
}

#[test]
fn fuzz_wheel_profiles() {
    fuzz_reader("wheel_profile", 800);
}

#[test]
fn fuzz_rail_profiles() {
    fuzz_reader("rail_profile", 800);
}

#[test]
fn fuzz_delta_r_tables() {
    fuzz_reader("delta_r", 1000);
}

#[test]
fn fuzz_contact_tables() {
    fuzz_reader("contact_table", 1000);
}

#[test]
fn fuzz_dytsi_tables() {
    fuzz_reader("dytsi", 400);
}

#[test]
fn fuzz_analysis_configs() {
    fuzz_reader("analysis_config", 1000);
}

#[test]
fn fuzz_channels() {
    fuzz_reader("channels", 300);
}

// ---------------------------------------------------------------------------------------------
// The regression corpus

/// Every input that ever failed, replayed: `tests/fuzz_corpus/<reader>/<path>`, where `<path>`
/// is where the input is placed in the copied tree (so that its relative paths resolve).
#[test]
fn fuzz_corpus_replays_without_panic() {
    write_generated_seeds();
    let corpus = repo_path("tests/fuzz_corpus");
    let mut replayed = 0;
    for r in all_readers() {
        let dir = corpus.join(r.name);
        let mut files = Vec::new();
        collect(&dir, &mut files);
        for f in files {
            let rel = f.strip_prefix(&dir).unwrap();
            if rel.to_string_lossy().ends_with(".txt")
                || rel.file_name().is_some_and(|n| n == "README.md")
            {
                continue;
            }
            let dest = tree().root.join(rel);
            std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
            std::fs::copy(&f, &dest).unwrap();
            if let Err(m) = run_one(&r, &dest) {
                panic!("{}: {m}", f.display());
            }
            replayed += 1;
        }
    }
    assert!(replayed > 0, "the corpus is empty");
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut v: Vec<PathBuf> = rd.map(|e| e.unwrap().path()).collect();
    v.sort();
    for p in v {
        if p.is_dir() {
            collect(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// The mutations themselves do what they say (a harness that mutates nothing finds nothing).
#[test]
fn mutations_change_the_text() {
    let text = b"a: 1\nb: 2.5e3\nc: [x, y]\n".to_vec();
    let mut t = text.clone();
    apply(&mut t, &Mutation::DeleteLine(nth(0, 3)));
    assert_eq!(t, b"b: 2.5e3\nc: [x, y]\n");
    let mut t = text.clone();
    let k = TOKENS.iter().position(|t| *t == b"1e308").unwrap();
    apply(
        &mut t,
        &Mutation::ReplaceNumber(nth(1, 2), nth(k, TOKENS.len())),
    );
    assert_eq!(t, b"a: 1\nb: 1e308\nc: [x, y]\n");
    let mut t = text.clone();
    apply(&mut t, &Mutation::SwapLines(nth(0, 3), nth(2, 3)));
    assert_eq!(t, b"c: [x, y]\nb: 2.5e3\na: 1\n");
    let mut t = text.clone();
    apply(&mut t, &Mutation::Truncate(nth(0, text.len() + 1)));
    assert!(t.is_empty());
    let mut t = text.clone();
    let y = KEYS.iter().position(|k| *k == "y_step").unwrap();
    apply(
        &mut t,
        &Mutation::InsertKey(nth(1, 3), nth(y, KEYS.len()), nth(k, TOKENS.len()), 0),
    );
    assert_eq!(t, b"a: 1\nb: 2.5e3\ny_step: 1e308\nc: [x, y]\n");
    assert_eq!(number_ranges(b"x -1.5e-3, 7"), vec![(2, 9), (11, 12)]);
}

/// The pick of item `k` of `len`.
fn nth(k: usize, len: usize) -> Pick {
    let p = Pick(((k as u128 * 2 + 1) * (1u128 << 64) / (2 * len as u128)) as u64);
    assert_eq!(p.index(len), k);
    p
}

/// Every seed, unmutated, is accepted by its reader: the mutations start from valid input.
#[test]
fn seeds_are_accepted() {
    write_generated_seeds();
    for r in all_readers() {
        for s in &r.seeds {
            let seed = tree().root.join(s);
            let path = fuzz_path(&format!("{}_seed", r.name), &seed);
            std::fs::copy(&seed, &path).unwrap();
            let out = (r.read)(&path);
            if let Err(e) = out {
                panic!("{}: seed {} rejected: {}", r.name, s.display(), e.render());
            }
        }
    }
}
