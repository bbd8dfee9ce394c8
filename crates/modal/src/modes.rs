//! Modes and stability classes of M q'' + C q' + K q = 0.
//!
//! Every eigenvalue λ of λ²M + λC + K gets one class:
//!
//! | class | meaning |
//! |---|---|
//! | `rigid-body` | λ = 0: a motion nothing resists (counted from ranks, see `structure.rs`) |
//! | `infinite` | a massless coordinate's constraint (only when M is singular) |
//! | `unstable` | Re λ > 0: grows like e^(Re λ·t) |
//! | `undamped` | Re λ = 0 within the tolerance: oscillates forever |
//! | `stable` | Re λ < 0: decays |
//!
//! Conjugate pairs form one [`Mode`], with natural frequency |λ| and damping ratio −Re λ/|λ|.

use faer::{Mat, MatRef, c64};
use std::borrow::Cow;

use crate::classical::classical_analysis;
use crate::eigen::{RawEigen, normalise, pencil_eigen, state_eigen, symmetric_eigen};
use crate::error::ModalError;
use crate::linalg::{asymmetry, canonical, definite_above, null_split};
use crate::shape::{normalised, normalised_real};
use crate::structure::{ZeroStructure, zero_structure};
use crate::system::{Dense, System};

/// Settings of the modal analysis. Defaults suit models whose entries span up to about eight
/// orders of magnitude.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Singular values below this fraction of the largest (of the normalised M, C, K) count as
    /// zero when deciding ranks: rigid-body and massless directions. Default 1e-9.
    pub rank_tolerance: f64,
    /// A mode with |Re λ| ≤ `real_tolerance`·|λ| (plus 1e-12 of the reference frequency) is
    /// `undamped` rather than stable or unstable. Default 1e-9.
    pub real_tolerance: f64,
    /// Above this many coordinates the analysis is sparse: the lowest `count` undamped modes
    /// by shift-invert Lanczos. Default 3000.
    pub dense_limit: usize,
    /// How many of the lowest modes a sparse analysis computes. Default 10.
    pub count: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rank_tolerance: 1e-9,
            real_tolerance: 1e-9,
            dense_limit: 3000,
            count: 10,
        }
    }
}

impl Settings {
    /// Checks that the tolerances are in (0, 1) and the counts positive.
    pub fn validate(&self) -> Result<(), ModalError> {
        for (name, v) in [
            ("rank_tolerance", self.rank_tolerance),
            ("real_tolerance", self.real_tolerance),
        ] {
            if !(v > 0.0 && v < 1.0) {
                return Err(ModalError::Settings(format!(
                    "{name} must be between 0 and 1, not {v}"
                )));
            }
        }
        if self.count == 0 {
            return Err(ModalError::Settings("count must be at least 1".into()));
        }
        Ok(())
    }
}

/// The stability class of an eigenvalue.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// λ = 0: nothing resists the motion.
    RigidBody,
    /// Re λ > 0: the motion grows.
    Unstable,
    /// Purely imaginary: oscillates without decay.
    Undamped,
    /// Re λ < 0: decays.
    Stable,
    /// An infinite eigenvalue of a massless coordinate (singular M).
    Infinite,
}

impl Class {
    /// The name used in JSON and tables: `stable`, `undamped`, `rigid-body`, `unstable`,
    /// `infinite`.
    pub fn as_str(self) -> &'static str {
        match self {
            Class::Stable => "stable",
            Class::Undamped => "undamped",
            Class::RigidBody => "rigid-body",
            Class::Unstable => "unstable",
            Class::Infinite => "infinite",
        }
    }
}

/// One eigenvalue with its class and the mode it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Eigenvalue {
    /// λ in 1/s; `None` when infinite.
    pub value: Option<c64>,
    /// Its class.
    pub class: Class,
    /// Index into [`Analysis::modes`].
    pub mode: usize,
}

