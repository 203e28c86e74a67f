//! Everything written: CSV and JSON tables, SVG plots, reports, Rerun recordings, MJCF export, batch shard
//! files; atomic writes (`atomic.rs`) and the input guard (`guard.rs`).
//!
//! Outputs: everything the library writes — CSV/JSON tables, SVG plots (plotters), the validation report,
//! fitted postures, Rerun recordings, MJCF — always atomically. The rooms below compute; this one writes.

pub mod atomic;
pub mod check;
pub mod compare_csv;
pub mod finite;
pub mod fitted_posture;
pub mod frf_csv;
pub mod guard;
pub mod html;
pub mod mjcf;
pub mod modes_csv;
pub mod plots;
pub mod recording;
pub mod report;
pub mod ride;
pub mod table;
pub mod third_octave_csv;
pub mod trajectory_csv;
pub mod variants;
