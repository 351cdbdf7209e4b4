//! Section 4 of the paper, homogeneous spaces: every vector field, bracket
//! and action printed for the planar rigid body with two oscillators
//! (Section 4.1), for `G_4/H` with `H` the centre (Section 4.1), and for the
//! front-wheel driven kinematic car in chained form (Section 4.2), derived
//! by `lie-homogeneous` and compared with the printed formula.
//!
//! The printed formula is always the *expected* value, parsed with
//! [`Poly::parse`] or [`VectorField::parse`]; the *actual* value is derived
//! by the library (Lie closure of the input fields, actions recovered by
//! integrating and composing flows, the quotient `G/H` and its induced
//! action). Every formula checked here is printed correctly in the paper
//! (each was also re-derived by hand), so no test carries a misprint
//! comment.

use lie_core::paper::{self, Printed};
use lie_core::{Poly, Rational, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup};
use lie_homogeneous::{
    FieldSpan, PolynomialAction, Quotient, VectorField, action_from_fields, group_coordinate_names,
};
use lie_tests::support::*;

fn vf(state: &[&str], comps: &[&str]) -> VectorField {
    VectorField::parse(state, comps).unwrap_or_else(|e| panic!("{comps:?}: {e}"))
}

/// Asserts that the composition law of `group` is `printed`, written in the
/// paper's letters `(a, b, c, d)(ap, bp, cp, dp)`.
fn assert_law_as_printed(group: &ExactGroup, printed: &Printed) {
    let from: Vec<Var> = vars(&["a", "b", "c", "d", "ap", "bp", "cp", "dp"]);
    let to: Vec<Var> = group
        .x_vars()
        .iter()
        .chain(group.y_vars())
        .copied()
        .collect();
    for (i, s) in printed.formulas.iter().enumerate() {
        assert_eq!(
            group.compose_law()[i],
            rename(&p(s), &from, &to),
            "{}, component {}",
            printed.label,
            i + 1
        );
    }
}

// ---------------------------------------------------------------------------
// Section 4.1: the planar rigid body with two oscillators
// ---------------------------------------------------------------------------

/// (vf_1st_real_pl_rb_2osc): X1 = d_x1 - x2^2 d_theta, X2 = d_x2 + x1^2 d_theta.
fn rigid_body_inputs() -> Vec<VectorField> {
    printed_fields(&paper::RB_FIELDS, &RB_STATE)
}

/// The four fields as printed: X1, X2 of (vf_1st_real_pl_rb_2osc) and
/// X3 = 2 (x1 + x2) d_theta, X4 = 2 d_theta.
fn rigid_body_printed_fields() -> Vec<VectorField> {
    let mut fields = rigid_body_inputs();
    fields.extend(printed_fields(&paper::RB_BRACKET_FIELDS, &RB_STATE));
    fields
}

#[test]
fn rigid_body_closure_gives_x3_x4() {
    let c = rigid_body_closure();
    let printed = rigid_body_printed_fields();
    assert_eq!(c.fields.len(), 4, "the closure is 4-dimensional");
    assert_eq!(c.fields, printed);
    // X3 = [X1, X2], X4 = [X1, X3], as the paper takes them.
    assert_eq!(c.origin[2], Some((0, 1)));
    assert_eq!(c.origin[3], Some((0, 2)));
    assert_eq!(c.fields[0].bracket(&c.fields[1]).unwrap(), printed[2]);
    assert_eq!(c.fields[0].bracket(&c.fields[2]).unwrap(), printed[3]);
}

/// (comm_camp_vec_rb_two_osc): [X1,X2] = X3, [X1,X3] = X4, [X2,X3] = X4,
/// all other brackets zero; the same structure constants as
/// (comm_lie_alg_rb_two_osc).
#[test]
fn rigid_body_brackets() {
    let c = rigid_body_closure();
    let x = rigid_body_printed_fields();
    let zero = VectorField::zero(&vars(&RB_STATE));
    let expected = |i: usize, j: usize| -> &VectorField {
        match (i, j) {
            (0, 1) => &x[2],
            (0, 2) | (1, 2) => &x[3],
            _ => &zero,
        }
    };
    for i in 0..4 {
        for j in i + 1..4 {
            assert_eq!(
                x[i].bracket(&x[j]).unwrap(),
                *expected(i, j),
                "[X{}, X{}]",
                i + 1,
                j + 1
            );
        }
    }
    assert_same_structure(&c.algebra, &catalogue::rigid_body());
    assert!(c.algebra.is_nilpotent());
    assert_eq!(c.algebra.step(), Some(3));
    // The centre is spanned by X4.
    let z = c.algebra.center();
    assert_eq!(z.dim(), 1);
    assert!(z.contains(&[
        Rational::ZERO,
        Rational::ZERO,
        Rational::ZERO,
        Rational::ONE
    ]));
}

fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

fn columns(fields: &[&VectorField], x: &[f64]) -> [[f64; 3]; 3] {
    let cols: Vec<Vec<f64>> = fields.iter().map(|f| f.eval(x).unwrap()).collect();
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = cols[j][i];
        }
    }
    m
}

/// {X1, X2, X3, X4} are independent with constant coefficients, but
/// pointwise: {X1, X2, X3} is a basis of the tangent space exactly where
/// x1 != -x2 (there X3 = (x1 + x2) X4 is a multiple of X4, and X3 = 0 on
/// x1 = -x2); {X1, X2, X4} spans the tangent space everywhere.
#[test]
fn rigid_body_independence_and_pointwise_rank() {
    let c = rigid_body_closure();
    let x = &c.fields;
    assert_eq!(FieldSpan::new(x).independent_count(), 4);
    assert_eq!(FieldSpan::new(&x[2..]).independent_count(), 2);
    let points = [
        [0.3, -0.3, 1.0],
        [-1.5, 1.5, -0.2],
        [2.0, -2.0, 0.0],
        [0.0, 0.0, 3.0],
    ];
    for pt in points {
        // On x1 = -x2: X3 vanishes (so X3 = 0 * X4), and {X1,X2,X3} is
        // degenerate.
        assert_eq!(x[2].eval(&pt).unwrap(), vec![0.0, 0.0, 0.0], "X3 at {pt:?}");
        assert_eq!(det3(columns(&[&x[0], &x[1], &x[2]], &pt)), 0.0);
        assert_eq!(det3(columns(&[&x[0], &x[1], &x[3]], &pt)), 2.0);
    }
    for pt in [[0.3, 0.2, 1.0], [-1.5, 1.0, -0.2], [2.0, 0.5, 0.0]] {
        let x3 = x[2].eval(&pt).unwrap();
        let x4 = x[3].eval(&pt).unwrap();
        // X3 = (x1 + x2) X4 pointwise, but with a non-constant factor.
        for k in 0..3 {
            assert!((x3[k] - (pt[0] + pt[1]) * x4[k]).abs() < 1e-15);
        }
        let d = det3(columns(&[&x[0], &x[1], &x[2]], &pt));
        assert!(
            (d - 2.0 * (pt[0] + pt[1])).abs() < 1e-14,
            "det = {d} at {pt:?}"
        );
        assert!(d.abs() > 0.1);
        assert_eq!(det3(columns(&[&x[0], &x[1], &x[3]], &pt)), 2.0);
    }
}

/// The action (accion_rb_two_oscil_coord_can_2nd_class) with g =
/// exp(a a1) exp(b a2) exp(c a3) exp(d a4):
/// Phi((a,b,c,d), (x1,x2,theta)) = (x1 - a, x2 - b,
///   theta + a x2^2 - b x1^2 - 2 (a b + c) x2 - 2 c x1 + a b^2 - 2 d).
fn rigid_body_action() -> PolynomialAction {
    let c = rigid_body_closure();
    action_from_fields(&c.fields, &c.algebra, Coordinates::second(4)).expect("the action exists")
}

const ABCD: [&str; 4] = ["a", "b", "c", "d"];

