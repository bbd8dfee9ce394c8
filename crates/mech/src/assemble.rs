//! Residuals → M, C, K and forcing, stored sparse.
//!
//! A residual linear in q, q', q'' is `Σ M_ij q_j'' + C_ij q_j' + K_ij q_j − F_i`; the
//! coefficients are found by differentiating the factored residual (never by expanding it)
//! after a structural check that it really is linear in those variables. Each residual is
//! differentiated only with respect to the coordinates it contains, and only those entries are
//! stored, so a 10,000-coordinate chain costs O(N) time and memory, not O(N²). The forcing F
//! keeps the inputs and time symbolic. For a nonlinear residual, M(q) = ∂r/∂q'' is still given.

use sulky_expr::hash::FastMap;
use sulky_expr::{Expr, Leaf};

use crate::equations::Equations;

/// An expression of the equations that has no finite value at the point asked (a division by
/// zero, a function outside its domain, a state or input where only parameters may appear).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{expression}`: {source}")]
pub struct EvaluationError {
    /// The expression (or the part of it) that failed, as text.
    pub expression: String,
    /// The evaluator's reason, with the values.
    #[source]
    pub source: sulky_expr::EvalError,
}

/// Why the numeric M, C, K of [`Equations::numeric`] cannot be had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NumericError {
    /// The residuals are not linear in the coordinates and their rates (linearise instead).
    #[error("the equations are not linear in the coordinates")]
    NotLinear,
    /// An entry that is not a constant of the parameters, or has no finite value.
    #[error("{0}")]
    Entry(#[from] EvaluationError),
}

/// An input that does not enter a linear model linearly with constant coefficients
/// ([`Equations::input_matrices`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("input `{input}` does not enter linearly with constant coefficients: {source}")]
pub struct InputError {
    /// The input.
    pub input: String,
    /// The coefficient that is not a constant of the parameters.
    #[source]
    pub source: EvaluationError,
}

/// A square matrix of expressions, stored by rows of (column, entry) with nonzero entries only.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolicMatrix {
    /// The number of rows and columns.
    pub n: usize,
    /// Per row, the nonzero entries with their columns, in ascending column order.
    pub rows: Vec<Vec<(usize, Expr)>>,
}

/// A square matrix of numbers in the same sparse layout.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericMatrix {
    /// The number of rows and columns.
    pub n: usize,
    /// Per row, the nonzero entries with their columns, in ascending column order.
    pub rows: Vec<Vec<(usize, f64)>>,
}

impl NumericMatrix {
    /// The dense form (for small models), as faer's `Mat<f64>`, the dense matrix type every
    /// crate hands out; the rows themselves stay the form for large models.
    pub fn dense(&self) -> faer::Mat<f64> {
        let mut out = faer::Mat::zeros(self.n, self.n);
        for (i, row) in self.rows.iter().enumerate() {
            for &(j, v) in row {
                out[(i, j)] = v;
            }
        }
        out
    }

    /// The nonzero entries as (row, column, value), row by row.
    pub fn triplets(&self) -> Vec<(usize, usize, f64)> {
        self.rows
            .iter()
            .enumerate()
            .flat_map(|(i, row)| row.iter().map(move |&(j, v)| (i, j, v)))
            .collect()
    }
}

/// The matrices of the equations, symbolic (entries in parameters; forcing in inputs and t too).
#[derive(Clone, Debug)]
pub struct Assembled {
    /// Whether every residual is linear in the coordinates and their rates.
    pub linear: bool,
    /// M = ∂r/∂q'' (depends on q for nonlinear models).
    pub m: SymbolicMatrix,
    /// C = ∂r/∂q' (empty rows when not linear).
    pub c: SymbolicMatrix,
    /// K = ∂r/∂q (empty rows when not linear).
    pub k: SymbolicMatrix,
    /// F = −r at q = q' = q'' = 0 (empty when not linear).
    pub forcing: Vec<Expr>,
    /// For a nonlinear model: the first coordinate whose equation is nonlinear, and the term.
    pub nonlinear: Option<(usize, Expr)>,
}

