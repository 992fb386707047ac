//! The YAML front end: a model file in YAML becomes a [`Spec`].
//!
//! The file is deserialised with `serde-saphyr` into raw structs whose fields keep their
//! line and column ([`serde_saphyr::Spanned`]); unknown keys, wrong types, missing fields and
//! duplicate keys are reported by the deserialiser at their position. The raw structs are
//! then converted to the front-end-neutral [`Spec`], where every number is an expression
//! source with its location. Semantic checks (names, values) happen later, in `compile`.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use schemars::JsonSchema;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned as YSpanned;

use crate::diag::{Error, Location, SourceFile, Span};
use crate::spec::{
    AirSpringSpec, AttachSpec, BodySpec, Coord, CoordMotion, CoordSpec, DirectionSpec,
    ElementKindSpec, ElementSpec, ExprSrc, FrameSpec, FrictionSpec, InertiaSpec, InitialSpec,
    InstanceSpec, OutputSpec, OutputTarget, OutputWhat, ParamSpec, Quantity, SimulationSpec,
    Spanned, Spec, StartKind, TabulatedSpec, TemplateSpec, TrackSourceSpec, TrackSpec, Vec3Src,
    WheelRailSpec,
};
use crate::yaml_error::yaml_error;

mod schema;

// ---------------------------------------------------------------- raw schema

