//! The multi-start search: Nelder–Mead (argmin) on log parameters from the posture's values and seeded
//! random starts, in parallel; the best start wins. Shared by the single-posture fit ([`fit`]) and the
//! joint fit ([`super::joint::fit_joint`]) through [`LogObjective`].

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{CostFunction, Executor, State, KV};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use super::{FitError, FitOptions, FitProblem, FitReport, StartResult};

/// SplitMix64: a tiny seeded generator, so starts are reproducible without another dependency.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// A cost on log parameters, evaluated from several threads at once.
pub(crate) trait LogObjective: Sync {
    /// The cost at log parameters `x` (finite, bounds penalty included).
    fn log_cost(&self, x: &[f64]) -> f64;
}

impl LogObjective for FitProblem {
    fn log_cost(&self, x: &[f64]) -> f64 {
        FitProblem::log_cost(self, x)
    }
}

/// Progress of the joint fit, in Nelder–Mead iterations (called from any thread).
pub type IterationProgress = Arc<dyn Fn(u64) + Send + Sync>;

struct LogCost<'a, O: LogObjective> {
    objective: &'a O,
    evaluations: &'a AtomicUsize,
}

impl<O: LogObjective> CostFunction for LogCost<'_, O> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        Ok(self.objective.log_cost(x))
    }
}

/// Reports every iteration to an [`IterationProgress`].
struct Ticker(IterationProgress);

impl<I> Observe<I> for Ticker {
    fn observe_iter(&mut self, _state: &I, _kv: &KV) -> Result<(), argmin::core::Error> {
        (self.0)(1);
        Ok(())
    }
}

/// The starting points in log space: start 0 is `initial` clamped into the box, starts 1… are uniform in
/// the box, one SplitMix64 stream per start (so a start does not depend on how many others there are).
pub(crate) fn start_points(
    initial: &[f64],
    log_box: &[(f64, f64)],
    starts: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    (0..starts.max(1))
        .map(|k| {
            if k == 0 {
                initial
                    .iter()
                    .zip(log_box)
                    .map(|(v, (a, b))| v.ln().clamp(*a, *b))
                    .collect()
            } else {
                let mut s = seed ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
                log_box
                    .iter()
                    .map(|(a, b)| a + (b - a) * splitmix(&mut s))
                    .collect()
            }
        })
        .collect()
}

/// One start's outcome in log space: best point, its cost, evaluations.
pub(crate) struct LogStart {
    pub x: Vec<f64>,
    pub cost: f64,
    pub evaluations: usize,
}

/// Nelder–Mead from `x0`; the initial simplex steps a tenth of each log range, inwards.
pub(crate) fn run_start<O: LogObjective>(
    objective: &O,
    x0: &[f64],
    log_box: &[(f64, f64)],
    max_iters: u64,
    tolerance: f64,
    progress: Option<IterationProgress>,
) -> Result<LogStart, FitError> {
    let mut simplex = vec![x0.to_vec()];
    for (i, (a, b)) in log_box.iter().enumerate() {
        let mut x = x0.to_vec();
        let step = 0.1 * (b - a);
        x[i] += if x[i] + step <= *b { step } else { -step };
        simplex.push(x);
    }
    let evaluations = AtomicUsize::new(0);
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(tolerance)
        .map_err(|e| FitError::Optimizer(e.to_string()))?;
    let cost = LogCost {
        objective,
        evaluations: &evaluations,
    };
    let mut executor = Executor::new(cost, solver).configure(|s| s.max_iters(max_iters));
    if let Some(p) = progress.clone() {
        executor = executor.add_observer(Ticker(p), ObserverMode::Always);
    }
    let res = executor
        .run()
        .map_err(|e| FitError::Optimizer(e.to_string()))?;
    let state = res.state();
    let x = state
        .get_best_param()
        .cloned()
        .ok_or_else(|| FitError::Optimizer("no best parameters".into()))?;
    let iterations = state.get_iter();
    if let Some(p) = progress {
        // A start that converged early still fills its share of the bar.
        p(max_iters.saturating_sub(iterations));
    }
    Ok(LogStart {
        x,
        cost: state.get_best_cost(),
        evaluations: evaluations.load(Ordering::Relaxed),
    })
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
        .map_err(|source| FitError::Model {
            which: "the posture at its own values",
            source,
        })?;
    let log_box: Vec<(f64, f64)> = problem
        .params
        .iter()
        .map(|p| (p.lo.ln(), p.hi.ln()))
        .collect();
    let points = start_points(&initial, &log_box, options.starts, options.seed);
    let results: Vec<Result<StartResult, FitError>> = points
        .par_iter()
        .map(|x0| {
            let r = run_start(
                problem,
                x0,
                &log_box,
                options.max_iters,
                options.tolerance,
                None,
            )
            .map(|s| StartResult {
                start: problem.to_values(x0),
                values: problem.to_values(&s.x),
                cost: s.cost,
                evaluations: s.evaluations,
            });
            progress();
            r
        })
        .collect();
    let starts: Vec<StartResult> = results.into_iter().collect::<Result<_, _>>()?;
    let best = best_start(&starts);
    let values = starts[best].values.clone();
    let fitted = problem
        .evaluate(&values)
        .map_err(|source| FitError::Model {
            which: "the fitted posture",
            source,
        })?;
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

/// The index of the start with the lowest cost.
pub(crate) fn best_start(starts: &[StartResult]) -> usize {
    (0..starts.len())
        .min_by(|&a, &b| starts[a].cost.total_cmp(&starts[b].cost))
        .unwrap_or(0)
}
