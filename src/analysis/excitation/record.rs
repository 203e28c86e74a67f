//! A measured acceleration record: read from CSV, interpolated by a natural cubic spline, mean removed,
//! integrated exactly (piecewise polynomials) to velocity and displacement with the mean velocity and the
//! mean displacement removed, then tapered in and out.

use std::path::Path;

/// An error while reading a record: (line, message, hint).
pub(crate) type RecordError = (Option<usize>, String, Option<String>);

/// The time and acceleration columns of a CSV file.
pub(crate) fn read_csv(
    path: &Path,
    time: &str,
    column: &str,
) -> Result<(Vec<f64>, Vec<f64>), RecordError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| (None, format!("cannot read the record: {e}"), None))?;
    // A spreadsheet's UTF-8 export may start with a byte-order mark; it is not part of the first name.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut header: Option<(usize, usize, usize)> = None; // (time index, column index, fields)
    let (mut ts, mut xs) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let lineno = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(',')
            .map(|f| f.trim().trim_matches('"'))
            .collect();
        let Some((ti, ci, nf)) = header else {
            let find = |name: &str| fields.iter().position(|f| *f == name);
            let columns = format!("its columns are {}", fields.join(", "));
            if let Some(dup) = [time, column]
                .iter()
                .find(|n| fields.iter().filter(|f| *f == *n).count() > 1)
            {
                return Err((
                    Some(lineno),
                    format!("the header names column `{dup}` more than once"),
                    Some("give each column a distinct name".into()),
                ));
            }
            let ti = find(time).ok_or_else(|| {
                (
                    Some(lineno),
                    format!("no time column `{time}` in the header"),
                    Some(format!("{columns}; choose one with time=NAME")),
                )
            })?;
            let ci = find(column).ok_or_else(|| {
                (
                    Some(lineno),
                    format!("no column `{column}` in the header"),
                    Some(format!("{columns}; choose one with column=NAME")),
                )
            })?;
            header = Some((ti, ci, fields.len()));
            continue;
        };
        if fields.len() != nf {
            return Err((
                Some(lineno),
                format!("{} fields, the header has {nf}", fields.len()),
                None,
            ));
        }
        let number = |idx: usize, name: &str| -> Result<f64, RecordError> {
            fields[idx]
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    (
                        Some(lineno),
                        format!(
                            "`{}` in column `{name}` is not a finite number",
                            fields[idx]
                        ),
                        None,
                    )
                })
        };
        let t = number(ti, time)?;
        let x = number(ci, column)?;
        if let Some(&prev) = ts.last() {
            if t <= prev {
                return Err((
                    Some(lineno),
                    format!("time {t} s does not increase (the row before is at {prev} s)"),
                    Some("rows must be in strictly increasing time".into()),
                ));
            }
        }
        ts.push(t);
        xs.push(x);
    }
    if header.is_none() {
        return Err((
            None,
            "the file is empty (no header line)".into(),
            Some(format!(
                "the first line names the columns, e.g. {time},{column}"
            )),
        ));
    }
    if ts.len() < 4 {
        return Err((
            None,
            format!("{} samples; at least 4 are needed", ts.len()),
            None,
        ));
    }
    Ok((ts, xs))
}

/// Displacement as a quintic in τ = t − knot on each interval; v and a are its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Record {
    /// Knot times, from 0 (the first sample).
    knots: Vec<f64>,
    /// Displacement coefficients per interval, ascending powers of τ.
    coeffs: Vec<[f64; 6]>,
}

