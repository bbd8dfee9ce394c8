//! Banded complex systems A·x = b, by Gaussian elimination with partial pivoting in band
//! storage: a chain's dynamic stiffness K − ω²M + iωC is tridiagonal, and a model numbered
//! along its structure has a narrow band however many coordinates it has. The work is
//! n·p·(p + q) multiply-adds and the storage n·(2p + q + 1) entries, for lower and upper
//! bandwidths p and q, where a general sparse LU pays for its symbolic bookkeeping on every
//! column and a dense one for n².
//!
//! # Storage
//!
//! Column-major band storage as LAPACK's `gbtrf` has it: column j holds the rows
//! j − (p + q) to j + p, entry (i, j) at `(p + q + i − j) + j·(2p + q + 1)`. The top p rows of
//! each column start as zeros: row exchanges move U's entries up to p + q above the diagonal.
//!
//! # Singularity
//!
//! As the dense solver's ([`super::complex`]): a pivot |u_jj| at or below 10⁻¹⁴·w·s is
//! singular, s the larger of the caller's `scale` (the size of A's entries before they cancel,
//! [`super::complex::dynamic_scale`]) and A's largest entry. Where the dense test counts n
//! terms in each entry's rounding (γ_n ≈ n·ε), a band has w = p + q + 1: no entry of the
//! factors sums more terms than that, whatever n is.

use faer::c64;

use super::Singular;
use super::complex::PIVOT_TOLERANCE;

/// A banded n×n complex matrix and the elimination that solves it in place.
///
/// ```
/// use faer::c64;
/// use sulky_system::linalg::band::ComplexBand;
///
/// // A tridiagonal system whose solution is 1, 2, 3.
/// let mut a = ComplexBand::new(3, 1, 1);
/// for i in 0..3 {
///     a.set(i, i, c64::new(4.0, 1.0));
///     if i > 0 {
///         a.set(i, i - 1, c64::new(-1.0, 0.0));
///         a.set(i - 1, i, c64::new(-1.0, 0.0));
///     }
/// }
/// let x = [1.0, 2.0, 3.0].map(|v| c64::new(v, 0.0));
/// let mut b = [c64::new(0.0, 0.0); 3];
/// for i in 0..3 {
///     for j in 0..3 {
///         b[i] += a.get(i, j) * x[j];
///     }
/// }
/// a.factor_solve(&mut b, 0.0).unwrap();
/// assert!(b.iter().zip(&x).all(|(b, x)| (b - x).norm() < 1e-14));
/// ```
#[derive(Clone, Debug)]
pub struct ComplexBand {
    n: usize,
    /// The lower and upper bandwidths p and q.
    lower: usize,
    upper: usize,
    /// The band, 2p + q + 1 rows per column (see the module documentation).
    band: Vec<c64>,
}

impl ComplexBand {
    /// The n×n zero matrix with `lower` diagonals below the main one and `upper` above.
    pub fn new(n: usize, lower: usize, upper: usize) -> ComplexBand {
        let rows = 2 * lower + upper + 1;
        ComplexBand {
            n,
            lower,
            upper,
            band: vec![c64::new(0.0, 0.0); rows * n],
        }
    }

    /// The number of unknowns.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Rows per column of the storage.
    fn rows(&self) -> usize {
        2 * self.lower + self.upper + 1
    }

    /// Where entry (i, j) is stored, `None` outside the storage's band.
    fn at(&self, i: usize, j: usize) -> Option<usize> {
        let row = (self.lower + self.upper + i).checked_sub(j)?;
        (i < self.n && j < self.n && row < self.rows()).then(|| row + j * self.rows())
    }

    /// Where entry (i, j) of the matrix as given is stored: the index [`ComplexBand::set_at`]
    /// takes, so that a caller that refills the matrix (a frequency response, frequency after
    /// frequency) computes it once. `None` outside the bandwidths given to [`ComplexBand::new`].
    pub fn index(&self, i: usize, j: usize) -> Option<usize> {
        let inside = i <= j + self.lower && j <= i + self.upper;
        self.at(i, j).filter(|_| inside)
    }

