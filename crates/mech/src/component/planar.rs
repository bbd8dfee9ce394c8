//! The plane: the bodies' frames composed down the tree, points placed in them, and the
//! energies and forces of bodies and of components between points in the plane.
//!
//! A frame is placed by its origin o and angle φ in the ground's frame; a point written as
//! (x, y) in it stands at o + R(φ)·(x, y), R(φ) = [[cos φ, −sin φ], [sin φ, cos φ]]. A body's
//! frame is its parent's moved by the joint: a hinge turns it about the pivot by the joint's
//! angle, a slider moves its origin along the axis, a free joint does both. Everything stays
//! symbolic, so the energies below are exact functions of the coordinates and the rest of the
//! pipeline (Euler–Lagrange, linearisation, modes, blame) sees ordinary expressions.

use sulky_expr::{Expr, Func};
use sulky_model::{Body, Expression, Frame, Joint, PlanarPoint};

use super::{Energies, half_square};
use crate::derive::Lowering;

/// Where a frame is: its origin and its angle in the ground's frame (`None`: not turned).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Placement {
    pub origin: [Expr; 2],
    pub angle: Option<Expr>,
}

impl Lowering<'_> {
    /// The placement of a frame (computed for every body the first time one is asked for).
    pub(crate) fn placement(&mut self, frame: Frame) -> Placement {
        let Frame::Body(b) = frame else {
            let zero = self.pool.num(0.0);
            return Placement {
                origin: [zero, zero],
                angle: None,
            };
        };
        if self.frames.is_empty() {
            let model = self.model;
            let mut frames = Vec::with_capacity(model.bodies.len());
            for body in &model.bodies {
                let parent = match body.parent {
                    Frame::Body(p) => frames[p],
                    Frame::Ground => self.placement(Frame::Ground),
                };
                frames.push(self.joint(body, parent));
            }
            self.frames = frames;
        }
        self.frames[b]
    }

    /// A body's placement from its parent's and its joint.
    fn joint(&mut self, body: &Body, parent: Placement) -> Placement {
        let (offset, turn) = match &body.joint {
            Joint::Hinge { at, angle } => (self.pair(at), Some(self.expr(angle))),
            Joint::Fixed { at, angle } => (self.pair(at), Some(self.expr(angle))),
            Joint::Slider { at, axis, distance } => {
                let [px, py] = self.pair(at);
                let [ax, ay] = self.pair(axis);
                let s = self.expr(distance);
                let squares = [self.pool.powf(ax, 2.0), self.pool.powf(ay, 2.0)];
                let sum = self.pool.add(squares);
                let norm = self.pool.call(Func::Sqrt, &[sum]);
                let along = [ax, ay].map(|a| {
                    let scaled = self.pool.mul([s, a]);
                    self.pool.div(scaled, norm)
                });
                let offset = [self.pool.add([px, along[0]]), self.pool.add([py, along[1]])];
                (offset, None)
            }
            Joint::Free { at, x, y, angle } => {
                let [px, py] = self.pair(at);
                let (x, y) = (self.expr(x), self.expr(y));
                let offset = [self.pool.add([px, x]), self.pool.add([py, y])];
                (offset, Some(self.expr(angle)))
            }
        };
        let moved = self.rotate(parent.angle, offset);
        let origin = [
            self.pool.add([parent.origin[0], moved[0]]),
            self.pool.add([parent.origin[1], moved[1]]),
        ];
        let turn = turn.filter(|&a| !self.pool.is_num(a, 0.0));
        let angle = match (parent.angle, turn) {
            (Some(p), Some(t)) => Some(self.pool.add([p, t])),
            (p, t) => p.or(t),
        };
        Placement { origin, angle }
    }

    /// `(x, y)` turned by `angle`.
    fn rotate(&mut self, angle: Option<Expr>, [x, y]: [Expr; 2]) -> [Expr; 2] {
        let Some(angle) = angle else {
            return [x, y];
        };
        let c = self.pool.call(Func::Cos, &[angle]);
        let s = self.pool.call(Func::Sin, &[angle]);
        let (xc, ys) = (self.pool.mul([x, c]), self.pool.mul([y, s]));
        let (xs, yc) = (self.pool.mul([x, s]), self.pool.mul([y, c]));
        [self.pool.sub(xc, ys), self.pool.add([xs, yc])]
    }

    /// Two expressions lowered.
    fn pair(&mut self, [x, y]: &[Expression; 2]) -> [Expr; 2] {
        [self.expr(x), self.expr(y)]
    }

    /// A point's position in the ground's frame.
    pub(crate) fn plane_point(&mut self, p: &PlanarPoint) -> [Expr; 2] {
        let local = [self.expr(&p.x), self.expr(&p.y)];
        self.in_ground(p.frame, local)
    }

    /// Local coordinates of `frame` placed in the ground's frame.
    fn in_ground(&mut self, frame: Frame, local: [Expr; 2]) -> [Expr; 2] {
        let place = self.placement(frame);
        let turned = self.rotate(place.angle, local);
        [
            self.pool.add([place.origin[0], turned[0]]),
            self.pool.add([place.origin[1], turned[1]]),
        ]
    }

    /// The position of a body's centre of mass in the ground's frame.
    pub(crate) fn centre_of_mass(&mut self, b: usize) -> [Expr; 2] {
        let model = self.model;
        let body = &model.bodies[b];
        let local = self.pair(&body.com);
        self.in_ground(Frame::Body(b), local)
    }

    /// ½·m·|p'|².
    fn kinetic_of_point(&mut self, m: Expr, p: [Expr; 2]) -> Expr {
        let v = p.map(|c| self.dt(c));
        let squares = v.map(|c| self.pool.powf(c, 2.0));
        let speed2 = self.pool.add(squares);
        let half = self.pool.num(0.5);
        self.pool.mul([half, m, speed2])
    }

    /// The vector from `b` to `a` and its squared length.
    fn separation(&mut self, between: &[PlanarPoint; 2]) -> ([Expr; 2], Expr) {
        let a = self.plane_point(&between[0]);
        let b = self.plane_point(&between[1]);
        let d = [self.pool.sub(a[0], b[0]), self.pool.sub(a[1], b[1])];
        let squares = d.map(|c| self.pool.powf(c, 2.0));
        (d, self.pool.add(squares))
    }

    /// The distance between two points, |a − b|.
    pub(crate) fn distance(&mut self, between: &[PlanarPoint; 2]) -> Expr {
        let (_, squared) = self.separation(between);
        self.pool.call(Func::Sqrt, &[squared])
    }

    /// How far apart the ends are: |a − b|, or n̂·(a − b) along a fixed direction n.
    pub(crate) fn extent(
        &mut self,
        between: &[PlanarPoint; 2],
        along: Option<&[Expression; 2]>,
    ) -> Expr {
        let Some(n) = along else {
            return self.distance(between);
        };
        let (d, _) = self.separation(between);
        let n = self.pair(n);
        let dot = [self.pool.mul([n[0], d[0]]), self.pool.mul([n[1], d[1]])];
        let dot = self.pool.add(dot);
        let squares = n.map(|c| self.pool.powf(c, 2.0));
        let sum = self.pool.add(squares);
        let norm = self.pool.call(Func::Sqrt, &[sum]);
        self.pool.div(dot, norm)
    }

    /// A spring's stretch, |a − b| − L0 (or along its direction).
    pub(crate) fn planar_stretch(
        &mut self,
        between: &[PlanarPoint; 2],
        along: Option<&[Expression; 2]>,
        length: Option<&Expression>,
    ) -> Expr {
        let d = self.extent(between, along);
        match length {
            Some(l) => {
                let l = self.expr(l);
                self.pool.sub(d, l)
            }
            None => d,
        }
    }
}

