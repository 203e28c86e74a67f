//! Reading the URDF subset of schema 1: the kinematic tree, inertia and visual geometry of a planar body.
//!
//! urdf-rs parses the values; a roxmltree pass over the same text supplies what urdf-rs cannot: line
//! numbers, and rejection of what it silently accepts (unknown elements, missing `<inertial>`, duplicate
//! names, dangling or looping trees).

use std::collections::{HashMap, HashSet};
use std::path::Path;

use super::error::{name_list, LoadError};
use crate::planar::Pose2;

/// Tolerance for "this axis component is zero" / "this angle is zero" in URDF numbers.
const PLANAR_TOLERANCE: f64 = 1e-9;

/// Plausibility limits on URDF numbers. Anything larger is a unit or typing error for a seated body, and
/// values near `f64::MAX` overflow to inf/NaN in the mechanics (products of masses, lengths and gravity).
pub(crate) const MAX_LENGTH: f64 = 1e3;
/// Largest |angle| in rad (URDF `rpy`).
pub(crate) const MAX_ANGLE: f64 = 1e3;
/// Largest mass, kg.
pub(crate) const MAX_MASS: f64 = 1e6;
/// Largest inertia component, kg·m².
pub(crate) const MAX_INERTIA: f64 = 1e6;
/// Largest magnitude of other URDF numbers (axes, limits, colours): they only need to stay finite.
const MAX_GENERIC: f64 = 1e12;

/// Visual geometry, as URDF gives it (the recording draws boxes, cylinders and spheres).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with full side lengths x, y, z (m).
    Box([f64; 3]),
    /// A cylinder along the visual frame's z axis (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A sphere (m).
    Sphere(f64),
}

/// One `<visual>` of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// Pose of the geometry in the link frame (planar part).
    pub origin: Pose2,
    /// Lateral (y) offset of the geometry, m: kept for 3-D drawing only.
    pub y: f64,
    /// Roll of the geometry about x (rad), drawing only: a wheel's cylinder turned onto the y axis
    /// (`rpy="1.5708 0 0"`). Yaw is not drawn.
    pub roll: f64,
    /// The shape.
    pub geometry: Geometry,
    /// RGBA colour, when the URDF gives one.
    pub rgba: Option<[f64; 4]>,
}

/// Mass properties of a link in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (x, z) in the link frame (m).
    pub com: [f64; 2],
    /// Moment of inertia about the y axis through the centre of mass (kg·m²).
    pub iyy: f64,
}

/// A URDF link.
#[derive(Debug, Clone)]
pub struct UrdfLink {
    /// Name.
    pub name: String,
    /// Line of its `<link>` element.
    pub line: usize,
    /// Mass properties, when it has `<inertial>`.
    pub inertial: Option<Inertial>,
    /// Visual geometry.
    pub visuals: Vec<Visual>,
}

/// The joint types of the planar subset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UrdfJointKind {
    /// Pitch about ±y; `sign` is the axis' y component (±1).
    Revolute {
        /// +1 for axis +y, −1 for −y.
        sign: f64,
    },
    /// Translation along a unit axis in the x–z plane of the joint frame.
    Prismatic {
        /// Unit axis (x, z).
        axis: [f64; 2],
    },
    /// Rigid: the child's inertia is merged into the parent.
    Fixed,
}

/// A URDF joint.
#[derive(Debug, Clone)]
pub struct UrdfJoint {
    /// Name.
    pub name: String,
    /// Line of its `<joint>` element.
    pub line: usize,
    /// Type.
    pub kind: UrdfJointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Joint frame in the parent link frame.
    pub origin: Pose2,
    /// URDF `<dynamics damping>`, a default for the posture's damping.
    pub damping: Option<f64>,
    /// The position limit of `<limit lower upper>` (a revolute or prismatic joint that has one; a
    /// continuous joint has none).
    pub limit: Option<JointLimit>,
}

