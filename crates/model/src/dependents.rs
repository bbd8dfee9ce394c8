//! Parameters defined from other parameters (`c: 2*zeta*sqrt(k*m)`): which follow from which,
//! and their values recomputed when some are set. Shared by every consumer that changes a
//! parameter after loading (the library's `set_parameter`, sweeps, optimisation), so that a
//! derived parameter never keeps a value computed from the old one.

use sulky_expr::Ast;

use crate::model::{Model, UnitSystem};

/// A parameter that cannot be set by name: an unknown name, a value that is not finite, or a
/// parameter defined from it that cannot be recomputed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// A name given to a model that has no parameters at all.
    #[error("`{name}` is not a parameter: the model has none")]
    NoParameters {
        /// The name given.
        name: String,
    },
    /// A name that is not one of the model's parameters.
    #[error("`{name}` is not a parameter; the parameters are {}", .parameters.join(", "))]
    Unknown {
        /// The name given.
        name: String,
        /// The model's parameters, in dependency order.
        parameters: Vec<String>,
    },
    /// A value that is NaN or infinite.
    #[error("parameter `{name}` cannot be set to {value}: give a finite number")]
    NotFinite {
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A parameter defined from one that was set cannot be recomputed.
    #[error("{0}")]
    Definition(#[from] DefinitionError),
}

/// A parameter's definition that cannot be recomputed from the values it reads.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DefinitionError {
    /// The definition evaluates to NaN or an infinity.
    #[error(
        "parameter `{parameter}` = {definition} is {} with {}",
        sulky_expr::shortest(*.value),
        read_text(.read)
    )]
    NotFinite {
        /// The derived parameter.
        parameter: String,
        /// Its definition as written.
        definition: String,
        /// What it evaluated to.
        value: f64,
        /// The parameters it read, with their values.
        read: Vec<(String, f64)>,
    },
    /// The definition cannot be evaluated (a function outside its domain, a unit mismatch).
    #[error(
        "parameter `{parameter}` = {definition} cannot be evaluated with {}: {reason}",
        read_text(.read)
    )]
    Unevaluable {
        /// The derived parameter.
        parameter: String,
        /// Its definition as written.
        definition: String,
        /// The parameters it read, with their values.
        read: Vec<(String, f64)>,
        /// The evaluator's reason.
        reason: String,
    },
}

