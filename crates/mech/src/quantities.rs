//! Quantities besides the coordinates and rates, for outputs and metrics: accelerations `x''`,
//! the force in a component `force(NAME)` (a spring's k·stretch or dV/dstretch, a damper's
//! c·stretch', a force's value), the energy stored in one `energy(NAME)` (a mass's, inertia's
//! or wheel's kinetic energy, a spring's or gravity's potential energy), and the totals
//! `kinetic` and `potential`, in any expression of them with the coordinates, rates, t and the
//! parameters (`abs(force(arm-left))/m`). Each becomes an expression of q, q', q'', t and the
//! parameters: the inputs are replaced by their definitions, so a spring to the road reads the
//! road's profile at t.

use std::collections::HashMap;

use sulky_expr::{Expr, Leaf, NoUnits, Scope};
use sulky_model::{ComponentKind, Model};
use sulky_units::Dim;

use crate::assemble::EvaluationError;
use crate::derive::Lowering;
use crate::equations::Equations;

/// A quantity that cannot be read, or its linearisation evaluated. Each message names the
/// quantity as written (or the component) and what to write instead.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QuantityError {
    /// The text is not an expression (the parser's or the lowering's reason).
    #[error("`{text}`: {reason}")]
    Syntax {
        /// The quantity as written.
        text: String,
        /// Why it cannot be read.
        reason: String,
    },
    /// A name that is none of the things a quantity may read.
    #[error(
        "`{text}`: `{name}{}` is not a coordinate, a rate (x'), an acceleration (x''), t, a parameter, force(NAME), energy(NAME), kinetic or potential",
        "'".repeat(usize::from(*.order))
    )]
    UnknownName {
        /// The quantity as written.
        text: String,
        /// The unknown name.
        name: String,
        /// Its derivative order (1 for `y'`).
        order: u8,
    },
    /// `force(` or `energy(` without its `)`.
    #[error("`{text}`: the `(` after `{call}` is never closed")]
    Unclosed {
        /// The quantity as written.
        text: String,
        /// `force` or `energy`.
        call: String,
    },
    /// `kinetic` or `potential` in a model written as equations (which has no energies).
    #[error(
        "`{text}`: `{total}` is the total {total} energy, and this model's equations are written by hand (no energies); use energy(NAME) of a component, or write the energy as an expression"
    )]
    NoEnergies {
        /// The quantity as written.
        text: String,
        /// `kinetic` or `potential`.
        total: String,
    },
    /// `force(NAME)` or `energy(NAME)` in a model that has no components.
    #[error(
        "{call}({component}): the model has no components (its equations are written directly)"
    )]
    NoComponents {
        /// `force` or `energy`.
        call: String,
        /// The name given.
        component: String,
    },
    /// `force(NAME)` or `energy(NAME)` of a component the model does not have.
    #[error(
        "{call}({component}): there is no component `{component}`; the components are {}",
        .components.join(", ")
    )]
    UnknownComponent {
        /// `force` or `energy`.
        call: String,
        /// The name given.
        component: String,
        /// The model's components.
        components: Vec<String>,
    },
    /// `force(NAME)` of a component that carries no force of its own (a mass, a wheel).
    #[error(
        "force({component}): `{component}` is a {kind}; force(NAME) is the force in a spring, a damper or a force component (use energy({component}) for what it stores)"
    )]
    NoForce {
        /// The component.
        component: String,
        /// Its kind as written in YAML (`mass`, `inertia`, ...).
        kind: &'static str,
    },
    /// `energy(NAME)` of a component that stores none (a damper, a force).
    #[error("energy({component}): a {kind} stores no energy; force({component}) is its force")]
    NoEnergy {
        /// The component.
        component: String,
        /// Its kind as written in YAML (`damper` or `force`).
        kind: &'static str,
    },
    /// The component's expressions cannot be lowered (the first problem).
    #[error("{call}({component}): {reason}")]
    Component {
        /// `force` or `energy`.
        call: String,
        /// The component.
        component: String,
        /// The first problem found.
        reason: String,
    },
    /// Inputs defined from one another in a cycle, so that they cannot be replaced.
    #[error("the inputs are defined from one another in a cycle")]
    InputCycle,
    /// A derivative of the quantity has no finite value at the point of a linearisation.
    #[error("{0}")]
    Evaluation(#[from] EvaluationError),
}

