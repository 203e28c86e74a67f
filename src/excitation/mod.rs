//! The prescribed motion of the inputs: sine, sweep, random, pulse, a measured record (`kind.rs` lists the
//! kinds, `spec.rs` reads their keys), with their ramps and closed forms. It knows the model's inputs,
//! nothing of how the body answers.
//!
//! Excitation signals: the prescribed motion of each model input (seat frame; m or rad), from
//! `--excitation CHANNEL:DIR=KIND(key=value,...)` specs.
//!
//! Every signal gives displacement, velocity and acceleration that are mutually consistent (v = ḋ and
//! a = v̇ exactly, up to round-off) and start from rest (d = v = a = 0 at t = 0, a continuous). Periodic
//! kinds define the displacement as W(t)·D(t), D the exact double integral of the nominal acceleration and
//! W a smooth C³ ramp, and differentiate analytically: no drift by construction, and once W = 1 the
//! acceleration is exactly the nominal one. See docs/excitation.md for the syntax, units and accuracies.
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use seatdyn::excitation::Excitations;
//! let model = seatdyn::model::Model::load("postures/example-upright.yaml")?;
//! let specs = vec!["seat:z=sine(freq=4,accel=1.0)".to_string()];
//! let ex = Excitations::parse(&specs, &model, std::path::Path::new("."))?;
//! let n = model.inputs.len();
//! let (mut u, mut ud, mut udd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
//! ex.at(1.25, &mut u, &mut ud, &mut udd);
//! # Ok(()) }
//! ```

mod closed_form;
mod error;
mod kind;
pub(crate) mod random;
mod record;
mod spec;
mod taper;

use std::path::{Path, PathBuf};

pub use closed_form::{PulseShape, SweepLaw};
pub use error::ExcitationError;
pub use kind::Kind as ExcitationKind;
pub use random::DEFAULT_PERIOD as RANDOM_DEFAULT_PERIOD;

use closed_form::{Pulse, Sine, Sweep};
use random::RandomTable;
use record::Record;
use spec::{Args, Range};
use taper::Taper;

use crate::model::Model;

/// Periods of the lowest frequency in a default ramp.
const RAMP_PERIODS: f64 = 2.0;

/// Points along a ramp at which [`Signal::ramp_warning`] evaluates the taper's terms.
const RAMP_SAMPLES: usize = 200;

/// The unit of an input acceleration, for messages.
const ACCELERATION_UNIT: &str = "m/s², rad/s² for pitch";

/// Band-limited Gaussian random vibration given by value: what `random(band=A:B,rms=R,seed=S,...)` says
/// (see the `random` module for the signal). For a program that builds its excitation itself rather
/// than from a `--excitation` text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomVibration {
    /// The band (A, B) in Hz, 0 < A < B: every frequency of the record's grid in it has equal power.
    pub band: (f64, f64),
    /// The r.m.s. acceleration over a period (m/s², rad/s² for a pitch input).
    pub rms: f64,
    /// Seed of the random phases: the same seed gives the same signal shape at any rms.
    pub seed: u64,
    /// Length of the signal (s), ramped out at its end; endless (repeating every
    /// [`RANDOM_DEFAULT_PERIOD`] s) when `None`.
    pub duration: Option<f64>,
    /// Length of the ramp from rest (s); two periods of the band's lowest frequency when `None`.
    pub ramp: Option<f64>,
}

impl RandomVibration {
    /// Endless random vibration over `band` (Hz) of `rms` m/s² from `seed`, with the default ramp.
    pub fn new(band: (f64, f64), rms: f64, seed: u64) -> Self {
        RandomVibration {
            band,
            rms,
            seed,
            duration: None,
            ramp: None,
        }
    }

    /// The `random(...)` text that says the same (quoted in errors, returned by [`Signal::spec`]).
    pub fn spec(&self) -> String {
        let (lo, hi) = self.band;
        let mut text = format!("random(band={lo}:{hi},rms={},seed={}", self.rms, self.seed);
        if let Some(d) = self.duration {
            text += &format!(",duration={d}");
        }
        if let Some(r) = self.ramp {
            text += &format!(",ramp={r}");
        }
        text + ")"
    }

