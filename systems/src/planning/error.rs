//! The error type of scene parsing and planning.

use crate::SystemError;

use super::collision::CollisionError;

/// Errors of scene parsing and planning.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The scene is not valid JSON.
    #[error("the scene is not valid JSON (line {line}, column {column}): {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field of the scene is missing or wrong.
    #[error("scene field `{field}`: {problem}")]
    Scene {
        /// The field, e.g. `obstacles[2].polygon.points`.
        field: String,
        /// What is wrong.
        problem: SceneProblem,
    },
    /// An obstacle or the bounds of the scene are not valid geometry.
    #[error("scene field `{field}`: {source}")]
    Geometry {
        /// The field, e.g. `obstacles[2].polygon.points` or `bounds`.
        field: String,
        /// What is wrong with the geometry.
        source: CollisionError,
    },
    /// The start or the goal cannot be used (in collision, outside the
    /// bounds or the limits).
    #[error("the {what} pose {pose:?} {problem}")]
    Pose {
        /// `start` or `goal`.
        what: &'static str,
        /// The pose (the vehicle's state, e.g. `(x, y, theta, phi)`).
        pose: Vec<f64>,
        /// What is wrong with it.
        problem: PoseProblem,
    },
    /// [`crate::PlanOptions::margin`] is negative or not finite.
    #[error("planner option: margin must be >= 0 (got {0})")]
    InvalidMargin(f64),
    /// [`crate::PlanOptions::step`] is not positive or not finite.
    #[error("planner option: step must be positive (got {0})")]
    InvalidStep(f64),
    /// [`crate::PlanOptions::max_iterations`] above
    /// [`crate::PlanOptions::MAX_ITERATIONS`] (each iteration may add a
    /// node to the trees, which are kept in memory).
    #[error(
        "planner option: {0} iterations exceed the limit of {limit} (the trees are kept in memory); use a smaller --max-iterations, or a coarser scene",
        limit = crate::PlanOptions::MAX_ITERATIONS
    )]
    InvalidIterations(usize),
    /// [`crate::PlanOptions::lattice_expansions`] is above
    /// [`crate::PlanOptions::MAX_ITERATIONS`].
    #[error(
        "planner option: {0} lattice expansions exceed the limit of {limit} (the poses are kept in memory); use a smaller --lattice-expansions",
        limit = crate::PlanOptions::MAX_ITERATIONS
    )]
    InvalidExpansions(usize),
    /// [`crate::PlanOptions::max_steering_rate`] is not positive or not
    /// finite.
    #[error("planner option: the steering rate bound must be positive (got {0} rad/m)")]
    InvalidSteeringRate(f64),
    /// A weight of [`crate::PlanOptions::objective`] is negative or not
    /// finite.
    #[error("planner option: the objective's {name} must be >= 0 (got {value})")]
    InvalidObjective {
        /// `cusp_penalty` or `steering_weight`.
        name: &'static str,
        /// The weight.
        value: f64,
    },
    /// An error of the systems layer (steering, simulation, plotting).
    #[error(transparent)]
    System(#[from] SystemError),
}

