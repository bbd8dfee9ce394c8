//! Wall-clock timings of sulky's modal analysis, one JSON line per case, for
//! `scripts/bench/modal_compare.py` (which times SciPy on the same matrices):
//!
//! - `eigh`: every undamped mode of a fixed–fixed chain of n masses (`undamped_modes`:
//!   Cholesky reduction and the symmetric eigensolver, eigenvectors included);
//! - `eig_state`: the damped analysis of the same chain with Rayleigh damping and a dashpot
//!   from the first mass to the ground (`analyse`: the rank structure, eigenvalues and
//!   eigenvectors of the 2n × 2n state matrix, classes);
//! - `classical`: the same with Rayleigh damping alone (`analyse`: the undamped modes, each
//!   one's φᵀCφ and the check that C decouples them, classes);
//! - `frf`: a 10,000-frequency response of the eight-DOF thesis model (`FrfSolver`);
//! - `lanczos`: the lowest 10 undamped modes of the 10,000-mass fixed–fixed chain
//!   (models/examples/chain-10000.yaml, loaded outside the timing; `lowest_undamped_modes`:
//!   shift-invert Lanczos on a sparse factorisation).
//!
//! ```sh
//! cargo run --release -p sulky-modal --example modal_timing -- 100 500 2000
//! ```
//!
//! Each case runs `repeat` times (3, once for n ≥ 1000) and reports the best.

use std::time::Instant;

use sulky_modal::{FrfSolver, Settings, System, analyse, lowest_undamped_modes, undamped_modes};

#[path = "../benches/common/mod.rs"]
mod cases;
use cases::Damping;

fn best<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeat {
        let start = Instant::now();
        let v = f();
        best = best.min(start.elapsed().as_secs_f64());
        out = Some(v);
    }
    (best, out.expect("at least one repetition"))
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![100, 500]
    } else {
        sizes
    };
    for &n in &sizes {
        let repeat = if n >= 1000 { 1 } else { 3 };
        let system = cases::chain(n, Damping::None);
        let (t, modes) = best(repeat, || undamped_modes(&system).expect("undamped modes"));
        println!(
            "{{\"case\": \"eigh\", \"n\": {n}, \"seconds\": {t}, \"lowest_omega\": {}}}",
            modes.omega_squared[0].sqrt()
        );
        for (case, damping) in [
            ("eig_state", Damping::Local),
            ("classical", Damping::Rayleigh),
        ] {
            let system = cases::chain(n, damping);
            let settings = Settings::default();
            let (t, a) = best(repeat, || {
                analyse(&system, &settings).expect("damped analysis")
            });
            let slowest = a
                .modes
                .iter()
                .filter_map(|m| m.damping_ratio)
                .fold(f64::INFINITY, f64::min);
            println!(
                "{{\"case\": \"{case}\", \"n\": {n}, \"seconds\": {t}, \"method\": \"{:?}\", \"eigenvalues\": {}, \"smallest_damping_ratio\": {slowest}}}",
                a.method,
                a.eigenvalues.len()
            );
        }
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/examples/chain-10000.yaml"
    );
    let model = sulky_model::load_file(std::path::Path::new(path), &[]).expect("the chain loads");
    let chain = System::from_model(&model, &[]).expect("the chain's matrices");
    let (t, modes) = best(3, || {
        lowest_undamped_modes(&chain, 10).expect("the lowest modes")
    });
    let omegas: Vec<String> = modes
        .omega_squared
        .iter()
        .map(|w2| format!("{}", w2.sqrt()))
        .collect();
    println!(
        "{{\"case\": \"lanczos\", \"n\": {}, \"seconds\": {t}, \"omegas\": [{}]}}",
        chain.len(),
        omegas.join(", ")
    );
    let system = cases::eight_dof();
    let (input, output, from, to, points) = cases::FRF;
    let omegas: Vec<f64> = (0..points)
        .map(|i| {
            let t = i as f64 / (points - 1) as f64;
            2.0 * std::f64::consts::PI * from * (to / from).powf(t)
        })
        .collect();
    let mut solver = FrfSolver::new(&system, input, output).expect("eight-dof frf");
    let (t, sum) = best(5, || {
        omegas
            .iter()
            .map(|&w| solver.response(w).expect("regular frequency").norm())
            .sum::<f64>()
    });
    println!(
        "{{\"case\": \"frf\", \"n\": 8, \"points\": {points}, \"seconds\": {t}, \"points_per_second\": {}, \"sum_magnitude\": {sum}}}",
        points as f64 / t
    );
}
