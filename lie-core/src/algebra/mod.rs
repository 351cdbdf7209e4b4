//! Finite-dimensional Lie algebras over Q from structure constants, and
//! their structure theory.
//!
//! A Lie algebra `g` with basis `a_1..a_n` is given by its structure
//! constants, `[a_i, a_j] = sum_k c_ij^k a_k`, antisymmetric and satisfying
//! the Jacobi identity. From them: `ad`, the Killing form, the derived and
//! central series (nilpotency, solvability, step), the centre,
//! subalgebras, ideals and quotients, adapted (Malcev-type) orderings,
//! 2-cocycles of central extensions, free nilpotent algebras on a Lyndon
//! basis, and the catalogue of named algebras with their type-level forms.

pub mod catalogue;
mod cocycle;
pub mod free_nilpotent;
mod malcev;
mod named;
mod quotient;
mod series;
mod structure;

pub use cocycle::CentralExtension;
pub use named::{
    Aff1Algebra, ChainedAlgebra, HeisenbergAlgebra, KinematicCarAlgebra, NamedAlgebra,
    RigidBodyAlgebra, Se2Algebra, Sl2Algebra, So3Algebra,
};
pub use structure::{Builder, Coefficient, LieAlgebra};
