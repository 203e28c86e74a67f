//! The same model in rapier3d (`rapier3d-f64`): an independent cross-check of seatdyn's own integrator, not
//! the main engine (DESIGN.md, Numerics). See `docs/rapier.md` for the mapping and the measured agreement.
//!
//! - One dynamic rigid body per seatdyn body (mass, centre of mass, I_yy; I_xx = I_zz = I_yy, which planar
//!   motion never uses), every body locked to the x–z plane (`LockedAxes`: y translation, roll and yaw).
//! - Root: free coordinates are free; a held pitch locks the body's rotation about y; a held x or z with a
//!   free pitch is a joint to a fixed base (the held coordinate is the body *frame origin*, not the centre
//!   of mass); a fully held root is a fixed body.
//! - Joints: impulse joints with revolute or prismatic axes (a `GenericJoint` with rapier's
//!   `LOCKED_REVOLUTE_AXES` / `LOCKED_PRISMATIC_AXES`, whose frames put the joint axis on the joint frame's
//!   x axis), each with a `MotorModel::ForceBased` position motor: stiffness and damping of the joint spring,
//!   target its rest position.
//! - Couplings: external point forces, recomputed before every rapier step from rapier's body poses and
//!   velocities with the coupling law of `docs/model-format.md` (b-end moment included; unilateral normal
//!   forces never pull). Supports are kinematic: their prescribed motion enters the coupling law directly.
//! - Gravity −z. Start: the static equilibrium `sys.equilibrium`, at rest.
//!
//! Outputs per sample: q recovered from the poses (root x, z, pitch of the body frame; revolute angles as
//! relative pitch; prismatic as relative displacement along the axis), q̇ likewise from the velocities,
//! q̈ and sensor accelerations by a central difference of velocities over the two rapier steps around the
//! sample, support and coupling forces from the coupling law at the sample.

use nalgebra::Vector2;
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::{
    GenericJointBuilder, JointAxesMask, JointAxis, LockedAxes, MassProperties, MotorModel,
    PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};

use crate::analysis::time::trajectory::{Sample, Trajectory};
use crate::mechanics::system::ResolvedEnd;
use crate::mechanics::{Placement, System};
use crate::model::{Attachment, DofKind, Model, RootCoordinate};
use crate::planar::{perp, xz, Planar, Pose2, Rot2};

/// Why a rapier run could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RapierError {
    /// `dt`, `duration` or `substeps` out of range.
    #[error("invalid time step: {0}")]
    InvalidStep(String),
    /// A moving body without mass (rapier treats zero mass as infinite).
    #[error(
        "body `{0}` moves but has no mass; rapier needs a positive mass for every moving body"
    )]
    Massless(String),
    /// A body that can pitch without a moment of inertia.
    #[error(
        "body `{0}` can pitch but has no moment of inertia (I_yy = 0); rapier needs a positive one"
    )]
    NoInertia(String),
    /// The state became non-finite.
    #[error("the rapier simulation diverged at t = {0} s (try a smaller dt or more substeps)")]
    Diverged(f64),
    /// A series element: its massless node has a first-order equation rapier cannot step.
    #[error("coupling `{0}` has a `series` element; its massless node is a first-order state that rapier cannot step (use the native engine)")]
    Series(String),
}

/// Prescribed input motion: `f(t, u, u̇, ü)` fills displacement, velocity and acceleration of every model
/// input (`model.inputs` order).
pub type InputFn<'a> = &'a dyn Fn(f64, &mut [f64], &mut [f64], &mut [f64]);

