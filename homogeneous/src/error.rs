//! The error type of `lie-homogeneous`.

use std::fmt;

/// An axiom of a left action `Phi: G x M -> M`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axiom {
    /// `Phi(e, x) = x`.
    Identity,
    /// `Phi(g, Phi(h, x)) = Phi(gh, x)`.
    Composition,
}

impl fmt::Display for Axiom {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axiom::Identity => "Phi(e, x) = x",
            Axiom::Composition => "Phi(g, Phi(h, x)) = Phi(gh, x)",
        })
    }
}

/// Errors of `lie-homogeneous`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HomogeneousError {
    /// An error of the algebra layer.
    #[error(transparent)]
    Core(#[from] lie_core::Error),
    /// An error of the group layer (its interruption is
    /// [`HomogeneousError::Interrupted`]).
    #[error(transparent)]
    Group(lie_groups::GroupError),
    /// The work was stopped through its [`lie_core::Progress`] handle's
    /// cancel flag (Ctrl-C in the command line); nothing partial is
    /// returned.
    #[error("interrupted")]
    Interrupted(#[from] lie_core::Interrupted),
    /// A field with the wrong number of components.
    #[error("field {index} has {got} components but the state has {expected} ({state})")]
    FieldLength {
        /// 1-based index of the field.
        index: usize,
        /// Number of state coordinates.
        expected: usize,
        /// Number of components given.
        got: usize,
        /// The state names.
        state: String,
    },
    /// A state coordinate name appears twice.
    #[error("the state coordinate '{name}' appears twice (position {position} of {state})")]
    RepeatedState {
        /// The name.
        name: String,
        /// 1-based position of the repetition.
        position: usize,
        /// The state names.
        state: String,
    },
    /// A name is used both for a group coordinate and a state coordinate.
    #[error("'{name}' is used both as a group coordinate and as a state coordinate ({state})")]
    NameClash {
        /// The name.
        name: String,
        /// The state names.
        state: String,
    },
    /// A component uses a name that is not a state coordinate.
    #[error("field {index}, component {component}: '{name}' is not a state coordinate ({state})")]
    UnknownName {
        /// 1-based index of the field.
        index: usize,
        /// 1-based index of the component.
        component: usize,
        /// The name.
        name: String,
        /// The state names.
        state: String,
    },
    /// Fields on different state spaces were combined.
    #[error("the fields live on different state spaces ({left} and {right})")]
    StateMismatch {
        /// One state.
        left: String,
        /// The other state.
        right: String,
    },
    /// More input fields than the closure's bound.
    #[error("{inputs} input fields already exceed the bound of {bound} on the dimension")]
    TooManyInputs {
        /// Number of input fields.
        inputs: usize,
        /// The bound.
        bound: usize,
    },
    /// The Lie closure does not close within the bound.
    #[error(
        "the fields do not close on a Lie algebra of dimension <= {bound}: the bracket {bracket} = {field} is independent of the {dim} fields found so far (the limit on the dimension is {bound}: a larger bound, `--max-dim` in the CLI, looks further; a system that is not a Lie system never closes)"
    )]
    NotClosed {
        /// The bound on the dimension.
        bound: usize,
        /// The bracket that left the span, e.g. `[X1,X3]`.
        bracket: String,
        /// That bracket as a vector field.
        field: String,
        /// How many independent fields had been found.
        dim: usize,
    },
    /// The input fields are linearly dependent (with constant coefficients).
    #[error(
        "input field {index} is a constant-coefficient combination of the previous ones: {combination}"
    )]
    DependentInputs {
        /// 1-based index of the dependent field.
        index: usize,
        /// The combination.
        combination: String,
    },
    /// No input fields.
    #[error("no input fields given")]
    NoFields,
    /// The flow of a field is not polynomial.
    #[error(
        "the flow of {field} is not polynomial (Picard iteration did not terminate): actions from flows need triangular, nilpotent fields"
    )]
    FlowNotPolynomial {
        /// The field.
        field: String,
    },
    /// An action fails an axiom.
    #[error("the action fails the axiom {axiom}: {detail}")]
    ActionAxiom {
        /// Which axiom.
        axiom: Axiom,
        /// The offending component or point.
        detail: String,
    },
    /// Fundamental fields do not satisfy `[X_a, X_b] = X_[a_a, a_b]`.
    #[error("the fundamental fields fail [X_{a}, X_{b}] = X_[a_{a}, a_{b}]: {detail}")]
    BracketRelation {
        /// First index (1-based).
        a: usize,
        /// Second index (1-based).
        b: usize,
        /// The difference.
        detail: String,
    },
    /// A vector or list of the wrong length.
    #[error("expected {what} of length {expected}, got {got}")]
    Dimension {
        /// What.
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A field was used where polynomial components are needed.
    #[error(
        "component {component} of the field {field} is not a polynomial (this needs polynomial fields)"
    )]
    NotPolynomial {
        /// The field.
        field: String,
        /// 1-based index of the component.
        component: usize,
    },
    /// The angles at a point have no common measure with small multiples.
    #[error(
        "the angles at the point ({point}) are not integer multiples (at most {bound}) of one rational angle: give coordinates with smaller denominators"
    )]
    PointTooFine {
        /// The point, as `name = value, ...`.
        point: String,
        /// The largest multiple allowed.
        bound: u32,
    },
    /// The flag asked for has more brackets than
    /// [`crate::MAX_FLAG_BRACKETS`].
    #[error(
        "the flag of {inputs} input fields to depth {depth} has more than {limit} Lyndon brackets (the limit is passed at length {length}): ask for a smaller depth (`--depth` in the CLI)"
    )]
    FlagTooLarge {
        /// The depth asked for.
        depth: usize,
        /// The number of input fields.
        inputs: usize,
        /// The bracket length at which the count passes the limit.
        length: usize,
        /// The limit, [`crate::MAX_FLAG_BRACKETS`].
        limit: usize,
    },
    /// The quotient factorisation has no polynomial inverse.
    #[error("the factorisation g = g1(y) h(z) has no polynomial inverse in these coordinates")]
    Factorisation,
}

impl From<lie_groups::GroupError> for HomogeneousError {
    /// The group layer's error, its interruption as this one's.
    fn from(e: lie_groups::GroupError) -> Self {
        match e {
            lie_groups::GroupError::Interrupted(i) => HomogeneousError::Interrupted(i),
            other => HomogeneousError::Group(other),
        }
    }
}
