//! No method allocates inside a step: a counting global allocator (allocation-counter) watches
//! 200 steps (and dense output between them) of every method on linear, nonlinear and massless models.

use crate::common;

use sulky_ode::{Options, Output, Stepper};

fn steps_without_allocation(model: &str, method: &mut dyn Stepper, dt: f64) {
    let (mut mech, _) = common::mechanical(model);
    // The Newmark family integrates the full second-order state, massless coordinates too.
    let second_order = !matches!(method.name(), "rk4" | "dopri5" | "exact");
    let y0 = if second_order {
        mech.full_initial_state()
    } else {
        mech.initial_state()
    };
    let o = Options {
        t_end: 1e6,
        dt: Some(dt),
        output: Output::Steps,
        ..Options::default()
    };
    method.start(&mut mech, &y0, &o).unwrap();
    let mut out = vec![0.0; y0.len()];
    method.step(&mut mech, o.t_end).unwrap();
    let info = allocation_counter::measure(|| {
        for _ in 0..200 {
            method.step(&mut mech, o.t_end).unwrap();
            let mid = 0.5 * (method.t_prev() + method.t());
            method.interpolate(mid, &mut out);
        }
    });
    assert_eq!(
        info.count_total,
        0,
        "{} on {model}: {} allocations in 200 steps",
        method.name(),
        info.count_total
    );
}

#[test]
fn the_counter_counts() {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(vec![1.0f64; 8]);
    });
    assert_eq!(info.count_total, 1);
}

#[test]
fn no_method_allocates_inside_a_step() {
    use sulky_ode::{dopri5, exact, generalized_alpha, hht, newmark, rk4};
    for model in [
        "examples/sdof.yaml",
        "examples/double-pendulum.yaml",
        "thesis/eight-dof-wheels.yaml",
    ] {
        let linear = model != "examples/double-pendulum.yaml";
        let mut methods: Vec<Box<dyn Stepper>> = vec![
            Box::new(rk4::Rk4::new()),
            Box::new(dopri5::Dopri5::new()),
            Box::new(newmark::average_acceleration()),
            Box::new(hht::hht(-0.1).unwrap()),
            Box::new(generalized_alpha::generalized_alpha(0.5).unwrap()),
        ];
        if linear {
            methods.push(Box::new(exact::Exact::new()));
        }
        for m in &mut methods {
            steps_without_allocation(model, m.as_mut(), 1e-4);
        }
    }
}

#[test]
fn refactoring_a_banded_matrix_allocates_nothing() {
    // A Newton iteration on a large nonlinear model refactors its banded iteration matrix
    // inside a step: the factorisation reuses its buffers.
    use sulky_system::linalg::{Dense, Lu};
    let n = 200;
    let mut a = Dense::zeros(n);
    for i in 0..n {
        a[(i, i)] = 4.0;
        if i > 0 {
            a[(i, i - 1)] = -1.0;
            a[(i - 1, i)] = -1.5;
        }
    }
    let mut lu = Lu::new(n);
    lu.factor(&a).unwrap();
    assert!(lu.is_banded());
    let (mut b, mut scratch) = (vec![1.0; n], vec![0.0; n]);
    let info = allocation_counter::measure(|| {
        a[(0, 0)] = 5.0;
        lu.factor(&a).unwrap();
        lu.solve(&mut b, &mut scratch);
    });
    assert_eq!(info.count_total, 0, "{} allocations", info.count_total);
    // And the solve is the solution: A·x = 1.
    let mut ax = vec![0.0; n];
    a.mul_vec(&b, &mut ax);
    assert!(ax.iter().all(|v| (v - 1.0).abs() < 1e-12), "{ax:?}");
}
