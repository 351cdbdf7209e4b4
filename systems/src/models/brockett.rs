//! The Brockett nonholonomic integrator.

use std::sync::LazyLock;

use super::{SpecSystem, built_in};
use crate::domain::Domain;
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, RhsError};

/// The spec of the built-in `brockett` (`examples/systems/brockett.toml`).
pub(crate) const SPEC: &str = include_str!("../../../examples/systems/brockett.toml");

static SYSTEM: LazyLock<SpecSystem> = LazyLock::new(|| {
    built_in(SPEC, "brockett.toml", &[]).expect("the built-in Brockett spec is valid")
});

/// The Brockett integrator.
///
/// `x' = u1, y' = u2, z' = x u2 - y u1`: the input fields `X_1 = d_x - y
/// d_z`, `X_2 = d_y + x d_z` close on the Heisenberg algebra with `[X_1,
/// X_2] = 2 d_z`. The paper (Section 4.1) shows that the rigid body's
/// system on `G_4/H` is of this type, by `x = -y1, y = -y2, z = -2 y3`.
///
/// The system is its spec, `examples/systems/brockett.toml` (embedded):
/// names, fields, domain and the Lie system come from it.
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
    spec: &'static SpecSystem,
}

impl Default for Brockett {
    fn default() -> Self {
        Brockett::new()
    }
}

impl Brockett {
    /// The system of its spec, its closure and exact solution derived
    /// (once).
    pub fn new() -> Brockett {
        Brockett { spec: &SYSTEM }
    }

    /// The Lie system.
    pub fn lie_system(&self) -> &LieSystem {
        self.spec
            .exact()
            .lie_system()
            .expect("the Brockett fields close on h(3)")
    }
}

impl ControlSystem for Brockett {
    fn name(&self) -> &str {
        self.spec.name()
    }
    fn state_names(&self) -> &[&str] {
        self.spec.state_names()
    }
    fn input_names(&self) -> &[&str] {
        self.spec.input_names()
    }
    fn domain(&self) -> &Domain {
        self.spec.domain()
    }
    /// The fields of the spec written out (the direct integrator's hot
    /// path; a property test checks it against the spec's fields).
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0];
        dx[1] = u[1];
        dx[2] = x[0] * u[1] - x[1] * u[0];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        self.spec.exact()
    }
    fn no_exact_reason(&self) -> Option<&str> {
        self.spec.no_exact_reason()
    }
}