/// A point mass in the plane: T += ½·m·|p'|².
pub(crate) fn add_mass(low: &mut Lowering, e: &mut Energies, at: &PlanarPoint, value: &Expression) {
    let p = low.plane_point(at);
    let m = low.expr(value);
    e.kinetic.push(low.kinetic_of_point(m, p));
}

/// A body: T += ½·m·|c'|² + ½·I·φ'².
pub(crate) fn add_body(low: &mut Lowering, e: &mut Energies, b: usize) {
    let model = low.model;
    let body = &model.bodies[b];
    let (mass, inertia) = (low.expr(&body.mass), low.expr(&body.inertia));
    if !low.pool.is_num(mass, 0.0) {
        let c = low.centre_of_mass(b);
        e.kinetic.push(low.kinetic_of_point(mass, c));
    }
    if !low.pool.is_num(inertia, 0.0)
        && let Some(angle) = low.placement(Frame::Body(b)).angle
    {
        let rate = low.dt(angle);
        e.kinetic.push(half_square(low, inertia, rate));
    }
}

/// A spring in the plane: V += ½·k·(|a − b| − L0)², ½·k·|a − b|² without a free length, or
/// the potential in the stretch.
pub(crate) fn add_spring(
    low: &mut Lowering,
    e: &mut Energies,
    between: &[PlanarPoint; 2],
    along: Option<&[Expression; 2]>,
    length: Option<&Expression>,
    stiffness: Option<&Expression>,
    potential: Option<&Expression>,
) {
    match (stiffness, potential) {
        (_, Some(p)) => {
            let stretch = low.planar_stretch(between, along, length);
            let v = low.expr(p);
            let name = low.pool.sym("stretch", 0);
            let map: std::collections::HashMap<_, _> = [(name, stretch)].into_iter().collect();
            e.potential.push(low.pool.substitute(v, &map));
        }
        (Some(k), None) => {
            let k = low.expr(k);
            match (length, along) {
                // No square root: smooth where the ends meet.
                (None, None) => {
                    let (_, squared) = low.separation(between);
                    let half = low.pool.num(0.5);
                    e.potential.push(low.pool.mul([half, k, squared]));
                }
                _ => {
                    let stretch = low.planar_stretch(between, along, length);
                    e.potential.push(half_square(low, k, stretch));
                }
            }
        }
        (None, None) => {}
    }
}

