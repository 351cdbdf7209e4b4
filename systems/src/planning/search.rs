//! The search: RRT-Connect over certified local paths, then greedy
//! shortening of the path found, and the result with what was explored.

use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::{Controls, Method, SeededRng, SimOptions, SystemError, Trajectory, simulate};

use super::error::PlanError;
use super::lattice::{Expanded, Kinematic, PHI_FILL};
use super::local::{Local, concat, reversed};
use super::objective::{Motion, Objective, PathQuality, Side, Standstill, gear, motions};
use super::planner::{CAP, Planner};
use super::vehicle::{VehicleKind, VehicleState};

/// Options of [`Planner::plan`].
#[derive(Clone, Debug)]
pub struct PlanOptions {
    /// The seed of the random samples.
    pub seed: u64,
    /// The budget: RRT-Connect iterations.
    pub max_iterations: usize,
    /// The budget: wall-clock time ([`PlanOptions::DEFAULT_MAX_TIME`] by
    /// default, as OMPL's planners are bounded; `None`: no limit). A seed
    /// reproduces a plan exactly when the limit is not reached
    /// ([`PlanResult::time_limit_hit`] tells).
    pub max_time: Option<Duration>,
    /// The clearance required at the certified points (half of it between
    /// them); lowered to a third of the start's or goal's clearance when
    /// those are closer.
    pub margin: f64,
    /// The longest extension, as travel along `x` (metres).
    pub step: f64,
    /// The probability of sampling near the start or the goal.
    pub local_bias: f64,
    /// The probability that an iteration extends a random node of the tree
    /// towards a random nearby pose (instead of the nearest node towards a
    /// random sample).
    pub local_rate: f64,
    /// Shorten the path found (greedily, then by random shortcuts that
    /// lower the cost).
    pub shorten: bool,
    /// What a path costs: the improvement of the path found keeps a
    /// shortcut only when it lowers this cost.
    pub objective: Objective,
    /// The budget of the improvement: random shortcut attempts (it stops
    /// earlier at convergence, when many attempts in a row fail, or at
    /// [`PlanOptions::max_time`]).
    pub improve_iterations: usize,
    /// Where the wheels may turn while the car stands.
    pub standstill: Standstill,
    /// The bound on `|dphi/ds|` while moving (rad/m), certified on every
    /// local path; `None`: no bound.
    pub max_steering_rate: Option<f64>,
    /// Call the progress callback every this many iterations.
    pub progress_every: usize,
    /// The budget of the lattice search, tried before RRT-Connect: at most
    /// this many poses expanded (`0`: RRT-Connect only). When it is used up
    /// (or the search is exhausted) RRT-Connect takes over; it hands over
    /// earlier: after a fifteenth of it when no pose came near the target,
    /// a fifteenth after its first final-connection try when it came near
    /// from afar (its root beyond the connection radius, 6 m).
    pub lattice_expansions: usize,
}

impl PlanOptions {
    /// The largest iteration budget (10 million): each iteration may add a
    /// node (a pose and its controls) to the trees kept in memory; the
    /// largest lattice budget too.
    pub const MAX_ITERATIONS: usize = 10_000_000;

    /// The default time limit of a plan ([`PlanOptions::max_time`]): 10 s.
    pub const DEFAULT_MAX_TIME: Duration = Duration::from_secs(10);
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            seed: 1,
            max_iterations: 150_000,
            max_time: Some(PlanOptions::DEFAULT_MAX_TIME),
            margin: 0.01,
            step: 3.0,
            local_bias: 0.3,
            local_rate: 0.5,
            shorten: true,
            objective: Objective::default(),
            improve_iterations: 300,
            standstill: Standstill::AtStops,
            max_steering_rate: Some(2.0),
            progress_every: 100,
            lattice_expansions: 1_500,
        }
    }
}

/// Progress of a running plan, for the callback of [`Planner::plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanProgress {
    /// Iterations done.
    pub iteration: usize,
    /// The iteration budget.
    pub max_iterations: usize,
    /// Nodes in the start tree and in the goal tree.
    pub nodes: [usize; 2],
    /// Time spent.
    pub elapsed: Duration,
    /// Whether the plan is finished (the last call).
    pub done: bool,
}

/// What the planner did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanStats {
    /// RRT-Connect iterations.
    pub iterations: usize,
    /// Poses expanded by the lattice search.
    pub lattice_expansions: usize,
    /// Nodes in the start tree (and the lattice search's poses) and in
    /// the goal tree.
    pub nodes: [usize; 2],
    /// Calls of the exact steering.
    pub steer_calls: usize,
    /// Steering calls that failed.
    pub steer_failures: usize,
    /// Local paths certified (entirely or up to their first problem).
    pub local_paths: usize,
    /// Clearance queries (footprint to obstacles and bounds).
    pub clearance_queries: usize,
    /// The explored region: the bounding box `[[xmin, ymin], [xmax,
    /// ymax]]` of the rear axle over all tree nodes.
    pub explored: [[f64; 2]; 2],
    /// Waypoints of the path before and after shortening.
    pub waypoints: [usize; 2],
    /// Shortcuts tried and kept by the improvement.
    pub shortcuts: [usize; 2],
    /// Time spent.
    pub elapsed: Duration,
}

/// The result of [`Planner::plan`].
#[derive(Clone, Debug)]
pub struct PlanResult {
    /// Whether a path was found.
    pub found: bool,
    /// The chained-form controls from the start (the concatenated segments;
    /// `None` when not found); across charts, the legs' controls joined,
    /// each in its chart ([`PlanResult::legs`]).
    pub controls: Option<Controls>,
    /// The legs of the path, one per chart: the chart's angle `alpha` and
    /// the chained-form controls of the leg in that chart (the scene
    /// turned by `-alpha`, from the leg's start: the scene's start, then
    /// the end of the leg before). A path in the scene's own chart is one
    /// leg with `alpha = 0` and [`PlanResult::controls`]; empty when not
    /// found. Across charts, `max_theta` is the largest `|theta - alpha|`
    /// in the legs' charts.
    pub legs: Vec<(f64, Controls)>,
    /// The waypoints the controls pass through (start first, goal last).
    pub waypoints: Vec<VehicleState>,
    /// The path states (exact solution, sampled; empty when not found).
    pub path: Trajectory,
    /// Max-norm distance of the exact endpoint to the goal (`inf` when not
    /// found).
    pub final_error: f64,
    /// The smallest clearance at the certified points of the path.
    pub min_clearance: f64,
    /// A certified lower bound of the clearance along the whole path.
    pub certified_clearance: f64,
    /// The largest `|phi|` and `|theta|` at the certified points.
    pub max_phi: f64,
    /// The largest `|theta|` at the certified points.
    pub max_theta: f64,
    /// The certified bound of `|dphi/ds|` while moving over the whole
    /// path (rad/m).
    pub certified_steering_rate: f64,
    /// The measures of the path returned (`None` when not found).
    pub quality: Option<PathQuality>,
    /// The cost of the first path found, before any shortening (`inf`
    /// when none was found); the returned path's cost is never above it,
    /// but when no path kept at or below it re-certifies as a whole (a
    /// join of certified legs can fail as one path): then the cheapest
    /// kept path that does is returned, and may cost more.
    pub first_cost: f64,
    /// [`PlanOptions::max_time`] was reached: the search stopped (then
    /// `found` is false) or the improvement stopped (the best path so far
    /// is returned).
    pub time_limit_hit: bool,
    /// What the planner did.
    pub stats: PlanStats,
}

