//! The vehicle of a scene: a car-like system in chained form, the map
//! between its chained and physical states, its bodies and the bounds the
//! certification takes from it (see [`Vehicle`]).

use std::ops::{Deref, DerefMut};
use std::path::Path;
use std::sync::Arc;

use lie_core::{Rational, Spec, SpecParameter};
use lie_reduction::UPoly;

use crate::{
    CarGeometry, ControlSystem, Exact, KinematicCar, LieSystemSteerer, SpecSystem,
    chained_coordinates,
};

use super::error::{PlanError, SceneProblem, scene_err};

/// The state of a vehicle (physical or chained), at most
/// [`VehicleState::CAPACITY`] coordinates, stored inline (`Copy`).
///
/// It reads as a slice (`Deref<Target = [f64]>`) and compares with arrays.
///
/// # Examples
///
/// ```
/// use lie_systems::VehicleState;
///
/// let x = VehicleState::from([1.0, 2.0, 0.5]);
/// assert_eq!(x.len(), 3);
/// assert_eq!(x, [1.0, 2.0, 0.5]);
/// assert_eq!(format!("{x:?}"), "[1.0, 2.0, 0.5]");
/// assert!(VehicleState::new(&[0.0; 9]).is_none());
/// ```
#[derive(Clone, Copy, PartialEq)]
pub struct VehicleState {
    len: usize,
    v: [f64; VehicleState::CAPACITY],
}

impl VehicleState {
    /// The most coordinates a vehicle state has (8).
    pub const CAPACITY: usize = 8;

    /// The state with coordinates `x` (`None` beyond
    /// [`VehicleState::CAPACITY`]).
    pub fn new(x: &[f64]) -> Option<VehicleState> {
        (x.len() <= VehicleState::CAPACITY).then(|| {
            let mut v = [0.0; VehicleState::CAPACITY];
            v[..x.len()].copy_from_slice(x);
            VehicleState { len: x.len(), v }
        })
    }

    /// `n` zeros.
    pub(crate) fn zeros(n: usize) -> VehicleState {
        VehicleState {
            len: n.min(VehicleState::CAPACITY),
            v: [0.0; VehicleState::CAPACITY],
        }
    }
}

impl Deref for VehicleState {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.v[..self.len]
    }
}

impl DerefMut for VehicleState {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.v[..self.len]
    }
}

impl<const N: usize> From<[f64; N]> for VehicleState {
    /// # Panics
    ///
    /// At compile time for `N` above [`VehicleState::CAPACITY`].
    fn from(x: [f64; N]) -> VehicleState {
        const { assert!(N <= VehicleState::CAPACITY) };
        VehicleState::new(&x).expect("N is within the capacity")
    }
}

impl<const N: usize> PartialEq<[f64; N]> for VehicleState {
    fn eq(&self, other: &[f64; N]) -> bool {
        **self == other[..]
    }
}

impl std::fmt::Debug for VehicleState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl serde::Serialize for VehicleState {
    /// As the list of its coordinates.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.iter())
    }
}

impl<'a> IntoIterator for &'a VehicleState {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// The shape of a [`Vehicle`]: its chained dimension, the meaning of its
/// state and its bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleKind {
    /// The kinematic car: state `(x, y, theta, phi)` (rear-axle midpoint,
    /// heading, steering angle), chained form in `R^4`, one body.
    Car,
    /// The unicycle (differential drive): state `(x, y, theta)` (axle
    /// midpoint, heading), chained form in `R^3`, one body, no steering
    /// angle.
    Unicycle,
    /// A unicycle pulling a trailer hitched at its axle: state `(x, y,
    /// theta, psi)` (the trailer's axle midpoint and heading, the hitch
    /// angle), chained form in `R^4`, two bodies (the trailer, and the
    /// tractor at the hitch `(x + d cos theta, y + d sin theta)` with heading
    /// `theta + psi`).
    Trailer,
}

