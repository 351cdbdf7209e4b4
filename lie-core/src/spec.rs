//! Spec files: an algebra (and optionally a Lie system) in TOML.
//!
//! ```toml
//! name = "planar rigid body with two oscillators"
//! basis = ["a1", "a2", "a3", "a4"]
//! [brackets]            # unlisted brackets are zero; antisymmetry is implied
//! "[a1,a2]" = "a3"
//! "[a1,a3]" = "a4"
//! "[a2,a3]" = "a4"
//! [system]              # optional: polynomial input fields of a Lie system
//! state = ["x1", "x2", "theta"]
//! fields = [["1", "0", "-x2^2"], ["0", "1", "x1^2"]]
//! ```
//!
//! Field components are expressions ([`Expr`]): polynomials, or rational
//! functions with `sin`, `cos`, `tan`, `sec`, `exp` of rational multiples
//! of the state coordinates. Named parameters are declared in `[system]`
//! with their values, `parameters = { l = "1/2" }`, or without,
//! `parameters = ["l"]` (a value is then given where one is needed,
//! [`SystemSpec::fields_with`]).
//!
//! `basis` (with `brackets`) and `[system]` are each optional, but a spec
//! needs at least one. Every error names the file, the line and column, the
//! offending text and what was expected there.
//!
//! # Examples
//!
//! ```
//! use lie_core::Spec;
//!
//! let spec = Spec::parse("basis = [\"p\", \"q\", \"z\"]\n[brackets]\n\"[p,q]\" = \"z\"\n", "h.toml").unwrap();
//! assert_eq!(spec.algebra.unwrap().step(), Some(2));
//!
//! let err = Spec::parse("basis = [\"p\", \"q\"]\n[brackets]\n\"[p,r]\" = \"q\"\n", "h.toml").unwrap_err();
//! assert!(err.to_string().starts_with("h.toml:3:1:"), "{err}");
//! ```

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::Error;
use crate::LieAlgebra;
use crate::Var;
use crate::poly::is_identifier;
use crate::{Expr, NumericExpr, Rational, parse_expr, parse_numeric, parse_poly};

/// A parsed and validated spec file.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The `name` entry (or the file name).
    pub name: String,
    /// The algebra of `basis` and `[brackets]`, if given.
    pub algebra: Option<LieAlgebra>,
    /// The `[system]` table, if given.
    pub system: Option<SystemSpec>,
    /// The `[lie_form]` table, if given: what makes the system a Lie
    /// system.
    pub lie_form: Option<LieFormSpec>,
}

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

struct Source<'a> {
    text: &'a str,
    file: &'a str,
}

