//! Reading CSV tables through the `csv` crate, row by row in constant memory: the time records of
//! exposure and of file excitations, road profiles, measured datasets, spectra, shards. The first row is
//! the header (a spreadsheet's byte-order mark removed); blank lines and lines starting with `#` are
//! skipped; cells are trimmed; every error names its 1-based line, so each reader above can say where a
//! file is wrong and how to fix it. No line may be longer than [`MAX_LINE_BYTES`]: a file without line
//! breaks is refused at that length instead of being read whole.

use std::io::Read;

/// The longest line read (bytes).
pub const MAX_LINE_BYTES: u64 = 1 << 20;

/// An error in a CSV table, at a line (None: the file as a whole), with a hint where one helps.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
pub struct CsvError {
    /// The 1-based line.
    pub line: Option<u64>,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: Option<String>,
}

impl CsvError {
    /// An error at `line` without a hint.
    pub fn at(line: u64, message: impl Into<String>) -> CsvError {
        CsvError {
            line: Some(line),
            message: message.into(),
            hint: None,
        }
    }

    /// The same error with a hint.
    pub fn hint(mut self, hint: impl Into<String>) -> CsvError {
        self.hint = Some(hint.into());
        self
    }
}

/// A CSV table being read: the header has been read, rows come one at a time.
pub struct CsvRows<R: Read> {
    reader: csv::Reader<LineFilter<R>>,
    record: csv::StringRecord,
    columns: Vec<String>,
    header_line: u64,
}

/// One row: its line and its cells.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// The 1-based line of the row.
    pub line: u64,
    record: &'a csv::StringRecord,
}

impl<R: Read> CsvRows<R> {
    /// Reads the header of `input`; `Ok(None)` when the table has no line at all.
    pub fn new(input: R, buffer_bytes: usize) -> Result<Option<CsvRows<R>>, CsvError> {
        Self::with_delimiter(input, buffer_bytes, b',')
    }

    /// [`CsvRows::new`] with another cell separator (`;` of a decimal-comma locale).
    pub fn with_delimiter(
        input: R,
        buffer_bytes: usize,
        delimiter: u8,
    ) -> Result<Option<CsvRows<R>>, CsvError> {
        let reader = csv::ReaderBuilder::new()
            .delimiter(delimiter)
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .buffer_capacity(buffer_bytes)
            .from_reader(LineFilter::new(input));
        let mut rows = CsvRows {
            reader,
            record: csv::StringRecord::new(),
            columns: Vec::new(),
            header_line: 0,
        };
        let Some(header) = rows.next()? else {
            return Ok(None);
        };
        let line = header.line;
        let columns = header
            .record
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let c = if i == 0 {
                    c.trim_start_matches('\u{feff}')
                } else {
                    c
                };
                c.trim().to_string()
            })
            .collect();
        rows.columns = columns;
        rows.header_line = line;
        Ok(Some(rows))
    }

    /// The header's column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The line of the header.
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    /// The index of column `name` (its first, see [`CsvRows::distinct`]); an error naming the columns
    /// there are when it is missing.
    pub fn column(&self, name: &str) -> Result<usize, CsvError> {
        self.columns.iter().position(|c| c == name).ok_or_else(|| {
            CsvError::at(self.header_line, format!("no column `{name}`"))
                .hint(format!("the columns are: {}", self.columns.join(", ")))
        })
    }

    /// An error if the header names any of `names` more than once.
    pub fn distinct(&self, names: &[&str]) -> Result<(), CsvError> {
        match names
            .iter()
            .find(|n| self.columns.iter().filter(|c| c == *n).count() > 1)
        {
            Some(dup) => Err(CsvError::at(
                self.header_line,
                format!("the header names column `{dup}` more than once"),
            )
            .hint("give each column a distinct name")),
            None => Ok(()),
        }
    }

    /// The next row, or `None` at the end of the table. (Not an `Iterator`: a row borrows the reader.)
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Result<Option<Row<'_>>, CsvError> {
        let more = self.reader.read_record(&mut self.record).map_err(|e| {
            let line = Some(self.reader.get_ref().failed_line());
            CsvError {
                line,
                message: match e.kind() {
                    csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::InvalidData => {
                        io.to_string()
                    }
                    csv::ErrorKind::Io(io) => format!("cannot read: {io}"),
                    csv::ErrorKind::Utf8 { .. } => "the line is not UTF-8 text".into(),
                    _ => format!("cannot read: {e}"),
                },
                hint: Some("a table is text: one row per line, cells separated by commas".into()),
            }
        })?;
        if !more {
            return Ok(None);
        }
        // The csv crate's own line numbers are off after blank lines (rust-csv issues 184, 208):
        // each record is one line the filter passed on, numbered as the filter counted it.
        let line = self.reader.get_mut().take_line();
        Ok(Some(Row {
            line,
            record: &self.record,
        }))
    }
}

impl<'a> Row<'a> {
    /// The number of cells.
    pub fn len(&self) -> usize {
        self.record.len()
    }

    /// Whether the row has no cell.
    pub fn is_empty(&self) -> bool {
        self.record.is_empty()
    }

