//! Exact arithmetic over Q: rationals that never overflow, and linear
//! algebra on `Q^n` (row reduction, kernels, subspaces).
//!
//! Every structure constant, polynomial coefficient and group law of the
//! workspace is a [`Rational`]; the structure theory of a Lie algebra
//! (spans of brackets, centres, intersections, quotients) is linear algebra
//! over Q, decided exactly by Gauss–Jordan elimination.

pub mod linalg;
mod rational;
mod subspace;

pub(crate) use rational::MAX_NUMBER_DIGITS;
pub use rational::{ParseRationalError, Rational};
pub use subspace::{SparseVector, Subspace};
