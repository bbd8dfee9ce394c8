//! A linear time-invariant model as a function of the parameters a sweep varies.
//!
//! M, C and K of a linear model depend on the parameters alone, and its forcing F(t) on the
//! parameters and t. Substituting every parameter the sweep leaves alone as a number lets the
//! expression pool fold everything that does not vary from case to case. The forcing is then
//! split exactly into a constant, a ramp and sinusoids: each term of F is a factor free of t
//! times one of 1, t, sin(a·t + b), cos(a·t + b), and sin(a·t + b) = cos b·sin(a·t) +
//! sin b·cos(a·t). What is left compiles into one small tape from the varying parameters to the
//! entries of M, C, K and the forcing's coefficients, and, for one or two coordinates, to the
//! amplitudes themselves (Cramer's rule); the tape is evaluated for a batch of cases at once
//! ([`sulky_expr::Tape::eval_batch`]), so a case costs a few arithmetic operations per
//! varying quantity. A forcing that does not split this way (a product of sinusoids, a power of
//! t) has no family: the sweep then fits the forcing case by case.

use std::cmp::Ordering;
use std::collections::HashMap;

use sulky_expr::{BatchWorkspace, Expr, Leaf, Pool, Tape};
use sulky_mech::Equations;
use sulky_modal::c64;

use crate::CaseError;
use sulky_system::linalg::complex::ComplexLu;

/// Cases evaluated together by one batched tape evaluation.
pub(crate) const LANES: usize = 64;

/// The most coordinates for which the amplitudes are written in closed form (Cramer's rule),
/// so that the batched tape computes them too. Cramer's rule is forward stable for 2×2
/// systems (Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., §1.10.1) but not
/// beyond; larger models solve K − ω²M + iωC with partial pivoting case by case
/// ([`ComplexLu`]).
const CLOSED_FORM_LIMIT: usize = 2;

/// The golden-ratio sample times (fractions of the window) the forcing is read at, and the
/// check time: spread over the window, never two alike, none a simple fraction of a period.
pub(crate) fn sample_times(count: usize, t_end: f64) -> (Vec<f64>, f64) {
    let golden = 0.618_033_988_749_894_9;
    let times = (0..count)
        .map(|k| t_end * ((k as f64 + 0.37) * golden).fract())
        .collect();
    (times, t_end * 0.713_2)
}

/// Why the forcing is not a sum of sinusoids and constants.
pub(crate) const NOT_HARMONIC: CaseError = CaseError::NotHarmonic;

/// See the module documentation.
#[derive(Clone, Debug)]
pub(crate) struct Family {
    n: usize,
    /// Indices (into the equations' parameters) of the tape's inputs, in order.
    pub(crate) varying: Vec<usize>,
    tape: Tape,
    ws: BatchWorkspace,
    /// Tape inputs and outputs, lane-major per register. The outputs are, in general, the
    /// entries of M, C and K, then per coordinate the forcing's constant, ramp and (sin, cos)
    /// coefficients per frequency; in closed form only the ramp coefficients (when the
    /// forcing may have one), a nonsingularity margin per frequency and the amplitudes.
    inputs: Vec<f64>,
    out: Vec<f64>,
    /// (row, column) of the M, C and K entries, in this order.
    m_entries: Vec<(usize, usize)>,
    c_entries: Vec<(usize, usize)>,
    k_entries: Vec<(usize, usize)>,
    frequencies: Vec<f64>,
    /// The coordinates whose amplitudes are wanted.
    needed: Vec<usize>,
    /// Whether the forcing may have a ramp (its coefficient is not identically zero).
    ramp: bool,
    /// Whether the amplitudes come from the tape in closed form (Cramer's rule, n ≤ 2) rather
    /// than from a complex solve per case.
    closed: bool,
    /// Per-case scratch: the complex matrix (column-major) and right-hand side, the solver's
    /// workspace, and the entries' sizes before cancellation.
    a: Vec<c64>,
    b: Vec<c64>,
    lu: ComplexLu,
    size: Vec<f64>,
}

