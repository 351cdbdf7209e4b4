//! The tests of `lie-reduction`, one binary (one link of the dependency
//! tree): its properties, the group integrators, the fuzzer, the work
//! estimates and scaling (the reduction's interruption is tested with the
//! other long work's, in `lie-systems`).

mod estimates;
mod fuzz;
mod group_integrators;
mod reduction_properties;
mod scaling;
