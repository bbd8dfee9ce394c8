//! Swept ranges: `k=linspace(10, 2000, 399)`, `range(a, b, step)`, `logspace(a, b, n)` (10^a to
//! 10^b) and lists `[1, 2, 5]`. Every argument is an expression of the model's parameters and of
//! the values swept before it, so `c=linspace(0, 2*sqrt(k*m), 3000)` gives each k its own c
//! range.

use sulky_expr::{Ast, Diagnostics, UnitResolver, parse};
use sulky_model::{Model, UnitSystem};

use crate::quantity;

/// The most values one range may produce.
pub const MAX_VALUES: usize = 100_000_000;

/// One swept parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Range {
    /// The parameter's name.
    pub name: String,
    /// How its values are made.
    pub kind: Kind,
    /// The text as given (for messages and hashes).
    pub text: String,
    /// What `logspace`'s powers of ten are multiplied by: the SI value of the parameter's
    /// written unit once [`Range::read_units`] has run (1 before).
    pub scale: f64,
}

/// The forms of a range.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// n evenly spaced values from a to b inclusive.
    Linspace(Ast, Ast, Ast),
    /// a, a + step, ... up to b (inclusive when it lands on b within rounding).
    Range(Ast, Ast, Ast),
    /// n values 10^a ... 10^b, evenly spaced in the exponent.
    Logspace(Ast, Ast, Ast),
    /// The values listed.
    List(Vec<Ast>),
}

/// A range that cannot be read or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("'{text}': {message}")]
pub struct RangeError {
    /// The text as given.
    pub text: String,
    /// What is wrong, and the fix.
    pub message: String,
}

