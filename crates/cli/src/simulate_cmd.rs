//! `sulky simulate`: a time response as CSV or JSON, statistics on stderr.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use serde_json::json;
use sulky_mech::derive;
use sulky_model::Model;
use sulky_ode::{Method, Settings, Simulation, Stopped, simulate_partial};
use sulky_system::Mechanical;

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
        locate_switches: !args.step_across_switches,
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

/// An extra output column (`--column`): its text, unit and values at the output rows.
pub(crate) struct Column {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
}

/// Compiles and simulates the derived `eqs`, with a progress line on stderr after the first
/// second; from the static equilibrium at rest when `start` says so (and a note with it).
///
/// Once the `--column`s are read, the model's expanded components are freed: nothing after
/// needs them (the report and plots use its name, units and coordinates), and on a large
/// model they are a fifth of the memory the integration would otherwise hold at its peak.
pub(crate) fn run_simulation(
    model: &mut Model,
    eqs: &mut sulky_mech::Equations,
    settings: &Settings,
    start: Start,
    columns: &[String],
) -> Result<(Simulation, Vec<Column>), SimFailure> {
    // The columns are read before any work: a bad one is a usage error naming --column.
    let mut outputs = if columns.is_empty() {
        None
    } else {
        Some(
            sulky_ode::Outputs::new(eqs, model, columns).map_err(|e| Failure {
                code: crate::output::EXIT_USAGE,
                message: format!("error: --column {e}"),
            })?,
        )
    };
    model.components = Vec::new();
    if start == Start::Equilibrium {
        let e = crate::equilibrium_cmd::solve(eqs, &[])?;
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
    let mut mech = Mechanical::new(eqs).map_err(|e| Failure::error(format!("error: {e}")))?;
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
    let sim = result.map_err(|Stopped { error, partial }| SimFailure {
        failure: Failure {
            code: if matches!(error, sulky_ode::SolveError::Model(_)) {
                crate::EXIT_ERROR
            } else {
                EXIT_SOLVER
            },
            message: format!("error: {}\n", crate::flags::in_flags(&error.to_string())),
        },
        partial,
    })?;
    let extra = match &mut outputs {
        None => Vec::new(),
        Some(outputs) => {
            let values = outputs
                .evaluate(&mut mech, &sim)
                .map_err(|e| Failure::error(format!("error: --column {e}")))?;
            outputs
                .names()
                .iter()
                .zip(outputs.dims())
                .zip(values)
                .map(|((name, dim), values)| Column {
                    name: name.clone(),
                    unit: dim.map_or(String::new(), |d| unit_text(model, d)),
                    values,
                })
                .collect()
        }
    };
    Ok((sim, extra))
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
    csv_with(sim, &[])
}

/// [`csv`] with extra columns after the rates.
pub(crate) fn csv_with(sim: &Simulation, columns: &[Column]) -> String {
    let w = 2 * sim.coordinates.len();
    let mut s = String::with_capacity(sim.t.len() * (w + 1 + columns.len()) * 12);
    s.push_str(&sim.header().join(","));
    for c in columns {
        s.push(',');
        s.push_str(&sulky_study::csv_field(&c.name));
    }
    s.push('\n');
    for (k, &t) in sim.t.iter().enumerate() {
        let _ = sulky_expr::write_shortest(&mut s, t);
        for &v in &sim.states[k * w..(k + 1) * w] {
            s.push(',');
            let _ = sulky_expr::write_shortest(&mut s, v);
        }
        for c in columns {
            s.push(',');
            let _ = sulky_expr::write_shortest(&mut s, c.values[k]);
        }
        s.push('\n');
    }
    s
}

/// The trajectory as named columns for a binary format: the CSV's columns, the same doubles.
fn table(sim: &Simulation, columns: &[Column]) -> crate::binary::Table {
    use crate::binary::Values;
    let w = 2 * sim.coordinates.len();
    let mut names = sim.header();
    let mut values = vec![Values::Numbers(sim.t.clone())];
    values.extend((0..w).map(|i| Values::Numbers(sim.series(i))));
    for c in columns {
        names.push(c.name.clone());
        values.push(Values::Numbers(c.values.clone()));
    }
    crate::binary::Table {
        names,
        columns: values,
    }
}

fn json_text(model: &Model, sim: &Simulation, extra: &[Column], failure: Option<&str>) -> String {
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
        "columns": extra
            .iter()
            .map(|c| (c.name.clone(), json!(c.values)))
            .collect::<serde_json::Map<_, _>>(),
        "units": extra
            .iter()
            .map(|c| (c.name.clone(), json!(c.unit)))
            .collect::<serde_json::Map<_, _>>(),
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
    crate::output::refuse_overwriting_inputs(
        &[
            ("-o", args.output.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&args.model],
    )?;
    let mut model = crate::model_cmd::load(&args.model, &args.set, crate::EXIT_ERROR)?;
    for w in &model.warnings {
        eprint!("{}", model.source.render_one(w));
    }
    let settings = settings(&model, &args.solver, None)?;
    let mut eqs = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let (sim, extra, failure) =
        match run_simulation(&mut model, &mut eqs, &settings, args.from, &args.column) {
            Ok((sim, extra)) => (sim, extra, None),
            Err(SimFailure {
                failure,
                partial: Some(sim),
            }) => (*sim, Vec::new(), Some(failure)),
            Err(SimFailure { failure, .. }) => return Err(failure),
        };
    let binary = args.output.as_deref().and_then(crate::binary::Binary::of);
    if binary.is_some() && args.format == SimFormat::Json {
        return Err(Failure {
            code: crate::output::EXIT_USAGE,
            message:
                "error: --format json writes text, and the extension of -o names a binary format
  = help: leave out --format (the extension chooses .npy, .npz, .mat or .parquet), or write to a .json file"
                    .into(),
        });
    }
    let text = match args.format {
        _ if binary.is_some() => String::new(),
        SimFormat::Csv => csv_with(&sim, &extra),
        SimFormat::Json => {
            let why = failure
                .as_ref()
                .map(|f| f.message.trim_end().trim_start_matches("error: "));
            json_text(&model, &sim, &extra, why) + "\n"
        }
    };
    // A failed run's rows are kept, marked as partial: beside the output (which is left as it
    // was) or on stdout with a note; the exit code says it failed.
    let reached = sim.t.last().copied().unwrap_or(0.0);
    let bytes = match binary {
        Some(format) => table(&sim, &extra)
            .encode(format)
            .map_err(|e| Failure::error(format!("error: {e}")))?,
        None => text.into_bytes(),
    };
    let kept = match (&args.output, &failure) {
        (Some(path), Some(_)) => {
            let partial = partial_path(path);
            crate::output::write_atomic(&partial, &bytes)?;
            format!(
                "  = note: the {} rows up to t = {} are in {} (incomplete); {} is left as it was\n",
                sim.t.len(),
                sulky_expr::shortest(reached),
                partial.display(),
                path.display()
            )
        }
        (Some(path), None) => {
            crate::output::write_atomic(path, &bytes)?;
            String::new()
        }
        (None, _) => {
            crate::out!("{}", String::from_utf8_lossy(&bytes));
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
    // The plot of a failed run goes beside the plot it would have replaced, as the rows do;
    // if it cannot be drawn, the solver's failure is still what is reported.
    let mut kept = kept;
    if let Some(path) = &args.plot {
        match &failure {
            None => {
                plot(path, &model, &sim, None)?;
                eprintln!("wrote {}", path.display());
            }
            Some(_) => {
                let partial = partial_path(path);
                kept.push_str(&match plot(&partial, &model, &sim, Some(settings.t_end)) {
                    Ok(()) => format!(
                        "  = note: the plot of those rows is in {}; {} is left as it was\n",
                        partial.display(),
                        path.display()
                    ),
                    Err(e) => format!(
                        "  = note: no plot: {}\n",
                        e.message.trim_end().trim_start_matches("error: ")
                    ),
                });
            }
        }
    }
    match failure {
        Some(f) => Err(Failure {
            code: f.code,
            message: format!("{}{kept}", f.message),
        }),
        None => Ok(()),
    }
}

/// The most panels of `simulate --plot`, and the most lines in one (one per line colour, so
/// that the legend is never ambiguous).
const PLOT_PANELS: usize = 8;
const PLOT_LINES: usize = 8;

/// The unit a plot labels a quantity of dimension `dim` with: SI unit text (`m`, `rad`,
/// `kg*m^2`), the derived units of force and what is built on it where they read better
/// (`N`, `N/m`, `N*s/m`, `N*m`, `Pa`, `W`); nothing for a pure number, nor under
/// `units: none`, where no unit is known.
pub(crate) fn unit_text(model: &Model, dim: sulky_units::Dim) -> String {
    use sulky_units::Dim;
    if model.units != sulky_model::UnitSystem::Si || dim.is_dimensionless() {
        return String::new();
    }
    let derived = [
        (Dim::FORCE, "N"),
        (Dim::STIFFNESS, "N/m"),
        (Dim::DAMPING, "N*s/m"),
        // Torque and energy share a dimension; N*m reads right for both.
        (Dim::ENERGY, "N*m"),
        (Dim::TORSIONAL_STIFFNESS, "N*m/rad"),
        (Dim::TORSIONAL_DAMPING, "N*m*s/rad"),
        (Dim::PRESSURE, "Pa"),
        (Dim::POWER, "W"),
    ];
    match derived.iter().find(|(d, _)| *d == dim) {
        Some((_, unit)) => (*unit).to_string(),
        None => dim.to_string(),
    }
}

/// A time to four significant digits, for a title: `2.218`, `0.0001235`, `10`.
fn seconds(t: f64) -> String {
    if t == 0.0 || !t.is_finite() {
        return sulky_expr::shortest(t);
    }
    let decimals = (3 - t.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{t:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The dimension of each coordinate by name, looked up in a map built once (a model may have
/// a million coordinates); a pure number for a name the model does not have.
fn dims(model: &Model) -> impl Fn(&str) -> sulky_units::Dim + '_ {
    let map: std::collections::HashMap<&str, sulky_units::Dim> = model
        .coordinates
        .iter()
        .map(|c| (c.name.as_str(), c.dim))
        .collect();
    move |name| {
        map.get(name)
            .copied()
            .unwrap_or(sulky_units::Dim::DIMENSIONLESS)
    }
}

/// Which coordinates (by index) share which panel: those of one dimension together, up to
/// [`PLOT_LINES`] a panel, in the order they first appear; each alone under `units: none`,
/// whose coordinates may be in any units. At most [`PLOT_PANELS`] panels; returns how many
/// coordinates are left out.
pub(crate) fn plot_panels(model: &Model, names: &[String]) -> (Vec<Vec<usize>>, usize) {
    let dim = dims(model);
    let together = model.units == sulky_model::UnitSystem::Si;
    let mut panels: Vec<(sulky_units::Dim, Vec<usize>)> = Vec::new();
    let mut left_out = 0;
    for (i, name) in names.iter().enumerate() {
        let d = dim(name);
        let open = panels
            .iter()
            .rposition(|(pd, members)| together && *pd == d && members.len() < PLOT_LINES);
        match open {
            Some(k) => panels[k].1.push(i),
            None if panels.len() < PLOT_PANELS => panels.push((d, vec![i])),
            None => left_out += 1,
        }
    }
    (panels.into_iter().map(|(_, m)| m).collect(), left_out)
}

/// Draws the coordinates against t into `path` (atomically): one panel per dimension, each
/// labelled with its coordinates and unit. `stopped_short` is the end time a failed run
/// did not reach, said in the title.
fn plot(
    path: &std::path::Path,
    model: &Model,
    sim: &Simulation,
    stopped_short: Option<f64>,
) -> Result<(), Failure> {
    let (panels, left_out) = plot_panels(model, &sim.coordinates);
    let mut shown = vec![false; sim.coordinates.len()];
    for &i in panels.iter().flatten() {
        shown[i] = true;
    }
    let values: Vec<Vec<f64>> = (0..sim.coordinates.len())
        .map(|i| if shown[i] { sim.series(i) } else { Vec::new() })
        .collect();
    let dim = dims(model);
    let units: Vec<String> = sim
        .coordinates
        .iter()
        .enumerate()
        .map(|(i, name)| {
            if values[i].is_empty() {
                String::new()
            } else {
                unit_text(model, dim(name))
            }
        })
        .collect();
    let groups: Vec<sulky_plot::Group> = panels
        .iter()
        .map(|members| {
            sulky_plot::Group::new(
                members
                    .iter()
                    .map(|&i| {
                        sulky_plot::Series::new(&sim.coordinates[i], &units[i], &sim.t, &values[i])
                    })
                    .collect(),
            )
        })
        .collect();
    let mut title = format!("{}: {}", model.name, sim.method);
    if let Some(t_end) = stopped_short {
        title.push_str(&format!(
            ", incomplete: stopped at t = {} s of {} s",
            seconds(sim.t.last().copied().unwrap_or(0.0)),
            seconds(t_end)
        ));
    }
    if left_out > 0 {
        eprintln!(
            "note: the plot shows {} of the {} coordinates; every one is in the output",
            sim.coordinates.len() - left_out,
            sim.coordinates.len()
        );
    }
    crate::output::write_via(path, |tmp| {
        sulky_plot::time_series_groups(tmp, &title, "t [s]", &groups).map(|_| ())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(text: &str) -> Model {
        sulky_model::load_str(text, "<test>", &[]).unwrap_or_else(|e| panic!("{e:?}"))
    }

    const MIXED: &str = r#"sulky: 1
units: si
coordinates:
  x1: {unit: m}
  theta: {unit: rad}
  x2: {unit: mm}
  s: {unit: "1"}
components:
  - {type: mass, coordinate: x1, value: "1 [kg]"}
  - {type: mass, coordinate: x2, value: "1 [kg]"}
  - {type: inertia, coordinate: theta, value: "1 [kg*m^2]"}
  - {type: inertia, coordinate: s, value: "1 [kg*m^2]"}
"#;

    #[test]
    fn plot_units_are_si_text_or_nothing() {
        use sulky_units::Dim;
        let si = model(MIXED);
        assert_eq!(unit_text(&si, Dim::LENGTH), "m");
        assert_eq!(unit_text(&si, Dim::ANGLE), "rad");
        assert_eq!(unit_text(&si, Dim::DIMENSIONLESS), "");
        assert_eq!(unit_text(&si, Dim::FORCE), "N");
        assert_eq!(unit_text(&si, Dim::STIFFNESS), "N/m");
        assert_eq!(unit_text(&si, Dim::ANGULAR_VELOCITY), "rad/s");
        assert_eq!(unit_text(&si, Dim::MOMENT_OF_INERTIA), "kg*m^2");
        let none = model(
            "sulky: 1\nunits: none\ncoordinates:\n  q: {}\ncomponents:\n  - {type: mass, coordinate: q, value: 1}\n",
        );
        assert_eq!(unit_text(&none, Dim::LENGTH), "");
    }

    #[test]
    fn plot_panels_hold_one_dimension_each() {
        let si = model(MIXED);
        let names: Vec<String> = ["x1", "theta", "x2", "s"].map(String::from).to_vec();
        // x1 and x2 (both lengths, whatever unit they were given in) share a panel.
        assert_eq!(
            plot_panels(&si, &names),
            (vec![vec![0, 2], vec![1], vec![3]], 0)
        );
        // Eight lines a panel at most, eight panels at most.
        let chain = model(
            "sulky: 1\nunits: si\ncoordinates:\n  x: {count: 70, unit: m}\ncomponents:\n  - {type: mass, for: i in 1..70, coordinate: \"x[i]\", value: \"1 [kg]\"}\n",
        );
        let names: Vec<String> = (1..=70).map(|i| format!("x[{i}]")).collect();
        let (panels, left_out) = plot_panels(&chain, &names);
        assert_eq!(panels.len(), PLOT_PANELS);
        assert!(panels.iter().all(|p| p.len() == PLOT_LINES));
        assert_eq!(panels[1][0], 8);
        assert_eq!(left_out, 70 - PLOT_PANELS * PLOT_LINES);
    }

    #[test]
    fn units_none_gives_each_coordinate_its_own_panel() {
        let none = model(
            "sulky: 1\nunits: none\ncoordinates:\n  a: {}\n  b: {}\ncomponents:\n  - {type: mass, coordinate: a, value: 1}\n  - {type: mass, coordinate: b, value: 1}\n",
        );
        let names: Vec<String> = ["a", "b"].map(String::from).to_vec();
        assert_eq!(plot_panels(&none, &names), (vec![vec![0], vec![1]], 0));
    }

    #[test]
    fn stop_times_have_four_digits() {
        assert_eq!(seconds(2.218_299_202_524_627), "2.218");
        assert_eq!(seconds(10.0), "10");
        assert_eq!(seconds(0.000_123_456), "0.0001235");
        assert_eq!(seconds(12_345.6), "12346");
        assert_eq!(seconds(0.0), "0");
    }
}
