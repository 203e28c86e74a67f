//! MuJoCo MJCF export of a prepared [`System`], for the peer benchmark (benches/peers/mujoco_compare.py).
//!
//! What maps exactly: the body tree (nested `<body>`s; `inertial` with mass, centre of mass and `iyy`, with
//! `ixx = izz = iyy` since only pitch turns), revolute joints as `hinge` about ±y, prismatic joints as
//! `slide`, the free root DoFs as `slide` x / `slide` z / `hinge` y on the root body (in that order, so
//! they are the seat-frame x, z and absolute pitch), joint spring–dampers as `stiffness`/`springref`
//! (= the System's `joint_rest`, so the equilibrium and preloads match) and `damping`, gravity along −z.
//!
//! What is approximate: each coupling becomes two spatial tendons (normal and shear), each between a site
//! at the body point and a site placed [`TENDON_LENGTH`] behind the other end along b's normal (or shear)
//! axis. A tendon's length is then L + δ to first order, so it acts as the linear spring–damper along that
//! axis; the error is second order in the transverse deflection (a preload T adds a transverse stiffness
//! T/L, and the line of action tilts by δ/L). `springlength` is set so each tendon carries the System's
//! preload at the equilibrium. Unilateral contact is not exported (couplings are bilateral: linear,
//! small-amplitude benchmarks only). Supports move rigidly with their input channel: each channel is a heavy
//! body (`PLATFORM_MASS`, gravity-compensated) with slide x / slide z joints whose state the driver sets
//! every step (not a mocap body: MuJoCo gives mocap bodies zero velocity, so tendon damping would see the
//! body's absolute velocity instead of the relative one). Channel pitch is not exported.

use std::fmt::Write as _;

use crate::mechanics::system::ResolvedEnd;
use crate::mechanics::System;
use crate::model::{Attachment, DofKind, Model, RootCoordinate};
use crate::planar::{constant, to_array, Rot2};

/// Distance (m) from each coupling end to its tendon's far site.
pub const TENDON_LENGTH: f64 = 10.0;
/// Mass (kg) of a channel platform body: heavy enough that the body's reaction does not move it.
pub const PLATFORM_MASS: f64 = 1.0e6;

/// MJCF options.
#[derive(Debug, Clone, Copy)]
pub struct MjcfOptions {
    /// `option timestep` (s).
    pub timestep: f64,
}

impl Default for MjcfOptions {
    fn default() -> Self {
        MjcfOptions { timestep: 1e-3 }
    }
}

/// `R(θ) r` for a stored point or axis `[x, z]` (the rotation of [`crate::planar`]).
fn rot(theta: f64, r: [f64; 2]) -> [f64; 2] {
    to_array(Rot2::new(theta).apply(constant(r)))
}

fn quat(theta: f64) -> String {
    format!("{} 0 {} 0", (theta / 2.0).cos(), (theta / 2.0).sin())
}

