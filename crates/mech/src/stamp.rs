//! Finite-element-style assembly: each linear component adds its small matrix straight into
//! M, C, K, with no symbolic Euler–Lagrange.
//!
//! A component whose points are linear in the coordinates, p = Σ_j a_j q_j + (inputs), with
//! constant coefficients and a constant value, contributes
//!
//! ```text
//! mass m at p:            M += m·a·aᵀ          spring k between a, b:  K += k·d·dᵀ
//! inertia I on q_i:       M_ii += I            damper c between a, b:  C += c·d·dᵀ
//! wheel (r, I) on q_i:    M_ii += I/r²         (d = coefficients of a − b)
//! ```
//!
//! which is exactly what Lagrange's equations give for those energies. Forces and gravity only
//! load the right-hand side and leave M, C, K alone. A model with anything else (a nonlinear
//! point, a `potential:`, `lagrangian:`, `equations:` or `matrices:`) is not stampable; the
//! error names the first such part. Tests hold stamping and symbolic derivation to the same
//! matrices on every linear model.

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf};
use sulky_model::{ComponentKind, Expression, Model};

use crate::assemble::{NumericMatrices, NumericMatrix};
use crate::derive::Lowering;

/// Why a model cannot be stamped.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{part} cannot be stamped: {reason}")]
pub struct NotStampable {
    /// The component (or section) that is not linear.
    pub part: String,
    /// Why.
    pub reason: String,
}

/// M, C, K of a linear component model by direct stamping.
pub fn stamp(model: &Model) -> Result<NumericMatrices, NotStampable> {
    let whole = |reason: &str| NotStampable {
        part: "the model".into(),
        reason: reason.into(),
    };
    if model.lagrangian.is_some() {
        return Err(whole(
            "it has a `lagrangian:` section (use symbolic derivation)",
        ));
    }
    if !model.equations.is_empty() || model.matrices.is_some() {
        return Err(whole("it is not written with components"));
    }
    let n = model.coordinates.len();
    let mut low = Lowering::new(model);
    let q: Vec<Leaf> = model
        .coordinates
        .iter()
        .map(|c| low.pool.sym_leaf(&c.name, 0))
        .collect();
    let index: HashMap<Leaf, usize> = q.iter().enumerate().map(|(i, &l)| (l, i)).collect();
    let mut m: HashMap<(usize, usize), f64> = HashMap::new();
    let mut c = m.clone();
    let mut k = m.clone();
    for comp in &model.components {
        let fail = |reason: String| NotStampable {
            part: format!("component `{}` ({})", comp.name, comp.path),
            reason,
        };
        match &comp.kind {
            ComponentKind::Mass { at, value } => {
                let a = point(&mut low, at, &index).map_err(fail)?;
                let v = constant(&mut low, value).map_err(fail)?;
                add_outer(&mut m, &a, v);
            }
            ComponentKind::Inertia { coordinate, value } => {
                let i = column(model, coordinate).map_err(fail)?;
                *m.entry((i, i)).or_default() += constant(&mut low, value).map_err(fail)?;
            }
            ComponentKind::Wheel {
                coordinate,
                radius,
                inertia,
            } => {
                let i = column(model, coordinate).map_err(fail)?;
                let r = constant(&mut low, radius).map_err(fail)?;
                *m.entry((i, i)).or_default() +=
                    constant(&mut low, inertia).map_err(fail)? / (r * r);
            }
            ComponentKind::Spring {
                between,
                stiffness,
                potential,
            } => {
                if potential.is_some() {
                    return Err(fail("its potential is nonlinear".into()));
                }
                let Some(stiffness) = stiffness else { continue };
                let d = stretch(&mut low, between, &index).map_err(fail)?;
                add_outer(&mut k, &d, constant(&mut low, stiffness).map_err(fail)?);
            }
            ComponentKind::Damper {
                between,
                coefficient,
            } => {
                let d = stretch(&mut low, between, &index).map_err(fail)?;
                add_outer(&mut c, &d, constant(&mut low, coefficient).map_err(fail)?);
            }
            ComponentKind::Force { .. } | ComponentKind::Gravity { .. } => {}
            ComponentKind::PlanarMass { .. }
            | ComponentKind::PlanarSpring { .. }
            | ComponentKind::PlanarDamper { .. }
            | ComponentKind::PlanarForce { .. }
            | ComponentKind::Torque { .. }
            | ComponentKind::Body { .. } => {
                return Err(fail(
                    "it lies in the plane, whose geometry is derived symbolically".into(),
                ));
            }
        }
    }
    let sparse = |entries: HashMap<(usize, usize), f64>| {
        let mut rows = vec![Vec::new(); n];
        for ((i, j), v) in entries {
            if v != 0.0 {
                rows[i].push((j, v));
            }
        }
        for row in &mut rows {
            row.sort_by_key(|&(j, _)| j);
        }
        NumericMatrix { n, rows }
    };
    Ok(NumericMatrices {
        m: sparse(m),
        c: sparse(c),
        k: sparse(k),
    })
}

