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
//! a square root and small integer powers `powi`. Two instructions with the same operation on
//! the same registers (which different DAG nodes can lower to) are merged, instructions no
//! output needs are dropped, and `sin` and `cos` of one argument are computed by one call
//! (`sin_cos`). None of this changes a result by a bit: every value is computed by the same
//! operation from the same operands as the canonical form's lowering.
//!
//! **Fixed inputs.** In a simulation most inputs are parameters, which stay the same over
//! millions of evaluations. [`Tape::compile_split`] declares the inputs after a given position
//! *fixed*: the instructions that depend on fixed inputs and constants alone are placed first,
//! run once by [`Tape::set_fixed`], and skipped by [`Tape::eval_varying`], which reads only the
//! varying inputs. [`Tape::eval`] always runs every instruction.

#![allow(
    clippy::float_cmp,
    reason = "canonical forms compare numbers exactly: 1, -1, 1/2 and 2 are identities or special forms, not approximations"
)]

use std::cell::Cell;

use crate::hash::FastMap;

use crate::eval::{leaf_name, power, power_domain_error};
use crate::func::Func;
use crate::pool::{Expr, Leaf, Node, Pool};
use crate::table::Table;
use std::sync::Arc;

mod batch;
mod compile;
pub use batch::BatchWorkspace;

/// One tape instruction; operands are register indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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
    /// `sin` of the operand into this instruction's register and its `cos` into the next
    /// one's. The next instruction is always `F1(Func::Cos, a)` of the same operand, so an
    /// evaluator that does not fuse the two may treat this one as `F1(Func::Sin, a)`.
    SinCos(u32),
    /// The derivative of the given order of the tape's table (by [`TableId`](crate::TableId)
    /// number) at the operand.
    Table(u32, u8, u32),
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
    /// Inputs `[..varying]` vary between calls of [`Tape::eval_varying`]; the others are fixed.
    varying: usize,
    constants: Vec<f64>,
    ops: Vec<Op>,
    /// `ops[..fixed]` read fixed inputs, constants and each other only.
    fixed: usize,
    /// The node each instruction computes, for [`Tape::eval_checked`].
    sources: Vec<Expr>,
    /// The tabulated functions of the pool it was compiled from, by [`TableId`](crate::TableId).
    tables: Vec<Arc<Table>>,
    outputs: Vec<u32>,
    /// The length of a workspace's registers: the registers in use, padded to a power of two
    /// (see `run`).
    padded: usize,
}

/// The registers of one evaluation; make one per thread with [`Tape::workspace`].
#[derive(Clone, Debug)]
pub struct TapeWorkspace {
    registers: Vec<f64>,
    fixed: Fixed,
}

