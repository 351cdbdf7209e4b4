//! Paper reproduction tests of `lie-systems`: Section 4 of "Motion on Lie
//! groups and its applications in Control Theory" for the concrete systems.
//!
//! Every formula the paper prints for the kinematic car (Section 4.2) is
//! re-derived numerically, with automatic differentiation (`num-dual`), at
//! random points, and compared with the printed expression; where the paper
//! is wrong the test says so and asserts that the printed formula fails:
//!
//! - the brackets `Y3 = [Y1, Y2]` (printed correctly) and `Y4 = [Y1, Y3]`
//!   (printed `sec^2(theta) sec^2(phi) d_y`; it is `sec^3(theta)`);
//! - the feedback (feedback_Kinem_car) and the change of coordinates
//!   (chan_coor_Kinem_car) turn (sist_Murr_Sas) into (chain_form);
//! - the printed inverse change of coordinates (the minus sign in `phi` is a
//!   misprint);
//! - the new input fields `X1, X2` read as (inp_vf_kin_car_with_feedb_new_cor)
//!   in the chained coordinates, their brackets (comm_rels_Murr_Sas_lin);
//! - the general solution of (chain_form) with `v` from (sist_vs_Murr_Sas),
//!   mapped back to the car, against `KinematicCar`'s exact simulation.
//!
//! For the planar rigid body with two oscillators (Section 4.1): the closure
//! of `RigidBody`'s fields is `g4` (comm_lie_alg_rb_two_osc) with the printed
//! `X3`, `X4`, and its exact solution is the paper's general solution
//! (printed after accion_rb_two_oscil_coord_can_2nd_class) with `v` from the
//! quadratures (sol_vs__rb_two_oscil), computed with [`Poly::integrate`].

use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::LazyLock;

use lie_core::paper;
use lie_core::{Poly, Rational, Var, catalogue};
use lie_systems::{
    Chained, ControlSystem, Controls, Feedback, KinematicCar, Method, RigidBody, SimOptions,
    chained_coordinates, new_input_fields, simulate, wrap_angle,
};
use lie_tests::support::*;
use num_dual::{Dual, Dual64, DualNum};
use proptest::prelude::*;

static CAR: LazyLock<KinematicCar> =
    LazyLock::new(|| KinematicCar::new(1.0).expect("the paper's wheelbase"));
static RIGID_BODY: LazyLock<RigidBody> = LazyLock::new(RigidBody::new);
static CHAINED4: LazyLock<Chained> = LazyLock::new(|| Chained::new(4).expect("N = 4"));

// ---------------------------------------------------------------------------
// Vector fields on (x, y, theta, phi) over dual numbers, and their brackets
// ---------------------------------------------------------------------------

/// A vector field on `R^4` that can be evaluated over any dual number type,
/// so that its derivatives (and those of its brackets) come from automatic
/// differentiation.
trait Field {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 4]) -> [D; 4];
}

/// `DF(x) v`: the derivative of `F` at `x` in the direction `v` (forward
/// mode: evaluate `F` at `x + eps v`).
fn jvp<D: DualNum<Primitive = f64> + Copy, F: Field>(f: &F, x: &[D; 4], v: &[D; 4]) -> [D; 4] {
    let xd: [Dual<D>; 4] = std::array::from_fn(|i| Dual::new(x[i], v[i]));
    f.eval(&xd).map(|c| c.eps)
}

/// `[A, B]^i = A^j d_j B^i - B^j d_j A^i`, i.e. `DB A - DA B`.
struct Bracket<A, B>(A, B);

impl<A: Field, B: Field> Field for Bracket<A, B> {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 4]) -> [D; 4] {
        let a = self.0.eval(x);
        let b = self.1.eval(x);
        let db_a = jvp(&self.1, x, &a);
        let da_b = jvp(&self.0, x, &b);
        std::array::from_fn(|i| db_a[i] - da_b[i])
    }
}

fn c<D: DualNum<Primitive = f64>>(v: f64) -> D {
    D::from(v)
}

/// (inp_vf_kin_car): `Y1 = d_x + tan(theta) d_y + tan(phi) sec(theta) d_theta`.
struct Y1;
impl Field for Y1 {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 4]) -> [D; 4] {
        [c(1.0), x[2].tan(), x[3].tan() * x[2].cos().recip(), c(0.0)]
    }
}

