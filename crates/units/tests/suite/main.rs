//! The integration tests of this package, one binary (each module was a test file of its
//! own: one binary links once, where many took most of the test build's time).

mod analysis;
mod exact;
mod pint_reference;
mod robustness;
mod table;
