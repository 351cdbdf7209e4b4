//! The generator, the exponential and the action of `SL(2, R)` on `RP^1`.

use std::sync::OnceLock;

use nalgebra::{DMatrix, Matrix2, Vector2};
use num_dual::DualNum;

use lie_groups::MatrixRepresentation;
use lie_homogeneous::{Action, VectorField};
use lie_reduction::{ReductionError, reduced_generator};

use crate::error::SystemError;

/// The input fields `d_x, x d_x, x^2 d_x` as polynomial fields in `x`.
///
/// # Errors
///
/// Only if the polynomial parser failed (it does not).
pub fn input_fields() -> Result<Vec<VectorField>, SystemError> {
    ["1", "x", "x^2"]
        .iter()
        .map(|c| VectorField::parse(&["x"], &[c]).map_err(SystemError::from))
        .collect()
}

/// `A(b) = -(b0 rho(a1) + b1 rho(a2) + b2 rho(a3)) = [[b1/2, b0], [-b2,
/// -b1/2]]`: the matrix with `g' = A g` for (eqingr) in the library's `sl2`
/// representation, and `(p, q)' = A (p, q)` for the homogeneous coordinates
/// (the signs are derived in [`crate::riccati`], "The action and the signs,
/// derived").
pub fn generator(b: [f64; 3]) -> Matrix2<f64> {
    Matrix2::new(0.5 * b[1], b[0], -b[2], -0.5 * b[1])
}

/// `exp(s A)` for a 2x2 matrix `A`, in closed form: `A = (tr A / 2) I +
/// A0` with `A0^2 = delta I`, `delta = -det A0`, and `exp(s A0) = C I +
/// S A0` with `cosh`/`sinh` (`delta > 0`), `cos`/`sin` (`delta < 0`) or,
/// for `|delta s^2| < 1`, the series `C = sum z^k / (2k)!`,
/// `S = s sum z^k / (2k+1)!` in `z = delta s^2` (summed to rounding), which
/// is exact at `delta = 0` (`exp(s A0) = I + s A0`) and continuous across
/// it.
///
/// The entries grow like `e^(sqrt(delta) |s|)`; they overflow past
/// `sqrt(delta) |s| ≈ 709` (propagating points, [`Riccati::exact_projective`](crate::Riccati::exact_projective)
/// splits segments so that this never happens).
pub fn exp_trace_free(a: &Matrix2<f64>, s: f64) -> Matrix2<f64> {
    let half_tr = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let a0 = a - Matrix2::identity() * half_tr;
    let delta = a0[(0, 0)] * a0[(0, 0)] + a0[(0, 1)] * a0[(1, 0)];
    let z = delta * s * s;
    let (c, sh) = if z.abs() < 1.0 {
        // C = sum z^k/(2k)!, S/s = sum z^k/(2k+1)!; |z| < 1, 14 terms reach
        // 1/28! ~ 3e-30.
        let (mut c, mut sv) = (0.0, 0.0);
        let (mut tc, mut ts) = (1.0, 1.0);
        for k in 0..14 {
            c += tc;
            sv += ts;
            let k2 = 2.0 * k as f64;
            tc *= z / ((k2 + 1.0) * (k2 + 2.0));
            ts *= z / ((k2 + 2.0) * (k2 + 3.0));
        }
        (c, s * sv)
    } else if delta > 0.0 {
        let w = delta.sqrt();
        ((w * s).cosh(), (w * s).sinh() / w)
    } else {
        let w = (-delta).sqrt();
        ((w * s).cos(), (w * s).sin() / w)
    };
    (Matrix2::identity() * c + a0 * sh) * (half_tr * s).exp()
}

/// The Möbius action of `SL(2, R)` on the affine chart `x` of `RP^1`, in
/// coordinates of the second kind `g = exp(g1 a1) exp(g2 a2) exp(g3 a3)`
/// (basis order, product left to right) and the representation of
/// [`generator`]:
/// `g = [[e^(-g2/2) - g1 g3 e^(g2/2), -g1 e^(g2/2)], [g3 e^(g2/2), e^(g2/2)]]`,
/// `Phi(g, x) = (m11 x + m12) / (m21 x + m22)` (infinite where the
/// denominator vanishes: the chart, not the action, is singular there). Its
/// fundamental fields are `d_x, x d_x, x^2 d_x`.
///
/// `A(t) = [[b1/2, b0], [-b2, -b1/2]]` is `-sum_a b_a rho(a_a)` in the
/// representation of `sl(2, R)` whose fundamental fields are `d_x, x d_x,
/// x^2 d_x`; `exp(s A) = C I + S A` by Cayley–Hamilton (`A^2 = delta I`).
#[derive(Clone, Copy, Debug, Default)]
pub struct MobiusAction;

impl Action for MobiusAction {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        1
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let e = (g[1].clone() * 0.5).exp();
        let ei = e.recip();
        let m11 = ei - g[0].clone() * g[2].clone() * e.clone();
        let m12 = -(g[0].clone() * e.clone());
        let m21 = g[2].clone() * e.clone();
        let m22 = e;
        let x = x[0].clone();
        vec![(m11 * x.clone() + m12) / (m21 * x + m22)]
    }
}

pub(crate) fn sl2_rep() -> Result<&'static MatrixRepresentation, SystemError> {
    static REP: OnceLock<Result<MatrixRepresentation, lie_groups::GroupError>> = OnceLock::new();
    REP.get_or_init(|| MatrixRepresentation::builtin("sl2"))
        .as_ref()
        .map_err(|e| SystemError::Group(e.clone()))
}

pub(crate) fn to_dmatrix(m: &Matrix2<f64>) -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]])
}

pub(crate) fn rotation_frame(u: &Vector2<f64>) -> Matrix2<f64> {
    Matrix2::new(u[0], -u[1], u[1], u[0])
}

/// The velocity of the unit representative of a solution:
/// `u' = A u - (u·A u) u`.
pub(crate) fn unit_velocity(a: &Matrix2<f64>, u: &Vector2<f64>) -> Vector2<f64> {
    let au = a * u;
    au - u * u.dot(&au)
}

/// The coordinates of `h' h^-1 = K^-1 (A K - K')` (eq:--5 with `g_1 = K`)
/// by the library's [`reduced_generator`], and the check that it lies in
/// the subgroup.
pub(crate) fn stabiliser_generator(
    b: [f64; 3],
    k: &Matrix2<f64>,
    k_dot: &Matrix2<f64>,
    subgroup: &[usize],
    t: f64,
) -> Result<[f64; 3], SystemError> {
    let rep = sl2_rep()?;
    let (c, outside) = reduced_generator(rep, subgroup, &to_dmatrix(k), &to_dmatrix(k_dot), &b)?;
    let scale = 1.0 + generator(b).norm();
    let cond = k.norm() * k.try_inverse().map_or(f64::INFINITY, |i| i.norm());
    if outside.is_nan() || outside > 1e-9 * scale * cond || c.iter().any(|v| !v.is_finite()) {
        return Err(SystemError::Reduction(ReductionError::NotInSubalgebra {
            component: format!("outside the stabiliser at t = {t}"),
            value: format!(
                "{outside:.3e} (frame condition number {cond:.1e}: the particular solutions are too close)"
            ),
        }));
    }
    Ok([c[0], c[1], c[2]])
}
