//! The residual of a linear model with constant coefficients, r = f(t) + K q + C q' + M q'',
//! as a tape for f alone and sparse products for the rest.
//!
//! [`crate::Mechanical`] compiles the residuals into one tape, which serves every model. For a
//! linear model whose M, C and K depend on the parameters alone, most of that tape recomputes
//! the same stamps (k·(x_i − x_j), m·x_i'') at every call. Here they are numbers, evaluated once
//! per parameter set, and only f(t) = r(t, 0, 0, 0) is interpreted, with the input definitions
//! substituted into it so that it reads t and the parameters alone (no separate tape for the
//! inputs). On the chain of 1000 masses the residual tape has about 9000 instructions and f
//! none. The parameters are f's fixed inputs ([`Tape::compile_split`]), so per call only the
//! instructions that depend on t run (on the disk model, 10 of 17), and f at the last time asked
//! is kept: Dormand–Prince's last two stages share their time.
//!
//! K, C and M are kept by rows ([`Rows`]), and each row's sum is accumulated in a register in
//! the order the entry-by-entry updates `r_i += K_ij q_j` (then C, then M) would run, so the
//! result is the same to the bit.

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf, Pool, Tape, TapeWorkspace};

/// f(t) compiled, and the entries of K, C and M row by row.
#[derive(Clone, Debug)]
pub(crate) struct Affine {
    /// f over t and the parameters, the parameters fixed.
    forcing: Tape,
    /// f at the time (its bits) last evaluated, when f varies with t: Dormand–Prince's last two
    /// stages share their time.
    last: Option<(u64, Vec<f64>)>,
    /// The number of coordinates (rows).
    n: usize,
    t_slot: usize,
    ws: TapeWorkspace,
    k: Rows,
    c: Rows,
    m: Rows,
    /// K and C side by side, over y = [q, q'] (each row's K entries, then its C entries).
    kc: Rows,
}

/// A sparse matrix by rows (compressed sparse rows): row i's entries are the (column, value)
/// pairs `entries[start[i]..start[i + 1]]`, in the order they were given.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Rows {
    start: Vec<usize>,
    entries: Vec<(usize, f64)>,
}

