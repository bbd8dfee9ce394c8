//! `sulky equilibrium`: the static equilibrium of a model (where it rests under its constant
//! loads, such as gravity), and `simulate --from equilibrium`'s starting state.

use serde_json::json;
use sulky_mech::{Equations, Equilibrium, derive};
use sulky_model::{Model, UnitSystem};

use crate::Failure;
use crate::args::{EquilibriumArgs, Format};
use crate::model_cmd::{load, print_warnings};

/// The equilibrium of `eq` from its initial positions with `start` moved, or the error in words
/// (exit 1).
pub(crate) fn solve(eq: &mut Equations, start: &[(String, f64)]) -> Result<Equilibrium, Failure> {
    eq.equilibrium(start).map_err(|e| {
        let help = match &e {
            sulky_mech::EquilibriumError::Unbalanced {
                switch: Some(_), ..
            } => "  = help: start the search past the switch with --at COORDINATE=VALUE (for a one-sided support, a position where it is engaged)",
            sulky_mech::EquilibriumError::Unbalanced { .. } => {
                "  = help: add a spring or a support against that motion, or remove the constant force; a simulation from any state accelerates along it"
            }
            sulky_mech::EquilibriumError::NotConverged { .. } => {
                "  = help: start the search elsewhere with --at COORDINATE=VALUE, near where the model should rest"
            }
            sulky_mech::EquilibriumError::TooLarge { .. } => {
                "  = help: simulate with damping until the model settles instead"
            }
            _ => "  = help: check the starting values and the parameters",
        };
        Failure::error(format!("error: {e}\n{help}"))
    })
}

fn unit(model: &Model, i: usize) -> String {
    let dim = model.coordinates[i].dim;
    if model.units == UnitSystem::None || dim.is_dimensionless() {
        String::new()
    } else {
        format!(" {dim}")
    }
}

pub(crate) fn equilibrium(args: &EquilibriumArgs) -> Result<(), Failure> {
    if args.format == Format::Latex {
        return Err(Failure {
            code: crate::output::EXIT_USAGE,
            message: "error: `sulky equilibrium` writes text or JSON, not LaTeX\n  = help: use --format text or --format json".into(),
        });
    }
    let model = load(&args.model, &args.set, crate::EXIT_ERROR)?;
    print_warnings(&model);
    let start = match crate::model_cmd::operating_point(&args.at)? {
        sulky_mech::OperatingPoint::Given(pairs)
            if pairs.iter().all(|(n, _)| !n.ends_with('\'')) =>
        {
            pairs
        }
        sulky_mech::OperatingPoint::Default => Vec::new(),
        _ => {
            return Err(Failure {
                code: crate::output::EXIT_USAGE,
                message: "error: `sulky equilibrium --at` takes coordinates, where the search starts (COORDINATE=VALUE)\n  = help: an equilibrium is at rest: rates do not enter".into(),
            });
        }
    };
    let mut eq = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let e = solve(&mut eq, &start)?;
    let text = match args.format {
        Format::Json => {
            let coordinates: Vec<_> = e
                .positions
                .iter()
                .enumerate()
                .map(|(i, (c, q))| {
                    json!({
                        "coordinate": c,
                        "value": q,
                        "start": e.start[i].1,
                        "unit": unit(&model, i).trim(),
                        "free": e.free.contains(c),
                    })
                })
                .collect();
            json!({
                "model": model.name,
                "coordinates": coordinates,
                "iterations": e.iterations,
                "residual": e.residual,
                "stiff": e.stiff,
                "free": e.free,
            })
            .to_string()
                + "\n"
        }
        Format::Text | Format::Latex => text(&model, &e),
    };
    crate::out!("{text}");
    Ok(())
}

/// `v` to 12 significant digits, shortest form (0.39226599999999995 → 0.392266).
fn short(v: f64) -> String {
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    sulky_expr::shortest(rounded)
}

fn text(model: &Model, e: &Equilibrium) -> String {
    let steps = match e.iterations {
        0 => "the initial positions are already at rest".to_string(),
        1 => "1 Newton step".to_string(),
        n => format!("{n} Newton steps"),
    };
    let mut out = format!(
        "{}: static equilibrium (t and the inputs at 0, every rate zero); {steps}\n",
        model.name
    );
    let width = e.positions.iter().map(|(c, _)| c.len()).max().unwrap_or(0);
    for (i, (c, q)) in e.positions.iter().enumerate() {
        let from = e.start[i].1;
        let moved = if from.to_bits() == q.to_bits() {
            String::new()
        } else {
            format!("   (from {})", short(from))
        };
        let free = if e.free.contains(c) {
            "   free: nothing holds it, kept at its start"
        } else {
            ""
        };
        out += &format!(
            "  {c:width$} = {}{}{moved}{free}\n",
            short(*q),
            unit(model, i)
        );
    }
    out += &format!(
        "largest static residual: {}\n",
        sulky_expr::shortest(e.residual)
    );
    out += if e.stiff {
        "the stiffness there is positive definite: the model rests there stably (without damping or gyroscopic effects, which `sulky modes` takes into account)\n"
    } else if e.free.is_empty() {
        "the stiffness there is not positive definite: an unstable equilibrium (like an inverted pendulum); see `sulky modes --at equilibrium`\n"
    } else {
        "the stiffness there is only semidefinite: some motion is free\n"
    };
    out
}
