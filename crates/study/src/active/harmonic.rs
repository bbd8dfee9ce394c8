//! The harmonic actuator: a·sin ωt + b·cos ωt at the excitation frequency, chosen from the
//! steady state X = X_p + h·F̂ by a second-order cone program.

use sulky_system::linalg::complex::{ComplexLu, column_major, dynamic_scale};

use super::*;
use crate::conic::{Cone, Conic};

impl Setup<'_> {
    /// The objective signal's steady-state phasor at each frequency of `mech`'s forcing, with
    /// the frequencies.
    fn steady_state(&self, mech: &mut Mechanical, t1: f64) -> Result<Vec<(f64, C)>, ActiveError> {
        let fit = mech
            .harmonic_forcing(0.0, t1)
            .map_err(|e| error(self.flag(), format!("the forcing cannot be evaluated: {e}")))?
            .ok_or_else(|| {
                error(
                    self.flag(),
                    "the forcing is not a sum of sinusoids and constants, so there is no steady state: use `parametrisation` piecewise-linear with `t_end`",
                )
            })?;
        let n = self.eqs.coordinates.len();
        let scale = fit
            .coefficients
            .data
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        if (0..n).any(|i| fit.ramp(i).abs() * t1 > 1e-9 * scale) {
            return Err(error(
                self.flag(),
                "the forcing grows linearly in t, so there is no steady state: use `parametrisation` piecewise-linear",
            ));
        }
        let (m, c, k) = mech
            .matrices()
            .map_err(|e| error(About::Model, e.to_string()))?;
        let (m, c, k) = (
            column_major(m.as_ref()),
            column_major(c.as_ref()),
            column_major(k.as_ref()),
        );
        let i = self.objective.coordinate;
        let mut out = Vec::new();
        for (j, &w) in fit.frequencies.iter().enumerate() {
            let a = dynamic_stiffness(&m, &c, &k, w);
            let f: Vec<C> = (0..n)
                .map(|r| {
                    let (sa, cb) = fit.sin_cos(r, j);
                    phasor(sa, cb)
                })
                .collect();
            let x = solve_dynamic(a, f).ok_or_else(|| singular(w))?;
            out.push((w, self.rate(x[i], w)));
        }
        Ok(out)
    }

    fn rate(&self, x: C, w: f64) -> C {
        if self.objective.rate {
            C::new(0.0, w).mul(x)
        } else {
            x
        }
    }

    /// The value of the harmonic objective: the amplitude at ω (|x|) and the others.
    fn harmonic_value(&self, at_w: f64, others: &[f64]) -> f64 {
        match self.objective.reduce {
            Reduce::PeakAbs | Reduce::Peak => at_w + others.iter().sum::<f64>(),
            Reduce::Rms => ((at_w * at_w + others.iter().map(|v| v * v).sum::<f64>()) / 2.0).sqrt(),
        }
    }

    pub(super) fn harmonic(mut self) -> Result<Active, ActiveError> {
        // Invariant: `frequency(true)` returns an error, never `None`, when no frequency is found.
        let w0 = self.frequency(true)?.expect("required");
        let t1 = self
            .problem
            .settings
            .t_end
            .max(20.0 * std::f64::consts::TAU / w0);
        let mut base = self.base.clone();
        let base_ss = self.steady_state(&mut base, t1)?;
        let close = |w: f64| (w - w0).abs() <= 1e-9 * w0;
        let xp = base_ss
            .iter()
            .find(|(w, _)| close(*w))
            .map(|&(_, x)| x)
            .unwrap_or(C::new(0.0, 0.0));
        let others: Vec<f64> = base_ss
            .iter()
            .filter(|(w, _)| !close(*w))
            .map(|(_, x)| x.norm())
            .collect();
        if base_ss.iter().all(|(w, _)| !close(*w)) {
            self.notes.push(format!(
                "the forcing without the actuator has no component at ω = {w0} rad/s, so the actuator has nothing to cancel there"
            ));
        }
        // The passive case: the model as written.
        let (passive, passive_x) = if self.passive_is_base {
            (self.harmonic_value(xp.norm(), &others), xp)
        } else {
            let mut full = Mechanical::new(&mut self.eqs.clone())
                .map_err(|e| error(About::Model, format!("cannot be compiled: {e}")))?;
            let ss = self.steady_state(&mut full, t1)?;
            let at = ss
                .iter()
                .find(|(w, _)| close(*w))
                .map(|&(_, x)| x)
                .unwrap_or(C::new(0.0, 0.0));
            let rest: Vec<f64> = ss
                .iter()
                .filter(|(w, _)| !close(*w))
                .map(|(_, x)| x.norm())
                .collect();
            (self.harmonic_value(at.norm(), &rest), at)
        };
        // The actuator's frequency response at ω.
        let (m, c, k) = self
            .base
            .matrices()
            .map_err(|e| error(About::Model, e.to_string()))?;
        let (m, c, k) = (
            column_major(m.as_ref()),
            column_major(c.as_ref()),
            column_major(k.as_ref()),
        );
        let n = self.eqs.coordinates.len();
        let b: Vec<C> = (0..n)
            .map(|r| {
                C::new(
                    self.columns[0][r] - w0 * w0 * self.columns[2][r],
                    w0 * self.columns[1][r],
                )
            })
            .collect();
        let hx = solve_dynamic(dynamic_stiffness(&m, &c, &k, w0), b).ok_or_else(|| singular(w0))?;
        let h = self.rate(hx[self.objective.coordinate], w0);
        if h.norm() == 0.0 {
            return Err(error(
                About::Actuator(self.problem.actuator.clone()),
                format!(
                    "`{}` does not move `{}` at ω = {w0} rad/s (zero frequency response): choose another objective coordinate or actuator",
                    self.problem.actuator, self.objective.signal
                ),
            ));
        }
        // min t  s.t. ‖X/S‖ ≤ t, ‖w‖ ≤ 1, with F̂ = F_max·w and X = X_p + h F̂ scaled by S.
        let fmax = self.bound;
        let s = if xp.norm() > 0.0 {
            xp.norm()
        } else {
            h.norm() * fmax
        };
        let p = xp.scale(1.0 / s);
        let g = h.scale(fmax / s);
        let conic = Conic {
            n: 3,
            q: vec![1.0, 0.0, 0.0],
            p: vec![],
            a: vec![
                (0, 0, -1.0),
                (1, 1, -g.re),
                (1, 2, g.im),
                (2, 1, -g.im),
                (2, 2, -g.re),
                (4, 1, -1.0),
                (5, 2, -1.0),
            ],
            b: vec![0.0, p.re, p.im, 1.0, 0.0, 0.0],
            cones: vec![Cone::SecondOrder(3), Cone::SecondOrder(3)],
        };
        let solved = conic
            .solve()
            .map_err(|f| solver_error(f, &self.problem.limit.text))?;
        let mut z = C::new(solved.x[1], solved.x[2]).scale(fmax);
        // The interior-point solution may sit outside the disk by the solver's tolerance.
        if z.norm() > fmax {
            z = z.scale(fmax / z.norm());
        }
        let x_opt = xp.add(h.mul(z));
        let optimal = self.harmonic_value(x_opt.norm(), &others);
        let excitation = self.excitation(w0)?;
        // The response's scale, for telling a zero amplitude (no phase) from a small one.
        let scale_x = xp.norm().max(passive_x.norm()).max(h.norm() * fmax);
        let reference = excitation.as_ref().map(|(_, r)| *r);
        // The closed form: F̂ = −X_p/h, clipped to the disk.
        let mut zc = C::new(0.0, 0.0).sub(xp).div(h);
        if zc.norm() > fmax {
            zc = zc.scale(fmax / zc.norm());
        }
        let closed_form = ClosedForm {
            force: sinusoid(zc, reference, fmax),
            value: self.harmonic_value(xp.add(h.mul(zc)).norm(), &others),
        };
        let out_of_phase = reference.map(|r| {
            let d = C::new(0.0, 0.0).sub(r).scale(1.0 / r.norm());
            let hd = h.mul(d);
            let at = |amp: f64| self.harmonic_value(xp.add(hd.scale(amp)).norm(), &others);
            let best = (-(hd.conj().mul(xp)).re / (hd.norm() * hd.norm())).clamp(0.0, fmax) + 0.0;
            let value = at(fmax);
            OutOfPhase {
                force: sinusoid(d.scale(fmax), reference, fmax),
                value,
                reduction: 1.0 - value / passive,
                best_amplitude: best,
                best_value: at(best),
                response: Some(sinusoid(xp.add(hd.scale(fmax)), reference, scale_x)),
            }
        });
        let (sa, cb) = sin_cos(z);
        let force = Force::Harmonic {
            omega: w0,
            sin: sa,
            cos: cb,
        };
        self.notes.push(format!(
            "steady state at ω = {} rad/s: X = X_p + h·F̂ with X_p = {:.6e}{:+.6e}i and h = {:.6e}{:+.6e}i per unit force",
            short(w0),
            xp.re,
            xp.im,
            h.re,
            h.im
        ));
        Ok(Active {
            actuator: self.problem.actuator.clone(),
            bound: fmax,
            objective: self.objective.text.clone(),
            parametrisation: Parametrisation::Harmonic,
            frequency: Some(w0),
            excitation: excitation.map(|(name, r)| (name, sinusoid(r, None, 0.0))),
            passive,
            optimal,
            reduction: 1.0 - optimal / passive,
            force,
            fundamental: Some(sinusoid(z, reference, fmax)),
            response: Some(sinusoid(x_opt, reference, scale_x)),
            passive_response: Some(sinusoid(passive_x, reference, scale_x)),
            bound_active: z.norm() >= fmax * (1.0 - 1e-6),
            solver: solved.report,
            out_of_phase,
            closed_form: Some(closed_form),
            series: None,
            check: None,
            output_step: None,
            notes: self.notes,
        })
    }
}

/// A = K − ω²M + iωC from column-major M, C, K (the complex solver's layout), with the size
/// of its entries before cancellation ([`dynamic_scale`]).
fn dynamic_stiffness(m: &[f64], c: &[f64], k: &[f64], w: f64) -> (Vec<C>, f64) {
    let a = k
        .iter()
        .zip(m)
        .zip(c)
        .map(|((k, m), c)| C::new(k - w * w * m, w * c))
        .collect();
    (a, dynamic_scale(m, c, k, w))
}

/// Solves A x = b for A from [`dynamic_stiffness`] (the sweeps' complex solver); None when
/// A is singular.
fn solve_dynamic((mut a, scale): (Vec<C>, f64), mut b: Vec<C>) -> Option<Vec<C>> {
    ComplexLu::new(b.len())
        .factor_solve(&mut a, &mut b, scale)
        .ok()?;
    Some(b)
}
