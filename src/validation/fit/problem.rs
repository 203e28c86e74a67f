//! One fit: a posture, its parameters with bounds, the targets; the cost of a parameter set, and what a
//! fit reports.

use crate::analysis::{frequency_response, linearise, Frf, Method};
use crate::mechanics::System;
use crate::model::parameters::Parameter;
use crate::model::Model;
use crate::validation::features::{features, Features};

use super::bounds::Bounded;
use super::error::{usage, EvaluationError, FitError};
use super::objective::{Target, TargetKind};

/// The most starts of one fit (each is a whole Nelder–Mead search; the starts are held in memory).
pub const MAX_STARTS: usize = 10_000;

/// The fit's frequency grid: 0.5 to 20 Hz in 0.1 Hz steps. It starts at 0.5 Hz because the 1-DoF
/// normalisation is at 0.5 Hz; it is 10 times coarser than validation's 0.01 Hz grid (the peaks are
/// interpolated, and the 1-DoF fit's f0 and ζ move by < 0.1 % between the two grids on the example).
pub fn fit_grid() -> Vec<f64> {
    (0..=195).map(|i| 0.5 + 0.1 * i as f64).collect()
}

/// A fit problem: a model, the parameters to fit and the targets.
#[derive(Debug, Clone)]
pub struct FitProblem {
    /// The posture as loaded.
    pub model: Model,
    /// Parameters and bounds.
    pub params: Vec<Bounded>,
    /// Targets.
    pub targets: Vec<Target>,
    /// Frequency grid (Hz, from 0.5 Hz).
    pub grid: Vec<f64>,
}

/// The model evaluated at one parameter set.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Features (f0, ζ included).
    pub features: Features,
    /// Residuals per target.
    pub residuals: Vec<Vec<f64>>,
    /// Σ w·r².
    pub cost: f64,
}

/// Cost of a parameter set whose model has no equilibrium or FRF: far above any real cost, finite so the
/// simplex can move away from it.
const FAILED_COST: f64 = 1e6;

impl FitProblem {
    /// A problem; errors when there is nothing to fit or a parameter is listed twice.
    pub fn new(model: Model, params: Vec<Bounded>, targets: Vec<Target>) -> Result<Self, FitError> {
        if params.is_empty() || targets.is_empty() {
            return Err(usage(
                "fit needs at least one --param and one --target",
                "e.g. `--param couplings.ischial.normal.stiffness=1e4:2e5 --target am_peak_hz=5.0`",
            ));
        }
        for (i, p) in params.iter().enumerate() {
            let earlier: Vec<&Parameter> = params[..i].iter().flat_map(Bounded::all).collect();
            let mut seen = earlier.clone();
            if let Some(q) = p.all().find(|q| {
                let dup = seen.contains(q);
                seen.push(q);
                dup
            }) {
                return Err(usage(
                    format!("parameter `{}` is listed twice", q.path),
                    "give each --param once",
                ));
            }
        }
        Ok(FitProblem {
            model,
            params,
            targets,
            grid: fit_grid(),
        })
    }

    /// The model with `values` (SI, in `params` order).
    pub fn model_with(&self, values: &[f64]) -> Model {
        let mut m = self.model.clone();
        for (p, v) in self.params.iter().zip(values) {
            for q in p.all() {
                q.set(&mut m, *v);
            }
        }
        m
    }

    /// Features, residuals and cost of the model at `values`.
    pub fn evaluate(&self, values: &[f64]) -> Result<Evaluation, EvaluationError> {
        self.evaluate_model(self.model_with(values), true)
    }

