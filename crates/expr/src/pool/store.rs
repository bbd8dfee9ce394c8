//! How a [`Pool`] stores its nodes and names: each node once, in 16 bytes, found again by its
//! hash. The canonicalising constructors in `pool.rs` build nodes; this is where they are kept.

use super::{Expr, Name, Node, Num, Pool, TableId};
use crate::func::Func;

/// How the pool stores a node: 16 bytes, with the operands of a sum, product or call as a
/// range of the pool's one operand list instead of an allocation of their own. A model's
/// derivation interns millions of nodes: stored this way a sum of two terms takes 24 bytes
/// instead of 56 (a 24-byte node and a 32-byte heap block), a new node costs no allocation,
/// the nodes of one equation lie together, and copying a pool copies flat vectors.
#[derive(Clone, Copy, Debug)]
pub(super) enum Stored {
    Num(Num),
    Pi,
    Time,
    Sym(Name, u8),
    Add(Span),
    Mul(Span),
    Pow(Expr, Expr),
    Call(Func, Span),
    Table(TableId, u8, Expr),
}

/// Where a node's operands are in [`Pool`]'s operand list.
#[derive(Clone, Copy, Debug)]
pub(super) struct Span {
    start: u32,
    len: u32,
}

/// A node's 32-bit hash, kept beside it so the table grows without hashing any node again.
pub(super) fn hash_node(node: Node<'_>) -> u32 {
    use std::hash::{Hash, Hasher};
    let mut h = crate::hash::FastHasher::default();
    // A node with operands hashes its kind and its operands one by one (without the
    // slice's length, which the derived `Hash` would write first).
    let operands = match node {
        Node::Add(c) => {
            h.write_u8(4);
            c
        }
        Node::Mul(c) => {
            h.write_u8(5);
            c
        }
        Node::Call(f, c) => {
            h.write_u8(7);
            f.hash(&mut h);
            c
        }
        _ => {
            node.hash(&mut h);
            &[]
        }
    };
    for e in operands {
        h.write_u32(e.0);
    }
    fold(h.finish())
}

fn fold(h: u64) -> u32 {
    (h ^ (h >> 32)) as u32
}

/// The table's 64-bit hash from a stored 32-bit one: the odd multiplier spreads it into the
/// top bits, which hashbrown uses as its tag.
pub(super) fn spread(h: u32) -> u64 {
    u64::from(h).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

impl Pool {
    /// The node behind a handle.
    #[inline]
    pub fn node(&self, e: Expr) -> Node<'_> {
        self.view(self.nodes[e.0 as usize])
    }

    #[inline]
    pub(super) fn view(&self, stored: Stored) -> Node<'_> {
        // A span is always within the operand list, which only grows: the empty fallback is
        // never taken. It keeps the view free of a panic, so that a caller matching only,
        // say, a number costs no bounds check of operands it never looks at.
        let ops = |s: Span| {
            self.operands
                .get(s.start as usize..(s.start + s.len) as usize)
                .unwrap_or(&[])
        };
        match stored {
            Stored::Num(n) => Node::Num(n),
            Stored::Pi => Node::Pi,
            Stored::Time => Node::Time,
            Stored::Sym(n, order) => Node::Sym(n, order),
            Stored::Add(s) => Node::Add(ops(s)),
            Stored::Mul(s) => Node::Mul(ops(s)),
            Stored::Pow(b, e) => Node::Pow(b, e),
            Stored::Call(f, s) => Node::Call(f, ops(s)),
            Stored::Table(id, order, a) => Node::Table(id, order, a),
        }
    }

    /// The interned name `name`, interning it if new.
    pub fn name(&mut self, name: &str) -> Name {
        if let Some(&n) = self.name_index.get(name) {
            return n;
        }
        let n = Name(self.names.len() as u32);
        self.names.push(name.to_string());
        self.name_index.insert(name.to_string(), n);
        n
    }

    /// The name `name` if it was ever interned.
    pub fn find_name(&self, name: &str) -> Option<Name> {
        self.name_index.get(name).copied()
    }

    /// The text of an interned name.
    pub fn name_str(&self, name: Name) -> &str {
        &self.names[name.0 as usize]
    }

    /// The handle of `node`, storing it if it is new. A node that exists already is found
    /// from the borrowed view, without copying its operands.
    pub(crate) fn intern(&mut self, node: Node<'_>) -> Expr {
        let hash = hash_node(node);
        if let Some(&e) = self.index.find(spread(hash), |&e| {
            self.view(self.nodes[e.0 as usize]) == node
        }) {
            return e;
        }
        let mut span = |c: &[Expr]| {
            let start = self.operands.len();
            self.operands.extend_from_slice(c);
            // A pool of 2^32 operands would be 16 GiB of them; the handles are 32-bit too.
            // The end is checked, so the start and the length fit as well.
            let end =
                u32::try_from(self.operands.len()).expect("fewer than 2^32 operands in a pool");
            Span {
                start: start as u32,
                len: end - start as u32,
            }
        };
        let stored = match node {
            Node::Num(n) => Stored::Num(n),
            Node::Pi => Stored::Pi,
            Node::Time => Stored::Time,
            Node::Sym(n, order) => Stored::Sym(n, order),
            Node::Add(c) => Stored::Add(span(c)),
            Node::Mul(c) => Stored::Mul(span(c)),
            Node::Pow(b, e) => Stored::Pow(b, e),
            Node::Call(f, c) => Stored::Call(f, span(c)),
            Node::Table(id, order, a) => Stored::Table(id, order, a),
        };
        let e = Expr(self.nodes.len() as u32);
        self.nodes.push(stored);
        self.hashes.push(hash);
        let hashes = &self.hashes;
        self.index
            .insert_unique(spread(hash), e, |&e| spread(hashes[e.0 as usize]));
        e
    }
}
