//! Fitting spring parameters of a posture to biodynamic targets (`seatdyn fit`, docs/fit.md).
//!
//! Each target turns the linear model's features (seat:z input, 0.5–20 Hz) into dimensionless residuals,
//! relative to the target value; the cost is Σ w·r². The parameters are fitted in log space within
//! their bounds (stiffness and damping span decades, and a log parameter keeps them positive) by a
//! Nelder–Mead simplex (argmin's `NelderMead`), from several starts: the posture's own values, then
//! seeded uniform draws in the log box. The best start wins; every start's cost is reported.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use crate::analysis::eigen::C64;
use crate::analysis::{frequency_response, linearise, Frf, LinearModel, Method};
use crate::validation::datasets::{compare, Dataset, ModelCurve};
use crate::validation::peak::parabolic_peak;
use crate::validation::checks::fit_1dof;
use crate::mechanics::System;
use crate::model::parameters::{self, Edit, Parameter, SpringRef};
use crate::model::Model;

/// Why a fit cannot be set up, run or written.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A `--target` or `--param` text that does not parse, or a model that lacks what a target needs.
    #[error("{message}\n  hint: {hint}")]
    Usage {
        /// What is wrong.
        message: String,
        /// How to fix it.
        hint: String,
    },
    /// A parameter path that does not exist.
    #[error(transparent)]
    Parameter(#[from] parameters::ParameterError),
    /// The posture cannot be loaded or rewritten.
    #[error(transparent)]
    Load(#[from] crate::model::LoadError),
    /// The posture at its own (starting) values has no equilibrium or no FRF.
    #[error("{0}")]
    Model(String),
    /// The optimizer failed.
    #[error("optimizer: {0}")]
    Optimizer(String),
    /// Writing the fitted posture failed, or the written file does not reproduce the fit.
    #[error("{0}")]
    Output(String),
}

fn usage(message: impl Into<String>, hint: impl Into<String>) -> FitError {
    FitError::Usage {
        message: message.into(),
        hint: hint.into(),
    }
}

/// Features of a posture's linear model under `seat:z`, as the targets and `seatdyn compare` use them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// Frequency of the |AM_seat_pan_z| peak (Hz), parabolic interpolation between grid points.
    pub am_peak_hz: f64,
    /// |AM_seat_pan_z| at the peak (kg).
    pub am_peak_kg: f64,
    /// |AM_seat_pan_z| at the lowest grid frequency, 0.5 Hz (kg).
    pub am_low_kg: f64,
    /// Static seat-pan load / g (kg).
    pub am_static_kg: f64,
    /// Frequency of the |T_head_z| peak (Hz); NaN without a `head` sensor.
    pub stht_peak_hz: f64,
    /// |T_head_z| at the peak; NaN without a `head` sensor.
    pub stht_peak: f64,
    /// 1-DoF fit (validation::fit_1dof) of AM normalised at 0.5 Hz: f0 (Hz); NaN when not computed.
    pub f0_hz: f64,
    /// 1-DoF fit: damping ratio; NaN when not computed.
    pub zeta: f64,
}

/// The fit's frequency grid: 0.5 to 20 Hz in 0.1 Hz steps. It starts at 0.5 Hz because the 1-DoF
/// normalisation is at 0.5 Hz; it is 10 times coarser than validation's 0.01 Hz grid (the peaks are
/// interpolated, and the 1-DoF fit's f0 and ζ move by < 0.1 % between the two grids on the example).
pub fn fit_grid() -> Vec<f64> {
    (0..=195).map(|i| 0.5 + 0.1 * i as f64).collect()
}

/// The features of `sys` on `freqs` (which must start at 0.5 Hz); the 1-DoF fit (a few ms) only when
/// `with_1dof`. Errors when the model has no `seat:z` input or `seat_pan` support.
pub fn features(sys: &System, freqs: &[f64], with_1dof: bool) -> Result<Features, String> {
    let m = &sys.model;
    let input = m
        .find_input("seat:z")
        .ok_or("the posture has no input `seat:z` (the targets are for vertical seat vibration)")?;
    let lin = linearise(sys);
    let frf = frequency_response(m, &lin, freqs, &[input], Method::Auto)
        .map_err(|e| format!("no frequency response: {e}"))?;
    features_of(m, &lin, &frf, with_1dof)
}

