//! Compiled tapes: a set of expressions flattened into one list of instructions.
//!
//! This is the hot path of every simulation and sweep. A tape is compiled once from DAG nodes;
//! because the DAG is hash-consed, a subexpression shared between outputs (or within one) is one
//! node and so one instruction: common-subexpression elimination comes for free. Registers are
//! laid out as `[inputs | constants | one per instruction]`; an instruction reads earlier
//! registers and writes its own, so evaluation is a single forward loop over a caller-owned
//! [`TapeWorkspace`] with no allocation.
//!
//! Compilation also picks cheaper, more accurate operations than the canonical form spells out:
//! `a + (-1)*b` becomes `a - b`, `a * b^-1` becomes `a / b`, `x^2` a multiplication, `x^(1/2)`
//! a square root and small integer powers `powi`.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use crate::hash::FastMap;

use crate::eval::{leaf_name, power, power_domain_error};
use crate::func::Func;
use crate::pool::{Expr, Leaf, Node, Pool};

mod batch;
pub use batch::BatchWorkspace;

/// One tape instruction; operands are register indices.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Recip(u32),
    Square(u32),
    Sqrt(u32),
    Powi(u32, i32),
    Powf(u32, u32),
    F1(Func, u32),
    F2(Func, u32, u32),
}

/// A tape needs a value for a leaf that is not among its inputs.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{name}` is used but is not an input of the tape")]
pub struct MissingInput {
    /// The leaf as written (`x'`, `t`).
    pub name: String,
}

/// An instruction that produced a value that is not finite from finite operands.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct TapeError {
    /// The DAG node whose instruction failed (print it with [`Pool::to_text`]).
    pub node: Expr,
    /// What went wrong, with the values.
    pub message: String,
}

/// A compiled set of expressions. See the module documentation.
#[derive(Clone, Debug)]
pub struct Tape {
    inputs: usize,
    constants: Vec<f64>,
    ops: Vec<Op>,
    /// The node each instruction computes, for [`Tape::eval_checked`].
    sources: Vec<Expr>,
    outputs: Vec<u32>,
}

/// The registers of one evaluation; make one per thread with [`Tape::workspace`].
#[derive(Clone, Debug)]
pub struct TapeWorkspace {
    registers: Vec<f64>,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Node(Expr),
    /// A product with the sign of its coefficient flipped.
    Negated(Expr),
    /// `base ^ p` for a positive `p` (a denominator).
    Power(Expr, u64),
}

struct Compiler<'a> {
    pool: &'a Pool,
    inputs: FastMap<Leaf, u32>,
    constants: Vec<f64>,
    constant_index: FastMap<u64, u32>,
    ops: Vec<(Op, Expr)>,
    memo: FastMap<Key, u32>,
}

// While compiling, a register number carries a tag in its two high bits saying which part of
// the final layout it lives in; `finish` turns tagged numbers into final indices.
const TAG: u32 = 0b11 << 30;
const TAG_OP: u32 = 0;
const TAG_INPUT: u32 = 0b01 << 30;
const TAG_CONST: u32 = 0b10 << 30;

impl Tape {
    /// Compiles `outputs`, reading `inputs` by position. Every leaf the outputs depend on must be
    /// an input.
    ///
    /// ```
    /// use sulky_expr::{Pool, Scope, Tape};
    /// let mut pool = Pool::new();
    /// let e = pool.parse("1/2*k*x^2", &Scope::default()).unwrap();
    /// let inputs = [pool.sym_leaf("k", 0), pool.sym_leaf("x", 0)];
    /// let tape = Tape::compile(&pool, &[e], &inputs).unwrap();
    /// let mut ws = tape.workspace();
    /// let mut out = [0.0];
    /// tape.eval(&[4.0, 3.0], &mut ws, &mut out);
    /// assert_eq!(out[0], 18.0);
    /// ```
    pub fn compile(pool: &Pool, outputs: &[Expr], inputs: &[Leaf]) -> Result<Tape, MissingInput> {
        let order = pool.topological(outputs);
        let mut c = Compiler {
            pool,
            inputs: inputs
                .iter()
                .enumerate()
                .map(|(i, &l)| (l, i as u32))
                .collect(),
            constants: Vec::new(),
            constant_index: FastMap::default(),
            ops: Vec::new(),
            memo: FastMap::default(),
        };
        for &e in &order {
            c.emit(e)?;
        }
        let outputs: Vec<u32> = outputs.iter().map(|&e| c.memo[&Key::Node(e)]).collect();
        Ok(c.finish(inputs.len(), outputs))
    }