#[test]
fn rigid_body_action_second_kind() {
    let phi = rigid_body_action();
    let state = vars(&RB_STATE);
    let g = group_coordinate_names(&state, 4);
    assert_eq!(g, vars(&["g1", "g2", "g3", "g4"]));
    assert_eq!(phi.group_vars(), g.as_slice());
    assert_eq!(phi.state(), state.as_slice());
    let printed = paper::RB_ACTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        let want = rename(&p(s), &vars(&ABCD), &g);
        assert_eq!(phi.formulas()[i], want, "component {} of the action", i + 1);
    }
    // Its fundamental fields are X1..X4, and they realise g_4.
    assert_eq!(phi.fundamental_fields(), rigid_body_printed_fields());
    phi.check_axioms().unwrap();
    phi.check_bracket_relations().unwrap();
}

/// The composition law of G_4 in these coordinates (printed after
/// (accion_rb_two_oscil_coord_can_2nd_class)), which is the law the action
/// is an action for:
/// (a,b,c,d)(a',b',c',d') = (a + a', b + b', c + c' - b a',
///   d + d' - c (a' + b') + b a' (b + 2 b' + a')/2).
#[test]
fn rigid_body_group_law_of_the_action() {
    let phi = rigid_body_action();
    let group = phi.group();
    assert_same_structure(group.algebra(), &catalogue::rigid_body());
    assert_law_as_printed(group, &paper::RB_LAW_SECOND);
}

/// The general solution of (syst_plan_rb_two_oscil),
///
/// ```text
/// Phi((-v1,-v2,-v3,-v4), (x10,x20,theta0)) = (x10 + v1, x20 + v2,
///   theta0 - v1 x20^2 + v2 x10^2 - 2 (v1 v2 - v3) x20 + 2 v3 x10
///   - v1 v2^2 + 2 v4),
/// ```
///
/// obtained from the derived action by substituting g = -v and x = x0.
/// Also: with v solving the Wei–Norman system (sist_vs_rb_two_oscil),
/// x(t) = Phi(-v(t), x0) solves b1 X1 + b2 X2 (checked by the chain rule).
#[test]
fn rigid_body_general_solution() {
    let phi = rigid_body_action();
    let g = phi.group_vars().to_vec();
    let state = phi.state().to_vec();
    let v = vars(&["v1", "v2", "v3", "v4"]);
    let x0 = vars(&["x10", "x20", "theta0"]);
    let mut values: Vec<Poly> = v.iter().map(|&vi| -&Poly::var(vi)).collect();
    values.extend(x0.iter().map(|&xi| Poly::var(xi)));
    let all: Vec<Var> = g.iter().chain(&state).copied().collect();
    let solution: Vec<Poly> = phi
        .formulas()
        .iter()
        .map(|f| subst(f, &all, &values))
        .collect();
    let printed = paper::RB_GENERAL_SOLUTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        assert_eq!(
            solution[i],
            p(s),
            "component {} of the general solution",
            i + 1
        );
    }
    // (sist_vs_rb_two_oscil): v1' = b1, v2' = b2, v3' = b2 v1,
    // v4' = b2 v1 (v1/2 + v2).
    let vdot = ps(paper::RB_WEI_NORMAN.formulas);
    let rhs: Vec<Poly> = ps(paper::RB_SYSTEM.formulas)
        .iter()
        .map(|r| subst(r, &state, &solution))
        .collect();
    for (i, x) in solution.iter().enumerate() {
        let dxdt: Poly = v
            .iter()
            .zip(&vdot)
            .map(|(&vi, d)| &x.derivative(vi) * d)
            .sum();
        assert_eq!(
            dxdt,
            rhs[i],
            "component {} of (syst_plan_rb_two_oscil)",
            i + 1
        );
    }
}

// ---------------------------------------------------------------------------
// Section 4.1: G_4 / H with H the centre, first-kind coordinates
// ---------------------------------------------------------------------------

fn g4_mod_center() -> Quotient {
    Quotient::new(&catalogue::rigid_body(), &[3], Coordinates::First).expect("<a4> is a subalgebra")
}

