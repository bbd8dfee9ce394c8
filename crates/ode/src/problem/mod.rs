//! The problems the methods integrate: the traits ([`crate::System`], [`crate::SecondOrder`]),
//! the compiled model (`Mechanical`, with its massless reduction), the numeric forms of a
//! linear model (affine residual, fixed-size right-hand side, sparse rows, the harmonic forcing
//! basis) and the linear algebra they need (dense LU, the fixed-pattern sparse matrices and
//! their factorisation).

pub(crate) mod affine;
pub mod factor;
pub mod harmonic;
pub mod linalg;
pub(crate) mod linear_rhs;
pub(crate) mod mechanical;
pub(crate) mod rows;
pub mod sparse;
pub(crate) mod system;
