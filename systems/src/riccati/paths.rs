//! Particular solutions and direct integration in homogeneous coordinates.

use lie_ode::{self as ode, Options};

use super::action::generator;
use super::coefficients::Coefficients;
use super::points::ProjectivePoint;
use crate::error::SystemError;

/// A curve `t -> x(t)` on the projective line known at any time of its
/// interval: a particular solution for the reductions.
///
/// Implemented by [`ProjectivePath`] (a DOP853 solution) and by every
/// closure `Fn(f64) -> Result<ProjectivePoint, SystemError>` (e.g.
/// `|t| ProjectivePoint::new(t.sin(), t.cos())` for `tan t`). The
/// representatives may change sign (an affine closure jumps from
/// `(+1, 0)` to `(-1, 0)` through a pole); the reductions align them.
pub trait ParticularSolution {
    /// The point at time `t`.
    ///
    /// # Errors
    ///
    /// Any error of the curve (e.g. `t` outside its interval).
    fn point(&self, t: f64) -> Result<ProjectivePoint, SystemError>;
}

impl<F: Fn(f64) -> Result<ProjectivePoint, SystemError>> ParticularSolution for F {
    fn point(&self, t: f64) -> Result<ProjectivePoint, SystemError> {
        self(t)
    }
}

#[derive(Clone, Debug)]
struct PathPiece {
    a: f64,
    b: f64,
    sol: ode::Solution,
}

/// A solution of `(p, q)' = A(t) (p, q)` by DOP853 with dense output
/// ([`integrate_projective`]), piece by piece between breakpoints of the
/// coefficients (each piece restarted from the unit representative).
///
/// `(p, q)' = A(t) (p, q)` is linear, so its solutions pass through the
/// poles `x = ∞` of the affine chart; DOP853 integrates it piece by piece.
#[derive(Clone, Debug)]
pub struct ProjectivePath {
    pieces: Vec<PathPiece>,
    t0: f64,
    x0: ProjectivePoint,
}

impl ProjectivePath {
    /// The initial time.
    pub fn t_start(&self) -> f64 {
        self.t0
    }

    /// The final time.
    pub fn t_end(&self) -> f64 {
        self.pieces.last().map_or(self.t0, |p| p.b)
    }

    /// The point at time `t` (7th-order dense output of DOP853).
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] for `t` outside the interval integrated.
    pub fn point(&self, t: f64) -> Result<ProjectivePoint, SystemError> {
        if t == self.t0 {
            return Ok(self.x0);
        }
        // Sample times computed as `T * i / n` may miss the ends by rounding.
        let (lo, hi) = (self.t0.min(self.t_end()), self.t0.max(self.t_end()));
        let slack = 1e-12 * (1.0 + lo.abs().max(hi.abs()));
        let t = if t < lo && t >= lo - slack {
            lo
        } else if t > hi && t <= hi + slack {
            hi
        } else {
            t
        };
        let piece = self
            .pieces
            .iter()
            .find(|p| t >= p.a.min(p.b) && t <= p.a.max(p.b));
        let out = piece.and_then(|p| p.sol.eval(t));
        match out {
            Some(y) => ProjectivePoint::new(y[0], y[1]),
            None => Err(SystemError::Domain {
                what: "time".into(),
                state: vec![t],
                constraint: format!(
                    "inside the interval [{}, {}] of the integrated path",
                    self.t0.min(self.t_end()),
                    self.t0.max(self.t_end())
                ),
            }),
        }
    }

    /// The points at `times`.
    ///
    /// # Errors
    ///
    /// As [`ProjectivePath::point`].
    pub fn sample(&self, times: &[f64]) -> Result<Vec<ProjectivePoint>, SystemError> {
        times.iter().map(|&t| self.point(t)).collect()
    }

    /// The number of accepted DOP853 steps.
    pub fn steps(&self) -> usize {
        self.pieces.iter().map(|p| p.sol.accepted_steps).sum()
    }
}

impl ParticularSolution for ProjectivePath {
    fn point(&self, t: f64) -> Result<ProjectivePoint, SystemError> {
        ProjectivePath::point(self, t)
    }
}

/// Integrates `(p, q)' = A(t) (p, q)` ([`generator`]) from `x0` at `t0` to
/// `t1` (either direction) with the adaptive DOP853 of [`lie_ode`]
/// (dense output is always kept), split at the breakpoints of `b`. In
/// homogeneous coordinates the Riccati equation is linear and has no
/// finite-time blow-up: poles of `x(t)` are zeros of `q`.
///
/// # Errors
///
/// [`SystemError::Controls`] for non-finite coefficients (naming the input
/// and time) or times outside their span; [`SystemError::Integration`] for
/// invalid options or a failed integration.
pub fn integrate_projective(
    b: &Coefficients<'_>,
    t0: f64,
    x0: ProjectivePoint,
    t1: f64,
    opts: &Options,
) -> Result<ProjectivePath, SystemError> {
    if !(t0.is_finite() && t1.is_finite()) {
        return Err(SystemError::Integration(ode::OdeError::NonFiniteInterval {
            t0,
            t1,
        }));
    }
    let opts = Options {
        dense: true,
        ..opts.clone()
    };
    let mut pieces = Vec::new();
    let mut y = [x0.p, x0.q];
    for piece in b.pieces(t0, t1)? {
        let mut failure: Option<SystemError> = None;
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
            match b.eval_on(piece.segment, t) {
                Ok(c) => {
                    let a = generator(c);
                    dy[0] = a[(0, 0)] * y[0] + a[(0, 1)] * y[1];
                    dy[1] = a[(1, 0)] * y[0] + a[(1, 1)] * y[1];
                    Ok(())
                }
                Err(e) => {
                    let m = e.to_string();
                    failure = Some(e);
                    Err(m)
                }
            }
        };
        let sol = ode::integrate(rhs, piece.a, &y, piece.b, &opts);
        let sol = match (sol, failure) {
            (_, Some(e)) => return Err(e),
            (Ok(s), None) => s,
            (Err(e), None) => return Err(SystemError::Integration(e)),
        };
        let n = sol.y[0].hypot(sol.y[1]);
        y = [sol.y[0] / n, sol.y[1] / n];
        pieces.push(PathPiece {
            a: piece.a,
            b: piece.b,
            sol,
        });
    }
    Ok(ProjectivePath { pieces, t0, x0 })
}
