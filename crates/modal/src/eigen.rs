//! The eigenvalues of λ²M + λC + K, dense: from the state matrix when M is invertible, from the
//! generalised pencil (QZ) when it is not.
//!
//! Everything is computed on normalised matrices. With a reference frequency ω₀ (from the
//! norms, √(‖K‖/‖M‖) when both are nonzero) and λ = ω₀·μ, the polynomial becomes
//! Â₀ + μÂ₁ + μ²Â₂ with Â₀ = K/(ω₀²s), Â₁ = C/(ω₀s), Â₂ = M/s, where s makes the largest of
//! the three norms 1. The blocks of the first-order form are then of similar size, which keeps
//! the eigenvalue solvers accurate on models whose stiffness is 10⁶ times their mass, and
//! every tolerance can be a plain relative number.

use faer::prelude::*;
use faer::{Mat, MatRef, c64};

use crate::error::ModalError;
use crate::system::Dense;

/// The scaling of a system: λ = omega·μ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Scale {
    /// The reference angular frequency ω₀ (rad/s).
    pub omega: f64,
    /// The divisor s.
    pub s: f64,
}

/// The normalised matrices Â₀, Â₁, Â₂ and their scale.
pub(crate) struct Normalised {
    pub scale: Scale,
    pub a0: Mat<f64>,
    pub a1: Mat<f64>,
    pub a2: Mat<f64>,
}

impl Scale {
    /// The scale of M, C, K: ω₀ from the norms (√(‖K‖/‖M‖) when both are nonzero), and s
    /// making the largest of ‖K‖/ω₀², ‖C‖/ω₀ and ‖M‖ equal to 1.
    pub(crate) fn of(d: &Dense) -> Scale {
        let (nk, nc, nm) = (d.k.norm_l2(), d.c.norm_l2(), d.m.norm_l2());
        // Square roots and divisions one at a time: ‖K‖/‖M‖ and ω₀² overflow for masses near
        // the bottom of the double range, where ω₀ itself does not.
        let omega = if nk > 0.0 && nm > 0.0 {
            nk.sqrt() / nm.sqrt()
        } else if nc > 0.0 && nm > 0.0 {
            nc / nm
        } else if nk > 0.0 && nc > 0.0 {
            nk / nc
        } else {
            1.0
        };
        let s = (nk / omega / omega)
            .max(nc / omega)
            .max(nm)
            .max(f64::MIN_POSITIVE);
        Scale { omega, s }
    }
}

/// Normalises K, C, M.
pub(crate) fn normalise(d: &Dense) -> Normalised {
    let Scale { omega, s } = Scale::of(d);
    let scaled = |a: &Mat<f64>, f: &dyn Fn(f64) -> f64| {
        Mat::from_fn(a.nrows(), a.ncols(), |i, j| f(a[(i, j)]))
    };
    Normalised {
        scale: Scale { omega, s },
        a0: scaled(&d.k, &|v| v / omega / omega / s),
        a1: scaled(&d.c, &|v| v / omega / s),
        a2: scaled(&d.m, &|v| v / s),
    }
}

/// Eigenvalues μ (normalised) and the coordinate part of each eigenvector.
pub(crate) struct RawEigen {
    /// μ = α/β; `None` where β is exactly zero.
    pub mu: Vec<Option<c64>>,
    /// |β| / √(|α|² + |β|²): 0 for an infinite eigenvalue, 1/√2 for |μ| = 1.
    pub finiteness: Vec<f64>,
    /// The first n rows of each eigenvector (n × 2n), column j for eigenvalue j.
    pub shapes: Mat<c64>,
}

