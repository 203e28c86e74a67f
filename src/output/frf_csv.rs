//! FRF tables: long-form CSV, one row per (input, frequency, quantity), columns
//! `input,frequency_hz,quantity,magnitude,phase_deg,real,imag` (DESIGN.md). Phase is in degrees and
//! unwrapped along frequency for each (input, quantity), so curves plot without 360° jumps.

use std::io::{self, Write};

use super::table::{CsvOut, Num};
use crate::analysis::Frf;

/// The CSV header.
pub const FRF_HEADER: &str = "input,frequency_hz,quantity,magnitude,phase_deg,real,imag";

/// Unwrapped phase (degrees) of a sequence of complex values.
pub fn unwrapped_phase_deg(values: &[nalgebra::Complex<f64>]) -> Vec<f64> {
    let mut out = Vec::with_capacity(values.len());
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for v in values {
        let raw = v.im.atan2(v.re).to_degrees();
        if let Some(p) = prev {
            let mut x = raw + offset;
            while x - p > 180.0 {
                offset -= 360.0;
                x -= 360.0;
            }
            while x - p < -180.0 {
                offset += 360.0;
                x += 360.0;
            }
        }
        let x = raw + offset;
        out.push(x);
        prev = Some(x);
    }
    out
}

/// Writes `frf` as long-form CSV.
pub fn write_frf_csv(frf: &Frf, out: &mut dyn Write) -> io::Result<()> {
    let header: Vec<&str> = FRF_HEADER.split(',').collect();
    let mut out = CsvOut::new(out, &header)?;
    let nq = frf.quantities.len();
    for (i, input) in frf.input_ids.iter().enumerate() {
        let phases: Vec<Vec<f64>> = (0..nq)
            .map(|q| unwrapped_phase_deg(frf.get(i, q)))
            .collect();
        for (f, freq) in frf.frequencies_hz.iter().enumerate() {
            for (q, quantity) in frf.quantities.iter().enumerate() {
                let v = frf.get(i, q)[f];
                out.row(&[
                    input,
                    &Num(*freq),
                    &quantity.name,
                    &Num(v.norm()),
                    &Num(phases[q][f]),
                    &Num(v.re),
                    &Num(v.im),
                ])?;
            }
        }
    }
    out.finish()
}

/// Writes an estimated FRF in the same long form plus a `coherence` column.
pub fn write_measured_csv(
    m: &crate::analysis::estimation::measured_frf::MeasuredFrf,
    out: &mut dyn Write,
) -> io::Result<()> {
    let header: Vec<&str> = FRF_HEADER.split(',').chain(["coherence"]).collect();
    let mut out = CsvOut::new(out, &header)?;
    let phases: Vec<Vec<f64>> = m.values.iter().map(|v| unwrapped_phase_deg(v)).collect();
    for (f, freq) in m.frequencies_hz.iter().enumerate() {
        for (q, name) in m.names.iter().enumerate() {
            let v = m.values[q][f];
            out.row(&[
                &m.input,
                &Num(*freq),
                name,
                &Num(v.norm()),
                &Num(phases[q][f]),
                &Num(v.re),
                &Num(v.im),
                &Num(m.coherence[q][f]),
            ])?;
        }
    }
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn phase_is_unwrapped_through_minus_180() {
        let v: Vec<Complex<f64>> = [170.0f64, 179.0, -179.0, -170.0]
            .iter()
            .map(|d| Complex::from_polar(1.0, d.to_radians()))
            .collect();
        let p = unwrapped_phase_deg(&v);
        assert!(
            (p[2] - 181.0).abs() < 1e-9 && (p[3] - 190.0).abs() < 1e-9,
            "{p:?}"
        );
    }
}
