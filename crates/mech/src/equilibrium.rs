//! Static equilibrium: the positions q* at which the model stays at rest, r(q*, 0, 0) = 0 with
//! the rates and accelerations zero and, as in [`linearise`](crate::Linearised), the time and the
//! inputs at zero.
//!
//! Newton's method on the static residual from a starting point (the model's initial positions,
//! some moved): the tangent stiffness K(q) = ∂r/∂q is factored with complete pivoting, so that a
//! direction in which nothing holds the model (a free mass, a rigid-body motion) shows as a zero
//! pivot. Along such a direction a static force that does not vanish means there is no
//! equilibrium (the model accelerates, and the error says which coordinates and how hard); one
//! that vanishes means the equilibrium is not unique, and those coordinates keep their starting
//! values. A linear model converges in one step (K is constant); a nonlinear one with a
//! backtracking line search on the largest residual.

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf};

use crate::equations::Equations;
use crate::linearise::{ACCELERATION_LIMIT, LineariseError, Linearised};

/// A static equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// Each coordinate's value at the equilibrium, in coordinate order.
    pub positions: Vec<(String, f64)>,
    /// Where Newton's method started (the initial positions, with those given moved).
    pub start: Vec<(String, f64)>,
    /// Newton steps taken (0 when the start is already an equilibrium).
    pub iterations: usize,
    /// The largest static residual left (in the unit of each equation: N, N·m, …).
    pub residual: f64,
    /// Coordinates that nothing holds (any value balances): kept at their starting values.
    pub free: Vec<String>,
    /// Whether the stiffness at the equilibrium is positive definite (its symmetric part): a
    /// conservative model rests there stably; `false` for the top of an inverted pendulum.
    pub stiff: bool,
}

/// Why no equilibrium was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// A constant force acts along a direction nothing holds.
    #[error(
        "{}",
        match switch {
            None => format!("the model has no static equilibrium: nothing holds {motion} against a static force of {force} along it, so it accelerates from any position"),
            Some(switch) => format!("no static equilibrium found from the starting point: there nothing holds {motion} against a static force of {force} along it; but the equations change formula at {switch}, and past that switch something may hold it: start the search there"),
        }
    )]
    Unbalanced {
        /// The free motion, such as `x` or `x1 and x2 together`.
        motion: String,
        /// The net static force along it (in the first coordinate's equation unit).
        force: String,
        /// The coordinates of the free motion and their shares of it.
        coordinates: Vec<(String, f64)>,
        /// A switch of the equations (`x = 0` for a one-sided spring `min(x, 0)`) in a free coordinate:
        /// the motion is free only on this side of it, so an equilibrium may lie beyond.
        switch: Option<String>,
    },
    /// Newton's method did not converge.
    #[error(
        "no static equilibrium found from the starting point: after {iterations} Newton steps the largest static residual is {residual} (in the equation of {worst})"
    )]
    NotConverged {
        /// Steps taken.
        iterations: usize,
        /// The largest residual left, and its coordinate's equation.
        residual: f64,
        /// The coordinate whose equation has it.
        worst: String,
    },
    /// More coordinates than the dense solve takes.
    #[error(
        "the static equilibrium is solved densely, for at most {limit} coordinates; this model has {n}"
    )]
    TooLarge {
        /// The model's coordinates.
        n: usize,
        /// The most the solve takes.
        limit: usize,
    },
    /// A starting value names no coordinate.
    #[error("`{name}` is not a coordinate; the coordinates are {coordinates}")]
    UnknownCoordinate {
        /// The name given.
        name: String,
        /// The model's coordinates, listed.
        coordinates: String,
    },
    /// The residual or its derivative cannot be evaluated at a point.
    #[error("the static residual cannot be evaluated at {at}: {why}")]
    Evaluation {
        /// The positions, as `x = 1, y = 2`.
        at: String,
        /// What failed.
        why: String,
    },
}

