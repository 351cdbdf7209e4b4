//! Structure theory: derived, lower and upper central series, centre,
//! nilpotency, solvability and step.
//!
//! With `g^(0) = g`, `g^(k+1) = [g^(k), g^(k)]` (derived series) and
//! `g_1 = g`, `g_(k+1) = [g, g_k]` (lower central series), `g` is
//! *solvable* when the derived series reaches `0` and *nilpotent* when the
//! lower central series does; the *step* is the `s` with `g_s != 0 =
//! g_(s+1)`. The upper central series is `z_0 = 0`, `z_(k+1) = {x : [x, g]
//! ⊂ z_k}`; `z_1` is the centre. The paper's examples `g_4` and
//! `\bar g_4` are nilpotent of step 3 with one-dimensional centre `<a_4>`
//! (Section 4).
//!
//! Each series is returned up to the first term that repeats (which is
//! not repeated): `h(3)` has derived series `[3, 1, 0]`, `sl(2)` has `[3]`.
//!
//! # Examples
//!
//! ```
//! use lie_core::catalogue;
//!
//! let g = catalogue::chained(5).unwrap();
//! assert_eq!(g.lower_central_series().iter().map(|s| s.dim()).collect::<Vec<_>>(), vec![5, 3, 2, 1, 0]);
//! assert_eq!(g.step(), Some(4));
//! assert_eq!(g.center().dim(), 1);
//! ```

use std::collections::BTreeMap;

use crate::LieAlgebra;
use crate::Rational;
use crate::Subspace;

impl LieAlgebra {
    /// The span of all brackets `[u, w]`, `u` in `a`, `w` in `b`.
    ///
    /// Sparse throughout: for each `w` of `b`'s basis, the non-zero
    /// `[a_i, w] = -sum_j w_j [a_j, a_i]` come from the rows of the support
    /// of `w`; then `[u, w] = sum_i u_i [a_i, w]` runs over the `i` where
    /// both are non-zero (an index from the coordinates of `a`'s basis).
    /// The cost is the number of non-zero structure constants met, not
    /// `dim a * dim b * n`.
    pub fn bracket_span(&self, a: &Subspace, b: &Subspace) -> Subspace {
        // by_coordinate[i]: the basis vectors r of `a` with u_r[i] != 0.
        let mut by_coordinate: BTreeMap<usize, Vec<(usize, &Rational)>> = BTreeMap::new();
        for (r, u) in a.sparse_basis().iter().enumerate() {
            for (i, ui) in u {
                by_coordinate.entry(*i).or_default().push((r, ui));
            }
        }
        let mut vectors = Vec::new();
        for w in b.sparse_basis() {
            // ad_w: i -> the entries of [a_i, w].
            let mut ad_w: BTreeMap<usize, Vec<(usize, Rational)>> = BTreeMap::new();
            for (j, wj) in w {
                for (i, entries) in self.row(*j) {
                    let col = ad_w.entry(*i).or_default();
                    col.extend(entries.iter().map(|(k, c, _)| (*k, -&(c * wj))));
                }
            }
            // [u_r, w] = sum_i u_r[i] [a_i, w].
            let mut pairs: BTreeMap<usize, Vec<(usize, Rational)>> = BTreeMap::new();
            for (i, col) in &ad_w {
                for (r, ui) in by_coordinate.get(i).into_iter().flatten() {
                    let out = pairs.entry(*r).or_default();
                    out.extend(col.iter().map(|(k, c)| (*k, *ui * c)));
                }
            }
            vectors.extend(pairs.into_values());
        }
        Subspace::span_sparse(self.dim(), vectors)
    }

    /// The whole algebra as a subspace.
    pub fn full(&self) -> Subspace {
        Subspace::full(self.dim())
    }

    /// The derived series `g ⊃ [g,g] ⊃ ...`, up to the first repeat.
    pub fn derived_series(&self) -> Vec<Subspace> {
        iterate(self.full(), |s| self.bracket_span(s, s))
    }

