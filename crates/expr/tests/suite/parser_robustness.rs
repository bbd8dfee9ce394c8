//! Robustness of the expression pipeline against random and hostile text.
//!
//! Over ten thousand inputs (hand-picked hostile ones, families of them at and past the limits,
//! random token soups over the grammar's alphabet, random characters, and random well-formed
//! expressions with small mutations) go through `parse`; those that parse are lowered, printed
//! as text and LaTeX, and the text is parsed again, which must give the same handle in the same
//! pool. Every input must finish without a panic within a second, and every error diagnostic must
//! lie inside the text it is about (whole characters), say what is wrong in words (never a
//! grammar rule name) and render.
//!
//! The named tests at the end are the bugs fuzzing found (`fuzz/`), each with its exact input,
//! marked `// found by fuzzing`.

use crate::robust;

use std::time::Instant;

use robust::checks::*;
use robust::inputs::*;

// ---------------------------------------------------------------------------------------------
// The sweep
// ---------------------------------------------------------------------------------------------

#[test]
fn ten_thousand_random_and_hostile_inputs() {
    let inputs = all_inputs();
    assert!(inputs.len() >= 10_000, "only {} inputs", inputs.len());
    run_all(inputs);
}

#[test]
fn generated_expressions_are_well_formed() {
    // The generator must produce what the grammar accepts, or the sweep tests less than it says.
    let mut rng = Rng(7);
    for _ in 0..500 {
        let mut budget = 2;
        let src = expression(&mut rng, 3, &mut budget);
        if let Err(e) = sulky_expr::parse(&src) {
            panic!("{src:?} does not parse: {}", e.render(&src, "expr"));
        }
    }
}

#[test]
fn hostile_inputs_are_refused_quickly() {
    for src in [
        format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000)),
        format!("{}x", "-".repeat(100_000)),
        vec!["x"; 100_000].join("^"),
        format!("{}1{}", "x[".repeat(50_000), "]".repeat(50_000)),
        "x".repeat(sulky_expr::parse::MAX_LEN + 1),
    ] {
        let started = Instant::now();
        let e = sulky_expr::parse(&src).expect_err("hostile input must be refused");
        assert!(
            started.elapsed() < HANG,
            "{:?} took {:?}",
            shown(&src),
            started.elapsed()
        );
        check_diagnostics(&src, &e, "parse").unwrap_or_else(|f| panic!("{}: {}", f.kind, f.detail));
    }
}

#[test]
fn nesting_at_the_limit_parses_lowers_and_prints() {
    // Depth 200 is allowed; everything after parsing recurses on it too.
    for src in [
        format!("{}x{}", "(".repeat(200), ")".repeat(200)),
        format!("{}x{}", "sin(".repeat(199), ")".repeat(199)),
        format!("{}x", "-".repeat(199)),
        format!("{}1{}", "x[".repeat(199), "]".repeat(199)),
        format!("{}x{}", "(-".repeat(100), ")".repeat(100)),
    ] {
        assert!(sulky_expr::parse(&src).is_ok(), "{:?}", shown(&src));
        assert_robust(&src);
    }
}