/// (inp_vf_kin_car): `Y2 = d_phi`.
struct Y2;
impl Field for Y2 {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D; 4]) -> [D; 4] {
        [c(0.0), c(0.0), c(0.0), c(1.0)]
    }
}

/// The paper's new input fields, written from its text:
/// `X1 = Y1 - 3 sin^2(phi) sec^2(theta) sin(theta) Y2`.
struct PrintedX1;
impl Field for PrintedX1 {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 4]) -> [D; 4] {
        let (th, ph) = (x[2], x[3]);
        let k = ph.sin().powi(2) * th.cos().recip().powi(2) * th.sin() * (-3.0);
        let y1 = Y1.eval(x);
        let y2 = Y2.eval(x);
        std::array::from_fn(|i| y1[i] + k * y2[i])
    }
}

/// `X2 = cos^3(theta) cos^2(phi) Y2`.
struct PrintedX2;
impl Field for PrintedX2 {
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 4]) -> [D; 4] {
        let k = x[2].cos().powi(3) * x[3].cos().powi(2);
        Y2.eval(x).map(|y| k * y)
    }
}

/// (chan_coor_Kinem_car), as printed: `x1 = x, x2 = sec^3(theta) tan(phi),
/// x3 = tan(theta), x4 = y`.
fn printed_change<D: DualNum<Primitive = f64> + Copy>(x: &[D; 4]) -> [D; 4] {
    [
        x[0],
        x[2].cos().recip().powi(3) * x[3].tan(),
        x[2].tan(),
        x[1],
    ]
}

/// The printed inverse: `x = x1, y = x4, theta = arctan(x3)`,
/// `phi = -arctan(x2 / (1 + x3^2)^(3/2))`.
fn printed_inverse(z: &[f64; 4]) -> [f64; 4] {
    let theta = z[2].atan();
    let phi = -(z[1] / (1.0 + z[2] * z[2]).powf(1.5)).atan();
    [z[0], z[3], theta, phi]
}

/// (feedback_Kinem_car), as printed: `c1 = b1`,
/// `c2 = -3 sin^2(phi) sec^2(theta) sin(theta) b1 + cos^3(theta) cos^2(phi) b2`.
fn printed_feedback(x: &[f64; 4], b: &[f64; 2]) -> [f64; 2] {
    let (th, ph) = (x[2], x[3]);
    [
        b[0],
        -3.0 * ph.sin().powi(2) / th.cos().powi(2) * th.sin() * b[0]
            + th.cos().powi(3) * ph.cos().powi(2) * b[1],
    ]
}

/// (sist_Murr_Sas) with `l = 1`, as printed: `x' = c1, y' = c1 tan(theta),
/// phi' = c2, theta' = c1 tan(phi) sec(theta)`.
fn printed_car_rhs(x: &[f64; 4], u: &[f64; 2]) -> [f64; 4] {
    [
        u[0],
        u[0] * x[2].tan(),
        u[0] * x[3].tan() / x[2].cos(),
        u[1],
    ]
}

fn eval_f64<F: Field>(f: &F, x: &[f64; 4]) -> [f64; 4] {
    f.eval(x)
}

/// `dPsi(x) v` for the printed change of coordinates.
fn push_printed(x: &[f64; 4], v: &[f64; 4]) -> [f64; 4] {
    let xd: [Dual64; 4] = std::array::from_fn(|i| Dual64::new(x[i], v[i]));
    printed_change(&xd).map(|d| d.eps)
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (p, q)| m.max((p - q).abs()))
}

