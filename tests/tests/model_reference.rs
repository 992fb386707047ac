//! `docs/model-reference.md` against the loader, so that the reference cannot drift.
//!
//! The keys come from the JSON Schema the loader's own structs generate
//! (`engine::load::yaml::schema()`, the schema `engine schema` prints): the top level
//! (`Model`), every definition with properties (`Body`, `Track`, `AnalysisConfig`, …), the
//! object forms of the hand-written ones (`Inertia`, `Attachment`) and one section per element
//! type (`Element/spring_damper`, … from the loader's table of keys per type; `Element` holds
//! the keys common to all types). In the reference, each section is a table preceded by
//! `<!-- keys: SECTION -->`, whose first column names the keys in backticks. The test fails
//! when
//! - a section of the schema has no table in the reference, or a table names a section the
//!   schema does not have, or a section has two tables;
//! - a table lacks a key the loader accepts in that section, or names a key it does not accept;
//! - a key whose schema carries a default (the analysis settings, whose defaults come from
//!   `AnalysisConfig::default()` and the settings types beside it; gravity, speed and the
//!   simulation settings, checked against the compiler in `model_schema.rs`) has a row that
//!   does not show that default (a number as Rust prints it, plain or with an exponent, a
//!   text in backticks);
//! - a value the schema enumerates (coordinates, quantities, creep laws, normal contacts,
//!   starts, element types, Welch windows and detrending, W_b variants) is not written in
//!   backticks anywhere in the reference;
//! - a YAML example of the reference is not valid by the schema or not read by the loader;
//! - a function of the expression language (`engine::expr::lower::FUNCTIONS`) is not written
//!   as `` `name(`` …, a reserved name (`engine::compile::scope::RESERVED`) or an integrator
//!   (`solvers::Method::NAMES`) is not written in backticks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use serde_json::{Map, Value};

type Sections = BTreeMap<String, Map<String, Value>>;

fn reference() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/model-reference.md"),
    )
    .expect("docs/model-reference.md")
}

/// The properties of a schema node that are keys (not `false`, which forbids a key in one of
/// several forms).
fn keys_of(node: &Value) -> Map<String, Value> {
    node.get("properties")
        .and_then(Value::as_object)
        .map(|p| {
            p.iter()
                .filter(|(_, v)| **v != Value::Bool(false))
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect()
        })
        .unwrap_or_default()
}

fn schema_sections(schema: &Value) -> Sections {
    let mut out = Sections::new();
    out.insert("Model".into(), keys_of(schema));
    for (name, def) in schema["$defs"].as_object().expect("$defs") {
        let mut own = keys_of(def);
        let branches = def
            .get("oneOf")
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default();
        for b in &branches {
            let keys = keys_of(b);
            if keys.is_empty() {
                continue;
            }
            match b.get("title").and_then(Value::as_str) {
                // one section per form (element types): less the keys common to all forms
                Some(title) => {
                    let only: Map<String, Value> = keys
                        .into_iter()
                        .filter(|(k, _)| def["properties"].get(k).is_none())
                        .collect();
                    out.insert(format!("{name}/{title}"), only);
                }
                // the object form of a value that may also be written otherwise
                None => own.extend(keys),
            }
        }
        if !own.is_empty() {
            out.insert(name.clone(), own);
        }
    }
    out
}

/// The reference's tables: section → (key → its row).
fn reference_sections(text: &str) -> Result<BTreeMap<String, BTreeMap<String, String>>, String> {
    let mut out = BTreeMap::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let Some(rest) = line.trim().strip_prefix("<!-- keys:") else {
            continue;
        };
        let section = rest.trim_end_matches("-->").trim().to_string();
        let mut rows = BTreeMap::new();
        // the header and the separator, then the rows up to the first line that is not one
        let mut started = false;
        while let Some(l) = lines.peek() {
            if !l.starts_with('|') {
                if started {
                    break;
                }
                if l.trim().is_empty() {
                    lines.next();
                    continue;
                }
                return Err(format!(
                    "the keys of '{section}' are not followed by a table"
                ));
            }
            started = true;
            let l = lines.next().unwrap();
            let first = l
                .trim_start_matches('|')
                .split('|')
                .next()
                .unwrap_or("")
                .trim();
            if first == "key" || first.starts_with("---") {
                continue;
            }
            let key = first
                .strip_prefix('`')
                .and_then(|k| k.strip_suffix('`'))
                .ok_or_else(|| {
                    format!("section '{section}': the key '{first}' is not in backticks")
                })?;
            if rows.insert(key.to_string(), l.to_string()).is_some() {
                return Err(format!("section '{section}' lists '{key}' twice"));
            }
        }
        if out.insert(section.clone(), rows).is_some() {
            return Err(format!("two tables for section '{section}'"));
        }
    }
    Ok(out)
}

/// A default as the reference may write it: a number in plain or exponent notation
/// (`10`, `1e-6`), a text in backticks.
fn default_texts(v: &Value) -> Vec<String> {
    match v {
        Value::Number(n) => n
            .as_f64()
            .map(|x| vec![format!("{x}"), format!("{x:e}")])
            .unwrap_or_default(),
        Value::String(s) => vec![format!("`{s}`")],
        _ => Vec::new(),
    }
}

