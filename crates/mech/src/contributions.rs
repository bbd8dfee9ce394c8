//! What each component adds to M, C and K.
//!
//! The Euler–Lagrange residual is linear in the energies: the residual of a model is the sum of
//! the residuals that each component's own T, V, D and forces would give. So each component's
//! share of M, C and K is the Jacobian of its own residual, taken at the same operating point
//! as the whole model's linearisation, and the shares add up to the model's matrices exactly.
//! That is what lets a modal analysis say which spring makes a mode unstable: the energy
//! ½·φᵀK_c·φ each component stores along a mode shape φ sums to the total.
//!
//! Models written as `equations:` or `matrices:` have no components; they give an empty list.

use sulky_model::Model;

use crate::assemble::EvaluationError;
use crate::component::{self, Energies};
use crate::derive::{Lowering, coordinate_index, euler_lagrange_terms};
use crate::equations::{Equations, Formulation};

/// One component's share of M, C and K at an operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentMatrices {
    /// The component's name (`lagrangian` for the `lagrangian:` section).
    pub name: String,
    /// Its kind as written in YAML: `spring`, `mass`, ..., or `lagrangian`.
    pub kind: &'static str,
    /// Its place in the document, such as `components[3]`.
    pub path: String,
    /// Nonzero entries (row, column, value) of its share of M, C and K, in that order.
    pub entries: [Vec<(usize, usize, f64)>; 3],
}

impl ComponentMatrices {
    /// Whether it adds nothing to M, C or K (a constant force, gravity on a linear point).
    pub fn is_empty(&self) -> bool {
        self.entries.iter().all(Vec::is_empty)
    }
}

/// Why the components' shares cannot be had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ComponentsError {
    /// A name in the operating point that is not a coordinate (nor a coordinate's rate).
    #[error("`{name}` is not a coordinate; the coordinates are {}", .coordinates.join(", "))]
    UnknownCoordinate {
        /// The name given.
        name: String,
        /// The model's coordinates.
        coordinates: Vec<String>,
    },
    /// The components' expressions cannot be lowered (the first problem).
    #[error("the model cannot be lowered: {reason}")]
    Lowering {
        /// The first problem found.
        reason: String,
    },
    /// A derivative of one component's residual has no finite value at the point.
    #[error("component `{component}`: {source}")]
    Component {
        /// The component (`lagrangian` for the `lagrangian:` section).
        component: String,
        /// The derivative that failed.
        #[source]
        source: EvaluationError,
    },
}

/// Each component's share of M, C and K (and the `lagrangian:` section's, as one more entry),
/// linearised about the model's initial state with the coordinates and rates in `at` moved and
/// at the `accelerations` there (those of [`Equations::linearise`]'s result, so that the shares
/// add up to its matrices; `None` for q'' = 0), exactly as [`Equations::linearise`] does; for a
/// linear model the point does not matter. Unknown names in `at`, and expressions that cannot
/// be evaluated there, are errors naming them.
pub fn component_matrices(
    model: &Model,
    at: &[(String, f64)],
    accelerations: Option<&[f64]>,
) -> Result<Vec<ComponentMatrices>, ComponentsError> {
    for (name, _) in at {
        if model
            .coordinate_index(name.strip_suffix('\'').unwrap_or(name))
            .is_none()
        {
            return Err(ComponentsError::UnknownCoordinate {
                name: name.clone(),
                coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            });
        }
    }
    if !model.equations.is_empty() || model.matrices.is_some() {
        return Ok(Vec::new());
    }
    let n = model.coordinates.len();
    let mut low = Lowering::new(model);
    let index = coordinate_index(&mut low);
    let mut parts = Vec::new();
    for c in &model.components {
        let mut e = Energies::new(n);
        component::add_component(&mut low, &mut e, c);
        let pieces = euler_lagrange_terms(&mut low, &e, &index);
        parts.push((
            c.name.clone(),
            component::kind_name(&c.kind),
            c.path.clone(),
            pieces,
        ));
    }
    if model.lagrangian.is_some() {
        let mut e = Energies::new(n);
        component::add_lagrangian(&mut low, &mut e);
        let pieces = euler_lagrange_terms(&mut low, &e, &index);
        parts.push((
            "lagrangian".into(),
            "lagrangian",
            "lagrangian".into(),
            pieces,
        ));
    }
    if !low.problems.is_empty() {
        return Err(ComponentsError::Lowering {
            reason: low.problems[0].message.clone(),
        });
    }
    // A shell of the equations, only to evaluate derivatives with the model's parameters.
    let mut eq = Equations {
        pool: low.pool,
        coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
        inputs: model.inputs.iter().map(|i| i.name.clone()).collect(),
        input_definitions: Vec::new(),
        parameters: model
            .parameters
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect(),
        parameter_definitions: sulky_model::ParameterDefinitions::of(model),
        pinned: Vec::new(),
        initial: model
            .coordinates
            .iter()
            .map(|c| (c.initial, c.rate))
            .collect(),
        residuals: Vec::new(),
        formulation: Formulation::Lagrange,
        energies: None,
    };
    let point = eq.operating_point(at);
    let mut values = eq.point_values(&point);
    if let Some(a) = accelerations {
        for (leaf, &v) in eq.coordinate_leaves(2).into_iter().zip(a) {
            values.insert(leaf, v);
        }
    }
    let index = eq.jacobian_index();
    parts
        .into_iter()
        .map(|(name, kind, path, pieces)| {
            let entries = eq
                .jacobian_entries(&pieces, &values, &index)
                .map_err(|source| ComponentsError::Component {
                    component: name.clone(),
                    source,
                })?;
            Ok(ComponentMatrices {
                name,
                kind,
                path,
                entries: entries.map(merge),
            })
        })
        .collect()
}

/// Triplets with equal (row, column) added, sorted, zeros dropped.
fn merge(mut list: Vec<(usize, usize, f64)>) -> Vec<(usize, usize, f64)> {
    list.sort_by_key(|&(i, j, _)| (i, j));
    let mut out: Vec<(usize, usize, f64)> = Vec::with_capacity(list.len());
    for (i, j, v) in list {
        match out.last_mut() {
            Some(last) if (last.0, last.1) == (i, j) => last.2 += v,
            _ => out.push((i, j, v)),
        }
    }
    out.retain(|&(_, _, v)| v != 0.0);
    out
}
