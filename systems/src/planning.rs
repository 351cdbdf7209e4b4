//! Motion planning for the kinematic car among obstacles.
//!
//! A [`Scene`] (the JSON of the design: car geometry, start and goal
//! `(x, y, theta, phi)`, workspace bounds, limits on `|phi|` and
//! `|theta|`, obstacles) is planned by [`Planner::plan`]:
//!
//! 1. **Sampling planner: RRT-Connect.** Two trees grow from the start and
//!    from the goal. An iteration samples a collision-free state (uniform
//!    in the bounds and limits, part of the time near the start or the
//!    goal), *extends* one tree towards it and tries to *connect* the other
//!    tree to the new node; the trees swap roles every iteration. The random
//!    numbers come from a seeded xorshift generator, so a seed reproduces a
//!    plan.
//! 2. **Local planner: exact steering.** Between two states the controls are
//!    the exact steering of the chained form ([`LieSystemSteerer::new_chained`],
//!    reached through the car's feedback): polynomial chained inputs on one
//!    or two segments whose exact endpoint is the target to rounding. On a
//!    segment the chained state is a polynomial in time (`z1' = b1`,
//!    `z2' = b2`, `z3' = b1 z2`, `z4' = b1 z3`), evaluated exactly. An
//!    extension keeps the certified prefix of the steered path (at most
//!    [`PlanOptions::step`] of travel along `x`); the goal tree stores its
//!    edges time-reversed (`b(t) -> -b(T - t)`, the same path backwards).
//! 3. **Certification of every local path.** The exact trajectory is walked
//!    in steps. At a point with clearance `c` (distance from the footprint
//!    to the obstacles and to the boundary, parry distance queries, see
//!    [`crate::collision`]) the step `h` is accepted only if a bound on how
//!    far *any* point of the footprint can move during the step,
//!    `sup|dx| + sup|dy| + R sup|dtheta|` with `R` the distance from the rear
//!    axle to the farthest footprint corner, is below `c - margin / 2`. The
//!    suprema over the whole step come from the Taylor coefficients of the
//!    polynomial trajectory (`sup_[0,h] |p(s0 + s) - p(s0)| <= sum_k |p_k|
//!    h^k`, and `|d atan| <= |d tan|`), so the footprint never comes closer
//!    than `margin / 2` between the points and at least `margin` at them:
//!    the whole swept area is certified, not only point samples. The limits
//!    `|theta| <= theta_max`, `|phi| <= phi_max` are certified on every step
//!    the same way (interval bounds on `tan theta = z3` and `tan phi = l z2
//!    / (1 + z3^2)^(3/2)`). Steps are halved where needed.
//! 4. **Shortening.** The waypoints of the path found are joined greedily:
//!    from each waypoint, the farthest later waypoint that one certified
//!    steering call reaches replaces the stretch in between.
//!
//! The result ([`PlanResult`]) has the chained controls (the concatenated
//! segments), the path states (exact, sampled), the final pose error of the
//! exact endpoint (re-simulated by [`crate::simulate`] with
//! [`crate::Method::Exact`]) and the minimum clearance; when no path is
//! found within the budget, `found` is false and [`PlanStats`] tells what
//! was explored.
//!
//! # Examples
//!
//! ```
//! use lie_systems::planning::{PlanOptions, Planner, Scene};
//!
//! let scene = Scene::from_json(r#"{
//!   "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
//!   "start": [0, 0, 0, 0], "goal": [12, 3, 0, 0],
//!   "bounds": {"min": [-2, -4], "max": [20, 8]},
//!   "limits": {"phi_max": 0.6, "theta_max": 1.2},
//!   "obstacles": [{"ball": {"center": [8, 0], "radius": 1.0}}]
//! }"#).unwrap();
//! let planner = Planner::new(scene).unwrap();
//! let r = planner.plan(&PlanOptions::default(), &mut |_| {}).unwrap();
//! assert!(r.found);
//! assert!(r.final_error < 1e-9);
//! assert!(r.min_clearance > 0.0);
//! ```

use std::time::{Duration, Instant};

use serde_json::{Map, Value, json};

use crate::collision::{Bounds, Obstacle, ObstacleKind, World};
use crate::controls::{ControlSegment, Controls, Input, InputKind};
use crate::error::SystemError;
use crate::{CarGeometry, KinematicCar, chained_coordinates};
use crate::{Feedback, Method, SimOptions, Trajectory, simulate};
use crate::{LieSystemSteerer, SteerOptions};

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
    /// Options that cannot be used.
    #[error("planner option: {0}")]
    Options(String),
    /// An error of the systems layer (steering, simulation, plotting).
    #[error(transparent)]
    System(#[from] SystemError),
}

fn scene_err(field: &str, detail: impl Into<String>) -> PlanError {
    PlanError::Scene {
        field: field.into(),
        detail: detail.into(),
    }
}

/// Limits on the steering angle and the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// `|phi| <= phi_max`, `0 < phi_max < pi/2`.
    pub phi_max: f64,
    /// `|theta| <= theta_max`, `0 < theta_max < pi/2` (the chained
    /// coordinates need `|theta| < pi/2`).
    pub theta_max: f64,
}

/// A planning problem (see the module docs for the JSON).
#[derive(Clone, Debug)]
pub struct Scene {
    /// The car's footprint and wheelbase.
    pub car: CarGeometry,
    /// The start `(x, y, theta, phi)` (rear-axle midpoint, heading, steering).
    pub start: [f64; 4],
    /// The goal.
    pub goal: [f64; 4],
    /// The workspace; the whole footprint stays inside.
    pub bounds: Bounds,
    /// Limits on `|phi|` and `|theta|`.
    pub limits: Limits,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

fn get<'a>(obj: &'a Map<String, Value>, key: &str, path: &str) -> Result<&'a Value, PlanError> {
    obj.get(key)
        .ok_or_else(|| scene_err(&join(path, key), "missing"))
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn object<'a>(v: &'a Value, path: &str) -> Result<&'a Map<String, Value>, PlanError> {
    v.as_object()
        .ok_or_else(|| scene_err(path, format!("expected an object, got {v}")))
}

fn known(obj: &Map<String, Value>, keys: &[&str], path: &str) -> Result<(), PlanError> {
    for k in obj.keys() {
        if !keys.contains(&k.as_str()) {
            return Err(scene_err(
                &join(path, k),
                format!("unknown field (known: {})", keys.join(", ")),
            ));
        }
    }
    Ok(())
}

fn number(v: &Value, path: &str) -> Result<f64, PlanError> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(scene_err(
            path,
            format!("expected a finite number, got {v}"),
        )),
    }
}

fn numbers<const N: usize>(v: &Value, path: &str) -> Result<[f64; N], PlanError> {
    let a = v
        .as_array()
        .ok_or_else(|| scene_err(path, format!("expected {N} numbers, got {v}")))?;
    if a.len() != N {
        return Err(scene_err(
            path,
            format!("expected {N} numbers, got {}", a.len()),
        ));
    }
    let mut out = [0.0; N];
    for (i, x) in a.iter().enumerate() {
        out[i] = number(x, &format!("{path}[{i}]"))?;
    }
    Ok(out)
}