/// How one input enters: F = Σ_k columns\[k\] · u⁽ᵏ⁾ (plus terms in other inputs and t).
#[derive(Clone, Debug, PartialEq)]
pub struct InputColumns {
    /// The input's name.
    pub input: String,
    /// ∂F/∂u, ∂F/∂u', ∂F/∂u'', one entry per coordinate.
    pub columns: [Vec<f64>; 3],
}

/// M, C, K as numbers (parameters substituted), rows and columns in coordinate order.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericMatrices {
    /// Mass matrix.
    pub m: NumericMatrix,
    /// Damping matrix.
    pub c: NumericMatrix,
    /// Stiffness matrix.
    pub k: NumericMatrix,
}

impl Equations {
    /// The residual of coordinate `i` collected the way M, C and K are, to be read against a
    /// hand derivation: each acceleration with its coefficient (a row of M), then for a linear
    /// model each rate and coordinate with theirs (rows of C and K) and minus the forcing, for a
    /// nonlinear one the rest of the residual with its products multiplied out and like terms
    /// merged (so terms that cancel vanish). Where that expansion would be too large, the rest is
    /// kept as derived.
    pub fn collected_residual(&mut self, i: usize, a: &Assembled) -> Expr {
        let terms = self.collected_terms(i, a);
        self.pool.add(terms)
    }

    /// The terms of [`Equations::collected_residual`] in reading order: accelerations, rates,
    /// coordinates (each in coordinate order), then the rest.
    pub fn collected_terms(&mut self, i: usize, a: &Assembled) -> Vec<Expr> {
        let leaves = self.leaves_by_order();
        self.collected_terms_with(i, a, &leaves)
    }

    /// The leaves q, q' and q'' of every coordinate, looked up once for many rows (each
    /// lookup interns the coordinate's name: per row, that made printing a long chain's
    /// equations quadratic in its length).
    fn leaves_by_order(&mut self) -> [Vec<Leaf>; 3] {
        [
            self.coordinate_leaves(0),
            self.coordinate_leaves(1),
            self.coordinate_leaves(2),
        ]
    }

    /// [`Equations::collected_terms`] with the coordinates' leaves given.
    fn collected_terms_with(
        &mut self,
        i: usize,
        a: &Assembled,
        [positions, rates, accelerations]: &[Vec<Leaf>; 3],
    ) -> Vec<Expr> {
        let r = self.residuals[i];
        if !matches!(self.pool.degree(r, accelerations), Ok(0 | 1)) {
            let e = self.pool.expand(r).unwrap_or(r);
            return self.pool.terms(e);
        }
        let mut terms = Vec::new();
        let mut by = |pool: &mut sulky_expr::Pool, m: &SymbolicMatrix, leaves: &[Leaf]| {
            for &(j, coefficient) in &m.rows[i] {
                let v = pool.leaf(leaves[j]);
                terms.push(pool.mul([coefficient, v]));
            }
        };
        by(&mut self.pool, &a.m, accelerations);
        let rest = if a.linear {
            by(&mut self.pool, &a.c, rates);
            by(&mut self.pool, &a.k, positions);
            let minus_f = self.pool.neg(a.forcing[i]);
            self.pool.expand(minus_f).unwrap_or(minus_f)
        } else {
            let free = self.pool.at_zero(r, accelerations);
            self.pool.expand(free).unwrap_or(free)
        };
        if !self.pool.is_num(rest, 0.0) || terms.is_empty() {
            terms.extend(self.pool.terms(rest));
        }
        terms
    }

    /// The collected residual of coordinate `i` as text in reading order, `... = 0`.
    pub fn collected_text(&mut self, i: usize, a: &Assembled) -> String {
        let leaves = self.leaves_by_order();
        self.collected_text_with(i, a, &leaves)
    }

