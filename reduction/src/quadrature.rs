//! Exact integration of Wei–Norman systems by quadratures.

use std::collections::HashMap;
use std::sync::OnceLock;

use lie_core::{CompiledPolys, Poly, Rational, Var};
use lie_groups::{Coordinates, ExactGroup};

use crate::error::ReductionError;
use crate::wei_norman::WeiNorman;

/// The order in which `wn` is integrated one quadrature at a time, or the
/// error naming the first dependency that prevents it (and an adapted order
/// that works, when there is one).
fn integration_order(wn: &WeiNorman) -> Result<Vec<usize>, ReductionError> {
    wn.quadrature_sequence().map_err(|e| {
        let basis = wn.algebra().basis();
        let hint = wn
            .algebra()
            .malcev_order()
            .map(|o| {
                let names: Vec<&str> = o.iter().map(|&i| basis[i].as_str()).collect();
                format!("; the adapted order [{}] is", names.join(","))
            })
            .unwrap_or_default();
        e.into_error(wn.order_names().join(","), hint)
    })
}

/// How many segments [`Propagator::propagate_segments`] evaluates side by
/// side (the lanes of [`CompiledPolys::eval_lanes`]; a power of two).
pub const LANES: usize = 16;

/// Segments [`Propagator::propagate_segments`] gathers at a time (then
/// propagates in [`LANES`] runs): small enough to stay in cache.
const BLOCK: usize = 64 * LANES;

/// The compiled exact solution over one segment of polynomial controls of
/// a fixed degree.
///
/// When each `v_k'` depends only on `v`s found before it (an adapted order
/// always gives this), the system is solved one integral at a time, and for
/// controls that are polynomial on a segment every integral is a
/// polynomial: with `v(s) = v0 + int_0^s v'(σ) dσ` on a segment of local
/// time `s`, the solution is a polynomial `P(v0, c, s)` in `v0`, the
/// control coefficients and `s`. [`Propagator`] derives that polynomial
/// once per control degree, symbolically and exactly; this is the closed
/// form (sol_vs__rb_two_oscil) of the paper, for every nilpotent system
/// ([`Propagator::closed_form`]).
///
/// It does not evaluate `P` whole. Three exact facts factor it:
///
/// - *Through the group.* The solution of `g' g^-1 = -B(t)` from `g(t0)` is
///   `g(t0 + s) = U(s) g(t0)`, with `U` the solution from the identity
///   under the same controls (right translates of solutions are solutions:
///   `(g h)' (g h)^-1 = g' g^-1`). In Wei–Norman coordinates,
///   `g = G(v) = prod exp(-v_a a_a)`, so `v(t0 + s) = Q(P(0, c, s), v(t0))`
///   with `Q` the group product, `G(u) G(w) = G(Q(u, w))`, taken from the
///   exact group law ([`lie_groups::ExactGroup`] in second-kind coordinates,
///   `Q(u, w) = -(x * y)` at `x = -u`, `y = -w`). `P(0, c, s)` has far fewer
///   terms than `P(v0, c, s)`, and `Q` is small.
/// - *Weighted homogeneity.* The coefficient `c_(k,j)` of `s^j` in input `k`
///   enters every iterated integral with `s^(j+1)`, so `P(0, c, s) =
///   U(a)`, `U = P(0, ., 1)`, at the coefficients `a_(k,j) = c_(k,j)
///   s^(j+1)` of the rescaled input `s b_k(s tau)`, `tau` in `[0, 1]`: the
///   time leaves the increment.
/// - *A better basis.* Written in the shifted Legendre basis of the rescaled
///   input, `U` has a third fewer terms again (their orthogonality on
///   `[0, 1]` cancels many of the iterated integrals); the coordinates are
///   linear in the `c_(k,j) s^(j+1)`. The basis whose programs are shorter is
///   used ([`FactoredForm::legendre`]).
///
/// The three pieces, `a(c, s)`, `U(a)` and `Q(u, w)`, are compiled by
/// [`CompiledPolys`] (Horner factoring, shared subexpressions); their
/// exact polynomials are [`Propagator::factored_form`], and substituting
/// them into one another gives [`Propagator::closed_form`] exactly.
/// Propagating through a segment, [`Propagator::propagate_into`], is then
/// three short straight-line programs, with no step size and no error
/// beyond rounding. For many consecutive segments
/// [`Propagator::propagate_segments`] uses associativity as well: it
/// propagates [`LANES`] runs of segments side by side from the identity,
/// one lane each ([`CompiledPolys::eval_lanes`]), and composes the runs at
/// the end; [`Propagator::operation_count`] is what it executes per segment.
/// For the rigid body at control degree 2 that is 107 operations (18 for
/// `a`, 73 for `U`, 16 for `Q`), against 535 for the closed form compiled
/// whole and expanded, 189 factored by Horner.
///
/// When the group has no polynomial law in the Wei–Norman order (a
/// second-kind chart without polynomial inverse), the closed form is
/// compiled and evaluated whole instead ([`Propagator::is_factored`]).
///
/// # Methods
///
/// - [`new`](Self::new): Derives the propagator of `wn` for controls of degree at most `degree` on each segment
/// - [`degree`](Self::degree): The control degree it was derived for
/// - [`compiled`](Self::compiled): The closed form compiled as one map `(v0, c, s) -> v(s)` (the unfactored form; propagation uses it only when [`Propagator::is_factored`] is false), derived on first use
/// - [`is_factored`](Self::is_factored): Whether propagation goes through the group (`v(t0 + s) = Q(U, v(t0))`, see [`Propagator`]); false when the group has no polynomial law in the Wei–Norman order, and the closed form is evaluated whole
/// - [`operation_count`](Self::operation_count): The floating-point operations one segment costs in [`Propagator::propagate_segments`] (the path of long runs and batches): the rescaled coefficients `a(c, s)`, the increment `U(a)` and the group product, each as the factored program the lanes execute ([`CompiledPolys::lane_operation_count`]); or the whole closed form when it is not factored
/// - [`closed_form`](Self::closed_form): The closed form `v(s)` in the start values `w`, the coefficients and `s`, with the variables renamed `w1..wn`, `c<k>_<d>` (input `k`, 1-based basis index, power `d`) and `s`
/// - [`factored_form`](Self::factored_form): The factored closed form that propagation evaluates, exactly (`None` when not factored): substituting `coefficients` into `increment` gives the closed form from `w = 0`, and that into `product` (for `u`) the closed form
/// - [`propagate_into`](Self::propagate_into): `v` after local time `s` from `v0`, with `coefficients[k]` the polynomial of input `k` (at most `degree + 1` entries), into `out`; `input` is a work buffer of [`Propagator::input_len`] values
/// - [`input_len`](Self::input_len): The length of the work buffer of [`Propagator::propagate_into`]
/// - [`propagate_segments`](Self::propagate_segments): `v` after `count` consecutive segments from `v0`, into `out`: `segment(j, c)` writes the coefficients of segment `j` into `c` (every entry; `c[k * (degree + 1) + d]`: input `k`, power `d`, zero above the degree of that input) and returns its duration
/// - [`propagate`](Self::propagate): `v` after local time `s` from `v0` (checked)
/// - [`integrate`](Self::integrate): The exact solution for piecewise-polynomial controls from `v(0) = 0`
///
/// # Examples
///
/// ```
/// use lie_reduction::{Controls, Propagator, WeiNorman};
/// use lie_core::catalogue;
///
/// let wn = WeiNorman::builder(&catalogue::rigid_body()).inputs(&[0, 1]).build().unwrap();
/// let prop = Propagator::new(&wn, 0).unwrap();
/// // b = (1, 1) for one unit of time: v1 = v2 = 1, v3 = 1/2, v4 = int s (s/2 + s) = 1/2.
/// let v = prop.propagate(&[0.0; 4], &[vec![1.0], vec![1.0]], 1.0).unwrap();
/// assert_eq!(v, vec![1.0, 1.0, 0.5, 0.5]);
/// let u = Controls::constant(&[(1.0, vec![1.0, 1.0]), (0.5, vec![-2.0, 0.0])]).unwrap();
/// let sol = prop.integrate(&u).unwrap();
/// assert_eq!(sol.final_v()[0], 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct Propagator {
    pub(crate) degree: usize,
    pub(crate) n: usize,
    pub(crate) inputs: Vec<usize>,
    /// `v(s)` in `(w, c, s)`: `w` the start values, `c[k][d]` the control
    /// coefficients, `s` the local time.
    solution: Vec<Poly>,
    w: Vec<Var>,
    c: Vec<Vec<Var>>,
    s: Var,
    /// The factored form, when the group has polynomial laws in the
    /// Wei–Norman order.
    factored: Option<Factored>,
    /// `solution` compiled as one map `(w, c, s) -> v`, on first use.
    monolithic: OnceLock<CompiledPolys>,
}

