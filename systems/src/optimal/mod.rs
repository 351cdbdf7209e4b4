//! Minimum-energy steering by Pontryagin's maximum principle: the
//! extremal flow ([`extremal`], integrated by [`taylor`] series), shooting
//! ([`shooting`]), the Brockett closed form ([`heisenberg`]), the chained
//! form's symmetries and stored extremals ([`atlas`]), the
//! second-order checks ([`local`]) and the rigid body reduced by its centre
//! ([`reduced`]); the mathematics is documented on [`OptimalSteerer`].

mod atlas;
mod extremal;
mod heisenberg;
mod local;
mod reduced;
mod shooting;
mod taylor;

use lie_homogeneous::VectorField;

pub use atlas::{AtlasEntry, CHAINED_ATLASES, chained_atlas};
pub use extremal::control_energy;
pub use reduced::{ReducedSolution, reduced_rigid_body};

use crate::error::{ParameterError, SystemError};
use crate::lie_system::LieSystem;
use crate::state::{max_abs, relative_distance, state_difference, state_distance};
use crate::steering::{SteerOptions, Steerer, check_endpoints};
use crate::system::{ControlSystem, Exact, Feedback};
use crate::{Controls, InputKind};
use extremal::{HamiltonianFlow, Integrator};
use nalgebra::DMatrix;

/// What [`OptimalSteerer::shoot`] returns.
struct Shot {
    /// The cheapest converged costate.
    p0: Vec<f64>,
    /// Its lift of the goal.
    lift: Vec<f64>,
    /// The starts that converged.
    converged: usize,
    /// The work spent ([`OptimalResult::work`]).
    work: usize,
    /// The last Jacobian of the endpoint in the costate of its shooting,
    /// for the final correction (none for the closed form).
    jacobian: Option<DMatrix<f64>>,
    /// The conjugate-point scan of `p0` ([`local::first_conjugate`]), when
    /// the shooting ran it to decide whether a lift's search may stop.
    conjugate: Option<(Option<f64>, bool)>,
    /// Every converged extremal, `(cost, costate)`, cheapest first
    /// ([`OptimalResult::minima`]).
    minima: Vec<(f64, Vec<f64>)>,
}

/// A polished root of the shooting: the costate, its residual, the last
/// Jacobian ([`shooting::shoot`]).
type Polished = (Vec<f64>, f64, DMatrix<f64>);

/// A start of [`OptimalSteerer::shoot`]'s search: a costate continued from
/// a given goal (a solved lift's) or from the point it reaches, or the
/// atlas's starts ([`OptimalSteerer::charted_roots`]).
enum Attempt {
    Start(Vec<f64>, Option<Vec<f64>>),
    Atlas(Vec<atlas::AtlasStart>),
}

/// The exact steering's controls from the start to the goal at the
/// horizon: a start of the shooting and the cost to beat.
struct Baseline<'c> {
    /// The controls (the system's own inputs, rescaled to the horizon).
    controls: &'c Controls,
    /// Their energy.
    cost: f64,
    /// Their exact endpoint from the start (the goal's lift they reach).
    end: Option<Vec<f64>>,
}

/// The atlas entries nearest to a problem's normalised goal that start
/// the shooting ([`OptimalOptions::atlas`]).
const ATLAS_STARTS: usize = 2;

/// The atlas's cheap roots polished: those within this relative margin of
/// the cheapest's cost (the cheap flow's costs are accurate to about
/// `1e-4`).
const ATLAS_TIE: f64 = 1e-3;

/// An atlas start within this relative distance of a cheap root already
/// found (max norm, relative to `1 + |root|`) is not continued: it lies
/// on that root's branch. At `0.1` the costs of 660 pairs (`chained:4`,
/// the car, `chained:5`; the bench pairs and 100 fresh pairs per seed
/// 12 345 and 777) are those of continuing every start, for 10 % fewer
/// instructions on the `chained:4` bench pairs and 6 % on the car's; at
/// `0.15` or more one car pair reaches a dearer minimum.
const SAME_BRANCH: f64 = 0.1;

/// Newton passes of each round of the final correction.
const CORRECTION_PASSES: usize = 5;

/// Options of [`steer_optimal`] and [`OptimalSteerer::steer`].
#[derive(Clone, Debug)]
pub struct OptimalOptions {
    /// The horizon `T > 0`.
    pub horizon: f64,
    /// Pseudo-random and heuristic starts of the shooting per lift (the
    /// start fitted to the exact steering comes on top; at most
    /// [`OptimalOptions::MAX_STARTS`]); twice as many in the second round,
    /// when no start converged in the first.
    pub starts: usize,
    /// Newton iterations per start.
    pub max_iterations: usize,
    /// Lifts `x1 + 2 pi k`, `|k| <= lifts`, tried on periodic coordinates
    /// (at most [`OptimalOptions::MAX_LIFTS`]).
    pub lifts: usize,
    /// Use the closed form where there is one (the Brockett integrator).
    pub closed_form: bool,
    /// Check local optimality (conjugate points, abnormality).
    pub check_local: bool,
    /// Try every start on every lift not out of reach (a lift no curve as
    /// short as the best extremal so far reaches is still skipped) and keep
    /// the cheapest converged extremal; by default a lift stops at its first converged extremal
    /// without a conjugate point that (on the lift the exact steering
    /// reaches) is not above the exact steering's cost, which is faster
    /// and can miss a cheaper local minimum.
    pub exhaustive: bool,
    /// The work budget of one solve: flow integrations of the shooting's
    /// Newton correctors (an endpoint, or an endpoint with its Jacobian),
    /// counted over every lift, start, stage and Newton step
    /// ([`OptimalResult::work`]);
    /// [`SystemError::OptimalBudget`] when it is spent (default 100 000;
    /// the solves of the test suite spend at most a few thousand).
    pub max_work: usize,
    /// Start the shooting of a system in chained form with four or five
    /// coordinates (`chained:4`, `chained:5`, the car through its chained
    /// form) from the stored tables of extremals, carried to the problem
    /// by the chained form's translations and dilations (the first starts
    /// of the first round; see [`chained_atlas`] and [`OptimalSteerer`]).
    pub atlas: bool,
}

impl OptimalOptions {
    /// The largest [`OptimalOptions::lifts`]: `2 * lifts + 1` lifts per
    /// periodic coordinate, `(2 lifts + 1)^P` goals for `P` periodic
    /// coordinates (at most [`OptimalOptions::MAX_GOALS`]), each a shooting
    /// of its own when it is not out of reach.
    pub const MAX_LIFTS: usize = 16;
    /// The endpoint accuracy [`OptimalSteerer::steer`] guarantees: the
    /// returned controls, propagated exactly, reach the goal's lift to
    /// this times `1 + |lift|` (max norm, in the coordinates of the
    /// shooting: the system's, or the chained ones of the car).
    pub const ENDPOINT_TOLERANCE: f64 = 1e-10;
    /// The largest [`OptimalOptions::starts`].
    pub const MAX_STARTS: usize = 64;
    /// The largest number of goals, `(2 lifts + 1)^P` for `P` periodic
    /// coordinates (two periodic coordinates at
    /// [`OptimalOptions::MAX_LIFTS`]).
    pub const MAX_GOALS: usize = 1089;

