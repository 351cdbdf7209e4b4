//! Certification of a local path: a rigorous collision and limit bound
//! along the whole exact trajectory, not only at sampled points.
//!
//! For every vehicle the bound of the motion of a body's points is
//! [`Vehicle`](crate::Vehicle)'s (the car and the unicycle: the one below,
//! `R` from the reference point; the trailer: the largest of the trailer's
//! and the tractor's bounds), against the smallest clearance of the bodies;
//! the unicycle has no steering angle, hence no limit or rate on one. The
//! car's, in detail:
//!
//! The exact trajectory is walked in steps. At a point with clearance `c`
//! (distance from the footprint to the obstacles and to the boundary,
//! [`crate::World::clearance`]) the step `h` is accepted only if a bound on
//! how far *any* point of the footprint can move during the step,
//! `sup|dx| + sup|dy| + R sup|dtheta|` with `R` the distance from the rear
//! axle to the farthest footprint corner ([`crate::Footprint::reach`]), is
//! below `c - margin / 2`. The suprema over the step come from the Taylor
//! coefficients of the polynomial trajectory at the point
//! ([`UPoly::variation_bound`]: `sup_[0,h] |p(s0 + s) - p(s0)| <= sum_k
//! |p_k| h^k`, and `|d atan| <= |d tan|`), so the footprint never comes
//! closer than `margin / 2` between the points and at least `margin` at
//! them. The limits `|theta| <= theta_max`, `|phi| <= phi_max` are
//! certified on every step the same way, by interval bounds on `tan theta
//! = z3` and `tan phi = l z2 / (1 + z3^2)^(3/2)` ([`UPoly::sup_abs_bound`],
//! [`UPoly::inf_abs_bound`]). On a moving segment the rate of steering per
//! metre travelled is certified too: `dphi/ds = l P / (b1 (1 + z3^2)^3 (1 +
//! tan^2 phi))` with the polynomial `P = b2 (1 + z3^2) - 3 b1 z2^2 z3`, so
//! `|dphi/ds| <= l sup|P| / (inf|b1| (1 + inf z3^2)^3 (1 + inf tan^2 phi))`
//! over the step. Steps are halved where needed.
//!
//! [`UPoly::variation_bound`]: lie_reduction::UPoly::variation_bound
//! [`UPoly::sup_abs_bound`]: lie_reduction::UPoly::sup_abs_bound
//! [`UPoly::inf_abs_bound`]: lie_reduction::UPoly::inf_abs_bound

use super::local::Local;
use super::planner::{CAP, Planner};

/// The certificate of a local path.
#[derive(Clone, Debug)]
pub(super) struct Check {
    /// The whole path is certified.
    pub(super) complete: bool,
    /// The end of the certified prefix: segment and local time.
    pub(super) seg: usize,
    pub(super) s: f64,
    /// Travel along `x` over the certified prefix.
    pub(super) travel: f64,
    /// The last certified point with some slack (clearance `1.5 margin`,
    /// 98.5 % of the limits on `|phi|` and `|theta|`): segment, time,
    /// travel.
    pub(super) good: (usize, f64, f64),
    pub(super) min_clearance: f64,
    pub(super) certified: f64,
    pub(super) max_phi: f64,
    pub(super) max_theta: f64,
    /// The largest certified bound of `|dphi/ds|` over the moving steps.
    pub(super) max_rate: f64,
    /// The step (local time) accepted from the end of the certified prefix
    /// whose end then failed (clearance or limits): `0` when none was.
    pub(super) step: f64,
    /// The margin and the bound on `|dphi/ds|` certified with.
    pub(super) margin: f64,
    pub(super) rate: f64,
    pub(super) queries: usize,
}

impl Check {
    /// Where a move driven until blocked stops (segment, local time,
    /// travel along `x`): the end of the certified prefix when the whole
    /// move is certified or the prefix reached `reach`, else the last
    /// certified point with some room ([`Check::good`]).
    pub(super) fn until_blocked(&self, reach: f64) -> (usize, f64, f64) {
        if self.complete || self.travel >= reach {
            (self.seg, self.s, self.travel)
        } else {
            self.good
        }
    }
}

/// The halvings of the step where a move is cut at its contact
/// ([`Planner::until_contact`]).
const CONTACT_HALVINGS: usize = 10;

