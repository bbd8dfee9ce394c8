//! Evaluating the metrics of one case: the model's compiled equations with the swept
//! parameters set (never re-derived), the fast path chosen once for the whole sweep.
//!
//! * `amplitude(COORD)`: the inputs' forcing F(t) is written exactly as a combination of
//!   constants and sinusoids (see `sulky_system::harmonic`); for each frequency ω the complex
//!   amplitude X = (K − ω²M + iωC)⁻¹ F̂ gives the steady state, and the amplitude is Σ_ω |X|,
//!   the supremum over time of the steady-state response (attained for incommensurate
//!   frequencies; an upper bound otherwise).
//! * `max_re_eigenvalue`, `min_damping_ratio`: the modal analysis (sulky-modal) of M, C, K.
//! * `peak(EXPR)`, `rms(EXPR)`: a simulation over the window (exact discretisation for linear
//!   models, with the sinusoids in the state: one matrix exponential per case), EXPR compiled to
//!   a tape over [q, q', t, parameters] and reduced over the output points with t ≥ settle.

use crate::error::{CaseError, SetupError};
use sulky_expr::{NoUnits, Tape, TapeWorkspace};
use sulky_mech::{Equations, bytes_text};
use sulky_modal::c64;
use sulky_model::{Model, ParameterDefinitions};
use sulky_ode::{Settings, simulate};
use sulky_system::Mechanical;

use crate::metric::{Metric, Part, placeholder};
use fast_amplitude::{self as family, Family, LANES, NOT_HARMONIC};
use fast_transient::{LinearPart, Outcome, Transient, linear_part};

mod case;
// The two fast paths of linear models: amplitudes of a whole block of cases at once through
// the model written as a function of the swept parameters, and peak/rms without a general
// simulation per case.
mod fast_amplitude;
mod fast_transient;

/// The memory of the dense fast paths for n coordinates: complex n×n matrices and the exact
/// discretisation of 2n states (a few matrices each).
fn dense_bytes(n: usize) -> u64 {
    let n = n as u64;
    16 * n * n * 4
}

/// The metric values of one case, inline up to four metrics (no allocation per case).
pub type Values = smallvec::SmallVec<[f64; 4]>;

/// How the metrics of a sweep are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// Frequency response only (no simulation).
    FrequencyResponse,
    /// A simulation per case (the method named in the settings, exact for linear models).
    Simulation,
}

/// Where [`Evaluator::evaluate_into`] writes: row r's metrics at
/// `values[r * width..(r + 1) * width]`, a failed row NaN and listed in `errors`.
struct Rows<'a> {
    values: &'a mut [f64],
    width: usize,
    errors: &'a mut Vec<(usize, CaseError)>,
}

impl Rows<'_> {
    fn put(&mut self, r: usize, result: Result<Values, CaseError>) {
        let row = &mut self.values[r * self.width..(r + 1) * self.width];
        match result {
            Ok(v) => row.copy_from_slice(&v),
            Err(e) => {
                row.fill(f64::NAN);
                self.errors.push((r, e));
            }
        }
    }
}

/// A compiled time-domain reduction.
#[derive(Clone, Debug)]
struct Reduction {
    tape: Tape,
    ws: TapeWorkspace,
    kind: Reduce,
    /// The reduced expression as written (for messages).
    text: String,
}

/// How a part reduces its expression over the window.
#[derive(Clone, Debug)]
enum Reduce {
    Peak,
    Rms,
    /// The r.m.s. of the signal through an ISO 2631-1 weighting filter (run from t = 0, the
    /// mean taken after --settle).
    WeightedRms(crate::comfort::WeightingFilter),
}

