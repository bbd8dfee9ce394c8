//! Why a model is unstable or drifts, in sentences that name the spring, the coordinates and
//! the fix.
//!
//! For an unstable mode with shape φ, each part of the stiffness stores the energy
//! ½·Re(φᴴK_cφ) along it; the parts add up to the mode's potential energy, and a real
//! eigenvalue λ > 0 of a model with positive mass and damping needs that total to be negative.
//! The parts are the components (their shares of K from `sulky_mech::component_matrices`) or,
//! for hand-written `equations:` and `matrices:`, the couplings of K itself: each pair of
//! coordinates (i, j) is a "link" whose rows hold K_ij beside a balancing −K_ij on the
//! diagonal (a spring k between them gives K_ij = −k), and what is left on the diagonal is the
//! stiffness to the ground. A link or component with negative energy is the culprit.
//!
//! Beside the modes, the matrices themselves are checked: asymmetry (told apart from
//! equations that are merely divided by their masses), negative eigenvalues of K and M,
//! massless coordinates, and coordinates that nothing holds in place.

use faer::{Mat, c64};
use std::borrow::Cow;
use sulky_mech::{Chosen, ComponentMatrices};

mod parts;

use parts::{Part, energy, parts};

use crate::linalg::negative_eigenvalues;
use crate::modes::{Analysis, Class, Mode, list};
use crate::system::{Dense, Origin, System};
use crate::words::{and_list, describe, dominant, num, shares, signed};

/// How serious a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The model diverges: an unstable mode or an impossible matrix.
    Error,
    /// Probably not what was meant: free drift, asymmetric matrices.
    Warning,
    /// Worth knowing: massless coordinates, scaled equations, linearisation.
    Note,
}

impl Severity {
    /// `error`, `warning` or `note`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        }
    }
}

/// One finding: a sentence with the fix, and the components and coordinates it is about.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnosis {
    /// How serious.
    pub severity: Severity,
    /// What is wrong and what to do, in sentences.
    pub message: String,
    /// The components involved (by name).
    pub components: Vec<String>,
    /// The coordinates involved.
    pub coordinates: Vec<String>,
}

/// Every finding about a system and its modes, most serious first.
pub fn diagnose(system: &System, analysis: &Analysis) -> Vec<Diagnosis> {
    diagnose_given(system, analysis, None, &system.components)
}