/// A joint's position limit, URDF `<limit lower upper>`: rad for a revolute joint, m for a prismatic one.
/// URDF 1.2 leaves an omitted bound open (±∞); earlier versions (and a file without `version`) take 0, as
/// urdfdom does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lowest value of the joint coordinate.
    pub lower: f64,
    /// Highest value.
    pub upper: f64,
    /// Line of the `<joint>` in the URDF.
    pub line: usize,
}

impl JointLimit {
    /// Whether the coordinate `q` is within the limit.
    pub fn contains(&self, q: f64) -> bool {
        (self.lower..=self.upper).contains(&q)
    }
}

/// A validated URDF tree: links, joints in document order, and the root link.
#[derive(Debug, Clone)]
pub struct UrdfTree {
    /// The robot name.
    pub name: String,
    /// Links in document order.
    pub links: Vec<UrdfLink>,
    /// Joints in document order.
    pub joints: Vec<UrdfJoint>,
    /// The root links (nobody's child), in document order: one per tree. A model of several free
    /// bodies joined by couplings (bushings) has several.
    pub roots: Vec<usize>,
}

impl UrdfTree {
    /// Index of a link by name.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The joint whose child is `link`, if any.
    pub fn parent_joint(&self, link: usize) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.child == link)
    }
}

/// Reads and validates the URDF at `path`.
pub fn read_urdf(path: &Path) -> Result<UrdfTree, LoadError> {
    let text = super::read_input(path, "model")
        .map_err(|e| e.hint("the posture's `model:` path is relative to the posture file"))?;
    parse_urdf(path, &text)
}

/// Parses and validates URDF `text` (named `path` in errors).
pub fn parse_urdf(path: &Path, text: &str) -> Result<UrdfTree, LoadError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        // roxmltree ends its message with " at R:C"; the location is reported separately.
        let msg = e.to_string();
        let msg = msg
            .rsplit_once(" at ")
            .filter(|(_, rc)| rc.split(':').all(|n| n.parse::<u32>().is_ok()))
            .map_or(msg.as_str(), |(m, _)| m)
            .to_string();
        LoadError::at(
            path,
            Some(pos.row as usize),
            Some(pos.col as usize),
            format!("not well-formed XML: {msg}"),
        )
        .hint("check that every tag is closed (`<x/>` or `<x>..</x>`), attribute values are quoted and `&` is written `&amp;`; the mistake may be just before this point")
    })?;
    check_elements(path, &doc)?;
    check_numbers(path, &doc)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        // The checks above catch what urdf-rs is known to reject; anything left is put at <robot>.
        err_at(path, &doc, doc.root_element(), format!("urdf-rs cannot read it: {e}"))
            .hint("check attribute values: numbers must be plain decimals, vectors have 3 (rgba 4) entries")
    })?;
    let lines = ElementLines::new(&doc);
    let links = read_links(path, &robot, &lines)?;
    let joints = read_joints(path, &robot, &links, &lines)?;
    let roots = find_roots(path, &links, &joints)?;
    Ok(UrdfTree {
        name: robot.name.clone(),
        links,
        joints,
        roots,
    })
}

/// Allowed children of each URDF element in the subset (anything else is rejected: urdf-rs would drop it).
fn allowed_children(element: &str) -> Option<&'static [&'static str]> {
    Some(match element {
        "robot" => &["link", "joint", "material"],
        "link" => &["inertial", "visual", "collision"],
        "inertial" => &["origin", "mass", "inertia"],
        "visual" => &["origin", "geometry", "material"],
        "collision" => &["origin", "geometry"],
        "geometry" => &["box", "cylinder", "sphere", "mesh"],
        "material" => &["color", "texture"],
        "joint" => &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "dynamics",
            "calibration",
            "safety_controller",
        ],
        "origin" | "mass" | "inertia" | "box" | "cylinder" | "sphere" | "mesh" | "color"
        | "texture" | "parent" | "child" | "axis" | "limit" | "dynamics" | "calibration"
        | "safety_controller" => &[],
        _ => return None,
    })
}