fn positive(v: &Value, path: &str) -> Result<f64, PlanError> {
    let x = number(v, path)?;
    if x <= 0.0 {
        return Err(scene_err(path, format!("must be positive (got {x})")));
    }
    Ok(x)
}

impl Scene {
    /// Parses and validates a scene (see the module docs).
    ///
    /// # Errors
    ///
    /// [`PlanError::Json`] with line and column for malformed JSON;
    /// [`PlanError::Scene`] naming the field for a missing or wrong field,
    /// an unknown field, a non-positive size, a non-convex or degenerate
    /// polygon, limits outside `(0, pi/2)`.
    pub fn from_json(text: &str) -> Result<Scene, PlanError> {
        let v: Value = serde_json::from_str(text).map_err(|e| PlanError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        Scene::from_value(&v)
    }

    /// As [`Scene::from_json`], from a parsed JSON value.
    ///
    /// # Errors
    ///
    /// As [`Scene::from_json`].
    pub fn from_value(v: &Value) -> Result<Scene, PlanError> {
        let top = object(v, "scene")?;
        known(
            top,
            &[
                "car",
                "start",
                "goal",
                "bounds",
                "limits",
                "obstacles",
                "name",
                "description",
            ],
            "",
        )?;
        let c = object(get(top, "car", "")?, "car")?;
        known(c, &["length", "width", "wheelbase", "rear_overhang"], "car")?;
        let car = CarGeometry {
            length: positive(get(c, "length", "car")?, "car.length")?,
            width: positive(get(c, "width", "car")?, "car.width")?,
            wheelbase: positive(get(c, "wheelbase", "car")?, "car.wheelbase")?,
            rear_overhang: number(get(c, "rear_overhang", "car")?, "car.rear_overhang")?,
        };
        if car.rear_overhang < 0.0 || car.rear_overhang >= car.length {
            return Err(scene_err(
                "car.rear_overhang",
                format!(
                    "must be in [0, length) = [0, {}) (got {})",
                    car.length, car.rear_overhang
                ),
            ));
        }
        let start = numbers::<4>(get(top, "start", "")?, "start")?;
        let goal = numbers::<4>(get(top, "goal", "")?, "goal")?;
        let b = object(get(top, "bounds", "")?, "bounds")?;
        known(b, &["min", "max"], "bounds")?;
        let bounds = Bounds::new(
            numbers::<2>(get(b, "min", "bounds")?, "bounds.min")?,
            numbers::<2>(get(b, "max", "bounds")?, "bounds.max")?,
        )
        .map_err(|e| scene_err("bounds", e))?;
        let l = object(get(top, "limits", "")?, "limits")?;
        known(l, &["phi_max", "theta_max"], "limits")?;
        let mut lim = [0.0; 2];
        for (i, name) in ["phi_max", "theta_max"].iter().enumerate() {
            let path = format!("limits.{name}");
            let x = number(get(l, name, "limits")?, &path)?;
            if !(x > 0.0 && x < std::f64::consts::FRAC_PI_2) {
                return Err(scene_err(&path, format!("must be in (0, pi/2) (got {x})")));
            }
            lim[i] = x;
        }
        let limits = Limits {
            phi_max: lim[0],
            theta_max: lim[1],
        };
        let mut obstacles = Vec::new();
        if let Some(list) = top.get("obstacles") {
            let list = list
                .as_array()
                .ok_or_else(|| scene_err("obstacles", format!("expected a list, got {list}")))?;
            for (i, o) in list.iter().enumerate() {
                obstacles.push(parse_obstacle(o, &format!("obstacles[{i}]"))?);
            }
        }
        Ok(Scene {
            car,
            start,
            goal,
            bounds,
            limits,
            obstacles,
        })
    }

    /// The scene as JSON (the format [`Scene::from_json`] reads).
    pub fn to_json(&self) -> Value {
        let obstacles: Vec<Value> = self
            .obstacles
            .iter()
            .map(|o| match o.kind() {
                ObstacleKind::Cuboid {
                    center,
                    half_extents,
                    angle,
                } => json!({"cuboid": {"center": center, "half_extents": half_extents, "angle": angle}}),
                ObstacleKind::Ball { center, radius } => {
                    json!({"ball": {"center": center, "radius": radius}})
                }
                ObstacleKind::Polygon { points } => json!({"polygon": {"points": points}}),
            })
            .collect();
        json!({
            "car": {"length": self.car.length, "width": self.car.width,
                    "wheelbase": self.car.wheelbase, "rear_overhang": self.car.rear_overhang},
            "start": self.start,
            "goal": self.goal,
            "bounds": {"min": self.bounds.min, "max": self.bounds.max},
            "limits": {"phi_max": self.limits.phi_max, "theta_max": self.limits.theta_max},
            "obstacles": obstacles,
        })
    }

    /// The parallel-parking scene of `examples/parallel-parking.json`: a car
    /// 4.5 x 1.8 m, wheelbase 2.7 m, rear overhang 0.9 m, `|phi| <= 0.6`;
    /// a curb along `y = 0`, two parked cars 0.2 m from it with a slot of
    /// 1.2 car lengths (5.4 m) between them; the start in the driving lane
    /// beside the front parked car, the goal in the middle of the slot.
    pub fn parallel_parking() -> Scene {
        Scene::from_json(PARALLEL_PARKING).expect("the built-in scene is valid")
    }

    /// The collision world of the scene.
    pub fn world(&self) -> World {
        World::new(&self.car, self.obstacles.clone(), self.bounds)
    }

    /// The obstacle outlines and the walls of the bounds (thin strips just
    /// outside them), as polygons for [`crate::plot_car_path`].
    pub fn outlines(&self) -> Vec<Vec<(f64, f64)>> {
        let mut out: Vec<Vec<(f64, f64)>> = self.obstacles.iter().map(Obstacle::outline).collect();
        let ([x0, y0], [x1, y1]) = (self.bounds.min, self.bounds.max);
        let t = 0.01 * (x1 - x0).max(y1 - y0);
        let rect = |a: f64, b: f64, c: f64, d: f64| vec![(a, b), (c, b), (c, d), (a, d)];
        out.push(rect(x0 - t, y0 - t, x1 + t, y0));
        out.push(rect(x0 - t, y1, x1 + t, y1 + t));
        out.push(rect(x0 - t, y0, x0, y1));
        out.push(rect(x1, y0, x1 + t, y1));
        out
    }
}

/// The text of `examples/parallel-parking.json`.
pub const PARALLEL_PARKING: &str = r#"{
  "name": "parallel parking: a slot of 1.2 car lengths between two parked cars along a curb",
  "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
  "start": [11.0, 3.7, 0.0, 0.0],
  "goal": [5.85, 1.1, 0.0, 0.0],
  "bounds": {"min": [-2.0, 0.0], "max": [20.0, 7.5]},
  "limits": {"phi_max": 0.6, "theta_max": 1.2},
  "obstacles": [
    {"cuboid": {"center": [2.25, 1.1], "half_extents": [2.25, 0.9], "angle": 0.0}},
    {"cuboid": {"center": [12.15, 1.1], "half_extents": [2.25, 0.9], "angle": 0.0}},
    {"cuboid": {"center": [9.0, -0.25], "half_extents": [11.5, 0.25], "angle": 0.0}}
  ]
}
"#;

