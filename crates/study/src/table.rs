//! The sweep's CSV, written and read back: a header `index,<swept names>,<metrics>,error`,
//! then one line per case in case order. A successful case has its metrics (finite numbers in
//! their shortest round-trip form) and an empty `error`; a failed one has empty metric fields
//! and the reason, quoted when it holds a comma or a quote, on one line. Reading a row back
//! checks every field, so that `merge` and `--resume` never copy a corrupt line.

use crate::grid::Grid;

/// A CSV field, quoted when it holds a comma, quote or newline.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The header line (without its newline).
pub fn header(names: &[String], metrics: &[String]) -> String {
    std::iter::once("index".to_string())
        .chain(names.iter().cloned())
        .chain(metrics.iter().map(|m| csv_field(m)))
        .chain(std::iter::once("error".to_string()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Appends the line of case `index` (with its newline): its swept values, then its metrics or
/// why it failed (a multi-line reason becomes one line).
pub fn write_row(
    out: &mut String,
    index: usize,
    swept: &[f64],
    metrics: usize,
    row: Result<&[f64], &str>,
) {
    let _ = sulky_expr::write_integer(out, index as i64);
    for &v in swept {
        out.push(',');
        let _ = sulky_expr::write_shortest(out, v);
    }
    match row {
        Ok(values) => {
            for &v in values {
                out.push(',');
                let _ = sulky_expr::write_shortest(out, v);
            }
            out.push(',');
        }
        Err(e) => {
            for _ in 0..metrics {
                out.push(',');
            }
            out.push(',');
            let one_line: Vec<&str> = e.split_whitespace().collect();
            out.push_str(&csv_field(&one_line.join(" ")));
        }
    }
    out.push('\n');
}

/// A line of a sweep's CSV that is not a row of that sweep: malformed, or not the case it
/// claims to be.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RowError {
    /// A `"` in the middle of a field that does not start with one.
    #[error("a quote inside an unquoted field")]
    StrayQuote,
    /// Text between a field's closing quote and the next comma.
    #[error("`{0}` after the closing quote of a field")]
    AfterQuote(char),
    /// A quoted field that runs to the end of the line.
    #[error("a quoted field is not closed")]
    Unclosed,
    /// Not as many fields as the header.
    #[error("{found} fields where the header has {expected}")]
    FieldCount {
        /// The line's fields.
        found: usize,
        /// The header's.
        expected: usize,
    },
    /// The first field is not a case number.
    #[error("the index is `{0}`, not a case number")]
    Index(String),
    /// A swept value or metric that is empty, not a number, or not finite.
    #[error("{field} is {problem}")]
    Number {
        /// The field: `` `k` `` for a swept value, ``the metric `amplitude(x)` `` for a
        /// metric.
        field: String,
        /// What is in it.
        problem: NumberProblem,
    },
    /// A failed case with a metric value.
    #[error("the case failed (`{reason}`) but the metric `{metric}` has a value ({value})")]
    ValueOfFailedCase {
        /// The failure as written.
        reason: String,
        /// The metric.
        metric: String,
        /// Its field's text.
        value: String,
    },
    /// A case number past the sweep's cases.
    #[error("case {index} is outside the sweep's {cases} cases")]
    OutsideSweep {
        /// The row's case.
        index: usize,
        /// How many cases the sweep has.
        cases: usize,
    },
    /// A swept value that is not the one the sweep gives that case.
    #[error(
        "case {index} has `{name}` = {} where the sweep gives {}",
        sulky_expr::shortest(*.found),
        sulky_expr::shortest(*.expected)
    )]
    OtherValue {
        /// The row's case.
        index: usize,
        /// The swept parameter.
        name: String,
        /// The row's value.
        found: f64,
        /// The sweep's.
        expected: f64,
    },
}

