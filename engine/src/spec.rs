//! The front-end-neutral model specification: what a model file says, one-to-one.
//!
//! The YAML, DSL and URDF readers all produce a [`Spec`]; only the compiler turns a `Spec`
//! into a `Model`. Every element keeps the location of its source text, and every number is
//! kept as the source of an expression ([`ExprSrc`]) so that an error found deep in
//! compilation still points at `file:line:col`. Nothing here is evaluated or checked beyond
//! syntax: templates are not expanded, names are not resolved.

// Spec enums hold expression sources inline: they are built once per model file, and boxing
// the larger variants would only add noise.
#![allow(clippy::large_enum_variant)]

use std::path::PathBuf;

pub use crate::coords::{Coord, Quantity};
use crate::diag::{Location, Span};

/// A value with the location it came from.
#[derive(Debug, Clone)]
pub struct Spanned<T> {
    pub value: T,
    pub loc: Location,
}

impl<T> Spanned<T> {
    pub fn new(value: T, loc: Location) -> Self {
        Self { value, loc }
    }
}

/// The source text of an expression and where it starts in its file.
#[derive(Debug, Clone)]
pub struct ExprSrc {
    pub text: String,
    /// Location of the expression text (a span when the source file is known).
    pub loc: Location,
}

impl ExprSrc {
    /// An expression written by a program (converters, defaults), with no file position.
    pub fn synthetic(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            loc: Location::None,
        }
    }

    /// The location of a sub-range `[start, end)` of the expression text.
    pub fn sub_location(&self, start: usize, end: usize) -> Location {
        match &self.loc {
            Location::Span { source, span } => {
                // Map offsets in `text` to the file when the text is a verbatim copy of it.
                let base = span.start;
                let verbatim = source
                    .text
                    .get(base..base + self.text.len())
                    .is_some_and(|s| s == self.text);
                if verbatim {
                    Location::span(source, Span::new(base + start, base + end.max(start + 1)))
                } else {
                    self.loc.clone()
                }
            }
            other => other.clone(),
        }
    }
}

/// A vector of three expressions.
pub type Vec3Src = Spanned<[ExprSrc; 3]>;

/// A named parameter: `k_primary: 1.22e6`.
#[derive(Debug, Clone)]
pub struct ParamSpec {
    pub name: Spanned<String>,
    pub value: ExprSrc,
}

/// Mass moments of inertia about the centre of gravity, in body axes [kg m²].
#[derive(Debug, Clone)]
pub enum InertiaSpec {
    Principal([ExprSrc; 3]),
    /// Full tensor: xx, yy, zz, xy, xz, yz (products of inertia as ∫ x y dm, entering the
    /// tensor with a minus sign).
    Tensor([ExprSrc; 6]),
}

/// How a coordinate moves, when it is not fixed.
#[derive(Debug, Clone)]
pub enum CoordMotion {
    Free,
    /// Prescribed by an expression of time `t`.
    Prescribed(ExprSrc),
    /// Prescribed by the track at the body's position along it: `z` follows the level, `y`
    /// the alignment, `roll` the cross level, `yaw` the direction of the alignment.
    Track(Location),
}

#[derive(Debug, Clone)]
pub struct CoordSpec {
    pub coord: Spanned<Coord>,
    pub motion: CoordMotion,
}

/// A rigid body.
#[derive(Debug, Clone)]
pub struct BodySpec {
    pub name: Spanned<String>,
    pub mass: ExprSrc,
    pub inertia: Option<Spanned<InertiaSpec>>,
    /// Nominal position of the centre of gravity in the track frame [m].
    pub position: Option<Vec3Src>,
    /// Coordinates that are free or prescribed; the others are fixed.
    pub coordinates: Vec<CoordSpec>,
    /// Nominal spin about the body's lateral axis [rad/s] (a wheelset rolls at V/r0).
    pub spin: Option<ExprSrc>,
    pub loc: Location,
}

/// An attachment point of an element on a body (or on the ground).
#[derive(Debug, Clone)]
pub struct AttachSpec {
    pub body: Spanned<String>,
    /// Point in body coordinates, relative to the centre of gravity [m]. For the ground, a
    /// point of the track frame; if absent, the nominal position of the element's other end.
    pub at: Option<Vec3Src>,
    pub loc: Location,
}

