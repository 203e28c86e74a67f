//! The actuators' forces and their controllers' state equations in the residual (generic over the
//! scalar, so the dual-number tangent linearises the closed loop exactly).
//!
//! Saturation and the semi-active clipping are piecewise laws chosen on the state's value: the tangent at
//! a state is the derivative of the branch in force there. At the static equilibrium (every signal 0) the
//! command is 0, inside any limit, so the linearisation is the unsaturated law; the semi-active damper at
//! rest (v_abs·v_rel = 0) is on its c_min branch, so the linear model sees a passive damper c_min.

use nalgebra::Vector2;

use super::evaluation::{Ends, Evaluation, ForceElement};
use super::system::{ResolvedEnd, System};
use super::wrenches;
use crate::model::actuator::{Actuator, Controller, Measure, Signal};
use crate::model::kinematics::{Coordinates, FrameMotion};
use crate::model::{CouplingEnd, Direction};
use crate::planar::{perp, Planar, Real};

/// b's end as the coupling machinery resolves it.
pub fn resolved_end(act: &Actuator) -> ResolvedEnd {
    match act.b {
        CouplingEnd::Support { support, point } => ResolvedEnd::Support {
            support,
            point: point.unwrap_or([0.0; 2]),
        },
        CouplingEnd::Body { body, point } => ResolvedEnd::Body {
            body,
            point: point.unwrap_or([0.0; 2]),
        },
    }
}

/// (signal, its integral, its rate) of a sensor: displacement from the reference, velocity, acceleration.
fn ladder<T: Real>(s: &Signal, model: &crate::model::Model, frames: &[FrameMotion<T>]) -> [T; 3] {
    let at = model.sensors[s.sensor].at;
    let (p, v, a) = frames[at.body].point(at.point);
    let pick = |w: Vector2<T>| match s.direction {
        Direction::X => w.x(),
        _ => w.z(),
    };
    [pick(p) - T::cst(s.reference), pick(v), pick(a)]
}

fn clamp<T: Real>(u: T, limit: Option<f64>) -> T {
    match limit {
        Some(l) if u.value() > l => T::cst(l),
        Some(l) if u.value() < -l => T::cst(-l),
        _ => u,
    }
}

/// The actuator's force F along +n on `a` (N); adds its controller states' equations to `residual`.
pub fn force<T: Real>(
    sys: &System,
    act: &Actuator,
    c: Coordinates<T>,
    ends: &Ends<T>,
    frames: &[FrameMotion<T>],
    residual: &mut [T],
) -> T {
    let model = &sys.model;
    let command = match act.controller {
        Controller::Pid {
            signal,
            kp,
            ti,
            td,
            integral_dof,
        } => {
            let [d, v, a] = ladder(&signal, model, frames);
            // e = −y; ∫e and ė from the kinematic ladder where they exist, the integral state otherwise.
            let (e, integral, rate) = match signal.measure {
                Measure::Displacement => {
                    let e = -d;
                    let integral = match (integral_dof, ti) {
                        (Some(k), Some(ti)) => {
                            residual[k] += T::cst(kp / ti) * (c.qd[k] - e);
                            c.q[k]
                        }
                        // Integral action switched off (P-only tuning): the state decays on its own.
                        (Some(k), None) => {
                            residual[k] += c.qd[k] + c.q[k];
                            T::zero()
                        }
                        (None, _) => T::zero(),
                    };
                    (e, integral, -v)
                }
                Measure::Velocity => (-v, -d, -a),
                Measure::Acceleration => (-a, -v, T::zero()),
            };
            let i_term = ti.map_or(T::zero(), |ti| integral / T::cst(ti));
            T::cst(kp) * (e + i_term + T::cst(td) * rate)
        }
        Controller::Skyhook { signal, c_sky } => {
            let [_, v, _] = ladder(&signal, model, frames);
            -(T::cst(c_sky) * v)
        }
        Controller::SemiActive {
            signal,
            c_sky,
            c_min,
            c_max,
        } => {
            let [_, v_abs, _] = ladder(&signal, model, frames);
            return -semi_active(v_abs, relative_rate(ends), c_sky, c_min, c_max);
        }
    };
    let u = clamp(command, act.limit);
    match act.lag {
        Some(lag) => {
            let k = lag.dof;
            residual[k] += T::cst(lag.tau) * c.qd[k] + c.q[k] - u;
            c.q[k]
        }
        None => u,
    }
}

/// The rate of the ends' separation along n, v_rel (m/s): positive when they part.
pub fn relative_rate<T: Real>(e: &Ends<T>) -> T {
    (perp(e.n) * e.omega).dot(&(e.pa - e.pb)) + e.n.dot(&(e.va - e.vb))
}

/// The clipped-skyhook damper force f (it resists v_rel: the force on `a` is −f). f = c·v_rel with c in
/// [c_min, c_max]: it follows the skyhook force c_sky·v_abs when v_abs·v_rel > 0 and is c_min·v_rel
/// otherwise, so f·v_rel ≥ 0 always (the damper only dissipates).
pub fn semi_active<T: Real>(v_abs: T, v_rel: T, c_sky: f64, c_min: f64, c_max: f64) -> T {
    if v_abs.value() * v_rel.value() <= 0.0 {
        return T::cst(c_min) * v_rel;
    }
    let want = T::cst(c_sky) * v_abs;
    let (soft, hard) = (T::cst(c_min) * v_rel, T::cst(c_max) * v_rel);
    let (lo, hi) = if v_rel.value() > 0.0 {
        (soft, hard)
    } else {
        (hard, soft)
    };
    if want.value() < lo.value() {
        lo
    } else if want.value() > hi.value() {
        hi
    } else {
        want
    }
}

/// Adds the generalised forces of F (on a along +n, on b along −n) to `out`; F is also recorded.
pub fn apply<T: Real>(act: &Actuator, ends: &Ends<T>, f: T, out: &mut Evaluation<T>) {
    let on_a = ends.n * f;
    // The residual carries the forces with the opposite sign (r = inertia − applied).
    let (frames, zero) = (&out.frames, T::zero());
    wrenches::add(&mut out.wrenches, frames, act.a.body, ends.pa, -on_a, zero);
    match resolved_end(act) {
        ResolvedEnd::Body { body, .. } => {
            wrenches::add(&mut out.wrenches, frames, body, ends.pb, on_a, zero);
        }
        ResolvedEnd::Support { support, .. } => out.support_forces[support] += on_a,
    }
    out.actuator_forces.push(f);
}

impl ForceElement for Actuator {
    fn b_end(&self) -> ResolvedEnd {
        resolved_end(self)
    }

    fn a_end(&self) -> (usize, [f64; 2]) {
        (self.a.body, self.a.point)
    }

    fn add_forces<T: Real>(
        &self,
        sys: &System,
        c: Coordinates<T>,
        ends: &Ends<T>,
        out: &mut Evaluation<T>,
    ) {
        let f = force(sys, self, c, ends, &out.frames, &mut out.residual);
        apply(self, ends, f, out);
    }
}