/// The features from an FRF that holds input `seat:z` (its grid must start at 0.5 Hz).
pub fn features_of(
    m: &Model,
    lin: &LinearModel,
    frf: &Frf,
    with_1dof: bool,
) -> Result<Features, String> {
    let freqs = &frf.frequencies_hz;
    let pan = m
        .find_support("seat_pan")
        .ok_or("the posture has no `seat_pan` support")?;
    let am = frf
        .find("seat:z", "AM_seat_pan_z")
        .ok_or("the FRF has no AM_seat_pan_z under seat:z")?;
    let mag = |h: &[C64]| h.iter().map(|z| z.norm()).collect::<Vec<_>>();
    let peak = |h: &[C64]| {
        let (f, v, _) = parabolic_peak(freqs, &mag(h));
        (f, v)
    };
    let (am_peak_hz, am_peak_kg) = peak(am);
    let (stht_peak_hz, stht_peak) = frf
        .find("seat:z", "T_head_z")
        .map_or((f64::NAN, f64::NAN), peak);
    let (f0_hz, zeta) = if with_1dof {
        let n: Vec<C64> = am.iter().map(|z| z / am[0]).collect();
        let f = fit_1dof(freqs, &n);
        (f.f0_hz, f.zeta)
    } else {
        (f64::NAN, f64::NAN)
    };
    Ok(Features {
        am_peak_hz,
        am_peak_kg,
        am_low_kg: am[0].norm(),
        am_static_kg: lin.static_forces[pan][1] / m.gravity,
        stht_peak_hz,
        stht_peak,
        f0_hz,
        zeta,
    })
}

