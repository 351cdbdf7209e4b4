//! The lattice search: best-first (A*) search over motion primitives the
//! car follows by construction, on a hashed grid of poses, with an
//! obstacle-aware heuristic, and an exact final connection to the goal.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use crate::{ControlSegment, Controls};

use super::collision::World;
use super::local::{Local, chained, reversed};
use super::objective::{Objective, Side, Standstill, motions};
use super::planner::Planner;
use super::search::{Ctx, PlanStats, root_path};
use super::vehicle::VehicleState;

/// The travel of a primitive that turns the wheels while driving (m, at
/// its initial speed).
const STEP: f64 = 1.0;
/// The longest travel of a primitive that drives with the steering held
/// until it is blocked (m along `x`), and the shortest kept.
const REACH: f64 = 4.0;
const MIN_REACH: f64 = 0.05;
/// The grid of the hashed poses: position cell (m), heading bin (rad).
const CELL: f64 = 0.3;
const HEADING_BIN: f64 = 0.1;
/// Where the clearance along a primitive is below `TIGHT` (m), its end
/// is hashed on a grid `FINE` times finer: small moves in tight spaces.
const TIGHT: f64 = 0.5;
const FINE: f64 = 6.0;
/// The steering angles a primitive ends at: `PHI_LEVELS` evenly spaced in
/// `[-PHI_FILL phi_max, PHI_FILL phi_max]`.
const PHI_LEVELS: usize = 5;
pub(super) const PHI_FILL: f64 = 0.97;
/// The inflation of the heuristic (a weighted A*).
const WEIGHT: f64 = 1.5;
/// The exact connection to the goal is tried from the expanded poses
/// within this distance (m) and heading difference (rad) of the goal.
const CONNECT_RADIUS: f64 = 6.0;
const CONNECT_HEADING: f64 = 1.6;
/// The lattice gives up when no pose it expanded came near enough to the
/// target to try the final connection within `1 / ARRIVE_SLICE` of its
/// budget, and, when it came near from afar, when that many more
/// expansions after its first try found no connection.
const ARRIVE_SLICE: usize = 15;
/// The rate of the steering's swing before a hold, relative to the bound.
const RATE_FILL: f64 = 0.8;
/// How much longer the search goes on after the first connection.
const ANYTIME: usize = 3;
/// The part of the kinematic heuristic counted (its grid overestimates).
const KIN_FILL: f64 = 0.8;
/// The grid of the heuristic: cell size (m) and most cells.
const DIST_CELL: f64 = 0.25;
const DIST_MAX_CELLS: usize = 1 << 20;

/// Obstacle-aware distances of the plane to the goal's rear axle, by
/// Dijkstra on an 8-connected grid.
///
/// A cell is free when the disc of radius `rho - cell / sqrt 2` about its
/// centre is, `rho` the radius of the largest disc about the rear axle
/// inside the footprint: every cell the rear axle of a free pose visits is
/// free, so the grid distance (less a cell) is almost a lower bound of the
/// rear axle's path length.
struct Distances {
    min: [f64; 2],
    cell: f64,
    n: [usize; 2],
    d: Vec<f64>,
}

/// The smallest `|x|` between `p` and `q` (0 when they straddle 0).
pub(super) fn least(p: f64, q: f64) -> f64 {
    if p * q <= 0.0 {
        0.0
    } else {
        p.abs().min(q.abs())
    }
}

/// The chained `z2` of the steering `tan phi` at the heading `tan theta =
/// t` (`tan phi = l z2 / (1 + z3^2)^(3/2)`, wheelbase `l`).
pub(super) fn z2_of(tan_phi: f64, t: f64, l: f64) -> f64 {
    tan_phi * (1.0 + t * t).powf(1.5) / l
}

/// Whether the pose `x` is near enough to `target` for the final
/// connection to be tried: within [`CONNECT_RADIUS`] and
/// [`CONNECT_HEADING`].
fn near_target(x: &VehicleState, target: &VehicleState) -> bool {
    (x[0] - target[0]).hypot(x[1] - target[1]) < CONNECT_RADIUS
        && (x[2] - target[2]).abs() < CONNECT_HEADING
}

/// The slice of the budget `max` after which the lattice gives up
/// (`1 / ARRIVE_SLICE` of it, at least one pose).
fn slice(max: usize) -> usize {
    (max / ARRIVE_SLICE).max(1)
}

/// A non-negative `f64` as an integer of the same order.
fn key(x: f64) -> u64 {
    x.max(0.0).to_bits()
}