    /// The number of goals `(2 lifts + 1)^periodic` tried, or
    /// [`ParameterError::Goals`] above [`OptimalOptions::MAX_GOALS`].
    fn goal_count(&self, periodic: usize) -> Result<usize, ParameterError> {
        let over = ParameterError::Goals {
            lifts: self.lifts,
            periodic,
            limit: Self::MAX_GOALS,
        };
        let per = self.lifts.checked_mul(2).and_then(|l| l.checked_add(1));
        let count = per.and_then(|b| u32::try_from(periodic).ok().and_then(|p| b.checked_pow(p)));
        match count {
            Some(c) if c <= Self::MAX_GOALS => Ok(c),
            _ => Err(over),
        }
    }
}

impl Default for OptimalOptions {
    fn default() -> Self {
        OptimalOptions {
            horizon: 1.0,
            starts: 4,
            max_iterations: 30,
            lifts: 1,
            closed_form: true,
            check_local: true,
            exhaustive: false,
            max_work: 100_000,
            atlas: true,
        }
    }
}

/// What the second-order checks say of a returned extremal.
#[derive(Clone, Debug, PartialEq)]
pub enum LocalOptimality {
    /// No conjugate point on `(0, T]` and a full-rank endpoint
    /// differential: a strict local minimum.
    Verified,
    /// The first grid time by which `det dx(t)/dp0` has changed sign: the
    /// extremal is not a local minimum beyond it.
    ConjugatePoint {
        /// The time.
        t: f64,
    },
    /// The differential of the endpoint map in the controls has rank below
    /// the state dimension: the curve is also an abnormal extremal.
    Abnormal {
        /// The rank found.
        rank: usize,
        /// The state dimension.
        dim: usize,
    },
    /// Not checked (switched off, or the flow could not be integrated).
    NotChecked,
}

impl std::fmt::Display for LocalOptimality {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocalOptimality::Verified => write!(f, "verified"),
            LocalOptimality::ConjugatePoint { t } => write!(f, "conjugate point at t = {t}"),
            LocalOptimality::Abnormal { rank, dim } => {
                write!(f, "abnormal (endpoint differential of rank {rank} < {dim})")
            }
            LocalOptimality::NotChecked => write!(f, "not checked"),
        }
    }
}

/// The result of minimum-energy steering.
#[derive(Clone, Debug)]
pub struct OptimalResult {
    /// The controls on `[0, T]` (chained inputs for the car): polynomial
    /// segments, or the closed form's Fourier inputs.
    pub controls: Controls,
    /// The exact endpoint of the controls (system coordinates, angles
    /// wrapped).
    pub final_state: Vec<f64>,
    /// Max-norm distance of `final_state` to the goal (angles modulo
    /// `2 pi`).
    pub error: f64,
    /// `int_0^T |u|^2 dt` of `controls`.
    pub cost: f64,
    /// The initial momentum `mu_a = <p0, X_a(x0)>` on the basis of the
    /// closure (inputs first).
    pub momentum0: Vec<f64>,
    /// The initial costate `p0` in the Lie system's coordinates.
    pub costate0: Vec<f64>,
    /// The second-order checks.
    pub local_optimality: LocalOptimality,
    /// The energy of the exact steering's controls at the same horizon,
    /// when it steered.
    pub baseline_cost: Option<f64>,
    /// The goal reached, in the Lie system's coordinates, periodic
    /// coordinates unwrapped (the lift chosen).
    pub lift: Vec<f64>,
    /// Starts that converged (over all lifts).
    pub converged: usize,
    /// The flow integrations of the shooting's Newton correctors (each an
    /// endpoint, or an endpoint with its Jacobian), over every lift, start
    /// and stage: the count held to [`OptimalOptions::max_work`] (0 for
    /// the closed form). The shooting's other integrations (a start's
    /// endpoint, the check that it solves its first stage, the choice of
    /// the cheap flow's step count, the returned extremal's) are not in it.
    pub work: usize,
    /// The cost and initial costate of every distinct extremal the
    /// shooting converged to on the returned lift, cheapest first (with
    /// [`OptimalOptions::exhaustive`], every start's; otherwise those
    /// before the search stopped; empty for the closed form). The
    /// returned extremal's is the first, before the final correction.
    pub minima: Vec<(f64, Vec<f64>)>,
}

impl Shot {
    /// The shot of a converged costate, its counts filled in at the end.
    fn of(p0: Vec<f64>, lift: Vec<f64>, jacobian: DMatrix<f64>) -> Shot {
        Shot {
            p0,
            lift,
            converged: 0,
            work: 0,
            jacobian: Some(jacobian),
            conjugate: None,
            minima: Vec::new(),
        }
    }
}

