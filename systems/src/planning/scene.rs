//! The scene: the JSON of a planning problem (car, start and goal, bounds,
//! limits, obstacles, optionally the vehicle), parsed with errors that name
//! the field, and written back in the same format.

use serde_json::{Map, Value, json};

use crate::CarGeometry;

use super::collision::{Bounds, Obstacle, ObstacleKind, World};
use super::error::{PlanError, SceneProblem, geometry_err, scene_err};
use super::vehicle::{Vehicle, VehicleState};

/// Limits on the steering angle and the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneLimits {
    /// `|phi| <= phi_max`, `0 < phi_max < pi/2`.
    pub phi_max: f64,
    /// `|theta - alpha| <= theta_max` in the chart of angle `alpha`,
    /// `0 < theta_max < pi/2` (the chained coordinates need `|theta| <
    /// pi/2`): about the heading 0 when the start and the goal are within
    /// it, else about each leg's chart (see [`Planner`](crate::Planner),
    /// charts).
    pub theta_max: f64,
}

/// A planning problem (see the module docs for the JSON).
#[derive(Clone, Debug)]
pub struct Scene {
    /// The vehicle (the JSON's `vehicle`: `{"system": NAME or spec path,
    /// "parameters": {NAME: VALUE}, "trailer": footprint}`; without it the
    /// kinematic car of `car`, [`Vehicle::new`]).
    pub vehicle: Vehicle,
    /// The start: the vehicle's state ([`VehicleKind`](crate::VehicleKind)):
    /// `(x, y, theta, phi)` for the car (rear-axle midpoint, heading,
    /// steering), `(x, y, theta)` for the unicycle, `(x, y, theta, psi)` for
    /// the trailer (its axle, heading, the hitch angle).
    pub start: VehicleState,
    /// The goal.
    pub goal: VehicleState,
    /// The workspace; the whole footprint stays inside.
    pub bounds: Bounds,
    /// Limits on `|phi|` and `|theta|`.
    pub limits: SceneLimits,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

fn get<'a>(obj: &'a Map<String, Value>, key: &str, path: &str) -> Result<&'a Value, PlanError> {
    obj.get(key)
        .ok_or_else(|| scene_err(&join(path, key), SceneProblem::Missing))
}

/// [`SceneProblem::WrongType`]: `expected`, got `found`.
fn wrong(expected: &'static str, found: &Value) -> SceneProblem {
    SceneProblem::WrongType {
        expected,
        found: found.to_string(),
    }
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
        .ok_or_else(|| scene_err(path, wrong("an object", v)))
}

fn known(
    obj: &Map<String, Value>,
    keys: &'static [&'static str],
    path: &str,
) -> Result<(), PlanError> {
    for k in obj.keys() {
        if !keys.contains(&k.as_str()) {
            return Err(scene_err(
                &join(path, k),
                SceneProblem::UnknownField { known: keys },
            ));
        }
    }
    Ok(())
}

fn number(v: &Value, path: &str) -> Result<f64, PlanError> {
    match v.as_f64() {
        Some(x) if x.is_finite() && x.abs() > Scene::MAX_MAGNITUDE => Err(scene_err(
            path,
            SceneProblem::TooLarge {
                value: x,
                limit: Scene::MAX_MAGNITUDE,
            },
        )),
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(scene_err(path, wrong("a finite number", v))),
    }
}