/// The exact factored closed form of a [`Propagator`] (see the module
/// docs), from [`Propagator::factored_form`]: `v(t0 + s) = Q(U(a(c, s)),
/// v(t0))`. Variables: `c<k>_<d>` and `s` as in
/// [`Propagator::closed_form`], `a<k>_<i>` the coordinates of the rescaled
/// input `s b_k(s tau)`, `tau` in `[0, 1]`, `u1..un` and `w1..wn` the two
/// arguments of the product.
#[derive(Clone, Debug, PartialEq)]
pub struct FactoredForm {
    /// Whether `a<k>_<i>` are coordinates in the shifted Legendre basis
    /// (`a<k>_<i>` the coefficient of `P_i(tau) / binomial(2i, i)`, so that
    /// `a<k>_<d> = c<k>_<d> s^(d+1)` at the top degree); otherwise in the
    /// monomial basis, `a<k>_<i> = c<k>_<i> s^(i+1)`. The propagator uses
    /// the one whose compiled programs are shorter.
    pub legendre: bool,
    /// `a<k>_<i>` as polynomials in `c<k>_<d>` and `s` (input-major order).
    pub coefficients: Vec<Poly>,
    /// The increment `U = v(s)` from `v(0) = 0`, in the `a<k>_<i>` alone
    /// (the time is scaled out: weighted homogeneity).
    pub increment: Vec<Poly>,
    /// The group product in Wei–Norman coordinates, in `u1..un`, `w1..wn`:
    /// `G(u) G(w) = G(Q(u, w))` for `G(v) = prod exp(-v_a a_a)`, product in
    /// the Wei–Norman order.
    pub product: Vec<Poly>,
}

/// `v(t0 + s) = Q(U(a(c, s)), v(t0))` (see [`Propagator`]), compiled.
#[derive(Clone, Debug)]
struct Factored {
    legendre: bool,
    /// `a` in `(c, s)`, `U` in `a`, `Q` in `(u, w)`.
    coefficients: Vec<Poly>,
    increment: Vec<Poly>,
    product: Vec<Poly>,
    a: Vec<Var>,
    u: Vec<Var>,
    pre: CompiledPolys,
    inc: CompiledPolys,
    prod: CompiledPolys,
}

/// The coefficient of `tau^k` in the shifted Legendre polynomial `P_i`:
/// `(-1)^(i+k) binomial(i, k) binomial(i+k, k)`.
fn legendre_coefficient(i: usize, k: usize) -> Rational {
    if k > i {
        return Rational::ZERO;
    }
    // Exact at any degree (the binomials leave i64 near degree 28).
    let binomial = |n: usize, r: usize| -> Rational {
        (0..r).fold(Rational::ONE, |acc, j| {
            &(&acc * &Rational::from((n - j) as i64)) / &Rational::from((j + 1) as i64)
        })
    };
    let b = &binomial(i, k) * &binomial(i + k, k);
    if (i + k) % 2 == 0 { b } else { -b }
}

impl Factored {
    /// `None` when the group has no polynomial law in this order. The
    /// Legendre basis is tried only when substituting it into the increment
    /// makes at most `limit` terms (before they merge).
    fn new(
        wn: &WeiNorman,
        solution: &[Poly],
        w: &[Var],
        c: &[Vec<Var>],
        s: Var,
        limit: u64,
    ) -> Option<Self> {
        let g = wn.algebra();
        let coords = Coordinates::second_with_order(g, wn.order()).ok()?;
        let group = ExactGroup::new(g, coords).ok()?;
        let n = w.len();
        let u = Var::indexed("__prop_u", n);
        // G(v) = E(-v) with E the second-kind chart of the group, so
        // G(u) G(w) = E(-u) E(-w) = E(x * y at x = -u, y = -w).
        let mut map: HashMap<Var, Poly> = HashMap::new();
        for i in 0..n {
            map.insert(group.x_vars()[i], -Poly::var(u[i]));
            map.insert(group.y_vars()[i], -Poly::var(w[i]));
        }
        let product: Vec<Poly> = group
            .compose_law()
            .iter()
            .map(|p| -p.substitute(&map))
            .collect();
        let uw: Vec<Var> = u.iter().chain(w).copied().collect();
        let prod = CompiledPolys::new(&product, &uw)
            .expect("the group law is a polynomial in both arguments");
        // The increment from the identity, U = P(0, c, 1): by weighted
        // homogeneity (c_(k,j) carries s^(j+1)), P(0, c, s) is U at the
        // coefficients of s b_k(s tau), tau in [0, 1].
        let mut at: HashMap<Var, Poly> = w.iter().map(|&v| (v, Poly::zero())).collect();
        at.insert(s, Poly::one());
        let increment: Vec<Poly> = solution.iter().map(|p| p.substitute(&at)).collect();
        let degree = c.first().map_or(0, |ck| ck.len() - 1);
        let a: Vec<Var> = (0..c.len())
            .flat_map(|k| (0..=degree).map(move |i| Var::new(&format!("__prop_a{k}_{i}"))))
            .collect();
        let mut pre_vars: Vec<Var> = c.iter().flatten().copied().collect();
        pre_vars.push(s);
        let sp = Poly::var(s);
        let compile =
            |legendre: bool| -> Option<(Vec<Poly>, Vec<Poly>, CompiledPolys, CompiledPolys)> {
                let mut coefficients = Vec::new();
                let mut back: HashMap<Var, Poly> = HashMap::new();
                for (k, ck) in c.iter().enumerate() {
                    let scaled: Vec<Poly> = ck
                        .iter()
                        .enumerate()
                        .map(|(j, &v)| &Poly::var(v) * &sp.pow(j as u32 + 1))
                        .collect();
                    for i in 0..=degree {
                        if legendre {
                            // a_i = binomial(2i, i) (2i + 1) int_0^1 beta P_i, with
                            // beta = sum_j c'_j tau^j: the coefficient of
                            // P_i / binomial(2i, i) in beta.
                            let row: Vec<Rational> =
                                (0..=i).map(|m| legendre_coefficient(i, m)).collect();
                            let scale = &row[i] * &Rational::from_integer(2 * i as i64 + 1);
                            let mut p = Poly::zero();
                            for (j, cj) in scaled.iter().enumerate() {
                                let mut moment = Rational::ZERO;
                                for (m, l) in row.iter().enumerate() {
                                    moment = &moment
                                        + &(l / &Rational::from_integer((j + m + 1) as i64));
                                }
                                p.add_scaled(&(&scale * &moment), cj);
                            }
                            coefficients.push(p);
                        } else {
                            coefficients.push(scaled[i].clone());
                        }
                    }
                    // c'_j in terms of a: c'_j = sum_i L_(j,i) / L_(i,i) a_i.
                    for (j, &cv) in ck.iter().enumerate() {
                        let p = if legendre {
                            let mut p = Poly::zero();
                            for i in j..=degree {
                                let f = &legendre_coefficient(i, j) / &legendre_coefficient(i, i);
                                p.add_scaled(&f, &Poly::var(a[k * (degree + 1) + i]));
                            }
                            p
                        } else {
                            Poly::var(a[k * (degree + 1) + j])
                        };
                        back.insert(cv, p);
                    }
                }
                // Each c'_j becomes up to degree + 1 - j terms: the substitution's
                // size before anything merges, checked before it is made.
                let sizes: HashMap<Var, u64> =
                    back.iter().map(|(&v, p)| (v, p.n_terms() as u64)).collect();
                let work = increment.iter().fold(0u64, |acc, p| {
                    acc.saturating_add(step_estimate(p.terms(), &sizes) - 1)
                });
                if legendre && work > limit {
                    return None;
                }
                let inc_polys: Vec<Poly> = increment.iter().map(|p| p.substitute(&back)).collect();
                let pre = CompiledPolys::new(&coefficients, &pre_vars)
                    .expect("the rescaled coefficients are polynomials in their variables");
                let inc = CompiledPolys::new(&inc_polys, &a)
                    .expect("the increment is a polynomial in the coefficients");
                Some((coefficients, inc_polys, pre, inc))
            };
        let mono = compile(false)?;
        let ops = |v: &(Vec<Poly>, Vec<Poly>, CompiledPolys, CompiledPolys)| {
            v.2.lane_operation_count() + v.3.lane_operation_count()
        };
        // At degree 0 the Legendre basis is the monomial one.
        let leg = if degree > 0 { compile(true) } else { None };
        let (legendre, (coefficients, increment, pre, inc)) = match leg {
            Some(leg) if ops(&leg) < ops(&mono) => (true, leg),
            _ => (false, mono),
        };
        Some(Factored {
            legendre,
            coefficients,
            increment,
            product,
            a,
            u,
            pre,
            inc,
            prod,
        })
    }

