//! Polynomial structure in chosen variables: degree, and the coefficients of linear and
//! quadratic forms.
//!
//! These give the matrices of equations of motion: the kinetic energy is quadratic in the
//! rates, T = ½ q'ᵀ M(q) q', so M = ∂²T/∂q'²; a linear residual r = M q'' + C q' + K q − f has
//! M, C, K as its coefficients. Coefficients are found by differentiation of the factored
//! form, never by expanding it, after a structural check that the expression really is a
//! polynomial of the claimed degree in those variables (so `sin(x)` is not mistaken for a
//! linear term).

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use smallvec::SmallVec;

use crate::hash::{FastMap, SmallMap};
use crate::pool::{Expr, Leaf, Node, Pool};

/// The coefficients of `e = constant + Σ linear[i]·v[i] + ½ Σ hessian[i][j]·v[i]·v[j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Quadratic {
    /// ∂²e/∂v_i∂v_j (symmetric; the mass matrix when `e` is a kinetic energy in the rates).
    pub hessian: Vec<Vec<Expr>>,
    /// ∂e/∂v_i at v = 0.
    pub linear: Vec<Expr>,
    /// e at v = 0.
    pub constant: Expr,
}

/// The coefficients of `e = constant + Σ linear[i]·v[i]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Linear {
    /// ∂e/∂v_i, free of every v.
    pub linear: Vec<Expr>,
    /// e at v = 0.
    pub constant: Expr,
}

/// The expression is not a polynomial of the wanted degree in the variables.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("not a polynomial of degree at most {max_degree} in the given variables")]
pub struct NotPolynomial {
    /// The highest degree asked for.
    pub max_degree: u32,
    /// The smallest sub-expression that breaks it (print it for the user).
    pub culprit: Expr,
}

impl Pool {
    /// The degree of `e` as a polynomial in `vars`, or `Err(culprit)` when it is not one
    /// (a variable inside a function, under a fractional or negative power, or in an exponent).
    pub fn degree(&self, e: Expr, vars: &[Leaf]) -> Result<u32, Expr> {
        let mut memo: SmallMap<Expr, u32> = SmallMap::default();
        let mut last = 0;
        for node in self.topological(&[e]) {
            // `topological` lists children before their parents, so each has its degree.
            let d = |c: &Expr| memo.get(*c).expect("a child is ordered before its parent");
            let deg = match self.node(node) {
                Node::Num(_) | Node::Pi => 0,
                Node::Time | Node::Sym(..) => {
                    u32::from(self.as_leaf(node).is_some_and(|l| vars.contains(&l)))
                }
                Node::Add(c) => c.iter().map(d).max().unwrap_or(0),
                Node::Mul(c) => c.iter().map(d).sum(),
                Node::Pow(b, x) => match (d(&b), d(&x), self.as_num(x)) {
                    (0, 0, _) => 0,
                    (db, 0, Some(n)) if n >= 0.0 && n.fract() == 0.0 && n <= 64.0 => db * n as u32,
                    _ => return Err(node),
                },
                Node::Call(_, c) => {
                    if c.iter().all(|x| d(x) == 0) {
                        0
                    } else {
                        return Err(node);
                    }
                }
                Node::Table(_, _, x) => {
                    if d(&x) == 0 {
                        0
                    } else {
                        return Err(node);
                    }
                }
            };
            memo.insert_new(node, deg);
            last = deg;
        }
        // The order ends with `e` itself.
        Ok(last)
    }

    /// `e` with every variable in `vars` set to 0.
    pub fn at_zero(&mut self, e: Expr, vars: &[Leaf]) -> Expr {
        let zero = self.num(0.0);
        let map: FastMap<Expr, Expr> = vars.iter().map(|&v| (self.leaf(v), zero)).collect();
        self.substitute_in_terms(e, &map)
    }

    /// [`Pool::substitute`], with a shortcut for a sum: its terms that vanish (a key that `map`
    /// sends to 0, a product with such a factor, a sum of such terms) are dropped without
    /// being rebuilt, most terms of a linear residual when the state is set to 0; the others
    /// are substituted. The same expression as `substitute`, which would rebuild each such
    /// term as 0 and drop it from the sum.
    pub fn substitute_in_terms<S: std::hash::BuildHasher>(
        &mut self,
        e: Expr,
        map: &std::collections::HashMap<Expr, Expr, S>,
    ) -> Expr {
        let Node::Add(terms) = self.node(e) else {
            return self.substitute(e, map);
        };
        let terms: SmallVec<[Expr; 8]> = SmallVec::from_slice(terms);
        let mut kept: SmallVec<[Expr; 8]> = SmallVec::with_capacity(terms.len());
        let mut changed = false;
        for t in terms {
            if self.vanishes(t, map) {
                changed = true;
                continue;
            }
            let z = self.substitute(t, map);
            changed |= z != t;
            kept.push(z);
        }
        if changed { self.add(kept) } else { e }
    }

    /// Whether `e` is 0 once the keys of `map` are replaced: a key sent to 0, a product with
    /// such a factor (a product with a factor 0 is 0), or a sum of such terms.
    fn vanishes<S: std::hash::BuildHasher>(
        &self,
        e: Expr,
        map: &std::collections::HashMap<Expr, Expr, S>,
    ) -> bool {
        map.get(&e).is_some_and(|&v| self.is_num(v, 0.0))
            || match self.node(e) {
                Node::Mul(f) => f.iter().any(|&x| self.vanishes(x, map)),
                Node::Add(t) => t.iter().all(|&x| self.vanishes(x, map)),
                _ => false,
            }
    }

