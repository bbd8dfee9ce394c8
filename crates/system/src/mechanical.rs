//! Derived equations of motion as a problem the solvers integrate.
//!
//! [`Mechanical`] compiles, once, three tapes over one slot vector
//! `[q, q', q'', u, u', u'', t, parameters]`: the residuals r(t, q, q', q''), the structurally
//! nonzero entries of M = ∂r/∂q'', and those of K = ∂r/∂q and C = ∂r/∂q'. A fourth tape gives
//! the inputs and their first two rates from t and the parameters. Each residual is
//! differentiated only by the coordinates it contains, so a chain of N masses costs O(N).
//!
//! The first-order form depends on M:
//!
//! * **M nonsingular** (the usual case): y = [q, q'], y' = [q', a] with M(q)·a = −r(t, q, q', 0),
//!   solved by LU (factorised once when M is constant, a division when it is diagonal). The
//!   Jacobian is symbolic: ∂a/∂q = −M⁻¹·∂r/∂q and ∂a/∂q' = −M⁻¹·∂r/∂q', both at the current a.
//! * **Massless coordinates in a linear model** (zero rows and columns of M, as the thesis's
//!   horse attachment): *static condensation* when they carry only springs
//!   (q_b = K_bb⁻¹(F_b − K_ba q_a), leaving y = [q_a, q_a']), or a *first-order treatment* when
//!   their damping block C_bb is invertible (q_b' = C_bb⁻¹(F_b − C_ba q_a' − K_ba q_a − K_bb q_b),
//!   y = [q_a, q_a', q_b]). [`Mechanical::expand`] turns such a reduced state back into [q, q'].
//! * **Anything else singular**: the descriptor form E·y' = f with E = diag(I, M) for the stiff
//!   DAE method, when M is constant.
//!
//! [`Mechanical::treatment`] says which was done, for the output.
//!
//! The parameters are the tapes' fixed inputs ([`Tape::compile_split`]): what depends on them
//! alone is evaluated once per parameter set, not at every call.
//!
//! A linear model whose M, C and K depend on the parameters alone is also compiled in its
//! affine form r = f(t) + K q + C q' + M q'' ([`crate::affine`]): the right-hand side and the
//! residual then interpret only f(t) and multiply by the constant entries, while the tangents
//! and error messages still come from the full tapes. The reduced form's A and B are applied
//! by their nonzero entries.

use faer::Mat;
use sulky_expr::{Expr, Leaf, Pool, Tape, TapeWorkspace};
use sulky_mech::Equations;
use sulky_model::ParameterDefinitions;

use crate::affine::Affine;
use crate::error::{CompileError, EvalError};
use crate::factor::Factor;
use crate::linalg::{Dense, Rect};
use crate::linear_rhs::LinearRhs;
use crate::sparse::Sparse;
use crate::system::{JacobianWork, SecondOrder, System, TimeSpan};

mod reduction;
mod switches;

use reduction::{ExpandWork, Mode, SplitTerm};
use switches::Switches;

/// Dense M, C and K as faer's matrices, in this order ([`Mechanical::matrices`]).
pub type DenseMatrices = (Mat<f64>, Mat<f64>, Mat<f64>);

/// A linear time-invariant form x' = A·x + B·g(t).
#[derive(Clone, Debug, PartialEq)]
pub struct Lti {
    /// The state matrix.
    pub a: Dense,
    /// The input matrix (state dimension × input dimension).
    pub b: Rect,
    /// Angular frequencies of the sines and cosines in g(t), found in the input definitions.
    pub frequencies: Vec<f64>,
}

/// Equations of motion, compiled for the solvers. Cloning gives an independent copy (its own
/// workspaces) for another thread.
#[derive(Clone, Debug)]
pub struct Mechanical {
    pool: Pool,
    names: Vec<String>,
    n: usize,
    n_inputs: usize,
    /// `[q, q', q'', u, u', u'', t, parameters]`.
    slots: Vec<f64>,
    parameter_names: Vec<String>,
    /// The parameters' definitions, to recompute those derived from one that is set.
    definitions: ParameterDefinitions,
    /// Parameters set by name: they keep their value and no longer follow their definition.
    pinned: Vec<usize>,
    parameter_leaves: Vec<Leaf>,
    input_names: Vec<String>,
    /// The residuals and input definitions (for finding the input frequencies).
    roots: Vec<Expr>,
    inputs: Tape,
    inputs_ws: TapeWorkspace,
    inputs_out: Vec<f64>,
    /// The time (its bits) the inputs in the slots were evaluated at.
    inputs_at: Option<u64>,
    /// The affine form, for linear models with constant coefficients.
    affine: Option<Affine>,
    residual: Tape,
    residual_ws: TapeWorkspace,
    mass: Tape,
    mass_ws: TapeWorkspace,
    mass_entries: Vec<(usize, usize)>,
    mass_out: Vec<f64>,
    tangent: Tape,
    tangent_ws: TapeWorkspace,
    /// (row, column, 0 for K or 1 for C) of each tangent output.
    tangent_entries: Vec<(usize, usize, u8)>,
    tangent_out: Vec<f64>,
    mass_constant: bool,
    linear: bool,
    mode: Mode,
    /// Why the descriptor form cannot be integrated, when it cannot.
    dae_problem: Option<String>,
    /// Coordinates whose mass was negligible and taken as zero, with that mass.
    negligible: Vec<(usize, f64)>,
    /// Massless coordinates that carry a damper (constant M only).
    damped_massless: Vec<usize>,
    /// M on its pattern (the mass entries), factored when constant; the diagonal's inverse
    /// when it is diagonal.
    m: Sparse,
    mass_factor: Factor,
    diagonal: Option<Vec<f64>>,
    /// Where each mass entry, and each tangent entry, is stored in `m`, `kt` or `ct`.
    mass_pos: Vec<usize>,
    tangent_pos: Vec<usize>,
    /// The union of the patterns of M, C and K (the Newmark family's matrices), and where
    /// the entries of each are stored in it.
    mck: Sparse,
    m_in_mck: Vec<usize>,
    c_in_mck: Vec<usize>,
    k_in_mck: Vec<usize>,
    r: Vec<f64>,
    f: Vec<f64>,
    scratch: Vec<f64>,
    expand_work: ExpandWork,
    /// ∂r/∂q and ∂r/∂q' on their patterns (the tangent entries).
    kt: Sparse,
    ct: Sparse,
    /// Jacobian workspace: the accelerations, and [−K, −C] with M⁻¹ applied when M is not
    /// diagonal (dense, small models only).
    scratch_a: Vec<f64>,
    column: Vec<f64>,
    kc: Rect,
    initial: Vec<f64>,
    /// Where the tabulated inputs have values ([`System::time_span`]).
    time_span: Option<TimeSpan>,
    /// The arguments of abs, sign, min and max, where the equations switch
    /// ([`System::switches`]); and the full state [q, q'] they are evaluated at.
    switches: Option<Switches>,
    switch_state: Vec<f64>,
}