/// A direction in the track frame: a named axis or a vector (normalised by the compiler).
#[derive(Debug, Clone)]
pub enum DirectionSpec {
    Axis(Spanned<Coord>),
    Vector(Vec3Src),
}

/// Rotation of an element frame relative to the track frame (small or large angles, applied
/// yaw–pitch–roll) [rad].
#[derive(Debug, Clone)]
pub struct FrameSpec {
    pub roll: Option<ExprSrc>,
    pub pitch: Option<ExprSrc>,
    pub yaw: Option<ExprSrc>,
    pub loc: Location,
}

/// The element types and the fields each accepts, shared by the front ends so that they cannot
/// drift apart. (YAML also takes `wheelset` for `wheel_rail`, which the DSL writes as
/// `wheel_rail NAME on WHEELSET`.)
pub const ELEMENT_TYPE_KEYS: &[(&str, &[&str])] = &[
    (
        "spring_damper",
        &[
            "stiffness",
            "damping",
            "rotational_stiffness",
            "rotational_damping",
            "preload",
            "frame",
        ],
    ),
    (
        "series_spring_damper",
        &["direction", "stiffness", "damping"],
    ),
    (
        "bump_stop",
        &["direction", "clearance", "table", "stiffness"],
    ),
    ("torsion", &["axis", "stiffness", "damping"]),
    (
        "friction",
        &[
            "direction",
            "slip_force",
            "friction",
            "normal_direction",
            "normal_stiffness",
            "normal_preload",
            "stick_stiffness",
        ],
    ),
    (
        "tabulated",
        &[
            "direction",
            "force_deflection",
            "unloading",
            "force_velocity",
            "stick_stiffness",
        ],
    ),
    (
        "air_spring",
        &[
            "direction",
            "area_stiffness",
            "bag_stiffness",
            "reservoir_stiffness",
            "orifice_damping",
            "shear_stiffness",
            "preload",
        ],
    ),
    ("force_law", &["direction", "force"]),
    (
        "wheel_rail",
        &[
            "wheel",
            "wheel_left",
            "wheel_right",
            "rail",
            "rail_left",
            "rail_right",
            "contact_table",
            "inclination",
            "gauge",
            "flange_back",
            "radius",
            "radius_left",
            "radius_right",
            "roll",
            "y_max",
            "y_step",
            "creep",
            "friction",
            "normal",
            "young",
            "poisson",
            "shear",
            "derailment",
            "stop_on_lift_off",
            "normal_damping",
            "creep_scale",
        ],
    ),
];

/// The fields an element type accepts (`None`: not an element type).
pub fn element_type_keys(ty: &str) -> Option<&'static [&'static str]> {
    ELEMENT_TYPE_KEYS
        .iter()
        .find(|(n, _)| *n == ty)
        .map(|(_, k)| *k)
}

/// The force elements.
#[derive(Debug, Clone)]
pub enum ElementKindSpec {
    /// Linear spring–damper with per-direction translational (and optionally rotational)
    /// stiffness and damping, in an optionally rotated element frame.
    SpringDamper {
        stiffness: Option<Vec3Src>,
        damping: Option<Vec3Src>,
        rotational_stiffness: Option<Vec3Src>,
        rotational_damping: Option<Vec3Src>,
        /// Force on the `to` body at zero deflection [N].
        preload: Option<Vec3Src>,
        frame: Option<FrameSpec>,
    },
    /// A damper with an end stiffness in series, along one direction.
    SeriesSpringDamper {
        direction: DirectionSpec,
        stiffness: ExprSrc,
        damping: ExprSrc,
    },
    /// A bump stop: free play `clearance`, then a force given by a piecewise-linear table of
    /// (compression beyond the clearance [m], force [N]) or by a stiffness.
    BumpStop {
        direction: DirectionSpec,
        clearance: ExprSrc,
        table: Option<Spanned<Vec<[ExprSrc; 2]>>>,
        stiffness: Option<ExprSrc>,
    },
    /// A torsional spring–damper on the relative rotation about one axis (anti-roll bar).
    Torsion {
        axis: Spanned<Coord>,
        stiffness: ExprSrc,
        damping: Option<ExprSrc>,
    },
    /// A user force law along a direction: an expression of the deflection `d` [m], its rate
    /// `v` [m/s] and time `t`, giving the tension force [N].
    ForceLaw {
        direction: DirectionSpec,
        force: ExprSrc,
    },
    /// Dry friction along a direction (Dahl's law): a slip force, constant or proportional
    /// to a normal load, reached through a stick stiffness.
    Friction(Box<FrictionSpec>),
    /// Springs and dampers from tables: force–deflection (with an unloading curve for
    /// hysteresis) and force–velocity.
    Tabulated(Box<TabulatedSpec>),
    /// An air spring with a surge reservoir behind an orifice (Nishimura's model).
    AirSpring(Box<AirSpringSpec>),
    /// Wheel–rail contact of a wheelset (the element's `to` body) on the track (`from` is the
    /// ground).
    WheelRail(Box<WheelRailSpec>),
}

