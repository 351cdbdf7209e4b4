//! Collision geometry for the kinematic car, by parry2d-f64: obstacles,
//! the car's footprint, the workspace bounds and the [`World`] answering
//! clearance and intersection queries (see [`World`]).

use nalgebra::{Isometry2, Vector2};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape};

use crate::CarGeometry;

/// Invalid collision geometry: an obstacle or workspace that cannot be
/// built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionError {
    /// A coordinate, size or angle that is not finite.
    #[error("{what} must be finite")]
    NonFinite {
        /// The values, e.g. `center and radius`.
        what: &'static str,
    },
    /// A cuboid with a half extent `<= 0`.
    #[error("half_extents must be positive (got {half_extents:?})")]
    NonPositiveHalfExtents {
        /// The half extents given.
        half_extents: [f64; 2],
    },
    /// A ball with a radius `<= 0`.
    #[error("the radius must be positive (got {radius})")]
    NonPositiveRadius {
        /// The radius given.
        radius: f64,
    },
    /// A polygon with fewer than three vertices.
    #[error("a polygon needs at least 3 points (got {found})")]
    TooFewPoints {
        /// The number of vertices given.
        found: usize,
    },
    /// A polygon of zero area.
    #[error("the polygon is degenerate (zero area)")]
    ZeroArea,
    /// A polygon whose vertices are collinear.
    #[error("the polygon is degenerate (its points are collinear)")]
    Collinear,
    /// A polygon that turns the other way at a vertex.
    #[error(
        "the polygon is not convex (it turns the other way at point {point} of {count}, {at:?})"
    )]
    NotConvex {
        /// The 1-based vertex.
        point: usize,
        /// The number of vertices.
        count: usize,
        /// The vertex.
        at: [f64; 2],
    },
    /// A polygon whose edges wind around more than once.
    #[error("the polygon is not simple (its edges wind around more than once)")]
    NotSimple,
    /// Bounds with `min >= max` in a coordinate.
    #[error("bounds: min {min:?} must be below max {max:?} in x and in y")]
    EmptyBounds {
        /// The lower left corner given.
        min: [f64; 2],
        /// The upper right corner given.
        max: [f64; 2],
    },
}

/// Parry's pose of a nalgebra isometry (glamx's `nalgebra` conversion).
fn to_pose(iso: &Isometry2<f64>) -> Pose {
    Pose::from(*iso)
}

/// The nalgebra isometry of a parry pose.
fn from_pose(pose: &Pose) -> Isometry2<f64> {
    Isometry2::from(*pose)
}

/// The isometry of a planar pose `(x, y, angle)`.
fn isometry(x: f64, y: f64, angle: f64) -> Isometry2<f64> {
    Isometry2::new(Vector2::new(x, y), angle)
}

fn vector(p: [f64; 2]) -> Vector {
    Vector::new(p[0], p[1])
}

/// The kind and parameters of an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub enum ObstacleKind {
    /// A rectangle: center, half extents along its own axes, rotation angle.
    Cuboid {
        /// The center.
        center: [f64; 2],
        /// The half extents (positive).
        half_extents: [f64; 2],
        /// The rotation angle (radians, counter clockwise).
        angle: f64,
    },
    /// A disc.
    Ball {
        /// The center.
        center: [f64; 2],
        /// The radius (positive).
        radius: f64,
    },
    /// A convex polygon (vertices counter clockwise after validation).
    Polygon {
        /// The vertices.
        points: Vec<[f64; 2]>,
    },
}

#[derive(Clone, Debug)]
enum ObstacleShape {
    Cuboid(Cuboid),
    Ball(Ball),
    Polygon(ConvexPolygon),
}

