//! Symbolic derivatives: partial ∂/∂x and the total time derivative d/dt.
//!
//! Both are one traversal with a different rule at the leaves. For ∂/∂x every leaf is
//! independent (`x`, `x'` and `t` are three different variables, as Lagrange's equations
//! need for ∂T/∂q'). For d/dt a time-varying symbol steps up one derivative order, so
//! d/dt f(q, q', t) = ∂f/∂t + Σ ∂f/∂q·q' + ∂f/∂q'·q'' falls out of the chain rule. Results are
//! memoised per node, so shared subexpressions are differentiated once.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use smallvec::SmallVec;

use crate::hash::FastMap;

use crate::func::Func;
use crate::pool::{Expr, Leaf, Node, Pool};

enum Wrt<'a> {
    Partial(Leaf),
    Time(&'a dyn Fn(&str) -> bool),
}

/// The operands the sum and product constructors may flatten per node that
/// [`Pool::dt_bounded`] allows.
const WORK_PER_NODE: u64 = 64;

/// What a derivative may cost: the pool's size, and the constructors' work ([`Pool::work`]).
struct Budget {
    max_nodes: usize,
    max_work: u64,
}

impl Budget {
    fn unlimited() -> Self {
        Budget {
            max_nodes: usize::MAX,
            max_work: u64::MAX,
        }
    }

    fn exhausted(&self, pool: &Pool) -> bool {
        pool.len() > self.max_nodes || pool.work() > self.max_work
    }
}

impl Pool {
    /// ∂e/∂leaf, simplified.
    ///
    /// ```
    /// use sulky_expr::{Pool, Scope};
    /// let mut pool = Pool::new();
    /// let e = pool.parse("x^3 + sin(x)", &Scope::default()).unwrap();
    /// let x = pool.sym_leaf("x", 0);
    /// let d = pool.diff(e, x);
    /// assert_eq!(pool.to_text(d), "3*x^2 + cos(x)");
    /// ```
    pub fn diff(&mut self, e: Expr, leaf: Leaf) -> Expr {
        // The memo's table is the pool's, kept between calls: most derivatives are of small
        // expressions, and a fresh table would be allocated and grown for each.
        let mut memo = std::mem::take(&mut self.diff_memo);
        memo.clear();
        let d = self.derive(e, &Wrt::Partial(leaf), &mut memo, &Budget::unlimited());
        if memo.capacity() <= 1 << 16 {
            // A table grown by one large derivative is not kept.
            self.diff_memo = memo;
        }
        d
    }

    /// The total time derivative of `e`. Symbols for which `time_varying` is false are
    /// constants; the others step up one order (`x` → `x'`).
    pub fn dt(&mut self, e: Expr, time_varying: &dyn Fn(&str) -> bool) -> Expr {
        self.derive(
            e,
            &Wrt::Time(time_varying),
            &mut FastMap::default(),
            &Budget::unlimited(),
        )
    }

    /// [`Pool::dt`], giving up with `None` once the pool would hold more than `max_nodes`
    /// nodes, or once the sum and product constructors have flattened more than 64 operands
    /// per node allowed (each is hashed, merged and sorted): repeated derivatives of nested
    /// functions grow combinatorially (a product of k factors gives k products of k factors,
    /// each sorted), and text from a user must not run for minutes.
    pub fn dt_bounded(
        &mut self,
        e: Expr,
        time_varying: &dyn Fn(&str) -> bool,
        max_nodes: usize,
    ) -> Option<Expr> {
        let allowed = max_nodes.saturating_sub(self.len()) as u64;
        let budget = Budget {
            max_nodes,
            max_work: self
                .work()
                .saturating_add(allowed.saturating_mul(WORK_PER_NODE)),
        };
        let d = self.derive(
            e,
            &Wrt::Time(time_varying),
            &mut FastMap::default(),
            &budget,
        );
        (!budget.exhausted(self)).then_some(d)
    }