impl Mechanical {
    /// Compiles `eqs` (with its parameter values) for integration.
    pub fn new(eqs: &mut Equations) -> Result<Mechanical, CompileError> {
        let n = eqs.coordinates.len();
        let ni = eqs.inputs.len();
        let mut leaves: Vec<Leaf> = Vec::with_capacity(3 * n + 3 * ni + 1);
        for order in 0..3u8 {
            leaves.extend(eqs.coordinate_leaves(order));
        }
        for order in 0..3u8 {
            leaves.extend(eqs.input_leaves(order));
        }
        leaves.push(Leaf::Time);
        let parameter_names: Vec<String> = eqs.parameters.iter().map(|(p, _)| p.clone()).collect();
        for p in &parameter_names {
            leaves.push(eqs.pool.sym_leaf(p, 0));
        }
        let t_slot = 3 * n + 3 * ni;
        let index: std::collections::HashMap<Leaf, usize> =
            leaves.iter().enumerate().map(|(i, &l)| (l, i)).collect();

        // Inputs and their rates, from t and the parameters.
        let mut input_outputs: Vec<Expr> = eqs.input_definitions.clone();
        let first: Vec<Expr> = eqs
            .input_definitions
            .clone()
            .into_iter()
            .map(|e| eqs.pool.dt(e, &|_| false))
            .collect();
        let second: Vec<Expr> = first.iter().map(|&e| eqs.pool.dt(e, &|_| false)).collect();
        input_outputs.extend(first);
        input_outputs.extend(second);
        let inputs =
            Tape::compile_split(&eqs.pool, &input_outputs, &leaves[t_slot..], 1).map_err(|e| {
                CompileError::Undefined {
                    place: "an input definition",
                    name: e.name,
                    expected: "a parameter",
                }
            })?;

        // Residuals, and the tangents of each by the coordinates it contains.
        // Every tape reads the slots; those after t (the parameters) are its fixed inputs.
        let residual = Tape::compile_split(&eqs.pool, &eqs.residuals, &leaves, t_slot + 1)
            .map_err(|e| CompileError::Undefined {
                place: "the equations",
                name: e.name,
                expected: "defined",
            })?;
        let mut mass_entries = Vec::new();
        let mut mass_exprs = Vec::new();
        let mut tangent_entries = Vec::new();
        let mut tangent_exprs = Vec::new();
        for (i, r) in eqs.residuals.clone().into_iter().enumerate() {
            let mut present: Vec<(usize, Leaf)> = eqs
                .pool
                .leaves(&[r])
                .into_iter()
                .filter_map(|l| index.get(&l).filter(|&&s| s < 3 * n).map(|&s| (s, l)))
                .collect();
            present.sort_by_key(|&(s, _)| s);
            // Each is in r (`Pool::gradient` would find them again).
            for &(slot, l) in &present {
                let d = eqs.pool.diff(r, l);
                if eqs.pool.is_num(d, 0.0) {
                    continue;
                }
                let (order, j) = (slot / n, slot % n);
                match order {
                    2 => {
                        mass_entries.push((i, j));
                        mass_exprs.push(d);
                    }
                    o => {
                        tangent_entries.push((i, j, o as u8));
                        tangent_exprs.push(d);
                    }
                }
            }
        }
        // Constant means a function of the parameters alone: not of the state, the inputs or t
        // (a stiffness k·(1 + sin t) is linear in q but not time-invariant).
        let varies = |pool: &Pool, e: &[Expr]| {
            pool.leaves(e)
                .iter()
                .any(|l| index.get(l).is_some_and(|&s| s <= t_slot))
        };
        let mass_constant = !varies(&eqs.pool, &mass_exprs);
        // The tangents alone do not tell: sign(x') differentiates to 0, a constant, in a
        // residual that is not linear. A switch on the state makes the model nonlinear.
        let switch_roots: Vec<Expr> = eqs
            .residuals
            .iter()
            .chain(&eqs.input_definitions)
            .copied()
            .collect();
        let switches = Switches::compile(&mut eqs.pool, &switch_roots, &leaves, n, t_slot)?;
        let switches_on_state = switches.as_ref().is_some_and(Switches::on_state);
        let linear = mass_constant && !switches_on_state && !varies(&eqs.pool, &tangent_exprs);
        let affine = if linear {
            let coefficients: Vec<Expr> =
                mass_exprs.iter().chain(&tangent_exprs).copied().collect();
            let residuals = eqs.residuals.clone();
            Affine::compile(
                &mut eqs.pool,
                &residuals,
                &coefficients,
                &leaves,
                n,
                &input_outputs,
            )
        } else {
            None
        };
        let compile = |outputs: &[Expr]| {
            Tape::compile_split(&eqs.pool, outputs, &leaves, t_slot + 1).map_err(|e| {
                CompileError::Undefined {
                    place: "the equations",
                    name: e.name,
                    expected: "defined",
                }
            })
        };
        let mass = compile(&mass_exprs)?;
        let tangent = compile(&tangent_exprs)?;

        let mut slots = vec![0.0; leaves.len()];
        for (k, (_, v)) in eqs.parameters.iter().enumerate() {
            slots[t_slot + 1 + k] = *v;
        }
        let mut initial = vec![0.0; 2 * n];
        for (i, &(q, v)) in eqs.initial.iter().enumerate() {
            initial[i] = q;
            initial[n + i] = v;
        }
        let m = Sparse::with_pattern(n, mass_entries.iter().copied());
        let of = |which: u8| {
            Sparse::with_pattern(
                n,
                tangent_entries
                    .iter()
                    .filter(move |e| e.2 == which)
                    .map(|&(i, j, _)| (i, j)),
            )
        };
        let (kt, ct) = (of(0), of(1));
        let mass_pos: Vec<usize> = mass_entries
            .iter()
            .map(|&(i, j)| m.find(i, j).unwrap_or(0))
            .collect();
        let tangent_pos: Vec<usize> = tangent_entries
            .iter()
            .map(|&(i, j, which)| if which == 0 { &kt } else { &ct }.find(i, j).unwrap_or(0))
            .collect();
        let mck = Sparse::union(n, &[&m, &ct, &kt]);
        let (m_in_mck, c_in_mck, k_in_mck) = (
            m.positions_in(&mck),
            ct.positions_in(&mck),
            kt.positions_in(&mck),
        );
        let mut me = Mechanical {
            pool: eqs.pool.clone(),
            names: eqs.coordinates.clone(),
            n,
            n_inputs: ni,
            slots,
            parameter_leaves: leaves[t_slot + 1..].to_vec(),
            parameter_names,
            definitions: eqs.parameter_definitions.clone(),
            pinned: eqs.pinned.clone(),
            input_names: eqs.inputs.clone(),
            roots: eqs
                .residuals
                .iter()
                .chain(&eqs.input_definitions)
                .copied()
                .collect(),
            inputs_ws: inputs.workspace(),
            inputs_out: vec![0.0; 3 * ni],
            inputs,
            inputs_at: None,
            affine,
            residual_ws: residual.workspace(),
            residual,
            mass_ws: mass.workspace(),
            mass_out: vec![0.0; mass_entries.len()],
            mass,
            mass_entries,
            tangent_ws: tangent.workspace(),
            tangent_out: vec![0.0; tangent_entries.len()],
            tangent,
            tangent_entries,
            mass_constant,
            linear,
            mode: Mode::Ordinary,
            dae_problem: None,
            negligible: Vec::new(),
            damped_massless: Vec::new(),
            m,
            mass_factor: Factor::new(),
            diagonal: None,
            mass_pos,
            tangent_pos,
            mck,
            m_in_mck,
            c_in_mck,
            k_in_mck,
            r: vec![0.0; n],
            f: vec![0.0; n],
            scratch: vec![0.0; n],
            expand_work: ExpandWork::default(),
            kt,
            ct,
            scratch_a: vec![0.0; n],
            column: vec![0.0; n],
            kc: Rect::default(),
            initial,
            time_span: tabulated_span(eqs),
            switches,
            switch_state: vec![0.0; 2 * n],
        };
        me.prepare()?;
        Ok(me)
    }

