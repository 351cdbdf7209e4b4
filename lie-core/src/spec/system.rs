//! The `[system]` and `[lie_form]` tables of a spec file: a control
//! system with its domain and parameters, and what makes it a Lie system.

use super::Source;
use crate::Error;
use crate::Var;
use crate::poly::is_identifier;
use crate::{Expr, NumericExpr, Rational, parse_expr, parse_numeric, parse_poly};
use std::ops::Range;
use toml::Spanned;
use toml::de::DeValue;

/// The `[lie_form]` table of a spec: a change of coordinates `z = F(x)`
/// and a feedback `c_i = sum_j beta_ij(x) b_j` that turn the `[system]`
/// (fields `Y_i`, physical inputs `c_i`) into the Lie system `z' = sum_j
/// b_j Z_j(z)`, that is `F_*(sum_i beta_ij Y_i) = Z_j o F` for every new
/// input `j`.
///
/// `coordinates` and `feedback` are expressions in the system's state and
/// parameters, `fields` in the new state `z` (and the parameters);
/// `inverse` (`x = F^-1(z)`) is a [`NumericExpr`] in `z` and the
/// parameters, which also reads `atan`, `sqrt` and fractional powers.
/// The coordinates and the feedback are kept twice: canonical ([`Expr`],
/// for the exact check) and as written ([`NumericExpr`], for evaluation:
/// the canonical form of `3 sin(p)^2` is `3 - 3 cos(p)^2`, which cancels
/// near `p = 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct LieFormSpec {
    /// The new state coordinate names `z`.
    pub state: Vec<String>,
    /// `coordinates[r]` is `F_r(x)`.
    pub coordinates: Vec<Expr>,
    /// `fields[j][r]` is the component `Z_j^r(z)`.
    pub fields: Vec<Vec<Expr>>,
    /// `feedback[i][j]` is `beta_ij(x)` (physical input `i`, new input
    /// `j`), if given.
    pub feedback: Option<Vec<Vec<Expr>>>,
    /// `inverse[k]` is `x_k = (F^-1)_k(z)`, if given.
    pub inverse: Option<Vec<NumericExpr>>,
    /// The coordinates as written, for evaluation.
    pub written_coordinates: Vec<NumericExpr>,
    /// The feedback as written, for evaluation, if given.
    pub written_feedback: Option<Vec<Vec<NumericExpr>>>,
    /// Where the table starts: file, line, column.
    pub place: (String, usize, usize),
}

/// An open interval `lower < x_coordinate < upper` of a spec's
/// `[system.domain]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecInterval {
    /// The coordinate (an index into the state).
    pub coordinate: usize,
    /// The lower bound (excluded).
    pub lower: f64,
    /// The upper bound (excluded).
    pub upper: f64,
}

/// The `[system]` table of a spec: input fields `X_1..X_r` on a state
/// space with named coordinates, and named parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    /// The state coordinate names.
    pub state: Vec<String>,
    /// `fields[a][i]` is the component `X_a^i` (along `state[i]`), in the
    /// state and the parameters.
    pub fields: Vec<Vec<Expr>>,
    /// The fields as written, for evaluation (the canonical [`Expr`] may
    /// cancel in `f64`: it keeps at most one power of each `sin`).
    pub written_fields: Vec<Vec<NumericExpr>>,
    /// The parameters, in the order declared.
    pub parameters: Vec<SpecParameter>,
    /// The (physical) input names, one per field (default `u1..uk`).
    pub inputs: Vec<String>,
    /// The coordinates that are angles on the circle (indices into the
    /// state), wrapped to `(-pi, pi]`.
    pub periodic: Vec<usize>,
    /// The open intervals of `[system.domain]`.
    pub domain: Vec<SpecInterval>,
}

/// A parameter declared in a spec's `[system]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpecParameter {
    /// The name.
    pub name: String,
    /// Its value, if the spec gives one.
    pub value: Option<Rational>,
    /// Where it is declared: file, line, column.
    pub place: (String, usize, usize),
}

impl SystemSpec {
    /// The fields with every parameter replaced by its value: from
    /// `values` (name, value) first, else from the spec.
    ///
    /// # Errors
    ///
    /// [`Error::Spec`] at the declaration of a parameter without a value,
    /// or for a value naming no parameter; [`Error::DivisionByZero`] if a
    /// value makes a denominator vanish.
    pub fn fields_with(&self, values: &[(String, Rational)]) -> Result<Vec<Vec<Expr>>, Error> {
        let map = self.parameter_values(values)?;
        self.fields
            .iter()
            .map(|f| f.iter().map(|c| c.substitute_rationals(&map)).collect())
            .collect()
    }

