//! The piecewise-linear actuator: nodal forces over the simulated window, chosen from the
//! superposition y = y_p + G·u by a linear program (peak) or a quadratic program (rms).

use super::*;
use crate::conic::{Cone, Conic};

impl Setup<'_> {
    pub(super) fn piecewise(mut self) -> Result<Active, ActiveError> {
        if self.columns[1]
            .iter()
            .chain(&self.columns[2])
            .any(|&v| v != 0.0)
        {
            return Err(error(
                self.flag(),
                format!(
                    "the actuator `{}` enters the equations through its rates ({}' or {}''), which a piecewise-linear force makes discontinuous: use `parametrisation` harmonic, or make it a force",
                    self.problem.actuator, self.problem.actuator, self.problem.actuator
                ),
            ));
        }
        let settings = self.problem.settings;
        let t_end = settings.t_end;
        let pieces = self.problem.pieces;
        if !(1..=100_000).contains(&pieces) {
            return Err(error(
                About::Pieces,
                format!("{pieces}: give from 1 to 100000 pieces"),
            ));
        }
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(error(
                About::TEnd,
                format!("{t_end}: give a positive end time"),
            ));
        }
        let h_node = t_end / pieces as f64;
        let per_piece = match settings.output_step {
            Some(h) if h > 0.0 && h.is_finite() => ((h_node / h).round() as usize).max(1),
            Some(h) => {
                return Err(error(
                    About::OutputStep,
                    format!("{h}: give a positive step"),
                ));
            }
            None => 2000usize.div_ceil(pieces),
        };
        let h_out = h_node / per_piece as f64;
        if let Some(h) = settings.output_step
            && (h - h_out).abs() > 1e-9 * h
        {
            self.notes.push(format!(
                "output step {} s instead of {h} s, so that the force's nodes fall on output points",
                short(h_out)
            ));
        }
        let points = pieces * per_piece + 1;
        if points > 2_000_000 {
            return Err(error(
                About::OutputStep,
                format!("{points} output points: give a larger `output_step` or fewer `pieces`"),
            ));
        }
        let rows: Vec<usize> = (0..points)
            .filter(|&k| k as f64 * h_out >= self.problem.settle - 1e-9 * h_out)
            .collect();
        if rows.is_empty() {
            return Err(error(
                About::Settle,
                format!(
                    "{} leaves no output point before the end of the window ({t_end} s)",
                    self.problem.settle
                ),
            ));
        }
        // The exact discretisation steps on the output grid (its step is --dt otherwise); the
        // other methods keep the step they were given.
        let exact = matches!(settings.method, Method::Auto | Method::Exact);
        let sim_settings = Settings {
            output_step: Some(h_out),
            dt: if exact { None } else { settings.dt },
            ..settings
        };
        let n = self.eqs.coordinates.len();
        let column = self.objective.coordinate + if self.objective.rate { n } else { 0 };
        let flag = self.flag();
        let run = |mech: &mut Mechanical, what: &str| -> Result<Vec<f64>, ActiveError> {
            let sim = simulate(mech, &sim_settings, &mut |_| {})
                .map_err(|e| error(flag.clone(), format!("the simulation {what} failed: {e}")))?;
            if sim.t.len() != points {
                return Err(error(
                    flag.clone(),
                    format!(
                        "the simulation {what} gave {} output points where {points} were expected on a step of {h_out} s",
                        sim.t.len()
                    ),
                ));
            }
            Ok(sim.series(column))
        };
        let mut base = self.base.clone();
        let y0 = run(&mut base, "with the actuator at zero")?;
        let y_passive = if self.passive_is_base {
            y0.clone()
        } else {
            let mut full = Mechanical::new(&mut self.eqs.clone())
                .map_err(|e| error(About::Model, format!("cannot be compiled: {e}")))?;
            run(&mut full, "of the model as written")?
        };
        // Column j of G: the response to hat j, from rest, by exact discretisation.
        let lti = self.base.linear_form().ok_or_else(|| {
            error(
                self.flag(),
                "the mass matrix is singular and cannot be reduced, so the model has no state-space form: use `parametrisation` harmonic",
            )
        })?;
        let d = lti.a.n();
        let state = (0..d)
            .find(|&i| System::label(&self.base, i) == self.objective.signal)
            .ok_or_else(|| {
                error(
                    About::Objective(self.objective.text.clone()),
                    format!(
                        "`{}` is a massless coordinate eliminated from the state (static condensation), so its response to the force is not a state: minimise a coordinate with mass, or use `parametrisation` harmonic",
                        self.objective.signal
                    ),
                )
            })?;
        let mut bu = vec![0.0; d];
        lti.b.mul_vec(&self.columns[0], &mut bu);
        let mut generator = sulky_system::linalg::Dense::zeros(d + 2);
        for i in 0..d {
            for j in 0..d {
                generator[(i, j)] = lti.a[(i, j)] * h_out;
            }
            generator[(i, d)] = bu[i] * h_out;
        }
        generator[(d, d + 1)] = 1.0;
        let phi = sulky_ode::expm::expm(&generator)
            .map_err(|e| error(self.flag(), format!("the matrix exponential failed: {e}")))?;
        let response = |u: &dyn Fn(usize) -> f64| -> Vec<f64> {
            let mut x = vec![0.0; d];
            let mut next = vec![0.0; d];
            let mut out = Vec::with_capacity(points);
            out.push(x[state]);
            for k in 0..points - 1 {
                let (uk, du) = (u(k), u(k + 1) - u(k));
                for (i, v) in next.iter_mut().enumerate() {
                    let row = phi.row(i);
                    *v = sulky_system::linalg::dot(&row[..d], &x) + row[d] * uk + row[d + 1] * du;
                }
                std::mem::swap(&mut x, &mut next);
                out.push(x[state]);
            }
            out
        };
        let m = per_piece as f64;
        let first = response(&|k| (1.0 - k as f64 / m).max(0.0));
        let hat = response(&|k| (1.0 - (k as f64 - m).abs() / m).max(0.0));
        let g = |k: usize, j: usize| -> f64 {
            if j == 0 {
                first[k]
            } else {
                let shift = (j - 1) * per_piece;
                if k >= shift { hat[k - shift] } else { 0.0 }
            }
        };
        // The problem, scaled: u = F_max·w, y = S·y'.
        let fmax = self.bound;
        let nu = pieces + 1;
        let peak = |y: &dyn Fn(usize) -> f64| rows.iter().fold(0.0f64, |a, &k| a.max(y(k).abs()));
        let scale = match peak(&|k| y0[k]) {
            s if s > 0.0 => s,
            _ => (peak(&|k| hat[k]) * fmax).max(f64::MIN_POSITIVE),
        };
        let mut conic = Conic::default();
        let box_rows = |conic: &mut Conic, start: usize| {
            for j in 0..nu {
                conic.a.push((start + 2 * j, j, 1.0));
                conic.a.push((start + 2 * j + 1, j, -1.0));
                conic.b.extend([1.0, 1.0]);
            }
        };
        match self.objective.reduce {
            Reduce::PeakAbs | Reduce::Peak => {
                let both = self.objective.reduce == Reduce::PeakAbs;
                conic.n = nu + 1;
                conic.q = vec![0.0; nu + 1];
                conic.q[nu] = 1.0;
                let mut row = 0;
                for &k in &rows {
                    let y = y0[k] / scale;
                    for sign in if both { &[1.0, -1.0][..] } else { &[1.0][..] } {
                        for j in 0..nu {
                            let v = g(k, j) * fmax / scale;
                            if v != 0.0 {
                                conic.a.push((row, j, sign * v));
                            }
                        }
                        conic.a.push((row, nu, -1.0));
                        conic.b.push(-sign * y);
                        row += 1;
                    }
                }
                box_rows(&mut conic, row);
                conic.cones = vec![Cone::Nonnegative(row + 2 * nu)];
            }
            Reduce::Rms => {
                // (1/K)‖y' + G'w‖² = ½ wᵀPw + qᵀw + const, P = (2/K) G'ᵀG', q = (2/K) G'ᵀy'.
                let kk = rows.len() as f64;
                conic.n = nu;
                let gk: Vec<Vec<f64>> = rows
                    .iter()
                    .map(|&k| (0..nu).map(|j| g(k, j) * fmax / scale).collect())
                    .collect();
                let mut q = vec![0.0; nu];
                let mut p = vec![vec![0.0; nu]; nu];
                for (r, &k) in gk.iter().zip(&rows) {
                    let y = y0[k] / scale;
                    for i in 0..nu {
                        if r[i] == 0.0 {
                            continue;
                        }
                        q[i] += 2.0 / kk * r[i] * y;
                        for j in i..nu {
                            p[i][j] += 2.0 / kk * r[i] * r[j];
                        }
                    }
                }
                conic.q = q;
                for (i, row) in p.iter().enumerate() {
                    for (j, &v) in row.iter().enumerate().skip(i) {
                        if v != 0.0 {
                            conic.p.push((i, j, v));
                        }
                    }
                }
                box_rows(&mut conic, 0);
                conic.cones = vec![Cone::Nonnegative(2 * nu)];
            }
        }
        let solved = conic
            .solve()
            .map_err(|f| solver_error(f, &self.problem.limit.text))?;
        let u: Vec<f64> = solved.x[..nu]
            .iter()
            .map(|w| (w * fmax).clamp(-fmax, fmax))
            .collect();
        let y: Vec<f64> = (0..points)
            .map(|k| y0[k] + (0..nu).map(|j| g(k, j) * u[j]).sum::<f64>())
            .collect();
        let optimal = self.objective.of(&y, &rows);
        let passive = self.objective.of(&y_passive, &rows);
        let times: Vec<f64> = (0..nu).map(|j| j as f64 * h_node).collect();
        let force = Force::PiecewiseLinear {
            times,
            values: u.clone(),
        };
        let t: Vec<f64> = (0..points).map(|k| k as f64 * h_out).collect();
        let force_series: Vec<f64> = t.iter().map(|&tk| force.at(tk)).collect();
        let w0 = self.frequency(false)?;
        let excitation = match w0 {
            Some(w) => self.excitation(w)?,
            None => None,
        };
        let reference = excitation.as_ref().map(|(_, r)| *r);
        let fundamental = w0.and_then(|w| {
            let samples = |tk: f64| Some(force.at(tk));
            // Over the objective's window, as a least-squares fit (it need not be exact).
            fundamental(&samples, w, &rows.iter().map(|&k| t[k]).collect::<Vec<_>>())
                .map(|(a, b)| sinusoid(phasor(a, b), reference, fmax))
        });
        let mut y_out_of_phase = None;
        let out_of_phase = match (w0, reference) {
            (Some(w), Some(r)) => {
                let d = C::new(0.0, 0.0).sub(r).scale(fmax / r.norm());
                let (sa, cb) = sin_cos(d);
                let oop = Force::Harmonic {
                    omega: w,
                    sin: sa,
                    cos: cb,
                };
                let mut mech = Mechanical::new(&mut with_definition(
                    &self.base_eqs,
                    self.actuator,
                    |pool| oop.expression(pool),
                ))
                .map_err(|e| error(About::Model, format!("cannot be compiled: {e}")))?;
                let y_oop = run(&mut mech, "with the out-of-phase force")?;
                let unit: Vec<f64> = y_oop.iter().zip(&y0).map(|(a, b)| (a - b) / fmax).collect();
                let at = |amp: f64| {
                    let y: Vec<f64> = y0.iter().zip(&unit).map(|(a, b)| a + amp * b).collect();
                    self.objective.of(&y, &rows)
                };
                let best = golden_section(&at, 0.0, fmax);
                let value = self.objective.of(&y_oop, &rows);
                let best_value = at(best);
                y_out_of_phase = Some(y_oop);
                Some(OutOfPhase {
                    force: sinusoid(d, reference, fmax),
                    value,
                    reduction: 1.0 - value / passive,
                    best_amplitude: best,
                    best_value,
                    response: None,
                })
            }
            _ => None,
        };
        let check =
            if self.problem.check {
                let mut eqs =
                    with_definition(self.eqs, self.actuator, |pool| force.expression(pool));
                let mut mech = Mechanical::new(&mut eqs)
                    .map_err(|e| error(About::Model, format!("cannot be compiled: {e}")))?;
                let s = Settings {
                    method: Method::Dopri5,
                    rtol: Some(1e-10),
                    atol: Some(1e-12),
                    output_step: Some(h_out),
                    dt: None,
                    ..settings
                };
                let sim = simulate(&mut mech, &s, &mut |_| {})
                    .map_err(|e| error(self.flag(), format!("the check simulation failed: {e}")))?;
                let ys = sim.series(column);
                let value = if ys.len() == points {
                    self.objective.of(&ys, &rows)
                } else {
                    f64::NAN
                };
                Some(Check {
                method:
                    "dopri5 (rtol 1e-10, atol 1e-12) with the optimal force written into the model"
                        .into(),
                value,
                // Relative to the optimum, or to a billionth of the passive value when the
                // optimum is (nearly) zero.
                relative_difference: (value - optimal).abs()
                    / optimal.abs().max(1e-9 * passive.abs()).max(f64::MIN_POSITIVE),
            })
            } else {
                None
            };
        self.notes.push(format!(
            "{pieces} pieces of {} s, {} output points from t = {} s (step {} s); the response to each hat by exact discretisation with a first-order hold",
            short(h_node),
            rows.len(),
            short(rows[0] as f64 * h_out),
            short(h_out)
        ));
        Ok(Active {
            actuator: self.problem.actuator.clone(),
            bound: fmax,
            objective: self.objective.text.clone(),
            parametrisation: Parametrisation::PiecewiseLinear,
            frequency: w0,
            excitation: excitation.map(|(name, r)| (name, sinusoid(r, None, 0.0))),
            passive,
            optimal,
            reduction: 1.0 - optimal / passive,
            force,
            fundamental,
            response: None,
            passive_response: None,
            bound_active: u.iter().any(|v| v.abs() >= fmax * (1.0 - 1e-6)),
            solver: solved.report,
            out_of_phase,
            closed_form: None,
            series: Some(Series {
                t,
                passive: y_passive,
                optimal: y,
                force: force_series,
                out_of_phase: y_out_of_phase,
            }),
            check,
            output_step: Some(h_out),
            notes: self.notes,
        })
    }
}

