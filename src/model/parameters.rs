//! Named spring parameters of a posture, for studies and fitting: `joints.<joint>.<stiffness|damping>` and
//! `couplings.<coupling>.<normal|shear|pitch>.<stiffness|damping>` and
//! `couplings.<coupling>.<normal|shear>.series.<stiffness|damping>` (couplings by name; a friction law in
//! series has `…series.<stiffness|slip_velocity>`). A [`Parameter`] reads
//! and sets its value on a loaded [`Model`], and [`rewrite_posture`] writes new values into the posture's
//! text in place, so every other line and comment of the file survives.

use std::path::Path;

use super::error::{name_list, LoadError};
use super::yaml_index::{yaml_lines, YamlIndex};
use super::{Model, Spring};

/// Which number of a spring law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `stiffness` (N/m or N·m/rad).
    Stiffness,
    /// `damping` (N·s/m or N·m·s/rad).
    Damping,
    /// `slip_velocity` of a friction law in series (m/s).
    SlipVelocity,
}

/// Which spring of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringRef {
    /// `model.joint_springs[i]`.
    Joint(usize),
    /// `model.couplings[i]`, component 0 normal, 1 shear, 2 pitch.
    Coupling(usize, usize),
    /// The series element of `model.couplings[i]`'s component (0 normal, 1 shear).
    Series(usize, usize),
}

const COMPONENTS: [&str; 3] = ["normal", "shear", "pitch"];

/// One addressable spring parameter of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The path as users write it: `joints.lumbar.stiffness`, `couplings.ischial.normal.damping`.
    pub path: String,
    /// The spring.
    pub spring: SpringRef,
    /// The number.
    pub field: Field,
}

/// Every parameter path of `model`, in file order. A coupling direction without a spring, and the
/// stiffness of a force–deflection table (a curve, not one number), are not parameters.
pub fn list(model: &Model) -> Vec<Parameter> {
    let mut out = Vec::new();
    let push = |out: &mut Vec<Parameter>, prefix: String, spring: SpringRef, s: &Spring| {
        if s.table.is_none() {
            out.push(Parameter {
                path: format!("{prefix}.stiffness"),
                spring,
                field: Field::Stiffness,
            });
        }
        out.push(Parameter {
            path: format!("{prefix}.damping"),
            spring,
            field: Field::Damping,
        });
    };
    for (i, j) in model.joint_springs.iter().enumerate() {
        let name = &model.dofs[j.dof].name;
        push(
            &mut out,
            format!("joints.{name}"),
            SpringRef::Joint(i),
            &j.spring,
        );
    }
    for (i, c) in model.couplings.iter().enumerate() {
        for (k, s) in [&c.normal, &c.shear, &c.pitch].into_iter().enumerate() {
            let prefix = format!("couplings.{}.{}", c.name, COMPONENTS[k]);
            if *s != Spring::NONE {
                push(&mut out, prefix.clone(), SpringRef::Coupling(i, k), s);
            }
            if let Some(series) = c.series.get(k).copied().flatten() {
                let law = Spring {
                    stiffness: series.stiffness,
                    damping: series.damping,
                    ..Spring::NONE
                };
                if series.friction.is_some() {
                    out.push(Parameter {
                        path: format!("{prefix}.series.stiffness"),
                        spring: SpringRef::Series(i, k),
                        field: Field::Stiffness,
                    });
                    out.push(Parameter {
                        path: format!("{prefix}.series.slip_velocity"),
                        spring: SpringRef::Series(i, k),
                        field: Field::SlipVelocity,
                    });
                } else {
                    push(
                        &mut out,
                        format!("{prefix}.series"),
                        SpringRef::Series(i, k),
                        &law,
                    );
                }
            }
        }
    }
    out
}

/// Why a parameter path or its new value is not accepted.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ParameterError {
    /// The path names nothing in this model.
    #[error("`{path}` is not a parameter of posture {posture}\n  hint: valid paths: {valid}")]
    Unknown {
        /// The path given.
        path: String,
        /// The posture file.
        posture: String,
        /// The valid paths.
        valid: String,
    },
    /// A value out of the law's range (stiffness > 0, damping ≥ 0, finite).
    #[error(
        "`{path}` = {value}: a stiffness must be positive and a damping at least 0, both finite"
    )]
    Value {
        /// The path.
        path: String,
        /// The value refused.
        value: f64,
    },
    /// The posture text has no plain number where the value should be (the line index did not find it).
    #[error("{0}")]
    Text(LoadError),
}

impl Parameter {
    /// The parameter `path` of `model`, or an error listing the valid paths.
    pub fn find(model: &Model, path: &str) -> Result<Parameter, ParameterError> {
        let all = list(model);
        all.iter()
            .find(|p| p.path == path)
            .cloned()
            .ok_or_else(|| ParameterError::Unknown {
                path: path.to_string(),
                posture: model.posture_file.display().to_string(),
                valid: name_list(all.iter().map(|p| p.path.as_str())),
            })
    }