/// What the registers of the fixed inputs and instructions hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fixed {
    /// Nothing yet: [`Tape::eval_varying`] needs [`Tape::set_fixed`] first.
    Unset,
    /// Fixed inputs, but the instructions may not have run on them all (a checked evaluation
    /// stopped early): [`Tape::eval_varying`] runs them first.
    Stale,
    /// Fixed inputs and the values of every instruction that depends on them alone.
    Ready,
}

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
        Tape::compile_split(pool, outputs, inputs, inputs.len())
    }

    /// Compiles like [`Tape::compile`], with `inputs[varying..]` fixed (parameters): the
    /// instructions that depend on them and on constants alone run in [`Tape::set_fixed`],
    /// the others in [`Tape::eval_varying`].
    ///
    /// ```
    /// use sulky_expr::{Pool, Scope, Tape};
    /// let mut pool = Pool::new();
    /// let e = pool.parse("k*m*x", &Scope::default()).unwrap();
    /// let inputs = [pool.sym_leaf("x", 0), pool.sym_leaf("k", 0), pool.sym_leaf("m", 0)];
    /// let tape = Tape::compile_split(&pool, &[e], &inputs, 1).unwrap();
    /// let mut ws = tape.workspace();
    /// tape.set_fixed(&[2.0, 5.0], &mut ws); // k·m is computed here, once
    /// let mut out = [0.0];
    /// tape.eval_varying(&[3.0], &mut ws, &mut out);
    /// assert_eq!(out[0], 30.0);
    /// ```
    ///
    /// # Panics
    /// When `varying` exceeds the number of inputs.
    pub fn compile_split(
        pool: &Pool,
        outputs: &[Expr],
        inputs: &[Leaf],
        varying: usize,
    ) -> Result<Tape, MissingInput> {
        assert!(varying <= inputs.len(), "more varying inputs than inputs");
        compile::compile(pool, outputs, inputs, varying)
    }

    /// A fresh set of registers for this tape (the only allocation evaluation needs).
    pub fn workspace(&self) -> TapeWorkspace {
        let mut registers = vec![0.0; self.padded];
        registers[self.inputs..self.inputs + self.constants.len()].copy_from_slice(&self.constants);
        TapeWorkspace {
            registers,
            fixed: Fixed::Unset,
        }
    }

    /// How many inputs it reads.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// How many of its inputs vary between calls of [`Tape::eval_varying`] (the first ones).
    pub fn varying_inputs(&self) -> usize {
        self.varying
    }

    /// How many outputs it writes.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// How many instructions it runs per evaluation.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// How many of them [`Tape::eval_varying`] runs (the others depend on fixed inputs only).
    pub fn varying_len(&self) -> usize {
        self.ops.len() - self.fixed
    }

    /// Whether it runs no instruction (every output is an input or a constant).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Checks that `ws` was made by this tape.
    #[inline]
    fn check_workspace(&self, ws: &TapeWorkspace) {
        assert_eq!(ws.registers.len(), self.padded, "workspace of another tape");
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
        self.check_workspace(ws);
        ws.registers[..self.inputs].copy_from_slice(inputs);
        let base = self.inputs + self.constants.len();
        run(&self.tables, &self.ops, &mut ws.registers, base);
        ws.fixed = Fixed::Ready;
        gather(&self.outputs, &ws.registers, out);
    }

    /// Sets the fixed inputs (`inputs[varying..]` of [`Tape::compile_split`]) and runs the
    /// instructions that depend on them alone, for the calls of [`Tape::eval_varying`] that
    /// follow.
    ///
    /// # Panics
    /// When `fixed` or the workspace do not have this tape's sizes.
    pub fn set_fixed(&self, fixed: &[f64], ws: &mut TapeWorkspace) {
        assert_eq!(
            fixed.len(),
            self.inputs - self.varying,
            "tape fixed input count"
        );
        self.check_workspace(ws);
        ws.registers[self.varying..self.inputs].copy_from_slice(fixed);
        let base = self.inputs + self.constants.len();
        run(
            &self.tables,
            &self.ops[..self.fixed],
            &mut ws.registers,
            base,
        );
        ws.fixed = Fixed::Ready;
    }

    /// Evaluates every output from the varying inputs (`inputs[..varying]` of
    /// [`Tape::compile_split`]) and the fixed ones last given to [`Tape::set_fixed`] (or to
    /// [`Tape::eval`]), running only the instructions that depend on varying inputs. Unchecked,
    /// as [`Tape::eval`].
    ///
    /// # Panics
    /// When `varying`, `out` or the workspace do not have this tape's sizes, or the workspace
    /// has never been given fixed inputs.
    #[inline(always)]
    pub fn eval_varying(&self, varying: &[f64], ws: &mut TapeWorkspace, out: &mut [f64]) {
        assert_eq!(varying.len(), self.varying, "tape varying input count");
        assert_eq!(out.len(), self.outputs.len(), "tape output count");
        self.check_workspace(ws);
        if ws.fixed != Fixed::Ready {
            self.redo_fixed(ws);
        }
        copy_small(&mut ws.registers[..self.varying], varying);
        let base = self.inputs + self.constants.len() + self.fixed;
        run(
            &self.tables,
            &self.ops[self.fixed..],
            &mut ws.registers,
            base,
        );
        gather(&self.outputs, &ws.registers, out);
    }

    /// Runs the fixed instructions on the fixed inputs in the registers, after a checked
    /// evaluation that may have stopped before them.
    #[cold]
    #[inline(never)]
    fn redo_fixed(&self, ws: &mut TapeWorkspace) {
        assert!(
            ws.fixed == Fixed::Stale,
            "Tape::set_fixed must be called before Tape::eval_varying"
        );
        let base = self.inputs + self.constants.len();
        run(
            &self.tables,
            &self.ops[..self.fixed],
            &mut ws.registers,
            base,
        );
        ws.fixed = Fixed::Ready;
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
        self.check_workspace(ws);
        ws.fixed = Fixed::Stale;
        let r = &mut ws.registers;
        r[..self.inputs].copy_from_slice(inputs);
        let base = self.inputs + self.constants.len();
        for (i, op) in self.ops.iter().enumerate() {
            let v = apply(op, &self.tables, r);
            if !v.is_finite() {
                let (a, b) = operands(op);
                let va = r[a as usize];
                let vb = b.map_or(0.0, |b| r[b as usize]);
                if va.is_finite() && vb.is_finite() {
                    return Err(TapeError {
                        node: self.sources[i],
                        message: explain(op, &self.tables, va, vb, v),
                    });
                }
            }
            r[base + i] = v;
        }
        ws.fixed = Fixed::Ready;
        gather(&self.outputs, r, out);
        Ok(())
    }
}

