//! Dense complex systems A·x = b, solved by LU with partial pivoting: the dynamic stiffness
//! K − ω²M + iωC of a steady state or a frequency response.
//!
//! One solver serves every caller (the sweeps' steady states case by case, the frequency
//! response frequency by frequency, the harmonic actuator). [`ComplexLu`] owns its workspace,
//! so a loop over cases or frequencies allocates nothing after [`ComplexLu::new`]. It picks its
//! kernel by size and shape: up to [`UNBLOCKED_LIMIT`] unknowns a plain elimination, whose few
//! operations on a few coordinates cost less than faer's set-up; above that faer's blocked
//! LU, which wins as the work grows, unless the matrix is banded (lower bandwidth at most
//! n/[`BAND_RATIO`]: a chain's K − ω²M + iωC is tridiagonal), where the plain elimination,
//! which skips zero multipliers, does about p·n² work against faer's n³ (`benches/complex.rs`;
//! figures in docs/performance.md §10). Both kernels test their pivots by the one criterion
//! below, so they agree on whether a matrix is singular except within rounding of the
//! threshold.
//!
//! # Singularity
//!
//! A pivot |u_kk| at or below 10⁻¹⁴·n·s is singular, where s is the larger of the caller's
//! `scale` and A's largest entry, and `scale` is the size of A's entries before they cancel:
//! for A = K − ω²M + iωC, the largest |K_ij| + ω|C_ij| + ω²|M_ij| ([`dynamic_scale`]).
//!
//! Why a size before cancellation: forming K_ii − ω²M_ii already rounds by about ε times
//! |K_ii| + ω²|M_ii|, so at an undamped resonance A is singular to within its own rounding,
//! yet what is left of it after the cancellation may be a well-scaled matrix of rounding
//! errors; only the size before cancellation tells the two apart. Why entrywise and the
//! largest entry, not a norm: Gaussian elimination with partial pivoting computes the factors
//! of A + ΔA with |ΔA| ≤ γ_n·|L|·|U| entry by entry (γ_n ≈ n·ε, |L| ≤ 1, and |U| of the order
//! of A's largest entry when the elimination does not grow), so n·ε·s is the rounding level of
//! a pivot; a Frobenius or 1-norm would grow with n by itself and reject regular matrices of
//! large models. The factor 10⁻¹⁴ (about 45 ε) leaves room for modest growth. A pivot that is
//! not a number (a NaN entry) is singular too.
//!
//! # Layout
//!
//! Matrices are column-major, faer's layout: entry (i, j) of an n×n matrix at `a[i + j·n]`.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{MatMut, MatRef, Par, c64};

use super::Singular;

/// The largest system always solved by the unblocked kernel; larger dense ones go to faer's
/// LU. Chosen by measurement (`cargo bench -p sulky-system --bench complex`,
/// docs/performance.md §10): on dense systems the unblocked kernel is the faster up to ten
/// unknowns (2–5× below four, where faer's set-up dominates), the two are about even at
/// twelve, and faer is the faster from sixteen (1.1× at 16, 1.6–3× at 32, 2.5–4× at 64).
pub const UNBLOCKED_LIMIT: usize = 12;

/// Above [`UNBLOCKED_LIMIT`], a matrix with no nonzero entry more than n / `BAND_RATIO` rows
/// below the diagonal is still solved by the unblocked kernel. Chosen by measurement with the
/// same bench's banded systems (docs/performance.md §10).
pub const BAND_RATIO: usize = 8;

/// A pivot at or below `PIVOT_TOLERANCE · n · s` is singular (see the module documentation).
pub const PIVOT_TOLERANCE: f64 = 1e-14;

/// Which elimination [`ComplexLu`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Gaussian elimination row by row with partial pivoting (pivot of largest modulus),
    /// no blocking: the fastest for a few unknowns.
    Unblocked,
    /// faer's recursive blocked LU with partial pivoting, and its triangular solves.
    Faer,
}

