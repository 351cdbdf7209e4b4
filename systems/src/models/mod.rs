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

use lie_core::{Rational, Spec};

use crate::error::SystemError;

/// The system of a built-in spec `text` (embedded from
/// `examples/systems/`, named `file` in its errors) with the parameter
/// values `params`.
pub(crate) fn built_in(
    text: &str,
    file: &str,
    params: &[(String, Rational)],
) -> Result<SpecSystem, SystemError> {
    SpecSystem::new(&Spec::parse(text, file)?, params)
}