/// `k = 8, m = 2`.
fn read_text(read: &[(String, f64)]) -> String {
    read.iter()
        .map(|(n, v)| format!("{n} = {}", sulky_expr::shortest(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Each parameter's definition and the parameters it reads, in the model's dependency order.
#[derive(Clone, Debug)]
pub struct ParameterDefinitions {
    names: Vec<String>,
    definitions: Vec<Ast>,
    /// Each definition as written.
    texts: Vec<String>,
    /// `reads[k]`: the indices of the parameters definition `k` names (all earlier than `k`).
    reads: Vec<Vec<usize>>,
    si: bool,
}

impl ParameterDefinitions {
    /// The definitions of `model`'s parameters.
    pub fn of(model: &Model) -> ParameterDefinitions {
        let names: Vec<String> = model.parameters.iter().map(|p| p.name.clone()).collect();
        let reads = model
            .parameters
            .iter()
            .map(|p| {
                let mut r: Vec<usize> = p
                    .expr
                    .ast
                    .identifiers()
                    .iter()
                    .filter_map(|(n, _)| names.iter().position(|q| q == n))
                    .collect();
                r.sort_unstable();
                r.dedup();
                r
            })
            .collect();
        ParameterDefinitions {
            definitions: model
                .parameters
                .iter()
                .map(|p| p.expr.ast.clone())
                .collect(),
            texts: model
                .parameters
                .iter()
                .map(|p| p.expr.text.clone())
                .collect(),
            names,
            reads,
            si: model.units == UnitSystem::Si,
        }
    }

    /// The parameter names, in dependency order (the order of every `values` slice below).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The parameters that follow from `set` (indices), directly or through others, in the
    /// order they must be recomputed; those in `pinned` keep their values (they were set
    /// themselves) and what follows from them only through their definition does not count.
    pub fn dependents(&self, set: &[usize], pinned: &[usize]) -> Vec<usize> {
        let mut affected = vec![false; self.names.len()];
        for &k in set {
            affected[k] = true;
        }
        let mut out = Vec::new();
        for k in 0..self.names.len() {
            if affected[k] || pinned.contains(&k) {
                continue;
            }
            if self.reads[k].iter().any(|&r| affected[r]) {
                affected[k] = true;
                out.push(k);
            }
        }
        out
    }

    /// Recomputes parameters `which` (from [`ParameterDefinitions::dependents`]) in `values`.
    /// A definition that cannot be evaluated, or gives a value that is not finite, is an error
    /// naming the parameter and the values it read.
    pub fn recompute(&self, which: &[usize], values: &mut [f64]) -> Result<(), DefinitionError> {
        for &k in which {
            let v = {
                let lookup = |n: &str| self.names.iter().position(|q| q == n).map(|i| values[i]);
                let units: &dyn sulky_expr::UnitResolver = if self.si {
                    &sulky_units::SiUnits
                } else {
                    &sulky_expr::NoUnits
                };
                self.definitions[k].eval(&lookup, units)
            };
            let read = || {
                self.reads[k]
                    .iter()
                    .map(|&r| (self.names[r].clone(), values[r]))
                    .collect()
            };
            match v {
                Ok(v) if v.is_finite() => values[k] = v,
                Ok(v) => {
                    return Err(DefinitionError::NotFinite {
                        parameter: self.names[k].clone(),
                        definition: self.texts[k].clone(),
                        value: v,
                        read: read(),
                    });
                }
                Err(d) => {
                    return Err(DefinitionError::Unevaluable {
                        parameter: self.names[k].clone(),
                        definition: self.texts[k].clone(),
                        read: read(),
                        reason: d.0[0].message.clone(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Sets parameters by name in `values` (in [`ParameterDefinitions::names`] order) and
    /// recomputes every parameter that follows from them, except those in `pinned`: a parameter
    /// set by name keeps its value from then on, so the ones set here join `pinned`. An unknown
    /// name, a value that is not finite, or a derived value that cannot be computed is an error
    /// and changes nothing.
    pub fn set(
        &self,
        values: &mut [f64],
        pinned: &mut Vec<usize>,
        set: &[(&str, f64)],
    ) -> Result<(), ParameterError> {
        let mut current = values.to_vec();
        let mut indices = Vec::with_capacity(set.len());
        for &(name, value) in set {
            let k = self.names.iter().position(|p| p == name).ok_or_else(|| {
                if self.names.is_empty() {
                    ParameterError::NoParameters {
                        name: name.to_string(),
                    }
                } else {
                    ParameterError::Unknown {
                        name: name.to_string(),
                        parameters: self.names.clone(),
                    }
                }
            })?;
            if !value.is_finite() {
                return Err(ParameterError::NotFinite {
                    name: name.to_string(),
                    value,
                });
            }
            current[k] = value;
            indices.push(k);
        }
        let mut now_pinned = pinned.clone();
        now_pinned.extend(&indices);
        now_pinned.sort_unstable();
        now_pinned.dedup();
        let which = self.dependents(&indices, &now_pinned);
        self.recompute(&which, &mut current)?;
        values.copy_from_slice(&current);
        *pinned = now_pinned;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(src: &str) -> Model {
        crate::load_str(src, "test.yaml", &[]).unwrap()
    }

    #[test]
    fn a_derived_parameter_follows_the_one_it_reads_and_a_pinned_one_does_not() {
        let m = model(
            "sulky: 1\nunits: none\nparameters: {m: 2, k: 8, zeta: 0.05, c: 2*zeta*sqrt(k*m), w: sqrt(k/m), e: c*w}\ncoordinates: {x: {initial: 0}}\nlagrangian: {kinetic: 1/2*m*x'^2, potential: 1/2*k*x^2, dissipation: 1/2*c*x'^2}\n",
        );
        let defs = ParameterDefinitions::of(&m);
        let idx = |n: &str| defs.names().iter().position(|q| q == n).unwrap();
        let mut values: Vec<f64> = m.parameters.iter().map(|p| p.value).collect();
        values[idx("zeta")] = 0.5;
        let which = defs.dependents(&[idx("zeta")], &[]);
        assert_eq!(which, vec![idx("c"), idx("e")]);
        defs.recompute(&which, &mut values).unwrap();
        // c = 2·ζ·√(k·m) = 2·0.5·4 = 4, e = c·√(k/m) = 4·2.
        assert_eq!(values[idx("c")].to_bits(), 4f64.to_bits());
        assert_eq!(values[idx("e")].to_bits(), 8f64.to_bits());
        // c set by hand stays; e still follows c, and w does not move.
        assert_eq!(
            defs.dependents(&[idx("zeta")], &[idx("c")]),
            Vec::<usize>::new()
        );
        assert_eq!(
            defs.dependents(&[idx("k")], &[idx("c")]),
            vec![idx("w"), idx("e")]
        );
    }

    #[test]
    fn a_definition_that_fails_names_the_parameter_and_what_it_read() {
        let m = model(
            "sulky: 1\nunits: none\nparameters: {m: 2, k: 8, w: sqrt(k/m)}\ncoordinates: {x: {initial: 0}}\nlagrangian: {kinetic: 1/2*m*x'^2, potential: 1/2*k*x^2}\n",
        );
        let defs = ParameterDefinitions::of(&m);
        let mut values = vec![2.0, -8.0, 2.0];
        let which = defs.dependents(&[1], &[]);
        let err = defs.recompute(&which, &mut values).unwrap_err().to_string();
        assert!(err.contains("`w`") && err.contains("k = -8"), "{err}");
    }

    #[test]
    fn parameter_errors_carry_the_name_the_value_and_the_definition() {
        let m = model(
            "sulky: 1\nunits: none\nparameters: {m: 2, k: 8, w: sqrt(k/m), r: exp(10*k)}\ncoordinates: {x: {initial: 0}}\nlagrangian: {kinetic: 1/2*m*x'^2, potential: 1/2*k*x^2}\n",
        );
        let defs = ParameterDefinitions::of(&m);
        let mut values: Vec<f64> = m.parameters.iter().map(|p| p.value).collect();
        let mut pinned = Vec::new();
        let e = defs
            .set(&mut values, &mut pinned, &[("q", 1.0)])
            .unwrap_err();
        assert!(
            matches!(&e, ParameterError::Unknown { name, parameters } if name == "q" && parameters.len() == 4)
        );
        assert_eq!(
            e.to_string(),
            "`q` is not a parameter; the parameters are m, k, w, r"
        );
        let e = defs
            .set(&mut values, &mut pinned, &[("k", f64::NAN)])
            .unwrap_err();
        assert!(
            matches!(&e, ParameterError::NotFinite { name, value } if name == "k" && value.is_nan())
        );
        assert_eq!(
            e.to_string(),
            "parameter `k` cannot be set to NaN: give a finite number"
        );
        // w reads k = -8 (outside sqrt's domain); nothing changes.
        let before = values.clone();
        let e = defs
            .set(&mut values, &mut pinned, &[("k", -8.0)])
            .unwrap_err();
        assert!(matches!(
            &e,
            ParameterError::Definition(DefinitionError::Unevaluable { parameter, read, .. })
                if parameter == "w" && read.contains(&("k".to_string(), -8.0))
        ));
        assert!(
            e.to_string()
                .starts_with("parameter `w` = sqrt(k/m) cannot be evaluated with m = 2, k = -8: "),
            "{e}"
        );
        assert_eq!(values, before);
        assert!(pinned.is_empty());
        // r = exp(10·k) overflows at k = 100 (after w is fine).
        values[1] = 100.0;
        let which = defs.dependents(&[1], &[]);
        let e = defs.recompute(&which, &mut values).unwrap_err();
        assert!(
            matches!(&e, DefinitionError::Unevaluable { parameter, read, reason, .. }
                if parameter == "r" && read == &[("k".to_string(), 100.0)] && reason.contains("overflows")),
            "{e:?}"
        );
        let e = DefinitionError::NotFinite {
            parameter: "r".into(),
            definition: "a/b".into(),
            value: f64::INFINITY,
            read: vec![("a".into(), 1.0), ("b".into(), 0.0)],
        };
        assert_eq!(
            e.to_string(),
            "parameter `r` = a/b is inf with a = 1, b = 0"
        );
        let empty = ParameterDefinitions::of(&model(
            "sulky: 1\nunits: none\ncoordinates: {x: {initial: 0}}\nlagrangian: {kinetic: 1/2*x'^2, potential: 1/2*x^2}\n",
        ));
        let e = empty
            .set(&mut [], &mut Vec::new(), &[("k", 1.0)])
            .unwrap_err();
        assert!(matches!(&e, ParameterError::NoParameters { name } if name == "k"));
        assert_eq!(e.to_string(), "`k` is not a parameter: the model has none");
    }
}
