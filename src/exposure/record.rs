//! Streaming reader of time records: a CSV with a `time_s` column (s, uniform sampling, increasing) and signal
//! columns, read one row at a time in constant memory. Simulation CSVs (`time_s,a_head_z,...`) are records.

use std::collections::VecDeque;
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::model::csv_rows::{CsvError, CsvRows};

/// The name of the time column, s.
pub const TIME_COLUMN: &str = "time_s";
/// Rows read ahead to estimate the sampling interval before any row is handed out.
const LOOKAHEAD_ROWS: usize = 1024;
/// A step may differ from the sampling interval by this fraction (plus the printed time resolution).
const STEP_TOLERANCE: f64 = 0.01;

const MONOTONIC_HINT: &str = "`time_s` must increase strictly (no repeated or out-of-order rows)";

/// An error in a record, with the file, the 1-based line and a hint.
#[derive(Debug, thiserror::Error)]
#[error("{}:{line}: {message}\n  hint: {hint}", path.display())]
pub struct RecordError {
    /// The record file.
    pub path: PathBuf,
    /// 1-based line number (0: the file as a whole).
    pub line: u64,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: String,
}

/// A record being read: the header has been parsed, rows come one at a time.
pub struct RecordReader {
    path: PathBuf,
    rows: CsvRows<Box<dyn Read>>,
    time_index: usize,
    selected: Vec<usize>,
    /// The names of `time_index` and `selected`, for errors.
    names: Vec<String>,
    /// The line of the last row read.
    line: u64,
    ahead: VecDeque<(u64, Vec<f64>)>,
    dt_s: f64,
    time_resolution_s: f64,
    previous_time: Option<f64>,
    row: Vec<f64>,
}

impl std::fmt::Debug for RecordReader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RecordReader")
            .field("path", &self.path)
            .field("columns", &self.rows.columns())
            .finish()
    }
}

impl RecordReader {
    /// Opens `path` and selects the signal columns `wanted` (by header name); each row then yields
    /// `[time_s, wanted...]`. Columns not selected are not parsed.
    pub fn open(path: &Path, wanted: &[&str]) -> Result<Self, RecordError> {
        // A record of any length is read as a stream, but it must end: a FIFO would wait for a writer,
        // /dev/zero is one endless line.
        let (file, _) =
            crate::model::input::open_regular(path, "the record").map_err(|e| RecordError {
                path: path.to_path_buf(),
                line: 0,
                message: e.to_string(),
                hint: "check the path of the record".into(),
            })?;
        Self::from_reader(path, Box::new(file), wanted)
    }

    /// Reads a record from any input; `path` only names it in errors.
    pub fn from_reader(
        path: &Path,
        input: Box<dyn Read>,
        wanted: &[&str],
    ) -> Result<Self, RecordError> {
        let at = |e: CsvError| {
            located(
                path,
                e,
                "a record holds one number per column, separated by commas",
            )
        };
        let rows = CsvRows::new(input, 1 << 20)
            .map_err(at)?
            .ok_or_else(|| RecordError {
                path: path.to_path_buf(),
                line: 1,
                message: "the record is empty".into(),
                hint: "a record starts with a header line `time_s,...`".into(),
            })?;
        // The header's own problems first (a name given twice), then what is missing, time first.
        let names: Vec<&str> = std::iter::once(TIME_COLUMN)
            .chain(wanted.iter().copied())
            .collect();
        rows.distinct(&names).map_err(at)?;
        if rows.column(TIME_COLUMN).is_err() {
            return Err(RecordError {
                path: path.to_path_buf(),
                line: rows.header_line(),
                message: format!("no `{TIME_COLUMN}` column"),
                hint: format!("the columns are: {}", rows.columns().join(", ")),
            });
        }
        let indices: Vec<usize> = names
            .iter()
            .map(|n| rows.column(n))
            .collect::<Result<_, _>>()
            .map_err(at)?;
        let mut reader = RecordReader {
            path: path.to_path_buf(),
            line: rows.header_line(),
            rows,
            time_index: indices[0],
            selected: indices[1..].to_vec(),
            names: names.iter().map(|n| n.to_string()).collect(),
            ahead: VecDeque::new(),
            dt_s: f64::NAN,
            time_resolution_s: 0.0,
            previous_time: None,
            row: vec![0.0; wanted.len() + 1],
        };
        reader.read_ahead()?;
        Ok(reader)
    }

    /// The file read (as named in errors).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The header's column names.
    pub fn columns(&self) -> &[String] {
        self.rows.columns()
    }

    /// The sampling interval, s (the mean step of the first rows).
    pub fn sample_interval_s(&self) -> f64 {
        self.dt_s
    }

    /// The sampling rate, Hz.
    pub fn sampling_rate_hz(&self) -> f64 {
        1.0 / self.dt_s
    }

    fn error(&self, line: u64, message: String, hint: impl Into<String>) -> RecordError {
        RecordError {
            path: self.path.clone(),
            line,
            message,
            hint: hint.into(),
        }
    }

