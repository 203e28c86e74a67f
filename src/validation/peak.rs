//! The peak of a sampled curve, located between samples: the one implementation that the fit, the curve
//! comparisons and the softening check share.

/// The peak of samples `y` at `x` (ascending, any spacing): the largest sample refined by the vertex of
/// the parabola through it and its neighbours, so that the peak frequency is not quantised to the sample
/// spacing and moves continuously with the model (an optimizer sees a smooth cost). Returns (x, y,
/// whether the largest sample is at an edge); at an edge, or when the three samples do not bend down,
/// the sample itself.
pub fn parabolic_peak(x: &[f64], y: &[f64]) -> (f64, f64, bool) {
    let i = (0..y.len()).fold(0, |a, k| if y[k] > y[a] { k } else { a });
    if i == 0 || i + 1 >= y.len() {
        return (x[i], y[i], true);
    }
    let (x0, x1, x2, y0, y1, y2) = (x[i - 1], x[i], x[i + 1], y[i - 1], y[i], y[i + 1]);
    // Divided differences of the interpolating parabola y = y1 + b (x − x1) + a (x − x1)².
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let a = (d12 - d01) / (x2 - x0);
    let b = d01 + a * (x1 - x0);
    if a >= 0.0 {
        return (x1, y1, false);
    }
    let dx = (-b / (2.0 * a)).clamp(x0 - x1, x2 - x1);
    (x1 + dx, y1 + b * dx + a * dx * dx, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parabolic_peak_is_exact_for_a_parabola() {
        let x = [1.0, 2.0, 2.5, 4.0];
        let y: Vec<f64> = x.iter().map(|x| 3.0 - (x - 2.2f64).powi(2)).collect();
        let (f, m, edge) = parabolic_peak(&x, &y);
        assert!((f - 2.2).abs() < 1e-12 && (m - 3.0).abs() < 1e-12 && !edge);
        let (f, _, edge) = parabolic_peak(&x, &[0.0, 1.0, 2.0, 3.0]);
        assert!(f == 4.0 && edge);
    }
}
