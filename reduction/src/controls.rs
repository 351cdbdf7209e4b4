//! Controls: piecewise constant, piecewise polynomial and Fourier inputs.
//!
//! Controls `b(t)` are given on consecutive segments: segment `j` lasts
//! `duration_j > 0` and on it input `k` is a function of the local time
//! `s in [0, duration_j]`: a polynomial `c_0 + c_1 s + ...` (a constant is
//! the degree-0 case) or a Fourier series `c_0 + sum_k a_k sin(omega_k s) +
//! b_k cos(omega_k s)`. [`Controls`] is validated on construction (at least
//! one segment, positive finite durations, the same number of inputs on
//! every segment, finite values) and read-only after; every error
//! ([`ControlsError`]) names the segment and the input. Piecewise-polynomial
//! controls are what the exact propagator integrates
//! ([`Propagator::integrate`](crate::Propagator::integrate)).
//!
//! The controls document (JSON):
//!
//! ```json
//! {"inputs": "chained",
//!  "segments": [{"duration": 0.5, "u": [1.0, -0.3]},
//!               {"duration": 1.0, "u": [{"poly": [0.0, 1.0, -0.5]},
//!                                       {"fourier": {"c0": 0.1, "terms": [[6.28, 0.5, 0.0]]}}]}]}
//! ```
//!
//! Each entry of `u` is a number (constant on the segment), `{"poly":
//! [c0, c1, ...]}` (`c0 + c1 s + ...`) or `{"fourier": {"c0": c, "terms":
//! [[omega, a, b], ...]}}` (`c + sum a sin(omega s) + b cos(omega s)`), in
//! the local time `s` of the segment. `"inputs"` (optional) says whether the
//! values are the chained-form inputs or the physical ones (the car).
//!
//! Limits, checked before the work: at most [`Controls::MAX_SEGMENTS`]
//! segments, a document of at most [`Controls::MAX_DOCUMENT_BYTES`] bytes,
//! and a finite total duration.
//!
//! # Examples
//!
//! ```
//! use lie_reduction::Controls;
//!
//! let c = Controls::from_json(r#"{"segments": [{"duration": 2, "u": [1, {"poly": [0, 1]}]}]}"#).unwrap();
//! assert_eq!(c.eval(1.5), vec![1.0, 1.5]);
//! let e = Controls::from_json(r#"{"segments": [{"duration": -1, "u": [1, 2]}]}"#).unwrap_err();
//! assert!(e.to_string().contains("segment 1"));
//! let u = Controls::constant(&[(0.5, vec![1.0, -0.3]), (1.0, vec![0.0, 2.0])]).unwrap();
//! assert_eq!(u.total_time(), 1.5);
//! assert_eq!(u.eval(0.75), vec![0.0, 2.0]);
//! assert!(Controls::constant(&[(0.0, vec![1.0, 0.0])]).is_err());
//! ```

use serde_json::{Value, json};

use crate::UPoly;

/// A controls document or value that is not valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("controls{}: {detail}", location(*segment, *input))]
pub struct ControlsError {
    /// 1-based segment (0: the document as a whole).
    pub segment: usize,
    /// 1-based input (0: the segment as a whole).
    pub input: usize,
    /// What is wrong.
    pub detail: String,
}

fn location(segment: usize, input: usize) -> String {
    match (segment, input) {
        (0, _) => String::new(),
        (s, 0) => format!(", segment {s}"),
        (s, i) => format!(", segment {s}, input {i}"),
    }
}

fn err(segment: usize, input: usize, detail: impl Into<String>) -> ControlsError {
    ControlsError {
        segment,
        input,
        detail: detail.into(),
    }
}

/// One input on one segment.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// `c0 + c1 s + ...` in the local time `s` (a constant is a polynomial
    /// of degree 0).
    Poly(UPoly),
    /// `c0 + sum_k a_k sin(omega_k s) + b_k cos(omega_k s)`.
    Fourier {
        /// The constant term.
        c0: f64,
        /// `(omega, a, b)` triples.
        terms: Vec<(f64, f64, f64)>,
    },
}

