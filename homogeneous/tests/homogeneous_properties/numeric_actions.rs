//! Numeric actions written here: SE(2) on the plane, Aff(1) on the line.

use super::actions::numeric_jacobian;
use super::*;

/// `SE(2)` on the plane, second-kind coordinates `g = exp(t a1) exp(u a2)
/// exp(v a3)` of the se2 representation (a1 = E21 - E12, a2 = E13,
/// a3 = E23): `M(g) = [R(t), R(t)(u, v); 0, 1]` acting on `(x, 1)`, so
/// `Phi(g, x) = R(t)(x + (u, v))`. Its fundamental fields are
/// `X_a(x) = -A_a (x, 1)`, which satisfy `[X_a, X_b] = X_[a_a, a_b]`.
struct Se2OnPlane;

impl Action for Se2OnPlane {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        2
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let (s, c) = (g[0].sin(), g[0].cos());
        let px = x[0].clone() + g[1].clone();
        let py = x[1].clone() + g[2].clone();
        vec![
            c.clone() * px.clone() - s.clone() * py.clone(),
            s * px + c * py,
        ]
    }
}

/// `Aff(1)` on the line, second-kind coordinates `g = exp(b1 a1) exp(b2 a2)`
/// of the aff1 representation (a1 = -E12, a2 = -E11, `[a1, a2] = a1`):
/// `M(g) = [e^-b2, -b1; 0, 1]`, `Phi(g, x) = e^-b2 x - b1`, with fields
/// `X1 = d_x`, `X2 = x d_x`.
struct Aff1OnLine;

impl Action for Aff1OnLine {
    fn group_dim(&self) -> usize {
        2
    }
    fn space_dim(&self) -> usize {
        1
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        vec![(-g[1].clone()).exp() * x[0].clone() - g[0].clone()]
    }
}

/// A wrong "action" of `SE(2)`: translate after rotating, `R(t) x + (u, v)`.
/// It is the identity at `e` but is not an action in these coordinates.
struct WrongSe2;

impl Action for WrongSe2 {
    fn group_dim(&self) -> usize {
        3
    }
    fn space_dim(&self) -> usize {
        2
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let (s, c) = (g[0].sin(), g[0].cos());
        vec![
            c.clone() * x[0].clone() - s.clone() * x[1].clone() + g[1].clone(),
            s * x[0].clone() + c * x[1].clone() + g[2].clone(),
        ]
    }
}

fn numeric_group(name: &str) -> NumericGroup {
    let rep = MatrixRepresentation::builtin(name).unwrap();
    let n = rep.algebra().dim();
    NumericGroup::new(rep, Coordinates::second(n))
}

/// `Phi(g, x)` through the group's matrix: the first `m` entries of
/// `M(g) (x, 1)`.
fn matrix_action(group: &NumericGroup, g: &[f64], x: &[f64]) -> Vec<f64> {
    let mat = group.matrix(g).unwrap();
    let size = mat.nrows();
    let mut v = nalgebra::DVector::zeros(size);
    for (i, &xi) in x.iter().enumerate() {
        v[i] = xi;
    }
    v[size - 1] = 1.0;
    let w = mat * v;
    (0..x.len()).map(|i| w[i]).collect()
}

/// `-A_a (x, 1)`, restricted to the first `m` entries.
fn generator_field(group: &NumericGroup, a: usize, x: &[f64]) -> Vec<f64> {
    let generator = &group.representation().generators()[a];
    let size = generator.nrows();
    (0..x.len())
        .map(|i| {
            -(0..size)
                .map(|j| generator[(i, j)] * if j < x.len() { x[j] } else { 1.0 })
                .sum::<f64>()
        })
        .collect()
}

