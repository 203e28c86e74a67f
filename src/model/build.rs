//! Building a [`Model`] from a posture file and its URDF: every cross-reference and value is checked here,
//! and every error points at the offending line.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::error::{name_list, shown, LoadError};
use super::posture::{
    DirectionSpec, PostureFile, PreloadSpec, RootSpec, SpringSpec, SCHEMA_VERSION,
};
use super::urdf::{UrdfJointKind, UrdfTree};
use super::yaml_index::YamlIndex;
use super::*;
use crate::planar::Pose2;

/// Errors in the posture file, located through the line index.
struct Posture<'a> {
    path: &'a Path,
    text: &'a str,
    index: YamlIndex,
    /// Force–deflection tables met while reading springs (a spring refers to one by index).
    tables: std::cell::RefCell<Vec<ForceTable>>,
}

impl Posture<'_> {
    /// An error at the line of `key` (a dotted path). The line index only understands block style; when it
    /// has not seen the key (flow-style documents, odd indentation), the first line that mentions the key's
    /// last name is used, and line 1 as the last resort: every error must carry a line.
    fn err(&self, key: &str, msg: impl Into<String>) -> LoadError {
        key_error(self.path, self.text, &self.index, key, msg)
    }

    /// A finite number of plausible size. Huge values (`1e308`) are rejected along with inf and NaN: they
    /// are typing or unit errors, and products of them overflow to inf/NaN inside the mechanics, where no
    /// line is known any more (a NaN stiffness matrix makes the equilibrium solve spin forever).
    fn number(&self, key: &str, v: f64, q: Quantity) -> Result<f64, LoadError> {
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
    fn point(&self, key: &str, p: [f64; 3]) -> Result<[f64; 2], LoadError> {
        for v in p {
            self.number(key, v, Quantity::Length)?;
        }
        Ok([p[0], p[2]])
    }

    /// A joint spring: stiffness > 0 (a joint held by damping alone has no equilibrium).
    fn spring(&self, key: &str, s: &SpringSpec) -> Result<Spring, LoadError> {
        self.law(key, s, false)
    }

    /// A coupling component, which may be a pure damper (stiffness 0, damping > 0): Cho & Yoon (2001)
    /// print kR1 = 0 with cR1 = 2576.5 N·m·s/rad at the hip bushing.
    fn component(&self, key: &str, s: &SpringSpec) -> Result<Spring, LoadError> {
        self.law(key, s, true)
    }

    fn law(&self, key: &str, s: &SpringSpec, damper_allowed: bool) -> Result<Spring, LoadError> {
        let bad = |k: &str, v: f64, what: &str, hint: &str| {
            self.err(
                &format!("{key}.{k}"),
                format!("`{key}`: {k} {} {what}", shown(v)),
            )
            .hint(hint.to_string())
        };
        let units = "N/m for translation, N·m/rad for rotation; remove the block for no spring";
        if !(s.damping.is_finite() && s.damping >= 0.0 && s.damping <= MAX_SPRING) {
            return Err(bad(
                "damping",
                s.damping,
                &format!("must be finite and ≥ 0 (at most {MAX_SPRING:e})"),
                "N·s/m for translation, N·m·s/rad for rotation",
            ));
        }
        let (stiffness, table) = match (s.stiffness, &s.table) {
            (Some(k), None) => {
                let pure_damper = damper_allowed && k == 0.0 && s.damping > 0.0;
                if !(pure_damper || (k.is_finite() && k > 0.0 && k <= MAX_SPRING)) {
                    let also = if damper_allowed { ", or 0 with damping > 0 (a pure damper)" } else { "" };
                    return Err(bad("stiffness", k, &format!("must be finite and > 0 (at most {MAX_SPRING:e}){also}"), units));
                }
                (k, None)
            }
            (None, Some(points)) => {
                let (table, slope) = self.table(key, points)?;
                self.tables.borrow_mut().push(table);
                (slope, Some(self.tables.borrow().len() - 1))
            }
            _ => {
                return Err(self
                    .err(key, format!("`{key}` needs exactly one of `stiffness` or `table`"))
                    .hint("e.g. `{ stiffness: 4.0e4, damping: 700 }` or `{ table: [[-0.01, -600], [0, 0], [0.01, 300]], damping: 700 }`"))
            }
        };
        let cubic = s.cubic.unwrap_or(0.0);
        if !(cubic.is_finite() && cubic.abs() <= 1e20) || (cubic != 0.0 && table.is_some()) {
            return Err(bad(
                "cubic",
                cubic,
                "must be a finite number, and only with `stiffness`",
                "f = stiffness·δ + cubic·δ³; negative values soften",
            ));
        }
        Ok(Spring {
            stiffness,
            damping: s.damping,
            cubic,
            table,
            preload: s.preload,
        })
    }

    /// Validates a force–deflection table: ≥ 2 points, deflections and forces strictly ascending (so the
    /// law can be inverted for preloads), passing through (0, 0). Returns it with its slope at 0.
    fn table(&self, key: &str, points: &[[f64; 2]]) -> Result<(ForceTable, f64), LoadError> {
        let hint = "`table: [[deflection, force], ...]` in m (or rad) and N (or N·m), both ascending, through [0, 0]";
        let tkey = format!("{key}.table");
        let ok = points.len() >= 2
            && points.iter().all(|p| {
                p[0].is_finite() && p[1].is_finite() && p[0].abs() <= 1e3 && p[1].abs() <= 1e12
            })
            && points
                .windows(2)
                .all(|w| w[1][0] > w[0][0] && w[1][1] > w[0][1]);
        if !ok {
            return Err(self.err(&tkey, format!("`{key}`: the table must have ≥ 2 finite points, deflection and force strictly ascending")).hint(hint));
        }
        let table = ForceTable {
            deflection: points.iter().map(|p| p[0]).collect(),
            force: points.iter().map(|p| p[1]).collect(),
        };
        let (d, f) = (&table.deflection, &table.force);
        let i = d
            .iter()
            .rposition(|x| *x <= 0.0)
            .unwrap_or(0)
            .min(d.len() - 2);
        let slope = (f[i + 1] - f[i]) / (d[i + 1] - d[i]);
        let f0 = f[i] + slope * (0.0 - d[i]);
        let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if f0.abs() > 1e-9 * scale {
            return Err(self
                .err(
                    &tkey,
                    format!("`{key}`: the table gives {f0} at zero deflection, not 0"),
                )
                .hint(hint));
        }
        Ok((table, slope))
    }
}