impl Input {
    /// The value at local time `s`.
    pub fn eval(&self, s: f64) -> f64 {
        match self {
            Input::Poly(p) => p.eval(s),
            Input::Fourier { c0, terms } => {
                c0 + terms
                    .iter()
                    .map(|(w, a, b)| a * (w * s).sin() + b * (w * s).cos())
                    .sum::<f64>()
            }
        }
    }

    /// The polynomial coefficients, constant first (`None` for a Fourier
    /// series).
    pub fn poly(&self) -> Option<&[f64]> {
        match self {
            Input::Poly(p) => Some(p.coeffs()),
            Input::Fourier { .. } => None,
        }
    }

    /// The largest `|omega|` (0 for polynomials).
    pub fn max_frequency(&self) -> f64 {
        match self {
            Input::Poly(_) => 0.0,
            Input::Fourier { terms, .. } => terms.iter().fold(0.0, |m, t| m.max(t.0.abs())),
        }
    }

    /// Taylor coefficients of degree `0..=degree` around `s0`, in the
    /// local variable `sigma = s - s0`.
    pub fn taylor(&self, s0: f64, degree: usize) -> Vec<f64> {
        match self {
            Input::Poly(p) => p.shift(s0).c,
            Input::Fourier { c0, terms } => {
                let mut out = vec![0.0; degree + 1];
                out[0] = *c0;
                for &(w, a, b) in terms {
                    let mut scale = 1.0; // w^m / m!
                    for (m, o) in out.iter_mut().enumerate() {
                        if m > 0 {
                            scale *= w / m as f64;
                        }
                        let phase = w * s0 + m as f64 * std::f64::consts::FRAC_PI_2;
                        *o += scale * (a * phase.sin() + b * phase.cos());
                    }
                }
                out
            }
        }
    }

    /// Whether every value is there and finite.
    fn is_finite(&self) -> bool {
        match self {
            Input::Poly(p) => !p.coeffs().is_empty() && p.coeffs().iter().all(|x| x.is_finite()),
            Input::Fourier { c0, terms } => {
                c0.is_finite()
                    && terms
                        .iter()
                        .all(|t| t.0.is_finite() && t.1.is_finite() && t.2.is_finite())
            }
        }
    }

    /// A bound on `|u(s)|` for `s` in `[0, d]`: `sum |c_k| d^k`, or
    /// `|c0| + sum (|a| + |b|)` (infinite when the values, or a phase
    /// `omega d`, could overflow).
    fn magnitude_bound(&self, d: f64) -> f64 {
        match self {
            Input::Poly(p) => p
                .coeffs()
                .iter()
                .enumerate()
                .map(|(k, c)| c.abs() * d.powi(k as i32))
                .sum(),
            // A phase `omega s` that overflows makes `sin`/`cos` NaN, even
            // with zero amplitudes.
            Input::Fourier { terms, .. } if terms.iter().any(|t| !(t.0 * d).is_finite()) => {
                f64::INFINITY
            }
            Input::Fourier { c0, terms } => {
                c0.abs() + terms.iter().map(|t| t.1.abs() + t.2.abs()).sum::<f64>()
            }
        }
    }

    fn to_json(&self) -> Value {
        match self {
            Input::Poly(p) => match p.coeffs() {
                [c0] => json!(c0),
                c => json!({ "poly": c }),
            },
            Input::Fourier { c0, terms } => json!({
                "fourier": {"c0": c0, "terms": terms.iter().map(|t| vec![t.0, t.1, t.2]).collect::<Vec<_>>()}
            }),
        }
    }
}

/// Which inputs a controls document gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// The inputs `b` of the chained form (the car after feedback).
    Chained,
    /// The physical inputs of the system.
    Physical,
}

/// One segment of controls: a duration and one [`Input`] per input
/// (checked when it becomes part of [`Controls`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSegment {
    duration: f64,
    u: Vec<Input>,
}

impl ControlSegment {
    /// The segment of `duration` with `inputs` (validated by
    /// [`Controls::new`]).
    pub fn new(duration: f64, inputs: Vec<Input>) -> ControlSegment {
        ControlSegment {
            duration,
            u: inputs,
        }
    }