/// `v · a aᵀ` added into a sparse matrix.
fn add_outer(target: &mut HashMap<(usize, usize), f64>, a: &[(usize, f64)], v: f64) {
    for &(i, ai) in a {
        for &(j, aj) in a {
            *target.entry((i, j)).or_default() += v * ai * aj;
        }
    }
}

fn column(model: &Model, name: &str) -> Result<usize, String> {
    model
        .coordinate_index(name)
        .ok_or_else(|| format!("`{name}` is not a coordinate"))
}

/// The value of an expression of parameters only.
fn constant(low: &mut Lowering, e: &Expression) -> Result<f64, String> {
    let x = low.expr(e);
    evaluate(low, x).ok_or_else(|| format!("`{}` is not a constant of the parameters", e.text))
}

fn evaluate(low: &Lowering, x: Expr) -> Option<f64> {
    let model = low.model;
    let lookup = |leaf: Leaf| match leaf {
        Leaf::Sym(n, 0) => model.parameter(low.pool.name_str(n)).map(|p| p.value),
        _ => None,
    };
    low.pool.eval(x, &lookup).ok()
}

/// The coefficients of `a − b` in the coordinates.
fn stretch(
    low: &mut Lowering,
    between: &[Expression; 2],
    index: &HashMap<Leaf, usize>,
) -> Result<Vec<(usize, f64)>, String> {
    let a = point(low, &between[0], index)?;
    let b = point(low, &between[1], index)?;
    let mut d: HashMap<usize, f64> = a.into_iter().collect();
    for (j, v) in b {
        *d.entry(j).or_default() -= v;
    }
    Ok(d.into_iter().filter(|&(_, v)| v != 0.0).collect())
}

/// The constant coefficients of a point linear in the coordinates (inputs may add to it).
fn point(
    low: &mut Lowering,
    p: &Expression,
    index: &HashMap<Leaf, usize>,
) -> Result<Vec<(usize, f64)>, String> {
    let x = low.expr(p);
    let present: Vec<Leaf> = low
        .pool
        .leaves(&[x])
        .into_iter()
        .filter(|l| index.contains_key(l))
        .collect();
    match low.pool.degree(x, &present) {
        Ok(d) if d <= 1 => {}
        _ => {
            return Err(format!(
                "its point `{}` is not linear in the coordinates",
                p.text
            ));
        }
    }
    let mut out = Vec::with_capacity(present.len());
    for leaf in present {
        let d = low.pool.diff(x, leaf);
        let v = evaluate(low, d).ok_or_else(|| {
            format!(
                "the coefficient of a coordinate in `{}` is not constant",
                p.text
            )
        })?;
        out.push((index[&leaf], v));
    }
    Ok(out)
}
