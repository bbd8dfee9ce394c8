//! Shared by `parser_robustness.rs` and `fuzz_regressions.rs`: the checks every input must
//! pass, and the generators of random and hostile inputs. Each test binary uses a part.
#![allow(dead_code)]

pub mod checks;
pub mod inputs;
