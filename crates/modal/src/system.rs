//! The linear system a modal analysis works on: M, C, K with coordinate labels, how the inputs
//! enter, each component's share of the matrices, and where the numbers came from.

use faer::{Mat, MatRef};
use sulky_mech::{
    ComponentMatrices, InputColumns, NumericMatrices, NumericMatrix, OperatingPoint,
    component_matrices, derive,
};
use sulky_model::{Model, UnitSystem};

use crate::error::{InputsError, ModalError};
use crate::linalg::{asymmetry, exactly_symmetric};

/// Above this many coordinates, [`System::with_components`] leaves the shares out (they serve
/// the diagnosis of dense analyses only).
const COMPONENT_LIMIT: usize = 3000;

/// Where the matrices came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// A linear model: M, C, K are its constant coefficients.
    Linear,
    /// A nonlinear model, linearised about an operating point.
    Linearised {
        /// (coordinate, value, rate) at the point, in coordinate order.
        at: Vec<(String, f64, f64)>,
        /// The residuals there with q'' = 0 (zero at an equilibrium).
        static_residual: Vec<f64>,
        /// The accelerations the equations give there, about which M, C, K were taken
        /// (`None`: not solvable, taken at q'' = 0).
        accelerations: Option<Vec<f64>>,
        /// How the point was chosen (given, or the static equilibrium).
        chosen: sulky_mech::Chosen,
    },
    /// Matrices given directly (not from a model file).
    Given,
}

/// M q'' + C q' + K q = Σ_k B_k u⁽ᵏ⁾, labelled.
#[derive(Clone, Debug)]
pub struct System {
    /// The model's name.
    pub name: String,
    /// Coordinate names: the rows and columns of every matrix.
    pub coordinates: Vec<String>,
    /// M, C, K (sparse rows).
    pub matrices: NumericMatrices,
    /// How each input enters (for frequency responses), or why the inputs cannot be used.
    pub inputs: Result<Vec<InputColumns>, InputsError>,
    /// Each component's share of M, C, K: empty until [`System::with_components`] adds them (a
    /// second derivation, component by component, so [`crate::Report::of_model`] asks for them
    /// only when the diagnosis names components), and always for `equations:` and `matrices:`
    /// models.
    pub components: Vec<ComponentMatrices>,
    /// The forcing with every input at zero (constant loads such as gravity; for a linearised
    /// model, minus the static residual), one entry per coordinate.
    pub constant_load: Vec<f64>,
    /// Linear, linearised or given.
    pub origin: Origin,
    /// Whether the numbers are SI (`units: si`) or the model's own (`units: none`).
    pub units: UnitSystem,
    /// What was done to the matrices before the analysis (negligible masses set to zero).
    pub notes: Vec<String>,
}

/// M, C, K as dense faer matrices, and whether each is symmetric to the bit (found once, where
/// the analysis and the diagnosis ask a dozen times).
#[derive(Clone, Debug)]
pub(crate) struct Dense {
    pub m: Mat<f64>,
    pub c: Mat<f64>,
    pub k: Mat<f64>,
    symmetric: [bool; 3],
}

impl Dense {
    /// [`asymmetry`] of `a`, one of this M, C and K (any other matrix is scanned): `None` at
    /// once for a matrix symmetric to the bit.
    pub(crate) fn asymmetry(&self, a: &Mat<f64>, tol: f64) -> Option<(usize, usize, f64)> {
        let known = [&self.m, &self.c, &self.k]
            .iter()
            .position(|&own| std::ptr::eq(own, a));
        match known {
            Some(i) if self.symmetric[i] && tol >= 0.0 => None,
            _ => asymmetry(a.as_ref(), tol),
        }
    }
}

/// An empty list of moved coordinates is the default point (the equilibrium where found).
fn given_or_default(at: &[(String, f64)]) -> OperatingPoint {
    if at.is_empty() {
        OperatingPoint::Default
    } else {
        OperatingPoint::Given(at.to_vec())
    }
}

/// The first entry of M, C or K that cannot be evaluated (a division by zero), named by its
/// row and column, with the fix.
fn bad_entry(eq: &sulky_mech::Equations, a: &sulky_mech::Assembled) -> Option<ModalError> {
    for (label, m) in [("M", &a.m), ("C", &a.c), ("K", &a.k)] {
        for (i, row) in m.rows.iter().enumerate() {
            for &(j, e) in row {
                if let Err(source) = eq.constant(e) {
                    return Some(ModalError::Entry {
                        matrix: label,
                        row: eq.coordinates[i].clone(),
                        column: eq.coordinates[j].clone(),
                        source,
                    });
                }
            }
        }
    }
    None
}

