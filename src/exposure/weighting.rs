//! The ISO 2631-1 / ISO 8041 frequency weightings and their analytic transfer functions.
//!
//! A weighting is a product of up to four second-order stages in s (band-limiting high and low pass, a–v
//! transition, upward step), with the parameters of ISO 2631-1:1997 table 3 (Wb from ISO 8041), shipped in
//! `data/iso8041/parameters.csv` and embedded in the library.

use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;

use nalgebra::Complex;

use super::sections::AnalogSection;
use crate::model::csv_rows::CsvRows;

/// The weighting parameters as shipped (ISO 2631-1 table 3, ISO 8041), embedded so the binary is self-contained.
const PARAMETERS_CSV: &str = include_str!("../../data/iso8041/parameters.csv");

/// Quality factor of the band-limiting high- and low-pass stages (Butterworth), Q1 = Q2 = 1/√2 (ISO 2631-1).
pub const BAND_LIMIT_Q: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A frequency weighting of ISO 2631-1 / ISO 8041. Input and output are the same physical quantity (m/s² for
/// translational, rad/s² for rotational acceleration); the weighting is a dimensionless gain |W(f)| and a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Weighting {
    /// z-axis seat surface, feet, standing, recumbent (except head): vertical vibration for health and comfort.
    Wk,
    /// x- and y-axis seat surface, seat back y and z: horizontal vibration.
    Wd,
    /// x-axis seat back.
    Wc,
    /// Rotational vibration (roll, pitch, yaw) on the seat surface, rad/s².
    We,
    /// Vertical vibration under the head of a recumbent person.
    Wj,
    /// Vertical vibration for motion sickness (0.1–0.5 Hz), used with the MSDV.
    Wf,
    /// Vertical vibration, railway and BS 6841 practice (ISO 2631-4, ISO 8041).
    Wb,
}

impl Weighting {
    /// The lowest sampling rate (Hz) a record judged with this weighting needs: twice the upper end of
    /// its frequency range (ISO 2631-1: 0.5–80 Hz for Wk, Wd, Wc, We, Wj; ISO 2631-4 / ISO 8041 for Wb;
    /// 0.1–0.5 Hz for Wf), so that the whole range is below the Nyquist frequency. For Wf that would be
    /// 1 Hz, where its band-limiting low pass (0.63 Hz) is above Nyquist; it takes [`WF_MIN_RATE_HZ`],
    /// the rate where its digital filter is as accurate as the others' at 160 Hz (docs/iso2631.md).
    pub fn min_sampling_rate_hz(self) -> f64 {
        match self {
            Weighting::Wf => WF_MIN_RATE_HZ,
            _ => MIN_SAMPLING_RATE_HZ,
        }
    }
}

/// The lowest sampling rate of the 0.5–80 Hz weightings (Hz): twice their 80 Hz upper limit (each
/// weighting's own: [`Weighting::min_sampling_rate_hz`]).
pub const MIN_SAMPLING_RATE_HZ: f64 = 160.0;

/// The lowest sampling rate of Wf (Hz): see [`Weighting::min_sampling_rate_hz`].
pub const WF_MIN_RATE_HZ: f64 = 5.0;

/// Every weighting, in the order of ISO 2631-1 table 3 (then Wb).
pub const ALL_WEIGHTINGS: [Weighting; 7] = [
    Weighting::Wk,
    Weighting::Wd,
    Weighting::Wc,
    Weighting::We,
    Weighting::Wj,
    Weighting::Wf,
    Weighting::Wb,
];

/// The corner frequencies (Hz), quality factors and gain of one weighting. An absent stage has an infinite
/// corner frequency (`inf` in the table) and a NaN quality factor.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightingParameters {
    /// Band-limiting high-pass corner f1, Hz.
    pub f1_hz: f64,
    /// Band-limiting low-pass corner f2, Hz.
    pub f2_hz: f64,
    /// a–v transition numerator corner f3, Hz (infinite: no zero).
    pub f3_hz: f64,
    /// a–v transition denominator corner f4, Hz (infinite: no transition stage).
    pub f4_hz: f64,
    /// Quality factor Q4 of the a–v transition.
    pub q4: f64,
    /// Upward-step numerator corner f5, Hz (infinite: no step stage).
    pub f5_hz: f64,
    /// Quality factor Q5 of the upward-step numerator.
    pub q5: f64,
    /// Upward-step denominator corner f6, Hz.
    pub f6_hz: f64,
    /// Quality factor Q6 of the upward-step denominator.
    pub q6: f64,
    /// Overall gain K (dimensionless).
    pub k: f64,
    /// Where the standard applies this weighting.
    pub usage: String,
}

