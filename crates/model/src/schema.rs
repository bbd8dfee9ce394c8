//! The JSON Schema (draft-07) of the model format, for editors and external tools.
//!
//! It is built from the same key tables the validator uses (`validate::TOP`,
//! `components::keys`, ...), so the two cannot drift apart; a test keeps the committed copy in
//! `docs/model.schema.json` in step. The schema describes structure only: expressions are
//! strings (or numbers) whose meaning `sulky check` verifies.

use serde_json::{Map, Value, json};

use crate::components::{TYPES, keys, required};
use crate::coords::COORDINATE_KEYS;
use crate::formulation::{LAGRANGIAN_KEYS, MATRIX_KEYS};
use crate::validate::TOP;

/// What a key means, for the schema's `description`s.
fn describe(key: &str) -> &'static str {
    match key {
        "sulky" => "Format version: 1.",
        "name" => "The model's name (the file name when absent).",
        "description" => "Free text.",
        "units" => {
            "si (default): values may carry units and are converted to SI, dimensions checked; none: numbers taken as given."
        }
        "parameters" => "Named constants: name -> expression. Any order; cycles are errors.",
        "coordinates" => "Generalised coordinates, in this order everywhere.",
        "inputs" => "Prescribed functions of t: name -> expression, or a table read from a file.",
        "components" => "Masses, inertias, springs, dampers, wheels, forces, torques and gravity.",
        "bodies" => {
            "Rigid bodies in the plane, each joined to its parent (ground or another body): name -> body."
        }
        "parent" => "The body it is joined to, or `ground` (the default).",
        "joint" => "How it moves relative to its parent: hinge, slider, fixed or free.",
        "mass" => "The body's mass (0 for a massless link).",
        "com" => "Its centre of mass [x, y] in its own frame (default [0, 0]).",
        "points" => "Named points of the body: name -> [x, y] in its own frame.",
        "axis" => "A slider's direction of travel [x, y] in the parent's frame (default [1, 0]).",
        "angle" => "A fixed joint's angle to its parent (default 0).",
        "length" => "A spring's free length between points in the plane (default 0).",
        "along" => "A fixed direction [x, y] a spring or damper in the plane acts along.",
        "frame" => {
            "The body whose frame a force's components are written in (default the ground's)."
        }
        "body" => "The body a torque acts on.",
        "lagrangian" => {
            "Energies and generalised forces given directly (added to the components')."
        }
        "equations" => "Hand-derived equations: coordinate -> 'lhs = rhs'.",
        "matrices" => "M q'' + C q' + K q = F given directly.",
        "t-end" => "End time of the simulation (s, or a time quantity).",
        "method" => "Integration method (auto chooses: exact for linear models, dopri5 otherwise).",
        "dt" => "Step of fixed-step methods (s).",
        "output-step" => "Output grid step (s).",
        "rtol" => "Relative tolerance of adaptive methods.",
        "atol" => "Absolute tolerance of adaptive methods.",
        "simulate" => {
            "Simulation settings: t-end, method, dt, output-step, rtol, atol (command-line options override them)."
        }
        "unit" => "The coordinate's unit, such as m or rad.",
        "initial" => {
            "Initial value (expression of parameters; plain numbers in the coordinate's unit)."
        }
        "rate" => "Initial rate.",
        "count" => "Makes a family name[1] ... name[count].",
        "coordinate" => "The coordinate it acts on.",
        "at" => {
            "The point it acts at: an expression of coordinates and inputs (0 is the ground), a point in the plane {x, y} or body.point."
        }
        "value" => "Its mass, inertia or force.",
        "between" => "The two points it joins.",
        "stiffness" => "Spring constant.",
        "potential" => "A nonlinear potential in the name `stretch`.",
        "coefficient" => "Damping coefficient.",
        "radius" => "Rolling radius.",
        "inertia" => "Moment of inertia about the axle.",
        "g" => "Acceleration of gravity.",
        "masses" => "Names of the mass components it acts on (all when absent).",
        "direction" => "Factor turning a position into height (default 1).",
        "kinetic" => "Kinetic energy T.",
        "dissipation" => "Rayleigh dissipation function D.",
        "forces" => "Generalised forces: coordinate -> expression.",
        "M" => "Mass matrix (rows of expressions).",
        "C" => "Damping matrix.",
        "K" => "Stiffness matrix.",
        "F" => "Forcing vector.",
        _ => "",
    }
}

