//! The atlas of extremals of the chained form: its symmetries carry every
//! minimum-energy problem to one from the origin, at horizon 1, to a goal
//! of unit homogeneous norm, and a stored table of solved problems of
//! that kind gives the shooting a start near the solution.
//!
//! # The symmetries
//!
//! In chained form, `X_1 = d_1 + sum_(k >= 3) x_(k-1) d_k`, `X_2 = d_2`
//! (coordinates numbered from 1), three families of maps carry extremals
//! to extremals:
//!
//! - **Translations.** `Phi_a(x)_1 = x_1 - a_1` and, for `k >= 2`,
//!   `Phi_a(x)_k = x_k - sum_(j = 2..k) a_j s^(k-j) / (k-j)!`, `s = x_1 -
//!   a_1`. Then `Phi_a(a) = 0` and `Phi_a` preserves both fields (`d/dt
//!   Phi_a(x)_k = Phi_a(x)_(k-1) u_1` for `k >= 3`), so a trajectory from
//!   `a` and its image from `0` have the same controls and cost. Costates
//!   correspond by the cotangent lift, `p = DPhi_a(x)^T q`; at `x = a`,
//!   `DPhi_a = I - sum_(k >= 3) a_(k-1) e_k e_1^T`.
//! - **Dilations.** `delta_l(y)_k = l^(w_k) y_k`, weights `w = (1, 1, 2,
//!   ..., n - 1)`, carry a trajectory with controls `u` to one with
//!   controls `l u` and cost `l^2` times; since `X_i^k(delta_l y) =
//!   l^(w_k - 1) X_i^k(y)`, the costate of the image is `l^(2 - w_k) q_k`.
//! - **Time.** A trajectory over `[0, T]` is one over `[0, 1]` run `T`
//!   times slower: controls and costate divided by `T`, cost by `T`.
//! - **Reflections.** `R: x_k -> -x_k` for odd `k` and `S: x_k -> -x_k`
//!   for `k >= 2` fix the origin and carry trajectories to trajectories
//!   with the controls `(-u_1, u_2)` and `(u_1, -u_2)` (`d/dt (R x)_k =
//!   -(R x)_(k-1) u_1`, and likewise for `S`): the same cost. They are
//!   linear and their own inverse transposes, so costates reflect as
//!   points do.
//!
//! So the problem from `x0` to `x1` over `T` is the problem from `0` to
//! `g = Phi_(x0)(x1)` over 1, and that is the problem to the normalised
//! goal `delta_(1/r)(g)`, `r = max_k |g_k|^(1 / w_k)` (a homogeneous norm,
//! `r(delta_l g) = l r(g)`), scaled by `r`. The normalised goals form a
//! compact set of dimension `n - 1`, covered by [`Atlas`]'s entries and
//! their images under the group `{1, R, S, RS}`: four times as many
//! points as entries.
//!
//! # The table
//!
//! Each entry is a normalised goal and the initial costates of the
//! extremals to it that the exhaustive search converged to
//! (`OptimalOptions::exhaustive`, the atlas off) within [`BRANCH_RATIO`]
//! times the cheapest's cost, cheapest first, rounded to nine digits; the
//! example `chained_atlas` writes the tables as Rust. The starts of a
//! problem are every branch of the entries whose reflected goals are
//! nearest its normalised goal, reflected and carried to it by the
//! symmetries ([`Atlas::starts`]; found by a k-d tree over the goals,
//! queried at the four reflections of the normalised goal, built once per
//! table and process: a scan of every image took 0.8 M of the 9.0 M
//! instructions of a median `chained:4` solve, the tree's queries 0.05 M,
//! its construction 1.9 M); the shooting continues each from its
//! entry's goal to the problem's, a few stages for a near entry
//! (`OptimalSteerer::charted_roots`). Near a cut locus (where two
//! extremals of equal cost meet) the nearest entries may lie on the other
//! branch, so the search's other starts follow when the atlas's root is
//! not a verified minimum below the exact steering's cost.