    /// Registers the lane evaluation needs.
    fn registers(&self) -> usize {
        self.pre
            .scratch_len()
            .max(self.inc.scratch_len())
            .max(self.prod.scratch_len())
    }
}

/// A bound on the terms of `eq` with polynomials of `sizes[v]` terms
/// substituted for its variables `v` (1 for the others): the bounds of the
/// powers of each monomial multiplied, summed, plus one for the start value
/// (saturating). A power `p^e` of a polynomial of `n` terms has at most
/// `binomial(n + e - 1, e)` terms (each is a multiset of `e` terms of `p`).
fn step_estimate<'a>(
    terms: impl Iterator<Item = (&'a lie_core::Monomial, &'a lie_core::Rational)>,
    sizes: &HashMap<Var, u64>,
) -> u64 {
    let mut sum: u64 = 1;
    for (m, _) in terms {
        let mut prod: u64 = 1;
        for &(v, e) in m.pairs() {
            let size = sizes.get(&v).copied().unwrap_or(1);
            prod = prod.saturating_mul(power_terms(size, e));
        }
        sum = sum.saturating_add(prod);
    }
    sum
}

/// `binomial(n + e - 1, e)`, the most terms of the `e`-th power of a
/// polynomial of `n` terms (saturating).
fn power_terms(n: u64, e: u32) -> u64 {
    let n = u128::from(n.max(1));
    let mut acc: u128 = 1;
    for j in 1..=u128::from(e) {
        // acc = binomial(n - 1 + j, j), exact at every step.
        acc = match acc.checked_mul(n - 1 + j) {
            Some(x) => x / j,
            None => return u64::MAX,
        };
        if acc > u128::from(u64::MAX) {
            return u64::MAX;
        }
    }
    acc as u64
}

/// The rational operations of the shifted Legendre basis of `inputs`
/// inputs of degree `degree` (its moments, `(d + 1)^2 (d + 2) / 2` per
/// input; none at degree 0, where it is the monomial basis), saturating.
fn legendre_work(inputs: usize, degree: usize) -> u64 {
    if degree == 0 {
        return 0;
    }
    let d1 = u64::try_from(degree).map_or(u64::MAX, |d| d.saturating_add(1));
    (inputs as u64)
        .saturating_mul(d1.saturating_mul(d1))
        .saturating_mul(d1.saturating_add(1))
        / 2
}

/// [`Propagator::work_estimate`] along the order of integration `seq`.
fn bound_along(wn: &WeiNorman, seq: &[usize], degree: usize) -> u64 {
    let per_input = u64::try_from(degree).map_or(u64::MAX, |d| d.saturating_add(1));
    let mut sizes: HashMap<Var, u64> = wn
        .inputs()
        .iter()
        .map(|&k| (wn.b_vars()[k], per_input))
        .collect();
    let mut total: u64 = 0;
    for &k in seq {
        let bound = step_estimate(wn.equations()[k].terms(), &sizes);
        sizes.insert(wn.v_vars()[k], bound);
        total = total.saturating_add(bound);
    }
    total
}

impl Propagator {
    /// The limit of the exact derivation of a propagator, 3 million, about a
    /// gigabyte of exact polynomials and their compiled forms. It bounds
    /// three things, each checked before the work it stands for:
    ///
    /// - the terms of the closed form: [`Propagator::work_estimate`] before
    ///   any of it is built, or, over it, the real sizes built so far plus
    ///   the bound of the next coordinate before it is derived;
    /// - the rational operations of the shifted Legendre basis, `(d + 1)^2
    ///   (d + 2) / 2` per input at degree `d` (its moments), before any
    ///   derivation (with two inputs, degrees up to 142 pass);
    /// - the terms of the increment rewritten in that basis before they
    ///   merge (each coefficient of degree `j` becomes up to `d + 1 - j`
    ///   terms): over it, the monomial basis is used instead.
    ///
    /// [`Propagator::new`] refuses the first two with
    /// [`ReductionError::WorkLimit`].
    pub const MAX_TERMS: u64 = 3_000_000;

    /// An upper bound on the terms of the closed form of the propagator of
    /// `wn` for controls of degree `degree`, from the equations alone,
    /// before any of it is derived (saturating arithmetic).
    ///
    /// The coordinates are integrated in the order of
    /// [`WeiNorman::quadrature_sequence`]: `v_k = w_k + int_0^s v_k'`,
    /// where `v_k'` is a polynomial in the controls `b_a(s)` (each
    /// `degree + 1` terms) and the coordinates before it. A monomial `v^e
    /// b^f` of `v_k'` gives at most `prod |v_i|^e_i (degree + 1)^f` terms
    /// and the integral no more than its integrand, so the bounds `|v_k|`
    /// follow one from the other, and the estimate is their sum.
    /// [`Propagator::new`] admits an estimate within
    /// [`Propagator::MAX_TERMS`] at once. Over it (the bound stacks
    /// products whose merged terms are far fewer, about `D^k / k!` for `D^k`
    /// at a `k`-th power of one input), [`Propagator::new`] checks each
    /// step on the real sizes of the coordinates already derived, before
    /// deriving it, and refuses as soon as the running total passes the
    /// limit.
    ///
    /// # Errors
    ///
    /// [`ReductionError::NotByQuadratures`] if no order of integration
    /// exists.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::{Propagator, WeiNorman};
    /// use lie_core::catalogue;
    ///
    /// // Heisenberg: v1' = b1 and v2' = b2 give w + int b, 2 terms each
    /// // at degree 0; v3' has the terms b3 and v b, so v3 at most 1 + 1 + 2.
    /// let wn = WeiNorman::builder(&catalogue::heisenberg()).build().unwrap();
    /// assert_eq!(Propagator::work_estimate(&wn, 0).unwrap(), 2 + 2 + 4);
    /// let p = Propagator::new(&wn, 3).unwrap();
    /// let terms: u64 = p.closed_form().iter().map(|v| v.n_terms() as u64).sum();
    /// assert!(terms <= Propagator::work_estimate(&wn, 3).unwrap());
    /// assert!(Propagator::work_estimate(&wn, 2000).unwrap() > Propagator::MAX_TERMS);
    /// ```
    pub fn work_estimate(wn: &WeiNorman, degree: usize) -> Result<u64, ReductionError> {
        Ok(bound_along(wn, &integration_order(wn)?, degree))
    }

