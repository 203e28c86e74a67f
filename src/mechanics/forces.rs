//! The equations of motion as a residual, generic over the scalar:
//!
//! r(q, q̇, q̈, u, u̇) = Σ_bodies [ m (a_c − g)·∂c/∂q + I α ∂θ/∂q ] + Σ_springs f ∂δ/∂q = 0,
//!
//! Kane's form of Lagrange's equations for the tree, with the springs' generalised forces taken from their
//! potential ½k(δ − δ₀)² and Rayleigh function ½c δ̇² (so couplings whose axes rotate stay conservative).
//! Evaluated in `f64` it is the time integrator's residual; in [`super::dual::Dual`] it gives the exact
//! tangent matrices M = ∂r/∂q̈, C = ∂r/∂q̇, K = ∂r/∂q and the input matrices.

use nalgebra::Vector2;

use super::evaluation::{
    CouplingState, Ends, Evaluation, ForceElement, InputMotion, SupportMotion,
};
use super::spring_law::elastic_force;
use super::system::{ResolvedEnd, System};
use super::wrenches::{self, BodyWrench};
use crate::model::kinematics::{forward, Coordinates, FrameMotion};
use crate::model::Spring;
use crate::planar::{constant, perp, to_array, xz, Pose2, Real, Rot2};

/// How the normal force of unilateral couplings is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactLaw {
    /// Contact is kept (linear analyses): the normal force may pull.
    Bilateral,
    /// A unilateral coupling's normal force never pulls (time domain).
    Unilateral,
}

/// A contact law that is not `unilateral` or `bilateral`.
#[derive(Debug, Clone, thiserror::Error)]
#[error("invalid contact law `{0}`\n  hint: possible values: unilateral, bilateral")]
pub struct UnknownContactLaw(pub String);

impl std::str::FromStr for ContactLaw {
    type Err = UnknownContactLaw;

    /// `unilateral` or `bilateral`, the names of `simulate --contact`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "unilateral" => Ok(ContactLaw::Unilateral),
            "bilateral" => Ok(ContactLaw::Bilateral),
            _ => Err(UnknownContactLaw(s.to_string())),
        }
    }
}

/// Which rest value a spring's deflection is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringSlot {
    /// Joint spring `s` (index into `model.joint_springs`).
    Joint(usize),
    /// Coupling `c`, component `k` (0 normal, 1 shear, 2 pitch): the element itself.
    Coupling(usize, usize),
    /// The series element of coupling `c`'s component `k` (0 normal, 1 shear).
    Series(usize, usize),
}

/// One spring of a system with its state in an evaluation.
#[derive(Debug, Clone)]
pub struct SpringTerm<T> {
    /// `lumbar`, `ischial.normal`, `ischial.normal.series`, `hip.pitch`.
    pub name: String,
    /// Where its rest value is kept.
    pub slot: SpringSlot,
    /// Its law.
    pub spring: Spring,
    /// Its own deflection (m or rad).
    pub deflection: T,
    /// Its own deflection rate.
    pub rate: T,
    /// A rotation (rad) rather than a translation (m).
    pub rotation: bool,
    /// N: the damper's slip force, when it follows a slip law (series elements only).
    pub slip_force: Option<f64>,
}

impl SpringTerm<f64> {
    /// The power its damper dissipates (W, ≥ 0): c·v², or F·tanh(c·v/F)·v with a slip law.
    pub fn dissipation(&self) -> f64 {
        let v = self.rate;
        let c = self.spring.damping;
        match self.slip_force {
            None => c * v * v,
            Some(f) => f * (c * v / f).tanh() * v,
        }
    }
}