/// Minimum-energy steering for one system (derive once, steer many
/// times): the Brockett integrator in closed form, every other nilpotent
/// Lie system (the car through its chained form) by shooting.
///
/// # The problem and its extremals
///
/// For a drift-free Lie system `x' = sum_i u_i X_i(x)` on a state space `M`
/// (the input fields close on a nilpotent algebra `g` with basis
/// `X_1..X_d`, inputs first, `[X_a, X_b] = X_[a_a, a_b]`), minimise the
/// energy `int_0^T |u|^2 dt` from `x0` to `x1` at the horizon `T`. The
/// normal extremals of the maximum principle are the projections of the
/// Hamiltonian flow of
///
/// ```text
/// H(x, p) = 1/2 sum_i <p, X_i(x)>^2,      u_i = <p, X_i(x)>,
/// ```
///
/// on `T^*M`. The costate induces the momentum `mu_a = <p, X_a(x)>` on the
/// dual of the algebra, and along the flow (with the vector-field bracket
/// of the design, `[X, Y] = DY X - DX Y`)
///
/// ```text
/// mu_a' = <p', X_a> + <p, DX_a x'> = sum_i u_i <p, [X_i, X_a]> = sum_i mu_i c^b_(i a) mu_b,
/// ```
///
/// the Lie–Poisson equation on `g^*` with `u_i = mu_i`: the momentum of a
/// central element is constant (`c^b_(i z) = 0`), and `|u|^2 = 2H` is
/// constant, so the cost is `T |u(0)|^2`. When `g` has more dimensions than
/// `M`, `mu = p^T X(x)` lies in the annihilator of the isotropy algebra of
/// `x` (the transversality condition of the problem lifted to the group);
/// shooting on `p0 in R^n` instead of `mu0 in g^*` builds it in.
///
/// # How it is solved
///
/// The Hamiltonian is polynomial, so the flow is integrated by Taylor
/// series (the coefficients by the recursion of the polynomial
/// right-hand side), with the variational equations `W' = DF W`,
/// `W = d(x, p)/dp0`, on the same steps: the Jacobian of the endpoint map
/// is analytic, not differenced. The continuation stages use a cheap
/// flow: the classical fourth-order Runge–Kutta method with a fixed step
/// count per stage (the first power of two at which `N` and `2 N` steps
/// agree to `1e-5` relative, or `2 N` when they agree to eight times
/// that, the fourth order's prediction; the Taylor flow itself when
/// more than 1024 steps would be needed; the intermediate stages of the
/// first round at half those steps, within about the stages' tolerance,
/// and the last stage too when continued from a given point, an atlas
/// entry's goal or a solved lift),
/// the same program evaluated for the flow and
/// its variational equations, so that the Jacobian is the exact
/// derivative of the discrete endpoint map; its root on the last stage is
/// polished by Newton's method on the Taylor flow to rounding (series of
/// degree 24), from a fresh Jacobian at that root of the flow it was
/// solved on and
/// the residual there on the Taylor flow of relative accuracy `1e-11`
/// (the first step needs no more; the continuation's Taylor fallback and
/// checks use the same), then on rounding endpoints, its last step
/// taken unevaluated when the contraction of the one before predicts a
/// residual a tenth of the tolerance (the final correction evaluates the
/// endpoint exactly). The returned extremal is the same flow to rounding
/// at the polished root, its polynomial controls of degree 24, one
/// segment per step. Shooting solves `x(T; p0) = x1` by continuation in
/// the goal: from the point a start reaches (on the cheap flow, the
/// endpoint of the integration that chose its step count), the goal moves along the segment to
/// `x1`, each stage predicted by the parabola through the last three solved
/// stages (the secant after two) and corrected by Newton's method (the variational Jacobian,
/// then Broyden updates, steps backtracked until the natural level, the
/// simplified Newton correction, falls; a stage whose full Newton step
/// contracts that level by less than `0.8`, or whose Newton has not
/// gained two digits in eight iterations, a Jacobian refreshed counted as
/// one, fails; the Taylor polish runs its twelve iterations without those
/// cutoffs), the stage grown by a quarter after two
/// successes in a row and halved after a failure (shrunk eight-fold
/// after the eager first stage fails), down to a thousandth
/// of the path (when no start converged, a second round of every start
/// goes down to a millionth, so that a stretch where the solutions turn
/// fast is crossed in small stages, and tries as many pseudo-random
/// starts again on larger scales). The starts: for `chained:4`,
/// `chained:5` and the car ([`OptimalOptions::atlas`]), the stored
/// extremals of the two entries of the atlas ([`chained_atlas`]) nearest
/// to the problem's normalised goal (the chained form's translation to the
/// origin, dilation to unit homogeneous norm, horizon 1), every branch
/// each entry keeps, carried back by those symmetries and continued from
/// the entries' goals on the cheap flow, the cheapest distinct root (and
/// any within `1e-3` of its cost) polished; then,
/// for a system in chained form (`chained:n`, the car), the problem
/// projected on the Heisenberg quotient `g / span(a_4, ..)` solved by
/// Dido's arc (an exact extremal with `mu_(>= 4) = 0` reaching the goal's
/// first three coordinates), then the quotients by `span(a_(m+1), ..)`
/// (chained form on `m` coordinates) solved in turn for `m = 4, .., n - 1`,
/// each from the last (the tower of quotients); the costate fitted by
/// least squares to the controls of the exact
/// steering ([`steer`](crate::steer): `<p(t), X_i(x(t))>` with `p`
/// transported linearly along its trajectory), the costate of the mean
/// velocity, and pseudo-random costates on growing scales; the first stage
/// (Newton the whole way) is abandoned when its first full step does not
/// contract the natural level or it has not reduced the residual
/// four-fold in four steps. A lift stops at the first converged
/// extremal without a conjugate point on `(0, T]` (a local minimum) that,
/// on the lift the exact steering reaches, is not above the exact
/// steering's cost (unless [`OptimalOptions::exhaustive`]: then every
/// start is tried on every lift not out of reach); the further lifts start with the continuation from the
/// first lift's solution. When no start converged the continuation runs
/// from `x0` itself, down to the second round's stages (a millionth). The cheapest converged extremal is kept. Its
/// controls `u_i(t) = <p(t), X_i(x(t))>` are handed back as one
/// polynomial segment per Taylor step (the series of `u` itself), the
/// endpoint of those controls is recomputed by the exact propagation
/// (Wei–Norman by polynomial quadratures and the action), and Newton
/// steps on `p0` with that exact endpoint (the polish's last Jacobian
/// reused, then, if the endpoint still misses the goal by more than
/// [`OptimalOptions::ENDPOINT_TOLERANCE`], the Taylor flow's) correct the
/// goal to the shooting's `1e-13 (1 + |lift|)`, which after the polish to
/// rounding the first pass nearly always meets; controls that still miss
/// the endpoint tolerance are an error, never returned. The whole shooting is held to a counted work
/// budget ([`OptimalOptions::max_work`]).
///
/// Periodic coordinates (the rigid body's `theta`) are steered to every
/// lift `x1 + 2 pi k`, `|k| <= lifts` (`k = 0, -1, 1, ..`), of the goal
/// nearest `x0`, and the cheapest is kept; a lift is skipped when no curve
/// as short as the best extremal so far (`int |u| = sqrt(T cost)`) reaches
/// it, by a majorant of the input fields' components (the periodic
/// coordinate's rate bounded in terms of the excursion of the others, the
/// excursion by its own rate; the bound needs fields that do not depend on
/// the periodic coordinate) or, on a planar base such as the rigid body's
/// (the inputs move the two other coordinates directly), by the winding
/// bound: the periodic coordinate's change is the line integral of a
/// one-form along the planar curve, which differs from the integral along
/// the chord by the integral of its exterior derivative weighted by the
/// winding number, at most `max |d omega| (S + |chord|)^2 / (4 pi)` over the
/// ellipse the curve of length `S` stays in (Green's theorem and the
/// Banchoff–Pohl inequality). The Brockett integrator is solved in closed form
/// (Dido's problem, circular arcs: below).
///
/// # Local optimality
///
/// A normal extremal is locally optimal (for the `C^0` topology on
/// trajectories, among nearby controls with the same endpoints) while it
/// has no conjugate point: `det dx(t)/dp0 != 0` on `(0, T]`. The check
/// scans 64 grid times for a sign change of this determinant (the
/// variational equations integrated along the extremal) and answers
/// [`LocalOptimality::Verified`] or the first [`LocalOptimality::ConjugatePoint`].
/// Before that, the differential of the endpoint map in the controls,
/// spanned by `Phi(T, s) X_i(x(s))`, is checked for rank: a deficient rank
/// means the returned curve is also an *abnormal* extremal (Engel-type
/// algebras, e.g. `chained:4` along `b1 = 0`), reported as
/// [`LocalOptimality::Abnormal`] rather than as verified.
///
/// # The reduction by the centre
///
/// See [`reduced_rigid_body`] for the reduced optimal problem of the rigid
/// body on `G_4 / Z = H(3)` and how its extremals relate to those on `G_4`.
///
/// # Examples
///
/// ```
/// use lie_systems::{OptimalOptions, RigidBody, SteerOptions, control_energy, steer, steer_optimal};
///
/// let rb = RigidBody::new();
/// let (x0, x1) = ([0.0, 0.0, 0.0], [0.5, -0.3, 0.4]);
/// let r = steer_optimal(&rb, &x0, &x1, &OptimalOptions::default()).unwrap();
/// assert!(r.error < 1e-10, "{}", r.error);
/// // Never more expensive than the exact steering's controls:
/// let e = steer(&rb, &x0, &x1, &SteerOptions::default()).unwrap();
/// assert!(r.cost <= control_energy(&e.controls) * (1.0 + 1e-9));
/// ```
///
/// The Brockett closed form (Dido's problem): after left translation by
/// the start the goal is `(dx, dy, dz)` with `dz = z1 - z0 - x0 y1 + y0 x1`
/// twice the area to enclose between the planar curve and its chord; the
/// optimum is the circular arc with half central angle `theta`,
/// `|dz| = c^2 (2 theta - sin 2 theta) / (4 sin^2 theta)`, cost
/// `(c theta / sin theta)^2 / T`, turning at `mu_3 = 2 theta / T`.
pub struct OptimalSteerer<'a> {
    system: &'a dyn ControlSystem,
    lie: &'a LieSystem,
    feedback: Option<&'a dyn Feedback>,
    flow: HamiltonianFlow,
    baseline: Steerer<'a>,
    brockett: bool,
    /// The stored extremals of its chained form, if it has a table.
    atlas: Option<&'static atlas::Atlas>,
}