/// A table of rows `[x, y]` with its location.
pub type TableSpec = Spanned<Vec<[ExprSrc; 2]>>;

/// A dry-friction element.
#[derive(Debug, Clone)]
pub struct FrictionSpec {
    pub direction: DirectionSpec,
    /// Constant part of the slip force [N] (default 0).
    pub slip_force: Option<ExprSrc>,
    /// Friction coefficient on the normal load (default 0).
    pub friction: Option<ExprSrc>,
    /// Direction of the deflection that sets the normal load (default: the sliding direction).
    pub normal_direction: Option<DirectionSpec>,
    /// Stiffness turning that deflection into normal load [N/m] (default 0).
    pub normal_stiffness: Option<ExprSrc>,
    /// Normal load at zero deflection [N] (default 0).
    pub normal_preload: Option<ExprSrc>,
    /// Pre-sliding stiffness [N/m].
    pub stick_stiffness: ExprSrc,
}

/// A tabulated spring and damper.
#[derive(Debug, Clone)]
pub struct TabulatedSpec {
    pub direction: DirectionSpec,
    /// Rows [deflection m, tension force N]: the loading curve when `unloading` is given.
    pub force_deflection: Option<TableSpec>,
    /// Rows [deflection m, tension force N] followed while the deflection decreases.
    pub unloading: Option<TableSpec>,
    /// Rows [deflection rate m/s, tension force N].
    pub force_velocity: Option<TableSpec>,
    /// Transition stiffness between the loading and unloading curves [N/m].
    pub stick_stiffness: Option<ExprSrc>,
}

/// An air spring.
#[derive(Debug, Clone)]
pub struct AirSpringSpec {
    /// Axis (default z).
    pub direction: Option<DirectionSpec>,
    /// Area stiffness [N/m] (default 0; may be negative).
    pub area_stiffness: Option<ExprSrc>,
    /// Volume stiffness of the bag [N/m].
    pub bag_stiffness: ExprSrc,
    /// Volume stiffness of the reservoir [N/m] (none: no reservoir).
    pub reservoir_stiffness: Option<ExprSrc>,
    /// Orifice damping between bag and reservoir [N s/m].
    pub orifice_damping: Option<ExprSrc>,
    /// Shear stiffness across the axis [N/m] (default 0).
    pub shear_stiffness: Option<ExprSrc>,
    /// Force on the `to` body at zero deflection, track frame [N].
    pub preload: Option<Vec3Src>,
}

