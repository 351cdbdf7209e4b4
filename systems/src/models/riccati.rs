//! The Riccati equation `x' = b0 + b1 x + b2 x^2` as a control system on
//! the affine chart of the projective line (the mathematics is in
//! [`crate::riccati`]).

use std::sync::LazyLock;

use nalgebra::Matrix2;

use lie_ode::Options;

use crate::domain::Domain;
use crate::error::{NoExact, SystemError};
use crate::riccati::{
    Coefficients, Mobius, ProjectivePath, ProjectivePoint, check_times, exp_trace_free, generator,
    integrate_projective,
};
use crate::system::{ClosedForm, ControlSystem, Exact, RhsError};
use crate::{Controls, Input};

/// The Riccati equation `x' = b0 + b1 x + b2 x^2` as a control system with
/// state `x` and inputs `b0, b1, b2` (the mathematics is in [`crate::riccati`]).
///
/// - [`ControlSystem`]: `simulate(&Riccati, ..)` works with
///   `Method::Exact` (piecewise-constant inputs; Möbius maps, through
///   poles) and `Method::Direct` (the affine chart; fails at a pole with
///   [`SystemError::LeftDomain`]);
/// - [`Riccati::exact_projective`], [`Riccati::exact_group`]: the exact
///   solution as points and as the group elements `g(t)`;
/// - [`Riccati::direct_projective`]: DOP853 in homogeneous coordinates.
#[derive(Clone, Copy, Debug, Default)]
pub struct Riccati;

fn constant_value(u: &Input) -> Option<f64> {
    match u {
        Input::Poly(p) => match p.coeffs() {
            [c0, rest @ ..] if rest.iter().all(|v| *v == 0.0) => Some(*c0),
            _ => None,
        },
        Input::Fourier { c0, terms } if terms.iter().all(|t| t.1 == 0.0 && t.2 == 0.0) => Some(*c0),
        _ => None,
    }
}

pub(crate) fn constant_segments(controls: &Controls) -> Result<Vec<(f64, [f64; 3])>, SystemError> {
    controls.check_arity(3)?;
    controls
        .segments()
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let mut b = [0.0; 3];
            for (k, u) in s.inputs().iter().enumerate() {
                b[k] = constant_value(u).ok_or(NoExact::NotConstant {
                    segment: j + 1,
                    input: k,
                })?;
            }
            Ok((s.duration(), b))
        })
        .collect()
}

/// The segment of `t` and the local time (left-continuous at breakpoints;
/// before 0 and after the end, the first and last segments are extended).
pub(crate) fn locate_constant(segs: &[(f64, [f64; 3])], t: f64) -> (usize, f64) {
    let mut start = 0.0;
    for (j, &(d, _)) in segs.iter().enumerate() {
        if t <= start + d || j + 1 == segs.len() {
            return (j, if j == 0 { t } else { t - start });
        }
        start += d;
    }
    (0, t)
}

/// `exp(s A) u` normalised, in one step: for `delta s^2 >= 1` with
/// `delta > 0` through the spectral projectors `P± = (I ± A/w) / 2`
/// (`w = sqrt(delta)`, `A` trace-free): `exp(s A) = e^(w s) P+ + e^(-w s) P-`,
/// so, up to the positive factor `2 e^(w |s|)`,
/// `exp(s A) u ∝ (I + σ A / w) u + e^(-2 w |s|) (I - σ A / w) u` with
/// `σ = sign s`. Both terms are computed directly (no `1 - tanh(w s)`,
/// which cancels), and nothing can overflow; otherwise the entries of
/// [`exp_trace_free`] are bounded by `1 + |A s|`.
fn propagate(b: [f64; 3], s: f64, x: ProjectivePoint) -> ProjectivePoint {
    let a = generator(b);
    let delta = a[(0, 0)] * a[(0, 0)] + a[(0, 1)] * a[(1, 0)];
    let v = x.vector();
    let mut w = if delta > 0.0 && delta * s * s >= 1.0 {
        // A = [[a, b], [c, -a]], w^2 = a^2 + b c. The diagonal entries
        // 1 ± a/w of I ± A/w cancel when |a| ≈ w; there they are computed
        // as b c / (w (w ∓ a)) instead (w^2 - a^2 = b c).
        let r = delta.sqrt();
        let (aa, bb, cc) = (a[(0, 0)], a[(0, 1)], a[(1, 0)]);
        let bc = bb * cc;
        let plus = if aa >= 0.0 {
            1.0 + aa / r
        } else {
            bc / (r * (r - aa))
        };
        let minus = if aa <= 0.0 {
            1.0 - aa / r
        } else {
            bc / (r * (r + aa))
        };
        let sg = s.signum();
        // I + sg A / w and I - sg A / w.
        let (d1, d2) = if sg > 0.0 {
            (plus, minus)
        } else {
            (minus, plus)
        };
        let main = Matrix2::new(d1, sg * bb / r, sg * cc / r, d2);
        let rest = Matrix2::new(d2, -sg * bb / r, -sg * cc / r, d1);
        let small = (-2.0 * r * s.abs()).exp();
        main * v + (rest * v) * small
    } else {
        exp_trace_free(&a, s) * v
    };
    w /= w.norm();
    ProjectivePoint { p: w[0], q: w[1] }
}

