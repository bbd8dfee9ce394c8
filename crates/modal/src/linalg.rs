//! Small dense linear-algebra helpers on top of faer: norms, null spaces by SVD, orthonormal
//! and canonical bases.

use faer::{Mat, MatRef, c64};

use crate::error::ModalError;

/// The largest |a_ij − a_ji| relative to the largest |a_ij|, and where, when above `tol`.
pub(crate) fn asymmetry(a: MatRef<'_, f64>, tol: f64) -> Option<(usize, usize, f64)> {
    let n = a.nrows();
    let scale = a.norm_max();
    if scale == 0.0 {
        return None;
    }
    // By tiles, so that both a[(i, j)] and its mirror a[(j, i)] come from cache lines
    // in use (one of the two runs across columns); the same pairs in the same order, i then j.
    const TILE: usize = 64;
    let mut worst: Option<(usize, usize, f64)> = None;
    for i0 in (0..n).step_by(TILE) {
        for j0 in (i0..n).step_by(TILE) {
            for i in i0..(i0 + TILE).min(n) {
                for j in j0.max(i + 1)..(j0 + TILE).min(n) {
                    let d = (a[(i, j)] - a[(j, i)]).abs() / scale;
                    let first = |w: (usize, usize, f64)| match d.total_cmp(&w.2) {
                        std::cmp::Ordering::Greater => true,
                        std::cmp::Ordering::Equal => (i, j) < (w.0, w.1),
                        std::cmp::Ordering::Less => false,
                    };
                    if d > tol && worst.is_none_or(first) {
                        worst = Some((i, j, d));
                    }
                }
            }
        }
    }
    worst
}

/// Whether a[(i, j)] − a[(j, i)] is 0 for every pair (−0 and +0 alike; a NaN or an infinity
/// never), from column slices: fewer instructions a pair than [`asymmetry`], which weighs each.
pub(crate) fn exactly_symmetric(a: MatRef<'_, f64>) -> bool {
    let n = a.nrows();
    if a.ncols() != n {
        return false;
    }
    let Some(cols) = (0..n)
        .map(|j| a.col(j).try_as_col_major().map(|c| c.as_slice()))
        .collect::<Option<Vec<&[f64]>>>()
    else {
        return false;
    };
    // Column j below the diagonal against row j right of it: the row's entries come from
    // cache lines that the next few columns use too.
    for (j, col) in cols.iter().enumerate() {
        for (below, mirror) in col[j + 1..].iter().zip(&cols[j + 1..]) {
            // Unequal, or a NaN (an infinity against itself too: the scan decides).
            if below - mirror[j] != 0.0 {
                return false;
            }
        }
    }
    true
}

/// A matrix split by its singular values at a threshold: the range part (for the
/// pseudo-inverse) and the left and right null spaces.
pub(crate) struct NullSplit {
    /// Left singular vectors of the range (n × rank).
    pub u: Mat<f64>,
    /// The singular values above the threshold (for a symmetric matrix its eigenvalues, which
    /// may be negative: A⁺ = V·diag(1/s)·Uᵀ either way).
    pub s: Vec<f64>,
    /// Right singular vectors of the range (n × rank).
    pub v: Mat<f64>,
    /// Orthonormal basis of the left null space (vectors y with yᵀA = 0).
    pub left: Mat<f64>,
    /// Orthonormal basis of the right null space (vectors x with A x = 0).
    pub right: Mat<f64>,
}

impl NullSplit {
    /// The dimension of the null space.
    pub fn nullity(&self) -> usize {
        self.right.ncols()
    }

    /// A⁺ x (least-squares solution restricted to the range).
    pub fn pinv_apply(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        let mut y = self.u.transpose() * x;
        for (i, &s) in self.s.iter().enumerate() {
            for j in 0..y.ncols() {
                y[(i, j)] /= s;
            }
        }
        &self.v * &y
    }
}

