//! `sulky run`: the main job.
//!
//! It loads the model (the embedded `models/smart-sulky.yaml` when none is given), checks it,
//! derives its equations of motion and prints them with M, C and K, analyses its modes and
//! stability (with the diagnosis of anything unstable), simulates it (t-end from `--t-end`, the
//! model's `simulate:`, or five periods of the slowest mode), and writes a report folder
//! (`-o DIR`, default `sulky-out/`): `report.md` (equations, diagnostics, modes, statistics,
//! notes), `trajectory.csv` and PNG plots. A solver failure is written into the report too, and
//! exits with code 4.

use std::path::{Path, PathBuf};

use serde_json::json;
use sulky_mech::derive;
use sulky_model::{Model, load_str};

use crate::Failure;
use crate::args::{Format, RunArgs};
use crate::model_cmd::{eom_json, eom_text};
use crate::simulate_cmd::{csv, run_simulation, settings, summary};

/// The model `sulky run` runs when given none.
pub const EMBEDDED_MODEL: &str = include_str!("../../../models/smart-sulky.yaml");

/// The name the embedded model is shown under.
const EMBEDDED_NAME: &str = "<embedded>/models/smart-sulky.yaml";

/// How many coordinates get a plot of their own (and a panel in the overview).
const PLOTTED: usize = 12;

/// The end time when neither the command line nor the model gives one and nothing oscillates.
const DEFAULT_T_END: f64 = 10.0;

/// How many slowest periods the default end time covers.
const PERIODS: f64 = 5.0;

/// The most modes listed in the report and on the screen.
const MODE_ROWS: usize = 20;

/// Five periods of the slowest oscillating mode, or 10 s when nothing oscillates.
fn default_t_end(modes: &Result<sulky_modal::Report, String>) -> f64 {
    let slowest = modes.as_ref().ok().and_then(|r| {
        r.analysis
            .modes
            .iter()
            .filter_map(|m| m.natural_frequency)
            .filter(|&w| w > 0.0 && w.is_finite())
            .min_by(f64::total_cmp)
    });
    match slowest {
        Some(w) => PERIODS * 2.0 * std::f64::consts::PI / w,
        None => DEFAULT_T_END,
    }
}

fn model(args: &RunArgs) -> Result<Model, Failure> {
    let loaded = match &args.model {
        Some(path) => crate::model_cmd::load_model(path, &[]),
        None => load_str(EMBEDDED_MODEL, EMBEDDED_NAME, &[]),
    };
    loaded.map_err(|e| Failure::error(e.source.render(&e.diagnostics)))
}

fn write(dir: &Path, name: &str, text: &str) -> Result<PathBuf, Failure> {
    let path = dir.join(name);
    std::fs::write(&path, text)
        .map_err(|e| Failure::error(format!("error: cannot write {}: {e}", path.display())))?;
    Ok(path)
}

