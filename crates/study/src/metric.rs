//! Metrics: `amplitude(COORD)` (steady-state harmonic amplitude through the frequency response),
//! `peak(EXPR)` and `rms(EXPR)` over the simulated window after `--settle`,
//! `max_re_eigenvalue` and `min_damping_ratio`, and any expression combining them with the
//! parameters, such as `peak(abs(theta))*R`.

use crate::error::SetupError;
use sulky_expr::{Ast, parse};

/// One reduction inside a metric.
#[derive(Clone, Debug, PartialEq)]
pub enum Part {
    /// The steady-state amplitude of a coordinate under harmonic inputs.
    Amplitude(String),
    /// The largest value of an expression of the coordinates, rates, t and parameters.
    Peak(String),
    /// Its root mean square.
    Rms(String),
    /// The root mean square of its ISO 2631-1 frequency-weighted signal (`rms_wk(zs'')`,
    /// `rms_wd(...)`): the ride-comfort acceleration a_w.
    WeightedRms(String, crate::comfort::Weighting),
    /// The largest real part among the eigenvalues of the first-order system.
    MaxReEigenvalue,
    /// The smallest damping ratio among its oscillatory modes.
    MinDampingRatio,
}

impl Part {
    /// The coordinate or expression it reduces; `None` for the eigenvalue metrics.
    pub fn text(&self) -> Option<&str> {
        match self {
            Part::Amplitude(t) | Part::Peak(t) | Part::Rms(t) | Part::WeightedRms(t, _) => Some(t),
            Part::MaxReEigenvalue | Part::MinDampingRatio => None,
        }
    }

    /// Whether it needs a time simulation.
    pub fn is_time_domain(&self) -> bool {
        matches!(self, Part::Peak(_) | Part::Rms(_) | Part::WeightedRms(..))
    }
}

/// A metric: an expression over [`Part`]s (named `__part0`, `__part1`, … inside) and
/// parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// The text as given.
    pub text: String,
    /// The outer expression.
    pub expr: Ast,
    /// The reductions, in the order of their placeholders.
    pub parts: Vec<Part>,
}

/// The placeholder name of part k.
pub fn placeholder(k: usize) -> String {
    format!("__part{k}")
}

impl Metric {
    /// Reads a metric.
    pub fn parse(text: &str) -> Result<Metric, SetupError> {
        let bad = |reason: String| SetupError::Metric {
            metric: text.to_string(),
            reason,
        };
        let mut outer = String::new();
        let mut parts = Vec::new();
        let bytes = text.as_bytes();
        let mut i = 0;
        while i < text.len() {
            let ident_start = i == 0 || !is_ident(bytes[i - 1]);
            let mut matched = false;
            if ident_start {
                for (name, make) in [
                    ("amplitude", 0u8),
                    ("peak", 1u8),
                    ("rms_wk", 5u8),
                    ("rms_wd", 6u8),
                    ("rms", 2u8),
                    ("max_re_eigenvalue", 3u8),
                    ("min_damping_ratio", 4u8),
                ] {
                    let end = i + name.len();
                    if !text[i..].starts_with(name) || bytes.get(end).is_some_and(|&b| is_ident(b))
                    {
                        continue;
                    }
                    if make == 3 || make == 4 {
                        outer.push_str(&placeholder(parts.len()));
                        parts.push(if make == 3 {
                            Part::MaxReEigenvalue
                        } else {
                            Part::MinDampingRatio
                        });
                        i = end;
                        matched = true;
                        break;
                    }
                    let rest = text[end..].trim_start();
                    if !rest.starts_with('(') {
                        return Err(bad(format!("`{name}` takes an argument: {name}(...)")));
                    }
                    let open = text.len() - rest.len();
                    let close = matching(text, open)
                        .ok_or_else(|| bad(format!("the `(` after `{name}` is never closed")))?;
                    let inner = text[open + 1..close].trim().to_string();
                    if inner.is_empty() {
                        return Err(bad(format!("`{name}()` needs an argument")));
                    }
                    // force(NAME) and energy(NAME) take component names, which need not be
                    // expressions (`arm-left`); the model reads them.
                    let checked = strip_component_calls(&inner);
                    parse(&checked).map_err(|d| bad(format!("`{inner}`: {}", d.0[0].message)))?;
                    outer.push_str(&placeholder(parts.len()));
                    parts.push(match make {
                        0 => Part::Amplitude(inner),
                        1 => Part::Peak(inner),
                        5 => Part::WeightedRms(inner, crate::comfort::Weighting::Wk),
                        6 => Part::WeightedRms(inner, crate::comfort::Weighting::Wd),
                        _ => Part::Rms(inner),
                    });
                    i = close + 1;
                    matched = true;
                    break;
                }
            }
            if !matched {
                let c = text[i..].chars().next().unwrap_or(' ');
                outer.push(c);
                i += c.len_utf8();
            }
        }
        if parts.is_empty() {
            return Err(bad(
                "a metric uses amplitude(COORD), peak(EXPR), rms(EXPR), rms_wk(EXPR), rms_wd(EXPR), max_re_eigenvalue or min_damping_ratio".into(),
            ));
        }
        let expr = parse(&outer).map_err(|d| bad(d.0[0].message.clone()))?;
        Ok(Metric {
            text: text.to_string(),
            expr,
            parts,
        })
    }
}

/// `text` with each `force(...)` and `energy(...)` replaced by a plain name, so that the
/// syntax of the rest can be checked.
fn strip_component_calls(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(k) = ["force(", "energy("]
        .iter()
        .filter_map(|w| rest.find(w).map(|k| (k, w.len())))
        .min()
    {
        let (start, len) = k;
        let preceded = rest[..start]
            .chars()
            .last()
            .is_some_and(|c| c.is_alphanumeric() || c == '_');
        match rest[start + len..].find(')') {
            Some(close) if !preceded => {
                out.push_str(&rest[..start]);
                out.push_str("component");
                rest = &rest[start + len + close + 1..];
            }
            _ => {
                out.push_str(&rest[..start + len]);
                rest = &rest[start + len..];
            }
        }
    }
    out.push_str(rest);
    out
}

fn is_ident(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The index of the `)` closing the `(` at `open`.
fn matching(text: &str, open: usize) -> Option<usize> {
    let mut depth = 0;
    for (i, c) in text[open..].char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    return Some(open + i);
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_and_combinations() {
        let m = Metric::parse("peak(abs(theta))*R + amplitude(x2)").unwrap();
        assert_eq!(
            m.parts,
            vec![
                Part::Peak("abs(theta)".into()),
                Part::Amplitude("x2".into())
            ]
        );
        let m = Metric::parse("max_re_eigenvalue").unwrap();
        assert_eq!(m.parts, vec![Part::MaxReEigenvalue]);
        // A name that merely starts like a metric is left alone.
        let m = Metric::parse("rms(x) * peaky").unwrap();
        assert_eq!(m.parts.len(), 1);
    }

    #[test]
    fn errors() {
        for (t, needle) in [
            ("theta", "a metric uses"),
            ("peak(theta", "never closed"),
            ("peak()", "needs an argument"),
            ("amplitude", "takes an argument"),
            ("rms(x +)", "`x +`"),
        ] {
            let e = Metric::parse(t).unwrap_err();
            assert!(
                matches!(&e, SetupError::Metric { metric, reason } if metric == t && reason.contains(needle)),
                "{t}: {e:?}"
            );
        }
    }
}