fn enumerated_values(v: &Value, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            if let Some(Value::Array(e)) = m.get("enum") {
                out.extend(e.iter().filter_map(Value::as_str).map(str::to_string));
            }
            if let Some(Value::String(c)) = m.get("const") {
                out.insert(c.clone());
            }
            for x in m.values() {
                enumerated_values(x, out);
            }
        }
        Value::Array(a) => {
            for x in a {
                enumerated_values(x, out);
            }
        }
        _ => {}
    }
}

#[test]
fn the_reference_describes_every_key_the_loader_accepts_and_no_other() {
    let schema = engine::load::yaml::schema();
    let expected = schema_sections(&schema);
    let text = reference();
    let found =
        reference_sections(&text).unwrap_or_else(|e| panic!("docs/model-reference.md: {e}"));
    let mut problems = Vec::new();
    for (section, keys) in &expected {
        let Some(rows) = found.get(section) else {
            problems.push(format!(
                "section '{section}' (keys: {}) has no table `<!-- keys: {section} -->`",
                keys.keys().cloned().collect::<Vec<_>>().join(", ")
            ));
            continue;
        };
        for (key, prop) in keys {
            match rows.get(key) {
                None => problems.push(format!("'{section}' does not describe the key '{key}'")),
                Some(row) => {
                    let defaults = prop.get("default").map(default_texts).unwrap_or_default();
                    if !defaults.is_empty() && !defaults.iter().any(|d| row.contains(d)) {
                        problems.push(format!(
                            "'{section}.{key}': the row does not give the default {}: {row}",
                            defaults[0]
                        ));
                    }
                }
            }
        }
        for key in rows.keys() {
            if !keys.contains_key(key) {
                problems.push(format!(
                    "'{section}' describes '{key}', which the loader does not accept there"
                ));
            }
        }
    }
    for section in found.keys() {
        if !expected.contains_key(section) {
            problems.push(format!(
                "the reference has a table for '{section}', which is not a section of the model file"
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "docs/model-reference.md does not match the loader:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn the_reference_names_every_enumerated_value_function_and_integrator() {
    let schema = engine::load::yaml::schema();
    let text = reference();
    let mut values = BTreeSet::new();
    enumerated_values(&schema, &mut values);
    assert!(values.contains("kalker_linear") && values.contains("hann"));
    let mut missing: Vec<String> = values
        .iter()
        .filter(|v| !text.contains(&format!("`{v}`")))
        .map(|v| format!("value `{v}`"))
        .collect();
    for f in engine::expr::lower::FUNCTIONS.split_whitespace() {
        if !text.contains(&format!("`{f}(")) {
            missing.push(format!("function `{f}(…)`"));
        }
    }
    for n in engine::compile::scope::RESERVED {
        if !text.contains(&format!("`{n}`")) {
            missing.push(format!("reserved name `{n}`"));
        }
    }
    for m in solvers::Method::NAMES {
        if !text.contains(&format!("`{m}`")) {
            missing.push(format!("integrator `{m}`"));
        }
    }
    assert!(
        missing.is_empty(),
        "docs/model-reference.md does not name: {}",
        missing.join(", ")
    );
}

/// Every YAML example of the reference is valid by the schema and read by the loader: a whole
/// model, a fragment of one (top-level keys, to which a `name` is added), or a list of
/// elements.
#[test]
fn the_reference_examples_are_valid_by_the_schema() {
    let mut schemas = boon::Schemas::new();
    let mut compiler = boon::Compiler::new();
    compiler
        .add_resource("urn:engine:model.schema.json", engine::load::yaml::schema())
        .unwrap();
    let index = compiler
        .compile("urn:engine:model.schema.json", &mut schemas)
        .unwrap();
    let text = reference();
    let options = serde_saphyr::Options {
        strict_booleans: true,
        ..serde_saphyr::Options::default()
    };
    let mut blocks = 0;
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.trim() != "```yaml" {
            continue;
        }
        let block: Vec<&str> = lines.by_ref().take_while(|l| l.trim() != "```").collect();
        let block = block.join("\n");
        let value: Value = serde_saphyr::from_str_with_options(&block, options.clone())
            .unwrap_or_else(|e| panic!("example does not read as YAML: {e}\n{block}"));
        let model = match value {
            Value::Array(elements) => serde_json::json!({"name": "example", "elements": elements}),
            Value::Object(mut m) => {
                m.entry("name").or_insert_with(|| "example".into());
                Value::Object(m)
            }
            other => panic!("example is neither a model nor a list: {other}\n{block}"),
        };
        if let Err(e) = schemas.validate(&model, index) {
            panic!("example is not valid by the schema: {e:#}\n{block}");
        }
        let src = engine::diag::SourceFile::new("example.yaml", model.to_string());
        if let Err(e) = engine::load::yaml::parse(&src) {
            panic!("the loader refuses the example: {e}\n{block}");
        }
        blocks += 1;
    }
    assert!(blocks >= 10, "{blocks} examples");
}
