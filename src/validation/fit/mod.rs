//! Fitting spring parameters of a posture to biodynamic targets (`seatdyn fit`, docs/fit.md).
//!
//! Each target turns the linear model's features (seat:z input, 0.5–20 Hz) into dimensionless residuals,
//! relative to the target value; the cost is Σ w·r². The parameters are fitted in log space within
//! their bounds (stiffness and damping span decades, and a log parameter keeps them positive) by a
//! Nelder–Mead simplex (argmin's `NelderMead`), from several starts: the posture's own values, then
//! seeded uniform draws in the log box. The best start wins; every start's cost is reported.

//!
//! The parts: [`objective`] (the targets and their residuals), [`bounds`] (the fitted parameters),
//! [`search`] (the optimiser); the features the targets compare are [`crate::validation::features`]; the
//! fitted posture is written by [`crate::output::fitted_posture`].

mod bounds;
mod error;
mod joint;
mod objective;
mod problem;
mod search;
mod spec;
pub use bounds::{parse_param, Bounded};
pub(crate) use error::usage;
pub use error::{EvaluationError, FitError};
pub use joint::{
    fit_joint, fitted_datasets_of, held_out_is_fitted, total_iterations, JointEvaluation,
    JointParam, JointProblem, JointReport, Term, TermKind as JointTermKind, TermValue,
};
pub use objective::{Target, TargetKind};
pub use problem::{
    fit_grid, Evaluation, FitOptions, FitProblem, FitReport, StartResult, MAX_STARTS,
};
pub use search::{fit, IterationProgress};
pub use spec::{FitSpec, OutputSpec, ParamSpec, ScaleSpec, SpecLine, TermSource, TermSpec};
