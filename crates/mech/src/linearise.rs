//! Linearisation about an operating point.
//!
//! A nonlinear residual r(q, q', q'', u, t) = 0 is expanded to first order about a state
//! (q*, q*') with the inputs and t held at zero, and about the accelerations q*'' that the
//! equations themselves give there (r(q*, q*', q*'') = 0): r ≈ M δq'' + C δq' + K δq with M, C,
//! K the partial derivatives at (q*, q*', q*''). These are the Jacobians of the first-order
//! system y' = f(y) at that state (∂a/∂q = −M⁻¹K, ∂a/∂q' = −M⁻¹C), also when M depends on q:
//! taking q'' = 0 instead, as if every state were at rest, gives K the wrong terms
//! ∂(M(q)·q'')/∂q away from equilibrium. The default operating point is the model's initial
//! state; `at` moves coordinates (`theta`) and rates (`theta'`). At an equilibrium q*'' = 0 and
//! [`Linearised::static_residual`] (r at q'' = 0) vanishes; otherwise it says how far off the
//! point is.

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf};

use crate::assemble::{EvaluationError, InputColumns, NumericMatrices, NumericMatrix};
use crate::equations::Equations;
use crate::equilibrium::EquilibriumError;

/// Why a model cannot be linearised about a point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LineariseError {
    /// A name in the operating point that is neither a coordinate nor a coordinate's rate.
    #[error(
        "`{name}` is not a coordinate or a coordinate's rate; the coordinates are {} (a rate is written `{}'`)",
        .coordinates.join(", "),
        .coordinates.first().map_or("x", String::as_str)
    )]
    UnknownCoordinate {
        /// The name given.
        name: String,
        /// The model's coordinates.
        coordinates: Vec<String>,
    },
    /// A residual or one of its derivatives has no finite value at the point.
    #[error("{0}")]
    Evaluation(#[from] EvaluationError),
    /// The derivative of a residual with respect to an input has no finite value at the point.
    #[error("input `{input}`: {source}")]
    Input {
        /// The input.
        input: String,
        /// The derivative that failed.
        #[source]
        source: EvaluationError,
    },
    /// The operating point asked for is the static equilibrium, and there is none.
    #[error("{0}")]
    Equilibrium(#[from] EquilibriumError),
}

/// Matrix entries as (row, column, value).
pub(crate) type Triplets = Vec<(usize, usize, f64)>;

/// The result of a linearisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearised {
    /// The operating point: (coordinate, value, rate), in coordinate order.
    pub at: Vec<(String, f64, f64)>,
    /// M, C, K at the operating point.
    pub matrices: NumericMatrices,
    /// The residuals at the operating point with q'' = 0 (zero at an equilibrium).
    pub static_residual: Vec<f64>,
    /// The accelerations q*'' the equations give at the operating point, in coordinate order,
    /// about which the matrices were taken: zero at an equilibrium (and for massless
    /// coordinates, whose equations hold no q''); `None` when they could not be solved for
    /// (M singular on the coordinates with mass, or more than `ACCELERATION_LIMIT`
    /// coordinates), and the matrices are then taken at q'' = 0.
    pub accelerations: Option<Vec<f64>>,
    /// How each input enters the linearised equations, F = Σ B_k u⁽ᵏ⁾ with
    /// B_k = −∂r/∂u⁽ᵏ⁾ at the point (the same columns a linear model's forcing gives).
    pub inputs: Vec<InputColumns>,
    /// How the point was chosen (given, or the static equilibrium).
    pub chosen: crate::Chosen,
}

/// The most coordinates for which the operating point's accelerations are solved (one dense
/// factorisation of M).
pub const ACCELERATION_LIMIT: usize = 2000;

