//! ISO 2631-1 metrics of one frequency-weighted signal, accumulated in one pass with constant memory.
//!
//! All inputs are frequency-weighted accelerations a_w(t) in m/s² (rad/s² for rotation); the sign of a sample does
//! not matter to any metric. Definitions (ISO 2631-1:1997, clauses 6.2, 6.3, 8.4):
//! - weighted r.m.s. a_w = [1/T ∫ a_w² dt]^½ (m/s²)
//! - running r.m.s. a_w(t0) = [1/τ ∫_{t0−τ}^{t0} a_w² dt]^½ (linear) or [1/τ ∫_{−∞}^{t0} a_w² e^{(t−t0)/τ} dt]^½
//!   (exponential, ISO 8041), τ = 1 s; MTVV = max over t0 of the linear one (m/s²)
//! - VDV = [∫ a_w⁴ dt]^¼ (m/s^1.75); eVDV = 1.4 a_w T^¼ (m/s^1.75)
//! - crest factor = max |a_w| / a_w (dimensionless)
//! - MSDV = [∫ a_w² dt]^½ (m/s^1.5), meaningful with Wf

/// Integration time of the running r.m.s. that ISO 2631-1 recommends for the MTVV, s.
pub const RUNNING_RMS_TAU_S: f64 = 1.0;

/// ISO 2631-1 6.2.1: above this crest factor the basic (r.m.s.) method may underestimate the effects.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// ISO 2631-1 6.3.3: above this MTVV / a_w the additional methods should be reported.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// ISO 2631-1 6.3.3: above this VDV / (a_w T^¼) the additional methods should be reported.
pub const VDV_RATIO_LIMIT: f64 = 1.75;
/// ISO 2631-1 annex B: the factor of the estimated VDV, eVDV = 1.4 a_w T^¼.
pub const EVDV_FACTOR: f64 = 1.4;

/// Linear running mean square over the last τ seconds (a ring buffer of τ·fs squared samples); before τ has
/// elapsed the integral is over the samples seen so far, still divided by τ, as ISO 2631-1 eq. (4) reads.
#[derive(Debug, Clone)]
pub struct LinearRunningRms {
    squares: Vec<f64>,
    pos: usize,
    sum: f64,
    /// The squares written since the ring last wrapped, summed in the order they were written: at the
    /// next wrap this is exactly `squares.iter().sum()` (the ring is written from its first slot to its
    /// last in time order), without a second pass over the window.
    lap: f64,
}

impl LinearRunningRms {
    /// A running r.m.s. with integration time `tau_s` (s) for samples at `fs_hz` (Hz).
    pub fn new(fs_hz: f64, tau_s: f64) -> Self {
        let n = ((tau_s * fs_hz).round() as usize).max(1);
        LinearRunningRms {
            squares: vec![0.0; n],
            pos: 0,
            sum: 0.0,
            lap: 0.0,
        }
    }

    /// Adds a sample (m/s²) and returns the running r.m.s. ending at it (m/s²).
    #[inline]
    pub fn push(&mut self, a: f64) -> f64 {
        self.push_square(a * a).sqrt()
    }

    /// Adds a squared sample ((m/s²)²) and returns the running mean square ((m/s²)²).
    #[inline]
    pub fn push_square(&mut self, a2: f64) -> f64 {
        self.push_square_sum(a2) / self.squares.len() as f64
    }

    /// Adds a squared sample and returns the sum of the squares in the window (τ·fs times the mean
    /// square): the largest mean square is the largest sum divided once at the end, exactly, since a
    /// correctly rounded division by a positive constant keeps the order of its dividends.
    #[inline]
    fn push_square_sum(&mut self, a2: f64) -> f64 {
        self.sum += a2 - std::mem::replace(&mut self.squares[self.pos], a2);
        self.lap += a2;
        self.pos += 1;
        if self.pos == self.squares.len() {
            self.pos = 0;
            // Re-sum once per window so round-off cannot accumulate over hours of samples.
            self.sum = std::mem::take(&mut self.lap);
        }
        self.sum.max(0.0)
    }

