//! FRFs estimated from a simulated time response, as a laboratory measures them: H1 (Welch) of every
//! sensor acceleration and support force against one input's acceleration, with coherence. For a linear
//! body it converges to [`crate::analysis::linear::frf`]'s result; for a nonlinear one (lift-off, softening springs) it is
//! the response at that vibration magnitude.

use nalgebra::Complex;

use crate::analysis::estimation::spectral::{h1_estimate, SpectralError};
use crate::analysis::linear::frf::{quantities, QuantityKind};
use crate::analysis::time::integrator::{simulate, SimulationError, SimulationOptions};
use crate::analysis::time::trajectory::Trajectory;
use crate::excitation::{ExcitationError, Excitations};
use crate::mechanics::System;
use crate::model::Model;

/// Bins whose input power is below this fraction of the band's strongest carry no estimate (10⁻⁶ is
/// 60 dB down: far below a broadband laboratory signal, far above round-off between the lines of a sine).
const MIN_RELATIVE_INPUT_POWER: f64 = 1e-6;

/// How a laboratory-style FRF measurement is made: the run, and the H1 estimate from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasureOptions {
    /// Simulated time (s).
    pub duration: f64,
    /// Time step (s) of the nonlinear integrator (its other options at their defaults).
    pub dt: f64,
    /// Initial time discarded as transient (s).
    pub settle: f64,
    /// Welch segment length (s): the frequency resolution is its inverse.
    pub segment: f64,
    /// The band kept (Hz).
    pub band: (f64, f64),
}

/// Why a measurement could not be made.
#[derive(Debug, Clone, thiserror::Error)]
pub enum MeasureError {
    /// Nothing to measure against: no input has a signal.
    #[error("the excitation excites no input (give one `CHANNEL:DIR=KIND(...)`)")]
    NoExcitation,
    /// The nonlinear simulation failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// A measured excitation's file could not be read again during the run.
    #[error(transparent)]
    Excitation(#[from] ExcitationError),
    /// The record is too short or the segment too long for an estimate.
    #[error(transparent)]
    Spectral(#[from] SpectralError),
}

/// "Excitation → simulate → H1": runs `sys` from its equilibrium under `exc` and estimates every
/// quantity's FRF against the first excited input, as a laboratory measures it. `progress` is called
/// with the simulated time (s).
pub fn measure(
    sys: &System,
    exc: &Excitations,
    opts: &MeasureOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<MeasuredFrf, MeasureError> {
    let input = exc
        .signals()
        .iter()
        .position(|s| s.is_some())
        .ok_or(MeasureError::NoExcitation)?;
    let run = SimulationOptions {
        duration: opts.duration,
        dt: opts.dt,
        ..Default::default()
    };
    let traj = simulate(sys, &|t, u, ud, udd| exc.at(t, u, ud, udd), &run, progress);
    exc.check_read()?;
    let traj = traj?;
    let (settle, segment, band) = (opts.settle, opts.segment, opts.band);
    Ok(estimate(&sys.model, &traj, input, settle, segment, band)?)
}

/// An estimated FRF: one row per quantity (named as in [`crate::analysis::linear::frf`]), with coherence.
#[derive(Debug, Clone)]
pub struct MeasuredFrf {
    /// The input (`seat:z`).
    pub input: String,
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Quantity names, `T_*`, `AM_*`, `DPMI_*`.
    pub names: Vec<String>,
    /// H1 per quantity and frequency.
    pub values: Vec<Vec<Complex<f64>>>,
    /// Coherence per quantity and frequency.
    pub coherence: Vec<Vec<f64>>,
    /// Segments averaged.
    pub segments: usize,
}

/// Estimates every quantity's FRF against model input `input` from `traj` (uniformly sampled), skipping
/// the first `settle_s` seconds, with Welch segments of `segment_s` seconds, keeping `band` (Hz).
pub fn estimate(
    model: &Model,
    traj: &Trajectory,
    input: usize,
    settle_s: f64,
    segment_s: f64,
    band: (f64, f64),
) -> Result<MeasuredFrf, SpectralError> {
    let kept: Vec<_> = traj.samples.iter().filter(|s| s.t >= settle_s).collect();
    let fs = if kept.len() > 1 {
        (kept.len() - 1) as f64 / (kept[kept.len() - 1].t - kept[0].t)
    } else {
        1.0
    };
    let x: Vec<f64> = kept.iter().map(|s| s.udd[input]).collect();
    let qs = quantities(model);
    let ns = model.sensors.len();
    // Raw outputs: 3 accelerations per sensor, then 2 forces per support (as the FRF rows).
    let mut raw: Vec<Vec<f64>> = Vec::new();
    for si in 0..ns {
        for d in 0..3 {
            raw.push(kept.iter().map(|s| s.sensor_accelerations[si][d]).collect());
        }
    }
    for p in 0..model.supports.len() {
        for d in 0..2 {
            raw.push(kept.iter().map(|s| s.support_forces[p][d]).collect());
        }
    }
    let segment = (segment_s * fs).round() as usize;
    let e = h1_estimate(&x, &raw, fs, segment)?;
    let in_band = |k: &usize| (band.0..=band.1).contains(&e.frequencies_hz[*k]);
    // H1 = Gxy/Gxx means nothing where the input has no power (a sine excites one bin): such bins are
    // left out rather than reported as huge ratios of round-off.
    let strongest = (0..e.frequencies_hz.len())
        .filter(in_band)
        .map(|k| e.input_power[k])
        .fold(0.0, f64::max);
    let keep: Vec<usize> = (0..e.frequencies_hz.len())
        .filter(in_band)
        .filter(|&k| e.input_power[k] >= MIN_RELATIVE_INPUT_POWER * strongest)
        .collect();
    let (mut names, mut values, mut coherence) = (Vec::new(), Vec::new(), Vec::new());
    for q in &qs {
        let (row, impedance) = match q.kind {
            QuantityKind::Transmissibility { sensor, direction } => {
                (3 * sensor + direction.index(), false)
            }
            QuantityKind::ApparentMass { support, direction } => {
                (3 * ns + 2 * support + direction.index(), false)
            }
            QuantityKind::Impedance { support, direction } => {
                (3 * ns + 2 * support + direction.index(), true)
            }
        };
        names.push(q.name.clone());
        values.push(
            keep.iter()
                .map(|&k| {
                    let h = e.h1[row][k];
                    if impedance {
                        h * Complex::new(0.0, 2.0 * std::f64::consts::PI * e.frequencies_hz[k])
                    } else {
                        h
                    }
                })
                .collect(),
        );
        coherence.push(keep.iter().map(|&k| e.coherence[row][k]).collect());
    }
    Ok(MeasuredFrf {
        input: model.input_name(input),
        frequencies_hz: keep.iter().map(|&k| e.frequencies_hz[k]).collect(),
        names,
        values,
        coherence,
        segments: e.segments,
    })
}