    /// Derives the propagator of `wn` for controls of degree at most
    /// `degree` on each segment.
    ///
    /// # Errors
    ///
    /// [`ReductionError::NotByQuadratures`] if no order of integration
    /// exists; [`ReductionError::WorkLimit`] if the closed form could have
    /// more than [`Propagator::MAX_TERMS`] terms (admitted at once when
    /// [`Propagator::work_estimate`] is within it, otherwise each
    /// coordinate's bound from the real sizes before it is checked before it
    /// is derived), or the Legendre basis more rational operations
    /// (checked before any derivation; see [`Propagator::MAX_TERMS`]).
    pub fn new(wn: &WeiNorman, degree: usize) -> Result<Propagator, ReductionError> {
        Propagator::new_within(wn, degree, Propagator::MAX_TERMS)
    }

    /// [`Propagator::new`] with the limit `limit` in place of
    /// [`Propagator::MAX_TERMS`].
    fn new_within(wn: &WeiNorman, degree: usize, limit: u64) -> Result<Propagator, ReductionError> {
        let n = wn.v_vars().len();
        let seq = integration_order(wn)?;
        // The bound from the equations alone admits at once; over the limit
        // (it stacks products that merged terms make smaller), each step is
        // checked on the sizes already derived before it is built.
        let bound = bound_along(wn, &seq, degree);
        let checked = bound > limit;
        let legendre = legendre_work(wn.inputs().len(), degree);
        if legendre > limit {
            return Err(ReductionError::WorkLimit {
                what: format!(
                    "the exact propagator for controls of degree {degree} (the rational operations of the Legendre basis of {} inputs)",
                    wn.inputs().len()
                ),
                requested: legendre,
                limit,
                instead: "use controls of lower degree, more segments of lower degree, or --method direct",
            });
        }
        let w = Var::indexed("__prop_w", n);
        let s = Var::new("__prop_s");
        let inputs = wn.inputs().to_vec();
        let c: Vec<Vec<Var>> = inputs
            .iter()
            .map(|&k| {
                (0..=degree)
                    .map(|d| Var::new(&format!("__prop_c{k}_{d}")))
                    .collect()
            })
            .collect();
        // b_k(s) as polynomials in (c, s).
        let mut subs: HashMap<Var, Poly> = HashMap::new();
        let mut sizes: HashMap<Var, u64> = HashMap::new();
        let per_input = u64::try_from(degree).map_or(u64::MAX, |d| d.saturating_add(1));
        for (idx, &k) in inputs.iter().enumerate() {
            let mut bk = Poly::zero();
            for (d, &cv) in c[idx].iter().enumerate() {
                bk = &bk + &(&Poly::var(cv) * &Poly::var(s).pow(d as u32));
            }
            subs.insert(wn.b_vars()[k], bk);
            sizes.insert(wn.b_vars()[k], per_input);
        }
        let mut solution: Vec<Poly> = vec![Poly::zero(); n];
        // The terms already built.
        let mut built: u64 = 0;
        for &k in &seq {
            if checked {
                let total = built.saturating_add(step_estimate(wn.equations()[k].terms(), &sizes));
                if total > limit {
                    return Err(ReductionError::WorkLimit {
                        what: format!(
                            "the exact propagator for controls of degree {degree} ({} of the Wei-Norman closed form of {n} coordinates, before it is derived)",
                            wn.v_vars()[k].name()
                        ),
                        requested: total,
                        limit,
                        instead: "use controls of lower degree, more segments of lower degree, or --method direct",
                    });
                }
            }
            let integrand = wn.equations()[k].substitute(&subs);
            let vk = &Poly::var(w[k]) + &integrand.integrate(s);
            sizes.insert(wn.v_vars()[k], vk.n_terms() as u64);
            built = built.saturating_add(vk.n_terms() as u64);
            subs.insert(wn.v_vars()[k], vk.clone());
            solution[k] = vk;
        }
        let factored = Factored::new(wn, &solution, &w, &c, s, limit);
        let prop = Propagator {
            degree,
            n,
            inputs,
            solution,
            w,
            c,
            s,
            factored,
            monolithic: OnceLock::new(),
        };
        if prop.factored.is_none() {
            prop.monolithic();
        }
        Ok(prop)
    }

    /// The control degree it was derived for.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The closed form compiled as one map `(v0, c, s) -> v(s)` (the
    /// unfactored form; propagation uses it only when
    /// [`Propagator::is_factored`] is false), derived on first use.
    pub fn compiled(&self) -> &CompiledPolys {
        self.monolithic()
    }

    fn monolithic(&self) -> &CompiledPolys {
        self.monolithic.get_or_init(|| {
            let vars: Vec<Var> = self
                .w
                .iter()
                .chain(self.c.iter().flatten())
                .chain(std::iter::once(&self.s))
                .copied()
                .collect();
            CompiledPolys::new(&self.solution, &vars)
                .expect("the closed form is a polynomial in (w, c, s)")
        })
    }

    /// Whether propagation goes through the group (`v(t0 + s) = Q(U,
    /// v(t0))`, see [`Propagator`]); false when the group has no
    /// polynomial law in the Wei–Norman order, and the closed form is
    /// evaluated whole.
    pub fn is_factored(&self) -> bool {
        self.factored.is_some()
    }

    /// The floating-point operations one segment costs in
    /// [`Propagator::propagate_segments`] (the path of long runs and
    /// batches): the rescaled coefficients `a(c, s)`, the increment `U(a)`
    /// and the group product, each as the factored program the lanes
    /// execute ([`CompiledPolys::lane_operation_count`]); or the whole
    /// closed form when it is not factored. (The composition of the runs
    /// adds `LANES` products per block of up to 1024 segments.)
    /// [`Propagator::propagate_into`] evaluates the same three pieces at one
    /// point, in their expanded forms ([`CompiledPolys::operation_count`]).
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::{Propagator, WeiNorman};
    /// use lie_core::catalogue;
    ///
    /// let wn = WeiNorman::builder(&catalogue::rigid_body()).inputs(&[0, 1]).build().unwrap();
    /// let prop = Propagator::new(&wn, 2).unwrap();
    /// assert!(prop.is_factored());
    /// assert!(prop.operation_count() < prop.compiled().operation_count());
    /// ```
    pub fn operation_count(&self) -> usize {
        match &self.factored {
            Some(f) => {
                f.pre.lane_operation_count()
                    + f.inc.lane_operation_count()
                    + f.prod.lane_operation_count()
            }
            None => self.monolithic().operation_count(),
        }
    }

    fn coefficient_len(&self) -> usize {
        self.inputs.len() * (self.degree + 1)
    }

    fn rename_map(&self) -> HashMap<Var, Var> {
        let mut map = HashMap::new();
        for (i, &w) in self.w.iter().enumerate() {
            map.insert(w, Var::new(&format!("w{}", i + 1)));
        }
        for (idx, &k) in self.inputs.iter().enumerate() {
            for (d, &cv) in self.c[idx].iter().enumerate() {
                map.insert(cv, Var::new(&format!("c{}_{d}", k + 1)));
            }
        }
        map.insert(self.s, Var::new("s"));
        if let Some(f) = &self.factored {
            for (i, &u) in f.u.iter().enumerate() {
                map.insert(u, Var::new(&format!("u{}", i + 1)));
            }
            let d1 = self.degree + 1;
            for (j, &a) in f.a.iter().enumerate() {
                let k = self.inputs[j / d1];
                map.insert(a, Var::new(&format!("a{}_{}", k + 1, j % d1)));
            }
        }
        map
    }

