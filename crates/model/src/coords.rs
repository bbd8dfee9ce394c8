//! `coordinates:` (single ones and `count:` families) and `inputs:`.

use sulky_units::Dim;

use crate::ctx::{Ctx, Fields, at_path, join};
use crate::model::{Coordinate, Input, InputDefinition, UnitSystem};
use crate::names::{Allowed, Sym, Symbols};

/// The most members a family may have.
pub const MAX_FAMILY: usize = 1_000_000;

/// The keys of a coordinate (or family) entry.
pub(crate) const COORDINATE_KEYS: [&str; 4] = ["unit", "initial", "rate", "count"];

/// Reads every coordinate, expanding families; declares their kinds and dimensions in `syms`.
///
/// `initial` and `rate` written as plain numbers are in the coordinate's `unit` (and that unit
/// per second); written with units they are converted to SI.
pub(crate) fn coordinates(
    cx: &mut Ctx,
    fields: &Fields,
    syms: &mut Symbols,
    declared: &[String],
) -> Vec<Coordinate> {
    let mut out = Vec::new();
    let declared: std::collections::HashSet<&String> = declared.iter().collect();
    for (name, key, value) in &fields.entries {
        if !declared.contains(name) {
            continue;
        }
        let path = format!("coordinates.{name}");
        let Some(spec) = cx.fields(value, &path, &COORDINATE_KEYS, &[]) else {
            continue;
        };
        let (factor, dim) = unit(cx, spec.get("unit"), &join(&path, "unit"));
        syms.dims.insert(name.clone(), dim);
        let count = match spec.get("count") {
            None => None,
            Some(node) => match count(cx, node, &join(&path, "count"), syms) {
                Some(n) => Some(n),
                None => continue,
            },
        };
        if let Some(n) = count {
            syms.kinds.insert(name.clone(), Sym::Family(n));
        }
        let initial = start_value(
            cx,
            spec.get("initial"),
            &join(&path, "initial"),
            syms,
            factor,
            dim,
        );
        let rate_dim = dim.checked_div(Dim::TIME).unwrap_or(dim);
        let rate = start_value(
            cx,
            spec.get("rate"),
            &join(&path, "rate"),
            syms,
            factor,
            rate_dim,
        );
        let span = key.span;
        match count {
            None => out.push(Coordinate {
                name: name.clone(),
                dim,
                initial,
                rate,
                span,
            }),
            Some(n) => out.extend((1..=n).map(|i| Coordinate {
                name: format!("{name}[{i}]"),
                dim,
                initial,
                rate,
                span,
            })),
        }
    }
    out
}

/// The SI factor and dimension of `unit:` (metres when absent).
pub(crate) fn unit(cx: &mut Ctx, node: Option<&crate::raw::Yaml>, path: &str) -> (f64, Dim) {
    if cx.units == UnitSystem::None {
        return (1.0, Dim::DIMENSIONLESS);
    }
    let Some(node) = node else {
        return (1.0, Dim::LENGTH);
    };
    let Some(text) = cx.text(node, path, "a unit such as `m` or `rad`") else {
        return (1.0, Dim::LENGTH);
    };
    let lead = node.text.len() - node.text.trim_start().len();
    match sulky_units::resolve_str(text) {
        Ok(r) => r,
        Err(errs) => {
            for d in errs.0 {
                cx.push(at_path(
                    d.offset(node.text_offset + lead),
                    path,
                    "write a unit such as `m`, `ft` or `rad`",
                ));
            }
            (1.0, Dim::LENGTH)
        }
    }
}

/// `count:` of a family: a whole number from 1 to [`MAX_FAMILY`], an expression of parameters.
pub(crate) fn count(
    cx: &mut Ctx,
    node: &crate::raw::Yaml,
    path: &str,
    syms: &Symbols,
) -> Option<usize> {
    let e = cx.expr(node, path)?;
    if !cx.check_names(&e, syms, Allowed::Params, &[]) {
        return None;
    }
    let v = match syms.eval(&e.ast, cx.units) {
        Ok(v) => v,
        Err(errs) => {
            for d in errs.0 {
                cx.push(at_path(
                    d.offset(e.offset),
                    path,
                    "a count is a whole number",
                ));
            }
            return None;
        }
    };
    if v.fract().abs() > 0.0 || v < 1.0 || v > MAX_FAMILY as f64 {
        cx.error(
            e.file_span(),
            path,
            format!("a family's count must be a whole number from 1 to {MAX_FAMILY}, found {v}"),
            "write the number of members, such as `count: 10`",
        );
        return None;
    }
    Some(v as usize)
}

/// The SI value of `initial:` or `rate:` (0 when absent).
pub(crate) fn start_value(
    cx: &mut Ctx,
    node: Option<&crate::raw::Yaml>,
    path: &str,
    syms: &Symbols,
    factor: f64,
    dim: Dim,
) -> f64 {
    let Some(node) = node else {
        return 0.0;
    };
    let Some(e) = cx.expr(node, path) else {
        return 0.0;
    };
    if !cx.check_names(&e, syms, Allowed::Params, &[]) {
        return 0.0;
    }
    let v = match syms.eval(&e.ast, cx.units) {
        Ok(v) => v,
        Err(errs) => {
            for d in errs.0 {
                cx.push(at_path(
                    d.offset(e.offset),
                    path,
                    "a start value is a constant of parameters",
                ));
            }
            return 0.0;
        }
    };
    if cx.units == UnitSystem::None {
        return v;
    }
    match cx.dim_of(&e, syms, &|_| None) {
        Some(found) if found.is_dimensionless() => v * factor,
        Some(found) if sulky_units::compatible(found, dim) => v,
        Some(found) => {
            cx.error(
                e.file_span(),
                path,
                format!("`{path}` must be {}, found {}", dim.describe(), found.describe()),
                "write a plain number (in the coordinate's unit) or a quantity of the coordinate's dimension",
            );
            0.0
        }
        None => 0.0,
    }
}

/// Reads every input: an expression of `t` and parameters, or a table
/// ([`crate::tables`]), with its dimension.
pub(crate) fn inputs(
    cx: &mut Ctx,
    fields: &Fields,
    syms: &mut Symbols,
    declared: &[String],
) -> Vec<Input> {
    let mut out = Vec::new();
    let declared: std::collections::HashSet<&String> = declared.iter().collect();
    for (name, _, value) in &fields.entries {
        if !declared.contains(name) {
            continue;
        }
        let path = format!("inputs.{name}");
        if matches!(value.kind, crate::raw::Kind::Map(_)) {
            if let Some((table, dim)) = crate::tables::tabulated(cx, value, name, &path, syms) {
                syms.dims.insert(name.clone(), dim);
                out.push(Input {
                    name: name.clone(),
                    definition: InputDefinition::Table(table),
                    dim,
                });
            }
            continue;
        }
        let Some(expr) = cx.expr(value, &path) else {
            continue;
        };
        if !cx.check_names(&expr, syms, Allowed::Inputs, &[]) {
            continue;
        }
        let Some(dim) = cx.dim_of(&expr, syms, &|_| None) else {
            continue;
        };
        syms.dims.insert(name.clone(), dim);
        syms.trace_units(name, &expr.ast);
        out.push(Input {
            name: name.clone(),
            definition: InputDefinition::Expression(expr),
            dim,
        });
    }
    out
}
