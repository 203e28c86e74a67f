//! A whole nominal validation run, as `seatdyn validate` makes it and the Python bindings call it: every
//! posture loaded and checked against the targets, the checks across postures, the magnitude softening
//! (two nonlinear simulations of [`SOFTENING_POSTURE`]) and every curve dataset compared.

use std::path::{Path, PathBuf};

use super::checks::{
    cross_posture_checks, dataset_checks, linearised_response, posture_checks, CheckResult,
    CurveComparison, PostureResponse,
};
use super::datasets::Dataset;
use super::softening::{softening_check, SOFTENING_POSTURE};
use crate::analysis::linear::stability::Unstable;
use crate::analysis::time::monitor::rest_warnings;
use crate::analysis::Linearised;
use crate::mechanics::{PostureError, System};

/// What a validation run found.
#[derive(Debug)]
pub struct Validation {
    /// One row per check (the postures', across postures, softening, then one per dataset).
    pub results: Vec<CheckResult>,
    /// Each posture's linear response on the checks' grid (what the report plots).
    pub responses: Vec<PostureResponse>,
    /// Each dataset compared with its postures.
    pub curves: Vec<CurveComparison>,
}

/// Why a validation run could not be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ValidateError {
    /// A posture does not load or has no equilibrium.
    #[error(transparent)]
    Posture(#[from] PostureError),
    /// A posture whose linear model has a growing mode: every check judges its FRF, which it does not
    /// have.
    #[error("{}: {source}", path.display())]
    Unstable {
        /// The posture file.
        path: PathBuf,
        /// The growing mode.
        source: Unstable,
    },
    /// Two postures share one `name`, so they would share rows and plots.
    #[error("{} and {} are both named `{name}`: give one of them another `name:` (e.g. a fitted copy)", first.display(), second.display())]
    SameName {
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
        /// Their name.
        name: String,
    },
}

/// Where a run is, for a progress display.
#[derive(Debug, Clone, Copy)]
pub enum Stage<'a> {
    /// Loading and checking this posture.
    Posture(&'a Path),
    /// A warning about the posture just loaded, `path: message` (the CLI prints it as `warning: ...`).
    Warning(&'a str),
    /// That posture is done.
    PostureDone,
    /// The magnitude softening (two nonlinear simulations).
    Softening,
}

/// Validates the postures at `paths` against the targets and `datasets`, telling `progress` where it is.
pub fn validate_postures(
    paths: &[PathBuf],
    datasets: &[Dataset],
    progress: &mut dyn FnMut(Stage),
) -> Result<Validation, ValidateError> {
    let mut responses = Vec::new();
    let mut softening_posture = None;
    for p in paths {
        progress(Stage::Posture(p));
        let sys = System::load(p)?;
        for w in rest_warnings(&sys) {
            progress(Stage::Warning(&format!("{}: {w}", p.display())));
        }
        let l = Linearised::new(sys).map_err(|source| ValidateError::Unstable {
            path: p.clone(),
            source,
        })?;
        responses.push(linearised_response(&l));
        if l.sys.model.name == SOFTENING_POSTURE {
            softening_posture = Some(l.sys);
        }
        progress(Stage::PostureDone);
    }
    for (i, r) in responses.iter().enumerate() {
        if let Some(j) = responses[..i].iter().position(|q| q.name == r.name) {
            return Err(ValidateError::SameName {
                first: paths[j].clone(),
                second: paths[i].clone(),
                name: r.name.clone(),
            });
        }
    }
    progress(Stage::Softening);
    let softening = softening_check(&softening_posture.iter().collect::<Vec<_>>());
    let mut results: Vec<CheckResult> = responses.iter().flat_map(posture_checks).collect();
    results.extend(cross_posture_checks(&results));
    results.push(softening);
    let curves = dataset_checks(&responses, datasets);
    results.extend(curves.iter().map(|c| c.check.clone()));
    Ok(Validation {
        results,
        responses,
        curves,
    })
}
