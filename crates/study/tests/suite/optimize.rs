//! Optimisation against independent references: a brute-force sweep of the thesis disk model,
//! the analytic optimum of a tuned-mass damper (Den Hartog; Nishihara and Asami's exact H∞
//! solution) and of the undamped absorber, the closed-form harmonic actuator, and simulations
//! of the model with the optimal force written into it.

use sulky_expr::NoUnits;
use sulky_model::Model;
use sulky_ode::{Method, Settings, simulate};
use sulky_study::active::{self, Force, Limit, Parametrisation, Problem};
use sulky_study::optimize::{self, Bound, Side, Space};
use sulky_study::{Evaluator, Grid, Metric, Range, Shard};
use sulky_system::Mechanical;

fn model(path: &str, set: &[(&str, &str)]) -> Model {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    sulky_model::load_file(std::path::Path::new(&file), &set).unwrap()
}

fn evaluator(model: &Model, names: &[&str], metric: &str, settings: Settings) -> Evaluator {
    let mut eqs = sulky_mech::derive(model).unwrap();
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    let metrics = [Metric::parse(metric).unwrap()];
    Evaluator::new(model, &mut eqs, &names, &metrics, settings, 0.0).unwrap()
}

/// The optimum of `metric` over `bounds` (passive search with the given grid).
fn passive(
    model: &Model,
    bounds: &[&str],
    metric: &str,
    grid: usize,
) -> (optimize::Optimum, Evaluator) {
    passive_with(model, bounds, metric, grid, Settings::default())
}

fn passive_with(
    model: &Model,
    bounds: &[&str],
    metric: &str,
    grid: usize,
    simulation: Settings,
) -> (optimize::Optimum, Evaluator) {
    let bounds: Vec<Bound> = bounds.iter().map(|b| Bound::parse(b).unwrap()).collect();
    let names: Vec<&str> = bounds.iter().map(|b| b.name.as_str()).collect();
    let ev = evaluator(model, &names, metric, simulation);
    let params = |n: &str| model.parameter(n).map(|p| p.value);
    let space = Space {
        bounds: &bounds,
        parameters: &params,
        units: &NoUnits,
    };
    let settings = optimize::Settings {
        grid,
        ..optimize::Settings::default()
    };
    let make = || {
        let mut e = ev.clone();
        move |v: &[f64]| e.evaluate(v).map(|m| m[0]).map_err(|e| e.to_string())
    };
    (optimize::minimize(&space, &settings, &make).unwrap(), ev)
}

/// The best case of a brute-force sweep over `ranges` (the sweep machinery, its own grid).
fn brute_force(model: &Model, ranges: &[&str], ev: &Evaluator) -> (Vec<f64>, f64, usize) {
    let ranges: Vec<Range> = ranges.iter().map(|r| Range::parse(r).unwrap()).collect();
    let params = |n: &str| model.parameter(n).map(|p| p.value);
    let grid = Grid::expand(&ranges, &params, &NoUnits).unwrap();
    let results = sulky_study::run(&grid, Shard::ALL, ev, 0, &|_| {}).unwrap();
    let e = sulky_study::extremes(&["m".to_string()], &results);
    let (v, k) = e[0].min.unwrap();
    (grid.case(k).to_vec(), v, k)
}

