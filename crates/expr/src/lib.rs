//! sulky's expression language.
//!
//! Every number in a sulky model — parameters, energies, forces, prescribed motions, sweep
//! ranges — is an expression, and the equations of motion come from differentiating them. This
//! crate takes an expression from text to fast numbers in four steps:
//!
//! 1. [`parse()`] turns text into an [`Ast`] with a byte span on every node, so every later
//!    diagnostic can point at the character that caused it;
//! 2. [`Pool::lower`] turns the tree into a node of a hash-consed DAG ([`Pool`], [`Expr`]):
//!    equal subexpressions are one node, and every node is built by constructors that keep it
//!    in canonical form (flattened, like terms collected, constants folded, operands ordered).
//!    Simplification is therefore not a pass but an invariant: two expressions that canonicalise
//!    alike are the same [`Expr`];
//! 3. on the DAG: partial and total time derivatives, substitution, polynomial coefficients,
//!    printing as re-parsable text and as LaTeX;
//! 4. [`Tape::compile`] flattens a set of outputs into one instruction list, each shared node
//!    computed once, evaluated into caller-owned buffers without allocating.
//!
//! Evaluation comes in three strengths: [`Ast::eval`](crate::eval) checks every operation and
//! points at the sub-expression that left the real domain (for parameters, evaluated once);
//! [`Pool::eval`] checks too and names the offending node; [`Tape::eval`] does not check and is
//! the hot path, with [`Tape::eval_checked`] to find the culprit when an output is not finite.
//!
//! # Example
//!
//! Differentiate x·sin(x) symbolically, then compile the expression and its derivative into
//! one tape and check both against the closed form d/dx x·sin(x) = sin(x) + x·cos(x):
//!
//! ```
//! use sulky_expr::{Pool, Scope, Tape};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut pool = Pool::new();
//! let e = pool.parse("x*sin(x)", &Scope::default())?;
//! let x = pool.sym_leaf("x", 0);
//! let de = pool.diff(e, x);
//! // Canonical form: expressions equal up to ordering and like terms are one node.
//! assert_eq!(de, pool.parse("sin(x) + cos(x)*x", &Scope::default())?);
//! assert_eq!(pool.to_text(de), "x*cos(x) + sin(x)");
//!
//! let tape = Tape::compile(&pool, &[e, de], &[x])?;
//! let (mut ws, mut out) = (tape.workspace(), [0.0; 2]);
//! let x0 = 0.7_f64;
//! tape.eval(&[x0], &mut ws, &mut out);
//! assert!((out[0] - x0 * x0.sin()).abs() < 1e-15);
//! assert!((out[1] - (x0.sin() + x0 * x0.cos())).abs() < 1e-15);
//! # Ok(())
//! # }
//! ```

#![cfg_attr(test, allow(clippy::float_cmp, reason = "tests compare exact values"))]

pub mod ast;
pub mod diag;
pub mod func;
pub mod hash;
pub mod parse;

pub use ast::{Ast, AstKind, Factor, NoUnits, Sign, UnitExpr, UnitFactor, UnitResolver};
pub use diag::{Diagnostic, Diagnostics, Severity, Span};
pub use func::Func;
pub use parse::parse;
pub mod diff;
pub mod eval;
mod expand;
pub mod lower;
mod number;
pub mod order;
pub mod poly;
pub mod pool;
pub mod print;
pub mod sinusoid;
pub mod table;
pub mod tape;

pub use eval::EvalError;
pub use expand::EXPAND_BUDGET;
pub use lower::Scope;
pub use number::{shortest, write_integer, write_shortest};
pub use poly::{Linear, NotPolynomial, Quadratic};
pub use pool::{Expr, Leaf, Name, Node, Pool, TableId};
pub use sinusoid::{Sinusoid, Sinusoidal};
pub use table::{Interpolation, Table, TableError};
pub use tape::{BatchWorkspace, MissingInput, Tape, TapeError, TapeWorkspace};
