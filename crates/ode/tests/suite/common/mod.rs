//! Shared helpers: load a model from the repository and compile it.

#![allow(dead_code, reason = "each test file uses part of it")]

use sulky_mech::Equations;
use sulky_system::{EvalError, Mechanical, System};

/// The derived equations of `models/<path>`.
pub fn equations(path: &str) -> Equations {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    let model = sulky_model::load_file(std::path::Path::new(&file), &[])
        .unwrap_or_else(|e| panic!("{file}: {e:?}"));
    sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{file}: {e:?}"))
}

/// The derived equations of a model given as text, with `units: none`.
pub fn equations_text(yaml: &str) -> Equations {
    let model = sulky_model::load_str(yaml, "test.yaml", &[]).unwrap_or_else(|e| panic!("{e:?}"));
    sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{e:?}"))
}

/// A compiled model.
pub fn mechanical(path: &str) -> (Mechanical, Equations) {
    let mut eqs = equations(path);
    let mech = Mechanical::new(&mut eqs).expect("compiles");
    (mech, eqs)
}

/// A system seen through `rhs` alone, so that Dormand–Prince takes its general path rather
/// than the fixed-size linear form (`System::linear_rhs`).
pub struct General<'a>(pub &'a mut Mechanical);

impl System for General<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        self.0.rhs(t, y, dy)
    }

    fn label(&self, i: usize) -> String {
        self.0.label(i)
    }
}