    /// A fresh set of registers for this tape (the only allocation evaluation needs).
    pub fn workspace(&self) -> TapeWorkspace {
        let mut registers = vec![0.0; self.inputs + self.constants.len() + self.ops.len()];
        registers[self.inputs..self.inputs + self.constants.len()].copy_from_slice(&self.constants);
        TapeWorkspace { registers }
    }

    /// How many inputs it reads.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// How many outputs it writes.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// How many instructions it runs per evaluation.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether it runs no instruction (every output is an input or a constant).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates every output. Unchecked: a value outside a function's domain gives NaN, which
    /// the caller detects on the outputs and explains with [`Tape::eval_checked`].
    ///
    /// # Panics
    /// When `inputs`, `out` or the workspace do not have this tape's sizes.
    #[inline]
    pub fn eval(&self, inputs: &[f64], ws: &mut TapeWorkspace, out: &mut [f64]) {
        assert_eq!(inputs.len(), self.inputs, "tape input count");
        assert_eq!(out.len(), self.outputs.len(), "tape output count");
        let r = &mut ws.registers;
        assert_eq!(
            r.len(),
            self.inputs + self.constants.len() + self.ops.len(),
            "workspace of another tape"
        );
        r[..self.inputs].copy_from_slice(inputs);
        let base = self.inputs + self.constants.len();
        for (i, op) in self.ops.iter().enumerate() {
            r[base + i] = apply(op, r);
        }
        for (o, &reg) in out.iter_mut().zip(&self.outputs) {
            *o = r[reg as usize];
        }
    }

    /// Evaluates like [`Tape::eval`] but stops at the first instruction whose result is not
    /// finite although its operands are, and names its node and the values involved.
    pub fn eval_checked(
        &self,
        inputs: &[f64],
        ws: &mut TapeWorkspace,
        out: &mut [f64],
    ) -> Result<(), TapeError> {
        assert_eq!(inputs.len(), self.inputs, "tape input count");
        assert_eq!(out.len(), self.outputs.len(), "tape output count");
        let r = &mut ws.registers;
        r[..self.inputs].copy_from_slice(inputs);
        let base = self.inputs + self.constants.len();
        for (i, op) in self.ops.iter().enumerate() {
            let v = apply(op, r);
            if !v.is_finite() {
                let (a, b) = operands(op);
                let va = r[a as usize];
                let vb = b.map_or(0.0, |b| r[b as usize]);
                if va.is_finite() && vb.is_finite() {
                    return Err(TapeError {
                        node: self.sources[i],
                        message: explain(op, va, vb, v),
                    });
                }
            }
            r[base + i] = v;
        }
        for (o, &reg) in out.iter_mut().zip(&self.outputs) {
            *o = r[reg as usize];
        }
        Ok(())
    }
}

#[inline(always)]
fn apply(op: &Op, r: &[f64]) -> f64 {
    let g = |i: u32| r[i as usize];
    match *op {
        Op::Add(a, b) => g(a) + g(b),
        Op::Sub(a, b) => g(a) - g(b),
        Op::Mul(a, b) => g(a) * g(b),
        Op::Div(a, b) => g(a) / g(b),
        Op::Neg(a) => -g(a),
        Op::Recip(a) => 1.0 / g(a),
        Op::Square(a) => {
            let x = g(a);
            x * x
        }
        Op::Sqrt(a) => g(a).sqrt(),
        Op::Powi(a, n) => g(a).powi(n),
        Op::Powf(a, b) => power(g(a), g(b)),
        Op::F1(f, a) => f.apply(g(a), 0.0),
        Op::F2(f, a, b) => f.apply(g(a), g(b)),
    }
}

