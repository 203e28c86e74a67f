//! Deterministic road profiles: elevation z(s) over the distance s travelled (m, s = 0 under the front
//! axle at t = 0), with its first and second derivatives along the road, so a wheel at speed v sees
//! u = z, u̇ = v z′, ü = v² z″.

use crate::model::csv_rows::CsvRows;
use std::path::{Path, PathBuf};

use std::f64::consts::PI;

/// A deterministic longitudinal profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Profile {
    /// A half-sine bump of `height` over `length`, starting at `at` (m): z = h sin(π(s − at)/l). Its
    /// slope is continuous at the ends only in value (z″ jumps), as for a speed bump.
    Bump {
        /// Peak height, m.
        height: f64,
        /// Length along the road, m.
        length: f64,
        /// Distance of its start from the front axle at t = 0, m.
        at: f64,
    },
    /// A step of `height` rounded over `length` by a half cosine, z = h(1 − cos(π(s − at)/l))/2: a
    /// kerb or a slab edge as a tyre of finite footprint feels it (a sharp step has an infinite slope).
    Step {
        /// Height, m (negative: a step down).
        height: f64,
        /// Rise length, m.
        length: f64,
        /// Where the rise starts, m.
        at: f64,
    },
    /// A pothole of `depth` over `length`, a full cosine dip z = −d(1 − cos(2π(s − at)/l))/2.
    Pothole {
        /// Depth, m (positive).
        depth: f64,
        /// Length, m.
        length: f64,
        /// Where it starts, m.
        at: f64,
    },
    /// Straight segments between (distance m, elevation m) points, ascending in distance; constant
    /// beyond the ends. A corner is a step of the slope (the velocity of the road input), z″ = 0.
    Polyline {
        /// The points.
        points: Vec<(f64, f64)>,
    },
}

impl Profile {
    /// (z, z′, z″) at distance s: m, m/m, 1/m.
    pub fn at(&self, s: f64) -> [f64; 3] {
        match self {
            Profile::Bump { height, length, at } => {
                let x = s - at;
                if !(0.0..=*length).contains(&x) {
                    return [0.0; 3];
                }
                let k = PI / length;
                let (sn, cs) = (k * x).sin_cos();
                [height * sn, height * k * cs, -height * k * k * sn]
            }
            Profile::Step { height, length, at } => {
                let x = s - at;
                if x <= 0.0 {
                    return [0.0; 3];
                }
                if x >= *length {
                    return [*height, 0.0, 0.0];
                }
                let k = PI / length;
                let (sn, cs) = (k * x).sin_cos();
                [
                    0.5 * height * (1.0 - cs),
                    0.5 * height * k * sn,
                    0.5 * height * k * k * cs,
                ]
            }
            Profile::Pothole { depth, length, at } => {
                let x = s - at;
                if !(0.0..=*length).contains(&x) {
                    return [0.0; 3];
                }
                let k = 2.0 * PI / length;
                let (sn, cs) = (k * x).sin_cos();
                [
                    -0.5 * depth * (1.0 - cs),
                    -0.5 * depth * k * sn,
                    -0.5 * depth * k * k * cs,
                ]
            }
            Profile::Polyline { points } => polyline_at(points, s),
        }
    }

    /// The length of a bump, step or pothole (m): what the time step must resolve. None for a polyline
    /// (its corners are steps of slope at any sampling).
    pub fn feature_length(&self) -> Option<f64> {
        match self {
            Profile::Bump { length, .. }
            | Profile::Step { length, .. }
            | Profile::Pothole { length, .. } => Some(*length),
            Profile::Polyline { .. } => None,
        }
    }

    /// The elevation under a wheel before the profile starts (m): the vehicle stands at rest on z = 0,
    /// so anything else is a step under every tyre at t = 0.
    pub fn start_elevation(&self) -> f64 {
        self.at(f64::NEG_INFINITY)[0]
    }

    /// The distance beyond which the profile no longer changes (m).
    pub fn end(&self) -> f64 {
        match self {
            Profile::Bump { length, at, .. }
            | Profile::Step { length, at, .. }
            | Profile::Pothole { length, at, .. } => at + length,
            Profile::Polyline { points } => points.last().map_or(0.0, |p| p.0),
        }
    }
}

fn polyline_at(points: &[(f64, f64)], s: f64) -> [f64; 3] {
    match points {
        [] => [0.0; 3],
        [(_, z)] => [*z, 0.0, 0.0],
        _ => {
            let (first, last) = (points[0], points[points.len() - 1]);
            if s <= first.0 {
                return [first.1, 0.0, 0.0];
            }
            if s >= last.0 {
                return [last.1, 0.0, 0.0];
            }
            let i = points
                .partition_point(|p| p.0 <= s)
                .clamp(1, points.len() - 1);
            let ((s0, z0), (s1, z1)) = (points[i - 1], points[i]);
            let slope = (z1 - z0) / (s1 - s0);
            [z0 + slope * (s - s0), slope, 0.0]
        }
    }
}

