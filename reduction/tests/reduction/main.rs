//! The tests of `lie-reduction`, one binary (one link of the dependency
//! tree): its properties, the group integrators and the fuzzer.

mod fuzz;
mod group_integrators;
mod reduction_properties;
mod scaling;
