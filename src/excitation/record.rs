//! A measured acceleration record: read from CSV, interpolated by a natural cubic spline, mean removed,
//! integrated exactly (piecewise polynomials) to velocity and displacement with the mean velocity and the
//! mean displacement removed (the caller tapers it in and out).
//!
//! The record is never held whole: an 8 h record at 1 kHz is 28.8 million samples (the former version,
//! which read the file into memory, took 4 GB for it). What is global is found in three passes over the
//! file — the first checks every row and integrates the spline for its mean, the second integrates the
//! velocity for its mean, the third the displacement for its mean — and a fourth pass hands out the
//! polynomials as the integrator asks for later times. Every pass computes the same floating-point
//! operations in the same order as the former global version did, so the numbers are its numbers.
//!
//! The spline is solved window by window: `core` knots between `overlap` knots on either side, with the
//! natural condition (second derivative 0) at both edges of the window. The error an edge condition puts
//! on the second derivatives shrinks per knot by at most the ratio of the tridiagonal system's
//! off-diagonals to its diagonal, h₀ + h₁ over 2(h₀ + h₁) = 1/2, for any spacing, and by 2 − √3 ≈ 0.268
//! for uniform sampling; 64 knots of overlap leave every core knot where the global spline puts it, to
//! round-off (0.268⁶⁴ ≈ 1e-37, 0.5⁶⁴ ≈ 5e-20). A window that reaches an end of the record has the record's
//! own natural condition there, so a record shorter than one window is solved exactly as before.

use std::collections::VecDeque;
use std::fs::File;
use std::hash::{DefaultHasher, Hasher};
use std::io::Read;
use std::os::unix::fs::FileExt;
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};

/// An error while reading a record: its line, what is wrong, a hint.
pub(crate) use crate::model::csv_rows::CsvError as RecordError;
use crate::model::csv_rows::CsvRows;

/// The read buffer (bytes).
const READ_BUFFER_BYTES: usize = 64 << 10;
/// The hint of every error a later pass finds in a file the first pass accepted.
const CHANGED_HINT: &str = "the file was valid when seatdyn first read it and has changed since: do not write to a measured record while seatdyn reads it (copy it first)";

/// How the spline is cut into windows (see the module comment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Windows {
    /// Knots whose second derivatives a window provides.
    pub core: usize,
    /// Knots on either side of the core that only carry the window's edge conditions away from it.
    pub overlap: usize,
}

/// The windows of a record read for a simulation: 4096 knots (4 s at 1 kHz) at a time, 64 either side.
pub(crate) const WINDOWS: Windows = Windows {
    core: 4096,
    overlap: 64,
};

/// Reads `file` from `offset` on, leaving the file's own position alone, so that every pass (and every
/// copy of a signal) reads the one open file independently. The file stays open: a record replaced by a
/// new file (renamed over it) is still the record first read.
struct ReadAt {
    file: Arc<File>,
    offset: u64,
}

impl Read for ReadAt {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.file.read_at(buf, self.offset)?;
        self.offset += n as u64;
        Ok(n)
    }
}

/// What every pass over a record needs: the open file, the columns and the scale.
struct Source {
    file: Arc<File>,
    time: String,
    column: String,
    scale: f64,
    windows: Windows,
}

/// The samples of a record row by row, each row checked as it is read.
struct Rows {
    source: Arc<Source>,
    rows: CsvRows<ReadAt>,
    /// Index of the time column, of the acceleration column, and the header's number of fields.
    time: usize,
    column: usize,
    fields: usize,
    /// The line of the last row read.
    line: u64,
    previous: Option<f64>,
    /// Digest of the samples read since the last [`Rows::take_digest`], and their count.
    digest: DefaultHasher,
    count: u64,
    /// The smallest and the largest (scaled) acceleration read.
    range: [f64; 2],
}

