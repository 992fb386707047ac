//! `engine schema` prints the JSON Schema that the repository ships as
//! `docs/model.schema.json`.

mod common;
use common::{engine, repo, text};

#[test]
fn shipped_schema_is_what_engine_schema_prints() {
    let out = engine(&["schema"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let printed = text(&out.stdout);
    let shipped = std::fs::read_to_string(repo().join("docs/model.schema.json"))
        .unwrap_or_default()
        .replace("\r\n", "\n");
    assert!(
        printed == shipped,
        "docs/model.schema.json is not what `engine schema` prints (the loader's structs \
         changed?): regenerate it with\n    cargo run --release -p engine-cli -- schema --out docs/model.schema.json"
    );
    let v: serde_json::Value = serde_json::from_str(&printed).expect("the schema is JSON");
    assert_eq!(
        v["$schema"], "https://json-schema.org/draft/2020-12/schema",
        "draft 2020-12"
    );
}

#[test]
fn schema_help_names_the_yaml_language_server() {
    let out = engine(&["schema", "--help"]);
    assert!(out.status.success());
    let help = text(&out.stdout);
    assert!(help.contains("yaml-language-server: $schema="), "{help}");
    assert!(help.contains("docs/model-reference.md"), "{help}");
}