fn name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Why a system cannot be exported to MJCF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjcfError {
    /// A joint spring with a cubic or tabulated law (MuJoCo's joint springs are linear).
    #[error("joint {0}: only linear springs can be exported to MJCF")]
    NonlinearJointSpring(String),
    /// A coupling spring with a cubic or tabulated law (MuJoCo's tendon springs are linear).
    #[error("coupling {0}: only linear springs can be exported to MJCF")]
    NonlinearCouplingSpring(String),
    /// A bushing's rotational component or a series element: no MuJoCo tendon acts on a relative pitch
    /// between two free bodies or through a massless node.
    #[error("coupling {0}: its {1} cannot be exported to MJCF (MuJoCo tendons act along lengths between sites; a relative-pitch spring or a massless series node has no MJCF element)")]
    Unexportable(String, &'static str),
}

/// The MJCF text of `sys` at its static equilibrium (keyframe `equilibrium`). Only linear spring laws can be
/// exported (MuJoCo's joint and tendon springs are linear): a cubic or tabulated law is an error naming it.
pub fn to_mjcf(sys: &System, opts: &MjcfOptions) -> Result<String, MjcfError> {
    let m = &sys.model;
    check_exportable(m)?;
    let (body_sites, channel_sites, tendons) = sites_and_tendons(sys);
    let mut out = String::new();
    let _ = writeln!(out, "<mujoco model=\"{}\">", name(&m.name));
    let _ = writeln!(
        out,
        "  <!-- exported by seatdyn from {}; see src/output/mjcf.rs for what is approximate -->",
        m.posture_file.display()
    );
    let _ = writeln!(out, "  <compiler angle=\"radian\" autolimits=\"true\"/>");
    let _ = writeln!(
        out,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"implicitfast\">\n    <flag contact=\"disable\"/>\n  </option>",
        opts.timestep, -m.gravity
    );
    let _ = writeln!(out, "  <worldbody>");
    let mut qpos: Vec<f64> = Vec::new();
    write_channels(&mut out, m, &channel_sites, &mut qpos);
    write_tree(&mut out, sys, &body_sites, &mut qpos);
    write_footer(&mut out, m, &tendons, &qpos);
    Ok(out)
}

/// Refuses what MJCF cannot hold: nonlinear spring laws, bushings' pitch components, series elements.
fn check_exportable(m: &Model) -> Result<(), MjcfError> {
    let nonlinear = |s: &crate::model::Spring| s.cubic != 0.0 || s.table.is_some();
    for js in &m.joint_springs {
        if nonlinear(&js.spring) {
            return Err(MjcfError::NonlinearJointSpring(m.dofs[js.dof].name.clone()));
        }
    }
    for c in &m.couplings {
        if nonlinear(&c.normal) || nonlinear(&c.shear) {
            return Err(MjcfError::NonlinearCouplingSpring(c.name.clone()));
        }
        if c.pitch.stiffness != 0.0 || c.pitch.damping != 0.0 {
            return Err(MjcfError::Unexportable(c.name.clone(), "`pitch` component"));
        }
        if c.series.iter().any(Option::is_some) {
            return Err(MjcfError::Unexportable(c.name.clone(), "`series` element"));
        }
    }
    Ok(())
}

/// Sites per body and per channel, (name, [x, z]) in that frame, and the coupling springs as MuJoCo
/// spatial tendons between them.
type Sites = Vec<Vec<(String, [f64; 2])>>;

fn sites_and_tendons(sys: &System) -> (Sites, Sites, String) {
    let m = &sys.model;
    let placement = sys.placement(&sys.equilibrium, &vec![0.0; m.inputs.len()]);
    let mut body_sites: Vec<Vec<(String, [f64; 2])>> = vec![Vec::new(); m.bodies.len()];
    let mut channel_sites: Vec<Vec<(String, [f64; 2])>> = vec![Vec::new(); m.channels.len()];
    for s in &m.sensors {
        body_sites[s.at.body].push((format!("sensor_{}", name(&s.name)), s.at.point));
    }
    let mut tendons = String::new();
    for (i, (c, r)) in m.couplings.iter().zip(&sys.couplings).enumerate() {
        let cn = format!("c{}_{}", i, name(&c.name));
        body_sites[c.a.body].push((format!("{cn}_a"), c.a.point));
        let (pa, pb) = placement.couplings[i];
        let d = [pa[0] - pb[0], pa[1] - pb[1]];
        // b's axes (seat frame) at the equilibrium.
        let theta_b = match r.end {
            ResolvedEnd::Support { support, .. } => placement.supports[support].pitch,
            ResolvedEnd::Body { body, .. } => placement.bodies[body].pitch + c.b_pitch,
        };
        let n = rot(theta_b, [0.0, 1.0]);
        let t = rot(theta_b, [1.0, 0.0]);
        for (tag, axis_local, axis, spring, rest) in [
            ("n", rot(c.b_pitch, [0.0, 1.0]), n, c.normal, r.rest[0]),
            ("t", rot(c.b_pitch, [1.0, 0.0]), t, c.shear, r.rest[1]),
        ] {
            if spring.stiffness == 0.0 && spring.damping == 0.0 {
                continue;
            }
            let site = format!("{cn}_{tag}");
            match r.end {
                ResolvedEnd::Support { support, point } => {
                    let s = &m.supports[support];
                    let p = rot(s.frame.pitch, point);
                    let w = [
                        s.frame.x + p[0] - TENDON_LENGTH * axis[0],
                        s.frame.z + p[1] - TENDON_LENGTH * axis[1],
                    ];
                    channel_sites[s.channel].push((site.clone(), w));
                }
                ResolvedEnd::Body { body, point } => {
                    let w = [
                        point[0] - TENDON_LENGTH * axis_local[0],
                        point[1] - TENDON_LENGTH * axis_local[1],
                    ];
                    body_sites[body].push((site.clone(), w));
                }
            }
            // Length at the equilibrium, and the deflection that carries the preload there.
            let e = [
                d[0] + TENDON_LENGTH * axis[0],
                d[1] + TENDON_LENGTH * axis[1],
            ];
            let len = (e[0] * e[0] + e[1] * e[1]).sqrt();
            let delta = d[0] * axis[0] + d[1] * axis[1];
            let springlength = len - (delta - rest);
            let _ = writeln!(
                tendons,
                "    <spatial name=\"{site}\" stiffness=\"{}\" damping=\"{}\" springlength=\"{springlength}\">\n      <site site=\"{cn}_a\"/>\n      <site site=\"{site}\"/>\n    </spatial>",
                spring.stiffness, spring.damping
            );
        }
    }

    (body_sites, channel_sites, tendons)
}

/// The input channels' platforms (their joints come first in qpos).
fn write_channels(out: &mut String, m: &Model, channel_sites: &Sites, qpos: &mut Vec<f64>) {
    for (ci, ch) in m.channels.iter().enumerate() {
        let cn = name(&ch.name);
        let _ = writeln!(
            out,
            "    <body name=\"channel_{cn}\" pos=\"0 0 0\" gravcomp=\"1\">"
        );
        let _ = writeln!(out, "      <inertial pos=\"0 0 0\" mass=\"{PLATFORM_MASS}\" diaginertia=\"{PLATFORM_MASS} {PLATFORM_MASS} {PLATFORM_MASS}\"/>");
        let _ = writeln!(
            out,
            "      <joint name=\"channel_{cn}_x\" type=\"slide\" axis=\"1 0 0\"/>"
        );
        let _ = writeln!(
            out,
            "      <joint name=\"channel_{cn}_z\" type=\"slide\" axis=\"0 0 1\"/>"
        );
        qpos.extend([0.0, 0.0]);
        for (s, p) in &channel_sites[ci] {
            let _ = writeln!(
                out,
                "      <site name=\"{s}\" pos=\"{} 0 {}\"/>",
                p[0], p[1]
            );
        }
        let _ = writeln!(out, "    </body>");
    }
}

/// The body tree, depth first, each body with its joints (and their springs) and sites.
fn write_tree(out: &mut String, sys: &System, body_sites: &Sites, qpos: &mut Vec<f64>) {
    let m = &sys.model;
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); m.bodies.len()];
    for (i, b) in m.bodies.iter().enumerate() {
        if let Attachment::Joint { parent, .. } = b.attachment {
            children[parent].push(i);
        }
    }
    let mut stack: Vec<(usize, bool)> = vec![(0, false)];
    while let Some((i, closing)) = stack.pop() {
        let b = &m.bodies[i];
        if closing {
            let _ = writeln!(out, "    </body>");
            continue;
        }
        let (joints, pos, theta) = body_joints(sys, i, qpos);
        let _ = writeln!(
            out,
            "    <body name=\"{}\" pos=\"{} 0 {}\" quat=\"{}\">",
            name(&b.name),
            pos[0],
            pos[1],
            quat(theta)
        );
        let _ = writeln!(
            out,
            "      <inertial pos=\"{} 0 {}\" mass=\"{}\" diaginertia=\"{i} {i} {i}\"/>",
            b.com[0],
            b.com[1],
            b.mass,
            i = b.iyy
        );
        out.push_str(&joints);
        for (s, p) in &body_sites[i] {
            let _ = writeln!(
                out,
                "      <site name=\"{s}\" pos=\"{} 0 {}\"/>",
                p[0], p[1]
            );
        }
        stack.push((i, true));
        for &c in children[i].iter().rev() {
            stack.push((c, false));
        }
    }
}