/// Largest stiffness (N/m, N·m/rad) or damping accepted: far stiffer than any tissue or seat, and small
/// enough that stiffness × deflection × coordinates cannot overflow.
const MAX_SPRING: f64 = 1e12;

/// What a posture number is, for its plausibility limit.
#[derive(Clone, Copy)]
enum Quantity {
    /// Metres (positions, points, prismatic coordinates).
    Length,
    /// Degrees (pitches, revolute coordinates).
    Angle,
    /// m/s².
    Acceleration,
}

impl Quantity {
    fn limit(self) -> (f64, &'static str) {
        match self {
            Quantity::Length => (super::urdf::MAX_LENGTH, "m"),
            Quantity::Angle => (1e5, "deg"),
            Quantity::Acceleration => (1e3, "m/s²"),
        }
    }
}

/// Parses `text` (the posture at `path`), reads its URDF with `read_urdf` and builds the model.
pub(super) fn build(
    path: &Path,
    text: &str,
    read_urdf: impl FnOnce(&Path) -> Result<UrdfTree, LoadError>,
) -> Result<Model, LoadError> {
    let posture = Posture {
        path,
        text,
        index: YamlIndex::new(text),
        tables: Default::default(),
    };
    if let Some((line, column)) = super::yaml_index::deep_flow_nesting(text, MAX_FLOW_DEPTH) {
        return Err(LoadError::at(
            path,
            Some(line),
            Some(column),
            format!("`[` / `{{` nest more than {MAX_FLOW_DEPTH} deep"),
        )
        .hint("a posture nests at most three levels (e.g. `a: { point: [0, 0, 0] }`): close the brackets"));
    }
    check_schema(&posture, text)?;
    let file: PostureFile = serde_yaml::from_str(text).map_err(|e| yaml_error(path, text, &e))?;
    let gravity = posture.number(
        "gravity",
        file.gravity.unwrap_or(STANDARD_GRAVITY),
        Quantity::Acceleration,
    )?;
    if file.name.trim().is_empty() {
        return Err(posture
            .err("name", "the posture's `name` is empty")
            .hint("name the posture (e.g. `name: normal-backrest-20`): reports and batches tell postures apart by it"));
    }
    if gravity < 0.0 {
        return Err(posture
            .err("gravity", "gravity must be ≥ 0 (it acts along −z)")
            .hint("m/s², e.g. 9.80665; omit the key for standard gravity"));
    }
    let urdf_file = resolve(path, &file.model);
    let tree = read_urdf(&urdf_file)?;
    let mut b = Builder {
        p: &posture,
        f: &file,
        tree: &tree,
        urdf_file: &urdf_file,
    };
    let (bodies, dofs, links, root_pose) = b.bodies()?;
    if dofs.is_empty() {
        // Nothing moves: there is no equilibrium to solve and nothing to analyse (the mechanics would
        // otherwise be handed empty matrices).
        return Err(posture
            .err(if file.roots.is_some() { "roots" } else { "root.free" }, "the model has no degrees of freedom")
            .hint("free some root coordinates (`root.free: [x, z, pitch]`) or give the URDF a non-fixed joint"));
    }
    let mut posture_q = b.posture_coordinates(&dofs, &root_pose)?;
    let mut dofs = dofs;
    let joint_springs = b.joint_springs(&dofs)?;
    let (channels, inputs) = b.inputs()?;
    let supports = b.supports(&channels)?;
    let find = |name: &str| {
        links
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, bp, pitch)| (*bp, *pitch))
    };
    let couplings = b.couplings(&find, &supports, &mut dofs)?;
    let sensors = b.sensors(&find)?;
    let actuators = crate::control::build::actuators(
        &ActuatorContext {
            b: &b,
            find: &find,
            supports: &supports,
        },
        &file.actuators,
        &sensors,
        &mut dofs,
    )?;
    // Series nodes and controller states start at 0; `preload` places the series rests so the posture
    // is the equilibrium.
    posture_q.resize(dofs.len(), 0.0);
    let joint_limits = super::limits::of_dofs(&tree, &dofs);
    b.check_channels_used(&channels, &supports)?;
    let mut model = Model {
        name: file.name.clone(),
        description: file.description.clone(),
        posture_file: path.to_path_buf(),
        urdf_file,
        gravity,
        bodies,
        dofs,
        posture: posture_q,
        joint_limits,
        joint_springs,
        supports,
        couplings,
        channels,
        inputs,
        sensors,
        preload: match file.preload {
            PreloadSpec::Hold => Preload::Hold,
            PreloadSpec::Free => Preload::Free,
        },
        links,
        adjusted_springs: Vec::new(),
        tables: posture.tables.take(),
        actuators,
    };
    crate::control::build::place_references(&mut model);
    Ok(model)
}