/// The eigenvalues of the state matrix [[0, I], [−Â₂⁻¹Â₀, −Â₂⁻¹Â₁]] (Â₂ invertible).
pub(crate) fn state_eigen(nm: &Normalised) -> Result<RawEigen, ModalError> {
    let n = nm.a0.nrows();
    let lu = nm.a2.partial_piv_lu();
    let x0 = lu.solve(&nm.a0);
    let x1 = lu.solve(&nm.a1);
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => {
            if j - n == i {
                1.0
            } else {
                0.0
            }
        }
        (false, true) => -x0[(i - n, j)],
        (false, false) => -x1[(i - n, j - n)],
    });
    if !a.as_ref().is_all_finite() {
        return Err(ModalError::Undetermined(
            "M cannot be inverted accurately (it is nearly singular)\n  = help: a coordinate with a tiny mass? Give it none (massless) or a realistic one".into(),
        ));
    }
    let evd = a
        .eigen()
        .map_err(|_| ModalError::NoConvergence("eigenvalue iteration"))?;
    let s = evd.S();
    let u = evd.U();
    Ok(RawEigen {
        mu: (0..2 * n).map(|j| Some(s[j])).collect(),
        finiteness: (0..2 * n)
            .map(|j| 1.0 / (1.0 + s[j].norm_sqr()).sqrt())
            .collect(),
        shapes: Mat::from_fn(n, 2 * n, |i, j| u[(i, j)]),
    })
}

/// The generalised eigenvalues of A x = μ B x with A = [[0, I], [−Â₀, −Â₁]], B = diag(I, Â₂),
/// by QZ; massless coordinates give β = 0 (infinite eigenvalues).
pub(crate) fn pencil_eigen(nm: &Normalised) -> Result<RawEigen, ModalError> {
    let n = nm.a0.nrows();
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => {
            if j - n == i {
                1.0
            } else {
                0.0
            }
        }
        (false, true) => -nm.a0[(i - n, j)],
        (false, false) => -nm.a1[(i - n, j - n)],
    });
    let b = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) if i == j => 1.0,
        (false, false) => nm.a2[(i - n, j - n)],
        _ => 0.0,
    });
    let g = a
        .generalized_eigen(&b)
        .map_err(|_| ModalError::NoConvergence("QZ iteration"))?;
    let (sa, sb, u) = (g.S_a(), g.S_b(), g.U());
    let mut mu = Vec::with_capacity(2 * n);
    let mut finiteness = Vec::with_capacity(2 * n);
    for j in 0..2 * n {
        let (alpha, beta) = (sa[j], sb[j]);
        let size = (alpha.norm_sqr() + beta.norm_sqr()).sqrt();
        if size.is_nan() || size <= 1e-300 || size.is_infinite() {
            return Err(ModalError::Undetermined(
                "the equations do not determine the motion: the matrix pencil λ²M + λC + K is singular (QZ found α = β = 0)\n  = help: look for a coordinate that appears in no equation, or equations that repeat each other".into(),
            ));
        }
        finiteness.push(beta.norm() / size);
        mu.push((beta.norm() > 0.0).then(|| alpha / beta));
    }
    Ok(RawEigen {
        mu,
        finiteness,
        shapes: Mat::from_fn(n, 2 * n, |i, j| u[(i, j)]),
    })
}

/// Undamped modes in scaled form: ω_j² = μ_j·ω₀², so that ω_j = √|μ_j|·ω₀ is found without
/// forming ω², which overflows for masses near the bottom of the double range.
pub(crate) struct SymmetricModes {
    /// μ ascending (ω² in units of ω₀²).
    pub mu: Vec<f64>,
    /// The reference frequency ω₀ = √(‖K‖/‖M‖) (1 when K is zero).
    pub omega0: f64,
    /// The mass-normalised shapes (ΦᵀMΦ = I), one per column.
    pub phi: Mat<f64>,
}

impl SymmetricModes {
    /// ω² of mode j (infinite when it overflows).
    pub fn omega_squared(&self, j: usize) -> f64 {
        self.mu[j] * self.omega0 * self.omega0
    }
}

/// The scaled problem's eigenvalues μ (ascending) and shapes, one per column.
type Scaled = (Vec<f64>, Mat<f64>);

/// The scaled problem's μ and shapes (normalised for M/‖M‖) by Cholesky reduction, for any
/// symmetric K and M; `None` when M is not positive definite.
fn dense_eigen(
    m: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    nm: f64,
    nk: f64,
) -> Result<Option<Scaled>, ModalError> {
    let n = m.nrows();
    let ms = Mat::from_fn(n, n, |i, j| m[(i, j)] / nm);
    let Ok(llt) = ms.llt(faer::Side::Lower) else {
        return Ok(None);
    };
    let l = llt.L();
    let par = faer::Par::Seq;
    // X = L⁻¹ K, then A = L⁻¹ Xᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
    let mut x = Mat::from_fn(n, n, |i, j| k[(i, j)] / nk);
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, x.as_mut(), par);
    let mut a = x.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, a.as_mut(), par);
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|_| ModalError::NoConvergence("symmetric eigenvalue iteration"))?;
    let mu: Vec<f64> = (0..n).map(|j| evd.S()[j]).collect();
    let mut phi = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
        l.transpose(),
        phi.as_mut(),
        par,
    );
    Ok(Some((mu, phi)))
}

