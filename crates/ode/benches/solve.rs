//! Time integration of whole trajectories: the general adaptive method (dopri5) against the
//! linear fast paths (the matrix exponential `exact`, and average-acceleration Newmark, which
//! factorises its iteration matrix once on a linear model), on three models:
//!
//! * `disk-newton`: `models/thesis/disk-newton.yaml` (2 coordinates, sinusoidal input) over
//!   10 s: dopri5 at rtol 1e-6, atol 1e-9 with output at every step; exact with output step
//!   1e-3; newmark with dt 1e-3;
//! * `eight-dof`: `models/thesis/eight-dof.yaml` (two massless coordinates made first-order
//!   states, 14 state values) over 60 s: dopri5 as above; exact with output step 1e-2;
//! * `chain-1000`: `models/examples/chain-10000.yaml` loaded with N = 1000 over 10 s, every
//!   bead displaced by 1 cm at rest (the model's own initial state is zero, a trajectory that
//!   never moves): dopri5 as above; newmark with dt 1e-3.
//!
//! Loading, deriving and compiling the model (`Mechanical::new`) happen once, outside the timed
//! loop; each iteration is one whole solve, from a fresh stepper, storing the output. Before
//! timing, each case prints its steps and RHS evaluations (the solve is deterministic, so they
//! are the same in every iteration).
//!
//! ```sh
//! cargo bench -p sulky-ode --bench solve      # about 4 min; results in target/criterion/solve_*
//! ```

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use sulky_ode::{Method, Options, Output, Settings, Stats, Stepper, simulate, solve};
use sulky_system::Mechanical;