impl Family {
    /// Specialises the linear model `eqs` to the parameters `varying` (indices into
    /// `eqs.parameters`, whose other values are substituted as numbers), for the amplitudes of
    /// the coordinates `needed` (none: the matrices and the forcing only). None when the
    /// forcing does not split into a constant, a ramp and sinusoids of fixed frequencies.
    pub(crate) fn new(eqs: &mut Equations, varying: &[usize], needed: &[usize]) -> Option<Family> {
        let n = eqs.coordinates.len();
        let pool = &mut eqs.pool;
        let mut coordinate_leaves = Vec::new();
        for order in 0..3u8 {
            for c in &eqs.coordinates {
                coordinate_leaves.push(pool.sym_leaf(c, order));
            }
        }
        // Every parameter that does not vary becomes its number.
        let fixed = fixed_parameters(pool, &eqs.parameters, varying);
        let varying_leaves: Vec<(usize, Leaf)> = varying
            .iter()
            .map(|&k| (k, pool.sym_leaf(&eqs.parameters[k].0, 0)))
            .collect();
        // Tape inputs in the order of `varying`.
        let inputs: Vec<Leaf> = varying
            .iter()
            .filter_map(|k| varying_leaves.iter().find(|(j, _)| j == k).map(|&(_, l)| l))
            .collect();

        // M, C, K: the gradients of the residuals by q'', q' and q.
        let (mut m_entries, mut c_entries, mut k_entries) = (Vec::new(), Vec::new(), Vec::new());
        let (mut m_exprs, mut c_exprs, mut k_exprs) = (Vec::new(), Vec::new(), Vec::new());
        for (i, &r) in eqs.residuals.iter().enumerate() {
            let grads = pool.gradient(r, &coordinate_leaves);
            for (slot, d) in grads.into_iter().enumerate() {
                if pool.is_num(d, 0.0) {
                    continue;
                }
                let d = pool.substitute(d, &fixed);
                let (order, j) = (slot / n, slot % n);
                match order {
                    0 => {
                        k_entries.push((i, j));
                        k_exprs.push(d);
                    }
                    1 => {
                        c_entries.push((i, j));
                        c_exprs.push(d);
                    }
                    _ => {
                        m_entries.push((i, j));
                        m_exprs.push(d);
                    }
                }
            }
        }

        // F(t) = −r at rest, with the inputs replaced by their definitions.
        let mut at_rest = fixed.clone();
        let zero = pool.num(0.0);
        for &l in &coordinate_leaves {
            let e = pool.leaf(l);
            at_rest.insert(e, zero);
        }
        for (u, &def) in eqs.inputs.iter().zip(&eqs.input_definitions) {
            let mut d = def;
            for order in 0..3u8 {
                let leaf = pool.sym_leaf(u, order);
                let e = pool.leaf(leaf);
                let value = pool.substitute(d, &fixed);
                at_rest.insert(e, value);
                d = pool.dt(d, &|_| false);
            }
        }
        let mut split = Harmonics::default();
        for (i, &r) in eqs.residuals.iter().enumerate() {
            let e = pool.substitute(r, &at_rest);
            let f = pool.neg(e);
            split.add(pool, i, f)?;
        }
        let frequencies: Vec<f64> = split.sinusoids.iter().map(|s| s.0).collect();
        let coefficient = |pool: &mut Pool, terms: &[(usize, Expr)], i: usize| {
            let mine: Vec<Expr> = terms.iter().filter(|t| t.0 == i).map(|t| t.1).collect();
            pool.add(mine)
        };
        // Per coordinate: the constant, the ramp, then (sin, cos) coefficients per frequency.
        let mut coefficients = vec![Vec::new(); n];
        for (i, c) in coefficients.iter_mut().enumerate() {
            c.push(coefficient(pool, &split.constant, i));
            c.push(coefficient(pool, &split.ramp, i));
            for (_, sin, cos) in &split.sinusoids {
                c.push(coefficient(pool, sin, i));
                c.push(coefficient(pool, cos, i));
            }
        }
        let ramp = coefficients.iter().any(|c| !pool.is_num(c[1], 0.0));
        let closed = n <= CLOSED_FORM_LIMIT && !needed.is_empty();
        // The outputs (see `Layout`): in closed form only what the amplitudes need, so that
        // the tape computes nothing else.
        let mut outputs: Vec<Expr> = Vec::new();
        if closed {
            if ramp {
                outputs.extend(coefficients.iter().map(|c| c[1]));
            }
            let entries = Entries {
                m: (&m_entries, &m_exprs),
                c: (&c_entries, &c_exprs),
                k: (&k_entries, &k_exprs),
            };
            outputs.extend(closed_form(
                pool,
                &frequencies,
                &entries,
                &coefficients,
                needed,
            ));
        } else {
            outputs.extend(m_exprs.iter().copied());
            outputs.extend(c_exprs.iter().copied());
            outputs.extend(k_exprs.iter().copied());
            outputs.extend(coefficients.iter().flatten().copied());
        }
        let tape = Tape::compile(pool, &outputs, &inputs).ok()?;

        Some(Family {
            n,
            varying: varying.to_vec(),
            ws: tape.batch_workspace(LANES),
            inputs: vec![0.0; inputs.len() * LANES],
            out: vec![0.0; tape.outputs() * LANES],
            tape,
            m_entries,
            c_entries,
            k_entries,
            frequencies,
            needed: needed.to_vec(),
            ramp,
            closed,
            a: vec![c64::new(0.0, 0.0); n * n],
            b: vec![c64::new(0.0, 0.0); n],
            lu: ComplexLu::new(n),
            size: vec![0.0; n * n],
        })
    }

