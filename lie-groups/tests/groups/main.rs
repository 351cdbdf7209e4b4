//! The tests of `lie-groups`, one binary (one link of the dependency tree):
//! the group axioms of every group law and the error paths.

mod group_axioms;
mod group_errors;