/// A validated obstacle with its parry shape and pose.
#[derive(Clone, Debug)]
pub struct Obstacle {
    kind: ObstacleKind,
    shape: ObstacleShape,
    pose: Pose,
    /// Bounding circle: center and radius.
    circle: ([f64; 2], f64),
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Obstacle {
    /// A rectangle with `center`, positive `half_extents` and rotation `angle`.
    ///
    /// # Errors
    ///
    /// [`CollisionError::NonFinite`] for non-finite values,
    /// [`CollisionError::NonPositiveHalfExtents`].
    pub fn cuboid(
        center: [f64; 2],
        half_extents: [f64; 2],
        angle: f64,
    ) -> Result<Obstacle, CollisionError> {
        if !finite(&center) || !finite(&half_extents) || !angle.is_finite() {
            return Err(CollisionError::NonFinite {
                what: "center, half_extents and angle",
            });
        }
        if half_extents.iter().any(|&h| h <= 0.0) {
            return Err(CollisionError::NonPositiveHalfExtents { half_extents });
        }
        Ok(Obstacle {
            kind: ObstacleKind::Cuboid {
                center,
                half_extents,
                angle,
            },
            shape: ObstacleShape::Cuboid(Cuboid::new(vector(half_extents))),
            pose: to_pose(&isometry(center[0], center[1], angle)),
            circle: (center, half_extents[0].hypot(half_extents[1])),
        })
    }

    /// A disc with `center` and positive `radius`.
    ///
    /// # Errors
    ///
    /// [`CollisionError::NonFinite`] for non-finite values,
    /// [`CollisionError::NonPositiveRadius`].
    pub fn ball(center: [f64; 2], radius: f64) -> Result<Obstacle, CollisionError> {
        if !finite(&center) || !radius.is_finite() {
            return Err(CollisionError::NonFinite {
                what: "center and radius",
            });
        }
        if radius <= 0.0 {
            return Err(CollisionError::NonPositiveRadius { radius });
        }
        Ok(Obstacle {
            kind: ObstacleKind::Ball { center, radius },
            shape: ObstacleShape::Ball(Ball::new(radius)),
            pose: to_pose(&isometry(center[0], center[1], 0.0)),
            circle: (center, radius),
        })
    }

    /// A convex polygon from its vertices in order (either orientation).
    ///
    /// # Errors
    ///
    /// [`CollisionError::TooFewPoints`] for fewer than three vertices,
    /// [`CollisionError::NonFinite`], [`CollisionError::NotConvex`],
    /// [`CollisionError::NotSimple`], and for a degenerate polygon
    /// [`CollisionError::ZeroArea`] or [`CollisionError::Collinear`].
    pub fn polygon(points: &[[f64; 2]]) -> Result<Obstacle, CollisionError> {
        if points.len() < 3 {
            return Err(CollisionError::TooFewPoints {
                found: points.len(),
            });
        }
        if points.iter().any(|p| !finite(p)) {
            return Err(CollisionError::NonFinite {
                what: "every point",
            });
        }
        let n = points.len();
        let scale = points
            .iter()
            .flat_map(|p| p.iter())
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let area2: f64 = (0..n)
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % n]);
                p[0] * q[1] - p[1] * q[0]
            })
            .sum();
        if area2.abs() <= 1e-12 * scale * scale {
            return Err(CollisionError::ZeroArea);
        }
        let sign = area2.signum();
        // Convex and simple: every turn has the orientation's sign and the
        // edges wind around once.
        let mut winding = 0.0;
        for i in 0..n {
            let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            let cross = u[0] * v[1] - u[1] * v[0];
            if cross * sign < -1e-12 * scale * scale {
                return Err(CollisionError::NotConvex {
                    point: (i + 1) % n + 1,
                    count: n,
                    at: b,
                });
            }
            winding += cross.atan2(u[0] * v[0] + u[1] * v[1]);
        }
        if (winding.abs() - std::f64::consts::TAU).abs() > 1e-6 {
            return Err(CollisionError::NotSimple);
        }
        let mut ccw: Vec<[f64; 2]> = points.to_vec();
        if sign < 0.0 {
            ccw.reverse();
        }
        let poly = ConvexPolygon::from_convex_polyline(ccw.iter().map(|&p| vector(p)).collect())
            .ok_or(CollisionError::Collinear)?;
        let c = [
            ccw.iter().map(|p| p[0]).sum::<f64>() / n as f64,
            ccw.iter().map(|p| p[1]).sum::<f64>() / n as f64,
        ];
        let r = ccw
            .iter()
            .fold(0.0f64, |m, p| m.max((p[0] - c[0]).hypot(p[1] - c[1])));
        Ok(Obstacle {
            kind: ObstacleKind::Polygon { points: ccw },
            shape: ObstacleShape::Polygon(poly),
            pose: Pose::IDENTITY,
            circle: (c, r),
        })
    }

    /// The kind and parameters.
    pub fn kind(&self) -> &ObstacleKind {
        &self.kind
    }

    /// The parry shape.
    pub fn shape(&self) -> &dyn Shape {
        match &self.shape {
            ObstacleShape::Cuboid(s) => s,
            ObstacleShape::Ball(s) => s,
            ObstacleShape::Polygon(s) => s,
        }
    }

    /// The pose of the shape, as a nalgebra isometry.
    pub fn isometry(&self) -> Isometry2<f64> {
        from_pose(&self.pose)
    }

    /// The outline as a polygon (a ball as a 48-gon), for plots.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        match &self.kind {
            ObstacleKind::Cuboid {
                center,
                half_extents,
                angle,
            } => {
                let (s, c) = angle.sin_cos();
                let [hx, hy] = *half_extents;
                [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                    .iter()
                    .map(|&(a, b)| (center[0] + c * a - s * b, center[1] + s * a + c * b))
                    .collect()
            }
            ObstacleKind::Ball { center, radius } => (0..48)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / 48.0;
                    (center[0] + radius * t.cos(), center[1] + radius * t.sin())
                })
                .collect(),
            ObstacleKind::Polygon { points } => points.iter().map(|p| (p[0], p[1])).collect(),
        }
    }
}

