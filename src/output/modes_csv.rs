//! Mode tables: `mode,frequency_hz,damping_ratio,undamped_frequency_hz` (DESIGN.md), ascending, and an
//! optional long-form table of mode shapes `mode,dof,magnitude,phase_deg,real,imag`.

use std::io::{self, Write};

use super::table::{CsvOut, Num};
use crate::analysis::linear::modes::UndampedMode;
use crate::analysis::Mode;
use crate::model::Model;

/// Writes the mode table.
pub fn write_modes_csv(modes: &[Mode], out: &mut dyn Write) -> io::Result<()> {
    let header = [
        "mode",
        "frequency_hz",
        "damping_ratio",
        "undamped_frequency_hz",
    ];
    let mut out = CsvOut::new(out, &header)?;
    for (i, m) in modes.iter().enumerate() {
        out.row(&[
            &(i + 1),
            &Num(m.frequency_hz),
            &Num(m.damping_ratio),
            &Num(m.undamped_frequency_hz),
        ])?;
    }
    out.finish()
}

/// Writes mode shapes, one row per (mode, coordinate); shapes are scaled so the largest component is 1.
pub fn write_shapes_csv(model: &Model, modes: &[Mode], out: &mut dyn Write) -> io::Result<()> {
    let header = ["mode", "dof", "magnitude", "phase_deg", "real", "imag"];
    let mut out = CsvOut::new(out, &header)?;
    for (i, m) in modes.iter().enumerate() {
        for (d, v) in m.shape.iter().enumerate() {
            let phase = v.im.atan2(v.re).to_degrees();
            out.row(&[
                &(i + 1),
                &model.dofs[d].name,
                &Num(v.norm()),
                &Num(phase),
                &Num(v.re),
                &Num(v.im),
            ])?;
        }
    }
    out.finish()
}

/// Writes the undamped modes: `mode,frequency_hz,omega_squared_per_s2` (√ω²/2π, negative where ω² < 0).
pub fn write_undamped_csv(modes: &[UndampedMode], out: &mut dyn Write) -> io::Result<()> {
    let mut out = CsvOut::new(out, &["mode", "frequency_hz", "omega_squared_per_s2"])?;
    for (i, m) in modes.iter().enumerate() {
        out.row(&[&(i + 1), &Num(m.frequency_hz), &Num(m.omega_squared)])?;
    }
    out.finish()
}

/// Writes the undamped mode shapes, mass-normalised (φᵀMφ = 1), one row per (mode, coordinate):
/// `mode,dof,amplitude` (a node's row is its static deflection).
pub fn write_undamped_shapes_csv(
    model: &Model,
    modes: &[UndampedMode],
    out: &mut dyn Write,
) -> io::Result<()> {
    let mut out = CsvOut::new(out, &["mode", "dof", "amplitude"])?;
    for (i, m) in modes.iter().enumerate() {
        for (d, v) in m.shape.iter().enumerate() {
            out.row(&[&(i + 1), &model.dofs[d].name, &Num(*v)])?;
        }
    }
    out.finish()
}