/// A mode: a conjugate pair, a real eigenvalue, a rigid-body direction or a massless one.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Its class.
    pub class: Class,
    /// The representative eigenvalue (Im ≥ 0) in 1/s; 0 for rigid-body, `None` if infinite.
    pub eigenvalue: Option<c64>,
    /// |λ| in rad/s for oscillating modes (0 for rigid-body); `None` for real eigenvalues
    /// (they do not oscillate) and infinite ones.
    pub natural_frequency: Option<f64>,
    /// −Re λ / |λ| for oscillating modes (0 when undamped, negative when unstable).
    pub damping_ratio: Option<f64>,
    /// Re λ (1/s) when unstable.
    pub growth_rate: Option<f64>,
    /// ln 2 / Re λ (s) when unstable.
    pub doubling_time: Option<f64>,
    /// The shape in coordinate order, scaled so that its largest entry is 1.
    pub shape: Vec<c64>,
    /// How many eigenvalues it stands for (2 for a pair or a defective zero).
    pub multiplicity: usize,
    /// Rigid-body only: the zero eigenvalue is defective (a Jordan block), so the motion drifts
    /// like t from an initial velocity, with nothing damping it.
    pub jordan: bool,
    /// Rigid-body only: the inputs that push along it (it then drifts under them).
    pub forced_by: Vec<String>,
    /// Rigid-body only: a constant load (gravity, a fixed force) pushes along it, so it
    /// accelerates steadily.
    pub loaded: bool,
}

impl Mode {
    /// The natural frequency in Hz.
    pub fn freq_hz(&self) -> Option<f64> {
        self.natural_frequency
            .map(|w| w / (2.0 * std::f64::consts::PI))
    }
}

/// How the eigenvalues were computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// C = 0, K symmetric, M symmetric positive definite: the symmetric generalised problem
    /// Kφ = ω²Mφ.
    Symmetric,
    /// Classical damping: K, C, M symmetric, K and M positive definite, and the undamped modes
    /// diagonalise C, so each mode's pair of eigenvalues solves λ² + (φᵀCφ)λ + ω² = 0.
    ClassicallyDamped,
    /// The 2n × 2n state matrix (M invertible).
    StateMatrix,
    /// The generalised pencil by QZ (M singular).
    Pencil,
    /// The lowest modes of Kφ = ω²Mφ by shift-invert Lanczos on a sparse factorisation.
    Lanczos,
}

impl Method {
    /// A phrase for the output.
    pub fn describe(self) -> &'static str {
        match self {
            Method::Symmetric => "symmetric generalised eigenproblem Kφ = ω²Mφ (C = 0)",
            Method::ClassicallyDamped => {
                "undamped modes Kφ = ω²Mφ, which diagonalise C too (classical damping)"
            }
            Method::StateMatrix => "eigenvalues of the 2n × 2n state matrix",
            Method::Pencil => "generalised eigenvalues of the pencil (QZ), since M is singular",
            Method::Lanczos => "lowest modes by shift-invert Lanczos on a sparse factorisation",
        }
    }
}

/// The overall verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every mode decays.
    AsymptoticallyStable,
    /// Nothing grows, but some modes oscillate forever.
    MarginallyStable,
    /// Nothing grows exponentially, but rigid-body modes move freely (and may drift).
    RigidBody,
    /// Some mode grows exponentially.
    Unstable,
    /// Every eigenvalue is infinite: nothing has mass or damping, so there is no motion of
    /// its own (the coordinates follow the inputs at once).
    NoDynamics,
}

impl Verdict {
    /// In words.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::AsymptoticallyStable => "stable (every mode decays)",
            Verdict::MarginallyStable => "marginally stable (undamped modes oscillate forever)",
            Verdict::RigidBody => "stable apart from rigid-body modes",
            Verdict::Unstable => "unstable",
            Verdict::NoDynamics => {
                "no dynamics (every eigenvalue is infinite: no coordinate has mass or damping)"
            }
        }
    }
}