/// Where a nonlinear model is linearised.
#[derive(Clone, Debug, PartialEq)]
pub enum OperatingPoint {
    /// The static equilibrium found from the initial positions, or the initial state when none
    /// is found (or the model has more than [`DEFAULT_SEARCH_LIMIT`] coordinates).
    Default,
    /// The static equilibrium found from the initial positions with these moved; an error when
    /// there is none.
    Equilibrium(Vec<(String, f64)>),
    /// The initial state with these coordinates (`x`) and rates (`x'`) moved.
    Given(Vec<(String, f64)>),
}

/// How the operating point of a linearisation was chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum Chosen {
    /// Given: the initial state, with any coordinates or rates moved.
    Given,
    /// The static equilibrium (rates zero).
    Equilibrium,
    /// The initial state, because no static equilibrium was found (why).
    NoEquilibrium(String),
}

/// The most coordinates for which [`OperatingPoint::Default`] searches for an equilibrium (each
/// Newton step is a dense factorisation).
pub const DEFAULT_SEARCH_LIMIT: usize = 500;

/// Newton steps before giving up.
const MAX_STEPS: usize = 60;

impl Equations {
    /// The static equilibrium nearest (in Newton's sense) the initial positions with those named
    /// in `start` moved (`theta = 0.1`; rates do not enter: the model is at rest).
    pub fn equilibrium(
        &mut self,
        start: &[(String, f64)],
    ) -> Result<Equilibrium, EquilibriumError> {
        let n = self.coordinates.len();
        for (name, _) in start {
            if !self.coordinates.contains(name) {
                return Err(EquilibriumError::UnknownCoordinate {
                    name: name.clone(),
                    coordinates: self.coordinates.join(", "),
                });
            }
        }
        if n > ACCELERATION_LIMIT {
            return Err(EquilibriumError::TooLarge {
                n,
                limit: ACCELERATION_LIMIT,
            });
        }
        let mut q: Vec<f64> = self
            .coordinates
            .iter()
            .zip(&self.initial)
            .map(|(c, &(q0, _))| start.iter().find(|(s, _)| s == c).map_or(q0, |&(_, v)| v))
            .collect();
        let names = self.coordinates.clone();
        let named = |q: &[f64]| -> Vec<(String, f64)> {
            names.iter().cloned().zip(q.iter().copied()).collect()
        };
        let start_point = named(&q);
        let residuals: Vec<(usize, Expr)> =
            self.residuals.clone().into_iter().enumerate().collect();
        let leaves = self.coordinate_leaves(0);
        // Only ∂r/∂q: the rates and accelerations are zero and stay so.
        let index: HashMap<Leaf, (usize, usize)> = self
            .jacobian_index()
            .into_iter()
            .filter(|(_, (which, _))| *which == 2)
            .collect();
        let mut r = self.static_residual(&residuals, &leaves, &q)?;
        let mut iterations = 0;
        let mut free = Vec::new();
        let mut k = self.stiffness(&residuals, &leaves, &q, &index)?;
        // What counts as zero: the residual's size at the start or the stiffness forces of the
        // positions, whichever is larger (an equation in N is judged against newtons).
        let scale = norm(&r)
            .max(norm_matrix(&k) * norm(&q))
            .max(f64::MIN_POSITIVE);
        let converged = |r: &[f64]| norm(r) <= 1e-11 * scale;
        while !converged(&r) {
            if iterations == MAX_STEPS {
                return Err(self.not_converged(iterations, &r));
            }
            let minus_r: Vec<f64> = r.iter().map(|v| -v).collect();
            let solved = solve_complete_pivoting(&k, &minus_r);
            if solved.inconsistency > 1e-9 * scale {
                return Err(self.unbalanced(&k, &r, &solved, &leaves));
            }
            free = solved.free.clone();
            // Backtracking (Armijo on ‖r‖₂, for which the Newton step is a descent direction):
            // a full step for a linear model.
            let before = norm2(&r);
            let mut alpha = 1.0;
            let (next_q, next_r) = loop {
                let trial: Vec<f64> = q
                    .iter()
                    .zip(&solved.x)
                    .map(|(q, d)| q + alpha * d)
                    .collect();
                let tr = self.static_residual(&residuals, &leaves, &trial);
                match tr {
                    Ok(tr) if norm2(&tr) <= (1.0 - 1e-4 * alpha) * before || converged(&tr) => {
                        break (trial, tr);
                    }
                    _ if alpha < 1e-6 => return Err(self.not_converged(iterations + 1, &r)),
                    _ => alpha *= 0.5,
                }
            };
            iterations += 1;
            let step = solved
                .x
                .iter()
                .fold(0.0f64, |m, d| m.max((alpha * d).abs()));
            q = next_q;
            r = next_r;
            k = self.stiffness(&residuals, &leaves, &q, &index)?;
            // A step below rounding of the positions ends it when the residual is small.
            if step <= 1e-15 * norm(&q).max(1.0) && norm(&r) <= 1e-8 * scale {
                break;
            }
        }
        // Converged to the tolerance: a few more full steps while they still lower the residual
        // take the positions to rounding (Newton converges quadratically).
        for _ in 0..3 {
            if norm(&r) == 0.0 {
                break;
            }
            let minus_r: Vec<f64> = r.iter().map(|v| -v).collect();
            let solved = solve_complete_pivoting(&k, &minus_r);
            let trial: Vec<f64> = q.iter().zip(&solved.x).map(|(q, d)| q + d).collect();
            match self.static_residual(&residuals, &leaves, &trial) {
                Ok(tr) if norm2(&tr) < norm2(&r) => {
                    q = trial;
                    r = tr;
                    k = self.stiffness(&residuals, &leaves, &q, &index)?;
                }
                _ => break,
            }
        }
        if free.is_empty() {
            free = solve_complete_pivoting(&k, &vec![0.0; n]).free;
        }
        // Newton leaves rounding noise (θ = 1e-20 rad) where the equilibrium value is zero:
        // snap such values to zero when the residual there is no worse.
        let size = norm(&q).max(norm(&start_point.iter().map(|p| p.1).collect::<Vec<_>>()));
        let snapped: Vec<f64> = q
            .iter()
            .map(|&v| if v.abs() <= 1e-12 * size { 0.0 } else { v })
            .collect();
        if snapped != q
            && let Ok(rs) = self.static_residual(&residuals, &leaves, &snapped)
            && (norm(&rs) <= norm(&r) || converged(&rs))
        {
            q = snapped;
            r = rs;
        }
        Ok(Equilibrium {
            positions: named(&q),
            start: start_point,
            iterations,
            residual: norm(&r),
            free: free.iter().map(|&j| self.coordinates[j].clone()).collect(),
            stiff: positive_definite(&k),
        })
    }

