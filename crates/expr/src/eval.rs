//! Checked evaluation: of the syntax tree (with spans, for parameters and for diagnostics) and
//! of the DAG (naming the offending node). Neither ever returns a silent NaN: an operation
//! that leaves the real domain, divides by zero or overflows is an error.
//!
//! The syntax-tree evaluator computes exactly what the user wrote, operation by operation,
//! without any rewriting; tests use it as the reference that simplification and compilation
//! must agree with.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use crate::hash::SmallMap;

use crate::ast::{Ast, AstKind, Factor, Sign, UnitResolver};
use crate::diag::{Diagnostic, Diagnostics};
use crate::func::Func;
use crate::pool::{Expr, Leaf, Node, Pool};

/// `b ^ e` as every evaluator in sulky computes it: squares, reciprocals, square roots and
/// small integer powers by their exact or faster special forms, `powf` otherwise.
#[inline]
pub fn power(b: f64, e: f64) -> f64 {
    if e == 2.0 {
        b * b
    } else if e == -1.0 {
        1.0 / b
    } else if e == 0.5 {
        b.sqrt()
    } else if e.fract() == 0.0 && e.abs() <= 1024.0 {
        b.powi(e as i32)
    } else {
        b.powf(e)
    }
}

/// Why `b ^ e` has no finite real value, or `None`.
pub fn power_domain_error(b: f64, e: f64) -> Option<String> {
    if b < 0.0 && e.fract() != 0.0 {
        Some(format!("a negative number to a fractional power ({b}^{e})"))
    } else if b == 0.0 && e < 0.0 {
        Some(format!("division by zero (0^{e})"))
    } else {
        None
    }
}

/// The name a leaf is looked up by when evaluating: `x`, `x[3]`, `x'`, `t`.
pub fn leaf_name(name: &str, order: u8) -> String {
    let mut s = name.to_string();
    for _ in 0..order {
        s.push('\'');
    }
    s
}

impl Ast {
    /// Evaluates the tree, looking names up with `lookup` (called with `x`, `x[3]`, `x'` or
    /// `t`) and converting unit literals with `units`. Every operation is checked: the error
    /// points at the sub-expression that divided by zero, left a function's domain or
    /// overflowed, with the values involved.
    ///
    /// ```
    /// use sulky_expr::{parse, NoUnits};
    /// let ast = parse("sqrt(k/m)").unwrap();
    /// let v = ast.eval(&|n| match n { "k" => Some(4.0), "m" => Some(1.0), _ => None }, &NoUnits);
    /// assert_eq!(v.unwrap(), 2.0);
    /// let bad = ast.eval(&|n| match n { "k" => Some(-4.0), "m" => Some(1.0), _ => None }, &NoUnits);
    /// assert!(bad.unwrap_err().0[0].message.contains("sqrt of a negative"));
    /// ```
    pub fn eval(
        &self,
        lookup: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
    ) -> Result<f64, Diagnostics> {
        eval_ast(self, lookup, units).map_err(Diagnostics::from)
    }
}

fn finite(v: f64, ast: &Ast, what: &str) -> Result<f64, Diagnostic> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(
            Diagnostic::error(format!("{what} overflows to {v}"), ast.span)
                .with_help("check the magnitudes of the values involved"),
        )
    }
}

fn eval_ast(
    ast: &Ast,
    lookup: &dyn Fn(&str) -> Option<f64>,
    units: &dyn UnitResolver,
) -> Result<f64, Diagnostic> {
    let ev = |a: &Ast| eval_ast(a, lookup, units);
    match &ast.kind {
        AstKind::Number(v) => Ok(*v),
        AstKind::Pi => Ok(std::f64::consts::PI),
        AstKind::Time => lookup("t").ok_or_else(|| {
            Diagnostic::error("the time `t` has no value here", ast.span)
                .with_help("parameters are constants: they cannot depend on t")
        }),
        AstKind::Quantity { value, unit } => {
            let factor = units.si_factor(unit)?;
            finite(value * factor, ast, "the quantity")
        }
        AstKind::Ident { .. } => {
            let name = ident_name(ast, lookup, units)?;
            lookup(&name).ok_or_else(|| unknown(&name, ast))
        }
        AstKind::Der { operand, order } => match &operand.kind {
            AstKind::Ident { .. } => {
                let name = leaf_name(&ident_name(operand, lookup, units)?, *order);
                lookup(&name).ok_or_else(|| unknown(&name, ast))
            }
            _ => Err(Diagnostic::error(
                "the time derivative of an expression cannot be evaluated here",
                ast.span,
            )
            .with_help("differentiate it symbolically first")),
        },
        AstKind::Neg(a) => Ok(-ev(a)?),
        AstKind::Sum(terms) => {
            let mut total = 0.0;
            for (sign, term) in terms {
                let v = ev(term)?;
                total += if *sign == Sign::Minus { -v } else { v };
            }
            finite(total, ast, "the sum")
        }
        AstKind::Product(factors) => {
            let mut total = 1.0;
            for (f, factor) in factors {
                let v = ev(factor)?;
                if *f == Factor::Over {
                    if v == 0.0 {
                        let what = if total == 0.0 {
                            "0/0 is undefined"
                        } else {
                            "division by zero"
                        };
                        return Err(Diagnostic::error(what, factor.span)
                            .with_label("this divisor is 0")
                            .with_help("check the parameter values that enter the divisor"));
                    }
                    total /= v;
                } else {
                    total *= v;
                }
            }
            finite(total, ast, "the product")
        }
        AstKind::Pow(a, b) => {
            let (x, y) = (ev(a)?, ev(b)?);
            if let Some(why) = power_domain_error(x, y) {
                return Err(
                    Diagnostic::error(why, ast.span).with_help("the power has no real value")
                );
            }
            finite(power(x, y), ast, "the power")
        }
        AstKind::Call { func, args } => {
            let a = ev(&args[0])?;
            let b = match args.get(1) {
                Some(arg) => ev(arg)?,
                None => 0.0,
            };
            if let Some(why) = func.domain_error(a, b) {
                return Err(Diagnostic::error(why, ast.span).with_help(domain_help(*func)));
            }
            finite(func.apply(a, b), ast, &format!("`{}`", func.name()))
        }
    }
}

