//! The JSON Schema of the YAML model file (`engine schema`, `docs/model.schema.json`).
//!
//! The schema is derived from the loader's raw structs (`#[derive(JsonSchema)]` beside
//! `Deserialize`, doc comments as descriptions). This module holds the building blocks that do
//! not need the loader's types: schema-only markers for values the loader reads with visitors
//! of its own (expressions, texts, vectors, coordinate names), and three transforms that add
//! what a struct cannot say: which keys each element type takes, and the alternative forms of
//! an output and of a track. The hand-written schemas of the loader's own visitor types are
//! beside those types, in the parent module.

use std::borrow::Cow;

use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde_json::{Map, Value};

/// The coordinate names the loader accepts (`Coord::parse`).
pub(super) const COORDS: [&str; 9] = ["x", "y", "z", "roll", "pitch", "yaw", "phi", "theta", "psi"];

/// A number or an expression (schema only; the loader reads it as `RawExpr`).
pub(super) struct Expression;

impl JsonSchema for Expression {
    fn schema_name() -> Cow<'static, str> {
        "Expression".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A number or an expression of the parameters in scope (operators + - * / ^, comparisons, functions such as sin, sqrt, min, max, clamp, if).",
            "type": ["number", "string"]
        })
    }
}

/// A text: YAML reads `54E1` as a number and `true` as a boolean, the loader takes either
/// as the text written (schema only).
pub(super) struct Text;

impl JsonSchema for Text {
    fn schema_name() -> Cow<'static, str> {
        "Text".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A text (a YAML number or boolean is read as the text written, e.g. 54E1).",
            "type": ["string", "number", "boolean"]
        })
    }
}

/// A list of three expressions `[x, y, z]` (schema only).
pub(super) struct Vec3;

impl JsonSchema for Vec3 {
    fn schema_name() -> Cow<'static, str> {
        "Vector3".into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "Three values [x, y, z], each a number or an expression.",
            "type": "array",
            "items": generator.subschema_for::<Expression>(),
            "minItems": 3,
            "maxItems": 3
        })
    }
}

/// A list of two expressions `[a, b]` (schema only).
pub(super) struct Vec2;

impl JsonSchema for Vec2 {
    fn schema_name() -> Cow<'static, str> {
        "Vector2".into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "Two values [a, b], each a number or an expression.",
            "type": "array",
            "items": generator.subschema_for::<Expression>(),
            "minItems": 2,
            "maxItems": 2
        })
    }
}

/// String markers whose schema is an enumeration of names (schema only).
macro_rules! names {
    ($($ty:ident $name:literal $desc:literal [$($v:literal),* $(,)?];)*) => {$(
        pub(super) struct $ty;
        impl JsonSchema for $ty {
            fn schema_name() -> Cow<'static, str> {
                $name.into()
            }
            fn json_schema(_: &mut SchemaGenerator) -> Schema {
                json_schema!({
                    "description": $desc,
                    "type": "string",
                    "enum": [$($v),*]
                })
            }
        }
    )*};
}

names! {
    CoordName "Coordinate" "A body coordinate: x, y, z, roll, pitch, yaw (phi, theta, psi are accepted for the rotations)."
        ["x", "y", "z", "roll", "pitch", "yaw", "phi", "theta", "psi"];
    RotationAxis "RotationAxis" "A rotation axis: roll, pitch or yaw (or phi, theta, psi)."
        ["roll", "pitch", "yaw", "phi", "theta", "psi"];
    StartKind "StartKind" "The start state of a run."
        ["equilibrium", "nominal"];
    QuantityName "Quantity" "What an output channel measures."
        ["displacement", "position", "velocity", "acceleration", "force", "deflection"];
    CreepLaw "CreepLaw" "A creep-force law (kalker and linear are other names of kalker_linear; none: no creep forces)."
        ["kalker_linear", "kalker", "linear", "johnson_vermeulen", "shen_hedrick_elkins", "fastsim", "polach", "none"];
    NormalContact "NormalContact" "The normal contact of a wheel_rail element."
        ["elastic", "track"];
}