    /// Entry (i, j): zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> c64 {
        self.at(i, j).map_or(c64::new(0.0, 0.0), |p| self.band[p])
    }

    /// Sets entry (i, j).
    ///
    /// # Panics
    /// When (i, j) is outside the bandwidths given to [`ComplexBand::new`].
    pub fn set(&mut self, i: usize, j: usize, v: c64) {
        let p = self.index(i, j).unwrap_or_else(|| {
            panic!(
                "({i}, {j}) is outside the band of {} below and {} above the diagonal",
                self.lower, self.upper
            )
        });
        self.band[p] = v;
    }

    /// Sets the entry stored at `index` (from [`ComplexBand::index`]).
    pub fn set_at(&mut self, index: usize, v: c64) {
        self.band[index] = v;
    }

    /// Every entry zero, the fill rows included: the state [`ComplexBand::factor_solve`]
    /// expects before the matrix is set again.
    pub fn clear(&mut self) {
        self.band.fill(c64::new(0.0, 0.0));
    }

    /// Solves A·x = b in place, `b` (length n) becoming x and the band its factors (set the
    /// matrix again, after [`ComplexBand::clear`], before the next solve). `scale` is the size
    /// of A's entries before cancellation (0 when A was not formed by subtraction). A singular
    /// matrix (see the module documentation) names the column whose pivot vanished.
    ///
    /// # Panics
    /// When `b` is shorter than n.
    pub fn factor_solve(&mut self, b: &mut [c64], scale: f64) -> Result<(), Singular> {
        let (n, p) = (self.n, self.lower);
        let b = &mut b[..n];
        let rows = self.rows();
        // U's upper bandwidth once rows are exchanged; entry (i, j) at kv + i − j + j·rows.
        let kv = self.lower + self.upper;
        let largest = self
            .band
            .iter()
            .fold(0.0f64, |m, v| m.max(v.norm_sqr()))
            .sqrt();
        let size = largest.max(scale);
        let tiny = PIVOT_TOLERANCE * (kv + 1) as f64 * size;
        let a = &mut self.band;
        let zero = c64::new(0.0, 0.0);
        for j in 0..n {
            let last = (j + p).min(n - 1);
            let right = (j + kv).min(n - 1);
            let (mut pivot_row, mut best) = (j, a[kv + j * rows].norm_sqr());
            for i in j + 1..=last {
                let v = a[kv + i - j + j * rows].norm_sqr();
                if v > best {
                    (pivot_row, best) = (i, v);
                }
            }
            if best.is_nan() || best <= tiny * tiny {
                return Err(Singular {
                    column: j,
                    pivot: best.sqrt(),
                    norm: size,
                });
            }
            if pivot_row != j {
                for s in j..=right {
                    a.swap(kv + pivot_row - s + s * rows, kv + j - s + s * rows);
                }
                b.swap(pivot_row, j);
            }
            let pivot = a[kv + j * rows];
            for r in j + 1..=last {
                let below = a[kv + r - j + j * rows];
                if below == zero {
                    continue;
                }
                let f = below / pivot;
                for s in j + 1..=right {
                    let v = f * a[kv + j - s + s * rows];
                    a[kv + r - s + s * rows] -= v;
                }
                let v = f * b[j];
                b[r] -= v;
            }
        }
        for r in (0..n).rev() {
            let mut acc = b[r];
            for s in r + 1..=(r + kv).min(n - 1) {
                acc -= a[kv + r - s + s * rows] * b[s];
            }
            b[r] = acc / a[kv + r * rows];
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::complex::ComplexLu;

    /// Uniform numbers in [−0.5, 0.5) from a fixed seed.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// A random n×n matrix of bandwidths p and q (dense, column-major, and banded), its
    /// diagonal dominant or, where `weak`, its rows exchanged in pairs.
    fn random(n: usize, p: usize, q: usize, weak: bool, seed: u64) -> (Vec<c64>, ComplexBand) {
        let mut u = uniform(seed);
        let mut dense = vec![c64::new(0.0, 0.0); n * n];
        let mut band = ComplexBand::new(n, p, q);
        for j in 0..n {
            for i in j.saturating_sub(q)..(j + p + 1).min(n) {
                let mut v = c64::new(u(), u());
                // Dominant on the diagonal, or (weak, with a band on both sides) in pairs of rows
                // exchanged, the elimination having to exchange them back: either way
                // well-conditioned.
                let swapped = weak && p > 0 && q > 0;
                let dominant = match j % 2 {
                    0 if swapped && j + 1 < n => j + 1,
                    1 if swapped => j - 1,
                    _ => j,
                };
                if i == j && swapped {
                    v *= 1e-3;
                }
                if i == dominant {
                    v += (p + q + 1) as f64;
                }
                dense[i + j * n] = v;
                band.set(i, j, v);
            }
        }
        (dense, band)
    }

    #[test]
    fn banded_systems_are_solved_as_the_dense_solver_solves_them() {
        for (n, p, q) in [
            (1, 0, 0),
            (5, 1, 1),
            (40, 1, 1),
            (40, 2, 1),
            (40, 0, 3),
            (40, 3, 0),
            (60, 3, 2),
        ] {
            for weak in [false, true] {
                let (dense, mut band) = random(n, p, q, weak, (n * 31 + p * 7 + q) as u64);
                let x: Vec<c64> = (0..n)
                    .map(|i| c64::new(i as f64 + 1.0, 0.5 - i as f64))
                    .collect();
                let mut b = vec![c64::new(0.0, 0.0); n];
                for j in 0..n {
                    for i in 0..n {
                        b[i] += dense[i + j * n] * x[j];
                    }
                }
                let (mut a, mut expected) = (dense.clone(), b.clone());
                ComplexLu::new(n)
                    .factor_solve(&mut a, &mut expected, 0.0)
                    .unwrap();
                let rhs = b.clone();
                band.factor_solve(&mut b, 0.0).unwrap();
                // A small backward error (the residual against ‖A‖·‖x̂‖), the dense solver's
                // answer, and x.
                let size = b.iter().fold(0.0f64, |m, v| m.max(v.norm()));
                let norm = dense.iter().fold(0.0f64, |m, v| m.max(v.norm()));
                for i in 0..n {
                    let ax: c64 = (0..n).map(|j| dense[i + j * n] * b[j]).sum();
                    let residual = (ax - rhs[i]).norm();
                    assert!(
                        residual <= 1e-13 * norm * size * (p + q + 1) as f64,
                        "n = {n}, p = {p}, q = {q}, weak {weak}: row {i}'s residual {residual}"
                    );
                    assert!(
                        (b[i] - expected[i]).norm() <= 1e-9 * size,
                        "n = {n}, p = {p}, q = {q}, weak {weak}: x[{i}] = {} against {}",
                        b[i],
                        expected[i]
                    );
                }
                // A well-conditioned one gives x itself.
                if !weak {
                    assert!(
                        b.iter()
                            .zip(&x)
                            .all(|(b, x)| (b - x).norm() <= 1e-10 * size)
                    );
                }
            }
        }
    }

    #[test]
    fn a_zero_diagonal_is_pivoted_around_and_a_singular_matrix_named_at_its_column() {
        // [[0, 1], [1, 0]]: the first pivot is the row below.
        let mut a = ComplexBand::new(2, 1, 1);
        a.set(0, 1, c64::new(1.0, 0.0));
        a.set(1, 0, c64::new(1.0, 0.0));
        let mut b = [c64::new(2.0, 0.0), c64::new(3.0, 0.0)];
        a.factor_solve(&mut b, 0.0).unwrap();
        assert_eq!(b, [c64::new(3.0, 0.0), c64::new(2.0, 0.0)]);
        // A free chain's stiffness (rows summing to zero) is singular at its last column.
        let n = 50;
        let mut a = ComplexBand::new(n, 1, 1);
        for i in 0..n {
            let ends = if i == 0 || i == n - 1 { 1.0 } else { 2.0 };
            a.set(i, i, c64::new(ends, 0.0));
            if i > 0 {
                a.set(i, i - 1, c64::new(-1.0, 0.0));
                a.set(i - 1, i, c64::new(-1.0, 0.0));
            }
        }
        let mut b = vec![c64::new(1.0, 0.0); n];
        let err = a.factor_solve(&mut b, 2.0).unwrap_err();
        assert_eq!(err.column, n - 1);
        // An undamped resonance, k − ω²m = 0 formed from k = 4 and ω²m = 4: singular by the
        // size before cancellation; a damped one is not.
        let mut a = ComplexBand::new(1, 0, 0);
        a.set(0, 0, c64::new(4.0 - 4.0, 0.0));
        assert!(a.factor_solve(&mut [c64::new(1.0, 0.0)], 8.0).is_err());
        a.set(0, 0, c64::new(0.0, 1e-3));
        assert!(a.factor_solve(&mut [c64::new(1.0, 0.0)], 8.0).is_ok());
        // NaN is singular, not a NaN answer.
        a.set(0, 0, c64::new(f64::NAN, 0.0));
        assert!(a.factor_solve(&mut [c64::new(1.0, 0.0)], 1.0).is_err());
    }

    #[test]
    fn entries_outside_the_band_have_no_place() {
        let a = ComplexBand::new(10, 1, 2);
        assert!(a.index(5, 4).is_some() && a.index(4, 6).is_some());
        assert_eq!(
            (a.index(6, 4), a.index(4, 7), a.index(10, 10)),
            (None, None, None)
        );
        assert_eq!(a.get(9, 0), c64::new(0.0, 0.0));
    }
}