impl System {
    /// Every spring with its own deflection and rate at (q, q̇) of the evaluation `eval`: joint springs,
    /// then per coupling its normal, shear and pitch components and their series elements.
    pub fn spring_terms<T: Real>(
        &self,
        c: Coordinates<T>,
        eval: &Evaluation<T>,
    ) -> Vec<SpringTerm<T>> {
        let model = &self.model;
        let mut out = Vec::new();
        for (s, (js, rest)) in model.joint_springs.iter().zip(&self.joint_rest).enumerate() {
            let dof = &model.dofs[js.dof];
            out.push(SpringTerm {
                name: dof.name.clone(),
                slot: SpringSlot::Joint(s),
                spring: js.spring,
                deflection: c.q[js.dof] - T::cst(*rest),
                rate: c.qd[js.dof],
                rotation: dof.is_angle(),
                slip_force: None,
            });
        }
        for (ci, (spec, st)) in model.couplings.iter().zip(&eval.couplings).enumerate() {
            let parts = [
                ("normal", spec.normal, st.normal_deflection, st.normal_rate),
                ("shear", spec.shear, st.shear_deflection, st.shear_rate),
                ("pitch", spec.pitch, st.pitch_deflection, st.pitch_rate),
            ];
            for (k, (name, spring, chain, chain_rate)) in parts.into_iter().enumerate() {
                let series = spec.series.get(k).copied().flatten();
                let (own, own_rate) = match series {
                    Some(_) => (
                        chain - st.series_deflection[k],
                        chain_rate - st.series_rate[k],
                    ),
                    None => (chain, chain_rate),
                };
                if spring.stiffness == 0.0 && spring.damping == 0.0 && series.is_none() {
                    continue;
                }
                out.push(SpringTerm {
                    name: format!("{}.{name}", spec.name),
                    slot: SpringSlot::Coupling(ci, k),
                    spring,
                    deflection: own,
                    rate: own_rate,
                    rotation: k == 2,
                    slip_force: None,
                });
                if let Some(s) = series {
                    let (damping, slip_force) = s.damper_slope(-st.normal_force.value());
                    out.push(SpringTerm {
                        name: format!("{}.{name}.series", spec.name),
                        slot: SpringSlot::Series(ci, k),
                        spring: Spring {
                            stiffness: s.stiffness,
                            damping,
                            ..Spring::NONE
                        },
                        deflection: st.series_deflection[k],
                        rate: st.series_rate[k],
                        rotation: false,
                        slip_force,
                    });
                }
            }
        }
        out
    }
}

/// One component of a coupling: its law, deflection and rate, and its series partner's node state.
struct Component<'a, T> {
    spring: &'a Spring,
    deflection: T,
    rate: T,
    /// (series element, node deflection − its rest, node rate).
    series: Option<(crate::model::Series, T, T)>,
}

impl<T: Real> Component<'_, T> {
    /// (force through the chain, the series element's own force and deflection): with a series element
    /// the parent element sees the chain's deflection less the node's. `pressed` is the normal force
    /// pressing the contact (N), which a friction law in series slips at.
    fn forces(&self, model: &crate::model::Model, pressed: T) -> (T, T, T) {
        match self.series {
            None => (
                elastic_force(model, self.spring, self.deflection)
                    + T::cst(self.spring.damping) * self.rate,
                T::zero(),
                T::zero(),
            ),
            Some((s, e2, rate2)) => {
                let e1 = self.deflection - e2;
                let f1 = elastic_force(model, self.spring, e1)
                    + T::cst(self.spring.damping) * (self.rate - rate2);
                (
                    f1,
                    T::cst(s.stiffness) * e2 + s.damper_force(rate2, pressed),
                    e2,
                )
            }
        }
    }
}

