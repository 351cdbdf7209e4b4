//! The tests of `lie-reduction`, one binary (one link of the dependency
//! tree): its properties, the group integrators, the fuzzer, scaling and
//! interruption.

mod estimates;
mod fuzz;
mod group_integrators;
mod interrupt;
mod reduction_properties;
mod scaling;
