//! Tabulated inputs: `inputs: {x1: {table: arm.csv, column: x, unit: ft}}`.
//!
//! An input given as a map reads a column of a recording (CSV or a workbook, read by
//! sulky-signal with its located errors) and interpolates it ([`sulky_expr::Table`]):
//!
//! - `unit: U`: the column holds the input itself, in `U` (any unit: `m`, `ft`, `N`); the
//!   input has U's dimension.
//! - `scale: g` (or `m/s^2`, `ft/s^2`, a factor to m/s²) with `band: LOW..HIGH` (Hz): the
//!   column is an acceleration, integrated twice in the frequency domain inside the band
//!   (sulky-signal's drift-controlled integration, resampled first if uneven) into a
//!   displacement in metres.
//!
//! `time:` names the time column (seconds; by default `t`, `time` or `time_s`, else the first
//! column), `sheet:` a workbook's sheet, `interpolate:` `cubic` (the default) or `linear`.
//!
//! With `of: EXPR` the table is a function of the motion instead of time: a road profile
//! `{table: road.csv, of: xw, argument: distance, column: height, unit: m}` is the height
//! under a wheel at xw. `argument:` names the column of the argument (in the SI unit of
//! `of`; by default the first column); EXPR may use coordinates, parameters and t but no
//! input. Such an input is substituted into the equations where it appears (its rates by the
//! chain rule), so it acts through the coordinates as a profile does.
//! The file is found relative to the model file's folder (the working directory for a model
//! given as text).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use sulky_expr::{Interpolation, Table};
use sulky_units::Dim;

use crate::ctx::{Ctx, join};
use crate::model::{Expression, TabulatedInput, UnitSystem};
use crate::names::{Allowed, Sym, Symbols};
use crate::raw::Yaml;

/// The keys of a tabulated input.
pub(crate) const TABLE_KEYS: [&str; 10] = [
    "table",
    "of",
    "argument",
    "time",
    "column",
    "sheet",
    "unit",
    "scale",
    "band",
    "interpolate",
];

/// The folder that a model's table paths are relative to: the model file's, when the model
/// came from a file.
pub(crate) fn base_folder(origin: &str) -> Option<PathBuf> {
    let path = Path::new(origin);
    path.is_file()
        .then(|| path.parent().map(Path::to_path_buf))
        .flatten()
}

