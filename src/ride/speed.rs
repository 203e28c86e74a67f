//! Speeds: the range a ride takes and `--speed` lists (`V`, `V1,V2,…`, `FROM:TO:STEP`), checked before
//! anything is made from them.

/// The slowest speed a ride takes, m/s: slower, the road's band falls below the weightings' and a random
/// road's longest wavelength takes longer than any ride to pass.
pub const MIN_SPEED: f64 = 0.1;
/// The fastest, m/s (the speed of sound): faster is a unit error (km/h for m/s is still below it).
pub const MAX_SPEED: f64 = 340.0;
/// The most speeds of one sweep.
pub const MAX_SPEEDS: usize = 100_000;

/// A `--speed` text that is not a list of speeds, or a speed no ride takes (the message says how to
/// write one).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SpeedError(pub String);

/// Refuses a speed outside [`MIN_SPEED`]–[`MAX_SPEED`] m/s.
pub fn check_speed(v: f64) -> Result<(), SpeedError> {
    if (MIN_SPEED..=MAX_SPEED).contains(&v) {
        Ok(())
    } else {
        let v = if (1e-4..1e7).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        };
        Err(SpeedError(format!(
            "speed {v} m/s: a ride is from {MIN_SPEED} to {MAX_SPEED} m/s\n  hint: speeds are in m/s (72 km/h is 20 m/s)"
        )))
    }
}

/// Speeds from `V` or `FROM:TO:STEP` (m/s, TO included when the steps reach it) or a comma list, each
/// within [`check_speed`]'s range; the count is checked before any list is made.
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, SpeedError> {
    let bad = || {
        SpeedError(format!(
            "--speed `{text}`: write V, V1,V2,… or FROM:TO:STEP in m/s, e.g. 20 or 10:40:5"
        ))
    };
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
    };
    let too_many = |n: f64| {
        let n = if n < 1e12 {
            format!("{n:.0}")
        } else {
            format!("{n:.1e}")
        };
        SpeedError(format!("--speed `{text}`: {n} speeds; at most {MAX_SPEEDS}\n  hint: a coarser step, or split the sweep with --shard"))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let speeds: Vec<f64> = match parts.as_slice() {
        [from, to, step] => {
            let (a, b, h) = (
                num(from).ok_or_else(bad)?,
                num(to).ok_or_else(bad)?,
                num(step).ok_or_else(bad)?,
            );
            if b < a {
                return Err(bad());
            }
            let n = ((b - a) / h + 1e-9).floor();
            if n >= MAX_SPEEDS as f64 {
                return Err(too_many(n + 1.0));
            }
            (0..=n as usize).map(|i| a + h * i as f64).collect()
        }
        [list] => {
            let n = list.split(',').count();
            if n > MAX_SPEEDS {
                return Err(too_many(n as f64));
            }
            list.split(',')
                .map(|s| num(s).ok_or_else(bad))
                .collect::<Result<_, _>>()?
        }
        _ => return Err(bad()),
    };
    if let Some(e) = speeds.iter().find_map(|&v| check_speed(v).err()) {
        return Err(SpeedError(format!("--speed `{text}`: {e}")));
    }
    Ok(speeds)
}
