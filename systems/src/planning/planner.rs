//! The planner of a scene: its construction (the exact steering of the
//! car's chained form, the start and goal checked) and the queries on a
//! path found (re-check, endpoint, plot).

use crate::{Controls, LieSystemSteerer, Trajectory};

use super::chart::{LEG_TURN, MAX_LEGS, from_chart, into_chart, legs_for};
use super::collision::World;
use super::error::{PlanError, PoseProblem};
use super::local::Local;
use super::scene::Scene;
use super::search::{PlanOptions, PlanResult};
use super::vehicle::{Vehicle, VehicleState};

/// The motion planner of a [`Scene`]: a lattice search over motion
/// primitives a car follows, then (as the fallback) RRT-Connect, over
/// certified exact steering of the vehicle's chained form.
///
/// A [`Scene`] (the JSON of the design: car geometry, start and goal
/// `(x, y, theta, phi)`, workspace bounds, limits on `|phi|` and
/// `|theta|`, obstacles; optionally another [`Vehicle`]: the unicycle, the
/// car with a trailer, a spec file in chained form) is planned by
/// [`Planner::plan`] — one planner for every vehicle, which gives the
/// chained dimension, the map to its physical state and its bodies, and
/// the bounds of the certification (see [`Vehicle`]):
///
/// 0. **Lattice search: A\* over primitives, as a driver moves** (the
///    kinematic car's; the other vehicles start at RRT-Connect). From a
///    pose the primitives are controls of the chained form with `b1 = +-1
///    / sqrt(1 + z3^2)` (forwards or backwards at unit speed): either the
///    steering moves at a constant chained rate (`b2` constant) to one of
///    five levels in `[-0.97 phi_max, 0.97 phi_max]` over 1 m, or the
///    steering swings to full lock either way or straight and is held
///    (`b2 = 0`) while the car drives until it is blocked (at most 4 m,
///    cut at the last certified point with some room) — the wheels turning
///    first at standstill only where the standstill rule allows (a gear
///    change, the start). Every primitive is certified as below (collision,
///    limits, `|dphi/ds|`), so a returned path obeys the rules by
///    construction. The search is best-first on `g + 1.5 h` with `g` the
///    objective's cost (length, steering, a penalty per gear change) and
///    `h` the largest of an obstacle-aware distance (Dijkstra on a grid of
///    the plane, cells a disc about the rear axle cannot touch obstacles
///    in), the turning radius times the heading error, and 0.8 times the
///    cost of reaching the pose in free space (Dijkstra over arcs of full
///    lock or straight, with gear changes, on a grid of the target's
///    frame); poses are hashed on a grid (0.3 m, 0.1 rad, the steering
///    level, the gear; six times finer where the clearance is below
///    0.5 m). From poses near the target the exact steering below tries
///    the final connection; the cheapest connection found (the search
///    goes on a while after the first) ends the search. The search starts
///    at the tighter end (the start or the goal, whichever is closer to
///    the obstacles) and a path found from the goal is reversed (`b(t) ->
///    -b(T - t)`: the same path backwards, with the same length, gear
///    changes, stops and clearance), because the lattice is exact at its
///    root and the final connection needs room. It expands at most
///    [`PlanOptions::lattice_expansions`](crate::PlanOptions::lattice_expansions)
///    poses, and gives up when none it expanded came near the target (6 m,
///    1.6 rad, where the final connection is tried) within a fifteenth of
///    them: the target is out of its reach, and RRT-Connect's time is not
///    spent on it. Come near from afar (its root beyond the 6 m, where
///    parking in place needs the whole budget), it also stops once a
///    fifteenth of its budget of expansions after its first try found no
///    connection: the target is not
///    approached from where it arrived (the yard's goal, facing a wall, is
///    entered only from behind), and RRT-Connect finds the approach.
///    Without a path, RRT-Connect runs on what the lattice
///    explored: the poses it expanded join the tree of its root (each with
///    its primitive as the edge; the goal tree's reversed), so that the
///    lattice's certified moves out of the tight end and across the scene
///    are not lost.
///    **The driver's manoeuvre** is the first connection tried between
///    two poses (the final connection, RRT-Connect's and the
///    improvement's): in one gear, the steering swings to a level (full
///    lock either way or straight, `z2 = +-tan(0.97 phi_max) (1 +
///    z3^2)^(3/2) / l` at the smallest `|theta|` of the turn), holds it,
///    swings to a second and a third, and swings to the target's steering
///    angle; a swing moves `z2` at a constant rate per metre along `x`
///    (75 % of the rate bound) or at standstill where the rule allows it.
///    With `z2` piecewise linear in `z1`, `z3` and `z4` are its first and
///    second integrals: the three hold lengths solve `z1`, `z3` (linear)
///    and `z4` (quadratic) in closed form, so the manoeuvre ends at the
///    target exactly (to rounding). The final connection also aims at the
///    target's **ring**: the poses one certified move with the steering
///    held (1 to 5 m forwards or backwards) from the target, the move
///    appended. Before the lattice, when the tighter end has less than
///    1 m of clearance and is boxed in fore and aft, the **way out**
///    searches from it by number of moves: each move turns the wheels at
///    its stop to full lock (the heading turning towards the other end's
///    side), holds it or swings it while moving to straight or the other
///    lock, the angle followed as the heading turns, and drives until
///    blocked (cut at the certified contact) or half way; the gear
///    changes at every stop, and a beam keeps per 5 cm of `x` two
///    distinct poses, those still boxed in fore and aft first, then those
///    turned farthest. After each move the **driver's exit** (lock,
///    swing to the other lock, hold, swing to straight, straight on; the
///    two holds solved by Newton's method so that it ends at the other
///    end exactly), the manoeuvre and the ring are tried; the cheapest
///    path of both first gears is the path.
/// 1. **Sampling planner: RRT-Connect.** Two trees grow from the start and
///    from the goal. An iteration samples a collision-free state (uniform
///    in the bounds and limits, part of the time near the start or the
///    goal), *extends* one tree towards it and tries to *connect* the other
///    tree to the new node; the trees swap roles every iteration. The
///    trees start with the rings of the start and of the goal. The node
///    the connection starts from is the nearest by the car's cost of the
///    move in one gear in free space (for the kinematic car: Dijkstra over
///    arcs of full lock either way or straight, as the lattice's
///    heuristic, on a grid of the node's frame, 9 m either way), the
///    weighted distance where the new node is beyond that grid or out of
///    reach in one gear: the nearest in the plane is often a node the car
///    cannot reach without backing up. The random
///    numbers come from [`SeededRng`](crate::SeededRng), so a seed
///    reproduces a plan.
/// 2. **Local planner: exact steering.** Between two states the controls are
///    the exact steering of the chained form
///    ([`LieSystemSteerer::new_chained`](crate::LieSystemSteerer::new_chained), reached
///    through the car's feedback): polynomial chained inputs on one
///    or two segments whose exact endpoint is the target to rounding. On a
///    segment the chained state is a polynomial in time (`z1' = b1`,
///    `z2' = b2`, `z3' = b1 z2`, `z4' = b1 z3`; in `R^n`, `z_(k+1)' = b1
///    z_k`), evaluated exactly. An
///    extension keeps the certified prefix of the steered path (at most
///    [`PlanOptions::step`] of travel along `x`); the goal tree stores its
///    edges time-reversed (`b(t) -> -b(T - t)`, the same path backwards).
/// 3. **Certification of every local path.** The exact trajectory is walked
///    in steps. At a point with clearance `c` (distance from the footprint
///    to the obstacles and to the boundary, parry distance queries, see
///    [`World`]) the step `h` is accepted only if a bound on how
///    far *any* point of the footprint can move during the step,
///    `sup|dx| + sup|dy| + R sup|dtheta|` with `R` the distance from the rear
///    axle to the farthest footprint corner, is below `c - margin / 2`. The
///    suprema over the whole step come from the Taylor coefficients of the
///    polynomial trajectory (`sup_[0,h] |p(s0 + s) - p(s0)| <= sum_k |p_k|
///    h^k`, and `|d atan| <= |d tan|`), so the footprint never comes closer
///    than `margin / 2` between the points and at least `margin` at them:
///    the whole swept area is certified, not only point samples (for a
///    vehicle of several bodies, the largest of their bounds against the
///    smallest of their clearances: [`Vehicle`]). The limits
///    `|theta| <= theta_max`, `|phi| <= phi_max` are certified on every step
///    the same way (interval bounds on `tan theta = z3` and `tan phi = l z2
///    / (1 + z3^2)^(3/2)`). Steps are halved where needed.
///    On a moving segment the steering rate per metre travelled is
///    certified the same way: with `P = b2 (1 + z3^2) - 3 b1 z2^2 z3` (a
///    polynomial), `dphi/ds = l P / (b1 (1 + z3^2)^3 (1 + tan^2 phi))`, so
///    `|dphi/ds| <= l sup|P| / (inf|b1| (1 + inf z3^2)^3 (1 + inf tan^2
///    phi))` over a step, below [`PlanOptions::max_steering_rate`](crate::PlanOptions::max_steering_rate).
/// 4. **Where the wheels turn.** A segment with `b1 = 0` turns the wheels
///    at standstill; [`PlanOptions::standstill`](crate::PlanOptions::standstill) allows it anywhere, only
///    at stops (a gear change, i.e. a sign change of `b1` between moving
///    segments, the start, the goal: [`Standstill::AtStops`](crate::Standstill::AtStops), the
///    default) or never. Each tree node knows the gear the path arrives (or
///    leaves) in, so every local path is checked against the rule where it
///    is added.
/// 5. **Improvement.** The path found is cut at every segment end (and
///    inside long segments), joined greedily (from each waypoint, the
///    farthest later one that one certified local path reaches), then
///    improved by random shortcuts between two points along the path (at
///    random times on random legs, nearby legs more often), each a
///    certified local path obeying the rules, kept only when it lowers the
///    cost (and the whole path still obeys the standstill rule) of [`PlanOptions::objective`](crate::PlanOptions::objective) ([`crate::Objective`]: length, gear
///    changes, steering variation); it stops after
///    [`PlanOptions::improve_iterations`](crate::PlanOptions::improve_iterations) attempts, many failures in a row
///    or at [`PlanOptions::max_time`](crate::PlanOptions::max_time). The returned path's cost is never
///    above the first path's ([`PlanResult::first_cost`](crate::PlanResult::first_cost)).
///
/// 6. **Charts.** The chained coordinates need `|theta| < pi/2`: they are
///    a chart of the car's states about the heading 0, and `theta_max` is
///    the limit of a chart about its axis. The car is invariant under the
///    rotations of the plane, so the chart of angle `alpha` is the scene
///    turned by `-alpha` (start, goal and obstacles; the bounds the
///    bounding box of the turned box, with the four corner triangles
///    between them as obstacles: a footprint is inside the box exactly
///    when it is inside the bounding box and clear of the triangles, at
///    the same clearance), planned by the steps above unchanged, its path
///    turned back by `alpha`. When the start and the goal are within
///    `theta_max` of 0, the path is planned in the scene's own chart (one
///    leg, `alpha = 0`). Otherwise it is planned in `k` legs, `k` the
///    fewest with a heading turn of at most `1.5 theta_max` each (the
///    leg's ends within `0.75 theta_max` of its chart's axis; at most four
///    legs: a larger turn is refused by [`Planner::new`]). First the
///    driver's turn: from the start, the way out's moves (step 3: full lock
///    towards the goal's heading, driven until the certified contact or the
///    heading's limit, stopping there or half way), each a leg in the
///    chart of its start's heading, the gear changing at every stop (where
///    the wheels turn), a small beam of the stops turned farthest; from a
///    stop within `1.5 theta_max` of the goal's heading the rest is one leg
///    in the chart of their middle heading (the manoeuvre in the next gear;
///    if that fails for both first gears, a second search also plans in
///    that chart from a few stops); at most three moves and four legs, the
///    cheapest path of the first depth that reaches the goal. When it
///    finds nothing: each leg in the
///    chart of its ends' middle heading, through `k - 1` intermediate
///    poses drawn collision-free (seeded; headings near equal steps from
///    the start's to the goal's, the steering straight or at full lock,
///    the best of a few draws by the car's free-space cost from the start
///    and to the goal). Each leg is planned with the time left; the first
///    set of intermediate poses whose legs are all found gives the path, a
///    few more are tried while time is left and the cheapest kept. The
///    certification, the limits and the rate bound hold on each leg, in
///    its chart; the joined controls obey the standstill rule as one path
///    (an intermediate pose is a stop only where the gear changes), and
///    the measures of the whole path are computed over the joined legs
///    (length, gear changes, turns at standstill and steering do not
///    depend on the chart). [`PlanResult::legs`](crate::PlanResult::legs)
///    has each leg's chart and controls; [`Planner::recheck_legs`] and
///    [`Planner::endpoint_legs`] evaluate them in the scene's frame.
///
/// The result ([`PlanResult`]) has the chained controls (the concatenated
/// segments), the measures of the path ([`crate::PathQuality`]), the path states (exact, sampled), the final pose error of the
/// exact endpoint (re-simulated by [`crate::simulate`] with
/// [`crate::Method::Exact`]) and the minimum clearance; when no path is
/// found within the budget, `found` is false and [`PlanStats`](crate::PlanStats) tells what
/// was explored.
///
/// # Examples
///
/// ```
/// use lie_systems::{PlanOptions, Planner, Scene};
///
/// let scene = Scene::from_json(r#"{
///   "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
///   "start": [0, 0, 0, 0], "goal": [12, 3, 0, 0],
///   "bounds": {"min": [-2, -4], "max": [20, 8]},
///   "limits": {"phi_max": 0.6, "theta_max": 1.2},
///   "obstacles": [{"ball": {"center": [8, 0], "radius": 1.0}}]
/// }"#).unwrap();
/// let planner = Planner::new(scene).unwrap();
/// let r = planner.plan(&PlanOptions::default(), &mut |_| {}).unwrap();
/// assert!(r.found);
/// let q = r.quality.unwrap();
/// assert!(q.cost <= r.first_cost && q.rolling_turns == 0);
/// assert!(r.certified_steering_rate <= 2.0 + 1e-9);
/// assert!(r.final_error < 1e-9);
/// assert!(r.min_clearance > 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct Planner {
    pub(super) scene: Scene,
    pub(super) world: World,
    /// The worlds of the further bodies (the trailer's tractor).
    pub(super) more: Vec<World>,
    pub(super) vehicle: Vehicle,
    pub(super) steerer: LieSystemSteerer,
    /// `tan(phi_max)`, `tan(theta_max)`.
    pub(super) tan_phi: f64,
    pub(super) tan_theta: f64,
    /// The smaller of the clearances of the start and the goal.
    pub(super) end_clearance: f64,
    /// Whether the goal's clearance is below the start's.
    pub(super) goal_tighter: bool,
}