/// The prescribed coordinates of a body: coordinate name → expression of `t`, or `track`.
pub(super) struct Prescribed;

impl JsonSchema for Prescribed {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> Cow<'static, str> {
        "Prescribed".into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "object",
            "propertyNames": {"enum": COORDS},
            "additionalProperties": generator.subschema_for::<Expression>()
        })
    }
}

/// Initial values by `<body>.<coordinate>`.
pub(super) struct Initial;

impl JsonSchema for Initial {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> Cow<'static, str> {
        "Initial".into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "object",
            "propertyNames": {"pattern": format!("^.+\\.({})$", COORDS.join("|"))},
            "additionalProperties": generator.subschema_for::<Expression>()
        })
    }
}

fn props(schema: &Schema) -> Map<String, Value> {
    schema
        .get("properties")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default()
}

fn nullable(schema: Value) -> Value {
    let mut m = Map::new();
    m.insert(
        "anyOf".into(),
        Value::Array(vec![schema, serde_json::json!({"type": "null"})]),
    );
    Value::Object(m)
}

/// The schema of an optional property without its `null` alternative.
fn non_null(mut schema: Value) -> Value {
    let inner = schema
        .get("anyOf")
        .and_then(Value::as_array)
        .and_then(|a| match a.as_slice() {
            [x, n] if n == &serde_json::json!({"type": "null"}) => Some(x.clone()),
            _ => None,
        });
    match inner {
        Some(Value::Object(mut inner)) => {
            if let Some(d) = schema.get("description") {
                inner.insert("description".into(), d.clone());
            }
            Value::Object(inner)
        }
        _ => {
            if let Some(t) = schema.get_mut("type")
                && let Some(types) = t.as_array()
            {
                let kept: Vec<Value> = types.iter().filter(|x| *x != "null").cloned().collect();
                *t = Value::Array(kept);
            }
            schema
        }
    }
}

/// A property schema with a new description and value schema.
fn described(description: &str, value: Value) -> Value {
    let mut v = nullable(value);
    v["description"] = description.into();
    v
}