impl Distances {
    /// The distances, or `None` when `out_of_time` says so while the grid
    /// is built. Each obstacle marks the cells its bounding circle (grown
    /// by the disc) covers, so that the work grows with the obstacles'
    /// area, not with cells times obstacles.
    fn new(
        world: &World,
        goal: [f64; 2],
        rho: f64,
        out_of_time: &dyn Fn() -> bool,
    ) -> Option<Distances> {
        let b = *world.bounds();
        let (w, h) = (b.max[0] - b.min[0], b.max[1] - b.min[1]);
        let cell = DIST_CELL.max((w * h / DIST_MAX_CELLS as f64).sqrt());
        let n = [
            (w / cell).ceil() as usize + 1,
            (h / cell).ceil() as usize + 1,
        ];
        let r = rho - cell * std::f64::consts::FRAC_1_SQRT_2;
        let centre = |i: usize, j: usize| (b.min[0] + i as f64 * cell, b.min[1] + j as f64 * cell);
        let mut free: Vec<bool> = (0..n[0] * n[1])
            .map(|k| {
                let (x, y) = centre(k % n[0], k / n[0]);
                r <= 0.0 || b.clearance(&[(x, y)]) > r
            })
            .collect();
        if r > 0.0 {
            // The cells (i, j) along one axis within `reach` of `c`.
            let span = |c: f64, reach: f64, min: f64, n: usize| {
                let lo = ((c - reach - min) / cell).floor().max(0.0);
                let hi = ((c + reach - min) / cell).ceil().min((n - 1) as f64);
                (lo as usize, hi as usize, lo <= hi)
            };
            for k in 0..world.obstacles().len() {
                let (c, radius) = world.bounding_circle(k);
                let (i0, i1, ok_i) = span(c[0], radius + r, b.min[0], n[0]);
                let (j0, j1, ok_j) = span(c[1], radius + r, b.min[1], n[1]);
                if !(ok_i && ok_j) {
                    continue;
                }
                for j in j0..=j1 {
                    if out_of_time() {
                        return None;
                    }
                    for i in i0..=i1 {
                        let m = j * n[0] + i;
                        if free[m] {
                            let (x, y) = centre(i, j);
                            free[m] = world.disc_clear_of(k, x, y, r);
                        }
                    }
                }
            }
        }
        let mut out = Distances {
            min: b.min,
            cell,
            n,
            d: vec![f64::INFINITY; n[0] * n[1]],
        };
        let g = out.index(goal[0], goal[1]);
        out.d[g] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push(Reverse((0, g)));
        let mut pops = 0usize;
        while let Some(Reverse((dk, k))) = heap.pop() {
            pops += 1;
            if pops % 65_536 == 0 && out_of_time() {
                return None;
            }
            let dist = f64::from_bits(dk);
            if dist > out.d[k] {
                continue;
            }
            let (i, j) = ((k % n[0]) as i64, (k / n[0]) as i64);
            for (di, dj) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (a, c) = (i + di, j + dj);
                if a < 0 || c < 0 || a >= n[0] as i64 || c >= n[1] as i64 {
                    continue;
                }
                let m = c as usize * n[0] + a as usize;
                if !free[m] {
                    continue;
                }
                let nd = dist + cell * ((di * di + dj * dj) as f64).sqrt();
                if nd < out.d[m] {
                    out.d[m] = nd;
                    heap.push(Reverse((key(nd), m)));
                }
            }
        }
        Some(out)
    }

    fn index(&self, x: f64, y: f64) -> usize {
        let i = (((x - self.min[0]) / self.cell).round().max(0.0) as usize).min(self.n[0] - 1);
        let j = (((y - self.min[1]) / self.cell).round().max(0.0) as usize).min(self.n[1] - 1);
        j * self.n[0] + i
    }

    /// The distance of `(x, y)` to the goal (less a cell; `inf` where the
    /// goal cannot be reached).
    fn at(&self, x: f64, y: f64) -> f64 {
        (self.d[self.index(x, y)] - self.cell).max(0.0)
    }
}

/// The cost of reaching a pose from the target pose in free space (the
/// same as from the pose to the target: a path reversed has the same
/// length and gear changes), by Dijkstra over arcs of full lock either way
/// or straight, forwards and backwards, on a grid of the target's frame
/// (`NH_HALF` m either way, cells of `NH_CELL` m, `NH_HEADINGS` headings;
/// a gear change costs the cusp penalty): the kinematic part of the
/// heuristic, where the obstacle-aware [`Distances`] know nothing of the
/// heading.
pub(super) struct Kinematic {
    target: [f64; 3],
    n: usize,
    d: Vec<f64>,
}

const NH_HALF: f64 = 9.0;
const NH_CELL: f64 = 0.4;
const NH_HEADINGS: usize = 36;
const NH_ARC: f64 = 1.2;

