//! The integration tests of this package, one binary (each module was a test file of its
//! own: one binary links once, where many took most of the test build's time).

mod bad_input;
mod common;
mod examples;
mod formulations;
mod models_dir;
mod planar;
mod robustness;
mod schema;
mod tables;
