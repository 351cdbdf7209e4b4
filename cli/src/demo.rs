//! `lie demo`: the main job, the paper's two examples end to end.
//!
//! Each stage the workspace implements is run on the planar rigid body with
//! two oscillators and on the kinematic car, and each result is checked
//! against what the paper states; a failed check is an error (non-zero
//! exit status).

use lie_core::{Analysis, LieAlgebra, catalogue};

use crate::{CliError, say};

/// Arguments of `lie demo`.
#[derive(clap::Args, Debug)]
pub struct Args {}

fn check(ok: bool, what: &str) -> Result<(), CliError> {
    if ok {
        say!("  check: {what} ... ok");
        Ok(())
    } else {
        Err(CliError::Check(what.to_string()))
    }
}

fn example(title: &str, g: &LieAlgebra, label: &str) -> Result<(), CliError> {
    say!("== {title} ==");
    say!("Lie algebra ({label}):");
    crate::emit(&Analysis::of(g).to_string())?;
    let z = g.center();
    check(
        z.dim() == 1 && g.format_element(&z.basis()[0]) == "a4",
        "the centre is <a4>",
    )?;
    check(g.step() == Some(3), "nilpotent of step 3")?;
    let q = g.quotient(&z)?;
    say!("quotient by the centre:");
    for (i, j, v) in q.nonzero_brackets() {
        say!(
            "    [{},{}] = {}",
            q.basis()[i],
            q.basis()[j],
            q.format_element(&v)
        );
    }
    check(
        q == catalogue::heisenberg(),
        "g / z is the Heisenberg algebra h(3) ([a1,a2] = a3)",
    )?;
    say!();
    Ok(())
}

/// Runs the demo.
pub fn run(_args: &Args) -> Result<(), CliError> {
    example(
        "Planar rigid body with two oscillators (Section 4.1)",
        &catalogue::rigid_body(),
        "comm_lie_alg_rb_two_osc",
    )?;
    example(
        "Front-wheel driven kinematic car, chained form (Section 4.2)",
        &catalogue::kinematic_car(),
        "comm_lie_alg_kin_car_feed",
    )?;
    // Both are central extensions of h(3) by R. The paper notes that the
    // extensions are not equivalent: with g/z identified with h(3) by the
    // basis, the cocycles [.,.] -> coefficient of a4 differ by
    // (a2, a3) -> 1, which is not a coboundary (coboundaries of h(3) only
    // see [a1, a2] = a3). As Lie algebras they are isomorphic, by
    // b2 = a2 - a1, and the library finds it exactly.
    let (g4, car) = (catalogue::rigid_body(), catalogue::kinematic_car());
    let q = |n: i64| lie_core::Rational::from(n);
    let new_basis = vec![
        vec![q(1), q(0), q(0), q(0)],
        vec![q(-1), q(1), q(0), q(0)],
        vec![q(0), q(0), q(1), q(0)],
        vec![q(0), q(0), q(0), q(1)],
    ];
    say!("== The two extensions of h(3) ==");
    let changed = g4.change_basis(&new_basis, &["a1", "a2", "a3", "a4"])?;
    check(
        changed == car,
        "g4 in the basis a1, a2 - a1, a3, a4 has the car's brackets (isomorphic algebras)",
    )?;
    // The extension cocycles of a central extension by <a4>: the a4-part of
    // [a_i, a_j] for i < j <= 3; a coboundary is f([a_i, a_j]) for a linear
    // f on h(3), i.e. supported on the pair (a1, a2) only.
    let cocycle = |g: &LieAlgebra| {
        [(0, 1), (0, 2), (1, 2)]
            .map(|(i, j)| g.structure_constant(i, j, 3))
            .to_vec()
    };
    let difference: Vec<_> = cocycle(&g4)
        .iter()
        .zip(cocycle(&car))
        .map(|(a, b)| a - &b)
        .collect();
    let coboundaries = lie_core::Subspace::span(3, &[vec![q(1), q(0), q(0)]]);
    check(
        !coboundaries.contains(&difference),
        "as central extensions of h(3) by R they are not equivalent (cocycles differ by a non-coboundary)",
    )?;
    Ok(())
}
