//! Square matrices with a fixed pattern of entries, stored by rows (compressed sparse rows).
//!
//! The solvers' matrices (M, C, K, a Jacobian, an iteration matrix) have a pattern known from
//! the equations' structure before any number is computed, and it never changes during a
//! solve: a chain of N masses has 3N entries in K, not N². So a [`Sparse`] is built once from
//! its pattern and its values are then overwritten in place; matrices on one pattern combine
//! entry by entry (`a·M + b·C + c·K`). Small problems get a full pattern (every entry), and
//! [`crate::factor::Factor`] factors those densely.

use std::ops::{Index, IndexMut};

use crate::linalg::Dense;

/// A square matrix whose structurally nonzero entries are fixed at construction.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sparse {
    n: usize,
    /// Row i's entries are `start[i]..start[i + 1]` of `cols` and `values`.
    start: Vec<usize>,
    /// Their columns, ascending within each row.
    cols: Vec<usize>,
    values: Vec<f64>,
}

impl Sparse {
    /// An n×n matrix with zeros at the given (row, column) positions (repeats allowed).
    ///
    /// # Panics
    /// When a position lies outside the matrix.
    pub fn with_pattern(n: usize, entries: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let mut entries: Vec<(usize, usize)> = entries.into_iter().collect();
        assert!(
            entries.iter().all(|&(i, j)| i < n && j < n),
            "an entry outside the {n}×{n} matrix"
        );
        entries.sort_unstable();
        entries.dedup();
        let mut start = vec![0; n + 1];
        for &(i, _) in &entries {
            start[i + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        Sparse {
            n,
            start,
            cols: entries.iter().map(|&(_, j)| j).collect(),
            values: vec![0.0; entries.len()],
        }
    }

    /// Every entry of an n×n matrix (the pattern of a dense matrix), all zero.
    pub fn full(n: usize) -> Self {
        Sparse::with_pattern(n, (0..n).flat_map(|i| (0..n).map(move |j| (i, j))))
    }

    /// The identity's pattern and values.
    pub fn identity(n: usize) -> Self {
        let mut a = Sparse::with_pattern(n, (0..n).map(|i| (i, i)));
        a.values.fill(1.0);
        a
    }

    /// The nonzero entries of a dense matrix.
    pub fn from_dense(d: &Dense) -> Self {
        let n = d.n();
        let mut a = Sparse::with_pattern(
            n,
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .filter(|&(i, j)| d[(i, j)] != 0.0),
        );
        for i in 0..n {
            for k in a.start[i]..a.start[i + 1] {
                a.values[k] = d[(i, a.cols[k])];
            }
        }
        a
    }

    /// The number of rows and columns.
    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }

    /// The number of stored entries.
    #[inline]
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Where entry (i, j) is stored, when it is in the pattern.
    #[inline]
    pub fn find(&self, i: usize, j: usize) -> Option<usize> {
        let (a, b) = (self.start[i], self.start[i + 1]);
        self.cols[a..b].binary_search(&j).ok().map(|k| a + k)
    }

    /// Entry (i, j): zero outside the pattern.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.find(i, j).map_or(0.0, |k| self.values[k])
    }

    /// Where each row's entries start (n + 1 offsets; the compressed-row layout).
    #[inline]
    pub fn row_starts(&self) -> &[usize] {
        &self.start
    }

    /// The column of every stored entry, row by row.
    #[inline]
    pub fn columns(&self) -> &[usize] {
        &self.cols
    }

    /// The stored values, row by row.
    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The stored values, to overwrite in place.
    #[inline]
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Row i: its columns and values.
    #[inline]
    pub fn row(&self, i: usize) -> (&[usize], &[f64]) {
        let (a, b) = (self.start[i], self.start[i + 1]);
        (&self.cols[a..b], &self.values[a..b])
    }

