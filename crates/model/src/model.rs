//! The validated model: what every stage after loading sees.
//!
//! Everything here has been checked: names are unique and known, parameters are acyclic and
//! evaluated (in SI when `units: si`), families and `for` loops are expanded, and every
//! expression is parsed. Each expression keeps its text and where it stands in the file, so a
//! later stage (derivation, dimension checks of energies) can still point at the character.

use sulky_expr::{Ast, Diagnostic, Diagnostics, Span};
use sulky_units::Dim;

/// The text of a model file and the name to show for it.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// The path (or `<embedded>`), as shown in diagnostics.
    pub path: String,
    /// The whole file.
    pub text: String,
}

impl Source {
    /// Renders diagnostics whose spans are byte offsets into this file.
    pub fn render(&self, diagnostics: &Diagnostics) -> String {
        diagnostics.render(&self.text, &self.path)
    }

    /// Renders one diagnostic.
    pub fn render_one(&self, diagnostic: &Diagnostic) -> String {
        diagnostic.render(&self.text, &self.path)
    }
}

/// How values and dimensions are treated (`units:` in the file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UnitSystem {
    /// Values may carry units and are converted to SI; dimensions are checked.
    #[default]
    Si,
    /// Numbers are taken as given and nothing is checked (reproduces inconsistent sources such as
    /// the thesis's MATLAB, which used lb for both mass and force).
    None,
}

impl UnitSystem {
    /// How unit literals are read under this system: SI conversion, or none at all.
    pub fn resolver(self) -> &'static (dyn sulky_expr::UnitResolver + Sync) {
        match self {
            UnitSystem::Si => &sulky_units::SiUnits,
            UnitSystem::None => &sulky_expr::NoUnits,
        }
    }
}

/// An expression from the file, parsed.
#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    /// The expression as written.
    pub text: String,
    /// Its syntax tree; spans are relative to `text`.
    pub ast: Ast,
    /// Byte offset of `text` in the file: add it to a span of `ast` to point into the file.
    pub offset: usize,
    /// Where it sits in the document, such as `components[2].stiffness`.
    pub path: String,
}

impl Expression {
    /// The span of the whole expression in the file.
    pub fn file_span(&self) -> Span {
        Span::new(self.offset, self.offset + self.text.len())
    }

    /// `d` (with a span relative to `text`) moved to point into the file.
    pub fn locate(&self, d: Diagnostic) -> Diagnostic {
        d.offset(self.offset)
    }
}

/// A named constant (`parameters:`).
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// Its defining expression (may use earlier parameters).
    pub expr: Expression,
    /// Its value, in SI under `units: si`.
    pub value: f64,
    /// Its dimension (dimensionless under `units: none`).
    pub dim: Dim,
}

impl Parameter {
    /// The unit its value is written in and its dimension, when the value is a literal
    /// (`4200 [lbf/ft]` gives `lbf/ft`; `0.05` gives `""`, dimensionless); `None` for a value
    /// defined by an expression of other parameters.
    pub fn written_unit(&self) -> Option<(String, Dim)> {
        crate::params::written_unit(&self.expr.text)
    }
}

/// A generalised coordinate (`coordinates:`), one per member of a family.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// Its name: `theta`, or `x[3]` for a member of the family `x`.
    pub name: String,
    /// Its dimension, from `unit:` (length when absent under `units: si`).
    pub dim: Dim,
    /// The initial value (SI).
    pub initial: f64,
    /// The initial rate (SI).
    pub rate: f64,
    /// Where it is declared in the file.
    pub span: Span,
}

/// A prescribed function of time (`inputs:`): base motion or applied force.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Its name.
    pub name: String,
    /// How it is given: a formula or a table.
    pub definition: InputDefinition,
    /// Its dimension.
    pub dim: Dim,
}

impl Input {
    /// Its expression in `t` and parameters, unless it is tabulated.
    pub fn expression(&self) -> Option<&Expression> {
        match &self.definition {
            InputDefinition::Expression(e) => Some(e),
            InputDefinition::Table(_) => None,
        }
    }

    /// Where it is defined in the file.
    pub fn file_span(&self) -> Span {
        match &self.definition {
            InputDefinition::Expression(e) => e.file_span(),
            InputDefinition::Table(t) => t.span,
        }
    }
}

