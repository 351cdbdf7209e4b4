//! The paper's printed formulas, as data.
//!
//! *Motion on Lie groups and its applications in Control Theory*
//! (Cariñena, Clemente-Gallardo, Ramos) prints, for its two examples — the
//! planar rigid body with two oscillators (Section 4.1) and the
//! front-wheel driven kinematic car (Section 4.2) — the vector fields,
//! brackets, Wei–Norman systems, actions, composition laws, the adjoint
//! representation and the reduced systems. The workspace *derives* every
//! one of them from structure constants; none of the strings below is ever
//! used to compute anything. They are the expected values that the paper
//! tests and `lie demo` compare the derivations with, kept in one table so
//! that each printed formula is written exactly once.
//!
//! Each [`Printed`] entry carries the paper's equation label (the LaTeX
//! `\label`, e.g. `accion_rb_two_oscil_coord_can_2nd_class`; for a formula
//! the paper prints without a label, the label of the subsection followed
//! by `/` and a short name), what it is, and its components in the
//! expression syntax of [`crate::Poly::parse`]. The paper's letters are
//! kept: group coordinates `a, b, c, d` and `ap, bp, cp, dp` for the primed
//! ones, velocities `adot, bdot, cdot, ddot`, initial conditions `x10, x20,
//! theta0, x30, x40`, and `v1..v4`, `b1, b2`, `y1..y3` as printed. The car's
//! physical formulas contain `tan`, `sec`, `sin`, `cos`, `arctan`; they are
//! kept verbatim as text.
//!
//! Where the paper misprints, the entry holds what is printed and
//! [`Printed::misprint`] says what the derivation gives instead.
//!
//! # Examples
//!
//! ```
//! use lie_core::{paper, Poly};
//!
//! let action = paper::find("accion_rb_two_oscil_coord_can_2nd_class").unwrap();
//! assert_eq!(action.formulas.len(), 3);
//! let theta = Poly::parse(action.formulas[2]).unwrap();
//! assert_eq!(theta.variables().len(), 7); // theta, x1, x2, a, b, c, d
//! assert!(paper::TABLE.iter().all(|p| p.columns >= 1));
//! ```

/// One printed formula of the paper (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Printed {
    /// The paper's equation label, or `subsection/name` for an unlabelled
    /// formula.
    pub label: &'static str,
    /// What the formula is, in words.
    pub what: &'static str,
    /// The components, row by row (a matrix is stored row-major).
    pub formulas: &'static [&'static str],
    /// Components per row: 1 for a list, `n` for an `n x n` matrix.
    pub columns: usize,
    /// What the derivation gives where the print is wrong.
    pub misprint: Option<&'static str>,
}

impl Printed {
    /// The rows of the formula (one component each for a list).
    pub fn rows(&self) -> impl Iterator<Item = &'static [&'static str]> {
        self.formulas.chunks(self.columns)
    }
}

const fn list(
    label: &'static str,
    what: &'static str,
    formulas: &'static [&'static str],
) -> Printed {
    Printed {
        label,
        what,
        formulas,
        columns: 1,
        misprint: None,
    }
}

/// (syst_plan_rb_two_oscil): the rigid body with two oscillators,
/// `(x1', x2', theta')` in the controls `b1, b2`.
pub const RB_SYSTEM: Printed = list(
    "syst_plan_rb_two_oscil",
    "planar rigid body with two oscillators: x1', x2', theta'",
    &["b1", "b2", "x1^2*b2 - x2^2*b1"],
);

/// (vf_1st_real_pl_rb_2osc): its input fields `X1`, `X2`, components in
/// `(x1, x2, theta)`.
pub const RB_FIELDS: Printed = Printed {
    columns: 3,
    ..list(
        "vf_1st_real_pl_rb_2osc",
        "the rigid body's input fields X1, X2 (rows), components d_x1, d_x2, d_theta",
        &["1", "0", "-x2^2", "0", "1", "x1^2"],
    )
};