fn parse_obstacle(v: &Value, path: &str) -> Result<Obstacle, PlanError> {
    let o = object(v, path)?;
    if o.len() != 1 {
        return Err(scene_err(
            path,
            "expected exactly one of {\"cuboid\": ..}, {\"ball\": ..}, {\"polygon\": ..}",
        ));
    }
    let (kind, body) = o.iter().next().expect("one entry");
    let p = join(path, kind);
    let b = object(body, &p)?;
    match kind.as_str() {
        "cuboid" => {
            known(b, &["center", "half_extents", "angle"], &p)?;
            let center = numbers::<2>(get(b, "center", &p)?, &join(&p, "center"))?;
            let he = numbers::<2>(get(b, "half_extents", &p)?, &join(&p, "half_extents"))?;
            let angle = match b.get("angle") {
                Some(a) => number(a, &join(&p, "angle"))?,
                None => 0.0,
            };
            Obstacle::cuboid(center, he, angle).map_err(|e| scene_err(&p, e))
        }
        "ball" => {
            known(b, &["center", "radius"], &p)?;
            let center = numbers::<2>(get(b, "center", &p)?, &join(&p, "center"))?;
            let r = number(get(b, "radius", &p)?, &join(&p, "radius"))?;
            Obstacle::ball(center, r).map_err(|e| scene_err(&join(&p, "radius"), e))
        }
        "polygon" => {
            known(b, &["points"], &p)?;
            let pp = join(&p, "points");
            let pts = get(b, "points", &p)?
                .as_array()
                .ok_or_else(|| scene_err(&pp, "expected a list of [x, y] points"))?;
            let pts: Vec<[f64; 2]> = pts
                .iter()
                .enumerate()
                .map(|(i, q)| numbers::<2>(q, &format!("{pp}[{i}]")))
                .collect::<Result<_, _>>()?;
            Obstacle::polygon(&pts).map_err(|e| scene_err(&pp, e))
        }
        other => Err(scene_err(
            &join(path, other),
            "unknown obstacle (known: cuboid, ball, polygon)",
        )),
    }
}

/// Options of [`Planner::plan`].
#[derive(Clone, Debug)]
pub struct PlanOptions {
    /// The seed of the random samples.
    pub seed: u64,
    /// The budget: RRT-Connect iterations.
    pub max_iterations: usize,
    /// The budget: wall-clock time (none by default, so that a seed
    /// reproduces a plan exactly).
    pub max_time: Option<Duration>,
    /// The clearance required at the certified points (half of it between
    /// them); lowered to a third of the start's or goal's clearance when
    /// those are closer.
    pub margin: f64,
    /// The longest extension, as travel along `x` (metres).
    pub step: f64,
    /// The probability of sampling near the start or the goal.
    pub local_bias: f64,
    /// The probability that an iteration extends a random node of the tree
    /// towards a random nearby pose (instead of the nearest node towards a
    /// random sample).
    pub local_rate: f64,
    /// Shorten the path found.
    pub shorten: bool,
    /// Call the progress callback every this many iterations.
    pub progress_every: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            seed: 1,
            max_iterations: 60_000,
            max_time: None,
            margin: 0.01,
            step: 3.0,
            local_bias: 0.3,
            local_rate: 0.5,
            shorten: true,
            progress_every: 100,
        }
    }
}

/// Progress of a running plan, for the callback of [`Planner::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Iterations done.
    pub iteration: usize,
    /// The iteration budget.
    pub max_iterations: usize,
    /// Nodes in the start tree and in the goal tree.
    pub nodes: [usize; 2],
    /// Time spent.
    pub elapsed: Duration,
    /// Whether the plan is finished (the last call).
    pub done: bool,
}

/// What the planner did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanStats {
    /// RRT-Connect iterations.
    pub iterations: usize,
    /// Nodes in the start tree and in the goal tree.
    pub nodes: [usize; 2],
    /// Calls of the exact steering.
    pub steer_calls: usize,
    /// Steering calls that failed.
    pub steer_failures: usize,
    /// Local paths certified (entirely or up to their first problem).
    pub local_paths: usize,
    /// Clearance queries (footprint to obstacles and bounds).
    pub clearance_queries: usize,
    /// The explored region: the bounding box `[[xmin, ymin], [xmax,
    /// ymax]]` of the rear axle over all tree nodes.
    pub explored: [[f64; 2]; 2],
    /// Waypoints of the path before and after shortening.
    pub waypoints: [usize; 2],
    /// Time spent.
    pub elapsed: Duration,
}

/// The result of [`Planner::plan`].
#[derive(Clone, Debug)]
pub struct PlanResult {
    /// Whether a path was found.
    pub found: bool,
    /// The chained-form controls from the start (the concatenated segments;
    /// empty when not found).
    pub controls: Controls,
    /// The waypoints the controls pass through (start first, goal last).
    pub waypoints: Vec<[f64; 4]>,
    /// The path states (exact solution, sampled; empty when not found).
    pub path: Trajectory,
    /// Max-norm distance of the exact endpoint to the goal (`inf` when not
    /// found).
    pub final_error: f64,
    /// The smallest clearance at the certified points of the path.
    pub min_clearance: f64,
    /// A certified lower bound of the clearance along the whole path.
    pub certified_clearance: f64,
    /// The largest `|phi|` and `|theta|` at the certified points.
    pub max_phi: f64,
    /// The largest `|theta|` at the certified points.
    pub max_theta: f64,
    /// What the planner did.
    pub stats: PlanStats,
}

impl PlanResult {
    /// The result as the JSON of `lie plan --json`: `found`, `controls`,
    /// `path`, `final_error`, `min_clearance`, plus `waypoints`,
    /// `certified_clearance`, `max_phi`, `max_theta`, `stats`.
    pub fn to_json(&self) -> Value {
        let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
        let s = &self.stats;
        json!({
            "found": self.found,
            "controls": if self.found { self.controls.to_json() } else { Value::Null },
            "path": self.path.states,
            "t": self.path.t,
            "final_error": num(self.final_error),
            "min_clearance": num(self.min_clearance),
            "certified_clearance": num(self.certified_clearance),
            "max_phi": num(self.max_phi),
            "max_theta": num(self.max_theta),
            "waypoints": self.waypoints,
            "stats": {
                "iterations": s.iterations,
                "nodes": s.nodes,
                "steer_calls": s.steer_calls,
                "steer_failures": s.steer_failures,
                "local_paths": s.local_paths,
                "clearance_queries": s.clearance_queries,
                "explored": s.explored,
                "waypoints_before_shortening": s.waypoints[0],
                "waypoints": s.waypoints[1],
                "seconds": s.elapsed.as_secs_f64(),
            },
        })
    }
}