/// Children that must be present (urdf-rs fails on their absence without saying where).
fn required_children(element: &str) -> &'static [&'static str] {
    match element {
        "inertial" => &["mass", "inertia"],
        "visual" | "collision" => &["geometry"],
        "joint" => &["parent", "child"],
        _ => &[],
    }
}

/// (allowed, required) attributes of each element. An unknown attribute is most likely a typo of a known
/// one (`<origin xzy=..>`), which urdf-rs would ignore, silently using its default.
fn attributes(element: &str) -> (&'static [&'static str], &'static [&'static str]) {
    match element {
        "robot" => (&["name", "version"], &[]),
        "link" => (&["name"], &["name"]),
        "visual" | "collision" => (&["name"], &[]),
        "material" => (&["name"], &["name"]),
        "joint" => (&["name", "type"], &["name", "type"]),
        "origin" => (&["xyz", "rpy"], &[]),
        "mass" => (&["value"], &["value"]),
        "inertia" => (
            &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
            &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"],
        ),
        "box" => (&["size"], &["size"]),
        "cylinder" => (&["radius", "length"], &["radius", "length"]),
        "sphere" => (&["radius"], &["radius"]),
        "mesh" => (&["filename", "scale"], &["filename"]),
        "color" => (&["rgba"], &["rgba"]),
        "texture" => (&["filename"], &["filename"]),
        "parent" | "child" => (&["link"], &["link"]),
        "axis" => (&["xyz"], &["xyz"]),
        "limit" => (
            &[
                "lower",
                "upper",
                "effort",
                "velocity",
                "acceleration",
                "deceleration",
                "jerk",
            ],
            &["velocity"],
        ),
        "dynamics" => (&["damping", "friction"], &[]),
        "calibration" => (&["rising", "falling"], &[]),
        "safety_controller" => (
            &[
                "soft_lower_limit",
                "soft_upper_limit",
                "k_position",
                "k_velocity",
            ],
            &["k_velocity"],
        ),
        _ => (&[], &[]),
    }
}

/// Joint types urdf-rs knows; the planar subset is checked later, with a better message.
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The structure of the document, element by element, with lines: unknown elements and attributes,
/// missing or repeated children and attributes. urdf-rs drops unknown elements, ignores unknown
/// attributes, and reports what is missing without a line; checking it all here means every structural
/// error names the element and its line.
fn check_elements(path: &Path, doc: &roxmltree::Document) -> Result<(), LoadError> {
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(err_at(
            path,
            doc,
            root,
            format!(
                "the root element is <{}>, not <robot>",
                root.tag_name().name()
            ),
        )
        .hint("a URDF is one <robot> element holding <link>, <joint> and <material> elements"));
    }
    for node in root.descendants().filter(|n| n.is_element()) {
        check_children(path, doc, node)?;
        check_attributes(path, doc, node)?;
    }
    Ok(())
}

/// An element's children: known, not repeated where they may not be, the required ones present.
fn check_children(
    path: &Path,
    doc: &roxmltree::Document,
    node: roxmltree::Node,
) -> Result<(), LoadError> {
    let name = node.tag_name().name();
    let allowed = allowed_children(name).unwrap_or(&[]);
    let mut seen: Vec<&str> = Vec::new();
    for child in node.children().filter(|n| n.is_element()) {
        let cname = child.tag_name().name();
        if !allowed.contains(&cname) {
            let what = if cname == "mimic" {
                "mimic joints are not supported (each joint is an independent coordinate)"
                    .to_string()
            } else {
                format!("unknown element <{cname}> in <{name}> (urdf-rs would drop it silently)")
            };
            return Err(err_at(path, doc, child, what).hint(format!(
                "<{name}> may contain: {}",
                name_list(allowed.iter().copied())
            )));
        }
        let repeatable = name == "robot" || (name == "link" && cname != "inertial");
        if !repeatable && seen.contains(&cname) {
            return Err(
                err_at(path, doc, child, format!("a second <{cname}> in <{name}>")).hint(format!(
                    "<{name}> takes at most one <{cname}>; remove or merge one"
                )),
            );
        }
        seen.push(cname);
    }
    for req in required_children(name) {
        if !seen.contains(req) {
            return Err(
                err_at(path, doc, node, format!("<{name}> has no <{req}>")).hint(format!(
                    "<{name}> needs: {}",
                    name_list(required_children(name).iter().copied())
                )),
            );
        }
    }
    if name == "geometry" && seen.len() != 1 {
        return Err(err_at(
            path,
            doc,
            node,
            format!("<geometry> holds {} shapes, not one", seen.len()),
        )
        .hint("one of <box size>, <cylinder radius length>, <sphere radius>, <mesh filename>"));
    }
    Ok(())
}

