//! Model → residuals.

use std::collections::{HashMap, HashSet};

use sulky_expr::hash::FastMap;
use sulky_expr::{Diagnostic, Diagnostics, Expr, Leaf, NoUnits, Pool, Scope, UnitResolver};
use sulky_model::{Expression, Model, UnitSystem};
use sulky_units::SiUnits;

use crate::component::{self, Energies};
use crate::equations::{Equations, Formulation};

/// Lowers the model's expressions into one pool, with coordinates and inputs varying in time.
pub(crate) struct Lowering<'m> {
    pub pool: Pool,
    pub model: &'m Model,
    pub problems: Vec<Diagnostic>,
    /// The names that vary in time (coordinates and inputs), built once: asking the model by
    /// scanning its lists would make lowering an N-coordinate model O(N²).
    varying: HashSet<String>,
    /// Where each body's frame is (`component::planar`), filled when first asked for.
    pub(crate) frames: Vec<crate::component::planar::Placement>,
    /// The inputs that are tables of the motion (`of:`, a road profile), by symbol: u, u' and
    /// u'' each map to the table at its argument and its time derivatives, substituted into
    /// every expression lowered, so that the equations see them through the coordinates.
    profiles: HashMap<Expr, Expr>,
}

impl<'m> Lowering<'m> {
    pub(crate) fn new(model: &'m Model) -> Self {
        Self::with_pool(model, Pool::new())
    }

    /// Lowering into an existing pool (whose handles stay valid).
    pub(crate) fn with_pool(model: &'m Model, pool: Pool) -> Self {
        let varying = model
            .coordinates
            .iter()
            .map(|c| c.name.clone())
            .chain(model.inputs.iter().map(|i| i.name.clone()))
            .collect();
        let mut low = Lowering {
            pool,
            model,
            problems: Vec::new(),
            varying,
            frames: Vec::new(),
            profiles: HashMap::new(),
        };
        low.profiles = low.profiles();
        low
    }

    /// The substitutions of [`Lowering::profiles`].
    fn profiles(&mut self) -> HashMap<Expr, Expr> {
        let mut map = HashMap::new();
        for input in &self.model.inputs {
            let sulky_model::InputDefinition::Table(t) = &input.definition else {
                continue;
            };
            let Some(of) = &t.of else {
                continue;
            };
            let argument = self.expr(of);
            let id = self.pool.add_table(t.table.clone());
            let mut value = self.pool.table(id, 0, argument);
            for order in 0..3u8 {
                let symbol = self.pool.sym(&input.name, order);
                map.insert(symbol, value);
                value = self.dt(value);
            }
        }
        map
    }

    /// Whether `input` is a table of the motion (substituted, not an input of time).
    pub(crate) fn is_profile(input: &sulky_model::Input) -> bool {
        matches!(&input.definition, sulky_model::InputDefinition::Table(t) if t.of.is_some())
    }

    /// An input's definition: its expression, or its table at `t`.
    pub fn input(&mut self, input: &sulky_model::Input) -> Expr {
        match &input.definition {
            sulky_model::InputDefinition::Expression(e) => self.expr(e),
            sulky_model::InputDefinition::Table(t) => {
                let id = self.pool.add_table(t.table.clone());
                let time = self.pool.time();
                self.pool.table(id, 0, time)
            }
        }
    }

    /// The expression in canonical form; problems are collected and a 0 stands in.
    pub fn expr(&mut self, e: &Expression) -> Expr {
        let model = self.model;
        let units: &dyn UnitResolver = match model.units {
            UnitSystem::Si => &SiUnits,
            UnitSystem::None => &NoUnits,
        };
        let set = &self.varying;
        let varying = |name: &str| set.contains(name);
        // Indices such as `x[N]` may use parameters; loop variables are already numbers.
        let index = |name: &str| model.parameter(name).map(|p| p.value);
        let scope = Scope {
            units,
            index: &index,
            time_varying: &varying,
        };
        match self.pool.lower(&e.ast, &scope) {
            Ok(x) if self.profiles.is_empty() => x,
            Ok(x) => self.pool.substitute(x, &self.profiles),
            Err(d) => {
                self.problems.extend(d.0.into_iter().map(|d| e.locate(d)));
                self.pool.num(0.0)
            }
        }
    }

    /// The time derivative of `e`.
    pub fn dt(&mut self, e: Expr) -> Expr {
        let set = &self.varying;
        self.pool.dt(e, &|name| set.contains(name))
    }
}

