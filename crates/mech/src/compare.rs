//! Are two models the same equations of motion?
//!
//! Equations can be scaled, rearranged or written in another formulation and still describe
//! the same motion, so residuals are not compared. What is compared is the motion itself: the
//! solved accelerations q'' = a(q, q', u, u', u'', t), at random states, and where they differ,
//! their sensitivities ∂a_i/∂v to each coordinate, rate, input and t. By the implicit function
//! theorem on r(q, q', a, ...) = 0, ∂a/∂v = −M⁻¹ ∂r/∂v evaluated at q'' = a, which is exact and
//! needs only the symbolic derivatives of the residuals. A differing sensitivity names the term
//! in the user's symbols: "in the equation of x2, the coefficient of theta is −R·k/m in A and 0
//! in B".

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf};

use crate::equations::Equations;

/// The largest model `compare` solves densely.
pub const MAX_COORDINATES: usize = 500;

/// How many random states are compared.
pub const STATES: usize = 24;

/// One variable the accelerations depend on: a coordinate (order 0 or 1), an input (order 0 to
/// 2) or the time.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Variable {
    /// Its name (`t` for the time).
    pub name: String,
    /// Its time-derivative order.
    pub order: u8,
}

impl Variable {
    /// As written in expressions: `x`, `x'`, `t`.
    pub fn text(&self) -> String {
        format!("{}{}", self.name, "'".repeat(self.order as usize))
    }
}

/// What the numbers of a [`Difference`] are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// The coefficient ∂r/∂variable in each model's equation of the coordinate, B's equation
    /// scaled to A's (the factor under which most of their coefficients agree).
    Coefficient,
    /// The effect on the acceleration, ∂q''/∂variable = −M⁻¹ ∂r/∂v (when the equations are
    /// combinations of each other's rows and cannot be matched term by term).
    Effect,
}

/// A term that differs between the two models.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    /// The coordinate whose equation (or acceleration) differs.
    pub coordinate: String,
    /// The variable whose coefficient differs: a coordinate, rate or acceleration (`x''`, an
    /// inertial term), an input, `t`, or `1` for the constant term (gravity, constant loads).
    pub variable: Variable,
    /// Model A's and model B's number, at the first state where they differ (see `measure`).
    pub values: [f64; 2],
    /// The term of each model's residual, ∂r/∂variable, as text (`0` when absent).
    pub terms: [String; 2],
    /// What `values` are.
    pub measure: Measure,
}

/// The outcome of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Whether the accelerations agree at every state.
    pub equivalent: bool,
    /// How many states were compared.
    pub states: usize,
    /// The largest relative difference of accelerations seen.
    pub max_difference: f64,
    /// The differing terms (empty when equivalent).
    pub differences: Vec<Difference>,
    /// Whether the equations were compared row by row (a mass matrix is singular, so there are
    /// no accelerations to compare); `values` are then residual coefficients, B's row scaled to
    /// A's.
    pub row_by_row: bool,
    /// Whether, row by row, B's equations are combinations of A's (B = T·A with T invertible at
    /// every state, as when one model adds an equation to another) rather than multiples.
    pub rows_combined: bool,
}

/// Why two models cannot be compared.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// The coordinates are not the same set of names.
    #[error("the models have different coordinates: {only_a:?} only in A, {only_b:?} only in B")]
    Coordinates {
        /// Names only in A.
        only_a: Vec<String>,
        /// Names only in B.
        only_b: Vec<String>,
    },
    /// Too many coordinates for a dense comparison.
    #[error(
        "compare solves densely and supports up to {MAX_COORDINATES} coordinates; these models have {0}"
    )]
    TooLarge(usize),
    /// The mass matrix could not be inverted at a state (massless coordinates).
    #[error(
        "the mass matrix of model {model} is singular at a test state (a massless coordinate?): accelerations are not defined"
    )]
    Singular {
        /// `A` or `B`.
        model: char,
    },
    /// A value could not be computed.
    #[error("model {model}: {message}")]
    Evaluation {
        /// `A` or `B`.
        model: char,
        /// What failed.
        message: String,
    },
}

/// The symbolic pieces of one model needed at every state.
struct Prepared<'a> {
    eq: &'a Equations,
    /// M entries: `mass[i][j]` = ∂r_i/∂q_j'' in A's coordinate order.
    mass: Vec<Vec<Expr>>,
    /// ∂r_i/∂v for each variable.
    sensitivity: HashMap<Variable, Vec<Expr>>,
    /// The q'' leaves in common order.
    accelerations: Vec<Leaf>,
    /// Each residual with every variable and acceleration at zero: its free term (gravity,
    /// constant loads), in common order.
    free: Vec<Expr>,
}