    /// [`Equations::collected_text`] of every coordinate, in order.
    pub fn collected_texts(&mut self, a: &Assembled) -> Vec<String> {
        let leaves = self.leaves_by_order();
        (0..self.residuals.len())
            .map(|i| self.collected_text_with(i, a, &leaves))
            .collect()
    }

    fn collected_text_with(&mut self, i: usize, a: &Assembled, leaves: &[Vec<Leaf>; 3]) -> String {
        let mut out = String::new();
        for (k, term) in self
            .collected_terms_with(i, a, leaves)
            .into_iter()
            .enumerate()
        {
            let text = self.pool.to_text(term);
            match (k, text.strip_prefix('-')) {
                (0, _) => out += &text,
                (_, Some(positive)) => {
                    out += " - ";
                    out += positive;
                }
                (_, None) => {
                    out += " + ";
                    out += &text;
                }
            }
        }
        out + " = 0"
    }

    /// Extracts M, C, K and the forcing.
    pub fn assemble(&mut self) -> Assembled {
        let n = self.coordinates.len();
        // Each coordinate leaf → (column, which matrix: 2 = M, 1 = C, 0 = K).
        let mut index: FastMap<Leaf, (usize, u8)> = FastMap::default();
        for order in 0..=2u8 {
            for (j, leaf) in self.coordinate_leaves(order).into_iter().enumerate() {
                index.insert(leaf, (j, order));
            }
        }
        let empty = || SymbolicMatrix {
            n,
            rows: vec![Vec::new(); n],
        };
        let mut out = Assembled {
            linear: true,
            m: empty(),
            c: empty(),
            k: empty(),
            forcing: Vec::with_capacity(n),
            nonlinear: None,
        };
        for (i, r) in self.residuals.clone().into_iter().enumerate() {
            let mut present: Vec<(Leaf, usize, u8)> = self
                .pool
                .leaves(&[r])
                .into_iter()
                .filter_map(|l| index.get(&l).map(|&(j, o)| (l, j, o)))
                .collect();
            present.sort_by_key(|&(_, j, o)| (o, j));
            let vars: Vec<Leaf> = present.iter().map(|&(l, ..)| l).collect();
            let linear = match self.pool.degree(r, &vars) {
                Ok(d) if d <= 1 => true,
                Ok(_) => {
                    out.nonlinear.get_or_insert((i, r));
                    false
                }
                Err(culprit) => {
                    out.nonlinear.get_or_insert((i, culprit));
                    false
                }
            };
            out.linear &= linear;
            for &(leaf, j, order) in &present {
                if order != 2 && !linear {
                    continue;
                }
                let d = self.pool.diff(r, leaf);
                if self.pool.is_num(d, 0.0) {
                    continue;
                }
                let target = match order {
                    2 => &mut out.m,
                    1 => &mut out.c,
                    _ => &mut out.k,
                };
                target.rows[i].push((j, d));
            }
            if linear {
                let constant = self.pool.at_zero(r, &vars);
                out.forcing.push(self.pool.neg(constant));
            }
        }
        if !out.linear {
            out.c = empty();
            out.k = empty();
            out.forcing.clear();
        }
        out
    }

