//! The one driver every method runs under: steps until `t_end`, writes output on the requested
//! grid through each method's dense output, checks the state after every step, and says what
//! the trajectory did.

use crate::error::SolveError;
use crate::stats::Stats;
use crate::switching::{Switching, Verdict};
use sulky_system::System;

/// Where output is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Output {
    /// At every accepted step.
    Steps,
    /// `k` evenly spaced points inside every step (MATLAB's `Refine`; 1 is every step).
    Refine(usize),
    /// Every `s` seconds from t0 (dense output between steps), and at t_end.
    Every(f64),
}

/// The settings of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t_end: f64,
    /// Relative tolerance (adaptive methods).
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    pub atol: f64,
    /// The step of a fixed-step method; the first step of an adaptive one (estimated if absent).
    pub dt: Option<f64>,
    /// The largest step an adaptive method may take (default: the whole interval).
    pub max_dt: Option<f64>,
    /// Where output is written.
    pub output: Output,
    /// Step budget.
    pub max_steps: u64,
    /// Whether steps end where a switching function of the system changes sign
    /// ([`System::switches`]; see `switching`), rather than stepping across the kink.
    pub locate_switches: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            t0: 0.0,
            t_end: 1.0,
            rtol: 1e-6,
            atol: 1e-9,
            dt: None,
            max_dt: None,
            output: Output::Steps,
            max_steps: 10_000_000,
            locate_switches: true,
        }
    }
}

/// A time-stepping method. The driver calls [`Stepper::start`] once, then [`Stepper::step`]
/// until [`Stepper::t`] reaches `t_end`; between steps it reads [`Stepper::interpolate`] for
/// output. Workspace is allocated in `start`, never in `step`.
pub trait Stepper {
    /// The method's name as the CLI spells it.
    fn name(&self) -> &'static str;

    /// Prepares to integrate `sys` from (t0, y0).
    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError>;

    /// Takes one accepted step, never past `t_end`.
    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError>;

    /// The time reached.
    fn t(&self) -> f64;

    /// The time at the start of the last step.
    fn t_prev(&self) -> f64;

    /// The state reached.
    fn y(&self) -> &[f64];

    /// The solution at `t` in [t_prev, t], by the method's dense output.
    fn interpolate(&self, t: f64, out: &mut [f64]);

    /// The work done so far.
    fn stats(&self) -> Stats;

    /// What the method did that the user should know (how an input was represented).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }

    /// Takes back the last accepted step: the time, the state and what the method carries
    /// from step to step return to where that step began, so that the driver can integrate
    /// it again to an earlier end (a switch, `switching`). The step counts as rejected.
    /// Until the next step, [`Stepper::t_prev`] and [`Stepper::interpolate`] mean nothing.
    /// False, changing nothing, for a method that cannot (the default).
    fn rewind(&mut self) -> bool {
        false
    }

    /// Takes up to `limit` steps toward `t_end` without returning to the driver between them,
    /// appending each step's end time and state to `sol`'s rows: what the driver's loop does
    /// with [`Output::Steps`], for a method whose steps read nothing of the system (the exact
    /// method's fixed-size step). It stops after a step whose state is not finite, without
    /// appending it, so that the driver reports it. Returns the steps taken: 0, having changed
    /// nothing, when the method has no such path (the default) or its next step needs
    /// [`Stepper::step`] (a shorter last step).
    fn steps_into(&mut self, t_end: f64, limit: u64, sol: &mut Solution) -> u64 {
        let _ = (t_end, limit, sol);
        0
    }
}

/// The most points of the growth fit ([`growth_note`]).
const GROWTH_POINTS: usize = 1024;

/// The most steps [`Stepper::steps_into`] takes between two calls of the driver's `progress`.
const STEPS_PER_CALL: u64 = 4096;

/// The result of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The method that produced it.
    pub method: &'static str,
    /// Output times.
    pub t: Vec<f64>,
    /// The state at each output time, row by row (`t.len()` rows of `dim` values).
    pub y: Vec<f64>,
    /// The state dimension.
    pub dim: usize,
    /// Work done.
    pub stats: Stats,
    /// What the trajectory did, when worth saying (exponential growth).
    pub notes: Vec<String>,
}