    /// The lanes of varying parameter `i` (in the order of `varying`).
    pub(crate) fn input_lanes(&mut self, i: usize) -> &mut [f64] {
        &mut self.inputs[i * LANES..(i + 1) * LANES]
    }

    /// Evaluates the tape for every lane (call after setting the lanes' parameters).
    pub(crate) fn evaluate(&mut self) {
        self.tape
            .eval_batch(&self.inputs, &mut self.ws, &mut self.out);
    }

    /// Coefficients per coordinate: constant, ramp, then (sin, cos) per frequency.
    fn per(&self) -> usize {
        2 + 2 * self.frequencies.len()
    }

    /// The forcing's angular frequencies.
    pub(crate) fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// Whether the tape gives the amplitudes in closed form (see [`Family::closed_rows`]).
    pub(crate) fn closed(&self) -> bool {
        self.closed
    }

    /// Whether the forcing may have a ramp (its coefficient is not identically zero).
    pub(crate) fn may_ramp(&self) -> bool {
        self.ramp
    }

    /// M, C and K of lane `lane` into dense row-major n×n slices (not in closed form).
    pub(crate) fn matrices(&self, lane: usize, m: &mut [f64], c: &mut [f64], k: &mut [f64]) {
        debug_assert!(!self.closed, "a closed-form family has no matrices");
        let n = self.n;
        let mut at = 0;
        for (entries, dst) in [
            (&self.m_entries, &mut *m),
            (&self.c_entries, &mut *c),
            (&self.k_entries, &mut *k),
        ] {
            dst.fill(0.0);
            for &(r, s) in entries {
                dst[r * n + s] = self.out[at * LANES + lane];
                at += 1;
            }
        }
    }

    /// Forcing coefficient `b` (0 constant, 1 ramp, 2 + 2j sin ω_j t, 3 + 2j cos ω_j t) of
    /// coordinate `i` in lane `lane` (not in closed form).
    pub(crate) fn coefficient(&self, lane: usize, i: usize, b: usize) -> f64 {
        debug_assert!(!self.closed, "a closed-form family has no coefficients");
        let entries = self.m_entries.len() + self.c_entries.len() + self.k_entries.len();
        self.out[(entries + i * self.per() + b) * LANES + lane]
    }

    /// The largest |K_rs| + ω²|M_rs| + ω|C_rs| of lane `lane`: the size of the dynamic
    /// stiffness before its parts cancel, with the entries' sizes summed in `size` (n²,
    /// overwritten).
    pub(crate) fn scale_in(&self, lane: usize, w: f64, size: &mut [f64]) -> f64 {
        size.fill(0.0);
        let mut k = 0;
        for (entries, factor) in [
            (&self.m_entries, w * w),
            (&self.c_entries, w),
            (&self.k_entries, 1.0),
        ] {
            for &(r, s) in entries {
                size[r * self.n + s] += factor * self.out[k * LANES + lane].abs();
                k += 1;
            }
        }
        size.iter().copied().fold(0.0, f64::max)
    }