    /// The numeric M, C, K of a linear model, or the first entry that is not a constant of the
    /// parameters (it depends on the state, an input or time) with its text.
    pub fn numeric(&self, a: &Assembled) -> Result<NumericMatrices, NumericError> {
        if !a.linear {
            return Err(NumericError::NotLinear);
        }
        let eval = |m: &SymbolicMatrix| -> Result<NumericMatrix, EvaluationError> {
            let rows = m
                .rows
                .iter()
                .map(|row| {
                    let mut out = Vec::with_capacity(row.len());
                    for &(j, e) in row {
                        // Entries that vanish for these parameter values (c = 0) are not stored.
                        let v = self.constant(e)?;
                        if v != 0.0 {
                            out.push((j, v));
                        }
                    }
                    Ok::<_, EvaluationError>(out)
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(NumericMatrix { n: m.n, rows })
        };
        Ok(NumericMatrices {
            m: eval(&a.m)?,
            c: eval(&a.c)?,
            k: eval(&a.k)?,
        })
    }

    /// How the inputs enter a linear model: for each input and each order (u, u', u''), the
    /// column ∂F/∂u⁽ᵏ⁾ as numbers (F being the forcing). An input that enters nonlinearly, or
    /// with a coefficient that is not a constant of the parameters, is an error naming it.
    pub fn input_matrices(&mut self, a: &Assembled) -> Result<Vec<InputColumns>, InputError> {
        let mut out = Vec::new();
        for name in self.inputs.clone() {
            let mut columns: [Vec<f64>; 3] = Default::default();
            for (order, column) in columns.iter_mut().enumerate() {
                let leaf = self.pool.sym_leaf(&name, order as u8);
                for &f in &a.forcing {
                    let d = self.pool.gradient(f, &[leaf])[0];
                    let v = self.constant(d).map_err(|source| InputError {
                        input: name.clone(),
                        source,
                    })?;
                    column.push(v);
                }
            }
            out.push(InputColumns {
                input: name,
                columns,
            });
        }
        Ok(out)
    }

    /// The forcing of a linear model with every input and t at zero: the constant loads, such
    /// as gravity, as numbers (one per coordinate). An entry that depends on the coordinates is
    /// an error naming it.
    pub fn constant_load(&self, a: &Assembled) -> Result<Vec<f64>, EvaluationError> {
        let inputs: std::collections::HashSet<&str> =
            self.inputs.iter().map(String::as_str).collect();
        let lookup = |leaf: Leaf| match leaf {
            Leaf::Time => Some(0.0),
            Leaf::Sym(n, order) => {
                let name = self.pool.name_str(n);
                if inputs.contains(name) {
                    Some(0.0)
                } else if order == 0 {
                    self.parameter(name)
                } else {
                    None
                }
            }
        };
        a.forcing
            .iter()
            .map(|&f| {
                self.pool
                    .eval(f, &lookup)
                    .map_err(|source| EvaluationError {
                        expression: self.pool.to_text(f),
                        source,
                    })
            })
            .collect()
    }

    /// A symbolic matrix written out densely as text (for small models).
    pub fn dense_text(&self, m: &SymbolicMatrix) -> Vec<Vec<String>> {
        let mut out = vec![vec!["0".to_string(); m.n]; m.n];
        for (i, row) in m.rows.iter().enumerate() {
            for &(j, e) in row {
                out[i][j] = self.pool.to_text(e);
            }
        }
        out
    }

    /// The value of an expression of parameters only.
    pub fn constant(&self, e: Expr) -> Result<f64, EvaluationError> {
        let lookup = |leaf: Leaf| match leaf {
            Leaf::Sym(n, 0) => self.parameter(self.pool.name_str(n)),
            _ => None,
        };
        self.pool
            .eval(e, &lookup)
            .map_err(|source| EvaluationError {
                expression: self.pool.to_text(e),
                source,
            })
    }
}

/// The smallest mass, relative to the largest entry of M, that still counts as a mass: a
/// coordinate whose entries of M all lie below it is massless. (64 ε: M is not known better
/// than that, and a smaller mass gives eigenvalues and step sizes beyond what double precision
/// resolves next to the others.)
pub const MASS_RTOL: f64 = 64.0 * f64::EPSILON;

/// Whether a coordinate whose largest entry of M (in its row and column) is `own` counts as
/// massless beside `largest`, the largest entry of M: when it is zero, subnormal (below
/// `f64::MIN_POSITIVE`, where no arithmetic is reliable and a reciprocal overflows), or below
/// [`MASS_RTOL`]·`largest`. One rule for every consumer: the solvers, the modal analysis and
/// `check` all call the same coordinates massless.
pub fn negligible_mass(own: f64, largest: f64) -> bool {
    let own = own.abs();
    !(own >= f64::MIN_POSITIVE && own > MASS_RTOL * largest.abs())
}

/// What kind of dynamics M, C, K describe.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dynamics {
    /// Some coordinate has mass: second-order equations of motion.
    SecondOrder,
    /// No coordinate has mass, but some carry dampers: first order (C q' + K q = F), motion
    /// that relaxes and never oscillates.
    FirstOrder,
    /// No coordinate has mass or damping: every equation is algebraic (K q = F), so the
    /// coordinates follow the inputs instantly and there is nothing to integrate.
    Static,
}

impl NumericMatrices {
    /// The coordinates that count as massless ([`negligible_mass`]), each with its largest
    /// entry of M (0 for a zero row and column).
    pub fn massless(&self) -> Vec<(usize, f64)> {
        let n = self.m.n;
        let mut own = vec![0.0f64; n];
        for (i, row) in self.m.rows.iter().enumerate() {
            for &(j, v) in row {
                own[i] = own[i].max(v.abs());
                own[j] = own[j].max(v.abs());
            }
        }
        let largest = own.iter().fold(0.0f64, |a, &b| a.max(b));
        own.into_iter()
            .enumerate()
            .filter(|&(_, v)| negligible_mass(v, largest))
            .collect()
    }

