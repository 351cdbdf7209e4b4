//! Group-axiom suites for `lie-groups`.
//!
//! The library's axiom suite (`lie_groups::testing`: one generic check per
//! axiom over `GroupLaw` and `TypedLieGroup`), run for every group below,
//! in the style of the sophus `test_suite`:
//!
//! - *exact groups* ([`ExactGroup`]) of `heisenberg`, `rigid-body`,
//!   `kinematic-car`, `chained:3..6`, `free-nilpotent:2,3`,
//!   `free-nilpotent:3,2`, `free-nilpotent:2,4`, `free-nilpotent:2,5` and
//!   of the Heisenberg algebra in a non-adapted basis, in coordinates of
//!   the first kind and of the second kind in basis order and in other
//!   orders (reversed, non-adapted). Each is checked
//!   twice through `GroupLaw`: *exactly* at rational points
//!   (`GroupLaw<Rational>`), and in `f64` through the compiled laws
//!   (`GroupLaw<f64>`). Where the axiom is a polynomial identity it is also
//!   checked symbolically, once per group: identity, inverse,
//!   associativity, `Ad` a homomorphism, `Ad(exp X) = exp(ad X)` (a finite
//!   series: the algebras are nilpotent), both round trips between the
//!   kinds, and the trivialised derivatives against the derivative of the
//!   composition law (`R(x)_ij = d/dy_j log(y x^-1)_i` at `y = x`,
//!   `L(x)_ij = d/dy_j log(x^-1 y)_i`);
//! - *numeric groups* ([`NumericGroup`] over
//!   [`MatrixRepresentation::builtin`]) of `se2`, `so3`, `sl2`, `aff1`,
//!   `heisenberg`, `rigid-body`, `kinematic-car` and `chained:5` in both
//!   kinds near the identity, with the trivialised derivatives against
//!   central differences of the law, and the nilpotent ones against their
//!   exact laws;
//! - the exact laws against the matrices of the representation
//!   (`matrix(x) matrix(y) = matrix(x y)`, inverses, `exp`, `Ad` as
//!   conjugation), and the numeric laws against the exact ones (product,
//!   inverse, `exp`, `log`, `Ad`, `R`, `L`);
//! - the typed groups (`TypedExactGroup<A, K>`, `TypedNumericGroup<A, K>`)
//!   of every named algebra in both kinds through the `TypedLieGroup`
//!   trait, and the exact against the numeric one for the same algebra and
//!   kind;
//! - bad input and regression tests are in `group_errors.rs`.

use std::sync::LazyLock;

use lie_core::{
    Aff1Algebra, ChainedAlgebra, HeisenbergAlgebra, KinematicCarAlgebra, LieAlgebra, Rational,
    RigidBodyAlgebra, Se2Algebra, Sl2Algebra, So3Algebra, catalogue,
};
use lie_groups::testing::{
    Subject, check_adjoint_homomorphism, check_adjoint_is_exp_ad, check_adjoint_symbolic,
    check_associativity, check_group_laws_symbolic, check_identity, check_inverse,
    check_kinds_round_trip, check_kinds_round_trip_symbolic, check_matrix_law, check_one_parameter,
    check_right_is_ad_left, check_same_law, check_trivialized_by_differences,
    check_trivialized_symbolic, check_typed_agree, check_typed_group, heisenberg_non_adapted,
    heisenberg_non_adapted_representation, rational,
};
use lie_groups::{
    Coordinates, ExactGroup, FirstKind, GroupLaw, MatrixRepresentation, NumericGroup, SecondKind,
    TypedExactGroup, TypedLieGroup, TypedNumericGroup,
};
use nalgebra::SVector;
use proptest::prelude::*;

// ---------------------------------------------------------------------------
// Configuration and strategies
// ---------------------------------------------------------------------------

/// The largest dimension among the groups below (`free-nilpotent:2,5`);
/// points are drawn in this dimension and truncated.
const MAX_DIM: usize = 14;

