//! Faithful matrix representations of Lie algebras, and the matrix
//! logarithm.

use nalgebra::DMatrix;

use lie_core::{LieAlgebra, Rational, catalogue};

use crate::error::{GroupError, LogFailure, RepresentationDefect};

/// A faithful matrix representation of a Lie algebra.
///
/// Any finite-dimensional Lie algebra has a faithful matrix representation
/// (Ado), and the group it generates is then a matrix group:
/// `exp(sum x_i a_i)` is the matrix exponential of `sum x_i A_i`. A
/// [`MatrixRepresentation`] holds matrices `A_1..A_n` that are checked to
/// satisfy the brackets, `[A_i, A_j] = A_i A_j - A_j A_i = sum_k c_ij^k A_k`
/// (exactly when the entries are rational), and to be linearly independent.
/// Built in: `se2`, `so3`, `sl2`, `aff1`, `heisenberg`, `chained:N`,
/// `kinematic-car` and `rigid-body`.
///
/// [`log_matrix`] is the principal logarithm near the identity, by inverse
/// scaling and squaring (Denman–Beavers square roots, then the series
/// `2 atanh((M - I)(M + I)^-1)`).
///
/// # Methods
///
/// - [`builtin`](Self::builtin): The built-in representation of a catalogue algebra
/// - [`exact`](Self::exact): A representation with rational entries, checked exactly
/// - [`numeric`](Self::numeric): A representation with `f64` entries, checked to `tol` (in the max-norm of each bracket defect)
/// - [`algebra`](Self::algebra): The algebra represented
/// - [`size`](Self::size): The size `m` of the matrices
/// - [`generators`](Self::generators): The matrices `A_1..A_n`
/// - [`element`](Self::element): `sum_i x_i A_i`
/// - [`coordinates`](Self::coordinates): The coordinates of an algebra matrix, with the residual of the projection (zero when the matrix is in the span of the `A_i`)
///
/// # Examples
///
/// ```
/// use lie_groups::{MatrixRepresentation, log_matrix};
///
/// let so3 = MatrixRepresentation::builtin("so3").unwrap();
/// let a = so3.element(&[0.1, -0.2, 0.3]);
/// let l = log_matrix(&a.exp()).unwrap();
/// assert_eq!(so3.coordinates(&l).0.len(), 3);
/// assert!((l - a).amax() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct MatrixRepresentation {
    algebra: LieAlgebra,
    generators: Vec<DMatrix<f64>>,
    /// Pseudo-inverse of the matrix whose columns are the flattened
    /// generators: maps a flattened algebra matrix to its coordinates.
    projector: DMatrix<f64>,
}

pub(crate) type QMatrix = Vec<Vec<Rational>>;

fn q(n: i64) -> Rational {
    Rational::from(n)
}

fn zero_q(m: usize) -> QMatrix {
    vec![vec![q(0); m]; m]
}

/// The matrix unit `E_ij` of size `m`.
pub(crate) fn e(m: usize, i: usize, j: usize) -> QMatrix {
    let mut a = zero_q(m);
    a[i][j] = q(1);
    a
}

fn q_mul(a: &QMatrix, b: &QMatrix) -> QMatrix {
    lie_core::linalg::mat_mul(a, b)
}

/// `sum_k c_k A_k` for `m x m` rational matrices.
pub(crate) fn q_lin(terms: &[(Rational, &QMatrix)], m: usize) -> QMatrix {
    let mut out = zero_q(m);
    for (c, a) in terms {
        for i in 0..m {
            for j in 0..m {
                out[i][j] = &out[i][j] + &(c * &a[i][j]);
            }
        }
    }
    out
}

fn to_f64(a: &QMatrix) -> DMatrix<f64> {
    let m = a.len();
    DMatrix::from_fn(m, m, |i, j| a[i][j].to_f64())
}