    /// Reads the next row into `self.row` = [time, selected...]; false at the end of the record. With
    /// `time_text`, the time cell's text is handed to it (the printed resolution is read from it).
    fn read_row(&mut self, time_text: Option<&mut dyn FnMut(&str)>) -> Result<bool, RecordError> {
        let path = &self.path;
        let columns = self.rows.columns().len();
        let Some(row) = self
            .rows
            .next()
            .map_err(|e| located(path, e, "the file may be truncated or not text"))?
        else {
            return Ok(false);
        };
        self.line = row.line;
        let fail = |e: CsvError| located(path, e, "");
        row.expect_cells(columns).map_err(fail)?;
        for (slot, index) in std::iter::once(self.time_index)
            .chain(self.selected.iter().copied())
            .enumerate()
        {
            self.row[slot] = row.number(index, &self.names[slot]).map_err(fail)?;
        }
        if let Some(f) = time_text {
            f(row.cell(self.time_index));
        }
        Ok(true)
    }

    /// Reads the first rows to fix the sampling interval (their mean step) and the printed time resolution.
    fn read_ahead(&mut self) -> Result<(), RecordError> {
        let mut decimals = 0usize;
        let mut text = |t: &str| {
            if !t.contains(['e', 'E']) {
                decimals = decimals.max(t.split_once('.').map_or(0, |(_, d)| d.len()));
            }
        };
        while self.ahead.len() < LOOKAHEAD_ROWS && self.read_row(Some(&mut text))? {
            if let Some((_, prev)) = self.ahead.back() {
                if self.row[0] <= prev[0] {
                    let message = format!("time goes from {} s to {} s", prev[0], self.row[0]);
                    return Err(self.error(self.line, message, MONOTONIC_HINT));
                }
            }
            self.ahead.push_back((self.line, self.row.clone()));
        }
        if self.ahead.len() < 2 {
            return Err(self.error(
                self.line,
                "fewer than two samples".into(),
                "a record needs at least two rows",
            ));
        }
        // The median step is robust to a gap among the first rows (which `check_time` then reports); the mean
        // over all of them is more precise when the printed times are rounded, so it is used when it agrees.
        let mut steps: Vec<f64> = self
            .ahead
            .iter()
            .zip(self.ahead.iter().skip(1))
            .map(|(a, b)| b.1[0] - a.1[0])
            .collect();
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        let (first, last) = (self.ahead[0].1[0], self.ahead[self.ahead.len() - 1].1[0]);
        let mean = (last - first) / (self.ahead.len() - 1) as f64;
        self.time_resolution_s = if decimals > 0 {
            10f64.powi(-(decimals as i32))
        } else {
            0.0
        };
        self.dt_s = if (mean - median).abs() <= self.step_tolerance(median) {
            mean
        } else {
            median
        };
        if self.dt_s.is_nan() || self.dt_s <= 0.0 {
            let line = self.ahead[1].0;
            return Err(self.error(
                line,
                "time does not increase".into(),
                "`time_s` must increase row by row",
            ));
        }
        Ok(())
    }

    /// How far a step may be from the sampling interval `dt`: 1 % plus the printed time resolution (rounded
    /// times), but never half a step, so a gap is always caught.
    fn step_tolerance(&self, dt: f64) -> f64 {
        (STEP_TOLERANCE * dt + self.time_resolution_s).min(0.5 * dt)
    }

    fn check_time(&mut self, line: u64, t: f64) -> Result<(), RecordError> {
        if let Some(prev) = self.previous_time {
            let step = t - prev;
            if step <= 0.0 {
                return Err(self.error(
                    line,
                    format!("time goes from {prev} s to {t} s"),
                    MONOTONIC_HINT,
                ));
            }
            if (step - self.dt_s).abs() > self.step_tolerance(self.dt_s) {
                return Err(self.error(
                    line,
                    format!(
                        "time step {step} s, the record's sampling interval is {} s",
                        self.dt_s
                    ),
                    "the record must be uniformly sampled (no gaps): resample it first",
                ));
            }
        }
        self.previous_time = Some(t);
        Ok(())
    }

    /// The next row as `[time_s, selected columns...]`, or `None` at the end of the record.
    pub fn next_row(&mut self) -> Result<Option<&[f64]>, RecordError> {
        if let Some((line, row)) = self.ahead.pop_front() {
            self.check_time(line, row[0])?;
            self.row.copy_from_slice(&row);
            return Ok(Some(&self.row));
        }
        if !self.read_row(None)? {
            return Ok(None);
        }
        self.check_time(self.line, self.row[0])?;
        Ok(Some(&self.row))
    }
}

/// A table error of the record at `path`, with `hint` where the table gave none.
fn located(path: &Path, e: CsvError, hint: &str) -> RecordError {
    RecordError {
        path: path.to_path_buf(),
        line: e.line.unwrap_or(0),
        message: e.message,
        hint: e.hint.unwrap_or_else(|| hint.to_string()),
    }
}
