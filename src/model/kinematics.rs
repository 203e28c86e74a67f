//! Planar forward kinematics of the tree: positions, velocities and accelerations of every body frame,
//! and the partial velocities (Jacobians) of points, generic over the scalar so they can be differentiated.
//!
//! Axes, the pitch rotation R(θ) and perp are those of [`crate::planar`] (positive pitch tips +z towards
//! +x; a vector turning at ω about +y changes at ω·perp(w)).

use nalgebra::Vector2;

use crate::model::{Attachment, DofKind, Model, RootCoordinate};
use crate::planar::{constant, perp, xz, Pose2, Real, Rot2};

/// The motion of one body frame in the seat frame.
#[derive(Debug, Clone, Copy)]
pub struct FrameMotion<T: Real> {
    /// Origin position (m).
    pub p: Vector2<T>,
    /// Origin velocity (m/s).
    pub v: Vector2<T>,
    /// Origin acceleration (m/s²).
    pub a: Vector2<T>,
    /// Absolute pitch (rad).
    pub theta: T,
    /// R(θ), the frame's rotation into the seat frame.
    pub rot: Rot2<T>,
    /// Angular velocity about +y (rad/s).
    pub omega: T,
    /// Angular acceleration about +y (rad/s²).
    pub alpha: T,
    /// For a prismatic joint: its unit axis in the seat frame (zero otherwise).
    pub axis: Vector2<T>,
}

impl<T: Real> FrameMotion<T> {
    /// World offset of a body-fixed point r from the frame origin.
    pub fn offset(&self, r: [f64; 2]) -> Vector2<T> {
        self.rot.apply(constant(r))
    }

    /// The frame's pose (origin and pitch) in the seat frame.
    pub fn pose(&self) -> Pose2<T> {
        Pose2::at(self.p, self.theta)
    }

    /// Position, velocity and acceleration of a body-fixed point r.
    // Called once per sensor, body and coupling end in every evaluation: worth inlining where it is used.
    #[inline]
    pub fn point(&self, r: [f64; 2]) -> (Vector2<T>, Vector2<T>, Vector2<T>) {
        let rho = self.offset(r);
        let w2 = self.omega * self.omega;
        (
            self.p + rho,
            self.v + perp(rho) * self.omega,
            self.a + perp(rho) * self.alpha - rho * w2,
        )
    }
}

/// Generalised positions, velocities and accelerations.
#[derive(Debug, Clone, Copy)]
pub struct Coordinates<'a, T> {
    /// q (m, rad).
    pub q: &'a [T],
    /// q̇.
    pub qd: &'a [T],
    /// q̈.
    pub qdd: &'a [T],
}

/// Fills `frames` (one per body, parents first) for the coordinates `c`.
pub fn forward<T: Real>(model: &Model, c: Coordinates<T>, frames: &mut Vec<FrameMotion<T>>) {
    frames.clear();
    for body in &model.bodies {
        let f = match body.attachment {
            Attachment::Root(root) => root_motion(root, c),
            Attachment::Joint {
                parent,
                origin,
                dof,
            } => {
                let pf = frames[parent];
                let w = pf.rot.apply(constant([origin.x, origin.z]));
                let base_theta = pf.theta + T::cst(origin.pitch);
                let (q, qd, qdd) = (c.q[dof], c.qd[dof], c.qdd[dof]);
                match model.dofs[dof].kind {
                    DofKind::Prismatic { axis, .. } => {
                        prismatic(&pf, w, base_theta, axis, q, qd, qdd)
                    }
                    DofKind::Revolute { sign, .. } => {
                        let s = T::cst(sign);
                        let theta = base_theta + s * q;
                        FrameMotion {
                            p: pf.p + w,
                            v: pf.v + perp(w) * pf.omega,
                            a: pf.a + perp(w) * pf.alpha - w * (pf.omega * pf.omega),
                            theta,
                            rot: Rot2::new(theta),
                            omega: pf.omega + s * qd,
                            alpha: pf.alpha + s * qdd,
                            axis: Vector2::zeros(),
                        }
                    }
                    _ => pf, // a joint coordinate is never a root kind (the builder guarantees it)
                }
            }
        };
        frames.push(f);
    }
}

