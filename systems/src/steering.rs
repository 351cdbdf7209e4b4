//! Exact steering of nilpotent Lie systems.

use std::collections::HashMap;
use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use lie_core::{CompiledPolys, Poly, Rational, Var};
use lie_reduction::UPoly;

use crate::error::{ParameterError, SystemError};
use crate::lie_system::LieSystem;
use crate::rng::SeededRng;
use crate::state::{max_abs, state_difference, state_distance, wrap_angle};
use crate::svd::bounded_svd;
use crate::system::{ClosedFormSteering, ControlSystem, Exact};
use crate::{ControlSegment, Controls, Input, InputKind};

/// A solution is accepted when its endpoint error is below `tol` times this
/// (the rounding floor of evaluating high-degree endpoint maps).
const ACCEPT_FACTOR: f64 = 1e3;

/// Coefficient size (relative to the displacement) above which more starts
/// are tried in search of better-conditioned controls.
const SMALL_FACTOR: f64 = 25.0;

/// The multiple of the first-order rounding floor of time scaling
/// ([`LieSystemSteerer::steer`]) accepted on top of the tolerance.
const SCALING_SAFETY: f64 = 16.0;

/// How many starts may be spent looking for smaller controls.
const SMALL_RESTARTS: usize = 8;

/// Options of [`steer`], [`Steerer::steer`] and [`LieSystemSteerer::steer`].
#[derive(Clone, Debug)]
pub struct SteerOptions {
    /// A bound on `|b_k(t)|` for every input (met by time scaling).
    pub bound: Option<f64>,
    /// Newton iterations per start.
    pub max_iterations: usize,
    /// Starts (the first from the straight-line guess, then deterministic
    /// pseudo-random ones).
    pub restarts: usize,
    /// Stop when the largest endpoint error is below `tol * (1 + |x1|)`.
    pub tol: f64,
}

impl Default for SteerOptions {
    fn default() -> Self {
        SteerOptions {
            bound: None,
            max_iterations: 60,
            restarts: 24,
            tol: 1e-13,
        }
    }
}

/// The result of steering.
#[derive(Clone, Debug)]
pub struct SteerResult {
    /// The controls (one polynomial segment, or a time-scaled one).
    pub controls: Controls,
    /// The exact endpoint of the controls from `x0`.
    pub final_state: Vec<f64>,
    /// The max-norm distance of `final_state` to the goal (angles modulo
    /// `2 pi`).
    pub error: f64,
    /// Newton iterations used (over all starts).
    pub iterations: usize,
}

/// Checks the sizes and finiteness of a start and a goal.
pub(crate) fn check_points(n: usize, x0: &[f64], x1: &[f64]) -> Result<(), SystemError> {
    for (what, x) in [("start", x0), ("goal", x1)] {
        if x.len() != n {
            return Err(SystemError::Dimension {
                what: what.into(),
                expected: n,
                found: x.len(),
            });
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SystemError::Domain {
                what: what.into(),
                state: x.to_vec(),
                constraint: "every coordinate must be finite".into(),
            });
        }
    }
    Ok(())
}

/// [`check_points`] for `system`, then that the start and the goal lie in
/// its domain.
pub(crate) fn check_endpoints(
    system: &dyn ControlSystem,
    x0: &[f64],
    x1: &[f64],
) -> Result<(), SystemError> {
    check_points(system.state_names().len(), x0, x1)?;
    let domain = system.domain();
    for (what, x) in [("start", x0), ("goal", x1)] {
        domain.check(x).map_err(|v| SystemError::Domain {
            what: what.into(),
            state: x.to_vec(),
            constraint: v.to_string(),
        })?;
    }
    Ok(())
}

/// Checks that an input bound, if given, is positive and finite.
pub(crate) fn check_bound(bound: Option<f64>) -> Result<(), SystemError> {
    match bound {
        Some(b) if !(b.is_finite() && b > 0.0) => Err(ParameterError::InputBound(b).into()),
        _ => Ok(()),
    }
}

