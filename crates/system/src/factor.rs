//! Factoring a [`Sparse`] matrix and solving with it: densely (with the banded shortcut of
//! [`Lu`]) up to [`DENSE_LIMIT`] rows, by faer's sparse LU above, so that a 10,000-mass
//! chain's iteration matrix costs O(n) memory instead of an 800 MB dense copy.
//!
//! The sparse path factors Aᵀ, whose compressed columns are A's compressed rows (no copy),
//! and solves with its transpose. The symbolic analysis (fill-reducing ordering, elimination
//! tree) is done once per pattern; refactoring the same pattern (a Newton iteration, a new step
//! size) only recomputes the numbers, in workspace kept from the first time.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};

use crate::linalg::{Dense, Lu, Singular};
use crate::sparse::Sparse;

/// The largest matrix factored densely (32 MB); larger ones take the sparse LU.
pub const DENSE_LIMIT: usize = 2000;

/// An LU factorisation of a [`Sparse`] matrix, with the workspace to redo it.
#[derive(Debug, Default)]
pub struct Factor {
    n: usize,
    dense: Option<(Dense, Lu)>,
    sparse: Option<SparseLu>,
    scratch: Vec<f64>,
    ones: Vec<f64>,
}

/// faer's sparse LU of Aᵀ for one pattern.
struct SparseLu {
    /// The pattern it was analysed for (compressed rows of A).
    start: Vec<usize>,
    cols: Vec<usize>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    buffer: MemBuffer,
}

impl std::fmt::Debug for SparseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseLu")
            .field("n", &(self.start.len().saturating_sub(1)))
            .field("nnz", &self.cols.len())
            .finish_non_exhaustive()
    }
}

impl Clone for Factor {
    /// A fresh workspace of the same size (factor again before solving).
    fn clone(&self) -> Self {
        Factor::default()
    }
}

impl Factor {
    /// An empty factorisation.
    pub fn new() -> Self {
        Factor::default()
    }

    /// Whether `n`×`n` matrices are factored densely.
    pub fn is_dense(n: usize) -> bool {
        n <= DENSE_LIMIT
    }

    /// Factors `a`. A singular matrix (a zero or vanishing pivot, or a factorisation that does
    /// not reproduce A·1) is an error.
    pub fn factor(&mut self, a: &Sparse) -> Result<(), Singular> {
        let n = a.n();
        self.n = n;
        self.scratch.resize(n, 0.0);
        if Factor::is_dense(n) {
            let (d, lu) = self
                .dense
                .get_or_insert_with(|| (Dense::zeros(n), Lu::new(n)));
            if d.n() != n {
                *d = Dense::zeros(n);
                *lu = Lu::new(n);
            }
            d.fill_zero();
            for (i, j, v) in a.entries() {
                d[(i, j)] = v;
            }
            return lu.factor(d);
        }
        let reuse = self
            .sparse
            .as_ref()
            .is_some_and(|s| a.row_starts() == s.start && a.columns() == s.cols);
        if !reuse {
            self.sparse = Some(SparseLu::analyse(a)?);
        }
        let norm = a.norm_inf();
        let singular = |column: usize| Singular {
            column,
            pivot: 0.0,
            norm,
        };
        let s = self.sparse.as_mut().ok_or_else(|| singular(0))?;
        // A's rows are Aᵀ's columns (the pattern was checked equal to the analysed one).
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, a.row_starts(), None, a.columns());
        let transposed = SparseColMatRef::new(pattern, a.values());
        s.symbolic
            .factorize_numeric_lu(
                &mut s.numeric,
                transposed,
                Par::Seq,
                MemStack::new(&mut s.buffer),
                Default::default(),
            )
            .map_err(|e| match e {
                faer::sparse::linalg::LuError::SymbolicSingular { index } => singular(index),
                faer::sparse::linalg::LuError::Generic(_) => singular(0),
            })?;
        // A zero pivot is not reported by the numeric factorisation (its reciprocal is
        // infinite): solve A x = A·1 and check x = 1.
        let mut x = std::mem::take(&mut self.scratch);
        self.ones.resize(n, 1.0);
        a.mul_vec(&self.ones, &mut x);
        self.solve(&mut x);
        let bad = x
            .iter()
            .position(|v| !v.is_finite() || (v - 1.0).abs() > 0.5);
        self.scratch = x;
        match bad {
            Some(k) => Err(singular(k)),
            None => Ok(()),
        }
    }

    /// Solves A·x = b in place with the last factorisation.
    pub fn solve(&mut self, b: &mut [f64]) {
        if let Some((_, lu)) = self.dense.as_ref().filter(|_| Factor::is_dense(self.n)) {
            lu.solve(b, &mut self.scratch);
            return;
        }
        let Some(s) = self.sparse.as_mut() else {
            return;
        };
        let n = self.n;
        let lu = LuRef::new_unchecked(&s.symbolic, &s.numeric);
        lu.solve_transpose_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(&mut s.buffer),
        );
    }

    /// Whether the last factorisation was dense and banded ([`Lu::is_banded`]).
    pub fn is_banded(&self) -> bool {
        self.dense.as_ref().is_some_and(|(_, lu)| lu.is_banded()) && Factor::is_dense(self.n)
    }
}