    /// Sets the entries of M of the massless coordinates that are not exactly zero to zero, so
    /// that every later stage sees what [`NumericMatrices::massless`] says; returns those
    /// coordinates with the mass they had.
    pub fn drop_negligible_masses(&mut self) -> Vec<(usize, f64)> {
        let dropped: Vec<(usize, f64)> = self
            .massless()
            .into_iter()
            .filter(|&(_, v)| v != 0.0)
            .collect();
        if dropped.is_empty() {
            return dropped;
        }
        let gone: std::collections::HashSet<usize> = dropped.iter().map(|&(i, _)| i).collect();
        for (i, row) in self.m.rows.iter_mut().enumerate() {
            if gone.contains(&i) {
                row.clear();
            } else {
                row.retain(|&(j, _)| !gone.contains(&j));
            }
        }
        dropped
    }

    /// Second order, first order or static ([`Dynamics`]).
    pub fn dynamics(&self) -> Dynamics {
        if self.massless().len() < self.m.n {
            Dynamics::SecondOrder
        } else if self.c.rows.iter().any(|r| !r.is_empty()) {
            Dynamics::FirstOrder
        } else {
            Dynamics::Static
        }
    }

    /// Plain-language warnings about the structure of M, C, K, naming coordinates: massless
    /// coordinates (zero rows of M), negative diagonal entries of M or K (a stiffness that pushes
    /// a coordinate away from equilibrium, as in the thesis's Appendix A), and asymmetry.
    #[allow(
        clippy::needless_range_loop,
        reason = "symmetric pairs (i, j) read clearest by index"
    )]
    pub fn structure_warnings(&self, coordinates: &[String]) -> Vec<String> {
        let mut out = Vec::new();
        let (m, c, k) = (
            self.m.dense_if_small(),
            self.c.dense_if_small(),
            self.k.dense_if_small(),
        );
        let (Some(m), Some(c), Some(k)) = (m, c, k) else {
            return out;
        };
        let name = |i: usize| coordinates.get(i).map_or("?", String::as_str);
        let massless = self.massless();
        // One list per kind of finding: a long chain with one sign wrong would otherwise
        // name thousands of coordinates, one line each.
        let mut no_mass = Kind::new("no mass or inertia");
        let mut negligible = Kind::new("a negligible mass or inertia");
        let mut negative_mass = Kind::new("a negative mass on the diagonal of M");
        let mut negative_stiffness = Kind::new("a negative stiffness on the diagonal of K");
        for i in 0..m.len() {
            if let Some(&(_, own)) = massless.iter().find(|&&(j, _)| j == i) {
                if own == 0.0 {
                    no_mass.push(name(i), || format!(
                        "`{}` has no mass or inertia (its row of M is zero): the mass matrix is singular",
                        name(i)
                    ));
                } else {
                    negligible.push(name(i), || format!(
                        "`{}` has a negligible mass or inertia ({} in M, {}): it is treated as massless",
                        name(i),
                        sulky_expr::shortest(own),
                        if own.abs() < f64::MIN_POSITIVE {
                            "below the smallest normal double, where arithmetic loses its precision".to_string()
                        } else {
                            format!("below {MASS_RTOL:.1e} times the largest entry of M")
                        }
                    ));
                }
            } else if m[i][i] < 0.0 {
                negative_mass.push(name(i), || {
                    format!(
                        "the mass matrix has {} < 0 on the diagonal for `{}`",
                        m[i][i],
                        name(i)
                    )
                });
            }
            if k[i][i] < 0.0 {
                negative_stiffness.push(name(i), || format!(
                    "the stiffness on `{}` is negative (K = {}): it pushes `{}` away from equilibrium; a spring with the wrong sign?",
                    name(i),
                    k[i][i],
                    name(i)
                ));
            }
        }
        for kind in [no_mass, negligible, negative_mass, negative_stiffness] {
            kind.finish(&mut out);
        }
        for (label, a) in [("M", &m), ("C", &c), ("K", &k)] {
            let n = a.len();
            let scale = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            'rows: for i in 0..n {
                for j in i + 1..n {
                    if (a[i][j] - a[j][i]).abs() > 1e-12 * scale {
                        out.push(format!(
                            "{label} is not symmetric: {label}[{}][{}] = {} but {label}[{}][{}] = {} (energies always give symmetric matrices; equations written by hand, or scaled row by row, may not)",
                            name(i),
                            name(j),
                            a[i][j],
                            name(j),
                            name(i),
                            a[j][i]
                        ));
                        break 'rows;
                    }
                }
            }
        }
        out
    }
}

