//! The one guard between results and output: only finite numbers leave the tool.
//!
//! A result that holds a NaN or an infinity (a road roughness of 1e300, a speed of 1e-300, a posture
//! whose response overflows) would otherwise be printed as `NaN`, `inf` or, in JSON, `null` with exit
//! status 0. Every command's results are `serde::Serialize`; [`ensure_finite`] walks them with a
//! serializer that writes nothing and stops at the first number that is not finite, naming its place
//! (`sensors[2].vdv`) and the input that produced it. The tables, the JSON and the terminal lines are
//! made from the same values, so checking them once, before any is written, covers all three.

use serde::ser::{self, Serialize};

/// A result that holds a number that is not finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{input}: the result `{quantity}` is {value}, not a finite number: nothing is written\n  hint: {hint}")]
pub struct NotFinite {
    /// Where in the result (`sensors[2].vdv`).
    pub quantity: String,
    /// The value (NaN, inf or -inf).
    pub value: f64,
    /// The input that produced it (a posture, a road and speed, a record).
    pub input: String,
    /// What to look at.
    pub hint: String,
}

/// Refuses `result` when any number in it is NaN or infinite; `input` names what produced it, `hint`
/// what to check (the inputs' units and sizes, usually).
pub fn ensure_finite<T: Serialize + ?Sized>(
    result: &T,
    input: &str,
    hint: &str,
) -> Result<(), NotFinite> {
    let mut walker = Walker::default();
    match result.serialize(&mut walker) {
        Ok(()) => Ok(()),
        Err(Found(quantity, value)) => Err(NotFinite {
            quantity: if quantity.is_empty() {
                "value".into()
            } else {
                quantity
            },
            value,
            input: input.to_string(),
            hint: hint.to_string(),
        }),
    }
}

/// Refuses one named number.
pub fn ensure_finite_value(
    quantity: &str,
    value: f64,
    input: &str,
    hint: &str,
) -> Result<(), NotFinite> {
    if value.is_finite() {
        return Ok(());
    }
    Err(NotFinite {
        quantity: quantity.to_string(),
        value,
        input: input.to_string(),
        hint: hint.to_string(),
    })
}

/// The place and value of the first number found not finite (the walk's "error").
#[derive(Debug)]
struct Found(String, f64);

impl std::fmt::Display for Found {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}", self.0, self.1)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<M: std::fmt::Display>(_: M) -> Self {
        // A type that refuses to serialize holds no number to check.
        Found(String::new(), 0.0)
    }
}

/// A serializer that keeps the path to the value being visited and writes nothing.
#[derive(Default)]
struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn place(&self) -> String {
        let mut s = String::new();
        for p in &self.path {
            if p.starts_with('[') || s.is_empty() {
                s.push_str(p);
            } else {
                s.push('.');
                s.push_str(p);
            }
        }
        s
    }

    fn number(&self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(self.place(), v))
        }
    }

    fn nested<T: Serialize + ?Sized>(&mut self, part: String, value: &T) -> Result<(), Found> {
        self.path.push(part);
        let r = value.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// A sequence, tuple, map or struct being walked: counts its elements for their `[i]`.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
    key: Option<String>,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let i = self.index;
        self.index += 1;
        self.walker.nested(format!("[{i}]"), value)
    }
}

macro_rules! ignore {
    ($($name:ident: $t:ty),*) => {
        $(fn $name(self, _: $t) -> Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.nested(variant.to_string(), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        Ok(self.compound())
    }
}

impl Walker {
    fn compound(&mut self) -> Compound<'_> {
        Compound {
            walker: self,
            index: 0,
            key: None,
        }
    }
}

macro_rules! sequence {
    ($($tr:ident: $method:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        })*
    };
}

sequence!(SerializeSeq: serialize_element, SerializeTuple: serialize_element,
    SerializeTupleStruct: serialize_field, SerializeTupleVariant: serialize_field);

