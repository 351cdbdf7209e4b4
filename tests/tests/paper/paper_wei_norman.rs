//! Sections 3 and 4 of the paper, the Wei–Norman method and the reduction
//! theorem: every formula the paper prints for its two examples (the planar
//! rigid body with two oscillators, Section 4.1, and the kinematic car in
//! chained form, Section 4.2) is derived by `lie-reduction` and compared
//! with the printed formula.
//!
//! The printed formula is always the *expected* value, parsed with
//! [`Poly::parse`]; the *actual* value is derived by the library (the
//! Wei–Norman system from the structure constants, the closed-form
//! propagator, the general solution from the action recovered from the
//! input fields, the reduced systems of Theorem 1). Where a printed formula
//! can be checked independently of the code that derived it, it is: the
//! quadratures (sol_vs__rb_two_oscil) are computed here with
//! [`Poly::integrate`]; the general solutions are shown to solve the
//! control systems; the reduced systems are checked against the Wei–Norman
//! solution converted to coordinates of the first kind. Every formula
//! checked here is printed correctly in the paper (each was also re-derived
//! by hand), so no test carries a misprint comment.

use std::collections::HashMap;

use lie_core::paper::{self, Printed};
use lie_core::{LieAlgebra, Poly, Rational, Var, catalogue};
use lie_groups::{Coordinates, ExactGroup};
use lie_homogeneous::{Closure, VectorField, action_from_fields};
use lie_reduction::{ControlSegment, Controls, Propagator, Reduction, WeiNorman, general_solution};
use lie_tests::support::*;

fn q(n: i64, d: i64) -> Rational {
    Rational::new(n, d)
}

fn shown(polys: &[Poly]) -> Vec<String> {
    polys.iter().map(Poly::to_string).collect()
}

/// Controls `b1 = p0 + p1 t + p2 t^2`, `b2 = q0 + q1 t + q2 t^2` with
/// symbolic coefficients.
fn symbolic_controls() -> (Poly, Poly) {
    (p("p0 + p1*t + p2*t^2"), p("q0 + q1*t + q2*t^2"))
}

/// (sol_vs__rb_two_oscil), computed here by quadratures with
/// `Poly::integrate` (antiderivatives vanishing at `t = 0`): `v1 = B1`,
/// `v2 = B2`, `v3 = int b2 B1`, `v4 = int b2 (B1^2/2 + B1 B2)`.
fn rigid_body_paper_solution(b1: &Poly, b2: &Poly, t: Var) -> Vec<Poly> {
    let big_b1 = b1.integrate(t);
    let big_b2 = b2.integrate(t);
    let v3 = (b2 * &big_b1).integrate(t);
    let inner = &big_b1.pow(2).scale(&q(1, 2)) + &(&big_b1 * &big_b2);
    let v4 = (b2 * &inner).integrate(t);
    vec![big_b1, big_b2, v3, v4]
}

/// The quadratures of (sist_vs_Murr_Sas): `v1 = B1`, `v2 = B2`,
/// `v3 = int b2 v1`, `v4 = int b2 v1^2 / 2` (the paper says "easily
/// integrable by quadratures" and does not print them).
fn car_paper_solution(b1: &Poly, b2: &Poly, t: Var) -> Vec<Poly> {
    let v1 = b1.integrate(t);
    let v2 = b2.integrate(t);
    let v3 = (b2 * &v1).integrate(t);
    let v4 = (b2 * &v1.pow(2).scale(&q(1, 2))).integrate(t);
    vec![v1, v2, v3, v4]
}

/// The closed form of a degree-2 propagator from `v = 0`, in the names of
/// [`symbolic_controls`]: `w_i -> 0`, `c1_d -> p_d`, `c2_d -> q_d`,
/// `s -> t`.
fn propagator_from_zero(wn: &WeiNorman) -> Vec<Poly> {
    let prop = Propagator::new(wn, 2).unwrap();
    let mut map: HashMap<Var, Poly> = HashMap::new();
    for i in 1..=wn.v_vars().len() {
        map.insert(var(&format!("w{i}")), Poly::zero());
    }
    for d in 0..=2 {
        map.insert(var(&format!("c1_{d}")), p(&format!("p{d}")));
        map.insert(var(&format!("c2_{d}")), p(&format!("q{d}")));
    }
    map.insert(var("s"), p("t"));
    prop.closed_form()
        .iter()
        .map(|f| f.substitute(&map))
        .collect()
}