/// An exact steering method for one Lie system.
///
/// To go from `x0` to `x1`, the controls are polynomials of degree `d` in
/// time on one segment, `b_k(s) = sum_j c_(k,j) s^j`, `s in [0, 1]`. For a
/// nilpotent system the endpoint is an exact polynomial map of the
/// coefficients: the Wei–Norman closed form gives `v(1) = V(c)` (the
/// compiled [`lie_reduction::Propagator`] with `v(0) = 0`), and the action
/// gives `x(1) = Phi(-V(c), x0)`. Its Jacobian is derived symbolically too,
/// `dx/dc = -(dPhi/dg)(-V(c), x0) dV/dc`, so the endpoint equation
/// `x(1; c) = x1` is solved by Newton's method with exact derivatives
/// (Levenberg–Marquardt damping, minimum-norm steps since there are more
/// coefficients than states, deterministic restarts). The residual is the
/// exact endpoint, so the method stops at rounding level. The degree is the
/// smallest with `2(d + 1) > n`.
///
/// Input bounds are met exactly by time scaling: a drift-free system under
/// `b(t / T) / T` on `[0, T]` follows the same path, and
/// `|b_k(s)| <= sum_j |c_(k,j)|` on `[0, 1]`.
///
/// # Examples
///
/// ```
/// use lie_systems::{LieSystemSteerer, SteerOptions, RigidBody, steer};
///
/// let rb = RigidBody::new();
/// let (x0, x1) = ([0.1, -0.2, 0.3], [0.5, 0.4, -1.0]);
/// let s = LieSystemSteerer::new(rb.lie_system(), &[2]).unwrap();
/// let r = s.steer(&x0, &x1, &SteerOptions::default()).unwrap();
/// assert!(r.error < 1e-12, "{}", r.error);
/// // The same through the system, in one call:
/// let r = steer(&rb, &x0, &x1, &SteerOptions::default()).unwrap();
/// assert!(r.error < 1e-12, "{}", r.error);
/// ```
#[derive(Clone, Debug)]
pub struct LieSystemSteerer {
    chained: bool,
    n: usize,
    ng: usize,
    inputs: usize,
    degree: usize,
    periodic: Vec<usize>,
    /// `V(c)` and `dV/dc` (row-major), inputs `c`.
    v: CompiledPolys,
    dv: CompiledPolys,
    /// `Phi(g, x0)` and `dPhi/dg` (row-major), inputs `(g, x0)`.
    phi: CompiledPolys,
    dphi: CompiledPolys,
}

impl LieSystemSteerer {
    /// Derives the endpoint map of `system`; `periodic` lists the state
    /// coordinates that are angles (compared modulo `2 pi`).
    ///
    /// # Errors
    ///
    /// The errors of the propagator derivation.
    pub fn new(system: &LieSystem, periodic: &[usize]) -> Result<LieSystemSteerer, SystemError> {
        let n = system.state().len();
        let k = system.n_inputs();
        let mut degree = 0;
        while k * (degree + 1) < n + 3 {
            degree += 1;
        }
        LieSystemSteerer::build(system, periodic, degree, false)
    }

    /// The steering method for the chained form in `R^N`
    /// (`x1' = b1, x2' = b2, x_k' = b1 x_(k-1)`): with `b1 = a` constant the
    /// endpoint is affine in the coefficients of `b2` (degree `N - 2`), so
    /// Newton's method solves it in one step. When `x1` must move little,
    /// a second segment with `b2 = 0` and `b1 = dx1 - a` brings `x1` back
    /// (the first segment then aims at the preimage of the goal under it).
    ///
    /// # Errors
    ///
    /// [`SystemError::NotChained`] if the system does not have two inputs
    /// and at least three states; the errors of the propagator derivation.
    pub fn new_chained(system: &LieSystem) -> Result<LieSystemSteerer, SystemError> {
        let n = system.state().len();
        if system.n_inputs() != 2 || n < 3 {
            return Err(SystemError::NotChained {
                inputs: system.n_inputs(),
                states: n,
            });
        }
        LieSystemSteerer::build(system, &[], n - 2, true)
    }

    fn build(
        system: &LieSystem,
        periodic: &[usize],
        degree: usize,
        chained: bool,
    ) -> Result<LieSystemSteerer, SystemError> {
        let n = system.state().len();
        let k = system.n_inputs();
        let prop = system.propagator(degree)?;
        let closed = prop.closed_form();
        let ng = closed.len();
        // V(c): w = 0, s = 1.
        let mut at: HashMap<Var, Poly> = HashMap::new();
        for i in 1..=ng {
            at.insert(Var::new(&format!("w{i}")), Poly::zero());
        }
        at.insert(Var::new("s"), Poly::constant(Rational::ONE));
        let v: Vec<Poly> = closed.iter().map(|p| p.substitute(&at)).collect();
        let inputs = system.wei_norman().inputs().to_vec();
        let c: Vec<Var> = inputs
            .iter()
            .flat_map(|&a| (0..=degree).map(move |j| Var::new(&format!("c{}_{j}", a + 1))))
            .collect();
        let dv: Vec<Poly> = v
            .iter()
            .flat_map(|p| c.iter().map(move |&cv| p.derivative(cv)))
            .collect();
        let action = system.action();
        let gv = action.group_vars().to_vec();
        let state = action.state().to_vec();
        let dphi: Vec<Poly> = action
            .formulas()
            .iter()
            .flat_map(|f| gv.iter().map(move |&g| f.derivative(g)))
            .collect();
        let gx: Vec<Var> = gv.iter().chain(&state).copied().collect();
        Ok(LieSystemSteerer {
            chained,
            n,
            ng,
            inputs: k,
            degree,
            periodic: periodic.to_vec(),
            v: CompiledPolys::new(&v, &c)?,
            dv: CompiledPolys::new(&dv, &c)?,
            phi: CompiledPolys::new(action.formulas(), &gx)?,
            dphi: CompiledPolys::new(&dphi, &gx)?,
        })
    }

