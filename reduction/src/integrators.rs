//! Lie-group integrators for `g' = A(t) g` on matrix groups.

use std::fmt;

use nalgebra::DMatrix;

use lie_groups::MatrixRepresentation;

use crate::error::ReductionError;

/// A fixed-step integrator for `g' = A(t) g` on matrix groups, with the
/// step `h = (t1 - t0) / n`. Each method's formulas, order conditions and
/// references follow.
///
/// For a matrix group the equation on the group, `g' g^-1 = -sum_a b_a(t) a_a`,
/// reads `g'(t) = A(t) g(t)` with `A(t) = -sum_a b_a(t) A_a`, where the
/// `A_a` are the matrices of a faithful representation. Every
/// [`GroupIntegrator`] advances `g` with a fixed step `h = (t1 - t0) / n`:
///
/// - [`GroupIntegrator::Rkmk4`], Runge–Kutta–Munthe-Kaas of order 4. Write
///   `g(t + s) = exp(u(s)) g(t)`; then `u' = dexp_u^-1(A(t + s))`, `u(0) = 0`,
///   with `dexp_u^-1 = sum_k B_k / k! ad_u^k` (Bernoulli numbers). Since
///   `u = O(h)` and `B_3 = 0`, the truncation
///   `u' = A - 1/2 [u, A] + 1/12 [u, [u, A]]` changes `u(h)` by `O(h^5)`,
///   and the classical RK4 tableau applied to it gives order 4; then
///   `g(t + h) = exp(u(h)) g(t)`. Four evaluations of `A`, one exponential.
/// - [`GroupIntegrator::Magnus4`], the fourth-order Magnus method with
///   two-point Gauss–Legendre nodes: `A1 = A(t + (1/2 - sqrt3/6) h)`,
///   `A2 = A(t + (1/2 + sqrt3/6) h)`,
///   `Omega = h/2 (A1 + A2) + sqrt3/12 h^2 [A2, A1]`,
///   `g(t + h) = exp(Omega) g(t)`. Two evaluations, one exponential; exact
///   (to rounding) when `A` is constant.
/// - [`GroupIntegrator::CrouchGrossman3`], the three-stage Crouch–Grossman
///   method of order 3: stages `Y_1 = g`, `Y_i = exp(h a_i,i-1 K_i-1) ...
///   exp(h a_i1 K_1) g`, `K_i = A(t + c_i h)`, and
///   `g(t + h) = exp(h b_3 K_3) exp(h b_2 K_2) exp(h b_1 K_1) g`, with
///   `c = (0, 3/4, 17/24)`, `a21 = 3/4`, `a31 = 119/216`, `a32 = 17/108`,
///   `b = (13/51, -2/3, 24/17)` (Crouch & Grossman 1993; the same
///   coefficients in Owren & Marthinsen 1999). They satisfy the five order
///   conditions of order 3 — the four classical ones, `sum b_i = 1`,
///   `sum b_i c_i = 1/2`, `sum b_i c_i^2 = 1/3`, `sum b_i a_ij c_j = 1/6`,
///   and the non-commutative one
///   `sum b_i^2 c_i + 2 sum_(i<j) b_i c_i b_j = 1/3` — checked in exact
///   rationals in the tests, with the order measured numerically. When
///   `A` depends on `t` only, the stages do not enter (the `K_i` are
///   `A(t + c_i h)` whatever the `Y_i`), so a step is three evaluations and
///   three exponentials.
/// - [`GroupIntegrator::Rk4Entries`], the classical Runge–Kutta method of
///   order 4 on the matrix entries, `Y' = A(t) Y`: a baseline that drifts
///   off the group (an orthogonality or determinant defect growing like
///   `h^4` per unit time) where the three methods above stay on it to
///   rounding, because every update is a product with exponentials of
///   algebra elements.
///
/// The exponentials are nalgebra's (Padé approximants with scaling and
/// squaring); commutators are matrix commutators `[X, Y] = XY - YX`.
///
/// References: A. Iserles, H. Z. Munthe-Kaas, S. P. Nørsett, A. Zanna,
/// "Lie-group methods", Acta Numerica 9 (2000) 215–365 (RKMK, Magnus);
/// P. E. Crouch, R. Grossman, "Numerical integration of ordinary
/// differential equations on manifolds", J. Nonlinear Sci. 3 (1993) 1–33;
/// B. Owren, A. Marthinsen, "Runge–Kutta methods adapted to manifolds and
/// based on rigid frames", BIT 39 (1999) 116–142 (order conditions of
/// Crouch–Grossman methods).
///
/// Invalid input is an [`IntegratorError`], never a panic: no steps,
/// non-finite times or entries, a `g0` that is not square, an `A(t)` of
/// another size than `g0`, controls of the wrong length, a step too large
/// to exponentiate.
///
/// # Examples
///
/// Rigid-body attitude on `SO(3)` with `b(t) = (cos t, sin 2t, 1 + t/2)`:
/// the Magnus solution stays orthogonal to rounding, and agrees with RKMK.
///
/// ```
/// use lie_groups::MatrixRepresentation;
/// use lie_reduction::{GroupIntegrator, integrate_group, integrate_lie_system};
/// use nalgebra::DMatrix;
///
/// let so3 = MatrixRepresentation::builtin("so3").unwrap();
/// let b = |t: f64| vec![t.cos(), (2.0 * t).sin(), 1.0 + t / 2.0];
/// let id = DMatrix::<f64>::identity(3, 3);
/// let g = integrate_lie_system(GroupIntegrator::Magnus4, &so3, b, &id, 0.0, 2.0, 200).unwrap();
/// assert!((g.transpose() * &g - &id).amax() < 1e-13);
///
/// // The same equation as g' = A(t) g with A(t) = -sum_a b_a(t) A_a:
/// let a = |t: f64| -so3.element(&b(t));
/// let h = integrate_group(GroupIntegrator::Rkmk4, a, &id, 0.0, 2.0, 200).unwrap();
/// assert!((g - h).amax() < 1e-7);
///
/// // Bad input is an error:
/// assert!(integrate_group(GroupIntegrator::Rkmk4, |_| id.clone(), &id, 0.0, 1.0, 0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GroupIntegrator {
    /// Runge–Kutta–Munthe-Kaas, classical RK4 tableau on the truncated
    /// `dexp^-1` equation; order 4, on the group.
    Rkmk4,
    /// Fourth-order Magnus method with two Gauss–Legendre nodes; order 4,
    /// on the group.
    Magnus4,
    /// Three-stage Crouch–Grossman method (Crouch & Grossman 1993); order
    /// 3, on the group.
    CrouchGrossman3,
    /// Classical RK4 on the matrix entries; order 4, drifts off the group.
    Rk4Entries,
}

