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

use crate::LieAlgebra;
use crate::Rational;
use crate::Subspace;
use crate::linalg::kernel;

impl LieAlgebra {
    /// The span of all brackets `[u, w]`, `u` in `a`, `w` in `b`.
    pub fn bracket_span(&self, a: &Subspace, b: &Subspace) -> Subspace {
        // Sparse: ad(u) as its non-zero columns j -> [u, a_j], then
        // [u, w] = sum_j w_j [u, a_j] over those columns only.
        let n = self.dim();
        let mut v = Vec::new();
        for u in a.basis() {
            let cols = self.ad_columns(u);
            if cols.is_empty() {
                continue;
            }
            for w in b.basis() {
                // Allocated on the first contribution only: most pairs of
                // sparse vectors bracket to zero.
                let mut br: Option<Vec<Rational>> = None;
                for (j, col) in &cols {
                    let wj = &w[*j];
                    if wj.is_zero() {
                        continue;
                    }
                    let br = br.get_or_insert_with(|| vec![Rational::ZERO; n]);
                    for (k, c) in col {
                        br[*k] = &br[*k] + &(c * wj);
                    }
                }
                if let Some(br) = br.filter(|br| br.iter().any(|c| !c.is_zero())) {
                    v.push(br);
                }
            }
        }
        Subspace::span(n, &v)
    }

    /// The non-zero columns of `ad(u)`: `(j, the non-zero (k, [u, a_j]_k))`.
    fn ad_columns(&self, u: &[Rational]) -> Vec<(usize, Vec<(usize, Rational)>)> {
        use std::collections::BTreeMap;
        // Accumulated sparsely: the cost is the number of non-zero entries
        // of the rows of the support of `u`.
        let mut cols: BTreeMap<usize, BTreeMap<usize, Rational>> = BTreeMap::new();
        for (i, ui) in u.iter().enumerate() {
            if ui.is_zero() {
                continue;
            }
            for (j, entries) in self.row(i) {
                let col = cols.entry(*j).or_default();
                for (k, c, _) in entries {
                    let x = col.entry(*k).or_insert(Rational::ZERO);
                    *x = &*x + &(c * ui);
                }
            }
        }
        cols.into_iter()
            .map(|(j, col)| {
                (
                    j,
                    col.into_iter()
                        .filter(|(_, c)| !c.is_zero())
                        .collect::<Vec<_>>(),
                )
            })
            .filter(|(_, nz)| !nz.is_empty())
            .collect()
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

    /// `{x : [x, a_j] ∈ z for all j}`.
    fn centralizer_modulo(&self, z: &Subspace) -> Subspace {
        let n = self.dim();
        // The linear map x -> (z.reduce([x, a_j]))_j, one row per
        // (j, component k), column i; only non-zero brackets contribute.
        // Columns that appear in no row are free: their unit vectors are in
        // the kernel without elimination.
        let mut by_row: std::collections::BTreeMap<(usize, usize), Vec<(usize, Rational)>> =
            std::collections::BTreeMap::new();
        for i in 0..n {
            for (j, _) in self.row(i) {
                let r = z.reduce(&self.bracket_basis(i, *j));
                for (k, c) in r.into_iter().enumerate() {
                    if !c.is_zero() {
                        by_row.entry((*j, k)).or_default().push((i, c));
                    }
                }
            }
        }
        let mut involved: Vec<usize> = by_row.values().flatten().map(|(i, _)| *i).collect();
        involved.sort_unstable();
        involved.dedup();
        let pos = |i: usize| involved.binary_search(&i).expect("involved");
        let m = involved.len();
        let rows: Vec<Vec<Rational>> = by_row
            .values()
            .map(|entries| {
                let mut row = vec![Rational::ZERO; m];
                for (i, c) in entries {
                    row[pos(*i)] = c.clone();
                }
                row
            })
            .collect();
        let mut basis: Vec<Vec<Rational>> = kernel(&rows, m)
            .into_iter()
            .map(|x| {
                let mut full = vec![Rational::ZERO; n];
                for (p, c) in x.into_iter().enumerate() {
                    full[involved[p]] = c;
                }
                full
            })
            .collect();
        let free: Vec<usize> = (0..n)
            .filter(|i| involved.binary_search(i).is_err())
            .collect();
        if basis.is_empty() {
            return Subspace::coordinate(n, &free);
        }
        basis.extend(free.iter().map(|&i| crate::linalg::unit(n, i)));
        Subspace::span(n, &basis)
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