    /// The value of every parameter: from `values` (name, value) first,
    /// else from the spec.
    ///
    /// # Errors
    ///
    /// As [`SystemSpec::fields_with`].
    pub fn parameter_values(
        &self,
        values: &[(String, Rational)],
    ) -> Result<std::collections::HashMap<Var, Rational>, Error> {
        if let Some((name, _)) = values
            .iter()
            .find(|(n, _)| !self.parameters.iter().any(|p| &p.name == n))
        {
            let declared: Vec<&str> = self.parameters.iter().map(|p| p.name.as_str()).collect();
            return Err(Error::Spec {
                file: "the command line".into(),
                line: 1,
                column: 1,
                text: name.clone(),
                message: format!(
                    "'{name}' is not a parameter of the [system] (parameters: {})",
                    if declared.is_empty() {
                        "none".to_string()
                    } else {
                        declared.join(", ")
                    }
                ),
            });
        }
        let mut map = std::collections::HashMap::new();
        for p in &self.parameters {
            let given = values.iter().find(|(n, _)| n == &p.name).map(|(_, v)| v);
            let Some(v) = given.or(p.value.as_ref()) else {
                let (file, line, column) = p.place.clone();
                return Err(Error::Spec {
                    file,
                    line,
                    column,
                    text: p.name.clone(),
                    message: format!(
                        "the parameter '{}' has no value (give it in the spec, parameters = {{ {} = \"...\" }}, or on the command line, --param {}=VALUE)",
                        p.name, p.name, p.name
                    ),
                });
            };
            map.insert(Var::new(&p.name), v.clone());
        }
        Ok(map)
    }
}

impl SpecParameter {
    /// A number written exactly: an integer, `p/q`, or a decimal such as
    /// `-0.25` or `2.7` (the rational it denotes); `None` otherwise.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Rational, SpecParameter};
    ///
    /// assert_eq!(SpecParameter::parse_value("2.7"), Some(Rational::new(27, 10)));
    /// assert_eq!(SpecParameter::parse_value("-1/3"), Some(Rational::new(-1, 3)));
    /// assert_eq!(SpecParameter::parse_value("x"), None);
    /// ```
    pub fn parse_value(text: &str) -> Option<Rational> {
        let t = text.trim();
        if let Some((int, frac)) = t.split_once('.') {
            let neg = int.starts_with('-');
            let digits = int.strip_prefix(['-', '+']).unwrap_or(int);
            if frac.is_empty()
                || frac.len() > 18
                || !frac.bytes().all(|b| b.is_ascii_digit())
                || !digits.bytes().all(|b| b.is_ascii_digit())
            {
                return None;
            }
            let whole: Rational = if digits.is_empty() {
                Rational::ZERO
            } else {
                digits.parse().ok()?
            };
            let f: Rational = frac.parse().ok()?;
            let scale = Rational::from(10).pow(frac.len() as i32)?;
            let v = &whole + &(&f / &scale);
            return Some(if neg { -v } else { v });
        }
        t.parse().ok()
    }

    /// `NAME=VALUE` (as `--param` gives it), the value read by
    /// [`SpecParameter::parse_value`].
    ///
    /// # Errors
    ///
    /// [`Error::Spec`] at the command line naming the text when there is
    /// no `=`, the name is not a name, or the value is not a number.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{Rational, SpecParameter};
    ///
    /// assert_eq!(SpecParameter::parse_assignment("l=2.7").unwrap(), ("l".to_string(), Rational::new(27, 10)));
    /// assert!(SpecParameter::parse_assignment("l=abc").is_err());
    /// ```
    pub fn parse_assignment(text: &str) -> Result<(String, Rational), Error> {
        let err = |message: String| Error::Spec {
            file: "the command line".into(),
            line: 1,
            column: 1,
            text: text.to_string(),
            message,
        };
        let (name, value) = text
            .split_once('=')
            .ok_or_else(|| err("--param expects NAME=VALUE, e.g. l=1/2".into()))?;
        let name = name.trim();
        if !is_identifier(name) {
            return Err(err(format!(
                "--param: '{name}' is not a parameter name (expected [A-Za-z_][A-Za-z0-9_]*)"
            )));
        }
        let v = SpecParameter::parse_value(value).ok_or_else(|| {
            err(format!(
                "--param {name}: '{}' is not a number (integer, p/q or decimal)",
                value.trim()
            ))
        })?;
        Ok((name.to_string(), v))
    }
}

