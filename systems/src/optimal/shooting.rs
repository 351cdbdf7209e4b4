//! Shooting on the initial costate: continuation in the goal with Newton
//! and Broyden corrections ([`shoot`]), the damped Newton method of the
//! reduced problem ([`newton`]), the starts, and the exact propagation of
//! the controls.

use lie_reduction::UPoly;
use nalgebra::{DMatrix, DVector};

use super::extremal::{CHEAP_TOLERANCE, HamiltonianFlow, Integrator};
use crate::error::SystemError;
use crate::lie_system::LieSystem;
use crate::rng::SeededRng;
use crate::state::{max_abs, relative_distance};
use crate::svd::{MinNorm, min_norm_solve};
use crate::{ControlSegment, Controls, Input};

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// The residual and its Jacobian (forward differences) at `q`.
pub(crate) fn residual_jacobian<F>(f: &F, q: &[f64]) -> Option<(Vec<f64>, DMatrix<f64>)>
where
    F: Fn(&[f64]) -> Option<Vec<f64>>,
{
    let r = f(q)?;
    let mut jac = DMatrix::zeros(r.len(), q.len());
    for j in 0..q.len() {
        let h = 1e-8 * (1.0 + q[j].abs());
        let mut a = q.to_vec();
        a[j] += h;
        let ra = f(&a)?;
        for i in 0..r.len() {
            jac[(i, j)] = (ra[i] - r[i]) / h;
        }
    }
    Some((r, jac))
}

/// Newton's method on `f(q) = 0` from `q_init` (a square system), `fj`
/// the residual with its Jacobian: a
/// backtracking line search on `|f|`, Levenberg–Marquardt when it fails;
/// returns the root and its residual (max norm) when it reached `tol`.
pub(crate) fn newton<F, J>(
    f: &F,
    fj: &J,
    q_init: &[f64],
    max_iterations: usize,
    tol: f64,
) -> Option<(Vec<f64>, f64)>
where
    F: Fn(&[f64]) -> Option<Vec<f64>>,
    J: Fn(&[f64]) -> Option<(Vec<f64>, DMatrix<f64>)>,
{
    let n = q_init.len();
    let mut p = q_init.to_vec();
    let (mut r, mut jac) = fj(&p)?;
    let r_init = max_abs(&r);
    for it in 0..max_iterations {
        if max_abs(&r) < tol {
            return Some((p, max_abs(&r)));
        }
        // A start that has not gained three digits in fifteen steps is
        // abandoned.
        if it == 15 && max_abs(&r) > 1e-3 * r_init {
            return None;
        }
        let nr = norm2(&r);
        let mut accepted = None;
        if let Some(d) = min_norm_solve(jac.clone(), &r, 1e-14) {
            let mut alpha = 1.0;
            for _ in 0..12 {
                let trial: Vec<f64> = p.iter().zip(&d).map(|(a, b)| a - alpha * b).collect();
                if let Some(rt) = f(&trial)
                    && norm2(&rt) < nr
                {
                    accepted = Some(trial);
                    break;
                }
                alpha *= 0.5;
            }
        }
        if accepted.is_none() {
            // Levenberg–Marquardt: (J^T J + lambda I) d = J^T r.
            let jt = jac.transpose();
            let jtj = &jt * &jac;
            let g = &jt * DVector::from_column_slice(&r);
            let scale = jtj
                .diagonal()
                .iter()
                .fold(0.0f64, |a, &b| a.max(b))
                .max(1e-300);
            let mut lambda = 1e-6 * scale;
            for _ in 0..12 {
                let m = &jtj + DMatrix::identity(n, n) * lambda;
                if let Some(d) = m.lu().solve(&g) {
                    let trial: Vec<f64> = p.iter().zip(d.iter()).map(|(a, b)| a - b).collect();
                    if let Some(rt) = f(&trial)
                        && norm2(&rt) < nr
                    {
                        accepted = Some(trial);
                        break;
                    }
                }
                lambda *= 10.0;
            }
        }
        let Some(next) = accepted else {
            break;
        };
        p = next;
        let (rn, j) = fj(&p)?;
        r = rn;
        jac = j;
    }
    (max_abs(&r) < tol).then(|| (p, max_abs(&r)))
}

/// The accuracy of the shooting's roots, relative to `1 + |goal|` (max
/// norm): the polish's on the flow to rounding, and the final
/// correction's on the exact endpoint.
pub(crate) const ROOT_TOLERANCE: f64 = 1e-13;

/// Corrector iterations per stage of [`shoot`].
const CORRECTOR_ITERATIONS: usize = 12;

/// When [`correct`] gives a start up before its last iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Patience {
    /// Unless the first full step contracts the natural level at all
    /// ([`EAGER_CONTRACTION`]) and the residual has fallen four-fold by the
    /// fourth iteration (the first stage, the whole way at once, from a
    /// start).
    Eager,
    /// Unless every full step contracts the natural level by at least
    /// [`MAX_CONTRACTION`] and the residual has fallen by [`PATIENT_GAIN`]
    /// by the [`PATIENT_STEPS`]th iteration (a continuation stage).
    Patient,
    /// Never: all [`CORRECTOR_ITERATIONS`] iterations (the polish of the
    /// last stage's root on the flow to rounding).
    Polish,
}

/// The step of a patient [`correct`] by which the residual must have
/// fallen by [`PATIENT_GAIN`], or the stage is abandoned (the
/// continuation halves it): a stage that has not gained two digits in
/// eight steps rarely converges in the four left, and a failed stage
/// spends the most integrations.
const PATIENT_STEPS: usize = 8;

/// The gain a patient [`correct`] must have made by [`PATIENT_STEPS`].
const PATIENT_GAIN: f64 = 1e-2;

/// The largest contraction `theta = |J^-1 r(p - d)| / |d|` (the simplified
/// Newton correction after a full step `d = J^-1 r(p)`, against the step)
/// a patient [`correct`] accepts, at any of its full steps (with the
/// current Jacobian, fresh or Broyden's: given up on a Broyden Jacobian
/// too, the shooting spends 14-23 % fewer integrations than when only a
/// fresh one may give a stage up): a continuation stage whose corrector
/// contracts less is too long, and is given up at once (the continuation
/// halves it) rather than after [`PATIENT_STEPS`].
const MAX_CONTRACTION: f64 = 0.8;

/// The largest contraction of the natural level an eager [`correct`]
/// accepts at its first full step: a start from which Newton's first step
/// does not contract it lies outside the region where Newton converges on
/// the whole path, and the continuation takes smaller stages at once. On
/// the 20 bench pairs of each system and 100 fresh ones (seed 12 345) every
/// cost is the same as without the rule, and the first stages that failed
/// for 13 integrations fail for 2 (integrations: `chained:4` and the car 3-7
/// % fewer, `chained:5` 2 %, the rigid body within 1.5 %); of such stages
/// with `theta` in `(1, 2]` none converged without it, with `theta > 2` two of twelve.
const EAGER_CONTRACTION: f64 = 1.0;

/// How far below the tolerance the residual predicted by the polish's
/// last full step (its contraction times the residual) must fall for
/// [`correct`] to take the next step unevaluated ([`Patience::Polish`]):
/// the final correction evaluates the endpoint of the returned controls
/// exactly, so one rounding endpoint of the polish is saved. On 100 fresh
/// pairs per system (seed 12 345) this saves about one endpoint per solve
/// (8 % of an easy rigid-body solve), every cost and endpoint error the
/// same; the final correction needed a second pass on one `chained:4`
/// pair and three `chained:5` pairs (`0.01`: none on `chained:4`, as
/// many on `chained:5`, a third fewer steps saved).
const TRUSTED_GAIN: f64 = 0.1;

/// The factor by which [`shoot`]'s stage grows after two successes in a
/// row. Growth by a quarter, not by doubling: a doubled stage failed
/// often and cost the failed stage and the halved one (integrations on
/// 100 fresh pairs, seed 12 345, `chained:4` / the car / the rigid body,
/// by the growth: 2: 8 697 / 9 127 / 11 072; 1.5: 8 319 / 8 723 /
/// 10 657; 1.25: 7 961 / 8 090 / 10 479; 1.1: 8 207 / 8 331 / 10 882),
/// every cost of those pairs the same; on the 20 bench pairs 7-19 %
/// fewer, every cost the same; on 100 fresh pairs with seed 777 5-10 %
/// fewer, two rigid-body costs and one `chained:5` cost (seed 12 345)
/// lower, none higher.
const STAGE_GROWTH: f64 = 1.25;