/// The car's footprint as a parry cuboid relative to the rear axle.
#[derive(Clone, Debug)]
pub struct Footprint {
    geometry: CarGeometry,
    cuboid: Cuboid,
    /// Offset of the rectangle's center ahead of the rear axle.
    offset: f64,
    reach: f64,
}

impl Footprint {
    /// The footprint of `geometry`: the `length x width` rectangle starting
    /// `rear_overhang` behind the rear axle.
    pub fn new(geometry: &CarGeometry) -> Footprint {
        let (l, w, r) = (geometry.length, geometry.width, geometry.rear_overhang);
        let front = (l - r).abs().max(r.abs());
        Footprint {
            geometry: *geometry,
            cuboid: Cuboid::new(Vector::new(l / 2.0, w / 2.0)),
            offset: l / 2.0 - r,
            reach: front.hypot(w / 2.0),
        }
    }

    /// The car geometry.
    pub fn geometry(&self) -> &CarGeometry {
        &self.geometry
    }

    /// The parry cuboid (centered at its own origin).
    pub fn cuboid(&self) -> &Cuboid {
        &self.cuboid
    }

    /// The distance from the rear axle to the farthest footprint corner:
    /// a rotation by `dtheta` about the axle moves no point of the footprint
    /// farther than `reach * |dtheta|`.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The pose of the cuboid for the car at `(x, y, theta)`.
    pub fn isometry(&self, x: f64, y: f64, theta: f64) -> Isometry2<f64> {
        let (s, c) = theta.sin_cos();
        isometry(x + self.offset * c, y + self.offset * s, theta)
    }

    /// The parry pose of the cuboid for the car at `(x, y, theta)`.
    pub fn pose(&self, x: f64, y: f64, theta: f64) -> Pose {
        to_pose(&self.isometry(x, y, theta))
    }
}

/// The rectangular workspace `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The lower left corner.
    pub min: [f64; 2],
    /// The upper right corner.
    pub max: [f64; 2],
}

impl Bounds {
    /// The workspace `[min, max]`.
    ///
    /// # Errors
    ///
    /// [`CollisionError::NonFinite`] unless every value is finite,
    /// [`CollisionError::EmptyBounds`] unless `min < max` in both
    /// coordinates.
    pub fn new(min: [f64; 2], max: [f64; 2]) -> Result<Bounds, CollisionError> {
        if !finite(&min) || !finite(&max) {
            return Err(CollisionError::NonFinite { what: "the bounds" });
        }
        if min[0] >= max[0] || min[1] >= max[1] {
            return Err(CollisionError::EmptyBounds { min, max });
        }
        Ok(Bounds { min, max })
    }

    /// The signed distance of the points to the boundary: positive when
    /// all are inside (the smallest distance to a wall), negative when one
    /// is outside.
    pub fn clearance(&self, points: &[(f64, f64)]) -> f64 {
        points.iter().fold(f64::INFINITY, |m, &(x, y)| {
            m.min(x - self.min[0])
                .min(self.max[0] - x)
                .min(y - self.min[1])
                .min(self.max[1] - y)
        })
    }
}

/// The car, its obstacles and its workspace: the collision queries of the
/// planner, by parry2d-f64.
///
/// The one place where nalgebra meets parry's glam types: `to_pose` and
/// `from_pose` convert `Isometry2<f64>` to parry's pose (`DPose2`, through
/// glamx's `nalgebra` feature) and back; everything else in the workspace
/// speaks nalgebra or plain `f64`. Invalid geometry is a
/// [`CollisionError`].
///
/// - [`Obstacle`]: a cuboid (center, half extents, angle), a ball or a
///   convex polygon, validated, with its parry shape;
/// - [`Footprint`]: the car's `length x width` rectangle along the heading,
///   starting `rear_overhang` behind the midpoint of the rear axle, as a
///   parry [`Cuboid`] placed relative to the rear axle;
/// - [`Bounds`]: the rectangular workspace; the whole footprint must stay
///   inside it (the footprint is convex, so its corners decide);
/// - [`World`]: the footprint, the obstacles and the bounds, answering
///   [`World::clearance`] (the smallest distance from the footprint to an
///   obstacle or to the boundary, by `parry2d_f64::query::distance`,
///   negative outside the bounds) and [`World::intersects`] (by
///   `parry2d_f64::query::intersection_test`).
///
/// A bounding-circle test skips the distance query of an obstacle that is
/// certainly farther than the clearance found so far (or than a cap the
/// caller chooses: a planner only needs to know the clearance up to the
/// length it is about to move).
///
/// # Examples
///
/// ```
/// use lie_systems::{Bounds, CarGeometry, Obstacle, World};
///
/// let car = CarGeometry { length: 4.5, width: 1.8, wheelbase: 2.7, rear_overhang: 0.9 };
/// let wall = Obstacle::cuboid([10.0, 0.0], [0.5, 5.0], 0.0).unwrap();
/// let world = World::new(&car, vec![wall], Bounds::new([-10.0, -10.0], [20.0, 10.0]).unwrap());
/// // The front bumper is at x = 3.6, the wall starts at x = 9.5.
/// let c = world.clearance(0.0, 0.0, 0.0, f64::INFINITY);
/// assert!((c - 5.9).abs() < 1e-9);
/// assert!(world.intersects(6.5, 0.0, 0.0));
/// assert!(!world.intersects(0.0, 0.0, 0.0));
/// ```
#[derive(Clone, Debug)]
pub struct World {
    footprint: Footprint,
    obstacles: Vec<Obstacle>,
    bounds: Bounds,
    half_diagonal: f64,
}

