//! The JSON Schema of the model file (`docs/model.schema.json`, `engine schema`) against the
//! loader: every shipped YAML model is valid by the schema and loads, and a set of
//! structurally wrong variants is refused by both.

use std::path::{Path, PathBuf};

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The shipped YAML model files: `models/**/*.yaml`, less the URDF side files
/// (`*.urdf.yaml`, read by the URDF front end with a format of their own).
fn shipped_models() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                let yaml = p.extension().is_some_and(|e| {
                    e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml")
                });
                let urdf_side_file = p
                    .file_stem()
                    .is_some_and(|s| Path::new(s).extension().is_some_and(|e| e == "urdf"));
                if yaml && !urdf_side_file {
                    out.push(p);
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(&repo().join("models"), &mut out);
    out.sort();
    out
}

/// YAML text as JSON, read by the loader's YAML crate with the loader's options.
fn yaml_to_json(text: &str) -> Value {
    let options = serde_saphyr::Options {
        strict_booleans: true,
        ..serde_saphyr::Options::default()
    };
    serde_saphyr::from_str_with_options(text, options).expect("YAML reads as JSON")
}

struct Validator {
    schemas: boon::Schemas,
    index: boon::SchemaIndex,
}

impl Validator {
    fn new() -> Self {
        let shipped: Value = serde_json::from_str(
            &std::fs::read_to_string(repo().join("docs/model.schema.json")).unwrap(),
        )
        .unwrap();
        let mut schemas = boon::Schemas::new();
        let mut compiler = boon::Compiler::new();
        compiler
            .add_resource("urn:engine:model.schema.json", shipped)
            .unwrap();
        let index = compiler
            .compile("urn:engine:model.schema.json", &mut schemas)
            .unwrap_or_else(|e| panic!("the shipped schema compiles: {e}"));
        Self { schemas, index }
    }

    fn check(&self, instance: &Value) -> Result<(), String> {
        self.schemas
            .validate(instance, self.index)
            .map_err(|e| format!("{e:#}"))
    }
}

#[test]
fn every_shipped_yaml_model_is_valid_by_the_schema() {
    let v = Validator::new();
    let models = shipped_models();
    assert!(models.len() >= 11, "found {} models", models.len());
    for m in &models {
        let text = std::fs::read_to_string(m).unwrap();
        engine::load::yaml::load(m).unwrap_or_else(|e| panic!("{}: {e}", m.display()));
        if let Err(e) = v.check(&yaml_to_json(&text)) {
            panic!(
                "{} is not valid by docs/model.schema.json:\n{e}",
                m.display()
            );
        }
    }
}

/// Each text is refused by the loader (at parse time) and by the schema.
#[test]
fn structurally_wrong_models_are_refused_by_both() {
    let v = Validator::new();
    let body = "bodies:\n  - {name: b, mass: 1, free: [z]}\n";
    let cases: &[(&str, String)] = &[
        ("no name", body.to_string()),
        ("unknown top-level key", "name: m\nbody: []\n".to_string()),
        (
            "unknown body key",
            "name: m\nbodies:\n  - {name: b, masss: 1}\n".to_string(),
        ),
        (
            "boolean mass",
            "name: m\nbodies:\n  - {name: b, mass: true}\n".to_string(),
        ),
        (
            "position of two values",
            "name: m\nbodies:\n  - {name: b, mass: 1, position: [0, 1]}\n".to_string(),
        ),
        (
            "unknown coordinate",
            "name: m\nbodies:\n  - {name: b, mass: 1, free: [w]}\n".to_string(),
        ),
        (
            "inertia tensor without zz",
            "name: m\nbodies:\n  - {name: b, mass: 1, inertia: {xx: 1, yy: 1}}\n".to_string(),
        ),
        (
            "unknown element type",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: spring, from: ground, to: b}}\n"
            ),
        ),
        (
            "scalar stiffness of a spring_damper",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: spring_damper, from: ground, to: b, stiffness: 5}}\n"
            ),
        ),
        (
            "key of another element type",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: spring_damper, from: ground, to: b, force: d}}\n"
            ),
        ),
        (
            "force_law without direction",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: force_law, from: ground, to: b, force: d}}\n"
            ),
        ),
        (
            "bump_stop without table or stiffness",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: bump_stop, from: ground, to: b, direction: z, clearance: 0.01}}\n"
            ),
        ),
        (
            "wheel_rail with from",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: wheel_rail, wheelset: b, from: ground}}\n"
            ),
        ),
        (
            "attachment with an unknown key",
            format!(
                "name: m\n{body}elements:\n  - {{name: e, type: spring_damper, from: ground, to: {{body: b, point: [0, 0, 0]}}}}\n"
            ),
        ),
        (
            "output of a body and an element",
            format!(
                "name: m\n{body}outputs:\n  - {{body: b, element: e, quantity: force, direction: z}}\n"
            ),
        ),
        (
            "output channel of a body",
            format!("name: m\n{body}outputs:\n  - {{body: b, channel: left.N}}\n"),
        ),
        (
            "unknown quantity",
            format!("name: m\n{body}outputs:\n  - {{body: b, quantity: jerk, direction: z}}\n"),
        ),
        (
            "track with a record and a spectrum",
            format!("name: m\n{body}track: {{record: t.csv, spectrum: german-low}}\n"),
        ),
        (
            "seed of a record",
            format!("name: m\n{body}track: {{record: t.csv, seed: 2}}\n"),
        ),
        (
            "unknown start",
            format!("name: m\n{body}simulation: {{start: rest}}\n"),
        ),
        (
            "initial value without a coordinate",
            format!("name: m\n{body}initial: {{b: 0.1}}\n"),
        ),
        (
            "unknown analysis key",
            format!("name: m\n{body}analysis: {{lowpass: 5}}\n"),
        ),
        (
            "unknown Welch window",
            format!("name: m\n{body}analysis: {{psd: {{window: blackman}}}}\n"),
        ),
    ];
    for (what, text) in cases {
        let src = engine::diag::SourceFile::new("case.yaml", text.clone());
        assert!(
            engine::load::yaml::parse(&src).is_err(),
            "{what}: the loader accepts\n{text}"
        );
        assert!(
            v.check(&yaml_to_json(text)).is_err(),
            "{what}: the schema accepts\n{text}"
        );
    }
}
