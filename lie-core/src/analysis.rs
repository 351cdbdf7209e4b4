//! A summary of an algebra's structure, as printed by `lie algebra`.
//!
//! [`Analysis::of`] computes, exactly, everything the command-line contract
//! of `lie algebra` reports: dimension, basis, non-zero brackets, whether
//! the algebra is nilpotent or solvable, its step, a basis of the centre and
//! the dimensions of the derived, lower and upper central series; also the
//! Killing form. Serialising it with serde gives the JSON fields of the
//! design (`dim`, `basis`, `brackets`, `nilpotent`, `solvable`, `step`,
//! `center`, `derived_series`, `lower_central_series`, plus
//! `upper_central_series` and `killing_form`).
//!
//! # Examples
//!
//! ```
//! use lie_core::{Analysis, catalogue};
//!
//! let a = Analysis::of(&catalogue::rigid_body());
//! assert_eq!(a.center, vec!["a4"]);
//! assert_eq!(a.lower_central_series, vec![4, 2, 1, 0]);
//! assert_eq!(a.brackets[0].value, "a3");
//! ```

use serde::Serialize;

use crate::algebra::LieAlgebra;

/// One non-zero bracket `[left, right] = value`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct BracketEntry {
    /// The left basis element.
    pub left: String,
    /// The right basis element.
    pub right: String,
    /// The bracket, as an expression in the basis names.
    pub value: String,
}

/// The structure of an algebra (see the module docs).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Analysis {
    /// The algebra's name.
    pub name: String,
    /// The dimension.
    pub dim: usize,
    /// The basis names.
    pub basis: Vec<String>,
    /// The non-zero brackets `[a_i, a_j]`, `i < j`.
    pub brackets: Vec<BracketEntry>,
    /// Whether the algebra is nilpotent.
    pub nilpotent: bool,
    /// Whether the algebra is solvable.
    pub solvable: bool,
    /// The nilpotency step (`None` if not nilpotent).
    pub step: Option<usize>,
    /// A basis of the centre, as expressions in the basis names.
    pub center: Vec<String>,
    /// Dimensions of the derived series.
    pub derived_series: Vec<usize>,
    /// Dimensions of the lower central series.
    pub lower_central_series: Vec<usize>,
    /// Dimensions of the upper central series.
    pub upper_central_series: Vec<usize>,
    /// The Killing form, entries as expressions (rationals).
    pub killing_form: Vec<Vec<String>>,
}

impl Analysis {
    /// Analyses `g`.
    pub fn of(g: &LieAlgebra) -> Analysis {
        let dims = |v: Vec<crate::Subspace>| v.iter().map(|s| s.dim()).collect::<Vec<_>>();
        let lcs = dims(g.lower_central_series());
        let derived = dims(g.derived_series());
        let nilpotent = lcs.last() == Some(&0);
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
            nilpotent,
            solvable: derived.last() == Some(&0),
            step: nilpotent.then(|| lcs.len() - 1),
            center: g
                .center()
                .basis()
                .iter()
                .map(|v| g.format_element(v))
                .collect(),
            derived_series: derived,
            lower_central_series: lcs,
            upper_central_series: dims(g.upper_central_series()),
            killing_form: g
                .killing_form()
                .iter()
                .map(|r| r.iter().map(|c| c.to_string()).collect())
                .collect(),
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