    /// The lower central series `g ⊃ [g,g] ⊃ [g,[g,g]] ⊃ ...`, up to the
    /// first repeat.
    pub fn lower_central_series(&self) -> Vec<Subspace> {
        let g = self.full();
        iterate(g.clone(), |s| self.bracket_span(&g, s))
    }

    /// The upper central series `0 ⊂ z(g) ⊂ ...`, up to the first repeat.
    pub fn upper_central_series(&self) -> Vec<Subspace> {
        iterate(Subspace::zero(self.dim()), |z| self.centralizer_modulo(z))
    }

    /// `{x : [x, a_j] ∈ z for all j}`: the kernel of the linear map
    /// `x -> (z.reduce([x, a_j]))_j`, one row per `(j, component k)`, column
    /// `i`; only non-zero brackets contribute, and the kernel is the
    /// annihilator of those rows (columns in no row are free).
    fn centralizer_modulo(&self, z: &Subspace) -> Subspace {
        let mut by_row: BTreeMap<(usize, usize), Vec<(usize, Rational)>> = BTreeMap::new();
        for i in 0..self.dim() {
            for (j, entries) in self.row(i) {
                let bracket: Vec<(usize, Rational)> =
                    entries.iter().map(|(k, c, _)| (*k, c.clone())).collect();
                for (k, c) in z.reduce_sparse(&bracket) {
                    by_row.entry((*j, k)).or_default().push((i, c));
                }
            }
        }
        Subspace::span_sparse(self.dim(), by_row.into_values().collect()).annihilator()
    }

    /// The centre `{x : [x, g] = 0}`.
    pub fn center(&self) -> Subspace {
        self.centralizer_modulo(&Subspace::zero(self.dim()))
    }

    /// Whether the lower central series reaches `0`.
    pub fn is_nilpotent(&self) -> bool {
        self.lower_central_series()
            .last()
            .is_some_and(|s| s.dim() == 0)
    }

    /// Whether the derived series reaches `0`.
    pub fn is_solvable(&self) -> bool {
        self.derived_series().last().is_some_and(|s| s.dim() == 0)
    }

    /// Whether all brackets vanish.
    pub fn is_abelian(&self) -> bool {
        self.nonzero_brackets().is_empty()
    }

    /// The nilpotency step `s` (`g_s != 0 = g_(s+1)`), or `None` if the
    /// algebra is not nilpotent. Abelian algebras have step 1.
    pub fn step(&self) -> Option<usize> {
        let lcs = self.lower_central_series();
        if lcs.last().is_some_and(|s| s.dim() == 0) {
            Some(lcs.len() - 1)
        } else {
            None
        }
    }
}

fn iterate(start: Subspace, next: impl Fn(&Subspace) -> Subspace) -> Vec<Subspace> {
    let mut out = vec![start];
    loop {
        let s = next(out.last().expect("non-empty"));
        if &s == out.last().expect("non-empty") {
            return out;
        }
        out.push(s);
    }
}

#[cfg(test)]
mod tests {
    use crate::catalogue;

    fn dims(v: &[crate::Subspace]) -> Vec<usize> {
        v.iter().map(|s| s.dim()).collect()
    }

    #[test]
    fn heisenberg() {
        let h = catalogue::heisenberg();
        assert_eq!(dims(&h.derived_series()), vec![3, 1, 0]);
        assert_eq!(dims(&h.lower_central_series()), vec![3, 1, 0]);
        assert_eq!(dims(&h.upper_central_series()), vec![0, 1, 3]);
        assert_eq!(h.step(), Some(2));
    }

    #[test]
    fn semisimple_and_solvable() {
        let sl2 = catalogue::sl2();
        assert_eq!(dims(&sl2.derived_series()), vec![3]);
        assert!(!sl2.is_solvable() && !sl2.is_nilpotent());
        assert_eq!(sl2.center().dim(), 0);
        let se2 = catalogue::se2();
        assert_eq!(dims(&se2.derived_series()), vec![3, 2, 0]);
        assert_eq!(dims(&se2.lower_central_series()), vec![3, 2]);
        assert!(se2.is_solvable() && !se2.is_nilpotent());
        assert_eq!(se2.step(), None);
    }
}
