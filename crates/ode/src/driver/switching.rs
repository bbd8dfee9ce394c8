//! Ending steps on switches: event location for equations that are not smooth.
//!
//! A one-sided spring `min(x, 0)`, a bump stop or a tyre that leaves the road makes f(t, y)
//! change formula where a *switching function* g(t, y) crosses zero ([`System::switches`]).
//! A step that straddles that instant integrates across a kink: its local error is no longer
//! O(h^(p+1)) but set by the kink, and an adaptive method can only shrink its steps around it
//! until the error test passes (a fixed-step method cannot do even that). The driver does
//! better. After every accepted step it evaluates g at the new state; when a component has
//! changed sign it
//!
//! 1. finds the earliest crossing t* on the step's dense output (Illinois' regula falsi on
//!    each function that changed sign, to a few ulp of t);
//! 2. takes the step back ([`Stepper::rewind`]) and integrates again to t* exactly, so that
//!    every step lies on one side of the switch, where f is smooth;
//! 3. repeats, on the new step's (now accurate) dense output, while the crossing is still
//!    found inside the step rather than at its end, at most [`MAX_RETAKES`] times.
//!
//! The next step then starts on the switch and integrates the other side's formula at the
//! method's full order. A step whose crossing lies within [`gap`] of either end is kept as
//! it is: the kink there costs nothing measurable.

use crate::error::SolveError;
use crate::solve::Stepper;
use sulky_system::System;

/// The most times one crossing is retaken before the step is kept as it is.
pub(crate) const MAX_RETAKES: u32 = 4;

/// Crossings of the same switch within [`CHATTER_SPAN`] of the solve's interval after which
/// the solve stops with [`SolveError::Chattering`].
pub(crate) const CHATTER_STEPS: u32 = 100;

/// See [`CHATTER_STEPS`].
pub(crate) const CHATTER_SPAN: f64 = 1e-6;

/// What the driver does with the step just taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// Keep it (no switch inside it, or one at its end).
    Keep,
    /// It was taken back; integrate again up to this time.
    RetakeTo(f64),
}

/// The switching functions' state along a solve.
pub(crate) struct Switching {
    /// g at the start of the next step, and scratch for g at a trial time.
    g: Vec<f64>,
    g_new: Vec<f64>,
    g_trial: Vec<f64>,
    /// The state at a trial time (dense output).
    y_trial: Vec<f64>,
    /// Retakes of the current crossing.
    retakes: u32,
    /// Steps ended on a switch, per switching function.
    located: Vec<u64>,
    /// Crossings left inside a step because the method cannot take one back.
    unlocated: u64,
    /// The last [`CHATTER_STEPS`] crossings kept: which switch, and when.
    recent: std::collections::VecDeque<(usize, f64)>,
    /// The length of the solve's interval.
    interval: f64,
}

impl Switching {
    /// Watching the switches of `sys` from the state the method starts from; `None` when the
    /// system has none.
    pub(crate) fn start(
        sys: &mut dyn System,
        method: &dyn Stepper,
        interval: f64,
    ) -> Result<Option<Switching>, SolveError> {
        let m = sys.switch_count();
        if m == 0 {
            return Ok(None);
        }
        let mut g = vec![0.0; m];
        let t = method.t();
        sys.switches(t, method.y(), &mut g)
            .map_err(|e| SolveError::evaluation(t, e))?;
        Ok(Some(Switching {
            g,
            g_new: vec![0.0; m],
            g_trial: vec![0.0; m],
            y_trial: vec![0.0; method.y().len()],
            retakes: 0,
            located: vec![0; m],
            unlocated: 0,
            recent: std::collections::VecDeque::with_capacity(CHATTER_STEPS as usize),
            interval,
        }))
    }

    /// Judges the step the method just took from `t_prev()` to `t()`.
    pub(crate) fn after_step(
        &mut self,
        method: &mut dyn Stepper,
        sys: &mut dyn System,
    ) -> Result<Verdict, SolveError> {
        let (t0, t1) = (method.t_prev(), method.t());
        sys.switches(t1, method.y(), &mut self.g_new)
            .map_err(|e| SolveError::evaluation(t1, e))?;
        let mut first: Option<(f64, usize)> = None;
        for i in 0..self.g.len() {
            if self.g[i] * self.g_new[i] < 0.0 {
                let root = self.crossing(method, sys, i, t0, t1)?;
                if first.is_none_or(|(t, _)| root < t) {
                    first = Some((root, i));
                }
            }
        }
        let Some((t_star, i)) = first else {
            self.keep();
            return Ok(Verdict::Keep);
        };
        let tol = gap(t1, t1 - t0);
        let ends_on_it = t1 - t_star <= tol;
        if !ends_on_it && t_star - t0 > tol && self.retakes < MAX_RETAKES && method.rewind() {
            self.retakes += 1;
            return Ok(Verdict::RetakeTo(t_star));
        }
        if ends_on_it || t_star - t0 <= tol || self.retakes > 0 {
            self.located[i] += 1;
        } else {
            self.unlocated += 1;
        }
        self.keep();
        self.chatter(sys, i, t_star)?;
        Ok(Verdict::Keep)
    }

