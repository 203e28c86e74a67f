//! One-third-octave analysis: the r.m.s. acceleration in each base-10 one-third-octave band (IEC 61260-1), from
//! 0.1 Hz to 400 Hz, of an unweighted record, in one pass.
//!
//! Each band is a sixth-order Butterworth band pass (three second-order sections), designed with band edges
//! pre-warped for the bilinear transform so the −3 dB edges are exact at any sampling rate. Bands whose upper
//! edge lies above 0.45·fs are left out.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::sections::{bilinear_with_constant, AnalogSection, Biquad};

/// Lowest band index n (centre 10^(n/10) Hz = 0.1 Hz).
pub const FIRST_BAND: i32 = -10;
/// Highest band index n (centre 10^(26/10) Hz ≈ 400 Hz).
pub const LAST_BAND: i32 = 26;
/// Bands whose upper edge is above this fraction of fs are not analysed.
const UPPER_EDGE_LIMIT_FRACTION_OF_FS: f64 = 0.45;

/// The exact centre frequency of base-10 one-third-octave band n, 10^(n/10) Hz.
pub fn band_centre_hz(n: i32) -> f64 {
    10f64.powf(n as f64 / 10.0)
}

/// The band edges (lower, upper) of band n, centre·10^(∓1/20), Hz.
pub fn band_edges_hz(n: i32) -> (f64, f64) {
    let (c, r) = (band_centre_hz(n), 10f64.powf(1.0 / 20.0));
    (c / r, c * r)
}

/// The r.m.s. acceleration in one band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandLevel {
    /// Band index n (centre 10^(n/10) Hz).
    pub band: i32,
    /// Exact centre frequency, Hz.
    pub centre_hz: f64,
    /// Lower edge, Hz.
    pub lower_hz: f64,
    /// Upper edge, Hz.
    pub upper_hz: f64,
    /// r.m.s. acceleration in the band over the record, m/s² (or the record's unit).
    pub rms: f64,
}

#[derive(Debug, Clone)]
struct BandFilter {
    band: i32,
    sections: [Biquad; 3],
    sum_sq: f64,
}

/// A bank of one-third-octave band filters for one signal.
#[derive(Debug, Clone)]
pub struct ThirdOctaveAnalyser {
    bands: Vec<BandFilter>,
    samples: u64,
}

impl ThirdOctaveAnalyser {
    /// The bank for a signal sampled at `fs_hz` (Hz), bands 0.1–400 Hz that fit below 0.45·fs.
    pub fn new(fs_hz: f64) -> Self {
        let bands = (FIRST_BAND..=LAST_BAND)
            .filter(|&n| band_edges_hz(n).1 < UPPER_EDGE_LIMIT_FRACTION_OF_FS * fs_hz)
            .map(|n| BandFilter {
                band: n,
                sections: band_pass(n, fs_hz),
                sum_sq: 0.0,
            })
            .collect();
        ThirdOctaveAnalyser { bands, samples: 0 }
    }

    /// Adds one sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.samples += 1;
        for band in &mut self.bands {
            let y = band.sections.iter_mut().fold(x, |y, s| s.process(y));
            band.sum_sq += y * y;
        }
    }

    /// The band levels of everything pushed so far, in ascending frequency.
    pub fn levels(&self) -> Vec<BandLevel> {
        let n = self.samples.max(1) as f64;
        self.bands
            .iter()
            .map(|b| {
                let (lower_hz, upper_hz) = band_edges_hz(b.band);
                BandLevel {
                    band: b.band,
                    centre_hz: band_centre_hz(b.band),
                    lower_hz,
                    upper_hz,
                    rms: (b.sum_sq / n).sqrt(),
                }
            })
            .collect()
    }
}

/// Sixth-order Butterworth band pass for band n: the third-order low-pass prototype's poles p (unit circle,
/// left half plane) moved by s_lp = (s² + ω0²)/(B s) to band-pass poles, each pair a section B s / (s − s1)(s − s1*).
fn band_pass(n: i32, fs_hz: f64) -> [Biquad; 3] {
    let c = 2.0 * fs_hz;
    let (lo, hi) = band_edges_hz(n);
    let (w_lo, w_hi) = (c * (PI * lo / fs_hz).tan(), c * (PI * hi / fs_hz).tan());
    let (w0_sq, b) = (w_lo * w_hi, w_hi - w_lo);
    let section = |pole: Complex<f64>| {
        // (s − pole)(s − pole*) = s² − 2 Re(pole) s + |pole|²
        let a = [pole.norm_sqr(), -2.0 * pole.re, 1.0];
        bilinear_with_constant(&AnalogSection::new([0.0, b, 0.0], a), c)
    };
    // Prototype pole −1 gives a real quadratic s² + B s + ω0² directly.
    let real = bilinear_with_constant(&AnalogSection::new([0.0, b, 0.0], [w0_sq, b, 1.0]), c);
    // Prototype pole e^{j2π/3} gives the roots of s² − p B s + ω0² = 0; its conjugate gives their conjugates.
    let p = Complex::from_polar(1.0, 2.0 * PI / 3.0);
    let disc = (p * p * b * b - 4.0 * w0_sq).sqrt();
    let (s1, s2) = ((p * b + disc) / 2.0, (p * b - disc) / 2.0);
    [real, section(s1), section(s2)]
}