    /// The window's length in samples.
    fn len(&self) -> usize {
        self.squares.len()
    }
}

/// Exponential running mean square (ISO 8041 "exponential averaging"), exact for piecewise-constant input:
/// m_n = e^{−Δt/τ} m_{n−1} + (1 − e^{−Δt/τ}) a_n².
#[derive(Debug, Clone)]
pub struct ExponentialRunningRms {
    decay: f64,
    /// 1 − decay, once.
    gain: f64,
    mean_square: f64,
}

impl ExponentialRunningRms {
    /// A running r.m.s. with time constant `tau_s` (s) for samples at `fs_hz` (Hz), starting from rest.
    pub fn new(fs_hz: f64, tau_s: f64) -> Self {
        let decay = (-1.0 / (fs_hz * tau_s)).exp();
        ExponentialRunningRms {
            decay,
            gain: 1.0 - decay,
            mean_square: 0.0,
        }
    }

    /// Adds a sample (m/s²) and returns the running r.m.s. (m/s²).
    #[inline]
    pub fn push(&mut self, a: f64) -> f64 {
        self.push_square(a * a).sqrt()
    }

    /// Adds a squared sample ((m/s²)²) and returns the running mean square ((m/s²)²).
    #[inline]
    pub fn push_square(&mut self, a2: f64) -> f64 {
        self.mean_square = self.decay * self.mean_square + self.gain * a2;
        self.mean_square
    }
}

/// Accumulates every metric of one weighted signal in one pass.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt_s: f64,
    samples: u64,
    sum_sq: f64,
    sum_4: f64,
    peak: f64,
    linear: LinearRunningRms,
    exponential: ExponentialRunningRms,
    /// The largest window sum of the linear running mean square (divided by its length in `metrics`).
    max_linear_sum: f64,
    max_exponential_ms: f64,
}

impl MetricsAccumulator {
    /// An accumulator for samples at `fs_hz` (Hz) with the ISO running-r.m.s. time τ = 1 s.
    pub fn new(fs_hz: f64) -> Self {
        Self::with_tau(fs_hz, RUNNING_RMS_TAU_S)
    }

    /// An accumulator with a chosen running-r.m.s. integration time `tau_s` (s).
    pub fn with_tau(fs_hz: f64, tau_s: f64) -> Self {
        MetricsAccumulator {
            dt_s: 1.0 / fs_hz,
            samples: 0,
            sum_sq: 0.0,
            sum_4: 0.0,
            peak: 0.0,
            linear: LinearRunningRms::new(fs_hz, tau_s),
            exponential: ExponentialRunningRms::new(fs_hz, tau_s),
            max_linear_sum: 0.0,
            max_exponential_ms: 0.0,
        }
    }

    /// Adds one weighted sample (m/s²).
    #[inline]
    pub fn push(&mut self, a: f64) {
        self.push_block(std::slice::from_ref(&a));
    }

    /// Adds a block of weighted samples (m/s²), in order, with the sums held in registers through the
    /// block. The linear running r.m.s.'s ring is walked a segment at a time up to its wrap, so the loop
    /// has no wrap test; a segment that ends at the wrap re-sums the window before its last sample
    /// counts, as [`LinearRunningRms::push_square`] does.
    pub fn push_block(&mut self, block: &[f64]) {
        let mut r = Running::from(&*self);
        let n = self.linear.len();
        let mut rest = block;
        while !rest.is_empty() {
            let pos = self.linear.pos;
            let m = rest.len().min(n - pos);
            let (segment, tail) = rest.split_at(m);
            let slots = &mut self.linear.squares[pos..pos + m];
            let wraps = pos + m == n;
            let plain = m - usize::from(wraps);
            for (&a, slot) in segment[..plain].iter().zip(slots.iter_mut()) {
                r.add(a, slot);
                r.count_window();
            }
            if wraps {
                r.add(segment[plain], &mut slots[plain]);
                r.window = std::mem::take(&mut r.lap);
                r.count_window();
            }
            self.linear.pos = if wraps { 0 } else { pos + m };
            rest = tail;
        }
        self.samples += block.len() as u64;
        r.store(self);
    }