impl Solution {
    /// The state at output `k`.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.y[k * self.dim..(k + 1) * self.dim]
    }

    /// Component `i` at every output time.
    pub fn component(&self, i: usize) -> Vec<f64> {
        (0..self.t.len())
            .map(|k| self.y[k * self.dim + i])
            .collect()
    }

    /// The last state.
    pub fn last(&self) -> &[f64] {
        self.state(self.t.len() - 1)
    }
}

/// Integrates `sys` from `y0` with `method`. `progress` is told the time reached after each
/// step.
pub fn solve(
    method: &mut dyn Stepper,
    sys: &mut dyn System,
    y0: &[f64],
    options: &Options,
    progress: &mut dyn FnMut(f64),
) -> Result<Solution, SolveError> {
    let (sol, failure) = solve_partial(method, sys, y0, options, progress);
    match failure {
        Some(e) => Err(e),
        None => Ok(sol),
    }
}

/// [`solve`], keeping what was computed when it fails: the solution up to the last accepted
/// step (its output rows so far) and, when the solve stopped early, why. A request that fails
/// before the first step (bad options, a method that does not apply) gives no rows.
pub fn solve_partial(
    method: &mut dyn Stepper,
    sys: &mut dyn System,
    y0: &[f64],
    options: &Options,
    progress: &mut dyn FnMut(f64),
) -> (Solution, Option<SolveError>) {
    let n = sys.dim();
    let mut sol = Solution {
        method: method.name(),
        t: Vec::new(),
        y: Vec::new(),
        dim: n,
        stats: Stats::default(),
        notes: Vec::new(),
    };
    let outcome = solve_into(method, sys, y0, options, progress, &mut sol);
    sol.stats = method.stats();
    sol.notes.extend(method.notes());
    if let Some(note) = growth_note(&sol) {
        sol.notes.push(note);
    }
    (sol, outcome.err())
}

fn solve_into(
    method: &mut dyn Stepper,
    sys: &mut dyn System,
    y0: &[f64],
    options: &Options,
    progress: &mut dyn FnMut(f64),
    sol: &mut Solution,
) -> Result<(), SolveError> {
    check_options(options, sys.dim(), y0)?;
    if let Some(span) = sys.time_span()
        && !span.covers(options.t0, options.t_end)
    {
        return Err(SolveError::OutsideTimeSpan {
            t0: options.t0,
            t_end: options.t_end,
            span,
        });
    }
    method.start(sys, y0, options)?;
    // The first row is the state the method starts from: y0 made consistent where the
    // equations constrain it (massless coordinates under the Newmark family).
    push(sol, options.t0, method.y());
    let mut switching = if options.locate_switches {
        Switching::start(sys, &*method, options.t_end - options.t0)?
    } else {
        None
    };
    let outcome = steps(method, sys, options, progress, sol, switching.as_mut());
    if let Some(sw) = &switching {
        sol.notes.extend(sw.notes(sys, method.name()));
    }
    outcome
}

