//! The single-degree-of-freedom apparent-mass model of Fairley & Griffin (1989) — a mass m0 moving with
//! the seat plus a mass m1 on a spring k and damper c — and its least-squares fit to a normalised
//! apparent mass (docs/validation.md, "The 1-DoF fit").
//!
//! The fit is a coarse grid search for the start, then Levenberg–Marquardt with the model's analytic
//! Jacobian: about ten Gauss–Newton steps (linear convergence, the residual at the minimum being large)
//! where a simplex search took hundreds of cost evaluations (it ran once per Monte Carlo variant, 41 % of
//! a batch's time).

use nalgebra::{Matrix3, Vector3};

use super::targets::OneDofTarget;
use crate::analysis::linear::eigen::C64;

/// The fitted single-degree-of-freedom apparent-mass model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDofFit {
    /// Undamped natural frequency √(k/m1)/2π (Hz).
    pub f0_hz: f64,
    /// Damping ratio c/(2√(k m1)).
    pub zeta: f64,
    /// Share of the suspended mass, m1/(m0 + m1).
    pub suspended_share: f64,
    /// Sum of squared complex residuals of the normalised apparent mass.
    pub residual: f64,
}

/// AM(f)/(m0 + m1) of the 1-DoF model with parameters (f0, ζ, r = m1/(m0 + m1)).
fn one_dof(f: f64, f0: f64, zeta: f64, r: f64) -> C64 {
    with_share(suspended(f, f0, zeta), r)
}

/// The whole body's AM/(m0 + m1) from the suspended mass's AM/m1 `h` and its share `r`.
fn with_share(h: C64, r: f64) -> C64 {
    C64::new(1.0 - r, 0.0) + h * r
}

/// The suspended mass's AM(f)/m1 of the 1-DoF model: (1 + 2iζs)/(1 − s² + 2iζs), s = f/f0.
fn suspended(f: f64, f0: f64, zeta: f64) -> C64 {
    suspended_at(f / f0, zeta)
}

/// [`suspended`] at the frequency ratio s: ((1 − s² + 4ζ²s²) − 2iζs³)/|1 − s² + 2iζs|², one division.
fn suspended_at(s: f64, zeta: f64) -> C64 {
    let (s2, zs) = (s * s, 2.0 * zeta * s);
    let inv = 1.0 / ((1.0 - s2) * (1.0 - s2) + zs * zs);
    C64::new((1.0 - s2 + zs * zs) * inv, -zs * s2 * inv)
}

/// The Fairley & Griffin (1989) 1-DoF model's apparent mass normalised by its value at 0.5 Hz, with the
/// whole mass suspended (m0 = 0): the source gives f0 and ζ but not the share of m0, so this is the
/// reference *shape* (docs/validation.md; data/biodynamics/curves/README.md).
pub fn fairley_griffin_normalised_am(target: &OneDofTarget, f: f64) -> C64 {
    let (f0, z) = (target.f0_hz, target.zeta);
    one_dof(f, f0, z, 1.0) / one_dof(0.5, f0, z, 1.0)
}

/// AM/(m0 + m1) at the frequency ratio s = f/f0 and its derivatives by (f0, ζ, r). With D = 1 − s² + 2iζs,
/// the suspended response h = (1 + 2iζs)/D has ∂h/∂s = 2s(1 + iζs)/D² and ∂h/∂ζ = −2is³/D², and
/// ∂s/∂f0 = −s/f0; AM/(m0 + m1) = 1 − r + r h. One real division (1/|D|²).
fn one_dof_with_gradient(s: f64, inv_f0: f64, zeta: f64, r: f64) -> (C64, [C64; 3]) {
    let den = C64::new(1.0 - s * s, 2.0 * zeta * s);
    let inv = den.conj() * (1.0 / den.norm_sqr());
    let inv2 = inv * inv;
    let h = C64::new(1.0, 2.0 * zeta * s) * inv;
    let dh_ds = C64::new(2.0 * s, 2.0 * zeta * s * s) * inv2;
    let dh_dzeta = C64::new(0.0, -2.0 * s * s * s) * inv2;
    let gradient = [
        dh_ds * (-s * inv_f0 * r),
        dh_dzeta * r,
        h - C64::new(1.0, 0.0),
    ];
    (with_share(h, r), gradient)
}

/// Re(ā b): the real inner product of two complex numbers seen as 2-vectors.
fn dot(a: C64, b: C64) -> f64 {
    a.re * b.re + a.im * b.im
}

