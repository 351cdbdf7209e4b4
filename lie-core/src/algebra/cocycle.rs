//! Central extensions and their 2-cocycles with values in Q.
//!
//! A bilinear antisymmetric form `ω` on a Lie algebra `h` (trivial
//! coefficients Q) is a *2-cocycle* when
//! `ω([x, y], w) + ω([y, w], x) + ω([w, x], y) = 0`, and a *coboundary* when
//! `ω(x, y) = f([x, y])` for a linear form `f` on `h`; every coboundary is a
//! cocycle (by the Jacobi identity).
//!
//! A non-zero central element `z` of `g` makes `g` a central extension
//! `0 -> <z> -> g -> h = g / <z> -> 0`. Choosing the basis elements of `g`
//! other than the pivot of `z` as a section of `h`, every bracket splits as
//! `[x, y]_g = [x, y]_h + ω(x, y) z`, and `ω` is a 2-cocycle of `h`. Two
//! extensions of the same `h` are equivalent exactly when their cocycles
//! differ by a coboundary. The paper's two examples are both central
//! extensions of `h(3)` by `<a4>` (Section 4), whose cocycles differ by
//! `(a2, a3) -> 1`, not a coboundary: the extensions are not equivalent,
//! although the two algebras are isomorphic.
//!
//! Forms are `n x n` matrices, `form[i][j] = ω(a_i, a_j)`.
//!
//! # Examples
//!
//! ```
//! use lie_core::{Rational, catalogue, linalg};
//!
//! // h(3) is a central extension of the abelian plane by <a3>, with the
//! // symplectic cocycle: not a coboundary (an abelian algebra has none).
//! let h = catalogue::heisenberg();
//! let ext = h.central_extension_cocycle(&linalg::unit(3, 2)).unwrap();
//! assert_eq!(ext.quotient.dim(), 2);
//! assert_eq!(ext.cocycle[0][1], Rational::from(1));
//! assert!(ext.quotient.is_cocycle(&ext.cocycle).unwrap());
//! assert!(!ext.quotient.is_coboundary(&ext.cocycle).unwrap());
//!
//! // On h(3) itself, f = a3* gives the coboundary (x, y) -> f([x, y]).
//! let c = h.coboundary(&linalg::unit(3, 2)).unwrap();
//! assert!(h.is_coboundary(&c).unwrap());
//! ```

use crate::linalg::{solve_combination, unit};
use crate::{Error, LieAlgebra, Rational, Subspace};

/// A Lie algebra seen as a central extension `0 -> <z> -> g -> g / <z> ->
/// 0` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CentralExtension {
    /// The quotient `h = g / <z>`, on the basis elements of `g` other than
    /// the pivot (first non-zero coordinate) of `z`, keeping their names.
    pub quotient: LieAlgebra,
    /// The 2-cocycle on the basis of the quotient: `cocycle[p][q]` is the
    /// coefficient of `z` in `[b_p, b_q]` computed in `g`.
    pub cocycle: Vec<Vec<Rational>>,
}

impl LieAlgebra {
    /// The quotient by the central element `centre_element` and the
    /// 2-cocycle of the extension (see the module docs).
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if the vector has the wrong length,
    /// [`Error::NotCentral`] if it is zero or not central, and
    /// [`Error::EmptyBasis`] if it spans the whole (one-dimensional)
    /// algebra.
    pub fn central_extension_cocycle(
        &self,
        centre_element: &[Rational],
    ) -> Result<CentralExtension, Error> {
        let n = self.dim();
        if centre_element.len() != n {
            return Err(Error::Dimension {
                what: "a central element".into(),
                expected: n,
                got: centre_element.len(),
            });
        }
        let element = self.format_element(centre_element);
        let not_central = |reason: String| Error::NotCentral {
            element: element.clone(),
            reason,
        };
        let Some(pivot) = centre_element.iter().position(|c| !c.is_zero()) else {
            return Err(not_central("it is zero".into()));
        };
        for i in 0..n {
            let br = self.bracket(&unit(n, i), centre_element);
            if br.iter().any(|c| !c.is_zero()) {
                return Err(not_central(format!(
                    "[{}, {element}] = {}",
                    self.basis()[i],
                    self.format_element(&br)
                )));
            }
        }
        let z = Subspace::span(n, &[centre_element.to_vec()]);
        let quotient = self.quotient(&z)?;
        // In the basis {a_k : k != pivot} ∪ {z}, a_pivot = (z - sum_(k !=
        // pivot) z_k a_k) / z_pivot: the z-coefficient of sum_k c^k a_k is
        // c^pivot / z_pivot.
        let keep = z.complement_indices();
        let zp = &centre_element[pivot];
        let m = keep.len();
        let mut cocycle = vec![vec![Rational::ZERO; m]; m];
        for (p, &i) in keep.iter().enumerate() {
            for (q, &j) in keep.iter().enumerate().skip(p + 1) {
                let c = &self.structure_constant(i, j, pivot) / zp;
                cocycle[q][p] = -&c;
                cocycle[p][q] = c;
            }
        }
        Ok(CentralExtension { quotient, cocycle })
    }

