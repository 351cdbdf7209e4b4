//! Controls: piecewise constant, piecewise polynomial and Fourier inputs.
//!
//! The controls document of the design (JSON):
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
//! values are the chained-form inputs or the physical ones (the car). Every
//! error names the segment and the input.
//!
//! # Examples
//!
//! ```
//! use lie_systems::Controls;
//!
//! let c = Controls::from_json(r#"{"segments": [{"duration": 2, "u": [1, {"poly": [0, 1]}]}]}"#).unwrap();
//! assert_eq!(c.eval(1.5), vec![1.0, 1.5]);
//! let e = Controls::from_json(r#"{"segments": [{"duration": -1, "u": [1, 2]}]}"#).unwrap_err();
//! assert!(e.to_string().contains("segment 1"));
//! ```

use serde_json::{Value, json};

use crate::error::SystemError;

/// One input on one segment.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// `c0 + c1 s + ...` (a constant is a polynomial of degree 0).
    Poly(Vec<f64>),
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
            Input::Poly(c) => c.iter().rev().fold(0.0, |acc, a| acc * s + a),
            Input::Fourier { c0, terms } => {
                c0 + terms
                    .iter()
                    .map(|(w, a, b)| a * (w * s).sin() + b * (w * s).cos())
                    .sum::<f64>()
            }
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
            Input::Poly(c) => {
                // Shift: p(s0 + sigma) by repeated synthetic division.
                let mut a = c.clone();
                let n = a.len();
                for i in 0..n {
                    for j in (i..n - 1).rev() {
                        a[j] += s0 * a[j + 1];
                    }
                }
                a
            }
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

    fn to_json(&self) -> Value {
        match self {
            Input::Poly(c) if c.len() == 1 => json!(c[0]),
            Input::Poly(c) => json!({ "poly": c }),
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

/// One segment of controls.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSegment {
    /// The duration (positive).
    pub duration: f64,
    /// One entry per input.
    pub u: Vec<Input>,
}

impl ControlSegment {
    /// The largest polynomial degree of the inputs (an empty polynomial
    /// counts as degree 0), or `None` if an input is a Fourier series.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_systems::{ControlSegment, Input};
    ///
    /// let s = ControlSegment { duration: 1.0, u: vec![Input::Poly(vec![1.0]), Input::Poly(vec![0.0, 0.0, 2.0])] };
    /// assert_eq!(s.degree(), Some(2));
    /// ```
    pub fn degree(&self) -> Option<usize> {
        self.u.iter().try_fold(0, |d, u| match u {
            Input::Poly(c) => Some(d.max(c.len().saturating_sub(1))),
            Input::Fourier { .. } => None,
        })
    }
}

/// A validated controls document (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Controls {
    /// The segments.
    pub segments: Vec<ControlSegment>,
    /// The kind of inputs, if the document says.
    pub inputs: Option<InputKind>,
}

fn num(v: &Value, segment: usize, input: usize, what: &str) -> Result<f64, SystemError> {
    let x = v.as_f64().ok_or_else(|| SystemError::Controls {
        segment,
        input,
        detail: format!("{what} must be a number, found {v}"),
    })?;
    if !x.is_finite() {
        return Err(SystemError::Controls {
            segment,
            input,
            detail: format!("{what} is not finite"),
        });
    }
    Ok(x)
}