/// A square matrix split at singular values ≤ `tol` (absolute): by the symmetric eigensolver
/// when it is symmetric (|eigenvalue| = singular value, about three times cheaper), by the SVD
/// otherwise.
pub(crate) fn null_split(a: MatRef<'_, f64>, tol: f64) -> Result<NullSplit, ModalError> {
    let n = a.nrows();
    if n == a.ncols() && asymmetry(a, 0.0).is_none() {
        let evd = a
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|_| ModalError::NoConvergence("symmetric eigenvalue iteration"))?;
        let (s, u) = (evd.S(), evd.U());
        let range: Vec<usize> = (0..n).filter(|&i| s[i].abs() > tol).collect();
        let null: Vec<usize> = (0..n).filter(|&i| s[i].abs() <= tol).collect();
        let pick = |idx: &[usize]| Mat::from_fn(n, idx.len(), |i, j| u[(i, idx[j])]);
        let range_vectors = pick(&range);
        let null_vectors = pick(&null);
        return Ok(NullSplit {
            u: range_vectors.clone(),
            s: range.iter().map(|&i| s[i]).collect(),
            v: range_vectors,
            left: null_vectors.clone(),
            right: null_vectors,
        });
    }
    let svd = a
        .svd()
        .map_err(|_| ModalError::NoConvergence("singular value decomposition"))?;
    let sv: Vec<f64> = (0..n.min(a.ncols())).map(|i| svd.S()[i]).collect();
    let rank = sv.iter().filter(|&&s| s > tol).count();
    let (u, v) = (svd.U(), svd.V());
    let take = |m: MatRef<'_, f64>, from: usize, to: usize| {
        Mat::from_fn(m.nrows(), to - from, |i, j| m[(i, from + j)])
    };
    Ok(NullSplit {
        u: take(u, 0, rank),
        s: sv[..rank].to_vec(),
        v: take(v, 0, rank),
        left: take(u, rank, u.ncols()),
        right: take(v, rank, v.ncols()),
    })
}

/// An orthonormal basis of the columns of `x`, dropping directions below `tol` relative to the
/// largest singular value (at least 1).
pub(crate) fn orthonormal(x: MatRef<'_, f64>, tol: f64) -> Result<Mat<f64>, ModalError> {
    if x.ncols() == 0 {
        return Ok(Mat::zeros(x.nrows(), 0));
    }
    let svd = x
        .thin_svd()
        .map_err(|_| ModalError::NoConvergence("singular value decomposition"))?;
    let k = x.ncols().min(x.nrows());
    let scale = if k > 0 { svd.S()[0].max(1.0) } else { 1.0 };
    let rank = (0..k).filter(|&i| svd.S()[i] > tol * scale).count();
    let u = svd.U();
    Ok(Mat::from_fn(x.nrows(), rank, |i, j| u[(i, j)]))
}

