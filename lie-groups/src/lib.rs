//! # lie-groups: Lie groups in coordinates of the first and second kind
//!
//! **Status: not implemented yet** (issue "Lie groups in coordinates of the
//! first and second kind"). This crate will hold, for nilpotent algebras,
//! the exact polynomial group laws in coordinates of the first kind
//! (`g = exp(sum x_i a_i)`, BCH truncated at the step) and of the second
//! kind (`g = exp(x_1 a_1) ... exp(x_n a_n)`, product in the written order,
//! as in the paper), `Ad(g)`, the trivialised derivatives `g' g^-1` and
//! `g^-1 g'`, and conversions between the kinds; for any algebra, numeric
//! laws through a faithful matrix representation; and a small `LieGroup`
//! trait with `f64` implementations on `SVector`s.
//!
//! Nothing in it works yet; it has no public items.
