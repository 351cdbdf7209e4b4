//! Normal extremals of the minimum-energy problem: the Hamiltonian flow of
//! `H = 1/2 sum_i <p, X_i(x)>^2` on the cotangent bundle of the state space,
//! integrated by Taylor series to rounding or, cheaply for the shooting, by
//! classical Runge–Kutta with its exact discrete variational Jacobian (the
//! Taylor flow above [`MAX_RK_STEPS`] steps), and the momentum
//! `mu_a = <p, X_a(x)>` it induces on the dual of the algebra. The field
//! is compiled expanded or factored by the controls, `x' = sum_i u_i
//! X_i(x)`, `p' = -sum_i u_i du_i/dx` ([`factored_field`]), whichever
//! takes fewer products with its variational equations.

use lie_core::{CompiledPolys, Poly, Rational, Var};
use lie_homogeneous::VectorField;
use lie_reduction::UPoly;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use nalgebra::DMatrix;

use super::taylor::{Factored, TaylorOde, TaylorStep};
use crate::gauss::unit_rule;

/// How [`HamiltonianFlow::endpoint`] and
/// [`HamiltonianFlow::endpoint_jacobian`] integrate the flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Integrator {
    /// Taylor series to the shooting's accuracy.
    Taylor,
    /// Taylor series to rounding (the polish of the last stage's root, so
    /// that the returned extremal, integrated to rounding too, reaches the
    /// same endpoint).
    Rounding,
    /// That many steps of the classical Runge–Kutta method.
    RungeKutta(usize),
}

impl Integrator {
    /// The cheap flow at the step count of [`HamiltonianFlow::rk_steps`],
    /// the Taylor flow where there is none.
    pub(crate) fn cheap(steps: Option<usize>) -> Self {
        steps.map_or(Integrator::Taylor, Integrator::RungeKutta)
    }
}
use crate::lie_system::LieSystem;
use crate::state::max_abs;
use crate::{ControlSegment, Controls, Input, InputKind};

/// The series degree of the extremal flow: inside the shooting, in its
/// polish to rounding and in the returned extremal, whose polynomial
/// controls have this degree on each segment. (Degree 10 for the returned
/// extremal, as it was, takes four times as many steps to rounding, and
/// its exact propagation over those segments costs more than over the
/// fewer segments of degree 16: an easy rigid-body solve spent 12.2 M
/// instructions at degree 10, 8.6 M at 16. Since the variational columns
/// run as lanes and the quadratures share their monomials, 24 takes
/// fewer instructions than 16 on every system, the steps longer by more
/// than their series cost: a median `chained:5` pair's three solves
/// 83.0 M at 12, 66.3 M at 16, 62.2 M at 20, 61.9 M at 24, 62.6 M at 28.)
pub(crate) const ORDER: usize = 24;

/// The relative accuracy of the flow inside the shooting (the endpoint
/// map and its Jacobian); the returned extremal is integrated to rounding
/// and corrected on the exact endpoint.
const SHOOTING_TOLERANCE: f64 = 1e-11;

/// Steps beyond which the shooting abandons an iterate (a runaway
/// momentum).
const SHOOTING_STEPS: usize = 120;

/// Steps beyond which the flow to rounding (the polish, the returned
/// extremal) abandons an iterate: the step scales as the tolerance to the
/// power one over [`ORDER`], so an extremal the shooting integrates in
/// [`SHOOTING_STEPS`] steps takes about `(1e-11 / 1e-16)^(1/24) = 1.6`
/// times as many.
const ROUNDING_STEPS: usize = 3 * SHOOTING_STEPS;

/// Runge–Kutta steps beyond which the continuation's cheap flow gives way
/// to the Taylor series.
const MAX_RK_STEPS: usize = 1024;

/// The relative accuracy of the continuation's cheap (Runge–Kutta) flow.
pub(crate) const CHEAP_TOLERANCE: f64 = 1e-5;

/// [`HamiltonianFlow::rk_steps`] takes `2 N` steps without integrating
/// `4 N` when `N` and `2 N` agree to this many times the tolerance: the
/// classical Runge–Kutta method's error falls sixteen-fold per doubling,
/// so `2 N` and `4 N` would agree to about half the tolerance.
const PREDICTED_AGREEMENT: f64 = 8.0;

/// The majorant of a polynomial `f = sum_m a_m x^m` about a point `x0`:
/// `M(R) = sum_m |a_m| prod_j (|x0_j| + R)^(m_j)`, which bounds `|f(x)|`
/// on the box `|x - x0| <= R` (max norm) and increases with `R`.
#[derive(Clone, Debug)]
struct Majorant {
    /// `(|a_m|, [(j, m_j)])` per term.
    terms: Vec<(f64, Vec<(usize, i32)>)>,
}

impl Majorant {
    /// The majorant of `f`, a polynomial in `x`.
    fn of(f: &Poly, x: &[Var]) -> Majorant {
        let index = |v: Var| {
            x.iter()
                .position(|&w| w == v)
                .expect("the input fields are polynomials in the state variables")
        };
        let terms = f
            .terms()
            .map(|(m, a)| {
                let powers = m
                    .pairs()
                    .iter()
                    .map(|&(v, e)| (index(v), e as i32))
                    .collect();
                (a.to_f64().abs(), powers)
            })
            .collect();
        Majorant { terms }
    }

    /// `M(R)` about `x0`.
    fn at(&self, x0: &[f64], r: f64) -> f64 {
        self.terms
            .iter()
            .map(|(a, powers)| {
                powers
                    .iter()
                    .fold(*a, |acc, &(j, e)| acc * (x0[j].abs() + r).powi(e))
            })
            .sum()
    }
}

/// The Hamiltonian flow of the normal extremals of a Lie system.
#[derive(Debug)]
pub(crate) struct HamiltonianFlow {
    n: usize,
    k: usize,
    x: Vec<Var>,
    /// The input fields' components, `fields[i][l] = X_i^l`.
    fields: Vec<Vec<Poly>>,
    /// Their majorants, `majorants[i][l]` that of `X_i^l`
    /// ([`HamiltonianFlow::reachable`]).
    majorants: Vec<Vec<Majorant>>,
    /// Whether an input field depends on the coordinate.
    depends: Vec<bool>,
    /// The same compiled, `X_i^l` the output `i n + l`.
    inputs: CompiledPolys,
    /// The basis of the closure (inputs first), for the momentum.
    basis: Vec<VectorField>,
    /// The flow to [`SHOOTING_TOLERANCE`].
    coarse: TaylorOde,
    /// The same series to rounding ([`Integrator::Rounding`], and the
    /// returned extremal's).
    fine: TaylorOde,
    /// The adjoint transports derived so far, by input degree.
    transports: Mutex<HashMap<usize, Arc<TaylorOde>>>,
    /// The flow with its variational equations in the initial costate:
    /// `(x, p, W)`, `W = d(x, p)/dp0` (`2n x n`, row-major), `W' = DF W`.
    variational: TaylorOde,
    /// The same to rounding ([`Integrator::Rounding`]).
    fine_variational: TaylorOde,
    /// For a system in chained form (`X_1 = d_1 + x_2 d_3 + .. +
    /// x_(n-1) d_n`, `X_2 = d_2`), the structure constant `c` of
    /// `[a_1, a_2] = c a_3`.
    chained: Option<f64>,
    /// The planar base of each coordinate, where it has one (see
    /// [`HamiltonianFlow::winding_bound`]).
    planar: Vec<Option<PlanarBase>>,
}

/// `Some(c)` when `system` is in chained form with `[a_1, a_2] = c a_3`
/// (see [`HamiltonianFlow`]).
fn chained_form(system: &LieSystem, x: &[Var], fields: &[Vec<Poly>]) -> Option<f64> {
    let n = x.len();
    if fields.len() != 2 || n < 3 {
        return None;
    }
    let first = (0..n).all(|l| {
        fields[0][l]
            == match l {
                0 => Poly::one(),
                1 => Poly::zero(),
                _ => Poly::var(x[l - 1]),
            }
    });
    let second = (0..n).all(|l| fields[1][l] == if l == 1 { Poly::one() } else { Poly::zero() });
    let alg = system.algebra();
    let d = alg.dim();
    let only_third = (0..d).all(|b| b == 2 || alg.structure_constant(0, 1, b).to_f64() == 0.0);
    let c = alg.structure_constant(0, 1, 2).to_f64();
    (first && second && only_third && c != 0.0).then_some(c)
}

