//! The error type of `lie-reduction`.

use lie_ode::OdeError;

use crate::integrators::IntegratorError;
use crate::sequence::QuadratureObstacle;

/// Errors of `lie-reduction`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReductionError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// An error of the group layer (its interruption is
    /// [`ReductionError::Interrupted`]).
    #[error(transparent)]
    Group(lie_groups::GroupError),
    /// An error of the homogeneous-space layer (its interruption is
    /// [`ReductionError::Interrupted`]).
    #[error(transparent)]
    Homogeneous(lie_homogeneous::HomogeneousError),
    /// The work was stopped through its [`lie_core::Progress`] handle's
    /// cancel flag (Ctrl-C in the command line); nothing partial is
    /// returned.
    #[error("interrupted")]
    Interrupted(#[from] lie_core::Interrupted),
    /// An error of the ODE integrator ([`lie_ode`]).
    #[error("numeric integration failed: {0}")]
    Ode(#[from] OdeError),
    /// A Lie-group integrator failed (other than by its controls, which are
    /// [`ReductionError::Controls`]).
    #[error("numeric integration failed: {0}")]
    GroupIntegrator(#[source] IntegratorError),
    /// The numeric solution needed more chart pieces than allowed.
    #[error("numeric integration failed: more than {max_pieces} re-centrings before t = {t_end}")]
    TooManyRecentrings {
        /// The limit ([`crate::NumericOptions::max_pieces`]).
        max_pieces: usize,
        /// The final time asked for.
        t_end: f64,
    },
    /// An order or input list that is not valid.
    #[error("{what} [{given}] is not valid for the basis ({basis}): {reason}")]
    BadList {
        /// `order` or `inputs`.
        what: String,
        /// As given.
        given: String,
        /// The basis.
        basis: String,
        /// What is wrong.
        reason: String,
    },
    /// The Wei–Norman system in this order is not polynomial.
    #[error(
        "the Wei-Norman system of {algebra} in the order [{order}] is not polynomial{hint}; the numeric right-hand side v' = M(v)^-1 b is available for any algebra"
    )]
    NotPolynomial {
        /// The algebra.
        algebra: String,
        /// The order.
        order: String,
        /// A suggestion (an order that works), possibly empty.
        hint: String,
    },
    /// The system cannot be integrated by quadratures in this order.
    #[error(
        "the Wei-Norman system in the order [{order}] is not integrable by quadratures (v{var}' depends on v{depends}, which is not determined before it){hint}"
    )]
    NotByQuadratures {
        /// The order.
        order: String,
        /// 1-based variable.
        var: usize,
        /// 1-based variable it depends on.
        depends: usize,
        /// Why `v{var}'` is blocked.
        reason: QuadratureObstacle,
        /// A suggestion.
        hint: String,
    },
    /// A quadrature whose integrand leaves the exponential polynomials.
    #[error(
        "v{var}: {detail}; the quadrature has no elementary closed form (integrate numerically with integrate_numeric)"
    )]
    NotElementary {
        /// 1-based variable.
        var: usize,
        /// What is wrong.
        detail: String,
    },
    /// Controls that do not fit.
    #[error("controls, segment {segment}: {detail}")]
    Controls {
        /// 1-based segment (0 for the whole document).
        segment: usize,
        /// What is wrong.
        detail: String,
    },
    /// The second-kind chart becomes singular.
    #[error(
        "the Wei-Norman chart becomes singular at t = {t} (det M(v) = {det:.3e}); enable re-centring to continue past it"
    )]
    ChartSingularity {
        /// The time.
        t: f64,
        /// `det M(v)` there.
        det: f64,
    },
    /// A vector of the wrong length.
    #[error("expected {what} of length {expected}, got {got}")]
    Dimension {
        /// What.
        what: String,
        /// Expected.
        expected: usize,
        /// Got.
        got: usize,
    },
    /// Work whose estimate (terms of the exact polynomials, before they are
    /// built) exceeds a documented limit.
    #[error("{what}: an estimated {requested} terms exceed the limit of {limit}; {instead}")]
    WorkLimit {
        /// What would be derived.
        what: String,
        /// The estimated number of terms.
        requested: u64,
        /// The limit.
        limit: u64,
        /// What to do instead.
        instead: &'static str,
    },
    /// The reduced equation left the subalgebra (a bug or an invalid section).
    #[error("the reduced equation is not in the subalgebra h: component {component} is {value}")]
    NotInSubalgebra {
        /// The basis element outside h.
        component: String,
        /// Its coefficient.
        value: String,
    },
}

impl From<lie_groups::GroupError> for ReductionError {
    /// The group layer's error, its interruption as this one's.
    fn from(e: lie_groups::GroupError) -> Self {
        match e {
            lie_groups::GroupError::Interrupted(i) => ReductionError::Interrupted(i),
            other => ReductionError::Group(other),
        }
    }
}

impl From<lie_homogeneous::HomogeneousError> for ReductionError {
    /// The homogeneous-space layer's error, its interruption as this one's.
    fn from(e: lie_homogeneous::HomogeneousError) -> Self {
        match e {
            lie_homogeneous::HomogeneousError::Interrupted(i) => ReductionError::Interrupted(i),
            other => ReductionError::Homogeneous(other),
        }
    }
}
