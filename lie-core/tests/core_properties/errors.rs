//! Error paths.

use super::*;

#[test]
fn jacobi_violation_names_the_triple() {
    // Only the triple (b, c, d) fails: [b,[c,d]] + [c,[d,b]] + [d,[b,c]]
    // = [b,b] + [c,d] + [d,d] = b.
    let e = LieAlgebra::builder("bad", &["a", "b", "c", "d"])
        .bracket("b", "c", "d")
        .bracket("c", "d", "b")
        .bracket("d", "b", "d")
        .build()
        .expect_err("Jacobi fails");
    match &e {
        Error::Jacobi { a, b, c, value } => {
            assert_eq!((a.as_str(), b.as_str(), c.as_str()), ("b", "c", "d"), "{e}");
            assert_eq!(value, "b", "{e}");
        }
        other => panic!("expected a Jacobi error, got {other}"),
    }
    assert!(e.to_string().contains("(b, c, d)"), "{e}");
}

#[test]
fn inconsistent_duplicate_brackets() {
    let e = LieAlgebra::builder("bad", &["a", "b", "c"])
        .bracket("a", "b", "c")
        .bracket("b", "a", "c")
        .build()
        .expect_err("[b,a] must be -c");
    assert!(matches!(e, Error::InconsistentBracket { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("[a,b] = c") && text.contains("[b,a] = c"),
        "{text}"
    );
    // A consistent duplicate is fine.
    assert!(
        LieAlgebra::builder("ok", &["a", "b", "c"])
            .bracket("a", "b", "c")
            .bracket("b", "a", "-c")
            .build()
            .is_ok()
    );
}

#[test]
fn unknown_basis_names() {
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "q", "b")
        .build()
        .expect_err("q is not in the basis");
    assert!(
        matches!(&e, Error::UnknownBasisName { name, .. } if name == "q"),
        "{e}"
    );
    // In a value, the parser names the column of the unknown name.
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "b", "a + q")
        .build()
        .expect_err("q is not in the basis");
    match &e {
        Error::Parse { context, source } => {
            assert_eq!(source.column, 5, "{e}");
            assert!(context.contains("[a,b]"), "{e}");
        }
        other => panic!("expected a parse error, got {other}"),
    }
    let g = catalogue::heisenberg();
    assert!(matches!(
        g.index_of("a9"),
        Err(Error::UnknownBasisName { .. })
    ));
    assert!(g.span_of_names(&["a1", "b"]).is_err());
    assert!(g.parse_element("a1 + b").is_err());
    assert_eq!(
        g.parse_element("2*a1 - a3/2").expect("valid"),
        vec![q(2), q(0), Rational::new(-1, 2)]
    );
}

#[test]
fn duplicate_and_invalid_basis_names() {
    let e = LieAlgebra::builder("bad", &["a", "b", "a"])
        .build()
        .expect_err("duplicate");
    assert_eq!(
        e,
        Error::DuplicateBasisName {
            name: "a".into(),
            first: 1,
            second: 3
        }
    );
    let e = LieAlgebra::builder("bad", &["a", "b-c"])
        .build()
        .expect_err("not a name");
    assert!(
        matches!(&e, Error::InvalidBasisName { name } if name == "b-c"),
        "{e}"
    );
}

#[test]
fn malformed_bracket_values_report_the_column() {
    for (value, column) in [("a +", 4), ("a + * b", 5), ("(a", 3), ("a $", 3), ("2a", 2)] {
        let e = LieAlgebra::builder("bad", &["a", "b"])
            .bracket("a", "b", value)
            .build()
            .expect_err("malformed");
        match &e {
            Error::Parse { source, .. } => assert_eq!(source.column, column, "'{value}': {e}"),
            other => panic!("'{value}': expected a parse error, got {other}"),
        }
        assert!(e.to_string().contains(&format!("column {column}")), "{e}");
    }
    let e = LieAlgebra::builder("bad", &["a", "b"])
        .bracket("a", "b", "a*b")
        .build()
        .expect_err("not linear");
    assert!(
        matches!(&e, Error::NotLinear { term, .. } if term == "a*b"),
        "{e}"
    );
}

#[test]
fn empty_basis() {
    assert_eq!(
        LieAlgebra::builder("e", &[]).build(),
        Err(Error::EmptyBasis)
    );
    assert_eq!(
        LieAlgebra::from_brackets("e", &[], &[]),
        Err(Error::EmptyBasis)
    );
    assert_eq!(
        LieAlgebra::from_structure_constants("e", &[], &[]),
        Err(Error::EmptyBasis)
    );
}

