//! The time domain: the implicit generalised-α integrator with Newton iterations on the exact Jacobian,
//! the trajectories it writes, the monitor that watches a run (joint limits, lift-off, energy), and the
//! rapier3d engine that steps the same model as an independent cross-check.

pub mod integrator;
pub mod monitor;
pub mod rapier;
pub mod trajectory;
