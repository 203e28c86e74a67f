//! Random roads: a seeded, reproducible profile with an ISO 8608 spectrum.
//!
//! **Method: a sum of harmonics with deterministic amplitudes and random phases** (Shinozuka's spectral
//! representation), z(s) = Σₖ Aₖ sin(2πnₖs + φₖ) over every nₖ = kΔn in the band, Δn = 1/L,
//! Aₖ = √(2 Gd(nₖ) Δn), φₖ uniform from a seeded generator. Chosen over filtered white noise because
//! (1) the spectrum is exactly Gd at every harmonic, with no filter approximation of the n^−w slope;
//! (2) the profile is periodic over L, so a ride of exactly L = v·T has a mean square that is the spectral
//! sum with **no statistical error** for a linear vehicle (the time domain then checks the stepper, not
//! luck), and any length is a whole number of periods; (3) z′ and z″ are exact sums too, which the tyre
//! and the stepper need. It is tabulated by inverse FFT and interpolated by quintic Hermite polynomials
//! (the excitation room's random table, shared with the laboratory random excitation).

use crate::excitation::random::RandomTable;
use crate::ride::road::iso8608::Iso8608;

/// A random road: its spectrum, seed and the tabulated periodic profile.
#[derive(Debug, Clone)]
pub struct RandomRoad {
    /// The spectrum it samples.
    pub spectrum: Iso8608,
    /// The seed of the phases.
    pub seed: u64,
    table: RandomTable,
}

impl RandomRoad {
    /// A profile of period close to `length` m (exactly `length` unless that needs more than 2²¹ nodes,
    /// 74 km at 2.83 cycle/m); None when no harmonic falls in the band.
    pub fn new(spectrum: Iso8608, seed: u64, length: f64) -> Option<RandomRoad> {
        let (lo, hi) = spectrum.band;
        // The table samples D″ = Σ aₖ sin(θ + φₖ) and integrates D = −Σ aₖ/ωₖ² sin: with aₖ = Aₖωₖ² the
        // elevation is z = −D, a sum of the same harmonics with phases φₖ + π.
        let amp = |n: f64, dn: f64| {
            let w = 2.0 * std::f64::consts::PI * n;
            (2.0 * spectrum.gd(n) * dn).sqrt() * w * w
        };
        let table = RandomTable::shaped(lo, hi, seed, length, &amp)?;
        Some(RandomRoad {
            spectrum,
            seed,
            table,
        })
    }

    /// The profile's period L (m).
    pub fn length(&self) -> f64 {
        self.table.period
    }

    /// The spacing of the harmonics Δn = 1/L (cycle/m).
    pub fn resolution(&self) -> f64 {
        1.0 / self.table.period
    }

    /// (z, z′, z″) at distance s (m, m/m, 1/m); periodic in L.
    pub fn at(&self, s: f64) -> [f64; 3] {
        let [d, d1, d2] = self.table.at(s);
        [-d, -d1, -d2]
    }
}
