//! One component entry's expressions and points, read before its `for` loop is applied
//! ([`Template::read`]) and built into a checked [`ComponentKind`] for each member of the loop
//! ([`Template::build`]): names, dimensions and signs checked, points on a line or in the
//! plane told apart.

use std::collections::HashMap;

use sulky_expr::{AstKind, Span};
use sulky_units::Dim;

use super::{Entry, keys};
use crate::ctx::{Ctx, join};
use crate::forloop::member;
use crate::model::{Body, ComponentKind, Expression, Frame, PlanarPoint, UnitSystem};
use crate::names::{Allowed, Sym, Symbols, over};
use crate::params::is_zero_literal;
use crate::planar::{ReadPoint, check_point, literal};
use crate::raw::Yaml;

/// The parsed expressions and points of one entry, before the loop variable is substituted.
pub(super) struct Template {
    exprs: HashMap<&'static str, Expression>,
    /// `at:` of a mass or a force.
    at: Option<ReadPoint>,
    /// `between:` of a spring or a damper.
    between: Option<[ReadPoint; 2]>,
    /// `value: [Fx, Fy]` of a force in the plane, `direction: [dx, dy]` of gravity.
    pair: Option<[Expression; 2]>,
    /// `frame:` of a force, `body:` of a torque.
    frame: Option<Frame>,
    /// `along: [nx, ny]` of a spring or damper in the plane.
    along: Option<[Expression; 2]>,
    pub(super) masses: Vec<(String, Span)>,
}

/// The keys that name a point or a frame, read apart from the expressions.
const POINT_KEYS: [&str; 6] = ["at", "between", "masses", "frame", "body", "along"];

impl Template {
    pub(super) fn read(cx: &mut Ctx, entry: &Entry, bodies: &[Body]) -> Option<Template> {
        let before = cx.error_count();
        let mut exprs = HashMap::new();
        let mut pair = None;
        for key in keys(entry.ty) {
            if POINT_KEYS.contains(key) {
                continue;
            }
            let Some(node) = entry.fields.get(key) else {
                continue;
            };
            let path = join(&entry.path, key);
            let pair_key = matches!(
                (entry.ty, *key),
                ("force", "value") | ("gravity", "direction")
            );
            if pair_key && matches!(node.kind, crate::raw::Kind::Seq(_)) {
                pair = read_pair(cx, node, &path);
            } else if let Some(e) = cx.expr(node, &path) {
                exprs.insert(*key, e);
            }
        }
        let at = match entry.fields.get("at") {
            Some(node) => crate::planar::point(cx, node, &join(&entry.path, "at"), bodies),
            None => None,
        };
        let mut between = None;
        if let Some(node) = entry.fields.get("between") {
            let path = join(&entry.path, "between");
            if let Some(items) = cx.seq(node, &path, "the two points, such as `[x1, x2]`") {
                if items.len() == 2 {
                    let a = crate::planar::point(cx, &items[0], &format!("{path}[0]"), bodies);
                    let b = crate::planar::point(cx, &items[1], &format!("{path}[1]"), bodies);
                    if let (Some(a), Some(b)) = (a, b) {
                        between = Some([a, b]);
                    }
                } else {
                    cx.error(
                        node.span,
                        &path,
                        format!("`between` takes two points, found {}", items.len()),
                        "write `between: [a, b]`; use `0` for the fixed ground",
                    );
                }
            }
        }
        let along = match entry.fields.get("along") {
            Some(node) => read_pair(cx, node, &join(&entry.path, "along")),
            None => None,
        };
        let mut frame = None;
        for key in ["frame", "body"] {
            if let Some(node) = entry.fields.get(key) {
                let path = join(&entry.path, key);
                if let Some(name) = cx.text(node, &path, "the name of a body") {
                    frame = crate::planar::frame_named(cx, name, node.text_span(), &path, bodies);
                }
            }
        }
        let mut masses = Vec::new();
        if let Some(node) = entry.fields.get("masses") {
            let path = join(&entry.path, "masses");
            for (i, item) in cx
                .seq(node, &path, "names of mass components and bodies")
                .unwrap_or(&[])
                .iter()
                .enumerate()
            {
                if let Some(t) = cx.text(
                    item,
                    &format!("{path}[{i}]"),
                    "the name of a mass component or a body",
                ) {
                    masses.push((t.to_string(), item.text_span()));
                }
            }
        }
        (cx.error_count() == before).then_some(Template {
            exprs,
            at,
            between,
            pair,
            frame,
            along,
            masses,
        })
    }

