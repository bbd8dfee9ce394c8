//! The hash-consed expression DAG and its canonicalising constructors.
//!
//! A [`Pool`] owns every node; an [`Expr`] is a 4-byte handle into it. Nodes are interned: a
//! node is stored once, so structurally equal expressions are the same handle, comparison is an
//! integer compare, and shared subexpressions (which derivatives create in abundance) are shared
//! in memory and, later, computed once on a tape.
//!
//! Nodes are only made by the constructors below ([`Pool::add`], [`Pool::mul`], [`Pool::pow`],
//! [`Pool::call`], ...), and each returns its result in canonical form:
//!
//! * sums and products are flat (no sum directly inside a sum) with operands in canonical order
//!   and the numeric part folded into one number: the coefficient first in a product, the
//!   constant last in a sum;
//! * like terms are collected (`2*x + 3*x` → `5*x`), as are like factors (`x*x^2` → `x^3`);
//! * identities are applied: `x + 0`, `1*x`, `x^1` → `x`; `0*x`, `x^0` → `0`, `1`;
//! * a number times a sum is distributed (`-(a - b)` → `b - a`), an integer power of a product
//!   is distributed (`(2*x)^2` → `4*x^2`), and `(x^a)^n` → `x^(a*n)` for integer `n` only
//!   (`(x^2)^(1/2)` is `|x|`, not `x`);
//! * functions of numbers are folded when the result is finite.
//!
//! The rules preserve the value wherever the original expression is defined; where it is not
//! (`x/x` at `x = 0`) the canonical form may be defined (`1`), as in every computer algebra
//! system. They never expand products of sums: the derivation of equations of motion needs
//! derivatives and coefficients, which work on the factored form, and expansion is what makes
//! symbolic Lagrangian codes slow.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use std::sync::Arc;

use smallvec::SmallVec;

use crate::hash::FastMap;

use crate::func::Func;
use crate::order::{compare, compare_terms};
use crate::table::Table;

mod groups;
mod store;
mod trig;
mod walk;
use groups::Groups;
use store::Stored;

/// A handle to a node of a [`Pool`]. Equal handles are equal expressions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Expr(pub(crate) u32);

/// An interned symbol name, such as `theta` or `x[3]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Name(pub(crate) u32);

/// Something an expression can be differentiated with respect to, or take as a tape input:
/// a symbol with a derivative order (`x`, `x'`, `x''` are three leaves), or the time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Leaf {
    /// A symbol and its time-derivative order (0 for the symbol itself).
    Sym(Name, u8),
    /// The time `t`.
    Time,
}

/// A finite `f64` stored by its bits, so nodes can be hashed. `-0.0` is stored as `0.0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Num(u64);

impl Num {
    fn new(v: f64) -> Self {
        Num(if v == 0.0 { 0 } else { v.to_bits() })
    }

    /// The value.
    pub fn value(self) -> f64 {
        f64::from_bits(self.0)
    }
}