/// The planar base of a periodic coordinate `x_c`, the part of
/// [`HamiltonianFlow::winding_bound`] that depends on the system and `c`
/// alone: the other two coordinates `y = (x_l1, x_l2)`, moved by the two
/// inputs through a constant signed permutation `M` (`X_i^(l_j) = M_ij`),
/// the one-form `omega = Q_1 dy_1 + Q_2 dy_2` with `x_c' = Q_1 y_1' + Q_2
/// y_2'` (`Q_j = sum_i M_ij X_i^c`, as `u = M y'`, `M` orthogonal), and
/// `g = dQ_2/dy_1 - dQ_1/dy_2` (`d omega = g dy_1 dy_2`).
#[derive(Debug)]
struct PlanarBase {
    /// The base coordinates `l1 < l2`.
    base: [usize; 2],
    /// Their variables `y_1, y_2`.
    y: [Var; 2],
    /// `Q_1, Q_2`: polynomials in `y` alone, of degree at most `2
    /// CHORD_POINTS - 1` (the chord integral is exact).
    q: [Poly; 2],
    /// `g = dQ_2/dy_1 - dQ_1/dy_2`.
    g: Poly,
}

impl PlanarBase {
    /// The planar base of `x_c` for the input `fields` on the coordinates
    /// `x`: `None` unless there are two inputs and three coordinates, no
    /// field depends on `x_c`, the base components form a constant signed
    /// permutation, and `Q_1, Q_2` are polynomials in the base alone of
    /// degree at most `2 CHORD_POINTS - 1`.
    fn of(x: &[Var], fields: &[Vec<Poly>], c: usize) -> Option<PlanarBase> {
        if x.len() != 3 || fields.len() != 2 {
            return None;
        }
        let xc = x[c];
        if fields.iter().flatten().any(|f| f.contains_var(xc)) {
            return None;
        }
        let mut others = (0..3).filter(|&l| l != c);
        let base = [others.next()?, others.next()?];
        // m[i][j] = X_i^(l_j): a signed permutation, constant.
        let mut m = [[0.0f64; 2]; 2];
        for i in 0..2 {
            for (j, &l) in base.iter().enumerate() {
                m[i][j] = fields[i][l].as_constant()?.to_f64();
            }
        }
        let perm = |row: [f64; 2]| {
            row.iter().filter(|v| v.abs() == 1.0).count() == 1
                && row.iter().filter(|v| **v == 0.0).count() == 1
        };
        let columns = [[m[0][0], m[1][0]], [m[0][1], m[1][1]]];
        if !(m.iter().all(|r| perm(*r)) && columns.iter().all(|col| perm(*col))) {
            return None;
        }
        // u = M v for the base velocity v (M orthogonal), so x_c' = sum_j
        // v_j Q_j with Q_j = sum_i M_ij X_i^c.
        let q: [Poly; 2] = std::array::from_fn(|j| {
            (0..2)
                .map(|i| fields[i][c].scale(&Rational::from_integer(m[i][j] as i64)))
                .sum()
        });
        let (v1, v2) = (x[base[0]], x[base[1]]);
        // `omega`'s coefficients on the base alone (a field with a
        // parameter or a foreign variable is no planar base).
        if q.iter().any(|p| {
            p.degree().unwrap_or(0) > 2 * CHORD_POINTS as u32 - 1
                || p.variables().iter().any(|&v| v != v1 && v != v2)
        }) {
            return None;
        }
        let g = &q[1].derivative(v1) - &q[0].derivative(v2);
        Some(PlanarBase {
            base,
            y: [v1, v2],
            q,
            g,
        })
    }
}

/// A normal extremal: the Taylor steps of the flow from `(x0, p0)`.
#[derive(Clone, Debug)]
pub(crate) struct Extremal {
    pub steps: Vec<TaylorStep>,
}

/// `<p, X>` for a field `X` as a polynomial in `(x, p)`.
fn pairing(p: &[Var], field: &[Poly]) -> Poly {
    field.iter().zip(p).map(|(c, &pv)| c * &Poly::var(pv)).sum()
}

/// The Hamiltonian `H = 1/2 sum_i u_i^2`, `u_i = <p, X_i(x)>`, of a Lie
/// system, symbolically.
pub(crate) struct Hamiltonian {
    pub x: Vec<Var>,
    pub p: Vec<Var>,
    pub u: Vec<Poly>,
    pub h: Poly,
}

impl Hamiltonian {
    pub(crate) fn of(system: &LieSystem) -> Hamiltonian {
        let x = system.state().to_vec();
        let p: Vec<Var> = x
            .iter()
            .map(|v| Var::new(&format!("__p_{}", v.name())))
            .collect();
        let u: Vec<Poly> = system
            .input_polynomials()
            .iter()
            .map(|f| pairing(&p, f))
            .collect();
        let half = Rational::new(1, 2);
        let h: Poly = u.iter().map(|ui| (ui * ui).scale(&half)).sum();
        Hamiltonian { x, p, u, h }
    }
}

impl HamiltonianFlow {
    /// The flow of `system` (its input fields are the first `k` fields of
    /// the closure).
    pub(crate) fn new(system: &LieSystem) -> HamiltonianFlow {
        let ham = Hamiltonian::of(system);
        let n = ham.x.len();
        let k = system.n_inputs();
        let basis = system.closure().fields.clone();
        let fields: Vec<Vec<Poly>> = system.input_polynomials().to_vec();
        // The flow and its variational equations compiled from the form
        // of the field whose two programs take fewer products together
        // (the factored one for the chained form, the expanded one for
        // the rigid body, whose fields' quadratic terms leave factors of
        // several terms); one form for both, so that the variational
        // flow's `z` is the flow's to the bit (the Runge–Kutta Jacobian is
        // the exact derivative of the endpoint it corrects).
        let vars: Vec<Var> = ham.x.iter().chain(&ham.p).copied().collect();
        let [coarse, variational] = hamiltonian_fields(&ham, &fields)
            .map(|f| {
                [
                    TaylorOde::factored(&vars, &f, &ham.u, ORDER),
                    variational_equations(&vars, &f, n),
                ]
            })
            .into_iter()
            .min_by_key(|[a, b]| a.products() + b.products())
            .expect("two forms");
        let x = ham.x;
        let coarse = coarse.with_tolerance(SHOOTING_TOLERANCE, SHOOTING_STEPS);
        let fine = coarse.clone().with_tolerance(1e-16, ROUNDING_STEPS);
        let variational = variational.with_tolerance(SHOOTING_TOLERANCE, SHOOTING_STEPS);
        let fine_variational = variational.clone().with_tolerance(1e-16, ROUNDING_STEPS);
        let chained = chained_form(system, &x, &fields);
        let planar = (0..n).map(|c| PlanarBase::of(&x, &fields, c)).collect();
        let majorants = fields
            .iter()
            .map(|f| f.iter().map(|c| Majorant::of(c, &x)).collect())
            .collect();
        let depends = x
            .iter()
            .map(|&v| fields.iter().flatten().any(|f| f.contains_var(v)))
            .collect();
        let components: Vec<Poly> = fields.iter().flatten().cloned().collect();
        let inputs = CompiledPolys::new(&components, &x)
            .expect("the input fields are polynomials in the state variables");
        HamiltonianFlow {
            chained,
            planar,
            n,
            k,
            x,
            fields,
            majorants,
            depends,
            inputs,
            basis,
            coarse,
            fine,
            fine_variational,
            transports: Mutex::new(HashMap::new()),
            variational,
        }
    }

    /// The state dimension.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// The number of inputs.
    pub(crate) fn k(&self) -> usize {
        self.k
    }

    /// `Some(c)` for a system in chained form, `[a_1, a_2] = c a_3`.
    pub(crate) fn chained(&self) -> Option<f64> {
        self.chained
    }