/// The vehicle of a [`Scene`](crate::Scene): a car-like control system
/// whose chained form the planner steers, and the footprints of its
/// bodies.
///
/// The system is built in (`kinematic-car`, `unicycle`, `trailer`: the
/// spec files `examples/systems/kinematic-car.toml`,
/// `differential-drive.toml` and `trailer.toml`) or a spec file with a
/// `lie_form` in chained form. The planner needs the chained state `z`
/// as exact polynomials along a local path, and from it the physical state:
///
/// - **Unicycle** (`chained:3`, [`VehicleKind::Unicycle`]): the library
///   verifies the spec's `lie_form` `z = (x, tan theta, y)` exactly,
///   `z1' = b1`, `z2' = b2`, `z3' = b1 z2`, and derives the feedback `v =
///   b1 / cos theta`, `omega = cos^2 theta b2`. Back: `x = z1`, `y = z3`,
///   `theta = atan z2`.
/// - **Car and trailer** (`chained:4`): `z = (x, tan a sec^3 theta / p, tan
///   theta, y)` with `a = phi`, `p = l` the wheelbase (the car spec's
///   `lie_form`, with its feedback), or `a = psi` the hitch angle and `p =
///   d` the hitch length (the trailer spec's `lie_form`, its feedback
///   derived by the library). Back: `x = z1`, `y = z4`, `theta = atan z3`,
///   `a = atan(p z2 / (1 + z3^2)^(3/2))`.
///
/// A spec file's coordinates are checked against these maps at sample
/// states (the scale `p` read back from them must agree with the one given
/// to 1e-9 relative), so a spec that is not one of these shapes is refused,
/// naming the field `vehicle.system`. The kind is the system's: of four
/// states, the car's first input leaves the steering angle alone, the
/// trailer's turns the hitch angle against the heading (see
/// [`Vehicle::new`]).
///
/// **The bounds of the certification.** On a step `[s, s + h]` the
/// variation of each chained polynomial is bounded by its Taylor
/// coefficients (`var p = sup |p(s + t) - p(s)| <= sum_k |p_k| h^k`, with
/// `|d atan| <= |d tan|`). A point of the car, the unicycle or the trailer
/// (the first of [`Vehicle::bodies`], at `(x, y, theta)`,
/// reach `R1` from its reference point) moves at most `var x + var y + R1
/// var tan theta`. The tractor's reference point moves at most `var x +
/// var y + d var tan theta`, and its heading `theta + psi` at most `var tan
/// theta + var tan psi`, with `tan psi = d z2 g(z3)`, `g(t) = (1 +
/// t^2)^(-3/2)`, `|g| <= 1`, `|g'| <= 3/2 (5/4)^(-5/2) < 0.8587`, so `var tan
/// psi <= d (var z2 + 0.8587 sup|z2| var z3)`: a point of the tractor
/// (reach `R2` from its axle) moves at most `var x + var y + d var tan
/// theta + R2 (var tan theta + var tan psi)`. The certification compares the
/// largest of these with the smallest clearance of the bodies, the same
/// rigorous bound on every body. `|tan a| <= p sup|z2| / (1 + inf
/// z3^2)^(3/2)` bounds the steering or hitch angle; the unicycle has none
/// (the steering-angle limit, the standstill rule on it and the rate bound
/// `|dphi/ds|` do not apply: a differential drive turns in place, at
/// stops by the standstill rule, as a segment with `b1 = 0`).
///
/// # Examples
///
/// ```
/// use lie_systems::{CarGeometry, Vehicle, VehicleKind, VehicleState};
///
/// let body = CarGeometry { length: 0.6, width: 0.5, wheelbase: f64::NAN, rear_overhang: 0.3 };
/// let v = Vehicle::new("unicycle", &[], body, None).unwrap();
/// assert_eq!((v.kind(), v.dim()), (VehicleKind::Unicycle, 3));
/// let x = VehicleState::from([1.0, 2.0, 0.3]);
/// let z = v.to_chained(&x);
/// assert!((z[1] - 0.3f64.tan()).abs() < 1e-15 && z[2] == 2.0);
/// assert!(v.from_chained(&z).iter().zip(&x).all(|(a, b)| (a - b).abs() < 1e-15));
/// assert!(Vehicle::new("brockett", &[], body, None).is_err());
/// ```
#[derive(Clone)]
pub struct Vehicle {
    kind: VehicleKind,
    system: String,
    parameters: Vec<(String, f64)>,
    scale: f64,
    bodies: Vec<CarGeometry>,
    dynamics: Arc<dyn ControlSystem>,
    steerer: LieSystemSteerer,
}

/// The spec of the built-in car (its wheelbase a parameter).
const CAR: &str = include_str!("../../../examples/systems/kinematic-car.toml");
/// The spec of the built-in unicycle in chained coordinates.
const DIFFERENTIAL_DRIVE: &str = include_str!("../../../examples/systems/differential-drive.toml");
/// The spec of the built-in trailer.
const TRAILER: &str = include_str!("../../../examples/systems/trailer.toml");