/// Whether `ls` is the Brockett integrator in its own coordinates.
fn is_brockett(ls: &LieSystem) -> bool {
    let state = ["x", "y", "z"];
    if ls.state_names() != state || ls.n_inputs() != 2 {
        return false;
    }
    let want = [["1", "0", "-y"], ["0", "1", "x"]];
    want.iter()
        .zip(&ls.closure().fields)
        .all(|(w, f)| VectorField::parse(&state, w).is_ok_and(|v| v.components() == f.components()))
}

impl<'a> OptimalSteerer<'a> {
    /// Derives the extremal flow of `system`.
    ///
    /// # Errors
    ///
    /// [`SystemError::NoOptimal`] for a system that is not a nilpotent Lie
    /// system in its own or in chained coordinates (the unicycle, the
    /// Riccati equation).
    pub fn new(system: &'a dyn ControlSystem) -> Result<OptimalSteerer<'a>, SystemError> {
        let (lie, feedback) = match system.exact() {
            Exact::LieSystem(ls) => (ls, None),
            Exact::Feedback(fb) => (fb.lie_system(), Some(fb)),
            Exact::ClosedForm(_) | Exact::None => {
                return Err(SystemError::NoOptimal {
                    system: system.name().into(),
                });
            }
        };
        let flow = HamiltonianFlow::new(lie);
        let atlas = flow.chained().and_then(|_| atlas::Atlas::chained(flow.n()));
        Ok(OptimalSteerer {
            system,
            lie,
            feedback,
            flow,
            baseline: Steerer::new(system)?,
            brockett: is_brockett(lie),
            atlas,
        })
    }

    /// Minimum-energy controls from `x0` to `x1` over `[0, T]`.
    ///
    /// # Errors
    ///
    /// [`ParameterError::Horizon`] for `T` not positive and finite,
    /// [`ParameterError::Lifts`] for `lifts` above
    /// [`OptimalOptions::MAX_LIFTS`], [`ParameterError::Starts`] for
    /// `starts` above [`OptimalOptions::MAX_STARTS`],
    /// [`ParameterError::Goals`] for more goals than
    /// [`OptimalOptions::MAX_GOALS`], [`SystemError::OptimalBudget`] when
    /// the shooting has spent [`OptimalOptions::max_work`],
    /// [`SystemError::Dimension`] / [`SystemError::Domain`] for a bad start
    /// or goal, [`SystemError::OptimalFailed`] when no start converged,
    /// [`SystemError::SteeringInexact`] when the final correction leaves the
    /// exact endpoint farther than [`OptimalOptions::ENDPOINT_TOLERANCE`] from
    /// the goal.
    pub fn steer(
        &self,
        x0: &[f64],
        x1: &[f64],
        opts: &OptimalOptions,
    ) -> Result<OptimalResult, SystemError> {
        let t = opts.horizon;
        if !(t.is_finite() && t > 0.0) {
            return Err(ParameterError::Horizon(t).into());
        }
        if opts.lifts > OptimalOptions::MAX_LIFTS {
            return Err(ParameterError::Lifts {
                value: opts.lifts,
                limit: OptimalOptions::MAX_LIFTS,
            }
            .into());
        }
        if opts.starts > OptimalOptions::MAX_STARTS {
            return Err(ParameterError::Starts {
                value: opts.starts,
                limit: OptimalOptions::MAX_STARTS,
            }
            .into());
        }
        check_endpoints(self.system, x0, x1)?;
        let domain = self.system.domain();
        let (z0, z1) = match self.feedback {
            Some(fb) => (fb.to_new(x0)?, fb.to_new(x1)?),
            None => (x0.to_vec(), x1.to_vec()),
        };
        let kind = self.feedback.map(|_| InputKind::Chained);
        let periodic: &[usize] = match self.feedback {
            Some(_) => &[],
            None => domain.periodic_coordinates(),
        };
        opts.goal_count(periodic.len())?;
        // The exact steering: a start and the cost to beat.
        let base = self
            .baseline
            .steer(x0, x1, &SteerOptions::default())
            .ok()
            .and_then(|r| shooting::rescale(&r.controls.with_kind(None), t));
        let baseline = base.as_ref().map(|controls| Baseline {
            controls,
            cost: control_energy(controls),
            end: shooting::exact_endpoint(self.lie, &z0, controls).ok(),
        });
        let baseline_cost = baseline.as_ref().map(|b| b.cost);
        let nearest: Vec<f64> = {
            let d = state_difference(periodic, &z1, &z0);
            z0.iter().zip(&d).map(|(a, b)| a + b).collect()
        };
        let shot = if self.brockett && opts.closed_form {
            let arc = heisenberg::dido(&z0, &z1, t);
            let (s, c) = arc.heading.sin_cos();
            let (u1, u2) = (arc.speed * c, arc.speed * s);
            // u1 = px - y pz, u2 = py + x pz, and u turns at omega = 2 pz.
            let pz = arc.omega / 2.0;
            let p0 = vec![u1 + z0[1] * pz, u2 - z0[0] * pz, pz];
            Shot {
                p0,
                lift: z1.clone(),
                converged: 1,
                work: 0,
                jacobian: None,
                conjugate: None,
                minima: Vec::new(),
            }
        } else {
            self.shoot(&z0, &nearest, periodic, t, opts, baseline.as_ref())?
        };
        let closed = self.brockett && opts.closed_form;
        let Shot {
            p0,
            lift,
            converged,
            work,
            jacobian,
            conjugate,
            minima,
        } = shot;
        // The scan of the shooting's root holds for the returned costate
        // when the final correction kept it (to the bit).
        let p_shot = conjugate.map(|_| p0.clone());
        let (controls, zf, p) =
            self.final_correction(&z0, &z1, (p0, jacobian), &lift, t, closed)?;
        let local_optimality = if opts.check_local {
            // The closed form's controls are Fourier inputs: the rank is
            // read on the flow's polynomial ones.
            let polynomial = (!closed).then_some(&controls);
            let scan = conjugate.filter(|_| p_shot.as_ref() == Some(&p));
            self.local(&z0, &p, t, polynomial, scan)
        } else {
            LocalOptimality::NotChecked
        };
        let controls = controls.with_kind(kind);
        let mut final_state = match self.feedback {
            Some(fb) => fb.from_new(&zf)?,
            None => zf,
        };
        domain.normalise(&mut final_state);
        let error = state_distance(domain.periodic_coordinates(), &final_state, x1);
        Ok(OptimalResult {
            cost: control_energy(&controls),
            momentum0: self.flow.momentum(&z0, &p),
            costate0: p,
            controls,
            final_state,
            error,
            local_optimality,
            baseline_cost,
            lift,
            converged,
            work,
            minima,
        })
    }

    /// The final correction on the exactly propagated endpoint: Newton
    /// passes on `p0` against the endpoint of the returned controls, down
    /// to the shooting's [`shooting::ROOT_TOLERANCE`] `* (1 + |lift|)`,
    /// with `jac0` (the shooting's last Jacobian) or, without one (the
    /// closed form), the cheap flow's, then, if the endpoint still misses
    /// the goal by more than [`OptimalOptions::ENDPOINT_TOLERANCE`] `* (1 +
    /// |lift|)`, with the Taylor flow's; [`SystemError::SteeringInexact`]
    /// if it still misses.
    fn final_correction(
        &self,
        z0: &[f64],
        z1: &[f64],
        (p0, jac0): (Vec<f64>, Option<DMatrix<f64>>),
        lift: &[f64],
        t: f64,
        closed: bool,
    ) -> Result<(Controls, Vec<f64>, Vec<f64>), SystemError> {
        let scale = 1.0 + max_abs(lift);
        let tolerance = OptimalOptions::ENDPOINT_TOLERANCE * scale;
        let mut best: Option<(f64, Controls, Vec<f64>, Vec<f64>)> = None;
        for taylor in [false, true] {
            if best.as_ref().is_some_and(|b| b.0 <= tolerance) {
                break;
            }
            let mut p = best.as_ref().map_or_else(|| p0.clone(), |b| b.3.clone());
            // One Jacobian per round: with a relative error `eps` of the
            // Jacobian each pass multiplies the residual by about `eps`
            // (linear, not quadratic, convergence), and the residuals left
            // by the shooting are small enough for a few passes.
            let mut jacobian = if taylor { None } else { jac0.clone() };
            for it in 0..CORRECTION_PASSES {
                let controls = if closed && !taylor && it == 0 {
                    heisenberg::dido(z0, z1, t).controls
                } else {
                    // A pass that cannot be integrated ends the round.
                    let Some(ext) = self.flow.extremal(z0, &p, t) else {
                        break;
                    };
                    ext.controls(None)
                };
                let Ok(zf) = shooting::exact_endpoint(self.lie, z0, &controls) else {
                    break;
                };
                let r: Vec<f64> = zf.iter().zip(lift).map(|(a, b)| a - b).collect();
                let err = max_abs(&r);
                if best.as_ref().is_none_or(|b| err < b.0 || b.0.is_nan()) {
                    best = Some((err, controls, zf, p.clone()));
                }
                if err <= shooting::ROOT_TOLERANCE * scale {
                    break;
                }
                if jacobian.is_none() {
                    jacobian = if taylor {
                        self.flow.endpoint_jacobian(z0, &p, t, Integrator::Taylor)
                    } else {
                        self.flow.cheap_jacobian(z0, &p, t)
                    }
                    .map(|(_, j)| j);
                }
                let Some(jac) = jacobian.clone() else {
                    break;
                };
                let Some(d) = crate::svd::min_norm_solve(jac, &r, 1e-14) else {
                    break;
                };
                p = p.iter().zip(d.iter()).map(|(a, b)| a - b).collect();
            }
        }
        match best {
            Some((err, controls, zf, p)) if err <= tolerance => Ok((controls, zf, p)),
            Some((err, ..)) => Err(SystemError::SteeringInexact {
                error: err,
                tolerance,
                cause: "the minimum-energy controls, propagated exactly, miss the goal after \
                        the final correction"
                    .into(),
            }),
            None => Err(SystemError::OptimalFailed {
                error: f64::INFINITY,
                starts: 1,
            }),
        }
    }

    /// The second-order checks of the extremal from `(z0, p0)`: the rank
    /// along `controls`, the flow's own polynomial controls of it (derived
    /// when not given), and the conjugate-point scan `scan` of `p0` (run
    /// when not given).
    fn local(
        &self,
        z0: &[f64],
        p0: &[f64],
        t: f64,
        controls: Option<&Controls>,
        scan: Option<(Option<f64>, bool)>,
    ) -> LocalOptimality {
        let n = self.flow.n();
        let derived;
        let controls = match controls {
            Some(c) => c,
            None => match self.flow.extremal(z0, p0, t) {
                Some(e) => {
                    derived = e.controls(None);
                    &derived
                }
                None => return LocalOptimality::NotChecked,
            },
        };
        match local::endpoint_rank(&self.flow, z0, controls) {
            None => return LocalOptimality::NotChecked,
            Some(rank) if rank < n => return LocalOptimality::Abnormal { rank, dim: n },
            Some(_) => {}
        }
        match scan.unwrap_or_else(|| local::first_conjugate(&self.flow, z0, p0, t)) {
            (_, false) => LocalOptimality::NotChecked,
            (Some(t), true) => LocalOptimality::ConjugatePoint { t },
            (None, true) => LocalOptimality::Verified,
        }
    }

    /// The cost `T |u(0)|^2` of the extremal from `(z0, p)` over `[0, t]`
    /// (`|u|` is constant along it).
    fn cost_of(&self, z0: &[f64], p: &[f64], t: f64) -> f64 {
        let mu = self.flow.momentum(z0, p);
        t * mu[..self.flow.k()].iter().map(|m| m * m).sum::<f64>()
    }

    /// The atlas's starts continued to the goal on the cheap flow (but
    /// those within [`SAME_BRANCH`] of a root already found), the
    /// distinct roots (costates apart by more than `1e-3` relative) by
    /// cost; the cheapest polished on the flow to rounding, with any
    /// other within [`ATLAS_TIE`] of its cost (the entries' branches cost
    /// nearly the same near a cut locus). One result per polished root.
    fn charted_roots(
        &self,
        z0: &[f64],
        goal: &[f64],
        t: f64,
        starts: &[atlas::AtlasStart],
        tol: f64,
        budget: &shooting::Budget,
    ) -> Vec<Option<Polished>> {
        let mut roots: Vec<(f64, shooting::CheapRoot)> = Vec::new();
        for s in starts {
            // A start near a root already found is on its branch.
            let near_root = roots
                .iter()
                .any(|(_, r)| relative_distance(&s.costate, &r.p) <= SAME_BRANCH);
            if near_root {
                continue;
            }
            let Some(root) = shooting::continuation(
                &self.flow,
                z0,
                goal,
                t,
                (&s.costate, Some(&s.from)),
                tol,
                shooting::Round::First,
                budget,
            ) else {
                continue;
            };
            let distinct = roots
                .iter()
                .all(|(_, r)| relative_distance(&r.p, &root.p) > 1e-3);
            if distinct {
                roots.push((self.cost_of(z0, &root.p, t), root));
            }
        }
        roots.sort_by(|a, b| a.0.total_cmp(&b.0));
        let Some(cheapest) = roots.first().map(|r| r.0) else {
            return Vec::new();
        };
        roots
            .into_iter()
            .take_while(|(c, _)| *c <= cheapest * (1.0 + ATLAS_TIE))
            .map(|(_, root)| shooting::polish(&self.flow, z0, goal, t, root, tol, budget))
            .collect()
    }

    /// Shooting over the lifts of the goal (see [`Shot`]).
    fn shoot(
        &self,
        z0: &[f64],
        nearest: &[f64],
        periodic: &[usize],
        t: f64,
        opts: &OptimalOptions,
        base: Option<&Baseline<'_>>,
    ) -> Result<Shot, SystemError> {
        let two_pi = 2.0 * std::f64::consts::PI;
        let lifts = opts.lifts as i64;
        let mut goals = vec![nearest.to_vec()];
        for &c in periodic {
            goals = goals
                .iter()
                .flat_map(|g| {
                    // Nearest first: 0, -1, 1, -2, 2, ...
                    (0..=2 * lifts).map(move |j| {
                        let m = if j % 2 == 1 { -(j + 1) / 2 } else { j / 2 };
                        let mut g = g.clone();
                        g[c] += two_pi * m as f64;
                        g
                    })
                })
                .collect();
        }
        // The start fitted to the exact steering, derived when first tried.
        let fit = std::cell::OnceCell::new();
        // The cheapest converged extremal: its cost and shot.
        let mut best: Option<(f64, Shot)> = None;
        let mut converged = 0;
        let mut tried = 0;
        let mut best_err = f64::INFINITY;
        // The nearest lift first: its solution starts the continuation to
        // the others.
        let mut solved: Option<(Vec<f64>, Vec<f64>)> = None;
        // Every distinct converged extremal: cost, goal, costate.
        let mut minima: Vec<(f64, usize, Vec<f64>)> = Vec::new();
        let budget = shooting::Budget::new(opts.max_work);
        let spent = |budget: &shooting::Budget| SystemError::OptimalBudget {
            work: budget.used(),
            limit: opts.max_work,
        };
        // The tower starts of the first round, reused by the second (that
        // recomputes only the ones that failed, with its smaller stages).
        let mut towers: Vec<Option<Vec<f64>>> = vec![None; goals.len()];
        // A second round with smaller stages when no start converged.
        for round in [shooting::Round::First, shooting::Round::Patient] {
            if best.is_some() {
                break;
            }
            for (gi, goal) in goals.iter().enumerate() {
                // A lift out of reach of the curves as short as the best
                // extremal so far (`int |u| = sqrt(T cost)`) cannot be cheaper.
                if let Some((cost, ..)) = &best {
                    let s_max = (t * cost).sqrt();
                    let out_of_reach = periodic.iter().any(|&c| {
                        let need = goal[c] - z0[c];
                        self.flow.reachable(z0, c, s_max) < need.abs()
                            || self
                                .flow
                                .winding_bound(z0, goal, c, s_max)
                                // A margin for the rounding of an equality
                                // (a closed circle).
                                .is_some_and(|(chord, b)| {
                                    (need - chord).abs() > b * (1.0 + 1e-12) + 1e-15
                                })
                    });
                    if out_of_reach {
                        continue;
                    }
                }
                let scale = 1.0 + max_abs(goal);
                let tol = shooting::ROOT_TOLERANCE * scale;
                let reaches = base.and_then(|b| b.end.as_ref()).is_some_and(|e| {
                    e.iter()
                        .zip(goal)
                        .all(|(a, b)| (a - b).abs() < 1e-6 * scale)
                });
                // The starts, each derived only when the ones before it did
                // not end the lift's search.
                let fitted = std::iter::once_with(|| {
                    fit.get_or_init(|| {
                        base.and_then(|b| shooting::fit_start(&self.flow, z0, b.controls))
                    })
                    .clone()
                })
                .take(usize::from(reaches))
                .flatten();
                let count = round.starts(opts.starts);
                let others =
                    std::iter::once_with(|| shooting::other_starts(&self.flow, z0, goal, t, count))
                        .flatten();
                // The tower start, derived (a shooting of its own on the
                // chained form's quotients) only when the atlas did not end
                // the lift's search.
                let slot = &mut towers[gi];
                let tower = std::iter::once_with(|| {
                    if slot.is_none() {
                        *slot = shooting::heisenberg_start(&self.flow, z0, goal, t, round, &budget);
                    }
                    slot.clone()
                })
                .flatten();
                let starts = tower.chain(fitted).chain(others);
                // The atlas's starts, continued from their entries' goals, on
                // the first round.
                let charted = match (opts.atlas, round, self.atlas) {
                    (true, shooting::Round::First, Some(a)) => a.starts(z0, goal, t, ATLAS_STARTS),
                    _ => Vec::new(),
                };
                // Newton from each start, then continuation in the goal (from
                // a solved lift, from the atlas, then from each start) while
                // none converged; a lift stops at the first locally optimal
                // extremal not above the exact steering's cost.
                let from_solved = solved.clone();
                let attempts = from_solved
                    .map(|(p, g)| Attempt::Start(p, Some(g)))
                    .into_iter()
                    .chain((!charted.is_empty()).then_some(Attempt::Atlas(charted)))
                    .chain(starts.into_iter().map(|s| Attempt::Start(s, None)));
                let mut found = false;
                for attempt in attempts {
                    let results = match attempt {
                        Attempt::Start(s, from) => {
                            tried += 1;
                            vec![shooting::shoot(
                                &self.flow,
                                z0,
                                goal,
                                t,
                                (&s, from.as_deref()),
                                tol,
                                round,
                                &budget,
                            )]
                        }
                        Attempt::Atlas(starts) => {
                            tried += starts.len();
                            self.charted_roots(z0, goal, t, &starts, tol, &budget)
                        }
                    };
                    if budget.exhausted() {
                        return Err(spent(&budget));
                    }
                    for (p, err, jac) in results.into_iter().flatten() {
                        best_err = best_err.min(err);
                        converged += 1;
                        let cost = self.cost_of(z0, &p, t);
                        let distinct = minima
                            .iter()
                            .all(|(_, g, q)| *g != gi || relative_distance(q, &p) > 1e-6);
                        if distinct {
                            minima.push((cost, gi, p.clone()));
                        }
                        let is_best = best.as_ref().is_none_or(|b| cost < b.0);
                        if is_best {
                            best = Some((cost, Shot::of(p.clone(), goal.clone(), jac)));
                        }
                        if solved.is_none() {
                            solved = Some((p.clone(), goal.clone()));
                        }
                        // The exact steering bounds the optimum on the lift it
                        // reaches; on the others a local minimum ends the search.
                        let cheap = !reaches || base.is_none_or(|b| cost <= b.cost * (1.0 + 1e-9));
                        if !opts.exhaustive && cheap {
                            let scan = local::first_conjugate(&self.flow, z0, &p, t);
                            if is_best && let Some((_, shot)) = best.as_mut() {
                                shot.conjugate = Some(scan);
                            }
                            if scan == (None, true) {
                                found = true;
                            }
                        }
                    }
                    // Checked before the next attempt is derived (the
                    // tower start is a shooting of its own).
                    if found {
                        break;
                    }
                }
            }
        }
        if best.is_none() {
            // Continuation along the chord from the start itself, from the
            // mean-velocity costate.
            let goal = &goals[0];
            let p = shooting::other_starts(&self.flow, z0, goal, t, 1).remove(0);
            tried += 1;
            let tol = shooting::ROOT_TOLERANCE * (1.0 + max_abs(goal));
            let res = shooting::shoot(
                &self.flow,
                z0,
                goal,
                t,
                (&p, Some(z0)),
                tol,
                shooting::Round::Patient,
                &budget,
            );
            if budget.exhausted() {
                return Err(spent(&budget));
            }
            if let Some((p, err, jac)) = res {
                best_err = err;
                converged += 1;
                minima.push((self.cost_of(z0, &p, t), 0, p.clone()));
                best = Some((0.0, Shot::of(p, goal.clone(), jac)));
            }
        }
        match best {
            Some((_, shot)) => {
                let lift = goals.iter().position(|g| *g == shot.lift);
                let mut minima: Vec<(f64, Vec<f64>)> = minima
                    .into_iter()
                    .filter(|m| Some(m.1) == lift)
                    .map(|(c, _, p)| (c, p))
                    .collect();
                minima.sort_by(|a, b| a.0.total_cmp(&b.0));
                Ok(Shot {
                    converged,
                    work: budget.used(),
                    minima,
                    ..shot
                })
            }
            None => Err(SystemError::OptimalFailed {
                error: best_err,
                starts: tried,
            }),
        }
    }
}

/// Minimum-energy steering of `system` from `x0` to `x1` over the horizon
/// `opts.horizon`: the normal extremals of Pontryagin's principle, by
/// shooting on the initial costate, or in closed form for the Brockett
/// integrator (see [`OptimalSteerer`] for the mathematics; derive one to
/// steer many times).
///
/// # Errors
///
/// As [`OptimalSteerer::new`] and [`OptimalSteerer::steer`].
pub fn steer_optimal(
    system: &dyn ControlSystem,
    x0: &[f64],
    x1: &[f64],
    opts: &OptimalOptions,
) -> Result<OptimalResult, SystemError> {
    OptimalSteerer::new(system)?.steer(x0, x1, opts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Brockett;

    /// The max norm of the correction and the shooting propagates NaN: a
    /// NaN endpoint is never read as a zero error.
    #[test]
    fn the_max_norm_propagates_nan() {
        assert!(max_abs(&[1.0, f64::NAN, 2.0]).is_nan());
        assert!(max_abs(&[f64::NAN]).is_nan());
        assert_eq!(max_abs(&[-3.0, 2.0]), 3.0);
    }

    /// An atlas start on the branch of a root already found (here: at
    /// that root) is not continued: it costs nothing and gives no second
    /// root.
    #[test]
    fn a_start_on_a_found_branch_is_not_continued() {
        let c = crate::Chained::new(4).unwrap();
        let s = OptimalSteerer::new(&c).unwrap();
        let (x0, x1) = ([0.3, -0.7, 0.2, 0.9], [-0.4, 0.5, -0.6, 0.1]);
        let start = s.atlas.unwrap().starts(&x0, &x1, 1.0, 1).remove(0);
        let tol = shooting::ROOT_TOLERANCE * (1.0 + max_abs(&x1));
        let run = |starts: &[atlas::AtlasStart]| {
            let budget = shooting::Budget::new(10_000);
            let roots = s.charted_roots(&x0, &x1, 1.0, starts, tol, &budget);
            (budget.used(), roots)
        };
        let (once, a) = run(std::slice::from_ref(&start));
        let found = a[0].as_ref().unwrap().0.clone();
        let at_root = atlas::AtlasStart {
            costate: found.clone(),
            from: x1.to_vec(),
        };
        let (twice, b) = run(&[start.clone(), at_root.clone()]);
        assert!(once > 0);
        assert_eq!(once, twice);
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].as_ref().unwrap().0, found);
        // Alone, the same start is continued (and spends integrations).
        let (alone, _) = run(&[at_root]);
        assert!(alone > 0);
    }

