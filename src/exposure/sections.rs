//! Second-order sections: analog (in s) and digital (in z), and the two designs that turn one into the other.
//!
//! At sampling rate fs:
//! - [`DigitalDesign::Matched`] (default): the poles map exactly, z = exp(pT), and the numerator is chosen so that
//!   the digital magnitude equals the analog one at 0 Hz, at the section's natural frequency (or fs/4 if that is
//!   higher) and at fs/2 (after Vicanek 2016, "Matched second order digital filters"). The result is minimum
//!   phase like the analog section, so the phase follows too.
//! - [`DigitalDesign::Bilinear`]: the bilinear transform, pre-warped at each section's natural frequency.
//!
//! The weightings ([`super::weighting`]) are cascades of analog sections; the weighting filter
//! ([`super::filter`]) and the one-third-octave bands ([`super::third_octave`]) run digital ones. This
//! module knows nothing of either. docs/iso2631.md gives the measured error of both designs against the
//! analytic response up to fs/4.

use std::f64::consts::PI;

use nalgebra::Complex;

/// An analog second-order section H(s) = (b0 + b1 s + b2 s²) / (a0 + a1 s + a2 s²), s in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalogSection {
    /// Numerator coefficients in ascending powers of s.
    pub b: [f64; 3],
    /// Denominator coefficients in ascending powers of s.
    pub a: [f64; 3],
}

impl AnalogSection {
    /// A section from its numerator and denominator coefficients (ascending powers of s).
    pub fn new(b: [f64; 3], a: [f64; 3]) -> Self {
        AnalogSection { b, a }
    }

    /// H(s) at complex `s` (rad/s).
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        let poly = |c: &[f64; 3]| Complex::new(c[0], 0.0) + s * c[1] + s * s * c[2];
        poly(&self.b) / poly(&self.a)
    }

    /// |H(jω)|² at angular frequency `w` (rad/s).
    fn magnitude_sq(&self, w: f64) -> f64 {
        self.eval(Complex::new(0.0, w)).norm_sqr()
    }

    /// The natural frequency of the denominator, √(a0/a2) rad/s (infinite for a first- or zero-order one).
    fn natural_frequency(&self) -> f64 {
        if self.a[2] == 0.0 {
            f64::INFINITY
        } else {
            (self.a[0] / self.a[2]).sqrt()
        }
    }
}

/// A digital second-order section H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²), run in transposed
/// direct form II (two state variables, well conditioned in f64).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator coefficients b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator coefficients a1, a2 (a0 = 1).
    pub a: [f64; 2],
    state: [f64; 2],
}

impl Biquad {
    /// A section at rest from its coefficients.
    pub fn new(b: [f64; 3], a: [f64; 2]) -> Self {
        Biquad {
            b,
            a,
            state: [0.0; 2],
        }
    }

    /// Filters one sample.
    #[inline(always)]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Filters one sample through a first-order all pass, a section with b = [η, 1, 0] and a = [η, 0]:
    /// [`Biquad::process`] without its products by one and by zero, which change at most the sign of a
    /// zero state (three multiplications and two additions fewer per sample).
    #[inline(always)]
    pub fn process_first_order_allpass(&mut self, x: f64) -> f64 {
        debug_assert!(self.b[1] == 1.0 && self.b[2] == 0.0 && self.a[1] == 0.0);
        let y = self.b[0] * x + self.state[0];
        self.state[0] = x - self.a[0] * y;
        y
    }

    /// H(e^{jθ}) at normalised angular frequency `theta` = 2πf/fs (rad/sample).
    pub fn response(&self, theta: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -theta);
        let z2 = z1 * z1;
        (self.b[0] + z1 * self.b[1] + z2 * self.b[2])
            / (Complex::new(1.0, 0.0) + z1 * self.a[0] + z2 * self.a[1])
    }

    /// Returns the section to rest.
    pub fn reset(&mut self) {
        self.state = [0.0; 2];
    }
}

/// How an analog section becomes a digital one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DigitalDesign {
    /// Exact poles (z = e^{pT}) and a magnitude-matched minimum-phase numerator; falls back to
    /// [`DigitalDesign::Bilinear`] for a section whose natural frequency is above 0.45·fs.
    #[default]
    Matched,
    /// Bilinear transform pre-warped at the section's natural frequency.
    Bilinear,
}

/// Above this fraction of fs a section's poles cannot be mapped without aliasing; such a section is designed with
/// the bilinear transform instead (it then only shapes the response near fs/2).
const MATCHED_LIMIT_FRACTION_OF_FS: f64 = 0.45;

/// The digital version of `section` at sampling rate `fs_hz`.
pub fn digitise(section: &AnalogSection, fs_hz: f64, design: DigitalDesign) -> Biquad {
    let w0 = section.natural_frequency();
    let matched_ok = section.a[2] != 0.0 && w0 < 2.0 * PI * MATCHED_LIMIT_FRACTION_OF_FS * fs_hz;
    match design {
        DigitalDesign::Matched if matched_ok => matched(section, fs_hz),
        _ => bilinear(section, fs_hz),
    }
}

