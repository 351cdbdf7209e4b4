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
use crate::Poly;
use crate::Var;
use crate::parse_poly;
use crate::poly::is_identifier;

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

/// The `[system]` table of a spec: polynomial input fields `X_1..X_r` on a
/// state space with named coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    /// The state coordinate names.
    pub state: Vec<String>,
    /// `fields[a][i]` is the component `X_a^i` (along `state[i]`).
    pub fields: Vec<Vec<Poly>>,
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
    for (k, val) in t.iter() {
        match k.get_ref().as_ref() {
            "state" => state = Some(src.names(val, "state")?),
            "fields" => fields = Some(val),
            other => {
                return Err(src.err(
                    k.span(),
                    format!("unknown key '{other}' in [system] (expected state or fields)"),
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
    let vars: Vec<Var> = state.iter().map(|s| Var::new(s)).collect();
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
            let p = parse_poly(text, Some(&vars)).map_err(|e| {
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
    Ok(SystemSpec { state, fields })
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
    }

    #[test]
    fn missing_file() {
        let e = Spec::from_file(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(e.to_string().contains("/nonexistent/x.toml"));
    }
}
