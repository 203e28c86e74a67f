//! The exact tangent of the equations of motion at any state, by forward-mode dual numbers.

use nalgebra::DMatrix;

use super::dual::Dual;
use super::evaluation::{Evaluation, InputMotion};
use super::forces::ContactLaw;
use super::system::System;
use crate::model::kinematics::Coordinates;
use crate::planar::Planar;

/// A state of the system and its inputs (SI; inputs in `model.inputs` order).
#[derive(Debug, Clone, Copy)]
pub struct State<'a> {
    /// q (m, rad).
    pub q: &'a [f64],
    /// q̇.
    pub qd: &'a [f64],
    /// q̈.
    pub qdd: &'a [f64],
    /// Input displacements (m, rad).
    pub u: &'a [f64],
    /// Input velocities.
    pub ud: &'a [f64],
}

/// Partial derivatives of the residual r and of the support forces F (flattened as
/// [F₀x, F₀z, F₁x, F₁z, …], force on the body, seat frame) at one state.
#[derive(Debug, Clone)]
pub struct Tangent {
    /// ∂r/∂q̈: the mass matrix M (kg, kg·m, kg·m²).
    pub m: DMatrix<f64>,
    /// ∂r/∂q̇: the damping matrix C.
    pub c: DMatrix<f64>,
    /// ∂r/∂q: the stiffness matrix K, including gravity's and the preloads' geometric stiffness.
    pub k: DMatrix<f64>,
    /// ∂r/∂u (the linear model's displacement input matrix is −∂r/∂u).
    pub r_u: DMatrix<f64>,
    /// ∂r/∂u̇.
    pub r_ud: DMatrix<f64>,
    /// ∂F/∂q.
    pub f_q: DMatrix<f64>,
    /// ∂F/∂q̇.
    pub f_qd: DMatrix<f64>,
    /// ∂F/∂u.
    pub f_u: DMatrix<f64>,
    /// ∂F/∂u̇.
    pub f_ud: DMatrix<f64>,
}

/// Which argument a seeded direction perturbs.
#[derive(Clone, Copy, PartialEq)]
enum Arg {
    Q,
    Qd,
    Qdd,
    U,
    Ud,
}

impl Tangent {
    /// The tangent of `sys`'s equations at `state`, exact to round-off.
    pub fn at(sys: &System, state: State, law: ContactLaw) -> Tangent {
        let n = sys.model.ndof();
        let m = sys.model.inputs.len();
        let nf = 2 * sys.model.supports.len();
        let mut t = Tangent {
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, n),
            r_u: DMatrix::zeros(n, m),
            r_ud: DMatrix::zeros(n, m),
            f_q: DMatrix::zeros(nf, n),
            f_qd: DMatrix::zeros(nf, n),
            f_u: DMatrix::zeros(nf, m),
            f_ud: DMatrix::zeros(nf, m),
        };
        let mut out = Evaluation::default();
        for (arg, count) in [
            (Arg::Q, n),
            (Arg::Qd, n),
            (Arg::Qdd, n),
            (Arg::U, m),
            (Arg::Ud, m),
        ] {
            for j in 0..count {
                let seed = |a: Arg, v: &[f64]| -> Vec<Dual> {
                    v.iter()
                        .enumerate()
                        .map(|(i, &x)| Dual::new(x, (a == arg && i == j) as u8 as f64))
                        .collect()
                };
                let (q, qd, qdd) = (
                    seed(Arg::Q, state.q),
                    seed(Arg::Qd, state.qd),
                    seed(Arg::Qdd, state.qdd),
                );
                let (u, ud) = (seed(Arg::U, state.u), seed(Arg::Ud, state.ud));
                sys.evaluate(
                    Coordinates {
                        q: &q,
                        qd: &qd,
                        qdd: &qdd,
                    },
                    InputMotion { u: &u, ud: &ud },
                    law,
                    &mut out,
                );
                let (rm, fm) = match arg {
                    Arg::Q => (&mut t.k, Some(&mut t.f_q)),
                    Arg::Qd => (&mut t.c, Some(&mut t.f_qd)),
                    Arg::Qdd => (&mut t.m, None),
                    Arg::U => (&mut t.r_u, Some(&mut t.f_u)),
                    Arg::Ud => (&mut t.r_ud, Some(&mut t.f_ud)),
                };
                for i in 0..n {
                    rm[(i, j)] = out.residual[i].du;
                }
                if let Some(fm) = fm {
                    for (s, f) in out.support_forces.iter().enumerate() {
                        fm[(2 * s, j)] = f.x().du;
                        fm[(2 * s + 1, j)] = f.z().du;
                    }
                }
            }
        }
        t
    }
}