    fn derive(
        &mut self,
        e: Expr,
        wrt: &Wrt,
        memo: &mut FastMap<Expr, Expr>,
        budget: &Budget,
    ) -> Expr {
        if self.is_atom(e) {
            // A number, π, t or a symbol: its derivative costs less than the memo's lookup.
            return self.derive_atom(e, wrt);
        }
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        if budget.exhausted(self) {
            // Over budget: finish fast; the caller discards the result.
            return self.num(0.0);
        }
        let d = match View::of(self.node(e)) {
            View::Atom => self.derive_atom(e, wrt),
            View::Add(terms) => {
                let mut d: SmallVec<[Expr; 8]> = SmallVec::new();
                for &t in &terms {
                    let dt = self.derive(t, wrt, memo, budget);
                    if !self.is_num(dt, 0.0) {
                        d.push(dt);
                    }
                }
                self.sum_of_derivatives(d)
            }
            View::Mul(factors) => {
                // Product rule: Σ_i f_i' Π_{j≠i} f_j, skipping factors whose derivative is 0.
                let mut terms: SmallVec<[Expr; 8]> = SmallVec::new();
                for i in 0..factors.len() {
                    let di = self.derive(factors[i], wrt, memo, budget);
                    if self.is_num(di, 0.0) {
                        continue;
                    }
                    if factors.len() == 2 && self.is_num(di, 1.0) {
                        // d(f·x)/dx = f, already canonical.
                        let other = factors[1 - i];
                        terms.push(other);
                        continue;
                    }
                    let mut product: SmallVec<[Expr; 8]> = SmallVec::with_capacity(factors.len());
                    product.push(di);
                    product.extend(
                        factors
                            .iter()
                            .enumerate()
                            .filter(|&(j, _)| j != i)
                            .map(|(_, &f)| f),
                    );
                    terms.push(self.mul(product));
                }
                self.sum_of_derivatives(terms)
            }
            View::Pow(b, x) => {
                let db = self.derive(b, wrt, memo, budget);
                let dx = self.derive(x, wrt, memo, budget);
                if self.is_num(b, 0.0) {
                    // 0^x is 0 wherever it is defined (x > 0).
                    self.num(0.0)
                } else if let Some(n) = self.as_num(x) {
                    // n b^(n-1) b', the exponent folded here rather than by a sum.
                    let p = self.powf(b, n - 1.0);
                    self.mul([x, p, db])
                } else if self.is_num(dx, 0.0) {
                    // x b^(x-1) b'
                    let m1 = self.num(-1.0);
                    let x1 = self.add([x, m1]);
                    let p = self.pow(b, x1);
                    self.mul([x, p, db])
                } else {
                    // b^x (x' log|b| + x b'/b). The absolute value keeps the derivative real
                    // where b < 0 and the exponent is locally an integer (x' = 0 there).
                    let abs_b = self.call(Func::Abs, &[b]);
                    let log_b = self.call(Func::Log, &[abs_b]);
                    let t1 = self.mul([dx, log_b]);
                    let inv_b = self.powf(b, -1.0);
                    let t2 = self.mul([x, db, inv_b]);
                    let s = self.add([t1, t2]);
                    self.mul([e, s])
                }
            }
            View::Call(Func::Log, args)
                if matches!(self.node(args[0]), Node::Call(Func::Abs, _)) =>
            {
                // d log|u| = u'/u (the chain rule through |u| would give sign(u) u'/|u|).
                let u = self.children(args[0])[0];
                let du = self.derive(u, wrt, memo, budget);
                let inv = self.powf(u, -1.0);
                self.mul([du, inv])
            }
            View::Call(f, args) => {
                let da: SmallVec<[Expr; 4]> = args
                    .iter()
                    .map(|&a| self.derive(a, wrt, memo, budget))
                    .collect();
                self.chain(f, &args, &da)
            }
            // d u⁽ᵏ⁾(a) = u⁽ᵏ⁺¹⁾(a) a'.
            View::Table(id, order, a) => {
                let da = self.derive(a, wrt, memo, budget);
                if self.is_num(da, 0.0) {
                    self.num(0.0)
                } else {
                    let next = self.table(id, order.saturating_add(1), a);
                    self.mul([next, da])
                }
            }
        };
        memo.insert(e, d);
        d
    }

    /// The sum of nonzero derivatives, each canonical: none is 0 and one is itself, without
    /// the sum's constructor (most terms of a derivative vanish or leave one).
    fn sum_of_derivatives(&mut self, terms: SmallVec<[Expr; 8]>) -> Expr {
        match terms.len() {
            0 => self.num(0.0),
            1 => terms[0],
            _ => self.add(terms),
        }
    }

    /// The derivative of a node without operands.
    fn derive_atom(&mut self, e: Expr, wrt: &Wrt) -> Expr {
        match self.node(e) {
            Node::Time => {
                let hit = matches!(wrt, Wrt::Partial(Leaf::Time) | Wrt::Time(_));
                self.num(if hit { 1.0 } else { 0.0 })
            }
            Node::Sym(n, order) => match wrt {
                Wrt::Partial(leaf) => {
                    let hit = *leaf == Leaf::Sym(n, order);
                    self.num(if hit { 1.0 } else { 0.0 })
                }
                Wrt::Time(varying) => {
                    if varying(self.name_str(n)) {
                        self.intern_sym(n, order.saturating_add(1))
                    } else {
                        self.num(0.0)
                    }
                }
            },
            _ => self.num(0.0),
        }
    }

