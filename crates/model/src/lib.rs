//! sulky model files: YAML text → validated [`Model`].
//!
//! Loading runs in two stages, as ripgrep's low- and high-level arguments do: the YAML text is
//! read into a plain tree that keeps every node's byte span (that raw tree never leaves the
//! crate), and validation walks it by hand into the checked [`Model`]. serde stops at its first error; walking
//! the tree lets the loader report every problem at once — unknown and missing keys, wrong
//! types, duplicate or reserved names, expression syntax, unknown identifiers, cyclic
//! parameters, dimensions — each at its place in the file, with the YAML path and a fix.
//! Entry points: [`load_file`] and [`load_str`]; failures are a [`LoadError`], whose `Display`
//! renders every diagnostic as `file:line:col`, the line, a caret and a `help:` line.
//!
//! Two conventions to know: under `units: si` a plain number is a pure number (write `2 [kg]`,
//! not `2`, for a mass), except a coordinate's `initial` and `rate`, where a plain number is in
//! the coordinate's `unit` (and that unit per second). Inside YAML flow collections (`{...}`,
//! `[...]`) a quantity such as `14 [in]` or an index such as `x[i]` must be quoted, since `[`
//! starts a YAML list there; in block style (one `key: value` per line) no quotes are needed.

mod components;
mod coords;
mod ctx;
mod dependents;
mod forloop;
mod formulation;
mod load;
pub mod model;
mod names;
mod params;
mod raw;
pub mod schema;
pub mod simulate;
mod validate;

pub use dependents::ParameterDefinitions;
pub use load::{
    LoadError, MAX_MODEL_BYTES, ReadError, load_file, load_file_limited, load_str, read_text,
};
pub use model::{
    Component, ComponentKind, Coordinate, Equation, Expression, Input, Lagrangian, Matrices, Model,
    Parameter, Simulate, Source, UnitSystem,
};
