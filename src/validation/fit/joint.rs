//! The joint fit: one body in several postures, fitted at once to weighted terms (curve datasets and
//! scalar targets, each of one posture), with parameters shared by every posture that has them and
//! parameters specific to one posture; held-out terms are evaluated before and after, never in the cost
//! (docs/fit.md, "Joint fits").
//!
//! A dataset term's residual is the relative r.m.s. of |magnitude| over the dataset's points inside the
//! model's 0.5–20 Hz band, √(mean(|H| − m)²)/√(mean m²) (`datasets::compare`), with the model scaled by
//! body_mass_kg / model mass when the sidecar states the subjects' mass (as `datasets::compare_mass_scaled`
//! does in validate). Its optional `range` term is the relative r.m.s. of the distance of |H| outside the
//! dataset's [lower, upper]: zero inside the range, growing smoothly (C¹) outside it. The FRF is computed
//! only at the frequencies the terms need (0.5 Hz for the normalisation, plus every data point in band),
//! not on a dense grid, so an evaluation costs a few dozen complex solves per posture.

use std::path::PathBuf;

use rayon::prelude::*;
use serde::Serialize;

use super::search::{self, start_points, IterationProgress, LogObjective};
use super::spec::{FitSpec, ParamSpec, SpecLine, TermSource, TermSpec};
use super::{fit_grid, EvaluationError, FitError, StartResult, Target, TargetKind};
use crate::analysis::{linearise, FrfPlan, Method};
use crate::mechanics::System;
use crate::model::error::name_list;
use crate::model::parameters::Parameter;
use crate::model::{InputId, LoadError, Model};
use crate::validation::datasets::{
    compare, is_mass_scalable, Dataset, ModelCurve, NORMALISATION_HZ,
};
use crate::validation::features::features_of;

/// The model's band for dataset terms (Hz), as the single-posture fit and validate use.
const BAND_HZ: (f64, f64) = (0.5, 20.0);

/// Cost of a parameter set one of whose postures cannot be evaluated (see [`super::FitProblem`]).
const FAILED_COST: f64 = 1e6;

/// A fitted parameter of the joint fit: its spec and, per posture that has it, the parameters it sets.
#[derive(Debug, Clone)]
pub struct JointParam {
    /// As the spec states it (paths, bounds, their source, the posture of a specific one).
    pub spec: ParamSpec,
    /// (posture index, the parameters of `spec.paths` in that posture).
    pub applies: Vec<(usize, Vec<Parameter>)>,
    /// The postures (indices) that take `spec.scale`'s factor.
    pub scaled: Vec<usize>,
}

impl JointParam {
    /// `a` or `a,b` (tied), as in the spec.
    pub fn label(&self) -> String {
        self.spec.paths.join(",")
    }

    /// The factor the fitted value is multiplied by in posture `p` (1 unless `spec.scale` names it).
    pub fn factor(&self, p: usize) -> f64 {
        match &self.spec.scale {
            Some(sc) if self.scaled.contains(&p) => sc.factor,
            _ => 1.0,
        }
    }

    /// ` (at the lower bound)` / ` (at the upper bound)` when `v` is within 1e-6 (relative) of one.
    pub fn at_bound(&self, v: f64) -> &'static str {
        if (v / self.spec.lo).ln().abs() < 1e-6 {
            " (at the lower bound)"
        } else if (v / self.spec.hi).ln().abs() < 1e-6 {
            " (at the upper bound)"
        } else {
            ""
        }
    }
}

/// What a term compares.
#[derive(Debug, Clone)]
pub enum TermKind {
    /// A curve dataset; `range` weighs the penalty on points outside its [lower, upper].
    Dataset {
        /// The dataset.
        dataset: Box<Dataset>,
        /// Weight of the range penalty (None: none).
        range: Option<f64>,
    },
    /// A scalar target (`am_static`, `am_peak_hz=F`, ...), residuals as in the single-posture fit.
    Target(Target),
}

/// A fitted or held-out term.
#[derive(Debug, Clone)]
pub struct Term {
    /// Index of its posture.
    pub posture: usize,
    /// What it compares.
    pub kind: TermKind,
    /// Weight.
    pub weight: f64,
    /// Where in the spec.
    pub at: SpecLine,
}