/// [`STAGE_GROWTH`] for a staged continuation (from an atlas entry's or
/// a solved lift's goal, its stages solved to the stage accuracy on the
/// Jacobians of [`half_steps`]): doubling. Its path is short and its
/// predictor good, and a failed stage costs less than it did when the
/// growth by a quarter was chosen. Measured against 1.25 on the 960
/// bench and fresh pairs of `chained:4`, the car, `chained:5` and the
/// rigid body: every cost the same; steady bench solves `chained:5` 678.4
/// -> 648.0 M (median pair 24.9, 27.1 -> 23.8, 25.7 M), `chained:4`
/// 160.1 -> 159.7 M, the car 172.8 -> 169.6 M, the rigid body 556.1 ->
/// 550.6 M. Doubling every continuation's stages (and growth by 1.5)
/// reached dearer rigid-body minima on two (one) of those pairs.
const STAGED_GROWTH: f64 = 2.0;

/// The relative move of the costate after which [`shoot`] chooses the
/// cheap flow's step count again ([`HamiltonianFlow::rk_steps`], from
/// half the current count). The count grows with the flow's speed, which
/// is linear in the costate, and the Runge–Kutta error as its fourth
/// power: a quarter's move leaves the cheap flow within about 2.4 times
/// its accuracy, inside the stages' tolerance. Checked after a tenth's
/// move, the choice took 14 % of a `chained:4` solve; after a quarter's,
/// 8-12 % fewer instructions on `chained:4` and car bench pairs (the
/// rigid body's within 0.1 %), every cost of the 80 bench pairs and of
/// 200 fresh ones per system (seeds 12 345 and 777) the same; after a
/// half's or never, car and rigid-body pairs reached other minima.
const RECHECK_MOVE: f64 = 0.25;

/// The factor by which [`shoot`]'s stage shrinks after the eager first
/// stage (the whole way) fails, where later failures halve it. From a
/// start whose first stage fails, the first stage that succeeds is rarely
/// a half or a quarter of the path (9 of the 91 such `chained:4`
/// shootings of 100 fresh pairs, seed 12 345; most succeed at `1/16` to
/// `1/256`), so those two tries are skipped: 8-11 % fewer integrations on
/// the 20 bench pairs and on 200 fresh pairs per system (seeds 12 345 and
/// 777), every cost the same. (Shrinking by 8 at every failure before
/// the first success: 13-25 % fewer, but two of those 880 pairs reached
/// dearer minima, e.g. a `chained:5` pair 67.5 -> 98.0.)
const EAGER_RETREAT: f64 = 8.0;

/// The relative accuracy of the intermediate stages of [`shoot`].
const STAGE_TOLERANCE: f64 = 1e-4;

/// The solved stages the predictor of [`shoot`] interpolates: the
/// parabola through the last three. On the 20 bench pairs of each system
/// it spends 13-25 % fewer integrations than the secant through the last
/// two (the cubic through four: 1-2 % fewer again on the chained systems,
/// 18 % more on the rigid body), every chained cost the same, two rigid
/// costs lower; on 100 fresh pairs per system (seed 12 345) 7-25 % fewer,
/// the costs the same but one lower on the rigid body and one lower, one
/// higher (55.7 to 68.9) on `chained:5`, local minima of their own.
const PREDICTOR_NODES: usize = 3;

/// The value at `at` of the polynomial interpolating `nodes` (`(lambda,
/// p)` with distinct `lambda`), by Lagrange's formula: `p` itself for one
/// node, the secant for two.
fn extrapolate(nodes: &[(f64, &[f64])], at: f64) -> Vec<f64> {
    let dim = nodes.first().map_or(0, |n| n.1.len());
    let mut out = vec![0.0; dim];
    for (i, (li, pi)) in nodes.iter().enumerate() {
        let weight: f64 = nodes
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, (lj, _))| (at - lj) / (li - lj))
            .product();
        for (o, v) in out.iter_mut().zip(pi.iter()) {
            *o += weight * v;
        }
    }
    out
}

/// Stages of [`shoot`] before it gives up (a hard stretch of the path
/// can hold the stage small for a while).
const MAX_STAGES: usize = 200;

/// The smallest stage of [`shoot`] in a first round, as a fraction of the
/// path.
pub(crate) const MIN_STAGE: f64 = 1e-3;

/// The smallest stage of [`shoot`] in a second round, when no start
/// converged in the first: a stretch where the solutions turn fast in the
/// goal (near a fold) is crossed in small stages rather than given up.
pub(crate) const PATIENT_MIN_STAGE: f64 = 1e-6;

/// A round of the shooting: how small its stages may get and how finely
/// its intermediate stages integrate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Round {
    /// The first: stages down to [`MIN_STAGE`]; the intermediate stages on
    /// the cheap flow at half its steps. Their roots need the stage
    /// tolerance [`STAGE_TOLERANCE`] only, and the classical Runge–Kutta
    /// method at half the steps is within about 16 times the cheap flow's
    /// accuracy of the flow ([`CHEAP_TOLERANCE`]: about `1.6e-4`); the last
    /// stage, whose root the polish starts from, takes every step. On the
    /// 20 bench pairs this spends fewer instructions in all (`chained:4`
    /// 673 M to 512 M, the car 650 M to 511 M, the rigid body 1138 M to
    /// 782 M) for the same costs; on 100 fresh pairs per system (seed
    /// 12 345) the costs are the same but one lower (the car), the
    /// integrations 1-3 % more. A quarter of the steps (about 256 times
    /// the cheap tolerance, coarser than the stages) moved the
    /// continuation to dearer minima on 4 of those 300 pairs and failed on
    /// 3 more `chained:5` pairs of 100.
    ///
    /// A start continued from a given point (an atlas entry's goal, a lift
    /// already solved) solves its last stage at the stage accuracy as
    /// well: it starts on the branch of a known root, and the polish
    /// starts from that root (about 16 times farther from the Taylor
    /// flow's) with the fresh Jacobian of the same steps: its first step
    /// leaves about the square of that distance whichever Jacobian it
    /// takes. On the 20 bench pairs `chained:4` 242.4 M to 203.7 M
    /// instructions, the car 257.6 M to 220.5 M, `chained:5` 1 470.1 M to
    /// 1 292.8 M, every cost of the bench and fresh pairs of `chained:4`,
    /// the car, `chained:5` and the rigid body the same, the polish's
    /// rounding endpoints at most 1 % more. Its step count is then chosen
    /// for the stage accuracy ([`STAGE_ACCURACY`]) rather than for the
    /// cheap flow's and halved, which spares the check its largest
    /// integration (steady solves of the bench pairs: `chained:4` 186.0 M
    /// to 177.9 M, the car 202.8 M to 197.6 M, every cost of the 660
    /// bench and fresh pairs the same). The last stage of
    /// any other start keeps every step: at half the steps the rigid
    /// body's eager stage from its first start (fitted to the exact
    /// steering) reached other local minima, dearer on 1 of the 20 bench
    /// pairs (3.77 to 4.59) and on 3 of 200 fresh ones, cheaper on 3.
    First,
    /// The second, when no start converged in the first: stages down to
    /// [`PATIENT_MIN_STAGE`], every stage at the cheap flow's full steps,
    /// twice the starts ([`Round::starts`]).
    Patient,
}

impl Round {
    /// The smallest stage, as a fraction of the path.
    pub(crate) fn min_stage(self) -> f64 {
        match self {
            Round::First => MIN_STAGE,
            Round::Patient => PATIENT_MIN_STAGE,
        }
    }

    /// The deterministic starts ([`other_starts`]) of the round when the
    /// options ask for `starts`: the second round tries twice as many (the
    /// first round's again, with its smaller stages, then as many more on
    /// larger scales). Of 100 fresh `chained:5` pairs (seed 12 345) two
    /// had no start converge in either round with four; with eight
    /// (first round) both converge.
    pub(crate) fn starts(self, starts: usize) -> usize {
        match self {
            Round::First => starts,
            Round::Patient => 2 * starts,
        }
    }

    /// The Runge–Kutta steps of an intermediate stage when the cheap flow
    /// takes `steps`.
    fn stage_steps(self, steps: usize) -> usize {
        match self {
            Round::First => (steps / 2).max(1),
            Round::Patient => steps,
        }
    }
}

/// The work budget of one solve: the flow integrations of the shooting
/// (an endpoint, or an endpoint with its Jacobian, on the cheap or the
/// Taylor flow), counted; once spent, every further integration of the
/// shooting fails.
#[derive(Debug)]
pub(crate) struct Budget {
    used: std::cell::Cell<usize>,
    limit: usize,
}

impl Budget {
    /// A budget of `limit` integrations.
    pub(crate) fn new(limit: usize) -> Self {
        Budget {
            used: std::cell::Cell::new(0),
            limit,
        }
    }

    /// One integration `work`, spent first: `None` (nothing spent, nothing
    /// run) when the budget is exhausted.
    pub(crate) fn spent<T>(&self, work: impl FnOnce() -> Option<T>) -> Option<T> {
        if self.exhausted() {
            return None;
        }
        self.used.set(self.used.get() + 1);
        work()
    }

    /// Whether the budget is spent.
    pub(crate) fn exhausted(&self) -> bool {
        self.used.get() >= self.limit
    }