/// An error in a measured profile, with the file, the 1-based line and a hint.
#[derive(Debug, thiserror::Error)]
#[error("{}:{line}: {message}\n  hint: {hint}", path.display())]
pub struct ProfileError {
    /// The profile file.
    pub path: PathBuf,
    /// 1-based line (0: the file as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: String,
}

const CSV_HINT: &str = "a measured profile is CSV with the header `distance_m,elevation_m` and one row per point, distances in m strictly ascending, elevations in m";

/// Reads a measured longitudinal profile: CSV `distance_m,elevation_m` (header required, `#` comments and
/// blank lines skipped), distances strictly ascending; returned as a [`Profile::Polyline`].
pub fn read_profile_csv(path: &Path) -> Result<Profile, ProfileError> {
    let err = |line: usize, message: String| ProfileError {
        path: path.to_path_buf(),
        line,
        message,
        hint: CSV_HINT.into(),
    };
    let text = crate::model::input::read_bounded(
        path,
        "the road profile",
        crate::model::input::MAX_TABLE_BYTES,
    )
    .map_err(|e| err(0, e.to_string()))?;
    parse_profile_csv(&text).map_err(|e| err(e.line.unwrap_or(0) as usize, e.message))
}

/// What is wrong on one line of a profile's text (None: the file as a whole).
pub use crate::model::csv_rows::CsvError as LineError;

/// Parses the text of a profile CSV.
pub fn parse_profile_csv(text: &str) -> Result<Profile, LineError> {
    let whole = |message: String| LineError {
        line: None,
        message,
        hint: None,
    };
    let mut rows = CsvRows::new(text.as_bytes(), 1 << 16)?
        .ok_or_else(|| whole("the file holds no header".to_string()))?;
    if rows.columns() != ["distance_m", "elevation_m"] {
        return Err(LineError::at(
            rows.header_line(),
            format!(
                "the header is `{}`, not `distance_m,elevation_m`",
                rows.columns().join(",")
            ),
        ));
    }
    let mut points: Vec<(f64, f64)> = Vec::new();
    while let Some(row) = rows.next()? {
        let line = row.line;
        if row.len() != 2 {
            return Err(LineError::at(
                line,
                format!("{} cells where 2 are expected", row.len()),
            ));
        }
        let num = |c: &str, what: &str| -> Result<f64, LineError> {
            c.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(LineError::at(
                    line,
                    format!("{what} `{c}` is not a finite number"),
                ))
        };
        let (s, z) = (
            num(row.cell(0), "distance")?,
            num(row.cell(1), "elevation")?,
        );
        if let Some(&(prev, _)) = points.last() {
            if s <= prev {
                return Err(LineError::at(
                    line,
                    format!("distance {s} m does not follow {prev} m (they must ascend strictly)"),
                ));
            }
        }
        points.push((s, z));
    }
    if points.len() < 2 {
        return Err(whole(format!(
            "{} points; a profile needs at least 2",
            points.len()
        )));
    }
    Ok(Profile::Polyline { points })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each shape's derivatives against central differences of its elevation.
    #[test]
    fn derivatives_match_differences() {
        let shapes = [
            Profile::Bump {
                height: 0.05,
                length: 0.6,
                at: 1.0,
            },
            Profile::Step {
                height: -0.03,
                length: 0.2,
                at: 1.0,
            },
            Profile::Pothole {
                depth: 0.04,
                length: 0.5,
                at: 1.0,
            },
        ];
        let h = 1e-5;
        for p in &shapes {
            for i in 1..40 {
                let s = 1.0 + 0.0123 * i as f64;
                let [z, d1, d2] = p.at(s);
                let (zp, zm) = (p.at(s + h)[0], p.at(s - h)[0]);
                assert!((d1 - (zp - zm) / (2.0 * h)).abs() < 1e-6, "{p:?} at {s}");
                assert!(
                    (d2 - (zp - 2.0 * z + zm) / (h * h)).abs() < 1e-2 * (1.0 + d2.abs()),
                    "{p:?} at {s}"
                );
            }
        }
    }

    #[test]
    fn csv_errors_name_the_line() {
        assert_eq!(
            parse_profile_csv("distance_m,elevation_m\n0,0\n1,0.01\n")
                .unwrap()
                .at(0.5)[0],
            0.005
        );
        let e = parse_profile_csv("distance_m,elevation_m\n0,0\n0,1\n").unwrap_err();
        assert_eq!(e.line, Some(3), "{e:?}");
        let e = parse_profile_csv("# measured\ns,z\n").unwrap_err();
        assert_eq!(e.line, Some(2), "{e:?}");
        let e = parse_profile_csv("distance_m,elevation_m\n0,abc\n").unwrap_err();
        assert!(e.line == Some(2) && e.message.contains("abc"), "{e:?}");
    }
}
