//! The thesis's Newtonian disk model (its Eq. 13 and 16 as printed) against the same system
//! derived from energies: the comparison names every term that differs.
//!
//! ```text
//! cargo run --release --example newton_vs_lagrange
//! ```

fn main() -> Result<(), sulky::Error> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/models/thesis");
    let newton = sulky::Model::load(format!("{dir}/disk-newton.yaml"))?;
    let lagrange = sulky::Model::load(format!("{dir}/disk-lagrange.yaml"))?;
    let c = lagrange.compare(&newton)?;
    println!(
        "{} against {}: {} at {} random states (largest difference {:.3e})",
        lagrange.name(),
        newton.name(),
        if c.equivalent {
            "equivalent"
        } else {
            "different"
        },
        c.states,
        c.max_difference
    );
    for d in &c.differences {
        println!(
            "  equation of `{}`, term in `{}`: Lagrange has `{}`, Newton has `{}`",
            d.coordinate,
            d.variable.text(),
            d.terms[0],
            d.terms[1]
        );
    }
    for (who, m) in [("Lagrange", &lagrange), ("Newton", &newton)] {
        let modes = m.modes()?;
        println!("{who}: stable {}, {:?} Hz", modes.stable(), modes.freq_hz());
    }
    Ok(())
}
