//! Splitting a function of t into a constant, a ramp and sinusoids.
//!
//! Excitations are mostly sums of `A*sin(w*t + phi)`: written on the basis
//! {1, t, sin(a·t), cos(a·t)}, with coefficients and rates free of t, such a function is known
//! for every t from a few numbers per parameter set, and its steady-state response from one
//! complex solve per rate. [`Pool::split_sinusoidal`] finds that form exactly (symbolically),
//! or says that there is none.

use std::collections::HashMap;

use crate::func::Func;
use crate::pool::{Expr, Leaf, Node, Pool};

/// f(t) = constant + ramp·t + Σ_k (on_sin_k·sin(rate_k·t) + on_cos_k·cos(rate_k·t)), every
/// coefficient and rate free of t.
#[derive(Clone, Debug, PartialEq)]
pub struct Sinusoidal {
    /// The part free of t.
    pub constant: Expr,
    /// The coefficient of t.
    pub ramp: Expr,
    /// One entry per distinct rate expression, in order of first appearance.
    pub terms: Vec<Sinusoid>,
}

/// on_sin·sin(rate·t) + on_cos·cos(rate·t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid {
    /// The angular rate a (free of t; any sign).
    pub rate: Expr,
    /// The coefficient of sin(a·t).
    pub on_sin: Expr,
    /// The coefficient of cos(a·t).
    pub on_cos: Expr,
}

/// Terms gathered before they are summed.
#[derive(Default)]
struct Parts {
    constant: Vec<Expr>,
    ramp: Vec<Expr>,
    /// (rate, sin terms, cos terms).
    sinusoids: Vec<(Expr, Vec<Expr>, Vec<Expr>)>,
}

impl Pool {
    /// `f` as a [`Sinusoidal`]; None when some term is not a factor free of t times 1, t,
    /// sin(a·t + b) or cos(a·t + b) (a and b free of t), or a sum of such terms: a product of
    /// sinusoids, a power of t or an exponential of t has no such form.
    ///
    /// sin(a·t + b) is written cos b·sin(a·t) + sin b·cos(a·t), and cos(a·t + b) as
    /// cos b·cos(a·t) − sin b·sin(a·t); sinusoids whose rates are the same expression are
    /// merged.
    pub fn split_sinusoidal(&mut self, f: Expr) -> Option<Sinusoidal> {
        let mut parts = Parts::default();
        let one = self.num(1.0);
        self.gather(f, one, &mut parts)?;
        let sum = |pool: &mut Pool, terms: Vec<Expr>| pool.add(terms);
        let constant = sum(self, parts.constant);
        let ramp = sum(self, parts.ramp);
        let terms = parts
            .sinusoids
            .into_iter()
            .map(|(rate, on_sin, on_cos)| Sinusoid {
                rate,
                on_sin: sum(self, on_sin),
                on_cos: sum(self, on_cos),
            })
            .collect();
        Some(Sinusoidal {
            constant,
            ramp,
            terms,
        })
    }

    /// Adds `scale`·`f` (`scale` free of t) to `parts`.
    fn gather(&mut self, f: Expr, scale: Expr, parts: &mut Parts) -> Option<()> {
        let time = self.time();
        let terms = match self.node(f) {
            Node::Add(terms) => terms.to_vec(),
            _ => vec![f],
        };
        for term in terms {
            let factors = match self.node(term) {
                Node::Mul(factors) => factors.to_vec(),
                _ => vec![term],
            };
            let (timed, mut free): (Vec<Expr>, Vec<Expr>) = factors
                .into_iter()
                .partition(|&e| self.depends_on(e, Leaf::Time));
            free.push(scale);
            let coefficient = self.mul(free);
            match timed.as_slice() {
                [] => parts.constant.push(coefficient),
                [e] if *e == time => parts.ramp.push(coefficient),
                [e] if matches!(self.node(*e), Node::Add(_)) => {
                    self.gather(*e, coefficient, parts)?;
                }
                [e] => {
                    let Node::Call(func @ (Func::Sin | Func::Cos), &[arg]) = self.node(*e) else {
                        return None;
                    };
                    // The argument is a·t + b exactly when its rate is free of t.
                    let rate = self.dt(arg, &|_| false);
                    if self.depends_on(rate, Leaf::Time) {
                        return None;
                    }
                    let mut at_zero = HashMap::new();
                    at_zero.insert(time, self.num(0.0));
                    let b = self.substitute(arg, &at_zero);
                    let (sb, cb) = (self.call(Func::Sin, &[b]), self.call(Func::Cos, &[b]));
                    let (on_sin, on_cos) = match func {
                        Func::Sin => (
                            self.mul(vec![cb, coefficient]),
                            self.mul(vec![sb, coefficient]),
                        ),
                        _ => {
                            let minus = self.num(-1.0);
                            (
                                self.mul(vec![minus, sb, coefficient]),
                                self.mul(vec![cb, coefficient]),
                            )
                        }
                    };
                    match parts.sinusoids.iter_mut().find(|s| s.0 == rate) {
                        Some(s) => {
                            s.1.push(on_sin);
                            s.2.push(on_cos);
                        }
                        None => parts.sinusoids.push((rate, vec![on_sin], vec![on_cos])),
                    }
                }
                _ => return None,
            }
        }
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use crate::{Leaf, Pool, Scope};

    /// The split evaluates to the expression it came from, at times and parameter values
    /// that exercise every basis function.
    #[test]
    fn the_split_is_the_function() {
        let mut pool = Pool::new();
        let text = "3 + k*t - X*w^2*sin(w*t + 0.3) + 2*c*X*w*cos(w*t) + (sin(2*t) + a)*b";
        let f = pool.parse(text, &Scope::default()).unwrap();
        let s = pool.split_sinusoidal(f).expect("splits");
        // w and 2 are the two rates; sin(w t + 0.3) and cos(w t) share one.
        assert_eq!(s.terms.len(), 2, "{s:?}");
        let values: Vec<(Leaf, f64)> = [
            ("k", 1.5),
            ("X", 0.4),
            ("w", 23.7),
            ("c", 0.2),
            ("a", -0.7),
            ("b", 1.9),
        ]
        .iter()
        .map(|&(name, v)| (pool.sym_leaf(name, 0), v))
        .collect();
        for t in [0.0, 0.37, 1.9, 12.5] {
            let at = |leaf: Leaf| match leaf {
                Leaf::Time => Some(t),
                _ => values.iter().find(|(l, _)| *l == leaf).map(|&(_, v)| v),
            };
            let want = pool.eval(f, &at).unwrap();
            let get = |pool: &Pool, e| pool.eval(e, &at).unwrap();
            let mut got = get(&pool, s.constant) + get(&pool, s.ramp) * t;
            for term in &s.terms {
                let a = get(&pool, term.rate);
                got += get(&pool, term.on_sin) * (a * t).sin()
                    + get(&pool, term.on_cos) * (a * t).cos();
            }
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "t = {t}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn products_of_sinusoids_and_powers_of_t_do_not_split() {
        let mut pool = Pool::new();
        for text in ["sin(t)*cos(t)", "t^2", "exp(t)", "sin(t^2)", "t*sin(t)"] {
            let f = pool.parse(text, &Scope::default()).unwrap();
            assert!(pool.split_sinusoidal(f).is_none(), "{text}");
        }
    }
}