    /// A segment with constant inputs.
    pub fn constant(duration: f64, values: &[f64]) -> ControlSegment {
        ControlSegment::new(
            duration,
            values
                .iter()
                .map(|&x| Input::Poly(UPoly::constant(x)))
                .collect(),
        )
    }

    /// A segment with polynomial inputs, `coefficients[k][d]` the
    /// coefficient of `s^d` of input `k`.
    pub fn polynomial(duration: f64, coefficients: Vec<Vec<f64>>) -> ControlSegment {
        ControlSegment::new(
            duration,
            coefficients
                .into_iter()
                .map(|c| Input::Poly(UPoly::new(c)))
                .collect(),
        )
    }

    /// The duration.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The inputs, one per input of the system.
    pub fn inputs(&self) -> &[Input] {
        &self.u
    }

    /// Input `i` (0-based).
    pub fn input(&self, i: usize) -> Option<&Input> {
        self.u.get(i)
    }

    /// The largest polynomial degree of the inputs, or `None` if an input
    /// is a Fourier series.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_reduction::{ControlSegment, Input, UPoly};
    ///
    /// let s = ControlSegment::new(
    ///     1.0,
    ///     vec![Input::Poly(UPoly::constant(1.0)), Input::Poly(UPoly::new(vec![0.0, 0.0, 2.0]))],
    /// );
    /// assert_eq!(s.degree(), Some(2));
    /// ```
    pub fn degree(&self) -> Option<usize> {
        self.u.iter().try_fold(0, |d, u| match u {
            Input::Poly(p) => Some(d.max(p.degree())),
            Input::Fourier { .. } => None,
        })
    }

    /// The coefficients of the inputs, `d1` per input and zero-padded, into
    /// `out` (`k * d1` values); a Fourier input or one of too high a degree
    /// gives zeros. No allocation.
    #[inline]
    pub(crate) fn coefficients_into(&self, d1: usize, out: &mut [f64]) {
        for (i, chunk) in out.chunks_exact_mut(d1).enumerate() {
            match self.u.get(i) {
                Some(Input::Poly(p)) if p.coeffs().len() <= d1 => {
                    // (Element by element: a few values, for which
                    // `copy_from_slice` would call `memcpy`.)
                    let padded = p.coeffs().iter().chain(std::iter::repeat(&0.0));
                    for (x, y) in chunk.iter_mut().zip(padded) {
                        *x = *y;
                    }
                }
                _ => chunk.iter_mut().for_each(|x| *x = 0.0),
            }
        }
    }
}

/// Validated controls (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Controls {
    segments: Vec<ControlSegment>,
    kind: Option<InputKind>,
}

fn check_segment_count(n: usize) -> Result<(), ControlsError> {
    if n > Controls::MAX_SEGMENTS {
        return Err(segment_limit(&n.to_string()));
    }
    Ok(())
}

/// The error of `count` segments (a number, or "more than N") past
/// [`Controls::MAX_SEGMENTS`].
fn segment_limit(count: &str) -> ControlsError {
    err(
        0,
        0,
        format!(
            "{count} segments exceed the limit of {} (Controls::MAX_SEGMENTS); split the controls into several runs, each starting where the last ended",
            Controls::MAX_SEGMENTS
        ),
    )
}

/// One segment of a document, `{"duration": d, "u": [...]}` (1-based
/// `seg`).
fn parse_segment(s: &Value, seg: usize) -> Result<ControlSegment, ControlsError> {
    let d = s
        .get("duration")
        .ok_or_else(|| err(seg, 0, "missing \"duration\""))?;
    let duration = num(d, seg, 0, "the duration")?;
    let u = s
        .get("u")
        .and_then(Value::as_array)
        .ok_or_else(|| err(seg, 0, "missing \"u\": [...]"))?;
    let u = u
        .iter()
        .enumerate()
        .map(|(k, x)| parse_input(x, seg, k + 1))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ControlSegment { duration, u })
}

/// The `"inputs"` entry of a document.
fn parse_kind(v: Option<&Value>) -> Result<Option<InputKind>, ControlsError> {
    match v {
        None => Ok(None),
        Some(Value::String(s)) if s == "chained" => Ok(Some(InputKind::Chained)),
        Some(Value::String(s)) if s == "physical" => Ok(Some(InputKind::Physical)),
        Some(other) => Err(err(
            0,
            0,
            format!("\"inputs\" must be \"chained\" or \"physical\", found {other}"),
        )),
    }
}

