//! The error type of `lie-groups`.

/// Errors of `lie-groups`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GroupError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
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
        /// The order as given.
        given: String,
        /// The basis.
        basis: String,
        /// What is wrong (missing, repeated or unknown element).
        reason: String,
    },
    /// The second-kind chart in this order is not a global chart with a
    /// polynomial inverse.
    #[error(
        "coordinates of the second kind in the order [{order}] have no polynomial inverse (the chart is not global or its inverse is not polynomial); an adapted (Malcev-type) order that works: [{suggestion}]"
    )]
    NonPolynomialChart {
        /// The order that failed.
        order: String,
        /// An adapted order, or a note that none exists for this basis.
        suggestion: String,
    },
    /// A matrix representation that does not satisfy the brackets.
    #[error("the matrices do not represent the algebra: {detail}")]
    BadRepresentation {
        /// What failed (which bracket, the size of the defect).
        detail: String,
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
    #[error("the logarithm is not defined here: {detail}")]
    LogDomain {
        /// Why (e.g. an eigenvalue on the negative real axis, or a result outside the algebra).
        detail: String,
    },
    /// Newton's method for coordinates of the second kind did not converge.
    #[error("no coordinates of the second kind found for this element (order [{order}]): {detail}")]
    SecondKindNotFound {
        /// The order.
        order: String,
        /// The residual reached.
        detail: String,
    },
    /// A vector or matrix of the wrong size.
    #[error("expected {what} of size {expected}, got {got}")]
    Dimension {
        /// What was passed.
        what: String,
        /// Expected size.
        expected: usize,
        /// Actual size.
        got: usize,
    },
    /// A non-finite input.
    #[error("{what} is not finite")]
    NotFinite {
        /// Which input.
        what: String,
    },
}