// ---------------------------------------------------------------------------
// Section 4.2: the kinematic car
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config(32))]

    /// `Y3 = [Y1, Y2] = -sec(theta) sec^2(phi) d_theta`, as printed.
    #[test]
    fn bracket_y3_as_printed(x in car_point()) {
        let y3 = eval_f64(&Bracket(Y1, Y2), &x);
        let (th, ph) = (x[2], x[3]);
        let printed = [0.0, 0.0, -1.0 / th.cos() / ph.cos().powi(2), 0.0];
        assert_close(&y3, &printed, 1e-12, &format!("Y3 at {x:?}"));
    }

    /// `Y4 = [Y1, Y3]`. The paper prints `sec^2(theta) sec^2(phi) d_y`; the
    /// bracket is `sec^3(theta) sec^2(phi) d_y` (MISPRINT in the paper: the
    /// `d_y` component is `-Y3^theta d_theta(tan theta) = sec(theta)
    /// sec^2(phi) sec^2(theta)`). The `theta` components of `Y1(Y3)` and
    /// `Y3(Y1)` cancel, as the printed form says.
    #[test]
    fn bracket_y4_and_the_misprint(x in car_point()) {
        let y4 = eval_f64(&Bracket(Y1, Bracket(Y1, Y2)), &x);
        let (th, ph) = (x[2], x[3]);
        let sec = 1.0 / th.cos();
        let sec2phi = 1.0 / ph.cos().powi(2);
        let derived = [0.0, sec.powi(3) * sec2phi, 0.0, 0.0];
        assert_close(&y4, &derived, 1e-12, &format!("Y4 at {x:?}"));
        let printed = [0.0, sec.powi(2) * sec2phi, 0.0, 0.0];
        if th.abs() > 0.05 {
            // The printed expression is off by the factor sec(theta).
            let off = max_abs_diff(&y4, &printed);
            prop_assert!(off > 1e-4 * printed[1], "the printed Y4 matched at {x:?}");
            prop_assert!((y4[1] / printed[1] - sec).abs() < 1e-12);
        }
        // Either way Y1..Y4 span the tangent space of R^2 x I x I:
        // det [Y1 Y2 Y3 Y4] = -Y3^theta Y4^y != 0 (expand along d_x, d_phi).
        let y1 = eval_f64(&Y1, &x);
        let y3 = eval_f64(&Bracket(Y1, Y2), &x);
        let m = nalgebra::Matrix4::from_columns(&[
            nalgebra::Vector4::from(y1),
            nalgebra::Vector4::from(eval_f64(&Y2, &x)),
            nalgebra::Vector4::from(y3),
            nalgebra::Vector4::from(y4),
        ]);
        let det = m.determinant();
        prop_assert!((det - (-y3[2] * y4[1])).abs() <= 1e-10 * det.abs());
        prop_assert!(det.abs() > 0.5);
    }

    /// The printed feedback (feedback_Kinem_car) and change of coordinates
    /// (chan_coor_Kinem_car) turn the printed (sist_Murr_Sas) into
    /// (chain_form): `d/dt Psi(x) = (b1, b2, b1 x2, b1 x3)`.
    #[test]
    fn printed_feedback_and_change_give_the_chain_form(
        x in car_point(),
        b in (-2.0..=2.0f64, -2.0..=2.0f64).prop_map(|(p, q)| [p, q]),
    ) {
        let u = printed_feedback(&x, &b);
        let xdot = printed_car_rhs(&x, &u);
        let zdot = push_printed(&x, &xdot);
        let z = printed_change(&x);
        let chain = [b[0], b[1], b[0] * z[1], b[0] * z[2]];
        assert_close(&zdot, &chain, 1e-12, &format!("x = {x:?}, b = {b:?}"));
        // The library's feedback, change and equations for l = 1 are the
        // printed ones.
        let car = &*CAR;
        assert_close(&car.physical_inputs(&x, &b), &u, 1e-14, "physical_inputs");
        assert_close(&car.to_new(&x).unwrap(), &z, 1e-14, "to_new");
        assert_close(&chained_coordinates(1.0, &x), &z, 1e-14, "chained_coordinates");
        let mut dx = [0.0; 4];
        car.rhs(&x, &u, &mut dx).unwrap();
        assert_close(&dx, &xdot, 1e-14, "rhs");
    }

    /// The printed inverse: `theta = arctan(x3)` is right, but
    /// `phi = -arctan(x2 / (1 + x3^2)^(3/2))` is a MISPRINT: from
    /// `x2 = sec^3(theta) tan(phi)`, `tan(phi) = x2 cos^3(theta) = x2 / (1 +
    /// x3^2)^(3/2)`, with a plus sign. The printed formula returns `-phi`;
    /// `KinematicCar::from_new` (with `+arctan`) round-trips.
    #[test]
    fn printed_inverse_change_has_a_sign_misprint(x in car_point()) {
        let z = printed_change(&x);
        let printed = printed_inverse(&z);
        for i in 0..3 {
            prop_assert!((printed[i] - x[i]).abs() < 1e-12, "component {i}: {printed:?} vs {x:?}");
        }
        if x[3].abs() > 1e-3 {
            prop_assert!((printed[3] - x[3]).abs() > 1e-3, "the printed inverse round-tripped at {x:?}");
        }
        prop_assert!((printed[3] + x[3]).abs() < 1e-12, "the printed inverse gives -phi");
        let ours = CAR.from_new(&z).unwrap();
        assert_close(&ours, &x, 1e-12, "from_new(to_new(x))");
    }

    /// The new input fields `X1 = Y1 - 3 sin^2(phi) sec^2(theta) sin(theta) Y2`,
    /// `X2 = cos^3(theta) cos^2(phi) Y2`, pushed forward by the change of
    /// coordinates, are (inp_vf_kin_car_with_feedb_new_cor):
    /// `X1 = d_x1 + x2 d_x3 + x3 d_x4`, `X2 = d_x2`.
    #[test]
    fn new_input_fields_in_the_new_coordinates(x in car_point()) {
        let z = printed_change(&x);
        let x1 = eval_f64(&PrintedX1, &x);
        let x2 = eval_f64(&PrintedX2, &x);
        assert_close(&push_printed(&x, &x1), &[1.0, 0.0, z[1], z[2]], 1e-12, "X1");
        assert_close(&push_printed(&x, &x2), &[0.0, 1.0, 0.0, 0.0], 1e-12, "X2");
        let lib = new_input_fields(1.0, &x);
        assert_close(&lib[0], &x1, 1e-14, "new_input_fields X1");
        assert_close(&lib[1], &x2, 1e-14, "new_input_fields X2");
        // Their brackets in physical coordinates push forward to the printed
        // X3 = [X1, X2] = -d_x3 and X4 = [X1, X3] = d_x4.
        let x3 = eval_f64(&Bracket(PrintedX1, PrintedX2), &x);
        let x4 = eval_f64(&Bracket(PrintedX1, Bracket(PrintedX1, PrintedX2)), &x);
        assert_close(&push_printed(&x, &x3), &[0.0, 0.0, -1.0, 0.0], 1e-10, "X3");
        assert_close(&push_printed(&x, &x4), &[0.0, 0.0, 0.0, 1.0], 1e-10, "X4");
    }
}

