//! Text → YAML tree → validated [`Model`]: the entry points of the crate.
//!
//! This is the only file that calls the YAML library.

use std::path::Path;

use serde_saphyr::{DuplicateKeyPolicy, Spanned};
use sulky_expr::{Diagnostic, Diagnostics, Span};

use crate::model::{Model, Source};
use crate::raw::{Node, Yaml, convert, offset_of};

/// Why a model file could not be loaded: every problem found, with the file they point into.
///
/// `Display` renders every diagnostic against the file (`file:line:col`, the line, a caret and
/// the help). (Written by hand: thiserror would take a field called `source` for the cause.)
#[derive(Clone, Debug, PartialEq)]
pub struct LoadError {
    /// The file (its text is what the spans point into).
    pub source: Source,
    /// Every error found, and the warnings beside them.
    pub diagnostics: Diagnostics,
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.source.render(&self.diagnostics))
    }
}

impl std::error::Error for LoadError {}

/// How deep a document may nest (a model needs about six levels).
const MAX_DEPTH: usize = 32;

/// The most YAML values a document may hold: a 64 MiB file of one-line parameters is about
/// four million, and validation is linear in them.
const MAX_NODES: usize = 5_000_000;

/// The largest model file read by default (64 MiB): a model is a few kilobytes, and reading
/// `/dev/zero` or a mistaken multi-gigabyte file must end at once, not when memory runs out.
pub const MAX_MODEL_BYTES: u64 = 64 << 20;

/// Reads and validates the model file at `path`. `overrides` are `--set NAME=VALUE` pairs, each
/// replacing the expression of parameter `NAME` by `VALUE`. Files above [`MAX_MODEL_BYTES`]
/// are refused ([`load_file_limited`] sets another limit).
pub fn load_file(path: &Path, overrides: &[(String, String)]) -> Result<Model, LoadError> {
    load_file_limited(path, overrides, MAX_MODEL_BYTES)
}

/// [`load_file`] with a size limit of `max_bytes`.
pub fn load_file_limited(
    path: &Path,
    overrides: &[(String, String)],
    max_bytes: u64,
) -> Result<Model, LoadError> {
    let origin = path.display().to_string();
    match read_text(path, max_bytes) {
        Ok(text) => load_str(&text, &origin, overrides),
        Err(why) => Err(LoadError {
            source: Source {
                path: origin.clone(),
                text: String::new(),
            },
            diagnostics: Diagnostic::error(why.message, Span::default())
                .with_help(why.help)
                .into(),
        }),
    }
}

/// The help of a file refused for its size ([`read_text`]); a caller that lets its user raise
/// the limit says how in its place.
pub const LIMIT_HELP: &str = "is it the right file? the size limit can be raised";

/// Why a file could not be read as text, and the fix.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ReadError {
    /// What went wrong, naming the file.
    pub message: String,
    /// How to fix it.
    pub help: String,
}

/// Opens the regular file at `path` for reading: a folder, a device (`/dev/zero`,
/// `/dev/urandom`), a pipe or a socket is refused before anything is read. Returns the file
/// and its size.
pub fn open_regular(path: &Path) -> Result<(std::fs::File, u64), ReadError> {
    let shown = path.display();
    let fail = |message: String, help: &str| ReadError {
        message,
        help: help.to_string(),
    };
    let meta = std::fs::metadata(path).map_err(|e| {
        fail(
            format!("cannot read `{shown}`: {e}"),
            "check the path and that the file is readable",
        )
    })?;
    if !meta.is_file() {
        return Err(fail(
            format!(
                "`{shown}` is not a regular file ({})",
                if meta.is_dir() {
                    "a folder"
                } else {
                    "a device, pipe or socket"
                }
            ),
            "give the path of a file",
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| {
        fail(
            format!("cannot read `{shown}`: {e}"),
            "check the path and that the file is readable",
        )
    })?;
    Ok((file, meta.len()))
}

/// The UTF-8 text of the regular file at `path`, at most `max_bytes` long: what
/// [`open_regular`] refuses, or a larger file, is refused before it is read (and the read
/// stops at the limit should the file grow meanwhile).
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    use std::io::Read;
    let shown = path.display();
    let fail = |message: String, help: &str| ReadError {
        message,
        help: help.to_string(),
    };
    let too_big = |size: u64| {
        fail(
            format!(
                "`{shown}` is {:.1} MiB, above the limit of {} MiB for an input file",
                size as f64 / f64::from(1u32 << 20),
                max_bytes >> 20
            ),
            LIMIT_HELP,
        )
    };
    let (file, size) = open_regular(path)?;
    if size > max_bytes {
        return Err(too_big(size));
    }
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| {
            fail(
                format!("cannot read `{shown}`: {e}"),
                "check that the file is readable",
            )
        })?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        fail(
            format!(
                "`{shown}` is not UTF-8 text (byte {} is not valid)",
                e.utf8_error().valid_up_to()
            ),
            "a model file is YAML text; save it as UTF-8",
        )
    })
}

