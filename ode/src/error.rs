//! The error type of `lie-ode`.

/// Errors of the integrators. Those raised during the integration name the
/// time where they happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// A component of the initial state is NaN or infinite.
    #[error("component {index} of the initial state is not finite ({value})")]
    NonFiniteInitialState {
        /// Index of the component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The initial or final time is NaN or infinite.
    #[error("the time interval [{t0}, {t1}] is not finite")]
    NonFiniteInterval {
        /// Initial time.
        t0: f64,
        /// Final time.
        t1: f64,
    },
    /// A tolerance or controller option is invalid (non-finite, negative,
    /// out of range).
    #[error("invalid option {name} = {value}: it must be {requirement}")]
    InvalidOption {
        /// Name of the option (`rtol`, `atol`, `h0`, `h_max`, `safety`,
        /// `fac_min`, `fac_max`, `steps`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The step size became negligible relative to the time (typically
    /// near a finite-time blow-up or a singularity of the equation).
    #[error("step size underflow at t = {t} (h = {h:e})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The last step size tried.
        h: f64,
    },
    /// More than [`Options::max_steps`](crate::Options::max_steps) steps were attempted.
    #[error("too many steps: {max_steps} steps attempted, reached t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// The right-hand side returned a NaN or an infinite component. In the
    /// adaptive integrators a non-finite stage first makes the step be
    /// rejected and retried with a smaller step; this error is reported at
    /// the initial point, or when the step size underflows while avoiding
    /// such a point.
    #[error("the derivative is not finite at t = {t} (component {index})")]
    NonFiniteDerivative {
        /// Time of the evaluation.
        t: f64,
        /// First non-finite component.
        index: usize,
    },
    /// The right-hand side refused the point.
    #[error("the right-hand side failed at t = {t}: {message}")]
    Rhs {
        /// Time of the evaluation.
        t: f64,
        /// The message of the right-hand side.
        message: String,
    },
}