/// Asserts that `sol` (polynomials in `v` and the initial point, named by
/// the state variables) solves `x' = b1 X1(x) + b2 X2(x)` when `v` solves
/// the Wei–Norman system: `d/dt sol = sum_k (d sol / d v_k) v_k'` equals
/// the fields at `sol`, identically in `v`, `b` and `x0`.
fn assert_solves_system(sol: &[Poly], wn: &WeiNorman, fields: &[VectorField]) {
    let state = fields[0].state().to_vec();
    let b = wn.b_vars();
    for (i, si) in sol.iter().enumerate() {
        let mut lhs = Poly::zero();
        for (k, &vk) in wn.v_vars().iter().enumerate() {
            lhs = &lhs + &(&si.derivative(vk) * &wn.equations()[k]);
        }
        let mut rhs = Poly::zero();
        for (a, f) in fields.iter().enumerate() {
            let comp = subst(&f.polynomials().unwrap()[i], &state, sol);
            rhs = &rhs + &(&Poly::var(b[a]) * &comp);
        }
        assert_eq!(lhs, rhs, "component {} of the general solution", i + 1);
    }
}

/// The independent check of a reduction by the centre in coordinates of the
/// first kind: with `v(t)` the Wei–Norman solution for the controls `b(t)`,
/// the first-kind coordinates `(a, b, c, d)(t)` of `g(t)` (second-kind
/// coordinates `-v(t)`) factor as `(a, b, c, 0)(0, 0, 0, d)` (the centre),
/// so `y = (a, b, c)` must solve `quotient_rhs` and `d` must solve
/// `subgroup_rhs`, identically in the control coefficients and `t`.
fn assert_reduction_along_solution(
    g: &LieAlgebra,
    v_of_t: &[Poly],
    controls: (&Poly, &Poly),
    quotient_rhs: &[Poly],
    subgroup_rhs: &Poly,
) {
    let t = var("t");
    let second = ExactGroup::new(g, Coordinates::second(4)).unwrap();
    let minus_v: Vec<Poly> = v_of_t.iter().map(|f| -f).collect();
    let first: Vec<Poly> = second
        .to_first_kind()
        .iter()
        .map(|f| subst(f, second.x_vars(), &minus_v))
        .collect();
    let y = [var("y1"), var("y2"), var("y3")];
    let b = [var("b1"), var("b2")];
    let mut values: Vec<Poly> = first[..3].to_vec();
    values.extend([controls.0.clone(), controls.1.clone()]);
    let names: Vec<Var> = y.iter().chain(&b).copied().collect();
    for k in 0..3 {
        let want = subst(&quotient_rhs[k], &names, &values);
        assert_eq!(
            first[k].derivative(t),
            want,
            "y{}' along the solution",
            k + 1
        );
    }
    let want = subst(subgroup_rhs, &names, &values);
    assert_eq!(first[3].derivative(t), want, "d' along the solution");
}

// ---------------------------------------------------------------------------
// Section 4.1: the planar rigid body with two oscillators
// ---------------------------------------------------------------------------

/// (sist_vs_rb_two_oscil), derived from the structure constants of g4, both
/// from the catalogue (comm_lie_alg_rb_two_osc) and from the Lie closure of
/// the input fields (comm_camp_vec_rb_two_osc); integrable by quadratures in
/// the order of (fact_WN_1_rb_two_oscil).
#[test]
fn rigid_body_wei_norman_system() {
    let expected = ps(paper::RB_WEI_NORMAN.formulas);
    let closure = rigid_body_closure();
    assert_same_structure(&closure.algebra, &catalogue::rigid_body());
    for g in [catalogue::rigid_body(), closure.algebra] {
        let wn = WeiNorman::builder(&g).inputs(&[0, 1]).build().unwrap();
        assert_eq!(wn.order(), &[0, 1, 2, 3]);
        assert_eq!(
            wn.equations(),
            expected.as_slice(),
            "{}",
            shown(wn.equations()).join(", ")
        );
        assert!(wn.quadratures());
    }
}

