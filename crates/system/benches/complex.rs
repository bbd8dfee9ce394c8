//! The complex solver's two kernels against size: one factorisation and solve of a dense,
//! diagonally dominant n×n complex system (the shape of K − ω²M + iωC off resonance), the
//! matrix copied in from a kept original each time (as a sweep refills it per case). Chooses
//! `linalg::complex::UNBLOCKED_LIMIT`, the largest n for which the unblocked kernel is the
//! faster.
//!
//! ```sh
//! cargo bench -p sulky-system --bench complex -- --warm-up-time 1 --measurement-time 3
//! ```

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::c64;
use sulky_system::linalg::complex::{ComplexLu, Kernel};

/// A dense n×n system, column-major, with entries in [−0.5, 0.5)² and a dominant diagonal.
fn system(n: usize) -> (Vec<c64>, Vec<c64>) {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut a: Vec<c64> = (0..n * n).map(|_| c64::new(next(), next())).collect();
    for i in 0..n {
        a[i + i * n] += c64::new(n as f64, 0.0);
    }
    let b = (0..n).map(|_| c64::new(next(), next())).collect();
    (a, b)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("complex_lu");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    for n in [1, 2, 3, 4, 6, 8, 9, 10, 12, 16, 32, 64] {
        let (a0, b0) = system(n);
        for (name, kernel) in [("unblocked", Kernel::Unblocked), ("faer", Kernel::Faer)] {
            let mut lu = ComplexLu::with_kernel(n, kernel);
            let (mut a, mut b) = (a0.clone(), b0.clone());
            group.bench_with_input(BenchmarkId::new(name, n), &n, |bench, _| {
                bench.iter(|| {
                    a.copy_from_slice(&a0);
                    b.copy_from_slice(&b0);
                    lu.factor_solve(black_box(&mut a), black_box(&mut b), 0.0)
                        .expect("a dominant diagonal is regular");
                    b[0]
                })
            });
        }
    }
    group.finish();

    // Banded systems: p subdiagonals and p superdiagonals (p = 1: a chain's K − ω²M + iωC).
    let mut group = c.benchmark_group("complex_lu_banded");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    for (p, n) in [
        (1, 12),
        (1, 16),
        (1, 32),
        (1, 64),
        (2, 16),
        (2, 32),
        (4, 16),
        (4, 32),
        (4, 64),
        (8, 64),
    ] {
        let (mut a0, b0) = system(n);
        for j in 0..n {
            for i in 0..n {
                if i.abs_diff(j) > p {
                    a0[i + j * n] = c64::new(0.0, 0.0);
                }
            }
        }
        for (name, kernel) in [("unblocked", Kernel::Unblocked), ("faer", Kernel::Faer)] {
            let mut lu = ComplexLu::with_kernel(n, kernel);
            let (mut a, mut b) = (a0.clone(), b0.clone());
            group.bench_with_input(
                BenchmarkId::new(format!("{name}/p{p}"), n),
                &n,
                |bench, _| {
                    bench.iter(|| {
                        a.copy_from_slice(&a0);
                        b.copy_from_slice(&b0);
                        lu.factor_solve(black_box(&mut a), black_box(&mut b), 0.0)
                            .expect("a dominant diagonal is regular");
                        b[0]
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