/// A canonical basis of the space spanned by the columns of `basis` (reduced row echelon form
/// of its transpose, pivots chosen by size): each vector has a 1 at its own pivot coordinate
/// and 0 at the others', so a null space spanned by "x3 alone" and "x1 and x2 together" comes
/// out as exactly those vectors, whatever rotation the SVD returned. Each vector is then scaled
/// so that its largest entry is +1.
pub(crate) fn canonical(basis: MatRef<'_, f64>) -> Mat<f64> {
    let (n, r) = (basis.nrows(), basis.ncols());
    // Rows of `t` are the basis vectors.
    let mut t = Mat::from_fn(r, n, |i, j| basis[(j, i)]);
    let scale = t.norm_max().max(f64::MIN_POSITIVE);
    let mut row = 0;
    for col in 0..n {
        if row == r {
            break;
        }
        let (p, best) = (row..r)
            .map(|i| (i, t[(i, col)].abs()))
            .fold((row, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        if best <= 1e-8 * scale {
            continue;
        }
        for j in 0..n {
            let tmp = t[(row, j)];
            t[(row, j)] = t[(p, j)];
            t[(p, j)] = tmp;
        }
        let pivot = t[(row, col)];
        for j in 0..n {
            t[(row, j)] /= pivot;
        }
        for i in 0..r {
            if i != row {
                let f = t[(i, col)];
                if f != 0.0 {
                    for j in 0..n {
                        t[(i, j)] -= f * t[(row, j)];
                    }
                }
            }
        }
        row += 1;
    }
    let mut out = Mat::from_fn(n, r, |i, j| t[(j, i)]);
    for j in 0..r {
        let (mut big, mut at) = (0.0f64, 0);
        for i in 0..n {
            if out[(i, j)].abs() > big {
                big = out[(i, j)].abs();
                at = i;
            }
        }
        if big > 0.0 {
            let s = out[(at, j)];
            for i in 0..n {
                out[(i, j)] /= s;
                if out[(i, j)].abs() < 1e-12 {
                    out[(i, j)] = 0.0;
                }
            }
        }
    }
    out
}

/// Whether every eigenvalue of the symmetric `a` lies above `shift`, proved by the pivots of
/// a − shift·I: in O(n) when `a` is tridiagonal (a chain's K, or a diagonal matrix), where the
/// pivots of its LDLᵀ are all positive exactly when it is positive definite; by one dense
/// Cholesky factorisation otherwise (a third of the eigenvalues' cost). False for a shift that
/// is not a finite number.
pub(crate) fn definite_above(a: &Mat<f64>, shift: f64) -> bool {
    if !shift.is_finite() {
        return false;
    }
    let n = a.nrows();
    let tridiagonal = (0..n).all(|j| (0..n).all(|i| i.abs_diff(j) <= 1 || a[(i, j)] == 0.0));
    if tridiagonal {
        let mut pivot = 1.0;
        return (0..n).all(|i| {
            let off = if i > 0 { a[(i, i - 1)] } else { 0.0 };
            pivot = a[(i, i)] - shift - if i > 0 { off * off / pivot } else { 0.0 };
            pivot > 0.0
        });
    }
    let shifted = Mat::from_fn(n, n, |i, j| a[(i, j)] - if i == j { shift } else { 0.0 });
    shifted.llt(faer::Side::Lower).is_ok()
}

/// How many eigenvalues of the symmetric `a` are negative (below −10⁻⁹ of the largest in size)
/// and the eigenvector of the most negative; `None` when none is. A zero or diagonal matrix
/// (a model without dampers, lumped masses) is read off its diagonal, a positive definite
/// tridiagonal one (a chain) is recognised by its pivots in O(n); otherwise the
/// eigenvalues are computed first and the eigenvectors only when one is negative (they cost
/// more than the eigenvalues: the back-transformation of the tridiagonal form).
pub(crate) fn negative_eigenvalues(a: &Mat<f64>) -> Option<(usize, Vec<c64>)> {
    let n = a.nrows();
    let diagonal = (0..n).all(|j| (0..n).all(|i| i == j || a[(i, j)] == 0.0));
    if diagonal {
        let d: Vec<f64> = (0..n).map(|i| a[(i, i)]).collect();
        let top = d.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let negative: Vec<usize> = (0..n).filter(|&i| d[i] < -1e-9 * top).collect();
        let worst = *negative.iter().min_by(|&&i, &&j| d[i].total_cmp(&d[j]))?;
        let shape = (0..n)
            .map(|i| c64::new(if i == worst { 1.0 } else { 0.0 }, 0.0))
            .collect();
        return Some((negative.len(), shape));
    }
    // No eigenvalue below −ε·d (d the largest diagonal entry in size, at most the largest
    // eigenvalue in size) means none below −ε·max|λ|: the usual case (a stiff model), proved
    // by one factorisation.
    let d = (0..n).fold(0.0f64, |s, i| s.max(a[(i, i)].abs()));
    if d > 0.0 && definite_above(a, -1e-9 * d) {
        return None;
    }
    let values = a.self_adjoint_eigenvalues(faer::Side::Lower).ok()?;
    let top = values.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let count = values.iter().filter(|&&v| v < -1e-9 * top).count();
    if count == 0 {
        return None;
    }
    // In nondecreasing order: the first is the most negative.
    let evd = a.self_adjoint_eigen(faer::Side::Lower).ok()?;
    Some((
        count,
        (0..n).map(|i| c64::new(evd.U()[(i, 0)], 0.0)).collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_basis_separates_independent_free_coordinates() {
        // A rotated basis of span{(1, 1, 0, 0), e3, e4}.
        let s = 0.5f64.sqrt();
        let (c, d) = (0.6, 0.8);
        let b = Mat::from_fn(4, 3, |i, j| {
            let v = [[s, s, 0.0, 0.0], [0.0, 0.0, c, d], [0.0, 0.0, -d, c]];
            let w = [[0.3, 0.9, 0.1], [0.5, -0.2, 0.7], [0.8, 0.1, -0.4]];
            (0..3).map(|k| w[j][k] * v[k][i]).sum()
        });
        let out = canonical(b.as_ref());
        let expect = [
            [1.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        for (j, e) in expect.iter().enumerate() {
            for (i, &v) in e.iter().enumerate() {
                assert!((out[(i, j)] - v).abs() < 1e-12, "{j}: {i}");
            }
        }
    }

    #[test]
    fn null_split_finds_the_kernel_and_the_pseudo_inverse() {
        let a = Mat::from_fn(3, 3, |i, j| {
            [[2.0, -2.0, 0.0], [-2.0, 2.0, 0.0], [0.0, 0.0, 1.0]][i][j]
        });
        let s = null_split(a.as_ref(), 1e-12).unwrap();
        assert_eq!(s.nullity(), 1);
        let x = &s.right;
        assert!((x[(0, 0)].abs() - 0.5f64.sqrt()).abs() < 1e-12);
        let b = Mat::from_fn(3, 1, |i, _| [1.0, -1.0, 3.0][i]);
        let y = s.pinv_apply(b.as_ref());
        let ay = &a * &y;
        for i in 0..3 {
            assert!((ay[(i, 0)] - b[(i, 0)]).abs() < 1e-12);
        }
    }

    #[test]
    fn the_exact_symmetry_check_agrees_with_the_weighed_scan() {
        // 150 × 150 (tiles of 64 cut across), symmetric with −0 mirrored by +0.
        let n = 150;
        let sym = Mat::from_fn(n, n, |i, j| {
            if i == j + 3 {
                -0.0
            } else if j == i + 3 {
                0.0
            } else {
                ((i * j) % 7) as f64 - 3.0
            }
        });
        assert!(exactly_symmetric(sym.as_ref()));
        assert_eq!(asymmetry(sym.as_ref(), 0.0), None);
        // The transposed view (not column-major) is scanned the slow way, to the same answer.
        assert!(!exactly_symmetric(sym.transpose()));
        assert_eq!(asymmetry(sym.transpose(), 0.0), None);
        // One entry a rounding off, in the last tile: found at tolerance 0, not at 1e-12.
        let mut off = sym.clone();
        off[(140, 70)] = f64::from_bits(off[(140, 70)].to_bits() + 1);
        assert!(!exactly_symmetric(off.as_ref()));
        assert_eq!(
            asymmetry(off.as_ref(), 0.0).map(|(i, j, _)| (i, j)),
            Some((70, 140))
        );
        assert_eq!(asymmetry(off.as_ref(), 1e-12), None);
        // A NaN is never symmetric; the scan decides.
        let mut nan = sym.clone();
        nan[(5, 5)] = f64::NAN;
        nan[(9, 2)] = f64::NAN;
        assert!(!exactly_symmetric(nan.as_ref()));
        assert!(!exactly_symmetric(Mat::<f64>::zeros(2, 3).as_ref()));
    }
}

#[cfg(test)]
mod negative_eigenvalue_tests {
    use super::negative_eigenvalues;
    use faer::Mat;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        Mat::from_fn(rows.len(), rows.len(), |i, j| rows[i][j])
    }

    #[test]
    fn a_diagonal_matrix_is_read_off_its_diagonal() {
        let (count, shape) = negative_eigenvalues(&mat(&[
            &[1.0, 0.0, 0.0],
            &[0.0, -2.0, 0.0],
            &[0.0, 0.0, -0.5],
        ]))
        .unwrap();
        assert_eq!(count, 2);
        assert_eq!(
            shape.iter().map(|z| z.re).collect::<Vec<_>>(),
            [0.0, 1.0, 0.0]
        );
        assert!(negative_eigenvalues(&Mat::zeros(3, 3)).is_none());
    }

    #[test]
    fn definite_and_semidefinite_matrices_have_none_and_indefinite_ones_are_found() {
        // A fixed chain's K (definite) and a free pair's (semidefinite, eigenvalues 0 and 2).
        assert!(negative_eigenvalues(&mat(&[&[2.0, -1.0], &[-1.0, 2.0]])).is_none());
        assert!(negative_eigenvalues(&mat(&[&[1.0, -1.0], &[-1.0, 1.0]])).is_none());
        // Eigenvalues −1 and 3: the negative one along (1, −1)/√2.
        let (count, shape) = negative_eigenvalues(&mat(&[&[1.0, 2.0], &[2.0, 1.0]])).unwrap();
        assert_eq!(count, 1);
        assert!((shape[0].re + shape[1].re).abs() < 1e-12, "{shape:?}");
        assert!((shape[0].re.abs() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        // Below the tolerance (−1e-12 against 1): none.
        assert!(negative_eigenvalues(&mat(&[&[1.0, 0.0], &[0.0, -1e-12]])).is_none());
    }

    #[test]
    fn a_tridiagonal_matrix_is_judged_by_its_pivots_as_by_its_eigenvalues() {
        // A 60-mass fixed chain's K: definite, found in O(n) without eigenvalues.
        let n = 60;
        let chain = |soft: f64| {
            Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 if i == 30 => soft,
                0 => 2.0,
                1 => -1.0,
                _ => 0.0,
            })
        };
        assert!(negative_eigenvalues(&chain(2.0)).is_none());
        // One entry made negative: as many negative eigenvalues as the dense solver counts.
        let k = chain(-3.0);
        let values = k.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let top = values.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let expected = values.iter().filter(|&&v| v < -1e-9 * top).count();
        assert!(expected >= 1);
        assert_eq!(negative_eigenvalues(&k).map(|(c, _)| c), Some(expected));
    }
}