/// (sol_vs__rb_two_oscil) for polynomial controls with symbolic
/// coefficients: the library's closed-form propagator from `v = 0` equals
/// the paper's quadratures, computed here independently.
#[test]
fn rigid_body_solution_for_symbolic_polynomial_controls() {
    let t = var("t");
    let (b1, b2) = symbolic_controls();
    let expected = rigid_body_paper_solution(&b1, &b2, t);
    let wn = WeiNorman::builder(&catalogue::rigid_body())
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let got = propagator_from_zero(&wn);
    for k in 0..4 {
        assert_eq!(got[k], expected[k], "v{}", k + 1);
    }
    // The printed form of v4 for constant controls b = (p0, q0):
    // int_0^t q0 (p0^2 s^2 / 2 + p0 q0 s^2) ds.
    let constant: HashMap<Var, Poly> = ["p1", "p2", "q1", "q2"]
        .iter()
        .map(|n| (var(n), Poly::zero()))
        .collect();
    assert_eq!(got[3].substitute(&constant), p("q0*(p0^2/2 + p0*q0)*t^3/3"));
}

/// Deterministic pseudo-random rationals (a linear congruential generator),
/// so that the paper's formulas can be evaluated exactly.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    /// A rational `k/4` with `k` in `[-8, 8]`.
    fn coefficient(&mut self) -> Rational {
        q((self.next() % 17) as i64 - 8, 4)
    }
    /// A duration `k/4` with `k` in `[1, 4]`.
    fn duration(&mut self) -> Rational {
        q((self.next() % 4) as i64 + 1, 4)
    }
    fn below(&mut self, n: u64) -> usize {
        (self.next() % n) as usize
    }
}

/// (sol_vs__rb_two_oscil) for several random piecewise-polynomial controls:
/// the exact Wei–Norman solution (Propagator / ExactSolution, in `f64`)
/// equals the paper's quadratures evaluated exactly in rationals, segment
/// by segment, at the segment ends and at mid-segment times.
#[test]
fn rigid_body_solution_for_piecewise_polynomial_controls() {
    let wn = WeiNorman::builder(&catalogue::rigid_body())
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let prop = Propagator::new(&wn, 2).unwrap();
    let s = var("s");
    let mut rng = Lcg(20240531);
    for case in 0..12 {
        let n_segments = 1 + rng.below(4);
        let degree = rng.below(3);
        let mut segments = Vec::new();
        // Exact state (B1, B2, v3, v4) at the start of the segment.
        let mut state = vec![Rational::from(0); 4];
        let mut start = Rational::from(0);
        // (time, exact v) to check.
        let mut checks: Vec<(f64, Vec<Rational>)> = Vec::new();
        for _ in 0..n_segments {
            let duration = rng.duration();
            let c1: Vec<Rational> = (0..=degree).map(|_| rng.coefficient()).collect();
            let c2: Vec<Rational> = (0..=degree).map(|_| rng.coefficient()).collect();
            let poly_of = |c: &[Rational]| {
                c.iter().enumerate().fold(Poly::zero(), |acc, (d, x)| {
                    &acc + &Poly::var(s).pow(d as u32).scale(x)
                })
            };
            let (b1, b2) = (poly_of(&c1), poly_of(&c2));
            // The paper's quadratures continued from the segment start.
            let big_b1 = &Poly::constant(state[0].clone()) + &b1.integrate(s);
            let big_b2 = &Poly::constant(state[1].clone()) + &b2.integrate(s);
            let v3 = &Poly::constant(state[2].clone()) + &(&b2 * &big_b1).integrate(s);
            let inner = &big_b1.pow(2).scale(&q(1, 2)) + &(&big_b1 * &big_b2);
            let v4 = &Poly::constant(state[3].clone()) + &(&b2 * &inner).integrate(s);
            let at = |local: &Rational| -> Vec<Rational> {
                [&big_b1, &big_b2, &v3, &v4]
                    .iter()
                    .map(|f| {
                        f.substitute_one(s, &Poly::constant(local.clone()))
                            .as_constant()
                            .unwrap()
                    })
                    .collect()
            };
            let half = &duration * &q(1, 2);
            checks.push(((&start + &half).to_f64(), at(&half)));
            state = at(&duration);
            start = &start + &duration;
            checks.push((start.to_f64(), state.clone()));
            segments.push(ControlSegment::polynomial(
                duration.to_f64(),
                vec![
                    c1.iter().map(Rational::to_f64).collect(),
                    c2.iter().map(Rational::to_f64).collect(),
                ],
            ));
        }
        let controls = Controls::new(segments, None).unwrap();
        let sol = prop.integrate(&controls).unwrap();
        for (k, x) in state.iter().enumerate() {
            let got = sol.final_v()[k];
            assert!(
                close(got, x.to_f64(), 1e-12),
                "case {case}: final v{} = {got}, paper {x}",
                k + 1
            );
        }
        for (time, want) in &checks {
            let got = sol.eval(*time).unwrap();
            for k in 0..4 {
                assert!(
                    close(got[k], want[k].to_f64(), 1e-12),
                    "case {case}, t = {time}: v{} = {}, paper {}",
                    k + 1,
                    got[k],
                    want[k]
                );
            }
        }
    }
}

