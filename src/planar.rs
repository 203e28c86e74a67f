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
        sin_cos(self)
    }
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
}

/// Up to this |x| (rad) the one-step reduction below is accurate to ~1e-25 absolute; beyond, and within
/// 1e-8 of a multiple of π/2 (where that absolute error would exceed an ulp of the small sine or cosine),
/// `f64::sin_cos` is used.
const REDUCED_RANGE: f64 = 64.0;

/// (sin x, cos x) within one ulp, without the library call: every body rotation of every evaluation takes
/// one, and libm's `sincos` (argument checks, rounding-mode save and restore) was a seventh of a time
/// step. x is reduced by the nearest multiple n of π/2 (π/2 split as in fdlibm: n·PIO2_1 is exact, and the
/// reduced argument keeps the rounding error of its last subtraction as a correction term), then the
/// minimax polynomials of fdlibm's `k_sin.c` and `k_cos.c` (Sun Microsystems 1993; error below 2⁻⁵⁸ on
/// [−π/4, π/4]) give sin and cos of the reduced argument, and the quadrant n mod 4 places them. Agrees
/// with `f64::sin_cos` to one ulp (tests below); see [`REDUCED_RANGE`] for where `f64::sin_cos` is used.
pub fn sin_cos(x: f64) -> (f64, f64) {
    // π/2 = PIO2_1 + PIO2_1T: PIO2_1 holds its first 33 bits, so n·PIO2_1 is exact (fdlibm's pio2_1,
    // pio2_1t; the coefficients below are fdlibm's to the bit, written in their shortest form).
    const PIO2_1: f64 = 1.570_796_326_734_125_6;
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11;
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if x.is_nan() || x.abs() >= REDUCED_RANGE {
        return f64::sin_cos(x);
    }
    // Round to the nearest integer by adding and removing 1.5·2⁵² (exact below 2⁵¹; `f64::round` is a
    // library call on the baseline x86-64 target).
    const ROUNDER: f64 = 6_755_399_441_055_744.0;
    let n = (x * std::f64::consts::FRAC_2_PI + ROUNDER) - ROUNDER;
    let (r, w) = (x - n * PIO2_1, n * PIO2_1T);
    let y0 = r - w;
    if n != 0.0 && y0.abs() < 1e-8 {
        return f64::sin_cos(x);
    }
    let y1 = (r - y0) - w; // what y0 lost to rounding: the reduced argument is y0 + y1
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin(x + y) for |x| ≤ π/4 and |y| a rounding error of x (fdlibm's degree-13 odd polynomial).
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S: [f64; 6] = [
        -0.166_666_666_666_666_32,
        0.008_333_333_333_322_49,
        -0.000_198_412_698_298_579_5,
        2.755_731_370_707_006_8e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    let z = x * x;
    let v = z * x;
    let r = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])));
    // sin(x + y) ≈ sin x + cos x · y, with cos x ≈ 1 − z/2 at the size of y.
    x - ((z * (0.5 * y - v * r) - y) - v * S[0])
}

/// cos(x + y) for |x| ≤ π/4 (fdlibm's degree-14 even polynomial), 1 − z/2 summed with its rounding error
/// kept so that the result is within an ulp also where cos is near 1/√2.
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C: [f64; 6] = [
        0.041_666_666_666_666_6,
        -0.001_388_888_888_887_411,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    let z = x * x;
    let r = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    // cos(x + y) ≈ cos x − sin x · y, with sin x ≈ x at the size of y.
    w + (((1.0 - w) - hz) + (z * r - x * y))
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

    /// R(θ + φ) by the angle-addition formulas, for a constant R(φ) (no `sin_cos`).
    pub fn turned(self, by: Rot2) -> Self {
        let ((s, c), (sp, cp)) = (self.sin_cos(), by.sin_cos());
        Rot2::from_sin_cos((
            s * T::cst(cp) + c * T::cst(sp),
            c * T::cst(cp) - s * T::cst(sp),
        ))
    }

    /// A rotation of constants in the scalar `T`.
    pub fn cst(r: Rot2) -> Self {
        let (s, c) = r.sin_cos();
        Rot2::from_sin_cos((T::cst(s), T::cst(c)))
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
        self.apply_rotated(self.rotation(), p)
    }

    /// [`Pose2::apply`] with the frame's rotation `r` = R(pitch) already made (no `sin_cos`).
    pub fn apply_rotated(&self, r: Rot2<T>, p: [T; 2]) -> [T; 2] {
        let (s, c) = r.sin_cos();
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

    /// The distance of `a` from `b` in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp.max(f64::MIN_POSITIVE)
    }

    /// The polynomial sin_cos is within one ulp of libm's on a dense grid of [−64, 64] rad and at the
    /// multiples of π/4 around which the reduction and the quadrants switch; it falls back to libm
    /// beyond the range, at infinity and NaN.
    #[test]
    fn sin_cos_is_within_an_ulp_of_libm() {
        let mut points: Vec<f64> = (-640_000..=640_000)
            .map(|k| k as f64 * 1e-4 + 1.3e-6)
            .collect();
        for k in -81..=81 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4;
            points.extend([x, x.next_up(), x.next_down(), x + 1e-7, x - 1e-7]);
        }
        points.extend([0.0, -0.0, 1e-300, -1e-20, 1e-9, 0.1, 1e3, -1e7, 1e300]);
        let (mut worst, mut equal) = (0.0_f64, 0usize);
        for &x in &points {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
            equal += usize::from(s == s0 && c == c0);
        }
        assert!(worst <= 1.0, "worst {worst} ulp");
        assert!(
            equal * 10 > points.len() * 9,
            "{equal} of {} identical",
            points.len()
        );
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
    }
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
