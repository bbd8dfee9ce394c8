//! rodas4 on stiff reference problems with published answers, on index-1 DAEs with closed-form
//! solutions, and at fixed steps for its order; and dopri5's stiffness detection on the same
//! kind of problem.
//!
//! Reference values: F. Mazzia and C. Magherini, *Test Set for Initial Value Problem Solvers*,
//! release 2.4, University of Bari, 2008, problems VDPOL and ROBER (their `solut` routines,
//! computed with RADAU at uround 1.01e-19 and rtol = atol = h0 = 1.1e-18).
//!
//! Step counts are compared with those of Hairer and Wanner's RODAS, whose coefficients rodas4
//! uses: its core integrator, compiled and run on the same problems and settings (with its
//! default first step h0 = 1e-6). Those runs are not reproducible from this repository; the
//! numbers are quoted where they are used.

use sulky_ode::dopri5::Dopri5;
use sulky_ode::rodas4::Rodas4;
use sulky_ode::{Options, Output, Solution, SolveError, Stats, Stepper, solve};
use sulky_system::linalg::Dense;
use sulky_system::sparse::Sparse;
use sulky_system::{EvalError, JacobianWork, System};

fn run(sys: &mut dyn System, y0: &[f64], options: &Options) -> Result<Solution, SolveError> {
    solve(&mut Rodas4::new(), sys, y0, options, &mut |_| {})
}

/// Van der Pol's equation in Hairer's scaling (test set problem VDPOL):
/// y1' = y2, ε·y2' = (1 − y1²)·y2 − y1, with a symbolic Jacobian.
struct VanDerPol {
    eps: f64,
}

impl System for VanDerPol {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        y: &[f64],
        _f0: &[f64],
        jac: &mut Sparse,
        _work: &mut JacobianWork,
    ) -> Result<(), EvalError> {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / self.eps;
        jac[(1, 1)] = (1.0 - y[0] * y[0]) / self.eps;
        Ok(())
    }

    fn jacobian_rhs_cost(&self) -> u64 {
        0
    }

    fn is_autonomous(&self) -> bool {
        true
    }
}

/// VDPOL's reference solution at t = 2 (ε = 1e-6, y(0) = (2, 0)).
const VDPOL_REF: [f64; 2] = [1.706167732170483, -0.8928097010247975];

/// Robertson's chemical kinetics (test set problem ROBER), with its symbolic Jacobian as the
/// test set supplies it. In DAE form the third equation is replaced by the conservation law
/// y1 + y2 + y3 = 1, with E = diag(1, 1, 0).
///
/// Not with the default forward differences: their step, √ε·max(|y2|, 1e-5), is far larger
/// than y2 itself (1e-13 late in the run), so ∂f3/∂y2 = 6e7·y2 comes out wrong by 75% and, with
/// steps of 1e8, a Rosenbrock method loses its order. Hairer and Wanner's RODAS shows the same:
/// on this problem at rtol 1e-8, atol 1e-14 it takes 88 400 steps with its own difference
/// Jacobian and 1409 with the symbolic one.
struct Robertson {
    mass: Option<Sparse>,
}

impl Robertson {
    fn ode() -> Self {
        Robertson { mass: None }
    }

    fn dae() -> Self {
        let mut e = Dense::identity(3);
        e[(2, 2)] = 0.0;
        Robertson {
            mass: Some(Sparse::from_dense(&e)),
        }
    }
}

impl System for Robertson {
    fn dim(&self) -> usize {
        3
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        let (r1, r2, r3) = (0.04 * y[0], 1e4 * y[1] * y[2], 3e7 * y[1] * y[1]);
        dy[0] = -r1 + r2;
        dy[1] = r1 - r2 - r3;
        dy[2] = if self.mass.is_some() {
            y[0] + y[1] + y[2] - 1.0
        } else {
            r3
        };
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        y: &[f64],
        _f0: &[f64],
        jac: &mut Sparse,
        _work: &mut JacobianWork,
    ) -> Result<(), EvalError> {
        jac.fill_zero();
        jac[(0, 0)] = -0.04;
        jac[(0, 1)] = 1e4 * y[2];
        jac[(0, 2)] = 1e4 * y[1];
        jac[(1, 0)] = 0.04;
        jac[(1, 1)] = -1e4 * y[2] - 6e7 * y[1];
        jac[(1, 2)] = -1e4 * y[1];
        if self.mass.is_some() {
            for j in 0..3 {
                jac[(2, j)] = 1.0;
            }
        } else {
            jac[(2, 1)] = 6e7 * y[1];
        }
        Ok(())
    }

    fn jacobian_rhs_cost(&self) -> u64 {
        0
    }

