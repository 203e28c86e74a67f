//! Identifiers the user types, parsed once at the edge: an input (`seat:z`) and a reported quantity
//! (`T_head_z`, `AM_seat_pan_z`, `DPMI_seat_pan_x`). Inside, analyses and checks name inputs and quantities
//! through these types, so a misspelt family or direction is a compile error, not a silent miss.
//!
//! They name things by the model's names (channel, sensor, support), not by index: one id means the
//! same in every posture of a study, whichever model it is looked up in.

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use super::parts::Direction;

/// An input: a channel moving the supports on it, in one direction, written `channel:direction`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct InputId {
    /// The channel's name (`seat`, `floor`, `road`).
    pub channel: Cow<'static, str>,
    /// The direction it moves in.
    pub direction: Direction,
}

impl InputId {
    /// Vertical seat motion: the input every biodynamic dataset of the seated body is measured under.
    pub const SEAT_Z: InputId = InputId {
        channel: Cow::Borrowed("seat"),
        direction: Direction::Z,
    };

    /// An input of `channel` in `direction`.
    pub fn new(channel: impl Into<String>, direction: Direction) -> InputId {
        InputId {
            channel: Cow::Owned(channel.into()),
            direction,
        }
    }
}

impl serde::Serialize for InputId {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl fmt::Display for InputId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.channel, self.direction.as_str())
    }
}

/// Why a typed identifier does not parse: the text and how to write it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{text}` is not {what}\n  hint: {hint}")]
pub struct IdError {
    /// The text given.
    pub text: String,
    /// What it should have been.
    pub what: &'static str,
    /// How to write one.
    pub hint: &'static str,
}

fn direction(text: &str) -> Option<Direction> {
    match text {
        "x" => Some(Direction::X),
        "z" => Some(Direction::Z),
        "pitch" => Some(Direction::Pitch),
        _ => None,
    }
}

impl FromStr for InputId {
    type Err = IdError;
    fn from_str(s: &str) -> Result<InputId, IdError> {
        let bad = || IdError {
            text: s.to_string(),
            what: "an input",
            hint: "write CHANNEL:DIRECTION with a direction x, z or pitch, e.g. `seat:z`",
        };
        let (channel, dir) = s.trim().split_once(':').ok_or_else(bad)?;
        let direction = direction(dir.trim()).ok_or_else(bad)?;
        if channel.trim().is_empty() {
            return Err(bad());
        }
        Ok(InputId::new(channel.trim(), direction))
    }
}

/// What a quantity is: its family decides its unit and where it is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Transmissibility `T_<sensor>_<x|z|pitch>`: sensor acceleration per input acceleration (1, or
    /// rad/s² per m/s² for pitch).
    Transmissibility,
    /// Apparent mass `AM_<support>_<x|z>`: force the support exerts on the body per input acceleration
    /// (kg).
    ApparentMass,
    /// Driving-point mechanical impedance `DPMI_<support>_<x|z>`: that force per input velocity (N·s/m).
    Impedance,
}

impl Family {
    /// The name's prefix: `T`, `AM`, `DPMI`.
    pub fn prefix(self) -> &'static str {
        match self {
            Family::Transmissibility => "T",
            Family::ApparentMass => "AM",
            Family::Impedance => "DPMI",
        }
    }

    /// The unit of a value (`-` for a ratio of accelerations).
    pub fn unit(self, direction: Direction) -> &'static str {
        match (self, direction) {
            (Family::ApparentMass, _) => "kg",
            (Family::Impedance, _) => "N s/m",
            (Family::Transmissibility, Direction::Pitch) => "rad/s2 per m/s2",
            (Family::Transmissibility, _) => "-",
        }
    }
}

/// A reported quantity: family, the sensor or support it is measured at, direction.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct QuantityId {
    /// What it is.
    pub family: Family,
    /// The sensor (transmissibility) or support (apparent mass, impedance) name.
    pub at: Cow<'static, str>,
    /// The direction of the response (x, z or pitch; supports x or z).
    pub direction: Direction,
}