impl Planner {
    /// Where a move driven until blocked stops, cut at its contact
    /// (segment, local time, travel along `x`): [`Check::until_blocked`]
    /// when `ck` certified the whole move or reached `reach`. Else the
    /// step accepted from the end of the certified prefix, whose end then
    /// failed (a clearance below `ck`'s margin or a limit), is halved
    /// [`CONTACT_HALVINGS`] times: the point found keeps the margin and
    /// the limits and lies within `step / 1024` of a crossing of them (a
    /// crossing, not the farthest point: the test is at points only), the
    /// step's bounds holding on any part of the step; the cut segment is
    /// certified again on its own with `ck`'s margin and rate (the
    /// certification walks each segment on its own, so the cut prefix is
    /// certified as it is). When no step was accepted from the prefix's
    /// end (the halving of the step was stopped by the rate bound or an
    /// interval bound on the limits), or no part of it passes, the move
    /// ends at the end of the certified prefix, not at the point with
    /// room ([`Check::good`]). The queries are added to `ck`'s.
    pub(super) fn until_contact(
        &self,
        local: &Local,
        ck: &mut Check,
        reach: f64,
    ) -> (usize, f64, f64) {
        if ck.complete || ck.travel >= reach {
            return ck.until_blocked(reach);
        }
        let (k, s0) = (ck.seg, ck.s);
        let mut out = (k, s0, ck.travel);
        if ck.step <= 0.0 {
            return out;
        }
        let (mut lo, mut hi) = (0.0, ck.step);
        for _ in 0..CONTACT_HALVINGS {
            let mid = 0.5 * (lo + hi);
            let x = self.physical(&local.at(k, s0 + mid));
            if self.point_ok(&x, ck.margin, &mut ck.queries).is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo > 0.0 {
            let cut = local
                .piece(k, 0.0, s0 + lo)
                .and_then(|c| Local::new(local.at(k, 0.0), &c).ok());
            if let Some(piece) = cut {
                let again = self.certify(&piece, ck.margin, f64::INFINITY, ck.rate);
                ck.queries += again.queries;
                if again.complete {
                    let speed = local.segs[k].b[0].coefficient_norm();
                    out = (k, s0 + lo, ck.travel + speed * lo);
                }
            }
        }
        out
    }

    /// The clearance of the vehicle at the physical state `x` when `x`
    /// keeps the limits on `|phi|` and `|theta|` and the clearance is at
    /// least `margin`, `None` else (a NaN fails both); a clearance query
    /// is counted in `queries` when the limits hold.
    pub(super) fn point_ok(
        &self,
        x: &super::vehicle::VehicleState,
        margin: f64,
        queries: &mut usize,
    ) -> Option<f64> {
        let lim = self.scene.limits;
        let phi = if self.vehicle.has_angle() { x[3] } else { 0.0 };
        // Written so that a NaN fails.
        let within = phi.abs() <= lim.phi_max && x[2].abs() <= lim.theta_max;
        if !within {
            return None;
        }
        *queries += 1;
        let c = self.clearance(x, CAP);
        (c >= margin).then_some(c)
    }

    /// Certifies `local` (see the module docs) with `|dphi/ds| <= rate`
    /// while moving; stops after `max_travel` of travel along `x`.
    pub(super) fn certify(&self, local: &Local, margin: f64, max_travel: f64, rate: f64) -> Check {
        let reach = self.reaches();
        let l = self.vehicle.scale();
        let angled = self.vehicle.has_angle();
        let phi_of = |x: &super::vehicle::VehicleState| if angled { x[3] } else { 0.0 };
        let (tp, tt) = (self.tan_phi, self.tan_theta);
        let lim = self.scene.limits;
        let slack = 0.985;
        let mut ck = Check {
            good: (0, 0.0, 0.0),
            complete: false,
            seg: 0,
            s: 0.0,
            travel: 0.0,
            min_clearance: f64::INFINITY,
            certified: f64::INFINITY,
            max_phi: 0.0,
            max_theta: 0.0,
            max_rate: 0.0,
            step: 0.0,
            margin,
            rate,
            queries: 0,
        };
        let mut trav = 0.0;
        for (k, g) in local.segs.iter().enumerate() {
            let mut s = 0.0;
            let speed0 = g.b[0].coefficient_norm();
            // The numerator of dphi/ds (moving segments with a rate limit).
            let moving = speed0 > 0.0 && rate.is_finite() && angled;
            let num = if moving {
                let q = g.z[2]
                    .mul(&g.z[2])
                    .add(&lie_reduction::UPoly::constant(1.0));
                let z223 = g.z[1].mul(&g.z[1]).mul(&g.z[2]).mul(&g.b[0]);
                Some(g.b[1].mul(&q).add(&z223.scale(-3.0)))
            } else {
                None
            };
            loop {
                let z = local.at(k, s);
                let x = self.physical(&z);
                let Some(c) = self.point_ok(&x, margin, &mut ck.queries) else {
                    return ck;
                };
                ck.seg = k;
                ck.s = s;
                ck.travel = trav;
                ck.step = 0.0;
                if c >= 1.5 * margin
                    && phi_of(&x).abs() <= slack * lim.phi_max
                    && x[2].abs() <= slack * lim.theta_max
                {
                    ck.good = (k, s, trav);
                }
                ck.min_clearance = ck.min_clearance.min(c);
                ck.max_phi = ck.max_phi.max(phi_of(&x).abs());
                ck.max_theta = ck.max_theta.max(x[2].abs());
                if s >= g.dur {
                    break;
                }
                if ck.travel >= max_travel {
                    return ck;
                }
                let allowed = c - margin / 2.0;
                let sz: Vec<lie_reduction::UPoly> = g.z.iter().map(|p| p.shift(s)).collect();
                let s2 = &sz[1];
                let s3 = &sz[sz.len() - 2];
                let rate_polys = num.as_ref().map(|p| (p.shift(s), g.b[0].shift(s)));
                let speed = self.vehicle.motion(
                    &sz,
                    &reach,
                    &|p: &lie_reduction::UPoly| p.coeff(1).abs(),
                    &|p: &lie_reduction::UPoly| p.coeff(0).abs(),
                );
                let mut h = (g.dur - s).min(if speed > 0.0 {
                    0.9 * allowed / speed
                } else {
                    g.dur
                });
                let h_min = 1e-9 * g.dur.max(1.0);
                loop {
                    let moved = self.vehicle.motion(
                        &sz,
                        &reach,
                        &|p: &lie_reduction::UPoly| p.variation_bound(h),
                        &|p: &lie_reduction::UPoly| p.sup_abs_bound(h),
                    );
                    let t3 = s3.sup_abs_bound(h);
                    let t3min = s3.inf_abs_bound(h);
                    let tphi = self.vehicle.angle_tan_bound(s2.sup_abs_bound(h), t3min);
                    let dphi = match &rate_polys {
                        Some((p, b1)) => {
                            let f = l * s2.inf_abs_bound(h) / (1.0 + t3 * t3).powf(1.5);
                            l * p.sup_abs_bound(h)
                                / (b1.inf_abs_bound(h)
                                    * (1.0 + t3min * t3min).powi(3)
                                    * (1.0 + f * f))
                        }
                        None => 0.0,
                    };
                    if moved <= allowed && t3 <= tt && tphi <= tp && dphi <= rate {
                        ck.certified = ck.certified.min(c - moved);
                        ck.max_rate = ck.max_rate.max(dphi);
                        ck.step = h;
                        break;
                    }
                    h *= 0.5;
                    if h < h_min {
                        return ck;
                    }
                }
                trav += speed0 * h;
                s = if g.dur - (s + h) < 1e-12 * g.dur {
                    g.dur
                } else {
                    s + h
                };
            }
        }
        ck.complete = true;
        ck
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::{PlanStats, Scene};

    /// The car of the parallel slot in a free square of 20 m with
    /// `obstacles` (shared with the way out's tests).
    pub(in super::super) fn scene(obstacles: &str) -> Scene {
        Scene::from_json(&format!(
            r#"{{"car": {{"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9}},
                "start": [0, 0, 0, 0.5], "goal": [1, 1, 0, 0.5],
                "bounds": {{"min": [-10, -10], "max": [10, 10]}},
                "limits": {{"phi_max": 0.6, "theta_max": 1.2}},
                "obstacles": [{obstacles}]}}"#
        ))
        .unwrap()
    }

