//! Load a model, change a parameter, and analyse it: M, C, K, modes, a simulation and a
//! frequency response, all through the one crate `sulky`.
//!
//! ```text
//! cargo run --release --example analyse
//! ```

use std::f64::consts::PI;

fn main() -> Result<(), sulky::Error> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/smart-sulky.yaml");
    let model = sulky::Model::load(path)?;
    println!("{}: coordinates {:?}", model.name(), model.coordinates());
    for line in model.equations() {
        println!("  {line}");
    }

    // The thesis's spring is 55 lbf/ft; try twice as stiff (SI: N/m).
    let k = model.parameter("k").expect("the model has a spring rate k");
    let model = model.with_parameter("k", 2.0 * k)?;
    let mck = model.matrices()?;
    for (i, row) in mck.coordinates.iter().enumerate() {
        let k_row: Vec<f64> = (0..mck.k.ncols()).map(|j| mck.k[(i, j)]).collect();
        println!("  K row {row}: {k_row:?}");
    }

    let modes = model.modes()?;
    println!(
        "stable: {}, natural frequencies: {:?} Hz",
        modes.stable(),
        modes.freq_hz()
    );

    let sim = model.simulate(&sulky::SimulateOptions {
        t_end: 10.0,
        ..Default::default()
    })?;
    let theta = sim.column("theta").expect("theta is a coordinate");
    let peak = theta.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!(
        "{} over {} rows: peak |theta| = {peak:.4} rad",
        sim.method,
        sim.time().len()
    );

    // |theta / x1| from 1 to 10 Hz.
    let omegas: Vec<f64> = (1..=10).map(|f| 2.0 * PI * f as f64).collect();
    let h = model.frf("x1", "theta", &omegas)?;
    for (w, z) in omegas.iter().zip(&h) {
        println!("  {:5.1} Hz  |H| = {:.4} rad/m", w / (2.0 * PI), z.norm());
    }
    Ok(())
}
