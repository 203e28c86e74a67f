//! seatdyn — a sagittal-plane multibody simulator of the seated human body under whole-body vibration.
//!
//! The flow is one-way, and so is the module tree (each room imports only from the rooms before it):
//! the sagittal plane ([`planar`]: scalar, pitch rotation, poses) → formats ([`model`]) → mechanics
//! ([`mechanics`]) → analyses ([`analysis`], roads among them) → exposure ([`exposure`], ISO 2631-1),
//! validation ([`validation`], against published data) and ride ([`ride`], a vehicle on a road judged by
//! ISO 2631-1) → outputs ([`output`]). The command-line
//! tool (`src/main.rs`, `src/cli/`) is a thin shell over this library.
//!
//! Conventions (`docs/conventions.md` in the repository): SI units inside, ISO 2631-1 basicentric axes (x forward, y left,
//! z up), the body lives in the x–z plane, pitch is rotation about +y (positive tips +z towards +x).
#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod excitation;
pub mod exposure;
pub mod mechanics;
pub mod model;
pub mod output;
pub mod planar;
pub mod ride;
pub mod validation;