/// Compares the equations of two models.
pub fn compare(a: &mut Equations, b: &mut Equations) -> Result<Comparison, CompareError> {
    let order = a.coordinates.clone();
    let mut only_a: Vec<String> = order
        .iter()
        .filter(|c| !b.coordinates.contains(c))
        .cloned()
        .collect();
    let only_b: Vec<String> = b
        .coordinates
        .iter()
        .filter(|c| !order.contains(c))
        .cloned()
        .collect();
    if !only_a.is_empty() || !only_b.is_empty() {
        only_a.sort();
        return Err(CompareError::Coordinates { only_a, only_b });
    }
    if order.len() > MAX_COORDINATES {
        return Err(CompareError::TooLarge(order.len()));
    }
    let variables = variables(a, b);
    let pa = prepare(a, &order, &variables);
    let pb = prepare(b, &order, &variables);
    let mut rng = SplitMix(0x5eed_cafe);
    let mut result = Comparison {
        equivalent: true,
        states: STATES,
        max_difference: 0.0,
        differences: Vec::new(),
        row_by_row: false,
        rows_combined: false,
    };
    for _ in 0..STATES {
        let state: HashMap<Variable, f64> = variables
            .iter()
            .map(|v| (v.clone(), rng.uniform(-1.0, 1.0)))
            .collect();
        let solved = accelerations(&pa, &order, &state, 'A')
            .and_then(|a| Ok((a, accelerations(&pb, &order, &state, 'B')?)));
        let (acc_a, acc_b) = match solved {
            Ok(pair) => pair,
            // Massless coordinates: accelerations are not defined; compare the equations row by
            // row instead, each up to a factor.
            Err(CompareError::Singular { .. }) => return rows(&pa, &pb, &order, &variables),
            Err(e) => return Err(e),
        };
        let first = result.equivalent;
        for (i, (x, y)) in acc_a.iter().zip(&acc_b).enumerate() {
            let d = (x - y).abs() / (1.0 + x.abs().max(y.abs()));
            result.max_difference = result.max_difference.max(d);
            if d > 1e-9 && first {
                // Explain every equation that differs at the first state where any does: term
                // by term when the two equations match up to a factor but for a few terms,
                // else by the terms' effects on the acceleration (rows combined differently).
                result.equivalent = false;
                let by_effect = differences(&pa, &pb, &order, &state, (&acc_a, &acc_b), i)?;
                let (by_term, _) = row_differences(&pa, &pb, &order, &variables, &state, i)?;
                let terms_explain = !by_term.is_empty()
                    && (by_effect.is_empty() || by_term.len() <= by_effect.len());
                result
                    .differences
                    .extend(if terms_explain { by_term } else { by_effect });
            }
        }
    }
    Ok(result)
}

/// Every coordinate (order 0, 1), input (0, 1, 2) and t that appears in either model.
fn variables(a: &Equations, b: &Equations) -> Vec<Variable> {
    let mut out: Vec<Variable> = Vec::new();
    for eq in [a, b] {
        for leaf in eq.pool.leaves(&eq.residuals) {
            let v = match leaf {
                Leaf::Sym(n, order) => Variable {
                    name: eq.pool.name_str(n).to_string(),
                    order,
                },
                Leaf::Time => Variable {
                    name: "t".to_string(),
                    order: 0,
                },
            };
            let is_acceleration = v.order == 2 && eq.coordinates.contains(&v.name);
            let is_parameter = v.order == 0 && eq.parameter(&v.name).is_some();
            if !is_acceleration && !is_parameter && !out.contains(&v) {
                out.push(v);
            }
        }
    }
    out.sort();
    out
}

fn leaf_of(eq: &mut Equations, v: &Variable) -> Leaf {
    if v.name == "t" && v.order == 0 {
        Leaf::Time
    } else {
        eq.pool.sym_leaf(&v.name, v.order)
    }
}