    pub(super) fn build(
        &self,
        cx: &mut Ctx,
        syms: &Symbols,
        bind: Option<(&str, i64)>,
        entry: &Entry,
        name: &str,
    ) -> Option<ComponentKind> {
        let get = |k: &str| self.exprs.get(k).map(|e| member(e, bind));
        let mut ok = true;
        let mut points_ok = true;
        let mut names = |cx: &mut Ctx, e: &Expression, extra: &[&str]| {
            let good = cx.check_names(e, syms, Allowed::Model, extra);
            ok &= good;
            good
        };
        let what = |key: &'static str| What {
            key,
            ty: entry.ty,
            name,
        };
        let at = self.at.as_ref().map(|p| member_point(p, bind));
        let pair = self
            .pair
            .as_ref()
            .map(|[x, y]| [member(x, bind), member(y, bind)]);
        let kind = match entry.ty {
            "mass" | "inertia" => {
                let value = get("value")?;
                let value_ok = names(cx, &value, &[]);
                if entry.ty == "mass" {
                    if value_ok {
                        cx.check_dim(&value, syms, Dim::MASS, what("mass"), &|_| None);
                        positive(cx, syms, &value, what("mass"));
                    }
                    match (at, get("coordinate")) {
                        (Some(ReadPoint::Plane(at)), _) => {
                            points_ok &= check_point(cx, syms, &at);
                            ComponentKind::PlanarMass { at, value }
                        }
                        (Some(ReadPoint::Line(at)), _) | (None, Some(at)) => {
                            if names(cx, &at, &[]) {
                                cx.dim_of(&at, syms, &|_| None);
                            }
                            ComponentKind::Mass { at, value }
                        }
                        (None, None) => return None,
                    }
                } else {
                    let at = get("coordinate")?;
                    let at_ok = names(cx, &at, &[]);
                    if value_ok {
                        cx.check_dim(
                            &value,
                            syms,
                            Dim::MOMENT_OF_INERTIA,
                            what("moment of inertia"),
                            &|_| None,
                        );
                        positive(cx, syms, &value, what("moment of inertia"));
                    }
                    let coordinate = coordinate_name(cx, syms, &at, at_ok)?;
                    ComponentKind::Inertia { coordinate, value }
                }
            }
            "spring" | "damper" => {
                let [a, b] = self.between.as_ref()?;
                let (a, b) = (member_point(a, bind), member_point(b, bind));
                match (a, b) {
                    (ReadPoint::Line(a), ReadPoint::Line(b)) => {
                        if let Some(l) = get("length") {
                            cx.error(
                                l.file_span(),
                                &l.path,
                                "a spring between positions on a line has no free length",
                                "its ends are positions measured from where it is unstretched; `length` is for springs between points in the plane",
                            );
                            return None;
                        }
                        if let Some([n, _]) = &self.along {
                            cx.error(
                                n.file_span(),
                                &n.path,
                                format!("a {} between positions on a line acts along that line already", entry.ty),
                                "`along` is for springs and dampers between points in the plane; remove it",
                            );
                            return None;
                        }
                        let (a_ok, b_ok) = (names(cx, &a, &[]), names(cx, &b, &[]));
                        same_point(cx, &a, &b, entry);
                        let point = if a_ok && b_ok {
                            point_dim(cx, syms, &a, &b)
                        } else {
                            None
                        };
                        if entry.ty == "spring" {
                            let stiffness = get("stiffness");
                            let potential = get("potential");
                            if let Some(k) = &stiffness
                                && names(cx, k, &[])
                            {
                                if let Some(expected) = point.and_then(|p| over(Dim::ENERGY, p, 2))
                                {
                                    cx.check_dim(k, syms, expected, what("stiffness"), &|_| None);
                                }
                                not_negative(cx, syms, k, what("stiffness"));
                            }
                            if let Some(v) = &potential
                                && names(cx, v, &["stretch"])
                                && let Some(p) = point
                            {
                                cx.check_dim(v, syms, Dim::ENERGY, what("potential"), &|n| {
                                    (n == "stretch").then_some(p)
                                });
                            }
                            ComponentKind::Spring {
                                between: [a, b],
                                stiffness,
                                potential,
                            }
                        } else {
                            let c = get("coefficient")?;
                            if names(cx, &c, &[]) {
                                let rate = point.and_then(|p| p.checked_div(Dim::TIME));
                                if let Some(expected) = rate.and_then(|r| over(Dim::POWER, r, 2)) {
                                    cx.check_dim(
                                        &c,
                                        syms,
                                        expected,
                                        what("damping coefficient"),
                                        &|_| None,
                                    );
                                }
                                not_negative(cx, syms, &c, what("damping coefficient"));
                            }
                            ComponentKind::Damper {
                                between: [a, b],
                                coefficient: c,
                            }
                        }
                    }
                    (a, b) => {
                        let (a, b) = (plane_end(cx, a, entry)?, plane_end(cx, b, entry)?);
                        points_ok &= check_point(cx, syms, &a) & check_point(cx, syms, &b);
                        same_plane_point(cx, &a, &b, entry);
                        let along = self
                            .along
                            .as_ref()
                            .map(|[x, y]| [member(x, bind), member(y, bind)]);
                        for n in along.iter().flatten() {
                            if names(cx, n, &[]) {
                                cx.check_dim(
                                    n,
                                    syms,
                                    Dim::DIMENSIONLESS,
                                    what("direction"),
                                    &|_| None,
                                );
                            }
                        }
                        if entry.ty == "spring" {
                            let (stiffness, potential, length) =
                                (get("stiffness"), get("potential"), get("length"));
                            if let Some(k) = &stiffness
                                && names(cx, k, &[])
                            {
                                cx.check_dim(k, syms, Dim::STIFFNESS, what("stiffness"), &|_| None);
                                not_negative(cx, syms, k, what("stiffness"));
                            }
                            if let Some(v) = &potential
                                && names(cx, v, &["stretch"])
                            {
                                cx.check_dim(v, syms, Dim::ENERGY, what("potential"), &|n| {
                                    (n == "stretch").then_some(Dim::LENGTH)
                                });
                            }
                            if let Some(l) = &length
                                && names(cx, l, &[])
                            {
                                cx.check_dim(l, syms, Dim::LENGTH, what("free length"), &|_| None);
                                if let Some(v) = constant(cx, syms, l)
                                    && v < 0.0
                                {
                                    cx.error(l.file_span(), &l.path, format!("{} cannot be negative, found {v}", what("free length")), "a free length is the distance between the ends when the spring is unstretched: zero or more");
                                }
                            }
                            ComponentKind::PlanarSpring {
                                between: Box::new([a, b]),
                                along,
                                length,
                                stiffness,
                                potential,
                            }
                        } else {
                            let c = get("coefficient")?;
                            if names(cx, &c, &[]) {
                                cx.check_dim(
                                    &c,
                                    syms,
                                    Dim::DAMPING,
                                    what("damping coefficient"),
                                    &|_| None,
                                );
                                not_negative(cx, syms, &c, what("damping coefficient"));
                            }
                            ComponentKind::PlanarDamper {
                                between: Box::new([a, b]),
                                along,
                                coefficient: c,
                            }
                        }
                    }
                }
            }
            "wheel" => {
                let (c, radius, inertia) = (get("coordinate")?, get("radius")?, get("inertia")?);
                let c_ok = names(cx, &c, &[]);
                if names(cx, &radius, &[]) {
                    cx.check_dim(&radius, syms, Dim::LENGTH, what("radius"), &|_| None);
                    positive(cx, syms, &radius, what("radius"));
                }
                if names(cx, &inertia, &[]) {
                    cx.check_dim(
                        &inertia,
                        syms,
                        Dim::MOMENT_OF_INERTIA,
                        what("moment of inertia"),
                        &|_| None,
                    );
                    positive(cx, syms, &inertia, what("moment of inertia"));
                }
                // The wheel's coordinate is its centre's travel; an angle would pass a bare
                // check, since radians are dimensionless, and make T = ½·I·(θ'/r)² wrong.
                if c_ok
                    && cx.units == UnitSystem::Si
                    && let Some(found) = cx.dim_of(&c, syms, &|_| None)
                    && found != Dim::LENGTH
                {
                    cx.error(
                        c.file_span(),
                        &c.path,
                        format!(
                            "a wheel's coordinate is the distance its centre rolls, a length; `{}` is {}",
                            c.text.trim(),
                            if found == Dim::ANGLE { "an angle".to_string() } else { format!("in {found}") }
                        ),
                        "give the wheel the coordinate of its centre's travel (in m): it adds ½·I·(x'/r)²; the rotation of an angle coordinate is an `inertia` component",
                    );
                }
                let coordinate = coordinate_name(cx, syms, &c, c_ok)?;
                ComponentKind::Wheel {
                    coordinate,
                    radius,
                    inertia,
                }
            }
            "force" => match at? {
                ReadPoint::Plane(at) => {
                    points_ok &= check_point(cx, syms, &at);
                    let Some(value) = pair else {
                        let v = get("value")?;
                        cx.error(
                            v.file_span(),
                            &v.path,
                            format!("a force at the point `{}` in the plane has two components", at.text),
                            "write `value: [Fx, Fy]` (in the ground's frame, or in a body's with `frame: BODY`)",
                        );
                        return None;
                    };
                    for e in &value {
                        if names(cx, e, &[]) && !is_zero_literal(e) {
                            cx.check_dim(e, syms, Dim::FORCE, what("value"), &|_| None);
                        }
                    }
                    ComponentKind::PlanarForce {
                        at,
                        value,
                        frame: self.frame.unwrap_or(Frame::Ground),
                    }
                }
                ReadPoint::Line(at) => {
                    if pair.is_some() || self.frame.is_some() {
                        cx.error(
                            at.file_span(),
                            &at.path,
                            format!("`{}` is a position on a line: a force there has one value and no frame", at.text.trim()),
                            "write `value: F` along the point's direction, or give `at` a point in the plane (`{x: .., y: ..}` or `body.point`)",
                        );
                        return None;
                    }
                    let value = get("value")?;
                    let at_ok = names(cx, &at, &[]);
                    if names(cx, &value, &[])
                        && at_ok
                        && let Some(p) = cx.dim_of(&at, syms, &|_| None)
                        && let Some(expected) = over(Dim::ENERGY, p, 1)
                    {
                        cx.check_dim(&value, syms, expected, what("value"), &|_| None);
                    }
                    ComponentKind::Force { at, value }
                }
            },
            "torque" => {
                let value = get("value")?;
                let Some(Frame::Body(body)) = self.frame else {
                    let node = entry.fields.get("body")?;
                    cx.error(
                        node.text_span(),
                        &join(&entry.path, "body"),
                        "a torque acts on a body, not on the ground",
                        "name a body under `bodies:`",
                    );
                    return None;
                };
                if names(cx, &value, &[])
                    && let Some(expected) = over(Dim::ENERGY, Dim::ANGLE, 1)
                {
                    cx.check_dim(&value, syms, expected, what("value"), &|_| None);
                }
                ComponentKind::Torque { body, value }
            }
            _ => {
                let g = get("g")?;
                if names(cx, &g, &[]) {
                    cx.check_dim(&g, syms, Dim::ACCELERATION, what("acceleration g"), &|_| {
                        None
                    });
                }
                let direction = match get("direction") {
                    Some(d) => d,
                    None => literal(1.0, entry.span.start, &join(&entry.path, "direction")),
                };
                let plane = match pair {
                    Some(p) => p,
                    None => {
                        let path = join(&entry.path, "direction");
                        [
                            literal(0.0, entry.span.start, &path),
                            literal(-1.0, entry.span.start, &path),
                        ]
                    }
                };
                for d in std::iter::once(&direction).chain(&plane) {
                    if names(cx, d, &[]) {
                        cx.check_dim(d, syms, Dim::DIMENSIONLESS, what("direction"), &|_| None);
                    }
                }
                ComponentKind::Gravity {
                    g,
                    masses: self.masses.iter().map(|(m, _)| m.clone()).collect(),
                    direction,
                    plane,
                }
            }
        };
        (ok && points_ok).then_some(kind)
    }
}

