//! The front-wheel driven kinematic car (Section 4.2 of the paper).

use std::sync::{Arc, Mutex};

use num_dual::DualNum;

use super::{SpecSystem, built_in};
use crate::domain::Domain;
use crate::error::{ParameterError, SystemError};
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, Feedback, RhsError};

/// The spec of the built-in `kinematic-car`
/// (`examples/systems/kinematic-car.toml`), with its `lie_form`.
pub(crate) const SPEC: &str = include_str!("../../../examples/systems/kinematic-car.toml");

/// The cars built so far, by the bits of the wheelbase (each spec is
/// read and its `lie_form` verified once per wheelbase).
static BUILT: Mutex<Vec<(u64, Arc<SpecSystem>)>> = Mutex::new(Vec::new());

/// How many wheelbases [`BUILT`] keeps.
const BUILT_MAX: usize = 64;

/// The kinematic car with its feedback to the chained form (see the module
/// docs).
///
/// State `(x, y, theta, phi)`: the midpoint of the rear axle, the heading
/// and the steering angle, with wheelbase `l` (the paper sets `l = 1`).
/// Physical inputs `c1` (rear-wheel velocity) and `c2` (steering rate),
/// (sist_Murr_Sas):
///
/// ```text
/// x' = c1,  y' = c1 tan(theta),  theta' = c1 tan(phi) sec(theta) / l,  phi' = c2,
/// ```
///
/// defined on `|theta| < pi/2`, `|phi| < pi/2`. The change of coordinates
/// (chan_coor_Kinem_car) `x1 = x, x2 = sec^3(theta) tan(phi) / l,
/// x3 = tan(theta), x4 = y` and the feedback (feedback_Kinem_car), derived
/// for a general wheelbase from `x2' = b2`,
///
/// ```text
/// c1 = b1,   c2 = -3 sin^2(phi) sec^2(theta) sin(theta) b1 / l + l cos^3(theta) cos^2(phi) b2,
/// ```
///
/// turn it into the chained form (chain_form) with inputs `b1, b2`. The
/// inverse change is `theta = arctan(x3)`, `phi = arctan(l x2 / (1 +
/// x3^2)^(3/2))` — the paper prints `phi = -arctan(...)`, a sign misprint
/// (from `x2 = sec^3(theta) tan(phi)`, `tan(phi) = x2 cos^3(theta)`); the
/// round-trip test shows it.
///
/// The system is its spec, `examples/systems/kinematic-car.toml`
/// (embedded), with the parameter `l` the wheelbase: names, fields,
/// domain, the change of coordinates, its inverse and the chained form
/// come from its `lie_form`, verified exactly once per wheelbase.
///
/// # Examples
///
/// ```
/// use lie_systems::{Feedback, KinematicCar};
///
/// let car = KinematicCar::new(2.7).unwrap();
/// let x = [1.0, -0.5, 0.3, -0.2];
/// let z = car.to_new(&x).unwrap();
/// let back = car.from_new(&z).unwrap();
/// assert!(x.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-14));
/// assert!(car.to_new(&[0.0, 0.0, 1.6, 0.0]).is_err());
/// ```
#[derive(Clone, Debug)]
pub struct KinematicCar {
    l: f64,
    spec: Arc<SpecSystem>,
}

/// The car's footprint: a `length x width` rectangle along the heading,
/// starting `rear_overhang` behind the rear axle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarGeometry {
    /// Overall length.
    pub length: f64,
    /// Overall width.
    pub width: f64,
    /// Distance between the axles.
    pub wheelbase: f64,
    /// Distance from the rear axle back to the rear bumper.
    pub rear_overhang: f64,
}

impl CarGeometry {
    /// Proportions of a passenger car for a given wheelbase (length `1.67
    /// l`, width `0.67 l`, rear overhang `0.33 l`).
    pub fn for_wheelbase(l: f64) -> CarGeometry {
        CarGeometry {
            length: 1.67 * l,
            width: 0.67 * l,
            wheelbase: l,
            rear_overhang: 0.33 * l,
        }
    }

    /// The four corners of the footprint at pose `(x, y, theta)`, counter
    /// clockwise from the rear right.
    pub fn corners(&self, x: f64, y: f64, theta: f64) -> [(f64, f64); 4] {
        let (s, c) = theta.sin_cos();
        let local = [
            (-self.rear_overhang, -self.width / 2.0),
            (self.length - self.rear_overhang, -self.width / 2.0),
            (self.length - self.rear_overhang, self.width / 2.0),
            (-self.rear_overhang, self.width / 2.0),
        ];
        local.map(|(a, b)| (x + c * a - s * b, y + s * a + c * b))
    }
}

/// The chained coordinates `(x, sec^3(theta) tan(phi) / l, tan(theta), y)`
/// over any dual-number type (for derivatives by automatic
/// differentiation).
///
/// These are the coordinates of the car spec's `lie_form`
/// ([`Feedback::to_new`] of [`KinematicCar`] evaluates them from the
/// spec); they are written out here because a spec evaluates in `f64`
/// only, while this function also runs over dual numbers (the tests
/// differentiate it) and on fixed-size arrays in the planner's inner
/// loop. A test checks that the two agree.
pub fn chained_coordinates<D: DualNum<Primitive = f64>>(l: f64, x: &[D]) -> [D; 4] {
    let sec = x[2].cos().recip();
    [
        x[0].clone(),
        sec.powi(3) * x[3].tan() / l,
        x[2].tan(),
        x[1].clone(),
    ]
}

