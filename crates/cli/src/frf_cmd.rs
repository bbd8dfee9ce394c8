//! `sulky frf`: frequency response / transmissibility from an input to a coordinate.
//!
//! The steps are kept apart so that a Bode plot can be drawn from the same response right
//! after the CSV is written: load the model, [`response`] (the grid and the solve), [`emit`]
//! (CSV or JSON to stdout or `-o FILE`).

use serde_json::json;
use sulky_mech::derive;
use sulky_modal::{Class, FrequencyResponse, FrfSolver, Grid, Settings, System, analyse};
use sulky_model::Model;

use crate::Failure;
use crate::args::{Format, FrfArgs};
use crate::model_cmd::{load, print_warnings};

/// Exit code of a usage error (the same as clap's).
const EXIT_USAGE: u8 = 2;

pub(crate) fn frf(args: &FrfArgs) -> Result<(), Failure> {
    if args.format == Format::Latex {
        return Err(Failure {
            code: EXIT_USAGE,
            message: "error: `sulky frf` writes CSV (--format text) or JSON, not LaTeX".into(),
        });
    }
    crate::output::refuse_overwriting_inputs(
        &[
            ("-o", args.out.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&args.model],
    )?;
    let mut model = load(&args.model, &args.set, crate::EXIT_ERROR)?;
    print_warnings(&model);
    let at = crate::model_cmd::operating_point(&args.at)?;
    let mut eq = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let assembled = eq.assemble();
    let system = System::from_equations_at(&model, &mut eq, &assembled, &at)
        .map_err(|e| Failure::error(format!("error: {e}")))?;
    if let sulky_modal::Origin::Linearised { at, chosen, .. } = &system.origin {
        let point: Vec<String> = at
            .iter()
            .map(|(c, q, v)| {
                format!(
                    "{c} = {}, {c}' = {}",
                    sulky_expr::shortest(*q),
                    sulky_expr::shortest(*v)
                )
            })
            .collect();
        eprintln!(
            "note: the model is nonlinear: this is the frequency response of its linearisation about {}{} (inputs and t at 0; --at moves the point)",
            crate::model_cmd::chosen_words(chosen),
            point.join(", ")
        );
        if let sulky_modal::Chosen::NoEquilibrium(why) = chosen {
            eprintln!(
                "note: no static equilibrium: {}",
                crate::flags::in_modal_flags(why)
            );
        }
    } else if at != sulky_modal::OperatingPoint::Default {
        eprintln!("note: the model is linear; it needs no operating point, so --at is ignored");
    }
    let response = response(&mut model, &mut eq, &system, args)?;
    emit(&response, args)?;
    if let Some(path) = &args.plot {
        let title = format!(
            "{}: {} per unit {}",
            model.name, response.output, response.input
        );
        crate::output::write_via(path, |tmp| {
            sulky_plot::bode(
                tmp,
                &title,
                &response.freq_hz,
                &response.magnitude(),
                &response.phase_deg(),
            )
            .map(|_| ())
        })?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The grid (defaults around the natural frequencies) and the response on it. The model's
/// expanded components are freed once the output is read: the solves need none of them.
fn response(
    model: &mut Model,
    eq: &mut sulky_mech::Equations,
    system: &System,
    args: &FrfArgs,
) -> Result<FrequencyResponse, Failure> {
    let (from, to) = match (args.from, args.to) {
        (Some(f), Some(t)) => (f, t),
        (f, t) => {
            let (lo, hi) = natural_range(system);
            (f.unwrap_or(lo), t.unwrap_or(hi))
        }
    };
    let grid = Grid {
        from_hz: from,
        to_hz: to,
        points: args.points,
        logarithmic: !args.linear,
    };
    grid.validate().map_err(|e| Failure {
        code: EXIT_USAGE,
        message: format!("error: {e}\n  = help: e.g. --from 0.1 --to 100 --points 500"),
    })?;
    // A name (a coordinate, its rate or acceleration: unknown names are listed there), or a
    // quantity such as force(NAME), read against the model's equations.
    let mut solver = FrfSolver::for_output(system, model, eq, &args.input, &args.output).map_err(
        |e| match e {
            sulky_modal::ModalError::Quantity(e) => Failure {
                code: EXIT_USAGE,
                message: format!("error: --output {e}"),
            },
            e => Failure::error(format!("error: {e}")),
        },
    )?;
    model.components = Vec::new();
    let freq_hz = grid.frequencies();
    let mut values = Vec::with_capacity(freq_hz.len());
    for &f in &freq_hz {
        values.push(
            solver
                .response(2.0 * std::f64::consts::PI * f)
                .map_err(|e| Failure::error(format!("error: {e}")))?,
        );
    }
    Ok(FrequencyResponse {
        input: args.input.clone(),
        output: args.output.trim().to_string(),
        freq_hz,
        values,
    })
}

/// 10^(floor(log10 f_min) − 1) to 10^(floor(log10 f_max) + 2) around the natural frequencies
/// (0.1 to 100 Hz when the model has none, or is too large to find them quickly).
fn natural_range(system: &System) -> (f64, f64) {
    let fallback = (0.1, 100.0);
    if system.len() > 500 {
        return fallback;
    }
    let Ok(a) = analyse(system, &Settings::default()) else {
        return fallback;
    };
    let freqs: Vec<f64> = a
        .modes
        .iter()
        .filter(|m| m.class != Class::RigidBody)
        .filter_map(|m| m.freq_hz())
        .filter(|&f| f > 0.0 && f.is_finite())
        .collect();
    if freqs.is_empty() {
        return fallback;
    }
    let lo = freqs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = freqs.iter().copied().fold(0.0, f64::max);
    let decade = |f: f64| 10f64.powf(f.log10().floor());
    (decade(lo) / 10.0, decade(hi) * 100.0)
}

/// CSV (`freq_hz,magnitude,phase_deg,re,im`) or JSON to stdout or the file.
fn emit(r: &FrequencyResponse, args: &FrfArgs) -> Result<(), Failure> {
    let text = match args.format {
        Format::Json => format!(
            "{}\n",
            json!({
                "input": r.input,
                "output": r.output,
                "freq_hz": r.freq_hz,
                "magnitude": r.magnitude(),
                "phase_deg": r.phase_deg(),
                "re": r.values.iter().map(|z| z.re).collect::<Vec<_>>(),
                "im": r.values.iter().map(|z| z.im).collect::<Vec<_>>(),
            })
        ),
        Format::Text | Format::Latex => r.to_csv(),
    };
    match &args.out {
        Some(path) => {
            if crate::binary::Binary::of(path).is_some() && args.format == Format::Json {
                return Err(Failure {
                    code: crate::output::EXIT_USAGE,
                    message: "error: --format json writes text, and the extension of -o names a binary format\n  = help: leave out --format (the extension chooses .npy, .npz, .mat or .parquet), or write to a .json file".into(),
                });
            }
            crate::binary::write_csv_or_binary(path, &text)?;
            eprintln!(
                "wrote {} ({} frequencies, {} Hz to {} Hz)",
                path.display(),
                r.freq_hz.len(),
                r.freq_hz.first().copied().unwrap_or(0.0),
                r.freq_hz.last().copied().unwrap_or(0.0)
            );
        }
        None => crate::out!("{text}"),
    }
    Ok(())
}