fn expression() -> Value {
    // Booleans too: YAML 1.1 readers take the names `y`, `n`, `on`, `off` for booleans, and
    // sulky reads them back as names.
    json!({"type": ["string", "number", "boolean"], "description": "An expression, such as `1/2*k*x^2` or `14 [in]`."})
}

fn expression_map(description: &str) -> Value {
    json!({"type": "object", "description": description, "additionalProperties": expression()})
}

/// `inputs: {x1: {table: FILE, column: COL, unit: U}}` (crate::tables).
fn table_input() -> Value {
    object(
        &crate::tables::TABLE_KEYS,
        &["table", "column"],
        |k| match k {
            "table" => {
                json!({"type": "string", "description": "A CSV file or a workbook (.xlsx, .ods), relative to the model file's folder."})
            }
            "time" => {
                json!({"type": ["string", "integer"], "description": "The time column (seconds): its name or 0-based position (default `t`, `time` or `time_s`, else the first)."})
            }
            "of" => {
                let mut e = expression();
                e["description"] = json!(
                    "Makes the table a function of the motion instead of time: the argument, an expression of coordinates, parameters and t (a road profile under a wheel: `of: xw`)."
                );
                e
            }
            "argument" => {
                json!({"type": ["string", "integer"], "description": "With `of`: the argument's column (in the SI unit of `of`), its name or 0-based position (default the first)."})
            }
            "column" => {
                json!({"type": ["string", "integer"], "description": "The data column: its name or 0-based position."})
            }
            "sheet" => {
                json!({"type": "string", "description": "A workbook's sheet (default the first)."})
            }
            "unit" => {
                json!({"type": "string", "description": "The column holds the input itself, in this unit (m, ft, N)."})
            }
            "scale" => {
                json!({"type": ["string", "number"], "description": "The column is an acceleration in g, m/s^2, ft/s^2 or a factor to m/s^2, integrated twice into a displacement."})
            }
            "band" => {
                json!({"type": "string", "description": "LOW..HIGH in Hz: the band an acceleration is integrated in.", "pattern": "^\\s*[0-9.eE+-]+\\s*\\.\\.\\s*[0-9.eE+-]+\\s*$"})
            }
            "interpolate" => {
                json!({"enum": ["cubic", "linear"], "description": "Between the samples: cubic (not-a-knot spline, C2; default) or linear."})
            }
            _ => expression(),
        },
    )
}

fn matrix() -> Value {
    json!({"type": "array", "items": {"type": "array", "items": expression()}})
}

fn object(keys: &[&str], required: &[&str], value: impl Fn(&str) -> Value) -> Value {
    let mut properties = Map::new();
    for &k in keys {
        let mut v = value(k);
        if let Some(o) = v.as_object_mut() {
            o.entry("description").or_insert(json!(describe(k)));
        }
        properties.insert(k.to_string(), v);
    }
    json!({"type": "object", "properties": properties, "required": required, "additionalProperties": false})
}

fn component(ty: &str) -> Value {
    let mut all = vec!["type", "name", "for"];
    all.extend_from_slice(keys(ty));
    let mut req = vec!["type"];
    req.extend_from_slice(required(ty));
    object(&all, &req, |k| match k {
        "type" => json!({"const": ty}),
        "name" => {
            json!({"type": "string", "description": "A name for diagnostics and references."})
        }
        "for" => {
            json!({"type": "string", "description": "Repeats the component: `i in 1..N`.", "pattern": "^\\s*[A-Za-z_][A-Za-z0-9_]*\\s+in\\s+.+\\.\\..+$"})
        }
        "between" => json!({"type": "array", "items": point(), "minItems": 2, "maxItems": 2}),
        "at" => point(),
        "value" if ty == "force" => json!({"oneOf": [expression(), pair()]}),
        "direction" => json!({"oneOf": [expression(), pair()]}),
        "along" => pair(),
        "frame" | "body" => json!({"type": "string"}),
        "masses" => json!({"type": "array", "items": {"type": "string"}}),
        "coordinate" => json!({"type": "string"}),
        _ => expression(),
    })
}

/// `[x, y]`: a point's coordinates in a frame, or a direction.
fn pair() -> Value {
    json!({"type": "array", "items": expression(), "minItems": 2, "maxItems": 2})
}

