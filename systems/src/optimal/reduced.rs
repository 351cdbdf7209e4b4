//! The optimal problem of the rigid body reduced by the centre of `g_4`.
//!
//! The centre of `g_4` is spanned by `a_4`, whose fundamental field on
//! `R^2 x S^1` is the coordinate field `X_4 = 2 d_theta`, and no input
//! field depends on `theta`. So `theta` is cyclic for the Hamiltonian
//! `H = 1/2 (<p, X_1>^2 + <p, X_2>^2)`, its costate `p_theta` is constant,
//! and so is the central momentum `mu_4 = <p, X_4> = 2 p_theta` (the
//! Lie–Poisson equation says `mu_4' = 0` for any central element).
//!
//! **The reduced problem.** With `lambda = p_theta` a parameter, the
//! normal extremals are the solutions of the Hamiltonian system of
//! `H_lambda(x1, x2, p1, p2) = H(x, p)|_(p_theta = lambda)` on
//! `T^*R^2` — the Brockett-type problem on the quotient `G_4 / Z = H(3)`
//! (the system (Lie_sys_H3_hom_sp1)) with the magnetic term of the
//! central extension: `u = (p1 - lambda x2^2, p2 + lambda x1^2)`, and the
//! `H(3)` momentum `(mu_1, mu_2, mu_3) = (u_1, u_2, 2 lambda (x1 + x2))`
//! obeys the Heisenberg Lie–Poisson equations deformed by `mu_4`:
//! `mu_1' = -mu_2 mu_3`, `mu_2' = mu_1 mu_3`, `mu_3' = mu_4 (mu_1 + mu_2)`.
//! For `mu_4 = 0` they are the Brockett extremals (circles in the plane).
//!
//! **The quadrature.** The central coordinate follows by quadrature of
//! the reduced solution, as in the reduction theorem (teor_reduccion):
//! `theta(T) = theta0 + int_0^T dH/dp_theta dt = theta0 + int (x1^2 u2 -
//! x2^2 u1) dt`.
//!
//! **The relation.** Every normal extremal on `G_4` (on the state space)
//! projects to a reduced extremal with `lambda = mu_4 / 2`, and every
//! reduced extremal lifts, through the quadrature, to a normal extremal
//! with that constant central momentum and the same cost; the central
//! momentum is the Lagrange multiplier of the constraint on `theta(T)`,
//! chosen so that the quadrature hits the goal's lift. An extremal of the
//! quotient problem *without* the constraint (`mu_4 = 0`, i.e. optimal on
//! `H(3)` alone) lifts to an optimal one on `G_4` only when its quadrature
//! happens to reach `theta1`: in general the optimum on `G_4` projects to
//! a *non-optimal* curve of the quotient problem (a magnetic geodesic,
//! `mu_4 != 0`). The tests solve through the reduction (shooting on
//! `(p1, p2, lambda)` with the reduced flow and the quadrature) and find
//! the same cost, controls and central momentum as the direct solution on
//! the state space.

use lie_core::{Poly, Var};
use lie_reduction::UPoly;

use super::OptimalOptions;
use super::extremal::{Hamiltonian, HamiltonianFlow, ORDER, control_energy};
use super::shooting::{
    exact_endpoint, fit_start, newton, other_starts, rescale, residual_jacobian,
};
use super::taylor::{TaylorOde, TaylorStep};
use crate::error::{ParameterError, SystemError};
use crate::models::RigidBody;
use crate::steering::{SteerOptions, Steerer, check_points};
use crate::{ControlSegment, Controls, Input};

/// The rigid body's cyclic coordinate (`theta`) and the factor of its
/// central field, `X_4 = 2 d_theta`.
const CYCLIC: usize = 2;

