//! Fixtures: groups the suite needs beyond the catalogue.

use lie_core::{LieAlgebra, Rational};

use crate::representation::{MatrixRepresentation, e, q_lin};

/// `h(3)` in the basis `b1 = a1, b2 = a2, b3 = a1 + a3`: nilpotent, but no
/// basis element is central, so the basis has no adapted order.
pub fn heisenberg_non_adapted() -> LieAlgebra {
    LieAlgebra::builder("heisenberg-non-adapted", &["b1", "b2", "b3"])
        .bracket("b1", "b2", "b3 - b1")
        .bracket("b2", "b3", "b1 - b3")
        .build()
        .expect("a valid algebra")
}

/// A representation of [`heisenberg_non_adapted`]: `b1 = E12`, `b2 = E23`,
/// `b3 = E12 + E13`.
pub fn heisenberg_non_adapted_representation() -> MatrixRepresentation {
    let one = Rational::ONE;
    let gens = vec![
        e(3, 0, 1),
        e(3, 1, 2),
        q_lin(&[(one.clone(), &e(3, 0, 1)), (one, &e(3, 0, 2))], 3),
    ];
    MatrixRepresentation::exact(&heisenberg_non_adapted(), &gens).expect("the brackets hold")
}
