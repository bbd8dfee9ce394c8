//! Benchmark cases shared by the criterion bench (`benches/modes.rs`) and the timing example
//! (`examples/modal_timing.rs`, which `scripts/bench/modal_compare.py` runs beside SciPy).

use sulky_modal::System;

/// Mass and stiffness of the chains (SI).
pub const MASS: f64 = 1.0;
/// Spring stiffness of the chains.
pub const STIFFNESS: f64 = 1000.0;
/// Rayleigh damping C = A·M + B·K of the damped chains.
pub const RAYLEIGH: (f64, f64) = (0.5, 1e-4);
/// The dashpot from the first mass to the ground of [`Damping::Local`] (N·s/m).
pub const DASHPOT: f64 = 5.0;

/// How a chain is damped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damping {
    /// C = 0.
    None,
    /// C = A·M + B·K ([`RAYLEIGH`]): classical damping, the undamped modes decouple it.
    Rayleigh,
    /// Rayleigh damping and a dashpot of [`DASHPOT`] from the first mass to the ground: C
    /// couples the modes, so the analysis needs the 2n × 2n state matrix.
    Local,
}

/// A fixed–fixed chain of `n` equal masses and `n + 1` equal springs.
pub fn chain(n: usize, damping: Damping) -> System {
    let names: Vec<String> = (1..=n).map(|i| format!("x[{i}]")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let k: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    if i == j {
                        2.0 * STIFFNESS
                    } else if i.abs_diff(j) == 1 {
                        -STIFFNESS
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let m: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { MASS } else { 0.0 }).collect())
        .collect();
    let c: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| match damping {
                    Damping::None => 0.0,
                    Damping::Rayleigh => RAYLEIGH.0 * m[i][j] + RAYLEIGH.1 * k[i][j],
                    Damping::Local => {
                        let local = if i == 0 && j == 0 { DASHPOT } else { 0.0 };
                        RAYLEIGH.0 * m[i][j] + RAYLEIGH.1 * k[i][j] + local
                    }
                })
                .collect()
        })
        .collect();
    let dense = |a: &[Vec<f64>]| faer::Mat::from_fn(n, n, |i, j| a[i][j]);
    System::from_dense(
        &format!("chain-{n}"),
        &refs,
        dense(&m).as_ref(),
        dense(&c).as_ref(),
        dense(&k).as_ref(),
    )
    .expect("a chain is a valid system")
}

/// The corrected eight-DOF thesis model (models/thesis/eight-dof.yaml).
pub fn eight_dof() -> System {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/thesis/eight-dof.yaml"
    );
    let model = sulky_model::load_file(std::path::Path::new(path), &[]).expect("eight-dof loads");
    System::from_model(&model, &[]).expect("eight-dof derives")
}

/// The frequency-response case: input, output and grid of the eight-DOF model.
pub const FRF: (&str, &str, f64, f64, usize) = ("F1", "x2", 0.1, 100.0, 10_000);
