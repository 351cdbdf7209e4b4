//! Reproduction of the Lie-algebra facts of Section 4 of the paper (Cariñena,
//! Clemente-Gallardo, Ramos, *Motion on Lie groups and its applications in
//! Control Theory*).
//!
//! Every fact is *derived* with `lie-core` and compared with the paper's
//! printed statement, which appears here as text:
//!
//! - planar rigid body with two oscillators: the input fields
//!   (vf_1st_real_pl_rb_2osc) have the brackets `X3 = 2(x1+x2) d_theta`,
//!   `X4 = 2 d_theta` and close on (comm_camp_vec_rb_two_osc); the algebra
//!   `g_4` (comm_lie_alg_rb_two_osc) has centre `<a4>`, `g_4 / z = h(3)` and
//!   is nilpotent (of step 3);
//! - kinematic car in chained form: the fields
//!   (inp_vf_kin_car_with_feedb_new_cor) have `X3 = -d_x3`, `X4 = d_x4` and
//!   close on (comm_rels_Murr_Sas_lin); `\bar g_4` (comm_lie_alg_kin_car_feed)
//!   has centre `<a4>` and `\bar g_4 / z = h(3)`;
//! - "this extension is not equivalent to the extension appearing in the
//!   case of the planar rigid body": the two central extensions of `h(3)` by
//!   `R` have different classes in `H^2(h(3), R)` (their cocycles differ by a
//!   non-coboundary). As *Lie algebras* the two are nevertheless isomorphic
//!   (both are the 4-dimensional filiform algebra); the isomorphism is
//!   exhibited and checked, so that no test claims an isomorphism invariant
//!   tells them apart;
//! - the spec-file example of DESIGN.md parses to the rigid-body algebra, and
//!   its `[system]` fields are the paper's `X1, X2`.

use lie_core::paper::{self, Printed};
use lie_core::{LieAlgebra, Poly, Rational, Spec, Subspace, Var, catalogue};
use lie_tests::support::*;

fn unit(n: usize, i: usize) -> Vec<Rational> {
    let mut v = vec![Rational::ZERO; n];
    v[i] = Rational::ONE;
    v
}