/// Everything needed to evaluate the metrics of one case; clone one per thread.
#[derive(Clone, Debug)]
pub struct Evaluator {
    mech: Mechanical,
    settings: Settings,
    settle: f64,
    metrics: Vec<Metric>,
    names: Vec<String>,
    /// Current parameter values (the model's, with the swept ones set per case).
    parameters: Vec<(String, f64)>,
    swept: Vec<usize>,
    /// Parameters the model defines from swept ones (such as c = 2*zeta*sqrt(k*m) when zeta
    /// is swept), in dependency order: recomputed every case.
    derived: Vec<usize>,
    definitions: ParameterDefinitions,
    reductions: Vec<Option<Reduction>>,
    amplitude_of: Vec<Option<usize>>,
    slots: Vec<f64>,
    path: Path,
    /// The current case's forcing on its basis.
    fit: Option<Fit>,
    /// Sample times that determine it, kept across cases when the swept parameters leave the
    /// input frequencies alone.
    interpolation: Option<Interpolation>,
    frequencies_fixed: bool,
    /// The batched fast path for amplitude-only sweeps of linear models (None: case by case).
    family: Option<Family>,
    /// The batched fast path for time-domain sweeps of linear models (None: case by case).
    transient: Option<(Family, Transient)>,
    /// The coordinates whose amplitudes the family computes, in its order.
    needed: Vec<usize>,
    /// Per part, the index into `needed` of its coordinate (amplitude-only sweeps).
    amplitude_part: Vec<usize>,
    /// Per part: whether it begins a metric that is that part alone (its value is the part's).
    lone: Vec<bool>,
    /// Whether every metric is one part alone (no metric reads the parameters).
    all_lone: bool,
    /// Per batch: the lanes whose derived parameters failed, and why.
    failed_lanes: Vec<(usize, CaseError)>,
    /// Whether a metric reads accelerations (filled per output row in the general path).
    reads_accelerations: bool,
    /// Per part: for an amplitude, the derivative it is of (0 the coordinate, 1 its rate, 2
    /// its acceleration: each frequency's amplitude times ω^order).
    amplitude_order: Vec<u8>,
}

/// The forcing of the current case on [1, t, sin ω_j t, cos ω_j t].
#[derive(Clone, Debug)]
struct Fit {
    frequencies: Vec<f64>,
    /// One row per coordinate, one column per basis function.
    coefficients: sulky_system::linalg::Rect,
}

/// Interpolation of the forcing on a fixed basis: F at nb sample times determines its nb
/// coefficients per component exactly (one small LU, factored once), and one more time checks
/// that the forcing still lies in the basis.
#[derive(Clone, Debug)]
struct Interpolation {
    times: Vec<f64>,
    lu: sulky_system::linalg::Lu,
    check_time: f64,
    check_basis: Vec<f64>,
    samples: Vec<Vec<f64>>,
    column: Vec<f64>,
    scratch: Vec<f64>,
    check: Vec<f64>,
}

