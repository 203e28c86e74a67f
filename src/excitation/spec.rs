//! The `KIND(key=value,...)` part of a spec: kinds, their keys, and typed, range-checked values.

use super::error::ExcitationError;
use super::kind::Kind;

/// What a number must satisfy.
#[derive(Clone, Copy)]
pub(crate) enum Range {
    /// Any finite value.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
}

impl Range {
    /// Whether `x` is in the range (never a NaN or an infinity).
    pub fn accepts(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Range::Finite => true,
                Range::Positive => x > 0.0,
                Range::NonNegative => x >= 0.0,
            }
    }

    /// What a value of this range in `unit` is, for messages: `a number > 0 (Hz)`.
    pub fn expected(self, unit: &str) -> String {
        let what = match self {
            Range::Finite => "a finite number",
            Range::Positive => "a number > 0",
            Range::NonNegative => "a number ≥ 0",
        };
        if unit.is_empty() {
            what.to_string()
        } else {
            format!("{what} ({unit})")
        }
    }
}

/// Whether a band (A, B) is usable: finite, 0 < A < B.
pub(crate) fn band_accepts((a, b): (f64, f64)) -> bool {
    a.is_finite() && b.is_finite() && a > 0.0 && a < b
}

/// What a band in `unit` is, for messages.
pub(crate) fn band_expected(unit: &str) -> String {
    format!("A:B with 0 < A < B ({unit})")
}

/// An `Inconsistent` error on `spec`: values that are each fine but do not fit together.
pub(crate) fn inconsistent(
    spec: &str,
    message: impl Into<String>,
    hint: impl Into<String>,
) -> ExcitationError {
    ExcitationError::Inconsistent {
        spec: spec.to_string(),
        message: message.into(),
        hint: hint.into(),
    }
}

/// A parsed `KIND(key=value,...)`, checked against the kind's keys.
pub(crate) struct Args<'a> {
    /// The whole spec as the user gave it (for messages).
    pub spec: &'a str,
    pub kind: Kind,
    pairs: Vec<(&'a str, &'a str)>,
}

impl<'a> Args<'a> {
    /// Parses `text` (`KIND(key=value,...)`); `spec` is the whole spec, quoted in errors.
    pub fn parse(spec: &'a str, text: &'a str) -> Result<Args<'a>, ExcitationError> {
        let text = text.trim();
        let syntax = |message: String| ExcitationError::Syntax {
            spec: spec.to_string(),
            message,
        };
        let (name, body) = match text.find('(') {
            Some(open) => {
                if !text.ends_with(')') {
                    return Err(syntax(format!("`{text}` does not end with `)`")));
                }
                (text[..open].trim(), &text[open + 1..text.len() - 1])
            }
            None => (text, ""),
        };
        if name.is_empty() {
            return Err(syntax("no kind before `(`".into()));
        }
        let kind = Kind::from_name(name).ok_or_else(|| ExcitationError::UnknownKind {
            spec: spec.to_string(),
            kind: name.to_string(),
        })?;
        if !text.contains('(') {
            return Err(syntax(format!(
                "`{name}` needs its parameters in parentheses: {}",
                kind.usage()
            )));
        }
        let mut pairs: Vec<(&str, &str)> = Vec::new();
        for item in body.split(',') {
            let item = item.trim();
            if item.is_empty() {
                continue;
            }
            let Some((key, value)) = item.split_once('=') else {
                return Err(syntax(format!("`{item}` is not key=value")));
            };
            let (key, value) = (key.trim(), value.trim());
            let bad_key = |message: String| ExcitationError::BadKey {
                spec: spec.to_string(),
                message,
                usage: kind.usage().to_string(),
            };
            if !kind.keys().contains(&key) {
                return Err(bad_key(format!(
                    "{} does not take `{key}` (its keys are {})",
                    kind.name(),
                    kind.keys().join(", ")
                )));
            }
            if pairs.iter().any(|(k, _)| *k == key) {
                return Err(bad_key(format!("`{key}` is given twice")));
            }
            pairs.push((key, value));
        }
        Ok(Args { spec, kind, pairs })
    }

    /// The raw text of `key`, if given.
    pub fn raw(&self, key: &str) -> Option<&'a str> {
        self.pairs.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    }

    /// The raw text of a required `key`.
    pub fn required(&self, key: &str) -> Result<&'a str, ExcitationError> {
        self.raw(key).ok_or_else(|| ExcitationError::MissingKey {
            spec: self.spec.to_string(),
            kind: self.kind.name().to_string(),
            key: key.to_string(),
            usage: self.kind.usage().to_string(),
        })
    }

    /// A `BadValue` error for `key`.
    pub fn bad(&self, key: &str, value: &str, expected: impl Into<String>) -> ExcitationError {
        ExcitationError::BadValue {
            spec: self.spec.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    fn number(
        &self,
        key: &str,
        value: &str,
        range: Range,
        unit: &str,
    ) -> Result<f64, ExcitationError> {
        let expected = range.expected(unit);
        let x: f64 = value
            .parse()
            .map_err(|_| self.bad(key, value, expected.clone()))?;
        if range.accepts(x) {
            Ok(x)
        } else {
            Err(self.bad(key, value, expected))
        }
    }

    /// A required number.
    pub fn f64(&self, key: &str, range: Range, unit: &str) -> Result<f64, ExcitationError> {
        let value = self.required(key)?;
        self.number(key, value, range, unit)
    }

    /// An optional number.
    pub fn f64_or(
        &self,
        key: &str,
        range: Range,
        unit: &str,
    ) -> Result<Option<f64>, ExcitationError> {
        self.raw(key)
            .map(|v| self.number(key, v, range, unit))
            .transpose()
    }

    /// A required unsigned integer.
    pub fn u64(&self, key: &str) -> Result<u64, ExcitationError> {
        let value = self.required(key)?;
        value
            .parse()
            .map_err(|_| self.bad(key, value, "an integer ≥ 0"))
    }

    /// A required `A:B` pair of numbers > 0 with A < B.
    pub fn band(&self, key: &str, unit: &str) -> Result<(f64, f64), ExcitationError> {
        let value = self.required(key)?;
        let expected = band_expected(unit);
        let (a, b) = value
            .split_once(':')
            .ok_or_else(|| self.bad(key, value, expected.clone()))?;
        let parse =
            |s: &str| -> Option<f64> { s.trim().parse::<f64>().ok().filter(|x| x.is_finite()) };
        match (parse(a), parse(b)) {
            (Some(a), Some(b)) if band_accepts((a, b)) => Ok((a, b)),
            _ => Err(self.bad(key, value, expected)),
        }
    }

    /// An optional choice among `choices` (the first is the default).
    pub fn choice(
        &self,
        key: &str,
        choices: &[&'static str],
    ) -> Result<&'static str, ExcitationError> {
        match self.raw(key) {
            None => Ok(choices[0]),
            Some(v) => choices
                .iter()
                .find(|c| **c == v)
                .copied()
                .ok_or_else(|| self.bad(key, v, format!("one of {}", choices.join(", ")))),
        }
    }

    /// A required non-empty string.
    pub fn text(&self, key: &str) -> Result<&'a str, ExcitationError> {
        let value = self.required(key)?;
        if value.is_empty() {
            Err(self.bad(key, value, "a non-empty value"))
        } else {
            Ok(value)
        }
    }
}