    /// A small ball that the outer front corner grazes in the middle of a
    /// turn, clear of the footprint at both ends (and at the coarse
    /// re-check's points), is caught by the certification.
    #[test]
    fn a_path_grazing_an_obstacle_between_its_ends_is_rejected() {
        let free = Planner::new(scene("")).unwrap();
        let a = [0.0, 0.0, 0.0, 0.5];
        // The end of a left arc of 1.5 m at steering 0.5.
        let k = 0.5f64.tan() / 2.7;
        let b = [
            (k * 1.5).sin() / k,
            (1.0 - (k * 1.5).cos()) / k,
            k * 1.5,
            0.5,
        ];
        let loc = free
            .steer(&a.into(), &b.into(), None, &mut PlanStats::default())
            .unwrap();
        let dur = loc.segs[0].dur;
        let mid = free.physical(&loc.at(0, 0.5 * dur));
        // The outer corner at the middle, and the outward direction there
        // (away from the turning centre).
        let centre = (mid[0] - mid[2].sin() / k, mid[1] + mid[2].cos() / k);
        let geo = free.scene.car();
        let corner = geo
            .corners(mid[0], mid[1], mid[2])
            .into_iter()
            .max_by(|p, q| {
                let d = |p: &(f64, f64)| (p.0 - centre.0).hypot(p.1 - centre.1);
                d(p).total_cmp(&d(q))
            })
            .unwrap();
        let (dx, dy) = (corner.0 - centre.0, corner.1 - centre.1);
        let n = dx.hypot(dy);
        let (r, depth) = (0.05, 0.002);
        let c = (
            corner.0 + (r - depth) * dx / n,
            corner.1 + (r - depth) * dy / n,
        );
        let grazed = Planner::new(scene(&format!(
            r#"{{"ball": {{"center": [{}, {}], "radius": {r}}}}}"#,
            c.0, c.1
        )))
        .unwrap();
        let controls = loc.prefix(1, 0.0).unwrap();
        // Clear at the ends and at the points of a coarse re-check, in
        // collision in the middle.
        assert!(grazed.recheck(&controls, 10.0).unwrap().is_ok());
        assert!(grazed.world.intersects(mid[0], mid[1], mid[2]));
        assert!(grazed.recheck(&controls, 1e-3).unwrap().is_err());
        let ck = grazed.certify(&loc, 0.01, f64::INFINITY, f64::INFINITY);
        assert!(!ck.complete);
        // Without the ball the same path is certified.
        assert!(
            free.certify(&loc, 0.01, f64::INFINITY, f64::INFINITY)
                .complete
        );
    }