    /// The control degree used.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The number of coefficients.
    pub fn parameters(&self) -> usize {
        self.inputs * (self.degree + 1)
    }

    fn endpoint(&self, c: &[f64], x0: &[f64], jac: Option<&mut DMatrix<f64>>) -> Vec<f64> {
        let mut v = vec![0.0; self.ng];
        self.v.eval_to(c, &mut v);
        let mut gx: Vec<f64> = v.iter().map(|a| -a).collect();
        gx.extend_from_slice(x0);
        let mut x = vec![0.0; self.n];
        self.phi.eval_to(&gx, &mut x);
        if let Some(j) = jac {
            let p = self.parameters();
            let mut dv = vec![0.0; self.ng * p];
            self.dv.eval_to(c, &mut dv);
            let mut dphi = vec![0.0; self.n * self.ng];
            self.dphi.eval_to(&gx, &mut dphi);
            for r in 0..self.n {
                for q in 0..p {
                    let mut s = 0.0;
                    for k in 0..self.ng {
                        s -= dphi[r * self.ng + k] * dv[k * p + q];
                    }
                    j[(r, q)] = s;
                }
            }
        }
        x
    }

    fn residual(&self, x: &[f64], goal: &[f64]) -> Vec<f64> {
        state_difference(&self.periodic, x, goal)
    }