    fn keep(&mut self) {
        std::mem::swap(&mut self.g, &mut self.g_new);
        self.retakes = 0;
    }

    /// Remembers a crossing of switch i at t; an error when the last [`CHATTER_STEPS`] were
    /// all of it and lie within [`CHATTER_SPAN`] of the interval: the steps have collapsed
    /// onto the switch.
    fn chatter(&mut self, sys: &dyn System, i: usize, t: f64) -> Result<(), SolveError> {
        if self.recent.len() == CHATTER_STEPS as usize {
            self.recent.pop_front();
        }
        self.recent.push_back((i, t));
        let from = self.recent[0].1;
        if self.recent.len() == CHATTER_STEPS as usize
            && t - from <= CHATTER_SPAN * self.interval
            && self.recent.iter().all(|&(j, _)| j == i)
        {
            return Err(SolveError::Chattering {
                t: from,
                switch: sys.switch_label(i),
                steps: CHATTER_STEPS,
                span: t - from,
            });
        }
        Ok(())
    }

    /// Where switching function i crosses zero in [t0, t1] on the method's dense output
    /// (its signs at the ends differ): Illinois' modified regula falsi, which keeps the
    /// superlinear convergence of the secant while always bracketing.
    fn crossing(
        &mut self,
        method: &dyn Stepper,
        sys: &mut dyn System,
        i: usize,
        t0: f64,
        t1: f64,
    ) -> Result<f64, SolveError> {
        let (mut a, mut b) = (t0, t1);
        let (mut ga, mut gb) = (self.g[i], self.g_new[i]);
        let mut side = 0i8;
        for _ in 0..100 {
            if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
                break;
            }
            let mut t = b - gb * (b - a) / (gb - ga);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            method.interpolate(t, &mut self.y_trial);
            sys.switches(t, &self.y_trial, &mut self.g_trial)
                .map_err(|e| SolveError::evaluation(t, e))?;
            let g = self.g_trial[i];
            if g == 0.0 {
                return Ok(t);
            }
            if (g < 0.0) == (gb < 0.0) {
                (b, gb) = (t, g);
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                (a, ga) = (t, g);
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
        }
        // The first time on the far side: the step retaken to it ends just past the switch.
        Ok(b)
    }

    /// What the solve should say: how many steps ended on each switch, and crossings that
    /// were stepped across.
    pub(crate) fn notes(&self, sys: &dyn System, method: &str) -> Vec<String> {
        let mut notes = Vec::new();
        let total: u64 = self.located.iter().sum();
        if total > 0 {
            let each: Vec<String> = self
                .located
                .iter()
                .enumerate()
                .filter(|&(_, &k)| k > 0)
                .map(|(i, k)| format!("{k} at {} = 0", sys.switch_label(i)))
                .collect();
            notes.push(format!(
                "{method} ended {total} step{} on a switch of the equations ({})",
                if total == 1 { "" } else { "s" },
                each.join(", ")
            ));
        }
        if self.unlocated > 0 {
            notes.push(format!(
                "{method} cannot take a step back, so it stepped across {} switch{} of the equations (where abs, sign, min or max changes formula) at reduced accuracy; dopri5, ode45, rodas4 and rk4 end their steps on them",
                self.unlocated,
                if self.unlocated == 1 { "" } else { "es" }
            ));
        }
        notes
    }
}

/// How close to a step's end a crossing counts as on it: a few ulp of t, of the step, or of
/// 1 s. Never below the shortest step the adaptive methods take (10 ε·max(|t|, 1), their
/// underflow test), so that a retake to a crossing just after a step's start is never a
/// step they refuse.
pub(crate) fn gap(t: f64, h: f64) -> f64 {
    64.0 * f64::EPSILON * t.abs().max(h.abs()).max(1.0)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_gap_is_above_the_adaptive_methods_shortest_step() {
        for (t, h) in [(1e-3, 1e-6), (0.0, 1e-12), (5.0, 0.1), (1e6, 1.0)] {
            assert!(super::gap(t, h) > 10.0 * f64::EPSILON * f64::abs(t).max(1.0));
        }
    }
}