/// The relative tolerance of the scale read back from a spec's
/// coordinates against the value given for it (the read-back is exact to
/// rounding: a few ulps).
const SCALE_TOLERANCE: f64 = 1e-9;

/// `sup |g'|` for `g(t) = (1 + t^2)^(-3/2)`: `3/2 (5/4)^(-5/2) =
/// 0.858650...`, rounded up.
const G_SLOPE: f64 = 0.8587;

impl std::fmt::Debug for Vehicle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Vehicle")
            .field("kind", &self.kind)
            .field("system", &self.system)
            .field("scale", &self.scale)
            .field("bodies", &self.bodies)
            .finish()
    }
}

fn system_err(problem: SceneProblem) -> PlanError {
    scene_err("vehicle.system", problem)
}

impl Vehicle {
    /// The built-in vehicles' names.
    pub const NAMES: &'static [&'static str] = &["kinematic-car", "unicycle", "trailer"];

    /// The car of a scene without a vehicle field: the built-in
    /// kinematic car with the footprint (and wheelbase) `car`.
    ///
    /// # Errors
    ///
    /// The errors of the car's construction.
    pub fn car(car: CarGeometry) -> Result<Vehicle, PlanError> {
        Vehicle::new("kinematic-car", &[], car, None)
    }

    /// The vehicle `system` (a built-in name, [`Vehicle::NAMES`], or the
    /// path of a spec file) with the spec parameters `parameters` (name,
    /// value), the footprint `body` of the car, the unicycle or the
    /// tractor (the scene's `car`) and `trailer` of the trailer.
    ///
    /// The scale (the car's wheelbase `l`, the trailer's hitch length `d`)
    /// is the value given, `body.wheelbase` or the parameter, which the
    /// spec's coordinates must agree with; every parameter of the spec is
    /// required, but the car's when `body.wheelbase` gives it (the built-in
    /// car's `l`: the spec's placeholder value is no default). A spec file's `chained:3` is a unicycle; of four states,
    /// it is a car when its first input leaves the last state alone (the
    /// steering angle), a trailer when it turns the last state against the
    /// heading (the hitch angle; the tractor's heading is fixed while
    /// driving), and a trailer needs `trailer`, the others refuse it.
    ///
    /// # Errors
    ///
    /// [`PlanError::Scene`] naming `vehicle.system` for an unknown system,
    /// a spec that does not build or has no `lie_form` in chained form of
    /// a vehicle's shape; `vehicle.parameters` for a parameter the spec
    /// does not have; `vehicle.trailer` for a trailer without its footprint
    /// or a footprint for a vehicle without a trailer; `car.wheelbase` for
    /// a wheelbase that contradicts the spec's or is not positive, or is
    /// given for a vehicle that has none (`vehicle.trailer.wheelbase` too);
    /// [`SceneProblem::Required`] naming `car.wheelbase` (the built-in
    /// car) or `vehicle.parameters.NAME` for a spec parameter not given
    /// (the built-in trailer's hitch length `d`; a spec file's), unless
    /// `body.wheelbase` gives the car's.
    pub fn new(
        system: &str,
        parameters: &[(String, f64)],
        body: CarGeometry,
        trailer: Option<CarGeometry>,
    ) -> Result<Vehicle, PlanError> {
        let mut params: Vec<(String, Rational)> = Vec::new();
        for (name, value) in parameters {
            let r = SpecParameter::parse_value(&format!("{value}")).ok_or_else(|| {
                scene_err(
                    &format!("vehicle.parameters.{name}"),
                    SceneProblem::WrongType {
                        expected: "a finite number",
                        found: value.to_string(),
                    },
                )
            })?;
            params.push((name.clone(), r));
        }
        let spec_err = |e: crate::SystemError| {
            let message = e.to_string();
            match parameters
                .iter()
                .find(|(n, _)| message.contains(&format!("'{n}'")))
            {
                Some((n, _)) => scene_err(
                    &format!("vehicle.parameters.{n}"),
                    SceneProblem::Spec { message },
                ),
                None => system_err(SceneProblem::Spec { message }),
            }
        };
        let dynamics: Arc<dyn ControlSystem> = match system {
            "kinematic-car" if parameters.is_empty() && !body.wheelbase.is_nan() => {
                if !(body.wheelbase.is_finite() && body.wheelbase > 0.0) {
                    return Err(scene_err(
                        "car.wheelbase",
                        SceneProblem::NotPositive {
                            value: body.wheelbase,
                        },
                    ));
                }
                Arc::new(KinematicCar::new(body.wheelbase).map_err(spec_err)?)
            }
            _ if Vehicle::NAMES.contains(&system) || Path::new(system).is_file() => {
                let spec = match system {
                    "kinematic-car" => Spec::parse(CAR, "kinematic-car.toml"),
                    "unicycle" => Spec::parse(DIFFERENTIAL_DRIVE, "differential-drive.toml"),
                    "trailer" => Spec::parse(TRAILER, "trailer.toml"),
                    path => Spec::from_file(Path::new(path)),
                }
                .map_err(|e| spec_err(e.into()))?;
                // Every parameter of the spec given (its wheelbase or hitch
                // length has no default), but the car's wheelbase, which
                // `car.wheelbase` may give.
                let declared = spec.system.as_ref().map_or(&[][..], |s| &s.parameters[..]);
                if let Some(p) = declared
                    .iter()
                    .find(|p| !parameters.iter().any(|(n, _)| *n == p.name))
                {
                    if body.wheelbase.is_nan() {
                        let field = match system {
                            "kinematic-car" => "car.wheelbase".to_string(),
                            _ => format!("vehicle.parameters.{}", p.name),
                        };
                        return Err(scene_err(
                            &field,
                            SceneProblem::Required {
                                name: p.name.clone(),
                            },
                        ));
                    }
                }
                Arc::new(SpecSystem::new(&spec, &params).map_err(spec_err)?)
            }
            _ => {
                return Err(system_err(SceneProblem::UnknownSystem {
                    known: Vehicle::NAMES,
                }));
            }
        };
        let not_chained = |reason: String| system_err(SceneProblem::NotChained { reason });
        let Exact::Feedback(form) = dynamics.exact() else {
            return Err(not_chained(match dynamics.exact() {
                Exact::LieSystem(_) => {
                    "its fields are a Lie system themselves, with no lie_form to a car-like vehicle's chained form".into()
                }
                _ => dynamics
                    .no_exact_reason()
                    .unwrap_or("it has no lie_form")
                    .to_string(),
            }));
        };
        let lie = form.lie_system();
        let n = lie.state().len();
        if !lie.is_chained_form() {
            return Err(not_chained(
                "its lie_form's fields are not the chained form (z1' = b1, z2' = b2, z_(k+1)' = b1 z_k)".into(),
            ));
        }
        // The spec's sample states (also for its coordinates, below).
        let samples: &[[f64; 4]] = &[
            [0.3, -0.2, 0.4, 0.5],
            [1.5, 2.0, -0.7, -0.3],
            [-2.0, 0.5, 0.1, 0.9],
        ];
        let kind = match n {
            3 => VehicleKind::Unicycle,
            4 => four_states(dynamics.as_ref(), samples).ok_or_else(|| {
                not_chained(
                    "its first input neither leaves the fourth state alone (a car's steering angle) nor turns it against the heading (a trailer's hitch angle, the tractor's heading theta + psi fixed while driving)".into(),
                )
            })?,
            _ => {
                return Err(not_chained(format!(
                    "its lie_form is the chained form in R^{n}; the planner's vehicles have 3 (unicycle) or 4 (car, trailer) chained states"
                )));
            }
        };
        match (kind, trailer.is_some()) {
            (VehicleKind::Trailer, false) => {
                return Err(scene_err("vehicle.trailer", SceneProblem::Missing));
            }
            (VehicleKind::Car | VehicleKind::Unicycle, true) => {
                return Err(scene_err(
                    "vehicle.trailer",
                    SceneProblem::UnknownField {
                        known: &["system", "parameters"],
                    },
                ));
            }
            _ => {}
        }
        // The spec's coordinates against the planner's map, and the scale
        // `p` read from them.
        // `p` read back from the spec's coordinates (to rounding), and the
        // value given for it (the wheelbase, the parameter that set it)
        // as the scale when the read-back agrees with it.
        let read = if n == 4 {
            let x = samples[0];
            let z = form.to_new(&x).map_err(spec_err)?;
            x[3].tan() / (z[1] * x[2].cos().powi(3))
        } else {
            1.0
        };
        let agrees = |given: f64| (given - read).abs() <= SCALE_TOLERANCE * given.abs();
        let spec = parameters
            .iter()
            .map(|(_, x)| *x)
            .find(|x| n == 4 && agrees(*x))
            .unwrap_or(read);
        let scale = if kind == VehicleKind::Car && !body.wheelbase.is_nan() {
            if !agrees(body.wheelbase) {
                return Err(scene_err(
                    "car.wheelbase",
                    SceneProblem::Wheelbase {
                        value: body.wheelbase,
                        spec,
                    },
                ));
            }
            body.wheelbase
        } else {
            spec
        };
        if !(scale.is_finite() && scale > 0.0) {
            // The wheelbase or hitch length: the parameter that set it.
            let field = parameters
                .iter()
                .find(|(_, x)| (x - scale).abs() <= SCALE_TOLERANCE * x.abs().max(1.0))
                .map_or("vehicle.system".to_string(), |(k, _)| {
                    format!("vehicle.parameters.{k}")
                });
            return Err(scene_err(
                &field,
                SceneProblem::NotPositive { value: scale },
            ));
        }
        let mut v = Vehicle {
            kind,
            system: system.to_string(),
            parameters: parameters.to_vec(),
            scale,
            bodies: Vec::new(),
            dynamics: dynamics.clone(),
            steerer: LieSystemSteerer::new_chained(lie)?,
        };
        for x in samples {
            let x = VehicleState::new(&x[..n]).expect("n <= 4");
            let want = form.to_new(&x).map_err(spec_err)?;
            let got = v.to_chained(&x);
            let far = want
                .iter()
                .zip(&got)
                .any(|(a, b)| (a - b).abs().is_nan() || (a - b).abs() > 1e-9 * (1.0 + a.abs()));
            if far {
                return Err(not_chained(format!(
                    "its lie_form's coordinates at {x:?} are {want:?}, not those of a {} ({})",
                    if n == 3 { "unicycle" } else { "car or trailer" },
                    if n == 3 {
                        "x, tan(theta), y"
                    } else {
                        "x, tan(a) sec(theta)^3 / p, tan(theta), y"
                    }
                )));
            }
        }
        // A wheelbase only for the car: the unicycle's, the trailer's and
        // its tractor's reference points are their axles.
        let no_wheelbase = |field: &str| {
            scene_err(
                field,
                SceneProblem::UnknownField {
                    known: &["length", "width", "rear_overhang"],
                },
            )
        };
        let mut body = body;
        if kind == VehicleKind::Car {
            body.wheelbase = scale;
        } else if body.wheelbase.is_nan() {
            body.wheelbase = 0.0;
        } else {
            return Err(no_wheelbase("car.wheelbase"));
        }
        v.bodies.push(body);
        if let Some(mut t) = trailer {
            if !t.wheelbase.is_nan() {
                return Err(no_wheelbase("vehicle.trailer.wheelbase"));
            }
            // The trailer first: its axle is the reference point.
            t.wheelbase = 0.0;
            v.bodies.insert(0, t);
        }
        Ok(v)
    }

    /// The shape.
    pub fn kind(&self) -> VehicleKind {
        self.kind
    }

    /// The system as given: a built-in name or a spec file's path.
    pub fn system(&self) -> &str {
        &self.system
    }

    /// The spec parameters given (name, value).
    pub fn parameters(&self) -> &[(String, f64)] {
        &self.parameters
    }

    /// The control system (its physical state and inputs, its chained
    /// form as its `lie_form`).
    pub fn dynamics(&self) -> &dyn ControlSystem {
        self.dynamics.as_ref()
    }

    /// The exact steering of the chained form.
    pub(super) fn steerer(&self) -> &LieSystemSteerer {
        &self.steerer
    }

    /// The chained dimension `n` (the physical state has `n`
    /// coordinates too).
    pub fn dim(&self) -> usize {
        match self.kind {
            VehicleKind::Unicycle => 3,
            _ => 4,
        }
    }

    /// `p` of the chained coordinates: the car's wheelbase `l`, the
    /// trailer's hitch length `d` (1 for the unicycle).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The footprints of the bodies: the car or the unicycle; the trailer
    /// (`vehicle.trailer`) and then the tractor (the scene's `car`).
    pub fn bodies(&self) -> &[CarGeometry] {
        &self.bodies
    }

    /// Whether the state has a steering (or hitch) angle, its last
    /// coordinate.
    pub fn has_angle(&self) -> bool {
        self.kind != VehicleKind::Unicycle
    }

    /// The chained coordinates of the physical state `x`.
    pub fn to_chained(&self, x: &VehicleState) -> VehicleState {
        match self.kind {
            VehicleKind::Unicycle => VehicleState::from([x[0], x[2].tan(), x[1]]),
            _ => VehicleState::from(chained_coordinates(self.scale, x)),
        }
    }

    /// The physical state of the chained state `z`.
    pub fn from_chained(&self, z: &VehicleState) -> VehicleState {
        match self.kind {
            VehicleKind::Unicycle => VehicleState::from([z[0], z[2], z[1].atan()]),
            _ => VehicleState::from([
                z[0],
                z[3],
                z[2].atan(),
                (self.scale * z[1] / (1.0 + z[2] * z[2]).powf(1.5)).atan(),
            ]),
        }
    }

    /// The poses `(x, y, theta)` of the bodies at the physical state `x`
    /// (as [`Vehicle::bodies`]), and how many there are.
    pub fn poses(&self, x: &VehicleState) -> ([[f64; 3]; 2], usize) {
        let first = [x[0], x[1], x[2]];
        match self.kind {
            VehicleKind::Trailer => {
                let d = self.scale;
                let hitch = [x[0] + d * x[2].cos(), x[1] + d * x[2].sin(), x[2] + x[3]];
                ([first, hitch], 2)
            }
            _ => ([first, first], 1),
        }
    }

    /// A bound on how far a point of a body moves over a step (see the
    /// type's docs), from the chained polynomials `p` shifted to the step's
    /// start, the bodies' reaches `reach`, `var` the variation of a
    /// polynomial over the step and `sup` its largest magnitude there
    /// (with `var p = |p'(0)|` and `sup p = |p(0)|`, the rate of the same
    /// bound).
    pub(super) fn motion(
        &self,
        p: &[UPoly],
        reach: &[f64],
        var: &dyn Fn(&UPoly) -> f64,
        sup: &dyn Fn(&UPoly) -> f64,
    ) -> f64 {
        let n = p.len();
        let (dx, dy, dt) = (var(&p[0]), var(&p[n - 1]), var(&p[n - 2]));
        let first = dx + dy + reach[0] * dt;
        match self.kind {
            VehicleKind::Trailer => {
                let d = self.scale;
                let dpsi = d * (var(&p[1]) + G_SLOPE * sup(&p[1]) * dt);
                first.max(dx + dy + d * dt + reach[1] * (dt + dpsi))
            }
            _ => first,
        }
    }

    /// A bound of `|tan a|` of the steering or hitch angle `a` over a step
    /// (0 without one): `p sup|z2| / (1 + inf z3^2)^(3/2)`, from `sup|z2|`
    /// and `inf |z3|`.
    pub(super) fn angle_tan_bound(&self, sup_z2: f64, inf_z3: f64) -> f64 {
        if self.has_angle() {
            self.scale * sup_z2 / (1.0 + inf_z3 * inf_z3).powf(1.5)
        } else {
            0.0
        }
    }

    /// The physical state `(x, y, theta)` with the steering or hitch angle
    /// `a` when there is one.
    pub(super) fn state(&self, x: f64, y: f64, theta: f64, a: f64) -> VehicleState {
        if self.has_angle() {
            VehicleState::from([x, y, theta, a])
        } else {
            VehicleState::from([x, y, theta])
        }
    }
}