    /// Newton's method (Levenberg–Marquardt, minimum-norm steps) on the
    /// coefficients marked `free`, from `c`; returns the best coefficients,
    /// their endpoint error and the iterations used.
    fn solve(
        &self,
        x0: &[f64],
        x1: &[f64],
        c_init: &[f64],
        free: &[bool],
        opts: &SteerOptions,
    ) -> (Vec<f64>, f64, usize) {
        let p = self.parameters();
        let idx: Vec<usize> = (0..p).filter(|&q| free[q]).collect();
        let m = idx.len();
        let scale = goal_scale(&self.periodic, x1);
        let tol = opts.tol * scale;
        let accept = tol * ACCEPT_FACTOR;
        let mut jac = DMatrix::zeros(self.n, p);
        let mut best = (f64::INFINITY, c_init.to_vec());
        let mut iterations = 0;
        let mut rng = SeededRng::from_state(0x9E37_79B9_7F4A_7C15);
        let span = x1
            .iter()
            .zip(x0)
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
            .max(0.5);
        // Controls whose coefficients sum to more than this are accepted
        // only after SMALL_RESTARTS starts found nothing smaller.
        // (The chained method's affine solve has one solution: no search.)
        let small = if self.chained {
            f64::INFINITY
        } else {
            SMALL_FACTOR * (1.0 + span) * (1.0 + scale)
        };
        for start in 0..opts.restarts.max(1) {
            let mut c = c_init.to_vec();
            if start > 0 {
                for &q in &idx {
                    c[q] += rng.uniform(-1.0, 1.0) * span * (1.0 + start as f64 / 4.0);
                }
            }
            let mut lambda = 0.0;
            let mut stalls = 0;
            let x = self.endpoint(&c, x0, Some(&mut jac));
            let mut r = self.residual(&x, x1);
            let mut err = max_abs(&r);
            for _ in 0..opts.max_iterations {
                if err < tol {
                    break;
                }
                iterations += 1;
                // Damped minimum-norm step by the SVD of the Jacobian (no
                // normal equations, so the conditioning is not squared):
                // step = V diag(s / (s^2 + lambda s_max^2)) U^T r.
                let jf = DMatrix::from_fn(self.n, m, |i, j| jac[(i, idx[j])]);
                let Some(svd) = bounded_svd(jf, true) else {
                    break;
                };
                let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
                    break;
                };
                let smax = svd.singular_values.iter().fold(0.0f64, |a, &b| a.max(b));
                let ur = u.transpose() * DVector::from_vec(r.clone());
                let scaled = DVector::from_iterator(
                    ur.len(),
                    ur.iter().zip(svd.singular_values.iter()).map(|(x, &sv)| {
                        let den = sv * sv + lambda * smax * smax;
                        if den > 0.0 && sv > 1e-14 * smax {
                            x * sv / den
                        } else {
                            0.0
                        }
                    }),
                );
                let step = vt.transpose() * scaled;
                let mut trial = c.clone();
                for (j, &q) in idx.iter().enumerate() {
                    trial[q] -= step[j];
                }
                let mut tjac = DMatrix::zeros(self.n, p);
                let tx = self.endpoint(&trial, x0, Some(&mut tjac));
                let tr = self.residual(&tx, x1);
                let terr = max_abs(&tr);
                if terr.is_finite() && terr < err {
                    c = trial;
                    r = tr;
                    err = terr;
                    jac = tjac;
                    lambda *= 0.1;
                } else {
                    // Near the solution a failed step means rounding has
                    // been reached: stop instead of damping further.
                    if err < accept {
                        stalls += 1;
                        if stalls > 3 {
                            break;
                        }
                    }
                    lambda = lambda.max(1e-12) * 10.0;
                    if lambda > 1e6 {
                        break;
                    }
                }
            }
            // Among converged solutions prefer small controls: large
            // coefficients make the endpoint ill-conditioned (terms that
            // cancel), so keep searching a little when the first is large.
            let norm = |c: &[f64]| c.iter().map(|x| x.abs()).sum::<f64>();
            let converged = err < accept;
            let best_converged = best.0 < accept;
            let better = match (converged, best_converged) {
                (true, false) => true,
                (true, true) => norm(&c) < norm(&best.1),
                (false, false) => err < best.0,
                (false, true) => false,
            };
            if better {
                best = (err, c.clone());
            }
            if best.0 < accept && (norm(&best.1) <= small || start >= SMALL_RESTARTS) {
                break;
            }
        }
        (best.1, best.0, iterations)
    }

    /// Controls from `x0` to `x1` (see [`LieSystemSteerer`]).
    ///
    /// # Errors
    ///
    /// [`SystemError::Dimension`] for wrong sizes, [`SystemError::Domain`]
    /// for non-finite states, [`ParameterError::InputBound`] for a bad
    /// bound, [`SystemError::SteeringFailed`] if no start converged (with
    /// the best error reached).
    pub fn steer(
        &self,
        x0: &[f64],
        x1: &[f64],
        opts: &SteerOptions,
    ) -> Result<SteerResult, SystemError> {
        self.steer_with_floor(x0, x1, opts).map(|(r, _)| r)
    }

    /// [`LieSystemSteerer::steer`], with the rounding floor of the time
    /// scaling that was accepted on top of the tolerance.
    pub(crate) fn steer_with_floor(
        &self,
        x0: &[f64],
        x1: &[f64],
        opts: &SteerOptions,
    ) -> Result<(SteerResult, f64), SystemError> {
        check_points(self.n, x0, x1)?;
        check_bound(opts.bound)?;
        // Angles of the goal are reduced to (-pi, pi] first: the endpoint
        // is compared with them modulo 2 pi, and a huge angle would
        // otherwise inflate the tolerance and the rounding of differences.
        let x1 = &reduce_angles(&self.periodic, x1);
        let p = self.parameters();
        let d = self.degree;
        let scale = goal_scale(&self.periodic, x1);
        // Segments: (coefficients of every input, duration 1).
        let (segments, err, iterations) = if self.chained {
            let dx1 = x1[0] - x0[0];
            // |a| >= 1 keeps the affine system well conditioned.
            let a = if dx1.abs() >= 1.0 {
                dx1
            } else if dx1 >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let beta = dx1 - a;
            // Aim at the preimage of the goal under the second segment.
            let mut back = vec![0.0; p];
            back[0] = -beta;
            let aim = if beta == 0.0 {
                x1.to_vec()
            } else {
                self.endpoint(&back, x1, None)
            };
            let mut c = vec![0.0; p];
            c[0] = a;
            let free: Vec<bool> = (0..p).map(|q| q > d).collect();
            let (c, err, it) = self.solve(x0, &aim, &c, &free, opts);
            let mut segs = vec![c];
            if beta != 0.0 {
                let mut second = vec![0.0; p];
                second[0] = beta;
                segs.push(second);
            }
            (segs, err, it)
        } else {
            let mut c = vec![0.0; p];
            for k in 0..self.inputs.min(self.n) {
                c[k * (d + 1)] = x1[k] - x0[k];
            }
            let (c, err, it) = self.solve(x0, x1, &c, &vec![true; p], opts);
            (vec![c], err, it)
        };
        if err.is_nan() || err >= opts.tol * scale * ACCEPT_FACTOR {
            return Err(SystemError::SteeringFailed {
                error: err,
                iterations,
            });
        }
        // Time scaling for the bound (one factor for all segments).
        let per_segment: Vec<Vec<Vec<f64>>> = segments
            .iter()
            .map(|c| {
                (0..self.inputs)
                    .map(|k| c[k * (d + 1)..(k + 1) * (d + 1)].to_vec())
                    .collect()
            })
            .collect();
        let peak = per_segment
            .iter()
            .flatten()
            .map(|q| q.iter().map(|a| a.abs()).sum::<f64>())
            .fold(0.0f64, f64::max);
        // A hair above peak / b, so that rounding cannot overshoot the bound.
        let t = match opts.bound {
            Some(b) if peak > b => peak / b * (1.0 + 1e-12),
            _ => 1.0,
        };
        let controls = Controls::new(
            per_segment
                .iter()
                .map(|coeffs| {
                    ControlSegment::new(
                        t,
                        coeffs
                            .iter()
                            .map(|q| {
                                let mut q: Vec<f64> = q
                                    .iter()
                                    .enumerate()
                                    .map(|(j, a)| a / t.powi(j as i32 + 1))
                                    .collect();
                                while q.len() > 1 && q.last() == Some(&0.0) {
                                    q.pop();
                                }
                                Input::Poly(UPoly::new(q))
                            })
                            .collect(),
                    )
                })
                .collect(),
            Some(InputKind::Chained),
        )?;
        // The endpoint and its error are recomputed from the controls as
        // returned (the time-scaled coefficients, which may have underflowed
        // or overflowed), never from the unscaled ones.
        let mut final_state = x0.to_vec();
        for seg in controls.segments() {
            let c = self.unit_coefficients(seg);
            final_state = self.endpoint(&c, &final_state, None);
        }
        let error = max_abs(&self.residual(&final_state, x1));
        // Time scaling rounds every coefficient (relative (d + 2) eps): the
        // endpoint may move by up to sum_q |dx/dc_q| |c_q| (d + 2) eps, a
        // floor added to the tolerance (underflowed or overflowed
        // coefficients move it by far more).
        let floor = if t > 1.0 {
            self.scaling_floor(x0, &segments)
        } else {
            0.0
        };
        let tolerance = opts.tol * scale * ACCEPT_FACTOR + SCALING_SAFETY * floor;
        if error.is_nan() || error >= tolerance {
            return Err(SystemError::SteeringInexact {
                error,
                tolerance,
                cause: if t > 1.0 {
                    format!(
                        "the controls time-scaled by {t:.3e} to meet the bound lose their coefficients to underflow or overflow; give a larger --bound"
                    )
                } else {
                    "the endpoint of the controls as returned is not accurate in floating point (the goal is too far or too close to the edge of the domain)".into()
                },
            });
        }
        Ok((
            SteerResult {
                controls,
                final_state,
                error,
                iterations,
            },
            SCALING_SAFETY * floor,
        ))
    }

    /// The endpoint change that rounding every coefficient of `segments`
    /// by a relative `(d + 2) eps` can cause, to first order (the largest
    /// over the state coordinates, summed over the segments).
    fn scaling_floor(&self, x0: &[f64], segments: &[Vec<f64>]) -> f64 {
        let p = self.parameters();
        let mut jac = DMatrix::zeros(self.n, p);
        let mut x = x0.to_vec();
        let mut floor = 0.0;
        let rel = (self.degree as f64 + 2.0) * f64::EPSILON;
        for c in segments {
            let next = self.endpoint(c, &x, Some(&mut jac));
            let row_max = (0..self.n)
                .map(|r| (0..p).map(|q| jac[(r, q)].abs() * c[q].abs()).sum::<f64>())
                .fold(0.0f64, f64::max);
            floor += row_max * rel;
            x = next;
        }
        floor
    }

    /// The coefficients on `[0, 1]` of a segment of duration `T`: the path
    /// of `b(s)` on `[0, T]` is that of `T b(T s)` on `[0, 1]`, so
    /// `c_j = q_j T^(j+1)` (products taken one factor at a time, so that
    /// they stay finite whenever the result is).
    fn unit_coefficients(&self, seg: &ControlSegment) -> Vec<f64> {
        let d1 = self.degree + 1;
        let t = seg.duration();
        let mut c = vec![0.0; self.parameters()];
        for (k, input) in seg.inputs().iter().enumerate().take(self.inputs) {
            let q = input.poly().unwrap_or(&[]);
            for (j, slot) in c[k * d1..(k + 1) * d1].iter_mut().enumerate() {
                // A coefficient beyond the degree cannot be represented.
                let Some(&qj) = q.get(j) else { continue };
                let mut v = qj;
                for _ in 0..=j {
                    v *= t;
                }
                *slot = v;
            }
            if q.len() > d1 {
                c[k * d1] = f64::NAN;
            }
        }
        c
    }
}

