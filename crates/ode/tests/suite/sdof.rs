//! Every method against the closed-form response of the damped SDOF on a harmonically moving
//! base (models/examples/sdof.yaml): convergence to it, and the observed order of convergence
//! over a halving sequence of steps.

use crate::common;

use sulky_ode::{Options, Output, Stepper, solve};
use sulky_system::{Mechanical, System};

/// The closed-form solution of m x'' + c x' + k x = k X sin wt + c X w cos wt.
struct Closed {
    wn: f64,
    zeta: f64,
    wd: f64,
    w: f64,
    a: f64,
    b: f64,
    c1: f64,
    c2: f64,
}

impl Closed {
    fn new(eqs: &sulky_mech::Equations) -> Self {
        let p = |n: &str| eqs.parameter(n).unwrap();
        let (m, k, c, x_amp, w) = (p("m"), p("k"), p("c"), p("X"), p("w"));
        let (x0, v0) = eqs.initial[0];
        let (fs, fc) = (k * x_amp, c * x_amp * w);
        // (k − m w²) A − c w B = fs;  c w A + (k − m w²) B = fc.
        let (d, e) = (k - m * w * w, c * w);
        let det = d * d + e * e;
        let a = (d * fs + e * fc) / det;
        let b = (d * fc - e * fs) / det;
        let wn = (k / m).sqrt();
        let zeta = c / (2.0 * (k * m).sqrt());
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let c1 = x0 - b;
        let c2 = (v0 - a * w + zeta * wn * c1) / wd;
        Closed {
            wn,
            zeta,
            wd,
            w,
            a,
            b,
            c1,
            c2,
        }
    }

    fn x(&self, t: f64) -> (f64, f64) {
        let e = (-self.zeta * self.wn * t).exp();
        let (s, c) = (self.wd * t).sin_cos();
        let xh = e * (self.c1 * c + self.c2 * s);
        let vh = e
            * (-self.zeta * self.wn * (self.c1 * c + self.c2 * s)
                + self.wd * (-self.c1 * s + self.c2 * c));
        let (sw, cw) = (self.w * t).sin_cos();
        (
            xh + self.a * sw + self.b * cw,
            vh + self.w * (self.a * cw - self.b * sw),
        )
    }
}

fn run(method: &mut dyn Stepper, mech: &mut Mechanical, o: Options) -> sulky_ode::Solution {
    let y0 = mech.initial_state();
    solve(method, mech, &y0, &o, &mut |_| {}).unwrap()
}

/// Largest error against the closed form at the output points, relative to the amplitude.
fn error(sol: &sulky_ode::Solution, exact: &Closed) -> f64 {
    let scale = exact.a.hypot(exact.b);
    (0..sol.t.len())
        .map(|k| {
            let (x, _) = exact.x(sol.t[k]);
            (sol.state(k)[0] - x).abs() / scale
        })
        .fold(0.0, f64::max)
}

fn fixed(dt: f64) -> Options {
    Options {
        t_end: 0.5,
        dt: Some(dt),
        max_dt: Some(dt),
        // So loose that an adaptive method never rejects and always takes dt.
        rtol: 1.0,
        atol: 1e6,
        output: Output::Every(0.05),
        ..Options::default()
    }
}

fn observed_order(make: &dyn Fn() -> Box<dyn Stepper>, h0: f64, expected: f64) {
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    let errors: Vec<f64> = (0..4)
        .map(|k| {
            let sol = run(make().as_mut(), &mut mech, fixed(h0 / 2f64.powi(k)));
            error(&sol, &exact)
        })
        .collect();
    let name = make().name();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - expected).abs() <= 0.2,
            "{name}: observed order {order:.3}, expected {expected} (errors {errors:?})"
        );
    }
    assert!(errors[3] < 1e-4, "{name}: converges ({errors:?})");
}

#[test]
fn rk4_is_fourth_order() {
    observed_order(&|| Box::new(sulky_ode::rk4::Rk4::new()), 2e-3, 4.0);
}