/// What a controls document holds, read in one pass by [`Document`]
/// (from text as it is parsed, or from a parsed [`Value`]): each segment is
/// parsed on its own and converted at once, so that memory is that of the
/// segments; past [`Controls::MAX_SEGMENTS`], or after the first bad
/// segment, the rest is only counted (and, from text, checked to be JSON).
/// Values of the wrong shape are skipped, so that the syntax of the whole
/// document is known before any other error is reported
/// ([`Read::finish`]).
#[derive(Default)]
struct Read {
    /// Whether the document is an object.
    object: bool,
    /// The `"inputs"` entry.
    kind: Option<Result<Option<InputKind>, ControlsError>>,
    /// The `"segments"` entry, if any.
    segments: Option<SegmentsRead>,
}

/// The `"segments"` entry of a [`Read`].
#[derive(Default)]
struct SegmentsRead {
    /// Whether it is an array.
    array: bool,
    /// Its length.
    count: usize,
    /// The segments converted (up to the limit and the first bad one).
    parsed: Vec<ControlSegment>,
    /// The first bad segment's error.
    first_error: Option<ControlsError>,
}

impl Read {
    /// The controls, or the first error in the order: the structure (an
    /// object with `"segments": [...]`), the `"inputs"`, no segments, the
    /// segment limit, the first bad segment, the checks of
    /// [`Controls::new`].
    fn finish(self) -> Result<Controls, ControlsError> {
        let structure = || err(0, 0, "expected {\"segments\": [...]}");
        if !self.object {
            return Err(structure());
        }
        let kind = self.kind.unwrap_or(Ok(None))?;
        let segments = match self.segments {
            Some(s) if s.array => s,
            _ => return Err(structure()),
        };
        if segments.count == 0 {
            return Err(err(0, 0, "there are no segments"));
        }
        check_segment_count(segments.count)?;
        if let Some(e) = segments.first_error {
            return Err(e);
        }
        Controls::new(segments.parsed, kind)
    }
}

/// The reader of a whole document into a [`Read`] (see there).
struct Document;

/// The reader of the `"segments"` entry into a [`SegmentsRead`].
struct Segments;

/// Skips every value other than those `$visit` reads, as the default
/// (wrong-shaped) result.
macro_rules! skip_other_values {
    () => {
        fn visit_bool<E>(self, _: bool) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
        fn visit_i64<E>(self, _: i64) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
        fn visit_u64<E>(self, _: u64) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
        fn visit_f64<E>(self, _: f64) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
        fn visit_str<E>(self, _: &str) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
        fn visit_unit<E>(self) -> Result<Self::Value, E> {
            Ok(Self::Value::default())
        }
    };
}