    /// Why lane `lane` has no steady state in closed form, if it has none: a ramp in the
    /// forcing, or a dynamic stiffness too close to singular (a NaN margin fails too).
    fn closed_failure(&self, lane: usize) -> Option<CaseError> {
        let n = self.n;
        let output = |k: usize| self.out[k * LANES + lane];
        let ramps = if self.ramp { n } else { 0 };
        if (0..ramps).any(|i| output(i) != 0.0) {
            return Some(RAMP);
        }
        self.frequencies
            .iter()
            .enumerate()
            .find(|&(j, _)| output(ramps + j).partial_cmp(&0.0) != Some(Ordering::Greater))
            .map(|(_, &w)| singular(w))
    }

    /// In closed form, for lanes `..count` of the last evaluation: amplitude `columns[j]`
    /// (an index into the needed coordinates) of lane `l` into `rows[l * columns.len() + j]`.
    /// False when some lane has no steady state ([`Family::amplitudes`] then says which and
    /// why); its row holds whatever the tape gave.
    pub(crate) fn closed_rows(&self, count: usize, columns: &[usize], rows: &mut [f64]) -> bool {
        debug_assert!(self.closed);
        let ramps = if self.ramp { self.n } else { 0 };
        let register = |k: usize| &self.out[k * LANES..k * LANES + count];
        let at = ramps + self.frequencies.len();
        let width = columns.len();
        for (j, &k) in columns.iter().enumerate() {
            for (row, &v) in rows.chunks_exact_mut(width).zip(register(at + k)) {
                row[j] = v;
            }
        }
        let ramp_free = (0..ramps).all(|i| register(i).iter().all(|&v| v == 0.0));
        let margins =
            (0..self.frequencies.len()).all(|j| register(ramps + j).iter().all(|&v| v > 0.0));
        ramp_free && margins
    }

    /// Σ_ω |X(ω)| for each needed coordinate of lane `lane` (in the order given to
    /// [`Family::new`]), X = (K − ω²M + iωC)⁻¹ F̂, into `amplitudes`.
    pub(crate) fn amplitudes(
        &mut self,
        lane: usize,
        amplitudes: &mut [f64],
    ) -> Result<(), CaseError> {
        if self.closed {
            if let Some(e) = self.closed_failure(lane) {
                return Err(e);
            }
            let ramps = if self.ramp { self.n } else { 0 };
            let at = ramps + self.frequencies.len();
            for (k, a) in amplitudes.iter_mut().enumerate() {
                *a = self.out[(at + k) * LANES + lane];
            }
            return Ok(());
        }
        let n = self.n;
        let per = self.per();
        let output = |k: usize| self.out[k * LANES + lane];
        let entries = self.m_entries.len() + self.c_entries.len() + self.k_entries.len();
        // After the matrices: per coordinate the constant, the ramp and the (sin, cos)
        // coefficients.
        let coefficient = |i: usize, b: usize| output(entries + i * per + b);
        if self.ramp && (0..n).any(|i| coefficient(i, 1) != 0.0) {
            return Err(RAMP);
        }
        amplitudes.fill(0.0);
        for (j, &w) in self.frequencies.iter().enumerate() {
            // K − ω²M + iωC, column-major.
            self.a.fill(c64::new(0.0, 0.0));
            let mut k = 0;
            for &(r, s) in &self.m_entries {
                self.a[r + s * n].re -= w * w * output(k);
                k += 1;
            }
            for &(r, s) in &self.c_entries {
                self.a[r + s * n].im += w * output(k);
                k += 1;
            }
            for &(r, s) in &self.k_entries {
                self.a[r + s * n].re += output(k);
                k += 1;
            }
            for r in 0..n {
                // a sin ωt + b cos ωt = Re[(b − i a) e^{iωt}].
                let (sa, cb) = (coefficient(r, 2 + 2 * j), coefficient(r, 3 + 2 * j));
                self.b[r] = c64::new(cb, -sa);
            }
            let mut size = std::mem::take(&mut self.size);
            let scale = self.scale_in(lane, w, &mut size);
            self.size = size;
            if self
                .lu
                .factor_solve(&mut self.a, &mut self.b, scale)
                .is_err()
            {
                return Err(singular(w));
            }
            for (a, &i) in amplitudes.iter_mut().zip(&self.needed) {
                *a += magnitude(self.b[i]);
            }
        }
        Ok(())
    }
}