impl Rows {
    /// The n-row matrix with `entries` (row, column, value), each row's in the given order.
    pub(crate) fn new(
        n: usize,
        entries: impl Iterator<Item = (usize, usize, f64)> + Clone,
    ) -> Rows {
        let mut start = vec![0; n + 1];
        for (i, _, _) in entries.clone() {
            start[i + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut out = vec![(0, 0.0); start[n]];
        for (i, j, v) in entries {
            out[next[i]] = (j, v);
            next[i] += 1;
        }
        Rows {
            start,
            entries: out,
        }
    }

    /// The nonzero entries of a dense matrix given row by row, `cols` to a row.
    pub(crate) fn from_dense(rows: usize, cols: usize, data: &[f64]) -> Rows {
        Rows::new(
            rows,
            (0..rows).flat_map(move |i| {
                (0..cols).filter_map(move |j| {
                    let v = data[i * cols + j];
                    (v != 0.0).then_some((i, j, v))
                })
            }),
        )
    }

    /// Each row's entries, in row order.
    #[inline(always)]
    pub(crate) fn rows(&self) -> impl Iterator<Item = &[(usize, f64)]> {
        self.start.windows(2).map(|w| &self.entries[w[0]..w[1]])
    }

    /// out_i ← out_i + Σ_j a_ij x_j for each row i, the sum accumulated in a register in the
    /// entries' order (the same additions as `out_i += a_ij x_j` entry by entry).
    #[inline(always)]
    pub(crate) fn add_product(&self, x: &[f64], out: &mut [f64]) {
        let n = out.len().min(self.start.len().saturating_sub(1));
        let (start, out) = (&self.start[..=n], &mut out[..n]);
        for i in 0..n {
            let mut acc = out[i];
            for &(j, a) in &self.entries[start[i]..start[i + 1]] {
                acc += a * x[j];
            }
            out[i] = acc;
        }
    }
}

/// acc + Σ a·x_j over a row's entries (j, a), in their order.
#[inline(always)]
pub(crate) fn row_dot(row: &[(usize, f64)], x: &[f64], mut acc: f64) -> f64 {
    for &(j, a) in row {
        acc += a * x[j];
    }
    acc
}

impl Affine {
    /// The affine form of `residuals` over the slot vector `leaves`, which holds q, q', q'' (n
    /// each), then the inputs and their two rates (defined by `inputs`, in that order), then t
    /// and the parameters. None when some coefficient (`coefficients`: every nonzero ∂r/∂q,
    /// ∂r/∂q', ∂r/∂q'') depends on anything but the parameters. The caller has established
    /// that the residuals are linear in q, q' and q''.
    pub(crate) fn compile(
        pool: &mut Pool,
        residuals: &[Expr],
        coefficients: &[Expr],
        leaves: &[Leaf],
        n: usize,
        inputs: &[Expr],
    ) -> Option<Affine> {
        let t_slot = 3 * n + inputs.len();
        let parameters = &leaves[t_slot + 1..];
        if !pool
            .leaves(coefficients)
            .iter()
            .all(|l| parameters.contains(l))
        {
            return None;
        }
        let zero = pool.num(0.0);
        let mut map: HashMap<Expr, Expr> = leaves[..3 * n]
            .iter()
            .map(|&l| (pool.leaf(l), zero))
            .collect();
        for (&l, &definition) in leaves[3 * n..].iter().zip(inputs) {
            map.insert(pool.leaf(l), definition);
        }
        let forcing: Vec<Expr> = residuals
            .iter()
            .map(|&r| pool.substitute(r, &map))
            .collect();
        // Only t and the parameters are left (the tape does not copy the other slots in), and
        // only t varies between calls.
        let forcing = Tape::compile_split(pool, &forcing, &leaves[t_slot..], 1).ok()?;
        Some(Affine {
            last: None,
            n,
            t_slot,
            ws: forcing.workspace(),
            forcing,
            k: Rows::default(),
            c: Rows::default(),
            m: Rows::default(),
            kc: Rows::default(),
        })
    }

    /// Sets the parameters of f from the slots.
    pub(crate) fn set_parameters(&mut self, slots: &[f64]) {
        self.forcing
            .set_fixed(&slots[self.t_slot + 1..], &mut self.ws);
        // Held at no time yet: the bits of NaN, which no time has.
        self.last =
            (self.forcing.varying_len() > 0).then(|| (f64::NAN.to_bits(), vec![0.0; self.n]));
    }

    /// Sets K and C from the tangent entries (row, column, 0 for K or 1 for C) and their values,
    /// and M from the mass entries and theirs.
    pub(crate) fn set_coefficients(
        &mut self,
        tangent: &[(usize, usize, u8)],
        tangent_values: &[f64],
        mass: &[(usize, usize)],
        mass_values: &[f64],
    ) {
        let rows = self.n;
        let entries = |which: u8| {
            tangent
                .iter()
                .zip(tangent_values)
                .filter(move |&(&(_, _, w), _)| w == which)
                .map(|(&(i, j, _), &v)| (i, j, v))
        };
        self.k = Rows::new(rows, entries(0));
        self.c = Rows::new(rows, entries(1));
        let n = self.n;
        // Rows keeps the given order within a row: each row's K entries before its C entries.
        self.kc = Rows::new(
            rows,
            entries(0).chain(entries(1).map(move |(i, j, v)| (i, j + n, v))),
        );
        self.m = Rows::new(
            rows,
            mass.iter().zip(mass_values).map(|(&(i, j), &v)| (i, j, v)),
        );
    }

    /// r = f(t).
    #[inline]
    pub(crate) fn forcing(&mut self, t: f64, r: &mut [f64]) {
        match &mut self.last {
            Some((at, f)) if *at == t.to_bits() && r.len() == f.len() => {
                for (r, f) in r.iter_mut().zip(f.iter()) {
                    *r = *f;
                }
            }
            Some((at, f)) => {
                self.forcing.eval_varying(&[t], &mut self.ws, r);
                if f.len() == r.len() {
                    for (f, r) in f.iter_mut().zip(r.iter()) {
                        *f = *r;
                    }
                    *at = t.to_bits();
                }
            }
            None => self.forcing.eval_varying(&[t], &mut self.ws, r),
        }
    }

    /// r = f(t) + K q + C v (+ M a when given).
    pub(crate) fn residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
        r: &mut [f64],
    ) {
        self.forcing(t, r);
        // Row by row, in the order of the column-by-column sums r_i += K_ij q_j, then C, then
        // M: the same additions in the same order, accumulated in a register.
        for ((ri, k), (c, m)) in r
            .iter_mut()
            .zip(self.k.rows())
            .zip(self.c.rows().zip(self.m.rows()))
        {
            let mut acc = row_dot(c, v, row_dot(k, q, *ri));
            if let Some(a) = a {
                acc = row_dot(m, a, acc);
            }
            *ri = acc;
        }
    }

    /// r = f(t) + K q + C q' for y = [q, q'] (as [`Affine::residual`] without M, in one pass).
    #[inline]
    pub(crate) fn residual_y(&mut self, t: f64, y: &[f64], r: &mut [f64]) {
        self.forcing(t, r);
        self.kc.add_product(y, r);
    }
}

#[cfg(test)]
mod tests {
    use crate::mechanical::Mechanical;
    use crate::system::{SecondOrder, System};