macro_rules! fields {
    ($($tr:ident),*) => {
        $(impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Found> {
                self.walker.nested(key.to_string(), value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        })*
    };
}

fields!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // A key is named by its text when it is one (sensor and support names are).
        self.key = serde_json::to_value(key)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let i = self.index;
        self.index += 1;
        let part = self.key.take().unwrap_or_else(|| format!("[{i}]"));
        self.walker.nested(part, value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Sensor {
        name: &'static str,
        a_w: f64,
        vdv: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Ride {
        speed: f64,
        sensors: Vec<Sensor>,
    }

    #[test]
    fn the_first_number_not_finite_is_named_with_its_place() {
        let ok = Ride {
            speed: 20.0,
            sensors: vec![Sensor {
                name: "a",
                a_w: 1.0,
                vdv: None,
            }],
        };
        assert!(ensure_finite(&ok, "ride", "").is_ok());
        let bad = Ride {
            speed: 20.0,
            sensors: vec![
                Sensor {
                    name: "a",
                    a_w: 1.0,
                    vdv: Some(2.0),
                },
                Sensor {
                    name: "b",
                    a_w: 1.0,
                    vdv: Some(f64::NAN),
                },
            ],
        };
        let e = ensure_finite(&bad, "road C at 20 m/s", "check the units").unwrap_err();
        assert_eq!(e.quantity, "sensors[1].vdv");
        assert!(e.value.is_nan());
        let text = e.to_string();
        assert!(
            text.starts_with("road C at 20 m/s: the result `sensors[1].vdv` is NaN"),
            "{text}"
        );
        let map: std::collections::BTreeMap<&str, [f64; 2]> =
            [("head", [1.0, f64::INFINITY])].into_iter().collect();
        assert_eq!(
            ensure_finite(&map, "x", "").unwrap_err().quantity,
            "head[1]"
        );
        assert_eq!(
            ensure_finite(&f64::NEG_INFINITY, "x", "")
                .unwrap_err()
                .quantity,
            "value"
        );
    }
}

/// Whether a table cell or a word of a line spells a number that is not finite, as Rust formats one
/// (`NaN`, `inf`, `-inf`).
pub fn is_not_finite_word(w: &str) -> bool {
    matches!(w, "NaN" | "inf" | "-inf" | "+inf" | "-NaN")
}

/// A word of `line` that is a number not finite (for the terminal: a line is refused before it is
/// printed).
pub fn not_finite_word(line: &str) -> Option<&str> {
    line.split(|c: char| c.is_whitespace() || ",;:()=[]{}\"".contains(c))
        .find(|w| is_not_finite_word(w))
}

/// A CSV written through this writer may not hold a cell that is `NaN` or `inf`: the write fails with an
/// error naming the line and the column (by its header). Every table of [`crate::output::table::write_to`]
/// goes through it, so no table leaves the tool with such a cell, whatever computed it.
pub struct FiniteCells<'a> {
    inner: &'a mut dyn std::io::Write,
    /// The header's cells (line 1).
    header: Vec<String>,
    /// 1-based line and 0-based column of the cell being written.
    line: usize,
    column: usize,
    /// The cell so far (only its first bytes: a longer cell is no special word).
    cell: Vec<u8>,
    /// The cell began with a quote (text), or is too long to be a special word.
    quoted: bool,
    /// Inside a quoted field: commas and line ends are part of it.
    in_quotes: bool,
}

/// Longest cell kept to compare: `-inf` and `NaN` are short, the header's names are kept whole.
const KEPT: usize = 8;

impl<'a> FiniteCells<'a> {
    /// Guards `inner`.
    pub fn new(inner: &'a mut dyn std::io::Write) -> FiniteCells<'a> {
        FiniteCells {
            inner,
            header: Vec::new(),
            line: 1,
            column: 0,
            cell: Vec::new(),
            quoted: false,
            in_quotes: false,
        }
    }

    fn end_cell(&mut self) -> std::io::Result<()> {
        let text = String::from_utf8_lossy(&self.cell).into_owned();
        if self.line == 1 {
            self.header.push(text);
        } else if !self.quoted && is_not_finite_word(text.trim()) {
            let column = self
                .header
                .get(self.column)
                .map_or(format!("column {}", self.column + 1), |h| format!("`{h}`"));
            return Err(std::io::Error::other(format!(
                "line {}, {column}: the result is {}, not a finite number (nothing more is written)\n  hint: an input far out of range (a unit error, an unstable or singular model) gives this: check the inputs",
                self.line,
                text.trim()
            )));
        }
        self.cell.clear();
        self.quoted = false;
        self.column += 1;
        Ok(())
    }
}

impl std::io::Write for FiniteCells<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        for &b in buf {
            match b {
                b'"' => {
                    self.quoted |= self.cell.is_empty();
                    self.in_quotes = !self.in_quotes;
                }
                b',' if !self.in_quotes => self.end_cell()?,
                b'\n' if !self.in_quotes => {
                    self.end_cell()?;
                    self.line += 1;
                    self.column = 0;
                }
                _ if self.line == 1 || self.cell.len() < KEPT => self.cell.push(b),
                // A long cell is no special word: keep it from matching by its first bytes alone.
                _ => self.quoted = true,
            }
        }
        self.inner.write_all(buf)?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod table_tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn a_table_cell_not_finite_is_refused_with_its_column() {
        let mut out = Vec::new();
        let mut w = FiniteCells::new(&mut out);
        write!(w, "f_hz,am\n1,2.5\n").unwrap();
        let e = writeln!(w, "2,NaN").unwrap_err().to_string();
        assert!(e.starts_with("line 3, `am`: the result is NaN"), "{e}");
        let mut out = Vec::new();
        let mut w = FiniteCells::new(&mut out);
        // Text that holds the letters is no number; `-inf` split over two writes still is.
        write!(w, "name,x\n\"NaN\",information\n\"a,NaN\",1\ninfinite,-i").unwrap();
        assert!(writeln!(w, "nf").is_err());
        assert_eq!(not_finite_word("a_w = inf m/s²"), Some("inf"));
        assert_eq!(not_finite_word("informational 0.5"), None);
    }
}
