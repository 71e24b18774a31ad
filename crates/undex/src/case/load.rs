//! Reading a case file and applying `--set key=value` overrides.

use super::error::{entry_name, line_of, split_path, InputError, PathPart};
use super::schema::CaseFile;
use std::path::Path;

/// Read `path`, apply the overrides and parse; returns the effective TOML text (what
/// was actually run, stored in outputs and checkpoints) and the parsed case.
pub fn read_case_text(path: &Path, overrides: &[String]) -> Result<(String, CaseFile), InputError> {
    let text = read_limited(path)?;
    parse_case_text(path, &text, overrides)
}

/// Largest case file read \[bytes\]: far above any real case (a few kB), far below what
/// could exhaust memory (`undex check /dev/zero`).
pub const MAX_CASE_BYTES: u64 = 16 << 20;

/// Most levels of a `--set` key, and its longest length.
const MAX_KEY_PARTS: usize = 16;
const MAX_KEY_CHARS: usize = 256;

/// Read a case file: a regular file of at most `MAX_CASE_BYTES`, in UTF-8.
fn read_limited(path: &Path) -> Result<String, InputError> {
    read_text_file(path, "case file")
}

/// Read an input file (`what`: "case file", "study file"): a regular file of at most
/// `MAX_CASE_BYTES`, in UTF-8.
pub(crate) fn read_text_file(path: &Path, what: &str) -> Result<String, InputError> {
    use std::io::Read;
    let cannot = |e: String| InputError::new(path, None, format!("cannot read the {what}: {e}"));
    let file = std::fs::File::open(path).map_err(|e| cannot(e.to_string()))?;
    let meta = file.metadata().map_err(|e| cannot(e.to_string()))?;
    if !meta.is_file() {
        return Err(cannot("it is not a regular file".to_string()));
    }
    let mut bytes = Vec::new();
    file.take(MAX_CASE_BYTES + 1).read_to_end(&mut bytes).map_err(|e| cannot(e.to_string()))?;
    if bytes.len() as u64 > MAX_CASE_BYTES {
        return Err(cannot(format!("it is larger than {} MiB; a {what} is a few kB of TOML", MAX_CASE_BYTES >> 20)));
    }
    String::from_utf8(bytes).map_err(|e| cannot(format!("stream did not contain valid UTF-8 ({e})")))
}

/// Parse case text (from a file at `path`, for messages) with overrides.
pub fn parse_case_text(path: &Path, text: &str, overrides: &[String]) -> Result<(String, CaseFile), InputError> {
    let effective = if overrides.is_empty() { text.to_string() } else { apply_overrides(path, text, overrides)? };
    if let Some((opener, pos)) = unclosed_bracket(&effective) {
        // The parser stops wherever the unclosed value runs into the next statement; the
        // place to fix is where the value was opened.
        if let Err(e) = effective.parse::<toml_edit::DocumentMut>() {
            let line = line_of(&effective, pos);
            let (what, close) = if opener == '[' { ("array", ']') } else { ("inline table", '}') };
            let stopped = e.span().map(|s| format!(" at line {}", line_of(&effective, s.start))).unwrap_or_default();
            let mut err = InputError::new(
                path,
                path_on_line(&effective, line).as_deref(),
                format!(
                    "the {what} opened here is not closed: `{close}` is missing (the TOML parser stopped{stopped}: {})",
                    e.message().trim()
                ),
            );
            err.line = Some(line);
            return Err(err);
        }
    }
    match toml::from_str::<CaseFile>(&effective) {
        Ok(case) => Ok((effective, case)),
        Err(e) => {
            let line = e.span().map(|s| line_of(&effective, s.start));
            let field = e
                .span()
                .and_then(|s| path_at(&effective, s.start))
                .or_else(|| line.and_then(|l| path_on_line(&effective, l)));
            let message = explain(field.as_deref(), e.message().trim());
            let mut err = InputError::new(path, field.as_deref(), message);
            err.line = line;
            if !overrides.is_empty() {
                err.message.push_str(" (in the case as modified by --set)");
            }
            Err(err)
        }
    }
}

