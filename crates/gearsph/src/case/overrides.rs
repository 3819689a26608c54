//! `--set KEY=VALUE` overrides, applied to the parsed TOML document before it is typed, so an override is
//! checked exactly like the same key written in the file.
//!
//! KEY is a dotted path; a segment may select an element of an array with `[N]` (0-based, file order) or an
//! element of an array of tables by its `name` with `[NAME]`:
//! - `solver.end_time=5e-6`, `gear_pair.driver.speed_rpm=240`, `gear_pair.driver={ teeth = 25 }`;
//! - `body[0].velocity=[1.0, 0.0]`, `body[striker].velocity=[1.0, 0.0]`, `probe[1].position=[0.01, 0.0]`;
//! - `material[steel].density=7850` (steel is created when the file does not define it; other names must exist);
//! - `output.profile_times[1]=15e-6` (an index one past the end appends).
//!
//! Missing tables on the path are created. VALUE is a TOML value; one that is not valid TOML and does not begin
//! with `[`, `{`, `"` or `'` is taken as a string, so `domain.plane=stress` works without quotes.

use super::reader::type_name;
use super::{Problem, STEEL};
use toml::Value;

/// One segment of a key path: a key and an optional element selector.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeySegment {
    /// The key.
    pub key: String,
    /// The element of the array under `key`, if selected.
    pub select: Option<Selector>,
}

/// How a segment selects an array element.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Selector {
    /// `[N]`: by 0-based position.
    Index(usize),
    /// `[NAME]`: the table whose `name` is NAME.
    Name(String),
}

/// Splits `KEY=VALUE` and parses both.
pub fn parse(spec: &str) -> Result<(Vec<KeySegment>, Value), Problem> {
    let Some((path, value)) = spec.split_once('=') else {
        return Err(Problem::new(
            spec.trim(),
            "--set expects KEY=VALUE, e.g. solver.end_time=5e-6",
        ));
    };
    let path = path.trim();
    let segments = parse_path(path).map_err(|m| Problem::new(path, format!("--set: {m}")))?;
    Ok((segments, parse_value(value.trim())))
}

/// Parses a dotted key path with optional `[N]` / `[NAME]` selectors.
pub fn parse_path(path: &str) -> Result<Vec<KeySegment>, String> {
    let mut segments = Vec::new();
    let mut rest = path;
    loop {
        let end = rest.find(['.', '[']).unwrap_or(rest.len());
        let key = &rest[..end];
        if key.is_empty()
            || !key
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(format!(
                "`{path}` is not a dotted key path (letters, digits, _ and - between dots)"
            ));
        }
        rest = &rest[end..];
        let mut select = None;
        if let Some(after) = rest.strip_prefix('[') {
            let close = after
                .find(']')
                .ok_or_else(|| format!("`{path}`: `[` without `]`"))?;
            let inner = after[..close].trim();
            if inner.is_empty() {
                return Err(format!("`{path}`: empty selector `[]`; use [N] or [NAME]"));
            }
            select = Some(if inner.chars().all(|c| c.is_ascii_digit()) {
                Selector::Index(
                    inner
                        .parse()
                        .map_err(|_| format!("`{path}`: index {inner} is too large"))?,
                )
            } else {
                Selector::Name(inner.to_string())
            });
            rest = &after[close + 1..];
        }
        segments.push(KeySegment {
            key: key.to_string(),
            select,
        });
        if rest.is_empty() {
            return Ok(segments);
        }
        rest = rest
            .strip_prefix('.')
            .ok_or_else(|| format!("`{path}`: expected `.` after `]`"))?;
    }
}

/// A `--set` value: TOML, or a bare string (see the module documentation).
pub fn parse_value(text: &str) -> Value {
    let parsed = format!("v = {text}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"));
    parsed.unwrap_or_else(|| Value::String(text.to_string()))
}

