//! Structured fuzzing of the expression syntax and of spec files: token
//! soups (valid-but-extreme and malformed) must parse to `Ok` or a typed
//! error, never panic. `LIE_FUZZ_CASES` raises the number of cases (default
//! 2000 per property; a long run sets e.g. 100000).

use lie_core::{Spec, parse_poly};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

fn config() -> Config {
    let cases = std::env::var("LIE_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    }
}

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

proptest! {
    #![proptest_config(config())]

    #[test]
    fn expressions_parse_or_fail_cleanly(text in soup()) {
        match parse_poly(&text, None) {
            Ok(p) => prop_assert!(p.to_string().len() < 1 << 20),
            Err(e) => prop_assert!(e.column <= text.chars().count() + 1, "{e}"),
        }
    }

    #[test]
    fn spec_files_parse_or_fail_cleanly(
        basis in prop::collection::vec(prop::sample::select(vec!["a1", "a2", "a3", "x", "1a", "a1"]), 0..5),
        left in 0usize..6,
        right in 0usize..6,
        value in soup(),
        extra in prop::sample::select(vec!["", "[system]\nstate = [\"x\"]\nfields = [[\"x\"]]\n", "[brackets\n", "name = 3\n", "[system]\nfields = 1\n"]),
    ) {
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
    }
}