    /// The metrics of everything pushed so far.
    pub fn metrics(&self) -> SignalMetrics {
        let duration_s = self.samples as f64 * self.dt_s;
        let a_w = if self.samples == 0 {
            0.0
        } else {
            (self.sum_sq / self.samples as f64).sqrt()
        };
        SignalMetrics {
            duration_s,
            a_w,
            peak: self.peak,
            crest_factor: if a_w > 0.0 { self.peak / a_w } else { 0.0 },
            mtvv: (self.max_linear_sum / self.linear.len() as f64).sqrt(),
            mtvv_exponential: self.max_exponential_ms.sqrt(),
            vdv: (self.sum_4 * self.dt_s).powf(0.25),
            evdv: EVDV_FACTOR * a_w * duration_s.powf(0.25),
            msdv: (self.sum_sq * self.dt_s).sqrt(),
        }
    }
}

/// The accumulator's running sums as locals of [`MetricsAccumulator::push_block`].
struct Running {
    sum_sq: f64,
    sum_4: f64,
    peak: f64,
    window: f64,
    lap: f64,
    max_linear: f64,
    mean_square: f64,
    max_exponential: f64,
    decay: f64,
    gain: f64,
}

impl From<&MetricsAccumulator> for Running {
    fn from(m: &MetricsAccumulator) -> Running {
        Running {
            sum_sq: m.sum_sq,
            sum_4: m.sum_4,
            peak: m.peak,
            window: m.linear.sum,
            lap: m.linear.lap,
            max_linear: m.max_linear_sum,
            mean_square: m.exponential.mean_square,
            max_exponential: m.max_exponential_ms,
            decay: m.exponential.decay,
            gain: m.exponential.gain,
        }
    }
}

impl Running {
    /// Adds sample `a`, whose square replaces the oldest one in the window's `slot`.
    #[inline(always)]
    fn add(&mut self, a: f64, slot: &mut f64) {
        let a2 = a * a;
        self.sum_sq += a2;
        self.sum_4 += a2 * a2;
        self.peak = larger(self.peak, a.abs());
        self.window += a2 - std::mem::replace(slot, a2);
        self.lap += a2;
        self.mean_square = self.decay * self.mean_square + self.gain * a2;
        self.max_exponential = larger(self.max_exponential, self.mean_square);
    }

    /// Counts the window's sum towards the MTVV.
    #[inline(always)]
    fn count_window(&mut self) {
        let window = if self.window > 0.0 { self.window } else { 0.0 };
        self.max_linear = larger(self.max_linear, window);
    }

    fn store(self, m: &mut MetricsAccumulator) {
        (m.sum_sq, m.sum_4, m.peak) = (self.sum_sq, self.sum_4, self.peak);
        (m.linear.sum, m.linear.lap) = (self.window, self.lap);
        (m.max_linear_sum, m.max_exponential_ms) = (self.max_linear, self.max_exponential);
        m.exponential.mean_square = self.mean_square;
    }
}

/// The larger of a running maximum `m` (never NaN) and `x`: what `m.max(x)` gives (a NaN `x` leaves `m`),
/// in one compare instead of `f64::max`'s NaN handling, which put a compare-and-blend chain on each
/// maximum at every sample.
#[inline(always)]
fn larger(m: f64, x: f64) -> f64 {
    if x > m {
        x
    } else {
        m
    }
}

