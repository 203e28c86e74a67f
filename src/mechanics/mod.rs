//! The equations of motion as one residual generic over the scalar (`forces.rs`), with the spring laws beside
//! it (`spring_law.rs`) and the other force elements behind one interface (`evaluation.rs`: `ForceElement`;
//! the actuators' law in `actuator_law.rs`), the exact tangent by dual numbers (`dual.rs`, `tangent.rs`), the
//! static equilibrium and its preload distribution (`equilibrium.rs`), energy (`energy.rs`). `System`
//! (`system.rs`) is a model with its equilibrium: the state every analysis starts from.
//!
//! The tree's geometry (forward kinematics) is the model's, in [`crate::model::kinematics`]; this room
//! adds forces, motion and equilibrium.

pub mod actuator_law;
pub mod dual;
pub mod energy;
pub mod equilibrium;
pub mod error;
pub mod evaluation;
pub mod forces;
pub mod load;
pub mod spring_law;
pub mod system;
pub mod tangent;
pub mod wrenches;

pub use crate::model::kinematics::Coordinates;
pub use error::MechanicsError;
pub use evaluation::{CouplingState, Ends, Evaluation, ForceElement, InputMotion};
pub use forces::{ContactLaw, Placement, SpringSlot, SpringTerm};
pub use load::PostureError;
pub use system::{ResolvedCoupling, ResolvedEnd, System};
pub use tangent::Tangent;
