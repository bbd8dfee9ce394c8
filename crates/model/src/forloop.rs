//! `for: i in 1..N` on a component: the loop, and the substitution of the loop variable.

use sulky_expr::{Ast, AstKind, Span};

use crate::ctx::{Ctx, at_path};
use crate::model::Expression;
use crate::names::{Allowed, Symbols, is_identifier, is_reserved};
use crate::raw::Yaml;

/// The most members one `for` loop may produce.
pub const MAX_ITERATIONS: usize = 1_000_000;

/// A parsed `for:` clause.
pub(crate) struct Loop {
    /// The loop variable.
    pub var: String,
    /// Its values, in order (an inclusive range).
    pub values: Vec<i64>,
}

/// Reads `for: i in a..b` (bounds are expressions of parameters, both included).
pub(crate) fn parse_loop(cx: &mut Ctx, node: &Yaml, path: &str, syms: &Symbols) -> Option<Loop> {
    const HELP: &str = "write `for: i in 1..N`, with bounds that are whole numbers or parameters";
    let text = cx.text(node, path, "a loop such as `i in 1..N`")?;
    let base = node.text_offset + (node.text.len() - node.text.trim_start().len());
    let whole = Span::new(base, base + text.len());
    let Some((var, range)) = text.split_once(" in ") else {
        cx.error(whole, path, format!("cannot read the loop `{text}`"), HELP);
        return None;
    };
    let var = var.trim();
    if !is_identifier(var) || is_reserved(var) || syms.kinds.contains_key(var) {
        cx.error(
            Span::new(base, base + var.len().max(1)),
            path,
            format!("`{var}` cannot be a loop variable"),
            "use a short new name such as `i` that is not reserved or declared elsewhere",
        );
        return None;
    }
    let range_at = base + text.len() - range.len();
    let Some((lo, hi)) = range.split_once("..") else {
        cx.error(
            Span::new(range_at, whole.end),
            path,
            format!("cannot read the range `{}`", range.trim()),
            HELP,
        );
        return None;
    };
    let lo_at = range_at;
    let hi_at = range_at + lo.len() + 2;
    let lo = bound(cx, lo, lo_at, path, syms);
    let hi = bound(cx, hi, hi_at, path, syms);
    let (lo, hi) = (lo?, hi?);
    let n = if hi >= lo { (hi - lo) as usize + 1 } else { 0 };
    if n == 0 || n > MAX_ITERATIONS {
        cx.error(
            Span::new(range_at, whole.end),
            path,
            format!("the loop runs over {lo}..{hi}, which has {n} members"),
            &format!("the upper bound must be at least the lower one, and a loop has at most {MAX_ITERATIONS} members"),
        );
        return None;
    }
    Some(Loop {
        var: var.to_string(),
        values: (lo..=hi).collect(),
    })
}

fn bound(cx: &mut Ctx, text: &str, at: usize, path: &str, syms: &Symbols) -> Option<i64> {
    let lead = text.len() - text.trim_start().len();
    let e = cx.expr_text(text.trim(), at + lead, path)?;
    if !cx.check_names(&e, syms, Allowed::Params, &[]) {
        return None;
    }
    match syms.eval(&e.ast, cx.units) {
        Ok(v) if v.fract().abs() <= 0.0 && v.abs() < 1e15 => Some(v as i64),
        Ok(v) => {
            cx.error(
                e.file_span(),
                path,
                format!("a loop bound must be a whole number, found {v}"),
                "use whole numbers or parameters that are whole numbers",
            );
            None
        }
        Err(errs) => {
            for d in errs.0 {
                cx.push(at_path(
                    d.offset(e.offset),
                    path,
                    "loop bounds are constants of parameters",
                ));
            }
            None
        }
    }
}

/// `ast` with every plain use of `var` replaced by the number `value` (same span).
pub(crate) fn substitute(ast: &Ast, var: &str, value: f64) -> Ast {
    let kind = match &ast.kind {
        AstKind::Ident { name, index: None } if name == var => AstKind::Number(value),
        AstKind::Ident { name, index } => AstKind::Ident {
            name: name.clone(),
            index: index.as_ref().map(|i| Box::new(substitute(i, var, value))),
        },
        AstKind::Sum(terms) => AstKind::Sum(
            terms
                .iter()
                .map(|(s, a)| (*s, substitute(a, var, value)))
                .collect(),
        ),
        AstKind::Product(fs) => AstKind::Product(
            fs.iter()
                .map(|(f, a)| (*f, substitute(a, var, value)))
                .collect(),
        ),
        AstKind::Pow(a, b) => AstKind::Pow(
            Box::new(substitute(a, var, value)),
            Box::new(substitute(b, var, value)),
        ),
        AstKind::Neg(a) => AstKind::Neg(Box::new(substitute(a, var, value))),
        AstKind::Der { operand, order } => AstKind::Der {
            operand: Box::new(substitute(operand, var, value)),
            order: *order,
        },
        AstKind::Call { func, args } => AstKind::Call {
            func: *func,
            args: args.iter().map(|a| substitute(a, var, value)).collect(),
        },
        other => other.clone(),
    };
    Ast::new(kind, ast.span)
}

/// The member of `e` for one value of the loop (or `e` itself outside loops).
pub(crate) fn member(e: &Expression, lp: Option<(&str, i64)>) -> Expression {
    match lp {
        None => e.clone(),
        // Field by field: `..e.clone()` would copy the syntax tree only to drop it.
        Some((var, v)) => Expression {
            text: e.text.clone(),
            ast: substitute(&e.ast, var, v as f64),
            offset: e.offset,
            path: e.path.clone(),
        },
    }
}
