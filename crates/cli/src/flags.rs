//! Library messages name a setting by the field a program sets (`` `dt` ``, `` `max_steps` ``);
//! on the command line the same setting is a flag (`--dt`, `--max-steps`). [`in_flags`]
//! rewrites one into the other in the messages of the solver and the studies, at the places
//! the command line prints them (not in messages about the model, whose own names may
//! coincide with a setting's).

/// Each setting as library messages write it, and its flag.
const SETTINGS: [(&str, &str); 9] = [
    ("`dt`", "--dt"),
    ("`method`", "--method"),
    ("`max_steps`", "--max-steps"),
    ("`t_end`", "--t-end"),
    ("`output_step`", "--output-step"),
    ("`settle`", "--settle"),
    ("`grid`", "--grid"),
    ("`starts`", "--starts"),
    ("`max_evaluations`", "--max-evaluations"),
];

/// How the modal analysis and the operating point name their settings, whole phrases (a lone
/// `` `at` `` or `` `count` `` could be a name in the model), and the flags for them.
const PHRASES: [(&str, &str); 4] = [
    ("the operating point `equilibrium`", "--at equilibrium"),
    ("one chosen with `at`", "one chosen with --at"),
    ("modes shown; `count` ", "modes shown; --count "),
    (
        "a linear one, `logarithmic` false, may start at 0",
        "use --linear for 0",
    ),
];

/// `text` (a modal report, a diagnosis, a modal or equilibrium error) with the settings of the
/// analysis named as flags; names of the model are left alone. A `String` given by value is
/// kept, not copied, when it names no setting (a report's JSON can be large).
pub(crate) fn in_modal_flags(text: impl Into<String>) -> String {
    let mut out = text.into();
    for (phrase, flag) in PHRASES {
        if out.contains(phrase) {
            out = out.replace(phrase, flag);
        }
    }
    out
}

/// The report's own sentences (the diagnosis, the analysis's notes, why there is no
/// equilibrium) with the analysis's settings named as flags, so that its JSON can be written
/// as it is serialised rather than rewritten as one text; the model's names, which could
/// coincide with a phrase, are left alone.
pub(crate) fn report_in_modal_flags(report: &mut sulky_modal::Report) {
    let rewrite = |text: &mut String| *text = in_modal_flags(std::mem::take(text));
    report
        .diagnosis
        .iter_mut()
        .for_each(|d| rewrite(&mut d.message));
    report.analysis.notes.iter_mut().for_each(rewrite);
    if let sulky_modal::Origin::Linearised {
        chosen: sulky_modal::Chosen::NoEquilibrium(why),
        ..
    } = &mut report.origin
    {
        rewrite(why);
    }
}

/// `message` with every setting named as its flag.
pub(crate) fn in_flags(message: &str) -> String {
    let mut out = in_modal_flags(message);
    for (field, flag) in SETTINGS {
        if out.contains(field) {
            out = out.replace(field, flag);
        }
    }
    out
}

/// A metric that cannot be read or an evaluator that cannot be set up, the metric named by the
/// flag that gave it (`--metric`, or `--minimize` for an objective), with its settings as
/// flags.
pub(crate) fn setup(e: &sulky_study::SetupError, flag: &str) -> String {
    match e {
        sulky_study::SetupError::Metric { metric, reason } => {
            in_flags(&format!("{flag} '{metric}': {reason}"))
        }
        other => in_flags(&other.to_string()),
    }
}

/// How active optimisation's messages name its settings, and the flags for them.
const ACTIVE: [(&str, &str); 7] = [
    (
        "`parametrisation` piecewise-linear",
        "--parametrise piecewise-linear",
    ),
    ("`parametrisation` harmonic", "--parametrise harmonic"),
    ("`frequency` W", "--frequency W"),
    ("`pieces`", "--pieces"),
    ("with `t_end`", "with --t-end"),
    (
        "and write M, C, K there as",
        "(`sulky eom MODEL --at COORDINATE=VALUE` prints M, C, K there) and write those as",
    ),
    (
        "tune its passive parameters instead",
        "tune passive parameters with `sulky optimize --vary`",
    ),
];

/// An active optimisation's error, led by the flag that gave the part at fault.
pub(crate) fn active(e: &sulky_study::ActiveError) -> String {
    use sulky_study::active::About;
    let about = match &e.about {
        About::Objective(t) if t.is_empty() => "--minimize".to_string(),
        About::Objective(t) => format!("--minimize '{t}'"),
        About::Limit(t) => format!("--limit '{t}'"),
        About::Actuator(n) => format!("--actuator {n}"),
        About::Excitation(n) => format!("--excitation {n}"),
        About::Frequency => "--frequency".into(),
        About::Parametrisation(p) => format!("--parametrise {p}"),
        About::Pieces => "--pieces".into(),
        About::TEnd => "--t-end".into(),
        About::OutputStep => "--output-step".into(),
        About::Settle => "--settle".into(),
        other => other.to_string(),
    };
    let mut message = e.message.clone();
    for (phrase, flag) in ACTIVE {
        message = message.replace(phrase, flag);
    }
    format!("{about}: {}", in_flags(&message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_become_flags_and_other_words_stay() {
        let e = sulky_ode::SolveError::TooManySteps {
            t: 1.0,
            h: 1e-3,
            steps: 10,
        };
        let text = in_flags(&e.to_string());
        assert!(text.contains("raise --max-steps or loosen"), "{text}");
        assert!(!text.contains('`'), "{text}");
        assert_eq!(
            in_flags("rk4 is a fixed-step method: give `dt`"),
            "rk4 is a fixed-step method: give --dt"
        );
        let e = sulky_study::SetupError::Metric {
            metric: "rms_wk(x)".into(),
            reason: "give `output_step`".into(),
        };
        assert_eq!(
            setup(&e, "--minimize"),
            "--minimize 'rms_wk(x)': give --output-step"
        );
        let e = sulky_study::ActiveError {
            about: sulky_study::active::About::Parametrisation("harmonic"),
            message: "no sinusoid: give `frequency` W, or use `parametrisation` piecewise-linear with `t_end`".into(),
        };
        assert_eq!(
            active(&e),
            "--parametrise harmonic: no sinusoid: give --frequency W, or use --parametrise piecewise-linear with --t-end"
        );
        // Names that merely contain a setting's name are not settings.
        assert_eq!(in_flags("`dt2` and `methods`"), "`dt2` and `methods`");
    }
}
