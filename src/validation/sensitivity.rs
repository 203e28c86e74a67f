//! Monte Carlo sensitivity of the validation checks: `seatdyn validate --variants N --vary PARAM=±PCT`.
//!
//! Each variant scales every varied parameter by an independent factor `1 + u·PCT/100`, `u` uniform on
//! [−1, 1]. The factor depends only on (seed, variant index, parameter path), through a counter-based
//! generator, so a variant is the same whichever shard computes it and whichever postures are in the run,
//! and one parameter path gets the same factor in every posture of a variant (one person in several
//! postures). Variants run in parallel (rayon); results come back in variant order.

use std::collections::HashMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::checks::{cross_posture_checks, posture_checks, posture_response_of, CheckResult};
use crate::analysis::Linearised;
use crate::batch::{Plan, Shard, Vary};
use crate::mechanics::System;
use crate::model::parameters::{self, Parameter};
use crate::model::{InputId, Model, QuantityId};

/// Why a batch cannot be set up.
#[derive(Debug, Clone, thiserror::Error)]
pub enum VaryError {
    /// A plain `--vary` path that a posture lacks.
    #[error("{posture}: {source}")]
    Parameter {
        /// The posture.
        posture: String,
        /// The error, with the valid paths (boxed: it is large and rare).
        source: Box<parameters::ParameterError>,
    },
    /// A `--vary` pattern that matches no parameter of any posture, or has more than one `*`.
    #[error("--vary `{pattern}` matches no parameter of {postures}\n  hint: one `*` globs a run of characters; the parameters are: {valid}")]
    NoMatch {
        /// The pattern.
        pattern: String,
        /// The postures, comma-separated.
        postures: String,
        /// The valid paths of the first posture, comma-separated.
        valid: String,
    },
}