    fn mass(&self) -> Option<&Sparse> {
        self.mass.as_ref()
    }

    fn is_autonomous(&self) -> bool {
        true
    }
}

/// ROBER's reference solution at t = 1e11.
const ROBER_REF: [f64; 3] = [
    0.2083340149701255e-7,
    0.8333360770334713e-13,
    0.999999979166505, // printed 0.9999999791665050 in the test set
];

fn rober_options() -> Options {
    Options {
        t_end: 1e11,
        rtol: 1e-8,
        atol: 1e-14,
        ..Options::default()
    }
}

/// max_i |y_i − ref_i| / (atol/rtol + |ref_i|): the test set's mixed error, whose −log10 is
/// its "mescd" (correct digits).
fn mixed_error(y: &[f64], reference: &[f64], options: &Options) -> f64 {
    y.iter()
        .zip(reference)
        .map(|(a, r)| (a - r).abs() / (options.atol / options.rtol + r.abs()))
        .fold(0.0, f64::max)
}

/// rhs evaluations rodas4 should report: f(t0, y0) and the initial-step probe in `start`, then
/// per step f(t, y) (reused from `start` by the first), ∂f/∂t for a non-autonomous system,
/// the difference Jacobian's cost, and five stages per factorisation.
fn expected_rhs(stats: &Stats, probe: bool, autonomous: bool, jacobian_cost: u64) -> u64 {
    1 + u64::from(probe)
        + (stats.steps - 1)
        + if autonomous { 0 } else { stats.steps }
        + jacobian_cost * stats.jacobian_evaluations
        + 5 * stats.factorisations
}

#[test]
fn rodas4_van_der_pol_reaches_the_test_set_reference() {
    let options = Options {
        t_end: 2.0,
        rtol: 1e-6,
        atol: 1e-6,
        ..Options::default()
    };
    let sol = run(&mut VanDerPol { eps: 1e-6 }, &[2.0, 0.0], &options).unwrap();
    let err = mixed_error(sol.last(), &VDPOL_REF, &options);
    // To the tolerance asked: a global error within ten times rtol.
    assert!(
        err < 10.0 * options.rtol,
        "mixed error {err:e}: {:?}",
        sol.last()
    );
    // Hairer and Wanner's RODAS (its core integrator, run on this problem with rtol = atol =
    // 1e-6 and h0 = 1e-6; not a published table) takes 1060 accepted steps and 9 rejected;
    // rodas4, starting from its own step estimate, 1060 and 11. Its mixed error here is 1.1e-7
    // (the test set's mescd 7.0).
    let steps = sol.stats.steps;
    assert!((1000..=1120).contains(&steps), "{steps} steps");
    assert_eq!(sol.stats.jacobian_evaluations, steps);
    assert_eq!(
        sol.stats.rhs_evaluations,
        expected_rhs(&sol.stats, true, true, 0)
    );
    insta::assert_debug_snapshot!("rodas4_van_der_pol_stats", sol.stats);
}

#[test]
fn rodas4_robertson_reaches_the_test_set_reference_and_conserves_mass() {
    let options = rober_options();
    let sol = run(&mut Robertson::ode(), &[1.0, 0.0, 0.0], &options).unwrap();
    let err = mixed_error(sol.last(), &ROBER_REF, &options);
    // To the tolerance asked: a global error within ten times rtol.
    assert!(
        err < 10.0 * options.rtol,
        "mixed error {err:e}: {:?}",
        sol.last()
    );
    // RODAS (as above, rtol 1e-8, atol 1e-14, h0 = 1e-6, symbolic Jacobian): 1409 accepted
    // steps, 1 rejected; rodas4: 1407 and 1.
    let steps = sol.stats.steps;
    assert!((1300..=1500).contains(&steps), "{steps} steps");
    for k in 0..sol.t.len() {
        let total: f64 = sol.state(k).iter().sum();
        assert!(
            (total - 1.0).abs() < 1e-10,
            "y1 + y2 + y3 = {total} at t = {}",
            sol.t[k]
        );
    }
    insta::assert_debug_snapshot!("rodas4_robertson_stats", sol.stats);
}

#[test]
fn rodas4_robertson_as_a_dae_agrees_with_the_ode() {
    let options = rober_options();
    let dae = run(&mut Robertson::dae(), &[1.0, 0.0, 0.0], &options).unwrap();
    let ode = run(&mut Robertson::ode(), &[1.0, 0.0, 0.0], &options).unwrap();
    let err = mixed_error(dae.last(), &ROBER_REF, &options);
    // To the tolerance asked: a global error within ten times rtol.
    assert!(
        err < 10.0 * options.rtol,
        "mixed error {err:e}: {:?}",
        dae.last()
    );
    let apart = mixed_error(dae.last(), ode.last(), &options);
    assert!(
        apart < 10.0 * options.rtol,
        "DAE and ODE differ by {apart:e}"
    );
    for k in 0..dae.t.len() {
        let total: f64 = dae.state(k).iter().sum();
        assert!(
            (total - 1.0).abs() < 1e-12,
            "the constraint is off by {:e} at t = {}",
            total - 1.0,
            dae.t[k]
        );
    }
    insta::assert_debug_snapshot!("rodas4_robertson_dae_stats", dae.stats);
}

