//! The Pythagorean identity in sums: c·X·sin(u)² + c·X·cos(u)² → c·X.
//!
//! Planar kinematics make it everywhere: a point at distance l on a turning body has
//! |p'|² = l²·φ'²·(sin²φ + cos²φ), and without the identity every mass matrix and printed
//! equation of a tree carries the pair. Only terms whose numeric coefficients are equal are
//! merged (the identity needs no more), so the rewrite is exact and cheap: a sum is scanned
//! for squared cosines only when it has two or more terms.

use smallvec::SmallVec;

use super::{Expr, Node, Pool};
use crate::func::Func;

impl Pool {
    /// The terms of a sum with every pair c·X·cos(u)² and c·X·sin(u)² replaced by c·X, or
    /// `None` when there is no such pair. `terms` are (the term without its number, the term).
    pub(super) fn pythagoras(&mut self, terms: &[(Expr, Expr)]) -> Option<SmallVec<[Expr; 8]>> {
        if terms.len() < 2 {
            return None;
        }
        let mut used: SmallVec<[bool; 8]> = SmallVec::from_elem(false, terms.len());
        let mut merged: SmallVec<[Expr; 8]> = SmallVec::new();
        for i in 0..terms.len() {
            if used[i] {
                continue;
            }
            let Some((u, others)) = self.squared_cosine(terms[i].0) else {
                continue;
            };
            let sine = self.call(Func::Sin, &[u]);
            let sine2 = self.powf(sine, 2.0);
            let partner = self.mul(others.iter().copied().chain([sine2]));
            let c = self.coefficient(terms[i].1);
            let found = (0..terms.len()).find(|&j| {
                j != i && !used[j] && terms[j].0 == partner && self.coefficient(terms[j].1) == c
            });
            if let Some(j) = found {
                used[i] = true;
                used[j] = true;
                let rest = self.mul(others);
                let scaled = self.num(c);
                merged.push(self.mul([scaled, rest]));
            }
        }
        if merged.is_empty() {
            return None;
        }
        merged.extend(
            terms
                .iter()
                .zip(&used)
                .filter(|(_, u)| !**u)
                .map(|(&(_, t), _)| t),
        );
        Some(merged)
    }

    /// `(u, the other factors)` when `e` is cos(u)² or a product with one factor cos(u)².
    fn squared_cosine(&self, e: Expr) -> Option<(Expr, SmallVec<[Expr; 8]>)> {
        let cosine = |pool: &Pool, f: Expr| match pool.node(f) {
            Node::Pow(base, exponent) if pool.is_num(exponent, 2.0) => match pool.node(base) {
                Node::Call(Func::Cos, args) if args.len() == 1 => Some(args[0]),
                _ => None,
            },
            _ => None,
        };
        if let Some(u) = cosine(self, e) {
            return Some((u, SmallVec::new()));
        }
        let Node::Mul(factors) = self.node(e) else {
            return None;
        };
        let at = factors.iter().position(|&f| cosine(self, f).is_some())?;
        let u = cosine(self, factors[at])?;
        let others = factors
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != at)
            .map(|(_, &f)| f)
            .collect();
        Some((u, others))
    }
}

#[cfg(test)]
mod tests {
    use crate::Pool;
    use crate::func::Func;

    #[test]
    fn sine_and_cosine_squared_with_equal_coefficients_sum_to_one() {
        let mut p = Pool::new();
        let (l, phi, w) = (p.sym("l", 0), p.sym("phi", 0), p.sym("phi", 1));
        let (s, c) = (p.call(Func::Sin, &[phi]), p.call(Func::Cos, &[phi]));
        let (s2, c2) = (p.powf(s, 2.0), p.powf(c, 2.0));
        let l2 = p.powf(l, 2.0);
        let w2 = p.powf(w, 2.0);
        // l²·φ'²·sin²φ + l²·φ'²·cos²φ + 3 = l²·φ'² + 3
        let a = p.mul([l2, w2, s2]);
        let b = p.mul([l2, w2, c2]);
        let three = p.num(3.0);
        let sum = p.add([a, b, three]);
        let want = p.mul([l2, w2]);
        let want = p.add([want, three]);
        assert_eq!(sum, want, "{}", p.to_text(sum));
        // The bare pair is 1, and merged terms combine with their like terms: 2·sin² + 2·cos²
        // + l² − 2 = l².
        let two = p.num(2.0);
        let (a, b) = (p.mul([two, s2]), p.mul([two, c2]));
        let minus_two = p.num(-2.0);
        assert_eq!(p.add([s2, c2]), p.num(1.0));
        assert_eq!(p.add([a, b, l2, minus_two]), l2);
        // Unequal coefficients, other arguments, or other powers are left alone.
        let a = p.mul([two, s2]);
        let kept = p.add([a, c2]);
        assert!(p.to_text(kept).contains("sin"), "{}", p.to_text(kept));
        let (c_other, s_three) = (p.call(Func::Cos, &[w]), p.powf(s, 3.0));
        let c_other2 = p.powf(c_other, 2.0);
        let other = p.add([s2, c_other2]);
        assert!(
            p.to_text(other).contains("cos(phi')"),
            "{}",
            p.to_text(other)
        );
        let cubed = p.add([s_three, c2]);
        assert!(
            p.to_text(cubed).contains("sin(phi)^3"),
            "{}",
            p.to_text(cubed)
        );
    }
}