/// Reads the tabulated input `name` from its map `node`; errors are reported in `cx`.
pub(crate) fn tabulated(
    cx: &mut Ctx,
    node: &Yaml,
    name: &str,
    path: &str,
    syms: &Symbols,
) -> Option<(TabulatedInput, Dim)> {
    let fields = cx.fields(node, path, &TABLE_KEYS, &["table", "column"])?;
    let of = match fields.get("of") {
        None => None,
        Some(n) => Some(argument(cx, &fields, n, path, syms)?),
    };
    if of.is_none()
        && let Some(n) = fields.get("argument")
    {
        cx.error(
            n.span,
            &join(path, "argument"),
            "`argument:` belongs to a table of the motion (`of:`)",
            "add `of: EXPR` (the coordinate the table is a function of, such as a wheel's x), or name the time column with `time:`",
        );
        return None;
    }
    let text = |cx: &mut Ctx, key: &str, what: &str| {
        let n = fields.get(key)?;
        cx.text(n, &join(path, key), what)
            .map(|_| (n.value.trim().to_string(), n.span))
    };
    let (file, file_span) = text(cx, "table", "the path of a CSV file or a workbook")?;
    let (column, column_span) = text(cx, "column", "a column's name or 0-based position")?;
    let time = if of.is_some() {
        text(cx, "argument", "a column's name or 0-based position")
    } else {
        text(cx, "time", "a column's name or 0-based position")
    };
    let sheet = text(cx, "sheet", "a sheet's name");
    let interpolation = match text(cx, "interpolate", "`cubic` or `linear`") {
        None => Interpolation::Cubic,
        Some((word, span)) => match Interpolation::from_name(&word) {
            Some(i) => i,
            None => {
                cx.error(
                    span,
                    &join(path, "interpolate"),
                    format!("unknown interpolation `{word}`"),
                    "write `cubic` (C², the default) or `linear`",
                );
                return None;
            }
        },
    };
    let quantity = quantity(cx, &fields, path)?;

    let located = match cx.base.as_deref() {
        Some(base) if Path::new(&file).is_relative() => base.join(&file),
        _ => PathBuf::from(&file),
    };
    let options = sulky_signal::ReadOptions {
        time: time
            .as_ref()
            .map(|(t, _)| t.parse().unwrap_or_else(|e| match e {})),
        columns: vec![column.parse().unwrap_or_else(|e| match e {})],
        sheet: sheet.map(|(s, _)| s),
        min_samples: Some(1),
    };
    let recording = match sulky_signal::read(&located, &options) {
        Ok(r) => r,
        Err(e) => {
            use sulky_signal::SignalError as E;
            // A missing column is pointed at where it is named; anything else at the file.
            let (span, key) = match &e {
                E::UnknownColumn { column: c, .. }
                    if time.as_ref().is_some_and(|(t, _)| t == c) =>
                {
                    let key = if of.is_some() { "argument" } else { "time" };
                    (time.as_ref().map_or(column_span, |(_, s)| *s), key)
                }
                E::ColumnIndex { .. } | E::UnknownColumn { .. } => (column_span, "column"),
                _ => (file_span, "table"),
            };
            // The reader's message may carry its own help (the columns there are).
            let text = e.to_string();
            let (message, help) = match text.split_once("\n  = help: ") {
                Some((m, h)) => (m.to_string(), h.to_string()),
                None => (
                    text,
                    "the table is found relative to the model file's folder; its time column is in seconds and increases".to_string(),
                ),
            };
            cx.error(
                span,
                &join(path, key),
                format!("input `{name}`: {message}"),
                &help,
            );
            return None;
        }
    };
    let values = &recording.channels[0].values;
    let integrated = matches!(quantity, Quantity::Acceleration { .. });
    let (times, values, unit_text, dim) = match quantity {
        Quantity::Direct { factor, dim, unit } => (
            recording.time_s.clone(),
            values.iter().map(|v| v * factor).collect::<Vec<f64>>(),
            unit,
            dim,
        ),
        Quantity::Acceleration { scale, band } => {
            let k = scale.factor();
            let a: Vec<f64> = values.iter().map(|v| v * k).collect();
            let method = sulky_signal::Integration::FrequencyDomain {
                low_hz: band.0,
                high_hz: band.1,
            };
            match sulky_signal::integrate(&recording.time_s, &a, &method) {
                Ok(done) => (
                    done.time_s,
                    done.displacement,
                    "m".to_string(),
                    if cx.units == UnitSystem::None {
                        Dim::DIMENSIONLESS
                    } else {
                        Dim::LENGTH
                    },
                ),
                Err(e) => {
                    cx.error(
                        fields.get("band").map_or(file_span, |n| n.span),
                        &join(path, "band"),
                        format!("input `{name}`: {e}"),
                        "choose a band around the motion's frequencies, such as `band: 1..20`",
                    );
                    return None;
                }
            }
        }
    };
    let table = match Table::new(&format!("{name}_table"), &times, &values, interpolation) {
        Ok(t) => t,
        Err(e) => {
            cx.error(
                file_span,
                &join(path, "table"),
                format!("input `{name}` from `{file}`: {e}"),
                "give at least four samples for `cubic` (two for `linear`)",
            );
            return None;
        }
    };
    let (start, _) = table.range();
    if start > 0.0 && of.is_none() {
        cx.warning(
            file_span,
            &join(path, "table"),
            format!(
                "input `{name}`: the table starts at t = {} s, so it has no value at t = 0",
                sulky_expr::shortest(start)
            ),
            "a simulation starts at t = 0: subtract the first time from the time column",
        );
    }
    Some((
        TabulatedInput {
            table: Arc::new(table),
            of,
            file,
            column: recording.channels[0].name.clone(),
            unit: unit_text,
            integrated,
            span: node.span,
        },
        dim,
    ))
}