fn prepare<'a>(eq: &'a mut Equations, order: &[String], variables: &[Variable]) -> Prepared<'a> {
    let row_of: Vec<usize> = order
        .iter()
        .filter_map(|c| eq.coordinates.iter().position(|x| x == c))
        .collect();
    let accelerations: Vec<Leaf> = order.iter().map(|c| eq.pool.sym_leaf(c, 2)).collect();
    let residuals: Vec<Expr> = row_of.iter().map(|&r| eq.residuals[r]).collect();
    let mass = residuals
        .iter()
        .map(|&r| eq.pool.gradient(r, &accelerations))
        .collect();
    let mut sensitivity = HashMap::new();
    for v in variables {
        let leaf = leaf_of(eq, v);
        let column: Vec<Expr> = residuals
            .iter()
            .map(|&r| eq.pool.gradient(r, &[leaf])[0])
            .collect();
        sensitivity.insert(v.clone(), column);
    }
    let mut all: Vec<Leaf> = accelerations.clone();
    all.extend(variables.iter().map(|v| leaf_of(eq, v)));
    let free = residuals
        .iter()
        .map(|&r| eq.pool.at_zero(r, &all))
        .collect();
    let eq: &'a Equations = eq;
    Prepared {
        eq,
        free,
        mass,
        sensitivity,
        accelerations,
    }
}

/// Evaluates `e` of model `p` at `state`, with q'' from `acc` (zeros when absent).
fn value(
    p: &Prepared,
    e: Expr,
    state: &HashMap<Variable, f64>,
    acc: Option<&[f64]>,
    model: char,
) -> Result<f64, CompareError> {
    let eq = p.eq;
    let lookup = |leaf: Leaf| -> Option<f64> {
        if let Some(i) = p.accelerations.iter().position(|&l| l == leaf) {
            return Some(acc.map_or(0.0, |a| a[i]));
        }
        let v = match leaf {
            Leaf::Sym(n, order) => {
                let name = eq.pool.name_str(n);
                if order == 0
                    && let Some(value) = eq.parameter(name)
                {
                    return Some(value);
                }
                Variable {
                    name: name.to_string(),
                    order,
                }
            }
            Leaf::Time => Variable {
                name: "t".to_string(),
                order: 0,
            },
        };
        // A rate or input that only the other model uses has no effect here.
        Some(state.get(&v).copied().unwrap_or(0.0))
    };
    eq.pool
        .eval(e, &lookup)
        .map_err(|err| CompareError::Evaluation {
            model,
            message: format!("`{}`: {err}", eq.pool.to_text(err.node)),
        })
}

fn mass_matrix(
    p: &Prepared,
    state: &HashMap<Variable, f64>,
    model: char,
) -> Result<Vec<Vec<f64>>, CompareError> {
    p.mass
        .iter()
        .map(|row| {
            row.iter()
                .map(|&e| value(p, e, state, None, model))
                .collect()
        })
        .collect()
}

/// q'' = −M⁻¹ r(q'' = 0).
fn accelerations(
    p: &Prepared,
    order: &[String],
    state: &HashMap<Variable, f64>,
    model: char,
) -> Result<Vec<f64>, CompareError> {
    let m = mass_matrix(p, state, model)?;
    let row_of: Vec<usize> = order
        .iter()
        .filter_map(|c| p.eq.coordinates.iter().position(|x| x == c))
        .collect();
    let mut rhs = Vec::with_capacity(order.len());
    for &r in &row_of {
        rhs.push(-value(p, p.eq.residuals[r], state, None, model)?);
    }
    solve(m, rhs).ok_or(CompareError::Singular { model })
}

/// The sensitivities of acceleration `i` that differ between the models.
fn differences(
    pa: &Prepared,
    pb: &Prepared,
    order: &[String],
    state: &HashMap<Variable, f64>,
    acc: (&[f64], &[f64]),
    i: usize,
) -> Result<Vec<Difference>, CompareError> {
    let ma = mass_matrix(pa, state, 'A')?;
    let mb = mass_matrix(pb, state, 'B')?;
    let mut out = Vec::new();
    let mut vars: Vec<&Variable> = pa.sensitivity.keys().collect();
    vars.sort();
    for v in vars {
        let column = |p: &Prepared,
                      acc: &[f64],
                      m: &[Vec<f64>],
                      model: char|
         -> Result<(f64, String), CompareError> {
            let exprs = &p.sensitivity[v];
            let rhs: Vec<f64> = exprs
                .iter()
                .map(|&e| value(p, e, state, Some(acc), model).map(|x| -x))
                .collect::<Result<_, _>>()?;
            let da = solve(m.to_vec(), rhs).ok_or(CompareError::Singular { model })?;
            Ok((da[i], p.eq.pool.to_text(exprs[i])))
        };
        let (va, ta) = column(pa, acc.0, &ma, 'A')?;
        let (vb, tb) = column(pb, acc.1, &mb, 'B')?;
        if (va - vb).abs() > 1e-9 * (1.0 + va.abs().max(vb.abs())) {
            out.push(Difference {
                coordinate: order[i].clone(),
                variable: v.clone(),
                values: [va, vb],
                terms: [ta, tb],
                measure: Measure::Effect,
            });
        }
    }
    // The constant part: the acceleration with every variable at zero (gravity, constant
    // loads), which no sensitivity sees.
    let zero: HashMap<Variable, f64> = HashMap::new();
    let fa = accelerations(pa, order, &zero, 'A')?[i];
    let fb = accelerations(pb, order, &zero, 'B')?[i];
    if (fa - fb).abs() > 1e-9 * (1.0 + fa.abs().max(fb.abs())) {
        out.push(Difference {
            coordinate: order[i].clone(),
            variable: constant(),
            values: [fa, fb],
            terms: [
                pa.eq.pool.to_text(pa.free[i]),
                pb.eq.pool.to_text(pb.free[i]),
            ],
            measure: Measure::Effect,
        });
    }
    Ok(out)
}

