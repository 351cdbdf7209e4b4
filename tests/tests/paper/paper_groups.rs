//! The group formulas of Section 4 of the paper, derived by `lie-groups`
//! from the structure constants and compared with the printed text.
//!
//! Every expected value below is the paper's formula, typed as printed
//! with the paper's letters: `(a, b, c, d)` for the first element,
//! `(ap, bp, cp, dp)` for `(a', b', c', d')`, and `(adot, .., ddot)` for the
//! velocities of a curve; [`paper`] renames them to the library's variables
//! `(x1..x4)`, `(y1..y4)`, `(y1..y4)`. Nothing is derived here by hand: the
//! library derives, the paper's text is the expected value.
//!
//! - Section 4.1 (planar rigid body with two oscillators, `g_4`,
//!   (comm_lie_alg_rb_two_osc)): the composition law in coordinates of the
//!   second kind (after (accion_rb_two_oscil_coord_can_2nd_class)) and of
//!   the first kind (the one with the `/12` term), `Ad` in the first kind
//!   (Adjoint_G_rb_two_oscil), and `R_(g^-1*g)(g')` in the first kind;
//! - Section 4.2 (kinematic car, `\bar g_4`, (comm_lie_alg_kin_car_feed)):
//!   the composition law in the second kind
//!   (group_law_kin_car_feed_2nd_can_cord);
//! - the neutral element `(0, 0, 0, 0)` of both groups in both kinds;
//! - two further printed formulas that are statements about these group
//!   laws: the Wei–Norman systems (sist_vs_rb_two_oscil) and
//!   (sist_vs_Murr_Sas) solve `R(x) x' = -b` at `x = -v` for the
//!   right-trivialised derivative of the second kind, and the equations for
//!   `d` on the centre, `\dot d = ...` (Section 4.1) and
//!   (Lie_syst_ideal_red_kin_car_feed), are `-Ad(g1^-1)(b + g1' g1^-1)`
//!   of Theorem 1 (teor_reduccion) with `g1 = (y1, y2, y3, 0)` in the first
//!   kind.
//!
//! All printed formulas checked here agree with the derivation; none is a
//! misprint.

use std::collections::HashMap;

use lie_core::{LieAlgebra, Poly, Rational, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup, GroupLaw};
use lie_tests::support::{p, ps};

/// Parses a formula as the paper prints it and renames the paper's letters
/// to the library's variables. Panics on any letter it does not know, so a
/// typo cannot pass as a free variable.
fn paper(text: &str) -> Poly {
    let letters = [
        ("a", "x1"),
        ("b", "x2"),
        ("c", "x3"),
        ("d", "x4"),
        ("ap", "y1"),
        ("bp", "y2"),
        ("cp", "y3"),
        ("dp", "y4"),
        ("adot", "y1"),
        ("bdot", "y2"),
        ("cdot", "y3"),
        ("ddot", "y4"),
    ];
    let p = Poly::parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    let map: HashMap<Var, Var> = letters
        .iter()
        .map(|(from, to)| (Var::new(from), Var::new(to)))
        .collect();
    for v in p.variables() {
        assert!(
            map.contains_key(&v),
            "unknown letter {v} in the paper's formula {text}"
        );
    }
    p.rename(&map)
}

fn group(g: &LieAlgebra, coords: Coordinates) -> ExactGroup {
    ExactGroup::new(g, coords).unwrap_or_else(|e| panic!("{}: {e}", g.name()))
}

fn assert_law(label: &str, derived: &[Poly], printed: &[&str]) {
    assert_eq!(derived.len(), printed.len(), "{label}");
    for (i, (d, p)) in derived.iter().zip(printed).enumerate() {
        assert_eq!(
            d,
            &paper(p),
            "{label}, component {}: derived {d}, printed {p}",
            i + 1
        );
    }
}

fn vars(names: &[&str]) -> Vec<Poly> {
    names.iter().map(|n| Poly::var(Var::new(n))).collect()
}

fn mat_vec(m: &[Vec<Poly>], v: &[Poly]) -> Vec<Poly> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

/// Substitutes `values` for the group variables `x1..xn`.
fn at_x(g: &ExactGroup, polys: &[Poly], values: &[Poly]) -> Vec<Poly> {
    let map: HashMap<Var, Poly> = g
        .x_vars()
        .iter()
        .copied()
        .zip(values.iter().cloned())
        .collect();
    polys.iter().map(|p| p.substitute(&map)).collect()
}

fn mat_at_x(g: &ExactGroup, m: &[Vec<Poly>], values: &[Poly]) -> Vec<Vec<Poly>> {
    m.iter().map(|row| at_x(g, row, values)).collect()
}

