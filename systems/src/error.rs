//! The error type of `lie-systems`.

/// Errors of `lie-systems`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// An error of the group layer.
    #[error(transparent)]
    Group(#[from] lie_groups::GroupError),
    /// An error of the homogeneous-space layer.
    #[error(transparent)]
    Homogeneous(#[from] lie_homogeneous::HomogeneousError),
    /// An error of the reduction layer.
    #[error(transparent)]
    Reduction(#[from] lie_reduction::ReductionError),
    /// A controls document or value that is not valid.
    #[error(transparent)]
    Controls(#[from] lie_reduction::ControlsError),
    /// The work was stopped through its [`lie_core::Progress`] handle's
    /// cancel flag (Ctrl-C in the command line); nothing partial is
    /// returned.
    #[error("interrupted")]
    Interrupted(#[from] lie_core::Interrupted),
    /// A state outside the domain of the system.
    #[error("the {what} {state:?} is outside the domain: {constraint}")]
    Domain {
        /// `initial state`, `goal`, ...
        what: String,
        /// The state.
        state: Vec<f64>,
        /// The violated constraint, e.g. `|theta| < pi/2`.
        constraint: String,
    },
    /// A trajectory that leaves the domain.
    #[error("the trajectory leaves the domain at t = {t}: {constraint}")]
    LeftDomain {
        /// The time.
        t: f64,
        /// The violated constraint.
        constraint: String,
    },
    /// A vector of the wrong length.
    #[error("expected {what} of length {expected}, got {found}")]
    Dimension {
        /// What.
        what: String,
        /// Expected.
        expected: usize,
        /// Found.
        found: usize,
    },
    /// A system name that is not known.
    #[error(
        "unknown system '{name}' (known: brockett, rigid-body, kinematic-car, chained:N, unicycle, riccati)"
    )]
    UnknownSystem {
        /// The name given.
        name: String,
    },
    /// A parameter out of its range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// Chained inputs given to a system without a chained form.
    #[error("{system} has no chained form; give physical inputs")]
    NoChainedForm {
        /// The system's name.
        system: String,
    },
    /// No exact solution for these controls.
    #[error(transparent)]
    NoExact(#[from] NoExact),
    /// No exact steering method for the system.
    #[error("exact steering is not available for {system}: {reason}")]
    NoSteering {
        /// The system's name.
        system: String,
        /// Why: its fields do not close within the limit, close on an
        /// algebra that is not nilpotent, or are not polynomial, with no
        /// `lie_form`; or its closed form has no steering method.
        reason: String,
    },
    /// The chained steering method applied to a system of the wrong shape.
    #[error("the chained steering method needs two inputs and at least three states")]
    NotChained {
        /// The number of inputs.
        inputs: usize,
        /// The number of states.
        states: usize,
    },
    /// Newton's method on the endpoint map did not converge.
    #[error(
        "steering did not converge (best endpoint error {error:.3e} after {iterations} Newton iterations)"
    )]
    SteeringFailed {
        /// The best endpoint error reached.
        error: f64,
        /// Newton iterations used.
        iterations: usize,
    },
    /// A steering result that cannot be trusted: its endpoint, recomputed
    /// from the controls as returned, misses the goal or leaves the domain.
    #[error("steering failed: {cause} (endpoint error {error:.3e}, tolerance {tolerance:.1e})")]
    SteeringInexact {
        /// The endpoint error of the controls as returned (NaN if not
        /// computable).
        error: f64,
        /// The tolerance it was held to.
        tolerance: f64,
        /// Why, and what to do instead.
        cause: String,
    },
    /// The change of coordinates of a feedback could not be inverted: the
    /// Newton iteration from the nearest known state did not converge.
    #[error(
        "the change of coordinates cannot be inverted at z = {z:?}{}: Newton's method from the nearest known state did not converge; give the lie_form an `inverse` entry, or use --method direct",
        t.map(|t| format!(" (t = {t})")).unwrap_or_default()
    )]
    InverseFailed {
        /// The new coordinates.
        z: Vec<f64>,
        /// The time of the simulation where it happened, if any.
        t: Option<f64>,
    },
    /// A value that overflowed to infinity or NaN during a computation.
    #[error(
        "the {what} is not finite at t = {t} (segment {segment}): the values overflow f64; use smaller controls or a shorter duration"
    )]
    NonFinite {
        /// What overflowed (`state`, `control`, ...).
        what: &'static str,
        /// The time of the first non-finite value.
        t: f64,
        /// Its 1-based segment.
        segment: usize,
    },
    /// A request whose work or memory exceeds a documented limit, caught
    /// before the work starts.
    #[error("{what}: {requested} exceeds the limit of {limit}; {instead}")]
    Limit {
        /// The limited quantity.
        what: &'static str,
        /// The value asked for (or the estimate of the work it needs).
        requested: u64,
        /// The limit.
        limit: u64,
        /// What to do instead.
        instead: &'static str,
    },
    /// An error of the reduction layer on one segment of the controls.
    #[error("segment {segment}: {source}")]
    InSegment {
        /// 1-based segment.
        segment: usize,
        /// The error.
        source: lie_reduction::ReductionError,
    },
    /// A thread pool could not be built.
    #[error("cannot build a thread pool: {0}")]
    ThreadPool(String),
    /// The direct integration failed.
    #[error("direct integration failed: {0}")]
    Integration(#[source] lie_ode::OdeError),
    /// Minimum-energy steering needs a nilpotent Lie system.
    #[error(
        "{system} is not a nilpotent Lie system in its own or in chained coordinates: minimum-energy steering is not available"
    )]
    NoOptimal {
        /// The system's name.
        system: String,
    },
    /// No start of the shooting on the initial costate converged.
    #[error(
        "minimum-energy steering did not converge ({starts} starts, best endpoint error {error:.3e})"
    )]
    OptimalFailed {
        /// The best endpoint error of a converged start (infinite if none).
        error: f64,
        /// Shootings tried: every start and every continuation from a
        /// solved lift, over all lifts and both rounds, and the
        /// continuation from the start itself.
        starts: usize,
    },
    /// The shooting of minimum-energy steering spent its work budget
    /// ([`OptimalOptions::max_work`](crate::OptimalOptions::max_work) flow
    /// integrations) before a start converged.
    #[error(
        "minimum-energy steering spent its work budget ({work} of {limit} flow integrations); raise max_work or shorten the horizon"
    )]
    OptimalBudget {
        /// The flow integrations spent.
        work: usize,
        /// The budget.
        limit: usize,
    },
    /// A plot could not be written.
    #[error("cannot write the plot: {0}")]
    Plot(String),
}

