//! `parameters:`: parsing, overrides (`NAME=VALUE`, the command line's `--set`), cycle detection, dependency order, evaluation
//! (once, checked) and dimensions.

use std::collections::HashMap;

use sulky_expr::{AstKind, Span};
use sulky_units::Dim;

use crate::ctx::{Ctx, Fields, at_path};
use crate::model::{Expression, Parameter, UnitSystem};
use crate::names::{Allowed, Symbols};

/// Reads, orders and evaluates the parameters; their values and dimensions go into `syms`.
/// Returns them in dependency order (those with errors left out). An unknown overridden name is
/// reported at `anchor` (the `parameters` key, or the file's start).
pub(crate) fn parameters(
    cx: &mut Ctx,
    fields: &Fields,
    syms: &mut Symbols,
    overrides: &[(String, String)],
    declared: &[String],
    anchor: Span,
) -> Vec<Parameter> {
    let mut exprs: Vec<(String, Expression)> = Vec::new();
    let names: Vec<&str> = declared.iter().map(String::as_str).collect();
    let known: std::collections::HashSet<&str> = names.iter().copied().collect();
    for (name, value) in overrides {
        if !known.contains(name.as_str()) {
            let help = match crate::ctx::did_you_mean(name, names.iter().copied()) {
                Some(s) => format!("did you mean `{s}={value}`?"),
                None => format!("the parameters are {}", crate::ctx::list(&names)),
            };
            cx.error(
                anchor,
                "parameters (overridden)",
                format!("`{name}={value}`: there is no parameter named `{name}`"),
                &help,
            );
        }
    }
    for (name, _, value) in &fields.entries {
        if !known.contains(name.as_str()) {
            continue;
        }
        let path = format!("parameters.{name}");
        let given = overrides.iter().rev().find(|(n, _)| n == name);
        let e = match given {
            Some((_, text)) => {
                let written = written_unit(&value.text);
                override_expr(cx, name, text, value.text_span(), &path, written.as_ref())
            }
            None => cx.expr(value, &path),
        };
        if let Some(e) = e {
            exprs.push((name.clone(), e));
        }
    }
    let mut good: Vec<bool> = exprs
        .iter()
        .map(|(_, e)| cx.check_names(e, syms, Allowed::Params, &[]))
        .collect();
    let index: HashMap<&str, usize> = exprs
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.as_str(), i))
        .collect();
    let deps: Vec<Vec<usize>> = exprs
        .iter()
        .map(|(_, e)| {
            let mut d: Vec<usize> = e
                .ast
                .identifiers()
                .iter()
                .filter_map(|(n, _)| index.get(n).copied())
                .collect();
            d.dedup();
            d
        })
        .collect();
    let order = order_and_report_cycles(cx, &exprs, &deps, &mut good);
    let mut out = Vec::new();
    for i in order {
        let (name, e) = &exprs[i];
        if !good[i] || deps[i].iter().any(|&d| !good[d]) {
            good[i] = false;
            continue;
        }
        let value = match syms.eval(&e.ast, cx.units) {
            Ok(v) => v,
            Err(errs) => {
                for d in errs.0 {
                    cx.push(at_path(
                        d.offset(e.offset),
                        &e.path,
                        "check the parameter values involved",
                    ));
                }
                good[i] = false;
                continue;
            }
        };
        let dim = if cx.units == UnitSystem::Si {
            match cx.dim_of(e, syms, &|_| None) {
                Some(d) => d,
                None => {
                    good[i] = false;
                    continue;
                }
            }
        } else {
            Dim::DIMENSIONLESS
        };
        syms.values.insert(name.clone(), value);
        syms.dims.insert(name.clone(), dim);
        syms.trace_units(name, &e.ast);
        out.push(Parameter {
            name: name.clone(),
            expr: e.clone(),
            value,
            dim,
        });
    }
    out
}

/// The unit a parameter's value is written in and its dimension, when the value is a literal:
/// `4200 [lbf/ft]` gives `lbf/ft`, `0.05` gives no unit (dimensionless); an expression of
/// other parameters gives `None`.
pub(crate) fn written_unit(text: &str) -> Option<(String, Dim)> {
    let ast = sulky_expr::parse(text).ok()?;
    let unit = match &ast.kind {
        AstKind::Quantity { unit, .. } => text.get(unit.span.start..unit.span.end)?.to_string(),
        AstKind::Number(_) => String::new(),
        _ => return None,
    };
    let dim = sulky_units::dimension_of(&ast, &|_| None).ok()?;
    Some((unit, dim))
}