impl PlanResult {
    /// The result as the JSON of `lie plan --json`: `found`, `controls`,
    /// `path`, `final_error`, `min_clearance`, plus `waypoints`,
    /// `certified_clearance`, `max_phi`, `max_theta`,
    /// `certified_steering_rate`, `legs` (`chart`: the angle `alpha`,
    /// `controls`: the leg's in that chart), `quality` (length, cusps,
    /// standstill_turns, rolling_turns, steering_effort,
    /// peak_steering_rate, cost), `first_cost`, `time_limit_hit`, `stats`.
    pub fn to_json(&self) -> Value {
        let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
        let s = &self.stats;
        json!({
            "found": self.found,
            "controls": match &self.controls {
                Some(c) if self.found => c.to_json(),
                _ => Value::Null,
            },
            "path": self.path.states,
            "t": self.path.t,
            "final_error": num(self.final_error),
            "min_clearance": num(self.min_clearance),
            "certified_clearance": num(self.certified_clearance),
            "max_phi": num(self.max_phi),
            "max_theta": num(self.max_theta),
            "waypoints": self.waypoints,
            "certified_steering_rate": num(self.certified_steering_rate),
            "legs": self.legs.iter().map(|(a, c)| json!({"chart": a, "controls": c.to_json()})).collect::<Vec<_>>(),
            "quality": self.quality.map_or(Value::Null, |q| json!({
                "length": q.length,
                "cusps": q.cusps,
                "standstill_turns": q.standstill_turns,
                "rolling_turns": q.rolling_turns,
                "steering_effort": q.steering_effort,
                "peak_steering_rate": q.peak_steering_rate,
                "cost": q.cost,
            })),
            "first_cost": num(self.first_cost),
            "time_limit_hit": self.time_limit_hit,
            "stats": {
                "iterations": s.iterations,
                "lattice_expansions": s.lattice_expansions,
                "nodes": s.nodes,
                "steer_calls": s.steer_calls,
                "steer_failures": s.steer_failures,
                "local_paths": s.local_paths,
                "clearance_queries": s.clearance_queries,
                "explored": s.explored,
                "waypoints_before_shortening": s.waypoints[0],
                "waypoints": s.waypoints[1],
                "shortcuts_tried": s.shortcuts[0],
                "shortcuts_kept": s.shortcuts[1],
                "seconds": s.elapsed.as_secs_f64(),
            },
        })
    }
}

/// Random arcs tried per arc extension.
const ARCS: usize = 4;

impl Planner {
    fn sample(&self, rng: &mut SeededRng, opts: &PlanOptions) -> VehicleState {
        let sc = &self.scene;
        let mut q = sc.start;
        let v = &self.vehicle;
        for _ in 0..50 {
            if rng.next_f64() < opts.local_bias {
                let c = if rng.next_f64() < 0.5 {
                    sc.start
                } else {
                    sc.goal
                };
                let w = sc.car().length;
                q = v.state(
                    c[0] + 0.5 * w * rng.normal(),
                    c[1] + 0.25 * w * rng.normal(),
                    (c[2] + 0.4 * rng.normal()).clamp(-sc.limits.theta_max, sc.limits.theta_max),
                    rng.uniform(-sc.limits.phi_max, sc.limits.phi_max),
                );
            } else {
                q = v.state(
                    rng.uniform(sc.bounds.min[0], sc.bounds.max[0]),
                    rng.uniform(sc.bounds.min[1], sc.bounds.max[1]),
                    rng.uniform(-sc.limits.theta_max, sc.limits.theta_max),
                    rng.uniform(-sc.limits.phi_max, sc.limits.phi_max),
                );
            }
            if self.clearance(&q, CAP) > opts.margin {
                break;
            }
        }
        q
    }

    fn distance(&self, a: &VehicleState, b: &VehicleState) -> f64 {
        let r = self.world.footprint().reach();
        let l = self.vehicle.scale();
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        let dt = r * (a[2] - b[2]);
        let dp = if self.vehicle.has_angle() {
            l * (a[3] - b[3])
        } else {
            0.0
        };
        dx * dx + dy * dy + dt * dt + dp * dp
    }

    /// Plans from the scene's start to its goal (see the module docs);
    /// `progress` is called every [`PlanOptions::progress_every`]
    /// iterations and once at the end.
    ///
    /// # Errors
    ///
    /// [`PlanError::InvalidMargin`], [`PlanError::InvalidStep`],
    /// [`PlanError::InvalidIterations`], [`PlanError::InvalidExpansions`],
    /// [`PlanError::InvalidSteeringRate`],
    /// [`PlanError::InvalidObjective`] for unusable options; errors of the
    /// final exact simulation. Not finding a path is not an error: `found`
    /// is false (and [`PlanResult::time_limit_hit`] tells whether the time
    /// limit stopped the search).
    pub fn plan(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
    ) -> Result<PlanResult, PlanError> {
        let t0 = Instant::now();
        self.plan_clocked(opts, progress, &|| t0.elapsed())
    }