/// Apply `key=value` overrides to a TOML document. Keys are dotted paths; entries of
/// arrays of tables are indexed from 0 (`region[1].particles=320` or
/// `region.1.particles=320`) or named by their `name` (`region[TNT].particles=320`,
/// `region[water, far].grading.growth=1.05`; quotes are optional, and needed only for a
/// name that is a whole number). Values are TOML values; anything that does not parse as
/// one is taken as a string (`detonation.model=artificial`).
pub fn apply_overrides(path: &Path, text: &str, overrides: &[String]) -> Result<String, InputError> {
    let mut doc = text.parse::<toml_edit::DocumentMut>().map_err(|e| {
        let mut err = InputError::new(path, None, e.message().trim().to_string());
        err.line = e.span().map(|s| line_of(text, s.start));
        err
    })?;
    for o in overrides {
        // a very long argument is shown by its start only
        let shown: String =
            if o.chars().count() > 80 { format!("{}…", o.chars().take(80).collect::<String>()) } else { o.clone() };
        let bad = |msg: String| InputError::new(path, None, format!("--set {shown}: {msg}"));
        let (key, value) = split_assignment(o).ok_or_else(|| bad("expected key=value".to_string()))?;
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() {
            return Err(bad("empty key".to_string()));
        }
        if key.len() > MAX_KEY_CHARS {
            return Err(bad(format!("the key has {} characters; at most {MAX_KEY_CHARS} are allowed", key.len())));
        }
        let value: toml_edit::Value = value.parse().unwrap_or_else(|_| toml_edit::Value::from(value));
        let parts = split_path(key);
        if parts.is_empty() {
            return Err(bad("empty key".to_string()));
        }
        if parts.len() > MAX_KEY_PARTS {
            return Err(bad(format!("the key has {} levels; at most {MAX_KEY_PARTS} are allowed", parts.len())));
        }
        let mut table: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        let mut i = 0;
        loop {
            let PathPart::Key(k) = &parts[i] else {
                return Err(bad(format!("unexpected index or name in {key}: it must follow the name of an array")));
            };
            let last = i + 1 == parts.len();
            if last {
                table.insert(k, toml_edit::Item::Value(value));
                break;
            }
            if !table.contains_key(k) {
                if matches!(parts[i + 1], PathPart::Index(_) | PathPart::Name(_)) {
                    return Err(bad(format!("the case has no `{k}` array to index")));
                }
                table.insert(k, toml_edit::Item::Table(toml_edit::Table::new()));
            }
            let item = table.get_mut(k).expect("just checked or inserted");
            if let PathPart::Index(_) | PathPart::Name(_) = &parts[i + 1] {
                let arr = item
                    .as_array_of_tables_mut()
                    .ok_or_else(|| bad(format!("`{k}` is not an array of tables ([[{k}]])")))?;
                let n = arr.len();
                let idx = match &parts[i + 1] {
                    PathPart::Index(idx) => *idx,
                    PathPart::Name(name) => named_entry(arr, k, name).map_err(bad)?,
                    PathPart::Key(_) => unreachable!("matched above"),
                };
                let t = arr
                    .get_mut(idx)
                    .ok_or_else(|| bad(format!("`{k}` has {n} entries; index {idx} is out of range")))?;
                table = t;
                i += 2;
                if i == parts.len() {
                    return Err(bad("a whole table cannot be replaced; set one of its keys".to_string()));
                }
                continue;
            }
            table = item.as_table_like_mut().ok_or_else(|| bad(format!("`{k}` is a value, not a table")))?;
            i += 1;
        }
    }
    Ok(doc.to_string())
}

/// Split `key=value` at the first `=` outside brackets (a name in brackets may hold one:
/// `gauge[R/a=2.5].x_m=0.25`).
fn split_assignment(o: &str) -> Option<(&str, &str)> {
    let mut depth = 0usize;
    for (i, c) in o.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            '=' if depth == 0 => return Some((&o[..i], &o[i + 1..])),
            _ => {}
        }
    }
    None
}

/// The index of the entry of the array of tables `k` whose `name` is `name`; why not,
/// where no entry or several have it.
fn named_entry(arr: &toml_edit::ArrayOfTables, k: &str, name: &str) -> Result<usize, String> {
    let found: Vec<usize> =
        arr.iter().enumerate().filter(|(_, t)| entry_name(*t) == Some(name)).map(|(i, _)| i).collect();
    match found[..] {
        [i] => Ok(i),
        [] => {
            let names: Vec<String> = arr.iter().filter_map(|t| entry_name(t).map(|n| format!("`{n}`"))).collect();
            Err(if names.is_empty() {
                format!(
                    "no `{k}` entry is named `{name}`: the entries of `{k}` have no names; give an index from 0 to {}",
                    arr.len().saturating_sub(1)
                )
            } else {
                format!(
                    "no `{k}` entry is named `{name}`; the names are {} (or give an index from 0 to {})",
                    names.join(", "),
                    arr.len().saturating_sub(1)
                )
            })
        }
        _ => Err(format!(
            "{} `{k}` entries are named `{name}` (entries {}); give an index instead",
            found.len(),
            found.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
        )),
    }
}

