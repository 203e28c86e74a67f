//! The sagittal plane: the scalar trait `Real` (f64 or a dual number, so every law is written once and
//! linearised exactly), 2-vectors, the pitch rotation and planar poses. Nothing physical happens here;
//! everything else computes in these types.
//!
//! The sagittal plane: the scalar the mechanics is written against, the pitch rotation, planar poses, and
//! how a planar vector names its components. The lowest layer of the crate: it imports nothing from it.
//!
//! # Axes and sign (ISO 2631-1 basicentric axes)
//! x points forward, y to the left, z up; the body lives in the x–z plane and turns about +y. Pitch θ is
//! a rotation about +y by the right-hand rule, so **positive pitch tips +z towards +x** (a body pitching
//! forward). A vector r = (r_x, r_z) given in a frame pitched by θ is, in the parent frame,
//!
//! ```text
//! R(θ) r = [ cos θ·r_x + sin θ·r_z,   −sin θ·r_x + cos θ·r_z ]
//! ```
//!
//! (the x–z block of the 3-D rotation about +y). The frame's own x axis is (cos θ, −sin θ) and its z axis
//! (sin θ, cos θ). A vector w turning at angular velocity ω about +y changes at ω·perp(w), perp(w) = ŷ × w
//! = (w_z, −w_x).
//!
//! # Two representations of a planar vector
//! Stored data (model points, centres of mass, forces in samples) are `[f64; 2]` = `[x, z]`. Computed
//! quantities are nalgebra [`Vector2`]s, for their arithmetic; nalgebra names their second component `y`,
//! but it holds **z**. Read it through [`Planar::z`] (and build vectors with [`xz`]) rather than `.y`.
//!
//! # Round-off
//! Every operation here is written with the multiplications and additions in a fixed order, the one the
//! shipped results were computed with: changing an expression (e.g. `x + (c·r_x + s·r_z)` for
//! `(x + c·r_x) + s·r_z`) changes results in the last bit.

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

pub use nalgebra::Vector2;

/// The scalar of the generic mechanics: `f64` evaluates; a dual number (`mechanics::dual::Dual`) evaluates
/// and differentiates at the same time.
pub trait Real:
    nalgebra::Scalar
    + Copy
    + num_traits::Zero
    + num_traits::One
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// A constant.
    fn cst(v: f64) -> Self;
    /// The value (the real part of a dual).
    fn value(self) -> f64;
    /// Sine and cosine.
    fn sin_cos(self) -> (Self, Self);
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
}

impl Real for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn value(self) -> f64 {
        self
    }
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
}

/// Named access to the components of a planar vector: x forward, z up.
pub trait Planar<T> {
    /// The forward (x) component.
    fn x(&self) -> T;
    /// The upward (z) component (nalgebra's `.y` of a [`Vector2`]).
    fn z(&self) -> T;
}

impl<T: Real> Planar<T> for Vector2<T> {
    fn x(&self) -> T {
        self[0]
    }
    fn z(&self) -> T {
        self[1]
    }
}

impl<T: Copy> Planar<T> for [T; 2] {
    fn x(&self) -> T {
        self[0]
    }
    fn z(&self) -> T {
        self[1]
    }
}

/// The planar vector (x, z).
pub fn xz<T: Real>(x: T, z: T) -> Vector2<T> {
    Vector2::new(x, z)
}

/// A stored point `[x, z]` as a vector of the scalar `T` (a constant: its derivative is zero).
pub fn constant<T: Real>(p: [f64; 2]) -> Vector2<T> {
    xz(T::cst(p[0]), T::cst(p[1]))
}

/// A vector back to the stored form `[x, z]`.
pub fn to_array<T: Real>(v: Vector2<T>) -> [T; 2] {
    [v.x(), v.z()]
}

/// `perp(w) = ŷ × w = (w_z, −w_x)`: the rate of change of w turning at unit angular velocity about +y.
pub fn perp<T: Real>(w: Vector2<T>) -> Vector2<T> {
    xz(w.z(), -w.x())
}

/// The pitch rotation R(θ), held as (sin θ, cos θ) so that one `sin_cos` serves every vector it turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rot2<T = f64> {
    sin: T,
    cos: T,
}

impl<T: Real> Rot2<T> {
    /// R(θ) for pitch θ (rad).
    pub fn new(pitch: T) -> Self {
        Self::from_sin_cos(pitch.sin_cos())
    }

    /// R(θ) from (sin θ, cos θ).
    pub fn from_sin_cos((sin, cos): (T, T)) -> Self {
        Rot2 { sin, cos }
    }