/// The factorisation (a,b,c,d) = (a,b,c,0)(0,0,0,d) and the projection
/// tau(a,b,c,d) = (a,b,c).
#[test]
fn g4_mod_h_factorisation_and_projection() {
    let m = g4_mod_center();
    assert_eq!(m.subgroup(), &[3]);
    assert_eq!(m.complement(), &[0, 1, 2]);
    let gx = m.action().group().x_vars().to_vec();
    let (fy, fz) = m.factorisation();
    let abcd = |s: &str| rename(&p(s), &vars(&ABCD), &gx);
    assert_eq!(fy, &[abcd("a"), abcd("b"), abcd("c")]);
    assert_eq!(fz, &[abcd("d")]);
    let y = m.quotient_vars().to_vec();
    let z = m.subgroup_vars().to_vec();
    assert_eq!(
        m.section(),
        vec![
            Poly::var(y[0]),
            Poly::var(y[1]),
            Poly::var(y[2]),
            Poly::zero()
        ]
    );
    assert_eq!(
        m.subgroup_element(),
        vec![Poly::zero(), Poly::zero(), Poly::zero(), Poly::var(z[0])]
    );
}

/// The first-kind law of G_4 printed before (Adjoint_G_rb_two_oscil):
///
/// ```text
/// (a,b,c,d)(a',b',c',d') = (a + a', b + b', c + c' + (a b' - b a')/2,
///   d + d' + (a c' - c a')/2 + (b c' - c b')/2
///   + (a b' - b a')(a - a' + b - b')/12).
/// ```
#[test]
fn g4_first_kind_law_of_the_quotient() {
    let m = g4_mod_center();
    let group = m.action().group();
    assert_law_as_printed(group, &paper::RB_LAW_FIRST);
}

/// Phi((a,b,c,d), (y1,y2,y3)) = (y1 + a, y2 + b, y3 + c + (a y2 - b y1)/2).
#[test]
fn g4_mod_h_action() {
    let m = g4_mod_center();
    let phi = m.action();
    let gx = phi.group().x_vars().to_vec();
    assert_eq!(phi.group_vars(), gx.as_slice());
    assert_eq!(phi.state(), vars(&["y1", "y2", "y3"]).as_slice());
    let printed = paper::RB_QUOTIENT_ACTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        assert_eq!(
            phi.formulas()[i],
            rename(&p(s), &vars(&ABCD), &gx),
            "component {}",
            i + 1
        );
    }
    phi.check_axioms().unwrap();
}

const Y_STATE: [&str; 3] = ["y1", "y2", "y3"];

/// X^H_1 = -d_y1 - y2/2 d_y3, X^H_2 = -d_y2 + y1/2 d_y3, X^H_3 = -d_y3,
/// X^H_4 = 0, spanning the tangent space at every point, with
/// [X^H_1, X^H_2] = X^H_3 and [X^H_1, X^H_3] = 0 = [X^H_2, X^H_3].
#[test]
fn g4_mod_h_fundamental_fields_and_brackets() {
    let m = g4_mod_center();
    let f = m.action().fundamental_fields();
    let printed = printed_fields(&paper::RB_QUOTIENT_FIELDS, &Y_STATE);
    assert_eq!(f, printed);
    assert!(f[3].is_zero());
    assert_eq!(f[0].bracket(&f[1]).unwrap(), printed[2]);
    assert!(f[0].bracket(&f[2]).unwrap().is_zero());
    assert!(f[1].bracket(&f[2]).unwrap().is_zero());
    // X^H_4 = 0, so [X^H_1, X^H_3] = X^H_4 and [X^H_2, X^H_3] = X^H_4 are
    // the brackets of g_4 itself.
    m.action().check_bracket_relations().unwrap();
    for pt in [[0.0, 0.0, 0.0], [1.5, -2.0, 0.3], [-3.0, 0.7, 9.0]] {
        let d = det3(columns(&[&f[0], &f[1], &f[2]], &pt));
        assert!((d + 1.0).abs() < 1e-15, "det = {d} at {pt:?}");
    }
}

