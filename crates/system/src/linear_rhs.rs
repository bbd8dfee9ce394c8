//! The right-hand side of a linear system with numeric coefficients.
//!
//! A linear model with constant coefficients whose forcing splits into a constant, a ramp and
//! sinusoids has, once its parameters are set, the first-order form
//!
//! ```text
//! y' = A·y + c + d·t + Σ_r (s_r·sin(ω_r·t) + k_r·cos(ω_r·t))
//! ```
//!
//! with every coefficient a number ([`LinearRhs`], which [`crate::System::linear_rhs`] gives).
//! [`crate::Mechanical`] evaluates that through its general machinery: the forcing's
//! coefficients in the residual's rows, sparse products by rows, the division by the mass, a
//! finiteness check and a dispatch on the model's form at every call. Methods that specialise
//! small linear systems (Dormand–Prince's fixed-size form, `sulky_ode::dopri5`) take this form
//! instead and compile it into arithmetic of their own.

use crate::linalg::Dense;

/// f(t, y) = A·y + c + d·t + Σ_r (s_r·sin(ω_r·t) + k_r·cos(ω_r·t)), every coefficient a number.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearRhs {
    /// A (state × state).
    pub a: Dense,
    /// c.
    pub constant: Vec<f64>,
    /// d (all zero when there is no ramp).
    pub slope: Vec<f64>,
    /// The sinusoids, one per rate ω_r.
    pub waves: Vec<Wave>,
}

/// s·sin(ω·t) + k·cos(ω·t), by state component.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    /// ω.
    pub rate: f64,
    /// s.
    pub on_sin: Vec<f64>,
    /// k.
    pub on_cos: Vec<f64>,
}

impl LinearRhs {
    /// The number of states.
    pub fn dim(&self) -> usize {
        self.a.n()
    }

    /// f(t, y), summed as the fixed-size form sums it (for systems of any size, and for tests).
    pub fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.dim();
        dy.copy_from_slice(&self.constant);
        for i in 0..n {
            dy[i] += self.slope[i] * t;
        }
        for w in &self.waves {
            let (sin, cos) = (w.rate * t).sin_cos();
            for i in 0..n {
                dy[i] += w.on_sin[i] * sin + w.on_cos[i] * cos;
            }
        }
        for j in 0..n {
            for i in 0..n {
                dy[i] += self.a[(i, j)] * y[j];
            }
        }
    }

    /// Whether every coefficient is finite and the vectors have the state's length.
    pub fn is_consistent(&self) -> bool {
        let n = self.dim();
        let finite = |v: &[f64]| v.len() == n && v.iter().all(|x| x.is_finite());
        self.a.as_slice().iter().all(|x| x.is_finite())
            && finite(&self.constant)
            && finite(&self.slope)
            && self
                .waves
                .iter()
                .all(|w| w.rate.is_finite() && finite(&w.on_sin) && finite(&w.on_cos))
    }
}