    /// An upper bound of `|x_c(t) - x0_c|` over the curves from `x0` of
    /// length `int |u| <= s_max` (so over the controls of energy at most
    /// `s_max^2 / T`), or infinity when an input field depends on `x_c`.
    ///
    /// With `R(s)` the largest excursion `|x_l - x0_l|`, `l != c`, after
    /// the length `s`, `|x_l'| <= |u| A_l(R)`, `A_l(R)^2 = sum_i
    /// M_il(R)^2`, `M_il` the majorant of `X_i^l` (absolute coefficients at
    /// `|x0_j| + R`), increasing in `R`: on a step `h` with a trial bound
    /// `R^` of `R`, accepted when `R + h A(R^) <= R^` (`A = max_(l != c)
    /// A_l`), `R` grows by at most `h A(R^)` and `x_c` moves by at most
    /// `h A_c(R^)`.
    pub(crate) fn reachable(&self, x0: &[f64], c: usize, s_max: f64) -> f64 {
        if self.depends[c] {
            return f64::INFINITY;
        }
        let rate = |l: usize, r: f64| -> f64 {
            self.majorants
                .iter()
                .map(|m| m[l].at(x0, r).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let spread = |r: f64| {
            (0..self.n)
                .filter(|&l| l != c)
                .fold(0.0f64, |m, l| m.max(rate(l, r)))
        };
        let (mut s, mut r, mut moved) = (0.0f64, 0.0f64, 0.0f64);
        let mut h = s_max / 64.0;
        let mut steps = 0;
        while s < s_max {
            steps += 1;
            if steps > 10_000 || h.is_nan() || h <= 0.0 {
                return f64::INFINITY;
            }
            let h_now = h.min(s_max - s);
            let hat = r + 2.0 * h_now * spread(r) + 1e-300;
            let grow = h_now * spread(hat);
            if r + grow > hat {
                h /= 2.0;
                continue;
            }
            moved += h_now * rate(c, hat);
            r += grow;
            s += h_now;
        }
        moved
    }

    /// The winding bound on the periodic coordinate `x_c` over the curves
    /// from `x0` to the goal's other coordinates `x1` of length `int |u|
    /// <= s_max`: `(chord, bound)` with `|x_c(T) - x0_c - chord| <= bound`,
    /// for a system on a planar base (two inputs, three coordinates, the
    /// other two moved by the inputs through a constant signed
    /// permutation, the fields independent of `x_c`: the rigid body);
    /// `None` for any other system. That base, `omega` and `g` below
    /// depend on the system and `c` alone: they are derived once, in
    /// [`HamiltonianFlow::new`] ([`PlanarBase`]), and only evaluated here.
    ///
    /// On such a base the inputs drive the planar point `y = (x_l1, x_l2)`
    /// at the speed `|y'| = |u|`, so `y` is a curve `gamma` of length `S <=
    /// s_max` from `a = y(0)` to `b = y(T)`, and `x_c' = sum_j y_j' Q_j(y)`:
    /// `x_c(T) - x0_c` is the line integral of `omega = Q_1 dy_1 + Q_2 dy_2`
    /// along `gamma`. Closed by the chord from `b` back to `a`, `gamma` is a
    /// closed curve of length `L = S + |b - a| <= s_max + |b - a|`, and Green's theorem (for
    /// rectifiable curves, with the winding number `w`) gives
    ///
    /// ```text
    /// x_c(T) - x0_c - int_[a, b] omega = int w g dA,   g = dQ_2/dy_1 - dQ_1/dy_2.
    /// ```
    ///
    /// The winding number is an integer, so `|w| <= w^2`, and the
    /// Banchoff–Pohl inequality bounds `int w^2 dA <= L^2 / (4 pi)`; `w`
    /// vanishes outside the convex hull of `gamma`, which lies in the
    /// ellipse `|y - a| + |y - b| <= S` (convex, and holding every point of
    /// `gamma`: the two sub-arcs through it are together `S` long), where
    /// `|g|` is at most [`ellipse_max`]. Both the ellipse and `L` grow with
    /// the length, so `S` is replaced by `s_max` in them: `bound = max_E
    /// |g| (s_max + |b - a|)^2 / (4 pi)` with `E` the ellipse of `s_max`, and `chord = int_[a, b] omega` (8-point Gauss–Legendre, exact
    /// to the degree 15 of `omega`'s coefficients, `None` above it). No
    /// curve as short as `s_max` joins `a` to `b` when `s_max < |b - a|`:
    /// then `bound = -inf` (no `x_c(T)` at all). With the fields' box majorant of
    /// [`HamiltonianFlow::reachable`] this bound needs no excursion
    /// estimate: the planar curve's geometry does it.
    pub(crate) fn winding_bound(
        &self,
        x0: &[f64],
        x1: &[f64],
        c: usize,
        s_max: f64,
    ) -> Option<(f64, f64)> {
        let PlanarBase {
            base,
            y: [v1, v2],
            q,
            g,
        } = self.planar.get(c)?.as_ref()?;
        let (a, b) = ([x0[base[0]], x0[base[1]]], [x1[base[0]], x1[base[1]]]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let at = |s: f64| {
            let y = [a[0] + s * d[0], a[1] + s * d[1]];
            move |v: Var| if v == *v1 { y[0] } else { y[1] }
        };
        let mut chord = 0.0;
        for &(s, w) in unit_rule(CHORD_POINTS) {
            let pull = q[0].eval_with(at(s)) * d[0] + q[1].eval_with(at(s)) * d[1];
            chord += w * pull;
        }
        let c_len = d[0].hypot(d[1]);
        if s_max < c_len {
            return Some((chord, f64::NEG_INFINITY));
        }
        let (mid, axes, semi) = focal_ellipse(a, b, s_max);
        let g_max = ellipse_max(g, *v1, *v2, mid, axes, semi);
        let l = s_max + c_len;
        Some((chord, g_max * l * l / (4.0 * std::f64::consts::PI)))
    }

    /// The algebra dimension (the momentum's length).
    pub(crate) fn d(&self) -> usize {
        self.basis.len()
    }

    fn z0(x0: &[f64], p0: &[f64]) -> Vec<f64> {
        x0.iter().chain(p0).copied().collect()
    }

    /// `x(t)` and `p(t)` (concatenated) from `(x0, p0)`, by Taylor series to
    /// the shooting's accuracy or by `steps` steps of the classical
    /// Runge–Kutta method (the continuation's cheap flow, see
    /// [`HamiltonianFlow::rk_steps`]).
    pub(crate) fn endpoint(
        &self,
        x0: &[f64],
        p0: &[f64],
        t: f64,
        by: Integrator,
    ) -> Option<Vec<f64>> {
        let z0 = Self::z0(x0, p0);
        match by {
            Integrator::Taylor => self.coarse.integrate(&z0, t, None),
            Integrator::Rounding => self.fine.integrate(&z0, t, None),
            Integrator::RungeKutta(steps) => self.coarse.runge_kutta(&z0, t, steps),
        }
    }

    /// The step count of [`HamiltonianFlow::endpoint_rk`] from `(x0, p0)`
    /// for the relative accuracy `tol`: the first power of two `N >= from`
    /// at which `N` and `2 N` steps agree to `tol (1 + |z(t)|)`, `z = (x, p)`
    /// (NaN never agrees; the error
    /// of `N` steps is about `16 / 15` of that difference), with the
    /// endpoint `z(t) = (x, p)` of the `N` steps, or `None` beyond
    /// [`MAX_RK_STEPS`]. When `N` and `2 N` agree to [`PREDICTED_AGREEMENT`]
    /// times that, `2 N` is taken without integrating `4 N`: the method is
    /// of fourth order, so `2 N` and `4 N` would agree to about a
    /// sixteenth of the difference, half the tolerance.
    pub(crate) fn rk_steps(
        &self,
        x0: &[f64],
        p0: &[f64],
        t: f64,
        tol: f64,
        from: usize,
    ) -> Option<(usize, Vec<f64>)> {
        let z0 = Self::z0(x0, p0);
        let mut n = from.max(8).next_power_of_two();
        let mut a = self.coarse.runge_kutta(&z0, t, n)?;
        while n <= MAX_RK_STEPS {
            let b = self.coarse.runge_kutta(&z0, t, 2 * n)?;
            let scale = 1.0 + max_abs(&b);
            let d: Vec<f64> = a.iter().zip(&b).map(|(u, v)| u - v).collect();
            let diff = max_abs(&d);
            if diff <= tol * scale {
                return Some((n, a));
            }
            if diff <= PREDICTED_AGREEMENT * tol * scale && 2 * n <= MAX_RK_STEPS {
                return Some((2 * n, b));
            }
            a = b;
            n *= 2;
        }
        None
    }

    /// The endpoint `x(t)` and its Jacobian in `p0`, by the flow with its
    /// variational equations integrated on the same Taylor steps, or by
    /// `steps` Runge–Kutta steps (then the exact Jacobian of the discrete
    /// [`HamiltonianFlow::endpoint`]: the method commutes with
    /// linearisation).
    pub(crate) fn endpoint_jacobian(
        &self,
        x0: &[f64],
        p0: &[f64],
        t: f64,
        by: Integrator,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let w0 = self.variational_start(x0, p0);
        let z = match by {
            Integrator::Taylor => self.variational.integrate(&w0, t, None)?,
            Integrator::Rounding => self.fine_variational.integrate(&w0, t, None)?,
            Integrator::RungeKutta(steps) => self.variational.runge_kutta(&w0, t, steps)?,
        };
        Some((
            z[..self.n].to_vec(),
            self.jacobian_of(&z[self.jacobian_vars()]),
        ))
    }

    /// The endpoint `x(t)` and its Jacobian in `p0` by the cheap flow at
    /// the relative accuracy [`CHEAP_TOLERANCE`] (the Taylor flow when it
    /// would need more than [`MAX_RK_STEPS`] steps).
    pub(crate) fn cheap_jacobian(
        &self,
        x0: &[f64],
        p0: &[f64],
        t: f64,
    ) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let steps = self.rk_steps(x0, p0, t, CHEAP_TOLERANCE, 8).map(|(n, _)| n);
        let by = Integrator::cheap(steps);
        self.endpoint_jacobian(x0, p0, t, by)
    }

    /// The extremal from `(x0, p0)` over `[0, t]`, by the flow to rounding
    /// (the polish's, [`Integrator::Rounding`]).
    pub(crate) fn extremal(&self, x0: &[f64], p0: &[f64], t: f64) -> Option<Extremal> {
        let mut steps = Vec::new();
        self.fine
            .integrate(&Self::z0(x0, p0), t, Some(&mut steps))?;
        Some(Extremal { steps })
    }

    /// `(x0, p0, W0)` with `W0 = d(x0, p0)/dp0 = (0; I)`.
    fn variational_start(&self, x0: &[f64], p0: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut z = Self::z0(x0, p0);
        z.resize(2 * n + 2 * n * n, 0.0);
        for j in 0..n {
            z[2 * n + (n + j) * n + j] = 1.0;
        }
        z
    }

    /// The variables of the variational flow's state that hold `dx/dp0`:
    /// the rows of `x` in `W = d(x, p)/dp0`, row-major after `(x, p)`.
    fn jacobian_vars(&self) -> std::ops::Range<usize> {
        let n = self.n;
        2 * n..2 * n + n * n
    }

    /// `dx/dp0` from the variables [`HamiltonianFlow::jacobian_vars`].
    fn jacobian_of(&self, rows: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n, self.n, rows)
    }

    /// `dx(s)/dp0` at every time `s` of `times` (sorted, in `[0, t]`), by
    /// the variational flow in Taylor series to the shooting's accuracy
    /// ([`Integrator::Taylor`]) or to rounding ([`Integrator::Rounding`]);
    /// `None` for the Runge–Kutta flow, which has no dense output.
    pub(crate) fn sample_jacobians(
        &self,
        x0: &[f64],
        p0: &[f64],
        times: &[f64],
        by: Integrator,
    ) -> Option<Vec<DMatrix<f64>>> {
        let ode = match by {
            Integrator::Taylor => &self.variational,
            Integrator::Rounding => &self.fine_variational,
            Integrator::RungeKutta(_) => return None,
        };
        let zs = ode.sample(&self.variational_start(x0, p0), times, self.jacobian_vars())?;
        Some(zs.iter().map(|w| self.jacobian_of(w)).collect())
    }

    /// The momentum `mu_a = <p, X_a(x)>` on the basis of the closure.
    pub(crate) fn momentum(&self, x: &[f64], p: &[f64]) -> Vec<f64> {
        self.basis
            .iter()
            .map(|f| {
                f.eval(x)
                    .map(|v| v.iter().zip(p).map(|(a, b)| a * b).sum())
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// The matrix of the basis fields at `x` (`n x d`, column `a` is
    /// `X_a(x)`).
    pub(crate) fn basis_at(&self, x: &[f64]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.n, self.d());
        for (a, f) in self.basis.iter().enumerate() {
            if let Ok(v) = f.eval(x) {
                for i in 0..self.n {
                    m[(i, a)] = v[i];
                }
            }
        }
        m
    }

    /// The matrix of the input fields at `x` (`n x k`, column `i` is
    /// `X_i(x)`: the first `k` columns of [`HamiltonianFlow::basis_at`]).
    pub(crate) fn inputs_at(&self, x: &[f64]) -> DMatrix<f64> {
        let (n, k) = (self.n, self.k);
        let mut out = vec![0.0; n * k];
        self.inputs.eval_to(x, &mut out);
        // Column-major n x k: column i holds X_i, as the outputs.
        DMatrix::from_vec(n, k, out)
    }

    /// A costate `p` with `<p, X_a(x)> = mu_a` (least squares).
    pub(crate) fn costate_of(&self, x: &[f64], mu: &[f64]) -> Vec<f64> {
        let bt = self.basis_at(x).transpose();
        crate::svd::min_norm_solve(bt, mu, 1e-13).unwrap_or_else(|| vec![0.0; self.n])
    }

    /// The linear adjoint transport `Q' = -sum_i u_i DX_i(x)^T Q` of an
    /// `n x n` matrix `Q`, with the state `x' = sum_i u_i X_i(x)`, under
    /// polynomial inputs of degree `degree`: a polynomial ODE in `(x, Q,
    /// w)` (`Q` by columns, each a costate `p` transported along the same
    /// trajectory) where `w_(i,j)` is the `j`-th derivative of `u_i`
    /// (`w_(i,j)' = w_(i,j+1)`, the last one constant). Derived once per
    /// degree.
    pub(crate) fn transport(&self, degree: usize) -> Arc<TaylorOde> {
        let mut map = self.transports.lock().unwrap_or_else(|e| e.into_inner());
        map.entry(degree)
            .or_insert_with(|| Arc::new(self.derive_transport(degree)))
            .clone()
    }

    fn derive_transport(&self, degree: usize) -> TaylorOde {
        let n = self.n;
        let w: Vec<Vec<Var>> = (0..self.k)
            .map(|i| {
                (0..=degree)
                    .map(|j| Var::new(&format!("__transport_w{i}_{j}")))
                    .collect()
            })
            .collect();
        let q: Vec<Vec<Var>> = (0..n)
            .map(|j| {
                (0..n)
                    .map(|l| Var::new(&format!("__transport_q{j}_{l}")))
                    .collect()
            })
            .collect();
        let ui: Vec<Poly> = w.iter().map(|wi| Poly::var(wi[0])).collect();
        let mut rhs: Vec<Factored> = (0..n)
            .map(|l| {
                let xl = (0..self.k)
                    .map(|i| &ui[i] * &self.fields[i][l])
                    .sum::<Poly>();
                vec![(xl, None)]
            })
            .collect();
        // `g_(l,m) = -sum_i u_i d_l X_i^m`, the factor of `q_m` in the
        // `l`-th component of every column.
        let factors: Vec<Vec<Poly>> = self
            .x
            .iter()
            .map(|&xl| {
                (0..n)
                    .map(|m| {
                        -(0..self.k)
                            .map(|i| &ui[i] * &self.fields[i][m].derivative(xl))
                            .sum::<Poly>()
                    })
                    .collect()
            })
            .collect();
        for column in &q {
            for gl in &factors {
                rhs.push(
                    gl.iter()
                        .zip(column)
                        .filter(|(g, _)| !g.is_zero())
                        .map(|(g, &qm)| (g.clone(), Some(qm)))
                        .collect(),
                );
            }
        }
        for wi in &w {
            for j in 0..=degree {
                let next = if j < degree {
                    Poly::var(wi[j + 1])
                } else {
                    Poly::zero()
                };
                rhs.push(vec![(next, None)]);
            }
        }
        let vars: Vec<Var> = self
            .x
            .iter()
            .chain(q.iter().flatten())
            .chain(w.iter().flatten())
            .copied()
            .collect();
        TaylorOde::factored(&vars, &rhs, &[], ORDER)
    }
}

/// The Hamiltonian field `z' = (dH/dp, -dH/dx)` of `H = 1/2 sum_i u_i^2`,
/// `u_i = <p, X_i(x)>`, factored ([`Factored`]): `x_j' = sum_i u_i
/// X_i^j(x)` and `p_j' = -sum_i u_i du_i/dx_j`, each term `c m` of `X_i^j`
/// or of `du_i/dx_j` giving the part `(u_i c m / v) v` for a variable `v`
/// of the monomial `m` (`u_i c` alone for a constant). Where `c m = +-v`,
/// as in every term of the chained form's fields and of their
/// derivatives, the factor is `+-u_i`: one shared node of the program, so
/// that each term costs one product, not the products of `H`'s expanded
/// derivatives (`chained:5`: 36 products expanded, 9 factored).
fn factored_field(x: &[Var], u: &[Poly], fields: &[Vec<Poly>]) -> Vec<Factored> {
    let times = |g: &Poly, q: &Poly| -> Factored {
        q.sorted_terms()
            .into_iter()
            .map(|(m, c)| match m.pairs().first() {
                None => (g.scale(c), None),
                Some(&(v, _)) => {
                    let rest = m.shift(v, -1).expect("v divides its monomial");
                    (g * &Poly::term(c.clone(), rest), Some(v))
                }
            })
            .collect()
    };
    let minus = Rational::from_integer(-1);
    let xs = (0..x.len()).map(|j| {
        u.iter()
            .zip(fields)
            .flat_map(|(ui, f)| times(ui, &f[j]))
            .collect()
    });
    let ps = x.iter().map(|&xj| {
        u.iter()
            .flat_map(|ui| times(&ui.scale(&minus), &ui.derivative(xj)))
            .collect()
    });
    xs.chain(ps).collect()
}

/// The Hamiltonian field `(dH/dp, -dH/dx)` of `h` (the input fields
/// `fields`) expanded, each component one polynomial, and factored by the
/// controls ([`factored_field`]).
fn hamiltonian_fields(h: &Hamiltonian, fields: &[Vec<Poly>]) -> [Vec<Factored>; 2] {
    let expanded =
        h.p.iter()
            .map(|&pv| h.h.derivative(pv))
            .chain(h.x.iter().map(|&xv| -h.h.derivative(xv)))
            .map(|f| vec![(f, None)])
            .collect();
    [expanded, factored_field(&h.x, &h.u, fields)]
}

/// The ODE `z' = F(z)` (`z = (x, p)`, `2n` variables, `F` factored) with
/// its variational equations `W' = DF(z) W` for `W = dz/dp0` (`2n x n`,
/// row-major after `z`), the step control on `z` alone. The `n` columns
/// of `W` are the lanes of one linear system `w' = DF(z) w`
/// ([`TaylorOde::linear_lanes`]): its instructions are read once for all
/// columns. A part `g v` of `F` gives `(grad g . w) v + g w_v` (the
/// product rule): the factor `g` is the field's shared node, and `grad g .
/// w` one lane node shared by every component; a part `g` alone gives
/// `sum_l dg/dz_l w_l`. The rows of `W` of a variable with no derivative
/// (`F_l = 0`: the costate of a coordinate `H` does not depend on, as the
/// first and last of the chained form and the rigid body's angle) have
/// no derivative either, and stay at `W0 = (0; I)`.
fn variational_equations(vars: &[Var], rhs: &[Factored], n: usize) -> TaylorOde {
    let m = vars.len();
    let w: Vec<Var> = (0..m)
        .map(|l| Var::new(&format!("__variation_{l}")))
        .collect();
    let position = |v: Var| {
        vars.iter()
            .position(|&z| z == v)
            .expect("the field's parts multiply its variables")
    };
    let column = |f: &Factored| -> Factored {
        let mut column = Factored::new();
        for (g, v) in f {
            let grad = vars
                .iter()
                .map(|&z| g.derivative(z))
                .enumerate()
                .filter(|(_, d)| !d.is_zero());
            let Some(v) = v else {
                column.extend(grad.map(|(l, d)| (d, Some(w[l]))));
                continue;
            };
            let dg: Poly = grad.map(|(l, d)| &d * &Poly::var(w[l])).sum();
            if !dg.is_zero() {
                column.push((dg, Some(*v)));
            }
            column.push((g.clone(), Some(w[position(*v)])));
        }
        column
    };
    let lane_rhs: Vec<Factored> = rhs.iter().map(column).collect();
    TaylorOde::linear_lanes((vars, rhs), (&w, &lane_rhs), n, ORDER).controlled_by(m)
}

impl Extremal {
    /// The controls `u_i = <p, X_i(x)>`: one polynomial segment per Taylor
    /// step.
    pub(crate) fn controls(&self, kind: Option<InputKind>) -> Controls {
        let segments = self
            .steps
            .iter()
            .map(|s| {
                ControlSegment::new(
                    s.h,
                    s.outputs
                        .iter()
                        .map(|c| Input::Poly(UPoly::new(c.clone())))
                        .collect(),
                )
            })
            .collect();
        Controls::new(segments, kind).expect("the extremal's controls are finite")
    }
}

/// An ellipse: centre, orthonormal axes, semi-axes.
type Ellipse = ([f64; 2], [[f64; 2]; 2], [f64; 2]);

/// The ellipse `|y - a| + |y - b| <= s` (`s >= |b - a|`) as `(m, [t_1,
/// t_2], [a_1, a_2])`, the points `m + a_1 e_1 t_1 + a_2 e_2 t_2` with `|e|
/// <= 1`: the centre `m` the chord's midpoint, `t_1` along the chord, `t_2`
/// across it, the semi-axes `s / 2` and `sqrt(s^2 - |b - a|^2) / 2`.
fn focal_ellipse(a: [f64; 2], b: [f64; 2], s_max: f64) -> Ellipse {
    let d = [b[0] - a[0], b[1] - a[1]];
    let c_len = d[0].hypot(d[1]);
    let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    let (alpha, beta) = (
        0.5 * s_max,
        0.5 * ((s_max - c_len) * (s_max + c_len)).max(0.0).sqrt(),
    );
    let (tx, nx) = if c_len > 0.0 {
        ([d[0] / c_len, d[1] / c_len], [-d[1] / c_len, d[0] / c_len])
    } else {
        ([1.0, 0.0], [0.0, 1.0])
    };
    (mid, [tx, nx], [alpha, beta])
}

/// An upper bound of `|g|` on the ellipse `{m + a_1 e_1 t_1 + a_2 e_2 t_2 :
/// |e| <= 1}` (`t_1, t_2` orthonormal) for a polynomial `g` in `y_1, y_2`:
/// `g(m + a_1 e_1 t_1 + a_2 e_2 t_2) = sum_d h_d(e)` with `h_d`
/// homogeneous of degree `d` (the Taylor expansion about `m`, coefficients
/// from the partial derivatives at `m`), and `|h_d(e)| <= ||h_d||_B` on
/// the unit disc, the Bombieri norm `||h||_B^2 = sum_(i + j = d) c_ij^2 i!
/// j! / d!` (Cauchy–Schwarz with its reproducing kernel `(e . x)^d`, of
/// norm `|x|^d`): exact for a linear `g`.
fn ellipse_max(g: &Poly, v1: Var, v2: Var, m: [f64; 2], t: [[f64; 2]; 2], a: [f64; 2]) -> f64 {
    let deg = g.degree().unwrap_or(0) as usize;
    let at = |v: Var| if v == v1 { m[0] } else { m[1] };
    // partial[p][q] = d^(p+q) g / dy1^p dy2^q at m.
    let mut partial = vec![vec![0.0; deg + 1]; deg + 1];
    let mut dp = g.clone();
    for p in 0..=deg {
        let mut dq = dp.clone();
        for q in 0..=deg - p {
            partial[p][q] = dq.eval_with(at);
            dq = dq.derivative(v2);
        }
        dp = dp.derivative(v1);
    }
    let binom = |n: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, j| acc * (n - j) as f64 / (j + 1) as f64)
    };
    let fact = |n: usize| -> f64 { (1..=n).fold(1.0, |acc, j| acc * j as f64) };
    let mut total = 0.0;
    for d in 0..=deg {
        let mut norm2 = 0.0;
        for i in 0..=d {
            let j = d - i;
            // D_t1^i D_t2^j g (m): each directional derivative expanded
            // in the partials.
            let mut dir = 0.0;
            for p1 in 0..=i {
                for p2 in 0..=j {
                    let w = binom(i, p1)
                        * t[0][0].powi(p1 as i32)
                        * t[0][1].powi((i - p1) as i32)
                        * binom(j, p2)
                        * t[1][0].powi(p2 as i32)
                        * t[1][1].powi((j - p2) as i32);
                    dir += w * partial[p1 + p2][d - p1 - p2];
                }
            }
            let c = dir * a[0].powi(i as i32) * a[1].powi(j as i32) / (fact(i) * fact(j));
            norm2 += c * c / binom(d, i);
        }
        total += norm2.sqrt();
    }
    total
}

/// The points of the Gauss–Legendre rule ([`unit_rule`]) of the chord
/// integral of [`HamiltonianFlow::winding_bound`] (exact to the degree
/// `2 CHORD_POINTS - 1 = 15`) and of the Fourier pieces of
/// [`control_energy`].
const CHORD_POINTS: usize = 8;

/// `∫ |u|^2 dt` of a controls document: exact for polynomial segments,
/// Gauss–Legendre (to rounding) on short pieces for Fourier ones.
pub fn control_energy(controls: &Controls) -> f64 {
    let mut total = 0.0;
    for seg in controls.segments() {
        let h = seg.duration();
        for u in seg.inputs() {
            match u {
                Input::Poly(p) => total += p.square_integral(h),
                Input::Fourier { .. } => {
                    let pieces = ((u.max_frequency() * h / 0.5).ceil() as usize).max(1);
                    let w = h / pieces as f64;
                    for j in 0..pieces {
                        for &(s, wt) in unit_rule(CHORD_POINTS) {
                            let v = u.eval((j as f64 + s) * w);
                            total += wt * w * v * v;
                        }
                    }
                }
            }
        }
    }
    total
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::RigidBody;
    use proptest::prelude::*;
    use std::sync::LazyLock;

    static RB: LazyLock<RigidBody> = LazyLock::new(RigidBody::new);

    /// The extremal flow of a Lie system (the other modules' tests too).
    pub(crate) fn flow_of(system: &dyn crate::system::ControlSystem) -> HamiltonianFlow {
        HamiltonianFlow::new(lie_of(system))
    }

    /// The systems of the flows' property tests (here and in
    /// [`super::super::local`]): the rigid body, `chained:4`, `chained:5`.
    pub(crate) fn property_systems() -> [Box<dyn crate::system::ControlSystem>; 3] {
        [
            Box::new(RigidBody::new()),
            Box::new(crate::Chained::new(4).unwrap()),
            Box::new(crate::Chained::new(5).unwrap()),
        ]
    }

    /// The extremal flow of `chained:n` (the shooting's tests too).
    pub(crate) fn chained_flow(n: usize) -> HamiltonianFlow {
        flow_of(&crate::Chained::new(n).unwrap())
    }

    /// The Lie system of a built-in system in its own coordinates.
    fn lie_of(system: &dyn crate::system::ControlSystem) -> &LieSystem {
        match system.exact() {
            crate::system::Exact::LieSystem(ls) => ls,
            _ => unreachable!("a Lie system in its own coordinates"),
        }
    }

    /// The products of the flow and of its variational equations
    /// compiled from the expanded and from the factored field.
    fn products_of(ls: &LieSystem) -> [(usize, usize); 2] {
        let h = Hamiltonian::of(ls);
        let vars: Vec<Var> = h.x.iter().chain(&h.p).copied().collect();
        hamiltonian_fields(&h, ls.input_polynomials()).map(|f| {
            let flow = TaylorOde::factored(&vars, &f, &[], ORDER).products();
            (flow, variational_equations(&vars, &f, h.x.len()).products())
        })
    }

    /// The variational equations of both forms of the field, compiled,
    /// of the rigid body, `chained:4` and `chained:5`, and the dimension.
    static FORMS: LazyLock<Vec<([TaylorOde; 2], usize)>> = LazyLock::new(|| {
        property_systems()
            .iter()
            .map(|s| {
                let ls = lie_of(s.as_ref());
                let h = Hamiltonian::of(ls);
                let vars: Vec<Var> = h.x.iter().chain(&h.p).copied().collect();
                let forms = hamiltonian_fields(&h, ls.input_polynomials())
                    .map(|f| variational_equations(&vars, &f, h.x.len()));
                (forms, h.x.len())
            })
            .collect()
    });

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// The variational equations of the factored field are those of
        /// the expanded one: the same Runge–Kutta endpoint, the Jacobian
        /// `W` included, at random points of the rigid body, `chained:4`
        /// and `chained:5` (the product rule's two terms each matter: the
        /// test fails without either).
        #[test]
        fn the_factored_variational_equations_are_the_expanded_ones(
            which in 0usize..3,
            z in prop::collection::vec(-1.5..1.5f64, 10),
        ) {
            let ([expanded, factored], n) = &FORMS[which];
            let n = *n;
            let mut w0 = z[..2 * n].to_vec();
            w0.resize(2 * n + 2 * n * n, 0.0);
            for j in 0..n {
                w0[2 * n + (n + j) * n + j] = 1.0;
            }
            let a = expanded.runge_kutta(&w0, 0.7, 8).unwrap();
            let b = factored.runge_kutta(&w0, 0.7, 8).unwrap();
            let d: Vec<f64> = a.iter().zip(&b).map(|(u, v)| u - v).collect();
            prop_assert!(max_abs(&d) <= 1e-12 * (1.0 + max_abs(&a)), "{}", max_abs(&d));
        }
    }