/// The result of a modal analysis.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// Coordinate names (the entries of every shape).
    pub coordinates: Vec<String>,
    /// The modes, rigid-body first, then by natural frequency, infinite last.
    pub modes: Vec<Mode>,
    /// Every eigenvalue (conjugates included), in the order of their modes.
    pub eigenvalues: Vec<Eigenvalue>,
    /// How they were computed.
    pub method: Method,
    /// The reference angular frequency that tolerances are relative to (rad/s).
    pub reference_frequency: f64,
    /// Only the lowest modes were computed (sparse analysis).
    pub partial: bool,
    /// Remarks on how the analysis was done.
    pub notes: Vec<String>,
}

impl Analysis {
    /// Whether no eigenvalue is unstable.
    pub fn stable(&self) -> bool {
        self.verdict() != Verdict::Unstable
    }

    /// The verdict from the classes.
    pub fn verdict(&self) -> Verdict {
        let has = |c: Class| self.modes.iter().any(|m| m.class == c);
        if has(Class::Unstable) {
            Verdict::Unstable
        } else if has(Class::RigidBody) {
            Verdict::RigidBody
        } else if has(Class::Undamped) {
            Verdict::MarginallyStable
        } else if self.modes.iter().all(|m| m.class == Class::Infinite) {
            Verdict::NoDynamics
        } else {
            Verdict::AsymptoticallyStable
        }
    }

    /// The modes of one class.
    pub fn of_class(&self, class: Class) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(move |m| m.class == class)
    }
}

/// The modes of a system: dense up to `settings.dense_limit` coordinates, the lowest
/// `settings.count` undamped modes above it.
pub fn analyse(system: &System, settings: &Settings) -> Result<Analysis, ModalError> {
    analyse_given(system, settings, None)
}

/// [`analyse`] with the dense matrices when the caller has them already (a report builds
/// them once for the analysis and the diagnosis: at 2,000 coordinates each copy is 96 MB).
pub(crate) fn analyse_given(
    system: &System,
    settings: &Settings,
    dense: Option<&Dense>,
) -> Result<Analysis, ModalError> {
    settings.validate()?;
    if system.len() > settings.dense_limit {
        return crate::lanczos::sparse_analysis(system, settings);
    }
    let d = dense.map_or_else(|| Cow::Owned(system.dense()), Cow::Borrowed);
    let d = &*d;
    check_determined(system, d)?;
    let symmetric = d.asymmetry(&d.k, 1e-12).is_none() && d.asymmetry(&d.m, 1e-12).is_none();
    if symmetric && system.undamped() {
        if let Some(found) = symmetric_eigen(d.m.as_ref(), d.k.as_ref())? {
            return symmetric_analysis(system, d, settings, &found);
        }
    } else if symmetric
        && d.asymmetry(&d.c, 1e-12).is_none()
        && let Some(analysis) = classical_analysis(system, d, settings)?
    {
        return Ok(analysis);
    }
    general(system, d, settings)
}

/// A coordinate that appears in no equation, or an equation with no coordinate in it, leaves
/// the motion undetermined (the pencil is singular): an error naming it.
fn check_determined(system: &System, d: &Dense) -> Result<(), ModalError> {
    let n = system.len();
    let names = &system.coordinates;
    let empty_column =
        |j: usize| (0..n).all(|i| d.m[(i, j)] == 0.0 && d.c[(i, j)] == 0.0 && d.k[(i, j)] == 0.0);
    let empty_row =
        |i: usize| (0..n).all(|j| d.m[(i, j)] == 0.0 && d.c[(i, j)] == 0.0 && d.k[(i, j)] == 0.0);
    let columns: Vec<&str> = (0..n)
        .filter(|&j| empty_column(j))
        .map(|j| names[j].as_str())
        .collect();
    if !columns.is_empty() {
        return Err(ModalError::Undetermined(format!(
            "the equations do not determine {}: no equation contains {} or {} rates (its columns of M, C and K are zero)\n  = help: give it a mass, a spring or a damper, or remove it from `coordinates:`",
            list(&columns),
            if columns.len() == 1 { "it" } else { "them" },
            if columns.len() == 1 { "its" } else { "their" },
        )));
    }
    let rows: Vec<&str> = (0..n)
        .filter(|&i| empty_row(i))
        .map(|i| names[i].as_str())
        .collect();
    if !rows.is_empty() {
        return Err(ModalError::Undetermined(format!(
            "the equation of {} contains no coordinate (its rows of M, C and K are zero), so the equations do not determine the motion\n  = help: write the equation of each coordinate in terms of the coordinates",
            list(&rows)
        )));
    }
    Ok(())
}

