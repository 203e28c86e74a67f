//! The equations of motion as a residual, generic over the scalar:
//!
//! r(q, q̇, q̈, u, u̇) = Σ_bodies [ m (a_c − g)·∂c/∂q + I α ∂θ/∂q ] + Σ_springs f ∂δ/∂q = 0,
//!
//! Kane's form of Lagrange's equations for the tree, with the springs' generalised forces taken from their
//! potential ½k(δ − δ₀)² and Rayleigh function ½c δ̇² (so couplings whose axes rotate stay conservative).
//! Evaluated in `f64` it is the time integrator's residual; in [`super::dual::Dual`] it gives the exact
//! tangent matrices M = ∂r/∂q̈, C = ∂r/∂q̇, K = ∂r/∂q and the input matrices.

use nalgebra::Vector2;

use super::kinematics::{forward, partial, Coordinates, FrameMotion};
use super::spring_law::elastic_force;
use super::system::{ResolvedEnd, System};
use crate::planar::{constant, perp, to_array, xz, Pose2, Real, Rot2};

/// Prescribed input motion: displacement and velocity of every model input (seat frame; m, rad).
#[derive(Debug, Clone, Copy)]
pub struct InputMotion<'a, T> {
    /// Displacements, one per model input (`model.inputs` order).
    pub u: &'a [T],
    /// Velocities.
    pub ud: &'a [T],
}

/// How the normal force of unilateral couplings is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactLaw {
    /// Contact is kept (linear analyses): the normal force may pull.
    Bilateral,
    /// A unilateral coupling's normal force never pulls (time domain).
    Unilateral,
}

/// The state of one coupling.
#[derive(Debug, Clone, Copy)]
pub struct CouplingState<T: Real> {
    /// Normal deflection δn − δn₀ (m): negative when the body presses into b.
    pub normal_deflection: T,
    /// Shear deflection δt − δt₀ (m).
    pub shear_deflection: T,
    /// Normal spring–damper force kn(δn − δn₀) + cn δ̇n (N); the force on the body is −f n.
    pub normal_force: T,
    /// Shear force (N); the force on the body is −f t.
    pub shear_force: T,
    /// Rate of the normal deflection δ̇n (m/s).
    pub normal_rate: T,
    /// Rate of the shear deflection δ̇t (m/s).
    pub shear_rate: T,
}

/// Scratch space and results of one evaluation.
#[derive(Debug, Clone, Default)]
pub struct Evaluation<T: Real> {
    /// Body frame motions.
    pub frames: Vec<FrameMotion<T>>,
    /// The residual, one per coordinate (N or N·m).
    pub residual: Vec<T>,
    /// Force each support exerts on the body, seat frame (N).
    pub support_forces: Vec<Vector2<T>>,
    /// Coupling states.
    pub couplings: Vec<CouplingState<T>>,
}

/// Motion of a coupling's `b` end: its point, the point's velocity, b's rotation and angular velocity.
struct EndMotion<T: Real> {
    p: Vector2<T>,
    v: Vector2<T>,
    rot: Rot2<T>,
    omega: T,
}

impl System {
    /// Evaluates the residual, support forces and coupling states at (q, q̇, q̈) under input motion `inp`.
    pub fn evaluate<T: Real>(
        &self,
        c: Coordinates<T>,
        inp: InputMotion<T>,
        law: ContactLaw,
        out: &mut Evaluation<T>,
    ) {
        let model = &self.model;
        forward(model, c, &mut out.frames);
        out.residual.clear();
        out.residual.resize(model.ndof(), T::zero());
        out.support_forces.clear();
        out.support_forces
            .resize(model.supports.len(), Vector2::zeros());
        out.couplings.clear();
        self.inertia_and_gravity(out);
        for (s, rest) in model.joint_springs.iter().zip(&self.joint_rest) {
            let cd = T::cst(s.spring.damping);
            out.residual[s.dof] +=
                elastic_force(model, &s.spring, c.q[s.dof] - T::cst(*rest)) + cd * c.qd[s.dof];
        }
        let channels = self.channel_motion(inp);
        for i in 0..model.couplings.len() {
            let state = self.coupling(i, &channels, law, out);
            out.couplings.push(state);
        }
    }

    fn inertia_and_gravity<T: Real>(&self, out: &mut Evaluation<T>) {
        let g = xz(T::zero(), T::cst(self.model.gravity));
        for (b, body) in self.model.bodies.iter().enumerate() {
            if body.mass == 0.0 && body.iyy == 0.0 {
                continue;
            }
            let (pc, _, ac) = out.frames[b].point(body.com);
            let force = (ac + g) * T::cst(body.mass);
            let moment = out.frames[b].alpha * T::cst(body.iyy);
            for &(j, lever) in &self.levers[b] {
                let (jp, jt) = partial(lever, pc, &out.frames);
                out.residual[j] += force.dot(&jp) + moment * jt;
            }
        }
    }

    /// Displacement (x, z, pitch) and velocity of every channel.
    fn channel_motion<T: Real>(&self, inp: InputMotion<T>) -> Vec<[[T; 3]; 2]> {
        let mut ch = vec![[[T::zero(); 3]; 2]; self.model.channels.len()];
        for (i, input) in self.model.inputs.iter().enumerate() {
            ch[input.channel][0][input.direction.index()] = inp.u[i];
            ch[input.channel][1][input.direction.index()] = inp.ud[i];
        }
        ch
    }