/// `1 + max |x_i|` over the non-periodic coordinates, `pi` standing for
/// each angle: the scale of the stopping tolerance.
fn goal_scale(periodic: &[usize], x: &[f64]) -> f64 {
    let v: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| if periodic.contains(&i) { PI } else { *v })
        .collect();
    1.0 + max_abs(&v)
}

/// `x` with its angles reduced to `(-pi, pi]`.
fn reduce_angles(periodic: &[usize], x: &[f64]) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            if periodic.contains(&i) {
                wrap_angle(v)
            } else {
                v
            }
        })
        .collect()
}

/// Accepts a steering result in the system's own coordinates: a state
/// inside the domain, within `opts.tol * ACCEPT_FACTOR` of the goal
/// relative to its size, plus `slack` (the accepted rounding of time
/// scaling; NaN never passes).
fn accept_in_system(
    domain: &crate::Domain,
    periodic: &[usize],
    final_state: &[f64],
    goal: &[f64],
    opts: &SteerOptions,
    slack: f64,
) -> Result<f64, SystemError> {
    if let Err(v) = domain.check(final_state) {
        return Err(SystemError::SteeringInexact {
            error: f64::NAN,
            tolerance: 0.0,
            cause: format!(
                "the endpoint {final_state:?} in the system's coordinates is outside the domain ({v}): the goal is too close to the edge of the domain"
            ),
        });
    }
    let goal = reduce_angles(periodic, goal);
    let error = state_distance(periodic, final_state, &goal);
    let tolerance = opts.tol * goal_scale(periodic, &goal) * ACCEPT_FACTOR + slack;
    if error.is_nan() || error >= tolerance {
        return Err(SystemError::SteeringInexact {
            error,
            tolerance,
            cause: "the endpoint mapped back to the system's coordinates misses the goal (the goal is too close to the edge of the domain, or too far for floating point)".into(),
        });
    }
    Ok(error)
}