impl Equations {
    /// Linearises about the initial state, with the coordinates named in `at` moved to the
    /// values given (`--at theta=0.1`). Unknown names are an error naming the coordinates.
    pub fn linearise(&mut self, at: &[(String, f64)]) -> Result<Linearised, LineariseError> {
        for (name, _) in at {
            let coordinate = name.strip_suffix('\'').unwrap_or(name);
            if !self.coordinates.iter().any(|c| c == coordinate) {
                return Err(LineariseError::UnknownCoordinate {
                    name: name.clone(),
                    coordinates: self.coordinates.clone(),
                });
            }
        }
        let n = self.coordinates.len();
        let point = self.operating_point(at);
        let mut values = self.point_values(&point);
        let mut rows: [Vec<Vec<(usize, f64)>>; 3] = [
            vec![Vec::new(); n],
            vec![Vec::new(); n],
            vec![Vec::new(); n],
        ];
        let mut static_residual = Vec::with_capacity(n);
        let residuals: Vec<(usize, Expr)> =
            self.residuals.clone().into_iter().enumerate().collect();
        for &(_, r) in &residuals {
            static_residual.push(self.at_point(r, &values)?);
        }
        let index = self.jacobian_index();
        let accelerations = if static_residual.iter().all(|&r| r == 0.0) {
            Some(vec![0.0; n])
        } else {
            self.solve_accelerations(&residuals, &mut values, &index)?
        };
        let entries = self.jacobian_entries(&residuals, &values, &index)?;
        let inputs = self.input_columns_at(&residuals, &values)?;
        for (which, list) in entries.into_iter().enumerate() {
            for (i, j, v) in list {
                rows[which][i].push((j, v));
            }
        }
        let [m, c, k] = rows.map(|rows| NumericMatrix { n, rows });
        Ok(Linearised {
            at: point,
            matrices: NumericMatrices { m, c, k },
            static_residual,
            accelerations,
            inputs,
            chosen: crate::Chosen::Given,
        })
    }

    /// −∂r/∂u, −∂r/∂u', −∂r/∂u'' of every input at the point in `values`.
    fn input_columns_at(
        &mut self,
        residuals: &[(usize, Expr)],
        values: &HashMap<Leaf, f64>,
    ) -> Result<Vec<InputColumns>, LineariseError> {
        let n = self.coordinates.len();
        let mut out = Vec::new();
        for name in self.inputs.clone() {
            let mut columns: [Vec<f64>; 3] = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            for (order, column) in columns.iter_mut().enumerate() {
                let leaf = self.pool.sym_leaf(&name, order as u8);
                for &(i, r) in residuals {
                    if !self.pool.leaves(&[r]).contains(&leaf) {
                        continue;
                    }
                    let d = self.pool.diff(r, leaf);
                    column[i] -=
                        self.at_point(d, values)
                            .map_err(|source| LineariseError::Input {
                                input: name.clone(),
                                source,
                            })?;
                }
            }
            out.push(InputColumns {
                input: name,
                columns,
            });
        }
        Ok(out)
    }

    /// The accelerations q'' with r(q*, q*', q'') = 0 at the point in `values`, by Newton's
    /// method on the coordinates with mass (one step when r is linear in q'', as energies give),
    /// written into `values`; `None` (and `values` left at q'' = 0) when M is singular on them
    /// or the model is too large for the dense solve.
    fn solve_accelerations(
        &mut self,
        residuals: &[(usize, Expr)],
        values: &mut HashMap<Leaf, f64>,
        index: &HashMap<Leaf, (usize, usize)>,
    ) -> Result<Option<Vec<f64>>, EvaluationError> {
        let n = self.coordinates.len();
        if n > ACCELERATION_LIMIT {
            return Ok(None);
        }
        let leaves = self.coordinate_leaves(2);
        let mut a = vec![0.0; n];
        for _ in 0..20 {
            let [m, _, _] = self.jacobian_entries(residuals, values, index)?;
            let mut dense = vec![vec![0.0; n]; n];
            for (i, j, v) in m {
                dense[i][j] += v;
            }
            let massive: Vec<usize> = (0..n)
                .filter(|&i| dense[i].iter().any(|&v| v != 0.0))
                .collect();
            let mut r = Vec::with_capacity(massive.len());
            for &i in &massive {
                r.push(self.at_point(residuals[i].1, values)?);
            }
            let scale = r.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            if scale == 0.0 {
                break;
            }
            let block: Vec<Vec<f64>> = massive
                .iter()
                .map(|&i| massive.iter().map(|&j| dense[i][j]).collect())
                .collect();
            let Some(step) = solve_dense(block, r) else {
                for leaf in &leaves {
                    values.insert(*leaf, 0.0);
                }
                return Ok(None);
            };
            let mut biggest = 0.0f64;
            for (&i, d) in massive.iter().zip(&step) {
                a[i] -= d;
                biggest = biggest.max(d.abs());
                values.insert(leaves[i], a[i]);
            }
            if biggest <= 1e-14 * a.iter().fold(1e-300f64, |s, v| s.max(v.abs())) {
                break;
            }
        }
        Ok(Some(a))
    }

    /// The initial state with the coordinates (`x`) and rates (`x'`) named in `at` moved
    /// (names already checked).
    pub(crate) fn operating_point(&self, at: &[(String, f64)]) -> Vec<(String, f64, f64)> {
        self.coordinates
            .iter()
            .zip(&self.initial)
            .map(|(c, &(q0, v0))| {
                let given = |name: &str| at.iter().find(|(n, _)| n == name).map(|&(_, v)| v);
                let q = given(c).unwrap_or(q0);
                let v = given(&format!("{c}'")).unwrap_or(v0);
                (c.clone(), q, v)
            })
            .collect()
    }