/// What the actuator checks borrow from the loader.
struct ActuatorContext<'a, 'b> {
    b: &'a Builder<'b>,
    find: &'a dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    supports: &'a [Support],
}

impl crate::control::build::Context for ActuatorContext<'_, '_> {
    fn err(&self, key: &str, msg: String) -> LoadError {
        self.b.p.err(key, msg)
    }

    fn body_point(
        &self,
        key: &str,
        spec: &super::posture::PointSpec,
    ) -> Result<BodyPoint, LoadError> {
        self.b.body_point(key, &spec.link, spec.point, self.find)
    }

    fn end(
        &self,
        key: &str,
        name: &str,
        target: &super::posture::TargetSpec,
    ) -> Result<CouplingEnd, LoadError> {
        let label = format!("actuator `{name}`");
        self.b.end(key, &label, target, self.find, self.supports)
    }
}

/// Deepest flow nesting accepted before serde_yaml sees the text (see `deep_flow_nesting`).
const MAX_FLOW_DEPTH: usize = 64;

/// Standard gravity (m/s²), ISO 80000-3 / CGPM 1901.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

fn check_schema(p: &Posture, text: &str) -> Result<(), LoadError> {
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

pub(super) fn yaml_error(path: &Path, text: &str, e: &serde_yaml::Error) -> LoadError {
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
fn duplicate_key_line(text: &str, msg: &str, line: usize, column: usize) -> Option<usize> {
    let key = msg.split("duplicate entry with key ").nth(1)?.trim();
    let key = key.strip_prefix('"')?.strip_suffix('"')?;
    let indent = column.checked_sub(1)?;
    let mut seen = 0;
    for (i, l) in super::yaml_index::yaml_lines(text)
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
fn second_document_line(text: &str) -> usize {
    let mut seen_content = false;
    for (i, l) in super::yaml_index::yaml_lines(text).enumerate() {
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
pub(super) fn key_error(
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

fn fallback_line(text: &str, key: &str) -> usize {
    let name = key
        .rsplit('.')
        .find(|p| !p.is_empty() && !p.bytes().all(|b| b.is_ascii_digit()))
        .unwrap_or("");
    if name.is_empty() {
        return 1;
    }
    super::yaml_index::yaml_lines(text)
        .position(|l| {
            l.match_indices(name)
                .any(|(i, _)| l[i + name.len()..].trim_start().starts_with(':'))
        })
        .map_or(1, |i| i + 1)
}

fn resolve(posture: &Path, model: &str) -> PathBuf {
    let dir = posture.parent().unwrap_or(Path::new(""));
    dir.join(model)
}

fn direction(d: DirectionSpec) -> Direction {
    match d {
        DirectionSpec::X => Direction::X,
        DirectionSpec::Z => Direction::Z,
        DirectionSpec::Pitch => Direction::Pitch,
    }
}

type Links = Vec<(String, BodyPoint, f64)>;

/// Each root's coordinates and its posture pose (x, z, pitch).
type RootPoses = Vec<([RootCoordinate; 3], [f64; 3])>;

/// What [`Builder::bodies`] produces: bodies, coordinates, link frames and the root poses.
type Tree = (Vec<Body>, Vec<Dof>, Links, RootPoses);

struct Builder<'a> {
    p: &'a Posture<'a>,
    f: &'a PostureFile,
    tree: &'a UrdfTree,
    urdf_file: &'a Path,
}

impl<'a> Builder<'a> {
    /// The `root:` block, or each entry of `roots:`, with its key for errors; every parentless URDF link
    /// must be one of them, and each of them a parentless link.
    fn root_specs(&self) -> Result<Vec<(String, &'a RootSpec)>, LoadError> {
        let (tree, f, p) = (self.tree, self.f, self.p);
        let specs: Vec<(String, &RootSpec)> = match (&f.root, &f.roots) {
            (Some(r), None) => vec![("root".to_string(), r)],
            (None, Some(rs)) if !rs.is_empty() => rs
                .iter()
                .enumerate()
                .map(|(i, r)| (format!("roots.{i}"), r))
                .collect(),
            (Some(_), Some(_)) => {
                return Err(p
                    .err("roots", "the posture gives both `root` and `roots`")
                    .hint("`root:` places the one tree's root; `roots:` lists several free bodies: keep one"))
            }
            _ => {
                return Err(p
                    .err("", "the posture has no `root` (or `roots`)")
                    .hint("add `root: { link: pelvis, position: [0, 0, 0.1], free: [x, z, pitch] }`"))
            }
        };
        let root_names: Vec<&str> = tree
            .roots
            .iter()
            .map(|&i| tree.links[i].name.as_str())
            .collect();
        for (k, (key, spec)) in specs.iter().enumerate() {
            if !root_names.contains(&spec.link.as_str()) {
                return Err(p
                    .err(
                        &format!("{key}.link"),
                        format!("root link `{}` is not a root of the URDF (it has a parent joint, or no such link)", spec.link),
                    )
                    .hint(format!("the URDF's parentless links: {}", name_list(root_names.iter().copied()))));
            }
            if specs[..k].iter().any(|(_, s)| s.link == spec.link) {
                return Err(p
                    .err(
                        &format!("{key}.link"),
                        format!("root link `{}` is listed twice", spec.link),
                    )
                    .hint("list each free body once"));
            }
        }
        if let Some(missing) = root_names
            .iter()
            .find(|n| !specs.iter().any(|(_, s)| s.link == **n))
        {
            if f.root.is_some() {
                // One tree was meant: the stray link is the URDF's mistake.
                let line = tree.link(missing).map(|i| tree.links[i].line);
                return Err(LoadError::at(self.urdf_file, line, None, format!(
                    "the model is not connected: link `{missing}` has no parent joint"
                ))
                .hint("connect it to the tree with a joint, or list every free body under `roots:` in the posture"));
            }
            return Err(p
                .err("roots", format!("URDF link `{missing}` has no parent joint and is not placed by the posture"))
                .hint(format!("add `- {{ link: {missing}, position: [..], free: [x, z, pitch] }}` under `roots:`")));
        }
        Ok(specs)
    }

    /// The root coordinates of one root entry: free ones get a generalised coordinate (appended to
    /// `dofs`), held ones their posture value.
    fn root_coordinates(
        &self,
        key: &str,
        spec: &RootSpec,
        single: bool,
        dofs: &mut Vec<Dof>,
    ) -> Result<[RootCoordinate; 3], LoadError> {
        let (tree, p) = (self.tree, self.p);
        let mut seen = HashSet::new();
        for (i, d) in spec.free.iter().enumerate() {
            if !seen.insert(*d) {
                return Err(p
                    .err(
                        &format!("{key}.free.{i}"),
                        format!("`{:?}` is listed twice in {key}.free", d),
                    )
                    .hint("list each of `x`, `z`, `pitch` at most once"));
            }
        }
        let [x, z] = p.point(&format!("{key}.position"), spec.position)?;
        let fixed = [
            x,
            z,
            p.number(&format!("{key}.pitch_deg"), spec.pitch_deg, Quantity::Angle)?
                .to_radians(),
        ];
        let mut root = [RootCoordinate::Fixed(0.0); 3];
        for (k, (d, axis, kind)) in [
            (DirectionSpec::X, "x", DofKind::RootX),
            (DirectionSpec::Z, "z", DofKind::RootZ),
            (DirectionSpec::Pitch, "pitch", DofKind::RootPitch),
        ]
        .into_iter()
        .enumerate()
        {
            root[k] = if spec.free.contains(&d) {
                // One tree keeps the historical `root_x`; free bodies are named by their link.
                let name = if single {
                    format!("root_{axis}")
                } else {
                    format!("{}_{axis}", spec.link)
                };
                dofs.push(Dof { name, kind });
                RootCoordinate::Free(dofs.len() - 1)
            } else {
                RootCoordinate::Fixed(fixed[k])
            };
        }
        let li = tree.link(&spec.link).unwrap_or(0);
        let inertial = tree.links[li].inertial;
        // A body that translates needs mass; one that turns needs a moment of inertia too (a body held
        // in pitch, as the literature's viscera, may have none).
        let turns = spec.free.contains(&DirectionSpec::Pitch);
        let moves = !spec.free.is_empty();
        if moves && inertial.is_none_or(|i| !(i.mass > 0.0 && (i.iyy > 0.0 || !turns))) {
            let need = if turns {
                "mass > 0 and iyy > 0"
            } else {
                "mass > 0"
            };
            return Err(LoadError::at(
                self.urdf_file,
                Some(tree.links[li].line),
                None,
                format!(
                    "root link `{}` moves ({key}.free in {}) but has no <inertial> with {need}",
                    spec.link,
                    p.path.display()
                ),
            )
            .hint(format!(
                "give the root link an <inertial>, or hold its coordinates fixed ({key}.free: [])"
            )));
        }
        Ok(root)
    }

    /// Bodies (fixed joints merged), coordinates, and where every link frame is.
    fn bodies(&mut self) -> Result<Tree, LoadError> {
        let tree = self.tree;
        let specs = self.root_specs()?;
        let single = specs.len() == 1 && self.f.root.is_some();
        let mut dofs = Vec::new();
        let mut roots = Vec::with_capacity(specs.len());
        for (key, spec) in &specs {
            let coords = self.root_coordinates(key, spec, single, &mut dofs)?;
            roots.push((tree.link(&spec.link).unwrap_or(0), coords));
        }
        // Joint coordinates in URDF document order.
        let mut joint_dof = vec![None; tree.joints.len()];
        for (ji, j) in tree.joints.iter().enumerate() {
            if j.kind != UrdfJointKind::Fixed {
                joint_dof[ji] = Some(dofs.len());
                dofs.push(Dof {
                    name: j.name.clone(),
                    kind: DofKind::RootX,
                }); // kind set below
            }
        }
        // Depth-first from the root, children in document order: parents precede children.
        let mut bodies: Vec<Body> = Vec::new();
        let mut links: Links = Vec::new();
        // Each tree in turn, in the posture's order of its roots.
        let mut stack: Vec<usize> = roots.iter().rev().map(|(li, _)| *li).collect();
        while let Some(li) = stack.pop() {
            let link = &tree.links[li];
            let (body, pose) = match tree.parent_joint(li) {
                None => {
                    let coords = roots
                        .iter()
                        .find(|(r, _)| *r == li)
                        .map_or([RootCoordinate::Fixed(0.0); 3], |(_, c)| *c);
                    bodies.push(new_body(link, Attachment::Root(coords)));
                    (bodies.len() - 1, Pose2::IDENTITY)
                }
                Some(j) => {
                    let (pb, ppitch_pose) = link_frame(&links, &tree.links[j.parent].name);
                    let origin = ppitch_pose.compose(&j.origin);
                    let ji = tree
                        .joints
                        .iter()
                        .position(|x| x.name == j.name)
                        .unwrap_or(0);
                    match (j.kind, joint_dof[ji]) {
                        (UrdfJointKind::Fixed, _) | (_, None) => {
                            merge_into(&mut bodies[pb], link, &origin);
                            (pb, origin)
                        }
                        (kind, Some(dof)) => {
                            bodies.push(new_body(
                                link,
                                Attachment::Joint {
                                    parent: pb,
                                    origin,
                                    dof,
                                },
                            ));
                            let body = bodies.len() - 1;
                            dofs[dof].kind = match kind {
                                UrdfJointKind::Revolute { sign } => {
                                    DofKind::Revolute { body, sign }
                                }
                                UrdfJointKind::Prismatic { axis } => {
                                    DofKind::Prismatic { body, axis }
                                }
                                UrdfJointKind::Fixed => unreachable_fixed(),
                            };
                            (body, Pose2::IDENTITY)
                        }
                    }
                }
            };
            links.push((
                link.name.clone(),
                BodyPoint {
                    body,
                    point: [pose.x, pose.z],
                },
                pose.pitch,
            ));
            let children: Vec<usize> = tree
                .joints
                .iter()
                .filter(|j| j.parent == li)
                .map(|j| j.child)
                .collect();
            stack.extend(children.into_iter().rev());
        }
        let poses = specs
            .iter()
            .zip(&roots)
            .map(|((_, spec), (_, coords))| {
                (
                    *coords,
                    [
                        spec.position[0],
                        spec.position[2],
                        spec.pitch_deg.to_radians(),
                    ],
                )
            })
            .collect();
        Ok((bodies, dofs, links, poses))
    }

    fn posture_coordinates(&self, dofs: &[Dof], roots: &RootPoses) -> Result<Vec<f64>, LoadError> {
        let (f, p) = (self.f, self.p);
        let mut q = vec![0.0; dofs.len()];
        for (coords, values) in roots {
            for (k, c) in coords.iter().enumerate() {
                if let RootCoordinate::Free(i) = c {
                    q[*i] = values[k];
                }
            }
        }
        for (name, value) in &f.pose {
            let key = format!("pose.{name}");
            let i = self
                .joint_dof(dofs, name)
                .ok_or_else(|| self.unknown_joint(&key, name, dofs))?;
            q[i] = if dofs[i].is_angle() {
                p.number(&key, *value, Quantity::Angle)?.to_radians()
            } else {
                p.number(&key, *value, Quantity::Length)?
            };
        }
        Ok(q)
    }

    fn joint_dof(&self, dofs: &[Dof], name: &str) -> Option<usize> {
        dofs.iter().position(|d| d.name == name && d.is_joint())
    }

    fn unknown_joint(&self, key: &str, name: &str, dofs: &[Dof]) -> LoadError {
        let is_fixed = self
            .tree
            .joints
            .iter()
            .any(|j| j.name == name && j.kind == UrdfJointKind::Fixed);
        let movable = name_list(
            dofs.iter()
                .filter(|d| d.is_joint())
                .map(|d| d.name.as_str()),
        );
        if is_fixed {
            self.p
                .err(
                    key,
                    format!("joint `{name}` is fixed: it has no coordinate or spring"),
                )
                .hint(format!("movable joints: {movable}"))
        } else {
            self.p
                .err(key, format!("joint `{name}` does not exist in the model"))
                .hint(format!("movable joints: {movable}"))
        }
    }

    fn joint_springs(&self, dofs: &[Dof]) -> Result<Vec<JointSpring>, LoadError> {
        let mut springs = Vec::new();
        for (name, spec) in &self.f.joints {
            let key = format!("joints.{name}");
            let dof = self
                .joint_dof(dofs, name)
                .ok_or_else(|| self.unknown_joint(&key, name, dofs))?;
            if spec.series.is_some() {
                return Err(self
                    .p
                    .err(&format!("{key}.series"), format!("joint `{name}`: `series` is for couplings only"))
                    .hint("a series element joins a coupling's `normal` or `shear` to a support or body"));
            }
            springs.push(JointSpring {
                dof,
                spring: self.p.spring(&key, spec)?,
            });
        }
        let missing: Vec<&str> = dofs
            .iter()
            .enumerate()
            .filter(|(i, d)| d.is_joint() && !springs.iter().any(|s| s.dof == *i))
            .map(|(_, d)| d.name.as_str())
            .collect();
        if !missing.is_empty() {
            return Err(self
                .p
                .err(
                    "joints",
                    format!(
                        "no spring for joint(s) {}",
                        name_list(missing.iter().copied())
                    ),
                )
                .hint(
                    "every non-fixed joint needs `{ stiffness: .., damping: .. }` under `joints:`",
                ));
        }
        Ok(springs)
    }

    fn inputs(&self) -> Result<(Vec<Channel>, Vec<Input>), LoadError> {
        let mut channels = Vec::new();
        let mut inputs = Vec::new();
        for (name, dirs) in &self.f.inputs {
            let key = format!("inputs.{name}");
            if dirs.is_empty() {
                return Err(self
                    .p
                    .err(&key, format!("input channel `{name}` lists no direction"))
                    .hint("e.g. `seat: [z, x]`"));
            }
            let mut seen = HashSet::new();
            let mut directions = Vec::new();
            for d in dirs {
                if !seen.insert(*d) {
                    return Err(self
                        .p
                        .err(&key, format!("channel `{name}` lists `{:?}` twice", d))
                        .hint("list each of `x`, `z`, `pitch` at most once"));
                }
                directions.push(direction(*d));
                inputs.push(Input {
                    channel: channels.len(),
                    direction: direction(*d),
                });
            }
            channels.push(Channel {
                name: name.clone(),
                directions,
            });
        }
        Ok((channels, inputs))
    }

    fn supports(&self, channels: &[Channel]) -> Result<Vec<Support>, LoadError> {
        let mut out = Vec::new();
        for (name, s) in &self.f.supports {
            let key = format!("supports.{name}");
            let channel = channels.iter().position(|c| c.name == s.input).ok_or_else(|| {
                self.p
                    .err(&format!("{key}.input"), format!("support `{name}`: input channel `{}` is not declared under `inputs:`", s.input))
                    .hint(format!("channels: {}", name_list(channels.iter().map(|c| c.name.as_str()))))
            })?;
            let [x, z] = self.p.point(&format!("{key}.origin"), s.origin)?;
            let pitch = self
                .p
                .number(&format!("{key}.pitch_deg"), s.pitch_deg, Quantity::Angle)?
                .to_radians();
            out.push(Support {
                name: name.clone(),
                frame: Pose2 { x, z, pitch },
                channel,
            });
        }
        Ok(out)
    }

    fn body_point(
        &self,
        key: &str,
        link: &str,
        point: [f64; 3],
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    ) -> Result<BodyPoint, LoadError> {
        let (frame, pitch) = find(link).ok_or_else(|| {
            self.p
                .err(
                    &format!("{key}.link"),
                    format!("link `{link}` does not exist in the model"),
                )
                .hint(format!(
                    "links: {}",
                    name_list(self.tree.links.iter().map(|l| l.name.as_str()))
                ))
        })?;
        let [x, z] = self.p.point(&format!("{key}.point"), point)?;
        let pose = Pose2 {
            x: frame.point[0],
            z: frame.point[1],
            pitch,
        };
        Ok(BodyPoint {
            body: frame.body,
            point: pose.apply([x, z]),
        })
    }

    fn couplings(
        &self,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
        dofs: &mut Vec<Dof>,
    ) -> Result<Vec<Coupling>, LoadError> {
        let mut out: Vec<Coupling> = Vec::new();
        for (i, c) in self.f.couplings.iter().enumerate() {
            let key = format!("couplings.{i}");
            if out.iter().any(|o| o.name == c.name) {
                return Err(self
                    .p
                    .err(
                        &format!("{key}.name"),
                        format!("duplicate coupling name `{}`", c.name),
                    )
                    .hint("coupling names must be unique (they name outputs and records)"));
            }
            let a = self.body_point(&format!("{key}.a"), &c.a.link, c.a.point, find)?;
            let b = self.coupling_end(&key, c, find, supports)?;
            if let CouplingEnd::Body { body, .. } = b {
                if body == a.body {
                    return Err(self.p.err(
                        &format!("{key}.b"),
                        format!("coupling `{}` joins body `{}` to itself", c.name, c.a.link),
                    )
                    .hint("`b` must be a support or a link of another rigid body (links joined by fixed joints are one body)"));
                }
            }
            if c.normal.is_none() && c.shear.is_none() && c.pitch.is_none() {
                return Err(self
                    .p
                    .err(
                        &key,
                        format!(
                            "coupling `{}` has none of `normal`, `shear` or `pitch`",
                            c.name
                        ),
                    )
                    .hint("add `normal: { stiffness: .., damping: .. }`"));
            }
            let component = |name: &str, spec: &Option<SpringSpec>| {
                spec.as_ref()
                    .map(|s| self.p.component(&format!("{key}.{name}"), s))
                    .transpose()
                    .map(|s| s.unwrap_or(Spring::NONE))
            };
            let (normal, shear, pitch) = (
                component("normal", &c.normal)?,
                component("shear", &c.shear)?,
                component("pitch", &c.pitch)?,
            );
            if c.pitch.as_ref().is_some_and(|s| s.series.is_some()) {
                return Err(self
                    .p
                    .err(
                        &format!("{key}.pitch.series"),
                        format!(
                            "coupling `{}`: `series` is for `normal` and `shear` only",
                            c.name
                        ),
                    )
                    .hint("a series cushion acts on a translation; remove `series` from `pitch`"));
            }
            let mut series = [None, None];
            for (slot, (name, direction, spec, spring)) in [
                ("normal", Direction::Z, &c.normal, &normal),
                ("shear", Direction::X, &c.shear, &shear),
            ]
            .into_iter()
            .enumerate()
            {
                let Some(s) = spec.as_ref().and_then(|s| s.series.as_ref()) else {
                    continue;
                };
                let skey = format!("{key}.{name}.series");
                let (stiffness, damping, slip_force) = self.series(&skey, &c.name, s, spring)?;
                dofs.push(Dof {
                    name: format!("{}.{name}.node", c.name),
                    kind: DofKind::Node {
                        coupling: out.len(),
                        direction,
                    },
                });
                series[slot] = Some(Series {
                    stiffness,
                    damping,
                    slip_force,
                    dof: dofs.len() - 1,
                });
            }
            out.push(Coupling {
                name: c.name.clone(),
                a,
                b,
                normal,
                shear,
                pitch,
                series,
                unilateral: c.unilateral,
                b_pitch: self.end_pitch(&key, c)?,
            });
        }
        Ok(out)
    }

    /// Checks a `series:` block against its parent element `primary`: (stiffness, damping, slip force).
    /// `stiffness: 0` is a damper (or, with `slip_force`, a slider) in series: a Maxwell branch that
    /// carries no static load.
    fn series(
        &self,
        key: &str,
        coupling: &str,
        s: &super::posture::SeriesSpec,
        primary: &Spring,
    ) -> Result<(f64, f64, Option<f64>), LoadError> {
        let p = self.p;
        if !(s.stiffness.is_finite() && s.stiffness >= 0.0 && s.stiffness <= MAX_SPRING) {
            return Err(p
                .err(
                    &format!("{key}.stiffness"),
                    format!(
                        "`{key}`: stiffness {} must be finite and ≥ 0 (at most {MAX_SPRING:e})",
                        shown(s.stiffness)
                    ),
                )
                .hint("N/m; 0 makes the series element a damper (a Maxwell branch), which then needs `damping`"));
        }
        if s.stiffness == 0.0 && s.damping == 0.0 {
            return Err(p
                .err(key, format!("`{key}`: neither stiffness nor damping: the element in series passes no force"))
                .hint("give the series element a stiffness, a damping, or both"));
        }
        if let Some(f) = s.slip_force {
            if !(f.is_finite() && f > 0.0 && f <= MAX_SPRING) {
                return Err(p
                    .err(
                        &format!("{key}.slip_force"),
                        format!("`{key}`: slip_force {} must be finite and > 0", shown(f)),
                    )
                    .hint("N: the force at which the series damper slips, f = F·tanh(c·v/F)"));
            }
            if s.damping == 0.0 {
                return Err(p
                    .err(
                        &format!("{key}.slip_force"),
                        format!("`{key}`: a slip law needs `damping` (its slope at zero rate)"),
                    )
                    .hint("give the series block a damping c > 0: f = F·tanh(c·v/F)"));
            }
        }
        if !(s.damping.is_finite() && s.damping >= 0.0 && s.damping <= MAX_SPRING) {
            return Err(p
                .err(
                    &format!("{key}.damping"),
                    format!(
                        "`{key}`: damping {} must be finite and ≥ 0 (at most {MAX_SPRING:e})",
                        shown(s.damping)
                    ),
                )
                .hint("N·s/m"));
        }
        if s.damping == 0.0 && primary.damping == 0.0 {
            // The massless node's equation is c ḋ + k d = f: with no damping on either side it has no
            // dynamics (the node jumps), and neither the stepper nor the modes can treat it.
            return Err(p
                .err(key, format!("coupling `{coupling}`: neither the element nor its `series` partner has damping, so the massless node between them has no dynamics"))
                .hint("give `damping` to the element or to its `series` block (an undamped pair in series is one spring of stiffness k1·k2/(k1+k2))"));
        }
        Ok((s.stiffness, s.damping, s.slip_force))
    }

    /// `b.pitch_deg` in radians: only on a link (a support's frame has its own pitch).
    fn end_pitch(&self, key: &str, c: &super::posture::CouplingSpec) -> Result<f64, LoadError> {
        let Some(deg) = c.b.pitch_deg else {
            return Ok(0.0);
        };
        let pkey = format!("{key}.b.pitch_deg");
        if c.b.link.is_none() {
            return Err(self
                .p
                .err(
                    &pkey,
                    format!(
                        "coupling `{}`: `pitch_deg` is for a `b: {{ link: .. }}` end",
                        c.name
                    ),
                )
                .hint("a support's inclination is its own `pitch_deg` under `supports:`"));
        }
        Ok(self.p.number(&pkey, deg, Quantity::Angle)?.to_radians())
    }

    fn coupling_end(
        &self,
        key: &str,
        c: &super::posture::CouplingSpec,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
    ) -> Result<CouplingEnd, LoadError> {
        let label = format!("coupling `{}`", c.name);
        self.end(&format!("{key}.b"), &label, &c.b, find, supports)
    }

    /// A `b` end at `bkey` of the element `name` (`coupling `x``, `actuator `y``).
    fn end(
        &self,
        bkey: &str,
        name: &str,
        target: &super::posture::TargetSpec,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
        supports: &[Support],
    ) -> Result<CouplingEnd, LoadError> {
        let c = CouplingView { name, b: target };
        match (&c.b.support, &c.b.link) {
            (Some(s), None) => {
                let support = supports.iter().position(|x| &x.name == s).ok_or_else(|| {
                    self.p
                        .err(
                            &format!("{bkey}.support"),
                            format!("support `{s}` does not exist"),
                        )
                        .hint(format!(
                            "supports: {}",
                            name_list(supports.iter().map(|x| x.name.as_str()))
                        ))
                })?;
                let point =
                    c.b.point
                        .map(|p| self.p.point(&format!("{bkey}.point"), p))
                        .transpose()?;
                Ok(CouplingEnd::Support { support, point })
            }
            (None, Some(l)) => {
                let bp = self.body_point(bkey, l, c.b.point.unwrap_or([0.0; 3]), find)?;
                Ok(CouplingEnd::Body {
                    body: bp.body,
                    point: c.b.point.map(|_| bp.point),
                })
            }
            _ => Err(self
                .p
                .err(
                    bkey,
                    format!("{}: `b` needs exactly one of `support` or `link`", c.name),
                )
                .hint(
                    "e.g. `b: { support: seat_pan }` or `b: { link: thorax, point: [0, 0, 0.1] }`",
                )),
        }
    }

    fn sensors(
        &self,
        find: &dyn Fn(&str) -> Option<(BodyPoint, f64)>,
    ) -> Result<Vec<Sensor>, LoadError> {
        self.f
            .sensors
            .iter()
            .map(|(name, s)| {
                Ok(Sensor {
                    name: name.clone(),
                    at: self.body_point(&format!("sensors.{name}"), &s.link, s.point, find)?,
                })
            })
            .collect()
    }

    fn check_channels_used(
        &self,
        channels: &[Channel],
        supports: &[Support],
    ) -> Result<(), LoadError> {
        for (i, c) in channels.iter().enumerate() {
            if !supports.iter().any(|s| s.channel == i) {
                return Err(self
                    .p
                    .err(
                        &format!("inputs.{}", c.name),
                        format!("input channel `{}` moves no support", c.name),
                    )
                    .hint("name it as `input:` of a support, or remove it"));
            }
        }
        Ok(())
    }
}

/// A coupling's or actuator's name and `b` end, as [`Builder::end`] reads them.
struct CouplingView<'a> {
    name: &'a str,
    b: &'a super::posture::TargetSpec,
}

fn unreachable_fixed() -> DofKind {
    // Fixed joints never get a coordinate (joint_dof is None for them); kept total rather than panicking.
    DofKind::RootX
}

fn link_frame(links: &Links, name: &str) -> (usize, Pose2) {
    links
        .iter()
        .find(|(n, _, _)| n == name)
        .map(|(_, bp, pitch)| {
            (
                bp.body,
                Pose2 {
                    x: bp.point[0],
                    z: bp.point[1],
                    pitch: *pitch,
                },
            )
        })
        .unwrap_or((0, Pose2::IDENTITY))
}

fn new_body(link: &super::urdf::UrdfLink, attachment: Attachment) -> Body {
    let i = link.inertial.unwrap_or(super::urdf::Inertial {
        mass: 0.0,
        com: [0.0; 2],
        iyy: 0.0,
    });
    Body {
        name: link.name.clone(),
        attachment,
        mass: i.mass,
        com: i.com,
        iyy: i.iyy,
        visuals: link.visuals.clone(),
    }
}

/// Merges a fixed link (frame `pose` in the body frame) into `body`: mass, centre of mass and, by the
/// parallel-axis theorem in the plane, the moment of inertia about the new centre of mass.
fn merge_into(body: &mut Body, link: &super::urdf::UrdfLink, pose: &Pose2) {
    for v in &link.visuals {
        let mut v = v.clone();
        v.origin = pose.compose(&v.origin);
        body.visuals.push(v);
    }
    let Some(i) = link.inertial else { return };
    if i.mass <= 0.0 {
        return;
    }
    let c2 = pose.apply(i.com);
    let m = body.mass + i.mass;
    let com = [
        (body.mass * body.com[0] + i.mass * c2[0]) / m,
        (body.mass * body.com[1] + i.mass * c2[1]) / m,
    ];
    let d1 = (body.com[0] - com[0]).powi(2) + (body.com[1] - com[1]).powi(2);
    let d2 = (c2[0] - com[0]).powi(2) + (c2[1] - com[1]).powi(2);
    body.iyy = body.iyy + body.mass * d1 + i.iyy + i.mass * d2;
    body.mass = m;
    body.com = com;
}