#[test]
fn dopri5_is_fifth_order() {
    observed_order(&|| Box::new(sulky_ode::dopri5::Dopri5::new()), 8e-3, 5.0);
}

#[test]
fn newmark_family_is_second_order() {
    observed_order(
        &|| Box::new(sulky_ode::newmark::average_acceleration()),
        1e-3,
        2.0,
    );
    observed_order(
        &|| Box::new(sulky_ode::newmark::linear_acceleration()),
        1e-3,
        2.0,
    );
    observed_order(&|| Box::new(sulky_ode::hht::hht(-0.1).unwrap()), 1e-3, 2.0);
    observed_order(
        &|| Box::new(sulky_ode::generalized_alpha::generalized_alpha(0.8).unwrap()),
        1e-3,
        2.0,
    );
}

#[test]
fn exact_discretisation_matches_at_any_step() {
    // Both ways to the exact basis: the model's symbolic split of its forcing, and (through
    // `Fitted`, which hides the split) the least-squares fit with its checks.
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    for (dt, split) in [0.1, 0.0137, 1e-3]
        .into_iter()
        .flat_map(|dt| [(dt, true), (dt, false)])
    {
        let o = Options {
            t_end: 2.0,
            dt: Some(dt),
            output: Output::Steps,
            ..Options::default()
        };
        let mut m = sulky_ode::exact::Exact::new();
        let y0 = mech.initial_state();
        let sol = if split {
            solve(&mut m, &mut mech, &y0, &o, &mut |_| {}).unwrap()
        } else {
            solve(&mut m, &mut Fitted(&mut mech), &y0, &o, &mut |_| {}).unwrap()
        };
        assert!(
            matches!(m.hold(), Some(sulky_ode::exact::Hold::Exact(w)) if w.len() == 1),
            "{:?}",
            m.hold()
        );
        let err = error(&sol, &exact);
        assert!(err < 1e-12, "dt {dt}, split {split}: error {err:e}");
        assert_eq!(sol.t.last().unwrap().to_bits(), 2f64.to_bits());
        // From the split, a step reads nothing of the system, and the fixed-size step (x and
        // the two sinusoids) computes no derivative where no output falls inside a step: one
        // evaluation, at the start. The fit samples the forcing, and checks it at every grid
        // time (its coefficients of 1 and t are rounding, not zero, so it keeps them).
        let kept = if split { 4 } else { 6 };
        assert_eq!(m.fixed_size(), Some(kept), "dt {dt}, split {split}");
        let (steps, evaluations) = (sol.stats.steps, sol.stats.rhs_evaluations);
        if split {
            assert_eq!(evaluations, 1, "dt {dt}");
        } else {
            assert!(
                evaluations > steps,
                "dt {dt}: {evaluations} for {steps} steps"
            );
        }
    }
}

/// A linear model without its symbolic forcing split (`System::linear_rhs`), so that `exact`
/// fits its forcing instead.
struct Fitted<'a>(&'a mut Mechanical);

impl System for Fitted<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), sulky_system::EvalError> {
        self.0.rhs(t, y, dy)
    }

    fn lti(&mut self) -> Option<sulky_system::Lti> {
        self.0.lti()
    }

    fn lti_input(&mut self, t: f64, g: &mut [f64]) -> Result<(), sulky_system::EvalError> {
        self.0.lti_input(t, g)
    }
}

#[test]
fn exact_computes_its_exponential_once_on_a_long_grid() {
    // Far from t0 the difference of two grid times is h only to within rounding; the
    // exponential must not be recomputed for that (it was, once every few steps, past t ≈ 4 s
    // at h = 1e-3). A shorter last step needs one more.
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    for (t_end, steps, factorisations) in [(20.0, 20_000, 1), (20.0005, 20_001, 2)] {
        let o = Options {
            t_end,
            dt: Some(1e-3),
            output: Output::Steps,
            ..Options::default()
        };
        let sol = run(&mut sulky_ode::exact::Exact::new(), &mut mech, o);
        assert_eq!(sol.stats.factorisations, factorisations, "t_end {t_end}");
        assert_eq!(sol.stats.steps, steps);
        assert_eq!(sol.t.last().unwrap().to_bits(), t_end.to_bits());
        let err = error(&sol, &exact);
        assert!(err < 1e-11, "t_end {t_end}: error {err:e}");
    }
}

