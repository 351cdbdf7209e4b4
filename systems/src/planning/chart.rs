//! Charts: the chained form in a rotated frame. The car is invariant
//! under the rotations of the plane, so the scene turned by `-alpha` is
//! planned by the planner unchanged and its path turned back by `alpha`;
//! a turn too large for one chart goes through intermediate poses, a leg
//! per chart (see [`Planner`]).

use std::time::Duration;

use crate::{Controls, Method, SeededRng, SimOptions, Trajectory, simulate};

use super::collision::{Bounds, Obstacle, ObstacleKind};
use super::error::{PlanError, PoseProblem};
use super::lattice::{Kinematic, PHI_FILL};
use super::local::{Local, concat};
use super::objective::{Side, Standstill, motions};
use super::planner::{CAP, Planner};
use super::scene::Scene;
use super::search::{Ctx, PlanOptions, PlanProgress, PlanResult, PlanStats, RATE_SLACK};
use super::vehicle::{VehicleKind, VehicleState};

/// The largest heading turn of one leg, in units of `theta_max`: its ends
/// within `0.75 theta_max` of its chart's axis, a quarter of `theta_max`
/// to spare either way for the manoeuvres.
pub(super) const LEG_TURN: f64 = 1.5;

/// The most legs (charts) of a path.
pub(super) const MAX_LEGS: usize = 4;

/// Sets of intermediate poses tried at most.
const ATTEMPTS: usize = 24;

/// Sets of intermediate poses tried after the first path found, for a
/// cheaper one (while time is left).
const IMPROVE_ATTEMPTS: usize = 2;

/// Intermediate poses drawn for each one tried (the best is tried).
const CANDIDATES: usize = 24;

/// The cost of a gear change (m) in the ranking of intermediate poses.
const MID_CUSP: f64 = 6.0;

/// The least clearance of an intermediate pose (m).
const MID_CLEARANCE: f64 = 0.3;

/// The most moves of the driver's turn before the rest is planned in one
/// chart.
const DRIVER_MOVES: usize = 3;

/// The stops kept after each move of the driver's turn.
const DRIVER_BEAM: usize = 4;

/// The stops of a depth of the driver's turn from which the rest is
/// planned when no manoeuvre reaches the goal.
const DRIVER_PLANS: usize = 2;

