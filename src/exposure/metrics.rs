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
}

impl LinearRunningRms {
    /// A running r.m.s. with integration time `tau_s` (s) for samples at `fs_hz` (Hz).
    pub fn new(fs_hz: f64, tau_s: f64) -> Self {
        let n = ((tau_s * fs_hz).round() as usize).max(1);
        LinearRunningRms {
            squares: vec![0.0; n],
            pos: 0,
            sum: 0.0,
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
        self.sum += a2 - std::mem::replace(&mut self.squares[self.pos], a2);
        self.pos += 1;
        if self.pos == self.squares.len() {
            self.pos = 0;
            // Re-sum once per window so round-off cannot accumulate over hours of samples.
            self.sum = self.squares.iter().sum();
        }
        self.sum.max(0.0) / self.squares.len() as f64
    }
}

/// Exponential running mean square (ISO 8041 "exponential averaging"), exact for piecewise-constant input:
/// m_n = e^{−Δt/τ} m_{n−1} + (1 − e^{−Δt/τ}) a_n².
#[derive(Debug, Clone)]
pub struct ExponentialRunningRms {
    decay: f64,
    mean_square: f64,
}

impl ExponentialRunningRms {
    /// A running r.m.s. with time constant `tau_s` (s) for samples at `fs_hz` (Hz), starting from rest.
    pub fn new(fs_hz: f64, tau_s: f64) -> Self {
        ExponentialRunningRms {
            decay: (-1.0 / (fs_hz * tau_s)).exp(),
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
        self.mean_square = self.decay * self.mean_square + (1.0 - self.decay) * a2;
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
    max_linear_ms: f64,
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
            max_linear_ms: 0.0,
            max_exponential_ms: 0.0,
        }
    }

    /// Adds one weighted sample (m/s²).
    #[inline]
    pub fn push(&mut self, a: f64) {
        let a2 = a * a;
        self.samples += 1;
        self.sum_sq += a2;
        self.sum_4 += a2 * a2;
        self.peak = self.peak.max(a.abs());
        self.max_linear_ms = self.max_linear_ms.max(self.linear.push_square(a2));
        self.max_exponential_ms = self
            .max_exponential_ms
            .max(self.exponential.push_square(a2));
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
            mtvv: self.max_linear_ms.sqrt(),
            mtvv_exponential: self.max_exponential_ms.sqrt(),
            vdv: (self.sum_4 * self.dt_s).powf(0.25),
            evdv: EVDV_FACTOR * a_w * duration_s.powf(0.25),
            msdv: (self.sum_sq * self.dt_s).sqrt(),
        }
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
