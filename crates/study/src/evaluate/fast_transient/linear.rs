//! Which metric parts the written-out exact discretisation of [`super`] takes: those linear in
//! the state, g·[q, q'] + g₀ with numeric g and g₀, or the absolute value of one for `peak`.

use sulky_expr::{Expr, Func, Leaf, Node, Pool};

/// A metric part that is linear in the state: g·[q, q'] + g₀, its absolute value (`peak`
/// only), reduced by maximum or root mean square.
#[derive(Clone, Debug)]
pub(crate) struct LinearPart {
    pub(super) g: Vec<f64>,
    pub(super) g0: f64,
    pub(super) abs: bool,
    pub(super) rms: bool,
}

/// `e` (a pool expression over [q, q', parameters], every parameter but the swept ones already
/// substituted) as a linear part; None when it is not g·[q, q'] + g₀ with numeric g and g₀
/// (or that inside one `abs`).
pub(crate) fn linear_part(
    pool: &mut Pool,
    e: Expr,
    states: &[Leaf],
    rms: bool,
) -> Option<LinearPart> {
    let (inner, abs) = match pool.node(e) {
        Node::Call(Func::Abs, args) if !rms => (args[0], true),
        _ => (e, false),
    };
    let grads = pool.gradient(inner, states);
    let g = grads
        .iter()
        .map(|&d| pool.as_num(d))
        .collect::<Option<Vec<f64>>>()?;
    let zero = pool.num(0.0);
    let mut at_rest = std::collections::HashMap::new();
    for &l in states {
        let s = pool.leaf(l);
        at_rest.insert(s, zero);
    }
    let g0 = pool.substitute(inner, &at_rest);
    let g0 = pool.as_num(g0)?;
    // Linear exactly: L − g·x − g₀ must vanish identically.
    let mut terms = vec![inner];
    for (&gi, &l) in g.iter().zip(states) {
        let x = pool.leaf(l);
        let c = pool.num(-gi);
        terms.push(pool.mul(vec![c, x]));
    }
    terms.push(pool.num(-g0));
    let rest = pool.add(terms);
    pool.is_num(rest, 0.0)
        .then_some(LinearPart { g, g0, abs, rms })
}