    /// The integrations spent.
    pub(crate) fn used(&self) -> usize {
        self.used.get()
    }
}

/// Newton's method on `x(t; p) = goal` from `p`, on the first `m =
/// goal.len()` coordinates of `x` and of `p` (the rest of `p` kept): the
/// Jacobian of the
/// variational equations, then Broyden's rank-one updates while they keep
/// working (the true Jacobian again when a step fails), each step `d = J^-1
/// r(p)` backtracked (`p - alpha d`, `alpha` halved up to three times)
/// until the natural level falls: the simplified Newton correction of the
/// trial with the same Jacobian, `J^-1 r(p - alpha d)`, shorter than `(1 -
/// alpha / 4) |d|` (Deuflhard's affine-invariant monotonicity test: unlike
/// `|r|`, it does not depend on the scales of the coordinates, which the
/// chained form's grading makes very different), or a trial that meets
/// `tol`. A start is abandoned early by its [`Patience`]: an eager one that has
/// not reduced the residual four-fold in four iterations, a patient one
/// whose full step, with the current Jacobian (fresh or Broyden's),
/// contracts the natural level by less than [`MAX_CONTRACTION`] (the
/// stage is too long: the continuation halves it)
/// or that has not reduced the residual a hundred-fold in [`PATIENT_STEPS`]; a polish
/// runs all [`CORRECTOR_ITERATIONS`] (an iteration is a backtracked step
/// or, when Broyden's Jacobian fails, a fresh Jacobian). The flow is integrated `by` the
/// Runge–Kutta method or the Taylor series, its fresh Jacobians
/// `jacobian_by` ([`corrector_jacobian`]: `by` itself for Newton on the
/// flow's exact derivative); `start` says what is known at
/// `p` ([`Start`]). Every integration is spent from `budget`. The root, its
/// residual (max norm) when it fell below `tol`, and the last Jacobian.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    p: &[f64],
    tol: f64,
    patience: Patience,
    (by, jacobian_by): (Integrator, Integrator),
    start: Start,
    budget: &Budget,
) -> Option<(Vec<f64>, f64, DMatrix<f64>)> {
    let n = goal.len();
    let residual =
        |x: &[f64]| -> Vec<f64> { x[..n].iter().zip(goal).map(|(a, b)| a - b).collect() };
    let mut p = p.to_vec();
    let endpoint_by = |p: &[f64], by: Integrator| budget.spent(|| flow.endpoint(x0, p, t, by));
    let endpoint = |p: &[f64]| endpoint_by(p, by);
    let jacobian = |p: &[f64]| corrector_jacobian(flow, x0, p, t, (by, jacobian_by), n, budget);
    // The residual at a start with a Jacobian (the polish's, at the cheap
    // root) needs only the accuracy of the step it produces, about the
    // square of the start's error: on the flow to rounding it is the
    // Taylor flow's (`1e-11`), half the steps of a rounding endpoint.
    let first = match by {
        Integrator::Rounding => Integrator::Taylor,
        other => other,
    };
    let (x, mut jac, mut fresh) = match start {
        Start::Near(j) => (endpoint_by(&p, first)?, j, false),
        Start::At(x, j) => (x, j, true),
        Start::Fresh => {
            let (x, j) = jacobian(&p)?;
            (x, j, true)
        }
    };
    let mut r = residual(&x);
    // Below `tol` on the Taylor flow says nothing to rounding: the start's
    // residual on the flow itself then.
    if first != by && max_abs(&r) < tol {
        r = residual(&endpoint(&p)?);
    }
    let err0 = max_abs(&r);
    // The contraction of the polish's last full step.
    let mut trusted: Option<f64> = None;
    for it in 0..CORRECTOR_ITERATIONS {
        let err = max_abs(&r);
        if err < tol {
            return Some((p, err, jac));
        }
        // Newton that has not gained a factor 4 in four steps is far from
        // a root: abandoned (the continuation takes smaller stages). A
        // patient corrector has until its eighth step to gain two digits
        // (and gives up sooner at a full step that contracts too little,
        // below).
        let stalled = match patience {
            Patience::Eager => it == 4 && err > 0.25 * err0,
            Patience::Patient => it == PATIENT_STEPS && err > PATIENT_GAIN * err0,
            Patience::Polish => false,
        };
        if stalled {
            return None;
        }
        let solver = MinNorm::new(jac.clone(), 1e-14)?;
        let d = solver.solve(&r)?;
        let nd = norm2(&d);
        // The polish's last step is taken unevaluated when the last full
        // step's contraction predicts a residual a tenth of `tol` (the
        // final correction evaluates the endpoint exactly anyway).
        if let Some(theta) = trusted.filter(|th| th * err < TRUSTED_GAIN * tol) {
            let q: Vec<f64> = p.iter().zip(&d).map(|(a, b)| a - b).collect();
            return Some((q, theta * err, jac));
        }
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..4 {
            let mut trial = p.clone();
            for (a, b) in trial.iter_mut().zip(&d) {
                *a -= alpha * b;
            }
            if let Some(x) = endpoint(&trial) {
                let rt = residual(&x);
                // The natural level: the simplified Newton correction of
                // the trial (the same Jacobian) against the step's.
                let theta = solver.solve(&rt).map_or(f64::NAN, |db| norm2(&db) / nd);
                let too_little = match patience {
                    Patience::Patient => theta > MAX_CONTRACTION,
                    Patience::Eager => it == 0 && theta > EAGER_CONTRACTION,
                    Patience::Polish => false,
                };
                if too_little && alpha == 1.0 && max_abs(&rt) >= tol {
                    return None;
                }
                // Accepted when the natural level falls enough, or when the
                // trial meets the tolerance (then returned at once).
                if theta < 1.0 - alpha / 4.0 || max_abs(&rt) < tol {
                    if patience == Patience::Polish && alpha == 1.0 {
                        trusted = Some(theta);
                    }
                    accepted = Some((trial, rt, alpha));
                    break;
                }
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((q, rq, alpha)) => {
                // Broyden: J += (dr - J dp) dp^T / |dp|^2, dp = -alpha d.
                let dp = DVector::from_iterator(d.len(), d.iter().map(|v| -alpha * v));
                let dr = DVector::from_iterator(n, rq.iter().zip(&r).map(|(a, b)| a - b));
                let denom = dp.norm_squared();
                if denom > 0.0 {
                    let u = (dr - &jac * &dp) / denom;
                    jac += u * dp.transpose();
                }
                fresh = false;
                p = q;
                r = rq;
            }
            None if fresh => return None,
            None => {
                let (x, j) = jacobian(&p)?;
                r = residual(&x);
                jac = j;
                fresh = true;
            }
        }
    }
    let err = max_abs(&r);
    (err < tol).then_some((p, err, jac))
}

/// What [`correct`] knows at its start `p`.
#[derive(Clone, Debug)]
pub(crate) enum Start {
    /// Nothing: its first integration is the endpoint and Jacobian at `p`.
    Fresh,
    /// A Jacobian of a nearby flow to start from (the polish's, of the
    /// flow the root was solved on): its first integration is the endpoint
    /// at `p`.
    Near(DMatrix<f64>),
    /// The endpoint and the fresh Jacobian at `p` on the corrector's own
    /// flow, integrated before ([`spent_jacobian`]): no integration.
    At(Vec<f64>, DMatrix<f64>),
}

/// The endpoint `x(t; p)` and the Jacobian of its first `n` coordinates in
/// the first `n` of `p`, one integration spent from `budget` (`None` when
/// it is spent or the flow cannot be integrated).
fn spent_jacobian(
    flow: &HamiltonianFlow,
    x0: &[f64],
    p: &[f64],
    t: f64,
    by: Integrator,
    n: usize,
    budget: &Budget,
) -> Option<(Vec<f64>, DMatrix<f64>)> {
    budget
        .spent(|| flow.endpoint_jacobian(x0, p, t, by))
        .map(|(x, j)| (x, j.view((0, 0), (n, n)).into_owned()))
}

/// The endpoint `x(t; p)` of the flow `by` and the Jacobian of its first
/// `n` coordinates in the first `n` of `p` on the flow `jacobian_by`: one
/// integration when they are the same flow ([`spent_jacobian`]), two when
/// not (a corrector whose Jacobian is of a coarser flow, [`half_steps`]).
fn corrector_jacobian(
    flow: &HamiltonianFlow,
    x0: &[f64],
    p: &[f64],
    t: f64,
    (by, jacobian_by): (Integrator, Integrator),
    n: usize,
    budget: &Budget,
) -> Option<(Vec<f64>, DMatrix<f64>)> {
    if jacobian_by == by {
        return spent_jacobian(flow, x0, p, t, by, n, budget);
    }
    let x = budget.spent(|| flow.endpoint(x0, p, t, by))?;
    let (_, j) = spent_jacobian(flow, x0, p, t, jacobian_by, n, budget)?;
    Some((x, j))
}

/// The fewest Runge–Kutta steps of a stage whose Jacobians [`half_steps`]
/// integrates on half of them.
const HALVED_FROM: usize = 8;

/// The flow of the Jacobians of a continuation's stage on the flow `by`:
/// the Runge–Kutta flow at half its steps (from [`HALVED_FROM`]) for the
/// patient stages of a staged continuation (from an atlas entry's or a
/// solved lift's goal, every stage solved at [`STAGE_ACCURACY`]), else
/// `by` itself. A Jacobian of relative error `eps` makes Newton converge
/// linearly, the residual multiplied by about `eps` per iteration,
/// instead of quadratically; at half the steps the fourth-order method's
/// error is about sixteen times the stage flow's ([`STAGE_ACCURACY`]), a
/// few parts in a thousand, which a stage solved only to its own
/// accuracy hardly notices, while the Jacobian, four and a half
/// endpoints' work at the stage's steps, costs half (an endpoint at the
/// stage's steps is integrated beside it, so that the residual is the
/// stage flow's: the root is that flow's, not the coarser one's).
/// Measured: every cost of the 960 bench and fresh pairs of `chained:4`,
/// the car, `chained:5` and the rigid body the same. On the patient
/// stages of every continuation, staged or not, the rigid body reached a
/// dearer minimum on one of those pairs (16.10 instead of 10.12), and on
/// every stage, the eager ones too, on four (two others got cheaper); at
/// a quarter of the steps a car pair took seven times the instructions,
/// at an eighth a `chained:5` pair twenty times.
fn half_steps(by: Integrator, staged: bool, patience: Patience) -> Integrator {
    match by {
        Integrator::RungeKutta(s)
            if staged && patience == Patience::Patient && s >= HALVED_FROM =>
        {
            Integrator::RungeKutta(s / 2)
        }
        _ => by,
    }
}

/// The cheap flow's steps at `(x0, p)` for the relative `accuracy`
/// ([`HamiltonianFlow::rk_steps`], `None`: the Taylor flow) and the first
/// `m` coordinates of the point
/// `x(t; p)` that flow reaches (the endpoint of the step count's own
/// integration; `None` if the flow cannot be integrated).
fn reached(
    flow: &HamiltonianFlow,
    x0: &[f64],
    p: &[f64],
    t: f64,
    m: usize,
    accuracy: f64,
) -> (Option<usize>, Option<Vec<f64>>) {
    match flow.rk_steps(x0, p, t, accuracy, 8) {
        Some((n, z)) => (Some(n), Some(z[..m].to_vec())),
        None => (
            None,
            flow.endpoint(x0, p, t, Integrator::Taylor)
                .map(|z| z[..m].to_vec()),
        ),
    }
}

/// Whether the point a start reaches solves the stage-0 goal `from` to
/// `tol` (max norm): then the start seeds the predictor.
fn seeds(point: Option<&[f64]>, from: &[f64], tol: f64) -> bool {
    point.is_some_and(|x| {
        let r: Vec<f64> = x.iter().zip(from).map(|(a, b)| a - b).collect();
        max_abs(&r) < tol
    })
}

/// The relative accuracy of the cheap flow at the stage steps: the
/// classical Runge–Kutta method at half the steps of [`CHEAP_TOLERANCE`]
/// is about 16 times less accurate ([`Round::First`]).
const STAGE_ACCURACY: f64 = 16.0 * CHEAP_TOLERANCE;

/// Shooting on `x(t; p0) = goal` (the first `goal.len()` coordinates)
/// from `p_init` by continuation in the goal: the goal moves along the segment from `from` (by default the
/// point `p_init` reaches on the cheap flow, [`reached`]) to `goal`, each stage predicted by the parabola
/// through the last three solved stages ([`extrapolate`]; the secant after
/// two) and corrected by Newton's method
/// ([`correct`]) on the cheap Runge–Kutta flow, the stage length grown
/// by [`STAGE_GROWTH`] ([`STAGED_GROWTH`] for a staged continuation)
/// after two successes in a row and halved after a failure
/// ([`EAGER_RETREAT`]-fold after the eager first stage's; down to
/// the `round`'s [`Round::min_stage`], the intermediate stages at its
/// [`Round::stage_steps`], the last one too from a given `from`; a stage
/// retried from the start itself, after the eager stage or the first
/// stages were given up, starts from the endpoint and Jacobian of the try
/// before it, [`Start::At`]; the Jacobians of a staged continuation's
/// patient stages on half the stage's steps, [`half_steps`]); the last stage's
/// root is polished on the Taylor flow to rounding
/// ([`Integrator::Rounding`], [`Patience::Polish`]: no early give-up), from
/// a fresh Jacobian at that root of the flow it was solved on. The root, its residual
/// (max norm) when it reached `tol`, and the last Jacobian of the endpoint
/// in the costate (the polish's, Broyden updates included).
#[allow(clippy::too_many_arguments)]
pub(crate) fn shoot(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    start: (&[f64], Option<&[f64]>),
    tol: f64,
    round: Round,
    budget: &Budget,
) -> Option<(Vec<f64>, f64, DMatrix<f64>)> {
    let root = continuation(flow, x0, goal, t, start, tol, round, budget)?;
    polish(flow, x0, goal, t, root, tol, budget)
}

/// The last stage's root of [`continuation`] on the cheap flow.
#[derive(Clone, Debug)]
pub(crate) struct CheapRoot {
    /// The costate.
    pub(crate) p: Vec<f64>,
    /// Its residual (max norm) on the flow it was solved on.
    pub(crate) err: f64,
    /// The corrector's last Jacobian.
    pub(crate) jacobian: DMatrix<f64>,
    /// The step count of that flow ([`Integrator::cheap`]): the cheap
    /// flow's, or the round's stage steps ([`Round::First`]).
    pub(crate) steps: Option<usize>,
}

/// The polish of [`shoot`]: the cheap root as it is when `tol` is loose
/// (the cheap flow is within `10 CHEAP_TOLERANCE (1 + |goal|)` of the
/// Taylor flow), else Newton on the flow to rounding from the fresh
/// Jacobian at the root of the flow it was solved on.
pub(crate) fn polish(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    root: CheapRoot,
    tol: f64,
    budget: &Budget,
) -> Option<(Vec<f64>, f64, DMatrix<f64>)> {
    let cheap_tol = 10.0 * CHEAP_TOLERANCE * (1.0 + max_abs(goal));
    let CheapRoot {
        p,
        err,
        jacobian,
        steps,
    } = root;
    if err < tol && tol >= cheap_tol {
        return Some((p, err, jacobian));
    }
    // The polish, on the flow to rounding, starts from the Jacobian of the
    // flow the root was solved on, fresh at the root (the corrector's
    // last, Broyden-updated along its path, is a few percent off: the
    // polish contracted 30-fold per iteration from it, 1e4-fold from a
    // fresh one, and spent five rounding endpoints instead of three).
    let by = Integrator::cheap(steps);
    let fresh = spent_jacobian(flow, x0, &p, t, by, goal.len(), budget).map(|(_, j)| j);
    correct(
        flow,
        x0,
        goal,
        t,
        &p,
        tol,
        Patience::Polish,
        (Integrator::Rounding, Integrator::Rounding),
        Start::Near(fresh.unwrap_or(jacobian)),
        budget,
    )
}

/// The continuation of [`shoot`], up to its last stage's root on the
/// cheap flow (to `max(tol, 10 CHEAP_TOLERANCE (1 + |goal|))`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn continuation(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    (p_init, from): (&[f64], Option<&[f64]>),
    tol: f64,
    round: Round,
    budget: &Budget,
) -> Option<CheapRoot> {
    let scale = 1.0 + max_abs(goal);
    let stage_tol = STAGE_TOLERANCE * scale;
    // The point `p_init` reaches on the cheap flow at its own steps: the
    // stage-0 goal by default; `p_init` seeds the predictor only if it
    // solves stage 0.
    // The cheap flow's root, then polished by the Taylor flow.
    let cheap_tol = 10.0 * CHEAP_TOLERANCE * scale;
    // A start continued from a given point (an atlas entry's goal, a lift
    // already solved) solves every stage, the last too, at the stage
    // accuracy, its step count chosen for it (see [`Round::First`]); not
    // for a loose `tol` (the root is returned unpolished).
    let staged = from.is_some() && round == Round::First && tol < cheap_tol;
    let accuracy = if staged {
        STAGE_ACCURACY
    } else {
        CHEAP_TOLERANCE
    };
    let (mut steps, point) = reached(flow, x0, p_init, t, goal.len(), accuracy);
    let (from, mut seeded) = match from {
        Some(f) => (f.to_vec(), seeds(point.as_deref(), f, stage_tol)),
        None => (point?, true),
    };
    let mut p = p_init.to_vec();
    let (mut lambda, mut dl) = (0.0f64, 1.0f64);
    // The solved stages before `(lambda, p)`, oldest first, at most
    // `PREDICTOR_NODES - 1`: the predictor's other nodes.
    let mut solved: Vec<(f64, Vec<f64>)> = Vec::new();
    // The costate at which `steps` was chosen.
    let mut checked = p_init.to_vec();
    // The stage grows after two successes in a row.
    let mut grow = true;
    // The costate, flow and start (endpoint and Jacobian) of the last
    // stage started from `p` with no solved stage before it. Keyed by the
    // endpoints' flow alone: a retry reuses the Jacobian whatever flow it
    // was integrated on (the eager stage's full-step one serves the
    // patient stage after it, whose own would be on half the steps).
    let mut at_p: Option<(Vec<f64>, Integrator, Start)> = None;
    for _ in 0..MAX_STAGES {
        if budget.exhausted() {
            return None;
        }
        let next = (lambda + dl).min(1.0);
        let last = next >= 1.0;
        let g: Vec<f64> = from
            .iter()
            .zip(goal)
            .map(|(a, b)| if last { *b } else { a + next * (b - a) })
            .collect();
        // The first stage, the whole way at once, is Newton from the start:
        // abandoned early when it is not converging.
        let patience = if last && lambda == 0.0 {
            Patience::Eager
        } else {
            Patience::Patient
        };
        // The cheap flow's steps (chosen again when the costate has moved
        // by a quarter, RECHECK_MOVE), the Taylor flow when it would need
        // too many.
        let moved = relative_distance(&p, &checked) > RECHECK_MOVE;
        if moved {
            // From half the current count: it may fall as well as rise.
            let from = steps.map_or(8, |n| n / 2);
            steps = flow.rk_steps(x0, &p, t, accuracy, from).map(|(n, _)| n);
            checked = p.clone();
        }
        let stage = if last { tol.max(cheap_tol) } else { stage_tol };
        // The predictor along the path of solutions: the parabola through
        // the last three solved stages (the secant after two).
        let nodes: Vec<(f64, &[f64])> = std::iter::once((lambda, &p[..]))
            .chain(solved.iter().rev().map(|(l, q)| (*l, &q[..])))
            .collect();
        let guess = extrapolate(&nodes, next);
        // The intermediate stages of the cheap flow at the round's stage
        // steps; a staged continuation's steps are its stages' already.
        let stage_steps = steps.map(|s| {
            if staged || last {
                s
            } else {
                round.stage_steps(s)
            }
        });
        let by = Integrator::cheap(stage_steps);
        // With no solved stage before it, the guess is `p` itself: a stage
        // retried from there (the eager stage given up, the stage halved)
        // starts from the endpoint and Jacobian of the try before it (a
        // start whose Jacobian cannot be integrated fails the stage).
        let flows = (by, half_steps(by, staged, patience));
        let start = if solved.is_empty() {
            let cached = at_p.take().filter(|(q, b, _)| *q == p && *b == by);
            let known = cached.map(|(.., s)| s).or_else(|| {
                corrector_jacobian(flow, x0, &p, t, flows, goal.len(), budget)
                    .map(|(x, j)| Start::At(x, j))
            });
            at_p = known.clone().map(|s| (p.clone(), by, s));
            known
        } else {
            Some(Start::Fresh)
        };
        let cr = start.and_then(|start| {
            correct(
                flow, x0, &g, t, &guess, stage, patience, flows, start, budget,
            )
        });
        match cr {
            Some((q, err, jac)) => {
                if last {
                    return Some(CheapRoot {
                        p: q,
                        err,
                        jacobian: jac,
                        steps: stage_steps,
                    });
                }
                let root = std::mem::replace(&mut p, q);
                if seeded {
                    if solved.len() + 1 == PREDICTOR_NODES {
                        solved.remove(0);
                    }
                    solved.push((lambda, root));
                }
                seeded = true;
                lambda = next;
                if grow {
                    let growth = if staged { STAGED_GROWTH } else { STAGE_GROWTH };
                    dl = (growth * dl).min(1.0);
                }
                grow = true;
            }
            None => {
                grow = false;
                dl /= if patience == Patience::Eager {
                    EAGER_RETREAT
                } else {
                    2.0
                };
                if dl < round.min_stage() {
                    return None;
                }
            }
        }
    }
    None
}

