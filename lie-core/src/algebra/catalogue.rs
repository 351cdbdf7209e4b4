//! The catalogue of named Lie algebras.
//!
//! | name | basis and non-zero brackets | what it is |
//! |---|---|---|
//! | `heisenberg` | `[a1,a2] = a3` | `h(3)`, the algebra of the Brockett integrator |
//! | `rigid-body` | `[a1,a2] = a3, [a1,a3] = a4, [a2,a3] = a4` | `g_4` of the planar rigid body with two oscillators, (comm_lie_alg_rb_two_osc) |
//! | `kinematic-car` | `[a1,a2] = a3, [a1,a3] = a4` | `\bar g_4` of the kinematic car in chained form, (comm_lie_alg_kin_car_feed) |
//! | `chained:N` | `[a1,a2] = a3, [a1,ak] = a(k+1)` (`3 <= k < N`) | the chained form in `R^N`, `N >= 3`; nilpotent of step `N - 1` |
//! | `free-nilpotent:G,S` | Lyndon basis, see [`crate::free_nilpotent`] | free nilpotent, `G` generators, step `S` |
//! | `se2` | `[a1,a2] = a3, [a1,a3] = -a2` | `se(2)`: `a1` the rotation, `a2, a3` the translations |
//! | `so3` | `[a1,a2] = a3, [a2,a3] = a1, [a3,a1] = a2` | `so(3)`, infinitesimal rotations about the axes |
//! | `sl2` | `[a1,a2] = a1, [a1,a3] = 2*a2, [a2,a3] = a3` | `sl(2,R)` in the basis of the Riccati fields `d_x, x d_x, x^2 d_x` |
//! | `aff1` | `[a1,a2] = a1` | the affine algebra of the line: `a1` translation, `a2` dilation |
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//!
//! let g = catalogue::by_name("chained:6").unwrap();
//! assert_eq!((g.dim(), g.step()), (6, Some(5)));
//! assert!(catalogue::by_name("chained:2").is_err());
//! ```

use crate::Error;
use crate::LieAlgebra;
use crate::free_nilpotent::free_nilpotent;

/// The fixed built-in names (the parametrised ones are `chained:N` and
/// `free-nilpotent:G,S`).
pub const FIXED_NAMES: [&str; 7] = [
    "heisenberg",
    "rigid-body",
    "kinematic-car",
    "se2",
    "so3",
    "sl2",
    "aff1",
];

/// All built-in names, for messages.
pub fn known_names() -> String {
    let mut v: Vec<&str> = FIXED_NAMES.to_vec();
    v.extend(["chained:N", "free-nilpotent:G,S"]);
    v.join(", ")
}

fn build(name: &str, basis: &[&str], brackets: &[(&str, &str, &str)]) -> LieAlgebra {
    let mut b = LieAlgebra::builder(name, basis);
    for (l, r, v) in brackets {
        b = b.bracket(l, r, v);
    }
    b.build()
        .expect("catalogue algebras are valid (checked by the tests)")
}

/// `h(3)`: `[a1,a2] = a3`.
pub fn heisenberg() -> LieAlgebra {
    build("heisenberg", &["a1", "a2", "a3"], &[("a1", "a2", "a3")])
}

/// `g_4` of the planar rigid body with two oscillators,
/// (comm_lie_alg_rb_two_osc).
pub fn rigid_body() -> LieAlgebra {
    build(
        "rigid-body",
        &["a1", "a2", "a3", "a4"],
        &[("a1", "a2", "a3"), ("a1", "a3", "a4"), ("a2", "a3", "a4")],
    )
}

/// `\bar g_4` of the kinematic car after feedback,
/// (comm_lie_alg_kin_car_feed); equal to `chained:4`.
pub fn kinematic_car() -> LieAlgebra {
    chained(4).expect("N = 4 is valid").renamed("kinematic-car")
}

