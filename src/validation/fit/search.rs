//! The multi-start search: Nelder–Mead (argmin) on log parameters from the posture's values and seeded
//! random starts, in parallel; the best start wins.

use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Executor, State};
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
        .map_err(|source| FitError::Model {
            which: "the posture at its own values",
            source,
        })?;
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