/// A wheel–rail contact element: the contact geometry from profiles (or a precomputed table),
/// the normal contact, the creep-force law and the friction.
#[derive(Debug, Clone, Default)]
pub struct WheelRailSpec {
    /// Wheel profiles `[left, right]`: a built-in name (`S1002`) or a file.
    pub wheel: [Option<Spanned<String>>; 2],
    /// Rail profiles `[left, right]`: a built-in name (`54E1`, `60E1`) or a file.
    pub rail: [Option<Spanned<String>>; 2],
    /// A precomputed contact table instead of profiles: a CSV written by `engine contact`, or
    /// (extension `.dat`) DYTSI's RSGEO table with its contact mechanics (`contact::dytsi`).
    pub table: Option<Spanned<String>>,
    /// Rail inclination: `1:20`, `1:40`, `none`, or an angle [rad].
    pub inclination: Option<Spanned<String>>,
    /// Track gauge [m], measured 14 mm below the running surface.
    pub gauge: Option<ExprSrc>,
    /// Flange-back spacing [m].
    pub flange_back: Option<ExprSrc>,
    /// Nominal rolling radii `[left, right]` [m].
    pub radius: [Option<ExprSrc>; 2],
    /// Include the wheelset roll in the rigid contact search (default true).
    pub roll: Option<Spanned<bool>>,
    /// Lateral range ±`y_max` [m] and step [m] of the contact table.
    pub y_max: Option<ExprSrc>,
    pub y_step: Option<ExprSrc>,
    /// Creep-force law: kalker_linear, johnson_vermeulen, shen_hedrick_elkins, fastsim, polach.
    pub creep: Option<Spanned<String>>,
    /// Friction coefficient μ.
    pub friction: Option<ExprSrc>,
    /// Normal contact: `elastic` (Hertz from the penetration; the wheelset's z and roll free)
    /// or `track` (vertical prescribed by the track, total load from the wheelset's vertical
    /// equilibrium).
    pub normal: Option<Spanned<String>>,
    /// Material: Young's modulus [Pa], Poisson's ratio, shear modulus [Pa] (two of three).
    pub young: Option<ExprSrc>,
    pub poisson: Option<ExprSrc>,
    pub shear: Option<ExprSrc>,
    /// Stop the run when Y/Q exceeds this limit: `nadal` (the default, from the flange angle
    /// and μ), a number, or `none`.
    pub derailment: Option<Spanned<String>>,
    /// Stop the run when a wheel lifts off (default true).
    pub stop_on_lift_off: Option<Spanned<bool>>,
    /// Damping of the normal contact [N s/m] along the contact normal (default 0).
    pub normal_damping: Option<ExprSrc>,
    /// Factor on the creepages passed to the creep law (default 1): it multiplies all of
    /// Kalker's creep coefficients of the linear and saturated-linear laws (analytic checks
    /// such as Klingel's kinematic limit of very large creep coefficients).
    pub creep_scale: Option<ExprSrc>,
    pub loc: Location,
}

/// Where the track irregularities come from.
#[derive(Debug, Clone)]
pub enum TrackSourceSpec {
    /// An EN 13848-1 record file (CSV), relative to the model file.
    Record(Spanned<String>),
    /// A synthetic track from a named spectrum or a spectrum table file.
    Spectrum {
        name: Option<Spanned<String>>,
        table: Option<Spanned<String>>,
        seed: Option<ExprSrc>,
        length: Option<ExprSrc>,
        dx: Option<ExprSrc>,
        /// Wavelength band [m] `[min, max]`.
        band: Option<Spanned<[ExprSrc; 2]>>,
    },
}

/// The track the vehicle runs on (tangent track with irregularities).
#[derive(Debug, Clone)]
pub struct TrackSpec {
    pub source: TrackSourceSpec,
    /// Distance along the track of the vehicle frame's origin at t = 0 [m].
    pub start: Option<ExprSrc>,
    /// Length over which the irregularity fades in and out at the record ends [m].
    pub taper: Option<ExprSrc>,
    /// Length ahead of the leading wheelset's start over which the irregularities fade in
    /// [m] (50; 0: the vehicle starts on the irregular track).
    pub run_in: Option<ExprSrc>,
    /// Half the contact-point base used to turn cross level into a roll angle [m] (0.75).
    pub half_base: Option<ExprSrc>,
    pub loc: Location,
}

impl ElementKindSpec {
    pub fn type_name(&self) -> &'static str {
        match self {
            ElementKindSpec::SpringDamper { .. } => "spring_damper",
            ElementKindSpec::SeriesSpringDamper { .. } => "series_spring_damper",
            ElementKindSpec::BumpStop { .. } => "bump_stop",
            ElementKindSpec::Torsion { .. } => "torsion",
            ElementKindSpec::ForceLaw { .. } => "force_law",
            ElementKindSpec::Friction(_) => "friction",
            ElementKindSpec::Tabulated(_) => "tabulated",
            ElementKindSpec::AirSpring(_) => "air_spring",
            ElementKindSpec::WheelRail(_) => "wheel_rail",
        }
    }
}

/// A force element between two attachment points.
#[derive(Debug, Clone)]
pub struct ElementSpec {
    pub name: Spanned<String>,
    pub from: AttachSpec,
    pub to: AttachSpec,
    pub kind: ElementKindSpec,
    pub loc: Location,
}