/// The argument `of:` of a table of the motion: an expression of coordinates, parameters and
/// t (no input: a profile is substituted into the equations, and inputs into it would chain),
/// with the column holding the value itself (`unit:`), not an acceleration.
fn argument(
    cx: &mut Ctx,
    fields: &crate::ctx::Fields,
    node: &Yaml,
    path: &str,
    syms: &Symbols,
) -> Option<Expression> {
    let of_path = join(path, "of");
    for key in ["time", "scale", "band"] {
        if let Some(n) = fields.get(key) {
            let help = if key == "time" {
                "name the argument's column with `argument:`"
            } else {
                "give the column's unit with `unit:`: a profile is read as it is, not integrated"
            };
            cx.error(
                n.span,
                &join(path, key),
                format!("`{key}:` does not apply to a table of the motion (`of:`)"),
                help,
            );
            return None;
        }
    }
    let e = cx.expr(node, &of_path)?;
    if !cx.check_names(&e, syms, Allowed::Model, &[]) {
        return None;
    }
    let mut input = None;
    e.ast.walk(&mut |n| {
        if let sulky_expr::AstKind::Ident { name, .. } = &n.kind
            && matches!(syms.kinds.get(name.as_str()), Some(Sym::Input))
            && input.is_none()
        {
            input = Some((name.clone(), n.span.offset(e.offset)));
        }
    });
    if let Some((name, span)) = input {
        cx.error(
            span,
            &of_path,
            format!("the argument of a table of the motion cannot use the input `{name}`"),
            "write it in coordinates, parameters and t (a wheel's x: `of: xw`)",
        );
        return None;
    }
    Some(e)
}

/// What the column holds.
#[derive(Clone, Debug)]
enum Quantity {
    /// The input itself: SI = value × factor.
    Direct { factor: f64, dim: Dim, unit: String },
    /// An acceleration to integrate twice within `band` (Hz).
    Acceleration {
        scale: sulky_signal::Scale,
        band: (f64, f64),
    },
}

/// `unit:`, or `scale:` with `band:`: exactly one of the two.
fn quantity(cx: &mut Ctx, fields: &crate::ctx::Fields, path: &str) -> Option<Quantity> {
    let help = "write `unit: ft` (or any unit) when the column holds the input itself, or `scale: g` with `band: 1..20` (Hz) when it is an acceleration to integrate twice";
    match (fields.get("unit"), fields.get("scale")) {
        (Some(_), Some(scale)) => {
            cx.error(
                scale.span,
                &join(path, "scale"),
                "a table takes `unit:` or `scale:`, not both",
                help,
            );
            None
        }
        (None, None) => {
            cx.error(
                fields.node.span,
                path,
                "say what the column holds: `unit:` or `scale:`",
                help,
            );
            None
        }
        (Some(unit), None) => {
            if let Some(band) = fields.get("band") {
                cx.error(
                    band.span,
                    &join(path, "band"),
                    "`band:` belongs to an acceleration column (`scale:`)",
                    "remove `band:`, or give `scale:` instead of `unit:` to integrate the column",
                );
                return None;
            }
            let (factor, dim) = crate::coords::unit(cx, Some(unit), &join(path, "unit"));
            let unit = unit.value.trim().to_string();
            Some(Quantity::Direct { factor, dim, unit })
        }
        (None, Some(scale)) => {
            let scale_path = join(path, "scale");
            let text = cx.text(scale, &scale_path, "`g`, `m/s^2`, `ft/s^2` or a factor")?;
            let scale = match text.parse::<sulky_signal::Scale>() {
                Ok(s) => s,
                Err(e) => {
                    cx.error(scale.span, &scale_path, e.to_string(), help);
                    return None;
                }
            };
            let band_path = join(path, "band");
            let Some(node) = fields.get("band") else {
                cx.error(
                    fields.node.span,
                    path,
                    "an acceleration column needs `band: LOW..HIGH` (Hz) to integrate in",
                    "choose the band of the motion: below it lie the drift and the sensor's bias, above it noise; `sulky signal FILE` reports the fundamental",
                );
                return None;
            };
            let text = cx.text(node, &band_path, "`LOW..HIGH` in Hz")?;
            match band(text) {
                Some(band) => Some(Quantity::Acceleration { scale, band }),
                None => {
                    cx.error(
                        node.span,
                        &band_path,
                        format!("`{text}` is not a band"),
                        "write `LOW..HIGH` in Hz with 0 < LOW < HIGH, such as `band: 1..20`",
                    );
                    None
                }
            }
        }
    }
}

/// `LOW..HIGH` with 0 < LOW < HIGH, finite.
fn band(text: &str) -> Option<(f64, f64)> {
    let (low, high) = text.split_once("..")?;
    let (low, high): (f64, f64) = (low.trim().parse().ok()?, high.trim().parse().ok()?);
    (low > 0.0 && high > low && high.is_finite()).then_some((low, high))
}