fn check_numeric_action<A: Action>(
    action: &A,
    group: &NumericGroup,
    g: &[f64],
    h: &[f64],
    x: &[f64],
) -> Result<(), TestCaseError> {
    let (n, m) = (action.group_dim(), action.space_dim());
    let (g, h, x) = (&g[..n], &h[..n], &x[..m]);
    // The formula is the matrix group acting on (x, 1).
    let ours: Vec<f64> = action.act::<f64>(g, x);
    let theirs = matrix_action(group, g, x);
    prop_assert!(
        abs_diff_eq!(
            ours[..],
            theirs[..],
            epsilon = 1e-12 * (1.0 + max_abs(&theirs))
        ),
        "{ours:?} vs {theirs:?}"
    );
    // Axioms, with the numeric group law.
    let samples = vec![(g.to_vec(), h.to_vec(), x.to_vec())];
    let r = check_axioms_at(action, |a, b| group.compose(a, b).unwrap(), &samples, 1e-9);
    prop_assert!(r.is_ok(), "{:?}", r);
    // Fundamental fields: AD against finite differences and against the
    // generators, and their brackets.
    let step = 1e-5;
    let values: Vec<Vec<f64>> = (0..n)
        .map(|a| fundamental_field_at(action, a, x).unwrap())
        .collect();
    for a in 0..n {
        let mut minus = vec![0.0; n];
        minus[a] = -step;
        let mut plus = vec![0.0; n];
        plus[a] = step;
        let fd: Vec<f64> = action
            .act::<f64>(&minus, x)
            .iter()
            .zip(action.act::<f64>(&plus, x))
            .map(|(u, v)| (u - v) / (2.0 * step))
            .collect();
        prop_assert!(
            abs_diff_eq!(fd[..], values[a][..], epsilon = 1e-7 * (1.0 + max_abs(&fd))),
            "X{}: {fd:?} vs {:?}",
            a + 1,
            values[a]
        );
        let from_generator = generator_field(group, a, x);
        prop_assert!(abs_diff_eq!(
            from_generator[..],
            values[a][..],
            epsilon = 1e-12 * (1.0 + max_abs(&from_generator))
        ));
    }
    let g_alg = group.representation().algebra();
    let jacs: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|a| numeric_jacobian(|y| fundamental_field_at(action, a, y).unwrap(), x, 1e-5))
        .collect();
    for a in 0..n {
        for b in a + 1..n {
            let lhs: Vec<f64> = (0..m)
                .map(|i| {
                    (0..m)
                        .map(|j| values[a][j] * jacs[b][i][j] - values[b][j] * jacs[a][i][j])
                        .sum()
                })
                .collect();
            let rhs: Vec<f64> = (0..m)
                .map(|i| {
                    (0..n)
                        .map(|k| g_alg.structure_constant(a, b, k).to_f64() * values[k][i])
                        .sum()
                })
                .collect();
            prop_assert!(
                abs_diff_eq!(lhs[..], rhs[..], epsilon = 1e-7 * (1.0 + max_abs(&rhs))),
                "[X{}, X{}]: {lhs:?} vs {rhs:?}",
                a + 1,
                b + 1
            );
        }
    }
    Ok(())
}

/// Rotation angles in `[-1, 1]` (so products stay inside the domain of the
/// logarithm), translations in `[-2, 2]`.
fn se2_element() -> impl Strategy<Value = Vec<f64>> {
    (-1.0f64..1.0, -2.0f64..2.0, -2.0f64..2.0).prop_map(|(t, u, v)| vec![t, u, v])
}

static SE2: LazyLock<NumericGroup> = LazyLock::new(|| numeric_group("se2"));
static AFF1: LazyLock<NumericGroup> = LazyLock::new(|| numeric_group("aff1"));

proptest! {
    #![proptest_config(config(32))]

    #[test]
    fn se2_acts_on_the_plane(g in se2_element(), h in se2_element(), x in point()) {
        check_numeric_action(&Se2OnPlane, &SE2, &g, &h, &x)?;
    }

    #[test]
    fn aff1_acts_on_the_line(g in group_element(), h in group_element(), x in point()) {
        check_numeric_action(&Aff1OnLine, &AFF1, &g, &h, &x)?;
    }
}

#[test]
fn the_numeric_fields_are_the_expected_ones() {
    // SE(2): X1 = y d_x - x d_y, X2 = -d_x, X3 = -d_y from -A_a (x, 1);
    // Aff(1): X1 = d_x, X2 = x d_x.
    let x = [0.7, -1.3];
    let se2: Vec<Vec<f64>> = (0..3)
        .map(|a| fundamental_field_at(&Se2OnPlane, a, &x).unwrap())
        .collect();
    assert_eq!(
        se2,
        vec![vec![-1.3, -0.7], vec![-1.0, 0.0], vec![0.0, -1.0]]
    );
    let aff: Vec<Vec<f64>> = (0..2)
        .map(|a| fundamental_field_at(&Aff1OnLine, a, &[2.5]).unwrap())
        .collect();
    assert_eq!(aff, vec![vec![1.0], vec![2.5]]);
}

#[test]
fn check_axioms_at_rejects_a_wrong_numeric_action() {
    let g = [0.5, 1.0, -0.3];
    let h = [-0.2, 0.4, 0.9];
    let x = [0.3, 0.8];
    let e = check_axioms_at(
        &WrongSe2,
        |a, b| SE2.compose(a, b).unwrap(),
        &[(g.to_vec(), h.to_vec(), x.to_vec())],
        1e-9,
    )
    .unwrap_err();
    match &e {
        HomogeneousError::ActionAxiom { axiom, detail } => {
            assert_eq!(*axiom, Axiom::Composition);
            assert!(detail.contains("defect"), "{detail}");
        }
        other => panic!("unexpected {other}"),
    }
    // The right one passes on the same sample.
    check_axioms_at(
        &Se2OnPlane,
        |a, b| SE2.compose(a, b).unwrap(),
        &[(g.to_vec(), h.to_vec(), x.to_vec())],
        1e-9,
    )
    .unwrap();
    // And a map that moves the identity fails the first axiom.
    struct Shift;
    impl Action for Shift {
        fn group_dim(&self) -> usize {
            1
        }
        fn space_dim(&self) -> usize {
            1
        }
        fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
            vec![x[0].clone() + g[0].clone() + 1.0]
        }
    }
    let e = check_axioms_at(
        &Shift,
        |a, b| vec![a[0] + b[0]],
        &[(vec![0.1], vec![0.2], vec![0.3])],
        1e-9,
    )
    .unwrap_err();
    assert!(e.to_string().contains("Phi(e, x) = x"), "{e}");
}
