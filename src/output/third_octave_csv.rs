//! One-third-octave band levels as CSV (`seatdyn exposure --third-octave`): one row per band, one column
//! per signal (band r.m.s., m/s²).

use std::io::{self, Write};

use crate::exposure::third_octave::BandLevel;

/// Writes band levels of several signals as CSV: `band,centre_hz,lower_hz,upper_hz,<name>...` (m/s²).
pub fn write_csv(
    out: &mut dyn Write,
    names: &[String],
    spectra: &[Vec<BandLevel>],
) -> io::Result<()> {
    write!(out, "band,centre_hz,lower_hz,upper_hz")?;
    for name in names {
        write!(out, ",{name}_rms")?;
    }
    writeln!(out)?;
    let Some(first) = spectra.first() else {
        return Ok(());
    };
    for (i, level) in first.iter().enumerate() {
        write!(
            out,
            "{},{:.6},{:.6},{:.6}",
            level.band, level.centre_hz, level.lower_hz, level.upper_hz
        )?;
        for spectrum in spectra {
            write!(out, ",{:.6e}", spectrum[i].rms)?;
        }
        writeln!(out)?;
    }
    Ok(())
}