/// What a target compares.
#[derive(Debug, Clone)]
pub enum TargetKind {
    /// The 1-DoF fit of the normalised AM against (f0, ζ): residuals (f0 − f0*)/f0* and (ζ − ζ*)/ζ*.
    /// The suspended share m1/(m0 + m1) is a free nuisance parameter of the 1-DoF fit (the source does
    /// not give it), so only f0 and ζ are compared, as targets.yaml says.
    AmNormalised1Dof {
        /// Target natural frequency (Hz); Fairley & Griffin (1989): 5.0.
        f0_hz: f64,
        /// Target damping ratio; Fairley & Griffin (1989): 0.475.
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

const TARGET_HINT: &str =
    "targets: am_normalised_1dof[=F0:ZETA] (default 5.0:0.475), am_peak_hz=F, \
     stht_peak_hz=F, am_static, dataset:PATH.csv (a curve with its YAML sidecar, docs/validation.md), \
     each with an optional weight @W (e.g. `am_peak_hz=5.0@2`)";

impl Target {
    /// Parses `NAME[=VALUE][@WEIGHT]`.
    pub fn parse<'a>(text: &'a str) -> Result<Target, FitError> {
        let bad = |what: String| usage(format!("--target `{text}`: {what}"), TARGET_HINT);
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
                None => TargetKind::AmNormalised1Dof {
                    f0_hz: 5.0,
                    zeta: 0.475,
                },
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

    fn needs_1dof(&self) -> bool {
        matches!(self.kind, TargetKind::AmNormalised1Dof { .. })
    }

    /// Its residuals (dimensionless, relative to the target) for the features `f` and, for a dataset,
    /// the model's FRF `frf` (which must hold the dataset's input).
    pub fn residuals(&self, f: &Features, frf: Option<&Frf>) -> Result<Vec<f64>, String> {
        Ok(match &self.kind {
            &TargetKind::AmNormalised1Dof { f0_hz, zeta } => {
                vec![(f.f0_hz - f0_hz) / f0_hz, (f.zeta - zeta) / zeta]
            }
            &TargetKind::AmPeakHz(t) => vec![(f.am_peak_hz - t) / t],
            &TargetKind::SthtPeakHz(t) => vec![(f.stht_peak_hz - t) / t],
            TargetKind::AmStatic => vec![(f.am_low_kg - f.am_static_kg) / f.am_static_kg],
            TargetKind::Dataset(d) => {
                let frf = frf.ok_or("no FRF for the dataset")?;
                let curve = ModelCurve::for_dataset(frf, d)
                    .map_err(|e| format!("dataset {}: {e}", d.path.display()))?;
                let m =
                    compare(d, &curve).map_err(|e| format!("dataset {}: {e}", d.path.display()))?;
                vec![m.relative_rms_error]
            }
        })
    }
}

/// One fitted parameter and its bounds (SI, both > 0), with the parameters tied to it.
#[derive(Debug, Clone)]
pub struct Bounded {
    /// The parameter (its value in the posture is the starting value).
    pub parameter: Parameter,
    /// Parameters that take the same value (`--param a,b=LO:HI`): e.g. two tissue springs assumed equal.
    pub tied: Vec<Parameter>,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Bounded {
    /// The parameter and those tied to it.
    pub fn all(&self) -> impl Iterator<Item = &Parameter> {
        std::iter::once(&self.parameter).chain(&self.tied)
    }

    /// `a` or `a,b` (tied), as on the command line.
    pub fn label(&self) -> String {
        self.all()
            .map(|p| p.path.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }

    /// ` (at the lower bound)` / ` (at the upper bound)` when `v` is within 1e-6 (relative) of one: the
    /// bound, not the targets, decided the value (the optimum may lie outside).
    pub fn at_bound(&self, v: f64) -> &'static str {
        if (v / self.lo).ln().abs() < 1e-6 {
            " (at the lower bound)"
        } else if (v / self.hi).ln().abs() < 1e-6 {
            " (at the upper bound)"
        } else {
            ""
        }
    }
}

/// Parses `PATH[,PATH...]=LO:HI` against `model`; further paths are tied to the first (same value).
pub fn parse_param(model: &Model, text: &str) -> Result<Bounded, FitError> {
    let hint = "write `--param PATH=LO:HI` with 0 < LO < HI in SI units, e.g. `joints.lumbar.stiffness=500:5000` (values are fitted on a log scale, so damping needs a positive lower bound too); `--param A,B=LO:HI` ties B to A";
    let (path, range) = text
        .split_once('=')
        .ok_or_else(|| usage(format!("--param `{text}` has no bounds"), hint))?;
    let mut paths = path.split(',').map(|p| Parameter::find(model, p.trim()));
    let parameter = paths.next().ok_or_else(|| usage("empty --param", hint))??;
    let tied = paths.collect::<Result<Vec<_>, _>>()?;
    // Tied values share one number, so they must share its unit.
    let kind = |p: &Parameter| (p.field, matches!(p.spring, SpringRef::Joint(_)));
    if let Some(t) = tied.iter().find(|t| kind(t) != kind(&parameter)) {
        return Err(usage(
            format!("--param `{text}`: `{}` cannot be tied to `{}` (different units)", t.path, parameter.path),
            "tie stiffness to stiffness and damping to damping, joints to joints and couplings to couplings",
        ));
    }
    let (lo, hi) = range
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
        .ok_or_else(|| {
            usage(
                format!("--param `{text}`: bounds `{range}` are not LO:HI"),
                hint,
            )
        })?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
        return Err(usage(
            format!("--param `{text}`: bounds must satisfy 0 < LO < HI (got {lo} and {hi})"),
            hint,
        ));
    }
    Ok(Bounded {
        parameter,
        tied,
        lo,
        hi,
    })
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
    pub fn evaluate(&self, values: &[f64]) -> Result<Evaluation, String> {
        self.evaluate_model(self.model_with(values), true)
    }

    fn evaluate_model(&self, model: Model, all_features: bool) -> Result<Evaluation, String> {
        let sys = System::new(model).map_err(|e| format!("no static equilibrium: {e}"))?;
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
            return Err(
                "a target's feature is not defined for this model (no `head` sensor?)".into(),
            );
        }
        Ok(Evaluation {
            features,
            residuals,
            cost,
        })
    }

    /// The FRF for the inputs of the dataset targets, on the fit grid (None without dataset targets).
    fn dataset_frf(&self, sys: &System) -> Result<Option<Frf>, String> {
        let mut inputs = Vec::new();
        for t in &self.targets {
            if let TargetKind::Dataset(d) = &t.kind {
                let i = sys.model.find_input(&d.input).ok_or_else(|| {
                    format!(
                        "dataset {}: the posture has no input `{}`",
                        d.path.display(),
                        d.input
                    )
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
        frequency_response(&sys.model, &lin, &self.grid, &inputs, Method::Auto)
            .map(Some)
            .map_err(|e| format!("no frequency response: {e}"))
    }

    /// The current values of the parameters in the model.
    pub fn initial_values(&self) -> Vec<f64> {
        self.params
            .iter()
            .map(|p| p.parameter.get(&self.model))
            .collect()
    }

    fn to_values(&self, x: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(x)
            .map(|(p, x)| x.exp().clamp(p.lo, p.hi))
            .collect()
    }

    /// The optimizer's cost at log-parameters `x`: outside the bounds the model is evaluated at the
    /// nearest bound and a quadratic penalty in the log distance pushes the simplex back in.
    fn log_cost(&self, x: &[f64]) -> f64 {
        let penalty: f64 = self
            .params
            .iter()
            .zip(x)
            .map(|(p, x)| {
                let (a, b) = (p.lo.ln(), p.hi.ln());
                let out = (x - x.clamp(a, b)) / (b - a);
                1e2 * out * out
            })
            .sum();
        let c = self
            .evaluate_model(self.model_with(&self.to_values(x)), false)
            .map_or(FAILED_COST, |e| e.cost);
        c + penalty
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
#[derive(Debug, Clone)]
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

/// SplitMix64: a tiny seeded generator, so starts are reproducible without another dependency.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

struct LogCost<'a> {
    problem: &'a FitProblem,
    evaluations: &'a AtomicUsize,
}

impl CostFunction for LogCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        Ok(self.problem.log_cost(x))
    }
}

/// Runs the multi-start fit; `progress` is called after each start (from any thread).
pub fn fit(
    problem: &FitProblem,
    options: FitOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<FitReport, FitError> {
    let t0 = std::time::Instant::now();
    let initial = problem.initial_values();
    let initial_eval = problem
        .evaluate(&initial)
        .map_err(|e| FitError::Model(format!("the posture at its own values: {e}")))?;
    let starts = options.starts.max(1);
    let log_box: Vec<(f64, f64)> = problem
        .params
        .iter()
        .map(|p| (p.lo.ln(), p.hi.ln()))
        .collect();
    let start_points: Vec<Vec<f64>> = (0..starts)
        .map(|k| {
            if k == 0 {
                initial
                    .iter()
                    .zip(&log_box)
                    .map(|(v, (a, b))| v.ln().clamp(*a, *b))
                    .collect()
            } else {
                // One stream per start, so a start does not depend on how many others there are.
                let mut s = options.seed ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
                log_box
                    .iter()
                    .map(|(a, b)| a + (b - a) * splitmix(&mut s))
                    .collect()
            }
        })
        .collect();
    let results: Vec<Result<StartResult, FitError>> = start_points
        .par_iter()
        .map(|x0| {
            let r = run_start(problem, &options, x0, &log_box);
            progress();
            r
        })
        .collect();
    let starts: Vec<StartResult> = results.into_iter().collect::<Result<_, _>>()?;
    let best = (0..starts.len())
        .min_by(|&a, &b| starts[a].cost.total_cmp(&starts[b].cost))
        .unwrap_or(0);
    let values = starts[best].values.clone();
    let fitted = problem
        .evaluate(&values)
        .map_err(|e| FitError::Model(format!("the fitted posture: {e}")))?;
    Ok(FitReport {
        params: problem.params.clone(),
        initial,
        initial_cost: initial_eval.cost,
        targets: problem.targets.clone(),
        options,
        evaluations: starts.iter().map(|s| s.evaluations).sum(),
        starts,
        best,
        values,
        fitted,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

fn run_start(
    problem: &FitProblem,
    options: &FitOptions,
    x0: &[f64],
    log_box: &[(f64, f64)],
) -> Result<StartResult, FitError> {
    // Initial simplex: x0 and a step of a tenth of each log range, inwards.
    let mut simplex = vec![x0.to_vec()];
    for (i, (a, b)) in log_box.iter().enumerate() {
        let mut x = x0.to_vec();
        let step = 0.1 * (b - a);
        x[i] += if x[i] + step <= *b { step } else { -step };
        simplex.push(x);
    }
    let evaluations = AtomicUsize::new(0);
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(options.tolerance)
        .map_err(|e| FitError::Optimizer(e.to_string()))?;
    let cost = LogCost {
        problem,
        evaluations: &evaluations,
    };
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(options.max_iters))
        .run()
        .map_err(|e| FitError::Optimizer(e.to_string()))?;
    let state = res.state();
    let x = state
        .get_best_param()
        .cloned()
        .ok_or_else(|| FitError::Optimizer("no best parameters".into()))?;
    Ok(StartResult {
        start: problem.to_values(x0),
        values: problem.to_values(&x),
        cost: state.get_best_cost(),
        evaluations: evaluations.load(Ordering::Relaxed),
    })
}

/// The header comment block of a fitted posture: command, targets, parameters, starts, residuals and
/// the achieved features.
pub fn provenance(report: &FitReport, command_line: &str) -> Vec<String> {
    let f = &report.fitted.features;
    let mut h = vec![
        "Fitted by `seatdyn fit` (docs/fit.md). Values marked `fitted by seatdyn fit` below were fitted;".to_string(),
        "everything else is the input posture, unchanged.".to_string(),
        format!("command: {command_line}"),
        "targets (cost = sum of weight * residual^2, residuals relative to the target):".to_string(),
    ];
    for (t, r) in report.targets.iter().zip(&report.fitted.residuals) {
        let r: Vec<String> = r.iter().map(|x| format!("{x:+.4e}")).collect();
        h.push(format!(
            "  {} (weight {}): residuals {}",
            t.label(),
            t.weight,
            r.join(", ")
        ));
    }
    h.push("parameters [lower, upper] (SI): before -> fitted".to_string());
    for ((p, v0), v) in report
        .params
        .iter()
        .zip(&report.initial)
        .zip(&report.values)
    {
        h.push(format!(
            "  {} [{:e}, {:e}]: {v0:e} -> {v:.6e}{}",
            p.label(),
            p.lo,
            p.hi,
            p.at_bound(*v)
        ));
    }
    h.push(format!(
        "starts: {} (seed {}; start 0 = the input's values), Nelder-Mead on log parameters, max {} iterations, tolerance {:e}",
        report.starts.len(),
        report.options.seed,
        report.options.max_iters,
        report.options.tolerance
    ));
    for (i, s) in report.starts.iter().enumerate() {
        h.push(format!(
            "  start {i}: cost {:.6e} after {} evaluations{}",
            s.cost,
            s.evaluations,
            if i == report.best { " (best)" } else { "" }
        ));
    }
    h.push(format!(
        "cost: {:.6e} before, {:.6e} fitted",
        report.initial_cost, report.fitted.cost
    ));
    h.push(format!(
        "achieved (seat:z, 0.5-20 Hz in 0.1 Hz steps): AM peak {:.3} Hz ({:.2} kg), STHT peak {:.3} Hz ({:.3}), 1-DoF f0 {:.3} Hz, zeta {:.4}, |AM(0.5 Hz)| {:.2} kg vs static seat load/g {:.2} kg",
        f.am_peak_hz, f.am_peak_kg, f.stht_peak_hz, f.stht_peak, f.f0_hz, f.zeta, f.am_low_kg, f.am_static_kg
    ));
    h
}

/// The fitted posture's text: the input's text with each fitted value replaced in place (with a trailing
/// comment naming the targets and the old value), the `model:` path rewritten to resolve from `out`'s
/// directory, and the provenance header on top.
pub fn fitted_text(
    model: &Model,
    report: &FitReport,
    command_line: &str,
    out: &Path,
) -> Result<String, FitError> {
    let path = &model.posture_file;
    let text = std::fs::read_to_string(path)
        .map_err(|e| FitError::Output(format!("cannot read {}: {e}", path.display())))?;
    let targets: Vec<String> = report.targets.iter().map(Target::label).collect();
    let targets = targets.join(", ");
    let mut edits: Vec<Edit> = report
        .params
        .iter()
        .zip(&report.values)
        .flat_map(|(p, v)| {
            p.all().map(move |q| Edit {
                key: q.yaml_key(model),
                value: format!("{v:e}"),
                note: String::new(),
            })
        })
        .collect();
    let n = edits.len();
    let original = serde_yaml::from_str::<serde_yaml::Value>(&text)
        .ok()
        .and_then(|v| v.get("model")?.as_str().map(str::to_string))
        .unwrap_or_default();
    if let Some(rel) = model_path_from(out, &model.urdf_file, &original) {
        edits.push(Edit {
            key: "model".into(),
            value: rel,
            note: String::new(),
        });
    }
    if let Some(name) = &report.options.name {
        edits.push(Edit {
            key: "name".into(),
            value: name.clone(),
            note: format!("renamed by seatdyn fit (was {})", model.name),
        });
    }
    // First pass for the old values' text, second with the notes that quote them: one note per line,
    // naming every value fitted on it (`stiffness, damping fitted by ... (was 4.29e4, 721.0)`).
    let (_, old) = parameters::rewrite_posture(path, &text, &edits)?;
    let index = crate::model::yaml_index::YamlIndex::new(&text);
    let lines: Vec<Option<usize>> = edits
        .iter()
        .map(|e| index.find(&e.key).map(|p| p.0))
        .collect();
    let line = |k: usize| lines[k];
    for k in 0..n {
        if (0..k).any(|j| line(j) == line(k)) {
            continue; // noted with the first value of its line
        }
        let same: Vec<usize> = (k..n).filter(|&j| line(j) == line(k)).collect();
        let fields: Vec<&str> = same
            .iter()
            .map(|&j| edits[j].key.rsplit('.').next().unwrap_or(""))
            .collect();
        let was: Vec<&str> = same.iter().map(|&j| old[j].as_str()).collect();
        edits[k].note = format!(
            "{} fitted by seatdyn fit against {targets} (was {})",
            fields.join(", "),
            was.join(", ")
        );
    }
    let (body, _) = parameters::rewrite_posture(path, &text, &edits)?;
    let mut out_text = String::new();
    for l in provenance(report, command_line) {
        out_text.push_str("# ");
        out_text.push_str(&l);
        out_text.push('\n');
    }
    out_text.push_str("#\n");
    out_text.push_str(&body);
    Ok(out_text)
}

/// The URDF path the fitted posture at `out` must write, when `original` (the input's `model:`) does not
/// resolve to the same file from `out`'s directory: relative to that directory, or absolute when the two
/// share nothing below the root.
fn model_path_from(out: &Path, urdf: &Path, original: &str) -> Option<String> {
    let urdf = std::fs::canonicalize(urdf).ok()?;
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let dir = std::fs::canonicalize(dir).ok()?;
    if std::fs::canonicalize(dir.join(original)).ok().as_ref() == Some(&urdf) {
        return None;
    }
    let common = dir
        .components()
        .zip(urdf.components())
        .take_while(|(a, b)| a == b)
        .count();
    if common <= 1 {
        return Some(quote_path(&urdf.to_string_lossy()));
    }
    let mut rel = std::path::PathBuf::new();
    for _ in dir.components().skip(common) {
        rel.push("..");
    }
    for c in urdf.components().skip(common) {
        rel.push(c);
    }
    Some(quote_path(&rel.to_string_lossy()))
}

/// A path as a YAML scalar: double-quoted when plain style would misread it.
fn quote_path(s: &str) -> String {
    if s.contains([':', '#', '\'', '"'])
        || s.starts_with(['-', '*', '&', '!', '[', '{', '?', '|', '>'])
    {
        format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
    } else {
        s.to_string()
    }
}

/// Writes the fitted posture to `out` atomically and reloads it: it must parse and reproduce the fitted
/// cost (to 1e-9 relative). Refuses to write over the input posture.
pub fn write_fitted(
    problem: &FitProblem,
    report: &FitReport,
    command_line: &str,
    out: &Path,
) -> Result<(), FitError> {
    let input = &problem.model.posture_file;
    if same_file(input, out) {
        return Err(usage(
            format!("-o {} is the input posture", out.display()),
            "write the fitted posture to a new file (the input is never overwritten), e.g. `-o fitted.yaml`",
        ));
    }
    let text = fitted_text(&problem.model, report, command_line, out)?;
    crate::output::atomic::write_atomic(out, |w| w.write_all(text.as_bytes()))
        .map_err(|e| FitError::Output(format!("cannot write {}: {e}", out.display())))?;
    let check = || -> Result<(), FitError> {
        let reloaded = FitProblem {
            model: Model::load(out)?,
            ..problem.clone()
        };
        let again = reloaded.evaluate(&reloaded.initial_values()).map_err(|e| {
            FitError::Output(format!(
                "{}: the written posture does not evaluate: {e}",
                out.display()
            ))
        })?;
        let c = report.fitted.cost;
        if (again.cost - c).abs() > 1e-9 * c.abs().max(1e-12) {
            return Err(FitError::Output(format!(
                "{}: the written posture gives cost {:e}, the fit {c:e}",
                out.display(),
                again.cost
            )));
        }
        Ok(())
    };
    // A file that does not reproduce the fit is not left behind to be mistaken for one that does.
    check().inspect_err(|_| {
        let _ = std::fs::remove_file(out);
    })
}

/// Whether `a` and `b` name the same file (`b` may not exist yet).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| {
        std::fs::canonicalize(p).ok().or_else(|| {
            let dir = p
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            Some(std::fs::canonicalize(dir).ok()?.join(p.file_name()?))
        })
    };
    matches!((canon(a), canon(b)), (Some(x), Some(y)) if x == y)
}
