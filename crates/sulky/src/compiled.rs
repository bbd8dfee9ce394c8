//! [`Model`]: a model file loaded, validated and derived once, whose parameters are numbers to
//! change. Every analysis reads the same derived equations: changing a parameter re-evaluates
//! numbers (the parameters are inputs of the compiled equations) and never re-derives.

use std::ops::ControlFlow;
use std::path::Path;
use std::sync::{Mutex, MutexGuard, PoisonError};

use sulky_mech::{Assembled, Equations, NumericMatrix, OperatingPoint, derive};
use sulky_modal::{FrfSolver, System};
use sulky_system::Mechanical;

use crate::error::{Error, Result};
use crate::results::{Matrices, Mck, Modes, Simulation, SparseMatrices, sparse};
use crate::studies::{OptimizeOptions, Sweep, SweepGrid, SweepOptions};
use crate::{Comparison, Complex64, Equilibrium, ModalOptions, Optimum, SimulateOptions};

/// A model: the validated file and its equations of motion, derived once.
///
/// Parameters are SI numbers that can be changed ([`Model::with_parameter`]); the parameters
/// the file defines from them (`c: 2*zeta*sqrt(k*m)`) follow. The initial state is the
/// file's, evaluated when it was loaded; [`Model::with_initial`] moves it.
///
/// A nonlinear model's [`matrices`](Model::matrices), [`modes`](Model::modes) and
/// [`frf`](Model::frf) are those of its linearisation about the static equilibrium where one
/// is found, and about the initial state otherwise (the result says which).
///
/// The methods take `&self` and may be called from several threads; calls on one model take
/// turns (the derived equations grow a cache as they are read).
pub struct Model {
    file: sulky_model::Model,
    state: Mutex<State>,
}

/// What the analyses share and update.
struct State {
    equations: Equations,
    assembled: Assembled,
    /// The equations compiled for simulation: made by the first simulation, updated in place
    /// when a parameter changes.
    compiled: Option<Mechanical>,
}

impl Clone for Model {
    fn clone(&self) -> Model {
        let st = self.lock();
        Model {
            file: self.file.clone(),
            state: Mutex::new(State {
                equations: st.equations.clone(),
                assembled: st.assembled.clone(),
                compiled: st.compiled.clone(),
            }),
        }
    }
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.file.name)
            .field("coordinates", &self.coordinates())
            .field("parameters", &self.parameters())
            .finish()
    }
}

impl Model {
    /// Reads, validates and derives a model from YAML text. Diagnostics point into the text
    /// under the name `<string>`.
    pub fn from_yaml_str(text: &str) -> Result<Model> {
        Model::from_yaml_named(text, "<string>")
    }

    /// [`Model::from_yaml_str`] with the name diagnostics give the text (a file name).
    pub fn from_yaml_named(text: &str, name: &str) -> Result<Model> {
        Model::from_file(sulky_model::load_str(text, name, &[])?)
    }