fn numbers<const N: usize>(v: &Value, path: &str) -> Result<[f64; N], PlanError> {
    let a = v.as_array().ok_or_else(|| {
        scene_err(
            path,
            SceneProblem::Dimension {
                expected: N,
                found: v.to_string(),
            },
        )
    })?;
    if a.len() != N {
        return Err(scene_err(
            path,
            SceneProblem::Dimension {
                expected: N,
                found: a.len().to_string(),
            },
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
        return Err(scene_err(path, SceneProblem::NotPositive { value: x }));
    }
    Ok(x)
}

impl Scene {
    /// The largest magnitude of a number in a scene (1e12): beyond it the
    /// car's size is lost to rounding and collision geometry overflows.
    pub const MAX_MAGNITUDE: f64 = 1e12;

    /// The most obstacles a scene may have (10,000): every collision
    /// check tests each of them.
    pub const MAX_OBSTACLES: usize = 10_000;

    /// Parses and validates a scene (see the module docs).
    ///
    /// # Errors
    ///
    /// [`PlanError::Json`] with line and column for malformed JSON;
    /// [`PlanError::Scene`] naming the field for a missing or wrong field,
    /// an unknown field, a non-positive size, a non-convex or degenerate
    /// polygon, limits outside `(0, pi/2)`, a number larger than
    /// [`Scene::MAX_MAGNITUDE`], more than [`Scene::MAX_OBSTACLES`]
    /// obstacles, a start or goal of the wrong dimension for the vehicle;
    /// the errors of [`Vehicle::new`] for the `vehicle` field (an unknown
    /// system, a spec that is no vehicle, a missing parameter or trailer,
    /// a wheelbase that disagrees or means nothing).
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
                "vehicle",
            ],
            "",
        )?;
        let vehicle = top.get("vehicle");
        let car = footprint(get(top, "car", "")?, "car", vehicle.is_none())?;
        let vehicle = match vehicle {
            None => Vehicle::car(car)?,
            Some(v) => {
                let o = object(v, "vehicle")?;
                known(o, &["system", "parameters", "trailer"], "vehicle")?;
                let system = get(o, "system", "vehicle")?;
                let system = system
                    .as_str()
                    .ok_or_else(|| scene_err("vehicle.system", wrong("a string", system)))?;
                let mut parameters = Vec::new();
                if let Some(p) = o.get("parameters") {
                    for (name, x) in object(p, "vehicle.parameters")? {
                        let path = format!("vehicle.parameters.{name}");
                        parameters.push((name.clone(), number(x, &path)?));
                    }
                }
                let trailer = o
                    .get("trailer")
                    .map(|t| footprint(t, "vehicle.trailer", false))
                    .transpose()?;
                Vehicle::new(system, &parameters, car, trailer)?
            }
        };
        let state = |key: &str| -> Result<VehicleState, PlanError> {
            let x = get(top, key, "")?;
            match vehicle.dim() {
                3 => Ok(numbers::<3>(x, key)?.into()),
                _ => Ok(numbers::<4>(x, key)?.into()),
            }
        };
        let start = state("start")?;
        let goal = state("goal")?;
        let b = object(get(top, "bounds", "")?, "bounds")?;
        known(b, &["min", "max"], "bounds")?;
        let bounds = Bounds::new(
            numbers::<2>(get(b, "min", "bounds")?, "bounds.min")?,
            numbers::<2>(get(b, "max", "bounds")?, "bounds.max")?,
        )
        .map_err(geometry_err("bounds"))?;
        let l = object(get(top, "limits", "")?, "limits")?;
        known(l, &["phi_max", "theta_max"], "limits")?;
        let mut lim = [0.0; 2];
        for (i, name) in ["phi_max", "theta_max"].iter().enumerate() {
            let path = format!("limits.{name}");
            let x = number(get(l, name, "limits")?, &path)?;
            if !(x > 0.0 && x < std::f64::consts::FRAC_PI_2) {
                return Err(scene_err(&path, SceneProblem::AngleLimit { value: x }));
            }
            lim[i] = x;
        }
        let limits = SceneLimits {
            phi_max: lim[0],
            theta_max: lim[1],
        };
        let mut obstacles = Vec::new();
        if let Some(list) = top.get("obstacles") {
            let list = list
                .as_array()
                .ok_or_else(|| scene_err("obstacles", wrong("a list", list)))?;
            if list.len() > Scene::MAX_OBSTACLES {
                return Err(scene_err(
                    "obstacles",
                    SceneProblem::TooManyObstacles {
                        count: list.len(),
                        limit: Scene::MAX_OBSTACLES,
                    },
                ));
            }
            for (i, o) in list.iter().enumerate() {
                obstacles.push(parse_obstacle(o, &format!("obstacles[{i}]"))?);
            }
        }
        Ok(Scene {
            vehicle,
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
        // A wheelbase only for the car (the unicycle's and the trailer's
        // bodies have none).
        let car = self.vehicle.kind() == super::vehicle::VehicleKind::Car;
        let geo = |g: &CarGeometry| {
            let mut o = json!({"length": g.length, "width": g.width, "wheelbase": g.wheelbase, "rear_overhang": g.rear_overhang});
            if !car {
                o.as_object_mut().map(|m| m.remove("wheelbase"));
            }
            o
        };
        let mut out = json!({
            "car": geo(self.car()),
            "start": self.start.to_vec(),
            "goal": self.goal.to_vec(),
            "bounds": {"min": self.bounds.min, "max": self.bounds.max},
            "limits": {"phi_max": self.limits.phi_max, "theta_max": self.limits.theta_max},
            "obstacles": obstacles,
        });
        let v = &self.vehicle;
        if v.system() != "kinematic-car" || !v.parameters().is_empty() {
            let mut o = json!({"system": v.system()});
            if !v.parameters().is_empty() {
                let p: Map<String, Value> = v
                    .parameters()
                    .iter()
                    .map(|(k, x)| (k.clone(), json!(x)))
                    .collect();
                o["parameters"] = Value::Object(p);
            }
            if v.kind() == super::vehicle::VehicleKind::Trailer {
                o["trailer"] = geo(&v.bodies()[0]);
            }
            out["vehicle"] = o;
        }
        out
    }

    /// The parallel-parking scene of `examples/parallel-parking.json`: a car
    /// 4.5 x 1.8 m, wheelbase 2.7 m, rear overhang 0.9 m, `|phi| <= 0.6`;
    /// a curb along `y = 0`, two parked cars 0.2 m from it with a slot of
    /// 1.2 car lengths (5.4 m) between them; the start in the driving lane
    /// beside the front parked car, the goal in the middle of the slot.
    pub fn parallel_parking() -> Scene {
        Scene::from_json(PARALLEL_PARKING).expect("the built-in scene is valid")
    }

    /// The footprint of the JSON's `car` (and the car's wheelbase): the
    /// car, the unicycle or the trailer's tractor, the last of the
    /// vehicle's [`Vehicle::bodies`] (the trailer's `vehicle.trailer` is
    /// the first).
    pub fn car(&self) -> &CarGeometry {
        let bodies = self.vehicle.bodies();
        &bodies[bodies.len() - 1]
    }

    /// The collision world of the first of the vehicle's
    /// [`Vehicle::bodies`] (the car, the unicycle, the trailer; the
    /// trailer's tractor is the last).
    pub fn world(&self) -> World {
        World::new(
            &self.vehicle.bodies()[0],
            self.obstacles.clone(),
            self.bounds,
        )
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
const PARALLEL_PARKING: &str = r#"{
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

/// A footprint at `path` (`length`, `width`, `rear_overhang`, and
/// `wheelbase`: required with `wheelbase`, otherwise NaN when absent).
fn footprint(v: &Value, path: &str, wheelbase: bool) -> Result<CarGeometry, PlanError> {
    let c = object(v, path)?;
    known(c, &["length", "width", "wheelbase", "rear_overhang"], path)?;
    let p = |k: &str| join(path, k);
    let car = CarGeometry {
        length: positive(get(c, "length", path)?, &p("length"))?,
        width: positive(get(c, "width", path)?, &p("width"))?,
        wheelbase: match c.get("wheelbase") {
            None if !wheelbase => f64::NAN,
            _ => positive(get(c, "wheelbase", path)?, &p("wheelbase"))?,
        },
        rear_overhang: number(get(c, "rear_overhang", path)?, &p("rear_overhang"))?,
    };
    if car.rear_overhang < 0.0 || car.rear_overhang >= car.length {
        return Err(scene_err(
            &p("rear_overhang"),
            SceneProblem::RearOverhang {
                length: car.length,
                value: car.rear_overhang,
            },
        ));
    }
    Ok(car)
}

fn parse_obstacle(v: &Value, path: &str) -> Result<Obstacle, PlanError> {
    let o = object(v, path)?;
    if o.len() != 1 {
        return Err(scene_err(path, SceneProblem::NotOneShape));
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
            Obstacle::cuboid(center, he, angle).map_err(geometry_err(&p))
        }
        "ball" => {
            known(b, &["center", "radius"], &p)?;
            let center = numbers::<2>(get(b, "center", &p)?, &join(&p, "center"))?;
            let r = number(get(b, "radius", &p)?, &join(&p, "radius"))?;
            Obstacle::ball(center, r).map_err(geometry_err(&join(&p, "radius")))
        }
        "polygon" => {
            known(b, &["points"], &p)?;
            let pp = join(&p, "points");
            let pts = get(b, "points", &p)?
                .as_array()
                .ok_or_else(|| scene_err(&pp, SceneProblem::NotAPointList))?;
            let pts: Vec<[f64; 2]> = pts
                .iter()
                .enumerate()
                .map(|(i, q)| numbers::<2>(q, &format!("{pp}[{i}]")))
                .collect::<Result<_, _>>()?;
            Obstacle::polygon(&pts).map_err(geometry_err(&pp))
        }
        other => Err(scene_err(&join(path, other), SceneProblem::UnknownShape)),
    }
}