pub(crate) fn run(args: &RunArgs) -> Result<(), Failure> {
    let mut model = model(args)?;
    let mut warnings = String::new();
    for w in &model.warnings {
        let text = model.source.render_one(w);
        eprint!("{text}");
        warnings.push_str(&text);
    }
    let mut eq = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let assembled = eq.assemble();
    let numeric = eq.numeric(&assembled);
    let structure: Vec<String> = match &numeric {
        Ok(n) => n.structure_warnings(&eq.coordinates),
        Err(_) => Vec::new(),
    };
    let equations = eom_text(&model, &mut eq, &assembled, &numeric);
    let free = no_restoring_force(&eq, &assembled);

    let target = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("sulky-out"));
    // Everything is written into a folder beside the target and swapped in whole at the end.
    let folder = crate::output::Folder::create(&target)?;
    let dir = folder.dir().to_path_buf();
    let modes = crate::modes_cmd::stability(&model, &mut eq, &assembled);
    let settings = settings(&model, &args.solver, Some(default_t_end(&modes)))?;
    let simulation = run_simulation(
        &mut model,
        &mut eq,
        &settings,
        crate::args::Start::Initial,
        &[],
    )
    .map(|(sim, _)| sim);

    let mut report = format!("# sulky report: {}\n\n", model.name);
    report.push_str(&format!("Model: `{}`\n\n", model.source.path));
    if !model.description.is_empty() {
        report.push_str(&format!("{}\n\n", model.description.trim()));
    }
    report.push_str("## Equations of motion\n\n```text\n");
    report.push_str(&equations);
    report.push_str("```\n\n## Diagnostics\n\n");
    if warnings.is_empty() && structure.is_empty() && free.is_empty() {
        report
            .push_str("None: the model is valid and its matrices have no structural problem.\n\n");
    } else {
        if !warnings.is_empty() {
            report.push_str(&format!("```text\n{warnings}```\n\n"));
        }
        for s in &structure {
            report.push_str(&format!("- {s}\n"));
        }
        for c in &free {
            report.push_str(&format!(
                "- `{c}` has no restoring force (no stiffness acts on it): it drifts freely.\n"
            ));
        }
        report.push('\n');
    }
    match &modes {
        Ok(r) => report.push_str(&r.to_markdown(Some(MODE_ROWS))),
        Err(e) => report.push_str(&format!(
            "## Modes and stability\n\nNo modal analysis: {e}\n"
        )),
    }
    report.push('\n');
    report.push_str(&format!(
        "## Simulation\n\nFrom t = 0 to {} s.\n\n",
        settings.t_end
    ));
    let mut files = Vec::new();
    let failure = match &simulation {
        Ok(sim) => {
            report.push_str(&format!("```text\n{}```\n\n", summary(sim)));
            report.push_str(&format!(
                "The trajectory is in `trajectory.csv`: {} rows of t, {} and their rates.\n",
                sim.t.len(),
                sim.coordinates.join(", ")
            ));
            files.push(write(&dir, "trajectory.csv", &csv(sim))?);
            let plots = plots(&model, sim, &dir)?;
            if !plots.is_empty() {
                report.push_str("\n## Plots\n\n");
                for p in &plots {
                    let name = p
                        .file_name()
                        .map(|n| n.to_string_lossy())
                        .unwrap_or_default();
                    report.push_str(&format!("![{name}]({name})\n"));
                }
            }
            if sim.coordinates.len() > PLOTTED {
                report.push_str(&format!(
                    "\nOnly the first {PLOTTED} of {} coordinates are plotted; every one is in `trajectory.csv`.\n",
                    sim.coordinates.len()
                ));
            }
            files.extend(plots);
            None
        }
        Err(f) => {
            report.push_str(&format!(
                "The simulation failed:\n\n```text\n{}```\n",
                f.failure.message
            ));
            if let Some(partial) = &f.partial {
                // What was computed before the failure, marked as such.
                files.push(write(&dir, "trajectory.partial.csv", &csv(partial))?);
                report.push_str(&format!(
                    "\nThe {} rows computed before it, up to t = {} s, are in `trajectory.partial.csv` (incomplete).\n",
                    partial.t.len(),
                    sulky_expr::shortest(partial.t.last().copied().unwrap_or(0.0))
                ));
            }
            Some(&f.failure)
        }
    };
    let report = crate::flags::in_modal_flags(&report);
    files.insert(0, write(&dir, "report.md", &report)?);
    let files: Vec<PathBuf> = files.iter().map(|f| folder.final_path(f)).collect();
    folder.commit()?;

    match args.format {
        Format::Json => {
            let mut out = eom_json(&model, &mut eq, &assembled, numeric.as_ref().ok());
            out["no_restoring_force"] = json!(free);
            out["files"] = json!(
                files
                    .iter()
                    .map(|f| f.display().to_string())
                    .collect::<Vec<_>>()
            );
            out["stability"] = match &modes {
                Ok(r) => r.to_json(Some(MODE_ROWS)),
                Err(e) => json!({"error": e}),
            };
            if let Ok(sim) = &simulation {
                out["simulation"] = json!({
                    "method": sim.method,
                    "t_end": settings.t_end,
                    "rows": sim.t.len(),
                    "stats": sim.stats,
                    "notes": sim.notes,
                });
            }
            crate::outln!("{}", crate::flags::in_modal_flags(out.to_string()));
        }
        Format::Text | Format::Latex => {
            crate::outln!("sulky run: {} ({})", model.name, model.source.path);
            if !model.description.is_empty() {
                crate::outln!("{}", model.description.trim());
            }
            crate::outln!("");
            crate::out!("{equations}");
            for s in &structure {
                crate::outln!("\nnote: {s}");
            }
            for c in &free {
                crate::outln!(
                    "\nnote: `{c}` has no restoring force (no stiffness acts on it): it drifts freely."
                );
            }
            match &modes {
                Ok(r) => crate::out!(
                    "\n{}",
                    crate::flags::in_modal_flags(r.to_text(Some(MODE_ROWS)))
                ),
                Err(e) => crate::outln!("\nno modal analysis: {e}"),
            }
            if let Ok(sim) = &simulation {
                crate::outln!("\nSimulation, t = 0 to {} s:", settings.t_end);
                crate::out!("{}", summary(sim));
            }
            crate::outln!("");
            for f in &files {
                crate::outln!("wrote {}", f.display());
            }
        }
    }
    match failure {
        Some(f) => Err(Failure {
            code: f.code,
            message: f.message.clone(),
        }),
        None => Ok(()),
    }
}

