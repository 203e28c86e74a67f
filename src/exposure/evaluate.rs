//! The evaluation of a whole record in one pass: weighting, metrics, vector sum, daily exposure, comfort, SEAT
//! and (optionally) one-third-octave spectra. This is what `seatdyn exposure` runs.

use std::path::Path;
use std::str::FromStr;

use super::comfort::{comfort_label, vector_sum_rms, vector_sum_vdv};
use super::daily::DailyAssessment;
use super::meter::{WeightedMeter, BLOCK};
use super::metrics::SignalMetrics;
use super::record::{RecordError, RecordReader};
use super::seat::seat_from_rms;
use super::third_octave::{BandLevel, ThirdOctaveAnalyser};
use super::weighting::{UnknownWeighting, Weighting};

/// The weightings' lowest sampling rates are theirs to know; re-exported where records are evaluated.
pub use super::weighting::MIN_SAMPLING_RATE_HZ;

/// A malformed `COLUMN:WEIGHTING[:K]` or `SEAT/FLOOR[:WEIGHTING]` specification.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SpecError {
    /// The specification has the wrong shape.
    #[error("`{spec}`: {message}\n  hint: {hint}")]
    Malformed {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        message: String,
        /// The expected form.
        hint: &'static str,
    },
    /// The weighting name is unknown.
    #[error(transparent)]
    Weighting(#[from] UnknownWeighting),
}

/// One signal to evaluate: a record column, its weighting and its ISO 2631-1 multiplying factor k.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalSpec {
    /// Column name in the record (acceleration, m/s², or rad/s² for rotation).
    pub column: String,
    /// Frequency weighting.
    pub weighting: Weighting,
    /// Multiplying factor k (dimensionless) for the vector sum and A(8).
    pub k: f64,
}

const SIGNAL_HINT: &str = "write COLUMN:WEIGHTING[:K], e.g. a_seat_z:Wk or a_seat_x:Wd:1.4";

impl FromStr for SignalSpec {
    type Err = SpecError;

    /// Parses `COLUMN:WEIGHTING[:K]` (k defaults to 1).
    fn from_str(spec: &str) -> Result<Self, SpecError> {
        let malformed = |message: &str| SpecError::Malformed {
            spec: spec.to_string(),
            message: message.to_string(),
            hint: SIGNAL_HINT,
        };
        let parts: Vec<&str> = spec.split(':').collect();
        let (column, weighting, k) = match parts.as_slice() {
            [c, w] => (*c, *w, 1.0),
            [c, w, k] => (
                *c,
                *w,
                k.parse::<f64>()
                    .map_err(|_| malformed("the factor k is not a number"))?,
            ),
            _ => return Err(malformed("expected two or three `:`-separated fields")),
        };
        if column.is_empty() {
            return Err(malformed("the column name is empty"));
        }
        if !(k.is_finite() && k > 0.0) {
            return Err(malformed("the factor k must be positive"));
        }
        Ok(SignalSpec {
            column: column.to_string(),
            weighting: weighting.parse()?,
            k,
        })
    }
}

/// A SEAT evaluation: the seat and floor columns and the weighting both are evaluated with.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatSpec {
    /// Column of the acceleration on the seat (m/s²).
    pub seat_column: String,
    /// Column of the acceleration on the floor (m/s²).
    pub floor_column: String,
    /// Weighting of both (Wk unless given).
    pub weighting: Weighting,
}

impl FromStr for SeatSpec {
    type Err = SpecError;

    /// Parses `SEATCOL/FLOORCOL[:WEIGHTING]`.
    fn from_str(spec: &str) -> Result<Self, SpecError> {
        let (columns, weighting) = match spec.split_once(':') {
            Some((c, w)) => (c, w.parse()?),
            None => (spec, Weighting::Wk),
        };
        match columns.split_once('/') {
            Some((s, f)) if !s.is_empty() && !f.is_empty() => Ok(SeatSpec {
                seat_column: s.to_string(),
                floor_column: f.to_string(),
                weighting,
            }),
            _ => Err(SpecError::Malformed {
                spec: spec.to_string(),
                message: "expected two column names separated by `/`".into(),
                hint: "write SEATCOL/FLOORCOL[:WEIGHTING], e.g. a_seat_z/a_floor_z",
            }),
        }
    }
}