impl SparseLu {
    /// The symbolic analysis of A's pattern, and workspace for factoring and solving.
    fn analyse(a: &Sparse) -> Result<SparseLu, Singular> {
        let n = a.n();
        let fail = |column| Singular {
            column,
            pivot: 0.0,
            norm: a.norm_inf(),
        };
        let (start, cols) = (a.row_starts().to_vec(), a.columns().to_vec());
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &start, None, &cols);
        let symbolic = factorize_symbolic_lu(pattern, Default::default()).map_err(|_| fail(0))?;
        let need = StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let buffer = MemBuffer::try_new(need).map_err(|_| fail(0))?;
        Ok(SparseLu {
            start,
            cols,
            symbolic,
            numeric: NumericLu::new(),
            buffer,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tridiagonal n×n matrix (a chain's stiffness plus a diagonal shift) and a right-hand
    /// side whose solution is known.
    fn chain(n: usize, shift: f64) -> (Sparse, Vec<f64>, Vec<f64>) {
        let mut a = Sparse::with_pattern(
            n,
            (0..n).flat_map(|i| [(i, i.saturating_sub(1)), (i, i), (i, (i + 1).min(n - 1))]),
        );
        for i in 0..n {
            a[(i, i)] = 2.0 + shift;
            if i > 0 {
                a[(i, i - 1)] = -1.0;
            }
            if i + 1 < n {
                a[(i, i + 1)] = -1.3;
            }
        }
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let mut b = vec![0.0; n];
        a.mul_vec(&x, &mut b);
        (a, x, b)
    }

    #[test]
    fn dense_and_sparse_paths_solve_the_same_systems() {
        for n in [5, DENSE_LIMIT, DENSE_LIMIT + 1, 10_000] {
            let (a, x, mut b) = chain(n, 0.5);
            let mut f = Factor::new();
            f.factor(&a).unwrap();
            f.solve(&mut b);
            let err = b
                .iter()
                .zip(&x)
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-12, "n = {n}: error {err}");
            // The same pattern again with other values reuses the analysis.
            let (a2, x2, mut b2) = chain(n, 3.0);
            f.factor(&a2).unwrap();
            f.solve(&mut b2);
            let err = b2
                .iter()
                .zip(&x2)
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-12, "n = {n}, refactored: error {err}");
        }
    }

    #[test]
    fn singular_matrices_are_reported_on_both_paths() {
        for n in [4, DENSE_LIMIT + 3] {
            let mut a = Sparse::with_pattern(n, (0..n).map(|i| (i, i)));
            for i in 0..n {
                a[(i, i)] = 1.0;
            }
            a[(2, 2)] = 0.0;
            assert!(Factor::new().factor(&a).is_err(), "n = {n}");
        }
    }
}
