//! Steady-state response to harmonic inputs: H(iω) = (K − ω²M + iωC)⁻¹.
//!
//! An input u = U·e^(iωt) loads the model with F = (B₀ + iωB₁ − ω²B₂)·U, where B_k = ∂F/∂u⁽ᵏ⁾
//! are the input columns from `sulky_mech` (a base motion through a spring and a damper enters
//! as k·u + c·u'; a force as 1·u). The response of coordinate y is the y-th entry of
//! (K − ω²M + iωC)⁻¹ F, times (iω)ᵏ for its k-th rate: a transmissibility when u and y are both
//! displacements, a receptance (displacement per force) when u is a force.
//!
//! [`FrfSolver`] allocates the complex matrix, the right-hand side and the solver's workspace
//! once ([`sulky_system::linalg::complex::ComplexLu`], the solver the sweeps use too); each
//! frequency is one LU factorisation with partial pivoting and one solve in that workspace,
//! with no allocation. A pivot that vanishes against the size of K − ω²M + iωC before
//! cancellation (an undamped resonance hit exactly, or a rigid-body mode at 0 Hz) is an error
//! naming the frequency, never a NaN.
//!
//! Above [`SPARSE_ABOVE`] coordinates the matrix is not stored densely, so a chain of 100,000
//! beads costs memory and time in proportion to its length, not its square. Where the union of
//! M's, C's and K's patterns lies within a band at most [`BAND_WIDEST`] wide (lower plus upper
//! bandwidth; a chain's is 2), it is solved in band storage ([`BandDynamic`],
//! [`sulky_system::linalg::band::ComplexBand`]): Gaussian elimination with partial pivoting, the
//! dense path's pivot test with the band's width for n, tens of operations per coordinate.
//! Otherwise it is sparse ([`SparseDynamic`]): the pattern analysed once (faer's symbolic LU),
//! then per frequency the values written in place and a numeric LU and a solve in one reused
//! factor and workspace. Either allocates nothing per frequency.

use faer::{Par, c64};
use sulky_system::linalg::band::ComplexBand;
use sulky_system::linalg::complex::{ComplexLu, column_major, dynamic_scale};

use sulky_mech::Equations;
use sulky_model::Model;

use crate::error::ModalError;
use crate::system::System;

/// A frequency grid in Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The first frequency (Hz, ≥ 0; > 0 for a logarithmic grid).
    pub from_hz: f64,
    /// The last frequency (Hz).
    pub to_hz: f64,
    /// How many frequencies (≥ 2, or 1 when `from_hz == to_hz`).
    pub points: usize,
    /// Logarithmic (equal ratios) or linear spacing.
    pub logarithmic: bool,
}

impl Default for Grid {
    /// 0.1 Hz to 100 Hz, 500 points, logarithmic.
    fn default() -> Self {
        Grid {
            from_hz: 0.1,
            to_hz: 100.0,
            points: 500,
            logarithmic: true,
        }
    }
}

impl Grid {
    /// Checks the range and the count.
    pub fn validate(&self) -> Result<(), ModalError> {
        let bad = |why: String| Err(ModalError::Settings(why));
        if !(self.from_hz.is_finite() && self.to_hz.is_finite()) {
            return bad("the frequencies must be finite numbers".into());
        }
        if self.from_hz < 0.0 || self.to_hz < self.from_hz {
            return bad(format!(
                "the range must satisfy 0 ≤ from ≤ to, not from = {} Hz, to = {} Hz",
                self.from_hz, self.to_hz
            ));
        }
        if self.logarithmic && self.from_hz <= 0.0 {
            return bad("a logarithmic grid starts above 0 Hz (a linear one, `logarithmic` false, may start at 0)".into());
        }
        if self.points == 0 || (self.points == 1 && self.from_hz < self.to_hz) {
            return bad("the grid needs at least 2 points (or 1 when from = to)".into());
        }
        if self.points > 10_000_000 {
            return bad(format!(
                "{} points is too many (at most 10,000,000)",
                self.points
            ));
        }
        Ok(())
    }

    /// The frequencies in Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        if self.points == 1 {
            return vec![self.from_hz];
        }
        let last = (self.points - 1) as f64;
        (0..self.points)
            .map(|i| {
                let t = i as f64 / last;
                if i + 1 == self.points {
                    self.to_hz
                } else if self.logarithmic {
                    self.from_hz * (self.to_hz / self.from_hz).powf(t)
                } else {
                    self.from_hz + (self.to_hz - self.from_hz) * t
                }
            })
            .collect()
    }
}