    /// The factored field is the Hamiltonian field: its parts `g v` sum
    /// to `dH/dp` and `-dH/dx`, exactly, for the Brockett integrator,
    /// the rigid body and the chained form in 3 to 5 coordinates. Its
    /// programs take fewer products for the chained form (`chained:5`:
    /// the flow 9 instead of 36, the variational equations 99 instead of
    /// 285, a lane product counted once per lane); for the rigid body the
    /// flow's take fewer (18 instead of 20) and the variational
    /// equations' more (106 instead of 71), so that
    /// [`HamiltonianFlow::new`] compiles both from the factored form for
    /// the chained form and from the expanded one for the rigid body.
    #[test]
    fn the_factored_field_is_the_hamiltonian_field() {
        let systems: Vec<Box<dyn crate::system::ControlSystem>> = vec![
            Box::new(crate::Brockett::new()),
            Box::new(RigidBody::new()),
            Box::new(crate::Chained::new(3).unwrap()),
            Box::new(crate::Chained::new(4).unwrap()),
            Box::new(crate::Chained::new(5).unwrap()),
        ];
        for sys in &systems {
            let ls = lie_of(sys.as_ref());
            let h = Hamiltonian::of(ls);
            let [expanded, factored] = hamiltonian_fields(&h, ls.input_polynomials());
            assert_eq!(expanded.len(), factored.len());
            for (e, f) in expanded.iter().zip(&factored) {
                let sum: Poly = f
                    .iter()
                    .map(|(g, v)| match v {
                        Some(v) => g * &Poly::var(*v),
                        None => g.clone(),
                    })
                    .sum();
                assert_eq!(sum, e[0].0, "{}", sys.name());
            }
        }
        let [expanded, factored] = products_of(lie_of(&crate::Chained::new(5).unwrap()));
        assert_eq!((expanded, factored), ((36, 285), (9, 99)));
        let [expanded, factored] = products_of(lie_of(&*RB));
        assert_eq!((expanded, factored), ((20, 71), (18, 106)));
    }