impl Evaluator {
    /// Compiles `metrics` for `eqs` (derived from `model`) with `names` swept.
    pub fn new(
        model: &Model,
        eqs: &mut Equations,
        names: &[String],
        metrics: &[Metric],
        settings: Settings,
        settle: f64,
    ) -> Result<Evaluator, SetupError> {
        if metrics.is_empty() {
            return Err(SetupError::NoMetric);
        }
        let n = eqs.coordinates.len();
        let coordinates = eqs.coordinates.clone();
        let parameters = eqs.parameters.clone();
        let swept = names
            .iter()
            .map(|s| {
                parameters
                    .iter()
                    .position(|(p, _)| p == s)
                    .ok_or_else(|| SetupError::UnknownParameter(s.clone()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        // The parameters that follow from the swept ones, recomputed every case.
        let definitions = ParameterDefinitions::of(model);
        if definitions.names().len() != parameters.len() {
            return Err(SetupError::ParametersDiffer);
        }
        let derived = definitions.dependents(&swept, &eqs.pinned);
        // The tapes' inputs: [q, q', t, parameters, q''] (the accelerations last, filled only
        // when a metric reads them).
        let mut leaves = eqs.coordinate_leaves(0);
        leaves.extend(eqs.coordinate_leaves(1));
        leaves.push(sulky_expr::Leaf::Time);
        for (p, _) in &parameters {
            leaves.push(eqs.pool.sym_leaf(p, 0));
        }
        leaves.extend(eqs.coordinate_leaves(2));
        let mut reads_accelerations = false;
        let mut weighted = false;
        // Per amplitude part, in order: the derivative it is of (0, 1 or 2).
        let mut amplitude_order: Vec<u8> = Vec::new();
        let mut reductions = Vec::new();
        let mut reduction_exprs = Vec::new();
        let mut amplitude_of = Vec::new();
        let mut any_time = false;
        for m in metrics {
            for part in &m.parts {
                let (mut red, mut amp) = (None, None);
                match part {
                    Part::Peak(text) | Part::Rms(text) | Part::WeightedRms(text, _) => {
                        any_time = true;
                        let about = |reason: String| SetupError::Metric {
                            metric: m.text.clone(),
                            reason,
                        };
                        let q = eqs
                            .quantity(model, text)
                            .map_err(|e| about(e.to_string()))?;
                        reads_accelerations |= q.reads_accelerations;
                        let e = q.expr;
                        let tape = Tape::compile(&eqs.pool, &[e], &leaves).map_err(|e| {
                            about(format!(
                                "`{}` is not a coordinate, a rate (x'), an acceleration (x''), t or a parameter",
                                e.name
                            ))
                        })?;
                        let kind = match part {
                            Part::Peak(_) => Reduce::Peak,
                            Part::Rms(_) => Reduce::Rms,
                            Part::WeightedRms(_, w) => {
                                weighted = true;
                                let dt = settings.output_step.ok_or_else(|| {
                                    about(
                                        "a weighted r.m.s. filters the signal sampled evenly: give `output_step` (at most 0.002 s)".into(),
                                    )
                                })?;
                                Reduce::WeightedRms(
                                    crate::comfort::WeightingFilter::new(*w, dt)
                                        .map_err(|e| about(format!("`output_step` {dt}: {e}")))?,
                                )
                            }
                            _ => Reduce::Peak,
                        };
                        let rms = matches!(part, Part::Rms(_));
                        red = Some(Reduction {
                            ws: tape.workspace(),
                            tape,
                            kind,
                            text: text.clone(),
                        });
                        reduction_exprs.push((e, rms));
                    }
                    Part::Amplitude(c) => {
                        // A coordinate, its rate x' or its acceleration x''.
                        let name = c.trim().trim_end_matches('\'');
                        let order = c.trim().len() - name.len();
                        let i = coordinates
                            .iter()
                            .position(|x| x == name)
                            .filter(|_| order <= 2)
                            .ok_or_else(|| SetupError::Metric {
                                metric: m.text.clone(),
                                reason: format!(
                                    "amplitude needs a coordinate (or its rate x', acceleration x''), one of {}",
                                    coordinates.join(", ")
                                ),
                            })?;
                        amp = Some(i);
                        amplitude_order.push(order as u8);
                    }
                    Part::MaxReEigenvalue | Part::MinDampingRatio => {}
                }
                reductions.push(red);
                amplitude_of.push(amp);
            }
        }
        let mech = Mechanical::new(eqs)?;
        // The frequency response and the exact discretisation are dense in the coordinates
        // (and each worker thread has its own copy): refused before any of it is allocated
        // when it would not fit. Simulations by a sparse method (newmark, dopri5, rodas4)
        // and the sparse modal analysis have no such limit.
        let dense = dense_bytes(n);
        let too_big = dense > sulky_ode::MEMORY_BUDGET;
        let exact = matches!(
            settings.method,
            sulky_ode::Method::Auto | sulky_ode::Method::Exact
        );
        if too_big && amplitude_of.iter().any(Option::is_some) {
            return Err(SetupError::TooLarge(format!(
                "amplitude(...) solves (K − ω²M + iωC)·X = F densely, and for {n} coordinates that needs about {} per worker, above the {} budget; sweep a time-domain metric with a sparse method instead (peak or rms with `method` newmark and a step `dt`)",
                bytes_text(dense),
                bytes_text(sulky_ode::MEMORY_BUDGET)
            )));
        }
        if too_big && any_time && exact && mech.is_linear() {
            return Err(SetupError::TooLarge(format!(
                "the exact discretisation of {n} coordinates is dense and needs about {} per worker, above the {} budget; give a sparse method: `method` newmark with a step `dt` (or dopri5)",
                bytes_text(dense),
                bytes_text(sulky_ode::MEMORY_BUDGET)
            )));
        }
        let frequency_parameters = mech.frequency_parameters();
        let frequencies_fixed = !names.iter().any(|n| frequency_parameters.contains(n));
        if amplitude_of.iter().any(Option::is_some) && !mech.is_linear() {
            return Err(SetupError::Unsupported("amplitude(...) is a frequency-response metric for linear models; this model is nonlinear: use peak(abs(x)) over a window after `settle` instead".into()));
        }
        // Amplitude-only sweeps of linear models go through the batched family when the
        // forcing splits exactly into sinusoids of fixed frequencies.
        // (The batched family computes displacement amplitudes; rates and accelerations go case
        // by case.)
        let amplitude_only = !amplitude_of.is_empty()
            && amplitude_of.iter().all(Option::is_some)
            && amplitude_order.iter().all(|&o| o == 0);
        let mut needed: Vec<usize> = amplitude_of.iter().flatten().copied().collect();
        needed.sort_unstable();
        needed.dedup();
        let family = if amplitude_only {
            let varying: Vec<usize> = swept.iter().chain(&derived).copied().collect();
            Family::new(eqs, &varying, &needed)
        } else {
            None
        };
        // Time-domain-only sweeps of linear models with metrics linear in the state go through
        // the family and the written-out exact discretisation (`fast_transient.rs`).
        let time_only = !reductions.is_empty() && reductions.iter().all(Option::is_some);
        let exact = matches!(
            settings.method,
            sulky_ode::Method::Auto | sulky_ode::Method::Exact
        );
        let transient =
            if time_only && exact && mech.is_linear() && !weighted && !reads_accelerations {
                let varying: Vec<usize> = swept.iter().chain(&derived).copied().collect();
                let fixed = family::fixed_parameters(&mut eqs.pool, &parameters, &varying);
                let mut states = eqs.coordinate_leaves(0);
                states.extend(eqs.coordinate_leaves(1));
                let parts: Option<Vec<LinearPart>> = reduction_exprs
                    .iter()
                    .map(|&(e, rms)| {
                        let e = eqs.pool.substitute(e, &fixed);
                        linear_part(&mut eqs.pool, e, &states, rms)
                    })
                    .collect();
                let t_end = settings.t_end;
                let h = settings
                    .output_step
                    .or(settings.dt)
                    .unwrap_or(t_end / 1000.0);
                parts.and_then(|parts| {
                    let family = Family::new(eqs, &varying, &[])?;
                    let transient = Transient::new(
                        family.frequencies(),
                        t_end,
                        h,
                        settle,
                        mech.full_initial_state(),
                        parts,
                    )?;
                    Some((family, transient))
                })
            } else {
                None
            };
        let amplitude_part = amplitude_of
            .iter()
            .map(|a| {
                a.and_then(|i| needed.iter().position(|&c| c == i))
                    .unwrap_or(0)
            })
            .collect();
        Ok(Evaluator {
            mech,
            settings,
            settle,
            metrics: metrics.to_vec(),
            names: names.to_vec(),
            slots: vec![0.0; 3 * n + 1 + parameters.len()],
            reads_accelerations,
            amplitude_order: {
                let mut orders = amplitude_order.into_iter();
                amplitude_of
                    .iter()
                    .map(|a| a.map_or(0, |_| orders.next().unwrap_or(0)))
                    .collect()
            },
            parameters,
            swept,
            derived,
            definitions,
            reductions,
            amplitude_of,
            path: if any_time {
                Path::Simulation
            } else {
                Path::FrequencyResponse
            },
            fit: None,
            interpolation: None,
            frequencies_fixed,
            family,
            transient,
            amplitude_part,
            needed,
            all_lone: metrics.iter().all(is_lone_part),
            failed_lanes: Vec::new(),
            lone: {
                // Indexed by each metric's first part.
                let mut lone = vec![false; metrics.iter().map(|m| m.parts.len()).sum()];
                let mut next = 0;
                for m in metrics {
                    if !m.parts.is_empty() {
                        lone[next] = is_lone_part(m);
                    }
                    next += m.parts.len();
                }
                lone
            },
        })
    }

    /// The path the metrics take.
    pub fn path(&self) -> Path {
        self.path
    }

    /// A sentence describing the path, for the output.
    pub fn path_description(&mut self) -> String {
        match self.path {
            Path::FrequencyResponse if self.family.is_some() => {
                "frequency response (steady state; no simulation), M, C, K and the forcing specialised to the swept parameters and evaluated in batches".to_string()
            }
            Path::FrequencyResponse => {
                "frequency response (steady state; no simulation)".to_string()
            }
            Path::Simulation if self.transient.is_some() => {
                "exact discretisation written out per case (steady state plus e^(A·h) on the states the metrics read), cases stepped in batches".to_string()
            }
            Path::Simulation => match self.settings.method {
                sulky_ode::Method::Auto if self.mech.is_linear() => {
                    "exact discretisation (one matrix exponential per case)".to_string()
                }
                sulky_ode::Method::Auto => "dopri5 (nonlinear model)".to_string(),
                m => format!("{} per case", m.name()),
            },
        }
    }

    /// The number of metrics (the values per case).
    pub fn width(&self) -> usize {
        self.metrics.len()
    }

    /// The metric values of one case (`values` in the order of the swept names).
    pub fn evaluate(&mut self, values: &[f64]) -> Result<Vec<f64>, CaseError> {
        let mut row = vec![0.0; self.width()];
        let mut errors = Vec::new();
        self.evaluate_into(values, &mut row, &mut errors);
        match errors.pop() {
            Some((_, e)) => Err(e),
            None => Ok(row),
        }
    }

    /// The metric values of several cases, in order; the same numbers as [`Evaluator::evaluate`]
    /// case by case, computed in batches where the path allows.
    pub fn evaluate_many(&mut self, cases: &[&[f64]]) -> Vec<Result<Vec<f64>, CaseError>> {
        let width = self.width();
        let flat: Vec<f64> = cases.iter().flat_map(|c| c.iter().copied()).collect();
        let mut values = vec![0.0; cases.len() * width];
        let mut errors = Vec::new();
        self.evaluate_into(&flat, &mut values, &mut errors);
        let mut results: Vec<Result<Vec<f64>, CaseError>> = values
            .chunks_exact(width.max(1))
            .map(|row| Ok(row.to_vec()))
            .collect();
        results.resize(cases.len(), Ok(Vec::new()));
        for (r, e) in errors {
            results[r] = Err(e);
        }
        results
    }

    /// The form the sweep runner uses: the cases are `cases` (the swept values of each, one
    /// after the other; as many cases as `values` has rows of [`Evaluator::width`]), case
    /// r's metrics go to `values[r * width..(r + 1) * width]`, and a case that fails gets NaN
    /// there and (r, why) appended to `errors`, in case order. Nothing is allocated per case
    /// on the batched paths.
    ///
    /// A metric that comes out NaN or infinite (a response at an exact undamped resonance, a
    /// metric expression outside its domain) makes its case fail, naming the metric: a value
    /// in the results is always a finite number.
    ///
    /// # Panics
    /// When `cases` does not hold as many cases as `values` has rows.
    pub fn evaluate_into(
        &mut self,
        cases: &[f64],
        values: &mut [f64],
        errors: &mut Vec<(usize, CaseError)>,
    ) {
        let before = errors.len();
        self.evaluate_rows(cases, values, errors);
        let width = self.width();
        let mut bad: Vec<(usize, CaseError)> = Vec::new();
        let mut known = errors[before..].iter().map(|e| e.0).peekable();
        for (r, row) in values.chunks_exact(width.max(1)).enumerate() {
            while known.next_if(|&k| k < r).is_some() {}
            if known.peek() == Some(&r) {
                continue;
            }
            if let Some(k) = row.iter().position(|v| !v.is_finite()) {
                bad.push((
                    r,
                    CaseError::MetricNotFinite {
                        metric: self.metrics[k].text.clone(),
                        value: row[k],
                    },
                ));
            }
        }
        if !bad.is_empty() {
            errors.extend(bad);
            errors[before..].sort_by_key(|e| e.0);
        }
    }

    fn evaluate_rows(
        &mut self,
        cases: &[f64],
        values: &mut [f64],
        errors: &mut Vec<(usize, CaseError)>,
    ) {
        let width = self.width();
        let count = values.len().checked_div(width).unwrap_or(0);
        let d = self.swept.len();
        assert_eq!(cases.len(), count * d, "one row of values per case");
        let mut rows = Rows {
            values,
            width,
            errors,
        };
        let batched = self.transient.is_some() || self.family.is_some();
        if !batched {
            for r in 0..count {
                let result = self.evaluate_one(&cases[r * d..(r + 1) * d]);
                rows.put(r, result);
            }
            return;
        }
        for first in (0..count).step_by(LANES) {
            let lanes = LANES.min(count - first);
            let batch = &cases[first * d..(first + lanes) * d];
            if self.transient.is_some() {
                self.evaluate_transient_batch(batch, lanes, first, &mut rows);
            } else {
                self.evaluate_batch(batch, lanes, first, &mut rows);
            }
        }
    }

    /// Sets the family's lanes to the `lanes` cases of `batch` (lanes past them repeat the
    /// last case; their results are dropped) and evaluates it; (lane, why) into `failed` for
    /// each case whose derived parameters cannot be computed.
    fn fill_lanes(
        &mut self,
        family: &mut Family,
        batch: &[f64],
        lanes: usize,
        failed: &mut Vec<(usize, CaseError)>,
    ) {
        failed.clear();
        let d = self.swept.len();
        if self.derived.is_empty() {
            // The family's inputs are the swept values themselves, in order: a transpose.
            if d > 0 {
                for i in 0..d {
                    let lane_values = family.input_lanes(i);
                    for (x, case) in lane_values.iter_mut().zip(batch.chunks_exact(d)) {
                        *x = case[i];
                    }
                    let last = lane_values[lanes - 1];
                    lane_values[lanes..].fill(last);
                }
            }
            family.evaluate();
            return;
        }
        for lane in 0..LANES {
            let at = lane.min(lanes - 1) * d;
            if let Err(e) = self.set_case(&batch[at..at + d])
                && lane < lanes
            {
                failed.push((lane, e));
            }
            for i in 0..family.varying.len() {
                let k = family.varying[i];
                family.input_lanes(i)[lane] = self.parameters[k].1;
            }
        }
        family.evaluate();
    }

    /// One batch (at most [`LANES`] cases, the first of them row `first`) through the
    /// specialised frequency response.
    fn evaluate_batch(&mut self, batch: &[f64], lanes: usize, first: usize, rows: &mut Rows) {
        // Invariant: the family path is chosen only when `family` was built; it is put back below.
        let mut family = self.family.take().expect("called with a family");
        let mut failed = std::mem::take(&mut self.failed_lanes);
        self.fill_lanes(&mut family, batch, lanes, &mut failed);
        let d = self.swept.len();
        let width = rows.width;
        // Every metric one amplitude, in closed form: the rows are copied from the tape's
        // outputs; only a batch with a failure goes lane by lane.
        let copied = self.all_lone
            && family.closed()
            && failed.is_empty()
            && family.closed_rows(
                lanes,
                &self.amplitude_part,
                &mut rows.values[first * width..(first + lanes) * width],
            );
        if !copied {
            let mut amplitudes: Values = smallvec::smallvec![0.0; self.needed.len()];
            let mut part_values: Values = smallvec::smallvec![0.0; self.amplitude_of.len()];
            for lane in 0..lanes {
                let result = match failed.iter().position(|f| f.0 == lane) {
                    Some(k) => Err(failed[k].1.clone()),
                    None => family.amplitudes(lane, &mut amplitudes).and_then(|()| {
                        for (p, &k) in part_values.iter_mut().zip(&self.amplitude_part) {
                            *p = amplitudes[k];
                        }
                        self.combine_case(&batch[lane * d..(lane + 1) * d], &part_values)
                    }),
                };
                rows.put(first + lane, result);
            }
        }
        self.failed_lanes = failed;
        self.family = Some(family);
    }

    /// One batch (at most [`LANES`] cases, the first of them row `first`) through the
    /// written-out exact discretisation; cases it does not cover go through the general
    /// simulation.
    fn evaluate_transient_batch(
        &mut self,
        batch: &[f64],
        lanes: usize,
        first: usize,
        rows: &mut Rows,
    ) {
        // Invariant: the transient path is chosen only when it was built; it is put back below.
        let (mut family, transient) = self.transient.take().expect("called with a transient path");
        let mut failed = std::mem::take(&mut self.failed_lanes);
        self.fill_lanes(&mut family, batch, lanes, &mut failed);
        let mut outcomes = Vec::with_capacity(lanes);
        transient.evaluate(&family, lanes, &mut outcomes);
        self.transient = Some((family, transient));
        let d = self.swept.len();
        for (lane, outcome) in outcomes.into_iter().enumerate() {
            let values = &batch[lane * d..(lane + 1) * d];
            let result = match (failed.iter().position(|f| f.0 == lane), outcome) {
                (Some(k), _) => Err(failed[k].1.clone()),
                (None, Outcome::Values(parts)) => self.combine_case(values, &parts),
                (None, Outcome::General) => self.evaluate_one(values),
            };
            rows.put(first + lane, result);
        }
        self.failed_lanes = failed;
    }

    /// Sets the swept values and recomputes the parameters derived from them.
    fn set_case(&mut self, values: &[f64]) -> Result<(), CaseError> {
        for (&k, &v) in self.swept.iter().zip(values) {
            self.parameters[k].1 = v;
        }
        if self.derived.is_empty() {
            return Ok(());
        }
        let mut current: Vec<f64> = self.parameters.iter().map(|p| p.1).collect();
        self.definitions
            .recompute(&self.derived, &mut current)
            .map_err(CaseError::Derived)?;
        for &k in &self.derived {
            self.parameters[k].1 = current[k];
        }
        Ok(())
    }

    /// [`Evaluator::combine`] for case `values` of a batch: the parameters hold the batch's
    /// last case after its lanes were set, so a metric that reads parameters gets this case's
    /// back first.
    fn combine_case(&mut self, values: &[f64], parts: &[f64]) -> Result<Values, CaseError> {
        if !self.all_lone {
            self.set_case(values)?;
        }
        self.combine(parts)
    }

    /// Each metric's value from the values of its parts (placeholders) and the parameters.
    fn combine(&self, part_values: &[f64]) -> Result<Values, CaseError> {
        let mut out = Values::new();
        let mut next = 0;
        for m in &self.metrics {
            let base = next;
            next += m.parts.len();
            if self.lone[base] {
                out.push(part_values[base]);
                continue;
            }
            let params = &self.parameters;
            let lookup = |name: &str| {
                (0..m.parts.len())
                    .find(|&k| placeholder(k) == name)
                    .map(|k| part_values[base + k])
                    .or_else(|| params.iter().find(|(p, _)| p == name).map(|&(_, v)| v))
            };
            let v = m
                .expr
                .eval(&lookup, &NoUnits)
                .map_err(|d| CaseError::Metric {
                    metric: m.text.clone(),
                    reason: d.0[0].message.clone(),
                })?;
            out.push(v);
        }
        Ok(out)
    }

    /// The swept names.
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

/// Whether the metric is one part alone (`amplitude(theta)`), so its value is the part's.
fn is_lone_part(m: &Metric) -> bool {
    m.parts.len() == 1
        && matches!(&m.expr.kind, sulky_expr::AstKind::Ident { name, index: None } if *name == placeholder(0))
}