impl Term {
    /// `dataset:PATH` or the target's label, as the fitted posture's header writes it.
    pub fn label(&self) -> String {
        match &self.kind {
            TermKind::Dataset { dataset, .. } => format!("dataset:{}", dataset.path.display()),
            TermKind::Target(t) => t.label(),
        }
    }

    /// The dataset, for a dataset term.
    pub fn dataset(&self) -> Option<&Dataset> {
        match &self.kind {
            TermKind::Dataset { dataset, .. } => Some(dataset),
            TermKind::Target(_) => None,
        }
    }
}

/// A term's value at one parameter set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TermValue {
    /// Relative r.m.s. of |magnitude| (dataset terms; NaN for a target).
    pub relative_rms: f64,
    /// Relative r.m.s. of the distance outside [lower, upper] (datasets with a range).
    pub range_rms: Option<f64>,
    /// Share of the compared points inside [lower, upper] (datasets with a range).
    pub within_range: Option<f64>,
    /// Data points compared (datasets).
    pub points: usize,
    /// The residuals (a target's; a dataset's relative r.m.s., then its range r.m.s.).
    pub residuals: Vec<f64>,
    /// Its share of the cost: weight × Σ r² (the range residual weighted by `range`).
    pub cost: f64,
}

impl TermValue {
    /// The residuals, comma-separated, in scientific notation with `digits` decimals.
    pub fn residual_text(&self, digits: usize) -> String {
        let r: Vec<String> = self
            .residuals
            .iter()
            .map(|x| format!("{x:+.digits$e}"))
            .collect();
        r.join(", ")
    }

    /// `47 % -> 65 %`: the share of points inside the range before and after, for datasets with one.
    pub fn within_change(before: &TermValue, after: &TermValue) -> Option<String> {
        let (a, b) = (before.within_range?, after.within_range?);
        Some(format!("{:.0} % -> {:.0} %", 100.0 * a, 100.0 * b))
    }
}

/// Every term at one parameter set.
#[derive(Debug, Clone, Serialize)]
pub struct JointEvaluation {
    /// The fitted terms, in spec order.
    pub terms: Vec<TermValue>,
    /// The held-out terms, in spec order (empty when they were not evaluated).
    pub held_out: Vec<TermValue>,
    /// Σ of the fitted terms' costs (the held-out ones never count).
    pub cost: f64,
}

/// A term's value and where it goes: (held out?, index in its list, value).
type Placed = (bool, usize, TermValue);

/// What one posture's evaluation computes: the FRF frequencies and inputs, and whether the features.
#[derive(Debug, Clone, Default)]
struct Plan {
    grid: Vec<f64>,
    inputs: Vec<usize>,
    features: bool,
    one_dof: bool,
    /// A target needs the features' whole grid (a peak or the 1-DoF fit); `am_static` alone needs 0.5 Hz.
    whole_grid: bool,
}

/// A joint fit problem, loaded from a [`FitSpec`].
#[derive(Debug, Clone)]
pub struct JointProblem {
    /// The spec.
    pub spec: FitSpec,
    /// The postures as loaded, in spec order.
    pub models: Vec<Model>,
    /// The fitted parameters: shared first, then specific, in spec order.
    pub params: Vec<JointParam>,
    /// The terms in the cost.
    pub terms: Vec<Term>,
    /// The held-out terms.
    pub held_out: Vec<Term>,
    cost_plan: Vec<Plan>,
    report_plan: Vec<Plan>,
}

impl JointProblem {
    /// Loads the postures and datasets of `spec` and resolves its parameters; every error names the spec
    /// file and line of the entry at fault.
    pub fn from_spec(spec: FitSpec) -> Result<JointProblem, FitError> {
        let models = load_postures(&spec)?;
        let mut params = Vec::new();
        for p in &spec.shared {
            params.push(resolve_param(p, &models)?);
        }
        for p in &spec.specific {
            params.push(resolve_param(p, &models)?);
        }
        check_duplicates(&params, &models)?;
        let terms = resolve_terms(&spec.terms, &models)?;
        let held_out = resolve_terms(&spec.held_out, &models)?;
        let cost_plan = plans(&models, &terms, &[])?;
        let report_plan = plans(&models, &terms, &held_out)?;
        Ok(JointProblem {
            spec,
            models,
            params,
            terms,
            held_out,
            cost_plan,
            report_plan,
        })
    }

