//! Models compared with published biodynamic data: targets, datasets, checks, posture comparison, Monte Carlo
//! sensitivity, the fit.
//!
//! Validation: how well a body model reproduces published biodynamic data, and what its parameters do.
//!
//! The checks of `data/biodynamics/targets.yaml` on one posture and across postures ([`checks`]), measured
//! or published curve datasets compared with the model's FRFs ([`datasets`]), the parameter fit
//! (`seatdyn fit`, [`fit`]), posture comparison studies ([`compare`]), Monte Carlo sensitivity batches
//! ([`sensitivity`]) and the magnitude-softening check from nonlinear time runs ([`softening`]).
//!
//! It reads models and analyses (below it) and the ISO 2631 weightings of [`crate::exposure`] beside it;
//! it computes and never writes: reports, tables and fitted postures are written by [`crate::output`].

pub mod checks;
pub mod compare;
pub mod datasets;
pub mod features;
pub mod fit;
pub mod one_dof;
pub mod peak;
pub mod run;
pub mod sensitivity;
pub mod softening;
pub mod targets;

use crate::mechanics::System;
use checks::{cross_posture_checks, validate_posture, CheckResult};

/// Every check on every posture: the single-posture checks, then the comparisons across postures
/// (reported as not applicable when the postures they need are missing) and magnitude softening (not
/// applicable to a linear model).
pub fn validate_postures(systems: &[&System]) -> Vec<CheckResult> {
    let mut out: Vec<CheckResult> = systems.iter().flat_map(|s| validate_posture(s)).collect();
    out.extend(cross_posture_checks(&out));
    out.push(softening::softening_check(systems));
    out
}
