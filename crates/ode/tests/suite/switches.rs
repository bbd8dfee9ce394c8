//! Event location: a mass bouncing on a one-sided spring (`models/examples/bouncing-mass.yaml`)
//! against its closed form, with the steps ended on the switches and stepping across them.
//!
//! Dropped from h at rest, the mass falls for t₁ = √(2h/g) and lands at v₁ = √(2gh); in
//! contact it moves as x = −δ + δ·cos ωu − (v₁/ω)·sin ωu (δ = mg/k, ω = √(k/m)) until x
//! returns to 0 after τ = (2π − 2ψ)/ω, ψ = atan2(v₁/ω, δ), leaving at +v₁; it climbs back to
//! h. The motion repeats with period T = 2t₁ + τ; every flight peaks at h exactly, which a
//! row in flight gives as x + x'²/(2g).

use crate::common;

use sulky_ode::{Method, Settings, Simulation, simulate};

struct Bounce {
    h: f64,
    g: f64,
    t1: f64,
    tau: f64,
    period: f64,
    delta: f64,
    omega: f64,
    v1: f64,
}

impl Bounce {
    fn new(m: f64, k: f64, g: f64, h: f64) -> Bounce {
        let (omega, delta) = ((k / m).sqrt(), m * g / k);
        let (t1, v1) = ((2.0 * h / g).sqrt(), (2.0 * g * h).sqrt());
        let psi = (v1 / omega).atan2(delta);
        let tau = (2.0 * std::f64::consts::PI - 2.0 * psi) / omega;
        Bounce {
            h,
            g,
            t1,
            tau,
            period: 2.0 * t1 + tau,
            delta,
            omega,
            v1,
        }
    }

    fn x(&self, t: f64) -> f64 {
        let s = t % self.period;
        if s <= self.t1 {
            self.h - 0.5 * self.g * s * s
        } else if s <= self.t1 + self.tau {
            let u = s - self.t1;
            -self.delta + self.delta * (self.omega * u).cos()
                - self.v1 / self.omega * (self.omega * u).sin()
        } else {
            let u = s - self.t1 - self.tau;
            self.v1 * u - 0.5 * self.g * u * u
        }
    }

    /// Touch-down and lift-off times before `t_end`, in order.
    fn contacts(&self, t_end: f64) -> Vec<f64> {
        (0..)
            .map(|j| j as f64 * self.period + self.t1)
            .take_while(|&t| t < t_end)
            .flat_map(|t| [t, t + self.tau])
            .filter(|&t| t < t_end)
            .collect()
    }
}

fn bounce() -> (sulky_system::Mechanical, Bounce) {
    let (mech, eqs) = common::mechanical("examples/bouncing-mass.yaml");
    let p = |n: &str| eqs.parameter(n).unwrap();
    let b = Bounce::new(p("m"), p("k"), p("g"), p("h"));
    (mech, b)
}

fn run(method: Method, dt: Option<f64>, rtol: f64, locate: bool) -> (Simulation, Bounce) {
    let (mut mech, b) = bounce();
    let settings = Settings {
        method,
        t_end: 5.0,
        dt,
        rtol: Some(rtol),
        atol: Some(rtol * 1e-2),
        locate_switches: locate,
        ..Settings::default()
    };
    (simulate(&mut mech, &settings, &mut |_| {}).unwrap(), b)
}

/// The largest error of x over the output rows.
fn x_error(sim: &Simulation, b: &Bounce) -> f64 {
    let x = sim.series(0);
    sim.t
        .iter()
        .zip(&x)
        .map(|(&t, &x)| (x - b.x(t)).abs())
        .fold(0.0, f64::max)
}

/// The peak height of each flight (x + x'²/(2g), constant in free fall) at the first row of
/// it well clear of the floor, and its largest error against h.
fn peak_error(sim: &Simulation, b: &Bounce) -> (usize, f64) {
    let (x, v) = (sim.series(0), sim.series(1));
    let mut peaks = Vec::new();
    let mut in_flight = false;
    for k in 0..x.len() {
        if x[k] > 0.1 && !in_flight {
            peaks.push(x[k] + v[k] * v[k] / (2.0 * b.g));
        }
        in_flight = x[k] > 0.1;
    }
    let worst = peaks.iter().map(|p| (p - b.h).abs()).fold(0.0, f64::max);
    (peaks.len(), worst)
}