/// The Gauss–Newton normal equations JᵀJ and Jᵀe of the real and imaginary residuals e = AM(f)/AM(0.5 Hz)
/// − data, and the cost eᵀe.
fn normal_equations(freqs: &[f64], data: &[C64], p: [f64; 3]) -> (Matrix3<f64>, Vector3<f64>, f64) {
    let [f0, zeta, r] = p;
    let inv_f0 = 1.0 / f0;
    let (a0, da0) = one_dof_with_gradient(0.5 * inv_f0, inv_f0, zeta, r);
    let inv0 = C64::new(1.0, 0.0) / a0;
    // ∂(A/A₀) = ∂A/A₀ − (A/A₀) ∂A₀/A₀.
    let c = [da0[0] * inv0, da0[1] * inv0, da0[2] * inv0];
    let (mut jtj, mut jte, mut cost) = ([0.0; 6], [0.0; 3], 0.0);
    for (&f, d) in freqs.iter().zip(data) {
        let (a, da) = one_dof_with_gradient(f * inv_f0, inv_f0, zeta, r);
        let g = a * inv0;
        let dg = [
            da[0] * inv0 - g * c[0],
            da[1] * inv0 - g * c[1],
            da[2] * inv0 - g * c[2],
        ];
        let e = g - d;
        cost += e.norm_sqr();
        for k in 0..3 {
            jte[k] += dot(dg[k], e);
        }
        for (m, (j, k)) in UPPER.iter().enumerate() {
            jtj[m] += dot(dg[*j], dg[*k]);
        }
    }
    let mut full = Matrix3::zeros();
    for (m, &(j, k)) in UPPER.iter().enumerate() {
        full[(j, k)] = jtj[m];
        full[(k, j)] = jtj[m];
    }
    (full, Vector3::from(jte), cost)
}

/// The upper triangle of a symmetric 3 × 3 matrix, row by row.
const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// A trial point inside the admissible set: the share is clamped to [0, 1] (the optimum may be a body with
/// no mass moving with the seat), f0 and ζ may shrink at most tenfold in one step.
fn project(p: [f64; 3], step: Vector3<f64>) -> [f64; 3] {
    [
        (p[0] + step[0]).max(0.1 * p[0]),
        (p[1] + step[1]).max(0.1 * p[1]),
        (p[2] + step[2]).clamp(0.0, 1.0),
    ]
}

/// The damped Gauss–Newton step of the system `a` δ = −Jᵀe. When the share sits on a bound and the step
/// would push it through, the bound is active: the share stays and the step is solved in f0 and ζ alone
/// (the full step, projected, is no descent direction there and stalls the search short of the minimum).
fn damped_step(a: Matrix3<f64>, jte: Vector3<f64>, r: f64) -> Option<Vector3<f64>> {
    let step = a.lu().solve(&(-jte))?;
    let outward = (r >= 1.0 && step[2] > 0.0) || (r <= 0.0 && step[2] < 0.0);
    if !outward {
        return Some(step);
    }
    let reduced = a.fixed_view::<2, 2>(0, 0).into_owned();
    let s = reduced
        .lu()
        .solve(&(-jte.fixed_rows::<2>(0).into_owned()))?;
    Some(Vector3::new(s[0], s[1], 0.0))
}

/// Whether a step from `p` to `q` changes no parameter by more than 1e-9 (relative).
fn settled(p: [f64; 3], q: [f64; 3]) -> bool {
    (0..3).all(|k| (q[k] - p[k]).abs() <= 1e-9 * p[k].abs().max(1e-3))
}