/// The algebra of the chained form in `R^N`: `[a1,a2] = a3`,
/// `[a1,ak] = a(k+1)` for `3 <= k < N`.
///
/// # Errors
///
/// [`Error::CatalogueParameter`] if `n < 3` or `n > 400`.
pub fn chained(n: usize) -> Result<LieAlgebra, Error> {
    let name = format!("chained:{n}");
    if n < 3 {
        return Err(Error::CatalogueParameter {
            name,
            detail: format!("the chained form needs N >= 3 (got N = {n})"),
        });
    }
    if n > crate::free_nilpotent::MAX_DIMENSION {
        return Err(Error::CatalogueParameter {
            name,
            detail: format!(
                "N is at most {} (got N = {n})",
                crate::free_nilpotent::MAX_DIMENSION
            ),
        });
    }
    let names: Vec<String> = (1..=n).map(|i| format!("a{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut b = LieAlgebra::builder(&name, &refs);
    for k in 2..n {
        b = b.bracket("a1", &names[k - 1], &names[k]);
    }
    b.build()
}

/// `se(2)`: `[a1,a2] = a3`, `[a1,a3] = -a2`.
pub fn se2() -> LieAlgebra {
    build(
        "se2",
        &["a1", "a2", "a3"],
        &[("a1", "a2", "a3"), ("a1", "a3", "-a2")],
    )
}

/// `so(3)`: `[a1,a2] = a3`, `[a2,a3] = a1`, `[a3,a1] = a2`.
pub fn so3() -> LieAlgebra {
    build(
        "so3",
        &["a1", "a2", "a3"],
        &[("a1", "a2", "a3"), ("a2", "a3", "a1"), ("a3", "a1", "a2")],
    )
}

/// `sl(2,R)`: `[a1,a2] = a1`, `[a1,a3] = 2 a2`, `[a2,a3] = a3`.
pub fn sl2() -> LieAlgebra {
    build(
        "sl2",
        &["a1", "a2", "a3"],
        &[("a1", "a2", "a1"), ("a1", "a3", "2*a2"), ("a2", "a3", "a3")],
    )
}

/// `aff(1)`: `[a1,a2] = a1`.
pub fn aff1() -> LieAlgebra {
    build("aff1", &["a1", "a2"], &[("a1", "a2", "a1")])
}

fn parse_params(name: &str, text: &str, count: usize) -> Result<Vec<usize>, Error> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != count {
        return Err(Error::CatalogueParameter {
            name: name.to_string(),
            detail: format!("expected {count} comma-separated integer parameter(s)"),
        });
    }
    parts
        .iter()
        .map(|p| {
            p.parse::<usize>().map_err(|_| Error::CatalogueParameter {
                name: name.to_string(),
                detail: format!("'{p}' is not a non-negative integer"),
            })
        })
        .collect()
}

/// The algebra with a built-in name (see the module docs).
///
/// # Errors
///
/// [`Error::UnknownAlgebra`] for an unknown name,
/// [`Error::CatalogueParameter`] for bad parameters (`chained:2`,
/// `free-nilpotent:0,3`, ...).
pub fn by_name(name: &str) -> Result<LieAlgebra, Error> {
    match name {
        "heisenberg" => return Ok(heisenberg()),
        "rigid-body" => return Ok(rigid_body()),
        "kinematic-car" => return Ok(kinematic_car()),
        "se2" => return Ok(se2()),
        "so3" => return Ok(so3()),
        "sl2" => return Ok(sl2()),
        "aff1" => return Ok(aff1()),
        _ => {}
    }
    if let Some(rest) = name.strip_prefix("chained:") {
        let p = parse_params(name, rest, 1)?;
        return chained(p[0]);
    }
    if let Some(rest) = name.strip_prefix("free-nilpotent:") {
        let p = parse_params(name, rest, 2)?;
        return Ok(free_nilpotent(p[0], p[1])?.algebra);
    }
    Err(Error::UnknownAlgebra {
        name: name.to_string(),
        known: known_names(),
    })
}

/// Whether `name` is (syntactically) a built-in name, parametrised or not.
pub fn is_builtin_name(name: &str) -> bool {
    FIXED_NAMES.contains(&name)
        || name.starts_with("chained:")
        || name.starts_with("free-nilpotent:")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fixed_name_builds() {
        for n in FIXED_NAMES {
            let g = by_name(n).unwrap();
            assert_eq!(g.name(), n);
        }
    }

    #[test]
    fn bad_names_and_parameters() {
        let parameter = |name: &str, what: &str| {
            let e = by_name(name).unwrap_err();
            assert!(
                matches!(&e, Error::CatalogueParameter { name: n, detail } if n == name && detail.contains(what)),
                "{e}"
            );
        };
        parameter("chained:2", "N >= 3");
        parameter("chained:x", "'x'");
        parameter("free-nilpotent:0,3", "generator");
        parameter("free-nilpotent:2", "2 comma-separated");
        let e = by_name("su2").unwrap_err();
        assert!(
            matches!(&e, Error::UnknownAlgebra { known, .. } if known.contains("heisenberg")),
            "{e}"
        );
        assert!(by_name("chained:100000").is_err());
    }

    #[test]
    fn kinematic_car_is_chained_four() {
        assert_eq!(kinematic_car(), chained(4).unwrap());
        assert_eq!(chained(3).unwrap(), heisenberg());
    }
}