/// A quantity ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// As written.
    pub text: String,
    /// Its expression in the equations' pool, of q, q', q'', t and the parameters.
    pub expr: Expr,
    /// Its dimension (`None` when unknown or under `units: none`).
    pub dim: Option<Dim>,
    /// Whether it reads accelerations (then q'' must be computed for each sample).
    pub reads_accelerations: bool,
}

impl Equations {
    /// Reads `text` (see the module); errors name the component or symbol and the fix.
    pub fn quantity(&mut self, model: &Model, text: &str) -> Result<Quantity, QuantityError> {
        self.read_quantity(model, text, false)
    }

    /// [`Equations::quantity`] with the inputs kept as symbols (u, u', u''), for a response
    /// to an input.
    pub fn quantity_with_inputs(
        &mut self,
        model: &Model,
        text: &str,
    ) -> Result<Quantity, QuantityError> {
        self.read_quantity(model, text, true)
    }

    fn read_quantity(
        &mut self,
        model: &Model,
        text: &str,
        keep_inputs: bool,
    ) -> Result<Quantity, QuantityError> {
        let mut placeholders: Vec<(String, Expr, Option<Dim>)> = Vec::new();
        let rewritten = self.replace_calls(model, text, &mut placeholders)?;
        let coordinates = self.coordinates.clone();
        let inputs = self.inputs.clone();
        let varying = |n: &str| coordinates.iter().any(|c| c == n) || inputs.iter().any(|u| u == n);
        // Parameters may index families (`x[N]`).
        let parameters = self.parameters.clone();
        let index = |n: &str| parameters.iter().find(|(p, _)| p == n).map(|&(_, v)| v);
        let scope = Scope {
            units: &NoUnits,
            index: &index,
            time_varying: &varying,
        };
        let syntax = |d: sulky_expr::Diagnostics| QuantityError::Syntax {
            text: text.to_string(),
            reason: d.0[0].message.clone(),
        };
        let ast = sulky_expr::parse(&rewritten).map_err(syntax)?;
        let lowered = self.pool.lower(&ast, &scope).map_err(syntax)?;
        let mut map: HashMap<Expr, Expr> = HashMap::new();
        for (name, e, _) in &placeholders {
            let symbol = self.pool.sym(name, 0);
            map.insert(symbol, *e);
        }
        let with_parts = self.pool.substitute(lowered, &map);
        let expr = if keep_inputs {
            with_parts
        } else {
            self.without_inputs(with_parts)?
        };
        let accelerations = self.coordinate_leaves(2);
        let reads_accelerations = self
            .pool
            .leaves(&[expr])
            .iter()
            .any(|l| accelerations.contains(l));
        for leaf in self.pool.leaves(&[expr]) {
            if let Leaf::Sym(n, order) = leaf {
                let name = self.pool.name_str(n);
                let known = self.coordinates.iter().any(|c| c == name)
                    || (order == 0 && self.parameter(name).is_some())
                    || (keep_inputs && self.inputs.iter().any(|u| u == name));
                if !known {
                    return Err(QuantityError::UnknownName {
                        text: text.to_string(),
                        name: name.to_string(),
                        order,
                    });
                }
            }
        }
        let dims: HashMap<String, Dim> = placeholders
            .iter()
            .filter_map(|(n, _, d)| d.map(|d| (n.clone(), d)))
            .collect();
        let dim = (model.units == sulky_model::UnitSystem::Si)
            .then(|| {
                sulky_units::dimension_of(&ast, &|n: &str| {
                    dims.get(n)
                        .copied()
                        .or_else(|| model.parameter(n).map(|p| p.dim))
                        .or_else(|| model.coordinate_index(n).map(|i| model.coordinates[i].dim))
                        .or_else(|| model.inputs.iter().find(|u| u.name == n).map(|u| u.dim))
                })
                .ok()
            })
            .flatten();
        Ok(Quantity {
            text: text.to_string(),
            expr,
            dim,
            reads_accelerations,
        })
    }