/// The general solution `Phi(-v, x0)` from the action recovered from the
/// input fields in coordinates of the second kind equals `expected`, the
/// printed action with `(a, b, c, d) = -v` gives the same, and it solves
/// the system. The printed initial point `(x10, x20, ..)` (`theta0`) is
/// named by the state variables `(x1, x2, ..)` (`theta`).
fn check_general_solution(closure: &Closure, expected: &Printed, printed_action: &Printed) {
    let phi =
        action_from_fields(&closure.fields, &closure.algebra, Coordinates::second(4)).unwrap();
    let wn = WeiNorman::builder(&closure.algebra)
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let sol = general_solution(&phi, &wn).unwrap();
    let initial = vars(&["x10", "x20", "x30", "x40", "theta0"]);
    let state = vars(&["x1", "x2", "x3", "x4", "theta"]);
    let expected: Vec<Poly> = ps(expected.formulas)
        .iter()
        .map(|f| rename(f, &initial, &state))
        .collect();
    assert_eq!(sol, expected, "{}", shown(&sol).join(", "));
    let abcd = [var("a"), var("b"), var("c"), var("d")];
    let minus_v = ps(&["-v1", "-v2", "-v3", "-v4"]);
    for (k, f) in ps(printed_action.formulas).iter().enumerate() {
        assert_eq!(subst(f, &abcd, &minus_v), expected[k]);
    }
    assert_solves_system(&sol, &wn, &closure.fields[..2]);
}

/// Reducing `g` by its centre `a4` in coordinates of the first kind gives
/// (Lie_sys_H3_hom_sp1) on the quotient and the printed equation `d` on
/// the centre, also along the Wei–Norman solution `v`.
fn check_centre_reduction(g: &LieAlgebra, d: &str, v: &[Poly], b: (&Poly, &Poly)) {
    let r = Reduction::builder(g)
        .subgroup(&[3])
        .coordinates(Coordinates::First)
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let quotient = ps(paper::RB_QUOTIENT_SYSTEM.formulas);
    let d = p(d);
    assert_eq!(
        r.quotient_system(),
        quotient.as_slice(),
        "{}",
        shown(r.quotient_system()).join(", ")
    );
    assert_eq!(
        r.subgroup_system(),
        std::slice::from_ref(&d),
        "{}",
        r.subgroup_system()[0]
    );
    assert_reduction_along_solution(g, v, b, &quotient, &d);
}

/// The general solution of (syst_plan_rb_two_oscil) printed after
/// (accion_rb_two_oscil_coord_can_2nd_class), `Phi((-v1,-v2,-v3,-v4),
/// (x10, x20, theta0))`, from the action recovered from the input fields in
/// coordinates of the second kind; it solves the system.
#[test]
fn rigid_body_general_solution() {
    check_general_solution(
        &rigid_body_closure(),
        &paper::RB_GENERAL_SOLUTION,
        &paper::RB_ACTION,
    );
}