/// Applies one `--set KEY=VALUE` to `doc`.
pub fn apply(doc: &mut toml::Table, spec: &str) -> Result<(), Problem> {
    let (segments, value) = parse(spec)?;
    let path = spec
        .split_once('=')
        .map_or(spec, |(p, _)| p)
        .trim()
        .to_string();
    let fail =
        |m: String| Problem::with_value(path.clone(), value.to_string(), format!("--set: {m}"));
    if value_is_invalid_toml(spec) {
        return Err(fail(
            "not a TOML value (strings that begin with [, {, \" or ' must be valid TOML)".into(),
        ));
    }
    let mut table = doc;
    let (last, walk) = segments
        .split_last()
        .ok_or_else(|| fail("empty key".into()))?;
    let mut done = String::new();
    for seg in walk {
        if !done.is_empty() {
            done.push('.');
        }
        done.push_str(&seg.key);
        let slot = match &seg.select {
            None => table
                .entry(seg.key.clone())
                .or_insert_with(|| Value::Table(toml::Table::new())),
            Some(sel) => {
                select(table, &seg.key, sel).map_err(|m| fail(format!("`{done}`: {m}")))?
            }
        };
        table = match slot {
            Value::Table(t) => t,
            other => {
                return Err(fail(format!(
                    "`{done}` is {}, not a table",
                    type_name(other)
                )))
            }
        };
        if let Some(sel) = &seg.select {
            done.push_str(&selector_text(sel));
        }
    }
    match &last.select {
        None => {
            table.insert(last.key.clone(), value);
        }
        Some(Selector::Name(_)) => {
            return Err(fail(
                "a selected element cannot be replaced as a whole; set one of its keys".into(),
            ));
        }
        Some(Selector::Index(i)) => {
            let items = match table.get_mut(&last.key) {
                Some(Value::Array(items)) => items,
                Some(other) => {
                    return Err(fail(format!(
                        "`{}` is {}, not an array",
                        last.key,
                        type_name(other)
                    )))
                }
                None => {
                    let msg = format!(
                        "`{}` is not in the case; set the whole array, e.g. {}=[...]",
                        last.key, last.key
                    );
                    return Err(fail(msg));
                }
            };
            match items.len() {
                n if *i < n => items[*i] = value,
                n if *i == n => items.push(value),
                n => {
                    return Err(fail(format!(
                        "index {i} is past the end of `{}` ({n} elements)",
                        last.key
                    )))
                }
            }
        }
    }
    Ok(())
}

fn selector_text(sel: &Selector) -> String {
    match sel {
        Selector::Index(i) => format!("[{i}]"),
        Selector::Name(n) => format!("[{n}]"),
    }
}

/// Whether the value part looks like TOML (begins with a bracket or quote) but does not parse.
fn value_is_invalid_toml(spec: &str) -> bool {
    let text = spec.split_once('=').map_or("", |(_, v)| v).trim();
    text.starts_with(['[', '{', '"', '\'']) && format!("v = {text}").parse::<toml::Table>().is_err()
}

/// The element of the array `key` chosen by `sel`; `material[steel]` is created when absent.
fn select<'a>(
    table: &'a mut toml::Table,
    key: &str,
    sel: &Selector,
) -> Result<&'a mut Value, String> {
    if !table.contains_key(key) && key == "material" && *sel == Selector::Name(STEEL.to_string()) {
        table.insert(key.to_string(), Value::Array(Vec::new()));
    }
    let items = match table.get_mut(key) {
        Some(Value::Array(items)) => items,
        Some(other) => return Err(format!("is {}, not an array", type_name(other))),
        None => return Err(format!("the case has no `{key}` array ([[{key}]] tables)")),
    };
    match sel {
        Selector::Index(i) => {
            let n = items.len();
            items
                .get_mut(*i)
                .ok_or_else(|| format!("index {i} is past the end ({n} elements, indices from 0)"))
        }
        Selector::Name(name) => {
            let named = |v: &Value| v.get("name").and_then(Value::as_str) == Some(name.as_str());
            if let Some(pos) = items.iter().position(named) {
                return Ok(&mut items[pos]);
            }
            if key == "material" && name == STEEL {
                let mut t = toml::Table::new();
                t.insert("name".to_string(), Value::String(STEEL.to_string()));
                items.push(Value::Table(t));
                let last = items.len() - 1;
                return Ok(&mut items[last]);
            }
            let names: Vec<String> = items
                .iter()
                .filter_map(|v| v.get("name").and_then(Value::as_str))
                .map(|s| format!("\"{s}\""))
                .collect();
            Err(format!(
                "no element named \"{name}\" (names: {})",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_with_selectors() {
        let p = parse_path("body[2].fixed.min").unwrap();
        assert_eq!(p.len(), 3);
        assert_eq!(p[0].select, Some(Selector::Index(2)));
        let p = parse_path("material[steel].density").unwrap();
        assert_eq!(p[0].select, Some(Selector::Name("steel".into())));
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[1").is_err());
        assert!(parse_path("a[99999999999999999999999]").is_err());
    }

    #[test]
    fn bare_words_are_strings() {
        assert_eq!(parse_value("stress"), Value::String("stress".into()));
        assert_eq!(parse_value("5e-6"), Value::Float(5e-6));
        assert_eq!(
            parse_value("[1, 2]"),
            Value::Array(vec![Value::Integer(1), Value::Integer(2)])
        );
    }
}