impl Rows {
    /// Opens the record at its start and reads the header.
    fn open(source: &Arc<Source>) -> Result<Rows, RecordError> {
        let input = ReadAt {
            file: source.file.clone(),
            offset: 0,
        };
        let (time, column) = (source.time.as_str(), source.column.as_str());
        let Some(rows) = CsvRows::new(input, READ_BUFFER_BYTES)? else {
            return Err(RecordError {
                line: None,
                message: "the file is empty (no header line)".into(),
                hint: Some(format!(
                    "the first line names the columns, e.g. {time},{column}"
                )),
            });
        };
        rows.distinct(&[time, column])?;
        let missing = |what: &str, name: &str, key: &str| {
            let columns = format!("its columns are {}", rows.columns().join(", "));
            RecordError::at(
                rows.header_line(),
                format!("no {what}`{name}` in the header"),
            )
            .hint(format!("{columns}; choose one with {key}=NAME"))
        };
        let time_index = rows
            .column(time)
            .map_err(|_| missing("time column ", time, "time"))?;
        let column_index = rows
            .column(column)
            .map_err(|_| missing("column ", column, "column"))?;
        let (fields, header_line) = (rows.columns().len(), rows.header_line());
        Ok(Rows {
            source: source.clone(),
            rows,
            time: time_index,
            column: column_index,
            fields,
            line: header_line,
            previous: None,
            digest: DefaultHasher::new(),
            count: 0,
            range: [f64::INFINITY, f64::NEG_INFINITY],
        })
    }

    /// The next sample (time, scaled acceleration), or `None` at the end of the file.
    fn next(&mut self) -> Result<Option<(f64, f64)>, RecordError> {
        let Some(row) = self.rows.next()? else {
            return Ok(None);
        };
        let lineno = row.line;
        self.line = lineno;
        if row.len() != self.fields {
            let message = format!("{} fields, the header has {}", row.len(), self.fields);
            return Err(RecordError::at(lineno, message));
        }
        let t = number(lineno, row.cell(self.time), &self.source.time)?;
        let x = number(lineno, row.cell(self.column), &self.source.column)?;
        if let Some(prev) = self.previous {
            if t <= prev {
                return Err(RecordError::at(
                    lineno,
                    format!("time {t} s does not increase (the row before is at {prev} s)"),
                )
                .hint("rows must be in strictly increasing time"));
            }
        }
        self.previous = Some(t);
        self.digest.write_u64(t.to_bits());
        self.digest.write_u64(x.to_bits());
        self.count += 1;
        let x = x * self.source.scale;
        self.range = [self.range[0].min(x), self.range[1].max(x)];
        Ok(Some((t, x)))
    }

    /// The digest of the samples read since the last call (their values, their count and whether the file
    /// ended after them), and a fresh start.
    fn take_digest(&mut self, at_end: bool) -> u64 {
        let mut digest = std::mem::take(&mut self.digest);
        digest.write_u64(self.count);
        digest.write_u8(at_end as u8);
        self.count = 0;
        digest.finish()
    }
}

/// A cell as a finite number.
fn number(line: u64, text: &str, name: &str) -> Result<f64, RecordError> {
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| {
            let message = format!("`{text}` in column `{name}` is not a finite number");
            RecordError::at(line, message)
        })
}

/// The digests of the rows each window read: kept on the first pass, compared on every later one, so a
/// file rewritten in place while it is read is an error rather than another record.
enum Digests {
    Record(Vec<u64>),
    Verify(Arc<[u64]>, usize),
}

impl Digests {
    fn check(&mut self, digest: u64, line: u64) -> Result<(), RecordError> {
        match self {
            Digests::Record(all) => all.push(digest),
            Digests::Verify(expected, next) => {
                let same = expected.get(*next) == Some(&digest);
                *next += 1;
                if !same {
                    let message = "the rows up to this line differ from the first reading";
                    return Err(RecordError::at(line, message));
                }
            }
        }
        Ok(())
    }

    /// The digests recorded (or, of a later pass, those it compared with).
    fn into_recorded(self) -> Arc<[u64]> {
        match self {
            Digests::Record(all) => all.into(),
            Digests::Verify(expected, _) => expected,
        }
    }
}

