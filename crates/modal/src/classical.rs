//! Classically damped models: the undamped modes diagonalise C too, so the damped analysis
//! needs the n × n symmetric eigenproblem Kφ = ω²Mφ and not the 2n × 2n state matrix.
//!
//! With mass-normalised shapes Φ (ΦᵀMΦ = I, ΦᵀKΦ = Ω²) and ΦᵀCΦ = Γ diagonal, the modal
//! coordinates q = Φa decouple into a_r'' + γ_r a_r' + ω_r² a_r = 0, whose eigenvalues are the
//! roots of λ² + γ_r λ + ω_r² = 0, each with the real shape φ_r. That holds for Rayleigh
//! damping C = αM + βK and for every C = M·f(M⁻¹K) (Caughey's series), exactly when
//! C M⁻¹ K = K M⁻¹ C; a single dashpot on one coordinate generally breaks it.
//!
//! Whether Γ is diagonal is decided from the computed shapes, not assumed: the residual
//! r_j = Cφ_j − γ_j Mφ_j with γ_j = φ_jᵀCφ_j must be below [`COUPLING`]·‖C‖·‖φ_j‖ for every
//! mode. Then |Γ_ij| = |φ_iᵀ r_j| ≤ [`COUPLING`]·‖C‖·‖φ_i‖·‖φ_j‖. The coupling left out is off
//! the block diagonal of the modal state matrix, so it moves a simple eigenvalue at second
//! order only (about |Γ_ij|²/|λ_i − λ_j|): far below rounding unless two eigenvalues nearly
//! coincide, where the state matrix's own solver is no more accurate. Anything else (a
//! coupling above that, a K that is not positive definite with a margin, an M that is not
//! positive definite) returns `None` and the state matrix decides.
//!
//! Rigid-body modes are left to the state matrix path too, which counts them from ranks:
//! the shortcut is taken only when K − 2τI is positive definite, τ being that path's own
//! threshold for a zero eigenvalue (`rank_tolerance` of the normalised K̂ = K/(ω₀²s)). The
//! factor 2 keeps the two decisions from disagreeing by rounding.

use faer::{Mat, MatRef, c64};
use sulky_mech::NumericMatrix;

use crate::eigen::{Scale, symmetric_eigen};
use crate::error::ModalError;
use crate::linalg::definite_above;
use crate::modes::{
    Analysis, Method, Settings, complex_root, finish, normalised, oscillating_mode, real_mode,
};
use crate::system::{Dense, System};

/// The largest residual ‖Cφ_j − γ_j Mφ_j‖ allowed, relative to ‖C‖·‖φ_j‖ (Frobenius and
/// Euclidean norms), for the modes to count as decoupled by C.
pub(crate) const COUPLING: f64 = 1e-10;

/// The analysis of a classically damped model, or `None` when the model is not one (or has
/// rigid-body modes, or a K or M that is not positive definite): see the module's text. The
/// caller has checked that K, C and M are symmetric.
pub(crate) fn classical_analysis(
    system: &System,
    d: &Dense,
    settings: &Settings,
) -> Result<Option<Analysis>, ModalError> {
    let Scale { omega, s } = Scale::of(d);
    // The state matrix path's rigid-body threshold on K itself: an eigenvalue of K̂ of size
    // at most `rank_tolerance`. The product is taken smallest first: ω₀² alone overflows for
    // masses near the bottom of the double range (an infinite shift fails the test).
    let tau = settings.rank_tolerance * s * omega * omega;
    if !definite_above(&d.k, 2.0 * tau) {
        return Ok(None);
    }
    let Some(found) = symmetric_eigen(d.m.as_ref(), d.k.as_ref())? else {
        return Ok(None);
    };
    let Some(gamma) = modal_damping(system, d, found.phi.as_ref()) else {
        return Ok(None);
    };
    let n = system.len();
    let omega0 = found.omega0;
    let mut modes = Vec::with_capacity(n);
    for (j, &g) in gamma.iter().enumerate() {
        let shape = normalised((0..n).map(|i| c64::new(found.phi[(i, j)], 0.0)).collect());
        // ν² + gν + μ = 0 in units of ω₀ (ν = λ/ω₀, g = γ/ω₀, μ = ω²/ω₀² > 0).
        let (mu, g) = (found.mu[j], g / omega0);
        // Within rounding of critical damping the discriminant's sign is noise, and a root
        // pair ±√(ε)·ω apart would be too: that is the double root −g/2.
        let disc = g * g - 4.0 * mu;
        let disc = if disc.abs() <= 16.0 * f64::EPSILON * (g * g + 4.0 * mu) {
            0.0
        } else {
            disc
        };
        let pair = c64::new(-0.5 * g, 0.5 * (-disc).max(0.0).sqrt());
        if disc < 0.0 && complex_root(pair) {
            modes.push(oscillating_mode(pair, omega0, settings, shape, 2));
        } else {
            // Two real roots, the larger in size without cancellation, the other from the
            // product μ (g ≠ 0 here: g² ≥ 4μ > 0).
            let q = -0.5 * (g + disc.max(0.0).sqrt().copysign(g));
            modes.push(real_mode(q * omega0, shape.clone()));
            modes.push(real_mode(mu / q * omega0, shape));
        }
    }
    finish(
        system,
        modes,
        Method::ClassicallyDamped,
        omega,
        system.notes.clone(),
    )
    .map(Some)
}

