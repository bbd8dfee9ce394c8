//! Where the equations stop being smooth: the switching functions of a model.
//!
//! `abs(x)`, `sign(x)`, `min(a, b)` and `max(a, b)` in the residuals (or in an input's
//! definition) change their formula where x, or a − b, changes sign: a one-sided spring
//! `min(stretch, 0)`, a bump stop, a tyre that lifts off, Coulomb friction `sign(v)`. Each
//! such argument is a *switching function* g(t, q, q'); [`Switches`] compiles them into one
//! tape over the model's slots, so that the integrators can find the instant a g crosses
//! zero on their dense output and end the step there (`sulky_ode`'s driver), instead of
//! stepping across the kink at reduced order.
//!
//! Arguments that are functions of the parameters alone never change sign and are left out;
//! so are those that contain an acceleration q'' (not known at an interpolated state).

use std::collections::HashMap;

use sulky_expr::{Expr, Func, Leaf, Node, Pool, Tape, TapeWorkspace};

use crate::error::{CompileError, EvalError};

/// The compiled switching functions of a model.
#[derive(Clone, Debug)]
pub(super) struct Switches {
    tape: Tape,
    ws: TapeWorkspace,
    /// Each function as text, for what a solve reports.
    labels: Vec<String>,
    /// Whether a function depends on the state (q or q'), not on t and the inputs alone.
    on_state: bool,
}

impl Switches {
    /// The switching functions of `roots` (the residuals and the input definitions), over
    /// `leaves` (the slots `[q, q', q'', u, u', u'', t, parameters]`, the parameters from
    /// `t_slot + 1` on); `None` when there are none.
    pub(super) fn compile(
        pool: &mut Pool,
        roots: &[Expr],
        leaves: &[Leaf],
        n: usize,
        t_slot: usize,
    ) -> Result<Option<Switches>, CompileError> {
        let index: HashMap<Leaf, usize> = leaves.iter().enumerate().map(|(i, &l)| (l, i)).collect();
        let mut arguments = Vec::new();
        let mut on_state = false;
        for e in pool.topological(roots) {
            let Node::Call(f, args) = pool.node(e) else {
                continue;
            };
            let args = args.to_vec();
            let g = match f {
                Func::Abs | Func::Sign => args[0],
                Func::Min | Func::Max => pool.sub(args[0], args[1]),
                _ => continue,
            };
            let slots: Vec<usize> = pool
                .leaves(&[g])
                .iter()
                .filter_map(|l| index.get(l).copied())
                .collect();
            let varies = slots.iter().any(|&s| s <= t_slot);
            let accelerates = slots.iter().any(|&s| (2 * n..3 * n).contains(&s));
            if varies && !accelerates && !arguments.contains(&g) {
                on_state |= slots.iter().any(|&s| s < 2 * n);
                arguments.push(g);
            }
        }
        if arguments.is_empty() {
            return Ok(None);
        }
        let tape = Tape::compile_split(pool, &arguments, leaves, t_slot + 1).map_err(|e| {
            CompileError::Undefined {
                place: "a switching function",
                name: e.name,
                expected: "defined",
            }
        })?;
        Ok(Some(Switches {
            ws: tape.workspace(),
            labels: arguments.iter().map(|&g| pool.to_text(g)).collect(),
            on_state,
            tape,
        }))
    }

    /// Whether a switch depends on the state: the model is then not linear, whatever its
    /// tangents say (sign(x') differentiates to zero).
    pub(super) fn on_state(&self) -> bool {
        self.on_state
    }

    pub(super) fn len(&self) -> usize {
        self.labels.len()
    }

    pub(super) fn label(&self, i: usize) -> String {
        self.labels[i].clone()
    }

    /// Takes the parameters' values (the slots after t).
    pub(super) fn set_parameters(&mut self, parameters: &[f64]) {
        self.tape.set_fixed(parameters, &mut self.ws);
    }

    /// g at the state in `slots` (q, q', the inputs and t set, up to and with `t_slot`).
    pub(super) fn eval(
        &mut self,
        slots: &[f64],
        t_slot: usize,
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        self.tape.eval_varying(&slots[..=t_slot], &mut self.ws, out);
        match out.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(EvalError(format!(
                "the switching function {} is {} at t = {}",
                self.labels[i], out[i], slots[t_slot]
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Mechanical, System};

    fn compiled(components: &str) -> Mechanical {
        let text = format!(
            "sulky: 1\nname: t\nunits: none\nparameters:\n  k: 4\n  c: 3\ncoordinates:\n  x: {{initial: 1}}\ncomponents:\n  - {{type: mass, coordinate: x, value: 1}}\n{components}"
        );
        let model = sulky_model::load_str(&text, "t.yaml", &[]).unwrap();
        Mechanical::new(&mut sulky_mech::derive(&model).unwrap()).unwrap()
    }

    #[test]
    fn the_arguments_of_abs_sign_min_and_max_are_the_switches() {
        let mut mech = compiled(concat!(
            "  - {type: spring, between: [x, 0], potential: \"1/2*k*min(stretch, 0.5)^2\"}\n",
            "  - {type: force, at: x, value: \"-sign(x') + abs(sin(t)) + max(c, 1)\"}\n",
        ));
        // max(c, 1) depends on a parameter alone: it never switches.
        assert_eq!(mech.switch_count(), 3);
        let mut labels: Vec<String> = (0..3).map(|i| mech.switch_label(i)).collect();
        labels.sort();
        assert_eq!(labels, ["sin(t)", "x - 1/2", "x'"]);
        assert!(!mech.is_linear());
        let mut g = [0.0; 3];
        mech.switches(2.0, &[1.25, -3.0], &mut g).unwrap();
        let value = |label: &str| g[(0..3).find(|&i| mech.switch_label(i) == label).unwrap()];
        // Exact in binary (and sin itself): bit for bit.
        assert_eq!(value("x - 1/2").to_bits(), 0.75f64.to_bits());
        assert_eq!(value("x'").to_bits(), (-3.0f64).to_bits());
        assert_eq!(value("sin(t)").to_bits(), 2.0f64.sin().to_bits());
    }

    #[test]
    fn a_switch_in_time_alone_leaves_a_linear_model_linear() {
        let mech = compiled(concat!(
            "  - {type: spring, between: [x, 0], stiffness: k}\n",
            "  - {type: force, at: x, value: \"sign(sin(t))\"}\n",
        ));
        assert_eq!(mech.switch_count(), 1);
        assert!(mech.is_linear());
        let smooth = compiled("  - {type: spring, between: [x, 0], stiffness: k}\n");
        assert_eq!(smooth.switch_count(), 0);
    }
}
