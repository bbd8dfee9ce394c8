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
//! A forcing that is a sum of sinusoids (the usual excitation) is not interpreted at all: it is
//! split symbolically into a constant, a ramp and terms s·sin(a·t) + k·cos(a·t)
//! ([`sulky_expr::Pool::split_sinusoidal`]), whose coefficients and rates a small tape computes
//! once per parameter set, and a call costs one `sin_cos` per rate and a multiply-add per term.
//!
//! K, C and M are kept by rows ([`Rows`]), whose products give the same bits as the
//! entry-by-entry updates `r_i += K_ij q_j` (then C, then M).

use sulky_expr::hash::FastMap;
use sulky_expr::{Expr, Leaf, Pool, Sinusoidal, Tape, TapeWorkspace};

use crate::linalg::copy;
use crate::linear_rhs::Wave;
use crate::rows::Rows;

/// f(t) compiled, and the entries of K, C and M row by row.
#[derive(Clone, Debug)]
pub(crate) struct Affine {
    /// f over t and the parameters, the parameters fixed.
    forcing: Tape,
    /// f as a constant, a ramp and sinusoids, when it splits so (evaluated without the tape).
    sinusoidal: Option<Sinusoids>,
    /// f's values kept between calls.
    kept: Kept,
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

/// What [`Affine`] keeps of f between calls.
#[derive(Clone, Debug)]
enum Kept {
    /// f does not depend on t (no forcing, or a constant one): its values.
    Constant(Vec<f64>),
    /// f at the time with these bits, the last it was evaluated at (Dormand–Prince's last two
    /// stages share their time).
    At(u64, Vec<f64>),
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
        let mut map: FastMap<Expr, Expr> = leaves[..3 * n]
            .iter()
            .map(|&l| (pool.leaf(l), zero))
            .collect();
        for (&l, &definition) in leaves[3 * n..].iter().zip(inputs) {
            map.insert(pool.leaf(l), definition);
        }
        // The terms of a residual with q, q' or q'' as a factor vanish without being rebuilt.
        let forcing: Vec<Expr> = residuals
            .iter()
            .map(|&r| pool.substitute_in_terms(r, &map))
            .collect();
        let sinusoidal = Sinusoids::compile(pool, &forcing, &leaves[t_slot..]);
        // Only t and the parameters are left (the tape does not copy the other slots in), and
        // only t varies between calls.
        let forcing = Tape::compile_split(pool, &forcing, &leaves[t_slot..], 1).ok()?;
        Some(Affine {
            kept: Kept::Constant(Vec::new()),
            sinusoidal,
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
        if let Some(s) = &mut self.sinusoidal {
            s.set_parameters(&slots[self.t_slot + 1..]);
        }
        let mut f = vec![0.0; self.n];
        self.kept = if self.forcing.varying_len() == 0 {
            self.forcing.eval_varying(&[0.0], &mut self.ws, &mut f);
            Kept::Constant(f)
        } else {
            // Held at no time yet: the bits of NaN, which no time has.
            Kept::At(f64::NAN.to_bits(), f)
        };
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

    /// Whether f is evaluated as sinusoids (see [`Sinusoids`]).
    #[cfg(test)]
    pub(crate) fn is_sinusoidal(&self) -> bool {
        self.sinusoidal.is_some()
    }

    /// r = f(t).
    #[inline(always)]
    pub(crate) fn forcing(&mut self, t: f64, r: &mut [f64]) {
        match &mut self.kept {
            Kept::Constant(f) => copy(r, f),
            Kept::At(at, f) if *at == t.to_bits() => copy(r, f),
            Kept::At(at, f) => {
                match &self.sinusoidal {
                    Some(s) => s.eval(t, r),
                    None => self.forcing.eval_varying(&[t], &mut self.ws, r),
                }
                copy(f, r);
                *at = t.to_bits();
            }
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
        // Each row's sum in the order of the entry-by-entry updates r_i += K_ij q_j, then C,
        // then M.
        self.k.add_product(q, r);
        self.c.add_product(v, r);
        if let Some(a) = a {
            self.m.add_product(a, r);
        }
    }

    /// f's coefficients for the current parameters, row by row: (c, d, the sinusoids) of
    /// f(t) = c + d·t + Σ_r (s_r·sin(ω_r·t) + k_r·cos(ω_r·t)); None when f is evaluated by its
    /// tape (it does not split so).
    pub(crate) fn forcing_split(&self) -> Option<(Vec<f64>, Vec<f64>, Vec<Wave>)> {
        let n = self.n;
        match (&self.kept, &self.sinusoidal) {
            (Kept::Constant(f), _) => Some((f.clone(), vec![0.0; n], Vec::new())),
            (Kept::At(..), Some(s)) => {
                let mut waves: Vec<Wave> = s
                    .rates
                    .iter()
                    .map(|&rate| Wave {
                        rate,
                        on_sin: vec![0.0; n],
                        on_cos: vec![0.0; n],
                    })
                    .collect();
                for &(i, j, on_sin, on_cos) in &s.terms {
                    waves[j].on_sin[i] += on_sin;
                    waves[j].on_cos[i] += on_cos;
                }
                let slope = if s.ramp {
                    s.slope.clone()
                } else {
                    vec![0.0; n]
                };
                Some((s.constant.clone(), slope, waves))
            }
            (Kept::At(..), None) => None,
        }
    }

    /// r = f(t) + K q + C q' for y = [q, q'] (as [`Affine::residual`] without M, in one pass).
    #[inline]
    pub(crate) fn residual_y(&mut self, t: f64, y: &[f64], r: &mut [f64]) {
        self.forcing(t, r);
        self.kc.add_product(y, r);
    }
}

/// f(t) = c + d·t + Σ_j (s_j·sin(a_j·t) + k_j·cos(a_j·t)) row by row, its coefficients and
/// rates computed from the parameters once per parameter set by a tape of their own
/// ([`Pool::split_sinusoidal`] finds the form). A call then costs one `sin_cos` per rate and a
/// multiply-add per nonzero coefficient, where the forcing's tape would interpret every
/// instruction that depends on t.
#[derive(Clone, Debug)]
struct Sinusoids {
    /// Outputs: c (n), d (n), the rates, then (s, k) per entry of `terms`.
    coefficients: Tape,
    ws: TapeWorkspace,
    values: Vec<f64>,
    n: usize,
    /// Whether some row has a ramp.
    ramp: bool,
    /// The current parameters' c, d and rates.
    constant: Vec<f64>,
    slope: Vec<f64>,
    rates: Vec<f64>,
    /// (row, rate index, s, k) of each sinusoid, grouped by rate.
    terms: Vec<(usize, usize, f64, f64)>,
}

impl Sinusoids {
    /// The split of `forcing` (one expression per row, over `leaves` = [t, parameters...]),
    /// None when some row does not split or nothing depends on t.
    fn compile(pool: &mut Pool, forcing: &[Expr], leaves: &[Leaf]) -> Option<Sinusoids> {
        if !forcing.iter().any(|&f| pool.depends_on(f, Leaf::Time)) {
            return None;
        }
        let split: Vec<Sinusoidal> = forcing
            .iter()
            .map(|&f| pool.split_sinusoidal(f))
            .collect::<Option<_>>()?;
        let n = forcing.len();
        let mut rates: Vec<Expr> = Vec::new();
        let mut entries = Vec::new();
        let mut on = Vec::new();
        for (i, row) in split.iter().enumerate() {
            for term in &row.terms {
                let j = match rates.iter().position(|&r| r == term.rate) {
                    Some(j) => j,
                    None => {
                        rates.push(term.rate);
                        rates.len() - 1
                    }
                };
                entries.push((i, j, term.on_sin, term.on_cos));
            }
        }
        entries.sort_by_key(|e| e.1);
        let mut outputs: Vec<Expr> = split.iter().map(|r| r.constant).collect();
        outputs.extend(split.iter().map(|r| r.ramp));
        outputs.extend(rates.iter().copied());
        for &(_, _, s, k) in &entries {
            on.push(s);
            on.push(k);
        }
        outputs.extend(on);
        let ramp = split.iter().any(|r| !pool.is_num(r.ramp, 0.0));
        let coefficients = Tape::compile_split(pool, &outputs, leaves, 1).ok()?;
        Some(Sinusoids {
            ws: coefficients.workspace(),
            values: vec![0.0; outputs.len()],
            coefficients,
            n,
            ramp,
            constant: vec![0.0; n],
            slope: vec![0.0; n],
            rates: vec![0.0; rates.len()],
            terms: entries
                .iter()
                .map(|&(i, j, _, _)| (i, j, 0.0, 0.0))
                .collect(),
        })
    }

    /// Computes the coefficients and rates for `parameters`.
    fn set_parameters(&mut self, parameters: &[f64]) {
        self.coefficients.set_fixed(parameters, &mut self.ws);
        self.coefficients
            .eval_varying(&[0.0], &mut self.ws, &mut self.values);
        let n = self.n;
        let (constant, rest) = self.values.split_at(n);
        let (slope, rest) = rest.split_at(n);
        let (rates, on) = rest.split_at(self.rates.len());
        self.constant.copy_from_slice(constant);
        self.slope.copy_from_slice(slope);
        self.rates.copy_from_slice(rates);
        for (term, sk) in self.terms.iter_mut().zip(on.chunks_exact(2)) {
            (term.2, term.3) = (sk[0], sk[1]);
        }
    }

    /// r = f(t).
    #[inline]
    fn eval(&self, t: f64, r: &mut [f64]) {
        copy(r, &self.constant);
        if self.ramp {
            for (r, d) in r.iter_mut().zip(&self.slope) {
                *r += d * t;
            }
        }
        let mut current = usize::MAX;
        let (mut sin, mut cos) = (0.0, 0.0);
        for &(i, j, s, k) in &self.terms {
            if j != current {
                (sin, cos) = (self.rates[j] * t).sin_cos();
                current = j;
            }
            r[i] += s * sin + k * cos;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::CompileError;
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
        close_at(a, b, 0.0, what);
    }

    /// As `close`, allowing also for the rounding of a sinusoid's argument, which the affine
    /// form and the tape compute in different orders ((2πv/L)·t against 2π·v·t/L): about
    /// ε·|ω·t| times the forcing's amplitude `size` (ω up to 100 rad/s in these models).
    fn close_at(a: &[f64], b: &[f64], size: f64, what: &str) {
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                (x - y).abs() <= 1e-13 * scale + size,
                "{what}[{i}]: affine {x} against tape {y}"
            );
        }
    }

    /// The largest forcing component over t in [0, 10], from the tape.
    fn amplitude(m: &mut Mechanical) -> f64 {
        let mut f = vec![0.0; m.coordinates().len()];
        (0..200)
            .map(|k| {
                m.forcing(0.05 * k as f64, &mut f).unwrap();
                f.iter().fold(0.0f64, |a, v| a.max(v.abs()))
            })
            .fold(0.0, f64::max)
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
            // Every forcing here is a sum of sinusoids but the chain's, which has none.
            assert_eq!(
                fast.has_sinusoidal_forcing(),
                !model.contains("chain"),
                "{model}"
            );
            let mut tape = compiled(model, overrides).without_affine_form();
            let size = amplitude(&mut tape);
            let (d, n) = (fast.dim(), fast.coordinates().len());
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
            let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
            for _ in 0..10 {
                let t = 5.0 * (random(&mut seed) + 1.0);
                let y: Vec<f64> = (0..d).map(|_| 2.0 * random(&mut seed)).collect();
                // The argument's rounding, scaled for the right-hand side by 1/m (m ≥ 1e-2).
                let argument = f64::EPSILON * (1.0 + 100.0 * t) * size;
                fast.rhs(t, &y, &mut a).unwrap();
                tape.rhs(t, &y, &mut b).unwrap();
                close_at(&a, &b, 100.0 * argument, &format!("{model}: rhs"));
                let qva: Vec<f64> = (0..3 * n).map(|_| 2.0 * random(&mut seed)).collect();
                let (q, va) = qva.split_at(n);
                let (v, acc) = va.split_at(n);
                fast.residual(t, q, v, acc, &mut ra).unwrap();
                tape.residual(t, q, v, acc, &mut rb).unwrap();
                close_at(&ra, &rb, argument, &format!("{model}: residual"));
                fast.forcing(t, &mut ra).unwrap();
                tape.forcing(t, &mut rb).unwrap();
                close_at(&ra, &rb, argument, &format!("{model}: forcing"));
            }
        }
    }

    #[test]
    fn expanding_from_the_split_forcing_gives_the_tapes_values() {
        // Massless coordinates' values from P·F(t) in closed form, against the forcing's tape
        // (whose rates of a condensed coordinate are central differences, good to about 1e-8).
        let condensed = "sulky: 1\nunits: none\nparameters: {m: 2, k1: 300, k2: 600, X: 0.01, w: 7}\n\
            coordinates:\n  x: {initial: 0.02, rate: 0}\n  p: {initial: 0, rate: 0}\n\
            inputs:\n  y: X*sin(w*t)\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n\
            \x20 - {type: spring, between: [x, p], stiffness: k1}\n\
            \x20 - {type: spring, between: [p, y], stiffness: k2}\n";
        for (model, rate_tolerance) in [("thesis/eight-dof.yaml", 0.0), (condensed, 1e-8)] {
            let mut fast = compiled(model, &[]);
            let mut tape = compiled(model, &[]).without_affine_form();
            assert!(fast.expands_from_the_split() && !tape.expands_from_the_split());
            let (d, n) = (fast.dim(), fast.coordinates().len());
            let size = amplitude(&mut tape);
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
            for _ in 0..10 {
                let t = 5.0 * (random(&mut seed) + 1.0);
                let x: Vec<f64> = (0..d).map(|_| 2.0 * random(&mut seed)).collect();
                fast.expand(t, &x, &mut a).unwrap();
                tape.expand(t, &x, &mut b).unwrap();
                let argument = f64::EPSILON * (1.0 + 100.0 * t) * size;
                close_at(&a[..n], &b[..n], argument, "positions");
                let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                close_at(
                    &a[n..],
                    &b[n..],
                    100.0 * argument + rate_tolerance * scale,
                    "rates",
                );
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
    fn setting_a_parameter_recomputes_those_defined_from_it() {
        // c = 2·ζ·√(k·m): setting ζ must move c as loading the model with that ζ does, and a
        // parameter set by name keeps its value when what it was defined from changes.
        let model = "sulky: 1\nunits: none\nparameters: {m: 2, k: 8, zeta: 0.05, c: 2*zeta*sqrt(k*m)}\n\
            coordinates: {x: {initial: 1}}\n\
            lagrangian: {kinetic: 1/2*m*x'^2, potential: 1/2*k*x^2, dissipation: 1/2*c*x'^2}\n";
        let mut fast = compiled(model, &[]);
        fast.set_parameter("zeta", 0.5).unwrap();
        let (_, c, _) = fast.matrices().unwrap();
        let (_, reference, _) = compiled(model, &[("zeta", "0.5")]).matrices().unwrap();
        assert_eq!(c[(0, 0)].to_bits(), reference[(0, 0)].to_bits());
        assert_eq!(c[(0, 0)].to_bits(), 4f64.to_bits(), "2·0.5·√(8·2)");
        fast.set_parameter("c", 1.5).unwrap();
        fast.set_parameter("zeta", 0.25).unwrap();
        assert_eq!(
            fast.matrices().unwrap().1[(0, 0)].to_bits(),
            1.5f64.to_bits()
        );
        // A derived value that cannot be computed changes nothing.
        let mut fast = compiled(model, &[]);
        let err = fast.set_parameter("k", -8.0).unwrap_err();
        assert!(matches!(err, CompileError::Parameter(_)), "{err:?}");
        let err = err.to_string();
        assert!(err.contains("`c`") && err.contains("k = -8"), "{err}");
        assert_eq!(fast.parameters()[1].1.to_bits(), 8f64.to_bits());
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
