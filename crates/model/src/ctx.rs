//! The validator's working state: the file, the diagnostics collected so far, and helpers that
//! read the YAML tree (maps, keys, scalars, expressions) reporting every problem they meet.

use sulky_expr::{Diagnostic, Severity, Span};

use crate::model::{Expression, UnitSystem};
use crate::raw::{Kind, Yaml};

/// The validator's state, threaded through every check.
pub(crate) struct Ctx<'a> {
    /// The file's text.
    pub src: &'a str,
    /// Every diagnostic so far (errors and warnings).
    pub diags: Vec<Diagnostic>,
    /// `units:`.
    pub units: UnitSystem,
    /// Every name read by an expression outside `parameters:` (components, energies,
    /// equations, inputs, initial values and rates, loop bounds, settings), including those
    /// evaluated away at load: what makes a parameter used.
    pub read: std::collections::HashSet<String>,
    /// The folder that tables' paths are relative to (the model file's); `None` for the
    /// working directory.
    pub base: Option<std::path::PathBuf>,
}

/// The entries of a YAML map that passed the shape checks: known keys, no duplicates.
pub(crate) struct Fields<'y> {
    /// The map node itself.
    pub node: &'y Yaml,
    /// `(key, key node, value)` in document order.
    pub entries: Vec<(String, &'y Yaml, &'y Yaml)>,
    /// Where each key is in `entries` (a `parameters:` map may hold 100,000 of them).
    index: std::collections::HashMap<String, usize>,
}

impl<'y> Fields<'y> {
    /// A map with no entries.
    pub fn empty(node: &'y Yaml) -> Self {
        Fields {
            node,
            entries: Vec::new(),
            index: std::collections::HashMap::new(),
        }
    }

    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&'y Yaml> {
        self.index.get(key).map(|&i| self.entries[i].2)
    }

    /// The key node of `key`, if present.
    pub fn key(&self, key: &str) -> Option<&'y Yaml> {
        self.index.get(key).map(|&i| self.entries[i].1)
    }
}

/// `parent.key`, or `key` at the top level.
pub(crate) fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// `d` with the YAML path added to its label (so every diagnostic names where it is) and a help
/// line when it has none.
pub(crate) fn at_path(mut d: Diagnostic, path: &str, help: &str) -> Diagnostic {
    let place = if path.is_empty() {
        "at the top level".to_string()
    } else {
        format!("in `{path}`")
    };
    d.label = Some(match d.label.take() {
        Some(l) if !l.contains(&place) => format!("{l} ({place})"),
        Some(l) => l,
        None => place,
    });
    if d.help.is_none() {
        d.help = Some(help.to_string());
    }
    d
}

impl<'a> Ctx<'a> {
    /// Records an error or warning.
    pub fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// An error at `span` about `path`.
    pub fn error(&mut self, span: Span, path: &str, message: impl Into<String>, help: &str) {
        self.push(at_path(Diagnostic::error(message, span), path, help));
    }

    /// A warning at `span` about `path`.
    pub fn warning(&mut self, span: Span, path: &str, message: impl Into<String>, help: &str) {
        self.push(at_path(Diagnostic::warning(message, span), path, help));
    }

    /// Folds the warnings recorded since `first_end` into the ones the first member of a loop
    /// gave (recorded from `start` to `first_end`) where they are at the same place: every
    /// member of `for: i in 1..N` with `stiffness: -k` warns at the same `-k`, and one warning
    /// that counts the others says it once.
    pub fn fold_repeated_warnings(&mut self, start: usize, first_end: usize, family: &str) {
        let mut repeats = vec![0usize; first_end - start];
        let later = self.diags.split_off(first_end);
        for d in later {
            let same = (d.severity == Severity::Warning)
                .then(|| {
                    self.diags[start..first_end].iter().position(|f| {
                        f.severity == Severity::Warning && f.span == d.span && f.label == d.label
                    })
                })
                .flatten();
            match same {
                Some(i) => repeats[i] += 1,
                None => self.diags.push(d),
            }
        }
        for (d, n) in self.diags[start..first_end].iter_mut().zip(repeats) {
            if n > 0 {
                d.message += &format!(
                    " (and in {n} more member{} of `{family}`)",
                    if n == 1 { "" } else { "s" }
                );
            }
        }
    }