    /// Linearises about `point` (see [`Equations::linearise`] for a given one); the result says
    /// how the point was chosen.
    pub fn linearise_at(&mut self, point: &OperatingPoint) -> Result<Linearised, LineariseError> {
        let at_rest = |e: Equilibrium| -> Vec<(String, f64)> {
            let rates: Vec<(String, f64)> = e
                .positions
                .iter()
                .map(|(c, _)| (format!("{c}'"), 0.0))
                .collect();
            e.positions.into_iter().chain(rates).collect()
        };
        let (at, chosen) = match point {
            OperatingPoint::Given(at) => (at.clone(), Chosen::Given),
            OperatingPoint::Equilibrium(start) => {
                let e = self.equilibrium(start)?;
                (at_rest(e), Chosen::Equilibrium)
            }
            OperatingPoint::Default if self.coordinates.len() > DEFAULT_SEARCH_LIMIT => (
                Vec::new(),
                Chosen::NoEquilibrium(format!(
                    "it is not searched for above {DEFAULT_SEARCH_LIMIT} coordinates unless asked (the operating point `equilibrium`)"
                )),
            ),
            OperatingPoint::Default => match self.equilibrium(&[]) {
                Ok(e) => (at_rest(e), Chosen::Equilibrium),
                Err(e) => (Vec::new(), Chosen::NoEquilibrium(e.to_string())),
            },
        };
        let mut lin = self.linearise(&at)?;
        lin.chosen = chosen;
        Ok(lin)
    }