/// Runs `ops`, whose results go to the registers from `first` on. The registers are seen as
/// cells so that the results can be written through an iterator while the operands are read
/// by index, and there is a power of two of them, so that an index masked with their number
/// less one is in bounds by construction: neither needs a bounds check (an operand index is
/// always below the register count, so the mask leaves it unchanged).
#[inline(always)]
fn run(tables: &[Arc<Table>], ops: &[Op], registers: &mut [f64], first: usize) {
    let r = Cell::from_mut(registers).as_slice_of_cells();
    let results = &r[first..first + ops.len()];
    debug_assert!(r.len().is_power_of_two());
    let mask = r.len().wrapping_sub(1);
    let r = &r[..=mask];
    let g = |i: u32| r[i as usize & mask].get();
    let mut it = ops.iter().zip(results);
    while let Some((op, result)) = it.next() {
        let v = match *op {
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
            Op::SinCos(a) => {
                let (s, c) = sin_cos(g(a));
                // The next instruction is this operand's cos: write it and skip it.
                if let Some((_, next)) = it.next() {
                    next.set(c);
                }
                s
            }
            Op::Table(id, order, a) => table(tables, id, order, g(a)),
        };
        result.set(v);
    }
}

/// `x.sin_cos()` in a function of its own: inlined into the loop, the cosine's call would be
/// moved into the branch that stores it, and the two calls would no longer be fused into one
/// (glibc's `sincos`, which gives the same bits as `sin` and `cos`).
#[inline(never)]
fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// out[k] = the register of output k.
#[inline(always)]
fn gather(outputs: &[u32], registers: &[f64], out: &mut [f64]) {
    for (o, &reg) in out.iter_mut().zip(outputs) {
        *o = registers[reg as usize];
    }
}

/// `dst ← src` for the few values of a tape's varying inputs, without a call to `memcpy`.
#[inline(always)]
fn copy_small(dst: &mut [f64], src: &[f64]) {
    match (dst, src) {
        ([d], [s]) => *d = *s,
        ([d0, d1], [s0, s1]) => {
            *d0 = *s0;
            *d1 = *s1;
        }
        (dst, src) => dst.copy_from_slice(src),
    }
}

/// One instruction's value, each on its own (for [`Tape::eval_checked`]: a `SinCos` gives the
/// sine, and the cosine that follows it is computed by itself).
#[inline(always)]
fn apply(op: &Op, tables: &[Arc<Table>], r: &[f64]) -> f64 {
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
        Op::SinCos(a) => g(a).sin(),
        Op::Table(id, order, a) => table(tables, id, order, g(a)),
    }
}

/// A table's derivative at `x`, out of line: the instruction is rare, the loop is hot.
#[inline(never)]
fn table(tables: &[Arc<Table>], id: u32, order: u8, x: f64) -> f64 {
    tables[id as usize].eval(x, order)
}

fn operands(op: &Op) -> (u32, Option<u32>) {
    match *op {
        Op::Add(a, b)
        | Op::Sub(a, b)
        | Op::Mul(a, b)
        | Op::Div(a, b)
        | Op::Powf(a, b)
        | Op::F2(_, a, b) => (a, Some(b)),
        Op::Neg(a)
        | Op::Recip(a)
        | Op::Square(a)
        | Op::Sqrt(a)
        | Op::Powi(a, _)
        | Op::F1(_, a)
        | Op::SinCos(a)
        | Op::Table(_, _, a) => (a, None),
    }
}

