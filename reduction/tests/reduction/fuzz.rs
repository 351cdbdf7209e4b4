//! Structured fuzzing of the controls document: random JSON documents
//! (valid-but-extreme values, wrong types, missing and unknown fields) must
//! give `Ok` or a [`ControlsError`](lie_reduction::ControlsError), never a
//! panic; accepted controls have finite values and a finite total duration;
//! read from text or from a parsed value, a document gives the same answer,
//! and text that is not JSON is that error first.
//! `LIE_FUZZ_CASES` raises the number of cases (default 2000).

use lie_core::testing::fuzz;
use lie_reduction::Controls;
use proptest::prelude::*;
use serde_json::{Value, json};

fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![0.0, -1.0, 1e-300, 1e300, 1e308, -1e308, 5e-324, 0.5])
            .prop_map(|x| json!(x)),
        (-1e3f64..1e3).prop_map(|x| json!(x)),
        Just(json!(u64::MAX)),
        Just(json!("1")),
        Just(Value::Null),
    ]
}

fn input() -> impl Strategy<Value = Value> {
    prop_oneof![
        number(),
        prop::collection::vec(number(), 0..6).prop_map(|c| json!({"poly": c})),
        (
            number(),
            prop::collection::vec(prop::collection::vec(number(), 0..4), 0..3)
        )
            .prop_map(|(c0, t)| json!({"fourier": {"c0": c0, "terms": t}})),
        Just(json!({"poly": 1})),
        Just(json!({"other": []})),
        Just(json!([1, 2])),
    ]
}

fn segment() -> impl Strategy<Value = Value> {
    prop_oneof![
        4 => (number(), prop::collection::vec(input(), 0..4)).prop_map(|(d, u)| json!({"duration": d, "u": u})),
        1 => prop::collection::vec(input(), 0..3).prop_map(|u| json!({"u": u})),
        1 => number().prop_map(|d| json!({"duration": d})),
        1 => Just(json!([])),
    ]
}

fn document() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => (prop::collection::vec(segment(), 0..6), prop::sample::select(vec![None, Some("chained"), Some("physical"), Some("other")]))
            .prop_map(|(s, k)| match k {
                Some(k) => json!({"segments": s, "inputs": k}),
                None => json!({"segments": s}),
            }),
        1 => Just(json!({"segments": 3})),
        1 => Just(json!([])),
        1 => number(),
    ]
}

#[test]
fn controls_documents_parse_or_fail_cleanly() {
    fuzz(
        file!(),
        "controls document",
        2000,
        (document(), 0usize..200),
        |(doc, cut)| {
            let text = doc.to_string();
            let read = Controls::from_json(&text);
            match &read {
                Ok(c) => {
                    prop_assert!(c.total_time().is_finite());
                    prop_assert!(c.eval(0.5 * c.total_time()).iter().all(|v| v.is_finite()));
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            // Read as it is parsed or parsed whole: the same answer.
            // (Against the value as the text parses: serde_json reads floats
            // to within an ulp.)
            prop_assert_eq!(
                format!("{read:?}"),
                format!(
                    "{:?}",
                    Controls::from_value(&serde_json::from_str::<Value>(&text).unwrap())
                )
            );
            // Truncated text: malformed JSON is that error first, whatever
            // else is wrong; still JSON, the same answer as parsed whole.
            let cut = cut.min(text.len());
            if text.is_char_boundary(cut) {
                let short = Controls::from_json(&text[..cut]);
                match serde_json::from_str::<Value>(&text[..cut]) {
                    Ok(v) => prop_assert_eq!(
                        format!("{short:?}"),
                        format!("{:?}", Controls::from_value(&v))
                    ),
                    Err(_) => prop_assert!(
                        matches!(&short, Err(e) if e.to_string().contains("not valid JSON")),
                        "{}: {:?}",
                        &text[..cut],
                        short
                    ),
                }
            }
            Ok(())
        },
    );
}
