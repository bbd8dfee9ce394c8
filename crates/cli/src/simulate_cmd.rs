//! `sulky simulate`: a time response as CSV or JSON, statistics on stderr.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use serde_json::json;
use sulky_mech::derive;
use sulky_model::Model;
use sulky_ode::{Mechanical, Method, Settings, Simulation, Stopped, simulate_partial};

use crate::Failure;
use crate::args::{SimFormat, SimulateArgs, SolverArgs, Start};

/// Exit code: the solver failed.
pub const EXIT_SOLVER: u8 = 4;

/// The settings: command line first, then the model's `simulate:`, then defaults. `t_end` falls
/// back to `default_t_end` when neither gives one. Every setting is checked here, before any
/// work: one out of range is a usage error (exit 2) naming the flag, or the model's key.
pub(crate) fn settings(
    model: &Model,
    args: &SolverArgs,
    default_t_end: Option<f64>,
) -> Result<Settings, Failure> {
    let sim = model.simulate.clone().unwrap_or_default();
    let method = match args.method.as_deref().or(sim.method.as_deref()) {
        Some(name) => Method::from_name(name).map_err(|e| Failure {
            code: crate::output::EXIT_USAGE,
            message: format!("error: {e}"),
        })?,
        None => Method::Auto,
    };
    let t_end = args.t_end.or(sim.t_end).or(default_t_end).ok_or_else(|| Failure {
        code: crate::output::EXIT_USAGE,
        message: "error: no end time\n  = help: give --t-end T, or `simulate: {t-end: T}` in the model"
            .into(),
    })?;
    let settings = Settings {
        method,
        t_end,
        dt: args.dt.or(sim.dt),
        output_step: args.output_step.or(sim.output_step),
        rtol: args.rtol.or(sim.rtol),
        atol: args.atol.or(sim.atol),
        alpha: args.alpha,
        rho_inf: args.rho_inf,
        max_steps: args.max_steps,
    };
    settings.validate().map_err(|e| {
        use sulky_ode::Setting;
        let (flag, from_cli, key) = match e.setting {
            Setting::Method => ("--dt", args.dt.is_some(), "dt"),
            Setting::TEnd => ("--t-end", args.t_end.is_some(), "t-end"),
            Setting::Dt | Setting::Steps => ("--dt", args.dt.is_some(), "dt"),
            Setting::OutputStep => ("--output-step", args.output_step.is_some(), "output-step"),
            Setting::Rtol => ("--rtol", args.rtol.is_some(), "rtol"),
            Setting::Atol => ("--atol", args.atol.is_some(), "atol"),
            Setting::Alpha => ("--alpha", true, "alpha"),
            Setting::RhoInf => ("--rho-inf", true, "rho-inf"),
            Setting::MaxSteps => ("--max-steps", true, "max-steps"),
        };
        let origin = if from_cli || model.simulate.is_none() || e.setting == Setting::Method {
            flag.to_string()
        } else {
            format!("`simulate: {key}` in {}", model.source.path)
        };
        let help = match e.setting {
            Setting::Method => format!("give {flag} H"),
            Setting::Steps => "give a larger step, or raise --max-steps".into(),
            _ => format!("see `sulky {} --help`", "simulate"),
        };
        Failure {
            code: crate::output::EXIT_USAGE,
            message: format!("error: {origin}: {e}\n  = help: {help}"),
        }
    })?;
    Ok(settings)
}

/// A simulation that failed: the failure to report, and the rows computed before it.
pub(crate) struct SimFailure {
    pub failure: Failure,
    pub partial: Option<Box<Simulation>>,
}

impl From<Failure> for SimFailure {
    fn from(failure: Failure) -> Self {
        SimFailure {
            failure,
            partial: None,
        }
    }
}

/// Derives, compiles and simulates, with a progress line on stderr after the first second;
/// from the static equilibrium at rest when `start` says so (and a note with it).
pub(crate) fn run_simulation(
    model: &Model,
    settings: &Settings,
    start: Start,
) -> Result<Simulation, SimFailure> {
    let mut eqs = derive(model).map_err(|d| Failure::error(model.source.render(&d)))?;
    if start == Start::Equilibrium {
        let e = crate::equilibrium_cmd::solve(&mut eqs, &[])?;
        eqs.initial = e.positions.iter().map(|&(_, q)| (q, 0.0)).collect();
        let at: Vec<String> = e
            .positions
            .iter()
            .map(|(c, q)| format!("{c} = {}", sulky_expr::shortest(*q)))
            .collect();
        eprintln!(
            "note: starting at rest at the static equilibrium ({}; `sulky equilibrium` prints it)",
            at.join(", ")
        );
    }
    let mut mech = Mechanical::new(&mut eqs).map_err(|e| Failure::error(format!("error: {e}")))?;
    let started = Instant::now();
    let mut last = started;
    let terminal = std::io::stderr().is_terminal();
    let mut announced = false;
    let t_end = settings.t_end;
    let mut progress = |t: f64| {
        let now = Instant::now();
        if now - started < Duration::from_secs(1) || now - last < Duration::from_millis(200) {
            return;
        }
        last = now;
        if terminal {
            eprint!(
                "\rsimulating: t = {t:.4} of {t_end} s ({:.0}%)",
                100.0 * t / t_end
            );
        } else if !announced {
            eprintln!("simulating: still running after 1 s (t = {t:.4} of {t_end} s)");
        }
        announced = true;
    };
    let result = simulate_partial(&mut mech, settings, &mut progress);
    if announced && terminal {
        eprintln!();
    }
    result.map_err(|Stopped { error, partial }| SimFailure {
        failure: Failure {
            code: if matches!(error, sulky_ode::SolveError::Model(_)) {
                crate::EXIT_ERROR
            } else {
                EXIT_SOLVER
            },
            message: format!("error: {error}\n"),
        },
        partial,
    })
}

