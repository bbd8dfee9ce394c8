//! `sulky check` and `sulky eom`: commands that read a model file.

use std::path::Path;

use serde_json::{Value, json};
use sulky_mech::{
    Assembled, Comparison, Equations, NumericMatrices, NumericMatrix, OperatingPoint,
    SymbolicMatrix, compare as compare_equations, derive,
};
use sulky_model::{Model, load_file_limited};

use crate::Failure;
use crate::args::{CheckArgs, CompareArgs, EomArgs, Format};

/// Exit code of `check` when the model has errors.
pub const EXIT_CHECK_FAILED: u8 = 3;

/// Above this many coordinates, JSON matrices are sparse triplets.
const DENSE_LIMIT: usize = 2000;

/// Above this many coordinates, text output lists the equations but not the matrices.
const TEXT_LIMIT: usize = 12;

/// `--set NAME=VALUE` as pairs.
pub(crate) fn overrides(set: &[String]) -> Result<Vec<(String, String)>, Failure> {
    set.iter()
        .map(|s| match s.split_once('=') {
            Some((n, v)) if !n.trim().is_empty() => Ok((n.trim().to_string(), v.to_string())),
            _ => Err(Failure::error(format!(
                "error: `--set {s}` is not NAME=VALUE\n  = help: write e.g. --set k=60 or --set \"m=52.5 [lb]\""
            ))),
        })
        .collect()
}

/// The input size limit when `--max-input` is not given.
pub(crate) const MAX_INPUT_DEFAULT: u64 = sulky_model::MAX_MODEL_BYTES;

/// `--max-input`, in bytes, when given.
pub(crate) static MAX_INPUT: std::sync::OnceLock<u64> = std::sync::OnceLock::new();

/// The input size limit in force.
pub(crate) fn max_input() -> u64 {
    MAX_INPUT.get().copied().unwrap_or(MAX_INPUT_DEFAULT)
}

/// Reads a model file (within `--max-input`) and validates it.
pub(crate) fn load_model(
    path: &Path,
    overrides: &[(String, String)],
) -> Result<Model, sulky_model::LoadError> {
    // The loader's words for what only the command line can change: an override is `--set`'s,
    // and the input limit is `--max-input`'s.
    load_file_limited(path, overrides, max_input()).map_err(|mut e| {
        for d in &mut e.diagnostics.0 {
            if let Some(help) = d.help.take() {
                d.help = Some(with_limit_flag(help));
            }
            if let Some(label) = &mut d.label {
                *label = label.replace("(overridden)", "(from --set)");
            }
        }
        e
    })
}

/// A text input (a shard, a manifest) within `limit` bytes, or `--max-input` when that is
/// given: regular files only.
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<String, Failure> {
    let limit = MAX_INPUT.get().copied().unwrap_or(limit);
    sulky_model::read_text(path, limit).map_err(|e| {
        let help = with_limit_flag(e.help);
        Failure::error(format!("error: {}\n  = help: {help}", e.message))
    })
}

pub(crate) fn load(path: &Path, set: &[String], code: u8) -> Result<Model, Failure> {
    let overrides = overrides(set)?;
    load_model(path, &overrides).map_err(|e| Failure {
        code: if blames_set(&e.diagnostics.0) {
            crate::output::EXIT_USAGE
        } else {
            code
        },
        message: e.source.render(&e.diagnostics),
    })
}

/// Whether an error is about a `--set` value (a usage error, exit 2) rather than the file: what
/// the loader says of an override is labelled `(from --set)` by [`load_model`].
fn blames_set(diagnostics: &[sulky_expr::Diagnostic]) -> bool {
    diagnostics.iter().any(|d| {
        d.severity == sulky_expr::Severity::Error
            && d.label
                .as_deref()
                .is_some_and(|l| l.contains("(from --set)"))
    })
}

/// The help for a file refused for its size, with the flag that raises the limit.
const LIMIT_HELP: &str = "is it the right file? `--max-input MIB` raises the limit";