/// One node of the DAG, as [`Pool::node`] shows it and the constructors intern it: children
/// are handles into the same pool, and the operands of a sum, product or call are borrowed
/// (from the pool, or from the constructor's buffer while a node is looked up).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node<'a> {
    /// A number.
    Num(Num),
    /// The constant π, kept symbolic so it prints as `pi`.
    Pi,
    /// The time `t`.
    Time,
    /// A symbol and its time-derivative order: `Sym(x, 2)` is `x''`.
    Sym(Name, u8),
    /// A sum of at least two terms; a number, if any, is last.
    Add(&'a [Expr]),
    /// A product of at least two factors; a number, if any, is first.
    Mul(&'a [Expr]),
    /// `base ^ exponent`.
    Pow(Expr, Expr),
    /// A built-in function of its arguments. `sqrt(x)` is stored as `x^(1/2)`.
    Call(Func, &'a [Expr]),
    /// The `order`-th derivative of a tabulated function ([`Pool::add_table`]) at the
    /// argument: `Table(u, 1, t)` is u'(t).
    Table(TableId, u8, Expr),
}

/// A handle to a [`Table`] of a [`Pool`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TableId(pub(crate) u32);

/// The store of interned expression nodes and symbol names.
#[derive(Clone, Debug, Default)]
pub struct Pool {
    nodes: Vec<Stored>,
    /// The operands of every sum, product and call, each node's in one run (a `Span`; the
    /// storing is in `pool/store.rs`).
    operands: Vec<Expr>,
    /// Each node's 32-bit hash (`hash_node`), so that growing `index` rehashes no node.
    hashes: Vec<u32>,
    /// Handles by their node's hash; the nodes themselves live in `nodes` only.
    index: hashbrown::HashTable<Expr>,
    names: Vec<String>,
    name_index: FastMap<String, Name>,
    /// The tabulated functions, by [`TableId`] (their constructors are in `table.rs`).
    pub(crate) tables: Vec<Arc<Table>>,
    /// The table [`Pool::diff`] memoises in, kept so each call need not allocate one.
    pub(crate) diff_memo: FastMap<Expr, Expr>,
    /// Operands the sum and product constructors have flattened so far (each is hashed,
    /// merged and sorted): the cost of building, which bounded derivatives limit.
    work: u64,
    /// The handles of the numbers 0 and 1 once interned ([`Pool::num`]).
    zero_and_one: [Option<Expr>; 2],
}

impl Pool {
    /// An empty pool.
    pub fn new() -> Self {
        Pool::default()
    }

    /// The operands the sum and product constructors have flattened so far (the cost of
    /// building, which [`Pool::dt_bounded`] limits).
    pub fn work(&self) -> u64 {
        self.work
    }

    /// How many distinct nodes the pool holds.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the pool holds no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The number `v`. Callers pass finite values (the parser rejects others).
    pub fn num(&mut self, v: f64) -> Expr {
        // 0 and 1 are asked for constantly (the derivative of every constant and symbol), so
        // their handles are kept once interned.
        let slot = if v == 0.0 {
            0
        } else if v == 1.0 {
            1
        } else {
            return self.intern(Node::Num(Num::new(v)));
        };
        if let Some(e) = self.zero_and_one[slot] {
            return e;
        }
        let e = self.intern(Node::Num(Num::new(v)));
        self.zero_and_one[slot] = Some(e);
        e
    }

    /// The value of `e` if it is a number.
    pub fn as_num(&self, e: Expr) -> Option<f64> {
        // Asked of nearly every operand the constructors see: read without the view.
        match self.nodes[e.0 as usize] {
            Stored::Num(n) => Some(n.value()),
            _ => None,
        }
    }

    /// Whether `e` is the number `v`.
    pub fn is_num(&self, e: Expr, v: f64) -> bool {
        self.as_num(e)
            .is_some_and(|x| x.to_bits() == v.to_bits() || (x == 0.0 && v == 0.0))
    }

    /// The constant π.
    pub fn pi(&mut self) -> Expr {
        self.intern(Node::Pi)
    }

    /// The time `t`.
    pub fn time(&mut self) -> Expr {
        self.intern(Node::Time)
    }

    /// The symbol `name` differentiated `order` times in time.
    pub fn sym(&mut self, name: &str, order: u8) -> Expr {
        let n = self.name(name);
        self.intern(Node::Sym(n, order))
    }

    /// The expression of a leaf.
    pub fn leaf(&mut self, leaf: Leaf) -> Expr {
        match leaf {
            Leaf::Sym(n, order) => self.intern(Node::Sym(n, order)),
            Leaf::Time => self.time(),
        }
    }

    /// The leaf `e` is, if it is a symbol or the time.
    pub fn as_leaf(&self, e: Expr) -> Option<Leaf> {
        match self.nodes[e.0 as usize] {
            Stored::Sym(n, order) => Some(Leaf::Sym(n, order)),
            Stored::Time => Some(Leaf::Time),
            _ => None,
        }
    }

    /// The leaf for symbol `name` with derivative `order`, interning the name.
    pub fn sym_leaf(&mut self, name: &str, order: u8) -> Leaf {
        Leaf::Sym(self.name(name), order)
    }

    /// `-a`.
    pub fn neg(&mut self, a: Expr) -> Expr {
        let m1 = self.num(-1.0);
        self.mul([m1, a])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Expr, b: Expr) -> Expr {
        let nb = self.neg(b);
        self.add([a, nb])
    }

    /// `a / b`.
    pub fn div(&mut self, a: Expr, b: Expr) -> Expr {
        let m1 = self.num(-1.0);
        let inv = self.pow(b, m1);
        self.mul([a, inv])
    }

    /// `a ^ n` for a number `n`.
    pub fn powf(&mut self, a: Expr, n: f64) -> Expr {
        let n = self.num(n);
        self.pow(a, n)
    }

    /// The sum of `terms`, in canonical form.
    ///
    /// Terms are collected by their part without a number (`3*x*y` and `-x*y` by `x*y`),
    /// in small buffers on the stack: the usual sum has a handful of terms, and a model's
    /// derivation builds millions of them.
    pub fn add(&mut self, terms: impl IntoIterator<Item = Expr>) -> Expr {
        let mut constants: SmallVec<[f64; 4]> = SmallVec::new();
        let mut coefficients: Groups<f64> = Groups::default();
        let mut pending: SmallVec<[Expr; 8]> = terms.into_iter().collect();
        while let Some(t) = pending.pop() {
            self.work += 1;
            match self.node(t) {
                Node::Num(n) => constants.push(n.value()),
                Node::Add(children) => pending.extend(children.iter().copied()),
                _ => {
                    let (c, rest) = self.split_coefficient(t);
                    coefficients.push(rest, c);
                }
            }
        }
        // (the term without its number, the term) for sorting.
        let mut out: SmallVec<[(Expr, Expr); 8]> = SmallVec::new();
        for (rest, list) in coefficients.into_iter() {
            // Numbers are folded only when the result is finite: `1e308*x + 1e308*x` keeps
            // both terms, so it prints, reads back and evaluates (to an overflow error) as
            // written instead of becoming `inf*x`.
            for c in folded(&list) {
                if c != 0.0 {
                    out.push((rest, self.scale(c, rest)));
                }
            }
        }
        if let Some(mut merged) = self.pythagoras(&out) {
            for c in constants {
                merged.push(self.num(c));
            }
            return self.add(merged);
        }
        out.sort_by(|&(ra, a), &(rb, b)| {
            compare_terms(self, ra, rb).then_with(|| compare(self, a, b))
        });
        let mut constants = folded(&constants);
        constants.retain(|c| *c != 0.0);
        if out.is_empty() && constants.len() <= 1 {
            return self.num(constants.first().copied().unwrap_or(0.0));
        }
        constants.sort_by(f64::total_cmp);
        let mut terms: SmallVec<[Expr; 8]> = SmallVec::with_capacity(out.len() + constants.len());
        terms.extend(out.iter().map(|&(_, t)| t));
        for c in constants {
            terms.push(self.num(c));
        }
        if terms.len() == 1 {
            return terms[0];
        }
        self.intern(Node::Add(&terms))
    }

    /// Splits a term into its numeric coefficient and the rest: `3*x*y` → `(3, x*y)`.
    pub fn split_coefficient(&mut self, e: Expr) -> (f64, Expr) {
        match self.node(e) {
            Node::Num(n) => {
                let v = n.value();
                (v, self.num(1.0))
            }
            Node::Mul(factors) => match self.node(factors[0]) {
                Node::Num(n) => {
                    let c = n.value();
                    let rest: SmallVec<[Expr; 8]> = SmallVec::from_slice(&factors[1..]);
                    let rest = if rest.len() == 1 {
                        rest[0]
                    } else {
                        // Still canonical: a sorted, flat product without its number.
                        self.intern(Node::Mul(&rest))
                    };
                    (c, rest)
                }
                _ => (1.0, e),
            },
            _ => (1.0, e),
        }
    }

    /// The numeric coefficient of a term (`3` for `3*x*y`, the value for a number, else 1).
    pub fn coefficient(&self, e: Expr) -> f64 {
        match self.node(e) {
            Node::Num(n) => n.value(),
            Node::Mul(factors) => self.as_num(factors[0]).unwrap_or(1.0),
            _ => 1.0,
        }
    }

    /// `c * e` where `e` has no numeric coefficient of its own.
    fn scale(&mut self, c: f64, e: Expr) -> Expr {
        if c == 1.0 {
            return e;
        }
        if c != 0.0
            && c.is_finite()
            && matches!(self.node(e), Node::Sym(..) | Node::Time | Node::Call(..))
        {
            // What `mul` makes of a finite nonzero number and an atom, without its grouping
            // and sorting: the product `[c, e]` (numbers sort first).
            let c = self.num(c);
            return self.intern(Node::Mul(&[c, e]));
        }
        let c = self.num(c);
        self.mul([c, e])
    }

    /// The product of `factors`, in canonical form (factors collected by base, in small
    /// buffers on the stack as [`Pool::add`] does).
    pub fn mul(&mut self, factors: impl IntoIterator<Item = Expr>) -> Expr {
        let mut numbers: SmallVec<[Expr; 4]> = SmallVec::new();
        let mut exponents: Groups<Expr> = Groups::default();
        let mut pending: SmallVec<[Expr; 8]> = factors.into_iter().collect();
        pending.reverse();
        while let Some(f) = pending.pop() {
            self.work += 1;
            let (base, exponent) = match self.node(f) {
                Node::Num(_) => {
                    numbers.push(f);
                    continue;
                }
                Node::Mul(children) => {
                    pending.extend(children.iter().rev().copied());
                    continue;
                }
                Node::Pow(b, e) => (b, e),
                _ => (f, self.num(1.0)),
            };
            exponents.push(base, exponent);
        }
        let values: SmallVec<[f64; 4]> = numbers.iter().filter_map(|&n| self.as_num(n)).collect();
        let mut coefficient: f64 = values.iter().product();
        if coefficient == 0.0 {
            return self.num(0.0);
        }
        if !coefficient.is_finite() {
            // Numbers are folded only when the result is finite: keep them as factors.
            coefficient = 1.0;
            let one = self.num(1.0);
            for n in numbers {
                exponents.push(n, one);
            }
        }
        let mut out: SmallVec<[Expr; 8]> = SmallVec::with_capacity(exponents.len());
        let mut regroup = false;
        for (base, list) in exponents.into_iter() {
            let exponent = if list.len() == 1 {
                list[0]
            } else {
                self.add(list)
            };
            let p = self.pow(base, exponent);
            match self.node(p) {
                Node::Num(n) if (coefficient * n.value()).is_finite() => coefficient *= n.value(),
                Node::Mul(_) => {
                    regroup = true;
                    out.push(p);
                }
                _ => out.push(p),
            }
        }
        if regroup {
            // A power distributed over a product: collect again.
            let c = self.num(coefficient);
            out.push(c);
            return self.mul(out);
        }
        if coefficient == 0.0 || out.is_empty() {
            return self.num(coefficient);
        }
        if out.len() == 1 {
            let only = out[0];
            if coefficient == 1.0 {
                return only;
            }
            if let Node::Add(terms) = self.node(only) {
                // A number times a sum is distributed, so `-(a - b)` is `b - a`.
                let terms = terms.to_vec();
                let scaled: Vec<Expr> = terms
                    .into_iter()
                    .map(|t| {
                        let c = self.num(coefficient);
                        self.mul([c, t])
                    })
                    .collect();
                return self.add(scaled);
            }
        }
        // A sum inside a product is kept monic (its first term's coefficient is 1), its
        // numeric content moved to the product's coefficient: `k*(2*x - 2*y)` is `2*k*(x - y)`.
        // Without this, `(k/2)*(2*s)` and `k*s` would be different canonical forms.
        let mut changed = false;
        for f in &mut out {
            if let Some((content, monic)) = self.monic_factor(*f)
                && (coefficient * content).is_finite()
            {
                coefficient *= content;
                *f = monic;
                changed = true;
            }
        }
        if changed {
            // The monic sums may now equal other factors: collect again (monic stays monic).
            let c = self.num(coefficient);
            out.push(c);
            return self.mul(out);
        }
        out.sort_by(|&a, &b| {
            let (ba, bb) = (self.base(a), self.base(b));
            compare(self, ba, bb).then_with(|| compare(self, a, b))
        });
        if coefficient != 1.0 {
            let c = self.num(coefficient);
            out.insert(0, c);
        }
        self.intern(Node::Mul(&out))
    }

    /// For a factor that is a sum, or an integer power of a sum, whose first term has a
    /// coefficient `c ≠ 1`: `(c^n, the factor with the sum divided by c)`.
    fn monic_factor(&mut self, f: Expr) -> Option<(f64, Expr)> {
        let (sum, power) = match self.node(f) {
            Node::Add(_) => (f, 1.0),
            Node::Pow(b, x) if matches!(self.node(b), Node::Add(_)) => {
                let n = self
                    .as_num(x)
                    .filter(|n| n.fract() == 0.0 && n.abs() <= 64.0)?;
                (b, n)
            }
            _ => return None,
        };
        let Node::Add(terms) = self.node(sum) else {
            return None;
        };
        let lead = self.coefficient(terms[0]);
        if lead == 1.0 || lead == 0.0 || !lead.is_finite() {
            // Most sums are monic already: nothing is copied for them.
            return None;
        }
        let terms: SmallVec<[Expr; 8]> = SmallVec::from_slice(terms);
        if lead == -1.0
            && let Some(negated) = self.negated_in_order(&terms)
        {
            // `-(a - b)`, the commonest case (a difference of coordinates), without the
            // sum's constructor.
            let monic = self.intern(Node::Add(&negated));
            let exponent = self.num(power);
            return Some((crate::eval::power(-1.0, power), self.pow(monic, exponent)));
        }
        let divided: Vec<Expr> = terms
            .iter()
            .map(|&t| {
                let (c, rest) = self.split_coefficient(t);
                if self.as_num(t).is_some() {
                    self.num(c / lead)
                } else {
                    self.scale(c / lead, rest)
                }
            })
            .collect();
        let monic = self.add(divided);
        let content = crate::eval::power(lead, power);
        if !content.is_finite() || content == 0.0 {
            return None;
        }
        let exponent = self.num(power);
        Some((content, self.pow(monic, exponent)))
    }

    /// The terms of the canonical sum `terms` with their signs changed, in the order
    /// [`Pool::add`] would sort them, or `None` where the order might change. It does not
    /// change where each term's factors (its rest) differ from the others' and at most one
    /// term is a number: the sum sorts by the rests and puts the number last, and neither
    /// sees the sign. Two terms with the same rest (an unfolded overflow) sort by their
    /// coefficients, and several numbers by value, which a sign reverses.
    fn negated_in_order(&mut self, terms: &[Expr]) -> Option<SmallVec<[Expr; 8]>> {
        let mut negated: SmallVec<[Expr; 8]> = SmallVec::with_capacity(terms.len());
        let mut numbers = 0;
        let mut previous = None;
        for &t in terms {
            let (c, rest) = self.split_coefficient(t);
            if self.as_num(t).is_some() {
                numbers += 1;
                negated.push(self.num(-c));
                continue;
            }
            if previous == Some(rest) {
                return None;
            }
            previous = Some(rest);
            negated.push(self.scale(-c, rest));
        }
        (numbers <= 1).then_some(negated)
    }

    /// The base of a power, or the expression itself.
    pub fn base(&self, e: Expr) -> Expr {
        match self.nodes[e.0 as usize] {
            Stored::Pow(b, _) => b,
            _ => e,
        }
    }

    /// `base ^ exponent`, in canonical form.
    pub fn pow(&mut self, base: Expr, exponent: Expr) -> Expr {
        let e = self.as_num(exponent);
        if e == Some(0.0) {
            return self.num(1.0);
        }
        if e == Some(1.0) {
            return base;
        }
        let integer = e.filter(|v| v.fract() == 0.0);
        // What the cases below need of the base, copied out of the pool (a sum's or a
        // product's operands are not cloned to look at them).
        enum Base {
            Num(f64),
            Pow(Expr, Expr),
            Mul,
            Other,
        }
        let seen = match self.node(base) {
            Node::Num(b) => Base::Num(b.value()),
            Node::Pow(b, a) => Base::Pow(b, a),
            Node::Mul(_) => Base::Mul,
            _ => Base::Other,
        };
        match (seen, e) {
            (Base::Num(b), Some(e)) => {
                if b == 1.0 {
                    return base;
                }
                let v = crate::eval::power(b, e);
                if v.is_finite() {
                    return self.num(v);
                }
            }
            (Base::Num(1.0), None) => return base,
            (Base::Num(b), _) if b == 0.0 && e.is_some_and(|v| v > 0.0) => return base,
            (Base::Pow(b, a), Some(_)) if integer.is_some() => {
                let product = self.mul([a, exponent]);
                return self.pow(b, product);
            }
            // (a·b)ⁿ = aⁿ·bⁿ, unless a number's power would overflow or underflow where the
            // product's does not ((2z)^2187 with z = 0.1 is 0, 2^2187·z^2187 is inf·0).
            (Base::Mul, Some(n)) if integer.is_some() => {
                if let Node::Mul(factors) = self.node(base)
                    && factors.iter().all(|&f| self.power_is_normal(f, n))
                {
                    let factors: SmallVec<[Expr; 8]> = SmallVec::from_slice(factors);
                    let powered: SmallVec<[Expr; 8]> =
                        factors.iter().map(|&f| self.pow(f, exponent)).collect();
                    return self.mul(powered);
                }
            }
            _ => {}
        }
        self.intern(Node::Pow(base, exponent))
    }

    /// Whether `f ^ n` is not a number, or is a number whose power is finite and, for a
    /// nonzero number, nonzero.
    fn power_is_normal(&self, f: Expr, n: f64) -> bool {
        self.as_num(f).is_none_or(|b| {
            let v = crate::eval::power(b, n);
            v.is_finite() && (v != 0.0 || b == 0.0)
        })
    }

    /// `func(args)`, folded when every argument is a number and the result is finite.
    /// `sqrt` becomes a power of 1/2. The number of arguments must be the function's arity.
    pub fn call(&mut self, func: Func, args: &[Expr]) -> Expr {
        if func == Func::Sqrt {
            return self.powf(args[0], 0.5);
        }
        let a = self.as_num(args[0]);
        let b = match args.get(1) {
            Some(&e) => self.as_num(e),
            None => Some(0.0),
        };
        if let (Some(a), Some(b)) = (a, b) {
            let v = func.apply(a, b);
            if v.is_finite() && func.domain_error(a, b).is_none() {
                return self.num(v);
            }
        }
        self.intern(Node::Call(func, args))
    }
}

/// The sum of `values` as one number when it is finite, else the values as they are.
fn folded(values: &[f64]) -> SmallVec<[f64; 2]> {
    let sum: f64 = values.iter().sum();
    if sum.is_finite() || values.len() <= 1 {
        smallvec::smallvec![sum]
    } else {
        values.iter().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaves_are_listed_in_the_topological_order() {
        let mut p = Pool::new();
        let scope = crate::Scope::default();
        // Shared subexpressions, a power, a call and more than 32 nodes.
        let text = "sin(a*x1 + b)^2*x2' + (x3 - x1)^3*exp(t*c) + x4*(x3 - x1) + atan2(x5, x6'') + \
                    x7*x8 + x9/x10 + (x11 + x12)*(x13 - x14) + x15^x16 + cos(x17 + x18*x19)";
        let e = p.parse(text, &scope).unwrap();
        let y = p.parse("x20*x1 + x3", &scope).unwrap();
        assert!(p.topological(&[e, y]).len() > 32);
        let reference: Vec<Leaf> = p
            .topological(&[e, y])
            .into_iter()
            .filter_map(|n| p.as_leaf(n))
            .collect();
        assert_eq!(p.leaves(&[e, y]), reference);
        assert_eq!(
            reference.len(),
            24,
            "a, b, c, t and x1, x2', x3..x5, x6'', x7..x20"
        );
    }

    #[test]
    fn a_node_reads_back_its_operands_and_an_existing_one_stores_none() {
        let mut p = Pool::new();
        let (x, y, z) = (p.sym("x", 0), p.sym("y", 1), p.sym("z", 2));
        let sum = p.add([x, y, z]);
        let angle = p.call(Func::Atan2, &[y, sum]);
        let product = p.mul([angle, z]);
        let Node::Add(terms) = p.node(sum) else {
            panic!("{:?}", p.node(sum));
        };
        let mut sorted = [x, y, z];
        sorted.sort_by(|&a, &b| compare(&p, a, b));
        assert_eq!(terms, &sorted[..]);
        assert_eq!(p.node(angle), Node::Call(Func::Atan2, &[y, sum]));
        assert!(matches!(p.node(product), Node::Mul(f) if f.len() == 2 && f.contains(&angle)));
        // Looking up nodes that exist, from other buffers and orders, stores nothing.
        let (nodes, operands) = (p.len(), p.operands.len());
        assert_eq!(p.add(vec![z, x, y]), sum);
        assert_eq!(p.call(Func::Atan2, &[y, sum]), angle);
        assert_eq!(p.mul([z, angle]), product);
        assert_eq!((p.len(), p.operands.len()), (nodes, operands));
        // A copy is independent: what it interns the original does not see.
        let mut copy = p.clone();
        let w = copy.sym("w", 0);
        let bigger = copy.add([sum, w]);
        assert_eq!(copy.node(sum), p.node(sum));
        assert!(matches!(copy.node(bigger), Node::Add(t) if t.len() == 4));
        assert_eq!(p.len(), nodes);
    }

    #[test]
    fn interning_shares_equal_nodes() {
        let mut p = Pool::new();
        let x = p.sym("x", 0);
        let y = p.sym("y", 0);
        let a = p.add([x, y]);
        let b = p.add([y, x]);
        assert_eq!(a, b);
        let n = p.len();
        let _ = p.add([x, y]);
        assert_eq!(p.len(), n);
    }

    #[test]
    fn a_power_is_distributed_over_a_product_only_where_no_factor_overflows() {
        let mut p = Pool::new();
        let z = p.sym("z", 0);
        let two = p.num(2.0);
        let product = p.mul([two, z]);
        // 2^2187 overflows, (2z)^2187 at z = 0.1 is 0: kept as one power.
        let big = p.powf(product, 2187.0);
        assert!(matches!(p.node(big), Node::Pow(b, _) if b == product));
        let value = p.eval(big, &|_| Some(0.1)).unwrap();
        assert_eq!(value.to_bits(), 0f64.to_bits());
        // 2^3 is fine: distributed as usual.
        let cube = p.powf(product, 3.0);
        let eight = p.num(8.0);
        let z3 = p.powf(z, 3.0);
        assert_eq!(cube, p.mul([eight, z3]));
    }

    #[test]
    fn like_terms_and_factors_collect() {
        let mut p = Pool::new();
        let x = p.sym("x", 0);
        let two = p.num(2.0);
        let three = p.num(3.0);
        let a = p.mul([two, x]);
        let b = p.mul([three, x]);
        let s = p.add([a, b]);
        let five = p.num(5.0);
        assert_eq!(s, p.mul([five, x]));
        let xx = p.mul([x, x, x]);
        assert_eq!(xx, p.powf(x, 3.0));
        let zero = p.sub(x, x);
        assert!(p.is_num(zero, 0.0));
        let one = p.div(x, x);
        assert!(p.is_num(one, 1.0));
    }

    #[test]
    fn sums_inside_products_are_monic() {
        // (k/2)*(2*(x - y)) and k*(x - y) must be one node, whatever order built them.
        let mut p = Pool::new();
        let scope = crate::Scope::default();
        let a = p.parse("k/2*(2*x - 2*y)", &scope).unwrap();
        let b = p.parse("k*(x - y)", &scope).unwrap();
        assert_eq!(a, b);
        let c = p.parse("k*(2*x - 2*y)^2", &scope).unwrap();
        assert_eq!(p.to_text(c), "4*k*(x - y)^2");
        // The content of each sum moves out, and equal sums combine.
        let d = p.parse("k*(x - y)*(2*x - 2*y)", &scope).unwrap();
        assert_eq!(p.to_text(d), "2*k*(x - y)^2");
    }

    #[test]
    fn a_negated_sum_in_a_product_keeps_the_order_of_its_terms() {
        // `-x1 + x2` (lead coefficient -1) is made monic by changing every sign in place.
        let mut p = Pool::new();
        let scope = crate::Scope::default();
        let a = p.parse("k*(x2 - x1)^2", &scope).unwrap();
        let b = p.parse("k*(x1 - x2)^2", &scope).unwrap();
        assert_eq!(a, b);
        assert_eq!(p.to_text(a), "k*(x1 - x2)^2");
        let odd = p.parse("k*(3 - 2*x1 + x2*y)^3", &scope).unwrap();
        // (3 - 2*x1 + x2*y)^3 = (-2)^3*(x1 - 1.5 - x2*y/2)^3 (a lead of -2: by division).
        assert_eq!(p.to_text(odd), "-8*k*(x1 - 1/2*x2*y - 1.5)^3");
        let c = p.parse("k*(x2*y - x1 + 3)", &scope).unwrap();
        assert_eq!(p.to_text(c), "-k*(x1 - x2*y - 3)");
        // Two terms with one rest (1e308*b twice: their sum would overflow, so both stay)
        // would change order with their signs: the sum's constructor sorts them instead.
        let d = p.parse("k*(-a + 1e308*b + 1e308*b)", &scope).unwrap();
        let e = p.parse("-k*(a - 1e308*b - 1e308*b)", &scope).unwrap();
        assert_eq!(d, e);
    }

    #[test]
    fn identities_and_distribution() {
        let mut p = Pool::new();
        let (a, b) = (p.sym("a", 0), p.sym("b", 0));
        let d = p.sub(a, b);
        let nd = p.neg(d);
        assert_eq!(nd, p.sub(b, a));
        let two = p.num(2.0);
        let tx = p.mul([two, a]);
        let sq = p.powf(tx, 2.0);
        let four = p.num(4.0);
        let a2 = p.powf(a, 2.0);
        assert_eq!(sq, p.mul([four, a2]));
        // (a^2)^(1/2) is |a|, so it must stay a power of a power.
        let half = p.powf(a2, 0.5);
        assert!(matches!(p.node(half), Node::Pow(base, _) if base == a2));
        let zero = p.num(0.0);
        assert_eq!(p.add([a, zero]), a);
    }
}
