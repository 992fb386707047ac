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

/// One structural change of a model: where it is (JSON pointer of the node changed: the
/// mapping whose key is deleted or misspelt, or the value replaced), the key it touches and
/// the changed model.
struct Mutant {
    at: String,
    key: String,
    what: &'static str,
    model: Value,
}

/// Every single-step structural change of `v`: each key deleted and misspelt, each scalar
/// replaced by a list, a mapping, a boolean and a number, each list lengthened and
/// shortened. In the analysis section, texts are not replaced by booleans or numbers (see
/// `loader_and_schema_agree_on_every_structural_change`).
fn mutants(root: &Value) -> Vec<Mutant> {
    fn walk(root: &Value, at: &str, key: &str, v: &Value, out: &mut Vec<Mutant>) {
        let mut push = |what, key: &str, f: &dyn Fn(&mut Value)| {
            let mut m = root.clone();
            f(m.pointer_mut(at).expect("the node exists"));
            out.push(Mutant {
                at: at.to_string(),
                key: key.to_string(),
                what,
                model: m,
            });
        };
        match v {
            Value::Object(map) => {
                for k in map.keys() {
                    let k2 = k.clone();
                    push("key deleted", k, &|n| {
                        n.as_object_mut().unwrap().remove(&k2);
                    });
                    let k3 = k.clone();
                    push("key misspelt", k, &|n| {
                        let o = n.as_object_mut().unwrap();
                        let x = o.remove(&k3).unwrap();
                        o.insert(format!("{k3}_x"), x);
                    });
                }
                for (k, x) in map {
                    let p = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                    walk(root, &p, k, x, out);
                }
            }
            Value::Array(items) => {
                if let Some(first) = items.first().cloned() {
                    push("list lengthened", key, &|n| {
                        n.as_array_mut().unwrap().push(first.clone());
                    });
                    push("list shortened", key, &|n| {
                        n.as_array_mut().unwrap().pop();
                    });
                }
                for (i, x) in items.iter().enumerate() {
                    walk(root, &format!("{at}/{i}"), key, x, out);
                }
            }
            scalar => {
                let text_in_analysis = at.starts_with("/analysis") && scalar.is_string();
                push("scalar to list", key, &|n| *n = serde_json::json!([1]));
                push("scalar to mapping", key, &|n| {
                    *n = serde_json::json!({"a": 1});
                });
                if !text_in_analysis {
                    push("scalar to boolean", key, &|n| *n = Value::Bool(true));
                    push("scalar to number", key, &|n| *n = serde_json::json!(1.5));
                }
            }
        }
    }
    let mut out = Vec::new();
    walk(root, "", "", root, &mut out);
    out
}

/// Every single structural change of every shipped model is refused by the schema exactly when
/// the loader refuses it (`engine::load::yaml::parse`, the YAML text being the JSON of the
/// changed model, which is YAML too), with three exceptions, where the schema also makes a
/// check the loader makes only when it compiles the model: the names of a creep law
/// (`creep`) and of a normal contact (`normal`), and the `length` of a synthetic track.
/// The analysis section is read by serde into its settings types, which take a YAML number
/// or boolean for a text, while the schema asks for a string there: that replacement is not
/// made.
#[test]
fn loader_and_schema_agree_on_every_structural_change() {
    let v = Validator::new();
    let mut disagreements = Vec::new();
    let mut count = 0;
    for m in shipped_models() {
        let base = yaml_to_json(&std::fs::read_to_string(&m).unwrap());
        for mutant in mutants(&base) {
            count += 1;
            let text = serde_json::to_string_pretty(&mutant.model).unwrap();
            let src = engine::diag::SourceFile::new(m.clone(), text);
            let loader = engine::load::yaml::parse(&src);
            let schema = v.check(&mutant.model);
            let compile_level = matches!(mutant.key.as_str(), "creep" | "normal")
                || (mutant.at == "/track" && mutant.key == "length");
            match (&loader, &schema) {
                (Ok(_), Ok(())) | (Err(_), Err(_)) => {}
                (Ok(_), Err(_)) if compile_level => {}
                (Ok(_), Err(e)) => disagreements.push(format!(
                    "{}: {} at '{}' ({}): the loader accepts, the schema refuses: {}",
                    m.display(),
                    mutant.what,
                    mutant.at,
                    mutant.key,
                    e.lines().next().unwrap_or("")
                )),
                (Err(e), Ok(())) => disagreements.push(format!(
                    "{}: {} at '{}' ({}): the schema accepts, the loader refuses: {e}",
                    m.display(),
                    mutant.what,
                    mutant.at,
                    mutant.key
                )),
            }
        }
    }
    assert!(count > 5000, "{count} changes");
    assert!(
        disagreements.is_empty(),
        "{} of {count} changes:\n{}",
        disagreements.len(),
        disagreements.join("\n")
    );
}

/// The defaults the schema gives for gravity, speed and the simulation settings are those the
/// compiler applies when the keys are left out.
#[test]
fn schema_defaults_are_the_compilers() {
    let schema = engine::load::yaml::schema();
    let default = |def: &str, key: &str| -> Value {
        let node = if def.is_empty() {
            &schema
        } else {
            &schema["$defs"][def]
        };
        node["properties"][key]["default"].clone()
    };
    let number = |def: &str, key: &str| {
        default(def, key)
            .as_f64()
            .unwrap_or_else(|| panic!("{def}.{key} has a numeric default"))
    };
    let text = "name: m\nbodies:\n  - {name: b, mass: 1, free: [z]}\nelements:\n  - {name: s, type: spring_damper, from: ground, to: b, stiffness: [0, 0, 1000]}\n";
    let spec = engine::load::yaml::parse(&engine::diag::SourceFile::new("m.yaml", text.into()))
        .expect("the model reads");
    let model = engine::compile::compile(&spec).expect("the model compiles");
    assert_eq!(model.gravity, number("", "gravity"));
    assert_eq!(model.speed, number("", "speed"));
    let s = &model.settings;
    assert_eq!(s.duration, number("Simulation", "duration"));
    assert_eq!(s.output_rate, number("Simulation", "output_rate"));
    assert_eq!(s.rtol, number("Simulation", "rtol"));
    assert_eq!(s.atol, number("Simulation", "atol"));
    assert_eq!(
        default("Simulation", "integrator"),
        Value::from(s.method.name())
    );
    let start = match s.start {
        engine::spec::StartKind::Equilibrium => "equilibrium",
        engine::spec::StartKind::Nominal => "nominal",
    };
    assert_eq!(default("Simulation", "start"), Value::from(start));
}
