//! Reading a case file and applying `--set key=value` overrides.

use super::error::{line_of, split_path, InputError, PathPart};
use super::schema::CaseFile;
use std::path::Path;

/// Read `path`, apply the overrides and parse; returns the effective TOML text (what
/// was actually run, stored in outputs and checkpoints) and the parsed case.
pub fn read_case_text(path: &Path, overrides: &[String]) -> Result<(String, CaseFile), InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new(path, None, format!("cannot read the case file: {e}")))?;
    parse_case_text(path, &text, overrides)
}

/// Parse case text (from a file at `path`, for messages) with overrides.
pub fn parse_case_text(path: &Path, text: &str, overrides: &[String]) -> Result<(String, CaseFile), InputError> {
    let effective = if overrides.is_empty() { text.to_string() } else { apply_overrides(path, text, overrides)? };
    match toml::from_str::<CaseFile>(&effective) {
        Ok(case) => Ok((effective, case)),
        Err(e) => {
            let mut err = InputError::new(path, None, e.message().trim().to_string());
            err.line = e.span().map(|s| line_of(&effective, s.start));
            if !overrides.is_empty() {
                err.message.push_str(" (in the case as modified by --set)");
            }
            Err(err)
        }
    }
}

/// Apply `key=value` overrides to a TOML document. Keys are dotted paths; entries of
/// arrays of tables are indexed from 0 (`region[1].particles=320` or
/// `region.1.particles=320`). Values are TOML values; anything that does not parse as
/// one is taken as a string (`detonation.model=artificial`).
pub fn apply_overrides(path: &Path, text: &str, overrides: &[String]) -> Result<String, InputError> {
    let mut doc = text.parse::<toml_edit::DocumentMut>().map_err(|e| {
        let mut err = InputError::new(path, None, e.message().trim().to_string());
        err.line = e.span().map(|s| line_of(text, s.start));
        err
    })?;
    for o in overrides {
        let bad = |msg: String| InputError::new(path, None, format!("--set {o}: {msg}"));
        let (key, value) = o.split_once('=').ok_or_else(|| bad("expected key=value".to_string()))?;
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() {
            return Err(bad("empty key".to_string()));
        }
        let value: toml_edit::Value = value.parse().unwrap_or_else(|_| toml_edit::Value::from(value));
        let parts = split_path(key);
        let mut table: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        let mut i = 0;
        loop {
            let PathPart::Key(k) = &parts[i] else {
                return Err(bad(format!("unexpected index in {key}")));
            };
            let last = i + 1 == parts.len();
            if last {
                table.insert(k, toml_edit::Item::Value(value));
                break;
            }
            if !table.contains_key(k) {
                if matches!(parts[i + 1], PathPart::Index(_)) {
                    return Err(bad(format!("the case has no `{k}` array to index")));
                }
                table.insert(k, toml_edit::Item::Table(toml_edit::Table::new()));
            }
            let item = table.get_mut(k).expect("just checked or inserted");
            if let PathPart::Index(idx) = parts[i + 1] {
                let len = item.as_array_of_tables().map(|a| a.len());
                let arr = item
                    .as_array_of_tables_mut()
                    .ok_or_else(|| bad(format!("`{k}` is not an array of tables ([[{k}]])")))?;
                let n = len.unwrap_or(0);
                let t = arr.get_mut(idx).ok_or_else(|| bad(format!("`{k}` has {n} entries; index {idx} is out of range")))?;
                table = t;
                i += 2;
                if i == parts.len() {
                    return Err(bad("a whole table cannot be replaced; set one of its keys".to_string()));
                }
                continue;
            }
            table = item
                .as_table_like_mut()
                .ok_or_else(|| bad(format!("`{k}` is a value, not a table")))?;
            i += 1;
        }
    }
    Ok(doc.to_string())
}

/// Read, override, parse and check a case.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<super::Case, InputError> {
    let (text, file) = read_case_text(path, overrides)?;
    super::build::build_case(path, text, file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_nested_and_indexed_keys() {
        let text = "[case]\nname = \"a\"\n[detonation]\nmodel = \"real\"\n[[region]]\nx = 1\n[[region]]\nx = 2\n";
        let out = apply_overrides(
            Path::new("t.toml"),
            text,
            &["detonation.model=artificial".into(), "region[1].x=5".into(), "time.end_s=1e-6".into()],
        )
        .unwrap();
        let v: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(v["detonation"]["model"].as_str(), Some("artificial"));
        assert_eq!(v["region"][1]["x"].as_integer(), Some(5));
        assert_eq!(v["region"][0]["x"].as_integer(), Some(1));
        assert_eq!(v["time"]["end_s"].as_float(), Some(1e-6));
    }

    #[test]
    fn overrides_report_bad_paths() {
        let text = "[[region]]\nx = 1\n";
        let e = apply_overrides(Path::new("t.toml"), text, &["region[3].x=1".into()]).unwrap_err();
        assert!(e.message.contains("index 3 is out of range"), "{e}");
        let e = apply_overrides(Path::new("t.toml"), text, &["novalue".into()]).unwrap_err();
        assert!(e.message.contains("expected key=value"), "{e}");
    }
}
