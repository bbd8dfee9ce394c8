//! Compiling a set of outputs into a [`Tape`]: value numbering over the DAG (an instruction
//! with the same operation and operands is emitted once), products and powers lowered to the
//! cheapest instructions, then the layout: the instructions that depend on fixed inputs and
//! constants alone first, unused ones dropped, a sine followed by the cosine of its argument
//! fused into one `SinCos`.

use super::*;

/// Compiles `outputs` over `inputs`, `inputs[varying..]` fixed (see [`Tape::compile_split`]).
pub(super) fn compile(
    pool: &Pool,
    outputs: &[Expr],
    inputs: &[Leaf],
    varying: usize,
) -> Result<Tape, MissingInput> {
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
        op_index: FastMap::default(),
        memo: FastMap::default(),
    };
    for &e in &order {
        c.emit(e)?;
    }
    let outputs: Vec<u32> = outputs.iter().map(|&e| c.memo[&Key::Node(e)]).collect();
    Ok(c.finish(inputs.len(), varying, outputs))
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
    /// Every instruction emitted, by operation and operands (value numbering).
    op_index: FastMap<Op, u32>,
    memo: FastMap<Key, u32>,
}

// While compiling, a register number carries a tag in its two high bits saying which part of
// the final layout it lives in; `finish` turns tagged numbers into final indices.
const TAG: u32 = 0b11 << 30;
const TAG_OP: u32 = 0;
const TAG_INPUT: u32 = 0b01 << 30;
const TAG_CONST: u32 = 0b10 << 30;

