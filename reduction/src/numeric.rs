//! Numeric integration of Wei–Norman systems, with re-centring at chart
//! singularities.

use lie_ode::{self as ode, Control, OdeError, Options};

use crate::error::ReductionError;
use crate::wei_norman::NumericWeiNorman;

/// Options of [`integrate_numeric`].
#[derive(Clone, Debug)]
pub struct NumericOptions {
    /// The ODE tolerances and limits.
    pub ode: Options,
    /// Re-centre at chart singularities instead of failing.
    pub recentre: bool,
    /// Re-centre when `|det M(v)|` falls below this.
    pub det_threshold: f64,
    /// Re-centre when `max |v_i|` exceeds this.
    pub max_norm: f64,
    /// At most this many pieces.
    pub max_pieces: usize,
}

impl Default for NumericOptions {
    fn default() -> Self {
        NumericOptions {
            ode: Options::default(),
            recentre: true,
            det_threshold: 0.05,
            max_norm: 1e3,
            max_pieces: 10_000,
        }
    }
}

/// One chart piece: on `[t0, t1]`, `g(t) = g(v(t)) g(t0)` with
/// `v(t0) = 0`; `v` is the value at `t1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// `v(t1)`.
    pub v: Vec<f64>,
}

/// The numeric solution: `g(T) = g(v_m) ... g(v_1)` for the pieces in
/// order.
#[derive(Clone, Debug)]
pub struct NumericSolution {
    pieces: Vec<Piece>,
    evaluations: usize,
}

impl NumericSolution {
    /// The pieces, in time order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// How many times the factorisation was re-centred.
    pub fn recentrings(&self) -> usize {
        self.pieces.len() - 1
    }

    /// Right-hand side evaluations used.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
}

