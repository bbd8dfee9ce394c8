//! What the analyses of a [`Model`](crate::Model) return: [`Matrices`], [`Modes`],
//! [`Simulation`].

use faer::Mat;
use faer::sparse::{SparseColMat, Triplet};
use sulky_mech::NumericMatrix;
use sulky_modal::{Origin, Report, System};

use crate::Complex64;

/// Numeric M, C and K in coordinate order, M q'' + C q' + K q = F, as matrices of type `T`:
/// [`Matrices`] (dense) or [`SparseMatrices`].
#[derive(Clone, Debug)]
pub struct Mck<T> {
    /// The coordinates: row and column `i` belong to `coordinates[i]`.
    pub coordinates: Vec<String>,
    /// The mass matrix.
    pub m: T,
    /// The damping matrix.
    pub c: T,
    /// The stiffness matrix.
    pub k: T,
    /// For a nonlinear model, the point it was linearised about: `(coordinate, value, rate)`
    /// in SI; `None` for a linear model, whose matrices are its own.
    pub linearised_at: Option<Vec<(String, f64, f64)>>,
    /// Remarks on how the matrices were obtained (the operating point and why it was chosen).
    pub notes: Vec<String>,
}

/// Dense M, C and K ([`Model::matrices`](crate::Model::matrices)).
pub type Matrices = Mck<Mat<f64>>;

/// Sparse M, C and K, compressed columns, for models too large to hold densely
/// ([`Model::sparse_matrices`](crate::Model::sparse_matrices)).
pub type SparseMatrices = Mck<SparseColMat<usize, f64>>;

impl<T> Mck<T> {
    pub(crate) fn of(system: &System, convert: fn(&NumericMatrix) -> T) -> Mck<T> {
        let linearised_at = match &system.origin {
            Origin::Linearised { at, .. } => Some(at.clone()),
            _ => None,
        };
        Mck {
            coordinates: system.coordinates.clone(),
            m: convert(&system.matrices.m),
            c: convert(&system.matrices.c),
            k: convert(&system.matrices.k),
            linearised_at,
            notes: system.notes.clone(),
        }
    }
}

pub(crate) fn sparse(m: &NumericMatrix) -> SparseColMat<usize, f64> {
    let entries: Vec<Triplet<usize, usize, f64>> = m
        .rows
        .iter()
        .enumerate()
        .flat_map(|(i, row)| row.iter().map(move |&(j, v)| Triplet::new(i, j, v)))
        .collect();
    // Indices come from an n×n matrix, each entry once: the pattern is always valid.
    SparseColMat::try_new_from_triplets(m.n, m.n, &entries).expect("a valid n×n pattern")
}

/// Modes and stability: every eigenvalue with its class, the modes with their frequencies,
/// damping and shapes, and the diagnosis of what makes a mode unstable or undamped.
#[derive(Clone, Debug)]
pub struct Modes {
    report: Report,
}

impl Modes {
    pub(crate) fn new(report: Report) -> Modes {
        Modes { report }
    }

    /// Every finite eigenvalue λ (1/s), conjugates included, rigid-body modes first, then by
    /// natural frequency.
    pub fn eigenvalues(&self) -> Vec<Complex64> {
        let a = &self.report.analysis;
        a.eigenvalues.iter().filter_map(|e| e.value).collect()
    }

    /// The natural frequency of each oscillating mode in Hz (|λ|/2π), lowest first; rigid-body
    /// modes (0 Hz) and modes that do not oscillate are left out.
    pub fn freq_hz(&self) -> Vec<f64> {
        let modes = &self.report.analysis.modes;
        let oscillating = modes
            .iter()
            .filter(|m| m.class != sulky_modal::Class::RigidBody);
        oscillating.filter_map(|m| m.freq_hz()).collect()
    }

    /// Whether no mode grows.
    pub fn stable(&self) -> bool {
        self.report.analysis.stable()
    }

    /// The modes one by one (class, eigenvalue, frequency, damping ratio, shape).
    pub fn modes(&self) -> &[sulky_modal::Mode] {
        &self.report.analysis.modes
    }

    /// What makes each unstable or undamped mode so, naming components and parameters.
    pub fn diagnosis(&self) -> &[sulky_modal::Diagnosis] {
        &self.report.diagnosis
    }

    /// The full analysis (method, tolerances, notes).
    pub fn analysis(&self) -> &sulky_modal::Analysis {
        &self.report.analysis
    }

    /// The report `sulky modes` prints: the verdict, a table of the modes and the diagnosis.
    pub fn to_text(&self) -> String {
        self.report.to_text(None)
    }
}

/// A simulated trajectory: the time column and, per coordinate `x`, the columns `x` and its
/// rate `x'`, on the output grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    time: Vec<f64>,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    /// The method that ran (`dopri5`, `exact`, ...).
    pub method: &'static str,
    /// Steps, evaluations, factorisations.
    pub stats: sulky_ode::Stats,
    /// What was chosen and what happened, as sentences.
    pub notes: Vec<String>,
}

impl Simulation {
    pub(crate) fn of(sim: sulky_ode::Simulation) -> Simulation {
        let names: Vec<String> = sim.header().into_iter().skip(1).collect();
        let columns = (0..names.len()).map(|i| sim.series(i)).collect();
        Simulation {
            time: sim.t,
            names,
            columns,
            method: sim.method,
            stats: sim.stats,
            notes: sim.notes,
        }
    }

    /// The output times (s).
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// The column names: every coordinate, then every rate (`theta'`).
    pub fn columns(&self) -> &[String] {
        &self.names
    }

    /// The values of column `name` (a coordinate, or its rate `x'`) at each output time.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name.trim())?;
        Some(&self.columns[i])
    }

    /// The time column and the named columns, moved out (for handing the vectors on without
    /// copying them).
    pub fn into_columns(self) -> (Vec<f64>, Vec<(String, Vec<f64>)>) {
        (
            self.time,
            self.names.into_iter().zip(self.columns).collect(),
        )
    }
}
