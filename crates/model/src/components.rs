//! `components:`: each entry checked for its type's keys, `for` loops expanded, names and
//! dimensions checked, constant masses, inertias and radii required to be positive.

use std::collections::HashMap;

use sulky_expr::Span;

use crate::ctx::{Ctx, join, list};
use crate::forloop::{Loop, parse_loop};
use crate::model::{Body, Component, ComponentKind};
use crate::names::{Symbols, is_identifier, is_reserved};
use crate::raw::Yaml;

mod template;
use template::Template;
pub(crate) use template::constant;

/// The component types.
pub(crate) const TYPES: [&str; 8] = [
    "mass", "inertia", "spring", "damper", "wheel", "force", "torque", "gravity",
];

/// The keys of each component type (besides `type`, `name` and `for`).
pub(crate) fn keys(ty: &str) -> &'static [&'static str] {
    match ty {
        "mass" => &["coordinate", "at", "value"],
        "inertia" => &["coordinate", "value"],
        "spring" => &["between", "stiffness", "potential", "length", "along"],
        "damper" => &["between", "coefficient", "along"],
        "wheel" => &["coordinate", "radius", "inertia"],
        "force" => &["at", "value", "frame"],
        "torque" => &["body", "value"],
        _ => &["g", "masses", "direction"],
    }
}

/// The keys each component type requires.
pub(crate) fn required(ty: &str) -> &'static [&'static str] {
    match ty {
        "mass" | "inertia" => &["value"],
        "spring" => &["between"],
        "damper" => &["between", "coefficient"],
        "wheel" => &["coordinate", "radius", "inertia"],
        "force" => &["at", "value"],
        "torque" => &["body", "value"],
        _ => &["g"],
    }
}

/// One component entry, read but not yet expanded.
struct Entry<'y> {
    ty: &'static str,
    path: String,
    name: Option<String>,
    fields: crate::ctx::Fields<'y>,
    span: Span,
}

/// Reads every component; `taken` holds the names declared elsewhere (name → where).
pub(crate) fn components(
    cx: &mut Ctx,
    node: &Yaml,
    syms: &Symbols,
    taken: &mut HashMap<String, Span>,
    bodies: &[Body],
) -> Vec<Component> {
    let Some(items) = cx.seq(node, "components", "one map per component") else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut gravity = Vec::new();
    for (idx, item) in items.iter().enumerate() {
        let path = format!("components[{idx}]");
        let Some(entry) = read_entry(cx, item, &path, taken) else {
            continue;
        };
        let lp: Option<Loop> = match entry.fields.get("for") {
            Some(n) => match parse_loop(cx, n, &join(&path, "for"), syms) {
                Some(l) => Some(l),
                None => continue,
            },
            None => None,
        };
        let base = entry
            .name
            .clone()
            .unwrap_or_else(|| format!("{}[{idx}]", entry.ty));
        let Some(template) = Template::read(cx, &entry, bodies) else {
            continue;
        };
        let members: Vec<Option<i64>> = match &lp {
            Some(l) => l.values.iter().map(|v| Some(*v)).collect(),
            None => vec![None],
        };
        let start = cx.diags.len();
        let mut first_end = None;
        for v in members {
            let before = cx.error_count();
            let bind = v.and_then(|v| lp.as_ref().map(|l| (l.var.as_str(), v)));
            let name = match v {
                Some(v) => format!("{base}[{v}]"),
                None => base.clone(),
            };
            if let Some(kind) = template.build(cx, syms, bind, &entry, &name) {
                if matches!(kind, ComponentKind::Gravity { .. }) {
                    gravity.push((out.len(), template.masses.iter().map(|(_, s)| *s).collect()));
                }
                out.push(Component {
                    name,
                    kind,
                    path: path.clone(),
                    span: entry.span,
                });
            }
            first_end.get_or_insert(cx.diags.len());
            if cx.error_count() > before {
                break; // one failing member of a loop is reported, not all of them
            }
        }
        if lp.is_some()
            && let Some(first_end) = first_end
        {
            cx.fold_repeated_warnings(start, first_end, &base);
        }
    }
    check_gravity(cx, &mut out, &gravity, bodies);
    out
}

