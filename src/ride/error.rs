//! Why a ride cannot be evaluated.

/// Why a ride cannot be evaluated.
#[derive(Debug, thiserror::Error)]
pub enum RideError {
    /// The model is not a vehicle `ride` can drive.
    #[error("{message}\n  hint: {hint}")]
    Model {
        /// What is wrong.
        message: String,
        /// How to fix it.
        hint: String,
    },
    /// Bad options.
    #[error("{0}")]
    Options(String),
    /// The FRF failed.
    #[error(transparent)]
    Frf(#[from] crate::analysis::FrfError),
    /// The time integration failed.
    #[error(transparent)]
    Simulation(#[from] crate::analysis::time::integrator::SimulationError),
}
