//! The unicycle on `SE(2)`, solved by Wei–Norman.

use std::sync::{LazyLock, OnceLock};

use num_dual::DualNum;

use lie_core::catalogue;
use lie_homogeneous::Action;
use lie_reduction::{ClosedFormWeiNorman, ExpPoly, ReductionError};

use super::{SpecSystem, built_in};
use crate::domain::Domain;
use crate::error::{NoExact, SystemError};
use crate::state::wrap_angle;
use crate::system::{ClosedForm, ClosedFormSteering, ControlSystem, Exact, RhsError};
use crate::{ControlSegment, Controls, Input};

/// The spec of the built-in `unicycle` (`examples/systems/unicycle.toml`).
pub(crate) const SPEC: &str = include_str!("../../../examples/systems/unicycle.toml");

static SYSTEM: LazyLock<SpecSystem> = LazyLock::new(|| {
    built_in(SPEC, "unicycle.toml", &[]).expect("the built-in unicycle spec is valid")
});

/// The unicycle.
///
/// `x' = v cos(theta), y' = v sin(theta), theta' = omega` is the Lie system
/// `x' = omega X_1 + v X_2` of `se(2)` (catalogue `se2`: `[a1,a2] = a3,
/// [a1,a3] = -a2`) acting on itself, with the fundamental fields
/// `X_1 = d_theta`, `X_2 = cos(theta) d_x + sin(theta) d_y`,
/// `X_3 = -sin(theta) d_x + cos(theta) d_y` of [`UnicycleAction`].
///
/// The Wei–Norman factorisation `g = exp(-v1 a1) exp(-v2 a2) exp(-v3 a3)`
/// (eq_met_WN) gives, in closed form ([`ClosedFormWeiNorman`]),
/// `v1' = b1, v2' = b2 cos(v1) - b3 sin(v1), v3' = b2 sin(v1) + b3 cos(v1)`:
/// triangular, so it is integrated by quadratures
/// ([`ClosedFormWeiNorman::solve_by_quadratures`]). For a constant turn rate
/// `omega` on a segment, `v1` is affine in time and the quadratures are
/// exponential polynomials: the exact solution holds for a constant
/// `omega` and any polynomial speed `v` on each segment. The state is then
/// `x(t) = Phi(g(t), x0)`:
/// `(x0 + v2 cos(theta0) - v3 sin(theta0), y0 + v2 sin(theta0) + v3 cos(theta0),
/// theta0 + v1)`. The angle is wrapped to `(-pi, pi]` on output.
///
/// Steering ([`Unicycle::steer`]) has a closed form too: turn towards the goal, drive
/// straight, turn to the goal's heading (`exp(-alpha a1) exp(-d a2)
/// exp(-beta a1)` in the group), forwards or backwards, whichever turns
/// less.
///
/// # Examples
///
/// ```
/// use lie_systems::{Controls, Method, SimOptions, Unicycle, simulate};
///
/// let u = Controls::constant(&[(std::f64::consts::PI, vec![1.0, 1.0])]).unwrap();
/// let t = simulate(&Unicycle, &[0.0, 0.0, 0.0], &u, &SimOptions::new(Method::Exact)).unwrap();
/// // Half a circle of radius 1: ends at (0, 2), heading pi.
/// let x = t.final_state();
/// assert!(x[0].abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Unicycle;

/// The left action of `SE(2)` on the unicycle's states, in coordinates of
/// the second kind `g = exp(w1 a1) exp(w2 a2) exp(w3 a3)`: the flows of the
/// fields `X_3`, `X_2`, `X_1` for times `-w3, -w2, -w1`, in that order.
#[derive(Clone, Copy, Debug, Default)]
pub struct UnicycleAction;

impl Action for UnicycleAction {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        3
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let (c, s) = (x[2].clone().cos(), x[2].clone().sin());
        // Flow of X_3 for -w3, then of X_2 for -w2 (theta is unchanged by
        // both), then of X_1 for -w1.
        let px = x[0].clone() + g[2].clone() * s.clone() - g[1].clone() * c.clone();
        let py = x[1].clone() - g[2].clone() * c - g[1].clone() * s;
        vec![px, py, x[2].clone() - g[0].clone()]
    }
}

/// The Wei–Norman system of the unicycle, derived once.
fn wei_norman() -> Result<&'static ClosedFormWeiNorman, SystemError> {
    static WN: OnceLock<Result<ClosedFormWeiNorman, ReductionError>> = OnceLock::new();
    WN.get_or_init(|| {
        ClosedFormWeiNorman::builder(&catalogue::se2())
            .inputs(&[0, 1])
            .build()
    })
    .as_ref()
    .map_err(|e| SystemError::Reduction(e.clone()))
}

/// `(omega, v(t))` of one segment as exponential polynomials, or why not.
fn segment_inputs(j: usize, s: &ControlSegment) -> Result<[ExpPoly; 3], SystemError> {
    let poly = |k: usize| match &s.inputs()[k] {
        Input::Poly(p) => Ok(p.coeffs()),
        Input::Fourier { .. } => Err(SystemError::from(NoExact::Fourier {
            segment: j + 1,
            input: k + 1,
        })),
    };
    let (speed, turn) = (poly(0)?, poly(1)?);
    if turn.iter().skip(1).any(|&c| c != 0.0) {
        return Err(NoExact::TurnRate { segment: j + 1 }.into());
    }
    Ok([
        ExpPoly::constant(turn.first().copied().unwrap_or(0.0)),
        ExpPoly::polynomial(speed),
        ExpPoly::zero(),
    ])
}