/// [`diagnose`] with the dense matrices when the caller has them already, and the components'
/// shares that an unstable mode's energies are split into (when empty: the matrices' links).
pub(crate) fn diagnose_given(
    system: &System,
    analysis: &Analysis,
    dense: Option<&Dense>,
    components: &[ComponentMatrices],
) -> Vec<Diagnosis> {
    let mut out = Vec::new();
    if let Origin::Linearised {
        at,
        static_residual,
        accelerations,
        chosen,
    } = &system.origin
    {
        out.push(linearisation_note(
            at,
            static_residual,
            accelerations.as_deref(),
            chosen,
        ));
    }
    if analysis.partial {
        return out;
    }
    let d = dense.map_or_else(|| Cow::Owned(system.dense()), Cow::Borrowed);
    let d = &*d;
    let scaling = symmetrising_scale(d);
    // A repeated real eigenvalue is one finding: equal modes get one message naming them all.
    let unstable_modes: Vec<(usize, &Mode)> = analysis
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.class == Class::Unstable)
        .collect();
    let parts = if unstable_modes.is_empty() {
        Vec::new()
    } else {
        parts(system, components, d, scaling.as_deref())
    };
    let mut k = 0;
    let mut explained = 0;
    while k < unstable_modes.len() {
        if explained == UNSTABLE_EXPLAINED {
            out.push(more_unstable(&unstable_modes[k..]));
            break;
        }
        explained += 1;
        let (first, mode) = unstable_modes[k];
        let mut numbers = vec![first + 1];
        while let Some(&(next, other)) = unstable_modes.get(k + numbers.len()) {
            let same = mode.natural_frequency.is_none()
                && other.natural_frequency.is_none()
                && match (mode.eigenvalue, other.eigenvalue) {
                    (Some(a), Some(b)) => (a - b).norm() <= 1e-9 * a.norm().max(b.norm()),
                    _ => false,
                };
            if !same {
                break;
            }
            numbers.push(next + 1);
        }
        k += numbers.len();
        out.push(unstable(system, d, &parts, &numbers, mode));
    }
    let free = free_coordinates(d);
    for mode in analysis.of_class(Class::RigidBody) {
        out.push(rigid(system, mode, &free));
    }
    for &i in &free {
        let covered = analysis
            .of_class(Class::RigidBody)
            .any(|m| unit_at(&m.shape) == Some(i));
        if !covered {
            out.push(Diagnosis {
                severity: Severity::Warning,
                message: format!(
                    "`{}` has no restoring force: no stiffness acts on it (its row and column of K are zero). Fix: add a spring from `{0}` to the ground or to another coordinate, if it should stay in place.",
                    system.coordinates[i]
                ),
                components: Vec::new(),
                coordinates: vec![system.coordinates[i].clone()],
            });
        }
    }
    out.extend(structure(system, d, scaling.as_deref()));
    let n = system.len();
    let zero_rows = (0..n).any(|i| (0..n).all(|j| d.m[(i, j)] == 0.0));
    if !zero_rows {
        for mode in analysis.of_class(Class::Infinite) {
            out.push(Diagnosis {
                severity: Severity::Note,
                message: format!(
                    "M is singular along {}: that combination of coordinates has no inertia, so its equation is a constraint and gives infinite eigenvalues (class `infinite`). Fix: check the mass and inertia terms of these coordinates, unless the combination is meant to be massless.",
                    describe(&system.coordinates, &mode.shape)
                ),
                components: Vec::new(),
                coordinates: dominant(&system.coordinates, &mode.shape),
            });
        }
    }
    out.sort_by_key(|x| x.severity);
    out
}

/// How many unstable findings are explained one by one; the rest are counted in one. A long
/// chain with one sign wrong has thousands of growing modes, each explanation a paragraph.
const UNSTABLE_EXPLAINED: usize = 5;

/// The growing modes past the ones explained, counted with the fastest.
fn more_unstable(rest: &[(usize, &Mode)]) -> Diagnosis {
    let (fastest, rate) = rest
        .iter()
        .map(|&(i, m)| (i + 1, m.growth_rate.unwrap_or(0.0)))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    Diagnosis {
        severity: Severity::Error,
        message: format!(
            "{} more mode{} grow{} too, the fastest mode {fastest} with rate {} s⁻¹; they are not explained one by one. Fix: correct what is named above and check again.",
            rest.len(),
            if rest.len() == 1 { "" } else { "s" },
            if rest.len() == 1 { "s" } else { "" },
            num(rate)
        ),
        components: Vec::new(),
        coordinates: Vec::new(),
    }
}

