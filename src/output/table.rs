//! Writing tables to a file (atomically) or to stdout, so every command treats `-o` the same way.

use std::io::{self, Write};
use std::path::Path;

use super::atomic::write_atomic;

/// Writes with `write` to `path` atomically, or to stdout when `path` is `None`.
pub fn write_to<F>(path: Option<&Path>, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    match path {
        Some(p) => write_atomic(p, write),
        None => {
            let stdout = io::stdout();
            let mut lock = stdout.lock();
            write(&mut lock)?;
            lock.flush()
        }
    }
}

/// A CSV field: quoted (with inner quotes doubled) when it holds a comma, a quote or a newline.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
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
        if !x.is_finite() || x == 0.0 {
            return write!(f, "{x}");
        }
        // Format the scientific form once, on the stack, and count what the positional form would take:
        // the shortest round-trip digits are the same in both.
        let mut buf = [0u8; 32];
        let mut cursor = std::io::Cursor::new(&mut buf[..]);
        if write!(cursor, "{x:e}").is_err() {
            return write!(f, "{x}");
        }
        let len = cursor.position() as usize;
        let sci = std::str::from_utf8(&buf[..len]).map_err(|_| std::fmt::Error)?;
        let Some((mantissa, exp)) = sci.split_once('e') else {
            return write!(f, "{x}");
        };
        let digits = mantissa.bytes().filter(u8::is_ascii_digit).count() as i64;
        let exp: i64 = exp.parse().map_err(|_| std::fmt::Error)?;
        let sign = i64::from(x < 0.0);
        let positional = sign
            + if exp >= 0 {
                // Integer digits, then a point and the fraction when there are digits left over.
                if digits > exp + 1 {
                    digits + 1
                } else {
                    exp + 1
                }
            } else {
                // "0." then the leading zeros and the digits.
                2 + (-exp - 1) + digits
            };
        if (sci.len() as i64) < positional {
            f.write_str(sci)
        } else {
            write!(f, "{x}")
        }
    }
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