    /// Re-evaluates what depends on the parameters: called by [`Mechanical::new`] and after
    /// [`Mechanical::set_parameter`].
    fn prepare(&mut self) -> Result<(), CompileError> {
        self.diagonal = None;
        self.mode = Mode::Ordinary;
        self.dae_problem = None;
        self.negligible.clear();
        self.damped_massless.clear();
        self.inputs_at = None;
        let parameters = &self.slots[3 * self.n + 3 * self.n_inputs + 1..];
        self.inputs.set_fixed(parameters, &mut self.inputs_ws);
        self.residual.set_fixed(parameters, &mut self.residual_ws);
        self.mass.set_fixed(parameters, &mut self.mass_ws);
        self.tangent.set_fixed(parameters, &mut self.tangent_ws);
        if let Some(switches) = &mut self.switches {
            switches.set_parameters(parameters);
        }
        if let Some(affine) = &mut self.affine {
            affine.set_parameters(&self.slots);
        }
        if !self.mass_constant {
            return Ok(());
        }
        let zero = vec![0.0; self.n];
        self.fill_mass(0.0, &zero)
            .map_err(|e| CompileError::Model(e.0))?;
        self.find_damped_massless();
        if self.affine.is_some() {
            self.set_state(0.0, &zero, &zero, &zero)
                .map_err(|e| CompileError::Model(e.0))?;
            self.tangent.eval_varying(
                &self.slots[..=self.t_slot()],
                &mut self.tangent_ws,
                &mut self.tangent_out,
            );
            if let Some(k) = self.tangent_out.iter().position(|v| !v.is_finite()) {
                let (i, j, which) = self.tangent_entries[k];
                return Err(CompileError::Model(format!(
                    "∂r/∂{}{} in the equation of {} is {}",
                    self.names[j],
                    if which == 1 { "'" } else { "" },
                    self.names[i],
                    self.tangent_out[k]
                )));
            }
            // Invariant: this branch runs only when the affine form exists (tested before it).
            let affine = self.affine.as_mut().expect("checked above");
            affine.set_coefficients(
                &self.tangent_entries,
                &self.tangent_out,
                &self.mass_entries,
                &self.mass_out,
            );
        }
        if self.m.is_diagonal() && (0..self.n).all(|i| self.m.get(i, i) != 0.0) {
            self.diagonal = Some((0..self.n).map(|i| 1.0 / self.m.get(i, i)).collect());
            return Ok(());
        }
        if self.mass_factor.factor(&self.m).is_err() {
            self.mode = self.singular_mode().map_err(CompileError::Model)?;
        }
        if let (Mode::Reduced(red), Some(affine)) = (&mut self.mode, &self.affine) {
            red.pf = affine
                .forcing_split()
                .map(|split| SplitTerm::new(&red.p, split));
        }
        Ok(())
    }

    /// The same model evaluated through its full residual tape only (to test the affine form
    /// against).
    #[cfg(test)]
    pub(crate) fn without_affine_form(mut self) -> Self {
        self.affine = None;
        if let Mode::Reduced(red) = &mut self.mode {
            red.pf = None;
        }
        self
    }

    /// Whether `expand` takes P·F(t) from the forcing's split.
    #[cfg(test)]
    pub(crate) fn expands_from_the_split(&self) -> bool {
        matches!(&self.mode, Mode::Reduced(red) if red.pf.is_some())
    }

    /// Whether the affine form is in use.
    #[cfg(test)]
    pub(crate) fn has_affine_form(&self) -> bool {
        self.affine.is_some()
    }

    /// Whether the affine form evaluates its forcing as sinusoids, without its tape.
    #[cfg(test)]
    pub(crate) fn has_sinusoidal_forcing(&self) -> bool {
        self.affine.as_ref().is_some_and(Affine::is_sinusoidal)
    }