/// The loader's size-limit help with the flag that raises it.
fn with_limit_flag(help: String) -> String {
    if help == sulky_model::LIMIT_HELP {
        LIMIT_HELP.to_string()
    } else {
        help
    }
}

/// `1 coordinate`, `3 coordinates`.
pub(crate) fn count(n: usize, noun: &str) -> String {
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

pub(crate) fn print_warnings(model: &Model) {
    for w in &model.warnings {
        eprint!("{}", model.source.render_one(w));
    }
}

pub(crate) fn check(args: &CheckArgs) -> Result<(), Failure> {
    let overrides = overrides(&args.set)?;
    let mut result = load_model(&args.model, &overrides);
    let (mut ok, source, mut diagnostics) = match &result {
        Ok(m) => (true, m.source.clone(), m.warnings.clone()),
        Err(e) => (false, e.source.clone(), e.diagnostics.0.clone()),
    };
    // A valid model is also derived and the structure of its matrices checked (a model with
    // no dynamics, or a coordinate no equation determines, is an error at its declaration),
    // then its stability judged from its modes (a valid but unstable model is still valid: a
    // warning, exit 0).
    let mut structure: Vec<String> = Vec::new();
    let mut stability = None;
    let gravity = match &result {
        Ok(model) => gravity_in_words(model),
        Err(_) => Vec::new(),
    };
    if let Ok(model) = &mut result {
        match derive(model) {
            Err(d) => structure.push(format!(
                "the equations cannot be derived:\n{}",
                model.source.render(&d)
            )),
            Ok(mut eq) => {
                diagnostics.extend(sulky_mech::planar_diagnostics(model));
                // From here on `check` needs only the coordinates, names and units: the
                // expanded components (half the memory of a million-coordinate chain) go.
                model.components = Vec::new();
                diagnostics.extend(sulky_mech::unused_inputs(model, &eq));
                let a = eq.assemble();
                // A nonlinear model is judged where `modes` linearises it: at its static
                // equilibrium (an energy model's K is symmetric there; away from it the
                // accelerations' terms make it asymmetric), else at its initial state.
                let numeric = eq.numeric(&a).ok().or_else(|| {
                    eq.linearise_at(&OperatingPoint::Default)
                        .ok()
                        .map(|l| l.matrices)
                });
                if let Some(n) = numeric {
                    structure = n.structure_warnings(&eq.coordinates);
                    let found = sulky_mech::structure_diagnostics(model, &n);
                    ok &= !found
                        .iter()
                        .any(|d| d.severity == sulky_expr::Severity::Error);
                    diagnostics.extend(found);
                    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
                }
                if ok {
                    // The same equations, not derived again.
                    stability = Some(crate::modes_cmd::stability(model, &mut eq, &a));
                }
            }
        }
    }
    match args.format {
        Format::Json => {
            let list: Vec<Value> = diagnostics
                .iter()
                .map(|d| {
                    let (line, column) = sulky_expr::diag::line_col(&source.text, d.span.start);
                    json!({
                        "severity": match d.severity { sulky_expr::Severity::Error => "error", sulky_expr::Severity::Warning => "warning" },
                        "message": d.message,
                        "file": source.path,
                        "line": line,
                        "column": column,
                        "label": d.label,
                        "help": d.help,
                    })
                })
                .collect();
            let stability = match &stability {
                Some(Ok(r)) => json!({
                    "stable": r.analysis.stable(),
                    "verdict": r.analysis.verdict().as_str(),
                    "summary": r.verdict_line(),
                }),
                _ => Value::Null,
            };
            crate::outln!(
                "{}",
                json!({"valid": ok, "diagnostics": list, "structure": structure, "stability": stability, "gravity": gravity})
            );
        }
        Format::Text | Format::Latex => {
            for d in &diagnostics {
                eprint!("{}", source.render_one(d));
            }
            for w in &structure {
                eprintln!("warning: {w}");
            }
            if ok {
                let m = result.as_ref().map_err(|_| Failure::error(""))?;
                let unstable = matches!(&stability, Some(Ok(r)) if !r.analysis.stable());
                if unstable {
                    eprintln!(
                        "warning: the model is unstable; `sulky modes {}` explains why",
                        source.path
                    );
                }
                let warnings = diagnostics
                    .iter()
                    .filter(|d| d.severity == sulky_expr::Severity::Warning)
                    .count()
                    + structure.len()
                    + usize::from(unstable);
                crate::outln!(
                    "{}: valid ({}, {}, {})",
                    source.path,
                    count(m.coordinates.len(), "coordinate"),
                    count(m.parameters.len(), "parameter"),
                    count(warnings, "warning")
                );
                for g in &gravity {
                    crate::outln!("gravity: {g}");
                }
                match &stability {
                    Some(Ok(r)) => crate::outln!("stability: {}", r.verdict_line()),
                    Some(Err(why)) => crate::outln!("stability: not judged ({why})"),
                    None => {}
                }
            } else {
                let errors = diagnostics
                    .iter()
                    .filter(|d| d.severity == sulky_expr::Severity::Error)
                    .count();
                crate::outln!("{}: {}", source.path, count(errors, "error"));
            }
        }
    }
    if ok {
        Ok(())
    } else {
        Err(Failure {
            code: if blames_set(&diagnostics) {
                crate::output::EXIT_USAGE
            } else {
                EXIT_CHECK_FAILED
            },
            message: String::new(),
        })
    }
}

/// Which way each `gravity` component pulls, in words: its `direction` is easy to misread.
fn gravity_in_words(model: &Model) -> Vec<String> {
    use sulky_model::ComponentKind;
    let on_line = model
        .components
        .iter()
        .any(|c| matches!(c.kind, ComponentKind::Mass { .. }));
    let in_plane = model.components.iter().any(|c| {
        matches!(
            c.kind,
            ComponentKind::PlanarMass { .. } | ComponentKind::Body { .. }
        )
    });
    model
        .components
        .iter()
        .filter_map(|c| match &c.kind {
            ComponentKind::Gravity {
                g,
                direction,
                plane,
                ..
            } => {
                let mut said = Vec::new();
                if on_line || !in_plane {
                    let dir = direction.text.trim();
                    let pull = match dir {
                        "1" | "1.0" => "toward decreasing values of each mass's point (direction 1, the default: the coordinates point up); write `direction: -1` if they point down".to_string(),
                        "-1" | "-1.0" => "toward increasing values of each mass's point (direction -1: the coordinates point down)".to_string(),
                        _ => format!("toward decreasing ({dir})·p for each mass's point p"),
                    };
                    said.push(format!(
                        "`{}` (g = {}) adds V = m·g·({dir})·p per mass and pulls {pull}",
                        c.name,
                        g.text.trim()
                    ));
                }
                if in_plane {
                    let (x, y) = (plane[0].text.trim(), plane[1].text.trim());
                    let words = match (x, y) {
                        ("0", "-1") => " (the default: down, with y up)",
                        ("0", "1") => " (up the page: y points down)",
                        _ => "",
                    };
                    said.push(format!(
                        "`{}` (g = {}) pulls every mass and body centre of mass in the plane along [{x}, {y}]{words}",
                        c.name,
                        g.text.trim()
                    ));
                }
                Some(said)
            }
            _ => None,
        })
        .flatten()
        .collect()
}

pub(crate) fn eom(args: &EomArgs) -> Result<(), Failure> {
    let model = load(&args.model, &args.set, crate::EXIT_ERROR)?;
    print_warnings(&model);
    let mut eq = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let assembled = eq.assemble();
    let numeric = eq.numeric(&assembled);
    let at = operating_point(&args.at)?;
    // A nonlinear model (or one whose matrices are not constant) gets numbers by linearising.
    let linearised = match &numeric {
        Ok(_) => {
            if at != OperatingPoint::Default {
                eprintln!(
                    "note: the model is linear; it needs no operating point, so --at is ignored"
                );
            }
            None
        }
        Err(_) => Some(
            eq.linearise_at(&at)
                .map_err(|e| Failure::error(format!("error: {e}")))?,
        ),
    };
    let matrices = numeric
        .as_ref()
        .ok()
        .or(linearised.as_ref().map(|l| &l.matrices));
    match args.format {
        Format::Json => {
            let mut out = eom_json(&model, &mut eq, &assembled, matrices);
            if assembled.linear && eq.coordinates.len() <= DENSE_LIMIT {
                // How each input enters: F = Σ B_k u^(k); null when not constant.
                out["input_matrices"] = match eq.input_matrices(&assembled) {
                    Ok(list) => json!(
                        list.iter()
                            .map(|c| (
                                c.input.clone(),
                                json!({"u": c.columns[0], "u'": c.columns[1], "u''": c.columns[2]})
                            ))
                            .collect::<serde_json::Map<_, _>>()
                    ),
                    Err(_) => Value::Null,
                };
            }
            if let Some(l) = &linearised {
                out["linearised_at"] = json!(
                    l.at.iter()
                        .map(|(c, q, v)| json!({"coordinate": c, "value": q, "rate": v}))
                        .collect::<Vec<_>>()
                );
                out["static_residual"] = json!(l.static_residual);
                out["accelerations"] = json!(l.accelerations);
            }
            crate::outln!("{}", crate::flags::in_modal_flags(out.to_string()));
        }
        Format::Latex => crate::out!("{}", eom_latex(&mut eq, &assembled)),
        Format::Text => {
            crate::out!("{}", eom_text(&model, &mut eq, &assembled, &numeric));
            if let Some(l) = &linearised {
                crate::out!("{}", linearised_text(l));
            }
        }
    }
    Ok(())
}

/// A symbolic matrix as text: dense rows for small models, triplets of strings above the limit.
fn matrix_json(eq: &Equations, m: &SymbolicMatrix) -> Value {
    if m.n <= DENSE_LIMIT {
        return json!(eq.dense_text(m));
    }
    let (mut rows, mut cols, mut values) = (Vec::new(), Vec::new(), Vec::new());
    for (i, row) in m.rows.iter().enumerate() {
        for &(j, e) in row {
            rows.push(i);
            cols.push(j);
            values.push(eq.pool.to_text(e));
        }
    }
    json!({"format": "triplets", "shape": [m.n, m.n], "rows": rows, "cols": cols, "values": values})
}

/// M, C or K as dense rows (faer's matrix from [`NumericMatrix::dense`], row by row).
fn dense_rows(m: &NumericMatrix) -> Vec<Vec<f64>> {
    let d = m.dense();
    (0..d.nrows())
        .map(|i| (0..d.ncols()).map(|j| d[(i, j)]).collect())
        .collect()
}

/// Numbers: dense rows for small models, sparse triplets above the limit.
fn numbers_json(m: &NumericMatrix) -> Value {
    if m.n <= DENSE_LIMIT {
        return json!(dense_rows(m));
    }
    let t = m.triplets();
    json!({
        "format": "triplets",
        "shape": [m.n, m.n],
        "rows": t.iter().map(|x| x.0).collect::<Vec<_>>(),
        "cols": t.iter().map(|x| x.1).collect::<Vec<_>>(),
        "values": t.iter().map(|x| x.2).collect::<Vec<_>>(),
    })
}

pub(crate) fn eom_json(
    model: &Model,
    eq: &mut Equations,
    a: &Assembled,
    n: Option<&NumericMatrices>,
) -> Value {
    json!({
        "model": model.name,
        "coordinates": eq.coordinates,
        "inputs": eq.inputs,
        "linear": a.linear,
        "equations": eq.collected_texts(a),
        "M": n.map(|n| numbers_json(&n.m)),
        "C": n.map(|n| numbers_json(&n.c)),
        "K": n.map(|n| numbers_json(&n.k)),
        "M_symbolic": matrix_json(eq, &a.m),
        "C_symbolic": a.linear.then(|| matrix_json(eq, &a.c)),
        "K_symbolic": a.linear.then(|| matrix_json(eq, &a.k)),
        "forcing": a.forcing.iter().map(|&f| eq.pool.to_text(f)).collect::<Vec<_>>(),
    })
}

pub(crate) fn eom_text(
    model: &Model,
    eq: &mut Equations,
    a: &Assembled,
    n: &Result<NumericMatrices, sulky_mech::NumericError>,
) -> String {
    let mut out = format!(
        "{}: {} coordinates ({}){}; {}\n\nEquations of motion:\n",
        model.name,
        eq.coordinates.len(),
        eq.coordinates.join(", "),
        if eq.inputs.is_empty() {
            String::new()
        } else {
            format!(", inputs {}", eq.inputs.join(", "))
        },
        if a.linear { "linear" } else { "nonlinear" },
    );
    let texts = eq.collected_texts(a);
    for (name, text) in eq.coordinates.iter().zip(texts) {
        out += &format!("  {name}: {text}\n");
    }
    if eq.coordinates.len() > TEXT_LIMIT {
        out += &format!(
            "\n(the matrices of {} coordinates are not printed as text; use --format json)\n",
            eq.coordinates.len()
        );
        return out;
    }
    let mut show = |name: &str, m: &SymbolicMatrix| {
        if name != "M" && m.rows.iter().all(Vec::is_empty) {
            return;
        }
        out += &format!(
            "\n{name} (rows and columns {}):\n",
            eq.coordinates.join(", ")
        );
        for row in eq.dense_text(m) {
            out += &format!("  [{}]\n", row.join(", "));
        }
    };
    show("M", &a.m);
    show("C", &a.c);
    show("K", &a.k);
    if !a.forcing.is_empty() {
        out += "\nForcing F (M q'' + C q' + K q = F):\n";
        for (c, &f) in eq.coordinates.iter().zip(&a.forcing) {
            out += &format!("  {c}: {}\n", eq.pool.to_text(f));
        }
    }
    match n {
        Ok(n) => {
            for (name, m) in [("M", &n.m), ("C", &n.c), ("K", &n.k)] {
                let units = match model.units {
                    sulky_model::UnitSystem::Si => "in SI",
                    sulky_model::UnitSystem::None => "in the model's own units (units: none)",
                };
                out += &format!("\n{name} {units}:\n");
                for row in dense_rows(m) {
                    let cells: Vec<String> = row.iter().map(|&v| short_number(v)).collect();
                    out += &format!("  [{}]\n", cells.join(", "));
                }
            }
        }
        Err(why) if a.linear => out += &format!("\nnote: the matrices are not constant: {why}\n"),
        Err(_) => {
            if let Some((i, term)) = a.nonlinear {
                out += &format!(
                    "\nnote: the equation of `{}` is nonlinear in the coordinates (term `{}`); linearise it about an operating point for constant matrices\n",
                    eq.coordinates[i],
                    eq.pool.to_text(term)
                );
            }
        }
    }
    out
}

fn eom_latex(eq: &mut Equations, a: &Assembled) -> String {
    let mut out = String::from("\\begin{aligned}\n");
    for i in 0..eq.residuals.len() {
        let r = eq.collected_residual(i, a);
        out += &format!("  {} &= 0 \\\\\n", eq.pool.to_latex(r));
    }
    out += "\\end{aligned}\n";
    out
}

/// A number for people: seven significant digits, exponent only for very large or small ones.
fn short_number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if (1e-3..1e7).contains(&a) {
        let digits = (6 - a.log10().floor() as i32).clamp(0, 9) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.6e}")
    }
}