    /// The weights of a quantity's linearisation about a point: ∂y/∂q, ∂y/∂q', ∂y/∂q'' per
    /// coordinate and ∂y/∂u, ∂y/∂u', ∂y/∂u'' of `input`, at positions and rates `at` (the
    /// initial state when empty), accelerations `accelerations` (zero when `None`), t and the
    /// other inputs at zero. For a linear quantity they are its coefficients.
    pub fn linear_weights(
        &mut self,
        q: &Quantity,
        at: &[(String, f64, f64)],
        accelerations: Option<&[f64]>,
        input: &str,
    ) -> Result<([Vec<f64>; 3], [f64; 3]), QuantityError> {
        let n = self.coordinates.len();
        let point: Vec<(String, f64, f64)> = if at.is_empty() {
            self.operating_point(&[])
        } else {
            at.to_vec()
        };
        let mut values = self.point_values(&point);
        if let Some(a) = accelerations {
            let leaves = self.coordinate_leaves(2);
            for (leaf, &v) in leaves.iter().zip(a) {
                values.insert(*leaf, v);
            }
        }
        let mut weights: [Vec<f64>; 3] = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for (order, w) in weights.iter_mut().enumerate() {
            let leaves = self.coordinate_leaves(order as u8);
            let grads = self.pool.gradient(q.expr, &leaves);
            for (i, g) in grads.into_iter().enumerate() {
                w[i] = self.at_point(g, &values)?;
            }
        }
        let mut direct = [0.0; 3];
        for (order, d) in direct.iter_mut().enumerate() {
            let leaf = self.pool.sym_leaf(input, order as u8);
            let g = self.pool.gradient(q.expr, &[leaf])[0];
            *d = self.at_point(g, &values)?;
        }
        Ok((weights, direct))
    }

