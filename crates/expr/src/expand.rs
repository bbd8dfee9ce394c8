//! Expansion: products of sums multiplied out and like terms merged, so that terms which cancel
//! vanish (`m*(a*b) - m*(a*b + c)` → `-c*m`). Used to print equations in the same collected
//! form as the matrices. Expansion can grow an expression exponentially, so it stops at a
//! budget of terms and reports that instead of producing something unreadable.

use crate::hash::FastMap;
use crate::pool::{Expr, Node, Pool};

/// The most terms an expansion may produce (per sum built along the way).
pub const EXPAND_BUDGET: usize = 400;

impl Pool {
    /// `e` with every product of sums multiplied out, and integer powers 2 to 4 of sums too
    /// (function arguments are left as they are); `None` when a sum would exceed
    /// [`EXPAND_BUDGET`] terms.
    pub fn expand(&mut self, e: Expr) -> Option<Expr> {
        let mut memo: FastMap<Expr, Expr> = FastMap::default();
        for node in self.topological(&[e]) {
            let expanded = match self.node(node) {
                Node::Add(terms) => {
                    let terms: Vec<Expr> = terms.iter().map(|t| memo[t]).collect();
                    let sum = self.add(terms);
                    if self.terms(sum).len() > EXPAND_BUDGET {
                        return None;
                    }
                    sum
                }
                Node::Mul(factors) => {
                    let factors: Vec<Expr> = factors.iter().map(|f| memo[f]).collect();
                    self.multiply_out(&factors)?
                }
                Node::Pow(base, exponent) => {
                    let base = memo[&base];
                    match self.as_num(exponent) {
                        Some(n) if (2.0..=4.0).contains(&n) && n.fract() == 0.0 => {
                            let factors = vec![base; n as usize];
                            self.multiply_out(&factors)?
                        }
                        _ => {
                            let exponent = memo[&exponent];
                            self.pow(base, exponent)
                        }
                    }
                }
                _ => node,
            };
            memo.insert(node, expanded);
        }
        Some(memo[&e])
    }

    /// The terms of a sum (the expression itself when it is not one).
    pub fn terms(&self, e: Expr) -> Vec<Expr> {
        match self.node(e) {
            Node::Add(t) => t.to_vec(),
            _ => vec![e],
        }
    }

    /// The product of `factors` with every sum among them distributed.
    fn multiply_out(&mut self, factors: &[Expr]) -> Option<Expr> {
        let mut terms: Vec<Expr> = vec![self.num(1.0)];
        for &f in factors {
            let parts = self.terms(f);
            if terms.len() * parts.len() > EXPAND_BUDGET {
                return None;
            }
            let mut next = Vec::with_capacity(terms.len() * parts.len());
            for &t in &terms {
                for &p in &parts {
                    next.push(self.mul([t, p]));
                }
            }
            terms = next;
        }
        Some(self.add(terms))
    }
}

#[cfg(test)]
mod tests {
    use crate::pool::Pool;

    fn expanded(text: &str) -> String {
        let mut pool = Pool::new();
        let e = pool.parse(text, &crate::Scope::default()).unwrap();
        let x = pool.expand(e).unwrap();
        pool.to_text(x)
    }

    #[test]
    fn terms_that_cancel_vanish_and_like_terms_merge() {
        assert_eq!(expanded("m*(a*b) - m*(a*b + c)"), "-c*m");
        assert_eq!(expanded("x*(y + z) - x*y"), "x*z");
        assert_eq!(expanded("(a + b)^2 - a^2 - b^2"), "2*a*b");
        // Function arguments are kept; the products around them are multiplied out.
        assert_eq!(
            expanded("2*sin(a - b)*(x + y)"),
            "2*x*sin(a - b) + 2*y*sin(a - b)"
        );
    }

    #[test]
    fn a_product_too_large_to_expand_is_refused() {
        let big = (0..12)
            .map(|i| format!("(a{i} + b{i})"))
            .collect::<Vec<_>>()
            .join("*");
        let mut pool = Pool::new();
        let e = pool.parse(&big, &crate::Scope::default()).unwrap();
        assert!(pool.expand(e).is_none());
    }
}
