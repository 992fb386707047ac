//! Writers of a [`Spec`] in the model-file formats: YAML ([`to_yaml`]) and the vehicle
//! description language ([`to_dsl`]), for `engine convert`.
//!
//! Both write what the specification says, one to one: templates stay templates, every
//! expression keeps its text, so that reading the written file back gives the same `Spec`
//! (and the same compiled model). Comments and DSL loops do not survive a conversion (a loop
//! is unrolled when the file is read). Names that the target format cannot spell are an error.
//!
//! One file per format ([`yaml`], [`dsl`]); `fields` holds what both spell alike: the names
//! they accept and the sections they write as (key, value) fields.

mod dsl;
mod fields;
mod yaml;

pub use self::dsl::to_dsl;
pub use self::yaml::to_yaml;
use crate::diag::{Error, Location};
use crate::spec::Spec;

/// The target formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Yaml,
    Dsl,
}

impl Format {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "yaml" | "yml" => Some(Format::Yaml),
            "dsl" | "vdl" => Some(Format::Dsl),
            _ => None,
        }
    }
    /// The file extension of the format.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Yaml => "yaml",
            Format::Dsl => crate::load::dsl::EXTENSION,
        }
    }
}

/// Write a specification in a format.
pub fn write(spec: &Spec, format: Format) -> Result<String, Error> {
    match format {
        Format::Yaml => Ok(to_yaml(spec)),
        Format::Dsl => to_dsl(spec),
    }
}

/// An error for a format name that is not known.
pub fn unknown_format(name: &str) -> Error {
    Error::input(
        Location::None,
        format!("unknown format '{name}' (expected yaml or dsl)"),
    )
}