    /// The closed form `v(s)` in the start values `w`, the coefficients and
    /// `s`, with the variables renamed `w1..wn`, `c<k>_<d>` (input `k`,
    /// 1-based basis index, power `d`) and `s`.
    pub fn closed_form(&self) -> Vec<Poly> {
        let map = self.rename_map();
        self.solution.iter().map(|p| p.rename(&map)).collect()
    }

    /// The factored closed form that propagation evaluates, exactly (`None`
    /// when not factored): substituting `coefficients` into `increment`
    /// gives the closed form from `w = 0`, and that into `product` (for
    /// `u`) the closed form.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::{Propagator, WeiNorman};
    /// use lie_core::{catalogue, Poly};
    ///
    /// let wn = WeiNorman::builder(&catalogue::heisenberg()).inputs(&[0, 1]).build().unwrap();
    /// let f = Propagator::new(&wn, 0).unwrap().factored_form().unwrap();
    /// let p = |s: &str| Poly::parse(s).unwrap();
    /// // Constant controls: a<k>_0 = c<k>_0 s, U3 = a1_0 a2_0 / 2.
    /// assert_eq!(f.coefficients[0], p("c1_0*s"));
    /// assert_eq!(f.increment[2], p("a1_0*a2_0/2"));
    /// // exp(-u1 a1) exp(-u2 a2) exp(-u3 a3) exp(-w1 a1) ..., [a1, a2] = a3.
    /// assert_eq!(f.product[2], p("u3 + w3 + u2*w1"));
    /// ```
    pub fn factored_form(&self) -> Option<FactoredForm> {
        let map = self.rename_map();
        let f = self.factored.as_ref()?;
        let rename = |ps: &[Poly]| ps.iter().map(|p| p.rename(&map)).collect();
        Some(FactoredForm {
            legendre: f.legendre,
            coefficients: rename(&f.coefficients),
            increment: rename(&f.increment),
            product: rename(&f.product),
        })
    }

    /// `v` after local time `s` from `v0`, with `coefficients[k]` the
    /// polynomial of input `k` (at most `degree + 1` entries), into `out`;
    /// `input` is a work buffer of [`Propagator::input_len`] values.
    ///
    /// # Panics
    ///
    /// If a slice is too short (use [`Propagator::propagate`] for checked
    /// input).
    #[inline]
    pub fn propagate_into(
        &self,
        v0: &[f64],
        coefficients: &[Vec<f64>],
        s: f64,
        input: &mut [f64],
        out: &mut [f64],
    ) {
        let d1 = self.degree + 1;
        let area = self.coefficient_area(input);
        for (k, chunk) in area.chunks_exact_mut(d1).enumerate() {
            let c = coefficients.get(k).map_or(&[][..], Vec::as_slice);
            for (j, x) in chunk.iter_mut().enumerate() {
                *x = c.get(j).copied().unwrap_or(0.0);
            }
        }
        self.step(v0, s, input, out);
    }

    /// Where [`Propagator::step`] expects the coefficients in `input`.
    #[inline(always)]
    pub(crate) fn coefficient_area<'a>(&self, input: &'a mut [f64]) -> &'a mut [f64] {
        let m = self.coefficient_len();
        match self.factored {
            Some(_) => &mut input[..m],
            None => &mut input[self.n..self.n + m],
        }
    }

    /// One segment from `v0` with the coefficients already in
    /// [`Propagator::coefficient_area`]. Layout of `input`: factored,
    /// `[c, s | a | u | registers]`; else `[v0, c, s | registers]`.
    #[inline(always)]
    pub(crate) fn step(&self, v0: &[f64], s: f64, input: &mut [f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.coefficient_len());
        match &self.factored {
            Some(f) => {
                let (cs, rest) = input.split_at_mut(m + 1);
                let (a, rest) = rest.split_at_mut(m);
                let (u, scratch) = rest.split_at_mut(n);
                cs[m] = s;
                f.pre.eval_into(cs, scratch, a);
                f.inc.eval_into(a, scratch, u);
                f.prod.eval_parts_into(&[u, &v0[..n]], scratch, out);
            }
            None => {
                let (x, scratch) = input.split_at_mut(n + m + 1);
                x[..n].copy_from_slice(&v0[..n]);
                x[n + m] = s;
                self.monolithic().eval_into(x, scratch, out);
            }
        }
    }

    /// The length of the work buffer of [`Propagator::propagate_into`].
    pub fn input_len(&self) -> usize {
        let m = self.coefficient_len();
        match &self.factored {
            Some(f) => 2 * m + 1 + self.n + f.registers(),
            None => self.n + m + 1 + self.monolithic().scratch_len(),
        }
    }

    /// `v` after `count` consecutive segments from `v0`, into `out`:
    /// `segment(j, c)` writes the coefficients of segment `j` into `c`
    /// (every entry; `c[k * (degree + 1) + d]`: input `k`, power `d`, zero
    /// above the degree of that input) and returns its duration.
    ///
    /// Equal to [`Propagator::propagate_into`] segment after segment, up to
    /// rounding, but faster: the segments are read in order, in blocks of
    /// up to 1024; each block is split into [`LANES`] consecutive runs, each
    /// run propagated from the identity in its own lane
    /// ([`CompiledPolys::eval_lanes`]: the programs are read once for all
    /// lanes, and the arithmetic vectorises), and the runs are composed
    /// pairwise (in lanes too), then onto `v`, by the group product, which
    /// is associative. Blocks of fewer
    /// than `2 LANES` segments, and propagators without a factored form, go
    /// segment after segment. No allocation once `work` has grown to this
    /// propagator.
    ///
    /// # Panics
    ///
    /// If `v0` or `out` is shorter than the dimension.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::{PropagationScratch, Propagator, WeiNorman};
    /// use lie_core::catalogue;
    ///
    /// let wn = WeiNorman::builder(&catalogue::rigid_body()).inputs(&[0, 1]).build().unwrap();
    /// let prop = Propagator::new(&wn, 1).unwrap();
    /// // 40 segments of length 1/4 with b1 = 1 - s, b2 = s/2.
    /// let mut work = PropagationScratch::default();
    /// let mut v = [0.0; 4];
    /// prop.propagate_segments(&[0.0; 4], 40, |_, c| {
    ///     c.copy_from_slice(&[1.0, -1.0, 0.0, 0.5]);
    ///     0.25
    /// }, &mut work, &mut v);
    /// // One segment at a time gives the same, up to rounding.
    /// let (mut w, mut next) = (vec![0.0; 4], vec![0.0; 4]);
    /// let mut input = vec![0.0; prop.input_len()];
    /// for _ in 0..40 {
    ///     prop.propagate_into(&w, &[vec![1.0, -1.0], vec![0.0, 0.5]], 0.25, &mut input, &mut next);
    ///     std::mem::swap(&mut w, &mut next);
    /// }
    /// for (a, b) in v.iter().zip(&w) {
    ///     assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
    /// }
    /// ```
    pub fn propagate_segments<F>(
        &self,
        v0: &[f64],
        count: usize,
        mut segment: F,
        work: &mut PropagationScratch,
        out: &mut [f64],
    ) where
        F: FnMut(usize, &mut [f64]) -> f64,
    {
        let (n, m) = (self.n, self.coefficient_len());
        work.fit(self, count);
        let PropagationScratch {
            block,
            input,
            v,
            next,
            lane_pre,
            lane_inc,
            lane_prod,
            lane_acc,
        } = work;
        // A gathered segment: its coefficients, then its duration.
        let width = m + 1;
        v.copy_from_slice(&v0[..n]);
        let mut start = 0;
        while start < count {
            let len = (count - start).min(BLOCK);
            // Gather the block in order (reading the caller's segments
            // sequentially), then propagate it.
            for (j, g) in block.chunks_exact_mut(width).take(len).enumerate() {
                g[m] = segment(start + j, &mut g[..m]);
            }
            let block = &block[..len * width];
            match &self.factored {
                Some(f) if len >= 2 * LANES => {
                    let steps = len.div_ceil(LANES);
                    for a in lane_acc.iter_mut() {
                        *a = [0.0; LANES];
                    }
                    for t in 0..steps {
                        // (c, s) of one segment per lane into the
                        // registers of the first program; each program
                        // writes into the input registers of the next.
                        for l in 0..LANES {
                            let j = l * steps + t;
                            match block.get(j * width..(j + 1) * width) {
                                Some(g) => {
                                    for (c, &x) in lane_pre.iter_mut().zip(g) {
                                        c[l] = x;
                                    }
                                }
                                // Past the end of the last run: the identity.
                                None => {
                                    for c in lane_pre[..width].iter_mut() {
                                        c[l] = 0.0;
                                    }
                                }
                            }
                        }
                        f.pre.eval_lanes_in(lane_pre, &mut lane_inc[..m]);
                        f.inc.eval_lanes_in(lane_inc, &mut lane_prod[..n]);
                        lane_prod[n..2 * n].copy_from_slice(lane_acc);
                        f.prod.eval_lanes_in(lane_prod, lane_acc);
                    }
                    // Compose the runs, R = R_(L-1) ... R_1 R_0, pairwise in
                    // lanes (R_(2i+1) R_(2i) into lane i, and so on), then
                    // v <- R v.
                    let mut runs = LANES;
                    while runs > 1 {
                        runs /= 2;
                        for (x, a) in lane_prod[..n].iter_mut().zip(lane_acc.iter()) {
                            *x = std::array::from_fn(|l| if l < runs { a[2 * l + 1] } else { 0.0 });
                        }
                        for (x, a) in lane_prod[n..2 * n].iter_mut().zip(lane_acc.iter()) {
                            *x = std::array::from_fn(|l| if l < runs { a[2 * l] } else { 0.0 });
                        }
                        f.prod.eval_lanes_in(lane_prod, lane_acc);
                    }
                    let (u, scratch) = input.split_at_mut(n);
                    for (ui, r) in u.iter_mut().zip(lane_acc.iter()) {
                        *ui = r[0];
                    }
                    f.prod.eval_parts_into(&[u, v], scratch, next);
                    std::mem::swap(v, next);
                }
                _ => {
                    // One segment at a time.
                    for g in block.chunks_exact(width) {
                        self.coefficient_area(input).copy_from_slice(&g[..m]);
                        self.step(v, g[m], input, next);
                        std::mem::swap(v, next);
                    }
                }
            }
            start += len;
        }
        out[..n].copy_from_slice(v);
    }

    /// `v` after local time `s` from `v0` (checked).
    ///
    /// # Errors
    ///
    /// [`ReductionError::Dimension`] / [`ReductionError::Controls`] for
    /// wrong sizes, too high a degree or non-finite values.
    pub fn propagate(
        &self,
        v0: &[f64],
        coefficients: &[Vec<f64>],
        s: f64,
    ) -> Result<Vec<f64>, ReductionError> {
        if v0.len() != self.n {
            return Err(ReductionError::Dimension {
                what: "v0".into(),
                expected: self.n,
                got: v0.len(),
            });
        }
        if coefficients.len() != self.inputs.len() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "{} inputs given, the system has {}",
                    coefficients.len(),
                    self.inputs.len()
                ),
            });
        }
        if coefficients.iter().any(|c| c.len() > self.degree + 1) {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!("a control has degree above {}", self.degree),
            });
        }
        if !s.is_finite()
            || v0
                .iter()
                .chain(coefficients.iter().flatten())
                .any(|x| !x.is_finite())
        {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: "non-finite value".into(),
            });
        }
        let mut input = vec![0.0; self.input_len()];
        let mut out = vec![0.0; self.n];
        self.propagate_into(v0, coefficients, s, &mut input, &mut out);
        Ok(out)
    }
}

