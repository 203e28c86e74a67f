//! Errors located at their line: serde_yaml's messages placed on the line they mean (duplicate keys,
//! second documents), and errors at a dotted key's line through the line index.

use std::path::Path;

use crate::model::error::LoadError;
use crate::model::yaml_index::YamlIndex;

pub(in crate::model) fn yaml_error(path: &Path, text: &str, e: &serde_yaml::Error) -> LoadError {
    let msg = e.to_string();
    // serde_yaml appends " at line L column C"; the location is reported separately.
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    let hint = if msg.contains("unknown field") {
        "keys are case-sensitive; the valid keys are listed above; see docs/model-format.md"
    } else if msg.contains("missing field") {
        "every posture needs schema, name, model, root, joints, supports and inputs; see docs/model-format.md"
    } else if msg.contains("duplicate entry") {
        "a key may appear only once in a mapping: merge or rename the two entries"
    } else if msg.contains("unknown variant") {
        "use one of the values listed above (lower case)"
    } else if msg.contains("invalid type")
        || msg.contains("invalid value")
        || msg.contains("invalid length")
    {
        "numbers are plain decimals (1.5, -2e3), points are [x, y, z], names are plain strings"
    } else if msg.contains("more than one document") {
        "a posture file holds one YAML document: remove the `---` separator and what follows"
    } else if msg.contains("recursion limit") {
        "the document nests too deeply: posture files are at most a few levels deep"
    } else {
        "YAML syntax: indent with spaces (no tabs), put a space after `:` and `-`, quote text that \
         contains `: ` or ` #`; the mistake may be on the line above"
    };
    // serde_yaml reports most errors with a location; the rest are put at the second document's marker
    // (several documents) or at line 1, so that every error has a line.
    let (line, column) = match e.location() {
        // serde_yaml puts a duplicate key at the start of its mapping; point at the second occurrence.
        Some(l) if msg.contains("duplicate entry with key") => {
            match duplicate_key_line(text, &msg, l.line(), l.column()) {
                Some(line) => (line, Some(l.column())),
                None => (l.line(), Some(l.column())),
            }
        }
        Some(l) => (l.line(), Some(l.column())),
        None if msg.contains("more than one document") => (second_document_line(text), None),
        None => (1, None),
    };
    LoadError::at(path, Some(line), column, msg).hint(hint)
}

/// The line of the second `key:` of a block mapping whose keys start at (`line`, `column`), the key being
/// quoted in serde_yaml's `duplicate entry with key "K"` message.
pub(super) fn duplicate_key_line(
    text: &str,
    msg: &str,
    line: usize,
    column: usize,
) -> Option<usize> {
    let key = msg.split("duplicate entry with key ").nth(1)?.trim();
    let key = key.strip_prefix('"')?.strip_suffix('"')?;
    let indent = column.checked_sub(1)?;
    let mut seen = 0;
    for (i, l) in crate::model::yaml_index::yaml_lines(text)
        .enumerate()
        .skip(line.saturating_sub(1))
    {
        let content = l.trim_end();
        let this_indent = content.len() - content.trim_start().len();
        if content.trim().is_empty() || content.trim_start().starts_with('#') {
            continue;
        }
        if this_indent < indent && i + 1 > line {
            break; // the mapping has ended
        }
        let rest = &content[this_indent..];
        let rest = rest.strip_prefix("- ").unwrap_or(rest).trim_start();
        let after = [key.to_string(), format!("\"{key}\""), format!("'{key}'")]
            .into_iter()
            .find_map(|k| rest.strip_prefix(k.as_str()).map(str::to_string));
        if this_indent == indent && after.is_some_and(|a| a.trim_start().starts_with(':')) {
            seen += 1;
            if seen == 2 {
                return Some(i + 1);
            }
        }
    }
    None
}

/// The line of the second YAML document's start (`---`), or 1.
pub(super) fn second_document_line(text: &str) -> usize {
    let mut seen_content = false;
    for (i, l) in crate::model::yaml_index::yaml_lines(text).enumerate() {
        let t = l.trim();
        if t.starts_with("---") || t.starts_with("...") {
            if seen_content {
                return i + 1;
            }
        } else if !(t.is_empty() || t.starts_with('#') || t.starts_with('%')) {
            seen_content = true;
        }
    }
    1
}

/// The first line that mentions the last name of `key` followed by a colon, or 1.
/// An error at the line of `key` (a dotted path) of the YAML file `path` (see `Posture::err`).
pub(in crate::model) fn key_error(
    path: &Path,
    text: &str,
    index: &YamlIndex,
    key: &str,
    msg: impl Into<String>,
) -> LoadError {
    let (line, column) = match index.find(key) {
        Some((l, c)) => (l, Some(c)),
        None => (fallback_line(text, key), None),
    };
    LoadError::at(path, Some(line), column, msg)
}

pub(super) fn fallback_line(text: &str, key: &str) -> usize {
    let name = key
        .rsplit('.')
        .find(|p| !p.is_empty() && !p.bytes().all(|b| b.is_ascii_digit()))
        .unwrap_or("");
    if name.is_empty() {
        return 1;
    }
    crate::model::yaml_index::yaml_lines(text)
        .position(|l| {
            l.match_indices(name)
                .any(|(i, _)| l[i + name.len()..].trim_start().starts_with(':'))
        })
        .map_or(1, |i| i + 1)
}
