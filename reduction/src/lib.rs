//! # lie-reduction: the Wei–Norman method and the reduction theorem
//!
//! **Status: not implemented yet** (issue "Wei–Norman method and the
//! reduction theorem"). This crate will derive the Wei–Norman system from
//! the fundamental expression (eq_met_WN) of the paper, integrate it by
//! quadratures for solvable algebras and numerically otherwise, and
//! implement Theorem 1 (teor_reduccion): the reduction of a Lie system on
//! `G` to one on a subgroup `H` given a solution on `G/H`.
//!
//! Nothing in it works yet; it has no public items.