/// A point: an expression on a line, `{x, y}` (with `body:` for a body's frame) in the plane,
/// or a body's named point `body.point` (a string, as an expression is).
fn point() -> Value {
    json!({"oneOf": [
        expression(),
        {"type": "object", "properties": {"x": expression(), "y": expression(), "body": {"type": "string"}}, "required": ["x", "y"], "additionalProperties": false},
    ]})
}

/// A body of `bodies:`.
fn body() -> Value {
    use crate::planar::{BODY_KEYS, JOINT_TYPES, joint_keys};
    let joints: Vec<Value> = JOINT_TYPES
        .iter()
        .map(|&ty| {
            object(joint_keys(ty), &["type"], |k| match k {
                "type" => json!({"const": ty}),
                "at" => json!({"description": "The joint's point [x, y] in the parent's frame (default [0, 0]).", "type": "array", "items": expression(), "minItems": 2, "maxItems": 2}),
                "axis" => pair(),
                "coordinates" => json!({"description": "A free joint's x travel, y travel and angle.", "type": "array", "items": expression(), "minItems": 3, "maxItems": 3}),
                "coordinate" => json!({"description": "The joint's coordinate: a hinge's angle or a slider's travel (an expression, usually a coordinate's name).", "oneOf": [expression()]}),
                _ => expression(),
            })
        })
        .collect();
    object(&BODY_KEYS, &["joint", "mass"], |k| match k {
        "parent" => json!({"type": "string"}),
        "joint" => json!({"oneOf": joints}),
        "com" => pair(),
        "points" => json!({"type": "object", "additionalProperties": pair()}),
        "inertia" => {
            json!({"description": "Its moment of inertia about its centre of mass (default 0).", "oneOf": [expression()]})
        }
        _ => expression(),
    })
}

/// The schema, as a JSON value.
pub fn schema() -> Value {
    let coordinate = object(&COORDINATE_KEYS, &[], |k| match k {
        "unit" => json!({"type": "string"}),
        "count" => {
            json!({"type": ["integer", "string", "boolean"], "description": "Makes a family name[1] ... name[count] (an expression of parameters)."})
        }
        _ => expression(),
    });
    let mut root = object(&TOP, &["sulky"], |k| match k {
        "sulky" => json!({"const": 1}),
        "name" | "description" => json!({"type": "string"}),
        "units" => json!({"enum": ["si", "none"]}),
        "parameters" => expression_map(describe(k)),
        "inputs" => json!({
            "type": "object",
            "description": describe(k),
            "additionalProperties": {"oneOf": [expression(), table_input()]},
        }),
        "coordinates" => json!({"type": "object", "additionalProperties": coordinate}),
        "bodies" => {
            json!({"type": "object", "description": describe(k), "additionalProperties": body()})
        }
        "components" => {
            json!({"type": "array", "items": {"oneOf": TYPES.iter().map(|t| component(t)).collect::<Vec<_>>()}})
        }
        "lagrangian" => object(&LAGRANGIAN_KEYS, &[], |k| {
            if k == "forces" {
                expression_map(describe(k))
            } else {
                expression()
            }
        }),
        "equations" => json!({"type": "object", "additionalProperties": {"type": "string"}}),
        "matrices" => object(&MATRIX_KEYS, &["M"], |k| {
            if k == "F" {
                json!({"type": "array", "items": expression()})
            } else {
                matrix()
            }
        }),
        "simulate" => object(&crate::simulate::SIMULATE_KEYS, &[], |k| match k {
            "method" => json!({"enum": crate::simulate::METHODS}),
            _ => expression(),
        }),
        _ => json!({"type": "object"}),
    });
    if let Some(o) = root.as_object_mut() {
        o.insert(
            "$schema".into(),
            json!("http://json-schema.org/draft-07/schema#"),
        );
        o.insert(
            "$id".into(),
            json!("https://sulky.invalid/model.schema.json"),
        );
        o.insert("title".into(), json!("sulky model"));
        o.insert(
            "description".into(),
            json!("A lumped mechanical system for sulky (docs/models.md)."),
        );
    }
    root
}

/// The schema as pretty-printed JSON text, as `sulky schema` prints it.
pub fn schema_text() -> String {
    let mut s = serde_json::to_string_pretty(&schema()).unwrap_or_default();
    s.push('\n');
    s
}