/// Body `i`'s joint elements (with their springs), its position and pitch in the parent; its
/// coordinates' equilibrium values are appended to `qpos`.
fn body_joints(sys: &System, i: usize, qpos: &mut Vec<f64>) -> (String, [f64; 2], f64) {
    let m = &sys.model;
    let eq = &sys.equilibrium;
    let b = &m.bodies[i];
    let spring_of = |dof: usize| m.joint_springs.iter().position(|s| s.dof == dof);
    let mut joints = String::new();
    let spring_attrs = |dof: usize| match spring_of(dof) {
        Some(k) => format!(
            " stiffness=\"{}\" springref=\"{}\" damping=\"{}\"",
            m.joint_springs[k].spring.stiffness,
            sys.joint_rest[k],
            m.joint_springs[k].spring.damping
        ),
        None => String::new(),
    };
    let (pos, theta) = match b.attachment {
        Attachment::Root(coords) => {
            let fixed = |c: RootCoordinate| match c {
                RootCoordinate::Fixed(v) => v,
                RootCoordinate::Free(_) => 0.0,
            };
            let theta = fixed(coords[2]);
            let ax = rot(-theta, [1.0, 0.0]);
            let az = rot(-theta, [0.0, 1.0]);
            for (k, (c, axis)) in coords.iter().zip([Some(ax), Some(az), None]).enumerate() {
                if let RootCoordinate::Free(dof) = *c {
                    let jn = name(&m.dofs[dof].name);
                    match axis {
                        Some(a) => {
                            let _ = writeln!(
                                joints,
                                "      <joint name=\"{jn}\" type=\"slide\" axis=\"{} 0 {}\"{}/>",
                                a[0],
                                a[1],
                                spring_attrs(dof)
                            );
                        }
                        None => {
                            let _ = writeln!(
                                joints,
                                "      <joint name=\"{jn}\" type=\"hinge\" axis=\"0 1 0\"{}/>",
                                spring_attrs(dof)
                            );
                        }
                    }
                    let _ = k;
                    qpos.push(eq[dof]);
                }
            }
            ([fixed(coords[0]), fixed(coords[1])], theta)
        }
        Attachment::Joint { origin, dof, .. } => {
            let jn = name(&m.dofs[dof].name);
            match m.dofs[dof].kind {
                DofKind::Revolute { sign, .. } => {
                    let _ = writeln!(
                        joints,
                        "      <joint name=\"{jn}\" type=\"hinge\" axis=\"0 {sign} 0\"{}/>",
                        spring_attrs(dof)
                    );
                }
                DofKind::Prismatic { axis, .. } => {
                    let _ = writeln!(
                        joints,
                        "      <joint name=\"{jn}\" type=\"slide\" axis=\"{} 0 {}\"{}/>",
                        axis[0],
                        axis[1],
                        spring_attrs(dof)
                    );
                }
                _ => {}
            }
            qpos.push(eq[dof]);
            ([origin.x, origin.z], origin.pitch)
        }
    };
    (joints, pos, theta)
}

