//! Planar bodies (`bodies:`) and points in the plane.
//!
//! Bodies form a tree rooted at the ground: each names its `parent` and the `joint` that lets
//! it move relative to that parent (a hinge, a slider, fixed, or free in the plane). A point in
//! the plane is written as `{x: EXPR, y: EXPR}` in the ground's frame, `{body: arm, x: .., y: ..}`
//! in a body's, or by name: `arm.tip` (a point listed under the body's `points:`),
//! `arm.com` (its centre of mass) or `arm.origin` (its joint). A loop of bodies cannot be
//! written (each body has one parent); the loop is closed with a stiff spring between two
//! points instead, which docs/models.md explains.

use std::collections::HashMap;

use sulky_expr::{Ast, AstKind, Span};
use sulky_units::Dim;

use crate::ctx::{Ctx, join, list};
use crate::model::{Body, Expression, Frame, Joint, PlanarPoint, UnitSystem};
use crate::names::{Allowed, Symbols, is_identifier, is_reserved};
use crate::params::is_zero_literal;
use crate::raw::{Kind, Yaml};

/// The keys of a body.
pub(crate) const BODY_KEYS: [&str; 6] = ["parent", "joint", "mass", "inertia", "com", "points"];

/// The joint types.
pub(crate) const JOINT_TYPES: [&str; 4] = ["hinge", "slider", "fixed", "free"];

/// The keys of each joint type.
pub(crate) fn joint_keys(ty: &str) -> &'static [&'static str] {
    match ty {
        "hinge" => &["type", "at", "coordinate"],
        "slider" => &["type", "at", "axis", "coordinate"],
        "fixed" => &["type", "at", "angle"],
        _ => &["type", "at", "coordinates"],
    }
}

/// The keys each joint type requires.
fn joint_required(ty: &str) -> &'static [&'static str] {
    match ty {
        "hinge" | "slider" => &["type", "coordinate"],
        "fixed" => &["type"],
        _ => &["type", "coordinates"],
    }
}

/// The name of the fixed frame every tree starts from.
pub(crate) const GROUND: &str = "ground";

/// A point as a component names it: on a line (an expression) or in the plane.
pub(crate) enum ReadPoint {
    Line(Expression),
    Plane(PlanarPoint),
}

/// A number as an expression standing at `offset` of the file (for values left out).
pub(crate) fn literal(value: f64, offset: usize, path: &str) -> Expression {
    let text = format!("{value}");
    Expression {
        ast: Ast::new(AstKind::Number(value), Span::new(0, text.len())),
        text,
        offset,
        path: path.to_string(),
    }
}

/// A body as written, before the tree is ordered.
struct Written<'y> {
    name: String,
    parent: Option<(String, Span)>,
    fields: crate::ctx::Fields<'y>,
    key_span: Span,
    span: Span,
}

/// Reads `bodies:`: every body in tree order (each after its parent). Body names join
/// `taken`, the names declared elsewhere.
pub(crate) fn bodies(
    cx: &mut Ctx,
    node: &Yaml,
    syms: &Symbols,
    taken: &mut HashMap<String, Span>,
) -> Vec<Body> {
    let Some(entries) = cx.entries(node, "bodies") else {
        return Vec::new();
    };
    let mut written = Vec::new();
    for (name, key, value) in &entries.entries {
        let path = format!("bodies.{name}");
        if !is_identifier(name) || is_reserved(name) || name == GROUND {
            cx.error(
                key.span,
                &path,
                format!("`{name}` cannot be a body's name"),
                "start with a letter and use letters, digits and `_`; `ground` and reserved names such as `t` or `sin` are taken",
            );
            continue;
        }
        if let Some(first) = taken.get(name.as_str()) {
            let (line, _) = sulky_expr::diag::line_col(cx.src, first.start);
            cx.error(
                key.span,
                &path,
                format!("the name `{name}` is already used (line {line})"),
                "every parameter, coordinate, input, body and component needs its own name",
            );
            continue;
        }
        taken.insert(name.clone(), key.span);
        let Some(fields) = cx.fields(value, &path, &BODY_KEYS, &["joint", "mass"]) else {
            continue;
        };
        let parent = match fields.get("parent") {
            Some(p) => match cx.text(p, &join(&path, "parent"), "the name of a body or `ground`") {
                Some(t) => Some((t.to_string(), p.text_span())),
                None => continue,
            },
            None => None,
        };
        written.push(Written {
            name: name.clone(),
            parent,
            fields,
            key_span: key.span,
            span: value.span,
        });
    }
    let order = tree_order(cx, &written);
    let index: HashMap<&str, usize> = order
        .iter()
        .enumerate()
        .map(|(i, &w)| (written[w].name.as_str(), i))
        .collect();
    order
        .iter()
        .map(|&w| {
            let w = &written[w];
            let parent = match &w.parent {
                Some((p, _)) if p != GROUND => Frame::Body(index[p.as_str()]),
                _ => Frame::Ground,
            };
            read_body(cx, syms, w, parent)
        })
        .collect()
}