fn operands(op: &Op) -> (u32, Option<u32>) {
    match *op {
        Op::Add(a, b)
        | Op::Sub(a, b)
        | Op::Mul(a, b)
        | Op::Div(a, b)
        | Op::Powf(a, b)
        | Op::F2(_, a, b) => (a, Some(b)),
        Op::Neg(a) | Op::Recip(a) | Op::Square(a) | Op::Sqrt(a) | Op::Powi(a, _) | Op::F1(_, a) => {
            (a, None)
        }
    }
}

fn explain(op: &Op, a: f64, b: f64, v: f64) -> String {
    match *op {
        Op::Div(..) if b == 0.0 => "division by zero".to_string(),
        Op::Recip(_) if a == 0.0 => "division by zero".to_string(),
        Op::Sqrt(_) => format!("sqrt of a negative value (sqrt({a}))"),
        Op::Powi(_, n) if a == 0.0 => format!("division by zero (0^{n})"),
        Op::Powf(..) => {
            power_domain_error(a, b).unwrap_or_else(|| format!("{a}^{b} overflows to {v}"))
        }
        Op::F1(f, _) | Op::F2(f, ..) => f
            .domain_error(a, b)
            .unwrap_or_else(|| format!("`{}` overflows to {v}", f.name())),
        _ => format!("the value overflows to {v}"),
    }
}