/// An element's attributes: known, the required ones present, a joint's type a URDF one.
fn check_attributes(
    path: &Path,
    doc: &roxmltree::Document,
    node: roxmltree::Node,
) -> Result<(), LoadError> {
    let name = node.tag_name().name();
    let (allowed_attrs, required_attrs) = attributes(name);
    for attr in node.attributes() {
        if attr.namespace().is_some() {
            continue; // xmlns-qualified extensions (e.g. xacro:) are not urdf-rs's business
        }
        if !allowed_attrs.contains(&attr.name()) {
            return Err(err_at(
                path,
                doc,
                node,
                format!(
                    "unknown attribute `{}` of <{name}> (urdf-rs would ignore it)",
                    attr.name()
                ),
            )
            .hint(format!(
                "<{name}> takes: {}",
                name_list(allowed_attrs.iter().copied())
            )));
        }
    }
    for req in required_attrs {
        if node.attribute(*req).is_none() {
            return Err(err_at(
                path,
                doc,
                node,
                format!("<{name}> has no `{req}` attribute"),
            )
            .hint(format!(
                "<{name}> needs: {}",
                name_list(required_attrs.iter().copied())
            )));
        }
    }
    if name == "joint" {
        let t = node.attribute("type").unwrap_or_default();
        if !JOINT_TYPES.contains(&t) {
            return Err(err_at(
                path,
                doc,
                node,
                format!(
                    "joint `{}`: type `{t}` is not a URDF joint type",
                    node.attribute("name").unwrap_or_default()
                ),
            )
            .hint("use revolute/continuous (pitch), prismatic (in the x–z plane) or fixed"));
        }
    }
    Ok(())
}

/// The numeric attributes of the subset: element, attribute, how many numbers, the largest magnitude
/// accepted and what the numbers are (for the hint).
const NUMERIC_ATTRIBUTES: &[(&str, &str, usize, f64, &str)] = &[
    ("origin", "xyz", 3, MAX_LENGTH, "m"),
    ("origin", "rpy", 3, MAX_ANGLE, "rad"),
    ("mass", "value", 1, MAX_MASS, "kg"),
    ("inertia", "ixx", 1, MAX_INERTIA, "kg·m²"),
    ("inertia", "ixy", 1, MAX_INERTIA, "kg·m²"),
    ("inertia", "ixz", 1, MAX_INERTIA, "kg·m²"),
    ("inertia", "iyy", 1, MAX_INERTIA, "kg·m²"),
    ("inertia", "iyz", 1, MAX_INERTIA, "kg·m²"),
    ("inertia", "izz", 1, MAX_INERTIA, "kg·m²"),
    ("box", "size", 3, MAX_LENGTH, "m"),
    ("cylinder", "radius", 1, MAX_LENGTH, "m"),
    ("cylinder", "length", 1, MAX_LENGTH, "m"),
    ("sphere", "radius", 1, MAX_LENGTH, "m"),
    ("mesh", "scale", 3, MAX_GENERIC, ""),
    ("color", "rgba", 4, MAX_GENERIC, ""),
    ("axis", "xyz", 3, MAX_GENERIC, ""),
    ("limit", "lower", 1, MAX_GENERIC, ""),
    ("limit", "upper", 1, MAX_GENERIC, ""),
    ("limit", "effort", 1, MAX_GENERIC, ""),
    ("limit", "velocity", 1, MAX_GENERIC, ""),
    ("dynamics", "damping", 1, MAX_GENERIC, ""),
    ("dynamics", "friction", 1, MAX_GENERIC, ""),
    ("calibration", "rising", 1, MAX_GENERIC, ""),
    ("calibration", "falling", 1, MAX_GENERIC, ""),
    ("safety_controller", "soft_lower_limit", 1, MAX_GENERIC, ""),
    ("safety_controller", "soft_upper_limit", 1, MAX_GENERIC, ""),
    ("safety_controller", "k_position", 1, MAX_GENERIC, ""),
    ("safety_controller", "k_velocity", 1, MAX_GENERIC, ""),
];