/// `a`, `a` and `b`, `a`, `b` and `c`.
pub(crate) fn list(names: &[&str]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match q.len() {
        0 => String::new(),
        1 => q[0].clone(),
        _ => format!("{} and {}", q[..q.len() - 1].join(", "), q[q.len() - 1]),
    }
}

fn symmetric_analysis(
    system: &System,
    d: &Dense,
    settings: &Settings,
    found: &crate::eigen::SymmetricModes,
) -> Result<Analysis, ModalError> {
    let n = system.len();
    let (mu, omega0, phi) = (&found.mu, found.omega0, found.phi.as_ref());
    let biggest = mu.iter().fold(0.0f64, |a, &w| a.max(w.abs()));
    let rigid: Vec<usize> = (0..n)
        .filter(|&j| mu[j].abs() <= settings.rank_tolerance * biggest || biggest == 0.0)
        .collect();
    let mut modes = Vec::new();
    if !rigid.is_empty() {
        let basis = Mat::from_fn(n, rigid.len(), |i, j| phi[(i, rigid[j])]);
        let directions = canonical(basis.as_ref());
        let forced = rigid_forcing(system, d, directions.as_ref(), directions.as_ref());
        for (j, forced_by) in forced.into_iter().enumerate() {
            modes.push(rigid_mode(directions.as_ref(), j, true, forced_by, 2));
        }
    }
    for j in (0..n).filter(|j| !rigid.contains(j)) {
        let shape = normalised_real(phi.col(j));
        if mu[j] > 0.0 {
            let w = mu[j].sqrt() * omega0;
            modes.push(undamped_mode(w, shape));
        } else {
            let s = (-mu[j]).sqrt() * omega0;
            modes.push(real_mode(s, shape.clone()));
            modes.push(real_mode(-s, shape));
        }
    }
    finish(
        system,
        modes,
        Method::Symmetric,
        (biggest.sqrt() * omega0).max(f64::MIN_POSITIVE),
        system.notes.clone(),
    )
}

/// An undamped oscillation at ω = `w` rad/s: the pair ±iω.
pub(crate) fn undamped_mode(w: f64, shape: Vec<c64>) -> Mode {
    Mode {
        class: Class::Undamped,
        eigenvalue: Some(c64::new(0.0, w)),
        natural_frequency: Some(w),
        damping_ratio: Some(0.0),
        growth_rate: None,
        doubling_time: None,
        shape,
        multiplicity: 2,
        jordan: false,
        forced_by: Vec::new(),
        loaded: false,
    }
}

/// Whether a computed eigenvalue μ (normalised) is complex: its imaginary part above 10⁻¹² of
/// its size. Below that it is a real eigenvalue, rounding apart.
pub(crate) fn complex_root(mu: c64) -> bool {
    mu.im.abs() > 1e-12 * mu.norm().max(f64::MIN_POSITIVE)
}

/// The mode of a complex pair μ, μ̄ (normalised; λ = ω₀μ, with `omega` = ω₀), standing for
/// `multiplicity` eigenvalues: stable, undamped or unstable by the sign of Re μ beyond
/// `settings.real_tolerance`·|μ| + 10⁻¹².
pub(crate) fn oscillating_mode(
    mu: c64,
    omega: f64,
    settings: &Settings,
    shape: Vec<c64>,
    multiplicity: usize,
) -> Mode {
    let lambda = mu * omega;
    let lambda = c64::new(lambda.re, lambda.im.abs());
    let wn = lambda.norm();
    let threshold = settings.real_tolerance * mu.norm() + 1e-12;
    let class = if mu.re > threshold {
        Class::Unstable
    } else if mu.re < -threshold {
        Class::Stable
    } else {
        Class::Undamped
    };
    let unstable = class == Class::Unstable;
    Mode {
        class,
        eigenvalue: Some(lambda),
        natural_frequency: Some(wn),
        damping_ratio: Some(if class == Class::Undamped {
            0.0
        } else {
            -lambda.re / wn
        }),
        growth_rate: unstable.then_some(lambda.re),
        doubling_time: unstable.then(|| std::f64::consts::LN_2 / lambda.re),
        shape,
        multiplicity,
        jordan: false,
        forced_by: Vec::new(),
        loaded: false,
    }
}

