//! Columns of a simulation besides the coordinates and rates: accelerations, component forces
//! and energies (`sulky_mech::Quantity`), evaluated at every output row from the state there,
//! the accelerations the equations give, t and the parameters.

use sulky_expr::{Leaf, Tape, TapeWorkspace};
use sulky_mech::Equations;
use sulky_model::Model;
use sulky_units::Dim;

use crate::plan::Simulation;
use sulky_system::Mechanical;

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
    pub fn new(eqs: &mut Equations, model: &Model, texts: &[String]) -> Result<Outputs, String> {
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
            .map_err(|e| format!("`{}` cannot be evaluated from the state", e.name))?;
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
    ) -> Result<Vec<Vec<f64>>, String> {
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
                    .map_err(|e| format!("the accelerations at t = {t}: {e}"))?;
                slots[2 * n..3 * n].copy_from_slice(&acceleration);
            }
            slots[3 * n] = t;
            self.tape.eval(&slots, &mut self.ws, &mut out);
            for (k, (column, &v)) in columns.iter_mut().zip(&out).enumerate() {
                if !v.is_finite() {
                    let why = if self.reads_accelerations && acceleration.iter().any(|a| a.is_nan())
                    {
                        format!(
                            " (it reads the acceleration of a coordinate with no mass: {} {} none of {} own)",
                            mech.massless().join(", "),
                            if mech.massless().len() == 1 {
                                "has"
                            } else {
                                "have"
                            },
                            if mech.massless().len() == 1 {
                                "its"
                            } else {
                                "their"
                            },
                        )
                    } else {
                        String::new()
                    };
                    return Err(format!(
                        "`{}` is {} at t = {t}{why}",
                        self.names[k],
                        sulky_expr::shortest(v)
                    ));
                }
                column.push(v);
            }
        }
        Ok(columns)
    }
}