impl GroupIntegrator {
    /// All the methods, in declaration order.
    pub const ALL: [GroupIntegrator; 4] = [
        GroupIntegrator::Rkmk4,
        GroupIntegrator::Magnus4,
        GroupIntegrator::CrouchGrossman3,
        GroupIntegrator::Rk4Entries,
    ];

    /// The classical order `p`: the global error is `O(h^p)`.
    pub fn order(self) -> u32 {
        match self {
            GroupIntegrator::Rkmk4 | GroupIntegrator::Magnus4 | GroupIntegrator::Rk4Entries => 4,
            GroupIntegrator::CrouchGrossman3 => 3,
        }
    }

    /// Whether every step is a product with exponentials of algebra
    /// elements, so that the solution stays on the group to rounding.
    pub fn stays_on_group(self) -> bool {
        !matches!(self, GroupIntegrator::Rk4Entries)
    }

    /// A short name: `rkmk4`, `magnus4`, `cg3`, `rk4-entries`.
    pub fn name(self) -> &'static str {
        match self {
            GroupIntegrator::Rkmk4 => "rkmk4",
            GroupIntegrator::Magnus4 => "magnus4",
            GroupIntegrator::CrouchGrossman3 => "cg3",
            GroupIntegrator::Rk4Entries => "rk4-entries",
        }
    }
}