impl Kinematic {
    pub(super) fn new(target: [f64; 3], curvature: f64, cusp_penalty: f64) -> Kinematic {
        let n = (2.0 * NH_HALF / NH_CELL).round() as usize + 1;
        let nh = NH_HEADINGS;
        let size = n * n * nh;
        // States: cell, heading bin, gear (0 none, 1 forwards, 2 backwards).
        let mut d = vec![f64::INFINITY; size * 3];
        let half = (n / 2) as i64;
        let idx =
            |i: i64, j: i64, k: usize, g: usize| ((g * nh + k) * n + j as usize) * n + i as usize;
        let start = idx(half, half, 0, 0);
        d[start] = 0.0;
        let mut heap = BinaryHeap::new();
        heap.push(Reverse((0u64, start)));
        let dpsi = std::f64::consts::TAU / nh as f64;
        while let Some(Reverse((dk, m))) = heap.pop() {
            let dist = f64::from_bits(dk);
            if dist > d[m] {
                continue;
            }
            let i = (m % n) as i64;
            let j = ((m / n) % n) as i64;
            let k = (m / (n * n)) % nh;
            let g = m / (n * n * nh);
            let psi = k as f64 * dpsi;
            for sigma in [1.0f64, -1.0] {
                let g1 = if sigma > 0.0 { 1 } else { 2 };
                let extra = if g != 0 && g != g1 { cusp_penalty } else { 0.0 };
                for kappa in [-curvature, 0.0, curvature] {
                    let turn = sigma * kappa * NH_ARC;
                    let (du, dv) = if kappa == 0.0 {
                        (sigma * NH_ARC, 0.0)
                    } else {
                        (turn.sin() / kappa, (1.0 - turn.cos()) / kappa)
                    };
                    let (sp, cp) = psi.sin_cos();
                    let (x, y) = (du * cp - dv * sp, du * sp + dv * cp);
                    let i1 = i + (x / NH_CELL).round() as i64;
                    let j1 = j + (y / NH_CELL).round() as i64;
                    if i1 < 0 || j1 < 0 || i1 >= n as i64 || j1 >= n as i64 {
                        continue;
                    }
                    let k1 = ((psi + turn) / dpsi).round().rem_euclid(nh as f64) as usize % nh;
                    let m1 = idx(i1, j1, k1, g1);
                    let nd = dist + NH_ARC + extra;
                    if nd < d[m1] {
                        d[m1] = nd;
                        heap.push(Reverse((key(nd), m1)));
                    }
                }
            }
        }
        // The best over the gears.
        let mut best = vec![f64::INFINITY; size];
        for (m, b) in best.iter_mut().enumerate() {
            *b = d[m].min(d[m + size]).min(d[m + 2 * size]);
        }
        Kinematic { target, n, d: best }
    }

    /// The cost from `(x, y, theta)` (`0` outside the grid).
    fn at(&self, x: f64, y: f64, theta: f64) -> f64 {
        self.cost(x, y, theta).unwrap_or(0.0)
    }

    /// The cost from `(x, y, theta)` (`None` outside the grid or out of
    /// reach).
    pub(super) fn cost(&self, x: f64, y: f64, theta: f64) -> Option<f64> {
        let [tx, ty, tt] = self.target;
        let (s, c) = tt.sin_cos();
        let (dx, dy) = (x - tx, y - ty);
        let (u, v) = (dx * c + dy * s, -dx * s + dy * c);
        if u.abs() >= NH_HALF || v.abs() >= NH_HALF {
            return None;
        }
        let half = (self.n / 2) as f64;
        let i = (u / NH_CELL + half).round() as usize;
        let j = (v / NH_CELL + half).round() as usize;
        let dpsi = std::f64::consts::TAU / NH_HEADINGS as f64;
        let k = ((theta - tt) / dpsi).round().rem_euclid(NH_HEADINGS as f64) as usize % NH_HEADINGS;
        let d = self.d[(k * self.n + j) * self.n + i];
        d.is_finite().then_some(d)
    }
}

/// A pose of the lattice search: the chained state, the gear it arrives
/// in, the cost from the start, and how it was reached.
struct Node {
    z: VehicleState,
    tight: bool,
    gear: Side,
    g: f64,
    parent: Option<usize>,
    edge: Option<Controls>,
}

/// A motion primitive: its gear and chained controls.
struct Primitive {
    gear: i8,
    controls: Controls,
    /// The car drives until the certification stops it (clearance or
    /// limits), at most `REACH`: the certified prefix is the primitive.
    until_blocked: bool,
}

/// The hashed grid cell of a pose in a gear.
type Cell = (i64, i64, i64, i64, i8, bool);