    /// r(q, 0, 0) with t and the inputs at zero.
    fn static_residual(
        &self,
        residuals: &[(usize, Expr)],
        leaves: &[Leaf],
        q: &[f64],
    ) -> Result<Vec<f64>, EquilibriumError> {
        let values: HashMap<Leaf, f64> = leaves.iter().copied().zip(q.iter().copied()).collect();
        let mut out = Vec::with_capacity(residuals.len());
        for &(_, e) in residuals {
            let v = self
                .at_point(e, &values)
                .map_err(|why| self.evaluation(q, why.to_string()))?;
            if !v.is_finite() {
                let why = format!("it is {} there", sulky_expr::shortest(v));
                return Err(self.evaluation(q, why));
            }
            out.push(v);
        }
        Ok(out)
    }

    /// ∂r/∂q at (q, 0, 0), dense.
    fn stiffness(
        &mut self,
        residuals: &[(usize, Expr)],
        leaves: &[Leaf],
        q: &[f64],
        index: &HashMap<Leaf, (usize, usize)>,
    ) -> Result<Vec<Vec<f64>>, EquilibriumError> {
        let n = q.len();
        let values: HashMap<Leaf, f64> = leaves.iter().copied().zip(q.iter().copied()).collect();
        let [_, _, k] = self
            .jacobian_entries(residuals, &values, index)
            .map_err(|why| self.evaluation(q, why.to_string()))?;
        let mut dense = vec![vec![0.0; n]; n];
        for (i, j, v) in k {
            dense[i][j] += v;
        }
        Ok(dense)
    }

    fn evaluation(&self, q: &[f64], why: String) -> EquilibriumError {
        let at = self
            .coordinates
            .iter()
            .zip(q)
            .map(|(c, v)| format!("{c} = {}", sulky_expr::shortest(*v)))
            .collect::<Vec<_>>()
            .join(", ");
        EquilibriumError::Evaluation { at, why }
    }

