//! Gravity on mass components and bodies: V += m·g·direction·p for each mass at a point p on
//! a line; V −= m·g·(d·p) for each mass, or body centre of mass, p in the plane, pulled along d.

use sulky_model::{ComponentKind, Expression};

use super::{Energies, planar};
use crate::derive::Lowering;

pub(crate) fn add(
    low: &mut Lowering,
    e: &mut Energies,
    g: &Expression,
    masses: &[String],
    direction: &Expression,
    plane: &[Expression; 2],
) {
    let g = low.expr(g);
    let dir = low.expr(direction);
    let down = [low.expr(&plane[0]), low.expr(&plane[1])];
    let model = low.model;
    for c in &model.components {
        if !masses.is_empty() && !masses.contains(&c.name) {
            continue;
        }
        match &c.kind {
            ComponentKind::Mass { at, value } => {
                let p = low.expr(at);
                let m = low.expr(value);
                e.potential.push(low.pool.mul([m, g, dir, p]));
            }
            ComponentKind::PlanarMass { at, value } => {
                let p = low.plane_point(at);
                let m = low.expr(value);
                e.potential.push(planar::gravity_term(low, m, g, down, p));
            }
            ComponentKind::Body { body } => {
                let m = low.expr(&model.bodies[*body].mass);
                if !low.pool.is_num(m, 0.0) {
                    let p = low.centre_of_mass(*body);
                    e.potential.push(planar::gravity_term(low, m, g, down, p));
                }
            }
            _ => {}
        }
    }
}