    /// A move driven straight at a wall is cut at its contact: the cut
    /// prefix is certified, ends within a hair of the margin (its
    /// clearance), and goes farther than the last point with room.
    #[test]
    fn a_move_blocked_by_a_wall_is_cut_at_its_contact() {
        use super::super::local::chained;
        use crate::ControlSegment;
        let p = Planner::new(scene(
            r#"{"cuboid": {"center": [7.0, 0.0], "half_extents": [0.5, 3.0], "angle": 0.0}}"#,
        ))
        .unwrap();
        let z = p.z(&[0.0, 0.0, 0.0, 0.0].into());
        let c = chained(vec![ControlSegment::constant(6.0, &[1.0, 0.0])]).unwrap();
        let loc = Local::new(z, &c).unwrap();
        let margin = 0.01;
        let mut ck = p.certify(&loc, margin, f64::INFINITY, 2.0);
        assert!(!ck.complete && ck.step > 0.0, "{ck:?}");
        let before = ck.queries;
        let (seg, s, travel) = p.until_contact(&loc, &mut ck, 6.0);
        assert!(ck.queries > before);
        // The car's front (3.6 m ahead of the rear axle) meets the wall's
        // face at x = 6.5.
        assert!(travel > ck.good.2 && travel > ck.travel, "{travel} {ck:?}");
        assert!((travel - (6.5 - 3.6 - margin)).abs() < 1e-4, "{travel}");
        let end = p.physical(&loc.at(seg, s));
        let clear = p.clearance(&end, CAP);
        assert!((margin..margin + 1e-4).contains(&clear), "{clear}");
        let cut = Local::new(z, &loc.prefix(seg, s).unwrap()).unwrap();
        assert!(p.certify(&cut, margin, f64::INFINITY, 2.0).complete);
        // A move certified whole, or to its reach, is not cut.
        let mut whole = p.certify(&loc, margin, 1.0, 2.0);
        assert_eq!(p.until_contact(&loc, &mut whole, 1.0).2, whole.travel);
    }

    /// The planner with a wall whose face is at `x = 6.5`, the car at
    /// `(x0, 0)` heading at it (its front 3.6 m ahead of the rear axle),
    /// driven forwards over `len` with `b2 = swing`.
    fn at_the_wall(x0: f64, len: f64, swing: f64) -> (Planner, Local) {
        use super::super::local::chained;
        use crate::ControlSegment;
        let p = Planner::new(scene(
            r#"{"cuboid": {"center": [7.0, 0.0], "half_extents": [0.5, 3.0], "angle": 0.0}}"#,
        ))
        .unwrap();
        let z = p.z(&[x0, 0.0, 0.0, 0.0].into());
        let c = chained(vec![ControlSegment::constant(len, &[1.0, swing])]).unwrap();
        let loc = Local::new(z, &c).unwrap();
        (p, loc)
    }

