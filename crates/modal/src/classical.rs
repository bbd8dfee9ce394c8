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
    Analysis, Method, Mode, Settings, complex_root, finish, oscillating_mode, real_mode,
};
use crate::shape::normalised_real;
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
    let Some(gamma) = decoupled_damping(system, Some(d), found.phi.as_ref()) else {
        return Ok(None);
    };
    let omega0 = found.omega0;
    let mut modes = Vec::with_capacity(system.len());
    for (j, &g) in gamma.iter().enumerate() {
        let shape = normalised_real(found.phi.col(j));
        push_decoupled(found.mu[j], g / omega0, omega0, settings, shape, &mut modes);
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

/// The modes of one decoupled coordinate a'' + γa' + ω²a = 0 with the shape `shape`, in units
/// of ω₀ (`omega0`): ν² + gν + μ = 0 with ν = λ/ω₀, g = γ/ω₀ and μ = ω²/ω₀² (not zero). A
/// complex pair is one mode; two real roots (overdamped, or μ < 0) are two.
pub(crate) fn push_decoupled(
    mu: f64,
    g: f64,
    omega0: f64,
    settings: &Settings,
    shape: Vec<c64>,
    modes: &mut Vec<Mode>,
) {
    // Within rounding of critical damping the discriminant's sign is noise, and a root pair
    // ±√(ε)·ω apart would be too: that is the double root −g/2.
    let disc = g * g - 4.0 * mu;
    let disc = if disc.abs() <= 16.0 * f64::EPSILON * (g * g + 4.0 * mu.abs()) {
        0.0
    } else {
        disc
    };
    let pair = c64::new(-0.5 * g, 0.5 * (-disc).max(0.0).sqrt());
    if disc < 0.0 && complex_root(pair) {
        modes.push(oscillating_mode(pair, omega0, settings, shape, 2));
    } else {
        // Two real roots, the larger in size without cancellation, the other from the product
        // μ (q ≠ 0: with g = 0 the roots are real only when μ < 0, and then d > 0).
        let q = -0.5 * (g + disc.max(0.0).sqrt().copysign(g));
        modes.push(real_mode(q * omega0, shape.clone()));
        modes.push(real_mode(mu / q * omega0, shape));
    }
}

/// γ_j = φ_jᵀCφ_j / φ_jᵀMφ_j for every column φ_j of `phi`, or `None` when some residual
/// Cφ_j − γ_j Mφ_j exceeds [`COUPLING`]·‖C‖·‖φ_j‖ (C does not decouple that mode). The
/// products come from the sparse rows, or from `dense` where that is cheaper.
fn decoupled_damping(
    system: &System,
    dense: Option<&Dense>,
    phi: MatRef<'_, f64>,
) -> Option<Vec<f64>> {
    let (c, m) = (&system.matrices.c, &system.matrices.m);
    let size = c
        .rows
        .iter()
        .flatten()
        .map(|&(_, v)| v * v)
        .sum::<f64>()
        .sqrt();
    let cp = product(c, dense.map(|d| &d.c), phi);
    let mp = product(m, dense.map(|d| &d.m), phi);
    let n = phi.nrows();
    let mut gamma = Vec::with_capacity(phi.ncols());
    for j in 0..phi.ncols() {
        let (x, y, z) = (phi.col(j), cp.col(j), mp.col(j));
        let g = (0..n).map(|i| x[i] * y[i]).sum::<f64>() / (0..n).map(|i| x[i] * z[i]).sum::<f64>();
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

/// Whether C M⁻¹ K = K M⁻¹ C, Caughey and O'Kelly's condition for classical damping, for a
/// diagonal M: tested on two fixed pseudo-random vectors v by comparing C M⁻¹ K v with
/// K M⁻¹ C v entry by entry, to a few rounding errors of the same products in absolute
/// values. `None` when M is not diagonal with positive entries. This is how the sparse
/// analysis decides, because the shapes it computes are accurate only to about 10⁻⁷ of their
/// size in the highest mode, so a residual test on them cannot tell rounding from coupling.
pub(crate) fn commutes(system: &System) -> Option<bool> {
    let (m, c, k) = (&system.matrices.m, &system.matrices.c, &system.matrices.k);
    let mut mass = Vec::with_capacity(m.n);
    for (i, row) in m.rows.iter().enumerate() {
        match row.as_slice() {
            [(j, v)] if *j == i && *v > 0.0 => mass.push(*v),
            _ => return None,
        }
    }
    let longest = c
        .rows
        .iter()
        .chain(&k.rows)
        .map(Vec::len)
        .max()
        .unwrap_or(0);
    let tolerance = 4.0 * (longest + 2) as f64 * f64::EPSILON;
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    for _ in 0..2 {
        let v: Vec<f64> = (0..m.n)
            .map(|_| {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let over_m =
            |x: Vec<f64>| -> Vec<f64> { x.iter().zip(&mass).map(|(x, m)| x / m).collect() };
        let a = apply(c, &over_m(apply(k, &v, false)), false);
        let b = apply(k, &over_m(apply(c, &v, false)), false);
        let a_size = apply(c, &over_m(apply(k, &v, true)), true);
        let b_size = apply(k, &over_m(apply(c, &v, true)), true);
        let agree = (0..m.n).all(|i| (a[i] - b[i]).abs() <= tolerance * (a_size[i] + b_size[i]));
        if !agree {
            return Some(false);
        }
    }
    Some(true)
}

/// γ_j = φ_jᵀCφ_j / φ_jᵀMφ_j for every column of `phi` (of a classically damped model, where
/// each φ_j is a damped mode too), from the sparse rows.
pub(crate) fn modal_rates(system: &System, phi: MatRef<'_, f64>) -> Vec<f64> {
    let cp = product(&system.matrices.c, None, phi);
    let mp = product(&system.matrices.m, None, phi);
    (0..phi.ncols())
        .map(|j| {
            let (x, y, z) = (phi.col(j), cp.col(j), mp.col(j));
            let n = x.nrows();
            (0..n).map(|i| x[i] * y[i]).sum::<f64>() / (0..n).map(|i| x[i] * z[i]).sum::<f64>()
        })
        .collect()
}

/// A x from the sparse rows, or |A| |x| when `sizes`.
fn apply(a: &NumericMatrix, x: &[f64], sizes: bool) -> Vec<f64> {
    a.rows
        .iter()
        .map(|row| {
            row.iter()
                .map(|&(j, v)| if sizes { (v * x[j]).abs() } else { v * x[j] })
                .sum()
        })
        .collect()
}

/// A x, from the sparse rows unless A has more than n²/8 entries and its dense form is at hand
/// (a chain's C and M take O(n) per column).
pub(crate) fn product(
    rows: &NumericMatrix,
    dense: Option<&Mat<f64>>,
    x: MatRef<'_, f64>,
) -> Mat<f64> {
    let n = x.nrows();
    let entries: usize = rows.rows.iter().map(Vec::len).sum();
    if let Some(dense) = dense
        && entries.saturating_mul(8) > n.saturating_mul(n)
    {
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
        let (sparse, dense) = (product(rows, Some(&k), x.as_ref()), &k * &x);
        assert!((&sparse - &dense).norm_max() <= 1e-12 * dense.norm_max());
    }

    #[test]
    fn the_commutation_test_tells_classical_damping_from_a_coupling_dashpot() {
        let n = 9;
        let m = Mat::from_fn(n, n, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 });
        let k = definite(n, 11);
        let minv_k = Mat::from_fn(n, n, |i, j| k[(i, j)] / m[(i, i)]);
        let kmk = &k * &minv_k;
        // Rayleigh and a three-term Caughey series commute; one dashpot more does not, even at
        // 10⁻⁹ of C's size; a consistent (non-diagonal) M is not tested.
        let rayleigh = Mat::from_fn(n, n, |i, j| 0.3 * m[(i, j)] + 0.01 * k[(i, j)]);
        let caughey = Mat::from_fn(n, n, |i, j| {
            let sym = 0.5 * (kmk[(i, j)] + kmk[(j, i)]);
            0.3 * m[(i, j)] + 0.01 * k[(i, j)] + 1e-4 * sym
        });
        assert_eq!(commutes(&system(&m, &rayleigh, &k)), Some(true));
        assert_eq!(commutes(&system(&m, &caughey, &k)), Some(true));
        let mut local = rayleigh.clone();
        local[(4, 4)] += 1e-9 * rayleigh.norm_l2();
        assert_eq!(commutes(&system(&m, &local, &k)), Some(false));
        let mut consistent = m.clone();
        consistent[(0, 1)] = 0.1;
        consistent[(1, 0)] = 0.1;
        assert_eq!(commutes(&system(&consistent, &rayleigh, &k)), None);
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
    fn an_ill_conditioned_chain_with_rayleigh_damping_matches_the_state_matrix() {
        // Masses over 4 decades and springs over 4 along a chain of 40: ω spans five decades,
        // and the shortcut must agree with the state matrix (to its accuracy on such a spread,
        // 1e-9 of the largest eigenvalue). Over 8 and 8 decades K's smallest eigenvalue falls
        // within twice the state matrix path's rank threshold, and the shortcut declines.
        let n = 40;
        for decades in [4.0, 8.0] {
            let mass = |i: usize| 10f64.powf(-decades * ((i * 17) % n) as f64 / n as f64);
            let spring =
                |i: usize| 10f64.powf(decades * ((i * 23) % (n + 1)) as f64 / (n + 1) as f64);
            let m = Mat::from_fn(n, n, |i, j| if i == j { mass(i) } else { 0.0 });
            let k = Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
                0 => spring(i) + spring(i + 1),
                1 => -spring(i.max(j)),
                _ => 0.0,
            });
            let c = Mat::from_fn(n, n, |i, j| 0.1 * m[(i, j)] + 1e-4 * k[(i, j)]);
            let sys = system(&m, &c, &k);
            if decades < 5.0 {
                agrees_with_the_state_matrix(&sys, 1e-9);
            } else {
                let shortcut = classical_analysis(&sys, &sys.dense(), &Settings::default());
                assert!(shortcut.unwrap().is_none());
            }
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