impl QuantityId {
    /// Seat-to-head transmissibility in z (STHT).
    pub const T_HEAD_Z: QuantityId =
        QuantityId::fixed(Family::Transmissibility, "head", Direction::Z);
    /// The seat pan's vertical apparent mass.
    pub const AM_SEAT_PAN_Z: QuantityId =
        QuantityId::fixed(Family::ApparentMass, "seat_pan", Direction::Z);
    /// The seat pan's fore-aft (cross-axis) apparent mass.
    pub const AM_SEAT_PAN_X: QuantityId =
        QuantityId::fixed(Family::ApparentMass, "seat_pan", Direction::X);

    const fn fixed(family: Family, at: &'static str, direction: Direction) -> QuantityId {
        QuantityId {
            family,
            at: Cow::Borrowed(at),
            direction,
        }
    }

    /// The quantity of `family` at `at` in `direction`.
    pub fn new(family: Family, at: impl Into<String>, direction: Direction) -> QuantityId {
        QuantityId {
            family,
            at: Cow::Owned(at.into()),
            direction,
        }
    }

    /// Its unit (`normalised`: a value divided by its static value, dimensionless).
    pub fn unit(&self, normalised: bool) -> &'static str {
        if normalised {
            "-"
        } else {
            self.family.unit(self.direction)
        }
    }
}

impl serde::Serialize for QuantityId {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl fmt::Display for QuantityId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}_{}_{}",
            self.family.prefix(),
            self.at,
            self.direction.as_str()
        )
    }
}

impl FromStr for QuantityId {
    type Err = IdError;
    fn from_str(s: &str) -> Result<QuantityId, IdError> {
        let bad = || {
            IdError {
            text: s.to_string(),
            what: "a quantity",
            hint: "T_<sensor>_<x|z|pitch>, AM_<support>_<x|z> or DPMI_<support>_<x|z>, as in `seatdyn frf` output",
        }
        };
        let s = s.trim();
        let (prefix, rest) = s.split_once('_').ok_or_else(bad)?;
        let (at, dir) = rest.rsplit_once('_').ok_or_else(bad)?;
        let family = [
            Family::Transmissibility,
            Family::ApparentMass,
            Family::Impedance,
        ]
        .into_iter()
        .find(|f| f.prefix() == prefix)
        .ok_or_else(bad)?;
        let direction = direction(dir).ok_or_else(bad)?;
        if at.is_empty() || (family != Family::Transmissibility && direction == Direction::Pitch) {
            return Err(bad());
        }
        Ok(QuantityId::new(family, at, direction))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_round_trip_through_their_text() {
        for text in [
            "T_head_z",
            "AM_seat_pan_x",
            "DPMI_seat_pan_z",
            "T_pelvis_pitch",
        ] {
            let q: QuantityId = text.parse().unwrap();
            assert_eq!(q.to_string(), text);
        }
        assert_eq!("seat:z".parse::<InputId>().unwrap(), InputId::SEAT_Z);
        assert_eq!(InputId::SEAT_Z.to_string(), "seat:z");
        assert_eq!(QuantityId::AM_SEAT_PAN_Z.to_string(), "AM_seat_pan_z");
        assert_eq!(
            "AM_seat_pan_z".parse::<QuantityId>().unwrap(),
            QuantityId::AM_SEAT_PAN_Z
        );
    }

    #[test]
    fn malformed_ids_are_refused_with_the_way_to_write_them() {
        for text in [
            "head_z",
            "X_head_z",
            "T_head_y",
            "AM_seat_pan_pitch",
            "T__z",
            "AM",
        ] {
            let e = text.parse::<QuantityId>().unwrap_err();
            assert!(e.to_string().contains("T_<sensor>"), "{text}: {e}");
        }
        for text in ["seat", "seat:y", ":z"] {
            assert!(text.parse::<InputId>().is_err(), "{text}");
        }
    }

    #[test]
    fn units_follow_the_family() {
        assert_eq!(QuantityId::AM_SEAT_PAN_Z.unit(false), "kg");
        assert_eq!(QuantityId::AM_SEAT_PAN_Z.unit(true), "-");
        assert_eq!(
            "DPMI_seat_pan_z".parse::<QuantityId>().unwrap().unit(false),
            "N s/m"
        );
        assert_eq!(
            "T_head_pitch".parse::<QuantityId>().unwrap().unit(false),
            "rad/s2 per m/s2"
        );
        assert_eq!(QuantityId::T_HEAD_Z.unit(false), "-");
    }
}