fn config() -> ProptestConfig {
    lie_groups::testing::config(
        40,
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/proptest-regressions/group_axioms.txt"
        ),
    )
}

fn rational_point() -> impl Strategy<Value = Vec<Rational>> {
    lie_groups::testing::rational_point(MAX_DIM)
}

fn real_point(r: f64) -> impl Strategy<Value = Vec<f64>> {
    lie_groups::testing::real_point(MAX_DIM, r)
}

// ---------------------------------------------------------------------------
// The catalogue of groups under test
// ---------------------------------------------------------------------------

fn describe(g: &LieAlgebra, c: &Coordinates) -> String {
    match c {
        Coordinates::First => format!("{} (first kind)", g.name()),
        Coordinates::Second { order } => {
            let names: Vec<&str> = order.iter().map(|&i| g.basis()[i].as_str()).collect();
            format!("{} (second kind, [{}])", g.name(), names.join(","))
        }
    }
}

struct ExactCase {
    label: String,
    compiled_label: String,
    group: ExactGroup,
    /// The same group as matrices, where a representation is known.
    matrices: Option<NumericGroup>,
}

impl ExactCase {
    /// The law at rational points.
    fn exact(&self) -> Subject<'_, ExactGroup> {
        Subject::new(&self.label, &self.group, 0.0)
    }
    /// The law in `f64`, through the compiled polynomials.
    fn compiled(&self) -> Subject<'_, ExactGroup> {
        Subject::new(&self.compiled_label, &self.group, 1e-10)
    }
}

fn exact_cases() -> Vec<ExactCase> {
    let reversed = |n: usize| (0..n).rev().collect::<Vec<_>>();
    let specs: Vec<(LieAlgebra, Vec<Vec<usize>>)> = vec![
        (
            catalogue::heisenberg(),
            vec![vec![0, 1, 2], reversed(3), vec![1, 0, 2]],
        ),
        (
            catalogue::rigid_body(),
            vec![vec![0, 1, 2, 3], reversed(4), vec![2, 0, 1, 3]],
        ),
        (
            catalogue::kinematic_car(),
            vec![vec![0, 1, 2, 3], reversed(4), vec![1, 3, 0, 2]],
        ),
        (catalogue::chained(3).unwrap(), vec![vec![0, 1, 2]]),
        (catalogue::chained(4).unwrap(), vec![vec![0, 1, 2, 3]]),
        (
            catalogue::chained(5).unwrap(),
            vec![(0..5).collect(), reversed(5)],
        ),
        (
            catalogue::chained(6).unwrap(),
            vec![(0..6).collect(), vec![5, 0, 4, 1, 3, 2]],
        ),
        (
            catalogue::by_name("free-nilpotent:2,3").unwrap(),
            vec![(0..5).collect(), reversed(5)],
        ),
        (
            catalogue::by_name("free-nilpotent:3,2").unwrap(),
            vec![(0..6).collect(), reversed(6)],
        ),
        (
            catalogue::by_name("free-nilpotent:2,4").unwrap(),
            vec![(0..8).collect(), reversed(8)],
        ),
        (
            catalogue::by_name("free-nilpotent:2,5").unwrap(),
            vec![(0..14).collect()],
        ),
        (heisenberg_non_adapted(), vec![vec![1, 2, 0], vec![2, 0, 1]]),
    ];
    let mut out = Vec::new();
    for (g, orders) in specs {
        let mut coords = vec![Coordinates::First];
        for o in orders {
            coords.push(Coordinates::second_with_order(&g, &o).expect("a permutation"));
        }
        for c in coords {
            let label = describe(&g, &c);
            let group = ExactGroup::new(&g, c.clone()).unwrap_or_else(|e| panic!("{label}: {e}"));
            let rep = if g.name() == "heisenberg-non-adapted" {
                Some(heisenberg_non_adapted_representation())
            } else {
                MatrixRepresentation::builtin(g.name()).ok()
            };
            out.push(ExactCase {
                compiled_label: format!("{label}, compiled"),
                matrices: rep.map(|r| NumericGroup::new(r, c.clone())),
                label,
                group,
            });
        }
    }
    out
}

