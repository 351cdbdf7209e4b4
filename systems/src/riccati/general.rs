//! The general solution from one, two or three particular solutions
//! (Theorem 1, teor_reduccion): `g = K h K(t0)^-1` with `h` in the
//! stabiliser of one point (two quadratures), of two points (one
//! quadrature), or `g` the Möbius map of three points (none).

use std::sync::OnceLock;

use nalgebra::{Matrix2, Vector2};

use super::action::{generator, rotation_frame, stabiliser_generator, unit_velocity};
use super::coefficients::{Coefficients, Piece};
use super::paths::ParticularSolution;
use super::points::{Mobius, ProjectivePoint, SEPARATION};
use crate::error::{ParameterError, SystemError};
use crate::gauss::gauss_legendre;

/// Options of the reductions with one or two particular solutions.
#[derive(Clone, Debug, PartialEq)]
pub struct ReductionOptions {
    /// The panel width is at most `max_step / (1 + |A(t)|)` (Frobenius
    /// norm at the start of the panel): the angle a known solution turns
    /// through in a panel is at most about `max_step`. Default `0.25`.
    pub max_step: f64,
    /// When set, each particular solution is checked to solve the equation
    /// at the middle of every panel: the central-difference velocity of its
    /// unit representative against `A u - (u·A u) u`, relative to
    /// `1 + |A|`. Default `Some(1e-6)`.
    pub check_tol: Option<f64>,
}

impl Default for ReductionOptions {
    fn default() -> Self {
        ReductionOptions {
            max_step: 0.25,
            check_tol: Some(1e-6),
        }
    }
}

/// The [`GL_NODES`]-point Gauss–Legendre rule on `[-1, 1]`
/// ([`gauss_legendre`]) with the integration matrix
/// `S[j][k] = ∫_{-1}^{xi_j} l_k` of the Lagrange basis on the nodes.
pub(crate) struct Rule {
    pub(crate) x: Vec<f64>,
    pub(crate) w: Vec<f64>,
    pub(crate) s: Vec<Vec<f64>>,
}

pub(crate) const GL_NODES: usize = 10;

pub(crate) fn rule() -> &'static Rule {
    static RULE: OnceLock<Rule> = OnceLock::new();
    RULE.get_or_init(|| {
        let (x, w) = gauss_legendre(GL_NODES);
        let n = x.len();
        let lagrange = |k: usize, e: f64| -> f64 {
            (0..n)
                .filter(|&i| i != k)
                .map(|i| (e - x[i]) / (x[k] - x[i]))
                .product()
        };
        let s = (0..n)
            .map(|j| {
                let half = 0.5 * (x[j] + 1.0);
                (0..n)
                    .map(|k| {
                        (0..n)
                            .map(|m| half * w[m] * lagrange(k, -1.0 + half * (1.0 + x[m])))
                            .sum()
                    })
                    .collect()
            })
            .collect();
        Rule { x, w, s }
    })
}

/// The general solution `x(t) = Phi(g(t), x0)` of a Riccati equation at
/// given times, with `g(t)` found from one, two or three particular
/// solutions by the reduction theorem (see [`crate::riccati`], "Reduction from
/// particular solutions").
///
/// - [`GeneralSolution::from_one`]: the affine subgroup, two quadratures;
/// - [`GeneralSolution::from_two`]: the diagonal subgroup, one quadrature;
/// - [`GeneralSolution::from_three`]: no quadrature;
/// - [`GeneralSolution::solve`]: `x(t)` for any `x0`;
///   [`GeneralSolution::maps`]: `g(t)` itself.
///
/// # Examples
///
/// `x' = t + x^2 / 2` (no closed form): one particular solution by DOP853
/// in homogeneous coordinates gives every other one by quadratures.
///
/// ```
/// use lie_ode::Options;
/// use lie_systems::riccati::{
///     Coefficients, GeneralSolution, ProjectivePoint, ReductionOptions, integrate_projective,
/// };
///
/// let f = |t: f64| [t, 0.0, 0.5];
/// let b = Coefficients::smooth(&f);
/// let opts = Options { rtol: 1e-12, atol: 1e-14, ..Options::default() };
/// let x1 = integrate_projective(&b, 0.0, ProjectivePoint::affine(0.0).unwrap(), 2.0, &opts).unwrap();
/// let times = [0.5, 1.0, 2.0];
/// let g = GeneralSolution::from_one(&b, &x1, 0.0, &times, &ReductionOptions::default()).unwrap();
/// let x0 = ProjectivePoint::affine(-1.5).unwrap();
/// let direct = integrate_projective(&b, 0.0, x0, 2.0, &opts).unwrap();
/// for (x, t) in g.solve(x0).iter().zip(times) {
///     assert!(x.chordal_distance(&direct.point(t).unwrap()) < 1e-10);
/// }
/// assert_eq!(g.quadratures(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct GeneralSolution {
    t0: f64,
    times: Vec<f64>,
    maps: Vec<Mobius>,
    known: usize,
    panels: usize,
}

