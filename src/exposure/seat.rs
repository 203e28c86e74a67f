//! SEAT, the seat effective amplitude transmissibility (Griffin): the weighted r.m.s. acceleration on the seat
//! over the weighted r.m.s. acceleration on the floor. A ratio (1 = 100 %): below 1 the seat isolates, above 1 it
//! amplifies the vibration as the occupant feels it.

use super::weighting::Weighting;

/// Why a SEAT value could not be computed from spectra.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SeatError {
    /// Arrays of one spectrum have different lengths.
    #[error("{what}: {a} frequencies but {b} values\n  hint: give one value per frequency")]
    LengthMismatch {
        /// Which spectrum.
        what: &'static str,
        /// Number of frequencies.
        a: usize,
        /// Number of values.
        b: usize,
    },
    /// Frequencies are not strictly increasing and positive.
    #[error("{what}: frequencies must be positive and strictly increasing (at index {index})")]
    NotIncreasing {
        /// Which spectrum.
        what: &'static str,
        /// Index of the first offending frequency.
        index: usize,
    },
    /// The input spectrum reaches outside the FRF's frequency range.
    #[error("input spectrum at {f_hz} Hz is outside the FRF's range {lo_hz}–{hi_hz} Hz\n  hint: compute the FRF over the whole band of the input spectrum")]
    OutOfRange {
        /// The offending frequency, Hz.
        f_hz: f64,
        /// Lowest FRF frequency, Hz.
        lo_hz: f64,
        /// Highest FRF frequency, Hz.
        hi_hz: f64,
    },
    /// The weighted floor vibration is zero, so the ratio is undefined.
    #[error("the weighted input spectrum is zero\n  hint: the input spectrum needs energy where the weighting passes")]
    ZeroInput,
}

/// SEAT from two weighted r.m.s. values, seat over floor (both m/s², same weighting).
pub fn seat_from_rms(seat_a_w: f64, floor_a_w: f64) -> f64 {
    seat_a_w / floor_a_w
}

/// SEAT from a transmissibility magnitude |H(f)| (floor to seat, dimensionless, at `frf_freqs_hz`) and the floor's
/// acceleration PSD G(f) ((m/s²)²/Hz at `input_psd_freqs_hz`):
/// SEAT = [∫ |H|² |W|² G df / ∫ |W|² G df]^½, trapezoidal over the PSD's frequencies, |H| interpolated linearly.
pub fn seat_from_frf(
    frf_freqs_hz: &[f64],
    frf_mag: &[f64],
    input_psd_freqs_hz: &[f64],
    input_psd: &[f64],
    weighting: Weighting,
) -> Result<f64, SeatError> {
    check_spectrum("FRF", frf_freqs_hz, frf_mag)?;
    check_spectrum("input PSD", input_psd_freqs_hz, input_psd)?;
    let (mut seat, mut floor) = (0.0, 0.0);
    let mut prev: Option<(f64, f64, f64)> = None;
    for (&f, &g) in input_psd_freqs_hz.iter().zip(input_psd) {
        let h = interpolate(frf_freqs_hz, frf_mag, f)?;
        let w2 = weighting.magnitude(f).powi(2);
        let (floor_density, seat_density) = (w2 * g, h * h * w2 * g);
        if let Some((f0, fl0, s0)) = prev {
            floor += 0.5 * (fl0 + floor_density) * (f - f0);
            seat += 0.5 * (s0 + seat_density) * (f - f0);
        }
        prev = Some((f, floor_density, seat_density));
    }
    if floor <= 0.0 {
        return Err(SeatError::ZeroInput);
    }
    Ok((seat / floor).sqrt())
}

/// SEAT from |H(f)| and a one-third-octave input spectrum: band r.m.s. accelerations a_b (m/s²) at band centres
/// f_b (Hz): SEAT = [Σ |H(f_b)|² |W(f_b)|² a_b² / Σ |W(f_b)|² a_b²]^½.
pub fn seat_from_frf_bands(
    frf_freqs_hz: &[f64],
    frf_mag: &[f64],
    band_centres_hz: &[f64],
    band_rms: &[f64],
    weighting: Weighting,
) -> Result<f64, SeatError> {
    check_spectrum("FRF", frf_freqs_hz, frf_mag)?;
    check_spectrum("band spectrum", band_centres_hz, band_rms)?;
    let (mut seat, mut floor) = (0.0, 0.0);
    for (&f, &a) in band_centres_hz.iter().zip(band_rms) {
        let h = interpolate(frf_freqs_hz, frf_mag, f)?;
        let weighted = (weighting.magnitude(f) * a).powi(2);
        floor += weighted;
        seat += h * h * weighted;
    }
    if floor <= 0.0 {
        return Err(SeatError::ZeroInput);
    }
    Ok((seat / floor).sqrt())
}

fn check_spectrum(what: &'static str, f: &[f64], v: &[f64]) -> Result<(), SeatError> {
    if f.len() != v.len() {
        return Err(SeatError::LengthMismatch {
            what,
            a: f.len(),
            b: v.len(),
        });
    }
    if let Some(index) =
        (0..f.len()).find(|&i| f[i].is_nan() || f[i] <= 0.0 || (i > 0 && f[i] <= f[i - 1]))
    {
        return Err(SeatError::NotIncreasing { what, index });
    }
    Ok(())
}

/// |H| at `f` by linear interpolation between the FRF's points (exact at a point).
fn interpolate(freqs: &[f64], mag: &[f64], f: f64) -> Result<f64, SeatError> {
    let (lo, hi) = (freqs[0], freqs[freqs.len() - 1]);
    let tolerance = 1e-9 * hi;
    if f < lo - tolerance || f > hi + tolerance {
        return Err(SeatError::OutOfRange {
            f_hz: f,
            lo_hz: lo,
            hi_hz: hi,
        });
    }
    let i = freqs.partition_point(|&x| x < f);
    if i == 0 {
        return Ok(mag[0]);
    }
    if i == freqs.len() {
        return Ok(mag[freqs.len() - 1]);
    }
    let t = (f - freqs[i - 1]) / (freqs[i] - freqs[i - 1]);
    Ok(mag[i - 1] + t * (mag[i] - mag[i - 1]))
}