/// Exact steering for a [`ControlSystem`]: the chained method for the
/// chained form and, through its feedback and coordinates, for the car
/// (any `lie_form` in chained form); Newton's method on the endpoint map
/// for the other nilpotent Lie systems, in the system's own coordinates
/// or in a `lie_form`'s
/// ([`LieSystemSteerer`], where the method is described); the system's own closed form where it has one (the unicycle,
/// [`ClosedForm::steering`](crate::ClosedForm::steering)).
pub struct Steerer<'a> {
    system: &'a dyn ControlSystem,
    method: SteeringMethod,
}

enum SteeringMethod {
    Polynomial(Box<LieSystemSteerer>),
    ClosedForm(ClosedFormSteering),
}

impl<'a> Steerer<'a> {
    /// Derives the steering method of `system` (do it once and keep it).
    ///
    /// # Errors
    ///
    /// [`SystemError::NoSteering`], naming the reason, for systems that
    /// are not nilpotent Lie systems (in their own coordinates or through a
    /// feedback) and have no closed-form steering.
    pub fn new(system: &'a dyn ControlSystem) -> Result<Steerer<'a>, SystemError> {
        let steerer = match system.exact() {
            Exact::ClosedForm(c) if c.steering().is_some() => {
                let f = c.steering().expect("checked");
                return Ok(Steerer {
                    system,
                    method: SteeringMethod::ClosedForm(f),
                });
            }
            // The lie_form's coordinates z are not angles.
            Exact::Feedback(fb) if fb.lie_system().is_chained_form() => {
                LieSystemSteerer::new_chained(fb.lie_system())?
            }
            Exact::Feedback(fb) => LieSystemSteerer::new(fb.lie_system(), &[])?,
            Exact::LieSystem(ls) if ls.is_chained_form() => LieSystemSteerer::new_chained(ls)?,
            Exact::LieSystem(ls) => {
                LieSystemSteerer::new(ls, system.domain().periodic_coordinates())?
            }
            Exact::ClosedForm(_) => {
                return Err(SystemError::NoSteering {
                    system: system.name().into(),
                    reason: "its closed-form solution has no steering method".into(),
                });
            }
            Exact::None => {
                return Err(SystemError::NoSteering {
                    system: system.name().into(),
                    reason: system.no_exact_reason().map_or_else(
                        || "it is not a nilpotent Lie system and has no feedback to one".into(),
                        str::to_string,
                    ),
                });
            }
        };
        Ok(Steerer {
            system,
            method: SteeringMethod::Polynomial(Box::new(steerer)),
        })
    }

    /// The polynomial method, unless the system steers in closed form.
    pub fn polynomial(&self) -> Option<&LieSystemSteerer> {
        match &self.method {
            SteeringMethod::Polynomial(s) => Some(s),
            SteeringMethod::ClosedForm(_) => None,
        }
    }

    /// Controls from `x0` to `x1` (chained inputs for the car); `final_state`
    /// and `error` are in the system's own coordinates.
    ///
    /// # Errors
    ///
    /// [`SystemError::Domain`] for a start or goal outside the domain, and
    /// the errors of [`LieSystemSteerer::steer`].
    pub fn steer(
        &self,
        x0: &[f64],
        x1: &[f64],
        opts: &SteerOptions,
    ) -> Result<SteerResult, SystemError> {
        check_endpoints(self.system, x0, x1)?;
        let domain = self.system.domain();
        let periodic = domain.periodic_coordinates();
        let exact = self.system.exact();
        let steerer = match &self.method {
            SteeringMethod::Polynomial(s) => s,
            SteeringMethod::ClosedForm(f) => {
                let controls = f(x0, x1, opts.bound)?;
                let t = controls.total_time();
                let closed = exact
                    .closed_form()
                    .expect("closed-form steering comes with a closed form");
                let mut final_state = closed.states(x0, &controls, &[t])?.remove(0);
                domain.normalise(&mut final_state);
                let error = accept_in_system(domain, periodic, &final_state, x1, opts, 0.0)?;
                return Ok(SteerResult {
                    controls,
                    final_state,
                    error,
                    iterations: 0,
                });
            }
        };
        match exact {
            Exact::Feedback(fb) => {
                let (z0, z1) = (fb.to_new(x0)?, fb.to_new(x1)?);
                let (mut r, slack) = steerer.steer_with_floor(&z0, &z1, opts)?;
                // The inputs of the feedback's Lie system, chained or not.
                r.controls = r.controls.with_kind(Some(InputKind::Chained));
                r.final_state = fb.from_new(&r.final_state)?;
                domain.normalise(&mut r.final_state);
                r.error = accept_in_system(domain, periodic, &r.final_state, x1, opts, slack)?;
                Ok(r)
            }
            _ => {
                let (mut r, slack) = steerer.steer_with_floor(x0, x1, opts)?;
                if exact.lie_system().is_some() {
                    r.controls = r.controls.with_kind(None);
                }
                domain.normalise(&mut r.final_state);
                r.error = accept_in_system(domain, periodic, &r.final_state, x1, opts, slack)?;
                Ok(r)
            }
        }
    }
}

/// Exact steering of `system` from `x0` to `x1`: derives its [`Steerer`]
/// and steers once (keep a [`Steerer`] to steer many times).
///
/// # Errors
///
/// As [`Steerer::new`] and [`Steerer::steer`].
pub fn steer(
    system: &dyn ControlSystem,
    x0: &[f64],
    x1: &[f64],
    opts: &SteerOptions,
) -> Result<SteerResult, SystemError> {
    Steerer::new(system)?.steer(x0, x1, opts)
}

/// The first number of pieces per segment of [`physical_controls`]
/// (doubled until the interpolation meets [`PHYSICAL_TOL`]).
const PHYSICAL_PIECES: usize = 16;

/// The most pieces per segment of [`physical_controls`].
const PHYSICAL_MAX_PIECES: usize = 1 << 14;

/// The polynomial degree of each piece of [`physical_controls`].
const PHYSICAL_DEGREE: usize = 11;

/// The interpolation error accepted by [`physical_controls`], relative to
/// `1 + max |c|` on the segment.
const PHYSICAL_TOL: f64 = 1e-12;

/// Controls in the inputs of a system's feedback (the chained inputs `b`
/// that [`steer`] gives the car) expressed in its physical inputs: `c(t) =
/// beta(x(t)) b(t)` along the exact trajectory from `x0`
/// ([`Feedback::physical_inputs`](crate::Feedback::physical_inputs)), as
/// piecewise polynomials of degree 11 that interpolate `c` at the Chebyshev
/// nodes of each piece. `c` is smooth on each segment: the pieces are
/// halved (from 16 per segment, up to 16384) until the interpolant is
/// within `1e-12 (1 + max |c|)` of `c` at the midpoints between the nodes.
/// The physical controls, integrated directly, then reach the goal to the
/// accuracy of the integration (the tests check `1e-8`). A bound met by
/// the chained inputs does not bound the physical ones. For a system
/// without a feedback the inputs are physical already: the controls are
/// returned as they are.
///
/// # Errors
///
/// [`SystemError::Controls`] for controls of the wrong arity, the errors
/// of [`Feedback::to_new`](crate::Feedback::to_new) at `x0`,
/// [`SystemError::InverseFailed`] (with the time) where the inverse change
/// of coordinates fails, [`SystemError::NonFinite`] (with the time) where
/// the feedback is not finite, and [`SystemError::Limit`] when 16384
/// pieces per segment do not meet the tolerance (a feedback with a pole
/// on the path).
///
/// # Examples
///
/// ```
/// use lie_systems::{InputKind, KinematicCar, Method, SimOptions, SteerOptions, physical_controls, simulate, steer};
///
/// let car = KinematicCar::new(1.0).unwrap();
/// let (x0, x1) = ([0.0; 4], [1.0, 0.5, 0.2, 0.1]);
/// let r = steer(&car, &x0, &x1, &SteerOptions::default()).unwrap();
/// let c = physical_controls(&car, &x0, &r.controls).unwrap();
/// assert_eq!(c.kind(), Some(InputKind::Physical));
/// let t = simulate(&car, &x0, &c, &SimOptions::new(Method::Direct)).unwrap();
/// assert!(t.final_state().iter().zip(&x1).all(|(a, b)| (a - b).abs() < 1e-8));
/// ```
pub fn physical_controls(
    system: &dyn ControlSystem,
    x0: &[f64],
    controls: &Controls,
) -> Result<Controls, SystemError> {
    let Exact::Feedback(fb) = system.exact() else {
        return Ok(controls.clone().with_kind(Some(InputKind::Physical)));
    };
    let ls = fb.lie_system();
    controls.check_arity(ls.n_inputs())?;
    let z0 = fb.to_new(x0)?;
    let d = PHYSICAL_DEGREE;
    let nodes: Vec<f64> = (0..=d)
        .map(|i| 0.5 * (1.0 - (PI * (i as f64 + 0.5) / (d + 1) as f64).cos()))
        .collect();
    // The checks: the midpoints between the nodes.
    let checks: Vec<f64> = nodes.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let vandermonde = DMatrix::from_fn(d + 1, d + 1, |i, k| nodes[i].powi(k as i32)).lu();
    let m = system.input_names().len();
    // c at `times` (sorted, in segment j's span).
    let inputs_at = |times: &[f64]| -> Result<Vec<Vec<f64>>, SystemError> {
        let zs = ls.solve(&z0, controls, times)?;
        zs.iter()
            .zip(times)
            .map(|(z, &t)| {
                let x = fb.from_new(z).map_err(|e| match e {
                    SystemError::InverseFailed { z, .. } => {
                        SystemError::InverseFailed { z, t: Some(t) }
                    }
                    other => other,
                })?;
                Ok(fb.physical_inputs(&x, &controls.eval(t)))
            })
            .collect()
    };
    let mut segments = Vec::new();
    let mut start = 0.0;
    for (j, seg) in controls.segments().iter().enumerate() {
        let mut pieces = PHYSICAL_PIECES;
        loop {
            let h = seg.duration() / pieces as f64;
            let mut times = Vec::with_capacity(pieces * (2 * d + 1));
            for p in 0..pieces {
                let a = start + p as f64 * h;
                times.extend(nodes.iter().map(|tau| a + tau * h));
                times.extend(checks.iter().map(|tau| a + tau * h));
            }
            let mut order: Vec<usize> = (0..times.len()).collect();
            order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
            let sorted: Vec<f64> = order.iter().map(|&i| times[i]).collect();
            let mut c = vec![Vec::new(); times.len()];
            for (values, &i) in inputs_at(&sorted)?.into_iter().zip(&order) {
                if values.iter().any(|v| !v.is_finite()) {
                    return Err(SystemError::NonFinite {
                        what: "physical input",
                        t: times[i],
                        segment: j + 1,
                    });
                }
                c[i] = values;
            }
            let per = 2 * d + 1;
            let scale = 1.0 + c.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut worst = 0.0f64;
            let mut fitted = Vec::with_capacity(pieces);
            for p in 0..pieces {
                let at = |i: usize| &c[p * per + i];
                let mut coefficients = Vec::with_capacity(m);
                for k in 0..m {
                    let v: Vec<f64> = (0..=d).map(|i| at(i)[k]).collect();
                    let a = vandermonde
                        .solve(&DVector::from_column_slice(&v))
                        .expect("the Vandermonde matrix of distinct nodes is invertible");
                    for (q, &tau) in checks.iter().enumerate() {
                        let fit = a.iter().rev().fold(0.0, |acc, ak| acc * tau + ak);
                        worst = worst.max((fit - at(d + 1 + q)[k]).abs());
                    }
                    coefficients.push(
                        a.iter()
                            .enumerate()
                            .map(|(i, ak)| ak / h.powi(i as i32) + 0.0)
                            .collect::<Vec<f64>>(),
                    );
                }
                fitted.push(ControlSegment::polynomial(h, coefficients));
            }
            if worst <= PHYSICAL_TOL * scale {
                segments.extend(fitted);
                break;
            }
            if pieces >= PHYSICAL_MAX_PIECES {
                return Err(SystemError::Limit {
                    what: "pieces per segment to interpolate the physical inputs to 1e-12",
                    requested: 2 * PHYSICAL_MAX_PIECES as u64,
                    limit: PHYSICAL_MAX_PIECES as u64,
                    instead: "give the controls in shorter segments (the physical inputs vary too fast on this one)",
                });
            }
            pieces *= 2;
        }
        start += seg.duration();
    }
    Ok(Controls::new(segments, Some(InputKind::Physical))?)
}
