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

mod system;

use crate::Error;
use crate::LieAlgebra;
use crate::Var;
use crate::parse_poly;
use crate::poly::is_identifier;
use std::ops::Range;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

pub use system::{LieFormSpec, SpecInterval, SpecParameter, SystemSpec};
use system::{parse_lie_form, parse_system};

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
        // The message may quote the input (a key, a name): a huge one is
        // cut short, as the text is when displayed.
        let message = message.into();
        Error::Spec {
            file: self.file.to_string(),
            line,
            column,
            text,
            message: crate::capped_message(&message).into_owned(),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Expr, Rational};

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
        let x = [Var::new("x1"), Var::new("x2"), Var::new("theta")];
        assert_eq!(sys.written_fields[1][2].eval(&x, &[3.0, 0.0, 0.0]), 9.0);
        assert_eq!(sys.written_fields.len(), 2);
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
        assert!(lf.feedback.is_none() && lf.written_feedback.is_none());
        // The coordinates as written: sec(theta)^3 tan(phi) / l.
        let x = [
            Var::new("x"),
            Var::new("y"),
            Var::new("theta"),
            Var::new("phi"),
            Var::new("l"),
        ];
        let f2 = lf.written_coordinates[1].eval(&x, &[0.0, 0.0, 0.0, 1e-300, 2.0]);
        assert_eq!(f2, 5e-301);
        let with = Spec::parse(
            &CAR.replace("inverse =", "feedback = [[\"1\", \"0\"], [\"-3*sin(phi)^2*sec(theta)^2*sin(theta)/l\", \"l*cos(theta)^3*cos(phi)^2\"]]\ninverse ="),
            "car.toml",
        )
        .unwrap()
        .lie_form
        .unwrap();
        let w = with.written_feedback.unwrap();
        assert_eq!(w[1][1].eval(&x, &[0.0, 0.0, 0.0, 0.0, 2.0]), 2.0);
        assert_eq!(
            with.feedback.unwrap()[1][1].to_string(),
            "cos(phi)^2*cos(theta)^3*l"
        );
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
