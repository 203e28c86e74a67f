//! ISO 2631-1 on a record: weightings, weighted r.m.s., VDV, MTVV, A(8), comfort and health zones, third
//! octaves.
//!
//! Exposure: the ISO 2631-1 / ISO 8041 evaluation of whole-body vibration that a person receives, from a
//! measured or simulated record or from an FRF: frequency weightings (analytic and digital), the
//! metrics of a weighted signal (a_w, running r.m.s., MTVV, VDV, eVDV, crest factor, MSDV), vector sums and daily
//! exposure (A(8), Directive 2002/44/EC, annex B), comfort (annex C), SEAT and one-third-octave spectra, and
//! a streaming reader that evaluates records of any length in one pass and constant memory.
//!
//! Units: accelerations in m/s² (rad/s² for rotation), VDV in m/s^1.75, MSDV in m/s^1.5, frequencies in Hz at
//! the interfaces (rad/s inside the filter design), durations in s (exposure periods in h).
//! See docs/iso2631.md for the definitions, the filter design and its measured accuracy.
//!
//! It depends on nothing else in the crate (records and signals in, metrics out), so a measured record can
//! be evaluated without a body model; [`crate::validation`] and the CLI use it.

pub mod comfort;
pub mod daily;
pub mod evaluate;
pub mod filter;
pub mod meter;
pub mod metrics;
pub mod record;
pub mod seat;
pub mod sections;
pub mod third_octave;
pub mod weighting;

pub use evaluate::{evaluate_record, ExposureReport, ExposureRequest, SeatSpec, SignalSpec};
pub use filter::WeightingFilter;
pub use meter::WeightedMeter;
pub use metrics::{MetricsAccumulator, SignalMetrics};
pub use record::{RecordError, RecordReader};
pub use seat::{seat_from_frf, seat_from_frf_bands, seat_from_rms};
pub use sections::DigitalDesign;
pub use weighting::{Weighting, ALL_WEIGHTINGS};