    /// Every stored entry as (row, column, value), row by row.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.n).flat_map(move |i| {
            (self.start[i]..self.start[i + 1]).map(move |k| (i, self.cols[k], self.values[k]))
        })
    }

    /// Sets every stored value to zero (the pattern stays).
    pub fn fill_zero(&mut self) {
        self.values.fill(0.0);
    }

    /// Whether both matrices have the same pattern (then they combine entry by entry).
    pub fn same_pattern(&self, other: &Sparse) -> bool {
        self.n == other.n && self.start == other.start && self.cols == other.cols
    }

    /// The union of the patterns of several n×n matrices, all zero.
    pub fn union(n: usize, parts: &[&Sparse]) -> Sparse {
        Sparse::with_pattern(
            n,
            parts
                .iter()
                .flat_map(|p| p.entries().map(|(i, j, _)| (i, j))),
        )
    }

    /// For each stored entry of `self`, its position in `wider`, whose pattern contains it.
    ///
    /// # Panics
    /// When `wider`'s pattern does not contain `self`'s.
    pub fn positions_in(&self, wider: &Sparse) -> Vec<usize> {
        self.entries()
            .map(|(i, j, _)| {
                wider
                    .find(i, j)
                    .unwrap_or_else(|| panic!("entry ({i}, {j}) is not in the wider pattern"))
            })
            .collect()
    }

    /// out = A·x.
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate().take(self.n) {
            let (a, b) = (self.start[i], self.start[i + 1]);
            *o = self.cols[a..b]
                .iter()
                .zip(&self.values[a..b])
                .map(|(&j, v)| v * x[j])
                .sum();
        }
    }

    /// The principal submatrix of the rows and columns `keep` (in that order).
    pub fn submatrix(&self, keep: &[usize]) -> Sparse {
        let mut at = vec![usize::MAX; self.n];
        for (new, &old) in keep.iter().enumerate() {
            at[old] = new;
        }
        let entries: Vec<(usize, usize, f64)> = self
            .entries()
            .filter(|&(i, j, _)| at[i] != usize::MAX && at[j] != usize::MAX)
            .map(|(i, j, v)| (at[i], at[j], v))
            .collect();
        let mut out = Sparse::with_pattern(keep.len(), entries.iter().map(|&(i, j, _)| (i, j)));
        for (i, j, v) in entries {
            out[(i, j)] = v;
        }
        out
    }

    /// The dense form.
    pub fn to_dense(&self) -> Dense {
        let mut d = Dense::zeros(self.n);
        for (i, j, v) in self.entries() {
            d[(i, j)] = v;
        }
        d
    }

    /// The dense form as faer's matrix (the dense type outside this crate).
    pub fn to_mat(&self) -> faer::Mat<f64> {
        let mut d = faer::Mat::zeros(self.n, self.n);
        for (i, j, v) in self.entries() {
            d[(i, j)] = v;
        }
        d
    }

    /// Whether every stored value off the diagonal is zero.
    pub fn is_diagonal(&self) -> bool {
        self.entries().all(|(i, j, v)| i == j || v == 0.0)
    }

    /// The largest absolute row sum.
    pub fn norm_inf(&self) -> f64 {
        (0..self.n)
            .map(|i| self.row(i).1.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// The bytes its storage takes.
    pub fn bytes(&self) -> usize {
        self.values.len() * 16 + self.start.len() * 8
    }
}

impl Index<(usize, usize)> for Sparse {
    type Output = f64;

    /// Entry (i, j).
    ///
    /// # Panics
    /// When (i, j) is not in the pattern.
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        let k = self
            .find(i, j)
            .unwrap_or_else(|| panic!("entry ({i}, {j}) is not in the pattern"));
        &self.values[k]
    }
}

impl IndexMut<(usize, usize)> for Sparse {
    /// Entry (i, j), to write.
    ///
    /// # Panics
    /// When (i, j) is not in the pattern.
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        let k = self
            .find(i, j)
            .unwrap_or_else(|| panic!("entry ({i}, {j}) is not in the pattern"));
        &mut self.values[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pattern_holds_its_entries_once_in_row_order() {
        let mut a = Sparse::with_pattern(3, [(2, 0), (0, 1), (0, 1), (1, 1), (0, 0)]);
        assert_eq!(a.nnz(), 4);
        a[(0, 1)] = 2.0;
        a[(2, 0)] = -1.0;
        assert_eq!(a.get(0, 1).to_bits(), 2f64.to_bits());
        assert_eq!(a.get(1, 0).to_bits(), 0f64.to_bits());
        let listed: Vec<(usize, usize)> = a.entries().map(|(i, j, _)| (i, j)).collect();
        assert_eq!(listed, [(0, 0), (0, 1), (1, 1), (2, 0)]);
        let mut out = [0.0; 3];
        a.mul_vec(&[1.0, 10.0, 100.0], &mut out);
        assert_eq!(out.map(f64::to_bits), [20.0, 0.0, -1.0].map(f64::to_bits));
    }

    #[test]
    fn dense_round_trip_submatrix_and_union() {
        let d = Dense::from_rows(&[
            vec![4.0, 0.0, 1.0],
            vec![0.0, 0.0, 0.0],
            vec![2.0, 0.0, 3.0],
        ]);
        let a = Sparse::from_dense(&d);
        assert_eq!(a.nnz(), 4);
        assert_eq!(a.to_dense(), d);
        let sub = a.submatrix(&[2, 0]);
        assert_eq!(
            sub.to_dense(),
            Dense::from_rows(&[vec![3.0, 2.0], vec![1.0, 4.0]])
        );
        let u = Sparse::union(3, &[&a, &Sparse::identity(3)]);
        assert_eq!(u.nnz(), 5);
        let at = a.positions_in(&u);
        assert!(at.iter().all(|&k| k < u.nnz()));
        assert!(!a.is_diagonal() && Sparse::identity(3).is_diagonal());
    }
}
