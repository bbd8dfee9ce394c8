//! The modes table and the diagnosis as text, Markdown and JSON, for `sulky modes`, `sulky
//! check` and the report of `sulky run`.

use std::borrow::Cow;

use faer::c64;
use serde_json::Value;
use sulky_model::Model;

use crate::blame::Diagnosis;
use crate::error::ModalError;
use crate::modes::{Analysis, Class, Settings};
use crate::system::{Origin, System};
use crate::words::{dominant_first, num};

mod json;

/// How many growth rates the verdict line lists before it counts the rest.
const RATES_LISTED: usize = 5;

/// Above this many coordinates, only the lowest modes are shown unless asked otherwise.
const SHOW_ALL: usize = 100;

/// How many modes are shown by default above [`SHOW_ALL`] coordinates.
const SHOW_DEFAULT: usize = 20;

/// A modal analysis with its diagnosis, ready to print.
#[derive(Clone, Debug)]
pub struct Report {
    /// The model's name.
    pub model: String,
    /// The analysis.
    pub analysis: Analysis,
    /// The findings, most serious first.
    pub diagnosis: Vec<Diagnosis>,
    /// Linear, linearised or given.
    pub origin: Origin,
    /// "SI" or "the model's own units (units: none)".
    pub units: &'static str,
}

impl Report {
    /// Analyses a system and diagnoses it, an unstable mode's energies split among
    /// [`System::components`] (or, when there are none, the matrices' links).
    pub fn new(system: &System, settings: &Settings) -> Result<Report, ModalError> {
        Report::analysed(system, settings, None)
    }

    /// [`Report::new`] for a system made from `model`: an unstable mode's energies are split
    /// among the model's components. Their shares cost a second derivation, component by
    /// component, so they are computed only when a mode is unstable.
    pub fn of_model(
        model: &Model,
        system: &System,
        settings: &Settings,
    ) -> Result<Report, ModalError> {
        Report::analysed(system, settings, Some(model))
    }

    fn analysed(
        system: &System,
        settings: &Settings,
        model: Option<&Model>,
    ) -> Result<Report, ModalError> {
        // The dense matrices built once for both (none above the dense limit).
        let dense = (system.len() <= settings.dense_limit).then(|| system.dense());
        let analysis = crate::modes::analyse_given(system, settings, dense.as_ref())?;
        let shares = match model {
            Some(model)
                if system.components.is_empty()
                    && analysis.of_class(Class::Unstable).next().is_some() =>
            {
                Cow::Owned(system.component_shares(model)?)
            }
            _ => Cow::Borrowed(system.components.as_slice()),
        };
        let diagnosis = crate::blame::diagnose_given(system, &analysis, dense.as_ref(), &shares);
        Ok(Report {
            model: system.name.clone(),
            analysis,
            diagnosis,
            origin: system.origin.clone(),
            units: system.units_note(),
        })
    }

    /// How many modes to show: all up to 100 coordinates, else 20, or `count`.
    fn shown(&self, count: Option<usize>) -> usize {
        let total = self.analysis.modes.len();
        match count {
            Some(c) => c.min(total),
            None if self.analysis.coordinates.len() <= SHOW_ALL => total,
            None => SHOW_DEFAULT.min(total),
        }
    }

    /// One line: the verdict with the counts that matter (at most `RATES_LISTED` growth
    /// rates and the last one).
    pub fn verdict_line(&self) -> String {
        let a = &self.analysis;
        let count = |c: Class| a.of_class(c).count();
        let mut line = a.verdict().as_str().to_string();
        let unstable: Vec<String> = a
            .of_class(Class::Unstable)
            .map(|m| format!("rate {} s⁻¹", num(m.growth_rate.unwrap_or(0.0))))
            .collect();
        if !unstable.is_empty() {
            // A long chain may have thousands: the first few and the last (the order the
            // modes are listed in) keep the line readable.
            let listed = if unstable.len() > RATES_LISTED + 1 {
                format!(
                    "{}, … {} more, up to {}",
                    unstable[..RATES_LISTED].join(", "),
                    unstable.len() - RATES_LISTED - 1,
                    unstable[unstable.len() - 1]
                )
            } else {
                unstable.join(", ")
            };
            line += &format!(
                ": {} growing mode{} ({listed})",
                unstable.len(),
                if unstable.len() == 1 { "" } else { "s" },
            );
        }
        let rigid = count(Class::RigidBody);
        if rigid > 0 {
            let drifting = a.of_class(Class::RigidBody).filter(|m| m.jordan).count();
            line += &format!(
                "{} {rigid} rigid-body mode{}{}",
                if unstable.is_empty() { ":" } else { ";" },
                if rigid == 1 { "" } else { "s" },
                if drifting > 0 {
                    format!(" ({drifting} drifting freely)")
                } else {
                    String::new()
                }
            );
        }
        if matches!(self.origin, Origin::Linearised { .. }) {
            line += " (of the linearisation)";
        }
        line
    }

    /// The table rows: number, class, frequency, damping ratio, eigenvalue, coordinates.
    fn rows(&self, count: Option<usize>) -> Vec<[String; 6]> {
        let a = &self.analysis;
        a.modes
            .iter()
            .take(self.shown(count))
            .enumerate()
            .map(|(i, m)| {
                let freq = m.freq_hz().map_or("-".to_string(), num);
                let zeta = m.damping_ratio.map_or("-".to_string(), num);
                let lambda = match m.eigenvalue {
                    None => "∞".to_string(),
                    Some(l) => complex(l, m.multiplicity),
                };
                let (mut coords, total) = dominant_first(&a.coordinates, &m.shape, 4);
                if total > 4 {
                    coords.push(format!("+{}", total - 4));
                }
                [
                    (i + 1).to_string(),
                    m.class.as_str().to_string(),
                    freq,
                    zeta,
                    lambda,
                    coords.join(" "),
                ]
            })
            .collect()
    }

