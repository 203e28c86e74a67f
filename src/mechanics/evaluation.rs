//! What one evaluation of the equations of motion produces, and the interface through which force
//! elements other than springs (actuators) add to it. These types sit below both the residual
//! ([`super::forces`]) and the elements' laws ([`super::actuator_law`]), so neither imports the other.

use nalgebra::Vector2;

use super::system::System;
use super::wrenches::BodyWrench;
use crate::model::kinematics::{Coordinates, FrameMotion};
use crate::planar::{Real, Rot2};

/// Prescribed input motion: displacement and velocity of every model input (seat frame; m, rad).
#[derive(Debug, Clone, Copy)]
pub struct InputMotion<'a, T> {
    /// Displacements, one per model input (`model.inputs` order).
    pub u: &'a [T],
    /// Velocities.
    pub ud: &'a [T],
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
    /// Relative pitch θa − θb − θ₀ (rad).
    pub pitch_deflection: T,
    /// Rotational spring–damper moment kθ(θa − θb − θ₀) + cθ(θ̇a − θ̇b) (N·m); the moment on a is −M.
    pub pitch_moment: T,
    /// Deflections of the series elements (normal, shear; m), 0 without one. With a series element the
    /// deflections above are the whole chain's (element and partner): the element's own is the chain's
    /// less its partner's.
    pub series_deflection: [T; 2],
    /// Rate of the relative pitch (rad/s).
    pub pitch_rate: T,
    /// Rates of the series elements' deflections (m/s).
    pub series_rate: [T; 2],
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
    /// Actuator forces F (N, on `a` along b's z axis), in `model.actuators` order.
    pub actuator_forces: Vec<T>,
    /// Every channel's displacement and velocity (x, z, pitch), in `model.channels` order.
    pub channels: Vec<[[T; 3]; 2]>,
    /// Every support frame as its channel moves it, in `model.supports` order.
    pub supports: Vec<SupportMotion<T>>,
    /// The forces on every body, collected for one backward pass over the tree (scratch: after the
    /// evaluation each holds its subtree's wrench).
    pub wrenches: Vec<BodyWrench<T>>,
}

/// A support frame moved by its channel at one evaluation: each support's two rotations once per
/// evaluation, not once per coupling end on it (two `sin_cos` each, a tenth of a time step's work).
#[derive(Debug, Clone, Copy)]
pub struct SupportMotion<T: Real> {
    /// The channel's displacement (x, z in m, pitch in rad).
    pub u: [T; 3],
    /// The channel's velocity.
    pub ud: [T; 3],
    /// R(u_pitch), which turns the frame's rest offsets with the channel.
    pub turn: Rot2<T>,
    /// The frame's pitch: its rest pitch plus the channel's (rad).
    pub theta: T,
    /// R(theta).
    pub rot: Rot2<T>,
}

/// Where a two-ended force element's ends are, seat frame: a's point and velocity, b's point, velocity,
/// z axis (the line of action) and angular velocity.
pub struct Ends<T: Real> {
    /// a's point (m).
    pub pa: Vector2<T>,
    /// a's velocity (m/s).
    pub va: Vector2<T>,
    /// b's point (m).
    pub pb: Vector2<T>,
    /// b's velocity (m/s).
    pub vb: Vector2<T>,
    /// b's z axis (unit).
    pub n: Vector2<T>,
    /// b's angular velocity (rad/s).
    pub omega: T,
}

/// A force element acting between a body point `a` and a frame `b` (a body or a support), beside the
/// springs: the residual resolves the ends' motion and hands it over; the element adds its generalised
/// forces (and any internal state equations, e.g. a controller's) to `out`.
pub trait ForceElement {
    /// The `b` end as the coupling machinery resolves it.
    fn b_end(&self) -> super::system::ResolvedEnd;
    /// The `a` end: body index and point in its frame (m).
    fn a_end(&self) -> (usize, [f64; 2]);
    /// Adds the element's forces at coordinates `c` with its ends at `ends`.
    fn add_forces<T: Real>(
        &self,
        sys: &System,
        c: Coordinates<T>,
        ends: &Ends<T>,
        out: &mut Evaluation<T>,
    );
}