/// γ_j = φ_jᵀCφ_j for every mode, or `None` when some residual Cφ_j − γ_j Mφ_j exceeds
/// [`COUPLING`]·‖C‖·‖φ_j‖ (C does not decouple the modes).
fn modal_damping(system: &System, d: &Dense, phi: MatRef<'_, f64>) -> Option<Vec<f64>> {
    let size = d.c.norm_l2();
    let cp = product(&system.matrices.c, &d.c, phi);
    let mp = product(&system.matrices.m, &d.m, phi);
    let n = phi.nrows();
    let mut gamma = Vec::with_capacity(phi.ncols());
    for j in 0..phi.ncols() {
        let (x, y, z) = (phi.col(j), cp.col(j), mp.col(j));
        let g: f64 = (0..n).map(|i| x[i] * y[i]).sum();
        let residual: f64 = (0..n).map(|i| (y[i] - g * z[i]).powi(2)).sum();
        let length: f64 = (0..n).map(|i| x[i] * x[i]).sum();
        // A NaN anywhere fails it too.
        let decoupled = residual.sqrt() <= COUPLING * size * length.sqrt();
        if !decoupled {
            return None;
        }
        gamma.push(g);
    }
    Some(gamma)
}

/// A x, from the sparse rows when A has fewer than n²/8 entries (a chain's C and M: O(n) per
/// column), by the dense product otherwise.
fn product(rows: &NumericMatrix, dense: &Mat<f64>, x: MatRef<'_, f64>) -> Mat<f64> {
    let n = x.nrows();
    let entries: usize = rows.rows.iter().map(Vec::len).sum();
    if entries.saturating_mul(8) > n.saturating_mul(n) {
        return dense * x;
    }
    let mut out = Mat::zeros(n, x.ncols());
    for j in 0..x.ncols() {
        let column = x.col(j);
        for (i, row) in rows.rows.iter().enumerate() {
            out[(i, j)] = row.iter().map(|&(k, v)| v * column[k]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{Class, general};
    use faer::prelude::*;

    /// A system from dense M, C, K.
    fn system(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> System {
        let n = m.nrows();
        let names: Vec<String> = (0..n).map(|i| format!("q{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        System::from_dense("test", &refs, m.as_ref(), c.as_ref(), k.as_ref()).unwrap()
    }

    /// A symmetric positive definite n × n matrix with entries from a fixed sequence, plus
    /// `n`·I.
    fn definite(n: usize, seed: u64) -> Mat<f64> {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a = Mat::from_fn(n, n, |_, _| next());
        let mut b = &a * a.transpose();
        for i in 0..n {
            b[(i, i)] += 0.1 * n as f64;
        }
        b
    }

    /// Eigenvalues sorted by imaginary part then real part, for comparison.
    fn spectrum(a: &Analysis) -> Vec<c64> {
        let mut v: Vec<c64> = a.eigenvalues.iter().map(|e| e.value.unwrap()).collect();
        v.sort_by(|p, q| p.im.total_cmp(&q.im).then(p.re.total_cmp(&q.re)));
        v
    }

    /// The shortcut against the state matrix (the general path) on the same system: every
    /// eigenvalue to `tol` of the largest, the classes, and each mode's shape up to its
    /// sign.
    fn agrees_with_the_state_matrix(sys: &System, tol: f64) -> Analysis {
        let settings = Settings::default();
        let d = sys.dense();
        let ours = classical_analysis(sys, &d, &settings)
            .unwrap()
            .expect("a classically damped model");
        let theirs = general(sys, &d, &settings).unwrap();
        assert_eq!(ours.method, Method::ClassicallyDamped);
        assert_eq!(theirs.method, Method::StateMatrix);
        let (a, b) = (spectrum(&ours), spectrum(&theirs));
        assert_eq!(a.len(), b.len());
        let top = b.iter().fold(0.0f64, |s, l| s.max(l.norm()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() <= tol * top, "{x} against {y}");
        }
        assert_eq!(ours.modes.len(), theirs.modes.len());
        for (p, q) in ours.modes.iter().zip(&theirs.modes) {
            assert_eq!(p.class, q.class);
            assert_eq!(p.multiplicity, q.multiplicity);
            let same = |sign: f64| {
                p.shape
                    .iter()
                    .zip(&q.shape)
                    .all(|(x, y)| (x - y * sign).norm() < 1e-8)
            };
            assert!(
                same(1.0) || same(-1.0),
                "{:?} against {:?}",
                p.shape,
                q.shape
            );
        }
        ours
    }

    #[test]
    fn the_sparse_product_is_the_dense_one() {
        // A 40-mass chain's K: 118 entries, under 40²/8, so the rows are used.
        let n = 40;
        let k = Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => 2.0 + i as f64,
            1 => -1.0,
            _ => 0.0,
        });
        let sys = system(&Mat::identity(n, n), &Mat::zeros(n, n), &k);
        let x = definite(n, 9);
        let rows = &sys.matrices.k;
        assert!(rows.rows.iter().map(Vec::len).sum::<usize>() * 8 < n * n);
        let (sparse, dense) = (product(rows, &k, x.as_ref()), &k * &x);
        assert!((&sparse - &dense).norm_max() <= 1e-12 * dense.norm_max());
    }

    #[test]
    fn rayleigh_damping_of_a_dense_model_matches_the_state_matrix() {
        for n in [1, 2, 7, 30] {
            let m = definite(n, 1 + n as u64);
            let k = definite(n, 100 + n as u64);
            let c = Mat::from_fn(n, n, |i, j| 0.05 * m[(i, j)] + 0.002 * k[(i, j)]);
            agrees_with_the_state_matrix(&system(&m, &c, &k), 1e-11);
        }
    }

    #[test]
    fn a_caughey_series_with_overdamped_modes_matches_the_state_matrix() {
        // C = a₀M + a₁K + a₂KM⁻¹K is classical too; its a₂ overdamps the upper modes
        // (two real eigenvalues each) while the lower ones oscillate.
        let n = 12;
        let m = definite(n, 7);
        let k = definite(n, 8);
        let mk = m.partial_piv_lu().solve(&k);
        let kmk = &k * &mk;
        let c = Mat::from_fn(n, n, |i, j| {
            let v = 0.01 * m[(i, j)] + 0.01 * k[(i, j)] + 2.0 * kmk[(i, j)];
            0.5 * v + 0.5 * (0.01 * m[(j, i)] + 0.01 * k[(j, i)] + 2.0 * kmk[(j, i)])
        });
        let a = agrees_with_the_state_matrix(&system(&m, &c, &k), 1e-10);
        let real = a.modes.iter().filter(|m| m.natural_frequency.is_none());
        let oscillating = a.modes.iter().filter(|m| m.natural_frequency.is_some());
        assert!(real.count() >= 2 && oscillating.count() >= 2);
    }

    #[test]
    fn a_mode_that_c_does_not_touch_stays_undamped() {
        // Two equal masses on springs to ground and between them; a damper between them
        // damps the antisymmetric mode only, and C = c·(K − k·I)/k_c commutes with K.
        let (kg, kc, c) = (100.0, 40.0, 3.0);
        let m = Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 0.0 });
        let k = Mat::from_fn(2, 2, |i, j| if i == j { kg + kc } else { -kc });
        let damper = Mat::from_fn(2, 2, |i, j| if i == j { c } else { -c });
        let a = agrees_with_the_state_matrix(&system(&m, &damper, &k), 1e-12);
        let classes: Vec<Class> = a.modes.iter().map(|m| m.class).collect();
        assert_eq!(classes, [Class::Undamped, Class::Stable]);
        // ω₁ = √(k_g/m) and ω₂ = √((k_g + 2k_c)/m) with γ₂ = 2c/m.
        let (w1, w2) = ((kg / 2.0f64).sqrt(), ((kg + 2.0 * kc) / 2.0f64).sqrt());
        assert!((a.modes[0].natural_frequency.unwrap() - w1).abs() < 1e-12 * w1);
        assert!((a.modes[1].natural_frequency.unwrap() - w2).abs() < 1e-12 * w2);
        let zeta = 2.0 * c / 2.0 / (2.0 * w2);
        assert!((a.modes[1].damping_ratio.unwrap() - zeta).abs() < 1e-12);
    }

    #[test]
    fn critical_damping_gives_two_real_eigenvalues_with_the_mode_s_shape() {
        // m = 2, k = 8, c = 2√(km) = 8: λ = −2 twice (a Jordan block of the state matrix,
        // whose second computed eigenvector is of no use), each with the shape x = 1.
        let one = |v: f64| Mat::from_fn(1, 1, |_, _| v);
        let sys = system(&one(2.0), &one(8.0), &one(8.0));
        let a = classical_analysis(&sys, &sys.dense(), &Settings::default())
            .unwrap()
            .unwrap();
        assert_eq!(a.modes.len(), 2);
        for m in &a.modes {
            assert_eq!(m.class, Class::Stable);
            assert_eq!(m.natural_frequency, None);
            assert!((m.eigenvalue.unwrap() - c64::new(-2.0, 0.0)).norm() < 1e-14);
            assert_eq!(m.shape, [c64::new(1.0, 0.0)]);
        }
    }

    #[test]
    fn negative_damping_is_unstable_by_the_same_rule() {
        let n = 5;
        let m = definite(n, 3);
        let k = definite(n, 4);
        let c = Mat::from_fn(n, n, |i, j| -0.01 * m[(i, j)]);
        let a = agrees_with_the_state_matrix(&system(&m, &c, &k), 1e-12);
        assert!(a.modes.iter().all(|m| m.class == Class::Unstable));
        let growth = a.modes[0].growth_rate.unwrap();
        assert!(
            (growth - 0.005).abs() < 1e-12,
            "γ = −0.01: Re λ = 0.005, not {growth}"
        );
    }

    #[test]
    fn a_dashpot_on_one_coordinate_couples_the_modes_and_is_left_to_the_state_matrix() {
        let n = 6;
        let m = definite(n, 5);
        let k = definite(n, 6);
        let mut c = Mat::from_fn(n, n, |i, j| 0.05 * m[(i, j)] + 0.002 * k[(i, j)]);
        let settings = Settings::default();
        let sys = system(&m, &c, &k);
        assert!(
            classical_analysis(&sys, &sys.dense(), &settings)
                .unwrap()
                .is_some()
        );
        // A coupling of 10⁻⁶ of ‖C‖ is far above rounding: the shortcut declines.
        c[(2, 2)] += 1e-6 * c.norm_l2();
        let sys = system(&m, &c, &k);
        assert!(
            classical_analysis(&sys, &sys.dense(), &settings)
                .unwrap()
                .is_none()
        );
        let a = crate::analyse(&sys, &settings).unwrap();
        assert_eq!(a.method, Method::StateMatrix);
    }

    #[test]
    fn rigid_body_and_statically_unstable_models_are_left_to_the_state_matrix() {
        let settings = Settings::default();
        let m = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
        // A free pair (K singular), a soft one (K's smaller eigenvalue 10⁻¹² of the larger,
        // within the rank threshold) and an inverted one (K indefinite).
        for soft in [0.0, 1e-12, -5.0] {
            let k = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { -1.0 } + 0.5 * soft);
            let c = Mat::from_fn(2, 2, |i, j| 0.1 * m[(i, j)] + 0.01 * k[(i, j)]);
            let sys = system(&m, &c, &k);
            assert!(
                classical_analysis(&sys, &sys.dense(), &settings)
                    .unwrap()
                    .is_none(),
                "{soft}"
            );
            assert_ne!(
                crate::analyse(&sys, &settings).unwrap().method,
                Method::ClassicallyDamped
            );
        }
    }
}
