//! The [`ControlSystem`] abstraction.

use crate::Controls;
use crate::domain::{Domain, DomainViolation};
use crate::error::SystemError;
use crate::lie_system::LieSystem;
use crate::models::CarGeometry;

/// A feedback transformation with a change of coordinates that turns a
/// system into a Lie system (the car into the chained form).
pub trait Feedback: Send + Sync {
    /// The Lie system in the new coordinates.
    fn lie_system(&self) -> &LieSystem;
    /// The new coordinates of a physical state.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] outside the domain of the change.
    fn to_new(&self, x: &[f64]) -> Result<Vec<f64>, SystemError>;
    /// The physical state of new coordinates (the inverse change).
    ///
    /// # Errors
    ///
    /// [`SystemError::InverseFailed`] when the inverse is computed (not
    /// given in closed form) and does not converge at `z`.
    #[allow(clippy::wrong_self_convention)] // "from the new coordinates", not a constructor
    fn from_new(&self, z: &[f64]) -> Result<Vec<f64>, SystemError>;
    /// The physical inputs `c = F(x) b` for new inputs `b` at state `x`.
    fn physical_inputs(&self, x: &[f64], b: &[f64]) -> Vec<f64>;
    /// The domain on which the change and the feedback are valid.
    fn domain(&self) -> &Domain;
}

/// A closed-form steering method: controls from `x0` to `x1`, with every
/// `|input|` at most the bound if one is given.
pub type ClosedFormSteering = fn(&[f64], &[f64], Option<f64>) -> Result<Controls, SystemError>;

/// An exact solution in closed form, not through a [`LieSystem`] (the
/// unicycle's arcs, the Riccati equation's Möbius maps).
pub trait ClosedForm: Send + Sync {
    /// The exact states at `times` from `x0` under `controls`.
    ///
    /// # Errors
    ///
    /// [`SystemError::NoExact`] when there is none for these controls,
    /// [`SystemError::Controls`] for controls of the wrong arity.
    fn states(
        &self,
        x0: &[f64],
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError>;
    /// A closed-form steering method, if there is one.
    fn steering(&self) -> Option<ClosedFormSteering> {
        None
    }
}

/// What a system knows about its exact solution (see [`ControlSystem`]).
#[derive(Clone, Copy)]
pub enum Exact<'a> {
    /// A Lie system in its own coordinates.
    LieSystem(&'a LieSystem),
    /// A feedback and a change of coordinates to a Lie system.
    Feedback(&'a dyn Feedback),
    /// A closed-form solution of its own.
    ClosedForm(&'a dyn ClosedForm),
    /// No exact solution: direct integration only.
    None,
}

impl<'a> Exact<'a> {
    /// The Lie system, when the system is one in its own coordinates.
    pub fn lie_system(self) -> Option<&'a LieSystem> {
        match self {
            Exact::LieSystem(ls) => Some(ls),
            _ => None,
        }
    }

    /// The feedback to a Lie system, if there is one.
    pub fn feedback(self) -> Option<&'a dyn Feedback> {
        match self {
            Exact::Feedback(f) => Some(f),
            _ => None,
        }
    }

    /// The closed form, if there is one.
    pub fn closed_form(self) -> Option<&'a dyn ClosedForm> {
        match self {
            Exact::ClosedForm(c) => Some(c),
            _ => None,
        }
    }
}

/// Why the right-hand side `f(x, u)` of a system is not defined.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RhsError {
    /// The state is outside the domain.
    #[error(transparent)]
    Domain(#[from] DomainViolation),
    /// An input value is not finite.
    #[error("the control {name} = {value} is not finite")]
    Input {
        /// The input's name.
        name: String,
        /// Its value.
        value: f64,
    },
}

/// A control system.
///
/// A control system has named states with a [`Domain`], named inputs, and
/// its original equations `x' = f(x, u)` ([`ControlSystem::rhs`]). What it
/// knows about its exact solution is one capability, [`Exact`]:
///
/// - [`Exact::LieSystem`]: it is a Lie system `x' = sum_a u_a X_a(x)` in its
///   own coordinates (the Brockett integrator, the rigid body, the chained
///   form), solved by Wei–Norman and the action, `x(t) = Phi(-v(t), x0)`;
/// - [`Exact::Feedback`]: a feedback `c = F(x) b` and a change of
///   coordinates `z = psi(x)` turn it into a Lie system (the kinematic car
///   into the chained form), [`Feedback`];
/// - [`Exact::ClosedForm`]: its own closed-form solution, and possibly
///   closed-form steering (the unicycle's arcs, the Riccati equation's
///   Möbius maps), [`ClosedForm`];
/// - [`Exact::None`]: only the direct integration of `rhs`.
///
/// A system known only at run time (fields and a domain) fits the same
/// shape: its names are slices, its domain a value, its capability an
/// `Exact::LieSystem`.
pub trait ControlSystem: Send + Sync {
    /// The name (as on the command line).
    fn name(&self) -> &str;
    /// The state coordinate names.
    fn state_names(&self) -> &[&str];
    /// The (physical) input names.
    fn input_names(&self) -> &[&str];
    /// The domain: periodic coordinates, open intervals, check, normalise,
    /// and its description in words.
    fn domain(&self) -> &Domain;
    /// The original equations `x' = f(x, u)`.
    ///
    /// # Errors
    ///
    /// [`RhsError`] when `x` is outside the domain or an input is not
    /// finite.
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError>;
    /// What the system knows about its exact solution.
    fn exact(&self) -> Exact<'_> {
        Exact::None
    }
    /// Why the system has no exact solution through a Lie system (its
    /// fields do not close within the limit, close on an algebra that is
    /// not nilpotent, or are not polynomial, and it has no `lie_form`),
    /// when it knows; `None` otherwise.
    fn no_exact_reason(&self) -> Option<&str> {
        None
    }
    /// Whether the system's own inputs are the inputs of its chained form
    /// (the chained form itself), so that controls given as chained inputs
    /// need no conversion.
    fn inputs_are_chained(&self) -> bool {
        false
    }
    /// The planar footprint of a car-like system, whose states start with
    /// the pose `(x, y, theta)` (drawn by [`crate::plot_car_path`]).
    fn footprint(&self) -> Option<CarGeometry> {
        None
    }
}
