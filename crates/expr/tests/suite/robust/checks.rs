//! The checks every input must pass: no panic, no hang, spans inside the text, printed text
//! that reads back.

use std::panic::{self, AssertUnwindSafe};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use sulky_expr::{Diagnostic, Diagnostics, Pool, Scope, Severity, UnitExpr, UnitResolver};

/// The longest one input may take before it counts as a hang. It catches hangs only: the
/// machines are shared, the tests built at opt-level 1, and the worst inputs take about half a
/// second; what bounds the work is deterministic (see `derivatives_stop_within_their_work_budget`).
pub const HANG: Duration = Duration::from_secs(5);

// ---------------------------------------------------------------------------------------------
// The checks
// ---------------------------------------------------------------------------------------------

/// A unit table small enough to know by heart: metres, seconds, kilograms, feet. Every other
/// unit name is an error at its span.
pub struct ToyUnits;

impl UnitResolver for ToyUnits {
    fn si_factor(&self, unit: &UnitExpr) -> Result<f64, Diagnostic> {
        let mut factor = 1.0f64;
        for f in &unit.factors {
            let one: f64 = match f.name.as_str() {
                "m" | "s" | "kg" => 1.0,
                "ft" => 0.3048,
                "g" => 1e-3,
                _ => {
                    return Err(Diagnostic::error(
                        format!("unknown unit `{}`", f.name),
                        f.span,
                    ));
                }
            };
            factor *= one.powi(f.power.clamp(-64, 64));
        }
        Ok(factor)
    }
}

/// A scope with units, one loop variable `i = 2` and parameters (names starting with `k`) that
/// do not vary in time.
pub fn rich_scope() -> Scope<'static> {
    Scope {
        units: &ToyUnits,
        index: &|name| (name == "i").then_some(2.0),
        time_varying: &|name| !name.starts_with('k'),
    }
}

/// One broken property of one input.
#[derive(Debug)]
pub struct Failure {
    /// What kind of property broke, for grouping.
    pub kind: String,
    /// The details.
    pub detail: String,
}

pub fn failure(kind: impl Into<String>, detail: impl Into<String>) -> Failure {
    Failure {
        kind: kind.into(),
        detail: detail.into(),
    }
}

/// `message` without its `quoted` parts, which repeat the user's own names (`Rule2` is a fine
/// variable name).
pub fn unquoted(message: &str) -> String {
    message.split('`').step_by(2).collect()
}

/// Checks diagnostics reported about `text` at `stage`, and that they render.
pub fn check_diagnostics(text: &str, diags: &Diagnostics, stage: &str) -> Result<(), Failure> {
    if diags.0.is_empty() {
        return Err(failure(
            format!("{stage}: error without diagnostics"),
            format!("{text:?}"),
        ));
    }
    for d in &diags.0 {
        let s = d.span;
        if d.severity == Severity::Error {
            if !(s.start <= s.end && s.end <= text.len()) {
                return Err(failure(
                    format!("{stage}: span outside the input"),
                    format!(
                        "{text:?} ({} bytes): span {s:?} for {:?}",
                        text.len(),
                        d.message
                    ),
                ));
            }
            if !(text.is_char_boundary(s.start) && text.is_char_boundary(s.end)) {
                return Err(failure(
                    format!("{stage}: span splits a character"),
                    format!("{text:?}: span {s:?} for {:?}", d.message),
                ));
            }
        }
        if d.message.trim().is_empty() {
            return Err(failure(
                format!("{stage}: empty message"),
                format!("{text:?}"),
            ));
        }
        if unquoted(&d.message).contains("Rule") {
            return Err(failure(
                format!("{stage}: grammar rule in message"),
                format!("{text:?}: {:?}", d.message),
            ));
        }
        let one = d.render(text, "expr");
        if !one.contains(&d.message) {
            return Err(failure(
                format!("{stage}: rendering lacks the message"),
                format!("{text:?}: {one:?}"),
            ));
        }
    }
    let all = diags.render(text, "expr");
    if all.is_empty() || diags.to_string().is_empty() {
        return Err(failure(
            format!("{stage}: empty rendering"),
            format!("{text:?}"),
        ));
    }
    Ok(())
}

