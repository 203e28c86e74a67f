//! Simulation tables: `time_s` then one column per signal, named like the FRF quantities
//! (`a_<sensor>_<x|z|pitch>`, `F_<support>_<x|z>`, `q_<joint>`, `u_<channel>_<dir>`; DESIGN.md).
//! Numbers are in their shortest exact form ([`Num`]). A table can be written whole
//! ([`write_trajectory_csv`]) or row by row as a simulation makes its samples ([`TrajectoryCsv`]), so a
//! long run needs no memory for its samples.

use std::io::{self, Write};

use super::table::CsvOut;
use crate::analysis::time::trajectory::{signal_names, signal_values, Sample, Trajectory};
use crate::model::Model;

/// Writes a whole trajectory as CSV.
pub fn write_trajectory_csv(
    model: &Model,
    traj: &Trajectory,
    out: &mut dyn Write,
) -> io::Result<()> {
    let mut csv = TrajectoryCsv::start(model, out)?;
    for s in &traj.samples {
        csv.row(s)?;
    }
    csv.finish()
}

/// A simulation table being written: the header on [`TrajectoryCsv::start`], then one line per sample.
pub struct TrajectoryCsv<'a> {
    out: CsvOut<'a>,
    values: Vec<f64>,
}

impl<'a> TrajectoryCsv<'a> {
    /// Writes the header of `model`'s table to `out`.
    pub fn start(model: &Model, out: &'a mut dyn Write) -> io::Result<Self> {
        let header: Vec<String> = std::iter::once("time_s".to_string())
            .chain(signal_names(model))
            .collect();
        Ok(TrajectoryCsv {
            out: CsvOut::new(out, &header)?,
            values: Vec::new(),
        })
    }

    /// Writes the line of one sample.
    pub fn row(&mut self, s: &Sample) -> io::Result<()> {
        signal_values(s, &mut self.values);
        self.out
            .numbers(std::iter::once(s.t).chain(self.values.iter().copied()))
    }

    /// Flushes the table: call it after the last row.
    pub fn finish(self) -> io::Result<()> {
        self.out.finish()
    }
}