/// `out.csv` → `out.partial.csv`: where the rows of a simulation that failed go, beside the
/// output it would have replaced (which is left as it was).
pub(crate) fn partial_path(path: &std::path::Path) -> std::path::PathBuf {
    match (path.file_stem(), path.extension()) {
        (Some(stem), Some(ext)) => path.with_file_name(format!(
            "{}.partial.{}",
            stem.to_string_lossy(),
            ext.to_string_lossy()
        )),
        _ => {
            let mut s = path.as_os_str().to_owned();
            s.push(".partial");
            std::path::PathBuf::from(s)
        }
    }
}

/// The trajectory as CSV: `t`, each coordinate, each rate; each number in its shortest
/// round-trip form ([`sulky_expr::shortest`]).
pub(crate) fn csv(sim: &Simulation) -> String {
    let w = 2 * sim.coordinates.len();
    let mut s = String::with_capacity(sim.t.len() * (w + 1) * 12);
    s.push_str(&sim.header().join(","));
    s.push('\n');
    for (k, &t) in sim.t.iter().enumerate() {
        let _ = sulky_expr::write_shortest(&mut s, t);
        for &v in &sim.states[k * w..(k + 1) * w] {
            s.push(',');
            let _ = sulky_expr::write_shortest(&mut s, v);
        }
        s.push('\n');
    }
    s
}

fn json_text(model: &Model, sim: &Simulation, failure: Option<&str>) -> String {
    let columns: serde_json::Map<String, serde_json::Value> = sim
        .header()
        .into_iter()
        .skip(1)
        .enumerate()
        .map(|(i, name)| (name, json!(sim.series(i))))
        .collect();
    json!({
        "model": model.name,
        "method": sim.method,
        "coordinates": sim.coordinates,
        "t": sim.t,
        "states": columns,
        "stats": sim.stats,
        "notes": sim.notes,
        "complete": failure.is_none(),
        "failure": failure,
    })
    .to_string()
}

/// Statistics and notes, for stderr or the report.
pub(crate) fn summary(sim: &Simulation) -> String {
    let mut s = format!(
        "method {}: {}; {} output rows\n",
        sim.method,
        sim.stats,
        sim.t.len()
    );
    for n in &sim.notes {
        s.push_str(&format!("note: {n}\n"));
    }
    s
}

pub(crate) fn run(args: &SimulateArgs) -> Result<(), Failure> {
    crate::output::refuse_overwriting_inputs(&[("-o", args.output.as_deref())], &[&args.model])?;
    let model = crate::model_cmd::load(&args.model, &args.set, crate::EXIT_ERROR)?;
    for w in &model.warnings {
        eprint!("{}", model.source.render_one(w));
    }
    let settings = settings(&model, &args.solver, None)?;
    let (sim, failure) = match run_simulation(&model, &settings, args.from) {
        Ok(sim) => (sim, None),
        Err(SimFailure {
            failure,
            partial: Some(sim),
        }) => (*sim, Some(failure)),
        Err(SimFailure { failure, .. }) => return Err(failure),
    };
    let text = match args.format {
        SimFormat::Csv => csv(&sim),
        SimFormat::Json => {
            let why = failure
                .as_ref()
                .map(|f| f.message.trim_end().trim_start_matches("error: "));
            json_text(&model, &sim, why) + "\n"
        }
    };
    // A failed run's rows are kept, marked as partial: beside the output (which is left as it
    // was) or on stdout with a note; the exit code says it failed.
    let reached = sim.t.last().copied().unwrap_or(0.0);
    let kept = match (&args.output, &failure) {
        (Some(path), Some(_)) => {
            let partial = partial_path(path);
            crate::output::write_atomic(&partial, text.as_bytes())?;
            format!(
                "  = note: the {} rows up to t = {} are in {} (incomplete); {} is left as it was\n",
                sim.t.len(),
                sulky_expr::shortest(reached),
                partial.display(),
                path.display()
            )
        }
        (Some(path), None) => {
            crate::output::write_atomic(path, text.as_bytes())?;
            String::new()
        }
        (None, _) => {
            crate::out!("{text}");
            if failure.is_some() {
                format!(
                    "  = note: the output stops at t = {} of {}: incomplete\n",
                    sulky_expr::shortest(reached),
                    sulky_expr::shortest(settings.t_end)
                )
            } else {
                String::new()
            }
        }
    };
    eprint!("{}", summary(&sim));
    match failure {
        Some(f) => Err(Failure {
            code: f.code,
            message: format!("{}{kept}", f.message),
        }),
        None => Ok(()),
    }
}