/// The expression of the override `NAME=text`; its diagnostics point at the value it replaces. Under
/// `units: si` a bare number is read in the unit the model writes the parameter in (said in a
/// warning), and a literal of another dimension than the model's value is an error: a value on
/// the command line must mean what the model means.
fn override_expr(
    cx: &mut Ctx,
    name: &str,
    text: &str,
    replaces: Span,
    path: &str,
    written: Option<&(String, Dim)>,
) -> Option<Expression> {
    let path = format!("{path} (overridden)");
    match sulky_expr::parse(text) {
        Ok(ast) => {
            if cx.units == UnitSystem::None && !ast.units().is_empty() {
                cx.error(
                    replaces,
                    &path,
                    "units: none takes plain numbers, not quantities with units",
                    "remove the unit from the value",
                );
                return None;
            }
            let mut text = text.to_string();
            let mut ast = ast;
            if cx.units == UnitSystem::Si
                && let Some((unit, dim)) = written
            {
                if matches!(ast.kind, AstKind::Number(_)) && !unit.is_empty() {
                    let with_unit = format!("{} [{unit}]", text.trim());
                    if let Ok(parsed) = sulky_expr::parse(&with_unit) {
                        cx.warning(
                            replaces,
                            &path,
                            format!(
                                "{name}={}: a number without a unit is read as {with_unit}, the unit the model writes `{name}` in",
                                text.trim()
                            ),
                            &format!("write the unit to say so: \"{name}={with_unit}\""),
                        );
                        text = with_unit;
                        ast = parsed;
                    }
                } else if ast.identifiers().is_empty()
                    && let Ok(found) = sulky_units::dimension_of(&ast, &|_| None)
                    && found != *dim
                {
                    let expected = if unit.is_empty() {
                        "a plain number (dimensionless)".to_string()
                    } else {
                        format!("in [{unit}], dimension {dim}")
                    };
                    cx.error(
                        replaces,
                        &path,
                        format!(
                            "{name}={}: `{name}` is {expected}, but the value has dimension {found}",
                            text.trim()
                        ),
                        &format!(
                            "give `{name}` a value of its own dimension{}",
                            if unit.is_empty() {
                                String::new()
                            } else {
                                format!(", such as \"{name}=1 [{unit}]\"")
                            }
                        ),
                    );
                    return None;
                }
            }
            Some(Expression {
                text,
                ast,
                offset: replaces.start,
                path,
            })
        }
        Err(errs) => {
            for d in errs.0 {
                let message = format!("in the value `{text}` given for `{name}`: {}", d.message);
                cx.push(at_path(
                    sulky_expr::Diagnostic {
                        message,
                        span: replaces,
                        ..d
                    },
                    &path,
                    "fix the value",
                ));
            }
            None
        }
    }
}

/// A dependency order (each after what it uses); each cycle is reported once, as
/// `a → b → a`, and its members are marked bad.
fn order_and_report_cycles(
    cx: &mut Ctx,
    exprs: &[(String, Expression)],
    deps: &[Vec<usize>],
    good: &mut [bool],
) -> Vec<usize> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Active,
        Done,
    }
    let n = exprs.len();
    let mut mark = vec![Mark::New; n];
    let mut order = Vec::with_capacity(n);
    for root in 0..n {
        if mark[root] != Mark::New {
            continue;
        }
        // Iterative depth-first search: (node, next dependency to visit).
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        mark[root] = Mark::Active;
        while let Some(top) = stack.last_mut() {
            let (node, next) = *top;
            top.1 += 1;
            if let Some(&dep) = deps[node].get(next) {
                match mark[dep] {
                    Mark::New => {
                        mark[dep] = Mark::Active;
                        stack.push((dep, 0));
                    }
                    Mark::Active => {
                        let from = stack.iter().position(|&(s, _)| s == dep).unwrap_or(0);
                        let members: Vec<usize> = stack[from..].iter().map(|&(s, _)| s).collect();
                        report_cycle(cx, exprs, &members);
                        for m in members {
                            good[m] = false;
                        }
                    }
                    Mark::Done => {}
                }
            } else {
                mark[node] = Mark::Done;
                order.push(node);
                stack.pop();
            }
        }
    }
    order
}

fn report_cycle(cx: &mut Ctx, exprs: &[(String, Expression)], members: &[usize]) {
    let mut names: Vec<&str> = members.iter().map(|&m| exprs[m].0.as_str()).collect();
    names.push(names[0]);
    let (first_name, e) = &exprs[members[0]];
    let next = names.get(1).copied().unwrap_or(first_name);
    // Point at the use of the next member of the cycle in the first one's definition.
    let span = e
        .ast
        .identifiers()
        .iter()
        .find(|(n, _)| *n == next)
        .map_or(e.file_span(), |(_, s)| s.offset(e.offset));
    let cycle = names.join(" → ");
    cx.error(
        span,
        &e.path,
        format!("parameters depend on each other in a cycle: {cycle}"),
        &format!(
            "give one of {} a value that does not use the others",
            crate::ctx::list(&names[..names.len() - 1])
        ),
    );
}

/// Whether `e` is the literal `0` (the fixed ground, or a matrix entry that needs no units).
pub(crate) fn is_zero_literal(e: &Expression) -> bool {
    matches!(e.ast.kind, AstKind::Number(v) if v.abs() <= 0.0)
}
