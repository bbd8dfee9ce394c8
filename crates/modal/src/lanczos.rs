//! The lowest modes of a large sparse Kφ = ω²Mφ by shift-invert Lanczos.
//!
//! With a shift σ just below zero, the operator OP = (K − σM)⁻¹M is self-adjoint in the
//! M-inner product and its largest eigenvalues θ = 1/(ω² − σ) belong to the lowest ω², well
//! separated even when the spectrum is dense at the top (a 10,000-mass chain). K − σM is
//! factorised once with faer's sparse Cholesky (sparse LU when it is indefinite); each Lanczos
//! step is one solve and one product with M. The Krylov basis is kept and fully
//! re-orthogonalised (twice), which costs O(n·steps) per step and removes the ghost
//! eigenvalues of plain Lanczos; steps are added until the wanted Ritz pairs have converged.
//! A shift just below zero (−1e-11 of ‖K‖/‖M‖) keeps K − σM positive definite for free
//! structures (singular K), whose rigid-body modes then come out as ω² ≈ 0, while leaving the
//! lowest real modes' θ well apart even on a million-mass chain.
//!
//! # References
//!
//! - T. Ericsson and A. Ruhe, "The spectral transformation Lanczos method for the numerical
//!   solution of large sparse generalized symmetric eigenvalue problems", Math. Comp. 35
//!   (1980) 1251–1268.
//! - B. N. Parlett, *The Symmetric Eigenvalue Problem*, SIAM (1998), ch. 13.

use faer::Mat;
use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};
use sulky_mech::NumericMatrix;

use crate::classical::{commutes, modal_rates, product, push_decoupled};
use crate::error::ModalError;
use crate::modes::{
    Analysis, Method, Mode, Settings, finish, real_mode, rigid_mode, undamped_mode,
};
use crate::shape::{normalised, normalised_real};
use crate::system::System;
use crate::undamped::UndampedModes;

/// A factorised K − σM, solving in place.
type Solver = dyn Fn(&mut Mat<f64>);

/// Relative residual at which a Ritz pair counts as converged.
const CONVERGED: f64 = 1e-13;