fn linearisation_note(
    at: &[(String, f64, f64)],
    residual: &[f64],
    accelerations: Option<&[f64]>,
    chosen: &Chosen,
) -> Diagnosis {
    let point: Vec<String> = at
        .iter()
        .map(|(c, q, v)| format!("{c} = {}, {c}' = {}", num(*q), num(*v)))
        .collect();
    let worst = residual
        .iter()
        .enumerate()
        .fold((0usize, 0.0f64), |a, (i, r)| {
            if r.abs() > a.1 { (i, r.abs()) } else { a }
        });
    let mut message = match chosen {
        Chosen::Equilibrium => format!(
            "The model is nonlinear: these are the modes of its linearisation about its static equilibrium, {} (inputs and t at 0).",
            point.join(", ")
        ),
        Chosen::Given => format!(
            "The model is nonlinear: these are the modes of its linearisation about {} (inputs and t at 0).",
            point.join(", ")
        ),
        Chosen::NoEquilibrium(why) => format!(
            "The model is nonlinear: these are the modes of its linearisation about its initial state, {} (inputs and t at 0), because no static equilibrium was found: {why}.",
            point.join(", ")
        ),
    };
    if worst.1 > 1e-9 {
        message += &format!(
            " That point is not an equilibrium (the equation of `{}` is off by {} at rest there), ",
            at[worst.0].0,
            num(worst.1)
        );
        message += &match accelerations {
            Some(a) => format!(
                "so M, C and K are taken at the accelerations the equations give there ({}): the modes describe small deviations from a motion that is itself accelerating, and hold only briefly. Fix: linearise about an equilibrium (the operating point `equilibrium`, or one chosen with `at`).",
                at.iter()
                    .zip(a)
                    .map(|((c, _, _), a)| format!("{c}'' = {}", num(*a)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            None => "and its accelerations could not be solved for (M is singular, or the model too large), so M, C and K are taken at rest: they are not the Jacobian of the motion there. Fix: linearise about an equilibrium (the operating point `equilibrium`, or one chosen with `at`).".to_string(),
        };
    }
    Diagnosis {
        severity: Severity::Note,
        message,
        components: Vec::new(),
        coordinates: Vec::new(),
    }
}

fn unstable(
    system: &System,
    d: &Dense,
    parts: &[Part],
    numbers: &[usize],
    mode: &Mode,
) -> Diagnosis {
    let label = match numbers {
        [n] => format!("Mode {n} is unstable"),
        _ => format!(
            "Modes {} are unstable (one eigenvalue of multiplicity {})",
            and_list(&numbers.iter().map(|n| n.to_string()).collect::<Vec<_>>()),
            numbers.len()
        ),
    };
    let names = &system.coordinates;
    let phi = &mode.shape;
    let rate = mode.growth_rate.unwrap_or(0.0);
    let oscillating = mode.natural_frequency.is_some();
    let potential: Vec<f64> = parts.iter().map(|p| energy(&p.k, phi)).collect();
    let dissipation: Vec<f64> = parts.iter().map(|p| energy(&p.c, phi)).collect();
    let kinetic: Vec<f64> = parts.iter().map(|p| energy(&p.m, phi)).collect();
    let culprits = |e: &[f64]| -> Vec<usize> {
        let total: f64 = e.iter().map(|x| x.abs()).sum();
        let mut c: Vec<usize> = (0..e.len())
            .filter(|&i| e[i] < 0.0 && e[i].abs() > 0.01 * total)
            .collect();
        c.sort_by(|&a, &b| e[a].total_cmp(&e[b]));
        c
    };
    let (mut bad, mut kind) = (culprits(&potential), "potential");
    if bad.is_empty() {
        (bad, kind) = (culprits(&dissipation), "dissipation");
    }
    if bad.is_empty() {
        (bad, kind) = (culprits(&kinetic), "kinetic");
    }
    // What grows: the stretch of the worst culprit when it couples two coordinates.
    let motion = match bad.first().map(|&b| parts[b].coordinates.as_slice()) {
        Some(&[i, j]) if (phi[i].conj() * phi[j]).re < 0.0 => {
            format!("the relative motion {} − {}", names[i], names[j])
        }
        // Otherwise the coordinates by their share of the mode, not the culprit's.
        _ => format!("the motion of {}", shares(names, phi)),
    };
    let mut message = if oscillating {
        format!(
            "{label}: {motion} oscillates at {} Hz (Im λ/2π; the natural frequency ωn/2π = |λ|/2π is {} Hz) with an amplitude that grows like e^({}·t) (rate {} s⁻¹, doubling time {} s, damping ratio {}).",
            num(mode.eigenvalue.map_or(0.0, |l| l.im.abs()) / std::f64::consts::TAU),
            num(mode.freq_hz().unwrap_or(0.0)),
            num(rate),
            num(rate),
            num(std::f64::consts::LN_2 / rate),
            num(mode.damping_ratio.unwrap_or(0.0))
        )
    } else {
        format!(
            "{label}: {motion} grows like e^({}·t), with rate {} s⁻¹ (doubling time {} s).",
            num(rate),
            num(rate),
            num(std::f64::consts::LN_2 / rate)
        )
    };
    message += &format!(" Its shape: {}.", describe(names, phi));
    let mut components = Vec::new();
    let mut coordinates: Vec<String> = dominant(names, phi);
    if bad.is_empty() {
        message += if d.asymmetry(&d.k, 1e-9).is_some() && symmetrising_scale(d).is_none() {
            " No single part stores negative energy along it; K is not symmetric, and circulatory forces (the skew part of K) feed energy into the motion. Fix: check the coupling terms between the coordinates of this mode; forces derived from energies give a symmetric K."
        } else {
            " No single part stores negative energy along it: the instability comes from the coupling of several terms (gyroscopic or asymmetric damping). Fix: check the damping and coupling terms between the coordinates of this mode."
        };
    } else {
        let energies = match kind {
            "potential" => &potential,
            "dissipation" => &dissipation,
            _ => &kinetic,
        };
        let total: f64 = energies.iter().sum();
        let mut first = true;
        for &b in bad.iter().take(3) {
            let p = &parts[b];
            message += " ";
            message += &culprit(system, d, p, kind, energies[b], total, first);
            first = false;
            if p.kind != "link" && p.kind != "ground" {
                components.push(p.name.clone());
            }
            for &i in &p.coordinates {
                if !coordinates.contains(&names[i]) {
                    coordinates.push(names[i].clone());
                }
            }
        }
    }
    Diagnosis {
        severity: Severity::Error,
        message,
        components,
        coordinates,
    }
}

/// The sentence that blames one part.
fn culprit(
    system: &System,
    d: &Dense,
    p: &Part,
    kind: &str,
    e: f64,
    total: f64,
    first: bool,
) -> String {
    let names = &system.coordinates;
    let lead = if first {
        "It diverges because "
    } else {
        "Also, "
    };
    let store = match kind {
        "potential" => "potential energy",
        "dissipation" => "dissipated power",
        _ => "kinetic energy",
    };
    let share = format!(
        "Along this mode it stores {} of the {store} (total {}, with the shape scaled to 1 at its largest entry).",
        num(e),
        num(total)
    );
    match (p.kind, p.coordinates.as_slice()) {
        ("link", &[i, j]) => {
            let (a, b) = (&names[i], &names[j]);
            let (m, what, law) = if kind == "potential" {
                (&d.k, "stiffness", "a spring V = ½k(")
            } else {
                (&d.c, "damping", "a damper D = ½c(")
            };
            let label = if kind == "potential" { "K" } else { "C" };
            // A row whose entry beside the diagonal is positive has the link with the wrong
            // sign (the law gives −k there); a row with it negative is right and is left alone.
            let wrong: Vec<(&String, &String, usize, usize)> = [(a, b, i, j), (b, a, j, i)]
                .into_iter()
                .filter(|&(_, _, r, c)| m[(r, c)] > 0.0)
                .collect();
            let mut s = format!("{lead}the {what} between `{a}` and `{b}` ");
            let entries = |r: usize, c: usize, x: &str, y: &str| {
                format!(
                    "{label}[{x}][{x}] = {}, {label}[{x}][{y}] = {}",
                    num(m[(r, r)]),
                    signed(m[(r, c)])
                )
            };
            let k = label.to_lowercase();
            match wrong.as_slice() {
                [(x, y, r, c)] => {
                    s += &format!(
                        "enters the equation of `{x}` with the wrong sign: {}, where {law}{b} − {a})² gives +{k} on the diagonal and −{k} beside it. The equation of `{y}` has it right ({}). {share} Fix: change the sign of the {what} terms in the equation of `{x}` only.",
                        entries(*r, *c, x, y),
                        entries(*c, *r, y, x),
                    );
                }
                [_, _] => {
                    s += &format!(
                        "enters with the wrong sign in both equations: {}, {}, where {law}{b} − {a})² gives +{k} on the diagonal and −{k} beside it. {share} Fix: change the sign of the {what} terms between `{a}` and `{b}` in the equations of `{a}` and `{b}`.",
                        entries(i, j, a, b),
                        entries(j, i, b, a),
                    );
                }
                _ => {
                    s += &format!(
                        "pushes them apart. {share} Fix: check the {what} terms between `{a}` and `{b}`."
                    );
                }
            }
            s
        }
        ("ground", &[i]) => {
            let a = &names[i];
            let (what, label) = if kind == "potential" {
                ("stiffness", "K")
            } else {
                ("damping", "C")
            };
            format!(
                "{lead}the {what} that holds `{a}` to the ground is negative (row `{a}` of {label} adds up to {}): it pushes `{a}` away from equilibrium. {share} Fix: check the sign of the {what} term in the equation of `{a}`.",
                num(p.k.iter().chain(&p.c).map(|x| x.2).sum::<f64>())
            )
        }
        _ => {
            let on: Vec<&str> = p.coordinates.iter().map(|&i| names[i].as_str()).collect();
            let fix = match (p.kind, kind) {
                ("spring", _) => "make its stiffness positive (a spring's k must be > 0)",
                ("damper", _) => "make its coefficient positive (a damper's c must be ≥ 0)",
                ("mass" | "inertia" | "wheel", _) => "make the mass or inertia positive",
                ("gravity" | "lagrangian", "potential") => {
                    "the operating point is a maximum of the potential (an inverted pendulum?): linearise about a stable equilibrium, one chosen with `at`, or add stiffness"
                }
                ("force", _) => {
                    "its force grows with the displacement it causes (a follower or destabilising force); check its expression"
                }
                _ => "check its expression",
            };
            let who = if p.kind == "lagrangian" {
                "the `lagrangian:` section".to_string()
            } else {
                format!("{} `{}`", p.kind, p.name)
            };
            format!(
                "{lead}{who} acting on {} works against equilibrium. {share} Fix: {fix}.",
                list(&on)
            )
        }
    }
}

/// One sentence per rigid-body mode.
fn rigid(system: &System, mode: &Mode, free: &[usize]) -> Diagnosis {
    let names = &system.coordinates;
    let unit = unit_at(&mode.shape).filter(|i| free.contains(i));
    let coordinates = dominant(names, &mode.shape);
    let mut message = match unit {
        Some(i) => {
            format!(
                "`{}` has no restoring force: no stiffness acts on it (its row and column of K are zero), so it is a rigid-body mode (eigenvalue 0).",
                names[i]
            )
        }
        None if coordinates.len() == 1 => format!(
            "`{}` moves freely (a rigid-body mode, eigenvalue 0): no stiffness resists its motion.",
            coordinates[0]
        ),
        None => format!(
            "{} move together freely (a rigid-body mode, eigenvalue 0, shape {}): no stiffness resists this motion.",
            list(&coordinates.iter().map(String::as_str).collect::<Vec<_>>()),
            describe(names, &mode.shape)
        ),
    };
    if mode.jordan {
        message += " Nothing damps it either, so the zero eigenvalue is defective (a Jordan block): an initial velocity makes it drift like t.";
    } else {
        message += " It is damped, so after a disturbance it settles at a new position; a steady force makes it creep at constant speed.";
    }
    if !mode.forced_by.is_empty() {
        let inputs: Vec<&str> = mode.forced_by.iter().map(String::as_str).collect();
        message += &format!(
            " The input{} {} push{} along it, so {}.",
            if inputs.len() == 1 { "" } else { "s" },
            list(&inputs),
            if inputs.len() == 1 { "es" } else { "" },
            if mode.jordan {
                "a steady part of that force makes it drift like t² (secular drift)"
            } else {
                "a steady part of that force makes it drift like t"
            }
        );
    }
    if mode.loaded {
        message += " The constant load (gravity or a fixed force) pushes along it, so the model accelerates away steadily.";
    }
    let target = match unit {
        Some(i) => format!("`{}`", names[i]),
        None => "one of these coordinates".to_string(),
    };
    message += &format!(
        " Fix: if it should stay in place, add a spring from {target} to the ground; a vehicle rolling along a track is meant to have this mode."
    );
    let drifts = mode.jordan || !mode.forced_by.is_empty() || mode.loaded;
    Diagnosis {
        severity: if drifts {
            Severity::Warning
        } else {
            Severity::Note
        },
        message,
        components: Vec::new(),
        coordinates,
    }
}

/// Coordinates whose row and column of K are zero.
fn free_coordinates(d: &Dense) -> Vec<usize> {
    let n = d.k.nrows();
    (0..n)
        .filter(|&i| (0..n).all(|j| d.k[(i, j)] == 0.0 && d.k[(j, i)] == 0.0))
        .collect()
}

/// The index of the only nonzero entry of a shape, if it has one.
fn unit_at(shape: &[c64]) -> Option<usize> {
    let nonzero: Vec<usize> = (0..shape.len())
        .filter(|&i| shape[i].norm() > 1e-9)
        .collect();
    (nonzero.len() == 1).then(|| nonzero[0])
}

/// A positive row scaling s with diag(s)·A symmetric for A = M, C and K, when the matrices
/// are not symmetric but become so (hand-written equations divided by their masses). `None`
/// when they are symmetric already or cannot be made so.
fn symmetrising_scale(d: &Dense) -> Option<Vec<f64>> {
    let n = d.k.nrows();
    let mats = [&d.m, &d.c, &d.k];
    if mats.iter().all(|a| d.asymmetry(a, 1e-12).is_none()) {
        return None;
    }
    let mut s = vec![0.0f64; n];
    for root in 0..n {
        if s[root] != 0.0 {
            continue;
        }
        s[root] = 1.0;
        let mut stack = vec![root];
        let mut group = vec![root];
        while let Some(i) = stack.pop() {
            for j in 0..n {
                if j == i {
                    continue;
                }
                for a in mats {
                    let (aij, aji) = (a[(i, j)], a[(j, i)]);
                    if aij == 0.0 && aji == 0.0 {
                        continue;
                    }
                    // s_i a_ij = s_j a_ji.
                    if aij == 0.0 || aji == 0.0 || aij / aji <= 0.0 {
                        return None;
                    }
                    let want = s[i] * aij / aji;
                    if s[j] == 0.0 {
                        s[j] = want;
                        stack.push(j);
                        group.push(j);
                    } else if (s[j] - want).abs() > 1e-9 * want.abs() {
                        return None;
                    }
                }
            }
        }
        let smallest = group.iter().fold(f64::INFINITY, |a, &i| a.min(s[i]));
        for &i in &group {
            s[i] /= smallest;
        }
    }
    Some(s)
}

/// Asymmetry, negative eigenvalues and massless coordinates.
fn structure(system: &System, d: &Dense, scale: Option<&[f64]>) -> Vec<Diagnosis> {
    let names = &system.coordinates;
    let n = names.len();
    let mut out = Vec::new();
    let scaled = |a: &Mat<f64>| -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| scale.map_or(1.0, |s| s[i]) * a[(i, j)])
    };
    if let Some(s) = scale {
        let factors: Vec<String> = (0..n)
            .filter(|&i| (s[i] - 1.0).abs() > 1e-12)
            .map(|i| format!("`{}` by {}", names[i], num(s[i])))
            .collect();
        out.push(Diagnosis {
            severity: Severity::Note,
            message: format!(
                "M, C and K are not symmetric, but they become symmetric when the equations are multiplied row by row (the equation of {}): the equations are divided by their masses, as hand-written equations often are. That changes no eigenvalue; sulky judges the energies with the rows scaled back.",
                factors.join(", the equation of ")
            ),
            components: Vec::new(),
            coordinates: (0..n)
                .filter(|&i| (s[i] - 1.0).abs() > 1e-12)
                .map(|i| names[i].clone())
                .collect(),
        });
    } else {
        for (label, a, what) in [
            (
                "K",
                &d.k,
                "Energies always give a symmetric K; an asymmetric one means circulatory forces (a follower force, friction coupling) or a slip in hand-written equations, and circulatory forces can make a mode flutter. Fix: check the coupling terms",
            ),
            (
                "C",
                &d.c,
                "Its skew-symmetric part is gyroscopic coupling (it neither adds nor removes energy); a Rayleigh dissipation function gives a symmetric C. Fix: if the model has no spinning parts, check the rate terms",
            ),
            (
                "M",
                &d.m,
                "A kinetic energy always gives a symmetric M. Fix: check the acceleration terms",
            ),
        ] {
            if let Some((i, j, _)) = d.asymmetry(a, 1e-9) {
                // Entries of opposite signs: the one that is positive beside the diagonal is
                // not what a spring, damper or mass between the two gives (they give −k).
                let suspect = match (a[(i, j)] > 0.0, a[(j, i)] > 0.0) {
                    (true, false) if a[(j, i)] < 0.0 => Some((i, j)),
                    (false, true) if a[(i, j)] < 0.0 => Some((j, i)),
                    _ => None,
                };
                let row = suspect.map_or(String::new(), |(r, c)| {
                    format!(
                        " The equation of `{}` is the likely culprit: an element between `{}` and `{}` gives a negative {label}[{}][{}].",
                        names[r], names[r], names[c], names[r], names[c]
                    )
                });
                out.push(Diagnosis {
                    severity: Severity::Warning,
                    message: format!(
                        "{label} is not symmetric: {label}[{}][{}] = {} but {label}[{}][{}] = {}. {what} between `{}` and `{}`.{row}",
                        names[i],
                        names[j],
                        num(a[(i, j)]),
                        names[j],
                        names[i],
                        num(a[(j, i)]),
                        names[i],
                        names[j]
                    ),
                    components: Vec::new(),
                    coordinates: vec![names[i].clone(), names[j].clone()],
                });
            }
        }
    }
    // Negative eigenvalues of the symmetric parts (after the row scaling).
    for (label, a) in [("K", &d.k), ("M", &d.m), ("C", &d.c)] {
        if scale.is_none() && d.asymmetry(a, 1e-9).is_some() {
            // The symmetric part of an asymmetric matrix says little; the asymmetry is reported.
            continue;
        }
        // The matrix itself when it is exactly symmetric (the usual case; no n × n copies).
        let sym = if scale.is_none() && d.asymmetry(a, 0.0).is_none() {
            Cow::Borrowed(a)
        } else {
            let a = scaled(a);
            Cow::Owned(Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)])))
        };
        let Some((count, shape)) = negative_eigenvalues(&sym) else {
            continue;
        };
        let shape = crate::shape::normalised(shape);
        let (severity, meaning) = match label {
            "K" => (
                Severity::Warning,
                "a stiffness pushes the system away from equilibrium along that shape (springs alone give a K with no negative eigenvalue)",
            ),
            "M" => (
                Severity::Error,
                "a mass or inertia has a negative value, which no physical system has. Fix: check the signs of the masses and of the acceleration terms",
            ),
            _ => (
                Severity::Warning,
                "a damper feeds energy in along that shape (dampers alone give a C with no negative eigenvalue)",
            ),
        };
        out.push(Diagnosis {
            severity,
            message: format!(
                "{label}{} has {} negative eigenvalue{} (the most negative along {}): {meaning}.",
                if scale.is_some() {
                    " (with the rows scaled to make it symmetric)"
                } else {
                    ""
                },
                count,
                if count == 1 { "" } else { "s" },
                describe(names, &shape)
            ),
            components: Vec::new(),
            coordinates: dominant(names, &shape),
        });
    }
    // Massless coordinates.
    let massless: Vec<&str> = (0..n)
        .filter(|&i| (0..n).all(|j| d.m[(i, j)] == 0.0))
        .map(|i| names[i].as_str())
        .collect();
    if !massless.is_empty() {
        out.push(Diagnosis {
            severity: Severity::Note,
            message: format!(
                "{} {} no mass or inertia (zero rows of M), so M is singular: {} equations are constraints rather than equations of motion, and the generalised eigenproblem gives {} infinite eigenvalues (class `infinite`). Nothing to fix if {} massless attachment points; otherwise give {} a mass.",
                list(&massless),
                if massless.len() == 1 { "has" } else { "have" },
                if massless.len() == 1 { "its" } else { "their" },
                if massless.len() == 1 { "it" } else { "them" },
                if massless.len() == 1 { "it is a" } else { "they are" },
                if massless.len() == 1 { "it" } else { "them" },
            ),
            components: Vec::new(),
            coordinates: massless.iter().map(|s| s.to_string()).collect(),
        });
    }
    out
}