/// `[x, y]`: a force's components or gravity's direction in the plane.
fn read_pair(cx: &mut Ctx, node: &Yaml, path: &str) -> Option<[Expression; 2]> {
    let items = cx.seq(node, path, "two components, such as `[0, -1]`")?;
    if items.len() != 2 {
        cx.error(
            node.span,
            path,
            format!(
                "`{path}` takes two components, x and y, found {}",
                items.len()
            ),
            "write `[x, y]` (quote values with units: `[\"10 [N]\", 0]`)",
        );
        return None;
    }
    let x = cx.expr(&items[0], &format!("{path}[0]"));
    let y = cx.expr(&items[1], &format!("{path}[1]"));
    Some([x?, y?])
}

/// The member of a point for one value of the loop.
/// "the {key} of {type} `{name}`", as a message names a member's quantity: formatted only when
/// a message is written.
struct What<'a> {
    key: &'static str,
    ty: &'a str,
    name: &'a str,
}

impl std::fmt::Display for What<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the {} of {} `{}`", self.key, self.ty, self.name)
    }
}

fn member_point(p: &ReadPoint, bind: Option<(&str, i64)>) -> ReadPoint {
    match p {
        ReadPoint::Line(e) => ReadPoint::Line(member(e, bind)),
        ReadPoint::Plane(p) => ReadPoint::Plane(PlanarPoint {
            frame: p.frame,
            x: member(&p.x, bind),
            y: member(&p.y, bind),
            text: p.text.clone(),
            span: p.span,
            path: p.path.clone(),
        }),
    }
}