    /// [`Planner::plan`] with the time since the start of the plan told by
    /// `elapsed` (the wall clock there; a counting clock in the tests).
    pub(super) fn plan_clocked(
        &self,
        opts: &PlanOptions,
        progress: &mut dyn FnMut(&PlanProgress),
        elapsed: &dyn Fn() -> Duration,
    ) -> Result<PlanResult, PlanError> {
        if !(opts.margin.is_finite() && opts.margin >= 0.0) {
            return Err(PlanError::InvalidMargin(opts.margin));
        }
        if !(opts.step.is_finite() && opts.step > 0.0) {
            return Err(PlanError::InvalidStep(opts.step));
        }
        if opts.max_iterations > PlanOptions::MAX_ITERATIONS {
            return Err(PlanError::InvalidIterations(opts.max_iterations));
        }
        if opts.lattice_expansions > PlanOptions::MAX_ITERATIONS {
            return Err(PlanError::InvalidExpansions(opts.lattice_expansions));
        }
        if let Some(k) = opts.max_steering_rate {
            if !(k.is_finite() && k > 0.0) {
                return Err(PlanError::InvalidSteeringRate(k));
            }
        }
        let ob = opts.objective;
        for (name, w) in [
            ("cusp_penalty", ob.cusp_penalty),
            ("steering_weight", ob.steering_weight),
        ] {
            if !(w.is_finite() && w >= 0.0) {
                return Err(PlanError::InvalidObjective { name, value: w });
            }
        }
        if let Some(r) = self.across_charts(opts, progress, elapsed) {
            return r;
        }
        let out_of_time = || opts.max_time.is_some_and(|t| elapsed() >= t);
        let ctx = Ctx::new(self.margin(opts), opts, &out_of_time);
        let mut rng = SeededRng::new(opts.seed);
        let mut stats = PlanStats::default();
        let sc = &self.scene;
        // Trees: 0 from the start (edge controls parent -> node), 1 from the
        // goal (edge controls node -> parent).
        let root = |x: VehicleState| Node {
            x,
            parent: None,
            edge: None,
            side: Side::End,
        };
        let mut trees: [Vec<Node>; 2] = [vec![root(sc.start)], vec![root(sc.goal)]];
        let mut found: Option<(usize, usize, Controls)> = None;
        let mut time_limit_hit = false;
        stats.explored = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
        // The direct connection first, then the lattice search.
        let mut path = None;
        if let Some(c) = self.connect(&sc.start, &sc.goal, Side::End, Side::End, &ctx, &mut stats) {
            path = Some((vec![sc.start, sc.goal], vec![c]));
        } else if opts.lattice_expansions > 0 && self.vehicle.kind() == VehicleKind::Car {
            // From the tighter end (see `lattice`).
            let from_goal = self.goal_is_tighter();
            path = self.way_out(&ctx, &ob, from_goal, &mut stats);
        }
        if path.is_none() && opts.lattice_expansions > 0 && self.vehicle.kind() == VehicleKind::Car
        {
            let from_goal = self.goal_is_tighter();
            let expanded;
            (path, expanded) = self.lattice_tree(
                &ctx,
                &ob,
                opts.lattice_expansions,
                from_goal,
                &out_of_time,
                &mut stats,
            );
            // RRT-Connect grows on what the lattice explored.
            self.grow_on_lattice(&mut trees[usize::from(from_goal)], from_goal, expanded);
        }
        if path.is_none() && out_of_time() {
            time_limit_hit = true;
        }
        if path.is_none() {
            self.seed_trees(&mut trees, &ctx, &mut stats);
        }
        // The car's cost of a move in one gear in free space, from a pose
        // at the origin: the metric of the connection's nearest node.
        let kin = (path.is_none() && self.vehicle.kind() == VehicleKind::Car).then(|| {
            Kinematic::new(
                [0.0, 0.0, 0.0],
                PHI_FILL * sc.limits.phi_max.tan() / self.vehicle.scale(),
                f64::INFINITY,
            )
        });
        let every = opts.progress_every.max(1);
        let mut it = 0;
        while path.is_none() && !time_limit_hit && found.is_none() && it < opts.max_iterations {
            if out_of_time() {
                time_limit_hit = true;
                break;
            }
            if it % every == 0 {
                progress(&PlanProgress {
                    iteration: it,
                    max_iterations: opts.max_iterations,
                    nodes: [trees[0].len(), trees[1].len()],
                    elapsed: elapsed(),
                    done: false,
                });
            }
            // Balanced: the smaller tree grows (the narrow end of the problem).
            let a = usize::from(trees[1].len() < trees[0].len());
            it += 1;
            let q = self.sample(&mut rng, opts);
            let i = self.nearest(&trees[a], &q);
            let grown = if rng.next_f64() < opts.local_rate {
                // The nearest node along the best of a few random arcs
                // towards the sample.
                let mut best = (f64::INFINITY, trees[a][i].x);
                for _ in 0..ARCS {
                    let p = self.perturb(&trees[a][i].x, &mut rng, opts);
                    let d = self.distance(&p, &q);
                    if d < best.0 {
                        best = (d, p);
                    }
                }
                let p = best.1;
                let w = self.vehicle.has_angle().then(|| (p[3], p[3]));
                match self.extend_from(&mut trees, a, i, &p, w, &ctx, opts.step, &mut stats) {
                    // Turning the wheels first is not allowed here: steer
                    // from the node's steering angle to one the rate bound
                    // can reach over the arc (a vehicle without one has
                    // nothing to steer).
                    Err(Refused::Standstill) if self.vehicle.has_angle() => {
                        let x = trees[a][i].x;
                        let reach = 0.5 * ctx.rate * (p[0] - x[0]).hypot(p[1] - x[1]);
                        let mut p2 = p;
                        p2[3] = x[3] + (p[3] - x[3]).clamp(-reach, reach);
                        self.extend_from(&mut trees, a, i, &p2, None, &ctx, opts.step, &mut stats)
                            .ok()
                    }
                    other => other.ok(),
                }
            } else {
                self.extend_from(&mut trees, a, i, &q, None, &ctx, opts.step, &mut stats)
                    .ok()
            };
            let Some(new_a) = grown else {
                continue;
            };
            let target = trees[a][new_a].x;
            let b = 1 - a;
            let nb = match &kin {
                Some(k) => self.nearest_car(k, &trees[b], &target),
                None => self.nearest(&trees[b], &target),
            };
            let (ia, ib) = if a == 0 { (new_a, nb) } else { (nb, new_a) };
            let (from, to) = (trees[0][ia].x, trees[1][ib].x);
            let sides = (trees[0][ia].side, trees[1][ib].side);
            if let Some(c) = self.connect(&from, &to, sides.0, sides.1, &ctx, &mut stats) {
                found = Some((ia, ib, c));
                break;
            }
            // Not connected: grow the other tree towards the new node.
            let _ = self.extend_from(
                &mut trees, b, nb, &target, None, &ctx, opts.step, &mut stats,
            );
        }
        stats.iterations = it;
        stats.nodes[0] += trees[0].len();
        stats.nodes[1] += trees[1].len();
        let mut bbox = stats.explored;
        for n in trees.iter().flatten() {
            for i in 0..2 {
                bbox[0][i] = bbox[0][i].min(n.x[i]);
                bbox[1][i] = bbox[1][i].max(n.x[i]);
            }
        }
        stats.explored = bbox;
        let mut result = PlanResult::not_found(time_limit_hit, stats);
        if let Some((na, nb, conn)) = found {
            path = Some(self.tree_path(&trees, na, nb, conn));
        }
        if let Some((way, legs)) = path {
            result.stats.waypoints[0] = way.len();
            let first_cost = self.cost(&legs, &ob);
            result.first_cost = first_cost;
            // Every path kept on the way, with its cost: each of its legs
            // is certified, the whole path is re-certified only at the end
            // (the cheapest first, see `finish_cheapest`).
            let mut kept = vec![(first_cost, way.clone(), legs.clone())];
            if opts.shorten {
                // More places for shortcuts when there is an improvement.
                let (mut w2, mut l2) = if opts.improve_iterations > 0 {
                    self.split(&way, &legs)
                } else {
                    (way.clone(), legs.clone())
                };
                // The standstill rule over the whole path (a join that
                // breaks it is not kept).
                let obeys = |l: &[Controls]| {
                    concat(l)
                        .is_ok_and(|c| ctx.standstill.allows(&motions(&c), Side::End, Side::End))
                };
                let (w4, l4) = self.shorten(w2.clone(), l2.clone(), &ctx, &mut result.stats);
                if obeys(&l4) {
                    (w2, l2) = (w4, l4);
                }
                let mut cost = self.cost(&l2, &ob);
                kept.push((cost, w2.clone(), l2.clone()));
                // Random shortcuts that lower the cost, until the budget,
                // convergence (PATIENCE failures in a row) or the time limit.
                let mut fails = 0;
                for _ in 0..opts.improve_iterations {
                    if out_of_time() {
                        result.time_limit_hit = true;
                        break;
                    }
                    if fails >= PATIENCE || l2.is_empty() {
                        break;
                    }
                    result.stats.shortcuts[0] += 1;
                    fails += 1;
                    let Some((w3, l3)) = self.shortcut(&w2, &l2, &mut rng, &ctx, &mut result.stats)
                    else {
                        continue;
                    };
                    let c2 = self.cost(&l3, &ob);
                    if c2 < cost && obeys(&l3) {
                        cost = c2;
                        (w2, l2) = (w3, l3);
                        fails = 0;
                        result.stats.shortcuts[1] += 1;
                        kept.push((cost, w2.clone(), l2.clone()));
                    }
                }
            }
            self.finish_cheapest(&mut result, kept, &ctx, &ob)?;
        }
        result.time_limit_hit |= ctx.hit.get();
        result.stats.elapsed = elapsed();
        progress(&PlanProgress {
            iteration: result.stats.iterations,
            max_iterations: opts.max_iterations,
            nodes: result.stats.nodes,
            elapsed: result.stats.elapsed,
            done: true,
        });
        Ok(result)
    }