/// The ISO 2631-1 metrics of one weighted signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SignalMetrics {
    /// Duration T of the evaluated record, s.
    pub duration_s: f64,
    /// Weighted r.m.s. acceleration a_w, m/s².
    pub a_w: f64,
    /// Largest |a_w(t)|, m/s².
    pub peak: f64,
    /// Crest factor peak / a_w (dimensionless).
    pub crest_factor: f64,
    /// Maximum transient vibration value: the largest linear running r.m.s., τ = 1 s, m/s².
    pub mtvv: f64,
    /// The largest exponential running r.m.s. (ISO 8041), τ = 1 s, m/s².
    pub mtvv_exponential: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv: f64,
    /// Estimated vibration dose value 1.4 a_w T^¼, m/s^1.75.
    pub evdv: f64,
    /// Motion sickness dose value [∫ a_w² dt]^½, m/s^1.5 (meaningful with Wf).
    pub msdv: f64,
}

/// A reason ISO 2631-1 gives for not relying on the basic (r.m.s.) method alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BasicMethodAdvice {
    /// Crest factor above 9 (6.2.1).
    CrestFactorAbove9,
    /// MTVV / a_w above 1.5 (6.3.3, eq. 9).
    MtvvRatioAbove1_5,
    /// VDV / (a_w T^¼) above 1.75 (6.3.3, eq. 10).
    VdvRatioAbove1_75,
}

impl BasicMethodAdvice {
    /// The advice in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            BasicMethodAdvice::CrestFactorAbove9 => "crest factor above 9",
            BasicMethodAdvice::MtvvRatioAbove1_5 => "MTVV/a_w above 1.5",
            BasicMethodAdvice::VdvRatioAbove1_75 => "VDV/(a_w·T^¼) above 1.75",
        }
    }
}

impl SignalMetrics {
    /// MTVV / a_w (dimensionless; 1 for stationary random vibration, larger with shocks).
    pub fn mtvv_ratio(&self) -> f64 {
        self.mtvv / self.a_w
    }

    /// VDV / (a_w T^¼) (dimensionless; (3/8)^¼·√2 ≈ 1.11 for a sine).
    pub fn vdv_ratio(&self) -> f64 {
        self.vdv / (self.a_w * self.duration_s.powf(0.25))
    }

    /// The ISO 2631-1 conditions under which the additional methods (MTVV, VDV) should be used.
    pub fn basic_method_advice(&self) -> Vec<BasicMethodAdvice> {
        let mut advice = Vec::new();
        if self.crest_factor > CREST_FACTOR_LIMIT {
            advice.push(BasicMethodAdvice::CrestFactorAbove9);
        }
        if self.mtvv_ratio() > MTVV_RATIO_LIMIT {
            advice.push(BasicMethodAdvice::MtvvRatioAbove1_5);
        }
        if self.vdv_ratio() > VDV_RATIO_LIMIT {
            advice.push(BasicMethodAdvice::VdvRatioAbove1_75);
        }
        advice
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blocks of any length (across the running r.m.s.'s window wraps) give the per-sample metrics
    /// bit for bit.
    #[test]
    fn blocks_accumulate_exactly_as_samples_do() {
        let x: Vec<f64> = (0..3700)
            .map(|i| ((i * 7919) % 1013) as f64 / 1013.0 - 0.5 + 3.0 * (i as f64 * 0.003).sin())
            .collect();
        let mut one = MetricsAccumulator::new(1000.0);
        x.iter().for_each(|&a| one.push(a));
        let mut block = MetricsAccumulator::new(1000.0);
        let mut start = 0;
        for len in [1, 999, 2, 1000, 3, 1700].iter().cycle() {
            let end = (start + len).min(x.len());
            block.push_block(&x[start..end]);
            start = end;
            if start == x.len() {
                break;
            }
        }
        let (a, b) = (one.metrics(), block.metrics());
        let fields = |m: &SignalMetrics| {
            [
                m.duration_s,
                m.a_w,
                m.peak,
                m.crest_factor,
                m.mtvv,
                m.mtvv_exponential,
                m.vdv,
                m.evdv,
                m.msdv,
            ]
        };
        for (p, q) in fields(&a).iter().zip(fields(&b)) {
            assert_eq!(p.to_bits(), q.to_bits(), "{a:?} vs {b:?}");
        }
        assert!(a.mtvv > a.a_w, "the sine's swell makes the MTVV exceed a_w");
    }
}