/// The non-zero brackets `[a_i, a_j] = value` (`i < j`) as printed strings.
fn printed_brackets(g: &LieAlgebra) -> Vec<String> {
    g.nonzero_brackets()
        .into_iter()
        .map(|(i, j, v)| {
            format!(
                "[{},{}] = {}",
                g.basis()[i],
                g.basis()[j],
                g.format_element(&v)
            )
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Vector fields (a polynomial vector field is a list of components).
// ---------------------------------------------------------------------------

/// `[X, Y]^i = X^j d_j Y^i - Y^j d_j X^i` (DESIGN.md, Conventions).
fn field_bracket(x: &[Poly], y: &[Poly], coords: &[Var]) -> Vec<Poly> {
    (0..coords.len())
        .map(|i| {
            let mut out = Poly::zero();
            for (j, &c) in coords.iter().enumerate() {
                out = &out + &(&x[j] * &y[i].derivative(c));
                out = &out - &(&y[j] * &x[i].derivative(c));
            }
            out
        })
        .collect()
}

/// `sum_k c_k X_k`.
fn combination(c: &[Rational], fields: &[Vec<Poly>]) -> Vec<Poly> {
    let n = fields[0].len();
    (0..n)
        .map(|i| {
            let mut out = Poly::zero();
            for (ck, f) in c.iter().zip(fields) {
                out.add_scaled(ck, &f[i]);
            }
            out
        })
        .collect()
}

/// Checks `[X_i, X_j] = sum_k c_ij^k X_k` for all pairs, with the structure
/// constants of `g`: the fields close on `g` with `X_k <-> a_k`.
fn assert_fields_close_on(fields: &[Vec<Poly>], coords: &[Var], g: &LieAlgebra) {
    assert_eq!(fields.len(), g.dim());
    for i in 0..g.dim() {
        for j in 0..g.dim() {
            assert_eq!(
                field_bracket(&fields[i], &fields[j], coords),
                combination(&g.bracket_basis(i, j), fields),
                "[X{}, X{}] in {}",
                i + 1,
                j + 1,
                g.name()
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Planar rigid body with two oscillators
// ---------------------------------------------------------------------------

/// A printed bracket table (`left, right, value` rows) as `[left,right] =
/// value` lines.
fn bracket_lines(table: &Printed) -> Vec<String> {
    table
        .rows()
        .map(|row| format!("[{},{}] = {}", row[0], row[1], row[2]))
        .collect()
}

/// (comm_lie_alg_rb_two_osc) as printed.
fn paper_g4() -> Vec<String> {
    bracket_lines(&paper::RB_ALGEBRA)
}

#[test]
fn rigid_body_vector_fields_close_on_g4() {
    // (vf_1st_real_pl_rb_2osc): X1 = d_x1 - x2^2 d_theta, X2 = d_x2 + x1^2 d_theta.
    let coords = vars(&RB_STATE);
    let inputs: Vec<Vec<Poly>> = paper::RB_FIELDS.rows().map(ps).collect();
    let (x1, x2) = (inputs[0].clone(), inputs[1].clone());
    let x3 = field_bracket(&x1, &x2, &coords);
    let x4 = field_bracket(&x1, &x3, &coords);
    // The paper: X3 = [X1,X2] = 2(x1+x2) d_theta, X4 = [X1,X3] = 2 d_theta.
    let printed: Vec<Vec<Poly>> = paper::RB_BRACKET_FIELDS.rows().map(ps).collect();
    assert_eq!(x3, printed[0]);
    assert_eq!(x4, printed[1]);
    // (comm_camp_vec_rb_two_osc): [X1,X2] = X3, [X1,X3] = X4, [X2,X3] = X4,
    // all others zero — i.e. the structure constants of the catalogue g_4.
    assert_eq!(field_bracket(&x2, &x3, &coords), x4);
    let fields = [x1, x2, x3, x4];
    assert_fields_close_on(&fields, &coords, &catalogue::rigid_body());
}

#[test]
fn rigid_body_algebra_brackets() {
    let g4 = catalogue::rigid_body();
    assert_eq!(g4.basis(), ["a1", "a2", "a3", "a4"]);
    assert_eq!(printed_brackets(&g4), paper_g4());
    // The same algebra from the paper's text, through the builder.
    let mut b = LieAlgebra::builder("g4", &["a1", "a2", "a3", "a4"]);
    for line in &paper_g4() {
        let (lhs, value) = line.split_once(" = ").expect("[x,y] = z");
        let (l, r) = lhs
            .trim_matches(|c| c == '[' || c == ']')
            .split_once(',')
            .expect("[x,y]");
        b = b.bracket(l, r, value);
    }
    assert_eq!(b.build().expect("the paper's table is a Lie algebra"), g4);
}

#[test]
fn rigid_body_centre_quotient_and_step() {
    let g4 = catalogue::rigid_body();
    // "the center z of the algebra is generated by {a4}"
    let z = g4.center();
    assert_eq!(z, g4.span_of_names(&["a4"]).expect("a4 is a basis element"));
    let printed: Vec<String> = z.basis().iter().map(|v| g4.format_element(v)).collect();
    assert_eq!(printed, ["a4"]);
    // "the factor Lie algebra g4 / z is isomorphic to h(3)": in the induced
    // basis a1, a2, a3 it *is* the Heisenberg table [a1,a2] = a3.
    let quotient = g4.quotient(&z).expect("the centre is an ideal");
    assert_eq!(quotient, catalogue::heisenberg());
    assert_eq!(printed_brackets(&quotient), ["[a1,a2] = a3"]);
    // "a central extension of h(3) by R": z is one-dimensional and central.
    assert_eq!(z.dim(), 1);
    // "the nilpotent Lie algebra": step 3, series 4 > 2 > 1 > 0.
    assert!(g4.is_nilpotent());
    assert_eq!(g4.step(), Some(3));
    let lcs: Vec<usize> = g4
        .lower_central_series()
        .iter()
        .map(Subspace::dim)
        .collect();
    assert_eq!(lcs, [4, 2, 1, 0]);
}

// ---------------------------------------------------------------------------
// Kinematic car in chained form
// ---------------------------------------------------------------------------

#[test]
fn kinematic_car_vector_fields_close_on_bar_g4() {
    // (inp_vf_kin_car_with_feedb_new_cor): X1 = d_x1 + x2 d_x3 + x3 d_x4,
    // X2 = d_x2.
    let coords = Var::indexed("x", 4);
    let inputs: Vec<Vec<Poly>> = paper::CHAINED_FIELDS.rows().map(ps).collect();
    let (x1, x2) = (inputs[0].clone(), inputs[1].clone());
    let x3 = field_bracket(&x1, &x2, &coords);
    let x4 = field_bracket(&x1, &x3, &coords);
    // The paper: X3 = [X1,X2] = -d_x3, X4 = [X1,X3] = d_x4.
    let printed: Vec<Vec<Poly>> = paper::CHAINED_BRACKET_FIELDS.rows().map(ps).collect();
    assert_eq!(x3, printed[0]);
    assert_eq!(x4, printed[1]);
    // (comm_rels_Murr_Sas_lin): [X1,X2] = X3, [X1,X3] = X4, others zero.
    let fields = [x1, x2, x3, x4];
    assert_fields_close_on(&fields, &coords, &catalogue::kinematic_car());
    // The chained form (chain_form) in R^4 is chained:4.
    assert_fields_close_on(
        &fields,
        &coords,
        &catalogue::by_name("chained:4").expect("valid"),
    );
}

#[test]
fn kinematic_car_algebra_centre_and_quotient() {
    let car = catalogue::kinematic_car();
    // (comm_lie_alg_kin_car_feed) as printed.
    assert_eq!(printed_brackets(&car), bracket_lines(&paper::CAR_ALGEBRA));
    let z = car.center();
    assert_eq!(
        z,
        car.span_of_names(&["a4"]).expect("a4 is a basis element")
    );
    let quotient = car.quotient(&z).expect("the centre is an ideal");
    assert_eq!(quotient, catalogue::heisenberg());
    assert!(car.is_nilpotent());
    assert_eq!(car.step(), Some(3));
}

// ---------------------------------------------------------------------------
// "this extension is not equivalent"
// ---------------------------------------------------------------------------

/// The 2-cocycle of a central extension `0 -> <a4> -> g -> h(3) -> 0` for
/// the section `a_i -> a_i` (i = 1, 2, 3): `omega(a_i, a_j)` = the `a4`
/// component of `[a_i, a_j]_g`, on the pairs (12), (13), (23).
fn cocycle(g: &LieAlgebra) -> Vec<Rational> {
    let a4 = g.index_of("a4").expect("a4");
    [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| g.structure_constant(i, j, a4))
        .collect()
}

/// The coboundaries `(delta f)(x, y) = -f([x, y])` of the linear forms `f` on
/// `h(3)`, on the pairs (12), (13), (23), as a subspace of `Q^3`.
fn coboundaries(h: &LieAlgebra) -> Subspace {
    let forms: Vec<Vec<Rational>> = (0..h.dim())
        .map(|k| {
            [(0, 1), (0, 2), (1, 2)]
                .iter()
                .map(|&(i, j)| -h.structure_constant(i, j, k))
                .collect()
        })
        .collect();
    Subspace::span(3, &forms)
}

#[test]
fn the_two_central_extensions_are_not_equivalent() {
    let g4 = catalogue::rigid_body();
    let car = catalogue::kinematic_car();
    let h3 = catalogue::heisenberg();
    // Both are central extensions of h(3) by R = <a4> with the same
    // identification a1, a2, a3 of the quotient (checked above); for the
    // paper's tables the cocycles are a2*^a3* + a1*^a3* and a1*^a3*.
    let (w_rb, w_car) = (cocycle(&g4), cocycle(&car));
    assert_ne!(w_rb, w_car);
    // Equivalent extensions have cohomologous cocycles; the coboundaries of
    // h(3) are the multiples of a1*^a2* only, and the difference is not one.
    let b = coboundaries(&h3);
    assert_eq!(b.dim(), 1);
    let difference: Vec<Rational> = w_rb.iter().zip(&w_car).map(|(x, y)| x - y).collect();
    assert!(
        !b.contains(&difference),
        "the extensions would be equivalent"
    );
    // Each cocycle is non-trivial: neither extension splits as h(3) + R.
    assert!(!b.contains(&w_rb) && !b.contains(&w_car));

    // The direct check: an equivalence would be psi(a_i) = a_i + f_i a4
    // (i <= 3), psi(a4) = a4, a homomorphism g4 -> car. The condition
    // [psi a_i, psi a_j]_car = psi([a_i, a_j]_g4) is affine in f; it has no
    // solution. Unknowns f = (f1, f2, f3); rows of the augmented system.
    let mut rows: Vec<Vec<Rational>> = Vec::new();
    for i in 0..4 {
        for j in (i + 1)..4 {
            // psi(x) for x in g4: coordinates plus f . (first three) on a4.
            // lhs - rhs is linear in f: [a_i + f_i a4, a_j + f_j a4]_car =
            // [a_i, a_j]_car (a4 is central); psi([a_i,a_j]_g4) =
            // [a_i,a_j]_g4 + (sum_{k<3} c_ij^k f_k) a4.
            let lhs = car.bracket_basis(i, j);
            let rhs = g4.bracket_basis(i, j);
            for (k, (l, r)) in lhs.iter().zip(&rhs).enumerate() {
                // Component k: lhs_k - rhs_k - [k == a4] * sum_m rhs_m f_m = 0,
                // written as (coefficients of f | constant).
                let mut row = vec![Rational::ZERO; 4];
                if k == 3 {
                    for (m, c) in rhs.iter().take(3).enumerate() {
                        row[m] = -c;
                    }
                }
                row[3] = l - r;
                if row.iter().any(|c| !c.is_zero()) {
                    rows.push(row);
                }
            }
        }
    }
    // Consistent iff the rank of the coefficient part equals that of the
    // augmented matrix.
    let coeff: Vec<Vec<Rational>> = rows.iter().map(|r| r[..3].to_vec()).collect();
    let rank_coeff = Subspace::span(3, &coeff).dim();
    let rank_aug = Subspace::span(4, &rows).dim();
    assert!(rank_aug > rank_coeff, "an equivalence of extensions exists");
}

#[test]
fn the_two_algebras_are_nevertheless_isomorphic() {
    // b1 = a1, b2 = a2 - a1, b3 = a3, b4 = a4 in g4 satisfy the car's table
    // [b1,b2] = b3, [b1,b3] = b4, [b2,b3] = 0: phi(a_i) = b_i is an
    // isomorphism car -> g4, which changes the identification of the
    // quotient with h(3) (a2 -> a2 - a1), so it is not an equivalence of
    // extensions.
    let g4 = catalogue::rigid_body();
    let car = catalogue::kinematic_car();
    let images: Vec<Vec<Rational>> = ["a1", "a2 - a1", "a3", "a4"]
        .iter()
        .map(|s| g4.parse_element(s).expect("element of g4"))
        .collect();
    let phi = |v: &[Rational]| -> Vec<Rational> {
        let mut out = vec![Rational::ZERO; 4];
        for (c, img) in v.iter().zip(&images) {
            for (o, x) in out.iter_mut().zip(img) {
                *o = &*o + &(c * x);
            }
        }
        out
    };
    assert_eq!(Subspace::span(4, &images).dim(), 4, "phi is invertible");
    for i in 0..4 {
        for j in 0..4 {
            assert_eq!(
                phi(&car.bracket_basis(i, j)),
                g4.bracket(&phi(&unit(4, i)), &phi(&unit(4, j))),
                "phi([a{}, a{}])",
                i + 1,
                j + 1
            );
        }
    }
    // Consistently, the invariants the structure theory computes agree:
    // series, centre, and the centraliser of [g, g] (dimension 3 in both).
    for g in [&g4, &car] {
        let lcs: Vec<usize> = g.lower_central_series().iter().map(Subspace::dim).collect();
        let derived: Vec<usize> = g.derived_series().iter().map(Subspace::dim).collect();
        assert_eq!(
            (lcs, derived, g.center().dim()),
            (vec![4, 2, 1, 0], vec![4, 2, 0], 1)
        );
        let gg = g.bracket_span(&g.full(), &g.full());
        // The centraliser is the kernel of x -> ([x, w])_w, w in a basis of
        // [g, g]; row k of block w is the functional x -> [x, w]_k.
        let mut rows: Vec<Vec<Rational>> = Vec::new();
        for w in &gg.basis() {
            let images: Vec<Vec<Rational>> = (0..4).map(|i| g.bracket(&unit(4, i), w)).collect();
            for k in 0..4 {
                rows.push(images.iter().map(|img| img[k].clone()).collect());
            }
        }
        let rank = Subspace::span(4, &rows).dim();
        assert_eq!(4 - rank, 3, "{}", g.name());
    }
}

// ---------------------------------------------------------------------------
// The spec-file example of DESIGN.md
// ---------------------------------------------------------------------------

/// The example of DESIGN.md ("Spec file (TOML)"), verbatim.
const DESIGN_SPEC: &str = r#"name = "planar rigid body with two oscillators"
basis = ["a1", "a2", "a3", "a4"]
[brackets]            # unlisted brackets are zero; antisymmetry is implied
"[a1,a2]" = "a3"
"[a1,a3]" = "a4"
"[a2,a3]" = "a4"
[system]              # optional: polynomial input fields of a Lie system
state = ["x1", "x2", "theta"]
fields = [["1", "0", "-x2^2"], ["0", "1", "x1^2"]]
"#;

#[test]
fn design_spec_example_is_the_rigid_body() {
    let spec = Spec::parse(DESIGN_SPEC, "rigid-body.toml").expect("the DESIGN.md example parses");
    assert_eq!(spec.name, "planar rigid body with two oscillators");
    let g = spec.algebra.expect("the spec has a basis");
    assert_eq!(g, catalogue::rigid_body());
    assert_eq!(printed_brackets(&g), paper_g4());
    // Its [system] is (syst_plan_rb_two_oscil): the fields X1, X2 of
    // (vf_1st_real_pl_rb_2osc), whose brackets close on the same algebra.
    let sys = spec.system.expect("the spec has a [system]");
    assert_eq!(sys.state, ["x1", "x2", "theta"]);
    let coords: Vec<Var> = sys.state.iter().map(|s| Var::new(s)).collect();
    let polys = |f: &[lie_core::Expr]| -> Vec<Poly> {
        f.iter().map(|c| c.as_poly().unwrap().clone()).collect()
    };
    let (x1, x2) = (polys(&sys.fields[0]), polys(&sys.fields[1]));
    let x3 = field_bracket(&x1, &x2, &coords);
    let x4 = field_bracket(&x1, &x3, &coords);
    assert_fields_close_on(&[x1.clone(), x2.clone(), x3, x4], &coords, &g);
    // theta' = x1^2 b2 - x2^2 b1: the theta component of b1 X1 + b2 X2.
    let (b1, b2) = (Var::new("b1"), Var::new("b2"));
    let theta_dot = &(&Poly::var(b1) * &x1[2]) + &(&Poly::var(b2) * &x2[2]);
    assert_eq!(theta_dot, p(paper::RB_SYSTEM.formulas[2]));
    // And the file round-trips through the file system.
    let path = std::env::temp_dir().join(format!("lie-tests-design-{}.toml", std::process::id()));
    std::fs::write(&path, DESIGN_SPEC).expect("temp dir is writable");
    let from_file = Spec::from_file(&path);
    std::fs::remove_file(&path).ok();
    assert_eq!(
        from_file.expect("readable").algebra.expect("algebra"),
        catalogue::rigid_body()
    );
}