/// Reusable buffers of [`Propagator::propagate_segments`]: they grow to the
/// largest propagator they serve and are reused without allocation after.
#[derive(Clone, Debug, Default)]
pub struct PropagationScratch {
    block: Vec<f64>,
    input: Vec<f64>,
    v: Vec<f64>,
    next: Vec<f64>,
    /// The registers of the three programs (inputs first) and the lane
    /// accumulators.
    lane_pre: Vec<[f64; LANES]>,
    lane_inc: Vec<[f64; LANES]>,
    lane_prod: Vec<[f64; LANES]>,
    lane_acc: Vec<[f64; LANES]>,
}

impl PropagationScratch {
    /// Sizes the buffers for `count` segments through `p` (no allocation
    /// when they are big enough already).
    fn fit(&mut self, p: &Propagator, count: usize) {
        let (n, m) = (p.n, p.coefficient_len());
        let len = (m + 1) * count.min(BLOCK);
        if self.block.len() < len {
            self.block.resize(len, 0.0);
        }
        self.input.resize(p.input_len(), 0.0);
        self.v.resize(n, 0.0);
        self.next.resize(n, 0.0);
        let (pre, inc, prod) = p.factored.as_ref().map_or((0, 0, 0), |f| {
            (
                f.pre.scratch_len(),
                f.inc.scratch_len(),
                f.prod.scratch_len(),
            )
        });
        self.lane_pre.resize(pre.max(m + 1), [0.0; LANES]);
        self.lane_inc.resize(inc.max(m), [0.0; LANES]);
        self.lane_prod.resize(prod.max(2 * n), [0.0; LANES]);
        self.lane_acc.resize(n, [0.0; LANES]);
    }
}

/// The Wei–Norman system of a [`WeiNorman`] prepared for numeric
/// polynomial quadratures ([`UPoly`](crate::UPoly)) over segments of
/// polynomial controls, in `f64`.
///
/// In an integration order (see [`WeiNorman::quadrature_sequence`]) each
/// `v_k'` is a polynomial in the `v`s found before it and the inputs, so on
/// a segment where input `j` is the polynomial `b_j(s)` of the local time,
/// `v_k(s) = v_k(0) + int_0^s v_k'` is a polynomial in `s` again, computed
/// by products and one integral: no step size, only rounding. Built once
/// (the order found, the equations' monomials read as products of slots
/// with `f64` coefficients, each monomial formed from the longest one
/// before it that divides it: `v_1 b_2`, then `v_1^2 b_2` as `v_1` times
/// it, and so on), it solves any number of segments
/// ([`Quadratures::segment`]) of any degree; the compiled
/// [`Propagator`] does the same for one control degree with the closed
/// form derived symbolically.
///
/// # Examples
///
/// ```
/// use lie_core::catalogue;
/// use lie_reduction::{Quadratures, UPoly, WeiNorman};
///
/// // Heisenberg with inputs a1, a2: v1' = b1, v2' = b2, v3' = -v1 b2 (the
/// // product order's convention), constant controls (1, 2) over s = 1.
/// let wn = WeiNorman::builder(&catalogue::heisenberg()).inputs(&[0, 1]).build().unwrap();
/// let q = Quadratures::new(&wn).unwrap();
/// let v = q.segment(&[0.0; 3], &[UPoly::constant(1.0), UPoly::constant(2.0)]).unwrap();
/// assert!((v[0].eval(1.0) - 1.0).abs() < 1e-15);
/// assert!((v[1].eval(1.0) - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct Quadratures {
    /// The `v` coordinates.
    n: usize,
    /// The basis elements that are inputs, in the order of the controls.
    inputs: Vec<usize>,
    /// The slots: `0..n` the `v`s, `n..2n` the inputs' `b`s, then the
    /// monomials of degree two and more.
    slots: usize,
    /// The steps, in integration order.
    steps: Vec<QuadratureStep>,
}