    /// Its (stiffness, damping) pair in `model`.
    fn values<'a>(&self, model: &'a mut Model) -> (&'a mut f64, &'a mut f64) {
        let law = match self.spring {
            SpringRef::Joint(i) => &mut model.joint_springs[i].spring,
            SpringRef::Coupling(i, k) => {
                let c = &mut model.couplings[i];
                [&mut c.normal, &mut c.shear, &mut c.pitch]
                    .into_iter()
                    .nth(k)
                    .expect("component index < 3")
            }
            SpringRef::Series(i, k) => {
                let s = model.couplings[i].series[k]
                    .as_mut()
                    .expect("a series parameter is listed only where the element exists");
                // A friction law's second number is its slip velocity (listed only with friction).
                return match s.friction.as_mut() {
                    Some(f) if self.field == Field::SlipVelocity => {
                        (&mut s.stiffness, &mut f.slip_velocity)
                    }
                    _ => (&mut s.stiffness, &mut s.damping),
                };
            }
        };
        (&mut law.stiffness, &mut law.damping)
    }

    /// Its value in `model` (SI).
    pub fn get(&self, model: &Model) -> f64 {
        let (k, c) = match self.spring {
            SpringRef::Joint(i) => {
                let s = &model.joint_springs[i].spring;
                (s.stiffness, s.damping)
            }
            SpringRef::Coupling(i, k) => {
                let c = &model.couplings[i];
                let s = [&c.normal, &c.shear, &c.pitch][k];
                (s.stiffness, s.damping)
            }
            SpringRef::Series(i, k) => {
                model.couplings[i].series[k].map_or((0.0, 0.0), |s| match s.friction {
                    Some(f) if self.field == Field::SlipVelocity => (s.stiffness, f.slip_velocity),
                    _ => (s.stiffness, s.damping),
                })
            }
        };
        match self.field {
            Field::Stiffness => k,
            Field::Damping | Field::SlipVelocity => c,
        }
    }

    /// Refuses a value out of its law's range (stiffness > 0, damping ≥ 0, finite).
    pub fn check_value(&self, value: f64) -> Result<(), ParameterError> {
        let ok = value.is_finite()
            && match self.field {
                Field::Stiffness | Field::SlipVelocity => value > 0.0,
                Field::Damping => value >= 0.0,
            };
        if ok {
            Ok(())
        } else {
            Err(ParameterError::Value {
                path: self.path.clone(),
                value,
            })
        }
    }

    /// Sets it in `model` (SI). The caller keeps values in range (stiffness > 0, damping ≥ 0).
    pub fn set(&self, model: &mut Model, value: f64) {
        let (k, c) = self.values(model);
        match self.field {
            Field::Stiffness => *k = value,
            Field::Damping | Field::SlipVelocity => *c = value,
        }
    }

    /// Its key path in the posture text, as the line index records it (couplings by position:
    /// `couplings.0.normal.stiffness`).
    pub fn yaml_key(&self, model: &Model) -> String {
        let field = match self.field {
            Field::Stiffness => "stiffness",
            Field::Damping => "damping",
            Field::SlipVelocity => "slip_velocity",
        };
        match self.spring {
            SpringRef::Joint(i) => {
                format!(
                    "joints.{}.{field}",
                    model.dofs[model.joint_springs[i].dof].name
                )
            }
            SpringRef::Coupling(i, k) => format!("couplings.{i}.{}.{field}", COMPONENTS[k]),
            SpringRef::Series(i, k) => format!("couplings.{i}.{}.series.{field}", COMPONENTS[k]),
        }
    }
}

/// One value to write into a posture text.
#[derive(Debug, Clone)]
pub struct Edit {
    /// Key path in the text (see [`Parameter::yaml_key`]; `model` for the URDF path).
    pub key: String,
    /// The new value, as it should appear in the file.
    pub value: String,
    /// A note for the end of the line (without `#`); notes of one line are joined with `; `.
    pub note: String,
}