#[test]
fn thesis_disk_optimum_is_within_one_step_of_the_brute_force_sweep() {
    // The thesis's box (k from 10 to 2000 lb/ft, c from 0 to 2√(k m)) and a box above the
    // resonance at k = 1226, where the best damping is the dependent upper bound. The search's
    // grid (9 × 9) is unrelated to the sweep's (100 × 100).
    let disk = model("thesis/disk-newton.yaml", &[]);
    for (lo, hi) in [(10.0, 2000.0), (1300.0, 2000.0)] {
        let (opt, ev) = passive(
            &disk,
            &[&format!("k={lo}..{hi}"), "c=0..2*sqrt(k*m)"],
            "amplitude(theta)",
            9,
        );
        let (best, value, _) = brute_force(
            &disk,
            &[
                &format!("k=linspace({lo}, {hi}, 100)"),
                "c=linspace(0, 2*sqrt(k*m), 100)",
            ],
            &ev,
        );
        let step_k = (hi - lo) / 99.0;
        let c_range = |k: f64| 2.0 * (k * 52.5f64).sqrt();
        let (k, c) = (opt.best.values[0], opt.best.values[1]);
        assert!(
            (k - best[0]).abs() <= step_k * (1.0 + 1e-9),
            "k {k} vs sweep {}",
            best[0]
        );
        let (fc, fb) = (c / c_range(k), best[1] / c_range(best[0]));
        assert!(
            (fc - fb).abs() <= 1.0 / 99.0 + 1e-9,
            "c {c} vs sweep {}",
            best[1]
        );
        assert!(
            opt.best.value <= value * (1.0 + 1e-9),
            "{} vs sweep {value}",
            opt.best.value
        );
        assert!(opt.converged, "{opt:?}");
        if lo < 100.0 {
            // Below resonance: the softest spring, no damping (thesis.md: 0.00288 rad).
            assert_eq!(opt.sides, vec![Side::Lower, Side::Lower]);
            assert!(
                (opt.best.value - 0.002_88).abs() < 5e-6,
                "{}",
                opt.best.value
            );
        } else {
            // Above resonance: as much damping as the box allows (the dependent bound
            // 2√(k m)), and the softest spring there.
            assert_eq!(opt.sides, vec![Side::Lower, Side::Upper]);
            let upper = c_range(k);
            assert!((c - upper).abs() < 1e-9 * upper, "c {c} vs {upper}");
        }
    }
}

#[test]
fn transient_peak_has_an_interior_damping_optimum_that_a_fine_sweep_confirms() {
    // The 10 s transient from rest (thesis.md's time-domain column) at the softest spring:
    // damping kills the free vibration but raises the transmissibility, so the best c is
    // inside the range, where a 20-value damping grid cannot see it.
    let disk = model("thesis/disk-newton.yaml", &[("k", "10")]);
    let s = Settings {
        t_end: 10.0,
        output_step: Some(1e-3),
        ..Settings::default()
    };
    let (opt, ev) = passive_with(&disk, &["c=0..2*sqrt(k*m)"], "peak(abs(theta))", 11, s);
    let (best, value, _) = brute_force(&disk, &["c=linspace(0, 2*sqrt(k*m), 200)"], &ev);
    let step = 2.0 * (10.0f64 * 52.5).sqrt() / 199.0;
    let c = opt.best.values[0];
    assert!((c - best[0]).abs() <= step, "c {c} vs sweep {}", best[0]);
    assert!(
        opt.best.value <= value * (1.0 + 1e-9),
        "{} vs {value}",
        opt.best.value
    );
    assert_eq!(opt.sides, vec![Side::Interior]);
    // Inside the first step of the 20-value grid, whose best point is c = 0.
    assert!(c > 0.1 && c < 2.0 * (10.0f64 * 52.5).sqrt() / 19.0, "{c}");
}

/// The largest primary amplitude over forcing frequency, in units of the static deflection,
/// of an undamped primary with an absorber of mass ratio μ, tuning f = ω_a/ω_p and damping
/// ratio ζ (of the absorber, at its own frequency); g = ω/ω_p.
fn h_infinity(mu: f64, f: f64, zeta: f64) -> f64 {
    let x = |g: f64| {
        let (re_n, im_n) = (f * f - g * g, 2.0 * zeta * f * g);
        let re_d = (1.0 - g * g) * (f * f - g * g) - mu * f * f * g * g;
        let im_d = 2.0 * zeta * f * g * (1.0 - g * g - mu * g * g);
        (re_n.hypot(im_n)) / re_d.hypot(im_d)
    };
    let grid: Vec<f64> = (0..=1200).map(|i| 0.6 + 0.8 * i as f64 / 1200.0).collect();
    let values: Vec<f64> = grid.iter().map(|&g| x(g)).collect();
    let mut best = 0.0f64;
    for i in 1..grid.len() - 1 {
        if values[i] >= values[i - 1] && values[i] >= values[i + 1] {
            // Golden-section refinement of this peak.
            let (mut a, mut b) = (grid[i - 1], grid[i + 1]);
            let r = 0.618_033_988_749_894_9;
            for _ in 0..80 {
                let (c, d) = (b - r * (b - a), a + r * (b - a));
                if x(c) >= x(d) {
                    b = d;
                } else {
                    a = c;
                }
            }
            best = best.max(x(0.5 * (a + b)));
        }
    }
    best
}