/// Clearances above this are not computed exactly (the planner moves
/// less than this between checks anyway).
pub(super) const CAP: f64 = 1.5;

impl Planner {
    /// The planner of `scene`: derives the exact steering of the car's
    /// chained form and checks the start and the goal.
    ///
    /// # Errors
    ///
    /// [`PlanError::Pose`] when the start or the goal is outside the bounds,
    /// in collision (touching counts) or outside the limit on `|phi|`, or
    /// when an end is outside the scene's own chart (`|theta| >
    /// theta_max`) and the goal's heading is turned from the start's by
    /// more than four legs of `1.5 theta_max` ([`PoseProblem::Turn`]); the
    /// errors of the steering derivation.
    pub fn new(scene: Scene) -> Result<Planner, PlanError> {
        let vehicle = scene.vehicle.clone();
        let steerer = vehicle.steerer().clone();
        let world = scene.world();
        let more = vehicle.bodies()[1..]
            .iter()
            .map(|b| World::new(b, scene.obstacles.clone(), scene.bounds))
            .collect();
        let mut planner = Planner {
            tan_phi: scene.limits.phi_max.tan(),
            tan_theta: scene.limits.theta_max.tan(),
            scene,
            world,
            more,
            vehicle,
            steerer,
            end_clearance: f64::INFINITY,
            goal_tighter: false,
        };
        let scene = &planner.scene;
        let mut end_clearance = f64::INFINITY;
        let mut goal_tighter = false;
        for (what, x) in [("start", scene.start), ("goal", scene.goal)] {
            let bad = |problem: PoseProblem| PlanError::Pose {
                what,
                pose: x.to_vec(),
                problem,
            };
            if planner.vehicle.has_angle() && x[3].abs() > scene.limits.phi_max {
                return Err(bad(PoseProblem::Phi {
                    value: x[3].abs(),
                    max: scene.limits.phi_max,
                }));
            }
            // Across charts (a leg per chart, each turning the heading by
            // at most LEG_TURN theta_max) when an end is outside the
            // scene's own chart.
            let tm = scene.limits.theta_max;
            let turn = scene.goal[2] - scene.start[2];
            if what == "goal"
                && (scene.start[2].abs() > tm || x[2].abs() > tm)
                && legs_for(turn, tm) > MAX_LEGS
            {
                return Err(bad(PoseProblem::Turn {
                    value: turn.abs(),
                    max: MAX_LEGS as f64 * LEG_TURN * tm,
                }));
            }
            let (c, which) = planner.clearance_detail(&x, CAP);
            if c < 0.0 || (c == 0.0 && which.is_none()) {
                return Err(bad(PoseProblem::OutsideBounds {
                    min: scene.bounds.min,
                    max: scene.bounds.max,
                }));
            }
            if c <= 0.0 || planner.intersects(&x) {
                return Err(bad(PoseProblem::Collision { obstacle: which }));
            }
            goal_tighter = c < end_clearance;
            end_clearance = end_clearance.min(c);
        }
        planner.end_clearance = end_clearance;
        planner.goal_tighter = goal_tighter;
        Ok(planner)
    }

