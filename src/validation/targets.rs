//! The published biodynamic targets, read from `data/biodynamics/targets.yaml` (embedded at build time) into
//! typed values: every band, value and tolerance a check uses comes from that file, with its sources.
//!
//! The file is a list of entries with an `id`; the values are published (each entry lists its sources),
//! the `acceptance` tolerances and the `postures` of the comparisons across postures are ours (the file
//! says so). A check looks its target up by id ([`Targets::get`]); a missing or malformed entry is a bug
//! of the shipped file, found by the test that parses it.

use std::sync::OnceLock;

use serde::Deserialize;

/// The shipped target file's text.
pub const TARGETS_YAML: &str = include_str!("../../data/biodynamics/targets.yaml");

/// One entry of targets.yaml, as written there. Only the fields a check reads are typed; the rest
/// (quantity, condition, note, confidence) document the entry.
#[derive(Debug, Clone, Deserialize)]
pub struct TargetEntry {
    /// The check's id (`am_principal_resonance`, …).
    pub id: String,
    /// What was measured.
    pub quantity: String,
    /// A band the quantity lies in (Hz).
    #[serde(default)]
    pub band_hz: Option<[f64; 2]>,
    /// A single published value (Hz).
    #[serde(default)]
    pub value_hz: Option<f64>,
    /// A structured published value (the 1-DoF model's f0 and ζ), or a sentence.
    #[serde(default)]
    pub value: Option<serde_yaml::Value>,
    /// The two vibration magnitudes of a magnitude-dependence target (m/s² r.m.s.).
    #[serde(default)]
    pub magnitudes_rms: Option<[f64; 2]>,
    /// The resonance frequencies the source reports at those magnitudes (Hz).
    #[serde(default)]
    pub frequencies_hz: Option<[f64; 2]>,
    /// The postures a comparison across postures uses (ours).
    #[serde(default)]
    pub postures: Option<PosturePair>,
    /// The postures whose condition is the data's (ours): a single-posture check judges these and is
    /// informational on every other posture. Absent: it judges every posture (a law of mechanics).
    #[serde(default)]
    pub judged_on: Option<Vec<String>>,
    /// How close a model must come (ours).
    #[serde(default)]
    pub acceptance: Acceptance,
    /// Where the value comes from.
    #[serde(default)]
    pub sources: Vec<String>,
}

/// The two postures of a comparison: the one whose resonance should be higher, and the other.
#[derive(Debug, Clone, Deserialize)]
pub struct PosturePair {
    /// Posture name expected to resonate higher.
    pub higher: String,
    /// Posture name it is compared with.
    pub lower: String,
}

/// Tolerances of `seatdyn validate` (ours, not the sources').
#[derive(Debug, Clone, Default, Deserialize)]
pub struct Acceptance {
    /// |f0 − f0*| allowed for the 1-DoF fit (Hz).
    pub f0_tolerance_hz: Option<f64>,
    /// |ζ − ζ*| allowed for the 1-DoF fit.
    pub zeta_tolerance: Option<f64>,
    /// Largest r.m.s. of the 1-DoF fit's complex residual of the normalised apparent mass.
    pub max_fit_rms: Option<f64>,
    /// |measured − expected| / expected allowed.
    pub relative_tolerance: Option<f64>,
    /// Range of the resonance shift from the low to the high magnitude (Hz).
    pub shift_hz: Option<[f64; 2]>,
    /// Smallest allowed coherence of an H1 estimate over its band (ours).
    pub min_coherence: Option<f64>,
}

/// The Fairley & Griffin (1989) 1-DoF model of the normalised apparent mass, with the tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDofTarget {
    /// Natural frequency (Hz).
    pub f0_hz: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Tolerance on f0 (Hz, ours).
    pub f0_tolerance_hz: f64,
    /// Tolerance on ζ (ours).
    pub zeta_tolerance: f64,
    /// Largest fit r.m.s. for f0 and ζ to mean something (ours).
    pub max_fit_rms: f64,
}

/// The magnitude-softening target: resonances at two magnitudes and the accepted shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SofteningTarget {
    /// Low and high magnitude (m/s² r.m.s.).
    pub magnitudes_rms: [f64; 2],
    /// The source's resonances at those magnitudes (Hz).
    pub frequencies_hz: [f64; 2],
    /// Accepted shift, high minus low (Hz, ours).
    pub shift_hz: [f64; 2],
    /// Smallest coherence the estimates must keep over the band (ours), when stated.
    pub min_coherence: Option<f64>,
}

/// Every entry of targets.yaml.
#[derive(Debug, Clone)]
pub struct Targets {
    /// The entries, in file order.
    pub entries: Vec<TargetEntry>,
}

/// Why targets.yaml cannot be used.
#[derive(Debug, Clone, thiserror::Error)]
pub enum TargetError {
    /// The file does not parse.
    #[error("data/biodynamics/targets.yaml: {0}")]
    Parse(String),
    /// A check's entry or one of its fields is missing.
    #[error("data/biodynamics/targets.yaml: target `{id}` has no `{field}`")]
    Missing {
        /// Target id.
        id: String,
        /// Field.
        field: &'static str,
    },
}

