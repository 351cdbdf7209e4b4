//! # lie-systems: concrete controllable systems
//!
//! **Status: not implemented yet** (issues "Concrete controllable systems"
//! and "Exact steering"). This crate will hold the Brockett integrator, the
//! planar rigid body with two oscillators, the front-wheel kinematic car
//! with its feedback and chained coordinates, the chained form in `R^N` and
//! the unicycle, with controls, simulation, exact steering and motion
//! planning.
//!
//! Nothing in it works yet; it has no public items.
