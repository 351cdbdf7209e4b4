//! Motion planning for the kinematic car (and other car-like vehicles,
//! [`Vehicle`]) among obstacles: the scene
//! ([`Scene`], its JSON), the collision world by parry ([`World`]), and
//! [`Planner`], a lattice search over primitives a car follows and
//! RRT-Connect over exact steering, whose every local path is certified
//! collision-free along its whole swept area (see [`Planner`] for the
//! mathematics).
//!
//! The files follow the planner's steps: `scene` (the JSON), `collision`
//! (the parry boundary), `local` (local paths: chained-form polynomial
//! trajectories), `certify` (the rigorous bound along a local path),
//! `vehicle` (the car-like systems: chained and physical states, bodies,
//! bounds), `lattice` (the A* search over primitives), `search` (RRT-Connect and
//! shortening), `planner` (construction and the
//! queries on a path).

mod certify;
mod chart;
mod collision;
mod error;
mod lattice;
mod local;
mod manoeuvre;
mod objective;
mod planner;
mod scene;
mod search;
mod vehicle;

pub use collision::{Bounds, CollisionError, Footprint, Obstacle, ObstacleKind, World};
pub use error::{PlanError, PoseProblem, SceneProblem};
pub use objective::{Objective, PathQuality, Standstill};
pub use planner::Planner;
pub use scene::{Scene, SceneLimits};
pub use search::{PlanOptions, PlanProgress, PlanResult, PlanStats};
pub use vehicle::{Vehicle, VehicleKind, VehicleState};