/// The bodies' order with every parent before its children; unknown parents and loops are
/// reported (and their bodies left out).
fn tree_order(cx: &mut Ctx, written: &[Written]) -> Vec<usize> {
    let names: Vec<&str> = written.iter().map(|w| w.name.as_str()).collect();
    let mut known = vec![true; written.len()];
    for (i, w) in written.iter().enumerate() {
        if let Some((p, span)) = &w.parent
            && p != GROUND
            && !names.contains(&p.as_str())
        {
            let help = match crate::ctx::did_you_mean(p, names.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!(
                    "a parent is `ground` or a body under `bodies:` ({})",
                    list(&names)
                ),
            };
            cx.error(
                *span,
                &format!("bodies.{}.parent", w.name),
                format!("there is no body `{p}` to join `{}` to", w.name),
                &help,
            );
            known[i] = false;
        }
    }
    let mut placed: Vec<Option<usize>> = vec![None; written.len()];
    let mut order = Vec::new();
    loop {
        let before = order.len();
        for (i, w) in written.iter().enumerate() {
            if placed[i].is_some() || !known[i] {
                continue;
            }
            let ready = match &w.parent {
                None => true,
                Some((p, _)) if p == GROUND => true,
                Some((p, _)) => names
                    .iter()
                    .position(|n| n == p)
                    .is_some_and(|j| placed[j].is_some()),
            };
            if ready {
                placed[i] = Some(order.len());
                order.push(i);
            }
        }
        if order.len() == before {
            break;
        }
    }
    let left: Vec<usize> = (0..written.len())
        .filter(|&i| placed[i].is_none() && known[i])
        .collect();
    if !left.is_empty() {
        let names: Vec<&str> = left.iter().map(|&i| written[i].name.as_str()).collect();
        let w = &written[left[0]];
        cx.error(
            w.parent.as_ref().map_or(w.key_span, |(_, s)| *s),
            &format!("bodies.{}.parent", w.name),
            format!(
                "the parents of {} lead back to themselves, never to `ground`",
                list(&names)
            ),
            "bodies form a tree from the ground: give one of them `parent: ground` (a closed loop is written as a tree with a stiff spring between the two points that would close it)",
        );
    }
    order
}

/// One body. A part in error is reported and stands in as zero, so that the components that
/// name the body are still checked (the model is refused anyway).
fn read_body(cx: &mut Ctx, syms: &Symbols, w: &Written, parent: Frame) -> Body {
    let path = format!("bodies.{}", w.name);
    let what = |key: &str| format!("the {key} of body `{}`", w.name);
    let mass = scalar(
        cx,
        syms,
        w.fields.get("mass"),
        &join(&path, "mass"),
        0.0,
        w.span,
    );
    if let Some(m) = mass.as_ref().filter(|m| !is_zero_literal(m)) {
        cx.check_dim(m, syms, Dim::MASS, what("mass"), &|_| None);
        not_negative(cx, syms, m, &what("mass"));
    }
    let inertia = scalar(
        cx,
        syms,
        w.fields.get("inertia"),
        &join(&path, "inertia"),
        0.0,
        w.span,
    );
    if let Some(i) = inertia.as_ref().filter(|i| !is_zero_literal(i)) {
        cx.check_dim(
            i,
            syms,
            Dim::MOMENT_OF_INERTIA,
            what("moment of inertia"),
            &|_| None,
        );
        not_negative(cx, syms, i, &what("moment of inertia"));
    }
    let com = vector(
        cx,
        syms,
        w.fields.get("com"),
        &join(&path, "com"),
        Dim::LENGTH,
        w.span,
    );
    let mut points = Vec::new();
    if let Some(node) = w.fields.get("points") {
        let ppath = join(&path, "points");
        if let Some(entries) = cx.entries(node, &ppath) {
            for (name, key, value) in &entries.entries {
                let p = join(&ppath, name);
                if !is_identifier(name) || matches!(name.as_str(), "com" | "origin") {
                    cx.error(
                        key.span,
                        &p,
                        format!("`{name}` cannot name a point"),
                        "point names are plain names; `com` and `origin` are every body's already",
                    );
                    continue;
                }
                if let Some(v) = vector(cx, syms, Some(value), &p, Dim::LENGTH, w.span) {
                    points.push((name.clone(), v));
                }
            }
        }
    }
    let joint = w
        .fields
        .get("joint")
        .and_then(|n| joint(cx, syms, n, &join(&path, "joint"), &w.name));
    let zero = |key: &str| literal(0.0, w.span.start, &join(&path, key));
    Body {
        name: w.name.clone(),
        parent,
        joint: joint.unwrap_or_else(|| Joint::Fixed {
            at: [zero("joint"), zero("joint")],
            angle: zero("joint"),
        }),
        mass: mass.unwrap_or_else(|| zero("mass")),
        inertia: inertia.unwrap_or_else(|| zero("inertia")),
        com: com.unwrap_or_else(|| [zero("com"), zero("com")]),
        points,
        path,
        span: w.span,
    }
}

