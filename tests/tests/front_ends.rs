//! The model front ends give the engine the same model: every shipped model in YAML
//! and in the DSL (`.vdl`) compiles to identical equations, DOF order and element table and
//! gives bit-identical channels; `convert` round-trips; syntax errors report `file:line:col`
//! with what was expected; arbitrary and mutated text never panics any front end.

use std::path::{Path, PathBuf};

use engine::convert::{to_dsl, to_yaml};
use engine::diag::SourceFile;
use engine::model::Model;
use engine::simulate::{sample, start_state};
use engine::spec::Spec;
use engine_tests::repo_path;
use solvers::{Method, Settings};

/// Every `models/**/X.yaml` with a `X.vdl` beside it.
fn pairs() -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for yaml in engine_tests::shipped_models() {
        let vdl = yaml.with_extension("vdl");
        if vdl.exists() {
            out.push((yaml, vdl));
        }
    }
    out
}

fn load(path: &Path) -> Spec {
    engine::load::load_model(path).unwrap_or_else(|e| panic!("{}", e.render()))
}

fn compile(spec: &Spec) -> Model {
    engine::compile::compile(spec).unwrap_or_else(|e| panic!("{}", e.render()))
}

/// What `engine check` and `engine equations` print, without the line naming the file.
fn texts(m: &Model) -> (String, String) {
    let check = engine::describe::check_text(m);
    let check = check
        .split_once('\n')
        .map_or("", |(_, rest)| rest)
        .to_string();
    (check, engine::describe::equations_text(m))
}

fn dof_names(m: &Model) -> Vec<String> {
    m.dofs.iter().map(|d| format!("{d:?}")).collect()
}

/// Channels of a short run from the model's start state, as bit patterns.
fn channel_bits(m: &Model, duration: f64) -> (Vec<String>, Vec<Vec<u64>>) {
    let (y0, _) = start_state(m).unwrap_or_else(|e| panic!("{}", e.render()));
    let times: Vec<f64> = (0..=20).map(|k| duration * k as f64 / 20.0).collect();
    let s = sample(m, &y0, &times, Method::Bdf, &Settings::default())
        .unwrap_or_else(|f| panic!("{f:?}"));
    let names = m
        .channels
        .iter()
        .map(engine::model::Channel::header)
        .collect();
    let rows = s
        .rows
        .iter()
        .chain(s.states.iter())
        .map(|r| r.iter().map(|v| v.to_bits()).collect())
        .collect();
    (names, rows)
}

#[test]
fn every_example_has_a_dsl_version() {
    let yamls: Vec<_> = engine_tests::shipped_models()
        .into_iter()
        .filter(|p| p.starts_with(repo_path("models/examples")))
        .collect();
    assert!(!yamls.is_empty());
    for y in &yamls {
        assert!(
            y.with_extension("vdl").exists(),
            "{} has no .vdl version",
            y.display()
        );
    }
    assert!(pairs().len() >= yamls.len());
}

#[test]
fn yaml_and_dsl_compile_to_the_same_model_and_run_bit_identically() {
    for (yaml, vdl) in pairs() {
        let a = compile(&load(&yaml));
        let b = compile(&load(&vdl));
        let what = yaml.display().to_string();
        assert_eq!(a.name, b.name, "{what}");
        assert_eq!(dof_names(&a), dof_names(&b), "{what}: DOF order");
        let (ca, ea) = texts(&a);
        let (cb, eb) = texts(&b);
        assert_eq!(ca, cb, "{what}: engine check");
        assert_eq!(ea, eb, "{what}: engine equations");
        assert_eq!(
            channel_bits(&a, 0.05),
            channel_bits(&b, 0.05),
            "{what}: channels"
        );
    }
}

