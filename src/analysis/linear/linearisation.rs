//! Linearisation about the static equilibrium:
//!
//! M δq̈ + C δq̇ + K δq = B_d u + B_v u̇,   y_sensors = S δq,   δF = F_q δq + F_q̇ δq̇ + F_u u + F_u̇ u̇,
//!
//! with u the input displacements (m, rad) in `model.inputs` order. K includes gravity's and the preloads'
//! geometric stiffness; everything comes from the exact tangent of the nonlinear equations.

use nalgebra::{DMatrix, DVector};

use crate::mechanics::dual::{seeded, Dual};
use crate::mechanics::tangent::State;
use crate::mechanics::{ContactLaw, System, Tangent};
use crate::model::kinematics::{forward, Coordinates};
use crate::planar::{to_array, Planar};

/// The linear model of a system about its static equilibrium.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// Mass matrix.
    pub m: DMatrix<f64>,
    /// Damping matrix.
    pub c: DMatrix<f64>,
    /// Stiffness matrix (with geometric stiffness).
    pub k: DMatrix<f64>,
    /// Input matrix for input displacements (n × inputs).
    pub b_d: DMatrix<f64>,
    /// Input matrix for input velocities.
    pub b_v: DMatrix<f64>,
    /// Sensor rows: for each sensor x, z (point position, m) and pitch (its body's angle, rad), by δq.
    pub sensors: DMatrix<f64>,
    /// Support-force rows ([F₀x, F₀z, F₁x, …], force on the body, seat frame, N) by δq.
    pub f_q: DMatrix<f64>,
    /// Support-force rows by δq̇.
    pub f_qd: DMatrix<f64>,
    /// Support-force rows by input displacement.
    pub f_u: DMatrix<f64>,
    /// Support-force rows by input velocity.
    pub f_ud: DMatrix<f64>,
    /// Static support forces at equilibrium, force on the body, seat frame (N).
    pub static_forces: Vec<[f64; 2]>,
}

/// Linearises `sys` about its static equilibrium.
pub fn linearise(sys: &System) -> LinearModel {
    let n = sys.model.ndof();
    let q = &sys.equilibrium;
    let z = vec![0.0; n];
    let zu = vec![0.0; sys.model.inputs.len()];
    let t = Tangent::at(
        sys,
        State {
            q,
            qd: &z,
            qdd: &z,
            u: &zu,
            ud: &zu,
        },
        ContactLaw::Bilateral,
    );
    let static_forces = sys
        .static_evaluation(q)
        .support_forces
        .iter()
        .map(|f| to_array(*f))
        .collect();
    LinearModel {
        m: t.m,
        c: t.c,
        k: t.k,
        b_d: -t.r_u,
        b_v: -t.r_ud,
        sensors: sensor_rows(sys, q),
        f_q: t.f_q,
        f_qd: t.f_qd,
        f_u: t.f_u,
        f_ud: t.f_ud,
        static_forces,
    }
}

/// ∂(x, z, pitch)/∂q of every sensor at q, by dual numbers through the forward kinematics.
fn sensor_rows(sys: &System, q: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    let ns = sys.model.sensors.len();
    let mut rows = DMatrix::zeros(3 * ns, n);
    let zero = vec![Dual::default(); n];
    let mut frames = Vec::new();
    for j in 0..n {
        let qj = seeded(q, j);
        forward(
            &sys.model,
            Coordinates {
                q: &qj,
                qd: &zero,
                qdd: &zero,
            },
            &mut frames,
        );
        for (s, sensor) in sys.model.sensors.iter().enumerate() {
            let (p, _, _) = frames[sensor.at.body].point(sensor.at.point);
            rows[(3 * s, j)] = p.x().du;
            rows[(3 * s + 1, j)] = p.z().du;
            rows[(3 * s + 2, j)] = frames[sensor.at.body].theta.du;
        }
    }
    rows
}

impl LinearModel {
    /// Number of coordinates.
    pub fn ndof(&self) -> usize {
        self.m.nrows()
    }

    /// The static response to unit input displacements, K⁻¹ B_d (None when K is singular).
    pub fn static_response(&self) -> Option<DMatrix<f64>> {
        self.k.clone().lu().solve(&self.b_d)
    }

    /// Generalised force of gravity and preloads is zero at equilibrium: the largest static residual left.
    pub fn equilibrium_residual(sys: &System) -> f64 {
        DVector::from_vec(sys.static_evaluation(&sys.equilibrium).residual).amax()
    }
}
