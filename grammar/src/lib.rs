//! Grammars of the engine's languages and their typed syntax trees with spans.
//!
//! This crate knows no physics and does not depend on the engine. It parses text into ASTs
//! whose every node carries the byte span of the text it came from, so that the engine can
//! report errors at `file:line:col`. The expression language lives in [`expr`]; the vehicle
//! description language (`.vdl` model files) in [`vehicle`].

pub mod expr;
pub mod spelling;
pub mod vehicle;

pub use expr::{BinaryOp, CompareOp, Expr, ExprKind, ParseError, parse_expression};
pub use vehicle::parse_vehicle;