/// Levenberg–Marquardt (Marquardt's scaling by the diagonal of JᵀJ) from `p0`, to the minimum and its
/// cost; until a step changes no
/// parameter by more than 1e-9 (relative; the simplex search this replaced stopped at a spread of 1e-8).
/// That is about the cost's rounding floor: a parameter 1e-9 from the minimum changes the cost by some
/// 1e-18 to 1e-16 of itself, so smaller steps no longer lower it reliably.
///
/// The residual at the minimum is not small (a body is no 1-DoF model), so Gauss–Newton converges
/// linearly here, gaining one to two digits a step: about ten steps.
fn levenberg_marquardt(freqs: &[f64], data: &[C64], p0: [f64; 3]) -> ([f64; 3], f64) {
    let mut p = p0;
    let (mut jtj, mut jte, mut cost) = normal_equations(freqs, data, p);
    let mut lambda = 1e-3;
    for _ in 0..200 {
        let mut a = jtj;
        for k in 0..3 {
            a[(k, k)] += lambda * jtj[(k, k)].max(f64::MIN_POSITIVE);
        }
        let Some(step) = damped_step(a, jte, p[2]) else {
            break;
        };
        let trial = project(p, step);
        // The normal equations at the trial carry its cost: one pass serves the test and, when the step is
        // taken (nearly always), the next step.
        let next = normal_equations(freqs, data, trial);
        if next.2 <= cost {
            let done = settled(p, trial);
            (p, (jtj, jte, cost)) = (trial, next);
            lambda = (lambda * 0.1).max(1e-12);
            if done {
                break;
            }
        } else {
            // A step this small that does not lower the cost is at the cost's rounding floor.
            lambda *= 10.0;
            if settled(p, trial) || lambda > 1e6 {
                break;
            }
        }
    }
    (p, cost)
}

/// The coarse grid's best (f0, ζ, r) on about 40 of the frequencies: f0 1–20 Hz, ζ 0.1–1.5, r 0.2–1.
/// It only picks the local search's start.
fn coarse_start(freqs: &[f64], data: &[C64]) -> [f64; 3] {
    let stride = (freqs.len() / 40).max(1);
    let (fs, ds): (Vec<f64>, Vec<C64>) = freqs
        .iter()
        .zip(data)
        .step_by(stride)
        .map(|(f, d)| (*f, *d))
        .unzip();
    let sum_d: C64 = ds.iter().sum();
    let sum_dd: f64 = ds.iter().map(|d| d.norm_sqr()).sum();
    let n = ds.len() as f64;
    let mut best = ([5.0, 0.5, 0.8], f64::INFINITY);
    let mut s = vec![0.0; fs.len()];
    for i in 1..=20 {
        let f0 = i as f64;
        for (s, &f) in s.iter_mut().zip(&fs) {
            *s = f / f0;
        }
        for j in 1..=15 {
            let zeta = 0.1 * j as f64;
            // With u = (1 − r)/A₀ and v = r/A₀ the residual is u + v h − d, so Σ|u + v h − d|² needs only
            // Σ|h|², Σh and Σ h d̄ of the suspended response, which do not depend on the share.
            let (mut hh, mut sh, mut hd) = (0.0, C64::new(0.0, 0.0), C64::new(0.0, 0.0));
            for (&s, d) in s.iter().zip(&ds) {
                let h = suspended_at(s, zeta);
                hh += h.norm_sqr();
                sh += h;
                hd += h * d.conj();
            }
            let h05 = suspended(0.5, f0, zeta);
            for k in 1..=5 {
                let r = 0.2 * k as f64;
                let inv = C64::new(1.0, 0.0) / with_share(h05, r);
                let (u, v) = (inv * (1.0 - r), inv * r);
                let c = v.norm_sqr() * hh + u.norm_sqr() * n - 2.0 * dot(u, sum_d)
                    + sum_dd
                    + 2.0 * (v * (u.conj() * sh - hd)).re;
                if c < best.1 {
                    best = ([f0, zeta, r], c);
                }
            }
        }
    }
    best.0
}