fn domain_help(func: Func) -> &'static str {
    match func {
        Func::Log => "log is defined for positive arguments only",
        Func::Sqrt => {
            "sqrt is defined for non-negative arguments only; check the sign of the parameters"
        }
        Func::Asin | Func::Acos => "the argument must lie in [-1, 1]",
        _ => "the argument is outside the function's domain",
    }
}

fn unknown(name: &str, ast: &Ast) -> Diagnostic {
    Diagnostic::error(format!("`{name}` has no value here"), ast.span)
        .with_help(format!("give `{name}` a value"))
}

/// The lookup name of an identifier: `x`, or `x[3]` once its index is evaluated.
pub(crate) fn ident_name(
    ast: &Ast,
    lookup: &dyn Fn(&str) -> Option<f64>,
    units: &dyn UnitResolver,
) -> Result<String, Diagnostic> {
    let AstKind::Ident { name, index } = &ast.kind else {
        return Err(Diagnostic::error("expected a name", ast.span));
    };
    match index {
        None => Ok(name.clone()),
        Some(index) => {
            let i = eval_ast(index, lookup, units)?;
            if i.fract() != 0.0 || i.abs() > 1e15 {
                return Err(Diagnostic::error(
                    format!("index must be an integer, found {i}"),
                    index.span,
                )
                .with_help("indices count members of a family: 1, 2, 3, ..."));
            }
            Ok(format!("{name}[{}]", i as i64))
        }
    }
}

/// An operation of the DAG that has no finite value at the given point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct EvalError {
    /// The node that failed (print it with [`Pool::to_text`](crate::Pool::to_text)).
    pub node: Expr,
    /// What went wrong, with the values.
    pub message: String,
}

impl Pool {
    /// Evaluates `e` with the leaf values from `lookup`. Shared subexpressions are computed
    /// once. Every operation is checked; the error names the first node without a finite value.
    pub fn eval(&self, e: Expr, lookup: &dyn Fn(Leaf) -> Option<f64>) -> Result<f64, EvalError> {
        let mut values: SmallMap<Expr, f64> = SmallMap::default();
        if self.is_atom(e) {
            // A parameter or a number, as most matrix entries are: no order to find.
            return self.eval_node(e, &values, lookup);
        }
        let mut last = f64::NAN;
        for node in self.topological(&[e]) {
            last = self.eval_node(node, &values, lookup)?;
            values.insert_new(node, last);
        }
        // The order ends with `e` itself.
        Ok(last)
    }

    fn eval_node(
        &self,
        e: Expr,
        values: &SmallMap<Expr, f64>,
        lookup: &dyn Fn(Leaf) -> Option<f64>,
    ) -> Result<f64, EvalError> {
        let fail = |message: String| EvalError { node: e, message };
        // `topological` lists children before their parents, so each has its value.
        let v = |c: &Expr| {
            values
                .get(*c)
                .expect("a child is ordered before its parent")
        };
        let out = match self.node(e) {
            Node::Num(n) => n.value(),
            Node::Pi => std::f64::consts::PI,
            Node::Time => {
                lookup(Leaf::Time).ok_or_else(|| fail("the time `t` has no value".into()))?
            }
            Node::Sym(n, order) => lookup(Leaf::Sym(n, order)).ok_or_else(|| {
                fail(format!(
                    "`{}` has no value",
                    leaf_name(self.name_str(n), order)
                ))
            })?,
            Node::Add(c) => c.iter().map(v).sum(),
            Node::Mul(c) => c.iter().map(v).product(),
            Node::Pow(a, b) => {
                let (x, y) = (v(&a), v(&b));
                if let Some(why) = power_domain_error(x, y) {
                    return Err(fail(why));
                }
                power(x, y)
            }
            Node::Call(f, c) => {
                let a = v(&c[0]);
                let b = c.get(1).map_or(0.0, v);
                if let Some(why) = f.domain_error(a, b) {
                    return Err(fail(why));
                }
                f.apply(a, b)
            }
            Node::Table(id, order, a) => {
                let (x, table) = (v(&a), self.table_data(id));
                if !table.covers(x) {
                    return Err(fail(crate::table::outside(table, x)));
                }
                table.eval(x, order)
            }
        };
        if out.is_finite() {
            Ok(out)
        } else {
            Err(fail(format!("the value overflows to {out}")))
        }
    }
}