/// The built-in rational generators for a catalogue algebra.
fn builtin_generators(name: &str) -> Option<(LieAlgebra, Vec<QMatrix>)> {
    let g = catalogue::by_name(name).ok()?;
    let gens = match name {
        // Rotation a1 = E21 - E12, translations a2 = E13, a3 = E23.
        "se2" => {
            let r = q_lin(&[(q(1), &e(3, 1, 0)), (q(-1), &e(3, 0, 1))], 3);
            vec![r, e(3, 0, 2), e(3, 1, 2)]
        }
        // Infinitesimal rotations about the axes: (a_i)_jk = -eps_ijk.
        "so3" => {
            let a1 = q_lin(&[(q(1), &e(3, 2, 1)), (q(-1), &e(3, 1, 2))], 3);
            let a2 = q_lin(&[(q(1), &e(3, 0, 2)), (q(-1), &e(3, 2, 0))], 3);
            let a3 = q_lin(&[(q(1), &e(3, 1, 0)), (q(-1), &e(3, 0, 1))], 3);
            vec![a1, a2, a3]
        }
        // a1 = -E12, a2 = -(E11 - E22)/2, a3 = E21: [a1,a2] = a1,
        // [a1,a3] = 2 a2, [a2,a3] = a3.
        "sl2" => {
            let a1 = q_lin(&[(q(-1), &e(2, 0, 1))], 2);
            let a2 = q_lin(
                &[
                    (Rational::new(-1, 2), &e(2, 0, 0)),
                    (Rational::new(1, 2), &e(2, 1, 1)),
                ],
                2,
            );
            vec![a1, a2, e(2, 1, 0)]
        }
        // a1 = -E12 (translation), a2 = -E11 (dilation): [a1,a2] = a1.
        "aff1" => vec![
            q_lin(&[(q(-1), &e(2, 0, 1))], 2),
            q_lin(&[(q(-1), &e(2, 0, 0))], 2),
        ],
        "rigid-body" => {
            // g4 = chained:4 in the basis b1 = a1, b2 = a2 + a1 (the inverse
            // of the change a2 -> a2 - a1 that maps g4 to chained:4).
            let c = chained_generators(4);
            let a2 = q_lin(&[(q(1), &c[1]), (q(1), &c[0])], 4);
            vec![c[0].clone(), a2, c[2].clone(), c[3].clone()]
        }
        _ => {
            let n = if name == "heisenberg" {
                3
            } else if name == "kinematic-car" {
                4
            } else {
                name.strip_prefix("chained:")?.parse().ok()?
            };
            chained_generators(n)
        }
    };
    Some((g, gens))
}

/// `chained:N` as affine maps of `R^(N-1)`: `a1` is the nilpotent shift
/// `e_i -> e_(i+1)` and `a_k` (`k >= 2`) the translation by `e_(k-1)`, so
/// `[a1, a_k] = a_(k+1)` and the translations commute. Size `N`.
fn chained_generators(n: usize) -> Vec<QMatrix> {
    let m = n; // (N - 1) linear coordinates + 1 affine
    let mut gens = Vec::with_capacity(n);
    let mut shift = zero_q(m);
    for i in 0..n - 2 {
        shift[i + 1][i] = q(1);
    }
    gens.push(shift);
    for k in 2..=n {
        gens.push(e(m, k - 2, m - 1));
    }
    gens
}

/// Checks that there are `n` square matrices of one size; returns the size.
fn check_shapes(n: usize, shapes: &[(usize, usize)]) -> Result<usize, GroupError> {
    if shapes.len() != n {
        return Err(GroupError::BadRepresentation {
            defect: RepresentationDefect::Count {
                dim: n,
                found: shapes.len(),
            },
        });
    }
    let m = shapes.first().map_or(0, |s| s.0);
    if m == 0 || shapes.iter().any(|&(r, c)| r != m || c != m) {
        return Err(GroupError::BadRepresentation {
            defect: RepresentationDefect::Shape { size: m },
        });
    }
    Ok(m)
}

impl MatrixRepresentation {
    /// The built-in representation of a catalogue algebra.
    ///
    /// # Errors
    ///
    /// [`GroupError::NoRepresentation`] for algebras without one.
    pub fn builtin(name: &str) -> Result<MatrixRepresentation, GroupError> {
        let (g, gens) = builtin_generators(name).ok_or_else(|| GroupError::NoRepresentation {
            algebra: name.to_string(),
        })?;
        MatrixRepresentation::exact(&g, &gens)
    }

    /// A representation with rational entries, checked exactly.
    ///
    /// # Errors
    ///
    /// [`GroupError::BadRepresentation`] if the matrices are not square of
    /// one size, are linearly dependent, or miss a bracket (named, with the
    /// defect).
    pub fn exact(
        g: &LieAlgebra,
        generators: &[QMatrix],
    ) -> Result<MatrixRepresentation, GroupError> {
        let n = g.dim();
        let shapes: Vec<(usize, usize)> = generators
            .iter()
            .map(|a| {
                let cols = a.first().map_or(0, Vec::len);
                (
                    a.len(),
                    if a.iter().all(|r| r.len() == cols) {
                        cols
                    } else {
                        usize::MAX
                    },
                )
            })
            .collect();
        let m = check_shapes(n, &shapes)?;
        for i in 0..n {
            for j in i + 1..n {
                let ab = q_mul(&generators[i], &generators[j]);
                let ba = q_mul(&generators[j], &generators[i]);
                let mut terms = vec![(q(1), &ab), (q(-1), &ba)];
                let c = g.bracket_basis(i, j);
                let neg: Vec<Rational> = c.iter().map(|x| -x).collect();
                for (k, ck) in neg.iter().enumerate() {
                    if !ck.is_zero() {
                        terms.push((ck.clone(), &generators[k]));
                    }
                }
                let defect = q_lin(&terms, m);
                if defect.iter().flatten().any(|x| !x.is_zero()) {
                    return Err(GroupError::BadRepresentation {
                        defect: RepresentationDefect::Bracket {
                            i,
                            j,
                            value: g.format_element(&c),
                            left: g.basis()[i].clone(),
                            right: g.basis()[j].clone(),
                        },
                    });
                }
            }
        }
        let flat: Vec<Vec<Rational>> = generators
            .iter()
            .map(|a| a.iter().flatten().cloned().collect())
            .collect();
        if lie_core::linalg::rank(&flat, m * m) < n {
            return Err(GroupError::BadRepresentation {
                defect: RepresentationDefect::Dependent,
            });
        }
        Ok(Self::finish(g, generators.iter().map(to_f64).collect()))
    }

