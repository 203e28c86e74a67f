//! Combining axes (vector sum with ISO 2631-1 multiplying factors) and the annex C comfort reactions.

/// ISO 2631-1 7.2.3 (health, seated): multiplying factors on the seat surface for x, y, z.
pub const HEALTH_FACTORS_SEAT: [f64; 3] = [1.4, 1.4, 1.0];
/// ISO 2631-1 8.2.2 (comfort): seat surface x, y, z.
pub const COMFORT_FACTORS_SEAT: [f64; 3] = [1.0, 1.0, 1.0];
/// ISO 2631-1 8.2.2 (comfort): seat back x (Wc), y (Wd), z (Wd).
pub const COMFORT_FACTORS_BACKREST: [f64; 3] = [0.8, 0.5, 0.4];
/// ISO 2631-1 8.2.2 (comfort): feet x, y, z (Wk).
pub const COMFORT_FACTORS_FEET: [f64; 3] = [0.25, 0.25, 0.4];
/// ISO 2631-1 8.2.2 (comfort): rotation on the seat, roll, pitch, yaw (We), m/s² per rad/s².
pub const COMFORT_FACTORS_ROTATION: [f64; 3] = [0.63, 0.4, 0.2];

/// Vibration total value of weighted r.m.s. accelerations, a_v = [Σ (k_i a_wi)²]^½ (m/s²), from pairs
/// (k, a_w) with k the ISO 2631-1 multiplying factor and a_w in m/s².
pub fn vector_sum_rms(terms: &[(f64, f64)]) -> f64 {
    terms
        .iter()
        .map(|(k, a)| (k * a).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Vibration total value of VDVs, VDV_v = [Σ (k_i VDV_i)⁴]^¼ (m/s^1.75), from pairs (k, VDV).
pub fn vector_sum_vdv(terms: &[(f64, f64)]) -> f64 {
    terms
        .iter()
        .map(|(k, v)| (k * v).powi(4))
        .sum::<f64>()
        .powf(0.25)
}

/// The likely reactions to a vibration total value in public transport (ISO 2631-1 annex C.2.3). The ranges
/// overlap as the standard prints them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ComfortReaction {
    /// a_v < 0.315 m/s².
    NotUncomfortable,
    /// 0.315 to 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 to 1 m/s².
    FairlyUncomfortable,
    /// 0.8 to 1.6 m/s².
    Uncomfortable,
    /// 1.25 to 2.5 m/s².
    VeryUncomfortable,
    /// a_v > 2 m/s².
    ExtremelyUncomfortable,
}

/// Each reaction with its range (lower, upper) of a_v in m/s², as ISO 2631-1 annex C prints them.
pub const COMFORT_RANGES: [(ComfortReaction, f64, f64); 6] = [
    (ComfortReaction::NotUncomfortable, 0.0, 0.315),
    (ComfortReaction::ALittleUncomfortable, 0.315, 0.63),
    (ComfortReaction::FairlyUncomfortable, 0.5, 1.0),
    (ComfortReaction::Uncomfortable, 0.8, 1.6),
    (ComfortReaction::VeryUncomfortable, 1.25, 2.5),
    (ComfortReaction::ExtremelyUncomfortable, 2.0, f64::INFINITY),
];

impl ComfortReaction {
    /// The reaction as ISO 2631-1 words it.
    pub fn label(self) -> &'static str {
        match self {
            ComfortReaction::NotUncomfortable => "not uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a little uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

/// Every reaction whose range contains `a_v` (m/s²); one or two, since the ranges overlap.
pub fn comfort_reactions(a_v: f64) -> Vec<ComfortReaction> {
    COMFORT_RANGES
        .iter()
        .filter(|(_, lo, hi)| {
            if *lo == 0.0 {
                a_v < *hi
            } else {
                a_v >= *lo && a_v <= *hi
            }
        })
        .map(|(r, _, _)| *r)
        .collect()
}

/// The reactions as one phrase, e.g. "fairly uncomfortable / uncomfortable" where the ranges overlap.
pub fn comfort_label(a_v: f64) -> String {
    comfort_reactions(a_v)
        .iter()
        .map(|r| r.label())
        .collect::<Vec<_>>()
        .join(" / ")
}