pub(crate) fn compare(args: &CompareArgs) -> Result<(), Failure> {
    let derive_one = |path: &Path| -> Result<(Model, Equations), Failure> {
        let model = load(path, &args.set, crate::EXIT_ERROR)?;
        print_warnings(&model);
        let eq = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
        Ok((model, eq))
    };
    let (ma, mut a) = derive_one(&args.a)?;
    let (mb, mut b) = derive_one(&args.b)?;
    let result =
        compare_equations(&mut a, &mut b).map_err(|e| Failure::error(format!("error: {e}")))?;
    match args.format {
        Format::Json => crate::outln!("{}", compare_json(&result, &a.coordinates)),
        Format::Text | Format::Latex => crate::out!("{}", compare_text(&ma, &mb, &result)),
    }
    if result.equivalent {
        Ok(())
    } else {
        Err(Failure::error(""))
    }
}

fn compare_json(r: &Comparison, coordinates: &[String]) -> Value {
    json!({
        "equivalent": r.equivalent,
        "states": r.states,
        "max_difference": r.max_difference,
        "row_by_row": r.row_by_row,
        "rows_combined": r.rows_combined,
        "differences": r.differences.iter().map(|d| json!({
            "coordinate": d.coordinate,
            "variable": d.variable.text(),
            "kind": term_kind(d, coordinates),
            "measure": match d.measure {
                sulky_mech::Measure::Coefficient => "coefficient",
                sulky_mech::Measure::Effect => "effect",
            },
            "a": d.values[0],
            "b": d.values[1],
            "term_a": d.terms[0],
            "term_b": d.terms[1],
        })).collect::<Vec<_>>(),
    })
}