    /// The coboundary `(x, y) -> f([x, y])` of the linear form `f` (its
    /// values `f[k] = f(a_k)` on the basis).
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if `f` has the wrong length.
    pub fn coboundary(&self, f: &[Rational]) -> Result<Vec<Vec<Rational>>, Error> {
        let n = self.dim();
        if f.len() != n {
            return Err(Error::Dimension {
                what: "a linear form".into(),
                expected: n,
                got: f.len(),
            });
        }
        Ok((0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        self.bracket_entries(i, j)
                            .iter()
                            .map(|(k, c, _)| c * &f[*k])
                            .sum()
                    })
                    .collect()
            })
            .collect())
    }

    /// Whether `form` is a 2-cocycle: antisymmetric, and
    /// `ω([x, y], w) + ω([y, w], x) + ω([w, x], y) = 0` on every triple of
    /// basis elements.
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if `form` is not `n x n`.
    pub fn is_cocycle(&self, form: &[Vec<Rational>]) -> Result<bool, Error> {
        self.check_form(form)?;
        if !is_antisymmetric(form) {
            return Ok(false);
        }
        let n = self.dim();
        // ω([a_i, a_j], a_k) = sum_l c_ij^l ω(a_l, a_k).
        let omega_of_bracket = |i: usize, j: usize, k: usize| -> Rational {
            self.bracket_entries(i, j)
                .iter()
                .map(|(l, c, _)| c * &form[*l][k])
                .sum()
        };
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let s = &(&omega_of_bracket(i, j, k) + &omega_of_bracket(j, k, i))
                        + &omega_of_bracket(k, i, j);
                    if !s.is_zero() {
                        return Ok(false);
                    }
                }
            }
        }
        Ok(true)
    }

    /// Whether `form` is a coboundary `(x, y) -> f([x, y])` for some linear
    /// form `f` (decided exactly, by linear algebra over Q).
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if `form` is not `n x n`.
    pub fn is_coboundary(&self, form: &[Vec<Rational>]) -> Result<bool, Error> {
        self.check_form(form)?;
        if !is_antisymmetric(form) {
            return Ok(false);
        }
        let n = self.dim();
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect();
        // The coboundary of a_k^* on the pairs i < j is (c_ij^k)_(i<j).
        let generators: Vec<Vec<Rational>> = (0..n)
            .map(|k| {
                pairs
                    .iter()
                    .map(|&(i, j)| self.structure_constant(i, j, k))
                    .collect()
            })
            .collect();
        let target: Vec<Rational> = pairs.iter().map(|&(i, j)| form[i][j].clone()).collect();
        if generators.is_empty() || target.is_empty() {
            return Ok(target.iter().all(Rational::is_zero));
        }
        Ok(solve_combination(&generators, &target).is_some())
    }

    /// Whether two forms differ by a coboundary (for the cocycles of two
    /// central extensions of this algebra: whether the extensions are
    /// equivalent).
    ///
    /// # Errors
    ///
    /// [`Error::Dimension`] if a form is not `n x n`.
    pub fn cohomologous(&self, a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Result<bool, Error> {
        self.check_form(a)?;
        self.check_form(b)?;
        let difference: Vec<Vec<Rational>> = a
            .iter()
            .zip(b)
            .map(|(ra, rb)| ra.iter().zip(rb).map(|(x, y)| x - y).collect())
            .collect();
        self.is_coboundary(&difference)
    }

    fn check_form(&self, form: &[Vec<Rational>]) -> Result<(), Error> {
        let n = self.dim();
        let bad = |got| Error::Dimension {
            what: "a bilinear form (rows and columns)".into(),
            expected: n,
            got,
        };
        if form.len() != n {
            return Err(bad(form.len()));
        }
        match form.iter().find(|r| r.len() != n) {
            Some(r) => Err(bad(r.len())),
            None => Ok(()),
        }
    }
}

fn is_antisymmetric(form: &[Vec<Rational>]) -> bool {
    form.iter()
        .enumerate()
        .all(|(i, r)| r.iter().enumerate().all(|(j, x)| *x == -&form[j][i]))
}

#[cfg(test)]
mod tests {
    use crate::{Error, Rational, catalogue, linalg};

    #[test]
    fn errors_are_typed() {
        let g4 = catalogue::rigid_body();
        let q = |n: i64| Rational::from(n);
        assert!(matches!(
            g4.central_extension_cocycle(&linalg::unit(4, 0)),
            Err(Error::NotCentral { .. })
        ));
        assert!(matches!(
            g4.central_extension_cocycle(&[q(0), q(0), q(0), q(0)]),
            Err(Error::NotCentral { .. })
        ));
        assert!(matches!(
            g4.central_extension_cocycle(&[q(1)]),
            Err(Error::Dimension { .. })
        ));
        assert!(matches!(
            g4.is_cocycle(&[vec![q(0)]]),
            Err(Error::Dimension { .. })
        ));
        assert!(matches!(g4.coboundary(&[]), Err(Error::Dimension { .. })));
    }

    #[test]
    fn scaled_centre_scales_the_cocycle() {
        let g4 = catalogue::rigid_body();
        let q = |n: i64| Rational::from(n);
        let a = g4.central_extension_cocycle(&linalg::unit(4, 3)).unwrap();
        let b = g4
            .central_extension_cocycle(&[q(0), q(0), q(0), q(2)])
            .unwrap();
        assert_eq!(a.quotient, b.quotient);
        assert_eq!(b.cocycle[1][2], Rational::new(1, 2));
        assert!(!a.quotient.cohomologous(&a.cocycle, &b.cocycle).unwrap());
        assert!(a.quotient.cohomologous(&a.cocycle, &a.cocycle).unwrap());
    }
}