/// The new input fields in physical coordinates, `X_1 = Y_1 - 3
/// sin^2(phi) sec^2(theta) sin(theta) / l Y_2` and `X_2 = l cos^3(theta)
/// cos^2(phi) Y_2`, with `Y_1, Y_2` the fields (inp_vf_kin_car) for
/// wheelbase `l`: `X_j = sum_i beta_ij Y_i` with the feedback `beta` and
/// the fields `Y_i` of the car's spec.
///
/// For a wheelbase that is not positive and finite every component is NaN
/// ([`KinematicCar::new`] says why).
pub fn new_input_fields(l: f64, x: &[f64]) -> [[f64; 4]; 2] {
    let Ok(car) = KinematicCar::new(l) else {
        return [[f64::NAN; 4]; 2];
    };
    let y = car.spec.field_values(x);
    let mut out = [[0.0; 4]; 2];
    for (j, xj) in out.iter_mut().enumerate() {
        let mut e = [0.0; 2];
        e[j] = 1.0;
        let beta = car.physical_inputs(x, &e);
        for (r, c) in xj.iter_mut().enumerate() {
            *c = (0..2).map(|i| beta[i] * y[i * 4 + r]).sum();
        }
    }
    out
}

/// The wheelbase as the exact rational the spec reads: its shortest
/// decimal (`2.7` is `27/10`), or the binary value itself.
fn wheelbase_value(l: f64) -> lie_core::Rational {
    use lie_core::Rational;
    lie_core::SpecParameter::parse_value(&l.to_string()).unwrap_or_else(|| {
        // l = m 2^e exactly (l is finite and positive).
        let bits = l.to_bits();
        let (exp, frac) = (((bits >> 52) & 0x7ff) as i32, bits & ((1 << 52) - 1));
        let (m, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), exp - 1075)
        };
        let two = Rational::from_integer(2).pow(e).unwrap_or(Rational::ZERO);
        &Rational::from_integer(m as i64) * &two
    })
}

impl KinematicCar {
    /// The car with wheelbase `l > 0`: its spec with the parameter `l`.
    ///
    /// # Errors
    ///
    /// [`ParameterError::Wheelbase`] for a non-positive or non-finite `l`.
    pub fn new(l: f64) -> Result<KinematicCar, SystemError> {
        if !(l.is_finite() && l > 0.0) {
            return Err(ParameterError::Wheelbase(l).into());
        }
        let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, spec)) = built.iter().find(|(b, _)| *b == l.to_bits()) {
            return Ok(KinematicCar {
                l,
                spec: spec.clone(),
            });
        }
        let spec = Arc::new(built_in(
            SPEC,
            "kinematic-car.toml",
            &[("l".to_string(), wheelbase_value(l))],
        )?);
        if built.len() >= BUILT_MAX {
            built.remove(0);
        }
        built.push((l.to_bits(), spec.clone()));
        Ok(KinematicCar { l, spec })
    }

    /// The wheelbase.
    pub fn wheelbase(&self) -> f64 {
        self.l
    }

    /// The feedback of the spec's `lie_form`.
    fn feedback(&self) -> &dyn Feedback {
        self.spec
            .exact()
            .feedback()
            .expect("the car spec has a lie_form")
    }
}

/// The spec's `lie_form`: the change of coordinates, its inverse and the
/// feedback.
impl Feedback for KinematicCar {
    fn lie_system(&self) -> &LieSystem {
        self.feedback().lie_system()
    }
    fn to_new(&self, x: &[f64]) -> Result<Vec<f64>, SystemError> {
        self.feedback().to_new(x)
    }
    fn from_new(&self, z: &[f64]) -> Result<Vec<f64>, SystemError> {
        self.feedback().from_new(z)
    }
    fn physical_inputs(&self, x: &[f64], b: &[f64]) -> Vec<f64> {
        self.feedback().physical_inputs(x, b)
    }
    fn domain(&self) -> &Domain {
        self.feedback().domain()
    }
}

impl ControlSystem for KinematicCar {
    fn name(&self) -> &str {
        self.spec.name()
    }
    fn state_names(&self) -> &[&str] {
        self.spec.state_names()
    }
    fn input_names(&self) -> &[&str] {
        self.spec.input_names()
    }
    fn domain(&self) -> &Domain {
        self.spec.domain()
    }
    /// The fields of the spec written out (the direct integrator's hot
    /// path; a property test checks it against the spec's fields).
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        self.spec.domain().check(x)?;
        let (th, ph) = (x[2], x[3]);
        dx[0] = u[0];
        dx[1] = u[0] * th.tan();
        dx[2] = u[0] * ph.tan() / th.cos() / self.l;
        dx[3] = u[1];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::Feedback(self)
    }
    fn footprint(&self) -> Option<CarGeometry> {
        Some(CarGeometry::for_wheelbase(self.l))
    }
}
