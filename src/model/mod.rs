//! Formats: URDF + posture YAML → a validated, immutable [`Model`].
//!
//! A `Model` is what the files say, checked: the merged rigid bodies of the tree, the generalised
//! coordinates, springs, supports, couplings, inputs and sensors, all in SI units and the seat frame.
//! It knows nothing of equilibrium or dynamics (that is [`crate::mechanics`]).

pub mod actuator;
mod actuators;
pub mod assembly;
pub mod definition;
pub mod error;
pub mod ids;
pub mod input;
pub mod input_file;
pub mod kinematics;
pub mod limits;
pub mod parameters;
pub mod parts;
pub mod posture;
pub mod urdf;
pub mod yaml_index;

mod build;
mod load;

pub use definition::{InputError, Model, MountedSurface, Mounting};
pub use error::{LoadError, Location};
pub use ids::{Family, IdError, InputId, QuantityId};
pub use input_file::{read_input, MAX_INPUT_BYTES};
pub use limits::OutsideLimit;
pub use parts::{
    Attachment, Body, BodyPoint, Channel, Coupling, CouplingEnd, Direction, Dof, DofKind,
    ForceTable, Input, JointSpring, Preload, RootCoordinate, Sensor, Series, Spring, Support,
};
pub use urdf::{Geometry, JointLimit, Visual};

/// Planar poses are defined with the pitch rotation in [`crate::planar`]; the model stores them.
pub use crate::planar::Pose2;
