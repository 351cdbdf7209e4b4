//! # lie-systems: concrete controllable systems
//!
//! Section 4 of the paper and the systems a user of it reaches for next,
//! each composed from the algebra, group and action layers of the
//! workspace.
//!
//! ## Start here
//!
//! | I want to … | start at … |
//! |---|---|
//! | pick a system by its command-line name | [`system_by_name`] |
//! | a system from a name or a spec file, with `--param` values | [`resolve_system`], [`SpecSystem`] ([`SpecSystem::algebra`], with progress and Ctrl-C [`SpecSystem::algebra_with`], [`SpecSystem::feedback_matrix`]) |
//! | use the Brockett integrator | [`Brockett`] |
//! | use the planar rigid body with two oscillators (`R^2 x S^1`) | [`RigidBody`] |
//! | use the kinematic car, its feedback and chained coordinates | [`KinematicCar`], [`CarGeometry`], [`chained_coordinates`], [`new_input_fields`] |
//! | use the chained form in `R^N` (its spec generated) | [`Chained`], [`Chained::spec_text`] |
//! | use the unicycle on `SE(2)` and its action | [`Unicycle`], [`UnicycleAction`] |
//! | solve the Riccati equation on the projective line | [`Riccati`], the area [`riccati`] |
//! | points of `RP^1` and Möbius maps | [`riccati::ProjectivePoint`], [`riccati::Mobius`], [`riccati::cross_ratio`] |
//! | the action of `SL(2, R)`, its generator and exponential | [`riccati::MobiusAction`], [`riccati::generator`], [`riccati::exp_trace_free`], [`riccati::input_fields`] |
//! | Riccati coefficients, particular solutions, direct integration | [`riccati::Coefficients`], [`riccati::ParticularSolution`], [`riccati::ProjectivePath`], [`riccati::integrate_projective`] |
//! | the general solution from particular ones (reduction) | [`riccati::GeneralSolution`], [`riccati::ReductionOptions`], [`riccati::solution_defect`] |
//! | check the superposition formulas against integration | [`riccati::SuperpositionReport`], [`riccati::superposition_check`], [`riccati::pole_example`] |
//! | build a Lie system from polynomial input fields | [`LieSystem`] |
//! | write my own system | [`ControlSystem`], [`Domain`], [`Exact`], [`Feedback`], [`ClosedForm`], [`ClosedFormSteering`], [`RhsError`] |
//! | describe where a system lives (angles, intervals) | [`Domain`], [`Constraint`], [`DomainViolation`] |
//! | read or write a controls document | [`Controls`], [`ControlSegment`], [`Input`], [`InputKind`], [`ControlsError`] |
//! | simulate exactly or by direct integration | [`simulate`], [`SimOptions`], [`Method`], [`Trajectory`], [`sample_times`] |
//! | show a simulation's progress, stop it | [`SimOptions::with_progress`] ([`lie_core::Progress`], [`SystemError::Interrupted`]) |
//! | steer exactly to a goal | [`steer`], [`Steerer`], [`SteerOptions`], [`SteerResult`], [`LieSystemSteerer`] |
//! | the steering controls in the physical inputs (through the feedback) | [`physical_controls`] |
//! | know the limits checked before the work | [`MAX_SAMPLE_VALUES`] ([`SimOptions::max_sample_values`]), [`Controls::MAX_SEGMENTS`], [`Scene::MAX_OBSTACLES`], [`Scene::MAX_MAGNITUDE`], [`PlanOptions::MAX_ITERATIONS`]; errors [`SystemError::Limit`], [`SystemError::NonFinite`], [`SystemError::SteeringInexact`] |
//! | steer with minimum energy `int |u|^2` (Pontryagin, shooting, Dido for Brockett) | [`steer_optimal`], [`OptimalSteerer`], [`OptimalOptions`], [`OptimalResult`], [`LocalOptimality`] |
//! | the energy of a controls document | [`control_energy`] |
//! | tabulate extremals of the chained form (the atlas that starts the shooting, [`OptimalOptions::atlas`]) | [`chained_atlas`], [`AtlasEntry`], [`CHAINED_ATLASES`] |
//! | the rigid body's optimal problem reduced by the centre (`G_4 / Z = H(3)`) | [`reduced_rigid_body`], [`ReducedSolution`] |
//! | propagate many trajectories in parallel | the namespace [`batch`]: [`batch::final_state`], [`batch::final_states`], [`batch::final_states_in`], [`batch::pool`] |
//! | compare states with angles | [`wrap_angle`], [`state_difference`], [`state_distance`] |
//! | plan a collision-free path for the car among obstacles | [`Planner`] ([`Planner::plan`] with [`PlanOptions`]: the [`Objective`], the [`Standstill`] rule, the steering-rate bound; giving a [`PlanResult`] with [`PathQuality`] and [`PlanStats`]; progress as [`PlanProgress`]; a path across charts re-checked by [`Planner::recheck_legs`], its end by [`Planner::endpoint_legs`]) |
//! | plan for another car-like vehicle (the unicycle, the car with a trailer, a spec file in chained form) | [`Vehicle`] ([`Vehicle::new`], [`VehicleKind`], its states [`VehicleState`]; a scene's `vehicle` field) |
//! | read, write or build a planning scene (JSON) | [`Scene`] ([`Scene::from_json`], [`Scene::parallel_parking`], [`SceneLimits`]) |
//! | query the clearance or collisions of the car's footprint | [`World`] (with [`Obstacle`], [`ObstacleKind`], [`Footprint`], [`Bounds`]) |
//! | tell why a scene or a plan was refused | [`PlanError`] ([`SceneProblem`], [`PoseProblem`], [`CollisionError`]) |
//! | draw reproducible pseudo-random numbers | [`SeededRng`] |
//! | draw SVG plots | [`plot_states`], [`plot_car_path`] (the gear of each sample: [`gears`]) |
//! | handle errors | [`SystemError`], [`ParameterError`], [`NoExact`] |
//!
//! ## States with angle coordinates
//!
//! An angle on `S^1` is represented in `(-pi, pi]` ([`wrap_angle`]); the
//! difference of two states reduces its periodic coordinates modulo `2 pi`
//! ([`state_difference`]) and the distance is the largest component
//! ([`state_distance`]), so that `pi - eps` and `-pi + eps` are `2 eps`
//! apart.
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
mod domain;
mod error;
mod gauss;
mod lie_system;
mod models;
mod optimal;
mod planning;
mod plot;
pub mod riccati;
mod rng;
mod simulate;
mod state;
mod steering;
mod svd;
mod system;