/// The stepping loop of [`solve_into`], from the first row on.
fn steps(
    method: &mut dyn Stepper,
    sys: &mut dyn System,
    options: &Options,
    progress: &mut dyn FnMut(f64),
    sol: &mut Solution,
    mut switching: Option<&mut Switching>,
) -> Result<(), SolveError> {
    let mut buf = vec![0.0; sys.dim()];
    let mut next_grid = 1u64;
    // Where the current steps must end: t_end, or a switch that a step crossed.
    let mut stop = options.t_end;
    // Output at every step with no switch to look for: a method may take many steps at once.
    let batched = switching.is_none() && options.output == Output::Steps;
    while method.t() < options.t_end {
        if batched {
            // Within the budget: the step that exceeds it is a single step below, reported
            // before its row is written.
            let limit = options.max_steps.saturating_sub(method.stats().steps);
            let taken = method.steps_into(options.t_end, limit.min(STEPS_PER_CALL), sol);
            if taken > 0 {
                check_step(sys, method, options)?;
                progress(method.t());
                continue;
            }
        }
        method.step(sys, stop)?;
        let t = method.t();
        check_step(sys, method, options)?;
        if let Some(sw) = switching.as_deref_mut()
            && let Verdict::RetakeTo(t_switch) = sw.after_step(method, sys)?
        {
            stop = t_switch;
            continue;
        }
        if t >= stop {
            stop = options.t_end;
        }
        match options.output {
            Output::Steps => push(sol, t, method.y()),
            Output::Refine(k) => {
                let t0 = method.t_prev();
                for i in 1..k {
                    let ti = t0 + (t - t0) * i as f64 / k as f64;
                    method.interpolate(ti, &mut buf);
                    push(sol, ti, &buf);
                }
                push(sol, t, method.y());
            }
            Output::Every(s) => loop {
                // Grid points strictly inside the span; t_end itself is written at the end.
                let tg = options.t0 + s * next_grid as f64;
                if tg > t || tg >= options.t_end - 1e-9 * s {
                    break;
                }
                method.interpolate(tg, &mut buf);
                push(sol, tg, &buf);
                next_grid += 1;
            },
        }
        progress(t);
    }
    if matches!(options.output, Output::Every(_)) {
        push(sol, method.t(), method.y());
    }
    Ok(())
}

fn push(sol: &mut Solution, t: f64, y: &[f64]) {
    sol.t.push(t);
    sol.y.extend_from_slice(y);
}

fn check_options(o: &Options, n: usize, y0: &[f64]) -> Result<(), SolveError> {
    let bad = |what: String| Err(SolveError::Unsupported(what));
    if y0.len() != n {
        return bad(format!(
            "the initial state has {} values for a system of {n}",
            y0.len()
        ));
    }
    if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
        return bad(format!("the initial value of component {i} is {}", y0[i]));
    }
    if !(o.t0.is_finite() && o.t_end.is_finite() && o.t_end > o.t0) {
        return bad(format!(
            "the time span [{}, {}] is empty or not finite; give `t_end` greater than the start time",
            o.t0, o.t_end
        ));
    }
    if !(o.rtol > 0.0 && o.rtol.is_finite() && o.atol > 0.0 && o.atol.is_finite()) {
        return bad(format!(
            "tolerances must be positive and finite (rtol {}, atol {})",
            o.rtol, o.atol
        ));
    }
    if o.rtol < 100.0 * f64::EPSILON {
        return bad(format!(
            "rtol {} is below what double precision can deliver; use at least 1e-13",
            o.rtol
        ));
    }
    if let Some(h) = o.dt
        && !(h > 0.0 && h.is_finite())
    {
        return bad(format!("`dt` must be positive and finite, not {h}"));
    }
    if let Some(h) = o.max_dt
        && !(h > 0.0 && h.is_finite())
    {
        return bad(format!(
            "the maximum step must be positive and finite, not {h}"
        ));
    }
    match o.output {
        Output::Every(s) if !(s > 0.0 && s.is_finite()) => bad(format!(
            "`output_step` must be positive and finite, not {s}"
        )),
        Output::Every(s) if (o.t_end - o.t0) / s > 1e8 => bad(format!(
            "`output_step` {s} asks for more than 10^8 output rows over [{}, {}]",
            o.t0, o.t_end
        )),
        Output::Refine(0) => bad("Refine must be at least 1".into()),
        _ => Ok(()),
    }
}

/// After a step: its state is finite and the step budget not exceeded.
fn check_step(sys: &dyn System, method: &dyn Stepper, options: &Options) -> Result<(), SolveError> {
    let (t, y) = (method.t(), method.y());
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite {
            t,
            h: t - method.t_prev(),
            component: sys.label(i),
            value: y[i],
            hint: String::new(),
        });
    }
    let steps = method.stats().steps;
    if steps > options.max_steps {
        return Err(SolveError::TooManySteps {
            t,
            h: t - method.t_prev(),
            steps,
        });
    }
    Ok(())
}