impl Planner {
    /// The motion primitives from chained state `z` arriving in `gear`, as
    /// a driver moves: in each direction, either the steering moves at a
    /// constant rate of the chained input to one of `PHI_LEVELS` levels
    /// while the car drives `STEP` (`b1 = +-1 / sqrt(1 + z3^2)`, `b2`
    /// constant), or the car drives with the steering held (`b2 = 0`) until
    /// it is blocked, at most `REACH` along `x` (cut by the certification:
    /// [`Primitive::until_blocked`]) — where the standstill rule lets the
    /// wheels turn (a gear change, the start), after turning them to the
    /// full lock either way or straight. A level's `z2` is taken at the
    /// smallest `|theta|` the primitive is predicted to reach, where
    /// `|phi|` is largest.
    fn primitives(
        &self,
        z: &VehicleState,
        gear: Side,
        standstill: Standstill,
        rate: f64,
    ) -> Vec<Primitive> {
        let l = self.vehicle.scale();
        let pm = PHI_FILL * self.scene.limits.phi_max;
        let x = self.physical(z);
        let (th0, phi0) = (x[2], x[3]);
        let speed = 1.0 / (1.0 + z[2] * z[2]).sqrt();
        let z2 = |phit: f64, phi_avg: f64, s: f64, step: f64| {
            let th1 = th0 + s * step * phi_avg.tan() / l;
            z2_of(phit.tan(), least(th0, th1).tan(), l)
        };
        let mut out = Vec::new();
        let mut push = |gear: i8, segs: Vec<ControlSegment>, until_blocked: bool| {
            if let Ok(controls) = chained(segs) {
                out.push(Primitive {
                    gear,
                    controls,
                    until_blocked,
                });
            }
        };
        for sigma in [1i8, -1] {
            let s = f64::from(sigma);
            let cusp = matches!(gear, Side::Gear(g) if g != sigma);
            let turn_ok = match standstill {
                Standstill::Anywhere => true,
                Standstill::AtStops => cusp || gear == Side::End,
                Standstill::Never => false,
            };
            for k in 0..PHI_LEVELS {
                let phit = pm * (2.0 * k as f64 / (PHI_LEVELS - 1) as f64 - 1.0);
                // The level at the smaller |theta| of the ends; the end's
                // heading follows from the level itself (`z3(T) = z3 + b1 T
                // (z2 + zr) / 2` with `z2` linear), so it is refined by a
                // few fixed-point steps from the estimate at the mean
                // steering (the estimate alone can end past the limit when
                // |theta| falls fast).
                let mut zr = z2(phit, 0.5 * (phi0 + phit), s, STEP);
                for _ in 0..4 {
                    let th1 = (z[2] + s * speed * STEP * 0.5 * (z[1] + zr)).atan();
                    zr = z2_of(phit.tan(), least(th0, th1).tan(), l);
                }
                // Between the ends |phi| can still rise past the level when
                // |theta| falls while z2 is near the start's (a start near
                // full lock): the level is drawn towards zero until the
                // largest |tan phi| on the segment (sampled, closed form) is
                // within the level's bound.
                let peak = |zr: f64| {
                    let b2 = (zr - z[1]) / STEP;
                    (0..=32)
                        .map(|i| {
                            let t = STEP * f64::from(i) / 32.0;
                            let z3 = z[2] + s * speed * (z[1] * t + 0.5 * b2 * t * t);
                            l * (z[1] + b2 * t).abs() / (1.0 + z3 * z3).powf(1.5)
                        })
                        .fold(0.0, f64::max)
                };
                let bound = pm.tan().max(phit.tan().abs());
                for _ in 0..8 {
                    let m = peak(zr);
                    if m.is_nan() || m <= bound {
                        break;
                    }
                    zr *= bound / m;
                }
                push(
                    sigma,
                    vec![ControlSegment::constant(
                        STEP,
                        &[s * speed, (zr - z[1]) / STEP],
                    )],
                    false,
                );
            }
            let hold = ControlSegment::constant(REACH / speed, &[s * speed, 0.0]);
            if turn_ok {
                for phit in [-pm, 0.0, pm] {
                    let zh = z2(phit, phit, s, REACH);
                    let mut segs = vec![];
                    if (zh - z[1]).abs() > 1e-9 {
                        segs.push(ControlSegment::constant(1.0, &[0.0, zh - z[1]]));
                    }
                    segs.push(hold.clone());
                    push(sigma, segs, true);
                }
            } else if !cusp {
                // Rolling: the steering swings to the level at RATE_FILL of
                // the rate bound, then is held.
                for phit in [-pm, 0.0, pm] {
                    let zh = z2(phit, phit, s, REACH);
                    // The swing at the start's heading.
                    let q = (1.0 + z[2] * z[2]).powf(1.5);
                    let dphi = ((l * zh / q).atan() - phi0).abs();
                    let mut segs = vec![];
                    if dphi > 1e-6 {
                        // Over the swing `|dphi/ds| <= l |b2| sqrt(q0) / q^2`
                        // (`q = 1 + tan^2 theta`, smallest at the smallest
                        // `|theta|` reached, within `len tan(pm) / l` of
                        // `th0`): the swing is long enough for that bound.
                        let q0 = 1.0 + z[2] * z[2];
                        let mut len = (dphi / (RATE_FILL * rate)).max(MIN_REACH);
                        for _ in 0..3 {
                            let (a, b) = (th0 - len * pm.tan() / l, th0 + len * pm.tan() / l);
                            let thm = least(a, b);
                            let q = 1.0 + thm.tan().powi(2);
                            len = len.max(
                                l * (zh - z[1]).abs() * q0.sqrt() / (q * q * RATE_FILL * rate),
                            );
                        }
                        segs.push(ControlSegment::constant(
                            len,
                            &[s * speed, (zh - z[1]) / len],
                        ));
                    }
                    segs.push(hold.clone());
                    push(sigma, segs, true);
                }
            }
        }
        out
    }

