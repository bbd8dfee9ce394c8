//! The state matrix's eigendecomposition with and without faer's parallelism (see Cargo.toml).

use std::time::Instant;

use faer::Mat;
use faer::linalg::solvers::Eigen;

/// [[0, I], [−K, −C]] for the fixed–fixed chain of `n` unit masses (M = I).
fn state_matrix(n: usize) -> Mat<f64> {
    let k = |i: usize, j: usize| match i.abs_diff(j) {
        0 => 2000.0,
        1 => -1000.0,
        _ => 0.0,
    };
    let c = |i: usize, j: usize| 0.5 * f64::from(u8::from(i == j)) + 1e-4 * k(i, j);
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -k(i - n, j),
        (false, false) => -c(i - n, j - n),
    })
}

fn main() {
    for n in [100usize, 500, 1000] {
        let a = state_matrix(n);
        let mut sums = Vec::new();
        for par in [faer::Par::Seq, faer::Par::rayon(2)] {
            faer::set_global_parallelism(par);
            let mut best = f64::INFINITY;
            for _ in 0..if n >= 1000 { 1 } else { 3 } {
                let start = Instant::now();
                let e: Eigen<f64> = a.eigen().expect("the eigenvalue iteration converges");
                best = best.min(start.elapsed().as_secs_f64());
                sums.push((0..2 * n).map(|j| e.S()[j].im.abs()).sum::<f64>());
            }
            println!("n = {n:5}, {par:?}: {best:.4} s");
        }
        // Both settings find the same spectrum (the sum of |Im λ| to 1e-9 relative).
        let spread = sums.iter().fold(0.0f64, |a, s| a.max((s - sums[0]).abs()));
        assert!(spread <= 1e-9 * sums[0], "the spectra differ by {spread}");
    }
}
