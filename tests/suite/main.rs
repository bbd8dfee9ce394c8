//! The integration tests of this package, one binary (each module was a test file of its
//! own: one binary links once, where many took most of the test build's time).

mod cli;
mod cli_modal;
mod cli_outputs;
mod common;
mod eom_snapshots;
mod fuzz;
mod fuzz_models;
mod hardening;
mod hardening_files;
mod optimize;
mod planar;
mod signal;
mod sweep;