impl Riccati {
    /// The system.
    pub fn new() -> Riccati {
        Riccati
    }

    /// The exact solution from `x0` (any point, `∞` included) at `times`,
    /// for piecewise-constant controls: the Möbius maps `exp(s A)` of each
    /// segment applied to homogeneous coordinates (the mathematics is in [`crate::riccati`]).
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] for invalid controls or not three inputs,
    /// [`SystemError::NoExact`] for inputs that are not constant on a
    /// segment.
    pub fn exact_projective(
        &self,
        x0: ProjectivePoint,
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<ProjectivePoint>, SystemError> {
        let segs = constant_segments(controls)?;
        check_times(0.0, times)?;
        // The point at the start of every segment, then each time from the
        // start of its segment.
        let mut starts = Vec::with_capacity(segs.len());
        let mut x = x0;
        for &(d, b) in &segs {
            starts.push(x);
            x = propagate(b, d, x);
        }
        Ok(times
            .iter()
            .map(|&t| {
                let (j, local) = locate_constant(&segs, t);
                propagate(segs[j].1, local, starts[j])
            })
            .collect())
    }

    /// The exact group elements `g(t)` of (eqingr) at `times` (from
    /// `g(0) = I`), as Möbius maps, for piecewise-constant controls. The
    /// entries overflow when `g(t)` does (`|g| ≈ e^709`).
    ///
    /// # Errors
    ///
    /// As [`Riccati::exact_projective`].
    pub fn exact_group(
        &self,
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Mobius>, SystemError> {
        let segs = constant_segments(controls)?;
        check_times(0.0, times)?;
        let mut starts = Vec::with_capacity(segs.len());
        let mut g = Matrix2::identity();
        for &(d, b) in &segs {
            starts.push(g);
            g = exp_trace_free(&generator(b), d) * g;
        }
        times
            .iter()
            .map(|&t| {
                let (j, local) = locate_constant(&segs, t);
                Mobius::new(exp_trace_free(&generator(segs[j].1), local) * starts[j])
            })
            .collect()
    }

    /// Direct DOP853 integration in homogeneous coordinates over the
    /// controls' time span `[0, T]`, from `x0` (see
    /// [`integrate_projective`]).
    ///
    /// # Errors
    ///
    /// As [`Coefficients::controls`] and [`integrate_projective`].
    pub fn direct_projective(
        &self,
        x0: ProjectivePoint,
        controls: &Controls,
        opts: &Options,
    ) -> Result<ProjectivePath, SystemError> {
        let b = Coefficients::controls(controls)?;
        integrate_projective(&b, 0.0, x0, controls.total_time(), opts)
    }
}

const POLE_HINT: &str = "x stays finite in the affine chart; the solution has a pole (x = inf) here: Method::Exact and riccati::integrate_projective pass through it in homogeneous coordinates";

static DOMAIN: LazyLock<Domain> = LazyLock::new(|| {
    Domain::new("the projective line R ∪ {inf}; the state x is its affine chart x = p/q (finite for the direct method; the exact method passes through x = inf)")
        .finite(0, "x", POLE_HINT)
});

impl ControlSystem for Riccati {
    fn name(&self) -> &str {
        "riccati"
    }
    fn state_names(&self) -> &[&str] {
        &["x"]
    }
    fn input_names(&self) -> &[&str] {
        &["b0", "b1", "b2"]
    }
    fn domain(&self) -> &Domain {
        &DOMAIN
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        if let Some(k) = u.iter().position(|v| !v.is_finite()) {
            return Err(RhsError::Input {
                name: self.input_names()[k].into(),
                value: u[k],
            });
        }
        DOMAIN.check(x)?;
        dx[0] = u[0] + u[1] * x[0] + u[2] * x[0] * x[0];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::ClosedForm(self)
    }
}

impl ClosedForm for Riccati {
    fn states(
        &self,
        x0: &[f64],
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        let start = ProjectivePoint::affine(x0.first().copied().unwrap_or(f64::NAN))?;
        Ok(self
            .exact_projective(start, controls, times)?
            .iter()
            .map(|p| vec![p.x()])
            .collect())
    }
}
