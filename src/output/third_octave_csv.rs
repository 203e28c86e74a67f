//! One-third-octave band levels as CSV (`seatdyn exposure --third-octave`): one row per band, one column
//! per signal (band r.m.s., m/s²).

use std::io::{self, Write};

use super::table::CsvOut;
use crate::exposure::third_octave::BandLevel;

/// Writes band levels of several signals as CSV: `band,centre_hz,lower_hz,upper_hz,<name>...` (m/s²).
pub fn write_csv(
    out: &mut dyn Write,
    names: &[String],
    spectra: &[Vec<BandLevel>],
) -> io::Result<()> {
    let header: Vec<String> = ["band", "centre_hz", "lower_hz", "upper_hz"]
        .into_iter()
        .map(str::to_string)
        .chain(names.iter().map(|n| format!("{n}_rms")))
        .collect();
    let mut out = CsvOut::new(out, &header)?;
    let Some(first) = spectra.first() else {
        return out.finish();
    };
    for (i, level) in first.iter().enumerate() {
        let band = [
            level.band.to_string(),
            format!("{:.6}", level.centre_hz),
            format!("{:.6}", level.lower_hz),
            format!("{:.6}", level.upper_hz),
        ];
        let rms = spectra.iter().map(|s| format!("{:.6e}", s[i].rms));
        out.record(band.into_iter().chain(rms))?;
    }
    out.finish()
}