    /// Checks each value's range as the `random(...)` parser does, with the same messages.
    fn check(&self, spec: &str) -> Result<(), ExcitationError> {
        let bad = |key: &str, value: String, expected: String| ExcitationError::BadValue {
            spec: spec.to_string(),
            key: key.to_string(),
            value,
            expected,
        };
        let (lo, hi) = self.band;
        if !spec::band_accepts(self.band) {
            return Err(bad("band", format!("{lo}:{hi}"), spec::band_expected("Hz")));
        }
        if !Range::NonNegative.accepts(self.rms) {
            let expected = Range::NonNegative.expected(ACCELERATION_UNIT);
            return Err(bad("rms", self.rms.to_string(), expected));
        }
        for (key, value) in [("duration", self.duration), ("ramp", self.ramp)] {
            if let Some(v) = value.filter(|v| !Range::Positive.accepts(*v)) {
                return Err(bad(key, v.to_string(), Range::Positive.expected("s")));
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Sine(Sine),
    Sweep(Sweep),
    Random {
        table: RandomTable,
        taper: Taper,
        duration: Option<f64>,
    },
    Pulse(Pulse),
    File {
        /// The CSV file it was read from.
        path: PathBuf,
        record: Record,
        taper: Taper,
    },
}

/// One input's prescribed motion: displacement, velocity, acceleration as functions of time.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    spec: String,
    kind: Kind,
}

impl Signal {
    /// Parses `KIND(key=value,...)`; relative file paths are resolved against `base_dir`.
    pub fn parse(text: &str, base_dir: &Path) -> Result<Signal, ExcitationError> {
        Self::parse_in(text, text, base_dir)
    }

    /// Parses `text`, quoting `spec` (the whole `--excitation` value) in errors.
    fn parse_in(spec: &str, text: &str, base_dir: &Path) -> Result<Signal, ExcitationError> {
        let args = Args::parse(spec, text)?;
        let kind = match args.kind {
            ExcitationKind::Sine => parse_sine(&args)?,
            ExcitationKind::Sweep => parse_sweep(&args)?,
            ExcitationKind::Random => parse_random(&args)?,
            ExcitationKind::Pulse => parse_pulse(&args)?,
            ExcitationKind::File => parse_file(&args, base_dir)?,
        };
        Ok(Signal {
            spec: text.trim().to_string(),
            kind,
        })
    }

    /// Band-limited Gaussian random vibration, given by value: the same signal as the text
    /// [`RandomVibration::spec`] parses to, and the same errors.
    pub fn random(random: &RandomVibration) -> Result<Signal, ExcitationError> {
        let spec = random.spec();
        random.check(&spec)?;
        let kind = random_kind(&spec, random)?;
        Ok(Signal { spec, kind })
    }

    /// Displacement, velocity and acceleration [d, v, a] at time t (s): m, m/s, m/s² (rad, rad/s, rad/s²
    /// for a pitch input). Zero before t = 0.
    pub fn at(&self, t: f64) -> [f64; 3] {
        if t <= 0.0 {
            return [0.0; 3];
        }
        match &self.kind {
            Kind::Sine(s) => s.at(t),
            Kind::Sweep(s) => s.at(t),
            Kind::Random {
                table,
                taper,
                duration,
            } => {
                if duration.is_some_and(|d| t >= d) {
                    [0.0; 3]
                } else {
                    taper.apply(t, table.at(t))
                }
            }
            Kind::Pulse(p) => p.at(t),
            Kind::File { record, taper, .. } => {
                if t >= record.length() {
                    [0.0; 3]
                } else {
                    taper.apply(t, record.at(t))
                }
            }
        }
    }

    /// The signal's natural length, s: sweep or random duration, record length, pulse end. `None` for an
    /// endless signal (sine, random without a duration).
    pub fn natural_duration(&self) -> Option<f64> {
        match &self.kind {
            Kind::Sine(_) => None,
            Kind::Sweep(s) => Some(s.duration),
            Kind::Random { duration, .. } => *duration,
            Kind::Pulse(p) => Some(p.start + p.duration),
            Kind::File { record, .. } => Some(record.length()),
        }
    }

    /// Length of the ramp from rest at the start, s (0 for a pulse).
    pub fn ramp(&self) -> f64 {
        match &self.kind {
            Kind::Sine(Sine { taper, .. })
            | Kind::Sweep(Sweep { taper, .. })
            | Kind::Random { taper, .. }
            | Kind::File { taper, .. } => taper.rise,
            Kind::Pulse(_) => 0.0,
        }
    }

    /// The period after which a random signal repeats, s (`None` for other kinds).
    pub fn random_period(&self) -> Option<f64> {
        match &self.kind {
            Kind::Random { table, .. } => Some(table.period),
            _ => None,
        }
    }

    /// The highest frequency the signal holds (Hz): a sine's, a sweep's end, a random band's upper edge;
    /// about 1/T for a pulse of duration T; a record's own Nyquist frequency (what it can hold).
    pub fn highest_frequency_hz(&self) -> Option<f64> {
        match &self.kind {
            Kind::Sine(s) => Some(s.omega / (2.0 * std::f64::consts::PI)),
            Kind::Sweep(s) => Some(s.f0.max(s.f1)),
            Kind::Random { table, .. } => Some(table.hi),
            // A pulse of duration T holds its content below about 1/T: shorter than two steps, the steps
            // fall beside it.
            Kind::Pulse(p) => Some(1.0 / p.duration),
            // A record may hold anything up to its own Nyquist frequency (less the round-off of its mean
            // interval): a coarser step would alias it.
            Kind::File { record, .. } => Some(record.nyquist_hz() * (1.0 - 1e-9)),
        }
    }

    /// The CSV file a measured (`file(...)`) signal was read from.
    pub fn file(&self) -> Option<&Path> {
        match &self.kind {
            Kind::File { path, .. } => Some(path),
            _ => None,
        }
    }

    /// The `KIND(...)` text this signal was parsed from.
    pub fn spec(&self) -> &str {
        &self.spec
    }

    /// For a measured record whose ramps add more than half its own peak acceleration (the terms
    /// W''D + 2W'D' of the taper, with the displacement D and velocity D' the record has at its ends), a
    /// warning that says so; `None` otherwise and for other kinds. A long record's mean acceleration,
    /// removed over its whole length, leaves a drift in the double integral, so D there can be metres.
    pub fn ramp_warning(&self) -> Option<String> {
        let Kind::File { record, taper, .. } = &self.kind else {
            return None;
        };
        let length = record.length();
        let [[d0, v0], [d1, v1]] = record.ends();
        let added = (0..=RAMP_SAMPLES)
            .map(|i| {
                let t = taper.rise * i as f64 / RAMP_SAMPLES as f64;
                let term = |w: [f64; 3], d: f64, v: f64| (w[2] * d + 2.0 * w[1] * v).abs();
                term(taper.weights(t), d0, v0).max(term(taper.weights(length - t), d1, v1))
            })
            .fold(0.0, f64::max);
        let peak = record.peak();
        (added > 0.5 * peak).then(|| {
            format!(
                "excitation `{}`: its ramps add up to {added:.3e} m/s² to the acceleration, and the record itself peaks at {peak:.3e} m/s²: its displacement is {d0:.3e} m from its mean at the start and {d1:.3e} m at the end (the record's mean acceleration, removed over its whole length, leaves a drift in the double integral)\n  hint: a longer ramp= (the added terms fall as 1/ramp²), or a record high-passed before it is read",
                self.spec
            )
        })
    }

    /// Why a measured signal's file could not be read again during a run (it is read as the run goes;
    /// a file changed in the meantime is caught): the signal is NaN from then on. `Ok` for other kinds.
    pub fn check_read(&self) -> Result<(), ExcitationError> {
        match &self.kind {
            Kind::File { path, record, .. } => match record.failure() {
                Some(e) => Err(record_error(&self.spec, path, e)),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }
}

/// The ramps in and out must fit in the signal's `length`; `spec` is quoted in the error.
fn check_ramps(
    spec: &str,
    length: f64,
    rise: f64,
    fall: f64,
    what: &str,
) -> Result<(), ExcitationError> {
    if rise + fall > length * (1.0 + 1e-12) {
        return Err(spec::inconsistent(
            spec,
            format!("the ramps in ({rise} s) and out ({fall} s) are longer than the {what} ({length} s)"),
            "give a shorter ramp=, or a longer duration",
        ));
    }
    Ok(())
}

fn parse_sine(args: &Args) -> Result<Kind, ExcitationError> {
    let freq = args.f64("freq", Range::Positive, "Hz")?;
    let accel = args.f64("accel", Range::NonNegative, ACCELERATION_UNIT)?;
    let phase = args
        .f64_or("phase_deg", Range::Finite, "degrees")?
        .unwrap_or(0.0);
    let ramp = args
        .f64_or("ramp", Range::Positive, "s")?
        .unwrap_or(RAMP_PERIODS / freq);
    Ok(Kind::Sine(Sine {
        amplitude: accel,
        omega: 2.0 * std::f64::consts::PI * freq,
        phase: phase.to_radians(),
        taper: Taper {
            rise: ramp,
            fall: None,
        },
    }))
}

fn parse_sweep(args: &Args) -> Result<Kind, ExcitationError> {
    let f0 = args.f64("f0", Range::Positive, "Hz")?;
    let f1 = args.f64("f1", Range::Positive, "Hz")?;
    let accel = args.f64("accel", Range::NonNegative, ACCELERATION_UNIT)?;
    let duration = args.f64("duration", Range::Positive, "s")?;
    let law = match args.choice("law", &["log", "lin"])? {
        "log" => SweepLaw::Log,
        _ => SweepLaw::Lin,
    };
    let ramp = args.f64_or("ramp", Range::Positive, "s")?;
    let (rise, fall) = match ramp {
        Some(r) => (r, r),
        None => (RAMP_PERIODS / f0, RAMP_PERIODS / f1),
    };
    check_ramps(args.spec, duration, rise, fall, "sweep duration")?;
    Ok(Kind::Sweep(Sweep {
        amplitude: accel,
        f0,
        f1,
        duration,
        law,
        taper: Taper {
            rise,
            fall: Some((duration, fall)),
        },
    }))
}

fn parse_random(args: &Args) -> Result<Kind, ExcitationError> {
    let random = RandomVibration {
        band: args.band("band", "Hz")?,
        rms: args.f64("rms", Range::NonNegative, ACCELERATION_UNIT)?,
        seed: args.u64("seed")?,
        duration: args.f64_or("duration", Range::Positive, "s")?,
        ramp: args.f64_or("ramp", Range::Positive, "s")?,
    };
    random_kind(args.spec, &random)
}

/// The multisine table and ramps of `random`, whose values are each in range; `spec` is quoted in errors.
fn random_kind(spec: &str, random: &RandomVibration) -> Result<Kind, ExcitationError> {
    let (lo, hi) = random.band;
    let duration = random.duration;
    let ramp = random.ramp.unwrap_or(RAMP_PERIODS / lo);
    if let Some(d) = duration {
        check_ramps(spec, d, ramp, ramp, "duration")?;
    }
    let period = duration.unwrap_or(random::DEFAULT_PERIOD);
    let table = RandomTable::new(lo, hi, random.rms, random.seed, period).ok_or_else(|| {
        spec::inconsistent(
            spec,
            format!("no frequency of the {period} s record's grid (steps of {} Hz) lies in {lo}–{hi} Hz", 1.0 / period),
            "widen the band or give a longer duration",
        )
    })?;
    Ok(Kind::Random {
        table,
        taper: Taper {
            rise: ramp,
            fall: duration.map(|d| (d, ramp)),
        },
        duration,
    })
}

fn parse_pulse(args: &Args) -> Result<Kind, ExcitationError> {
    let peak = args.f64("peak", Range::Finite, ACCELERATION_UNIT)?;
    let duration = args.f64("duration", Range::Positive, "s")?;
    let shape = match args.choice("shape", &["halfsine", "bump"])? {
        "halfsine" => PulseShape::HalfSine,
        _ => PulseShape::Bump,
    };
    let start = args
        .f64_or("start", Range::NonNegative, "s")?
        .unwrap_or(0.0);
    Ok(Kind::Pulse(Pulse {
        peak,
        duration,
        start,
        shape,
    }))
}

/// The error of a record read from `path` for `spec`.
fn record_error(spec: &str, path: &Path, e: record::RecordError) -> ExcitationError {
    ExcitationError::Record {
        spec: spec.to_string(),
        path: path.to_path_buf(),
        line: e.line.map(|l| l as usize),
        message: e.message,
        hint: e.hint,
    }
}

fn parse_file(args: &Args, base_dir: &Path) -> Result<Kind, ExcitationError> {
    let path = base_dir.join(args.text("path")?);
    let column = args.text("column")?;
    let time = args.raw("time").unwrap_or("time_s");
    let scale = args.f64_or("scale", Range::Finite, "")?.unwrap_or(1.0);
    let ramp = args.f64_or("ramp", Range::Positive, "s")?;
    let record =
        Record::read(&path, time, column, scale).map_err(|e| record_error(args.spec, &path, e))?;
    let length = record.length();
    let ramp = ramp.unwrap_or((0.1 * length).min(1.0));
    check_ramps(args.spec, length, ramp, ramp, "record")?;
    Ok(Kind::File {
        path,
        record,
        taper: Taper {
            rise: ramp,
            fall: Some((length, ramp)),
        },
    })
}

/// The excitation of a model: one optional [`Signal`] per model input (inputs without one stay at rest).
#[derive(Debug, Clone, PartialEq)]
pub struct Excitations {
    signals: Vec<Option<Signal>>,
}

impl Excitations {
    /// Parses `--excitation` specs `CHANNEL:DIR=KIND(key=value,...)` against a model (at most one per
    /// input); relative file paths are resolved against `base_dir` (the cwd).
    pub fn parse(
        specs: &[String],
        model: &Model,
        base_dir: &Path,
    ) -> Result<Excitations, ExcitationError> {
        let mut signals: Vec<Option<Signal>> = vec![None; model.inputs.len()];
        let mut sources: Vec<Option<&str>> = vec![None; model.inputs.len()];
        for spec in specs {
            let Some((input, kind)) = spec.split_once('=') else {
                return Err(ExcitationError::Syntax {
                    spec: spec.clone(),
                    message: "no `=` between the input and the kind".into(),
                });
            };
            let input = input.trim();
            if input.contains(['(', ' ', ',']) {
                return Err(ExcitationError::Syntax {
                    spec: spec.clone(),
                    message: format!("no `=` between the input and the kind after `{input}`"),
                });
            }
            if !input.contains(':') {
                return Err(ExcitationError::Syntax {
                    spec: spec.clone(),
                    message: format!("`{input}` is not CHANNEL:DIR"),
                });
            }
            let i = input
                .parse::<crate::model::InputId>()
                .ok()
                .and_then(|id| model.find_input(&id))
                .ok_or_else(|| ExcitationError::UnknownInput {
                    spec: spec.clone(),
                    input: input.to_string(),
                    valid: (0..model.inputs.len())
                        .map(|i| model.input_name(i))
                        .collect(),
                })?;
            if let Some(previous) = sources[i] {
                return Err(ExcitationError::DuplicateInput {
                    spec: spec.clone(),
                    input: input.to_string(),
                    previous: previous.to_string(),
                });
            }
            signals[i] = Some(Signal::parse_in(spec, kind, base_dir)?);
            sources[i] = Some(spec);
        }
        Ok(Excitations { signals })
    }

    /// No excitation: every input of `model` at rest.
    pub fn none(model: &Model) -> Excitations {
        Excitations {
            signals: vec![None; model.inputs.len()],
        }
    }

    /// `signal` on model input `input` (an index into `model.inputs`), every other input at rest.
    pub fn single(model: &Model, input: usize, signal: Signal) -> Excitations {
        let mut signals = vec![None; model.inputs.len()];
        signals[input] = Some(signal);
        Excitations { signals }
    }

    /// From one optional signal per model input (model.inputs order).
    pub fn from_signals(signals: Vec<Option<Signal>>) -> Excitations {
        Excitations { signals }
    }

    /// The signal of each input (model.inputs order).
    pub fn signals(&self) -> &[Option<Signal>] {
        &self.signals
    }

    /// Refuses a signal whose content reaches above the Nyquist frequency 1/(2 dt) of a time step `dt`
    /// (it would alias: the step would see another, lower frequency).
    pub fn check_nyquist(&self, dt: f64) -> Result<(), ExcitationError> {
        let nyquist = 0.5 / dt;
        match self
            .signals
            .iter()
            .flatten()
            .find(|s| s.highest_frequency_hz().is_some_and(|f| f > nyquist))
        {
            Some(s) => Err(ExcitationError::AboveNyquist {
                spec: s.spec().to_string(),
                frequency_hz: s.highest_frequency_hz().unwrap_or(f64::NAN),
                dt,
            }),
            None => Ok(()),
        }
    }

    /// The CSV files the measured signals were read from.
    pub fn files(&self) -> impl Iterator<Item = &Path> {
        self.signals.iter().flatten().filter_map(Signal::file)
    }

    /// A warning for each measured signal whose ramps add more than half its peak acceleration
    /// ([`Signal::ramp_warning`]).
    pub fn warnings(&self) -> Vec<String> {
        self.signals
            .iter()
            .flatten()
            .filter_map(Signal::ramp_warning)
            .collect()
    }

    /// The first measured signal whose file could not be read again during a run
    /// ([`Signal::check_read`]): a run that used it is not to be trusted.
    pub fn check_read(&self) -> Result<(), ExcitationError> {
        self.signals
            .iter()
            .flatten()
            .try_for_each(Signal::check_read)
    }

    /// Input displacement, velocity and acceleration of every model input (model.inputs order) at time t (s).
    pub fn at(&self, t: f64, u: &mut [f64], ud: &mut [f64], udd: &mut [f64]) {
        for (i, signal) in self.signals.iter().enumerate() {
            let [d, v, a] = signal.as_ref().map_or([0.0; 3], |s| s.at(t));
            u[i] = d;
            ud[i] = v;
            udd[i] = a;
        }
    }

    /// The longest natural length among the signals (sweep duration, file length, pulse end), s; `None`
    /// when no signal has one.
    pub fn natural_duration(&self) -> Option<f64> {
        self.signals
            .iter()
            .flatten()
            .filter_map(Signal::natural_duration)
            .reduce(f64::max)
    }

    /// The simulated time of a run: `given`, else the signals' natural length, else
    /// [`DEFAULT_DURATION_S`] (what `simulate` runs without `--duration`).
    pub fn duration_or_default(&self, given: Option<f64>) -> f64 {
        given
            .or(self.natural_duration())
            .unwrap_or(DEFAULT_DURATION_S)
    }
}

/// The simulated time (s) of a run under signals that have no natural length.
pub const DEFAULT_DURATION_S: f64 = 10.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed random vibration is the parsed one: the same signal, and the same error for a bad value.
    #[test]
    fn typed_random_vibration_equals_its_parsed_spec() {
        let dir = Path::new(".");
        let mut typed = RandomVibration::new((0.5, 20.0), 0.25, 1);
        let parsed = Signal::parse("random(band=0.5:20,rms=0.25,seed=1)", dir);
        assert_eq!(Signal::random(&typed), parsed);
        typed.duration = Some(30.0);
        typed.ramp = Some(1.5);
        assert_eq!(Signal::random(&typed), Signal::parse(&typed.spec(), dir));
        let backwards = RandomVibration::new((20.0, 2.0), 1.0, 1);
        let error = Signal::random(&backwards).unwrap_err();
        assert_eq!(Err(error), Signal::parse(&backwards.spec(), dir));
    }
}
