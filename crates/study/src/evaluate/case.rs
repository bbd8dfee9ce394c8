//! One case at a time, for what the batched paths do not cover: the general simulation with
//! the metrics' tapes over its output, the steady state from a fit of the forcing on
//! [1, t, sin ω_j t, cos ω_j t] and one complex solve per frequency, and the modal metrics.

use sulky_system::linalg::complex::ComplexLu;

use super::*;

impl Evaluator {
    /// The metric values of one case through the general path.
    pub(super) fn evaluate_one(&mut self, values: &[f64]) -> Result<Values, CaseError> {
        self.set_case(values)?;
        let changed: Vec<(&str, f64)> = self
            .swept
            .iter()
            .chain(&self.derived)
            .map(|&k| (self.parameters[k].0.as_str(), self.parameters[k].1))
            .collect();
        self.mech.set_parameters(&changed)?;
        let parts = self.reductions.len();
        let mut part_values = vec![0.0; parts];
        let mut done = vec![false; parts];
        if self.path == Path::Simulation {
            let sim = simulate(&mut self.mech, &self.settings, &mut |_| {})?;
            let n = sim.coordinates.len();
            let p0 = 2 * n + 1;
            for (k, (_, v)) in self.parameters.iter().enumerate() {
                self.slots[p0 + k] = *v;
            }
            let mut acc = vec![(f64::NEG_INFINITY, 0.0, 0usize); parts];
            let mut out = [0.0];
            let a0 = p0 + self.parameters.len();
            let mut acceleration = vec![0.0; n];
            for red in self.reductions.iter_mut().flatten() {
                if let Reduce::WeightedRms(filter) = &mut red.kind {
                    filter.reset();
                }
            }
            let any_weighted = self
                .reductions
                .iter()
                .flatten()
                .any(|r| matches!(r.kind, Reduce::WeightedRms(_)));
            for (row, &t) in sim.t.iter().enumerate() {
                // A weighting filter runs through the settling window too.
                if t < self.settle && !any_weighted {
                    continue;
                }
                let state = &sim.states[row * 2 * n..(row + 1) * 2 * n];
                self.slots[..2 * n].copy_from_slice(state);
                self.slots[2 * n] = t;
                if self.reads_accelerations {
                    self.mech
                        .accelerations_at(t, &state[..n], &state[n..], &mut acceleration)?;
                    self.slots[a0..a0 + n].copy_from_slice(&acceleration);
                }
                for (j, red) in self.reductions.iter_mut().enumerate() {
                    if let Some(r) = red {
                        r.tape.eval(&self.slots, &mut r.ws, &mut out);
                        let mut v = out[0];
                        if !v.is_finite() {
                            let massless = (self.reads_accelerations
                                && acceleration.iter().any(|a| a.is_nan()))
                            .then(|| self.mech.massless());
                            return Err(CaseError::NotFinite {
                                expression: r.text.clone(),
                                value: v,
                                t,
                                massless,
                            });
                        }
                        if let Reduce::WeightedRms(filter) = &mut r.kind {
                            v = filter.step(v);
                        }
                        if t < self.settle {
                            continue;
                        }
                        let a = &mut acc[j];
                        a.0 = a.0.max(v);
                        a.1 += v * v;
                        a.2 += 1;
                    }
                }
            }
            for (j, red) in self.reductions.iter().enumerate() {
                if let Some(r) = red {
                    let (peak, sum, count) = acc[j];
                    if count == 0 {
                        return Err(CaseError::NothingAfterSettle {
                            settle: self.settle,
                            t_end: self.settings.t_end,
                        });
                    }
                    part_values[j] = match r.kind {
                        Reduce::Peak => peak,
                        Reduce::Rms | Reduce::WeightedRms(_) => (sum / count as f64).sqrt(),
                    };
                    done[j] = true;
                }
            }
        }
        if self.amplitude_of.iter().any(Option::is_some) {
            let amplitudes = self.steady_state_amplitudes()?;
            for (j, a) in self.amplitude_of.iter().enumerate() {
                if let Some(i) = a {
                    part_values[j] = amplitudes[*i][usize::from(self.amplitude_order[j])];
                    done[j] = true;
                }
            }
        }
        if done.iter().any(|d| !d) {
            let (max_re, min_zeta) = self.eigen_metrics()?;
            let mut k = 0;
            for m in &self.metrics {
                for part in &m.parts {
                    match part {
                        Part::MaxReEigenvalue => part_values[k] = max_re,
                        Part::MinDampingRatio => {
                            part_values[k] = min_zeta.ok_or(CaseError::NoOscillatingMode)?;
                        }
                        _ => {}
                    }
                    k += 1;
                }
            }
        }
        self.combine(&part_values)
    }