    fn not_converged(&self, iterations: usize, r: &[f64]) -> EquilibriumError {
        let worst = (0..r.len())
            .max_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()))
            .unwrap_or(0);
        EquilibriumError::NotConverged {
            iterations,
            residual: norm(r),
            worst: self.coordinates.get(worst).cloned().unwrap_or_default(),
        }
    }

    /// The free motion of K (a null vector through the first free column) and the static force
    /// along it, −vᵀr (r is the residual, the negative of the net force).
    /// Of the free motions (one per free column), the one with the largest force is named.
    fn unbalanced(
        &self,
        k: &[Vec<f64>],
        r: &[f64],
        solved: &Solved,
        leaves: &[Leaf],
    ) -> EquilibriumError {
        let n = r.len();
        let (v, force) = solved
            .free
            .iter()
            .map(|&j| {
                // v_j = 1, the other free components 0, the pivoted ones from K_pp v_p = −K_pj.
                let column: Vec<f64> = (0..n).map(|i| -k[i][j]).collect();
                let mut v = solve_complete_pivoting(k, &column).x;
                for &f in &solved.free {
                    v[f] = 0.0;
                }
                v[j] = 1.0;
                let biggest = norm(&v);
                v.iter_mut().for_each(|x| *x /= biggest);
                let force = -v.iter().zip(r).map(|(a, b)| a * b).sum::<f64>();
                (v, force)
            })
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap_or_default();
        let coordinates: Vec<(String, f64)> = (0..n)
            .filter(|&i| v[i].abs() > 1e-9)
            .map(|i| (self.coordinates[i].clone(), v[i]))
            .collect();
        let motion = match coordinates.as_slice() {
            [(c, _)] => format!("`{c}`"),
            many => {
                let names: Vec<String> = many.iter().map(|(c, _)| format!("`{c}`")).collect();
                format!("{} moving together", names.join(" and "))
            }
        };
        let switch = self.switch_in(&coordinates, leaves);
        EquilibriumError::Unbalanced {
            motion,
            force: sulky_expr::shortest(force),
            coordinates,
            switch,
        }
    }

    /// Where the first abs, sign, min or max in the residuals whose argument contains one of
    /// `coordinates` (whose leaves, by coordinate, are `all`) switches: `x = 0`.
    fn switch_in(&self, coordinates: &[(String, f64)], all: &[Leaf]) -> Option<String> {
        let leaves: Vec<Leaf> = coordinates
            .iter()
            .filter_map(|(c, _)| self.coordinates.iter().position(|n| n == c))
            .map(|i| all[i])
            .collect();
        self.pool
            .topological(&self.residuals)
            .into_iter()
            .find_map(|e| {
                let sulky_expr::Node::Call(f, args) = self.pool.node(e) else {
                    return None;
                };
                use sulky_expr::Func;
                let switches = matches!(f, Func::Abs | Func::Sign | Func::Min | Func::Max);
                let text = |e: &Expr| self.pool.to_text(*e);
                (switches && self.pool.leaves(args).iter().any(|l| leaves.contains(l))).then(|| {
                    match args {
                        [a, b] => format!("{} = {}", text(a), text(b)),
                        [a, ..] => format!("{} = 0", text(a)),
                        [] => text(&e),
                    }
                })
            })
    }
}

