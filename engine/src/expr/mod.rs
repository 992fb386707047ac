//! The physics-free symbolic layer: a hash-consed expression DAG ([`graph`]), symbolic
//! differentiation ([`diff`]), lowering of the expression language ([`lower`]), data tables
//! ([`table`]) and flat evaluation tapes ([`tape`]).
//!
//! Force elements build their generalised forces as graph nodes over the state variables,
//! time and constants; the compiler differentiates them for the exact Jacobian and its
//! sparsity, and compiles values and Jacobian into tapes.

pub mod diff;
pub mod graph;
pub mod lower;
pub mod print;
mod runs;
pub mod table;
pub mod tape;

pub use diff::DiffError;
pub use graph::{
    BinOp, CallId, Deps, ExternalFn, FuncId, Graph, Node, NodeId, TableFn, TableId, TableKind, UnOp,
};
pub use lower::{LowerError, lower};
pub use tape::{Tape, TapeBuffer};
