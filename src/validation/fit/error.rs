//! Why a fit cannot run or a parameter set cannot be evaluated.

use std::path::PathBuf;

use crate::analysis::FrfError;
use crate::mechanics::MechanicsError;
use crate::model::parameters::{self};
use crate::validation::datasets::CompareError;
use crate::validation::features::FeatureError;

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
    /// The posture at its own (starting) values, or the fitted one, cannot be evaluated.
    #[error("{which}: {source}")]
    Model {
        /// Which model: the posture at its own values, or the fitted one.
        which: &'static str,
        /// Why.
        source: EvaluationError,
    },
    /// A posture of a joint fit cannot be evaluated.
    #[error("posture `{posture}`: {source}")]
    Posture {
        /// The posture's name.
        posture: String,
        /// Why.
        source: EvaluationError,
    },
    /// The optimizer failed.
    #[error("optimizer: {0}")]
    Optimizer(String),
}

/// Why the model at one parameter set cannot be evaluated.
#[derive(Debug, Clone, thiserror::Error)]
pub enum EvaluationError {
    /// No static equilibrium.
    #[error("no static equilibrium: {0}")]
    NoEquilibrium(#[from] MechanicsError),
    /// The features cannot be computed.
    #[error(transparent)]
    Features(#[from] FeatureError),
    /// The FRF of the dataset targets cannot be computed.
    #[error("no frequency response: {0}")]
    NoResponse(#[from] FrfError),
    /// A dataset target names an input the posture lacks.
    #[error("dataset {}: the posture has no input `{input}`", path.display())]
    NoDatasetInput {
        /// The dataset.
        path: PathBuf,
        /// Its input.
        input: String,
    },
    /// A dataset target was evaluated without an FRF.
    #[error("no FRF for the dataset")]
    NoDatasetFrf,
    /// A dataset cannot be compared with the model.
    #[error("dataset {}: {source}", path.display())]
    Dataset {
        /// The dataset.
        path: PathBuf,
        /// Why (boxed: it is large and rare).
        source: Box<CompareError>,
    },
    /// A target's feature is undefined (NaN) for this model.
    #[error("a target's feature is not defined for this model (no `head` sensor?)")]
    Undefined,
}

pub(crate) fn usage(message: impl Into<String>, hint: impl Into<String>) -> FitError {
    FitError::Usage {
        message: message.into(),
        hint: hint.into(),
    }
}