/// Validates the model in `text`; `origin` names it in diagnostics (a path, or `<embedded>`).
/// See [`load_file`] for `overrides`.
pub fn load_str(
    text: &str,
    origin: &str,
    overrides: &[(String, String)],
) -> Result<Model, LoadError> {
    let source = Source {
        path: origin.to_string(),
        text: text.to_string(),
    };
    let tree = match parse_yaml(text) {
        Ok(tree) => tree,
        Err(d) => {
            return Err(LoadError {
                source,
                diagnostics: Diagnostics(d),
            });
        }
    };
    let (model, mut diagnostics) = crate::validate::validate(&source, &tree, overrides);
    match model {
        Some(model) if !diagnostics.iter().any(is_error) => Ok(model),
        _ => {
            diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
            Err(LoadError {
                source,
                diagnostics: Diagnostics(diagnostics),
            })
        }
    }
}

fn is_error(d: &Diagnostic) -> bool {
    d.severity == sulky_expr::Severity::Error
}

/// Reads `text` as YAML into a tree with spans.
pub(crate) fn parse_yaml(text: &str) -> Result<Yaml, Vec<Diagnostic>> {
    if text.trim().is_empty() {
        return Err(vec![
            Diagnostic::error("the model file is empty", Span::new(0, 0))
                .with_help("a model starts with `sulky: 1`"),
        ]);
    }
    let options = serde_saphyr::options! {
        budget: serde_saphyr::budget! { max_depth: MAX_DEPTH, max_nodes: MAX_NODES },
        duplicate_keys: DuplicateKeyPolicy::PassThrough,
    };
    let root = match serde_saphyr::from_str_with_options::<Spanned<Node>>(text, options) {
        Ok(root) => convert(text, root),
        Err(e) => return Err(vec![yaml_error(text, &e)]),
    };
    let tags: Vec<Diagnostic> = crate::raw::tags(text, &root)
        .into_iter()
        .map(|span| {
            Diagnostic::error(
                format!("the YAML tag `{}` has no meaning in a sulky model", span.text(text)),
                span,
            )
            .with_label("a tag")
            .with_help("remove it: values are plain numbers, texts and expressions, and their meaning comes from their key")
        })
        .collect();
    if tags.is_empty() { Ok(root) } else { Err(tags) }
}

/// A YAML syntax error as a diagnostic, with a hint for the common traps.
fn yaml_error(text: &str, e: &serde_saphyr::Error) -> Diagnostic {
    let mut message = e.without_snippet().to_string();
    if let Some(i) = message.rfind(" at line ") {
        message.truncate(i);
    }
    // A reader limit, in the user's terms (the library says `budget breached: Nodes {..}`).
    let limit = message
        .strip_prefix("budget breached: ")
        .map(|breach| match breach.split([' ', '{']).next().unwrap_or("") {
            "Nodes" | "Events" | "ScalarBytes" | "TotalScalarBytes" if text.contains('*') => (
                            "the file's YAML aliases (`*a`) expand to more than 5 million values (keys, values and list items)".to_string(),
                "write the values out, or use families and `for:` loops; an alias to a long list, used many times, multiplies its size",
            ),
            "Nodes" | "Events" | "ScalarBytes" | "TotalScalarBytes" => (
                            "the file holds more than 5 million YAML values (keys, values and list items), more than a model needs".to_string(),
                "describe repeated parts with families (`x: {count: 1000}`) and `for:` loops instead of listing them",
            ),
            "Depth" => (
                format!("the file nests more than {MAX_DEPTH} levels deep (a model needs about six)"),
                "check the indentation and the brackets",
            ),
            "Aliases" | "Anchors" | "RecordedAnchorEvents" | "RecordedAnchorBytes" | "MergeKeys" => (
                "the file's YAML anchors and aliases (`&a`, `*a`) expand beyond what the reader allows".to_string(),
                "write the values out, or use `for:` loops; an alias that refers to a long list many times multiplies its size",
            ),
            _ => (
                "the file exceeds one of the YAML reader's limits".to_string(),
                "is it the right file? A model is a short YAML file",
            ),
        });
    if let Some((what, help)) = limit {
        let span = e
            .location()
            .filter(|l| l.line() > 0)
            .map(|l| {
                let o = offset_of(text, l.line() as usize, l.column() as usize);
                Span::new(o, o)
            })
            .unwrap_or_default();
        return Diagnostic::error(what, span)
            .with_label("the limit was reached here")
            .with_help(help);
    }
    let span = match e.location() {
        Some(l) if l.line() > 0 => match (l.span().byte_offset(), l.span().byte_len()) {
            (Some(o), n) => {
                let o = usize::try_from(o).unwrap_or(0).min(text.len());
                let n = n.and_then(|n| usize::try_from(n).ok()).unwrap_or(0);
                Span::new(o, (o + n).min(text.len()))
            }
            (None, _) => {
                let o = offset_of(text, l.line() as usize, l.column() as usize);
                Span::new(o, o)
            }
        },
        _ => Span::new(0, 0),
    };
    let line_start = text[..span.start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[span.start..]
        .find('\n')
        .map_or(text.len(), |i| span.start + i);
    let line = &text[line_start..line_end];
    let help = if (line.contains('{') || message.contains("flow")) && line.contains('[') {
        "inside `{...}` or `[...]` a `[` starts a YAML list: quote the expression \
         (`{value: \"14 [in]\"}`, `[0, \"1 [N]\"]`) or write it in block style, one key per line"
    } else if line.contains('\t') {
        "YAML indentation uses spaces, not tabs"
    } else {
        "check the indentation and the `key: value` layout of this line; quote values that \
         contain `: `, `#`, `{` or `[`"
    };
    Diagnostic::error(format!("the file is not valid YAML: {message}"), span)
        .with_label("YAML could not read this")
        .with_help(help)
}
