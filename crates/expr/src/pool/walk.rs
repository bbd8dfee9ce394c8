//! Walking an expression's DAG: its operands, every node below it in topological order, its
//! leaves, and the expression rebuilt with some of its nodes replaced.

use std::collections::HashMap;

use smallvec::SmallVec;

use super::{Expr, Leaf, Node, Pool};
use crate::hash::{FastMap, Visited};

impl Pool {
    /// The children of a node, in order.
    pub fn children(&self, e: Expr) -> Vec<Expr> {
        match self.node(e) {
            Node::Num(_) | Node::Pi | Node::Time | Node::Sym(..) => vec![],
            Node::Add(c) | Node::Mul(c) | Node::Call(_, c) => c.to_vec(),
            Node::Pow(a, b) => vec![a, b],
            Node::Table(_, _, a) => vec![a],
        }
    }

    /// Every node reachable from `roots`, children before parents, each once.
    pub fn topological(&self, roots: &[Expr]) -> Vec<Expr> {
        // A set that follows the expression's size, not a bitmap over the pool: otherwise
        // deriving an N-coordinate model would take O(N²).
        let mut seen = Visited::default();
        let mut out = Vec::with_capacity(16);
        // Iterative post-order: (node, children pushed?).
        let mut stack: SmallVec<[(Expr, bool); 32]> =
            roots.iter().rev().map(|&r| (r, false)).collect();
        while let Some((e, expanded)) = stack.pop() {
            if expanded {
                out.push(e);
                continue;
            }
            if !seen.insert(e) {
                continue;
            }
            stack.push((e, true));
            let mut pair = [e; 2];
            for &c in self.operands(e, &mut pair).iter().rev() {
                if !seen.contains(c) {
                    stack.push((c, false));
                }
            }
        }
        out
    }

    /// Every leaf (symbol or time) that `roots` depend on, in first-seen order (the order
    /// [`Pool::topological`] lists them in: a leaf is finished as soon as it is reached).
    pub fn leaves(&self, roots: &[Expr]) -> Vec<Leaf> {
        let mut seen = Visited::default();
        let mut out = Vec::new();
        let mut stack: SmallVec<[Expr; 32]> = roots.iter().rev().copied().collect();
        while let Some(e) = stack.pop() {
            if !seen.insert(e) {
                continue;
            }
            if let Some(leaf) = self.as_leaf(e) {
                out.push(leaf);
                continue;
            }
            let mut pair = [e; 2];
            for &c in self.operands(e, &mut pair).iter().rev() {
                if !seen.contains(c) {
                    stack.push(c);
                }
            }
        }
        out
    }

    /// Whether `e` has no operands (a number, π, the time or a symbol).
    pub(crate) fn is_atom(&self, e: Expr) -> bool {
        matches!(
            self.node(e),
            Node::Num(_) | Node::Pi | Node::Time | Node::Sym(..)
        )
    }

    /// The operands of a node, in order, borrowed; a power's base and exponent, and a
    /// table's argument, are copied into `pair`.
    fn operands<'a>(&'a self, e: Expr, pair: &'a mut [Expr; 2]) -> &'a [Expr] {
        match self.node(e) {
            Node::Num(_) | Node::Pi | Node::Time | Node::Sym(..) => &[],
            Node::Add(c) | Node::Mul(c) | Node::Call(_, c) => c,
            Node::Pow(a, b) => {
                *pair = [a, b];
                pair
            }
            Node::Table(_, _, a) => {
                pair[0] = a;
                &pair[..1]
            }
        }
    }

    /// Whether `e` depends on `leaf`.
    pub fn depends_on(&self, e: Expr, leaf: Leaf) -> bool {
        self.leaves(&[e]).contains(&leaf)
    }

    /// Replaces every occurrence of each key of `map` (any subexpression, usually a leaf) by its
    /// value, re-canonicalising on the way up.
    pub fn substitute<S: std::hash::BuildHasher>(
        &mut self,
        e: Expr,
        map: &HashMap<Expr, Expr, S>,
    ) -> Expr {
        let mut memo: FastMap<Expr, Expr> = FastMap::default();
        for node in self.topological(&[e]) {
            let new = match map.get(&node) {
                Some(&v) => v,
                None => self.rebuild(node, &memo),
            };
            memo.insert(node, new);
        }
        memo[&e]
    }

    /// `e` with its children replaced by their images in `memo` (children missing from `memo`
    /// stay as they are).
    pub(crate) fn rebuild(&mut self, e: Expr, memo: &FastMap<Expr, Expr>) -> Expr {
        let map = |c: &Expr| *memo.get(c).unwrap_or(c);
        let mut pair = [e; 2];
        if self.operands(e, &mut pair).iter().all(|c| map(c) == *c) {
            // Nothing below changed: a canonical node is its constructor's result already.
            return e;
        }
        self.rebuild_always(e, memo)
    }

    fn rebuild_always(&mut self, e: Expr, memo: &FastMap<Expr, Expr>) -> Expr {
        let map = |c: &Expr| *memo.get(c).unwrap_or(c);
        match self.node(e) {
            Node::Num(_) | Node::Pi | Node::Time | Node::Sym(..) => e,
            Node::Add(c) => self.add(c.iter().map(map).collect::<Vec<_>>()),
            Node::Mul(c) => self.mul(c.iter().map(map).collect::<Vec<_>>()),
            Node::Pow(a, b) => self.pow(map(&a), map(&b)),
            Node::Call(f, c) => {
                let args: Vec<Expr> = c.iter().map(map).collect();
                self.call(f, &args)
            }
            Node::Table(id, order, a) => self.table(id, order, map(&a)),
        }
    }
}