/// The scaled problem's μ and shapes (normalised for M/‖M‖) when M is diagonal and K
/// tridiagonal in the coordinates' order, as in a chain of masses: with M/‖M‖ = D², the
/// matrix D⁻¹ (K/‖K‖) D⁻¹ is tridiagonal already, so faer's tridiagonal solver (divide and
/// conquer) runs on it directly, without the dense path's Cholesky factor, triangular solves,
/// Householder reduction to tridiagonal form and back-transformation; φ = D⁻¹ y. `None` when
/// the matrices are not of that form (exactly: a zero is a zero), or M's diagonal is not
/// positive (the dense path decides what is wrong).
fn chain_eigen(
    m: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
    nm: f64,
    nk: f64,
) -> Result<Option<Scaled>, ModalError> {
    let n = m.nrows();
    if n < 2 {
        return Ok(None);
    }
    for j in 0..n {
        for i in 0..n {
            let off_m = i != j && m[(i, j)] != 0.0;
            let off_k = i.abs_diff(j) > 1 && k[(i, j)] != 0.0;
            if off_m || off_k || (i == j + 1 && k[(i, j)] - k[(j, i)] != 0.0) {
                return Ok(None);
            }
        }
    }
    let d: Vec<f64> = (0..n).map(|i| (m[(i, i)] / nm).sqrt()).collect();
    if d.iter().any(|&x| !(x > 0.0 && x.is_finite())) {
        return Ok(None);
    }
    let diag = faer::Col::from_fn(n, |i| k[(i, i)] / nk / (d[i] * d[i]));
    let sub = faer::Col::from_fn(n, |i| {
        if i + 1 < n {
            k[(i + 1, i)] / nk / (d[i] * d[i + 1])
        } else {
            0.0
        }
    });
    let mut s = faer::diag::Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let par = faer::Par::Seq;
    let scratch = faer::linalg::evd::self_adjoint_evd_scratch::<f64>(
        n,
        faer::linalg::evd::ComputeEigenvectors::Yes,
        par,
        Default::default(),
    );
    let mut buffer = faer::dyn_stack::MemBuffer::new(scratch);
    faer::linalg::evd::tridiagonal_self_adjoint_evd(
        diag.as_diagonal(),
        sub.as_diagonal(),
        s.as_mut(),
        Some(u.as_mut()),
        par,
        faer::dyn_stack::MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|_| ModalError::NoConvergence("tridiagonal eigenvalue iteration"))?;
    let mu = (0..n).map(|j| s[j]).collect();
    let phi = Mat::from_fn(n, n, |i, j| u[(i, j)] / d[i]);
    Ok(Some((mu, phi)))
}