fn read_entry<'y>(
    cx: &mut Ctx,
    item: &'y Yaml,
    path: &str,
    taken: &mut HashMap<String, Span>,
) -> Option<Entry<'y>> {
    let crate::raw::Kind::Map(map) = &item.kind else {
        cx.error(
            item.span,
            path,
            format!(
                "`{path}` must be a map with a `type`, found {}",
                item.describe()
            ),
            "write a component as `{type: mass, ...}` or as indented `key: value` lines",
        );
        return None;
    };
    let Some(ty_node) = map
        .iter()
        .find(|(k, _)| k.text.trim() == "type")
        .map(|(_, v)| v)
    else {
        cx.error(
            Span::new(item.span.start, item.span.start),
            path,
            format!("`{path}` has no `type`"),
            &format!("add `type:` with one of {}", list(&TYPES)),
        );
        return None;
    };
    let ty_text = cx.text(ty_node, &join(path, "type"), "a component type")?;
    let Some(ty) = TYPES.iter().copied().find(|t| *t == ty_text) else {
        let help = match crate::ctx::did_you_mean(ty_text, TYPES) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("the types are {}", list(&TYPES)),
        };
        cx.error(
            ty_node.text_span(),
            &join(path, "type"),
            format!("unknown component type `{ty_text}`"),
            &help,
        );
        return None;
    };
    let mut allowed = vec!["type", "name", "for"];
    allowed.extend_from_slice(keys(ty));
    let fields = cx.fields(item, path, &allowed, required(ty))?;
    let mut name = None;
    if let Some(n) = fields.get("name") {
        let npath = join(path, "name");
        if let Some(text) = cx.text(n, &npath, "a name") {
            let span = n.text_span();
            if !is_component_name(text) || is_reserved(text) {
                cx.error(
                    span,
                    &npath,
                    format!("`{text}` cannot be a component name"),
                    "start with a letter, use letters, digits, `_` and `-`, and avoid reserved names such as `t`, `pi` or `sin`",
                );
            } else if let Some(first) = taken.get(text) {
                let (line, _) = sulky_expr::diag::line_col(cx.src, first.start);
                cx.error(
                    span,
                    &npath,
                    format!("the name `{text}` is already used (line {line})"),
                    "every parameter, coordinate, input and component needs its own name",
                );
            } else {
                taken.insert(text.to_string(), span);
                name = Some(text.to_string());
            }
        }
    }
    if ty == "mass" || ty == "spring" {
        let (a, b) = if ty == "mass" {
            ("coordinate", "at")
        } else {
            ("stiffness", "potential")
        };
        match (fields.key(a), fields.key(b)) {
            (Some(_), Some(second)) => cx.error(
                second.span,
                path,
                format!("a {ty} takes `{a}` or `{b}`, not both"),
                &format!("remove `{a}` or `{b}`"),
            ),
            (None, None) => cx.error(
                Span::new(item.span.start, item.span.start),
                path,
                format!("`{path}` needs `{a}` or `{b}`"),
                &format!("add `{a}: ...`"),
            ),
            _ => {}
        }
    }
    Some(Entry {
        ty,
        path: path.to_string(),
        name,
        fields,
        span: item.span,
    })
}

/// `masses:` of gravity must name mass components or bodies (a loop's base name means all its
/// members).
fn check_gravity(
    cx: &mut Ctx,
    out: &mut [Component],
    gravity: &[(usize, Vec<Span>)],
    bodies: &[Body],
) {
    let masses: Vec<String> = out
        .iter()
        .filter(|c| {
            matches!(
                c.kind,
                ComponentKind::Mass { .. } | ComponentKind::PlanarMass { .. }
            )
        })
        .map(|c| c.name.clone())
        .chain(bodies.iter().map(|b| b.name.clone()))
        .collect();
    for (g, spans) in gravity {
        let g = *g;
        let ComponentKind::Gravity { masses: listed, .. } = &out[g].kind else {
            continue;
        };
        let mut expanded = Vec::new();
        for (i, m) in listed.iter().enumerate() {
            let prefix = format!("{m}[");
            let members: Vec<&String> = masses
                .iter()
                .filter(|n| *n == m || n.starts_with(&prefix))
                .collect();
            if members.is_empty() {
                let path = format!("{}.masses[{i}]", out[g].path);
                let help = match crate::ctx::did_you_mean(m, masses.iter().map(String::as_str)) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => {
                        "list the names of mass components (give each mass a `name:`) or bodies"
                            .to_string()
                    }
                };
                cx.error(
                    spans.get(i).copied().unwrap_or(out[g].span),
                    &path,
                    format!("`{m}` is not the name of a mass component or a body"),
                    &help,
                );
            }
            expanded.extend(members.into_iter().cloned());
        }
        if let ComponentKind::Gravity { masses: listed, .. } = &mut out[g].kind {
            *listed = expanded;
        }
    }
}

/// Component names are identifiers that may also contain `-` (`shock-damper`): they are never
/// used inside expressions.
fn is_component_name(name: &str) -> bool {
    name.starts_with(|c: char| c.is_ascii_alphabetic()) && is_identifier(&name.replace('-', "_"))
}