static EXACT: LazyLock<Vec<ExactCase>> = LazyLock::new(exact_cases);

struct NumericCase {
    label: String,
    group: NumericGroup,
    /// The exact law of the same group, for the nilpotent algebras.
    exact: Option<(String, ExactGroup)>,
}

impl NumericCase {
    fn law(&self) -> Subject<'_, NumericGroup> {
        Subject::new(&self.label, &self.group, 1e-9)
    }
    fn exact(&self) -> Option<Subject<'_, ExactGroup>> {
        self.exact
            .as_ref()
            .map(|(label, g)| Subject::new(label, g, 1e-10))
    }
}

fn numeric_cases() -> Vec<NumericCase> {
    let names = [
        "se2",
        "so3",
        "sl2",
        "aff1",
        "heisenberg",
        "rigid-body",
        "kinematic-car",
        "chained:5",
    ];
    let mut out = Vec::new();
    for name in names {
        let rep = MatrixRepresentation::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = rep.algebra().clone();
        let n = g.dim();
        let reversed: Vec<usize> = (0..n).rev().collect();
        for c in [
            Coordinates::First,
            Coordinates::second(n),
            Coordinates::second_with_order(&g, &reversed).unwrap(),
        ] {
            let label = format!("{} numeric", describe(&g, &c));
            let exact = ExactGroup::new(&g, c.clone())
                .ok()
                .map(|e| (format!("{label}, exact"), e));
            out.push(NumericCase {
                label,
                group: NumericGroup::new(rep.clone(), c),
                exact,
            });
        }
    }
    out
}

static NUMERIC: LazyLock<Vec<NumericCase>> = LazyLock::new(numeric_cases);

fn cut<T: Clone>(v: &[T], n: usize) -> Vec<T> {
    v[..n].to_vec()
}

fn to_f64(v: &[Rational]) -> Vec<f64> {
    v.iter().map(Rational::to_f64).collect()
}

/// Scales a point of `[-1, 1]^n` for the numeric groups.
fn small(v: &[f64], n: usize, r: f64) -> Vec<f64> {
    v[..n].iter().map(|c| c * r).collect()
}

/// Numeric groups are tested on `[-0.5, 0.5]^n` (the product of three stays
/// well inside the domain of the logarithm).
const NUMERIC_RADIUS: f64 = 0.5;

#[test]
fn the_catalogue_of_groups_is_complete() {
    // Guard against a silently shrinking suite.
    assert_eq!(EXACT.len(), 36);
    assert_eq!(EXACT.iter().filter(|c| c.matrices.is_some()).count(), 25);
    assert_eq!(NUMERIC.len(), 24);
    assert_eq!(NUMERIC.iter().filter(|c| c.exact.is_some()).count(), 12);
}

// ---------------------------------------------------------------------------
// Exact groups: polynomial identities
// ---------------------------------------------------------------------------

#[test]
fn exact_group_laws_are_polynomial_identities() {
    for c in EXACT.iter() {
        check_group_laws_symbolic(&c.label, &c.group);
    }
}

#[test]
fn exact_kinds_round_trip_symbolically() {
    for c in EXACT.iter() {
        check_kinds_round_trip_symbolic(&c.label, &c.group);
    }
}

#[test]
fn exact_adjoint_is_exp_ad_and_a_homomorphism_symbolically() {
    for c in EXACT.iter() {
        check_adjoint_symbolic(&c.label, &c.group);
    }
}

#[test]
fn exact_trivialized_derivatives_are_derivatives_of_the_law() {
    for c in EXACT.iter() {
        check_trivialized_symbolic(&c.label, &c.group);
    }
}

