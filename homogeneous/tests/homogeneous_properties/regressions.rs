//! Regression tests for bugs found while writing these tests (fixed).

use super::*;

/// Regression: a state with a repeated coordinate name used to be accepted
/// (`VectorField::parse(&["x", "x"], &["1", "x"])` printed as
/// `d_x + x*d_x`, and `apply` differentiated along `x` twice). It is now
/// rejected with an error naming the repeated coordinate.
#[test]
fn repeated_state_names_are_rejected() {
    let r = VectorField::parse(&["x", "x"], &["1", "x"]);
    assert!(
        r.is_err(),
        "accepted a state with a repeated name: {:?}",
        r.map(|f| f.to_string())
    );
}

/// Regression: the `FlowNotPolynomial` error of `action_from_fields` in
/// coordinates of the first kind used to print Rust debug output
/// ("the flow of [Poly(g1*x)] ...") because the flowed field
/// `sum_i g_i X_i` contains the group coordinates; it now names the field.
#[test]
fn flow_error_in_the_first_kind_names_a_field() {
    let f = VectorField::parse(&["x"], &["x"]).unwrap();
    let c = lie_closure(std::slice::from_ref(&f), 4).unwrap();
    let e = action_from_fields(&c.fields, &c.algebra, Coordinates::First).unwrap_err();
    let msg = e.to_string();
    assert!(!msg.contains("Poly("), "{msg}");
    assert!(msg.contains("d_x"), "{msg}");
}
