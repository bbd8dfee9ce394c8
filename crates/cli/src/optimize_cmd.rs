//! `sulky optimize`: the best passive parameters (`--vary`) or the optimal force of an actuator
//! (`--actuator`), as text or JSON on stdout or `-o FILE`.

use std::time::Instant;

use serde_json::{Value, json};
use sulky_mech::derive;
use sulky_study::active::{self, Active, Force, Limit, Parametrisation, Problem, Sinusoid};
use sulky_study::optimize::{self, Bound, Optimum, Space};
use sulky_study::{Evaluator, Metric};

use crate::Failure;
use crate::args::{Format, OptimizeArgs, Parametrise};

fn fail(message: impl std::fmt::Display) -> Failure {
    Failure::error(format!("error: {message}"))
}

pub(crate) fn optimize(args: &OptimizeArgs) -> Result<(), Failure> {
    if args.format == Format::Latex {
        return Err(fail("`sulky optimize` writes text or JSON, not LaTeX"));
    }
    let active = args.actuator.is_some();
    if active && !args.vary.is_empty() {
        return Err(fail(
            "--vary tunes passive parameters and --actuator chooses an active force: give one of them (tune the parameters first, then --set them and choose the force)",
        ));
    }
    if !active {
        for (given, flag) in [
            (args.limit.is_some(), "--limit"),
            (args.parametrise.is_some(), "--parametrise"),
            (args.pieces.is_some(), "--pieces"),
            (args.excitation.is_some(), "--excitation"),
            (args.frequency.is_some(), "--frequency"),
            (args.plot.is_some(), "--plot"),
        ] {
            if given {
                return Err(fail(format!(
                    "{flag} belongs to active mode: give --actuator INPUT with it"
                )));
            }
        }
        if args.vary.is_empty() {
            return Err(fail(
                "nothing to optimise: give --vary NAME=LOWER..UPPER (passive parameters) or --actuator INPUT --limit 'abs(INPUT) <= FMAX' (an active force)",
            ));
        }
    } else if args.grid.is_some() || args.starts.is_some() {
        return Err(fail(
            "--grid and --starts belong to the passive search (--vary); the actuator's problem is convex and solved directly",
        ));
    }
    crate::output::refuse_overwriting_inputs(
        &[
            ("-o", args.output.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&args.model],
    )?;
    let model = crate::model_cmd::load(&args.model, &args.set, crate::EXIT_ERROR)?;
    let started = Instant::now();
    let (report, text) = if active {
        let a = run_active(&model, args)?;
        let mut r = active_json(&model.name, &a, args);
        r["compute_s"] = json!(started.elapsed().as_secs_f64());
        if let Some(path) = &args.plot {
            plot(path, &model, &a)?;
            eprintln!("wrote {}", path.display());
            r["files"] = json!([path.display().to_string()]);
        }
        let t = active_text(&r, &a);
        (r, t)
    } else {
        let (o, path) = run_passive(&model, args)?;
        let mut r = passive_json(&model.name, &o, &args.minimize, &path);
        r["compute_s"] = json!(started.elapsed().as_secs_f64());
        let t = passive_text(&r, &o);
        (r, t)
    };
    let out = match args.format {
        Format::Json => format!("{report}\n"),
        _ => text,
    };
    match &args.output {
        Some(p) => {
            crate::output::write_atomic(p, out.as_bytes())?;
            eprintln!("wrote {}", p.display());
        }
        None => crate::out!("{out}"),
    }
    Ok(())
}

fn units(model: &sulky_model::Model) -> &'static (dyn sulky_expr::UnitResolver + Sync) {
    model.units.resolver()
}