/// Refuses a `--vary` that would vary nothing: a pattern matching no parameter of any posture (a glob
/// too), or one with more than one `*`.
pub fn check_matches(models: &[Model], vary: &[Vary]) -> Result<(), VaryError> {
    for v in vary {
        let matches = |m: &Model| parameters::list(m).iter().any(|p| glob(&v.path, &p.path));
        if v.path.matches('*').count() > 1 || !models.iter().any(matches) {
            let valid = models.first().map(parameters::list).unwrap_or_default();
            return Err(VaryError::NoMatch {
                pattern: v.path.clone(),
                postures: models
                    .iter()
                    .map(|m| m.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                valid: valid
                    .iter()
                    .map(|p| p.path.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    }
    Ok(())
}

/// The resolved parameters of one posture: (parameter, nominal value, relative half-width).
pub fn resolve(model: &Model, vary: &[Vary]) -> Result<Vec<(Parameter, f64, f64)>, VaryError> {
    let all = parameters::list(model);
    let mut out: Vec<(Parameter, f64, f64)> = Vec::new();
    for v in vary {
        let hits: Vec<&Parameter> = all.iter().filter(|p| glob(&v.path, &p.path)).collect();
        if hits.is_empty() && !v.path.contains('*') {
            // A plain path must exist in every posture; `find` gives the error with the valid paths.
            Parameter::find(model, &v.path).map_err(|source| VaryError::Parameter {
                posture: model.name.clone(),
                source: Box::new(source),
            })?;
        }
        for p in hits {
            // A later request for the same parameter replaces an earlier one (glob, then a specific path).
            out.retain(|(q, _, _)| q.path != p.path);
            out.push((p.clone(), p.get(model), v.pct / 100.0));
        }
    }
    Ok(out)
}

/// `pattern` with at most one `*` matching any run of characters.
fn glob(pattern: &str, s: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == s,
        Some((a, b)) => s.len() >= a.len() + b.len() && s.starts_with(a) && s.ends_with(b),
    }
}

/// SplitMix64 finaliser: a counter-based generator (the same input always gives the same output).
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a of a parameter path, so its stream does not depend on its position in any list.
fn path_hash(path: &str) -> u64 {
    path.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The factor `1 + u·half_width` of `path` in variant `variant`, u uniform on [−1, 1].
pub fn factor(seed: u64, variant: usize, path: &str, half_width: f64) -> f64 {
    let r = mix(mix(seed ^ path_hash(path)) ^ variant as u64);
    let u = (r >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
    1.0 + (2.0 * u - 1.0) * half_width
}

/// One variant's outcome: its parameter values (path, value) per posture and its check results.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VariantResult {
    /// Variant index in the study.
    pub variant: usize,
    /// (posture, parameter path, value).
    pub parameters: Vec<(String, String, f64)>,
    /// The checks of this variant (posture `*` for checks across postures).
    pub checks: Vec<CheckResult>,
    /// Why the variant could not be evaluated (no equilibrium), if so.
    pub error: Option<String>,
}

/// The checks a batch judges each variant by, given its postures.
pub type BatchCheck<'a> = dyn Fn(&[&Linearised]) -> Vec<CheckResult> + Sync + 'a;

/// Evaluates the checks of `check` for every variant of `shard`, in parallel.
pub fn run(
    models: &[Model],
    plan: &Plan,
    shard: Shard,
    check: &BatchCheck<'_>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<VariantResult>, VaryError> {
    check_matches(models, &plan.vary)?;
    let resolved = models
        .iter()
        .map(|m| resolve(m, &plan.vary))
        .collect::<Result<Vec<_>, _>>()?;
    let indices: Vec<usize> = shard.indices(plan.variants).collect();
    Ok(indices
        .par_iter()
        .map(|&i| {
            let r = one_variant(models, &resolved, plan.seed, i, check);
            progress();
            r
        })
        .collect())
}

fn one_variant(
    models: &[Model],
    resolved: &[Vec<(Parameter, f64, f64)>],
    seed: u64,
    variant: usize,
    check: &BatchCheck<'_>,
) -> VariantResult {
    let mut parameters = Vec::new();
    let mut systems = Vec::with_capacity(models.len());
    let mut error = None;
    for (model, params) in models.iter().zip(resolved) {
        let mut m = model.clone();
        for (p, nominal, w) in params {
            let v = nominal * factor(seed, variant, &p.path, *w);
            p.set(&mut m, v);
            parameters.push((model.name.clone(), p.path.clone(), v));
        }
        match System::new(m) {
            // A variant that grows away from its equilibrium has no FRF to judge: it is reported as not
            // evaluated, as one without an equilibrium is.
            Ok(s) => match Linearised::new(s) {
                Ok(l) => systems.push(l),
                Err(e) => {
                    error = Some(format!(
                        "{}: statically unstable (e-folding time {:.3} s)",
                        model.name,
                        1.0 / e.growth_rate
                    ));
                    break;
                }
            },
            Err(e) => {
                error = Some(format!("{}: no equilibrium: {e}", model.name));
                break;
            }
        }
    }
    let checks = if error.is_none() {
        check(&systems.iter().collect::<Vec<_>>())
    } else {
        Vec::new()
    };
    VariantResult {
        variant,
        parameters,
        checks,
        error,
    }
}

/// One check of one variant, flattened (what the variants CSV holds, one row each).
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// Variant index.
    pub variant: usize,
    /// Posture (`*` across postures).
    pub posture: String,
    /// Check id.
    pub id: String,
    /// Measured value (NaN when not applicable or not computed).
    pub measured: f64,
    /// Whether the check applied.
    pub applicable: bool,
    /// Whether it passed.
    pub passed: bool,
}

/// One parameter value of one variant in one posture.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterRow {
    /// Variant index.
    pub variant: usize,
    /// Posture.
    pub posture: String,
    /// Parameter path.
    pub path: String,
    /// Value (SI).
    pub value: f64,
}

/// Flattens results into rows (a variant without equilibrium gives one row with id `equilibrium`, not
/// passed, so it is counted and never silently dropped).
pub fn rows(results: &[VariantResult]) -> (Vec<CheckRow>, Vec<ParameterRow>) {
    let mut checks = Vec::new();
    let mut params = Vec::new();
    for r in results {
        for (posture, path, value) in &r.parameters {
            params.push(ParameterRow {
                variant: r.variant,
                posture: posture.clone(),
                path: path.clone(),
                value: *value,
            });
        }
        if r.error.is_some() {
            checks.push(CheckRow {
                variant: r.variant,
                posture: "*".into(),
                id: "equilibrium".into(),
                measured: f64::NAN,
                applicable: true,
                passed: false,
            });
        }
        for c in &r.checks {
            checks.push(CheckRow {
                variant: r.variant,
                posture: c.posture.clone(),
                id: c.id.clone(),
                measured: c.measured,
                applicable: c.applicable,
                passed: c.passed,
            });
        }
    }
    (checks, params)
}

/// Distribution of one check over the variants.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Check id.
    pub id: String,
    /// Posture (`*` across postures).
    pub posture: String,
    /// Variants where the check applied.
    pub n: usize,
    /// Share of those that passed.
    pub pass_rate: f64,
    /// Mean of the finite measured values.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// 5th percentile (linear interpolation between order statistics).
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Pearson correlation of the measured value with each varied parameter of the posture (every
    /// varied path for checks across postures): which parameters the check depends on.
    pub correlations: Vec<(String, f64)>,
}

/// Per-check distributions (in the order the checks first appear), the checks in parallel: for a
/// 10 000-variant study this ran on one core after the variants, a tenth of the batch's wall time.
pub fn summarise(checks: &[CheckRow], params: &[ParameterRow]) -> Vec<Summary> {
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for c in checks {
        if !keys.contains(&(c.id.as_str(), c.posture.as_str())) {
            keys.push((c.id.as_str(), c.posture.as_str()));
        }
    }
    let mut postures: Vec<&str> = keys.iter().map(|k| k.1).collect();
    postures.sort_unstable();
    postures.dedup();
    let tables: HashMap<&str, Table> = postures
        .par_iter()
        .map(|&posture| (posture, Table::new(params, posture)))
        .collect();
    keys.par_iter()
        .map(|&(id, posture)| summary_of(checks, &tables[posture], id, posture))
        .collect()
}

/// The varied parameters of one posture (every path once for `*`: its factor is the same in every
/// posture), one dense row of values per variant.
struct Table<'a> {
    paths: Vec<&'a str>,
    rows: HashMap<usize, Vec<f64>>,
}

impl<'a> Table<'a> {
    fn new(params: &'a [ParameterRow], posture: &str) -> Self {
        let mine = || {
            params
                .iter()
                .filter(move |p| posture == "*" || p.posture == posture)
        };
        let mut paths: Vec<&str> = Vec::new();
        for p in mine() {
            if !paths.contains(&p.path.as_str()) {
                paths.push(&p.path);
            }
        }
        let mut rows: HashMap<usize, Vec<f64>> = HashMap::new();
        for p in mine() {
            let row = rows
                .entry(p.variant)
                .or_insert_with(|| vec![f64::NAN; paths.len()]);
            let k = paths.iter().position(|q| *q == p.path).unwrap_or(0);
            if row[k].is_nan() {
                row[k] = p.value;
            }
        }
        Table { paths, rows }
    }
}

fn summary_of(checks: &[CheckRow], table: &Table, id: &str, posture: &str) -> Summary {
    let rows: Vec<&CheckRow> = checks
        .iter()
        .filter(|c| c.id == id && c.posture == posture && c.applicable)
        .collect();
    let mut sorted: Vec<f64> = rows
        .iter()
        .map(|r| r.measured)
        .filter(|v| v.is_finite())
        .collect();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let mean = sorted.iter().sum::<f64>() / n.max(1) as f64;
    let var = sorted.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
    let correlations = table
        .paths
        .iter()
        .enumerate()
        .map(|(k, path)| {
            let pairs: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.measured.is_finite())
                .filter_map(|r| {
                    let v = table.rows.get(&r.variant)?[k];
                    v.is_finite().then_some((v, r.measured))
                })
                .collect();
            (path.to_string(), pearson(&pairs))
        })
        .collect();
    Summary {
        id: id.to_string(),
        posture: posture.to_string(),
        n: rows.len(),
        pass_rate: rows.iter().filter(|r| r.passed).count() as f64 / rows.len().max(1) as f64,
        mean: if n > 0 { mean } else { f64::NAN },
        std: if n > 1 { var.sqrt() } else { f64::NAN },
        p05: percentile(&sorted, 0.05),
        p50: percentile(&sorted, 0.50),
        p95: percentile(&sorted, 0.95),
        correlations,
    }
}

/// Percentile `p` of ascending `sorted` by linear interpolation (NaN when empty).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let x = p * (n - 1) as f64;
            let i = (x.floor() as usize).min(n - 2);
            sorted[i] + (x - i as f64) * (sorted[i + 1] - sorted[i])
        }
    }
}