/// Motion of a coupling's `b` end: its point, the point's velocity, b's pitch, rotation and angular
/// velocity.
struct EndMotion<T: Real> {
    p: Vector2<T>,
    v: Vector2<T>,
    theta: T,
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
        out.wrenches.clear();
        out.wrenches.resize(model.bodies.len(), BodyWrench::zero());
        self.inertia_and_gravity(out);
        for (s, rest) in model.joint_springs.iter().zip(&self.joint_rest) {
            let cd = T::cst(s.spring.damping);
            out.residual[s.dof] +=
                elastic_force(model, &s.spring, c.q[s.dof] - T::cst(*rest)) + cd * c.qd[s.dof];
        }
        self.support_motions(inp, &mut out.channels, &mut out.supports);
        for i in 0..model.couplings.len() {
            let state = self.coupling(i, c, law, out);
            out.couplings.push(state);
        }
        self.actuators(c, out);
        wrenches::project(
            &self.tree,
            &out.frames,
            &mut out.wrenches,
            &mut out.residual,
        );
    }

    /// The force elements' (actuators') forces and their internal state equations, through
    /// [`ForceElement`].
    fn actuators<T: Real>(&self, c: Coordinates<T>, out: &mut Evaluation<T>) {
        out.actuator_forces.clear();
        for act in &self.model.actuators {
            let b = self.end_motion(act.b_end(), &out.supports, &out.frames);
            let (body, point) = act.a_end();
            let (pa, va, _) = out.frames[body].point(point);
            let ends = Ends {
                pa,
                va,
                pb: b.p,
                vb: b.v,
                n: b.rot.z_axis(),
                omega: b.omega,
            };
            act.add_forces(self, c, &ends, out);
        }
    }

    /// Every actuator's force F (N, on `a` along b's z axis) at a state: time-domain samples carry q,
    /// q̇, q̈ and the inputs.
    pub fn actuator_forces_at(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        u: &[f64],
        ud: &[f64],
    ) -> Vec<f64> {
        let mut out = Evaluation::default();
        self.evaluate(
            Coordinates { q, qd, qdd },
            InputMotion { u, ud },
            ContactLaw::Unilateral,
            &mut out,
        );
        out.actuator_forces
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
            wrenches::add(&mut out.wrenches, &out.frames, b, pc, force, moment);
        }
    }

    /// Displacement (x, z, pitch) and velocity of every channel into `channels`, and every support
    /// frame as its channel moves it into `supports` (both reused from evaluation to evaluation).
    fn support_motions<T: Real>(
        &self,
        inp: InputMotion<T>,
        channels: &mut Vec<[[T; 3]; 2]>,
        supports: &mut Vec<SupportMotion<T>>,
    ) {
        channels.clear();
        channels.resize(self.model.channels.len(), [[T::zero(); 3]; 2]);
        for (i, input) in self.model.inputs.iter().enumerate() {
            channels[input.channel][0][input.direction.index()] = inp.u[i];
            channels[input.channel][1][input.direction.index()] = inp.ud[i];
        }
        supports.clear();
        let fixed = self.fixed_rotations.iter();
        supports.extend(self.model.supports.iter().zip(fixed).map(|(s, fixed)| {
            let [u, ud] = channels[s.channel];
            let theta = T::cst(s.frame.pitch) + u[2];
            // A channel without a pitch input keeps u[2] = 0: R(0) is exactly the identity.
            let (turn, rot) = match fixed {
                Some(r) => (Rot2::from_sin_cos((T::zero(), T::one())), Rot2::cst(*r)),
                None => (Rot2::new(u[2]), Rot2::new(theta)),
            };
            SupportMotion {
                u,
                ud,
                turn,
                theta,
                rot,
            }
        }));
    }

    fn end_motion<T: Real>(
        &self,
        end: ResolvedEnd,
        supports: &[SupportMotion<T>],
        frames: &[FrameMotion<T>],
    ) -> EndMotion<T> {
        match end {
            ResolvedEnd::Support { support, point } => {
                let (s, m) = (&self.model.supports[support], &supports[support]);
                let rest = constant(s.frame.apply_rotated(self.frame_rotations[support], point));
                let rho = m.turn.apply(rest);
                EndMotion {
                    p: rho + xz(m.u[0], m.u[1]),
                    v: xz(m.ud[0], m.ud[1]) + perp(rho) * m.ud[2],
                    theta: m.theta,
                    rot: m.rot,
                    omega: m.ud[2],
                }
            }
            ResolvedEnd::Body { body, point } => {
                let (p, v, _) = frames[body].point(point);
                EndMotion {
                    p,
                    v,
                    theta: frames[body].theta,
                    rot: frames[body].rot,
                    omega: frames[body].omega,
                }
            }
        }
    }

    fn coupling<T: Real>(
        &self,
        i: usize,
        c: Coordinates<T>,
        law: ContactLaw,
        out: &mut Evaluation<T>,
    ) -> CouplingState<T> {
        let spec = &self.model.couplings[i];
        let resolved = &self.couplings[i];
        let (pa, va, _) = out.frames[spec.a.body].point(spec.a.point);
        let mut b = self.end_motion(resolved.end, &out.supports, &out.frames);
        if spec.b_pitch != 0.0 {
            // An inclined frame fixed on b's body: its axes turn with the body, offset by b_pitch.
            b.theta += T::cst(spec.b_pitch);
            b.rot = b.rot.turned(self.b_pitch_rotations[i]);
        }
        let (t, n) = (b.rot.x_axis(), b.rot.z_axis());
        let (d, dd) = (pa - b.p, va - b.v);
        let dn = n.dot(&d) - T::cst(resolved.rest[0]);
        let dt = t.dot(&d) - T::cst(resolved.rest[1]);
        let dn_rate = (perp(n) * b.omega).dot(&d) + n.dot(&dd);
        let dt_rate = (perp(t) * b.omega).dot(&d) + t.dot(&dd);
        let node = |k: usize| {
            spec.series[k].map(|s| (s, c.q[s.dof] - T::cst(resolved.series_rest[k]), c.qd[s.dof]))
        };
        let model = &self.model;
        let normal = Component {
            spring: &spec.normal,
            deflection: dn,
            rate: dn_rate,
            series: node(0),
        };
        let shear = Component {
            spring: &spec.shear,
            deflection: dt,
            rate: dt_rate,
            series: node(1),
        };
        let (mut fnorm, fs_n, e2_n) = normal.forces(model, T::zero());
        // The normal force on the body is −f·n: the contact presses with −f (a friction law along it slips
        // at μ times that, and at nothing once the contact pulls).
        let (mut fshear, fs_t, e2_t) = shear.forces(model, -fnorm);
        let pitch_deflection = out.frames[spec.a.body].theta - b.theta - T::cst(resolved.rest[2]);
        let pitch_rate = out.frames[spec.a.body].omega - b.omega;
        let mut moment = elastic_force(model, &spec.pitch, pitch_deflection)
            + T::cst(spec.pitch.damping) * pitch_rate;
        if law == ContactLaw::Unilateral && spec.unilateral {
            (fnorm, fshear, moment) = unilateral(fnorm, fshear, moment);
        }
        // A massless node balances its series element against the force the chain passes on (zero once
        // lifted off: the cushion then relaxes on its own).
        for (k, (fs, f)) in [(fs_n, fnorm), (fs_t, fshear)].into_iter().enumerate() {
            if let Some(s) = spec.series[k] {
                out.residual[s.dof] += fs - f;
            }
        }
        // δn = n·d and δt = t·d with d = pa − pb: the a end sees the force f n + f t; the b end its opposite
        // at pb and, as n and t turn with b (∂n/∂θ_b = perp(n)), the moment f perp(n)·d + f perp(t)·d.
        let on_a = n * fnorm + t * fshear;
        let a_body = spec.a.body;
        wrenches::add(&mut out.wrenches, &out.frames, a_body, pa, on_a, moment);
        match resolved.end {
            ResolvedEnd::Body { body, .. } => {
                let turn = fnorm * perp(n).dot(&d) + fshear * perp(t).dot(&d) - moment;
                wrenches::add(&mut out.wrenches, &out.frames, body, b.p, -on_a, turn);
            }
            ResolvedEnd::Support { support, .. } => {
                out.support_forces[support] -= on_a;
            }
        }
        CouplingState {
            normal_deflection: dn,
            shear_deflection: dt,
            normal_force: fnorm,
            shear_force: fshear,
            normal_rate: dn_rate,
            shear_rate: dt_rate,
            pitch_deflection,
            pitch_moment: moment,
            series_deflection: [e2_n, e2_t],
            pitch_rate,
            series_rate: [0, 1].map(|k| spec.series[k].map_or(T::zero(), |s| c.qd[s.dof])),
        }
    }
}