/// The coordinates of a linear model whose row and column of K are empty.
fn no_restoring_force(eq: &sulky_mech::Equations, a: &sulky_mech::Assembled) -> Vec<String> {
    if !a.linear {
        return Vec::new();
    }
    let mut touched = vec![false; eq.coordinates.len()];
    for (i, row) in a.k.rows.iter().enumerate() {
        if !row.is_empty() {
            touched[i] = true;
        }
        for &(j, _) in row {
            touched[j] = true;
        }
    }
    eq.coordinates
        .iter()
        .zip(touched)
        .filter(|(_, t)| !t)
        .map(|(c, _)| c.clone())
        .collect()
}

/// One PNG per coordinate (`theta.png`) and an overview of all of them (`overview.png`).
fn plots(model: &Model, sim: &sulky_ode::Simulation, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let shown = sim.coordinates.len().min(PLOTTED);
    let values: Vec<Vec<f64>> = (0..shown).map(|i| sim.series(i)).collect();
    let units: Vec<String> = model
        .coordinates
        .iter()
        .take(shown)
        .map(|c| match model.units {
            sulky_model::UnitSystem::None => String::new(),
            sulky_model::UnitSystem::Si if c.dim.is_dimensionless() => String::new(),
            sulky_model::UnitSystem::Si => c.dim.to_string(),
        })
        .collect();
    let series: Vec<sulky_plot::Series> = (0..shown)
        .map(|i| sulky_plot::Series::new(&sim.coordinates[i], &units[i], &sim.t, &values[i]))
        .collect();
    let fail = |e: sulky_plot::PlotError| Failure::error(format!("error: {e}"));
    let title = format!("{}: {}", model.name, sim.method);
    let mut out: Vec<PathBuf> = sulky_plot::time_series_each(dir, &title, "t [s]", &series)
        .map_err(fail)?
        .into_iter()
        .map(|r| r.path)
        .collect();
    if shown > 1 {
        let path = dir.join("overview.png");
        sulky_plot::time_series(&path, &title, "t [s]", &series).map_err(fail)?;
        out.push(path);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equations, diagnostics, modes, the simulation and the plots of `sulky run` all read the
    /// one derivation of the model.
    #[test]
    fn run_derives_the_model_once() {
        let dir =
            std::env::temp_dir().join(format!("sulky-run-derives-once-{}", std::process::id()));
        let args = RunArgs {
            output: Some(dir.clone()),
            ..RunArgs::default()
        };
        let before = sulky_mech::derivations_on_this_thread();
        let result = run(&args);
        let derived = sulky_mech::derivations_on_this_thread() - before;
        let report = std::fs::read_to_string(dir.join("report.md"));
        let _ = std::fs::remove_dir_all(&dir);
        assert!(result.is_ok(), "{result:?}");
        assert!(report.is_ok_and(|r| r.contains("## Simulation")));
        assert_eq!(derived, 1, "`sulky run` derived the model {derived} times");
    }
}