/// `models/<path>` compiled, with parameter overrides.
fn mechanical(path: &str, overrides: &[(&str, &str)]) -> Mechanical {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<(String, String)> = overrides
        .iter()
        .map(|&(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let model = sulky_model::load_file(Path::new(&file), &overrides)
        .unwrap_or_else(|e| panic!("{file}: {e:?}"));
    let mut eqs = sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{file}: {e:?}"));
    Mechanical::new(&mut eqs).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn settings(method: Method, t_end: f64, dt: Option<f64>, output_step: Option<f64>) -> Settings {
    Settings {
        method,
        t_end,
        dt,
        output_step,
        rtol: Some(1e-6),
        atol: Some(1e-9),
        ..Settings::default()
    }
}

fn report(case: &str, method: &str, stats: Stats) {
    println!(
        "{case}/{method}: {} steps ({} rejected), {} RHS evaluations, {} LU factorisations",
        stats.steps, stats.rejected, stats.rhs_evaluations, stats.factorisations
    );
}

/// One model through `simulate` (the user-facing path) with each of `runs`.
fn simulated(c: &mut Criterion, case: &str, mech: &mut Mechanical, runs: &[(&str, Settings)]) {
    let mut group = c.benchmark_group(format!("solve_{case}"));
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    for (name, s) in runs {
        let sim = simulate(mech, s, &mut |_| {}).unwrap_or_else(|e| panic!("{case}/{name}: {e}"));
        assert_eq!(sim.method, *name);
        report(case, name, sim.stats);
        group.bench_function(*name, |b| {
            b.iter(|| {
                let sim = simulate(mech, black_box(s), &mut |_| {}).unwrap();
                black_box(sim.states.len())
            });
        });
    }
    group.finish();
}

/// The displaced chain: every bead at 1 cm, at rest.
fn chain_initial_state(n: usize) -> Vec<f64> {
    let mut y0 = vec![0.0; 2 * n];
    y0[..n].fill(0.01);
    y0
}

fn chain(c: &mut Criterion) {
    let mut mech = mechanical("examples/chain-10000.yaml", &[("N", "1000")]);
    let n = mech.coordinates().len();
    assert_eq!(n, 1000);
    let y0 = chain_initial_state(n);
    let options = |dt: Option<f64>| Options {
        t0: 0.0,
        t_end: 10.0,
        rtol: 1e-6,
        atol: 1e-9,
        dt,
        output: Output::Steps,
        ..Options::default()
    };
    let mut group = c.benchmark_group("solve_chain-1000");
    // Whole solves take tenths of a second to seconds: one per sample.
    group
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(10);
    type Make = fn() -> Box<dyn sulky_ode::Stepper>;
    let runs: [(&str, Make, Option<f64>); 2] = [
        (
            "dopri5",
            || Box::new(sulky_ode::dopri5::Dopri5::new()),
            None,
        ),
        (
            "newmark",
            || Box::new(sulky_ode::newmark::average_acceleration()),
            Some(1e-3),
        ),
    ];
    for (name, make, dt) in runs {
        let o = options(dt);
        let sol = solve(make().as_mut(), &mut mech, &y0, &o, &mut |_| {})
            .unwrap_or_else(|e| panic!("chain-1000/{name}: {e}"));
        report("chain-1000", name, sol.stats);
        group.bench_function(name, |b| {
            b.iter(|| {
                let sol =
                    solve(make().as_mut(), &mut mech, black_box(&y0), &o, &mut |_| {}).unwrap();
                black_box(sol.y.len())
            });
        });
    }
    group.finish();
}

/// The exact method's step alone, through `solve` (the driver's per-step work included) with
/// output at every step: the disk (4 states and a sinusoid: the fixed-size step over x and
/// sin, cos), the SDOF on a moving base (2 states) and the thesis's appendix B model as coded
/// (8 states and two sinusoids, 12 in all; unstable, it grows by 10¹⁵ over the run), 10,000
/// steps each.
fn exact_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact_step");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    for (case, path, dt) in [
        ("disk-newton", "thesis/disk-newton.yaml", 1e-3),
        ("sdof", "examples/sdof.yaml", 1e-4),
        ("appendix-b", "thesis/appendix-b-as-coded.yaml", 1e-3),
    ] {
        let mut mech = mechanical(path, &[]);
        let y0 = mech.initial_state();
        let o = Options {
            t0: 0.0,
            t_end: 10_000.0 * dt,
            dt: Some(dt),
            output: Output::Steps,
            ..Options::default()
        };
        let mut exact = sulky_ode::exact::Exact::new();
        let sol = solve(&mut exact, &mut mech, &y0, &o, &mut |_| {})
            .unwrap_or_else(|e| panic!("{case}/exact: {e}"));
        println!(
            "{case}/exact: fixed-size step over {:?}",
            exact.fixed_size()
        );
        report(case, "exact", sol.stats);
        group.bench_function(case, |b| {
            b.iter(|| {
                let mut exact = sulky_ode::exact::Exact::new();
                let sol = solve(&mut exact, &mut mech, black_box(&y0), &o, &mut |_| {}).unwrap();
                black_box(sol.y.len())
            });
        });
        // The steps alone, without the driver's rows: started once, then 10,000 steps from
        // the same start in each iteration.
        group.bench_function(format!("{case}/steps-only"), |b| {
            b.iter(|| {
                exact.start(&mut mech, black_box(&y0), &o).unwrap();
                for _ in 0..10_000 {
                    exact.step(&mut mech, o.t_end).unwrap();
                }
                black_box(exact.y()[0])
            });
        });
    }
    group.finish();
}

fn bench(c: &mut Criterion) {
    exact_step(c);
    let mut disk = mechanical("thesis/disk-newton.yaml", &[]);
    simulated(
        c,
        "disk-newton",
        &mut disk,
        &[
            ("dopri5", settings(Method::Dopri5, 10.0, None, None)),
            ("exact", settings(Method::Exact, 10.0, None, Some(1e-3))),
            ("newmark", settings(Method::Newmark, 10.0, Some(1e-3), None)),
        ],
    );
    let mut eight = mechanical("thesis/eight-dof.yaml", &[]);
    simulated(
        c,
        "eight-dof",
        &mut eight,
        &[
            ("dopri5", settings(Method::Dopri5, 60.0, None, None)),
            ("exact", settings(Method::Exact, 60.0, None, Some(1e-2))),
        ],
    );
    chain(c);
}

criterion_group!(benches, bench);
criterion_main!(benches);