    fn header_lines(&self) -> Vec<String> {
        let a = &self.analysis;
        let mut lines = vec![format!(
            "{}: {} coordinates, {}; {}; numbers in {}",
            self.model,
            a.coordinates.len(),
            a.method.describe(),
            count_phrase(a),
            self.units
        )];
        if let Origin::Linearised { at, chosen, .. } = &self.origin {
            let point: Vec<String> = at
                .iter()
                .map(|(c, q, v)| format!("{c} = {}, {c}' = {}", num(*q), num(*v)))
                .collect();
            let which = match chosen {
                sulky_mech::Chosen::Equilibrium => "the static equilibrium ",
                sulky_mech::Chosen::NoEquilibrium(_) => {
                    "the initial state (no static equilibrium) "
                }
                sulky_mech::Chosen::Given => "",
            };
            lines.push(format!(
                "linearised about {which}{} (the model is nonlinear)",
                point.join(", ")
            ));
        }
        lines.push(format!("stability: {}", self.verdict_line()));
        lines
    }

    /// The table and the diagnosis as plain text, `count` modes (all up to 100 coordinates, 20
    /// above when `None`).
    pub fn to_text(&self, count: Option<usize>) -> String {
        let mut out = self.header_lines().join("\n") + "\n\n";
        let head = [
            "#",
            "class",
            "freq [Hz]",
            "zeta",
            "eigenvalue [1/s]",
            "coordinates",
        ];
        let rows = self.rows(count);
        let mut width = head.map(|h| h.chars().count());
        for r in &rows {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| -> String {
            let mut s = String::new();
            for (i, c) in cells.iter().enumerate() {
                let pad = width[i] - c.chars().count();
                if i == 5 {
                    s += c;
                } else if i == 0 || i == 2 || i == 3 {
                    s += &format!("{}{}  ", " ".repeat(pad), c);
                } else {
                    s += &format!("{}{}  ", c, " ".repeat(pad));
                }
            }
            s.trim_end().to_string() + "\n"
        };
        out += &line(&head.map(String::from));
        for r in &rows {
            out += &line(r);
        }
        out += &self.more(count);
        for n in &self.analysis.notes {
            out += &format!("note: {n}\n");
        }
        if !self.diagnosis.is_empty() {
            out += "\nDiagnosis:\n";
            for d in &self.diagnosis {
                out += &format!("{}: {}\n", d.severity.as_str(), d.message);
            }
        }
        out
    }

    fn more(&self, count: Option<usize>) -> String {
        let total = self.analysis.modes.len();
        let shown = self.shown(count);
        if shown < total {
            format!("({shown} of {total} modes shown; `count` {total} shows all)\n")
        } else {
            String::new()
        }
    }

    /// The same as Markdown (a table and a list), for reports.
    pub fn to_markdown(&self, count: Option<usize>) -> String {
        let mut out = String::from("## Modes and stability\n\n");
        for l in self.header_lines() {
            out += &format!("{l}  \n");
        }
        out += "\n| # | class | freq [Hz] | ζ | eigenvalue [1/s] | coordinates |\n|---:|---|---:|---:|---|---|\n";
        for r in self.rows(count) {
            out += &format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                r[0],
                r[1],
                r[2],
                r[3],
                r[4],
                r[5].replace('|', "\\|")
            );
        }
        out += &self.more(count);
        for n in &self.analysis.notes {
            out += &format!("\n*Note:* {n}\n");
        }
        if !self.diagnosis.is_empty() {
            out += "\n### Diagnosis\n\n";
            for d in &self.diagnosis {
                out += &format!("- **{}**: {}\n", d.severity.as_str(), d.message);
            }
        }
        out
    }

    /// JSON: `model`, `coordinates`, `method`, `linearised_at`, `stable`, `verdict`,
    /// `partial`, `modes_total`, `eigenvalues_total`, `modes`, `eigenvalues`, `diagnosis`,
    /// `notes` (see docs/cli.md), as a value to embed in other JSON. [`Report::write_json`]
    /// writes the same text without building the value.
    pub fn to_json(&self, count: Option<usize>) -> Value {
        let order = self.name_order();
        // Invariant: the view holds strings, numbers, booleans and string-keyed maps only.
        serde_json::to_value(self.json_view(count, &order)).expect("a report is valid JSON")
    }

    /// [`Report::to_json`] written to `out` as it is serialised (the same bytes as its
    /// `to_string()`), in memory independent of the number of shape entries.
    pub fn write_json(
        &self,
        count: Option<usize>,
        out: &mut impl std::io::Write,
    ) -> std::io::Result<()> {
        let order = self.name_order();
        serde_json::to_writer(out, &self.json_view(count, &order)).map_err(std::io::Error::from)
    }
}

fn count_phrase(a: &Analysis) -> String {
    let n = a.eigenvalues.len();
    if a.partial {
        format!("the lowest {} modes", a.modes.len())
    } else {
        format!("{n} eigenvalues in {} modes", a.modes.len())
    }
}

/// λ as text; a conjugate pair as `re ± im i`.
fn complex(l: c64, multiplicity: usize) -> String {
    if l.im == 0.0 {
        if l.re == 0.0 && multiplicity > 1 {
            format!("0 (×{multiplicity})")
        } else {
            num(l.re)
        }
    } else {
        let re = if l.re == 0.0 {
            String::new()
        } else {
            num(l.re) + " "
        };
        let sign = if multiplicity > 1 {
            "±"
        } else if l.im < 0.0 {
            "-"
        } else {
            "+"
        };
        format!("{re}{sign} {}i", num(l.im.abs()))
            .trim()
            .to_string()
    }
}