/// The mode of a real eigenvalue λ ≠ 0.
pub(crate) fn real_mode(lambda: f64, shape: Vec<c64>) -> Mode {
    let unstable = lambda > 0.0;
    Mode {
        class: if unstable {
            Class::Unstable
        } else {
            Class::Stable
        },
        eigenvalue: Some(c64::new(lambda, 0.0)),
        natural_frequency: None,
        damping_ratio: None,
        growth_rate: unstable.then_some(lambda),
        doubling_time: unstable.then(|| std::f64::consts::LN_2 / lambda),
        shape,
        multiplicity: 1,
        jordan: false,
        forced_by: Vec::new(),
        loaded: false,
    }
}

pub(crate) fn rigid_mode(
    directions: MatRef<'_, f64>,
    j: usize,
    jordan: bool,
    (forced_by, loaded): (Vec<String>, bool),
    multiplicity: usize,
) -> Mode {
    Mode {
        class: Class::RigidBody,
        eigenvalue: Some(c64::new(0.0, 0.0)),
        natural_frequency: Some(0.0),
        damping_ratio: None,
        growth_rate: None,
        doubling_time: None,
        shape: (0..directions.nrows())
            .map(|i| c64::new(directions[(i, j)], 0.0))
            .collect(),
        multiplicity,
        jordan,
        forced_by,
        loaded,
    }
}

/// Which inputs push along each rigid-body direction, and whether the constant load does:
/// projected on the rigid motions q = N a with the left null vectors L, the loads drive
/// G a'' + R a' = Lᵀ b with G = LᵀMN; a direction is pushed when its part of G⁺ Lᵀ b is
/// nonzero, for some order of some input.
fn rigid_forcing(
    system: &System,
    d: &Dense,
    directions: MatRef<'_, f64>,
    left: MatRef<'_, f64>,
) -> Vec<(Vec<String>, bool)> {
    let r = directions.ncols();
    let mut out = vec![(Vec::new(), false); r];
    if r == 0 {
        return out;
    }
    let g = left.transpose() * (&d.m * directions);
    let Ok(split) = null_split(g.as_ref(), 1e-12 * g.norm_max().max(f64::MIN_POSITIVE)) else {
        return out;
    };
    let pushes = |column: &[f64]| -> Vec<bool> {
        let size = column.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if size == 0.0 {
            return vec![false; r];
        }
        let b = Mat::from_fn(column.len(), 1, |i, _| column[i] / size);
        let f = left.transpose() * &b;
        if f.norm_max() <= 1e-10 {
            return vec![false; r];
        }
        let w = split.pinv_apply(f.as_ref());
        let big = w.norm_max();
        (0..r).map(|j| w[(j, 0)].abs() > 1e-8 * big).collect()
    };
    if let Ok(inputs) = &system.inputs {
        for input in inputs {
            let mut any = vec![false; r];
            for column in &input.columns {
                for (a, p) in any.iter_mut().zip(pushes(column)) {
                    *a |= p;
                }
            }
            for (j, p) in any.into_iter().enumerate() {
                if p {
                    out[j].0.push(input.input.clone());
                }
            }
        }
    }
    for (j, p) in pushes(&system.constant_load).into_iter().enumerate() {
        out[j].1 = p;
    }
    out
}

