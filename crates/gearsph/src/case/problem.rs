//! What is wrong with a case: each [`Problem`] with its key and value, all of them in one [`CaseError`].

use std::fmt;

/// One thing wrong with a case.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Dotted path of the offending key, e.g. `body[1].material` (bodies and probes by index in file order,
    /// materials by name: `material[steel].density`); empty for a syntax error, which has no key.
    pub key: String,
    /// The offending value as TOML, when there is one.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Problem {
    /// A problem with `key` and no value.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Problem {
        Problem {
            key: key.into(),
            value: None,
            message: message.into(),
        }
    }

    /// A problem with `key` = `value`.
    pub fn with_value(
        key: impl Into<String>,
        value: impl Into<String>,
        message: impl Into<String>,
    ) -> Problem {
        Problem {
            key: key.into(),
            value: Some(value.into()),
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.key.is_empty(), &self.value) {
            (true, _) => write!(f, "{}", self.message),
            (false, Some(v)) => write!(f, "{} = {}: {}", self.key, v, self.message),
            (false, None) => write!(f, "{}: {}", self.key, self.message),
        }
    }
}

/// A case that cannot be used, with every problem found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseError {
    /// Where the case came from: a path or "embedded case NAME".
    pub origin: String,
    /// Every problem, in the order found; never empty.
    pub problems: Vec<Problem>,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.problems.len();
        write!(
            f,
            "invalid case {}: {} problem{}",
            self.origin,
            n,
            if n == 1 { "" } else { "s" }
        )?;
        for p in &self.problems {
            write!(f, "\n  {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for CaseError {}

impl From<CaseError> for crate::AppError {
    fn from(e: CaseError) -> Self {
        crate::AppError::Case(e)
    }
}

/// A TOML syntax error as a problem `line:column: message` (1-based, columns in characters).
pub(super) fn syntax_problem(text: &str, e: &toml::de::Error) -> Problem {
    let message = e.message().trim().replace('\n', "; ");
    match e.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            Problem::new(
                "",
                format!("{line}:{col}: TOML syntax error (line {line}, column {col}): {message}"),
            )
        }
        None => Problem::new("", format!("TOML syntax error: {message}")),
    }
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("a\nbc", 3), (2, 2));
        assert_eq!(line_col("abc", 0), (1, 1));
        assert_eq!(line_col("é=x", 2), (1, 2));
    }
}
