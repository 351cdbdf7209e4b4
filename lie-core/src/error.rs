//! The error type of `lie-core`.
//!
//! Every variant carries what a person needs to fix the input: the names
//! involved, the offending text, and for files the line and column.

use std::borrow::Cow;

use crate::ParseError;

/// The most characters of an input an error message echoes
/// ([`snippet`]).
pub const MAX_SNIPPET: usize = 80;

/// The part of `text` an error message echoes: the whole text when it has
/// at most [`MAX_SNIPPET`] characters, else [`MAX_SNIPPET`] characters
/// around the 1-based character `column` (from the start without one),
/// with `…` where it was cut. A megabyte of input gives a short message.
///
/// # Examples
///
/// ```
/// use lie_core::{MAX_SNIPPET, snippet};
///
/// assert_eq!(snippet("a + b", Some(3)), "a + b");
/// let long = format!("{}#{}", "x".repeat(500_000), "y".repeat(500_000));
/// let s = snippet(&long, Some(500_001));
/// assert!(s.starts_with('…') && s.ends_with('…') && s.contains("x#y"));
/// assert_eq!(s.chars().count(), MAX_SNIPPET + 2);
/// assert!(snippet(&long, None).starts_with("xxx"));
/// ```
pub fn snippet(text: &str, column: Option<usize>) -> Cow<'_, str> {
    let len = text.chars().count();
    if len <= MAX_SNIPPET {
        return Cow::Borrowed(text);
    }
    let at = column.unwrap_or(1).saturating_sub(1).min(len);
    let start = at.saturating_sub(MAX_SNIPPET / 2).min(len - MAX_SNIPPET);
    let end = start + MAX_SNIPPET;
    let mut s = String::with_capacity(MAX_SNIPPET * 4 + 6);
    if start > 0 {
        s.push('…');
    }
    s.extend(text.chars().skip(start).take(MAX_SNIPPET));
    if end < len {
        s.push('…');
    }
    Cow::Owned(s)
}

/// The longest line [`capped_message`] leaves whole, in characters.
pub const MAX_MESSAGE_LINE: usize = 1000;

/// An error message with every line of more than [`MAX_MESSAGE_LINE`]
/// characters cut to its first 700 and last 200 characters around
/// `… (N characters left out) …`: the safety net for messages of other
/// libraries (a JSON parser's, the argument parser's) that echo an input
/// whole. Short messages come back unchanged.
///
/// # Examples
///
/// ```
/// use lie_core::{MAX_MESSAGE_LINE, capped_message};
///
/// assert_eq!(capped_message("column 3: bad"), "column 3: bad");
/// let m = format!("invalid value '{}' for '--x0'", "9".repeat(1 << 20));
/// let c = capped_message(&m);
/// assert!(c.len() < 2 * MAX_MESSAGE_LINE && c.ends_with("for '--x0'"), "{c}");
/// // The library's own long messages stay whole.
/// let own = "a message of 300 characters ".repeat(11);
/// assert_eq!(capped_message(&own), own);
/// assert!(c.contains("characters left out"));
/// ```
pub fn capped_message(message: &str) -> Cow<'_, str> {
    const HEAD: usize = 700;
    const TAIL: usize = 200;
    if message
        .lines()
        .all(|l| l.chars().count() <= MAX_MESSAGE_LINE)
    {
        return Cow::Borrowed(message);
    }
    let lines: Vec<String> = message
        .split('\n')
        .map(|l| {
            let n = l.chars().count();
            if n <= MAX_MESSAGE_LINE {
                return l.to_string();
            }
            let head: String = l.chars().take(HEAD).collect();
            let tail: String = l.chars().skip(n - TAIL).collect();
            format!("{head}… ({} characters left out) …{tail}", n - HEAD - TAIL)
        })
        .collect();
    Cow::Owned(lines.join("\n"))
}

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
    #[error(
        "the expression '{}' uses the variable '{name}', which has no value here",
        snippet(expression, None)
    )]
    MissingVariable {
        /// The variable.
        name: String,
        /// The expression that used it.
        expression: String,
    },
    /// An expression that should be a linear combination of given names is
    /// not.
    #[error(
        "'{}' is not a linear combination of {allowed:?}: the term '{}' is not a multiple of one of them",
        snippet(expression, None),
        snippet(term, None)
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
    #[error(
        "the basis name '{}' appears twice (positions {first} and {second})",
        snippet(name, None)
    )]
    DuplicateBasisName {
        /// The name.
        name: String,
        /// 1-based position of the first occurrence.
        first: usize,
        /// 1-based position of the second occurrence.
        second: usize,
    },
    /// A basis name is not an identifier of the expression syntax.
    #[error(
        "the basis name '{}' is not a name ([A-Za-z_][A-Za-z0-9_]*)",
        snippet(name, None)
    )]
    InvalidBasisName {
        /// The name.
        name: String,
    },
    /// A name that is not in the basis.
    #[error("'{}' is not a basis element (basis: {basis:?})", snippet(name, None))]
    UnknownBasisName {
        /// The name.
        name: String,
        /// The basis.
        basis: Vec<String>,
    },
    /// A list of basis names (an order, the inputs, ...) names an element
    /// that is not in the basis.
    #[error(
        "{what} [{}] is not valid for the basis ({}): '{}' is not a basis element",
        snippet(&given.join(","), None),
        basis.join(","),
        snippet(name, None)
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
    /// A sparse vector (the non-zero `(i, x_i)`) that is not one of the
    /// algebra: an index out of range, or indices not strictly increasing.
    #[error("{what} is not a sparse vector of the algebra of dimension {dim}: {detail}")]
    SparseVector {
        /// Which argument (e.g. `x of bracket_sparse`).
        what: &'static str,
        /// The algebra's dimension.
        dim: usize,
        /// What is wrong, with the position.
        detail: String,
    },
    /// An index of a basis element out of range.
    #[error("{what} is {index}, out of range for a basis of dimension {dim}")]
    BasisIndex {
        /// Which index (e.g. `the index i of exp_ad_sparse`).
        what: &'static str,
        /// The index.
        index: usize,
        /// The dimension.
        dim: usize,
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
    #[error(
        "unknown algebra '{}': not a built-in name ({known}) and no such file",
        snippet(name, None)
    )]
    UnknownAlgebra {
        /// The name given.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// A bad parameter of a parametrised catalogue algebra.
    #[error("'{}': {detail}", snippet(name, None))]
    CatalogueParameter {
        /// The name given.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// An error in a spec file, located by line and column.
    #[error("{file}:{line}:{column}: {message}{}", if text.is_empty() { String::new() } else { format!(" (at '{}')", snippet(text, None)) })]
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
    #[error("cannot read '{}': {reason}", snippet(file, None))]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// Division by an expression that is identically zero.
    #[error(
        "division of '{}' by an expression that is identically zero",
        snippet(expression, None)
    )]
    DivisionByZero {
        /// The dividend.
        expression: String,
    },
    /// An expression cannot be substituted for a variable that appears
    /// inside a `sin`, `cos` or `exp` atom.
    #[error(
        "cannot substitute an expression for '{variable}' in '{}': it appears inside a function",
        snippet(expression, None)
    )]
    NotSubstitutable {
        /// The expression.
        expression: String,
        /// The variable.
        variable: String,
    },
    /// An expression is not defined at a point (a denominator vanishes).
    #[error(
        "'{}' is not defined at the point {point}: its denominator vanishes there",
        snippet(expression, None)
    )]
    PoleAtPoint {
        /// The expression.
        expression: String,
        /// The point, as `name = value, ...`.
        point: String,
    },
}
