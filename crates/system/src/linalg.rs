//! Small dense linear algebra: row-major square matrices and an LU factorisation with partial
//! pivoting that factors and solves in place, so a solver allocates its matrices once and never
//! inside a step; and [`complex`], the one solver of complex systems (the dynamic stiffness
//! K − ω²M + iωC of steady states and frequency responses).
//!
//! These are this crate's kernels and the integrators' (`sulky-ode` reads [`Dense`] and
//! [`Rect`] in [`crate::Lti`], [`crate::LinearRhs`] and the forcing fit). Dense M, C and K leave
//! the crate as faer's `Mat<f64>` ([`crate::Mechanical::matrices`]), the workspace's dense type.

pub mod band;
pub mod complex;

/// A dense square matrix, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Dense {
    n: usize,
    data: Vec<f64>,
}

impl Dense {
    /// The n×n zero matrix.
    pub fn zeros(n: usize) -> Self {
        Dense {
            n,
            data: vec![0.0; n * n],
        }
    }

    /// The n×n identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Dense::zeros(n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// From rows (each of length `rows.len()`).
    pub fn from_rows(rows: &[Vec<f64>]) -> Self {
        let n = rows.len();
        let mut m = Dense::zeros(n);
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), n, "row {i} of a square matrix");
            m.row_mut(i).copy_from_slice(row);
        }
        m
    }

    /// The number of rows (and columns).
    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }

    /// Row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.n..(i + 1) * self.n]
    }

    /// Row `i`, mutable.
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.data[i * self.n..(i + 1) * self.n]
    }

    /// Sets every entry to zero.
    pub fn fill_zero(&mut self) {
        self.data.fill(0.0);
    }

    /// `self ← other` (same size).
    pub fn copy_from(&mut self, other: &Dense) {
        self.data.copy_from_slice(&other.data);
    }

    /// out = self · x.
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        rows_times(&self.data, self.n, x, out);
    }

    /// out = self · other (out must not alias either operand).
    pub fn mul_into(&self, other: &Dense, out: &mut Dense) {
        let n = self.n;
        out.fill_zero();
        for i in 0..n {
            for k in 0..n {
                let a = self.data[i * n + k];
                if a == 0.0 {
                    continue;
                }
                let (src, dst) = (other.row(k), &mut out.data[i * n..(i + 1) * n]);
                for (d, s) in dst.iter_mut().zip(src) {
                    *d += a * s;
                }
            }
        }
    }

    /// The largest absolute row sum (the ∞-norm).
    pub fn norm_inf(&self) -> f64 {
        (0..self.n)
            .map(|i| self.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// The largest absolute column sum (the 1-norm).
    pub fn norm_1(&self) -> f64 {
        (0..self.n)
            .map(|j| (0..self.n).map(|i| self[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// `self ← a·self + b·other`.
    pub fn axpby(&mut self, a: f64, b: f64, other: &Dense) {
        for (s, o) in self.data.iter_mut().zip(&other.data) {
            *s = a * *s + b * o;
        }
    }

    /// Whether only the diagonal is nonzero.
    pub fn is_diagonal(&self) -> bool {
        (0..self.n).all(|i| {
            self.row(i)
                .iter()
                .enumerate()
                .all(|(j, &v)| i == j || v == 0.0)
        })
    }

    /// All entries, row-major.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
}

impl Default for Dense {
    fn default() -> Self {
        Dense::zeros(0)
    }
}

impl Default for Rect {
    fn default() -> Self {
        Rect::zeros(0, 0)
    }
}

impl std::ops::Index<(usize, usize)> for Dense {
    type Output = f64;
    #[inline]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * self.n + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Dense {
    #[inline]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * self.n + j]
    }
}

/// `dst ← src`. A small system's few values are copied one by one, since a call to `memcpy`
/// costs more than such a copy.
///
/// # Panics
/// When the lengths differ.
#[inline(always)]
pub(crate) fn copy(dst: &mut [f64], src: &[f64]) {
    match (dst, src) {
        ([d], [s]) => *d = *s,
        ([d0, d1], [s0, s1]) => (*d0, *d1) = (*s0, *s1),
        ([d0, d1, d2], [s0, s1, s2]) => (*d0, *d1, *d2) = (*s0, *s1, *s2),
        ([d0, d1, d2, d3], [s0, s1, s2, s3]) => (*d0, *d1, *d2, *d3) = (*s0, *s1, *s2, *s3),
        (dst, src) => dst.copy_from_slice(src),
    }
}

/// The dot product.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// out_i = Σ_j a_ij x_j for the row-major `a` with `cols` columns and out.len() rows. Each row
/// is summed as [`dot`] sums it (in column order from −0, the neutral element `Iterator::sum`
/// starts from), so the values are the same; four rows run side by side, so that four sums are
/// in flight instead of one chain of dependent additions.
fn rows_times(a: &[f64], cols: usize, x: &[f64], out: &mut [f64]) {
    if cols == 0 {
        // Empty sums (a system with no states of one kind, as a model without masses).
        out.fill(-0.0);
        return;
    }
    let x = &x[..cols];
    let rows = out.len();
    let a = &a[..rows * cols];
    let mut blocks = out.chunks_exact_mut(4);
    for (o, block) in (&mut blocks).zip(a.chunks_exact(4 * cols)) {
        let (r0, rest) = block.split_at(cols);
        let (r1, rest) = rest.split_at(cols);
        let (r2, r3) = rest.split_at(cols);
        let mut acc = [-0.0f64; 4];
        for j in 0..cols {
            acc[0] += r0[j] * x[j];
            acc[1] += r1[j] * x[j];
            acc[2] += r2[j] * x[j];
            acc[3] += r3[j] * x[j];
        }
        o.copy_from_slice(&acc);
    }
    let done = rows - blocks.into_remainder().len();
    for (i, o) in out.iter_mut().enumerate().skip(done) {
        *o = dot(&a[i * cols..(i + 1) * cols], x);
    }
}

/// The matrix was singular to working precision at this pivot.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the matrix is singular (pivot {column} is {pivot:e} against a norm of {norm:e})")]
pub struct Singular {
    /// The column whose pivot vanished.
    pub column: usize,
    /// The pivot found (its modulus, for a complex matrix).
    pub pivot: f64,
    /// What the pivot was measured against: the matrix's ∞-norm for [`Lu`], the size of the
    /// entries before cancellation for [`complex::ComplexLu`].
    pub norm: f64,
}

/// An LU factorisation with partial pivoting, P·A = L·U, stored in place.
///
/// A matrix whose nonzeros lie in a narrow band around the diagonal (a chain's iteration
/// matrix is tridiagonal) is factored within the band: O(n·p·q) work for p subdiagonals and q
/// superdiagonals instead of O(n³), and O(n·(p + q)) per solve instead of O(n²). The row
/// interchanges then act only from the diagonal rightwards, as in LAPACK's `dgbtrf`, so that
/// L's multipliers stay in their band (U gains at most p superdiagonals from the interchanges).
#[derive(Clone, Debug)]
pub struct Lu {
    lu: Dense,
    perm: Vec<usize>,
    /// Set when the last factorisation was banded.
    band: Option<Band>,
}

/// The shape of a banded factorisation.
#[derive(Clone, Debug)]
struct Band {
    /// Subdiagonals of A (and of L).
    lower: usize,
    /// Superdiagonals of U: A's, plus `lower` from the interchanges.
    upper: usize,
    /// The row swapped with row k at step k.
    pivots: Vec<usize>,
    /// The factors' band row by row, `lower + 1 + upper` entries per row (row i, column j at
    /// `i·w + j − i + lower`), so that a solve reads a few contiguous kilobytes rather than a
    /// few entries of every row of the dense n×n storage.
    compact: Vec<f64>,
    /// 1/U_ii: the back substitution multiplies by it, so that its chain of dependent
    /// operations per row has no division (about a third of the latency).
    inv_diagonal: Vec<f64>,
}

/// Gaussian elimination with partial pivoting in place on a row-major n×n matrix, with the
/// pivot at step k sought among rows k..=k + lower and the updates reaching columns up to
/// k + width (for a dense matrix both n − 1). A dense factorisation swaps whole rows, so that
/// P·A = L·U with L permuted too; a banded one swaps only from column k to the band's end
/// (LAPACK's `dgbtrf`), so that L's multipliers stay in their band.
struct Elimination {
    lower: usize,
    width: usize,
    whole_rows: bool,
}

impl Elimination {
    /// Runs it; `pivoted(k, p)` is told the row p chosen at step k. A pivot at or below `tiny`
    /// (or not finite) is singular.
    fn run(
        &self,
        data: &mut [f64],
        n: usize,
        tiny: f64,
        norm: f64,
        mut pivoted: impl FnMut(usize, usize),
    ) -> Result<(), Singular> {
        for k in 0..n {
            let last_row = (k + self.lower).min(n - 1);
            let (mut p, mut best) = (k, data[k * n + k].abs());
            for i in k + 1..=last_row {
                let v = data[i * n + k].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if best <= tiny || best == 0.0 || !best.is_finite() {
                return Err(Singular {
                    column: k,
                    pivot: best,
                    norm,
                });
            }
            let last_col = (k + self.width).min(n - 1);
            if p != k {
                let first = if self.whole_rows { 0 } else { k };
                for j in first..=last_col {
                    data.swap(k * n + j, p * n + j);
                }
            }
            pivoted(k, p);
            let pivot = data[k * n + k];
            for i in k + 1..=last_row {
                let l = data[i * n + k] / pivot;
                data[i * n + k] = l;
                if l == 0.0 {
                    continue;
                }
                let (upper_rows, lower_rows) = data.split_at_mut(i * n);
                let src = &upper_rows[k * n + k + 1..=k * n + last_col];
                for (d, s) in lower_rows[k + 1..=last_col].iter_mut().zip(src) {
                    *d -= l * s;
                }
            }
        }
        Ok(())
    }
}

/// The smallest matrix factored as banded.
const BAND_MIN: usize = 64;

/// The number of subdiagonals and superdiagonals holding a nonzero (a NaN counts).
fn bandwidths(a: &Dense) -> (usize, usize) {
    let n = a.n();
    let (mut lower, mut upper) = (0, 0);
    for i in 0..n {
        let row = a.row(i);
        if let Some(first) = row.iter().position(|&v| v != 0.0) {
            lower = lower.max(i.saturating_sub(first));
        }
        if let Some(last) = row.iter().rposition(|&v| v != 0.0) {
            upper = upper.max(last.saturating_sub(i));
        }
    }
    (lower, upper)
}

impl Lu {
    /// Workspace for n×n factorisations.
    pub fn new(n: usize) -> Self {
        Lu {
            lu: Dense::zeros(n),
            perm: (0..n).collect(),
            band: None,
        }
    }

    /// Whether the last factorisation was done within a band (see the type's documentation).
    pub fn is_banded(&self) -> bool {
        self.band.is_some()
    }

    /// Factors `a` (copied; `a` is left alone). A pivot below n·ε·‖A‖ is reported as singular.
    pub fn factor(&mut self, a: &Dense) -> Result<(), Singular> {
        self.lu.copy_from(a);
        let n = a.n();
        let norm = a.norm_inf();
        let tiny = (n as f64) * f64::EPSILON * norm;
        if n >= BAND_MIN {
            let (lower, upper) = bandwidths(a);
            // Worth it when the band's work, n·p·(p + q), is well below the dense n³/3.
            if 4 * (2 * lower + upper + 1) <= n {
                return self.factor_banded(lower, upper, tiny, norm);
            }
        }
        self.band = None;
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        let perm = &mut self.perm;
        let whole = Elimination {
            lower: n.saturating_sub(1),
            width: n.saturating_sub(1),
            whole_rows: true,
        };
        whole.run(&mut self.lu.data, n, tiny, norm, |k, p| perm.swap(k, p))
    }

    /// Gaussian elimination within the band: at step k the pivot is sought among rows
    /// k..=k + lower, rows are swapped from column k to the band's end, and the update touches
    /// columns up to k + lower + upper only (everything beyond is zero).
    fn factor_banded(
        &mut self,
        lower: usize,
        upper: usize,
        tiny: f64,
        norm: f64,
    ) -> Result<(), Singular> {
        let n = self.lu.n();
        let width = lower + upper;
        // The last factorisation's buffers are reused: a Newton iteration refactors within a
        // step, where nothing allocates once they have their size.
        let (mut pivots, mut compact, mut inv_diagonal) = match self.band.take() {
            Some(b) => (b.pivots, b.compact, b.inv_diagonal),
            None => Default::default(),
        };
        pivots.clear();
        let band = Elimination {
            lower,
            width,
            whole_rows: false,
        };
        band.run(&mut self.lu.data, n, tiny, norm, |_, p| pivots.push(p))?;
        let data = &self.lu.data;
        let w = lower + 1 + width;
        compact.clear();
        compact.resize(n * w, 0.0);
        for (i, row) in compact.chunks_exact_mut(w).enumerate() {
            let first = i.saturating_sub(lower);
            let last = (i + width).min(n - 1);
            let at = first + lower - i;
            row[at..at + last + 1 - first].copy_from_slice(&data[i * n + first..=i * n + last]);
        }
        inv_diagonal.clear();
        inv_diagonal.extend((0..n).map(|i| 1.0 / data[i * n + i]));
        self.band = Some(Band {
            lower,
            upper: width,
            pivots,
            compact,
            inv_diagonal,
        });
        Ok(())
    }

    /// Solves A·x = b in place (`b` becomes x); `scratch` has length n.
    pub fn solve(&self, b: &mut [f64], scratch: &mut [f64]) {
        let n = self.lu.n();
        if let Some(band) = &self.band {
            let (lower, w) = (band.lower, band.lower + 1 + band.upper);
            let at = |i: usize, j: usize| band.compact[i * w + j + lower - i];
            // L with the interchanges in the order they were made, then U.
            for (k, &p) in band.pivots.iter().enumerate() {
                b.swap(k, p);
                let bk = b[k];
                let last_row = (k + lower).min(n - 1);
                for i in k + 1..=last_row {
                    b[i] -= at(i, k) * bk;
                }
            }
            for i in (0..n).rev() {
                let last = (i + band.upper).min(n - 1);
                let row = &band.compact[i * w + lower + 1..i * w + lower + 1 + last - i];
                b[i] = (b[i] - dot(row, &b[i + 1..=last])) * band.inv_diagonal[i];
            }
            return;
        }
        if n == 0 {
            return;
        }
        let x = &mut scratch[..n];
        for (x, &p) in x.iter_mut().zip(&self.perm) {
            *x = b[p];
        }
        // Row i of L (unit diagonal) and of U, by whole rows so that no index is checked.
        let rows = self.lu.data.chunks_exact(n);
        for (i, row) in rows.clone().enumerate() {
            let (done, rest) = x.split_at_mut(i);
            rest[0] -= dot(&row[..i], done);
        }
        for (i, row) in rows.enumerate().rev() {
            let (head, done) = x.split_at_mut(i + 1);
            head[i] = (head[i] - dot(&row[i + 1..], done)) / row[i];
        }
        for (b, &x) in b.iter_mut().zip(&*x) {
            *b = x;
        }
    }

    /// Solves A·X = B column by column, B (n×n) overwritten by X.
    pub fn solve_matrix(&self, b: &mut Dense) {
        let n = b.n();
        let mut col = vec![0.0; n];
        let mut scratch = vec![0.0; n];
        for j in 0..n {
            for i in 0..n {
                col[i] = b[(i, j)];
            }
            self.solve(&mut col, &mut scratch);
            for i in 0..n {
                b[(i, j)] = col[i];
            }
        }
    }
}

/// A dense rectangular matrix, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Rect {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row-major.
    pub data: Vec<f64>,
}

impl Rect {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Rect {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// Entry (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.cols + j]
    }

    /// Sets entry (i, j).
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i * self.cols + j] = v;
    }

    /// Row i.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// out = self · x.
    pub fn mul_vec(&self, x: &[f64], out: &mut [f64]) {
        rows_times(&self.data, self.cols, x, out);
    }

    /// self · other.
    pub fn mul(&self, other: &Rect) -> Rect {
        assert_eq!(self.cols, other.rows, "inner dimensions");
        let mut out = Rect::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.get(i, k);
                if a == 0.0 {
                    continue;
                }
                for j in 0..other.cols {
                    out.data[i * other.cols + j] += a * other.get(k, j);
                }
            }
        }
        out
    }

    /// The rows `rows` and columns `cols` of a square matrix.
    pub fn sub(m: &Dense, rows: &[usize], cols: &[usize]) -> Rect {
        let mut out = Rect::zeros(rows.len(), cols.len());
        for (a, &i) in rows.iter().enumerate() {
            for (b, &j) in cols.iter().enumerate() {
                out.set(a, b, m[(i, j)]);
            }
        }
        out
    }

    /// The square matrix (rows must equal columns).
    pub fn square(&self) -> Dense {
        assert_eq!(self.rows, self.cols, "a square matrix");
        let mut d = Dense::zeros(self.rows);
        d.data.copy_from_slice(&self.data);
        d
    }

    /// Whether every entry is zero.
    pub fn is_zero(&self) -> bool {
        self.data.iter().all(|&v| v == 0.0)
    }
}