/// The point `p` turned by `angle` about the origin, `(s, c)` its sine
/// and cosine.
fn turn(p: [f64; 2], (s, c): (f64, f64)) -> [f64; 2] {
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The pose `x` (the reference point, the heading, the rest unchanged: the
/// steering and hitch angles are relative) in the chart of angle `alpha`:
/// its point turned by `-alpha`, its heading less `alpha`. The identity
/// for `alpha = 0`.
pub(super) fn into_chart(x: &VehicleState, alpha: f64) -> VehicleState {
    if alpha == 0.0 {
        return *x;
    }
    let mut y = *x;
    let p = turn([x[0], x[1]], (-alpha).sin_cos());
    y[0] = p[0];
    y[1] = p[1];
    y[2] = x[2] - alpha;
    y
}

/// The pose `x` of the chart of angle `alpha` in the scene's frame (the
/// inverse of [`into_chart`]).
pub(super) fn from_chart(x: &VehicleState, alpha: f64) -> VehicleState {
    into_chart(x, -alpha)
}

/// The number of legs of a turn of the heading by `turn` under the limit
/// `theta_max` (at least one): each turns it by at most [`LEG_TURN`]
/// `theta_max`.
pub(super) fn legs_for(turn: f64, theta_max: f64) -> usize {
    ((turn.abs() / (LEG_TURN * theta_max)).ceil() as usize).max(1)
}

impl Scene {
    /// The scene in the chart of angle `alpha`: start, goal and obstacles
    /// turned by `-alpha` ([`into_chart`]); the bounds the bounding box of
    /// the turned box, with the four right triangles between them (each
    /// on an edge of the turned box) as further obstacles after the
    /// scene's, so that a footprint is inside the bounds and clear of the
    /// triangles exactly when it is inside the turned box, at the same
    /// clearance (the distance to the box's boundary is the least of the
    /// distances to its edges, each the distance to its triangle). A
    /// triangle thinner than rounding (at a multiple of `pi/2`) is left
    /// out. The scene itself for `alpha = 0`.
    pub(super) fn rotated(&self, alpha: f64) -> Result<Scene, PlanError> {
        if alpha == 0.0 {
            return Ok(self.clone());
        }
        let sc = (-alpha).sin_cos();
        let geometry = |e| PlanError::Geometry {
            field: "a rotated chart".into(),
            source: e,
        };
        let mut obstacles = Vec::with_capacity(self.obstacles.len() + 4);
        for o in &self.obstacles {
            obstacles.push(
                match o.kind() {
                    ObstacleKind::Cuboid {
                        center,
                        half_extents,
                        angle,
                    } => Obstacle::cuboid(turn(*center, sc), *half_extents, angle - alpha),
                    ObstacleKind::Ball { center, radius } => {
                        Obstacle::ball(turn(*center, sc), *radius)
                    }
                    ObstacleKind::Polygon { points } => {
                        let p: Vec<[f64; 2]> = points.iter().map(|&p| turn(p, sc)).collect();
                        Obstacle::polygon(&p)
                    }
                }
                .map_err(geometry)?,
            );
        }
        let ([x0, y0], [x1, y1]) = (self.bounds.min, self.bounds.max);
        let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]].map(|p| turn(p, sc));
        let fold = |f: fn(f64, f64) -> f64, i: usize, init: f64| {
            corners.iter().fold(init, |m, p| f(m, p[i]))
        };
        let (min, max) = (
            [
                fold(f64::min, 0, f64::INFINITY),
                fold(f64::min, 1, f64::INFINITY),
            ],
            [
                fold(f64::max, 0, f64::NEG_INFINITY),
                fold(f64::max, 1, f64::NEG_INFINITY),
            ],
        );
        let bounds = Bounds::new(min, max).map_err(geometry)?;
        // The turned box counter clockwise: outside each edge `a -> b`
        // (to its right), the corner of the bounding box that the edge
        // cuts off.
        for i in 0..4 {
            let (a, b) = (corners[i], corners[(i + 1) % 4]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let apex = [
                if dy > 0.0 { max[0] } else { min[0] },
                if dx > 0.0 { min[1] } else { max[1] },
            ];
            let height = ((apex[0] - a[0]) * dy - (apex[1] - a[1]) * dx) / dx.hypot(dy);
            if height > 1e-9 * (1.0 + dx.hypot(dy)) {
                obstacles.push(Obstacle::polygon(&[a, apex, b]).map_err(geometry)?);
            }
        }
        Ok(Scene {
            vehicle: self.vehicle.clone(),
            start: into_chart(&self.start, alpha),
            goal: into_chart(&self.goal, alpha),
            bounds,
            limits: self.limits,
            obstacles,
        })
    }
}

/// One leg of a path across charts: the chart, the leg's start in the
/// scene's frame and the leg's plan in the chart.
#[derive(Clone)]
struct Leg {
    alpha: f64,
    from: VehicleState,
    to: VehicleState,
    result: PlanResult,
}

impl Planner {
    /// The planner of the chart of angle `alpha` for the leg `from -> to`
    /// (poses of the scene's frame), checked as [`Planner::new`].
    fn chart(
        &self,
        alpha: f64,
        from: &VehicleState,
        to: &VehicleState,
    ) -> Result<Planner, PlanError> {
        let mut s = self.scene.rotated(alpha)?;
        s.start = into_chart(from, alpha);
        s.goal = into_chart(to, alpha);
        // A leg lies in its chart: an end beyond the chart's limit would
        // make the leg's planner plan across charts itself, and its legs
        // would be read as one (the callers skip this leg).
        let tm = s.limits.theta_max;
        for (what, x) in [("start", &s.start), ("goal", &s.goal)] {
            if x[2].abs() > tm {
                return Err(PlanError::Pose {
                    what,
                    pose: x.to_vec(),
                    problem: PoseProblem::Turn {
                        value: x[2].abs(),
                        max: tm,
                    },
                });
            }
        }
        Planner::new(s)
    }

    /// The plan across charts when the start or the goal is outside the
    /// limits of the scene's own chart (`|theta| > theta_max`); `None`
    /// otherwise (one chart, [`Planner::plan`] as it is).
    pub(super) fn across_charts(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
        elapsed: &dyn Fn() -> Duration,
    ) -> Option<Result<PlanResult, PlanError>> {
        let sc = &self.scene;
        let tm = sc.limits.theta_max;
        if sc.start[2].abs() <= tm && sc.goal[2].abs() <= tm {
            return None;
        }
        Some(self.plan_legs(opts, progress, elapsed))
    }

    fn plan_legs(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
        elapsed: &dyn Fn() -> Duration,
    ) -> Result<PlanResult, PlanError> {
        let sc = &self.scene;
        let (ts, tg) = (sc.start[2], sc.goal[2]);
        let k = legs_for(tg - ts, sc.limits.theta_max);
        let mut rng = SeededRng::new(opts.seed);
        // The time left of the limit.
        let left = |now: Duration| opts.max_time.map(|t| t.saturating_sub(now));
        let mut stats = PlanStats {
            explored: [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]],
            ..PlanStats::default()
        };
        let mut best: Option<PlanResult> = None;
        let mut first_cost = f64::INFINITY;
        let mut found_at = None;
        let driven = if k > 1 {
            self.driver_turn(opts, progress, elapsed, &mut stats)?
        } else {
            None
        };
        if let Some(d) = driven {
            first_cost = d.quality.map_or(f64::INFINITY, |q| q.cost);
            best = Some(d);
        }
        // The intermediate poses drawn at random when the driver's turn
        // found nothing.
        let attempts = match (&best, k) {
            (Some(_), _) => 0,
            (None, 1) => 1,
            (None, _) => ATTEMPTS,
        };
        // The free-space costs from the start and to the goal (of the
        // kinematic car: the other vehicles rank by nothing).
        let curvature = PHI_FILL * sc.limits.phi_max.tan() / self.vehicle.scale();
        let kin: Vec<Kinematic> = if k > 1 && self.vehicle.kind() == VehicleKind::Car {
            [sc.start, sc.goal]
                .iter()
                .map(|x| Kinematic::new([x[0], x[1], x[2]], curvature, MID_CUSP))
                .collect()
        } else {
            Vec::new()
        };
        for attempt in 0..attempts {
            if found_at.is_some_and(|f| attempt > f + IMPROVE_ATTEMPTS) {
                break;
            }
            if left(elapsed()).is_some_and(|l| l.is_zero()) {
                break;
            }
            let Some(poses) = self.intermediate(k, &mut rng, &kin) else {
                continue;
            };
            let mut legs = Vec::with_capacity(k);
            for (i, w) in poses.windows(2).enumerate() {
                let (from, to) = (w[0], w[1]);
                let alpha = 0.5 * (from[2] + to[2]);
                let planner = match self.chart(alpha, &from, &to) {
                    Ok(p) => p,
                    Err(PlanError::Pose { .. }) => break,
                    Err(e) => return Err(e),
                };
                let t0 = elapsed();
                let leg_opts = PlanOptions {
                    seed: opts
                        .seed
                        .wrapping_add((attempt * MAX_LEGS + i) as u64 * 7919),
                    max_time: left(t0),
                    ..opts.clone()
                };
                let r =
                    planner.plan_clocked(&leg_opts, progress, &|| elapsed().saturating_sub(t0))?;
                add_stats(&mut stats, &r.stats, alpha);
                if !r.found {
                    break;
                }
                legs.push(Leg {
                    alpha,
                    from,
                    to,
                    result: r,
                });
            }
            if legs.len() < k {
                continue;
            }
            let Some(joined) = self.join(legs, opts) else {
                continue;
            };
            let cost = joined.quality.map_or(f64::INFINITY, |q| q.cost);
            if found_at.is_none() {
                found_at = Some(attempt);
                first_cost = cost;
            }
            if best
                .as_ref()
                .is_none_or(|b| cost < b.quality.map_or(f64::INFINITY, |q| q.cost))
            {
                best = Some(joined);
            }
        }
        stats.elapsed = elapsed();
        let mut result = best.unwrap_or_else(|| PlanResult::not_found(false, PlanStats::default()));
        let waypoints = result.stats.waypoints;
        result.stats = PlanStats { waypoints, ..stats };
        result.first_cost = first_cost;
        // The limit reached: the search stopped by it, or the improvement.
        result.time_limit_hit = opts.max_time.is_some_and(|t| result.stats.elapsed >= t);
        Ok(result)
    }

    /// The poses of a path of `k` legs: the start, `k - 1` intermediate
    /// poses, the goal; `None` when no intermediate pose was drawn. Each
    /// intermediate pose is the best of [`CANDIDATES`] drawn: headings near
    /// `k - 1` equal steps from the start's to the goal's, the steering
    /// straight or at full lock either way, the footprint's centre about
    /// the point as far between the start's and the goal's, at least
    /// [`MID_CLEARANCE`] from the obstacles and the bounds; the best by the
    /// car's free-space cost from the start plus that to the goal (the
    /// lattice's [`Kinematic`] grids, a gear change costing
    /// [`MID_CUSP`] m: an intermediate pose the car reaches in few moves
    /// from both ends).
    fn intermediate(
        &self,
        k: usize,
        rng: &mut SeededRng,
        kin: &[Kinematic],
    ) -> Option<Vec<VehicleState>> {
        let sc = &self.scene;
        let (ts, tg) = (sc.start[2], sc.goal[2]);
        let body = &self.vehicle.bodies()[0];
        let (w, ahead) = (body.length, 0.5 * body.length - body.rear_overhang);
        let centre = |x: &VehicleState| [x[0] + ahead * x[2].cos(), x[1] + ahead * x[2].sin()];
        let (c0, c1) = (centre(&sc.start), centre(&sc.goal));
        let lock = PHI_FILL * sc.limits.phi_max;
        let mut poses = vec![sc.start];
        for i in 1..k {
            let f = i as f64 / k as f64;
            let heading = ts + f * (tg - ts);
            let step = (tg - ts).abs() / k as f64;
            let mut best: Option<(f64, VehicleState)> = None;
            let mut drawn = 0;
            for _ in 0..20 * CANDIDATES {
                if drawn == CANDIDATES {
                    break;
                }
                let th = heading + 0.15 * step * rng.normal().clamp(-2.0, 2.0);
                let x = c0[0] + f * (c1[0] - c0[0]) + w * rng.normal();
                let y = c0[1] + f * (c1[1] - c0[1]) + w * rng.normal();
                let phi = [0.0, lock, -lock][below3(rng)];
                let q = self
                    .vehicle
                    .state(x - ahead * th.cos(), y - ahead * th.sin(), th, phi);
                if self.clearance(&q, CAP) < MID_CLEARANCE || self.intersects(&q) {
                    continue;
                }
                drawn += 1;
                let score: f64 = kin
                    .iter()
                    .map(|g| g.cost(q[0], q[1], q[2]).unwrap_or(f64::INFINITY))
                    .sum();
                if best.is_none_or(|b| score < b.0) {
                    best = Some((score, q));
                }
            }
            poses.push(best?.1);
        }
        poses.push(sc.goal);
        Some(poses)
    }

    /// The legs joined into one path of the scene's frame: the controls
    /// concatenated, the path and waypoints turned back, the measures of
    /// the whole path by [`Planner::quality`] (length, gear changes, turns
    /// at standstill, steering: none depends on the chart) and the
    /// standstill rule checked over it; the final error the largest
    /// distance of a leg's exact endpoint (turned back) to its target,
    /// and of the legs re-simulated in turn from the start
    /// ([`Planner::endpoint_legs`]) to the goal.
    fn join(&self, legs: Vec<Leg>, opts: &PlanOptions) -> Option<PlanResult> {
        let controls: Vec<Controls> = legs
            .iter()
            .map(|l| l.result.controls.clone())
            .collect::<Option<_>>()?;
        let joined = concat(&controls).ok()?;
        if !opts
            .standstill
            .allows(&motions(&joined), Side::End, Side::End)
        {
            return None;
        }
        let mut segs = Vec::new();
        for (l, c) in legs.iter().zip(&controls) {
            segs.extend(
                Local::new(self.z(&into_chart(&l.from, l.alpha)), c)
                    .ok()?
                    .segs,
            );
        }
        let quality = self.quality(&Local { segs }, &joined, &opts.objective);
        let mut path = Trajectory {
            t: Vec::new(),
            states: Vec::new(),
        };
        let mut waypoints: Vec<VehicleState> = Vec::new();
        let (mut final_error, mut t0) = (0.0f64, 0.0);
        let mut r = legs[0].result.clone();
        for (i, l) in legs.iter().enumerate() {
            let lr = &l.result;
            let back = |s: &[f64]| VehicleState::new(s).map(|x| from_chart(&x, l.alpha));
            let skip = usize::from(i > 0);
            for (t, s) in lr.path.t.iter().zip(&lr.path.states).skip(skip) {
                path.t.push(t0 + t);
                path.states.push(back(s)?.to_vec());
            }
            t0 += lr.path.t.last().copied().unwrap_or(0.0);
            waypoints.extend(
                lr.waypoints
                    .iter()
                    .skip(skip)
                    .map(|w| from_chart(w, l.alpha)),
            );
            let end = back(lr.path.states.last()?)?;
            final_error = end
                .iter()
                .zip(&l.to)
                .fold(final_error, |m, (a, b)| m.max((a - b).abs()));
            if i > 0 {
                r.min_clearance = r.min_clearance.min(lr.min_clearance);
                r.certified_clearance = r.certified_clearance.min(lr.certified_clearance);
                r.max_phi = r.max_phi.max(lr.max_phi);
                r.max_theta = r.max_theta.max(lr.max_theta);
                r.certified_steering_rate =
                    r.certified_steering_rate.max(lr.certified_steering_rate);
                r.stats.waypoints[0] += lr.stats.waypoints[0];
                r.stats.waypoints[1] += lr.stats.waypoints[1];
            }
        }
        r.controls = Some(joined);
        r.legs = legs
            .iter()
            .zip(controls)
            .map(|(l, c)| (l.alpha, c))
            .collect();
        r.path = path;
        r.waypoints = waypoints;
        // The whole path's error too: the legs re-simulated one after the
        // other from the start, each from where the last ended.
        let end = self.endpoint_legs(&r.legs).ok()?;
        let final_error = end
            .iter()
            .zip(&self.scene.goal)
            .fold(final_error, |m, (a, b)| m.max((a - b).abs()));
        r.final_error = final_error;
        r.quality = Some(quality);
        Some(r)
    }

    /// The driver's turn (see [`Planner`]): from the start, the certified
    /// moves of the way out ([`Planner::moves`]: the wheels turned
    /// at the stop to the full lock that turns the heading towards the
    /// goal's, driven until the certified contact or the chart's heading
    /// limit, stopping there or half way), each in the chart of its start's
    /// heading (its start on the chart's axis, a whole `theta_max` to turn
    /// either way), the gear changing at every stop: forwards first, then
    /// backwards first if that finds nothing. After each move the
    /// [`DRIVER_BEAM`] stops turned farthest are kept; from a stop within
    /// [`LEG_TURN`] `theta_max` of the goal's heading the rest is one
    /// leg in the chart of the middle heading: the driver's
    /// [`Planner::manoeuvre`] in the next gear. Only when neither first
    /// gear reaches the goal so, both are searched again with, at each
    /// depth where no manoeuvre reaches it, the planner of that chart from
    /// the first [`DRIVER_PLANS`] stops in reach. The moves are the legs up to there, no planning; at most
    /// [`DRIVER_MOVES`] moves and [`MAX_LEGS`] legs. The cheapest path by
    /// the objective of the first depth that reaches the goal; `None` when
    /// none does, or for vehicles other than the car, or when the wheels
    /// may never turn at standstill.
    fn driver_turn(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
        elapsed: &dyn Fn() -> Duration,
        stats: &mut PlanStats,
    ) -> Result<Option<PlanResult>, PlanError> {
        let sc = &self.scene;
        if self.vehicle.kind() != VehicleKind::Car || opts.standstill == Standstill::Never {
            return Ok(None);
        }
        let tg = sc.goal[2];
        let reach = LEG_TURN * sc.limits.theta_max;
        let side = (tg - sc.start[2]).signum();
        let out_of_time = || opts.max_time.is_some_and(|t| elapsed() >= t);
        let ctx = Ctx::new(self.margin(opts), opts, &out_of_time);
        let cost = |r: &PlanResult| r.quality.map_or(f64::INFINITY, |q| q.cost);
        let mut best: Option<PlanResult> = None;
        for (planned, first) in [(false, 1.0f64), (false, -1.0), (true, 1.0), (true, -1.0)] {
            // The stops: the legs driven to them, the pose, the last gear.
            let mut beam: Vec<(Vec<Leg>, VehicleState, f64)> = vec![(Vec::new(), sc.start, 0.0)];
            for depth in 0..=DRIVER_MOVES {
                for lattice in [false, true] {
                    if best.is_some() || (lattice && !planned) {
                        break;
                    }
                    let near = beam
                        .iter()
                        .filter(|(legs, x, _)| !legs.is_empty() && (tg - x[2]).abs() <= reach)
                        .take(if lattice { DRIVER_PLANS } else { usize::MAX });
                    for (legs, x, gear) in near {
                        if ctx.out_of_time() {
                            break;
                        }
                        let before = Side::Gear(*gear as i8);
                        let Some(leg) =
                            self.rest(x, before, lattice, &ctx, opts, progress, elapsed, stats)?
                        else {
                            continue;
                        };
                        let mut all = legs.clone();
                        all.push(leg);
                        if let Some(j) = self.join(all, opts) {
                            if best.as_ref().is_none_or(|b| cost(&j) < cost(b)) {
                                best = Some(j);
                            }
                        }
                    }
                }
                if best.is_some() || depth == DRIVER_MOVES {
                    break;
                }
                let mut next = Vec::new();
                for (legs, x, gear) in &beam {
                    if legs.len() + 2 > MAX_LEGS || ctx.out_of_time() {
                        continue;
                    }
                    let sigma = if *gear == 0.0 { first } else { -gear };
                    let alpha = x[2];
                    let planner = match self.chart(alpha, x, x) {
                        Ok(p) => p,
                        Err(PlanError::Pose { .. }) => continue,
                        Err(e) => return Err(e),
                    };
                    let z = planner.z(&into_chart(x, alpha));
                    for (_, c) in planner.moves(&z, side, sigma, &ctx, stats) {
                        if let Some(leg) = planner.driven_leg(alpha, x, c, &ctx)? {
                            let mut all = legs.clone();
                            let to = leg.to;
                            all.push(leg);
                            next.push((all, to, sigma));
                        }
                    }
                }
                next.sort_by(|a, b| (side * b.1[2]).total_cmp(&(side * a.1[2])));
                next.truncate(DRIVER_BEAM);
                beam = next;
            }
            if best.is_some() {
                break;
            }
        }
        Ok(best)
    }

    /// The rest of the driver's turn from the stop `x` (arrived at in
    /// `before`) to the goal, in the chart of their middle heading: the
    /// [`Planner::manoeuvre`], else when `lattice` the plan of that chart.
    #[allow(clippy::too_many_arguments)]
    fn rest(
        &self,
        x: &VehicleState,
        before: Side,
        lattice: bool,
        ctx: &Ctx<'_>,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
        elapsed: &dyn Fn() -> Duration,
        stats: &mut PlanStats,
    ) -> Result<Option<Leg>, PlanError> {
        let goal = self.scene.goal;
        let alpha = 0.5 * (x[2] + goal[2]);
        let planner = match self.chart(alpha, x, &goal) {
            Ok(p) => p,
            Err(PlanError::Pose { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        let (from, to) = (planner.scene.start, planner.scene.goal);
        if !lattice {
            return match planner.manoeuvre(&from, &to, before, Side::End, ctx, stats) {
                Some(c) => planner.driven_leg(alpha, x, c, ctx),
                None => Ok(None),
            };
        }
        let t0 = elapsed();
        let leg_opts = PlanOptions {
            max_time: opts.max_time.map(|t| t.saturating_sub(t0)),
            ..opts.clone()
        };
        let r = planner.plan_clocked(&leg_opts, progress, &|| elapsed().saturating_sub(t0))?;
        add_stats(stats, &r.stats, alpha);
        Ok(r.found.then_some(Leg {
            alpha,
            from: *x,
            to: goal,
            result: r,
        }))
    }

    /// The leg of the chart of angle `alpha` (this planner's) driven by
    /// `controls` from `from` (the scene's frame): certified as the plan's
    /// whole path is (half the margin, the bound on `|dphi/ds|` itself),
    /// simulated exactly; `None` if it does not certify.
    fn driven_leg(
        &self,
        alpha: f64,
        from: &VehicleState,
        controls: Controls,
        ctx: &Ctx<'_>,
    ) -> Result<Option<Leg>, PlanError> {
        let x0 = into_chart(from, alpha);
        let loc = Local::new(self.z(&x0), &controls)?;
        let ck = self.certify(&loc, ctx.margin / 2.0, f64::INFINITY, ctx.rate / RATE_SLACK);
        let Some(end) = loc.end() else {
            return Ok(None);
        };
        if !ck.complete {
            return Ok(None);
        }
        let samples = (controls.segments().len() * 40).max(200);
        let sim = SimOptions::new(Method::Exact).samples(samples)?;
        let path = simulate(self.vehicle.dynamics(), &x0, &controls, &sim)?;
        let x1 = self.physical(&end);
        Ok(Some(Leg {
            alpha,
            from: *from,
            to: from_chart(&x1, alpha),
            result: PlanResult {
                found: true,
                controls: Some(controls),
                legs: Vec::new(),
                waypoints: vec![x0, x1],
                path,
                final_error: 0.0,
                min_clearance: ck.min_clearance,
                certified_clearance: ck.certified.min(ck.min_clearance),
                max_phi: ck.max_phi,
                max_theta: ck.max_theta,
                certified_steering_rate: ck.max_rate,
                quality: None,
                first_cost: f64::INFINITY,
                time_limit_hit: false,
                stats: PlanStats {
                    waypoints: [2, 2],
                    ..PlanStats::default()
                },
            },
        }))
    }
}

/// Adds what a leg's planner did (in the chart of angle `alpha`) to the
/// plan's figures; the explored box turned back.
fn add_stats(total: &mut PlanStats, leg: &PlanStats, alpha: f64) {
    total.iterations += leg.iterations;
    total.lattice_expansions += leg.lattice_expansions;
    total.nodes[0] += leg.nodes[0];
    total.nodes[1] += leg.nodes[1];
    total.steer_calls += leg.steer_calls;
    total.steer_failures += leg.steer_failures;
    total.local_paths += leg.local_paths;
    total.clearance_queries += leg.clearance_queries;
    total.shortcuts[0] += leg.shortcuts[0];
    total.shortcuts[1] += leg.shortcuts[1];
    let [[x0, y0], [x1, y1]] = leg.explored;
    if x0 <= x1 && y0 <= y1 {
        let sc = alpha.sin_cos();
        for p in [[x0, y0], [x1, y0], [x1, y1], [x0, y1]] {
            let q = turn(p, sc);
            for i in 0..2 {
                total.explored[0][i] = total.explored[0][i].min(q[i]);
                total.explored[1][i] = total.explored[1][i].max(q[i]);
            }
        }
    }
}

/// A uniform index below 3.
fn below3(rng: &mut SeededRng) -> usize {
    ((rng.next_f64() * 3.0) as usize).min(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A scene with an obstacle of each kind in the box `[-5, 15] x [-4, 6]`.
    fn scene(start: [f64; 4], goal: [f64; 4]) -> Scene {
        Scene::from_json(&format!(
            r#"{{"car": {{"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9}},
                "start": {start:?}, "goal": {goal:?},
                "bounds": {{"min": [-5, -4], "max": [15, 6]}},
                "limits": {{"phi_max": 0.6, "theta_max": 1.2}},
                "obstacles": [
                  {{"cuboid": {{"center": [6, 3], "half_extents": [1.5, 0.5], "angle": 0.3}}}},
                  {{"ball": {{"center": [9, -2], "radius": 1.0}}}},
                  {{"polygon": {{"points": [[0, 4], [2, 3.5], [1, 5.5]]}}}}]}}"#
        ))
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Turning a scene by `alpha` and back gives its poses and
        /// obstacles back (to rounding), and a pose is in collision in the
        /// scene exactly when it is in the turned one, at the same
        /// clearance: the bounds are exact in every chart.
        #[test]
        fn a_chart_is_the_scene_turned(
            alpha in -4.0f64..4.0,
            x in -6.0f64..16.0,
            y in -5.0f64..7.0,
            theta in -3.2f64..3.2,
        ) {
            let s = scene([0.0, 0.0, 0.1, 0.2], [10.0, 1.0, -0.3, 0.0]);
            let r = s.rotated(alpha).unwrap();
            let back = r.rotated(-alpha).unwrap();
            let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(u, v)| (u - v).abs() < 1e-12);
            prop_assert!(close(&back.start, &s.start) && close(&back.goal, &s.goal));
            for (o, p) in s.obstacles.iter().zip(&back.obstacles) {
                let (a, b) = (o.outline(), p.outline());
                prop_assert_eq!(a.len(), b.len());
                for (u, v) in a.iter().zip(&b) {
                    prop_assert!((u.0 - v.0).abs() < 1e-12 && (u.1 - v.1).abs() < 1e-12);
                }
            }
            let q = VehicleState::from([x, y, theta, 0.0]);
            let qr = into_chart(&q, alpha);
            prop_assert!(close(&from_chart(&qr, alpha), &q));
            let (w, wr) = (s.world(), r.world());
            prop_assert_eq!(
                w.intersects(q[0], q[1], q[2]),
                wr.intersects(qr[0], qr[1], qr[2]),
                "{:?} in the chart {}", q, alpha
            );
            let (c, cr) = (
                w.clearance(q[0], q[1], q[2], f64::INFINITY),
                wr.clearance(qr[0], qr[1], qr[2], f64::INFINITY),
            );
            if c > 0.0 {
                prop_assert!((c - cr).abs() < 1e-9, "{} {}", c, cr);
            } else {
                prop_assert!(cr <= 1e-9, "{} {}", c, cr);
            }
        }
    }

    /// The chart of angle 0 is the scene; at a quarter turn the turned box
    /// is its own bounding box (no triangles).
    #[test]
    fn the_charts_of_right_angles_need_no_triangles() {
        let s = scene([0.0, 0.0, 0.0, 0.0], [10.0, 1.0, 0.0, 0.0]);
        let r = s.rotated(0.0).unwrap();
        assert_eq!(r.obstacles.len(), 3);
        assert_eq!((r.bounds.min, r.bounds.max), (s.bounds.min, s.bounds.max));
        let q = s.rotated(std::f64::consts::FRAC_PI_2).unwrap();
        assert_eq!(q.obstacles.len(), 3);
        // (x, y) -> (y, -x): [-5, 15] x [-4, 6] -> [-4, 6] x [-15, 5].
        let near =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        assert!(near(q.bounds.min, [-4.0, -15.0]) && near(q.bounds.max, [6.0, 5.0]));
        assert_eq!(s.rotated(0.5).unwrap().obstacles.len(), 7);
    }

    /// The legs of a turn: one up to 1.5 theta_max, then one more per
    /// 1.5 theta_max.
    #[test]
    fn a_leg_turns_by_at_most_one_and_a_half_theta_max() {
        assert_eq!(legs_for(0.0, 1.2), 1);
        assert_eq!(legs_for(1.79, 1.2), 1);
        assert_eq!(legs_for(-1.81, 1.2), 2);
        assert_eq!(legs_for(std::f64::consts::PI, 1.2), 2);
        assert_eq!(legs_for(7.1, 1.2), 4);
        assert_eq!(legs_for(7.3, 1.2), 5);
    }

    /// A leg's planner is refused when an end of the leg lies beyond its
    /// chart's limit (it would plan across charts itself), and built when
    /// both ends are within it.
    #[test]
    fn a_leg_with_an_end_beyond_its_chart_is_refused() {
        let p = Planner::new(scene([0.0, 0.0, 0.0, 0.0], [10.0, 0.0, 0.0, 0.0])).unwrap();
        let from = VehicleState::from([0.0, 0.0, 0.2, 0.0]);
        let to = VehicleState::from([0.0, 0.0, 2.0, 0.0]);
        assert!(matches!(
            p.chart(0.2, &from, &to),
            Err(PlanError::Pose {
                what: "goal",
                problem: PoseProblem::Turn { .. },
                ..
            })
        ));
        assert!(matches!(
            p.chart(2.0, &from, &to),
            Err(PlanError::Pose { what: "start", .. })
        ));
        assert!(p.chart(1.1, &from, &to).is_ok());
    }
}