    fn evaluate_model(
        &self,
        model: Model,
        all_features: bool,
    ) -> Result<Evaluation, EvaluationError> {
        let sys = System::new(model)?;
        let with_1dof = all_features || self.targets.iter().any(Target::needs_1dof);
        let features = features(&sys, &self.grid, with_1dof)?;
        let frf = self.dataset_frf(&sys)?;
        let residuals = self
            .targets
            .iter()
            .map(|t| t.residuals(&features, frf.as_ref()))
            .collect::<Result<Vec<_>, _>>()?;
        let cost = self
            .targets
            .iter()
            .zip(&residuals)
            .map(|(t, r)| t.weight * r.iter().map(|x| x * x).sum::<f64>())
            .sum::<f64>();
        if !cost.is_finite() {
            return Err(EvaluationError::Undefined);
        }
        Ok(Evaluation {
            features,
            residuals,
            cost,
        })
    }

    /// The FRF for the inputs of the dataset targets, on the fit grid (None without dataset targets).
    fn dataset_frf(&self, sys: &System) -> Result<Option<Frf>, EvaluationError> {
        let mut inputs = Vec::new();
        for t in &self.targets {
            if let TargetKind::Dataset(d) = &t.kind {
                let i = sys.model.find_input(&d.input).ok_or_else(|| {
                    EvaluationError::NoDatasetInput {
                        path: d.path.clone(),
                        input: d.input.to_string(),
                    }
                })?;
                if !inputs.contains(&i) {
                    inputs.push(i);
                }
            }
        }
        if inputs.is_empty() {
            return Ok(None);
        }
        let lin = linearise(sys);
        Ok(Some(frequency_response(
            &sys.model,
            &lin,
            &self.grid,
            &inputs,
            Method::Auto,
        )?))
    }

    /// The current values of the parameters in the model.
    pub fn initial_values(&self) -> Vec<f64> {
        self.params
            .iter()
            .map(|p| p.parameter.get(&self.model))
            .collect()
    }

    pub(crate) fn to_values(&self, x: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(x)
            .map(|(p, x)| x.exp().clamp(p.lo, p.hi))
            .collect()
    }

    /// The optimizer's cost at log-parameters `x`: outside the bounds the model is evaluated at the
    /// nearest bound and a quadratic penalty in the log distance pushes the simplex back in.
    pub(crate) fn log_cost(&self, x: &[f64]) -> f64 {
        let log_box: Vec<(f64, f64)> = self.params.iter().map(|p| (p.lo.ln(), p.hi.ln())).collect();
        let c = self
            .evaluate_model(self.model_with(&self.to_values(x)), false)
            .map_or(FAILED_COST, |e| e.cost);
        c + super::bounds::box_penalty(&log_box, x)
    }
}

/// How the fit searches.
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Number of starts (≥ 1); start 0 is the posture's own values (clamped into the bounds).
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Nelder–Mead iterations per start.
    pub max_iters: u64,
    /// Nelder–Mead stops when the standard deviation of the simplex's costs falls below this.
    pub tolerance: f64,
    /// A new `name:` for the fitted posture (None keeps the input's), so that it can be validated
    /// beside the posture it came from.
    pub name: Option<String>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            starts: 4,
            seed: 1,
            max_iters: 400,
            tolerance: 1e-12,
            name: None,
        }
    }
}

/// One start of the multi-start search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StartResult {
    /// Starting values (SI).
    pub start: Vec<f64>,
    /// Values it converged to (SI).
    pub values: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Model evaluations it took.
    pub evaluations: usize,
}

/// The outcome of a fit.
#[derive(Debug, Clone)]
pub struct FitReport {
    /// Parameters and bounds, in order.
    pub params: Vec<Bounded>,
    /// The posture's values before the fit.
    pub initial: Vec<f64>,
    /// Cost at the posture's values.
    pub initial_cost: f64,
    /// The targets.
    pub targets: Vec<Target>,
    /// Options used.
    pub options: FitOptions,
    /// Every start.
    pub starts: Vec<StartResult>,
    /// Index of the best start.
    pub best: usize,
    /// The fitted values (SI).
    pub values: Vec<f64>,
    /// The fitted model's features, residuals and cost.
    pub fitted: Evaluation,
    /// Total model evaluations.
    pub evaluations: usize,
    /// Wall-clock time (s).
    pub seconds: f64,
}