    /// The same problem on other postures of the same structure (the written, fitted ones).
    pub fn with_models(&self, models: Vec<Model>) -> JointProblem {
        JointProblem {
            models,
            ..self.clone()
        }
    }

    /// The posture names, in spec order.
    pub fn posture_names(&self) -> Vec<&str> {
        self.models.iter().map(|m| m.name.as_str()).collect()
    }

    /// The starting values: each parameter's first path in the first posture that has it.
    pub fn initial_values(&self) -> Vec<f64> {
        self.params
            .iter()
            .map(|p| {
                let (i, q) = &p.applies[0];
                q[0].get(&self.models[*i]) / p.factor(*i)
            })
            .collect()
    }

    /// The postures with `values` (SI, in `params` order).
    pub fn models_with(&self, values: &[f64]) -> Vec<Model> {
        let mut models = self.models.clone();
        for (p, v) in self.params.iter().zip(values) {
            for (i, qs) in &p.applies {
                for q in qs {
                    q.set(&mut models[*i], *v * p.factor(*i));
                }
            }
        }
        models
    }

    /// Every term (held out too) at `values`; errors name the posture that cannot be evaluated.
    pub fn evaluate(&self, values: &[f64]) -> Result<JointEvaluation, FitError> {
        self.evaluate_models(self.models_with(values), &self.report_plan, true)
    }

    /// The cost at `values`: the fitted terms only, on the frequencies they need.
    pub fn cost(&self, values: &[f64]) -> Result<f64, FitError> {
        Ok(self
            .evaluate_models(self.models_with(values), &self.cost_plan, false)?
            .cost)
    }

    /// Evaluates the postures in parallel (each one's FRF, then its terms).
    fn evaluate_models(
        &self,
        models: Vec<Model>,
        plan: &[Plan],
        with_held_out: bool,
    ) -> Result<JointEvaluation, FitError> {
        let per_posture: Vec<Result<Vec<Placed>, FitError>> = models
            .into_par_iter()
            .enumerate()
            .map(|(p, model)| {
                let name = model.name.clone();
                self.evaluate_posture(p, model, &plan[p], with_held_out)
                    .map_err(|source| FitError::Posture {
                        posture: name,
                        source,
                    })
            })
            .collect();
        let mut terms = vec![None; self.terms.len()];
        let mut held_out = vec![
            None;
            if with_held_out {
                self.held_out.len()
            } else {
                0
            }
        ];
        for r in per_posture {
            for (held, k, v) in r? {
                if held {
                    held_out[k] = Some(v);
                } else {
                    terms[k] = Some(v);
                }
            }
        }
        let terms: Vec<TermValue> = terms.into_iter().flatten().collect();
        let held_out: Vec<TermValue> = held_out.into_iter().flatten().collect();
        let cost = terms.iter().map(|t| t.cost).sum::<f64>();
        if !cost.is_finite() {
            return Err(FitError::Posture {
                posture: "(all)".into(),
                source: EvaluationError::Undefined,
            });
        }
        Ok(JointEvaluation {
            terms,
            held_out,
            cost,
        })
    }