impl<'de> serde::de::DeserializeSeed<'de> for Document {
    type Value = Read;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Read, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Document {
    type Value = Read;
    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    skip_other_values!();
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Read, A::Error> {
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {}
        Ok(Read::default())
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Read, A::Error> {
        let mut read = Read {
            object: true,
            ..Read::default()
        };
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "inputs" => read.kind = Some(parse_kind(Some(&map.next_value::<Value>()?))),
                "segments" => read.segments = Some(map.next_value_seed(Segments)?),
                _ => {
                    map.next_value::<serde::de::IgnoredAny>()?;
                }
            }
        }
        Ok(read)
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for Segments {
    type Value = SegmentsRead;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Segments {
    type Value = SegmentsRead;
    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    skip_other_values!();
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        while map
            .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
            .is_some()
        {}
        Ok(SegmentsRead::default())
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = SegmentsRead {
            array: true,
            ..SegmentsRead::default()
        };
        loop {
            let more = if out.first_error.is_none() && out.count < Controls::MAX_SEGMENTS {
                seq.next_element::<Value>()?
                    .map(|v| match parse_segment(&v, out.count + 1) {
                        Ok(s) => out.parsed.push(s),
                        Err(e) => out.first_error = Some(e),
                    })
            } else {
                seq.next_element::<serde::de::IgnoredAny>()?.map(|_| ())
            };
            if more.is_none() {
                return Ok(out);
            }
            out.count += 1;
        }
    }
}

fn num(v: &Value, segment: usize, input: usize, what: &str) -> Result<f64, ControlsError> {
    let x = v.as_f64().ok_or_else(|| {
        err(
            segment,
            input,
            format!("{what} must be a number, found {v}"),
        )
    })?;
    if !x.is_finite() {
        return Err(err(segment, input, format!("{what} is not finite")));
    }
    Ok(x)
}

fn parse_input(v: &Value, segment: usize, input: usize) -> Result<Input, ControlsError> {
    let bad = |detail: String| err(segment, input, detail);
    if v.is_number() {
        return Ok(Input::Poly(UPoly::constant(num(
            v,
            segment,
            input,
            "the value",
        )?)));
    }
    let Some(obj) = v.as_object() else {
        return Err(bad(format!(
            "expected a number, {{\"poly\": [...]}} or {{\"fourier\": {{...}}}}, found {v}"
        )));
    };
    if let Some(p) = obj.get("poly") {
        let arr = p
            .as_array()
            .ok_or_else(|| bad("\"poly\" must be an array of coefficients".into()))?;
        if arr.is_empty() {
            return Err(bad("\"poly\" needs at least one coefficient".into()));
        }
        let c = arr
            .iter()
            .map(|x| num(x, segment, input, "a poly coefficient"))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(Input::Poly(UPoly::new(c)));
    }
    if let Some(f) = obj.get("fourier") {
        let c0 = match f.get("c0") {
            Some(c) => num(c, segment, input, "\"c0\"")?,
            None => 0.0,
        };
        let terms = f
            .get("terms")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("\"fourier\" needs \"terms\": [[omega, a, b], ...]".into()))?;
        let mut out = Vec::new();
        for t in terms {
            let tri = t.as_array().filter(|a| a.len() == 3).ok_or_else(|| {
                bad(format!(
                    "each Fourier term must be [omega, a, b], found {t}"
                ))
            })?;
            out.push((
                num(&tri[0], segment, input, "omega")?,
                num(&tri[1], segment, input, "a")?,
                num(&tri[2], segment, input, "b")?,
            ));
        }
        return Ok(Input::Fourier { c0, terms: out });
    }
    Err(bad(format!(
        "expected a number, {{\"poly\": [...]}} or {{\"fourier\": {{...}}}}, found {v}"
    )))
}

impl Controls {
    /// The most segments controls may have (2^20): each costs a propagation
    /// step and its share of the output, so a run of more is split into
    /// several runs (each starting where the last ended).
    pub const MAX_SEGMENTS: usize = 1 << 20;

    /// The largest controls document read (64 MiB): its parsed form takes
    /// several times its size in memory.
    pub const MAX_DOCUMENT_BYTES: usize = 1 << 26;

    /// Validated controls of `segments`, with the kind of inputs if known.
    ///
    /// # Errors
    ///
    /// [`ControlsError`] naming the segment and input: no segments, a
    /// non-positive or non-finite duration, a total duration that is not
    /// finite, more than [`Controls::MAX_SEGMENTS`] segments, segments with
    /// different numbers of inputs, a missing or non-finite value.
    pub fn new(
        segments: Vec<ControlSegment>,
        kind: Option<InputKind>,
    ) -> Result<Controls, ControlsError> {
        if segments.is_empty() {
            return Err(err(0, 0, "there are no segments"));
        }
        check_segment_count(segments.len())?;
        let arity = segments[0].u.len();
        for (j, s) in segments.iter().enumerate() {
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(err(
                    j + 1,
                    0,
                    format!("the duration {} must be positive and finite", s.duration),
                ));
            }
            if s.u.len() != arity {
                return Err(err(
                    j + 1,
                    0,
                    format!("{} inputs, but segment 1 has {arity}", s.u.len()),
                ));
            }
            if let Some(k) = s.u.iter().position(|u| !u.is_finite()) {
                return Err(err(j + 1, k + 1, "a value is missing or not finite"));
            }
            if let Some(k) =
                s.u.iter()
                    .position(|u| !u.magnitude_bound(s.duration).is_finite())
            {
                return Err(err(
                    j + 1,
                    k + 1,
                    "the input's values overflow on the segment (|u| is not bounded in floating point)",
                ));
            }
        }
        let mut total = 0.0f64;
        for (j, s) in segments.iter().enumerate() {
            total += s.duration;
            if !total.is_finite() {
                return Err(err(
                    j + 1,
                    0,
                    "the total duration up to this segment overflows (is not finite)",
                ));
            }
        }
        Ok(Controls { segments, kind })
    }