/// The kind of a vehicle of four states, from its first input's field at
/// the sample states `samples` (whose last coordinate is not 0): a car's
/// leaves the steering angle alone; a trailer's turns the hitch angle
/// against the trailer's heading (`theta' = -psi' != 0`: the tractor's
/// heading `theta + psi` is fixed while driving). `None` for neither.
fn four_states(dynamics: &dyn ControlSystem, samples: &[[f64; 4]]) -> Option<VehicleKind> {
    let (mut car, mut trailer) = (true, true);
    for x in samples {
        let mut f = [0.0; 4];
        dynamics.rhs(x, &[1.0, 0.0], &mut f).ok()?;
        let tol = 1e-9 * f.iter().fold(1.0, |m: f64, v| m.max(v.abs()));
        car &= f[3].abs() <= tol;
        trailer &= f[3].abs() > tol && (f[2] + f[3]).abs() <= tol;
    }
    match (car, trailer) {
        (true, _) => Some(VehicleKind::Car),
        (_, true) => Some(VehicleKind::Trailer),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PlanStats, Planner, Scene};

    /// The scene of `vehicle` (JSON) in free space with `obstacles`.
    fn scene(vehicle: &str, start: &str, obstacles: &str) -> Scene {
        Scene::from_json(&format!(
            r#"{{{vehicle}, "start": {start}, "goal": {start},
                "bounds": {{"min": [-10, -10], "max": [10, 10]}},
                "limits": {{"phi_max": 0.8, "theta_max": 1.2}},
                "obstacles": [{obstacles}]}}"#
        ))
        .unwrap()
    }

    /// A small ball that a corner of body `body` grazes in the middle of
    /// the local path from `a` to `b`, clear of the footprints at both
    /// ends, is caught by the certification; without it the path is
    /// certified.
    fn grazing_is_caught(vehicle: &str, a: VehicleState, b: VehicleState, body: usize) {
        let start = format!("{:?}", a.to_vec());
        let free = Planner::new(scene(vehicle, &start, "")).unwrap();
        let loc = free.steer(&a, &b, None, &mut PlanStats::default()).unwrap();
        assert!(
            free.certify(&loc, 0.01, f64::INFINITY, f64::INFINITY)
                .complete
        );
        // The middle of the longest segment (segment ends are where a
        // coarse re-check samples).
        let (k, g) = loc
            .segs
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.dur.total_cmp(&b.1.dur))
            .unwrap();
        let s = 0.5 * g.dur;
        let mid = free.physical(&loc.at(k, s));
        let (poses, _) = free.vehicle.poses(&mid);
        let p = poses[body];
        let geo = free.vehicle.bodies()[body];
        // The corner farthest from the footprints at both ends, pushed
        // out from the body's centre.
        let ends: Vec<[f64; 3]> = [a, b]
            .iter()
            .map(|x| free.vehicle.poses(x).0[body])
            .collect();
        let corner = geo
            .corners(p[0], p[1], p[2])
            .into_iter()
            .max_by(|u, v| {
                let d = |c: &(f64, f64)| {
                    ends.iter()
                        .map(|e| {
                            let (ex, ey) = (
                                e[0] + (0.5 * geo.length - geo.rear_overhang) * e[2].cos(),
                                e[1] + (0.5 * geo.length - geo.rear_overhang) * e[2].sin(),
                            );
                            (c.0 - ex).hypot(c.1 - ey)
                        })
                        .fold(f64::INFINITY, f64::min)
                };
                d(u).total_cmp(&d(v))
            })
            .unwrap();
        let centre = (
            p[0] + (0.5 * geo.length - geo.rear_overhang) * p[2].cos(),
            p[1] + (0.5 * geo.length - geo.rear_overhang) * p[2].sin(),
        );
        let (dx, dy) = (corner.0 - centre.0, corner.1 - centre.1);
        let n = dx.hypot(dy);
        let (r, depth) = (0.05, 0.002);
        let c = (
            corner.0 + (r - depth) * dx / n,
            corner.1 + (r - depth) * dy / n,
        );
        let ball = format!(
            r#"{{"ball": {{"center": [{}, {}], "radius": {r}}}}}"#,
            c.0, c.1
        );
        let grazed = Planner::new(scene(vehicle, &start, &ball)).unwrap();
        let controls = loc.prefix(loc.segs.len(), 0.0).unwrap();
        // Clear at the ends and at the points of a coarse re-check, in
        // collision in the middle.
        assert!(grazed.recheck(&controls, 10.0).unwrap().is_ok());
        assert!(grazed.intersects(&mid));
        assert!(grazed.recheck(&controls, 1e-3).unwrap().is_err());
        let ck = grazed.certify(&loc, 0.01, f64::INFINITY, f64::INFINITY);
        assert!(!ck.complete);
    }

    #[test]
    fn a_unicycle_path_grazing_an_obstacle_between_its_ends_is_rejected() {
        let v = r#""vehicle": {"system": "unicycle"},
                   "car": {"length": 0.6, "width": 0.5, "rear_overhang": 0.3}"#;
        let a = VehicleState::from([0.0, 0.0, 0.0]);
        let b = VehicleState::from([1.5, 0.8, 0.6]);
        grazing_is_caught(v, a, b, 0);
    }

    #[test]
    fn a_trailer_path_grazing_an_obstacle_with_either_body_is_rejected() {
        let v = r#""vehicle": {"system": "trailer", "parameters": {"d": 3},
                               "trailer": {"length": 3, "width": 1.6, "rear_overhang": 1}},
                   "car": {"length": 2, "width": 1.6, "rear_overhang": 0.5}"#;
        let a = VehicleState::from([-3.0, 0.0, 0.0, 0.0]);
        let b = VehicleState::from([0.0, 0.5, 0.2, 0.1]);
        grazing_is_caught(v, a, b, 1);
        grazing_is_caught(v, a, b, 0);
    }
}