/// What is wrong with a field of the scene ([`PlanError::Scene`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneProblem {
    /// A required field is missing.
    #[error("missing")]
    Missing,
    /// A field the scene format does not have.
    #[error("unknown field (known: {})", known.join(", "))]
    UnknownField {
        /// The fields known at that place.
        known: &'static [&'static str],
    },
    /// A value of the wrong kind.
    #[error("expected {expected}, got {found}")]
    WrongType {
        /// What was expected, e.g. `a finite number`.
        expected: &'static str,
        /// The JSON found.
        found: String,
    },
    /// A list of numbers of the wrong length.
    #[error("expected {expected} numbers, got {found}")]
    Dimension {
        /// The length expected.
        expected: usize,
        /// The JSON found (a value that is no list, or its length).
        found: String,
    },
    /// A size that must be positive.
    #[error("must be positive (got {value})")]
    NotPositive {
        /// The value.
        value: f64,
    },
    /// A rear overhang outside `[0, length)`.
    #[error("must be in [0, length) = [0, {length}) (got {value})")]
    RearOverhang {
        /// The car's length.
        length: f64,
        /// The overhang.
        value: f64,
    },
    /// A limit on `|phi|` or `|theta|` outside `(0, pi/2)`.
    #[error("must be in (0, pi/2) (got {value})")]
    AngleLimit {
        /// The limit.
        value: f64,
    },
    /// An obstacle that is not exactly one of the known shapes.
    #[error("expected exactly one of {{\"cuboid\": ..}}, {{\"ball\": ..}}, {{\"polygon\": ..}}")]
    NotOneShape,
    /// An obstacle of a shape the format does not have.
    #[error("unknown obstacle (known: cuboid, ball, polygon)")]
    UnknownShape,
    /// Polygon points that are not a list.
    #[error("expected a list of [x, y] points")]
    NotAPointList,
    /// A number beyond the magnitude a scene may have
    /// ([`crate::Scene::MAX_MAGNITUDE`]).
    #[error(
        "|{value}| exceeds the limit of {limit:e} on coordinates and sizes (geometry beyond it loses the car's size to rounding); rescale the scene"
    )]
    TooLarge {
        /// The value.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// A vehicle system that is neither built in nor a spec file.
    #[error("unknown system: neither a built-in vehicle ({}) nor a spec file", known.join(", "))]
    UnknownSystem {
        /// The built-in vehicles.
        known: &'static [&'static str],
    },
    /// The vehicle's spec file does not give a system (its error).
    #[error("{message}")]
    Spec {
        /// The spec's error.
        message: String,
    },
    /// The vehicle's system has no `lie_form` in chained form of a
    /// vehicle's shape ([`crate::Vehicle`]).
    #[error("the planner needs a lie_form in chained form: {reason}")]
    NotChained {
        /// Why not.
        reason: String,
    },
    /// A wheelbase that contradicts the vehicle spec's.
    #[error(
        "{value} is not the wheelbase {spec} of the vehicle's spec (set the spec's parameter in vehicle.parameters, or leave car.wheelbase out)"
    )]
    Wheelbase {
        /// The wheelbase given.
        value: f64,
        /// The spec's.
        spec: f64,
    },
    /// A parameter of the vehicle's spec that the scene does not give (a
    /// wheelbase or hitch length has no default).
    #[error(
        "missing: the vehicle's spec parameter `{name}` has no default in a scene; give it in vehicle.parameters (the car's wheelbase also as car.wheelbase)"
    )]
    Required {
        /// The parameter's name in the spec.
        name: String,
    },
    /// More obstacles than [`crate::Scene::MAX_OBSTACLES`].
    #[error(
        "{count} obstacles exceed the limit of {limit} (each is tested at every collision check); merge obstacles or crop the scene"
    )]
    TooManyObstacles {
        /// The number given.
        count: usize,
        /// The limit.
        limit: usize,
    },
}

/// What is wrong with a start or goal pose ([`PlanError::Pose`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PoseProblem {
    /// `|phi|` above the scene's limit.
    #[error("is outside the limits: |phi| = {value} > phi_max = {max}")]
    Phi {
        /// `|phi|` of the pose.
        value: f64,
        /// The limit `phi_max`.
        max: f64,
    },
    /// The goal's heading turned from the start's by more than the
    /// planner's charts can turn: at most four legs, each turning it by at
    /// most `1.5 theta_max` (when an end is outside the scene's own chart,
    /// `|theta| > theta_max`).
    #[error(
        "turns the heading by {value} rad from the start's, more than the {max} rad the charts of theta_max can turn"
    )]
    Turn {
        /// `|theta_goal - theta_start|`.
        value: f64,
        /// The largest turn, `4 x 1.5 theta_max`.
        max: f64,
    },
    /// The footprint leaves the bounds.
    #[error("puts the footprint outside the bounds {min:?}..{max:?}")]
    OutsideBounds {
        /// The lower left corner of the bounds.
        min: [f64; 2],
        /// The upper right corner of the bounds.
        max: [f64; 2],
    },
    /// The footprint touches or overlaps an obstacle or the boundary.
    #[error("is in collision with {}", obstacle.map_or("the boundary".to_string(), |k| format!("obstacle {k}")))]
    Collision {
        /// The obstacle's index in the scene (`None`: the boundary).
        obstacle: Option<usize>,
    },
}

/// [`PlanError::Scene`] for `field`.
pub(super) fn scene_err(field: &str, problem: SceneProblem) -> PlanError {
    PlanError::Scene {
        field: field.into(),
        problem,
    }
}

/// [`PlanError::Geometry`] for `field`.
pub(super) fn geometry_err(field: &str) -> impl FnOnce(CollisionError) -> PlanError + '_ {
    move |source| PlanError::Geometry {
        field: field.into(),
        source,
    }
}
