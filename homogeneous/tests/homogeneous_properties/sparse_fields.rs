//! The fundamental fields by their non-zero components are the
//! derivative they replaced: `X_a^i = -dPhi^i/dg_a` at `g = e`, computed
//! here by differentiating the action's formulas, for quotients of the
//! catalogue's nilpotent algebras by random subgroups, in both kinds; the
//! dense fields and their written form agree with them.

use super::*;

const NAMES: [&str; 5] = [
    "heisenberg",
    "rigid-body",
    "kinematic-car",
    "chained:5",
    "free-nilpotent:2,3",
];

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn sparse_fundamental_fields_are_the_derivative(
        which in 0..NAMES.len(),
        last in 1usize..3,
        second in any::<bool>(),
    ) {
        let g = catalogue::by_name(NAMES[which]).unwrap();
        let n = g.dim();
        // The last `last` basis elements span an ideal (the lower central
        // series ends in them) in these graded bases: a subalgebra.
        let sub: Vec<usize> = (n - last..n).collect();
        let coords = if second { Coordinates::second(n) } else { Coordinates::First };
        let q = Quotient::new(&g, &sub, coords).unwrap();
        let action = q.action();
        let at_e: HashMap<Var, Poly> =
            action.group_vars().iter().map(|&v| (v, Poly::zero())).collect();
        let dense = action.fundamental_fields();
        let strings = action.fundamental_field_strings();
        for (a, col) in action.fundamental_fields_sparse().iter().enumerate() {
            let want: Vec<(usize, Poly)> = action
                .formulas()
                .iter()
                .enumerate()
                .map(|(i, phi)| (i, -&phi.derivative(action.group_vars()[a]).substitute(&at_e)))
                .filter(|(_, p)| !p.is_zero())
                .collect();
            prop_assert_eq!(col, &want, "{} X_{}", NAMES[which], a + 1);
            for (i, c) in dense[a].components().iter().enumerate() {
                let w = want.iter().find(|e| e.0 == i).map_or_else(Poly::zero, |e| e.1.clone());
                prop_assert_eq!(c, &Expr::from_poly(w));
            }
            prop_assert_eq!(&strings[a], &dense[a].to_string());
        }
    }
}