    /// `text` with `force(NAME)`, `energy(NAME)`, `kinetic` and `potential` replaced by
    /// placeholder names, whose expressions (and dimensions) go into `out`.
    fn replace_calls(
        &mut self,
        model: &Model,
        text: &str,
        out: &mut Vec<(String, Expr, Option<Dim>)>,
    ) -> Result<String, QuantityError> {
        let mut result = String::new();
        let mut rest = text;
        while !rest.is_empty() {
            let word_start = rest
                .find(|c: char| c.is_alphabetic() || c == '_')
                .unwrap_or(rest.len());
            result.push_str(&rest[..word_start]);
            rest = &rest[word_start..];
            let word_len = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            let word = &rest[..word_len];
            let after = &rest[word_len..];
            let preceded_by_ident = result
                .chars()
                .last()
                .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '.');
            let declared = model.parameter(word).is_some()
                || model.coordinate_index(word).is_some()
                || model.inputs.iter().any(|u| u.name == word);
            let placeholder = format!("__quantity{}", out.len());
            match word {
                "force" | "energy"
                    if !preceded_by_ident && !declared && after.trim_start().starts_with('(') =>
                {
                    let open = word_len + (after.len() - after.trim_start().len());
                    let close = rest[open..].find(')').map(|k| open + k).ok_or_else(|| {
                        QuantityError::Unclosed {
                            text: text.to_string(),
                            call: word.to_string(),
                        }
                    })?;
                    let name = rest[open + 1..close].trim();
                    let (e, dim) = self.component_quantity(model, word, name)?;
                    out.push((placeholder.clone(), e, dim));
                    result.push_str(&placeholder);
                    rest = &rest[close + 1..];
                }
                "kinetic" | "potential" if !preceded_by_ident && !declared => {
                    let which = if word == "kinetic" { 0 } else { 1 };
                    let Some(e) = self.energy_sum(which) else {
                        return Err(QuantityError::NoEnergies {
                            text: text.to_string(),
                            total: word.to_string(),
                        });
                    };
                    out.push((placeholder.clone(), e, Some(Dim::ENERGY)));
                    result.push_str(&placeholder);
                    rest = after;
                }
                _ => {
                    result.push_str(word);
                    rest = after;
                }
            }
        }
        Ok(result)
    }

    /// The force in, or the energy of, component `name`.
    fn component_quantity(
        &mut self,
        model: &Model,
        what: &str,
        name: &str,
    ) -> Result<(Expr, Option<Dim>), QuantityError> {
        let Some(c) = model.components.iter().find(|c| c.name == name) else {
            let names: Vec<String> = model.components.iter().map(|c| c.name.clone()).collect();
            return Err(if names.is_empty() {
                QuantityError::NoComponents {
                    call: what.to_string(),
                    component: name.to_string(),
                }
            } else {
                QuantityError::UnknownComponent {
                    call: what.to_string(),
                    component: name.to_string(),
                    components: names,
                }
            });
        };
        let pool = std::mem::take(&mut self.pool);
        let mut low = Lowering::with_pool(model, pool);
        let dim_of = |e: &sulky_model::Expression| {
            sulky_units::dimension_of(&e.ast, &|n: &str| {
                model
                    .parameter(n)
                    .map(|p| p.dim)
                    .or_else(|| model.coordinate_index(n).map(|i| model.coordinates[i].dim))
                    .or_else(|| model.inputs.iter().find(|u| u.name == n).map(|u| u.dim))
            })
            .ok()
        };
        let energy_per = |d: Option<Dim>| d.and_then(|d| Dim::ENERGY.checked_div(d));
        let result = match (&c.kind, what) {
            (
                ComponentKind::Spring {
                    between,
                    stiffness,
                    potential,
                },
                "force",
            ) => {
                let (a, b) = (low.expr(&between[0]), low.expr(&between[1]));
                let stretch = low.pool.sub(a, b);
                let e = spring_force(&mut low, stretch, stiffness.as_ref(), potential.as_ref());
                Ok((e, energy_per(dim_of(&between[0]))))
            }
            (
                ComponentKind::Damper {
                    between,
                    coefficient,
                },
                "force",
            ) => {
                let (a, b) = (low.expr(&between[0]), low.expr(&between[1]));
                let stretch = low.pool.sub(a, b);
                let rate = low.dt(stretch);
                let coefficient = low.expr(coefficient);
                Ok((
                    low.pool.mul([coefficient, rate]),
                    energy_per(dim_of(&between[0])),
                ))
            }
            (ComponentKind::Force { at, value }, "force") => {
                Ok((low.expr(value), energy_per(dim_of(at))))
            }
            (
                ComponentKind::PlanarSpring {
                    between,
                    along,
                    length,
                    stiffness,
                    potential,
                },
                "force",
            ) => {
                // The tension along the line between the ends, dV/d(stretch).
                let stretch = low.planar_stretch(between, along.as_ref(), length.as_ref());
                let e = spring_force(&mut low, stretch, stiffness.as_ref(), potential.as_ref());
                Ok((e, Some(Dim::FORCE)))
            }
            (
                ComponentKind::PlanarDamper {
                    between,
                    along,
                    coefficient,
                },
                "force",
            ) => {
                let d = low.extent(between, along.as_ref());
                let rate = low.dt(d);
                let coefficient = low.expr(coefficient);
                Ok((low.pool.mul([coefficient, rate]), Some(Dim::FORCE)))
            }
            (ComponentKind::PlanarForce { value, .. }, "force") => {
                // Its magnitude: the direction is the point's, not one coordinate's.
                let squares = [&value[0], &value[1]].map(|v| {
                    let v = low.expr(v);
                    low.pool.powf(v, 2.0)
                });
                let sum = low.pool.add(squares);
                Ok((
                    low.pool.call(sulky_expr::Func::Sqrt, &[sum]),
                    Some(Dim::FORCE),
                ))
            }
            (kind, "force") => Err(QuantityError::NoForce {
                component: name.to_string(),
                kind: crate::component::kind_name(kind),
            }),
            (
                ComponentKind::Damper { .. }
                | ComponentKind::Force { .. }
                | ComponentKind::PlanarDamper { .. }
                | ComponentKind::PlanarForce { .. }
                | ComponentKind::Torque { .. },
                _,
            ) => Err(QuantityError::NoEnergy {
                component: name.to_string(),
                kind: crate::component::kind_name(&c.kind),
            }),
            _ => {
                let mut e = crate::component::Energies::new(model.coordinates.len());
                crate::component::add_component(&mut low, &mut e, c);
                let terms: Vec<Expr> = e.kinetic.into_iter().chain(e.potential).collect();
                Ok((low.pool.add(terms), Some(Dim::ENERGY)))
            }
        };
        let problem = low.problems.first().map(|d| d.message.clone());
        self.pool = low.pool;
        if let Some(reason) = problem {
            return Err(QuantityError::Component {
                call: what.to_string(),
                component: name.to_string(),
                reason,
            });
        }
        result
    }

    /// `e` with every input u, u', u'' replaced by its definition and that definition's time
    /// derivatives (inputs defined from other inputs are followed).
    fn without_inputs(&mut self, e: Expr) -> Result<Expr, QuantityError> {
        let mut e = e;
        for _ in 0..=self.inputs.len() {
            let leaves = self.pool.leaves(&[e]);
            let mut map: HashMap<Expr, Expr> = HashMap::new();
            for (k, name) in self.inputs.clone().iter().enumerate() {
                let Some(&definition) = self.input_definitions.get(k) else {
                    continue;
                };
                let mut d = definition;
                for order in 0..3u8 {
                    let leaf = self.pool.sym_leaf(name, order);
                    if leaves.contains(&leaf) {
                        let symbol = self.pool.leaf(leaf);
                        map.insert(symbol, d);
                    }
                    d = self.pool.diff(d, Leaf::Time);
                }
            }
            if map.is_empty() {
                return Ok(e);
            }
            e = self.pool.substitute(e, &map);
        }
        Err(QuantityError::InputCycle)
    }
}