    fn cell(&self, z: &VehicleState, gear: Side, tight: bool) -> Cell {
        let x = self.physical(z);
        let f = if tight { FINE } else { 1.0 };
        let dphi = self.scene.limits.phi_max * PHI_FILL * 2.0 / (PHI_LEVELS - 1) as f64;
        let g = match gear {
            Side::Gear(g) => g,
            _ => 0,
        };
        (
            (f * x[0] / CELL).round() as i64,
            (f * x[1] / CELL).round() as i64,
            (f * x[2] / HEADING_BIN).round() as i64,
            (x[3] / dphi).round() as i64,
            g,
            tight,
        )
    }

    /// The lattice search (see [`Planner`]): the waypoints and legs of a
    /// certified path from the start to the goal, or `None` when the search
    /// is exhausted, exceeds `max_expansions` or `out_of_time` says so.
    /// With `from_goal` the search runs from the goal to the start and the
    /// path found is reversed (`b(t) -> -b(T - t)`: the same path
    /// backwards, its gear changes and stops where they were, its length,
    /// steering and clearance the same): the lattice is exact at its root
    /// and the final connection needs room, so the search starts at the
    /// tighter end.
    /// Also the poses it expanded (its root first, each after its parent),
    /// a tree RRT-Connect grows on when the lattice finds no path.
    pub(super) fn lattice_tree(
        &self,
        ctx: &Ctx<'_>,
        objective: &Objective,
        max_expansions: usize,
        from_goal: bool,
        out_of_time: &dyn Fn() -> bool,
        stats: &mut PlanStats,
    ) -> (Option<Path>, Vec<Expanded>) {
        let sc = &self.scene;
        let (root, target) = if from_goal {
            (sc.goal, sc.start)
        } else {
            (sc.start, sc.goal)
        };
        let geo = sc.car();
        let rho = (0.5 * geo.width).min(geo.rear_overhang);
        let Some(dist) = Distances::new(&self.world, [target[0], target[1]], rho, out_of_time)
        else {
            return (None, Vec::new());
        };
        let turning_radius = self.vehicle.scale() / sc.limits.phi_max.tan();
        let kin = Kinematic::new(
            [target[0], target[1], target[2]],
            PHI_FILL * sc.limits.phi_max.tan() / self.vehicle.scale(),
            objective.cusp_penalty,
        );
        let h = |z: &VehicleState| {
            let x = self.physical(z);
            dist.at(x[0], x[1])
                .max(turning_radius * (x[2] - target[2]).abs())
                .max(KIN_FILL * kin.at(x[0], x[1], x[2]))
        };
        let ring = self.ring(&target, ctx, stats);
        // The root is beyond the connection radius of the target (a turn
        // in place is not "from afar", whatever its headings).
        let afar = (root[0] - target[0]).hypot(root[1] - target[1]) >= CONNECT_RADIUS;
        let z0 = self.z(&root);
        if !h(&z0).is_finite() {
            return (None, Vec::new());
        }
        let mut nodes = vec![Node {
            z: z0,
            tight: true,
            gear: Side::End,
            g: 0.0,
            parent: None,
            edge: None,
        }];
        let mut best: HashMap<Cell, f64> = HashMap::new();
        best.insert(self.cell(&z0, Side::End, true), 0.0);
        let mut open = BinaryHeap::new();
        open.push(Reverse((key(WEIGHT * h(&z0)), 0usize)));
        let mut expansions = 0;
        let mut found: Option<(f64, usize, Controls)> = None;
        // After the first connection the search goes on for a while
        // (`ANYTIME` times as many expansions) while it may find a cheaper
        // path: the cheapest is kept.
        let mut found_at = 0;
        // The final connections tried, and the expansion of the first.
        let mut tries = 0usize;
        let mut first_try = 0usize;
        let slice = slice(max_expansions);
        // The nodes expanded, in order.
        let mut done: Vec<usize> = Vec::new();
        while let Some(Reverse((fk, i))) = open.pop() {
            if let Some((c_best, ..)) = &found {
                if f64::from_bits(fk) >= *c_best || expansions >= ANYTIME * found_at {
                    break;
                }
            }
            let (z, gear, g) = (nodes[i].z, nodes[i].gear, nodes[i].g);
            if best
                .get(&self.cell(&z, gear, nodes[i].tight))
                .is_some_and(|&b| b < g)
            {
                continue;
            }
            if expansions >= max_expansions || ((expansions + 1) % 64 == 0 && out_of_time()) {
                break;
            }
            // Not near the target within a slice of the budget: the
            // lattice gives up (RRT-Connect runs). Come near from afar
            // (its root beyond the connection radius: a manoeuvre or a
            // turn in place gets the whole budget) and a slice of
            // expansions since the first try found no connection: the
            // target is not approached from where the lattice arrived,
            // and RRT-Connect, growing on its poses, finds the approach.
            let unreached = tries == 0 && expansions >= slice;
            let not_approached =
                found.is_none() && afar && tries > 0 && expansions >= first_try + slice;
            if unreached || not_approached {
                break;
            }
            // Only the poses expanded are counted.
            expansions += 1;
            done.push(i);
            let x = self.physical(&z);
            if near_target(&x, &target) {
                if tries == 0 {
                    first_try = expansions;
                }
                tries += 1;
                if let Some(c) = self
                    .connect(&x, &target, gear, Side::End, ctx, stats)
                    .or_else(|| self.connect_ring(&x, gear, &ring, ctx, stats))
                {
                    let total = Local::new(self.z(&x), &c).map_or(f64::INFINITY, |loc| {
                        let m = motions(&c);
                        let cusp = matches!((gear, super::objective::gear(&m, false)),
                            (Side::Gear(a), Some(b)) if a != b);
                        g + self.quality(&loc, &c, objective).cost
                            + if cusp { objective.cusp_penalty } else { 0.0 }
                    });
                    if found.as_ref().is_none_or(|f| total < f.0) {
                        found = Some((total, i, c));
                        if found_at == 0 {
                            found_at = expansions;
                        }
                    }
                }
            }
            for p in self.primitives(&z, gear, ctx.standstill, ctx.rate) {
                let (sigma, c) = (p.gear, p.controls);
                if !ctx.standstill.allows(&motions(&c), gear, Side::Unknown) {
                    continue;
                }
                let Ok(loc) = Local::new(z, &c) else {
                    continue;
                };
                let g1 = Side::Gear(sigma);
                let cusp = matches!(gear, Side::Gear(p) if p != sigma);
                let extra = if cusp { objective.cusp_penalty } else { 0.0 };
                // A primitive of known end into a cell reached more cheaply
                // is not certified.
                let pruned = |loc: &Local, c: &Controls| {
                    let z1 = loc.end()?;
                    let cost = g + self.quality(loc, c, objective).cost + extra;
                    let h1 = h(&z1);
                    let seen = best
                        .get(&self.cell(&z1, g1, false))
                        .is_some_and(|&b| b <= cost);
                    (h1.is_finite() && cost.is_finite() && !seen).then_some((z1, cost, h1))
                };
                if !p.until_blocked && pruned(&loc, &c).is_none() {
                    continue;
                }
                stats.local_paths += 1;
                let ck = self.certify(&loc, ctx.margin, REACH, ctx.rate);
                stats.clearance_queries += ck.queries;
                let (c, loc) = if ck.complete {
                    (c, loc)
                } else if p.until_blocked {
                    let (seg, s, travel) = ck.until_blocked(REACH);
                    if travel < MIN_REACH {
                        continue;
                    }
                    let Some(c) = loc.prefix(seg, s) else {
                        continue;
                    };
                    let Ok(loc) = Local::new(z, &c) else {
                        continue;
                    };
                    (c, loc)
                } else {
                    continue;
                };
                let Some((z1, cost, h1)) = pruned(&loc, &c) else {
                    continue;
                };
                let tight = ck.min_clearance < TIGHT;
                let cell = self.cell(&z1, g1, tight);
                if tight && best.get(&cell).is_some_and(|&b| b <= cost) {
                    continue;
                }
                best.insert(cell, cost);
                nodes.push(Node {
                    z: z1,
                    tight,
                    gear: g1,
                    g: cost,
                    parent: Some(i),
                    edge: Some(c),
                });
                open.push(Reverse((key(cost + WEIGHT * h1), nodes.len() - 1)));
            }
        }
        stats.lattice_expansions += expansions;
        stats.nodes[0] += nodes.len();
        for n in &nodes {
            let x = self.physical(&n.z);
            for k in 0..2 {
                stats.explored[0][k] = stats.explored[0][k].min(x[k]);
                stats.explored[1][k] = stats.explored[1][k].max(x[k]);
            }
        }
        let Some((_, last, conn)) = found else {
            // The expanded poses: a parent is expanded before its children.
            let mut index = vec![usize::MAX; nodes.len()];
            let mut tree = Vec::with_capacity(done.len());
            for &i in &done {
                index[i] = tree.len();
                let n = &nodes[i];
                tree.push(Expanded {
                    x: self.physical(&n.z),
                    parent: n.parent.map(|p| index[p]),
                    edge: n.edge.clone(),
                    gear: n.gear,
                });
            }
            return (None, tree);
        };
        let chain = root_path(last, |i| nodes[i].parent);
        let mut way: Vec<VehicleState> =
            chain.iter().map(|&i| self.physical(&nodes[i].z)).collect();
        way[0] = root;
        way.push(target);
        let mut legs: Vec<Controls> = chain[1..]
            .iter()
            .filter_map(|&i| nodes[i].edge.clone())
            .collect();
        legs.push(conn);
        (from_start(way, legs, from_goal), Vec::new())
    }
}