    fn evaluate_posture(
        &self,
        p: usize,
        model: Model,
        plan: &Plan,
        with_held_out: bool,
    ) -> Result<Vec<Placed>, EvaluationError> {
        let used = |list: &[Term]| list.iter().any(|t| t.posture == p);
        if !(used(&self.terms) || with_held_out && used(&self.held_out)) {
            return Ok(Vec::new()); // a posture without terms here costs nothing to skip
        }
        let sys = System::new(model)?;
        let lin = linearise(&sys);
        // One plan serves the features' grid and the datasets' frequencies. At a few dozen frequencies a
        // complex solve each costs less than the modal decomposition (measured: the decomposition was half
        // of the fit's time), so only a posture that needs the whole features grid decomposes.
        let method = if plan.whole_grid {
            Method::Auto
        } else {
            Method::Direct
        };
        let modal = FrfPlan::new(&lin, method)?;
        let features = if plan.features {
            let seat = sys
                .model
                .find_input(&InputId::SEAT_Z)
                .ok_or(crate::validation::features::FeatureError::NoSeatInput)?;
            let mut grid = fit_grid();
            if !plan.whole_grid {
                grid.truncate(1); // the static apparent mass reads |AM| at the grid's first point
            }
            let frf = modal.evaluate(&sys.model, &lin, &grid, &[seat])?;
            Some(features_of(&sys.model, &lin, &frf, plan.one_dof)?)
        } else {
            None
        };
        let frf = if plan.inputs.is_empty() {
            None
        } else {
            Some(modal.evaluate(&sys.model, &lin, &plan.grid, &plan.inputs)?)
        };
        let mass = sys.model.total_mass();
        let mut out = Vec::new();
        let lists: [(bool, &[Term]); 2] = [
            (false, &self.terms),
            (true, if with_held_out { &self.held_out } else { &[] }),
        ];
        for (held, list) in lists {
            for (k, t) in list.iter().enumerate().filter(|(_, t)| t.posture == p) {
                let v = match &t.kind {
                    TermKind::Dataset { dataset, range } => {
                        let frf = frf.as_ref().ok_or(EvaluationError::NoDatasetFrf)?;
                        dataset_value(dataset, *range, t.weight, frf, mass)?
                    }
                    TermKind::Target(target) => {
                        let f = features.as_ref().ok_or(EvaluationError::Undefined)?;
                        let r = target.residuals(f, None)?;
                        TermValue {
                            relative_rms: f64::NAN,
                            range_rms: None,
                            within_range: None,
                            points: 0,
                            cost: t.weight * r.iter().map(|x| x * x).sum::<f64>(),
                            residuals: r,
                        }
                    }
                };
                out.push((held, k, v));
            }
        }
        Ok(out)
    }

    /// The log-space box of the parameters.
    pub(crate) fn log_box(&self) -> Vec<(f64, f64)> {
        self.params
            .iter()
            .map(|p| (p.spec.lo.ln(), p.spec.hi.ln()))
            .collect()
    }

    fn to_values(&self, x: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(x)
            .map(|(p, x)| x.exp().clamp(p.spec.lo, p.spec.hi))
            .collect()
    }

    /// For each posture, the postures that share at least one fitted parameter with it (itself included):
    /// the terms of those postures shaped its values.
    pub fn coupled_postures(&self, posture: usize) -> Vec<usize> {
        let mut out = vec![posture];
        for p in &self.params {
            if p.applies.iter().any(|(i, _)| *i == posture) {
                for (i, _) in &p.applies {
                    if !out.contains(i) {
                        out.push(*i);
                    }
                }
            }
        }
        out.sort_unstable();
        out
    }
}

impl LogObjective for JointProblem {
    fn log_cost(&self, x: &[f64]) -> f64 {
        let c = self.cost(&self.to_values(x)).unwrap_or(FAILED_COST);
        c + super::bounds::box_penalty(&self.log_box(), x)
    }
}

/// A dataset term's value: relative r.m.s. of |H| (mass-scaled when the sidecar states body_mass_kg)
/// over the data points in band, and the range penalty.
fn dataset_value(
    d: &Dataset,
    range: Option<f64>,
    weight: f64,
    frf: &crate::analysis::Frf,
    model_mass_kg: f64,
) -> Result<TermValue, EvaluationError> {
    let err = |source| EvaluationError::Dataset {
        path: d.path.clone(),
        source: Box::new(source),
    };
    let mut curve = ModelCurve::for_dataset(frf, d).map_err(err)?;
    if let Some(m) = d.body_mass_kg.filter(|_| is_mass_scalable(d)) {
        if model_mass_kg > 0.0 {
            curve = curve.scaled(m / model_mass_kg);
        }
    }
    let metrics = compare(d, &curve).map_err(err)?;
    let range_rms = d.range.as_ref().map(|r| {
        let (mut excess, mut data, mut n) = (0.0, 0.0, 0.0);
        for (i, f) in d.freqs.iter().enumerate() {
            if let Some(h) = curve.at(*f) {
                let h = h.norm();
                let e = (r.lower[i] - h).max(h - r.upper[i]).max(0.0);
                excess += e * e;
                data += d.magnitude[i] * d.magnitude[i];
                n += 1.0;
            }
        }
        (excess / n).sqrt() / (data / n).sqrt()
    });
    let rel = metrics.relative_rms_error;
    let mut residuals = vec![rel];
    let mut cost = weight * rel * rel;
    if let (Some(w), Some(r)) = (range, range_rms) {
        residuals.push(r);
        cost += w * r * r;
    }
    Ok(TermValue {
        relative_rms: rel,
        range_rms,
        within_range: metrics.within_range_fraction,
        points: metrics.points,
        residuals,
        cost,
    })
}

