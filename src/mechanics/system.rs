//! [`System`]: a model made ready for mechanics — coupling points resolved, spring rest positions placed
//! (relaxed in the posture, or preloaded so the posture is the equilibrium), static equilibrium found.
//! Immutable once built and shared by reference between analyses and threads (the MuJoCo model/data split).
//!
//! This module holds only what a `System` is. The equations of motion over it are in
//! [`super::forces`]; how it is built ([`System::new`]: couplings resolved, preloads placed, equilibrium
//! solved) is in [`super::equilibrium`], which evaluates those equations. The imports run one way:
//! equilibrium → forces → system.

use super::wrenches::TreeLink;
use crate::model::Model;
use crate::planar::Rot2;

/// A coupling's `b` end resolved to a frame: the support or body it is fixed in, and its point in that
/// frame (the posture file may leave the point out; it is then where the `a` point is in the posture).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResolvedEnd {
    /// A support and the point in its frame.
    Support {
        /// Support index.
        support: usize,
        /// Point in the support frame (m).
        point: [f64; 2],
    },
    /// A body and the point in its frame.
    Body {
        /// Body index.
        body: usize,
        /// Point in the body frame (m).
        point: [f64; 2],
    },
}

/// A coupling made ready: resolved end and rest deflections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResolvedCoupling {
    /// The `b` end.
    pub end: ResolvedEnd,
    /// Rest values (δn₀, δt₀, θ₀) of the normal and shear deflections (m) and the relative pitch (rad).
    pub rest: [f64; 3],
    /// Rest values of the series elements' deflections (normal, shear; m): where their node sits when
    /// the series spring is relaxed.
    pub series_rest: [f64; 2],
}

/// The mechanical system of a model: what the equations of motion need, and the static equilibrium.
#[derive(Debug, Clone)]
pub struct System {
    /// The validated model.
    pub model: Model,
    /// For each body, its parent and its own joint's coordinates (the residual's backward pass).
    pub(crate) tree: Vec<TreeLink>,
    /// For each support whose channel has no pitch input, its frame's fixed rotation R(pitch): the
    /// evaluation then needs no `sin_cos` for it (a third of them on chain14).
    pub(crate) fixed_rotations: Vec<Option<Rot2>>,
    /// Every support frame's rest rotation R(pitch), which places its coupling points (a `sin_cos` per
    /// support-side coupling end and evaluation otherwise).
    pub(crate) frame_rotations: Vec<Rot2>,
    /// Every coupling's R(b_pitch): its inclined frame's axes are b's turned by it (angle addition, not a
    /// `sin_cos` per evaluation).
    pub(crate) b_pitch_rotations: Vec<Rot2>,
    /// Couplings, resolved (same order as `model.couplings`).
    pub couplings: Vec<ResolvedCoupling>,
    /// Rest positions of the joint springs (same order as `model.joint_springs`; m or rad).
    pub joint_rest: Vec<f64>,
    /// The static equilibrium (m, rad): the posture for `preload: hold`, the settled posture for `free`.
    pub equilibrium: Vec<f64>,
}
