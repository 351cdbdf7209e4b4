//! Subalgebras, ideals and quotient algebras.
//!
//! A subspace `h ⊂ g` is a *subalgebra* when `[h, h] ⊂ h` and an *ideal*
//! when `[g, h] ⊂ h`. For an ideal `i`, the quotient `g / i` has as basis
//! the classes of the basis elements of `g` that complete an echelon basis
//! of `i` (the non-pivot elements, in basis order, keeping their names),
//! and `[x + i, y + i] = [x, y] + i`. The paper uses the quotient by the
//! centre in both examples: `g_4 / z ≅ h(3)` and `\bar g_4 / z ≅ h(3)`
//! (Section 4), which is how the reduction to a Brockett system on `H(3)`
//! arises.
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//!
//! let g4 = catalogue::rigid_body();
//! let h3 = g4.quotient(&g4.center()).unwrap();
//! assert_eq!(h3.basis(), ["a1", "a2", "a3"]);
//! assert_eq!(h3.format_element(&h3.bracket_basis(0, 1)), "a3");
//! assert!(h3.nonzero_brackets().len() == 1);
//! ```

use crate::Error;
use crate::LieAlgebra;
use crate::Rational;
use crate::Subspace;

impl LieAlgebra {
    /// The span of the given elements, as a subspace of the algebra.
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if a vector has the wrong length.
    pub fn subspace(&self, elements: &[Vec<Rational>]) -> Result<Subspace, Error> {
        if let Some(v) = elements.iter().find(|v| v.len() != self.dim()) {
            return Err(Error::Dimension {
                what: "a vector".into(),
                expected: self.dim(),
                got: v.len(),
            });
        }
        Ok(Subspace::span(self.dim(), elements))
    }

    /// The span of the named basis elements.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownBasisName`].
    pub fn span_of_names(&self, names: &[&str]) -> Result<Subspace, Error> {
        let idx = names
            .iter()
            .map(|n| self.index_of(n))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Subspace::coordinate(self.dim(), &idx))
    }

    /// Checks `[h, h] ⊂ h`.
    ///
    /// # Errors
    ///
    /// [`Error::NotSubalgebra`] naming a bracket that leaves `h`.
    pub fn check_subalgebra(&self, h: &Subspace) -> Result<(), Error> {
        // At the cost of the structure constants met (the span of the
        // brackets, then its reduction by h); the pairs are searched only
        // to name the one that leaves h.
        if self.bracket_span(h, h).is_subspace_of(h) {
            return Ok(());
        }
        let b = h.sparse_basis();
        for (i, u) in b.iter().enumerate() {
            for w in &b[i + 1..] {
                let br = self.bracket_sparse(u, w)?;
                if !h.reduce_sparse(&br).is_empty() {
                    return Err(Error::NotSubalgebra {
                        left: self.format_sparse(u),
                        right: self.format_sparse(w),
                        value: self.format_sparse(&br),
                    });
                }
            }
        }
        unreachable!("a bracket of basis vectors leaves h when their span does")
    }

    /// A sparse element in the basis names.
    fn format_sparse(&self, v: &[(usize, Rational)]) -> String {
        let mut d = vec![Rational::ZERO; self.dim()];
        for (i, c) in v {
            d[*i] = c.clone();
        }
        self.format_element(&d)
    }

    /// Whether `h` is a subalgebra.
    pub fn is_subalgebra(&self, h: &Subspace) -> bool {
        self.check_subalgebra(h).is_ok()
    }

    /// Checks `[g, h] ⊂ h`.
    ///
    /// # Errors
    ///
    /// [`Error::NotIdeal`] naming a bracket that leaves `h`.
    pub fn check_ideal(&self, h: &Subspace) -> Result<(), Error> {
        // As for check_subalgebra: the span of [g, h] first.
        if self.bracket_span(&self.full(), h).is_subspace_of(h) {
            return Ok(());
        }
        for i in 0..self.dim() {
            let e = [(i, Rational::ONE)];
            for w in h.sparse_basis() {
                let br = self.bracket_sparse(&e, w)?;
                if !h.reduce_sparse(&br).is_empty() {
                    return Err(Error::NotIdeal {
                        element: self.basis()[i].clone(),
                        member: self.format_sparse(w),
                        value: self.format_sparse(&br),
                    });
                }
            }
        }
        unreachable!("a bracket with a basis vector leaves h when their span does")
    }

    /// Whether `h` is an ideal.
    pub fn is_ideal(&self, h: &Subspace) -> bool {
        self.check_ideal(h).is_ok()
    }

    /// The quotient algebra `g / ideal` (see the module docs for its basis).
    ///
    /// # Errors
    ///
    /// [`Error::NotIdeal`] if `ideal` is not an ideal; [`Error::EmptyBasis`]
    /// if it is the whole algebra.
    pub fn quotient(&self, ideal: &Subspace) -> Result<LieAlgebra, Error> {
        self.check_ideal(ideal)?;
        let keep = ideal.complement_indices();
        if keep.is_empty() {
            return Err(Error::EmptyBasis);
        }
        let names: Vec<&str> = keep.iter().map(|&i| self.basis()[i].as_str()).collect();
        // [a_i, a_j] modulo the ideal, over the non-zero brackets only: the
        // echelon remainder vanishes on pivot columns, so its complement
        // coordinates are exact.
        let position = |k: usize| keep.binary_search(&k).ok();
        let mut brackets = Vec::new();
        for (p, &i) in keep.iter().enumerate() {
            for (j, entries) in self.row(i) {
                let Some(q) = position(*j).filter(|&q| q > p) else {
                    continue;
                };
                let bracket: Vec<(usize, Rational)> =
                    entries.iter().map(|(k, c, _)| (*k, c.clone())).collect();
                let r = ideal.reduce_sparse(&bracket);
                if r.is_empty() {
                    continue;
                }
                let mut v = vec![Rational::ZERO; keep.len()];
                for (k, c) in r {
                    v[position(k).expect("a non-pivot column")] = c;
                }
                brackets.push((p, q, v));
            }
        }
        LieAlgebra::from_brackets(&format!("{} / ideal", self.name()), &names, &brackets)
    }
}

#[cfg(test)]
mod tests {
    use crate::{Error, catalogue};

    #[test]
    fn ideals_and_subalgebras() {
        let g4 = catalogue::rigid_body();
        let a4 = g4.span_of_names(&["a4"]).unwrap();
        assert!(g4.is_ideal(&a4));
        let a1 = g4.span_of_names(&["a1"]).unwrap();
        assert!(g4.is_subalgebra(&a1));
        assert!(!g4.is_ideal(&a1));
        let a12 = g4.span_of_names(&["a1", "a2"]).unwrap();
        let e = g4.check_subalgebra(&a12).unwrap_err();
        assert!(
            matches!(&e, Error::NotSubalgebra { value, .. } if value == "a3"),
            "{e}"
        );
        let e = g4.quotient(&a1).unwrap_err();
        assert!(matches!(e, Error::NotIdeal { .. }), "{e}");
        assert!(g4.quotient(&g4.full()).is_err());
        assert!(g4.span_of_names(&["b"]).is_err());
    }
}