/// What to evaluate in a record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExposureRequest {
    /// The signals (vector sum and A(8) are over all of them).
    pub signals: Vec<SignalSpec>,
    /// Daily exposure periods, h; empty: no daily assessment.
    pub exposure_h: Vec<f64>,
    /// A SEAT evaluation, if wanted.
    pub seat: Option<SeatSpec>,
    /// Whether to compute one-third-octave spectra of the (unweighted) signals.
    pub third_octave: bool,
}

/// The metrics of one evaluated signal.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SignalReport {
    /// Column name.
    pub column: String,
    /// Weighting applied.
    pub weighting: Weighting,
    /// Multiplying factor k.
    pub k: f64,
    /// Weighted r.m.s., m/s².
    pub a_w: f64,
    /// MTVV (linear running r.m.s., τ = 1 s), m/s².
    pub mtvv: f64,
    /// VDV, m/s^1.75.
    pub vdv: f64,
    /// Estimated VDV 1.4 a_w T^¼, m/s^1.75.
    pub evdv: f64,
    /// Crest factor (dimensionless).
    pub crest_factor: f64,
    /// MSDV, m/s^1.5 (Wf only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub msdv: Option<f64>,
    /// Every metric, including the exponential MTVV and the peak.
    #[serde(skip)]
    pub metrics: SignalMetrics,
}

/// The vibration total values over all signals with their k.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VectorSum {
    /// a_v = [Σ (k a_w)²]^½, m/s².
    pub a_v: f64,
    /// [Σ (k VDV)⁴]^¼, m/s^1.75.
    pub vdv: f64,
}

/// The SEAT value of a record.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeatReport {
    /// SEAT from weighted r.m.s. values (seat / floor, dimensionless; 1 = 100 %).
    pub value: f64,
    /// SEAT from VDVs (seat / floor), the variant for shocks.
    pub vdv_value: f64,
    /// Weighting used for both.
    pub weighting: Weighting,
}

/// Everything `seatdyn exposure` reports about a record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ExposureReport {
    /// Sampling rate of the record, Hz.
    pub sampling_rate_hz: f64,
    /// Duration of the record, s.
    pub duration_s: f64,
    /// One entry per requested signal.
    pub signals: Vec<SignalReport>,
    /// Vibration total values.
    pub vector_sum: VectorSum,
    /// Daily assessment, when exposure durations were given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub daily: Option<DailyAssessment>,
    /// SEAT, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatReport>,
    /// ISO 2631-1 annex C comfort reaction to a_v.
    pub comfort: String,
    /// One-third-octave band levels of each signal (unweighted), when asked.
    #[serde(skip)]
    pub third_octave: Option<Vec<Vec<BandLevel>>>,
}

/// The shortest record evaluated (s): the running r.m.s. of the MTVV integrates over 1 s.
pub const MIN_DURATION_S: f64 = 1.0;
/// The highest sampling rate evaluated (Hz): far above any vibration record; a higher one is a unit error.
pub const MAX_SAMPLING_RATE_HZ: f64 = 100_000.0;

/// Evaluates the record at `path` in one pass with constant memory.
pub fn evaluate_record(
    path: &Path,
    request: &ExposureRequest,
) -> Result<ExposureReport, RecordError> {
    let mut columns: Vec<&str> = request.signals.iter().map(|s| s.column.as_str()).collect();
    if let Some(seat) = &request.seat {
        columns.push(&seat.seat_column);
        columns.push(&seat.floor_column);
    }
    let mut reader = RecordReader::open(path, &columns)?;
    evaluate_reader(&mut reader, request)
}

