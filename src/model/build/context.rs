//! The posture file being built: errors located at their line through the line index, and numbers
//! checked for plausibility.

use std::path::Path;

use super::located::key_error;
use crate::model::error::LoadError;
use crate::model::yaml_index::YamlIndex;
use crate::model::*;

/// Errors in the posture file, located through the line index.
pub(super) struct Posture<'a> {
    pub(super) path: &'a Path,
    pub(super) text: &'a str,
    pub(super) index: YamlIndex,
    /// Force–deflection tables met while reading springs (a spring refers to one by index).
    pub(super) tables: std::cell::RefCell<Vec<ForceTable>>,
}

impl Posture<'_> {
    /// An error at the line of `key` (a dotted path). The line index only understands block style; when it
    /// has not seen the key (flow-style documents, odd indentation), the first line that mentions the key's
    /// last name is used, and line 1 as the last resort: every error must carry a line.
    pub(super) fn err(&self, key: &str, msg: impl Into<String>) -> LoadError {
        key_error(self.path, self.text, &self.index, key, msg)
    }

    /// A finite number of plausible size. Huge values (`1e308`) are rejected along with inf and NaN: they
    /// are typing or unit errors, and products of them overflow to inf/NaN inside the mechanics, where no
    /// line is known any more (a NaN stiffness matrix makes the equilibrium solve spin forever).
    pub(super) fn number(&self, key: &str, v: f64, q: Quantity) -> Result<f64, LoadError> {
        let (max, unit) = q.limit();
        if !v.is_finite() {
            Err(self
                .err(key, format!("`{key}` is {v}, not a finite number"))
                .hint(format!(
                    "write a plain number ({unit}); YAML's .inf and .nan are not allowed"
                )))
        } else if v.abs() > max {
            Err(self
                .err(key, format!("`{key}` is {v:e} {unit}, implausibly large"))
                .hint(format!(
                    "|value| must be at most {max:e} {unit}; check the units"
                )))
        } else {
            Ok(v)
        }
    }

    /// All three entries of an `[x, y, z]` list (y is ignored, but must be a sane number too).
    pub(super) fn point(&self, key: &str, p: [f64; 3]) -> Result<[f64; 2], LoadError> {
        for v in p {
            self.number(key, v, Quantity::Length)?;
        }
        Ok([p[0], p[2]])
    }
}

/// Largest stiffness (N/m, N·m/rad) or damping accepted: far stiffer than any tissue or seat, and small
/// enough that stiffness × deflection × coordinates cannot overflow.
pub(super) const MAX_SPRING: f64 = 1e12;

/// What a posture number is, for its plausibility limit.
#[derive(Clone, Copy)]
pub(super) enum Quantity {
    /// Metres (positions, points, prismatic coordinates).
    Length,
    /// Degrees (pitches, revolute coordinates).
    Angle,
    /// m/s².
    Acceleration,
}

impl Quantity {
    pub(super) fn limit(self) -> (f64, &'static str) {
        match self {
            Quantity::Length => (crate::model::urdf::MAX_LENGTH, "m"),
            Quantity::Angle => (1e5, "deg"),
            Quantity::Acceleration => (1e3, "m/s²"),
        }
    }
}
