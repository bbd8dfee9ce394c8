//! Values given on the command line for a parameter (`--vary k=linspace(10, 2000, 5)`,
//! `--vary c=0..50`): the same rule as `--set`. Under `units: si` a value must have the
//! parameter's dimension, and a bare number is read in the unit the model writes that parameter
//! in (`2000` for a stiffness written `4200 [lbf/ft]` is 2000 lbf/ft), said once in a note; a
//! parameter defined by an expression has no written unit, and a bare number is then SI.

use sulky_expr::Ast;
use sulky_model::{Model, UnitSystem};
use sulky_units::Dim;

/// How an argument was read: unchanged, or rewritten with the parameter's unit (and the note).
#[derive(Clone, Debug, PartialEq)]
pub enum Reading {
    /// As given (it has the parameter's dimension, or the model has no units).
    AsGiven,
    /// A bare number, now in the parameter's written unit.
    InUnit {
        /// The argument with the unit.
        ast: Ast,
        /// What was assumed, for the user.
        note: String,
    },
}

/// An argument for a parameter that cannot be read in the parameter's unit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// A value of another dimension than the parameter's.
    #[error("{0}")]
    Dimension(Box<DimensionMismatch>),
    /// A bare number that cannot be given the parameter's written unit.
    #[error("{what}: the model's unit `{unit}` of `{name}` cannot be attached")]
    Unattachable {
        /// The argument.
        what: String,
        /// The parameter's written unit.
        unit: String,
        /// The parameter.
        name: String,
    },
}

/// An argument whose dimension is not its parameter's.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{what} has {}, but {}\n  = help: give it in the parameter's unit, or as a plain number in the unit the model writes `{name}` in",
    dimension_text(*.found),
    expected_text(.name, .unit.as_deref(), *.dim)
)]
pub struct DimensionMismatch {
    /// The argument (`the lower bound`).
    pub what: String,
    /// The parameter.
    pub name: String,
    /// The argument's dimension.
    pub found: Dim,
    /// The parameter's.
    pub dim: Dim,
    /// The unit the model writes the parameter in, when it writes one.
    pub unit: Option<String>,
}

/// `dimensionless`, or `dimension L·M`.
fn dimension_text(d: Dim) -> String {
    if d.is_dimensionless() {
        "dimensionless".to_string()
    } else {
        format!("dimension {d}")
    }
}

/// What the parameter is: in its written unit, or of its dimension.
fn expected_text(name: &str, unit: Option<&str>, dim: Dim) -> String {
    match unit {
        Some(unit) => format!("`{name}` is in [{unit}], {}", dimension_text(dim)),
        None => format!("`{name}` has {}", dimension_text(dim)),
    }
}

/// Reads `ast`, given for parameter `name` (`what` names the argument in errors,
/// such as `the lower bound`), under the rule above;
/// an error in words when its dimension is not the parameter's. The argument may use other
/// parameters (or swept values of them), whose dimensions are their parameters'.
pub fn as_parameter(
    model: &Model,
    name: &str,
    ast: &Ast,
    what: &str,
) -> Result<Reading, UnitError> {
    let Some(p) = model.parameter(name) else {
        return Ok(Reading::AsGiven);
    };
    if model.units == UnitSystem::None {
        return Ok(Reading::AsGiven);
    }
    let dims = |n: &str| model.parameter(n).map(|q| q.dim);
    let Ok(found) = sulky_units::dimension_of(ast, &dims) else {
        // An unknown name or a malformed quantity: evaluation says which.
        return Ok(Reading::AsGiven);
    };
    if found == p.dim {
        return Ok(Reading::AsGiven);
    }
    let written = p.written_unit();
    let bare = found.is_dimensionless() && ast.identifiers().is_empty() && ast.units().is_empty();
    if !bare {
        return Err(UnitError::Dimension(Box::new(DimensionMismatch {
            what: what.to_string(),
            name: name.to_string(),
            found,
            dim: p.dim,
            unit: written
                .map(|(unit, _)| unit)
                .filter(|unit| !unit.is_empty()),
        })));
    }
    let value = match ast.eval(&|_| None, &sulky_expr::NoUnits) {
        Ok(v) => v,
        Err(_) => return Ok(Reading::AsGiven),
    };
    let number = sulky_expr::shortest(value);
    match written {
        Some((unit, _)) if !unit.is_empty() => {
            let with_unit = format!("{number} [{unit}]");
            let parsed = sulky_expr::parse(&with_unit).map_err(|_| UnitError::Unattachable {
                what: what.to_string(),
                unit: unit.clone(),
                name: name.to_string(),
            })?;
            Ok(Reading::InUnit {
                ast: parsed,
                note: format!(
                    "{name}: numbers without a unit are read in [{unit}], the unit the model writes `{name}` in"
                ),
            })
        }
        _ => Ok(Reading::InUnit {
            ast: ast.clone(),
            note: format!(
                "{name}: numbers without a unit are read in SI ({}), as `{name}` is defined by an expression",
                p.dim
            ),
        }),
    }
}

/// The SI value of one of `name`'s written unit (1 when it has none, or the model no units): the
/// factor for values made without their unit, such as `logspace`'s powers of ten.
pub fn unit_factor(model: &Model, name: &str) -> f64 {
    if model.units == UnitSystem::None {
        return 1.0;
    }
    match model.parameter(name).and_then(|p| p.written_unit()) {
        Some((unit, _)) if !unit.is_empty() => sulky_expr::parse(&format!("1 [{unit}]"))
            .ok()
            .and_then(|a| a.eval(&|_| None, &sulky_units::SiUnits).ok())
            .unwrap_or(1.0),
        _ => 1.0,
    }
}
