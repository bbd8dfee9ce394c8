//! A sweep written as the user's own loop: for each damping coefficient, the damping ratio of
//! the slowest mode and the peak of the simulated response. The model is derived once; each
//! step only changes a number.
//!
//! ```text
//! cargo run --release --example sweep_loop
//! ```

fn main() -> Result<(), sulky::Error> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/examples/quarter-car.yaml"
    );
    let mut model = sulky::Model::load(path)?;
    let name = "cs";
    let base = model
        .parameter(name)
        .expect("the quarter car has a damper cs");
    let options = sulky::SimulateOptions {
        t_end: 5.0,
        output_step: Some(0.005),
        ..Default::default()
    };
    println!("{name:>10}  {:>10}  {:>12}", "zeta", "peak |zs|");
    for factor in [0.25, 0.5, 1.0, 2.0, 4.0] {
        model.set_parameter(name, factor * base)?;
        let modes = model.modes()?;
        let zeta = modes
            .modes()
            .iter()
            .find_map(|m| m.damping_ratio)
            .unwrap_or(f64::NAN);
        let sim = model.simulate(&options)?;
        let zs = sim.column("zs").expect("zs is the body's coordinate");
        let peak = zs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        println!("{:>10.1}  {zeta:>10.4}  {peak:>12.5}", factor * base);
    }
    // The same in one call, in parallel: `Model::sweep` with the command line's ranges.
    let sweep = model.sweep(
        &[&format!("{name}=[{}, {}]", 0.5 * base, 2.0 * base)],
        &["amplitude(zs)"],
        &sulky::SweepOptions::default(),
    )?;
    println!("{:?}: {:?}", sweep.metrics, sweep.column("amplitude(zs)"));
    Ok(())
}