#[test]
fn located_switches_give_the_closed_form_contact_times_and_peaks() {
    let (sim, b) = run(Method::Dopri5, None, 1e-10, true);
    let expected = b.contacts(5.0);
    assert_eq!(expected.len(), 10, "{expected:?}");
    // Every touch-down and lift-off is the end of a step: a row with x = 0 at that time.
    let x = sim.series(0);
    let on_floor: Vec<f64> = (0..sim.t.len())
        .filter(|&k| x[k].abs() < 1e-9)
        .map(|k| sim.t[k])
        .collect();
    assert_eq!(on_floor.len(), expected.len(), "{on_floor:?}");
    for (t, e) in on_floor.iter().zip(&expected) {
        assert!((t - e).abs() < 1e-8, "contact at {t}, closed form {e}");
    }
    let (flights, peak) = peak_error(&sim, &b);
    assert_eq!(flights, 6);
    assert!(peak < 1e-8, "peak height off by {peak}");
    assert!(x_error(&sim, &b) < 1e-8, "{}", x_error(&sim, &b));
    let note = sim.notes.iter().find(|n| n.contains("on a switch"));
    assert_eq!(
        note.map(String::as_str),
        Some("dopri5 ended 10 steps on a switch of the equations (10 at x = 0)")
    );
}

#[test]
fn stepping_across_the_switches_costs_accuracy_at_every_tolerance() {
    for rtol in [1e-6, 1e-8, 1e-10] {
        let (located, b) = run(Method::Dopri5, None, rtol, true);
        let (across, _) = run(Method::Dopri5, None, rtol, false);
        let (e_located, e_across) = (x_error(&located, &b), x_error(&across, &b));
        // Located, the error follows the tolerance; across the kinks it is 10–70 times more.
        assert!(e_located < 20.0 * rtol, "rtol {rtol}: {e_located}");
        assert!(
            e_across > 10.0 * e_located,
            "rtol {rtol}: {e_across} vs {e_located}"
        );
        assert!(!across.notes.iter().any(|n| n.contains("switch")));
    }
}

#[test]
fn a_fixed_step_method_keeps_its_order_only_with_the_switches_located() {
    // RK4 at dt and dt/2: located, the error falls by at least 2⁴ (order 4 and better while
    // ω·dt is not small); stepping across, the kink leaves an error hundreds of times larger.
    let error = |dt: f64, locate: bool| {
        let (sim, b) = run(Method::Rk4, Some(dt), 1e-6, locate);
        x_error(&sim, &b)
    };
    let (coarse, fine) = (error(1e-3, true), error(5e-4, true));
    assert!(coarse / fine > 16.0, "{coarse} / {fine}");
    let across = error(5e-4, false);
    assert!(across > 100.0 * fine, "{across} vs {fine}");
}

#[test]
fn rodas4_ends_its_steps_on_the_switches_and_newmark_says_it_cannot() {
    let (sim, b) = run(Method::Rodas4, None, 1e-8, true);
    assert!(x_error(&sim, &b) < 1e-6, "{}", x_error(&sim, &b));
    assert!(
        sim.notes
            .iter()
            .any(|n| n.starts_with("rodas4 ended 10 steps")),
        "{:?}",
        sim.notes
    );
    let (sim, _) = run(Method::Newmark, Some(1e-4), 1e-6, true);
    assert!(
        sim.notes
            .iter()
            .any(|n| n
                .starts_with("newmark cannot take a step back, so it stepped across 10 switches")),
        "{:?}",
        sim.notes
    );
}

/// A block on a spring with Coulomb friction F·sign(x'), released from x₀ = 0.2 at rest
/// (k = 100, F = 5, m = 1): each half-cycle is a cosine about ±F/k, so it turns at −0.1
/// (t = π/10) and comes to rest at 0 (t = π/5), where the spring force is below F and it
/// sticks.
const FRICTION: &str = "
sulky: 1
name: friction
units: none
parameters:
  m: 1
  k: 100
  F: 5