    /// Sets a parameter by name; the parameters the model defines from it (such as
    /// `c: 2*zeta*sqrt(k*m)` when `zeta` is set) are recomputed, and the equations are not
    /// re-derived.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), CompileError> {
        self.set_parameters(&[(name, value)])
    }

    /// Sets several parameters at once (what depends on them is evaluated once). Every
    /// parameter the model defines from them is recomputed from its definition, except those
    /// set here or earlier by name: a parameter set by name keeps its value from then on. An
    /// unknown name or a derived value that cannot be computed changes nothing.
    pub fn set_parameters(&mut self, values: &[(&str, f64)]) -> Result<(), CompileError> {
        let t_slot = 3 * self.n + 3 * self.n_inputs;
        let np = self.parameter_names.len();
        let slots = &mut self.slots[t_slot + 1..t_slot + 1 + np];
        self.definitions
            .set(slots, &mut self.pinned, values)
            .map_err(CompileError::Parameter)?;
        self.prepare()
    }

    /// The current value of every parameter, in the model's order.
    pub fn parameters(&self) -> Vec<(&str, f64)> {
        let t_slot = 3 * self.n + 3 * self.n_inputs;
        self.parameter_names
            .iter()
            .enumerate()
            .map(|(k, p)| (p.as_str(), self.slots[t_slot + 1 + k]))
            .collect()
    }

    /// The accelerations q'' of every coordinate at (t, q, q'), in `out`: M(q)⁻¹ applied to
    /// −r(q, q', 0). For outputs such as a seat's acceleration. A massless coordinate (a zero
    /// row of M) has no acceleration of its own: its entry is NaN, and those of the coordinates
    /// with mass come from their block of M ([`Mechanical::massless`] names them).
    pub fn accelerations_at(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = self.n;
        self.slots[..n].copy_from_slice(q);
        self.slots[n..2 * n].copy_from_slice(v);
        self.slots[2 * n..3 * n].fill(0.0);
        self.eval_residual(t)?;
        if matches!(self.mode, Mode::Ordinary) {
            self.accelerations(t, q)?;
            out[..n].copy_from_slice(&self.r);
            return Ok(());
        }
        let r = self.r.clone();
        self.fill_mass(t, q)?;
        let massive: Vec<usize> = (0..n)
            .filter(|&i| self.m.row(i).1.iter().any(|&x| x != 0.0))
            .collect();
        if massive.len() > 2000 {
            return Err(EvalError(format!(
                "accelerations of a model with massless coordinates are solved densely, for at most 2000 coordinates with mass; this one has {}",
                massive.len()
            )));
        }
        let mut block = Dense::zeros(massive.len());
        for (a, &i) in massive.iter().enumerate() {
            let (cols, values) = self.m.row(i);
            for (&j, &x) in cols.iter().zip(values) {
                if let Some(b) = massive.iter().position(|&k| k == j) {
                    block[(a, b)] = x;
                }
            }
        }
        let mut lu = crate::linalg::Lu::new(massive.len());
        lu.factor(&block).map_err(|_| {
            EvalError(format!(
                "the mass matrix of the coordinates with mass is singular at t = {t}"
            ))
        })?;
        let mut rhs: Vec<f64> = massive.iter().map(|&i| -r[i]).collect();
        let mut scratch = vec![0.0; massive.len()];
        lu.solve(&mut rhs, &mut scratch);
        out[..n].fill(f64::NAN);
        for (&i, a) in massive.iter().zip(rhs) {
            out[i] = a;
        }
        Ok(())
    }

    /// The coordinates with no mass (zero rows of M at the initial state), which have no
    /// acceleration of their own.
    pub fn massless(&self) -> Vec<String> {
        (0..self.n)
            .filter(|&i| self.m.row(i).1.iter().all(|&x| x == 0.0))
            .map(|i| self.names[i].clone())
            .collect()
    }

    /// The coordinate names.
    pub fn coordinates(&self) -> &[String] {
        &self.names
    }

    /// Whether the equations are linear in the coordinates and their rates with constant
    /// coefficients (M, C, K functions of the parameters alone: linear time-invariant).
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// The initial state in this system's own variables (reduced when massless coordinates were
    /// eliminated).
    pub fn initial_state(&self) -> Vec<f64> {
        match &self.mode {
            Mode::Reduced(red) => {
                let n = self.n;
                let mut x: Vec<f64> = red.massive.iter().map(|&i| self.initial[i]).collect();
                x.extend(red.massive.iter().map(|&i| self.initial[n + i]));
                if red.first_order {
                    x.extend(red.massless.iter().map(|&i| self.initial[i]));
                }
                x
            }
            _ => self.initial.clone(),
        }
    }

    /// The initial [q, q'] of every coordinate.
    pub fn full_initial_state(&self) -> Vec<f64> {
        self.initial.clone()
    }

    /// What was done about the mass matrix, as sentences for the output (none when nothing
    /// special was needed).
    pub fn treatment(&self) -> Vec<String> {
        let names = |ids: &[usize]| {
            ids.iter()
                .map(|&i| self.names[i].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let values = |k: usize| if k == 1 { "value" } else { "values" };
        let mut out: Vec<String> = self
            .negligible
            .iter()
            .map(|&(i, m)| {
                format!(
                    "`{}` has a negligible mass ({} in M): treated as massless",
                    self.names[i],
                    sulky_expr::shortest(m)
                )
            })
            .collect();
        out.extend(match &self.mode {
            Mode::Ordinary => None,
            Mode::Reduced(red) if red.first_order => Some(format!(
                "massless coordinates {} carry dampers: treated as first-order states (q' = C⁻¹(F − K q − ...)), so the state is {} {} instead of {}",
                names(&red.massless),
                red.lti.a.n(),
                values(red.lti.a.n()),
                2 * self.n
            )),
            Mode::Reduced(red) => Some(format!(
                "massless coordinates {} carry only springs: eliminated by static condensation (q = K⁻¹(F − ...)), so the state is {} {} instead of {}",
                names(&red.massless),
                red.lti.a.n(),
                values(red.lti.a.n()),
                2 * self.n
            )),
            Mode::Descriptor(_) => Some(
                "the mass matrix is singular: integrated as a differential-algebraic system E·y' = f(t, y) with E = diag(I, M)"
                    .into(),
            ),
        });
        out
    }

    /// Why this model has nothing to integrate, when it has not: no coordinate carries mass
    /// or damping, so every equation is algebraic.
    pub fn no_dynamics(&self) -> Option<String> {
        // A linear model condensed to nothing, or a model with no mass and no rate in any
        // equation (whatever its nonlinearity).
        let condensed_away = matches!(&self.mode, Mode::Reduced(red) if red.lti.a.n() == 0);
        let massless = self.mass_constant && self.m.values().iter().all(|&v| v == 0.0);
        let undamped = !self.tangent_entries.iter().any(|&(_, _, which)| which == 1);
        (condensed_away || (massless && undamped)).then(|| {
            format!(
                "the model has no dynamics: no coordinate has mass or inertia and none carries a damper, so every equation is algebraic ({} {} the inputs at once, q = K⁻¹F(t)) and there is nothing to integrate; give the moving parts their masses",
                names_list(&self.names),
                if self.n == 1 { "follows" } else { "follow" }
            )
        })
    }

    /// Whether the first-order Jacobian keeps K's and C's patterns: in the descriptor form, or
    /// with a constant diagonal M (otherwise M⁻¹ fills the acceleration rows).
    fn sparse_jacobian(&self) -> bool {
        matches!(self.mode, Mode::Descriptor(_)) || self.diagonal.is_some()
    }

    /// Why the first-order (descriptor) form cannot be integrated, when it cannot; the
    /// second-order methods still can.
    pub fn first_order_problem(&self) -> Option<&str> {
        self.dae_problem.as_deref()
    }

    /// Whether the first-order form is a descriptor system that only the stiff method can
    /// integrate.
    pub fn needs_dae_solver(&self) -> bool {
        matches!(self.mode, Mode::Descriptor(_))
    }

    /// M, C and K of a linear model at the current parameter values, as faer's dense matrices.
    pub fn matrices(&mut self) -> Result<DenseMatrices, CompileError> {
        if !self.linear {
            return Err(CompileError::Nonlinear);
        }
        let zero = vec![0.0; self.n];
        self.fill_mass(0.0, &zero)
            .map_err(|e| CompileError::Model(e.0))?;
        self.fill_tangent(0.0, &zero, &zero, &zero)
            .map_err(|e| CompileError::Model(e.0))?;
        Ok((self.m.to_mat(), self.ct.to_mat(), self.kt.to_mat()))
    }

    /// The forcing F(t) of a linear model over [t0, t1] as a combination of 1, t and the
    /// sinusoids found in its inputs; None when it is not one.
    pub fn harmonic_forcing(
        &mut self,
        t0: f64,
        t1: f64,
    ) -> Result<Option<crate::harmonic::Harmonic>, crate::ProblemError> {
        let w = self.frequencies();
        let n = self.n;
        let mut evaluations = 0;
        crate::harmonic::fit(self, &w, n, t0, t1, &mut evaluations)
    }

    /// The external forcing F(t) = −r(t, 0, 0, 0) of a linear model (M q'' + C q' + K q = F).
    pub fn forcing(&mut self, t: f64, out: &mut [f64]) -> Result<(), EvalError> {
        let n = self.n;
        if !self.affine_residual(t, &[], &[], None)? {
            self.slots[..3 * n].fill(0.0);
            self.eval_residual(t)?;
        }
        for (o, r) in out.iter_mut().zip(&self.r) {
            *o = -r;
        }
        Ok(())
    }

    /// The linear time-invariant form x' = A x + B F(t) of a linear model with constant M, in
    /// this system's own state (reduced when massless coordinates were eliminated).
    pub fn linear_form(&mut self) -> Option<Lti> {
        if !self.linear {
            return None;
        }
        let n = self.n;
        let frequencies = self.frequencies();
        match &self.mode {
            Mode::Reduced(red) => Some(red.lti.clone()),
            Mode::Descriptor(_) => None,
            Mode::Ordinary => {
                let zero = vec![0.0; n];
                self.fill_tangent(0.0, &zero, &zero, &zero).ok()?;
                let all: Vec<usize> = (0..n).collect();
                let mut mk = Rect::sub(&self.kt.to_dense(), &all, &all);
                let mut mc = Rect::sub(&self.ct.to_dense(), &all, &all);
                let mut minv = Rect::zeros(n, n);
                for i in 0..n {
                    minv.set(i, i, 1.0);
                }
                self.apply_mass_inverse(&mut mk);
                self.apply_mass_inverse(&mut mc);
                self.apply_mass_inverse(&mut minv);
                let mut a = Dense::zeros(2 * n);
                let mut b = Rect::zeros(2 * n, n);
                for i in 0..n {
                    a[(i, n + i)] = 1.0;
                    for j in 0..n {
                        a[(n + i, j)] = -mk.get(i, j);
                        a[(n + i, n + j)] = -mc.get(i, j);
                        b.set(n + i, j, minv.get(i, j));
                    }
                }
                Some(Lti { a, b, frequencies })
            }
        }
    }

    /// The angular frequencies ω of every sin(ω t + φ) and cos(ω t + φ) in the input
    /// definitions and residuals whose argument is linear in t (checked numerically).
    pub fn frequencies(&mut self) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        let t_slot = 3 * self.n + 3 * self.n_inputs;
        let params: Vec<(Leaf, f64)> = self
            .parameter_leaves
            .iter()
            .enumerate()
            .map(|(k, &p)| (p, self.slots[t_slot + 1 + k]))
            .collect();
        let calls: Vec<Expr> = self.calls_of_time();
        for arg in calls {
            let at = |t: f64| {
                self.pool.eval(arg, &|l| {
                    if l == Leaf::Time {
                        Some(t)
                    } else {
                        params.iter().find(|(p, _)| *p == l).map(|&(_, v)| v)
                    }
                })
            };
            let (Ok(a0), Ok(a1), Ok(a2)) = (at(0.0), at(1.0), at(2.5)) else {
                continue;
            };
            let w = a1 - a0;
            let linear = ((a2 - a0) - 2.5 * w).abs() <= 1e-12 * (a0.abs() + a2.abs() + w.abs());
            if linear && w != 0.0 && w.is_finite() {
                let w = w.abs();
                if !out.iter().any(|&o| (o - w).abs() <= 1e-12 * w) {
                    out.push(w);
                }
            }
        }
        out.sort_by(f64::total_cmp);
        out
    }

    /// The parameters the frequencies of [`Mechanical::frequencies`] depend on (a sweep that
    /// changes none of them keeps the same frequencies).
    pub fn frequency_parameters(&self) -> Vec<String> {
        let mut out = Vec::new();
        for arg in self.calls_of_time() {
            for l in self.pool.leaves(&[arg]) {
                if let Some(k) = self.parameter_leaves.iter().position(|p| *p == l) {
                    let name = &self.parameter_names[k];
                    if !out.contains(name) {
                        out.push(name.clone());
                    }
                }
            }
        }
        out
    }

    /// The arguments of every sin and cos in the equations and input definitions that depend
    /// on nothing but t and the parameters.
    fn calls_of_time(&self) -> Vec<Expr> {
        use sulky_expr::{Func, Node};
        let mut out = Vec::new();
        for e in self.pool.topological(&self.roots) {
            if let Node::Call(Func::Sin | Func::Cos, args) = self.pool.node(e) {
                let arg = args[0];
                let leaves = self.pool.leaves(&[arg]);
                let only_time = leaves.contains(&Leaf::Time)
                    && leaves
                        .iter()
                        .all(|l| *l == Leaf::Time || self.parameter_leaves.contains(l));
                if only_time {
                    out.push(arg);
                }
            }
        }
        out
    }

    fn apply_mass_inverse(&mut self, x: &mut Rect) {
        if let Some(d) = &self.diagonal {
            for i in 0..x.rows {
                for j in 0..x.cols {
                    x.set(i, j, x.get(i, j) * d[i]);
                }
            }
        } else {
            for j in 0..x.cols {
                for i in 0..x.rows {
                    self.column[i] = x.get(i, j);
                }
                self.mass_factor.solve(&mut self.column);
                for i in 0..x.rows {
                    x.set(i, j, self.column[i]);
                }
            }
        }
    }

    /// The slot of t (the slots after it hold the parameters).
    fn t_slot(&self) -> usize {
        3 * self.n + 3 * self.n_inputs
    }

    fn set_state(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64]) -> Result<(), EvalError> {
        let n = self.n;
        self.slots[..n].copy_from_slice(q);
        self.slots[n..2 * n].copy_from_slice(v);
        self.slots[2 * n..3 * n].copy_from_slice(a);
        self.set_time(t)
    }

    /// The switching functions ([`System::switches`]) at the full state [q, q'] of every
    /// coordinate (the Newmark family's state; the first-order form's may be reduced).
    pub fn full_switches(&mut self, t: f64, state: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let Some(mut switches) = self.switches.take() else {
            return Ok(());
        };
        let n = self.n;
        self.slots[..2 * n].copy_from_slice(state);
        self.slots[2 * n..3 * n].fill(0.0);
        let result = self
            .set_time(t)
            .and_then(|()| switches.eval(&self.slots, self.t_slot(), g));
        self.switches = Some(switches);
        result
    }

    fn set_time(&mut self, t: f64) -> Result<(), EvalError> {
        let (n, ni) = (self.n, self.n_inputs);
        let t_slot = 3 * n + 3 * ni;
        if self.inputs_at == Some(t.to_bits()) {
            return Ok(());
        }
        self.inputs_at = None;
        self.slots[t_slot] = t;
        if ni > 0 {
            self.inputs.eval_varying(
                &self.slots[t_slot..=t_slot],
                &mut self.inputs_ws,
                &mut self.inputs_out,
            );
            if let Some(k) = self.inputs_out.iter().position(|v| !v.is_finite()) {
                let err = self
                    .inputs
                    .eval_checked(
                        &self.slots[t_slot..],
                        &mut self.inputs_ws,
                        &mut self.inputs_out,
                    )
                    .err()
                    .map(|e| format!(": {} in {}", e.message, self.pool.to_text(e.node)))
                    .unwrap_or_default();
                let order = ["", "'", "''"][k.checked_div(ni).unwrap_or(0)];
                return Err(EvalError(format!(
                    "input {}{order} is {} at t = {t}{err}",
                    self.input_name(k % ni),
                    self.inputs_out[k]
                )));
            }
            self.slots[3 * n..t_slot].copy_from_slice(&self.inputs_out);
        }
        self.inputs_at = Some(t.to_bits());
        Ok(())
    }

    fn input_name(&self, k: usize) -> String {
        self.input_names[k].clone()
    }

    /// r = r(t, q, v, a) into `self.r` by the affine form (q, v empty: the forcing alone; a
    /// absent: zero); false when the model has none. A value that is not finite is explained by
    /// the full residual tape.
    fn affine_residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
    ) -> Result<bool, EvalError> {
        if self.affine.is_none() {
            return Ok(false);
        }
        // The forcing tape reads t and the parameters only (not the slots).
        let affine = self.affine.as_mut().expect("checked above");
        if q.is_empty() {
            affine.forcing(t, &mut self.r);
        } else {
            affine.residual(t, q, v, a, &mut self.r);
        }
        if let Some(i) = self.r.iter().position(|x| !x.is_finite()) {
            let (n, value) = (self.n, self.r[i]);
            if q.is_empty() {
                self.slots[..3 * n].fill(0.0);
            } else {
                self.slots[..n].copy_from_slice(q);
                self.slots[n..2 * n].copy_from_slice(v);
                match a {
                    Some(a) => self.slots[2 * n..3 * n].copy_from_slice(a),
                    None => self.slots[2 * n..3 * n].fill(0.0),
                }
            }
            self.eval_residual(t)?;
            return Err(EvalError(format!(
                "the equation of {} is {value} at t = {t}",
                self.names[i]
            )));
        }
        Ok(true)
    }

    /// r at the state already in the slots.
    fn eval_residual(&mut self, t: f64) -> Result<(), EvalError> {
        self.set_time(t)?;
        let t_slot = self.t_slot();
        self.residual
            .eval_varying(&self.slots[..=t_slot], &mut self.residual_ws, &mut self.r);
        if let Some(i) = self.r.iter().position(|v| !v.is_finite()) {
            let why = self
                .residual
                .eval_checked(&self.slots, &mut self.residual_ws, &mut self.r)
                .err()
                .map(|e| format!(": {} in {}", e.message, self.pool.to_text(e.node)))
                .unwrap_or_default();
            let n = self.n;
            let (k, big) = self.slots[..2 * n]
                .iter()
                .enumerate()
                .fold(
                    (0, 0.0f64),
                    |b, (k, v)| if v.abs() > b.1 { (k, v.abs()) } else { b },
                );
            let grown = if big > 1e100 {
                let name = if k < n {
                    self.names[k].clone()
                } else {
                    format!("{}'", self.names[k - n])
                };
                format!(
                    " ({name} had grown to {big:.3e}: the solution diverged; with an explicit method, a step above its stability limit does this, so try a smaller `dt` or an implicit method)"
                )
            } else {
                String::new()
            };
            return Err(EvalError(format!(
                "the equation of {} is {} at t = {t}{why}{grown}",
                self.names[i], self.r[i]
            )));
        }
        Ok(())
    }

    fn fill_mass(&mut self, t: f64, q: &[f64]) -> Result<(), EvalError> {
        let n = self.n;
        self.slots[..n].copy_from_slice(q);
        self.set_time(t)?;
        let t_slot = self.t_slot();
        self.mass.eval_varying(
            &self.slots[..=t_slot],
            &mut self.mass_ws,
            &mut self.mass_out,
        );
        for (k, (&(i, j), &v)) in self.mass_entries.iter().zip(&self.mass_out).enumerate() {
            if !v.is_finite() {
                return Err(EvalError(format!(
                    "the mass matrix entry ({}, {}) is {v} at t = {t}",
                    self.names[i], self.names[j]
                )));
            }
            self.m.values_mut()[self.mass_pos[k]] = v;
        }
        self.drop_negligible_masses();
        Ok(())
    }

    /// Sets the rows and columns of M of coordinates whose mass is negligible
    /// ([`sulky_mech::negligible_mass`], the rule of the modal analysis and `check` too) to
    /// zero, remembering them for [`Mechanical::treatment`].
    fn drop_negligible_masses(&mut self) {
        let n = self.n;
        let mut own = std::mem::take(&mut self.scratch);
        own.fill(0.0);
        let mut largest = 0.0f64;
        for (k, &(i, j)) in self.mass_entries.iter().enumerate() {
            let v = self.m.values()[self.mass_pos[k]].abs();
            own[i] = own[i].max(v);
            own[j] = own[j].max(v);
            largest = largest.max(v);
        }
        for i in 0..n {
            if own[i] != 0.0 && sulky_mech::negligible_mass(own[i], largest) {
                for (k, &(a, b)) in self.mass_entries.iter().enumerate() {
                    if a == i || b == i {
                        self.m.values_mut()[self.mass_pos[k]] = 0.0;
                    }
                }
                if !self.negligible.iter().any(|&(k, _)| k == i) {
                    self.negligible.push((i, own[i]));
                }
            }
        }
        self.scratch = own;
    }

    fn fill_tangent(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64]) -> Result<(), EvalError> {
        self.set_state(t, q, v, a)?;
        let t_slot = self.t_slot();
        self.tangent.eval_varying(
            &self.slots[..=t_slot],
            &mut self.tangent_ws,
            &mut self.tangent_out,
        );
        for (k, (&(i, j, which), &x)) in self
            .tangent_entries
            .iter()
            .zip(&self.tangent_out)
            .enumerate()
        {
            if !x.is_finite() {
                return Err(EvalError(format!(
                    "∂r/∂{}{} in the equation of {} is {x} at t = {t}",
                    self.names[j],
                    if which == 1 { "'" } else { "" },
                    self.names[i]
                )));
            }
            let target = if which == 0 {
                &mut self.kt
            } else {
                &mut self.ct
            };
            target.values_mut()[self.tangent_pos[k]] = x;
        }
        Ok(())
    }

    /// a = −M(q)⁻¹ r, in place in `self.r`.
    fn accelerations(&mut self, t: f64, q: &[f64]) -> Result<(), EvalError> {
        if let Some(d) = &self.diagonal {
            for (r, d) in self.r.iter_mut().zip(d) {
                *r = -*r * d;
            }
            return Ok(());
        }
        if !self.mass_constant {
            let r = std::mem::take(&mut self.r);
            let filled = self.fill_mass(t, q);
            self.r = r;
            filled?;
            self.mass_factor.factor(&self.m).map_err(|e| {
                EvalError(format!(
                    "the mass matrix M(q) is singular at t = {t} ({e}); a coordinate has lost its inertia here"
                ))
            })?;
        }
        for r in self.r.iter_mut() {
            *r = -*r;
        }
        self.mass_factor.solve(&mut self.r);
        Ok(())
    }
}