/// (inp_vf_kin_car_with_feedb_new_cor) closes on (comm_rels_Murr_Sas_lin) with
/// `X3 = -d_x3`, `X4 = d_x4`, isomorphic (as the identity on `a_i`) to
/// (comm_lie_alg_kin_car_feed).
#[test]
fn chained_form_closure_as_printed() {
    let ls = CHAINED4.lie_system().unwrap();
    let fields = &ls.closure().fields;
    assert_eq!(fields.len(), 4);
    let want: Vec<Vec<Poly>> = paper::CHAINED_FIELDS
        .rows()
        .chain(paper::CHAINED_BRACKET_FIELDS.rows())
        .map(ps)
        .collect();
    for (k, w) in want.iter().enumerate() {
        assert_eq!(fields[k].components(), w.as_slice(), "X{}", k + 1);
    }
    let g = ls.algebra();
    assert_eq!(
        g.nonzero_brackets(),
        catalogue::kinematic_car().nonzero_brackets()
    );
    let one = Rational::from(1);
    let zero = Rational::from(0);
    // [X1, X2] = X3, [X1, X3] = X4, all others zero.
    assert_eq!(
        g.bracket_basis(0, 1),
        vec![zero.clone(), zero.clone(), one.clone(), zero.clone()]
    );
    assert_eq!(
        g.bracket_basis(0, 2),
        vec![zero.clone(), zero.clone(), zero.clone(), one]
    );
    assert_eq!(g.nonzero_brackets().len(), 2);
}

// ---------------------------------------------------------------------------
// General solutions with v by quadratures (Poly::integrate)
// ---------------------------------------------------------------------------

/// The increments of `v3`, `v4` over local time `s` on a segment with
/// constant `b1, b2`, from the segment-start values `B1 = v1`, `B2 = v2`:
/// the antiderivatives in `s` (vanishing at `s = 0`) of the given
/// integrands.
struct Quadratures {
    dv3: Poly,
    dv4: Poly,
}

impl Quadratures {
    fn new(dv3: &str, dv4: &str) -> Quadratures {
        let s = var("s");
        Quadratures {
            dv3: Poly::parse(dv3).unwrap().integrate(s),
            dv4: Poly::parse(dv4).unwrap().integrate(s),
        }
    }