    /// When the atlas's root ends the search (a verified minimum below
    /// the exact steering's cost), no other start is derived: on this
    /// `chained:5` pair the solve spends exactly the atlas's 48
    /// integrations (173 when the next start, the tower's shooting on the
    /// quotient, was derived before the attempts' check).
    #[test]
    fn a_search_the_atlas_ends_derives_no_other_start() {
        let c = crate::Chained::new(5).unwrap();
        let s = OptimalSteerer::new(&c).unwrap();
        let (x0, x1) = ([0.2, -0.5, 0.1, 0.6, -0.3], [-0.6, 0.4, 0.5, -0.2, 0.7]);
        let starts = s.atlas.unwrap().starts(&x0, &x1, 1.0, ATLAS_STARTS);
        let tol = shooting::ROOT_TOLERANCE * (1.0 + max_abs(&x1));
        let budget = shooting::Budget::new(10_000);
        let roots = s.charted_roots(&x0, &x1, 1.0, &starts, tol, &budget);
        assert!(roots.iter().any(Option::is_some));
        let r = s.steer(&x0, &x1, &OptimalOptions::default()).unwrap();
        assert_eq!(r.local_optimality, LocalOptimality::Verified);
        assert!(r.cost <= r.baseline_cost.unwrap());
        assert_eq!(r.work, budget.used());
    }