/// Simulates `sys` in rapier under the input motion `input` for `duration` seconds, sampling every `dt`.
///
/// Each output interval is `substeps` rapier steps of `dt / substeps` (rapier's own internal solver
/// iterations left at its default); coupling forces and input motion are refreshed before every step.
pub fn simulate_rapier(
    sys: &System,
    input: InputFn,
    duration: f64,
    dt: f64,
    substeps: usize,
) -> Result<Trajectory, RapierError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(RapierError::InvalidStep(format!(
            "dt = {dt} s must be positive"
        )));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(RapierError::InvalidStep(format!(
            "duration = {duration} s must be finite and not negative"
        )));
    }
    if substeps == 0 {
        return Err(RapierError::InvalidStep(
            "substeps must be at least 1".into(),
        ));
    }
    let mut engine = Engine::new(sys, dt / substeps as f64)?;
    let n = (duration / dt).round() as usize;
    let h = dt / substeps as f64;
    let ni = sys.model.inputs.len();
    let (mut u, mut ud, mut udd) = (vec![0.0; ni], vec![0.0; ni], vec![0.0; ni]);
    let mut samples = Vec::with_capacity(n + 1);
    let mut prev: Option<Kinematics> = None;
    let mut cur = engine.kinematics();
    for k in 0..=n {
        let t = k as f64 * dt;
        input(t, &mut u, &mut ud, &mut udd);
        let forces = engine.apply_couplings(&u, &ud);
        engine.world.step();
        let next = engine.kinematics();
        let (span, before) = match &prev {
            Some(p) => (2.0 * h, p),
            None => (h, &cur),
        };
        let rate = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| (x - y) / span).collect()
        };
        let sample = Sample {
            t,
            q: cur.q.clone(),
            qd: cur.qd.clone(),
            qdd: rate(&next.qd, &before.qd),
            u: u.clone(),
            ud: ud.clone(),
            udd: udd.clone(),
            support_forces: forces.support,
            coupling_forces: forces.coupling,
            sensor_accelerations: next
                .sensors
                .iter()
                .zip(&before.sensors)
                .map(|(a, b)| [0, 1, 2].map(|i| (a[i] - b[i]) / span))
                .collect(),
        };
        if !(sample.q.iter().chain(&sample.qd).all(|v| v.is_finite())
            && next.qd.iter().all(|v| v.is_finite()))
        {
            return Err(RapierError::Diverged(t));
        }
        samples.push(sample);
        if k == n {
            break;
        }
        prev = Some(std::mem::replace(&mut cur, next));
        for s in 1..substeps {
            let ts = (k * substeps + s) as f64 * h;
            input(ts, &mut u, &mut ud, &mut udd);
            engine.apply_couplings(&u, &ud);
            engine.world.step();
            let next = engine.kinematics();
            prev = Some(std::mem::replace(&mut cur, next));
        }
    }
    Ok(Trajectory { samples })
}

/// Coupling forces at one instant, as reported in a [`Sample`].
struct Forces {
    support: Vec<[f64; 2]>,
    coupling: Vec<[f64; 2]>,
}

/// Coordinates, rates and sensor-point velocities (x, z, pitch rate) recovered from rapier's state.
#[derive(Debug, Clone)]
struct Kinematics {
    q: Vec<f64>,
    qd: Vec<f64>,
    sensors: Vec<[f64; 3]>,
}

/// The planar motion of one body frame: origin, pitch, and their rates.
#[derive(Debug, Clone, Copy)]
struct Frame {
    p: Vector2<f64>,
    theta: f64,
    /// Centre of mass (world).
    com: Vector2<f64>,
    /// Velocity of the centre of mass.
    vcom: Vector2<f64>,
    omega: f64,
}

impl Frame {
    /// A body-fixed point (body frame) in the world, and its velocity.
    fn point(&self, r: [f64; 2]) -> (Vector2<f64>, Vector2<f64>) {
        let p = self.p + Rot2::new(self.theta).apply(xz(r[0], r[1]));
        (p, self.vcom + perp(p - self.com) * self.omega)
    }
}

/// Wraps an angle into (−π, π].
fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    a - two_pi * ((a + std::f64::consts::PI) / two_pi).ceil() + two_pi
}