/// What is wrong with a field that should hold a finite number.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NumberProblem {
    /// Nothing.
    #[error("empty")]
    Empty,
    /// A number that is NaN or infinite.
    #[error("{0}, not a finite number")]
    NotFinite(f64),
    /// Text that is not a number.
    #[error("`{0}`, not a number")]
    NotANumber(String),
}

/// One case read back from the CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its index in the sweep.
    pub index: usize,
    /// Its swept values, as written.
    pub swept: Vec<f64>,
    /// Its metrics, or why it failed.
    pub metrics: Result<Vec<f64>, String>,
}

/// Splits a CSV line into fields (a quoted field may hold commas and doubled quotes).
fn fields(line: &str) -> Result<Vec<String>, RowError> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    let mut was_quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') if field.is_empty() && !was_quoted => {
                quoted = true;
                was_quoted = true;
            }
            (false, ',') => {
                out.push(std::mem::take(&mut field));
                was_quoted = false;
            }
            (false, '"') => return Err(RowError::StrayQuote),
            (false, c) if was_quoted => return Err(RowError::AfterQuote(c)),
            (false, c) => field.push(c),
        }
    }
    if quoted {
        return Err(RowError::Unclosed);
    }
    out.push(field);
    Ok(out)
}

/// A number as the sweep writes one: finite, in decimal or exponent form.
fn number(text: &str, what: &str) -> Result<f64, RowError> {
    let problem = match text.parse::<f64>() {
        Ok(v) if v.is_finite() => return Ok(v),
        Ok(v) => NumberProblem::NotFinite(v),
        Err(_) if text.is_empty() => NumberProblem::Empty,
        Err(_) => NumberProblem::NotANumber(text.to_string()),
    };
    Err(RowError::Number {
        field: what.to_string(),
        problem,
    })
}

/// Reads one line of the CSV of a sweep with `names` swept and `metrics` metrics: the field
/// count, an index, finite numbers where numbers belong, and either metrics or a reason.
pub fn parse_row(line: &str, names: &[String], metrics: &[String]) -> Result<Row, RowError> {
    let f = fields(line)?;
    let expected = 2 + names.len() + metrics.len();
    if f.len() != expected {
        return Err(RowError::FieldCount {
            found: f.len(),
            expected,
        });
    }
    let index: usize = f[0].parse().map_err(|_| RowError::Index(f[0].clone()))?;
    let swept = names
        .iter()
        .zip(&f[1..=names.len()])
        .map(|(n, v)| number(v, &format!("`{n}`")))
        .collect::<Result<Vec<_>, _>>()?;
    let values = &f[1 + names.len()..1 + names.len() + metrics.len()];
    let error = &f[expected - 1];
    let metrics = if error.is_empty() {
        Ok(metrics
            .iter()
            .zip(values)
            .map(|(m, v)| number(v, &format!("the metric `{m}`")))
            .collect::<Result<Vec<_>, _>>()?)
    } else {
        if let Some((m, v)) = metrics.iter().zip(values).find(|(_, v)| !v.is_empty()) {
            return Err(RowError::ValueOfFailedCase {
                reason: error.clone(),
                metric: m.clone(),
                value: v.clone(),
            });
        }
        Err(error.clone())
    };
    Ok(Row {
        index,
        swept,
        metrics,
    })
}

/// Checks a row against the sweep's definition: its index is a case of `grid`, and its swept
/// values are that case's, to the last bit.
pub fn check_row(row: &Row, grid: &Grid) -> Result<(), RowError> {
    if row.index >= grid.len() {
        return Err(RowError::OutsideSweep {
            index: row.index,
            cases: grid.len(),
        });
    }
    check_values(row, &grid.names, grid.case(row.index))
}

