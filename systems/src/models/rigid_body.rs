//! The planar rigid body with two oscillators (Section 4.1 of the paper).

use std::sync::LazyLock;

use super::{SpecSystem, built_in};
use crate::domain::Domain;
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, RhsError};

/// The spec of the built-in `rigid-body` (`examples/systems/rigid-body.toml`).
pub(crate) const SPEC: &str = include_str!("../../../examples/systems/rigid-body.toml");

static SYSTEM: LazyLock<SpecSystem> = LazyLock::new(|| {
    built_in(SPEC, "rigid-body.toml", &[]).expect("the built-in rigid body spec is valid")
});

/// The planar rigid body with two oscillators.
///
/// State `(x1, x2, theta)` in `R^2 x S^1`, controls `b1, b2`:
/// `x1' = b1, x2' = b2, theta' = x1^2 b2 - x2^2 b1` (syst_plan_rb_two_oscil).
/// The input fields (vf_1st_real_pl_rb_2osc) close on `g_4`; the exact
/// solution is the paper's general solution `Phi(-v(t), x0)` with the
/// Wei–Norman `v` of (sist_vs_rb_two_oscil). The angle is wrapped to
/// `(-pi, pi]` on output, for both methods alike.
///
/// The system is its spec, `examples/systems/rigid-body.toml` (embedded):
/// names, fields, the periodic angle and the Lie system come from it.
///
/// # Examples
///
/// ```
/// use lie_systems::{ControlSystem, RigidBody};
/// use lie_core::catalogue;
///
/// let rb = RigidBody::new();
/// let closure = rb.lie_system().algebra();
/// // The closure is g4 with X_i <-> a_i.
/// let g4 = catalogue::rigid_body();
/// assert_eq!(closure.nonzero_brackets(), g4.nonzero_brackets());
/// let mut x = [0.0, 0.0, 4.0];
/// rb.domain().normalise(&mut x);
/// assert!((x[2] - (4.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct RigidBody {
    spec: &'static SpecSystem,
}

impl Default for RigidBody {
    fn default() -> Self {
        RigidBody::new()
    }
}

impl RigidBody {
    /// The system of its spec, its closure and exact solution derived
    /// (once).
    pub fn new() -> RigidBody {
        RigidBody { spec: &SYSTEM }
    }

    /// The Lie system.
    pub fn lie_system(&self) -> &LieSystem {
        self.spec
            .exact()
            .lie_system()
            .expect("the rigid body fields close on g4")
    }
}

impl ControlSystem for RigidBody {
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
        dx[2] = x[0] * x[0] * u[1] - x[1] * x[1] * u[0];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        self.spec.exact()
    }
    fn no_exact_reason(&self) -> Option<&str> {
        self.spec.no_exact_reason()
    }
}
