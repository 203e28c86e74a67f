//! The fit's targets: what each compares, its residuals and its command-line form.

use super::{usage, EvaluationError, FitError};
use crate::analysis::Frf;
use crate::validation::datasets::{compare, Dataset, ModelCurve};
use crate::validation::features::Features;
use crate::validation::targets::Targets;

/// What a target compares.
#[derive(Debug, Clone)]
pub enum TargetKind {
    /// The 1-DoF fit of the normalised AM against (f0, ζ): residuals (f0 − f0*)/f0* and (ζ − ζ*)/ζ*.
    /// The suspended share m1/(m0 + m1) is a free nuisance parameter of the 1-DoF fit (the source does
    /// not give it), so only f0 and ζ are compared, as targets.yaml says.
    AmNormalised1Dof {
        /// Target natural frequency (Hz); Fairley & Griffin (1989), targets.yaml: 5.0.
        f0_hz: f64,
        /// Target damping ratio; Fairley & Griffin (1989), targets.yaml: 0.475.
        zeta: f64,
    },
    /// AM peak frequency: (f − f*)/f*.
    AmPeakHz(f64),
    /// STHT peak frequency: (f − f*)/f*.
    SthtPeakHz(f64),
    /// |AM(0.5 Hz)| against the static seat-pan load / g: (|AM| − m_s)/m_s.
    AmStatic,
    /// A curve dataset (src/validation/datasets.rs): its relative r.m.s. magnitude error
    /// √(mean(|H| − m)²)/√(mean m²) over the data points inside 0.5–20 Hz (datasets::compare).
    Dataset(Box<Dataset>),
}

/// A target with its weight.
#[derive(Debug, Clone)]
pub struct Target {
    /// What it compares.
    pub kind: TargetKind,
    /// Weight of its squared residuals in the cost.
    pub weight: f64,
}

/// The Fairley & Griffin (1989) 1-DoF target of targets.yaml: (f0, ζ).
fn default_one_dof() -> Result<(f64, f64), FitError> {
    let t = Targets::shipped().one_dof().map_err(|e| {
        usage(
            e.to_string(),
            "the shipped targets.yaml is damaged: reinstall",
        )
    })?;
    Ok((t.f0_hz, t.zeta))
}

fn target_hint() -> String {
    let (f0, zeta) = default_one_dof().unwrap_or((f64::NAN, f64::NAN));
    format!(
        "targets: am_normalised_1dof[=F0:ZETA] (default {f0:?}:{zeta:?}, targets.yaml), am_peak_hz=F, \
         stht_peak_hz=F, am_static, dataset:PATH.csv (a curve with its YAML sidecar, docs/validation.md), \
         each with an optional weight @W (e.g. `am_peak_hz=5.0@2`)"
    )
}

impl Target {
    /// Parses `NAME[=VALUE][@WEIGHT]`.
    pub fn parse<'a>(text: &'a str) -> Result<Target, FitError> {
        let bad = |what: String| usage(format!("--target `{text}`: {what}"), target_hint());
        // A dataset path may contain `@`: only a final `@<number>` is a weight there.
        let split = text
            .rsplit_once('@')
            .filter(|(b, w)| !b.starts_with("dataset:") || w.trim().parse::<f64>().is_ok());
        let (body, weight) = match split {
            Some((b, w)) => (
                b,
                w.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|w| w.is_finite() && *w > 0.0)
                    .ok_or_else(|| bad(format!("weight `{w}` is not a positive number")))?,
            ),
            None => (text, 1.0),
        };
        let (name, value) = match body.split_once('=') {
            Some((n, v)) => (n.trim(), Some(v.trim())),
            None => (body.trim(), None),
        };
        let num = |v: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| bad(format!("`{v}` is not a positive number")))
        };
        let need = |v: Option<&'a str>| v.ok_or_else(|| bad(format!("`{name}` needs a value")));
        let kind = match name {
            "am_normalised_1dof" => match value {
                None => {
                    let (f0_hz, zeta) = default_one_dof()?;
                    TargetKind::AmNormalised1Dof { f0_hz, zeta }
                }
                Some(v) => {
                    let (f, z) = v
                        .split_once(':')
                        .ok_or_else(|| bad("write the value as F0:ZETA".into()))?;
                    TargetKind::AmNormalised1Dof {
                        f0_hz: num(f)?,
                        zeta: num(z)?,
                    }
                }
            },
            "am_peak_hz" => TargetKind::AmPeakHz(num(need(value)?)?),
            "stht_peak_hz" => TargetKind::SthtPeakHz(num(need(value)?)?),
            "am_static" if value.is_none() => TargetKind::AmStatic,
            n if n.starts_with("dataset:") && value.is_none() => {
                TargetKind::Dataset(Box::new(Dataset::load(&n["dataset:".len()..])?))
            }
            _ => return Err(bad(format!("unknown target `{name}`"))),
        };
        Ok(Target { kind, weight })
    }

    /// The target as it is written on the command line.
    pub fn label(&self) -> String {
        let v = match &self.kind {
            TargetKind::AmNormalised1Dof { f0_hz, zeta } => {
                format!("am_normalised_1dof={f0_hz}:{zeta}")
            }
            TargetKind::AmPeakHz(f) => format!("am_peak_hz={f}"),
            TargetKind::SthtPeakHz(f) => format!("stht_peak_hz={f}"),
            TargetKind::AmStatic => "am_static".to_string(),
            TargetKind::Dataset(d) => format!("dataset:{}", d.path.display()),
        };
        if self.weight == 1.0 {
            v
        } else {
            format!("{v}@{}", self.weight)
        }
    }

    pub(super) fn needs_1dof(&self) -> bool {
        matches!(self.kind, TargetKind::AmNormalised1Dof { .. })
    }

    /// Whether its features need the whole fit grid (a peak, the 1-DoF fit); `am_static` reads only
    /// the grid's first point, 0.5 Hz.
    pub(super) fn needs_whole_grid(&self) -> bool {
        !matches!(self.kind, TargetKind::AmStatic)
    }

    /// Its residuals (dimensionless, relative to the target) for the features `f` and, for a dataset,
    /// the model's FRF `frf` (which must hold the dataset's input).
    pub fn residuals(&self, f: &Features, frf: Option<&Frf>) -> Result<Vec<f64>, EvaluationError> {
        Ok(match &self.kind {
            &TargetKind::AmNormalised1Dof { f0_hz, zeta } => {
                vec![(f.f0_hz - f0_hz) / f0_hz, (f.zeta - zeta) / zeta]
            }
            &TargetKind::AmPeakHz(t) => vec![(f.am_peak_hz - t) / t],
            &TargetKind::SthtPeakHz(t) => vec![(f.stht_peak_hz - t) / t],
            TargetKind::AmStatic => vec![(f.am_low_kg - f.am_static_kg) / f.am_static_kg],
            TargetKind::Dataset(d) => {
                let frf = frf.ok_or(EvaluationError::NoDatasetFrf)?;
                let dataset = |source| EvaluationError::Dataset {
                    path: d.path.clone(),
                    source: Box::new(source),
                };
                let curve = ModelCurve::for_dataset(frf, d).map_err(dataset)?;
                let m = compare(d, &curve).map_err(dataset)?;
                vec![m.relative_rms_error]
            }
        })
    }
}