/// y = A x for a matrix stored by rows.
fn apply(a: &NumericMatrix, x: &[f64], y: &mut [f64]) {
    for (yi, row) in y.iter_mut().zip(&a.rows) {
        *yi = row.iter().map(|&(j, v)| v * x[j]).sum();
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Whether a sparse matrix is symmetric to 1e-12 of its largest entry, else the first
/// offending pair.
fn asymmetric_pair(a: &NumericMatrix) -> Option<(usize, usize)> {
    let scale = a
        .rows
        .iter()
        .flatten()
        .fold(0.0f64, |s, &(_, v)| s.max(v.abs()));
    let get = |i: usize, j: usize| {
        a.rows[i]
            .binary_search_by_key(&j, |&(c, _)| c)
            .map_or(0.0, |k| a.rows[i][k].1)
    };
    for (i, row) in a.rows.iter().enumerate() {
        for &(j, v) in row {
            if (v - get(j, i)).abs() > 1e-12 * scale {
                return Some((i, j));
            }
        }
    }
    None
}

/// The `count` lowest modes of Kφ = ω²Mφ (C is not used).
pub(crate) fn lowest_modes(
    system: &System,
    count: usize,
    _settings: &Settings,
) -> Result<UndampedModes, ModalError> {
    let n = system.len();
    let (m, k) = (&system.matrices.m, &system.matrices.k);
    let names = &system.coordinates;
    for (label, a) in [("M", m), ("K", k)] {
        if let Some((i, j)) = asymmetric_pair(a) {
            return Err(ModalError::TooLarge(format!(
                "{label} is not symmetric ({label}[{}][{}] differs from {label}[{}][{}]); above the dense limit sulky finds undamped modes of symmetric models only\n  = help: check the equations of `{}` and `{}`",
                names[i], names[j], names[j], names[i], names[i], names[j]
            )));
        }
    }
    for (i, row) in m.rows.iter().enumerate() {
        let d = row
            .binary_search_by_key(&i, |&(c, _)| c)
            .map_or(0.0, |p| row[p].1);
        if d <= 0.0 {
            return Err(ModalError::TooLarge(format!(
                "`{}` has no positive mass (M[{0}][{0}] = {d}); above the dense limit sulky needs a positive definite M\n  = help: give every coordinate a mass or inertia",
                names[i]
            )));
        }
    }
    let count = count.min(n);
    let max_abs = |a: &NumericMatrix| {
        a.rows
            .iter()
            .flatten()
            .fold(0.0f64, |s, &(_, v)| s.max(v.abs()))
    };
    let (km, mm) = (max_abs(k), max_abs(m));
    let scale = if km > 0.0 { km / mm } else { 1.0 };
    // Just below zero, by far less than the wanted ω² are apart: the Ritz values θ = 1/(ω² − σ)
    // of the lowest modes must be well separated, or Lanczos needs a step per mode it cannot
    // tell apart (at σ = −1e-8·scale a fixed 1,000,000-mass chain's lowest 40 modes shared θ to
    // 0.2 %). K − σM stays positive definite for a singular K, with a condition of about 1e11,
    // whose solves are still accurate to 1e-5.
    let sigma = -1e-11 * scale;
    // K − σM, both stored by sorted rows, as one sparse matrix.
    let mut triplets = Vec::new();
    for i in 0..n {
        let (mut a, mut b) = (k.rows[i].iter().peekable(), m.rows[i].iter().peekable());
        loop {
            let entry = match (a.peek(), b.peek()) {
                (Some(&&(ja, va)), Some(&&(jb, vb))) => {
                    if ja == jb {
                        a.next();
                        b.next();
                        (ja, va - sigma * vb)
                    } else if ja < jb {
                        a.next();
                        (ja, va)
                    } else {
                        b.next();
                        (jb, -sigma * vb)
                    }
                }
                (Some(&&(ja, va)), None) => {
                    a.next();
                    (ja, va)
                }
                (None, Some(&&(jb, vb))) => {
                    b.next();
                    (jb, -sigma * vb)
                }
                (None, None) => break,
            };
            triplets.push(Triplet::new(i, entry.0, entry.1));
        }
    }
    let shifted = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|_| ModalError::TooLarge("the sparse matrix could not be built".into()))?;
    let solve: Box<Solver> = match shifted.sp_cholesky(faer::Side::Lower) {
        Ok(llt) => Box::new(move |x: &mut Mat<f64>| llt.solve_in_place(x.as_mut())),
        Err(_) => {
            let lu = shifted.sp_lu().map_err(|_| {
                ModalError::Undetermined(
                    "K − σM is singular for the Lanczos shift; the model has modes at exactly that shift".into(),
                )
            })?;
            Box::new(move |x: &mut Mat<f64>| lu.solve_in_place(x.as_mut()))
        }
    };
    let mut buffer = Mat::<f64>::zeros(n, 1);
    let mut mx = vec![0.0; n];
    let mut op = |x: &[f64], out: &mut Vec<f64>| {
        apply(m, x, &mut mx);
        for i in 0..n {
            buffer[(i, 0)] = mx[i];
        }
        solve(&mut buffer);
        out.clear();
        out.extend((0..n).map(|i| buffer[(i, 0)]));
    };
    let mnorm = |x: &[f64], scratch: &mut Vec<f64>| {
        scratch.resize(n, 0.0);
        apply(m, x, scratch);
        dot(x, scratch).max(0.0).sqrt()
    };
    // A deterministic start vector with a component along every mode, pushed through OP once
    // so that it lies in the range that matters.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let start: Vec<f64> = (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let mut scratch = Vec::new();
    let mut v0 = Vec::new();
    op(&start, &mut v0);
    let norm0 = mnorm(&v0, &mut scratch);
    if !(norm0 > 0.0 && norm0.is_finite()) {
        return Err(ModalError::NoConvergence("Lanczos start"));
    }
    let mut basis: Vec<Vec<f64>> = vec![v0.iter().map(|x| x / norm0).collect()];
    let mut mbasis: Vec<Vec<f64>> = Vec::new();
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let max_steps = n;
    let mut w = Vec::new();
    let mut mw = vec![0.0; n];
    loop {
        let j = basis.len() - 1;
        let mut mv = vec![0.0; n];
        apply(m, &basis[j], &mut mv);
        mbasis.push(mv);
        op(&basis[j], &mut w);
        let a = dot(&mbasis[j], &w);
        alpha.push(a);
        // Full re-orthogonalisation in the M-inner product, twice.
        for _ in 0..2 {
            apply(m, &w, &mut mw);
            for (v, _) in basis.iter().zip(&mbasis) {
                let c = dot(v, &mw);
                for (wi, vi) in w.iter_mut().zip(v) {
                    *wi -= c * vi;
                }
            }
        }
        let b = mnorm(&w, &mut scratch);
        let steps = alpha.len();
        let biggest = alpha.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let invariant = b <= 1e-12 * biggest;
        let check = invariant || steps == max_steps || (steps >= count && steps % 5 == 0);
        if check {
            let t = Mat::from_fn(steps, steps, |r, c| {
                if r == c {
                    alpha[r]
                } else if r + 1 == c {
                    beta[r]
                } else if c + 1 == r {
                    beta[c]
                } else {
                    0.0
                }
            });
            let evd = t
                .self_adjoint_eigen(faer::Side::Lower)
                .map_err(|_| ModalError::NoConvergence("Lanczos tridiagonal eigenvalues"))?;
            // The wanted Ritz values: the largest |θ|.
            let mut idx: Vec<usize> = (0..steps).collect();
            idx.sort_by(|&p, &q| evd.S()[q].abs().total_cmp(&evd.S()[p].abs()));
            idx.truncate(count.min(steps));
            let top = evd.S()[idx[0]].abs();
            let converged = idx
                .iter()
                .all(|&i| (b * evd.U()[(steps - 1, i)]).abs() <= CONVERGED * top);
            if converged || invariant || steps == max_steps {
                let mut pairs: Vec<(f64, Vec<f64>)> = idx
                    .iter()
                    .map(|&i| {
                        let theta = evd.S()[i];
                        let mut x = vec![0.0; n];
                        for (r, v) in basis.iter().take(steps).enumerate() {
                            let s = evd.U()[(r, i)];
                            for (xi, vi) in x.iter_mut().zip(v) {
                                *xi += s * vi;
                            }
                        }
                        (sigma + 1.0 / theta, x)
                    })
                    .collect();
                pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
                let mut shapes = Mat::zeros(n, pairs.len());
                for (c, (_, x)) in pairs.iter().enumerate() {
                    let norm = mnorm(x, &mut scratch);
                    let big = x.iter().copied().fold(
                        0.0f64,
                        |a, v| {
                            if v.abs() > a.abs() { v } else { a }
                        },
                    );
                    let sign = if big < 0.0 { -1.0 } else { 1.0 };
                    for (i, &xi) in x.iter().enumerate() {
                        shapes[(i, c)] = sign * xi / norm;
                    }
                }
                return Ok(UndampedModes {
                    coordinates: system.coordinates.clone(),
                    omega_squared: pairs.iter().map(|p| p.0).collect(),
                    shapes,
                    scale,
                });
            }
        }
        if invariant || steps == max_steps {
            return Err(ModalError::NoConvergence("Lanczos iteration"));
        }
        beta.push(b);
        basis.push(w.iter().map(|x| x / b).collect());
    }
}

/// ω² at or below this many units of roundoff of ‖K‖/‖M‖ is a rigid-body mode in the sparse
/// analysis (computed rigid-body modes come out at a few units).
const SPARSE_ZERO: f64 = 1e3;

/// Above the dense limit: the lowest undamped modes by shift-invert Lanczos, and for a damped
/// model their damped eigenvalues: exact when the damping is classical (each shape is a damped
/// mode too), approximate from C projected onto the shapes otherwise.
pub(crate) fn sparse_analysis(
    system: &System,
    settings: &Settings,
) -> Result<Analysis, ModalError> {
    let found = lowest_modes(system, settings.count, settings)?;
    let n = system.len();
    let biggest = found
        .omega_squared
        .iter()
        .fold(0.0f64, |a, &w| a.max(w.abs()));
    // Zero to within the shift-invert solve's roundoff. The rank tolerance (1e-9 of the
    // scale) would call a slow but real oscillation rigid: a fixed 100,000-mass chain's first
    // mode has ω² at 5e-10 of ‖K‖/‖M‖, while a true rigid-body mode comes out near
    // ε·‖K‖/‖M‖.
    let rigid: Vec<bool> = found
        .omega_squared
        .iter()
        .map(|w2| w2.abs() <= SPARSE_ZERO * f64::EPSILON * found.scale)
        .collect();
    let mut notes = vec![format!(
        "{} coordinates is above the dense limit ({}): only the lowest {} modes of Kφ = ω²Mφ were computed",
        n,
        settings.dense_limit,
        found.omega_squared.len()
    )];
    notes.extend(system.notes.iter().cloned());
    let modes = if system.undamped() {
        decoupled_modes(&found, &rigid, None, biggest, settings)
    } else if commutes(system) == Some(true) {
        // A classically damped model's computed shapes are damped modes too (Cφ = γMφ
        // each): their eigenvalues are then exact, from a'' + γa' + ω²a = 0.
        notes.push(
            "the damping is classical (C M⁻¹ K = K M⁻¹ C: the undamped modes decouple C), so these modes' damped eigenvalues are exact"
                .into(),
        );
        let gamma = modal_rates(system, found.shapes.as_ref());
        decoupled_modes(&found, &rigid, Some(&gamma), biggest, settings)
    } else {
        notes.push(format!(
            "C couples the modes (or M is not diagonal): their damped eigenvalues are those of C projected onto the {} computed shapes (ΦᵀCΦ), approximate, since C's coupling to the modes above them is left out",
            found.len()
        ));
        projected_modes(system, &found, &rigid, settings, &mut notes)?
    };
    let mut a = finish(
        system,
        modes,
        Method::Lanczos,
        biggest.sqrt().max(f64::MIN_POSITIVE),
        notes,
    )?;
    a.partial = true;
    Ok(a)
}

/// The modes of the computed shapes when nothing couples them: undamped (`gamma` `None`), or
/// each with its own damping rate γ_j. A rigid-body shape drifts (a Jordan block) unless C
/// grounds it (γ ≠ 0: a simple zero, and the motion settling at the rate γ).
/// `biggest` is the largest |ω²| among them, whose root is the reference frequency.
fn decoupled_modes(
    found: &UndampedModes,
    rigid: &[bool],
    gamma: Option<&[f64]>,
    biggest: f64,
    settings: &Settings,
) -> Vec<Mode> {
    let n = found.shapes.nrows();
    let omega0 = biggest.sqrt().max(f64::MIN_POSITIVE);
    let mut modes = Vec::new();
    for (j, &w2) in found.omega_squared.iter().enumerate() {
        let shape = normalised_real(found.shapes.col(j));
        let g = gamma.map_or(0.0, |gamma| gamma[j]);
        if rigid[j] {
            let damped = g.abs() > 1e-12 * omega0;
            let mut m = rigid_mode(
                Mat::from_fn(n, 1, |i, _| shape[i].re).as_ref(),
                0,
                !damped,
                (Vec::new(), false),
                if damped { 1 } else { 2 },
            );
            m.shape = shape.clone();
            modes.push(m);
            if damped {
                modes.push(real_mode(-g, shape));
            }
        } else if gamma.is_some() {
            push_decoupled(
                w2 / biggest,
                g / omega0,
                omega0,
                settings,
                shape,
                &mut modes,
            );
        } else if w2 > 0.0 {
            modes.push(undamped_mode(w2.sqrt(), shape));
        } else {
            let s = (-w2).sqrt();
            modes.push(real_mode(s, shape.clone()));
            modes.push(real_mode(-s, shape));
        }
    }
    modes
}

/// The damped modes when C couples the computed shapes Φ, approximately: the k × k system
/// ΦᵀMΦ = I, ΦᵀCΦ, ΦᵀKΦ = Ω² (a rigid-body shape's ω² taken as exactly 0) by the dense
/// analysis, which also decides from ranks which rigid-body modes C grounds, and each of its
/// shapes q mapped back to the coordinates as Φq. Its notes are added to `notes`.
fn projected_modes(
    system: &System,
    found: &UndampedModes,
    rigid: &[bool],
    settings: &Settings,
    notes: &mut Vec<String>,
) -> Result<Vec<Mode>, ModalError> {
    let (n, k) = (found.shapes.nrows(), found.len());
    let phi = found.shapes.as_ref();
    let cp = product(&system.matrices.c, None, phi);
    let projected = phi.transpose() * &cp;
    let c = Mat::from_fn(k, k, |i, j| 0.5 * (projected[(i, j)] + projected[(j, i)]));
    let stiffness = Mat::from_fn(k, k, |i, j| {
        if i == j && !rigid[i] {
            found.omega_squared[i]
        } else {
            0.0
        }
    });
    let names: Vec<String> = (1..=k).map(|j| format!("shape {j}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let identity = Mat::<f64>::identity(k, k);
    let reduced = System::from_dense(
        &system.name,
        &refs,
        identity.as_ref(),
        c.as_ref(),
        stiffness.as_ref(),
    )?;
    let dense = Settings {
        dense_limit: usize::MAX,
        ..settings.clone()
    };
    let analysis = crate::modes::analyse(&reduced, &dense)?;
    notes.extend(analysis.notes);
    Ok(analysis
        .modes
        .into_iter()
        .map(|mut m| {
            let x: Vec<c64> = (0..n)
                .map(|i| (0..k).map(|j| m.shape[j] * phi[(i, j)]).sum())
                .collect();
            m.shape = normalised(x);
            m
        })
        .collect())
}