/// The brackets `X3 = [X1, X2]`, `X4 = [X1, X3]` printed after
/// (vf_1st_real_pl_rb_2osc).
pub const RB_BRACKET_FIELDS: Printed = Printed {
    columns: 3,
    ..list(
        "planar_rb_two_osc/brackets",
        "X3 = [X1, X2] and X4 = [X1, X3] (rows), components d_x1, d_x2, d_theta",
        &["0", "0", "2*(x1 + x2)", "0", "0", "2"],
    )
};

/// (comm_lie_alg_rb_two_osc): the non-vanishing brackets of `g_4`, as
/// `left, right, value` rows.
pub const RB_ALGEBRA: Printed = Printed {
    columns: 3,
    ..list(
        "comm_lie_alg_rb_two_osc",
        "the non-vanishing brackets of g4: [a1,a2] = a3, [a1,a3] = a4, [a2,a3] = a4",
        &["a1", "a2", "a3", "a1", "a3", "a4", "a2", "a3", "a4"],
    )
};

/// (sist_vs_rb_two_oscil): the Wei–Norman system of `G_4` for the
/// factorisation (fact_WN_1_rb_two_oscil), `v1'..v4'`.
pub const RB_WEI_NORMAN: Printed = list(
    "sist_vs_rb_two_oscil",
    "Wei-Norman system on G4, order a1, a2, a3, a4, inputs b1, b2: v1'..v4'",
    &["b1", "b2", "b2*v1", "b2*v1*(v1/2 + v2)"],
);

/// (accion_rb_two_oscil_coord_can_2nd_class): the action of `G_4` on
/// `R^2 x S^1` in coordinates of the second kind `(a, b, c, d)`.
pub const RB_ACTION: Printed = list(
    "accion_rb_two_oscil_coord_can_2nd_class",
    "the action Phi((a, b, c, d), (x1, x2, theta)) of G4, second kind",
    &[
        "x1 - a",
        "x2 - b",
        "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d",
    ],
);

/// The composition law of `G_4` in coordinates of the second kind, printed
/// after (accion_rb_two_oscil_coord_can_2nd_class).
pub const RB_LAW_SECOND: Printed = list(
    "planar_rb_two_osc/law_second_kind",
    "(a, b, c, d)(ap, bp, cp, dp) in G4, second kind",
    &[
        "a + ap",
        "b + bp",
        "c + cp - b*ap",
        "d + dp - c*(ap + bp) + b*ap*(b + 2*bp + ap)/2",
    ],
);

/// The general solution of (syst_plan_rb_two_oscil) through the Wei–Norman
/// solution, `Phi((-v1, -v2, -v3, -v4), (x10, x20, theta0))`.
pub const RB_GENERAL_SOLUTION: Printed = list(
    "planar_rb_two_osc/general_solution",
    "the general solution Phi(-v, (x10, x20, theta0)) of the rigid body",
    &[
        "x10 + v1",
        "x20 + v2",
        "theta0 - v1*x20^2 + v2*x10^2 - 2*(v1*v2 - v3)*x20 + 2*v3*x10 - v1*v2^2 + 2*v4",
    ],
);

/// The composition law of `G_4` in coordinates of the first kind.
pub const RB_LAW_FIRST: Printed = list(
    "planar_rb_two_osc/law_first_kind",
    "(a, b, c, d)(ap, bp, cp, dp) in G4, first kind",
    &[
        "a + ap",
        "b + bp",
        "c + cp + (a*bp - b*ap)/2",
        "d + dp + (a*cp - c*ap)/2 + (b*cp - c*bp)/2 + (a*bp - b*ap)*(a - ap + b - bp)/12",
    ],
);

