//! Second-order sections: analog (in s) and digital (in z), and the digital weighting filter for time records.
//!
//! Two designs turn an analog section into a digital one at sampling rate fs:
//! - [`DigitalDesign::Matched`] (default): the poles map exactly, z = exp(pT), and the numerator is chosen so that
//!   the digital magnitude equals the analog one at 0 Hz, at the section's natural frequency (or fs/4 if that is
//!   higher) and at fs/2 (after Vicanek 2016, "Matched second order digital filters"). The result is minimum
//!   phase like the analog section, so the phase follows too.
//! - [`DigitalDesign::Bilinear`]: the bilinear transform, pre-warped at each section's natural frequency.
//!
//! docs/iso2631.md gives the measured error of both against the analytic response up to fs/4.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::weighting::Weighting;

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

/// A frequency weighting as a digital filter for a record sampled at `fs_hz`: input and output in the same unit
/// (m/s² or rad/s²), starting at rest.
#[derive(Debug, Clone)]
pub struct WeightingFilter {
    weighting: Weighting,
    fs_hz: f64,
    sections: Vec<Biquad>,
    /// Whole samples of delay that, with the final all-pass section, bring the output back in time with the
    /// analytic weighting (the matched numerators make the output lead by about one sample), and their line.
    delay: usize,
    delay_line: [f64; MAX_DELAY],
    delay_pos: usize,
}

/// The longest compensating delay, samples.
const MAX_DELAY: usize = 4;

impl WeightingFilter {
    /// The weighting filter with the default design ([`DigitalDesign::Matched`]).
    pub fn new(weighting: Weighting, fs_hz: f64) -> Self {
        Self::with_design(weighting, fs_hz, DigitalDesign::default())
    }

    /// The weighting filter with a chosen design.
    pub fn with_design(weighting: Weighting, fs_hz: f64, design: DigitalDesign) -> Self {
        let sections = weighting
            .analog_sections()
            .iter()
            .map(|s| digitise(s, fs_hz, design))
            .collect();
        let mut filter = WeightingFilter {
            weighting,
            fs_hz,
            sections,
            delay: 0,
            delay_line: [0.0; MAX_DELAY],
            delay_pos: 0,
        };
        // The matched numerators make the output lead the analytic weighting by D ≈ 0.5–1.5 samples. Delay it
        // back: k whole samples and a first-order Thiran all pass (|H| = 1 exactly, group delay d at low
        // frequency, most accurate for d near 1), d = D − k in [0.5, 1.5).
        let lead = -filter.latency_samples();
        if design == DigitalDesign::Matched && lead > 0.0 {
            let k = ((lead - 0.5).floor().max(0.0) as usize).min(MAX_DELAY);
            let d = lead - k as f64;
            let eta = (1.0 - d) / (1.0 + d);
            filter
                .sections
                .push(Biquad::new([eta, 1.0, 0.0], [eta, 0.0]));
            filter.delay = k;
        }
        filter
    }

    /// Filters one sample (m/s² in, weighted m/s² out).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.sections.iter_mut().fold(x, |y, s| s.process(y));
        if self.delay == 0 {
            return y;
        }
        let out = std::mem::replace(&mut self.delay_line[self.delay_pos], y);
        self.delay_pos = (self.delay_pos + 1) % self.delay;
        out
    }

    /// The digital frequency response at `f_hz` (Hz), to compare with [`Weighting::response`].
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        let theta = 2.0 * PI * f_hz / self.fs_hz;
        let delay = Complex::from_polar(1.0, -theta * self.delay as f64);
        self.sections
            .iter()
            .map(|s| s.response(theta))
            .product::<Complex<f64>>()
            * delay
    }

    /// The filter's residual latency against the analytic weighting, in samples (positive: the digital output
    /// lags): the difference of their group delays at low frequency. The matched numerators make the raw
    /// sections lead by about one sample, which the filter delays back (to round-off at low frequency); a
    /// constant delay would change none of the ISO 2631-1 metrics (r.m.s., MTVV, VDV, peak) anyway.
    pub fn latency_samples(&self) -> f64 {
        let f_ref = self.fs_hz * 1e-4;
        let ratio = self.response(f_ref) / self.weighting.response(f_ref);
        -ratio.arg() / (2.0 * PI * f_ref / self.fs_hz)
    }

    /// The digital response at `f_hz` with the constant latency removed, e^{+j2πf·D/fs}·H(e^{j2πf/fs}).
    pub fn response_delay_compensated(&self, f_hz: f64) -> Complex<f64> {
        let theta = 2.0 * PI * f_hz / self.fs_hz;
        self.response(f_hz) * Complex::from_polar(1.0, theta * self.latency_samples())
    }

    /// The weighting this filter realises.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sampling rate, Hz.
    pub fn sampling_rate_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The digital second-order sections, in cascade order (for export to other tools).
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Returns the filter to rest.
    pub fn reset(&mut self) {
        self.sections.iter_mut().for_each(Biquad::reset);
        self.delay_line = [0.0; MAX_DELAY];
        self.delay_pos = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exposure::weighting::ALL_WEIGHTINGS;

    /// Largest relative magnitude error and phase error (deg) of the digital filter against the analytic
    /// response over log-spaced frequencies from 0.05 Hz (or f1/2) to `f_max`.
    pub(crate) fn worst_error(
        w: Weighting,
        fs: f64,
        f_max: f64,
        design: DigitalDesign,
    ) -> (f64, f64) {
        let filter = WeightingFilter::with_design(w, fs, design);
        let f_lo = 0.05_f64.max(w.parameters().f1_hz / 2.0);
        let (mut mag, mut phase) = (0.0_f64, 0.0_f64);
        for i in 0..=400 {
            let f = f_lo * (f_max / f_lo).powf(i as f64 / 400.0);
            let (h, d) = (w.response(f), filter.response(f));
            mag = mag.max((d.norm() / h.norm() - 1.0).abs());
            phase = phase.max(((d / h).arg()).to_degrees().abs());
        }
        (mag, phase)
    }

    /// Prints the error table of docs/iso2631.md (`--nocapture`) and holds the matched design to it:
    /// within 1.5 % in magnitude and 2° in phase of the analytic weighting up to fs/10 (the 2° is Wf's, far
    /// above its 0.63 Hz band edge where its gain is below 1e-6; the others stay within 1°).
    #[test]
    fn the_matched_design_stays_close_to_the_analytic_weighting_up_to_a_tenth_of_fs() {
        for fs in [250.0, 500.0, 1000.0, 2000.0, 5000.0] {
            for w in ALL_WEIGHTINGS {
                let (m10, p10) = worst_error(w, fs, fs / 10.0, DigitalDesign::Matched);
                assert!(
                    m10 < 0.015 && p10 < 2.0,
                    "{w} at fs = {fs}: {:.3} %, {p10:.2}°",
                    100.0 * m10
                );
            }
        }
        for design in [DigitalDesign::Matched, DigitalDesign::Bilinear] {
            for fs in [250.0, 500.0, 1000.0, 2000.0, 5000.0] {
                for w in ALL_WEIGHTINGS {
                    let (m4, p4) = worst_error(w, fs, fs / 4.0, design);
                    let (m10, p10) = worst_error(w, fs, fs / 10.0, design);
                    let latency = WeightingFilter::with_design(w, fs, design).latency_samples();
                    println!(
                        "| {design:?} | {fs} | {w} | {:.3} | {:.2} | {:.3} | {:.2} | {latency:.3} |",
                        100.0 * m10,
                        p10,
                        100.0 * m4,
                        p4
                    );
                }
            }
        }
    }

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