/// A planar vector (x, z) as rapier's 3-D vector (y = 0).
fn v3(p: Vector2<f64>) -> Vector {
    Vector::new(p.x(), 0.0, p.z())
}

fn pose3(p: Pose2) -> Pose {
    Pose::from_parts(
        Vector::new(p.x, 0.0, p.z),
        Rotation::from_rotation_y(p.pitch),
    )
}

/// Rotation taking the joint frame's x axis onto the direction `d` (unit, x–z plane, or ±y).
fn x_onto(d: Vector) -> Rotation {
    Rotation::from_rotation_arc(Vector::X, d)
}

struct Engine<'a> {
    sys: &'a System,
    world: PhysicsWorld,
    handles: Vec<RigidBodyHandle>,
    /// Previous pitch of every body, to unwrap the pitch recovered from rapier's rotations.
    pitch: std::cell::RefCell<Vec<f64>>,
    /// Previous coordinates (to unwrap angles).
    last_q: std::cell::RefCell<Vec<f64>>,
}

impl<'a> Engine<'a> {
    fn new(sys: &'a System, h: f64) -> Result<Engine<'a>, RapierError> {
        let model = &sys.model;
        if let Some(c) = model
            .couplings
            .iter()
            .find(|c| c.series.iter().any(Option::is_some))
        {
            return Err(RapierError::Series(c.name.clone()));
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -model.gravity);
        world.integration_parameters.dt = h;
        let zu = vec![0.0; model.inputs.len()];
        let placement = sys.placement(&sys.equilibrium, &zu);
        let handles = insert_bodies(&mut world, model, &placement)?;
        insert_joints(&mut world, sys, &handles);
        Ok(Engine {
            sys,
            world,
            handles,
            pitch: std::cell::RefCell::new(placement.bodies.iter().map(|p| p.pitch).collect()),
            last_q: std::cell::RefCell::new(sys.equilibrium.clone()),
        })
    }

    /// Every body's planar frame from rapier's state.
    fn frames(&self) -> Vec<Frame> {
        let mut last = self.pitch.borrow_mut();
        self.handles
            .iter()
            .enumerate()
            .map(|(b, h)| {
                let rb = &self.world.bodies[*h];
                let pos = rb.position();
                let x = pos.rotation * Vector::X;
                let theta = last[b] + wrap(f64::atan2(-x.z, x.x) - last[b]);
                last[b] = theta;
                let com = rb.center_of_mass();
                let v = rb.linvel();
                Frame {
                    p: xz(pos.translation.x, pos.translation.z),
                    theta,
                    com: xz(com.x, com.z),
                    vcom: xz(v.x, v.z),
                    omega: rb.angvel().y,
                }
            })
            .collect()
    }

    /// Coordinates, rates and sensor velocities now.
    fn kinematics(&self) -> Kinematics {
        let model = &self.sys.model;
        let frames = self.frames();
        let mut q = vec![0.0; model.ndof()];
        let mut qd = vec![0.0; model.ndof()];
        let mut last = self.last_q.borrow_mut();
        for (b, body) in model.bodies.iter().enumerate() {
            let f = frames[b];
            match body.attachment {
                Attachment::Root(root) => {
                    let (_, v) = f.point([0.0, 0.0]);
                    for (k, (value, rate)) in
                        [(f.p.x(), v.x()), (f.p.z(), v.z()), (f.theta, f.omega)]
                            .into_iter()
                            .enumerate()
                    {
                        if let RootCoordinate::Free(i) = root[k] {
                            q[i] = value;
                            qd[i] = rate;
                        }
                    }
                }
                Attachment::Joint {
                    parent,
                    origin,
                    dof,
                } => {
                    let pf = frames[parent];
                    match model.dofs[dof].kind {
                        DofKind::Revolute { sign, .. } => {
                            let rel = sign * (f.theta - pf.theta - origin.pitch);
                            q[dof] = last[dof] + wrap(rel - last[dof]);
                            qd[dof] = sign * (f.omega - pf.omega);
                        }
                        DofKind::Prismatic { axis, .. } => {
                            let (pj, vj) = pf.point([origin.x, origin.z]);
                            let e = Rot2::new(pf.theta + origin.pitch).apply(xz(axis[0], axis[1]));
                            let (pc, vc) = f.point([0.0, 0.0]);
                            q[dof] = e.dot(&(pc - pj));
                            qd[dof] = (perp(e) * pf.omega).dot(&(pc - pj)) + e.dot(&(vc - vj));
                        }
                        _ => {}
                    }
                }
            }
        }
        last.copy_from_slice(&q);
        let sensors = model
            .sensors
            .iter()
            .map(|s| {
                let (_, v) = frames[s.at.body].point(s.at.point);
                [v.x(), v.z(), frames[s.at.body].omega]
            })
            .collect();
        Kinematics { q, qd, sensors }
    }

    /// Evaluates every coupling (docs/model-format.md) from rapier's state and the input motion, replaces
    /// the bodies' external forces with them, and returns them.
    fn apply_couplings(&mut self, u: &[f64], ud: &[f64]) -> Forces {
        let model = &self.sys.model;
        let frames = self.frames();
        // Channel displacement and velocity (x, z, pitch).
        let mut ch = vec![[[0.0; 3]; 2]; model.channels.len()];
        for (i, input) in model.inputs.iter().enumerate() {
            ch[input.channel][0][input.direction.index()] = u[i];
            ch[input.channel][1][input.direction.index()] = ud[i];
        }
        for h in &self.handles {
            let rb = &mut self.world.bodies[*h];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        let mut out = Forces {
            support: vec![[0.0; 2]; model.supports.len()],
            coupling: Vec::with_capacity(model.couplings.len()),
        };
        for (spec, resolved) in model.couplings.iter().zip(&self.sys.couplings) {
            let (pa, va) = frames[spec.a.body].point(spec.a.point);
            // b's point, its velocity, b's pitch and angular velocity.
            let (pb, vb, theta_b, omega_b) = match resolved.end {
                ResolvedEnd::Support { support, point } => {
                    let s = &model.supports[support];
                    let [cu, cud] = ch[s.channel];
                    let rest = s.frame.apply(point);
                    let rho = Rot2::new(cu[2]).apply(xz(rest[0], rest[1]));
                    (
                        rho + xz(cu[0], cu[1]),
                        xz(cud[0], cud[1]) + perp(rho) * cud[2],
                        s.frame.pitch + cu[2],
                        cud[2],
                    )
                }
                ResolvedEnd::Body { body, point } => {
                    let f = frames[body];
                    let (p, v) = f.point(point);
                    (p, v, f.theta + spec.b_pitch, f.omega)
                }
            };
            let pitch = frames[spec.a.body].theta - theta_b - resolved.rest[2];
            let pitch_rate = frames[spec.a.body].omega - omega_b;
            let mut moment_ab = spec.pitch.stiffness * pitch + spec.pitch.damping * pitch_rate;
            let rot_b = Rot2::new(theta_b);
            let (t, n) = (rot_b.x_axis(), rot_b.z_axis());
            let (d, dd) = (pa - pb, va - vb);
            let dn = n.dot(&d) - resolved.rest[0];
            let dt = t.dot(&d) - resolved.rest[1];
            let dn_rate = (perp(n) * omega_b).dot(&d) + n.dot(&dd);
            let dt_rate = (perp(t) * omega_b).dot(&d) + t.dot(&dd);
            let mut fn_ = spec.normal.stiffness * dn + spec.normal.damping * dn_rate;
            let mut ft = spec.shear.stiffness * dt + spec.shear.damping * dt_rate;
            if spec.unilateral && fn_ > 0.0 {
                // Lifted off: the surface cannot pull, and without contact there is no shear.
                fn_ = 0.0;
                ft = 0.0;
                moment_ab = 0.0;
            }
            let f = n * fn_ + t * ft;
            let rb = &mut self.world.bodies[self.handles[spec.a.body]];
            rb.add_force_at_point(v3(-f), v3(pa), false);
            // A bushing's rotational spring turns a back and b forward.
            rb.add_torque(Vector::new(0.0, -moment_ab, 0.0), false);
            match resolved.end {
                ResolvedEnd::Support { support, .. } => {
                    out.support[support][0] -= f.x();
                    out.support[support][1] -= f.z();
                }
                ResolvedEnd::Body { body, .. } => {
                    // The reaction at B, and the moment of b's turning axes (from the potential).
                    let rb = &mut self.world.bodies[self.handles[body]];
                    rb.add_force_at_point(v3(f), v3(pb), false);
                    let moment = moment_ab - (fn_ * perp(n).dot(&d) + ft * perp(t).dot(&d));
                    rb.add_torque(Vector::new(0.0, moment, 0.0), false);
                }
            }
            out.coupling.push([fn_, ft]);
        }
        out
    }
}

/// Whether each body's pitch can change (a free root pitch, or a revolute joint on the way to the root).
fn pitch_freedom(model: &Model) -> Vec<bool> {
    let mut pitch_free: Vec<bool> = Vec::with_capacity(model.bodies.len());
    for body in &model.bodies {
        pitch_free.push(match body.attachment {
            Attachment::Root(r) => matches!(r[2], RootCoordinate::Free(_)),
            Attachment::Joint { parent, dof, .. } => {
                pitch_free[parent] || matches!(model.dofs[dof].kind, DofKind::Revolute { .. })
            }
        });
    }
    pitch_free
}

/// Every body as a rapier rigid body at its equilibrium pose (fixed when all its root coordinates are
/// held), locked to the sagittal plane; a held root coordinate of a pitching body is a joint to the world.
fn insert_bodies(
    world: &mut PhysicsWorld,
    model: &Model,
    placement: &Placement,
) -> Result<Vec<RigidBodyHandle>, RapierError> {
    let pitch_free = pitch_freedom(model);
    let planar = LockedAxes::TRANSLATION_LOCKED_Y
        | LockedAxes::ROTATION_LOCKED_X
        | LockedAxes::ROTATION_LOCKED_Z;
    let mut handles = Vec::with_capacity(model.bodies.len());
    for (b, body) in model.bodies.iter().enumerate() {
        let pose = pose3(placement.bodies[b]);
        let root = match body.attachment {
            Attachment::Root(r) => Some(r),
            _ => None,
        };
        let held = |k: usize| root.is_some_and(|r| matches!(r[k], RootCoordinate::Fixed(_)));
        if held(0) && held(1) && held(2) {
            handles.push(world.bodies.insert(RigidBodyBuilder::fixed().pose(pose)));
            continue;
        }
        if body.mass <= 0.0 {
            return Err(RapierError::Massless(body.name.clone()));
        }
        if pitch_free[b] && body.iyy <= 0.0 {
            return Err(RapierError::NoInertia(body.name.clone()));
        }
        let mut locked = planar;
        if !pitch_free[b] {
            locked |= LockedAxes::ROTATION_LOCKED_Y;
            // Without rotation the centre of mass moves with the frame origin: lock it directly.
            if held(0) {
                locked |= LockedAxes::TRANSLATION_LOCKED_X;
            }
            if held(1) {
                locked |= LockedAxes::TRANSLATION_LOCKED_Z;
            }
        }
        let i = body.iyy;
        let props = MassProperties::new(
            Vector::new(body.com[0], 0.0, body.com[1]),
            body.mass,
            Vector::new(i, i, i),
        );
        let rb = RigidBodyBuilder::dynamic()
            .pose(pose)
            .additional_mass_properties(props)
            .locked_axes(locked)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .can_sleep(false)
            .build();
        let handle = world.bodies.insert(rb);
        handles.push(handle);
        if pitch_free[b] && (held(0) || held(1)) {
            // The held coordinate is the frame origin's: a joint to a fixed base at the origin.
            let base = world
                .bodies
                .insert(RigidBodyBuilder::fixed().pose(Pose::IDENTITY));
            let mut axes = JointAxesMask::LIN_Y | JointAxesMask::ANG_X | JointAxesMask::ANG_Z;
            if held(0) {
                axes |= JointAxesMask::LIN_X;
            }
            if held(1) {
                axes |= JointAxesMask::LIN_Z;
            }
            let joint = GenericJointBuilder::new(axes)
                .local_frame1(Pose::from_translation(pose.translation))
                .local_frame2(Pose::IDENTITY)
                .build();
            world.impulse_joints.insert(base, handle, joint, true);
        }
    }
    Ok(handles)
}

/// Every joint of the tree as an impulse joint, its spring–damper as a force-based motor.
fn insert_joints(world: &mut PhysicsWorld, sys: &System, handles: &[RigidBodyHandle]) {
    let model = &sys.model;
    for (b, body) in model.bodies.iter().enumerate() {
        let Attachment::Joint {
            parent,
            origin,
            dof,
        } = body.attachment
        else {
            continue;
        };
        // The joint axis goes on both joint frames' x axis; at q = 0 the frames coincide.
        let (axes, free, align) = match model.dofs[dof].kind {
            DofKind::Revolute { sign, .. } => (
                JointAxesMask::LOCKED_REVOLUTE_AXES,
                JointAxis::AngX,
                x_onto(Vector::new(0.0, sign.signum(), 0.0)),
            ),
            DofKind::Prismatic { axis, .. } => (
                JointAxesMask::LOCKED_PRISMATIC_AXES,
                JointAxis::LinX,
                x_onto(Vector::new(axis[0], 0.0, axis[1]).normalize()),
            ),
            _ => continue,
        };
        let frame1 = pose3(origin) * Pose::from_rotation(align);
        let frame2 = Pose::from_rotation(align);
        let mut builder = GenericJointBuilder::new(axes)
            .local_frame1(frame1)
            .local_frame2(frame2);
        if let Some((s, spring)) = model
            .joint_springs
            .iter()
            .enumerate()
            .find(|(_, s)| s.dof == dof)
        {
            let (k, c) = (spring.spring.stiffness, spring.spring.damping);
            // Both zero: no motor (a motor with k = c = 0 would be a rigid velocity lock).
            if k != 0.0 || c != 0.0 {
                builder = builder
                    .motor_model(free, MotorModel::ForceBased)
                    .motor_position(free, sys.joint_rest[s], k, c);
            }
        }
        world
            .impulse_joints
            .insert(handles[parent], handles[b], builder.build(), true);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_maps_into_the_half_open_interval() {
        let pi = std::f64::consts::PI;
        for (a, w) in [(0.0, 0.0), (3.0 * pi, pi), (-pi, pi), (2.5 * pi, 0.5 * pi)] {
            assert!((wrap(a) - w).abs() < 1e-12, "{a} → {}", wrap(a));
        }
    }

    #[test]
    fn the_rotation_conventions_agree() {
        // seatdyn's R(θ) and rapier's rotation about +y map body vectors alike.
        let theta = 0.37;
        let r = xz(0.2, -0.7);
        let a = Rot2::new(theta).apply(r);
        let b = Rotation::from_rotation_y(theta) * v3(r);
        assert!((a.x() - b.x).abs() < 1e-15 && (a.z() - b.z).abs() < 1e-15 && b.y.abs() < 1e-15);
        // ŷ × w
        let w = Vector::Y.cross(v3(r));
        let p = perp(r);
        assert!((p.x() - w.x).abs() < 1e-15 && (p.z() - w.z).abs() < 1e-15);
    }
}