/// The Euclidean norm.
fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The largest absolute value.
fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The largest row sum of absolute values.
fn norm_matrix(a: &[Vec<f64>]) -> f64 {
    a.iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// A solution of A·x = b by elimination with complete pivoting.
#[derive(Debug)]
struct Solved {
    /// The solution, with the free unknowns at zero.
    x: Vec<f64>,
    /// Columns with no usable pivot (a pivot below 1e-11 of the largest entry): directions A
    /// does not resist.
    free: Vec<usize>,
    /// The largest part of b that A cannot reach (0 when A is regular).
    inconsistency: f64,
}

fn solve_complete_pivoting(a: &[Vec<f64>], b: &[f64]) -> Solved {
    let n = b.len();
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    let mut columns: Vec<usize> = (0..n).collect();
    let biggest = norm(&a.iter().flatten().copied().collect::<Vec<_>>());
    let mut rank = 0;
    for k in 0..n {
        let mut best = (k, k, 0.0f64);
        for (i, row) in a.iter().enumerate().skip(k) {
            for (j, v) in row.iter().enumerate().skip(k) {
                if v.abs() > best.2 {
                    best = (i, j, v.abs());
                }
            }
        }
        // (A NaN entry also ends the elimination.)
        if best.2.partial_cmp(&(1e-11 * biggest)) != Some(std::cmp::Ordering::Greater) {
            break;
        }
        let (p, c, _) = best;
        a.swap(k, p);
        b.swap(k, p);
        for row in a.iter_mut() {
            row.swap(k, c);
        }
        columns.swap(k, c);
        crate::linearise::eliminate_below(&mut a, &mut b, k);
        rank += 1;
    }
    let inconsistency = norm(&b[rank..]);
    let mut y = vec![0.0; n];
    for k in (0..rank).rev() {
        let s: f64 = (k + 1..rank).map(|j| a[k][j] * y[j]).sum();
        y[k] = (b[k] - s) / a[k][k];
    }
    let mut x = vec![0.0; n];
    for (k, &c) in columns.iter().enumerate() {
        x[c] = y[k];
    }
    let mut free: Vec<usize> = columns[rank..].to_vec();
    free.sort_unstable();
    Solved {
        x,
        free,
        inconsistency,
    }
}

/// Whether the symmetric part of `a` is positive definite (a Cholesky factorisation exists).
fn positive_definite(a: &[Vec<f64>]) -> bool {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let sym = 0.5 * (a[i][j] + a[j][i]);
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = sym - s;
                if d.is_nan() || d <= 0.0 {
                    return false;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (sym - s) / l[j][j];
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn equations(src: &str) -> Equations {
        let model = sulky_model::load_str(src, "test.yaml", &[]).unwrap();
        crate::derive(&model).unwrap()
    }

    #[test]
    fn a_pendulum_on_a_spring_hangs_at_m_g_over_k() {
        // Elastic pendulum, r the spring's stretch from its free length l0: at rest θ = 0 and
        // k·r = m·g, whatever the start (θ0 = 0.4 rad, r0 = 0).
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m: 2, k: 50, l0: 1, g: 9.81}\n\
             coordinates: {r: {initial: 0}, theta: {initial: 0.4}}\n\
             lagrangian:\n  kinetic: 1/2*m*(r'^2 + (l0 + r)^2*theta'^2)\n  potential: 1/2*k*r^2 - m*g*(l0 + r)*cos(theta)\n",
        );
        let e = eq.equilibrium(&[]).unwrap();
        let expected = 2.0 * 9.81 / 50.0;
        assert!((e.positions[0].1 - expected).abs() < 1e-13, "{e:?}");
        assert!(e.positions[1].1.abs() < 1e-13, "{e:?}");
        assert!(e.stiff && e.free.is_empty());
        assert_eq!(e.start[1].1.to_bits(), 0.4f64.to_bits());
        // Started near the top, Newton finds the inverted equilibrium, which is not stiff.
        let top = eq.equilibrium(&[("theta".to_string(), 3.0)]).unwrap();
        assert!(
            (top.positions[1].1 - std::f64::consts::PI).abs() < 1e-12,
            "{top:?}"
        );
        assert!(!top.stiff);
    }

    #[test]
    fn a_chain_of_hardening_springs_hangs_as_each_spring_carries_the_weight_below() {
        // 30 masses on cubic springs under gravity: spring i carries the weight of masses i..n,
        // so its stretch s solves k·s + k3·s³ = (n − i + 1)·m·g (by bisection here), and Newton
        // from rest, far from the answer, must get there.
        let n = 30;
        let src = format!(
            "sulky: 1\nunits: none\nparameters: {{m: 1, k: 100, k3: 50, g: 9.81}}\n\
             coordinates:\n  x: {{count: {n}, initial: 0}}\ncomponents:\n\
             - {{type: mass, for: i in 1..{n}, coordinate: 'x[i]', value: m}}\n\
             - {{type: spring, between: ['x[1]', 0], potential: 1/2*k*stretch^2 + 1/4*k3*stretch^4}}\n\
             - {{type: spring, for: i in 2..{n}, between: ['x[i]', 'x[i-1]'], potential: 1/2*k*stretch^2 + 1/4*k3*stretch^4}}\n\
             - {{type: gravity, g: g}}\n"
        );
        let mut eq = equations(&src);
        let e = eq.equilibrium(&[]).unwrap();
        let mut x = 0.0;
        for i in 1..=n {
            let weight = (n - i + 1) as f64 * 9.81;
            let (mut lo, mut hi) = (0.0f64, 100.0f64);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if 100.0 * mid + 50.0 * mid.powi(3) > weight {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            x -= 0.5 * (lo + hi);
            let got = e.positions[i - 1].1;
            assert!(
                (got - x).abs() < 1e-10 * x.abs(),
                "x[{i}]: {got} against {x}"
            );
        }
        assert!(e.stiff);
    }

    #[test]
    fn a_linear_model_takes_one_step() {
        // Two masses hanging in series from springs k1, k2 under gravity: x1 = −(m1+m2)g/k1,
        // x2 = x1 − m2·g/k2 (coordinates up).
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m1: 1, m2: 3, k1: 100, k2: 40, g: 9.81}\n\
             coordinates: {x1: {initial: 0}, x2: {initial: 0}}\n\
             lagrangian:\n  kinetic: 1/2*m1*x1'^2 + 1/2*m2*x2'^2\n  potential: 1/2*k1*x1^2 + 1/2*k2*(x2 - x1)^2 + m1*g*x1 + m2*g*x2\n",
        );
        let e = eq.equilibrium(&[]).unwrap();
        let x1 = -(4.0 * 9.81) / 100.0;
        let x2 = x1 - 3.0 * 9.81 / 40.0;
        assert_eq!(e.iterations, 1);
        assert!((e.positions[0].1 - x1).abs() < 1e-14);
        assert!((e.positions[1].1 - x2).abs() < 1e-14);
    }

    #[test]
    fn a_constant_force_on_a_free_mass_has_no_equilibrium() {
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m: 2, F: 3}\ncoordinates: {x: {initial: 0}}\n\
             equations:\n  x: m*x'' = F\n",
        );
        let err = eq.equilibrium(&[]).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("no static equilibrium") && text.contains("`x`"),
            "{text}"
        );
        assert!(text.contains("force of 3"), "{text}");
        // Two masses on a spring between them, pushed on one: the pair moves together.
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m: 1, k: 10, F: 2}\n\
             coordinates: {a: {initial: 0}, b: {initial: 0}}\n\
             equations:\n  a: m*a'' + k*(a - b) = F\n  b: m*b'' + k*(b - a) = 0\n",
        );
        match eq.equilibrium(&[]).unwrap_err() {
            EquilibriumError::Unbalanced {
                coordinates, force, ..
            } => {
                assert_eq!(coordinates.len(), 2, "{coordinates:?}");
                assert!((coordinates[0].1 - coordinates[1].1).abs() < 1e-12);
                assert_eq!(force, "2");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_one_sided_spring_off_contact_points_past_its_switch() {
        // A mass above a floor that pushes only when compressed: at x = 1 nothing holds it,
        // but from below the floor the search finds the rest point −m·g/k.
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m: 1, k: 10000, g: 9.81}\n\
             coordinates: {x: {initial: 1}}\n\
             lagrangian:\n  kinetic: 1/2*m*x'^2\n  potential: 1/2*k*min(x, 0)^2 + m*g*x\n",
        );
        let e = eq.equilibrium(&[]).unwrap_err();
        let EquilibriumError::Unbalanced { switch, .. } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(switch.as_deref(), Some("x = 0"));
        let text = e.to_string();
        assert!(
            text.contains("past that switch something may hold it"),
            "{text}"
        );
        let found = eq.equilibrium(&[("x".into(), -0.5)]).unwrap();
        assert!((found.positions[0].1 + 9.81e-4).abs() < 1e-15, "{found:?}");
    }

    #[test]
    fn a_free_coordinate_without_force_keeps_its_start() {
        // A free mass beside a hanging one: x is free (any value rests), y hangs at −m·g/k.
        let mut eq = equations(
            "sulky: 1\nunits: none\nparameters: {m: 1, k: 10, g: 9.81}\n\
             coordinates: {x: {initial: 0.7}, y: {initial: 0}}\n\
             lagrangian:\n  kinetic: 1/2*m*x'^2 + 1/2*m*y'^2\n  potential: 1/2*k*y^2 + m*g*y\n",
        );
        let e = eq.equilibrium(&[]).unwrap();
        assert_eq!(e.positions[0].1.to_bits(), 0.7f64.to_bits());
        assert!((e.positions[1].1 + 0.981).abs() < 1e-14);
        assert_eq!(e.free, vec!["x".to_string()]);
        assert!(!e.stiff);
    }
}