    /// Central differences of the Runge–Kutta endpoint map in the initial
    /// costate: entry `[j][i]` is `d x_i(t) / d p0_j` at step `h`.
    fn central_differences(
        flow: &HamiltonianFlow,
        x0: &[f64],
        p0: &[f64],
        t: f64,
        steps: usize,
        h: f64,
    ) -> Vec<Vec<f64>> {
        (0..p0.len())
            .map(|j| {
                let (mut a, mut b) = (p0.to_vec(), p0.to_vec());
                a[j] += h;
                b[j] -= h;
                let za = flow
                    .endpoint(x0, &a, t, Integrator::RungeKutta(steps))
                    .unwrap();
                let zb = flow
                    .endpoint(x0, &b, t, Integrator::RungeKutta(steps))
                    .unwrap();
                za.iter()
                    .zip(&zb)
                    .map(|(u, v)| (u - v) / (2.0 * h))
                    .collect()
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]

        /// The cheap flow: at the step count of
        /// [`HamiltonianFlow::rk_steps`] its endpoint is the Taylor
        /// flow's to about the tolerance (also when the count is taken on
        /// the fourth order's prediction, [`PREDICTED_AGREEMENT`]), half
        /// the count would not agree with it to the tolerance, and the
        /// variational Runge–Kutta Jacobian is the derivative of that
        /// endpoint map (central differences).
        #[test]
        fn the_cheap_flow_is_accurate_and_differentiated_exactly(
            x0 in prop::collection::vec(-1.0..1.0f64, 3),
            p0 in prop::collection::vec(-3.0..3.0f64, 3),
        ) {
            let flow = HamiltonianFlow::new(RB.lie_system());
            let t = 1.0;
            let tol = 1e-6;
            let (steps, end) = flow.rk_steps(&x0, &p0, t, tol, 8).unwrap();
            let cheap = flow.endpoint(&x0, &p0, t, Integrator::RungeKutta(steps)).unwrap();
            prop_assert_eq!(&end, &cheap);
            let taylor = flow.endpoint(&x0, &p0, t, Integrator::Taylor).unwrap();
            let scale = 1.0 + taylor.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in cheap.iter().zip(&taylor) {
                prop_assert!((a - b).abs() <= 2.0 * tol * scale, "{a} vs {b} at {steps} steps");
            }
            if steps > 8 {
                let half = flow.endpoint(&x0, &p0, t, Integrator::RungeKutta(steps / 2)).unwrap();
                let d: Vec<f64> = half.iter().zip(&cheap).map(|(a, b)| a - b).collect();
                prop_assert!(max_abs(&d) > tol * (1.0 + max_abs(&cheap)), "{} steps would do", steps / 2);
            }
            let (x, jac) = flow.endpoint_jacobian(&x0, &p0, t, Integrator::RungeKutta(steps)).unwrap();
            prop_assert_eq!(&x[..], &cheap[..3]);
            let fds = central_differences(&flow, &x0, &p0, t, steps, 1e-6);
            for j in 0..3 {
                for i in 0..3 {
                    let fd = fds[j][i];
                    prop_assert!((fd - jac[(i, j)]).abs() <= 1e-6 * (1.0 + fd.abs()), "{fd} vs {}", jac[(i, j)]);
                }
            }
        }

        /// The compiled input fields are the first `k` columns of the
        /// basis of the closure (interpreted), on the rigid body and
        /// `chained:5`.
        #[test]
        fn the_compiled_inputs_are_the_basis_inputs(x in prop::collection::vec(-2.0..2.0f64, 5)) {
            let flows = [HamiltonianFlow::new(RB.lie_system()), chained_flow(5)];
            for flow in &flows {
                let x = &x[..flow.n()];
                let (a, b) = (flow.inputs_at(x), flow.basis_at(x));
                prop_assert_eq!(a.shape(), (flow.n(), flow.k()));
                for i in 0..flow.k() {
                    for l in 0..flow.n() {
                        prop_assert!((a[(l, i)] - b[(l, i)]).abs() <= 1e-14 * (1.0 + b[(l, i)].abs()));
                    }
                }
            }
        }

        /// The returned extremal's controls (the flow to rounding, one
        /// polynomial segment per step), propagated exactly, reach the
        /// endpoint of the flow to rounding to the shooting's root
        /// tolerance, so that a root polished on the flow is one of the
        /// exact endpoint (the final correction's single pass); the
        /// variational flow to rounding carries the same endpoint.
        #[test]
        fn the_flow_to_rounding_is_the_returned_extremals(
            x0 in prop::collection::vec(-1.0..1.0f64, 3),
            p0 in prop::collection::vec(-3.0..3.0f64, 3),
        ) {
            let flow = HamiltonianFlow::new(RB.lie_system());
            let t = 1.0;
            let fine = flow.endpoint(&x0, &p0, t, Integrator::Rounding).unwrap();
            let controls = flow.extremal(&x0, &p0, t).unwrap().controls(None);
            let exact = super::super::shooting::exact_endpoint(RB.lie_system(), &x0, &controls).unwrap();
            let scale = 1.0 + fine.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in fine.iter().zip(&exact) {
                prop_assert!((a - b).abs() <= super::super::shooting::ROOT_TOLERANCE * scale, "{a} vs {b}");
            }
            let (x, _) = flow.endpoint_jacobian(&x0, &p0, t, Integrator::Rounding).unwrap();
            for (a, b) in x.iter().zip(&fine) {
                prop_assert!((a - b).abs() <= 1e-14 * scale, "{a} vs {b}");
            }
        }

        /// At a fixed coarse step count (4) the variational Runge–Kutta
        /// Jacobian of chained:5 (n = 5, past the rigid body's n = 3) is
        /// the derivative of the discrete endpoint map to `1e-7` (central
        /// differences), and the Taylor flow's Jacobian, the derivative of
        /// the exact flow, differs from it by far more.
        #[test]
        fn the_coarse_runge_kutta_jacobian_is_the_discrete_derivative(
            x0 in prop::collection::vec(-1.0..1.0f64, 5),
            p0 in prop::collection::vec(1.0..3.0f64, 5),
        ) {
            let flow = chained_flow(5);
            let (t, steps, tol) = (1.0, 4, 1e-7);
            let (_, jac) = flow.endpoint_jacobian(&x0, &p0, t, Integrator::RungeKutta(steps)).unwrap();
            let (_, exact) = flow.endpoint_jacobian(&x0, &p0, t, Integrator::Taylor).unwrap();
            let mut gap = 0.0f64;
            let fds = central_differences(&flow, &x0, &p0, t, steps, 1e-5);
            for j in 0..5 {
                for i in 0..5 {
                    let fd = fds[j][i];
                    prop_assert!((fd - jac[(i, j)]).abs() <= tol * (1.0 + fd.abs()), "{fd} vs {}", jac[(i, j)]);
                    gap = gap.max((exact[(i, j)] - jac[(i, j)]).abs() / (1.0 + fd.abs()));
                }
            }
            prop_assert!(gap > 10.0 * tol, "the Taylor Jacobian is within {gap}");
        }

        /// Along rigid-body and Brockett extremals (any curve would do) the
        /// periodic coordinate's change stays within
        /// [`HamiltonianFlow::winding_bound`] of the chord's line integral
        /// at the curve's length `T |u|`; a shorter budget than the chord
        /// leaves no room at all.
        #[test]
        fn the_winding_bound_holds_along_extremals(
            x0 in prop::collection::vec(-1.0..1.0f64, 3),
            p0 in prop::collection::vec(-3.0..3.0f64, 3),
        ) {
            let brockett = crate::Brockett::new();
            for ls in [RB.lie_system(), brockett.lie_system()] {
                let flow = HamiltonianFlow::new(ls);
                let t = 1.0;
                let z = flow.endpoint(&x0, &p0, t, Integrator::Taylor).unwrap();
                let mu = flow.momentum(&x0, &p0);
                let length = t * (mu[0] * mu[0] + mu[1] * mu[1]).sqrt();
                let (chord, bound) = flow.winding_bound(&x0, &z[..3], 2, length).unwrap();
                let off = (z[2] - x0[2] - chord).abs();
                prop_assert!(off <= bound * (1.0 + 1e-9) + 1e-9, "{off} > {bound}");
                let c_len = (z[0] - x0[0]).hypot(z[1] - x0[1]);
                let (_, none) = flow.winding_bound(&x0, &z[..3], 2, 0.5 * c_len).unwrap();
                prop_assert_eq!(none, f64::NEG_INFINITY);
            }
        }

        /// [`ellipse_max`] bounds a cubic on an ellipse (sampled on its
        /// boundary and inside), and is the maximum for a linear function.
        #[test]
        fn the_ellipse_bound_holds(
            coef in prop::collection::vec(-3i64..=3, 10),
            m in prop::collection::vec(-1.0..1.0f64, 2),
            angle in 0.0..6.3f64,
            a in prop::collection::vec(0.0..2.0f64, 2),
        ) {
            let (y1, y2) = (Var::new("y1"), Var::new("y2"));
            let monos = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (3, 0), (2, 1), (1, 2), (0, 3)];
            let poly = |count: usize| -> Poly {
                monos[..count].iter().zip(&coef).map(|(&(i, j), &c)| {
                    &(&Poly::var(y1).pow(i) * &Poly::var(y2).pow(j)) * &Poly::constant(Rational::from_integer(c))
                }).sum()
            };
            let (s, co) = angle.sin_cos();
            let t = [[co, s], [-s, co]];
            let at = |g: &Poly, e: [f64; 2]| {
                let y = [m[0] + a[0] * e[0] * t[0][0] + a[1] * e[1] * t[1][0], m[1] + a[0] * e[0] * t[0][1] + a[1] * e[1] * t[1][1]];
                g.eval_with(|v| if v == y1 { y[0] } else { y[1] })
            };
            let cubic = poly(10);
            let bound = ellipse_max(&cubic, y1, y2, [m[0], m[1]], t, [a[0], a[1]]);
            for q in 0..64 {
                let phi = q as f64 * std::f64::consts::TAU / 64.0;
                for r in [0.5, 1.0] {
                    let v = at(&cubic, [r * phi.cos(), r * phi.sin()]).abs();
                    prop_assert!(v <= bound * (1.0 + 1e-12) + 1e-12, "{v} > {bound}");
                }
            }
            let linear = poly(3);
            let grad = [coef[1] as f64, coef[2] as f64];
            let along = |k: usize| a[k] * (grad[0] * t[k][0] + grad[1] * t[k][1]);
            let exact = at(&linear, [0.0, 0.0]).abs() + along(0).hypot(along(1));
            let got = ellipse_max(&linear, y1, y2, [m[0], m[1]], t, [a[0], a[1]]);
            prop_assert!((got - exact).abs() <= 1e-12 * (1.0 + exact), "{got} vs {exact}");
        }

        /// Along rigid-body extremals (any curve would do) `theta` moves
        /// by no more than [`HamiltonianFlow::reachable`] at the curve's
        /// length `T |u|`, which is not a vacuous bound.
        #[test]
        fn theta_stays_within_reach(
            x0 in prop::collection::vec(-1.0..1.0f64, 3),
            p0 in prop::collection::vec(-3.0..3.0f64, 3),
        ) {
            let flow = HamiltonianFlow::new(RB.lie_system());
            let t = 1.0;
            let z = flow.endpoint(&x0, &p0, t, Integrator::Taylor).unwrap();
            let mu = flow.momentum(&x0, &p0);
            let length = t * (mu[0] * mu[0] + mu[1] * mu[1]).sqrt();
            let reach = flow.reachable(&x0, 2, length);
            prop_assert!((z[2] - x0[2]).abs() <= reach * (1.0 + 1e-12), "{} > {reach}", (z[2] - x0[2]).abs());
            prop_assert!(reach.is_finite());
            // The first coordinate is moved by the second field's third
            // component: no bound through it.
            prop_assert_eq!(flow.reachable(&x0, 0, length), f64::INFINITY);
        }
    }

