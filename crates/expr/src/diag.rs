//! Diagnostics that point at characters.
//!
//! Every error the expression engine reports is a [`Diagnostic`]: a message, the byte span it is
//! about, an optional label under the caret and an optional `help:` line with the fix. Spans are
//! byte offsets into the expression's own text; a caller that embeds expressions in a larger file
//! (the YAML loader) shifts them with [`Span::offset`] and renders against the file.

use std::fmt;

/// A byte range `start..end` in the source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// Offset of the first byte.
    pub start: usize,
    /// Offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }

    /// The smallest span that covers both.
    #[must_use]
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    /// The same span moved `by` bytes to the right.
    #[must_use]
    pub fn offset(self, by: usize) -> Span {
        Span::new(self.start + by, self.end + by)
    }

    /// The text this span covers, or `""` when it does not fit `source`.
    pub fn text(self, source: &str) -> &str {
        source.get(self.start..self.end).unwrap_or("")
    }
}

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The input cannot be used.
    Error,
    /// The input is usable but probably not what was meant.
    Warning,
}

/// One problem found in an input, with where it is and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// What is wrong, in one sentence.
    pub message: String,
    /// Where it is.
    pub span: Span,
    /// A short note printed under the caret.
    pub label: Option<String>,
    /// How to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(message: impl Into<String>, span: Span) -> Self {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            span,
            label: None,
            help: None,
        }
    }

    /// A warning at `span`.
    pub fn warning(message: impl Into<String>, span: Span) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(message, span)
        }
    }

    /// The same diagnostic with a label under the caret.
    #[must_use]
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// The same diagnostic with a `help:` line.
    #[must_use]
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The same diagnostic with its span moved `by` bytes to the right.
    #[must_use]
    pub fn offset(mut self, by: usize) -> Self {
        self.span = self.span.offset(by);
        self
    }

    /// Renders the diagnostic against `source`, naming it `origin` (a file name, or `expr`):
    ///
    /// ```text
    /// error: expected an operand
    ///  --> expr:1:5
    ///   |
    /// 1 | 2 * * x
    ///   |     ^ expected an operand
    ///   = help: ...
    /// ```
    ///
    /// With no source text (a file that could not be read, or an empty one), there is nothing
    /// to point into: the message, the origin and the help.
    pub fn render(&self, source: &str, origin: &str) -> String {
        let (line, col) = line_col(source, self.span.start);
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        if source.is_empty() {
            let mut out = format!("{kind}: {}\n --> {origin}\n", self.message);
            if let Some(help) = &self.help {
                out += &format!("  = help: {help}\n");
            }
            return out;
        }
        let line_text: Vec<char> = source.lines().nth(line - 1).unwrap_or("").chars().collect();
        let number = line.to_string();
        let pad = " ".repeat(number.len());
        // The caret covers the span, clipped to the line; at least one character wide.
        let (_, end_col) = line_col(source, self.span.end.max(self.span.start));
        let same_line = line_col(source, self.span.end).0 == line;
        let last = if same_line {
            end_col
        } else {
            line_text.len() + 1
        };
        let width = last.saturating_sub(col).clamp(1, WINDOW);
        // Long lines are shown as a window around the caret, so a report stays small.
        let from = (col - 1).saturating_sub(WINDOW);
        let to = (col - 1 + width + WINDOW).min(line_text.len());
        let mut shown: String = line_text[from.min(to)..to].iter().collect();
        let mut indent = col - 1 - from;
        if from > 0 {
            shown.insert_str(0, "...");
            indent += 3;
        }
        if to < line_text.len() {
            shown.push_str("...");
        }
        let mut out = format!(
            "{kind}: {}\n{pad}--> {origin}:{line}:{col}\n{pad} |\n",
            self.message
        );
        out += &format!("{number} | {shown}\n");
        out += &format!("{pad} | {}{}", " ".repeat(indent), "^".repeat(width));
        if let Some(label) = &self.label {
            out += " ";
            out += label;
        }
        out += "\n";
        if let Some(help) = &self.help {
            out += &format!("{pad} = help: {help}\n");
        }
        out
    }
}

/// How many characters of a long source line are shown on each side of a caret.
const WINDOW: usize = 60;

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)?;
        if let Some(help) = &self.help {
            write!(f, " (help: {help})")?;
        }
        Ok(())
    }
}

/// The 1-based line and column (in characters) of byte `offset` in `source`.
pub fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let mut offset = offset;
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[line_start..].chars().count() + 1;
    (line, col)
}

/// A list of diagnostics, rendered one after another. The error type of every fallible
/// operation on text.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", summary(.0))]
pub struct Diagnostics(pub Vec<Diagnostic>);

fn summary(list: &[Diagnostic]) -> String {
    match list {
        [] => "no diagnostics".to_string(),
        [one] => one.to_string(),
        [first, rest @ ..] => format!("{first} (and {} more)", rest.len()),
    }
}

impl Diagnostics {
    /// Renders every diagnostic against `source`.
    pub fn render(&self, source: &str, origin: &str) -> String {
        self.0
            .iter()
            .map(|d| d.render(source, origin))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Whether any of them is an error (not only warnings).
    pub fn has_errors(&self) -> bool {
        self.0.iter().any(|d| d.severity == Severity::Error)
    }
}

impl From<Diagnostic> for Diagnostics {
    fn from(d: Diagnostic) -> Self {
        Diagnostics(vec![d])
    }
}

/// The closest of `candidates` to `name` by edit distance, when it is close enough to be a
/// likely typo ("did you mean ...").
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, c)| (d, c.len()))
        .map(|(_, c)| c)
}

/// Levenshtein distance between two strings, in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_characters() {
        let src = "a +\n  bé + c";
        assert_eq!(line_col(src, 0), (1, 1));
        assert_eq!(line_col(src, 6), (2, 3));
        // 'é' is two bytes: "+" after it is column 6.
        assert_eq!(line_col(src, src.find("+ c").unwrap()), (2, 6));
    }

    #[test]
    fn render_shows_line_and_caret() {
        let d = Diagnostic::error("expected an operand", Span::new(4, 5))
            .with_label("here")
            .with_help("write a number or a name");
        let text = d.render("2 * * x", "expr");
        assert_eq!(
            text,
            "error: expected an operand\n --> expr:1:5\n  |\n1 | 2 * * x\n  |     ^ here\n  = help: write a number or a name\n"
        );
    }

    #[test]
    fn suggestions_are_close_names_only() {
        assert_eq!(suggest("thetta", ["theta", "x2", "k"]), Some("theta"));
        assert_eq!(suggest("zzz", ["theta", "x2"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