use super::{OptimalOptions, OptimalSteerer};
use crate::error::SystemError;
use crate::rng::SeededRng;

/// The stored tables of `chained:4` and `chained:5` (written by `cargo
/// run --release -p lie-systems --example chained_atlas -- N`,
/// [`chained_atlas`] with the goals and seed of [`CHAINED_ATLASES`]).
mod chained4;
mod chained5;
mod nearest;

use nearest::KdTree;
use std::sync::OnceLock;

/// The stored tables of extremals, `(n, goals, seed)`: the chained form
/// in `n` coordinates, the table [`chained_atlas`]`(n, goals, seed)`
/// writes (less the goals it leaves out).
pub const CHAINED_ATLASES: [(usize, usize, u64); 2] = [
    (4, 3000, 0x00A7_1A5C_4A1E_0004),
    (5, 4000, 0x00A7_1A5C_4A1E_0005),
];

/// The normalised goals of a table: `count` standard normal vectors of
/// `n` coordinates from `seed`, each dilated to unit homogeneous norm.
fn atlas_goals(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SeededRng::from_state(seed);
    (0..count)
        .map(|_| {
            let g: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            dilate(&g, 1.0 / homogeneous_norm(&g))
        })
        .collect()
}

/// The weights `w = (1, 1, 2, ..., n - 1)` of the chained form's
/// coordinates under its dilations.
fn weights(n: usize) -> Vec<i32> {
    (0..n).map(|k| if k == 0 { 1 } else { k as i32 }).collect()
}

/// The homogeneous norm `max_k |g_k|^(1 / w_k)`.
fn homogeneous_norm(g: &[f64]) -> f64 {
    g.iter()
        .zip(weights(g.len()))
        .map(|(v, w)| v.abs().powf(1.0 / f64::from(w)))
        .fold(0.0, f64::max)
}

/// `delta_l(y)`: `y_k l^(w_k)`.
fn dilate(y: &[f64], l: f64) -> Vec<f64> {
    y.iter()
        .zip(weights(y.len()))
        .map(|(v, w)| v * l.powi(w))
        .collect()
}

/// The costate of the dilated extremal: `q_k l^(2 - w_k)`.
fn dilate_costate(q: &[f64], l: f64) -> Vec<f64> {
    q.iter()
        .zip(weights(q.len()))
        .map(|(v, w)| v * l.powi(2 - w))
        .collect()
}

/// The reflections of the chained form, as the signs they give the
/// coordinates: the identity; `R`, `x_k -> -x_k` for odd `k` (the
/// controls `(-u_1, u_2)`); `S`, `x_k -> -x_k` for `k >= 2` (the controls
/// `(u_1, -u_2)`); and `RS` (coordinates numbered from 1).
fn reflections(n: usize) -> [Vec<f64>; 4] {
    let r: Vec<f64> = (0..n)
        .map(|k| if k % 2 == 0 { -1.0 } else { 1.0 })
        .collect();
    let s: Vec<f64> = (0..n).map(|k| if k == 0 { 1.0 } else { -1.0 }).collect();
    let rs = r.iter().zip(&s).map(|(a, b)| a * b).collect();
    [vec![1.0; n], r, s, rs]
}

/// `y` with its coordinates times the signs `s` (a reflection: a linear
/// map that is its own inverse transpose, so points and costates alike).
fn reflect(y: &[f64], s: &[f64]) -> Vec<f64> {
    y.iter().zip(s).map(|(a, b)| a * b).collect()
}