pub(super) fn parse_system(
    src: &Source<'_>,
    v: &Spanned<DeValue<'_>>,
) -> Result<SystemSpec, Error> {
    let DeValue::Table(t) = v.get_ref() else {
        return Err(src.err(v.span(), "system must be a table [system]"));
    };
    let mut state = None;
    let mut fields = None;
    let mut parameters = Vec::new();
    let mut inputs = None;
    let mut periodic = None;
    let mut domain = None;
    for (k, val) in t.iter() {
        match k.get_ref().as_ref() {
            "state" => state = Some(src.names(val, "state")?),
            "fields" => fields = Some(val),
            "parameters" => parameters = parse_parameters(src, val)?,
            "inputs" => inputs = Some((src.names(val, "inputs")?, val.span())),
            "periodic" => periodic = Some(val),
            "domain" => domain = Some(val),
            other => {
                return Err(src.err(
                    k.span(),
                    format!(
                        "unknown key '{other}' in [system] (expected state, inputs, fields, periodic, domain or parameters)"
                    ),
                ));
            }
        }
    }
    let Some(state) = state else {
        return Err(src.err(v.span(), "[system] needs state = [...]"));
    };
    let Some(fields_v) = fields else {
        return Err(src.err(v.span(), "[system] needs fields = [[...], ...]"));
    };
    if let Some(p) = parameters.iter().find(|p| state.contains(&p.name)) {
        let (_, line, column) = p.place.clone();
        return Err(Error::Spec {
            file: src.file.to_string(),
            line,
            column,
            text: p.name.clone(),
            message: format!("'{}' is both a state coordinate and a parameter", p.name),
        });
    }
    let vars: Vec<Var> = state
        .iter()
        .chain(parameters.iter().map(|p| &p.name))
        .map(|s| Var::new(s))
        .collect();
    let mut fields = Vec::new();
    let mut written_fields = Vec::new();
    for (a, f) in src.array(fields_v, "fields")?.iter().enumerate() {
        let comps = src.array(f, "each field")?;
        if comps.len() != state.len() {
            return Err(src.err(
                f.span(),
                format!(
                    "field {} has {} components but the state has {} ({})",
                    a + 1,
                    comps.len(),
                    state.len(),
                    state.join(", ")
                ),
            ));
        }
        let mut field = Vec::new();
        let mut written = Vec::new();
        for c in comps {
            let text = src.string(c, "each field component")?;
            let (p, w) = parse_both(text, &vars).map_err(|e| {
                src.err_in_string(
                    c.span(),
                    e.column,
                    format!("in field {}: {}", a + 1, e.message),
                )
            })?;
            field.push(p);
            written.push(w);
        }
        fields.push(field);
        written_fields.push(written);
    }
    if fields.is_empty() {
        return Err(src.err(
            fields_v.span(),
            "fields is empty (expected at least one field)",
        ));
    }
    let inputs = match inputs {
        None => (1..=fields.len()).map(|a| format!("u{a}")).collect(),
        Some((names, span)) if names.len() != fields.len() => {
            return Err(src.err(
                span,
                format!(
                    "inputs has {} names but there are {} fields (one input per field)",
                    names.len(),
                    fields.len()
                ),
            ));
        }
        Some((names, _)) => names,
    };
    let index = |item: &Spanned<DeValue<'_>>, what: &str| -> Result<usize, Error> {
        let name = src.string(item, what)?;
        state.iter().position(|s| s == name).ok_or_else(|| {
            src.err(
                item.span(),
                format!(
                    "'{name}' in {what} is not a state coordinate ({})",
                    state.join(", ")
                ),
            )
        })
    };
    let mut periodic_idx = Vec::new();
    if let Some(p) = periodic {
        for item in src.array(p, "periodic")? {
            let i = index(item, "periodic")?;
            if !periodic_idx.contains(&i) {
                periodic_idx.push(i);
            }
        }
    }
    let mut intervals = Vec::new();
    if let Some(d) = domain {
        let DeValue::Table(t) = d.get_ref() else {
            return Err(src.err(
                d.span(),
                "domain must be a table [system.domain] of open intervals, name = [lower, upper]",
            ));
        };
        for (k, val) in t.iter() {
            let name = k.get_ref().as_ref();
            let Some(coordinate) = state.iter().position(|s| s == name) else {
                return Err(src.err(
                    k.span(),
                    format!(
                        "'{name}' in [system.domain] is not a state coordinate ({})",
                        state.join(", ")
                    ),
                ));
            };
            let bounds = src.array(val, &format!("the interval of {name}"))?;
            let [lo, hi] = bounds else {
                return Err(src.err(
                    val.span(),
                    format!("the interval of {name} must be [lower, upper] (two numbers)"),
                ));
            };
            let (lower, upper) = (
                src.number(lo, &format!("the lower bound of {name}"))?,
                src.number(hi, &format!("the upper bound of {name}"))?,
            );
            if lower >= upper {
                return Err(src.err(
                    val.span(),
                    format!("the interval of {name} is empty ({lower} >= {upper})"),
                ));
            }
            intervals.push(SpecInterval {
                coordinate,
                lower,
                upper,
            });
        }
    }
    Ok(SystemSpec {
        state,
        fields,
        written_fields,
        parameters,
        inputs,
        periodic: periodic_idx,
        domain: intervals,
    })
}