/// One step of [`Quadratures`]: `v_k' = sum c m`, each monomial `m` a slot
/// (`None` for the constant 1), after the products that form the
/// monomials first needed here (`[dest, a, b]`: slot `dest` is slot `a`
/// times slot `b`).
#[derive(Clone, Debug)]
struct QuadratureStep {
    k: usize,
    products: Vec<[usize; 3]>,
    terms: Vec<(f64, Option<usize>)>,
}

impl Quadratures {
    /// Prepares `wn` for quadratures.
    ///
    /// # Errors
    ///
    /// [`ReductionError::NotByQuadratures`] without an integration order.
    pub fn new(wn: &WeiNorman) -> Result<Quadratures, ReductionError> {
        let order = integration_order(wn)?;
        let vars: Vec<Var> = wn.v_vars().iter().chain(wn.b_vars()).copied().collect();
        let slot = |v: Var| {
            vars.iter()
                .position(|&w| w == v)
                .expect("the Wei–Norman equations are in the v and b variables")
        };
        let n = wn.v_vars().len();
        // Each monomial as its factors, inputs first, then the `v`s in
        // order, each repeated by its exponent; a prefix already formed is
        // a slot (a `v` of a later step is only read once integrated, so
        // the slot holds its final polynomial).
        let mut formed: HashMap<Vec<usize>, usize> = HashMap::new();
        let mut slots = 2 * n;
        let steps = order
            .iter()
            .map(|&k| {
                let mut products = Vec::new();
                let terms = wn.equations()[k]
                    .terms()
                    .map(|(m, c)| {
                        let mut factors: Vec<usize> = m
                            .pairs()
                            .iter()
                            .flat_map(|&(v, e)| std::iter::repeat_n(slot(v), e as usize))
                            .collect();
                        factors.sort_by_key(|&f| (f < n, f));
                        let mut at: Option<usize> = None;
                        for j in 0..factors.len() {
                            at = Some(match (formed.get(&factors[..=j]), at) {
                                (Some(&done), _) => done,
                                (None, None) => factors[0],
                                (None, Some(prefix)) => {
                                    products.push([slots, prefix, factors[j]]);
                                    formed.insert(factors[..=j].to_vec(), slots);
                                    slots += 1;
                                    slots - 1
                                }
                            });
                        }
                        (c.to_f64(), at)
                    })
                    .collect();
                QuadratureStep { k, products, terms }
            })
            .collect();
        Ok(Quadratures {
            n,
            inputs: wn.inputs().to_vec(),
            slots,
            steps,
        })
    }

    /// The largest [`Quadratures::work_estimate`] of a segment that
    /// [`Quadratures::segment`] solves (about a fifth of a second).
    pub const MAX_WORK: u64 = 200_000_000;

    /// The coefficient products (multiply-adds) of [`Quadratures::segment`]
    /// for inputs of the polynomial degrees `degrees` (in the order of the
    /// controls): the products that form the monomials, counted on the
    /// degrees they build, and the terms' coefficients times their
    /// monomials, in the integration order (saturating; a degree beyond
    /// `degrees` counts as 0).
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::catalogue;
    /// use lie_reduction::{Quadratures, WeiNorman};
    ///
    /// let wn = WeiNorman::builder(&catalogue::heisenberg()).inputs(&[0, 1]).build().unwrap();
    /// let q = Quadratures::new(&wn).unwrap();
    /// // v3' = -v1 b2: (d + 2) (d + 1) products, and the constant times v1.
    /// assert!(q.work_estimate(&[3, 3]) >= 5 * 4);
    /// assert!(q.work_estimate(&[3000, 3000]) > q.work_estimate(&[3, 3]));
    /// ```
    pub fn work_estimate(&self, degrees: &[usize]) -> u64 {
        let n = self.n;
        // The number of coefficients of each slot's polynomial.
        let mut len = vec![0u64; self.slots];
        for (idx, &k) in self.inputs.iter().enumerate() {
            len[n + k] = degrees.get(idx).map_or(1, |&d| d as u64 + 1);
        }
        let mut work = 0u64;
        for step in &self.steps {
            for &[d, a, b] in &step.products {
                work = work.saturating_add(len[a].saturating_mul(len[b]));
                len[d] = (len[a] + len[b]).saturating_sub(1);
            }
            let mut rate = 0u64;
            for &(_, m) in &step.terms {
                let l = m.map_or(1, |m| len[m]);
                work = work.saturating_add(l);
                rate = rate.max(l);
            }
            len[step.k] = rate.saturating_add(1);
        }
        work
    }