/// Least-squares fit of the 1-DoF model (m0 + m1 on a spring k and damper c, normalised by its value at
/// 0.5 Hz) to a complex normalised apparent mass `data` at `freqs`: a coarse grid, then
/// Levenberg–Marquardt on every frequency.
pub fn fit_1dof(freqs: &[f64], data: &[C64]) -> OneDofFit {
    let (p, residual) = levenberg_marquardt(freqs, data, coarse_start(freqs, data));
    OneDofFit {
        f0_hz: p[0],
        zeta: p[1],
        suspended_share: p[2],
        residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether (f0, ζ, r) describes a body: f0 > 0, ζ > 0, 0 ≤ r ≤ 1.
    fn admissible([f0, zeta, r]: [f64; 3]) -> bool {
        f0 > 0.0 && zeta > 0.0 && (0.0..=1.0).contains(&r)
    }

    /// The cost Σ|AM(f)/AM(0.5 Hz) − data|², computed directly (infinite outside the admissible set).
    fn fit_cost(freqs: &[f64], data: &[C64], p: [f64; 3]) -> f64 {
        if !admissible(p) {
            return f64::INFINITY;
        }
        let [f0, zeta, r] = p;
        let norm = one_dof(0.5, f0, zeta, r);
        freqs
            .iter()
            .zip(data)
            .map(|(&f, d)| (one_dof(f, f0, zeta, r) / norm - d).norm_sqr())
            .sum()
    }

    fn curve(freqs: &[f64], p: [f64; 3]) -> Vec<C64> {
        let n = one_dof(0.5, p[0], p[1], p[2]);
        freqs
            .iter()
            .map(|&f| one_dof(f, p[0], p[1], p[2]) / n)
            .collect()
    }

    /// No move of `rel` (relative) in any of the first `free` parameters lowers the cost at `fit`.
    fn assert_minimum(freqs: &[f64], data: &[C64], fit: &OneDofFit, free: usize, rel: f64) {
        let p = [fit.f0_hz, fit.zeta, fit.suspended_share];
        let c = fit_cost(freqs, data, p);
        // The residual the fit reports is the cost at its parameters.
        assert!(
            (fit.residual - c).abs() <= 1e-12 * c.max(1e-300),
            "{fit:?} vs {c}"
        );
        for k in 0..free {
            for sign in [-1.0, 1.0] {
                let mut q = p;
                q[k] += sign * rel * p[k];
                assert!(
                    fit_cost(freqs, data, q) >= c,
                    "parameter {k} {sign}: {fit:?}"
                );
            }
        }
    }

    #[test]
    fn the_analytic_gradient_matches_central_differences() {
        let p = [5.3, 0.41, 0.85];
        for f in [0.5, 2.0, 5.0, 11.0] {
            let (_, g) = one_dof_with_gradient(f / p[0], 1.0 / p[0], p[1], p[2]);
            for k in 0..3 {
                let h = 1e-6 * p[k];
                let (mut hi, mut lo) = (p, p);
                hi[k] += h;
                lo[k] -= h;
                let fd =
                    (one_dof(f, hi[0], hi[1], hi[2]) - one_dof(f, lo[0], lo[1], lo[2])) / (2.0 * h);
                assert!(
                    (g[k] - fd).norm() < 1e-7 * (1.0 + fd.norm()),
                    "f {f} k {k}: {} vs {fd}",
                    g[k]
                );
            }
        }
    }

    #[test]
    fn a_body_with_no_mass_on_the_seat_is_fitted_on_the_share_bound() {
        // r = 1 is the bound; the fit must end on it, not wander outside or stop short.
        let freqs: Vec<f64> = (0..300)
            .map(|i| 0.5 * 1.0125f64.powi(i))
            .filter(|&f| f <= 20.0)
            .collect();
        let truth = [4.7, 0.52, 1.0];
        let fit = fit_1dof(&freqs, &curve(&freqs, truth));
        assert_eq!(fit.suspended_share, 1.0, "{fit:?}");
        assert!(
            (fit.f0_hz - 4.7).abs() < 1e-9 && (fit.zeta - 0.52).abs() < 1e-9,
            "{fit:?}"
        );
        assert!(fit.residual < 1e-20, "{fit:?}");
    }

    #[test]
    fn a_minimum_beyond_the_share_bound_is_found_on_it() {
        // Data of a "body" with r = 1.1 (more than all its mass suspended): the admissible minimum lies
        // on r = 1 and is the least squares in f0 and ζ there.
        let freqs: Vec<f64> = (0..196).map(|i| 0.5 + 0.1 * i as f64).collect();
        let data = curve(&freqs, [4.3, 0.2, 1.1]);
        let fit = fit_1dof(&freqs, &data);
        assert_eq!(fit.suspended_share, 1.0, "{fit:?}");
        assert_minimum(&freqs, &data, &fit, 2, 1e-6);
    }

    #[test]
    fn noisy_data_give_the_least_squares_minimum() {
        // At the fitted point no small move in any parameter lowers the cost.
        let freqs: Vec<f64> = (0..196).map(|i| 0.5 + 0.1 * i as f64).collect();
        let mut data = curve(&freqs, [6.1, 0.35, 0.7]);
        for (i, d) in data.iter_mut().enumerate() {
            *d += C64::new(
                0.02 * ((i * 7919) % 13) as f64 / 13.0 - 0.01,
                0.01 * ((i * 104729) % 7) as f64 / 7.0,
            );
        }
        assert_minimum(&freqs, &data, &fit_1dof(&freqs, &data), 3, 1e-5);
    }
}