pub(crate) fn check_times(t0: f64, times: &[f64]) -> Result<(), SystemError> {
    if let Some(t) = std::iter::once(&t0).chain(times).find(|t| !t.is_finite()) {
        return Err(SystemError::Domain {
            what: "time".into(),
            state: vec![*t],
            constraint: "times must be finite".into(),
        });
    }
    Ok(())
}

fn check_options(opts: &ReductionOptions) -> Result<(), SystemError> {
    let bad = !(opts.max_step.is_finite() && opts.max_step > 0.0)
        || opts.check_tol.is_some_and(|c| !(c.is_finite() && c >= 0.0));
    if bad {
        return Err(ParameterError::ReductionOptions(opts.clone()).into());
    }
    Ok(())
}

/// The point of a particular solution, with a named error.
fn known_point(
    x: &dyn ParticularSolution,
    name: &str,
    t: f64,
) -> Result<ProjectivePoint, SystemError> {
    x.point(t).map_err(|e| SystemError::Domain {
        what: format!("particular solution {name} at t = {t}"),
        state: vec![t],
        constraint: format!("it must be a point of the projective line: {e}"),
    })
}

fn check_distinct(pts: &[(ProjectivePoint, &str)], t: f64) -> Result<f64, SystemError> {
    let mut min = f64::INFINITY;
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            let d = pts[i].0.chordal_distance(&pts[j].0);
            if d.is_nan() || d < SEPARATION {
                return Err(SystemError::Domain {
                    what: format!(
                        "pair of particular solutions ({}, {}) at t = {t}",
                        pts[i].1, pts[j].1
                    ),
                    state: vec![pts[i].0.x(), pts[j].0.x()],
                    constraint: format!(
                        "they must be distinct points of the projective line; they coincide (chordal distance {d:.1e} < {SEPARATION:.0e}), so the superposition formula is singular"
                    ),
                });
            }
            min = min.min(d);
        }
    }
    Ok(min)
}

/// The targets in marching order: those at or after `t0` ascending, then
/// those before it descending, with their indices.
fn marching_order(t0: f64, times: &[f64]) -> [Vec<(usize, f64)>; 2] {
    let mut fwd: Vec<(usize, f64)> = times
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, t)| *t >= t0)
        .collect();
    let mut bwd: Vec<(usize, f64)> = times
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, t)| *t < t0)
        .collect();
    fwd.sort_by(|a, b| a.1.total_cmp(&b.1));
    bwd.sort_by(|a, b| b.1.total_cmp(&a.1));
    [fwd, bwd]
}

/// The defect of a particular solution at `t` (see
/// [`ReductionOptions::check_tol`]).
fn defect_at(
    b: &Coefficients<'_>,
    segment: Option<usize>,
    x: &dyn ParticularSolution,
    name: &str,
    t: f64,
    h: f64,
) -> Result<f64, SystemError> {
    let c = b.eval_on(segment, t)?;
    let a = generator(c);
    let u = known_point(x, name, t)?;
    let (up, _) = known_point(x, name, t + h)?.aligned_with(&u);
    let (um, _) = known_point(x, name, t - h)?.aligned_with(&u);
    let fd = (up.vector() - um.vector()) / (2.0 * h);
    Ok((fd - unit_velocity(&a, &u.vector())).norm() / (1.0 + a.norm()))
}

/// How far `x` is from solving the Riccati equation with coefficients `b`
/// at time `t`: `|u'_fd - (A u - (u·A u) u)| / (1 + |A|)` for the unit
/// representative `u` and its central difference with step `h` (zero up to
/// `O(h^2)` and rounding for a solution).
///
/// # Errors
///
/// Errors of `b` and `x` at `t`, `t ± h`.
pub fn solution_defect(
    b: &Coefficients<'_>,
    x: &impl ParticularSolution,
    t: f64,
    h: f64,
) -> Result<f64, SystemError> {
    defect_at(b, None, x, "x", t, h)
}

