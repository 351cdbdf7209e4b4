//! The error type of `lie-groups`, with the typed reasons it carries.

/// Errors of `lie-groups`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GroupError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// The work was stopped through its [`lie_core::Progress`] handle's
    /// cancel flag (Ctrl-C in the command line); nothing partial is
    /// returned.
    #[error("interrupted")]
    Interrupted(#[from] lie_core::Interrupted),
    /// Exact laws whose derivation would exceed a documented limit,
    /// refused before the work starts.
    #[error(
        "exact group laws of {algebra} (dimension {dim}, step {step}): an estimated {requested} term operations (the Baker-Campbell-Hausdorff series to degree {step} and its evaluation) exceed the limit of {limit}; use a numeric group (lie_groups::NumericGroup through a matrix representation) or an algebra of lower step or dimension"
    )]
    WorkLimit {
        /// The algebra's name.
        algebra: String,
        /// Its dimension.
        dim: usize,
        /// Its nilpotency step.
        step: usize,
        /// The estimated work ([`ExactGroup::work_estimate`](crate::ExactGroup::work_estimate),
        /// term operations).
        requested: u64,
        /// The limit.
        limit: u64,
    },
    /// The dense matrices of the exact laws (`Ad`, `R`, `L`: `3 n^2`
    /// entries) were asked for past [`ExactGroup::MAX_DENSE_ENTRIES`](crate::ExactGroup::MAX_DENSE_ENTRIES),
    /// refused before they are built.
    #[error(
        "the dense matrices Ad, R and L of {algebra} (dimension {dim}) have 3 n^2 = {entries} entries, over the limit of {limit}; read their non-zero entries instead (ExactGroup::adjoint_columns and the trivialised columns) or use a smaller algebra"
    )]
    DenseLimit {
        /// The algebra's name.
        algebra: String,
        /// Its dimension.
        dim: usize,
        /// `3 n^2`.
        entries: u64,
        /// The limit.
        limit: u64,
    },
    /// Exact polynomial laws were requested for a non-nilpotent algebra.
    #[error(
        "exact group laws need a nilpotent algebra, and {algebra} is not nilpotent; numeric laws are available through a matrix representation (lie_groups::MatrixRepresentation, lie_groups::NumericGroup)"
    )]
    NotNilpotent {
        /// The algebra's name.
        algebra: String,
    },
    /// An order that is not a permutation of the basis.
    #[error("the order [{given}] is not a permutation of the basis ({basis}): {reason}")]
    BadOrder {
        /// The order as given (names joined by commas).
        given: String,
        /// The basis (names joined by commas).
        basis: String,
        /// What is wrong.
        reason: OrderDefect,
    },
    /// The second-kind chart in this order is not a global chart with a
    /// polynomial inverse.
    #[error(
        "coordinates of the second kind in the order [{order}] have no polynomial inverse (the chart is not global or its inverse is not polynomial); an adapted (Malcev-type) order that works: [{suggestion}]"
    )]
    NonPolynomialChart {
        /// The order that failed (names joined by commas).
        order: String,
        /// An adapted order, or a note that none exists for this basis.
        suggestion: String,
    },
    /// A matrix representation that does not satisfy the brackets.
    #[error("the matrices do not represent the algebra: {defect}")]
    BadRepresentation {
        /// What failed.
        defect: RepresentationDefect,
    },
    /// No built-in representation for the algebra.
    #[error(
        "no built-in matrix representation for '{algebra}' (built in: se2, so3, sl2, aff1, heisenberg, rigid-body, kinematic-car, chained:N); supply one"
    )]
    NoRepresentation {
        /// The algebra's name.
        algebra: String,
    },
    /// A logarithm outside its domain.
    #[error("the logarithm is not defined here: {reason}")]
    LogDomain {
        /// Why.
        reason: LogFailure,
    },
    /// Newton's method for coordinates of the second kind did not converge.
    #[error("no coordinates of the second kind found for this element (order [{order}]): {reason}")]
    SecondKindNotFound {
        /// The order (names joined by commas).
        order: String,
        /// Why.
        reason: NewtonFailure,
    },
    /// A vector or matrix of the wrong size.
    #[error("expected {what} of size {expected}, got {found}")]
    Dimension {
        /// What was passed.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        found: usize,
    },
    /// A non-finite input.
    #[error("{what} is not finite")]
    NotFinite {
        /// Which input.
        what: &'static str,
    },
}