#[test]
fn bad_catalogue_parameters() {
    let e = catalogue::by_name("chained:2").expect_err("N >= 3");
    assert!(
        matches!(&e, Error::CatalogueParameter { name, .. } if name == "chained:2"),
        "{e}"
    );
    assert!(e.to_string().contains("N >= 3"), "{e}");
    let e = catalogue::by_name("free-nilpotent:0,3").expect_err("G >= 1");
    assert!(
        matches!(&e, Error::CatalogueParameter { name, .. } if name == "free-nilpotent:0,3"),
        "{e}"
    );
    assert!(e.to_string().contains("generator"), "{e}");
    assert!(matches!(
        catalogue::by_name("free-nilpotent:2,0"),
        Err(Error::CatalogueParameter { .. })
    ));
    let e = catalogue::by_name("so4").expect_err("unknown");
    assert!(
        matches!(&e, Error::UnknownAlgebra { name, .. } if name == "so4"),
        "{e}"
    );
}

#[test]
fn not_ideal_and_not_subalgebra_name_the_bracket() {
    let g4 = catalogue::rigid_body();
    let a1 = g4.span_of_names(&["a1"]).expect("valid");
    let e = g4.quotient(&a1).expect_err("<a1> is not an ideal");
    assert!(matches!(e, Error::NotIdeal { .. }), "{e}");
    let a12 = g4.span_of_names(&["a1", "a2"]).expect("valid");
    let e = g4.check_subalgebra(&a12).expect_err("[a1,a2] = a3");
    assert!(
        matches!(&e, Error::NotSubalgebra { value, .. } if value == "a3"),
        "{e}"
    );
    let e = g4
        .try_bracket(&[q(1)], &[q(1), q(2), q(3), q(4)])
        .expect_err("wrong length");
    assert_eq!(
        e,
        Error::Dimension {
            what: "a vector".into(),
            expected: 4,
            got: 1
        }
    );
}

#[test]
fn missing_spec_file() {
    let path = std::path::Path::new("/nonexistent-lie-tests-dir/spec.toml");
    let e = Spec::from_file(path).expect_err("no such file");
    assert!(
        matches!(&e, Error::Io { file, .. } if file == "/nonexistent-lie-tests-dir/spec.toml"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("/nonexistent-lie-tests-dir/spec.toml"),
        "{e}"
    );
}

#[test]
fn spec_errors_report_their_line() {
    // The same bad entry after 0..6 comment lines: the reported line moves
    // with it.
    for pad in 0..6 {
        let comments = "# a comment\n".repeat(pad);
        let text = format!(
            "basis = [\"a\", \"b\"]\n{comments}[brackets]\n\"[a,b]\" = \"a\"\n\"[a,c]\" = \"b\"\n"
        );
        let want_line = pad + 4;
        let e = Spec::parse(&text, "f.toml").expect_err("c is not in the basis");
        match &e {
            Error::Spec {
                file, line, column, ..
            } => {
                assert_eq!(
                    (file.as_str(), *line, *column),
                    ("f.toml", want_line, 1),
                    "{e}"
                );
            }
            other => panic!("expected a spec error, got {other}"),
        }
        assert!(
            e.to_string().starts_with(&format!("f.toml:{want_line}:1:")),
            "{e}"
        );
        // An expression error inside a value: the line and the column of the
        // offending character in the file.
        let text = format!("basis = [\"a\", \"b\"]\n{comments}[brackets]\n\"[a,b]\" = \"a + $\"\n");
        let bad_line = text.lines().nth(pad + 2).expect("the bracket line");
        let want_col = bad_line.find('$').expect("has $") + 1;
        let e = Spec::parse(&text, "f.toml").expect_err("'$'");
        match &e {
            Error::Spec { line, column, .. } => {
                assert_eq!((*line, *column), (pad + 3, want_col), "{e}")
            }
            other => panic!("expected a spec error, got {other}"),
        }
    }
    // And from a real file, whose name is in the message.
    let path = std::env::temp_dir().join(format!("lie-tests-bad-spec-{}.toml", std::process::id()));
    std::fs::write(&path, "name = \"bad\"\nbasis = [\"x\", \"y\", \"z\"]\n[brackets]\n\"[x,y]\" = \"z\"\n\"[y,z]\" = \"x\"\n\"[z,x]\" = \"z\"\n")
        .expect("temp dir is writable");
    let e = Spec::from_file(&path).expect_err("Jacobi fails");
    std::fs::remove_file(&path).ok();
    let text = e.to_string();
    assert!(text.starts_with(&path.display().to_string()), "{text}");
    assert!(
        text.contains("Jacobi") && text.contains("(x, y, z)"),
        "{text}"
    );
    assert!(matches!(e, Error::Spec { line: 3, .. }), "{text}");
}