/// The tendons, sensors and the equilibrium keyframe.
fn write_footer(out: &mut String, m: &Model, tendons: &str, qpos: &[f64]) {
    let _ = writeln!(out, "  </worldbody>");
    let _ = writeln!(out, "  <tendon>\n{tendons}  </tendon>");
    let _ = writeln!(out, "  <sensor>");
    for s in &m.sensors {
        let sn = name(&s.name);
        let _ = writeln!(
            out,
            "    <framepos name=\"{sn}_pos\" objtype=\"site\" objname=\"sensor_{sn}\"/>"
        );
    }
    let _ = writeln!(out, "  </sensor>");
    let q: Vec<String> = qpos.iter().map(|v| v.to_string()).collect();
    let _ = writeln!(
        out,
        "  <keyframe>\n    <key name=\"equilibrium\" qpos=\"{}\"/>\n  </keyframe>",
        q.join(" ")
    );
    let _ = writeln!(out, "</mujoco>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    #[test]
    fn example_posture_exports_a_consistent_tree() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("postures/example-upright.yaml");
        let sys = System::new(Model::load(&path).unwrap()).unwrap();
        let xml = to_mjcf(&sys, &MjcfOptions::default()).unwrap();
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let joints: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("joint"))
            .collect();
        // Two platform joints per channel, then one per generalised coordinate.
        assert_eq!(
            joints.len(),
            2 * sys.model.channels.len() + sys.model.ndof()
        );
        let key = doc.descendants().find(|n| n.has_tag_name("key")).unwrap();
        assert_eq!(
            key.attribute("qpos").unwrap().split_whitespace().count(),
            joints.len()
        );
        let bodies = doc.descendants().filter(|n| n.has_tag_name("body")).count();
        assert_eq!(bodies, sys.model.bodies.len() + sys.model.channels.len());
        // Two tendons (normal, shear) per coupling with any spring.
        let tendons = doc
            .descendants()
            .filter(|n| n.has_tag_name("spatial"))
            .count();
        assert_eq!(tendons, 2 * sys.model.couplings.len());
    }
}