/// Evaluates sampled arrays (the Python bindings' `exposure`): `time_s` (s) and one `(name, values)` per
/// column, laid out as the CSV a simulation writes (every number in its shortest exact form) and read by the
/// same [`RecordReader`], so the sampling interval, the checks (uniform, increasing time) and the metrics are
/// those of `seatdyn exposure` on that file. Errors name the record `<arrays>`.
pub fn evaluate_columns(
    time_s: &[f64],
    columns: &[(&str, &[f64])],
    request: &ExposureRequest,
) -> Result<ExposureReport, RecordError> {
    let name = Path::new("<arrays>");
    if let Some((c, v)) = columns.iter().find(|(_, v)| v.len() != time_s.len()) {
        return Err(RecordError {
            path: name.to_path_buf(),
            line: 0,
            message: format!(
                "column `{c}` has {} samples and time_s {}",
                v.len(),
                time_s.len()
            ),
            hint: "give one value per time".into(),
        });
    }
    // The columns as a CSV table, so that they are checked as a record file is (sampling, finiteness).
    let mut table = csv::Writer::from_writer(Vec::new());
    let table_error = |e: csv::Error| RecordError {
        path: name.to_path_buf(),
        line: 0,
        message: format!("cannot tabulate the columns: {e}"),
        hint: "give finite numbers".into(),
    };
    let header = std::iter::once("time_s").chain(columns.iter().map(|(c, _)| *c));
    table.write_record(header).map_err(table_error)?;
    for (i, t) in time_s.iter().enumerate() {
        let row =
            std::iter::once(t.to_string()).chain(columns.iter().map(|(_, v)| v[i].to_string()));
        table.write_record(row).map_err(table_error)?;
    }
    let text = table
        .into_inner()
        .map_err(|e| table_error(e.into_error().into()))?;
    let mut wanted: Vec<&str> = request.signals.iter().map(|s| s.column.as_str()).collect();
    if let Some(seat) = &request.seat {
        wanted.push(&seat.seat_column);
        wanted.push(&seat.floor_column);
    }
    let input = Box::new(std::io::Cursor::new(text));
    let mut reader = RecordReader::from_reader(name, input, &wanted)?;
    evaluate_reader(&mut reader, request)
}

/// Evaluates an opened record whose selected columns are the request's signals, then (if any) seat and floor.
pub fn evaluate_reader(
    reader: &mut RecordReader,
    request: &ExposureRequest,
) -> Result<ExposureReport, RecordError> {
    let fs = reader.sampling_rate_hz();
    // Each weighting's own band sets the rate: the 0.5–80 Hz weightings need 160 Hz, Wf (0.1–0.5 Hz,
    // motion sickness) far less, so a 20 Hz ship-motion record can be judged with Wf.
    let weightings: Vec<Weighting> = request
        .signals
        .iter()
        .map(|s| s.weighting)
        .chain(request.seat.iter().map(|s| s.weighting))
        .collect();
    let min_rate = weightings
        .iter()
        .map(|w| w.min_sampling_rate_hz())
        .fold(0.0, f64::max);
    if !(min_rate..=MAX_SAMPLING_RATE_HZ).contains(&fs) {
        let names: Vec<String> = weightings.iter().map(|w| w.to_string()).collect();
        return Err(RecordError {
            path: reader.path().to_path_buf(),
            line: 0,
            message: format!("the record is sampled at {fs:.6e} Hz; {} {} evaluated for {min_rate} to {MAX_SAMPLING_RATE_HZ} Hz", names.join(", "), if names.len() == 1 { "is" } else { "are" }),
            hint: format!("a weighting needs twice the top of its frequency range ({} Hz here; docs/iso2631.md gives the accuracy at each rate); check the time_s column's unit (seconds)", min_rate / 2.0),
        });
    }
    let mut channels: Vec<WeightedMeter> = request
        .signals
        .iter()
        .map(|s| s.weighting)
        .chain(request.seat.iter().flat_map(|s| [s.weighting, s.weighting]))
        .map(|w| WeightedMeter::new(w, fs))
        .collect();
    let mut bands: Vec<ThirdOctaveAnalyser> = if request.third_octave {
        request
            .signals
            .iter()
            .map(|_| ThirdOctaveAnalyser::new(fs))
            .collect()
    } else {
        vec![]
    };
    weigh_rows(reader, &mut channels, &mut bands)?;
    let metrics: Vec<SignalMetrics> = channels.iter().map(WeightedMeter::metrics).collect();
    if let Some((i, _)) = metrics
        .iter()
        .enumerate()
        .find(|(_, m)| !(m.a_w.is_finite() && m.vdv.is_finite() && m.mtvv.is_finite()))
    {
        let column = request
            .signals
            .get(i)
            .map_or("the seat or floor column", |s| s.column.as_str());
        return Err(RecordError {
            path: reader.path().to_path_buf(),
            line: 0,
            message: format!("the metrics of `{column}` overflow (its values are too large for r.m.s. and VDV in f64)"),
            hint: "the signals must be accelerations in m/s²: check the column's unit and scale".into(),
        });
    }
    let duration_s = metrics.first().map_or(0.0, |m| m.duration_s);
    if duration_s < MIN_DURATION_S {
        return Err(RecordError {
            path: reader.path().to_path_buf(),
            line: 0,
            message: format!("the record lasts {duration_s} s; at least {MIN_DURATION_S} s is evaluated"),
            hint: "ISO 2631-1's running r.m.s. (MTVV) alone takes 1 s, and the weighting filters start from rest: a shorter record has no a_w, VDV or MTVV to stand behind".into(),
        });
    }
    Ok(report(
        fs,
        request,
        &metrics,
        (!bands.is_empty()).then(|| bands.iter().map(|b| b.levels()).collect()),
    ))
}