/// The state carried along the panels of a reduction with one or two
/// known solutions.
struct Marcher<'s, 'b> {
    b: &'s Coefficients<'b>,
    known: Vec<(&'s dyn ParticularSolution, &'static str)>,
    opts: &'s ReductionOptions,
    panels: usize,
}

impl Marcher<'_, '_> {
    pub(crate) fn check_panel(&self, piece: &Piece, a: f64, h: f64) -> Result<(), SystemError> {
        let Some(tol) = self.opts.check_tol else {
            return Ok(());
        };
        // A central difference needs room: tiny panels (left over before a
        // target or a breakpoint) are not checked.
        if h.abs() < 1e-3 {
            return Ok(());
        }
        let m = a + 0.5 * h;
        let c = self.b.eval_on(piece.segment, m)?;
        let fd = (1e-5 * (1.0 + m.abs()) / (1.0 + generator(c).norm())).min(0.25 * h.abs());
        for &(x, name) in &self.known {
            let d = defect_at(self.b, piece.segment, x, name, m, fd)?;
            if d.is_nan() || d > tol {
                return Err(SystemError::Domain {
                    what: format!("particular solution {name} at t = {m}"),
                    state: vec![known_point(x, name, m)?.x()],
                    constraint: format!(
                        "it must solve x' = b0 + b1 x + b2 x^2: the defect |u' - (A u - (u.Au) u)| / (1 + |A|) is {d:.2e} > {tol:.0e}"
                    ),
                });
            }
        }
        Ok(())
    }

    /// The points of the known solutions at `t`, aligned with `prev`.
    pub(crate) fn aligned(
        &self,
        t: f64,
        prev: &[ProjectivePoint],
    ) -> Result<(Vec<ProjectivePoint>, f64), SystemError> {
        let mut min_cos = 1.0f64;
        let mut out = Vec::with_capacity(self.known.len());
        for (i, &(x, name)) in self.known.iter().enumerate() {
            let (p, c) = known_point(x, name, t)?.aligned_with(&prev[i]);
            min_cos = min_cos.min(c);
            out.push(p);
        }
        Ok((out, min_cos))
    }

    /// The flow of one panel `[a, a + h]` (in the piece's segment) as a
    /// matrix of determinant 1, and the known points at its end.
    pub(crate) fn panel(
        &self,
        piece: &Piece,
        a: f64,
        h: f64,
        ua: &[ProjectivePoint],
        ub: &[ProjectivePoint],
    ) -> Result<Matrix2<f64>, SystemError> {
        let r = rule();
        let n = r.x.len();
        let nodes: Vec<f64> = r.x.iter().map(|xi| a + 0.5 * h * (1.0 + xi)).collect();
        let mut gens = Vec::with_capacity(n);
        // Sign alignment of the representatives along the nodes matters only
        // for the two-point frame (the rotation frame of one point changes
        // by -I, which does not act).
        let mut prev = ua.to_vec();
        for &s in &nodes {
            let c = self.b.eval_on(piece.segment, s)?;
            let a_mat = generator(c);
            let (u, _) = self.aligned(s, &prev)?;
            let (k, k_dot, sub): (Matrix2<f64>, Matrix2<f64>, &[usize]) = if u.len() == 1 {
                let v = u[0].vector();
                let vd = unit_velocity(&a_mat, &v);
                (
                    rotation_frame(&v),
                    Matrix2::from_columns(&[vd, Vector2::new(-vd[1], vd[0])]),
                    &[0, 1],
                )
            } else {
                let (v1, v2) = (u[0].vector(), u[1].vector());
                (
                    Matrix2::from_columns(&[v1, v2]),
                    Matrix2::from_columns(&[
                        unit_velocity(&a_mat, &v1),
                        unit_velocity(&a_mat, &v2),
                    ]),
                    &[1],
                )
            };
            gens.push(stabiliser_generator(c, &k, &k_dot, sub, s)?);
            prev = u;
        }
        let half = 0.5 * h;
        if ua.len() == 1 {
            // h~ = [[d, d I], [0, 1/d]]: L = log d^2 = -∫ c2, I = -∫ c1 e^-L.
            let big_l: f64 = -(0..n).map(|k| r.w[k] * gens[k][1]).sum::<f64>() * half;
            let mut big_i = 0.0;
            for j in 0..n {
                let lj: f64 = -(0..n).map(|k| r.s[j][k] * gens[k][1]).sum::<f64>() * half;
                big_i -= r.w[j] * half * gens[j][0] * (-lj).exp();
            }
            let d = (0.5 * big_l).exp();
            let ht = Matrix2::new(d, d * big_i, 0.0, 1.0 / d);
            let (ka, kb) = (
                rotation_frame(&ua[0].vector()),
                rotation_frame(&ub[0].vector()),
            );
            Ok(kb * ht * ka.transpose())
        } else {
            // h~ = exp(Lambda rho(a2)) = diag(e^(-Lambda/2), e^(Lambda/2)).
            let lambda: f64 = (0..n).map(|k| r.w[k] * gens[k][1]).sum::<f64>() * half;
            let ht = Matrix2::new((-0.5 * lambda).exp(), 0.0, 0.0, (0.5 * lambda).exp());
            let ka = Matrix2::from_columns(&[ua[0].vector(), ua[1].vector()]);
            let kb = Matrix2::from_columns(&[ub[0].vector(), ub[1].vector()]);
            let inv = ka.try_inverse().ok_or_else(|| SystemError::Domain {
                what: format!("pair of particular solutions (x1, x2) at t = {a}"),
                state: vec![ua[0].x(), ua[1].x()],
                constraint: "distinct points (the frame is singular)".into(),
            })?;
            let m = kb * ht * inv;
            let det = m.determinant();
            Ok(m / det.abs().sqrt())
        }
    }