    /// Solves the system over one segment: from `v0`, with input `j` equal
    /// to the polynomial `controls[j]` in the local time, `v(s)` as
    /// polynomials in `s`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Dimension`] / [`ReductionError::Controls`] for sizes
    /// that do not fit, [`ReductionError::WorkLimit`] for inputs whose
    /// [`Quadratures::work_estimate`] exceeds [`Quadratures::MAX_WORK`]
    /// (before any product).
    pub fn segment(
        &self,
        v0: &[f64],
        controls: &[crate::upoly::UPoly],
    ) -> Result<Vec<crate::upoly::UPoly>, ReductionError> {
        use crate::upoly::UPoly;
        let n = self.n;
        if v0.len() != n {
            return Err(ReductionError::Dimension {
                what: "v0".into(),
                expected: n,
                got: v0.len(),
            });
        }
        if controls.len() != self.inputs.len() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "{} inputs given, the system has {}",
                    controls.len(),
                    self.inputs.len()
                ),
            });
        }
        let degrees: Vec<usize> = controls.iter().map(UPoly::degree).collect();
        let work = self.work_estimate(&degrees);
        if work > Self::MAX_WORK {
            return Err(ReductionError::WorkLimit {
                what: format!(
                    "the polynomial quadratures of a segment with inputs of degree {} (coefficient products)",
                    degrees.iter().max().unwrap_or(&0)
                ),
                requested: work,
                limit: Self::MAX_WORK,
                instead: "use controls of lower degree, more segments of lower degree, or --method direct",
            });
        }
        let mut values = vec![UPoly::default(); self.slots];
        for (idx, &k) in self.inputs.iter().enumerate() {
            values[n + k] = controls[idx].clone();
        }
        for step in &self.steps {
            for &[d, a, b] in &step.products {
                values[d] = values[a].mul(&values[b]);
            }
            // The rate's coefficients, summed term by term.
            let len = step
                .terms
                .iter()
                .map(|&(_, m)| m.map_or(1, |m| values[m].coeffs().len()))
                .max()
                .unwrap_or(0);
            let mut rate = vec![0.0; len];
            for &(c, m) in &step.terms {
                match m {
                    None => rate[0] += c,
                    Some(m) => {
                        for (r, x) in rate.iter_mut().zip(values[m].coeffs()) {
                            *r += c * x;
                        }
                    }
                }
            }
            values[step.k] = UPoly::new(rate).integrate_from(v0[step.k]);
        }
        values.truncate(n);
        Ok(values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::upoly::UPoly;
    use lie_core::catalogue;

    /// The Wei–Norman system of the catalogue's algebra `name` with its
    /// first two basis elements as the inputs.
    fn two_inputs(name: &str) -> WeiNorman {
        WeiNorman::builder(&catalogue::by_name(name).unwrap())
            .inputs(&[0, 1])
            .build()
            .unwrap()
    }

    /// Quadratures of a high degree solve, beyond their work limit they are
    /// refused before any product, with what to do instead; the estimate
    /// grows with the degree as the products do (`chained:10`: `v_k` of
    /// degree about `k (d + 1)`).
    #[test]
    fn quadratures_beyond_their_work_limit_are_refused() {
        let wn = two_inputs("chained:10");
        let q = Quadratures::new(&wn).unwrap();
        let of = |d: usize| vec![UPoly::new(vec![0.01; d + 1]); 2];
        let v = q.segment(&[0.0; 10], &of(200)).unwrap();
        assert!(v.iter().all(|p| p.eval(1.0).is_finite()));
        let (w200, w400) = (q.work_estimate(&[200, 200]), q.work_estimate(&[400, 400]));
        assert!(w400 > 3 * w200, "{w200} {w400}");
        assert!(w200 < Quadratures::MAX_WORK);
        match q.segment(&[0.0; 10], &of(5000)) {
            Err(
                e @ ReductionError::WorkLimit {
                    requested, limit, ..
                },
            ) => {
                assert!(requested > limit, "{requested} {limit}");
                assert!(e.to_string().contains("--method direct"), "{e}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_propagator_limit_admits_by_its_bound_then_by_the_real_sizes() {
        // chained:6 from its chained inputs: the powers of v1 are bounded
        // by multisets of its terms, and the bound is the closed form's size.
        let wn = two_inputs("chained:6");
        let p = Propagator::new_within(&wn, 3, 514).unwrap();
        let terms: u64 = p.closed_form().iter().map(|v| v.n_terms() as u64).sum();
        assert_eq!(
            (Propagator::work_estimate(&wn, 3).unwrap(), terms),
            (514, 514)
        );
        // Free nilpotent of rank 4: products of different coordinates merge,
        // the bound (404) is over the real size (318). Refused by the bound
        // alone, admitted by the real sizes, step by step.
        let wn = two_inputs("free-nilpotent:2,4");
        let e = Propagator::work_estimate(&wn, 2).unwrap();
        let p = Propagator::new_within(&wn, 2, e - 1).unwrap();
        let terms: u64 = p.closed_form().iter().map(|v| v.n_terms() as u64).sum();
        assert_eq!((e, terms), (404, 318));
        // Under the real size: refused, naming the coordinate not derived.
        let err = Propagator::new_within(&wn, 2, terms - 1).unwrap_err();
        assert!(
            matches!(err, ReductionError::WorkLimit { requested, limit, .. } if requested > limit && limit == terms - 1),
            "{err}"
        );
        assert!(err.to_string().contains("before it is derived"), "{err}");
        // Degree 1000 is refused before any derivation by the Legendre
        // basis's rational operations, a billion (the closed form's bound, at
        // half a billion terms, would be too).
        for name in ["chained:4", "heisenberg"] {
            let wn = two_inputs(name);
            let err = Propagator::new(&wn, 1000).unwrap_err();
            assert!(
                matches!(err, ReductionError::WorkLimit { requested, .. } if requested == 2 * 1001 * 1001 * 1002 / 2),
                "{err}"
            );
            assert!(err.to_string().contains("Legendre"), "{err}");
            assert!(err.to_string().contains("--method direct"), "{err}");
            // A moderate degree runs, in the Legendre basis.
            let p = Propagator::new(&wn, 12).unwrap();
            assert!(p.factored_form().unwrap().legendre, "{name}");
        }
        let wn = two_inputs("chained:4");
        let big = Propagator::work_estimate(&wn, 1000).unwrap();
        assert_eq!(big, 2 * 1002 + 1_003_003 + 1 + 1001 * 502_503);
        // Rewriting the rigid body's increment in the Legendre basis makes
        // more terms than its closed form has (100): at that limit the
        // monomial basis is used.
        let wn = two_inputs("rigid-body");
        assert_eq!(Propagator::work_estimate(&wn, 2).unwrap(), 100);
        let p = Propagator::new_within(&wn, 2, 100).unwrap();
        assert!(!p.factored_form().unwrap().legendre);
        assert!(
            Propagator::new(&wn, 2)
                .unwrap()
                .factored_form()
                .unwrap()
                .legendre
        );
        assert_eq!(legendre_work(2, 142), 2_944_656);
        assert!(legendre_work(2, 143) > Propagator::MAX_TERMS);
        // A degree past u64: saturated, still the error.
        assert_eq!(
            Propagator::work_estimate(&wn, usize::MAX).unwrap(),
            u64::MAX
        );
        assert_eq!(power_terms(u64::MAX, 3), u64::MAX);
        assert_eq!(power_terms(5, 4), 70);
    }

    #[test]
    fn operation_counts_of_the_module_docs() {
        let wn = two_inputs("rigid-body");
        let prop = Propagator::new(&wn, 2).unwrap();
        let f = prop.factored.as_ref().unwrap();
        let counts = [
            f.pre.lane_operation_count(),
            f.inc.lane_operation_count(),
            f.prod.lane_operation_count(),
        ];
        assert_eq!(counts, [18, 73, 16]);
        assert_eq!(prop.operation_count(), 107);
        assert!(f.legendre);
        assert_eq!(prop.compiled().operation_count(), 535);
        assert_eq!(prop.compiled().lane_operation_count(), 189);
    }

    /// `chained:5`'s monomials `v_1 b_2`, `v_1^2 b_2`, `v_1^3 b_2` are each
    /// formed from the one before: `(d + 1)(d + 2)` products for the
    /// first, then `2 (d + 1)(d + 2)` and `3 (d + 1)(d + 2)` for inputs of
    /// degree `d` (`v_1` has `d + 2` coefficients, `v_1^j b_2` has `(j +
    /// 1)(d + 1)`), and the coefficients times the five monomials `b_1`,
    /// `b_2` and those three `11 (d + 1)`: `(d + 1)(6 d + 23)` in all, 2
    /// 023 at degree 16 (each monomial formed from scratch after its
    /// coefficient took 3 151).
    #[test]
    fn a_monomial_is_formed_from_the_one_it_extends() {
        let wn = two_inputs("chained:5");
        let q = Quadratures::new(&wn).unwrap();
        for d in [0u64, 1, 7, 16] {
            let work = q.work_estimate(&[d as usize, d as usize]);
            assert_eq!(work, (d + 1) * (6 * d + 23), "degree {d}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

        /// The quadratures of a segment, their monomials formed from one
        /// another, are the compiled closed form's endpoint on random
        /// starts and cubic controls of `chained:5` (monomials that extend
        /// one another) and the rigid body.
        #[test]
        fn numeric_quadratures_are_the_closed_form_on_random_segments(
            chained in proptest::bool::ANY,
            v0 in proptest::collection::vec(-1.0..1.0f64, 5),
            c in proptest::collection::vec(proptest::collection::vec(-2.0..2.0f64, 4), 2),
            s in 0.05..1.0f64,
        ) {
            let wn = two_inputs(if chained { "chained:5" } else { "rigid-body" });
            let n = wn.v_vars().len();
            let v0 = &v0[..n];
            let exact = Propagator::new(&wn, 3).unwrap().propagate(v0, &c, s).unwrap();
            let q = Quadratures::new(&wn).unwrap();
            let polys = q
                .segment(v0, &[UPoly::new(c[0].clone()), UPoly::new(c[1].clone())])
                .unwrap();
            for (e, p) in exact.iter().zip(&polys) {
                proptest::prop_assert!(
                    (e - p.eval(s)).abs() <= 1e-13 * (1.0 + e.abs()),
                    "{} vs {}", e, p.eval(s)
                );
            }
        }
    }

    #[test]
    fn numeric_quadratures_agree_with_the_compiled_closed_form() {
        let wn = two_inputs("rigid-body");
        let prop = Propagator::new(&wn, 2).unwrap();
        let v0 = [0.25, -0.5, 1.0, 2.0];
        let c = [vec![1.0, -0.5, 0.25], vec![-0.75, 0.5, 1.5]];
        let exact = prop.propagate(&v0, &c, 0.8).unwrap();
        let q = Quadratures::new(&wn).unwrap();
        let polys = q
            .segment(&v0, &[UPoly::new(c[0].clone()), UPoly::new(c[1].clone())])
            .unwrap();
        for (e, p) in exact.iter().zip(&polys) {
            assert!((e - p.eval(0.8)).abs() < 1e-14, "{e} vs {}", p.eval(0.8));
        }
        assert!(q.segment(&v0, &[UPoly::new(vec![1.0])]).is_err());
        assert!(q.segment(&v0[..3], &[UPoly::new(vec![1.0])]).is_err());
    }
}
