//! The validated model: the merged rigid bodies of the tree, the generalised coordinates, springs,
//! supports, couplings, inputs, sensors and actuators, all in SI units and the seat frame. Built by
//! `build` (a posture) or [`super::assembly`] (a vehicle with its occupant); immutable after that,
//! except through [`super::parameters::set`].

use std::path::PathBuf;

use super::actuator::Actuator;
use super::ids::InputId;
use super::parts::{
    Body, BodyPoint, Channel, Coupling, Dof, ForceTable, Input, JointSpring, Preload, Sensor,
    Support,
};
use super::urdf::JointLimit;
use crate::planar::Pose2;

/// A validated occupant model in one posture.
#[derive(Debug, Clone)]
pub struct Model {
    /// Posture name.
    pub name: String,
    /// Posture description.
    pub description: String,
    /// The posture file.
    pub posture_file: PathBuf,
    /// The URDF file.
    pub urdf_file: PathBuf,
    /// Gravitational acceleration, m/s², along −z.
    pub gravity: f64,
    /// Rigid bodies, parents before children; each tree starts with its root.
    pub bodies: Vec<Body>,
    /// Generalised coordinates: free root DoFs (per root in posture order; x, z, pitch order), then
    /// joints in URDF order, then the series elements' nodes.
    pub dofs: Vec<Dof>,
    /// The posture's coordinates (m, rad).
    pub posture: Vec<f64>,
    /// The URDF position limit of each coordinate (model order; `None` for the root's coordinates and
    /// joints without one): reported when left ([`Model::outside_limits`]), never enforced.
    pub joint_limits: Vec<Option<JointLimit>>,
    /// One spring–damper per joint coordinate.
    pub joint_springs: Vec<JointSpring>,
    /// Supports.
    pub supports: Vec<Support>,
    /// Couplings.
    pub couplings: Vec<Coupling>,
    /// Input channels.
    pub channels: Vec<Channel>,
    /// The (channel, direction) inputs, in file order.
    pub inputs: Vec<Input>,
    /// Sensors.
    pub sensors: Vec<Sensor>,
    /// Preload mode.
    pub preload: Preload,
    /// Force–deflection tables of the springs that use one.
    pub tables: Vec<ForceTable>,
    /// Every URDF link name and where its frame is: (body, pose of the link frame in the body frame).
    pub links: Vec<(String, BodyPoint, f64)>,
    /// Actuators and their controllers ([`crate::model::actuator`]).
    pub actuators: Vec<Actuator>,
    /// Joint springs (indices into `joint_springs`) whose preload statics sets instead of their stiffness:
    /// a suspension seat adjusted to its occupant's weight. Under `preload: hold` each holds its
    /// coordinate while the other springs' shares are solved, then carries the load that reaches it, so
    /// the bodies on it share their weight as on a rigid seat.
    pub adjusted_springs: Vec<usize>,
    /// An assembly's parts (which bodies are the vehicle's, where the occupant's supports went); `None`
    /// for a posture. Drawing and reporting use it; the mechanics does not.
    pub mounting: Option<Mounting>,
}

/// What an assembly adds to its merged model (docs/ride.md, "Assemblies").
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mounting {
    /// The vehicle's bodies are the first `vehicle_bodies` of [`Model::bodies`]; a suspension seat and the
    /// occupant follow.
    pub vehicle_bodies: usize,
    /// The occupant's supports, now frames fixed on a vehicle body or the seat.
    pub surfaces: Vec<MountedSurface>,
}

/// An occupant support carried by a body of the assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct MountedSurface {
    /// The support's name in the occupant posture (`seat_pan`, `backrest`, `floor`).
    pub name: String,
    /// The body that carries it.
    pub body: usize,
    /// The support frame in that body's frame (its z axis is the surface normal).
    pub frame: Pose2,
    /// The couplings whose `b` end it is (indices into [`Model::couplings`]).
    pub couplings: Vec<usize>,
}

impl Model {
    /// Total body mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Number of generalised coordinates (body coordinates and series nodes).
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// Number of body degrees of freedom (the coordinates less the series elements' massless nodes).
    pub fn body_dofs(&self) -> usize {
        self.dofs.iter().filter(|d| !d.is_node()).count()
    }

    /// Input `i`'s identifier (`seat:z`).
    pub fn input_id(&self, i: usize) -> InputId {
        let input = self.inputs[i];
        InputId::new(self.channels[input.channel].name.clone(), input.direction)
    }

    /// `channel:direction` name of input `i`, as used in FRF tables.
    pub fn input_name(&self, i: usize) -> String {
        self.input_id(i).to_string()
    }

    /// The index of input `id`, if the model has it.
    pub fn find_input(&self, id: &InputId) -> Option<usize> {
        (0..self.inputs.len()).find(|&i| {
            let input = self.inputs[i];
            input.direction == id.direction && self.channels[input.channel].name == id.channel
        })
    }

    /// Input indices for `channel:direction` names (`--input` of `frf`, `input=` in Python), each parsed
    /// as an [`InputId`]; all inputs when `names` is empty.
    pub fn input_indices(&self, names: &[String]) -> Result<Vec<usize>, InputError> {
        if names.is_empty() {
            return Ok((0..self.inputs.len()).collect());
        }
        if let Some(n) = names
            .iter()
            .enumerate()
            .find_map(|(i, n)| names[..i].contains(n).then_some(n))
        {
            return Err(InputError::Twice(n.clone()));
        }
        names
            .iter()
            .map(|n| {
                n.parse()
                    .ok()
                    .and_then(|id| self.find_input(&id))
                    .ok_or_else(|| InputError::Unknown {
                        name: n.clone(),
                        posture: self.name.clone(),
                        valid: (0..self.inputs.len())
                            .map(|i| self.input_name(i))
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect()
    }

    /// Index of a support by name.
    pub fn find_support(&self, name: &str) -> Option<usize> {
        self.supports.iter().position(|s| s.name == name)
    }
}

/// An input named twice, or not in the posture.
#[derive(Debug, Clone, thiserror::Error)]
pub enum InputError {
    /// The same input is asked for twice.
    #[error("--input {0} is given twice\n  hint: name each input once")]
    Twice(String),
    /// No input of the posture has this name.
    #[error("input `{name}` is not in posture `{posture}`\n  hint: its inputs are {valid}")]
    Unknown {
        /// The name given.
        name: String,
        /// The posture's name.
        posture: String,
        /// Its inputs, comma-separated.
        valid: String,
    },
}
