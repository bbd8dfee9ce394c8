//! The local stage of the passive search: bounded Nelder–Mead in the unit cube of fractions,
//! restarted with a fresh simplex until a restart stops improving (see the parent module).

use super::*;

/// The local search's settings.
pub(super) struct Local<'a, 'b> {
    pub(super) space: &'a Space<'b>,
    /// The first simplex's edge, in fractions of each range.
    pub(super) step: f64,
    pub(super) x_tol: f64,
    pub(super) f_tol: f64,
    /// The floor under the relative value tolerance.
    pub(super) f_floor: f64,
    /// Evaluations allowed.
    pub(super) budget: usize,
}

impl Local<'_, '_> {
    /// Nelder–Mead from `from`, restarted with a fresh simplex until a restart stops improving.
    pub(super) fn run<F: FnMut(&[f64]) -> Result<f64, String>>(
        &self,
        obj: &mut Counted<F>,
        from: Point,
    ) -> Result<Start, BoundError> {
        let start_evaluations = obj.evaluations;
        let mut best = from.clone();
        let mut restarts = 0;
        let mut converged;
        let mut size = self.step;
        loop {
            let left = self
                .budget
                .saturating_sub(obj.evaluations - start_evaluations);
            let (p, ok) = self.simplex(obj, &best, size, left)?;
            converged = ok;
            let improved = best.value - p.value > self.tolerance(p.value);
            if p.value <= best.value {
                best = p;
            }
            if !converged || !improved || restarts >= 8 {
                break;
            }
            restarts += 1;
            // A fresh, smaller simplex around the new best point.
            size = (size * 0.5).max(100.0 * self.x_tol);
        }
        Ok(Start {
            from,
            to: best,
            evaluations: obj.evaluations - start_evaluations,
            restarts,
            converged,
        })
    }

    /// The value criterion at a best value f: relative, with the absolute floor.
    fn tolerance(&self, f: f64) -> f64 {
        self.f_tol * f.abs() + self.f_floor
    }

    /// One Nelder–Mead run in the unit cube; (best point, converged).
    fn simplex<F: FnMut(&[f64]) -> Result<f64, String>>(
        &self,
        obj: &mut Counted<F>,
        start: &Point,
        size: f64,
        budget: usize,
    ) -> Result<(Point, bool), BoundError> {
        let d = start.fractions.len();
        let used0 = obj.evaluations;
        let project = |x: &mut Vec<f64>| x.iter_mut().for_each(|v| *v = v.clamp(0.0, 1.0));
        let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(d + 1);
        simplex.push((start.fractions.clone(), start.value));
        for i in 0..d {
            let mut x = start.fractions.clone();
            x[i] = if x[i] + size <= 1.0 {
                x[i] + size
            } else {
                x[i] - size
            };
            project(&mut x);
            let (_, v) = obj.at(self.space, &x)?;
            simplex.push((x, v));
        }
        let sort = |s: &mut Vec<(Vec<f64>, f64)>| {
            // Stable, so ties keep their order and the run is reproducible.
            s.sort_by(|a, b| a.1.total_cmp(&b.1));
        };
        let point = |s: &[f64], v: f64| -> Result<Point, BoundError> {
            let (values, _) = self.space.values(s)?;
            Ok(Point {
                fractions: s.to_vec(),
                values,
                value: v,
            })
        };
        loop {
            sort(&mut simplex);
            let (best, worst) = (simplex[0].1, simplex[d].1);
            let spread_x = simplex[1..]
                .iter()
                .flat_map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()))
                .fold(0.0f64, f64::max);
            let spread_f = if worst.is_finite() {
                worst - best
            } else {
                f64::INFINITY
            };
            if spread_x <= self.x_tol && spread_f <= self.tolerance(best) {
                return Ok((point(&simplex[0].0, best)?, true));
            }
            if obj.evaluations - used0 >= budget {
                return Ok((point(&simplex[0].0, best)?, false));
            }
            let mut centroid = vec![0.0; d];
            for (x, _) in &simplex[..d] {
                for (c, v) in centroid.iter_mut().zip(x) {
                    *c += v / d as f64;
                }
            }
            let along = |t: f64| -> Vec<f64> {
                let mut x: Vec<f64> = centroid
                    .iter()
                    .zip(&simplex[d].0)
                    .map(|(c, w)| c + t * (c - w))
                    .collect();
                project(&mut x);
                x
            };
            let xr = along(1.0);
            let (_, fr) = obj.at(self.space, &xr)?;
            if fr < simplex[0].1 {
                let xe = along(2.0);
                let (_, fe) = obj.at(self.space, &xe)?;
                simplex[d] = if fe < fr { (xe, fe) } else { (xr, fr) };
                continue;
            }
            if fr < simplex[d - 1].1 {
                simplex[d] = (xr, fr);
                continue;
            }
            // Contraction: outside when the reflection beat the worst point, else inside.
            let (xc, fc) = if fr < simplex[d].1 {
                let x = along(0.5);
                let (_, v) = obj.at(self.space, &x)?;
                (x, v)
            } else {
                let x = along(-0.5);
                let (_, v) = obj.at(self.space, &x)?;
                (x, v)
            };
            if fc < simplex[d].1.min(fr) {
                simplex[d] = (xc, fc);
                continue;
            }
            // Shrink towards the best point.
            let x0 = simplex[0].0.clone();
            for entry in simplex.iter_mut().skip(1) {
                let mut x: Vec<f64> = x0
                    .iter()
                    .zip(&entry.0)
                    .map(|(b, v)| b + 0.5 * (v - b))
                    .collect();
                project(&mut x);
                let (_, v) = obj.at(self.space, &x)?;
                *entry = (x, v);
            }
        }
    }
}
