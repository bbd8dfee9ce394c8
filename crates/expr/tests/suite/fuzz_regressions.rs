//! The bugs fuzzing (`fuzz/`) found in the parser, lowering and printing, each with its exact
//! input, kept as regression tests.

use crate::robust;

use sulky_expr::{Pool, Scope};

use robust::checks::*;

// ---------------------------------------------------------------------------------------------
// Bugs found by fuzzing, each kept as a regression test
// ---------------------------------------------------------------------------------------------

// found by fuzzing
#[test]
fn syntax_error_at_the_end_has_a_span_inside_the_input() {
    // A syntax error at the end of the input (pest's position `len`) gets the span
    // `len..len + 1`, one byte past the end: `-2*2*` gives 5..6.
    for src in ["-2*2*", "x +", "2^", "sin(x) *", "1e"] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn syntax_error_at_a_unicode_space_covers_the_whole_character() {
    // The lexical scan lets any Unicode whitespace through, the grammar does not, and the error
    // span is one byte wide: it ends inside the two-byte U+00A0.
    for src in ["x\u{a0}y", "x +\u{a0}", "x\u{3000}y"] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn overflowing_numbers_do_not_print_as_inf() {
    // Lowering folds sums, and coefficients of products it does not see as numbers, to ±inf or
    // NaN, which print as `inf` / `NaN` and do not read back.
    for src in [
        "1e308+1e308",
        "1e308*x+1e308*x",
        "(1e200*x)*(1e200*y)",
        "(1e308+1e308) - (1e308+1e308)",
        ".30^-1e308-+1e308    +-2",
    ] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn negative_powers_of_numbers_read_back() {
    // `0^-2` stays a power (it has no value) and prints as `1/0^2`; reading that back folds
    // `0^2` to 0 first, so it becomes `1/0`, another expression. Same when `b^p` underflows.
    for src in [
        "0^-2",
        "0^-0.5",
        "0^(-1/3)",
        "----1.e-69^-25",
        "bbx1^Kh-PP-Pt+5- 0^-4/-0^-0- 0^-5- 6",
        "00^- .51 -.00^- 251 -.04 -.04^30",
    ] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn derivatives_past_the_highest_order_read_back_or_are_refused() {
    // `der(2*x'''''''')` is accepted (each derivative node has order <= 8), but lowering
    // differentiates `x''''''''` once more into `x'''''''''`, which the parser then refuses.
    for src in ["der(2*x'''''''')", "(2*x'''''''')'", "der(sin(x''''''''))"] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn many_powers_in_a_flat_expression_are_not_too_deep() {
    // The depth check adds up every `^` in the input instead of the nesting of powers, so a flat
    // sum of 201 squares is refused as "nested too deeply (depth 201)". Printed derivatives
    // easily have that many, so they do not read back.
    let squares: Vec<String> = (0..201).map(|i| format!("x{i}^2")).collect();
    let src = squares.join(" + ");
    if let Err(e) = sulky_expr::parse(&src) {
        panic!("{}", e.render(&src, "expr"));
    }
    for src in [
        "-0-der(xk/s^0/pi^pi^2^lrt*ash_2/NL/N/m0/NmaxL/N3)'",
        "-0-der(xkn/NL/N/m15NN3/L5LN/5/N1m3/L5^-0^i--1)''",
    ] {
        assert_robust(src);
    }
}

// found by fuzzing
#[test]
fn power_towers_print_within_the_depth_limit() {
    // `x^x^...^x` with 102 `x` has depth 101 + 1 and parses; the printer writes the right-nested
    // exponents in parentheses, `x^(x^(...))`, and the scan counts each parenthesis and each
    // `^`, so the printed text is "nested too deeply (depth 201, limit 200)". With `-`:
    // `a^-a^-...` prints as `a^(-a^(-...))`.
    assert_robust(&vec!["x"; 102].join("^"));
    assert_robust(&vec!["a"; 102].join("^-"));
}

// found by fuzzing
#[test]
fn printed_derivatives_too_long_to_read_back_are_known_in_advance() {
    // The printer writes a shared subexpression out every time it is used, so text grows
    // exponentially with the sharing in the DAG: the second derivative of this 94-byte input
    // (9,759 nodes) prints as 16 MB, over the parser's 1 MiB limit. That is inherent in printing
    // a DAG as text; `Pool::text_len` tells callers the size before they print, and text within
    // the limit reads back.
    for src in [
        "-0-der(xk/s-0-der(xk/s^5/p^i^ph^2^l6l550r55^2^l663^i^-2)''^5/p^i^ph^2^l6l550r55^2^l663^i^-2)''",
        "(x^x^x^x^x^x)''",
        "(x^x^x)''",
    ] {
        let mut pool = Pool::new();
        let e = pool.parse(src, &Scope::default()).unwrap();
        let estimate = pool.text_len(e);
        let text = pool.to_text(e);
        assert!(
            estimate >= text.len() / 2 && estimate <= text.len() * 2,
            "{src:?}: estimate {estimate} bytes, printed {}",
            text.len()
        );
        let again = pool.parse(&text, &Scope::default());
        if text.len() <= sulky_expr::parse::MAX_LEN {
            assert_eq!(again, Ok(e), "{src:?} does not read back");
        } else {
            let err = again.unwrap_err();
            assert!(
                err.0[0].message.contains("bytes long"),
                "{}",
                err.0[0].message
            );
        }
    }
}

// found by fuzzing
#[test]
fn time_derivatives_finish_quickly() {
    // Each time derivative multiplies the size of the DAG (product and chain rules; nothing
    // bounds it): the third derivative of the fuzzer's 119-byte input lowers to 176,744 nodes in
    // 2.35 s (release build), the eighth derivative of ten nested sines (60 bytes) to 478,371
    // nodes in 4.3 s (twenty sines: minutes). Lowering should refuse such input or finish
    // within a second.
    assert_robust(
        "-\n5/der(xk/-5/fff/-kpax1x*xbhfx1x/fff/-der(xkj*p/NH/ffffffffpiNfkpax1x/fffffpiNf/f0/NL/4990/NL/499*xbh0/N906ufrL)''')''",
    );
    assert_robust(&format!("{}x{}''''''''", "sin(".repeat(10), ")".repeat(10)));
}

#[test]
fn derivatives_stop_within_their_work_budget() {
    // The cost of a derivative is the operands the sum and product constructors flatten (each
    // hashed, merged and sorted); `dt_bounded` allows 64 per node of its node budget, checked
    // before each node is differentiated, so one pass may overshoot by what that node's rules
    // build. Counted, not timed: the same on every machine.
    for src in [
        "-\n5/der(xk/-5/fff/-kpax1x*xbhfx1x/fff/-der(xkj*p/NH/ffffffffpiNfkpax1x/fffffpiNf/f0/NL/4990/NL/499*xbh0/N906ufrL)''')''".to_string(),
        format!("{}x{}''''''''", "sin(".repeat(10), ")".repeat(10)),
    ] {
        let mut pool = Pool::new();
        let parsed = pool.parse(&src, &Scope::default());
        assert!(parsed.is_err(), "{src:?} is refused");
        let allowed = 64 * sulky_expr::lower::MAX_DERIVATIVE_NODES as u64;
        assert!(
            pool.work() < 2 * allowed,
            "{src:?}: {} operands flattened, the budget is {allowed}",
            pool.work()
        );
    }
}

// found by fuzzing
#[test]
fn many_lexical_errors_render_in_linear_size() {
    // The scan reports every unclosed bracket and every bad character, with no limit, and each
    // diagnostic renders the whole (one) line and a caret line as long as its column: 5,000 `(`
    // give 5,001 diagnostics that render to 37 MB, 30,000 to 1.35 GB in 13 s (release build),
    // and a 1 MiB input (the length limit) would give petabytes.
    for bad in ["(", ")", "#"] {
        let src = bad.repeat(5_000);
        let diags = sulky_expr::parse(&src).unwrap_err();
        let rendered = diags.render(&src, "expr");
        assert!(
            rendered.len() <= 1_000 * src.len(),
            "{bad:?} x 5000: {} diagnostics render to {} bytes",
            diags.0.len(),
            rendered.len()
        );
    }
}

// found by fuzzing
#[test]
fn latex_of_a_sum_keeps_every_term() {
    // A term of a sum that is not a product or a number (a symbol, a power, a call) is written
    // as its coefficient `1`: `x - 1/3` becomes `1 - \frac{1}{3}`.
    let mut pool = Pool::new();
    for (src, want) in [
        ("x - 1/3", "x"),
        ("sin(y) + 2*z", "\\sin"),
        ("a^b + 1", "a^{b}"),
    ] {
        let e = pool.parse(src, &Scope::default()).unwrap();
        let latex = pool.to_latex(e);
        assert!(latex.contains(want), "{src:?} as LaTeX is {latex:?}");
    }
}