/// (Adjoint_G_rb_two_oscil): `Ad(a, b, c, d)` of `G_4`, first kind
/// (entry `[i][j]` the coefficient of `a_i` in `Ad(g) a_j`).
pub const RB_ADJOINT: Printed = Printed {
    columns: 4,
    ..list(
        "Adjoint_G_rb_two_oscil",
        "Ad(a, b, c, d) of G4, first kind, row-major",
        &[
            "1",
            "0",
            "0",
            "0",
            "0",
            "1",
            "0",
            "0",
            "-b",
            "a",
            "1",
            "0",
            "-b/2*(a + b) - c",
            "a/2*(a + b) - c",
            "a + b",
            "1",
        ],
    )
};

/// `R_(g^-1 * g)(g')` of `G_4` in coordinates of the first kind, in the
/// velocities `adot..ddot`.
pub const RB_RIGHT_TRIVIALIZED: Printed = list(
    "planar_rb_two_osc/right_trivialized",
    "R_(g^-1*g)(g') of G4, first kind",
    &[
        "adot",
        "bdot",
        "cdot - (b*adot - a*bdot)/2",
        "ddot - (a*b + b^2 + 3*c)*adot/6 + (a^2 + a*b - 3*c)*bdot/6 + (a + b)*cdot/2",
    ],
);

/// The action of `G_4` on `M = G_4/H`, `H` the centre, first kind.
pub const RB_QUOTIENT_ACTION: Printed = list(
    "planar_rb_two_osc/quotient_action",
    "Phi((a, b, c, d), (y1, y2, y3)) on G4/Z, first kind",
    &["y1 + a", "y2 + b", "y3 + c + (a*y2 - b*y1)/2"],
);

/// The fundamental fields `X1^H..X4^H` on `G_4/H` (rows; components
/// `d_y1, d_y2, d_y3`).
pub const RB_QUOTIENT_FIELDS: Printed = Printed {
    columns: 3,
    ..list(
        "planar_rb_two_osc/quotient_fields",
        "X1^H..X4^H on G4/Z (rows), components d_y1, d_y2, d_y3",
        &[
            "-1", "0", "-y2/2", "0", "-1", "y1/2", "0", "0", "-1", "0", "0", "0",
        ],
    )
};

/// (Lie_sys_H3_hom_sp1): the Lie system on `G_4/H`, `y1'..y3'`.
pub const RB_QUOTIENT_SYSTEM: Printed = list(
    "Lie_sys_H3_hom_sp1",
    "the Lie system on G4/Z (Brockett type): y1', y2', y3'",
    &["-b1", "-b2", "(b2*y1 - b1*y2)/2"],
);

/// The reduced system on `H` (the centre) given by Theorem 1
/// (teor_reduccion) for the rigid body, `d'`.
pub const RB_SUBGROUP_SYSTEM: Printed = list(
    "planar_rb_two_osc/subgroup_system",
    "the system on H = Z(G4) from Theorem 1: d'",
    &["((y1 + y2)*(b1*y2 - b2*y1) - 6*y3*(b1 + b2))/12"],
);

/// (sist_Murr_Sas): the kinematic car, `x', y', phi', theta'` as printed
/// (wheelbase 1), in the controls `c1, c2`.
pub const CAR_SYSTEM: Printed = list(
    "sist_Murr_Sas",
    "the front-wheel driven kinematic car: x', y', phi', theta' (text)",
    &["c1", "c1*tan(theta)", "c2", "c1*tan(phi)*sec(theta)"],
);

/// (inp_vf_kin_car): the car's input fields `Y1`, `Y2` (rows; components
/// `d_x, d_y, d_theta, d_phi`).
pub const CAR_FIELDS: Printed = Printed {
    columns: 4,
    ..list(
        "inp_vf_kin_car",
        "the car's input fields Y1, Y2 (rows), components d_x, d_y, d_theta, d_phi (text)",
        &[
            "1",
            "tan(theta)",
            "tan(phi)*sec(theta)",
            "0",
            "0",
            "0",
            "0",
            "1",
        ],
    )
};

