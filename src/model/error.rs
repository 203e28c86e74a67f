//! Load errors: every one names the file and the line (and column where known), says what is wrong and how
//! to fix it. The CLI only renders them.

use std::fmt;
use std::path::PathBuf;

/// Where in which file a problem is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, as the user named it (or as resolved from the posture's `model:` key).
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        Ok(())
    }
}

/// A model or posture file that cannot be loaded: what, where, and a hint.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{location}: {message}{}", hint.as_ref().map(|h| format!("\n  hint: {h}")).unwrap_or_default())]
pub struct LoadError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong.
    pub message: String,
    /// How to fix it (valid names, allowed ranges), when there is something useful to say.
    pub hint: Option<String>,
}

impl LoadError {
    /// An error at `file:line:column`.
    pub fn at(
        file: impl Into<PathBuf>,
        line: Option<usize>,
        column: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        LoadError {
            location: Location {
                file: file.into(),
                line,
                column,
            },
            message: message.into(),
            hint: None,
        }
    }

    /// Adds a hint.
    pub fn hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

/// "`a`, `b`, `c`" for hints listing the valid names.
pub fn name_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.into_iter().map(|n| format!("`{n}`")).collect();
    if v.is_empty() {
        "(none)".to_string()
    } else {
        v.join(", ")
    }
}

/// A number for a message: as written when short, in scientific notation when its positional form would
/// spell out dozens of digits (1e308 is not printed with 309).
pub fn shown(v: f64) -> String {
    let positional = v.to_string();
    if positional.len() <= 12 {
        positional
    } else {
        format!("{v:e}")
    }
}