impl World {
    /// The world of a car with `geometry` among `obstacles` inside `bounds`.
    pub fn new(geometry: &CarGeometry, obstacles: Vec<Obstacle>, bounds: Bounds) -> World {
        World {
            footprint: Footprint::new(geometry),
            obstacles,
            bounds,
            half_diagonal: geometry.length.hypot(geometry.width) / 2.0,
        }
    }

    /// The footprint.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The workspace.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// The clearance of the car at `(x, y, theta)`: the smallest distance
    /// from the footprint to an obstacle or to the boundary of the
    /// workspace; `0` when it touches or overlaps an obstacle, negative when
    /// the footprint leaves the bounds. Distances above `cap` are reported
    /// as some value `>= cap` (obstacles certainly farther are skipped).
    pub fn clearance(&self, x: f64, y: f64, theta: f64, cap: f64) -> f64 {
        self.clearance_detail(x, y, theta, cap).0
    }

    /// As [`World::clearance`], with the index of the closest obstacle
    /// (`None` when the boundary is closest).
    pub fn clearance_detail(&self, x: f64, y: f64, theta: f64, cap: f64) -> (f64, Option<usize>) {
        let g = self.footprint.geometry;
        let mut best = self.bounds.clearance(&g.corners(x, y, theta)).min(cap);
        let mut which = None;
        if best <= 0.0 {
            return (best, None);
        }
        let iso = self.footprint.isometry(x, y, theta);
        let (cx, cy) = (iso.translation.x, iso.translation.y);
        let pose = to_pose(&iso);
        for (k, o) in self.obstacles.iter().enumerate() {
            let (oc, r) = o.circle;
            // The bounding circles at least `best` apart (`best > 0`),
            // compared squared.
            let (dx, dy, reach) = (cx - oc[0], cy - oc[1], best + r + self.half_diagonal);
            if dx * dx + dy * dy >= reach * reach {
                continue;
            }
            // Every pair of our shapes is supported; an unsupported pair
            // would count as a collision.
            let d = query::distance(&pose, &self.footprint.cuboid, &o.pose, o.shape())
                .map_or(0.0, |d| d.distance);
            if d < best {
                best = d;
                which = Some(k);
                if d <= 0.0 {
                    break;
                }
            }
        }
        (best, which)
    }

    /// Whether the disc of radius `r > 0` about `(x, y)` is clear of
    /// obstacle `k` (touching counts as a collision).
    pub(super) fn disc_clear_of(&self, k: usize, x: f64, y: f64, r: f64) -> bool {
        let o = &self.obstacles[k];
        let (oc, orad) = o.circle;
        (x - oc[0]).hypot(y - oc[1]) > r + orad
            || query::distance(
                &to_pose(&isometry(x, y, 0.0)),
                &Ball::new(r),
                &o.pose,
                o.shape(),
            )
            .is_ok_and(|d| d.distance > 0.0)
    }

    /// The bounding circle of obstacle `k`: its centre and radius.
    pub(super) fn bounding_circle(&self, k: usize) -> ([f64; 2], f64) {
        self.obstacles[k].circle
    }

    /// Whether the footprint at `(x, y, theta)` intersects an obstacle or
    /// leaves the bounds (parry's intersection test, no distances).
    pub fn intersects(&self, x: f64, y: f64, theta: f64) -> bool {
        let g = self.footprint.geometry;
        if self.bounds.clearance(&g.corners(x, y, theta)) < 0.0 {
            return true;
        }
        let pose = self.footprint.pose(x, y, theta);
        self.obstacles.iter().any(|o| {
            query::intersection_test(&pose, &self.footprint.cuboid, &o.pose, o.shape())
                .map_or(true, |r| r.intersecting)
        })
    }
}
