//! The magnitude-dependence check: the apparent-mass resonance of the nonlinear body at two vibration
//! magnitudes, estimated as a laboratory does (random vertical seat vibration, H1 apparent mass from the
//! simulated time response), compared with Fairley & Griffin (1989): about 6 Hz at 0.25 m/s² r.m.s. falling
//! to about 4 Hz at 2.0 m/s² r.m.s.
//!
//! A linear body, or one whose only nonlinearity is geometric and unilateral contact that keeps touching,
//! shows no shift; the check then fails, as it should.

use super::checks::CheckResult;
use super::peak::parabolic_peak;
use super::targets::{SofteningTarget, Targets};
use crate::analysis::estimation::measured_frf::{measure, MeasureError, MeasureOptions};
use crate::analysis::time::integrator::SimulationError;
use crate::excitation::{ExcitationError, Excitations, RandomVibration, Signal};
use crate::mechanics::System;
use crate::model::{InputId, QuantityId};

/// How the two laboratory runs are made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SofteningTest {
    /// The two r.m.s. magnitudes (m/s²), low then high.
    pub magnitudes: [f64; 2],
    /// Band of the Gaussian random vibration (Hz).
    pub band: (f64, f64),
    /// Simulated seconds per run.
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// Welch segment (s): the frequency resolution is its inverse.
    pub segment: f64,
    /// Initial seconds discarded.
    pub settle: f64,
    /// Seed of the random signal (the same signal shape at both magnitudes).
    pub seed: u64,
}

impl Default for SofteningTest {
    /// Fairley & Griffin's magnitudes, 0.5–20 Hz, 120 s at 4 ms (the integrator's steady-state error at
    /// 5 Hz is below 0.1 % at this step), 8 s segments (0.125 Hz resolution, 14 averages).
    fn default() -> Self {
        SofteningTest {
            magnitudes: Targets::shipped()
                .softening()
                .expect(
                    "the shipped targets.yaml holds magnitude_softening (a unit test parses it)",
                )
                .magnitudes_rms,
            band: (0.5, 20.0),
            duration: 120.0,
            dt: 4e-3,
            segment: 8.0,
            settle: 4.0,
            seed: 1,
        }
    }
}

/// The estimated resonance at one magnitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resonance {
    /// Frequency of the |AM_seat_pan_z| peak, refined by the parabola through the largest bin and its neighbours (Hz).
    pub frequency_hz: f64,
    /// |AM| at the peak, from the same parabola (kg).
    pub magnitude: f64,
    /// Smallest coherence in the band.
    pub min_coherence: f64,
}

/// Why the resonance at one magnitude could not be estimated.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SofteningError {
    /// The check excites the seat vertically; this posture cannot be.
    #[error("the posture has no input `seat:z`")]
    NoSeatInput,
    /// The test's band, magnitude or seed make no random signal.
    #[error(transparent)]
    Excitation(#[from] ExcitationError),
    /// The nonlinear run failed at magnitude `rms`.
    #[error("the simulation at {rms} m/s² failed: {source}")]
    Simulation {
        /// The magnitude of the failed run (m/s² r.m.s.).
        rms: f64,
        /// Why it failed.
        source: SimulationError,
    },
    /// The run made no H1 estimate (record too short for the segment).
    #[error(transparent)]
    Measurement(MeasureError),
    /// The check reads the seat pan's apparent mass; this posture has none.
    #[error("the posture has no `seat_pan` support")]
    NoSeatPan,
    /// No estimate frequency lies in the test's band.
    #[error("no frequencies in the band")]
    EmptyBand,
}

/// The H1 apparent-mass resonance of `sys` under seat:z random vibration of `rms` m/s².
pub fn resonance(
    sys: &System,
    test: &SofteningTest,
    rms: f64,
) -> Result<Resonance, SofteningError> {
    let model = &sys.model;
    let input = model
        .find_input(&InputId::SEAT_Z)
        .ok_or(SofteningError::NoSeatInput)?;
    let vibration = RandomVibration::new(test.band, rms, test.seed);
    let signal = Signal::random(&vibration)?;
    let exc = Excitations::single(model, input, signal);
    let opts = MeasureOptions {
        duration: test.duration,
        dt: test.dt,
        settle: test.settle,
        segment: test.segment,
        band: test.band,
    };
    let est = measure(sys, &exc, &opts, &mut |_| {}).map_err(|e| match e {
        MeasureError::Simulation(source) => SofteningError::Simulation { rms, source },
        other => SofteningError::Measurement(other),
    })?;
    let am = QuantityId::AM_SEAT_PAN_Z.to_string();
    let q = est
        .names
        .iter()
        .position(|n| *n == am)
        .ok_or(SofteningError::NoSeatPan)?;
    let mag: Vec<f64> = est.values[q].iter().map(|z| z.norm()).collect();
    if mag.is_empty() {
        return Err(SofteningError::EmptyBand);
    }
    let (frequency_hz, magnitude, _) = parabolic_peak(&est.frequencies_hz, &mag);
    Ok(Resonance {
        frequency_hz,
        magnitude,
        min_coherence: est.coherence[q].iter().copied().fold(1.0, f64::min),
    })
}

