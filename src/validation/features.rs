//! Features of a posture's linear response under vertical seat vibration (`seat:z`): the apparent-mass
//! and seat-to-head peaks, the low-frequency and static apparent mass, and the 1-DoF fit. The fit's
//! targets and `seatdyn compare` read them.

use crate::analysis::linear::eigen::C64;
use crate::analysis::{frequency_response, linearise, Frf, FrfError, LinearModel, Method};
use crate::mechanics::System;
use crate::model::{InputId, Model, QuantityId};
use crate::validation::one_dof::fit_1dof;
use crate::validation::peak::parabolic_peak;

/// Why a posture's features cannot be computed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FeatureError {
    /// The posture is not excited vertically at the seat.
    #[error("the posture has no input `seat:z` (the targets are for vertical seat vibration)")]
    NoSeatInput,
    /// The FRF cannot be computed.
    #[error("no frequency response: {0}")]
    NoResponse(#[from] FrfError),
    /// The posture has no seat pan.
    #[error("the posture has no `seat_pan` support")]
    NoSeatPan,
    /// The FRF lacks the seat-pan apparent mass.
    #[error("the FRF has no AM_seat_pan_z under seat:z")]
    NoApparentMass,
}

/// Features of a posture's linear model under `seat:z`, as the targets and `seatdyn compare` use them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// Frequency of the |AM_seat_pan_z| peak (Hz), parabolic interpolation between grid points.
    pub am_peak_hz: f64,
    /// |AM_seat_pan_z| at the peak (kg).
    pub am_peak_kg: f64,
    /// |AM_seat_pan_z| at the lowest grid frequency, 0.5 Hz (kg).
    pub am_low_kg: f64,
    /// Static seat-pan load / g (kg).
    pub am_static_kg: f64,
    /// Frequency of the |T_head_z| peak (Hz); NaN without a `head` sensor.
    pub stht_peak_hz: f64,
    /// |T_head_z| at the peak; NaN without a `head` sensor.
    pub stht_peak: f64,
    /// 1-DoF fit ([`fit_1dof`]) of AM normalised at 0.5 Hz: f0 (Hz); NaN when not computed.
    pub f0_hz: f64,
    /// 1-DoF fit: damping ratio; NaN when not computed.
    pub zeta: f64,
}

/// The features of `sys` on `freqs` (which must start at 0.5 Hz); the 1-DoF fit (a few ms) only when
/// `with_1dof`. Errors when the model has no `seat:z` input or `seat_pan` support.
pub fn features(sys: &System, freqs: &[f64], with_1dof: bool) -> Result<Features, FeatureError> {
    let m = &sys.model;
    let input = m
        .find_input(&InputId::SEAT_Z)
        .ok_or(FeatureError::NoSeatInput)?;
    let lin = linearise(sys);
    let frf = frequency_response(m, &lin, freqs, &[input], Method::Auto)?;
    features_of(m, &lin, &frf, with_1dof)
}

/// The features from an FRF that holds input `seat:z` (its grid must start at 0.5 Hz).
pub fn features_of(
    m: &Model,
    lin: &LinearModel,
    frf: &Frf,
    with_1dof: bool,
) -> Result<Features, FeatureError> {
    let freqs = &frf.frequencies_hz;
    let pan = m.find_support("seat_pan").ok_or(FeatureError::NoSeatPan)?;
    let am = frf
        .find(&InputId::SEAT_Z, &QuantityId::AM_SEAT_PAN_Z)
        .ok_or(FeatureError::NoApparentMass)?;
    let mag = |h: &[C64]| h.iter().map(|z| z.norm()).collect::<Vec<_>>();
    let peak = |h: &[C64]| {
        let (f, v, _) = parabolic_peak(freqs, &mag(h));
        (f, v)
    };
    let (am_peak_hz, am_peak_kg) = peak(am);
    let (stht_peak_hz, stht_peak) = frf
        .find(&InputId::SEAT_Z, &QuantityId::T_HEAD_Z)
        .map_or((f64::NAN, f64::NAN), peak);
    let (f0_hz, zeta) = if with_1dof {
        let n: Vec<C64> = am.iter().map(|z| z / am[0]).collect();
        let f = fit_1dof(freqs, &n);
        (f.f0_hz, f.zeta)
    } else {
        (f64::NAN, f64::NAN)
    };
    Ok(Features {
        am_peak_hz,
        am_peak_kg,
        am_low_kg: am[0].norm(),
        am_static_kg: lin.static_forces[pan][1] / m.gravity,
        stht_peak_hz,
        stht_peak,
        f0_hz,
        zeta,
    })
}