    /// A tiny work budget is spent before chained:5 is solved: the typed
    /// error names the work done and the budget.
    #[test]
    fn a_tiny_budget_gives_the_typed_error() {
        let c = crate::Chained::new(5).unwrap();
        let s = OptimalSteerer::new(&c).unwrap();
        let opts = OptimalOptions {
            max_work: 3,
            check_local: false,
            ..OptimalOptions::default()
        };
        let (x0, x1) = ([0.0; 5], [0.4, -0.3, 0.5, 0.2, -0.6]);
        match s.steer(&x0, &x1, &opts) {
            Err(e @ SystemError::OptimalBudget { work, limit }) => {
                assert_eq!((work, limit), (3, 3));
                assert!(e.to_string().contains('3'), "{e}");
            }
            other => panic!("{other:?}"),
        }
        // The default budget solves it.
        let r = s.steer(&x0, &x1, &OptimalOptions::default()).unwrap();
        assert!(r.error < 1e-10);
    }

    /// The fifth of the bench's seeded `chained:5` pairs: with a
    /// continuation stage that gains less than two digits in eight Newton
    /// iterations halved rather than ground on, the search ends at a
    /// verified local minimum no dearer than the exact steering's controls
    /// and than 50.3805 (the extremal it reached when such stages ground
    /// on had a conjugate point at `t = 0.92` and cost 63.69).
    #[test]
    fn the_fifth_chained5_pair_ends_at_a_verified_minimum() {
        let c = crate::Chained::new(5).unwrap();
        let s = OptimalSteerer::new(&c).unwrap();
        let mut rng = crate::SeededRng::from_state(0x0971_3A1B_5EED_0001);
        let mut pairs = (0..5).map(|_| {
            let x0: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let x1: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
            (x0, x1)
        });
        let (x0, x1) = pairs.nth(4).unwrap();
        let r = s.steer(&x0, &x1, &OptimalOptions::default()).unwrap();
        assert!(r.error < 1e-10, "{}", r.error);
        assert_eq!(r.local_optimality, LocalOptimality::Verified);
        let baseline = r.baseline_cost.expect("the exact steering steers it");
        assert!(r.cost <= baseline, "{} vs {baseline}", r.cost);
        assert!(r.cost <= 50.3805 * (1.0 + 1e-9), "{}", r.cost);
    }