#[test]
fn tuned_mass_damper_h_infinity_optimum_is_the_analytic_one() {
    let mu = 0.05f64;
    let bounds = [
        Bound::parse("f=0.8..1.1").unwrap(),
        Bound::parse("zeta=0..0.3").unwrap(),
    ];
    let params = |n: &str| matches!(n, "f" | "zeta").then_some(0.0);
    let space = Space {
        bounds: &bounds,
        parameters: &params,
        units: &NoUnits,
    };
    let make = || move |v: &[f64]| Ok(h_infinity(mu, v[0], v[1]));
    let o = optimize::minimize(&space, &optimize::Settings::default(), &make).unwrap();
    let (f, zeta, h) = (o.best.values[0], o.best.values[1], o.best.value);
    // Den Hartog's fixed points: every damping passes through them, so no tuning beats their
    // common height √(1 + 2/μ), reached at f = 1/(1 + μ); his damping is the average of the
    // two that put a peak on each fixed point.
    let floor = (1.0 + 2.0 / mu).sqrt();
    assert!(
        h >= floor * (1.0 - 1e-9) && h < floor * 1.001,
        "H∞ {h} vs {floor}"
    );
    assert!((f * (1.0 + mu) - 1.0).abs() < 1e-4, "f {f}");
    let den_hartog = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    assert!(
        (zeta / den_hartog - 1.0).abs() < 0.06,
        "zeta {zeta} vs {den_hartog}"
    );
    // Nishihara and Asami (2002): the exact minimum of the H∞ norm.
    let f_exact = 2.0 / (1.0 + mu)
        * (2.0 * (16.0 + 23.0 * mu + 9.0 * mu * mu + 2.0 * (2.0 + mu) * (4.0 + 3.0 * mu).sqrt())
            / (3.0 * (64.0 + 80.0 * mu + 27.0 * mu * mu)))
            .sqrt();
    let zeta_exact = 0.25 * ((8.0 + 9.0 * mu - 4.0 * (4.0 + 3.0 * mu).sqrt()) / (1.0 + mu)).sqrt();
    assert!((f / f_exact - 1.0).abs() < 1e-6, "f {f} vs {f_exact}");
    assert!(
        (zeta / zeta_exact - 1.0).abs() < 1e-5,
        "zeta {zeta} vs {zeta_exact}"
    );
    assert!(h <= h_infinity(mu, f_exact, zeta_exact) * (1.0 + 1e-7));
    assert_eq!(o.sides, vec![Side::Interior, Side::Interior]);
}

#[test]
fn an_absorber_tuned_to_the_forcing_stills_the_primary_mass() {
    // Forced at ω = √(K/M), the primary stands still when k_a = m_a ω² and c_a = 0 (the
    // undamped absorber): the metric's minimum is 0 there, through the model and the
    // frequency-response metric.
    let tmd = model("examples/tuned-mass-damper.yaml", &[]);
    let p = |n: &str| tmd.parameter(n).unwrap().value;
    let (ma, w) = (p("ma"), p("w"));
    let (o, _) = passive(
        &tmd,
        &["ka=0.5*ma*K/M..2*ma*K/M", "ca=0..0.5*ma*w"],
        "amplitude(x)",
        0,
    );
    let want = ma * w * w;
    assert!((o.best.values[0] / want - 1.0).abs() < 1e-6, "{:?}", o.best);
    assert_eq!(o.sides[1], Side::Lower);
    let static_deflection = p("F0") / p("K");
    assert!(o.best.value < 1e-6 * static_deflection, "{}", o.best.value);
}

fn problem(actuator: &str, limit: &str, minimize: &str, p: Parametrisation) -> Problem {
    Problem {
        actuator: actuator.into(),
        limit: Limit::parse(limit).unwrap(),
        minimize: minimize.into(),
        parametrisation: p,
        pieces: 20,
        settings: Settings {
            t_end: 2.0,
            ..Settings::default()
        },
        settle: 0.0,
        excitation: None,
        frequency: None,
        check: false,
    }
}

fn solve(m: &Model, p: &Problem) -> Result<active::Active, active::ActiveError> {
    let eqs = sulky_mech::derive(m).unwrap();
    active::optimise(m, &eqs, p)
}

