//! Tabulated inputs (`inputs: {u: {table: FILE, column: COL, unit: U}}`): the values read in
//! the unit given, an acceleration integrated twice into its stroke, and every bad table
//! reported at the key that names the fault.
use std::fmt::Write as _;
use std::path::Path;

use sulky_model::InputDefinition;

use crate::common::{BASE, fails, has, ok};

/// Asserts that `rendered` has a diagnostic on line 8 (the input) whose text contains `message`.
#[track_caller]
fn on_line_8(rendered: &str, message: &str) {
    let found = rendered
        .split("\n\n")
        .any(|block| block.contains("model.yaml:8:") && block.contains(message));
    assert!(found, "expected `{message}` on line 8 in:\n{rendered}");
}

const SPRING: &str = "components:\n  - {type: mass, coordinate: x, value: m}\n  - {type: spring, between: [x, u], stiffness: k}\n";

/// `BASE`, the input `u` given by `spec` (on line 8), a mass on a spring to it.
fn model(spec: &str) -> String {
    format!("{BASE}inputs:\n  u: {spec}\n{SPRING}")
}

/// A CSV of `column` against `time_s` at `times`.
fn write_csv(dir: &Path, name: &str, times: &[f64], f: impl Fn(f64) -> f64) -> String {
    let mut csv = String::from("time_s,u\n");
    for &t in times {
        let _ = writeln!(csv, "{t:?},{:?}", f(t));
    }
    let path = dir.join(name);
    std::fs::write(&path, csv).unwrap();
    path.display().to_string()
}

fn uniform(n: usize, h: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * h).collect()
}

