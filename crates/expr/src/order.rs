//! The canonical order of expressions, used to sort the operands of sums and products.
//!
//! The order is structural (it does not depend on the order nodes were created in), so the
//! same expression prints the same way whatever happened before: numbers, then `pi`, symbols
//! by name and derivative order, `t`, powers, products, sums, function calls and tables. Equal
//! handles are equal expressions, so the recursion stops at the first shared child.

use std::cmp::Ordering;

use crate::pool::{Expr, Node, Pool};

fn rank(node: Node) -> u8 {
    match node {
        Node::Num(_) => 0,
        Node::Pi => 1,
        Node::Sym(..) => 2,
        Node::Time => 3,
        Node::Pow(..) => 4,
        Node::Mul(_) => 5,
        Node::Add(_) => 6,
        Node::Call(..) => 7,
        Node::Table(..) => 8,
    }
}

/// Compares two expressions in the canonical order.
pub fn compare(pool: &Pool, a: Expr, b: Expr) -> Ordering {
    if a == b {
        return Ordering::Equal;
    }
    let (na, nb) = (pool.node(a), pool.node(b));
    rank(na).cmp(&rank(nb)).then_with(|| match (na, nb) {
        (Node::Num(x), Node::Num(y)) => x.value().total_cmp(&y.value()),
        (Node::Sym(x, ox), Node::Sym(y, oy)) => {
            natural(pool.name_str(x), pool.name_str(y)).then(ox.cmp(&oy))
        }
        (Node::Pow(ba, ea), Node::Pow(bb, eb)) => {
            compare(pool, ba, bb).then_with(|| compare(pool, ea, eb))
        }
        (Node::Add(x), Node::Add(y)) | (Node::Mul(x), Node::Mul(y)) => lexicographic(pool, x, y),
        (Node::Call(fx, x), Node::Call(fy, y)) => {
            fx.cmp(&fy).then_with(|| lexicographic(pool, x, y))
        }
        (Node::Table(ix, ox, x), Node::Table(iy, oy, y)) => {
            natural(pool.table_data(ix).label(), pool.table_data(iy).label())
                .then(ix.cmp(&iy))
                .then(ox.cmp(&oy))
                .then_with(|| compare(pool, x, y))
        }
        _ => Ordering::Equal,
    })
}

/// Compares two terms of a sum (without their coefficients) as lists of factors, so that
/// `R*theta` sorts by `R` against `x1` rather than as "a product" against "a symbol".
pub fn compare_terms(pool: &Pool, a: Expr, b: Expr) -> Ordering {
    if a == b {
        return Ordering::Equal;
    }
    // The factors without numbers, read in place (this runs inside every sum's sort).
    fn factors<'a>(pool: &'a Pool, e: &'a Expr) -> &'a [Expr] {
        match pool.node(*e) {
            Node::Mul(f) => f,
            _ => std::slice::from_ref(e),
        }
    }
    let not_number = |x: &&Expr| pool.as_num(**x).is_none();
    let (fa, fb) = (factors(pool, &a), factors(pool, &b));
    let (mut ia, mut ib) = (fa.iter().filter(not_number), fb.iter().filter(not_number));
    loop {
        match (ia.next(), ib.next()) {
            (Some(&x), Some(&y)) => {
                let o = compare(pool, pool.base(x), pool.base(y)).then_with(|| compare(pool, x, y));
                if o != Ordering::Equal {
                    return o;
                }
            }
            (None, None) => return compare(pool, a, b),
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
        }
    }
}

fn lexicographic(pool: &Pool, x: &[Expr], y: &[Expr]) -> Ordering {
    for (&a, &b) in x.iter().zip(y) {
        let o = compare(pool, a, b);
        if o != Ordering::Equal {
            return o;
        }
    }
    x.len().cmp(&y.len())
}

/// Orders names so that numbers inside them compare as numbers: `x[2]` before `x[10]`,
/// `x2` before `x10`.
fn natural(a: &str, b: &str) -> Ordering {
    let (mut ia, mut ib) = (a.char_indices().peekable(), b.char_indices().peekable());
    loop {
        match (ia.peek().copied(), ib.peek().copied()) {
            (None, None) => return a.cmp(b),
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some((pa, ca)), Some((pb, cb))) => {
                if ca.is_ascii_digit() && cb.is_ascii_digit() {
                    let ea = a[pa..]
                        .find(|c: char| !c.is_ascii_digit())
                        .map_or(a.len(), |i| pa + i);
                    let eb = b[pb..]
                        .find(|c: char| !c.is_ascii_digit())
                        .map_or(b.len(), |i| pb + i);
                    let (da, db) = (
                        a[pa..ea].trim_start_matches('0'),
                        b[pb..eb].trim_start_matches('0'),
                    );
                    let o = da.len().cmp(&db.len()).then_with(|| da.cmp(db));
                    if o != Ordering::Equal {
                        return o;
                    }
                    while ia.peek().is_some_and(|&(p, _)| p < ea) {
                        ia.next();
                    }
                    while ib.peek().is_some_and(|&(p, _)| p < eb) {
                        ib.next();
                    }
                } else {
                    if ca != cb {
                        return ca.cmp(&cb);
                    }
                    ia.next();
                    ib.next();
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::natural;
    use std::cmp::Ordering;

    #[test]
    fn names_order_naturally() {
        assert_eq!(natural("x[2]", "x[10]"), Ordering::Less);
        assert_eq!(natural("x10", "x2"), Ordering::Greater);
        assert_eq!(natural("theta", "x2"), Ordering::Less);
        assert_eq!(natural("a", "ab"), Ordering::Less);
        assert_eq!(natural("x01", "x1"), Ordering::Less);
    }
}