    fn intern_sym(&mut self, n: crate::pool::Name, order: u8) -> Expr {
        self.leaf(Leaf::Sym(n, order))
    }

    /// d f(args) from the argument derivatives `da`.
    fn chain(&mut self, f: Func, args: &[Expr], da: &[Expr]) -> Expr {
        if da.iter().all(|&d| self.is_num(d, 0.0)) {
            return self.num(0.0);
        }
        let a = args[0];
        let d = da[0];
        let outer = match f {
            Func::Sin => self.call(Func::Cos, &[a]),
            Func::Cos => {
                let s = self.call(Func::Sin, &[a]);
                self.neg(s)
            }
            Func::Tan => {
                let t = self.call(Func::Tan, &[a]);
                let t2 = self.powf(t, 2.0);
                let one = self.num(1.0);
                self.add([one, t2])
            }
            Func::Asin | Func::Acos => {
                // ±(1 - a²)^(-1/2)
                let a2 = self.powf(a, 2.0);
                let one = self.num(1.0);
                let r = self.sub(one, a2);
                let p = self.powf(r, -0.5);
                if f == Func::Asin { p } else { self.neg(p) }
            }
            Func::Atan => {
                let a2 = self.powf(a, 2.0);
                let one = self.num(1.0);
                let s = self.add([one, a2]);
                self.powf(s, -1.0)
            }
            Func::Atan2 => {
                // d atan2(y, x) = (x dy - y dx) / (x² + y²)
                let (y, x) = (args[0], args[1]);
                let (dy, dx) = (da[0], da[1]);
                let xdy = self.mul([x, dy]);
                let ydx = self.mul([y, dx]);
                let num = self.sub(xdy, ydx);
                let x2 = self.powf(x, 2.0);
                let y2 = self.powf(y, 2.0);
                let den = self.add([x2, y2]);
                return self.div(num, den);
            }
            Func::Sinh => self.call(Func::Cosh, &[a]),
            Func::Cosh => self.call(Func::Sinh, &[a]),
            Func::Tanh => {
                let t = self.call(Func::Tanh, &[a]);
                let t2 = self.powf(t, 2.0);
                let one = self.num(1.0);
                self.sub(one, t2)
            }
            Func::Exp => self.call(Func::Exp, &[a]),
            Func::Log => self.powf(a, -1.0),
            Func::Sqrt => {
                let p = self.powf(a, -0.5);
                let half = self.num(0.5);
                self.mul([half, p])
            }
            Func::Abs => self.call(Func::Sign, &[a]),
            Func::Sign => return self.num(0.0),
            Func::Min | Func::Max => {
                // min(a, b) = (a + b - |a - b|)/2, max(a, b) = (a + b + |a - b|)/2
                let b = args[1];
                let (d_a, d_b) = (da[0], da[1]);
                let diff = self.sub(a, b);
                let s = self.call(Func::Sign, &[diff]);
                let dd = self.sub(d_a, d_b);
                let mut jump = self.mul([s, dd]);
                if f == Func::Min {
                    jump = self.neg(jump);
                }
                let total = self.add([d_a, d_b, jump]);
                let half = self.num(0.5);
                return self.mul([half, total]);
            }
        };
        self.mul([outer, d])
    }
}

/// A node's kind and operands, copied out of the pool (inline up to eight operands) so that
/// differentiating does not clone the node's boxed operand list.
enum View {
    /// A number, π, the time or a symbol ([`Pool::derive_atom`]).
    Atom,
    Add(SmallVec<[Expr; 8]>),
    Mul(SmallVec<[Expr; 8]>),
    Pow(Expr, Expr),
    Call(Func, SmallVec<[Expr; 8]>),
    Table(crate::pool::TableId, u8, Expr),
}

impl View {
    fn of(node: Node) -> View {
        match node {
            Node::Num(_) | Node::Pi | Node::Time | Node::Sym(..) => View::Atom,
            Node::Add(c) => View::Add(SmallVec::from_slice(c)),
            Node::Mul(c) => View::Mul(SmallVec::from_slice(c)),
            Node::Pow(a, b) => View::Pow(a, b),
            Node::Call(f, c) => View::Call(f, SmallVec::from_slice(c)),
            Node::Table(id, order, a) => View::Table(id, order, a),
        }
    }
}
