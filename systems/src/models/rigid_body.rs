//! The planar rigid body with two oscillators (Section 4.1 of the paper).

use std::sync::LazyLock;

use crate::domain::Domain;
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, RhsError};

static DOMAIN: LazyLock<Domain> =
    LazyLock::new(|| Domain::new("R^2 x S^1 (theta wrapped to (-pi, pi])").periodic(2));

/// The planar rigid body with two oscillators.
///
/// State `(x1, x2, theta)` in `R^2 x S^1`, controls `b1, b2`:
/// `x1' = b1, x2' = b2, theta' = x1^2 b2 - x2^2 b1` (syst_plan_rb_two_oscil).
/// The input fields (vf_1st_real_pl_rb_2osc) close on `g_4`; the exact
/// solution is the paper's general solution `Phi(-v(t), x0)` with the
/// Wei–Norman `v` of (sist_vs_rb_two_oscil). The angle is wrapped to
/// `(-pi, pi]` on output, for both methods alike.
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
    lie: LieSystem,
}

impl Default for RigidBody {
    fn default() -> Self {
        RigidBody::new()
    }
}

impl RigidBody {
    /// The system, its closure and exact solution derived.
    pub fn new() -> RigidBody {
        RigidBody {
            lie: LieSystem::new(
                &["x1", "x2", "theta"],
                &[&["1", "0", "-x2^2"], &["0", "1", "x1^2"]],
            )
            .expect("the rigid body fields close on g4"),
        }
    }

    /// The Lie system.
    pub fn lie_system(&self) -> &LieSystem {
        &self.lie
    }
}

impl ControlSystem for RigidBody {
    fn name(&self) -> &str {
        "rigid-body"
    }
    fn state_names(&self) -> &[&str] {
        self.lie.state_names()
    }
    fn input_names(&self) -> &[&str] {
        &["b1", "b2"]
    }
    fn domain(&self) -> &Domain {
        &DOMAIN
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0];
        dx[1] = u[1];
        dx[2] = x[0] * x[0] * u[1] - x[1] * x[1] * u[0];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::LieSystem(&self.lie)
    }
}
