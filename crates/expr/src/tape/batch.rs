//! Evaluating a tape for many input sets at once (sweeps: one set per case).
//!
//! Registers are laid out lane-major per register, `registers[reg * lanes + lane]`, so each
//! instruction is one pass over `lanes` contiguous values: the interpreter's dispatch is paid
//! once per instruction rather than once per instruction and case, and the arithmetic loops
//! vectorise. The results are bit-for-bit those of [`Tape::eval`] on each lane (the same
//! operations in the same order).

use super::{Op, Tape, power};

/// The registers of a batched evaluation of one tape with a fixed number of lanes; make one
/// per thread with [`Tape::batch_workspace`].
#[derive(Clone, Debug)]
pub struct BatchWorkspace {
    lanes: usize,
    registers: Vec<f64>,
}

impl BatchWorkspace {
    /// How many input sets one evaluation takes.
    pub fn lanes(&self) -> usize {
        self.lanes
    }
}

impl Tape {
    /// Registers for evaluating `lanes` input sets at once (the only allocation).
    ///
    /// # Panics
    /// When `lanes` is zero.
    pub fn batch_workspace(&self, lanes: usize) -> BatchWorkspace {
        assert!(lanes > 0, "a batch has at least one lane");
        let registers_count = self.inputs + self.constants.len() + self.ops.len();
        let mut registers = vec![0.0; registers_count * lanes];
        for (k, &c) in self.constants.iter().enumerate() {
            let at = (self.inputs + k) * lanes;
            registers[at..at + lanes].fill(c);
        }
        BatchWorkspace { lanes, registers }
    }

    /// Evaluates every output for each of the workspace's lanes: input `i` of lane `l` is
    /// `inputs[i * lanes + l]`, output `o` of lane `l` goes to `out[o * lanes + l]`. Unchecked
    /// like [`Tape::eval`]: a lane with a value outside a function's domain gets NaN there
    /// (evaluate that lane with [`Tape::eval_checked`] to explain it).
    ///
    /// ```
    /// use sulky_expr::{Pool, Scope, Tape};
    /// let mut pool = Pool::new();
    /// let e = pool.parse("k*x^2 + sin(x)", &Scope::default()).unwrap();
    /// let inputs = [pool.sym_leaf("k", 0), pool.sym_leaf("x", 0)];
    /// let tape = Tape::compile(&pool, &[e], &inputs).unwrap();
    /// let mut ws = tape.batch_workspace(2);
    /// let mut out = [0.0; 2];
    /// // k = (1, 2), x = (3, 0.5)
    /// tape.eval_batch(&[1.0, 2.0, 3.0, 0.5], &mut ws, &mut out);
    /// assert_eq!(out, [9.0 + 3f64.sin(), 0.5 + 0.5f64.sin()]);
    /// ```
    ///
    /// # Panics
    /// When `inputs`, `out` or the workspace do not have this tape's sizes.
    pub fn eval_batch(&self, inputs: &[f64], ws: &mut BatchWorkspace, out: &mut [f64]) {
        let lanes = ws.lanes;
        assert_eq!(inputs.len(), self.inputs * lanes, "batch input count");
        assert_eq!(out.len(), self.outputs.len() * lanes, "batch output count");
        let base = self.inputs + self.constants.len();
        let r = &mut ws.registers;
        assert_eq!(
            r.len(),
            (base + self.ops.len()) * lanes,
            "batch workspace of another tape"
        );
        r[..inputs.len()].copy_from_slice(inputs);
        for (i, op) in self.ops.iter().enumerate() {
            // Every operand is an earlier register, so it lies before the destination.
            let (read, rest) = r.split_at_mut((base + i) * lanes);
            let dst = &mut rest[..lanes];
            let reg = |k: u32| &read[k as usize * lanes..(k as usize + 1) * lanes];
            match *op {
                Op::Add(a, b) => binary(dst, reg(a), reg(b), |x, y| x + y),
                Op::Sub(a, b) => binary(dst, reg(a), reg(b), |x, y| x - y),
                Op::Mul(a, b) => binary(dst, reg(a), reg(b), |x, y| x * y),
                Op::Div(a, b) => binary(dst, reg(a), reg(b), |x, y| x / y),
                Op::Powf(a, b) => binary(dst, reg(a), reg(b), power),
                Op::F2(f, a, b) => binary(dst, reg(a), reg(b), |x, y| f.apply(x, y)),
                Op::Neg(a) => unary(dst, reg(a), |x| -x),
                Op::Recip(a) => unary(dst, reg(a), |x| 1.0 / x),
                Op::Square(a) => unary(dst, reg(a), |x| x * x),
                Op::Sqrt(a) => unary(dst, reg(a), f64::sqrt),
                Op::Powi(a, n) => unary(dst, reg(a), |x| x.powi(n)),
                Op::F1(f, a) => unary(dst, reg(a), |x| f.apply(x, 0.0)),
                // The cos that follows is computed by its own instruction: a lane-wise loop of
                // one function vectorises better than the fused pair.
                Op::SinCos(a) => unary(dst, reg(a), f64::sin),
                Op::Table(id, order, a) => {
                    let table = &self.tables[id as usize];
                    unary(dst, reg(a), |x| table.eval(x, order));
                }
            }
        }
        for (o, &reg) in out.chunks_exact_mut(lanes).zip(&self.outputs) {
            let at = reg as usize * lanes;
            o.copy_from_slice(&r[at..at + lanes]);
        }
    }
}