/// A seeded xorshift64* generator.
#[derive(Clone, Debug)]
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        // splitmix64 of the seed: never zero, seeds far apart.
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Rng((z ^ (z >> 31)) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in `[0, 1)`.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

// ---- polynomials in the local time of a segment -------------------------

fn peval(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |a, k| a * s + k)
}

fn pmul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// `c0 + int_0^s p`.
fn pint(p: &[f64], c0: f64) -> Vec<f64> {
    let mut out = vec![c0];
    out.extend(p.iter().enumerate().map(|(k, a)| a / (k + 1) as f64));
    out
}

/// The coefficients of `p(s0 + sigma)` in `sigma`.
fn pshift(c: &[f64], s0: f64) -> Vec<f64> {
    let mut a = c.to_vec();
    let n = a.len();
    for i in 0..n {
        for j in (i..n.saturating_sub(1)).rev() {
            a[j] += s0 * a[j + 1];
        }
    }
    a
}

/// `sup_[0,h] |p(s0 + sigma) - p(s0)|` bounded by `sum_k>=1 |a_k| h^k`.
fn pvar(shifted: &[f64], h: f64) -> f64 {
    shifted[1..]
        .iter()
        .rev()
        .fold(0.0, |acc, a| (acc + a.abs()) * h)
}

/// `sum_k>=2 |a_k| h^k`.
fn prest(shifted: &[f64], h: f64) -> f64 {
    if shifted.len() > 2 {
        pvar(&shifted[1..], h) * h
    } else {
        0.0
    }
}

/// `sup_[0,h] |p(s0 + sigma)|` bounded by `max(|a_0|, |a_0 + a_1 h|) +
/// sum_k>=2 |a_k| h^k` (tight when `p` moves away from a limit).
fn psup(shifted: &[f64], h: f64) -> f64 {
    let a0 = shifted[0];
    let a1 = shifted.get(1).copied().unwrap_or(0.0);
    a0.abs().max((a0 + a1 * h).abs()) + prest(shifted, h)
}

/// `inf_[0,h] |p(s0 + sigma)|` bounded from below likewise.
fn pinf(shifted: &[f64], h: f64) -> f64 {
    let a0 = shifted[0];
    let a1 = shifted.get(1).copied().unwrap_or(0.0);
    let lin = if a0 * (a0 + a1 * h) <= 0.0 {
        0.0
    } else {
        a0.abs().min((a0 + a1 * h).abs())
    };
    (lin - prest(shifted, h)).max(0.0)
}

/// One segment of a chained-form trajectory: its inputs and the chained
/// state as polynomials in the local time.
#[derive(Clone, Debug)]
struct Seg {
    dur: f64,
    b: [Vec<f64>; 2],
    z: [Vec<f64>; 4],
}

/// A chained-form trajectory from `z0` under polynomial controls.
#[derive(Clone, Debug)]
struct Local {
    segs: Vec<Seg>,
}

impl Local {
    fn new(z0: [f64; 4], controls: &Controls) -> Result<Local, PlanError> {
        let mut z = z0;
        let mut segs = Vec::with_capacity(controls.segments.len());
        for (k, seg) in controls.segments.iter().enumerate() {
            if seg.u.len() != 2 {
                return Err(PlanError::System(SystemError::Controls {
                    segment: k + 1,
                    input: 0,
                    detail: "the chained form of the car has two inputs".into(),
                }));
            }
            let mut b: [Vec<f64>; 2] = [vec![0.0], vec![0.0]];
            for i in 0..2 {
                b[i] = match &seg.u[i] {
                    Input::Poly(c) if !c.is_empty() => c.clone(),
                    _ => {
                        return Err(PlanError::System(SystemError::Controls {
                            segment: k + 1,
                            input: i + 1,
                            detail: "the planner's local paths are polynomial".into(),
                        }));
                    }
                };
            }
            let z1 = pint(&b[0], z[0]);
            let z2 = pint(&b[1], z[1]);
            let z3 = pint(&pmul(&b[0], &z2), z[2]);
            let z4 = pint(&pmul(&b[0], &z3), z[3]);
            let zs = [z1, z2, z3, z4];
            let d = seg.duration;
            z = [
                peval(&zs[0], d),
                peval(&zs[1], d),
                peval(&zs[2], d),
                peval(&zs[3], d),
            ];
            segs.push(Seg { dur: d, b, z: zs });
        }
        Ok(Local { segs })
    }

    fn at(&self, k: usize, s: f64) -> [f64; 4] {
        let z = &self.segs[k].z;
        [
            peval(&z[0], s),
            peval(&z[1], s),
            peval(&z[2], s),
            peval(&z[3], s),
        ]
    }

    fn end(&self) -> Option<[f64; 4]> {
        self.segs.last().map(|g| {
            let k = self.segs.len() - 1;
            self.at(k, g.dur)
        })
    }

    /// The controls up to local time `s` of segment `k`.
    fn prefix(&self, k: usize, s: f64) -> Controls {
        let mut segments: Vec<ControlSegment> = self.segs[..k]
            .iter()
            .map(|g| ControlSegment {
                duration: g.dur,
                u: vec![Input::Poly(g.b[0].clone()), Input::Poly(g.b[1].clone())],
            })
            .collect();
        if s > 0.0 {
            let g = &self.segs[k];
            segments.push(ControlSegment {
                duration: s,
                u: vec![Input::Poly(g.b[0].clone()), Input::Poly(g.b[1].clone())],
            });
        }
        Controls {
            segments,
            inputs: Some(InputKind::Chained),
        }
    }
}

/// The time-reversed controls `-b(T - t)`: the same path, backwards.
fn reversed(c: &Controls) -> Controls {
    let segments = c
        .segments
        .iter()
        .rev()
        .map(|g| ControlSegment {
            duration: g.duration,
            u: g.u
                .iter()
                .map(|u| match u {
                    Input::Poly(p) => Input::Poly(
                        pshift(p, g.duration)
                            .iter()
                            .enumerate()
                            .map(|(k, a)| if k % 2 == 0 { -a } else { *a })
                            .collect(),
                    ),
                    other => other.clone(),
                })
                .collect(),
        })
        .collect();
    Controls {
        segments,
        inputs: Some(InputKind::Chained),
    }
}

fn concat(parts: &[Controls]) -> Controls {
    Controls {
        segments: parts
            .iter()
            .flat_map(|c| c.segments.iter().cloned())
            .collect(),
        inputs: Some(InputKind::Chained),
    }
}