impl fmt::Display for GroupIntegrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Errors of the group integrators.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegratorError {
    /// The number of steps is zero.
    #[error("the number of steps must be at least 1, got 0")]
    NoSteps,
    /// A time, an entry or the step size is NaN or infinite.
    #[error("{what} is not finite ({value})")]
    NotFinite {
        /// What is not finite (named, with its position).
        what: String,
        /// The value.
        value: f64,
    },
    /// The initial value is not a non-empty square matrix.
    #[error("g0 must be a non-empty square matrix, got {rows}x{cols}")]
    NotSquare {
        /// Rows of `g0`.
        rows: usize,
        /// Columns of `g0`.
        cols: usize,
    },
    /// `A(t)` is not of the size of `g0`.
    #[error("A(t) at t = {t} is {rows}x{cols}, but g0 is {size}x{size}")]
    SizeMismatch {
        /// Where `A` was evaluated.
        t: f64,
        /// The size of `g0`.
        size: usize,
        /// Rows of `A(t)`.
        rows: usize,
        /// Columns of `A(t)`.
        cols: usize,
    },
    /// The coefficients `b(t)` do not fit the representation.
    #[error("controls b(t) at t = {t}: {detail}")]
    Controls {
        /// Where `b` was evaluated.
        t: f64,
        /// What is wrong.
        detail: String,
    },
    /// The algebra element of a step is too large for the matrix
    /// exponential (its powers would overflow).
    #[error(
        "the step from t = {t} exponentiates a matrix of norm {norm:e}, too large for exp; use more steps"
    )]
    StepTooLarge {
        /// The start of the step.
        t: f64,
        /// The 1-norm of the matrix to exponentiate.
        norm: f64,
    },
}

impl From<IntegratorError> for ReductionError {
    fn from(e: IntegratorError) -> ReductionError {
        match e {
            IntegratorError::Controls { .. } => ReductionError::Controls {
                segment: 0,
                detail: e.to_string(),
            },
            other => ReductionError::GroupIntegrator(other),
        }
    }
}

/// Integrates `g' = A(t) g` from `g(t0) = g0` to `t1` in `steps` equal
/// steps and returns `g(t1)`. `t1 < t0` integrates backwards; `t1 == t0`
/// returns `g0`.
///
/// `a(t)` must lie in the Lie algebra of the group for the on-group
/// methods to stay on it (it is not checked; only its size and finiteness
/// are).
///
/// # Errors
///
/// [`IntegratorError::NoSteps`] for `steps == 0`;
/// [`IntegratorError::NotFinite`] for non-finite times, entries of `g0`
/// or `A(t)`, or a solution that overflows;
/// [`IntegratorError::NotSquare`] for an empty or non-square `g0`;
/// [`IntegratorError::SizeMismatch`] when `A(t)` is not of the size of
/// `g0`; [`IntegratorError::StepTooLarge`] when a step is too large to
/// exponentiate.
pub fn integrate_group(
    method: GroupIntegrator,
    a: impl Fn(f64) -> DMatrix<f64>,
    g0: &DMatrix<f64>,
    t0: f64,
    t1: f64,
    steps: usize,
) -> Result<DMatrix<f64>, IntegratorError> {
    let field = TimeField(|t| Ok(a(t)));
    run(method, &field, g0, t0, t1, steps, |_, _| {})
}

/// Like [`integrate_group`], returning all `steps + 1` points `(t_k, g(t_k))`,
/// `t_k = t0 + k h` (the last one exactly `t1`), starting with `(t0, g0)`.
///
/// # Errors
///
/// As [`integrate_group`].
pub fn integrate_group_path(
    method: GroupIntegrator,
    a: impl Fn(f64) -> DMatrix<f64>,
    g0: &DMatrix<f64>,
    t0: f64,
    t1: f64,
    steps: usize,
) -> Result<Vec<(f64, DMatrix<f64>)>, IntegratorError> {
    let field = TimeField(|t| Ok(a(t)));
    let mut path = Vec::with_capacity(steps.saturating_add(1).min(1 << 20));
    run(method, &field, g0, t0, t1, steps, |t, g| {
        path.push((t, g.clone()));
    })?;
    Ok(path)
}

/// Integrates the equation on the group `g' g^-1 = -sum_a b_a(t) a_a`
/// in the representation `rep`, i.e. `g' = A(t) g` with
/// `A(t) = -sum_a b_a(t) A_a`, from `g(t0) = g0` to `t1` in `steps` steps;
/// `b(t)` gives all `n` coefficients, indexed by the basis.
///
/// # Errors
///
/// As [`integrate_group`], and [`IntegratorError::Controls`] when `b(t)`
/// does not have one finite value per generator.
pub fn integrate_lie_system(
    method: GroupIntegrator,
    rep: &MatrixRepresentation,
    b: impl Fn(f64) -> Vec<f64>,
    g0: &DMatrix<f64>,
    t0: f64,
    t1: f64,
    steps: usize,
) -> Result<DMatrix<f64>, IntegratorError> {
    let n = rep.generators().len();
    let field = TimeField(|t| {
        let bt = b(t);
        if bt.len() != n {
            return Err(IntegratorError::Controls {
                t,
                detail: format!("{} values, the representation has {n} generators", bt.len()),
            });
        }
        if let Some((i, x)) = bt.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(IntegratorError::Controls {
                t,
                detail: format!("b{} = {x} is not finite", i + 1),
            });
        }
        Ok(-rep.element(&bt))
    });
    run(method, &field, g0, t0, t1, steps, |_, _| {})
}