/// The natural cubic spline through (x, a): second derivatives m with m₀ = m_{n−1} = 0 (tridiagonal,
/// Thomas algorithm).
fn natural_spline(x: &[f64], a: &[f64], m: &mut Vec<f64>) {
    let n = x.len();
    m.clear();
    m.resize(n, 0.0);
    if n <= 2 {
        return;
    }
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let k = n - 2;
    let mut diag = vec![0.0; k];
    let mut rhs = vec![0.0; k];
    let mut upper = vec![0.0; k];
    for i in 0..k {
        diag[i] = 2.0 * (h[i] + h[i + 1]);
        upper[i] = h[i + 1];
        rhs[i] = 6.0 * ((a[i + 2] - a[i + 1]) / h[i + 1] - (a[i + 1] - a[i]) / h[i]);
    }
    for i in 1..k {
        let f = h[i] / diag[i - 1];
        diag[i] -= f * upper[i - 1];
        rhs[i] -= f * rhs[i - 1];
    }
    for i in (0..k).rev() {
        let next = if i + 1 < k { m[i + 2] } else { 0.0 };
        m[i + 1] = (rhs[i] - upper[i] * next) / diag[i];
    }
}

/// A knot: time since the first sample, acceleration, and the spline's second derivative there.
#[derive(Debug, Clone, Copy)]
struct Knot {
    x: f64,
    a: f64,
    m: f64,
}

/// The record's knots in order, their second derivatives solved window by window.
struct Spline {
    rows: Rows,
    windows: Windows,
    digests: Digests,
    t0: Option<f64>,
    /// Knot times, accelerations and second derivatives from the record's knot `first` on.
    x: Vec<f64>,
    a: Vec<f64>,
    m: Vec<f64>,
    first: usize,
    /// Knots before `ready` have their second derivative; `next` is the next one handed out.
    ready: usize,
    next: usize,
    at_end: bool,
}

impl Spline {
    fn next_knot(&mut self) -> Result<Option<Knot>, RecordError> {
        if self.next == self.ready {
            if self.at_end {
                return Ok(None);
            }
            self.solve_window()?;
            if self.next == self.ready {
                return Ok(None);
            }
        }
        let i = self.next - self.first;
        self.next += 1;
        Ok(Some(Knot {
            x: self.x[i],
            a: self.a[i],
            m: self.m[i],
        }))
    }

    /// Reads what the next window needs and solves it: the core [ready, ready + core) — to the end of the
    /// record when it ends first — with `overlap` knots on either side.
    fn solve_window(&mut self) -> Result<(), RecordError> {
        let Windows { core, overlap } = self.windows;
        let start = self.ready.saturating_sub(overlap);
        let gone = start - self.first;
        self.x.drain(..gone);
        self.a.drain(..gone);
        self.first = start;
        let wanted = self.ready + core + overlap;
        while self.first + self.x.len() < wanted {
            let Some((t, a)) = self.rows.next()? else {
                self.at_end = true;
                break;
            };
            let t0 = *self.t0.get_or_insert(t);
            self.x.push(t - t0);
            self.a.push(a);
        }
        let digest = self.rows.take_digest(self.at_end);
        self.digests.check(digest, self.rows.line)?;
        natural_spline(&self.x, &self.a, &mut self.m);
        self.ready = if self.at_end {
            self.first + self.x.len()
        } else {
            self.ready + core
        };
        Ok(())
    }
}

/// Means removed before each integration (m/s², m/s, m); zero while not yet known.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Means {
    a: f64,
    v: f64,
    d: f64,
}

/// The exact integration of the spline, interval by interval.
#[derive(Debug, Clone, Copy, Default)]
struct Integration {
    means: Means,
    /// Velocity at the current knot from v = 0, before the mean velocity is removed.
    v: f64,
    /// Displacement at the current knot from d = 0, before the mean displacement is removed.
    d: f64,
    /// The integrals so far of the spline (before its mean is removed), of v and of d.
    integrals: [f64; 3],
}