/// A reusable group of bodies, elements and nested instances (a bogie, a wheelset).
#[derive(Debug, Clone)]
pub struct TemplateSpec {
    pub name: Spanned<String>,
    /// Default parameter values, overridable per instance.
    pub parameters: Vec<ParamSpec>,
    pub bodies: Vec<BodySpec>,
    pub elements: Vec<ElementSpec>,
    pub instances: Vec<InstanceSpec>,
    pub loc: Location,
}

/// A placement of a template: its bodies are named `<instance>.<body>` and shifted by
/// `offset`.
#[derive(Debug, Clone)]
pub struct InstanceSpec {
    pub name: Spanned<String>,
    pub template: Spanned<String>,
    pub offset: Option<Vec3Src>,
    pub parameters: Vec<ParamSpec>,
    pub loc: Location,
}

/// What an output channel is attached to.
#[derive(Debug, Clone)]
pub enum OutputTarget {
    /// A point of a body (body coordinates relative to the centre of gravity).
    Body {
        body: Spanned<String>,
        at: Option<Vec3Src>,
    },
    Element(Spanned<String>),
}

/// What an output channel measures: a quantity in a direction, or an element channel by name.
#[derive(Debug, Clone)]
pub enum OutputWhat {
    Component {
        quantity: Spanned<Quantity>,
        direction: Spanned<Coord>,
    },
    /// An element-specific channel such as `left.Q` of a wheel–rail element.
    Channel(Spanned<String>),
}

/// An output channel.
#[derive(Debug, Clone)]
pub struct OutputSpec {
    pub name: Option<Spanned<String>>,
    pub target: OutputTarget,
    pub what: OutputWhat,
    pub loc: Location,
}

/// Where a run starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartKind {
    /// The static equilibrium under gravity (the default).
    Equilibrium,
    /// The nominal positions given in the file (all coordinates zero).
    Nominal,
}

/// Simulation settings.
#[derive(Debug, Clone, Default)]
pub struct SimulationSpec {
    pub duration: Option<ExprSrc>,
    pub output_rate: Option<ExprSrc>,
    pub integrator: Option<Spanned<String>>,
    pub rtol: Option<ExprSrc>,
    pub atol: Option<ExprSrc>,
    pub max_step: Option<ExprSrc>,
    pub start: Option<Spanned<StartKind>>,
    pub loc: Option<Location>,
}

/// An initial offset of a coordinate from the start state.
#[derive(Debug, Clone)]
pub struct InitialSpec {
    pub body: Spanned<String>,
    pub coord: Spanned<Coord>,
    pub value: Option<ExprSrc>,
    pub velocity: Option<ExprSrc>,
    pub loc: Location,
}

/// A whole model file.
#[derive(Debug, Clone)]
pub struct Spec {
    pub path: PathBuf,
    pub name: Spanned<String>,
    pub description: Option<String>,
    pub parameters: Vec<ParamSpec>,
    pub gravity: Option<ExprSrc>,
    /// Running speed along the track [m/s].
    pub speed: Option<ExprSrc>,
    pub bodies: Vec<BodySpec>,
    pub elements: Vec<ElementSpec>,
    pub templates: Vec<TemplateSpec>,
    pub instances: Vec<InstanceSpec>,
    pub outputs: Vec<OutputSpec>,
    pub simulation: SimulationSpec,
    pub initial: Vec<InitialSpec>,
    pub track: Option<TrackSpec>,
    /// Post-processing run by `engine run` after the integration (`analysis:`).
    pub analysis: Option<Spanned<crate::analysis::AnalysisConfig>>,
    /// How body rotations move attachment points (exact unless a comparison asks otherwise).
    pub kinematics: crate::mechanics::Kinematics,
    pub loc: Location,
}

impl Spec {
    /// Override a global parameter with a new value expression (`--set name=value`).
    pub fn set_parameter(&mut self, name: &str, value: &str) -> Result<(), crate::diag::Error> {
        match self.parameters.iter_mut().find(|p| p.name.value == name) {
            Some(p) => {
                p.value = ExprSrc {
                    text: value.to_string(),
                    loc: Location::None,
                };
                Ok(())
            }
            None => {
                let known: Vec<&str> = self
                    .parameters
                    .iter()
                    .map(|p| p.name.value.as_str())
                    .collect();
                Err(crate::diag::Error::input(
                    Location::file(&self.path),
                    format!(
                        "the model has no parameter '{name}' to set (its parameters: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ))
            }
        }
    }
}