    fn compiled(yaml_or_path: &str, overrides: &[(&str, &str)]) -> Mechanical {
        let overrides: Vec<(String, String)> = overrides
            .iter()
            .map(|&(k, v)| (k.to_string(), v.to_string()))
            .collect();
        let model = if yaml_or_path.ends_with(".yaml") {
            let file = format!("{}/../../models/{yaml_or_path}", env!("CARGO_MANIFEST_DIR"));
            sulky_model::load_file(std::path::Path::new(&file), &overrides)
        } else {
            sulky_model::load_str(yaml_or_path, "test.yaml", &overrides)
        }
        .unwrap_or_else(|e| panic!("{yaml_or_path}: {e:?}"));
        let mut eqs = sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{e:?}"));
        Mechanical::new(&mut eqs).unwrap_or_else(|e| panic!("{e}"))
    }

    /// xorshift in [−1, 1).
    fn random(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn close(a: &[f64], b: &[f64], what: &str) {
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                (x - y).abs() <= 1e-13 * scale,
                "{what}[{i}]: affine {x} against tape {y}"
            );
        }
    }

    #[test]
    fn affine_form_gives_the_residual_tapes_values() {
        for (model, overrides) in [
            ("examples/sdof.yaml", &[][..]),
            ("examples/quarter-car.yaml", &[]),
            ("examples/tuned-mass-damper.yaml", &[]),
            ("examples/chain-10000.yaml", &[("N", "30")]),
            ("thesis/disk-newton.yaml", &[]),
            ("thesis/eight-dof.yaml", &[]),
        ] {
            let mut fast = compiled(model, overrides);
            assert!(fast.has_affine_form(), "{model}");
            let mut tape = compiled(model, overrides).without_affine_form();
            let (d, n) = (fast.dim(), fast.coordinates().len());
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
            let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
            for _ in 0..10 {
                let t = 5.0 * (random(&mut seed) + 1.0);
                let y: Vec<f64> = (0..d).map(|_| 2.0 * random(&mut seed)).collect();
                fast.rhs(t, &y, &mut a).unwrap();
                tape.rhs(t, &y, &mut b).unwrap();
                close(&a, &b, &format!("{model}: rhs"));
                let qva: Vec<f64> = (0..3 * n).map(|_| 2.0 * random(&mut seed)).collect();
                let (q, va) = qva.split_at(n);
                let (v, acc) = va.split_at(n);
                fast.residual(t, q, v, acc, &mut ra).unwrap();
                tape.residual(t, q, v, acc, &mut rb).unwrap();
                close(&ra, &rb, &format!("{model}: residual"));
                fast.forcing(t, &mut ra).unwrap();
                tape.forcing(t, &mut rb).unwrap();
                close(&ra, &rb, &format!("{model}: forcing"));
            }
        }
    }

    #[test]
    fn a_parameter_change_reaches_the_affine_form() {
        // The forcing's parameters are the tape's fixed inputs and K, C, M numbers: both must
        // follow set_parameters (checked against the model loaded with the new value).
        for (model, name, value) in [
            ("thesis/disk-newton.yaml", "X", "0.3"),
            ("thesis/disk-newton.yaml", "k", "80"),
            ("thesis/eight-dof.yaml", "Aleft", "100"),
            ("thesis/eight-dof.yaml", "c1", "900"),
        ] {
            let mut fast = compiled(model, &[]);
            let mut seed = 0x2545_f491_4f6c_dd1du64;
            let d = fast.dim();
            let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
            // Evaluate once before the change, so that nothing stale can hide.
            fast.rhs(1.0, &vec![0.1; d], &mut a).unwrap();
            fast.set_parameter(name, value.parse().unwrap()).unwrap();
            let mut reference = compiled(model, &[(name, value)]).without_affine_form();
            for _ in 0..10 {
                let t = 5.0 * (random(&mut seed) + 1.0);
                let y: Vec<f64> = (0..d).map(|_| 2.0 * random(&mut seed)).collect();
                fast.rhs(t, &y, &mut a).unwrap();
                reference.rhs(t, &y, &mut b).unwrap();
                close(&a, &b, &format!("{model} with {name} = {value}"));
            }
        }
    }

    #[test]
    fn no_affine_form_when_a_coefficient_varies() {
        // Nonlinear, and linear with a stiffness that varies in time.
        assert!(!compiled("examples/pendulum.yaml", &[]).has_affine_form());
        let varying = "sulky: 1\nname: varying\nunits: none\nparameters:\n  k: 4\n\
            coordinates:\n  x: {initial: 1, rate: 0}\n\
            equations:\n  x: x'' = -k*(1 + sin(t)/2)*x\n";
        let mech = compiled(varying, &[]);
        // Linear in x but not time-invariant: neither constant matrices nor an affine form.
        assert!(!mech.is_linear());
        assert!(!mech.has_affine_form());
    }
}
