//! Mechanical energy and the power the dampers dissipate: what an integrator must conserve (undamped) or
//! lose at exactly the dampers' rate (damped).

use super::evaluation::{Evaluation, InputMotion};
use super::forces::ContactLaw;
use super::spring_law::potential;
use super::system::System;
use crate::model::kinematics::Coordinates;
use crate::planar::Planar;

/// Energy at one state (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// Σ ½ m |v_c|² + ½ I ω².
    pub kinetic: f64,
    /// Σ m g z_c (relative to z = 0 of the seat frame).
    pub gravity: f64,
    /// Σ ½ k δ² over joint springs and couplings (bilateral: a lifted-off contact still counts).
    pub elastic: f64,
}

impl Energy {
    /// Kinetic + potential.
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.elastic
    }
}

impl System {
    /// Energy and damper dissipation power (W, ≥ 0) at (q, q̇) with the inputs at (u, u̇).
    pub fn energy(&self, q: &[f64], qd: &[f64], u: &[f64], ud: &[f64]) -> (Energy, f64) {
        let zero = vec![0.0; q.len()];
        let mut e = Evaluation::default();
        self.evaluate(
            Coordinates { q, qd, qdd: &zero },
            InputMotion { u, ud },
            ContactLaw::Bilateral,
            &mut e,
        );
        let (mut kinetic, mut gravity) = (0.0, 0.0);
        for (b, body) in self.model.bodies.iter().enumerate() {
            let (p, v, _) = e.frames[b].point(body.com);
            let w = e.frames[b].omega;
            kinetic += 0.5 * body.mass * v.norm_squared() + 0.5 * body.iyy * w * w;
            gravity += body.mass * self.model.gravity * p.z();
        }
        let (mut elastic, mut power) = (0.0, 0.0);
        for term in self.spring_terms(Coordinates { q, qd, qdd: &zero }, &e) {
            elastic += potential(&self.model, &term.spring, term.deflection);
            power += term.dissipation();
        }
        (
            Energy {
                kinetic,
                gravity,
                elastic,
            },
            power,
        )
    }
}
