//! The posture file's shape before serde reads it: schema version, unknown keys, duplicate keys,
//! several documents, nesting depth; each refused at its line.

use super::context::*;
use crate::model::error::LoadError;
use crate::model::posture::SCHEMA_VERSION;

/// Deepest flow nesting accepted before serde_yaml sees the text (see `deep_flow_nesting`).
pub(super) const MAX_FLOW_DEPTH: usize = 64;

/// Standard gravity (m/s²), ISO 80000-3 / CGPM 1901.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

pub(super) fn check_schema(p: &Posture, text: &str) -> Result<(), LoadError> {
    let value: serde_yaml::Value =
        serde_yaml::from_str(text).map_err(|e| yaml_error(p.path, p.text, &e))?;
    let schema = value.get("schema").ok_or_else(|| {
        p.err("", "the posture has no `schema:` key")
            .hint(format!("add `schema: {SCHEMA_VERSION}` at the top"))
    })?;
    if schema.as_u64() != Some(SCHEMA_VERSION as u64) {
        return Err(p
            .err("schema", format!("unsupported schema version {schema:?}"))
            .hint(format!("this seatdyn reads schema {SCHEMA_VERSION}")));
    }
    Ok(())
}

use super::located::yaml_error;
