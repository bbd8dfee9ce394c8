//! Printing: re-parsable text and LaTeX.
//!
//! The text form is the language itself: `pool.parse(pool.to_text(e))` gives back `e`, the
//! same handle (a property test holds it to that). Numbers print as the shortest decimal that
//! reads back to the same double, or as a fraction `p/q` with a small `q` when the double is
//! exactly the quotient of `p` and `q` (`1/2*m*v^2`). Products print numerator first, then
//! `/` and the factors with negative exponents; sums print `a - b` for negative terms.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use std::fmt::Write;

use crate::eval::leaf_name;
use crate::func::Func;
use crate::pool::{Expr, Node, Pool};

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const SIGNED: u8 = 3;
const POWER: u8 = 4;

/// Writes a double so that it parses back to the same bits.
pub fn format_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        // Debug formatting is the shortest round-trip form, with an exponent for very large
        // and very small magnitudes (`1e-20`), which the grammar reads back.
        format!("{v:?}")
    }
}

/// `v` as `p/q` when a small `q` makes the quotient exact in floating point and the fraction
/// reads better than the decimal: `1/2`, `1/3`, `2/3`, but `0.1` and `1.5` stay decimals.
pub fn as_fraction(v: f64) -> Option<(i64, i64)> {
    if v.fract() == 0.0 || (v.abs() != 0.5 && format_number(v).len() <= 8) {
        return None;
    }
    for q in 2..=64i64 {
        let p = (v * q as f64).round();
        if p.abs() < 1e9 && (p / q as f64).to_bits() == v.to_bits() {
            return Some((p as i64, q));
        }
    }
    None
}

impl Pool {
    /// About how many bytes [`Pool::to_text`] writes for `e`, without writing it (saturating).
    ///
    /// Printing writes a shared subexpression out at every use, so text can grow exponentially
    /// with the sharing in the DAG (high derivatives of nested functions); callers that show
    /// results to people check this first.
    pub fn text_len(&self, e: Expr) -> usize {
        let mut len: crate::hash::FastMap<Expr, usize> = crate::hash::FastMap::default();
        for node in self.topological(&[e]) {
            let sum = |cs: &[Expr]| cs.iter().fold(0usize, |a, c| a.saturating_add(len[c]));
            let n = match self.node(node) {
                Node::Num(v) => format_number(v.value()).len(),
                Node::Pi => 2,
                Node::Time => 1,
                Node::Sym(name, order) => self.name_str(name).len() + order as usize,
                Node::Add(c) => sum(c).saturating_add(3 * c.len()),
                Node::Mul(c) => sum(c).saturating_add(2 * c.len()),
                Node::Pow(b, x) => len[&b].saturating_add(len[&x]).saturating_add(5),
                Node::Call(f, c) => sum(c).saturating_add(f.name().len() + 2 * c.len() + 2),
                Node::Table(id, order, a) => {
                    len[&a].saturating_add(self.table_data(id).label().len() + order as usize + 2)
                }
            };
            len.insert(node, n);
        }
        len[&e]
    }

    /// The expression as text in sulky's expression syntax. See [`Pool::text_len`] for the
    /// size of the text of heavily shared expressions.
    pub fn to_text(&self, e: Expr) -> String {
        let mut out = String::new();
        self.text(e, 0, &mut out);
        out
    }

