//! One-third-octave analysis: the r.m.s. acceleration in each base-10 one-third-octave band (IEC 61260-1), from
//! 0.1 Hz to 400 Hz, of an unweighted record, in one pass.
//!
//! Each band is a sixth-order Butterworth band pass (three second-order sections), designed with band edges
//! pre-warped for the bilinear transform so the −3 dB edges are exact at any sampling rate. Bands whose upper
//! edge lies above 0.45·fs are left out.

use std::f64::consts::PI;
use std::io::{self, Write};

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

/// Writes band levels of several signals as CSV: `band,centre_hz,lower_hz,upper_hz,<name>...` (m/s²).
pub fn write_csv(
    out: &mut dyn Write,
    names: &[String],
    spectra: &[Vec<BandLevel>],
) -> io::Result<()> {
    write!(out, "band,centre_hz,lower_hz,upper_hz")?;
    for name in names {
        write!(out, ",{name}_rms")?;
    }
    writeln!(out)?;
    let Some(first) = spectra.first() else {
        return Ok(());
    };
    for (i, level) in first.iter().enumerate() {
        write!(
            out,
            "{},{:.6},{:.6},{:.6}",
            level.band, level.centre_hz, level.lower_hz, level.upper_hz
        )?;
        for spectrum in spectra {
            write!(out, ",{:.6e}", spectrum[i].rms)?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// Renders band levels of several signals as a self-contained SVG line plot (log frequency, log r.m.s.).
pub fn write_svg(
    out: &mut dyn Write,
    names: &[String],
    spectra: &[Vec<BandLevel>],
) -> io::Result<()> {
    const COLOURS: [&str; 6] = [
        "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
    ];
    let (w, h, left, right, top, bottom) = (720.0, 420.0, 70.0, 160.0, 20.0, 50.0);
    let levels = spectra.iter().flatten().map(|l| l.rms).filter(|r| *r > 0.0);
    let max = levels.clone().fold(f64::MIN, f64::max);
    let (y_hi, y_lo) = if max > 0.0 {
        (max.log10().ceil(), max.log10().ceil() - 5.0)
    } else {
        (0.0, -5.0)
    };
    let (x_lo, x_hi) = (-1.0, band_centre_hz(LAST_BAND).log10().max(0.0));
    let px = |f: f64| left + (f.log10() - x_lo) / (x_hi - x_lo) * (w - left - right);
    let py = |r: f64| {
        top + (y_hi - r.max(10f64.powf(y_lo)).log10()) / (y_hi - y_lo) * (h - top - bottom)
    };
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    )?;
    writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#)?;
    for d in (x_lo as i32)..=(x_hi as i32) {
        let x = px(10f64.powi(d));
        writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            h - bottom,
            h - bottom + 16.0,
            10f64.powi(d)
        )?;
    }
    for d in (y_lo as i32)..=(y_hi as i32) {
        let y = py(10f64.powi(d));
        writeln!(
            out,
            r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">1e{d}</text>"##,
            w - right,
            left - 6.0,
            y + 4.0
        )?;
    }
    writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">one-third-octave band centre frequency (Hz)</text>"#,
        (left + w - right) / 2.0,
        h - 10.0
    )?;
    writeln!(
        out,
        r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">band r.m.s. (m/s²)</text>"#,
        (top + h - bottom) / 2.0
    )?;
    for (i, (name, spectrum)) in names.iter().zip(spectra).enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let points: Vec<String> = spectrum
            .iter()
            .map(|l| format!("{:.1},{:.1}", px(l.centre_hz), py(l.rms)))
            .collect();
        writeln!(
            out,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{}"/>"#,
            points.join(" ")
        )?;
        let y = top + 16.0 * (i as f64 + 1.0);
        writeln!(
            out,
            r#"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            w - right + 10.0,
            w - right + 30.0,
            w - right + 34.0,
            y + 4.0,
            xml_escape(name)
        )?;
    }
    writeln!(out, "</svg>")
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
