//! SymPy as an outside reference: every row of `tests/data/sympy_derivatives.tsv` (written by
//! `scripts/oracle/sympy_derivatives.py`, values computed by SymPy with 30 digits) must be
//! reproduced by sulky's parser, canonical DAG and symbolic derivative.

use sulky_expr::{Leaf, Pool, Scope};

const DATA: &str = include_str!("../data/sympy_derivatives.tsv");

#[test]
fn derivatives_agree_with_sympy() {
    let mut checked = 0;
    let mut failures = Vec::new();
    for line in DATA
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let cols: Vec<&str> = line.split('\t').collect();
        assert_eq!(cols.len(), 7, "malformed row: {line}");
        let num = |i: usize| {
            cols[i]
                .parse::<f64>()
                .unwrap_or_else(|_| panic!("bad number in {line}"))
        };
        let (point, value, derivative) = ([num(2), num(3), num(4)], num(5), num(6));
        let mut pool = Pool::new();
        let e = pool
            .parse(cols[0], &Scope::default())
            .unwrap_or_else(|d| panic!("{}", d.render(cols[0], "row")));
        let var = pool.sym_leaf(cols[1], 0);
        let d = pool.diff(e, var);
        let names = [
            pool.sym_leaf("x", 0),
            pool.sym_leaf("y", 0),
            pool.sym_leaf("z", 0),
        ];
        let lookup = |leaf: Leaf| names.iter().position(|&n| n == leaf).map(|i| point[i]);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-10 * (1.0 + a.abs().max(b.abs()));
        match (pool.eval(e, &lookup), pool.eval(d, &lookup)) {
            (Ok(v), Ok(dv)) if close(v, value) && close(dv, derivative) => {}
            (v, dv) => failures.push(format!(
                "{} d/d{}: sulky {v:?}, {dv:?} = {}; SymPy {value}, {derivative}",
                cols[0],
                cols[1],
                pool.to_text(d)
            )),
        }
        checked += 1;
    }
    assert!(checked >= 300, "only {checked} rows");
    assert!(
        failures.is_empty(),
        "{} of {checked} disagree:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