/// A unilateral contact's normal force, shear and moment from its laws' `fnorm`, `fshear`, `moment`.
fn unilateral<T: Real>(fnorm: T, fshear: T, moment: T) -> (T, T, T) {
    if fnorm.value() > 0.0 {
        // Lifted off: the surface cannot pull the body back, and without contact there is no shear.
        return (T::zero(), T::zero(), T::zero());
    }
    // The shear never exceeds the normal force (a friction limit, μ = 1), so it fades to zero with the
    // normal force instead of vanishing at lift-off: a force that jumps with the state leaves some
    // implicit steps without a solution, at any step size.
    let cap = -fnorm;
    let fshear = if fshear.value() > cap.value() {
        cap
    } else if fshear.value() < -cap.value() {
        -cap
    } else {
        fshear
    };
    (fnorm, fshear, moment)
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
        let (mut channels, mut moved) = (Vec::new(), Vec::new());
        self.support_motions(InputMotion { u, ud: &zu }, &mut channels, &mut moved);
        let supports = self
            .model
            .supports
            .iter()
            .zip(&moved)
            .map(|(s, m)| {
                let o = m.turn.apply(constant([s.frame.x, s.frame.z])) + xz(m.u[0], m.u[1]);
                Pose2::at(o, s.frame.pitch + m.u[2])
            })
            .collect();
        let couplings = self
            .model
            .couplings
            .iter()
            .zip(&self.couplings)
            .map(|(c, r)| {
                let (pa, _, _) = frames[c.a.body].point(c.a.point);
                let b = self.end_motion(r.end, &moved, &frames);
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