/// `Phi(g, x)` for `g = exp(-v1 a1) exp(-v2 a2) exp(-v3 a3)`.
fn act(v: &[f64; 3], x: &[f64]) -> [f64; 3] {
    let out = UnicycleAction.act(&[-v[0], -v[1], -v[2]], x);
    [out[0], out[1], out[2]]
}

impl Unicycle {
    /// Closed-form steering of the unicycle from `x0` to `x1`: a turn in place,
    /// a straight segment and a turn in place (piecewise-constant inputs), each
    /// primitive at `|input| = bound` if a bound is given (at unit duration
    /// otherwise). Of the forward and the backward manoeuvre the one with the
    /// smaller total turn is taken. Zero-length primitives are left out.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] for non-finite states,
    /// [`ParameterError::InputBound`](crate::ParameterError::InputBound) for
    /// a bound that is not positive and finite, [`SystemError::Dimension`] for wrong lengths.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_systems::{Controls, Method, SimOptions, Unicycle, simulate};
    ///
    /// let u = Unicycle::steer(&[0.0, 0.0, 0.0], &[1.0, 2.0, -0.5], Some(0.5)).unwrap();
    /// let t = simulate(&Unicycle, &[0.0, 0.0, 0.0], &u, &SimOptions::new(Method::Exact)).unwrap();
    /// let x = t.final_state();
    /// assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14 && (x[2] + 0.5).abs() < 1e-14);
    /// ```
    pub fn steer(x0: &[f64], x1: &[f64], bound: Option<f64>) -> Result<Controls, SystemError> {
        crate::steering::check_points(3, x0, x1)?;
        crate::steering::check_bound(bound)?;
        let (dx, dy) = (x1[0] - x0[0], x1[1] - x0[1]);
        let d = dx.hypot(dy);
        // (turn, drive, turn): forwards along the chord or backwards.
        let plan = if d == 0.0 {
            [wrap_angle(x1[2] - x0[2]), 0.0, 0.0]
        } else {
            let heading = dy.atan2(dx);
            let fwd = [wrap_angle(heading - x0[2]), d, wrap_angle(x1[2] - heading)];
            let back = [
                wrap_angle(heading + std::f64::consts::PI - x0[2]),
                -d,
                wrap_angle(x1[2] - heading - std::f64::consts::PI),
            ];
            if back[0].abs() + back[2].abs() < fwd[0].abs() + fwd[2].abs() {
                back
            } else {
                fwd
            }
        };
        let mut pieces = Vec::new();
        for (k, &amount) in plan.iter().enumerate() {
            if amount == 0.0 {
                continue;
            }
            let duration = bound.map_or(1.0, |b| amount.abs() / b);
            let rate = amount / duration;
            // Inputs (v, omega): the middle primitive drives, the others turn.
            let u = if k == 1 {
                vec![rate, 0.0]
            } else {
                vec![0.0, rate]
            };
            pieces.push((duration, u));
        }
        if pieces.is_empty() {
            pieces.push((1.0, vec![0.0, 0.0]));
        }
        Ok(Controls::constant(&pieces)?)
    }
}

impl ControlSystem for Unicycle {
    fn name(&self) -> &str {
        SYSTEM.name()
    }
    fn state_names(&self) -> &[&str] {
        SYSTEM.state_names()
    }
    fn input_names(&self) -> &[&str] {
        SYSTEM.input_names()
    }
    fn domain(&self) -> &Domain {
        SYSTEM.domain()
    }
    /// The fields of the spec written out (the direct integrator's hot
    /// path; a property test checks it against the spec's fields).
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0] * x[2].cos();
        dx[1] = u[0] * x[2].sin();
        dx[2] = u[1];
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::ClosedForm(self)
    }
}

impl ClosedForm for Unicycle {
    fn steering(&self) -> Option<ClosedFormSteering> {
        Some(Unicycle::steer)
    }
    fn states(
        &self,
        x0: &[f64],
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        controls.check_arity(2)?;
        let wn = wei_norman()?;
        let mut out = Vec::with_capacity(times.len());
        let mut x = x0.to_vec();
        let mut start = 0.0;
        let mut ti = 0;
        let n = controls.segments().len();
        for (j, seg) in controls.segments().iter().enumerate() {
            let b = segment_inputs(j, seg)?;
            let v = wn
                .solve_by_quadratures(&[0.0; 3], &b, seg.duration())
                .map_err(|source| SystemError::InSegment {
                    segment: j + 1,
                    source,
                })?;
            let at = |t: f64| [v[0].eval(t), v[1].eval(t), v[2].eval(t)];
            let end = start + seg.duration();
            while ti < times.len() && (times[ti] <= end || j + 1 == n) {
                let local = (times[ti] - start).clamp(0.0, seg.duration());
                out.push(act(&at(local), &x).to_vec());
                ti += 1;
            }
            x = act(&at(seg.duration()), &x).to_vec();
            start = end;
        }
        Ok(out)
    }
}