/// The damped analysis through the state matrix (M positive definite) or the pencil.
pub(crate) fn general(
    system: &System,
    d: &Dense,
    settings: &Settings,
) -> Result<Analysis, ModalError> {
    let n = system.len();
    let nm = normalise(d);
    let tol = settings.rank_tolerance;
    // A K̂ whose eigenvalues all exceed twice the rank threshold has no zero eigenvalue to
    // count: proved by one factorisation (O(n) for a chain), where counting them needs K̂'s
    // symmetric eigendecomposition or SVD.
    let zero = if asymmetry(nm.a0.as_ref(), 0.0).is_none() && definite_above(&nm.a0, 2.0 * tol) {
        ZeroStructure::none(n)
    } else {
        zero_structure(nm.a0.as_ref(), nm.a1.as_ref(), nm.a2.as_ref(), tol)?
    };
    // A symmetric positive definite M (the common case) has no massless direction: no need to
    // split it.
    let definite = asymmetry(nm.a2.as_ref(), 0.0).is_none()
        && nm.a2.llt(faer::Side::Lower).is_ok_and(|l| {
            let l = l.L();
            let n = l.nrows();
            let (lo, hi) = (0..n).fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
                (lo.min(l[(i, i)].abs()), hi.max(l[(i, i)].abs()))
            });
            // A small Cholesky pivot reveals a nearly singular M in all but contrived cases;
            // one that slips through is still analysed correctly by the state matrix, its
            // very large eigenvalues then reported as finite ones.
            lo * lo > 1e3 * tol * hi * hi
        });
    let inf = if definite {
        ZeroStructure::none(n)
    } else {
        zero_structure(nm.a2.as_ref(), nm.a1.as_ref(), nm.a0.as_ref(), tol)?
    };
    if zero.multiplicity + inf.multiplicity > 2 * n {
        return Err(ModalError::Undetermined(
            "the equations do not determine the motion (the matrix pencil λ²M + λC + K is singular)\n  = help: look for coordinates that appear in no equation, or equations that repeat each other".into(),
        ));
    }
    let (raw, method) = if inf.multiplicity == 0 && inf.directions.ncols() == 0 {
        (state_eigen(&nm)?, Method::StateMatrix)
    } else {
        (pencil_eigen(&nm)?, Method::Pencil)
    };
    let omega = nm.scale.omega;
    let mut notes = system.notes.clone();
    // Infinite: the least finite; rigid-body: the smallest of the rest.
    let mut order: Vec<usize> = (0..2 * n).collect();
    order.sort_by(|&a, &b| raw.finiteness[a].total_cmp(&raw.finiteness[b]));
    let infinite_count = inf.multiplicity.max(count_none(&raw)).min(2 * n);
    let infinite: Vec<usize> = order[..infinite_count].to_vec();
    let mut finite: Vec<(usize, c64)> = (0..2 * n)
        .filter(|j| !infinite.contains(j))
        .filter_map(|j| raw.mu[j].map(|m| (j, m)))
        .collect();
    finite.sort_by(|a, b| a.1.norm().total_cmp(&b.1.norm()));
    let rigid_count = zero.multiplicity.min(finite.len());
    let largest_rigid = finite[..rigid_count]
        .iter()
        .fold(0.0f64, |a, (_, m)| a.max(m.norm()));
    if rigid_count > 0 && largest_rigid > 1e-3 {
        notes.push(format!(
            "the rigid-body eigenvalues came out as large as {:.2e} rad/s (they are zero by the rank of K); the model may be close to having a weak spring",
            largest_rigid * omega
        ));
    }
    let rest = &finite[rigid_count..];
    let mut modes = Vec::new();
    // Rigid-body modes: one per direction; defective ones stand for two eigenvalues.
    let forced = rigid_forcing(system, d, zero.directions.as_ref(), zero.left.as_ref());
    let mut rigid_modes: Vec<Mode> = forced
        .into_iter()
        .enumerate()
        .map(|(j, forced_by)| {
            let jordan = zero.defective[j];
            rigid_mode(
                zero.directions.as_ref(),
                j,
                jordan,
                forced_by,
                1 + usize::from(jordan),
            )
        })
        .collect();
    let counted: usize = rigid_modes.iter().map(|m| m.multiplicity).sum();
    if let Some(first) = rigid_modes.first_mut()
        && counted < rigid_count
    {
        // Chains longer than two (rare): the extra zeros go with the first direction.
        first.multiplicity += rigid_count - counted;
    }
    if zero.longest_chain > 2 {
        notes.push(format!(
            "a zero eigenvalue has a Jordan chain of length {}: the free motion grows like t^{}",
            zero.longest_chain,
            zero.longest_chain - 1
        ));
    }
    modes.extend(rigid_modes);
    // Finite modes: pair conjugates.
    let mut used = vec![false; rest.len()];
    for a in 0..rest.len() {
        if used[a] {
            continue;
        }
        used[a] = true;
        let (ja, mu) = rest[a];
        let shape = normalised(column(&raw, ja));
        if complex_root(mu) {
            // Its partner: the unused eigenvalue closest to the conjugate.
            let target = mu.conj();
            let partner = (0..rest.len()).filter(|&b| !used[b]).min_by(|&x, &y| {
                (rest[x].1 - target)
                    .norm()
                    .total_cmp(&(rest[y].1 - target).norm())
            });
            let mut multiplicity = 1;
            let mut shape = shape;
            if let Some(b) = partner {
                used[b] = true;
                multiplicity = 2;
                if mu.im < 0.0 {
                    shape = normalised(column(&raw, rest[b].0));
                }
            }
            modes.push(oscillating_mode(mu, omega, settings, shape, multiplicity));
        } else {
            modes.push(real_mode(mu.re * omega, shape));
        }
    }
    // Massless directions: one mode per direction of ker M; the infinite eigenvalues are
    // shared out, two to a defective direction, the rest to the last.
    let directions = inf.directions.ncols();
    let mut left = infinite.len();
    for j in 0..directions {
        let wanted = if j + 1 == directions {
            left
        } else {
            1 + usize::from(inf.defective[j])
        };
        let multiplicity = wanted.min(left);
        left -= multiplicity;
        modes.push(Mode {
            class: Class::Infinite,
            eigenvalue: None,
            natural_frequency: None,
            damping_ratio: None,
            growth_rate: None,
            doubling_time: None,
            shape: (0..n)
                .map(|i| c64::new(inf.directions[(i, j)], 0.0))
                .collect(),
            multiplicity,
            jordan: false,
            forced_by: Vec::new(),
            loaded: false,
        });
    }
    finish(system, modes, method, omega, notes)
}

