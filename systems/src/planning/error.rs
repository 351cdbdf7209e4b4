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
    #[error("scene field `{field}`: {detail}")]
    Scene {
        /// The field, e.g. `obstacles[2].polygon.points`.
        field: String,
        /// What is wrong.
        detail: String,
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
    #[error("the {what} pose {pose:?} {detail}")]
    Pose {
        /// `start` or `goal`.
        what: String,
        /// The pose `(x, y, theta, phi)`.
        pose: [f64; 4],
        /// What is wrong with it.
        detail: String,
    },
    /// [`crate::PlanOptions::margin`] is negative or not finite.
    #[error("planner option: margin must be >= 0 (got {0})")]
    InvalidMargin(f64),
    /// [`crate::PlanOptions::step`] is not positive or not finite.
    #[error("planner option: step must be positive (got {0})")]
    InvalidStep(f64),
    /// An error of the systems layer (steering, simulation, plotting).
    #[error(transparent)]
    System(#[from] SystemError),
}

/// [`PlanError::Scene`] for `field`.
pub(super) fn scene_err(field: &str, detail: impl Into<String>) -> PlanError {
    PlanError::Scene {
        field: field.into(),
        detail: detail.into(),
    }
}

/// [`PlanError::Geometry`] for `field`.
pub(super) fn geometry_err(field: &str) -> impl FnOnce(CollisionError) -> PlanError + '_ {
    move |source| PlanError::Geometry {
        field: field.into(),
        source,
    }
}
