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
use crate::{Expr, Rational, parse_expr, parse_poly};

/// A parsed and validated spec file.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The `name` entry (or the file name).
    pub name: String,
    /// The algebra of `basis` and `[brackets]`, if given.
    pub algebra: Option<LieAlgebra>,
    /// The `[system]` table, if given.
    pub system: Option<SystemSpec>,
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
        self.fields
            .iter()
            .map(|f| f.iter().map(|c| c.substitute_rationals(&map)).collect())
            .collect()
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
        for (k, v) in doc.get_ref().iter() {
            match k.get_ref().as_ref() {
                "name" => name = Some(src.string(v, "name")?.to_string()),
                "basis" => basis = Some((src.names(v, "basis")?, v.span())),
                "brackets" => brackets = Some((k, v)),
                "system" => system = Some(v),
                other => {
                    return Err(src.err(
                        k.span(),
                        format!("unknown key '{other}' (expected name, basis, brackets or system)"),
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
    for (k, val) in t.iter() {
        match k.get_ref().as_ref() {
            "state" => state = Some(src.names(val, "state")?),
            "fields" => fields = Some(val),
            "parameters" => parameters = parse_parameters(src, val)?,
            other => {
                return Err(src.err(
                    k.span(),
                    format!(
                        "unknown key '{other}' in [system] (expected state, fields or parameters)"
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
    Ok(SystemSpec {
        state,
        fields,
        parameters,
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
                let text = src.string(val, &format!("the value of the parameter {name}"))?;
                let p = parse_poly(text, Some(&[])).map_err(|e| {
                    src.err_in_string(
                        val.span(),
                        e.column,
                        format!("in the value of {name}: {}", e.message),
                    )
                })?;
                let value = p.as_constant().ok_or_else(|| {
                    src.err(val.span(), format!("the value of {name} must be a number"))
                })?;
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

    #[test]
    fn missing_file() {
        let e = Spec::from_file(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(e.to_string().contains("/nonexistent/x.toml"));
    }
}