    /// How many errors (not warnings) have been recorded.
    pub fn error_count(&self) -> usize {
        self.diags
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
    }

    /// The entries of the map `node` at `path`, each key once (a repeated key is reported at
    /// its second use). A null node is an empty map; anything else is reported.
    pub fn entries<'y>(&mut self, node: &'y Yaml, path: &str) -> Option<Fields<'y>> {
        let list = match &node.kind {
            Kind::Map(list) => list,
            Kind::Null => return Some(Fields::empty(node)),
            _ => {
                self.error(
                    node.span,
                    path,
                    format!(
                        "{} must be a map of `key: value` entries, found {}",
                        place(path),
                        node.describe()
                    ),
                    "write one `key: value` per line, indented under the key",
                );
                return None;
            }
        };
        let mut entries: Vec<(String, &Yaml, &Yaml)> = Vec::new();
        let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        for (key, value) in list {
            if !key.is_scalar() {
                self.error(
                    key.span,
                    path,
                    format!(
                        "a key in {} must be a name, found {}",
                        place(path),
                        key.describe()
                    ),
                    "keys are plain names such as `k` or `theta`",
                );
                continue;
            }
            let name = key.text.trim().to_string();
            if let Some(first) = index.get(&name).map(|&i| entries[i].1) {
                let (line, _) = sulky_expr::diag::line_col(self.src, first.span.start);
                self.error(
                    key.span,
                    &join(path, &name),
                    format!(
                        "duplicate key `{name}` in {} (first given on line {line})",
                        place(path)
                    ),
                    "each key may appear once in a map: remove or rename one of them",
                );
                continue;
            }
            index.insert(name.clone(), entries.len());
            entries.push((name, key, value));
        }
        Some(Fields {
            node,
            entries,
            index,
        })
    }

    /// [`Ctx::entries`] for a map with a fixed set of keys: unknown keys are reported with a
    /// "did you mean", and each of `required` that is missing is reported at the map.
    pub fn fields<'y>(
        &mut self,
        node: &'y Yaml,
        path: &str,
        allowed: &[&str],
        required: &[&str],
    ) -> Option<Fields<'y>> {
        let mut fields = self.entries(node, path)?;
        let mut unknown = Vec::new();
        for (i, (name, key, _)) in fields.entries.iter().enumerate() {
            if !allowed.contains(&name.as_str()) {
                let help = match did_you_mean(name, allowed.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("the keys allowed here are {}", list(allowed)),
                };
                self.error(
                    key.span,
                    &join(path, name),
                    format!("unknown key `{name}` in {}", place(path)),
                    &help,
                );
                unknown.push(i);
            }
        }
        if !unknown.is_empty() {
            for i in unknown.into_iter().rev() {
                fields.entries.remove(i);
            }
            fields.index = fields
                .entries
                .iter()
                .enumerate()
                .map(|(i, e)| (e.0.clone(), i))
                .collect();
        }
        for r in required {
            if fields.get(r).is_none() {
                let span = start_span(node);
                self.error(
                    span,
                    path,
                    format!("{} is missing the key `{r}`", place(path)),
                    &format!("add `{r}: ...` to {}", place(path)),
                );
            }
        }
        Some(fields)
    }

    /// The items of the list `node` at `path` (null is the empty list).
    pub fn seq<'y>(&mut self, node: &'y Yaml, path: &str, what: &str) -> Option<&'y [Yaml]> {
        match &node.kind {
            Kind::Seq(items) => Some(items),
            Kind::Null => Some(&[]),
            _ => {
                self.error(
                    node.span,
                    path,
                    format!("`{path}` must be a list, found {}", node.describe()),
                    &format!("write a list: `[a, b]`, or one `- item` per line ({what})"),
                );
                None
            }
        }
    }

    /// The text of a scalar node at `path` (a name, a unit, a version).
    pub fn text<'y>(&mut self, node: &'y Yaml, path: &str, what: &str) -> Option<&'y str> {
        if node.is_scalar() {
            Some(node.text.trim())
        } else {
            self.error(
                node.span,
                path,
                format!("`{path}` must be {what}, found {}", node.describe()),
                &format!("write {what} after the colon"),
            );
            None
        }
    }

    /// The expression in the scalar `node` at `path`, parsed. Parse errors are shifted to
    /// point into the file; under `units: none` a quantity literal is an error.
    pub fn expr(&mut self, node: &Yaml, path: &str) -> Option<Expression> {
        // YAML 1.1 reads `y`, `n`, `on` and `off` as booleans: as expressions they are names.
        if !node.is_scalar() || node.text.trim().is_empty() {
            let found = if node.is_scalar() {
                "an empty text"
            } else {
                node.describe()
            };
            self.error(
                node.span,
                path,
                format!("`{path}` must be an expression, found {found}"),
                "write a number or an expression such as `1/2*k` (quote it if YAML reads it as something else)",
            );
            return None;
        }
        self.expr_text(&node.text, node.text_offset, path)
    }

    /// Parses `text` found at byte `offset` of the file as the expression at `path`.
    pub fn expr_text(&mut self, text: &str, offset: usize, path: &str) -> Option<Expression> {
        match sulky_expr::parse(text) {
            Ok(ast) => {
                if !path.starts_with("parameters.") {
                    for (name, _) in ast.identifiers() {
                        if !self.read.contains(name) {
                            self.read.insert(name.to_string());
                        }
                    }
                }
                let e = Expression {
                    text: text.to_string(),
                    ast,
                    offset,
                    path: path.to_string(),
                };
                if self.units == UnitSystem::None {
                    let units: Vec<Span> = e.ast.units().iter().map(|u| u.span).collect();
                    if !units.is_empty() {
                        for span in units {
                            // The bracket before the unit is part of the literal.
                            let span = Span::new(span.start.saturating_sub(1), span.end + 1);
                            self.error(
                                span.offset(offset),
                                path,
                                "units: none takes plain numbers, not quantities with units",
                                "remove the unit and write the number as used, or set `units: si`",
                            );
                        }
                        return None;
                    }
                }
                Some(e)
            }
            Err(errs) => {
                for d in errs.0 {
                    self.push(at_path(d.offset(offset), path, "fix the expression syntax"));
                }
                None
            }
        }
    }
}

/// A zero-width span at the start of a node (where "missing key" errors point).
pub(crate) fn start_span(node: &Yaml) -> Span {
    Span::new(node.span.start, node.span.start)
}

/// `a`, `b` and `c` as "`a`, `b`, `c`".
pub(crate) fn list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The candidate `name` is most likely a typo of: the closest by edit distance (see
/// [`sulky_expr::diag::suggest`]), or one that differs by two swapped neighbours (`valeu`).
pub(crate) fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str> + Clone,
) -> Option<&'a str> {
    sulky_expr::diag::suggest(name, candidates.clone()).or_else(|| {
        let a: Vec<char> = name.chars().collect();
        candidates.into_iter().find(|c| {
            let b: Vec<char> = c.chars().collect();
            if a.len() != b.len() {
                return false;
            }
            let diff: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
            matches!(diff.as_slice(), [i, j] if *j == i + 1 && a[*i] == b[*j] && a[*j] == b[*i])
        })
    })
}

/// How a message names the place `path`: `` `components[2]` ``, or "the file" at the top.
pub(crate) fn place(path: &str) -> String {
    if path.is_empty() {
        "the file".to_string()
    } else {
        format!("`{path}`")
    }
}