/// Names as a list for a sentence: `a`, `a and b`, `a, b and c` (the first 5, then a count).
fn names_list(names: &[String]) -> String {
    let shown: Vec<String> = names.iter().take(5).map(|n| format!("`{n}`")).collect();
    match (shown.len(), names.len()) {
        (_, total) if total > 5 => format!("{} and {} more", shown.join(", "), total - 5),
        (1, _) => shown[0].clone(),
        (k, _) => format!("{} and {}", shown[..k - 1].join(", "), shown[k - 1]),
    }
}

/// Whether every value is finite.
#[inline(always)]
fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

impl Mechanical {
    /// The right-hand side of every case, and the explanation of a value that is not finite
    /// (the fast cases of [`System::rhs`] come here for that).
    #[inline(never)]
    fn rhs_general(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        let n = self.n;
        if matches!(self.mode, Mode::Reduced(_)) {
            let mut f = std::mem::take(&mut self.f);
            let res = self.forcing(t, &mut f);
            self.f = f;
            res?;
            let Mode::Reduced(red) = &self.mode else {
                unreachable!("checked above")
            };
            dy.fill(-0.0);
            red.a_rows.add_product(y, dy);
            red.b_rows.add_row_sums(&self.f, dy);
            return Ok(());
        }
        let (q, v) = y.split_at(n);
        if matches!(self.mode, Mode::Ordinary) && self.affine_residual(t, q, v, None)? {
            dy[..n].copy_from_slice(v);
            self.accelerations(t, q)?;
            dy[n..].copy_from_slice(&self.r);
            return Ok(());
        }
        self.slots[..n].copy_from_slice(q);
        self.slots[n..2 * n].copy_from_slice(v);
        self.slots[2 * n..3 * n].fill(0.0);
        self.eval_residual(t)?;
        dy[..n].copy_from_slice(v);
        if matches!(self.mode, Mode::Descriptor(_)) {
            for (d, r) in dy[n..].iter_mut().zip(&self.r) {
                *d = -r;
            }
            return Ok(());
        }
        self.accelerations(t, q)?;
        dy[n..].copy_from_slice(&self.r);
        Ok(())
    }
}