/// Solves dense complex systems of one size in a workspace allocated once.
///
/// ```
/// use faer::c64;
/// use sulky_system::linalg::complex::ComplexLu;
///
/// // (K − ω²M + iωC)·x = F for one coordinate: k = 4, m = 1, c = 0.5 at ω = 1.
/// let mut lu = ComplexLu::new(1);
/// let mut a = [c64::new(4.0 - 1.0, 0.5)];
/// let mut b = [c64::new(1.0, 0.0)];
/// lu.factor_solve(&mut a, &mut b, 4.0 + 0.5 + 1.0).unwrap();
/// assert!((b[0] - c64::new(1.0, 0.0) / c64::new(3.0, 0.5)).norm() < 1e-15);
///
/// // Exactly at resonance (k = ω²m, no damping) it is singular.
/// let mut a = [c64::new(4.0 - 4.0, 0.0)];
/// assert!(lu.factor_solve(&mut a, &mut b, 8.0).is_err());
/// ```
pub struct ComplexLu {
    n: usize,
    /// The kernel given ([`ComplexLu::with_kernel`]), or None: chosen per matrix.
    kernel: Option<Kernel>,
    /// faer's row permutation and its inverse (empty for the unblocked kernel).
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    /// faer's scratch space for the factorisation and the solve.
    scratch: MemBuffer,
}

impl ComplexLu {
    /// Workspace for n×n systems, each solved by the kernel for its size and shape
    /// ([`ComplexLu::kernel_for`]).
    pub fn new(n: usize) -> ComplexLu {
        ComplexLu::workspace(n, None)
    }

    /// Workspace for n×n systems, all solved by `kernel` (for measurements and tests; the
    /// answers differ from [`ComplexLu::new`]'s by rounding only).
    pub fn with_kernel(n: usize, kernel: Kernel) -> ComplexLu {
        ComplexLu::workspace(n, Some(kernel))
    }

    fn workspace(n: usize, kernel: Option<Kernel>) -> ComplexLu {
        let faer = match kernel {
            Some(k) => k == Kernel::Faer,
            None => n > UNBLOCKED_LIMIT,
        };
        let (perm, perm_inv, req) = match faer {
            false => (Vec::new(), Vec::new(), StackReq::EMPTY),
            true => (
                vec![0; n],
                vec![0; n],
                StackReq::any_of(&[
                    factor::lu_in_place_scratch::<usize, c64>(n, n, Par::Seq, Default::default()),
                    solve::solve_in_place_scratch::<usize, c64>(n, 1, Par::Seq),
                ]),
            ),
        };
        ComplexLu {
            n,
            kernel,
            perm,
            perm_inv,
            scratch: MemBuffer::new(req),
        }
    }

    /// The number of unknowns.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The kernel [`ComplexLu::factor_solve`] runs for the n×n column-major `a`: the one
    /// given to [`ComplexLu::with_kernel`], or else the unblocked kernel up to
    /// [`UNBLOCKED_LIMIT`] unknowns or for a banded `a` (see [`BAND_RATIO`]), faer's above.
    pub fn kernel_for(&self, a: &[c64]) -> Kernel {
        let n = self.n;
        match self.kernel {
            Some(k) => k,
            None if n <= UNBLOCKED_LIMIT || banded(n, &a[..n * n]) => Kernel::Unblocked,
            None => Kernel::Faer,
        }
    }

