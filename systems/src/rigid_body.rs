//! The planar rigid body with two oscillators (Section 4.1 of the paper).
//!
//! State `(x1, x2, theta)` in `R^2 x S^1`, controls `b1, b2`:
//! `x1' = b1, x2' = b2, theta' = x1^2 b2 - x2^2 b1` (syst_plan_rb_two_oscil).
//! The input fields (vf_1st_real_pl_rb_2osc) close on `g_4`; the exact
//! solution is the paper's general solution `Phi(-v(t), x0)` with the
//! Wei–Norman `v` of (sist_vs_rb_two_oscil). The angle is wrapped to
//! `(-pi, pi]` on output, for both methods alike.
//!
//! # Examples
//!
//! ```
//! use lie_systems::{ControlSystem, RigidBody};
//! use lie_core::catalogue;
//!
//! let rb = RigidBody::new();
//! let closure = rb.lie_system().unwrap().algebra();
//! // The closure is g4 with X_i <-> a_i.
//! let g4 = catalogue::rigid_body();
//! assert_eq!(closure.nonzero_brackets(), g4.nonzero_brackets());
//! let mut x = [0.0, 0.0, 4.0];
//! rb.normalize(&mut x);
//! assert!((x[2] - (4.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
//! ```

use std::f64::consts::PI;

use crate::lie_system::LieSystem;
use crate::system::ControlSystem;

/// The planar rigid body with two oscillators (see the module docs).
#[derive(Clone, Debug)]
pub struct RigidBody {
    lie: LieSystem,
}

impl Default for RigidBody {
    fn default() -> Self {
        RigidBody::new()
    }
}

/// Wraps an angle to `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    }
    w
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
}

impl ControlSystem for RigidBody {
    fn name(&self) -> String {
        "rigid-body".into()
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x1".into(), "x2".into(), "theta".into()]
    }
    fn input_names(&self) -> Vec<String> {
        vec!["b1".into(), "b2".into()]
    }
    fn domain(&self) -> String {
        "R^2 x S^1 (theta wrapped to (-pi, pi])".into()
    }
    fn check_state(&self, _x: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), String> {
        dx[0] = u[0];
        dx[1] = u[1];
        dx[2] = x[0] * x[0] * u[1] - x[1] * x[1] * u[0];
        Ok(())
    }
    fn periodic_coordinates(&self) -> Vec<usize> {
        vec![2]
    }
    fn normalize(&self, x: &mut [f64]) {
        x[2] = wrap_angle(x[2]);
    }
    fn lie_system(&self) -> Option<&LieSystem> {
        Some(&self.lie)
    }
}