/// The least-squares sin and cos coefficients of `f` at ω over `times` (with an offset).
fn fundamental(f: &dyn Fn(f64) -> Option<f64>, w: f64, times: &[f64]) -> Option<(f64, f64)> {
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for &t in times {
        let y = f(t)?;
        let phi = [1.0, (w * t).sin(), (w * t).cos()];
        for i in 0..3 {
            r[i] += phi[i] * y;
            for j in 0..3 {
                m[i][j] += phi[i] * phi[j];
            }
        }
    }
    solve3(m, r).map(|c| (c[1], c[2]))
}

/// The minimum of a convex function on [lo, hi] by golden-section search.
fn golden_section(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let ratio = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if (b - a) <= 1e-12 * hi.abs().max(1e-300) {
            break;
        }
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    let mid = 0.5 * (a + b);
    // The ends themselves, since the best amplitude is often the bound.
    [lo, mid, hi]
        .into_iter()
        .min_by(|x, y| f(*x).total_cmp(&f(*y)))
        .unwrap_or(mid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_kink_and_an_end() {
        let v = golden_section(&|x| (x - 0.3).abs(), 0.0, 1.0);
        assert!((v - 0.3).abs() < 1e-9);
        let e = golden_section(&|x| -x, 0.0, 2.0);
        assert_eq!(e.to_bits(), 2.0f64.to_bits());
    }
}