/// Every numeric attribute must hold the right count of finite numbers of a plausible size. urdf-rs would
/// report a malformed number without a line and accepts `nan`, `inf` and `1e400`; a non-finite or huge
/// value that got through would poison the mechanics (NaN in the mass matrix makes the equilibrium solve
/// spin forever), so the loader rejects them here, where the line is known.
fn check_numbers(path: &Path, doc: &roxmltree::Document) -> Result<(), LoadError> {
    for node in doc.root_element().descendants().filter(|n| n.is_element()) {
        let element = node.tag_name().name();
        for &(e, attr, count, max, unit) in NUMERIC_ATTRIBUTES {
            if e != element {
                continue;
            }
            let Some(text) = node.attribute(attr) else {
                continue;
            };
            let values: Vec<Result<f64, _>> =
                text.split_whitespace().map(str::parse::<f64>).collect();
            let what = format!("<{element} {attr}=\"{}\">", shorten(text));
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            let bad = if values.len() != count {
                Some(format!(
                    "{what} needs {count} number(s), it has {}",
                    values.len()
                ))
            } else if values.iter().any(|v| v.is_err()) {
                Some(format!("{what} is not a number"))
            } else if values.iter().flatten().any(|v| !v.is_finite()) {
                Some(format!("{what} is not finite"))
            } else if values.iter().flatten().any(|v| v.abs() > max) {
                Some(format!(
                    "{what} is implausibly large (|value| > {max:e}{unit})"
                ))
            } else {
                None
            };
            if let Some(msg) = bad {
                return Err(err_at(path, doc, node, msg).hint(format!(
                    "`{attr}` takes {count} finite plain decimal number(s){}, separated by spaces",
                    if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" in{unit}, at most {max:e}")
                    }
                )));
            }
        }
    }
    Ok(())
}