/// An expression read both ways: canonical ([`parse_expr`]) and as
/// written ([`parse_numeric`], which reads every text the first does).
fn parse_both(text: &str, vars: &[Var]) -> Result<(Expr, NumericExpr), crate::ParseError> {
    Ok((
        parse_expr(text, Some(vars))?,
        parse_numeric(text, Some(vars))?,
    ))
}

/// An array of `len` expression strings, each read by `parse` (with the
/// column of an error inside the string); `what` names the array.
fn expr_list<T>(
    src: &Source<'_>,
    v: &Spanned<DeValue<'_>>,
    what: &str,
    len: usize,
    len_name: &str,
    parse: impl Fn(&str) -> Result<T, crate::ParseError>,
) -> Result<Vec<T>, Error> {
    let items = src.array(v, what)?;
    if items.len() != len {
        return Err(src.err(
            v.span(),
            format!("{what} has {} entries but {len_name}", items.len()),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let text = src.string(c, &format!("each entry of {what}"))?;
            parse(text).map_err(|e| {
                src.err_in_string(
                    c.span(),
                    e.column,
                    format!("in {what} entry {}: {}", k + 1, e.message),
                )
            })
        })
        .collect()
}

pub(super) fn parse_lie_form(
    src: &Source<'_>,
    key: Range<usize>,
    v: &Spanned<DeValue<'_>>,
    system: &SystemSpec,
) -> Result<LieFormSpec, Error> {
    let DeValue::Table(t) = v.get_ref() else {
        return Err(src.err(v.span(), "lie_form must be a table [lie_form]"));
    };
    let get = |name: &str| t.iter().find(|(k, _)| k.get_ref().as_ref() == name);
    if let Some((k, _)) = t.iter().find(|(k, _)| {
        !["state", "coordinates", "fields", "feedback", "inverse"].contains(&k.get_ref().as_ref())
    }) {
        return Err(src.err(
            k.span(),
            format!(
                "unknown key '{}' in [lie_form] (expected state, coordinates, fields, feedback or inverse)",
                k.get_ref().as_ref()
            ),
        ));
    }
    let n = system.state.len();
    let need = |name: &str, example: &str| {
        get(name)
            .map(|(_, v)| v)
            .ok_or_else(|| src.err(key.clone(), format!("[lie_form] needs {name} = {example}")))
    };
    let state_v = need("state", "[...] (the new coordinates)")?;
    let state = src.names(state_v, "lie_form state")?;
    if state.len() != n {
        return Err(src.err(
            state_v.span(),
            format!(
                "the lie_form state has {} names but the [system] state has {n}",
                state.len()
            ),
        ));
    }
    let params: Vec<&String> = system.parameters.iter().map(|p| &p.name).collect();
    if let Some((i, z)) = state.iter().enumerate().find(|(_, z)| params.contains(z)) {
        return Err(src.err(
            src.array(state_v, "lie_form state")?[i].span(),
            format!("'{z}' is both a lie_form coordinate and a parameter"),
        ));
    }
    let x_vars: Vec<Var> = system
        .state
        .iter()
        .chain(params.iter().copied())
        .map(|s| Var::new(s))
        .collect();
    let z_vars: Vec<Var> = state
        .iter()
        .chain(params.iter().copied())
        .map(|s| Var::new(s))
        .collect();
    let n_text = format!("the state has {n} coordinates");
    let (coordinates, written_coordinates) = expr_list(
        src,
        need("coordinates", "[...] (z = F(x))")?,
        "coordinates",
        n,
        &n_text,
        |t| parse_both(t, &x_vars),
    )?
    .into_iter()
    .unzip();
    let fields_v = need("fields", "[[...], ...] (the Lie system in z)")?;
    let fields = src
        .array(fields_v, "lie_form fields")?
        .iter()
        .enumerate()
        .map(|(j, f)| {
            expr_list(
                src,
                f,
                &format!("lie_form field {}", j + 1),
                n,
                &n_text,
                |t| parse_expr(t, Some(&z_vars)),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    if fields.is_empty() {
        return Err(src.err(fields_v.span(), "lie_form fields is empty"));
    }
    let m = fields.len();
    let feedback = get("feedback")
        .map(|(_, fv)| {
            let rows = src.array(fv, "feedback")?;
            let k = system.fields.len();
            if rows.len() != k {
                return Err(src.err(
                    fv.span(),
                    format!(
                        "feedback has {} rows but the [system] has {k} inputs (one row per physical input, one column per lie_form field)",
                        rows.len()
                    ),
                ));
            }
            rows.iter()
                .enumerate()
                .map(|(i, r)| {
                    expr_list(
                        src,
                        r,
                        &format!("feedback row {}", i + 1),
                        m,
                        &format!("the lie_form has {m} fields"),
                        |t| parse_both(t, &x_vars),
                    )
                    .map(|r| r.into_iter().unzip::<_, _, Vec<_>, Vec<_>>())
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
    let (feedback, written_feedback) = match feedback {
        Some(rows) => {
            let (b, w): (Vec<_>, Vec<_>) = rows.into_iter().unzip();
            (Some(b), Some(w))
        }
        None => (None, None),
    };
    let inverse = get("inverse")
        .map(|(_, iv)| {
            expr_list(src, iv, "inverse", n, &n_text, |t| {
                parse_numeric(t, Some(&z_vars))
            })
        })
        .transpose()?;
    let (line, column) = src.locate(key.start);
    Ok(LieFormSpec {
        state,
        coordinates,
        fields,
        feedback,
        inverse,
        written_coordinates,
        written_feedback,
        place: (src.file.to_string(), line, column),
    })
}

/// `parameters = ["l", ...]` (no values) or `parameters = { l = "1/2" }`.
fn parse_parameters(
    src: &Source<'_>,
    v: &Spanned<DeValue<'_>>,
) -> Result<Vec<SpecParameter>, Error> {
    let place = |span: Range<usize>| {
        let (line, column) = src.locate(span.start);
        (src.file.to_string(), line, column)
    };
    match v.get_ref() {
        DeValue::Array(a) => {
            let names = src.names(v, "parameters")?;
            Ok(names
                .into_iter()
                .zip(a.iter())
                .map(|(name, item)| SpecParameter {
                    name,
                    value: None,
                    place: place(item.span()),
                })
                .collect())
        }
        DeValue::Table(t) => {
            let mut out = Vec::new();
            for (k, val) in t.iter() {
                let name = k.get_ref().as_ref();
                if !is_identifier(name) {
                    return Err(src.err(
                        k.span(),
                        format!("'{name}' is not a valid parameter name (expected [A-Za-z_][A-Za-z0-9_]*)"),
                    ));
                }
                let value = match val.get_ref() {
                    DeValue::Integer(_) | DeValue::Float(_) => {
                        let raw = src.text.get(val.span()).unwrap_or("").replace('_', "");
                        SpecParameter::parse_value(&raw).ok_or_else(|| {
                            src.err(
                                val.span(),
                                format!("the value of {name} must be an integer or a decimal"),
                            )
                        })?
                    }
                    _ => parse_parameter_text(src, name, val)?,
                };
                out.push(SpecParameter {
                    name: name.to_string(),
                    value: Some(value),
                    place: place(k.span()),
                });
            }
            Ok(out)
        }
        _ => Err(src.err(
            v.span(),
            "parameters must be a list of names [\"l\"] or a table { l = \"1\" }",
        )),
    }
}

/// A parameter's value written as a string, `l = "1/2"`.
fn parse_parameter_text(
    src: &Source<'_>,
    name: &str,
    val: &Spanned<DeValue<'_>>,
) -> Result<Rational, Error> {
    let text = src.string(val, &format!("the value of the parameter {name}"))?;
    let p = parse_poly(text, Some(&[])).map_err(|e| {
        src.err_in_string(
            val.span(),
            e.column,
            format!("in the value of {name}: {}", e.message),
        )
    })?;
    p.as_constant()
        .ok_or_else(|| src.err(val.span(), format!("the value of {name} must be a number")))
}