fn run_passive(
    model: &sulky_model::Model,
    args: &OptimizeArgs,
) -> Result<(Optimum, String), Failure> {
    let mut bounds: Vec<Bound> = args
        .vary
        .iter()
        .map(|v| Bound::parse(v))
        .collect::<Result<_, _>>()
        .map_err(crate::sweep_cmd::fail_vary)?;
    for b in &mut bounds {
        let notes = b.read_units(model).map_err(|e| Failure {
            code: crate::output::EXIT_USAGE,
            message: format!("error: --vary {e}"),
        })?;
        for note in notes {
            eprintln!("note: --vary {note}");
        }
    }
    let metric =
        Metric::parse(&args.minimize).map_err(|e| fail(crate::flags::setup(&e, "--minimize")))?;
    let params = |n: &str| model.parameter(n).map(|p| p.value);
    let space = Space {
        bounds: &bounds,
        parameters: &params,
        units: units(model),
    };
    space.check().map_err(crate::sweep_cmd::fail_vary)?;
    let time_domain = metric.parts.iter().any(|p| p.is_time_domain());
    let default_t_end = if time_domain { None } else { Some(1.0) };
    let settings = crate::simulate_cmd::settings(model, &args.solver, default_t_end)?;
    let mut eqs = derive(model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let names: Vec<String> = bounds.iter().map(|b| b.name.clone()).collect();
    let mut evaluator = Evaluator::new(model, &mut eqs, &names, &[metric], settings, args.settle)
        .map_err(|e| fail(crate::flags::setup(&e, "--minimize")))?;
    let path = evaluator.path_description();
    let search = optimize::Settings {
        grid: args.grid.unwrap_or(0),
        starts: args.starts.unwrap_or(3),
        max_evaluations: args.max_evaluations,
        jobs: usize::from(args.jobs),
        ..optimize::Settings::default()
    };
    let make = || {
        let mut e = evaluator.clone();
        move |v: &[f64]| e.evaluate(v).map(|m| m[0]).map_err(|e| e.to_string())
    };
    let o = optimize::minimize(&space, &search, &make).map_err(|e| {
        let help = match e {
            optimize::OptimizeError::Settings(_)
            | optimize::OptimizeError::Bound(_)
            | optimize::OptimizeError::Threads(_) => "",
            optimize::OptimizeError::Nowhere { .. } => {
                "\n  = help: narrow the --vary intervals, or check the metric with `sulky sweep` at one point"
            }
        };
        fail(crate::flags::in_flags(&format!("{e}{help}")))
    })?;
    Ok((o, path))
}

fn at(names: &[String], values: &[f64]) -> Value {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect::<serde_json::Map<_, _>>()
        .into()
}

fn passive_json(model: &str, o: &Optimum, minimize: &str, path: &str) -> Value {
    let names = &o.names;
    json!({
        "model": model,
        "mode": "passive",
        "minimize": minimize,
        "path": path,
        "method": o.method(names.len()),
        "optimum": at(names, &o.best.values),
        "value": o.best.value,
        "on_bound": names.iter().zip(&o.sides).map(|(n, s)| (n.clone(), json!(s.name()))).collect::<serde_json::Map<_, _>>(),
        "intervals": names.iter().zip(&o.intervals).map(|(n, (lo, hi))| (n.clone(), json!([lo, hi]))).collect::<serde_json::Map<_, _>>(),
        "evaluations": o.evaluations,
        "grid_evaluations": o.grid_evaluations,
        "failed_evaluations": o.failed_evaluations,
        "first_failure": o.first_failure.as_ref().map(|(v, e)| json!({"at": at(names, v), "error": e})),
        "converged": o.converged,
        "grid": o.grid,
        "grid_best": {"at": at(names, &o.grid_best.values), "value": o.grid_best.value},
        "starts": o.starts.iter().map(|s| json!({
            "from": at(names, &s.from.values),
            "from_value": s.from.value,
            "to": at(names, &s.to.values),
            "value": s.to.value,
            "evaluations": s.evaluations,
            "restarts": s.restarts,
            "converged": s.converged,
        })).collect::<Vec<_>>(),
    })
}

/// A number to six significant digits, as text output shows it.
fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-4..1e7).contains(&a) {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let digits = (5 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn passive_text(r: &Value, o: &Optimum) -> String {
    let pairs = |values: &[f64]| -> String {
        o.names
            .iter()
            .zip(values)
            .map(|(n, v)| format!("{n} = {}", num(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = format!(
        "optimize {}: minimise {}\n  method: {}; {}\n",
        r["model"].as_str().unwrap_or(""),
        r["minimize"].as_str().unwrap_or(""),
        r["method"].as_str().unwrap_or(""),
        r["path"].as_str().unwrap_or("")
    );
    let parts: Vec<String> = o
        .names
        .iter()
        .zip(&o.best.values)
        .zip(o.sides.iter().zip(&o.intervals))
        .map(|((n, v), (side, (lo, hi)))| {
            let where_ = match side {
                optimize::Side::Lower => "on the lower bound of",
                optimize::Side::Upper => "on the upper bound of",
                optimize::Side::Interior => "inside",
            };
            format!("{n} = {} ({where_} {}..{})", num(*v), num(*lo), num(*hi))
        })
        .collect();
    out.push_str(&format!("  optimum: {}\n", parts.join(", ")));
    out.push_str(&format!("  value: {}\n", num(o.best.value)));
    out.push_str(&format!(
        "  evaluations: {} ({} on the grid, {} in {} local searches, {} failed); {}\n",
        o.evaluations,
        o.grid_evaluations,
        o.evaluations - o.grid_evaluations,
        o.starts.len(),
        o.failed_evaluations,
        if o.converged {
            "converged"
        } else {
            "stopped at the evaluation budget (raise --max-evaluations)"
        }
    ));
    out.push_str(&format!(
        "  grid best: {}: {}\n",
        pairs(&o.grid_best.values),
        num(o.grid_best.value)
    ));
    if let Some((v, e)) = &o.first_failure {
        out.push_str(&format!(
            "  failed evaluations count as +inf; the first, at {}: {e}\n",
            pairs(v)
        ));
    }
    out
}

fn run_active(model: &sulky_model::Model, args: &OptimizeArgs) -> Result<Active, Failure> {
    let actuator = args.actuator.clone().unwrap_or_default();
    let limit = args.limit.as_deref().ok_or_else(|| {
        fail(format!(
            "--actuator {actuator} needs a bound: give --limit 'abs({actuator}) <= FMAX'"
        ))
    })?;
    let limit = Limit::parse(limit).map_err(|e| fail(crate::flags::active(&e)))?;
    let parametrisation = match args.parametrise.unwrap_or(Parametrise::Harmonic) {
        Parametrise::Harmonic => Parametrisation::Harmonic,
        Parametrise::PiecewiseLinear => Parametrisation::PiecewiseLinear,
    };
    if parametrisation == Parametrisation::Harmonic && args.pieces.is_some() {
        return Err(fail(
            "--pieces applies to --parametrise piecewise-linear; the harmonic force has two coefficients",
        ));
    }
    let frequency = args
        .frequency
        .as_deref()
        .map(|f| {
            sulky_expr::parse(f).map_err(|d| {
                fail(format!(
                    "--frequency '{f}' is not an expression: {}",
                    d.0.first().map(|d| d.message.as_str()).unwrap_or("invalid")
                ))
            })
        })
        .transpose()?;
    let default_t_end = match parametrisation {
        Parametrisation::Harmonic => Some(1.0),
        Parametrisation::PiecewiseLinear => None,
    };
    let settings = crate::simulate_cmd::settings(model, &args.solver, default_t_end)?;
    let eqs = derive(model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let problem = Problem {
        actuator,
        limit,
        minimize: args.minimize.clone(),
        parametrisation,
        pieces: args.pieces.unwrap_or(100),
        settings,
        settle: args.settle,
        excitation: args.excitation.clone(),
        frequency,
        check: parametrisation == Parametrisation::PiecewiseLinear,
    };
    active::optimise(model, &eqs, &problem).map_err(|e| fail(crate::flags::active(&e)))
}

fn sinusoid(s: &Sinusoid) -> Value {
    json!({"amplitude": s.amplitude, "phase_deg": s.phase_deg, "sin": s.sin, "cos": s.cos})
}

fn active_json(model: &str, a: &Active, args: &OptimizeArgs) -> Value {
    let force = match &a.force {
        Force::Harmonic { omega, sin, cos } => {
            let f = a.fundamental.as_ref();
            json!({"form": "harmonic", "omega": omega, "sin": sin, "cos": cos,
                   "amplitude": f.map(|f| f.amplitude), "phase_deg": f.map(|f| f.phase_deg)})
        }
        Force::PiecewiseLinear { times, values } => {
            json!({"form": "piecewise-linear", "times": times, "values": values})
        }
    };
    let r = &a.solver;
    json!({
        "model": model,
        "mode": "active",
        "actuator": a.actuator,
        "limit": args.limit,
        "bound": a.bound,
        "minimize": a.objective,
        "parametrise": a.parametrisation.name(),
        "frequency": a.frequency,
        "excitation": a.excitation.as_ref().map(|(n, s)| json!({"input": n, "amplitude": s.amplitude, "phase_deg": s.phase_deg})),
        "passive": a.passive,
        "optimal": a.optimal,
        "reduction": a.reduction,
        "bound_active": a.bound_active,
        "force": force,
        "fundamental": a.fundamental.as_ref().map(sinusoid),
        "response": a.response.as_ref().map(sinusoid),
        "passive_response": a.passive_response.as_ref().map(sinusoid),
        "out_of_phase": a.out_of_phase.as_ref().map(|o| json!({
            "amplitude": o.force.amplitude,
            "phase_deg": o.force.phase_deg,
            "value": o.value,
            "reduction": o.reduction,
            "difference": o.value - a.optimal,
            "best_amplitude": o.best_amplitude,
            "best_value": o.best_value,
            "response": o.response.as_ref().map(sinusoid),
        })),
        "closed_form": a.closed_form.as_ref().map(|c| json!({
            "amplitude": c.force.amplitude, "phase_deg": c.force.phase_deg,
            "sin": c.force.sin, "cos": c.force.cos, "value": c.value,
        })),
        "solver": {
            "name": "clarabel",
            "status": r.status,
            "iterations": r.iterations,
            "primal_residual": r.primal_residual,
            "dual_residual": r.dual_residual,
            "gap_abs": r.gap_abs,
            "gap_rel": r.gap_rel,
            "kkt_primal": r.kkt_primal,
            "kkt_dual": r.kkt_dual,
            "kkt_complementarity": r.kkt_complementarity,
            "cone_violation": r.cone_violation,
            "solve_time_s": r.solve_time,
        },
        "check": a.check.as_ref().map(|c| json!({"method": c.method, "value": c.value, "relative_difference": c.relative_difference})),
        "output_step": a.output_step,
        "notes": a.notes,
    })
}

fn active_text(r: &Value, a: &Active) -> String {
    let reference = a
        .excitation
        .as_ref()
        .map(|(n, _)| format!("relative to {n}"))
        .unwrap_or_else(|| "relative to sin(ωt)".into());
    let pct = |v: f64| format!("{:.1}%", 100.0 * v);
    let deg = |v: f64| {
        if v.is_nan() {
            "none (zero amplitude)".to_string()
        } else {
            format!("{}°", num(v))
        }
    };
    // Rounding residue of a coefficient that is zero (a force exactly in phase).
    let clean = |v: f64| if v.abs() < 1e-12 * a.bound { 0.0 } else { v };
    let mut out = format!(
        "optimize {}: actuator {}, |{}| <= {}, minimise {}, {}",
        r["model"].as_str().unwrap_or(""),
        a.actuator,
        a.actuator,
        num(a.bound),
        a.objective,
        a.parametrisation.name()
    );
    if let Some(w) = a.frequency {
        out.push_str(&format!(
            " at ω = {} rad/s ({} Hz)",
            num(w),
            num(w / std::f64::consts::TAU)
        ));
    }
    out.push('\n');
    out.push_str(&format!(
        "  passive ({} as in the model): {}\n  optimal: {} (reduction {})\n",
        a.actuator,
        num(a.passive),
        num(a.optimal),
        pct(a.reduction)
    ));
    let bound = if a.bound_active {
        "on the bound"
    } else {
        "inside the bound"
    };
    match &a.force {
        Force::Harmonic { sin, cos, .. } => {
            if let Some(f) = &a.fundamental {
                out.push_str(&format!(
                    "  force: amplitude {} ({bound}), phase {} {reference} ({} = {}·sin ωt + {}·cos ωt)\n",
                    num(f.amplitude),
                    deg(f.phase_deg),
                    a.actuator,
                    num(clean(*sin)),
                    num(clean(*cos))
                ));
            }
        }
        Force::PiecewiseLinear { times, values } => {
            out.push_str(&format!(
                "  force: {} nodes from 0 to {} s ({bound}; largest |{}| = {})\n",
                times.len(),
                num(times.last().copied().unwrap_or(0.0)),
                a.actuator,
                num(values.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            ));
            if let Some(f) = &a.fundamental {
                out.push_str(&format!(
                    "  its component at ω: amplitude {}, phase {} {reference}\n",
                    num(f.amplitude),
                    deg(f.phase_deg)
                ));
            }
        }
    }
    if let (Some(p), Some(x)) = (&a.passive_response, &a.response) {
        out.push_str(&format!(
            "  response: amplitude {} → {}, phase {} → {} {reference}\n",
            num(p.amplitude),
            num(x.amplitude),
            deg(p.phase_deg),
            deg(x.phase_deg)
        ));
    }
    if let Some(o) = &a.out_of_phase {
        out.push_str(&format!(
            "  thesis (pushing exactly out of phase with {}, amplitude {}): {} (reduction {} against the optimum's {}); the best amplitude at that phase, {}, gives {}\n",
            a.excitation
                .as_ref()
                .map(|(n, _)| n.as_str())
                .unwrap_or("the excitation"),
            num(o.force.amplitude),
            num(o.value),
            pct(o.reduction),
            pct(a.reduction),
            num(o.best_amplitude),
            num(o.best_value)
        ));
    }
    if let Some(c) = &a.closed_form {
        out.push_str(&format!(
            "  closed form (F̂ = −X_p/h clipped to the bound): {} (difference {:.1e})\n",
            num(c.value),
            (c.value - a.optimal).abs()
        ));
    }
    let s = &a.solver;
    out.push_str(&format!(
        "  clarabel: {} in {} iterations; primal residual {:.1e}, dual residual {:.1e}, gap {:.1e} (relative {:.1e}); KKT from the solution: primal {:.1e}, dual {:.1e}, complementarity {:.1e}\n",
        s.status,
        s.iterations,
        s.primal_residual,
        s.dual_residual,
        s.gap_abs,
        s.gap_rel,
        s.kkt_primal,
        s.kkt_dual,
        s.kkt_complementarity
    ));
    if let Some(c) = &a.check {
        out.push_str(&format!(
            "  check: {}: {} (relative difference {:.1e})\n",
            c.method,
            num(c.value),
            c.relative_difference
        ));
    }
    for n in &a.notes {
        out.push_str(&format!("  note: {n}\n"));
    }
    out
}

/// The names, colours and y labels of the active-mode plot: the force (optimal, and the
/// thesis's out of phase) over the objective's signal (passive, with each force), every
/// signal on one axis so that they compare at one scale. Colours follow the force: the
/// optimal one and the response to it in blue, out of phase in orange, passive in grey.
pub(crate) struct PlotLabels {
    /// The force panel's y description: `F [N]` (`F, optimal [N]` when it is alone).
    pub force: String,
    /// The response panel's: `theta [rad]`.
    pub response: String,
    /// Legend names of the forces: optimal, out of phase.
    pub forces: [String; 2],
    /// Legend names of the responses: passive, optimal, out of phase.
    pub responses: [String; 3],
    /// The force's unit (empty where none is known), for the bound in the title.
    pub force_unit: String,
}

/// Colours of the active-mode plot's lines (palette indices): optimal, out of phase,
/// passive.
const OPTIMAL: usize = 0;
const OUT_OF_PHASE: usize = 1;
const PASSIVE: usize = 7;

/// The labels of the plot of `actuator` minimising `objective` (its text), with units from
/// the model; `out_of_phase` when the thesis's force is drawn too.
pub(crate) fn plot_labels(
    model: &sulky_model::Model,
    actuator: &str,
    objective: &str,
    out_of_phase: bool,
) -> PlotLabels {
    let names: Vec<String> = model.coordinates.iter().map(|c| c.name.clone()).collect();
    let objective = active::Objective::parse(objective, &names).ok();
    let signal = objective
        .as_ref()
        .map_or_else(|| "response".to_string(), |o| o.signal.clone());
    let signal_dim = objective.as_ref().map(|o| {
        let d = model.coordinates[o.coordinate].dim;
        if o.rate {
            d.checked_div(sulky_units::Dim::TIME).unwrap_or(d)
        } else {
            d
        }
    });
    let unit = |d: Option<sulky_units::Dim>| {
        d.map_or(String::new(), |d| crate::simulate_cmd::unit_text(model, d))
    };
    let with_unit = |name: &str, unit: String| {
        if unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} [{unit}]")
        }
    };
    let force_unit = unit(
        model
            .inputs
            .iter()
            .find(|i| i.name == actuator)
            .map(|i| i.dim),
    );
    let f = actuator;
    PlotLabels {
        force: if out_of_phase {
            with_unit(f, force_unit.clone())
        } else {
            with_unit(&format!("{f}, optimal"), force_unit.clone())
        },
        response: with_unit(&signal, unit(signal_dim)),
        forces: [format!("optimal {f}"), format!("{f} out of phase (thesis)")],
        responses: [
            format!("passive ({f} as in the model)"),
            format!("with the optimal {f}"),
            format!("with {f} out of phase"),
        ],
        force_unit,
    }
}

/// The force and the objective's signal: passive, optimal and out of phase, the signals
/// overlaid on one axis.
fn plot(path: &std::path::Path, model: &sulky_model::Model, a: &Active) -> Result<(), Failure> {
    let (t, force, passive, optimal, oop) = match (&a.series, a.frequency) {
        (Some(s), _) => (
            s.t.clone(),
            s.force.clone(),
            s.passive.clone(),
            s.optimal.clone(),
            s.out_of_phase.clone(),
        ),
        (None, Some(w)) => {
            // Three periods of the steady state.
            let t: Vec<f64> = (0..=600)
                .map(|k| 3.0 * std::f64::consts::TAU / w * k as f64 / 600.0)
                .collect();
            let wave = |s: &Sinusoid| -> Vec<f64> {
                t.iter()
                    .map(|&t| s.sin * (w * t).sin() + s.cos * (w * t).cos())
                    .collect()
            };
            let f: Vec<f64> = t.iter().map(|&t| a.force.at(t)).collect();
            let p = a.passive_response.as_ref().map(wave).unwrap_or_default();
            let o = a.response.as_ref().map(wave).unwrap_or_default();
            let q = a
                .out_of_phase
                .as_ref()
                .and_then(|o| o.response.as_ref())
                .map(wave);
            (t, f, p, o, q)
        }
        (None, None) => return Err(fail("--plot: nothing to draw")),
    };
    // The thesis's force itself, beside the optimal one.
    let oop_force: Option<Vec<f64>> = match (&a.out_of_phase, a.frequency, &oop) {
        (Some(o), Some(w), Some(_)) => Some(
            t.iter()
                .map(|&t| o.force.sin * (w * t).sin() + o.force.cos * (w * t).cos())
                .collect(),
        ),
        _ => None,
    };
    let labels = plot_labels(model, &a.actuator, &a.objective, oop_force.is_some());
    let mut forces =
        vec![sulky_plot::Series::new(&labels.forces[0], "", &t, &force).with_colour(OPTIMAL)];
    if let Some(q) = &oop_force {
        forces
            .push(sulky_plot::Series::new(&labels.forces[1], "", &t, q).with_colour(OUT_OF_PHASE));
    }
    let mut responses = vec![
        sulky_plot::Series::new(&labels.responses[0], "", &t, &passive).with_colour(PASSIVE),
        sulky_plot::Series::new(&labels.responses[1], "", &t, &optimal).with_colour(OPTIMAL),
    ];
    if let Some(o) = &oop {
        responses.push(
            sulky_plot::Series::new(&labels.responses[2], "", &t, o).with_colour(OUT_OF_PHASE),
        );
    }
    let groups = [
        sulky_plot::Group::labelled(labels.force.clone(), forces),
        sulky_plot::Group::labelled(labels.response.clone(), responses),
    ];
    let bound = match labels.force_unit.as_str() {
        "" => num(a.bound),
        unit => format!("{} {unit}", num(a.bound)),
    };
    let title = format!(
        "{}: {} by {} (|{}| <= {bound})",
        model.name, a.objective, a.actuator, a.actuator
    );
    crate::output::write_via(path, |tmp| {
        sulky_plot::time_series_groups(tmp, &title, "t [s]", &groups).map(|_| ())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(path: &str) -> sulky_model::Model {
        let path = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
        sulky_model::load_file(std::path::Path::new(&path), &[]).unwrap_or_else(|e| panic!("{e:?}"))
    }

    #[test]
    fn the_active_plot_is_labelled_with_units() {
        let si = model("smart-sulky.yaml");
        let l = plot_labels(&si, "F", "peak(abs(theta))", true);
        assert_eq!(l.force, "F [N]");
        assert_eq!(l.response, "theta [rad]");
        assert_eq!(l.force_unit, "N");
        assert_eq!(l.forces, ["optimal F", "F out of phase (thesis)"]);
        assert_eq!(
            l.responses,
            [
                "passive (F as in the model)",
                "with the optimal F",
                "with F out of phase"
            ]
        );
        // A rate, and the optimal force alone.
        let l = plot_labels(&si, "F", "rms(x2')", false);
        assert_eq!(l.response, "x2' [m/s]");
        assert_eq!(l.force, "F, optimal [N]");
        // No units to give under `units: none`.
        let none = model("thesis/disk-newton.yaml");
        let l = plot_labels(&none, "F", "peak(abs(theta))", true);
        assert_eq!((l.force.as_str(), l.response.as_str()), ("F", "theta"));
    }
}