/// (Lie_sys_H3_hom_sp1) and the equation for `d` printed after it, from
/// the reduction of g4 by its centre in coordinates of the first kind.
#[test]
fn rigid_body_reduction_by_the_centre() {
    let (b1, b2) = symbolic_controls();
    // Independently: along the Wei–Norman solution (sol_vs__rb_two_oscil)
    // converted to coordinates of the first kind.
    let v = rigid_body_paper_solution(&b1, &b2, var("t"));
    check_centre_reduction(
        &catalogue::rigid_body(),
        paper::RB_SUBGROUP_SYSTEM.formulas[0],
        &v,
        (&b1, &b2),
    );
}

/// The change of coordinates `x = -y1, y = -y2, z = -2 y3` takes
/// (Lie_sys_H3_hom_sp1), as derived by the reduction, into the Brockett
/// system `x' = b1, y' = b2, z' = x b2 - y b1`.
#[test]
fn reduced_system_is_brockett() {
    let r = Reduction::builder(&catalogue::rigid_body())
        .subgroup(&[3])
        .coordinates(Coordinates::First)
        .inputs(&[0, 1])
        .build()
        .unwrap();
    let yv = r.quotient().quotient_vars().to_vec();
    let ydot = r.quotient_system();
    let change = ps(&["-y1", "-y2", "-2*y3"]);
    let inverse = ps(&["-x", "-y", "-z/2"]);
    let xyz = [var("x"), var("y"), var("z")];
    // The inverse is one: change(inverse(x)) = x and inverse(change(y)) = y.
    for k in 0..3 {
        assert_eq!(subst(&change[k], &yv, &inverse), Poly::var(xyz[k]));
        assert_eq!(subst(&inverse[k], &xyz, &change), Poly::var(yv[k]));
    }
    let brockett = ps(&["b1", "b2", "x*b2 - y*b1"]);
    for k in 0..3 {
        // d/dt change_k(y) = sum_j d change_k / d y_j * y_j', in (x, y, z).
        let mut d = Poly::zero();
        for (j, &yj) in yv.iter().enumerate() {
            d = &d + &(&change[k].derivative(yj) * &ydot[j]);
        }
        assert_eq!(subst(&d, &yv, &inverse), brockett[k], "component {}", k + 1);
    }
}

// ---------------------------------------------------------------------------
// Section 4.2: the front-wheel driven kinematic car in chained form
// ---------------------------------------------------------------------------

/// (sist_vs_Murr_Sas), from (comm_lie_alg_kin_car_feed) and from the Lie
/// closure of the chained-form fields (comm_rels_Murr_Sas_lin); its
/// closed-form solution for symbolic polynomial controls equals the
/// quadratures computed here.
#[test]
fn car_wei_norman_system() {
    let expected = ps(paper::CAR_WEI_NORMAN.formulas);
    let closure = car_closure();
    assert_same_structure(&closure.algebra, &catalogue::kinematic_car());
    for g in [catalogue::kinematic_car(), closure.algebra] {
        let wn = WeiNorman::builder(&g).inputs(&[0, 1]).build().unwrap();
        assert_eq!(
            wn.equations(),
            expected.as_slice(),
            "{}",
            shown(wn.equations()).join(", ")
        );
        assert!(wn.quadratures());
        let (b1, b2) = symbolic_controls();
        let want = car_paper_solution(&b1, &b2, var("t"));
        assert_eq!(propagator_from_zero(&wn), want);
    }
}

/// The general solution of (chain_form) printed in Section 4.2,
/// `Phi((-v1,-v2,-v3,-v4), (x10, x20, x30, x40))`; it solves the system.
#[test]
fn chain_form_general_solution() {
    // The printed action (x̄1..x̄4) with (a, b, c, d) = -v.
    check_general_solution(
        &car_closure(),
        &paper::CAR_GENERAL_SOLUTION,
        &paper::CAR_ACTION,
    );
}

/// (Lie_syst_ideal_red_kin_car_feed): reducing by the centre in coordinates
/// of the first kind, the system on the quotient is again
/// (Lie_sys_H3_hom_sp1), and `d` solves the printed equation.
#[test]
fn car_reduction_by_the_centre() {
    let (b1, b2) = symbolic_controls();
    let v = car_paper_solution(&b1, &b2, var("t"));
    check_centre_reduction(
        &catalogue::kinematic_car(),
        paper::CAR_SUBGROUP_SYSTEM.formulas[0],
        &v,
        (&b1, &b2),
    );
}