#[test]
fn dopri5_meets_its_tolerance_at_steps_and_in_dense_output() {
    // The global error normalised by atol + rtol·|y|. Local error control does not bound the
    // global error, which grows with the number of oscillations: over these 4 forced periods
    // (25 of the free vibration) it reaches 6–8 at every tolerance, as Hairer's DOPRI5 does.
    // scipy's own criterion (< 5) on scipy's own test problem is in `dopri5_rational`.
    // Both ways of evaluating the model: its fixed-size linear form (2 states) and, through
    // `General`, its right-hand side.
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    let mut work = Vec::new();
    let mut worsts = Vec::new();
    for (tol, fixed_form) in [1e-4, 1e-6, 1e-8, 1e-10]
        .into_iter()
        .flat_map(|tol| [(tol, true), (tol, false)])
    {
        for output in [Output::Steps, Output::Every(1e-3)] {
            let o = Options {
                t_end: 0.5,
                rtol: tol,
                atol: tol,
                output,
                ..Options::default()
            };
            let mut dopri5 = sulky_ode::dopri5::Dopri5::new();
            let sol = if fixed_form {
                run(&mut dopri5, &mut mech, o)
            } else {
                let y0 = mech.initial_state();
                let mut general = common::General(&mut mech);
                solve(&mut dopri5, &mut general, &y0, &o, &mut |_| {}).unwrap()
            };
            assert_eq!(dopri5.fixed_size(), fixed_form.then_some(2));
            let mut worst: f64 = 0.0;
            for k in 0..sol.t.len() {
                let (x, v) = exact.x(sol.t[k]);
                let y = sol.state(k);
                for (got, want) in [(y[0], x), (y[1], v)] {
                    let e = (got - want).abs() / (tol + tol * want.abs());
                    worst = worst.max(e);
                }
            }
            worsts.push(worst);
            if output == Output::Steps && fixed_form {
                work.push(sol.stats.rhs_evaluations);
            }
        }
    }
    assert!(
        worsts.iter().all(|&w| w < 10.0),
        "normalised errors {worsts:?}"
    );
    assert!(work.windows(2).all(|w| w[1] > w[0]), "work grows: {work:?}");
}

#[test]
fn dimension_and_labels_come_from_the_model() {
    let (mech, _) = common::mechanical("examples/sdof.yaml");
    assert_eq!(mech.dim(), 2);
    assert_eq!(mech.label(0), "x");
    assert_eq!(mech.label(1), "x'");
}

/// scipy's test problem for its RK45 (`fun_rational` in scipy/integrate/_ivp/tests): y0' = y1/t,
/// y1' = y1 (y0 + 2 y1 − 1) / (t (y0 − 1)), exact y = (t/(t + 10), 10 t/(t + 10)²) on [5, 9].
struct Rational;

impl System for Rational {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), sulky_system::EvalError> {
        dy[0] = y[1] / t;
        dy[1] = y[1] * (y[0] + 2.0 * y[1] - 1.0) / (t * (y[0] - 1.0));
        Ok(())
    }
}

#[test]
fn dopri5_rational() {
    let exact = |t: f64| [t / (t + 10.0), 10.0 * t / ((t + 10.0) * (t + 10.0))];
    for (rtol, atol) in [(1e-3, 1e-6), (1e-6, 1e-9), (1e-9, 1e-12)] {
        for output in [Output::Steps, Output::Every(0.01)] {
            let o = Options {
                t0: 5.0,
                t_end: 9.0,
                rtol,
                atol,
                output,
                ..Options::default()
            };
            let sol = solve(
                &mut sulky_ode::dopri5::Dopri5::new(),
                &mut Rational,
                &[1.0 / 3.0, 2.0 / 9.0],
                &o,
                &mut |_| {},
            )
            .unwrap();
            for k in 0..sol.t.len() {
                let want = exact(sol.t[k]);
                for (got, want) in sol.state(k).iter().zip(want) {
                    let e = (got - want).abs() / (atol + rtol * want.abs());
                    assert!(e < 5.0, "rtol {rtol}, t {}: normalised error {e}", sol.t[k]);
                }
            }
        }
    }
}