/// Read, override, parse and check a case.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<super::Case, InputError> {
    let (text, file) = read_case_text(path, overrides)?;
    super::build::build_case(path, text, file)
}

/// Allowed values of the enumerations, by key name (for messages).
const ENUMS: &[(&str, &str)] = &[
    ("geometry", "\"planar\", \"spherical\""),
    ("model", "\"real\", \"artificial\" (detonation); \"monaghan\", \"riemann\" (viscosity); \"none\", \"price2008\" (conduction)"),
    ("burn", "\"instant\", \"ramp\", \"ramp_beta\""),
    ("kind", "\"symmetry\", \"free\", \"pressure\", \"non_reflecting\" (boundary); \"point\", \"plane\" (initiation); \"fixed\", \"lagrangian\" (gauge); \"sod\", \"slab_detonation\", \"underwater\", \"noh\", \"sedov\", \"shock_wall\", \"bubble\", \"wall_reflection\", \"directivity\", \"surface_cutoff\" (analysis)"),
    ("side", "\"min\", \"max\""),
    ("from", "\"min\", \"max\""),
    ("density", "\"continuity\", \"summation\""),
    ("smoothing_length", "\"variable\", \"constant\", \"variable_not_below_initial\""),
    ("formulation", "\"standard\" (or its former name \"seed\"), \"density_weighted\""),
    ("limiter", "\"first_order\", \"minmod\", \"van_leer\""),
    ("eos", "\"ideal_gas\", \"jwl\", \"water_polynomial\", \"tait\", \"mie_gruneisen\""),
];

/// Make serde's wording readable for a case-file author.
fn explain(field: Option<&str>, message: &str) -> String {
    let last = field.and_then(|f| f.rsplit('.').next()).unwrap_or("");
    let last = last.split('[').next().unwrap_or(last);
    if message.contains("wanted string or table") {
        let allowed = ENUMS.iter().find(|(k, _)| *k == last).map(|(_, v)| *v).unwrap_or("see docs/case-files.md");
        return format!("expected a quoted string; allowed: {allowed}");
    }
    if message.contains("invalid type: map, expected a sequence") {
        return format!("expected an array of tables: write [[{last}]] (double brackets) for each entry, not [{last}]");
    }
    if message.contains("as i128, expected u64") || message.contains("expected u64") {
        return format!("{message} (a whole number from 0 to 18446744073709551615 is allowed here)");
    }
    message.to_string()
}

/// The first `[` or `{` of a value that is still open at the end of `text` (byte
/// offset), if any. Strings and comments are skipped; a `[` that starts a line outside
/// any value is a table header.
fn unclosed_bracket(text: &str) -> Option<(char, usize)> {
    let b = text.as_bytes();
    let mut open: Vec<(char, usize)> = Vec::new();
    let mut in_value = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            q @ (b'"' | b'\'') => {
                let triple = b[i..].starts_with(if q == b'"' { b"\"\"\"" } else { b"'''" });
                let delim: &[u8] = if triple { &b[i..i + 3] } else { &b[i..i + 1] };
                let delim = delim.to_vec();
                i += delim.len();
                while i < b.len() && !b[i..].starts_with(&delim) {
                    if b[i] == b'\n' && !triple {
                        break; // an unterminated string: the parser reports it well
                    }
                    i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                }
                i += delim.len();
                continue;
            }
            b'=' => in_value = true,
            b'\n' if open.is_empty() => in_value = false,
            b'[' if open.is_empty() && !in_value => {
                // a table header: skip it
                while i < b.len() && b[i] != b'\n' && b[i] != b'#' {
                    i += 1;
                }
                continue;
            }
            c @ (b'[' | b'{') => open.push((c as char, i)),
            b']' | b'}' => {
                open.pop();
                if open.is_empty() {
                    in_value = false;
                }
            }
            _ => {}
        }
        i += 1;
    }
    open.first().copied()
}

