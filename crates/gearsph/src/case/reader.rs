//! Typed reading of TOML tables. The keys a [`TableReader`] is asked for are the schema of its table: whatever
//! else the table holds is reported by [`TableReader::finish`] as an unknown key, with a suggestion.

use super::{Point, Problem};
use toml::Value;

/// The longest value quoted in a message, in characters.
const MAX_QUOTED_CHARS: usize = 60;

/// Reads one table, records the keys asked for, and reports problems with their dotted keys.
pub(super) struct TableReader<'a> {
    path: String,
    table: Option<&'a toml::Table>,
    known: Vec<&'static str>,
}

/// A value was present but wrong; its problem has been recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Invalid;

/// What a read gives: `Ok(None)` when the key is absent.
pub(super) type Read<T> = Result<Option<T>, Invalid>;

impl<'a> TableReader<'a> {
    /// A reader of `table` at dotted `path` (empty for the document root); `None` reads as an empty table.
    pub(super) fn new(path: impl Into<String>, table: Option<&'a toml::Table>) -> Self {
        TableReader {
            path: path.into(),
            table,
            known: Vec::new(),
        }
    }

    /// The dotted path of `key` in this table.
    pub(super) fn key(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// Renames the table in messages, e.g. `material[0]` to `material[steel]` once the name is known.
    pub(super) fn rename(&mut self, path: String) {
        self.path = path;
    }

    /// Whether the table holds `key`; does not make `key` known.
    pub(super) fn has(&self, key: &str) -> bool {
        self.table.is_some_and(|t| t.contains_key(key))
    }

    /// Makes `key` known without reading it.
    pub(super) fn allow(&mut self, key: &'static str) {
        if !self.known.contains(&key) {
            self.known.push(key);
        }
    }

    /// The raw value of `key`, making it known.
    pub(super) fn value(&mut self, key: &'static str) -> Option<&'a Value> {
        self.allow(key);
        self.table.and_then(|t| t.get(key))
    }

    /// Records that `key` has a value of the wrong type.
    pub(super) fn wrong(
        &self,
        p: &mut Vec<Problem>,
        key: &str,
        v: &Value,
        expected: &str,
    ) -> Invalid {
        p.push(Problem::with_value(
            self.key(key),
            quote(v),
            format!("expected {expected}, found {}", type_name(v)),
        ));
        Invalid
    }

    /// A finite number (integer or float).
    pub(super) fn number(&mut self, p: &mut Vec<Problem>, key: &'static str) -> Read<f64> {
        match self.value(key) {
            None => Ok(None),
            Some(v) => number_value(v).map(Some).map_err(|m| {
                p.push(Problem::with_value(self.key(key), quote(v), m));
                Invalid
            }),
        }
    }

    /// A finite number, or `default` when absent or wrong.
    pub(super) fn number_or(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
        default: f64,
    ) -> f64 {
        self.number(p, key).ok().flatten().unwrap_or(default)
    }

    /// A required finite number; `fallback` when absent (recorded) or wrong.
    pub(super) fn required_number(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
        what: &str,
        fallback: f64,
        ok: &mut bool,
    ) -> f64 {
        match self.number(p, key) {
            Ok(Some(x)) => x,
            Ok(None) => {
                p.push(Problem::new(self.key(key), format!("missing; {what}")));
                *ok = false;
                fallback
            }
            Err(Invalid) => {
                *ok = false;
                fallback
            }
        }
    }

    /// An integer.
    pub(super) fn integer(&mut self, p: &mut Vec<Problem>, key: &'static str) -> Read<i64> {
        match self.value(key) {
            None => Ok(None),
            Some(Value::Integer(i)) => Ok(Some(*i)),
            Some(v) => Err(self.wrong(p, key, v, "an integer")),
        }
    }

    /// A string.
    pub(super) fn string(&mut self, p: &mut Vec<Problem>, key: &'static str) -> Read<&'a str> {
        match self.value(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(v) => Err(self.wrong(p, key, v, "a string")),
        }
    }

    /// A string, or `default` when absent or wrong.
    pub(super) fn string_or(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
        default: &str,
    ) -> String {
        self.string(p, key)
            .ok()
            .flatten()
            .unwrap_or(default)
            .to_string()
    }

    /// One of the named `options`; `default` when absent or wrong.
    pub(super) fn choice<T: Copy>(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
        options: &[(&str, T)],
        default: T,
    ) -> T {
        let allowed = || {
            options
                .iter()
                .map(|(n, _)| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self.value(key) {
            None => default,
            Some(Value::String(s)) => match options.iter().find(|(n, _)| n == s) {
                Some((_, t)) => *t,
                None => {
                    let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                    let hint = suggest(s, &names)
                        .map(|n| format!("; did you mean \"{n}\"?"))
                        .unwrap_or_default();
                    p.push(Problem::with_value(
                        self.key(key),
                        quote(&Value::String(s.clone())),
                        format!("expected one of {}{hint}", allowed()),
                    ));
                    default
                }
            },
            Some(v) => {
                self.wrong(p, key, v, &format!("one of {}", allowed()));
                default
            }
        }
    }

    /// An array of `dim` finite numbers, padded with zeros to a [`Point`]. With `dim` `None` (the dimension is
    /// itself wrong) any length from 1 to 3 is accepted.
    pub(super) fn point(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
        dim: Option<usize>,
    ) -> Read<Point> {
        let Some(v) = self.value(key) else {
            return Ok(None);
        };
        let what = match dim {
            Some(d) => format!("an array of {d} numbers (the dimension is {d})"),
            None => "an array of 2 or 3 numbers".to_string(),
        };
        let Value::Array(items) = v else {
            return Err(self.wrong(p, key, v, &what));
        };
        let len_ok = match dim {
            Some(d) => items.len() == d,
            None => (1..=3).contains(&items.len()),
        };
        if !len_ok {
            p.push(Problem::with_value(
                self.key(key),
                quote(v),
                format!("expected {what}, found {} numbers", items.len()),
            ));
            return Err(Invalid);
        }
        let mut out = [0.0; 3];
        for (i, item) in items.iter().enumerate() {
            match number_value(item) {
                Ok(x) => out[i] = x,
                Err(m) => {
                    p.push(Problem::with_value(
                        format!("{}[{i}]", self.key(key)),
                        quote(item),
                        m,
                    ));
                    return Err(Invalid);
                }
            }
        }
        Ok(Some(out))
    }

    /// A table (standard or inline) under `key`.
    pub(super) fn table(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
    ) -> Read<TableReader<'a>> {
        match self.value(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(TableReader::new(self.key(key), Some(t)))),
            Some(v) => Err(self.wrong(p, key, v, "a table")),
        }
    }

    /// A table under `key`, read as empty when absent or wrong.
    pub(super) fn table_or_empty(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
    ) -> TableReader<'a> {
        let path = self.key(key);
        self.table(p, key)
            .ok()
            .flatten()
            .unwrap_or_else(|| TableReader::new(path, None))
    }

    /// An array of tables (`[[key]]`), one reader per element, at paths `key[0]`, `key[1]`, ...
    pub(super) fn array_of_tables(
        &mut self,
        p: &mut Vec<Problem>,
        key: &'static str,
    ) -> Vec<TableReader<'a>> {
        match self.value(key) {
            None => Vec::new(),
            Some(Value::Array(items)) => {
                let mut out = Vec::new();
                for (i, item) in items.iter().enumerate() {
                    match item {
                        Value::Table(t) => {
                            out.push(TableReader::new(format!("{}[{i}]", self.key(key)), Some(t)))
                        }
                        v => {
                            self.wrong(
                                p,
                                &format!("{key}[{i}]"),
                                v,
                                &format!("a table ([[{key}]])"),
                            );
                        }
                    }
                }
                out
            }
            Some(v) => {
                self.wrong(p, key, v, &format!("an array of tables ([[{key}]])"));
                Vec::new()
            }
        }
    }

    /// Reports every key of the table that was not asked for. `hint` may explain a key (e.g. one that belongs in
    /// another table); otherwise the closest known key is suggested.
    pub(super) fn finish(self, p: &mut Vec<Problem>, hint: &dyn Fn(&str) -> Option<String>) {
        let Some(table) = self.table else { return };
        for key in table.keys() {
            if self.known.contains(&key.as_str()) {
                continue;
            }
            let message = match hint(key) {
                Some(h) => format!("unknown key; {h}"),
                None => match suggest(key, &self.known) {
                    Some(k) => format!("unknown key; did you mean `{k}`?"),
                    None => {
                        let mut keys: Vec<&str> = self.known.clone();
                        keys.sort_unstable();
                        format!("unknown key; allowed here: {}", keys.join(", "))
                    }
                },
            };
            p.push(Problem::new(self.key(key), message));
        }
    }
}

/// A finite number from an integer or a float, or the message saying why not.
pub(super) fn number_value(v: &Value) -> Result<f64, String> {
    match v {
        Value::Integer(i) => Ok(*i as f64),
        Value::Float(x) if x.is_finite() => Ok(*x),
        Value::Float(_) => Err("expected a finite number".to_string()),
        v => Err(format!("expected a number, found {}", type_name(v))),
    }
}

/// "a string", "an integer", ... for messages.
pub(super) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a datetime",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// A value as TOML, shortened to [`MAX_QUOTED_CHARS`].
pub(super) fn quote(v: &Value) -> String {
    let s = v.to_string().replace('\n', " ");
    if s.chars().count() <= MAX_QUOTED_CHARS {
        s
    } else {
        let head: String = s.chars().take(MAX_QUOTED_CHARS).collect();
        format!("{head}...")
    }
}

/// The candidate closest to `word` (optimal string alignment distance, case-insensitive), if it is close enough
/// to be a likely typo: at most 2 edits and fewer than the candidate's length, or one containing the other.
pub(super) fn suggest<'c>(word: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let w = word.to_lowercase();
    let mut best: Option<(usize, &'c str)> = None;
    for &c in candidates {
        let d = edit_distance(&w, &c.to_lowercase());
        let close = (d <= 2 && d < c.chars().count())
            || (w.len() >= 3 && (c.contains(w.as_str()) || w.contains(c)));
        if close && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// Optimal string alignment distance: insertions, deletions, substitutions and adjacent transpositions.
pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for i in 0..=a.len() {
        d[i * w] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(w) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_transpositions_once() {
        assert_eq!(edit_distance("sovler", "solver"), 1);
        assert_eq!(edit_distance("spaceing", "spacing"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn suggestions_are_close_keys_only() {
        assert_eq!(suggest("end_tme", &["cfl", "end_time"]), Some("end_time"));
        assert_eq!(
            suggest("youngs", &["density", "youngs_modulus"]),
            Some("youngs_modulus")
        );
        assert_eq!(suggest("zzz", &["cfl", "end_time"]), None);
    }
}
