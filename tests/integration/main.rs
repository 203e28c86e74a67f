//! The one integration-test crate (each test binary links the whole dependency tree, so there is one).
//! Each module checks one layer against independent truth.

mod common;

mod architecture;
mod assembly;
mod batches;
mod bushings;
mod closed_form;
mod compare;
mod control;
mod datasets;
mod excitation;
mod fit;
mod fuzz_loaders;
mod hardening;
mod iso2631;
mod lagrange;
mod limits;
mod occupant;
mod published;
mod rapier_engine;
mod recording;
mod recordings;
mod ride;
mod softening;
mod time_domain;
mod tissue_laws;
mod validation;