    /// Cell `i` (trimmed; empty when the row is shorter).
    pub fn cell(&self, i: usize) -> &'a str {
        self.record.get(i).unwrap_or("")
    }

    /// The cells.
    pub fn cells(&self) -> impl Iterator<Item = &'a str> {
        self.record.iter()
    }

    /// An error unless the row has one cell per column of a header of `columns`.
    pub fn expect_cells(&self, columns: usize) -> Result<(), CsvError> {
        if self.len() == columns {
            Ok(())
        } else {
            Err(CsvError::at(
                self.line,
                format!("{} cells, the header has {columns} columns", self.len()),
            )
            .hint("every row needs one value per column"))
        }
    }

    /// Cell `i` of column `name` as a finite number.
    pub fn number(&self, i: usize, name: &str) -> Result<f64, CsvError> {
        let text = self.cell(i);
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(CsvError::at(
                self.line,
                format!("column `{name}`: `{text}` is not finite"),
            )
            .hint("remove or repair the row")),
            Err(_) => Err(CsvError::at(
                self.line,
                format!("column `{name}`: `{text}` is not a number"),
            )
            .hint("cells hold plain decimal numbers (SI units)")),
        }
    }
}

/// What the csv reader reads: the lines of the input that hold cells, each whole, with their numbers.
/// Blank lines and `#` comments (after optional blanks) are left out, a byte-order mark at the start is
/// dropped, and a line longer than [`MAX_LINE_BYTES`] is an error as soon as it is that long, so the csv
/// reader never buffers more.
struct LineFilter<R> {
    input: std::io::BufReader<R>,
    /// The line being handed out, and how much of it has been.
    line: Vec<u8>,
    served: usize,
    /// Lines read so far (the number of the last one).
    read: u64,
    /// The numbers of the lines handed out whose records the csv reader has not taken yet.
    numbers: std::collections::VecDeque<u64>,
}

impl<R: Read> LineFilter<R> {
    fn new(input: R) -> LineFilter<R> {
        LineFilter {
            input: std::io::BufReader::new(input),
            line: Vec::new(),
            served: 0,
            read: 0,
            numbers: std::collections::VecDeque::new(),
        }
    }

    /// The number of the line of the record just read.
    fn take_line(&mut self) -> u64 {
        self.numbers.pop_front().unwrap_or(self.read)
    }

    /// The line a read error is on: the first not taken yet, or the one the error stopped in.
    fn failed_line(&self) -> u64 {
        self.numbers.front().copied().unwrap_or(self.read.max(1))
    }

    /// Reads on to the next line that holds cells; false at the end of the input.
    fn next_line(&mut self) -> std::io::Result<bool> {
        use std::io::BufRead;
        loop {
            self.line.clear();
            self.served = 0;
            let n = match (&mut self.input)
                .take(MAX_LINE_BYTES + 1)
                .read_until(b'\n', &mut self.line)
            {
                Ok(0) => return Ok(false),
                Ok(n) => n,
                Err(e) => {
                    self.read += 1;
                    return Err(e);
                }
            };
            self.read += 1;
            if n as u64 > MAX_LINE_BYTES {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("the line is longer than {} MB", MAX_LINE_BYTES >> 20),
                ));
            }
            if self.read == 1 && self.line.starts_with("\u{feff}".as_bytes()) {
                self.line.drain(..3);
            }
            if !self.line.ends_with(b"\n") {
                self.line.push(b'\n');
            }
            let text = self.line.trim_ascii_start();
            if !text.is_empty() && !text.starts_with(b"#") {
                self.numbers.push_back(self.read);
                return Ok(true);
            }
        }
    }
}

impl<R: Read> Read for LineFilter<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.served == self.line.len() && !self.next_line()? {
            return Ok(0);
        }
        let n = buf.len().min(self.line.len() - self.served);
        buf[..n].copy_from_slice(&self.line[self.served..self.served + n]);
        self.served += n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(text: &str) -> CsvRows<&[u8]> {
        CsvRows::new(text.as_bytes(), 64).unwrap().unwrap()
    }

    #[test]
    fn header_rows_lines_and_comments() {
        let mut r = rows("\u{feff}time_s , a\n# a comment\n\n  \n0, 1.5\n\"1\",2\n");
        assert_eq!(r.columns(), ["time_s", "a"]);
        let row = r.next().unwrap().unwrap();
        assert_eq!(
            (row.line, row.cell(0), row.number(1, "a")),
            (5, "0", Ok(1.5))
        );
        let row = r.next().unwrap().unwrap();
        assert_eq!((row.line, row.number(0, "t")), (6, Ok(1.0)));
        assert!(r.next().unwrap().is_none());
        assert_eq!(r.column("a"), Ok(1));
        assert!(r
            .column("b")
            .unwrap_err()
            .hint
            .unwrap()
            .contains("time_s, a"));
    }

    #[test]
    fn bad_cells_and_long_lines_are_errors_at_their_line() {
        let mut r = rows("t,a\n0,x\n");
        let e = r.next().unwrap().unwrap().number(1, "a").unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (Some(2), "column `a`: `x` is not a number")
        );
        let mut r = rows("t,a\n0,inf\n1\n");
        assert!(r.next().unwrap().unwrap().number(1, "a").is_err());
        let e = r.next().unwrap().unwrap().expect_cells(2).unwrap_err();
        assert_eq!(e.line, Some(3));
        let long = format!("t\n{}", "1".repeat(MAX_LINE_BYTES as usize + 10));
        let mut r = rows(&long);
        let e = r.next().unwrap_err();
        assert!(e.message.contains("longer than 1 MB"), "{e}");
        assert_eq!(e.line, Some(2));
        assert!(CsvRows::new(&b""[..], 64).unwrap().is_none());
    }
}