thread_local! {
    static DERIVATIONS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// How many times [`derive()`] has run on the calling thread: derivation is the expensive step,
/// and a pipeline (a command, a sweep, a session of the facade) should do it once per model;
/// tests hold them to that.
pub fn derivations_on_this_thread() -> u64 {
    DERIVATIONS.with(std::cell::Cell::get)
}

/// Derives the equations of motion of a validated model.
pub fn derive(model: &Model) -> Result<Equations, Diagnostics> {
    DERIVATIONS.with(|d| d.set(d.get() + 1));
    let mut low = Lowering::new(model);
    let (residuals, formulation, energies) = if !model.equations.is_empty() {
        (from_equations(&mut low), Formulation::Equations, None)
    } else if model.matrices.is_some() {
        (from_matrices(&mut low), Formulation::Matrices, None)
    } else {
        let energies = component::energies(&mut low);
        let residuals = euler_lagrange(&mut low, &energies);
        let component::Energies {
            kinetic,
            potential,
            dissipation,
            ..
        } = energies;
        (
            residuals,
            Formulation::Lagrange,
            Some([kinetic, potential, dissipation]),
        )
    };
    // Tables of the motion are in the equations already (substituted); the rest are inputs.
    let inputs: Vec<&sulky_model::Input> = model
        .inputs
        .iter()
        .filter(|i| !Lowering::is_profile(i))
        .collect();
    let input_definitions: Vec<Expr> = inputs.iter().map(|i| low.input(i)).collect();
    if !low.problems.is_empty() {
        return Err(Diagnostics(low.problems));
    }
    Ok(Equations {
        pool: low.pool,
        coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
        inputs: inputs.iter().map(|i| i.name.clone()).collect(),
        input_definitions,
        parameters: model
            .parameters
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect(),
        parameter_definitions: sulky_model::ParameterDefinitions::of(model),
        pinned: Vec::new(),
        initial: model
            .coordinates
            .iter()
            .map(|c| (c.initial, c.rate))
            .collect(),
        residuals,
        formulation,
        energies,
    })
}

/// d/dt(∂T/∂q') − ∂T/∂q + ∂V/∂q + ∂D/∂q' − Q for every coordinate.
fn euler_lagrange(low: &mut Lowering, e: &Energies) -> Vec<Expr> {
    let n = low.model.coordinates.len();
    let index = coordinate_index(low);
    let mut terms: Vec<Vec<Expr>> = vec![Vec::new(); n];
    for (i, term) in euler_lagrange_terms(low, e, &index) {
        terms[i].push(term);
    }
    terms.into_iter().map(|t| low.pool.add(t)).collect()
}

/// Each coordinate's leaves `q` and `q'`, mapped to (coordinate index, order).
pub(crate) fn coordinate_index(low: &mut Lowering) -> FastMap<Leaf, (usize, u8)> {
    let mut index = FastMap::default();
    for (i, c) in low.model.coordinates.iter().enumerate() {
        index.insert(low.pool.sym_leaf(&c.name, 0), (i, 0));
        index.insert(low.pool.sym_leaf(&c.name, 1), (i, 1));
    }
    index
}

/// The terms of the Euler–Lagrange residuals of some energies, as (coordinate, term) pairs;
/// the residual of coordinate i is the sum of its terms.
///
/// Each energy term is differentiated only with respect to the coordinates it contains, so a
/// chain of N springs costs O(N), not O(N²): the terms of one spring touch two coordinates.
pub(crate) fn euler_lagrange_terms(
    low: &mut Lowering,
    e: &Energies,
    index: &FastMap<Leaf, (usize, u8)>,
) -> Vec<(usize, Expr)> {
    let mut out = Vec::new();
    let groups = [
        (&e.kinetic, Energy::Kinetic),
        (&e.potential, Energy::Potential),
        (&e.dissipation, Energy::Dissipation),
    ];
    for (list, kind) in groups {
        for &term in list {
            for leaf in low.pool.leaves(&[term]) {
                let Some(&(i, order)) = index.get(&leaf) else {
                    continue;
                };
                let d = low.pool.diff(term, leaf);
                let contribution = match (kind, order) {
                    (Energy::Kinetic, 1) => low.dt(d),
                    (Energy::Kinetic, _) => low.pool.neg(d),
                    (Energy::Potential, 0) | (Energy::Dissipation, 1) => d,
                    _ => continue,
                };
                out.push((i, contribution));
            }
        }
    }
    for (i, forces) in e.forces.iter().enumerate() {
        for &f in forces {
            let minus = low.pool.neg(f);
            out.push((i, minus));
        }
    }
    out
}

#[derive(Clone, Copy)]
enum Energy {
    Kinetic,
    Potential,
    Dissipation,
}

/// `lhs - rhs` for each hand-derived equation (already in coordinate order).
fn from_equations(low: &mut Lowering) -> Vec<Expr> {
    let model = low.model;
    model
        .equations
        .iter()
        .map(|eq| {
            let (l, r) = (low.expr(&eq.lhs), low.expr(&eq.rhs));
            low.pool.sub(l, r)
        })
        .collect()
}

/// `M q'' + C q' + K q - F`, row by row.
fn from_matrices(low: &mut Lowering) -> Vec<Expr> {
    let model = low.model;
    let Some(m) = &model.matrices else {
        return Vec::new();
    };
    let n = model.coordinates.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut terms = Vec::new();
        for (matrix, order) in [(&m.m, 2u8), (&m.c, 1), (&m.k, 0)] {
            let Some(row) = matrix.get(i) else { continue };
            for (j, entry) in row.iter().enumerate() {
                let Some(c) = model.coordinates.get(j) else {
                    continue;
                };
                let coefficient = low.expr(entry);
                let q = low.pool.sym(&c.name, order);
                terms.push(low.pool.mul([coefficient, q]));
            }
        }
        if let Some(f) = m.f.get(i) {
            let f = low.expr(f);
            terms.push(low.pool.neg(f));
        }
        out.push(low.pool.add(terms));
    }
    out
}
