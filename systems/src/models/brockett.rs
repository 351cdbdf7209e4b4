//! The Brockett nonholonomic integrator.

use std::sync::LazyLock;

use crate::domain::Domain;
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, RhsError};

static DOMAIN: LazyLock<Domain> = LazyLock::new(|| Domain::new("R^3"));

/// The Brockett integrator.
///
/// `x' = u1, y' = u2, z' = x u2 - y u1`: the input fields `X_1 = d_x - y
/// d_z`, `X_2 = d_y + x d_z` close on the Heisenberg algebra with `[X_1,
/// X_2] = 2 d_z`. The paper (Section 4.1) shows that the rigid body's
/// system on `G_4/H` is of this type, by `x = -y1, y = -y2, z = -2 y3`.
///
/// # Examples
///
/// ```
/// use lie_systems::{Brockett, ControlSystem};
///
/// let b = Brockett::new();
/// assert_eq!(b.lie_system().algebra().step(), Some(2));
/// let mut dx = [0.0; 3];
/// b.rhs(&[1.0, 2.0, 0.0], &[0.5, -1.0], &mut dx).unwrap();
/// assert_eq!(dx, [0.5, -1.0, 1.0 * -1.0 - 2.0 * 0.5]);
/// ```
#[derive(Clone, Debug)]
pub struct Brockett {
    lie: LieSystem,
}

impl Default for Brockett {
    fn default() -> Self {
        Brockett::new()
    }
}

impl Brockett {
    /// The system, its closure and exact solution derived.
    pub fn new() -> Brockett {
        Brockett {
            lie: LieSystem::new(&["x", "y", "z"], &[&["1", "0", "-y"], &["0", "1", "x"]])
                .expect("the Brockett fields close on h(3)"),
        }
    }

    /// The Lie system.
    pub fn lie_system(&self) -> &LieSystem {
        &self.lie
    }
}

impl ControlSystem for Brockett {
    fn name(&self) -> &str {
        "brockett"
    }
    fn state_names(&self) -> &[&str] {
        self.lie.state_names()
    }
    fn input_names(&self) -> &[&str] {
        &["u1", "u2"]
    }
    fn domain(&self) -> &Domain {
        &DOMAIN
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0];
        dx[1] = u[1];
        dx[2] = x[0] * u[1] - x[1] * u[0];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::LieSystem(&self.lie)
    }
}