#[cfg(test)]
mod bound {
    use proptest::prelude::*;

    use super::super::local::Local;
    use crate::{ControlSegment, Controls, Input, InputKind, Planner, Scene};

    /// The planners of the three vehicles in free space.
    fn planners() -> Vec<Planner> {
        [
            (r#""vehicle": {"system": "unicycle"}"#, "[0.5, -0.3, 0.2]"),
            (
                r#""vehicle": {"system": "trailer", "parameters": {"d": 2.5},
                    "trailer": {"length": 3, "width": 1.6, "rear_overhang": 1}}"#,
                "[0.5, -0.3, 0.2, -0.1]",
            ),
            (
                r#""vehicle": {"system": "kinematic-car", "parameters": {"l": 2.7}}"#,
                "[0.5, -0.3, 0.2, -0.1]",
            ),
        ]
        .iter()
        .map(|(vehicle, start)| {
            let scene = Scene::from_json(&format!(
                r#"{{{vehicle}, "car": {{"length": 2, "width": 1.6, "rear_overhang": 0.5}},
                    "start": {start}, "goal": {start},
                    "bounds": {{"min": [-50, -50], "max": [50, 50]}},
                    "limits": {{"phi_max": 1.2, "theta_max": 1.4}}}}"#
            ))
            .unwrap();
            Planner::new(scene).unwrap()
        })
        .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 32,
            failure_persistence: Some(Box::new(
                proptest::test_runner::FileFailurePersistence::Direct(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/proptest-regressions/vehicle-bound.txt"
                )),
            )),
            ..ProptestConfig::default()
        })]

        /// Over a step `[s0, s0 + h]` of random chained polynomials, no
        /// corner of any body moves farther from where it was at `s0` than
        /// [`Vehicle::motion`]'s bound (the car, the unicycle, both bodies
        /// of the trailer), sampled densely.
        #[test]
        fn no_corner_moves_farther_than_the_bound(
            b1 in prop::collection::vec(-1.0..1.0f64, 1..4),
            b2 in prop::collection::vec(-0.4..0.4f64, 1..4),
            s0 in 0.0..1.0f64,
            h in 0.01..1.0f64,
        ) {
            for planner in planners() {
                let u = Controls::new(
                    vec![ControlSegment::new(2.0, vec![
                        Input::Poly(lie_reduction::UPoly::new(b1.clone())),
                        Input::Poly(lie_reduction::UPoly::new(b2.clone())),
                    ])],
                    Some(InputKind::Chained),
                )
                .unwrap();
                let v = planner.vehicle();
                let loc = Local::new(v.to_chained(&planner.scene().start), &u).unwrap();
                let g = &loc.segs[0];
                let p: Vec<lie_reduction::UPoly> = g.z.iter().map(|p| p.shift(s0)).collect();
                let bound = v.motion(
                    &p,
                    &planner.reaches(),
                    &|p: &lie_reduction::UPoly| p.variation_bound(h),
                    &|p: &lie_reduction::UPoly| p.sup_abs_bound(h),
                );
                let corners = |s: f64| -> Vec<(f64, f64)> {
                    let x = v.from_chained(&loc.at(0, s));
                    let (poses, k) = v.poses(&x);
                    v.bodies()
                        .iter()
                        .zip(&poses[..k])
                        .flat_map(|(b, q)| b.corners(q[0], q[1], q[2]))
                        .collect()
                };
                let c0 = corners(s0);
                for i in 1..=400 {
                    let c = corners(s0 + h * i as f64 / 400.0);
                    for (a, b) in c0.iter().zip(&c) {
                        let d = (b.0 - a.0).hypot(b.1 - a.1);
                        prop_assert!(
                            d <= bound * (1.0 + 1e-9) + 1e-12,
                            "{:?}: a corner moved {d} > the bound {bound}",
                            v.kind()
                        );
                    }
                }
            }
        }
    }
}
