//! The error type of `lie-core`.
//!
//! Every variant carries what a person needs to fix the input: the names
//! involved, the offending text, and for files the line and column.

use crate::ParseError;

/// Errors of `lie-core`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Error {
    /// An expression could not be parsed.
    #[error("{context}: {source}")]
    Parse {
        /// Where the expression came from (e.g. `bracket [a1,a2]`).
        context: String,
        /// The syntax error, with its column.
        source: ParseError,
    },
    /// A polynomial used a variable that has no value / is not an input.
    #[error("the expression '{expression}' uses the variable '{name}', which has no value here")]
    MissingVariable {
        /// The variable.
        name: String,
        /// The expression that used it.
        expression: String,
    },
    /// An expression that should be a linear combination of given names is
    /// not.
    #[error(
        "'{expression}' is not a linear combination of {allowed:?}: the term '{term}' is not a multiple of one of them"
    )]
    NotLinear {
        /// The whole expression.
        expression: String,
        /// The first offending term.
        term: String,
        /// The names allowed.
        allowed: Vec<String>,
    },
    /// The basis is empty.
    #[error("the basis is empty: a Lie algebra needs at least one basis element")]
    EmptyBasis,
    /// A basis name appears twice.
    #[error("the basis name '{name}' appears twice (positions {first} and {second})")]
    DuplicateBasisName {
        /// The name.
        name: String,
        /// 1-based position of the first occurrence.
        first: usize,
        /// 1-based position of the second occurrence.
        second: usize,
    },
    /// A basis name is not an identifier of the expression syntax.
    #[error("the basis name '{name}' is not a name ([A-Za-z_][A-Za-z0-9_]*)")]
    InvalidBasisName {
        /// The name.
        name: String,
    },
    /// A name that is not in the basis.
    #[error("'{name}' is not a basis element (basis: {basis:?})")]
    UnknownBasisName {
        /// The name.
        name: String,
        /// The basis.
        basis: Vec<String>,
    },
    /// A list of basis names (an order, the inputs, ...) names an element
    /// that is not in the basis.
    #[error(
        "{what} [{}] is not valid for the basis ({}): '{name}' is not a basis element",
        given.join(","),
        basis.join(",")
    )]
    NameNotInBasis {
        /// What the list is (`order`, `inputs`, ...).
        what: String,
        /// The first name that is not in the basis.
        name: String,
        /// The list as given.
        given: Vec<String>,
        /// The basis.
        basis: Vec<String>,
    },
    /// An element that should be central (and non-zero) is not.
    #[error("'{element}' is not a non-zero central element: {reason}")]
    NotCentral {
        /// The element, in basis names.
        element: String,
        /// Why: the bracket that does not vanish, or that it is zero.
        reason: String,
    },
    /// A table of structure constants that is not `n x n x n`.
    #[error(
        "structure constants have the wrong shape: expected an {dim} x {dim} x {dim} table for a basis of {dim} elements"
    )]
    TableShape {
        /// The dimension `n` of the basis.
        dim: usize,
    },
    /// A bracket `[a_i, a_j]` with an index out of range.
    #[error(
        "structure constants have the wrong shape: bracket index ({i}, {j}) out of range for dimension {dim}"
    )]
    BracketIndex {
        /// First index.
        i: usize,
        /// Second index.
        j: usize,
        /// The dimension.
        dim: usize,
    },
    /// New basis vectors that are linearly dependent.
    #[error(
        "structure constants have the wrong shape: the new basis vectors are linearly dependent"
    )]
    DependentBasis,
    /// `[a_i, a_j] != -[a_j, a_i]` (or `[a_i, a_i] != 0`).
    #[error("not antisymmetric: [{left},{right}] = {value} but [{right},{left}] = {opposite}")]
    NotAntisymmetric {
        /// First element.
        left: String,
        /// Second element.
        right: String,
        /// `[left, right]`.
        value: String,
        /// `[right, left]`.
        opposite: String,
    },
    /// Two entries give the same bracket inconsistent values.
    #[error("inconsistent brackets: {first} but also given {second}")]
    InconsistentBracket {
        /// The first entry, e.g. `[a1,a2] = a3`.
        first: String,
        /// The entry that disagrees, e.g. `[a2,a1] = a3`.
        second: String,
        /// The two basis elements of the second entry, in its order.
        pair: (usize, usize),
    },
    /// The Jacobi identity fails on a triple.
    #[error(
        "the Jacobi identity fails for ({a}, {b}, {c}): [{a},[{b},{c}]] + [{b},[{c},{a}]] + [{c},[{a},{b}]] = {value}, not 0"
    )]
    Jacobi {
        /// First element.
        a: String,
        /// Second element.
        b: String,
        /// Third element.
        c: String,
        /// The non-zero Jacobiator, in basis names.
        value: String,
    },
    /// A vector (or matrix) of the wrong length.
    #[error("expected {what} of length {expected}, got {got}")]
    Dimension {
        /// What has the wrong length (e.g. `a vector`).
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// The subspace is not an ideal.
    #[error("not an ideal: [{element}, {member}] = {value} leaves the subspace")]
    NotIdeal {
        /// A basis element of the algebra.
        element: String,
        /// An element of the subspace.
        member: String,
        /// Their bracket.
        value: String,
    },
    /// The subspace is not a subalgebra.
    #[error("not a subalgebra: [{left}, {right}] = {value} leaves the subspace")]
    NotSubalgebra {
        /// An element of the subspace.
        left: String,
        /// Another element of the subspace.
        right: String,
        /// Their bracket.
        value: String,
    },
    /// An unknown built-in algebra.
    #[error("unknown algebra '{name}': not a built-in name ({known}) and no such file")]
    UnknownAlgebra {
        /// The name given.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// A bad parameter of a parametrised catalogue algebra.
    #[error("'{name}': {detail}")]
    CatalogueParameter {
        /// The name given.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// An error in a spec file, located by line and column.
    #[error("{file}:{line}:{column}: {message}{}", if text.is_empty() { String::new() } else { format!(" (at '{text}')") })]
    Spec {
        /// The file (or `<string>`).
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The offending text.
        text: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// A polynomial product or power whose exponents would pass `u32::MAX`,
    /// or whose size (estimated before the work) passes the limit.
    #[error(
        "the polynomial {what} is too large: {requested} exceeds the limit of {limit}; write a smaller power"
    )]
    PolynomialSize {
        /// `degree` (an exponent) or `terms` (the estimated term count).
        what: &'static str,
        /// The degree or estimated term count asked for.
        requested: u64,
        /// The limit.
        limit: u64,
    },
    /// A file could not be read.
    #[error("cannot read '{file}': {reason}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// Division by an expression that is identically zero.
    #[error("division of '{expression}' by an expression that is identically zero")]
    DivisionByZero {
        /// The dividend.
        expression: String,
    },
    /// An expression cannot be substituted for a variable that appears
    /// inside a `sin`, `cos` or `exp` atom.
    #[error(
        "cannot substitute an expression for '{variable}' in '{expression}': it appears inside a function"
    )]
    NotSubstitutable {
        /// The expression.
        expression: String,
        /// The variable.
        variable: String,
    },
    /// An expression is not defined at a point (a denominator vanishes).
    #[error("'{expression}' is not defined at the point {point}: its denominator vanishes there")]
    PoleAtPoint {
        /// The expression.
        expression: String,
        /// The point, as `name = value, ...`.
        point: String,
    },
}