/// `text` (the posture at `path`) with each edit's value replaced in place and its note appended to the
/// line as a comment; every other line, and every comment, is kept. The value must be a plain scalar
/// (number or unquoted/quoted string) after `key:`, in block (`stiffness: 1e3`) or one-level flow style
/// (`{ stiffness: 1e3, damping: 40 }`); a key the line index cannot place exactly is an error with the
/// line it found and a hint. Returns the new text and, per edit, the old value's text.
pub fn rewrite_posture(
    path: &Path,
    text: &str,
    edits: &[Edit],
) -> Result<(String, Vec<String>), LoadError> {
    let index = YamlIndex::new(text);
    let mut lines: Vec<String> = yaml_lines(text).map(str::to_string).collect();
    let mut notes: Vec<Vec<String>> = vec![Vec::new(); lines.len()];
    let mut old = Vec::new();
    let mut spans = Vec::new();
    for e in edits {
        let last = e.key.rsplit('.').next().unwrap_or(&e.key);
        let not_found = |line: Option<usize>| {
            LoadError::at(
                path,
                line,
                None,
                format!("cannot find the value of `{}` in the text", e.key),
            )
            .hint(format!(
                "write it as a plain `{last}: <number>` (block style or a one-line `{{ ... }}`)"
            ))
        };
        let (line, column) = index.find(&e.key).ok_or_else(|| not_found(None))?;
        let l = &lines[line - 1];
        // The index falls back to an ancestor for keys it has not seen: make sure this is the key itself.
        // (Columns are byte offsets + 1.)
        let start = column - 1;
        if !l
            .get(start..)
            .is_some_and(|k| k.starts_with(last) && k[last.len()..].trim_start().starts_with(':'))
        {
            return Err(not_found(Some(line)));
        }
        let after_key = start + last.len();
        let colon = after_key
            + l[after_key..]
                .find(':')
                .ok_or_else(|| not_found(Some(line)))?;
        let v0 = colon + 1 + (l[colon + 1..].len() - l[colon + 1..].trim_start().len());
        let v1 = v0 + scalar_len(&l[v0..]);
        if v1 == v0 {
            return Err(not_found(Some(line)));
        }
        old.push(l[v0..v1].to_string());
        spans.push((line - 1, v0, v1, &e.value));
        if !e.note.is_empty() {
            notes[line - 1].push(e.note.clone());
        }
    }
    // Replace from the right, so that earlier byte offsets on the same line stay valid.
    spans.sort_by_key(|&(line, v0, _, _)| std::cmp::Reverse((line, v0)));
    for (line, v0, v1, value) in spans {
        lines[line].replace_range(v0..v1, value);
    }
    let mut out = String::with_capacity(text.len() + 200);
    for (l, n) in lines.iter().zip(&notes) {
        if n.is_empty() {
            out.push_str(l);
        } else {
            // The note goes before an existing comment, which is kept after it.
            let (content, comment) = split_comment(l);
            out.push_str(content.trim_end());
            out.push_str("  # ");
            out.push_str(&n.join("; "));
            if let Some(c) = comment {
                out.push_str(" — ");
                out.push_str(c.trim_start_matches('#').trim());
            }
        }
        out.push('\n');
    }
    Ok((out, old))
}

/// Length of the scalar at the start of `s`: a quoted string, or text up to `,`, `}`, `]` or a comment.
fn scalar_len(s: &str) -> usize {
    if let Some(q @ ('"' | '\'')) = s.chars().next() {
        return s[1..].find(q).map_or(0, |e| e + 2);
    }
    let end = s
        .char_indices()
        .find(|&(i, c)| ",}]".contains(c) || (c == '#' && i > 0 && s[..i].ends_with(' ')))
        .map_or(s.len(), |(i, _)| i);
    s[..end].trim_end().len()
}

/// A line's content and its comment (`#` at the start or after whitespace, outside quotes).
fn split_comment(line: &str) -> (&str, Option<&str>) {
    let (mut single, mut double, mut prev) = (false, false, ' ');
    for (i, c) in line.char_indices() {
        match c {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev.is_whitespace() => {
                return (&line[..i], Some(&line[i..]))
            }
            _ => {}
        }
        prev = c;
    }
    (line, None)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "model: ../m.urdf   # the body\njoints:\n  lumbar: { stiffness: 1.5e3, damping: 40.0 }  # ASSUMED\n  neck:\n    stiffness: 300\n    damping: 8\n";

    fn edit(key: &str, value: &str, note: &str) -> Edit {
        Edit {
            key: key.into(),
            value: value.into(),
            note: note.into(),
        }
    }

    #[test]
    fn rewrites_flow_and_block_values_in_place_and_keeps_comments() {
        let (t, old) = rewrite_posture(
            Path::new("p.yaml"),
            DOC,
            &[
                edit("joints.lumbar.damping", "4.5e1", "fitted (was 40.0)"),
                edit("joints.lumbar.stiffness", "1.25e3", "fitted (was 1.5e3)"),
                edit("joints.neck.stiffness", "2.5e2", "fitted (was 300)"),
                edit("model", "../../m.urdf", ""),
            ],
        )
        .unwrap();
        assert_eq!(old, ["40.0", "1.5e3", "300", "../m.urdf"]);
        assert_eq!(
            t,
            "model: ../../m.urdf   # the body\njoints:\n  lumbar: { stiffness: 1.25e3, damping: 4.5e1 }  # fitted (was 40.0); fitted (was 1.5e3) — ASSUMED\n  neck:\n    stiffness: 2.5e2  # fitted (was 300)\n    damping: 8\n"
        );
        let v: serde_yaml::Value = serde_yaml::from_str(&t).unwrap();
        assert_eq!(v["joints"]["lumbar"]["damping"].as_f64(), Some(45.0));
    }

    #[test]
    fn a_key_the_index_cannot_place_is_an_error_with_a_line() {
        let e = rewrite_posture(
            Path::new("p.yaml"),
            DOC,
            &[edit("joints.hip.damping", "1", "")],
        )
        .unwrap_err();
        assert_eq!(e.location.line, Some(2), "{e}");
        assert!(e.hint.is_some());
    }
}