/// Why an order of the second kind is not a permutation of the basis.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OrderDefect {
    /// A basis index past the dimension.
    #[error("index {0} is out of range")]
    OutOfRange(usize),
    /// A basis element named twice.
    #[error("{0} appears twice")]
    Repeated(String),
    /// Basis elements not named.
    #[error("missing {}", .0.join(", "))]
    Missing(Vec<String>),
    /// A name that is not a basis element.
    #[error("'{0}' is not a basis element")]
    Unknown(String),
}

/// Why matrices do not represent an algebra.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RepresentationDefect {
    /// Not one matrix per basis element.
    #[error("{found} matrices for an algebra of dimension {dim}")]
    Count {
        /// The dimension of the algebra.
        dim: usize,
        /// The number of matrices given.
        found: usize,
    },
    /// Matrices that are not square of one size (`size` of the first).
    #[error("all matrices must be square of the same size ({size} x {size})")]
    Shape {
        /// The number of rows of the first matrix.
        size: usize,
    },
    /// An exact bracket that fails: `[A_i, A_j] - value` is not zero.
    #[error("[A_{}, A_{}] - ({value}) is not zero (bracket [{left},{right}])", .i + 1, .j + 1)]
    Bracket {
        /// The index of the first matrix (from 0).
        i: usize,
        /// The index of the second matrix (from 0).
        j: usize,
        /// The bracket `[a_i, a_j]` in the algebra.
        value: String,
        /// The name of `a_i`.
        left: String,
        /// The name of `a_j`.
        right: String,
    },
    /// A numeric bracket that misses by more than the tolerance.
    #[error("[A_{}, A_{}] misses {value} by {defect:.3e} (bracket [{left},{right}])", .i + 1, .j + 1)]
    BracketMissed {
        /// The index of the first matrix (from 0).
        i: usize,
        /// The index of the second matrix (from 0).
        j: usize,
        /// The bracket `[a_i, a_j]` in the algebra.
        value: String,
        /// The name of `a_i`.
        left: String,
        /// The name of `a_j`.
        right: String,
        /// The max-norm of the defect.
        defect: f64,
    },
    /// Linearly dependent matrices.
    #[error("the matrices are linearly dependent (the representation is not faithful)")]
    Dependent,
}

/// Why a matrix logarithm is not defined.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogFailure {
    /// Too many square roots were needed.
    #[error("the matrix is too far from the identity")]
    TooFar,
    /// `A + I` is singular in the final series.
    #[error("A + I is singular")]
    SingularSum,
    /// A square-root iteration met a singular matrix.
    #[error(
        "a square root iteration hit a singular matrix (eigenvalue 0 or on the negative real axis)"
    )]
    SingularRoot,
    /// The square-root iteration did not converge.
    #[error(
        "no real principal square root (an eigenvalue on the negative real axis, e.g. a rotation by pi)"
    )]
    NoRealRoot,
    /// The logarithm is not in the span of the representation.
    #[error(
        "the logarithm is not in the algebra (residual {residual:.2e}): the matrix is not in the group, or not near enough to the identity"
    )]
    NotInAlgebra {
        /// The residual of the projection onto the algebra.
        residual: f64,
    },
    /// The group matrix is singular.
    #[error("the matrix is singular")]
    Singular,
}

/// Why Newton's method found no coordinates of the second kind.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NewtonFailure {
    /// An iterate left the chart: its residual has no logarithm.
    #[error(
        "Newton's method left the chart (the residual has no logarithm: {0}); the element may have no coordinates of the second kind"
    )]
    LeftChart(LogFailure),
    /// The trivialised derivative is singular at an iterate.
    #[error("the chart is singular here (det of the trivialised derivative is 0)")]
    SingularChart,
    /// The iteration stalled.
    #[error("Newton's method stalled at residual {residual:.2e}")]
    Stalled {
        /// The residual reached.
        residual: f64,
    },
}