/// The endpoint of `controls` from `x0` by the exact propagation: the
/// Wei–Norman system integrated by polynomial quadratures segment by
/// segment (Fourier segments through [`LieSystem::solve`]), then
/// `x = Phi(-v, x0)`.
pub(crate) fn exact_endpoint(
    ls: &LieSystem,
    x0: &[f64],
    controls: &Controls,
) -> Result<Vec<f64>, SystemError> {
    Ok(ls.point(&exact_v(ls, controls)?, x0))
}

/// The Wei–Norman `v(T)` of `controls` (see [`exact_endpoint`]).
fn exact_v(ls: &LieSystem, controls: &Controls) -> Result<Vec<f64>, SystemError> {
    let d = ls.algebra().dim();
    let mut v = vec![0.0; d];
    for seg in controls.segments() {
        let polys: Option<Vec<UPoly>> = seg
            .inputs()
            .iter()
            .map(|u| u.poly().map(|c| UPoly::new(c.to_vec())))
            .collect();
        let Some(polys) = polys else {
            let t = controls.total_time();
            return Ok(ls.solve_v(controls, &[t])?.remove(0));
        };
        let vs = ls.quadratures()?.segment(&v, &polys)?;
        v = vs.iter().map(|q| q.eval(seg.duration())).collect();
    }
    Ok(v)
}