impl Integration {
    /// The displacement coefficients of the interval of length h whose (raw) acceleration is
    /// p0 + p1 τ + p2 τ² + p3 τ³, after the integrals of the interval are added.
    fn step(&mut self, p: [f64; 4], h: f64) -> [f64; 6] {
        let [int_a, int_v, int_d] = &mut self.integrals;
        *int_a += h * (p[0] + h * (p[1] / 2.0 + h * (p[2] / 3.0 + h * p[3] / 4.0)));
        let p0 = p[0] - self.means.a;
        let v = self.v;
        self.v = v + h * (p0 + h * (p[1] / 2.0 + h * (p[2] / 3.0 + h * p[3] / 4.0)));
        *int_v += h * (v + h * (p0 / 2.0 + h * (p[1] / 6.0 + h * (p[2] / 12.0 + h * p[3] / 20.0))));
        let c = [
            v - self.means.v,
            p0 / 2.0,
            p[1] / 6.0,
            p[2] / 12.0,
            p[3] / 20.0,
        ];
        let d = self.d;
        self.d = d + h * (c[0] + h * (c[1] + h * (c[2] + h * (c[3] + h * c[4]))));
        *int_d += h
            * (d + h
                * (c[0] / 2.0
                    + h * (c[1] / 3.0 + h * (c[2] / 4.0 + h * (c[3] / 5.0 + h * c[4] / 6.0)))));
        [d - self.means.d, c[0], c[1], c[2], c[3], c[4]]
    }
}

/// One interval between knots: displacement as a quintic in τ = t − start; v and a are its derivatives.
#[derive(Debug, Clone, Copy)]
struct Interval {
    start: f64,
    end: f64,
    coeffs: [f64; 6],
}

impl Interval {
    /// (D, D', D'') at t.
    fn at(&self, t: f64) -> [f64; 3] {
        let tau = t - self.start;
        let c = &self.coeffs;
        let d = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let v =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        [d, v, a]
    }
}

/// One pass over the record: its intervals in order.
struct Stream {
    spline: Spline,
    integration: Integration,
    previous: Option<Knot>,
    /// Whether an earlier pass accepted the file (its errors then mean the file changed).
    again: bool,
}

impl Stream {
    fn open(source: &Arc<Source>, digests: Digests, means: Means) -> Result<Stream, RecordError> {
        let again = matches!(digests, Digests::Verify(..));
        let rows = Rows::open(source).map_err(|e| changed(e, again))?;
        Ok(Stream {
            spline: Spline {
                rows,
                windows: source.windows,
                digests,
                t0: None,
                x: Vec::new(),
                a: Vec::new(),
                m: Vec::new(),
                first: 0,
                ready: 0,
                next: 0,
                at_end: false,
            },
            integration: Integration {
                means,
                ..Default::default()
            },
            previous: None,
            again,
        })
    }

    fn next(&mut self) -> Result<Option<Interval>, RecordError> {
        let again = self.again;
        loop {
            let Some(k1) = self.spline.next_knot().map_err(|e| changed(e, again))? else {
                return Ok(None);
            };
            let Some(k0) = self.previous.replace(k1) else {
                continue; // the first knot starts the first interval
            };
            let h = k1.x - k0.x;
            let p = [
                k0.a,
                (k1.a - k0.a) / h - h * (2.0 * k0.m + k1.m) / 6.0,
                k0.m / 2.0,
                (k1.m - k0.m) / (6.0 * h),
            ];
            let coeffs = self.integration.step(p, h);
            return Ok(Some(Interval {
                start: k0.x,
                end: k1.x,
                coeffs,
            }));
        }
    }

    /// Reads to the end of the record.
    fn run(mut self) -> Result<Stream, RecordError> {
        while self.next()?.is_some() {}
        Ok(self)
    }
}