#[inline(always)]
fn binary(dst: &mut [f64], a: &[f64], b: &[f64], f: impl Fn(f64, f64) -> f64) {
    for ((d, &x), &y) in dst.iter_mut().zip(a).zip(b) {
        *d = f(x, y);
    }
}

#[inline(always)]
fn unary(dst: &mut [f64], a: &[f64], f: impl Fn(f64) -> f64) {
    for (d, &x) in dst.iter_mut().zip(a) {
        *d = f(x);
    }
}

#[cfg(test)]
mod tests {
    use crate::{Leaf, Pool, Scope, Tape};

    /// Every lane of a batch equals a scalar evaluation bit for bit, for a tape that uses
    /// every kind of instruction.
    #[test]
    fn lanes_equal_scalar_evaluations() {
        let mut pool = Pool::new();
        let text = "a*b - a/b + (-a) + 1/b + a^2 + sqrt(b) + a^3 + b^a + sin(a) + atan2(a, b) + cos(t) + a*cos(a)";
        let e = pool.parse(text, &Scope::default()).unwrap();
        let inputs = [pool.sym_leaf("a", 0), pool.sym_leaf("b", 0), Leaf::Time];
        let two = pool.num(2.0);
        let tape = Tape::compile(&pool, &[e, two], &inputs).unwrap();
        assert!(
            tape.ops.iter().any(|op| matches!(op, super::Op::SinCos(_))),
            "sin(a) and cos(a) are one instruction: {:?}",
            tape.ops
        );
        let lanes = 5;
        let sets: Vec<[f64; 3]> = (0..lanes)
            .map(|l| [0.3 + l as f64, 1.7 + 0.25 * l as f64, -0.4 * l as f64])
            .collect();
        let mut soa = vec![0.0; 3 * lanes];
        for (l, s) in sets.iter().enumerate() {
            for (i, v) in s.iter().enumerate() {
                soa[i * lanes + l] = *v;
            }
        }
        let mut ws = tape.batch_workspace(lanes);
        let mut out = vec![0.0; 2 * lanes];
        tape.eval_batch(&soa, &mut ws, &mut out);
        let mut scalar_ws = tape.workspace();
        for (l, s) in sets.iter().enumerate() {
            let mut want = [0.0; 2];
            tape.eval(s, &mut scalar_ws, &mut want);
            assert_eq!(out[l].to_bits(), want[0].to_bits(), "lane {l}");
            assert_eq!(out[lanes + l].to_bits(), 2f64.to_bits());
        }
    }
}