/// The URDF models (with their side files) against the YAML model of the same basename.
#[test]
fn urdf_import_matches_its_yaml() {
    let urdfs: Vec<PathBuf> = std::fs::read_dir(repo_path("models/examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    assert!(!urdfs.is_empty(), "no URDF model is shipped");
    for urdf in urdfs {
        let what = urdf.display().to_string();
        let a = compile(&load(&urdf.with_extension("yaml")));
        let spec = load(&urdf);
        let b = compile(&spec);
        assert_eq!(dof_names(&a), dof_names(&b), "{what}: DOF order");
        assert_eq!(texts(&a), texts(&b), "{what}: check and equations");
        assert_eq!(
            channel_bits(&a, 0.05),
            channel_bits(&b, 0.05),
            "{what}: channels"
        );
        // and it converts to the DSL and back to the same model
        let dsl = to_dsl(&spec).unwrap_or_else(|e| panic!("{}", e.render()));
        let c = compile(
            &engine::load::dsl::parse(&SourceFile::new(urdf.with_extension("x.vdl"), dsl))
                .unwrap_or_else(|e| panic!("{}", e.render())),
        );
        assert_eq!(texts(&a), texts(&c), "{what}: converted to the DSL");
    }
}

/// yaml → dsl → yaml (and dsl → yaml → dsl) give the same specification, written out, and
/// the same model.
#[test]
fn convert_round_trips() {
    for (yaml, vdl) in pairs() {
        for original in [yaml, vdl] {
            let what = original.display().to_string();
            let s1 = load(&original);
            let dsl_text = to_dsl(&s1).unwrap_or_else(|e| panic!("{what}: {}", e.render()));
            // written beside the original, so that relative data paths still resolve
            let s2 = engine::load::dsl::parse(&SourceFile::new(
                original.with_extension("roundtrip.vdl"),
                dsl_text.clone(),
            ))
            .unwrap_or_else(|e| panic!("{what}: {}\n{dsl_text}", e.render()));
            let yaml_text = to_yaml(&s2);
            let s3 = engine::load::yaml::parse(&SourceFile::new(
                original.with_extension("roundtrip.yaml"),
                yaml_text.clone(),
            ))
            .unwrap_or_else(|e| panic!("{what}: {}\n{yaml_text}", e.render()));
            let body = |t: String| t.split_once('\n').map(|(_, r)| r.to_string()).unwrap();
            assert_eq!(body(to_yaml(&s1)), body(to_yaml(&s3)), "{what}: yaml");
            assert_eq!(
                body(to_dsl(&s1).unwrap()),
                body(to_dsl(&s3).unwrap()),
                "{what}: dsl"
            );
            let (m1, m3) = (compile(&s1), compile(&s3));
            assert_eq!(texts(&m1), texts(&m3), "{what}: model");
        }
    }
}

#[test]
fn dsl_syntax_errors_say_where_and_what_was_expected() {
    let cases = [
        (
            "model m\nbody b {\n  mass\n}\n",
            "m.vdl:4:1",
            "expected a value",
        ),
        (
            "model m\nbody b { mass 1 }\nspring_damper s from b { }\n",
            "m.vdl:3:24",
            "expected 'at' or 'to', found '{'",
        ),
        (
            "model m\nbody b { mass 1 \n",
            "m.vdl:3:1",
            "found end of file",
        ),
        ("model m\nbogie b { }\n", "m.vdl:2:1", "expected"),
        (
            "model m\nparameters { k = 2 * * 3 }\n",
            "m.vdl:2:22",
            "expected a value",
        ),
        (
            "model m\noutput body b displacement\n",
            "m.vdl:3:1",
            "expected a name",
        ),
    ];
    for (text, prefix, words) in cases {
        let e = engine::load::dsl::parse(&SourceFile::new("m.vdl", text.to_string()))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&format!("{prefix}: ")), "{text:?}: {e}");
        assert!(e.contains(words), "{text:?}: {e}");
    }
}

/// A small deterministic generator (xorshift64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Mutate a text: delete, insert, replace or duplicate a few pieces.
fn mutate(rng: &mut Rng, text: &str) -> String {
    const PIECES: &[&str] = &[
        "{",
        "}",
        "[",
        "]",
        "(",
        ")",
        ",",
        ":",
        "=",
        "#",
        "\"",
        "-",
        "*",
        "/",
        "^",
        " ",
        "\n",
        "0",
        "1e9",
        "-1",
        "x",
        "body",
        "from",
        "to",
        "at",
        "for i in 1..3",
        "{i}",
        "track",
        "true",
        "ground",
        "nan",
        "1/0",
        "  - ",
        "..",
    ];
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..=rng.below(4) {
        let at = rng.below(chars.len() + 1);
        match rng.below(4) {
            0 => {
                let end = (at + 1 + rng.below(8)).min(chars.len());
                chars.drain(at.min(end)..end);
            }
            1 | 2 => {
                let piece = PIECES[rng.below(PIECES.len())];
                for (k, c) in piece.chars().enumerate() {
                    chars.insert(at + k, c);
                }
            }
            _ => {
                let end = (at + 1 + rng.below(30)).min(chars.len());
                let dup: Vec<char> = chars[at.min(end)..end].to_vec();
                for (k, c) in dup.into_iter().enumerate() {
                    chars.insert(at + k, c);
                }
            }
        }
    }
    chars.into_iter().collect()
}

/// Feed a text to a front end and, if it loads, to the compiler: an error is fine, a panic
/// is not. Returns whether it loaded.
fn feed(path: &Path, text: &str) -> bool {
    let src = SourceFile::new(path, text.to_string());
    let result = std::panic::catch_unwind(|| {
        let spec = match path.extension().and_then(|e| e.to_str()) {
            Some("vdl") => engine::load::dsl::parse(&src),
            Some("urdf") => engine::load::urdf::parse(&src, None),
            _ => engine::load::yaml::parse(&src),
        };
        match spec {
            Ok(s) => {
                let _ = engine::compile::compile(&s);
                true
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(!msg.is_empty());
                false
            }
        }
    });
    result.unwrap_or_else(|_| panic!("front end panicked on {}:\n{text}", path.display()))
}

#[test]
fn mutated_and_arbitrary_text_never_panics_a_front_end() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut loaded = 0;
    for (yaml, vdl) in pairs() {
        for original in [yaml, vdl] {
            let text = std::fs::read_to_string(&original).unwrap();
            // mutants keep the path so relative data files resolve as in the original
            for _ in 0..40 {
                let m = mutate(&mut rng, &text);
                if feed(&original, &m) {
                    loaded += 1;
                }
            }
        }
    }
    let urdf = repo_path("models/examples/quarter_car.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    for _ in 0..60 {
        let m = mutate(&mut rng, &text);
        if feed(&urdf, &m) {
            loaded += 1;
        }
    }
    // arbitrary bytes from the language's alphabet
    let alphabet: Vec<char> = "{}[]()=,:.#\"\\ \n-+*/^<>abxyz019_é".chars().collect();
    for _ in 0..300 {
        let len = rng.below(120);
        let s: String = (0..len)
            .map(|_| alphabet[rng.below(alphabet.len())])
            .collect();
        for ext in ["m.vdl", "m.yaml", "m.urdf"] {
            feed(Path::new(ext), &s);
        }
    }
    // some mutants still load: the mutator exercises the compiler too, not only the parser
    assert!(loaded > 0);
}