    fn text(&self, e: Expr, parent: u8, out: &mut String) {
        match self.node(e) {
            Node::Num(n) => {
                let v = n.value();
                let own = if v < 0.0 {
                    SIGNED
                } else if as_fraction(v).is_some() {
                    PRODUCT
                } else {
                    POWER + 1
                };
                self.wrap(own < parent, out, |out| match as_fraction(v) {
                    Some((p, q)) => {
                        let _ = write!(out, "{p}/{q}");
                    }
                    None => out.push_str(&format_number(v)),
                });
            }
            Node::Pi => out.push_str("pi"),
            Node::Time => out.push('t'),
            Node::Sym(n, order) => out.push_str(&leaf_name(self.name_str(n), order)),
            Node::Add(terms) => self.wrap(parent > SUM, out, |out| {
                for (i, &t) in terms.iter().enumerate() {
                    let (c, rest) = self.coefficient_parts(t);
                    if i > 0 {
                        out.push_str(if c < 0.0 { " - " } else { " + " });
                        self.term(c.abs(), rest, t, c < 0.0, out);
                    } else {
                        self.text(t, SUM, out);
                    }
                }
            }),
            Node::Mul(_) => {
                let (c, _) = self.coefficient_parts(e);
                let own = if c < 0.0 { SIGNED } else { PRODUCT };
                self.wrap(parent > own, out, |out| self.product(e, out));
            }
            Node::Pow(b, x) => {
                let (b, x) = (b, x);
                match self.as_num(x) {
                    // A number to a negative power stays a power: `1/0^2` would read back as
                    // `1/0`, since `0^2` folds.
                    Some(_) if self.as_num(b).is_some() => self.wrap(parent > POWER, out, |out| {
                        self.text(b, POWER + 1, out);
                        out.push('^');
                        self.text(x, POWER, out);
                    }),
                    Some(p) if p < 0.0 => self.wrap(parent > PRODUCT, out, |out| {
                        out.push_str("1/");
                        self.positive_power(b, -p, POWER, out);
                    }),
                    Some(p) => self.positive_power(b, p, parent, out),
                    None => self.wrap(parent > POWER, out, |out| {
                        self.text(b, POWER + 1, out);
                        out.push('^');
                        self.exponent(x, out);
                    }),
                }
            }
            Node::Call(f, args) => {
                out.push_str(f.name());
                out.push('(');
                for (i, &a) in args.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    self.text(a, 0, out);
                }
                out.push(')');
            }
            Node::Table(id, order, a) => {
                out.push_str(&leaf_name(self.table_data(id).label(), order));
                out.push('(');
                self.text(a, 0, out);
                out.push(')');
            }
        }
    }

    /// An exponent. `^` is right-associative and binds tighter than a sign, so `a^b^c` and
    /// `a^-b^c` need no parentheses; keeping them out keeps printed towers as shallow as the
    /// input (the parser limits depth).
    fn exponent(&self, x: Expr, out: &mut String) {
        match self.node(x) {
            Node::Pow(..) => self.text(x, POWER, out),
            Node::Mul(f) if f.len() == 2 && self.is_num(f[0], -1.0) && self.tight(f[1]) => {
                out.push('-');
                self.text(f[1], POWER, out);
            }
            _ => self.text(x, POWER + 1, out),
        }
    }

    /// Whether `e` prints as an atom or a power (binds at least as tightly as `^`).
    fn tight(&self, e: Expr) -> bool {
        match self.node(e) {
            Node::Sym(..) | Node::Pi | Node::Time | Node::Call(..) => true,
            Node::Num(n) => n.value() >= 0.0 && as_fraction(n.value()).is_none(),
            Node::Pow(b, x) => {
                !(self.as_num(x).is_some_and(|p| p < 0.0 || p == 0.5) && self.as_num(b).is_none())
            }
            _ => false,
        }
    }

    /// The numeric coefficient of a term without interning anything: `3*x*y` → 3.
    fn coefficient_parts(&self, e: Expr) -> (f64, Option<&[Expr]>) {
        match self.node(e) {
            Node::Num(n) => (n.value(), None),
            Node::Mul(f) => match self.node(f[0]) {
                Node::Num(n) => (n.value(), Some(&f[1..])),
                _ => (1.0, Some(f)),
            },
            _ => (1.0, None),
        }
    }

    /// A later term of a sum, printed with its coefficient's magnitude `c`.
    fn term(&self, c: f64, rest: Option<&[Expr]>, whole: Expr, negative: bool, out: &mut String) {
        if !negative {
            self.text(whole, SUM + 1, out);
            return;
        }
        match rest {
            None => self.text_num(c, SUM + 1, out),
            Some(factors) => self.factors(c, factors, out),
        }
    }

    fn text_num(&self, v: f64, parent: u8, out: &mut String) {
        match as_fraction(v) {
            Some((p, q)) if parent <= PRODUCT => {
                let _ = write!(out, "{p}/{q}");
            }
            Some((p, q)) => {
                let _ = write!(out, "({p}/{q})");
            }
            None => out.push_str(&format_number(v)),
        }
    }

    fn product(&self, e: Expr, out: &mut String) {
        let Node::Mul(factors) = self.node(e) else {
            return;
        };
        match self.node(factors[0]) {
            Node::Num(n) => {
                let c = n.value();
                if c < 0.0 {
                    out.push('-');
                    // `-(a + b)/x` would read back as `((-a - b))/x`: the sign must cover the
                    // whole product when it would otherwise stand on a sum.
                    let leads_with_sum = c == -1.0
                        && factors[1..]
                            .iter()
                            .find(|&&f| !matches!(self.node(f), Node::Pow(_, x) if self.as_num(x).is_some_and(|p| p < 0.0)))
                            .is_some_and(|&f| matches!(self.node(f), Node::Add(_)));
                    if leads_with_sum {
                        out.push('(');
                        self.factors(1.0, &factors[1..], out);
                        out.push(')');
                        return;
                    }
                }
                self.factors(c.abs(), &factors[1..], out);
            }
            _ => self.factors(1.0, factors, out),
        }
    }

    /// `c * factors`, numerator then denominator, `c` positive.
    fn factors(&self, c: f64, factors: &[Expr], out: &mut String) {
        let mut numerator: Vec<(Expr, Option<f64>)> = Vec::new();
        let mut denominator: Vec<(Expr, f64)> = Vec::new();
        for &f in factors {
            match self.node(f) {
                Node::Pow(b, x) => match self.as_num(x) {
                    Some(p) if p < 0.0 && self.as_num(b).is_none() => denominator.push((b, -p)),
                    _ => numerator.push((f, None)),
                },
                _ => numerator.push((f, None)),
            }
        }
        let mut first = true;
        let one = c.to_bits() == 1.0f64.to_bits();
        if !one || numerator.is_empty() {
            self.text_num(c, PRODUCT, out);
            first = false;
        }
        for (f, _) in numerator {
            if !first {
                out.push('*');
            }
            first = false;
            self.text(f, PRODUCT + 1, out);
        }
        for (b, p) in denominator {
            out.push('/');
            self.positive_power(b, p, POWER, out);
        }
    }

    /// `b ^ p` for `p > 0`, with `p = 1/2` as `sqrt(b)`.
    fn positive_power(&self, b: Expr, p: f64, parent: u8, out: &mut String) {
        if p == 1.0 {
            self.text(b, parent.max(PRODUCT + 1), out);
        } else if p == 0.5 {
            out.push_str("sqrt(");
            self.text(b, 0, out);
            out.push(')');
        } else {
            self.wrap(parent > POWER, out, |out| {
                self.text(b, POWER + 1, out);
                out.push('^');
                self.text_num(p, POWER + 1, out);
            });
        }
    }

    fn wrap(&self, parens: bool, out: &mut String, body: impl FnOnce(&mut String)) {
        if parens {
            out.push('(');
        }
        body(out);
        if parens {
            out.push(')');
        }
    }

    /// The expression as LaTeX: `\frac`, `\dot{x}` / `\ddot{x}` for derivatives, Greek letters
    /// for Greek names, `x_{3}` for `x[3]`.
    pub fn to_latex(&self, e: Expr) -> String {
        let mut out = String::new();
        self.latex(e, 0, &mut out);
        out
    }

    fn latex(&self, e: Expr, parent: u8, out: &mut String) {
        match self.node(e) {
            Node::Num(n) => {
                let v = n.value();
                let body = |out: &mut String| match as_fraction(v.abs()) {
                    Some((p, q)) => {
                        let _ = write!(out, "\\frac{{{p}}}{{{q}}}");
                    }
                    None => out.push_str(&latex_number(v.abs())),
                };
                self.latex_wrap(v < 0.0 && parent > SUM, out, |out| {
                    if v < 0.0 {
                        out.push('-');
                    }
                    body(out);
                });
            }
            Node::Pi => out.push_str("\\pi"),
            Node::Time => out.push('t'),
            Node::Sym(n, order) => out.push_str(&latex_symbol(self.name_str(n), order)),
            Node::Add(terms) => self.latex_wrap(parent > SUM, out, |out| {
                for (i, &t) in terms.iter().enumerate() {
                    let (c, rest) = self.coefficient_parts(t);
                    if i > 0 {
                        out.push_str(if c < 0.0 { " - " } else { " + " });
                    } else if c < 0.0 {
                        out.push('-');
                    }
                    match rest {
                        None if self.as_num(t).is_some() => self.latex_factors(c.abs(), &[], out),
                        None => self.latex(t, SUM + 1, out),
                        Some(f) => self.latex_factors(c.abs(), f, out),
                    }
                }
            }),
            Node::Mul(factors) => {
                let (c, rest) = self.coefficient_parts(e);
                self.latex_wrap(parent > PRODUCT || (c < 0.0 && parent > SUM), out, |out| {
                    if c < 0.0 {
                        out.push('-');
                    }
                    self.latex_factors(c.abs(), rest.unwrap_or(factors), out);
                });
            }
            Node::Pow(b, x) => {
                let (b, x) = (b, x);
                match self.as_num(x) {
                    Some(p) if p < 0.0 => {
                        out.push_str("\\frac{1}{");
                        self.latex_power(b, -p, out);
                        out.push('}');
                    }
                    Some(p) => self.latex_power(b, p, out),
                    None => {
                        // A fraction or a negative number as a base needs parentheses.
                        let bare = self
                            .as_num(b)
                            .is_none_or(|v| v >= 0.0 && as_fraction(v).is_none());
                        self.latex_wrap(!bare, out, |out| self.latex(b, POWER + 1, out));
                        out.push_str("^{");
                        self.latex(x, 0, out);
                        out.push('}');
                    }
                }
            }
            Node::Call(f, args) => {
                let name = match f {
                    Func::Sin
                    | Func::Cos
                    | Func::Tan
                    | Func::Sinh
                    | Func::Cosh
                    | Func::Tanh
                    | Func::Exp
                    | Func::Log
                    | Func::Min
                    | Func::Max => format!("\\{}", f.name()),
                    Func::Asin => "\\arcsin".into(),
                    Func::Acos => "\\arccos".into(),
                    Func::Atan | Func::Atan2 => "\\arctan".into(),
                    Func::Abs => {
                        out.push_str("\\left|");
                        self.latex(args[0], 0, out);
                        out.push_str("\\right|");
                        return;
                    }
                    Func::Sign => "\\operatorname{sign}".into(),
                    Func::Sqrt => {
                        out.push_str("\\sqrt{");
                        self.latex(args[0], 0, out);
                        out.push('}');
                        return;
                    }
                };
                out.push_str(&name);
                out.push_str("\\left(");
                for (i, &a) in args.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    self.latex(a, 0, out);
                }
                out.push_str("\\right)");
            }
            Node::Table(id, order, a) => {
                let label = self.table_data(id).label().replace('_', "\\_");
                let _ = write!(
                    out,
                    "\\operatorname{{{label}}}{}\\left(",
                    "'".repeat(order as usize)
                );
                self.latex(a, 0, out);
                out.push_str("\\right)");
            }
        }
    }

    fn latex_factors(&self, c: f64, factors: &[Expr], out: &mut String) {
        let mut numerator: Vec<Expr> = Vec::new();
        let mut denominator: Vec<(Expr, f64)> = Vec::new();
        for &f in factors {
            match self.node(f) {
                Node::Pow(b, x) if self.as_num(x).is_some_and(|p| p < 0.0) => {
                    denominator.push((b, -self.as_num(x).unwrap_or(1.0)));
                }
                _ => numerator.push(f),
            }
        }
        let (cp, cq) = match as_fraction(c) {
            Some((p, q)) => (latex_number(p as f64), Some(latex_number(q as f64))),
            None => (latex_number(c), None),
        };
        let c_is_one = c.to_bits() == 1.0f64.to_bits();
        let write_numerator = |out: &mut String| {
            let mut first = true;
            if (!c_is_one && cp != "1") || numerator.is_empty() {
                out.push_str(&cp);
                first = false;
            }
            for &f in &numerator {
                if !first {
                    out.push_str(if self.as_num(f).is_some() {
                        " \\cdot "
                    } else {
                        " "
                    });
                }
                first = false;
                self.latex(f, PRODUCT + 1, out);
            }
        };
        if denominator.is_empty() && cq.is_none() {
            write_numerator(out);
            return;
        }
        if denominator.is_empty() && !numerator.is_empty() {
            // ½ m v² reads better than (m v²)/2.
            let _ = write!(out, "\\frac{{{cp}}}{{{}}} ", cq.as_deref().unwrap_or("1"));
            for (i, &f) in numerator.iter().enumerate() {
                if i > 0 {
                    out.push(' ');
                }
                self.latex(f, PRODUCT + 1, out);
            }
            return;
        }
        out.push_str("\\frac{");
        write_numerator(out);
        out.push_str("}{");
        let mut first = true;
        if let Some(q) = &cq {
            out.push_str(q);
            first = false;
        }
        for (b, p) in denominator {
            if !first {
                out.push(' ');
            }
            first = false;
            self.latex_power(b, p, out);
        }
        out.push('}');
    }

    fn latex_power(&self, b: Expr, p: f64, out: &mut String) {
        if p == 1.0 {
            self.latex(b, PRODUCT + 1, out);
        } else if p == 0.5 {
            out.push_str("\\sqrt{");
            self.latex(b, 0, out);
            out.push('}');
        } else {
            self.latex(b, POWER + 1, out);
            out.push_str("^{");
            match as_fraction(p) {
                Some((n, d)) => {
                    let _ = write!(out, "{n}/{d}");
                }
                None => out.push_str(&latex_number(p)),
            }
            out.push('}');
        }
    }

    fn latex_wrap(&self, parens: bool, out: &mut String, body: impl FnOnce(&mut String)) {
        if parens {
            out.push_str("\\left(");
        }
        body(out);
        if parens {
            out.push_str("\\right)");
        }
    }
}

