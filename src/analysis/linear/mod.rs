//! The linear model about the static equilibrium and what is computed from it: the exact linearisation
//! (dual numbers, gravity's and the preloads' geometric stiffness), the state matrix and its
//! eigendecomposition, frequency responses (direct and modal), modes, the stability check, frequency grids,
//! and controller tuning (an analysis of the closed loop's linearisation).

pub mod eigen;
pub mod frequencies;
pub mod frf;
pub mod linearisation;
pub mod modes;
pub mod stability;
pub mod tune;
