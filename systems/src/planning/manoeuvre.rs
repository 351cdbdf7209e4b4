//! The driver's manoeuvre: a local path in one gear made of up to three
//! turns at fixed steering levels, joined by swings of the steering at a
//! bounded rate per metre, solved in closed form in the chained form.

use crate::state::max_abs;
use crate::{ControlSegment, Controls};

use super::lattice::{PHI_FILL, least, z2_of};
use super::local::{Local, chained};
use super::objective::{Objective, Side, Standstill, motions};
use super::planner::Planner;
use super::search::{Ctx, PlanStats};
use super::vehicle::{VehicleKind, VehicleState};

/// The rate of a rolling swing, relative to the bound.
const SWING_FILL: f64 = 0.75;
/// The farthest target of a manoeuvre (m): a local path, not a route.
const REACH: f64 = 15.0;
/// The swing's rate when the rate is not bounded (rad/m).
const FREE_RATE: f64 = 10.0;

/// The rate of a rolling swing (rad/m) under the bound `rate` on
/// `|dphi/ds|`: [`SWING_FILL`] of it, or of [`FREE_RATE`] without a bound.
fn swing_rate(rate: f64) -> f64 {
    SWING_FILL * if rate.is_finite() { rate } else { FREE_RATE }
}
/// The way out is tried when the tighter end's clearance is below this
/// (m), and the end is boxed in fore and aft ([`BOXED`]).
const TIGHT_END: f64 = 1.0;
/// The end is boxed in fore and aft when its footprint, moved this far
/// (m) along its heading either way, meets an obstacle: a slot between
/// two cars; not a bay or a pose facing a wall, open behind, which the
/// lattice leaves in one move.
const BOXED: f64 = 2.0;

/// The chained state after `dx` of travel along `x` (signed) while `z2`
/// moves linearly from `a` to `b` (`dz3/dz1 = z2`, `dz4/dz1 = z3`, exact).
fn advance(z: [f64; 4], dx: f64, a: f64, b: f64) -> [f64; 4] {
    [
        z[0] + dx,
        b,
        z[2] + 0.5 * (a + b) * dx,
        z[3] + z[2] * dx + (2.0 * a + b) * dx * dx / 6.0,
    ]
}

/// A piece of a manoeuvre: travel along `x` (unsigned; `0` for a turn of
/// the wheels at standstill) while `z2` goes from `a` to `b`.
#[derive(Clone, Copy)]
struct Piece {
    travel: f64,
    a: f64,
    b: f64,
}