    /// A representation with `f64` entries, checked to `tol` (in the
    /// max-norm of each bracket defect).
    ///
    /// # Errors
    ///
    /// As [`MatrixRepresentation::exact`], and [`GroupError::NotFinite`].
    pub fn numeric(
        g: &LieAlgebra,
        generators: Vec<DMatrix<f64>>,
        tol: f64,
    ) -> Result<MatrixRepresentation, GroupError> {
        let n = g.dim();
        let shapes: Vec<(usize, usize)> =
            generators.iter().map(|a| (a.nrows(), a.ncols())).collect();
        check_shapes(n, &shapes)?;
        if generators.iter().any(|a| a.iter().any(|x| !x.is_finite())) {
            return Err(GroupError::NotFinite {
                what: "a representation matrix",
            });
        }
        for i in 0..n {
            for j in i + 1..n {
                let mut d = &generators[i] * &generators[j] - &generators[j] * &generators[i];
                for (k, _, cf) in g.bracket_entries(i, j) {
                    d -= &generators[*k] * *cf;
                }
                let defect = d.amax();
                if defect > tol {
                    return Err(GroupError::BadRepresentation {
                        defect: RepresentationDefect::BracketMissed {
                            i,
                            j,
                            value: g.format_element(&g.bracket_basis(i, j)),
                            left: g.basis()[i].clone(),
                            right: g.basis()[j].clone(),
                            defect,
                        },
                    });
                }
            }
        }
        let rep = Self::finish(g, generators);
        let flat = rep.flat_generators();
        if flat.rank(1e-10) < n {
            return Err(GroupError::BadRepresentation {
                defect: RepresentationDefect::Dependent,
            });
        }
        Ok(rep)
    }

    fn flat_generators(&self) -> DMatrix<f64> {
        let m = self.size();
        DMatrix::from_fn(m * m, self.generators.len(), |r, c| {
            self.generators[c][(r / m, r % m)]
        })
    }

    fn finish(g: &LieAlgebra, generators: Vec<DMatrix<f64>>) -> MatrixRepresentation {
        let mut rep = MatrixRepresentation {
            algebra: g.clone(),
            generators,
            projector: DMatrix::zeros(0, 0),
        };
        let f = rep.flat_generators();
        let gram = f.transpose() * &f;
        rep.projector = gram
            .try_inverse()
            .map(|gi| gi * f.transpose())
            .unwrap_or_else(|| DMatrix::zeros(rep.generators.len(), rep.size() * rep.size()));
        rep
    }

    /// The algebra represented.
    pub fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }

    /// The size `m` of the matrices.
    pub fn size(&self) -> usize {
        self.generators[0].nrows()
    }

    /// The matrices `A_1..A_n`.
    pub fn generators(&self) -> &[DMatrix<f64>] {
        &self.generators
    }

    /// `sum_i x_i A_i`.
    pub fn element(&self, x: &[f64]) -> DMatrix<f64> {
        let m = self.size();
        let mut out = DMatrix::zeros(m, m);
        for (xi, a) in x.iter().zip(&self.generators) {
            if *xi != 0.0 {
                out += a * *xi;
            }
        }
        out
    }

    /// The coordinates of an algebra matrix, with the residual of the
    /// projection (zero when the matrix is in the span of the `A_i`).
    pub fn coordinates(&self, a: &DMatrix<f64>) -> (Vec<f64>, f64) {
        let m = self.size();
        let flat = DMatrix::from_fn(m * m, 1, |r, _| a[(r / m, r % m)]);
        let c = &self.projector * flat;
        let x: Vec<f64> = c.iter().copied().collect();
        let residual = (self.element(&x) - a).amax();
        (x, residual)
    }
}

