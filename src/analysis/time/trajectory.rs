//! The result of a time simulation: one [`Sample`] per output step, and the named signals scripts read
//! (DESIGN.md: `a_<sensor>_<x|z|pitch>`, `F_<support>_<x|z>`, `q_<joint>`, `u_<channel>_<dir>`).

use crate::model::{Direction, Model};

/// The state and outputs at one instant. Seat frame, SI units.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Coordinates (m, rad).
    pub q: Vec<f64>,
    /// Coordinate rates.
    pub qd: Vec<f64>,
    /// Coordinate accelerations.
    pub qdd: Vec<f64>,
    /// Input displacements, one per model input (m, rad).
    pub u: Vec<f64>,
    /// Input velocities.
    pub ud: Vec<f64>,
    /// Input accelerations (m/s², rad/s²): the prescribed excitation.
    pub udd: Vec<f64>,
    /// Force each support exerts on the body (x, z; N).
    pub support_forces: Vec<[f64; 2]>,
    /// Each coupling's (normal, shear) spring–damper force f (N); the force on the body is −f along b's
    /// axis, so a compressed contact has a negative normal force, and 0 means lifted off.
    pub coupling_forces: Vec<[f64; 2]>,
    /// Each sensor's acceleration (x, z in m/s²; pitch in rad/s²).
    pub sensor_accelerations: Vec<[f64; 3]>,
}

/// A simulated time history.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// Samples at the output steps, ascending in time.
    pub samples: Vec<Sample>,
}

/// The signal columns of a model, in CSV order (after `time_s`).
pub fn signal_names(model: &Model) -> Vec<String> {
    let mut names = Vec::new();
    for s in &model.sensors {
        for d in [Direction::X, Direction::Z, Direction::Pitch] {
            names.push(format!("a_{}_{}", s.name, d.as_str()));
        }
    }
    for s in &model.supports {
        names.push(format!("F_{}_x", s.name));
        names.push(format!("F_{}_z", s.name));
    }
    for d in &model.dofs {
        names.push(format!("q_{}", d.name));
    }
    for i in 0..model.inputs.len() {
        names.push(format!("u_{}", model.input_name(i).replace(':', "_")));
    }
    names
}

/// The values of [`signal_names`] for one sample.
pub fn signal_values(sample: &Sample, out: &mut Vec<f64>) {
    out.clear();
    for a in &sample.sensor_accelerations {
        out.extend_from_slice(a);
    }
    for f in &sample.support_forces {
        out.extend_from_slice(f);
    }
    out.extend_from_slice(&sample.q);
    out.extend_from_slice(&sample.udd);
}

impl Sample {
    /// Whether no coupling presses on the body (every normal force zero: the body has left the seat, the
    /// backrest and the floor and flies).
    pub fn is_free_flight(&self) -> bool {
        !self.coupling_forces.is_empty() && self.coupling_forces.iter().all(|f| f[0] == 0.0)
    }
}

impl Trajectory {
    /// The first time at which the body flies free ([`Sample::is_free_flight`]), if it does.
    pub fn first_free_flight(&self) -> Option<f64> {
        self.samples
            .iter()
            .find(|s| s.is_free_flight())
            .map(|s| s.t)
    }
}