/// At most 40 characters of `s`, for messages.
fn shorten(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

fn err_at(path: &Path, doc: &roxmltree::Document, node: roxmltree::Node, msg: String) -> LoadError {
    let pos = doc.text_pos_at(node.range().start);
    LoadError::at(path, Some(pos.row as usize), Some(pos.col as usize), msg)
}

/// Lines of `<link>` / `<joint>` elements by name, which links have `<inertial>` and which joints `<limit>`.
struct ElementLines {
    robot: usize,
    links: Vec<(String, usize, bool)>,
    joints: Vec<(String, usize, bool)>,
}

impl ElementLines {
    fn new(doc: &roxmltree::Document) -> Self {
        let mut links = Vec::new();
        let mut joints = Vec::new();
        for node in doc.root_element().children().filter(|n| n.is_element()) {
            let line = doc.text_pos_at(node.range().start).row as usize;
            let name = node.attribute("name").unwrap_or_default().to_string();
            match node.tag_name().name() {
                "link" => {
                    let has_inertial = node.children().any(|c| c.has_tag_name("inertial"));
                    links.push((name, line, has_inertial));
                }
                "joint" => {
                    let has_limit = node.children().any(|c| c.has_tag_name("limit"));
                    joints.push((name, line, has_limit));
                }
                _ => {}
            }
        }
        ElementLines {
            robot: doc.text_pos_at(doc.root_element().range().start).row as usize,
            links,
            joints,
        }
    }
}

fn read_links(
    path: &Path,
    robot: &urdf_rs::Robot,
    lines: &ElementLines,
) -> Result<Vec<UrdfLink>, LoadError> {
    let mut seen = HashSet::new();
    let mut out = Vec::with_capacity(robot.links.len());
    for (i, link) in robot.links.iter().enumerate() {
        let (_, line, has_inertial) = lines.links.get(i).cloned().unwrap_or_default();
        let at = |msg: String| LoadError::at(path, Some(line), None, msg);
        if link.name.is_empty() {
            return Err(at("a <link> with an empty name".into())
                .hint("every link needs a unique, non-empty `name`"));
        }
        if !seen.insert(link.name.clone()) {
            return Err(at(format!("duplicate link name `{}`", link.name))
                .hint("link names must be unique"));
        }
        let inertial = if has_inertial {
            Some(read_inertial(link).map_err(|m| {
                at(format!("link `{}`: {m}", link.name)).hint(
                    "<inertial> needs <mass value> ≥ 0 and an inertia tensor with iyy ≥ 0 about the link's y axis, all finite",
                )
            })?)
        } else {
            None
        };
        let visuals = link.visual.iter().filter_map(read_visual).collect();
        out.push(UrdfLink {
            name: link.name.clone(),
            line,
            inertial,
            visuals,
        });
    }
    if out.is_empty() {
        return Err(
            LoadError::at(path, Some(lines.robot), None, "the model has no links")
                .hint("a model needs at least the root link (normally the pelvis)"),
        );
    }
    Ok(out)
}

/// Why a link's `<inertial>` cannot be used (the caller adds the link and its line).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum InertialError {
    /// A negative or non-finite mass.
    #[error("mass {0} kg must be finite and non-negative")]
    Mass(f64),
    /// A non-finite inertia tensor component.
    #[error("inertia values must be finite")]
    NonFiniteInertia,
    /// A non-finite centre of mass.
    #[error("the inertial origin must be finite")]
    NonFiniteOrigin,
    /// The moment of inertia about the link's y axis is negative or not finite.
    #[error(
        "the moment of inertia about the link's y axis is {0} kg·m² (it must be finite and ≥ 0)"
    )]
    Iyy(f64),
}

fn read_inertial(link: &urdf_rs::Link) -> Result<Inertial, InertialError> {
    let i = &link.inertial;
    let mass = i.mass.value;
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(InertialError::Mass(mass));
    }
    let t = &i.inertia;
    let all = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(InertialError::NonFiniteInertia);
    }
    // Rotate the inertia tensor into the link frame; only its yy component matters in the plane.
    let [r, p, y] = i.origin.rpy.0;
    let rot = nalgebra::Rotation3::from_euler_angles(r, p, y);
    let tensor = nalgebra::Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let in_link = rot.matrix() * tensor * rot.matrix().transpose();
    let [cx, _, cz] = i.origin.xyz.0;
    if !(cx.is_finite() && cz.is_finite()) {
        return Err(InertialError::NonFiniteOrigin);
    }
    // NaN-safe (`!(x >= 0)`): a NaN here would pass a `<= 0` test and reach the mass matrix.
    let iyy = in_link[(1, 1)];
    if !(iyy.is_finite() && iyy >= 0.0) {
        return Err(InertialError::Iyy(iyy));
    }
    Ok(Inertial {
        mass,
        com: [cx, cz],
        iyy,
    })
}

