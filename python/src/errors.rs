//! The library's errors as Python exceptions.
//!
//! Every error of the workspace becomes an instance of one subclass of
//! `LieError`, chosen by what went wrong (not by the crate it came from),
//! carrying the library's own message:
//!
//! | class | what went wrong |
//! |---|---|
//! | `SpecError` | a spec file, an expression, a name, an order, a controls document or a scene that does not parse or does not describe a valid object |
//! | `DomainError` | a state or a group element outside the domain, or a value that is not finite |
//! | `DimensionError` | a vector, a matrix or a list of the wrong length |
//! | `NotClosingError` | input fields that do not close on a finite-dimensional Lie algebra |
//! | `NoSolutionError` | no exact solution, law or steering for this input (not nilpotent, not by quadratures, Newton did not converge, ...) |
//! | `ParameterError` | a parameter out of its range (a wheelbase, a bound, a tolerance, `chained:N`) |
//! | `IntegrationError` | a numeric integration that failed |
//! | `NotAvailableError` | a capability this build of the library does not have |
//!
//! Errors no class fits are raised as `LieError` itself.

use std::fmt::Display;

use pyo3::PyErr;
use pyo3::exceptions::PyException;

use lie_core::Error as CoreError;
use lie_groups::GroupError;
use lie_reduction::{ControlsError, ReductionError};
use lie_systems::{PlanError, RhsError, SystemError};

pyo3::create_exception!(
    liesys,
    LieError,
    PyException,
    "The base class of every error of liesys; the message is the library's."
);
pyo3::create_exception!(
    liesys,
    SpecError,
    LieError,
    "A spec file, expression, name, order, controls document or scene that does not parse or is not valid."
);
pyo3::create_exception!(
    liesys,
    DomainError,
    LieError,
    "A state or group element outside the domain, or a value that is not finite."
);
pyo3::create_exception!(
    liesys,
    DimensionError,
    LieError,
    "A vector, matrix or list of the wrong length or shape."
);
pyo3::create_exception!(
    liesys,
    NotClosingError,
    LieError,
    "Input fields that do not close on a finite-dimensional Lie algebra."
);
pyo3::create_exception!(
    liesys,
    NoSolutionError,
    LieError,
    "No exact solution, law or steering exists (or was found) for this input."
);
pyo3::create_exception!(
    liesys,
    ParameterError,
    LieError,
    "A parameter out of its range."
);
pyo3::create_exception!(
    liesys,
    IntegrationError,
    LieError,
    "A numeric integration that failed."
);
pyo3::create_exception!(
    liesys,
    NotAvailableError,
    LieError,
    "A capability this build of the library does not have."
);

/// The kind of an error, deciding its Python class.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `SpecError`.
    Spec,
    /// `DomainError`.
    Domain,
    /// `DimensionError`.
    Dimension,
    /// `NotClosingError`.
    NotClosing,
    /// `NoSolutionError`.
    NoSolution,
    /// `ParameterError`.
    Parameter,
    /// `IntegrationError`.
    Integration,
    /// `LieError` itself.
    Other,
}

impl Kind {
    /// The Python exception of this kind with `message`.
    pub(crate) fn err(self, message: impl Into<String>) -> PyErr {
        let m = message.into();
        match self {
            Kind::Spec => SpecError::new_err(m),
            Kind::Domain => DomainError::new_err(m),
            Kind::Dimension => DimensionError::new_err(m),
            Kind::NotClosing => NotClosingError::new_err(m),
            Kind::NoSolution => NoSolutionError::new_err(m),
            Kind::Parameter => ParameterError::new_err(m),
            Kind::Integration => IntegrationError::new_err(m),
            Kind::Other => LieError::new_err(m),
        }
    }
}

/// An error of the workspace that knows its [`Kind`].
pub(crate) trait Classify: Display {
    /// What went wrong.
    fn kind(&self) -> Kind;
}

/// The Python exception for a library error: its class by [`Classify`],
/// its message the library's.
pub(crate) fn py_err<E: Classify>(e: E) -> PyErr {
    e.kind().err(lie_core::capped_message(&e.to_string()))
}

/// [`py_err`] for row `i` of a batch: the message names the row unless
/// the input was one vector (`single`).
pub(crate) fn py_err_at<E: Classify>(single: bool, i: usize, e: E) -> PyErr {
    if single {
        py_err(e)
    } else {
        e.kind()
            .err(lie_core::capped_message(&format!("row {i}: {e}")))
    }
}

