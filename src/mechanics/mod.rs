//! Mechanics of the planar tree: kinematics, the equations of motion (as an exactly differentiable
//! residual), spring preloads and static equilibrium.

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

pub use crate::model::kinematics::Coordinates;
pub use error::MechanicsError;
pub use evaluation::{CouplingState, Ends, Evaluation, ForceElement, InputMotion};
pub use forces::{ContactLaw, Placement, SpringSlot, SpringTerm};
pub use load::PostureError;
pub use system::{ResolvedCoupling, ResolvedEnd, System};
pub use tangent::Tangent;