/// A short force pulse between the harmonic fit's sample times: the exact method must not
/// mistake the input for zero. It falls back to the first-order hold, which is exact for this
/// triangle (its corners lie on the grid), and agrees with fine-step RK4.
#[test]
fn exact_does_not_miss_a_short_pulse() {
    let yaml = r#"
sulky: 1
name: pulse
units: none
parameters:
  m: 2
  k: 800
  c: 4
coordinates:
  x: {}
inputs:
  F: 1000*max(0, 1 - abs(t - 0.5)/0.01)
components:
  - {type: mass, name: body, coordinate: x, value: m}
  - {type: spring, name: spring, between: [x, 0], stiffness: k}
  - {type: damper, name: damper, between: [x, 0], coefficient: c}
  - {type: force, name: pulse, at: x, value: F}
"#;
    use sulky_ode::{Method, Settings};
    let peak = |method: Method, dt: Option<f64>| {
        let mut eqs = common::equations_text(yaml);
        let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
        let s = Settings {
            method,
            t_end: 1.0,
            dt,
            output_step: Some(0.005),
            ..Settings::default()
        };
        let sim = sulky_ode::simulate(&mut mech, &s, &mut |_| {}).unwrap();
        sim.states
            .chunks(2)
            .map(|x| x[0].abs())
            .fold(0.0f64, f64::max)
    };
    let exact = peak(Method::Exact, None);
    let rk4 = peak(Method::Rk4, Some(1e-5));
    // The impulse is 10 N·s: roughly 10/(m ω) = 0.25 m of swing.
    assert!(exact > 0.1, "the pulse was missed: peak {exact}");
    assert!(
        ((exact - rk4) / rk4).abs() < 1e-6,
        "exact {exact} vs rk4 {rk4}"
    );
}

/// The exact method's fixed-size step carries φ by Φ and sets it afresh every 64 steps: over
/// 100,000 steps the state stays on the closed form to rounding.
#[test]
fn exact_fixed_step_keeps_to_the_closed_form_over_a_long_run() {
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    let o = Options {
        t_end: 100.0,
        dt: Some(1e-3),
        output: Output::Steps,
        ..Options::default()
    };
    let mut m = sulky_ode::exact::Exact::new();
    let sol = run(&mut m, &mut mech, o);
    assert_eq!((m.fixed_size(), sol.stats.steps), (Some(4), 100_000));
    let err = error(&sol, &exact);
    assert!(err < 1e-11, "error {err:e}");
}

/// Between steps the fixed-size step's output is the cubic Hermite interpolant: its error
/// against the closed form falls 16-fold per halving of the step.
#[test]
fn exact_fixed_step_output_between_steps_is_fourth_order() {
    let (mut mech, eqs) = common::mechanical("examples/sdof.yaml");
    let exact = Closed::new(&eqs);
    let errors: Vec<f64> = [0.005, 0.0025, 0.00125]
        .into_iter()
        .map(|dt| {
            let o = Options {
                t_end: 1.0,
                dt: Some(dt),
                output: Output::Every(0.0123),
                ..Options::default()
            };
            let mut m = sulky_ode::exact::Exact::new();
            let sol = run(&mut m, &mut mech, o);
            assert_eq!(m.fixed_size(), Some(4));
            error(&sol, &exact)
        })
        .collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 4.0).abs() < 0.3, "order {order}: {errors:?}");
    }
}

