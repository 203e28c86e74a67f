//! A posture file into a prepared system: the model read and validated, its static equilibrium solved.
//! Every command of the CLI and every call of the Python bindings starts here.

use std::path::{Path, PathBuf};

use super::error::MechanicsError;
use super::system::System;
use crate::model::{LoadError, Model};

/// A posture that cannot be prepared: it does not load, or it has no static equilibrium.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PostureError {
    /// The posture, its URDF or an assembly part does not load (file, line and hint).
    #[error(transparent)]
    Load(#[from] LoadError),
    /// It loads but no static equilibrium is found.
    #[error("{}: no static equilibrium: {cause}", path.display())]
    Equilibrium {
        /// The posture file.
        path: PathBuf,
        /// Why (not a `source`: the message already says it, and error chains would repeat it).
        cause: MechanicsError,
    },
}

impl System {
    /// Loads the posture at `path` and solves its static equilibrium.
    pub fn load(path: &Path) -> Result<System, PostureError> {
        let model = Model::load(path)?;
        System::new(model).map_err(|cause| PostureError::Equilibrium {
            path: path.to_path_buf(),
            cause,
        })
    }
}