    /// The clearance of the vehicle at `x`: the smallest of its bodies'
    /// ([`World::clearance_detail`]), and the obstacle nearest.
    pub(super) fn clearance_detail(&self, x: &VehicleState, cap: f64) -> (f64, Option<usize>) {
        let (poses, k) = self.vehicle.poses(x);
        let mut best = (f64::INFINITY, None);
        for (w, p) in std::iter::once(&self.world)
            .chain(&self.more)
            .zip(&poses[..k])
        {
            let c = w.clearance_detail(p[0], p[1], p[2], cap);
            if c.0 < best.0 {
                best = c;
            }
        }
        best
    }

    /// The clearance of the vehicle at `x`, the smallest of its bodies'
    /// ([`World::clearance`]); NaN when a body's is.
    pub(super) fn clearance(&self, x: &VehicleState, cap: f64) -> f64 {
        let (poses, k) = self.vehicle.poses(x);
        std::iter::once(&self.world)
            .chain(&self.more)
            .zip(&poses[..k])
            .map(|(w, p)| w.clearance(p[0], p[1], p[2], cap))
            .fold(
                f64::INFINITY,
                |a, c| if a.is_nan() || c >= a { a } else { c },
            )
    }

    /// Whether a body of the vehicle at `x` intersects an obstacle or
    /// leaves the bounds ([`World::intersects`]).
    pub(super) fn intersects(&self, x: &VehicleState) -> bool {
        let (poses, k) = self.vehicle.poses(x);
        std::iter::once(&self.world)
            .chain(&self.more)
            .zip(&poses[..k])
            .any(|(w, p)| w.intersects(p[0], p[1], p[2]))
    }

