//! Roads: what the wheels of a vehicle roll over. A random road with an ISO 8608 spectrum
//! ([`iso8608`], sampled by [`random`]) or a deterministic profile ([`profile`]: bump, step, pothole,
//! polyline, a measured CSV). Every wheel runs on the same track (left and right are one in the sagittal
//! plane); a wheel `d` m behind the front axle sees the profile `d/v` s later (docs/ride.md).

pub mod iso8608;
pub mod profile;
pub mod random;

use std::path::Path;

pub use iso8608::Iso8608;
pub use profile::{read_profile_csv, Profile, ProfileError};
pub use random::RandomRoad;

/// What is wrong in a `--road` text; [`RoadSpec::parse`] wraps it into [`RoadError::Syntax`] with the
/// text and the hint.
#[derive(Debug)]
struct Malformed(String);

impl From<String> for Malformed {
    fn from(m: String) -> Self {
        Malformed(m)
    }
}

impl From<&str> for Malformed {
    fn from(m: &str) -> Self {
        Malformed(m.to_string())
    }
}

/// What `--road` names, before it is sampled.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RoadSpec {
    /// A random road with an ISO 8608 spectrum.
    Iso8608(Iso8608),
    /// A deterministic profile.
    Profile(Profile),
}

/// A `--road` text that is not a road.
#[derive(Debug, thiserror::Error)]
pub enum RoadError {
    /// The text is malformed.
    #[error("--road `{text}`: {message}\n  hint: {hint}")]
    Syntax {
        /// The text.
        text: String,
        /// What is wrong.
        message: String,
        /// How to write it.
        hint: &'static str,
    },
    /// A measured profile could not be read.
    #[error(transparent)]
    Csv(#[from] ProfileError),
}

/// The largest Gd(n₀) of a random road, m³ (about four times class H's geometric mean).
pub const MAX_GD: f64 = 1.0;
/// The waviness w a random road may have.
pub const WAVINESS_RANGE: (f64, f64) = (0.5, 5.0);
/// The spatial band a random road may have (cycle/m): wavelengths of 1 km to 1 cm.
pub const BAND_RANGE: (f64, f64) = (1e-3, 100.0);

/// How a `--road` is written.
pub const ROAD_HINT: &str = "write iso8608:C (class A–H), iso8608:gd=256e-6,w=2[,lo=0.011,hi=2.83] (Gd(n₀) in m³ at n₀ = 0.1 cycle/m), bump:height=0.05,length=0.5[,at=2], step:height=0.03[,length=0.1,at=2], pothole:depth=0.05,length=0.4[,at=2], polyline:0,0;10,0.05;20,0 (distance m, elevation m), or csv:PROFILE.csv (distance_m,elevation_m); several classes for a sweep as A,B,C";

impl RoadSpec {
    /// Parses one road, e.g. `iso8608:C`, `bump:height=0.05,length=0.5`, `csv:profile.csv`.
    pub fn parse(text: &str) -> Result<RoadSpec, RoadError> {
        let bad = |message: String| RoadError::Syntax {
            text: text.to_string(),
            message,
            hint: ROAD_HINT,
        };
        let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
        match kind.trim() {
            "iso8608" => parse_iso(rest.trim()).map_err(|m| bad(m.0)),
            "bump" | "step" | "pothole" => parse_shape(kind.trim(), rest).map_err(|m| bad(m.0)),
            "polyline" => parse_polyline(rest).map_err(|m| bad(m.0)),
            "csv" => Ok(RoadSpec::Profile(read_profile_csv(Path::new(rest.trim()))?)),
            k if k.len() == 1 && Iso8608::class(k.chars().next().unwrap_or(' ')).is_some() => {
                parse_iso(k).map_err(|m| bad(m.0))
            }
            k => Err(bad(format!("`{k}` is not a kind of road"))),
        }
    }

    /// Parses `--road` values into the roads of a run: a comma list of classes (`A,B,C` or
    /// `iso8608:A,iso8608:B`) is several roads, anything else is one.
    pub fn parse_list(text: &str) -> Result<Vec<RoadSpec>, RoadError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let is_class = |p: &str| {
            let p = p.strip_prefix("iso8608:").unwrap_or(p);
            p.len() == 1 && Iso8608::class(p.chars().next().unwrap_or(' ')).is_some()
        };
        if parts.len() > 1 && parts.iter().all(|p| is_class(p)) {
            parts.iter().map(|p| RoadSpec::parse(p)).collect()
        } else {
            Ok(vec![RoadSpec::parse(text)?])
        }
    }

    /// A short label: the class letter, `gd=…,w=…`, or the profile's kind.
    pub fn label(&self) -> String {
        match self {
            RoadSpec::Iso8608(r) => r
                .class
                .map(String::from)
                .unwrap_or_else(|| format!("gd={:e},w={}", r.gd_n0, r.waviness)),
            RoadSpec::Profile(p) => match p {
                Profile::Bump { .. } => "bump".into(),
                Profile::Step { .. } => "step".into(),
                Profile::Pothole { .. } => "pothole".into(),
                Profile::Polyline { .. } => "polyline".into(),
            },
        }
    }
}