/// A number or an expression string. Other YAML values are accepted here and reported by
/// the conversion at their own position (serde would report them at the enclosing mapping).
#[derive(Debug, Clone)]
struct RawExpr(String, Option<&'static str>);

impl RawExpr {
    fn ok(s: String) -> Self {
        RawExpr(s, None)
    }
}

impl<'de> Deserialize<'de> for RawExpr {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawExpr;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an expression")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawExpr, E> {
                Ok(RawExpr::ok(v.to_string()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawExpr, E> {
                Ok(RawExpr::ok(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawExpr, E> {
                // YAML's .nan and .inf: report them as written, not as Rust spells them
                if !v.is_finite() {
                    return Ok(RawExpr(String::new(), Some("a value that is not finite")));
                }
                Ok(RawExpr::ok(format!("{v:?}")))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawExpr, E> {
                // the deserialiser hands YAML's not-a-number and infinities (`nan`, `.inf`)
                // over in their canonical spelling, which the user may not have written
                let canonical = v.trim_start_matches(['+', '-']).to_ascii_lowercase();
                if canonical == ".nan" || canonical == ".inf" {
                    return Ok(RawExpr(String::new(), Some("a value that is not finite")));
                }
                Ok(RawExpr::ok(v.to_string()))
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<RawExpr, E> {
                Ok(RawExpr(String::new(), Some("a boolean")))
            }
            fn visit_unit<E: de::Error>(self) -> Result<RawExpr, E> {
                Ok(RawExpr(String::new(), Some("an empty value")))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<RawExpr, A::Error> {
                while s.next_element::<de::IgnoredAny>()?.is_some() {}
                Ok(RawExpr(String::new(), Some("a list")))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<RawExpr, A::Error> {
                while m.next_entry::<de::IgnoredAny, de::IgnoredAny>()?.is_some() {}
                Ok(RawExpr(String::new(), Some("a mapping")))
            }
        }
        d.deserialize_any(V)
    }
}

type SExpr = YSpanned<RawExpr>;
/// A list of expressions of a fixed length: read as a list of any length, so that a wrong
/// length is reported at the list (serde's fixed-size arrays report it without a position).
type SVec3 = YSpanned<Vec<SExpr>>;

/// An ordered map (YAML mappings keep their order; parameters may depend on earlier ones).
#[derive(Debug)]
struct Ordered<V>(Vec<(YSpanned<String>, V)>);

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Vis<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Vis<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Ordered<V>, A::Error> {
                let mut out = Vec::new();
                while let Some(k) = m.next_key::<YSpanned<String>>()? {
                    out.push((k, m.next_value::<V>()?));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(Vis(std::marker::PhantomData))
    }
}

impl<V> Default for Ordered<V> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

/// A model file: bodies, force elements, templates, outputs, simulation settings, track and analysis.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Model")]
#[serde(deny_unknown_fields)]
struct RawModel {
    /// Name of the model (reports, `engine check`).
    #[schemars(with = "schema::Text")]
    name: YSpanned<String>,
    /// Free text describing the model.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    description: Option<String>,
    /// Named values in file order: each a number or an expression of the parameters above it.
    #[serde(default)]
    #[schemars(with = "Ordered<schema::Expression>")]
    parameters: Ordered<SExpr>,
    /// Gravitational acceleration along −z of the track frame [m/s²] (default 9.80665).
    #[serde(default)]
    #[schemars(extend("default" = 9.80665))]
    #[schemars(with = "Option<schema::Expression>")]
    gravity: Option<SExpr>,
    /// Running speed V along the track [m/s] (default 0); expressions may use it as `speed`.
    #[serde(default)]
    #[schemars(extend("default" = 0))]
    #[schemars(with = "Option<schema::Expression>")]
    speed: Option<SExpr>,
    /// The rigid bodies of the model.
    #[serde(default)]
    #[schemars(with = "Vec<RawBody>")]
    bodies: Vec<YSpanned<RawBody>>,
    /// The force elements between bodies (or between a body and `ground`).
    #[serde(default)]
    #[schemars(with = "Vec<RawElement>")]
    elements: Vec<YSpanned<RawElement>>,
    /// Reusable groups of bodies and elements by name, placed by `instances`.
    #[serde(default)]
    #[schemars(with = "Ordered<RawTemplate>")]
    templates: Ordered<YSpanned<RawTemplate>>,
    /// Placements of templates: bodies are named `<instance>.<body>`.
    #[serde(default)]
    #[schemars(with = "Vec<RawInstance>")]
    instances: Vec<YSpanned<RawInstance>>,
    /// Channels written to the results; without it, every degree of freedom.
    #[serde(default)]
    #[schemars(with = "Vec<RawOutput>")]
    outputs: Vec<YSpanned<RawOutput>>,
    /// Duration, output rate, integrator, tolerances and start.
    #[serde(default)]
    #[schemars(with = "Option<RawSimulation>")]
    simulation: Option<YSpanned<RawSimulation>>,
    /// Offsets of free coordinates at t = 0, by `<body>.<coordinate>` [m or rad].
    #[serde(default)]
    #[schemars(with = "schema::Initial")]
    initial: Ordered<SExpr>,
    /// Velocities of free coordinates at t = 0, by `<body>.<coordinate>` [m/s or rad/s].
    #[serde(default)]
    #[schemars(with = "schema::Initial")]
    initial_velocity: Ordered<SExpr>,
    /// The track the vehicle runs on: a record file or a synthetic spectrum.
    #[serde(default)]
    #[schemars(with = "Option<RawTrack>")]
    track: Option<YSpanned<RawTrack>>,
    /// Post-processing run after the integration: PSDs, comfort, safety, plots, references.
    #[serde(default)]
    #[schemars(with = "Option<crate::analysis::AnalysisConfig>")]
    analysis: Option<YSpanned<crate::analysis::AnalysisConfig>>,
}

/// A rigid body with six coordinates relative to its nominal position in the track frame.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Body")]
#[serde(deny_unknown_fields)]
struct RawBody {
    /// Name of the body, unique in its scope; `ground` is the track frame.
    #[schemars(with = "schema::Text")]
    name: YSpanned<String>,
    /// Mass [kg].
    #[schemars(with = "schema::Expression")]
    mass: SExpr,
    /// Inertia about the centre of gravity in body axes [kg m²]: `[Ixx, Iyy, Izz]` or `{xx, yy, zz, xy, xz, yz}`; needed when a rotation is free or prescribed.
    #[serde(default)]
    #[schemars(with = "Option<RawInertia>")]
    inertia: Option<YSpanned<RawInertia>>,
    /// Nominal position of the centre of gravity in the track frame [m] (default [0, 0, 0]).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    position: Option<SVec3>,
    /// Coordinates that are degrees of freedom (x, y, z, roll, pitch, yaw); the others are fixed or prescribed.
    #[serde(default)]
    #[schemars(with = "Vec<schema::CoordName>")]
    free: Vec<YSpanned<String>>,
    /// Coordinates prescribed by an expression of time `t` [m or rad], or `track` (follow the track).
    #[serde(default)]
    #[schemars(with = "schema::Prescribed")]
    prescribed: Ordered<SExpr>,
    /// Nominal spin about the lateral axis [rad/s]: `rolling` (the default for a wheelset of a `wheel_rail` element: V over the rolling radius of the centred contact) or an expression.
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    spin: Option<SExpr>,
}

#[derive(Debug)]
enum RawInertia {
    Principal(Vec<SExpr>),
    Tensor(Vec<(YSpanned<String>, SExpr)>),
}

impl<'de> Deserialize<'de> for RawInertia {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawInertia;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "principal moments [Ixx, Iyy, Izz] or a tensor {xx, yy, zz, xy, xz, yz}",
                )
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<RawInertia, A::Error> {
                let mut v = Vec::new();
                while let Some(e) = s.next_element::<SExpr>()? {
                    v.push(e);
                }
                Ok(RawInertia::Principal(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<RawInertia, A::Error> {
                let mut v = Vec::new();
                while let Some(k) = m.next_key::<YSpanned<String>>()? {
                    v.push((k, m.next_value::<SExpr>()?));
                }
                Ok(RawInertia::Tensor(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// `body` or `{body: name, at: [x, y, z]}`.
#[derive(Debug)]
struct RawAttach {
    body: Option<YSpanned<String>>,
    body_plain: Option<String>,
    at: Option<SVec3>,
}

impl<'de> Deserialize<'de> for RawAttach {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawAttach;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a body name or {body: name, at: [x, y, z]}")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawAttach, E> {
                Ok(RawAttach {
                    body: None,
                    body_plain: Some(v.to_string()),
                    at: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<RawAttach, A::Error> {
                let mut r = RawAttach {
                    body: None,
                    body_plain: None,
                    at: None,
                };
                while let Some(k) = m.next_key::<String>()? {
                    match k.as_str() {
                        "body" => r.body = Some(m.next_value()?),
                        "at" => r.at = Some(m.next_value()?),
                        other => {
                            return Err(de::Error::unknown_field(other, &["body", "at"]));
                        }
                    }
                }
                if r.body.is_none() {
                    return Err(de::Error::missing_field("body"));
                }
                Ok(r)
            }
        }
        d.deserialize_any(V)
    }
}

/// `y` (an axis) or `[ux, uy, uz]`.
#[derive(Debug)]
enum RawDirection {
    Axis(String),
    Vector(Vec<SExpr>),
}

impl<'de> Deserialize<'de> for RawDirection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawDirection;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an axis (x, y, z) or a vector [ux, uy, uz]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawDirection, E> {
                Ok(RawDirection::Axis(v.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<RawDirection, A::Error> {
                let mut v = Vec::new();
                while let Some(e) = s.next_element::<SExpr>()? {
                    v.push(e);
                }
                Ok(RawDirection::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// A scalar or a three-vector (stiffness, damping).
#[derive(Debug)]
enum RawScalarOrVec {
    Scalar(RawExpr),
    Vector(Vec<SExpr>),
}

impl<'de> Deserialize<'de> for RawScalarOrVec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawScalarOrVec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, an expression or a vector [x, y, z]")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawScalarOrVec, E> {
                Ok(RawScalarOrVec::Scalar(RawExpr::ok(v.to_string())))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawScalarOrVec, E> {
                Ok(RawScalarOrVec::Scalar(RawExpr::ok(v.to_string())))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawScalarOrVec, E> {
                Ok(RawScalarOrVec::Scalar(RawExpr::ok(format!("{v:?}"))))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawScalarOrVec, E> {
                Ok(RawScalarOrVec::Scalar(RawExpr::ok(v.to_string())))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<RawScalarOrVec, A::Error> {
                let mut v = Vec::new();
                while let Some(e) = s.next_element::<SExpr>()? {
                    v.push(e);
                }
                Ok(RawScalarOrVec::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// Rotation of an element frame, applied as R = Rz(yaw) Ry(pitch) Rx(roll).
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Frame")]
#[serde(deny_unknown_fields)]
struct RawFrame {
    /// Rotation about x [rad] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    roll: Option<SExpr>,
    /// Rotation about y [rad] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    pitch: Option<SExpr>,
    /// Rotation about z [rad] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    yaw: Option<SExpr>,
}

/// A force element; `type` decides which keys apply.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Element", transform = schema::element_variants)]
#[serde(deny_unknown_fields)]
struct RawElement {
    /// Name of the element, unique in its scope.
    #[schemars(with = "schema::Text")]
    name: YSpanned<String>,
    /// Element type: spring_damper, series_spring_damper, bump_stop, torsion, force_law, friction, tabulated, air_spring or wheel_rail.
    #[serde(rename = "type")]
    #[schemars(with = "schema::Text")]
    kind: YSpanned<String>,
    /// The `from` attachment: a body name (at its centre of gravity) or `{body, at: [x, y, z]}` in body coordinates [m]; `ground` is the track frame.
    #[serde(default)]
    #[schemars(with = "Option<RawAttach>")]
    from: Option<YSpanned<RawAttach>>,
    /// The `to` attachment: a body name or `{body, at: [x, y, z]}`; the element force on it is −f.
    #[serde(default)]
    #[schemars(with = "Option<RawAttach>")]
    to: Option<YSpanned<RawAttach>>,
    /// Stiffness: [kx, ky, kz] in the element frame [N/m] (spring_damper), or a single value [N/m, N m/rad for torsion].
    #[serde(default)]
    #[schemars(with = "Option<RawScalarOrVec>")]
    stiffness: Option<YSpanned<RawScalarOrVec>>,
    /// Damping: [cx, cy, cz] in the element frame [N s/m] (spring_damper), or a single value [N s/m, N m s/rad for torsion].
    #[serde(default)]
    #[schemars(with = "Option<RawScalarOrVec>")]
    damping: Option<YSpanned<RawScalarOrVec>>,
    /// Rotational stiffness [k_roll, k_pitch, k_yaw] [N m/rad] (default zero).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    rotational_stiffness: Option<SVec3>,
    /// Rotational damping [c_roll, c_pitch, c_yaw] [N m s/rad] (default zero).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    rotational_damping: Option<SVec3>,
    /// Force on the `to` body at zero deflection, in the element frame [N] (default zero).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    preload: Option<SVec3>,
    /// Rotation of the element frame from the track frame (default: aligned).
    #[serde(default)]
    #[schemars(with = "Option<RawFrame>")]
    frame: Option<YSpanned<RawFrame>>,
    /// Line of action: an axis x, y, z of the track frame or a vector [ux, uy, uz].
    #[serde(default)]
    #[schemars(with = "Option<RawDirection>")]
    direction: Option<YSpanned<RawDirection>>,
    /// Free play before the bump stop engages [m].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    clearance: Option<SExpr>,
    /// Force against compression beyond the clearance: rows [compression m, force N], piecewise linear.
    #[serde(default)]
    #[schemars(with = "Option<Vec<[schema::Expression; 2]>>")]
    table: Option<YSpanned<Vec<[SExpr; 2]>>>,
    /// Rotation axis of the torsion element: roll, pitch or yaw.
    #[serde(default)]
    #[schemars(with = "Option<schema::RotationAxis>")]
    axis: Option<YSpanned<String>>,
    /// Tension force [N] as an expression of the deflection `d` [m], its rate `v` [m/s] and time `t` [s].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    force: Option<SExpr>,
    // friction
    /// Constant part of the slip force of a friction element [N] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    slip_force: Option<SExpr>,
    /// Direction of the deflection that sets the normal load of a friction element: x, y, z or a vector (default: its sliding direction).
    #[serde(default)]
    #[schemars(with = "Option<RawDirection>")]
    normal_direction: Option<YSpanned<RawDirection>>,
    /// Normal load per metre of deflection along `normal_direction` [N/m] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    normal_stiffness: Option<SExpr>,
    /// Normal load at zero deflection [N] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    normal_preload: Option<SExpr>,
    /// Pre-sliding (stick) stiffness of a friction element, or the transition stiffness between the loading and unloading curves of a tabulated one [N/m].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    stick_stiffness: Option<SExpr>,
    // tabulated
    /// Force–deflection curve: rows [deflection m, tension force N], piecewise linear; the loading curve when `unloading` is given.
    #[serde(default)]
    #[schemars(with = "Option<Vec<[schema::Expression; 2]>>")]
    force_deflection: Option<YSpanned<Vec<[SExpr; 2]>>>,
    /// Unloading curve (followed while the deflection decreases): rows [deflection m, tension force N], below the loading curve.
    #[serde(default)]
    #[schemars(with = "Option<Vec<[schema::Expression; 2]>>")]
    unloading: Option<YSpanned<Vec<[SExpr; 2]>>>,
    /// Force–velocity curve of the damper: rows [deflection rate m/s, tension force N], piecewise linear.
    #[serde(default)]
    #[schemars(with = "Option<Vec<[schema::Expression; 2]>>")]
    force_velocity: Option<YSpanned<Vec<[SExpr; 2]>>>,
    // air_spring
    /// Area stiffness of an air spring [N/m] (default 0; negative when the effective area shrinks under compression).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    area_stiffness: Option<SExpr>,
    /// Volume stiffness of the air spring's bag [N/m].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    bag_stiffness: Option<SExpr>,
    /// Volume stiffness of the surge reservoir [N/m] (none: no reservoir).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    reservoir_stiffness: Option<SExpr>,
    /// Orifice damping between bag and reservoir [N s/m] (needed with a reservoir).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    orifice_damping: Option<SExpr>,
    /// Shear stiffness of the bellows across its axis [N/m] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    shear_stiffness: Option<SExpr>,
    // wheel_rail
    /// The wheelset body this contact acts on (the element runs from `ground` to it).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    wheelset: Option<YSpanned<String>>,
    /// Wheel profile of both wheels: a built-in name (S1002), `cone(λ)` or a profile file.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    wheel: Option<YSpanned<String>>,
    /// Wheel profile of the left wheel (overrides `wheel`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    wheel_left: Option<YSpanned<String>>,
    /// Wheel profile of the right wheel (overrides `wheel`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    wheel_right: Option<YSpanned<String>>,
    /// Rail profile of both rails: a built-in name (54E1, 60E1) or a profile file.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    rail: Option<YSpanned<String>>,
    /// Rail profile of the left rail (overrides `rail`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    rail_left: Option<YSpanned<String>>,
    /// Rail profile of the right rail (overrides `rail`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    rail_right: Option<YSpanned<String>>,
    /// A precomputed contact table instead of profiles: a CSV written by `engine contact`, or a DYTSI RSGEO table (`.dat`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    contact_table: Option<YSpanned<String>>,
    /// Rail inclination: `1:20`, `1:40`, `none`, or an angle [rad].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    inclination: Option<SExpr>,
    /// Track gauge, measured 14 mm below the running surface [m] (default 1.435).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    gauge: Option<SExpr>,
    /// Flange-back spacing [m] (default 1.360).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    flange_back: Option<SExpr>,
    /// Nominal rolling radius of both wheels [m].
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    radius: Option<SExpr>,
    /// Nominal rolling radius of the left wheel [m] (overrides `radius`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    radius_left: Option<SExpr>,
    /// Nominal rolling radius of the right wheel [m] (overrides `radius`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    radius_right: Option<SExpr>,
    /// Include the wheelset roll in the rigid contact search (default true).
    #[serde(default)]
    #[schemars(with = "Option<bool>")]
    roll: Option<YSpanned<bool>>,
    /// Lateral half-range ±y_max of the contact table [m] (default 0.015).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    y_max: Option<SExpr>,
    /// Lateral step of the contact table [m] (default 1e-4).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    y_step: Option<SExpr>,
    /// Creep-force law (default kalker_linear).
    #[serde(default)]
    #[schemars(with = "Option<schema::CreepLaw>")]
    creep: Option<YSpanned<String>>,
    /// Friction coefficient μ: of the wheel–rail contact (needed by the saturated laws; default 0.4 for the Nadal limit otherwise), or of a friction element on its normal load (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    friction: Option<SExpr>,
    /// Normal contact: `elastic` (Hertz from the penetration; z and roll of the wheelset free, the default) or `track` (z prescribed by the track).
    #[serde(default)]
    #[schemars(with = "Option<schema::NormalContact>")]
    normal: Option<YSpanned<String>>,
    /// Young's modulus [Pa] (default steel: 2.1e11 with Poisson 0.3).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    young: Option<SExpr>,
    /// Poisson's ratio (default 0.3).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    poisson: Option<SExpr>,
    /// Shear modulus [Pa] (with `poisson`, instead of `young`).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    shear: Option<SExpr>,
    /// Stop the run when Y/Q exceeds this limit: `nadal` (the default, from the flange angle and μ), a number, or `none`.
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    derailment: Option<SExpr>,
    /// Stop the run when a wheel lifts off (default true).
    #[serde(default)]
    #[schemars(with = "Option<bool>")]
    stop_on_lift_off: Option<YSpanned<bool>>,
    /// Damping of the elastic normal contact along the contact normal [N s/m] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    normal_damping: Option<SExpr>,
    /// Factor on the creepages passed to the creep law (default 1).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    creep_scale: Option<SExpr>,
}

/// The track: irregularities from a record file or synthesised from a spectrum, on tangent track.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Track", transform = schema::track_sources)]
#[serde(deny_unknown_fields)]
struct RawTrack {
    /// An EN 13848-1 track record (CSV), relative to the model file.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    record: Option<YSpanned<String>>,
    /// A named spectrum to synthesise: german-low, german-high, fra-1 … fra-6, tbt3352.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    spectrum: Option<YSpanned<String>>,
    /// A spectrum table file to synthesise from, relative to the model file.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    spectrum_table: Option<YSpanned<String>>,
    /// Seed of the synthetic realisation, a non-negative integer (default 1).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    seed: Option<SExpr>,
    /// Length of the synthetic track [m] (required with a spectrum).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    length: Option<SExpr>,
    /// Sample spacing of the synthetic track [m] (default 0.25).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    dx: Option<SExpr>,
    /// Wavelength band [shortest, longest] kept in the synthesis [m] (default: the whole spectrum).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec2>")]
    band: Option<SVec2>,
    /// Distance along the track of the model origin at t = 0 [m] (default 0).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    start: Option<SExpr>,
    /// Length over which the irregularity fades in and out at the ends of the track data [m] (default 20).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    taper: Option<SExpr>,
    /// Length ahead of the leading wheelset over which the irregularities fade in [m] (default 50; 0: start on the irregular track).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    run_in: Option<SExpr>,
    /// Half the contact-point base that turns cross level into a roll angle [m] (default 0.75).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    half_base: Option<SExpr>,
}

type SVec2 = YSpanned<Vec<SExpr>>;

/// A reusable group of bodies, elements and nested instances with its own parameters.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Template")]
#[serde(deny_unknown_fields)]
struct RawTemplate {
    /// Parameters of the template with their default values; an instance may override them.
    #[serde(default)]
    #[schemars(with = "Ordered<schema::Expression>")]
    parameters: Ordered<SExpr>,
    /// Bodies of the template, named `<instance>.<body>` once placed.
    #[serde(default)]
    #[schemars(with = "Vec<RawBody>")]
    bodies: Vec<YSpanned<RawBody>>,
    /// Elements of the template; attachments name bodies of the template, or outer bodies.
    #[serde(default)]
    #[schemars(with = "Vec<RawElement>")]
    elements: Vec<YSpanned<RawElement>>,
    /// Templates placed inside this one.
    #[serde(default)]
    #[schemars(with = "Vec<RawInstance>")]
    instances: Vec<YSpanned<RawInstance>>,
}

/// A placement of a template.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Instance")]
#[serde(deny_unknown_fields)]
struct RawInstance {
    /// Name of the instance: the prefix of its bodies and elements.
    #[schemars(with = "schema::Text")]
    name: YSpanned<String>,
    /// The template placed.
    #[schemars(with = "schema::Text")]
    template: YSpanned<String>,
    /// Offset added to the positions of the template's bodies [m] (default [0, 0, 0]).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    offset: Option<SVec3>,
    /// Overrides of the template's parameters.
    #[serde(default)]
    #[schemars(with = "Ordered<schema::Expression>")]
    parameters: Ordered<SExpr>,
}

/// One output channel: a component of a body point's motion, or of an element's force or deflection, or a named element channel.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Output", transform = schema::output_forms)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    /// Channel name (default: built from the body or element, quantity and direction).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    name: Option<YSpanned<String>>,
    /// Body whose motion is written.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    body: Option<YSpanned<String>>,
    /// Point of the body in body coordinates [m] (default: the centre of gravity).
    #[serde(default)]
    #[schemars(with = "Option<schema::Vec3>")]
    at: Option<SVec3>,
    /// Element whose force, deflection or channel is written.
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    element: Option<YSpanned<String>>,
    /// What is measured: displacement (or position), velocity, acceleration (bodies); force, deflection (elements).
    #[serde(default)]
    #[schemars(with = "Option<schema::QuantityName>")]
    quantity: Option<YSpanned<String>>,
    /// Component: x, y, z, roll, pitch or yaw.
    #[serde(default)]
    #[schemars(with = "Option<schema::CoordName>")]
    direction: Option<YSpanned<String>>,
    /// A named channel of an element (e.g. `left.N`, `left.YQ`, `sum_Y` of a wheel_rail element).
    #[serde(default)]
    #[schemars(with = "Option<schema::Text>")]
    channel: Option<YSpanned<String>>,
}

/// Settings of the time integration.
#[derive(Debug, Deserialize, JsonSchema)]
#[schemars(rename = "Simulation")]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    /// Simulated time [s] (default 10).
    #[serde(default)]
    #[schemars(extend("default" = 10))]
    #[schemars(with = "Option<schema::Expression>")]
    duration: Option<SExpr>,
    /// Rows written per second [Hz] (default 100).
    #[serde(default)]
    #[schemars(extend("default" = 100))]
    #[schemars(with = "Option<schema::Expression>")]
    output_rate: Option<SExpr>,
    /// Integration method (default bdf).
    #[serde(default)]
    #[schemars(extend("default" = "bdf"))]
    #[schemars(with = "Option<schema::Text>")]
    integrator: Option<YSpanned<String>>,
    /// Relative tolerance (default 1e-6).
    #[serde(default)]
    #[schemars(extend("default" = 1e-6))]
    #[schemars(with = "Option<schema::Expression>")]
    rtol: Option<SExpr>,
    /// Absolute tolerance (default 1e-9).
    #[serde(default)]
    #[schemars(extend("default" = 1e-9))]
    #[schemars(with = "Option<schema::Expression>")]
    atol: Option<SExpr>,
    /// Largest step [s] (default: no limit).
    #[serde(default)]
    #[schemars(with = "Option<schema::Expression>")]
    max_step: Option<SExpr>,
    /// Start state: `equilibrium` (static equilibrium at t = 0, the default) or `nominal`.
    #[serde(default)]
    #[schemars(extend("default" = "equilibrium"))]
    #[schemars(with = "Option<schema::StartKind>")]
    start: Option<YSpanned<String>>,
}

// ---------------------------------------------------------------- JSON Schema

/// The JSON Schema (draft 2020-12) of a YAML model file.
pub fn schema() -> serde_json::Value {
    let generator = schemars::generate::SchemaSettings::draft2020_12().into_generator();
    let mut root = generator.into_root_schema_for::<RawModel>();
    root.insert("title".into(), "Railway vehicle model (YAML)".into());
    root.to_value()
}

/// The schema as `engine schema` prints it and `docs/model.schema.json` holds it: pretty JSON
/// with a final newline.
pub fn schema_text() -> String {
    let mut text = serde_json::to_string_pretty(&schema()).expect("a schema serialises");
    text.push('\n');
    text
}

impl<V: JsonSchema> JsonSchema for Ordered<V> {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        format!("Map_of_{}", V::schema_name()).into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "object",
            "additionalProperties": generator.subschema_for::<V>()
        })
    }
}

impl JsonSchema for RawInertia {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Inertia".into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let e = generator.subschema_for::<schema::Expression>();
        schemars::json_schema!({
            "description": "Principal moments [Ixx, Iyy, Izz] or a tensor {xx, yy, zz, xy, xz, yz} (products of inertia default to 0) [kg m²].",
            "oneOf": [
                {"type": "array", "items": e, "minItems": 3, "maxItems": 3},
                {
                    "type": "object",
                    "properties": {"xx": e, "yy": e, "zz": e, "xy": e, "xz": e, "yz": e},
                    "required": ["xx", "yy", "zz"],
                    "additionalProperties": false
                }
            ]
        })
    }
}

impl JsonSchema for RawAttach {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Attachment".into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let at = generator.subschema_for::<schema::Vec3>();
        let text = generator.subschema_for::<schema::Text>();
        schemars::json_schema!({
            "description": "A body name (the element acts at its centre of gravity) or {body, at: [x, y, z]} with the point in body coordinates [m]; `ground` is the track frame.",
            "oneOf": [
                {"type": "string"},
                {
                    "type": "object",
                    "properties": {"body": text, "at": at},
                    "required": ["body"],
                    "additionalProperties": false
                }
            ]
        })
    }
}

impl JsonSchema for RawDirection {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Direction".into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let v = generator.subschema_for::<schema::Vec3>();
        schemars::json_schema!({
            "description": "An axis of the track frame (x, y, z) or a vector [ux, uy, uz].",
            "oneOf": [{"type": "string", "enum": ["x", "y", "z"]}, v]
        })
    }
}

impl JsonSchema for RawScalarOrVec {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "ScalarOrVector3".into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let e = generator.subschema_for::<schema::Expression>();
        let v = generator.subschema_for::<schema::Vec3>();
        schemars::json_schema!({
            "description": "A single value or three values [x, y, z] (which one depends on the element type).",
            "anyOf": [e, v]
        })
    }
}

// ---------------------------------------------------------------- conversion

/// Converts serde-saphyr's locations to byte spans of the source.
struct Ctx {
    src: Arc<SourceFile>,
    /// The first error found by a conversion that cannot return one.
    first_error: std::cell::RefCell<Option<Error>>,
}

impl Ctx {
    fn new(src: Arc<SourceFile>) -> Self {
        Self {
            src,
            first_error: std::cell::RefCell::new(None),
        }
    }

    /// The byte offset of a span offset of serde-saphyr. Its documentation calls them
    /// character offsets, but 0.0.16 reports bytes: after a line holding `§` (two bytes) every
    /// column came out one too far when they were read as characters. Kept on a character
    /// boundary in case a version counts characters after all.
    fn byte(&self, offset: usize) -> usize {
        let text = &self.src.text;
        let mut b = offset.min(text.len());
        while !text.is_char_boundary(b) {
            b += 1;
        }
        b
    }

    fn loc(&self, l: &serde_saphyr::Location) -> Location {
        let sp = l.span();
        if l.line() == 0 {
            return Location::file(&self.src.path);
        }
        let (start, len) = if sp.is_empty() && sp.offset() == 0 {
            // no span recorded: fall back to line/column
            let start = self.src.offset_of(l.line() as usize, l.column() as usize);
            (start, 1)
        } else {
            let s = self.byte(sp.offset());
            let e = self.byte(sp.offset() + sp.len());
            (s, e.saturating_sub(s).max(1))
        };
        Location::span(&self.src, Span::new(start, start + len))
    }

    fn spanned<T: Clone>(&self, s: &YSpanned<T>) -> Spanned<T> {
        Spanned::new(s.value.clone(), self.loc(&s.referenced))
    }

    fn expr(&self, s: &SExpr) -> ExprSrc {
        let mut loc = self.loc(&s.referenced);
        // an empty value has no text to point at: the key it belongs to is what to fix
        if s.value.1 == Some("an empty value")
            && let Location::Span { span, .. } = &loc
            && let Some(key) = self.key_before(span.start)
        {
            loc = Location::span(&self.src, key);
        }
        if let Some(found) = s.value.1 {
            let mut first = self.first_error.borrow_mut();
            if first.is_none() {
                *first = Some(Error::input(
                    loc.clone(),
                    format!("wrong type: expected a number or an expression, found {found}"),
                ));
            }
        }
        // point into the quotes of a quoted expression, so sub-spans map into the text
        if let Location::Span { source, span } = &loc {
            let first = source.text.as_bytes().get(span.start).copied();
            if matches!(first, Some(b'"' | b'\'')) && s.value.0.is_empty() {
                // an empty quoted expression: the quotes themselves
                loc = Location::span(source, Span::new(span.start, span.start + 2));
            } else if matches!(first, Some(b'"' | b'\'')) {
                let len = s.value.0.len();
                loc = Location::span(source, Span::new(span.start + 1, span.start + 1 + len));
            } else if let Some(text) = source.text.get(span.start..)
                && text.starts_with(s.value.0.as_str())
            {
                loc = Location::span(
                    source,
                    Span::new(span.start, span.start + s.value.0.len().max(1)),
                );
            }
        }
        ExprSrc {
            text: s.value.0.clone(),
            loc,
        }
    }

    /// The span of the mapping key written just before the value at byte `value` (`key:`
    /// then spaces, or the `:` itself when the value is empty), if there is one.
    fn key_before(&self, value: usize) -> Option<Span> {
        let text = &self.src.text;
        let mut end = value.min(text.len());
        if text.as_bytes().get(end) == Some(&b':') {
            end += 1;
        }
        let before = text[..end].trim_end();
        let before = before.strip_suffix(':')?.trim_end_matches([' ', '\t']);
        let start = before
            .char_indices()
            .rev()
            .take_while(|(_, c)| !c.is_whitespace() && !matches!(c, '{' | ',' | '['))
            .last()
            .map(|(i, _)| i)?;
        let start = if before[start..].starts_with("- ") {
            start + 2
        } else {
            start
        };
        (start < before.len()).then(|| Span::new(start, before.len()))
    }

    /// A top-level section's location widened from its first token to the whole section: up to
    /// the next top-level key (a line that starts with neither a space nor a comment).
    fn top_level_section(&self, loc: Location) -> Location {
        let Location::Span { span, .. } = &loc else {
            return loc;
        };
        let text = &self.src.text;
        let start = span.start.min(text.len());
        let line_end = text[start..]
            .find('\n')
            .map_or(text.len(), |i| start + i + 1);
        let mut end = text.len();
        let mut at = line_end;
        for line in text[line_end..].split_inclusive('\n') {
            if !line.starts_with([' ', '\t', '#', '\r', '\n']) {
                end = at;
                break;
            }
            at += line.len();
        }
        Location::span(&self.src, Span::new(start, end.max(span.end)))
    }

    fn vec3(&self, v: &SVec3) -> Vec3Src {
        let [a, b, c] = self.fixed::<3>(v, "[x, y, z]");
        Spanned::new([a, b, c], self.loc(&v.referenced))
    }

    /// The `N` expressions of a list, or (recorded as the file's first error) a message at
    /// the list naming the expected form and the count found.
    fn fixed<const N: usize>(&self, v: &YSpanned<Vec<SExpr>>, form: &str) -> [ExprSrc; N] {
        let loc = self.loc(&v.referenced);
        if v.value.len() != N {
            let mut first = self.first_error.borrow_mut();
            if first.is_none() {
                *first = Some(Error::input(
                    loc.clone(),
                    format!(
                        "expected a list of {N} values {form}, found {} value{}",
                        v.value.len(),
                        if v.value.len() == 1 { "" } else { "s" }
                    ),
                ));
            }
        }
        std::array::from_fn(|k| {
            v.value.get(k).map_or_else(
                || ExprSrc {
                    text: "0".to_string(),
                    loc: loc.clone(),
                },
                |e| self.expr(e),
            )
        })
    }

    fn vec3_from(&self, items: &[SExpr], loc: Location, what: &str) -> Result<Vec3Src, Error> {
        if items.len() != 3 {
            return Err(Error::input(
                loc,
                format!("{what} needs 3 components [x, y, z], found {}", items.len()),
            ));
        }
        Ok(Spanned::new(
            [
                self.expr(&items[0]),
                self.expr(&items[1]),
                self.expr(&items[2]),
            ],
            loc,
        ))
    }

    fn params(&self, m: &Ordered<SExpr>) -> Vec<ParamSpec> {
        m.0.iter()
            .map(|(k, v)| ParamSpec {
                name: self.spanned(k),
                value: self.expr(v),
            })
            .collect()
    }

    fn coord(&self, s: &YSpanned<String>) -> Result<Spanned<Coord>, Error> {
        let loc = self.loc(&s.referenced);
        match Coord::parse(&s.value) {
            Some(c) => Ok(Spanned::new(c, loc)),
            None => Err(Error::input(
                loc,
                format!(
                    "unknown coordinate '{}' (expected x, y, z, roll, pitch or yaw)",
                    s.value
                ),
            )),
        }
    }

    fn body(&self, b: &YSpanned<RawBody>) -> Result<BodySpec, Error> {
        let raw = &b.value;
        let mut coordinates = Vec::new();
        for f in &raw.free {
            coordinates.push(CoordSpec {
                coord: self.coord(f)?,
                motion: CoordMotion::Free,
            });
        }
        for (k, v) in &raw.prescribed.0 {
            let e = self.expr(v);
            let motion = if e.text.trim() == "track" {
                CoordMotion::Track(e.loc)
            } else {
                CoordMotion::Prescribed(e)
            };
            coordinates.push(CoordSpec {
                coord: self.coord(k)?,
                motion,
            });
        }
        let inertia = match &raw.inertia {
            None => None,
            Some(i) => Some(self.inertia(i)?),
        };
        Ok(BodySpec {
            name: self.spanned(&raw.name),
            mass: self.expr(&raw.mass),
            inertia,
            position: raw.position.as_ref().map(|p| self.vec3(p)),
            coordinates,
            spin: raw.spin.as_ref().map(|s| self.expr(s)),
            loc: self.loc(&b.referenced),
        })
    }

    fn inertia(&self, i: &YSpanned<RawInertia>) -> Result<Spanned<InertiaSpec>, Error> {
        let loc = self.loc(&i.referenced);
        match &i.value {
            RawInertia::Principal(v) => {
                if v.len() != 3 {
                    return Err(Error::input(
                        loc,
                        format!(
                            "inertia needs 3 principal moments [Ixx, Iyy, Izz], found {}",
                            v.len()
                        ),
                    ));
                }
                Ok(Spanned::new(
                    InertiaSpec::Principal([self.expr(&v[0]), self.expr(&v[1]), self.expr(&v[2])]),
                    loc,
                ))
            }
            RawInertia::Tensor(entries) => {
                const KEYS: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];
                let mut vals: [Option<ExprSrc>; 6] = Default::default();
                for (k, v) in entries {
                    let Some(j) = KEYS.iter().position(|n| *n == k.value) else {
                        return Err(Error::input(
                            self.loc(&k.referenced),
                            format!(
                                "unknown inertia component '{}' (expected xx, yy, zz, xy, xz, yz)",
                                k.value
                            ),
                        ));
                    };
                    vals[j] = Some(self.expr(v));
                }
                for j in 0..3 {
                    if vals[j].is_none() {
                        return Err(Error::input(
                            loc,
                            format!("inertia tensor is missing '{}'", KEYS[j]),
                        ));
                    }
                }
                let vals = vals.map(|v| v.unwrap_or_else(|| ExprSrc::synthetic("0")));
                Ok(Spanned::new(InertiaSpec::Tensor(vals), loc))
            }
        }
    }

    fn attach(&self, a: &YSpanned<RawAttach>) -> AttachSpec {
        let loc = self.loc(&a.referenced);
        let body = match (&a.value.body, &a.value.body_plain) {
            (Some(b), _) => self.spanned(b),
            (None, Some(p)) => Spanned::new(p.clone(), loc.clone()),
            (None, None) => Spanned::new(String::new(), loc.clone()),
        };
        AttachSpec {
            body,
            at: a.value.at.as_ref().map(|v| self.vec3(v)),
            loc,
        }
    }

    fn direction(&self, d: &YSpanned<RawDirection>) -> Result<DirectionSpec, Error> {
        let loc = self.loc(&d.referenced);
        match &d.value {
            RawDirection::Axis(a) => match Coord::parse(a) {
                Some(c) if !c.is_rotation() => Ok(DirectionSpec::Axis(Spanned::new(c, loc))),
                _ => Err(Error::input(
                    loc,
                    format!("unknown direction '{a}' (expected x, y, z or a vector [ux, uy, uz])"),
                )),
            },
            RawDirection::Vector(v) => Ok(DirectionSpec::Vector(self.vec3_from(
                v,
                loc,
                "direction",
            )?)),
        }
    }

    fn element(&self, e: &YSpanned<RawElement>) -> Result<ElementSpec, Error> {
        let raw = &e.value;
        let loc = self.loc(&e.referenced);
        let kind_loc = self.loc(&raw.kind.referenced);
        let ty = raw.kind.value.as_str();
        // fields each type accepts, to reject the others with a clear message
        let Some(keys) = crate::spec::element_type_keys(ty) else {
            let types: Vec<&str> = crate::spec::ELEMENT_TYPE_KEYS
                .iter()
                .map(|(t, _)| *t)
                .collect();
            let hint = crate::diag::closest(ty, &types)
                .map(|t| format!("; did you mean '{t}'?"))
                .unwrap_or_default();
            return Err(Error::input(
                kind_loc,
                format!(
                    "unknown element type '{ty}' (expected {}){hint}",
                    types.join(", ")
                ),
            ));
        };
        let wheel_rail = ty == "wheel_rail";
        let mut allowed: Vec<&str> = keys.to_vec();
        if wheel_rail {
            allowed.insert(0, "wheelset");
        }
        let present: &[(&str, Option<&serde_saphyr::Location>)] = &[
            ("from", raw.from.as_ref().map(|s| &s.referenced)),
            ("to", raw.to.as_ref().map(|s| &s.referenced)),
            ("wheelset", raw.wheelset.as_ref().map(|s| &s.referenced)),
            ("wheel", raw.wheel.as_ref().map(|s| &s.referenced)),
            ("wheel_left", raw.wheel_left.as_ref().map(|s| &s.referenced)),
            (
                "wheel_right",
                raw.wheel_right.as_ref().map(|s| &s.referenced),
            ),
            ("rail", raw.rail.as_ref().map(|s| &s.referenced)),
            ("rail_left", raw.rail_left.as_ref().map(|s| &s.referenced)),
            ("rail_right", raw.rail_right.as_ref().map(|s| &s.referenced)),
            (
                "contact_table",
                raw.contact_table.as_ref().map(|s| &s.referenced),
            ),
            (
                "inclination",
                raw.inclination.as_ref().map(|s| &s.referenced),
            ),
            ("gauge", raw.gauge.as_ref().map(|s| &s.referenced)),
            (
                "flange_back",
                raw.flange_back.as_ref().map(|s| &s.referenced),
            ),
            ("radius", raw.radius.as_ref().map(|s| &s.referenced)),
            (
                "radius_left",
                raw.radius_left.as_ref().map(|s| &s.referenced),
            ),
            (
                "radius_right",
                raw.radius_right.as_ref().map(|s| &s.referenced),
            ),
            ("roll", raw.roll.as_ref().map(|s| &s.referenced)),
            ("y_max", raw.y_max.as_ref().map(|s| &s.referenced)),
            ("y_step", raw.y_step.as_ref().map(|s| &s.referenced)),
            ("creep", raw.creep.as_ref().map(|s| &s.referenced)),
            ("friction", raw.friction.as_ref().map(|s| &s.referenced)),
            ("normal", raw.normal.as_ref().map(|s| &s.referenced)),
            (
                "normal_damping",
                raw.normal_damping.as_ref().map(|s| &s.referenced),
            ),
            (
                "creep_scale",
                raw.creep_scale.as_ref().map(|s| &s.referenced),
            ),
            ("young", raw.young.as_ref().map(|s| &s.referenced)),
            ("poisson", raw.poisson.as_ref().map(|s| &s.referenced)),
            ("shear", raw.shear.as_ref().map(|s| &s.referenced)),
            ("derailment", raw.derailment.as_ref().map(|s| &s.referenced)),
            (
                "stop_on_lift_off",
                raw.stop_on_lift_off.as_ref().map(|s| &s.referenced),
            ),
            ("stiffness", raw.stiffness.as_ref().map(|s| &s.referenced)),
            ("damping", raw.damping.as_ref().map(|s| &s.referenced)),
            (
                "rotational_stiffness",
                raw.rotational_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "rotational_damping",
                raw.rotational_damping.as_ref().map(|s| &s.referenced),
            ),
            ("preload", raw.preload.as_ref().map(|s| &s.referenced)),
            ("frame", raw.frame.as_ref().map(|s| &s.referenced)),
            ("direction", raw.direction.as_ref().map(|s| &s.referenced)),
            ("clearance", raw.clearance.as_ref().map(|s| &s.referenced)),
            ("table", raw.table.as_ref().map(|s| &s.referenced)),
            ("axis", raw.axis.as_ref().map(|s| &s.referenced)),
            ("force", raw.force.as_ref().map(|s| &s.referenced)),
            ("slip_force", raw.slip_force.as_ref().map(|s| &s.referenced)),
            (
                "normal_direction",
                raw.normal_direction.as_ref().map(|s| &s.referenced),
            ),
            (
                "normal_stiffness",
                raw.normal_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "normal_preload",
                raw.normal_preload.as_ref().map(|s| &s.referenced),
            ),
            (
                "stick_stiffness",
                raw.stick_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "force_deflection",
                raw.force_deflection.as_ref().map(|s| &s.referenced),
            ),
            ("unloading", raw.unloading.as_ref().map(|s| &s.referenced)),
            (
                "force_velocity",
                raw.force_velocity.as_ref().map(|s| &s.referenced),
            ),
            (
                "area_stiffness",
                raw.area_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "bag_stiffness",
                raw.bag_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "reservoir_stiffness",
                raw.reservoir_stiffness.as_ref().map(|s| &s.referenced),
            ),
            (
                "orifice_damping",
                raw.orifice_damping.as_ref().map(|s| &s.referenced),
            ),
            (
                "shear_stiffness",
                raw.shear_stiffness.as_ref().map(|s| &s.referenced),
            ),
        ];
        for &(field, l) in present {
            if let Some(l) = l
                && !allowed.contains(&field)
                && !(!wheel_rail && (field == "from" || field == "to"))
            {
                // the key is what to remove or rename, not its value
                let at = match self.loc(l) {
                    Location::Span { span, .. } => self
                        .key_before(span.start)
                        .map_or_else(|| self.loc(l), |k| Location::span(&self.src, k)),
                    other => other,
                };
                return Err(Error::input(
                    at,
                    format!(
                        "'{field}' is not a field of a {ty} element (its fields: {})",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        let missing = |field: &str| {
            Error::input(
                loc.clone(),
                format!("{ty} element '{}' needs '{field}'", raw.name.value),
            )
        };
        let vec3_opt =
            |v: &Option<YSpanned<RawScalarOrVec>>, what: &str| -> Result<Option<Vec3Src>, Error> {
                match v {
                    None => Ok(None),
                    Some(s) => match &s.value {
                        RawScalarOrVec::Vector(items) => Ok(Some(self.vec3_from(
                            items,
                            self.loc(&s.referenced),
                            what,
                        )?)),
                        RawScalarOrVec::Scalar(_) => Err(Error::input(
                            self.loc(&s.referenced),
                            format!("{what} of a {ty} element is a vector [x, y, z]"),
                        )),
                    },
                }
            };
        let scalar =
            |v: &Option<YSpanned<RawScalarOrVec>>, what: &str| -> Result<Option<ExprSrc>, Error> {
                match v {
                    None => Ok(None),
                    Some(s) => match &s.value {
                        RawScalarOrVec::Scalar(x) => Ok(Some(self.expr(&YSpanned::new(
                            x.clone(),
                            s.referenced,
                            s.defined,
                        )))),
                        RawScalarOrVec::Vector(_) => Err(Error::input(
                            self.loc(&s.referenced),
                            format!("{what} of a {ty} element is a single value"),
                        )),
                    },
                }
            };
        let ex = |x: &Option<SExpr>| x.as_ref().map(|v| self.expr(v));
        let tab = |t: &Option<YSpanned<Vec<[SExpr; 2]>>>| {
            t.as_ref().map(|t| {
                Spanned::new(
                    t.value
                        .iter()
                        .map(|row| [self.expr(&row[0]), self.expr(&row[1])])
                        .collect(),
                    self.loc(&t.referenced),
                )
            })
        };
        let kind = match ty {
            "spring_damper" => ElementKindSpec::SpringDamper {
                stiffness: vec3_opt(&raw.stiffness, "stiffness")?,
                damping: vec3_opt(&raw.damping, "damping")?,
                rotational_stiffness: raw.rotational_stiffness.as_ref().map(|v| self.vec3(v)),
                rotational_damping: raw.rotational_damping.as_ref().map(|v| self.vec3(v)),
                preload: raw.preload.as_ref().map(|v| self.vec3(v)),
                frame: raw.frame.as_ref().map(|f| FrameSpec {
                    roll: f.value.roll.as_ref().map(|x| self.expr(x)),
                    pitch: f.value.pitch.as_ref().map(|x| self.expr(x)),
                    yaw: f.value.yaw.as_ref().map(|x| self.expr(x)),
                    loc: self.loc(&f.referenced),
                }),
            },
            "series_spring_damper" => ElementKindSpec::SeriesSpringDamper {
                direction: self
                    .direction(raw.direction.as_ref().ok_or_else(|| missing("direction"))?)?,
                stiffness: scalar(&raw.stiffness, "stiffness")?
                    .ok_or_else(|| missing("stiffness"))?,
                damping: scalar(&raw.damping, "damping")?.ok_or_else(|| missing("damping"))?,
            },
            "bump_stop" => {
                let table = raw.table.as_ref().map(|t| {
                    Spanned::new(
                        t.value
                            .iter()
                            .map(|row| [self.expr(&row[0]), self.expr(&row[1])])
                            .collect(),
                        self.loc(&t.referenced),
                    )
                });
                let stiffness = scalar(&raw.stiffness, "stiffness")?;
                if table.is_none() && stiffness.is_none() {
                    return Err(Error::input(
                        loc,
                        format!(
                            "bump_stop element '{}' needs a force 'table' or a 'stiffness'",
                            raw.name.value
                        ),
                    ));
                }
                ElementKindSpec::BumpStop {
                    direction: self
                        .direction(raw.direction.as_ref().ok_or_else(|| missing("direction"))?)?,
                    clearance: raw
                        .clearance
                        .as_ref()
                        .map(|c| self.expr(c))
                        .ok_or_else(|| missing("clearance"))?,
                    table,
                    stiffness,
                }
            }
            "friction" => ElementKindSpec::Friction(Box::new(FrictionSpec {
                direction: self
                    .direction(raw.direction.as_ref().ok_or_else(|| missing("direction"))?)?,
                slip_force: ex(&raw.slip_force),
                friction: ex(&raw.friction),
                normal_direction: raw
                    .normal_direction
                    .as_ref()
                    .map(|d| self.direction(d))
                    .transpose()?,
                normal_stiffness: ex(&raw.normal_stiffness),
                normal_preload: ex(&raw.normal_preload),
                stick_stiffness: ex(&raw.stick_stiffness)
                    .ok_or_else(|| missing("stick_stiffness"))?,
            })),
            "tabulated" if raw.force_deflection.is_none() && raw.force_velocity.is_none() => {
                return Err(Error::input(
                    loc,
                    format!(
                        "tabulated element '{}' needs a 'force_deflection' or a 'force_velocity' table",
                        raw.name.value
                    ),
                ));
            }
            "tabulated" => ElementKindSpec::Tabulated(Box::new(TabulatedSpec {
                direction: self
                    .direction(raw.direction.as_ref().ok_or_else(|| missing("direction"))?)?,
                force_deflection: tab(&raw.force_deflection),
                unloading: tab(&raw.unloading),
                force_velocity: tab(&raw.force_velocity),
                stick_stiffness: ex(&raw.stick_stiffness),
            })),
            "air_spring" => ElementKindSpec::AirSpring(Box::new(AirSpringSpec {
                direction: raw
                    .direction
                    .as_ref()
                    .map(|d| self.direction(d))
                    .transpose()?,
                area_stiffness: ex(&raw.area_stiffness),
                bag_stiffness: ex(&raw.bag_stiffness).ok_or_else(|| missing("bag_stiffness"))?,
                reservoir_stiffness: ex(&raw.reservoir_stiffness),
                orifice_damping: ex(&raw.orifice_damping),
                shear_stiffness: ex(&raw.shear_stiffness),
                preload: raw.preload.as_ref().map(|v| self.vec3(v)),
            })),
            "torsion" => {
                let axis = raw.axis.as_ref().ok_or_else(|| missing("axis"))?;
                let axis_loc = self.loc(&axis.referenced);
                let c = match Coord::parse(&axis.value) {
                    Some(c) if c.is_rotation() => c,
                    _ => {
                        return Err(Error::input(
                            axis_loc,
                            format!(
                                "unknown torsion axis '{}' (expected roll, pitch or yaw)",
                                axis.value
                            ),
                        ));
                    }
                };
                ElementKindSpec::Torsion {
                    axis: Spanned::new(c, axis_loc),
                    stiffness: scalar(&raw.stiffness, "stiffness")?
                        .ok_or_else(|| missing("stiffness"))?,
                    damping: scalar(&raw.damping, "damping")?,
                }
            }
            "wheel_rail" => {
                let sp = |x: &Option<YSpanned<String>>| x.as_ref().map(|v| self.spanned(v));
                let ex = |x: &Option<SExpr>| x.as_ref().map(|v| self.expr(v));
                let text = |x: &Option<SExpr>| {
                    x.as_ref().map(|v| {
                        let e = self.expr(v);
                        Spanned::new(e.text, e.loc)
                    })
                };
                let both = |one: &Option<YSpanned<String>>,
                            l: &Option<YSpanned<String>>,
                            r: &Option<YSpanned<String>>| {
                    [sp(l).or_else(|| sp(one)), sp(r).or_else(|| sp(one))]
                };
                ElementKindSpec::WheelRail(Box::new(WheelRailSpec {
                    wheel: both(&raw.wheel, &raw.wheel_left, &raw.wheel_right),
                    rail: both(&raw.rail, &raw.rail_left, &raw.rail_right),
                    table: sp(&raw.contact_table),
                    inclination: text(&raw.inclination),
                    gauge: ex(&raw.gauge),
                    flange_back: ex(&raw.flange_back),
                    radius: [
                        ex(&raw.radius_left).or_else(|| ex(&raw.radius)),
                        ex(&raw.radius_right).or_else(|| ex(&raw.radius)),
                    ],
                    roll: raw.roll.as_ref().map(|v| self.spanned(v)),
                    y_max: ex(&raw.y_max),
                    y_step: ex(&raw.y_step),
                    creep: sp(&raw.creep),
                    friction: ex(&raw.friction),
                    normal: sp(&raw.normal),
                    young: ex(&raw.young),
                    poisson: ex(&raw.poisson),
                    shear: ex(&raw.shear),
                    derailment: text(&raw.derailment),
                    stop_on_lift_off: raw.stop_on_lift_off.as_ref().map(|v| self.spanned(v)),
                    normal_damping: ex(&raw.normal_damping),
                    creep_scale: ex(&raw.creep_scale),
                    loc: loc.clone(),
                }))
            }
            _ => ElementKindSpec::ForceLaw {
                direction: self
                    .direction(raw.direction.as_ref().ok_or_else(|| missing("direction"))?)?,
                force: raw
                    .force
                    .as_ref()
                    .map(|f| self.expr(f))
                    .ok_or_else(|| missing("force"))?,
            },
        };
        let (from, to) = if wheel_rail {
            let ws = raw.wheelset.as_ref().ok_or_else(|| missing("wheelset"))?;
            let wloc = self.loc(&ws.referenced);
            (
                AttachSpec {
                    body: Spanned::new(crate::compile::flatten::GROUND.to_string(), wloc.clone()),
                    at: None,
                    loc: wloc.clone(),
                },
                AttachSpec {
                    body: self.spanned(ws),
                    at: None,
                    loc: wloc,
                },
            )
        } else {
            (
                self.attach(raw.from.as_ref().ok_or_else(|| missing("from"))?),
                self.attach(raw.to.as_ref().ok_or_else(|| missing("to"))?),
            )
        };
        Ok(ElementSpec {
            name: self.spanned(&raw.name),
            from,
            to,
            kind,
            loc,
        })
    }

    fn track(&self, t: &YSpanned<RawTrack>) -> Result<TrackSpec, Error> {
        let r = &t.value;
        let loc = self.loc(&t.referenced);
        let ex = |x: &Option<SExpr>| x.as_ref().map(|v| self.expr(v));
        let source = match (&r.record, &r.spectrum, &r.spectrum_table) {
            (Some(rec), None, None) => {
                for (name, v) in [("seed", &r.seed), ("length", &r.length), ("dx", &r.dx)] {
                    if let Some(v) = v {
                        return Err(Error::input(
                            self.loc(&v.referenced),
                            format!(
                                "'{name}' applies to a synthetic track (spectrum), not to a record"
                            ),
                        ));
                    }
                }
                TrackSourceSpec::Record(self.spanned(rec))
            }
            (None, name, table) if name.is_some() || table.is_some() => {
                if name.is_some() && table.is_some() {
                    return Err(Error::input(
                        loc,
                        "give either 'spectrum' or 'spectrum_table', not both",
                    ));
                }
                TrackSourceSpec::Spectrum {
                    name: name.as_ref().map(|v| self.spanned(v)),
                    table: table.as_ref().map(|v| self.spanned(v)),
                    seed: ex(&r.seed),
                    length: ex(&r.length),
                    dx: ex(&r.dx),
                    band: r.band.as_ref().map(|b| {
                        Spanned::new(
                            self.fixed::<2>(b, "[shortest, longest]"),
                            self.loc(&b.referenced),
                        )
                    }),
                }
            }
            _ => {
                return Err(Error::input(
                    loc,
                    "a track needs either a 'record' file or a 'spectrum' (or 'spectrum_table')",
                ));
            }
        };
        Ok(TrackSpec {
            source,
            start: ex(&r.start),
            taper: ex(&r.taper),
            run_in: ex(&r.run_in),
            half_base: ex(&r.half_base),
            loc,
        })
    }

    fn instance(&self, i: &YSpanned<RawInstance>) -> InstanceSpec {
        InstanceSpec {
            name: self.spanned(&i.value.name),
            template: self.spanned(&i.value.template),
            offset: i.value.offset.as_ref().map(|v| self.vec3(v)),
            parameters: self.params(&i.value.parameters),
            loc: self.loc(&i.referenced),
        }
    }

    fn output(&self, o: &YSpanned<RawOutput>) -> Result<OutputSpec, Error> {
        let raw = &o.value;
        let loc = self.loc(&o.referenced);
        let target = match (&raw.body, &raw.element) {
            (Some(b), None) => OutputTarget::Body {
                body: self.spanned(b),
                at: raw.at.as_ref().map(|v| self.vec3(v)),
            },
            (None, Some(e)) => {
                if let Some(at) = &raw.at {
                    return Err(Error::input(
                        self.loc(&at.referenced),
                        "'at' applies to body outputs only",
                    ));
                }
                OutputTarget::Element(self.spanned(e))
            }
            _ => {
                return Err(Error::input(
                    loc,
                    "an output names either a 'body' or an 'element'",
                ));
            }
        };
        let what = match (&raw.quantity, &raw.direction, &raw.channel) {
            (None, None, Some(ch)) => {
                if raw.element.is_none() {
                    return Err(Error::input(
                        self.loc(&ch.referenced),
                        "'channel' names a channel of an element: give 'element' too",
                    ));
                }
                OutputWhat::Channel(self.spanned(ch))
            }
            (Some(q), Some(d), None) => {
                let qloc = self.loc(&q.referenced);
                let quantity = Quantity::parse(&q.value).ok_or_else(|| {
                    Error::input(
                        qloc.clone(),
                        format!(
                            "unknown quantity '{}' (expected displacement, velocity, acceleration, force or deflection)",
                            q.value
                        ),
                    )
                })?;
                OutputWhat::Component {
                    quantity: Spanned::new(quantity, qloc),
                    direction: self.coord(d)?,
                }
            }
            _ => {
                return Err(Error::input(
                    loc,
                    "an output gives 'quantity' and 'direction', or (for an element) a 'channel'",
                ));
            }
        };
        Ok(OutputSpec {
            name: raw.name.as_ref().map(|n| self.spanned(n)),
            target,
            what,
            loc,
        })
    }

    fn initial(
        &self,
        values: &Ordered<SExpr>,
        velocities: &Ordered<SExpr>,
    ) -> Result<Vec<InitialSpec>, Error> {
        let mut out: Vec<InitialSpec> = Vec::new();
        for (is_velocity, map) in [(false, values), (true, velocities)] {
            for (k, v) in &map.0 {
                let loc = self.loc(&k.referenced);
                let Some((body, coord)) = k.value.rsplit_once('.') else {
                    return Err(Error::input(
                        loc,
                        format!(
                            "initial condition '{}' should read <body>.<coordinate>, e.g. carbody.z",
                            k.value
                        ),
                    ));
                };
                let coord = Coord::parse(coord).ok_or_else(|| {
                    Error::input(
                        loc.clone(),
                        format!(
                            "unknown coordinate '{coord}' (expected x, y, z, roll, pitch or yaw)"
                        ),
                    )
                })?;
                let expr = self.expr(v);
                if let Some(existing) = out
                    .iter_mut()
                    .find(|i| i.body.value == body && i.coord.value == coord)
                {
                    if is_velocity {
                        existing.velocity = Some(expr);
                    } else {
                        existing.value = Some(expr);
                    }
                } else {
                    out.push(InitialSpec {
                        body: Spanned::new(body.to_string(), loc.clone()),
                        coord: Spanned::new(coord, loc.clone()),
                        value: (!is_velocity).then(|| expr.clone()),
                        velocity: is_velocity.then_some(expr),
                        loc,
                    });
                }
            }
        }
        Ok(out)
    }

    fn simulation(&self, s: Option<&YSpanned<RawSimulation>>) -> Result<SimulationSpec, Error> {
        let Some(s) = s else {
            return Ok(SimulationSpec::default());
        };
        let r = &s.value;
        let start = match &r.start {
            None => None,
            Some(st) => {
                let loc = self.loc(&st.referenced);
                let k = match st.value.as_str() {
                    "equilibrium" => StartKind::Equilibrium,
                    "nominal" => StartKind::Nominal,
                    other => {
                        return Err(Error::input(
                            loc,
                            format!("unknown start '{other}' (expected equilibrium or nominal)"),
                        ));
                    }
                };
                Some(Spanned::new(k, loc))
            }
        };
        Ok(SimulationSpec {
            duration: r.duration.as_ref().map(|x| self.expr(x)),
            output_rate: r.output_rate.as_ref().map(|x| self.expr(x)),
            integrator: r.integrator.as_ref().map(|x| self.spanned(x)),
            rtol: r.rtol.as_ref().map(|x| self.expr(x)),
            atol: r.atol.as_ref().map(|x| self.expr(x)),
            max_step: r.max_step.as_ref().map(|x| self.expr(x)),
            start,
            loc: Some(self.loc(&s.referenced)),
        })
    }
}

/// Parse YAML text into a [`Spec`].
pub fn parse(src: &Arc<SourceFile>) -> Result<Spec, Error> {
    if src.text.trim().is_empty() {
        return Err(Error::input(
            Location::file(&src.path),
            "the model file is empty",
        ));
    }
    // YAML 1.2 booleans only: `y` (an axis) and `yes`/`no`/`on`/`off` stay strings
    let options = serde_saphyr::Options {
        strict_booleans: true,
        ..serde_saphyr::Options::default()
    };
    let raw: RawModel =
        serde_saphyr::from_str_with_options(&src.text, options).map_err(|e| yaml_error(src, &e))?;
    let cx = Ctx::new(Arc::clone(src));
    let bodies = raw
        .bodies
        .iter()
        .map(|b| cx.body(b))
        .collect::<Result<Vec<_>, _>>()?;
    let elements = raw
        .elements
        .iter()
        .map(|e| cx.element(e))
        .collect::<Result<Vec<_>, _>>()?;
    let mut templates = Vec::new();
    for (name, t) in &raw.templates.0 {
        templates.push(TemplateSpec {
            name: cx.spanned(name),
            parameters: cx.params(&t.value.parameters),
            bodies: t
                .value
                .bodies
                .iter()
                .map(|b| cx.body(b))
                .collect::<Result<_, _>>()?,
            elements: t
                .value
                .elements
                .iter()
                .map(|e| cx.element(e))
                .collect::<Result<_, _>>()?,
            instances: t.value.instances.iter().map(|i| cx.instance(i)).collect(),
            loc: cx.loc(&t.referenced),
        });
    }
    let track = match &raw.track {
        None => None,
        Some(t) => Some(cx.track(t)?),
    };
    let spec = Spec {
        path: src.path.clone(),
        name: cx.spanned(&raw.name),
        description: raw.description.clone(),
        parameters: cx.params(&raw.parameters),
        gravity: raw.gravity.as_ref().map(|g| cx.expr(g)),
        speed: raw.speed.as_ref().map(|s| cx.expr(s)),
        bodies,
        elements,
        templates,
        instances: raw.instances.iter().map(|i| cx.instance(i)).collect(),
        outputs: raw
            .outputs
            .iter()
            .map(|o| cx.output(o))
            .collect::<Result<_, _>>()?,
        simulation: cx.simulation(raw.simulation.as_ref())?,
        initial: cx.initial(&raw.initial, &raw.initial_velocity)?,
        track,
        analysis: raw.analysis.as_ref().map(|a| {
            let mut section = cx.spanned(a);
            section.loc = cx.top_level_section(section.loc);
            section
        }),
        kinematics: crate::mechanics::Kinematics::default(),
        loc: Location::file(&src.path),
    };
    match cx.first_error.into_inner() {
        Some(e) => Err(e),
        None => Ok(spec),
    }
}

/// Read and parse a YAML model file.
pub fn load(path: &Path) -> Result<Spec, Error> {
    let src = SourceFile::read(path)?;
    parse(&src)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_text(text: &str) -> Result<Spec, Error> {
        parse(&SourceFile::new("m.yaml", text.to_string()))
    }

    const QUARTER: &str = "\
name: quarter car
parameters:
  m_s: 250
  k_s: \"2 * 8000\"
bodies:
  - name: sprung
    mass: m_s
    inertia: [1, 1, 1]
    position: [0, 0, 0.5]
    free: [z]
  - name: wheel
    mass: 40
    prescribed: {y: \"0.01*sin(t)\"}
elements:
  - name: suspension
    type: spring_damper
    from: wheel
    to: {body: sprung, at: [0, 0, -0.1]}
    stiffness: [0, 0, k_s]
simulation:
  duration: 2
initial:
  sprung.z: 0.01
";

    /// Columns stay right after lines with multi-byte characters (`§`, `—`, `²`: two and
    /// three bytes), in comments and in values.
    #[test]
    fn spans_after_non_ascii_text_point_at_the_value() {
        let text = "\
name: quarter car — §2
description: \"k in N/m², see §5\"
parameters:
  m_s: 250   # kg (§3.1 — Table 2)
bodies:
  - name: sprung
    mass: m_s
";
        let s = parse_text(text).unwrap();
        assert_eq!(s.parameters[0].value.loc.prefix().unwrap(), "m.yaml:4:8");
        assert_eq!(s.bodies[0].mass.loc.prefix().unwrap(), "m.yaml:7:11");
        assert_eq!(s.bodies[0].name.loc.prefix().unwrap(), "m.yaml:6:11");
    }

    #[test]
    fn parses_a_model_with_spans() {
        let s = parse_text(QUARTER).unwrap();
        assert_eq!(s.name.value, "quarter car");
        assert_eq!(s.parameters.len(), 2);
        assert_eq!(s.parameters[1].value.text, "2 * 8000");
        assert_eq!(s.bodies[0].mass.text, "m_s");
        assert_eq!(s.bodies[0].mass.loc.prefix().unwrap(), "m.yaml:7:11");
        // the quoted expression's location points inside the quotes
        assert_eq!(s.parameters[1].value.loc.prefix().unwrap(), "m.yaml:4:9");
        let e = &s.elements[0];
        assert_eq!(e.from.body.value, "wheel");
        assert_eq!(e.to.body.value, "sprung");
        assert_eq!(e.to.body.loc.prefix().unwrap(), "m.yaml:18:16");
        assert_eq!(s.initial[0].body.value, "sprung");
        assert!(matches!(
            s.bodies[1].coordinates[0].motion,
            CoordMotion::Prescribed(_)
        ));
    }

    #[test]
    fn syntax_and_schema_errors_have_positions() {
        let cases = [
            (
                "name: a\nbodies:\n  - name: b\n    masss: 3\n",
                "m.yaml:4:5",
                "unknown field 'masss'",
            ),
            ("name: a\nbodies: [\n", "m.yaml:", ""),
            ("name: a\nname: b\n", "m.yaml:2:", "duplicate"),
            ("bodies: []\n", "m.yaml:1:1", "missing field 'name'"),
            (
                "name: a\nbodies:\n  - name: b\n    mass: [1, 2]\n",
                "m.yaml:4:11",
                "",
            ),
        ];
        for (text, prefix, msg) in cases {
            let e = parse_text(text).unwrap_err().to_string();
            assert!(e.starts_with(prefix), "{text:?}: {e}");
            assert!(e.contains(msg), "{text:?}: {e}");
        }
    }
}