fn count_none(raw: &RawEigen) -> usize {
    raw.mu.iter().filter(|m| m.is_none()).count()
}

/// The first n entries of eigenvector j.
fn column(raw: &RawEigen, j: usize) -> Vec<c64> {
    (0..raw.shapes.nrows())
        .map(|i| raw.shapes[(i, j)])
        .collect()
}

/// Orders the modes (rigid-body, then by |λ|, infinite last) and lists the eigenvalues.
pub(crate) fn finish(
    system: &System,
    mut modes: Vec<Mode>,
    method: Method,
    reference_frequency: f64,
    notes: Vec<String>,
) -> Result<Analysis, ModalError> {
    let key = |m: &Mode| match m.class {
        Class::RigidBody => (0, 0.0),
        Class::Infinite => (2, 0.0),
        _ => (1, m.eigenvalue.map_or(0.0, |l| l.norm())),
    };
    modes.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(
            b.eigenvalue
                .map_or(0.0, |l| l.re)
                .total_cmp(&a.eigenvalue.map_or(0.0, |l| l.re)),
        )
    });
    let mut eigenvalues = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        for k in 0..m.multiplicity {
            let value = m
                .eigenvalue
                .map(|l| if k == 1 && l.im != 0.0 { l.conj() } else { l });
            eigenvalues.push(Eigenvalue {
                value,
                class: m.class,
                mode: i,
            });
        }
    }
    for m in &modes {
        for x in &m.shape {
            if !(x.re.is_finite() && x.im.is_finite()) {
                return Err(ModalError::NoConvergence("eigenvector computation"));
            }
        }
    }
    Ok(Analysis {
        coordinates: system.coordinates.clone(),
        modes,
        eigenvalues,
        method,
        reference_frequency,
        partial: false,
        notes,
    })
}
