//! Names: which are reserved, what each declared name is, and the check that every identifier
//! of an expression is known where it is used (with a "did you mean").

use std::collections::HashMap;

use sulky_expr::{Ast, AstKind, Func, Span};
use sulky_units::{Dim, SiUnits};

use crate::ctx::Ctx;
use crate::model::{Expression, UnitSystem};

/// Names that mean something in every expression and cannot be declared.
pub(crate) fn is_reserved(name: &str) -> bool {
    matches!(name, "t" | "pi" | "der" | "stretch") || Func::from_name(name).is_some()
}

/// Whether `name` is a plain identifier: a letter or `_`, then letters, digits and `_`.
pub(crate) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `num / den^power`, or `None` when an exponent would overflow (only hostile units such as
/// `m^1000000000` get there; the check that needs it is then skipped).
pub(crate) fn over(num: Dim, den: Dim, power: i32) -> Option<Dim> {
    num.checked_div(den.checked_powi(power)?)
}

/// What a declared name is.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Sym {
    /// A parameter (its value is known once parameters are evaluated).
    Param,
    /// A single coordinate.
    Coord,
    /// A family of coordinates `x[1]..x[count]`.
    Family(usize),
    /// An input.
    Input,
}

/// Where a name may be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Allowed {
    /// Parameters only (parameter definitions, initial values, loop bounds, counts).
    Params,
    /// Parameters and `t` (inputs).
    Inputs,
    /// Everything: coordinates, inputs, parameters, `t` (components and formulations).
    Model,
}

/// Every declared name, with its kind, dimension and (for parameters) value.
#[derive(Default)]
pub(crate) struct Symbols {
    pub kinds: HashMap<String, Sym>,
    pub dims: HashMap<String, Dim>,
    pub values: HashMap<String, f64>,
    /// The unit names a parameter's or input's definition was written with, traced through
    /// the parameters it uses (so `F` defined as `3 [lb]` still gets the `lbf` hint).
    pub units: HashMap<String, Vec<String>>,
    /// Names in declaration order (for suggestions).
    pub order: Vec<String>,
}

impl Symbols {
    /// Declares `name`.
    pub fn declare(&mut self, name: &str, sym: Sym) {
        self.kinds.insert(name.to_string(), sym);
        self.order.push(name.to_string());
    }

    /// The value of a parameter (or extra name such as a loop variable), for evaluation.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.values.get(name).copied()
    }

    fn usable(&self, name: &str, allowed: Allowed) -> bool {
        matches!(
            (self.kinds.get(name), allowed),
            (Some(Sym::Param), _) | (Some(_), Allowed::Model)
        )
    }

    /// Evaluates a constant expression of parameters (SI under `units: si`).
    pub fn eval(&self, ast: &Ast, units: UnitSystem) -> Result<f64, sulky_expr::Diagnostics> {
        let lookup = |n: &str| self.value(n);
        match units {
            UnitSystem::Si => ast.eval(&lookup, &SiUnits),
            UnitSystem::None => ast.eval(&lookup, &sulky_expr::NoUnits),
        }
    }

    /// Whether `ast` uses only parameters (no coordinates, inputs, time or derivatives).
    pub fn is_constant(&self, ast: &Ast) -> bool {
        let mut constant = true;
        ast.walk(&mut |node| match &node.kind {
            AstKind::Time | AstKind::Der { .. } => constant = false,
            AstKind::Ident { name, .. } if !matches!(self.kinds.get(name), Some(Sym::Param)) => {
                constant = false;
            }
            _ => {}
        });
        constant
    }

    /// Whether every declared name in `ast` has a dimension (and, for parameters, a value):
    /// false when one of them failed validation, which has been reported already, so checks
    /// that need them are skipped rather than repeated as a cascade.
    pub fn resolved(&self, ast: &Ast) -> bool {
        ast.identifiers()
            .iter()
            .all(|(n, _)| match self.kinds.get(*n) {
                None => true,
                Some(Sym::Param) => self.values.contains_key(*n) && self.dims.contains_key(*n),
                Some(_) => self.dims.contains_key(*n),
            })
    }

    /// Records the units `ast` is written with, and those behind the names it uses, for `name`.
    pub fn trace_units(&mut self, name: &str, ast: &Ast) {
        let list = self.units_behind(ast);
        self.units.insert(name.to_string(), list);
    }

    /// The unit names written in `ast` and in the definitions of the names it uses.
    pub fn units_behind(&self, ast: &Ast) -> Vec<String> {
        let mut list: Vec<String> = ast
            .units()
            .iter()
            .flat_map(|u| &u.factors)
            .map(|f| f.name.clone())
            .collect();
        for (n, _) in ast.identifiers() {
            if let Some(more) = self.units.get(n) {
                list.extend(more.iter().cloned());
            }
        }
        list.sort();
        list.dedup();
        list
    }

    /// The dimension of a name as dimensional analysis asks for it (`x` for `x[i]`).
    pub fn dim(&self, name: &str) -> Option<Dim> {
        self.dims.get(name).copied()
    }
}