/// What a differing term is: `inertial` (a q''), `constant` (the free term), `input`, `time`
/// or `state` (a coordinate or rate).
fn term_kind(d: &sulky_mech::Difference, coordinates: &[String]) -> &'static str {
    if d.variable.name == "1" {
        "constant"
    } else if d.variable.name == "t" {
        "time"
    } else if !coordinates.contains(&d.variable.name) {
        "input"
    } else if d.variable.order == 2 {
        "inertial"
    } else {
        "state"
    }
}

fn coordinate_names(model: &Model) -> Vec<String> {
    model.coordinates.iter().map(|c| c.name.clone()).collect()
}

fn compare_text(a: &Model, b: &Model, r: &Comparison) -> String {
    let (na, nb) = (&a.source.path, &b.source.path);
    let mut out = format!("A = {na}\nB = {nb}\n");
    if r.row_by_row {
        out += "a mass matrix is singular (massless coordinates), so there are no accelerations to compare: the equations are compared row by row, each up to a factor\n";
    }
    if r.equivalent {
        if r.rows_combined {
            out += "the equations differ row by row, but B's are combinations of A's (B = T·A with T invertible at every state)\n";
        }
        out += &format!(
            "equivalent: they agree at {} random states (largest relative difference {:.1e})\n",
            r.states, r.max_difference
        );
        return out;
    }
    out += if r.row_by_row {
        "not equivalent: these terms differ.\n"
    } else {
        "not equivalent: the accelerations differ; the terms that make them differ:\n"
    };
    let mut current = "";
    for d in &r.differences {
        if d.coordinate != current {
            current = &d.coordinate;
            out += &format!("\nin the equation of `{}`:\n", d.coordinate);
        }
        let what = match term_kind(d, &coordinate_names(a)) {
            "constant" => "the constant term (gravity, constant loads)".to_string(),
            "inertial" => format!("the inertial term in `{}`", d.variable.text()),
            _ => format!("the term in `{}`", d.variable.text()),
        };
        let effect = if d.measure == sulky_mech::Measure::Coefficient {
            format!(
                "coefficient {} in A, {} in B{}",
                short_number(d.values[0]),
                short_number(d.values[1]),
                if r.row_by_row { " scaled to A" } else { "" }
            )
        } else {
            format!(
                "effect on {}'': {} in A, {} in B",
                d.coordinate,
                short_number(d.values[0]),
                short_number(d.values[1])
            )
        };
        out += &format!(
            "  {what}: A has `{}`, B has `{}` ({effect})\n",
            d.terms[0], d.terms[1]
        );
    }
    out
}