#[test]
fn a_column_is_read_in_its_unit() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_csv(dir.path(), "u.csv", &uniform(11, 0.1), |t| 5.0 * t);
    let m = ok(&model(&format!("{{table: '{file}', column: u, unit: mm}}")));
    let input = &m.inputs[0];
    assert_eq!(input.dim, sulky_units::Dim::LENGTH);
    let InputDefinition::Table(t) = &input.definition else {
        panic!("a table: {input:?}");
    };
    assert_eq!(
        (t.column.as_str(), t.unit.as_str(), t.integrated),
        ("u", "mm", false)
    );
    assert_eq!(t.table.range(), (0.0, 1.0));
    // 5 mm/s: a line, reproduced exactly by the spline.
    assert!((t.table.eval(0.45, 0) - 0.00225).abs() < 1e-15);
    assert!((t.table.eval(0.45, 1) - 0.005).abs() < 1e-14);
    assert_eq!(t.table.interpolation(), sulky_expr::Interpolation::Cubic);
    let linear = ok(&model(&format!(
        "{{table: '{file}', column: 1, unit: mm, interpolate: linear}}"
    )));
    let InputDefinition::Table(t) = &linear.inputs[0].definition else {
        panic!("a table");
    };
    assert_eq!(t.table.interpolation(), sulky_expr::Interpolation::Linear);

    // A table that starts late loads, with a warning that t = 0 has no value.
    let late: Vec<f64> = uniform(11, 0.1).iter().map(|t| t + 0.5).collect();
    let file = write_csv(dir.path(), "late.csv", &late, |t| t);
    let m = ok(&model(&format!("{{table: '{file}', column: u, unit: mm}}")));
    assert!(
        m.warnings
            .iter()
            .any(|w| w.message.contains("the table starts at t = 0.5 s")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn an_acceleration_column_is_integrated_into_its_stroke() {
    // a = −A ω² sin ωt in g, 20 s at 100 Hz plus 1 g of gravity: u = A sin ωt.
    let (amplitude, w, g) = (0.03, 2.0 * std::f64::consts::PI * 4.0, 9.80665);
    let dir = tempfile::tempdir().unwrap();
    let file = write_csv(dir.path(), "a.csv", &uniform(2001, 0.01), |t| {
        1.0 - amplitude * w * w * (w * t).sin() / g
    });
    let m = ok(&model(&format!(
        "{{table: '{file}', column: u, scale: g, band: 1..20}}"
    )));
    let InputDefinition::Table(t) = &m.inputs[0].definition else {
        panic!("a table");
    };
    assert!(t.integrated);
    assert_eq!(m.inputs[0].dim, sulky_units::Dim::LENGTH);
    // Whole periods in the record: exact up to rounding, away from the ends too.
    for k in 0..=400 {
        let time = 5.0 + 0.025 * f64::from(k);
        let err = t.table.eval(time, 0) - amplitude * (w * time).sin();
        assert!(err.abs() < 1e-3 * amplitude, "t = {time}: {err:e}");
    }
}

#[test]
fn bad_tables_are_named_where_they_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_csv(dir.path(), "u.csv", &uniform(11, 0.1), |t| t);
    let at = |spec: &str| fails(&model(&spec.replace("FILE", &format!("'{file}'"))));

    let r = at("{table: nowhere.csv, column: u, unit: mm}");
    has(&r, "8:14", "input `u`: cannot read nowhere.csv");
    let r = at("{table: FILE, column: v, unit: mm}");
    on_line_8(&r, "has no column named `v`");
    assert!(r.contains("the columns are: `time_s`, `u`"), "{r}");
    let r = at("{table: FILE, time: clock, column: u, unit: mm}");
    on_line_8(&r, "has no column named `clock`");
    assert!(r.contains("in `inputs.u.time`"), "{r}");
    has(
        &at("{table: FILE, column: u}"),
        "8:6",
        "say what the column holds",
    );
    on_line_8(
        &at("{table: FILE, column: u, unit: mm, scale: g}"),
        "`unit:` or `scale:`, not both",
    );
    has(
        &at("{table: FILE, column: u, scale: g}"),
        "8:6",
        "needs `band: LOW..HIGH`",
    );
    on_line_8(
        &at("{table: FILE, column: u, scale: g, band: 3..1}"),
        "`3..1` is not a band",
    );
    on_line_8(
        &at("{table: FILE, column: u, unit: mm, band: 1..3}"),
        "`band:` belongs to an acceleration column",
    );
    on_line_8(
        &at("{table: FILE, column: u, scale: kilo, band: 1..3}"),
        "kilo",
    );
    on_line_8(
        &at("{table: FILE, column: u, unit: mm, interpolate: spline}"),
        "unknown interpolation `spline`",
    );
    let r = at("{table: FILE, colum: u, unit: mm}");
    on_line_8(&r, "did you mean `column`?");

    // What the file holds: too few samples, and times that go back (with the row).
    let short = write_csv(dir.path(), "short.csv", &uniform(3, 0.1), |t| t);
    on_line_8(
        &fails(&model(&format!(
            "{{table: '{short}', column: u, unit: mm}}"
        ))),
        "cubic interpolation needs at least 4 samples, not 3",
    );
    let back = write_csv(dir.path(), "back.csv", &[0.0, 0.1, 0.3, 0.2, 0.4], |t| t);
    let r = fails(&model(&format!("{{table: '{back}', column: u, unit: mm}}")));
    on_line_8(&r, "row 5");
}

#[test]
fn a_table_of_the_motion_reads_its_argument_column_and_checks_its_argument() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_csv(dir.path(), "road.csv", &uniform(11, 0.5), |x| 0.1 * x);
    let m = ok(&model(&format!(
        "{{table: '{file}', of: x, argument: time_s, column: u, unit: mm}}"
    )));
    let InputDefinition::Table(t) = &m.inputs[0].definition else {
        panic!("a table");
    };
    assert_eq!(t.of.as_ref().map(|e| e.text.as_str()), Some("x"));
    assert_eq!(t.table.range(), (0.0, 5.0));
    assert!((t.table.eval(2.25, 0) - 0.000225).abs() < 1e-15);
    // Without `argument:` the first column is the argument; no warning about t = 0.
    let late: Vec<f64> = uniform(11, 0.5).iter().map(|x| x + 1.0).collect();
    let file_late = write_csv(dir.path(), "late.csv", &late, |x| x);
    let m = ok(&model(&format!(
        "{{table: '{file_late}', of: x, column: u, unit: mm}}"
    )));
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);

    let at = |spec: &str| fails(&model(&spec.replace("FILE", &format!("'{file}'"))));
    on_line_8(
        &at("{table: FILE, argument: time_s, column: u, unit: mm}"),
        "`argument:` belongs to a table of the motion (`of:`)",
    );
    on_line_8(
        &at("{table: FILE, of: x, time: time_s, column: u, unit: mm}"),
        "`time:` does not apply to a table of the motion",
    );
    on_line_8(
        &at("{table: FILE, of: x, column: u, scale: g, band: 1..3}"),
        "`scale:` does not apply to a table of the motion",
    );
    on_line_8(&at("{table: FILE, of: y, column: u, unit: mm}"), "`y`");
    let r = at("{table: FILE, of: x, argument: place, column: u, unit: mm}");
    on_line_8(&r, "has no column named `place`");
    assert!(r.contains("in `inputs.u.argument`"), "{r}");
    // An input in the argument would chain substitutions: refused, naming it.
    let two = format!(
        "{BASE}inputs:\n  u: {{table: '{file}', of: x + w, column: u, unit: mm}}\n  w: 0.1*t\n{SPRING}"
    );
    let r = fails(&two);
    on_line_8(&r, "cannot use the input `w`");
}
