//! Parameters defined from other parameters (`c: 2*zeta*sqrt(k*m)`): which follow from which,
//! and their values recomputed when some are set. Shared by every consumer that changes a
//! parameter after loading (the library's `set_parameter`, sweeps, optimisation), so that a
//! derived parameter never keeps a value computed from the old one.

use sulky_expr::Ast;

use crate::model::{Model, UnitSystem};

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
    pub fn recompute(&self, which: &[usize], values: &mut [f64]) -> Result<(), String> {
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
                    .map(|&r| format!("{} = {}", self.names[r], sulky_expr::shortest(values[r])))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            match v {
                Ok(v) if v.is_finite() => values[k] = v,
                Ok(v) => {
                    return Err(format!(
                        "parameter `{}` = {} is {} with {}",
                        self.names[k],
                        self.texts[k],
                        sulky_expr::shortest(v),
                        read()
                    ));
                }
                Err(d) => {
                    return Err(format!(
                        "parameter `{}` = {} cannot be evaluated with {}: {}",
                        self.names[k],
                        self.texts[k],
                        read(),
                        d.0[0].message
                    ));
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
    ) -> Result<(), String> {
        let mut current = values.to_vec();
        let mut indices = Vec::with_capacity(set.len());
        for &(name, value) in set {
            let k = self.names.iter().position(|p| p == name).ok_or_else(|| {
                if self.names.is_empty() {
                    format!("`{name}` is not a parameter: the model has none")
                } else {
                    format!(
                        "`{name}` is not a parameter; the parameters are {}",
                        self.names.join(", ")
                    )
                }
            })?;
            if !value.is_finite() {
                return Err(format!(
                    "parameter `{name}` cannot be set to {value}: give a finite number"
                ));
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
        let err = defs.recompute(&which, &mut values).unwrap_err();
        assert!(err.contains("`w`") && err.contains("k = -8"), "{err}");
    }
}