/// The keys of each element type, from the loader's own table
/// ([`crate::spec::ELEMENT_TYPE_KEYS`]), with the required ones and the value forms that
/// depend on the type.
pub(super) fn element_variants(schema: &mut Schema) {
    let all = props(schema);
    let expr = serde_json::json!({"$ref": "#/$defs/Expression"});
    let vec3 = serde_json::json!({"$ref": "#/$defs/Vector3"});
    let mut variants = Vec::new();
    for (ty, keys) in crate::spec::ELEMENT_TYPE_KEYS {
        let mut p = Map::new();
        p.insert("name".into(), all["name"].clone());
        p.insert(
            "type".into(),
            serde_json::json!({"description": all["type"]["description"], "const": ty}),
        );
        let wheel_rail = *ty == "wheel_rail";
        let ends: &[&str] = if wheel_rail {
            &["wheelset"]
        } else {
            &["from", "to"]
        };
        for k in ends.iter().chain(keys.iter()) {
            let prop = all
                .get(*k)
                .unwrap_or_else(|| panic!("'{k}' of {ty} is not a field of the raw element"));
            p.insert((*k).into(), prop.clone());
        }
        let mut required: Vec<&str> = vec!["name", "type"];
        required.extend(ends);
        let mut extra = Map::new();
        match *ty {
            "spring_damper" => {
                p.insert(
                    "stiffness".into(),
                    described(
                        "Stiffness [kx, ky, kz] along the element axes [N/m] (default zero).",
                        vec3.clone(),
                    ),
                );
                p.insert(
                    "damping".into(),
                    described(
                        "Damping [cx, cy, cz] along the element axes [N s/m] (default zero).",
                        vec3.clone(),
                    ),
                );
            }
            "series_spring_damper" => {
                p.insert(
                    "stiffness".into(),
                    described("Stiffness of the end spring [N/m].", expr.clone()),
                );
                p.insert(
                    "damping".into(),
                    described("Damping of the damper [N s/m].", expr.clone()),
                );
                required.extend(["direction", "stiffness", "damping"]);
            }
            "bump_stop" => {
                p.insert(
                    "stiffness".into(),
                    described(
                        "Stiffness beyond the clearance [N/m] (instead of a table).",
                        expr.clone(),
                    ),
                );
                required.extend(["direction", "clearance"]);
                extra.insert(
                    "anyOf".into(),
                    serde_json::json!([{"required": ["table"]}, {"required": ["stiffness"]}]),
                );
            }
            "torsion" => {
                p.insert(
                    "stiffness".into(),
                    described("Torsional stiffness [N m/rad].", expr.clone()),
                );
                p.insert(
                    "damping".into(),
                    described("Torsional damping [N m s/rad] (default 0).", expr.clone()),
                );
                required.extend(["axis", "stiffness"]);
            }
            "force_law" => required.extend(["direction", "force"]),
            "friction" => {
                p.insert(
                    "friction".into(),
                    described(
                        "Friction coefficient on the normal load (default 0).",
                        expr.clone(),
                    ),
                );
                required.extend(["direction", "stick_stiffness"]);
            }
            "tabulated" => {
                required.push("direction");
                extra.insert(
                    "anyOf".into(),
                    serde_json::json!([
                        {"required": ["force_deflection"]},
                        {"required": ["force_velocity"]}
                    ]),
                );
            }
            "air_spring" => {
                p.insert(
                    "direction".into(),
                    described(
                        "Axis of the air spring: x, y, z or a vector (default z).",
                        all["direction"].clone(),
                    ),
                );
                p.insert(
                    "preload".into(),
                    described(
                        "Force on the `to` body at zero deflection, in the track frame [N] (default zero).",
                        vec3.clone(),
                    ),
                );
                required.push("bag_stiffness");
            }
            _ => {}
        }
        // a required key given as null is missing to the loader
        for k in &required {
            if let Some(prop) = p.get_mut(*k) {
                *prop = non_null(prop.take());
            }
        }
        let mut v = Map::new();
        v.insert("title".into(), (*ty).into());
        v.insert("type".into(), "object".into());
        v.insert("properties".into(), Value::Object(p));
        v.insert("required".into(), serde_json::json!(required));
        v.insert("additionalProperties".into(), false.into());
        v.extend(extra);
        variants.push(Value::Object(v));
    }
    let types: Vec<&str> = crate::spec::ELEMENT_TYPE_KEYS
        .iter()
        .map(|(t, _)| *t)
        .collect();
    let description = schema.get("description").cloned();
    *schema = json_schema!({
        "type": "object",
        "properties": {
            "name": all["name"],
            "type": {"description": all["type"]["description"], "enum": types}
        },
        "required": ["name", "type"],
        "oneOf": variants
    });
    if let Some(d) = description {
        schema.insert("description".into(), d);
    }
}

/// An output names a body with a quantity and a direction, or an element with a quantity and
/// a direction or with a channel.
pub(super) fn output_forms(schema: &mut Schema) {
    schema.insert(
        "oneOf".into(),
        serde_json::json!([
            {
                "title": "body output",
                "required": ["body", "quantity", "direction"],
                "properties": {"element": false, "channel": false}
            },
            {
                "title": "element output",
                "required": ["element", "quantity", "direction"],
                "properties": {"body": false, "at": false, "channel": false}
            },
            {
                "title": "element channel",
                "required": ["element", "channel"],
                "properties": {"body": false, "at": false, "quantity": false, "direction": false}
            }
        ]),
    );
}

/// A track reads a record, or synthesises from a named spectrum or a spectrum table.
pub(super) fn track_sources(schema: &mut Schema) {
    schema.insert(
        "oneOf".into(),
        serde_json::json!([
            {
                "title": "record",
                "required": ["record"],
                "properties": {
                    "spectrum": false, "spectrum_table": false,
                    "seed": false, "length": false, "dx": false
                }
            },
            {
                "title": "named spectrum",
                "required": ["spectrum", "length"],
                "properties": {"record": false, "spectrum_table": false}
            },
            {
                "title": "spectrum table",
                "required": ["spectrum_table", "length"],
                "properties": {"record": false, "spectrum": false}
            }
        ]),
    );
}
