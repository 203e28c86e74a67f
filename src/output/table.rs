//! Writing tables to a file (atomically) or to stdout, so every command treats `-o` the same way.

use std::io::{self, Write};
use std::path::Path;

use super::atomic::write_atomic;

/// Writes with `write` to `path` atomically, or to stdout when `path` is `None`; a cell that is NaN or
/// infinite fails the write ([`super::finite::FiniteCells`]).
pub fn write_to<F>(path: Option<&Path>, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    // Every table passes the finite-number guard on its way out: a NaN or inf cell is an error, and an
    // atomic file is then not written at all.
    match path {
        Some(p) => write_atomic(p, |w| write(&mut super::finite::FiniteCells::new(w))),
        None => {
            let stdout = io::stdout();
            let mut lock = stdout.lock();
            write(&mut super::finite::FiniteCells::new(&mut lock))?;
            lock.flush()
        }
    }
}

/// One row of a table: its cells as text.
pub type Record = Vec<String>;

/// Writes `header` then `rows` as CSV through the csv crate: cells quoted only where they must be (a
/// comma, a quote or a line break in them), rows ended by `\n`.
pub fn write_records(w: &mut dyn Write, header: &[&str], rows: &[Record]) -> io::Result<()> {
    let mut out = CsvOut::new(w, header)?;
    for r in rows {
        out.record(r)?;
    }
    out.finish()
}

/// A CSV table being written through the csv crate, row by row: cells are anything displayable, quoted
/// only where they must be, rows ended by `\n`. Dropping it without [`CsvOut::finish`] loses nothing
/// written so far except what the csv crate still buffers, so always finish.
pub struct CsvOut<'w> {
    out: csv::Writer<&'w mut dyn Write>,
    cell: String,
}

impl<'w> CsvOut<'w> {
    /// Starts a table on `w` with its header.
    pub fn new<S: AsRef<str>>(w: &'w mut dyn Write, header: &[S]) -> io::Result<CsvOut<'w>> {
        let mut out = csv::WriterBuilder::new().from_writer(w);
        out.write_record(header.iter().map(AsRef::as_ref))?;
        Ok(CsvOut {
            out,
            cell: String::new(),
        })
    }

    /// Writes one row.
    pub fn row(&mut self, cells: &[&dyn std::fmt::Display]) -> io::Result<()> {
        for c in cells {
            self.cell.clear();
            std::fmt::Write::write_fmt(&mut self.cell, format_args!("{c}"))
                .map_err(io::Error::other)?;
            self.out.write_field(&self.cell)?;
        }
        self.out.write_record(None::<&[u8]>)?;
        Ok(())
    }

    /// Writes one row of numbers, each in its shortest exact form ([`Num`]).
    pub fn numbers(&mut self, values: impl IntoIterator<Item = f64>) -> io::Result<()> {
        for v in values {
            self.cell.clear();
            std::fmt::Write::write_fmt(&mut self.cell, format_args!("{}", Num(v)))
                .map_err(io::Error::other)?;
            self.out.write_field(&self.cell)?;
        }
        self.out.write_record(None::<&[u8]>)?;
        Ok(())
    }

    /// Writes one row of cells given as text.
    pub fn record<S: AsRef<[u8]>>(&mut self, cells: impl IntoIterator<Item = S>) -> io::Result<()> {
        self.out.write_record(cells)?;
        Ok(())
    }

    /// Flushes the table to its writer.
    pub fn finish(mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// A number cell in its shortest exact form: Rust's shortest round-trip digits, in positional notation or
/// in scientific notation (`-2.7555561673236814e-15`), whichever is shorter (positional on a tie). The
/// value reads back bit for bit, and small values do not spell out every leading zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use std::io::Write as _;
        let x = self.0;
        // Format the positional form once, on the stack, and count what the scientific form would take:
        // the shortest round-trip digits are the same in both, so only the rare value whose scientific
        // form is shorter (tiny, huge or a round integer) is formatted a second time.
        let mut buf = [0u8; 400];
        let mut cursor = std::io::Cursor::new(&mut buf[..]);
        if !x.is_finite() || write!(cursor, "{x}").is_err() {
            return write!(f, "{x}");
        }
        let len = cursor.position() as usize;
        let positional = std::str::from_utf8(&buf[..len]).map_err(|_| std::fmt::Error)?;
        if scientific_len(positional) < positional.len() {
            write!(f, "{x:e}")
        } else {
            f.write_str(positional)
        }
    }
}

/// The length of Rust's `{:e}` form of the number whose shortest positional form is `p` (`-0.00123`,
/// `1200`, `3.5`): the same significant digits, one before the point, then `e` and the exponent.
fn scientific_len(p: &str) -> usize {
    let (sign, body) = match p.strip_prefix('-') {
        Some(b) => (1, b),
        None => (0, p),
    };
    let (int, frac) = body.split_once('.').unwrap_or((body, ""));
    let (digits, exponent) = if int.trim_start_matches('0').is_empty() {
        // 0.000ddd: the exponent counts the zeros after the point.
        let zeros = frac.len() - frac.trim_start_matches('0').len();
        (frac.len() - zeros, -(zeros as i64) - 1)
    } else {
        let int = int.trim_start_matches('0');
        let significant = if frac.is_empty() {
            int.trim_end_matches('0').len()
        } else {
            int.len() + frac.len()
        };
        (significant.max(1), int.len() as i64 - 1)
    };
    let point = usize::from(digits > 1);
    let exponent_len =
        usize::from(exponent < 0) + exponent.unsigned_abs().max(1).ilog10() as usize + 1;
    sign + digits + point + 1 + exponent_len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact() {
        for (v, text) in [
            (-2.7555561673236814e-15, "-2.7555561673236814e-15"),
            (0.5, "0.5"),
            (20.0, "20"),
            (1000.0, "1e3"),
            (1234.5, "1234.5"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(Num(v).to_string(), text);
        }
        // Exact, and the shorter of the two notations (positional on a tie), over decades of magnitude.
        let mut v = 1.234_567_890_123e-310_f64;
        while v.is_finite() {
            for x in [v, -v, v.round(), 1.0 / v] {
                let (p, e) = (format!("{x}"), format!("{x:e}"));
                let shorter = if e.len() < p.len() { e } else { p };
                assert_eq!(Num(x).to_string(), shorter, "{x:e}");
                assert_eq!(Num(x).to_string().parse::<f64>().unwrap(), x);
            }
            v *= 7.77;
        }
    }
}