fn explain(op: &Op, tables: &[Arc<Table>], a: f64, b: f64, v: f64) -> String {
    match *op {
        Op::Table(id, ..) if !tables[id as usize].covers(a) => {
            crate::table::outside(&tables[id as usize], a)
        }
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
        Op::SinCos(_) => format!("`sin` overflows to {v}"),
        _ => format!("the value overflows to {v}"),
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

    fn compile_split(src: &[&str], inputs: &[&str], varying: usize) -> Tape {
        let mut pool = Pool::new();
        let outputs: Vec<Expr> = src
            .iter()
            .map(|s| pool.parse(s, &Scope::default()).unwrap())
            .collect();
        let leaves: Vec<Leaf> = inputs.iter().map(|n| pool.sym_leaf(n, 0)).collect();
        Tape::compile_split(&pool, &outputs, &leaves, varying).unwrap()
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

    /// xorshift in [−1, 1).
    fn random(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn sine_and_cosine_of_one_argument_are_one_call() {
        let (_, tape) = compile(
            &["a*sin(w*s) + b*cos(w*s)", "cos(w*s)*sin(s)", "cos(s)"],
            &["s", "w", "a", "b"],
        );
        let fused: Vec<usize> = (0..tape.ops.len())
            .filter(|&i| matches!(tape.ops[i], Op::SinCos(_)))
            .collect();
        assert_eq!(fused.len(), 2, "{:?}", tape.ops);
        for i in fused {
            let Op::SinCos(a) = tape.ops[i] else {
                unreachable!()
            };
            assert_eq!(tape.ops[i + 1], Op::F1(Func::Cos, a));
        }
        // The fused call gives the bits of separate ones (eval_checked computes them apart).
        let mut seed = 7;
        let mut ws = tape.workspace();
        let (mut fast, mut slow) = ([0.0; 3], [0.0; 3]);
        for _ in 0..1000 {
            let x: Vec<f64> = (0..4).map(|k| random(&mut seed) * 10f64.powi(k)).collect();
            tape.eval(&x, &mut ws, &mut fast);
            tape.eval_checked(&x, &mut ws, &mut slow).unwrap();
            assert_eq!(fast.map(f64::to_bits), slow.map(f64::to_bits), "at {x:?}");
        }
    }

    #[test]
    fn repeated_and_unused_instructions_are_dropped() {
        // k*x*y and y*x*k are one product; the two outputs share it, and nothing else is run.
        let (_, tape) = compile(&["k*x*y + 1", "y*(x*k) - 1"], &["x", "y", "k"]);
        assert_eq!(tape.len(), 4, "{:?}", tape.ops);
        let mut ws = tape.workspace();
        let mut out = [0.0; 2];
        tape.eval(&[2.0, 3.0, 5.0], &mut ws, &mut out);
        assert_eq!(out, [31.0, 29.0]);
    }

    #[test]
    fn fixed_inputs_are_hoisted_out_of_the_varying_evaluation() {
        let src = ["k*m*sin(w*s) + c*x*cos(w*s)", "sqrt(k/m)*x + c^2"];
        let names = ["s", "x", "k", "m", "w", "c"];
        let (_, full) = compile(&src, &names);
        let split = compile_split(&src, &names, 2);
        // k·m, k/m, sqrt(k/m) and c² are fixed: only the rest runs per call.
        assert_eq!(split.len(), full.len());
        assert_eq!(split.varying_len(), full.len() - 4, "{:?}", split.ops);
        let mut seed = 11;
        let (mut ws, mut ws_full) = (split.workspace(), full.workspace());
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        for round in 0..20 {
            let p: Vec<f64> = (0..4).map(|_| 1.5 + random(&mut seed)).collect();
            split.set_fixed(&p, &mut ws);
            for _ in 0..50 {
                let v = [10.0 * random(&mut seed), random(&mut seed)];
                split.eval_varying(&v, &mut ws, &mut a);
                let all: Vec<f64> = v.iter().chain(&p).copied().collect();
                full.eval(&all, &mut ws_full, &mut b);
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "round {round}");
            }
        }
    }

    #[test]
    fn a_failed_checked_evaluation_leaves_the_fixed_part_to_be_redone() {
        let mut pool = Pool::new();
        let e = pool.parse("x/c + log(c)", &Scope::default()).unwrap();
        let leaves = [pool.sym_leaf("x", 0), pool.sym_leaf("c", 0)];
        let tape = Tape::compile_split(&pool, &[e], &leaves, 1).unwrap();
        let mut ws = tape.workspace();
        let mut out = [0.0];
        // log(c) fails in the fixed part; the registers then hold c = -1 but not log(c).
        assert!(tape.eval_checked(&[1.0, -1.0], &mut ws, &mut out).is_err());
        tape.eval_varying(&[2.0], &mut ws, &mut out);
        assert!(out[0].is_nan());
        tape.set_fixed(&[1.0], &mut ws);
        tape.eval_varying(&[2.0], &mut ws, &mut out);
        assert_eq!(out[0], 2.0);
    }

    #[test]
    #[should_panic(expected = "set_fixed")]
    fn varying_evaluation_needs_fixed_inputs_first() {
        let (_, tape) = compile(&["x*k"], &["x", "k"]);
        let mut ws = tape.workspace();
        tape.eval_varying(&[1.0, 2.0], &mut ws, &mut [0.0]);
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