    /// The reaches of the bodies' footprints from their reference points
    /// ([`crate::Footprint::reach`]), as [`Vehicle::bodies`].
    pub(super) fn reaches(&self) -> Vec<f64> {
        std::iter::once(&self.world)
            .chain(&self.more)
            .map(|w| w.footprint().reach())
            .collect()
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The collision world of the first of the vehicle's bodies (the car,
    /// the unicycle, the trailer; [`Scene::world`]).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    pub(super) fn z(&self, x: &VehicleState) -> VehicleState {
        self.vehicle.to_chained(x)
    }

    pub(super) fn physical(&self, z: &VehicleState) -> VehicleState {
        self.vehicle.from_chained(z)
    }

    /// Whether the goal is closer to the obstacles than the start.
    pub(super) fn goal_is_tighter(&self) -> bool {
        self.goal_tighter
    }

    pub(super) fn margin(&self, opts: &PlanOptions) -> f64 {
        opts.margin.min(self.end_clearance / 3.0)
    }

    /// Re-checks a path in the scene's own chart: [`Planner::recheck_legs`]
    /// of the one leg `controls` with `alpha = 0`.
    ///
    /// # Errors
    ///
    /// As [`Planner::recheck_legs`].
    pub fn recheck(
        &self,
        controls: &Controls,
        spacing: f64,
    ) -> Result<Result<usize, VehicleState>, PlanError> {
        self.recheck_legs(&[(0.0, controls.clone())], spacing)
    }