impl Range {
    /// Reads `NAME=SPEC`.
    pub fn parse(text: &str) -> Result<Range, RangeError> {
        let err = |message: String| RangeError {
            text: text.to_string(),
            message,
        };
        let (name, spec) = text.split_once('=').ok_or_else(|| {
            err("expected NAME=linspace(a, b, n), NAME=range(a, b, step), NAME=logspace(a, b, n) or NAME=[v1, v2, ...]".into())
        })?;
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(err(format!("`{name}` is not a parameter name")));
        }
        let spec = spec.trim();
        let args = |inner: &str| -> Result<Vec<Ast>, RangeError> {
            split_top_level(inner)
                .into_iter()
                .map(|a| {
                    parse(a.trim()).map_err(|d| {
                        err(format!(
                            "`{}` is not an expression: {}",
                            a.trim(),
                            first_message(&d)
                        ))
                    })
                })
                .collect()
        };
        let kind = if let Some(inner) = spec.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            let items = args(inner)?;
            if items.is_empty() {
                return Err(err("the list is empty".into()));
            }
            Kind::List(items)
        } else {
            let (func, inner) = spec
                .split_once('(')
                .and_then(|(f, rest)| rest.strip_suffix(')').map(|r| (f.trim(), r)))
                .ok_or_else(|| {
                    err("expected linspace(a, b, n), range(a, b, step), logspace(a, b, n) or a list [v1, v2, ...]".into())
                })?;
            let a = args(inner)?;
            let three = |a: Vec<Ast>| -> Result<[Ast; 3], RangeError> {
                let n = a.len();
                a.try_into()
                    .map_err(|_| err(format!("`{func}` takes three arguments, not {n}")))
            };
            match func {
                "linspace" => {
                    let [a, b, n] = three(a)?;
                    Kind::Linspace(a, b, n)
                }
                "range" => {
                    let [a, b, s] = three(a)?;
                    Kind::Range(a, b, s)
                }
                "logspace" => {
                    let [a, b, n] = three(a)?;
                    Kind::Logspace(a, b, n)
                }
                other => {
                    return Err(err(format!(
                        "unknown range `{other}`; use linspace, range, logspace or a list [..]"
                    )));
                }
            }
        };
        Ok(Range {
            name: name.to_string(),
            kind,
            text: text.to_string(),
            scale: 1.0,
        })
    }

    /// Applies the rule for values on the command line ([`crate::quantity`]): every value
    /// argument (the ends and step of a range, the listed values) must have the parameter's
    /// dimension, a bare number is read in the unit the model writes it in, and `logspace`'s
    /// exponents and every count are plain numbers. Returns the notes to print (one per
    /// assumption).
    pub fn read_units(&mut self, model: &Model) -> Result<Vec<String>, RangeError> {
        let err = |message: String| RangeError {
            text: self.text.clone(),
            message,
        };
        let name = self.name.clone();
        let mut notes = Vec::new();
        let mut read = |ast: &mut Ast, what: &str| -> Result<(), RangeError> {
            match quantity::as_parameter(model, &name, ast, what).map_err(|e| err(e.to_string()))? {
                quantity::Reading::AsGiven => {}
                quantity::Reading::InUnit {
                    ast: with_unit,
                    note,
                } => {
                    *ast = with_unit;
                    if !notes.contains(&note) {
                        notes.push(note);
                    }
                }
            }
            Ok(())
        };
        let plain = |ast: &Ast, what: &str| -> Result<(), RangeError> {
            let dims = |n: &str| model.parameter(n).map(|q| q.dim);
            match sulky_units::dimension_of(ast, &dims) {
                Ok(d) if !d.is_dimensionless() && model.units == UnitSystem::Si => Err(err(
                    format!("{what} must be a plain number, not a quantity of dimension {d}"),
                )),
                _ => Ok(()),
            }
        };
        match &mut self.kind {
            Kind::Linspace(a, b, n) => {
                read(a, "the first value")?;
                read(b, "the last value")?;
                plain(n, "the number of values")?;
            }
            Kind::Range(a, b, s) => {
                read(a, "the first value")?;
                read(b, "the last value")?;
                read(s, "the step")?;
            }
            Kind::Logspace(a, b, n) => {
                plain(a, "logspace's first exponent")?;
                plain(b, "logspace's last exponent")?;
                plain(n, "the number of values")?;
                self.scale = quantity::unit_factor(model, &name);
                if let Some(p) = model.parameter(&name)
                    && let Some((unit, _)) = p.written_unit()
                    && !unit.is_empty()
                    && model.units == UnitSystem::Si
                {
                    notes.push(format!(
                        "{name}: logspace's values are powers of ten in [{unit}], the unit the model writes `{name}` in"
                    ));
                }
            }
            Kind::List(items) => {
                for (k, item) in items.iter_mut().enumerate() {
                    read(item, &format!("value {}", k + 1))?;
                }
            }
        }
        Ok(notes)
    }

    /// How many values [`Range::values`] gives, without making them.
    pub fn count(
        &self,
        lookup: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
    ) -> Result<usize, RangeError> {
        let err = |message: String| RangeError {
            text: self.text.clone(),
            message,
        };
        let eval = |a: &Ast| a.eval(lookup, units).map_err(|d| err(first_message(&d)));
        match &self.kind {
            Kind::List(items) => Ok(items.len()),
            Kind::Linspace(_, _, n) | Kind::Logspace(_, _, n) => {
                let v = eval(n)?;
                if v.fract() != 0.0 || !(1.0..=MAX_VALUES as f64).contains(&v) {
                    return Err(err(format!(
                        "the number of values must be a whole number from 1 to {MAX_VALUES}, not {v}"
                    )));
                }
                Ok(v as usize)
            }
            Kind::Range(a, b, s) => {
                let (a, b, s) = (eval(a)?, eval(b)?, eval(s)?);
                if s == 0.0 || (b - a) / s < 0.0 || !((b - a) / s).is_finite() {
                    return Err(err(format!("a step of {s} never gets from {a} to {b}")));
                }
                let steps = ((b - a) / s * (1.0 + 1e-12)).floor();
                if steps + 1.0 > MAX_VALUES as f64 {
                    return Err(err(format!("more than {MAX_VALUES} values")));
                }
                Ok(steps as usize + 1)
            }
        }
    }

    /// Whether its arguments read any of `names` (earlier swept parameters), judged by
    /// evaluating them with every name at 1.
    pub fn reads_any(&self, names: &[String]) -> bool {
        let asts: Vec<&Ast> = match &self.kind {
            Kind::List(items) => items.iter().collect(),
            Kind::Linspace(a, b, c) | Kind::Logspace(a, b, c) | Kind::Range(a, b, c) => {
                vec![a, b, c]
            }
        };
        let read = std::cell::RefCell::new(false);
        let lookup = |n: &str| {
            if names.iter().any(|m| m == n) {
                *read.borrow_mut() = true;
            }
            Some(1.0)
        };
        // An argument that cannot be evaluated this way may not have read everything: count it
        // as dependent (always correct, only slower to count).
        let failed = asts
            .into_iter()
            .any(|a| a.eval(&lookup, &sulky_expr::NoUnits).is_err());
        failed || read.into_inner()
    }

    /// The values, with `lookup` giving parameters and earlier swept values.
    pub fn values(
        &self,
        lookup: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
    ) -> Result<Vec<f64>, RangeError> {
        let err = |message: String| RangeError {
            text: self.text.clone(),
            message,
        };
        let eval = |a: &Ast| a.eval(lookup, units).map_err(|d| err(first_message(&d)));
        let count = |a: &Ast| -> Result<usize, RangeError> {
            let v = eval(a)?;
            if v.fract() != 0.0 || !(1.0..=MAX_VALUES as f64).contains(&v) {
                return Err(err(format!(
                    "the number of values must be a whole number from 1 to {MAX_VALUES}, not {v}"
                )));
            }
            Ok(v as usize)
        };
        let spaced = |a: f64, b: f64, n: usize| -> Vec<f64> {
            if n == 1 {
                return vec![a];
            }
            (0..n)
                .map(|i| {
                    if i == n - 1 {
                        b
                    } else {
                        a + (b - a) * (i as f64) / ((n - 1) as f64)
                    }
                })
                .collect()
        };
        match &self.kind {
            Kind::List(items) => items.iter().map(eval).collect(),
            Kind::Linspace(a, b, n) => Ok(spaced(eval(a)?, eval(b)?, count(n)?)),
            Kind::Logspace(a, b, n) => Ok(spaced(eval(a)?, eval(b)?, count(n)?)
                .into_iter()
                .map(|e| self.scale * 10f64.powf(e))
                .collect()),
            Kind::Range(a, _, s) => {
                let (a, s) = (eval(a)?, eval(s)?);
                let count = self.count(lookup, units)?;
                Ok((0..count).map(|i| a + s * i as f64).collect())
            }
        }
    }
}