fn assert_kkt(a: &active::Active) {
    let r = &a.solver;
    assert_eq!(r.status, "Solved", "{r:?}");
    for v in [
        r.primal_residual,
        r.dual_residual,
        r.kkt_primal,
        r.kkt_dual,
        r.kkt_complementarity,
        r.cone_violation,
    ] {
        assert!(v < 1e-8, "{r:?}");
    }
}

/// The disk's θ equation (Eq. 13): I θ'' + c R² θ' + k R² θ = R (k x1 + c x1') + R F, with
/// x1 = −X sin ωt. Steady state by hand: X_p and h per unit force (phasors b − i a).
fn disk_closed_form(m: &Model) -> ((f64, f64), (f64, f64)) {
    let p = |n: &str| m.parameter(n).unwrap().value;
    let (i, r, k, c, x, w) = (p("I"), p("R"), p("k"), p("c"), p("X"), p("w"));
    let d = (k * r * r - i * w * w, w * c * r * r);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let n = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / n, (a.1 * b.0 - a.0 * b.1) / n)
    };
    // x̂1 = i X; R (k + iωc) x̂1 = R (−ωc X + i k X).
    let xp = div((-r * w * c * x, r * k * x), d);
    let h = div((r, 0.0), d);
    (xp, h)
}

#[test]
fn harmonic_actuator_matches_the_clipped_closed_form() {
    for (c, fmax) in [("5", 10.0), ("5", 100.0), ("0", 10.0)] {
        let m = model("thesis/disk-newton.yaml", &[("c", c)]);
        let a = solve(
            &m,
            &problem(
                "F",
                &format!("abs(F) <= {fmax}"),
                "peak(abs(theta))",
                Parametrisation::Harmonic,
            ),
        )
        .unwrap();
        assert_kkt(&a);
        let ((xr, xi), (hr, hi)) = disk_closed_form(&m);
        let abs = |z: (f64, f64)| z.0.hypot(z.1);
        // z = −X_p/h, clipped to |z| ≤ F_max.
        let hh = hr * hr + hi * hi;
        let mut z = (-(xr * hr + xi * hi) / hh, -(xi * hr - xr * hi) / hh);
        let needed = abs(z);
        if needed > fmax {
            z = (z.0 * fmax / needed, z.1 * fmax / needed);
        }
        let x = (xr + hr * z.0 - hi * z.1, xi + hr * z.1 + hi * z.0);
        assert!(
            (a.passive - abs((xr, xi))).abs() < 1e-12 * a.passive,
            "{a:?}"
        );
        assert!(
            (a.optimal - abs(x)).abs() < 1e-7 * a.passive,
            "c {c}, F {fmax}: {} vs {}",
            a.optimal,
            abs(x)
        );
        let Force::Harmonic { sin, cos, .. } = a.force else {
            panic!("harmonic")
        };
        // The phasor z = b − i a.
        assert!(
            (cos - z.0).abs() < 1e-6 * fmax && (sin + z.1).abs() < 1e-6 * fmax,
            "{a:?}"
        );
        assert_eq!(a.bound_active, needed > fmax);
        let oop = a.out_of_phase.unwrap();
        if c == "0" {
            // Undamped: the best force is exactly out of phase with the horse.
            let phase = a.fundamental.unwrap().phase_deg;
            assert!((phase.abs() - 180.0).abs() < 1e-5, "{phase}");
            assert!((oop.value - a.optimal).abs() < 1e-7 * a.passive);
        } else {
            // Damped: out of phase with x1 is not out of phase with the spring-damper force.
            assert!(oop.value > a.optimal * 1.01, "{oop:?} vs {}", a.optimal);
            assert!(oop.best_value >= a.optimal * (1.0 - 1e-9));
        }
    }
}