    /// Solves A·x = b in place: `a` (n×n, column-major) is overwritten by its factors and `b`
    /// (length n) by x. `scale` is the size of A's entries before cancellation
    /// ([`dynamic_scale`] for K − ω²M + iωC; 0 when A was not formed by subtraction). Singular
    /// (see the module documentation) names the column whose pivot vanished, the pivot's
    /// modulus and the size it was measured against; `a` and `b` then hold partial results.
    ///
    /// # Panics
    /// When `a` is shorter than n² or `b` shorter than n.
    pub fn factor_solve(
        &mut self,
        a: &mut [c64],
        b: &mut [c64],
        scale: f64,
    ) -> Result<(), Singular> {
        let n = self.n;
        let (a, b) = (&mut a[..n * n], &mut b[..n]);
        // Pivots are compared by squared modulus (the same order, no square roots).
        let largest = a.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr())).sqrt();
        let size = largest.max(scale);
        let tiny = PIVOT_TOLERANCE * size * n as f64;
        match self.kernel_for(a) {
            Kernel::Unblocked => unblocked(n, a, b, tiny, size),
            Kernel::Faer => self.faer(a, b, tiny, size),
        }
    }

    /// faer's LU in place, the pivots checked, then its solve.
    fn faer(&mut self, a: &mut [c64], b: &mut [c64], tiny: f64, size: f64) -> Result<(), Singular> {
        let n = self.n;
        let (_, perm) = factor::lu_in_place(
            MatMut::from_column_major_slice_mut(a, n, n),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        // A vanished pivot leaves infinities and NaNs below and right of it, which fail the
        // check too; the first column that fails is the one that vanished.
        for k in 0..n {
            let pivot = a[k + k * n].norm_sqr();
            if vanished(pivot, tiny) {
                return Err(singular(k, pivot, size));
            }
        }
        let lu = MatRef::from_column_major_slice(a, n, n);
        solve::solve_in_place(
            lu,
            lu,
            perm,
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
        Ok(())
    }
}

impl Clone for ComplexLu {
    /// A fresh workspace of the same size and choice of kernel.
    fn clone(&self) -> ComplexLu {
        ComplexLu::workspace(self.n, self.kernel)
    }
}

impl std::fmt::Debug for ComplexLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ComplexLu")
            .field("n", &self.n)
            .field("kernel", &self.kernel)
            .finish_non_exhaustive()
    }
}

/// The size of the entries of A = K − ω²M + iωC before they cancel: the largest
/// |K_ij| + ω|C_ij| + ω²|M_ij|, for n×n matrices in any one layout (the same for all three).
pub fn dynamic_scale(m: &[f64], c: &[f64], k: &[f64], omega: f64) -> f64 {
    let w2 = omega * omega;
    k.iter()
        .zip(m)
        .zip(c)
        .map(|((k, m), c)| k.abs() + w2 * m.abs() + omega * c.abs())
        .fold(0.0, f64::max)
}

/// The entries of a real matrix column by column (the layout of [`ComplexLu`]'s systems), so
/// that a loop over frequencies or cases reads a flat slice, not a checked index per entry.
pub fn column_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols());
    for j in 0..m.ncols() {
        out.extend(m.col(j).iter());
    }
    out
}

/// Whether the column-major n×n `a` has no nonzero entry more than n / [`BAND_RATIO`] rows
/// below the diagonal (its lower bandwidth, which partial pivoting keeps for L, bounds the
/// nonzero multipliers of each column).
fn banded(n: usize, a: &[c64]) -> bool {
    let zero = c64::new(0.0, 0.0);
    let width = n / BAND_RATIO;
    (0..n).all(|j| {
        a[j * n..(j + 1) * n]
            .iter()
            .skip(j + width + 1)
            .all(|&v| v == zero)
    })
}

/// Whether a pivot of squared modulus `pivot_sqr` is singular against `tiny` (NaN is).
#[inline]
fn vanished(pivot_sqr: f64, tiny: f64) -> bool {
    pivot_sqr.is_nan() || pivot_sqr <= tiny * tiny
}

/// The error for column k, from the pivot's squared modulus.
fn singular(column: usize, pivot_sqr: f64, size: f64) -> Singular {
    Singular {
        column,
        pivot: pivot_sqr.sqrt(),
        norm: size,
    }
}

