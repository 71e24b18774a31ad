//! Errors in input files, reported with the file, the field, the line where known,
//! what is wrong and what is allowed.

use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    pub file: PathBuf,
    /// Dotted path of the offending field (`region[1].x_max_m`), where known.
    pub field: Option<String>,
    /// 1-based line in the file, where known.
    pub line: Option<usize>,
    pub message: String,
}

impl InputError {
    pub fn new(file: &Path, field: Option<&str>, message: impl Into<String>) -> Self {
        InputError { file: file.to_path_buf(), field: field.map(str::to_string), line: None, message: message.into() }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "{field}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for InputError {}

/// 1-based line of byte offset `pos` in `text`.
pub fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Line of the key at a dotted path (`region[1].x_max_m`, `region.1.x_max_m` or
/// `region[water].x_max_m`) in a TOML document, if it is written there (the nearest
/// enclosing key otherwise).
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let doc = text.parse::<toml_edit::Document<String>>().ok()?;
    let parts = split_path(field);
    let mut table: &dyn toml_edit::TableLike = doc.as_table();
    let mut span = None;
    let mut i = 0;
    while i < parts.len() {
        let PathPart::Key(k) = &parts[i] else { break };
        let Some((key, value)) = table.get_key_value(k) else {
            break;
        };
        span = key.span().or(span);
        let entry = match parts.get(i + 1) {
            Some(PathPart::Index(idx)) => Some(value.as_array_of_tables().and_then(|a| a.get(*idx))),
            Some(PathPart::Name(name)) => Some(value.as_array_of_tables().and_then(|a| {
                let mut named = a.iter().filter(|t| entry_name(*t) == Some(name.as_str()));
                named.next().filter(|_| named.next().is_none())
            })),
            _ => None,
        };
        if let Some(entry) = entry {
            match entry {
                Some(t) => {
                    span = t.span().or(span);
                    table = t;
                    i += 2;
                    continue;
                }
                None => break,
            }
        }
        match value.as_table_like() {
            Some(t) => table = t,
            None => break,
        }
        i += 1;
    }
    span.map(|s| line_of(text, s.start))
}

/// The `name` of an entry of an array of tables, where it has one.
pub(crate) fn entry_name(t: &dyn toml_edit::TableLike) -> Option<&str> {
    t.get("name").and_then(|v| v.as_str())
}

#[derive(Debug, PartialEq)]
pub(crate) enum PathPart {
    Key(String),
    /// `[2]`, or a key that is a whole number (`region.2`).
    Index(usize),
    /// `[water]` or `["water, far"]`: the entry of an array of tables with that `name`.
    Name(String),
}

/// Split `a.b[2].c` (or `a.b.2.c`, or `a.b[NAME].c`) into keys, indices and names. The
/// text between `[` and `]` is an index when it is a whole number and a name otherwise
/// (it may hold dots, spaces and commas: `region[water, far].grading.growth`; quotes
/// around it are dropped, so `region["7"]` is the entry named 7).
pub(crate) fn split_path(field: &str) -> Vec<PathPart> {
    fn flush(seg: &mut String, out: &mut Vec<PathPart>) {
        let s = std::mem::take(seg);
        if s.is_empty() {
            return;
        }
        match s.parse::<usize>() {
            Ok(i) => out.push(PathPart::Index(i)),
            Err(_) => out.push(PathPart::Key(s)),
        }
    }
    let mut out = Vec::new();
    let mut seg = String::new();
    let mut chars = field.chars();
    while let Some(c) = chars.next() {
        match c {
            '.' => flush(&mut seg, &mut out),
            '[' => {
                flush(&mut seg, &mut out);
                let inner: String = chars.by_ref().take_while(|&c| c != ']').collect();
                let inner = inner.trim();
                let quoted = inner.len() >= 2
                    && ((inner.starts_with('"') && inner.ends_with('"'))
                        || (inner.starts_with('\'') && inner.ends_with('\'')));
                if quoted {
                    out.push(PathPart::Name(inner[1..inner.len() - 1].to_string()));
                } else if let Ok(i) = inner.parse::<usize>() {
                    out.push(PathPart::Index(i));
                } else if !inner.is_empty() {
                    out.push(PathPart::Name(inner.to_string()));
                }
            }
            _ => seg.push(c),
        }
    }
    flush(&mut seg, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_split_into_keys_indices_and_names() {
        use PathPart::*;
        let k = |s: &str| Key(s.to_string());
        assert_eq!(split_path("region[1].x_max_m"), vec![k("region"), Index(1), k("x_max_m")]);
        assert_eq!(split_path("region.1.x_max_m"), vec![k("region"), Index(1), k("x_max_m")]);
        assert_eq!(
            split_path("region[water, far].grading.growth"),
            vec![k("region"), Name("water, far".into()), k("grading"), k("growth")]
        );
        assert_eq!(split_path("gauge[\"R/a=2.5\"].x_m"), vec![k("gauge"), Name("R/a=2.5".into()), k("x_m")]);
        assert_eq!(split_path("region['7'].x"), vec![k("region"), Name("7".into()), k("x")]);
    }

    #[test]
    fn locate_finds_entries_by_name() {
        let text = "[[region]]\nname = \"a\"\nx = 1\n[[region]]\nname = \"b, c\"\nx = 2\n";
        assert_eq!(locate(text, "region[b, c].x"), Some(6));
        assert_eq!(locate(text, "region[1].x"), Some(6));
        assert_eq!(locate(text, "region[a].x"), Some(3));
    }
}