/// A smooth linear non-autonomous problem with a closed form: a decaying rotation
/// y1 = e^(−t)·cos 10t, y2 = −e^(−t)·sin 10t, and y3' = −2(y3 − cos t) − sin t with
/// y3 = cos t + e^(−2t).
struct Linear;

impl Linear {
    fn exact(t: f64) -> [f64; 3] {
        let d = (-t).exp();
        [
            d * (10.0 * t).cos(),
            -d * (10.0 * t).sin(),
            t.cos() + (-2.0 * t).exp(),
        ]
    }
}

impl System for Linear {
    fn dim(&self) -> usize {
        3
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        dy[0] = -y[0] + 10.0 * y[1];
        dy[1] = -10.0 * y[0] - y[1];
        dy[2] = -2.0 * (y[2] - t.cos()) - t.sin();
        Ok(())
    }

    fn jacobian(
        &mut self,
        _t: f64,
        _y: &[f64],
        _f0: &[f64],
        jac: &mut Sparse,
        _work: &mut JacobianWork,
    ) -> Result<(), EvalError> {
        let rows = [[-1.0, 10.0, 0.0], [-10.0, -1.0, 0.0], [0.0, 0.0, -2.0]];
        for (i, row) in rows.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                jac[(i, j)] = v;
            }
        }
        Ok(())
    }

    fn jacobian_rhs_cost(&self) -> u64 {
        0
    }
}

/// Fixed steps: dt = max_dt = T/n and tolerances so loose that every step is accepted.
/// Returns the largest error at the step points and at the step midpoints (dense output).
fn fixed_step_errors(n: usize) -> (f64, f64) {
    let t_end = 2.0;
    let h = t_end / n as f64;
    let options = Options {
        t_end,
        rtol: 1e6,
        atol: 1e6,
        dt: Some(h),
        max_dt: Some(h),
        output: Output::Refine(2),
        ..Options::default()
    };
    let sol = run(&mut Linear, &Linear::exact(0.0), &options).unwrap();
    assert_eq!(sol.stats.steps, n as u64);
    assert_eq!(sol.stats.rejected, 0);
    let (mut at_steps, mut between) = (0.0f64, 0.0f64);
    for (k, &t) in sol.t.iter().enumerate().skip(1) {
        let exact = Linear::exact(t);
        let e = sol
            .state(k)
            .iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if k % 2 == 0 {
            at_steps = at_steps.max(e);
        } else {
            between = between.max(e);
        }
    }
    (at_steps, between)
}

#[test]
fn rodas4_converges_with_order_four_and_its_dense_output_with_order_three() {
    let ns = [20, 40, 80, 160];
    let errors: Vec<(f64, f64)> = ns.iter().map(|&n| fixed_step_errors(n)).collect();
    for w in errors.windows(2) {
        let order = (w[0].0 / w[1].0).log2();
        assert!(
            (order - 4.0).abs() < 0.3,
            "observed order {order}: {errors:?}"
        );
        let dense = (w[0].1 / w[1].1).log2();
        assert!(dense > 2.7, "dense output order {dense}: {errors:?}");
    }
}

/// A massless node between a spring and a damper, its far end driven: the spring (stiffness k)
/// runs from a base moving as u(t) = U·sin ωt to the node at z, the damper (c) from the node to
/// ground. With no mass at the node its force balance is algebraic, 0 = k(u − z) − c·w, for the
/// node velocity w = z': E = diag(1, 0), an index-1 DAE. Jacobian and ∂f/∂t by differences.
struct MasslessNode {
    k: f64,
    c: f64,
    amplitude: f64,
    omega: f64,
    mass: Sparse,
}

impl MasslessNode {
    fn new() -> Self {
        let mut e = Dense::zeros(2);
        e[(0, 0)] = 1.0;
        let mass = Sparse::from_dense(&e);
        MasslessNode {
            k: 4000.0,
            c: 40.0,
            amplitude: 0.01,
            omega: 2.0 * std::f64::consts::PI * 3.0,
            mass,
        }
    }