/// `controls` slowed or sped up to last `t` (`u(s / sigma) / sigma`),
/// polynomial segments only.
pub(crate) fn rescale(controls: &Controls, t: f64) -> Option<Controls> {
    let sigma = t / controls.total_time();
    let segs = controls
        .segments()
        .iter()
        .map(|seg| {
            let inputs = seg
                .inputs()
                .iter()
                .map(|u| {
                    u.poly().map(|c| {
                        Input::Poly(UPoly::new(
                            c.iter()
                                .enumerate()
                                .map(|(j, a)| a / sigma.powi(j as i32 + 1))
                                .collect(),
                        ))
                    })
                })
                .collect::<Option<Vec<_>>>()?;
            Some(ControlSegment::new(seg.duration() * sigma, inputs))
        })
        .collect::<Option<Vec<_>>>()?;
    Controls::new(segs, controls.kind()).ok()
}

/// The rows `<Q(t) e_j, X_i(x(t))>` (over `j`) at 9 times per segment of
/// the polynomial controls `u`, `Q(t)` the linear adjoint transport
/// `p' = -sum_i u_i DX_i(x)^T p` from `Q(0) = I` along the trajectory of
/// `u` from `x0`, and the values `u_i(t)`. As `Q(t) = Phi(t, 0)^(-T)`, the
/// rows span the differential of the endpoint map in the controls
/// (pulled back by `Phi(T, 0)`).
pub(crate) fn transport_rows(
    flow: &HamiltonianFlow,
    x0: &[f64],
    u: &Controls,
) -> Option<(DMatrix<f64>, Vec<f64>)> {
    let (n, k) = (flow.n(), flow.k());
    let degree = u.degree()?;
    let ode = flow.transport(degree);
    const SAMPLES: usize = 8;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rhs: Vec<f64> = Vec::new();
    let mut x = x0.to_vec();
    let mut pm = DMatrix::<f64>::identity(n, n);
    for seg in u.segments() {
        let h = seg.duration();
        let times: Vec<f64> = (0..=SAMPLES)
            .map(|m| h * m as f64 / SAMPLES as f64)
            .collect();
        let mut w = Vec::new();
        for inp in seg.inputs() {
            let c = inp.poly()?;
            let mut fact = 1.0;
            for j in 0..=degree {
                if j > 0 {
                    fact *= j as f64;
                }
                w.push(c.get(j).copied().unwrap_or(0.0) * fact);
            }
        }
        // One run: the state, the transport by columns, the inputs.
        let z0: Vec<f64> = x.iter().chain(pm.as_slice()).chain(&w).copied().collect();
        // The state and the transport (not the inputs' coefficients).
        let run = ode.sample(&z0, &times, 0..n + n * n)?;
        for (zm, &tm) in run.iter().zip(&times) {
            let b = flow.inputs_at(&zm[..n]);
            let qm = DMatrix::from_column_slice(n, n, &zm[n..n + n * n]);
            // Row `j` of `Q^T X_i` is `<Q e_j, X_i>`.
            let qb = qm.transpose() * &b;
            for i in 0..k {
                rows.push(qb.column(i).iter().copied().collect());
                rhs.push(seg.inputs()[i].eval(tm));
            }
        }
        let end = &run[SAMPLES];
        x = end[..n].to_vec();
        pm.copy_from_slice(&end[n..n + n * n]);
    }
    let a = DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c]);
    Some((a, rhs))
}