impl Compiler<'_> {
    fn constant(&mut self, v: f64) -> u32 {
        let bits = v.to_bits();
        if let Some(&i) = self.constant_index.get(&bits) {
            return i;
        }
        let i = TAG_CONST | self.constants.len() as u32;
        self.constants.push(v);
        self.constant_index.insert(bits, i);
        i
    }

    fn push(&mut self, op: Op, source: Expr) -> u32 {
        self.ops.push((op, source));
        TAG_OP | (self.ops.len() as u32 - 1)
    }

    fn emit(&mut self, e: Expr) -> Result<u32, MissingInput> {
        if let Some(&r) = self.memo.get(&Key::Node(e)) {
            return Ok(r);
        }
        let pool = self.pool;
        let r = match pool.node(e) {
            Node::Num(n) => self.constant(n.value()),
            Node::Pi => self.constant(std::f64::consts::PI),
            Node::Time | Node::Sym(..) => {
                let leaf = pool.as_leaf(e).unwrap_or(Leaf::Time);
                match self.inputs.get(&leaf) {
                    Some(&slot) => TAG_INPUT | slot,
                    None => {
                        let name = match leaf {
                            Leaf::Sym(n, order) => leaf_name(pool.name_str(n), order),
                            Leaf::Time => "t".to_string(),
                        };
                        return Err(MissingInput { name });
                    }
                }
            }
            Node::Add(terms) => {
                let terms = terms.clone();
                self.sum(e, &terms)?
            }
            Node::Mul(factors) => {
                let factors = factors.clone();
                let (c, rest) = match pool.as_num(factors[0]) {
                    Some(c) => (c, &factors[1..]),
                    None => (1.0, &factors[..]),
                };
                let magnitude = self.product(e, c.abs(), rest)?;
                if c < 0.0 {
                    self.push(Op::Neg(magnitude), e)
                } else {
                    magnitude
                }
            }
            Node::Pow(b, x) => {
                let (b, x) = (*b, *x);
                match pool.as_num(x) {
                    Some(p) => self.power(e, b, p)?,
                    None => {
                        let (rb, rx) = (self.emit(b)?, self.emit(x)?);
                        self.push(Op::Powf(rb, rx), e)
                    }
                }
            }
            Node::Call(f, args) => {
                let (f, args) = (*f, args.clone());
                let a = self.emit(args[0])?;
                match args.get(1) {
                    Some(&b) => {
                        let b = self.emit(b)?;
                        self.push(Op::F2(f, a, b), e)
                    }
                    None => self.push(Op::F1(f, a), e),
                }
            }
        };
        self.memo.insert(Key::Node(e), r);
        Ok(r)
    }

    /// A sum, subtracting terms with negative coefficients instead of negating them.
    fn sum(&mut self, e: Expr, terms: &[Expr]) -> Result<u32, MissingInput> {
        let mut acc: Option<u32> = None;
        let mut negatives = Vec::new();
        for &t in terms {
            let (c, _) = (self.pool.coefficient(t), ());
            if c < 0.0 {
                negatives.push(t);
                continue;
            }
            let r = self.emit(t)?;
            acc = Some(match acc {
                None => r,
                Some(a) => self.push(Op::Add(a, r), e),
            });
        }
        for t in negatives {
            let r = self.negated(t)?;
            acc = Some(match acc {
                None => self.push(Op::Neg(r), e),
                Some(a) => self.push(Op::Sub(a, r), e),
            });
        }
        Ok(acc.unwrap_or_else(|| self.constant(0.0)))
    }

    /// The register of `-t` for a term `t` with a negative coefficient.
    fn negated(&mut self, t: Expr) -> Result<u32, MissingInput> {
        if let Some(&r) = self.memo.get(&Key::Negated(t)) {
            return Ok(r);
        }
        let pool = self.pool;
        let r = match pool.node(t) {
            Node::Num(n) => self.constant(-n.value()),
            Node::Mul(factors) => {
                let factors = factors.clone();
                let c = pool.as_num(factors[0]).unwrap_or(1.0);
                self.product(t, -c, &factors[1..])?
            }
            _ => {
                let r = self.emit(t)?;
                self.push(Op::Neg(r), t)
            }
        };
        self.memo.insert(Key::Negated(t), r);
        Ok(r)
    }

    /// `c * Π factors` for `c > 0`, dividing by factors with negative exponents.
    fn product(&mut self, e: Expr, c: f64, factors: &[Expr]) -> Result<u32, MissingInput> {
        let pool = self.pool;
        let mut numerator: Option<u32> = None;
        let mut denominator: Option<u32> = None;
        for &f in factors {
            let (slot, r) = match pool.node(f) {
                Node::Pow(b, x) if pool.as_num(*x).is_some_and(|p| p < 0.0) => {
                    let p = -pool.as_num(*x).unwrap_or(-1.0);
                    (&mut denominator, self.positive_power(f, *b, p)?)
                }
                _ => (&mut numerator, self.emit(f)?),
            };
            *slot = Some(match *slot {
                None => r,
                Some(a) => {
                    self.ops.push((Op::Mul(a, r), e));
                    TAG_OP | (self.ops.len() as u32 - 1)
                }
            });
        }
        let magnitude = match (numerator, denominator) {
            (Some(n), Some(d)) => self.push(Op::Div(n, d), e),
            (Some(n), None) => n,
            (None, Some(d)) => {
                if c != 1.0 {
                    let k = self.constant(c);
                    return Ok(self.push(Op::Div(k, d), e));
                }
                self.push(Op::Recip(d), e)
            }
            (None, None) => return Ok(self.constant(c)),
        };
        if c == 1.0 {
            Ok(magnitude)
        } else {
            let k = self.constant(c);
            Ok(self.push(Op::Mul(k, magnitude), e))
        }
    }

    fn power(&mut self, e: Expr, b: Expr, p: f64) -> Result<u32, MissingInput> {
        if p < 0.0 {
            let r = self.positive_power(e, b, -p)?;
            return Ok(self.push(Op::Recip(r), e));
        }
        self.positive_power(e, b, p)
    }

    /// `b ^ p` for `p > 0`.
    fn positive_power(&mut self, e: Expr, b: Expr, p: f64) -> Result<u32, MissingInput> {
        let key = Key::Power(b, p.to_bits());
        if let Some(&r) = self.memo.get(&key) {
            return Ok(r);
        }
        let rb = self.emit(b)?;
        let r = if p == 1.0 {
            rb
        } else if p == 2.0 {
            self.push(Op::Square(rb), e)
        } else if p == 0.5 {
            self.push(Op::Sqrt(rb), e)
        } else if p.fract() == 0.0 && p <= 1024.0 {
            self.push(Op::Powi(rb, p as i32), e)
        } else {
            let rp = self.constant(p);
            self.push(Op::Powf(rb, rp), e)
        };
        self.memo.insert(key, r);
        Ok(r)
    }

    /// Renumbers registers into `[inputs | constants | ops]`.
    fn finish(self, inputs: usize, outputs: Vec<u32>) -> Tape {
        let base = (inputs + self.constants.len()) as u32;
        let map = |r: u32| -> u32 {
            let index = r & !TAG;
            match r & TAG {
                TAG_INPUT => index,
                TAG_CONST => inputs as u32 + index,
                _ => base + index,
            }
        };
        let ops: Vec<Op> = self
            .ops
            .iter()
            .map(|(op, _)| match *op {
                Op::Add(a, b) => Op::Add(map(a), map(b)),
                Op::Sub(a, b) => Op::Sub(map(a), map(b)),
                Op::Mul(a, b) => Op::Mul(map(a), map(b)),
                Op::Div(a, b) => Op::Div(map(a), map(b)),
                Op::Neg(a) => Op::Neg(map(a)),
                Op::Recip(a) => Op::Recip(map(a)),
                Op::Square(a) => Op::Square(map(a)),
                Op::Sqrt(a) => Op::Sqrt(map(a)),
                Op::Powi(a, n) => Op::Powi(map(a), n),
                Op::Powf(a, b) => Op::Powf(map(a), map(b)),
                Op::F1(f, a) => Op::F1(f, map(a)),
                Op::F2(f, a, b) => Op::F2(f, map(a), map(b)),
            })
            .collect();
        Tape {
            inputs,
            constants: self.constants,
            sources: self.ops.iter().map(|&(_, s)| s).collect(),
            ops,
            outputs: outputs.into_iter().map(map).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scope;

    fn compile(src: &[&str], inputs: &[&str]) -> (Pool, Tape) {
        let mut pool = Pool::new();
        let outputs: Vec<Expr> = src
            .iter()
            .map(|s| pool.parse(s, &Scope::default()).unwrap())
            .collect();
        let leaves: Vec<Leaf> = inputs.iter().map(|n| pool.sym_leaf(n, 0)).collect();
        let tape = Tape::compile(&pool, &outputs, &leaves).unwrap();
        (pool, tape)
    }

    #[test]
    fn checked_evaluation_names_the_failing_node() {
        let (pool, tape) = compile(&["log(x) + k/(y - 1)"], &["x", "y", "k"]);
        let mut ws = tape.workspace();
        let mut out = [0.0];
        let err = tape
            .eval_checked(&[-1.0, 3.0, 2.0], &mut ws, &mut out)
            .unwrap_err();
        assert_eq!(pool.to_text(err.node), "log(x)");
        assert!(err.message.contains("not positive"), "{}", err.message);
        let err = tape
            .eval_checked(&[2.0, 1.0, 2.0], &mut ws, &mut out)
            .unwrap_err();
        assert_eq!(err.message, "division by zero");
        tape.eval_checked(&[1.0, 3.0, 2.0], &mut ws, &mut out)
            .unwrap();
        assert_eq!(out[0], 1.0);
    }

    #[test]
    fn shared_subexpressions_are_computed_once() {
        // Both outputs use sin(a*b)^2: one tape computes it once.
        let (_, both) = compile(&["sin(a*b)^2 + a", "sin(a*b)^2 * b"], &["a", "b"]);
        let (_, first) = compile(&["sin(a*b)^2 + a"], &["a", "b"]);
        let (_, second) = compile(&["sin(a*b)^2 * b"], &["a", "b"]);
        assert_eq!(both.len(), first.len() + second.len() - 3);
        let mut ws = both.workspace();
        let mut out = [0.0; 2];
        both.eval(&[0.5, 2.0], &mut ws, &mut out);
        let s = (1.0f64).sin().powi(2);
        assert!((out[0] - (s + 0.5)).abs() < 1e-15 && (out[1] - 2.0 * s).abs() < 1e-15);
    }

    #[test]
    fn missing_inputs_are_named() {
        let mut pool = Pool::new();
        let e = pool.parse("k*x'", &Scope::default()).unwrap();
        let k = pool.sym_leaf("k", 0);
        let err = Tape::compile(&pool, &[e], &[k]).unwrap_err();
        assert_eq!(err.name, "x'");
    }
}