/// How many coordinates a structure warning of one kind names one by one; the rest are
/// counted in one line.
const COORDINATES_LISTED: usize = 5;

/// The structure warnings of one kind, the first [`COORDINATES_LISTED`] written out.
struct Kind {
    what: &'static str,
    lines: Vec<String>,
    more: usize,
    last: String,
}

impl Kind {
    fn new(what: &'static str) -> Kind {
        Kind {
            what,
            lines: Vec::new(),
            more: 0,
            last: String::new(),
        }
    }

    /// One more coordinate of this kind; `line` is formatted only while it is listed.
    fn push(&mut self, coordinate: &str, line: impl FnOnce() -> String) {
        if self.lines.len() < COORDINATES_LISTED {
            self.lines.push(line());
        } else {
            self.more += 1;
            self.last = coordinate.to_string();
        }
    }

    fn finish(self, out: &mut Vec<String>) {
        out.extend(self.lines);
        match self.more {
            0 => {}
            1 => out.push(format!("`{}` has {} too", self.last, self.what)),
            n => out.push(format!(
                "{n} more coordinates have {} too, the last `{}`",
                self.what, self.last
            )),
        }
    }
}

impl NumericMatrix {
    /// The dense form, for matrices up to 2,000 rows.
    fn dense_if_small(&self) -> Option<Vec<Vec<f64>>> {
        (self.n <= 2000).then(|| {
            let mut out = vec![vec![0.0; self.n]; self.n];
            for (i, row) in self.rows.iter().enumerate() {
                for &(j, v) in row {
                    out[i][j] = v;
                }
            }
            out
        })
    }
}