/// The variable `1`: the constant term.
fn constant() -> Variable {
    Variable {
        name: "1".to_string(),
        order: 0,
    }
}

/// Compares the equations row by row when accelerations cannot be solved for (a singular mass
/// matrix): row i of A must be a multiple of row i of B in every coefficient, q'' included, at
/// every state. Stricter than comparing motions (it does not allow combining rows), which is
/// what massless coordinates leave.
fn rows(
    pa: &Prepared,
    pb: &Prepared,
    order: &[String],
    variables: &[Variable],
) -> Result<Comparison, CompareError> {
    let mut rng = SplitMix(0x0dd_ba11);
    let mut result = Comparison {
        equivalent: true,
        states: STATES,
        max_difference: 0.0,
        differences: Vec::new(),
        row_by_row: true,
        rows_combined: false,
    };
    for _ in 0..STATES {
        let state: HashMap<Variable, f64> = variables
            .iter()
            .map(|v| (v.clone(), rng.uniform(-1.0, 1.0)))
            .collect();
        for i in 0..order.len() {
            let (found, largest) = row_differences(pa, pb, order, variables, &state, i)?;
            result.max_difference = result.max_difference.max(largest);
            for d in found {
                let known = result
                    .differences
                    .iter()
                    .any(|x| x.coordinate == d.coordinate && x.variable == d.variable);
                if !known {
                    result.equivalent = false;
                    result.differences.push(d);
                }
            }
        }
    }
    if !result.equivalent && combinations(pa, pb, order, variables)? {
        result.equivalent = true;
        result.rows_combined = true;
        result.differences.clear();
    }
    Ok(result)
}

