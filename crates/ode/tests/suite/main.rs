//! The integration tests of this package, one binary (each module was a test file of its
//! own: one binary links once, where many took most of the test build's time).

mod alloc;
mod alpha_family;
mod common;
mod fixed_form;
mod profile;
mod sdof;
mod stiff;
mod switches;
mod thesis;
