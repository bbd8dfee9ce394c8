//! Components → energy terms and generalised forces, one kind per file.
//!
//! Each kind adds terms to [`Energies`]: kinetic energy T, potential V, the Rayleigh
//! dissipation function D, and generalised forces Q_i (virtual work of applied forces). Points
//! are expressions of coordinates and inputs; their velocities are total time derivatives.

mod damper;
mod force;
mod gravity;
mod inertia;
mod mass;
pub(crate) mod planar;
mod spring;
mod wheel;

use sulky_expr::Expr;
use sulky_model::{Component, ComponentKind};

use crate::derive::Lowering;

/// The energy terms of a model, summed later.
pub(crate) struct Energies {
    pub kinetic: Vec<Expr>,
    pub potential: Vec<Expr>,
    pub dissipation: Vec<Expr>,
    /// Generalised-force terms, per coordinate.
    pub forces: Vec<Vec<Expr>>,
}

impl Energies {
    /// No terms, for a model with `n` coordinates.
    pub(crate) fn new(n: usize) -> Self {
        Energies {
            kinetic: Vec::new(),
            potential: Vec::new(),
            dissipation: Vec::new(),
            forces: vec![Vec::new(); n],
        }
    }
}

/// The energies of every component plus those given in `lagrangian:`.
pub(crate) fn energies(low: &mut Lowering) -> Energies {
    let model = low.model;
    let mut e = Energies::new(model.coordinates.len());
    for c in &model.components {
        add_component(low, &mut e, c);
    }
    add_lagrangian(low, &mut e);
    e
}

/// Adds the energy terms and forces of one component.
pub(crate) fn add_component(low: &mut Lowering, e: &mut Energies, c: &Component) {
    match &c.kind {
        ComponentKind::Mass { at, value } => mass::add(low, e, at, value),
        ComponentKind::Inertia { coordinate, value } => inertia::add(low, e, coordinate, value),
        ComponentKind::Spring {
            between,
            stiffness,
            potential,
        } => {
            spring::add(low, e, between, stiffness.as_ref(), potential.as_ref());
        }
        ComponentKind::Damper {
            between,
            coefficient,
        } => damper::add(low, e, between, coefficient),
        ComponentKind::Wheel {
            coordinate,
            radius,
            inertia,
        } => wheel::add(low, e, coordinate, radius, inertia),
        ComponentKind::Force { at, value } => force::add(low, e, at, value),
        ComponentKind::Gravity {
            g,
            masses,
            direction,
            plane,
        } => gravity::add(low, e, g, masses, direction, plane),
        ComponentKind::PlanarMass { at, value } => planar::add_mass(low, e, at, value),
        ComponentKind::PlanarSpring {
            between,
            along,
            length,
            stiffness,
            potential,
        } => planar::add_spring(
            low,
            e,
            between,
            along.as_ref(),
            length.as_ref(),
            stiffness.as_ref(),
            potential.as_ref(),
        ),
        ComponentKind::PlanarDamper {
            between,
            along,
            coefficient,
        } => planar::add_damper(low, e, between, along.as_ref(), coefficient),
        ComponentKind::PlanarForce { at, value, frame } => {
            planar::add_force(low, e, at, value, *frame);
        }
        ComponentKind::Torque { body, value } => planar::add_torque(low, e, *body, value),
        ComponentKind::Body { body } => planar::add_body(low, e, *body),
    }
}

/// Adds the energies and forces written under `lagrangian:`, if any.
pub(crate) fn add_lagrangian(low: &mut Lowering, e: &mut Energies) {
    let model = low.model;
    if let Some(l) = &model.lagrangian {
        for (slot, expr) in [
            (&mut e.kinetic, &l.kinetic),
            (&mut e.potential, &l.potential),
            (&mut e.dissipation, &l.dissipation),
        ] {
            if let Some(x) = expr {
                slot.push(low.expr(x));
            }
        }
        for (name, q) in &l.forces {
            if let Some(i) = model.coordinate_index(name) {
                let f = low.expr(q);
                e.forces[i].push(f);
            }
        }
    }
}

/// The kind of a component as written in YAML (`spring`, `mass`, ...).
pub(crate) fn kind_name(kind: &ComponentKind) -> &'static str {
    match kind {
        ComponentKind::Mass { .. } | ComponentKind::PlanarMass { .. } => "mass",
        ComponentKind::Inertia { .. } => "inertia",
        ComponentKind::Spring { .. } | ComponentKind::PlanarSpring { .. } => "spring",
        ComponentKind::Damper { .. } | ComponentKind::PlanarDamper { .. } => "damper",
        ComponentKind::Wheel { .. } => "wheel",
        ComponentKind::Force { .. } | ComponentKind::PlanarForce { .. } => "force",
        ComponentKind::Torque { .. } => "torque",
        ComponentKind::Gravity { .. } => "gravity",
        ComponentKind::Body { .. } => "body",
    }
}

/// ½·c·x² for a coefficient and a (velocity or stretch) expression.
pub(crate) fn half_square(low: &mut Lowering, coefficient: Expr, x: Expr) -> Expr {
    let half = low.pool.num(0.5);
    let sq = low.pool.powf(x, 2.0);
    low.pool.mul([half, coefficient, sq])
}
