//! Formats and their validated form. The posture YAML (`posture.rs`, including the actuators' syntax) and the
//! URDF (`urdf.rs`) are read, every cross-reference and number is checked with the file and line of its error
//! (`build/`, `assembly.rs`, `actuators.rs`), and the result is an immutable `Model` (`definition.rs`, its
//! parts in `parts.rs`, its actuators in `actuator.rs`). The model's own geometry lives here too: forward
//! kinematics of the tree at a posture (`kinematics.rs`), which placing an assembly's parts needs. Typed
//! identifiers (`ids.rs`: `InputId` such as `seat:z`, `QuantityId` such as `T_head_z`) are parsed once at the
//! edge. A model changes only through `parameters::set`.
//!
//! Formats: URDF + posture YAML → a validated, immutable [`Model`].
//!
//! A `Model` is what the files say, checked: the merged rigid bodies of the tree, the generalised
//! coordinates, springs, supports, couplings, inputs and sensors, all in SI units and the seat frame.
//! It knows nothing of equilibrium or dynamics (that is [`crate::mechanics`]).

pub mod actuator;
mod actuators;
pub mod assembly;
pub mod csv_rows;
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
    ForceTable, Friction, Input, JointSpring, Preload, RootCoordinate, Sensor, Series, Spring,
    Support,
};
pub use urdf::{Geometry, JointLimit, Visual};

/// Planar poses are defined with the pitch rotation in [`crate::planar`]; the model stores them.
pub use crate::planar::Pose2;