/// The brackets `Y3 = [Y1, Y2]`, `Y4 = [Y1, Y3]` printed after
/// (inp_vf_kin_car).
pub const CAR_BRACKET_FIELDS: Printed = Printed {
    columns: 4,
    misprint: Some(
        "Y4 = [Y1, Y3] is printed with sec^2(theta); the bracket gives \
         sec^3(theta)*sec^2(phi)*d_y",
    ),
    ..list(
        "Kin_car/brackets",
        "Y3 = [Y1, Y2] and Y4 = [Y1, Y3] (rows), components d_x, d_y, d_theta, d_phi (text)",
        &[
            "0",
            "0",
            "-sec(theta)*sec(phi)^2",
            "0",
            "0",
            "sec(theta)^2*sec(phi)^2",
            "0",
            "0",
        ],
    )
};

/// (feedback_Kinem_car): the feedback `c1, c2` in the new inputs `b1, b2`.
pub const CAR_FEEDBACK: Printed = list(
    "feedback_Kinem_car",
    "the feedback c1, c2 in the new inputs b1, b2 (text)",
    &[
        "b1",
        "-3*sin(phi)^2*sec(theta)^2*sin(theta)*b1 + cos(theta)^3*cos(phi)^2*b2",
    ],
);

/// (chan_coor_Kinem_car): the change of coordinates to the chained form.
pub const CAR_COORDINATES: Printed = list(
    "chan_coor_Kinem_car",
    "the chained coordinates x1..x4 of the car (text)",
    &["x", "sec(theta)^3*tan(phi)", "tan(theta)", "y"],
);

/// The inverse of (chan_coor_Kinem_car), printed after it.
pub const CAR_INVERSE: Printed = Printed {
    misprint: Some(
        "phi is printed with a minus sign; inverting x2 = sec^3(theta) tan(phi) \
         gives phi = arctan(x2/(1 + x3^2)^(3/2))",
    ),
    ..list(
        "chan_coor_Kinem_car/inverse",
        "the inverse change: x, y, theta, phi in x1..x4 (text)",
        &["x1", "x4", "arctan(x3)", "-arctan(x2/(1 + x3^2)^(3/2))"],
    )
};

/// (chain_form): the chained form, `x1'..x4'`.
pub const CHAINED_SYSTEM: Printed = list(
    "chain_form",
    "the chained form: x1'..x4'",
    &["b1", "b2", "b1*x2", "b1*x3"],
);

/// (inp_vf_kin_car_with_feedb_new_cor): the chained form's input fields
/// (rows; components `d_x1..d_x4`).
pub const CHAINED_FIELDS: Printed = Printed {
    columns: 4,
    ..list(
        "inp_vf_kin_car_with_feedb_new_cor",
        "the chained form's input fields X1, X2 (rows), components d_x1..d_x4",
        &["1", "0", "x2", "x3", "0", "1", "0", "0"],
    )
};

/// The brackets `X3 = [X1, X2]`, `X4 = [X1, X3]` of the chained form.
pub const CHAINED_BRACKET_FIELDS: Printed = Printed {
    columns: 4,
    ..list(
        "Kin_car/chained_brackets",
        "X3 = [X1, X2] and X4 = [X1, X3] (rows), components d_x1..d_x4",
        &["0", "0", "-1", "0", "0", "0", "0", "1"],
    )
};

/// (comm_lie_alg_kin_car_feed): the non-vanishing brackets of
/// `\bar g_4`, as `left, right, value` rows.
pub const CAR_ALGEBRA: Printed = Printed {
    columns: 3,
    ..list(
        "comm_lie_alg_kin_car_feed",
        "the non-vanishing brackets of bar g4: [a1,a2] = a3, [a1,a3] = a4",
        &["a1", "a2", "a3", "a1", "a3", "a4"],
    )
};

/// (sist_vs_Murr_Sas): the Wei–Norman system of `\bar G_4`, `v1'..v4'`.
pub const CAR_WEI_NORMAN: Printed = list(
    "sist_vs_Murr_Sas",
    "Wei-Norman system on bar G4, order a1, a2, a3, a4, inputs b1, b2: v1'..v4'",
    &["b1", "b2", "b2*v1", "b2*v1^2/2"],
);

