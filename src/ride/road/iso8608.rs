//! ISO 8608 road roughness: the one-sided displacement power spectral density of a road's longitudinal
//! profile, Gd(n) = Gd(n₀)·(n/n₀)^−w over the spatial frequency n (cycle/m), n₀ = 0.1 cycle/m, w = 2 by
//! default, and its eight classes A–H at their geometric means.
//!
//! **Normalisation.** seatdyn uses ISO 8608's spatial frequency n in cycle/m and the one-sided PSD
//! Gd(n) in m³ (m² per cycle/m), with ∫₀^∞ Gd(n) dn the profile's variance. Some papers (e.g. seed 002's road
//! table, class A 2–8 × 10⁻⁶, average 4) use the angular spatial frequency Ω = 2πn rad/m and
//! Φ(Ω) = Φ(Ω₀)(Ω/Ω₀)^−w with Ω₀ = 1 rad/m. The same variance in both gives Φ(Ω) = Gd(n)/(2π), so
//! Φ(Ω₀) = Gd(n₀)·(2πn₀)^w/(2π) = Gd(n₀)·(0.2π)^w/(2π): for w = 2, Φ(Ω₀) = 0.0628·Gd(n₀) and
//! Gd(n₀) = 15.9·Φ(Ω₀). ISO 8608's class A (Gd(n₀) = 16 × 10⁻⁶ m³) is Φ(Ω₀) = 1.0 × 10⁻⁶ m³, and a
//! quoted 2–8 × 10⁻⁶ (average 4) in Ω is ISO 8608's class B in n (32–128 × 10⁻⁶, mean 64).
//! [`Iso8608::from_angular`] converts.

/// ISO 8608's reference spatial frequency n₀ (cycle/m).
pub const N0: f64 = 0.1;
/// ISO 8608's default waviness (the exponent of the spectrum's slope).
pub const DEFAULT_WAVINESS: f64 = 2.0;
/// The default spatial band (cycle/m): ISO 8608's 0.011–2.83 cycle/m (wavelengths 91 m to 0.35 m).
pub const DEFAULT_BAND: (f64, f64) = (0.011, 2.83);
/// ISO 8608 classes A–H: Gd(n₀) at each class's geometric mean (m³); class k is 16·4^k × 10⁻⁶ m³.
pub const CLASSES: [(char, f64); 8] = [
    ('A', 16e-6),
    ('B', 64e-6),
    ('C', 256e-6),
    ('D', 1024e-6),
    ('E', 4096e-6),
    ('F', 16384e-6),
    ('G', 65536e-6),
    ('H', 262144e-6),
];

/// A road roughness spectrum in ISO 8608's form, limited to a spatial band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Iso8608 {
    /// The class letter, when the spectrum is one of ISO 8608's classes.
    pub class: Option<char>,
    /// Gd(n₀), m³ (m² per cycle/m) at n₀ = 0.1 cycle/m.
    pub gd_n0: f64,
    /// Waviness w (dimensionless).
    pub waviness: f64,
    /// Spatial band (cycle/m): the profile holds no roughness outside it.
    pub band: (f64, f64),
}

impl Iso8608 {
    /// ISO 8608 class `letter` (A–H, either case) at its geometric mean, w = 2, the default band.
    pub fn class(letter: char) -> Option<Iso8608> {
        let letter = letter.to_ascii_uppercase();
        CLASSES
            .iter()
            .find(|(c, _)| *c == letter)
            .map(|&(c, gd)| Iso8608 {
                class: Some(c),
                gd_n0: gd,
                waviness: DEFAULT_WAVINESS,
                band: DEFAULT_BAND,
            })
    }

    /// The spectrum whose angular form is Φ(Ω) = Φ(Ω₀)(Ω/Ω₀)^−w, Ω₀ = 1 rad/m (see the module's note).
    pub fn from_angular(phi_omega0: f64, waviness: f64) -> Iso8608 {
        Iso8608 {
            class: None,
            gd_n0: phi_omega0 * 2.0 * std::f64::consts::PI
                / (2.0 * std::f64::consts::PI * N0).powf(waviness),
            waviness,
            band: DEFAULT_BAND,
        }
    }

    /// Gd(n), m³: the one-sided displacement PSD at spatial frequency n (cycle/m), zero outside the band
    /// (its edges included to a relative 1e-12, so that f/v at an edge mapped to time and back counts).
    pub fn gd(&self, n: f64) -> f64 {
        const EDGE: f64 = 1e-12;
        if n < self.band.0 * (1.0 - EDGE) || n > self.band.1 * (1.0 + EDGE) {
            return 0.0;
        }
        self.gd_n0 * (n / N0).powf(-self.waviness)
    }

    /// The temporal one-sided PSD of the elevation under a wheel at `speed` m/s, m²/Hz: G(f) = Gd(f/v)/v.
    pub fn temporal(&self, f_hz: f64, speed: f64) -> f64 {
        self.gd(f_hz / speed) / speed
    }

    /// The class a Gd(n₀) falls in by ISO 8608's limits (geometric means ×/÷ 2).
    pub fn class_of(gd_n0: f64) -> char {
        CLASSES
            .iter()
            .find(|(_, gd)| gd_n0 <= 2.0 * gd)
            .map_or('H', |(c, _)| *c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_are_powers_of_four() {
        for (k, (_, gd)) in CLASSES.iter().enumerate() {
            assert!((gd / (16e-6 * 4f64.powi(k as i32)) - 1.0).abs() < 1e-12);
        }
        assert_eq!(Iso8608::class('c').unwrap().gd(0.1), 256e-6);
        assert_eq!(Iso8608::class_of(20e-6), 'A');
        assert_eq!(Iso8608::class_of(200e-6), 'C');
    }

    #[test]
    fn angular_form_has_the_same_variance() {
        // Φ(Ω₀) = 1e-6 m³ (w = 2) is ISO 8608 class A: Gd(n₀) = 15.9e-6 m³.
        let r = Iso8608::from_angular(1e-6, 2.0);
        assert!((r.gd_n0 / 15.915e-6 - 1.0).abs() < 1e-3, "{}", r.gd_n0);
        // Φ(Ω) dΩ = Gd(n) dn at Ω = 2πn.
        let n = 0.37;
        let phi = 1e-6 * (2.0 * std::f64::consts::PI * n).powi(-2);
        assert!((phi * 2.0 * std::f64::consts::PI / r.gd(n) - 1.0).abs() < 1e-12);
    }
}