    /// `g(t)` at the targets, marching from `t0`.
    pub(crate) fn run(&mut self, t0: f64, times: &[f64]) -> Result<Vec<Mobius>, SystemError> {
        let mut maps = vec![Mobius::identity(); times.len()];
        let start: Vec<ProjectivePoint> = self
            .known
            .iter()
            .map(|&(x, name)| known_point(x, name, t0))
            .collect::<Result<_, _>>()?;
        let named: Vec<(ProjectivePoint, &str)> = start
            .iter()
            .zip(&self.known)
            .map(|(p, k)| (*p, k.1))
            .collect();
        check_distinct(&named, t0)?;
        for list in marching_order(t0, times) {
            let mut g = Matrix2::identity();
            let mut tc = t0;
            let mut u = start.clone();
            for (idx, target) in list {
                for piece in self.b.pieces(tc, target)? {
                    let mut a = piece.a;
                    let dir = if piece.b >= piece.a { 1.0 } else { -1.0 };
                    while (piece.b - a) * dir > 0.0 {
                        let remaining = piece.b - a;
                        let c = self.b.eval_on(piece.segment, a)?;
                        let mut h = dir * self.opts.max_step / (1.0 + generator(c).norm());
                        if h.abs() >= remaining.abs() * (1.0 - 1e-9) {
                            h = remaining;
                        }
                        // Shrink until the known solutions turn by less than
                        // ~70 degrees over the panel (so that the
                        // representatives are continued with their sign).
                        let mut tries = 0;
                        let (end, ub) = loop {
                            let end = if h == remaining { piece.b } else { a + h };
                            let (ub, min_cos) = self.aligned(end, &u)?;
                            if min_cos >= 0.35 {
                                break (end, ub);
                            }
                            if tries >= 40 {
                                return Err(SystemError::Domain {
                                    what: format!("particular solutions at t = {a}"),
                                    state: u.iter().map(ProjectivePoint::x).collect(),
                                    constraint: format!(
                                        "they must be continuous in t: a known solution jumps between t = {a} and t = {end}"
                                    ),
                                });
                            }
                            h *= 0.5;
                            tries += 1;
                        };
                        let h = end - a;
                        if h.abs() <= 4.0 * f64::EPSILON * a.abs().max(1.0) {
                            return Err(SystemError::Domain {
                                what: format!("the reduction's panel at t = {a}"),
                                state: vec![a, h],
                                constraint: format!(
                                    "a panel must be wider than the floating-point resolution at t (|A(t)| = {:.3e} is too large, or a known solution jumps)",
                                    generator(c).norm()
                                ),
                            });
                        }
                        if u.len() == 2 {
                            let named: Vec<(ProjectivePoint, &str)> =
                                ub.iter().zip(&self.known).map(|(p, k)| (*p, k.1)).collect();
                            check_distinct(&named, end)?;
                        }
                        self.check_panel(&piece, a, h)?;
                        let m = self.panel(&piece, a, h, &u, &ub)?;
                        g = m * g;
                        self.panels += 1;
                        a = end;
                        u = ub;
                    }
                }
                tc = target;
                maps[idx] = Mobius::new(g)?;
            }
        }
        Ok(maps)
    }
}