/// A frequency response: one complex value per frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyResponse {
    /// The input's name.
    pub input: String,
    /// The output: a coordinate, `x'` for its velocity or `x''` for its acceleration.
    pub output: String,
    /// The frequencies in Hz.
    pub freq_hz: Vec<f64>,
    /// The response per unit input amplitude at each frequency.
    pub values: Vec<c64>,
}

impl FrequencyResponse {
    /// |H| at each frequency.
    pub fn magnitude(&self) -> Vec<f64> {
        self.values.iter().map(|z| z.norm()).collect()
    }

    /// The phase of H in degrees, in (−180, 180].
    pub fn phase_deg(&self) -> Vec<f64> {
        self.values.iter().map(|z| z.arg().to_degrees()).collect()
    }

    /// CSV with the columns `freq_hz,magnitude,phase_deg,re,im`.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(64 * self.values.len() + 40);
        out.push_str("freq_hz,magnitude,phase_deg,re,im\n");
        for (f, z) in self.freq_hz.iter().zip(&self.values) {
            for (k, v) in [*f, z.norm(), z.arg().to_degrees(), z.re, z.im]
                .into_iter()
                .enumerate()
            {
                if k > 0 {
                    out.push(',');
                }
                let _ = sulky_expr::write_shortest(&mut out, v);
            }
            out.push('\n');
        }
        out
    }
}

/// An output that is a linear combination of the coordinates, their rates and accelerations
/// and the input itself, such as a spring's force k·(x − u):
/// y = Σ_i (w₀ᵢ + iω w₁ᵢ − ω² w₂ᵢ) Xᵢ + (d₀ + iω d₁ − ω² d₂) U.
#[derive(Clone, Debug, PartialEq)]
pub struct Combination {
    /// Weights of q, q', q'' (one entry per coordinate each).
    pub weights: [Vec<f64>; 3],
    /// Weights of u, u', u''.
    pub direct: [f64; 3],
}

/// The most coordinates whose dynamic stiffness is solved densely; above, in a band or sparsely.
pub const SPARSE_ABOVE: usize = 500;

/// The widest band (lower plus upper bandwidth) above [`SPARSE_ABOVE`] coordinates that is
/// solved in band storage: its elimination costs up to p·(p + q) ≤ 64 complex multiply-adds a
/// column, about what faer's sparse LU spends on a tridiagonal one; wider, the sparse LU, which
/// follows the actual fill, is the better bet.
pub const BAND_WIDEST: usize = 16;

/// K − ω²M + iωC in dense storage, with its LU workspace.
struct DenseDynamic {
    /// M, C, K column-major (the solver's layout), copied once.
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    /// K − ω²M + iωC (column-major).
    z: Vec<c64>,
    lu: ComplexLu,
}

/// K − ω²M + iωC in compressed columns over the union of the three patterns: M's, C's and
/// K's values aligned with its entries, the pattern's LU analysis, done once, and the numeric
/// factor and workspace that every frequency reuses, so that a frequency allocates nothing.
struct SparseDynamic {
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    z: faer::sparse::SparseColMat<usize, c64>,
    symbolic: faer::sparse::linalg::lu::SymbolicLu<usize>,
    numeric: faer::sparse::linalg::lu::NumericLu<usize, c64>,
    buffer: faer::dyn_stack::MemBuffer,
}

/// An entry of K − ω²M + iωC's pattern: its row, column and (K, M, C) values.
type Entry = (usize, usize, [f64; 3]);

/// The union of K's, M's and C's patterns, row by row, each entry once with its three values.
fn merged_entries(system: &System) -> Vec<Entry> {
    let matrices = &system.matrices;
    let mut entries: Vec<Entry> = Vec::new();
    let mut row: Vec<(usize, usize, f64)> = Vec::new();
    for i in 0..system.len() {
        row.clear();
        for (which, a) in [&matrices.k, &matrices.m, &matrices.c]
            .into_iter()
            .enumerate()
        {
            row.extend(a.rows[i].iter().map(|&(j, v)| (j, which, v)));
        }
        row.sort_unstable_by_key(|&(j, which, _)| (j, which));
        for &(j, which, v) in &row {
            match entries.last_mut() {
                Some((r, c, values)) if *r == i && *c == j => values[which] += v,
                _ => {
                    let mut values = [0.0; 3];
                    values[which] = v;
                    entries.push((i, j, values));
                }
            }
        }
    }
    entries
}

/// K − ω²M + iωC in band storage: M's, C's and K's values per entry of the pattern, where each
/// is stored, and the band solver.
struct BandDynamic {
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    at: Vec<usize>,
    band: ComplexBand,
}