    /// `v(t)` for piecewise-constant controls.
    fn v(&self, pieces: &[(f64, [f64; 2])], t: f64) -> [f64; 4] {
        let mut v = [0.0; 4];
        let mut start = 0.0;
        for (k, &(d, b)) in pieces.iter().enumerate() {
            let last = k + 1 == pieces.len();
            let s = if t <= start + d || last {
                (t - start).clamp(0.0, d)
            } else {
                d
            };
            let values: HashMap<Var, f64> = [
                (var("s"), s),
                (var("b1"), b[0]),
                (var("b2"), b[1]),
                (var("B1"), v[0]),
                (var("B2"), v[1]),
            ]
            .into_iter()
            .collect();
            let at = |p: &Poly| p.eval_with(|x| values[&x]);
            v = [
                v[0] + b[0] * s,
                v[1] + b[1] * s,
                v[2] + at(&self.dv3),
                v[3] + at(&self.dv4),
            ];
            if s < d {
                break;
            }
            start += d;
        }
        v
    }
}

/// (sol_vs__rb_two_oscil) on a segment: `B_i(sigma) = B_i + b_i sigma`,
/// `v3' = b2 B1`, `v4' = b2 (B1^2 / 2 + B1 B2)`.
static RB_QUADRATURES: LazyLock<Quadratures> = LazyLock::new(|| {
    Quadratures::new(
        "b2*(B1 + b1*s)",
        "b2*((B1 + b1*s)^2/2 + (B1 + b1*s)*(B2 + b2*s))",
    )
});

/// (sist_vs_Murr_Sas) on a segment: `v3' = b2 v1`, `v4' = b2 v1^2 / 2`.
static CAR_QUADRATURES: LazyLock<Quadratures> =
    LazyLock::new(|| Quadratures::new("b2*(B1 + b1*s)", "b2*(B1 + b1*s)^2/2"));

/// The paper's general solution of (syst_plan_rb_two_oscil):
/// `Phi(-v, x0) = (x10 + v1, x20 + v2, theta0 - v1 x20^2 + v2 x10^2
/// - 2 (v1 v2 - v3) x20 + 2 v3 x10 - v1 v2^2 + 2 v4)`.
fn rb_paper_solution(v: &[f64; 4], x0: &[f64; 3]) -> [f64; 3] {
    let [v1, v2, v3, v4] = *v;
    let [x10, x20, th0] = *x0;
    [
        x10 + v1,
        x20 + v2,
        th0 - v1 * x20 * x20 + v2 * x10 * x10 - 2.0 * (v1 * v2 - v3) * x20 + 2.0 * v3 * x10
            - v1 * v2 * v2
            + 2.0 * v4,
    ]
}

/// The paper's general solution of (chain_form):
/// `(x10 + v1, x20 + v2, x30 + v1 x20 + v1 v2 - v3,
///   x40 + v1 x30 + v1^2 x20 / 2 + v1^2 v2 / 2 - v1 v3 + v4)`.
fn chain_paper_solution(v: &[f64; 4], z0: &[f64]) -> [f64; 4] {
    let [v1, v2, v3, v4] = *v;
    [
        z0[0] + v1,
        z0[1] + v2,
        z0[2] + v1 * z0[1] + v1 * v2 - v3,
        z0[3] + v1 * z0[2] + v1 * v1 * z0[1] / 2.0 + v1 * v1 * v2 / 2.0 - v1 * v3 + v4,
    ]
}

fn pieces() -> impl Strategy<Value = Vec<(f64, [f64; 2])>> {
    prop::collection::vec(
        (0.1..=1.0f64, -1.0..=1.0f64, -1.0..=1.0f64).prop_map(|(d, p, q)| (d, [p, q])),
        1..=3,
    )
}

fn to_controls(pieces: &[(f64, [f64; 2])]) -> Controls {
    let list: Vec<(f64, Vec<f64>)> = pieces.iter().map(|(d, b)| (*d, b.to_vec())).collect();
    Controls::constant(&list).unwrap()
}

