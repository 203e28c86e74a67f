//! Static stability of a posture: an equilibrium is only a posture if small disturbances die out. A
//! linear model with an eigenvalue of positive real part (an indefinite stiffness at the equilibrium: a
//! trunk balanced on too soft a spine is an inverted pendulum) grows away from it, so its FRFs and modes
//! describe nothing that can be measured.

use crate::analysis::linear::eigen::{decompose, StateEigen};
use crate::analysis::linear::frf::{FrfError, FrfPlan, Method};
use crate::analysis::linear::linearisation::{linearise, LinearModel};
use crate::mechanics::System;
use crate::model::Model;

/// A system at its equilibrium, linearised once and checked stable: what its FRFs and its checks both
/// read (one linearisation and one eigen-decomposition, where a stability check and an FRF plan made
/// apart would each decompose).
pub struct Linearised {
    /// The system.
    pub sys: System,
    /// Its linear model.
    pub lin: LinearModel,
    /// Its FRF plan (modal when well conditioned), or why there is none.
    pub plan: Result<FrfPlan, FrfError>,
}

impl Linearised {
    /// Linearises `sys` and decomposes it once; an error when it grows away from its equilibrium.
    pub fn new(sys: System) -> Result<Linearised, Unstable> {
        let lin = linearise(&sys);
        let eig = decompose(&lin);
        check_decomposed(&sys.model, &lin, eig.as_ref())?;
        let plan = FrfPlan::decomposed(&lin, Method::Auto, eig);
        Ok(Linearised { sys, lin, plan })
    }
}

/// Growth rates below this fraction of the largest |λ| are round-off of a marginal (zero) root.
const RELATIVE_TOLERANCE: f64 = 1e-8;

/// Components of the growing motion at least this fraction of its largest are named.
const INVOLVED: f64 = 0.1;

/// A statically unstable posture.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("posture `{posture}` is statically unstable: its linear model has a motion that grows by a factor e every {:.3} s, mostly in {}\n  hint: {}", 1.0 / growth_rate, dofs.join(", "), if *controlled { "its controllers' gains destabilise the closed loop (lower them, or see `seatdyn tune`, docs/control.md), or the springs holding these coordinates are too soft to carry the body" } else { "the springs holding these coordinates are too soft to carry the body against gravity (an inverted pendulum); stiffen them or support the body" })]
pub struct Unstable {
    /// The posture.
    pub posture: String,
    /// The largest real part of an eigenvalue (1/s).
    pub growth_rate: f64,
    /// The coordinates of the growing motion, largest first.
    pub dofs: Vec<String>,
    /// The model has actuators: the closed loop, not the springs, may be what is unstable.
    pub controlled: bool,
}

/// Checks that no eigenvalue of `lin` has a positive real part. A model whose eigenvalues cannot be
/// computed (singular mass matrix) is left to the analyses, which report that themselves.
pub fn check_stability(model: &Model, lin: &LinearModel) -> Result<(), Unstable> {
    check_decomposed(model, lin, decompose(lin).as_ref())
}

/// [`check_stability`] on a decomposition already made (`decompose(lin)`), so that a caller that also
/// needs the modes (a batch variant's FRF plan) decomposes once.
pub fn check_decomposed(
    model: &Model,
    lin: &LinearModel,
    eig: Option<&StateEigen>,
) -> Result<(), Unstable> {
    let Some(e) = eig else {
        return Ok(());
    };
    let scale = e.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let Some((r, l)) = e
        .lambda
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.re.total_cmp(&b.1.re))
    else {
        return Ok(());
    };
    if l.re <= RELATIVE_TOLERANCE * scale {
        return Ok(());
    }
    let n = lin.ndof();
    let shape: Vec<f64> = (0..n).map(|i| e.v[(i, r)].norm()).collect();
    let top = shape.iter().copied().fold(0.0, f64::max);
    let mut involved: Vec<usize> = (0..n).filter(|&i| shape[i] >= INVOLVED * top).collect();
    involved.sort_by(|&a, &b| shape[b].total_cmp(&shape[a]));
    Err(Unstable {
        posture: model.name.clone(),
        growth_rate: l.re,
        dofs: involved
            .iter()
            .map(|&i| model.dofs[i].name.clone())
            .collect(),
        controlled: !model.actuators.is_empty(),
    })
}