    /// With τ = c/k, z' = (u − z)/τ and z(0) = 0:
    /// z = U/(1 + (ωτ)²)·(sin ωt − ωτ·cos ωt + ωτ·e^(−t/τ)), and w = z'.
    fn exact(&self, t: f64) -> [f64; 2] {
        let tau = self.c / self.k;
        let (w, u) = (self.omega, self.amplitude);
        let g = u / (1.0 + (w * tau).powi(2));
        let decay = (-t / tau).exp();
        [
            g * ((w * t).sin() - w * tau * (w * t).cos() + w * tau * decay),
            g * (w * (w * t).cos() + w * w * tau * (w * t).sin() - w * decay),
        ]
    }
}

impl System for MasslessNode {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        let base = self.amplitude * (self.omega * t).sin();
        dy[0] = y[1];
        dy[1] = self.k * (base - y[0]) - self.c * y[1];
        Ok(())
    }

    fn mass(&self) -> Option<&Sparse> {
        Some(&self.mass)
    }

    fn label(&self, i: usize) -> String {
        ["z", "z'"][i].into()
    }
}

#[test]
fn rodas4_massless_node_matches_its_closed_form() {
    let mut sys = MasslessNode::new();
    let options = Options {
        t_end: 1.0,
        rtol: 1e-6,
        atol: 1e-9,
        output: Output::Every(0.005),
        ..Options::default()
    };
    let y0 = sys.exact(0.0);
    let sol = run(&mut sys, &y0, &options).unwrap();
    for (k, &t) in sol.t.iter().enumerate() {
        let exact = sys.exact(t);
        let y = sol.state(k);
        assert!(
            (y[0] - exact[0]).abs() < 1e-7,
            "z({t}) = {} vs {}",
            y[0],
            exact[0]
        );
        assert!(
            (y[1] - exact[1]).abs() < 1e-5,
            "z'({t}) = {} vs {}",
            y[1],
            exact[1]
        );
    }
    // Two columns of forward differences per Jacobian, one for ∂f/∂t, per step.
    assert_eq!(
        sol.stats.rhs_evaluations,
        expected_rhs(&sol.stats, true, false, 2)
    );
}

/// E = diag(1, 0) with an algebraic equation that involves no variable: E/(hγ) − J has a zero
/// row for every h.
struct NoAlgebraicVariable {
    mass: Sparse,
}

impl System for NoAlgebraicVariable {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        dy[0] = -y[0];
        dy[1] = 1.0;
        Ok(())
    }

    fn mass(&self) -> Option<&Sparse> {
        Some(&self.mass)
    }
}

#[test]
fn rodas4_reports_a_singular_iteration_matrix_with_the_variable() {
    let mut e = Dense::zeros(2);
    e[(0, 0)] = 1.0;
    let mut sys = NoAlgebraicVariable {
        mass: Sparse::from_dense(&e),
    };
    let err = run(&mut sys, &[1.0, 0.0], &Options::default()).unwrap_err();
    match err {
        SolveError::Singular { t, fix, .. } => {
            assert!(t.abs() < 1e-300, "t = {t}");
            assert!(fix.contains("y[1]"), "{fix}");
        }
        other => panic!("expected a singular iteration matrix, got {other}"),
    }
}

/// y' = y², y(0) = 1: the solution 1/(1 − t) blows up at t = 1.
struct BlowUp;

impl System for BlowUp {
    fn dim(&self) -> usize {
        1
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        dy[0] = y[0] * y[0];
        Ok(())
    }
}

#[test]
fn rodas4_stops_at_a_finite_time_blow_up() {
    let options = Options {
        t_end: 2.0,
        ..Options::default()
    };
    let mut rodas = Rodas4::new();
    let err = solve(&mut rodas, &mut BlowUp, &[1.0], &options, &mut |_| {}).unwrap_err();
    let t = match err {
        SolveError::StepSizeUnderflow { t, .. } | SolveError::NonFinite { t, .. } => t,
        other => panic!("expected underflow or a non-finite state, got {other}"),
    };
    assert!((t - 1.0).abs() < 1e-3, "stopped at t = {t}");
    assert!(rodas.stats().steps < 10_000, "{}", rodas.stats());
}

#[test]
fn dopri5_on_robertson_says_it_looks_stiff() {
    let options = Options {
        t_end: 1e11,
        rtol: 1e-6,
        atol: 1e-10,
        ..Options::default()
    };
    let err = solve(
        &mut Dopri5::new(),
        &mut Robertson::ode(),
        &[1.0, 0.0, 0.0],
        &options,
        &mut |_| {},
    )
    .unwrap_err();
    match err {
        SolveError::LooksStiff { steps, t, .. } => {
            assert!(steps <= 3000, "{steps} steps to t = {t} before saying so");
        }
        other => panic!("expected LooksStiff, got {other}"),
    }
}