fn joint(cx: &mut Ctx, syms: &Symbols, node: &Yaml, path: &str, body: &str) -> Option<Joint> {
    let Kind::Map(map) = &node.kind else {
        cx.error(
            node.span,
            path,
            format!(
                "`{path}` must be a map such as `{{type: hinge, coordinate: theta}}`, found {}",
                node.describe()
            ),
            &format!("the joint types are {}", list(&JOINT_TYPES)),
        );
        return None;
    };
    let ty_node = map
        .iter()
        .find(|(k, _)| k.text.trim() == "type")
        .map(|(_, v)| v);
    let Some(ty_node) = ty_node else {
        cx.error(
            node.span,
            path,
            format!("`{path}` has no `type`"),
            &format!("add `type:` with one of {}", list(&JOINT_TYPES)),
        );
        return None;
    };
    let ty_text = cx.text(ty_node, &join(path, "type"), "a joint type")?;
    let Some(ty) = JOINT_TYPES.iter().copied().find(|t| *t == ty_text) else {
        let help = match crate::ctx::did_you_mean(ty_text, JOINT_TYPES) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("the joint types are {}", list(&JOINT_TYPES)),
        };
        cx.error(
            ty_node.text_span(),
            &join(path, "type"),
            format!("unknown joint type `{ty_text}`"),
            &help,
        );
        return None;
    };
    let fields = cx.fields(node, path, joint_keys(ty), joint_required(ty))?;
    let at = vector(
        cx,
        syms,
        fields.get("at"),
        &join(path, "at"),
        Dim::LENGTH,
        node.span,
    )?;
    let what = |name: &str| format!("the {name} of the {ty} of body `{body}`");
    match ty {
        "hinge" => {
            let angle = joint_variable(
                cx,
                syms,
                fields.get("coordinate")?,
                &join(path, "coordinate"),
                Dim::ANGLE,
                &what("angle"),
            )?;
            Some(Joint::Hinge { at, angle })
        }
        "slider" => {
            let distance = joint_variable(
                cx,
                syms,
                fields.get("coordinate")?,
                &join(path, "coordinate"),
                Dim::LENGTH,
                &what("travel"),
            )?;
            let axis = match fields.get("axis") {
                Some(n) => vector(
                    cx,
                    syms,
                    Some(n),
                    &join(path, "axis"),
                    Dim::DIMENSIONLESS,
                    node.span,
                )?,
                None => [
                    literal(1.0, node.span.start, &join(path, "axis")),
                    literal(0.0, node.span.start, &join(path, "axis")),
                ],
            };
            let zero = axis.iter().all(|a| {
                is_zero_literal(a) || crate::components::constant(cx, syms, a) == Some(0.0)
            });
            if zero {
                cx.error(
                    axis[0].file_span(),
                    &join(path, "axis"),
                    format!("the axis of the slider of body `{body}` is zero: it has no direction"),
                    "write the direction of travel in the parent's frame, such as `[1, 0]` (it is normalised)",
                );
                return None;
            }
            Some(Joint::Slider { at, axis, distance })
        }
        "fixed" => {
            let angle = match fields.get("angle") {
                Some(n) => {
                    let e = cx.expr(n, &join(path, "angle"))?;
                    if !cx.check_names(&e, syms, Allowed::Params, &[]) {
                        return None;
                    }
                    angle_dim(cx, syms, &e, &what("angle"));
                    e
                }
                None => literal(0.0, node.span.start, &join(path, "angle")),
            };
            Some(Joint::Fixed { at, angle })
        }
        _ => {
            let cpath = join(path, "coordinates");
            let items = cx.seq(
                fields.get("coordinates")?,
                &cpath,
                "the x travel, the y travel and the angle",
            )?;
            if items.len() != 3 {
                cx.error(
                    fields.get("coordinates")?.span,
                    &cpath,
                    format!("a free joint takes three coordinates, found {}", items.len()),
                    "write `coordinates: [x, y, theta]`: the origin's travel along the parent's x and y, and the angle",
                );
                return None;
            }
            let x = joint_variable(
                cx,
                syms,
                &items[0],
                &format!("{cpath}[0]"),
                Dim::LENGTH,
                &what("x travel"),
            );
            let y = joint_variable(
                cx,
                syms,
                &items[1],
                &format!("{cpath}[1]"),
                Dim::LENGTH,
                &what("y travel"),
            );
            let angle = joint_variable(
                cx,
                syms,
                &items[2],
                &format!("{cpath}[2]"),
                Dim::ANGLE,
                &what("angle"),
            );
            Some(Joint::Free {
                at,
                x: x?,
                y: y?,
                angle: angle?,
            })
        }
    }
}

