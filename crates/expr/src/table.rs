//! Tabulated functions: a quantity given by samples (a recording) instead of a formula.
//!
//! A [`Table`] is a piecewise polynomial through samples (xᵢ, yᵢ) at strictly increasing
//! xᵢ, spaced evenly or not:
//!
//! - [`Interpolation::Cubic`]: the not-a-knot cubic spline (C², the third derivative also
//!   continuous at the second and the last-but-one knot, so the end pieces are not bent
//!   towards a zero curvature as a natural spline's are). It reproduces any cubic exactly, and
//!   on a smooth function with spacing h its value errs by O(h⁴), its first derivative by
//!   O(h³), its second by O(h²) (de Boor, *A Practical Guide to Splines*, ch. IV). The
//!   third derivative is piecewise constant and higher ones are zero.
//! - [`Interpolation::Linear`]: straight lines between the samples (C⁰): the first derivative
//!   is piecewise constant and the second is zero between the knots (the jumps at the knots are
//!   not represented), so a model that uses the second derivative of a linear table sees none.
//!
//! The pool stores tables ([`Pool::add_table`]); a node
//! [`Node::Table`] is the table's `order`-th derivative at an argument, so
//! differentiating a tabulated input gives the derivative of the interpolant, and tapes
//! evaluate it without the pool. Outside `[x₀, xₙ]` a table has no value (NaN), so a
//! simulation that runs past the end of a recording fails at the time it leaves it instead of
//! extrapolating silently.

use std::fmt;
use std::sync::Arc;

use crate::pool::{Expr, Node, Pool, TableId};

/// How a [`Table`] passes between its samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Straight lines (C⁰).
    Linear,
    /// The not-a-knot cubic spline (C²).
    Cubic,
}

impl Interpolation {
    /// The name as written in a model file: `linear` or `cubic`.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::Cubic => "cubic",
        }
    }

    /// The interpolation called `name`, if any.
    pub fn from_name(name: &str) -> Option<Interpolation> {
        match name {
            "linear" => Some(Interpolation::Linear),
            "cubic" => Some(Interpolation::Cubic),
            _ => None,
        }
    }

    /// The fewest samples it needs.
    pub fn min_samples(self) -> usize {
        match self {
            Interpolation::Linear => 2,
            Interpolation::Cubic => 4,
        }
    }

    /// The highest derivative that is not zero everywhere between the knots.
    pub fn degree(self) -> u8 {
        match self {
            Interpolation::Linear => 1,
            Interpolation::Cubic => 3,
        }
    }
}

/// Why samples do not make a [`Table`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// Too few samples for the interpolation.
    #[error("{kind} interpolation needs at least {needed} samples, not {got}", kind = .kind.name())]
    TooFew {
        /// The interpolation asked for.
        kind: Interpolation,
        /// The fewest it needs.
        needed: usize,
        /// How many there are.
        got: usize,
    },
    /// The abscissae and the values differ in number.
    #[error("{abscissae} times but {values} values")]
    Lengths {
        /// How many abscissae.
        abscissae: usize,
        /// How many values.
        values: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not a finite number ({x}, {y})")]
    NotFinite {
        /// Its 0-based position.
        index: usize,
        /// Its abscissa.
        x: f64,
        /// Its value.
        y: f64,
    },
    /// The abscissae do not increase strictly.
    #[error("the times must increase: sample {index} is at {x}, after {previous}")]
    NotIncreasing {
        /// The 0-based position of the sample that does not come after the one before.
        index: usize,
        /// Its abscissa.
        x: f64,
        /// The abscissa before it.
        previous: f64,
    },
}

/// A piecewise polynomial through samples: see the [module documentation](self).
#[derive(Clone, PartialEq)]
pub struct Table {
    label: String,
    kind: Interpolation,
    knots: Vec<f64>,
    /// Per piece i, y = c₀ + c₁u + c₂u² + c₃u³ with u = x − xᵢ.
    pieces: Vec<[f64; 4]>,
}