/// The certificate of a local path (see the module docs, step 3).
#[derive(Clone, Debug)]
struct Check {
    /// The whole path is certified.
    complete: bool,
    /// The end of the certified prefix: segment and local time.
    seg: usize,
    s: f64,
    /// Travel along `x` over the certified prefix.
    travel: f64,
    /// The last certified point with some slack (clearance `2 margin`, 97 %
    /// of the limits): segment, time, travel.
    good: (usize, f64, f64),
    min_clearance: f64,
    certified: f64,
    max_phi: f64,
    max_theta: f64,
    queries: usize,
}

/// The planner of a scene (see the module docs).
#[derive(Clone, Debug)]
pub struct Planner {
    scene: Scene,
    world: World,
    car: KinematicCar,
    steerer: LieSystemSteerer,
    /// `tan(phi_max)`, `tan(theta_max)`.
    tan_phi: f64,
    tan_theta: f64,
    /// Clearances of the start and the goal.
    end_clearance: f64,
}

/// Clearances above this are not computed exactly (the planner moves
/// less than this between checks anyway).
const CAP: f64 = 1.5;

/// Random arcs tried per arc extension.
const ARCS: usize = 4;

impl Planner {
    /// The planner of `scene`: derives the exact steering of the car's
    /// chained form and checks the start and the goal.
    ///
    /// # Errors
    ///
    /// [`PlanError::Pose`] when the start or the goal is outside the bounds,
    /// in collision (touching counts) or outside the limits; the errors of
    /// the steering derivation.
    pub fn new(scene: Scene) -> Result<Planner, PlanError> {
        let car = KinematicCar::new(scene.car.wheelbase)?;
        let steerer = LieSystemSteerer::new_chained(car.lie_system())?;
        let world = scene.world();
        let mut end_clearance = f64::INFINITY;
        for (what, x) in [("start", scene.start), ("goal", scene.goal)] {
            let bad = |detail: String| PlanError::Pose {
                what: what.into(),
                pose: x,
                detail,
            };
            if x[3].abs() > scene.limits.phi_max {
                return Err(bad(format!(
                    "is outside the limits: |phi| = {} > phi_max = {}",
                    x[3].abs(),
                    scene.limits.phi_max
                )));
            }
            if x[2].abs() > scene.limits.theta_max {
                return Err(bad(format!(
                    "is outside the limits: |theta| = {} > theta_max = {}",
                    x[2].abs(),
                    scene.limits.theta_max
                )));
            }
            let (c, which) = world.clearance_detail(x[0], x[1], x[2], CAP);
            if c < 0.0 || (c == 0.0 && which.is_none()) {
                return Err(bad(format!(
                    "puts the footprint outside the bounds {:?}..{:?}",
                    scene.bounds.min, scene.bounds.max
                )));
            }
            if c <= 0.0 || world.intersects(x[0], x[1], x[2]) {
                let k = which.map_or("the boundary".to_string(), |k| format!("obstacle {k}"));
                return Err(bad(format!("is in collision with {k}")));
            }
            end_clearance = end_clearance.min(c);
        }
        Ok(Planner {
            tan_phi: scene.limits.phi_max.tan(),
            tan_theta: scene.limits.theta_max.tan(),
            scene,
            world,
            car,
            steerer,
            end_clearance,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The collision world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The car.
    pub fn car(&self) -> &KinematicCar {
        &self.car
    }

    fn z(&self, x: &[f64; 4]) -> [f64; 4] {
        chained_coordinates(self.scene.car.wheelbase, x)
    }

    fn physical(&self, z: &[f64; 4]) -> [f64; 4] {
        let l = self.scene.car.wheelbase;
        [
            z[0],
            z[3],
            z[2].atan(),
            (l * z[1] / (1.0 + z[2] * z[2]).powf(1.5)).atan(),
        ]
    }

    /// The local path from `a` to `b`: with `wheels = Some((pa, pb))`, the
    /// wheels first turn in place from `a`'s steering angle to `pa` (`b1 =
    /// 0`, `b2` constant: an exact chained control that does not move the
    /// footprint), the exact steering goes to `b` with steering angle `pb`,
    /// and the wheels turn in place to `b`'s.
    fn steer(
        &self,
        a: &[f64; 4],
        b: &[f64; 4],
        wheels: Option<(f64, f64)>,
        stats: &mut PlanStats,
    ) -> Option<Local> {
        let Some((pa, pb)) = wheels else {
            return self.steer_plain(a, b, stats);
        };
        let a2 = [a[0], a[1], a[2], pa];
        let b2 = [b[0], b[1], b[2], pb];
        let mid = self.steer_plain(&a2, &b2, stats)?;
        let mut parts = Vec::new();
        let za = self.z(a);
        let turn = |from: &[f64; 4], to: &[f64; 4]| Controls {
            segments: vec![ControlSegment {
                duration: 1.0,
                u: vec![
                    Input::Poly(vec![0.0]),
                    Input::Poly(vec![self.z(to)[1] - self.z(from)[1]]),
                ],
            }],
            inputs: Some(InputKind::Chained),
        };
        if pa != a[3] {
            parts.push(turn(a, &a2));
        }
        parts.push(mid.prefix(mid.segs.len(), 0.0));
        if pb != b[3] {
            parts.push(turn(&b2, b));
        }
        Local::new(za, &concat(&parts)).ok()
    }

    /// Exact steering in chained coordinates.
    fn steer_plain(&self, a: &[f64; 4], b: &[f64; 4], stats: &mut PlanStats) -> Option<Local> {
        stats.steer_calls += 1;
        let opts = SteerOptions::default();
        let (za, zb) = (self.z(a), self.z(b));
        // The chained form is invariant under translations of z1 and z4
        // and under the dilations (z1, z2, z3, z4) -> (z1 / mu, mu z2, z3,
        // z4 / mu) with inputs (b1 / mu, mu b2): steer the translated,
        // dilated problem with |dz1| = 1, on which the steering is one
        // polynomial segment, and map the controls back.
        let d = zb[0] - za[0];
        let mu = d.abs().clamp(1e-3, 1.0);
        let wa = [0.0, za[1] * mu, za[2], 0.0];
        let wb = [d / mu, zb[1] * mu, zb[2], (zb[3] - za[3]) / mu];
        let r = self.steerer.steer(&wa, &wb, &opts).map(|mut r| {
            for g in &mut r.controls.segments {
                for (i, u) in g.u.iter_mut().enumerate() {
                    if let Input::Poly(c) = u {
                        let f = if i == 0 { mu } else { 1.0 / mu };
                        c.iter_mut().for_each(|a| *a *= f);
                    }
                }
            }
            r
        });
        match r.ok().and_then(|r| Local::new(za, &r.controls).ok()) {
            Some(l) => Some(l),
            None => {
                stats.steer_failures += 1;
                None
            }
        }
    }

    /// Certifies `local` (see the module docs); stops after `max_travel`
    /// of travel along `x`.
    fn certify(&self, local: &Local, margin: f64, max_travel: f64) -> Check {
        let r = self.world.footprint().reach();
        let l = self.scene.car.wheelbase;
        let (tp, tt) = (self.tan_phi, self.tan_theta);
        let lim = self.scene.limits;
        let slack = 0.985;
        let mut ck = Check {
            good: (0, 0.0, 0.0),
            complete: false,
            seg: 0,
            s: 0.0,
            travel: 0.0,
            min_clearance: f64::INFINITY,
            certified: f64::INFINITY,
            max_phi: 0.0,
            max_theta: 0.0,
            queries: 0,
        };
        let mut trav = 0.0;
        for (k, g) in local.segs.iter().enumerate() {
            let mut s = 0.0;
            let speed0 = g.b[0].iter().fold(0.0f64, |m, a| m + a.abs());
            loop {
                let z = local.at(k, s);
                let x = self.physical(&z);
                if x[3].abs() > self.scene.limits.phi_max
                    || x[2].abs() > self.scene.limits.theta_max
                {
                    return ck;
                }
                ck.queries += 1;
                let c = self.world.clearance(x[0], x[1], x[2], CAP);
                if c < margin {
                    return ck;
                }
                ck.seg = k;
                ck.s = s;
                ck.travel = trav;
                if c >= 1.5 * margin
                    && x[3].abs() <= slack * lim.phi_max
                    && x[2].abs() <= slack * lim.theta_max
                {
                    ck.good = (k, s, trav);
                }
                ck.min_clearance = ck.min_clearance.min(c);
                ck.max_phi = ck.max_phi.max(x[3].abs());
                ck.max_theta = ck.max_theta.max(x[2].abs());
                if s >= g.dur {
                    break;
                }
                if ck.travel >= max_travel {
                    return ck;
                }
                let allowed = c - margin / 2.0;
                let sx = pshift(&g.z[0], s);
                let sy = pshift(&g.z[3], s);
                let s2 = pshift(&g.z[1], s);
                let s3 = pshift(&g.z[2], s);
                let rate = sx.get(1).map_or(0.0, |a| a.abs())
                    + sy.get(1).map_or(0.0, |a| a.abs())
                    + r * s3.get(1).map_or(0.0, |a| a.abs());
                let mut h = (g.dur - s).min(if rate > 0.0 {
                    0.9 * allowed / rate
                } else {
                    g.dur
                });
                let h_min = 1e-9 * g.dur.max(1.0);
                loop {
                    let moved = pvar(&sx, h) + pvar(&sy, h) + r * pvar(&s3, h);
                    let t3 = psup(&s3, h);
                    let t3min = pinf(&s3, h);
                    let tphi = l * psup(&s2, h) / (1.0 + t3min * t3min).powf(1.5);
                    if moved <= allowed && t3 <= tt && tphi <= tp {
                        ck.certified = ck.certified.min(c - moved);
                        break;
                    }
                    h *= 0.5;
                    if h < h_min {
                        return ck;
                    }
                }
                trav += speed0 * h;
                s = if g.dur - (s + h) < 1e-12 * g.dur {
                    g.dur
                } else {
                    s + h
                };
            }
        }
        ck.complete = true;
        ck
    }

    fn margin(&self, opts: &PlanOptions) -> f64 {
        opts.margin.min(self.end_clearance / 3.0)
    }

    fn sample(&self, rng: &mut Rng, opts: &PlanOptions) -> [f64; 4] {
        let sc = &self.scene;
        let mut q = [0.0; 4];
        for _ in 0..50 {
            if rng.uniform() < opts.local_bias {
                let c = if rng.uniform() < 0.5 {
                    sc.start
                } else {
                    sc.goal
                };
                let w = sc.car.length;
                q = [
                    c[0] + 0.5 * w * rng.normal(),
                    c[1] + 0.25 * w * rng.normal(),
                    (c[2] + 0.4 * rng.normal()).clamp(-sc.limits.theta_max, sc.limits.theta_max),
                    rng.range(-sc.limits.phi_max, sc.limits.phi_max),
                ];
            } else {
                q = [
                    rng.range(sc.bounds.min[0], sc.bounds.max[0]),
                    rng.range(sc.bounds.min[1], sc.bounds.max[1]),
                    rng.range(-sc.limits.theta_max, sc.limits.theta_max),
                    rng.range(-sc.limits.phi_max, sc.limits.phi_max),
                ];
            }
            if self.world.clearance(q[0], q[1], q[2], CAP) > opts.margin {
                break;
            }
        }
        q
    }

    fn distance(&self, a: &[f64; 4], b: &[f64; 4]) -> f64 {
        let r = self.world.footprint().reach();
        let l = self.scene.car.wheelbase;
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        let dt = r * (a[2] - b[2]);
        let dp = l * (a[3] - b[3]);
        dx * dx + dy * dy + dt * dt + dp * dp
    }

    /// Plans from the scene's start to its goal (see the module docs);
    /// `progress` is called every [`PlanOptions::progress_every`]
    /// iterations and once at the end.
    ///
    /// # Errors
    ///
    /// [`PlanError::Options`] for unusable options; errors of the final
    /// exact simulation. Not finding a path is not an error: `found` is
    /// false.
    pub fn plan(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<PlanResult, PlanError> {
        if !(opts.margin.is_finite() && opts.margin >= 0.0) {
            return Err(PlanError::Options(format!(
                "margin must be >= 0 (got {})",
                opts.margin
            )));
        }
        if !(opts.step.is_finite() && opts.step > 0.0) {
            return Err(PlanError::Options(format!(
                "step must be positive (got {})",
                opts.step
            )));
        }
        let t0 = Instant::now();
        let margin = self.margin(opts);
        let mut rng = Rng::new(opts.seed);
        let mut stats = PlanStats::default();
        let sc = &self.scene;
        // Trees: 0 from the start (edge controls parent -> node), 1 from the
        // goal (edge controls node -> parent).
        let mut trees: [Vec<Node>; 2] = [
            vec![Node {
                x: sc.start,
                parent: None,
                edge: None,
            }],
            vec![Node {
                x: sc.goal,
                parent: None,
                edge: None,
            }],
        ];
        let mut found: Option<(usize, usize, Controls)> = None;
        // The direct connection first.
        if let Some(c) = self.connect(&sc.start, &sc.goal, margin, &mut stats) {
            found = Some((0, 0, c));
        }
        let every = opts.progress_every.max(1);
        let mut it = 0;
        while found.is_none() && it < opts.max_iterations {
            if let Some(tmax) = opts.max_time {
                if t0.elapsed() >= tmax {
                    break;
                }
            }
            if it % every == 0 {
                progress(&Progress {
                    iteration: it,
                    max_iterations: opts.max_iterations,
                    nodes: [trees[0].len(), trees[1].len()],
                    elapsed: t0.elapsed(),
                    done: false,
                });
            }
            // Balanced: the smaller tree grows (the narrow end of the problem).
            let a = usize::from(trees[1].len() < trees[0].len());
            it += 1;
            let q = self.sample(&mut rng, opts);
            let i = self.nearest(&trees[a], &q);
            let grown = if rng.uniform() < opts.local_rate {
                // The nearest node along the best of a few random arcs
                // towards the sample.
                let mut best = (f64::INFINITY, trees[a][i].x);
                for _ in 0..ARCS {
                    let p = self.perturb(&trees[a][i].x, &mut rng, opts);
                    let d = self.distance(&p, &q);
                    if d < best.0 {
                        best = (d, p);
                    }
                }
                let p = best.1;
                let w = Some((p[3], p[3]));
                self.extend_from(&mut trees, a, i, &p, w, margin, opts.step, &mut stats)
            } else {
                self.extend_from(&mut trees, a, i, &q, None, margin, opts.step, &mut stats)
            };
            let Some(new_a) = grown else {
                continue;
            };
            let target = trees[a][new_a].x;
            let b = 1 - a;
            let nb = self.nearest(&trees[b], &target);
            let (from, to) = if a == 0 {
                (target, trees[b][nb].x)
            } else {
                (trees[b][nb].x, target)
            };
            if let Some(c) = self.connect(&from, &to, margin, &mut stats) {
                found = Some(if a == 0 {
                    (new_a, nb, c)
                } else {
                    (nb, new_a, c)
                });
                break;
            }
            // Not connected: grow the other tree towards the new node.
            let _ = self.extend_from(
                &mut trees, b, nb, &target, None, margin, opts.step, &mut stats,
            );
        }
        stats.iterations = it;
        stats.nodes = [trees[0].len(), trees[1].len()];
        let mut bbox = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
        for n in trees.iter().flatten() {
            for i in 0..2 {
                bbox[0][i] = bbox[0][i].min(n.x[i]);
                bbox[1][i] = bbox[1][i].max(n.x[i]);
            }
        }
        stats.explored = bbox;
        let mut result = PlanResult {
            found: false,
            controls: Controls {
                segments: Vec::new(),
                inputs: Some(InputKind::Chained),
            },
            waypoints: Vec::new(),
            path: Trajectory {
                t: Vec::new(),
                states: Vec::new(),
            },
            final_error: f64::INFINITY,
            min_clearance: f64::NAN,
            certified_clearance: f64::NAN,
            max_phi: f64::NAN,
            max_theta: f64::NAN,
            stats,
        };
        if let Some((na, nb, conn)) = found {
            // Waypoints and legs: start tree root..na, the connection, goal
            // tree nb..root.
            let mut chain = Vec::new();
            let mut k = Some(na);
            while let Some(i) = k {
                chain.push(i);
                k = trees[0][i].parent;
            }
            chain.reverse();
            let mut way: Vec<[f64; 4]> = chain.iter().map(|&i| trees[0][i].x).collect();
            let mut legs: Vec<Controls> = chain[1..]
                .iter()
                .map(|&i| trees[0][i].edge.clone().expect("non-root nodes have edges"))
                .collect();
            legs.push(conn);
            let mut k = Some(nb);
            while let Some(i) = k {
                way.push(trees[1][i].x);
                if let Some(e) = &trees[1][i].edge {
                    legs.push(e.clone());
                }
                k = trees[1][i].parent;
            }
            result.stats.waypoints[0] = way.len();
            if opts.shorten {
                (way, legs) = self.shorten(way, legs, margin, &mut result.stats);
            }
            result.stats.waypoints[1] = way.len();
            self.finish(&mut result, way, &legs, margin)?;
        }
        result.stats.elapsed = t0.elapsed();
        progress(&Progress {
            iteration: result.stats.iterations,
            max_iterations: opts.max_iterations,
            nodes: result.stats.nodes,
            elapsed: result.stats.elapsed,
            done: true,
        });
        Ok(result)
    }

    fn nearest(&self, tree: &[Node], q: &[f64; 4]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, n) in tree.iter().enumerate() {
            let d = self.distance(&n.x, q);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// A random pose near `x` that the car can reach: the end of a circular
    /// arc from `x` (forwards or backwards, length `0.2..step`, steering
    /// within the limits), with a random steering angle there.
    fn perturb(&self, x: &[f64; 4], rng: &mut Rng, opts: &PlanOptions) -> [f64; 4] {
        let lim = &self.scene.limits;
        let l = self.scene.car.wheelbase;
        // Log-uniform lengths in 0.1..step: short moves are as frequent as long ones.
        let len = 0.1
            * (opts.step.max(0.2) / 0.1).powf(rng.uniform())
            * if rng.uniform() < 0.5 { -1.0 } else { 1.0 };

        // Half of the arcs at (almost) full lock: the moves of tight spaces.
        let phi = if rng.uniform() < 0.5 {
            0.97 * lim.phi_max * if rng.uniform() < 0.5 { -1.0 } else { 1.0 }
        } else {
            0.97 * rng.range(-lim.phi_max, lim.phi_max)
        };
        let kappa = phi.tan() / l;
        let mut th = x[2] + kappa * len;
        th = th.clamp(-lim.theta_max, lim.theta_max);
        let (px, py) = if (th - x[2]).abs() < 1e-9 || kappa.abs() < 1e-9 {
            (x[0] + len * x[2].cos(), x[1] + len * x[2].sin())
        } else {
            let k = (th - x[2]) / len;
            (
                x[0] + (th.sin() - x[2].sin()) / k,
                x[1] - (th.cos() - x[2].cos()) / k,
            )
        };
        [px, py, th, (kappa * l).atan()]
    }

    /// A certified local path from `a` to `b`: the exact steering, or else
    /// the exact steering between the two poses with straight wheels
    /// (turned in place at both ends).
    fn connect(
        &self,
        a: &[f64; 4],
        b: &[f64; 4],
        margin: f64,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        for wheels in [None, Some((0.0, 0.0))] {
            if let Some(loc) = self.steer(a, b, wheels, stats) {
                stats.local_paths += 1;
                let ck = self.certify(&loc, margin, f64::INFINITY);
                stats.clearance_queries += ck.queries;
                if ck.complete {
                    return Some(loc.prefix(loc.segs.len(), 0.0));
                }
            }
        }
        None
    }

    /// Extends tree `t` from node `n` towards `q` by the certified prefix of
    /// the steered path; returns the new node.
    #[allow(clippy::too_many_arguments)]
    fn extend_from(
        &self,
        trees: &mut [Vec<Node>; 2],
        t: usize,
        n: usize,
        q: &[f64; 4],
        wheels: Option<(f64, f64)>,
        margin: f64,
        step: f64,
        stats: &mut PlanStats,
    ) -> Option<usize> {
        let from = trees[t][n].x;
        let loc = self.steer(&from, q, wheels, stats)?;
        stats.local_paths += 1;
        let ck = self.certify(&loc, margin, step);
        stats.clearance_queries += ck.queries;
        // A path cut short ends at its last point with some slack, so that
        // the new node can move on in every direction.
        let (seg, s, travel) = if ck.complete || ck.travel >= step {
            (ck.seg, ck.s, ck.travel)
        } else {
            ck.good
        };
        if travel < 0.02 * step.min(1.0) {
            return None;
        }
        let prefix = loc.prefix(seg, s);
        if prefix.segments.is_empty() {
            return None;
        }
        let x = self.physical(&loc.at(seg, s));
        let edge = if t == 0 { prefix } else { reversed(&prefix) };
        trees[t].push(Node {
            x,
            parent: Some(n),
            edge: Some(edge),
        });
        Some(trees[t].len() - 1)
    }

    /// Greedy shortening: from each waypoint, the farthest later one that a
    /// single certified steering reaches.
    fn shorten(
        &self,
        way: Vec<[f64; 4]>,
        legs: Vec<Controls>,
        margin: f64,
        stats: &mut PlanStats,
    ) -> (Vec<[f64; 4]>, Vec<Controls>) {
        let n = way.len();
        let mut out_w = vec![way[0]];
        let mut out_l = Vec::new();
        let mut i = 0;
        while i + 1 < n {
            let mut next = None;
            for j in (i + 2..n).rev() {
                if let Some(c) = self.connect(&way[i], &way[j], margin, stats) {
                    next = Some((j, c));
                    break;
                }
            }
            match next {
                Some((j, c)) => {
                    out_w.push(way[j]);
                    out_l.push(c);
                    i = j;
                }
                None => {
                    out_w.push(way[i + 1]);
                    out_l.push(legs[i].clone());
                    i += 1;
                }
            }
        }
        (out_w, out_l)
    }

    /// The concatenated controls, re-certified from the start as one path,
    /// and the exact simulation of the result.
    fn finish(
        &self,
        result: &mut PlanResult,
        way: Vec<[f64; 4]>,
        legs: &[Controls],
        margin: f64,
    ) -> Result<(), PlanError> {
        let sc = &self.scene;
        let controls = concat(legs);
        let loc = Local::new(self.z(&sc.start), &controls)?;
        let ck = self.certify(&loc, margin / 2.0, f64::INFINITY);
        result.stats.clearance_queries += ck.queries;
        if !ck.complete {
            // Rounding moved the concatenated path off its certified legs:
            // report failure rather than an uncertified path.
            return Ok(());
        }
        let samples = (controls.segments.len() * 40).max(200);
        let sim = SimOptions::new(Method::Exact).samples(samples)?;
        let traj = simulate(&self.car, &sc.start, &controls, &sim)?;
        let end = traj.final_state();
        result.final_error = end
            .iter()
            .zip(&sc.goal)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        result.found = true;
        result.controls = controls;
        result.waypoints = way;
        result.path = traj;
        result.min_clearance = ck.min_clearance;
        result.certified_clearance = ck.certified.min(ck.min_clearance);
        result.max_phi = ck.max_phi;
        result.max_theta = ck.max_theta;
        Ok(())
    }

    /// Re-checks a path: the exact trajectory of `controls` from the start,
    /// evaluated every `spacing` of travel along `x` (and at every segment
    /// end), must not intersect an obstacle or leave the bounds (parry's
    /// intersection test). Returns the number of poses checked, or the
    /// first pose that fails.
    ///
    /// # Errors
    ///
    /// The pose `(x, y, theta, phi)` that intersects; [`PlanError`] for
    /// controls the planner cannot evaluate.
    pub fn recheck(
        &self,
        controls: &Controls,
        spacing: f64,
    ) -> Result<Result<usize, [f64; 4]>, PlanError> {
        let loc = Local::new(self.z(&self.scene.start), controls)?;
        let mut count = 0;
        for (k, g) in loc.segs.iter().enumerate() {
            let travel = g.b[0].iter().fold(0.0f64, |m, a| m + a.abs()) * g.dur;
            let n = ((travel / spacing.max(1e-6)).ceil() as usize).max(1);
            for i in 0..=n {
                let x = self.physical(&loc.at(k, g.dur * i as f64 / n as f64));
                count += 1;
                if self.world.intersects(x[0], x[1], x[2]) {
                    return Ok(Err(x));
                }
            }
        }
        Ok(Ok(count))
    }

    /// The exact endpoint of `controls` from the start, by the planner's
    /// polynomial evaluation of the chained form.
    ///
    /// # Errors
    ///
    /// [`PlanError`] for controls the planner cannot evaluate.
    pub fn endpoint(&self, controls: &Controls) -> Result<[f64; 4], PlanError> {
        let loc = Local::new(self.z(&self.scene.start), controls)?;
        Ok(loc.end().map_or(self.scene.start, |z| self.physical(&z)))
    }

    /// Draws the scene (obstacles, walls of the bounds), the path and the
    /// footprint along it (`outlines` of them) to an SVG file.
    ///
    /// # Errors
    ///
    /// [`PlanError::System`] when the plot cannot be written.
    pub fn plot(
        &self,
        path: &std::path::Path,
        title: &str,
        result: &PlanResult,
        outlines: usize,
    ) -> Result<(), PlanError> {
        let traj = if result.found {
            result.path.clone()
        } else {
            Trajectory {
                t: vec![0.0, 1.0],
                states: vec![self.scene.start.to_vec(), self.scene.goal.to_vec()],
            }
        };
        crate::plot::plot_car_path(
            path,
            title,
            &traj,
            &self.scene.car,
            outlines,
            &self.scene.outlines(),
        )?;
        Ok(())
    }
}

#[derive(Clone, Debug)]
struct Node {
    x: [f64; 4],
    parent: Option<usize>,
    edge: Option<Controls>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_evaluation_matches_the_exact_simulation() {
        let car = KinematicCar::new(2.7).unwrap();
        let u = Controls::from_json(
            r#"{"inputs": "chained", "segments": [{"duration": 1.5, "u": [1.2, {"poly": [0.1, -0.3, 0.2]}]},
                                                    {"duration": 0.7, "u": [-0.8, {"poly": [0.05]}]}]}"#,
        )
        .unwrap();
        let x0 = [1.0, 2.0, 0.2, -0.1];
        let sim = simulate(&car, &x0, &u, &SimOptions::new(Method::Exact)).unwrap();
        let z0 = chained_coordinates(2.7, &x0);
        let loc = Local::new(z0, &u).unwrap();
        let z = loc.end().unwrap();
        let back = car.from_new(&z);
        for (a, b) in back.iter().zip(sim.final_state()) {
            assert!((a - b).abs() < 1e-12, "{back:?} {:?}", sim.final_state());
        }
        // Reversal: back to x0.
        let rev = Local::new(z, &reversed(&u)).unwrap();
        let z1 = rev.end().unwrap();
        for (a, b) in z1.iter().zip(&z0) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn taylor_bound_holds() {
        let p = [0.3, -1.0, 2.0, -0.5, 0.1];
        let s0 = 0.4;
        let sh = pshift(&p, s0);
        assert!((sh[0] - peval(&p, s0)).abs() < 1e-14);
        let h = 0.3;
        let bound = pvar(&sh, h);
        for i in 0..=100 {
            let s = s0 + h * i as f64 / 100.0;
            assert!((peval(&p, s) - peval(&p, s0)).abs() <= bound + 1e-14);
        }
    }
}
