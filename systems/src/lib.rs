//! # lie-systems: concrete controllable systems
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | plan a collision-free path for the car among obstacles | [`Planner`] ([`Planner::plan`] with [`PlanOptions`], giving a [`PlanResult`] with [`PlanStats`]; progress as [`PlanProgress`]) |
//! | read, write or build a planning scene (JSON) | [`Scene`] ([`Scene::from_json`], [`Scene::parallel_parking`], [`SceneLimits`]) |
//! | query the clearance or collisions of the car's footprint | [`World`] (with [`Obstacle`], [`ObstacleKind`], [`Footprint`], [`Bounds`]) |
//! | tell why a scene or a plan was refused | [`PlanError`] ([`SceneProblem`], [`PoseProblem`], [`CollisionError`]) |
//! | draw reproducible pseudo-random numbers | [`SeededRng`] |
//!
//! Section 4 of the paper and the systems a user of it reaches for next,
//! each composed from the algebra, group and action layers of the
//! workspace:
//!
//! - [`Brockett`]: the nonholonomic integrator;
//! - [`RigidBody`]: the planar rigid body with two oscillators on
//!   `R^2 x S^1`;
//! - [`KinematicCar`]: the front-wheel driven car in physical coordinates,
//!   with the feedback and coordinates that make it the chained form, and
//!   their inverses;
//! - [`Chained`]: the chained form in `R^N`;
//! - [`Unicycle`]: the unicycle on `SE(2)`, solved by Wei–Norman quadratures
//!   and steered in closed form;
//! - [`Riccati`]: the Riccati equation as the Lie system of `sl(2, R)` on the
//!   projective line, and its integration by reduction from one, two or
//!   three particular solutions ([`riccati`]).
//!
//! [`LieSystem`] builds the whole chain (closure, action from flows,
//! Wei–Norman, exact solution) from polynomial input fields;
//! [`Controls`] reads the controls document (piecewise constant,
//! polynomial and Fourier inputs); [`simulate`] runs a system exactly or by
//! direct integration; [`plot_states`] and [`plot_car_path`] draw SVGs.
//!
//! # Examples
//!
//! The car driven through the feedback equals the chained-form solution
//! mapped back:
//!
//! ```
//! use lie_systems::{Controls, KinematicCar, Method, SimOptions, simulate};
//!
//! let car = KinematicCar::new(1.0).unwrap();
//! let u = Controls::from_json(r#"{"inputs": "chained", "segments": [{"duration": 1.0, "u": [0.5, {"poly": [0.2, -0.4]}]}]}"#).unwrap();
//! let x0 = [0.0, 0.0, 0.1, 0.0];
//! let exact = simulate(&car, &x0, &u, &SimOptions::new(Method::Exact)).unwrap();
//! let direct = simulate(&car, &x0, &u, &SimOptions::new(Method::Direct)).unwrap();
//! for (a, b) in exact.final_state().iter().zip(direct.final_state()) {
//!     assert!((a - b).abs() < 1e-9);
//! }
//! ```

pub mod batch;
pub mod brockett;
pub mod car;
pub mod chained;
pub mod controls;
pub mod error;
pub mod lie_system;
mod planning;
pub mod plot;
pub mod riccati;
pub mod rigid_body;
mod rng;
pub mod steering;
pub mod system;
pub mod unicycle;

pub use brockett::Brockett;
pub use car::{CarGeometry, KinematicCar, chained_coordinates, new_input_fields};
pub use chained::Chained;
pub use controls::{ControlSegment, Controls, Input, InputKind};
pub use error::SystemError;
pub use lie_system::LieSystem;
pub use planning::{
    Bounds, CollisionError, Footprint, Obstacle, ObstacleKind, PlanError, PlanOptions,
    PlanProgress, PlanResult, PlanStats, Planner, PoseProblem, Scene, SceneLimits, SceneProblem,
    World,
};
pub use plot::{plot_car_path, plot_states};
pub use riccati::Riccati;
pub use rigid_body::{RigidBody, wrap_angle};
pub use rng::SeededRng;
pub use steering::{SteerOptions, SteerResult, Steerer, SystemSteerer};
pub use system::{
    ClosedFormSteering, ControlSystem, Feedback, Method, SimOptions, Trajectory, sample_times,
    simulate, state_distance,
};
pub use unicycle::{Unicycle, UnicycleAction};

/// The system with a command-line name: `brockett`, `rigid-body`,
/// `kinematic-car` (with wheelbase `l`), `chained:N`, `unicycle`, `riccati`.
///
/// # Errors
///
/// [`SystemError::Unsupported`] for an unknown name or bad parameter.
pub fn system_by_name(name: &str, wheelbase: f64) -> Result<Box<dyn ControlSystem>, SystemError> {
    Ok(match name {
        "brockett" => Box::new(Brockett::new()),
        "rigid-body" => Box::new(RigidBody::new()),
        "kinematic-car" => Box::new(KinematicCar::new(wheelbase)?),
        "unicycle" => Box::new(Unicycle),
        "riccati" => Box::new(Riccati),
        other => match other.strip_prefix("chained:") {
            Some(n) => {
                let n: usize = n.parse().map_err(|_| {
                    SystemError::Unsupported(format!("'{other}': N must be an integer"))
                })?;
                Box::new(Chained::new(n)?)
            }
            None => {
                return Err(SystemError::Unsupported(format!(
                    "unknown system '{other}' (known: brockett, rigid-body, kinematic-car, chained:N, unicycle, riccati)"
                )));
            }
        },
    })
}