impl System {
    /// The system of a model file: its constant M, C, K when it is linear, otherwise its
    /// linearisation about the initial state with the coordinates and rates in `at` moved (SI
    /// values), or, when `at` is empty, about the static equilibrium where one is found
    /// ([`OperatingPoint::Default`]).
    pub fn from_model(model: &Model, at: &[(String, f64)]) -> Result<System, ModalError> {
        System::from_model_at(model, &given_or_default(at))
    }

    /// [`System::from_model`] with the operating point of a nonlinear model chosen by `point`.
    pub fn from_model_at(model: &Model, point: &OperatingPoint) -> Result<System, ModalError> {
        let mut eq = derive(model).map_err(|d| ModalError::Derive(model.source.render(&d)))?;
        let assembled = eq.assemble();
        System::from_equations_at(model, &mut eq, &assembled, point)
    }

    /// [`System::from_model`] from equations already derived from `model` and assembled.
    pub fn from_equations(
        model: &Model,
        eq: &mut sulky_mech::Equations,
        assembled: &sulky_mech::Assembled,
        at: &[(String, f64)],
    ) -> Result<System, ModalError> {
        System::from_equations_at(model, eq, assembled, &given_or_default(at))
    }

    /// [`System::from_model_at`] from equations already derived from `model` and assembled.
    pub fn from_equations_at(
        model: &Model,
        eq: &mut sulky_mech::Equations,
        assembled: &sulky_mech::Assembled,
        point: &OperatingPoint,
    ) -> Result<System, ModalError> {
        let n = eq.coordinates.len();
        let mut linearised_inputs = None;
        let (matrices, origin, constant_load) = match eq.numeric(assembled) {
            Ok(m) => {
                let load = eq.constant_load(assembled).unwrap_or_else(|_| vec![0.0; n]);
                (m, Origin::Linear, load)
            }
            Err(_) => {
                let lin = eq
                    .linearise_at(point)
                    .map_err(|why| bad_entry(eq, assembled).unwrap_or_else(|| why.into()))?;
                let load = lin.static_residual.iter().map(|r| -r).collect();
                linearised_inputs = Some(lin.inputs);
                (
                    lin.matrices,
                    Origin::Linearised {
                        at: lin.at,
                        static_residual: lin.static_residual,
                        accelerations: lin.accelerations,
                        chosen: lin.chosen,
                    },
                    load,
                )
            }
        };
        // A nonlinear model's inputs enter its linearisation through −∂r/∂u at the point.
        let inputs = match linearised_inputs {
            Some(columns) => Ok(columns),
            None if assembled.linear => eq.input_matrices(assembled).map_err(InputsError::from),
            None => Err(InputsError::NotConstant),
        };
        let mut system = System {
            name: model.name.clone(),
            coordinates: eq.coordinates.clone(),
            matrices,
            inputs,
            components: Vec::new(),
            constant_load,
            origin,
            units: model.units,
            notes: Vec::new(),
        };
        system.check()?;
        system.drop_negligible_masses();
        Ok(system)
    }

    /// The system with [`System::component_shares`] of `model` (the model it was made from)
    /// in [`System::components`], for a diagnosis that names components.
    pub fn with_components(mut self, model: &Model) -> Result<System, ModalError> {
        self.components = self.component_shares(model)?;
        Ok(self)
    }

    /// Each component of `model` (the model the system was made from) with its share of M, C
    /// and K at the system's operating point; they add up to the system's matrices. None above
    /// 3,000 coordinates, and none for a system given as matrices.
    pub fn component_shares(&self, model: &Model) -> Result<Vec<ComponentMatrices>, ModalError> {
        if self.len() > COMPONENT_LIMIT || self.origin == Origin::Given {
            return Ok(Vec::new());
        }
        let (at, accelerations): (Vec<(String, f64)>, _) = match &self.origin {
            Origin::Linearised {
                at, accelerations, ..
            } => (
                at.iter()
                    .flat_map(|(c, q, v)| [(c.clone(), *q), (format!("{c}'"), *v)])
                    .collect(),
                accelerations.as_deref(),
            ),
            _ => (Vec::new(), None),
        };
        Ok(component_matrices(model, &at, accelerations)?)
    }