/// An error of a later pass says that the file changed.
fn changed(e: RecordError, again: bool) -> RecordError {
    if again {
        e.hint(CHANGED_HINT)
    } else {
        e
    }
}

/// What the passes found: the same for every copy of the record.
#[derive(Debug, PartialEq)]
struct Summary {
    samples: usize,
    /// Last sample time − first, s.
    length: f64,
    means: Means,
    digests: Arc<[u64]>,
    /// The largest |acceleration| of the samples, mean removed (m/s²).
    peak: f64,
    /// (D, D') at the start and at the end of the record (m, m/s).
    ends: [[f64; 2]; 2],
}

/// Where a copy of the record is in the file: the intervals around the latest time asked for.
#[derive(Default)]
struct Cursor {
    stream: Option<Stream>,
    intervals: VecDeque<Interval>,
    done: bool,
    /// The latest time asked for, and the largest step between two successive times asked for.
    latest: f64,
    stride: f64,
    failure: Option<RecordError>,
}

/// A measured record (see the module comment).
pub(crate) struct Record {
    source: Arc<Source>,
    summary: Arc<Summary>,
    /// Boxed: a signal's kinds are values of one enum, and the reading state is large.
    cursor: Box<Mutex<Cursor>>,
}

impl Record {
    /// Reads the `time` and `column` columns of the CSV file at `path`, the values multiplied by `scale`;
    /// time is shifted so that the first sample is at 0.
    pub fn read(path: &Path, time: &str, column: &str, scale: f64) -> Result<Record, RecordError> {
        Self::read_in(path, time, column, scale, WINDOWS)
    }

    fn read_in(
        path: &Path,
        time: &str,
        column: &str,
        scale: f64,
        windows: Windows,
    ) -> Result<Record, RecordError> {
        let cannot = |e: std::io::Error| RecordError {
            line: None,
            message: format!("cannot read the record: {e}"),
            hint: None,
        };
        let not_regular = || {
            RecordError {
            line: None,
            message: "not a regular file: a measured record is read more than once (its means are removed before the run)".into(),
            hint: Some("save the record to a file first".into()),
        }
        };
        // Asked before opening: opening a FIFO would wait for a writer.
        if !std::fs::metadata(path).map_err(cannot)?.is_file() {
            return Err(not_regular());
        }
        let file = File::open(path).map_err(cannot)?;
        if !file.metadata().map_err(cannot)?.is_file() {
            return Err(not_regular());
        }
        let source = Arc::new(Source {
            file: Arc::new(file),
            time: time.to_string(),
            column: column.to_string(),
            scale,
            windows,
        });
        let first = Stream::open(&source, Digests::Record(Vec::new()), Means::default())?.run()?;
        let samples = first.spline.next;
        if samples < 4 {
            let message = format!("{samples} samples; at least 4 are needed");
            return Err(RecordError {
                line: None,
                message,
                hint: None,
            });
        }
        let length = first.previous.map_or(0.0, |k| k.x);
        let digests = first.spline.digests.into_recorded();
        let again =
            |means: Means| Stream::open(&source, Digests::Verify(digests.clone(), 0), means)?.run();
        let mut means = Means {
            a: first.integration.integrals[0] / length,
            ..Default::default()
        };
        means.v = again(means)?.integration.integrals[1] / length;
        let last = again(means)?.integration;
        means.d = last.integrals[2] / length;
        let [lowest, highest] = first.spline.rows.range;
        Ok(Record {
            source,
            summary: Arc::new(Summary {
                samples,
                length,
                means,
                digests,
                peak: (highest - means.a).max(means.a - lowest),
                // From d = v = 0 at the first knot, and the integration's state at the last.
                ends: [[-means.d, -means.v], [last.d - means.d, last.v - means.v]],
            }),
            cursor: Box::default(),
        })
    }

    /// Length of the record (last sample time − first), s.
    pub fn length(&self) -> f64 {
        self.summary.length
    }

    /// Half the record's mean sampling rate (Hz): the highest frequency it can hold.
    pub fn nyquist_hz(&self) -> f64 {
        0.5 * (self.summary.samples - 1) as f64 / self.summary.length
    }