coordinates:
  x: {initial: 0.2}
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, between: [x, 0], stiffness: k}
  - {type: force, at: x, value: \"-F*sign(x')\"}
";

#[test]
fn coulomb_friction_slides_as_its_closed_form_and_sticking_is_explained() {
    let mut eqs = common::equations_text(FRICTION);
    let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
    // sign(x') differentiates to zero; the model is nonlinear all the same.
    assert!(!mech.is_linear());
    let x = |t: f64| {
        use std::f64::consts::PI;
        if t <= PI / 10.0 {
            0.05 + 0.15 * (10.0 * t).cos()
        } else {
            -0.05 - 0.05 * (10.0 * (t - PI / 10.0)).cos()
        }
    };
    let settings = Settings {
        method: Method::Dopri5,
        t_end: 0.6,
        rtol: Some(1e-10),
        atol: Some(1e-12),
        ..Settings::default()
    };
    let sim = simulate(&mut mech, &settings, &mut |_| {}).unwrap();
    let worst = sim
        .t
        .iter()
        .zip(sim.series(0))
        .map(|(&t, v)| (v - x(t)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
    assert!(
        sim.notes
            .iter()
            .any(|n| n.contains("1 step on a switch") && n.contains("x' = 0"))
    );
    // Past π/5 the block sticks, which sign(x') cannot express: stopped, with why.
    let settings = Settings {
        t_end: 1.0,
        ..settings
    };
    let stopped = sulky_ode::simulate_partial(&mut mech, &settings, &mut |_| {}).unwrap_err();
    let sulky_ode::SolveError::Chattering { t, switch, .. } = stopped.error.clone() else {
        panic!("{:?}", stopped.error);
    };
    assert!((t - std::f64::consts::PI / 5.0).abs() < 1e-8, "{t}");
    assert_eq!(switch, "x'");
    let partial = stopped.partial.expect("the rows before it");
    assert!((partial.t.last().unwrap() - std::f64::consts::PI / 5.0).abs() < 1e-8);
    let text = sulky_ode::SolveError::Chattering {
        t,
        switch,
        steps: 100,
        span: 1e-11,
    }
    .to_string();
    assert!(text.contains("tanh(v/v0)"), "{text}");
}

#[test]
fn a_linear_model_forced_by_a_square_wave_is_not_given_to_the_matrix_exponential() {
    // x'' + 4x = sign(sin 3t) from rest: a cosine about ±1/4 between the switches kπ/3.
    let mut eqs = common::equations_text(
        "sulky: 1\nname: square\nunits: none\nparameters: {k: 4, w: 3}\ncoordinates:\n  x: {initial: 0}\ncomponents:\n  - {type: mass, coordinate: x, value: 1}\n  - {type: spring, between: [x, 0], stiffness: k}\n  - {type: force, at: x, value: \"sign(sin(w*t))\"}\n",
    );
    let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
    assert!(mech.is_linear());
    let (mut x, mut v, mut t, mut force) = (0.0f64, 0.0f64, 0.0, 1.0);
    let end = 10.0;
    for k in 1.. {
        let next = (k as f64 * std::f64::consts::PI / 3.0).min(end);
        let (a, b, h) = (x - force / 4.0, v / 2.0, next - t);
        x = force / 4.0 + a * (2.0 * h).cos() + b * (2.0 * h).sin();
        v = -2.0 * a * (2.0 * h).sin() + 2.0 * b * (2.0 * h).cos();
        (t, force) = (next, -force);
        if next >= end {
            break;
        }
    }
    let settings = Settings {
        t_end: end,
        rtol: Some(1e-10),
        atol: Some(1e-12),
        ..Settings::default()
    };
    let sim = simulate(&mut mech, &settings, &mut |_| {}).unwrap();
    assert_eq!(sim.method, "dopri5");
    assert!(
        sim.notes
            .iter()
            .any(|n| n.contains("its forcing switches formula")),
        "{:?}",
        sim.notes
    );
    let last = &sim.states[sim.states.len() - 2..];
    assert!(
        (last[0] - x).abs() < 1e-8 && (last[1] - v).abs() < 1e-8,
        "{last:?} vs {x}, {v}"
    );
    // `exact`, asked for by name, steps across them and says so.
    let exact = Settings {
        method: Method::Exact,
        ..settings
    };
    let sim = simulate(&mut mech, &exact, &mut |_| {}).unwrap();
    assert!(
        sim.notes
            .iter()
            .any(|n| n.starts_with("exact cannot take a step back")),
        "{:?}",
        sim.notes
    );
}