impl Lu {
    /// Solves A·X = B for a rectangular B with n rows, B overwritten by X.
    pub fn solve_rect(&self, b: &mut Rect) {
        let n = b.rows;
        self.solve_rect_with(b, &mut vec![0.0; n], &mut vec![0.0; n]);
    }

    /// [`Lu::solve_rect`] with caller-provided buffers of length n (no allocation).
    pub fn solve_rect_with(&self, b: &mut Rect, col: &mut [f64], scratch: &mut [f64]) {
        for j in 0..b.cols {
            for (i, c) in col.iter_mut().enumerate() {
                *c = b.get(i, j);
            }
            self.solve(col, scratch);
            for (i, &c) in col.iter().enumerate() {
                b.set(i, j, c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_by_rows_give_the_values_of_the_dot_products() {
        // Bit for bit, for every row count around the blocks of four, and the sign of a zero
        // sum as `dot` gives it.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (rows, cols) in [(1, 3), (4, 4), (5, 2), (7, 9), (8, 1), (20, 20)] {
            let data: Vec<f64> = (0..rows * cols).map(|_| next()).collect();
            let x: Vec<f64> = (0..cols).map(|_| next()).collect();
            let mut out = vec![f64::NAN; rows];
            rows_times(&data, cols, &x, &mut out);
            for i in 0..rows {
                let want = dot(&data[i * cols..(i + 1) * cols], &x);
                assert_eq!(out[i].to_bits(), want.to_bits(), "{rows}×{cols}, row {i}");
            }
        }
        let negative_zeros = [-0.0; 8];
        let mut out = [1.0; 2];
        rows_times(&negative_zeros, 4, &[1.0; 4], &mut out);
        assert_eq!(out[0].to_bits(), dot(&[-0.0; 4], &[1.0; 4]).to_bits());
    }

    #[test]
    fn lu_solves_a_pivoting_system() {
        let a = Dense::from_rows(&[
            vec![0.0, 2.0, 1.0],
            vec![1.0, 1.0, 0.0],
            vec![3.0, 0.0, 4.0],
        ]);
        let x = [1.0, -2.0, 0.5];
        let mut b = vec![0.0; 3];
        a.mul_vec(&x, &mut b);
        let mut lu = Lu::new(3);
        lu.factor(&a).unwrap();
        let mut s = vec![0.0; 3];
        lu.solve(&mut b, &mut s);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
    }

    /// A banded system that needs row interchanges: the band factorisation gives the
    /// solution (to the residual's rounding) and the dense one's pivots' outcome, and a
    /// singular band is reported at its column.
    #[test]
    fn banded_matrices_are_factored_within_the_band() {
        let n = 200;
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut random = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        // Two subdiagonals, one superdiagonal, a weak diagonal: pivoting is needed.
        let mut a = Dense::zeros(n);
        for i in 0..n {
            for j in i.saturating_sub(2)..=(i + 1).min(n - 1) {
                a[(i, j)] = if i == j { 0.01 * random() } else { random() };
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; n];
        a.mul_vec(&x, &mut b);
        let mut lu = Lu::new(n);
        lu.factor(&a).unwrap();
        assert!(lu.is_banded());
        let mut s = vec![0.0; n];
        let mut banded = b.clone();
        lu.solve(&mut banded, &mut s);
        // The same system with one far entry, which makes it dense.
        let mut d = a.clone();
        d[(0, n - 1)] = 1e-300;
        let mut dense_lu = Lu::new(n);
        dense_lu.factor(&d).unwrap();
        assert!(!dense_lu.is_banded());
        let mut dense = b.clone();
        dense_lu.solve(&mut dense, &mut s);
        for i in 0..n {
            assert!(
                (banded[i] - x[i]).abs() < 1e-10,
                "x[{i}]: {} vs {}",
                banded[i],
                x[i]
            );
            assert!(
                (banded[i] - dense[i]).abs() < 1e-12,
                "x[{i}]: banded against dense"
            );
        }
        // A zero column inside the band is singular there.
        let mut z = a.clone();
        for i in 0..n {
            z[(i, 50)] = 0.0;
        }
        let err = Lu::new(n).factor(&z).unwrap_err();
        assert_eq!(err.column, 50);
    }

    #[test]
    fn singular_matrix_is_reported_with_its_column() {
        let a = Dense::from_rows(&[vec![1.0, 2.0], vec![2.0, 4.0]]);
        let err = Lu::new(2).factor(&a).unwrap_err();
        assert_eq!(err.column, 1);
    }
}
