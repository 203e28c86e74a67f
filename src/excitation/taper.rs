//! The smooth start (and end) applied to a displacement: d = W(t)·D(t), so v and a follow by the product
//! rule and the signal starts from rest without drift.
//!
//! W rises with the C³ "smootherstep" w(s) = 35s⁴ − 84s⁵ + 70s⁶ − 20s⁷ (w, w', w'', w''' vanish at s = 0 and
//! w', w'', w''' at s = 1), so the acceleration starts from 0 with zero slope. An optional fall mirrors it
//! before the end.

/// w(s), w'(s), w''(s) of the C³ ramp, s clamped to [0, 1].
fn ramp(s: f64) -> [f64; 3] {
    if s <= 0.0 {
        return [0.0; 3];
    }
    if s >= 1.0 {
        return [1.0, 0.0, 0.0];
    }
    let r = 1.0 - s;
    let s2 = s * s;
    let w = s2 * s2 * (35.0 + s * (-84.0 + s * (70.0 - 20.0 * s)));
    let w1 = 140.0 * s2 * s * r * r * r;
    let w2 = 420.0 * s2 * r * r * (1.0 - 2.0 * s);
    [w, w1, w2]
}

/// A rise over [0, rise] and, optionally, a fall over [end − fall, end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Taper {
    pub rise: f64,
    /// (end, fall length).
    pub fall: Option<(f64, f64)>,
}

impl Taper {
    /// W, W', W'' at t.
    pub fn weights(&self, t: f64) -> [f64; 3] {
        let [a, a1, a2] = ramp(t / self.rise);
        let (a1, a2) = (a1 / self.rise, a2 / (self.rise * self.rise));
        match self.fall {
            None => [a, a1, a2],
            Some((end, len)) => {
                let [b, b1, b2] = ramp((end - t) / len);
                let (b1, b2) = (-b1 / len, b2 / (len * len));
                [a * b, a1 * b + a * b1, a2 * b + 2.0 * a1 * b1 + a * b2]
            }
        }
    }

    /// [d, v, a] of W·D given [D, D', D''] at t.
    pub fn apply(&self, t: f64, raw: [f64; 3]) -> [f64; 3] {
        let [w, w1, w2] = self.weights(t);
        if w == 1.0 && w1 == 0.0 && w2 == 0.0 {
            return raw;
        }
        let [d, v, a] = raw;
        [w * d, w1 * d + w * v, w2 * d + 2.0 * w1 * v + w * a]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_is_consistent_and_c3() {
        let h = 1e-5;
        for i in 1..100 {
            let s = i as f64 / 100.0;
            let [w, w1, w2] = ramp(s);
            assert!((0.0..=1.0).contains(&w));
            let d1 = (ramp(s + h)[0] - ramp(s - h)[0]) / (2.0 * h);
            let d2 = (ramp(s + h)[1] - ramp(s - h)[1]) / (2.0 * h);
            assert!((d1 - w1).abs() < 1e-8, "{s}: {d1} {w1}");
            assert!((d2 - w2).abs() < 1e-7, "{s}: {d2} {w2}");
        }
        assert_eq!(ramp(0.0), [0.0; 3]);
        assert_eq!(ramp(1.0), [1.0, 0.0, 0.0]);
        // w''' → 0 at both ends (C³): w'' is O(s²) near 0 and O((1−s)²) near 1.
        assert!(ramp(1e-3)[2] < 1e-3);
        assert!(ramp(1.0 - 1e-3)[2].abs() < 1e-3);
    }
}