    /// The forcing's coefficients on [1, t, sin ω_j t, cos ω_j t] for the current parameters,
    /// into `self.fit`: a full least-squares fit (checked at independent points) for the first
    /// case and whenever the frequencies may have changed; otherwise (and for the first case
    /// too) interpolation at the cached sample times, checked at one more time.
    fn forcing_coefficients(&mut self, t_end: f64) -> Result<(), CaseError> {
        let n = self.mech.coordinates().len();
        if let (Some(c), Some(fit)) = (self.interpolation.as_mut(), self.fit.as_mut()) {
            let nb = c.times.len();
            for (s, &t) in c.times.iter().enumerate() {
                self.mech.forcing(t, &mut c.samples[s])?;
            }
            for i in 0..n {
                for s in 0..nb {
                    c.column[s] = c.samples[s][i];
                }
                c.lu.solve(&mut c.column, &mut c.scratch);
                for b in 0..nb {
                    fit.coefficients.set(i, b, c.column[b]);
                }
            }
            self.mech.forcing(c.check_time, &mut c.check)?;
            let scale = fit
                .coefficients
                .data
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            let ok = (0..n).all(|i| {
                let value: f64 = (0..nb)
                    .map(|b| fit.coefficients.get(i, b) * c.check_basis[b])
                    .sum();
                (value - c.check[i]).abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE)
            });
            return if ok { Ok(()) } else { Err(NOT_HARMONIC) };
        }
        let h = self
            .mech
            .harmonic_forcing(0.0, t_end)?
            .ok_or(NOT_HARMONIC)?;
        let w = h.frequencies.clone();
        self.fit = Some(Fit {
            frequencies: h.frequencies,
            coefficients: h.coefficients,
        });
        if !self.frequencies_fixed {
            return Ok(());
        }
        let nb = 2 + 2 * w.len();
        let (times, check_time) = family::sample_times(nb, t_end);
        let mut phi = sulky_system::linalg::Dense::zeros(nb);
        let mut row = vec![0.0; nb];
        for (s, &t) in times.iter().enumerate() {
            sulky_system::harmonic::basis(&w, t, &mut row);
            phi.row_mut(s).copy_from_slice(&row);
        }
        let mut lu = sulky_system::linalg::Lu::new(nb);
        if lu.factor(&phi).is_err() {
            return Ok(());
        }
        let mut check_basis = vec![0.0; nb];
        sulky_system::harmonic::basis(&w, check_time, &mut check_basis);
        self.interpolation = Some(Interpolation {
            times,
            lu,
            check_time,
            check_basis,
            samples: vec![vec![0.0; n]; nb],
            column: vec![0.0; nb],
            scratch: vec![0.0; nb],
            check: vec![0.0; n],
        });
        // This case too goes through the interpolation, so every case is computed the same
        // way whichever thread (and so whichever first case) built the cache.
        self.forcing_coefficients(t_end)
    }

    /// Σ_ω |X(ω)| per coordinate, X = (K − ω²M + iωC)⁻¹ F̂.
    /// Per coordinate, the steady-state amplitude of the coordinate, its rate and its
    /// acceleration: Σ_j ω_j^order·|X_j| over the forcing's frequencies.
    pub(super) fn steady_state_amplitudes(&mut self) -> Result<Vec<[f64; 3]>, CaseError> {
        let (m, c, k) = self.mech.matrices()?;
        let n = m.nrows();
        let t_end = self.settings.t_end.max(1.0);
        self.forcing_coefficients(t_end)?;
        // Invariant: `forcing_coefficients` leaves a fit whenever it succeeds.
        let h = self.fit.as_ref().expect("the forcing was fitted");
        let coefficient = |i: usize, b: usize| h.coefficients.get(i, b);
        // A ramp that the fit's rounding cannot explain (relative to the forcing's size over
        // the window) means there is no steady state.
        let scale = h
            .coefficients
            .data
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        if (0..n).any(|i| coefficient(i, 1).abs() * t_end > 1e-9 * scale) {
            return Err(CaseError::Ramp);
        }
        let mut total = vec![[0.0; 3]; n];
        // K − ω²M + iωC column-major, the complex solver's layout.
        let mut a = vec![c64::new(0.0, 0.0); n * n];
        let mut b = vec![c64::new(0.0, 0.0); n];
        let mut lu = ComplexLu::new(n);
        for (j, &w) in h.frequencies.iter().enumerate() {
            for r in 0..n {
                for s in 0..n {
                    a[r + s * n] = c64::new(k[(r, s)] - w * w * m[(r, s)], w * c[(r, s)]);
                }
                // a sin ωt + b cos ωt = Re[(b − i a) e^{iωt}].
                let (sa, cb) = (coefficient(r, 2 + 2 * j), coefficient(r, 3 + 2 * j));
                b[r] = c64::new(cb, -sa);
            }
            // The size of the dynamic stiffness before its parts cancel.
            let scale = (0..n * n)
                .map(|e| {
                    let (r, s) = (e / n, e % n);
                    k[(r, s)].abs() + w * w * m[(r, s)].abs() + w * c[(r, s)].abs()
                })
                .fold(0.0, f64::max);
            if lu.factor_solve(&mut a, &mut b, scale).is_err() {
                return Err(CaseError::Singular { omega: w });
            }
            for (t, x) in total.iter_mut().zip(&b) {
                let a = family::magnitude(*x);
                t[0] += a;
                t[1] += w * a;
                t[2] += w * w * a;
            }
        }
        Ok(total)
    }

    /// The largest real part among the finite eigenvalues of the first-order system, and the
    /// smallest damping ratio among its oscillating modes (sulky-modal).
    fn eigen_metrics(&mut self) -> Result<(f64, Option<f64>), CaseError> {
        let (m, c, k) = self.mech.matrices().map_err(CaseError::ModalMatrices)?;
        let names: Vec<&str> = self.mech.coordinates().iter().map(String::as_str).collect();
        let system =
            sulky_modal::System::from_dense("case", &names, m.as_ref(), c.as_ref(), k.as_ref())?;
        let analysis = sulky_modal::analyse(&system, &sulky_modal::Settings::default())?;
        let max_re = analysis
            .eigenvalues
            .iter()
            .filter_map(|e| e.value.map(|z| z.re))
            .fold(f64::NEG_INFINITY, f64::max);
        let min_zeta = analysis
            .modes
            .iter()
            .filter_map(|m| m.damping_ratio)
            .min_by(f64::total_cmp);
        Ok((max_re, min_zeta))
    }
}