/// `sum_(j = 2..k) a_j s^(k-j) / (k-j)!` for every `k` (0 for `k = 1`),
/// coordinates numbered from 0 here (`a_j` is `a[j - 1]`).
fn translation_terms(a: &[f64], s: f64) -> Vec<f64> {
    let n = a.len();
    (0..n)
        .map(|k| {
            if k == 0 {
                return 0.0;
            }
            // j from 1 (the second coordinate) to k; s^(k - j) / (k - j)!.
            let mut term = 1.0;
            let mut sum = 0.0;
            for j in (1..=k).rev() {
                sum += a[j] * term;
                let m = (k - j + 1) as f64;
                term *= s / m;
            }
            sum
        })
        .collect()
}

/// `Phi_a(x)`: the translation taking `a` to the origin.
fn translate(a: &[f64], x: &[f64]) -> Vec<f64> {
    let s = x[0] - a[0];
    let t = translation_terms(a, s);
    std::iter::once(s)
        .chain((1..x.len()).map(|k| x[k] - t[k]))
        .collect()
}

/// `Phi_a^(-1)(y)`: the point `Phi_a` takes to `y`.
fn untranslate(a: &[f64], y: &[f64]) -> Vec<f64> {
    let t = translation_terms(a, y[0]);
    std::iter::once(y[0] + a[0])
        .chain((1..y.len()).map(|k| y[k] + t[k]))
        .collect()
}

/// The costate at `a` of the extremal `Phi_a` takes to the one from the
/// origin with costate `q`: `DPhi_a(a)^T q`.
fn untranslate_costate(a: &[f64], q: &[f64]) -> Vec<f64> {
    let mut p = q.to_vec();
    for k in 2..q.len() {
        p[0] -= a[k - 1] * q[k];
    }
    p
}

/// A table of extremals of the chained form in `n` coordinates from the
/// origin over `[0, 1]`: normalised goals and the initial costates of
/// their cheapest extremals (one per branch within [`BRANCH_RATIO`] of the
/// cheapest, cheapest first).
#[derive(Debug)]
pub(crate) struct Atlas {
    n: usize,
    /// `(goal, costates)` per entry.
    entries: &'static [(&'static [f64], &'static [&'static [f64]])],
    /// The entries' goals (entry `i` with id `i`), built when first
    /// searched.
    goals: OnceLock<KdTree>,
}

/// An entry of a table of extremals ([`chained_atlas`]): a normalised
/// goal and the initial costates of the extremals from the origin to it
/// over `[0, 1]`, cheapest first.
#[derive(Clone, Debug, PartialEq)]
pub struct AtlasEntry {
    /// The goal, of unit homogeneous norm.
    pub goal: Vec<f64>,
    /// The initial costates, cheapest extremal first.
    pub costates: Vec<Vec<f64>>,
}

/// The branches an entry keeps: the extremals the exhaustive search
/// converged to whose cost is at most this times the cheapest's (near a
/// cut locus, where two branches cost nearly the same, the nearest entry
/// may be cheapest on the other one than the goal).
pub(crate) const BRANCH_RATIO: f64 = 1.25;

/// A start of the shooting from the atlas: the initial costate and the
/// goal it reaches (approximately), from which the continuation starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct AtlasStart {
    pub(crate) costate: Vec<f64>,
    pub(crate) from: Vec<f64>,
}