// ---------------------------------------------------------------------------
// The methods.

/// The Crouch–Grossman coefficients as exact fractions `(num, den)`.
struct CgTableau {
    c: [(i64, i64); 3],
    a21: (i64, i64),
    a31: (i64, i64),
    a32: (i64, i64),
    b: [(i64, i64); 3],
}

/// Crouch & Grossman (1993), also Owren & Marthinsen (1999), Table 1.
const CG3: CgTableau = CgTableau {
    c: [(0, 1), (3, 4), (17, 24)],
    a21: (3, 4),
    a31: (119, 216),
    a32: (17, 108),
    b: [(13, 51), (-2, 3), (24, 17)],
};

fn frac(p: (i64, i64)) -> f64 {
    p.0 as f64 / p.1 as f64
}

/// Matrices larger than this (1-norm) are not exponentiated: nalgebra
/// forms their sixth power before scaling, which would overflow.
const EXP_NORM_LIMIT: f64 = 1e30;

/// The coefficient field `A(t, g)`. For the public API it depends on `t`
/// only and the state is never formed.
trait Generator {
    /// `A` at time `t` and state `g()` (computed only when needed).
    fn at(&self, t: f64, g: &dyn Fn() -> DMatrix<f64>) -> Result<DMatrix<f64>, IntegratorError>;
}

struct TimeField<F>(F);

impl<F> Generator for TimeField<F>
where
    F: Fn(f64) -> Result<DMatrix<f64>, IntegratorError>,
{
    fn at(&self, t: f64, _g: &dyn Fn() -> DMatrix<f64>) -> Result<DMatrix<f64>, IntegratorError> {
        (self.0)(t)
    }
}

