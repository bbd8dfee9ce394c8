//! The sweep's CSV, written and read back: a header `index,<swept names>,<metrics>,error`,
//! then one line per case in case order. A successful case has its metrics (finite numbers in
//! their shortest round-trip form) and an empty `error`; a failed one has empty metric fields
//! and the reason, quoted when it holds a comma or a quote, on one line. Reading a row back
//! checks every field, so that `merge` and `--resume` never copy a corrupt line.

use std::fmt::Write as _;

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
    let _ = write!(out, "{index}");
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
fn fields(line: &str) -> Result<Vec<String>, String> {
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
            (false, '"') => return Err("a quote inside an unquoted field".into()),
            (false, c) if was_quoted => {
                return Err(format!("`{c}` after the closing quote of a field"));
            }
            (false, c) => field.push(c),
        }
    }
    if quoted {
        return Err("a quoted field is not closed".into());
    }
    out.push(field);
    Ok(out)
}

/// A number as the sweep writes one: finite, in decimal or exponent form.
fn number(text: &str, what: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{what} is {v}, not a finite number")),
        Err(_) if text.is_empty() => Err(format!("{what} is empty")),
        Err(_) => Err(format!("{what} is `{text}`, not a number")),
    }
}

/// Reads one line of the CSV of a sweep with `names` swept and `metrics` metrics: the field
/// count, an index, finite numbers where numbers belong, and either metrics or a reason.
pub fn parse_row(line: &str, names: &[String], metrics: &[String]) -> Result<Row, String> {
    let f = fields(line)?;
    let expected = 2 + names.len() + metrics.len();
    if f.len() != expected {
        return Err(format!(
            "{} fields where the header has {expected}",
            f.len()
        ));
    }
    let index: usize = f[0]
        .parse()
        .map_err(|_| format!("the index is `{}`, not a case number", f[0]))?;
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
            return Err(format!(
                "the case failed (`{error}`) but the metric `{m}` has a value ({v})"
            ));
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
pub fn check_row(row: &Row, grid: &Grid) -> Result<(), String> {
    if row.index >= grid.len() {
        return Err(format!(
            "case {} is outside the sweep's {} cases",
            row.index,
            grid.len()
        ));
    }
    for ((name, &got), &want) in grid.names.iter().zip(&row.swept).zip(grid.case(row.index)) {
        if got.to_bits() != want.to_bits() {
            return Err(format!(
                "case {} has `{name}` = {} where the sweep gives {}",
                row.index,
                sulky_expr::shortest(got),
                sulky_expr::shortest(want)
            ));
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
            let e = parse_row(line, &swept, &metrics).unwrap_err();
            assert!(e.contains(why), "{line}: {e}");
        }
    }
}