impl Weighting {
    /// The name as ISO 2631-1 prints it ("Wk", ...).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wj => "Wj",
            Weighting::Wf => "Wf",
            Weighting::Wb => "Wb",
        }
    }

    /// The weighting's parameters from the embedded ISO table.
    pub fn parameters(self) -> &'static WeightingParameters {
        let table = PARAMETER_TABLE.get_or_init(parse_parameter_table);
        &table[ALL_WEIGHTINGS
            .iter()
            .position(|w| *w == self)
            .expect("every weighting is in ALL_WEIGHTINGS")]
    }

    /// The analytic transfer function as a cascade of second-order sections in s (rad/s), whose product is
    /// H(s) = Hh·Hl·Ht·Hs. The overall gain K is folded into the a–v transition stage (or a constant section).
    pub fn analog_sections(self) -> Vec<AnalogSection> {
        let p = self.parameters();
        let w = |f_hz: f64| 2.0 * std::f64::consts::PI * f_hz;
        let mut sections = Vec::with_capacity(4);
        if p.f1_hz.is_finite() {
            let w1 = w(p.f1_hz);
            // Hh = s² / (s² + ω1 s / Q1 + ω1²)
            sections.push(AnalogSection::new(
                [0.0, 0.0, 1.0],
                [w1 * w1, w1 / BAND_LIMIT_Q, 1.0],
            ));
        }
        if p.f2_hz.is_finite() {
            let w2 = w(p.f2_hz);
            // Hl = 1 / (1 + s / (Q2 ω2) + s² / ω2²)
            sections.push(AnalogSection::new(
                [1.0, 0.0, 0.0],
                [1.0, 1.0 / (BAND_LIMIT_Q * w2), 1.0 / (w2 * w2)],
            ));
        }
        if p.f4_hz.is_finite() {
            let (w3, w4) = (w(p.f3_hz), w(p.f4_hz));
            let zero = if w3.is_finite() { p.k / w3 } else { 0.0 };
            sections.push(AnalogSection::new(
                [p.k, zero, 0.0],
                [1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4)],
            ));
        } else if p.k != 1.0 {
            sections.push(AnalogSection::new([p.k, 0.0, 0.0], [1.0, 0.0, 0.0]));
        }
        if p.f5_hz.is_finite() {
            let (w5, w6) = (w(p.f5_hz), w(p.f6_hz));
            let g = (w5 / w6).powi(2);
            sections.push(AnalogSection::new(
                [g, g / (p.q5 * w5), g / (w5 * w5)],
                [1.0, 1.0 / (p.q6 * w6), 1.0 / (w6 * w6)],
            ));
        }
        sections
    }

    /// The analytic frequency response W(j2πf) at `f_hz` (Hz): dimensionless gain, phase in radians (the
    /// principal value; ISO 8041's printed phases may differ by a multiple of 360°).
    pub fn response(self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f_hz);
        self.analog_sections()
            .iter()
            .map(|sec| sec.eval(s))
            .product()
    }

    /// |W(f)| at `f_hz` (Hz), dimensionless.
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A weighting name that is not one of ISO 2631-1's.
#[derive(Debug, Clone, thiserror::Error)]
#[error("unknown frequency weighting `{0}`\n  hint: use one of Wk, Wd, Wc, We, Wj, Wf, Wb (ISO 2631-1 / ISO 8041)")]
pub struct UnknownWeighting(pub String);

impl FromStr for Weighting {
    type Err = UnknownWeighting;

    /// Parses "Wk", "wk" or "k" (case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        let t = t.strip_prefix('w').unwrap_or(&t);
        ALL_WEIGHTINGS
            .iter()
            .copied()
            .find(|w| w.name()[1..].eq_ignore_ascii_case(t))
            .ok_or_else(|| UnknownWeighting(s.to_string()))
    }
}

static PARAMETER_TABLE: OnceLock<Vec<WeightingParameters>> = OnceLock::new();

/// Parses the embedded table. It ships with the crate and is checked by tests, so a malformed table is a
/// build defect, not a user error.
fn parse_parameter_table() -> Vec<WeightingParameters> {
    let mut rows = CsvRows::new(PARAMETERS_CSV.as_bytes(), 1 << 14)
        .expect("parameters.csv reads")
        .expect("parameters.csv has a header");
    let header = rows.columns().to_vec();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .expect("parameters.csv column")
    };
    let number = |cell: &str| match cell {
        "" => f64::NAN,
        "inf" => f64::INFINITY,
        v => v.parse().expect("parameters.csv holds numbers"),
    };
    let mut table: Vec<(String, WeightingParameters)> = Vec::new();
    while let Some(row) = rows.next().expect("parameters.csv reads") {
        let get = |name: &str| number(row.cell(col(name)));
        let params = WeightingParameters {
            f1_hz: get("f1_hz"),
            f2_hz: get("f2_hz"),
            f3_hz: get("f3_hz"),
            f4_hz: get("f4_hz"),
            q4: get("Q4"),
            f5_hz: get("f5_hz"),
            q5: get("Q5"),
            f6_hz: get("f6_hz"),
            q6: get("Q6"),
            k: get("K"),
            usage: row.cell(col("use")).to_string(),
        };
        table.push((row.cell(col("weighting")).to_string(), params));
    }
    ALL_WEIGHTINGS
        .iter()
        .map(|w| {
            table
                .iter()
                .find(|(name, _)| name == w.name())
                .map(|(_, p)| p.clone())
                .expect("every weighting in table")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for w in ALL_WEIGHTINGS {
            assert_eq!(w.name().parse::<Weighting>().unwrap(), w);
        }
        assert!("Wz".parse::<Weighting>().is_err());
    }

    #[test]
    fn wk_is_band_limited_with_a_gain_near_one_in_its_passband() {
        // Wk peaks at about 1.05 near 6 Hz and falls off below 0.4 Hz and above 100 Hz.
        assert!((Weighting::Wk.magnitude(6.3) - 1.054).abs() < 1e-3);
        assert!(Weighting::Wk.magnitude(0.01) < 1e-3);
        assert!(Weighting::Wk.magnitude(2000.0) < 1e-4);
    }
}