/// A joint's coordinate: an expression of coordinates, inputs and `t` (usually one
/// coordinate), of the dimension the joint moves in.
fn joint_variable(
    cx: &mut Ctx,
    syms: &Symbols,
    node: &Yaml,
    path: &str,
    dim: Dim,
    what: &str,
) -> Option<Expression> {
    let e = cx.expr(node, path)?;
    if !cx.check_names(&e, syms, Allowed::Model, &[]) {
        return None;
    }
    if dim == Dim::ANGLE {
        angle_dim(cx, syms, &e, what);
    } else {
        cx.check_dim(&e, syms, dim, what, &|_| None);
    }
    Some(e)
}

/// An angle must be an angle or a pure number; a coordinate left without `unit: rad` is a
/// length under `units: si`, and is named as such.
fn angle_dim(cx: &mut Ctx, syms: &Symbols, e: &Expression, what: &str) {
    if cx.units == UnitSystem::None {
        return;
    }
    if let Some(found) = cx.dim_of(e, syms, &|_| None)
        && !sulky_units::compatible(found, Dim::ANGLE)
    {
        cx.error(
            e.file_span(),
            &e.path,
            format!("{what} must be an angle, found {}", found.describe()),
            &format!(
                "a hinge turns through an angle: declare `{}` with `unit: rad` (or `deg`)",
                e.text.trim()
            ),
        );
    }
}

/// A scalar value of parameters (`mass`, `inertia`): `default` when absent.
fn scalar(
    cx: &mut Ctx,
    syms: &Symbols,
    node: Option<&Yaml>,
    path: &str,
    default: f64,
    span: Span,
) -> Option<Expression> {
    let Some(node) = node else {
        return Some(literal(default, span.start, path));
    };
    let e = cx.expr(node, path)?;
    cx.check_names(&e, syms, Allowed::Params, &[]).then_some(e)
}

/// A pair `[x, y]` of expressions of parameters, each of dimension `dim` (`[0, 0]` when
/// absent).
fn vector(
    cx: &mut Ctx,
    syms: &Symbols,
    node: Option<&Yaml>,
    path: &str,
    dim: Dim,
    span: Span,
) -> Option<[Expression; 2]> {
    let Some(node) = node else {
        return Some([
            literal(0.0, span.start, path),
            literal(0.0, span.start, path),
        ]);
    };
    let items = cx.seq(node, path, "two coordinates, such as `[0, -l]`")?;
    if items.len() != 2 {
        cx.error(
            node.span,
            path,
            format!("`{path}` takes two coordinates, x and y, found {}", items.len()),
            "write `[x, y]` in the frame it belongs to (quote values with units: `[\"0.3 [m]\", 0]`)",
        );
        return None;
    }
    let what = if dim == Dim::LENGTH {
        "a coordinate of a point"
    } else {
        "a component of a direction"
    };
    let mut out = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let p = format!("{path}[{i}]");
        let e = cx.expr(item, &p)?;
        if !cx.check_names(&e, syms, Allowed::Model, &[]) {
            return None;
        }
        if !is_zero_literal(&e) {
            cx.check_dim(&e, syms, dim, what, &|_| None);
        }
        out.push(e);
    }
    let y = out.pop()?;
    let x = out.pop()?;
    Some([x, y])
}

fn not_negative(cx: &mut Ctx, syms: &Symbols, e: &Expression, what: &str) {
    if let Some(v) = crate::components::constant(cx, syms, e)
        && v < 0.0
    {
        cx.error(
            e.file_span(),
            &e.path,
            format!("{what} cannot be negative, found {v}"),
            "a body's mass and moment of inertia are zero (a massless link) or positive",
        );
    }
}

