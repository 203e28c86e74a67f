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
pub mod peak;
pub mod sensitivity;
pub mod softening;
pub mod targets;