/// A spring's force at a stretch: dV/d(stretch) of its potential, or k·stretch.
fn spring_force(
    low: &mut Lowering,
    stretch: Expr,
    stiffness: Option<&sulky_model::Expression>,
    potential: Option<&sulky_model::Expression>,
) -> Expr {
    match (stiffness, potential) {
        (_, Some(p)) => {
            let v = low.expr(p);
            let s = low.pool.sym_leaf("stretch", 0);
            let dv = low.pool.diff(v, s);
            let symbol = low.pool.sym("stretch", 0);
            let map: HashMap<_, _> = [(symbol, stretch)].into_iter().collect();
            low.pool.substitute(dv, &map)
        }
        (Some(k), None) => {
            let k = low.expr(k);
            low.pool.mul([k, stretch])
        }
        (None, None) => low.pool.num(0.0),
    }
}

#[cfg(test)]
mod tests {
    fn equations(src: &str) -> (sulky_model::Model, crate::Equations) {
        let model = sulky_model::load_str(src, "test.yaml", &[]).unwrap();
        let eq = crate::derive(&model).unwrap();
        (model, eq)
    }

    const QUARTER_CAR: &str = "sulky: 1\nname: qc\nparameters:\n  ms: 300 [kg]\n  mu: 40 [kg]\n  ks: 20000 [N/m]\n  cs: 1500 [N*s/m]\n  kt: 180000 [N/m]\ncoordinates:\n  zs: {unit: m, initial: 0.01}\n  zu: {unit: m, initial: 0}\ninputs:\n  r: 0.02 [m]*sin(3 [rad/s]*t)\ncomponents:\n  - {type: mass, name: body, coordinate: zs, value: ms}\n  - {type: mass, name: wheel, coordinate: zu, value: mu}\n  - {type: spring, name: suspension, between: [zs, zu], stiffness: ks}\n  - {type: damper, name: shock, between: [zs, zu], coefficient: cs}\n  - {type: spring, name: tyre, between: [zu, r], stiffness: kt}\n";

    fn value(eq: &crate::Equations, e: sulky_expr::Expr, at: &[(&str, u8, f64)], t: f64) -> f64 {
        let lookup = |leaf: sulky_expr::Leaf| match leaf {
            sulky_expr::Leaf::Time => Some(t),
            sulky_expr::Leaf::Sym(n, order) => {
                let name = eq.pool.name_str(n);
                at.iter()
                    .find(|(c, o, _)| *c == name && *o == order)
                    .map(|&(_, _, v)| v)
                    .or_else(|| eq.parameter(name))
            }
        };
        eq.pool.eval(e, &lookup).unwrap()
    }