    /// The largest |acceleration| of the samples, mean removed (m/s²).
    pub fn peak(&self) -> f64 {
        self.summary.peak
    }

    /// (D, D') at the start and at the end of the record (m, m/s): what a taper multiplies there.
    pub fn ends(&self) -> [[f64; 2]; 2] {
        self.summary.ends
    }

    /// (D, D', D'') at t ∈ [0, length] (clamped). NaN once the file no longer reads as it first did
    /// ([`Record::failure`] says why).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let t = t.clamp(0.0, self.length());
        let mut cursor = self.cursor.lock().unwrap_or_else(PoisonError::into_inner);
        match cursor.interval(&self.source, &self.summary, t) {
            Ok(interval) => interval.at(t),
            Err(e) => {
                cursor.failure.get_or_insert(e);
                [f64::NAN; 3]
            }
        }
    }

    /// Why the record could not be read again during the run, if it could not.
    pub fn failure(&self) -> Option<RecordError> {
        let cursor = self.cursor.lock().unwrap_or_else(PoisonError::into_inner);
        cursor.failure.clone()
    }
}

impl Cursor {
    /// The interval holding t, reading on as far as needed. The integrator asks for increasing times but
    /// may step back within a step (a step split in two, a step the error control retries smaller), so the
    /// intervals of the last two strides are kept; a time before them reads the file again from its start.
    fn interval(
        &mut self,
        source: &Arc<Source>,
        summary: &Summary,
        t: f64,
    ) -> Result<Interval, RecordError> {
        if let Some(e) = &self.failure {
            return Err(e.clone());
        }
        if t > self.latest {
            self.stride = self.stride.max(t - self.latest);
            self.latest = t;
        }
        if self.intervals.front().is_none_or(|first| t < first.start) {
            let digests = Digests::Verify(summary.digests.clone(), 0);
            self.stream = Some(Stream::open(source, digests, summary.means)?);
            self.intervals.clear();
            self.done = false;
        }
        while !self.done && self.intervals.back().is_none_or(|last| t >= last.end) {
            match self
                .stream
                .as_mut()
                .map(Stream::next)
                .transpose()?
                .flatten()
            {
                Some(interval) => self.intervals.push_back(interval),
                None => self.done = true,
            }
            if self.intervals.len() > source.windows.core {
                let keep_from = self.latest - 2.0 * self.stride;
                while self.intervals.len() > 1 && self.intervals[0].end < keep_from {
                    self.intervals.pop_front();
                }
            }
        }
        let i = self.intervals.partition_point(|iv| iv.start <= t);
        self.intervals
            .get(i.saturating_sub(1))
            .copied()
            .ok_or_else(|| RecordError {
                line: None,
                message: "the record has no samples".into(),
                hint: None,
            })
    }
}

impl Clone for Record {
    /// A copy reads the file on its own (from the start, when first asked).
    fn clone(&self) -> Self {
        Record {
            source: self.source.clone(),
            summary: self.summary.clone(),
            cursor: Box::default(),
        }
    }
}

impl PartialEq for Record {
    fn eq(&self, other: &Self) -> bool {
        self.summary == other.summary && self.source.windows == other.source.windows
    }
}

impl std::fmt::Debug for Record {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Record")
            .field("samples", &self.summary.samples)
            .field("length", &self.summary.length)
            .field("means", &self.summary.means)
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record of `n` unevenly spaced samples with a mean, two tones and some noise.
    fn csv(n: usize) -> String {
        let mut text = String::from("time_s,a\n");
        for i in 0..n {
            let k = i as f64;
            let t = 0.25 + k * 2e-3 + 4e-4 * (1.3 * k).sin();
            let tones = (2.0 * std::f64::consts::PI * 2.3 * t).sin() + 0.3 * (40.0 * t).cos();
            let noise = ((i * 104_729) % 97) as f64 / 97.0 - 0.5;
            text += &format!("{t},{}\n", 1.1 + tones + 0.1 * noise);
        }
        text
    }