    /// The values of q and q' at an operating point, by leaf.
    pub(crate) fn point_values(&mut self, point: &[(String, f64, f64)]) -> HashMap<Leaf, f64> {
        let mut values: HashMap<Leaf, f64> = HashMap::new();
        for (c, q, v) in point {
            values.insert(self.pool.sym_leaf(c, 0), *q);
            values.insert(self.pool.sym_leaf(c, 1), *v);
        }
        values
    }

    /// Each coordinate's leaves q'', q' and q, mapped to (matrix: 0 = M, 1 = C, 2 = K, column).
    pub(crate) fn jacobian_index(&mut self) -> HashMap<Leaf, (usize, usize)> {
        let leaves = [
            self.coordinate_leaves(2),
            self.coordinate_leaves(1),
            self.coordinate_leaves(0),
        ];
        leaves
            .iter()
            .enumerate()
            .flat_map(|(which, list)| list.iter().enumerate().map(move |(j, &l)| (l, (which, j))))
            .collect()
    }

    /// The nonzero partial derivatives of residual pieces (row, expression) with respect to
    /// q'', q' and q at a point, as (row, column, value) triplets for M, C and K (`index` from
    /// [`jacobian_index`](Self::jacobian_index)). Pieces with the same row add up.
    pub(crate) fn jacobian_entries(
        &mut self,
        pieces: &[(usize, Expr)],
        values: &HashMap<Leaf, f64>,
        index: &HashMap<Leaf, (usize, usize)>,
    ) -> Result<[Triplets; 3], EvaluationError> {
        let mut out: [Triplets; 3] = Default::default();
        for &(i, r) in pieces {
            // Only the coordinates the piece contains: a spring in a long chain touches two.
            let mut present: Vec<(Leaf, usize, usize)> = self
                .pool
                .leaves(&[r])
                .into_iter()
                .filter_map(|l| index.get(&l).map(|&(which, j)| (l, which, j)))
                .collect();
            present.sort_by_key(|&(_, which, j)| (which, j));
            for (leaf, which, j) in present {
                let d = self.pool.diff(r, leaf);
                if self.pool.is_num(d, 0.0) {
                    continue;
                }
                let v = self.at_point(d, values)?;
                if v != 0.0 {
                    out[which].push((i, j, v));
                }
            }
        }
        Ok(out)
    }

    /// The value of `e` with parameters, the given leaves, and everything else (inputs, t, q'')
    /// at zero.
    pub(crate) fn at_point(
        &self,
        e: Expr,
        values: &HashMap<Leaf, f64>,
    ) -> Result<f64, EvaluationError> {
        let lookup = |leaf: Leaf| {
            if let Some(&v) = values.get(&leaf) {
                return Some(v);
            }
            match leaf {
                Leaf::Sym(n, 0) => self.parameter(self.pool.name_str(n)).or(Some(0.0)),
                _ => Some(0.0),
            }
        };
        self.pool
            .eval(e, &lookup)
            .map_err(|source| EvaluationError {
                expression: self.pool.to_text(source.node),
                source,
            })
    }
}

/// One step of Gaussian elimination: row k (the pivot row) subtracted from every row below it
/// so that column k is zero there, in `a` and `b` alike.
pub(crate) fn eliminate_below(a: &mut [Vec<f64>], b: &mut [f64], k: usize) {
    for i in k + 1..b.len() {
        let f = a[i][k] / a[k][k];
        if f != 0.0 {
            let (above, below) = a.split_at_mut(i);
            for (x, p) in below[0][k..].iter_mut().zip(&above[k][k..]) {
                *x -= f * p;
            }
            b[i] -= f * b[k];
        }
    }
}