/// Dotted path of the key written on 1-based `line`, from the table headers above it
/// (for errors whose position the TOML parser could not map to a key).
fn path_on_line(text: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for (k, l) in text.lines().enumerate() {
        let t = l.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let c = counts.entry(name.trim().to_string()).or_insert(0);
            table = format!("{}[{}]", name.trim(), *c);
            *c += 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            // a sub-table of the last array entry keeps its index (region[0].grading)
            let name = name.trim();
            let parent = table.split('[').next().unwrap_or("");
            table = match name.strip_prefix(parent).and_then(|r| r.strip_prefix('.')) {
                Some(sub) if !parent.is_empty() && table.contains('[') => {
                    format!("{}.{sub}", table.split('.').next().unwrap_or(""))
                }
                _ => name.to_string(),
            };
        }
        if k + 1 == line {
            let key = t.split('=').next()?.trim();
            if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
                return (!table.is_empty()).then_some(table);
            }
            return Some(if table.is_empty() { key.to_string() } else { format!("{table}.{key}") });
        }
    }
    None
}

/// Dotted path (`region[1].x_max_m`) of the deepest key, value or table whose span holds `pos`.
pub(crate) fn path_at(text: &str, pos: usize) -> Option<String> {
    let doc = text.parse::<toml_edit::Document<String>>().ok()?;
    let mut best = None;
    walk(doc.as_table(), "", pos, &mut best);
    best
}

fn holds(span: Option<std::ops::Range<usize>>, pos: usize) -> bool {
    span.is_some_and(|s| s.start <= pos && pos < s.end.max(s.start + 1))
}

fn walk(t: &dyn toml_edit::TableLike, prefix: &str, pos: usize, best: &mut Option<String>) {
    for (k, _) in t.iter() {
        let Some((key, item)) = t.get_key_value(k) else {
            continue;
        };
        let path = if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
        if holds(key.span(), pos) {
            *best = Some(path.clone());
        }
        match item {
            toml_edit::Item::Value(v) => {
                if holds(v.span(), pos) {
                    *best = Some(path.clone());
                }
                if let Some(it) = v.as_inline_table() {
                    walk(it, &path, pos, best);
                }
            }
            toml_edit::Item::Table(tb) => {
                if holds(tb.span(), pos) {
                    *best = Some(path.clone());
                }
                walk(tb, &path, pos, best);
            }
            toml_edit::Item::ArrayOfTables(a) => {
                for (i, tb) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    if holds(tb.span(), pos) {
                        *best = Some(p.clone());
                    }
                    walk(tb, &p, pos, best);
                }
            }
            toml_edit::Item::None => {}
        }
    }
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
    fn unclosed_values_are_found_where_they_open() {
        let t = "[a]\nx = [1, 2,\n 3\n\n[b]\ny = 1\n";
        assert_eq!(unclosed_bracket(t), Some(('[', 8)));
        assert_eq!(unclosed_bracket("x = { a = 1,\n[c]\n"), Some(('{', 4)));
        // closed arrays, brackets inside strings and comments, table headers
        let ok = "[a]\nx = [1, [2, 3],\n 4] # [\ns = \"[{\"\nl = '[' \n[[b]]\nm = \"\"\"\n[\n\"\"\"\n";
        assert_eq!(unclosed_bracket(ok), None);
    }

    #[test]
    fn overrides_address_entries_by_name() {
        let text = "[[region]]\nname = \"TNT\"\nx = 1\n[[region]]\nname = \"water, far\"\n[region.grading]\ng = 1\n\
                    [[gauge]]\nname = \"R/a=2.5\"\nx = 0\n";
        let by_index = apply_overrides(
            Path::new("t.toml"),
            text,
            &["region[0].x=5".into(), "region[1].grading.g=2".into(), "gauge[0].x=3".into()],
        )
        .unwrap();
        let by_name = apply_overrides(
            Path::new("t.toml"),
            text,
            &["region[TNT].x=5".into(), "region[water, far].grading.g=2".into(), "gauge[\"R/a=2.5\"].x=3".into()],
        )
        .unwrap();
        assert_eq!(by_name, by_index, "the same entries, the same text");
        let e = apply_overrides(Path::new("t.toml"), text, &["region[water].x=1".into()]).unwrap_err();
        assert!(e.message.contains("no `region` entry is named `water`; the names are `TNT`, `water, far`"), "{e}");
        let twice = "[[region]]\nname = \"a\"\n[[region]]\nname = \"a\"\n";
        let e = apply_overrides(Path::new("t.toml"), twice, &["region[a].x=1".into()]).unwrap_err();
        assert!(e.message.contains("2 `region` entries are named `a` (entries 0, 1)"), "{e}");
        let unnamed = "[[region]]\nx = 1\n";
        let e = apply_overrides(Path::new("t.toml"), unnamed, &["region[a].x=1".into()]).unwrap_err();
        assert!(e.message.contains("the entries of `region` have no names"), "{e}");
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
