//! Vibration modes of the damped linear model (DESIGN.md): for each underdamped pair λ, λ̄,
//! `undamped_frequency_hz` = |λ|/2π, `damping_ratio` = −Re λ/|λ|, `frequency_hz` = Im λ/2π; an overdamped
//! (real) λ is reported with `frequency_hz` 0, `undamped_frequency_hz` |λ|/2π and `damping_ratio` 1.
//! Rows ascend by undamped frequency. [`undamped_modes`] are the conservative modes √eig(K, M)/2π instead,
//! the natural frequencies papers quote.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::analysis::linear::eigen::{decompose, mass_partition, pick, C64};
use crate::analysis::linear::linearisation::LinearModel;

/// One mode.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Damped natural frequency Im λ/2π (Hz); 0 for an overdamped mode.
    pub frequency_hz: f64,
    /// −Re λ/|λ|; 1 for an overdamped mode.
    pub damping_ratio: f64,
    /// |λ|/2π (Hz).
    pub undamped_frequency_hz: f64,
    /// The eigenvalue (rad/s).
    pub eigenvalue: C64,
    /// Mode shape over the coordinates, scaled so its largest component is 1 (real and positive).
    pub shape: DVector<C64>,
}

/// Relative size of Im λ below which λ counts as real (overdamped).
const REAL_TOLERANCE: f64 = 1e-9;

/// The modes of the linear model, ascending by undamped frequency; None if M is singular or the
/// decomposition fails.
pub fn modes(lin: &LinearModel) -> Option<Vec<Mode>> {
    let n = lin.ndof();
    let e = decompose(lin)?;
    let mut out: Vec<Mode> = Vec::new();
    for (r, &l) in e.lambda.iter().enumerate() {
        let mag = l.norm();
        let real = l.im.abs() <= REAL_TOLERANCE * mag.max(f64::MIN_POSITIVE);
        if !real && l.im < 0.0 {
            continue; // the conjugate of a pair already reported
        }
        let shape = normalised(e.v.column(r).rows(0, n).into_owned());
        let (frequency_hz, damping_ratio) = if real {
            (0.0, 1.0)
        } else {
            (l.im / (2.0 * PI), -l.re / mag)
        };
        out.push(Mode {
            frequency_hz,
            damping_ratio,
            undamped_frequency_hz: mag / (2.0 * PI),
            eigenvalue: l,
            shape,
        });
    }
    out.sort_by(|a, b| a.undamped_frequency_hz.total_cmp(&b.undamped_frequency_hz));
    Some(out)
}

/// One conservative mode: a root ω² of det(K − ω²M) = 0 (damping left out), as the papers quote
/// natural frequencies (`modes --undamped`).
#[derive(Debug, Clone)]
pub struct UndampedMode {
    /// √eig(K, M)/2π (Hz).
    pub frequency_hz: f64,
    /// ω², the eigenvalue (1/s²).
    pub omega_squared: f64,
    /// The shape over every coordinate, mass-normalised (φᵀMφ = 1), its largest component positive; a
    /// massless coordinate (a series node) follows the others statically.
    pub shape: DVector<f64>,
}

/// Why the conservative problem eig(K, M) has no answer for this linear model.
#[derive(Debug, Clone, thiserror::Error)]
pub enum UndampedError {
    /// The massive block of M is not symmetric positive definite.
    #[error("the mass matrix is not symmetric positive definite on its massive coordinates\n  hint: use the damped modes")]
    Mass,
    /// A massless coordinate is held by no stiffness.
    #[error("a massless coordinate (series node) is held by no stiffness: K on the massless coordinates is singular")]
    Singular,
}

/// The conservative modes √eig(K, M)/2π, ascending by ω² (K's symmetric part: [`stiffness_asymmetry`] says
/// how far the linearised K is from it; a negative ω², a statically unstable shape, is a negative frequency). Massless coordinates are condensed statically
/// (x_b = −K_bb⁻¹ K_ba x_a, exact: they have no inertia), then K_red φ = ω² M_aa φ is solved as the
/// symmetric problem L⁻¹ K_red L⁻ᵀ y = ω² y with M_aa = L Lᵀ, φ = L⁻ᵀ y.
pub fn undamped_modes(lin: &LinearModel) -> Result<Vec<UndampedMode>, UndampedError> {
    let k = &lin.k;
    let k = (k + k.transpose()) * 0.5;
    let (massless, massive) = mass_partition(lin);
    let follow = if massless.is_empty() {
        DMatrix::zeros(0, massive.len())
    } else {
        -pick(&k, &massless, &massless)
            .lu()
            .solve(&pick(&k, &massless, &massive))
            .ok_or(UndampedError::Singular)?
    };
    let k_red = pick(&k, &massive, &massive) + pick(&k, &massive, &massless) * &follow;
    let l = pick(&lin.m, &massive, &massive)
        .cholesky()
        .ok_or(UndampedError::Mass)?
        .l();
    let half = l
        .solve_lower_triangular(&k_red)
        .ok_or(UndampedError::Mass)?;
    let a = l
        .solve_lower_triangular(&half.transpose())
        .ok_or(UndampedError::Mass)?;
    let eig = ((&a + a.transpose()) * 0.5).symmetric_eigen();
    let tolerance = 1e-9 * eig.eigenvalues.amax();
    let lt = l.transpose();
    let mut out = Vec::with_capacity(massive.len());
    for (i, &w2) in eig.eigenvalues.iter().enumerate() {
        let phi_a = lt
            .solve_upper_triangular(&eig.eigenvectors.column(i).into_owned())
            .ok_or(UndampedError::Mass)?;
        let phi_b = &follow * &phi_a;
        let mut shape = DVector::zeros(lin.ndof());
        for (j, &c) in massive.iter().enumerate() {
            shape[c] = phi_a[j];
        }
        for (j, &c) in massless.iter().enumerate() {
            shape[c] = phi_b[j];
        }
        let big = shape
            .iter()
            .copied()
            .fold(0.0, |b: f64, x| if x.abs() > b.abs() { x } else { b });
        if big < 0.0 {
            shape = -shape;
        }
        out.push(UndampedMode {
            // A negative ω² (a statically unstable shape) is reported as a negative frequency.
            frequency_hz: if w2.abs() <= tolerance {
                0.0
            } else {
                w2.signum() * w2.abs().sqrt() / (2.0 * PI)
            },
            omega_squared: w2,
            shape,
        });
    }
    out.sort_by(|a, b| a.omega_squared.total_cmp(&b.omega_squared));
    Ok(out)
}

fn normalised(v: DVector<C64>) -> DVector<C64> {
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(C64::new(1.0, 0.0));
    if big.norm() == 0.0 {
        return v;
    }
    v / big
}

/// ‖K − Kᵀ‖/‖K‖ (Frobenius) of the linearised stiffness: 0 for a conservative system; the undamped modes
/// use K's symmetric part.
pub fn stiffness_asymmetry(lin: &LinearModel) -> f64 {
    let norm = lin.k.norm();
    if norm == 0.0 {
        return 0.0;
    }
    (&lin.k - lin.k.transpose()).norm() / norm
}