// ---------------------------------------------------------------------------
// Section 4.1: the planar rigid body with two oscillators, G_4
// ---------------------------------------------------------------------------

/// After (accion_rb_two_oscil_coord_can_2nd_class): "the composition law of
/// G_4 reads" (second kind, `g = exp(a a1) exp(b a2) exp(c a3) exp(d a4)`).
#[test]
fn rigid_body_composition_law_second_kind() {
    let g = group(&catalogue::rigid_body(), Coordinates::second(4));
    assert_law(
        "G_4, second kind",
        g.compose_law(),
        lie_core::paper::RB_LAW_SECOND.formulas,
    );
}

/// "we parametrize now G_4 by canonical coordinates of first kind ...
/// being then the composition law" (the formula with the `/12` term).
#[test]
fn rigid_body_composition_law_first_kind() {
    let g = group(&catalogue::rigid_body(), Coordinates::First);
    assert_law(
        "G_4, first kind",
        g.compose_law(),
        lie_core::paper::RB_LAW_FIRST.formulas,
    );
}

/// (Adjoint_G_rb_two_oscil), first kind.
#[test]
fn rigid_body_adjoint_first_kind() {
    let g = group(&catalogue::rigid_body(), Coordinates::First);
    let ad = g.adjoint_law();
    for (i, row) in lie_core::paper::RB_ADJOINT.rows().enumerate() {
        assert_law(&format!("Ad(a, b, c, d), row {}", i + 1), &ad[i], row);
    }
}

/// `R_(g^-1*g)(g')` for a curve `g(t) = (a(t), b(t), c(t), d(t))` in the
/// first kind: the right-trivialised derivative applied to the velocity.
#[test]
fn rigid_body_right_trivialized_first_kind() {
    let g = group(&catalogue::rigid_body(), Coordinates::First);
    let velocity = vars(&["y1", "y2", "y3", "y4"]);
    let derived = mat_vec(g.right_trivialized_law(), &velocity);
    assert_law(
        "R_(g^-1*g)(g'), first kind",
        &derived,
        lie_core::paper::RB_RIGHT_TRIVIALIZED.formulas,
    );
}

/// (sist_vs_rb_two_oscil): with `g = exp(-v1 a1) ... exp(-v4 a4)`, i.e.
/// second-kind coordinates `x = -v`, the right-invariant equation
/// (eq_grup_gr_rb_two_osc_b3b4_nulo) `g' g^-1 = -b1 a1 - b2 a2` reads
/// `R(-v) v' = (b1, b2, 0, 0)`; the printed `v'` must solve it.
#[test]
fn rigid_body_wei_norman_system_solves_the_right_trivialized_equation() {
    let g = group(&catalogue::rigid_body(), Coordinates::second(4));
    let minus_v: Vec<Poly> = vars(&["v1", "v2", "v3", "v4"])
        .into_iter()
        .map(|p| -p)
        .collect();
    let r = mat_at_x(&g, g.right_trivialized_law(), &minus_v);
    let v_dot: Vec<Poly> = ps(lie_core::paper::RB_WEI_NORMAN.formulas);
    assert_eq!(
        mat_vec(&r, &v_dot),
        vec![p("b1"), p("b2"), Poly::zero(), Poly::zero()]
    );
}

/// The reduction to the centre, Section 4.1: `g = g1 h` with
/// `g1 = (y1, y2, y3, 0)`, `h = (0, 0, 0, d)` in the first kind, `y` solving
/// (Lie_sys_H3_hom_sp1); by Theorem 1 (eq:--5),
/// `d' a4 = -Ad(g1^-1)(b1 a1 + b2 a2 + g1' g1^-1)`, which the paper prints
/// as `d' = ((y1 + y2)(b1 y2 - b2 y1) - 6 y3 (b1 + b2))/12`.
#[test]
fn rigid_body_equation_on_the_centre() {
    let g = group(&catalogue::rigid_body(), Coordinates::First);
    let d_dot = reduced_to_the_centre(&g);
    assert_eq!(d_dot, p(lie_core::paper::RB_SUBGROUP_SYSTEM.formulas[0]));
}