    /// The waypoints and legs of the RRT-Connect path: start tree root..na,
    /// the connection, goal tree nb..root.
    fn tree_path(
        &self,
        trees: &[Vec<Node>; 2],
        na: usize,
        nb: usize,
        conn: Controls,
    ) -> (Vec<VehicleState>, Vec<Controls>) {
        let chain = root_path(na, |i| trees[0][i].parent);
        let mut way: Vec<VehicleState> = chain.iter().map(|&i| trees[0][i].x).collect();
        let mut legs: Vec<Controls> = chain[1..]
            .iter()
            .map(|&i| trees[0][i].edge.clone().expect("non-root nodes have edges"))
            .collect();
        legs.push(conn);
        for i in root_path(nb, |i| trees[1][i].parent).into_iter().rev() {
            way.push(trees[1][i].x);
            if let Some(e) = &trees[1][i].edge {
                legs.push(e.clone());
            }
        }
        (way, legs)
    }

    /// The node of `tree` nearest to `q` by the car's one-gear free-space
    /// cost `kin` (in the node's frame); the nodes from which `q` is beyond
    /// its grid or out of reach in one gear come after all the others, by
    /// the weighted distance.
    fn nearest_car(&self, kin: &Kinematic, tree: &[Node], q: &VehicleState) -> usize {
        // Above every cost on the grid (a few times its 9 m).
        const BEYOND: f64 = 1e3;
        nearest_by(tree, |x| {
            let (s, c) = x[2].sin_cos();
            let (dx, dy) = (q[0] - x[0], q[1] - x[1]);
            kin.cost(dx * c + dy * s, -dx * s + dy * c, q[2] - x[2])
                .unwrap_or_else(|| BEYOND + self.distance(x, q).sqrt())
        })
    }

    fn nearest(&self, tree: &[Node], q: &VehicleState) -> usize {
        nearest_by(tree, |x| self.distance(x, q))
    }

    /// A random pose near `x` that the car can reach: the end of a circular
    /// arc from `x` (forwards or backwards, length `0.2..step`, steering
    /// within the limits), with a random steering angle there.
    fn perturb(&self, x: &VehicleState, rng: &mut SeededRng, opts: &PlanOptions) -> VehicleState {
        let lim = &self.scene.limits;
        let l = self.vehicle.scale();
        // Log-uniform lengths in 0.1..step: short moves are as frequent as long ones.
        let len = 0.1
            * (opts.step.max(0.2) / 0.1).powf(rng.next_f64())
            * if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };

        // Half of the arcs at (almost) full lock: the moves of tight spaces.
        let phi = if rng.next_f64() < 0.5 {
            PHI_FILL * lim.phi_max * if rng.next_f64() < 0.5 { -1.0 } else { 1.0 }
        } else {
            0.97 * rng.uniform(-lim.phi_max, lim.phi_max)
        };
        // The unicycle: curvatures up to that of a turn about the axle end.
        let kappa = if self.vehicle.has_angle() {
            phi.tan() / l
        } else {
            phi / lim.phi_max * 2.0 / self.scene.car().width
        };
        let mut th = x[2] + kappa * len;
        th = th.clamp(-lim.theta_max, lim.theta_max);
        let (px, py) = if (th - x[2]).abs() < 1e-9 || kappa.abs() < 1e-9 {
            (x[0] + len * x[2].cos(), x[1] + len * x[2].sin())
        } else {
            let k = (th - x[2]) / len;
            (
                x[0] + (th.sin() - x[2].sin()) / k,
                x[1] - (th.cos() - x[2].cos()) / k,
            )
        };
        self.vehicle.state(px, py, th, (kappa * l).atan())
    }

    /// A certified local path from `a` to `b` between the sides `before`
    /// and `after`: the driver's manoeuvre ([`Planner::manoeuvre`]), else
    /// the exact steering, or else the exact steering between
    /// the two poses with straight wheels (turned in place at both ends,
    /// where the standstill rule allows).
    pub(super) fn connect(
        &self,
        a: &VehicleState,
        b: &VehicleState,
        before: Side,
        after: Side,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        if let Some(c) = self.manoeuvre(a, b, before, after, ctx, stats) {
            return Some(c);
        }
        for wheels in [None, Some((0.0, 0.0))] {
            if wheels.is_some() && ctx.standstill == Standstill::Never {
                break;
            }
            if let Some(loc) = self.steer(a, b, wheels, stats) {
                let Some(c) = loc.prefix(loc.segs.len(), 0.0) else {
                    continue;
                };
                if !ctx.standstill.allows(&motions(&c), before, after) {
                    continue;
                }
                stats.local_paths += 1;
                let ck = self.certify(&loc, ctx.margin, f64::INFINITY, ctx.rate);
                stats.clearance_queries += ck.queries;
                if ck.complete {
                    return Some(c);
                }
            }
        }
        None
    }

    /// Extends tree `t` from node `n` towards `q` by the certified prefix of
    /// the steered path; returns the new node.
    #[allow(clippy::too_many_arguments)]
    fn extend_from(
        &self,
        trees: &mut [Vec<Node>; 2],
        t: usize,
        n: usize,
        q: &VehicleState,
        wheels: Option<(f64, f64)>,
        ctx: &Ctx<'_>,
        step: f64,
        stats: &mut PlanStats,
    ) -> Result<usize, Refused> {
        let from = trees[t][n].x;
        let loc = self.steer(&from, q, wheels, stats).ok_or(Refused::Path)?;
        // The standstill rule on the whole local path, in the direction of
        // the path from the start (the goal tree's edges run backwards).
        let whole = loc.prefix(loc.segs.len(), 0.0).ok_or(Refused::Path)?;
        let mut m = motions(&whole);
        let side = trees[t][n].side;
        let ok = if t == 0 {
            ctx.standstill.allows(&m, side, Side::Unknown)
        } else {
            m.reverse();
            for x in &mut m {
                if let Motion::Move(g) = x {
                    *g = -*g;
                }
            }
            ctx.standstill.allows(&m, Side::Unknown, side)
        };
        if !ok {
            return Err(Refused::Standstill);
        }
        stats.local_paths += 1;
        let ck = self.certify(&loc, ctx.margin, step, ctx.rate);
        stats.clearance_queries += ck.queries;
        // A path cut short ends at its last point with some slack, so that
        // the new node can move on in every direction.
        let (seg, s, travel) = ck.until_blocked(step);
        if travel < 0.02 * step.min(1.0) {
            return Err(Refused::Path);
        }
        let prefix = loc.prefix(seg, s).ok_or(Refused::Path)?;
        let x = self.physical(&loc.at(seg, s));
        let edge = if t == 0 {
            prefix
        } else {
            reversed(&prefix).ok_or(Refused::Path)?
        };
        let em = motions(&edge);
        let side = gear(&em, t == 0).map_or(side, Side::Gear);
        trees[t].push(Node {
            x,
            parent: Some(n),
            edge: Some(edge),
            side,
        });
        Ok(trees[t].len() - 1)
    }

    /// The path with a waypoint at every segment end and in the middle of
    /// the moving segments longer than a metre of travel along `x` (more
    /// places for shortcuts to start and end).
    pub(super) fn split(
        &self,
        way: &[VehicleState],
        legs: &[Controls],
    ) -> (Vec<VehicleState>, Vec<Controls>) {
        let mut w = vec![way[0]];
        let mut out = Vec::new();
        for (x, leg) in way.iter().zip(legs) {
            let Ok(loc) = Local::new(self.z(x), leg) else {
                return (way.to_vec(), legs.to_vec());
            };
            for (k, g) in loc.segs.iter().enumerate() {
                let travel = g.b[0].coefficient_norm() * g.dur;
                let parts = (travel.ceil() as usize).clamp(1, 4);
                for p in 0..parts {
                    let (s0, s1) = (
                        g.dur * p as f64 / parts as f64,
                        g.dur * (p + 1) as f64 / parts as f64,
                    );
                    let Some(c) = loc.piece(k, s0, s1) else {
                        return (way.to_vec(), legs.to_vec());
                    };
                    out.push(c);
                    w.push(self.physical(&loc.at(k, s1)));
                }
            }
        }
        // The ends exactly.
        if let (Some(l), Some(g)) = (w.last_mut(), way.last()) {
            *l = *g;
        }
        (w, out)
    }

    /// A random shortcut: two random points along the path (on legs `i <=
    /// j`, at random times), joined by a certified local path between the
    /// sides of the path there; the new waypoints and legs.
    fn shortcut(
        &self,
        way: &[VehicleState],
        legs: &[Controls],
        rng: &mut SeededRng,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<(Vec<VehicleState>, Vec<Controls>)> {
        let n = legs.len();
        // Nearby legs more often than far ones (log-uniform span).
        let i = below(rng, n);
        let span = ((n - i) as f64).powf(rng.next_f64()) as usize;
        let j = (i + span.saturating_sub(1)).min(n - 1);
        let (li, lj) = (
            Local::new(self.z(&way[i]), &legs[i]).ok()?,
            Local::new(self.z(&way[j]), &legs[j]).ok()?,
        );
        let at = |loc: &Local, rng: &mut SeededRng| {
            let k = below(rng, loc.segs.len());
            (k, loc.segs[k].dur * rng.next_f64())
        };
        let (mut a, mut b) = (at(&li, rng), at(&lj, rng));
        if i == j && (b.0, b.1) < (a.0, a.1) {
            std::mem::swap(&mut a, &mut b);
        }
        let pa = self.physical(&li.at(a.0, a.1));
        let pb = self.physical(&lj.at(b.0, b.1));
        let head = li.prefix(a.0, a.1);
        let tail = lj.suffix(b.0, b.1);
        let mut before_legs = legs[..i].to_vec();
        before_legs.extend(head.clone());
        let mut after_legs: Vec<Controls> = tail.iter().cloned().collect();
        after_legs.extend_from_slice(&legs[j + 1..]);
        let before = sides(&before_legs, before_legs.len(), 0).0;
        let after = sides(&after_legs, 0, 0).1;
        let c = self.connect(&pa, &pb, before, after, ctx, stats)?;
        let mut w: Vec<VehicleState> = way[..=i].to_vec();
        if head.is_some() {
            w.push(pa);
        }
        if tail.is_some() {
            w.push(pb);
        }
        w.extend_from_slice(&way[j + 1..]);
        let mut l = before_legs;
        l.push(c);
        l.extend(after_legs);
        Some((w, l))
    }

    /// Greedy shortening: from each waypoint, the farthest later one that a
    /// single certified steering reaches.
    pub(super) fn shorten(
        &self,
        way: Vec<VehicleState>,
        legs: Vec<Controls>,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> (Vec<VehicleState>, Vec<Controls>) {
        let n = way.len();
        let mut out_w = vec![way[0]];
        let mut out_l: Vec<Controls> = Vec::new();
        let mut i = 0;
        while i + 1 < n {
            let mut next = None;
            for j in (i + 2..n).rev() {
                if ctx.out_of_time() {
                    break;
                }
                let before = sides(&out_l, out_l.len(), out_l.len()).0;
                let after = sides(&legs, j, j).1;
                if let Some(c) = self.connect(&way[i], &way[j], before, after, ctx, stats) {
                    next = Some((j, c));
                    break;
                }
            }
            match next {
                Some((j, c)) => {
                    out_w.push(way[j]);
                    out_l.push(c);
                    i = j;
                }
                None => {
                    out_w.push(way[i + 1]);
                    out_l.push(legs[i].clone());
                    i += 1;
                }
            }
        }
        (out_w, out_l)
    }

    /// The cost of the path of `legs` from the start (`inf` if it cannot
    /// be evaluated).
    fn cost(&self, legs: &[Controls], objective: &Objective) -> f64 {
        self.cost_from(&self.scene.start, legs, objective)
    }

    /// The cost of the path of `legs` from `from` (`inf` if it cannot be
    /// evaluated).
    pub(super) fn cost_from(
        &self,
        from: &VehicleState,
        legs: &[Controls],
        objective: &Objective,
    ) -> f64 {
        concat(legs)
            .ok()
            .and_then(|c| {
                let loc = Local::new(self.z(from), &c).ok()?;
                Some(self.quality(&loc, &c, objective).cost)
            })
            .unwrap_or(f64::INFINITY)
    }

    /// [`Planner::finish`] on the cheapest of the `kept` paths (cost,
    /// waypoints, legs) that re-certifies as a whole, the later of equal
    /// costs first: a join of certified legs may still fail as one path,
    /// and then a path kept before it is returned. `false` if none does.
    fn finish_cheapest(
        &self,
        result: &mut PlanResult,
        mut kept: Vec<(f64, Vec<VehicleState>, Vec<Controls>)>,
        ctx: &Ctx<'_>,
        objective: &Objective,
    ) -> Result<bool, PlanError> {
        let mut order: Vec<usize> = (0..kept.len()).rev().collect();
        order.sort_by(|&a, &b| kept[a].0.total_cmp(&kept[b].0));
        for k in order {
            let (_, way, legs) = std::mem::take(&mut kept[k]);
            result.stats.waypoints[1] = way.len();
            if self.finish(result, way, &legs, ctx, objective)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The concatenated controls, re-certified from the start as one path,
    /// and the exact simulation of the result; `false` if the whole path
    /// does not re-certify.
    fn finish(
        &self,
        result: &mut PlanResult,
        way: Vec<VehicleState>,
        legs: &[Controls],
        ctx: &Ctx<'_>,
        objective: &Objective,
    ) -> Result<bool, PlanError> {
        let sc = &self.scene;
        let controls = concat(legs).map_err(SystemError::from)?;
        let loc = Local::new(self.z(&sc.start), &controls)?;
        // The legs were certified below RATE_SLACK times the bound.
        let ck = self.certify(&loc, ctx.margin / 2.0, f64::INFINITY, ctx.rate / RATE_SLACK);
        result.stats.clearance_queries += ck.queries;
        if !ck.complete
            || !ctx
                .standstill
                .allows(&motions(&controls), Side::End, Side::End)
        {
            // Rounding moved the concatenated path off its certified legs:
            // report failure rather than an uncertified path.

            return Ok(false);
        }
        let samples = (controls.segments().len() * 40).max(200);
        let sim = SimOptions::new(Method::Exact).samples(samples)?;
        let traj = simulate(self.vehicle.dynamics(), &sc.start, &controls, &sim)?;
        let end = traj.final_state();
        result.final_error = end
            .iter()
            .zip(&sc.goal)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        result.found = true;
        result.quality = Some(self.quality(&loc, &controls, objective));
        result.legs = vec![(0.0, controls.clone())];
        result.controls = Some(controls);
        result.waypoints = way;
        result.path = traj;
        result.min_clearance = ck.min_clearance;
        result.certified_clearance = ck.certified.min(ck.min_clearance);
        result.max_phi = ck.max_phi;
        result.max_theta = ck.max_theta;
        result.certified_steering_rate = ck.max_rate;
        Ok(true)
    }
}

impl Planner {
    /// Puts the poses the lattice expanded (from the goal when
    /// `from_goal`) into the tree of their root, so that RRT-Connect grows
    /// on them: the goal tree's edges reversed (`b(t) -> -b(T - t)`).
    fn grow_on_lattice(&self, tree: &mut Vec<Node>, from_goal: bool, expanded: Vec<Expanded>) {
        for e in expanded.into_iter().skip(1) {
            let (Some(p), Some(edge)) = (e.parent, e.edge) else {
                continue;
            };
            let (edge, side) = if from_goal {
                let Some(r) = reversed(&edge) else {
                    continue;
                };
                let side = match e.gear {
                    Side::Gear(g) => Side::Gear(-g),
                    other => other,
                };
                (r, side)
            } else {
                (edge, e.gear)
            };
            tree.push(Node {
                x: e.x,
                parent: Some(p),
                edge: Some(edge),
                side,
            });
        }
    }

    /// Seeds the trees of RRT-Connect with the rings of the start and of
    /// the goal ([`Planner::ring`]): the poses one certified move with the
    /// steering held from them, children of the roots, so that the trees
    /// start out of a tight place along the car's own heading.
    fn seed_trees(&self, trees: &mut [Vec<Node>; 2], ctx: &Ctx<'_>, stats: &mut PlanStats) {
        let sc = &self.scene;
        for r in self.ring(&sc.goal, ctx, stats) {
            trees[1].push(Node {
                x: r.x,
                parent: Some(0),
                edge: Some(r.leg),
                side: Side::Gear(r.gear),
            });
        }
        for r in self.ring(&sc.start, ctx, stats) {
            if let Some(e) = reversed(&r.leg) {
                trees[0].push(Node {
                    x: r.x,
                    parent: Some(0),
                    edge: Some(e),
                    side: Side::Gear(-r.gear),
                });
            }
        }
    }
}

impl PlanResult {
    /// No path (yet), with the search's `stats`.
    pub(super) fn not_found(time_limit_hit: bool, stats: PlanStats) -> PlanResult {
        PlanResult {
            found: false,
            controls: None,
            legs: Vec::new(),
            waypoints: Vec::new(),
            path: Trajectory {
                t: Vec::new(),
                states: Vec::new(),
            },
            final_error: f64::INFINITY,
            min_clearance: f64::NAN,
            certified_clearance: f64::NAN,
            max_phi: f64::NAN,
            max_theta: f64::NAN,
            certified_steering_rate: f64::NAN,
            quality: None,
            first_cost: f64::INFINITY,
            time_limit_hit,
            stats,
        }
    }
}

/// The steering-rate bound of the local paths, relative to the bound
/// the whole path is certified with.
pub(super) const RATE_SLACK: f64 = 0.999;

/// The index of the node of `tree` (not empty) of the least `d`.
fn nearest_by(tree: &[Node], d: impl Fn(&VehicleState) -> f64) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (i, n) in tree.iter().enumerate() {
        let di = d(&n.x);
        if di < best.0 {
            best = (di, i);
        }
    }
    best.1
}

/// A uniform index below `n > 0`.
fn below(rng: &mut SeededRng, n: usize) -> usize {
    ((rng.next_f64() * n as f64) as usize).min(n - 1)
}

/// Failed shortcut attempts in a row after which the improvement stops.
const PATIENCE: usize = 150;

/// The sides of the stretch of waypoints `i..=j` of the path of `legs`:
/// the gear the car arrives in at waypoint `i` and leaves in from `j` (the
/// ends of the path where there is no move).
fn sides(legs: &[Controls], i: usize, j: usize) -> (Side, Side) {
    let before = legs[..i]
        .iter()
        .rev()
        .find_map(|c| gear(&motions(c), true))
        .map_or(Side::End, Side::Gear);
    let after = legs[j..]
        .iter()
        .find_map(|c| gear(&motions(c), false))
        .map_or(Side::End, Side::Gear);
    (before, after)
}

/// What every local path of a plan must satisfy, and the plan's clock.
pub(super) struct Ctx<'a> {
    pub(super) margin: f64,
    pub(super) rate: f64,
    pub(super) standstill: Standstill,
    /// Whether the time limit is reached.
    pub(super) clock: &'a dyn Fn() -> bool,
    /// Whether [`Ctx::out_of_time`] ever said so.
    pub(super) hit: std::cell::Cell<bool>,
}

impl<'a> Ctx<'a> {
    /// The context of a plan with `opts`, local paths held to `margin`
    /// and the time limit told by `clock`. The steering rate of the local
    /// paths is [`RATE_SLACK`] times the bound, 0.1 % to spare, so that
    /// the whole path re-certifies with the bound itself (as the
    /// clearance: margin on the legs, half of it on the whole path).
    pub(super) fn new(margin: f64, opts: &PlanOptions, clock: &'a dyn Fn() -> bool) -> Ctx<'a> {
        Ctx {
            margin,
            rate: RATE_SLACK * opts.max_steering_rate.unwrap_or(f64::INFINITY),
            standstill: opts.standstill,
            clock,
            hit: std::cell::Cell::new(false),
        }
    }

    /// Whether the time limit is reached (remembered in `hit`): asked
    /// before every certification of the phases after the search.
    pub(super) fn out_of_time(&self) -> bool {
        let t = (self.clock)();
        if t {
            self.hit.set(true);
        }
        t
    }
}

/// Why an extension added no node.
enum Refused {
    /// The standstill rule (the wheels would turn where they may not).
    Standstill,
    /// No certified path of some length.
    Path,
}

#[derive(Clone, Debug)]
struct Node {
    x: VehicleState,
    parent: Option<usize>,
    edge: Option<Controls>,
    /// Start tree: the gear the car arrives in; goal tree: the gear it
    /// leaves in ([`Side::End`] at the roots).
    side: Side,
}

/// The nodes from the root of a tree to node `last`, root first, by the
/// `parent` of each node.
pub(super) fn root_path(last: usize, parent: impl Fn(usize) -> Option<usize>) -> Vec<usize> {
    let mut chain = Vec::new();
    let mut k = Some(last);
    while let Some(i) = k {
        chain.push(i);
        k = parent(i);
    }
    chain.reverse();
    chain
}

#[cfg(test)]
mod tests {
    use super::super::lattice::tests::free;
    use super::*;

    fn never() -> bool {
        false
    }

    /// A planner whose goal is boxed in by walls: no path exists, the
    /// search runs until its budget or its time limit.
    fn boxed_in() -> Planner {
        Planner::new(
            crate::Scene::from_json(
                r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                    "start": [0, 0, 0, 0], "goal": [10, 0, 0, 0],
                    "bounds": {"min": [-5, -6], "max": [20, 6]},
                    "limits": {"phi_max": 0.6, "theta_max": 1.2},
                    "obstacles": [
                      {"cuboid": {"center": [11.3, 1.6], "half_extents": [3.5, 0.2], "angle": 0}},
                      {"cuboid": {"center": [11.3, -1.6], "half_extents": [3.5, 0.2], "angle": 0}},
                      {"cuboid": {"center": [8.4, 0], "half_extents": [0.2, 1.8], "angle": 0}},
                      {"cuboid": {"center": [14.3, 0], "half_extents": [0.2, 1.8], "angle": 0}}]}"#,
            )
            .unwrap(),
        )
        .unwrap()
    }

    /// The default time limit ([`PlanOptions::DEFAULT_MAX_TIME`]) stops a
    /// search that cannot succeed, and the result says so: with a counting
    /// clock (each reading 10 ms after the one before) the plan ends once
    /// the clock reads 10 s, after about a thousand readings, long before
    /// the iteration budget; without a limit the same clock lets it run
    /// to the budget.
    #[test]
    fn the_default_time_limit_stops_the_search_and_is_reported() {
        assert_eq!(
            PlanOptions::default().max_time,
            Some(PlanOptions::DEFAULT_MAX_TIME)
        );
        let p = boxed_in();
        let calls = std::cell::Cell::new(0u32);
        let clock = || {
            calls.set(calls.get() + 1);
            Duration::from_millis(10) * calls.get()
        };
        let opts = PlanOptions::default();
        let r = p.plan_clocked(&opts, &mut |_| {}, &clock).unwrap();
        assert!(!r.found && r.time_limit_hit);
        assert!(r.stats.elapsed >= PlanOptions::DEFAULT_MAX_TIME);
        // The readings up to 10 s, and the few after it.
        assert!(calls.get() <= 1020, "{}", calls.get());
        assert!(r.stats.iterations < opts.max_iterations / 10);
        // No limit: the (small) iteration budget ends the search.
        calls.set(0);
        let opts = PlanOptions {
            max_time: None,
            max_iterations: 300,
            ..PlanOptions::default()
        };
        let r = p.plan_clocked(&opts, &mut |_| {}, &clock).unwrap();
        assert!(!r.found && !r.time_limit_hit);
        assert_eq!(r.stats.iterations, 300);
    }

    /// The trees grown on the lattice: every pose the lattice expanded,
    /// from the start (edges parent -> node, the gear it arrives in) or
    /// from the goal (edges node -> parent, reversed, the gear it leaves
    /// in), each edge ending where it must, certified, in its gear.
    #[test]
    fn the_trees_grow_on_the_lattice() {
        let p = Planner::new(
            crate::Scene::from_json(
                r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                    "start": [0, 0, 0, 0], "goal": [40, 2, 0, 0],
                    "bounds": {"min": [-10, -10], "max": [55, 12]},
                    "limits": {"phi_max": 0.6, "theta_max": 1.2}}"#,
            )
            .unwrap(),
        )
        .unwrap();
        let ctx = super::super::manoeuvre::tests::ctx(Standstill::AtStops);
        let sc = &p.scene;
        for from_goal in [false, true] {
            let mut stats = PlanStats::default();
            // The other end too far to come near within a fifteenth of
            // the budget: the lattice gives up after a few expansions.
            let (path, expanded) = p.lattice_tree(
                &ctx,
                &Objective::default(),
                60,
                from_goal,
                &never,
                &mut stats,
            );
            assert!(path.is_none());
            let n = expanded.len();
            assert!(n >= 3, "{n}");
            let root = if from_goal { sc.goal } else { sc.start };
            let mut tree = vec![Node {
                x: root,
                parent: None,
                edge: None,
                side: Side::End,
            }];
            p.grow_on_lattice(&mut tree, from_goal, expanded);
            assert_eq!(tree.len(), n);
            for n in &tree[1..] {
                let up = n.parent.unwrap();
                let (from, to) = if from_goal {
                    (n.x, tree[up].x)
                } else {
                    (tree[up].x, n.x)
                };
                let edge = n.edge.as_ref().unwrap();
                let loc = Local::new(p.z(&from), edge).unwrap();
                let end = p.physical(&loc.end().unwrap());
                assert!(
                    end.iter().zip(&to).all(|(u, v)| (u - v).abs() < 1e-9),
                    "{from_goal}: {end:?} {to:?}"
                );
                assert!(p.certify(&loc, ctx.margin, f64::INFINITY, 2.0).complete);
                assert_eq!(
                    Side::Gear(gear(&motions(edge), !from_goal).unwrap()),
                    n.side,
                    "{from_goal}"
                );
            }
        }
    }

    /// The seeded trees: the goal's ring poses with their moves to the
    /// goal (node -> parent), the start's with the moves from the start
    /// (parent -> node), each edge ending where it must and certified.
    #[test]
    fn the_seeded_trees_hold_the_rings() {
        let p = free();
        let ctx = super::super::manoeuvre::tests::ctx(Standstill::AtStops);
        let sc = &p.scene;
        let root = |x: VehicleState| Node {
            x,
            parent: None,
            edge: None,
            side: Side::End,
        };
        let mut trees = [vec![root(sc.start)], vec![root(sc.goal)]];
        p.seed_trees(&mut trees, &ctx, &mut PlanStats::default());
        for (t, tree) in trees.iter().enumerate() {
            assert!(tree.len() > 4, "{t}: {}", tree.len());
            for n in &tree[1..] {
                assert_eq!(n.parent, Some(0));
                let (from, to) = if t == 0 {
                    (tree[0].x, n.x)
                } else {
                    (n.x, tree[0].x)
                };
                let loc = Local::new(p.z(&from), n.edge.as_ref().unwrap()).unwrap();
                let end = p.physical(&loc.end().unwrap());
                assert!(
                    end.iter().zip(&to).all(|(u, v)| (u - v).abs() < 1e-9),
                    "{t}: {end:?} {to:?}"
                );
                assert!(
                    p.certify(&loc, ctx.margin, f64::INFINITY, ctx.rate)
                        .complete
                );
            }
        }
    }

    /// A kept path that does not re-certify as a whole (here it drives
    /// into a wall) is passed over for the cheapest one that does, even
    /// when the first path fails too; with none that does, no path is
    /// reported.
    #[test]
    fn the_cheapest_kept_path_that_certifies_as_a_whole_is_returned() {
        use super::super::local::chained;
        use crate::ControlSegment;
        let p = Planner::new(
            crate::Scene::from_json(
                r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                    "start": [0, 0, 0, 0], "goal": [2, 0, 0, 0],
                    "bounds": {"min": [-10, -10], "max": [20, 10]},
                    "limits": {"phi_max": 0.6, "theta_max": 1.2},
                    "obstacles": [
                      {"cuboid": {"center": [7, 0], "half_extents": [0.5, 3], "angle": 0}}]}"#,
            )
            .unwrap(),
        )
        .unwrap();
        let ctx = super::super::manoeuvre::tests::ctx(Standstill::AtStops);
        let ob = Objective::default();
        let ahead = |m: f64| chained(vec![ControlSegment::constant(m, &[1.0, 0.0])]).unwrap();
        let x = |m: f64| VehicleState::from([m, 0.0, 0.0, 0.0]);
        // The car's front is 3.6 m ahead of its rear axle, the wall's face
        // at x = 6.5: 6 m ahead hits it, 2 m (two legs of 1 m) does not.
        let into_wall = || (vec![x(0.0), x(6.0)], vec![ahead(6.0)]);
        let clear = (vec![x(0.0), x(1.0), x(2.0)], vec![ahead(1.0), ahead(1.0)]);
        type Path = (Vec<VehicleState>, Vec<Controls>);
        let at = |c: f64, (w, l): Path| (c, w, l);
        let mut r = PlanResult::not_found(false, PlanStats::default());
        let all = vec![
            at(3.0, into_wall()),
            at(2.0, clear.clone()),
            at(1.0, into_wall()),
        ];
        assert!(p.finish_cheapest(&mut r, all, &ctx, &ob).unwrap());
        assert!(r.found && r.final_error < 1e-9, "{}", r.final_error);
        assert_eq!(r.waypoints, clear.0);
        assert_eq!(r.stats.waypoints[1], 3);
        assert!(r.certified_clearance >= ctx.margin / 2.0);
        // Of equal costs the later first; none certifies: none found.
        let mut r = PlanResult::not_found(false, PlanStats::default());
        let short = (vec![x(0.0), x(1.0)], vec![ahead(1.0)]);
        let tie = vec![at(1.0, clear.clone()), at(1.0, short.clone())];
        assert!(p.finish_cheapest(&mut r, tie, &ctx, &ob).unwrap());
        assert_eq!(r.waypoints, short.0);
        let mut r = PlanResult::not_found(false, PlanStats::default());
        let none = vec![at(2.0, into_wall()), at(1.0, into_wall())];
        assert!(!p.finish_cheapest(&mut r, none, &ctx, &ob).unwrap());
        assert!(!r.found && r.controls.is_none());
    }
}
