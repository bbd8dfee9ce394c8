//! What `check` says about a derived model as a whole, pointing into its file: whether it has
//! dynamics at all, and whether every coordinate is determined by its equations.
//!
//! These are judged on the numeric M, C, K (a linear model's own, or a nonlinear model's
//! linearisation), so that a coordinate whose only coefficient is a parameter set to zero is
//! found as surely as one that appears nowhere.

use sulky_expr::Diagnostic;
use sulky_model::Model;

use crate::assemble::{Dynamics, NumericMatrices};

/// Errors and warnings about the model's structure, each at the declaration of the coordinate
/// it concerns:
///
/// * **no dynamics** (error): no coordinate has mass or inertia and none carries a damper;
/// * **first order only** (warning): no coordinate has mass, but some carry dampers;
/// * **a coordinate in no equation** (error): its columns of M, C and K are zero, so nothing
///   determines its motion.
pub fn structure_diagnostics(model: &Model, matrices: &NumericMatrices) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let span = |i: usize| model.coordinates.get(i).map(|c| c.span).unwrap_or_default();
    let n = matrices.m.n;
    let mut used = vec![false; n];
    for m in [&matrices.m, &matrices.c, &matrices.k] {
        for row in &m.rows {
            for &(j, _) in row {
                used[j] = true;
            }
        }
    }
    for (i, _) in used.iter().enumerate().filter(|(_, u)| !**u) {
        let name = &model.coordinates[i].name;
        out.push(
            Diagnostic::error(
                format!(
                    "`{name}` appears in no equation (its columns of M, C and K are zero), so nothing determines its motion"
                ),
                span(i),
            )
            .with_label("declared here")
            .with_help(format!(
                "give `{name}` a mass, a spring or a damper, or remove it from `coordinates:`"
            )),
        );
    }
    if !used.contains(&true) {
        // Nothing is in any equation: the errors above say it, coordinate by coordinate.
        return out;
    }
    match matrices.dynamics() {
        Dynamics::SecondOrder => {}
        Dynamics::Static => out.push(
            Diagnostic::error(
                "the model has no dynamics: no coordinate has mass or inertia and none carries a damper, so every equation is algebraic (the coordinates follow the inputs at once, K q = F) and there is nothing to integrate or to analyse",
                span(0),
            )
            .with_label("no coordinate here or below has mass")
            .with_help(
                "give the moving parts their masses (`{type: mass, ...}`, `{type: inertia, ...}` or a `kinetic:` energy)",
            ),
        ),
        Dynamics::FirstOrder => out.push(
            Diagnostic::warning(
                "no coordinate has mass or inertia: the model is first order (C q' + K q = F), so its motion relaxes and never oscillates",
                span(0),
            )
            .with_label("no coordinate here or below has mass")
            .with_help("if something should oscillate, give it a mass"),
        ),
    }
    out
}

/// A warning for each input that no equation of motion contains (directly, or through
/// another input's definition): it is defined but drives nothing, which is usually a
/// component written against the wrong name.
pub fn unused_inputs(model: &Model, eq: &crate::Equations) -> Vec<Diagnostic> {
    use std::collections::HashSet;
    let mut used: HashSet<&str> = HashSet::new();
    let mut roots = eq.residuals.clone();
    while !roots.is_empty() {
        let mut next = Vec::new();
        for leaf in eq.pool.leaves(&roots) {
            if let sulky_expr::Leaf::Sym(n, _) = leaf {
                let name = eq.pool.name_str(n);
                if used.insert(name)
                    && let Some(i) = eq.inputs.iter().position(|u| u == name)
                    && let Some(&definition) = eq.input_definitions.get(i)
                {
                    // An input defined from another uses it.
                    next.push(definition);
                }
            }
        }
        roots = next;
    }
    model
        .inputs
        .iter()
        .filter(|input| !used.contains(input.name.as_str()))
        .map(|input| {
            Diagnostic::warning(
                format!(
                    "input `{}` is defined but no equation of motion contains it, so it drives nothing",
                    input.name
                ),
                input.file_span(),
            )
            .with_label("defined here")
            .with_help(format!(
                "connect it (a spring or damper `between: [x, {}]`, a force's `value`) or remove it from `inputs:`",
                input.name
            ))
        })
        .collect()
}
