//! The paper reproduced, and the cross-crate tests, one binary (one link of
//! the dependency tree): algebras, groups, homogeneous spaces, Wei–Norman,
//! systems, the beyond-nilpotent closed forms and propagation speed paths.

mod beyond_nilpotent;
mod paper_algebras;
mod paper_groups;
mod paper_homogeneous;
mod paper_systems;
mod paper_wei_norman;
mod propagation_speed_paths;