/// Reads the point a component names at `path`: `{x: .., y: ..}` (with `body:` for a body's
/// frame) or `arm.tip` in the plane, anything else an expression on a line. Names inside are
/// checked when the component is built (after its `for` loop is applied).
pub(crate) fn point(cx: &mut Ctx, node: &Yaml, path: &str, bodies: &[Body]) -> Option<ReadPoint> {
    if let Kind::Map(_) = node.kind {
        let fields = cx.fields(node, path, &["x", "y", "body"], &["x", "y"])?;
        let frame = match fields.get("body") {
            Some(b) => {
                let name = cx.text(b, &join(path, "body"), "the name of a body")?;
                frame_named(cx, name, b.text_span(), &join(path, "body"), bodies)?
            }
            None => Frame::Ground,
        };
        let (x, y) = (
            cx.expr(fields.get("x")?, &join(path, "x"))?,
            cx.expr(fields.get("y")?, &join(path, "y"))?,
        );
        let body = match frame {
            Frame::Body(b) => format!("body: {}, ", bodies[b].name),
            Frame::Ground => String::new(),
        };
        let text = format!("{{{body}x: {}, y: {}}}", x.text.trim(), y.text.trim());
        return Some(ReadPoint::Plane(PlanarPoint {
            frame,
            x,
            y,
            text,
            span: node.span,
            path: path.to_string(),
        }));
    }
    if node.is_scalar()
        && let Some((body, name)) = named_point(node.text.trim())
    {
        let span = node.text_span();
        let frame = frame_named(cx, body, span, path, bodies)?;
        let Frame::Body(b) = frame else {
            cx.error(
                span,
                path,
                format!("the ground has no point `{name}`"),
                "write a point of the ground as `{x: .., y: ..}`",
            );
            return None;
        };
        let owner = &bodies[b];
        let local = match name {
            "origin" => [
                literal(0.0, span.start, path),
                literal(0.0, span.start, path),
            ],
            "com" => owner.com.clone(),
            _ => match owner.points.iter().find(|(n, _)| n == name) {
                Some((_, p)) => p.clone(),
                None => {
                    let mut names: Vec<&str> = vec!["origin", "com"];
                    names.extend(owner.points.iter().map(|(n, _)| n.as_str()));
                    let help = match crate::ctx::did_you_mean(name, names.iter().copied()) {
                        Some(s) => format!("did you mean `{body}.{s}`?"),
                        None => format!(
                            "the points of `{body}` are {}; add `{name}: [x, y]` under its `points:`",
                            list(&names)
                        ),
                    };
                    cx.error(
                        span,
                        path,
                        format!("body `{body}` has no point `{name}`"),
                        &help,
                    );
                    return None;
                }
            },
        };
        let [x, y] = local;
        return Some(ReadPoint::Plane(PlanarPoint {
            frame,
            x,
            y,
            text: node.text.trim().to_string(),
            span,
            path: path.to_string(),
        }));
    }
    cx.expr(node, path).map(ReadPoint::Line)
}

/// `body.point` split, when the text has that shape (two names and a dot).
fn named_point(text: &str) -> Option<(&str, &str)> {
    let (body, point) = text.split_once('.')?;
    (is_identifier(body) && is_identifier(point)).then_some((body, point))
}

/// The frame called `name`: `ground` or a body.
pub(crate) fn frame_named(
    cx: &mut Ctx,
    name: &str,
    span: Span,
    path: &str,
    bodies: &[Body],
) -> Option<Frame> {
    if name == GROUND {
        return Some(Frame::Ground);
    }
    if let Some(b) = bodies.iter().position(|b| b.name == name) {
        return Some(Frame::Body(b));
    }
    let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
    let help = match crate::ctx::did_you_mean(name, names.iter().copied()) {
        Some(s) => format!("did you mean `{s}`?"),
        None if names.is_empty() => {
            "the model has no `bodies:`; write a point in the plane as `{x: .., y: ..}`".to_string()
        }
        None => format!("the bodies are {}", list(&names)),
    };
    cx.error(span, path, format!("there is no body `{name}`"), &help);
    None
}

/// Checks the names and dimensions (lengths) of a point's coordinates once a component's
/// `for` loop has been applied. Returns whether all is well.
pub(crate) fn check_point(cx: &mut Ctx, syms: &Symbols, p: &PlanarPoint) -> bool {
    let mut ok = true;
    for e in [&p.x, &p.y] {
        if cx.check_names(e, syms, Allowed::Model, &[]) {
            if !is_zero_literal(e) {
                cx.check_dim(e, syms, Dim::LENGTH, "a coordinate of a point", &|_| None);
            }
        } else {
            ok = false;
        }
    }
    ok
}