fn parse_input(v: &Value, segment: usize, input: usize) -> Result<Input, SystemError> {
    let bad = |detail: String| SystemError::Controls {
        segment,
        input,
        detail,
    };
    if v.is_number() {
        return Ok(Input::Poly(vec![num(v, segment, input, "the value")?]));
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
        return Ok(Input::Poly(c));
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
    /// The largest input degree over the segments ([`ControlSegment::degree`]),
    /// or `None` if an input is a Fourier series.
    pub fn degree(&self) -> Option<usize> {
        self.segments
            .iter()
            .try_fold(0, |m, s| s.degree().map(|d| m.max(d)))
    }

    /// Parses and validates a controls document.
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] naming the segment and input: malformed
    /// JSON, missing fields, non-finite values, non-positive durations,
    /// segments with different numbers of inputs.
    pub fn from_json(text: &str) -> Result<Controls, SystemError> {
        let v: Value = serde_json::from_str(text).map_err(|e| SystemError::Controls {
            segment: 0,
            input: 0,
            detail: format!("not valid JSON: {e}"),
        })?;
        Controls::from_value(&v)
    }

    /// Validates an already parsed document.
    ///
    /// # Errors
    ///
    /// As [`Controls::from_json`].
    pub fn from_value(v: &Value) -> Result<Controls, SystemError> {
        let doc = |detail: String| SystemError::Controls {
            segment: 0,
            input: 0,
            detail,
        };
        let inputs = match v.get("inputs") {
            None => None,
            Some(Value::String(s)) if s == "chained" => Some(InputKind::Chained),
            Some(Value::String(s)) if s == "physical" => Some(InputKind::Physical),
            Some(other) => {
                return Err(doc(format!(
                    "\"inputs\" must be \"chained\" or \"physical\", found {other}"
                )));
            }
        };
        let segs = v
            .get("segments")
            .and_then(Value::as_array)
            .ok_or_else(|| doc("expected {\"segments\": [...]}".into()))?;
        if segs.is_empty() {
            return Err(doc("there are no segments".into()));
        }
        let mut segments = Vec::with_capacity(segs.len());
        for (j, s) in segs.iter().enumerate() {
            let seg = j + 1;
            let d = s.get("duration").ok_or_else(|| SystemError::Controls {
                segment: seg,
                input: 0,
                detail: "missing \"duration\"".into(),
            })?;
            let duration = num(d, seg, 0, "the duration")?;
            let u = s
                .get("u")
                .and_then(Value::as_array)
                .ok_or_else(|| SystemError::Controls {
                    segment: seg,
                    input: 0,
                    detail: "missing \"u\": [...]".into(),
                })?;
            let u = u
                .iter()
                .enumerate()
                .map(|(k, x)| parse_input(x, seg, k + 1))
                .collect::<Result<Vec<_>, _>>()?;
            segments.push(ControlSegment { duration, u });
        }
        let c = Controls { segments, inputs };
        c.check()?;
        Ok(c)
    }

    /// Piecewise-constant controls.
    ///
    /// # Errors
    ///
    /// As [`Controls::check`].
    pub fn constant(pieces: &[(f64, Vec<f64>)]) -> Result<Controls, SystemError> {
        let c = Controls {
            segments: pieces
                .iter()
                .map(|(d, u)| ControlSegment {
                    duration: *d,
                    u: u.iter().map(|&x| Input::Poly(vec![x])).collect(),
                })
                .collect(),
            inputs: None,
        };
        c.check()?;
        Ok(c)
    }

    /// Checks durations, finiteness and that all segments have the same
    /// number of inputs.
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`].
    pub fn check(&self) -> Result<(), SystemError> {
        let arity = self.segments.first().map_or(0, |s| s.u.len());
        if self.segments.is_empty() {
            return Err(SystemError::Controls {
                segment: 0,
                input: 0,
                detail: "there are no segments".into(),
            });
        }
        for (j, s) in self.segments.iter().enumerate() {
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(SystemError::Controls {
                    segment: j + 1,
                    input: 0,
                    detail: format!("the duration {} must be positive and finite", s.duration),
                });
            }
            if s.u.len() != arity {
                return Err(SystemError::Controls {
                    segment: j + 1,
                    input: 0,
                    detail: format!("{} inputs, but segment 1 has {arity}", s.u.len()),
                });
            }
            for (k, u) in s.u.iter().enumerate() {
                let finite = match u {
                    Input::Poly(c) => !c.is_empty() && c.iter().all(|x| x.is_finite()),
                    Input::Fourier { c0, terms } => {
                        c0.is_finite()
                            && terms
                                .iter()
                                .all(|t| t.0.is_finite() && t.1.is_finite() && t.2.is_finite())
                    }
                };
                if !finite {
                    return Err(SystemError::Controls {
                        segment: j + 1,
                        input: k + 1,
                        detail: "a value is missing or not finite".into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Checks the number of inputs against a system's.
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] naming the arity.
    pub fn check_arity(&self, inputs: usize) -> Result<(), SystemError> {
        if self.segments.is_empty() {
            return Err(SystemError::Controls {
                segment: 0,
                input: 0,
                detail: "there are no segments".into(),
            });
        }
        let arity = self.arity();
        if arity != inputs {
            return Err(SystemError::Controls {
                segment: 0,
                input: 0,
                detail: format!("{arity} inputs per segment, the system has {inputs}"),
            });
        }
        Ok(())
    }

    /// The number of inputs (of the first segment; 0 without segments).
    pub fn arity(&self) -> usize {
        self.segments.first().map_or(0, |s| s.u.len())
    }

    /// The total duration.
    pub fn total_time(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// The segment containing `t` and the local time (left-continuous at
    /// breakpoints; the last segment at the end).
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

    /// The document as JSON.
    pub fn to_json(&self) -> Value {
        let mut v = json!({
            "segments": self.segments.iter().map(|s| json!({
                "duration": s.duration,
                "u": s.u.iter().map(Input::to_json).collect::<Vec<_>>(),
            })).collect::<Vec<_>>()
        });
        if let Some(k) = self.inputs {
            v["inputs"] = json!(match k {
                InputKind::Chained => "chained",
                InputKind::Physical => "physical",
            });
        }
        v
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
        let p = Input::Poly(vec![1.0, -2.0, 3.0]);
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
        ];
        for (text, msg) in cases {
            let e = Controls::from_json(text).unwrap_err().to_string();
            assert!(e.contains(msg), "{text}: {e}");
        }
    }

    #[test]
    fn json_round_trip() {
        let text = r#"{"inputs": "chained", "segments": [{"duration": 0.5, "u": [1.0, {"poly": [0.0, 1.0]}]}, {"duration": 1.0, "u": [{"fourier": {"c0": 0.1, "terms": [[6.0, 0.5, 0.0]]}}, 2.0]}]}"#;
        let c = Controls::from_json(text).unwrap();
        let back = Controls::from_value(&c.to_json()).unwrap();
        assert_eq!(c, back);
        assert!(c.degree().is_none());
        assert_eq!(c.inputs, Some(InputKind::Chained));
    }
}
