//! Undamped modes: Kφ = ω²Mφ, with mass-normalised shapes (ΦᵀMΦ = I, ΦᵀKΦ = diag(ω²)).

use faer::Mat;

use crate::eigen::symmetric_eigen;
use crate::error::ModalError;
use crate::lanczos::lowest_modes;
use crate::linalg::asymmetry;
use crate::modes::Settings;
use crate::system::System;

/// Natural frequencies and mass-normalised mode shapes of Kφ = ω²Mφ.
#[derive(Clone, Debug)]
pub struct UndampedModes {
    /// Coordinate names: the rows of `shapes`.
    pub coordinates: Vec<String>,
    /// ω² in (rad/s)², ascending; negative for a static instability.
    pub omega_squared: Vec<f64>,
    /// One mass-normalised shape per column (largest entry positive).
    pub shapes: Mat<f64>,
    /// ‖K‖/‖M‖, the size that "ω² ≈ 0" is measured against.
    pub(crate) scale: f64,
}

impl UndampedModes {
    /// How many modes.
    pub fn len(&self) -> usize {
        self.omega_squared.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.omega_squared.is_empty()
    }

    /// ω in rad/s per mode: `None` where ω² < 0 (no real frequency: the mode diverges), 0 for
    /// rigid-body modes (|ω²| below 1e-9 of ‖K‖/‖M‖).
    pub fn natural_frequencies(&self) -> Vec<Option<f64>> {
        self.omega_squared
            .iter()
            .map(|&w2| {
                if w2.abs() <= 1e-9 * self.scale {
                    Some(0.0)
                } else if w2 > 0.0 {
                    Some(w2.sqrt())
                } else {
                    None
                }
            })
            .collect()
    }

    /// Natural frequencies in Hz (see [`natural_frequencies`](Self::natural_frequencies)).
    pub fn frequencies_hz(&self) -> Vec<Option<f64>> {
        self.natural_frequencies()
            .into_iter()
            .map(|w| w.map(|w| w / (2.0 * std::f64::consts::PI)))
            .collect()
    }

    /// Shape `j` as (coordinate, entry) pairs.
    pub fn shape(&self, j: usize) -> Vec<(&str, f64)> {
        self.coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), self.shapes[(i, j)]))
            .collect()
    }
}

/// Every undamped mode, dense (C is not used): K must be symmetric and M symmetric positive
/// definite. For massless coordinates or asymmetric matrices use [`analyse`](crate::analyse),
/// which handles both.
pub fn undamped_modes(system: &System) -> Result<UndampedModes, ModalError> {
    let d = system.dense();
    let names = &system.coordinates;
    for (label, a) in [("K", &d.k), ("M", &d.m)] {
        if let Some((i, j, _)) = asymmetry(a.as_ref(), 1e-12) {
            return Err(ModalError::Matrices(format!(
                "{label} is not symmetric ({label}[{}][{}] = {}, {label}[{}][{}] = {}), so Kφ = ω²Mφ has no symmetric solution\n  = help: `sulky modes` analyses asymmetric models through the state matrix",
                names[i],
                names[j],
                a[(i, j)],
                names[j],
                names[i],
                a[(j, i)]
            )));
        }
    }
    let Some(found) = symmetric_eigen(d.m.as_ref(), d.k.as_ref())? else {
        let massless: Vec<&str> = (0..system.len())
            .filter(|&i| (0..system.len()).all(|j| d.m[(i, j)] == 0.0))
            .map(|i| names[i].as_str())
            .collect();
        return Err(ModalError::Matrices(if massless.is_empty() {
            "M is not positive definite (a mass or inertia is negative?), so the undamped problem Kφ = ω²Mφ is not defined\n  = help: check the signs of the masses and inertias".to_string()
        } else {
            format!(
                "M is singular: {} {} no mass or inertia, so Kφ = ω²Mφ has infinite eigenvalues\n  = help: `sulky modes` handles massless coordinates with the generalised eigenproblem",
                crate::modes::list(&massless),
                if massless.len() == 1 { "has" } else { "have" }
            )
        }));
    };
    let (nk, nm) = (d.k.norm_l2(), d.m.norm_l2());
    Ok(UndampedModes {
        coordinates: names.clone(),
        omega_squared: (0..found.mu.len())
            .map(|j| found.omega_squared(j))
            .collect(),
        shapes: found.phi,
        scale: if nk > 0.0 { nk / nm } else { 1.0 },
    })
}

/// The `count` lowest undamped modes by shift-invert Lanczos on faer's sparse Cholesky, for
/// models too large for dense eigenvalues (the 10,000-mass chain). K and M must be symmetric
/// and M positive definite.
pub fn lowest_undamped_modes(system: &System, count: usize) -> Result<UndampedModes, ModalError> {
    if count == 0 {
        return Err(ModalError::Settings("count must be at least 1".into()));
    }
    lowest_modes(system, count, &Settings::default())
}
