//! Excitation errors: each names the spec (or file and line), says what is wrong and lists the valid options.

use std::path::PathBuf;

/// A `--excitation` spec (or the record file it names) that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExcitationError {
    /// The spec is not `CHANNEL:DIR=KIND(key=value,...)`.
    #[error("excitation `{spec}`: {message}\n  hint: write CHANNEL:DIR=KIND(key=value,...), e.g. seat:z=sine(freq=4,accel=1.0)")]
    Syntax {
        /// The spec as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// The model has no such (channel, direction) input.
    #[error("excitation `{spec}`: the model has no input `{input}`\n  hint: {}", inputs_hint(.valid))]
    UnknownInput {
        /// The spec as given.
        spec: String,
        /// The `channel:direction` named.
        input: String,
        /// The model's inputs (`channel:direction`, model order).
        valid: Vec<String>,
    },
    /// The signal holds frequencies above the Nyquist frequency of the time step.
    #[error("excitation `{spec}` reaches {frequency_hz} Hz, above the Nyquist frequency {} Hz of the time step {dt:e} s: it would alias\n  hint: use --dt {} or smaller (at least 10 steps per period of the highest frequency is better: --dt {})", 0.5 / dt, 0.5 / frequency_hz, 0.1 / frequency_hz)]
    AboveNyquist {
        /// The signal's spec.
        spec: String,
        /// Its highest frequency (Hz).
        frequency_hz: f64,
        /// The time step (s).
        dt: f64,
    },
    /// Two specs excite the same input.
    #[error("excitation `{spec}`: input `{input}` is already excited by `{previous}`\n  hint: give one --excitation per (channel, direction)")]
    DuplicateInput {
        /// The spec as given.
        spec: String,
        /// The `channel:direction` named twice.
        input: String,
        /// The earlier spec for it.
        previous: String,
    },
    /// The KIND is not one of the known ones.
    #[error(
        "excitation `{spec}`: unknown kind `{kind}`\n  hint: valid kinds are {}",
        super::kind::Kind::names()
    )]
    UnknownKind {
        /// The spec as given.
        spec: String,
        /// The kind named.
        kind: String,
    },
    /// A required key is missing.
    #[error("excitation `{spec}`: {kind} needs `{key}`\n  hint: {usage}")]
    MissingKey {
        /// The spec as given.
        spec: String,
        /// The kind.
        kind: String,
        /// The missing key.
        key: String,
        /// The kind's usage, listing its keys.
        usage: String,
    },
    /// A key the kind does not take (or a key given twice).
    #[error("excitation `{spec}`: {message}\n  hint: {usage}")]
    BadKey {
        /// The spec as given.
        spec: String,
        /// What is wrong (unknown or repeated key).
        message: String,
        /// The kind's usage, listing its keys.
        usage: String,
    },
    /// A value that does not parse or is out of range.
    #[error("excitation `{spec}`: `{key}={value}`: expected {expected}")]
    BadValue {
        /// The spec as given.
        spec: String,
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What is expected (type, range, unit).
        expected: String,
    },
    /// Values that are each fine but do not fit together (e.g. ramps longer than the duration).
    #[error("excitation `{spec}`: {message}\n  hint: {hint}")]
    Inconsistent {
        /// The spec as given.
        spec: String,
        /// What is wrong.
        message: String,
        /// How to fix it.
        hint: String,
    },
    /// A `file(...)` record that cannot be read or used; `line` is 1-based.
    #[error("{}: {message}{}", location(.path, *.line), hint.as_ref().map(|h| format!("\n  hint: {h}")).unwrap_or_default())]
    Record {
        /// The spec as given.
        spec: String,
        /// The file (resolved).
        path: PathBuf,
        /// The line, when the problem is on one.
        line: Option<usize>,
        /// What is wrong.
        message: String,
        /// How to fix it, when there is something useful to say.
        hint: Option<String>,
    },
}

fn inputs_hint(valid: &[String]) -> String {
    if valid.is_empty() {
        "this model has no inputs (list them under `inputs:` in the posture, e.g. `seat: [z, x]`)"
            .into()
    } else {
        format!("this model's inputs are {}", valid.join(", "))
    }
}

fn location(path: &std::path::Path, line: Option<usize>) -> String {
    match line {
        Some(l) => format!("{}:{l}", path.display()),
        None => path.display().to_string(),
    }
}