/// The pieces of the manoeuvres from `za` to `zb` in gear `sigma` at the
/// hold levels `lv`: swing, hold, swing, hold, swing, hold, swing (the
/// `swings` given), the holds non-negative. `z1` and `z3` are linear in the holds: `h1 + h2
/// + h3 = d`, `l1 h1 + l2 h2 + l3 h3 = e`; with `h3 = t`, `h1` and `h2`
/// follow (`l1 != l2`), and `z4` is quadratic in `t`, solved exactly.
fn solve(
    za: [f64; 4],
    zb: [f64; 4],
    sigma: f64,
    lv: [f64; 3],
    swings: [Piece; 4],
) -> Vec<[Piece; 7]> {
    let [l1, l2, l3] = lv;
    let mut out = Vec::new();
    if l1 == l2 {
        return out;
    }
    let pieces = |h: [f64; 3]| {
        let hold = |t: f64, z2: f64| Piece {
            travel: t,
            a: z2,
            b: z2,
        };
        [
            swings[0],
            hold(h[0], l1),
            swings[1],
            hold(h[1], l2),
            swings[2],
            hold(h[2], l3),
            swings[3],
        ]
    };
    let end = |h: [f64; 3]| {
        pieces(h)
            .iter()
            .fold(za, |z, p| advance(z, sigma * p.travel, p.a, p.b))
    };
    let z0 = end([0.0; 3]);
    let d = (zb[0] - z0[0]) / sigma;
    let e = (zb[2] - z0[2]) / sigma;
    if d <= 0.0 {
        return out;
    }
    let holds = |t: f64| {
        let h1 = (e - l3 * t - l2 * (d - t)) / (l1 - l2);
        [h1, d - t - h1, t]
    };
    let f = |t: f64| end(holds(t))[3] - zb[3];
    let (f0, f1, f2) = (f(0.0), f(0.5 * d), f(d));
    // f(t) = c0 + c1 t + c2 t^2 through the three values.
    let c2 = 2.0 * (f2 - 2.0 * f1 + f0) / (d * d);
    let c1 = (f2 - f0) / d - c2 * d;
    let c0 = f0;
    // Holds down to -tol are taken as 0: the ends move by a few `tol`,
    // well within the 1e-9 of the exactness check (`d <= REACH`).
    let tol = 1e-11 * d.max(1.0);
    let mut roots = Vec::new();
    if c2.abs() <= 1e-12 * (c1.abs() * d + c0.abs()) {
        if c1 != 0.0 {
            roots.push(-c0 / c1);
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc >= 0.0 {
            let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
            roots.push(q / c2);
            // A double root once.
            if q != 0.0 && (c0 / q - q / c2).abs() > tol {
                roots.push(c0 / q);
            }
        }
    }
    for t in roots {
        let h = holds(t);
        if h.iter().all(|&x| x.is_finite() && x >= -tol) {
            out.push(pieces(h.map(|x| x.max(0.0))));
        }
    }
    out
}

impl Planner {
    /// A certified local path from `a` to `b` in one gear, as a driver
    /// steers (see [`Planner`], the final connection): the steering swings
    /// to a level, holds it, swings to a second, holds it, swings to a
    /// third, holds it and swings to `b`'s steering angle. The levels are
    /// full lock either way or straight (`z2 = +-tan(0.97 phi_max) (1 +
    /// z3^2)^(3/2) / l` or `0`, `z3` the smallest `|tan theta|` of the
    /// hold: within the limit over the hold); a swing moves `z2` at a
    /// constant rate per metre along `x` (at 75 % of the rate bound at the
    /// swing's smallest heading), or at standstill where the rule allows it
    /// (a gear change before or after, an end of the path). With `z2`
    /// piecewise linear in `z1` the chained form integrates in closed form
    /// (`z3` and `z4` are its first and second integrals), so the three
    /// hold lengths solve `z1`, `z3` (linear) and `z4` (quadratic) exactly;
    /// the levels are a fixed point of the holds' headings (up to four
    /// rounds), and a solution with non-negative holds whose headings keep
    /// the levels within the limit, that ends within `1e-9` of `b` and
    /// keeps the standstill rule is certified (collision, limits,
    /// `|dphi/ds|`); the first that passes is returned. Targets farther
    /// than [`REACH`] are not tried.
    pub(super) fn manoeuvre(
        &self,
        a: &VehicleState,
        b: &VehicleState,
        before: Side,
        after: Side,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        self.manoeuvre_from(&self.z(a), b, before, after, ctx, stats)
    }

    /// [`Planner::manoeuvre`] from the chained state `z` (a stop reached
    /// by driving, certified from where it was driven to).
    fn manoeuvre_from(
        &self,
        z: &VehicleState,
        b: &VehicleState,
        before: Side,
        after: Side,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        // The closed form is the car's chained form (four coordinates).
        if self.vehicle.kind() != VehicleKind::Car {
            return None;
        }
        let l = self.vehicle.scale();
        let a = self.physical(z);
        let car = |z: VehicleState| -> [f64; 4] { [z[0], z[1], z[2], z[3]] };
        let (za, zb) = (car(*z), car(self.z(b)));
        let dx = zb[0] - za[0];
        if dx.abs() < 1e-9 || (b[0] - a[0]).hypot(b[1] - a[1]) > REACH {
            return None;
        }
        let sigma = dx.signum();
        let gear = sigma as i8;
        let stop = |s: Side| match s {
            Side::End => true,
            Side::Gear(g) => g != gear,
            Side::Unknown => false,
        };
        let turn = |s: Side| match ctx.standstill {
            Standstill::Anywhere => true,
            Standstill::AtStops => stop(s),
            Standstill::Never => false,
        };
        let (turn_first, turn_last) = (turn(before), turn(after));
        let lock = (PHI_FILL * self.scene.limits.phi_max).tan();
        // z2 per metre along x of a rolling swing: |dphi/ds| is about
        // l |dz2/dz1| at small headings.
        let rate = swing_rate(ctx.rate);
        // |dphi/ds| is about l |dz2/dz1| / (1 + z3^2)^2 (certified
        // exactly afterwards): the swing's rate at the smallest |z3| `m`.
        let swing = |from: f64, to: f64, standstill: bool, m: f64| Piece {
            travel: if standstill {
                0.0
            } else {
                (to - from).abs() * l / (rate * (1.0 + m * m).powi(2))
            },
            a: from,
            b: to,
        };
        let signs = [1.0, 0.0, -1.0];
        for s1 in signs {
            for s2 in signs {
                for s3 in signs {
                    if s1 == s2 || s2 == s3 {
                        continue;
                    }
                    if ctx.out_of_time() {
                        return None;
                    }
                    // The levels keep |phi| within the limit at the smallest
                    // |theta| of each hold (`tan phi = l z2 / (1 +
                    // z3^2)^(3/2)`): a fixed point from the ends' headings.
                    // The smallest |z3| of the holds and of the swings
                    // (from the signed z3 at their ends).
                    let mut m = [least(za[2], zb[2]); 3];
                    let mut sw = [least(za[2], zb[2]); 4];
                    for _ in 0..4 {
                        let lv = [s1, s2, s3]
                            .iter()
                            .zip(&m)
                            .map(|(s, t)| s * z2_of(lock, *t, l))
                            .collect::<Vec<_>>();
                        let swings = [
                            swing(za[1], lv[0], turn_first, sw[0]),
                            swing(lv[0], lv[1], false, sw[1]),
                            swing(lv[1], lv[2], false, sw[2]),
                            swing(lv[2], zb[1], turn_last, sw[3]),
                        ];
                        let sols = solve(za, zb, sigma, [lv[0], lv[1], lv[2]], swings);
                        let mut next = None;
                        for pieces in sols {
                            // The headings at the ends of the holds and swings.
                            let mut z = za;
                            let (mut mins, mut smins) = ([0.0; 3], [0.0; 4]);
                            for (k, p) in pieces.iter().enumerate() {
                                let z1 = advance(z, sigma * p.travel, p.a, p.b);
                                let t = least(z[2], z1[2]);
                                if k % 2 == 1 {
                                    mins[k / 2] = t;
                                } else {
                                    smins[k / 2] = t;
                                }
                                z = z1;
                            }
                            let kept = |got: &[f64], assumed: &[f64]| {
                                got.iter().zip(assumed).all(|(a, b)| *a >= b - 1e-12)
                            };
                            if !(kept(&mins, &m) && kept(&smins, &sw)) {
                                next.get_or_insert((mins, smins));
                                continue;
                            }
                            if let Some(c) = self.certified_manoeuvre(
                                &pieces, sigma, za, zb, before, after, ctx, stats,
                            ) {
                                return Some(c);
                            }
                        }
                        match next {
                            Some((n, s)) => (m, sw) = (n, s),
                            None => break,
                        }
                    }
                }
            }
        }
        None
    }

    /// The controls of `pieces` when they end at `zb` (within `1e-9`,
    /// relative in the chained coordinates and absolute in the physical
    /// ones) and are certified.
    #[allow(clippy::too_many_arguments)]
    fn certified_manoeuvre(
        &self,
        pieces: &[Piece],
        sigma: f64,
        za: [f64; 4],
        zb: [f64; 4],
        before: Side,
        after: Side,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        let c = self.manoeuvre_controls(pieces, sigma)?;
        let loc = Local::new(za.into(), &c).ok()?;
        // Within 1e-9 of `zb` relative in the chained coordinates, and
        // absolute in the physical ones.
        let goal = self.physical(&zb.into());
        let exact = loc.end().is_some_and(|z| {
            let x = self.physical(&z);
            z.iter()
                .zip(&zb)
                .all(|(p, q)| (p - q).abs() <= 1e-9 * (1.0 + q.abs()))
                && x.iter().zip(&goal).all(|(p, q)| (p - q).abs() <= 1e-9)
        });
        if !exact || !ctx.standstill.allows(&motions(&c), before, after) || ctx.out_of_time() {
            return None;
        }
        stats.local_paths += 1;
        let ck = self.certify(&loc, ctx.margin, f64::INFINITY, ctx.rate);
        stats.clearance_queries += ck.queries;
        ck.complete.then_some(c)
    }

    /// The chained controls of the pieces at unit speed along `x` (`b1 =
    /// sigma`; a piece without travel turns the wheels at standstill).
    fn manoeuvre_controls(&self, pieces: &[Piece], sigma: f64) -> Option<Controls> {
        let mut segs = Vec::new();
        for p in pieces {
            if p.travel > 1e-12 {
                segs.push(ControlSegment::constant(
                    p.travel,
                    &[sigma, (p.b - p.a) / p.travel],
                ));
            } else if p.travel == 0.0 && p.b != p.a {
                segs.push(ControlSegment::constant(1.0, &[0.0, p.b - p.a]));
            }
        }
        chained(segs).ok()
    }
}

/// The most moves of a way out.
const MOVES: usize = 10;
/// The longest move (m along `x`), and the shortest kept.
const MOVE_REACH: f64 = 6.0;
const MOVE_MIN: f64 = 0.02;
/// Where a move may stop: these fractions of its travel until blocked.
const STOPS: [f64; 2] = [0.5, 1.0];
/// The holds at full lock before a swing while moving (m along `x`).
const HOLDS: [f64; 2] = [0.0, 0.3];
/// The beam keeps [`PER_BIN`] poses per this width of `x` (m).
const BIN: f64 = 0.05;
/// The most poses of the beam (those turned farthest).
const BEAM: usize = 24;
/// The poses of the beam kept for those that have left the box, where
/// there are.
const UNBOXED: usize = 1;
/// The poses the beam keeps per bin.
const PER_BIN: usize = 2;
/// The connections to the other end tried after each move: from this
/// many poses of the beam, those turned farthest.
const TRIES: usize = 2;
/// The driver's exits tried after each move: from this many poses of the
/// beam, those turned farthest, up to the first that succeeds.
const EXIT_TRIES: usize = 12;
/// Moves searched beyond the first that reaches the other end.
const EXTRA: usize = 1;

/// The travel along `x` of a piece of a followed steering profile (m).
const PIECE: f64 = 0.1;
/// The pieces of each phase of the exit.
const EXIT_PIECES: usize = 6;
/// The starts of Newton's method for the exit's holds (m along `x`), and
/// its most steps.
const EXIT_STARTS: [f64; 2] = [0.5, 2.0];
const EXIT_NEWTON: usize = 12;

/// A phase of a steering profile: `len` along `x` while `phi` goes
/// linearly from `from` to `to`, followed in `pieces` pieces.
#[derive(Clone, Copy)]
struct Phase {
    len: f64,
    from: f64,
    to: f64,
    pieces: usize,
}

/// The phases `(len, from, to)` of a steering profile, each followed in
/// `pieces` pieces (`None`: one per [`PIECE`] of its length), cut at
/// `reach` along `x` (a phase cut part way ends at the angle it has
/// there; the phases after it are dropped).
fn profile(parts: &[(f64, f64, f64)], pieces: Option<usize>, reach: f64) -> Vec<Phase> {
    let mut left = reach;
    let mut out = Vec::new();
    for &(len, from, to) in parts {
        if left <= 0.0 {
            break;
        }
        let (len, to) = if len > left {
            (left, from + (to - from) * (left / len))
        } else {
            (len, to)
        };
        left -= len;
        out.push(Phase {
            len,
            from,
            to,
            pieces: pieces.unwrap_or((len / PIECE).ceil() as usize),
        });
    }
    out
}

/// Where a move blocked at `(seg, s)` after `travel` along `x` stops at
/// the fraction `f` of it: the blocked point itself (the point the
/// certification checked) for `f >= 1`, else the point at `f travel`
/// along `x` (the moving pieces are driven at unit speed along `x`):
/// segment and local time.
fn stop_at(loc: &Local, (seg, s, travel): (usize, f64, f64), f: f64) -> (usize, f64) {
    if f >= 1.0 {
        return (seg, s);
    }
    let mut left = f * travel;
    for (k, g) in loc.segs.iter().enumerate().take(seg + 1) {
        let moving = g.b[0].coefficient_norm() > 0.0;
        let len = if k == seg { s } else { g.dur };
        if !moving {
            continue;
        }
        if left <= len {
            return (k, left);
        }
        left -= len;
    }
    (seg, s)
}

/// A pose of the way out's beam: the waypoints and legs from the root.
#[derive(Clone)]
struct Stop {
    way: Vec<VehicleState>,
    legs: Vec<Controls>,
    z: VehicleState,
    /// Still boxed in fore and aft ([`Planner::boxed_fore_and_aft`]).
    boxed: bool,
}

/// The way out's beam being ranked: per bin of `x` the [`PER_BIN`]
/// distinct poses first by the beam's order, still boxed in fore and aft
/// before the others (out of the tight place a move turns on to the
/// heading's limit), then those whose heading has turned farthest
/// towards `side`.
struct Bins {
    side: f64,
    bins: std::collections::BTreeMap<i64, Vec<Stop>>,
}

impl Bins {
    fn new(side: f64) -> Bins {
        Bins {
            side,
            bins: Default::default(),
        }
    }

    /// The beam's order: boxed first, then turned farthest.
    fn order(&self, a: &Stop, b: &Stop) -> std::cmp::Ordering {
        let turned = |s: &Stop| self.side * s.z[2];
        b.boxed.cmp(&a.boxed).then(turned(b).total_cmp(&turned(a)))
    }

    /// Whether bin `bin` holds a pose at chained state `z` (to `1e-9`).
    fn holds(&self, bin: i64, z: &VehicleState) -> bool {
        self.bins.get(&bin).is_some_and(|v| {
            v.iter()
                .any(|b| b.z.iter().zip(z).all(|(p, q)| (p - q).abs() <= 1e-9))
        })
    }

    /// Adds `s` to bin `bin` unless it holds its pose; the bin keeps its
    /// [`PER_BIN`] first.
    fn insert(&mut self, bin: i64, s: Stop) {
        if self.holds(bin, &s.z) {
            return;
        }
        let mut v = self.bins.remove(&bin).unwrap_or_default();
        v.push(s);
        v.sort_by(|a, b| self.order(a, b));
        v.truncate(PER_BIN);
        self.bins.insert(bin, v);
    }

    /// The beam: the bins' poses in the beam's order, at most [`BEAM`],
    /// of which at least [`UNBOXED`] (where there are) have left the box:
    /// the boxed poses alone do not crowd out every pose that has left.
    fn into_beam(mut self) -> Vec<Stop> {
        let (mut boxed, mut out): (Vec<Stop>, Vec<Stop>) = std::mem::take(&mut self.bins)
            .into_values()
            .flatten()
            .partition(|s| s.boxed);
        boxed.sort_by(|a, b| self.order(a, b));
        out.sort_by(|a, b| self.order(a, b));
        let left = out.len().min(UNBOXED.max(BEAM.saturating_sub(boxed.len())));
        boxed.truncate(BEAM - left);
        out.truncate(BEAM - boxed.len());
        boxed.extend(out);
        boxed
    }
}

impl Planner {
    /// Whether the footprint at `x`, moved [`BOXED`] along its heading
    /// forwards and backwards, meets an obstacle or the bounds both ways
    /// (the clearance queries counted in `stats`).
    fn boxed_fore_and_aft(&self, x: &VehicleState, stats: &mut PlanStats) -> bool {
        [BOXED, -BOXED].into_iter().all(|d| {
            let mut y = *x;
            y[0] += d * x[2].cos();
            y[1] += d * x[2].sin();
            stats.clearance_queries += 1;
            self.clearance(&y, super::planner::CAP) <= 0.0 || self.intersects(&y)
        })
    }

    /// The driver's way out of a tight place (see [`Planner`]): when the
    /// tighter end has less than [`TIGHT_END`] of clearance and is boxed in fore
    /// and aft ([`BOXED`]), a search by
    /// number of moves from it ([`Planner::moves`]: the wheels turned at the
    /// stop to the full lock that turns the heading towards the other
    /// end's side, held, or swung while moving to straight or to the other
    /// lock, driven until blocked, at most [`MOVE_REACH`] along `x`,
    /// stopping there or half way: [`STOPS`]); the gear changes at every
    /// stop. After each move the beam keeps, per [`BIN`] of `x`, the
    /// [`PER_BIN`] distinct poses still boxed in fore and aft, then the
    /// others (a move out of the slot turns on to the heading's limit),
    /// whose heading has turned farthest towards that side, at most
    /// [`BEAM`] in all, in the same order, [`UNBOXED`] of them kept for
    /// the others where there are. From the [`EXIT_TRIES`] turned
    /// farthest the driver's exit ([`Planner::exit`]) is tried, up to the
    /// first that succeeds, and from the [`TRIES`] turned farthest the
    /// [`Planner::manoeuvre`] (or the ring) to the other end. The search
    /// goes [`EXTRA`] moves beyond the first that reaches it; one side (the
    /// other end's) and both first gears are searched, and the cheapest
    /// path by the objective is returned (waypoints and legs, from the
    /// start; a path found from the goal is reversed).
    pub(super) fn way_out(
        &self,
        ctx: &Ctx<'_>,
        objective: &Objective,
        from_goal: bool,
        stats: &mut PlanStats,
    ) -> Option<(Vec<VehicleState>, Vec<Controls>)> {
        if ctx.standstill == Standstill::Never
            || self.end_clearance >= TIGHT_END
            || self.vehicle.kind() != VehicleKind::Car
        {
            return None;
        }
        let sc = &self.scene;
        let (root, target) = if from_goal {
            (sc.goal, sc.start)
        } else {
            (sc.start, sc.goal)
        };
        if !self.boxed_fore_and_aft(&root, stats) {
            return None;
        }
        let ring = self.ring(&target, ctx, stats);
        let mut best: Option<(f64, Vec<VehicleState>, Vec<Controls>)> = None;
        // The heading turns towards the other end's side of the root.
        let (zr, zt) = (self.z(&root), self.z(&target));
        let side = ((zt[3] - zr[3]) * (zt[0] - zr[0])).signum();
        'attempts: for first in [1.0f64, -1.0] {
            let mut beam = vec![Stop {
                way: vec![root],
                legs: Vec::new(),
                z: self.z(&root),
                boxed: true,
            }];
            let mut reached = None;
            for k in 0..=MOVES {
                if reached.is_some_and(|r| k > r + EXTRA) {
                    break;
                }
                // The poses turned farthest first.
                beam.sort_by(|a, b| (side * b.z[2]).total_cmp(&(side * a.z[2])));
                let before = if k == 0 {
                    Side::End
                } else {
                    Side::Gear(if k % 2 == 1 { first } else { -first } as i8)
                };
                let sigma = if k % 2 == 0 { first } else { -first };
                let mut exited = false;
                for (i, st) in beam.iter().enumerate().take(EXIT_TRIES) {
                    if ctx.out_of_time() {
                        break 'attempts;
                    }
                    let e = if exited {
                        None
                    } else {
                        self.exit(&st.z, before, side, &target, ctx, stats)
                    };
                    exited |= e.is_some();
                    let e = e.or_else(|| {
                        (i < TRIES)
                            .then(|| {
                                self.manoeuvre_from(&st.z, &target, before, Side::End, ctx, stats)
                                    .or_else(|| {
                                        self.connect_ring_from(&st.z, before, &ring, ctx, stats)
                                    })
                            })
                            .flatten()
                    });
                    let Some(c) = e else {
                        continue;
                    };
                    reached.get_or_insert(k);
                    let mut all = st.legs.clone();
                    all.push(c);
                    let cost = self.cost_from(&root, &all, objective);
                    if best.as_ref().is_none_or(|b| cost < b.0) {
                        let mut w = st.way.clone();
                        w.push(target);
                        best = Some((cost, w, all));
                    }
                }
                if k == MOVES {
                    break;
                }
                let mut next = Bins::new(side);
                for st in &beam {
                    if ctx.out_of_time() {
                        break 'attempts;
                    }
                    for (z1, c) in self.moves(&st.z, side, sigma, ctx, stats) {
                        let x1 = self.physical(&z1);
                        let bin = (x1[0] / BIN).floor() as i64;
                        // A move blocked before its swing ends where the
                        // hold does: one pose.
                        if next.holds(bin, &z1) {
                            continue;
                        }
                        let mut s = st.clone();
                        s.way.push(x1);
                        s.legs.push(c);
                        s.z = z1;
                        s.boxed = self.boxed_fore_and_aft(&x1, stats);
                        next.insert(bin, s);
                    }
                }
                beam = next.into_beam();
                if beam.is_empty() {
                    break;
                }
            }
        }
        let (_, way, legs) = best?;
        super::lattice::from_start(way, legs, from_goal)
    }

    /// The pieces that follow the steering profile `phases` from chained
    /// state `z` in gear `sigma` (the wheels first turned at standstill to
    /// the first phase's angle): on each piece `z2` is linear in `z1`, its
    /// ends at `tan phi = l z2 / (1 + z3^2)^(3/2)` of the profile's angle
    /// and the ends' headings (a fixed point, `z3` the integral of `z2`),
    /// so that the car keeps the angle as the heading turns, where one
    /// level of `z2` would not. The pieces stop at the first whose end
    /// has `|tan theta|` beyond the limit (the certification cuts there).
    fn follow(&self, z: &VehicleState, sigma: f64, phases: &[Phase]) -> Vec<Piece> {
        let l = self.vehicle.scale();
        let mut out = Vec::new();
        let (mut z2, mut z3) = (z[1], z[2]);
        let Some(first) = phases.first() else {
            return out;
        };
        let start = z2_of(first.from.tan(), z3, l);
        out.push(Piece {
            travel: 0.0,
            a: z2,
            b: start,
        });
        z2 = start;
        for ph in phases {
            let n = ph.pieces.max(1);
            let h = ph.len / n as f64;
            if h <= 0.0 {
                continue;
            }
            for i in 1..=n {
                let f = i as f64 / n as f64;
                let tp = (ph.from + f * (ph.to - ph.from)).tan();
                let at = |t: f64| z2_of(tp, t, l);
                let mut z2b = at(z3);
                for _ in 0..3 {
                    z2b = at(z3 + sigma * h * 0.5 * (z2 + z2b));
                }
                out.push(Piece {
                    travel: h,
                    a: z2,
                    b: z2b,
                });
                z3 += sigma * h * 0.5 * (z2 + z2b);
                z2 = z2b;
                // Beyond the heading's limit the certification cuts the
                // path anyway; farther, z3 would reach infinity at pi/2.
                if z3.abs() > self.tan_theta {
                    return out;
                }
            }
        }
        out
    }

    /// The driver's exit from a stop at chained state `z` (arrived at in
    /// `before`) to `target` (its steering straight), in the gear towards
    /// it: the wheels turned at the stop to the full lock that turns the
    /// heading towards `side`, held for `a`, swung while moving (at the
    /// manoeuvre's rate) to the other lock, held for `b`, swung to
    /// straight and driven straight to the target (followed as the heading
    /// turns: [`Planner::follow`]). The end's heading and lateral place
    /// fix `a` and `b` (Newton's method from a few starts on the pieces'
    /// closed form), the straight the rest; the exit that ends within
    /// `1e-9` of the target, keeps the standstill rule and is certified is
    /// returned.
    fn exit(
        &self,
        z: &VehicleState,
        before: Side,
        side: f64,
        target: &VehicleState,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        if self.vehicle.kind() != VehicleKind::Car || target[3] != 0.0 {
            return None;
        }
        let zt = self.z(target);
        let sigma = (zt[0] - z[0]).signum();
        let lock = side * sigma * PHI_FILL * self.scene.limits.phi_max;
        let swing = lock.abs() / swing_rate(ctx.rate);
        // A swing longer than a manoeuvre's reach is no exit.
        if 2.0 * swing > REACH {
            return None;
        }
        let phases = |a: f64, b: f64| {
            profile(
                &[
                    (a, lock, lock),
                    (2.0 * swing, lock, -lock),
                    (b, -lock, -lock),
                    (swing, -lock, 0.0),
                ],
                Some(EXIT_PIECES),
                f64::INFINITY,
            )
        };
        let za: [f64; 4] = [z[0], z[1], z[2], z[3]];
        let end = |a: f64, b: f64| {
            self.follow(z, sigma, &phases(a, b))
                .iter()
                .fold(za, |w, p| advance(w, sigma * p.travel, p.a, p.b))
        };
        // The heading and the lateral place after the straight to zt[0].
        let miss = |a: f64, b: f64| {
            let e = end(a, b);
            [e[2] - zt[2], e[3] + e[2] * (zt[0] - e[0]) - zt[3]]
        };
        let mut tried: Vec<[f64; 2]> = Vec::new();
        for a0 in EXIT_STARTS {
            for b0 in EXIT_STARTS {
                if ctx.out_of_time() {
                    return None;
                }
                let (mut a, mut b) = (a0, b0);
                let mut m = miss(a, b);
                let mut diverged = false;
                for _ in 0..EXIT_NEWTON {
                    if max_abs(&m) < 1e-13 {
                        break;
                    }
                    let d = 1e-7;
                    let (ma, mb) = (miss(a + d, b), miss(a, b + d));
                    let j = [
                        [(ma[0] - m[0]) / d, (mb[0] - m[0]) / d],
                        [(ma[1] - m[1]) / d, (mb[1] - m[1]) / d],
                    ];
                    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                    if det.is_nan() || det.abs() <= 1e-300 {
                        break;
                    }
                    a -= (j[1][1] * m[0] - j[0][1] * m[1]) / det;
                    b -= (j[0][0] * m[1] - j[1][0] * m[0]) / det;
                    // a and b moved: the miss is stale, this start failed.
                    let size = max_abs(&[a, b]);
                    if size.is_nan() || size > REACH {
                        diverged = true;
                        break;
                    }
                    m = miss(a, b);
                }
                if diverged {
                    continue;
                }
                let e = end(a, b);
                let c = sigma * (zt[0] - e[0]);
                // NaN anywhere fails the test (`max_abs` propagates it).
                if !(max_abs(&m) < 1e-11 && a >= 0.0 && b >= 0.0 && c >= 0.0)
                    || tried
                        .iter()
                        .any(|t| (t[0] - a).abs() + (t[1] - b).abs() < 1e-6)
                {
                    continue;
                }
                tried.push([a, b]);
                let mut pieces = self.follow(z, sigma, &phases(a, b));
                pieces.push(Piece {
                    travel: c,
                    a: 0.0,
                    b: 0.0,
                });
                if let Some(c) = self.certified_manoeuvre(
                    &pieces,
                    sigma,
                    za,
                    [zt[0], zt[1], zt[2], zt[3]],
                    before,
                    Side::End,
                    ctx,
                    stats,
                ) {
                    return Some(c);
                }
            }
        }
        None
    }

    /// The moves of the way out from a stop at chained state `z` in gear
    /// `sigma`: the wheels turned at the stop to the full lock that turns
    /// the heading towards `side`, held, or held for one of [`HOLDS`] and
    /// swung while moving (at the manoeuvre's rate) to straight or to the
    /// other lock and held (followed as the heading turns:
    /// [`Planner::follow`]), driven until blocked (at most [`MOVE_REACH`]
    /// along `x`, each profile cut there; blocked at the certified contact:
    /// [`Planner::until_contact`]); the ends at [`STOPS`] of the
    /// certified travel (at least [`MOVE_MIN`]) and the controls to them.
    /// Blocked means that the certification stopped: by the clearance, by
    /// a limit on `|phi|` or `|theta|`, or by the bound on `|dphi/ds|` (a
    /// swing too fast at a large heading ends the move there too).
    pub(super) fn moves(
        &self,
        z: &VehicleState,
        side: f64,
        sigma: f64,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Vec<(VehicleState, Controls)> {
        let lock = side * sigma * PHI_FILL * self.scene.limits.phi_max;
        let rate = swing_rate(ctx.rate);
        let mut profiles = vec![(f64::INFINITY, lock)];
        for h in HOLDS {
            profiles.push((h, 0.0));
            profiles.push((h, -lock));
        }
        let mut out = Vec::new();
        for (h, to) in profiles {
            if ctx.out_of_time() {
                break;
            }
            let swing = if h.is_finite() {
                (to - lock).abs() / rate
            } else {
                0.0
            };
            let phases = profile(
                &[(h, lock, lock), (swing, lock, to), (f64::INFINITY, to, to)],
                None,
                MOVE_REACH,
            );
            let Some(c) = self.manoeuvre_controls(&self.follow(z, sigma, &phases), sigma) else {
                continue;
            };
            let Ok(loc) = Local::new(*z, &c) else {
                continue;
            };
            stats.local_paths += 1;
            let mut ck = self.certify(&loc, ctx.margin, MOVE_REACH, ctx.rate);
            let (seg, s, travel) = self.until_contact(&loc, &mut ck, MOVE_REACH);
            stats.clearance_queries += ck.queries;
            if travel < MOVE_MIN {
                continue;
            }
            for f in STOPS {
                if f * travel < MOVE_MIN {
                    continue;
                }
                let cut = stop_at(&loc, (seg, s, travel), f);
                let Some(c) = loc.prefix(cut.0, cut.1) else {
                    continue;
                };
                if let Some(z1) = Local::new(*z, &c).ok().and_then(|l| l.end()) {
                    out.push((z1, c));
                }
            }
        }
        out
    }
}

/// The travels (m along `x`) of the ring's poses from the target.
const RING: [f64; 4] = [1.0, 2.0, 3.5, 5.0];

/// A pose one move from the target, and the certified move from it to
/// the target (its gear).
pub(super) struct RingPose {
    pub(super) x: VehicleState,
    pub(super) leg: Controls,
    pub(super) gear: i8,
}

impl Planner {
    /// The target's ring: the poses from which the car reaches `target` by
    /// one move with the steering held (`b2 = 0`), forwards or backwards,
    /// [`RING`] along `x`, each move certified.
    pub(super) fn ring(
        &self,
        target: &VehicleState,
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Vec<RingPose> {
        let zt = self.z(target);
        let mut out = Vec::new();
        for sigma in [1.0f64, -1.0] {
            for d in RING {
                // From the target backwards in time: the move's reverse.
                let Ok(back) = chained(vec![ControlSegment::constant(d, &[-sigma, 0.0])]) else {
                    continue;
                };
                let Some(zr) = Local::new(zt, &back).ok().and_then(|l| l.end()) else {
                    continue;
                };
                let Ok(leg) = chained(vec![ControlSegment::constant(d, &[sigma, 0.0])]) else {
                    continue;
                };
                let Ok(loc) = Local::new(zr, &leg) else {
                    continue;
                };
                if ctx.out_of_time() {
                    return out;
                }
                stats.local_paths += 1;
                let ck = self.certify(&loc, ctx.margin, f64::INFINITY, ctx.rate);
                stats.clearance_queries += ck.queries;
                if !ck.complete {
                    break;
                }
                out.push(RingPose {
                    x: self.physical(&zr),
                    leg,
                    gear: sigma as i8,
                });
            }
        }
        out
    }

    /// A certified local path from `x` (arrived at in `before`) to the
    /// ring's target: the [`Planner::manoeuvre`] to a pose of the ring,
    /// then its move, the two certified again as one from `x`.
    pub(super) fn connect_ring(
        &self,
        x: &VehicleState,
        before: Side,
        ring: &[RingPose],
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        self.connect_ring_from(&self.z(x), before, ring, ctx, stats)
    }

    /// [`Planner::connect_ring`] from the chained state `z`.
    fn connect_ring_from(
        &self,
        z: &VehicleState,
        before: Side,
        ring: &[RingPose],
        ctx: &Ctx<'_>,
        stats: &mut PlanStats,
    ) -> Option<Controls> {
        ring.iter().find_map(|r| {
            let c = self.manoeuvre_from(z, &r.x, before, Side::Gear(r.gear), ctx, stats)?;
            let joined = super::local::concat(&[c, r.leg.clone()]).ok()?;
            // The manoeuvre ends within 1e-9 of the ring pose, its move was
            // certified from the pose itself: the path as driven, from `x`.
            let loc = Local::new(*z, &joined).ok()?;
            if ctx.out_of_time() {
                return None;
            }
            stats.local_paths += 1;
            let ck = self.certify(&loc, ctx.margin, f64::INFINITY, ctx.rate);
            stats.clearance_queries += ck.queries;
            ck.complete.then_some(joined)
        })
    }
}

#[cfg(test)]
pub(super) mod tests {
    use proptest::prelude::*;

    use std::cell::Cell;

    use super::super::lattice::tests::free;
    use super::*;

    fn never() -> bool {
        false
    }

    /// A context with a 1 cm margin, `|dphi/ds| <= 2` and no time limit
    /// (shared with the search's tests).
    pub(in super::super) fn ctx(standstill: Standstill) -> Ctx<'static> {
        Ctx {
            margin: 0.01,
            rate: 2.0,
            standstill,
            clock: &never,
            hit: std::cell::Cell::new(false),
        }
    }

    /// A lane change of 3 m over 12 m is one manoeuvre (an S), the wheels
    /// turning only while moving between its ends.
    #[test]
    fn a_lane_change_is_one_manoeuvre() {
        let p = free();
        let mut stats = PlanStats::default();
        let (a, b): (VehicleState, VehicleState) =
            ([0.0, 0.0, 0.0, 0.0].into(), [12.0, 3.0, 0.0, 0.0].into());
        let c = p
            .manoeuvre(
                &a,
                &b,
                Side::Gear(1),
                Side::Gear(1),
                &ctx(Standstill::AtStops),
                &mut stats,
            )
            .expect("an S in free space");
        assert!(
            motions(&c)
                .iter()
                .all(|m| *m == super::super::objective::Motion::Move(1))
        );
        let loc = Local::new(p.z(&a), &c).unwrap();
        let end = p.physical(&loc.end().unwrap());
        assert!(
            end.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9),
            "{end:?}"
        );
        // Backwards is the same in reverse gear.
        let c = p
            .manoeuvre(
                &b,
                &a,
                Side::End,
                Side::End,
                &ctx(Standstill::AtStops),
                &mut stats,
            )
            .expect("backwards");
        assert!(motions(&c).contains(&super::super::objective::Motion::Move(-1)));
        // Sideways (no travel along x) is not a manoeuvre.
        assert!(
            p.manoeuvre(
                &a,
                &[0.0, 3.0, 0.0, 0.0].into(),
                Side::End,
                Side::End,
                &ctx(Standstill::AtStops),
                &mut stats
            )
            .is_none()
        );
    }

    /// A clock that says "out of time" after `limit` calls, and the calls.
    fn counting(calls: &Cell<usize>, limit: usize) -> impl Fn() -> bool + '_ {
        calls.set(0);
        move || {
            calls.set(calls.get() + 1);
            calls.get() > limit
        }
    }

    /// The plan's context in the parallel-parking slot, with `clock`.
    fn ctx_with<'a>(p: &Planner, clock: &'a dyn Fn() -> bool) -> Ctx<'a> {
        Ctx {
            margin: p.margin(&crate::PlanOptions::default()),
            rate: 0.999 * 2.0,
            clock,
            ..ctx(Standstill::AtStops)
        }
    }

    /// The way out of the parallel-parking slot, its manoeuvres and the
    /// greedy shortening ask the clock before every certification and stop
    /// at the first "out of time" (reported in `hit`).
    #[test]
    fn the_way_out_and_the_shortening_stop_at_the_time_limit() {
        let p = Planner::new(crate::Scene::parallel_parking()).unwrap();
        let from_goal = p.goal_is_tighter();
        let ob = Objective::default();
        let calls = Cell::new(0);
        let clock = counting(&calls, usize::MAX);
        let c = ctx_with(&p, &clock);
        let mut stats = PlanStats::default();
        let _ = p.way_out(&c, &ob, from_goal, &mut stats);
        assert!(!c.hit.get());
        let (all, total) = (stats.local_paths, calls.get());
        assert!(all > 10 && total >= all, "{all} {total}");
        for limit in [0, 1, all / 2] {
            let clock = counting(&calls, limit);
            let c = ctx_with(&p, &clock);
            let mut stats = PlanStats::default();
            let _ = p.way_out(&c, &ob, from_goal, &mut stats);
            assert!(
                c.hit.get() && stats.local_paths <= limit,
                "{limit}: {stats:?}"
            );
        }
        // The shortening of the lattice's path (split into more places).
        let expansions = crate::PlanOptions::default().lattice_expansions;
        let (way, legs) = p
            .lattice_tree(&c, &ob, expansions, from_goal, &never, &mut stats)
            .0
            .unwrap();
        let (w2, l2) = p.split(&way, &legs);
        let clock = counting(&calls, usize::MAX);
        let c = ctx_with(&p, &clock);
        let mut stats = PlanStats::default();
        let _ = p.shorten(w2.clone(), l2.clone(), &c, &mut stats);
        let all = stats.local_paths;
        assert!(all > 2 && !c.hit.get(), "{all}");
        for limit in [0, all / 2] {
            let clock = counting(&calls, limit);
            let c = ctx_with(&p, &clock);
            let mut stats = PlanStats::default();
            let (w3, l3) = p.shorten(w2.clone(), l2.clone(), &c, &mut stats);
            assert!(
                c.hit.get() && stats.local_paths <= limit + 1,
                "{limit}: {stats:?}"
            );
            // Still a path between the same ends.
            assert_eq!((w3[0], *w3.last().unwrap()), (w2[0], *w2.last().unwrap()));
            assert_eq!(w3.len(), l3.len() + 1);
        }
    }

    /// Every ring pose reaches the target by its move.
    #[test]
    fn the_ring_moves_end_at_the_target() {
        let p = free();
        let target: VehicleState = [3.0, 1.0, 0.3, 0.2].into();
        let ring = p.ring(
            &target,
            &ctx(Standstill::AtStops),
            &mut PlanStats::default(),
        );
        assert_eq!(ring.len(), 2 * RING.len());
        for r in &ring {
            let end = p.physical(&Local::new(p.z(&r.x), &r.leg).unwrap().end().unwrap());
            assert!(
                end.iter().zip(&target).all(|(x, y)| (x - y).abs() < 1e-9),
                "{end:?}"
            );
            assert_eq!(
                super::super::objective::gear(&motions(&r.leg), true),
                Some(r.gear)
            );
        }
    }

    /// A path through the ring is certified as driven: from its real
    /// start, with the plan's margin and rate, ending at the target.
    #[test]
    fn ring_connections_are_certified_from_their_start() {
        let p = free();
        let mut stats = PlanStats::default();
        let c = ctx(Standstill::AtStops);
        let target: VehicleState = [10.0, 0.0, 0.0, 0.0].into();
        let ring = p.ring(&target, &c, &mut stats);
        let mut joined = 0;
        for y in [-3.0, -1.5, 1.5, 3.0] {
            for x in [-6.0, -2.0, 18.0] {
                let a: VehicleState = [x, y, 0.1, 0.0].into();
                let Some(leg) = p.connect_ring(&a, Side::End, &ring, &c, &mut stats) else {
                    continue;
                };
                joined += 1;
                let loc = Local::new(p.z(&a), &leg).unwrap();
                let end = p.physical(&loc.end().unwrap());
                assert!(
                    end.iter().zip(&target).all(|(u, v)| (u - v).abs() < 1e-6),
                    "{end:?}"
                );
                assert!(p.certify(&loc, c.margin, f64::INFINITY, c.rate).complete);
            }
        }
        assert!(joined > 0);
    }

    /// Pose pairs far enough apart along `x` are joined: every lateral
    /// offset up to 2 m over 8 to 12 m with headings within 0.2 rad.
    #[test]
    fn far_apart_poses_are_joined() {
        let p = free();
        let mut stats = PlanStats::default();
        let (mut tried, mut found) = (0, 0);
        for x in [8.0, 10.0, 12.0] {
            for y in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                for t in [-0.2, 0.0, 0.2] {
                    tried += 1;
                    let c = p.manoeuvre(
                        &[0.0, 0.0, 0.0, 0.0].into(),
                        &[x, y, t, 0.0].into(),
                        Side::End,
                        Side::End,
                        &ctx(Standstill::AtStops),
                        &mut stats,
                    );
                    found += usize::from(c.is_some());
                }
            }
        }
        assert_eq!(found, tried);
    }

    /// The parallel-parking scene with a slot of `f` car lengths (the car
    /// in front moved; the goal and the start as in the scene).
    fn slot(f: f64) -> Planner {
        let front = 4.5 + 4.5 * f + 2.25;
        let text = crate::Scene::parallel_parking()
            .to_json()
            .to_string()
            .replace("[12.15,1.1]", &format!("[{front},1.1]"));
        assert!(text.contains(&format!("[{front},1.1]")), "{text}");
        Planner::new(crate::Scene::from_json(&text).unwrap()).unwrap()
    }

    /// The way out runs only where the tight end is boxed in fore and aft:
    /// the parallel slot's goal is, the bay's and the yard's (open behind)
    /// are not, and there the way out gives nothing (the lattice parks).
    #[test]
    fn the_way_out_is_for_ends_boxed_in_fore_and_aft() {
        let scene = |name: &str| {
            let path = format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(path).unwrap();
            Planner::new(crate::Scene::from_json(&text).unwrap()).unwrap()
        };
        let parallel = Planner::new(crate::Scene::parallel_parking()).unwrap();
        assert!(parallel.boxed_fore_and_aft(&parallel.scene().goal, &mut PlanStats::default()));
        for name in ["bay-parking.json", "yard.json"] {
            let p = scene(name);
            assert!(p.end_clearance < TIGHT_END, "{name}: a tight end");
            assert!(
                !p.boxed_fore_and_aft(&p.scene().goal, &mut PlanStats::default()),
                "{name}"
            );
            assert!(way_out_of(&p).is_none(), "{name}");
        }
    }

    /// The way out of `p`'s tighter end with the plan's context: its
    /// waypoints and legs from the start, and the path's gear changes.
    fn way_out_of(p: &Planner) -> Option<(Vec<VehicleState>, Vec<Controls>, usize)> {
        let c = ctx_with(p, &never);
        let (way, legs) = p.way_out(
            &c,
            &Objective::default(),
            p.goal_is_tighter(),
            &mut PlanStats::default(),
        )?;
        let all = super::super::local::concat(&legs).ok()?;
        let loc = Local::new(p.z(&way[0]), &all).ok()?;
        let cusps = p.quality(&loc, &all, &Objective::default()).cusps;
        Some((way, legs, cusps))
    }

    /// Every move of the way out of the parallel slot keeps the rules:
    /// certified (collision, limits) with `|dphi/ds|` within the bound,
    /// the wheels turning at standstill only at a stop (a gear change, the
    /// start, the goal), each leg ending exactly at the next waypoint; the
    /// slot is left in at most five gear changes, the path under 9 m, from
    /// the start to the goal, with a swing while moving and an exit.
    #[test]
    fn the_way_out_keeps_the_rules() {
        let p = Planner::new(crate::Scene::parallel_parking()).unwrap();
        let c = ctx_with(&p, &never);
        let (way, legs, cusps) = way_out_of(&p).expect("a way out");
        assert!(cusps <= 5, "{cusps}");
        assert_eq!(way.len(), legs.len() + 1);
        let mut length = 0.0;
        for (k, leg) in legs.iter().enumerate() {
            let loc = Local::new(p.z(&way[k]), leg).unwrap();
            let ck = p.certify(&loc, c.margin, f64::INFINITY, c.rate);
            assert!(ck.complete && ck.max_rate <= 2.0, "leg {k}: {ck:?}");
            let end = p.physical(&loc.end().unwrap());
            assert!(
                end.iter()
                    .zip(&way[k + 1])
                    .all(|(a, b)| (a - b).abs() < 1e-9),
                "leg {k}: {end:?} {:?}",
                way[k + 1]
            );
            length += p.quality(&loc, leg, &Objective::default()).length;
        }
        let all = super::super::local::concat(&legs).unwrap();
        assert!(Standstill::AtStops.allows(&motions(&all), Side::End, Side::End));
        assert!(length < 9.0, "{length}");
        // The ends are the scene's.
        assert_eq!(
            (way[0], *way.last().unwrap()),
            (p.scene.start, p.scene.goal)
        );
        // The steering angle at the ends of each moving segment of a leg.
        let angles = |k: usize| -> Vec<(f64, f64)> {
            let loc = Local::new(p.z(&way[k]), &legs[k]).unwrap();
            (loc.segs.iter().enumerate())
                .filter(|(_, g)| g.b[0].coefficient_norm() > 0.0)
                .map(|(i, g)| {
                    let at = |s: f64| p.physical(&loc.at(i, s))[3];
                    (at(0.0), at(g.dur))
                })
                .collect()
        };
        // Some leg swings the steering while moving.
        assert!((0..legs.len()).any(|k| angles(k).iter().any(|(a, b)| (a - b).abs() > 0.05)));
        // The leg at the search's target (the path is found from the
        // tighter end) is an exit: full lock both ways, then straight.
        let lock = PHI_FILL * p.scene.limits.phi_max - 1e-3;
        let (k, last) = if p.goal_is_tighter() {
            (0, 0)
        } else {
            (legs.len() - 1, usize::MAX)
        };
        let e = angles(k);
        let ends = || e.iter().flat_map(|a| [a.0, a.1]);
        assert!(
            ends().any(|a| a >= lock) && ends().any(|a| a <= -lock),
            "{e:?}"
        );
        let straight = e[last.min(e.len() - 1)];
        assert!(straight.0.abs() < 1e-9 && straight.1.abs() < 1e-9, "{e:?}");
    }

    /// The hold at full lock from a straight heading is followed until
    /// the heading's limit (finite controls, where `z3` would pass
    /// infinity at `pi/2` within [`MOVE_REACH`]) and certified over more
    /// than [`MOVE_MIN`].
    #[test]
    fn a_hold_at_full_lock_is_followed_and_certified() {
        let p = free();
        let lock = PHI_FILL * p.scene.limits.phi_max;
        let z = p.z(&[0.0; 4].into());
        let hold = [Phase {
            len: MOVE_REACH,
            from: lock,
            to: lock,
            pieces: (MOVE_REACH / PIECE).ceil() as usize,
        }];
        let c = p
            .manoeuvre_controls(&p.follow(&z, 1.0, &hold), 1.0)
            .expect("finite controls");
        let loc = Local::new(z, &c).unwrap();
        let ck = p.certify(&loc, 0.01, MOVE_REACH, 2.0);
        let travel = ck.until_blocked(MOVE_REACH).2;
        assert!((MOVE_MIN..MOVE_REACH).contains(&travel), "{travel}");
    }

    /// A move at full lock blocked by a wall stops, at its full stop, at
    /// the very point the certification checked (clearance at least the
    /// margin there), and its half stop half way along `x`.
    #[test]
    fn a_blocked_move_stops_where_its_contact_was_checked() {
        let p = Planner::new(super::super::certify::tests::scene(
            r#"{"cuboid": {"center": [5.5, 0.0], "half_extents": [0.5, 5.0], "angle": 0.0}}"#,
        ))
        .unwrap();
        let lock = PHI_FILL * p.scene.limits.phi_max;
        let z = p.z(&[0.0; 4].into());
        let hold = profile(&[(f64::INFINITY, lock, lock)], None, MOVE_REACH);
        let c = p
            .manoeuvre_controls(&p.follow(&z, 1.0, &hold), 1.0)
            .unwrap();
        let loc = Local::new(z, &c).unwrap();
        let margin = 0.01;
        let mut ck = p.certify(&loc, margin, MOVE_REACH, 2.0);
        assert!(!ck.complete && loc.segs.len() > 1, "{ck:?}");
        let blocked = p.until_contact(&loc, &mut ck, MOVE_REACH);
        let (seg, s) = stop_at(&loc, blocked, 1.0);
        assert_eq!((seg, s), (blocked.0, blocked.1));
        let end = Local::new(z, &loc.prefix(seg, s).unwrap())
            .unwrap()
            .end()
            .unwrap();
        let clear = p.clearance(&p.physical(&end), super::super::planner::CAP);
        assert!(clear >= margin, "{clear}");
        assert!(clear < 2.0 * margin, "cut at the contact: {clear}");
        let (k, h) = stop_at(&loc, blocked, 0.5);
        let half = Local::new(z, &loc.prefix(k, h).unwrap()).unwrap();
        let along: f64 = half
            .segs
            .iter()
            .filter(|g| g.b[0].coefficient_norm() > 0.0)
            .map(|g| g.dur)
            .sum();
        assert!(
            (along - 0.5 * blocked.2).abs() < 1e-9,
            "{along} {blocked:?}"
        );
    }

    /// The beam keeps per bin the distinct poses, at most [`PER_BIN`],
    /// the boxed ones first, then those turned farthest towards the side;
    /// across the bins the same order, at most [`BEAM`].
    #[test]
    fn the_beam_keeps_distinct_poses_boxed_first_then_turned_farthest() {
        let stop = |theta: f64, boxed: bool| Stop {
            way: Vec::new(),
            legs: Vec::new(),
            z: [0.0, 0.0, theta, 0.0].into(),
            boxed,
        };
        let mut bins = Bins::new(-1.0);
        bins.insert(0, stop(-0.1, false));
        // The same pose again (within 1e-9): kept once.
        bins.insert(0, stop(-0.1 + 1e-12, true));
        assert!(bins.holds(0, &stop(-0.1, false).z) && !bins.holds(1, &stop(-0.1, false).z));
        bins.insert(0, stop(-0.3, false));
        bins.insert(0, stop(0.2, true));
        let kept: Vec<_> = bins.bins[&0].iter().map(|s| (s.z[2], s.boxed)).collect();
        assert_eq!(kept, [(0.2, true), (-0.3, false)]);
        bins.insert(1, stop(-0.5, false));
        bins.insert(2, stop(0.4, true));
        let beam: Vec<_> = bins.into_beam().iter().map(|s| (s.z[2], s.boxed)).collect();
        assert_eq!(
            beam,
            [(0.2, true), (0.4, true), (-0.5, false), (-0.3, false)]
        );
        let mut many = Bins::new(1.0);
        for k in 0..2 * BEAM {
            many.insert(k as i64, stop(k as f64 * 1e-3, false));
        }
        let beam = many.into_beam();
        assert_eq!(beam.len(), BEAM);
        assert_eq!(beam[0].z[2], (2 * BEAM - 1) as f64 * 1e-3);
        // Boxed poses that would fill the beam leave room for [`UNBOXED`]
        // that have left, the best of them, last.
        let mut crowded = Bins::new(1.0);
        for k in 0..2 * BEAM {
            crowded.insert(k as i64, stop(k as f64 * 1e-3, true));
        }
        crowded.insert(-1, stop(-0.2, false));
        crowded.insert(-2, stop(-0.1, false));
        let beam = crowded.into_beam();
        assert_eq!(beam.len(), BEAM);
        let left: Vec<_> = beam.iter().filter(|s| !s.boxed).map(|s| s.z[2]).collect();
        assert_eq!(left.len(), UNBOXED);
        assert_eq!(left[0], -0.1);
        assert!(beam[..BEAM - UNBOXED].iter().all(|s| s.boxed));
    }

    /// Under a tiny bound on the steering rate (each swing longer than a
    /// move or an exit) the moves and the exit are bounded and return.
    #[test]
    fn a_tiny_steering_rate_gives_bounded_moves_and_no_exit() {
        let p = free();
        let c = Ctx {
            rate: 1e-9,
            ..ctx(Standstill::AtStops)
        };
        let z = p.z(&[0.0; 4].into());
        let mut stats = PlanStats::default();
        for (_, m) in p.moves(&z, 1.0, 1.0, &c, &mut stats) {
            // The moving segments at unit speed along x, a turn of the
            // wheels at standstill of unit duration.
            let travel: f64 = Local::new(z, &m).unwrap().segs.iter().map(|g| g.dur).sum();
            assert!(travel <= MOVE_REACH + 1.0, "{travel}");
        }
        let b: VehicleState = [8.0, 3.0, 0.0, 0.0].into();
        assert!(p.exit(&z, Side::End, 1.0, &b, &c, &mut stats).is_none());
    }

    /// The driver's exit ends exactly at its target, in one gear, the
    /// wheels turning at standstill only at its start (a stop).
    #[test]
    fn the_exit_is_exact_and_turns_the_wheels_only_at_its_stop() {
        let p = free();
        let c = ctx(Standstill::AtStops);
        let a: VehicleState = [0.0, 0.0, 0.3, -0.5].into();
        let b: VehicleState = [8.0, 3.0, 0.0, 0.0].into();
        let e = p
            .exit(
                &p.z(&a),
                Side::Gear(-1),
                1.0,
                &b,
                &c,
                &mut PlanStats::default(),
            )
            .expect("an exit in free space");
        let loc = Local::new(p.z(&a), &e).unwrap();
        let end = p.physical(&loc.end().unwrap());
        assert!(
            end.iter().zip(&b).all(|(u, v)| (u - v).abs() < 1e-9),
            "{end:?}"
        );
        assert!(Standstill::AtStops.allows(&motions(&e), Side::Gear(-1), Side::End));
        // Not from a stop in its own gear: the wheels would turn rolling.
        assert!(
            p.exit(
                &p.z(&a),
                Side::Gear(1),
                1.0,
                &b,
                &c,
                &mut PlanStats::default()
            )
            .is_none()
        );
    }

    /// The way out of slots of 1.2 to 1.5 car lengths needs the gear
    /// changes of the table (the way out alone): never more as the slot
    /// grows (at 1.334 the moves that leave the slot once crowded out the
    /// boxed poses, and no way out was found).
    #[test]
    fn longer_slots_need_fewer_gear_changes() {
        let slots = [1.2, 1.22, 1.32, 1.334, 1.5];
        let got: Vec<usize> = slots
            .iter()
            .map(|&f| {
                way_out_of(&slot(f))
                    .unwrap_or_else(|| panic!("a way out of a slot of {f} car lengths"))
                    .2
            })
            .collect();
        assert!(got.windows(2).all(|w| w[0] >= w[1]), "{slots:?}: {got:?}");
        assert!(got[0] <= 5, "{got:?}");
        assert_eq!(got[4], 1, "{got:?}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// A manoeuvre found between random poses ends exactly at the
        /// target, is certified with `|dphi/ds| <= 2 rad/m` and the limits,
        /// moves in one gear and turns the wheels at standstill only where
        /// the rule allows it.
        #[test]
        fn manoeuvres_are_exact_certified_and_keep_the_rules(
            x in -12.0f64..12.0,
            y in -4.0f64..4.0,
            ta in -0.5f64..0.5,
            tb in -0.5f64..0.5,
            pa in -0.5f64..0.5,
            pb in -0.5f64..0.5,
            before in 0usize..3,
            rule in 0usize..3,
        ) {
            let p = free();
            let before = [Side::End, Side::Gear(1), Side::Gear(-1)][before];
            let rule = [Standstill::Anywhere, Standstill::AtStops, Standstill::Never][rule];
            let (a, b): (VehicleState, VehicleState) = ([0.0, 0.0, ta, pa].into(), [x, y, tb, pb].into());
            let mut stats = PlanStats::default();
            if let Some(c) = p.manoeuvre(&a, &b, before, Side::Gear(1), &ctx(rule), &mut stats) {
                let loc = Local::new(p.z(&a), &c).unwrap();
                let end = p.physical(&loc.end().unwrap());
                prop_assert!(end.iter().zip(&b).all(|(u, v)| (u - v).abs() < 1e-8), "{end:?}");
                let ck = p.certify(&loc, 0.01, f64::INFINITY, 2.0);
                prop_assert!(ck.complete && ck.max_rate <= 2.0);
                let m = motions(&c);
                prop_assert!(rule.allows(&m, before, Side::Gear(1)));
                let gears: Vec<_> = m.iter().filter_map(|g| match g {
                    super::super::objective::Motion::Move(g) => Some(*g),
                    _ => None,
                }).collect();
                prop_assert!(gears.windows(2).all(|w| w[0] == w[1]));
            }
        }

        /// Between the ends' stops (the wheels may turn at both), a pose 8
        /// to 12 m ahead or behind, within 2 m sideways and 0.2 rad of
        /// heading, is always joined: the law above is not vacuous there.
        #[test]
        fn manoeuvres_between_stops_are_found(
            x in 8.0f64..12.0,
            back in proptest::bool::ANY,
            y in -2.0f64..2.0,
            ta in -0.2f64..0.2,
            tb in -0.2f64..0.2,
            pa in -0.5f64..0.5,
            pb in -0.5f64..0.5,
            rule in 0usize..2,
        ) {
            let p = free();
            let rule = [Standstill::Anywhere, Standstill::AtStops][rule];
            let x = if back { -x } else { x };
            let (a, b): (VehicleState, VehicleState) = ([0.0, 0.0, ta, pa].into(), [x, y, tb, pb].into());
            let mut stats = PlanStats::default();
            let c = p.manoeuvre(&a, &b, Side::End, Side::End, &ctx(rule), &mut stats);
            prop_assert!(c.is_some(), "{stats:?}");
            let loc = Local::new(p.z(&a), &c.unwrap()).unwrap();
            let end = p.physical(&loc.end().unwrap());
            prop_assert!(end.iter().zip(&b).all(|(u, v)| (u - v).abs() < 1e-8), "{end:?}");
            prop_assert!(p.certify(&loc, 0.01, f64::INFINITY, 2.0).complete);
        }
    }
}