impl fmt::Debug for Table {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Table")
            .field("label", &self.label)
            .field("kind", &self.kind)
            .field("samples", &self.knots.len())
            .field("range", &self.range())
            .finish()
    }
}

impl Table {
    /// The interpolant of `values` at `abscissae` (strictly increasing, finite). `label` is
    /// how expressions print it: `label(t)`, `label'(t)`.
    pub fn new(
        label: &str,
        abscissae: &[f64],
        values: &[f64],
        kind: Interpolation,
    ) -> Result<Table, TableError> {
        let n = abscissae.len();
        if n != values.len() {
            return Err(TableError::Lengths {
                abscissae: n,
                values: values.len(),
            });
        }
        if n < kind.min_samples() {
            return Err(TableError::TooFew {
                kind,
                needed: kind.min_samples(),
                got: n,
            });
        }
        for (index, (&x, &y)) in abscissae.iter().zip(values).enumerate() {
            if !x.is_finite() || !y.is_finite() {
                return Err(TableError::NotFinite { index, x, y });
            }
            if index > 0 && x <= abscissae[index - 1] {
                return Err(TableError::NotIncreasing {
                    index,
                    x,
                    previous: abscissae[index - 1],
                });
            }
        }
        let pieces = match kind {
            Interpolation::Linear => abscissae
                .windows(2)
                .zip(values.windows(2))
                .map(|(x, y)| [y[0], (y[1] - y[0]) / (x[1] - x[0]), 0.0, 0.0])
                .collect(),
            Interpolation::Cubic => cubic_pieces(abscissae, values),
        };
        Ok(Table {
            label: label.to_string(),
            kind,
            knots: abscissae.to_vec(),
            pieces,
        })
    }

    /// How expressions print the table.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The interpolation.
    pub fn interpolation(&self) -> Interpolation {
        self.kind
    }

    /// The number of samples.
    pub fn samples(&self) -> usize {
        self.knots.len()
    }

    /// The first and last abscissa: where the table has values.
    pub fn range(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// Whether `x` lies in [`Table::range`], up to a rounding margin of 10⁻⁹ of its length
    /// (a step that ends at the last sample may land a rounding error beyond it).
    pub fn covers(&self, x: f64) -> bool {
        let (a, b) = self.range();
        let margin = 1e-9 * (b - a);
        x >= a - margin && x <= b + margin
    }

    /// The `order`-th derivative of the interpolant at `x` (0 for the value); NaN outside the
    /// range ([`Table::covers`]) and for a NaN `x`.
    pub fn eval(&self, x: f64, order: u8) -> f64 {
        if !self.covers(x) {
            return f64::NAN;
        }
        // The piece whose left knot is the last one at or before x (the end pieces reach out
        // over the rounding margin).
        let i = self
            .knots
            .partition_point(|&k| k <= x)
            .clamp(1, self.pieces.len())
            - 1;
        let u = x - self.knots[i];
        let [c0, c1, c2, c3] = self.pieces[i];
        match order {
            0 => c0 + u * (c1 + u * (c2 + u * c3)),
            1 => c1 + u * (2.0 * c2 + u * 3.0 * c3),
            2 => 2.0 * c2 + 6.0 * c3 * u,
            3 => 6.0 * c3,
            _ => 0.0,
        }
    }
}

impl Pool {
    /// Stores a tabulated function; [`Pool::table`] builds its nodes.
    pub fn add_table(&mut self, table: Arc<Table>) -> TableId {
        // The same table loaded twice (two models compared in one pool) is one table.
        if let Some(i) = self
            .tables
            .iter()
            .position(|t| Arc::ptr_eq(t, &table) || **t == *table)
        {
            return TableId(i as u32);
        }
        self.tables.push(table);
        TableId(self.tables.len() as u32 - 1)
    }

    /// The tabulated function behind a handle.
    pub fn table_data(&self, id: TableId) -> &Arc<Table> {
        &self.tables[id.0 as usize]
    }