/// x with A·x = b by Gaussian elimination with partial pivoting; `None` when A is singular to
/// working precision (a pivot below 1e-13 of the largest entry).
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let biggest = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(biggest > 0.0 && biggest.is_finite()) {
        return None;
    }
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k].abs() <= 1e-13 * biggest {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        eliminate_below(&mut a, &mut b, k);
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {

    #[test]
    fn pendulum_linearises_to_g_over_l() {
        let src = "sulky: 1\nunits: none\nparameters: {m: 2, l: 0.5, g: 9.81}\ncoordinates: {theta: {initial: 0}}\nlagrangian:\n  kinetic: 1/2*m*l^2*theta'^2\n  potential: -m*g*l*cos(theta)\n";
        let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
        let mut eq = crate::derive(&model).unwrap();
        // About the bottom: M = m l², K = m g l cos 0; about theta = 0.3: K = m g l cos 0.3 and
        // a static residual m g l sin 0.3 (not an equilibrium).
        let lin = eq.linearise(&[]).unwrap();
        assert!((lin.matrices.m.dense()[(0, 0)] - 2.0 * 0.25).abs() < 1e-15);
        assert!((lin.matrices.k.dense()[(0, 0)] - 2.0 * 9.81 * 0.5).abs() < 1e-12);
        assert!(lin.static_residual[0].abs() < 1e-15);
        let lin = eq.linearise(&[("theta".to_string(), 0.3)]).unwrap();
        assert!((lin.matrices.k.dense()[(0, 0)] - 2.0 * 9.81 * 0.5 * 0.3f64.cos()).abs() < 1e-12);
        assert!((lin.static_residual[0] - 2.0 * 9.81 * 0.5 * 0.3f64.sin()).abs() < 1e-12);
        assert!(
            eq.linearise(&[("phi".to_string(), 1.0)])
                .unwrap_err()
                .to_string()
                .contains("not a coordinate")
        );
    }

    #[test]
    fn linearisation_errors_name_the_point_the_expression_and_the_input() {
        use super::LineariseError;
        let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 3}\ncoordinates: {x: {initial: 0}}\ninputs: {u: sin(t)}\nlagrangian:\n  kinetic: 1/2*m*x'^2\n  potential: 1/2*k*x^2 - x*sqrt(u - 1)\n";
        let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
        let mut eq = crate::derive(&model).unwrap();
        let e = eq.linearise(&[("y'".to_string(), 1.0)]).unwrap_err();
        assert!(
            matches!(&e, LineariseError::UnknownCoordinate { name, coordinates } if name == "y'" && coordinates == &["x"]),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "`y'` is not a coordinate or a coordinate's rate; the coordinates are x (a rate is written `x'`)"
        );
        // sqrt(u − 1) at u = 0 has no value: the static residual fails, naming the expression.
        let e = eq.linearise(&[]).unwrap_err();
        assert!(
            matches!(&e, LineariseError::Evaluation(inner) if inner.expression.contains("sqrt")),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("`sqrt("), "{e}");
        let e = eq
            .linearise_at(&crate::OperatingPoint::Equilibrium(Vec::new()))
            .unwrap_err();
        assert!(matches!(e, LineariseError::Equilibrium(_)), "{e:?}");
    }

    #[test]
    fn component_shares_name_the_unknown_coordinate() {
        use crate::ComponentsError;
        let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 3}\ncoordinates: {x: {initial: 0}, y: {initial: 0}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: mass, name: other, coordinate: y, value: m}\n  - {type: spring, name: link, between: [x, y], stiffness: k}\n";
        let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
        let e = crate::component_matrices(&model, &[("z'".to_string(), 1.0)], None).unwrap_err();
        assert!(
            matches!(&e, ComponentsError::UnknownCoordinate { name, coordinates } if name == "z'" && coordinates == &["x", "y"]),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "`z'` is not a coordinate; the coordinates are x, y"
        );
    }

    #[test]
    fn numeric_matrices_and_input_columns_name_what_is_not_constant() {
        use crate::{InputError, NumericError};
        // Nonlinear: no numeric M, C, K.
        let pendulum = "sulky: 1\nunits: none\nparameters: {m: 2, l: 0.5, g: 9.81}\ncoordinates: {theta: {initial: 0}}\nlagrangian:\n  kinetic: 1/2*m*l^2*theta'^2\n  potential: -m*g*l*cos(theta)\n";
        let model = sulky_model::load_str(pendulum, "p.yaml", &[]).unwrap();
        let mut eq = crate::derive(&model).unwrap();
        let a = eq.assemble();
        let e = eq.numeric(&a).unwrap_err();
        assert!(matches!(e, NumericError::NotLinear));
        assert_eq!(
            e.to_string(),
            "the equations are not linear in the coordinates"
        );
        // A stiffness that divides by zero, and an input whose coefficient depends on time.
        let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 0}\ncoordinates: {x: {initial: 0}}\ninputs: {u: sin(t)}\nequations:\n  x: m*x'' + 1/k*x = t*u\n";
        let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
        let mut eq = crate::derive(&model).unwrap();
        let a = eq.assemble();
        let e = eq.numeric(&a).unwrap_err();
        assert!(
            matches!(&e, NumericError::Entry(inner) if inner.expression.contains('k')),
            "{e:?}"
        );
        assert!(e.to_string().contains("`: "), "{e}");
        let e = eq.input_matrices(&a).unwrap_err();
        assert!(
            matches!(&e, InputError { input, .. } if input == "u"),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("input `u` does not enter linearly with constant coefficients: `"),
            "{e}"
        );
    }
}