/// Whether B's equations are combinations of A's at every test state: with J the coefficients
/// of each equation (q'', the variables, the free term) at a state, J_B = T·J_A for
/// T = J_B·J_Aᵀ·(J_A·J_Aᵀ)⁻¹, to rounding, and T invertible.
fn combinations(
    pa: &Prepared,
    pb: &Prepared,
    order: &[String],
    variables: &[Variable],
) -> Result<bool, CompareError> {
    let n = order.len();
    let mut rng = SplitMix(0xc0_b1e5);
    let zero: HashMap<Variable, f64> = HashMap::new();
    for _ in 0..STATES {
        let state: HashMap<Variable, f64> = variables
            .iter()
            .map(|v| (v.clone(), rng.uniform(-1.0, 1.0)))
            .collect();
        let coefficients = |p: &Prepared, model: char| -> Result<Vec<Vec<f64>>, CompareError> {
            (0..n)
                .map(|i| {
                    let mut row = Vec::with_capacity(n + variables.len() + 1);
                    for j in 0..n {
                        row.push(value(p, p.mass[i][j], &state, None, model)?);
                    }
                    for v in variables {
                        row.push(value(p, p.sensitivity[v][i], &state, None, model)?);
                    }
                    row.push(value(p, p.free[i], &zero, None, model)?);
                    Ok(row)
                })
                .collect()
        };
        let ja = coefficients(pa, 'A')?;
        let jb = coefficients(pb, 'B')?;
        let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
        let gram: Vec<Vec<f64>> = ja
            .iter()
            .map(|x| ja.iter().map(|y| dot(x, y)).collect())
            .collect();
        // T's row k solves Gram·t = J_A·(J_B row k) (Gram is symmetric).
        let mut t = Vec::with_capacity(n);
        for row_b in &jb {
            let rhs: Vec<f64> = ja.iter().map(|x| dot(x, row_b)).collect();
            match solve(gram.clone(), rhs) {
                Some(x) => t.push(x),
                None => return Ok(false),
            }
        }
        let size = jb.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        for (row_t, row_b) in t.iter().zip(&jb) {
            for (col, &b) in row_b.iter().enumerate() {
                let fit: f64 = row_t.iter().zip(&ja).map(|(w, x)| w * x[col]).sum();
                if (fit - b).abs() > 1e-9 * (1.0 + size) {
                    return Ok(false);
                }
            }
        }
        if solve(t, vec![0.0; n]).is_none() {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The terms of equation `i` that differ between the models at `state`, B's equation scaled to
/// A's by the factor under which the most coefficients agree (so one wrong term does not flip
/// the whole row, and a row written times a constant is not a difference): every q'' (the
/// inertial terms), every variable and the free term. Terms that agree are not listed. Also the
/// largest relative difference seen.
fn row_differences(
    pa: &Prepared,
    pb: &Prepared,
    order: &[String],
    variables: &[Variable],
    state: &HashMap<Variable, f64>,
    i: usize,
) -> Result<(Vec<Difference>, f64), CompareError> {
    let zero: HashMap<Variable, f64> = HashMap::new();
    let mut all: Vec<Variable> = order
        .iter()
        .map(|c| Variable {
            name: c.clone(),
            order: 2,
        })
        .collect();
    all.extend(variables.iter().cloned());
    let mut entries = Vec::with_capacity(all.len() + 1);
    for v in &all {
        let pick = |p: &Prepared, model: char| -> Result<(f64, String), CompareError> {
            let e = match order.iter().position(|c| *c == v.name) {
                Some(j) if v.order == 2 => p.mass[i][j],
                _ => p.sensitivity[v][i],
            };
            Ok((value(p, e, state, None, model)?, p.eq.pool.to_text(e)))
        };
        entries.push((v.clone(), pick(pa, 'A')?, pick(pb, 'B')?));
    }
    let free = |p: &Prepared, model: char| -> Result<(f64, String), CompareError> {
        let e = p.free[i];
        Ok((value(p, e, &zero, None, model)?, p.eq.pool.to_text(e)))
    };
    entries.push((constant(), free(pa, 'A')?, free(pb, 'B')?));
    let size = entries.iter().fold(0.0f64, |m, (_, a, _)| m.max(a.0.abs()));
    let agree = |scale: f64| {
        entries
            .iter()
            .filter(|(_, a, b)| (a.0 - scale * b.0).abs() <= 1e-9 * (1.0 + size))
            .count()
    };
    let scale = entries
        .iter()
        .filter(|(_, a, b)| a.0 != 0.0 && b.0 != 0.0)
        .map(|(_, a, b)| a.0 / b.0)
        .max_by_key(|&r| agree(r))
        .unwrap_or(1.0);
    let mut out = Vec::new();
    let mut largest = 0.0f64;
    for (v, a, b) in entries {
        let d = (a.0 - scale * b.0).abs() / (1.0 + size);
        largest = largest.max(d);
        if d > 1e-9 {
            out.push(Difference {
                coordinate: order[i].clone(),
                variable: v,
                values: [a.0, scale * b.0],
                terms: [a.1, b.1],
                measure: Measure::Coefficient,
            });
        }
    }
    Ok((out, largest))
}

/// Solves `m x = b` by Gaussian elimination with partial pivoting; `None` when singular.
pub fn solve(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        if m[pivot][col].abs() <= 1e-13 * scale.max(f64::MIN_POSITIVE) {
            return None;
        }
        m.swap(col, pivot);
        b.swap(col, pivot);
        let (top, rest) = m.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for (offset, row) in rest.iter_mut().enumerate() {
            let f = row[col] / pivot_row[col];
            if f != 0.0 {
                for (x, &p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
                b[col + 1 + offset] -= f * b[col];
            }
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| m[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / m[row][row];
    }
    Some(x)
}

/// A small deterministic generator (SplitMix64), so comparisons are reproducible.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::solve;

    #[test]
    fn solves_and_detects_singular_systems() {
        let x = solve(vec![vec![2.0, 1.0], vec![1.0, 3.0]], vec![3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-15 && (x[1] - 1.4).abs() < 1e-15);
        assert!(solve(vec![vec![1.0, 2.0], vec![2.0, 4.0]], vec![1.0, 2.0]).is_none());
        assert!(solve(vec![vec![0.0, 0.0], vec![0.0, 1.0]], vec![0.0, 1.0]).is_none());
    }
}
