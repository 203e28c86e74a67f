//! Frequency responses estimated from time records, as a laboratory does: Welch-averaged auto and cross
//! spectra (Hann window, 50 % overlap, segment means removed), the H1 estimator H = S_xy/S_xx and the
//! coherence γ² = |S_xy|²/(S_xx S_yy). For a linear body under broadband input H1 converges to the FRF
//! and γ² to 1; for a nonlinear body it is the best linear description at that magnitude.

use nalgebra::Complex;
use rustfft::FftPlanner;

/// H1 estimates of several outputs against one input.
#[derive(Debug, Clone)]
pub struct Estimate {
    /// Frequencies (Hz), from 0 to fs/2 in steps of fs/segment.
    pub frequencies_hz: Vec<f64>,
    /// For each output: H1 at each frequency.
    pub h1: Vec<Vec<Complex<f64>>>,
    /// For each output: coherence at each frequency (0–1).
    pub coherence: Vec<Vec<f64>>,
    /// Number of averaged segments.
    pub segments: usize,
    /// The input's averaged auto-spectrum at each frequency (unscaled: only its relative size matters).
    pub input_power: Vec<f64>,
}

/// Why an estimate cannot be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SpectralError {
    /// Too few samples for one segment.
    #[error("the record has {samples} samples, fewer than one segment of {segment}: simulate longer or use a shorter segment")]
    TooShort {
        /// Samples available.
        samples: usize,
        /// Segment length.
        segment: usize,
    },
    /// Outputs and input differ in length.
    #[error("input and outputs have different lengths")]
    Lengths,
}

/// Welch H1 estimate of `outputs` against `input`, sampled at `fs` Hz, with segments of `segment` samples.
pub fn h1_estimate(
    input: &[f64],
    outputs: &[Vec<f64>],
    fs: f64,
    segment: usize,
) -> Result<Estimate, SpectralError> {
    let n = input.len();
    if outputs.iter().any(|y| y.len() != n) {
        return Err(SpectralError::Lengths);
    }
    if segment < 8 || n < segment {
        return Err(SpectralError::TooShort {
            samples: n,
            segment,
        });
    }
    let hop = segment / 2;
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / segment as f64).cos())
        .collect();
    let fft = FftPlanner::new().plan_fft_forward(segment);
    let bins = segment / 2 + 1;
    let mut sxx = vec![0.0; bins];
    let mut syy = vec![vec![0.0; bins]; outputs.len()];
    let mut sxy = vec![vec![Complex::new(0.0, 0.0); bins]; outputs.len()];
    let spectrum = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let mut buf: Vec<Complex<f64>> = x
            .iter()
            .zip(&window)
            .map(|(v, w)| Complex::new((v - mean) * w, 0.0))
            .collect();
        fft.process(&mut buf);
        buf
    };
    let mut segments = 0;
    let mut start = 0;
    while start + segment <= n {
        let xs = spectrum(&input[start..start + segment]);
        for k in 0..bins {
            sxx[k] += xs[k].norm_sqr();
        }
        for (o, y) in outputs.iter().enumerate() {
            let ys = spectrum(&y[start..start + segment]);
            for k in 0..bins {
                syy[o][k] += ys[k].norm_sqr();
                sxy[o][k] += xs[k].conj() * ys[k];
            }
        }
        segments += 1;
        start += hop;
    }
    let frequencies_hz = (0..bins).map(|k| k as f64 * fs / segment as f64).collect();
    let h1 = sxy
        .iter()
        .map(|s| {
            s.iter()
                .zip(&sxx)
                .map(|(c, a)| {
                    if *a > 0.0 {
                        c / a
                    } else {
                        Complex::new(0.0, 0.0)
                    }
                })
                .collect()
        })
        .collect();
    let coherence = sxy
        .iter()
        .zip(&syy)
        .map(|(s, yy)| {
            s.iter()
                .zip(&sxx)
                .zip(yy)
                .map(|((c, a), b)| {
                    if a * b > 0.0 {
                        c.norm_sqr() / (a * b)
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    Ok(Estimate {
        frequencies_hz,
        h1,
        coherence,
        segments,
        input_power: sxx,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_delayed_scaled_copy_is_identified_exactly() {
        // y[k] = 2.5·x[k−3]: H1 = 2.5 e^{−jω 3/fs}, coherence 1 (up to the segment-edge effect).
        let fs = 100.0;
        let mut state = 12345u64;
        let x: Vec<f64> = (0..20000)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state as f64 / u64::MAX as f64) - 0.5
            })
            .collect();
        let y: Vec<f64> = (0..x.len())
            .map(|k| if k >= 3 { 2.5 * x[k - 3] } else { 0.0 })
            .collect();
        let e = h1_estimate(&x, &[y], fs, 512).unwrap();
        for (k, f) in e.frequencies_hz.iter().enumerate().skip(5).take(200) {
            let want = Complex::from_polar(2.5, -2.0 * std::f64::consts::PI * f * 3.0 / fs);
            assert!(
                (e.h1[0][k] - want).norm() < 0.03 * 2.5,
                "{f} Hz: {} vs {want}",
                e.h1[0][k]
            );
            assert!(e.coherence[0][k] > 0.97);
        }
    }
}