/// (Lie_sys_H3_hom_sp1): b1 X^H_1 + b2 X^H_2 is y1' = -b1, y2' = -b2,
/// y3' = (b2 y1 - b1 y2)/2; and the change x = -y1, y = -y2, z = -2 y3 maps
/// X^H_1, X^H_2 to the Brockett fields d_x - y d_z, d_y + x d_z.
#[test]
fn g4_mod_h_is_brockett() {
    let m = g4_mod_center();
    let f = m.action().fundamental_fields();
    let b = [p("b1"), p("b2")];
    let system: Vec<Poly> = (0..3)
        .map(|i| {
            &(&b[0] * &f[0].polynomials().unwrap()[i]) + &(&b[1] * &f[1].polynomials().unwrap()[i])
        })
        .collect();
    assert_eq!(system, ps(paper::RB_QUOTIENT_SYSTEM.formulas));
    // Push forward by psi(y) = (-y1, -y2, -2 y3): (psi_* X)(psi(y)) =
    // D psi X(y), then write y in terms of (x, y, z).
    let ys = vars(&Y_STATE);
    let inverse = [p("-x"), p("-y"), p("-z/2")];
    let scale = [Rational::from(-1), Rational::from(-1), Rational::from(-2)];
    let push = |x: &VectorField| -> VectorField {
        let comps: Vec<Poly> = (0..3)
            .map(|i| subst(&x.polynomials().unwrap()[i].scale(&scale[i]), &ys, &inverse))
            .collect();
        VectorField::new(&vars(&["x", "y", "z"]), comps).unwrap()
    };
    let brockett = ["x", "y", "z"];
    assert_eq!(push(&f[0]), vf(&brockett, &["1", "0", "-y"]));
    assert_eq!(push(&f[1]), vf(&brockett, &["0", "1", "x"]));
}

// ---------------------------------------------------------------------------
// Section 4.2: the front-wheel driven kinematic car in chained form
// ---------------------------------------------------------------------------

/// (inp_vf_kin_car_with_feedb_new_cor): X1 = d_x1 + x2 d_x3 + x3 d_x4,
/// X2 = d_x2, and their brackets X3 = -d_x3, X4 = d_x4.
fn car_printed_fields() -> Vec<VectorField> {
    let mut fields = printed_fields(&paper::CHAINED_FIELDS, &CAR_STATE);
    fields.extend(printed_fields(&paper::CHAINED_BRACKET_FIELDS, &CAR_STATE));
    fields
}

/// X3 = [X1, X2] = -d_x3, X4 = [X1, X3] = d_x4, and
/// (comm_rels_Murr_Sas_lin): [X1,X2] = X3, [X1,X3] = X4, the others zero —
/// the structure constants of (comm_lie_alg_kin_car_feed).
#[test]
fn car_closure_and_brackets() {
    let c = car_closure();
    let x = car_printed_fields();
    assert_eq!(c.fields, x);
    assert_eq!(c.origin[2], Some((0, 1)));
    assert_eq!(c.origin[3], Some((0, 2)));
    for i in 0..4 {
        for j in i + 1..4 {
            let got = x[i].bracket(&x[j]).unwrap();
            match (i, j) {
                (0, 1) => assert_eq!(got, x[2]),
                (0, 2) => assert_eq!(got, x[3]),
                _ => assert!(got.is_zero(), "[X{}, X{}] = {got}", i + 1, j + 1),
            }
        }
    }
    assert_same_structure(&c.algebra, &catalogue::kinematic_car());
    assert_eq!(c.algebra.step(), Some(3));
    // They span the tangent space at every point: X1..X4 evaluated form a
    // triangular matrix with diagonal (1, 1, -1, 1).
    for pt in [[0.0, 0.0, 0.0, 0.0], [1.0, -2.0, 3.0, 0.5]] {
        let cols: Vec<Vec<f64>> = x.iter().map(|f| f.eval(&pt).unwrap()).collect();
        assert_eq!(cols[0], vec![1.0, 0.0, pt[1], pt[2]]);
        assert_eq!(cols[1], vec![0.0, 1.0, 0.0, 0.0]);
        assert_eq!(cols[2], vec![0.0, 0.0, -1.0, 0.0]);
        assert_eq!(cols[3], vec![0.0, 0.0, 0.0, 1.0]);
    }
}

fn car_action() -> PolynomialAction {
    let c = car_closure();
    action_from_fields(&c.fields, &c.algebra, Coordinates::second(4)).expect("the action exists")
}