/// The times at which every tabulated input of `eqs` has a value, and which inputs limit them.
fn tabulated_span(eqs: &Equations) -> Option<TimeSpan> {
    let mut span: Option<TimeSpan> = None;
    for (name, &definition) in eqs.inputs.iter().zip(&eqs.input_definitions) {
        for e in eqs.pool.topological(&[definition]) {
            let sulky_expr::Node::Table(id, ..) = eqs.pool.node(e) else {
                continue;
            };
            let (start, end) = eqs.pool.table_data(id).range();
            let by = format!("the table of input `{name}`");
            span = Some(match span {
                None => TimeSpan { start, end, by },
                Some(s) => TimeSpan {
                    start: s.start.max(start),
                    end: s.end.min(end),
                    by: if s.by == by {
                        by
                    } else {
                        format!("{} and {by}", s.by)
                    },
                },
            });
        }
    }
    span
}

impl System for Mechanical {
    fn time_span(&self) -> Option<TimeSpan> {
        self.time_span.clone()
    }

    fn switch_count(&self) -> usize {
        self.switches.as_ref().map_or(0, Switches::len)
    }

    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        if self.switches.is_none() {
            return Ok(());
        }
        let mut full = std::mem::take(&mut self.switch_state);
        let result = self
            .expand(t, y, &mut full)
            .and_then(|()| self.full_switches(t, &full, g));
        self.switch_state = full;
        result
    }

    fn switch_label(&self, i: usize) -> String {
        self.switches
            .as_ref()
            .map_or_else(|| format!("switching function {i}"), |s| s.label(i))
    }

    fn dim(&self) -> usize {
        match &self.mode {
            Mode::Reduced(red) => red.lti.a.n(),
            _ => 2 * self.n,
        }
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        let n = self.n;
        match (&self.mode, self.affine.as_mut(), self.diagonal.as_deref()) {
            (Mode::Ordinary, Some(affine), Some(d)) if y.len() == 2 * n && dy.len() == 2 * n => {
                // The usual linear model: r straight into the accelerations' half, a = −r/m.
                let (dq, da) = dy.split_at_mut(n);
                affine.residual_y(t, y, da);
                let (v, d) = (&y[n..], &d[..n]);
                let mut finite = true;
                for i in 0..n {
                    finite &= da[i].is_finite();
                    dq[i] = v[i];
                    da[i] = -da[i] * d[i];
                }
                if finite {
                    return Ok(());
                }
            }
            (Mode::Reduced(red), Some(affine), _) => {
                // F = −f(t); then (A y)_i + (B F)_i over the nonzero entries, each sum in
                // column order from −0 (as the dense sums run: the terms left out are zeros).
                affine.forcing(t, &mut self.f);
                if all_finite(&self.f) {
                    for x in self.f.iter_mut() {
                        *x = -*x;
                    }
                    dy.fill(-0.0);
                    red.a_rows.add_product(y, dy);
                    red.b_rows.add_row_sums(&self.f, dy);
                    return Ok(());
                }
            }
            _ => {}
        }
        // Not finite (explained there), or not one of the fast cases.
        self.rhs_general(t, y, dy)
    }

    fn jacobian_pattern(&mut self) -> Result<Sparse, crate::ProblemError> {
        let n = self.n;
        if let Mode::Reduced(red) = &self.mode {
            return Ok(Sparse::full(red.lti.a.n()));
        }
        let velocities = (0..n).map(|i| (i, n + i));
        if self.sparse_jacobian() {
            // [[0, I], [−M⁻¹K, −M⁻¹C]] with M diagonal (or E = diag(I, M) in the descriptor
            // form, where the lower rows are [−K, −C]): K's and C's patterns.
            let lower = self
                .tangent_entries
                .iter()
                .map(|&(i, j, which)| (n + i, j + n * usize::from(which)));
            return Ok(Sparse::with_pattern(2 * n, velocities.chain(lower)));
        }
        // M⁻¹ fills the lower rows.
        let bytes = 2 * n * n * 16;
        if bytes as u64 > crate::MEMORY_BUDGET {
            return Err(crate::ProblemError::TooLarge(format!(
                "the Jacobian of this model is dense in its {n} acceleration rows (M is not diagonal, so M⁻¹K fills them): {} for {} states, above the {} budget; integrate it with a second-order method (newmark, hht or generalized-alpha) with a fixed step, which works on M, C and K directly",
                sulky_mech::bytes_text(bytes as u64),
                2 * n,
                sulky_mech::bytes_text(crate::MEMORY_BUDGET)
            )));
        }
        let lower = (n..2 * n).flat_map(|i| (0..2 * n).map(move |j| (i, j)));
        Ok(Sparse::with_pattern(2 * n, velocities.chain(lower)))
    }

    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f0: &[f64],
        jac: &mut Sparse,
        _work: &mut JacobianWork,
    ) -> Result<(), EvalError> {
        let n = self.n;
        if let Mode::Reduced(red) = &self.mode {
            // Its pattern is the full one, stored row by row as A is.
            jac.values_mut().copy_from_slice(red.lti.a.as_slice());
            return Ok(());
        }
        let descriptor = matches!(self.mode, Mode::Descriptor(_));
        let (q, v) = y.split_at(n);
        // The tangents at the current accelerations (zero in the descriptor form, where M is
        // constant and they do not matter).
        let mut a = std::mem::take(&mut self.scratch_a);
        if descriptor {
            a.fill(0.0);
        } else {
            a.copy_from_slice(&f0[n..]);
        }
        let filled = self.fill_tangent(t, q, v, &a);
        self.scratch_a = a;
        filled?;
        jac.fill_zero();
        for i in 0..n {
            jac[(i, n + i)] = 1.0;
        }
        if self.sparse_jacobian() {
            for &(i, j, which) in &self.tangent_entries {
                let scale = match &self.diagonal {
                    Some(d) if !descriptor => d[i],
                    _ => 1.0,
                };
                let (matrix, column) = if which == 0 {
                    (&self.kt, j)
                } else {
                    (&self.ct, n + j)
                };
                jac[(n + i, column)] = -matrix.get(i, j) * scale;
            }
            return Ok(());
        }
        if self.kc.rows != n {
            self.kc = Rect::zeros(n, 2 * n);
        }
        let mut kc = std::mem::take(&mut self.kc);
        for i in 0..n {
            for j in 0..n {
                kc.set(i, j, -self.kt.get(i, j));
                kc.set(i, n + j, -self.ct.get(i, j));
            }
        }
        if !self.mass_constant {
            self.fill_mass(t, q)?;
            self.mass_factor.factor(&self.m).map_err(|e| {
                EvalError(format!("the mass matrix M(q) is singular at t = {t} ({e})"))
            })?;
        }
        self.apply_mass_inverse(&mut kc);
        for i in 0..n {
            for j in 0..2 * n {
                jac[(n + i, j)] = kc.get(i, j);
            }
        }
        self.kc = kc;
        Ok(())
    }

    fn jacobian_rhs_cost(&self) -> u64 {
        0
    }

    fn linear_rhs(&mut self, max_dim: usize) -> Option<LinearRhs> {
        if self.dim() > max_dim {
            return None;
        }
        let (constant, slope, waves) = self.affine.as_ref()?.forcing_split()?;
        let Lti { a, b, .. } = self.linear_form()?;
        // The forcing F = −f enters through B.
        let forcing = SplitTerm::new(&b, (constant, slope, waves));
        Some(LinearRhs {
            a,
            constant: forcing.constant,
            slope: forcing.slope,
            waves: forcing.waves,
        })
    }

    fn lti(&mut self) -> Option<Lti> {
        self.linear_form()
    }

    fn lti_input(&mut self, t: f64, g: &mut [f64]) -> Result<(), EvalError> {
        self.forcing(t, g)
    }

    fn mass(&self) -> Option<&Sparse> {
        match &self.mode {
            Mode::Descriptor(e) => Some(e),
            _ => None,
        }
    }

    fn label(&self, i: usize) -> String {
        let n = self.n;
        match &self.mode {
            Mode::Reduced(red) => {
                let na = red.massive.len();
                if i < na {
                    self.names[red.massive[i]].clone()
                } else if i < 2 * na {
                    format!("{}'", self.names[red.massive[i - na]])
                } else {
                    self.names[red.massless[i - 2 * na]].clone()
                }
            }
            _ if i < n => self.names[i].clone(),
            _ => format!("{}'", self.names[i - n]),
        }
    }

    fn second_order(&mut self) -> Option<&mut dyn SecondOrder> {
        Some(self)
    }
}

