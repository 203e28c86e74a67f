//! Frequency grids, as the command line writes them: a list, a linear range with a step, or N
//! logarithmically spaced points.

/// A frequency grid that cannot be built, with what was wrong.
#[derive(Debug, Clone, thiserror::Error)]
#[error("bad frequency specification `{spec}`: {reason}")]
pub struct GridError {
    /// The text given.
    pub spec: String,
    /// What is wrong with it.
    pub reason: String,
}

fn err(spec: &str, reason: impl Into<String>) -> GridError {
    GridError {
        spec: spec.to_string(),
        reason: reason.into(),
    }
}

/// The lowest frequency of a grid (Hz): ten periods take ~3 h, far beyond any record.
pub const MIN_HZ: f64 = 1e-3;
/// The highest frequency of a grid (Hz): the lumped body model stops meaning anything far below this.
pub const MAX_HZ: f64 = 1e4;

fn number(spec: &str, s: &str) -> Result<f64, GridError> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| err(spec, format!("`{s}` is not a number")))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(err(
            spec,
            format!("{v:e} Hz: frequencies must be positive and finite"),
        ));
    }
    if !(MIN_HZ..=MAX_HZ).contains(&v) {
        return Err(err(
            spec,
            format!("{v:e} Hz is outside {MIN_HZ:e} to {MAX_HZ:e} Hz, where the linear body model means something (whole-body vibration is 0.1 to 100 Hz)"),
        ));
    }
    Ok(v)
}

fn range(spec: &str) -> Result<(f64, f64, &str), GridError> {
    let parts: Vec<&str> = spec.split(':').collect();
    let [a, b, c] = parts.as_slice() else {
        return Err(err(spec, "expected three fields separated by `:`"));
    };
    let (a, b) = (number(spec, a)?, number(spec, b)?);
    if b < a {
        return Err(err(spec, "the end is below the start"));
    }
    Ok((a, b, c))
}

/// Checks frequencies given as numbers (Python's `frf(freqs)`) as [`list`] checks them in text: each positive,
/// finite and within [`MIN_HZ`]..=[`MAX_HZ`], and at least one.
pub fn check_values(freqs: &[f64]) -> Result<(), GridError> {
    let spec = || {
        let shown: Vec<String> = freqs.iter().take(4).map(|f| f.to_string()).collect();
        shown.join(",") + if freqs.len() > 4 { ",…" } else { "" }
    };
    if freqs.is_empty() {
        return Err(err("", "no frequencies"));
    }
    for f in freqs {
        number(&spec(), &f.to_string())?;
    }
    Ok(())
}

/// `0.5,1,2` → [0.5, 1, 2] (Hz).
pub fn list(spec: &str) -> Result<Vec<f64>, GridError> {
    spec.split(',').map(|s| number(spec, s)).collect()
}

/// `A:B:STEP` → A, A+STEP, … ≤ B (Hz), B included when it falls on the grid.
pub fn linear(spec: &str) -> Result<Vec<f64>, GridError> {
    let (a, b, step) = range(spec)?;
    let step = number(spec, step)?;
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > 1_000_000 {
        return Err(err(
            spec,
            format!("{n} frequencies is too many (at most 1 000 000)"),
        ));
    }
    Ok((0..n).map(|i| a + step * i as f64).collect())
}

/// `A:B:N` → N points from A to B, equally spaced in log f (Hz).
pub fn logarithmic(spec: &str) -> Result<Vec<f64>, GridError> {
    let (a, b, n) = range(spec)?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| err(spec, format!("`{n}` is not a whole number of points")))?;
    if !(1..=1_000_000).contains(&n) || (n == 1 && a != b) {
        return Err(err(
            spec,
            "the number of points must be 2 to 1 000 000 (or 1 when A = B)",
        ));
    }
    if n == 1 {
        return Ok(vec![a]);
    }
    let (la, lb) = (a.ln(), b.ln());
    Ok((0..n)
        .map(|i| (la + (lb - la) * i as f64 / (n - 1) as f64).exp())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_include_their_ends() {
        assert_eq!(linear("1:2:0.25").unwrap(), vec![1.0, 1.25, 1.5, 1.75, 2.0]);
        let g = logarithmic("0.5:20:5").unwrap();
        assert_eq!(g.len(), 5);
        assert!((g[0] - 0.5).abs() < 1e-15 && (g[4] - 20.0).abs() < 1e-12);
        assert_eq!(list("0.5, 1,2").unwrap(), vec![0.5, 1.0, 2.0]);
    }

    #[test]
    fn bad_grids_are_rejected() {
        assert!(list("0,1").is_err());
        assert!(linear("2:1:0.1").is_err());
        assert!(logarithmic("1:2:x").is_err());
        assert!(linear("1:2").is_err());
    }
}