/// A start fitted to polynomial controls `u` (lasting the horizon): the
/// costate `p0` whose linear transport along the trajectory of `u` gives
/// `<p(t), X_i(x(t))>` closest to `u_i(t)` in least squares.
pub(crate) fn fit_start(flow: &HamiltonianFlow, x0: &[f64], u: &Controls) -> Option<Vec<f64>> {
    let (a, rhs) = transport_rows(flow, x0, u)?;
    let sol = min_norm_solve(a.clone(), &rhs, 1e-14)?;
    sol.iter().all(|v| v.is_finite()).then_some(sol)
}

/// The start of the problem projected on the Heisenberg quotient
/// `g / span(a_4, ..)`, for a system in chained form: there the
/// coordinates `(x_1, x_2, x_3)` are those of the quotient, with
/// `x_3' = x_2 u_1`, so that the Brockett coordinate `z' = x_1 u_2 -
/// x_2 u_1` of the same planar curve changes by `Delta(x_1 x_2) - 2 Delta
/// x_3`; Dido's arc to that goal gives `mu_1, mu_2` (its initial velocity)
/// and `mu_3 = omega / c` (its turning rate `omega`, `[a_1, a_2] = c
/// a_3`), the higher momenta zero. With `mu_(>= 4) = 0` the Lie–Poisson
/// equation keeps them zero and `mu_3` constant: the start is an exact
/// extremal reaching the goal's `(x_1, x_2, x_3)`, only the higher
/// coordinates left to the continuation.
pub(crate) fn heisenberg_start(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    round: Round,
    budget: &Budget,
) -> Option<Vec<f64>> {
    let c = flow.chained()?;
    let dz = goal[0] * goal[1] - x0[0] * x0[1] - 2.0 * (goal[2] - x0[2]);
    let arc = super::heisenberg::dido(&[x0[0], x0[1], 0.0], &[goal[0], goal[1], dz], t);
    let (s, co) = arc.heading.sin_cos();
    let mut mu = vec![0.0; flow.d()];
    mu[0] = arc.speed * co;
    mu[1] = arc.speed * s;
    mu[2] = arc.omega / c;
    let mut p = flow.costate_of(x0, &mu);
    if !p.iter().all(|v| v.is_finite()) {
        return None;
    }
    // `a_j` is a multiple of `d_j` for `j >= 3`: `mu_j = 0` is `p_j = 0`,
    // set exactly (not to the rounding of the least squares).
    p[3..].iter_mut().for_each(|v| *v = 0.0);
    // The tower of quotients: the quotient of chained form by its top
    // coordinate fields `a_(m+1), ..` is chained form on the first `m`
    // coordinates, and an extremal of the quotient is one of the whole
    // with `mu_(m+1) = .. = 0`, i.e. `p_(m+1) = .. = 0` (`a_j` is a
    // multiple of `d_j` for `j >= 3`); so the quotients on `m = 4, ..,
    // n - 1` coordinates are solved in turn (shooting on `p_1..p_m`, each
    // from the last), the whole left to the caller's shooting.
    let tol = STAGE_TOLERANCE * (1.0 + max_abs(goal));
    for m in 4..goal.len() {
        p = shoot(flow, x0, &goal[..m], t, (&p, None), tol, round, budget)?.0;
    }
    Some(p)
}