/// `A` at `t`, checked for size and finiteness.
fn eval<G: Generator + ?Sized>(
    field: &G,
    t: f64,
    size: usize,
    g: &dyn Fn() -> DMatrix<f64>,
) -> Result<DMatrix<f64>, IntegratorError> {
    let a = field.at(t, g)?;
    if a.nrows() != size || a.ncols() != size {
        return Err(IntegratorError::SizeMismatch {
            t,
            size,
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    if let Some((k, x)) = a.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        // Column-major storage: k = i + j * size.
        return Err(IntegratorError::NotFinite {
            what: format!(
                "entry ({}, {}) of A(t) at t = {t}",
                k % size + 1,
                k / size + 1
            ),
            value: *x,
        });
    }
    Ok(a)
}

fn commutator(x: &DMatrix<f64>, y: &DMatrix<f64>) -> DMatrix<f64> {
    x * y - y * x
}

/// `dexp_u^-1(a)` truncated for order 4: `a - [u, a]/2 + [u, [u, a]]/12`.
fn dexpinv(u: &DMatrix<f64>, a: &DMatrix<f64>) -> DMatrix<f64> {
    let ua = commutator(u, a);
    let uua = commutator(u, &ua);
    a - ua * 0.5 + uua * (1.0 / 12.0)
}

/// The matrix exponential, refusing matrices whose powers would overflow.
fn checked_exp(m: &DMatrix<f64>, t: f64) -> Result<DMatrix<f64>, IntegratorError> {
    let norm = m
        .column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !norm.is_finite() || norm > EXP_NORM_LIMIT {
        return Err(IntegratorError::StepTooLarge { t, norm });
    }
    Ok(m.exp())
}

/// One step from `(t, g)` of size `h`.
fn step<G: Generator + ?Sized>(
    method: GroupIntegrator,
    field: &G,
    t: f64,
    h: f64,
    g: &DMatrix<f64>,
) -> Result<DMatrix<f64>, IntegratorError> {
    let m = g.nrows();
    let at = |s: f64, y: &dyn Fn() -> DMatrix<f64>| eval(field, s, m, y);
    match method {
        GroupIntegrator::Rk4Entries => {
            let k1 = at(t, &|| g.clone())? * g;
            let y2 = g + &k1 * (h / 2.0);
            let k2 = at(t + h / 2.0, &|| y2.clone())? * &y2;
            let y3 = g + &k2 * (h / 2.0);
            let k3 = at(t + h / 2.0, &|| y3.clone())? * &y3;
            let y4 = g + &k3 * h;
            let k4 = at(t + h, &|| y4.clone())? * &y4;
            Ok(g + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
        }
        GroupIntegrator::Rkmk4 => {
            // k_i = h dexp^-1_{U_i}(A(t + c_i h, exp(U_i) g)), U_i = sum_j a_ij k_j.
            let k1 = at(t, &|| g.clone())? * h;
            let u2 = &k1 * 0.5;
            let k2 = dexpinv(&u2, &at(t + h / 2.0, &|| u2.exp() * g)?) * h;
            let u3 = &k2 * 0.5;
            let k3 = dexpinv(&u3, &at(t + h / 2.0, &|| u3.exp() * g)?) * h;
            let k4 = dexpinv(&k3, &at(t + h, &|| k3.exp() * g)?) * h;
            let u = (k1 + (k2 + &k3) * 2.0 + k4) * (1.0 / 6.0);
            Ok(checked_exp(&u, t)? * g)
        }
        GroupIntegrator::Magnus4 => {
            let d = 3f64.sqrt() / 6.0;
            // The Magnus method needs A independent of g; the state passed
            // here is only a placeholder.
            let a1 = at(t + (0.5 - d) * h, &|| g.clone())?;
            let a2 = at(t + (0.5 + d) * h, &|| g.clone())?;
            let omega =
                (&a1 + &a2) * (h / 2.0) + commutator(&a2, &a1) * (3f64.sqrt() / 12.0 * h * h);
            Ok(checked_exp(&omega, t)? * g)
        }
        GroupIntegrator::CrouchGrossman3 => {
            let [c1, c2, c3] = CG3.c.map(frac);
            let [b1, b2, b3] = CG3.b.map(frac);
            let (a21, a31, a32) = (frac(CG3.a21), frac(CG3.a31), frac(CG3.a32));
            let k1 = at(t + c1 * h, &|| g.clone())?;
            let k2 = at(t + c2 * h, &|| (&k1 * (h * a21)).exp() * g)?;
            let k3 = at(t + c3 * h, &|| {
                (&k2 * (h * a32)).exp() * (&k1 * (h * a31)).exp() * g
            })?;
            let e1 = checked_exp(&(k1 * (h * b1)), t)?;
            let e2 = checked_exp(&(k2 * (h * b2)), t)?;
            let e3 = checked_exp(&(k3 * (h * b3)), t)?;
            Ok(e3 * (e2 * (e1 * g)))
        }
    }
}

/// Validates the input and runs `steps` steps, calling `on_step(t, g)` at
/// `t0` and after every step.
fn run<G: Generator + ?Sized>(
    method: GroupIntegrator,
    field: &G,
    g0: &DMatrix<f64>,
    t0: f64,
    t1: f64,
    steps: usize,
    mut on_step: impl FnMut(f64, &DMatrix<f64>),
) -> Result<DMatrix<f64>, IntegratorError> {
    if steps == 0 {
        return Err(IntegratorError::NoSteps);
    }
    for (name, t) in [("t0", t0), ("t1", t1)] {
        if !t.is_finite() {
            return Err(IntegratorError::NotFinite {
                what: format!("the time {name}"),
                value: t,
            });
        }
    }
    let (rows, cols) = g0.shape();
    if rows == 0 || rows != cols {
        return Err(IntegratorError::NotSquare { rows, cols });
    }
    if let Some((k, x)) = g0.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(IntegratorError::NotFinite {
            what: format!("entry ({}, {}) of g0", k % rows + 1, k / rows + 1),
            value: *x,
        });
    }
    let h = (t1 - t0) / steps as f64;
    if !h.is_finite() {
        return Err(IntegratorError::NotFinite {
            what: "the step size (t1 - t0) / steps".into(),
            value: h,
        });
    }
    let time = |k: usize| if k == steps { t1 } else { t0 + k as f64 * h };
    let mut g = g0.clone();
    on_step(t0, &g);
    for k in 0..steps {
        let (ta, tb) = (time(k), time(k + 1));
        g = step(method, field, ta, tb - ta, &g)?;
        if let Some(x) = g.iter().find(|x| !x.is_finite()) {
            return Err(IntegratorError::NotFinite {
                what: format!("the solution at t = {tb} (step {} of {steps})", k + 1),
                value: *x,
            });
        }
        on_step(tb, &g);
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::Rational;
    use lie_ode::{Options, integrate};

    fn so3() -> MatrixRepresentation {
        MatrixRepresentation::builtin("so3").unwrap()
    }

    fn sl2() -> MatrixRepresentation {
        MatrixRepresentation::builtin("sl2").unwrap()
    }

    fn b_so3(t: f64) -> Vec<f64> {
        vec![t.cos(), (2.0 * t).sin(), 1.0 + t / 2.0]
    }

    fn b_sl2(t: f64) -> Vec<f64> {
        vec![1.0 + 0.5 * t.sin(), t.cos() - 0.3 * t, 0.8 + 0.4 * t * t]
    }

    /// `g(t1)` for `g' = F(t, g) g` by adaptive DOP853 on the entries.
    fn reference(
        f: impl Fn(f64, &DMatrix<f64>) -> DMatrix<f64>,
        g0: &DMatrix<f64>,
        t0: f64,
        t1: f64,
    ) -> DMatrix<f64> {
        let m = g0.nrows();
        let opts = Options {
            rtol: 1e-14,
            atol: 1e-15,
            ..Options::default()
        };
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
            let g = DMatrix::from_column_slice(m, m, y);
            let d = f(t, &g) * &g;
            dy.copy_from_slice(d.as_slice());
            Ok(())
        };
        let sol = integrate(rhs, t0, g0.as_slice(), t1, &opts).unwrap();
        DMatrix::from_column_slice(m, m, &sol.y)
    }

    fn q(p: (i64, i64)) -> Rational {
        Rational::new(p.0, p.1)
    }

    #[test]
    fn crouch_grossman_order_conditions_exactly() {
        let c = CG3.c.map(q);
        let b = CG3.b.map(q);
        let zero = Rational::from(0);
        let a = [
            [zero.clone(), zero.clone(), zero.clone()],
            [q(CG3.a21), zero.clone(), zero.clone()],
            [q(CG3.a31), q(CG3.a32), zero.clone()],
        ];
        // Row sums are the nodes.
        for i in 0..3 {
            let s = a[i].iter().fold(zero.clone(), |s, x| &s + x);
            assert_eq!(s, c[i]);
        }
        let sum = |f: &dyn Fn(usize) -> Rational| (0..3).fold(zero.clone(), |s, i| &s + &f(i));
        assert_eq!(sum(&|i| b[i].clone()), Rational::from(1));
        assert_eq!(sum(&|i| &b[i] * &c[i]), Rational::new(1, 2));
        assert_eq!(sum(&|i| &b[i] * &(&c[i] * &c[i])), Rational::new(1, 3));
        assert_eq!(
            sum(&|i| sum(&|j| &b[i] * &(&a[i][j] * &c[j]))),
            Rational::new(1, 6)
        );
        // The non-classical condition of Crouch-Grossman methods.
        let nc = &sum(&|i| &(&b[i] * &b[i]) * &c[i])
            + &(&Rational::from(2)
                * &sum(&|i| {
                    sum(&|j| {
                        if i < j {
                            &(&b[i] * &c[i]) * &b[j]
                        } else {
                            zero.clone()
                        }
                    })
                }));
        assert_eq!(nc, Rational::new(1, 3));
        // Equivalently, from the Magnus expansion for A(t) = A0 + t A1:
        // sum_(i>j) b_i b_j (c_i - c_j) = 1/6.
        let m = sum(&|i| {
            sum(&|j| {
                if i > j {
                    &(&b[i] * &b[j]) * &(&c[i] - &c[j])
                } else {
                    zero.clone()
                }
            })
        });
        assert_eq!(m, Rational::new(1, 6));
    }

    /// Ratios of successive errors under step halving.
    fn ratios(errors: &[f64]) -> Vec<f64> {
        errors.windows(2).map(|w| w[0] / w[1]).collect()
    }

    fn check_order(name: &str, errors: &[f64], p: u32) {
        let want = 2f64.powi(p as i32);
        let r = ratios(errors);
        eprintln!("{name}: errors {errors:?}, ratios {r:.3?}");
        for x in &r {
            assert!(
                (x / want - 1.0).abs() < 0.1,
                "{name}: errors {errors:?}, ratios {r:?}, want {want}"
            );
        }
    }

    #[test]
    fn orders_on_so3_and_sl2() {
        for (rep, b) in [(so3(), b_so3 as fn(f64) -> Vec<f64>), (sl2(), b_sl2)] {
            let id = DMatrix::<f64>::identity(rep.size(), rep.size());
            let exact = reference(|t, _| -rep.element(&b(t)), &id, 0.0, 2.0);
            for method in GroupIntegrator::ALL {
                let errors: Vec<f64> = [20, 40, 80, 160]
                    .iter()
                    .map(|&n| {
                        let g = integrate_lie_system(method, &rep, b, &id, 0.0, 2.0, n).unwrap();
                        (g - &exact).amax()
                    })
                    .collect();
                check_order(method.name(), &errors, method.order());
            }
        }
    }

    struct StateField<F>(F);

    impl<F: Fn(f64, &DMatrix<f64>) -> DMatrix<f64>> Generator for StateField<F> {
        fn at(
            &self,
            t: f64,
            g: &dyn Fn() -> DMatrix<f64>,
        ) -> Result<DMatrix<f64>, IntegratorError> {
            Ok((self.0)(t, &g()))
        }
    }

    /// With `A = A(t, g)` the Crouch–Grossman stages and the RKMK stage
    /// exponentials matter; the orders hold (this exercises `a_ij`).
    #[test]
    fn orders_with_state_dependent_generator() {
        let rep = so3();
        let f = |t: f64, g: &DMatrix<f64>| {
            // A(t, g) = -sum_a w_a A_a with w = g e3 + (sin t, 0, 1/2).
            let w = [g[(0, 2)] + t.sin(), g[(1, 2)], g[(2, 2)] + 0.5];
            -rep.element(&w)
        };
        let id = DMatrix::<f64>::identity(3, 3);
        let exact = reference(f, &id, 0.0, 2.0);
        for method in [
            GroupIntegrator::Rkmk4,
            GroupIntegrator::CrouchGrossman3,
            GroupIntegrator::Rk4Entries,
        ] {
            let field = StateField(f);
            let errors: Vec<f64> = [40, 80, 160, 320]
                .iter()
                .map(|&n| {
                    let g = run(method, &field, &id, 0.0, 2.0, n, |_, _| {}).unwrap();
                    (g - &exact).amax()
                })
                .collect();
            check_order(method.name(), &errors, method.order());
        }
    }

    #[test]
    fn stays_on_the_group() {
        let id3 = DMatrix::<f64>::identity(3, 3);
        let id2 = DMatrix::<f64>::identity(2, 2);
        for method in GroupIntegrator::ALL {
            let g = integrate_lie_system(method, &so3(), b_so3, &id3, 0.0, 20.0, 2000).unwrap();
            let orth = (g.transpose() * &g - &id3).amax();
            let s = integrate_lie_system(method, &sl2(), b_sl2, &id2, 0.0, 2.0, 2000).unwrap();
            let det = (s.determinant() - 1.0).abs();
            if method.stays_on_group() {
                assert!(orth < 1e-13, "{method}: {orth:e}");
                assert!(det < 1e-13, "{method}: {det:e}");
            } else {
                let coarse =
                    integrate_lie_system(method, &so3(), b_so3, &id3, 0.0, 20.0, 100).unwrap();
                let drift = (coarse.transpose() * &coarse - &id3).amax();
                assert!(drift > 1e-10, "{method}: {drift:e}");
            }
        }
    }

    #[test]
    fn constant_generator_is_exact() {
        let a = so3().element(&[0.3, -1.1, 0.7]);
        let g0 = so3().element(&[0.2, 0.1, -0.4]).exp();
        let exact = (&a * 3.0).exp() * &g0;
        for method in [
            GroupIntegrator::Magnus4,
            GroupIntegrator::Rkmk4,
            GroupIntegrator::CrouchGrossman3,
        ] {
            let g = integrate_group(method, |_| a.clone(), &g0, 0.0, 3.0, 50).unwrap();
            assert!((g - &exact).amax() < 1e-13, "{method}");
        }
    }

    #[test]
    fn path_has_all_points() {
        let a = so3().element(&[0.0, 0.0, 1.0]);
        let id = DMatrix::<f64>::identity(3, 3);
        let path = integrate_group_path(GroupIntegrator::Magnus4, |_| a.clone(), &id, 1.0, 0.0, 4)
            .unwrap();
        assert_eq!(path.len(), 5);
        assert_eq!(path[0].0, 1.0);
        assert_eq!(path[4].0, 0.0);
        assert!((path[2].0 - 0.5).abs() < 1e-15);
        assert!((&path[4].1 - (&a * -1.0).exp()).amax() < 1e-14);
        // t1 == t0 returns g0.
        let g = integrate_group(GroupIntegrator::Rkmk4, |_| a.clone(), &id, 1.0, 1.0, 3).unwrap();
        assert_eq!(g, id);
    }

    #[test]
    fn bad_input() {
        use IntegratorError as E;
        let id = DMatrix::<f64>::identity(3, 3);
        let a = |_t: f64| DMatrix::<f64>::zeros(3, 3);
        let m = GroupIntegrator::Rkmk4;
        assert_eq!(integrate_group(m, a, &id, 0.0, 1.0, 0), Err(E::NoSteps));
        assert!(matches!(
            integrate_group(m, a, &id, f64::NAN, 1.0, 5),
            Err(E::NotFinite { .. })
        ));
        assert!(matches!(
            integrate_group(m, a, &id, 0.0, f64::INFINITY, 5),
            Err(E::NotFinite { .. })
        ));
        assert!(matches!(
            integrate_group(m, a, &id, -f64::MAX, f64::MAX, 1),
            Err(E::NotFinite { .. })
        ));
        let rect = DMatrix::<f64>::zeros(2, 3);
        assert_eq!(
            integrate_group(m, a, &rect, 0.0, 1.0, 5),
            Err(E::NotSquare { rows: 2, cols: 3 })
        );
        let empty = DMatrix::<f64>::zeros(0, 0);
        assert!(matches!(
            integrate_group(m, a, &empty, 0.0, 1.0, 5),
            Err(E::NotSquare { .. })
        ));
        let mut nan = id.clone();
        nan[(1, 2)] = f64::NAN;
        let e = integrate_group(m, a, &nan, 0.0, 1.0, 5).unwrap_err();
        assert!(e.to_string().contains("entry (2, 3) of g0"), "{e}");
        for method in GroupIntegrator::ALL {
            let e =
                integrate_group(method, |_| DMatrix::zeros(2, 2), &id, 0.0, 1.0, 5).unwrap_err();
            assert!(
                matches!(
                    e,
                    E::SizeMismatch {
                        size: 3,
                        rows: 2,
                        cols: 2,
                        ..
                    }
                ),
                "{e}"
            );
            let e = integrate_group(
                method,
                |t| {
                    let mut x = DMatrix::zeros(3, 3);
                    if t > 0.5 {
                        x[(0, 1)] = f64::NAN;
                    }
                    x
                },
                &id,
                0.0,
                1.0,
                5,
            )
            .unwrap_err();
            assert!(e.to_string().contains("entry (1, 2) of A(t)"), "{e}");
            // Overflow of the solution, or a step too large for exp.
            let e = integrate_group(
                method,
                |_| DMatrix::from_element(3, 3, 1e200),
                &id,
                0.0,
                1.0,
                2,
            )
            .unwrap_err();
            assert!(
                matches!(e, E::StepTooLarge { .. } | E::NotFinite { .. }),
                "{e}"
            );
        }
        let e = integrate_lie_system(m, &so3(), |_| vec![1.0, 2.0], &id, 0.0, 1.0, 5).unwrap_err();
        assert!(matches!(e, E::Controls { .. }), "{e}");
        assert!(matches!(
            ReductionError::from(e),
            ReductionError::Controls { .. }
        ));
        let e = integrate_lie_system(m, &so3(), |_| vec![1.0, f64::NAN, 0.0], &id, 0.0, 1.0, 5)
            .unwrap_err();
        assert!(e.to_string().contains("b2 = NaN"), "{e}");
        let e = integrate_lie_system(m, &so3(), b_so3, &DMatrix::identity(2, 2), 0.0, 1.0, 5)
            .unwrap_err();
        assert!(
            matches!(
                e,
                E::SizeMismatch {
                    size: 2,
                    rows: 3,
                    ..
                }
            ),
            "{e}"
        );
        assert!(matches!(
            ReductionError::from(e),
            ReductionError::GroupIntegrator(E::SizeMismatch { .. })
        ));
    }
}