    /// A system from dense matrices (rows and columns in coordinate order), with no inputs
    /// and no components.
    pub fn from_dense(
        name: &str,
        coordinates: &[&str],
        m: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        k: MatRef<'_, f64>,
    ) -> Result<System, ModalError> {
        let n = coordinates.len();
        let sparse = |label: &str, a: MatRef<'_, f64>| -> Result<NumericMatrix, ModalError> {
            if a.nrows() != n || a.ncols() != n {
                return Err(ModalError::Shape(format!(
                    "{label} must be {n} × {n} (one row and column per coordinate)"
                )));
            }
            Ok(NumericMatrix {
                n,
                rows: (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| (j, a[(i, j)]))
                            .filter(|&(_, v)| v != 0.0)
                            .collect()
                    })
                    .collect(),
            })
        };
        let mut system = System {
            name: name.to_string(),
            coordinates: coordinates.iter().map(|s| s.to_string()).collect(),
            matrices: NumericMatrices {
                m: sparse("M", m)?,
                c: sparse("C", c)?,
                k: sparse("K", k)?,
            },
            inputs: Ok(Vec::new()),
            components: Vec::new(),
            constant_load: vec![0.0; n],
            origin: Origin::Given,
            units: UnitSystem::None,
            notes: Vec::new(),
        };
        system.check()?;
        system.drop_negligible_masses();
        Ok(system)
    }

    /// The number of coordinates.
    pub fn len(&self) -> usize {
        self.coordinates.len()
    }

    /// Whether it has no coordinates.
    pub fn is_empty(&self) -> bool {
        self.coordinates.is_empty()
    }

    /// Treats negligible masses as none ([`sulky_mech::negligible_mass`], the rule the solvers
    /// follow too), with a note naming each.
    fn drop_negligible_masses(&mut self) {
        for (i, mass) in self.matrices.drop_negligible_masses() {
            self.notes.push(format!(
                "`{}` has a negligible mass ({} in M against {} for the largest): treated as massless",
                self.coordinates[i],
                sulky_expr::shortest(mass),
                sulky_expr::shortest(
                    self.matrices
                        .m
                        .rows
                        .iter()
                        .flatten()
                        .fold(0.0f64, |a, &(_, v)| a.max(v.abs()))
                )
            ));
        }
    }

    /// Rejects empty systems and entries that are not finite numbers.
    fn check(&self) -> Result<(), ModalError> {
        if self.coordinates.is_empty() {
            return Err(ModalError::Empty);
        }
        for (label, m) in [
            ("M", &self.matrices.m),
            ("C", &self.matrices.c),
            ("K", &self.matrices.k),
        ] {
            for (i, row) in m.rows.iter().enumerate() {
                if let Some(&(j, v)) = row.iter().find(|(_, v)| !v.is_finite()) {
                    return Err(ModalError::NotFinite {
                        matrix: label,
                        row: self.coordinates[i].clone(),
                        column: self.coordinates[j].clone(),
                        value: v,
                    });
                }
            }
        }
        if let Ok(inputs) = &self.inputs {
            for input in inputs {
                for column in &input.columns {
                    if let Some((i, v)) = column.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                        return Err(ModalError::Port(format!(
                            "input `{}` enters the equation of `{}` with the coefficient {v}, not a finite number",
                            input.input, self.coordinates[i]
                        )));
                    }
                }
            }
        }
        if let Some(i) = self.constant_load.iter().position(|v| !v.is_finite()) {
            return Err(ModalError::Matrices(format!(
                "the constant load on `{}` is {}, not a finite number",
                self.coordinates[i], self.constant_load[i]
            )));
        }
        Ok(())
    }

    /// The dense matrices.
    pub(crate) fn dense(&self) -> Dense {
        let one = |a: &NumericMatrix| {
            let dense = a.dense();
            let empty = a.rows.iter().all(Vec::is_empty);
            let symmetric = empty || exactly_symmetric(dense.as_ref());
            (dense, symmetric)
        };
        let ((m, sm), (c, sc), (k, sk)) = (
            one(&self.matrices.m),
            one(&self.matrices.c),
            one(&self.matrices.k),
        );
        Dense {
            m,
            c,
            k,
            symmetric: [sm, sc, sk],
        }
    }

    /// Whether C has no nonzero entry.
    pub(crate) fn undamped(&self) -> bool {
        self.matrices.c.rows.iter().all(Vec::is_empty)
    }

    /// The unit of time-based numbers in the output ("s" either way) and of the matrices.
    pub(crate) fn units_note(&self) -> &'static str {
        match self.units {
            UnitSystem::Si => "SI units",
            UnitSystem::None => "the model's own units (units: none)",
        }
    }
}