    /// (sin θ, cos θ).
    pub fn sin_cos(self) -> (T, T) {
        (self.sin, self.cos)
    }

    /// `R(θ) r`: a vector given in the pitched frame, in the parent frame.
    pub fn apply(self, r: Vector2<T>) -> Vector2<T> {
        let (s, c) = (self.sin, self.cos);
        xz(c * r.x() + s * r.z(), c * r.z() - s * r.x())
    }

    /// `R(θ)ᵀ r`: a vector given in the parent frame, in the pitched frame.
    pub fn apply_inverse(self, r: Vector2<T>) -> Vector2<T> {
        let (s, c) = (self.sin, self.cos);
        xz(c * r.x() - s * r.z(), s * r.x() + c * r.z())
    }

    /// The pitched frame's x axis (tangential: forward along the surface), (cos θ, −sin θ), in the parent.
    pub fn x_axis(self) -> Vector2<T> {
        xz(self.cos, -self.sin)
    }

    /// The pitched frame's z axis (normal: out of the surface), (sin θ, cos θ), in the parent.
    pub fn z_axis(self) -> Vector2<T> {
        xz(self.sin, self.cos)
    }
}

/// A planar pose: the position (x, z) and pitch of a child frame in its parent frame (m, rad; pitch about
/// +y, positive tips +z towards +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2<T = f64> {
    /// Origin x (m), forward.
    pub x: T,
    /// Origin z (m), up.
    pub z: T,
    /// Pitch about +y (rad), positive tips +z towards +x.
    pub pitch: T,
}

impl Pose2 {
    /// The identity pose.
    pub const IDENTITY: Pose2 = Pose2 {
        x: 0.0,
        z: 0.0,
        pitch: 0.0,
    };
}

impl<T: Real> Pose2<T> {
    /// The pose with origin `p` and pitch `pitch`.
    pub fn at(p: Vector2<T>, pitch: T) -> Self {
        Pose2 {
            x: p.x(),
            z: p.z(),
            pitch,
        }
    }

    /// The frame's rotation R(pitch).
    pub fn rotation(&self) -> Rot2<T> {
        Rot2::new(self.pitch)
    }

    /// Maps a point given in this frame into the parent frame: o + R(θ) p, the origin added term by term
    /// (`(x + c·p_x) + s·p_z`), the order of the original model loader.
    pub fn apply(&self, p: [T; 2]) -> [T; 2] {
        let (s, c) = self.pitch.sin_cos();
        [
            self.x + c * p.x() + s * p.z(),
            self.z - s * p.x() + c * p.z(),
        ]
    }

    /// Maps a point given in the parent frame into this frame: Rᵀ(θ)(p − o).
    pub fn apply_inverse(&self, p: [T; 2]) -> [T; 2] {
        let d = xz(p.x() - self.x, p.z() - self.z);
        to_array(self.rotation().apply_inverse(d))
    }

    /// `self ∘ other`: the pose of a frame given in `self`'s frame, expressed in `self`'s parent.
    pub fn compose(&self, other: &Pose2<T>) -> Pose2<T> {
        let [x, z] = self.apply([other.x, other.z]);
        Pose2 {
            x,
            z,
            pitch: self.pitch + other.pitch,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_pitch_tips_z_towards_x() {
        let r = Rot2::new(std::f64::consts::FRAC_PI_2);
        let z = r.apply(xz(0.0, 1.0));
        assert!((z.x() - 1.0).abs() < 1e-15 && z.z().abs() < 1e-15);
        assert_eq!(r.z_axis(), r.apply(xz(0.0, 1.0)));
    }

    #[test]
    fn inverses_undo_the_maps() {
        let pose = Pose2 {
            x: 0.3,
            z: -0.2,
            pitch: 0.7,
        };
        let p = [0.11, 0.57];
        let back = pose.apply_inverse(pose.apply(p));
        assert!((back[0] - p[0]).abs() < 1e-15 && (back[1] - p[1]).abs() < 1e-15);
        let v = xz(0.4, -1.3);
        let w = pose.rotation().apply_inverse(pose.rotation().apply(v));
        assert!((w - v).norm() < 1e-15);
    }

    #[test]
    fn perp_is_the_rate_of_a_turning_vector() {
        let (theta, h) = (0.4, 1e-7);
        let v = xz(0.2, -0.7);
        let rate = (Rot2::new(theta + h).apply(v) - Rot2::new(theta - h).apply(v)) / (2.0 * h);
        assert!((rate - perp(Rot2::new(theta).apply(v))).norm() < 1e-8);
    }
}