/// |re + i·im|: the square root of the sum of squares, or `hypot` where that would overflow or
/// lose precision to underflow.
pub(crate) fn magnitude(z: c64) -> f64 {
    let s = z.norm_sqr();
    if s.is_finite() && s >= 1e-290 {
        s.sqrt()
    } else {
        z.re.hypot(z.im)
    }
}

/// Every parameter not in `varying` (indices into `parameters`) as a substitution by its
/// number.
pub(crate) fn fixed_parameters(
    pool: &mut Pool,
    parameters: &[(String, f64)],
    varying: &[usize],
) -> HashMap<Expr, Expr> {
    let mut fixed = HashMap::new();
    for (k, (name, value)) in parameters.iter().enumerate() {
        if !varying.contains(&k) {
            let leaf = pool.sym_leaf(name, 0);
            let e = pool.leaf(leaf);
            let v = pool.num(*value);
            fixed.insert(e, v);
        }
    }
    fixed
}

/// The error for a forcing with a ramp.
const RAMP: CaseError = CaseError::Ramp;

/// The error for a singular dynamic stiffness.
fn singular(w: f64) -> CaseError {
    CaseError::Singular { omega: w }
}

/// The nonzero entries of M, C and K: positions and expressions.
struct Entries<'a> {
    m: (&'a [(usize, usize)], &'a [Expr]),
    c: (&'a [(usize, usize)], &'a [Expr]),
    k: (&'a [(usize, usize)], &'a [Expr]),
}

/// A complex expression as its real and imaginary parts.
#[derive(Clone, Copy)]
struct Complex {
    re: Expr,
    im: Expr,
}

impl Complex {
    fn mul(pool: &mut Pool, x: Complex, y: Complex) -> Complex {
        let (a, b) = (pool.mul(vec![x.re, y.re]), pool.mul(vec![x.im, y.im]));
        let (c, d) = (pool.mul(vec![x.re, y.im]), pool.mul(vec![x.im, y.re]));
        Complex {
            re: pool.sub(a, b),
            im: pool.add(vec![c, d]),
        }
    }

    fn sub(pool: &mut Pool, x: Complex, y: Complex) -> Complex {
        Complex {
            re: pool.sub(x.re, y.re),
            im: pool.sub(x.im, y.im),
        }
    }

    fn square_magnitude(self, pool: &mut Pool) -> Expr {
        let (a, b) = (pool.powf(self.re, 2.0), pool.powf(self.im, 2.0));
        pool.add(vec![a, b])
    }
}