/// The minimum-energy solution of the rigid body found through the
/// reduction by the centre ([`reduced_rigid_body`]).
#[derive(Clone, Debug)]
pub struct ReducedSolution {
    /// The controls (one polynomial segment per Taylor step of the reduced
    /// flow).
    pub controls: Controls,
    /// Their energy `int |u|^2`.
    pub cost: f64,
    /// The exact endpoint of the controls on the full system (unwrapped).
    pub final_state: Vec<f64>,
    /// Max-norm distance of `final_state` to the goal given.
    pub error: f64,
    /// The constant costate of `theta`, `lambda = p_theta`.
    pub lambda: f64,
    /// The central momentum `mu_4 = <p, X_4> = 2 lambda`.
    pub central_momentum: f64,
    /// The reduced initial costate `(p1, p2)`.
    pub costate0: Vec<f64>,
    /// The quadrature `theta(T) - theta(0)`.
    pub quadrature: f64,
}

/// The reduced flow: `(x1, x2, p1, p2, lambda)`, outputs `u1, u2` and the
/// rate of the quadrature `theta'`.
fn reduced_flow(rb: &RigidBody) -> (TaylorOde, f64) {
    let ls = rb.lie_system();
    let Hamiltonian { x, p, u, h } = Hamiltonian::of(ls);
    let lambda = Var::new("__lambda");
    let sub = |q: &Poly| q.substitute_one(p[CYCLIC], &Poly::var(lambda));
    let hl = sub(&h);
    let keep: Vec<usize> = (0..x.len()).filter(|&i| i != CYCLIC).collect();
    let mut vars: Vec<Var> = keep.iter().map(|&i| x[i]).collect();
    vars.extend(keep.iter().map(|&i| p[i]));
    vars.push(lambda);
    let mut rhs: Vec<Poly> = keep.iter().map(|&i| hl.derivative(p[i])).collect();
    rhs.extend(keep.iter().map(|&i| -hl.derivative(x[i])));
    rhs.push(Poly::zero());
    let mut outputs: Vec<Poly> = u.iter().map(sub).collect();
    outputs.push(sub(&h.derivative(p[CYCLIC])));
    // The factor c of X_4 = c d_theta, from the closure.
    let factor = ls
        .closure()
        .fields
        .last()
        .and_then(|f| f.components()[CYCLIC].as_constant())
        .map_or(f64::NAN, |c| c.to_f64());
    (TaylorOde::new(&vars, &rhs, &outputs, ORDER), factor)
}

/// `int_0^h` of the series `c` in the local time.
fn integral(c: &[f64], h: f64) -> f64 {
    c.iter()
        .enumerate()
        .rev()
        .fold(0.0, |acc, (k, a)| acc * h + a / (k + 1) as f64)
        * h
}

/// The reduced state at `t` and the quadrature, from `(x0, q)` with
/// `q = (p1, p2, lambda)`.
fn run(
    ode: &TaylorOde,
    x0: &[f64],
    q: &[f64],
    t: f64,
    steps: Option<&mut Vec<TaylorStep>>,
) -> Option<(Vec<f64>, f64)> {
    let z0 = [x0[0], x0[1], q[0], q[1], q[2]];
    let mut local = Vec::new();
    let steps = steps.unwrap_or(&mut local);
    steps.clear();
    let z = ode.integrate(&z0, t, Some(steps))?;
    let quad = steps.iter().map(|s| integral(&s.outputs[2], s.h)).sum();
    Some((z, quad))
}