impl Classify for CoreError {
    fn kind(&self) -> Kind {
        match self {
            CoreError::Dimension { .. } | CoreError::TableShape { .. } => Kind::Dimension,
            CoreError::CatalogueParameter { .. } => Kind::Parameter,
            CoreError::MissingVariable { .. } => Kind::Domain,
            _ => Kind::Spec,
        }
    }
}

impl Classify for GroupError {
    fn kind(&self) -> Kind {
        match self {
            GroupError::Core(e) => e.kind(),
            GroupError::Interrupted(_) => Kind::Other,
            GroupError::Dimension { .. } => Kind::Dimension,
            GroupError::LogDomain { .. } | GroupError::NotFinite { .. } => Kind::Domain,
            GroupError::NotNilpotent { .. }
            | GroupError::NonPolynomialChart { .. }
            | GroupError::NoRepresentation { .. }
            | GroupError::SecondKindNotFound { .. }
            | GroupError::WorkLimit { .. }
            | GroupError::DenseLimit { .. } => Kind::NoSolution,
            GroupError::BadOrder { .. } | GroupError::BadRepresentation { .. } => Kind::Spec,
        }
    }
}

impl Classify for lie_homogeneous::HomogeneousError {
    fn kind(&self) -> Kind {
        use lie_homogeneous::HomogeneousError as H;
        match self {
            H::Core(e) => e.kind(),
            H::Group(e) => e.kind(),
            H::FieldLength { .. } => Kind::Dimension,
            H::Interrupted(_) => Kind::Other,
            H::NotClosed { .. } | H::TooManyInputs { .. } => Kind::NotClosing,
            _ => Kind::Spec,
        }
    }
}

impl Classify for ControlsError {
    /// A controls document that is not valid (a wrong number of inputs is
    /// checked before, as a [`Kind::Dimension`]).
    fn kind(&self) -> Kind {
        Kind::Spec
    }
}

impl Classify for ReductionError {
    fn kind(&self) -> Kind {
        match self {
            ReductionError::Core(e) => e.kind(),
            ReductionError::Group(e) => e.kind(),
            ReductionError::Homogeneous(e) => e.kind(),
            ReductionError::Dimension { .. } => Kind::Dimension,
            ReductionError::Interrupted(_) => Kind::Other,
            ReductionError::BadList { .. } => Kind::Spec,
            ReductionError::Controls { .. } => Kind::Spec,
            ReductionError::ChartSingularity { .. } => Kind::Domain,
            ReductionError::Ode(_)
            | ReductionError::GroupIntegrator(_)
            | ReductionError::TooManyRecentrings { .. } => Kind::Integration,
            _ => Kind::NoSolution,
        }
    }
}

impl Classify for SystemError {
    fn kind(&self) -> Kind {
        match self {
            SystemError::Core(e) => e.kind(),
            SystemError::Group(e) => e.kind(),
            SystemError::Homogeneous(e) => e.kind(),
            SystemError::Reduction(e) | SystemError::InSegment { source: e, .. } => e.kind(),
            SystemError::Controls(e) => e.kind(),
            SystemError::Domain { .. }
            | SystemError::LeftDomain { .. }
            | SystemError::NonFinite { .. } => Kind::Domain,
            SystemError::Dimension { .. } => Kind::Dimension,
            SystemError::UnknownSystem { .. } => Kind::Spec,
            SystemError::Parameter(_) => Kind::Parameter,
            SystemError::NoChainedForm { .. }
            | SystemError::NoExact(_)
            | SystemError::NoSteering { .. }
            | SystemError::NotChained { .. }
            | SystemError::SteeringFailed { .. }
            | SystemError::SteeringInexact { .. }
            | SystemError::Limit { .. }
            | SystemError::NoOptimal { .. }
            | SystemError::OptimalFailed { .. }
            | SystemError::OptimalBudget { .. } => Kind::NoSolution,
            SystemError::Integration(_) => Kind::Integration,
            _ => Kind::Other,
        }
    }
}

impl Classify for PlanError {
    fn kind(&self) -> Kind {
        match self {
            PlanError::System(e) => e.kind(),
            PlanError::Pose { .. } => Kind::Domain,
            PlanError::InvalidMargin(_) => Kind::Parameter,
            _ => Kind::Spec,
        }
    }
}

impl Classify for RhsError {
    fn kind(&self) -> Kind {
        Kind::Domain
    }
}