/// A sentence when the state grew without bound over the run (by more than 10³): the running
/// maximum of log‖y‖ over the second half of the output is fitted against t (exponential
/// growth, an unstable mode) and against log t (polynomial growth, secular drift of a
/// coordinate with no restoring force); the better fit, when good, is reported. The fit takes
/// the running maximum at up to [`GROWTH_POINTS`] evenly spaced rows; the maximum itself sees
/// every row.
fn growth_note(sol: &Solution) -> Option<String> {
    let m = sol.t.len();
    if m < 8 {
        return None;
    }
    // ‖y‖², so that a row costs no square root; a logarithm is taken only per fitted point.
    let squared = |k: usize| sol.state(k).iter().map(|v| v * v).sum::<f64>();
    let first = (0..m).map(squared).find(|&v| v > 0.0)?;
    let last = squared(m - 1);
    if last.is_nan() || last <= 1e6 * first {
        return None;
    }
    let half = m / 2;
    let stride = (m - half).div_ceil(GROWTH_POINTS);
    let mut points = Vec::with_capacity(GROWTH_POINTS);
    let mut peak: f64 = 0.0;
    for start in (half..m).step_by(stride) {
        let end = (start + stride).min(m);
        for k in start..end {
            peak = peak.max(squared(k));
        }
        let t = sol.t[end - 1];
        if peak > 0.0 && t > 0.0 {
            points.push((t, 0.5 * peak.ln()));
        }
    }
    let growth = (last / first).sqrt();
    let exponential = fit(points.iter().copied())?;
    let power = fit(points.iter().map(|&(t, l)| (t.ln(), l)))?;
    if exponential.1 >= power.1 && exponential.1 >= 0.98 && exponential.0 > 0.0 {
        let rate = exponential.0;
        Some(format!(
            "the solution diverges exponentially: its size grew by a factor of {:.3e} and grows like e^({:.4} t) (doubling every {:.4} s) over the second half of the run; the model is unstable, see `sulky modes`",
            growth,
            rate,
            std::f64::consts::LN_2 / rate
        ))
    } else if power.1 >= 0.98 && power.0 > 0.0 {
        Some(format!(
            "the solution grows without bound like t^{:.2} (its size grew by a factor of {:.3e}): secular drift, typically a coordinate with no restoring force under a net force or initial velocity; see `sulky modes`",
            power.0, growth
        ))
    } else {
        None
    }
}

/// Least-squares line through the points: (slope, r²).
fn fit(points: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    let (mut sx, mut sy, mut sxx, mut sxy, mut syy, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y) in points {
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
        n += 1.0;
    }
    let vx = sxx - sx * sx / n;
    let vy = syy - sy * sy / n;
    let cov = sxy - sx * sy / n;
    if !(vx > 0.0 && vy > 0.0) {
        return None;
    }
    Some((cov / vx, cov * cov / (vx * vy)))
}

/// The weighted RMS norm Hairer's codes use: sqrt(mean((e_i / (atol + rtol·max(|y_i|, |z_i|)))²)).
pub(crate) fn rms_norm(err: &[f64], y: &[f64], z: &[f64], rtol: f64, atol: f64) -> f64 {
    let n = err.len().max(1) as f64;
    let s: f64 = err
        .iter()
        .zip(y.iter().zip(z))
        .map(|(e, (a, b))| {
            let w = e / (atol + rtol * a.abs().max(b.abs()));
            w * w
        })
        .sum();
    (s / n).sqrt()
}

/// The component with the largest weighted error (for diagnostics).
pub(crate) fn worst(err: &[f64], y: &[f64], rtol: f64, atol: f64) -> usize {
    let mut best = (0, -1.0);
    for (i, (e, a)) in err.iter().zip(y).enumerate() {
        let w = (e / (atol + rtol * a.abs())).abs();
        if w > best.1 || w.is_nan() {
            best = (i, w);
        }
    }
    best.0
}

/// The end of the next step of a fixed-step method on the grid t0 + k·h (computed from k, not
/// accumulated, so rounding never adds a sliver of a step) and the step to use: (t_new, h).
/// The last step ends at t_end exactly.
pub(crate) fn next_grid_time(t0: f64, h: f64, done: u64, t: f64, t_end: f64) -> (f64, f64) {
    let next = t0 + h * (done + 1) as f64;
    if next >= t_end - 1e-9 * h {
        let last = t_end - t;
        (
            t_end,
            if (last - h).abs() <= 1e-9 * h {
                h
            } else {
                last
            },
        )
    } else {
        // Interior steps are exactly h (so a linear model is factorised once) when t is on the
        // grid; the grid time differs from t + h by rounding only. Off the grid (after a
        // halved step), the step returns to it.
        let back = next - t;
        (
            next,
            if (back - h).abs() <= 1e-9 * h {
                h
            } else {
                back
            },
        )
    }
}