impl Record {
    /// From samples (t, a) with t strictly increasing; time is shifted so the first sample is at 0.
    pub fn new(t: &[f64], a: &[f64]) -> Record {
        let n = t.len();
        let knots: Vec<f64> = t.iter().map(|x| x - t[0]).collect();
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        // Natural cubic spline: second derivatives m with m₀ = m_{n−1} = 0 (tridiagonal, Thomas algorithm).
        let mut m = vec![0.0; n];
        if n > 2 {
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            let mut upper = vec![0.0; k];
            for i in 0..k {
                diag[i] = 2.0 * (h[i] + h[i + 1]);
                upper[i] = h[i + 1];
                rhs[i] = 6.0 * ((a[i + 2] - a[i + 1]) / h[i + 1] - (a[i + 1] - a[i]) / h[i]);
            }
            for i in 1..k {
                let f = h[i] / diag[i - 1];
                diag[i] -= f * upper[i - 1];
                rhs[i] -= f * rhs[i - 1];
            }
            for i in (0..k).rev() {
                let next = if i + 1 < k { m[i + 2] } else { 0.0 };
                m[i + 1] = (rhs[i] - upper[i] * next) / diag[i];
            }
        }
        // Acceleration a(τ) = p0 + p1 τ + p2 τ² + p3 τ³ on each interval.
        let mut acc: Vec<[f64; 4]> = (0..n - 1)
            .map(|i| {
                let hi = h[i];
                [
                    a[i],
                    (a[i + 1] - a[i]) / hi - hi * (2.0 * m[i] + m[i + 1]) / 6.0,
                    m[i] / 2.0,
                    (m[i + 1] - m[i]) / (6.0 * hi),
                ]
            })
            .collect();
        let length = knots[n - 1];
        // Remove the (time-weighted) mean acceleration.
        let mean_a = acc
            .iter()
            .zip(&h)
            .map(|(p, &hi)| hi * (p[0] + hi * (p[1] / 2.0 + hi * (p[2] / 3.0 + hi * p[3] / 4.0))))
            .sum::<f64>()
            / length;
        acc.iter_mut().for_each(|p| p[0] -= mean_a);
        // Velocity at knots from v = 0, then remove its mean.
        let mut v = vec![0.0; n];
        let mut int_v = 0.0;
        for i in 0..n - 1 {
            let (p, hi) = (acc[i], h[i]);
            v[i + 1] = v[i] + hi * (p[0] + hi * (p[1] / 2.0 + hi * (p[2] / 3.0 + hi * p[3] / 4.0)));
            int_v += hi
                * (v[i]
                    + hi * (p[0] / 2.0
                        + hi * (p[1] / 6.0 + hi * (p[2] / 12.0 + hi * p[3] / 20.0))));
        }
        let mean_v = int_v / length;
        v.iter_mut().for_each(|x| *x -= mean_v);
        // Displacement at knots from d = 0, then remove its mean.
        let mut d = vec![0.0; n];
        let mut int_d = 0.0;
        for i in 0..n - 1 {
            let (p, hi) = (acc[i], h[i]);
            let c = [v[i], p[0] / 2.0, p[1] / 6.0, p[2] / 12.0, p[3] / 20.0];
            d[i + 1] = d[i] + hi * (c[0] + hi * (c[1] + hi * (c[2] + hi * (c[3] + hi * c[4]))));
            int_d += hi
                * (d[i]
                    + hi * (c[0] / 2.0
                        + hi * (c[1] / 3.0
                            + hi * (c[2] / 4.0 + hi * (c[3] / 5.0 + hi * c[4] / 6.0)))));
        }
        let mean_d = int_d / length;
        let coeffs = (0..n - 1)
            .map(|i| {
                let p = acc[i];
                [
                    d[i] - mean_d,
                    v[i],
                    p[0] / 2.0,
                    p[1] / 6.0,
                    p[2] / 12.0,
                    p[3] / 20.0,
                ]
            })
            .collect();
        Record { knots, coeffs }
    }

    /// Length of the record (last sample time − first), s.
    pub fn length(&self) -> f64 {
        *self.knots.last().unwrap()
    }

    /// (D, D', D'') at t ∈ [0, length] (clamped).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let t = t.clamp(0.0, self.length());
        let i = self
            .knots
            .partition_point(|&k| k <= t)
            .saturating_sub(1)
            .min(self.coeffs.len() - 1);
        let tau = t - self.knots[i];
        let c = &self.coeffs[i];
        let d = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let v =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        [d, v, a]
    }
}