impl Source<'_> {
    fn locate(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }

    fn err(&self, span: Range<usize>, message: impl Into<String>) -> Error {
        let (line, column) = self.locate(span.start);
        let text = self
            .text
            .get(span.clone())
            .unwrap_or("")
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        Error::Spec {
            file: self.file.to_string(),
            line,
            column,
            text,
            message: message.into(),
        }
    }

    /// An error inside a string value, at character `col` (1-based) of its
    /// contents.
    fn err_in_string(&self, span: Range<usize>, col: usize, message: impl Into<String>) -> Error {
        // Skip the opening quote, then `col - 1` characters.
        let start = span.start;
        let inner = self.text.get(start..span.end).unwrap_or("");
        let skip: usize = inner.chars().take(col).map(char::len_utf8).sum::<usize>();
        self.err(
            start + skip..span.end.saturating_sub(1).max(start + skip),
            message,
        )
    }

    fn string<'v>(&self, v: &'v Spanned<DeValue<'_>>, what: &str) -> Result<&'v str, Error> {
        match v.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.err(v.span(), format!("{what} must be a string in quotes"))),
        }
    }

    /// A TOML number (integer or float), finite.
    fn number(&self, v: &Spanned<DeValue<'_>>, what: &str) -> Result<f64, Error> {
        let x = match v.get_ref() {
            DeValue::Integer(i) => {
                let t = i.as_str().replace('_', "");
                let digits = t.trim_start_matches(['+', '-']);
                let digits = digits
                    .strip_prefix("0x")
                    .or_else(|| digits.strip_prefix("0o"))
                    .or_else(|| digits.strip_prefix("0b"))
                    .unwrap_or(digits);
                i64::from_str_radix(digits, i.radix())
                    .ok()
                    .map(|n| if t.starts_with('-') { -n } else { n } as f64)
            }
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            _ => None,
        };
        x.filter(|x| x.is_finite())
            .ok_or_else(|| self.err(v.span(), format!("{what} must be a finite number")))
    }

    fn array<'v, 'i>(
        &self,
        v: &'v Spanned<DeValue<'i>>,
        what: &str,
    ) -> Result<&'v [Spanned<DeValue<'i>>], Error> {
        match v.get_ref() {
            DeValue::Array(a) => Ok(a.as_ref()),
            _ => Err(self.err(v.span(), format!("{what} must be an array [...]"))),
        }
    }

    fn names(&self, v: &Spanned<DeValue<'_>>, what: &str) -> Result<Vec<String>, Error> {
        let arr = self.array(v, what)?;
        let mut out: Vec<String> = Vec::new();
        for item in arr {
            let s = self.string(item, &format!("each entry of {what}"))?;
            if !is_identifier(s) {
                return Err(self.err(
                    item.span(),
                    format!(
                        "'{s}' is not a valid name in {what} (expected [A-Za-z_][A-Za-z0-9_]*)"
                    ),
                ));
            }
            if out.iter().any(|o| o == s) {
                return Err(self.err(item.span(), format!("'{s}' appears twice in {what}")));
            }
            out.push(s.to_string());
        }
        if out.is_empty() {
            return Err(self.err(
                v.span(),
                format!("{what} is empty (expected at least one name)"),
            ));
        }
        Ok(out)
    }
}

/// Parses a bracket key `[x,y]` into its two names.
fn bracket_key(key: &str) -> Option<(&str, &str)> {
    let inner = key.trim().strip_prefix('[')?.strip_suffix(']')?;
    let (l, r) = inner.split_once(',')?;
    let (l, r) = (l.trim(), r.trim());
    (is_identifier(l) && is_identifier(r)).then_some((l, r))
}

impl Spec {
    /// Reads and parses a spec file.
    ///
    /// # Errors
    ///
    /// [`Error::Io`] if the file cannot be read, otherwise as
    /// [`Spec::parse`].
    pub fn from_file(path: &std::path::Path) -> Result<Spec, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            file: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Spec::parse(&text, &path.display().to_string())
    }

    /// Parses spec text; `file` names it in errors.
    ///
    /// # Errors
    ///
    /// [`Error::Spec`] with line and column for TOML syntax errors, unknown
    /// keys, wrong types, malformed bracket keys or expressions, unknown
    /// names and fields of the wrong length; the algebra errors of
    /// [`LieAlgebra::from_brackets`] (Jacobi, inconsistent duplicates) are
    /// reported at the `[brackets]` table.
    pub fn parse(text: &str, file: &str) -> Result<Spec, Error> {
        let src = Source { text, file };
        let doc = DeTable::parse(text).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            src.err(span, format!("TOML syntax error: {}", e.message().trim()))
        })?;
        let mut name = None;
        let mut basis = None;
        let mut brackets = None;
        let mut system = None;
        let mut lie_form = None;
        for (k, v) in doc.get_ref().iter() {
            match k.get_ref().as_ref() {
                "name" => name = Some(src.string(v, "name")?.to_string()),
                "basis" => basis = Some((src.names(v, "basis")?, v.span())),
                "brackets" => brackets = Some((k, v)),
                "system" => system = Some(v),
                "lie_form" => lie_form = Some((k, v)),
                other => {
                    return Err(src.err(
                        k.span(),
                        format!(
                            "unknown key '{other}' (expected name, basis, brackets, system or lie_form)"
                        ),
                    ));
                }
            }
        }
        let name = name.unwrap_or_else(|| file.to_string());
        let algebra = match (&basis, brackets) {
            (None, Some((k, _))) => {
                return Err(src.err(k.span(), "[brackets] needs a basis = [...] list"));
            }
            (None, None) => None,
            (Some((basis, _)), brackets) => Some(parse_algebra(&src, &name, basis, brackets)?),
        };
        let system = system.map(|v| parse_system(&src, v)).transpose()?;
        let lie_form = match (lie_form, &system) {
            (None, _) => None,
            (Some((k, _)), None) => {
                return Err(src.err(k.span(), "[lie_form] needs a [system] to transform"));
            }
            (Some((k, v)), Some(sys)) => Some(parse_lie_form(&src, k.span(), v, sys)?),
        };
        if algebra.is_none() && system.is_none() {
            return Err(src.err(
                0..0,
                "the spec defines neither an algebra (basis = [...]) nor a [system]",
            ));
        }
        Ok(Spec {
            name,
            algebra,
            system,
            lie_form,
        })
    }
}