/// The whole pipeline on `src` under `scope`.
pub fn check_with(src: &str, scope: &Scope, scope_name: &str) -> Result<(), Failure> {
    let ast = match sulky_expr::parse(src) {
        Ok(ast) => ast,
        Err(diags) => return check_diagnostics(src, &diags, "parse"),
    };
    let mut pool = Pool::new();
    let expr = match pool.lower(&ast, scope) {
        Ok(expr) => expr,
        Err(diags) => return check_diagnostics(src, &diags, "lower"),
    };
    let text = pool.to_text(expr);
    let latex = pool.to_latex(expr);
    if text.is_empty() || latex.is_empty() {
        return Err(failure(
            "print: empty",
            format!("{src:?}: text {text:?}, latex {latex:?}"),
        ));
    }
    match pool.parse(&text, scope) {
        Ok(again) if again == expr => Ok(()),
        Ok(again) => Err(failure(
            format!("round trip ({scope_name} scope): reads back as another expression"),
            format!(
                "{src:?} prints as {text:?}, which reads back as {:?}",
                pool.to_text(again)
            ),
        )),
        Err(diags) => {
            check_diagnostics(&text, &diags, "re-parse")?;
            Err(failure(
                format!("round trip ({scope_name} scope): printed text does not parse"),
                format!("{src:?} prints as {text:?}, which gives: {diags}"),
            ))
        }
    }
}

/// The pipeline under the default scope (no units, no loop variables) and a richer one.
pub fn check(src: &str) -> Result<(), Failure> {
    check_with(src, &Scope::default(), "default")?;
    check_with(src, &rich_scope(), "rich")
}

/// `check`, with panics turned into failures.
pub fn check_catching(src: &str) -> Result<(), Failure> {
    match panic::catch_unwind(AssertUnwindSafe(|| check(src))) {
        Ok(result) => result,
        Err(payload) => {
            let message = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_else(|| "a non-string panic".to_string());
            Err(failure("panic", format!("{src:?}: {message}")))
        }
    }
}

/// Short enough to show in a failure message.
pub fn shown(s: &str) -> String {
    const MAX: usize = 300;
    if s.len() <= MAX {
        return s.to_string();
    }
    let mut end = MAX;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}... ({} bytes)", &s[..end], s.len())
}

/// Runs `check` on every input on a worker thread (default stack size, as a library caller's
/// thread has), failing on the first input that takes longer than [`HANG`], and with every
/// broken property grouped by kind, the shortest examples first.
pub fn run_all(inputs: Vec<String>) {
    let count = inputs.len();
    let (tx, rx) = mpsc::channel::<(usize, Result<(), Failure>)>();
    let worker_inputs = inputs.clone();
    let _worker = thread::spawn(move || {
        for (i, src) in worker_inputs.iter().enumerate() {
            if tx.send((i, check_catching(src))).is_err() {
                return;
            }
        }
    });
    let mut failures: Vec<(usize, Failure)> = Vec::new();
    let started = Instant::now();
    for (expected, src) in inputs.iter().enumerate() {
        match rx.recv_timeout(HANG) {
            Ok((i, result)) => {
                assert_eq!(i, expected);
                if let Err(f) = result {
                    failures.push((i, f));
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                panic!(
                    "input #{expected} took longer than {HANG:?} (a hang): {:?}",
                    shown(src)
                )
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => panic!(
                "the worker died at input #{expected} (a stack overflow aborts the whole test \
                 process instead): {:?}",
                shown(src)
            ),
        }
    }
    let elapsed = started.elapsed();
    eprintln!("{count} inputs checked in {elapsed:?}");
    if failures.is_empty() {
        return;
    }
    let mut kinds: Vec<String> = failures.iter().map(|(_, f)| f.kind.clone()).collect();
    kinds.sort();
    kinds.dedup();
    let mut report = format!("{} of {count} inputs break a property:\n", failures.len());
    for kind in kinds {
        let mut examples: Vec<&(usize, Failure)> =
            failures.iter().filter(|(_, f)| f.kind == kind).collect();
        let n = examples.len();
        examples.sort_by_key(|(i, _)| (inputs[*i].len(), *i));
        report += &format!("\n{kind}: {n} inputs, for example\n");
        for (i, f) in examples.into_iter().take(3) {
            report += &format!("  #{i}: {}\n", shown(&f.detail));
        }
    }
    panic!("{report}");
}

/// `check` on one input, on its own thread so that a hang fails after [`HANG`] instead of
/// holding the test run.
pub fn assert_robust(src: &str) {
    let (tx, rx) = mpsc::channel();
    let owned = src.to_string();
    let started = Instant::now();
    let _worker = thread::spawn(move || {
        let _ = tx.send(check_catching(&owned));
    });
    match rx.recv_timeout(HANG) {
        Ok(Ok(())) => {}
        Ok(Err(f)) => panic!("{}: {}", f.kind, f.detail),
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!(
                "hang: {:?} still running after {:?}",
                shown(src),
                started.elapsed()
            )
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("the check of {:?} died", shown(src)),
    }
}