/// For each frequency ω a nonsingularity margin of A = K − ω²M + iωC (positive when A is
/// safely nonsingular), then for each needed coordinate Σ_ω |X(ω)| with X = A⁻¹ F̂ by
/// Cramer's rule (n ≤ 2).
fn closed_form(
    pool: &mut Pool,
    frequencies: &[f64],
    entries: &Entries,
    coefficients: &[Vec<Expr>],
    needed: &[usize],
) -> Vec<Expr> {
    let n = coefficients.len();
    let mut checks = Vec::new();
    let mut amplitudes: Vec<Vec<Expr>> = vec![Vec::new(); needed.len()];
    for (j, &w) in frequencies.iter().enumerate() {
        let mut re = vec![vec![Vec::new(); n]; n];
        let mut im = vec![vec![Vec::new(); n]; n];
        for (&(r, s), &e) in entries.k.0.iter().zip(entries.k.1) {
            re[r][s].push(e);
        }
        for (&(r, s), &e) in entries.m.0.iter().zip(entries.m.1) {
            let f = pool.num(-w * w);
            re[r][s].push(pool.mul(vec![f, e]));
        }
        for (&(r, s), &e) in entries.c.0.iter().zip(entries.c.1) {
            let f = pool.num(w);
            im[r][s].push(pool.mul(vec![f, e]));
        }
        let a: Vec<Vec<Complex>> = (0..n)
            .map(|r| {
                (0..n)
                    .map(|s| Complex {
                        re: pool.add(re[r][s].clone()),
                        im: pool.add(im[r][s].clone()),
                    })
                    .collect()
            })
            .collect();
        // a sin ωt + b cos ωt = Re[(b − i a) e^{iωt}].
        let b: Vec<Complex> = coefficients
            .iter()
            .map(|c| Complex {
                re: c[3 + 2 * j],
                im: pool.neg(c[2 + 2 * j]),
            })
            .collect();
        let (det, numerators) = if n == 1 {
            (a[0][0], vec![b[0]])
        } else {
            let (p, q) = (
                Complex::mul(pool, a[0][0], a[1][1]),
                Complex::mul(pool, a[0][1], a[1][0]),
            );
            let x0 = {
                let (p, q) = (
                    Complex::mul(pool, b[0], a[1][1]),
                    Complex::mul(pool, a[0][1], b[1]),
                );
                Complex::sub(pool, p, q)
            };
            let x1 = {
                let (p, q) = (
                    Complex::mul(pool, a[0][0], b[1]),
                    Complex::mul(pool, b[0], a[1][0]),
                );
                Complex::sub(pool, p, q)
            };
            (Complex::sub(pool, p, q), vec![x0, x1])
        };
        // Nonsingular when |det A|² > (1e-14·n)²·(‖A‖²)ⁿ: |det A| against ‖A‖ⁿ, the relative
        // size of the smallest singular value.
        let det2 = det.square_magnitude(pool);
        // The size of A before any cancellation between its parts: Σ k² + ω⁴m² + ω²c² over
        // the entries (an undamped resonance cancels K against ω²M exactly or to rounding).
        let sizes: Vec<Expr> = re
            .iter()
            .chain(&im)
            .flatten()
            .flatten()
            .map(|&e| pool.powf(e, 2.0))
            .collect();
        let norm2 = pool.add(sizes);
        let tiny = pool.num((1e-14 * n as f64).powi(2));
        let scale = pool.powf(norm2, n as f64);
        let floor = pool.mul(vec![tiny, scale]);
        checks.push(pool.sub(det2, floor));
        for (k, &i) in needed.iter().enumerate() {
            let x2 = numerators[i].square_magnitude(pool);
            let ratio = pool.div(x2, det2);
            amplitudes[k].push(pool.powf(ratio, 0.5));
        }
    }
    checks.extend(amplitudes.into_iter().map(|a| pool.add(a)));
    checks
}

/// The forcing split into ramps and sinusoids: (coordinate, t-free coefficient) terms.
#[derive(Default)]
struct Harmonics {
    constant: Terms,
    ramp: Terms,
    /// (ω > 0, sin ωt terms, cos ωt terms), in order of first appearance.
    sinusoids: Vec<(f64, Terms, Terms)>,
}

/// (coordinate, t-free coefficient) terms of one basis function.
type Terms = Vec<(usize, Expr)>;

impl Harmonics {
    /// Splits the forcing `f` of coordinate `i` ([`Pool::split_sinusoidal`]); None when it has
    /// no such split or a rate is not a nonzero number.
    fn add(&mut self, pool: &mut Pool, i: usize, f: Expr) -> Option<()> {
        let split = pool.split_sinusoidal(f)?;
        self.constant.push((i, split.constant));
        self.ramp.push((i, split.ramp));
        for term in split.terms {
            let a = pool.as_num(term.rate)?;
            if a == 0.0 || !a.is_finite() {
                return None;
            }
            // sin(a t) changes sign with a, cos(a t) does not.
            let sign = pool.num(a.signum());
            let on_sin = pool.mul(vec![sign, term.on_sin]);
            let w = a.abs();
            let k = match self
                .sinusoids
                .iter()
                .position(|s| (s.0 - w).abs() <= 1e-12 * w)
            {
                Some(k) => k,
                None => {
                    self.sinusoids.push((w, Vec::new(), Vec::new()));
                    self.sinusoids.len() - 1
                }
            };
            self.sinusoids[k].1.push((i, on_sin));
            self.sinusoids[k].2.push((i, term.on_cos));
        }
        Some(())
    }
}