fn parse_algebra(
    src: &Source<'_>,
    name: &str,
    basis: &[String],
    brackets: Option<(&Spanned<toml::de::DeString<'_>>, &Spanned<DeValue<'_>>)>,
) -> Result<LieAlgebra, Error> {
    let vars: Vec<Var> = basis.iter().map(|b| Var::new(b)).collect();
    let mut list = Vec::new();
    let mut first_span = None;
    if let Some((k, v)) = brackets {
        first_span = Some(k.span());
        let DeValue::Table(t) = v.get_ref() else {
            return Err(src.err(v.span(), "brackets must be a table [brackets]"));
        };
        for (key, val) in t.iter() {
            let ks = key.get_ref().as_ref();
            let Some((l, r)) = bracket_key(ks) else {
                return Err(src.err(
                    key.span(),
                    format!("malformed bracket '{ks}' (expected \"[x,y]\" with two basis names)"),
                ));
            };
            let idx = |s: &str| {
                basis.iter().position(|b| b == s).ok_or_else(|| {
                    src.err(
                        key.span(),
                        format!("'{s}' in '{ks}' is not in the basis ({})", basis.join(", ")),
                    )
                })
            };
            let (i, j) = (idx(l)?, idx(r)?);
            let text = src.string(val, &format!("the value of {ks}"))?;
            let p = parse_poly(text, Some(&vars)).map_err(|e| {
                src.err_in_string(val.span(), e.column, format!("in {ks}: {}", e.message))
            })?;
            let coeffs = p
                .linear_coefficients(&vars)
                .map_err(|e| src.err(val.span(), format!("in {ks}: {e}")))?;
            list.push((i, j, coeffs, key.span()));
        }
    }
    let refs: Vec<&str> = basis.iter().map(String::as_str).collect();
    let table: Vec<_> = list
        .iter()
        .map(|(i, j, c, _)| (*i, *j, c.clone()))
        .collect();
    LieAlgebra::from_brackets(name, &refs, &table).map_err(|e| {
        // Point at the entry the error is about when we can tell.
        let span = match &e {
            Error::InconsistentBracket { pair, .. } => list
                .iter()
                .find(|(i, j, _, _)| (*i, *j) == *pair)
                .map(|t| t.3.clone()),
            Error::NotAntisymmetric { left, right, .. } => list
                .iter()
                .find(|(i, j, _, _)| &basis[*i] == left && &basis[*j] == right)
                .map(|t| t.3.clone()),
            _ => None,
        };
        src.err(span.or(first_span.clone()).unwrap_or(0..0), e.to_string())
    })
}

fn parse_system(src: &Source<'_>, v: &Spanned<DeValue<'_>>) -> Result<SystemSpec, Error> {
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
        for c in comps {
            let text = src.string(c, "each field component")?;
            let p = parse_expr(text, Some(&vars)).map_err(|e| {
                src.err_in_string(
                    c.span(),
                    e.column,
                    format!("in field {}: {}", a + 1, e.message),
                )
            })?;
            field.push(p);
        }
        fields.push(field);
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
        parameters,
        inputs,
        periodic: periodic_idx,
        domain: intervals,
    })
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

