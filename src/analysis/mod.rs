//! What is computed from a system, by concept: `linear/` (the linearisation, the state matrix and its
//! eigendecomposition, FRFs direct and modal, modes, the stability check, frequency grids, controller
//! tuning), `time/` (the implicit generalised-α integrator, trajectories, the run monitor, the rapier3d
//! cross-check), `estimation/` (spectra, H1 FRFs and coherence measured from time records).
//!
//! Analyses of a model, by what they compute: [`linear`] (linearisation about the static equilibrium,
//! eigenvalues, FRFs, modes, stability, frequency grids, controller tuning), [`time`] (the implicit
//! integrator, its trajectories, the monitor, the rapier cross-check) and [`estimation`] (spectra, H1 and
//! coherence estimated from time records). The prescribed input motion they are driven by lives one room
//! below, in [`crate::excitation`].

pub mod estimation;
pub mod linear;
pub mod time;

pub use linear::frf::{frequency_response, Frf, FrfError, FrfPlan, Method, Quantity, QuantityKind};
pub use linear::linearisation::{linearise, LinearModel};
pub use linear::modes::{modes, Mode};
pub use linear::stability::Linearised;