fn first_message(d: &Diagnostics) -> String {
    d.0.first()
        .map(|d| d.message.clone())
        .unwrap_or_else(|| "invalid".into())
}

/// Splits at commas outside parentheses and brackets.
fn split_top_level(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for (i, c) in s.char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if !s[start..].trim().is_empty() || !out.is_empty() {
        out.push(&s[start..]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use sulky_expr::NoUnits;

    fn values(text: &str, lookup: &dyn Fn(&str) -> Option<f64>) -> Vec<f64> {
        Range::parse(text)
            .unwrap()
            .values(lookup, &NoUnits)
            .unwrap()
    }

    #[test]
    fn forms() {
        let none = |_: &str| None;
        assert_eq!(values("k=linspace(10, 2000, 399)", &none).len(), 399);
        let v = values("k=linspace(10, 2000, 399)", &none);
        assert!((v[1] - 15.0).abs() < 1e-12 && v[398].to_bits() == 2000f64.to_bits());
        assert_eq!(values("k=range(10, 2000, 5)", &none).len(), 399);
        assert_eq!(values("x=[1, 2, 5]", &none), vec![1.0, 2.0, 5.0]);
        let l = values("w=logspace(0, 2, 3)", &none);
        assert!((l[2] - 100.0).abs() < 1e-12);
    }

    #[test]
    fn later_ranges_use_earlier_values() {
        let lookup = |n: &str| match n {
            "k" => Some(100.0),
            "m" => Some(52.5),
            _ => None,
        };
        let v = values("c=linspace(0, 2*sqrt(k*m), 3000)", &lookup);
        assert!((v[2999] - 2.0 * (100.0f64 * 52.5).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn errors_say_what_to_write() {
        for (text, needle) in [
            ("k", "NAME=linspace"),
            ("k=linspace(1,2)", "three arguments"),
            ("k=spline(1,2,3)", "unknown range"),
            ("k=linspace(1,2,2.5)", "whole number"),
            ("k=range(1,2,-1)", "never gets"),
            ("k=[]", "empty"),
            ("k=linspace(1,q,3)", "q"),
        ] {
            let e = Range::parse(text)
                .and_then(|r| r.values(&|_| None, &NoUnits))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }

    #[test]
    fn an_argument_of_another_dimension_names_both() {
        use crate::quantity::{UnitError, as_parameter};
        let model = sulky_model::load_str(
            "sulky: 1\nparameters:\n  m: 2 [kg]\n  k: 4200 [lbf/ft]\ncoordinates: {x: {unit: m, initial: 0}}\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n  - {type: spring, between: [x, 0], stiffness: k}\n",
            "sdof.yaml",
            &[],
        )
        .unwrap();
        let ast = sulky_expr::parse("3 [kg]").unwrap();
        let e = as_parameter(&model, "k", &ast, "the lower bound").unwrap_err();
        assert!(
            matches!(&e, UnitError::Dimension(d)
                if d.name == "k" && d.found == sulky_units::Dim::MASS && d.unit.as_deref() == Some("lbf/ft")),
            "{e:?}"
        );
        let text = e.to_string();
        assert!(
            text.starts_with("the lower bound has dimension ")
                && text.contains("but `k` is in [lbf/ft]"),
            "{text}"
        );
    }
}