    /// `text` written to `dir/name` and read with windows of `core` knots, 40 of overlap.
    fn record(dir: &Path, name: &str, text: &str, core: usize) -> Record {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let windows = Windows { core, overlap: 40 };
        Record::read_in(&path, "time_s", "a", 1.0, windows).unwrap()
    }

    /// Knots, midpoints and the ends of a record of `n` samples (t − t₀ as the record computes it).
    fn times(text: &str) -> Vec<f64> {
        let t: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        let x: Vec<f64> = t.iter().map(|ti| ti - t[0]).collect();
        let mut out: Vec<f64> = x
            .windows(2)
            .flat_map(|w| [w[0], 0.5 * (w[0] + w[1])])
            .collect();
        out.push(x[x.len() - 1]);
        out
    }

    /// Small windows (many of them, 40 knots of overlap) give what one window over the whole record — the
    /// global spline — gives, to round-off, at every knot and between knots, both ends included.
    #[test]
    fn windowed_spline_equals_the_global_one() {
        let dir = tempfile::tempdir().unwrap();
        let text = csv(3000);
        let windowed = record(dir.path(), "w.csv", &text, 100);
        let global = record(dir.path(), "g.csv", &text, 1 << 20);
        assert_eq!(windowed.summary.samples, 3000);
        let t = times(&text);
        let values: Vec<([f64; 3], [f64; 3])> =
            t.iter().map(|&t| (windowed.at(t), global.at(t))).collect();
        for k in 0..3 {
            let scale = values.iter().map(|(_, g)| g[k].abs()).fold(0.0, f64::max);
            let worst = values
                .iter()
                .map(|(w, g)| (w[k] - g[k]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-12 * scale,
                "component {k}: {worst:e} of {scale:e}"
            );
        }
        // The first and last intervals are the same numbers (the record's own ends, in both).
        for t in [t[0], t[1], t[t.len() - 2], t[t.len() - 1]] {
            let (w, g) = (windowed.at(t), global.at(t));
            for k in 0..3 {
                assert!(
                    (w[k] - g[k]).abs() <= 1e-12 * g[k].abs().max(1e-3),
                    "{t}: {w:?} {g:?}"
                );
            }
        }
    }

    /// Times asked for out of order (back beyond the intervals kept) read the file again: same values.
    #[test]
    fn a_time_before_the_kept_intervals_reads_again() {
        let dir = tempfile::tempdir().unwrap();
        let text = csv(2000);
        let r = record(dir.path(), "r.csv", &text, 64);
        let forward: Vec<[f64; 3]> = (0..400).map(|i| r.at(i as f64 * 0.01)).collect();
        let kept = r.cursor.lock().unwrap().intervals.len();
        assert!(kept < 2000, "{kept} intervals kept");
        for i in (0..400).rev().step_by(37) {
            assert_eq!(r.at(i as f64 * 0.01), forward[i], "at {}", i as f64 * 0.01);
        }
        assert!(r.failure().is_none());
    }

    /// A record rewritten in place after it was read: the run's reading stops with an error naming the line.
    #[test]
    fn a_record_changed_while_it_is_read_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let text = csv(1000);
        let r = record(dir.path(), "r.csv", &text, 64);
        assert!(r.at(0.1)[2].is_finite());
        let edited = text
            .replace("time_s,a\n", "time_s,a\n\n")
            .replacen("0.25", "0.2", 1);
        std::io::Write::write_all(
            &mut std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(dir.path().join("r.csv"))
                .unwrap(),
            edited.as_bytes(),
        )
        .unwrap();
        let clone = r.clone();
        assert!(clone.at(1.0)[2].is_nan());
        let RecordError {
            line,
            message,
            hint,
        } = clone.failure().unwrap();
        assert!(line.is_some() && message.contains("differ"), "{message}");
        assert!(hint.unwrap().contains("has changed"));
    }
}