fn load_postures(spec: &FitSpec) -> Result<Vec<Model>, FitError> {
    let mut models: Vec<Model> = Vec::new();
    for (path, at) in &spec.postures {
        if !path.is_file() {
            return Err(at
                .error(
                    format!("posture file {} does not exist", path.display()),
                    "posture paths are relative to the spec file",
                )
                .into());
        }
        let m = Model::load(path)?;
        // The fitted postures are written as `<file stem><suffix>.yaml` into one folder.
        let stem = |m: &Model| m.posture_file.file_stem().map(|s| s.to_os_string());
        if models.iter().any(|o| stem(o) == stem(&m)) {
            return Err(at
                .error(
                    format!(
                        "two postures have the file name {}: their fitted files would collide in the output folder",
                        path.display()
                    ),
                    "give the posture files different names",
                )
                .into());
        }
        if models.iter().any(|o| o.name == m.name) {
            return Err(at
                .error(
                    format!("two postures are named `{}`", m.name),
                    "list each posture once; a variant needs its own `name:`",
                )
                .into());
        }
        models.push(m);
    }
    Ok(models)
}

fn posture_index(models: &[Model], name: &str, at: &SpecLine) -> Result<usize, LoadError> {
    models.iter().position(|m| m.name == name).ok_or_else(|| {
        at.error(
            format!("unknown posture `{name}`"),
            format!(
                "the spec's postures are {} (their `name:`)",
                name_list(models.iter().map(|m| m.name.as_str()))
            ),
        )
    })
}

/// The postures a parameter applies to: a specific one's posture, or every posture that has all its paths.
fn resolve_param(spec: &ParamSpec, models: &[Model]) -> Result<JointParam, FitError> {
    let at = &spec.at;
    let candidates: Vec<usize> = match &spec.posture {
        Some(name) => vec![posture_index(models, name, at)?],
        None => (0..models.len()).collect(),
    };
    let mut applies = Vec::new();
    let mut first_error = None;
    for i in candidates {
        let found: Vec<Result<Parameter, _>> = spec
            .paths
            .iter()
            .map(|p| Parameter::find(&models[i], p))
            .collect();
        let n_ok = found.iter().filter(|r| r.is_ok()).count();
        if n_ok == found.len() {
            applies.push((i, found.into_iter().flatten().collect::<Vec<_>>()));
        } else if n_ok > 0 || spec.posture.is_some() {
            // Part of a tie in one posture, or a specific parameter its posture lacks: an error.
            let e = found
                .into_iter()
                .find_map(Result::err)
                .map(|e| e.to_string());
            return Err(at
                .error(
                    format!(
                        "`{}` in posture `{}`: {}",
                        spec.paths.join(","),
                        models[i].name,
                        e.unwrap_or_default()
                    ),
                    "a tie's paths must all exist in each posture it applies to",
                )
                .into());
        } else if first_error.is_none() {
            first_error = found.into_iter().find_map(Result::err);
        }
    }
    if applies.is_empty() {
        return Err(at
            .error(
                format!(
                    "`{}` exists in none of the postures: {}",
                    spec.paths.join(","),
                    first_error.map(|e| e.to_string()).unwrap_or_default()
                ),
                "check the path's spelling (couplings are named by their `name:`)",
            )
            .into());
    }
    let first = &applies[0].1;
    super::bounds::check_tie(
        &first[0],
        &first[1..],
        &format!("`{}`", spec.paths.join(",")),
    )?;
    let scaled = scaled_postures(spec, &applies, models)?;
    Ok(JointParam {
        spec: spec.clone(),
        applies,
        scaled,
    })
}