/// Gaussian elimination with partial pivoting and back substitution, column-major in place.
/// Rows are eliminated one after the other (each entry's updates in pivot order), rows whose
/// multiplier is zero are skipped, and only the columns from the pivot's rightwards are
/// touched.
fn unblocked(n: usize, a: &mut [c64], b: &mut [c64], tiny: f64, size: f64) -> Result<(), Singular> {
    let zero = c64::new(0.0, 0.0);
    for col in 0..n {
        let (mut p, mut best) = (col, a[col + col * n].norm_sqr());
        for i in col + 1..n {
            let v = a[i + col * n].norm_sqr();
            if v > best {
                (p, best) = (i, v);
            }
        }
        if vanished(best, tiny) {
            return Err(singular(col, best, size));
        }
        if p != col {
            for s in col..n {
                a.swap(p + s * n, col + s * n);
            }
            b.swap(p, col);
        }
        let pivot = a[col + col * n];
        for r in col + 1..n {
            // A zero entry needs no division (banded and sparse matrices are mostly zeros);
            // a multiplier that underflows to zero is skipped too.
            if a[r + col * n] == zero {
                continue;
            }
            let f = a[r + col * n] / pivot;
            if f == zero {
                continue;
            }
            for s in col + 1..n {
                let v = f * a[col + s * n];
                a[r + s * n] -= v;
            }
            let v = f * b[col];
            b[r] -= v;
        }
    }
    for r in (0..n).rev() {
        let mut acc = b[r];
        for s in r + 1..n {
            acc -= a[r + s * n] * b[s];
        }
        b[r] = acc / a[r + r * n];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const KERNELS: [Kernel; 2] = [Kernel::Unblocked, Kernel::Faer];

    /// Uniform numbers in [−0.5, 0.5) from a fixed seed.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// A general (not diagonally dominant) n×n complex matrix, column-major.
    fn general(n: usize, seed: u64) -> Vec<c64> {
        let mut next = uniform(seed);
        (0..n * n).map(|_| c64::new(next(), next())).collect()
    }

    /// A·x for the column-major n×n `a`.
    fn times(n: usize, a: &[c64], x: &[c64]) -> Vec<c64> {
        (0..n)
            .map(|i| (0..n).map(|j| a[i + j * n] * x[j]).sum())
            .collect()
    }

    /// The ∞-norm: the largest row sum of moduli.
    fn norm_inf(n: usize, a: &[c64]) -> f64 {
        (0..n)
            .map(|i| (0..n).map(|j| a[i + j * n].norm()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    fn largest(v: &[c64]) -> f64 {
        v.iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// Solves a copy of A·x = b with `kernel`.
    fn solve(
        n: usize,
        kernel: Kernel,
        a: &[c64],
        b: &[c64],
        scale: f64,
    ) -> Result<Vec<c64>, Singular> {
        let (mut a, mut x) = (a.to_vec(), b.to_vec());
        ComplexLu::with_kernel(n, kernel).factor_solve(&mut a, &mut x, scale)?;
        Ok(x)
    }

    /// ‖A·x − b‖∞ against ‖A‖∞·‖x‖∞, the normwise backward error of x.
    fn backward_error(n: usize, a: &[c64], x: &[c64], b: &[c64]) -> f64 {
        let ax = times(n, a, x);
        let r: Vec<c64> = ax.iter().zip(b).map(|(p, q)| p - q).collect();
        largest(&r) / (norm_inf(n, a) * largest(x))
    }

    /// Dense matrices go to faer's kernel above the limit, banded ones stay unblocked, and a
    /// kernel given is kept.
    #[test]
    fn the_size_and_the_band_pick_the_kernel() {
        for n in [1, UNBLOCKED_LIMIT] {
            assert_eq!(
                ComplexLu::new(n).kernel_for(&general(n, 3)),
                Kernel::Unblocked
            );
        }
        for n in [UNBLOCKED_LIMIT + 1, 40] {
            let dense = general(n, 5);
            assert_eq!(ComplexLu::new(n).clone().kernel_for(&dense), Kernel::Faer);
            let lu = ComplexLu::with_kernel(n, Kernel::Unblocked);
            assert_eq!(lu.clone().kernel_for(&dense), Kernel::Unblocked);
            // Zero below the band of n / BAND_RATIO subdiagonals, and one entry below it.
            let width = n / BAND_RATIO;
            let mut band = dense.clone();
            for j in 0..n {
                for i in j + width + 1..n {
                    band[i + j * n] = c64::new(0.0, 0.0);
                }
            }
            assert_eq!(
                ComplexLu::new(n).kernel_for(&band),
                Kernel::Unblocked,
                "n = {n}"
            );
            band[(n - 1) + (n - 1 - width - 1) * n] = c64::new(1e-300, 0.0);
            assert_eq!(ComplexLu::new(n).kernel_for(&band), Kernel::Faer, "n = {n}");
        }
    }

    /// Known solutions of general matrices (pivoting needed) for both kernels, and the
    /// kernel `new` picks: the error within the condition's reach, the residual at rounding
    /// level relative to ‖A‖‖x‖.
    #[test]
    fn known_solutions_are_found_with_small_residuals() {
        for n in [1, 2, 3, 8, 9, 12, 13, 40] {
            let a = general(n, 0x9e37_79b9_7f4a_7c15 ^ n as u64);
            let mut next = uniform(n as u64 + 1);
            let x: Vec<c64> = (0..n).map(|_| c64::new(next(), next())).collect();
            let b = times(n, &a, &x);
            for kernel in KERNELS {
                let got = solve(n, kernel, &a, &b, 0.0).unwrap();
                let error: Vec<c64> = got.iter().zip(&x).map(|(g, w)| g - w).collect();
                assert!(
                    largest(&error) <= 1e-10 * largest(&x),
                    "n = {n}, {kernel:?}: error {:e}",
                    largest(&error)
                );
                let eta = backward_error(n, &a, &got, &b);
                assert!(
                    eta <= 4.0 * n as f64 * f64::EPSILON,
                    "n = {n}, {kernel:?}: backward error {eta:e}"
                );
            }
            let mut lu = ComplexLu::new(n);
            let (mut f, mut got) = (a.clone(), b.clone());
            lu.factor_solve(&mut f, &mut got, 0.0).unwrap();
            assert!(backward_error(n, &a, &got, &b) <= 4.0 * n as f64 * f64::EPSILON);
        }
    }

    /// A tridiagonal system above the limit (a chain's shape), solved unblocked by `new`, gives
    /// faer's answer to rounding.
    #[test]
    fn a_banded_system_above_the_limit_is_solved_unblocked() {
        let n = 64;
        let mut a = general(n, 13);
        for j in 0..n {
            for i in 0..n {
                if i.abs_diff(j) > 1 {
                    a[i + j * n] = c64::new(0.0, 0.0);
                }
            }
        }
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64)).collect();
        let lu = ComplexLu::new(n);
        assert_eq!(lu.kernel_for(&a), Kernel::Unblocked);
        let (mut f, mut x) = (a.clone(), b.clone());
        let mut lu = lu;
        lu.factor_solve(&mut f, &mut x, 0.0).unwrap();
        let y = solve(n, Kernel::Faer, &a, &b, 0.0).unwrap();
        let d: Vec<c64> = x.iter().zip(&y).map(|(p, q)| p - q).collect();
        assert!(largest(&d) <= 1e-10 * largest(&y), "{:e}", largest(&d));
        assert!(backward_error(n, &a, &x, &b) <= 4.0 * n as f64 * f64::EPSILON);
    }

    /// Every diagonal entry zero (a cyclic shift with weights): only row interchanges get
    /// through, and both kernels give the exact solution.
    #[test]
    fn zeros_on_the_diagonal_are_pivoted_around() {
        for n in [2, 3, 9, 40] {
            let mut a = vec![c64::new(0.0, 0.0); n * n];
            for j in 0..n {
                // Row (j + 1) mod n of column j.
                a[(j + 1) % n + j * n] = c64::new(1.0 + j as f64, 0.5);
            }
            let x: Vec<c64> = (0..n).map(|j| c64::new(j as f64, -1.0)).collect();
            let b = times(n, &a, &x);
            for kernel in KERNELS {
                let got = solve(n, kernel, &a, &b, 0.0).unwrap();
                for (g, w) in got.iter().zip(&x) {
                    assert!(
                        (g - w).norm() <= 1e-14 * (1.0 + w.norm()),
                        "n = {n}, {kernel:?}"
                    );
                }
            }
        }
    }

    /// Singular matrices of three kinds, the same verdict (and the same column where it is
    /// determined) from both kernels.
    #[test]
    fn singular_matrices_get_the_same_verdict_from_both_kernels() {
        for n in [3, 9, 40] {
            let b = vec![c64::new(1.0, 0.0); n];
            // A zero column: the pivot of that column vanishes exactly.
            let mut zero_column = general(n, 7 + n as u64);
            let j = n / 2;
            for i in 0..n {
                zero_column[i + j * n] = c64::new(0.0, 0.0);
            }
            // One row a combination of two others: rank n − 1, a rounding-level pivot.
            let mut dependent = general(n, 11 + n as u64);
            for s in 0..n {
                dependent[(n - 1) + s * n] =
                    dependent[s * n] * c64::new(0.3, -0.2) + dependent[1 + s * n] * 1.7;
            }
            for kernel in KERNELS {
                let e = solve(n, kernel, &zero_column, &b, 0.0).unwrap_err();
                assert_eq!(e.column, j, "n = {n}, {kernel:?}: {e}");
                assert!(
                    solve(n, kernel, &dependent, &b, 0.0).is_err(),
                    "n = {n}, {kernel:?}: a dependent row"
                );
            }
        }
    }

    /// An undamped resonance that does not cancel exactly: k − ω²m is a rounding error. With
    /// the size before cancellation it is singular in both kernels; measured against itself
    /// alone it would look regular.
    #[test]
    fn an_undamped_resonance_is_singular_by_the_size_before_cancellation() {
        let (m, k) = (vec![1.0, 0.0, 0.0, 2.0], vec![3.0, 0.0, 0.0, 5.0]);
        let c = vec![0.0; 4];
        let w = 3.0f64.sqrt();
        let a: Vec<c64> = (0..4)
            .map(|e| c64::new(k[e] - w * w * m[e], w * c[e]))
            .collect();
        assert!(a[0].norm() > 0.0 && a[0].norm() < 1e-15, "{}", a[0]);
        let scale = dynamic_scale(&m, &c, &k, w);
        assert!((scale - (5.0 + 2.0 * w * w)).abs() < 1e-14);
        let b = [c64::new(1.0, 0.0); 2];
        for kernel in KERNELS {
            let e = solve(2, kernel, &a, &b, scale).unwrap_err();
            assert_eq!(e.column, 0, "{kernel:?}");
            let alone = [a[0]];
            assert!(solve(1, kernel, &alone, &b[..1], 0.0).is_ok());
        }
    }

    /// Nearly singular but regular: [[1, 1], [1, 1 + 10⁻⁹]] (condition about 4·10⁹), alone and
    /// inside larger systems, is solved by both kernels to what its condition allows.
    #[test]
    fn a_nearly_singular_regular_matrix_is_accepted() {
        let delta = 1e-9;
        for n in [2, 9, 40] {
            let mut a = vec![c64::new(0.0, 0.0); n * n];
            for i in 2..n {
                a[i + i * n] = c64::new(1.0, 1.0);
            }
            a[0] = c64::new(1.0, 0.0);
            a[1] = c64::new(1.0, 0.0);
            a[n] = c64::new(1.0, 0.0);
            a[1 + n] = c64::new(1.0 + delta, 0.0);
            let x: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64)).collect();
            let b = times(n, &a, &x);
            for kernel in KERNELS {
                let got = solve(n, kernel, &a, &b, 2.0 + delta).unwrap();
                for (g, w) in got.iter().zip(&x) {
                    assert!(
                        (g - w).norm() <= 1e-5 * w.norm(),
                        "n = {n}, {kernel:?}: {g} vs {w}"
                    );
                }
                assert!(backward_error(n, &a, &got, &b) <= 4.0 * n as f64 * f64::EPSILON);
            }
        }
    }

    /// A NaN entry is singular, never a NaN solution.
    #[test]
    fn a_nan_entry_is_singular() {
        let a = [
            c64::new(1.0, 0.0),
            c64::new(f64::NAN, 0.0),
            c64::new(0.5, 0.0),
            c64::new(2.0, 0.0),
        ];
        let b = [c64::new(1.0, 0.0); 2];
        for kernel in KERNELS {
            assert!(solve(2, kernel, &a, &b, 0.0).is_err(), "{kernel:?}");
        }
    }
}
