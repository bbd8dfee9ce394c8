//! `sulky modes`: eigenvalues, frequencies, damping ratios, mode shapes, stability classes and
//! the diagnosis; and the stability verdict that `sulky check` prints.

use std::io::Write;

use sulky_modal::{Report, Settings, System};
use sulky_model::Model;

use crate::Failure;
use crate::args::{Format, ModesArgs};
use crate::model_cmd::{load, operating_point, print_warnings};

/// Exit code of a usage error (the same as clap's).
const EXIT_USAGE: u8 = 2;

/// The system of a model for modal analysis, with `--at` applied (and a note when a linear
/// model is given one).
pub(crate) fn system(model: &Model, at: &[String]) -> Result<System, Failure> {
    let at = operating_point(at)?;
    let system =
        System::from_model_at(model, &at).map_err(|e| Failure::error(format!("error: {e}")))?;
    if at != sulky_modal::OperatingPoint::Default && system.origin == sulky_modal::Origin::Linear {
        eprintln!("note: the model is linear; it needs no operating point, so --at is ignored");
    }
    Ok(system)
}

pub(crate) fn modes(args: &ModesArgs) -> Result<(), Failure> {
    if args.format == Format::Latex {
        return Err(Failure {
            code: EXIT_USAGE,
            message: "error: `sulky modes` writes text or JSON, not LaTeX\n  = help: use --format text or --format json".into(),
        });
    }
    if args.count == Some(0) {
        return Err(Failure {
            code: EXIT_USAGE,
            message: "error: --count must be at least 1".into(),
        });
    }
    crate::output::refuse_overwriting_inputs(&[("-o", args.output.as_deref())], &[&args.model])?;
    let model = load(&args.model, &args.set, crate::EXIT_ERROR)?;
    print_warnings(&model);
    let system = system(&model, &args.at)?;
    let settings = Settings {
        count: args.count.unwrap_or(Settings::default().count),
        ..Settings::default()
    };
    let mut report = Report::of_model(&model, &system, &settings)
        .map_err(|e| Failure::error(format!("error: {e}")))?;
    if args.format == Format::Json {
        // Written as it is serialised: a report of every mode of a large model is a hundred
        // megabytes of shapes, which need not be held as text.
        crate::flags::report_in_modal_flags(&mut report);
        let json = |out: &mut dyn Write| {
            report.write_json(args.count, &mut &mut *out)?;
            out.write_all(b"\n")
        };
        match &args.output {
            Some(path) => {
                let mut file = crate::output::Atomic::create(path)?;
                let mut buffered = std::io::BufWriter::with_capacity(1 << 16, &mut file);
                let written = json(&mut buffered).and_then(|()| buffered.flush());
                drop(buffered);
                written.map_err(|e| file.failed(&e))?;
                file.commit()?;
            }
            None => crate::write_stdout_with(json),
        }
        return Ok(());
    }
    let text = crate::flags::in_modal_flags(report.to_text(args.count));
    match &args.output {
        Some(path) => crate::output::write_atomic(path, text.as_bytes())?,
        None => crate::out!("{text}"),
    }
    Ok(())
}

/// The stability verdict for `sulky check`: the report of a valid model, or why there is none
/// (the equations cannot be derived, the matrices cannot be evaluated).
pub(crate) fn stability(
    model: &Model,
    eq: &mut sulky_mech::Equations,
    assembled: &sulky_mech::Assembled,
) -> Result<Report, String> {
    let system = System::from_equations(model, eq, assembled, &[]).map_err(|e| e.to_string())?;
    Report::of_model(model, &system, &Settings::default()).map_err(|e| e.to_string())
}