/// The postures `spec.scale` names, each one the parameter applies to.
fn scaled_postures(
    spec: &ParamSpec,
    applies: &[(usize, Vec<Parameter>)],
    models: &[Model],
) -> Result<Vec<usize>, FitError> {
    let Some(sc) = &spec.scale else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for name in &sc.postures {
        let i = posture_index(models, name, &spec.at)?;
        if !applies.iter().any(|(j, _)| *j == i) {
            return Err(spec
                .at
                .error(
                    format!(
                        "`{}`: the scale names posture `{name}`, which has no such path",
                        spec.paths.join(",")
                    ),
                    "scale the postures the parameter applies to (the fit prints them)",
                )
                .into());
        }
        out.push(i);
    }
    Ok(out)
}

fn check_duplicates(params: &[JointParam], models: &[Model]) -> Result<(), FitError> {
    let mut seen: Vec<(usize, &str)> = Vec::new();
    for p in params {
        for (i, qs) in &p.applies {
            for q in qs {
                if seen.contains(&(*i, q.path.as_str())) {
                    return Err(p
                        .spec
                        .at
                        .error(
                            format!(
                                "`{}` of posture `{}` is fitted twice",
                                q.path, models[*i].name
                            ),
                            "a shared parameter already sets it in every posture that has it; list it once",
                        )
                        .into());
                }
                seen.push((*i, q.path.as_str()));
            }
        }
    }
    Ok(())
}

fn resolve_terms(specs: &[TermSpec], models: &[Model]) -> Result<Vec<Term>, FitError> {
    specs
        .iter()
        .map(|t| {
            let at = &t.at;
            let posture = posture_index(models, &t.posture, at)?;
            let kind = match &t.source {
                TermSource::Dataset { path, range } => {
                    let dataset = Dataset::load(path).map_err(|e| {
                        at.error(
                            format!("dataset {}: {e}", path.display()),
                            "dataset paths are relative to the spec file; each CSV needs its YAML sidecar",
                        )
                    })?;
                    if range.is_some_and(|w| w > 0.0) && dataset.range.is_none() {
                        return Err(at
                            .error(
                                format!("dataset {} has no lower/upper columns for `range`", path.display()),
                                "remove `range`, or use a dataset with `lower,upper` columns",
                            )
                            .into());
                    }
                    (
                        TermKind::Dataset {
                            dataset: Box::new(dataset),
                            range: *range,
                        },
                        1.0,
                    )
                }
                TermSource::Target(text) => {
                    let target = Target::parse(text).map_err(|e| at.error(e.to_string(), "see docs/fit.md, \"Targets\""))?;
                    if matches!(target.kind, TargetKind::Dataset(_)) {
                        return Err(at
                            .error(
                                format!("`target: {text}`: write a dataset as `dataset: PATH`"),
                                "{posture: NAME, dataset: curve.csv, weight: 1}",
                            )
                            .into());
                    }
                    // A `@W` in the target text multiplies the term's `weight`.
                    let w = target.weight;
                    (
                        TermKind::Target(Target {
                            weight: 1.0,
                            ..target
                        }),
                        w,
                    )
                }
            };
            let (kind, factor) = kind;
            Ok(Term {
                posture,
                kind,
                weight: t.weight * factor,
                at: at.clone(),
            })
        })
        .collect()
}

/// Per posture: the FRF frequencies its dataset terms need (0.5 Hz and every data point in band), their
/// inputs, and whether a scalar target needs the features.
fn plans(models: &[Model], terms: &[Term], held_out: &[Term]) -> Result<Vec<Plan>, FitError> {
    let mut plans = vec![Plan::default(); models.len()];
    for t in terms.iter().chain(held_out) {
        let plan = &mut plans[t.posture];
        match &t.kind {
            TermKind::Dataset { dataset, .. } => {
                let input = models[t.posture]
                    .find_input(&dataset.input)
                    .ok_or_else(|| {
                        t.at.error(
                        format!(
                            "dataset {}: posture `{}` has no input `{}`",
                            dataset.path.display(),
                            models[t.posture].name,
                            dataset.input
                        ),
                        "compare the dataset with a posture that has its input (sidecar `input:`)",
                    )
                    })?;
                if !plan.inputs.contains(&input) {
                    plan.inputs.push(input);
                }
                plan.grid.push(NORMALISATION_HZ);
                plan.grid.extend(
                    dataset
                        .freqs
                        .iter()
                        .filter(|f| (BAND_HZ.0..=BAND_HZ.1).contains(*f)),
                );
            }
            TermKind::Target(target) => {
                plan.features = true;
                plan.one_dof |= target.needs_1dof();
                plan.whole_grid |= target.needs_whole_grid();
            }
        }
    }
    for p in &mut plans {
        p.grid.sort_by(f64::total_cmp);
        p.grid.dedup();
    }
    Ok(plans)
}