/// How an input is given.
#[derive(Clone, Debug, PartialEq)]
pub enum InputDefinition {
    /// An expression in `t` and parameters.
    Expression(Expression),
    /// Samples read from a file, interpolated.
    Table(TabulatedInput),
}

/// An input read from a recording (`inputs: {x1: {table: arm.csv, column: x, unit: ft}}`).
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedInput {
    /// The interpolant in SI, of time in seconds (or of `of`, in its SI unit).
    pub table: std::sync::Arc<sulky_expr::Table>,
    /// The argument when the table is a function of the motion rather than of time: a road
    /// profile under a wheel, `of: xw` (an expression of coordinates and parameters).
    pub of: Option<Expression>,
    /// The file as written in the model.
    pub file: String,
    /// The column's header.
    pub column: String,
    /// The unit the column was read in (`m` for an integrated acceleration).
    pub unit: String,
    /// Whether the column was an acceleration integrated twice into a displacement.
    pub integrated: bool,
    /// Where the input's map is in the file.
    pub span: Span,
}

/// One component (`components:`), after `for` loops are expanded.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Its name (`name:`, or `<type>[index]` when unnamed); members of a `for` loop get
    /// `name[i]`.
    pub name: String,
    /// What it is.
    pub kind: ComponentKind,
    /// Its place in the document, such as `components[3]`.
    pub path: String,
    /// Where it is in the file.
    pub span: Span,
}

/// The kinds of components and their data. Points are expressions of coordinates and
/// inputs; `0` is the fixed ground.
#[derive(Clone, Debug, PartialEq)]
pub enum ComponentKind {
    /// A point mass: T += ½·m·p'². `coordinate: x` is written as the point `x`.
    Mass {
        /// The point that moves with the mass.
        at: Expression,
        /// The mass.
        value: Expression,
    },
    /// A rotary inertia: T += ½·I·θ'².
    Inertia {
        /// The angle it turns through.
        coordinate: String,
        /// The moment of inertia.
        value: Expression,
    },
    /// A spring between two points: V += ½·k·(a − b)², or `potential` in `stretch` when given.
    Spring {
        /// The two points.
        between: [Expression; 2],
        /// The stiffness (absent when `potential` is given).
        stiffness: Option<Expression>,
        /// A nonlinear potential, an expression in the name `stretch` (= a − b).
        potential: Option<Expression>,
    },
    /// A viscous damper between two points: D += ½·c·(a' − b')².
    Damper {
        /// The two points.
        between: [Expression; 2],
        /// The damping coefficient.
        coefficient: Expression,
    },
    /// A wheel rolling without slip on coordinate `x`: T += ½·I·(x'/r)².
    Wheel {
        /// The coordinate the wheel's centre moves along.
        coordinate: String,
        /// The rolling radius.
        radius: Expression,
        /// The wheel's moment of inertia about its axle.
        inertia: Expression,
    },
    /// A force acting at a point, along the point's direction: Q_i += F·∂p/∂q_i.
    Force {
        /// The point it acts at.
        at: Expression,
        /// The force.
        value: Expression,
    },
    /// Gravity on mass components and bodies: V += m·g·direction·p for each mass at a point p
    /// on a line, V −= m·g·(d·p) for each mass or body centre of mass p in the plane.
    Gravity {
        /// The acceleration of gravity.
        g: Expression,
        /// The names of the mass components and bodies it acts on (all of them when empty).
        masses: Vec<String>,
        /// The factor that turns a point's position on a line into height (1 when positions
        /// point up; `cos(alpha)` on a track tilted by alpha).
        direction: Expression,
        /// The direction gravity pulls in the plane, in the ground frame (`[0, -1]` unless
        /// given: y points up).
        plane: [Expression; 2],
    },
    /// A point mass at a point in the plane: T += ½·m·|p'|².
    PlanarMass {
        /// The point that moves with the mass.
        at: PlanarPoint,
        /// The mass.
        value: Expression,
    },
    /// A spring between two points in the plane, acting along the line between them:
    /// V += ½·k·(|a − b| − L0)², or `potential` in `stretch` = |a − b| − L0 (or along a fixed
    /// direction).
    PlanarSpring {
        /// The two points (boxed: a point in the plane is large beside an expression).
        between: Box<[PlanarPoint; 2]>,
        /// A fixed direction (in the ground's frame) the spring acts along instead, its
        /// stretch n̂·(a − b) − L0 (a tyre's vertical stiffness).
        along: Option<[Expression; 2]>,
        /// The free length L0 (`None`: zero, and V = ½·k·|a − b|², smooth everywhere).
        length: Option<Expression>,
        /// The stiffness (absent when `potential` is given).
        stiffness: Option<Expression>,
        /// A nonlinear potential in the name `stretch`.
        potential: Option<Expression>,
    },
    /// A damper between two points in the plane, along the line between them:
    /// D += ½·c·(d|a − b|/dt)².
    PlanarDamper {
        /// The two points (boxed).
        between: Box<[PlanarPoint; 2]>,
        /// A fixed direction (in the ground's frame) it acts along instead: D += ½·c·(n̂·(a' − b'))².
        along: Option<[Expression; 2]>,
        /// The damping coefficient.
        coefficient: Expression,
    },
    /// A force at a point in the plane: Q_i += F·∂p/∂q_i, its components in the ground frame
    /// or in a body's (turning with it).
    PlanarForce {
        /// The point it acts at.
        at: PlanarPoint,
        /// Its x and y components.
        value: [Expression; 2],
        /// The frame they are written in.
        frame: Frame,
    },
    /// A torque on a body: Q_i += τ·∂φ/∂q_i for the body's angle φ.
    Torque {
        /// The index of the body in [`Model::bodies`].
        body: usize,
        /// The torque, positive counter-clockwise.
        value: Expression,
    },
    /// The inertia of a body of [`Model::bodies`]: T += ½·m·|c'|² + ½·I·φ'² for its centre of
    /// mass c and angle φ (the body's own entry, named as the body, at `bodies.NAME`).
    Body {
        /// The index of the body in [`Model::bodies`].
        body: usize,
    },
}