/// The operating point `--at` gives: `equilibrium` (the static equilibrium, searched for from
/// the initial positions with the other `--at` values moved), `initial` (the initial state),
/// `NAME=VALUE` and `NAME'=VALUE` pairs (SI numbers: the initial state with those moved); none
/// is the default (the equilibrium where one is found).
pub(crate) fn operating_point(at: &[String]) -> Result<OperatingPoint, Failure> {
    let mut pairs = Vec::new();
    let (mut equilibrium, mut initial) = (false, false);
    for s in at {
        match s.trim() {
            "equilibrium" => equilibrium = true,
            "initial" => initial = true,
            _ => {
                let parsed = s
                    .split_once('=')
                    .and_then(|(n, v)| Some((n.trim().to_string(), v.trim().parse::<f64>().ok()?)));
                pairs.push(parsed.ok_or_else(|| {
                    Failure::error(format!(
                        "error: `--at {s}` is not COORDINATE=NUMBER, COORDINATE'=NUMBER, `equilibrium` or `initial`\n  = help: write e.g. --at theta=0.1, --at \"theta'=0\" (SI units) or --at equilibrium"
                    ))
                })?);
            }
        }
    }
    if equilibrium && initial {
        return Err(Failure::error(
            "error: --at equilibrium and --at initial are two different points\n  = help: give one of them",
        ));
    }
    if equilibrium {
        if let Some((rate, _)) = pairs.iter().find(|(n, _)| n.ends_with('\'')) {
            return Err(Failure::error(format!(
                "error: --at {rate}=…: an equilibrium is at rest, its rates are zero\n  = help: with --at equilibrium, --at gives only coordinates, where the search starts"
            )));
        }
        return Ok(OperatingPoint::Equilibrium(pairs));
    }
    if initial || !pairs.is_empty() {
        return Ok(OperatingPoint::Given(pairs));
    }
    Ok(OperatingPoint::Default)
}