/// An end of a spring or damper whose other end is in the plane: the ground `0` is the
/// ground's origin; any other position on a line cannot be joined to a point in the plane.
fn plane_end(cx: &mut Ctx, p: ReadPoint, entry: &Entry) -> Option<PlanarPoint> {
    match p {
        ReadPoint::Plane(p) => Some(p),
        ReadPoint::Line(e) if is_zero_literal(&e) => Some(PlanarPoint {
            frame: Frame::Ground,
            x: literal(0.0, e.offset, &e.path),
            y: literal(0.0, e.offset, &e.path),
            text: "0".to_string(),
            span: e.file_span(),
            path: e.path.clone(),
        }),
        ReadPoint::Line(e) => {
            cx.error(
                e.file_span(),
                &e.path,
                format!(
                    "this {} joins a point in the plane to `{}`, a position on a line",
                    entry.ty,
                    e.text.trim()
                ),
                "give both ends in the plane (`{x: .., y: ..}` or `body.point`); `0` is the ground's origin",
            );
            None
        }
    }
}

fn same_plane_point(cx: &mut Ctx, a: &PlanarPoint, b: &PlanarPoint, entry: &Entry) {
    let same = a.frame == b.frame
        && a.x.text.trim() == b.x.text.trim()
        && a.y.text.trim() == b.y.text.trim();
    if same {
        cx.error(
            b.span,
            &b.path,
            format!("this {} connects `{}` to itself", entry.ty, b.text),
            "a spring or damper joins two different points",
        );
    }
}