/// Bilinear transform s = c (1 − z⁻¹)/(1 + z⁻¹), with c pre-warped so the response is exact at the section's
/// natural frequency (c = 2fs when that is above fs/4, to stay away from the tangent's pole).
fn bilinear(section: &AnalogSection, fs_hz: f64) -> Biquad {
    let w0 = section.natural_frequency();
    let t = 1.0 / fs_hz;
    let c = if w0.is_finite() && w0 * t < PI / 2.0 {
        w0 / (w0 * t / 2.0).tan()
    } else {
        2.0 * fs_hz
    };
    bilinear_with_constant(section, c)
}

/// The bilinear transform s = c (1 − z⁻¹)/(1 + z⁻¹) with a given constant c (2·fs without pre-warping).
pub fn bilinear_with_constant(section: &AnalogSection, c: f64) -> Biquad {
    let map = |p: &[f64; 3]| {
        let (c1, c2) = (p[1] * c, p[2] * c * c);
        [p[0] + c1 + c2, 2.0 * (p[0] - c2), p[0] - c1 + c2]
    };
    let (b, a) = (map(&section.b), map(&section.a));
    Biquad::new(
        [b[0] / a[0], b[1] / a[0], b[2] / a[0]],
        [a[1] / a[0], a[2] / a[0]],
    )
}

/// Exact pole mapping and a numerator matching |H| at 0, at the match frequency and at fs/2.
fn matched(section: &AnalogSection, fs_hz: f64) -> Biquad {
    let t = 1.0 / fs_hz;
    // Poles of a2 s² + a1 s + a0, mapped by z = e^{pT}: A(z) = 1 − (z1 + z2) z⁻¹ + z1 z2 z⁻².
    let (a0, a1, a2) = (
        section.a[0] / section.a[2],
        section.a[1] / section.a[2],
        1.0,
    );
    let disc = a1 * a1 - 4.0 * a2 * a0;
    let (sum, product) = if disc < 0.0 {
        let (re, im) = (-a1 / 2.0, (-disc).sqrt() / 2.0);
        (2.0 * (re * t).exp() * (im * t).cos(), (2.0 * re * t).exp())
    } else {
        let (p1, p2) = ((-a1 + disc.sqrt()) / 2.0, (-a1 - disc.sqrt()) / 2.0);
        ((p1 * t).exp() + (p2 * t).exp(), ((p1 + p2) * t).exp())
    };
    let a = [-sum, product];
    let denominator_sq = |theta: f64| {
        Biquad::new([1.0, 0.0, 0.0], a)
            .response(theta)
            .norm_sqr()
            .recip()
    };
    let target_sq = |theta: f64| section.magnitude_sq(theta * fs_hz) * denominator_sq(theta);
    if section.b[0] == 0.0 && section.b[1] == 0.0 {
        // A double zero at s = 0 (the band-limiting high pass, far below fs): the bilinear transform is exact
        // there to round-off and, unlike a numerator (1 − z⁻¹)², adds no delay.
        return bilinear(section, fs_hz);
    }
    // |B(e^{jθ})|² = B0 φ0 + B1 φ1 + B2 φ2 with φ0 = cos²(θ/2), φ1 = sin²(θ/2), φ2 = 4 φ0 φ1,
    // B0 = (b0 + b1 + b2)², B1 = (b0 − b1 + b2)², B2 = −4 b0 b2.
    let theta_m = (section.natural_frequency() * t).min(PI / 2.0);
    let big_b0 = target_sq(0.0);
    let big_b1 = target_sq(PI);
    let (phi0, phi1) = ((theta_m / 2.0).cos().powi(2), (theta_m / 2.0).sin().powi(2));
    let phi2 = 4.0 * phi0 * phi1;
    let big_b2 = (target_sq(theta_m) - big_b0 * phi0 - big_b1 * phi1) / phi2;
    let sign = (section.b[0] / section.a[0]).signum();
    let (sigma, delta) = (big_b0.sqrt(), big_b1.sqrt());
    let b1 = (sigma - delta) / 2.0;
    let s = (sigma + delta) / 2.0;
    let p = -big_b2 / 4.0;
    // b0 and b2 are the roots of x² − s x + p; the larger first keeps the zeros inside the unit circle.
    let root = (s * s - 4.0 * p).max(0.0).sqrt();
    let b0 = (s + root) / 2.0;
    Biquad::new([sign * b0, sign * b1, sign * (s - b0)], a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_matched_low_pass_keeps_unit_gain_at_dc() {
        let analog = AnalogSection::new(
            [1.0, 0.0, 0.0],
            [1.0, 1.0 / (0.7 * 628.0), 1.0 / (628.0 * 628.0)],
        );
        let digital = digitise(&analog, 1000.0, DigitalDesign::Matched);
        assert!((digital.response(0.0).norm() - 1.0).abs() < 1e-12);
    }
}
