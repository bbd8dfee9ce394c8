//! The YAML document as a plain tree with byte spans, before any meaning is given to it.
//!
//! serde reports only its first error, so the loader does not deserialize into the model's
//! types directly: it reads the whole document into this generic tree (every node with its
//! byte span, every scalar with the text as written) and validation walks the tree by hand,
//! collecting every problem. Nothing here leaves the crate.

use std::fmt;

use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Location, Spanned};
use sulky_expr::Span;

/// A node as serde-saphyr hands it over.
#[derive(Debug)]
pub(crate) enum Node {
    Null,
    Bool,
    Number,
    Str(String),
    Seq(Vec<Spanned<Node>>),
    Map(Vec<(Spanned<Node>, Spanned<Node>)>),
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Node;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("any YAML node")
            }
            fn visit_unit<E>(self) -> Result<Node, E> {
                Ok(Node::Null)
            }
            fn visit_none<E>(self) -> Result<Node, E> {
                Ok(Node::Null)
            }
            fn visit_bool<E>(self, _: bool) -> Result<Node, E> {
                Ok(Node::Bool)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Node, E> {
                Ok(Node::Number)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Node, E> {
                Ok(Node::Number)
            }
            fn visit_i128<E>(self, _: i128) -> Result<Node, E> {
                Ok(Node::Number)
            }
            fn visit_u128<E>(self, _: u128) -> Result<Node, E> {
                Ok(Node::Number)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Node, E> {
                Ok(Node::Number)
            }
            fn visit_str<E>(self, v: &str) -> Result<Node, E> {
                Ok(Node::Str(v.to_owned()))
            }
            fn visit_string<E>(self, v: String) -> Result<Node, E> {
                Ok(Node::Str(v))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut s: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = s.next_element()? {
                    v.push(x);
                }
                Ok(Node::Seq(v))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Node, A::Error> {
                let mut v = Vec::new();
                while let Some(kv) = m.next_entry()? {
                    v.push(kv);
                }
                Ok(Node::Map(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// What kind of YAML value a node is.
#[derive(Debug)]
pub(crate) enum Kind {
    /// `~`, `null` or nothing.
    Null,
    /// `true`, `false` (and YAML 1.1 spellings such as `yes`).
    Bool,
    /// A number.
    Number,
    /// Any other scalar.
    Str,
    /// A list.
    Seq(Vec<Yaml>),
    /// A mapping, in document order, duplicate keys kept.
    Map(Vec<(Yaml, Yaml)>),
}

/// A node of the document with its byte span and, for scalars, the text as written.
#[derive(Debug)]
pub(crate) struct Yaml {
    pub kind: Kind,
    /// Where the node is (for a quoted scalar, the quotes included).
    pub span: Span,
    /// For scalars: the text to read as an expression, and its byte offset in the file.
    pub text: String,
    pub text_offset: usize,
    /// For scalars: the value as YAML decodes it (folded, unescaped), for plain texts such as
    /// `description:`.
    pub value: String,
}

impl Yaml {
    /// The node's kind in words, for "expected a map, found a list".
    pub fn describe(&self) -> &'static str {
        match self.kind {
            Kind::Null => "nothing",
            Kind::Bool => "a true/false value",
            Kind::Number => "a number",
            Kind::Str => "a text",
            Kind::Seq(_) => "a list",
            Kind::Map(_) => "a map",
        }
    }

    /// Whether it is a scalar (a number, a text or a boolean).
    pub fn is_scalar(&self) -> bool {
        matches!(self.kind, Kind::Bool | Kind::Number | Kind::Str)
    }

    /// The span of the scalar's text in the file (inside the quotes).
    pub fn text_span(&self) -> Span {
        Span::new(self.text_offset, self.text_offset + self.text.len())
    }
}

/// The byte offset of 1-based `line` and `column` (in characters) in `src`.
pub(crate) fn offset_of(src: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line {
        match src[start..].find('\n') {
            Some(i) => start += i + 1,
            None => return src.len(),
        }
    }
    let rest = &src[start..];
    let within = rest
        .char_indices()
        .nth(column.saturating_sub(1))
        .map_or(rest.len(), |(i, _)| i);
    start + within
}

/// The byte span of `loc` in `src`.
pub(crate) fn span_of(src: &str, loc: &Location) -> Span {
    let s = loc.span();
    match (s.byte_offset(), s.byte_len()) {
        (Some(o), Some(n)) => {
            let start = usize::try_from(o).unwrap_or(src.len()).min(src.len());
            let end = usize::try_from(o + n).unwrap_or(src.len()).min(src.len());
            Span::new(start, end)
        }
        _ => {
            let o = offset_of(src, loc.line() as usize, loc.column() as usize);
            Span::new(o, o)
        }
    }
}

/// Converts serde-saphyr's tree into [`Yaml`] nodes with byte spans and scalar texts.
pub(crate) fn convert(src: &str, node: Spanned<Node>) -> Yaml {
    let span = span_of(src, &node.referenced);
    let (kind, scalar) = match node.value {
        Node::Null => (Kind::Null, None),
        Node::Bool => (Kind::Bool, None),
        Node::Number => (Kind::Number, None),
        Node::Str(s) => (Kind::Str, Some(s)),
        Node::Seq(items) => (
            Kind::Seq(items.into_iter().map(|n| convert(src, n)).collect()),
            None,
        ),
        Node::Map(entries) => (
            Kind::Map(
                entries
                    .into_iter()
                    .map(|(k, v)| (convert(src, k), convert(src, v)))
                    .collect(),
            ),
            None,
        ),
    };
    // A scalar's text is read where it is defined (an alias `*a` points at its anchor).
    let defined = span_of(src, &node.defined);
    let at = if defined.end > defined.start {
        defined
    } else {
        span
    };
    let raw = at.text(src);
    let decoded = scalar.clone();
    let (text, text_offset) = if matches!(kind, Kind::Seq(_) | Kind::Map(_) | Kind::Null) {
        (String::new(), span.start)
    } else if raw.starts_with(['"', '\'']) {
        // Quoted: the decoded value, just after the opening quote.
        (scalar.unwrap_or_else(|| raw.to_string()), at.start + 1)
    } else if raw.trim().is_empty() || raw.starts_with('*') {
        (scalar.unwrap_or_default(), at.start)
    } else {
        // Plain or block scalar: the text as written, so spans inside it are exact.
        (raw.trim_end().to_string(), at.start)
    };
    let value = match &kind {
        Kind::Str => decoded.unwrap_or_else(|| text.clone()),
        _ => text.clone(),
    };
    Yaml {
        kind,
        span,
        text,
        text_offset,
        value,
    }
}

/// The YAML tags (`!foo`, `!!str`) written on the nodes of `root`, as spans: a sulky model has
/// no use for them, and serde would drop an unknown one silently. A tag stands just before its
/// node, on the node's line (after any anchor `&a`), or alone at the end of the line above
/// (`key: !tag` over a block); a plain scalar cannot begin with `!`, so a token that does is a
/// tag.
pub(crate) fn tags(src: &str, root: &Yaml) -> Vec<Span> {
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(node) = stack.pop() {
        if let Some(span) = tag_before(src, node.span.start)
            && !out.contains(&span)
        {
            out.push(span);
        }
        match &node.kind {
            Kind::Seq(items) => stack.extend(items.iter()),
            Kind::Map(entries) => {
                for (k, v) in entries {
                    stack.push(k);
                    stack.push(v);
                }
            }
            _ => {}
        }
    }
    out.sort_by_key(|s| s.start);
    out
}

/// The tag written just before byte `at`, if any.
fn tag_before(src: &str, at: usize) -> Option<Span> {
    let at = at.min(src.len());
    let mut end = src[..at].trim_end_matches([' ', '\t']).len();
    // Over a line break only when the node's own line holds nothing before it.
    if end > 0 && src[..end].ends_with('\n') {
        let line_start = src[..end - 1].rfind('\n').map_or(0, |i| i + 1);
        let line = &src[line_start..end - 1];
        if line.contains('#') {
            return None;
        }
        end = line_start + line.trim_end_matches([' ', '\t', '\r']).len();
    }
    loop {
        let before = &src[..end];
        let start = before
            .rfind(|c: char| c.is_whitespace() || matches!(c, '[' | '{' | ','))
            .map_or(0, |i| i + 1);
        let token = &before[start..];
        if token.starts_with('!') {
            return Some(Span::new(start, end));
        }
        if !token.starts_with('&') || start == 0 {
            return None;
        }
        // An anchor: the tag may stand before it.
        end = src[..start].trim_end_matches([' ', '\t']).len();
    }
}