/// The coordinate named by `e` (`theta`, `x[3]`), or a diagnostic.
fn coordinate_name(cx: &mut Ctx, syms: &Symbols, e: &Expression, names_ok: bool) -> Option<String> {
    if !names_ok {
        return None;
    }
    if let AstKind::Ident { name, index } = &e.ast.kind {
        match (syms.kinds.get(name), index) {
            (Some(Sym::Coord), None) => return Some(name.clone()),
            (Some(Sym::Family(_)), Some(i)) => {
                if let Ok(v) = syms.eval(i, cx.units) {
                    return Some(format!("{name}[{}]", v as i64));
                }
            }
            _ => {}
        }
    }
    cx.error(
        e.file_span(),
        &e.path,
        format!("`{}` is not a coordinate", e.text.trim()),
        "name a coordinate declared under `coordinates:`, such as `theta` or `x[2]`",
    );
    None
}

/// The dimension of the points of a spring or damper (the ground `0` takes the other's).
fn point_dim(cx: &mut Ctx, syms: &Symbols, a: &Expression, b: &Expression) -> Option<Dim> {
    let da = if is_zero_literal(a) {
        None
    } else {
        Some(cx.dim_of(a, syms, &|_| None)?)
    };
    let db = if is_zero_literal(b) {
        None
    } else {
        Some(cx.dim_of(b, syms, &|_| None)?)
    };
    match (da, db) {
        (Some(x), Some(y)) if !sulky_units::compatible(x, y) => {
            cx.error(
                b.file_span(),
                &b.path,
                format!(
                    "the two points differ in dimension: {} and {}",
                    x.describe(),
                    y.describe()
                ),
                "both ends must be positions of the same kind (two lengths or two angles)",
            );
            None
        }
        (Some(x), _) | (None, Some(x)) => Some(x),
        (None, None) => None,
    }
}

