//! Columns of a simulation besides the coordinates and rates: accelerations, component forces
//! and energies (`sulky_mech::Quantity`), evaluated at every output row from the state there,
//! the accelerations the equations give, t and the parameters.

use sulky_expr::{Leaf, Tape, TapeWorkspace};
use sulky_mech::{Equations, QuantityError};
use sulky_model::Model;
use sulky_units::Dim;

use crate::plan::Simulation;
use sulky_system::{EvalError, Mechanical};

/// An output column that cannot be read, compiled or evaluated along a trajectory.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OutputError {
    /// The quantity cannot be read (an unknown name, component or syntax).
    #[error("{0}")]
    Quantity(#[from] QuantityError),
    /// The quantity reads something that is not part of the state, t or the parameters.
    #[error("`{name}` cannot be evaluated from the state")]
    NotFromState {
        /// What it reads.
        name: String,
    },
    /// The accelerations, which the quantity reads, cannot be computed at a row.
    #[error("the accelerations at t = {t}: {source}")]
    Accelerations {
        /// The row's time.
        t: f64,
        /// Why.
        #[source]
        source: EvalError,
    },
    /// The quantity is NaN or infinite at a row.
    #[error(
        "`{name}` is {} at t = {t}{}",
        sulky_expr::shortest(*.value),
        massless_note(.massless.as_deref())
    )]
    NotFinite {
        /// The quantity as written.
        name: String,
        /// Its value.
        value: f64,
        /// The row's time.
        t: f64,
        /// When the value comes from the acceleration of a coordinate with no mass: the
        /// model's massless coordinates.
        massless: Option<Vec<String>>,
    },
}

/// The explanation of a non-finite output read from the accelerations of massless coordinates.
fn massless_note(massless: Option<&[String]>) -> String {
    let Some(massless) = massless else {
        return String::new();
    };
    let one = massless.len() == 1;
    format!(
        " (it reads the acceleration of a coordinate with no mass: {} {} none of {} own)",
        massless.join(", "),
        if one { "has" } else { "have" },
        if one { "its" } else { "their" },
    )
}

/// Compiled output quantities.
#[derive(Clone, Debug)]
pub struct Outputs {
    names: Vec<String>,
    dims: Vec<Option<Dim>>,
    /// Over `[q, q', q'', t, parameters]`.
    tape: Tape,
    ws: TapeWorkspace,
    reads_accelerations: bool,
    n: usize,
}

impl Outputs {
    /// Reads and compiles `texts` (each a quantity: `zs''`, `force(arm-left)`, `kinetic`, or
    /// an expression of them).
    pub fn new(
        eqs: &mut Equations,
        model: &Model,
        texts: &[String],
    ) -> Result<Outputs, OutputError> {
        let n = eqs.coordinates.len();
        let mut exprs = Vec::with_capacity(texts.len());
        let mut dims = Vec::with_capacity(texts.len());
        let mut reads_accelerations = false;
        for text in texts {
            let q = eqs.quantity(model, text)?;
            reads_accelerations |= q.reads_accelerations;
            exprs.push(q.expr);
            dims.push(q.dim);
        }
        let mut leaves: Vec<Leaf> = eqs.coordinate_leaves(0);
        leaves.extend(eqs.coordinate_leaves(1));
        leaves.extend(eqs.coordinate_leaves(2));
        leaves.push(Leaf::Time);
        let names: Vec<String> = eqs.parameters.iter().map(|(p, _)| p.clone()).collect();
        for p in &names {
            leaves.push(eqs.pool.sym_leaf(p, 0));
        }
        let tape = Tape::compile(&eqs.pool, &exprs, &leaves)
            .map_err(|e| OutputError::NotFromState { name: e.name })?;
        Ok(Outputs {
            names: texts.to_vec(),
            dims,
            ws: tape.workspace(),
            tape,
            reads_accelerations,
            n,
        })
    }

    /// The quantities as given, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Their dimensions (`None` where unknown or under `units: none`).
    pub fn dims(&self) -> &[Option<Dim>] {
        &self.dims
    }

    /// Each quantity over the rows of `sim` (one vector per quantity), with `mech`'s current
    /// parameters; the accelerations come from `mech`'s equations at each row.
    pub fn evaluate(
        &mut self,
        mech: &mut Mechanical,
        sim: &Simulation,
    ) -> Result<Vec<Vec<f64>>, OutputError> {
        let n = self.n;
        let parameters: Vec<f64> = mech.parameters().iter().map(|&(_, v)| v).collect();
        let mut slots = vec![0.0; 3 * n + 1 + parameters.len()];
        slots[3 * n + 1..].copy_from_slice(&parameters);
        let mut out = vec![0.0; self.names.len()];
        let mut columns = vec![Vec::with_capacity(sim.t.len()); self.names.len()];
        let mut acceleration = vec![0.0; n];
        for (row, &t) in sim.t.iter().enumerate() {
            let state = &sim.states[row * 2 * n..(row + 1) * 2 * n];
            slots[..2 * n].copy_from_slice(state);
            if self.reads_accelerations {
                mech.accelerations_at(t, &state[..n], &state[n..], &mut acceleration)
                    .map_err(|source| OutputError::Accelerations { t, source })?;
                slots[2 * n..3 * n].copy_from_slice(&acceleration);
            }
            slots[3 * n] = t;
            self.tape.eval(&slots, &mut self.ws, &mut out);
            for (k, (column, &v)) in columns.iter_mut().zip(&out).enumerate() {
                if !v.is_finite() {
                    let massless = (self.reads_accelerations
                        && acceleration.iter().any(|a| a.is_nan()))
                    .then(|| mech.massless());
                    return Err(OutputError::NotFinite {
                        name: self.names[k].clone(),
                        value: v,
                        t,
                        massless,
                    });
                }
                column.push(v);
            }
        }
        Ok(columns)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_errors_name_the_quantity_and_the_time() {
        let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 4}\ncoordinates: {x: {initial: 0.5}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: spring, name: spring, between: [x, 0], stiffness: k}\n";
        let model = sulky_model::load_str(src, "sdof.yaml", &[]).unwrap();
        let mut eqs = sulky_mech::derive(&model).unwrap();
        let e = Outputs::new(&mut eqs, &model, &["force(arm)".to_string()]).unwrap_err();
        assert!(
            matches!(&e, OutputError::Quantity(QuantityError::UnknownComponent { component, .. }) if component == "arm"),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("force(arm): there is no component `arm`"),
            "{e}"
        );
        // log(x) at x = 0.5 cos(2t) is NaN once x is negative.
        let columns = ["log(x)".to_string()];
        let mut outputs = Outputs::new(&mut eqs, &model, &columns).unwrap();
        let mut mech = Mechanical::new(&mut eqs).unwrap();
        let settings = crate::Settings {
            t_end: 2.0,
            output_step: Some(0.5),
            ..Default::default()
        };
        let sim = crate::simulate(&mut mech, &settings, &mut |_| {}).unwrap();
        let e = outputs.evaluate(&mut mech, &sim).unwrap_err();
        assert!(
            matches!(&e, OutputError::NotFinite { name, value, t, massless: None }
                if name == "log(x)" && value.is_nan() && (*t - 1.0).abs() < 1e-12),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "`log(x)` is NaN at t = 1");
    }
}
