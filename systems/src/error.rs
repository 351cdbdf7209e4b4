//! The error type of `lie-systems`.

/// Errors of `lie-systems`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// An error of the homogeneous-space layer.
    #[error(transparent)]
    Homogeneous(#[from] lie_homogeneous::HomogeneousError),
    /// An error of the reduction layer.
    #[error(transparent)]
    Reduction(#[from] lie_reduction::ReductionError),
    /// A controls document or value that is not valid.
    #[error("controls{}: {detail}", location(*segment, *input))]
    Controls {
        /// 1-based segment (0: the document as a whole).
        segment: usize,
        /// 1-based input (0: the segment as a whole).
        input: usize,
        /// What is wrong.
        detail: String,
    },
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
    #[error("expected {what} of length {expected}, got {got}")]
    Dimension {
        /// What.
        what: String,
        /// Expected.
        expected: usize,
        /// Got.
        got: usize,
    },
    /// A method or input kind the system does not support.
    #[error("{0}")]
    Unsupported(String),
    /// The direct integration failed.
    #[error("direct integration failed: {0}")]
    Integration(String),
    /// A plot could not be written.
    #[error("cannot write the plot: {0}")]
    Plot(String),
}

fn location(segment: usize, input: usize) -> String {
    match (segment, input) {
        (0, _) => String::new(),
        (s, 0) => format!(", segment {s}"),
        (s, i) => format!(", segment {s}, input {i}"),
    }
}
