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

/// Line of the key at a dotted path (`region[1].x_max_m`, or `region.1.x_max_m`) in a
/// TOML document, if it is written there (the nearest enclosing key otherwise).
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
        if let Some(PathPart::Index(idx)) = parts.get(i + 1) {
            match value.as_array_of_tables().and_then(|a| a.get(*idx)) {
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

pub(crate) enum PathPart {
    Key(String),
    Index(usize),
}

/// Split `a.b[2].c` (or `a.b.2.c`) into keys and indices.
pub(crate) fn split_path(field: &str) -> Vec<PathPart> {
    let mut out = Vec::new();
    for seg in field.split('.') {
        let mut rest = seg;
        while let Some(open) = rest.find('[') {
            let (name, tail) = rest.split_at(open);
            if !name.is_empty() {
                out.push(PathPart::Key(name.to_string()));
            }
            match tail.find(']') {
                Some(close) => {
                    if let Ok(i) = tail[1..close].parse() {
                        out.push(PathPart::Index(i));
                    }
                    rest = &tail[close + 1..];
                }
                None => rest = "",
            }
        }
        if !rest.is_empty() {
            match rest.parse::<usize>() {
                Ok(i) => out.push(PathPart::Index(i)),
                Err(_) => out.push(PathPart::Key(rest.to_string())),
            }
        }
    }
    out
}