/// The frame a point's coordinates are written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// The fixed ground (x to the right, y up unless gravity says otherwise).
    Ground,
    /// A body's own frame, by index in [`Model::bodies`]: its origin at the body's joint, its
    /// axes turning with it.
    Body(usize),
}

/// A point in the plane: its coordinates in a frame, expressions of parameters (and, for
/// points that move within a frame, of coordinates, inputs and `t`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarPoint {
    /// The frame `x` and `y` are written in.
    pub frame: Frame,
    /// Its coordinates in that frame.
    pub x: Expression,
    /// Its coordinates in that frame.
    pub y: Expression,
    /// The point as written (`arm.tip`, `{x: xh, y: 0.9 [m]}`), for messages.
    pub text: String,
    /// Where it is written, and its place in the document (`components[2].between[0]`).
    pub span: Span,
    /// Its place in the document.
    pub path: String,
}

/// A rigid body in the plane (`bodies:`), joined to its parent: the bodies form a tree whose
/// root is the ground.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Its name.
    pub name: String,
    /// The frame it is joined to (a body earlier in [`Model::bodies`], or the ground).
    pub parent: Frame,
    /// How it moves relative to its parent.
    pub joint: Joint,
    /// Its mass (may be 0 for a massless link).
    pub mass: Expression,
    /// Its moment of inertia about its centre of mass (0 unless given).
    pub inertia: Expression,
    /// Its centre of mass in its own frame.
    pub com: [Expression; 2],
    /// Its named points in its own frame (`points: {tip: [0, -l]}`).
    pub points: Vec<(String, [Expression; 2])>,
    /// Its place in the document, `bodies.NAME`.
    pub path: String,
    /// Where it is in the file.
    pub span: Span,
}

/// How a body moves relative to its parent. `at` is the joint's point in the parent's frame;
/// the body's frame has its origin there (moved along the axis for a slider) and is turned by
/// the joint's angle.
#[derive(Clone, Debug, PartialEq)]
pub enum Joint {
    /// Turns about `at` by `angle` (counter-clockwise, 0 with the parent's axes).
    Hinge {
        /// The pivot in the parent's frame.
        at: [Expression; 2],
        /// The angle, usually a coordinate.
        angle: Expression,
    },
    /// Slides from `at` along the unit `axis` (in the parent's frame) by `distance`, turning
    /// with the parent.
    Slider {
        /// Where the travel is zero, in the parent's frame.
        at: [Expression; 2],
        /// The direction of travel in the parent's frame (normalised).
        axis: [Expression; 2],
        /// The travel, usually a coordinate.
        distance: Expression,
    },
    /// Rigidly attached at `at`, turned by the constant `angle`.
    Fixed {
        /// Where, in the parent's frame.
        at: [Expression; 2],
        /// Its angle to the parent.
        angle: Expression,
    },
    /// Moves freely in the plane: the origin at `at + (x, y)` and the angle, all in the
    /// parent's frame.
    Free {
        /// The reference point in the parent's frame.
        at: [Expression; 2],
        /// The origin's x travel.
        x: Expression,
        /// The origin's y travel.
        y: Expression,
        /// The angle.
        angle: Expression,
    },
}