impl BandDynamic {
    /// The band solver for `entries` of an n×n matrix, where their bandwidths add up to at
    /// most [`BAND_WIDEST`]; `None` otherwise.
    fn new(n: usize, entries: &[Entry]) -> Option<BandDynamic> {
        let lower = entries.iter().map(|&(i, j, _)| i.saturating_sub(j)).max()?;
        let upper = entries.iter().map(|&(i, j, _)| j.saturating_sub(i)).max()?;
        if lower + upper > BAND_WIDEST {
            return None;
        }
        let band = ComplexBand::new(n, lower, upper);
        let at = entries
            .iter()
            .map(|&(i, j, _)| band.index(i, j))
            .collect::<Option<Vec<usize>>>()?;
        let value = |w: usize| entries.iter().map(|e| e.2[w]).collect::<Vec<f64>>();
        Some(BandDynamic {
            k: value(0),
            m: value(1),
            c: value(2),
            at,
            band,
        })
    }

    /// Solves (K − ω²M + iωC)·x = rhs in place, or names the column whose pivot vanished.
    fn solve(&mut self, omega: f64, rhs: &mut [c64]) -> Result<(), usize> {
        let w2 = omega * omega;
        self.band.clear();
        for (&at, ((k, m), c)) in self.at.iter().zip(self.k.iter().zip(&self.m).zip(&self.c)) {
            self.band.set_at(at, c64::new(k - w2 * m, omega * c));
        }
        let scale = dynamic_scale(&self.m, &self.c, &self.k, omega);
        self.band.factor_solve(rhs, scale).map_err(|e| e.column)
    }
}

impl SparseDynamic {
    fn new(n: usize, entries: &[Entry]) -> Result<SparseDynamic, ModalError> {
        use faer::sparse::{SparseColMat, Triplet};
        // The pattern, with each entry's index as its value, gives where each entry is stored.
        let triplets: Vec<Triplet<usize, usize, c64>> = entries
            .iter()
            .enumerate()
            .map(|(p, &(i, j, _))| Triplet::new(i, j, c64::new(p as f64, 0.0)))
            .collect();
        let z = SparseColMat::<usize, c64>::try_new_from_triplets(n, n, &triplets)
            .map_err(|_| ModalError::TooLarge("the sparse matrix could not be built".into()))?;
        let (mut m, mut c, mut k) = (
            vec![0.0; entries.len()],
            vec![0.0; entries.len()],
            vec![0.0; entries.len()],
        );
        for (stored, value) in z.val().iter().enumerate() {
            let [kv, mv, cv] = entries[value.re as usize].2;
            (k[stored], m[stored], c[stored]) = (kv, mv, cv);
        }
        let symbolic =
            faer::sparse::linalg::lu::factorize_symbolic_lu(z.symbolic(), Default::default())
                .map_err(|e| {
                    ModalError::TooLarge(format!("the sparse LU analysis failed: {e:?}"))
                })?;
        let need = faer::dyn_stack::StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<c64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<c64>(1, Par::Seq),
        ]);
        let buffer = faer::dyn_stack::MemBuffer::try_new(need).map_err(|_| {
            ModalError::TooLarge("the sparse LU's workspace could not be allocated".into())
        })?;
        Ok(SparseDynamic {
            m,
            c,
            k,
            z,
            symbolic,
            numeric: faer::sparse::linalg::lu::NumericLu::new(),
            buffer,
        })
    }

    /// Solves (K − ω²M + iωC)·x = rhs in place; false when the factorisation fails (a
    /// structurally or numerically singular matrix).
    fn solve(&mut self, omega: f64, rhs: &mut [c64]) -> bool {
        use faer::dyn_stack::MemStack;
        let w2 = omega * omega;
        for (z, ((k, m), c)) in self
            .z
            .val_mut()
            .iter_mut()
            .zip(self.k.iter().zip(&self.m).zip(&self.c))
        {
            *z = c64::new(k - w2 * m, omega * c);
        }
        let factored = self.symbolic.factorize_numeric_lu(
            &mut self.numeric,
            self.z.as_ref(),
            Par::Seq,
            MemStack::new(&mut self.buffer),
            Default::default(),
        );
        let Ok(lu) = factored else {
            return false;
        };
        let n = rhs.len();
        lu.solve_in_place_with_conj(
            faer::Conj::No,
            faer::MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.buffer),
        );
        true
    }
}