fn read_visual(v: &urdf_rs::Visual) -> Option<Visual> {
    let geometry = match &v.geometry {
        urdf_rs::Geometry::Box { size } => Geometry::Box(size.0),
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere(*radius),
        _ => return None,
    };
    let [x, y, z] = v.origin.xyz.0;
    let rgba = v
        .material
        .as_ref()
        .and_then(|m| m.color.as_ref())
        .map(|c| c.rgba.0);
    Some(Visual {
        origin: Pose2 {
            x,
            z,
            pitch: v.origin.rpy.0[1],
        },
        y,
        roll: v.origin.rpy.0[0],
        geometry,
        rgba,
    })
}

fn read_joints(
    path: &Path,
    robot: &urdf_rs::Robot,
    links: &[UrdfLink],
    lines: &ElementLines,
) -> Result<Vec<UrdfJoint>, LoadError> {
    let index: HashMap<&str, usize> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let link_names = || name_list(links.iter().map(|l| l.name.as_str()));
    let mut seen = HashSet::new();
    let mut has_parent: HashMap<usize, String> = HashMap::new();
    let mut out = Vec::with_capacity(robot.joints.len());
    for (i, j) in robot.joints.iter().enumerate() {
        let (line, has_limit) = lines
            .joints
            .get(i)
            .map(|(_, l, h)| (*l, *h))
            .unwrap_or_default();
        let at = |msg: String| {
            LoadError::at(path, Some(line), None, format!("joint `{}`: {msg}", j.name))
        };
        if !seen.insert(j.name.clone()) {
            return Err(at("duplicate joint name".into()).hint("joint names must be unique"));
        }
        let parent = *index.get(j.parent.link.as_str()).ok_or_else(|| {
            at(format!("parent link `{}` does not exist", j.parent.link))
                .hint(format!("links: {}", link_names()))
        })?;
        let child = *index.get(j.child.link.as_str()).ok_or_else(|| {
            at(format!("child link `{}` does not exist", j.child.link))
                .hint(format!("links: {}", link_names()))
        })?;
        if let Some(other) = has_parent.insert(child, j.name.clone()) {
            return Err(at(format!("link `{}` already has a parent joint `{other}`", j.child.link))
                .hint("a URDF is a tree: every link has at most one parent (closed loops are couplings in the posture)"));
        }
        let kind = joint_kind(j).map_err(|m| at(m.0).hint(m.1))?;
        let origin = planar_origin(&j.origin).map_err(|m| {
            at(m.to_string()).hint("only pitch (rpy = 0 p 0) keeps the joint in the sagittal plane")
        })?;
        if kind != UrdfJointKind::Fixed
            && links[child]
                .inertial
                .is_none_or(|i| !(i.mass > 0.0 && i.iyy > 0.0))
        {
            return Err(LoadError::at(path, Some(links[child].line), None, format!(
                "link `{}` moves (joint `{}`) but has no <inertial> with mass > 0 and iyy > 0", links[child].name, j.name))
                .hint("add <inertial><mass value=\"..\"/><inertia ixx=\"..\" iyy=\"..\" izz=\"..\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"));
        }
        let damping = j.dynamics.as_ref().map(|d| d.damping);
        let bounded = has_limit && kind != UrdfJointKind::Fixed;
        let limit =
            (bounded && j.joint_type != urdf_rs::JointType::Continuous).then_some(JointLimit {
                lower: j.limit.lower,
                upper: j.limit.upper,
                line,
            });
        if let Some(l) = limit.filter(|l| l.lower > l.upper) {
            return Err(at(format!(
                "<limit> lower {} is above upper {}",
                l.lower, l.upper
            ))
            .hint("the joint's position limit runs from lower to upper (rad for a revolute joint, m for a prismatic one)"));
        }
        out.push(UrdfJoint {
            name: j.name.clone(),
            line,
            kind,
            parent,
            child,
            origin,
            damping,
            limit,
        });
    }
    Ok(out)
}