/// The `magnitude_softening` check on `sys` (normally the posture `normal-no-backrest`, the condition of
/// Fairley & Griffin). Passes when the resonance falls by 1 to 3 Hz from the low to the high magnitude
/// (the source reports about 2 Hz; the tolerance is ours).
pub fn magnitude_softening(sys: &System, test: &SofteningTest) -> CheckResult {
    let [lo, hi] = test.magnitudes;
    let target = match Targets::shipped().softening() {
        Ok(t) => t,
        Err(e) => return not_computed(&sys.model.name, e.to_string(), true),
    };
    let mut r = CheckResult {
        id: "magnitude_softening".into(),
        posture: sys.model.name.clone(),
        quantity: format!(
            "H1 AM resonance at {hi} minus that at {lo} m/s2 r.m.s. (Hz; nonlinear time domain)"
        ),
        measured: f64::NAN,
        target: format!(
            "{}, passes within {} to {} Hz{} (tolerance ours)",
            target_text(&target),
            target.shift_hz[1],
            target.shift_hz[0],
            target.min_coherence.map_or(String::new(), |c| format!(
                " with coherence >= {c} over the band"
            ))
        ),
        applicable: true,
        passed: false,
        note: String::new(),
    };
    match (resonance(sys, test, lo), resonance(sys, test, hi)) {
        (Ok(a), Ok(b)) => {
            r.measured = b.frequency_hz - a.frequency_hz;
            // A shift measured on incoherent estimates is no laboratory result: the coherence must hold too.
            let coherent = target
                .min_coherence
                .is_none_or(|c| a.min_coherence >= c && b.min_coherence >= c);
            r.passed = coherent && (target.shift_hz[0]..=target.shift_hz[1]).contains(&r.measured);
            r.note = format!(
                "{lo} m/s2: {:.2} Hz ({:.1} kg), {hi} m/s2: {:.2} Hz ({:.1} kg); min coherence {:.3}/{:.3}; {} s at dt {} s, {} s segments",
                a.frequency_hz,
                a.magnitude,
                b.frequency_hz,
                b.magnitude,
                a.min_coherence,
                b.min_coherence,
                test.duration,
                test.dt,
                test.segment
            );
        }
        (Err(e), _) | (_, Err(e)) => r.note = e.to_string(),
    }
    r
}

/// The posture the softening check runs on: Fairley & Griffin's condition (normal upright, no backrest).
pub const SOFTENING_POSTURE: &str = "normal-no-backrest";

/// The `magnitude_softening` check on the posture [`SOFTENING_POSTURE`] among `systems`, or a row saying
/// it is not applicable when that posture is not in the run.
pub fn softening_check(systems: &[&System]) -> CheckResult {
    match systems.iter().find(|s| s.model.name == SOFTENING_POSTURE) {
        Some(sys) => magnitude_softening(sys, &SofteningTest::default()),
        None => not_computed(
            "*",
            format!("not applicable (runs on the posture `{SOFTENING_POSTURE}`, not in this run)"),
            false,
        ),
    }
}

/// `-2 Hz (about 6 Hz to 4 Hz)`: the source's shift and resonances.
fn target_text(t: &SofteningTarget) -> String {
    let [f_lo, f_hi] = t.frequencies_hz;
    format!("{} Hz (about {f_lo} Hz to {f_hi} Hz)", f_hi - f_lo)
}

/// The row of a softening check that was not computed: not applicable (`applicable` false) or failed
/// because its target is unusable.
fn not_computed(posture: &str, note: String, applicable: bool) -> CheckResult {
    let target = Targets::shipped().softening();
    let [lo, hi] = target.as_ref().map_or([f64::NAN; 2], |t| t.magnitudes_rms);
    CheckResult {
        id: "magnitude_softening".into(),
        posture: posture.into(),
        quantity: format!(
            "H1 AM resonance at {hi:?} minus that at {lo:?} m/s2 r.m.s. (Hz; nonlinear time domain)"
        ),
        measured: f64::NAN,
        target: target.as_ref().map(target_text).unwrap_or_default(),
        applicable,
        passed: false,
        note,
    }
}
