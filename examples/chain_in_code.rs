//! A model made in code: a chain of N equal masses and springs fixed at one end, written as
//! model text by a loop, and its natural frequencies against the closed form
//! ω_j = 2√(k/m)·sin((2j − 1)π / (2(2N + 1))).
//!
//! ```text
//! cargo run --release --example chain_in_code [-- N]
//! ```

use std::f64::consts::PI;
use std::fmt::Write;

fn chain(n: usize) -> String {
    let mut text = String::from(
        "sulky: 1\nname: chain\nparameters:\n  m: 1 [kg]\n  k: 100 [N/m]\ncoordinates:\n",
    );
    for i in 0..n {
        let _ = writeln!(text, "  x{i}: {{unit: m}}");
    }
    text.push_str("components:\n");
    for i in 0..n {
        let _ = writeln!(text, "  - {{type: mass, coordinate: x{i}, value: m}}");
        let left = if i == 0 {
            "0".to_string()
        } else {
            format!("x{}", i - 1)
        };
        let _ = writeln!(
            text,
            "  - {{type: spring, between: [{left}, x{i}], stiffness: k}}"
        );
    }
    text
}

fn main() -> Result<(), sulky::Error> {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let model = sulky::Model::from_yaml_named(&chain(n), "chain.yaml")?;
    let modes = model.modes()?;
    let mut worst = 0.0_f64;
    for (j, f) in modes.freq_hz().iter().enumerate() {
        let exact = 2.0 * 10.0 * ((2 * j + 1) as f64 * PI / (2.0 * (2 * n + 1) as f64)).sin();
        worst = worst.max((2.0 * PI * f - exact).abs() / exact);
    }
    println!(
        "{n} masses: {} modes, largest relative error {worst:.2e}",
        modes.freq_hz().len()
    );
    assert!(
        worst < 1e-9,
        "the chain's frequencies differ from the closed form"
    );
    Ok(())
}
