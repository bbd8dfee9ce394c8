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
//!
//! # Example
//!
//! A mass on a spring written in US units, read into SI (1 lb = 0.45359237 kg,
//! 1 lbf = 4.4482216152605 N, 1 ft = 0.3048 m, 1 in = 0.0254 m), and the same file with the
//! mass written in pounds-force, refused where the mass is used, with the fix:
//!
//! ```
//! use sulky_units::Dim;
//! # fn main() -> Result<(), sulky_model::LoadError> {
//! let text = "
//! sulky: 1
//! name: sdof
//! parameters:
//!   m: 52.5 [lb]
//!   k: 4200 [lbf/ft]
//!   wn: sqrt(k/m)
//! coordinates:
//!   x: {unit: in, initial: 1}
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: spring, between: [x, 0], stiffness: k}
//! ";
//! let model = sulky_model::load_str(text, "sdof.yaml", &[])?;
//! let (m, k): (f64, f64) = (52.5 * 0.45359237, 4200.0 * 4.4482216152605 / 0.3048);
//! let wn = model.parameter("wn").unwrap();
//! assert!((wn.value - (k / m).sqrt()).abs() < 1e-12 * wn.value);
//! assert_eq!(wn.dim, Dim::FREQUENCY);
//! assert!((model.coordinates[0].initial - 0.0254).abs() < 1e-15);
//!
//! let wrong = sulky_model::load_str(&text.replace("[lb]", "[lbf]"), "sdof.yaml", &[]);
//! let message = wrong.unwrap_err().to_string();
//! assert!(message.contains("must be mass (kg), found force"));
//! assert!(message.contains("--> sdof.yaml:11:40")); // the `m` of `value: m`
//! assert!(message.contains("write `lb` (or `lbm`) for pound-mass"));
//! # Ok(())
//! # }
//! ```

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
mod planar;
mod raw;
pub mod schema;
pub mod simulate;
mod tables;
mod validate;

pub use dependents::{DefinitionError, ParameterDefinitions, ParameterError};
pub use load::{
    LIMIT_HELP, LoadError, MAX_MODEL_BYTES, ReadError, load_file, load_file_limited, load_str,
    open_regular, read_text,
};
pub use model::{
    Body, Component, ComponentKind, Coordinate, Equation, Expression, Frame, Input,
    InputDefinition, Joint, Lagrangian, Matrices, Model, Parameter, PlanarPoint, Simulate, Source,
    TabulatedInput, UnitSystem,
};