impl Joint {
    /// The joint's type as written (`hinge`, `slider`, `fixed`, `free`).
    pub fn kind(&self) -> &'static str {
        match self {
            Joint::Hinge { .. } => "hinge",
            Joint::Slider { .. } => "slider",
            Joint::Fixed { .. } => "fixed",
            Joint::Free { .. } => "free",
        }
    }
}

/// Energies and forces given directly (`lagrangian:`).
#[derive(Clone, Debug, PartialEq)]
pub struct Lagrangian {
    /// Kinetic energy T.
    pub kinetic: Option<Expression>,
    /// Potential energy V.
    pub potential: Option<Expression>,
    /// Rayleigh dissipation function D.
    pub dissipation: Option<Expression>,
    /// Generalised forces, by coordinate name.
    pub forces: Vec<(String, Expression)>,
}

/// A hand-derived equation of motion (`equations:`), `lhs = rhs`.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// The coordinate it belongs to.
    pub coordinate: String,
    /// Left-hand side.
    pub lhs: Expression,
    /// Right-hand side.
    pub rhs: Expression,
}

/// `M q'' + C q' + K q = F` given directly (`matrices:`), rows in coordinate order.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrices {
    /// Mass matrix.
    pub m: Vec<Vec<Expression>>,
    /// Damping matrix (zeros when absent).
    pub c: Vec<Vec<Expression>>,
    /// Stiffness matrix (zeros when absent).
    pub k: Vec<Vec<Expression>>,
    /// Forcing vector (zeros when absent).
    pub f: Vec<Expression>,
}

/// A validated model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The file it came from.
    pub source: Source,
    /// `name:` (the file stem when absent).
    pub name: String,
    /// `description:` (empty when absent).
    pub description: String,
    /// `units:`.
    pub units: UnitSystem,
    /// Parameters in dependency order (each uses only earlier ones).
    pub parameters: Vec<Parameter>,
    /// Coordinates in declaration order, families expanded.
    pub coordinates: Vec<Coordinate>,
    /// Inputs in declaration order.
    pub inputs: Vec<Input>,
    /// Planar bodies (`bodies:`), each after its parent. Each also has a component of kind
    /// [`ComponentKind::Body`] for its inertia.
    pub bodies: Vec<Body>,
    /// Components, `for` loops expanded (and one [`ComponentKind::Body`] per body).
    pub components: Vec<Component>,
    /// Energies given directly (added to those of the components).
    pub lagrangian: Option<Lagrangian>,
    /// Hand-derived equations, one per coordinate, in coordinate order (empty unless the model
    /// uses `equations:`).
    pub equations: Vec<Equation>,
    /// Matrices given directly.
    pub matrices: Option<Matrices>,
    /// `simulate:` settings, when given.
    pub simulate: Option<Simulate>,
    /// Warnings found while validating (the model is usable).
    pub warnings: Vec<Diagnostic>,
}

impl Model {
    /// The parameter called `name`.
    pub fn parameter(&self, name: &str) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The index of the coordinate called `name`.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// The input called `name`.
    pub fn input(&self, name: &str) -> Option<&Input> {
        self.inputs.iter().find(|i| i.name == name)
    }

    /// The name of a frame (`ground` or the body's).
    pub fn frame_name(&self, frame: Frame) -> &str {
        match frame {
            Frame::Ground => "ground",
            Frame::Body(b) => &self.bodies[b].name,
        }
    }
}

/// The model's own simulation settings (`simulate:`); the command line overrides each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Simulate {
    /// End time (s).
    pub t_end: Option<f64>,
    /// Method name, one of [`crate::simulate::METHODS`].
    pub method: Option<String>,
    /// Fixed step (s).
    pub dt: Option<f64>,
    /// Output grid step (s).
    pub output_step: Option<f64>,
    /// Relative tolerance.
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    pub atol: Option<f64>,
}
