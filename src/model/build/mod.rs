//! Building a [`crate::model::Model`] from a posture file and its URDF, by what is built: the posture
//! context (located errors, checked numbers), spring laws, the file's schema, the body tree, the
//! connections to the world (channels, supports, couplings, sensors), and the entry that puts them
//! together with the actuators.

mod connections;
mod context;
mod entry;
mod located;
mod schema;
mod springs;
mod tree;

pub(super) use entry::build;
pub(super) use located::{key_error, yaml_error};