fn root_motion<T: Real>(root: [RootCoordinate; 3], c: Coordinates<T>) -> FrameMotion<T> {
    let get = |k: usize| match root[k] {
        RootCoordinate::Free(i) => (c.q[i], c.qd[i], c.qdd[i]),
        RootCoordinate::Fixed(v) => (T::cst(v), T::zero(), T::zero()),
    };
    let (x, xd, xdd) = get(0);
    let (z, zd, zdd) = get(1);
    let (th, thd, thdd) = get(2);
    FrameMotion {
        p: xz(x, z),
        v: xz(xd, zd),
        a: xz(xdd, zdd),
        theta: th,
        rot: Rot2::new(th),
        omega: thd,
        alpha: thdd,
        axis: Vector2::zeros(),
    }
}

fn prismatic<T: Real>(
    pf: &FrameMotion<T>,
    w: Vector2<T>,
    theta: T,
    axis: [f64; 2],
    q: T,
    qd: T,
    qdd: T,
) -> FrameMotion<T> {
    let rot = Rot2::new(theta);
    let e = rot.apply(constant(axis));
    let w = w + e * q;
    let two = T::cst(2.0);
    FrameMotion {
        p: pf.p + w,
        v: pf.v + perp(w) * pf.omega + e * qd,
        a: pf.a + perp(w) * pf.alpha - w * (pf.omega * pf.omega)
            + perp(e) * (two * pf.omega * qd)
            + e * qdd,
        theta,
        rot,
        omega: pf.omega,
        alpha: pf.alpha,
        axis: e,
    }
}

/// The generalised coordinates that move a body, with how: one entry per coordinate on its path to the root.
#[derive(Debug, Clone, Copy)]
pub enum Lever {
    /// Translates every point along this unit seat-frame direction (root x or z).
    Translation([f64; 2]),
    /// Turns every point about the origin of `body` at rate `sign` (root pitch, revolute joints).
    Rotation {
        /// The body whose frame origin is the pivot.
        body: usize,
        /// Axis sign.
        sign: f64,
    },
    /// Translates along the prismatic joint axis of `body`.
    Slide {
        /// The child body of the prismatic joint.
        body: usize,
    },
}

/// For each body, the (coordinate, lever) pairs of every coordinate that moves it.
pub fn levers(model: &Model) -> Vec<Vec<(usize, Lever)>> {
    let mut out: Vec<Vec<(usize, Lever)>> = Vec::with_capacity(model.bodies.len());
    for (b, body) in model.bodies.iter().enumerate() {
        let list = match body.attachment {
            Attachment::Root(root) => {
                let mut l = Vec::new();
                for (k, lever) in [
                    Lever::Translation([1.0, 0.0]),
                    Lever::Translation([0.0, 1.0]),
                    Lever::Rotation { body: b, sign: 1.0 },
                ]
                .into_iter()
                .enumerate()
                {
                    if let RootCoordinate::Free(i) = root[k] {
                        l.push((i, lever));
                    }
                }
                l
            }
            Attachment::Joint { parent, dof, .. } => {
                let mut l = out[parent].clone();
                l.push((
                    dof,
                    match model.dofs[dof].kind {
                        DofKind::Revolute { sign, .. } => Lever::Rotation { body: b, sign },
                        _ => Lever::Slide { body: b },
                    },
                ));
                l
            }
        };
        out.push(list);
    }
    out
}

/// ∂p/∂q_j of a world point p fixed in a body moved by `lever`, and the body's ∂θ/∂q_j.
pub fn partial<T: Real>(lever: Lever, p: Vector2<T>, frames: &[FrameMotion<T>]) -> (Vector2<T>, T) {
    match lever {
        Lever::Translation(d) => (constant(d), T::zero()),
        Lever::Rotation { body, sign } => (perp(p - frames[body].p) * T::cst(sign), T::cst(sign)),
        Lever::Slide { body } => (frames[body].axis, T::zero()),
    }
}