pub use domain::{Constraint, Domain, DomainViolation};
pub use error::{NoExact, ParameterError, SystemError};
pub use lie_reduction::{ControlSegment, Controls, ControlsError, Input, InputKind};
pub use lie_system::LieSystem;
pub use models::{
    Brockett, CarGeometry, Chained, KinematicCar, Riccati, RigidBody, SpecSystem, Unicycle,
    UnicycleAction, chained_coordinates, new_input_fields,
};
pub use optimal::{
    AtlasEntry, CHAINED_ATLASES, LocalOptimality, OptimalOptions, OptimalResult, OptimalSteerer,
    ReducedSolution, chained_atlas, control_energy, reduced_rigid_body, steer_optimal,
};
pub use planning::{
    Bounds, CollisionError, Footprint, Objective, Obstacle, ObstacleKind, PathQuality, PlanError,
    PlanOptions, PlanProgress, PlanResult, PlanStats, Planner, PoseProblem, Scene, SceneLimits,
    SceneProblem, Standstill, World,
};
pub use planning::{Vehicle, VehicleKind, VehicleState};
pub use plot::{gears, plot_car_path, plot_states};
pub use rng::SeededRng;
pub use simulate::{MAX_SAMPLE_VALUES, Method, SimOptions, Trajectory, sample_times, simulate};
pub use state::{state_difference, state_distance, wrap_angle};
pub use steering::{
    LieSystemSteerer, SteerOptions, SteerResult, Steerer, physical_controls, steer,
};
pub use system::{ClosedForm, ClosedFormSteering, ControlSystem, Exact, Feedback, RhsError};

/// The system with a command-line name: `brockett`, `rigid-body`,
/// `kinematic-car` (with wheelbase `l`), `chained:N`, `unicycle`, `riccati`.
///
/// # Errors
///
/// [`SystemError::UnknownSystem`] for an unknown name,
/// [`SystemError::Parameter`] for a bad parameter (`N`, the wheelbase).
///
/// # Examples
///
/// ```
/// use lie_systems::{SystemError, system_by_name};
///
/// assert_eq!(system_by_name("chained:5", 1.0).unwrap().state_names().len(), 5);
/// assert!(matches!(system_by_name("car", 1.0), Err(SystemError::UnknownSystem { .. })));
/// ```
pub fn system_by_name(name: &str, wheelbase: f64) -> Result<Box<dyn ControlSystem>, SystemError> {
    Ok(match name {
        "brockett" => Box::new(Brockett::new()),
        "rigid-body" => Box::new(RigidBody::new()),
        "kinematic-car" => Box::new(KinematicCar::new(wheelbase)?),
        "unicycle" => Box::new(Unicycle),
        "riccati" => Box::new(Riccati),
        other => match other.strip_prefix("chained:") {
            Some(n) => {
                let n: usize = n
                    .parse()
                    .map_err(|_| ParameterError::ChainedNotInteger(other.into()))?;
                Box::new(Chained::new(n)?)
            }
            None => {
                return Err(SystemError::UnknownSystem { name: other.into() });
            }
        },
    })
}

/// The system of a command-line argument: a built-in name
/// ([`system_by_name`], the car with wheelbase `wheelbase`) or the path
/// of a spec file ([`SpecSystem::from_file`]) with parameter values
/// `params` (as `--param NAME=VALUE` gives them,
/// [`lie_core::SpecParameter::parse_assignment`]).
///
/// # Errors
///
/// [`SystemError::UnknownSystem`] for a name that is neither built in nor
/// a file; the errors of [`system_by_name`] and [`SpecSystem::new`];
/// [`lie_core::Error::Spec`] for parameters given to a built-in system.
///
/// # Examples
///
/// ```
/// use lie_systems::{SystemError, resolve_system};
///
/// assert_eq!(resolve_system("brockett", 1.0, &[]).unwrap().state_names().len(), 3);
/// assert!(matches!(resolve_system("no-such.toml", 1.0, &[]), Err(SystemError::UnknownSystem { .. })));
/// ```
pub fn resolve_system(
    name_or_path: &str,
    wheelbase: f64,
    params: &[(String, lie_core::Rational)],
) -> Result<Box<dyn ControlSystem>, SystemError> {
    match system_by_name(name_or_path, wheelbase) {
        Err(SystemError::UnknownSystem { .. }) if std::path::Path::new(name_or_path).is_file() => {
            Ok(Box::new(SpecSystem::from_file(
                std::path::Path::new(name_or_path),
                params,
            )?))
        }
        Ok(_) if !params.is_empty() => Err(lie_core::Error::Spec {
            file: "the command line".into(),
            line: 1,
            column: 1,
            text: params[0].0.clone(),
            message: format!(
                "the built-in system '{name_or_path}' takes no --param (the car's wheelbase is --wheelbase); parameters belong to spec files"
            ),
        }
        .into()),
        other => other,
    }
}