/// A path: its waypoints and the legs between them.
pub(super) type Path = (Vec<VehicleState>, Vec<Controls>);

/// A pose the lattice search expanded: the vehicle's state, its parent
/// (an index among the expanded poses), the primitive from the parent in
/// the search's direction and the gear it arrives in.
pub(super) struct Expanded {
    pub(super) x: VehicleState,
    pub(super) parent: Option<usize>,
    pub(super) edge: Option<Controls>,
    pub(super) gear: Side,
}

/// A path (waypoints and legs) found from the goal when `from_goal`, as
/// from the start: reversed (`None` if a leg cannot be).
pub(super) fn from_start(
    mut way: Vec<VehicleState>,
    legs: Vec<Controls>,
    from_goal: bool,
) -> Option<(Vec<VehicleState>, Vec<Controls>)> {
    if !from_goal {
        return Some((way, legs));
    }
    way.reverse();
    let legs = legs.iter().rev().map(reversed).collect::<Option<_>>()?;
    Some((way, legs))
}

#[cfg(test)]
pub(super) mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::Scene;

    /// A planner of a free scene (for the unit tests of the planning).
    pub(in super::super) fn free() -> Planner {
        Planner::new(
            Scene::from_json(
                r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                    "start": [0, 0, 0, 0], "goal": [5, 1, 0, 0],
                    "bounds": {"min": [-50, -50], "max": [50, 50]},
                    "limits": {"phi_max": 0.6, "theta_max": 1.2}}"#,
            )
            .unwrap(),
        )
        .unwrap()
    }

    fn p_cert(p: &Planner, loc: &Local) -> super::super::certify::Check {
        p.certify(loc, 0.01, f64::INFINITY, 2.0)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Every primitive from a pose with `|theta| <= 0.6` keeps the
        /// standstill rule where it is offered (the wheels turn only at
        /// a gear change or at the start), and in free space it is
        /// certified with `|dphi/ds| <= 2 rad/m` and the limits on
        /// `|phi|` and `|theta|`: a car follows it without stopping.
        #[test]
        fn primitives_obey_the_rate_and_standstill_rules(
            theta in -0.6f64..0.6,
            phi in -0.58f64..0.58,
            gear in 0usize..3,
            rule in 0usize..3,
        ) {
            let pl = free();
            let gear = [Side::End, Side::Gear(1), Side::Gear(-1)][gear];
            let rule = [Standstill::Anywhere, Standstill::AtStops, Standstill::Never][rule];
            let z = pl.z(&[0.0, 0.0, theta, phi].into());
            let prims = pl.primitives(&z, gear, rule, 2.0);
            prop_assert!(prims.len() > 2 * PHI_LEVELS);
            for p in &prims {
                let m = motions(&p.controls);
                prop_assert!(rule.allows(&m, gear, Side::Unknown), "{m:?} after {gear:?}");
                prop_assert_eq!(super::super::objective::gear(&m, true), Some(p.gear));
                let loc = Local::new(z, &p.controls).unwrap();
                let ck = p_cert(&pl, &loc);
                // In free space only the limits on |phi| and |theta| stop a
                // held steering before REACH.
                prop_assert!(
                    ck.complete
                        || (p.until_blocked && (ck.max_phi >= 0.98 * 0.6 || ck.max_theta >= 0.98 * 1.2)),
                    "theta {theta} phi {phi}: {:?}", p.controls
                );
                prop_assert!(ck.max_rate <= 2.0);
                // STEP of travel, or REACH along x for a held steering.
                let q = pl.quality(&loc, &p.controls, &Objective::length());
                if p.until_blocked {
                    prop_assert!(!ck.complete || q.length >= REACH - 1e-9, "{}", q.length);
                } else {
                    prop_assert!((q.length - STEP).abs() < 0.25 * STEP, "{}", q.length);
                }
            }
        }
    }

    /// A goal in a box whose only opening is narrower than the car (but
    /// not than the heuristic's disc): the lattice comes near it from 20 m
    /// away, its final connections all fail, and it gives up a slice of
    /// its budget after the first try (RRT-Connect takes over there);
    /// from a root already near the target (a manoeuvre in place) or
    /// within the connection radius but headed too far away (a turn in
    /// place) it uses the whole budget.
    #[test]
    fn the_lattice_gives_up_a_slice_after_its_first_try_from_afar() {
        // The box and the start (in the box's frame) turned by `a` about
        // the goal.
        // With `swap`, the scene's start and goal are exchanged.
        let boxed = |start: [f64; 3], a: f64, swap: bool| {
            let turn = |x: f64, y: f64| {
                let (s, c) = a.sin_cos();
                [20.0 + c * (x - 20.0) - s * y, s * (x - 20.0) + c * y]
            };
            let part = |x: f64, y: f64, hx: f64, hy: f64| {
                let [cx, cy] = turn(x, y);
                format!(
                    r#"{{"cuboid": {{"center": [{cx}, {cy}], "half_extents": [{hx}, {hy}], "angle": {a}}}}}"#
                )
            };
            let parts = [
                part(21.5, 1.6, 3.1, 0.2),
                part(21.5, -1.6, 3.1, 0.2),
                part(24.4, 0.0, 0.2, 1.8),
                part(18.6, 1.2, 0.2, 0.4),
                part(18.6, -1.2, 0.2, 0.4),
            ];
            let [x, y] = turn(start[0], start[1]);
            let h = start[2] + a;
            let (s, g) = (format!("{x}, {y}, {h}"), format!("20, 0, {a}"));
            let (s, g) = if swap { (g, s) } else { (s, g) };
            Planner::new(
                Scene::from_json(&format!(
                    r#"{{"car": {{"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9}},
                        "start": [{s}, 0], "goal": [{g}, 0],
                        "bounds": {{"min": [-5, -10], "max": [30, 10]}},
                        "limits": {{"phi_max": 0.6, "theta_max": 1.2}},
                        "obstacles": [{}]}}"#,
                    parts.join(", ")
                ))
                .unwrap(),
            )
            .unwrap()
        };
        let ctx = super::super::manoeuvre::tests::ctx(Standstill::AtStops);
        let never = || false;
        let budget = 150;
        let slice = slice(budget);
        let expand_from = |p: &Planner, from_goal: bool| {
            let mut stats = PlanStats::default();
            let (path, tree) = p.lattice_tree(
                &ctx,
                &Objective::default(),
                budget,
                from_goal,
                &never,
                &mut stats,
            );
            assert!(path.is_none());
            (tree, stats.lattice_expansions)
        };
        let expand = |p: &Planner| expand_from(p, false);
        let near = |x: &VehicleState, a: f64| near_target(x, &[20.0, 0.0, a, 0.0].into());
        let (far, n) = expand(&boxed([0.0, 0.0, 0.0], 0.0, false));
        let first = far.iter().position(|e| near(&e.x, 0.0)).unwrap() + 1;
        assert!(first + slice + 1 < budget, "{first}");
        // It breaks off after the slice.
        assert_eq!((far.len(), n), (first + slice, first + slice));
        // From the goal (the scene's start and goal exchanged) the same.
        let (back, n) = expand_from(&boxed([0.0, 0.0, 0.0], 0.0, true), true);
        assert_eq!(back.len(), far.len());
        assert_eq!(n, first + slice);
        let (close, n) = expand(&boxed([14.5, 0.0, 0.0], 0.0, false));
        assert!(near(&close[0].x, 0.0));
        assert_eq!((close.len(), n), (budget, budget));
        // A turn in place (5 m from the target, the headings 1.8 rad
        // apart): its root is not near, its first try comes later, and it
        // keeps the whole budget.
        let (turn, n) = expand(&boxed([15.0, 0.0, -1.8], 0.65, false));
        let first = turn.iter().position(|e| near(&e.x, 0.65)).unwrap() + 1;
        assert!(first > 1 && first + slice + 1 < budget, "{first}");
        assert_eq!((turn.len(), n), (budget, budget));
    }

    /// The grid of the heuristic asks the clock for every row of cells an
    /// obstacle covers, and stops at the first "out of time": one obstacle
    /// covering most of a large world does not hold it up.
    #[test]
    fn the_distances_stop_at_the_time_limit() {
        let p = Planner::new(
            Scene::from_json(
                r#"{"car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
                    "start": [5, 5, 0, 0], "goal": [295, 5, 0, 0],
                    "bounds": {"min": [0, 0], "max": [300, 300]},
                    "limits": {"phi_max": 0.6, "theta_max": 1.2},
                    "obstacles": [{"cuboid": {"center": [150, 160], "half_extents": [140, 140], "angle": 0}}]}"#,
            )
            .unwrap(),
        )
        .unwrap();
        let calls = &std::cell::Cell::new(0usize);
        let counting = |limit: usize| {
            calls.set(0);
            move || {
                calls.set(calls.get() + 1);
                calls.get() > limit
            }
        };
        let all = Distances::new(p.world(), [295.0, 5.0], 0.9, &counting(usize::MAX));
        assert!(all.is_some());
        let total = calls.get();
        assert!(total > 100, "{total}");
        for limit in [0, 1, 50] {
            assert!(Distances::new(p.world(), [295.0, 5.0], 0.9, &counting(limit)).is_none());
            assert_eq!(calls.get(), limit + 1);
        }
    }
}