impl SecondOrder for Mechanical {
    fn n(&self) -> usize {
        self.n
    }

    fn residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = self.n;
        if !self.affine_residual(t, q, v, Some(a))? {
            self.slots[..n].copy_from_slice(q);
            self.slots[n..2 * n].copy_from_slice(v);
            self.slots[2 * n..3 * n].copy_from_slice(a);
            self.eval_residual(t)?;
        }
        r.copy_from_slice(&self.r);
        Ok(())
    }

    fn pattern(&self) -> Sparse {
        self.mck.clone()
    }

    fn tangent(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        m: &mut Sparse,
        c: &mut Sparse,
        k: &mut Sparse,
    ) -> Result<(), EvalError> {
        if !self.mass_constant {
            self.fill_mass(t, q)?;
        }
        self.fill_tangent(t, q, v, a)?;
        for (out, from, at) in [
            (m, &self.m, &self.m_in_mck),
            (c, &self.ct, &self.c_in_mck),
            (k, &self.kt, &self.k_in_mck),
        ] {
            out.fill_zero();
            let values = out.values_mut();
            for (&p, &x) in at.iter().zip(from.values()) {
                values[p] = x;
            }
        }
        Ok(())
    }

    fn is_linear(&self) -> bool {
        self.linear
    }

    fn label(&self, i: usize) -> String {
        self.names[i].clone()
    }
}