    /// Piecewise-constant controls from `(duration, values)` pairs.
    ///
    /// # Errors
    ///
    /// As [`Controls::new`].
    pub fn constant(pieces: &[(f64, Vec<f64>)]) -> Result<Controls, ControlsError> {
        Controls::new(
            pieces
                .iter()
                .map(|(d, u)| ControlSegment::constant(*d, u))
                .collect(),
            None,
        )
    }

    /// Piecewise-polynomial controls from `(duration, coefficients)` pairs,
    /// `coefficients[k][d]` the coefficient of `s^d` of input `k`.
    ///
    /// # Errors
    ///
    /// As [`Controls::new`].
    pub fn polynomial(pieces: Vec<(f64, Vec<Vec<f64>>)>) -> Result<Controls, ControlsError> {
        Controls::new(
            pieces
                .into_iter()
                .map(|(d, c)| ControlSegment::polynomial(d, c))
                .collect(),
            None,
        )
    }

    /// The same controls, saying (or no longer saying) which inputs they
    /// give.
    pub fn with_kind(mut self, kind: Option<InputKind>) -> Controls {
        self.kind = kind;
        self
    }

    /// Parses and validates a controls document.
    ///
    /// # Errors
    ///
    /// [`ControlsError`] naming the segment and input: malformed JSON,
    /// missing fields, non-finite values, non-positive durations, segments
    /// with different numbers of inputs.
    pub fn from_json(text: &str) -> Result<Controls, ControlsError> {
        if text.len() > Controls::MAX_DOCUMENT_BYTES {
            return Err(err(
                0,
                0,
                format!(
                    "the document has {} bytes, more than the limit of {} (Controls::MAX_DOCUMENT_BYTES); split the controls into several runs",
                    text.len(),
                    Controls::MAX_DOCUMENT_BYTES
                ),
            ));
        }
        // Read as it is parsed (memory bounded by the segments), with the
        // errors of `from_value` once the text is known to be JSON.
        let mut de = serde_json::Deserializer::from_str(text);
        serde::de::DeserializeSeed::deserialize(Document, &mut de)
            .and_then(|r| de.end().map(|()| r))
            .map_err(|e| err(0, 0, format!("not valid JSON: {e}")))?
            .finish()
    }

    /// Validates an already parsed document.
    ///
    /// # Errors
    ///
    /// As [`Controls::from_json`].
    pub fn from_value(v: &Value) -> Result<Controls, ControlsError> {
        serde::de::DeserializeSeed::deserialize(Document, v)
            .map_err(|e| err(0, 0, format!("not a controls document: {e}")))?
            .finish()
    }

    /// The document as JSON.
    pub fn to_json(&self) -> Value {
        let mut v = json!({
            "segments": self.segments.iter().map(|s| json!({
                "duration": s.duration,
                "u": s.u.iter().map(Input::to_json).collect::<Vec<_>>(),
            })).collect::<Vec<_>>()
        });
        if let Some(k) = self.kind {
            v["inputs"] = json!(match k {
                InputKind::Chained => "chained",
                InputKind::Physical => "physical",
            });
        }
        v
    }

    /// The segments (at least one).
    pub fn segments(&self) -> &[ControlSegment] {
        &self.segments
    }

    /// The kind of inputs, if the controls say.
    pub fn kind(&self) -> Option<InputKind> {
        self.kind
    }

    /// The number of inputs (the same on every segment).
    pub fn arity(&self) -> usize {
        self.segments[0].u.len()
    }

