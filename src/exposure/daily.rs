//! Daily exposure: A(8), daily VDV, Directive 2002/44/EC action and limit values, and the ISO 2631-1 annex B
//! health guidance caution zone.

/// Reference duration of the daily exposure A(8), h.
pub const REFERENCE_DURATION_H: f64 = 8.0;
/// Directive 2002/44/EC, whole body: daily exposure action value A(8), m/s².
pub const ACTION_VALUE_A8: f64 = 0.5;
/// Directive 2002/44/EC, whole body: daily exposure limit value A(8), m/s².
pub const LIMIT_VALUE_A8: f64 = 1.15;
/// Directive 2002/44/EC, whole body: action value as a daily VDV, m/s^1.75.
pub const ACTION_VALUE_VDV: f64 = 9.1;
/// Directive 2002/44/EC, whole body: limit value as a daily VDV, m/s^1.75.
pub const LIMIT_VALUE_VDV: f64 = 21.0;
/// ISO 2631-1 annex B, eq. (B.1): the health guidance caution zone for 8 h, weighted r.m.s., m/s².
pub const CAUTION_ZONE_A8: (f64, f64) = (0.45, 0.9);
/// ISO 2631-1 annex B, eq. (B.2): the caution zone as a VDV, m/s^1.75.
pub const CAUTION_ZONE_VDV: (f64, f64) = (8.5, 17.0);

/// A daily exposure period (h) that is not a positive number of hours up to 24.
#[derive(Debug, Clone, thiserror::Error)]
#[error("--exposure-h {0}: a daily exposure period is a positive number of hours, at most 24")]
pub struct PeriodError(pub f64);

/// Refuses a daily exposure period (`--exposure-h`, `exposure_h=`) that is not in (0, 24] h.
pub fn check_exposure_h(h: f64) -> Result<(), PeriodError> {
    if h.is_finite() && h > 0.0 && h <= 24.0 {
        Ok(())
    } else {
        Err(PeriodError(h))
    }
}

/// One period of exposure: a (k-weighted) r.m.s. value and how long it lasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exposure {
    /// The largest k·a_w of the axes during this period, m/s².
    pub a_w: f64,
    /// Duration of the period, h.
    pub duration_h: f64,
}

/// Daily exposure A(8) = [1/T0 Σ a_i² T_i]^½ (m/s²), T0 = 8 h, over one or several exposure periods.
pub fn a8(exposures: &[Exposure]) -> f64 {
    (exposures
        .iter()
        .map(|e| e.a_w * e.a_w * e.duration_h)
        .sum::<f64>()
        / REFERENCE_DURATION_H)
        .sqrt()
}

/// The VDV of a measurement of `measured_s` seconds extrapolated to `exposure_h` hours of the same vibration,
/// VDV·(T_exp/T_meas)^¼ (m/s^1.75).
pub fn vdv_for_duration(vdv: f64, measured_s: f64, exposure_h: f64) -> f64 {
    vdv * (exposure_h * 3600.0 / measured_s).powf(0.25)
}

/// The daily VDV from the VDVs of several periods, [Σ VDV_i⁴]^¼ (m/s^1.75).
pub fn daily_vdv(period_vdvs: &[f64]) -> f64 {
    period_vdvs
        .iter()
        .map(|v| v.powi(4))
        .sum::<f64>()
        .powf(0.25)
}

/// Where a daily exposure lies against ISO 2631-1 annex B's health guidance caution zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HealthGuidance {
    /// Below the zone: health effects have not been clearly documented.
    BelowCautionZone,
    /// In the zone: caution with respect to potential health risks.
    InCautionZone,
    /// Above the zone: health risks are likely.
    AboveCautionZone,
}

impl HealthGuidance {
    /// The guidance in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            HealthGuidance::BelowCautionZone => "below the ISO 2631-1 health guidance caution zone",
            HealthGuidance::InCautionZone => "in the ISO 2631-1 health guidance caution zone",
            HealthGuidance::AboveCautionZone => "above the ISO 2631-1 health guidance caution zone",
        }
    }

    /// The guidance for a daily exposure A(8) (m/s²): the zone of eq. (B.1) scaled to 8 h.
    pub fn from_a8(a8: f64) -> Self {
        if a8 < CAUTION_ZONE_A8.0 {
            HealthGuidance::BelowCautionZone
        } else if a8 <= CAUTION_ZONE_A8.1 {
            HealthGuidance::InCautionZone
        } else {
            HealthGuidance::AboveCautionZone
        }
    }
}

/// The daily assessment of a record: A(8), daily VDV and how they compare with the Directive and ISO 2631-1.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DailyAssessment {
    /// Total exposure per day, h.
    pub exposure_h: f64,
    /// Daily exposure A(8) from the largest k·a_w, m/s².
    pub a8: f64,
    /// Daily VDV from the largest k·VDV, extrapolated to the exposure, m/s^1.75.
    pub vdv: f64,
    /// A(8) > 0.5 m/s² or daily VDV > 9.1 m/s^1.75 (Directive 2002/44/EC).
    pub action_value_exceeded: bool,
    /// A(8) > 1.15 m/s² or daily VDV > 21 m/s^1.75 (Directive 2002/44/EC).
    pub limit_value_exceeded: bool,
    /// A(8) against the ISO 2631-1 annex B caution zone.
    pub health_guidance: HealthGuidance,
}

impl DailyAssessment {
    /// The assessment of `periods_h` (h) of exposure to vibration whose largest k·a_w is `a_w` (m/s²) and largest
    /// k·VDV is `vdv` (m/s^1.75), both measured over `measured_s` seconds.
    pub fn new(a_w: f64, vdv: f64, measured_s: f64, periods_h: &[f64]) -> Self {
        let exposures: Vec<Exposure> = periods_h
            .iter()
            .map(|&duration_h| Exposure { a_w, duration_h })
            .collect();
        let a8 = a8(&exposures);
        let vdvs: Vec<f64> = periods_h
            .iter()
            .map(|&h| vdv_for_duration(vdv, measured_s, h))
            .collect();
        let vdv = daily_vdv(&vdvs);
        DailyAssessment {
            exposure_h: periods_h.iter().sum(),
            a8,
            vdv,
            action_value_exceeded: a8 > ACTION_VALUE_A8 || vdv > ACTION_VALUE_VDV,
            limit_value_exceeded: a8 > LIMIT_VALUE_A8 || vdv > LIMIT_VALUE_VDV,
            health_guidance: HealthGuidance::from_a8(a8),
        }
    }
}
