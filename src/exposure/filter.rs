//! The digital weighting filter for time records: a weighting's analog sections ([`Weighting::analog_sections`])
//! digitised ([`super::sections`]), with a delay that brings the output back in time with the analytic
//! weighting. docs/iso2631.md gives its measured error against the analytic response up to fs/4.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::sections::{digitise, Biquad, DigitalDesign};
use super::weighting::Weighting;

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
    /// Whether the last section is that first-order all pass (run without its zero coefficients).
    allpass: bool,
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
            allpass: false,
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
            filter.allpass = true;
        }
        filter
    }

    /// Filters one sample (m/s² in, weighted m/s² out).
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let y = self.process_undelayed(x);
        self.delayed(y)
    }

    /// Filters a block of samples (m/s² in, weighted m/s² out, `output` as long as `input`): the same
    /// arithmetic as [`WeightingFilter::process`] on each sample in turn, so the same output bit for bit,
    /// with the sections' coefficients and states held in registers through the block instead of being
    /// stored and reloaded between samples (which put a store-to-load round trip on every section's
    /// recurrence).
    pub fn process_block(&mut self, input: &[f64], output: &mut [f64]) {
        assert_eq!(input.len(), output.len(), "one output per input sample");
        let s = &mut self.sections;
        match (s.len(), self.allpass) {
            (1, false) => cascade::<1, false>(s, input, output),
            (2, false) => cascade::<2, false>(s, input, output),
            (3, false) => cascade::<3, false>(s, input, output),
            (4, false) => cascade::<4, false>(s, input, output),
            (2, true) => cascade::<2, true>(s, input, output),
            (3, true) => cascade::<3, true>(s, input, output),
            (4, true) => cascade::<4, true>(s, input, output),
            (5, true) => cascade::<5, true>(s, input, output),
            _ => {
                for (y, &x) in output.iter_mut().zip(input) {
                    *y = self.process_undelayed(x);
                }
            }
        }
        if self.delay > 0 {
            output.iter_mut().for_each(|y| *y = self.delayed(*y));
        }
    }

    /// The sections alone on one sample.
    #[inline]
    fn process_undelayed(&mut self, x: f64) -> f64 {
        let n = self.sections.len();
        let allpass = self.allpass;
        (self.sections.iter_mut().enumerate())
            .fold(x, |y, (k, s)| section(s, y, allpass && k + 1 == n))
    }

    /// The compensating delay: `y` in, the sample `delay` steps earlier out (a compare, not a `%`, wraps
    /// the line: an integer division per sample was a tenth of the filter's time).
    #[inline]
    fn delayed(&mut self, y: f64) -> f64 {
        if self.delay == 0 {
            return y;
        }
        let out = std::mem::replace(&mut self.delay_line[self.delay_pos], y);
        self.delay_pos += 1;
        if self.delay_pos == self.delay {
            self.delay_pos = 0;
        }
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

/// One sample through one section, the all pass without its zero coefficients.
#[inline(always)]
fn section(s: &mut Biquad, x: f64, allpass: bool) -> f64 {
    if allpass {
        s.process_first_order_allpass(x)
    } else {
        s.process(x)
    }
}

/// The cascade of `N` sections (the last the all pass when `ALLPASS`) over a block, with both known at
/// compile time so that the per-sample loop unrolls and the sections live in registers; each sample runs
/// the sections in order, as [`WeightingFilter::process`] does.
fn cascade<const N: usize, const ALLPASS: bool>(
    sections: &mut [Biquad],
    input: &[f64],
    output: &mut [f64],
) {
    let mut local: [Biquad; N] = (&*sections)
        .try_into()
        .expect("the caller matched the section count");
    for (y, &x) in output.iter_mut().zip(input) {
        *y = (local.iter_mut().enumerate())
            .fold(x, |v, (k, s)| section(s, v, ALLPASS && k == N - 1));
    }
    sections.copy_from_slice(&local);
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

    /// Each weighting at its own lowest sampling rate (issue 19): the worst error to the top of its
    /// frequency range (80 Hz, or 0.5 Hz for Wf) and to fs/10, printed for docs/iso2631.md
    /// (`--nocapture`). Wf at 5 Hz has its whole 0.1–0.5 Hz range within fs/10, where it is held to the
    /// same 1.5 % and 2° as every weighting above.
    #[test]
    fn each_weighting_at_its_lowest_rate() {
        for w in ALL_WEIGHTINGS {
            let fs = w.min_sampling_rate_hz();
            let top = if w == Weighting::Wf { 0.5 } else { 80.0 };
            let (mt, pt) = worst_error(w, fs, top, DigitalDesign::Matched);
            let (m10, p10) = worst_error(w, fs, fs / 10.0, DigitalDesign::Matched);
            println!(
                "| {w} | {fs} | {top} | {:.3} | {pt:.2} | {:.3} | {p10:.2} |",
                100.0 * mt,
                100.0 * m10
            );
            if w == Weighting::Wf {
                assert!(
                    mt < 0.015 && pt < 2.0,
                    "Wf at {fs} Hz: {:.3} %, {pt:.2}°",
                    100.0 * mt
                );
            }
        }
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

    /// Blocks of any length give the per-sample filter's output bit for bit, for every weighting, both
    /// designs and a rate where the compensating delay is one sample or more.
    #[test]
    fn blocks_filter_exactly_as_samples_do() {
        let x: Vec<f64> = (0..5000)
            .map(|i| ((i * 7919) % 1013) as f64 / 1013.0 - 0.5 + (i as f64 * 0.01).sin())
            .collect();
        for design in [DigitalDesign::Matched, DigitalDesign::Bilinear] {
            for fs in [160.0, 1000.0, 5000.0] {
                for w in ALL_WEIGHTINGS {
                    let mut one = WeightingFilter::with_design(w, fs, design);
                    let expected: Vec<f64> = x.iter().map(|&v| one.process(v)).collect();
                    let mut block = WeightingFilter::with_design(w, fs, design);
                    let mut got = vec![0.0; x.len()];
                    let mut start = 0;
                    for len in [1, 2, 3, 1000, 7, 4096].iter().cycle() {
                        let end = (start + len).min(x.len());
                        block.process_block(&x[start..end], &mut got[start..end]);
                        start = end;
                        if start == x.len() {
                            break;
                        }
                    }
                    let same = expected
                        .iter()
                        .zip(&got)
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                    assert!(
                        same,
                        "{w} at {fs} Hz, {design:?}: blocks differ from samples"
                    );
                }
            }
        }
    }
}
