//! Simulation tables: `time_s` then one column per signal, named like the FRF quantities
//! (`a_<sensor>_<x|z|pitch>`, `F_<support>_<x|z>`, `q_<joint>`, `u_<channel>_<dir>`; DESIGN.md).

use std::io::{self, Write};

use super::table::Num;
use crate::analysis::trajectory::{signal_names, signal_values, Trajectory};
use crate::model::Model;

/// Writes a trajectory as CSV (numbers in their shortest exact form, [`Num`]).
pub fn write_trajectory_csv(
    model: &Model,
    traj: &Trajectory,
    out: &mut dyn Write,
) -> io::Result<()> {
    write!(out, "time_s")?;
    for name in signal_names(model) {
        write!(out, ",{name}")?;
    }
    writeln!(out)?;
    let mut row = Vec::new();
    for s in &traj.samples {
        signal_values(s, &mut row);
        write!(out, "{}", Num(s.t))?;
        for v in &row {
            write!(out, ",{}", Num(*v))?;
        }
        writeln!(out)?;
    }
    Ok(())
}