/// The matrix logarithm near the identity (principal branch), by inverse
/// scaling and squaring.
///
/// # Errors
///
/// [`GroupError::LogDomain`] when the square roots do not converge (an
/// eigenvalue on or near the negative real axis) or the input is not
/// finite.
pub fn log_matrix(m: &DMatrix<f64>) -> Result<DMatrix<f64>, GroupError> {
    let size = m.nrows();
    let id = DMatrix::<f64>::identity(size, size);
    if m.iter().any(|x| !x.is_finite()) {
        return Err(GroupError::NotFinite { what: "the matrix" });
    }
    let mut a = m.clone();
    let mut k = 0;
    while (&a - &id).norm() > 0.25 {
        if k >= 60 {
            return Err(GroupError::LogDomain {
                reason: LogFailure::TooFar,
            });
        }
        a = sqrt_denman_beavers(&a)?;
        k += 1;
    }
    // log(A) = 2 atanh(T), T = (A - I)(A + I)^-1.
    let t = (&a - &id)
        * (&a + &id).try_inverse().ok_or(GroupError::LogDomain {
            reason: LogFailure::SingularSum,
        })?;
    let t2 = &t * &t;
    let mut term = t.clone();
    let mut sum = t.clone();
    for j in 1..60 {
        term = &term * &t2;
        let add = &term / (2 * j + 1) as f64;
        sum += &add;
        if add.amax() < 1e-18 {
            break;
        }
    }
    Ok(sum * (2.0 * 2f64.powi(k)))
}

fn sqrt_denman_beavers(a: &DMatrix<f64>) -> Result<DMatrix<f64>, GroupError> {
    let size = a.nrows();
    let mut y = a.clone();
    let mut z = DMatrix::<f64>::identity(size, size);
    for _ in 0..100 {
        let yi = y.clone().try_inverse();
        let zi = z.clone().try_inverse();
        let (Some(yi), Some(zi)) = (yi, zi) else {
            return Err(GroupError::LogDomain {
                reason: LogFailure::SingularRoot,
            });
        };
        let y2 = (&y + zi) * 0.5;
        let z2 = (&z + yi) * 0.5;
        let delta = (&y2 - &y).amax();
        y = y2;
        z = z2;
        if delta <= 1e-15 * y.amax().max(1.0) {
            if (&y * &y - a).amax() > 1e-9 * a.amax().max(1.0) || y.iter().any(|x| !x.is_finite()) {
                break;
            }
            return Ok(y);
        }
    }
    Err(GroupError::LogDomain {
        reason: LogFailure::NoRealRoot,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_representation_is_valid() {
        for name in [
            "se2",
            "so3",
            "sl2",
            "aff1",
            "heisenberg",
            "kinematic-car",
            "rigid-body",
            "chained:6",
        ] {
            let r = MatrixRepresentation::builtin(name).unwrap();
            assert_eq!(r.generators().len(), r.algebra().dim(), "{name}");
        }
        assert!(matches!(
            MatrixRepresentation::builtin("free-nilpotent:2,3"),
            Err(GroupError::NoRepresentation { .. })
        ));
    }

    #[test]
    fn wrong_matrices_are_rejected() {
        let g = catalogue::heisenberg();
        let bad = vec![e(3, 0, 1), e(3, 1, 2), e(3, 0, 1)];
        let err = MatrixRepresentation::exact(&g, &bad).unwrap_err();
        assert!(
            matches!(
                &err,
                GroupError::BadRepresentation {
                    defect: RepresentationDefect::Bracket { i: 0, j: 1, .. }
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("[a1,a2]"), "{err}");
        let dependent = vec![e(3, 0, 1), e(3, 1, 2), zero_q(3)];
        let err = MatrixRepresentation::exact(&g, &dependent).unwrap_err();
        assert!(
            matches!(
                &err,
                GroupError::BadRepresentation {
                    defect: RepresentationDefect::Bracket { .. } | RepresentationDefect::Dependent
                }
            ),
            "{err:?}"
        );
        let err =
            MatrixRepresentation::numeric(&g, vec![DMatrix::zeros(3, 3); 2], 1e-12).unwrap_err();
        assert!(
            matches!(
                err,
                GroupError::BadRepresentation {
                    defect: RepresentationDefect::Count { dim: 3, found: 2 }
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("2 matrices"), "{err}");
    }

    #[test]
    fn log_outside_its_domain() {
        let rot_pi = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -1.0]);
        assert!(matches!(
            log_matrix(&rot_pi),
            Err(GroupError::LogDomain { .. })
        ));
        let nan = DMatrix::from_element(2, 2, f64::NAN);
        assert!(matches!(
            log_matrix(&nan),
            Err(GroupError::NotFinite { .. })
        ));
        let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 3.0]);
        let l = log_matrix(&m).unwrap();
        assert!((l.exp() - m).amax() < 1e-12);
    }
}