fn parse_lie_form(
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
    let coordinates = expr_list(
        src,
        need("coordinates", "[...] (z = F(x))")?,
        "coordinates",
        n,
        &n_text,
        |t| parse_expr(t, Some(&x_vars)),
    )?;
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
                        |t| parse_expr(t, Some(&x_vars)),
                    )
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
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

#[cfg(test)]
mod tests {
    use super::*;

    const RIGID: &str = r#"name = "planar rigid body with two oscillators"
basis = ["a1", "a2", "a3", "a4"]
[brackets]
"[a1,a2]" = "a3"
"[a1,a3]" = "a4"
"[a2,a3]" = "a4"
[system]
state = ["x1", "x2", "theta"]
fields = [["1", "0", "-x2^2"], ["0", "1", "x1^2"]]
"#;

    #[test]
    fn the_design_example_parses() {
        let s = Spec::parse(RIGID, "rb.toml").unwrap();
        assert_eq!(s.name, "planar rigid body with two oscillators");
        assert_eq!(s.algebra.unwrap(), crate::catalogue::rigid_body());
        let sys = s.system.unwrap();
        assert_eq!(sys.state, ["x1", "x2", "theta"]);
        assert_eq!(sys.fields[1][2].to_string(), "x1^2");
    }

    fn err(text: &str) -> String {
        Spec::parse(text, "f.toml").unwrap_err().to_string()
    }

    #[test]
    fn errors_have_line_column_and_text() {
        let e = err("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a +* b\"\n");
        assert!(e.starts_with("f.toml:3:15:"), "{e}");
        let e = err("basis = [\"a\", \"b\"]\n[brackets]\n\"[a b]\" = \"a\"\n");
        assert!(
            e.starts_with("f.toml:3:1:") && e.contains("malformed bracket"),
            "{e}"
        );
        let e = err("basis = [\"a\", \"a\"]\n");
        assert!(e.starts_with("f.toml:1:15:") && e.contains("twice"), "{e}");
        let e = err("basis = []\n");
        assert!(e.contains("empty"), "{e}");
        let e = err("basis = [\"a\",\n");
        assert!(e.contains("TOML syntax error"), "{e}");
        let e = err("basiz = [\"a\"]\n");
        assert!(e.contains("unknown key 'basiz'"), "{e}");
        let e = err("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a\"\n\"[b,a]\" = \"a\"\n");
        assert!(
            e.starts_with("f.toml:4:1:") && e.contains("inconsistent"),
            "{e}"
        );
        let e = err(
            "basis = [\"x\", \"y\", \"z\"]\n[brackets]\n\"[x,y]\" = \"z\"\n\"[y,z]\" = \"x\"\n\"[z,x]\" = \"z\"\n",
        );
        assert!(e.contains("Jacobi") && e.contains("(x, y, z)"), "{e}");
        let e = err("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a*b\"\n");
        assert!(e.contains("not a linear combination"), "{e}");
        let e = err("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = 3\n");
        assert!(e.contains("must be a string"), "{e}");
        let e = err("name = \"x\"\n");
        assert!(e.contains("neither"), "{e}");
        let e = err("[brackets]\n\"[a,b]\" = \"a\"\n");
        assert!(e.contains("needs a basis"), "{e}");
    }

    #[test]
    fn system_errors() {
        let e = err("[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"0\"], [\"0\"]]\n");
        assert!(
            e.starts_with("f.toml:3:23:") && e.contains("field 2 has 1 components"),
            "{e}"
        );
        let e = err("[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"z\"]]\n");
        assert!(
            e.starts_with("f.toml:3:18:") && e.contains("unknown name"),
            "{e}"
        );
        let e = err("[system]\nfields = [[\"1\"]]\n");
        assert!(e.contains("needs state"), "{e}");
        let e = err("[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"log(x)\"]]\n");
        assert!(
            e.starts_with("f.toml:3:18:") && e.contains("unknown function"),
            "{e}"
        );
        let e = err("[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"sin(x*y)\"]]\n");
        assert!(
            e.starts_with("f.toml:3:22:") && e.contains("not linear"),
            "{e}"
        );
        let e = err(
            "[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"x/(sin(y)^2 + cos(y)^2 - 1)\"]]\n",
        );
        assert!(
            e.starts_with("f.toml:3:20:") && e.contains("identically zero"),
            "{e}"
        );
    }

