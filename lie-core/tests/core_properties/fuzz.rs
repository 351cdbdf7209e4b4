//! Structured fuzzing of the expression syntax and of spec files: token
//! soups (valid-but-extreme and malformed) must parse to `Ok` or a typed
//! error, never panic. `LIE_FUZZ_CASES` raises the number of cases (default
//! 2000 per property; a long run sets e.g. 100000).

use lie_core::testing::fuzz;
use lie_core::{Spec, parse_poly};
use proptest::prelude::*;

fn token() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "(",
        ")",
        "+",
        "-",
        "*",
        "/",
        "^",
        "x",
        "y",
        "a1",
        "0",
        "1",
        "2",
        "3",
        "7/3",
        "1/0",
        "exp(",
        "sin(",
        "cos(",
        "-x",
        " ",
        "^0",
        "^1",
        "^2",
        "^3",
        "99999999999999999999",
        "@",
        "é",
        ",",
        "x)",
        ")(",
    ])
}

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(token(), 0..40).prop_map(|t| t.concat())
}

#[test]
fn expressions_parse_or_fail_cleanly() {
    fuzz(file!(), "expression syntax", 2000, soup(), |text| {
        match parse_poly(&text, None) {
            Ok(p) => prop_assert!(p.to_string().len() < 1 << 20),
            Err(e) => prop_assert!(e.column <= text.chars().count() + 1, "{e}"),
        }
        Ok(())
    });
}

#[test]
fn spec_files_parse_or_fail_cleanly() {
    let parts = (
        prop::collection::vec(
            prop::sample::select(vec!["a1", "a2", "a3", "x", "1a", "a1"]),
            0..5,
        ),
        0usize..6,
        0usize..6,
        soup(),
        prop::sample::select(vec![
            "",
            "[system]\nstate = [\"x\"]\nfields = [[\"x\"]]\n",
            "[brackets\n",
            "name = 3\n",
            "[system]\nfields = 1\n",
        ]),
    );
    fuzz(
        file!(),
        "TOML spec",
        2000,
        parts,
        |(basis, left, right, value, extra)| {
            let names: Vec<String> = basis.iter().map(|b| format!("\"{b}\"")).collect();
            let name = |i: usize| basis.get(i).copied().unwrap_or("zz");
            let text = format!(
                "name = \"fuzz\"\nbasis = [{}]\n[brackets]\n\"[{},{}]\" = \"{}\"\n{extra}",
                names.join(", "),
                name(left),
                name(right),
                value.replace('"', "")
            );
            let _ = Spec::parse(&text, "fuzz.toml");
            Ok(())
        },
    );
}

/// A megabyte of input echoed in an error comes back as a short snippet
/// around the place of the error.
#[test]
fn huge_inputs_give_short_messages() {
    let big = "x".repeat(1 << 20);
    let short = |m: String| {
        assert!(m.len() < 1500, "{} characters: {}", m.len(), &m[..300]);
        m
    };
    let e = short(
        parse_poly(&format!("{big} +* 1"), None)
            .unwrap_err()
            .to_string(),
    );
    assert!(e.contains("'…xxx") && e.ends_with("x +* 1'"), "{e}");
    // A megabyte number literal is refused before it is read (reading it
    // would take quadratic time: a minute).
    let e = short(
        parse_poly(&format!("1 + {} y", "9".repeat(1 << 20)), None)
            .unwrap_err()
            .to_string(),
    );
    assert!(
        e.contains("column 5: numbers have at most 10000 digits"),
        "{e}"
    );
    assert!(parse_poly(&"9".repeat(10_000), None).is_ok());
    let e = short(
        "9".repeat(1 << 20)
            .parse::<lie_core::Rational>()
            .unwrap_err()
            .to_string(),
    );
    assert!(e.contains("at most 10000 digits"), "{e}");
    assert!(
        format!("-{}/7", "9".repeat(10_000))
            .parse::<lie_core::Rational>()
            .is_ok()
    );
    let spec = format!(
        "name = \"big\"\nbasis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a + {big} *+ b\"\n"
    );
    let e = short(Spec::parse(&spec, "big.toml").unwrap_err().to_string());
    assert!(e.starts_with("big.toml:4:"), "{e}");
    let e = short(
        Spec::parse(&format!("{big} = 1\n"), "big.toml")
            .unwrap_err()
            .to_string(),
    );
    assert!(e.contains("big.toml:1:1"), "{e}");
    short(lie_core::resolve_algebra(&big).unwrap_err().to_string());
    let bad_name = format!("1{big}");
    short(
        lie_core::LieAlgebra::builder("big", &[bad_name.as_str()])
            .build()
            .unwrap_err()
            .to_string(),
    );
}
