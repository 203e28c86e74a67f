//! The fitted parameters: a parameter path with its bounds, and the parameters tied to it.

use super::{usage, FitError};
use crate::model::parameters::{Parameter, SpringRef};
use crate::model::Model;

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
    check_tie(&parameter, &tied, &format!("--param `{text}`"))?;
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

/// Tied values share one number, so they must share its unit.
pub(crate) fn check_tie(
    parameter: &Parameter,
    tied: &[Parameter],
    text: &str,
) -> Result<(), FitError> {
    let kind = |p: &Parameter| (p.field, matches!(p.spring, SpringRef::Joint(_)));
    if let Some(t) = tied.iter().find(|t| kind(t) != kind(parameter)) {
        return Err(usage(
            format!("{text}: `{}` cannot be tied to `{}` (different units)", t.path, parameter.path),
            "tie stiffness to stiffness and damping to damping, joints to joints and couplings to couplings",
        ));
    }
    Ok(())
}

/// The quadratic penalty, 100 × (log distance / log width)² per parameter, of a point outside its box.
pub(crate) fn box_penalty(log_box: &[(f64, f64)], x: &[f64]) -> f64 {
    log_box
        .iter()
        .zip(x)
        .map(|((a, b), x)| {
            let out = (x - x.clamp(*a, *b)) / (b - a);
            1e2 * out * out
        })
        .sum()
}