impl Targets {
    /// Parses a targets file's text.
    pub fn parse(text: &str) -> Result<Targets, TargetError> {
        let entries = serde_yaml::from_str(text).map_err(|e| TargetError::Parse(e.to_string()))?;
        Ok(Targets { entries })
    }

    /// The shipped targets (parsed once).
    pub fn shipped() -> &'static Targets {
        static SHIPPED: OnceLock<Targets> = OnceLock::new();
        // The file is part of the binary; the test `shipped_targets_hold_every_check` parses it.
        SHIPPED
            .get_or_init(|| Targets::parse(TARGETS_YAML).expect("the embedded targets.yaml parses"))
    }

    /// The entry `id`.
    pub fn get(&self, id: &str) -> Result<&TargetEntry, TargetError> {
        self.entries
            .iter()
            .find(|e| e.id == id)
            .ok_or_else(|| TargetError::Missing {
                id: id.into(),
                field: "id",
            })
    }

    /// The band of entry `id` (Hz).
    pub fn band_hz(&self, id: &str) -> Result<[f64; 2], TargetError> {
        let e = self.get(id)?;
        e.band_hz.ok_or_else(|| missing(id, "band_hz"))
    }

    /// The 1-DoF target (`am_normalised_1dof`).
    pub fn one_dof(&self) -> Result<OneDofTarget, TargetError> {
        let id = "am_normalised_1dof";
        let e = self.get(id)?;
        let value = |k: &'static str| {
            e.value
                .as_ref()
                .and_then(|v| v.get(k))
                .and_then(serde_yaml::Value::as_f64)
                .ok_or_else(|| missing(id, k))
        };
        let a = &e.acceptance;
        Ok(OneDofTarget {
            f0_hz: value("natural_frequency_hz")?,
            zeta: value("damping_ratio")?,
            f0_tolerance_hz: a
                .f0_tolerance_hz
                .ok_or_else(|| missing(id, "f0_tolerance_hz"))?,
            zeta_tolerance: a
                .zeta_tolerance
                .ok_or_else(|| missing(id, "zeta_tolerance"))?,
            max_fit_rms: a.max_fit_rms.ok_or_else(|| missing(id, "max_fit_rms"))?,
        })
    }

    /// The relative tolerance of entry `id` (ours).
    pub fn relative_tolerance(&self, id: &str) -> Result<f64, TargetError> {
        let e = self.get(id)?;
        e.acceptance
            .relative_tolerance
            .ok_or_else(|| missing(id, "relative_tolerance"))
    }

    /// The postures of comparison `id` (ours).
    pub fn postures(&self, id: &str) -> Result<&PosturePair, TargetError> {
        self.get(id)?
            .postures
            .as_ref()
            .ok_or_else(|| missing(id, "postures"))
    }

    /// Whether a single-posture check `id` judges `posture` (its entry's `judged_on` names it, or has no
    /// list); an unknown id judges nothing.
    pub fn judges(&self, id: &str, posture: &str) -> bool {
        self.get(id).is_ok_and(|e| {
            e.judged_on
                .as_ref()
                .is_none_or(|p| p.iter().any(|n| n == posture))
        })
    }

    /// The magnitude-softening target (`magnitude_softening`).
    pub fn softening(&self) -> Result<SofteningTarget, TargetError> {
        let id = "magnitude_softening";
        let e = self.get(id)?;
        Ok(SofteningTarget {
            magnitudes_rms: e
                .magnitudes_rms
                .ok_or_else(|| missing(id, "magnitudes_rms"))?,
            frequencies_hz: e
                .frequencies_hz
                .ok_or_else(|| missing(id, "frequencies_hz"))?,
            shift_hz: e
                .acceptance
                .shift_hz
                .ok_or_else(|| missing(id, "shift_hz"))?,
            min_coherence: e.acceptance.min_coherence,
        })
    }
}

fn missing(id: &str, field: &'static str) -> TargetError {
    TargetError::Missing {
        id: id.into(),
        field,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_gives_every_typed_target() {
        let t = Targets::shipped();
        assert_eq!(t.band_hz("am_principal_resonance").unwrap(), [4.0, 6.0]);
        assert_eq!(t.one_dof().unwrap().f0_hz, 5.0);
        assert_eq!(t.one_dof().unwrap().zeta, 0.475);
        assert_eq!(t.softening().unwrap().magnitudes_rms, [0.25, 2.0]);
        assert!(t.relative_tolerance("static_apparent_mass").is_ok());
        assert!(t.postures("backrest_raises_resonance").is_ok());
        assert!(t.postures("backrest_angle_effect").is_ok());
        assert!(t.get("backrest_angle_effect").unwrap().value_hz.is_some());
        assert!(t.judges("am_normalised_1dof", "normal-no-backrest"));
        assert!(!t.judges("am_normalised_1dof", "normal-backrest-20"));
        assert!(t.judges("static_apparent_mass", "normal-backrest-20"));
    }

    #[test]
    fn a_missing_field_is_named() {
        let t = Targets::parse("- id: am_principal_resonance\n  quantity: q\n").unwrap();
        let e = t.band_hz("am_principal_resonance").unwrap_err().to_string();
        assert!(e.contains("`band_hz`"), "{e}");
        assert!(t
            .one_dof()
            .unwrap_err()
            .to_string()
            .contains("am_normalised_1dof"));
    }
}