fn same_point(cx: &mut Ctx, a: &Expression, b: &Expression, entry: &Entry) {
    let same = a.text.trim() == b.text.trim() || (is_zero_literal(a) && is_zero_literal(b));
    if same {
        cx.error(
            b.file_span(),
            &b.path,
            format!("this {} connects `{}` to itself", entry.ty, b.text.trim()),
            "a spring or damper joins two different points; use `0` for the fixed ground",
        );
    }
}

/// The value of `e` when it is a constant of parameters, reporting evaluation errors.
pub(crate) fn constant(cx: &mut Ctx, syms: &Symbols, e: &Expression) -> Option<f64> {
    if !syms.is_constant(&e.ast) || !syms.resolved(&e.ast) {
        return None;
    }
    match syms.eval(&e.ast, cx.units) {
        Ok(v) => Some(v),
        Err(errs) => {
            for d in errs.0 {
                cx.push(crate::ctx::at_path(
                    d.offset(e.offset),
                    &e.path,
                    "check the parameter values involved",
                ));
            }
            None
        }
    }
}

fn positive(cx: &mut Ctx, syms: &Symbols, e: &Expression, what: impl std::fmt::Display) {
    if let Some(v) = constant(cx, syms, e)
        && v <= 0.0
    {
        cx.error(
            e.file_span(),
            &e.path,
            format!("{what} must be positive, found {v}"),
            "a mass, inertia or radius is greater than zero; check the sign and the parameters",
        );
    }
}

fn not_negative(cx: &mut Ctx, syms: &Symbols, e: &Expression, what: impl std::fmt::Display) {
    if let Some(v) = constant(cx, syms, e)
        && v < 0.0
    {
        cx.warning(e.file_span(), &e.path, format!("{what} is negative ({v})"), "a negative stiffness or damping feeds energy in and makes the model unstable; check the sign");
    }
}