/// Integrates `v' = M(v)^-1 b(t)` on `[0, t_end]` from `v = 0`, where
/// `controls(t)` gives all `n` coefficients `b_a(t)`.
///
/// For any algebra, `v' = M(v)^-1 b(t)` is integrated by the adaptive
/// Dormand–Prince 8(5,3) method of [`lie_ode`]. Coordinates of the
/// second kind need not be global (for `so3` and `sl2` the factorisation
/// breaks down where `det M(v) = 0`, at finite `v` or after a finite-time
/// escape). After every accepted step `|det M(v)|` and `|v|` are watched;
/// when the chart degrades (`|det M| < det_threshold`, `|v| > max_norm`,
/// or the integrator cannot proceed), the factorisation is *re-centred*:
/// since the equation is right-invariant, `g(t) = k(t) g(t_c)` with `k`
/// the solution from the identity at `t_c`, so integration restarts from
/// `v = 0` and the solution is kept as the product of pieces
/// `g(t) = g(v_m) ... g(v_1)`. With re-centring off, the approach to the
/// singularity is an error naming the time.
///
/// # Examples
///
/// ```
/// use lie_reduction::{NumericOptions, NumericWeiNorman, integrate_numeric};
/// use lie_core::catalogue;
///
/// let wn = NumericWeiNorman::builder(&catalogue::rigid_body()).build().unwrap();
/// let sol = integrate_numeric(&wn, |_t| vec![1.0, 1.0, 0.0, 0.0], 1.0, &NumericOptions::default()).unwrap();
/// let v = &sol.pieces()[0].v;
/// assert!((v[3] - 0.5).abs() < 1e-10);
/// ```
///
/// # Errors
///
/// [`ReductionError::ChartSingularity`] naming the time when the chart
/// degrades and re-centring is off (or did not help),
/// [`ReductionError::Controls`] for non-finite or wrongly sized controls,
/// [`ReductionError::TooManyRecentrings`] past
/// [`NumericOptions::max_pieces`], [`ReductionError::Ode`] for other
/// integrator failures.
pub fn integrate_numeric(
    wn: &NumericWeiNorman,
    controls: impl Fn(f64) -> Vec<f64>,
    t_end: f64,
    opts: &NumericOptions,
) -> Result<NumericSolution, ReductionError> {
    let n = wn.dim();
    if !(t_end.is_finite() && t_end >= 0.0) {
        return Err(ReductionError::Controls {
            segment: 0,
            detail: format!("the final time {t_end} is not finite and non-negative"),
        });
    }
    let mut pieces = Vec::new();
    let mut evaluations = 0;
    let mut t0 = 0.0;
    while t0 < t_end {
        if pieces.len() >= opts.max_pieces {
            return Err(ReductionError::TooManyRecentrings {
                max_pieces: opts.max_pieces,
                t_end,
            });
        }
        let mut last = (t0, vec![0.0; n]);
        let mut prev = (t0, vec![0.0; n], wn.det(&vec![0.0; n]));
        let mut degraded: Option<f64> = None;
        // Set when det M changed sign within the last step: the step jumped
        // over a singularity, so the piece ends at the step before.
        let mut crossed: Option<(f64, Vec<f64>)> = None;
        let rhs = |t: f64, v: &[f64], dv: &mut [f64]| -> Result<(), String> {
            let b = controls(t);
            if b.len() != n {
                return Err(format!(
                    "controls gave {} values, the algebra has dimension {n}",
                    b.len()
                ));
            }
            if let Some(x) = b.iter().find(|x| !x.is_finite()) {
                return Err(format!("non-finite control value {x}"));
            }
            match wn.rhs(v, &b) {
                Some(x) if x.iter().all(|y| y.is_finite()) => {
                    dv.copy_from_slice(&x);
                    Ok(())
                }
                _ => Err("M(v) is singular".into()),
            }
        };
        let hook = |t: f64, v: &[f64]| {
            last = (t, v.to_vec());
            let det = wn.det(v);
            let big = v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            if det.signum() != prev.2.signum() {
                degraded = Some(det);
                crossed = Some((prev.0, prev.1.clone()));
                return Control::Stop;
            }
            prev = (t, v.to_vec(), det);
            if det.abs() < opts.det_threshold || big > opts.max_norm {
                degraded = Some(det);
                Control::Stop
            } else {
                Control::Continue
            }
        };
        let result = ode::integrate_with(rhs, t0, &vec![0.0; n], t_end, &opts.ode, hook);
        match result {
            Ok(sol) => {
                evaluations += sol.evaluations;
                let (t1, v1) = match &crossed {
                    Some((tp, vp)) => (*tp, vp.clone()),
                    None => (sol.t, sol.y.clone()),
                };
                if crossed.is_some() || (sol.stopped && sol.t < t_end) {
                    let det = degraded.unwrap_or(0.0);
                    if !opts.recentre || t1 <= t0 {
                        return Err(ReductionError::ChartSingularity { t: sol.t, det });
                    }
                }
                pieces.push(Piece { t0, t1, v: v1 });
                t0 = t1;
            }
            Err(e) => {
                let (t_fail, message) = match &e {
                    OdeError::Rhs { t, message } => (*t, message.clone()),
                    OdeError::StepSizeUnderflow { t, .. } => (*t, e.to_string()),
                    OdeError::NonFiniteDerivative { t, .. } => (*t, e.to_string()),
                    other => return Err(ReductionError::Ode(other.clone())),
                };
                if message.starts_with("controls gave") || message.starts_with("non-finite control")
                {
                    return Err(ReductionError::Controls {
                        segment: 0,
                        detail: format!("at t = {t_fail}: {message}"),
                    });
                }
                let (tl, vl) = last.clone();
                if !opts.recentre || tl <= t0 {
                    return Err(ReductionError::ChartSingularity {
                        t: t_fail,
                        det: wn.det(&vl),
                    });
                }
                pieces.push(Piece { t0, t1: tl, v: vl });
                t0 = tl;
            }
        }
    }
    if pieces.is_empty() {
        pieces.push(Piece {
            t0: 0.0,
            t1: 0.0,
            v: vec![0.0; n],
        });
    }
    Ok(NumericSolution {
        pieces,
        evaluations,
    })
}