/// `-Ad(g1^-1)(b1 a1 + b2 a2 + R(g1) y')` for `g1 = (y1, y2, y3, 0)` and
/// `y'` from (Lie_sys_H3_hom_sp1); asserts it lies in `span(a4)` and
/// returns its `a4` component.
fn reduced_to_the_centre(g: &ExactGroup) -> Poly {
    let g1: Vec<Poly> = vec![p("y1"), p("y2"), p("y3"), Poly::zero()];
    // (Lie_sys_H3_hom_sp1).
    let mut y_dot: Vec<Poly> = ps(lie_core::paper::RB_QUOTIENT_SYSTEM.formulas);
    y_dot.push(Poly::zero());
    let r = mat_at_x(g, g.right_trivialized_law(), &g1);
    let b = [p("b1"), p("b2"), Poly::zero(), Poly::zero()];
    let w: Vec<Poly> = b
        .iter()
        .zip(mat_vec(&r, &y_dot))
        .map(|(x, y)| x + &y)
        .collect();
    let g1_inv = at_x(g, g.inverse_law(), &g1);
    let ad = mat_at_x(g, g.adjoint_law(), &g1_inv);
    let h: Vec<Poly> = mat_vec(&ad, &w).into_iter().map(|p| -p).collect();
    assert_eq!(
        &h[..3],
        &[Poly::zero(), Poly::zero(), Poly::zero()],
        "h' h^-1 lies in T_e H = span(a4)"
    );
    h[3].clone()
}

// ---------------------------------------------------------------------------
// Section 4.2: the front-wheel driven kinematic car, \bar G_4
// ---------------------------------------------------------------------------

/// (group_law_kin_car_feed_2nd_can_cord), second kind.
#[test]
fn kinematic_car_composition_law_second_kind() {
    let g = group(&catalogue::kinematic_car(), Coordinates::second(4));
    assert_law(
        "\\bar G_4, second kind",
        g.compose_law(),
        lie_core::paper::CAR_LAW_SECOND.formulas,
    );
}

/// (sist_vs_Murr_Sas) against the right-trivialised derivative of the
/// second kind, as for the rigid body.
#[test]
fn kinematic_car_wei_norman_system_solves_the_right_trivialized_equation() {
    let g = group(&catalogue::kinematic_car(), Coordinates::second(4));
    let minus_v: Vec<Poly> = vars(&["v1", "v2", "v3", "v4"])
        .into_iter()
        .map(|p| -p)
        .collect();
    let r = mat_at_x(&g, g.right_trivialized_law(), &minus_v);
    let v_dot: Vec<Poly> = ps(lie_core::paper::CAR_WEI_NORMAN.formulas);
    assert_eq!(
        mat_vec(&r, &v_dot),
        vec![p("b1"), p("b2"), Poly::zero(), Poly::zero()]
    );
}

/// (Lie_syst_ideal_red_kin_car_feed): the equation on the centre of
/// `\bar G_4`, first kind, after solving (Lie_sys_H3_hom_sp1).
#[test]
fn kinematic_car_equation_on_the_centre() {
    let g = group(&catalogue::kinematic_car(), Coordinates::First);
    assert_eq!(
        reduced_to_the_centre(&g),
        p(lie_core::paper::CAR_SUBGROUP_SYSTEM.formulas[0])
    );
}

// ---------------------------------------------------------------------------
// The neutral element
// ---------------------------------------------------------------------------

/// "The neutral element is represented by (0, 0, 0, 0) in these
/// coordinates" (4.1), "the neutral element being represented by
/// (0, 0, 0, 0)" (4.2): in both groups and both kinds, `0` is a two-sided
/// unit of the derived law and its own inverse.
#[test]
fn neutral_element_is_zero() {
    for g in [catalogue::rigid_body(), catalogue::kinematic_car()] {
        for coords in [Coordinates::First, Coordinates::second(4)] {
            let label = format!("{} ({})", g.name(), coords.kind_name());
            let grp = group(&g, coords);
            let e: Vec<Rational> = grp.identity();
            assert_eq!(e, vec![Rational::ZERO; 4], "{label}");
            let x = vars(&["x1", "x2", "x3", "x4"]);
            let y = vars(&["y1", "y2", "y3", "y4"]);
            let zero = vec![Poly::zero(); 4];
            let with_y = |vals: &[Poly]| -> Vec<Poly> {
                let map: HashMap<Var, Poly> = grp
                    .y_vars()
                    .iter()
                    .copied()
                    .zip(vals.iter().cloned())
                    .collect();
                grp.compose_law()
                    .iter()
                    .map(|p| p.substitute(&map))
                    .collect()
            };
            assert_eq!(with_y(&zero), x, "{label}: x * 0 = x");
            assert_eq!(
                at_x(&grp, grp.compose_law(), &zero),
                y,
                "{label}: 0 * y = y"
            );
            assert_eq!(
                at_x(&grp, grp.inverse_law(), &zero),
                zero,
                "{label}: 0^-1 = 0"
            );
            let p = vec![
                Rational::new(3, 2),
                Rational::from(-2),
                Rational::new(1, 3),
                Rational::from(5),
            ];
            assert_eq!(grp.compose(&p, &e).unwrap(), p, "{label}");
            assert_eq!(grp.compose(&e, &p).unwrap(), p, "{label}");
        }
    }
}