/// Pearson correlation (NaN when either side is constant or there are fewer than 3 pairs).
pub fn pearson(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    if pairs.len() < 3 {
        return f64::NAN;
    }
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (sxy, sxx, syy) = pairs.iter().fold((0.0, 0.0, 0.0), |a, p| {
        let (dx, dy) = (p.0 - mx, p.1 - my);
        (a.0 + dx * dy, a.1 + dx * dx, a.2 + dy * dy)
    });
    if sxx <= 0.0 || syy <= 0.0 {
        return f64::NAN;
    }
    sxy / (sxx * syy).sqrt()
}

/// The batch grid: 300 frequencies, log-spaced from 0.5 to 20 Hz (1.2 % steps, so a peak near 5 Hz is
/// located to about ±0.03 Hz). It starts at 0.5 Hz because the static-mass check and the normalisation
/// read the first point.
pub fn batch_grid() -> Vec<f64> {
    let n = 300;
    (0..n)
        .map(|i| 0.5 * (20.0f64 / 0.5).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// `model` with only the sensors [`batch_checks`] read (T_head_z's). A sensor is an output point and
/// changes no dynamics; each one left out is three rows fewer in every variant's linearisation and FRF (the
/// occupant's nine sensors were two thirds of the modal product's columns). A model with actuators keeps
/// every sensor: its controllers read them by index.
pub fn batch_model(model: &Model) -> Model {
    let mut m = model.clone();
    if m.actuators.is_empty() {
        m.sensors.retain(|s| s.name == QuantityId::T_HEAD_Z.at);
    }
    m
}

/// The checks of `seatdyn validate` on `freqs` (input `seat:z` only): what each variant is judged by.
pub fn batch_checks(systems: &[&Linearised], freqs: &[f64]) -> Vec<CheckResult> {
    let mut out: Vec<CheckResult> = systems
        .iter()
        .flat_map(|l| {
            // Only `seat:z` (the checks' input): a posture without it gets the checks' own "no input" rows.
            let inputs: Vec<usize> = l
                .sys
                .model
                .find_input(&InputId::SEAT_Z)
                .into_iter()
                .collect();
            posture_checks(&posture_response_of(
                &l.sys,
                &l.lin,
                l.plan.as_ref(),
                freqs,
                &inputs,
            ))
        })
        .collect();
    let cross = cross_posture_checks(&out);
    out.extend(cross);
    out
}