impl Ctx<'_> {
    /// Checks every identifier of `e` against what may be used where it stands: unknown names
    /// (with a suggestion), a family without an index or with one out of range, an index on a
    /// name that has none. `extra` names (such as `stretch`) are accepted too. Returns whether
    /// all is well.
    pub fn check_names(
        &mut self,
        e: &Expression,
        syms: &Symbols,
        allowed: Allowed,
        extra: &[&str],
    ) -> bool {
        let before = self.error_count();
        let mut idents: Vec<(&str, Option<&Ast>, Span)> = Vec::new();
        e.ast.walk(&mut |node| {
            if let AstKind::Ident { name, index } = &node.kind {
                idents.push((name, index.as_deref(), node.span));
            }
        });
        for (name, index, span) in idents {
            let file_span = span.offset(e.offset);
            if extra.contains(&name) && index.is_none() {
                continue;
            }
            if !syms.usable(name, allowed) {
                self.unknown_name(name, file_span, &e.path, syms, allowed);
                continue;
            }
            match (syms.kinds.get(name), index) {
                (Some(Sym::Family(n)), None) => self.error(
                    file_span,
                    &e.path,
                    format!("`{name}` is a family of {n} coordinates and needs an index"),
                    &format!("write a member such as `{name}[1]` (members are `{name}[1]` to `{name}[{n}]`)"),
                ),
                (Some(Sym::Family(n)), Some(index)) => {
                    let n = *n;
                    if !syms.is_constant(index) {
                        continue; // unknown names inside are reported on their own
                    }
                    match syms.eval(index, self.units) {
                        Ok(i) if i.fract().abs() > 0.0 || i < 1.0 || i > n as f64 => self.error(
                            index.span.offset(e.offset),
                            &e.path,
                            format!("index {i} is out of range for `{name}`, which has members 1 to {n}"),
                            &format!("use an index from 1 to {n}, or raise `count` of `{name}`"),
                        ),
                        Ok(_) => {}
                        Err(errs) => {
                            for d in errs.0 {
                                self.push(crate::ctx::at_path(d.offset(e.offset), &e.path, "an index must be a whole number"));
                            }
                        }
                    }
                }
                (Some(_), Some(index)) => self.error(
                    index.span.offset(e.offset),
                    &e.path,
                    format!("`{name}` is not a family and takes no index"),
                    &format!("write `{name}` alone, or declare `{name}` with `count:` to make a family"),
                ),
                _ => {}
            }
        }
        self.error_count() == before
    }

    fn unknown_name(
        &mut self,
        name: &str,
        span: Span,
        path: &str,
        syms: &Symbols,
        allowed: Allowed,
    ) {
        let candidates: Vec<&str> = syms
            .order
            .iter()
            .map(String::as_str)
            .filter(|n| syms.usable(n, allowed))
            .collect();
        let declared = syms.kinds.get(name);
        let what = match allowed {
            Allowed::Params => "parameters",
            Allowed::Inputs => "parameters and `t`",
            Allowed::Model => "coordinates, inputs, parameters and `t`",
        };
        let message = match declared {
            Some(Sym::Coord | Sym::Family(_)) => {
                format!("the coordinate `{name}` cannot be used here")
            }
            Some(Sym::Input) => format!("the input `{name}` cannot be used here"),
            _ => format!("unknown name `{name}`"),
        };
        let help = match (
            declared,
            crate::ctx::did_you_mean(name, candidates.iter().copied()),
        ) {
            (None, Some(s)) => format!("did you mean `{s}`?"),
            _ => format!("only {what} may be used here"),
        };
        self.error(span, path, message, &help);
    }

    /// Checks the dimension of `e` against `expected` (only under `units: si`). `what` names
    /// the quantity in a message and is formatted only when there is one (a `for` loop checks
    /// each of its members).
    pub fn check_dim(
        &mut self,
        e: &Expression,
        syms: &Symbols,
        expected: sulky_units::Dim,
        what: impl std::fmt::Display,
        extra: &dyn Fn(&str) -> Option<Dim>,
    ) {
        if self.units == UnitSystem::None || !syms.resolved(&e.ast) {
            return;
        }
        let lookup = |n: &str| syms.dim(n).or_else(|| extra(n));
        if matches!(sulky_units::dimension_of(&e.ast, &lookup),
            Ok(found) if sulky_units::compatible(found, expected))
        {
            return;
        }
        let what = what.to_string();
        if let Err(errs) = sulky_units::check_dimension(&e.ast, &lookup, expected, &what) {
            let plain = e.ast.units().is_empty() && e.ast.identifiers().is_empty();
            let traced = syms.units_behind(&e.ast);
            let traced: Vec<&str> = traced.iter().map(String::as_str).collect();
            let hint = match (errs.0.len(), sulky_units::dimension_of(&e.ast, &lookup)) {
                (1, Ok(found)) => sulky_units::mismatch_help(expected, found, &traced),
                _ => None,
            };
            for mut d in errs.0 {
                if let Some(h) = &hint {
                    d.help = Some(h.clone());
                }
                if plain && d.message.ends_with("found dimensionless") {
                    // A bare number under `units: si` is a pure number, not a value in SI.
                    d.help = Some(format!(
                        "under `units: si` a plain number has no unit: write one, such as `{} [{}]`",
                        e.text.trim(),
                        expected.without_angle()
                    ));
                }
                self.push(crate::ctx::at_path(
                    d.offset(e.offset),
                    &e.path,
                    "check the units of the values involved",
                ));
            }
        }
    }

    /// The dimension of `e`, reporting problems (dimensionless under `units: none`).
    pub fn dim_of(
        &mut self,
        e: &Expression,
        syms: &Symbols,
        extra: &dyn Fn(&str) -> Option<Dim>,
    ) -> Option<Dim> {
        if self.units == UnitSystem::None {
            return Some(Dim::DIMENSIONLESS);
        }
        if !syms.resolved(&e.ast) {
            return None;
        }
        let lookup = |n: &str| syms.dim(n).or_else(|| extra(n));
        match sulky_units::dimension_of(&e.ast, &lookup) {
            Ok(d) => Some(d),
            Err(errs) => {
                for d in errs.0 {
                    self.push(crate::ctx::at_path(
                        d.offset(e.offset),
                        &e.path,
                        "check the units of the values involved",
                    ));
                }
                None
            }
        }
    }
}