    #[test]
    fn forces_and_energies_of_components_read_the_inputs_at_t() {
        let (model, mut eq) = equations(QUARTER_CAR);
        let at = [
            ("zs", 0, 0.03),
            ("zu", 0, 0.01),
            ("zs", 1, 0.5),
            ("zu", 1, -0.2),
        ];
        let t = 0.4;
        let spring = eq.quantity(&model, "force(suspension)").unwrap();
        assert!((value(&eq, spring.expr, &at, t) - 20000.0 * 0.02).abs() < 1e-9);
        assert_eq!(spring.dim, Some(sulky_units::Dim::FORCE));
        let shock = eq.quantity(&model, "force(shock)").unwrap();
        assert!((value(&eq, shock.expr, &at, t) - 1500.0 * 0.7).abs() < 1e-9);
        // The tyre's stretch reads the road r(t) = 0.02·sin(3t).
        let tyre = eq.quantity(&model, "energy(tyre)").unwrap();
        let stretch = 0.01 - 0.02 * (3.0 * t).sin();
        assert!((value(&eq, tyre.expr, &at, t) - 0.5 * 180000.0 * stretch * stretch).abs() < 1e-9);
        let total = eq.quantity(&model, "kinetic + potential").unwrap();
        let expected = 0.5 * 300.0 * 0.25
            + 0.5 * 40.0 * 0.04
            + 0.5 * 20000.0 * 0.0004
            + 0.5 * 180000.0 * stretch * stretch;
        assert!((value(&eq, total.expr, &at, t) - expected).abs() < 1e-9);
        let acc = eq.quantity(&model, "abs(zs'')").unwrap();
        assert!(acc.reads_accelerations && !spring.reads_accelerations);
    }

    #[test]
    fn wrong_names_and_kinds_are_explained() {
        let (model, mut eq) = equations(QUARTER_CAR);
        let err = eq.quantity(&model, "force(arm)").unwrap_err().to_string();
        assert!(
            err.contains("there is no component `arm`") && err.contains("suspension"),
            "{err}"
        );
        let err = eq.quantity(&model, "force(body)").unwrap_err().to_string();
        assert!(err.contains("`body` is a mass"), "{err}");
        let err = eq
            .quantity(&model, "energy(shock)")
            .unwrap_err()
            .to_string();
        assert!(err.contains("stores no energy"), "{err}");
        let err = eq.quantity(&model, "zq + 1").unwrap_err().to_string();
        assert!(err.contains("`zq` is not a coordinate"), "{err}");
    }

    #[test]
    fn quantity_errors_carry_the_text_the_name_and_the_component() {
        use crate::QuantityError;
        let (model, mut eq) = equations(QUARTER_CAR);
        let e = eq.quantity(&model, "force(arm)").unwrap_err();
        assert!(
            matches!(&e, QuantityError::UnknownComponent { call, component, components }
                if call == "force" && component == "arm" && components.len() == 5),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "force(arm): there is no component `arm`; the components are body, wheel, suspension, shock, tyre"
        );
        let e = eq.quantity(&model, "force(body)").unwrap_err();
        assert!(
            matches!(&e, QuantityError::NoForce { component, kind: "mass" } if component == "body"),
            "{e:?}"
        );
        let e = eq.quantity(&model, "energy(shock)").unwrap_err();
        assert!(
            matches!(&e, QuantityError::NoEnergy { kind: "damper", .. }),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "energy(shock): a damper stores no energy; force(shock) is its force"
        );
        let e = eq.quantity(&model, "2*zq + 1").unwrap_err();
        assert!(
            matches!(&e, QuantityError::UnknownName { name, order: 0, .. } if name == "zq"),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("`2*zq + 1`: `zq` is not a coordinate"),
            "{e}"
        );
        let e = eq.quantity(&model, "force(tyre").unwrap_err();
        assert!(matches!(&e, QuantityError::Unclosed { call, .. } if call == "force"));
        assert_eq!(
            e.to_string(),
            "`force(tyre`: the `(` after `force` is never closed"
        );
        let e = eq.quantity(&model, "zs +* 1").unwrap_err();
        assert!(
            matches!(&e, QuantityError::Syntax { text, .. } if text == "zs +* 1"),
            "{e:?}"
        );
        let (model, mut eq) = equations(
            "sulky: 1\nunits: none\nparameters: {m: 1}\ncoordinates: {x: {initial: 0}}\nequations:\n  x: m*x'' = -x\n",
        );
        let e = eq.quantity(&model, "kinetic").unwrap_err();
        assert!(matches!(&e, QuantityError::NoEnergies { total, .. } if total == "kinetic"));
        assert!(
            e.to_string()
                .starts_with("`kinetic`: `kinetic` is the total kinetic energy"),
            "{e}"
        );
        let e = eq.quantity(&model, "energy(spring)").unwrap_err();
        assert!(
            matches!(&e, QuantityError::NoComponents { call, component } if call == "energy" && component == "spring")
        );
        assert_eq!(
            e.to_string(),
            "energy(spring): the model has no components (its equations are written directly)"
        );
    }
}