    /// A Brockett extremal whose circle closes (found by bisection on the
    /// costate's vertical component, the base point back at the start)
    /// meets the winding bound: a circle is the Banchoff–Pohl equality,
    /// and `d omega` is constant.
    #[test]
    fn a_closed_brockett_circle_meets_the_winding_bound() {
        let flow = HamiltonianFlow::new(crate::Brockett::new().lie_system());
        let (x0, t) = ([0.0; 3], 1.0);
        let gap = |w: f64| {
            let z = flow
                .endpoint(&x0, &[1.0, 0.0, w], t, Integrator::Taylor)
                .unwrap();
            let d = z[0].hypot(z[1]);
            (z, d)
        };
        // The gap first falls to zero at the first full turn: the first
        // local minimum of a scan, refined by golden-section search.
        let ws: Vec<f64> = (1..=400).map(|i| 0.05 * i as f64).collect();
        let k = (1..ws.len() - 1)
            .find(|&k| gap(ws[k]).1 <= gap(ws[k - 1]).1 && gap(ws[k]).1 <= gap(ws[k + 1]).1)
            .expect("the circle closes");
        let (mut lo, mut hi) = (ws[k - 1], ws[k + 1]);
        for _ in 0..100 {
            let (m1, m2) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
            if gap(m1).1 < gap(m2).1 {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        let w = 0.5 * (lo + hi);
        let (z, closed) = gap(w);
        assert!(closed < 1e-7, "{closed}");
        let mu = flow.momentum(&x0, &[1.0, 0.0, w]);
        let length = t * mu[0].hypot(mu[1]);
        let (chord, bound) = flow.winding_bound(&x0, &z[..3], 2, length).unwrap();
        let off = (z[2] - x0[2] - chord).abs();
        assert!(off <= bound * (1.0 + 1e-9), "{off} > {bound}");
        assert!(off >= bound * (1.0 - 1e-6), "{off} well below {bound}");
    }

    /// No winding bound off a planar base: `chained:4` (four
    /// coordinates), Brockett's fields about `x` (they depend on it), an
    /// input moving its coordinate at twice its speed, a base component
    /// that is not constant; Brockett's about `z` has one.
    #[test]
    fn the_winding_bound_needs_a_planar_base() {
        let c = crate::Chained::new(4).unwrap();
        let crate::system::Exact::LieSystem(ls) = crate::system::ControlSystem::exact(&c) else {
            unreachable!("chained form is a Lie system")
        };
        let flow = HamiltonianFlow::new(ls);
        assert!(flow.winding_bound(&[0.0; 4], &[1.0; 4], 2, 5.0).is_none());
        let on = |fields: &[&[&str]], c: usize| {
            let ls = LieSystem::new(&["x", "y", "z"], fields).unwrap();
            HamiltonianFlow::new(&ls).winding_bound(&[0.0; 3], &[1.0; 3], c, 5.0)
        };
        let brockett: &[&[&str]] = &[&["1", "0", "-y"], &["0", "1", "x"]];
        assert!(on(brockett, 2).is_some());
        // A field depending on the periodic coordinate.
        assert!(on(brockett, 0).is_none());
        // An input that moves its coordinate at twice its speed.
        assert!(on(&[&["2", "0", "-y"], &["0", "1", "x"]], 2).is_none());
        // A base component that is not constant.
        assert!(on(&[&["1", "0", "0"], &["0", "x", "0"]], 2).is_none());
    }

    /// The rigid body's angle has the planar base `(x1, x2)` with the
    /// one-form of `theta' = x1^2 b2 - x2^2 b1` (syst_plan_rb_two_oscil)
    /// and `g = 2 x1 + 2 x2`; its other coordinates have none (the fields
    /// depend on them).
    #[test]
    fn the_rigid_body_angle_has_a_planar_base() {
        let flow = HamiltonianFlow::new(RB.lie_system());
        let x = &flow.x;
        let base = flow.planar[2].as_ref().expect("theta has a planar base");
        let sq = |v: Var| Poly::var(v).pow(2);
        let two = Poly::constant(Rational::from_integer(2));
        assert_eq!(base.base, [0, 1]);
        assert_eq!(base.y, [x[0], x[1]]);
        assert_eq!(base.q, [-sq(x[1]), sq(x[0])]);
        assert_eq!(
            base.g,
            &(&two * &Poly::var(x[0])) + &(&two * &Poly::var(x[1]))
        );
        assert!(flow.planar[0].is_none() && flow.planar[1].is_none());
    }

    /// [`PlanarBase::of`] refuses a one-form beyond the chord rule's
    /// exact degree (`y^16`) and one with a variable off the base (a
    /// parameter), and accepts `y^15`; a flow of four coordinates has no
    /// planar base at all.
    #[test]
    fn a_planar_base_needs_a_one_form_on_the_base_within_the_rule() {
        let (x, y, z, a) = (Var::new("x"), Var::new("y"), Var::new("z"), Var::new("a"));
        let one = Poly::one;
        let fields = |q: Poly| {
            vec![
                vec![one(), Poly::zero(), q],
                vec![Poly::zero(), one(), Poly::var(x)],
            ]
        };
        let coords = [x, y, z];
        let top = 2 * CHORD_POINTS as u32 - 1;
        assert!(PlanarBase::of(&coords, &fields(Poly::var(y).pow(top)), 2).is_some());
        assert!(PlanarBase::of(&coords, &fields(Poly::var(y).pow(top + 1)), 2).is_none());
        assert!(PlanarBase::of(&coords, &fields(&Poly::var(y) * &Poly::var(a)), 2).is_none());
        let c = crate::Chained::new(4).unwrap();
        let crate::system::Exact::LieSystem(ls) = crate::system::ControlSystem::exact(&c) else {
            unreachable!("chained form is a Lie system")
        };
        assert!(HamiltonianFlow::new(ls).planar.iter().all(Option::is_none));
    }

    /// The Bombieri norm is exact for a power of a linear form: on the
    /// unit disc about `0`, `ellipse_max` of `(p y1 + q y2)^3` is its
    /// maximum `(p^2 + q^2)^(3/2)` (a wrong factorial weight would miss it).
    #[test]
    fn the_ellipse_bound_is_exact_for_a_cubed_linear_form() {
        let (y1, y2) = (Var::new("y1"), Var::new("y2"));
        for (p, q) in [(1i64, 0i64), (1, 1), (2, -3), (0, 5)] {
            let lin = &(&Poly::var(y1) * &Poly::constant(Rational::from_integer(p)))
                + &(&Poly::var(y2) * &Poly::constant(Rational::from_integer(q)));
            let g = lin.pow(3);
            let got = ellipse_max(&g, y1, y2, [0.0, 0.0], [[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0]);
            let exact = ((p * p + q * q) as f64).powf(1.5);
            assert!(
                (got - exact).abs() <= 1e-12 * exact,
                "({p}, {q}): {got} vs {exact}"
            );
        }
    }

    /// The winding bound is not vacuous on the rigid body: between
    /// nearby base points its reach `|chord| + bound` is below the box
    /// majorant's [`HamiltonianFlow::reachable`] at the same length.
    #[test]
    fn the_winding_bound_is_tighter_than_the_majorant() {
        let flow = HamiltonianFlow::new(RB.lie_system());
        let x0 = [0.1, -0.2, 0.0];
        for (goal, s_max) in [([0.3, 0.2, 0.0], 1.0), ([-0.4, 0.1, 0.0], 2.0)] {
            let (chord, bound) = flow.winding_bound(&x0, &goal, 2, s_max).unwrap();
            let reach = flow.reachable(&x0, 2, s_max);
            assert!(chord.abs() + bound < reach, "{chord} + {bound} vs {reach}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// [`control_energy`] of a segment with a Fourier input `c0 + a
        /// sin(w s) + b cos(w s)` (the Gauss–Legendre pieces) beside a
        /// linear one (exact) is the closed form of `int_0^h u_1^2 +
        /// u_2^2 ds`.
        #[test]
        fn the_energy_of_a_fourier_input_is_its_closed_form(
            c0 in -2.0..2.0f64,
            a in -2.0..2.0f64,
            b in -2.0..2.0f64,
            w in 0.1..20.0f64,
            h in 0.1..3.0f64,
            lin in prop::collection::vec(-2.0..2.0f64, 2),
        ) {
            let u = Controls::new(
                vec![ControlSegment::new(h, vec![
                    Input::Fourier { c0, terms: vec![(w, a, b)] },
                    Input::Poly(UPoly::new(lin.clone())),
                ])],
                None,
            ).unwrap();
            let (s1, c1) = (w * h).sin_cos();
            let (s2, c2) = (2.0 * w * h).sin_cos();
            let fourier = c0 * c0 * h
                + a * a * (0.5 * h - s2 / (4.0 * w))
                + b * b * (0.5 * h + s2 / (4.0 * w))
                + 2.0 * c0 * a * (1.0 - c1) / w
                + 2.0 * c0 * b * s1 / w
                + a * b * (1.0 - c2) / (2.0 * w);
            let linear = lin[0] * lin[0] * h + lin[0] * lin[1] * h * h + lin[1] * lin[1] * h.powi(3) / 3.0;
            let want = fourier + linear;
            let got = control_energy(&u);
            prop_assert!((got - want).abs() <= 1e-12 * (1.0 + want), "{got} vs {want}");
        }

        /// The winding bound's ellipse is the one with foci `a`, `b` and
        /// string `s`: its boundary points are `s` away from the foci
        /// together.
        #[test]
        fn the_focal_ellipse_has_its_foci(
            a in prop::collection::vec(-1.0..1.0f64, 2),
            b in prop::collection::vec(-1.0..1.0f64, 2),
            extra in 0.0..2.0f64,
        ) {
            let (a, b) = ([a[0], a[1]], [b[0], b[1]]);
            let s = (b[0] - a[0]).hypot(b[1] - a[1]) + extra;
            let (m, t, r) = focal_ellipse(a, b, s);
            for k in 0..16 {
                let phi = k as f64 * std::f64::consts::TAU / 16.0;
                let (e1, e2) = (phi.cos(), phi.sin());
                let y = [
                    m[0] + r[0] * e1 * t[0][0] + r[1] * e2 * t[1][0],
                    m[1] + r[0] * e1 * t[0][1] + r[1] * e2 * t[1][1],
                ];
                let sum = (y[0] - a[0]).hypot(y[1] - a[1]) + (y[0] - b[0]).hypot(y[1] - b[1]);
                prop_assert!((sum - s).abs() <= 1e-12 * (1.0 + s), "{sum} vs {s}");
            }
        }
    }
}