    /// Re-checks a path of legs ([`PlanResult::legs`](crate::PlanResult::legs):
    /// the chart's angle `alpha` and the leg's chained controls, from the
    /// start, each leg from the exact end of the one before): the exact
    /// trajectory of each leg, evaluated every `spacing` of footprint
    /// motion (by the certification's bound of how far a point of a body
    /// moves over each of 64 pieces of a segment, the samples spread over
    /// each piece in proportion to its bound, and at every segment end),
    /// turned back into the scene's frame, must not intersect an obstacle
    /// or leave the bounds with any body (parry's intersection test in the
    /// scene itself, not in the turned charts). Returns the number of
    /// poses checked, or the first pose that fails.
    ///
    /// # Errors
    ///
    /// The pose (the vehicle's state, e.g. `(x, y, theta, phi)`, in the
    /// scene's frame) that intersects; [`PlanError`] for controls the
    /// planner cannot evaluate.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_systems::{PlanOptions, Planner, Scene};
    ///
    /// // A goal turned by 1.6 rad, beyond theta_max = 1.2: one leg in
    /// // the chart of the middle heading 0.8.
    /// let scene = Scene::from_json(r#"{
    ///   "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
    ///   "start": [0, 0, 0, 0], "goal": [8, 8, 1.6, 0],
    ///   "bounds": {"min": [-4, -6], "max": [16, 16]},
    ///   "limits": {"phi_max": 0.6, "theta_max": 1.2}
    /// }"#).unwrap();
    /// let planner = Planner::new(scene).unwrap();
    /// let r = planner.plan(&PlanOptions::default(), &mut |_| {}).unwrap();
    /// assert!(r.found && r.legs.len() == 1 && (r.legs[0].0 - 0.8).abs() < 1e-12);
    /// assert!(r.final_error < 1e-6);
    /// assert!(planner.recheck_legs(&r.legs, 0.01).unwrap().is_ok());
    /// let end = planner.endpoint_legs(&r.legs).unwrap();
    /// assert!((end[2] - 1.6).abs() < 1e-6);
    /// ```
    pub fn recheck_legs(
        &self,
        legs: &[(f64, Controls)],
        spacing: f64,
    ) -> Result<Result<usize, VehicleState>, PlanError> {
        let reach = self.reaches();
        let mut pose = self.scene.start;
        let mut count = 0;
        for (alpha, controls) in legs {
            let loc = Local::new(self.z(&into_chart(&pose, *alpha)), controls)?;
            if loc.segs.is_empty() {
                continue;
            }
            let at = |k: usize, s: f64| from_chart(&self.physical(&loc.at(k, s)), *alpha);
            if count == 0 {
                count = 1;
                let first = at(0, 0.0);
                if self.intersects(&first) {
                    return Ok(Err(first));
                }
            }
            for (k, g) in loc.segs.iter().enumerate() {
                // The certification's bound of the footprint motion over each
                // of 64 pieces of the segment (never below the travel along
                // x), and samples where its running sum crosses the multiples
                // of (about) `spacing`, spread over each piece in proportion.
                const PIECES: usize = 64;
                let h = g.dur / PIECES as f64;
                let motion: Vec<f64> = (0..PIECES)
                    .map(|i| {
                        let s0 = h * i as f64;
                        let p: Vec<lie_reduction::UPoly> =
                            g.z.iter().map(|p| p.shift(s0)).collect();
                        self.vehicle
                            .motion(
                                &p,
                                &reach,
                                &|p: &lie_reduction::UPoly| p.variation_bound(h),
                                &|p: &lie_reduction::UPoly| p.sup_abs_bound(h),
                            )
                            .max(g.b[0].shift(s0).sup_abs_bound(h) * h)
                    })
                    .collect();
                let total: f64 = motion.iter().sum();
                let n = ((total / spacing.max(1e-6)).ceil() as usize).max(1);
                let (mut i, mut before) = (0, 0.0);
                for j in 1..=n {
                    let target = total * j as f64 / n as f64;
                    while i + 1 < PIECES && before + motion[i] < target {
                        before += motion[i];
                        i += 1;
                    }
                    let within = if motion[i] > 0.0 {
                        ((target - before) / motion[i]).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    let s = if j == n {
                        g.dur
                    } else {
                        h * (i as f64 + within)
                    };
                    let x = at(k, s);
                    count += 1;
                    if self.intersects(&x) {
                        return Ok(Err(x));
                    }
                }
            }
            let last = loc.segs.len() - 1;
            pose = at(last, loc.segs[last].dur);
        }
        Ok(Ok(count))
    }

    /// The exact endpoint of `controls` from the start, by the planner's
    /// polynomial evaluation of the chained form.
    ///
    /// # Errors
    ///
    /// [`PlanError`] for controls the planner cannot evaluate.
    pub fn endpoint(&self, controls: &Controls) -> Result<VehicleState, PlanError> {
        self.endpoint_legs(&[(0.0, controls.clone())])
    }

    /// The exact endpoint of a path of legs ([`Planner::recheck_legs`])
    /// from the start, in the scene's frame: each leg evaluated in its
    /// chart from the end of the one before.
    ///
    /// # Errors
    ///
    /// [`PlanError`] for controls the planner cannot evaluate.
    pub fn endpoint_legs(&self, legs: &[(f64, Controls)]) -> Result<VehicleState, PlanError> {
        let mut pose = self.scene.start;
        for (alpha, controls) in legs {
            let loc = Local::new(self.z(&into_chart(&pose, *alpha)), controls)?;
            if let Some(z) = loc.end() {
                pose = from_chart(&self.physical(&z), *alpha);
            }
        }
        Ok(pose)
    }

    /// Draws the scene (obstacles, walls of the bounds), the path and the
    /// footprint along it (`outlines` of them) to an SVG file.
    ///
    /// # Errors
    ///
    /// [`PlanError::System`] when the plot cannot be written.
    pub fn plot(
        &self,
        path: &std::path::Path,
        title: &str,
        result: &PlanResult,
        outlines: usize,
    ) -> Result<(), PlanError> {
        let traj = if result.found {
            result.path.clone()
        } else {
            Trajectory {
                t: vec![0.0, 1.0],
                states: vec![self.scene.start.to_vec(), self.scene.goal.to_vec()],
            }
        };
        // The first body along the path; the further ones (the tractor)
        // as the obstacles' outlines are drawn, at the same samples.
        let mut extra = self.scene.outlines();
        let n = traj.states.len();
        let step = (n / outlines.max(1)).max(1);
        for (b, geo) in self.vehicle.bodies().iter().enumerate().skip(1) {
            for s in traj.states.iter().step_by(step) {
                let Some(x) = VehicleState::new(s) else {
                    continue;
                };
                let p = self.vehicle.poses(&x).0[b];
                extra.push(geo.corners(p[0], p[1], p[2]).to_vec());
            }
        }
        crate::plot_car_path(
            path,
            title,
            &traj,
            &self.vehicle.bodies()[0],
            outlines,
            &extra,
        )?;
        Ok(())
    }
}