    fn end_motion<T: Real>(
        &self,
        end: ResolvedEnd,
        channels: &[[[T; 3]; 2]],
        frames: &[FrameMotion<T>],
    ) -> EndMotion<T> {
        match end {
            ResolvedEnd::Support { support, point } => {
                let s = &self.model.supports[support];
                let [u, ud] = channels[s.channel];
                let rest = constant(s.frame.apply(point));
                let rho = Rot2::new(u[2]).apply(rest);
                EndMotion {
                    p: rho + xz(u[0], u[1]),
                    v: xz(ud[0], ud[1]) + perp(rho) * ud[2],
                    rot: Rot2::new(T::cst(s.frame.pitch) + u[2]),
                    omega: ud[2],
                }
            }
            ResolvedEnd::Body { body, point } => {
                let (p, v, _) = frames[body].point(point);
                EndMotion {
                    p,
                    v,
                    rot: frames[body].rot,
                    omega: frames[body].omega,
                }
            }
        }
    }

    fn coupling<T: Real>(
        &self,
        i: usize,
        channels: &[[[T; 3]; 2]],
        law: ContactLaw,
        out: &mut Evaluation<T>,
    ) -> CouplingState<T> {
        let spec = &self.model.couplings[i];
        let resolved = &self.couplings[i];
        let (pa, va, _) = out.frames[spec.a.body].point(spec.a.point);
        let b = self.end_motion(resolved.end, channels, &out.frames);
        let (t, n) = (b.rot.x_axis(), b.rot.z_axis());
        let (d, dd) = (pa - b.p, va - b.v);
        let dn = n.dot(&d) - T::cst(resolved.rest[0]);
        let dt = t.dot(&d) - T::cst(resolved.rest[1]);
        let dn_rate = (perp(n) * b.omega).dot(&d) + n.dot(&dd);
        let dt_rate = (perp(t) * b.omega).dot(&d) + t.dot(&dd);
        let model = &self.model;
        let mut fnorm =
            elastic_force(model, &spec.normal, dn) + T::cst(spec.normal.damping) * dn_rate;
        let mut fshear =
            elastic_force(model, &spec.shear, dt) + T::cst(spec.shear.damping) * dt_rate;
        if law == ContactLaw::Unilateral && spec.unilateral {
            if fnorm.value() > 0.0 {
                // Lifted off: the surface cannot pull the body back, and without contact there is no shear.
                fnorm = T::zero();
                fshear = T::zero();
            } else {
                // The shear never exceeds the normal force (a friction limit, μ = 1), so it fades to zero
                // with the normal force instead of vanishing at lift-off: a force that jumps with the
                // state leaves some implicit steps without a solution, at any step size.
                let cap = -fnorm;
                if fshear.value() > cap.value() {
                    fshear = cap;
                } else if fshear.value() < -cap.value() {
                    fshear = -cap;
                }
            }
        }
        for &(j, lever) in &self.levers[spec.a.body] {
            let (jp, _) = partial(lever, pa, &out.frames);
            out.residual[j] += fnorm * n.dot(&jp) + fshear * t.dot(&jp);
        }
        match resolved.end {
            ResolvedEnd::Body { body, .. } => {
                for &(j, lever) in &self.levers[body] {
                    let (jp, jt) = partial(lever, b.p, &out.frames);
                    out.residual[j] += fnorm * (perp(n).dot(&d) * jt - n.dot(&jp))
                        + fshear * (perp(t).dot(&d) * jt - t.dot(&jp));
                }
            }
            ResolvedEnd::Support { support, .. } => {
                out.support_forces[support] -= n * fnorm + t * fshear;
            }
        }
        CouplingState {
            normal_deflection: dn,
            shear_deflection: dt,
            normal_force: fnorm,
            shear_force: fshear,
            normal_rate: dn_rate,
            shear_rate: dt_rate,
        }
    }
}

/// Where things are, for drawing: body frames, support frames and coupling end points at (q, u).
#[derive(Debug, Clone, Default)]
pub struct Placement {
    /// Body frames (origin x, z in the seat frame, m; pitch, rad), in `model.bodies` order.
    pub bodies: Vec<Pose2>,
    /// Support frames, moved by their channels, in `model.supports` order.
    pub supports: Vec<Pose2>,
    /// Coupling end points (a, b) in the seat frame (m), in `model.couplings` order.
    pub couplings: Vec<([f64; 2], [f64; 2])>,
}

impl System {
    /// Body, support and coupling placement at coordinates `q` and input displacements `u` (seat frame).
    pub fn placement(&self, q: &[f64], u: &[f64]) -> Placement {
        let z = vec![0.0; q.len()];
        let zu = vec![0.0; u.len()];
        let mut frames = Vec::new();
        forward(&self.model, Coordinates { q, qd: &z, qdd: &z }, &mut frames);
        let channels = self.channel_motion(InputMotion { u, ud: &zu });
        let supports = self
            .model
            .supports
            .iter()
            .map(|s| {
                let [u, _] = channels[s.channel];
                let o = Rot2::new(u[2]).apply(constant([s.frame.x, s.frame.z])) + xz(u[0], u[1]);
                Pose2::at(o, s.frame.pitch + u[2])
            })
            .collect();
        let couplings = self
            .model
            .couplings
            .iter()
            .zip(&self.couplings)
            .map(|(c, r)| {
                let (pa, _, _) = frames[c.a.body].point(c.a.point);
                let b = self.end_motion(r.end, &channels, &frames);
                (to_array(pa), to_array(b.p))
            })
            .collect();
        Placement {
            bodies: frames.iter().map(FrameMotion::pose).collect(),
            supports,
            couplings,
        }
    }
}