/// The hand formula for one constant segment, as a check on the quadrature
/// helper itself: `v3 = b1 b2 t^2 / 2`, `v4 = b2 (b1^2 / 6 + b1 b2 / 3) t^3`.
#[test]
fn quadratures_for_one_constant_segment() {
    let (b1, b2, t) = (0.7, -0.4, 0.9);
    let v = RB_QUADRATURES.v(&[(1.0, [b1, b2])], t);
    let hand = [
        b1 * t,
        b2 * t,
        b1 * b2 * t * t / 2.0,
        b2 * (b1 * b1 / 6.0 + b1 * b2 / 3.0) * t.powi(3),
    ];
    assert_close(&v, &hand, 1e-15, "rigid body v");
    let v = CAR_QUADRATURES.v(&[(1.0, [b1, b2])], t);
    let hand = [
        b1 * t,
        b2 * t,
        b1 * b2 * t * t / 2.0,
        b2 * b1 * b1 * t.powi(3) / 6.0,
    ];
    assert_close(&v, &hand, 1e-15, "car v");
}

/// The closure of `RigidBody`'s fields is `g4` (comm_lie_alg_rb_two_osc)
/// with the printed `X3 = 2 (x1 + x2) d_theta`, `X4 = 2 d_theta`
/// (comm_camp_vec_rb_two_osc).
#[test]
fn rigid_body_closure_as_printed() {
    let ls = RIGID_BODY.lie_system();
    assert_eq!(
        ls.algebra().nonzero_brackets(),
        catalogue::rigid_body().nonzero_brackets()
    );
    let fields = &ls.closure().fields;
    let want: Vec<Vec<Poly>> = paper::RB_FIELDS
        .rows()
        .chain(paper::RB_BRACKET_FIELDS.rows())
        .map(ps)
        .collect();
    assert_eq!(fields.len(), 4);
    for (k, w) in want.iter().enumerate() {
        assert_eq!(fields[k].components(), w.as_slice(), "X{}", k + 1);
    }
}

proptest! {
    #![proptest_config(config(24))]

    /// `RigidBody`'s exact solution is the paper's general solution with `v`
    /// from (sol_vs__rb_two_oscil), at every sample (angles modulo `2 pi`);
    /// and the library's Wei–Norman `v` is the paper's.
    #[test]
    fn rigid_body_exact_solution_is_the_paper_formula(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -PI..=PI).prop_map(|(a, b, c)| [a, b, c]),
        pieces in pieces(),
    ) {
        let rb = &*RIGID_BODY;
        let u = to_controls(&pieces);
        let traj = simulate(rb, &x0, &u, &SimOptions::new(Method::Exact)).unwrap();
        let lib_v = rb.lie_system().solve_v(&u, &traj.t).unwrap();
        for (k, (t, x)) in traj.t.iter().zip(&traj.states).enumerate() {
            let v = RB_QUADRATURES.v(&pieces, *t);
            assert_close(&lib_v[k], &v, 1e-12, &format!("v at t = {t}"));
            let paper = rb_paper_solution(&v, &x0);
            prop_assert!((x[0] - paper[0]).abs() < 1e-12 && (x[1] - paper[1]).abs() < 1e-12,
                "t = {t}: {x:?} vs {paper:?}");
            prop_assert!(wrap_angle(x[2] - paper[2]).abs() < 1e-11, "t = {t}: theta {} vs {}", x[2], paper[2]);
        }
    }

    /// The paper's general solution of (chain_form), with `v` from
    /// (sist_vs_Murr_Sas), started at the chained coordinates of a car state
    /// and mapped back by the (corrected) inverse change, is
    /// `KinematicCar`'s exact simulation.
    #[test]
    fn car_exact_solution_is_the_paper_chain_form_solution(
        x0 in (-2.0..=2.0f64, -2.0..=2.0f64, -1.0..=1.0f64, -1.0..=1.0f64).prop_map(|(a, b, c, d)| [a, b, c, d]),
        pieces in pieces(),
    ) {
        let car = &*CAR;
        let u = to_controls(&pieces);
        let traj = simulate(car, &x0, &u, &SimOptions::new(Method::Exact)).unwrap();
        let z0 = printed_change(&x0);
        let chain = simulate(&*CHAINED4, &z0, &u, &SimOptions::new(Method::Exact)).unwrap();
        for (k, (t, x)) in traj.t.iter().zip(&traj.states).enumerate() {
            let v = CAR_QUADRATURES.v(&pieces, *t);
            let z = chain_paper_solution(&v, &z0);
            assert_close(&chain.states[k], &z, 1e-12, &format!("chained form at t = {t}"));
            let back = car.from_new(&z).unwrap();
            assert_close(x, &back, 1e-12, &format!("car at t = {t}"));
        }
    }
}