/// A damper in the plane, along the line between its ends: D += ½·c·(d|a − b|/dt)² (or
/// along its fixed direction).
pub(crate) fn add_damper(
    low: &mut Lowering,
    e: &mut Energies,
    between: &[PlanarPoint; 2],
    along: Option<&[Expression; 2]>,
    coefficient: &Expression,
) {
    let d = low.extent(between, along);
    let rate = low.dt(d);
    let c = low.expr(coefficient);
    e.dissipation.push(half_square(low, c, rate));
}

/// A force at a point in the plane: Q_i += F·∂p/∂q_i, F turned with `frame`.
pub(crate) fn add_force(
    low: &mut Lowering,
    e: &mut Energies,
    at: &PlanarPoint,
    value: &[Expression; 2],
    frame: Frame,
) {
    let p = low.plane_point(at);
    let local = low.pair(value);
    let angle = low.placement(frame).angle;
    let f = low.rotate(angle, local);
    generalised(low, e, &[(f[0], p[0]), (f[1], p[1])]);
}

/// A torque on a body: Q_i += τ·∂φ/∂q_i.
pub(crate) fn add_torque(low: &mut Lowering, e: &mut Energies, body: usize, value: &Expression) {
    let Some(angle) = low.placement(Frame::Body(body)).angle else {
        return; // a body that never turns: the torque does no work
    };
    let tau = low.expr(value);
    generalised(low, e, &[(tau, angle)]);
}

/// Q_i += Σ f·∂p/∂q_i over (f, p) pairs, for the coordinates p depends on.
fn generalised(low: &mut Lowering, e: &mut Energies, pairs: &[(Expr, Expr)]) {
    for (i, c) in low.model.coordinates.iter().enumerate() {
        let q = low.pool.sym_leaf(&c.name, 0);
        for &(f, p) in pairs {
            let dp = low.pool.diff(p, q);
            if !low.pool.is_num(dp, 0.0) {
                e.forces[i].push(low.pool.mul([f, dp]));
            }
        }
    }
}

/// Gravity on a mass m at p in the plane, pulling along `down`: V −= m·g·(down·p).
pub(crate) fn gravity_term(
    low: &mut Lowering,
    m: Expr,
    g: Expr,
    down: [Expr; 2],
    p: [Expr; 2],
) -> Expr {
    let dot = [low.pool.mul([down[0], p[0]]), low.pool.mul([down[1], p[1]])];
    let along = low.pool.add(dot);
    let minus = low.pool.num(-1.0);
    low.pool.mul([minus, m, g, along])
}

/// Warnings about springs and dampers in the plane whose ends meet at the initial state (t = 0,
/// the coordinates at their initial values): a damper, a spring with a free length or a
/// potential acts along the line between its ends, which has no direction there, and its
/// equations divide by its length. Nothing is said about a spring without a free length
/// (½·k·|P − Q|² is smooth) or one acting `along` a fixed direction.
pub fn planar_diagnostics(model: &sulky_model::Model) -> Vec<sulky_expr::Diagnostic> {
    use sulky_expr::Leaf;
    use sulky_model::ComponentKind;
    let mut low = Lowering::new(model);
    let mut out = Vec::new();
    let inputs: Vec<(String, Expr)> = model
        .inputs
        .iter()
        .map(|i| (i.name.clone(), low.input(i)))
        .collect();
    for c in &model.components {
        let between = match &c.kind {
            ComponentKind::PlanarSpring {
                between,
                along: None,
                length,
                potential,
                ..
            } if length.is_some() || potential.is_some() => between,
            ComponentKind::PlanarDamper {
                between,
                along: None,
                ..
            } => between,
            _ => continue,
        };
        let (_, squared) = low.separation(between);
        let pool = &low.pool;
        let start = |leaf: Leaf| -> Option<f64> {
            match leaf {
                Leaf::Time => Some(0.0),
                Leaf::Sym(name, order) => {
                    let name = pool.name_str(name);
                    if let Some(i) = model.coordinate_index(name) {
                        let q = &model.coordinates[i];
                        return Some(if order == 0 { q.initial } else { q.rate });
                    }
                    model.parameter(name).map(|p| p.value)
                }
            }
        };
        let input_at_start = |leaf: Leaf| -> Option<f64> {
            if let Leaf::Sym(name, 0) = leaf
                && let Some((_, e)) = inputs.iter().find(|(n, _)| n == pool.name_str(name))
            {
                return pool.eval(*e, &start).ok();
            }
            start(leaf)
        };
        let Ok(d2) = pool.eval(squared, &input_at_start) else {
            continue; // an expression that cannot be evaluated is reported where it is used
        };
        if d2 == 0.0 {
            let [a, b] = &**between;
            out.push(
                sulky_expr::Diagnostic::warning(
                    format!(
                        "the ends of `{}` (`{}` and `{}`) meet at the initial state: it acts along the line between them, which has no direction there, and its equations divide by its length (zero)",
                        c.name, a.text, b.text
                    ),
                    c.span,
                )
                .with_label("this component")
                .with_help(
                    "start the model with the ends apart, give a spring no free length (½·k·|P − Q|² is smooth where the ends meet), or make it act `along` a fixed direction",
                ),
            );
        }
    }
    out
}