/// Buffers for [`initial_step`], each of the system's length.
pub(crate) struct InitialStepWork<'a> {
    /// y0 + h0·f0.
    pub trial: &'a mut [f64],
    /// f at the trial point.
    pub f1: &'a mut [f64],
    /// f1 − f0.
    pub diff: &'a mut [f64],
}

/// Hairer's starting step (Hairer, Nørsett and Wanner, Solving ODEs I, §II.4): balance
/// ‖y0‖/‖f0‖ against a difference estimate of the second derivative, in the weighted RMS norm.
/// Costs one evaluation of f, counted in `evaluations`.
#[allow(
    clippy::too_many_arguments,
    reason = "the state, its tolerances and its limits"
)]
pub(crate) fn initial_step(
    sys: &mut dyn System,
    t: f64,
    y: &[f64],
    f0: &[f64],
    (rtol, atol): (f64, f64),
    h_max: f64,
    t_end: f64,
    work: InitialStepWork<'_>,
    evaluations: &mut u64,
) -> Result<f64, SolveError> {
    let n = y.len();
    let rms = |v: &[f64]| {
        let s: f64 = (0..n)
            .map(|i| (v[i] / (atol + rtol * y[i].abs())).powi(2))
            .sum();
        (s / n.max(1) as f64).sqrt()
    };
    let d0 = rms(y);
    let d1 = rms(f0);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(h_max).min(t_end - t);
    for i in 0..n {
        work.trial[i] = y[i] + h0 * f0[i];
    }
    sys.rhs(t + h0, work.trial, work.f1)
        .map_err(|e| SolveError::evaluation(t, e))?;
    *evaluations += 1;
    for i in 0..n {
        work.diff[i] = work.f1[i] - f0[i];
    }
    let d2 = rms(work.diff) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(h_max))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solution of two components with the given size at each time.
    fn sized(t: &[f64], size: impl Fn(f64) -> f64) -> Solution {
        let y = t
            .iter()
            .flat_map(|&t| {
                let (s, c) = (3.0 * t).sin_cos();
                [size(t) * s, size(t) * c]
            })
            .collect();
        Solution {
            method: "test",
            t: t.to_vec(),
            y,
            dim: 2,
            stats: Stats::default(),
            notes: Vec::new(),
        }
    }

    /// The number after `prefix` in `note`.
    fn after(note: &str, prefix: &str) -> f64 {
        let rest = &note[note.find(prefix).unwrap_or_else(|| panic!("{note}")) + prefix.len()..];
        let end = rest.find([' ', ')']).unwrap_or(rest.len());
        rest[..end]
            .parse()
            .unwrap_or_else(|e| panic!("{note}: {e}"))
    }

    /// The growth note's rate and power are the ones the size follows, whether the fit takes
    /// every row of the second half (1,000 rows) or 1,024 of them (a million rows); a size that
    /// grew by less than 10³ gets no note.
    #[test]
    fn the_growth_note_finds_the_rate_and_the_power() {
        for rows in [1_001, 1_000_001] {
            let t: Vec<f64> = (0..rows)
                .map(|k| 10.0 * k as f64 / (rows - 1) as f64)
                .collect();
            let rate = after(
                &growth_note(&sized(&t, |t| 2.0 * (1.7 * t).exp())).unwrap(),
                "e^(",
            );
            assert!((rate - 1.7).abs() < 1e-3, "{rows} rows: rate {rate}");
            let power = after(
                &growth_note(&sized(&t, |t| 1e-3 + t.powi(3))).unwrap(),
                "like t^",
            );
            assert!((power - 3.0).abs() < 0.02, "{rows} rows: power {power}");
            assert_eq!(growth_note(&sized(&t, |t| 1.0 + 90.0 * t)), None);
        }
    }
}
