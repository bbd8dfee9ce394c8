//! Bad input never panics: every prefix of a real model, and every model with one character
//! removed, loads or fails with diagnostics whose spans lie inside the file.

use sulky_model::load_str;

const SOURCES: [&str; 2] = [
    include_str!("../../../../models/examples/sdof.yaml"),
    "sulky: 1\nparameters:\n  n: 4\n  k: 1 [N/m]\ncoordinates:\n  x: {count: n}\ncomponents:\n  - type: spring\n    for: i in 1..n-1\n    between:\n      - x[i]\n      - x[i+1]\n    stiffness: k\nlagrangian:\n  kinetic: \"1/2*1 [kg]*x[1]'^2\"\n",
];

fn check(text: &str) {
    if let Err(e) = load_str(text, "model.yaml", &[]) {
        assert!(!e.diagnostics.0.is_empty());
        for d in &e.diagnostics.0 {
            assert!(
                d.span.start <= d.span.end && d.span.end <= text.len(),
                "{d:?} in {text:?}"
            );
            assert!(d.help.is_some(), "{d:?}");
        }
        let _ = e.to_string();
    }
}

#[test]
fn every_prefix_loads_or_fails_cleanly() {
    for src in SOURCES {
        for (i, _) in src.char_indices() {
            check(&src[..i]);
        }
    }
}

#[test]
fn every_single_character_deletion_loads_or_fails_cleanly() {
    for src in SOURCES {
        for (i, c) in src.char_indices() {
            let mut s = src.to_string();
            s.replace_range(i..i + c.len_utf8(), "");
            check(&s);
        }
    }
}

#[test]
fn odd_documents() {
    for text in [
        "42",
        "- 1\n- 2\n",
        "~",
        "sulky: 1",
        "sulky: [1]",
        "sulky: 1\ncoordinates: {x: 1}\n",
        "sulky: 1\ncomponents: [{type: spring, between: [x]}]\n",
        "sulky: 1\n\tparameters: 1\n",
        "sulky: 1\nparameters:\n  é: 1\n",
        "sulky: 1\ncoordinates:\n  x: {count: 1e12}\nmatrices: {M: [[1]]}\n",
        "sulky: 1\ncoordinates:\n  x: {unit: \"m^1000000000\"}\nmatrices: {M: [[1]]}\n",
        "sulky: 1\nparameters:\n  a: a\ncoordinates:\n  x: {}\nmatrices: {M: [[a]]}\n",
        "sulky: 1\ncoordinates:\n  x: {}\ncomponents:\n  - {type: mass, for: i in 1..100000000000, at: x, value: \"1 [kg]\"}\n",
    ] {
        check(text);
    }
}