/// The words for how a linearisation's point was chosen, before the point itself.
pub(crate) fn chosen_words(chosen: &sulky_mech::Chosen) -> &'static str {
    match chosen {
        sulky_mech::Chosen::Equilibrium => "the static equilibrium ",
        sulky_mech::Chosen::NoEquilibrium(_) => "the initial state ",
        sulky_mech::Chosen::Given => "",
    }
}

fn linearised_text(l: &sulky_mech::Linearised) -> String {
    let point: Vec<String> =
        l.at.iter()
            .map(|(c, q, v)| format!("{c} = {}, {c}' = {}", short_number(*q), short_number(*v)))
            .collect();
    let mut out = format!(
        "\nLinearised about {}{} (inputs and t at 0):\n",
        chosen_words(&l.chosen),
        point.join("; ")
    );
    if let sulky_mech::Chosen::NoEquilibrium(why) = &l.chosen {
        out += &format!(
            "note: no static equilibrium: {}\n",
            crate::flags::in_modal_flags(why)
        );
    }
    if l.matrices.m.n <= TEXT_LIMIT {
        for (name, m) in [
            ("M", &l.matrices.m),
            ("C", &l.matrices.c),
            ("K", &l.matrices.k),
        ] {
            let rows: Vec<String> = dense_rows(m)
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|&v| short_number(v))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .collect();
            out += &format!("  {name} = [{}]\n", rows.join("; "));
        }
    }
    let worst = l.static_residual.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    if worst > 1e-9 {
        out += &match &l.accelerations {
            Some(a) => format!(
                "note: this point is not an equilibrium (largest static residual {}); M, C, K are the Jacobians at the accelerations the equations give there ({}), so they describe small deviations from an accelerating motion\n",
                short_number(worst),
                l.at.iter()
                    .zip(a)
                    .map(|((c, _, _), a)| format!("{c}'' = {}", short_number(*a)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            None => format!(
                "note: this point is not an equilibrium (largest static residual {}), and its accelerations could not be solved for: M, C, K are taken at rest\n",
                short_number(worst)
            ),
        };
    }
    out
}