// ---------------------------------------------------------------------------
// Property tests: every axiom on every group
// ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(config())]

    #[test]
    fn identity(x in rational_point(), r in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            check_identity(&c.exact(), &cut(&x, n))?;
            check_identity(&c.compiled(), &to_f64(&cut(&x, n)))?;
        }
        for c in NUMERIC.iter() {
            check_identity(&c.law(), &small(&r, c.group.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn inverse(x in rational_point(), r in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            check_inverse(&c.exact(), &cut(&x, n))?;
            check_inverse(&c.compiled(), &to_f64(&cut(&x, n)))?;
        }
        for c in NUMERIC.iter() {
            check_inverse(&c.law(), &small(&r, c.group.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn associativity(
        x in rational_point(), y in rational_point(), z in rational_point(),
        a in real_point(1.0), b in real_point(1.0), d in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            let (x, y, z) = (cut(&x, n), cut(&y, n), cut(&z, n));
            check_associativity(&c.exact(), &x, &y, &z)?;
            check_associativity(&c.compiled(), &to_f64(&x), &to_f64(&y), &to_f64(&z))?;
        }
        for c in NUMERIC.iter() {
            let n = c.group.dim();
            let r = NUMERIC_RADIUS;
            check_associativity(&c.law(), &small(&a, n, r), &small(&b, n, r), &small(&d, n, r))?;
        }
    }

    #[test]
    fn adjoint_is_a_homomorphism(
        x in rational_point(), y in rational_point(), u in rational_point(), v in rational_point(),
        a in real_point(1.0), b in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            let (x, y, u, v) = (cut(&x, n), cut(&y, n), cut(&u, n), cut(&v, n));
            check_adjoint_homomorphism(&c.exact(), &x, &y, &u, &v)?;
            check_adjoint_homomorphism(&c.compiled(), &to_f64(&x), &to_f64(&y), &to_f64(&u), &to_f64(&v))?;
        }
        for c in NUMERIC.iter() {
            let n = c.group.dim();
            let r = NUMERIC_RADIUS;
            let (x, y) = (small(&a, n, r), small(&b, n, r));
            check_adjoint_homomorphism(&c.law(), &x, &y, &small(&b, n, 1.0), &small(&a, n, 1.0))?;
        }
    }

    #[test]
    fn adjoint_of_exp_is_exp_of_ad(v in rational_point(), a in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            check_adjoint_is_exp_ad(&c.exact(), &cut(&v, n))?;
            check_adjoint_is_exp_ad(&c.compiled(), &to_f64(&cut(&v, n)))?;
        }
        for c in NUMERIC.iter() {
            check_adjoint_is_exp_ad(&c.law(), &small(&a, c.group.dim(), NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn one_parameter_subgroups(
        v in rational_point(), s in rational(), t in rational(),
        a in real_point(1.0), sf in -1.0..=1.0f64, tf in -1.0..=1.0f64,
    ) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            let v = cut(&v, n);
            check_one_parameter(&c.exact(), &v, &s, &t)?;
            check_one_parameter(&c.compiled(), &to_f64(&v), &s.to_f64(), &t.to_f64())?;
        }
        for c in NUMERIC.iter() {
            check_one_parameter(&c.law(), &small(&a, c.group.dim(), NUMERIC_RADIUS), &sf, &tf)?;
        }
    }

    #[test]
    fn first_and_second_kind_round_trip(
        x in rational_point(), v in rational_point(), a in real_point(1.0), b in real_point(1.0),
    ) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            check_kinds_round_trip(&c.exact(), &cut(&x, n), &cut(&v, n))?;
            check_kinds_round_trip(&c.compiled(), &to_f64(&cut(&x, n)), &to_f64(&cut(&v, n)))?;
        }
        for c in NUMERIC.iter() {
            let n = c.group.dim();
            check_kinds_round_trip(&c.law(), &small(&a, n, NUMERIC_RADIUS), &small(&b, n, NUMERIC_RADIUS))?;
        }
    }

    #[test]
    fn trivialized_derivatives(x in rational_point(), a in real_point(1.0), b in real_point(1.0)) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            check_right_is_ad_left(&c.exact(), &cut(&x, n))?;
            check_right_is_ad_left(&c.compiled(), &small(&a, n, 1.0))?;
            check_trivialized_by_differences(&c.compiled(), &small(&a, n, 1.0), &small(&b, n, 1.0))?;
        }
        for c in NUMERIC.iter() {
            let n = c.group.dim();
            check_right_is_ad_left(&c.law(), &small(&a, n, NUMERIC_RADIUS))?;
            check_trivialized_by_differences(&c.law(), &small(&a, n, NUMERIC_RADIUS), &small(&b, n, 1.0))?;
        }
    }

    #[test]
    fn exact_laws_match_the_matrix_representation(x in real_point(2.0), y in real_point(2.0)) {
        for c in EXACT.iter() {
            if let Some(m) = &c.matrices {
                let n = c.group.dim();
                check_matrix_law(&c.compiled(), m, &cut(&x, n), &cut(&y, n))?;
            }
        }
    }

    #[test]
    fn numeric_laws_match_the_exact_laws(a in real_point(1.0), b in real_point(1.0)) {
        for c in NUMERIC.iter() {
            if let Some(e) = c.exact() {
                let n = c.group.dim();
                check_same_law(&c.law(), &e, &small(&a, n, NUMERIC_RADIUS), &small(&b, n, NUMERIC_RADIUS))?;
            }
        }
    }

    #[test]
    fn compiled_laws_agree_with_exact_evaluation(x in rational_point(), y in rational_point()) {
        for c in EXACT.iter() {
            let n = c.group.dim();
            let (x, y) = (cut(&x, n), cut(&y, n));
            let exact = to_f64(&c.group.compose(&x, &y).unwrap());
            let compiled = c.group.compose(&to_f64(&x), &to_f64(&y)).unwrap();
            prop_assert!(
                approx::relative_eq!(exact.as_slice(), compiled.as_slice(), epsilon = 1e-12, max_relative = 1e-12),
                "{}: {exact:?} vs {compiled:?}", c.label
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Typed groups through the TypedLieGroup trait
// ---------------------------------------------------------------------------

fn sv<const N: usize>(v: &[f64], r: f64) -> SVector<f64, N> {
    SVector::<f64, N>::from_iterator(v[..N].iter().map(|c| c * r))
}

macro_rules! typed_group {
    ($name:ident, $ty:ty) => {
        static $name: LazyLock<$ty> = LazyLock::new(|| <$ty>::new().expect(stringify!($ty)));
    };
}

typed_group!(RB_SECOND, TypedExactGroup<RigidBodyAlgebra, SecondKind>);
typed_group!(RB_FIRST, TypedExactGroup<RigidBodyAlgebra, FirstKind>);
typed_group!(CAR_FIRST, TypedExactGroup<KinematicCarAlgebra, FirstKind>);
typed_group!(CAR_SECOND, TypedExactGroup<KinematicCarAlgebra, SecondKind>);
typed_group!(H_FIRST, TypedExactGroup<HeisenbergAlgebra, FirstKind>);
typed_group!(H_SECOND, TypedExactGroup<HeisenbergAlgebra, SecondKind>);
typed_group!(
    CHAINED5_FIRST,
    TypedExactGroup<ChainedAlgebra<5>, FirstKind>
);
typed_group!(
    CHAINED5_SECOND,
    TypedExactGroup<ChainedAlgebra<5>, SecondKind>
);
typed_group!(SO3_FIRST, TypedNumericGroup<So3Algebra, FirstKind>);
typed_group!(SO3_SECOND, TypedNumericGroup<So3Algebra, SecondKind>);
typed_group!(SE2_FIRST, TypedNumericGroup<Se2Algebra, FirstKind>);
typed_group!(SE2_SECOND, TypedNumericGroup<Se2Algebra, SecondKind>);
typed_group!(SL2_FIRST, TypedNumericGroup<Sl2Algebra, FirstKind>);
typed_group!(SL2_SECOND, TypedNumericGroup<Sl2Algebra, SecondKind>);
typed_group!(AFF1_FIRST, TypedNumericGroup<Aff1Algebra, FirstKind>);
typed_group!(AFF1_SECOND, TypedNumericGroup<Aff1Algebra, SecondKind>);
typed_group!(M_H_FIRST, TypedNumericGroup<HeisenbergAlgebra, FirstKind>);
typed_group!(M_H_SECOND, TypedNumericGroup<HeisenbergAlgebra, SecondKind>);
typed_group!(M_RB_SECOND, TypedNumericGroup<RigidBodyAlgebra, SecondKind>);
typed_group!(M_RB_FIRST, TypedNumericGroup<RigidBodyAlgebra, FirstKind>);
typed_group!(M_CAR_SECOND, TypedNumericGroup<KinematicCarAlgebra, SecondKind>);
typed_group!(M_CAR_FIRST, TypedNumericGroup<KinematicCarAlgebra, FirstKind>);
typed_group!(
    M_CHAINED5_FIRST,
    TypedNumericGroup<ChainedAlgebra<5>, FirstKind>
);
typed_group!(
    M_CHAINED5_SECOND,
    TypedNumericGroup<ChainedAlgebra<5>, SecondKind>
);

fn typed<'a, G>(label: &'a str, g: &'a G, tol: f64) -> Subject<'a, G> {
    Subject::new(label, g, tol)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn typed_groups_satisfy_the_axioms(a in real_point(1.0), b in real_point(1.0), c in real_point(1.0)) {
        // Exact groups on [-2, 2]^N.
        let p2 = |r: f64| [sv::<2>(&a, r), sv::<2>(&b, r), sv::<2>(&c, r)];
        let p3 = |r: f64| [sv::<3>(&a, r), sv::<3>(&b, r), sv::<3>(&c, r)];
        let p4 = |r: f64| [sv::<4>(&a, r), sv::<4>(&b, r), sv::<4>(&c, r)];
        let p5 = |r: f64| [sv::<5>(&a, r), sv::<5>(&b, r), sv::<5>(&c, r)];
        let t = 1e-10;
        check_typed_group(&typed("TypedExactGroup<RigidBody, SecondKind>", &*RB_SECOND, t), p4(2.0))?;
        check_typed_group(&typed("TypedExactGroup<RigidBody, FirstKind>", &*RB_FIRST, t), p4(2.0))?;
        check_typed_group(&typed("TypedExactGroup<KinematicCar, FirstKind>", &*CAR_FIRST, t), p4(2.0))?;
        check_typed_group(&typed("TypedExactGroup<KinematicCar, SecondKind>", &*CAR_SECOND, t), p4(2.0))?;
        check_typed_group(&typed("TypedExactGroup<Heisenberg, FirstKind>", &*H_FIRST, t), p3(2.0))?;
        check_typed_group(&typed("TypedExactGroup<Heisenberg, SecondKind>", &*H_SECOND, t), p3(2.0))?;
        check_typed_group(&typed("TypedExactGroup<Chained<5>, FirstKind>", &*CHAINED5_FIRST, t), p5(2.0))?;
        check_typed_group(&typed("TypedExactGroup<Chained<5>, SecondKind>", &*CHAINED5_SECOND, t), p5(2.0))?;
        // Matrix groups near the identity.
        let r = NUMERIC_RADIUS;
        let t = 1e-9;
        check_typed_group(&typed("TypedNumericGroup<So3, FirstKind>", &*SO3_FIRST, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<So3, SecondKind>", &*SO3_SECOND, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Se2, FirstKind>", &*SE2_FIRST, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Se2, SecondKind>", &*SE2_SECOND, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Sl2, FirstKind>", &*SL2_FIRST, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Sl2, SecondKind>", &*SL2_SECOND, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Aff1, FirstKind>", &*AFF1_FIRST, t), p2(r))?;
        check_typed_group(&typed("TypedNumericGroup<Aff1, SecondKind>", &*AFF1_SECOND, t), p2(r))?;
        check_typed_group(&typed("TypedNumericGroup<Heisenberg, FirstKind>", &*M_H_FIRST, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<Heisenberg, SecondKind>", &*M_H_SECOND, t), p3(r))?;
        check_typed_group(&typed("TypedNumericGroup<RigidBody, FirstKind>", &*M_RB_FIRST, t), p4(r))?;
        check_typed_group(&typed("TypedNumericGroup<RigidBody, SecondKind>", &*M_RB_SECOND, t), p4(r))?;
        check_typed_group(&typed("TypedNumericGroup<KinematicCar, FirstKind>", &*M_CAR_FIRST, t), p4(r))?;
        check_typed_group(&typed("TypedNumericGroup<KinematicCar, SecondKind>", &*M_CAR_SECOND, t), p4(r))?;
        check_typed_group(&typed("TypedNumericGroup<Chained<5>, FirstKind>", &*M_CHAINED5_FIRST, t), p5(r))?;
        check_typed_group(&typed("TypedNumericGroup<Chained<5>, SecondKind>", &*M_CHAINED5_SECOND, t), p5(r))?;
    }

    #[test]
    fn typed_exact_and_matrix_groups_agree(a in real_point(1.0), b in real_point(1.0)) {
        let r = NUMERIC_RADIUS;
        let (x, y) = (sv::<4>(&a, r), sv::<4>(&b, r));
        check_typed_agree("RigidBody, SecondKind", &*RB_SECOND, &*M_RB_SECOND, x, y)?;
        check_typed_agree("RigidBody, FirstKind", &*RB_FIRST, &*M_RB_FIRST, x, y)?;
        check_typed_agree("KinematicCar, SecondKind", &*CAR_SECOND, &*M_CAR_SECOND, x, y)?;
        check_typed_agree("KinematicCar, FirstKind", &*CAR_FIRST, &*M_CAR_FIRST, x, y)?;
        let (x3, y3) = (sv::<3>(&a, r), sv::<3>(&b, r));
        check_typed_agree("Heisenberg, FirstKind", &*H_FIRST, &*M_H_FIRST, x3, y3)?;
        check_typed_agree("Heisenberg, SecondKind", &*H_SECOND, &*M_H_SECOND, x3, y3)?;
        let (x5, y5) = (sv::<5>(&a, r), sv::<5>(&b, r));
        check_typed_agree("Chained<5>, FirstKind", &*CHAINED5_FIRST, &*M_CHAINED5_FIRST, x5, y5)?;
        check_typed_agree("Chained<5>, SecondKind", &*CHAINED5_SECOND, &*M_CHAINED5_SECOND, x5, y5)?;
        // The typed law is the exact one: at points that are binary
        // fractions (exact in both f64 and Q), `compose` agrees with the
        // exact `compose` up to the rounding of the evaluation.
        let (xq, yq) = (rationalize(&x), rationalize(&y));
        let to_sv = |v: &[Rational]| SVector::<f64, 4>::from_iterator(to_f64(v));
        let xy = RB_SECOND.compose(&to_sv(&xq), &to_sv(&yq)).unwrap();
        let exact = RB_SECOND.dynamic().compose(&xq, &yq).unwrap();
        prop_assert!(
            approx::relative_eq!(xy, to_sv(&exact), epsilon = 1e-13, max_relative = 1e-13),
            "{} vs {:?}", xy, exact
        );
    }
}

/// `f64` values rounded to multiples of `2^-40`, as exact rationals (which
/// convert back to `f64` exactly).
fn rationalize<const N: usize>(v: &SVector<f64, N>) -> Vec<Rational> {
    let scale = (1i64 << 40) as f64;
    v.iter()
        .map(|c| Rational::new((c * scale).round() as i64, 1i64 << 40))
        .collect()
}