/// The deterministic starts besides the fitted one: the costate whose
/// controls at `t = 0` are the mean velocity of the inputs' coordinates,
/// then pseudo-random costates on growing scales.
pub(crate) fn other_starts(
    flow: &HamiltonianFlow,
    x0: &[f64],
    goal: &[f64],
    t: f64,
    count: usize,
) -> Vec<Vec<f64>> {
    let (n, d) = (flow.n(), flow.d());
    let span = 1.0 + max_abs(&goal.iter().zip(x0).map(|(a, b)| a - b).collect::<Vec<_>>());
    let b0 = flow.basis_at(x0);
    let mut mu = vec![0.0; d];
    for i in 0..flow.k() {
        // The input field's component along the coordinate it moves most.
        let (l, _) = (0..n).fold((0, 0.0f64), |acc, l| {
            if b0[(l, i)].abs() > acc.1 {
                (l, b0[(l, i)].abs())
            } else {
                acc
            }
        });
        mu[i] = (goal[l] - x0[l]) / t;
    }
    let mut out = vec![flow.costate_of(x0, &mu)];
    let mut rng = SeededRng::from_state(0x5EED_0F09_713A_0001);
    for s in 1..count {
        let scale = span * (1.0 + s as f64) / t;
        let mu: Vec<f64> = (0..d).map(|_| rng.uniform(-1.0, 1.0) * scale).collect();
        out.push(flow.costate_of(x0, &mu));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimal::extremal::tests::chained_flow as flow;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// The predictor reproduces every polynomial of degree below its
        /// number of nodes (a parabola through three, exactly up to
        /// rounding), at distinct nodes and any point.
        #[test]
        fn the_predictor_interpolates_polynomials(
            coefficients in prop::collection::vec(prop::collection::vec(-2.0f64..2.0, 3), 1..4),
            gaps in prop::collection::vec(0.01f64..0.5, 3),
            at in -1.0f64..2.0,
        ) {
            // Nodes `lambda_0 > lambda_1 > ..` (the current stage first),
            // the degree one below their number.
            let m = coefficients.len();
            let lambdas: Vec<f64> = (0..m).map(|i| 1.0 - gaps[..i].iter().sum::<f64>()).collect();
            let poly = |l: f64| -> Vec<f64> {
                (0..3)
                    .map(|c| (0..m).map(|k| coefficients[k][c] * l.powi(k as i32)).sum())
                    .collect()
            };
            let values: Vec<Vec<f64>> = lambdas.iter().map(|&l| poly(l)).collect();
            let nodes: Vec<(f64, &[f64])> =
                lambdas.iter().zip(&values).map(|(&l, v)| (l, &v[..])).collect();
            let got = extrapolate(&nodes, at);
            let want = poly(at);
            // The interpolation's amplification of rounding: the Lebesgue
            // function at `at`, at most `(3 / 0.01)^2` here.
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() < 1e-9 * (1.0 + w.abs()), "{got:?} vs {want:?}");
            }
        }

        /// Dido's arc on the Heisenberg quotient is an exact extremal of
        /// chained:4 with `p_4 = 0` (so `mu_4 = 0` along it) that reaches
        /// the goal's first three coordinates.
        #[test]
        fn the_heisenberg_start_reaches_the_quotient_goal(
            x0 in prop::collection::vec(-1.0..1.0f64, 4),
            x1 in prop::collection::vec(-1.0..1.0f64, 4),
            t in 0.5..2.0f64,
        ) {
            let f = flow(4);
            let p = heisenberg_start(&f, &x0, &x1, t, Round::First, &Budget::new(usize::MAX)).unwrap();
            prop_assert_eq!(p[3], 0.0);
            let z = f.endpoint(&x0, &p, t, Integrator::Taylor).unwrap();
            for l in 0..3 {
                prop_assert!((z[l] - x1[l]).abs() < 1e-8 * (1.0 + x1[l].abs()), "{:?} vs {:?}", z, x1);
            }
            prop_assert!(z[4 + 3].abs() < 1e-12, "p_4 stays zero: {}", z[4 + 3]);
        }

        /// The polish of [`shoot`]: from a costate `1e-5` off a root of
        /// the flow to rounding (as a root of the cheap flow is), Newton
        /// on the flow to rounding from the cheap flow's fresh Jacobian
        /// there contracts the residual at least a thousand-fold per
        /// iteration, so it meets the root tolerance within three
        /// iterations (at most four endpoints: the start's and three
        /// trials, the last step taken unevaluated when the contraction
        /// predicts it well below the tolerance), and the returned root
        /// meets it on the flow to rounding, or (when that prediction
        /// fell short) one more Newton step does. From `16e-5` off (a
        /// root at the stage steps, [`Round::First`]), with the Jacobian
        /// at the stage steps, it takes at most a fourth iteration.
        #[test]
        fn the_polish_from_a_fresh_cheap_jacobian_takes_three_iterations(
            x0 in prop::collection::vec(-1.0..1.0f64, 4),
            root in prop::collection::vec(-2.0..2.0f64, 4),
            off in prop::collection::vec(-1.0..1.0f64, 4),
            stage_steps in any::<bool>(),
        ) {
            let (f, t) = (flow(4), 1.0);
            let (scale, endpoints) = if stage_steps { (16e-5, 5) } else { (1e-5, 4) };
            let goal = f.endpoint(&x0, &root, t, Integrator::Rounding).unwrap()[..4].to_vec();
            let q: Vec<f64> = root.iter().zip(&off).map(|(r, o)| r + scale * o * (1.0 + r.abs())).collect();
            let steps = f.rk_steps(&x0, &q, t, CHEAP_TOLERANCE, 8).map(|(n, _)| n);
            // The Jacobian of the flow the root was solved on.
            let steps = steps.map(|s| if stage_steps { Round::First.stage_steps(s) } else { s });
            let (_, jac) = f.endpoint_jacobian(&x0, &q, t, Integrator::cheap(steps)).unwrap();
            let jac = jac.view((0, 0), (4, 4)).into_owned();
            // A well-conditioned root (near an abnormal or a conjugate
            // point the cheap flow's error is amplified).
            let (_, exact) = f.endpoint_jacobian(&x0, &root, t, Integrator::Rounding).unwrap();
            let sv = exact.view((0, 0), (4, 4)).into_owned().singular_values();
            let cond = sv.max() / sv.min();
            prop_assume!(cond < 1e3);
            let tol = ROOT_TOLERANCE * (1.0 + max_abs(&goal));
            let budget = Budget::new(usize::MAX);
            let r = correct(&f, &x0, &goal, t, &q, tol, Patience::Polish, (Integrator::Rounding, Integrator::Rounding), Start::Near(jac), &budget);
            let Some((p, _, _)) = r else {
                return Err(TestCaseError::fail("the polish failed"));
            };
            prop_assert!(budget.used() <= endpoints, "{} endpoints", budget.used());
            let miss_at = |p: &[f64]| {
                let z = f.endpoint(&x0, p, t, Integrator::Rounding).unwrap();
                let r: Vec<f64> = z[..4].iter().zip(&goal).map(|(a, b)| a - b).collect();
                (max_abs(&r), r)
            };
            let (miss, r) = miss_at(&p);
            if miss >= tol {
                // The last step, taken unevaluated on the contraction's
                // prediction, fell short (a seeded case: 1.7 tol): then the
                // next Newton step, the final correction's first pass on the
                // exact endpoint, meets it.
                let (_, j) = f.endpoint_jacobian(&x0, &p, t, Integrator::Rounding).unwrap();
                let d = crate::svd::min_norm_solve(j.view((0, 0), (4, 4)).into_owned(), &r, 1e-14).unwrap();
                let next: Vec<f64> = p.iter().zip(d.iter()).map(|(a, b)| a - b).collect();
                let (after, _) = miss_at(&next);
                prop_assert!(after < tol, "the root misses the goal by {miss:e}, then {after:e} (tol {tol:e})");
            }
        }
    }

    /// The predictor's seed: the point a costate reaches is solved by it
    /// (on the cheap flow, within its accuracy of the Taylor flow's), the
    /// start itself (the x0 fallback's chord) is not, nor anything by a
    /// costate that cannot be integrated.
    #[test]
    fn only_a_root_seeds_the_predictor() {
        let f = flow(4);
        let (x0, t) = ([0.1, -0.2, 0.3, 0.1], 1.0);
        let goal = [0.2, -0.1, 0.35, 0.15];
        let p = other_starts(&f, &x0, &goal, t, 1).remove(0);
        let (steps, point) = reached(&f, &x0, &p, t, 4, CHEAP_TOLERANCE);
        assert!(steps.is_some());
        let point = point.unwrap();
        let taylor = f.endpoint(&x0, &p, t, Integrator::Taylor).unwrap()[..4].to_vec();
        assert!(seeds(
            Some(&point),
            &taylor,
            2.0 * CHEAP_TOLERANCE * (1.0 + max_abs(&taylor))
        ));
        assert!(!seeds(Some(&point), &x0, 1e-3));
        let (_, nan) = reached(&f, &x0, &[f64::NAN; 4], t, 4, CHEAP_TOLERANCE);
        assert!(!seeds(nan.as_deref(), &taylor, 1e-3));
    }

    /// The smallest stage matters: on a `chained:5` pair like the bench's
    /// (the ninth of its seeded pairs), `shoot` from the fourth start (the
    /// third pseudo-random one) fails with the first round's smallest stage
    /// ([`MIN_STAGE`]) and reaches the goal with the second round's
    /// ([`PATIENT_MIN_STAGE`]).
    #[test]
    fn the_second_round_solves_what_the_first_gives_up() {
        let f = flow(5);
        let mut rng = SeededRng::from_state(0x0971_3A1B_5EED_0001);
        let mut pairs = (0..9).map(|_| {
            let x0: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let x1: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
            (x0, x1)
        });
        let (x0, x1) = pairs.nth(8).unwrap();
        let t = 1.0;
        let start = other_starts(&f, &x0, &x1, t, 4).remove(3);
        let tol = 1e-13 * (1.0 + max_abs(&x1));
        let run = |round| {
            let budget = Budget::new(100_000);
            let r = shoot(&f, &x0, &x1, t, (&start, None), tol, round, &budget);
            (r, budget.used())
        };
        let (first, work) = run(Round::First);
        assert!(
            first.is_none(),
            "solved in the first round ({work} integrations)"
        );
        let (second, _) = run(Round::Patient);
        let (p, err, _) = second.expect("the second round solves it");
        assert!(err < tol);
        // The root is polished on the flow to rounding.
        let z = f.endpoint(&x0, &p, t, Integrator::Rounding).unwrap();
        for l in 0..5 {
            assert!((z[l] - x1[l]).abs() < 1e-12, "{z:?} vs {x1:?}");
        }
    }

    /// The last stage of a continuation from a given point (an atlas
    /// entry's goal) is solved on the step count of the stage accuracy,
    /// that of a start from elsewhere on the cheap flow's
    /// ([`Round::First`]): each root's residual is that of the flow it
    /// names (the polish's fresh Jacobian is that flow's), bit for bit,
    /// and the counts are those chosen at the start (a near goal: the
    /// costate moves too little to choose again).
    #[test]
    fn a_continuation_from_a_given_point_ends_at_the_stage_steps() {
        let f = flow(4);
        let (x0, t) = ([0.1, -0.2, 0.3, 0.1], 1.0);
        let (from, goal) = ([0.2, -0.1, 0.35, 0.15], [0.25, -0.15, 0.3, 0.2]);
        let tol = ROOT_TOLERANCE * (1.0 + max_abs(&goal));
        // A root at `from`, as an atlas entry's is.
        let p = solved_costate(&x0, &from);
        let residual = |root: &CheapRoot, steps: usize| {
            let z = f
                .endpoint(&x0, &root.p, t, Integrator::RungeKutta(steps))
                .unwrap();
            let r: Vec<f64> = z[..4].iter().zip(&goal).map(|(a, b)| a - b).collect();
            max_abs(&r)
        };
        let [given, elsewhere] = [true, false].map(|given| {
            let budget = Budget::new(usize::MAX);
            let start = (&p[..], given.then_some(&from[..]));
            let root = continuation(&f, &x0, &goal, t, start, tol, Round::First, &budget).unwrap();
            assert_eq!(
                root.err,
                residual(&root, root.steps.unwrap()),
                "given: {given}"
            );
            root
        });
        let count = |accuracy| f.rk_steps(&x0, &p, t, accuracy, 8).map(|(n, _)| n);
        assert_eq!(given.steps, count(STAGE_ACCURACY));
        assert_eq!(elsewhere.steps, count(CHEAP_TOLERANCE));
        assert!(given.steps < elsewhere.steps);
    }

    /// The initial costate of the minimum-energy extremal of `chained:4`
    /// from `x0` to `goal` over `[0, 1]`.
    fn solved_costate(x0: &[f64], goal: &[f64]) -> Vec<f64> {
        let chained = crate::Chained::new(4).unwrap();
        let steerer = crate::OptimalSteerer::new(&chained).unwrap();
        steerer
            .steer(x0, goal, &Default::default())
            .unwrap()
            .costate0
    }

    /// A patient [`correct`] of the problem `(x0, goal, t)` from `p` on
    /// the `flows` of its endpoints and Jacobians, and the integrations
    /// it spent.
    fn patient(
        f: &HamiltonianFlow,
        (x0, goal, t): (&[f64], &[f64], f64),
        p: &[f64],
        tol: f64,
        flows: (Integrator, Integrator),
        start: Start,
    ) -> (Option<crate::optimal::Polished>, usize) {
        let budget = Budget::new(10_000);
        let r = correct(
            f,
            x0,
            goal,
            t,
            p,
            tol,
            Patience::Patient,
            flows,
            start,
            &budget,
        );
        (r, budget.used())
    }

    /// A corrector started from the endpoint and Jacobian integrated
    /// before it ([`Start::At`], the continuation's retry from its start)
    /// takes the fresh start's iterates bit for bit and spends one
    /// integration fewer, on a goal it reaches and on one it gives up.
    #[test]
    fn a_start_at_its_jacobian_is_the_fresh_start() {
        let f = flow(4);
        let (x0, t) = ([0.1, -0.2, 0.3, 0.1], 1.0);
        let by = Integrator::RungeKutta(32);
        // The root of a solved problem, as an atlas entry's is.
        let from = [0.2, -0.1, 0.35, 0.15];
        let p = solved_costate(&x0, &from);
        let near: Vec<f64> = from.iter().map(|v| v + 1e-4).collect();
        for (goal, converges) in [(near, true), (vec![1.0, -1.0, 3.0, -4.0], false)] {
            let run = |start| patient(&f, (&x0, &goal, t), &p, 1e-10, (by, by), start);
            let (fresh, spent) = run(Start::Fresh);
            let (x, j) = spent_jacobian(&f, &x0, &p, t, by, 4, &Budget::new(1)).unwrap();
            let (at, spent_at) = run(Start::At(x, j));
            assert_eq!(fresh.is_some(), converges, "{goal:?} {spent}");
            assert_eq!(fresh, at);
            assert_eq!(spent_at + 1, spent);
        }
    }

    /// A patient corrector whose Jacobians are the Runge–Kutta flow's at
    /// half its steps ([`half_steps`]) reaches the root of the one on the
    /// flow's exact derivative: both residuals on the flow itself below
    /// the tolerance, the roots within the conditioning of that (they
    /// would be `1e-6` apart were the residual read on the coarser
    /// flow), on goals `1e-4` to `1e-2` from a solved one; the half-step
    /// flow is taken only for a staged continuation's patient stages.
    #[test]
    fn a_corrector_on_the_half_step_jacobian_reaches_the_same_root() {
        let f = flow(4);
        let (x0, t) = ([0.1, -0.2, 0.3, 0.1], 1.0);
        let by = Integrator::RungeKutta(32);
        let half = half_steps(by, true, Patience::Patient);
        assert_eq!(half, Integrator::RungeKutta(16));
        assert_eq!(half_steps(by, false, Patience::Patient), by);
        assert_eq!(half_steps(by, true, Patience::Eager), by);
        assert_eq!(
            half_steps(Integrator::RungeKutta(4), true, Patience::Patient),
            Integrator::RungeKutta(4)
        );
        let from = [0.2, -0.1, 0.35, 0.15];
        let p = solved_costate(&x0, &from);
        let tol = 1e-10;
        for s in [1e-4, 1e-3, 1e-2] {
            let goal: Vec<f64> = from
                .iter()
                .zip([1.0, -1.0, 1.0, 1.0])
                .map(|(v, d)| v + s * d)
                .collect();
            let run = |flows| {
                patient(&f, (&x0, &goal, t), &p, tol, flows, Start::Fresh)
                    .0
                    .expect("a stage near a solved goal converges")
            };
            let (exact, e_exact, _) = run((by, by));
            let (halved, e_half, _) = run((by, half));
            let x = f.endpoint(&x0, &halved, t, by).unwrap();
            let r: Vec<f64> = x[..4].iter().zip(&goal).map(|(a, b)| a - b).collect();
            assert!(
                e_exact < tol && e_half < tol && max_abs(&r) < tol,
                "{s}: {e_exact} {e_half}"
            );
            let d: Vec<f64> = exact.iter().zip(&halved).map(|(a, b)| a - b).collect();
            assert!(
                max_abs(&d) <= 1e-8 * (1.0 + max_abs(&exact)),
                "{s}: {}",
                max_abs(&d)
            );
        }
    }

    /// A patient corrector gives up only short of the tolerance. The
    /// iterates of one run do not depend on `tol` (it only ends the run),
    /// so its residuals are walked record by record (each run's `tol` the
    /// last residual returned). On a `chained:4` start far from a goal,
    /// the run with `tol = 0` gives up (integrations bounded by eight
    /// backtracked steps), and the last record is the residual of the
    /// trial it gave up at, accepted and returned after the same
    /// integrations though it has not fallen a hundred-fold.
    #[test]
    fn a_patient_corrector_gives_up_only_short_of_the_tolerance() {
        let f = flow(4);
        let (x0, t) = ([0.0; 4], 1.0);
        let goal = [1.0, -1.0, 3.0, -4.0];
        let start = other_starts(&f, &x0, &goal, t, 3).remove(2);
        let run = |tol: f64| {
            let (r, used) = patient(
                &f,
                (&x0, &goal, t),
                &start,
                tol,
                (Integrator::RungeKutta(32), Integrator::RungeKutta(32)),
                Start::Fresh,
            );
            (r.map(|(_, e, _)| e), used)
        };
        let (stalled, used) = run(0.0);
        assert!(stalled.is_none());
        // The first Jacobian, then per step one endpoint per trial (four)
        // and at most one fresh Jacobian.
        assert!(used <= 1 + PATIENT_STEPS * 5, "{used}");
        let mut records = Vec::new();
        let mut tol = f64::INFINITY;
        while let (Some(e), u) = run(tol) {
            records.push((e, u));
            tol = e;
        }
        let (err0, last) = (records[0].0, records[records.len() - 1]);
        assert_eq!(last.1, used, "{records:?}");
        assert!(last.0 > PATIENT_GAIN * err0, "{records:?}");
    }

    /// A continuation stage too long for Newton is given up at its first
    /// full step: the simplified Newton correction of that step (the same
    /// Jacobian), computed here by hand, is longer than
    /// [`MAX_CONTRACTION`] times the step, and the patient corrector
    /// returns `None` after that one trial (two integrations), where an
    /// eager one goes on unless the step does not contract at all
    /// ([`EAGER_CONTRACTION`]); a goal near the start's endpoint contracts
    /// well, and the patient corrector solves it.
    #[test]
    fn a_stage_that_contracts_too_little_is_given_up_at_once() {
        let f = flow(4);
        let (x0, t) = ([0.1, -0.2, 0.3, 0.1], 1.0);
        let by = Integrator::RungeKutta(32);
        let start = other_starts(&f, &x0, &[0.5; 4], t, 3).remove(2);
        let contraction = |goal: &[f64]| {
            let (x, jac) = f.endpoint_jacobian(&x0, &start, t, by).unwrap();
            let solver = MinNorm::new(jac.view((0, 0), (4, 4)).into_owned(), 1e-14).unwrap();
            let r: Vec<f64> = x.iter().zip(goal).map(|(a, b)| a - b).collect();
            let d = solver.solve(&r).unwrap();
            let trial: Vec<f64> = start.iter().zip(&d).map(|(a, b)| a - b).collect();
            let xt = f.endpoint(&x0, &trial, t, by).unwrap();
            let rt: Vec<f64> = xt.iter().zip(goal).map(|(a, b)| a - b).collect();
            norm2(&solver.solve(&rt).unwrap()) / norm2(&d)
        };
        let run = |goal: &[f64], patience| {
            let budget = Budget::new(10_000);
            let r = correct(
                &f,
                &x0,
                goal,
                t,
                &start,
                1e-10,
                patience,
                (by, by),
                Start::Fresh,
                &budget,
            );
            (r.is_some(), budget.used())
        };
        // Goals moved from the start's endpoint along one direction: the
        // contraction grows about quadratically with the move.
        let reached = f.endpoint(&x0, &start, t, by).unwrap();
        let moved = |s: f64| -> Vec<f64> {
            reached[..4]
                .iter()
                .zip([1.0, -1.0, 1.0, -1.0])
                .map(|(a, b)| a + s * b)
                .collect()
        };
        // Between the two thresholds the patient corrector gives up, the
        // eager one goes on; beyond the eager threshold both give up.
        let mid = moved(0.1);
        let theta = contraction(&mid);
        assert!(
            theta > MAX_CONTRACTION && theta <= EAGER_CONTRACTION,
            "{theta}"
        );
        assert_eq!(run(&mid, Patience::Patient), (false, 2));
        assert!(run(&mid, Patience::Eager).1 > 2);
        let far = moved(0.2);
        let theta = contraction(&far);
        assert!(theta > EAGER_CONTRACTION, "{theta}");
        assert_eq!(run(&far, Patience::Patient), (false, 2));
        assert_eq!(run(&far, Patience::Eager), (false, 2));
        let near = moved(0.01);
        let theta = contraction(&near);
        assert!(theta < 0.1, "{theta}");
        assert!(run(&near, Patience::Patient).0);
    }

    /// The tower of quotients on chained:5: the start returned reaches the
    /// goal's first four coordinates with `p_5 = 0`.
    #[test]
    fn the_tower_reaches_the_quotient_goal() {
        let f = flow(5);
        let (x0, x1) = ([0.1, -0.2, 0.3, 0.1, -0.1], [0.6, 0.2, -0.1, 0.3, 0.2]);
        let p =
            heisenberg_start(&f, &x0, &x1, 1.0, Round::First, &Budget::new(usize::MAX)).unwrap();
        assert_eq!(p[4], 0.0);
        let z = f.endpoint(&x0, &p, 1.0, Integrator::Taylor).unwrap();
        for l in 0..4 {
            assert!((z[l] - x1[l]).abs() < 1e-3, "{z:?} vs {x1:?}");
        }
    }
}