    /// Reads, validates and derives the model file at `path` (at most
    /// [`sulky_model::MAX_MODEL_BYTES`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Model> {
        Model::from_file(sulky_model::load_file(path.as_ref(), &[])?)
    }

    /// Derives the equations of an already validated file (see [`crate::model`] for loading
    /// with `--set`-style overrides of parameter expressions).
    pub fn from_file(file: sulky_model::Model) -> Result<Model> {
        let mut equations = derive(&file).map_err(|diagnostics| {
            Error::Derive(sulky_model::LoadError {
                source: file.source.clone(),
                diagnostics,
            })
        })?;
        let assembled = equations.assemble();
        Ok(Model {
            file,
            state: Mutex::new(State {
                equations,
                assembled,
                compiled: None,
            }),
        })
    }

    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic inside an analysis leaves nothing half-written that later calls read.
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The validated file: components, coordinates, parameters with their units and spans.
    pub fn file(&self) -> &sulky_model::Model {
        &self.file
    }

    /// The model's name (`name:`, or the file's).
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// The warnings found when the file was validated, each rendered with its location.
    pub fn warnings(&self) -> Vec<String> {
        let w = &self.file.warnings;
        w.iter().map(|d| self.file.source.render_one(d)).collect()
    }

    /// The generalised coordinates, in the order of every matrix and state.
    pub fn coordinates(&self) -> Vec<String> {
        self.lock().equations.coordinates.clone()
    }

    /// The inputs (prescribed motions and forces), by name.
    pub fn inputs(&self) -> Vec<String> {
        self.lock().equations.inputs.clone()
    }

    /// Every parameter and its current SI value, in the file's dependency order.
    pub fn parameters(&self) -> Vec<(String, f64)> {
        self.lock().equations.parameters.clone()
    }

    /// The current SI value of parameter `name`.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.lock().equations.parameter(name)
    }

    /// The model with parameter `name` set to `value` (SI); the parameters defined from it
    /// follow, and a parameter set by name keeps its value from then on (in simulations and
    /// sweeps too: a swept parameter it was defined from no longer moves it). Nothing is
    /// derived again. An unknown name, a value that is not finite, or a derived parameter that cannot
    /// be computed with it is an [`Error::Parameter`].
    pub fn with_parameter(mut self, name: &str, value: f64) -> Result<Model> {
        self.set_parameters(&[(name, value)])?;
        Ok(self)
    }

    /// Sets one parameter in place ([`Model::with_parameter`]).
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<()> {
        self.set_parameters(&[(name, value)])
    }

    /// Sets several parameters at once: what follows from them is computed once, from all of
    /// the new values. On an error nothing changes.
    pub fn set_parameters(&mut self, values: &[(&str, f64)]) -> Result<()> {
        let st = self.state.get_mut().unwrap_or_else(PoisonError::into_inner);
        let mut current: Vec<f64> = st.equations.parameters.iter().map(|p| p.1).collect();
        let mut pinned = st.equations.pinned.clone();
        st.equations
            .parameter_definitions
            .set(&mut current, &mut pinned, values)
            .map_err(Error::Parameter)?;
        if let Some(mech) = &mut st.compiled {
            mech.set_parameters(values).map_err(Error::Compile)?;
        }
        for (p, v) in st.equations.parameters.iter_mut().zip(current) {
            p.1 = v;
        }
        st.equations.pinned = pinned;
        Ok(())
    }

    /// The model starting from other initial values: `(coordinate, value, rate)` in SI, the
    /// coordinates not named keeping theirs.
    pub fn with_initial(mut self, values: &[(&str, f64, f64)]) -> Result<Model> {
        let st = self.state.get_mut().unwrap_or_else(PoisonError::into_inner);
        let mut initial = st.equations.initial.clone();
        for &(name, q, v) in values {
            let Some(i) = st.equations.coordinates.iter().position(|c| c == name) else {
                return Err(Error::Name(format!(
                    "`{name}` is not a coordinate; the coordinates are {}",
                    st.equations.coordinates.join(", ")
                )));
            };
            if !(q.is_finite() && v.is_finite()) {
                return Err(Error::Name(format!(
                    "the initial state of `{name}` must be finite, not {q} and rate {v}"
                )));
            }
            initial[i] = (q, v);
        }
        st.equations.initial = initial;
        // The compiled form keeps the state it was made with: it is made again when needed.
        st.compiled = None;
        Ok(self)
    }

    /// The equations of motion as text, one per coordinate, collected as M, C and K are (each
    /// acceleration with its coefficient first), as `sulky eom` prints them.
    pub fn equations(&self) -> Vec<String> {
        let mut guard = self.lock();
        let st = &mut *guard;
        st.equations.collected_texts(&st.assembled)
    }

    /// The linear system the analyses use: the model's own M, C, K when it is linear, its
    /// linearisation otherwise.
    fn system(st: &mut State, file: &sulky_model::Model) -> Result<System> {
        Ok(System::from_equations_at(
            file,
            &mut st.equations,
            &st.assembled,
            &OperatingPoint::Default,
        )?)
    }

    /// Numeric M, C and K at the current parameters, dense (of the linearisation, for a
    /// nonlinear model; [`Matrices::linearised_at`] says about which point). Three dense n×n
    /// matrices must fit in [`sulky_ode::MEMORY_BUDGET`] (1 GiB, about 6,600 coordinates);
    /// above it this is an [`Error::TooLarge`] and [`Model::sparse_matrices`] gives them.
    pub fn matrices(&self) -> Result<Matrices> {
        let n = self.lock().equations.coordinates.len() as u64;
        let bytes = 3 * 8 * n * n;
        if bytes > sulky_ode::MEMORY_BUDGET {
            return Err(Error::TooLarge(format!(
                "dense M, C and K of {n} coordinates take {} MiB, above the {} MiB budget: use `sparse_matrices`",
                bytes >> 20,
                sulky_ode::MEMORY_BUDGET >> 20
            )));
        }
        let mut st = self.lock();
        Ok(Mck::of(
            &Model::system(&mut st, &self.file)?,
            NumericMatrix::dense,
        ))
    }

    /// Numeric M, C and K as sparse matrices (compressed columns), for a model of any size.
    pub fn sparse_matrices(&self) -> Result<SparseMatrices> {
        let mut st = self.lock();
        Ok(Mck::of(&Model::system(&mut st, &self.file)?, sparse))
    }

    /// Modes and stability with the default settings, with the diagnosis of anything unstable.
    pub fn modes(&self) -> Result<Modes> {
        self.modes_with(&ModalOptions::default())
    }

    /// [`Model::modes`] with other settings (tolerances, the sparse analysis of large models).
    pub fn modes_with(&self, options: &ModalOptions) -> Result<Modes> {
        let mut st = self.lock();
        let system = Model::system(&mut st, &self.file)?;
        Ok(Modes::new(sulky_modal::Report::of_model(
            &self.file, &system, options,
        )?))
    }

    /// The static equilibrium, searched from the initial positions: where each coordinate rests
    /// with t and the inputs at 0, or why there is none.
    pub fn equilibrium(&self) -> Result<Equilibrium> {
        Ok(self.lock().equations.equilibrium(&[])?)
    }

    /// Simulates from the initial state. The first simulation compiles the equations; later
    /// ones, after parameter changes too, reuse them.
    pub fn simulate(&self, options: &SimulateOptions) -> Result<Simulation> {
        options.validate()?;
        let mut guard = self.lock();
        let st = &mut *guard;
        if st.compiled.is_none() {
            // The compiled form takes the current values and the pinned parameters with them.
            let mech = Mechanical::new(&mut st.equations).map_err(Error::Compile)?;
            st.compiled = Some(mech);
        }
        // Invariant: the branch above filled `compiled` when it was empty.
        let mech = st.compiled.as_mut().expect("compiled above");
        let sim = sulky_ode::simulate(mech, options, &mut |_| {})?;
        Ok(Simulation::of(sim))
    }

    /// The frequency response from `input` to `output` at each angular frequency of `omegas`
    /// (rad/s): one complex value per frequency, per unit input amplitude. The output is a
    /// coordinate, its rate `x'` or acceleration `x''`, or a quantity such as `force(NAME)`
    /// or an expression of them and the input.
    pub fn frf(&self, input: &str, output: &str, omegas: &[f64]) -> Result<Vec<Complex64>> {
        if let Some(w) = omegas.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(Error::Name(format!(
                "the angular frequencies must be finite and not negative, not {w}"
            )));
        }
        let mut guard = self.lock();
        let st = &mut *guard;
        let system = Model::system(st, &self.file)?;
        let mut solver =
            FrfSolver::for_output(&system, &self.file, &mut st.equations, input, output)?;
        let mut values = Vec::with_capacity(omegas.len());
        for &w in omegas {
            values.push(solver.response(w)?);
        }
        Ok(values)
    }

    /// Evaluates metrics over a grid of parameter values: `vary` as `sulky sweep --vary`
    /// writes them (`k=linspace(20, 80, 7)`, `c=[10, 20]`, `m=logspace(0, 2, 5)`, with units
    /// or in the parameter's written unit), `metrics` such as `amplitude(theta)` or
    /// `peak(abs(theta))`. Cases run in parallel and the result is the same on any number of
    /// threads.
    pub fn sweep(&self, vary: &[&str], metrics: &[&str], options: &SweepOptions) -> Result<Sweep> {
        let grid = self.grid(vary)?;
        self.sweep_grid(&grid, metrics, options, &mut |_, _| {
            ControlFlow::Continue(())
        })
    }

    /// The cases of the ranges `vary` (written as for [`Model::sweep`]), made and counted
    /// before anything is evaluated.
    pub fn grid(&self, vary: &[&str]) -> Result<SweepGrid> {
        crate::studies::grid(&self.file, &self.lock().equations, vary)
    }

    /// The cases of parameter values given as SI numbers, `(name, values)`: every
    /// combination, the last parameter varying fastest.
    pub fn grid_of_values(&self, vary: &[(&str, &[f64])]) -> Result<SweepGrid> {
        crate::studies::grid_of_values(&self.lock().equations, vary)
    }

    /// Evaluates `metrics` at every case of `grid`. Between blocks of cases (about every half
    /// second, on the calling thread) `progress` is told how many cases are done and how many
    /// there are; returning [`ControlFlow::Break`] stops the sweep with
    /// [`Error::Interrupted`].
    pub fn sweep_grid(
        &self,
        grid: &SweepGrid,
        metrics: &[&str],
        options: &SweepOptions,
        progress: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
    ) -> Result<Sweep> {
        let equations = self.lock().equations.clone();
        crate::studies::sweep(&self.file, equations, grid, metrics, options, progress)
    }

    /// Minimises one metric over the box `vary` (`k=20..80` as `sulky optimize --vary`
    /// writes them, with units or in the parameter's written unit): a grid, then Nelder–Mead
    /// from its best points.
    pub fn minimize(
        &self,
        vary: &[&str],
        objective: &str,
        options: &OptimizeOptions,
    ) -> Result<Optimum> {
        let bounds = crate::studies::bounds_of_text(&self.file, vary)?;
        let equations = self.lock().equations.clone();
        crate::studies::minimize(&self.file, equations, bounds, objective, options)
    }

    /// [`Model::minimize`] over a box given in SI numbers, `(name, low, high)`.
    pub fn minimize_si(
        &self,
        vary: &[(&str, f64, f64)],
        objective: &str,
        options: &OptimizeOptions,
    ) -> Result<Optimum> {
        let bounds = crate::studies::bounds_of_values(vary)?;
        let equations = self.lock().equations.clone();
        crate::studies::minimize(&self.file, equations, bounds, objective, options)
    }

    /// Compares this model's equations with `other`'s by their accelerations at random states,
    /// naming every term that differs (or, when a mass matrix is singular, row by row).
    pub fn compare(&self, other: &Model) -> Result<Comparison> {
        // Each model is locked in turn: the comparison works on copies, so comparing a model
        // with itself cannot deadlock.
        let mut a = self.lock().equations.clone();
        let mut b = other.lock().equations.clone();
        Ok(sulky_mech::compare(&mut a, &mut b)?)
    }
}
