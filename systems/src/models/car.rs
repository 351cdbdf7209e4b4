//! The front-wheel driven kinematic car (Section 4.2 of the paper).

use std::f64::consts::FRAC_PI_2;
use std::sync::LazyLock;

use num_dual::DualNum;

use super::Chained;
use crate::domain::Domain;
use crate::error::{ParameterError, SystemError};
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, Feedback, RhsError};

/// `|theta| < pi/2`, `|phi| < pi/2`, described as `text`.
fn car_domain(text: &str) -> Domain {
    Domain::new(text)
        .interval(2, "theta", -FRAC_PI_2, FRAC_PI_2, Some("pi/2"))
        .interval(3, "phi", -FRAC_PI_2, FRAC_PI_2, Some("pi/2"))
}

static DOMAIN: LazyLock<Domain> =
    LazyLock::new(|| car_domain("R^2 x (-pi/2, pi/2) x (-pi/2, pi/2)"));

static FEEDBACK_DOMAIN: LazyLock<Domain> =
    LazyLock::new(|| car_domain("|theta| < pi/2, |phi| < pi/2 (onto R^4)"));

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
    chained: Chained,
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
/// wheelbase `l`.
pub fn new_input_fields(l: f64, x: &[f64]) -> [[f64; 4]; 2] {
    let (th, ph) = (x[2], x[3]);
    let y1 = [1.0, th.tan(), ph.tan() / th.cos() / l, 0.0];
    let k = -3.0 * ph.sin().powi(2) * th.sin() / th.cos().powi(2) / l;
    let x1 = [y1[0], y1[1], y1[2], k];
    let x2 = [0.0, 0.0, 0.0, l * th.cos().powi(3) * ph.cos().powi(2)];
    [x1, x2]
}

impl KinematicCar {
    /// The car with wheelbase `l > 0`.
    ///
    /// # Errors
    ///
    /// [`ParameterError::Wheelbase`] for a non-positive or non-finite `l`.
    pub fn new(l: f64) -> Result<KinematicCar, SystemError> {
        if !(l.is_finite() && l > 0.0) {
            return Err(ParameterError::Wheelbase(l).into());
        }
        Ok(KinematicCar {
            l,
            chained: Chained::new(4)?,
        })
    }

    /// The wheelbase.
    pub fn wheelbase(&self) -> f64 {
        self.l
    }
}

impl Feedback for KinematicCar {
    fn lie_system(&self) -> &LieSystem {
        self.chained.lie_system()
    }
    fn to_new(&self, x: &[f64]) -> Result<Vec<f64>, SystemError> {
        FEEDBACK_DOMAIN.check(x).map_err(|v| SystemError::Domain {
            what: "state".into(),
            state: x.to_vec(),
            constraint: v.to_string(),
        })?;
        Ok(chained_coordinates(self.l, x).to_vec())
    }
    fn from_new(&self, z: &[f64]) -> Result<Vec<f64>, SystemError> {
        // In closed form: never fails.
        let theta = z[2].atan();
        let phi = (self.l * z[1] / (1.0 + z[2] * z[2]).powf(1.5)).atan();
        Ok(vec![z[0], z[3], theta, phi])
    }
    fn physical_inputs(&self, x: &[f64], b: &[f64]) -> Vec<f64> {
        let (th, ph) = (x[2], x[3]);
        let c2 = -3.0 * ph.sin().powi(2) * th.sin() / th.cos().powi(2) / self.l * b[0]
            + self.l * th.cos().powi(3) * ph.cos().powi(2) * b[1];
        vec![b[0], c2]
    }
    fn domain(&self) -> &Domain {
        &FEEDBACK_DOMAIN
    }
}

impl ControlSystem for KinematicCar {
    fn name(&self) -> &str {
        "kinematic-car"
    }
    fn state_names(&self) -> &[&str] {
        &["x", "y", "theta", "phi"]
    }
    fn input_names(&self) -> &[&str] {
        &["c1", "c2"]
    }
    fn domain(&self) -> &Domain {
        &DOMAIN
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        DOMAIN.check(x)?;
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