/// Minimum-energy steering of the rigid body from `x0` to the lift `x1`
/// (theta not wrapped) over `[0, horizon]`, solved through the reduction
/// by the centre: shooting on `(p1, p2, lambda)` with the reduced flow on
/// `T^*R^2` and the quadrature of `theta` (see the module docs for the
/// relation to the direct problem), from the starts of
/// [`steer_optimal`](crate::steer_optimal) (`opts.horizon`, `opts.starts`,
/// `opts.max_iterations`; no lifts: `x1` is the lift); the cheapest
/// converged extremal is kept.
///
/// # Errors
///
/// [`ParameterError::Horizon`] for a horizon not positive and finite,
/// [`SystemError::Dimension`] / [`SystemError::Domain`] for bad points,
/// [`SystemError::OptimalFailed`] when no start converged.
///
/// # Examples
///
/// ```
/// use lie_systems::{OptimalOptions, RigidBody, reduced_rigid_body};
///
/// let opts = OptimalOptions::default();
/// let r = reduced_rigid_body(&RigidBody::new(), &[0.0, 0.0, 0.0], &[0.4, 0.2, 0.3], &opts).unwrap();
/// assert!(r.error < 1e-10);
/// assert!((r.central_momentum - 2.0 * r.lambda).abs() < 1e-15);
/// ```
pub fn reduced_rigid_body(
    rb: &RigidBody,
    x0: &[f64],
    x1: &[f64],
    opts: &OptimalOptions,
) -> Result<ReducedSolution, SystemError> {
    let t = opts.horizon;
    if !(t.is_finite() && t > 0.0) {
        return Err(ParameterError::Horizon(t).into());
    }
    check_points(3, x0, x1)?;
    let (ode, factor) = reduced_flow(rb);
    let f = |q: &[f64]| -> Option<Vec<f64>> {
        let (z, quad) = run(&ode, x0, q, t, None)?;
        Some(vec![z[0] - x1[0], z[1] - x1[1], x0[2] + quad - x1[2]])
    };
    let tol = 1e-13 * (1.0 + x1.iter().fold(0.0f64, |m, a| m.max(a.abs())));
    // The starts of the direct method, `(p1, p2, p_theta)` read as
    // `(p1, p2, lambda)`.
    let flow = HamiltonianFlow::new(rb.lie_system());
    let mut starts = Vec::new();
    if let Some(base) = Steerer::new(rb)?
        .steer(x0, x1, &SteerOptions::default())
        .ok()
        .and_then(|r| rescale(&r.controls, t))
        && exact_endpoint(rb.lie_system(), x0, &base).is_ok_and(|e| {
            e.iter()
                .zip(x1)
                .all(|(a, b)| (a - b).abs() < 1e-6 * (1.0 + b.abs()))
        })
        && let Some(f) = fit_start(&flow, x0, &base)
    {
        starts.push(f);
    }
    starts.extend(other_starts(&flow, x0, x1, t, opts.starts));
    let mut best: Option<(f64, Vec<f64>)> = None;
    let mut tried = 0;
    for q0 in starts {
        tried += 1;
        let Some((q, _)) = newton(
            &f,
            &|q: &[f64]| residual_jacobian(&f, q),
            &q0,
            opts.max_iterations,
            tol,
        ) else {
            continue;
        };
        let mut steps = Vec::new();
        let Some(_) = run(&ode, x0, &q, t, Some(&mut steps)) else {
            continue;
        };
        // |u| is constant along the extremal: the cost is T |u(0)|^2.
        let cost = t * steps[0].outputs[..2]
            .iter()
            .map(|c| c[0] * c[0])
            .sum::<f64>();
        if best.as_ref().is_none_or(|b| cost < b.0) {
            best = Some((cost, q));
        }
    }
    let Some((_, q)) = best else {
        return Err(SystemError::OptimalFailed {
            error: f64::INFINITY,
            starts: tried,
        });
    };
    let mut steps = Vec::new();
    let (_, quadrature) =
        run(&ode, x0, &q, t, Some(&mut steps)).ok_or(SystemError::OptimalFailed {
            error: f64::INFINITY,
            starts: tried,
        })?;
    let controls = Controls::new(
        steps
            .iter()
            .map(|s| {
                ControlSegment::new(
                    s.h,
                    s.outputs[..2]
                        .iter()
                        .map(|c| Input::Poly(UPoly::new(c.clone())))
                        .collect(),
                )
            })
            .collect(),
        None,
    )?;
    let final_state = exact_endpoint(rb.lie_system(), x0, &controls)?;
    let error = final_state
        .iter()
        .zip(x1)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Ok(ReducedSolution {
        cost: control_energy(&controls),
        controls,
        final_state,
        error,
        lambda: q[2],
        central_momentum: factor * q[2],
        costate0: q[..2].to_vec(),
        quadrature,
    })
}
