//! The concrete systems: Brockett, the rigid body, the kinematic car, the
//! chained form, the unicycle and the Riccati equation.

mod brockett;
mod car;
mod chained;
mod riccati;
mod rigid_body;
mod spec;
mod unicycle;

pub use brockett::Brockett;
pub use car::{CarGeometry, KinematicCar, chained_coordinates, new_input_fields};
pub use chained::Chained;
pub use riccati::Riccati;
#[cfg(test)]
pub(crate) use riccati::{constant_segments, locate_constant};
pub use rigid_body::RigidBody;
pub use spec::SpecSystem;
pub use unicycle::{Unicycle, UnicycleAction};
