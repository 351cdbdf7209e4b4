//! The fuzzing harness shared by the workspace's structured fuzzers.

use std::cell::Cell;
use std::time::Instant;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};

/// The environment variable that sets the number of cases of every fuzzer.
pub const FUZZ_CASES_VAR: &str = "LIE_FUZZ_CASES";

/// The number of cases a fuzzer runs: `value` (the text of
/// [`FUZZ_CASES_VAR`], if set) as a positive integer, `_` separators
/// allowed, else `default`.
///
/// # Errors
///
/// A message naming the variable when `value` is set but is not a
/// positive integer (a typo must not silently run the default).
///
/// # Examples
///
/// ```
/// use lie_core::testing::fuzz_cases_from;
///
/// assert_eq!(fuzz_cases_from(None, 2000), Ok(2000));
/// assert_eq!(fuzz_cases_from(Some("100_000"), 2000), Ok(100_000));
/// assert!(fuzz_cases_from(Some("100k"), 2000).unwrap_err().contains("LIE_FUZZ_CASES"));
/// assert!(fuzz_cases_from(Some("0"), 2000).is_err());
/// ```
pub fn fuzz_cases_from(value: Option<&str>, default: u32) -> Result<u32, String> {
    let Some(text) = value else {
        return Ok(default);
    };
    match text.trim().replace('_', "").parse::<u32>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "{FUZZ_CASES_VAR}={text:?} is not a positive number of cases (at most {})",
            u32::MAX
        )),
    }
}

/// Runs the fuzzer `name`: `test` on values of `strategy`, as many cases as
/// [`FUZZ_CASES_VAR`] says (else `default_cases`), replaying first the
/// failures persisted in the `.regressions` file beside `source_file`
/// (pass `file!()`) and persisting new ones there. It counts the cases
/// that really ran and fails unless they are at least the number asked
/// for, then prints `fuzz NAME: N cases in T` to standard error (shown
/// with `--nocapture`).
///
/// # Panics
///
/// On a failing case (with proptest's minimal failing input), on a bad
/// [`FUZZ_CASES_VAR`], and when fewer cases ran than asked for.
///
/// # Examples
///
/// ```
/// use lie_core::testing::fuzz;
/// use lie_core::parse_poly;
/// use proptest::prelude::*;
///
/// fuzz(file!(), "doc example", 16, "[a-z0-9+*^()]{0,8}", |text: String| {
///     let _ = parse_poly(&text, None);
///     Ok(())
/// });
/// ```
pub fn fuzz<S: Strategy>(
    source_file: &'static str,
    name: &str,
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let var = std::env::var(FUZZ_CASES_VAR).ok();
    let cases = fuzz_cases_from(var.as_deref(), default_cases).unwrap_or_else(|e| panic!("{e}"));
    let config = Config {
        cases,
        source_file: Some(source_file),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    };
    let ran = Cell::new(0u64);
    let t0 = Instant::now();
    let result = TestRunner::new(config).run(&strategy, |value| {
        ran.set(ran.get() + 1);
        test(value)
    });
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
    let ran = ran.get();
    assert!(
        ran >= u64::from(cases),
        "fuzz {name}: only {ran} cases ran of the {cases} asked for"
    );
    eprintln!("fuzz {name}: {ran} cases in {:.2?}", t0.elapsed());
}