/// `op` with its operands renamed by `map`.
fn map_operands(op: Op, map: impl Fn(u32) -> u32) -> Op {
    match op {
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
        Op::SinCos(a) => Op::SinCos(map(a)),
        Op::Table(id, order, a) => Op::Table(id, order, map(a)),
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

    /// The register of `op`: a new instruction, or the one that already computes it.
    fn push(&mut self, op: Op, source: Expr) -> u32 {
        // a + b and a·b are the same numbers as b + a and b·a (IEEE 754 addition and
        // multiplication commute), so one operand order serves both.
        let op = match op {
            Op::Add(a, b) if b < a => Op::Add(b, a),
            Op::Mul(a, b) if b < a => Op::Mul(b, a),
            op => op,
        };
        if let Some(&r) = self.op_index.get(&op) {
            return r;
        }
        self.ops.push((op, source));
        let r = TAG_OP | (self.ops.len() as u32 - 1);
        self.op_index.insert(op, r);
        r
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
            Node::Add(terms) => self.sum(e, terms)?,
            Node::Mul(factors) => {
                let (c, rest) = match pool.as_num(factors[0]) {
                    Some(c) => (c, &factors[1..]),
                    None => (1.0, factors),
                };
                let magnitude = self.product(e, c.abs(), rest)?;
                if c < 0.0 {
                    self.push(Op::Neg(magnitude), e)
                } else {
                    magnitude
                }
            }
            Node::Pow(b, x) => match pool.as_num(x) {
                Some(p) => self.power(e, b, p)?,
                None => {
                    let (rb, rx) = (self.emit(b)?, self.emit(x)?);
                    self.push(Op::Powf(rb, rx), e)
                }
            },
            Node::Call(f, args) => {
                let a = self.emit(args[0])?;
                match args.get(1) {
                    Some(&b) => {
                        let b = self.emit(b)?;
                        self.push(Op::F2(f, a, b), e)
                    }
                    None => self.push(Op::F1(f, a), e),
                }
            }
            Node::Table(id, order, a) => {
                let (id, order, a) = (id, order, a);
                let a = self.emit(a)?;
                self.push(Op::Table(id.0, order, a), e)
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
                Node::Pow(b, x) if pool.as_num(x).is_some_and(|p| p < 0.0) => {
                    let p = -pool.as_num(x).unwrap_or(-1.0);
                    (&mut denominator, self.positive_power(f, b, p)?)
                }
                _ => (&mut numerator, self.emit(f)?),
            };
            *slot = Some(match *slot {
                None => r,
                Some(a) => self.push(Op::Mul(a, r), e),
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

    /// Drops the instructions no output needs, puts those that depend on fixed inputs and
    /// constants alone first, fuses `sin` and `cos` of one operand, and renumbers registers
    /// into `[inputs | constants | ops]`.
    fn finish(self, inputs: usize, varying: usize, outputs: Vec<u32>) -> Tape {
        let n = self.ops.len();
        let op_index = |r: u32| (r & TAG == TAG_OP).then_some((r & !TAG) as usize);
        let mut live = vec![false; n];
        for &o in &outputs {
            if let Some(i) = op_index(o) {
                live[i] = true;
            }
        }
        for i in (0..n).rev() {
            if live[i] {
                let (a, b) = operands(&self.ops[i].0);
                for r in std::iter::once(a).chain(b) {
                    if let Some(j) = op_index(r) {
                        live[j] = true;
                    }
                }
            }
        }
        let mut fixed = vec![false; n];
        for i in 0..n {
            let (a, b) = operands(&self.ops[i].0);
            fixed[i] = std::iter::once(a).chain(b).all(|r| match r & TAG {
                TAG_INPUT => (r & !TAG) as usize >= varying,
                TAG_CONST => true,
                _ => fixed[(r & !TAG) as usize],
            });
        }
        // Fixed instructions first, each group in its original (topological) order: a fixed
        // instruction reads only fixed ones, so the order stays topological.
        let order: Vec<usize> = (0..n)
            .filter(|&i| live[i] && fixed[i])
            .chain((0..n).filter(|&i| live[i] && !fixed[i]))
            .collect();
        let (mut sines, mut cosines) = (FastMap::default(), FastMap::default());
        for &i in &order {
            match self.ops[i].0 {
                Op::F1(Func::Sin, a) => {
                    sines.insert(a, i);
                }
                Op::F1(Func::Cos, a) => {
                    cosines.insert(a, i);
                }
                _ => {}
            }
        }
        // Each sin/cos pair moves to where the first of the two was: both read only their
        // operand, which comes before either, and everything that reads them comes later.
        let mut placed = vec![false; n];
        let mut layout: Vec<(usize, bool)> = Vec::with_capacity(order.len());
        for &i in &order {
            if placed[i] {
                continue;
            }
            let pair = match self.ops[i].0 {
                Op::F1(Func::Sin, a) => cosines.get(&a).map(|&c| (i, c)),
                Op::F1(Func::Cos, a) => sines.get(&a).map(|&s| (s, i)),
                _ => None,
            };
            match pair {
                Some((s, c)) => {
                    layout.push((s, true));
                    layout.push((c, false));
                    placed[s] = true;
                    placed[c] = true;
                }
                None => layout.push((i, false)),
            }
        }
        let fixed_count = layout.iter().filter(|&&(i, _)| fixed[i]).count();
        let mut position = vec![0u32; n];
        for (k, &(i, _)) in layout.iter().enumerate() {
            position[i] = k as u32;
        }
        let base = (inputs + self.constants.len()) as u32;
        let map = |r: u32| -> u32 {
            let index = r & !TAG;
            match r & TAG {
                TAG_INPUT => index,
                TAG_CONST => inputs as u32 + index,
                _ => base + position[index as usize],
            }
        };
        let ops: Vec<Op> = layout
            .iter()
            .map(|&(i, fused)| match map_operands(self.ops[i].0, map) {
                Op::F1(Func::Sin, a) if fused => Op::SinCos(a),
                op => op,
            })
            .collect();
        let padded = (inputs + self.constants.len() + ops.len()).next_power_of_two();
        Tape {
            inputs,
            varying,
            padded,
            constants: self.constants,
            sources: layout.iter().map(|&(i, _)| self.ops[i].1).collect(),
            tables: self.pool.tables().to_vec(),
            ops,
            fixed: fixed_count,
            outputs: outputs.into_iter().map(map).collect(),
        }
    }
}
