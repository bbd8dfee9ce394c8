//! Modal analysis cost against size: undamped modes of fixed–fixed chains (Cholesky reduction
//! and the symmetric eigensolver), the damped analysis through the state matrix (a dashpot
//! beside Rayleigh damping: rank structure, 2n × 2n eigenvalues and eigenvectors, classes),
//! the classically damped one (Rayleigh damping alone: the undamped modes and φᵀCφ), and a
//! 10,000-frequency response of the eight-DOF thesis model.
//!
//! ```sh
//! cargo bench -p sulky-modal --bench modes     # about 1 min; results in target/criterion
//! ```
//!
//! The 2,000-DOF cases take seconds each and are timed by `examples/modal_timing.rs` (run by
//! `scripts/bench/modal_compare.py` beside SciPy) instead. 2 s measurement, 10 samples (the
//! machine has 2 cores).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sulky_modal::{FrfSolver, Method, Settings, analyse, undamped_modes};

#[path = "common/mod.rs"]
mod cases;
use cases::Damping;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("modes");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(10);
    for n in [100, 500] {
        let system = cases::chain(n, Damping::None);
        assert_eq!(undamped_modes(&system).unwrap().len(), n);
        group.bench_with_input(BenchmarkId::new("undamped", n), &system, |b, s| {
            b.iter(|| undamped_modes(black_box(s)).unwrap())
        });
    }
    for (name, damping, method) in [
        ("damped", Damping::Local, Method::StateMatrix),
        ("classical", Damping::Rayleigh, Method::ClassicallyDamped),
    ] {
        for n in [100, 200] {
            let system = cases::chain(n, damping);
            let settings = Settings::default();
            let analysis = analyse(&system, &settings).unwrap();
            assert_eq!(
                (analysis.eigenvalues.len(), analysis.method),
                (2 * n, method)
            );
            group.bench_with_input(BenchmarkId::new(name, n), &system, |b, s| {
                b.iter(|| analyse(black_box(s), &settings).unwrap())
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("frf");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(10);
    let system = cases::eight_dof();
    let (input, output, from, to, points) = cases::FRF;
    let omegas: Vec<f64> = (0..points)
        .map(|i| {
            let t = i as f64 / (points - 1) as f64;
            2.0 * std::f64::consts::PI * from * (to / from).powf(t)
        })
        .collect();
    let mut solver = FrfSolver::new(&system, input, output).unwrap();
    group.throughput(Throughput::Elements(points as u64));
    group.bench_function(BenchmarkId::new("eight_dof", points), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &w in &omegas {
                sum += solver.response(black_box(w)).unwrap().norm();
            }
            sum
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