/// The action of `\bar G_4` on `R^4`, second kind, printed after
/// (sist_vs_Murr_Sas).
pub const CAR_ACTION: Printed = list(
    "Kin_car/action",
    "the action Phi((a, b, c, d), (x1, x2, x3, x4)) of bar G4, second kind",
    &[
        "x1 - a",
        "x2 - b",
        "x3 - a*x2 + a*b + c",
        "x4 - a*x3 + a^2*x2/2 - a^2*b/2 - a*c - d",
    ],
);

/// (group_law_kin_car_feed_2nd_can_cord): the composition law of
/// `\bar G_4`, second kind.
pub const CAR_LAW_SECOND: Printed = list(
    "group_law_kin_car_feed_2nd_can_cord",
    "(a, b, c, d)(ap, bp, cp, dp) in bar G4, second kind",
    &[
        "a + ap",
        "b + bp",
        "c + cp - b*ap",
        "d + dp - c*ap + b*ap^2/2",
    ],
);

/// The general solution of (chain_form), `Phi(-v, x0)`.
pub const CAR_GENERAL_SOLUTION: Printed = list(
    "Kin_car/general_solution",
    "the general solution Phi(-v, (x10, x20, x30, x40)) of the chained form",
    &[
        "x10 + v1",
        "x20 + v2",
        "x30 + v1*x20 + v1*v2 - v3",
        "x40 + v1*x30 + v1^2*x20/2 + v1^2*v2/2 - v1*v3 + v4",
    ],
);

/// (Lie_syst_ideal_red_kin_car_feed): the reduced system on the centre of
/// `\bar G_4`, `d'`.
pub const CAR_SUBGROUP_SYSTEM: Printed = list(
    "Lie_syst_ideal_red_kin_car_feed",
    "the system on H = Z(bar G4) from Theorem 1: d'",
    &["b1/2*(y1*y2/6 - y3) - b2*y1^2/12"],
);

/// Every printed formula, in the order of the paper.
pub const TABLE: &[Printed] = &[
    RB_SYSTEM,
    RB_FIELDS,
    RB_BRACKET_FIELDS,
    RB_ALGEBRA,
    RB_WEI_NORMAN,
    RB_ACTION,
    RB_LAW_SECOND,
    RB_GENERAL_SOLUTION,
    RB_LAW_FIRST,
    RB_ADJOINT,
    RB_RIGHT_TRIVIALIZED,
    RB_QUOTIENT_ACTION,
    RB_QUOTIENT_FIELDS,
    RB_QUOTIENT_SYSTEM,
    RB_SUBGROUP_SYSTEM,
    CAR_SYSTEM,
    CAR_FIELDS,
    CAR_BRACKET_FIELDS,
    CAR_FEEDBACK,
    CAR_COORDINATES,
    CAR_INVERSE,
    CHAINED_SYSTEM,
    CHAINED_FIELDS,
    CHAINED_BRACKET_FIELDS,
    CAR_ALGEBRA,
    CAR_WEI_NORMAN,
    CAR_ACTION,
    CAR_LAW_SECOND,
    CAR_GENERAL_SOLUTION,
    CAR_SUBGROUP_SYSTEM,
];

/// The entry with this label, if the table has it.
pub fn find(label: &str) -> Option<&'static Printed> {
    TABLE.iter().find(|p| p.label == label)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Poly;

    #[test]
    fn labels_are_unique_and_shapes_whole() {
        for (i, p) in TABLE.iter().enumerate() {
            assert!(
                TABLE[i + 1..].iter().all(|q| q.label != p.label),
                "{} twice",
                p.label
            );
            assert_eq!(p.formulas.len() % p.columns, 0, "{}", p.label);
        }
    }

    #[test]
    fn polynomial_entries_parse() {
        for p in TABLE.iter().filter(|p| !p.what.ends_with("(text)")) {
            for f in p.formulas {
                assert!(Poly::parse(f).is_ok(), "{}: {f}", p.label);
            }
        }
    }
}