impl Atlas {
    /// The stored table of `n` coordinates, if there is one.
    pub(crate) fn chained(n: usize) -> Option<&'static Atlas> {
        static FOUR: Atlas = Atlas {
            n: 4,
            entries: chained4::ENTRIES,
            goals: OnceLock::new(),
        };
        static FIVE: Atlas = Atlas {
            n: 5,
            entries: chained5::ENTRIES,
            goals: OnceLock::new(),
        };
        match n {
            4 => Some(&FOUR),
            5 => Some(&FIVE),
            _ => None,
        }
    }

    /// The entries, `(goal, costates)`.
    #[cfg(test)]
    pub(crate) fn entries(&self) -> &[(&'static [f64], &'static [&'static [f64]])] {
        self.entries
    }

    /// The `k` entries whose goals reflected are nearest to the normalised
    /// goal `u`, `(squared distance, entry, reflection)` (the index in
    /// `reflections`, the signs of [`reflections`]), nearest first, the
    /// first entry and reflection of equal distances. A reflection is an isometry and its own inverse:
    /// the goal reflected by `s` is as far from `u` as the goal from `u`
    /// reflected by `s`, bit for bit (a sign flipped), so the `k` entries
    /// nearest to each reflection of `u` ([`KdTree`] over the goals) hold
    /// the `k` nearest images.
    fn nearest_images(
        &self,
        u: &[f64],
        k: usize,
        reflections: &[Vec<f64>],
    ) -> Vec<(f64, usize, usize)> {
        let goals = self.goals.get_or_init(|| {
            let points: Vec<f64> = self.entries.iter().flat_map(|e| e.0).copied().collect();
            KdTree::new(self.n, &points)
        });
        let mut nearest: Vec<(f64, usize, usize)> = reflections
            .iter()
            .enumerate()
            .flat_map(|(j, s)| {
                let su = reflect(u, s);
                goals
                    .nearest(&su, k)
                    .into_iter()
                    .map(move |(d, i)| (d, i, j))
            })
            .collect();
        nearest.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
        nearest.truncate(k);
        nearest
    }

    /// The starts for the problem from `x0` to `x1` over `[0, t]`: every
    /// branch of the `k` entries nearest to its normalised goal, each in
    /// its nearest image under the reflections, nearest first, carried to
    /// it by the symmetries; none when the goal is the start (no
    /// normalised goal).
    pub(crate) fn starts(&self, x0: &[f64], x1: &[f64], t: f64, k: usize) -> Vec<AtlasStart> {
        if x0.len() != self.n || x1.len() != self.n {
            return Vec::new();
        }
        let g = translate(x0, x1);
        let r = homogeneous_norm(&g);
        if !(r > 0.0 && r.is_finite()) {
            return Vec::new();
        }
        let unit = dilate(&g, 1.0 / r);
        let reflections = reflections(self.n);
        self.nearest_images(&unit, k, &reflections)
            .iter()
            .flat_map(|&(_, i, j)| {
                let (goal, costates) = self.entries[i];
                let s = &reflections[j];
                let from = untranslate(x0, &dilate(&reflect(goal, s), r));
                costates.iter().map(move |c| {
                    let q: Vec<f64> = dilate_costate(&reflect(c, s), r)
                        .iter()
                        .map(|v| v / t)
                        .collect();
                    AtlasStart {
                        costate: untranslate_costate(x0, &q),
                        from: from.clone(),
                    }
                })
            })
            .collect()
    }
}

/// A table of extremals of the chained form in `n` coordinates (the
/// stored tables of [`CHAINED_ATLASES`] are such tables; how the shooting
/// starts from them is on [`OptimalSteerer`]). The chained form's
/// translations (taking the start to the origin, both input fields
/// preserved), dilations (`x_k` times `l^(w_k)`, weights `1, 1, 2, ..,
/// n - 1`, the controls times `l`) and time scaling carry every
/// minimum-energy problem to one from the origin over `[0, 1]` to a goal
/// of unit homogeneous norm: the table covers those goals. For
/// each of `count` normalised goals (standard normal vectors from `seed`
/// dilated to unit homogeneous norm `max_k |g_k|^(1 / w_k)`), the initial
/// costates of the extremals from the origin over `[0, 1]` that
/// [`OptimalSteerer::steer`] converges to with
/// [`OptimalOptions::exhaustive`] and without the atlas
/// ([`OptimalResult::minima`](super::OptimalResult::minima)), those
/// within `1.25` times the cheapest's cost, cheapest first. A goal the
/// search does not solve is left out: its index is in the second list.
/// `progress` is called with each goal's index.
///
/// # Errors
///
/// The errors of [`crate::Chained::new`] (`n` not one of its
/// dimensions), of [`OptimalSteerer::new`] and of
/// [`OptimalSteerer::steer`] on any entry but
/// [`SystemError::OptimalFailed`] and [`SystemError::OptimalBudget`].
///
/// # Examples
///
/// ```
/// let (entries, missed) = lie_systems::chained_atlas(3, 2, 7, |_| {}).unwrap();
/// assert_eq!(entries.len() + missed.len(), 2);
/// for e in &entries {
///     assert_eq!(e.goal.len(), 3);
///     assert!(!e.costates.is_empty() && e.costates.iter().all(|p| p.len() == 3));
/// }
/// ```
pub fn chained_atlas(
    n: usize,
    count: usize,
    seed: u64,
    mut progress: impl FnMut(usize),
) -> Result<(Vec<AtlasEntry>, Vec<usize>), SystemError> {
    let system = crate::Chained::new(n)?;
    let steerer = OptimalSteerer::new(&system)?;
    let opts = OptimalOptions {
        exhaustive: true,
        atlas: false,
        check_local: false,
        ..OptimalOptions::default()
    };
    let origin = vec![0.0; n];
    let (mut entries, mut missed) = (Vec::new(), Vec::new());
    for (i, goal) in atlas_goals(n, count, seed).into_iter().enumerate() {
        progress(i);
        let r = match steerer.steer(&origin, &goal, &opts) {
            Ok(r) => r,
            Err(SystemError::OptimalFailed { .. } | SystemError::OptimalBudget { .. }) => {
                missed.push(i);
                continue;
            }
            Err(e) => return Err(e),
        };
        let cheapest = r.minima.first().map_or(r.cost, |m| m.0);
        let costates = r
            .minima
            .iter()
            .filter(|m| m.0 <= BRANCH_RATIO * cheapest)
            .map(|m| m.1.clone())
            .collect();
        entries.push(AtlasEntry { goal, costates });
    }
    Ok((entries, missed))
}

#[cfg(test)]
mod tests {
    use super::super::extremal::Integrator;
    use super::super::extremal::tests::chained_flow;
    use super::*;
    use crate::state::{max_abs, relative_distance};
    use proptest::prelude::*;

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        relative_distance(a, b) <= tol
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// The nearest reflected entries of both stored tables are those
        /// of a scan of every entry under every reflection (the squared
        /// distance of `goal * s` to `u`), bit for bit, ties to the first
        /// entry and reflection: at random normalised goals, at an
        /// entry's goal and at a goal with zero coordinates (whose images
        /// tie).
        #[test]
        fn the_nearest_images_are_those_of_a_scan(
            g in prop::collection::vec(-1.0..1.0f64, 5),
            pick in 0usize..3000,
            k in 1usize..4,
        ) {
            for n in [4, 5] {
                let atlas = Atlas::chained(n).unwrap();
                let unit = dilate(&g[..n], 1.0 / homogeneous_norm(&g[..n]));
                let mut axis = unit.clone();
                axis[1..].iter_mut().for_each(|v| *v = 0.0);
                let entry = atlas.entries[pick % atlas.entries.len()].0.to_vec();
                for u in [unit, axis, entry] {
                    let mut scan: Vec<(f64, usize, usize)> = Vec::new();
                    for (i, (goal, _)) in atlas.entries.iter().enumerate() {
                        for (j, s) in reflections(n).iter().enumerate() {
                            let d = reflect(goal, s).iter().zip(&u).map(|(a, b)| (a - b) * (a - b)).sum();
                            scan.push((d, i, j));
                        }
                    }
                    scan.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
                    scan.truncate(k);
                    prop_assert_eq!(atlas.nearest_images(&u, k, &reflections(n)), scan);
                }
            }
        }

        /// `Phi_a` takes `a` to the origin, `Phi_a^(-1)` undoes it, and
        /// the homogeneous norm scales with the dilations.
        #[test]
        fn the_translation_inverts_and_the_norm_is_homogeneous(
            a in prop::collection::vec(-2.0..2.0f64, 5),
            x in prop::collection::vec(-2.0..2.0f64, 5),
            l in 0.1..4.0f64,
        ) {
            prop_assert!(max_abs(&translate(&a, &a)) <= 1e-15);
            prop_assert!(close(&untranslate(&a, &translate(&a, &x)), &x, 1e-13));
            let r = homogeneous_norm(&x);
            prop_assert!((homogeneous_norm(&dilate(&x, l)) - l * r).abs() <= 1e-12 * (1.0 + l * r));
        }

        /// The symmetries carry extremals to extremals, on the flow of
        /// `chained:4` and `chained:5`: the extremal from `a` with the
        /// costate `DPhi_a(a)^T q` ends where `Phi_a^(-1)` takes the end
        /// of the one from the origin with `q`; the one from the origin
        /// with `l^(2 - w) q` ends at the dilation by `l` of that end;
        /// the one over `[0, T]` with `q / T` ends there too; the one from
        /// the origin with a reflected costate ends at the reflected end.
        #[test]
        fn the_symmetries_carry_extremals_to_extremals(
            n in 4usize..=5,
            a in prop::collection::vec(-1.0..1.0f64, 5),
            q in prop::collection::vec(-2.0..2.0f64, 5),
            l in 0.5..2.0f64,
            t in 0.5..2.0f64,
        ) {
            let flow = chained_flow(n);
            let (a, q) = (&a[..n], &q[..n]);
            let origin = vec![0.0; n];
            let end = |x0: &[f64], p0: &[f64], t: f64| {
                flow.endpoint(x0, p0, t, Integrator::Rounding).map(|z| z[..n].to_vec())
            };
            let base = end(&origin, q, 1.0).unwrap();
            let moved = end(a, &untranslate_costate(a, q), 1.0).unwrap();
            prop_assert!(close(&moved, &untranslate(a, &base), 1e-11), "{moved:?}");
            let dilated = end(&origin, &dilate_costate(q, l), 1.0).unwrap();
            prop_assert!(close(&dilated, &dilate(&base, l), 1e-11), "{dilated:?}");
            let slow: Vec<f64> = q.iter().map(|v| v / t).collect();
            let slower = end(&origin, &slow, t).unwrap();
            prop_assert!(close(&slower, &base, 1e-11), "{slower:?}");
            // The reflections: the one from the origin with the reflected
            // costate ends at the reflected end.
            for s in reflections(n) {
                let mirrored = end(&origin, &reflect(q, &s), 1.0).unwrap();
                prop_assert!(close(&mirrored, &reflect(&base, &s), 1e-11), "{s:?}: {mirrored:?}");
            }
        }
    }

    /// The stored tables are what [`chained_atlas`] writes: their goals
    /// are those of [`atlas_goals`] (a few left out), of unit homogeneous
    /// norm, and every costate of an entry reaches the entry's goal on
    /// the flow (to what the table's nine digits allow), the first the
    /// cheapest and the others within [`BRANCH_RATIO`] of it.
    #[test]
    fn the_stored_tables_hold_extremals_to_their_goals() {
        for (n, count, seed) in CHAINED_ATLASES {
            let atlas = Atlas::chained(n).expect("a stored table");
            let goals = atlas_goals(n, count, seed);
            assert!(atlas.entries().len() + count / 100 >= goals.len());
            let flow = chained_flow(n);
            let origin = vec![0.0; n];
            let mut next = 0;
            for (goal, costates) in atlas.entries() {
                // The entries keep the goals' order, some left out.
                let at = goals[next..]
                    .iter()
                    .position(|g| close(g, goal, 1e-8))
                    .expect("every goal is one of the seeded goals");
                next += at + 1;
                assert!((homogeneous_norm(goal) - 1.0).abs() < 1e-8, "{goal:?}");
                let cost = |p: &[f64]| {
                    let mu = flow.momentum(&origin, p);
                    mu[0] * mu[0] + mu[1] * mu[1]
                };
                let cheapest = cost(costates[0]);
                for p in costates.iter() {
                    let x = flow.endpoint(&origin, p, 1.0, Integrator::Taylor).unwrap();
                    // The costate's nine digits move the endpoint by up
                    // to its sensitivity times `1e-9 |p|`: measured up to
                    // `2.8e-7 |p|` on `chained:5`, `1.2e-8 |p|` on
                    // `chained:4`.
                    let d: Vec<f64> = x[..n].iter().zip(goal.iter()).map(|(a, b)| a - b).collect();
                    assert!(max_abs(&d) <= 1e-6 * (1.0 + max_abs(p)), "{goal:?}: {x:?}");
                    assert!(cost(p) >= cheapest * (1.0 - 1e-6));
                    assert!(cost(p) <= BRANCH_RATIO * cheapest * (1.0 + 1e-6));
                }
            }
        }
    }

    /// A table of a dimension without a chained form is the typed error
    /// of [`crate::Chained::new`], before any solve; a goal count of zero
    /// is an empty table.
    #[test]
    fn a_table_needs_a_chained_dimension() {
        let mut calls = 0;
        match chained_atlas(2, 5, 1, |_| calls += 1) {
            Err(SystemError::Parameter(e)) => assert!(e.to_string().contains('2'), "{e}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(calls, 0);
        let (entries, missed) = chained_atlas(3, 0, 1, |_| {}).unwrap();
        assert!(entries.is_empty() && missed.is_empty());
    }

    /// The starts of the nearest entries, carried to a problem, are the
    /// entries' extremals: each reaches its `from` on the flow, and the
    /// nearest entry's comes first.
    #[test]
    fn the_starts_reach_their_entries_goals() {
        let atlas = Atlas::chained(4).unwrap();
        let flow = chained_flow(4);
        let (x0, x1) = ([0.3, -0.7, 0.2, 0.9], [-0.4, 0.5, -0.6, 0.1]);
        for t in [1.0, 2.5] {
            let starts = atlas.starts(&x0, &x1, t, 2);
            assert!(starts.len() >= 2, "{starts:?}");
            for s in &starts {
                let x = flow
                    .endpoint(&x0, &s.costate, t, Integrator::Taylor)
                    .unwrap();
                assert!(close(&x[..4], &s.from, 1e-5), "{x:?} vs {:?}", s.from);
            }
            let unit = dilate(
                &translate(&x0, &x1),
                1.0 / homogeneous_norm(&translate(&x0, &x1)),
            );
            let from_unit = |s: &AtlasStart| {
                let g = translate(&x0, &s.from);
                dilate(&g, 1.0 / homogeneous_norm(&g))
            };
            let d = |g: &[f64]| -> f64 { g.iter().zip(&unit).map(|(a, b)| (a - b).powi(2)).sum() };
            assert!(d(&from_unit(&starts[0])) <= d(&from_unit(starts.last().unwrap())) + 1e-12);
        }
        // A reflected problem from the origin has the reflected starts:
        // the same entries, each image reflected.
        let origin = [0.0; 4];
        let starts = atlas.starts(&origin, &x1, 1.0, 2);
        for s in reflections(4) {
            let mirrored = atlas.starts(&origin, &reflect(&x1, &s), 1.0, 2);
            assert_eq!(mirrored.len(), starts.len());
            for (m, a) in mirrored.iter().zip(&starts) {
                assert!(close(&m.costate, &reflect(&a.costate, &s), 1e-15), "{s:?}");
                assert!(close(&m.from, &reflect(&a.from, &s), 1e-15), "{s:?}");
            }
        }
        // No normalised goal at the start itself, nor of another dimension.
        assert!(atlas.starts(&x0, &x0, 1.0, 2).is_empty());
        assert!(atlas.starts(&x0[..3], &x1[..3], 1.0, 2).is_empty());
    }
}
