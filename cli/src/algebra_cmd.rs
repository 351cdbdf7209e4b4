//! `lie algebra ALGEBRA [--json]`, and [`Analysis`], the shape of its
//! report (also printed by `lie demo` and reused by `lie closure`).

use serde::Serialize;

use lie_core::{LieAlgebra, Subspace};

use crate::{CliError, print_json};

/// Arguments of `lie algebra`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A built-in name (heisenberg, rigid-body, kinematic-car, chained:N,
    /// free-nilpotent:G,S, se2, so3, sl2, aff1) or a TOML spec file.
    pub algebra: String,
    /// Print JSON: dim, basis, brackets, nilpotent, solvable, step, center,
    /// derived_series, lower_central_series (and more).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let g = lie_core::resolve_algebra(&args.algebra)?;
    let a = Analysis::of(&g);
    if args.json {
        print_json(&a)
    } else {
        crate::emit(&a.to_string())
    }
}

/// One non-zero bracket `[left, right] = value`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub(crate) struct BracketEntry {
    /// The left basis element.
    pub(crate) left: String,
    /// The right basis element.
    pub(crate) right: String,
    /// The bracket, as an expression in the basis names.
    pub(crate) value: String,
}

/// The structure of an algebra, as `lie algebra` reports it: dimension,
/// basis, non-zero brackets, nilpotent / solvable and step, a basis of the
/// centre, the dimensions of the derived, lower and upper central series,
/// and the Killing form. Serialised, these are the JSON fields of the
/// command-line contract (`dim`, `basis`, `brackets`, `nilpotent`,
/// `solvable`, `step`, `center`, `derived_series`, `lower_central_series`,
/// plus `upper_central_series` and `killing_form`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub(crate) struct Analysis {
    /// The algebra's name.
    pub(crate) name: String,
    /// The dimension.
    pub(crate) dim: usize,
    /// The basis names.
    pub(crate) basis: Vec<String>,
    /// The non-zero brackets `[a_i, a_j]`, `i < j`.
    pub(crate) brackets: Vec<BracketEntry>,
    /// Whether the algebra is nilpotent.
    pub(crate) nilpotent: bool,
    /// Whether the algebra is solvable.
    pub(crate) solvable: bool,
    /// The nilpotency step (`None` if not nilpotent).
    pub(crate) step: Option<usize>,
    /// A basis of the centre, as expressions in the basis names.
    pub(crate) center: Vec<String>,
    /// Dimensions of the derived series.
    pub(crate) derived_series: Vec<usize>,
    /// Dimensions of the lower central series.
    pub(crate) lower_central_series: Vec<usize>,
    /// Dimensions of the upper central series.
    pub(crate) upper_central_series: Vec<usize>,
    /// The Killing form: serialised as its `dim x dim` entries as
    /// expressions (rationals), kept by its non-zero entries.
    pub(crate) killing_form: KillingForm,
}

/// The Killing form of an [`Analysis`]: its dimension and non-zero entries,
/// written out in full (rows of rational strings) only when serialised, so
/// that the text report of a large abelian algebra does not build `dim^2`
/// strings it never prints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct KillingForm {
    dim: usize,
    entries: Vec<(usize, usize, lie_core::Rational)>,
}

impl Serialize for KillingForm {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let mut rows = serializer.serialize_seq(Some(self.dim))?;
        let mut next = self.entries.iter().peekable();
        for i in 0..self.dim {
            let mut row = vec!["0".to_string(); self.dim];
            while let Some((_, j, x)) = next.next_if(|(r, _, _)| *r == i) {
                row[*j] = x.to_string();
            }
            rows.serialize_element(&row)?;
        }
        rows.end()
    }
}

impl Analysis {
    /// Analyses `g`.
    pub(crate) fn of(g: &LieAlgebra) -> Analysis {
        let dims = |v: Vec<Subspace>| v.iter().map(|s| s.dim()).collect::<Vec<_>>();
        let step = g.step();
        Analysis {
            name: g.name().to_string(),
            dim: g.dim(),
            basis: g.basis().to_vec(),
            brackets: g
                .nonzero_brackets()
                .into_iter()
                .map(|(i, j, v)| BracketEntry {
                    left: g.basis()[i].clone(),
                    right: g.basis()[j].clone(),
                    value: g.format_element(&v),
                })
                .collect(),
            nilpotent: step.is_some(),
            solvable: g.is_solvable(),
            step,
            center: g
                .center()
                .basis()
                .iter()
                .map(|v| g.format_element(v))
                .collect(),
            derived_series: dims(g.derived_series()),
            lower_central_series: dims(g.lower_central_series()),
            upper_central_series: dims(g.upper_central_series()),
            killing_form: KillingForm {
                dim: g.dim(),
                entries: g.killing_form_entries(),
            },
        }
    }
}

impl std::fmt::Display for Analysis {
    /// A report for a person.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "algebra {} (dimension {})", self.name, self.dim)?;
        writeln!(f, "  basis: {}", self.basis.join(", "))?;
        if self.brackets.is_empty() {
            writeln!(f, "  brackets: all zero (abelian)")?;
        } else {
            writeln!(f, "  non-zero brackets:")?;
            for b in &self.brackets {
                writeln!(f, "    [{},{}] = {}", b.left, b.right, b.value)?;
            }
        }
        writeln!(
            f,
            "  nilpotent: {}{}",
            if self.nilpotent { "yes" } else { "no" },
            self.step
                .map(|s| format!(" (step {s})"))
                .unwrap_or_default()
        )?;
        writeln!(
            f,
            "  solvable: {}",
            if self.solvable { "yes" } else { "no" }
        )?;
        let c = if self.center.is_empty() {
            "0".to_string()
        } else {
            format!("<{}>", self.center.join(", "))
        };
        writeln!(f, "  center: {c}")?;
        let fmt = |v: &[usize]| {
            v.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(" > ")
        };
        writeln!(f, "  derived series dims: {}", fmt(&self.derived_series))?;
        writeln!(
            f,
            "  lower central series dims: {}",
            fmt(&self.lower_central_series)
        )?;
        writeln!(
            f,
            "  upper central series dims: {}",
            fmt(&self.upper_central_series).replace('>', "<")
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    #[test]
    fn the_killing_form_serialises_as_its_dense_matrix() {
        for g in [
            catalogue::so3(),
            catalogue::sl2(),
            catalogue::se2(),
            catalogue::rigid_body(),
            catalogue::chained(6).expect("valid"),
        ] {
            let json = serde_json::to_value(Analysis::of(&g)).expect("serialisable");
            let dense: Vec<Vec<String>> = g
                .killing_form()
                .iter()
                .map(|r| r.iter().map(ToString::to_string).collect())
                .collect();
            assert_eq!(
                json["killing_form"],
                serde_json::json!(dense),
                "{}",
                g.name()
            );
        }
    }
}