    /// The coefficients of `e` as a linear form in `vars`.
    pub fn linear_form(&mut self, e: Expr, vars: &[Leaf]) -> Result<Linear, NotPolynomial> {
        self.check_degree(e, vars, 1)?;
        let linear = self.gradient(e, vars);
        let constant = self.at_zero(e, vars);
        Ok(Linear { linear, constant })
    }

    /// The coefficients of `e` as a quadratic form in `vars`.
    pub fn quadratic_form(&mut self, e: Expr, vars: &[Leaf]) -> Result<Quadratic, NotPolynomial> {
        self.check_degree(e, vars, 2)?;
        let gradient = self.gradient(e, vars);
        let n = vars.len();
        let mut hessian = vec![Vec::with_capacity(n); n];
        for i in 0..n {
            let row = self.gradient(gradient[i], &vars[i..]);
            for j in 0..n {
                let h = if j < i { hessian[j][i] } else { row[j - i] };
                hessian[i].push(h);
            }
        }
        let linear = gradient
            .into_iter()
            .map(|g| self.at_zero(g, vars))
            .collect();
        let constant = self.at_zero(e, vars);
        Ok(Quadratic {
            hessian,
            linear,
            constant,
        })
    }

    /// ∂e/∂v for each v, differentiating only with respect to the variables `e` contains (the
    /// others give 0 at no cost), so sparse systems stay linear in their size.
    pub fn gradient(&mut self, e: Expr, vars: &[Leaf]) -> Vec<Expr> {
        let present: crate::hash::FastSet<Leaf> = self.leaves(&[e]).into_iter().collect();
        let zero = self.num(0.0);
        vars.iter()
            .map(|&v| {
                if present.contains(&v) {
                    self.diff(e, v)
                } else {
                    zero
                }
            })
            .collect()
    }

    fn check_degree(&self, e: Expr, vars: &[Leaf], max_degree: u32) -> Result<(), NotPolynomial> {
        match self.degree(e, vars) {
            Ok(d) if d <= max_degree => Ok(()),
            Ok(_) => Err(NotPolynomial {
                max_degree,
                culprit: e,
            }),
            Err(culprit) => Err(NotPolynomial {
                max_degree,
                culprit,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scope;

    #[test]
    fn mass_matrix_of_a_kinetic_energy() {
        let mut p = Pool::new();
        // Pendulum on a cart: T = ½(M+m)x'² + m·l·cos(θ)·x'·θ' + ½m·l²·θ'².
        let t = p
            .parse(
                "1/2*(M+m)*x'^2 + m*l*cos(theta)*x'*theta' + 1/2*m*l^2*theta'^2",
                &Scope::default(),
            )
            .unwrap();
        let vars = [p.sym_leaf("x", 1), p.sym_leaf("theta", 1)];
        let q = p.quadratic_form(t, &vars).unwrap();
        let text: Vec<Vec<String>> = q
            .hessian
            .iter()
            .map(|r| r.iter().map(|&e| p.to_text(e)).collect())
            .collect();
        assert_eq!(
            text,
            [["M + m", "l*m*cos(theta)"], ["l*m*cos(theta)", "l^2*m"]]
        );
        assert!(q.linear.iter().all(|&e| p.is_num(e, 0.0)));
        assert!(p.is_num(q.constant, 0.0));
    }

    #[test]
    fn non_polynomials_are_refused_with_the_culprit() {
        let mut p = Pool::new();
        let e = p.parse("k*x^2 + sin(x)", &Scope::default()).unwrap();
        let x = p.sym_leaf("x", 0);
        let err = p.quadratic_form(e, &[x]).unwrap_err();
        assert_eq!(p.to_text(err.culprit), "sin(x)");
        let cubic = p.parse("x^3", &Scope::default()).unwrap();
        assert!(p.quadratic_form(cubic, &[x]).is_err());
        let lin = p.parse("2*x + 3*y + sin(t)", &Scope::default()).unwrap();
        let y = p.sym_leaf("y", 0);
        let l = p.linear_form(lin, &[x, y]).unwrap();
        assert_eq!(p.to_text(l.constant), "sin(t)");
        assert!(p.is_num(l.linear[1], 3.0));
    }

    /// The shortcut that drops a sum's vanishing terms unbuilt gives `substitute`'s
    /// expression, whether a key is sent to 0 or to another expression (an input's
    /// definition), a product vanishes through a factor that is itself a vanishing sum, or
    /// nothing changes.
    #[test]
    fn substituting_in_terms_is_substituting() {
        let mut p = Pool::new();
        let scope = Scope::default();
        let zero = p.num(0.0);
        let x = p.sym_leaf("x", 0);
        let v = p.sym_leaf("x", 1);
        let u = p.sym_leaf("u", 0);
        let definition = p.parse("F*sin(w*t)", &scope).unwrap();
        let mut map: FastMap<Expr, Expr> = FastMap::default();
        map.insert(p.leaf(x), zero);
        map.insert(p.leaf(v), zero);
        map.insert(p.leaf(u), definition);
        for text in [
            "m*x'' + 2*k*x - k*y + c*x' - u",
            "k*x + (x + x')*c + 3*u*u + sin(x) + g",
            "k*x*u + c*x'",
            "a*y + b",
            "x",
            "u",
            "k*(x - u)",
        ] {
            let e = p.parse(text, &scope).unwrap();
            let want = p.substitute(e, &map);
            let got = p.substitute_in_terms(e, &map);
            assert_eq!(
                got,
                want,
                "{text}: {} vs {}",
                p.to_text(got),
                p.to_text(want)
            );
        }
        let e = p.parse("k*x + (x + x')*c + 3*u + g", &scope).unwrap();
        let f = p.substitute_in_terms(e, &map);
        assert_eq!(p.to_text(f), "3*F*sin(w*t) + g");
    }
}