/// The dynamic stiffness in the storage its size and shape call for.
enum Dynamic {
    Dense(Box<DenseDynamic>),
    Band(Box<BandDynamic>),
    Sparse(Box<SparseDynamic>),
}

/// A reusable frequency-response evaluator for one input and one output.
pub struct FrfSolver {
    dynamic: Dynamic,
    /// ∂F/∂u, ∂F/∂u', ∂F/∂u''.
    b: [Vec<f64>; 3],
    output: usize,
    order: u8,
    /// A combined output instead of one coordinate ([`FrfSolver::with_combination`]).
    combination: Option<Combination>,
    /// The right-hand side, then the solution.
    rhs: Vec<c64>,
    names: Vec<String>,
}

impl FrfSolver {
    /// An evaluator from `input` (an input of the model) to `output` (a coordinate `x`, or
    /// `x'`, `x''` for its velocity and acceleration). Unknown names are errors that list the
    /// choices.
    pub fn new(system: &System, input: &str, output: &str) -> Result<FrfSolver, ModalError> {
        let inputs = system.inputs.as_ref().map_err(|why| {
            ModalError::Port(format!(
                "the inputs cannot be used for a frequency response: {why}"
            ))
        })?;
        let Some(columns) = inputs.iter().find(|c| c.input == input) else {
            let names: Vec<&str> = inputs.iter().map(|c| c.input.as_str()).collect();
            return Err(ModalError::Port(if names.is_empty() {
                format!(
                    "`{input}` is not an input: the model has no inputs\n  = help: add one under `inputs:` (a base motion or a force)"
                )
            } else {
                format!(
                    "`{input}` is not an input; the inputs are {}",
                    crate::modes::list(&names)
                )
            }));
        };
        let trimmed = output.trim();
        let order = trimmed.len() - trimmed.trim_end_matches('\'').len();
        let name = trimmed.trim_end_matches('\'');
        let Some(index) = system.coordinates.iter().position(|c| c == name) else {
            let shown: Vec<&str> = system
                .coordinates
                .iter()
                .take(12)
                .map(String::as_str)
                .collect();
            return Err(ModalError::Port(format!(
                "`{name}` is not a coordinate; the coordinates are {}{}",
                crate::modes::list(&shown),
                if system.len() > 12 { ", ..." } else { "" }
            )));
        };
        if order > 2 {
            return Err(ModalError::Port(format!(
                "`{output}`: the output is a coordinate, its rate (`{name}'`) or its acceleration (`{name}''`)"
            )));
        }
        if columns.columns.iter().all(|c| c.iter().all(|&v| v == 0.0)) {
            return Err(ModalError::Port(format!(
                "input `{input}` does not enter the equations of motion (all its coefficients are zero), so every response to it is zero"
            )));
        }
        let n = system.len();
        let dynamic = if n > SPARSE_ABOVE {
            let entries = merged_entries(system);
            match BandDynamic::new(n, &entries) {
                Some(band) => Dynamic::Band(Box::new(band)),
                None => Dynamic::Sparse(Box::new(SparseDynamic::new(n, &entries)?)),
            }
        } else {
            // M, C, K as dense real matrices and the dynamic stiffness as a complex one.
            let d = system.dense();
            Dynamic::Dense(Box::new(DenseDynamic {
                m: column_major(d.m.as_ref()),
                c: column_major(d.c.as_ref()),
                k: column_major(d.k.as_ref()),
                z: vec![c64::new(0.0, 0.0); n * n],
                lu: ComplexLu::new(n),
            }))
        };
        Ok(FrfSolver {
            dynamic,
            b: columns.columns.clone(),
            output: index,
            order: order as u8,
            combination: None,
            rhs: vec![c64::new(0.0, 0.0); n],
            names: system.coordinates.clone(),
        })
    }