    /// Checks the number of inputs against a system's.
    ///
    /// # Errors
    ///
    /// [`ControlsError`] naming the arity.
    pub fn check_arity(&self, inputs: usize) -> Result<(), ControlsError> {
        let arity = self.arity();
        if arity != inputs {
            return Err(err(
                0,
                0,
                format!("{arity} inputs per segment, the system has {inputs}"),
            ));
        }
        Ok(())
    }

    /// The largest input degree over the segments
    /// ([`ControlSegment::degree`]), or `None` if an input is a Fourier
    /// series.
    pub fn degree(&self) -> Option<usize> {
        self.segments
            .iter()
            .try_fold(0, |m, s| s.degree().map(|d| m.max(d)))
    }

    /// The total duration.
    pub fn total_time(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// The segment containing `t` and the local time (left-continuous at
    /// breakpoints; clamped to `[0, total time]`, the last segment at the
    /// end).
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let mut start = 0.0;
        for (j, s) in self.segments.iter().enumerate() {
            if t <= start + s.duration || j + 1 == self.segments.len() {
                return (j, (t - start).clamp(0.0, s.duration));
            }
            start += s.duration;
        }
        (0, 0.0)
    }

    /// The inputs at time `t` (clamped to `[0, total time]`).
    pub fn eval(&self, t: f64) -> Vec<f64> {
        let (j, s) = self.locate(t);
        self.segments[j].u.iter().map(|u| u.eval(s)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taylor_of_fourier_and_polys() {
        let f = Input::Fourier {
            c0: 0.5,
            terms: vec![(3.0, 0.7, -0.2)],
        };
        let t = f.taylor(0.4, 14);
        let approx: f64 = t
            .iter()
            .enumerate()
            .map(|(m, c)| c * 0.05f64.powi(m as i32))
            .sum();
        assert!((approx - f.eval(0.45)).abs() < 1e-15);
        let p = Input::Poly(UPoly::new(vec![1.0, -2.0, 3.0]));
        let t = p.taylor(0.5, 0);
        let shifted: f64 = t
            .iter()
            .enumerate()
            .map(|(m, c)| c * 0.25f64.powi(m as i32))
            .sum();
        assert!((shifted - p.eval(0.75)).abs() < 1e-15);
    }

    #[test]
    fn document_errors() {
        let cases = [
            ("not json", "not valid JSON"),
            (r#"{"segments": []}"#, "no segments"),
            (
                r#"{"segments": [{"u": [1]}]}"#,
                "segment 1: missing \"duration\"",
            ),
            (r#"{"segments": [{"duration": 0, "u": [1]}]}"#, "positive"),
            (
                r#"{"segments": [{"duration": 1, "u": [1]}, {"duration": 1, "u": [1, 2]}]}"#,
                "segment 2",
            ),
            (
                r#"{"segments": [{"duration": 1, "u": ["x"]}]}"#,
                "segment 1, input 1",
            ),
            (
                r#"{"segments": [{"duration": 1, "u": [{"poly": []}]}]}"#,
                "at least one",
            ),
            (
                r#"{"segments": [{"duration": 1, "u": [{"fourier": {"terms": [[1, 2]]}}]}]}"#,
                "[omega, a, b]",
            ),
            (
                r#"{"inputs": "x", "segments": [{"duration": 1, "u": [1]}]}"#,
                "\"inputs\"",
            ),
            // Found by the controls fuzzer at 100k cases: a phase omega t
            // that overflows, with zero amplitudes (NaN = 0 * sin(inf)).
            (
                r#"{"segments": [{"duration": 1e300, "u": [{"fourier": {"c0": 0, "terms": [[18446744073709551615, 0, 0]]}}]}]}"#,
                "segment 1, input 1: the input's values overflow",
            ),
        ];
        for (text, msg) in cases {
            let e = Controls::from_json(text).unwrap_err().to_string();
            assert!(e.contains(msg), "{text}: {e}");
            // Read as it is parsed or parsed whole, the same error.
            if let Ok(v) = serde_json::from_str::<Value>(text) {
                assert_eq!(
                    Controls::from_value(&v).unwrap_err().to_string(),
                    e,
                    "{text}"
                );
            }
        }
        // The precedence of the errors: not JSON anywhere first, then the
        // structure, the "inputs", the first bad segment.
        let structure = [
            (r#"[1, 2]"#, "expected {\"segments\": [...]}"),
            (r#"{"segments": 3}"#, "expected {\"segments\": [...]}"),
            (r#"{"u": []}"#, "expected {\"segments\": [...]}"),
            (r#"{"segments": [{"u": [1]}], "x": [}"#, "not valid JSON"),
            (
                r#"{"segments": [{"duration": 1, "u": [1]}]} x"#,
                "not valid JSON",
            ),
            (
                r#"{"segments": [{"u": [1]}, {"duration": 1}], "inputs": 1}"#,
                "\"inputs\" must be",
            ),
            (
                r#"{"segments": [{"duration": 1, "u": [1]}, {"duration": 1}, {"u": [1]}]}"#,
                "segment 2: missing \"u\"",
            ),
        ];
        for (text, msg) in structure {
            let e = Controls::from_json(text).unwrap_err().to_string();
            assert!(e.contains(msg), "{text}: {e}");
        }
        // Not JSON anywhere is that error, whatever else is wrong; "inputs"
        // before the structure, the structure and the inputs before the
        // segment limit.
        let seg = r#"{"duration":1,"u":[1]}"#;
        let many = vec![seg; Controls::MAX_SEGMENTS + 1].join(",");
        let precedence = [
            ("[1, 2".to_string(), "not valid JSON"),
            (r#"{"segments": 3, "x": [}"#.to_string(), "not valid JSON"),
            (
                r#"{"inputs": 1, "segments": 3}"#.to_string(),
                "\"inputs\" must be",
            ),
            (
                format!(r#"{{"inputs": 1, "segments": [{many}]}}"#),
                "\"inputs\" must be",
            ),
            (
                format!(r#"{{"segments": [{many}], "x": [}}"#),
                "not valid JSON",
            ),
        ];
        for (text, msg) in &precedence {
            let e = Controls::from_json(text).unwrap_err().to_string();
            assert!(e.contains(msg), "{}: {e}", &text[..text.len().min(60)]);
            if text.len() < 100 {
                if let Ok(v) = serde_json::from_str::<Value>(text) {
                    assert_eq!(Controls::from_value(&v).unwrap_err().to_string(), e);
                }
            }
        }
    }

    #[test]
    fn the_segment_count_is_checked_while_reading() {
        // MAX_SEGMENTS + 1 segments: the limit error, with their count,
        // before a bad segment; past the limit the segments are only
        // counted.
        let seg = r#"{"duration":1,"u":[1]}"#;
        let many = vec![seg; Controls::MAX_SEGMENTS + 1].join(",");
        for (text, count) in [
            (
                format!(r#"{{"segments":[{many}]}}"#),
                Controls::MAX_SEGMENTS + 1,
            ),
            (
                format!(r#"{{"segments":[{{"u": "bad"}},{many}]}}"#),
                Controls::MAX_SEGMENTS + 2,
            ),
        ] {
            let e = Controls::from_json(&text).unwrap_err();
            assert_eq!((e.segment, e.input), (0, 0));
            let limit = format!("{count} segments exceed the limit");
            assert!(e.to_string().contains(&limit), "{e}");
            assert!(e.to_string().contains("MAX_SEGMENTS"), "{e}");
        }
        // Just at the limit, the controls are read.
        let at = format!(
            r#"{{"segments":[{}]}}"#,
            vec![seg; Controls::MAX_SEGMENTS].join(",")
        );
        assert_eq!(
            Controls::from_json(&at).unwrap().segments().len(),
            Controls::MAX_SEGMENTS
        );
    }

    #[test]
    fn json_round_trip() {
        let text = r#"{"inputs": "chained", "segments": [{"duration": 0.5, "u": [1.0, {"poly": [0.0, 1.0]}]}, {"duration": 1.0, "u": [{"fourier": {"c0": 0.1, "terms": [[6.0, 0.5, 0.0]]}}, 2.0]}]}"#;
        let c = Controls::from_json(text).unwrap();
        let back = Controls::from_value(&c.to_json()).unwrap();
        assert_eq!(c, back);
        assert!(c.degree().is_none());
        assert_eq!(c.kind(), Some(InputKind::Chained));
    }
}