    /// A move certified whole is not cut: it ends at its end.
    #[test]
    fn a_complete_move_ends_at_its_end() {
        let (p, loc) = at_the_wall(-5.0, 3.0, 0.0);
        let mut ck = p.certify(&loc, 0.01, f64::INFINITY, 2.0);
        assert!(ck.complete);
        let before = ck.queries;
        let end = p.until_contact(&loc, &mut ck, 6.0);
        assert_eq!(end.0, loc.segs.len() - 1);
        assert_eq!(end.1, loc.segs[0].dur);
        assert!((end.2 - 3.0).abs() < 1e-12, "{end:?}");
        assert_eq!(end, ck.until_blocked(6.0));
        assert_eq!(ck.queries, before);
    }

    /// A move whose certified prefix went past a reach shorter than the
    /// certification's stops at the prefix's end, uncut.
    #[test]
    fn a_move_past_its_reach_is_not_cut() {
        let (p, loc) = at_the_wall(0.0, 6.0, 0.0);
        let mut ck = p.certify(&loc, 0.01, f64::INFINITY, 2.0);
        assert!(!ck.complete && ck.travel > 1.0 && ck.step > 0.0, "{ck:?}");
        let before = ck.queries;
        assert_eq!(
            p.until_contact(&loc, &mut ck, 1.0),
            (ck.seg, ck.s, ck.travel)
        );
        assert_eq!(ck.queries, before);
    }

    /// A move whose first step already fails (3 cm short of the margin's
    /// line) is cut within that step: from local time 0, over about
    /// those 3 cm, certified.
    #[test]
    fn a_move_failing_at_its_first_step_is_cut_in_it() {
        let margin = 0.01;
        let (p, loc) = at_the_wall(6.5 - 3.6 - margin - 0.03, 6.0, 0.0);
        let mut ck = p.certify(&loc, margin, f64::INFINITY, 2.0);
        assert!(!ck.complete && ck.s == 0.0 && ck.step > 0.0, "{ck:?}");
        let (seg, s, travel) = p.until_contact(&loc, &mut ck, 6.0);
        assert_eq!(seg, 0);
        assert!(s > 0.0 && (travel - 0.03).abs() < 1e-4, "{s} {travel}");
        let cut = Local::new(loc.at(0, 0.0), &loc.prefix(seg, s).unwrap()).unwrap();
        assert!(p.certify(&cut, margin, f64::INFINITY, 2.0).complete);
    }

    /// A swing while moving (`b2 != 0`) blocked by the wall is cut at its
    /// contact, the cut certified with `|dphi/ds|` within the bound.
    #[test]
    fn a_swing_blocked_by_a_wall_is_cut_within_the_rate() {
        let (margin, rate) = (0.01, 2.0);
        let (p, loc) = at_the_wall(0.0, 6.0, 0.05);
        let mut ck = p.certify(&loc, margin, f64::INFINITY, rate);
        assert!(!ck.complete && ck.step > 0.0, "{ck:?}");
        let (seg, s, travel) = p.until_contact(&loc, &mut ck, 6.0);
        assert!(travel > ck.travel, "{travel} {ck:?}");
        let clear = p.clearance(&p.physical(&loc.at(seg, s)), CAP);
        assert!((margin..margin + 1e-3).contains(&clear), "{clear}");
        let cut = Local::new(loc.at(0, 0.0), &loc.prefix(seg, s).unwrap()).unwrap();
        let again = p.certify(&cut, margin, f64::INFINITY, rate);
        assert!(again.complete && again.max_rate > 0.0, "{again:?}");
        assert!(again.max_rate <= rate, "{again:?}");
    }

    /// The point test fails on a NaN heading or steering angle, and keeps
    /// the margin.
    #[test]
    fn the_point_test_fails_on_nan_and_keeps_the_margin() {
        let (p, _) = at_the_wall(0.0, 1.0, 0.0);
        let mut queries = 0;
        for bad in [[0.0, 0.0, f64::NAN, 0.0], [0.0, 0.0, 0.0, f64::NAN]] {
            assert_eq!(p.point_ok(&bad.into(), 0.01, &mut queries), None);
        }
        assert_eq!(queries, 0);
        let x = [0.0, 0.0, 0.0, 0.0].into();
        let c = p.point_ok(&x, 0.01, &mut queries).expect("room");
        assert_eq!(c, p.clearance(&x, CAP));
        assert_eq!(p.point_ok(&x, c + 1e-9, &mut queries), None);
        assert_eq!(queries, 2);
        assert_eq!(p.point_ok(&x, f64::NAN, &mut queries), None);
    }
}