/// A parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// `chained:N` with `N` not an integer.
    #[error("'{0}': N must be an integer")]
    ChainedNotInteger(String),
    /// `chained:N` with `N` outside `3..=24`.
    #[error("chained:N needs 3 <= N <= 24 (got N = {0})")]
    ChainedDimension(usize),
    /// A wheelbase that is not positive and finite.
    #[error("the wheelbase must be positive and finite (got {0})")]
    Wheelbase(f64),
    /// An input bound that is not positive and finite.
    #[error("the input bound must be positive and finite (got {0})")]
    InputBound(f64),
    /// A tolerance of the direct method that is not positive and finite.
    #[error("--{name} must be positive (got {value})")]
    Tolerance {
        /// `rtol` or `atol`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A superposition formula with other than 1, 2 or 3 particular
    /// solutions.
    #[error("the superposition formulas take 1, 2 or 3 particular solutions, not {0}")]
    ParticularSolutions(usize),
    /// Options of a Riccati reduction out of range.
    #[error(
        "invalid reduction options {0:?}: max_step must be positive and finite, check_tol finite and non-negative"
    )]
    ReductionOptions(crate::riccati::ReductionOptions),
    /// A horizon that is not positive and finite.
    #[error("the horizon T must be positive and finite (got {0})")]
    Horizon(f64),
    /// A number of output samples below 1.
    #[error("--samples must be at least 1 (got {0})")]
    Samples(usize),
    /// More lifts of a periodic coordinate than
    /// [`OptimalOptions::MAX_LIFTS`](crate::OptimalOptions::MAX_LIFTS).
    #[error("lifts must be at most {limit} (got {value})")]
    Lifts {
        /// The value given.
        value: usize,
        /// The limit.
        limit: usize,
    },
    /// More shooting starts than
    /// [`OptimalOptions::MAX_STARTS`](crate::OptimalOptions::MAX_STARTS).
    #[error("starts must be at most {limit} (got {value})")]
    Starts {
        /// The value given.
        value: usize,
        /// The limit.
        limit: usize,
    },
    /// More lifts of the goal, `(2 lifts + 1)^periodic`, than
    /// [`OptimalOptions::MAX_GOALS`](crate::OptimalOptions::MAX_GOALS).
    #[error(
        "(2 lifts + 1)^periodic goals must be at most {limit} (lifts {lifts}, {periodic} periodic coordinates)"
    )]
    Goals {
        /// The lifts per periodic coordinate.
        lifts: usize,
        /// The number of periodic coordinates.
        periodic: usize,
        /// The limit on the number of goals.
        limit: usize,
    },
}

/// Why there is no exact solution for these controls.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoExact {
    /// The system has no exact solution at all.
    #[error("{system} has no exact solution: {reason}; use --method direct")]
    System {
        /// The system's name.
        system: String,
        /// Why ([`ControlSystem::no_exact_reason`](crate::ControlSystem::no_exact_reason)).
        reason: String,
    },
    /// The exact solution goes through the chained form, and physical
    /// inputs were given.
    #[error(
        "the exact solution of {system} goes through the chained form: give chained inputs (--inputs chained), or use --method direct"
    )]
    PhysicalInputs {
        /// The system's name.
        system: String,
    },
    /// The unicycle's exact solution needs polynomial inputs.
    #[error(
        "the unicycle's exact solution needs polynomial inputs (segment {segment}, input {input} is a Fourier series); use --method direct"
    )]
    Fourier {
        /// 1-based segment.
        segment: usize,
        /// 1-based input.
        input: usize,
    },
    /// The unicycle's exact solution needs a constant turn rate.
    #[error(
        "the unicycle's exact solution needs a constant turn rate omega on each segment (segment {segment}, input 2 is not constant: cos(v1) of a non-affine v1 has no elementary quadrature); use --method direct"
    )]
    TurnRate {
        /// 1-based segment.
        segment: usize,
    },
    /// The exact Riccati solution needs piecewise-constant inputs.
    #[error(
        "the exact Riccati solution needs piecewise-constant inputs (segment {segment}, input b{input} is not constant); use --method direct or riccati::integrate_projective"
    )]
    NotConstant {
        /// 1-based segment.
        segment: usize,
        /// 0-based input (`b0, b1, b2`).
        input: usize,
    },
    /// A reference solution that needs polynomial controls.
    #[error("the reference needs polynomial controls")]
    NotPolynomial,
}