/// How the joint fit went.
#[derive(Debug, Clone, Serialize)]
pub struct JointReport {
    /// The starting values (SI, in `params` order).
    pub initial: Vec<f64>,
    /// The fitted values (SI).
    pub values: Vec<f64>,
    /// Every term before the fit.
    pub before: JointEvaluation,
    /// Every term after the fit.
    pub after: JointEvaluation,
    /// Every start.
    pub starts: Vec<StartResult>,
    /// Index of the best start.
    pub best: usize,
    /// Cost evaluations (all starts).
    pub evaluations: usize,
    /// Nelder–Mead tolerance on the standard deviation of the simplex's costs.
    pub tolerance: f64,
    /// Wall-clock time (s).
    pub seconds: f64,
}

/// Iterations of the whole fit (starts × max_iters), the length of a progress bar.
pub fn total_iterations(problem: &JointProblem) -> u64 {
    problem.spec.starts as u64 * problem.spec.max_iters
}

/// Runs the joint multi-start fit (starts in parallel, postures in parallel within each cost);
/// `progress` receives Nelder–Mead iterations as they are done.
pub fn fit_joint(
    problem: &JointProblem,
    progress: Option<IterationProgress>,
) -> Result<JointReport, FitError> {
    let t0 = std::time::Instant::now();
    let initial = problem.initial_values();
    let before = problem.evaluate(&initial)?;
    let log_box = problem.log_box();
    let tolerance = 1e-12;
    let spec = &problem.spec;
    let points = start_points(&initial, &log_box, spec.starts, spec.seed);
    let results: Vec<Result<StartResult, FitError>> = points
        .par_iter()
        .map(|x0| {
            let s = search::run_start(
                problem,
                x0,
                &log_box,
                spec.max_iters,
                tolerance,
                progress.clone(),
            )?;
            Ok(StartResult {
                start: problem.to_values(x0),
                values: problem.to_values(&s.x),
                cost: s.cost,
                evaluations: s.evaluations,
            })
        })
        .collect();
    let starts: Vec<StartResult> = results.into_iter().collect::<Result<_, _>>()?;
    let best = search::best_start(&starts);
    let values = starts[best].values.clone();
    let after = problem.evaluate(&values)?;
    Ok(JointReport {
        initial,
        values,
        before,
        after,
        evaluations: starts.iter().map(|s| s.evaluations).sum(),
        starts,
        best,
        tolerance,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The datasets of the fitted terms that shaped posture `p`'s values: its own, and those of the postures
/// sharing a parameter with it. What its provenance names as `dataset:PATH`, so that `seatdyn validate`
/// marks those comparisons `fitted`; a held-out term on one of them is not independent evidence.
pub fn fitted_datasets_of(problem: &JointProblem, p: usize) -> Vec<PathBuf> {
    let coupled = problem.coupled_postures(p);
    let mut out: Vec<PathBuf> = Vec::new();
    for t in problem
        .terms
        .iter()
        .filter(|t| coupled.contains(&t.posture))
    {
        if let Some(d) = t.dataset().filter(|d| !out.contains(&d.path)) {
            out.push(d.path.clone());
        }
    }
    out
}

/// Whether held-out term `t` compares a dataset that [`fitted_datasets_of`] its posture: then it is no
/// independent evidence.
pub fn held_out_is_fitted(problem: &JointProblem, t: &Term) -> bool {
    t.dataset()
        .is_some_and(|d| fitted_datasets_of(problem, t.posture).contains(&d.path))
}