    /// An evaluator from `input` to any output: a coordinate, its rate or acceleration
    /// ([`FrfSolver::new`]), or a quantity of the model such as `force(NAME)`, `energy(NAME)`
    /// or an expression of coordinates, rates, accelerations and the input, linearised at the
    /// system's operating point ([`FrfSolver::with_combination`]). `eq` are the equations
    /// `system` was made from.
    pub fn for_output(
        system: &System,
        model: &Model,
        eq: &mut Equations,
        input: &str,
        output: &str,
    ) -> Result<FrfSolver, ModalError> {
        let plain = output
            .trim()
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '\'' | '[' | ']'));
        if plain {
            return FrfSolver::new(system, input, output);
        }
        let q = eq
            .quantity_with_inputs(model, output)
            .map_err(ModalError::Quantity)?;
        let (at, accelerations) = match &system.origin {
            crate::Origin::Linearised {
                at, accelerations, ..
            } => (at.clone(), accelerations.clone()),
            _ => (Vec::new(), None),
        };
        let (weights, direct) = eq
            .linear_weights(&q, &at, accelerations.as_deref(), input)
            .map_err(ModalError::Quantity)?;
        FrfSolver::with_combination(system, input, Combination { weights, direct })
    }

    /// An evaluator from `input` to a linear combination of the coordinates and the input.
    pub fn with_combination(
        system: &System,
        input: &str,
        combination: Combination,
    ) -> Result<FrfSolver, ModalError> {
        let n = system.len();
        if combination.weights.iter().any(|w| w.len() != n) {
            return Err(ModalError::Port(format!(
                "the output's weights must have one entry per coordinate ({n})"
            )));
        }
        let first = system.coordinates.first().cloned().unwrap_or_default();
        let mut solver = FrfSolver::new(system, input, &first)?;
        solver.combination = Some(combination);
        Ok(solver)
    }

    /// The response at angular frequency `omega` (rad/s): one factorisation and one solve in
    /// the preallocated workspace.
    pub fn response(&mut self, omega: f64) -> Result<c64, ModalError> {
        let n = self.rhs.len();
        let w2 = omega * omega;
        for i in 0..n {
            self.rhs[i] = c64::new(self.b[0][i] - w2 * self.b[2][i], omega * self.b[1][i]);
        }
        match &mut self.dynamic {
            Dynamic::Dense(d) => {
                for (z, ((k, m), c)) in d.z.iter_mut().zip(d.k.iter().zip(&d.m).zip(&d.c)) {
                    *z = c64::new(k - w2 * m, omega * c);
                }
                let scale = dynamic_scale(&d.m, &d.c, &d.k, omega);
                if let Err(e) = d.lu.factor_solve(&mut d.z, &mut self.rhs, scale) {
                    return Err(self.singular(omega, e.column));
                }
            }
            Dynamic::Band(b) => {
                if let Err(column) = b.solve(omega, &mut self.rhs) {
                    return Err(self.singular(omega, column));
                }
            }
            Dynamic::Sparse(s) => {
                if !s.solve(omega, &mut self.rhs) {
                    return Err(self.singular(omega, self.output));
                }
            }
        }
        let iw = c64::new(0.0, omega);
        let mut y = self.rhs[self.output];
        if let Some(c) = &self.combination {
            // The input's own terms, then (w₀ + iω w₁ − ω² w₂)·X per coordinate.
            y = c64::new(c.direct[0] - w2 * c.direct[2], omega * c.direct[1]);
            for i in 0..n {
                let w = c64::new(
                    c.weights[0][i] - w2 * c.weights[2][i],
                    omega * c.weights[1][i],
                );
                y += w * self.rhs[i];
            }
        } else {
            for _ in 0..self.order {
                y *= iw;
            }
        }
        if !(y.re.is_finite() && y.im.is_finite()) {
            return Err(self.singular(omega, self.output));
        }
        Ok(y)
    }

    fn singular(&self, omega: f64, i: usize) -> ModalError {
        let freq_hz = omega / (2.0 * std::f64::consts::PI);
        let (why, help) = if omega == 0.0 {
            (
                "at 0 Hz only K resists, and K is singular (a rigid-body mode: nothing holds the model in place)".to_string(),
                "start the grid above 0 Hz".to_string(),
            )
        } else {
            (
                format!(
                    "an undamped resonance sits exactly on this frequency (the pivot of `{}` vanished)",
                    self.names.get(i).map_or("?", String::as_str)
                ),
                "move the grid off the natural frequency, or add damping".to_string(),
            )
        };
        ModalError::Singular {
            freq_hz,
            omega,
            why,
            help,
        }
    }
}

/// The response from `input` to `output` over a grid (see [`FrfSolver::new`] for the names).
pub fn frequency_response(
    system: &System,
    input: &str,
    output: &str,
    grid: &Grid,
) -> Result<FrequencyResponse, ModalError> {
    grid.validate()?;
    let mut solver = FrfSolver::new(system, input, output)?;
    let freq_hz = grid.frequencies();
    let mut values = Vec::with_capacity(freq_hz.len());
    for &f in &freq_hz {
        values.push(solver.response(2.0 * std::f64::consts::PI * f)?);
    }
    Ok(FrequencyResponse {
        input: input.to_string(),
        output: output.trim().to_string(),
        freq_hz,
        values,
    })
}