fn joint_kind(j: &urdf_rs::Joint) -> Result<UrdfJointKind, (String, String)> {
    let [ax, ay, az] = j.axis.xyz.0;
    let norm = (ax * ax + ay * ay + az * az).sqrt();
    let axis_hint = "a revolute joint pitches about `0 1 0` or `0 -1 0`; a prismatic axis lies in the x–z plane (y = 0)";
    if !(norm.is_finite() && norm > 0.0) {
        return Err((
            format!("axis `{ax} {ay} {az}` has no direction"),
            axis_hint.into(),
        ));
    }
    let (ax, ay, az) = (ax / norm, ay / norm, az / norm);
    match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            if ax.abs() > PLANAR_TOLERANCE || az.abs() > PLANAR_TOLERANCE {
                return Err((
                    format!("revolute axis `{ax} {ay} {az}` is out of the sagittal plane"),
                    axis_hint.into(),
                ));
            }
            Ok(UrdfJointKind::Revolute { sign: ay.signum() })
        }
        urdf_rs::JointType::Prismatic => {
            if ay.abs() > PLANAR_TOLERANCE {
                return Err((
                    format!("prismatic axis `{ax} {ay} {az}` leaves the x–z plane"),
                    axis_hint.into(),
                ));
            }
            let n = (ax * ax + az * az).sqrt();
            Ok(UrdfJointKind::Prismatic {
                axis: [ax / n, az / n],
            })
        }
        urdf_rs::JointType::Fixed => Ok(UrdfJointKind::Fixed),
        ref other => Err((
            format!("joint type `{other:?}` is not in the planar subset"),
            "use revolute/continuous (pitch), prismatic (in the x–z plane) or fixed".into(),
        )),
    }
}

/// Why a joint origin leaves the sagittal plane (the caller adds the joint and its line).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum OriginError {
    /// A non-finite position or angle.
    #[error("origin values must be finite")]
    NonFinite,
    /// Roll or yaw: the joint would turn out of the x–z plane.
    #[error("origin rpy `{} {} {}` rolls or yaws the joint out of the sagittal plane", .0[0], .0[1], .0[2])]
    OutOfPlane([f64; 3]),
}

fn planar_origin(o: &urdf_rs::Pose) -> Result<Pose2, OriginError> {
    let [x, _y, z] = o.xyz.0;
    let [r, p, yaw] = o.rpy.0;
    if ![x, z, r, p, yaw].iter().all(|v| v.is_finite()) {
        return Err(OriginError::NonFinite);
    }
    if r.abs() > PLANAR_TOLERANCE || yaw.abs() > PLANAR_TOLERANCE {
        return Err(OriginError::OutOfPlane([r, p, yaw]));
    }
    Ok(Pose2 { x, z, pitch: p })
}

fn find_roots(
    path: &Path,
    links: &[UrdfLink],
    joints: &[UrdfJoint],
) -> Result<Vec<usize>, LoadError> {
    let children: HashSet<usize> = joints.iter().map(|j| j.child).collect();
    let roots: Vec<usize> = (0..links.len()).filter(|i| !children.contains(i)).collect();
    if roots.is_empty() {
        return Err(LoadError::at(
            path,
            Some(links[0].line),
            None,
            format!(
                "every link has a parent (`{}` too): the joints form a loop",
                links[0].name
            ),
        )
        .hint("at least one link (a root, normally the pelvis) must be nobody's child"));
    }
    // One parent per link: the links form trees iff every link reaches a parentless one (no cycle among
    // the others). A parent table rather than a search of the joints per step keeps the walk O(n²) in the
    // worst case instead of O(n³), which matters for a (hostile) URDF with thousands of links.
    let mut parent = vec![None; links.len()];
    for j in joints {
        parent[j.child] = Some(j.parent);
    }
    for (i, l) in links.iter().enumerate() {
        let mut cur = i;
        for _ in 0..=links.len() {
            match parent[cur] {
                Some(p) => cur = p,
                None => break,
            }
        }
        if parent[cur].is_some() {
            return Err(LoadError::at(
                path,
                Some(l.line),
                None,
                format!("link `{}` is on a closed loop of joints", l.name),
            )
            .hint("a URDF is a tree; express closed loops as couplings in the posture"));
        }
    }
    Ok(roots)
}