    /// The checks of a solve reuse the final controls and the shooting's
    /// conjugate-point scan where the final correction kept its root: the
    /// answer is the one of the checks run afresh on the returned costate
    /// (rigid body, `chained:4`, the Brockett closed form; seeded pairs).
    #[test]
    fn the_reused_checks_are_the_fresh_ones() {
        let systems: Vec<Box<dyn ControlSystem>> = vec![
            Box::new(crate::RigidBody::new()),
            Box::new(crate::Chained::new(4).unwrap()),
            Box::new(Brockett::new()),
        ];
        let mut rng = crate::SeededRng::from_state(0x5EED_C4EC);
        for sys in &systems {
            let s = OptimalSteerer::new(sys.as_ref()).unwrap();
            let n = sys.state_names().len();
            for _ in 0..4 {
                let x0: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let x1: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
                let r = s.steer(&x0, &x1, &OptimalOptions::default()).unwrap();
                let fresh = s.local(&x0, &r.costate0, 1.0, None, None);
                assert_eq!(r.local_optimality, fresh, "{} {x0:?} -> {x1:?}", sys.name());
                assert_ne!(fresh, LocalOptimality::NotChecked);
            }
        }
    }

    /// The goals `(2 lifts + 1)^P`: at the limit counted, above it (and
    /// where the power overflows) a typed error.
    #[test]
    fn the_goal_count_is_bounded() {
        let opts = |lifts| OptimalOptions {
            lifts,
            ..OptimalOptions::default()
        };
        let max = OptimalOptions::MAX_LIFTS;
        assert_eq!(opts(max).goal_count(2), Ok(OptimalOptions::MAX_GOALS));
        assert_eq!(opts(1).goal_count(6), Ok(729));
        assert_eq!(opts(0).goal_count(1000), Ok(1));
        for (lifts, periodic) in [(1, 7), (max, 3), (1, 100), (usize::MAX, 1), (2, usize::MAX)] {
            assert_eq!(
                opts(lifts).goal_count(periodic),
                Err(ParameterError::Goals {
                    lifts,
                    periodic,
                    limit: OptimalOptions::MAX_GOALS
                })
            );
        }
    }