impl GeneralSolution {
    /// The general solution from one particular solution `x1` (the
    /// reduction to the affine subgroup, two quadratures; see the module
    /// docs), for initial time `t0`, at `times` (either side of `t0`).
    ///
    /// # Errors
    ///
    /// Errors of `b` and `x1` (non-finite coefficients, times outside their
    /// span); [`SystemError::Domain`] when `x1` does not solve the equation
    /// ([`ReductionOptions::check_tol`]); [`ParameterError::ReductionOptions`]
    /// for invalid options.
    pub fn from_one(
        b: &Coefficients<'_>,
        x1: &impl ParticularSolution,
        t0: f64,
        times: &[f64],
        opts: &ReductionOptions,
    ) -> Result<GeneralSolution, SystemError> {
        GeneralSolution::by_reduction(
            b,
            vec![(x1 as &dyn ParticularSolution, "x1")],
            t0,
            times,
            opts,
        )
    }

    /// The reduction to the stabiliser of the `known` solutions (one or
    /// two), marched over `times`.
    pub(crate) fn by_reduction(
        b: &Coefficients<'_>,
        known: Vec<(&dyn ParticularSolution, &'static str)>,
        t0: f64,
        times: &[f64],
        opts: &ReductionOptions,
    ) -> Result<GeneralSolution, SystemError> {
        check_times(t0, times)?;
        check_options(opts)?;
        let n = known.len();
        let mut m = Marcher {
            b,
            known,
            opts,
            panels: 0,
        };
        let maps = m.run(t0, times)?;
        Ok(GeneralSolution {
            t0,
            times: times.to_vec(),
            maps,
            known: n,
            panels: m.panels,
        })
    }

    /// The general solution from two particular solutions (the diagonal
    /// stabiliser, one quadrature; see [`crate::riccati`]).
    ///
    /// # Errors
    ///
    /// As [`GeneralSolution::from_one`], and [`SystemError::Domain`] naming
    /// the pair when `x1` and `x2` coincide.
    pub fn from_two(
        b: &Coefficients<'_>,
        x1: &impl ParticularSolution,
        x2: &impl ParticularSolution,
        t0: f64,
        times: &[f64],
        opts: &ReductionOptions,
    ) -> Result<GeneralSolution, SystemError> {
        let known: Vec<(&dyn ParticularSolution, &str)> = vec![(x1, "x1"), (x2, "x2")];
        GeneralSolution::by_reduction(b, known, t0, times, opts)
    }

    /// The general solution from three particular solutions, with no
    /// quadrature: `g(t)` is the Möbius map sending `x_i(t0)` to `x_i(t)`
    /// ([`Mobius::from_three_points`]); the cross ratio `(x, x1; x2, x3)` is
    /// constant. The coefficients are not needed.
    ///
    /// # Errors
    ///
    /// Errors of the curves, and [`SystemError::Domain`] naming the pair
    /// when two of them coincide (at `t0` or, numerically, later).
    pub fn from_three(
        x1: &impl ParticularSolution,
        x2: &impl ParticularSolution,
        x3: &impl ParticularSolution,
        t0: f64,
        times: &[f64],
    ) -> Result<GeneralSolution, SystemError> {
        check_times(t0, times)?;
        let at = |t: f64| -> Result<[ProjectivePoint; 3], SystemError> {
            let p = [
                known_point(x1, "x1", t)?,
                known_point(x2, "x2", t)?,
                known_point(x3, "x3", t)?,
            ];
            check_distinct(&[(p[0], "x1"), (p[1], "x2"), (p[2], "x3")], t)?;
            Ok(p)
        };
        let start = at(t0)?;
        let maps = times
            .iter()
            .map(|&t| Mobius::from_three_points(start, at(t)?))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(GeneralSolution {
            t0,
            times: times.to_vec(),
            maps,
            known: 3,
            panels: 0,
        })
    }

    /// The initial time.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// `g(t)` at the times (up to sign), `g(t0) = I`.
    pub fn maps(&self) -> &[Mobius] {
        &self.maps
    }

    /// How many particular solutions were used (1, 2 or 3).
    pub fn known(&self) -> usize {
        self.known
    }

    /// The number of quadratures of the reduced equation (2, 1 or 0).
    pub fn quadratures(&self) -> usize {
        3 - self.known
    }

    /// The number of quadrature panels used (0 with three solutions).
    pub fn panels(&self) -> usize {
        self.panels
    }

    /// `x(t) = Phi(g(t), x0)` at the times, for `x(t0) = x0`.
    pub fn solve(&self, x0: ProjectivePoint) -> Vec<ProjectivePoint> {
        self.maps.iter().map(|g| g.apply(x0)).collect()
    }
}
