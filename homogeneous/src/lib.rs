//! # lie-homogeneous: actions, vector fields, Lie closure, quotients
//!
//! **Status: not implemented yet** (issue "Homogeneous spaces"). This crate
//! will hold polynomial vector fields and their brackets
//! `[X,Y]^i = X^j d_j Y^i - Y^j d_j X^i`, the Lie closure of a set of input
//! fields, left actions `Phi: G x M -> M` with their fundamental vector
//! fields `X_a(x) = d/dt Phi(exp(-t a_a), x)` (Section 2 of the paper),
//! actions recovered by integrating and composing flows (as the paper does
//! for (accion_rb_two_oscil_coord_can_2nd_class)), and quotients `G/H`.
//!
//! Nothing in it works yet; it has no public items.
