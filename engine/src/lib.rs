//! A declarative multibody engine for railway vehicle dynamics.
//!
//! The data flow (see `ARCHITECTURE.md`): a model file is loaded into a [`spec`]ification,
//! checked, compiled into an immutable model whose equations of motion are assembled
//! symbolically, integrated by the `solvers` crate and post-processed.

pub mod accuracy;
pub mod analysis;
pub mod compare;
pub mod compile;
pub mod contact;
pub mod convert;
pub mod coords;
pub mod describe;
pub mod diag;
pub mod expr;
pub mod interp;
pub mod load;
pub mod mechanics;
pub mod model;
pub mod ode;
pub mod output;
pub mod pipeline;
pub mod postprocess;
pub mod rolling;
pub mod simulate;
pub mod spec;
pub mod stability;
pub mod stability_study;
pub mod textdata;
pub mod track;
pub mod yaml_error;