/// Undamped modes of a symmetric K and a symmetric positive definite M by Cholesky reduction of
/// the scaled matrices M/‖M‖ and K/‖K‖: M = L Lᵀ, L⁻¹ K L⁻ᵀ y = μ y, φ = L⁻ᵀ y (a chain's
/// diagonal M and tridiagonal K by the tridiagonal solver directly: [`chain_eigen`]). Returns
/// μ ascending and Φ with ΦᵀMΦ = I, or `None` when M is not positive definite.
pub(crate) fn symmetric_eigen(
    m: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
) -> Result<Option<SymmetricModes>, ModalError> {
    let n = m.nrows();
    let (nm, nk) = (m.norm_l2(), k.norm_l2());
    if nm.is_nan() || nm <= 0.0 {
        return Ok(None);
    }
    let nk = if nk > 0.0 { nk } else { 1.0 };
    let found = match chain_eigen(m, k, nm, nk)? {
        Some(found) => Some(found),
        None => dense_eigen(m, k, nm, nk)?,
    };
    let Some((mu, mut phi)) = found else {
        return Ok(None);
    };
    // Normalised for M itself, and a deterministic sign: the largest entry of each shape is
    // positive.
    let to_m = 1.0 / nm.sqrt();
    for j in 0..n {
        let (mut big, mut at) = (0.0f64, 0);
        for i in 0..n {
            phi[(i, j)] *= to_m;
            if phi[(i, j)].abs() > big {
                big = phi[(i, j)].abs();
                at = i;
            }
        }
        if phi[(at, j)] < 0.0 {
            for i in 0..n {
                phi[(i, j)] = -phi[(i, j)];
            }
        }
    }
    Ok(Some(SymmetricModes {
        mu,
        omega0: nk.sqrt() / nm.sqrt(),
        phi,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed–free chain of unequal masses and springs: M diagonal, K tridiagonal.
    fn chain(n: usize) -> (Mat<f64>, Mat<f64>) {
        let mass = |i: usize| 1.0 + (i % 3) as f64 * 0.7;
        let spring = |i: usize| 1000.0 * (1.0 + (i % 5) as f64 * 0.3);
        let m = Mat::from_fn(n, n, |i, j| if i == j { mass(i) } else { 0.0 });
        let k = Mat::from_fn(n, n, |i, j| {
            if i == j {
                spring(i) + if i + 1 < n { spring(i + 1) } else { 0.0 }
            } else if i.abs_diff(j) == 1 {
                -spring(i.max(j))
            } else {
                0.0
            }
        });
        (m, k)
    }

    #[test]
    fn a_chain_s_tridiagonal_path_agrees_with_the_dense_one() {
        let n = 300;
        let (m, k) = chain(n);
        let (nm, nk) = (m.norm_l2(), k.norm_l2());
        let (mu, phi) = chain_eigen(m.as_ref(), k.as_ref(), nm, nk)
            .unwrap()
            .expect("a chain takes the tridiagonal path");
        let (mu_dense, phi_dense) = dense_eigen(m.as_ref(), k.as_ref(), nm, nk)
            .unwrap()
            .unwrap();
        for j in 0..n {
            assert!(
                (mu[j] - mu_dense[j]).abs() <= 1e-12 * mu_dense[n - 1],
                "μ{j}"
            );
            // The same shape up to its sign (the eigenvalues are simple).
            let dot: f64 = (0..n)
                .map(|i| phi[(i, j)] * m[(i, i)] / nm * phi_dense[(i, j)])
                .sum();
            assert!((dot.abs() - 1.0).abs() < 1e-9, "shape {j}: {dot}");
        }
        // Through the public entry: ΦᵀMΦ = I and KΦ = MΦ·diag(ω²), on the unscaled matrices.
        let found = symmetric_eigen(m.as_ref(), k.as_ref()).unwrap().unwrap();
        let p = &found.phi;
        let gram = p.transpose() * &m * p;
        let residual = &k * p
            - &m * p
                * Mat::from_fn(
                    n,
                    n,
                    |i, j| {
                        if i == j { found.omega_squared(j) } else { 0.0 }
                    },
                );
        assert!((gram - Mat::<f64>::identity(n, n)).norm_max() < 1e-10);
        assert!(residual.norm_max() < 1e-9 * k.norm_max());
    }

    #[test]
    fn only_a_diagonal_m_and_tridiagonal_k_take_the_chain_path() {
        let (m, mut k) = chain(20);
        let (nm, nk) = (m.norm_l2(), k.norm_l2());
        let takes = |m: &Mat<f64>, k: &Mat<f64>| {
            chain_eigen(m.as_ref(), k.as_ref(), nm, nk)
                .unwrap()
                .is_some()
        };
        assert!(takes(&m, &k));
        // A spring that skips a mass makes K pentadiagonal.
        k[(0, 2)] = -10.0;
        k[(2, 0)] = -10.0;
        assert!(!takes(&m, &k));
        // A consistent (non-diagonal) mass matrix.
        let (mut m, k) = chain(20);
        m[(0, 1)] = 0.1;
        m[(1, 0)] = 0.1;
        assert!(!takes(&m, &k));
        // A zero mass: left to the dense path, which names it.
        let (mut m, k) = chain(20);
        m[(3, 3)] = 0.0;
        assert!(!takes(&m, &k));
        assert!(symmetric_eigen(m.as_ref(), k.as_ref()).unwrap().is_none());
    }
}
