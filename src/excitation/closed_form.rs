//! Signals with closed forms: sine, sweep, pulse.

use crate::excitation::taper::Taper;
use std::f64::consts::PI;

/// A sine: D = −A/ω² sin(ωt + φ), tapered in.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sine {
    pub amplitude: f64,
    pub omega: f64,
    pub phase: f64,
    pub taper: Taper,
}

impl Sine {
    pub fn at(&self, t: f64) -> [f64; 3] {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let (a, w) = (self.amplitude, self.omega);
        self.taper.apply(t, [-a / (w * w) * s, -a / w * c, a * s])
    }
}

/// Frequency law of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepLaw {
    /// f(t) = f0 (f1/f0)^(t/T): equal time per octave.
    Log,
    /// f(t) = f0 + (f1 − f0) t/T.
    Lin,
}

/// A sweep: D = −A/ω² sin φ + 3Aω'/ω⁴ cos φ (ω = φ' the instantaneous angular frequency), tapered in and
/// out; zero after the duration. The cosine term cancels the first-order (phase) error of the plain
/// −A/ω² sin φ, so D'' = A sin φ up to terms of order ε² (ε = ω'/ω²).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sweep {
    pub amplitude: f64,
    pub f0: f64,
    pub f1: f64,
    pub duration: f64,
    pub law: SweepLaw,
    pub taper: Taper,
}

impl Sweep {
    /// φ(t), ω(t) = φ', ω', ω'', ω'''.
    pub fn phase(&self, t: f64) -> [f64; 5] {
        let (f0, f1, tt) = (self.f0, self.f1, self.duration);
        let k = (f1 / f0).ln() / tt;
        if self.law == SweepLaw::Lin || k.abs() < 1e-12 {
            let c = (f1 - f0) / tt;
            let w = 2.0 * PI * (f0 + c * t);
            [
                2.0 * PI * (f0 * t + 0.5 * c * t * t),
                w,
                2.0 * PI * c,
                0.0,
                0.0,
            ]
        } else {
            let w = 2.0 * PI * f0 * (k * t).exp();
            [
                2.0 * PI * f0 * (k * t).exp_m1() / k,
                w,
                k * w,
                k * k * w,
                k * k * k * w,
            ]
        }
    }

    pub fn at(&self, t: f64) -> [f64; 3] {
        if t >= self.duration {
            return [0.0; 3];
        }
        let [phi, w, w1, w2, w3] = self.phase(t);
        let a = self.amplitude;
        let (iw, iw2) = (1.0 / w, 1.0 / (w * w));
        let iw4 = iw2 * iw2;
        // Sine envelope g = −A/ω² and cosine envelope c = 3Aω'/ω⁴, with their derivatives.
        let g = -a * iw2;
        let g1 = 2.0 * a * w1 * iw2 * iw;
        let g2 = 2.0 * a * (w2 * iw2 * iw - 3.0 * w1 * w1 * iw4);
        let c = 3.0 * a * w1 * iw4;
        let c1 = 3.0 * a * (w2 * iw4 - 4.0 * w1 * w1 * iw4 * iw);
        let c2 = 3.0 * a * (w3 * iw4 - 12.0 * w1 * w2 * iw4 * iw + 20.0 * w1 * w1 * w1 * iw4 * iw2);
        let (s, co) = phi.sin_cos();
        let raw = [
            g * s + c * co,
            (g1 - c * w) * s + (g * w + c1) * co,
            (g2 - 2.0 * c1 * w - c * w1 - g * w * w) * s
                + (2.0 * g1 * w + g * w1 + c2 - c * w * w) * co,
        ];
        self.taper.apply(t, raw)
    }
}

/// Pulse shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulseShape {
    /// Half-sine acceleration; leaves the velocity change 2·peak·duration/π.
    HalfSine,
    /// Displacement peak·T²/(4π²)·sin⁴(πτ/T): returns to rest, |a| ≤ peak.
    Bump,
}

/// A shock pulse starting at `start`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Pulse {
    pub peak: f64,
    pub duration: f64,
    pub start: f64,
    pub shape: PulseShape,
}

impl Pulse {
    pub fn at(&self, t: f64) -> [f64; 3] {
        let tau = t - self.start;
        if tau <= 0.0 {
            return [0.0; 3];
        }
        let (p, tt) = (self.peak, self.duration);
        let om = PI / tt;
        match self.shape {
            PulseShape::HalfSine => {
                if tau >= tt {
                    let dv = 2.0 * p / om;
                    [p * tt / om + dv * (tau - tt), dv, 0.0]
                } else {
                    let (s, c) = (om * tau).sin_cos();
                    [p / om * (tau - s / om), p / om * (1.0 - c), p * s]
                }
            }
            PulseShape::Bump => {
                if tau >= tt {
                    return [0.0; 3];
                }
                let (s, c) = (om * tau).sin_cos();
                let s2 = s * s;
                [
                    p / (4.0 * om * om) * s2 * s2,
                    p / om * s2 * s * c,
                    p * s2 * (3.0 * c * c - s2),
                ]
            }
        }
    }
}