    /// Every tabulated function, by [`TableId`] order.
    pub fn tables(&self) -> &[Arc<Table>] {
        &self.tables
    }

    /// The `order`-th derivative of the table `id` at `arg`: zero above the interpolation's
    /// degree, folded when `arg` is a number inside the table's range.
    pub fn table(&mut self, id: TableId, order: u8, arg: Expr) -> Expr {
        let data = &self.tables[id.0 as usize];
        if order > data.interpolation().degree() {
            return self.num(0.0);
        }
        if let Some(x) = self.as_num(arg) {
            let v = data.eval(x, order);
            if v.is_finite() {
                return self.num(v);
            }
        }
        self.intern(Node::Table(id, order, arg))
    }
}

/// Why `table` has no value at `x`: it lies outside the samples.
pub fn outside(table: &Table, x: f64) -> String {
    let (a, b) = table.range();
    format!(
        "`{}` is tabulated from {a} to {b}, not at {x}",
        table.label()
    )
}

/// The pieces of the not-a-knot cubic spline through at least four samples.
///
/// The unknowns are the slopes sᵢ at the knots. With hᵢ = xᵢ₊₁ − xᵢ and δᵢ = (yᵢ₊₁ − yᵢ)/hᵢ,
/// C² continuity at each inner knot gives hᵢ sᵢ₋₁ + 2(hᵢ₋₁ + hᵢ) sᵢ + hᵢ₋₁ sᵢ₊₁ =
/// 3(hᵢ δᵢ₋₁ + hᵢ₋₁ δᵢ); continuity of the third derivative at x₁ and at xₙ₋₂ closes the
/// system with one row at each end (de Boor, ch. IV). The system is tridiagonal and the
/// elimination needs no pivoting: the inner rows are diagonally dominant, and the end rows
/// leave positive pivots after them.
fn cubic_pieces(x: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    // Row i: sub[i]·s[i−1] + diag[i]·s[i] + sup[i]·s[i+1] = rhs[i].
    let (mut sub, mut diag, mut sup, mut rhs) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (h0, h1) = (h[0], h[1]);
    diag[0] = h1;
    sup[0] = h0 + h1;
    rhs[0] = ((h0 + 2.0 * (h0 + h1)) * h1 * d[0] + h0 * h0 * d[1]) / (h0 + h1);
    for i in 1..n - 1 {
        sub[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i - 1];
        rhs[i] = 3.0 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
    }
    let (a, b) = (h[n - 3], h[n - 2]);
    sub[n - 1] = a + b;
    diag[n - 1] = a;
    rhs[n - 1] = (b * b * d[n - 3] + (2.0 * (a + b) + b) * a * d[n - 2]) / (a + b);
    // Forward elimination, then back substitution (the Thomas algorithm).
    for i in 1..n {
        let f = sub[i] / diag[i - 1];
        diag[i] -= f * sup[i - 1];
        rhs[i] -= f * rhs[i - 1];
    }
    let mut s = vec![0.0; n];
    s[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        s[i] = (rhs[i] - sup[i] * s[i + 1]) / diag[i];
    }
    (0..n - 1)
        .map(|i| {
            let c2 = (3.0 * d[i] - 2.0 * s[i] - s[i + 1]) / h[i];
            let c3 = (s[i] + s[i + 1] - 2.0 * d[i]) / (h[i] * h[i]);
            [y[i], s[i], c2, c3]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uneven abscissae in [0, 2].
    fn uneven(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let u = i as f64 / (n - 1) as f64;
                2.0 * u + 0.05 * (7.0 * u).sin() * u * (1.0 - u)
            })
            .collect()
    }

    #[test]
    fn the_cubic_spline_reproduces_a_cubic_with_its_derivatives() {
        let p = |x: f64| 1.5 - 2.0 * x + 0.75 * x * x - 0.4 * x * x * x;
        let dp = |x: f64| -2.0 + 1.5 * x - 1.2 * x * x;
        let ddp = |x: f64| 1.5 - 2.4 * x;
        for n in [4, 5, 9, 40] {
            let x = uneven(n);
            let y: Vec<f64> = x.iter().map(|&v| p(v)).collect();
            let t = Table::new("p", &x, &y, Interpolation::Cubic).unwrap();
            for k in 0..=100 {
                let v = 2.0 * k as f64 / 100.0;
                assert!((t.eval(v, 0) - p(v)).abs() < 1e-12, "n = {n}, x = {v}");
                assert!((t.eval(v, 1) - dp(v)).abs() < 1e-11, "n = {n}, x = {v}");
                assert!((t.eval(v, 2) - ddp(v)).abs() < 1e-10, "n = {n}, x = {v}");
                assert!((t.eval(v, 3) + 2.4).abs() < 1e-9, "n = {n}, x = {v}");
                assert_eq!(t.eval(v, 4), 0.0);
            }
        }
    }

    #[test]
    fn the_linear_table_joins_the_samples_by_lines() {
        let t = Table::new(
            "u",
            &[0.0, 1.0, 3.0],
            &[0.0, 2.0, 1.0],
            Interpolation::Linear,
        )
        .unwrap();
        assert_eq!(t.eval(0.5, 0), 1.0);
        assert_eq!(t.eval(2.0, 0), 1.5);
        assert_eq!(t.eval(2.0, 1), -0.5);
        assert_eq!(t.eval(2.0, 2), 0.0);
        assert_eq!(t.eval(3.0, 0), 1.0);
    }

    /// The error on sin at spacing h and h/2: the ratio is 2^p for an O(hᵖ) error.
    fn order_observed(order: u8) -> f64 {
        let error = |n: usize| {
            let x: Vec<f64> = (0..n).map(|i| 4.0 * i as f64 / (n - 1) as f64).collect();
            let y: Vec<f64> = x.iter().map(|v| (3.0 * v).sin()).collect();
            let t = Table::new("s", &x, &y, Interpolation::Cubic).unwrap();
            (0..=1000)
                .map(|k| {
                    let v = 4.0 * k as f64 / 1000.0;
                    let exact = 3f64.powi(i32::from(order))
                        * match order % 4 {
                            0 => (3.0 * v).sin(),
                            1 => (3.0 * v).cos(),
                            2 => -(3.0 * v).sin(),
                            _ => -(3.0 * v).cos(),
                        };
                    (t.eval(v, order) - exact).abs()
                })
                .fold(0.0, f64::max)
        };
        (error(101) / error(201)).log2()
    }

    #[test]
    fn the_cubic_spline_converges_at_orders_four_three_two() {
        for (order, expected) in [(0, 4.0), (1, 3.0), (2, 2.0)] {
            let p = order_observed(order);
            assert!((p - expected).abs() < 0.15, "derivative {order}: order {p}");
        }
    }

    #[test]
    fn outside_its_range_a_table_has_no_value() {
        let t = Table::new("u", &[0.0, 1.0, 2.0, 3.0], &[0.0; 4], Interpolation::Cubic).unwrap();
        assert!(t.eval(-0.1, 0).is_nan());
        assert!(t.eval(3.1, 1).is_nan());
        assert!(t.eval(f64::NAN, 0).is_nan());
        // A rounding error past the end is the end.
        assert_eq!(t.eval(3.0 + 1e-12, 0), 0.0);
        assert_eq!(t.range(), (0.0, 3.0));
    }

    #[test]
    fn a_table_in_an_expression_differentiates_evaluates_and_prints() {
        use crate::{Leaf, Pool, Tape};
        use std::sync::Arc;
        let mut pool = Pool::new();
        // A cubic is reproduced exactly, so every derivative has a closed form.
        let x: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.1).collect();
        let y: Vec<f64> = x.iter().map(|v| v * v * v).collect();
        let table = Table::new("u", &x, &y, Interpolation::Cubic).unwrap();
        let id = pool.add_table(Arc::new(table));
        let t = pool.time();
        let k = pool.sym("k", 0);
        let two = pool.num(2.0);
        let two_t = pool.mul([two, t]);
        let u = pool.table(id, 0, two_t);
        let e = pool.mul([k, u]);
        let de = pool.dt(e, &|_| false);
        let dde = pool.dt(de, &|_| false);
        assert_eq!(pool.to_text(e), "k*u(2*t)");
        assert_eq!(pool.to_text(de), "2*k*u'(2*t)");
        assert_eq!(pool.to_text(dde), "4*k*u''(2*t)");
        assert_eq!(
            pool.to_latex(de),
            "2 k \\operatorname{u}'\\left(2 t\\right)"
        );
        let d4 = (0..4).fold(e, |d, _| pool.dt(d, &|_| false));
        assert!(pool.is_num(d4, 0.0), "a cubic's fourth derivative is zero");
        // A number inside the range folds.
        let one = pool.num(1.0);
        let folded = pool.table(id, 0, one);
        assert!(pool.is_num(folded, 1.0));

        // k = 3, t = 1.3: u(2.6) = 2.6³, and its derivatives by t.
        let (kv, tv) = (3.0, 1.3);
        let lookup = |l: Leaf| match l {
            Leaf::Time => Some(tv),
            _ => Some(kv),
        };
        let want = [
            kv * 2.6f64.powi(3),
            kv * 2.0 * 3.0 * 2.6 * 2.6,
            kv * 4.0 * 6.0 * 2.6,
        ];
        let inputs = [pool.sym_leaf("k", 0), Leaf::Time];
        let tape = Tape::compile(&pool, &[e, de, dde], &inputs).unwrap();
        let (mut ws, mut out) = (tape.workspace(), [0.0; 3]);
        tape.eval(&[kv, tv], &mut ws, &mut out);
        let mut batch = tape.batch_workspace(2);
        let mut lanes = [0.0; 6];
        tape.eval_batch(&[kv, kv, tv, tv], &mut batch, &mut lanes);
        for (i, (&w, root)) in want.iter().zip([e, de, dde]).enumerate() {
            let v = pool.eval(root, &lookup).unwrap();
            assert!((v - w).abs() < 1e-9 * w.abs(), "{i}: {v} against {w}");
            assert_eq!(
                out[i].to_bits(),
                v.to_bits(),
                "{i}: the tape equals the pool"
            );
            assert_eq!(lanes[2 * i].to_bits(), v.to_bits(), "{i}: a batch lane");
        }

        // Past the end (2t = 5 > 4.9): both evaluations say where the table ends.
        let late = |l: Leaf| match l {
            Leaf::Time => Some(2.5),
            _ => Some(kv),
        };
        let err = pool.eval(e, &late).unwrap_err();
        assert_eq!(err.message, "`u` is tabulated from 0 to 4.9, not at 5");
        let err = tape
            .eval_checked(&[kv, 2.5], &mut ws, &mut out)
            .unwrap_err();
        assert_eq!(err.message, "`u` is tabulated from 0 to 4.9, not at 5");
        tape.eval(&[kv, 2.5], &mut ws, &mut out);
        assert!(out[0].is_nan());
    }

    #[test]
    fn bad_samples_are_named() {
        let e = Table::new("u", &[0.0, 1.0, 1.0, 2.0], &[0.0; 4], Interpolation::Cubic);
        assert!(matches!(e, Err(TableError::NotIncreasing { index: 2, .. })));
        let e = Table::new("u", &[0.0, 1.0, 2.0], &[0.0; 3], Interpolation::Cubic).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cubic interpolation needs at least 4 samples, not 3"
        );
        let e = Table::new("u", &[0.0, 1.0], &[0.0, f64::NAN], Interpolation::Linear);
        assert!(matches!(e, Err(TableError::NotFinite { index: 1, .. })));
        let e = Table::new("u", &[0.0, 1.0], &[0.0], Interpolation::Linear);
        assert!(matches!(e, Err(TableError::Lengths { .. })));
    }
}