    #[test]
    fn parameters_need_values() {
        let text = "[system]\nstate = [\"x\", \"th\"]\nparameters = [\"l\"]\nfields = [[\"cos(th)\", \"tan(th)/l\"]]\n";
        let sys = Spec::parse(text, "car.toml").unwrap().system.unwrap();
        let e = sys.fields_with(&[]).unwrap_err();
        assert!(
            matches!(
                &e,
                Error::Spec {
                    line: 3,
                    column: 15,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("'l' has no value"), "{e}");
        let f = sys.fields_with(&[("l".into(), Rational::from(2))]).unwrap();
        assert_eq!(f[0][1], Expr::parse("tan(th)/2").unwrap());
        assert!(sys.fields_with(&[("m".into(), Rational::ONE)]).is_err());
        assert!(matches!(
            sys.fields_with(&[("l".into(), Rational::ZERO)]),
            Err(Error::DivisionByZero { .. })
        ));
        let text =
            "[system]\nstate = [\"x\"]\nparameters = { a = \"1/2\" }\nfields = [[\"a*x\"]]\n";
        let sys = Spec::parse(text, "a.toml").unwrap().system.unwrap();
        assert_eq!(
            sys.fields_with(&[]).unwrap()[0][0],
            Expr::parse("x/2").unwrap()
        );
    }

    const CAR: &str = r#"name = "car"
[system]
state = ["x", "y", "theta", "phi"]
inputs = ["v", "w"]
periodic = ["theta"]
fields = [["1", "tan(theta)", "tan(phi)*sec(theta)/l", "0"], ["0", "0", "0", "1"]]
[system.domain]
phi = [-1.5, 1.5]
[system.parameters]
l = 2.7
[lie_form]
state = ["z1", "z2", "z3", "z4"]
coordinates = ["x", "tan(phi)*sec(theta)^3/l", "tan(theta)", "y"]
fields = [["1", "0", "z2", "z3"], ["0", "1", "0", "0"]]
inverse = ["z1", "z4", "atan(z3)", "atan(l*z2/(1 + z3^2)^(3/2))"]
"#;

    #[test]
    fn a_control_system_with_its_lie_form() {
        let s = Spec::parse(CAR, "car.toml").unwrap();
        let sys = s.system.unwrap();
        assert_eq!(sys.inputs, ["v", "w"]);
        assert_eq!(sys.periodic, [2]);
        assert_eq!(
            sys.domain,
            [SpecInterval {
                coordinate: 3,
                lower: -1.5,
                upper: 1.5
            }]
        );
        assert_eq!(sys.parameters[0].value, Some(Rational::new(27, 10)));
        let lf = s.lie_form.unwrap();
        assert_eq!(lf.state, ["z1", "z2", "z3", "z4"]);
        assert_eq!(lf.fields[0][2], Expr::parse("z2").unwrap());
        assert!(lf.feedback.is_none());
        assert_eq!(lf.place, ("car.toml".to_string(), 11, 2));
        let inv = lf.inverse.unwrap();
        let z = [
            Var::new("z1"),
            Var::new("z2"),
            Var::new("z3"),
            Var::new("z4"),
            Var::new("l"),
        ];
        assert!(
            (inv[3].eval(&z, &[0.0, 1.0, 0.0, 0.0, 1.0]) - std::f64::consts::FRAC_PI_4).abs()
                < 1e-15
        );
        // Default input names.
        let t = "[system]\nstate = [\"x\"]\nfields = [[\"1\"], [\"x\"]]\n";
        assert_eq!(
            Spec::parse(t, "f").unwrap().system.unwrap().inputs,
            ["u1", "u2"]
        );
    }

    #[test]
    fn control_system_errors_name_the_place() {
        let cases = [
            (
                "inputs = [\"v\", \"w\"]",
                "inputs = [\"v\"]",
                "4:10:",
                "inputs has 1 names",
            ),
            (
                "periodic = [\"theta\"]",
                "periodic = [\"psi\"]",
                "5:13:",
                "'psi' in periodic is not a state",
            ),
            ("phi = [-1.5, 1.5]", "phi = [1.5, -1.5]", "8:7:", "empty"),
            (
                "phi = [-1.5, 1.5]",
                "phi = [-1.5]",
                "8:7:",
                "[lower, upper]",
            ),
            (
                "phi = [-1.5, 1.5]",
                "psi = [-1.5, 1.5]",
                "8:1:",
                "'psi' in [system.domain]",
            ),
            (
                "phi = [-1.5, 1.5]",
                "phi = [\"a\", 1]",
                "8:8:",
                "finite number",
            ),
            ("l = 2.7", "l = true", "10:5:", "must be a string"),
            (
                "state = [\"z1\", \"z2\", \"z3\", \"z4\"]",
                "state = [\"z1\", \"z2\"]",
                "12:9:",
                "lie_form state has 2",
            ),
            (
                "state = [\"z1\", \"z2\", \"z3\", \"z4\"]",
                "state = [\"z1\", \"l\", \"z3\", \"z4\"]",
                "12:16:",
                "both a lie_form coordinate and a parameter",
            ),
            (
                "\"tan(theta)\", \"y\"]",
                "\"tan(theta)\", \"z1\"]",
                "13:63:",
                "in coordinates entry 4: unknown name",
            ),
            (
                "\"tan(theta)\", \"y\"]",
                "\"tan(theta)\"]",
                "13:15:",
                "coordinates has 3 entries",
            ),
            (
                "[\"1\", \"0\", \"z2\", \"z3\"]",
                "[\"1\", \"0\", \"z2\", \"x\"]",
                "14:29:",
                "in lie_form field 1 entry 4: unknown name",
            ),
            (
                "\"atan(z3)\"",
                "\"atan(z3\"",
                "15:32:",
                "in inverse entry 3",
            ),
            (
                "inverse =",
                "feedback = [[\"1\"]]\ninverse =",
                "15:12:",
                "feedback has 1 rows but the [system] has 2 inputs",
            ),
            (
                "inverse =",
                "feedback = [[\"1\"], [\"2\"]]\ninverse =",
                "15:13:",
                "feedback row 1 has 1 entries but the lie_form has 2 fields",
            ),
            (
                "inverse =",
                "invers =",
                "15:1:",
                "unknown key 'invers' in [lie_form]",
            ),
            ("coordinates =", "coordinatez =", "13:1:", "unknown key"),
        ];
        let mut bad = Vec::new();
        for (from, to, at, msg) in cases {
            assert!(CAR.contains(from), "{from}");
            let e = err(&CAR.replacen(from, to, 1));
            if !(e.starts_with(&format!("f.toml:{at}")) && e.contains(msg)) {
                bad.push(format!("{to}: {e}"));
            }
        }
        assert!(bad.is_empty(), "{bad:#?}");
        let e = err("[lie_form]\nstate = [\"z\"]\n");
        assert!(e.contains("needs a [system]"), "{e}");
        let e = err(&CAR.replace(
            "coordinates = [\"x\", \"tan(phi)*sec(theta)^3/l\", \"tan(theta)\", \"y\"]\n",
            "",
        ));
        assert!(
            e.starts_with("f.toml:11:2:") && e.contains("needs coordinates"),
            "{e}"
        );
    }

    #[test]
    fn parameter_values_and_assignments() {
        assert_eq!(
            SpecParameter::parse_value(" -0.25 "),
            Some(Rational::new(-1, 4))
        );
        assert_eq!(SpecParameter::parse_value("3"), Some(Rational::from(3)));
        assert_eq!(SpecParameter::parse_value("1.2.3"), None);
        assert_eq!(SpecParameter::parse_value("."), None);
        assert_eq!(SpecParameter::parse_value("-x.5"), None);
        let e = SpecParameter::parse_assignment("2l=1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a parameter name"), "{e}");
        let e = SpecParameter::parse_assignment("l=")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a number"), "{e}");
    }

    #[test]
    fn missing_file() {
        let e = Spec::from_file(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(e.to_string().contains("/nonexistent/x.toml"));
    }
}