/// A constant and a ramp in the forcing are basis functions the fixed-size step keeps (1 and
/// t, t' = 1): x'' = −ωn²(x − v0 t) − g against x = v0 t − g/ωn² + A cos ωn t + B sin ωn t.
#[test]
fn exact_fixed_step_carries_a_constant_and_a_ramp() {
    let mut eqs = common::equations_text(
        "sulky: 1\nname: ramp\nunits: none\nparameters: {wn: 3, g: 9.81, v0: 0.2}\n\
         coordinates:\n  x: {initial: 0.05, rate: 0}\n\
         equations:\n  x: x'' = -wn^2*(x - v0*t) - g\n",
    );
    let mut mech = Mechanical::new(&mut eqs).unwrap();
    let (wn, g, v0, x0) = (3.0f64, 9.81, 0.2, 0.05);
    let closed = |t: f64| {
        v0 * t - g / (wn * wn) + (x0 + g / (wn * wn)) * (wn * t).cos() - v0 / wn * (wn * t).sin()
    };
    let o = Options {
        t_end: 50.0,
        dt: Some(0.01),
        output: Output::Steps,
        ..Options::default()
    };
    let mut m = sulky_ode::exact::Exact::new();
    let sol = run(&mut m, &mut mech, o);
    assert_eq!(m.fixed_size(), Some(4), "x, x', 1 and t");
    let worst = (0..sol.t.len())
        .map(|k| (sol.state(k)[0] - closed(sol.t[k])).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-11, "{worst:e}");
}

/// With output at every step, the exact method's fixed-size step takes its steps many at a
/// time (`Stepper::steps_into`, no return to the driver between them); with output on a grid
/// it takes them one by one. On the same grid both give the same rows to the bit, and stop the
/// same way: at the step budget, and at a state that overflows.
#[test]
fn exact_steps_taken_many_at_a_time_are_the_single_steps() {
    let rows = |sol: &sulky_ode::Solution| {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (bits(&sol.t), bits(&sol.y))
    };
    let outcome = |mech: &mut Mechanical, o: Options| {
        let mut m = sulky_ode::exact::Exact::new();
        let y0 = mech.initial_state();
        let (sol, failure) = sulky_ode::solve_partial(&mut m, mech, &y0, &o, &mut |_| {});
        assert!(m.fixed_size().is_some());
        (rows(&sol), sol.stats.steps, failure.map(|e| e.to_string()))
    };
    let both = |mech: &mut Mechanical, o: Options| {
        let dt = o.dt.unwrap();
        let at_once = outcome(mech, o);
        let single = outcome(
            mech,
            Options {
                output: Output::Every(dt),
                ..o
            },
        );
        assert_eq!(at_once, single);
        at_once
    };
    let (mut mech, _) = common::mechanical("examples/sdof.yaml");
    // 20,001 steps (more than one call's 4,096), the last one shorter.
    let o = Options {
        t_end: 20.0005,
        dt: Some(1e-3),
        output: Output::Steps,
        ..Options::default()
    };
    let ((t, _), steps, failure) = both(&mut mech, o);
    assert_eq!((t.len(), steps, failure), (20_002, 20_001, None));
    // The budget: the step past it is reported, its row not written.
    let ((t, _), steps, failure) = both(
        &mut mech,
        Options {
            max_steps: 5_000,
            ..o
        },
    );
    assert_eq!((t.len(), steps), (5_001, 5_001));
    assert!(failure.unwrap().contains("gave up after 5001 steps"));
    // A state that overflows (x'' = 10⁶ x grows by e^1000 in a second): the solve stops at
    // the first infinite value, its rows the finite ones before it.
    let mut eqs = common::equations_text(
        "sulky: 1\nname: runaway\nunits: none\nparameters: {a: 1e6}\n\
         coordinates:\n  x: {initial: 1, rate: 0}\n\
         equations:\n  x: x'' = a*x + 0.5*sin(3*t)\n",
    );
    let mut runaway = Mechanical::new(&mut eqs).unwrap();
    let ((t, y), steps, failure) = both(&mut runaway, Options { t_end: 1.0, ..o });
    let failure = failure.expect("it overflows");
    assert!(
        failure.contains("not finite") || failure.contains("inf"),
        "{failure}"
    );
    assert_eq!(
        t.len() as u64,
        steps,
        "the overflowing step's row is not written"
    );
    assert!(y.iter().all(|&b| f64::from_bits(b).is_finite()));
}