fn parse_iso(rest: &str) -> Result<RoadSpec, Malformed> {
    let mut chars = rest.chars();
    if let (Some(c), None) = (chars.next(), chars.next()) {
        return Iso8608::class(c)
            .map(RoadSpec::Iso8608)
            .ok_or_else(|| format!("`{c}` is not an ISO 8608 class (A–H)").into());
    }
    let kv = key_values(rest, &["gd", "w", "lo", "hi"])?;
    let gd = kv[0].ok_or("iso8608 needs a class letter or gd=Gd(n₀)")?;
    let r = Iso8608 {
        class: None,
        gd_n0: gd,
        waviness: kv[1].unwrap_or(iso8608::DEFAULT_WAVINESS),
        band: (
            kv[2].unwrap_or(iso8608::DEFAULT_BAND.0),
            kv[3].unwrap_or(iso8608::DEFAULT_BAND.1),
        ),
    };
    // ISO 8608's classes span Gd(n₀) = 16e-6 (A) to 0.26 m³ (H), its waviness is 2 (measured roads
    // 1.5–3.5) and its band 0.011–2.83 cycle/m: far outside, the numbers are a unit error and overflow.
    let (gd_max, w_range, band) = (MAX_GD, WAVINESS_RANGE, BAND_RANGE);
    if !(r.gd_n0 > 0.0 && r.gd_n0 <= gd_max) {
        return Err(format!(
            "gd={}: Gd(n₀) is above 0 and at most {gd_max} m³ (class H is 0.26 m³)",
            r.gd_n0
        )
        .into());
    }
    if !(w_range.0..=w_range.1).contains(&r.waviness) {
        return Err(format!(
            "w={}: the waviness is {} to {} (ISO 8608: 2)",
            r.waviness, w_range.0, w_range.1
        )
        .into());
    }
    if !(band.0 <= r.band.0 && r.band.0 < r.band.1 && r.band.1 <= band.1) {
        return Err(format!(
            "lo={}, hi={}: the band is {} ≤ lo < hi ≤ {} cycle/m (ISO 8608: 0.011 to 2.83; wavelengths {} km to {} cm)",
            r.band.0, r.band.1, band.0, band.1, 1e-3 / band.0, 100.0 / band.1
        )
        .into());
    }
    Ok(RoadSpec::Iso8608(r))
}

fn parse_shape(kind: &str, rest: &str) -> Result<RoadSpec, Malformed> {
    const AT: f64 = 2.0; // m ahead of the front axle at t = 0: the vehicle starts at rest on flat road
    let (size, keys) = if kind == "pothole" {
        ("depth", ["depth", "length", "at"])
    } else {
        ("height", ["height", "length", "at"])
    };
    let kv = key_values(rest, &keys)?;
    let amount = kv[0].ok_or(format!("{kind} needs {size}=… (m)"))?;
    let length = match (kind, kv[1]) {
        ("step", None) => 0.1,
        (_, Some(l)) => l,
        (_, None) => return Err(format!("{kind} needs length=… (m)").into()),
    };
    let at = kv[2].unwrap_or(AT);
    if !(length > 0.0 && at >= 0.0) {
        return Err("length must be positive and at ≥ 0 (m)".into());
    }
    Ok(RoadSpec::Profile(match kind {
        "bump" => Profile::Bump {
            height: amount,
            length,
            at,
        },
        "step" => Profile::Step {
            height: amount,
            length,
            at,
        },
        _ => Profile::Pothole {
            depth: amount,
            length,
            at,
        },
    }))
}

fn parse_polyline(rest: &str) -> Result<RoadSpec, Malformed> {
    let text = format!(
        "distance_m,elevation_m\n{}",
        rest.split(';').collect::<Vec<_>>().join("\n")
    );
    profile::parse_profile_csv(&text)
        .map(RoadSpec::Profile)
        .map_err(|e| {
            Malformed(match e.line {
                Some(line) if line > 1 => format!("point {}: {}", line - 1, e.message),
                _ => e.message,
            })
        })
}

/// The values of `keys` in `k=v,k=v`; an unknown key or a bad number is an error.
fn key_values(text: &str, keys: &[&str]) -> Result<Vec<Option<f64>>, Malformed> {
    let mut out = vec![None; keys.len()];
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = item
            .split_once('=')
            .ok_or(format!("`{item}` is not key=value"))?;
        let i = keys.iter().position(|x| *x == k.trim()).ok_or(format!(
            "unknown key `{}` (known: {})",
            k.trim(),
            keys.join(", ")
        ))?;
        if out[i].is_some() {
            return Err(format!("`{}` is given twice", k.trim()).into());
        }
        out[i] = Some(
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(format!("`{}` is not a number", v.trim()))?,
        );
    }
    Ok(out)
}

/// A road sampled and ready to roll over.
#[derive(Debug, Clone)]
pub enum Road {
    /// A seeded random road.
    Random(RandomRoad),
    /// A deterministic profile.
    Profile(Profile),
}

impl Road {
    /// (z, z′, z″) at distance s (m, m/m, 1/m).
    pub fn at(&self, s: f64) -> [f64; 3] {
        match self {
            Road::Random(r) => r.at(s),
            Road::Profile(p) => p.at(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_roads() {
        assert_eq!(
            RoadSpec::parse("iso8608:C").unwrap(),
            RoadSpec::Iso8608(Iso8608::class('C').unwrap())
        );
        assert_eq!(RoadSpec::parse_list("A,B,C,D").unwrap().len(), 4);
        let RoadSpec::Iso8608(r) = RoadSpec::parse("iso8608:gd=1e-4,w=2.5").unwrap() else {
            panic!()
        };
        assert_eq!((r.gd_n0, r.waviness), (1e-4, 2.5));
        assert!(matches!(
            RoadSpec::parse("bump:height=0.05,length=0.5").unwrap(),
            RoadSpec::Profile(Profile::Bump { at, .. }) if at == 2.0
        ));
        assert!(RoadSpec::parse("polyline:0,0;10,0.05;20,0").is_ok());
        for bad in [
            "iso8608:J",
            "bump:height=0.05",
            "lane:1",
            "iso8608:gd=x",
            "polyline:0,0;0,1",
        ] {
            let e = RoadSpec::parse(bad).unwrap_err().to_string();
            assert!(e.contains("hint:"), "{bad}: {e}");
        }
    }
}