#[cfg(test)]
mod tests {
    use sulky_expr::Leaf;

    use super::Mechanical;
    use crate::system::SecondOrder;

    /// The compiled tapes against the derived equations evaluated as expressions: on a
    /// nonlinear model (the double pendulum, whose M depends on the angles), the residuals and
    /// M = ∂r/∂q'' at assorted states equal the symbolic DAG's values, and K = ∂r/∂q and
    /// C = ∂r/∂q' equal central differences of the residual.
    #[test]
    fn the_tapes_agree_with_the_symbolic_equations() {
        let file = format!(
            "{}/../../models/examples/double-pendulum.yaml",
            env!("CARGO_MANIFEST_DIR")
        );
        let model = sulky_model::load_file(std::path::Path::new(&file), &[]).unwrap();
        let mut eq = sulky_mech::derive(&model).unwrap();
        let mut mech = Mechanical::new(&mut eq).unwrap();
        let assembled = eq.assemble();
        let n = eq.coordinates.len();
        let (mut m, mut c, mut k) = (mech.pattern(), mech.pattern(), mech.pattern());
        let mut r = vec![0.0; n];
        for seed in 0..20u32 {
            let value = |k: u32| ((seed * 7 + k) % 13) as f64 / 6.5 - 1.0;
            let q: Vec<f64> = (0..n as u32).map(value).collect();
            let v: Vec<f64> = (0..n as u32).map(|i| value(i + 5)).collect();
            let a: Vec<f64> = (0..n as u32).map(|i| value(i + 9)).collect();
            let t = f64::from(seed) * 0.1;
            let lookup = |leaf: Leaf| match leaf {
                Leaf::Time => Some(t),
                Leaf::Sym(name, order) => {
                    let name = eq.pool.name_str(name);
                    match eq.coordinates.iter().position(|c| c == name) {
                        Some(i) => Some([q[i], v[i], a[i]][usize::from(order)]),
                        None => eq.parameter(name),
                    }
                }
            };
            mech.residual(t, &q, &v, &a, &mut r).unwrap();
            mech.tangent(t, &q, &v, &a, &mut m, &mut c, &mut k).unwrap();
            for (i, &e) in eq.residuals.iter().enumerate() {
                let expected = eq.pool.eval(e, &lookup).unwrap();
                assert!(
                    (expected - r[i]).abs() <= 1e-12 * (1.0 + expected.abs()),
                    "residual {i}: {expected} vs {}",
                    r[i]
                );
            }
            for (i, row) in assembled.m.rows.iter().enumerate() {
                for &(j, e) in row {
                    let expected = eq.pool.eval(e, &lookup).unwrap();
                    let got = m.get(i, j);
                    assert!(
                        (expected - got).abs() <= 1e-12 * (1.0 + expected.abs()),
                        "M[{i}][{j}]: {expected} vs {got}"
                    );
                }
            }
            // Central differences, error O(h²) ≈ 1e-8 at h = 1e-4.
            let h = 1e-4;
            for j in 0..n {
                for (which, tangent) in [(0, &k), (1, &c)] {
                    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
                    let mut moved = [q.clone(), v.clone()];
                    moved[which][j] += h;
                    mech.residual(t, &moved[0], &moved[1], &a, &mut plus)
                        .unwrap();
                    moved[which][j] -= 2.0 * h;
                    mech.residual(t, &moved[0], &moved[1], &a, &mut minus)
                        .unwrap();
                    for i in 0..n {
                        let fd = (plus[i] - minus[i]) / (2.0 * h);
                        let got = tangent.get(i, j);
                        assert!(
                            (fd - got).abs() <= 1e-6 * (1.0 + fd.abs()),
                            "∂r{i}/∂{}{j}: {fd} vs {got}",
                            ["q", "q'"][which]
                        );
                    }
                }
            }
        }
        assert_eq!(assembled.m.rows.iter().map(Vec::len).sum::<usize>(), 4);
    }
}