    /// The final correction holds the exact endpoint to
    /// [`OptimalOptions::ENDPOINT_TOLERANCE`]: from a costate far from the
    /// root its few passes cannot get there, and the answer is a typed
    /// error, not controls that miss the goal; a NaN costate is an error too.
    #[test]
    fn the_final_correction_enforces_the_endpoint_tolerance() {
        let rb = crate::RigidBody::new();
        let s = OptimalSteerer::new(&rb).unwrap();
        let (z0, z1) = ([0.0, 0.0, 0.0], [0.5, -0.3, 0.4]);
        let far = vec![8.0, -6.0, 9.0];
        match s.final_correction(&z0, &z1, (far, None), &z1, 1.0, false) {
            Err(SystemError::SteeringInexact {
                error, tolerance, ..
            }) => {
                assert!(error > tolerance || error.is_nan(), "{error} {tolerance}");
            }
            Ok((_, zf, _)) => {
                let e = max_abs(&state_difference(&[], &zf, &z1));
                panic!("returned Ok at error {e}");
            }
            Err(e) => panic!("{e}"),
        }
        let nan = vec![f64::NAN; 3];
        assert!(
            s.final_correction(&z0, &z1, (nan, None), &z1, 1.0, false)
                .is_err()
        );
    }

    /// A Brockett extremal turning `3 pi` over `[0, 1]` (a circle and a
    /// half): the exponential map is singular where the first circle
    /// closes, at `t = 2 pi / omega = 2 / 3`, so the extremal is not
    /// verified and the conjugate point is found in the grid interval
    /// after it.
    #[test]
    fn a_long_extremal_has_a_conjugate_point() {
        let b = Brockett::new();
        let s = OptimalSteerer::new(&b).unwrap();
        let (z0, t) = ([0.3, -0.2, 0.1], 1.0);
        let omega = 3.0 * std::f64::consts::PI;
        // u = (1, 0) at t = 0 turning at omega = 2 p_z.
        let pz = omega / 2.0;
        let p0 = [1.0 + z0[1] * pz, -z0[0] * pz, pz];
        let tc = 2.0 * std::f64::consts::PI / omega;
        match s.local(&z0, &p0, t, None, None) {
            LocalOptimality::ConjugatePoint { t: found } => {
                assert!(found >= tc && found <= tc + t / 32.0, "{found} vs {tc}");
            }
            other => panic!("{other:?}"),
        }
        // Stopped before the first circle closes, the same extremal is
        // verified.
        let half = 0.9 * tc;
        assert_eq!(
            s.local(&z0, &p0, half, None, None),
            LocalOptimality::Verified
        );
    }
}