#[test]
fn harmonic_optimum_is_what_a_simulation_with_that_force_settles_to() {
    // Damped (c = 5), so the free vibration from rest has died out by t = 30 s
    // (e^(−c R² t/(2 I)) ≈ 1e-15).
    let m = model("thesis/disk-newton.yaml", &[("c", "5")]);
    let a = solve(
        &m,
        &problem(
            "F",
            "abs(F) <= 10",
            "peak(abs(theta))",
            Parametrisation::Harmonic,
        ),
    )
    .unwrap();
    let eqs = sulky_mech::derive(&m).unwrap();
    let mut with = active::with_force(&eqs, "F", &a.force).unwrap();
    let mut mech = Mechanical::new(&mut with).unwrap();
    let s = Settings {
        method: Method::Exact,
        t_end: 34.0,
        output_step: Some(1e-4),
        ..Settings::default()
    };
    let sim = simulate(&mut mech, &s, &mut |_| {}).unwrap();
    let theta = sim.series(0);
    let peak = sim
        .t
        .iter()
        .zip(&theta)
        .filter(|(t, _)| **t >= 30.0)
        .fold(0.0f64, |p, (_, v)| p.max(v.abs()));
    assert!(
        (peak / a.optimal - 1.0).abs() < 1e-5,
        "{peak} vs {}",
        a.optimal
    );
}

#[test]
fn piecewise_linear_optimum_is_reproduced_by_an_independent_simulation() {
    let m = model("thesis/disk-newton.yaml", &[("c", "5")]);
    for objective in ["peak(abs(theta))", "rms(theta)"] {
        let mut p = problem(
            "F",
            "abs(F) <= 10",
            objective,
            Parametrisation::PiecewiseLinear,
        );
        p.check = true;
        let a = solve(&m, &p).unwrap();
        assert_kkt(&a);
        let check = a.check.as_ref().unwrap();
        assert!(
            check.relative_difference < 1e-6,
            "{objective}: {check:?} vs {}",
            a.optimal
        );
        assert!(a.optimal < a.passive, "{a:?}");
        // Feasible alternatives are no better: no force, and the out-of-phase sinusoid.
        let oop = a.out_of_phase.unwrap();
        assert!(a.optimal <= oop.value && a.optimal <= oop.best_value * (1.0 + 1e-6));
        let Force::PiecewiseLinear { values, .. } = &a.force else {
            panic!("piecewise")
        };
        assert!(values.iter().all(|v| v.abs() <= 10.0));
        assert_eq!(values.len(), 21);
    }
}

#[test]
fn the_actuator_errors_name_the_part_at_fault_and_the_fix() {
    let disk = model("thesis/disk-newton.yaml", &[]);
    let h = Parametrisation::Harmonic;
    let cases: Vec<(Model, Problem, &str)> = vec![
        (
            disk.clone(),
            problem("Fx", "abs(Fx) <= 1", "peak(abs(theta))", h),
            "did you mean `F`",
        ),
        (
            disk.clone(),
            problem("F", "abs(x1) <= 1", "peak(abs(theta))", h),
            "write abs(F) <= FMAX",
        ),
        (
            disk.clone(),
            problem("F", "abs(F) <= -3", "peak(abs(theta))", h),
            "infeasible",
        ),
        (
            disk.clone(),
            problem("F", "abs(F) <= Fmax", "peak(abs(theta))", h),
            "cannot be evaluated",
        ),
        (
            disk.clone(),
            problem("F", "abs(F) <= 1", "peak(abs(thta))", h),
            "did you mean `theta`",
        ),
        (
            disk.clone(),
            problem(
                "x1",
                "abs(x1) <= 1",
                "peak(abs(theta))",
                Parametrisation::PiecewiseLinear,
            ),
            "through its rates",
        ),
        (
            model("examples/cart-pendulum.yaml", &[]),
            problem("F", "abs(F) <= 1", "peak(abs(x))", h),
            "needs a linear model",
        ),
        (
            model("thesis/disk-lagrange.yaml", &[]),
            problem("F", "abs(F) <= 1", "peak(abs(x2))", h),
            "does not move `x2`",
        ),
    ];
    // disk-newton with c = 0 has x1' in its equations only through c: x1 as an actuator
    // enters through its rate once damped.
    let mut cases = cases;
    cases[5].0 = model("thesis/disk-newton.yaml", &[("c", "5")]);
    for (m, p, needle) in cases {
        let e = solve(&m, &p).unwrap_err().to_string();
        assert!(e.contains(needle), "{needle}: {e}");
        // The library names the part of the problem at fault (the command line turns it into
        // the flag that gave it).
        assert!(!e.starts_with("--"), "{e}");
    }
}