/// Feeds every remaining row of `reader` to the channels' meters (column i + 1 to meter i) and the
/// unweighted signals to `bands`. The rows' samples are gathered per channel in one flat buffer
/// (channel-major, [`BLOCK`] each) and weighed a block at a time.
fn weigh_rows(
    reader: &mut RecordReader,
    channels: &mut [WeightedMeter],
    bands: &mut [ThirdOctaveAnalyser],
) -> Result<(), RecordError> {
    let mut buffer = vec![0.0; channels.len() * BLOCK];
    let flush = |channels: &mut [WeightedMeter], buffer: &[f64], filled: usize| {
        for (meter, column) in channels.iter_mut().zip(buffer.chunks(BLOCK)) {
            meter.push_slice(&column[..filled]);
        }
    };
    let mut filled = 0;
    while let Some(row) = reader.next_row()? {
        for (column, &x) in buffer.chunks_mut(BLOCK).zip(&row[1..]) {
            column[filled] = x;
        }
        for (analyser, &x) in bands.iter_mut().zip(&row[1..]) {
            analyser.push(x);
        }
        filled += 1;
        if filled == BLOCK {
            flush(channels, &buffer, filled);
            filled = 0;
        }
    }
    flush(channels, &buffer, filled);
    Ok(())
}

fn report(
    fs: f64,
    request: &ExposureRequest,
    metrics: &[SignalMetrics],
    third_octave: Option<Vec<Vec<BandLevel>>>,
) -> ExposureReport {
    let n = request.signals.len();
    let signals: Vec<SignalReport> = request
        .signals
        .iter()
        .zip(metrics)
        .map(|(s, m)| SignalReport {
            column: s.column.clone(),
            weighting: s.weighting,
            k: s.k,
            a_w: m.a_w,
            mtvv: m.mtvv,
            vdv: m.vdv,
            evdv: m.evdv,
            crest_factor: m.crest_factor,
            msdv: (s.weighting == Weighting::Wf).then_some(m.msdv),
            metrics: *m,
        })
        .collect();
    let rms_terms: Vec<(f64, f64)> = signals.iter().map(|s| (s.k, s.a_w)).collect();
    let vdv_terms: Vec<(f64, f64)> = signals.iter().map(|s| (s.k, s.vdv)).collect();
    let vector_sum = VectorSum {
        a_v: vector_sum_rms(&rms_terms),
        vdv: vector_sum_vdv(&vdv_terms),
    };
    let duration_s = metrics.first().map_or(0.0, |m| m.duration_s);
    let daily = (!request.exposure_h.is_empty() && n > 0).then(|| {
        let a_w = rms_terms.iter().map(|(k, a)| k * a).fold(0.0, f64::max);
        let vdv = vdv_terms.iter().map(|(k, v)| k * v).fold(0.0, f64::max);
        DailyAssessment::new(a_w, vdv, duration_s, &request.exposure_h)
    });
    let seat = request.seat.as_ref().map(|spec| SeatReport {
        value: seat_from_rms(metrics[n].a_w, metrics[n + 1].a_w),
        vdv_value: metrics[n].vdv / metrics[n + 1].vdv,
        weighting: spec.weighting,
    });
    ExposureReport {
        sampling_rate_hz: fs,
        duration_s,
        signals,
        vector_sum,
        daily,
        seat,
        comfort: comfort_label(vector_sum.a_v),
        third_octave,
    }
}
