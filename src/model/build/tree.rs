//! The rigid bodies of the tree: roots, joints (fixed joints merged), coordinates, the posture's values
//! for them, and the joint springs.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::context::*;
use crate::model::error::{name_list, LoadError};
use crate::model::posture::{DirectionSpec, PostureFile, RootSpec};
use crate::model::urdf::{UrdfJointKind, UrdfTree};
use crate::model::*;
use crate::planar::Pose2;

pub(super) fn resolve(posture: &Path, model: &str) -> PathBuf {
    let dir = posture.parent().unwrap_or(Path::new(""));
    dir.join(model)
}

pub(super) fn direction(d: DirectionSpec) -> Direction {
    match d {
        DirectionSpec::X => Direction::X,
        DirectionSpec::Z => Direction::Z,
        DirectionSpec::Pitch => Direction::Pitch,
    }
}

pub(super) type Links = Vec<(String, BodyPoint, f64)>;

/// Each root's coordinates and its posture pose (x, z, pitch).
pub(super) type RootPoses = Vec<([RootCoordinate; 3], [f64; 3])>;

/// What [`Builder::bodies`] produces: bodies, coordinates, link frames and the root poses.
pub(super) type Tree = (Vec<Body>, Vec<Dof>, Links, RootPoses);

pub(super) struct Builder<'a> {
    pub(super) p: &'a Posture<'a>,
    pub(super) f: &'a PostureFile,
    pub(super) tree: &'a UrdfTree,
    pub(super) urdf_file: &'a Path,
}

impl<'a> Builder<'a> {
    /// The `root:` block, or each entry of `roots:`, with its key for errors; every parentless URDF link
    /// must be one of them, and each of them a parentless link.
    pub(super) fn root_specs(&self) -> Result<Vec<(String, &'a RootSpec)>, LoadError> {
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
    pub(super) fn root_coordinates(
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
    pub(super) fn bodies(&mut self) -> Result<Tree, LoadError> {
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
            let (body, pose) =
                place_link(tree, li, &roots, &joint_dof, &mut bodies, &links, &mut dofs);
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

    pub(super) fn posture_coordinates(
        &self,
        dofs: &[Dof],
        roots: &RootPoses,
    ) -> Result<Vec<f64>, LoadError> {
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

    pub(super) fn joint_dof(&self, dofs: &[Dof], name: &str) -> Option<usize> {
        dofs.iter().position(|d| d.name == name && d.is_joint())
    }

    pub(super) fn unknown_joint(&self, key: &str, name: &str, dofs: &[Dof]) -> LoadError {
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

    pub(super) fn joint_springs(&self, dofs: &[Dof]) -> Result<Vec<JointSpring>, LoadError> {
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
}

pub(super) fn unreachable_fixed() -> DofKind {
    // Fixed joints never get a coordinate (joint_dof is None for them); kept total rather than panicking.
    DofKind::RootX
}

pub(super) fn link_frame(links: &Links, name: &str) -> (usize, Pose2) {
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

pub(super) fn new_body(link: &crate::model::urdf::UrdfLink, attachment: Attachment) -> Body {
    let i = link.inertial.unwrap_or(crate::model::urdf::Inertial {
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
pub(super) fn merge_into(body: &mut Body, link: &crate::model::urdf::UrdfLink, pose: &Pose2) {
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

/// Where link `li` goes: a root becomes a body of its own; a child either merges into its parent's body
/// (a fixed joint, or a joint the posture does not free) or becomes a body on its joint's coordinate,
/// whose kind is set here. Returns the body and the link's pose in that body's frame.
fn place_link(
    tree: &UrdfTree,
    li: usize,
    roots: &[(usize, [RootCoordinate; 3])],
    joint_dof: &[Option<usize>],
    bodies: &mut Vec<Body>,
    links: &Links,
    dofs: &mut [Dof],
) -> (usize, Pose2) {
    let link = &tree.links[li];
    match tree.parent_joint(li) {
        None => {
            let coords = roots
                .iter()
                .find(|(r, _)| *r == li)
                .map_or([RootCoordinate::Fixed(0.0); 3], |(_, c)| *c);
            bodies.push(new_body(link, Attachment::Root(coords)));
            (bodies.len() - 1, Pose2::IDENTITY)
        }
        Some(j) => {
            let (pb, ppitch_pose) = link_frame(links, &tree.links[j.parent].name);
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
                        UrdfJointKind::Revolute { sign } => DofKind::Revolute { body, sign },
                        UrdfJointKind::Prismatic { axis } => DofKind::Prismatic { body, axis },
                        UrdfJointKind::Fixed => unreachable_fixed(),
                    };
                    (body, Pose2::IDENTITY)
                }
            }
        }
    }
}