/// The action of \bar G_4 on R^4 printed in Section 4.2, g = exp(a a1)
/// exp(b a2) exp(c a3) exp(d a4): (x1 - a, x2 - b, x3 - a x2 + a b + c,
/// x4 - a x3 + a^2 x2/2 - a^2 b/2 - a c - d); its fundamental fields are
/// X1..X4.
#[test]
fn car_action_second_kind() {
    let phi = car_action();
    let g = group_coordinate_names(&vars(&CAR_STATE), 4);
    assert_eq!(phi.group_vars(), g.as_slice());
    let printed = paper::CAR_ACTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        assert_eq!(
            phi.formulas()[i],
            rename(&p(s), &vars(&ABCD), &g),
            "component {}",
            i + 1
        );
    }
    assert_eq!(phi.fundamental_fields(), car_printed_fields());
    phi.check_bracket_relations().unwrap();
}

/// (group_law_kin_car_feed_2nd_can_cord): (a,b,c,d)(a',b',c',d') =
/// (a + a', b + b', c + c' - b a', d + d' - c a' + b a'^2/2).
#[test]
fn car_group_law_of_the_action() {
    let phi = car_action();
    let group = phi.group();
    assert_law_as_printed(group, &paper::CAR_LAW_SECOND);
}

/// The general solution of (chain_form): Phi((-v1,-v2,-v3,-v4), x0) =
/// (x10 + v1, x20 + v2, x30 + v1 x20 + v1 v2 - v3,
///  x40 + v1 x30 + v1^2 x20/2 + v1^2 v2/2 - v1 v3 + v4); with v solving
/// (sist_vs_Murr_Sas) it solves (chain_form).
#[test]
fn car_general_solution() {
    let phi = car_action();
    let g = phi.group_vars().to_vec();
    let state = phi.state().to_vec();
    let v = vars(&["v1", "v2", "v3", "v4"]);
    let x0 = vars(&["x10", "x20", "x30", "x40"]);
    let mut values: Vec<Poly> = v.iter().map(|&vi| -&Poly::var(vi)).collect();
    values.extend(x0.iter().map(|&xi| Poly::var(xi)));
    let all: Vec<Var> = g.iter().chain(&state).copied().collect();
    let solution: Vec<Poly> = phi
        .formulas()
        .iter()
        .map(|f| subst(f, &all, &values))
        .collect();
    let printed = paper::CAR_GENERAL_SOLUTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        assert_eq!(
            solution[i],
            p(s),
            "component {} of the general solution",
            i + 1
        );
    }
    // (sist_vs_Murr_Sas): v1' = b1, v2' = b2, v3' = b2 v1, v4' = b2 v1^2/2;
    // (chain_form): x1' = b1, x2' = b2, x3' = b1 x2, x4' = b1 x3.
    let vdot = ps(paper::CAR_WEI_NORMAN.formulas);
    let rhs: Vec<Poly> = ps(paper::CHAINED_SYSTEM.formulas)
        .iter()
        .map(|r| subst(r, &state, &solution))
        .collect();
    for (i, x) in solution.iter().enumerate() {
        let dxdt: Poly = v
            .iter()
            .zip(&vdot)
            .map(|(&vi, d)| &x.derivative(vi) * d)
            .sum();
        assert_eq!(dxdt, rhs[i], "component {} of (chain_form)", i + 1);
    }
}

/// Section 4.2 reduces the car by the centre of \bar g_4 "following
/// analogous steps": in first-kind coordinates the quotient \bar G_4 / <a4>
/// carries the same Brockett-type system (Lie_sys_H3_hom_sp1) as G_4 / H.
#[test]
fn car_mod_center_is_the_same_heisenberg_system() {
    let m = Quotient::new(&catalogue::kinematic_car(), &[3], Coordinates::First).unwrap();
    let gx = m.action().group().x_vars().to_vec();
    let printed = paper::RB_QUOTIENT_ACTION.formulas;
    for (i, s) in printed.iter().enumerate() {
        assert_eq!(m.action().formulas()[i], rename(&p(s), &vars(&ABCD), &gx));
    }
    let f = m.action().fundamental_fields();
    let printed = printed_fields(&paper::RB_QUOTIENT_FIELDS, &Y_STATE);
    assert_eq!(f[0], printed[0]);
    assert_eq!(f[1], printed[1]);
    assert_eq!(f[2], printed[2]);
    assert!(f[3].is_zero());
    m.action().check_bracket_relations().unwrap();
}
