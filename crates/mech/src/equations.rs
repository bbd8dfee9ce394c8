//! The derived equations of motion.

use sulky_expr::{Expr, Leaf, Pool};

/// How a model's equations were obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Euler–Lagrange from the energies of components and `lagrangian:`.
    Lagrange,
    /// Hand-derived `equations:`.
    Equations,
    /// `matrices:` given directly.
    Matrices,
}

/// Equations of motion in residual form, `residuals[i] = 0` for coordinate `i`.
#[derive(Clone, Debug)]
pub struct Equations {
    /// The pool holding every expression below.
    pub pool: Pool,
    /// Coordinate names, in order (rows of every matrix).
    pub coordinates: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Each input's definition, a function of `t` and the parameters (same order as `inputs`).
    pub input_definitions: Vec<Expr>,
    /// Parameter names and SI values, in dependency order.
    pub parameters: Vec<(String, f64)>,
    /// How the parameters follow from one another (same order as `parameters`).
    pub parameter_definitions: sulky_model::ParameterDefinitions,
    /// Parameters set by name since loading (indices into `parameters`): their definitions no
    /// longer apply, so changing what they were defined from leaves them alone. Everything
    /// built from these equations (the compiled simulation form, a sweep) keeps them so.
    pub pinned: Vec<usize>,
    /// Initial value and rate of each coordinate (SI), the default operating point.
    pub initial: Vec<(f64, f64)>,
    /// One residual per coordinate.
    pub residuals: Vec<Expr>,
    /// How they were obtained.
    pub formulation: Formulation,
    /// The terms of the kinetic, potential and dissipation energies (Lagrange formulation
    /// only). Each sum is built when asked for ([`Equations::energy_sum`]): a chain's energies
    /// are sums of N terms, and sorting them into canonical form cost more than deriving.
    pub energies: Option<[Vec<Expr>; 3]>,
}

impl Equations {
    /// The kinetic (`which` = 0), potential (1) or dissipation (2) energy as one expression,
    /// or `None` when the equations were not derived from energies.
    pub fn energy_sum(&mut self, which: usize) -> Option<Expr> {
        let terms = self.energies.as_ref()?.get(which)?.clone();
        Some(self.pool.add(terms))
    }

    /// The leaves `q`, `q'` or `q''` (`order` 0, 1, 2) of every coordinate, in order.
    pub fn coordinate_leaves(&mut self, order: u8) -> Vec<Leaf> {
        let pool = &mut self.pool;
        self.coordinates
            .iter()
            .map(|c| pool.sym_leaf(c, order))
            .collect()
    }

    /// The leaves `u`, `u'` or `u''` of every input.
    pub fn input_leaves(&mut self, order: u8) -> Vec<Leaf> {
        let pool = &mut self.pool;
        self.inputs
            .iter()
            .map(|c| pool.sym_leaf(c, order))
            .collect()
    }

    /// The residual of coordinate `i` as text, `... = 0`.
    pub fn residual_text(&self, i: usize) -> String {
        format!("{} = 0", self.pool.to_text(self.residuals[i]))
    }

    /// The value of parameter `name`.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, v)| v)
    }
}
