//! The markers: `<!-- num … -->text<!-- /num -->`, and what is wrong with one.

use std::fmt;

/// Opening of a marker; the spec runs to the next `-->`.
pub const OPEN: &str = "<!-- num ";
/// Closing of a marker.
pub const CLOSE: &str = "<!-- /num -->";

/// One marker found in a file: where, its spec, and the text it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// 1-based line number.
    pub line: usize,
    /// The spec between `<!-- num ` and `-->`, trimmed.
    pub spec: String,
    /// The committed text between the comments.
    pub text: String,
    /// Byte range of the committed text in the file.
    pub(super) range: (usize, usize),
}

/// A problem found by [`check`](super::check) or
/// [`unmarked`](super::unmarked), or a marker [`refresh`](super::refresh)
/// could not render.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong, naming the marker or the number.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

/// Every marker of `text`, in order; a malformed one (no `-->`, no closing
/// comment on the same line) is a problem.
pub fn markers(text: &str) -> (Vec<Marker>, Vec<Problem>) {
    let mut found = Vec::new();
    let mut problems = Vec::new();
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let mut at = 0;
        while let Some(start) = line[at..].find(OPEN) {
            let spec_start = at + start + OPEN.len();
            let Some(spec_len) = line[spec_start..].find("-->") else {
                problems.push(Problem {
                    line: i + 1,
                    message: "marker without `-->`".into(),
                });
                break;
            };
            let text_start = spec_start + spec_len + 3;
            let Some(text_len) = line[text_start..].find(CLOSE) else {
                problems.push(Problem {
                    line: i + 1,
                    message: format!(
                        "marker `{}` without `{CLOSE}` on its line",
                        line[spec_start..spec_start + spec_len].trim()
                    ),
                });
                break;
            };
            found.push(Marker {
                line: i + 1,
                spec: line[spec_start..spec_start + spec_len].trim().to_string(),
                text: line[text_start..text_start + text_len].to_string(),
                range: (offset + text_start, offset + text_start + text_len),
            });
            at = text_start + text_len + CLOSE.len();
        }
        offset += line.len();
    }
    (found, problems)
}