/// Checks that a row's swept values are `expected` (the values of its case, named by
/// `names`) to the last bit.
pub fn check_values(row: &Row, names: &[String], expected: &[f64]) -> Result<(), RowError> {
    for ((name, &got), &want) in names.iter().zip(&row.swept).zip(expected) {
        if got.to_bits() != want.to_bits() {
            return Err(RowError::OtherValue {
                index: row.index,
                name: name.clone(),
                found: got,
                expected: want,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn rows_read_back_as_written() {
        let (swept, metrics) = (names(&["k", "c"]), names(&["amplitude(x)", "peak(abs(x))"]));
        let mut text = String::new();
        write_row(&mut text, 7, &[1e-200, 2.5], 2, Ok(&[0.125, 3e22]));
        write_row(
            &mut text,
            8,
            &[1.0, 2.0],
            2,
            Err("step size \"underflow\",\n  at t = 1"),
        );
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "7,1e-200,2.5,0.125,3e22,");
        let a = parse_row(lines[0], &swept, &metrics).unwrap();
        assert_eq!(a.index, 7);
        assert_eq!(a.swept, [1e-200, 2.5]);
        assert_eq!(a.metrics, Ok(vec![0.125, 3e22]));
        let b = parse_row(lines[1], &swept, &metrics).unwrap();
        assert_eq!(
            b.metrics,
            Err("step size \"underflow\", at t = 1".to_string())
        );
    }

    #[test]
    fn corrupt_rows_are_refused_with_the_reason() {
        let (swept, metrics) = (names(&["k"]), names(&["m"]));
        for (line, why) in [
            ("18,20", "2 fields where the header has 4"),
            ("1,2,3,4,5", "5 fields"),
            ("x,2,3,", "not a case number"),
            ("1,garbage,3,", "`k` is `garbage`"),
            ("1,2,NaN,", "is NaN"),
            ("1,2,,", "is empty"),
            ("1,2,3,oops", "has a value"),
            ("1,2,,\"open", "not closed"),
        ] {
            let e = parse_row(line, &swept, &metrics).unwrap_err().to_string();
            assert!(e.contains(why), "{line}: {e}");
        }
    }

    #[test]
    fn row_errors_carry_the_field_and_the_values() {
        let (swept, metrics) = (names(&["k"]), names(&["m"]));
        let e = parse_row("1,2,inf,", &swept, &metrics).unwrap_err();
        assert!(
            matches!(&e, RowError::Number { field, problem: NumberProblem::NotFinite(v) }
                if field == "the metric `m`" && v.is_infinite()),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "the metric `m` is inf, not a finite number");
        let e = parse_row("1,\"2\"x,3,", &swept, &metrics).unwrap_err();
        assert!(matches!(e, RowError::AfterQuote('x')), "{e:?}");
        assert_eq!(e.to_string(), "`x` after the closing quote of a field");
        let e = parse_row("1,2\",3,", &swept, &metrics).unwrap_err();
        assert!(matches!(e, RowError::StrayQuote), "{e:?}");
        let e = parse_row("18,20", &swept, &metrics).unwrap_err();
        assert!(matches!(
            e,
            RowError::FieldCount {
                found: 2,
                expected: 4
            }
        ));
        let ranges = [crate::Range::parse("k=[1, 2]").unwrap()];
        let grid = Grid::expand(&ranges, &|_| Some(0.0), &sulky_expr::NoUnits).unwrap();
        let row = parse_row("1,2.5,3,", &swept, &metrics).unwrap();
        let e = check_row(&row, &grid).unwrap_err();
        assert!(
            matches!(&e, RowError::OtherValue { index: 1, name, found, expected }
                if name == "k" && found.to_bits() == 2.5f64.to_bits() && expected.to_bits() == 2f64.to_bits()),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "case 1 has `k` = 2.5 where the sweep gives 2"
        );
        let row = parse_row("2,1,3,", &swept, &metrics).unwrap();
        let e = check_row(&row, &grid).unwrap_err();
        assert!(matches!(e, RowError::OutsideSweep { index: 2, cases: 2 }));
        assert_eq!(e.to_string(), "case 2 is outside the sweep's 2 cases");
    }
}