fn latex_number(v: f64) -> String {
    let s = format_number(v);
    match s.split_once('e') {
        Some((m, e)) => format!("{m} \\cdot 10^{{{e}}}"),
        None => s,
    }
}

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "omicron", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "varphi",
];

/// A symbol name in LaTeX: Greek letters by name, a trailing number or index as a subscript,
/// derivatives as dots (up to two) or primes.
fn latex_symbol(name: &str, order: u8) -> String {
    let (stem, sub) = match name.split_once('[') {
        Some((s, rest)) => (s, Some(rest.trim_end_matches(']').to_string())),
        None => {
            let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            if digits > 0 && digits < name.len() {
                (
                    &name[..name.len() - digits],
                    Some(name[name.len() - digits..].to_string()),
                )
            } else {
                (name, None)
            }
        }
    };
    let (stem, sub) = match stem.split_once('_') {
        Some((s, rest)) if sub.is_none() && !s.is_empty() => (s, Some(rest.to_string())),
        _ => (stem, sub),
    };
    let lower = stem.to_ascii_lowercase();
    let base = if GREEK.contains(&lower.as_str()) {
        let mut g = String::from("\\");
        g.push_str(stem);
        g
    } else if stem.chars().count() == 1 {
        stem.to_string()
    } else {
        format!("\\mathrm{{{}}}", stem.replace('_', "\\_"))
    };
    let mut s = match order {
        0 => base,
        1 => format!("\\dot{{{base}}}"),
        2 => format!("\\ddot{{{base}}}"),
        n => format!("{base}^{{({n})}}"),
    };
    if let Some(sub) = sub {
        let _ = write!(s, "_{{{sub}}}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scope;

    fn show(src: &str) -> String {
        let mut p = Pool::new();
        let e = p.parse(src, &Scope::default()).unwrap();
        p.to_text(e)
    }

    #[test]
    fn prints_readably() {
        assert_eq!(show("1/2*m*x'^2"), "1/2*m*x'^2");
        assert_eq!(show("k*(R*theta - x1)^2/2"), "1/2*k*(R*theta - x1)^2");
        assert_eq!(show("a - 2*b"), "a - 2*b");
        assert_eq!(show("-(a - b)"), "-a + b");
        assert_eq!(show("x/(a*b)"), "x/a/b");
        assert_eq!(show("1/sqrt(x)"), "1/sqrt(x)");
        assert_eq!(show("(-2)^x"), "(-2)^x");
        assert_eq!(show("x^(a+1)"), "x^(a + 1)");
        assert_eq!(show("-X*sin(w*t)"), "-X*sin(w*t)");
        assert_eq!(show("0.1*x + 1e-20"), "0.1*x + 1e-20");
    }

    #[test]
    fn latex_forms() {
        let mut p = Pool::new();
        let e = p
            .parse("1/2*m*theta'^2 + k*x[3]/m", &Scope::default())
            .unwrap();
        assert_eq!(
            p.to_latex(e),
            "\\frac{k x_{3}}{m} + \\frac{1}{2} m \\dot{\\theta}^{2}"
        );
        assert_eq!(latex_symbol("x2", 2), "\\ddot{x}_{2}");
        assert_eq!(latex_symbol("Omega", 0), "\\Omega");
    }
}
