//! Singular value decompositions that always return.

use nalgebra::{DMatrix, DVector, Dyn, SVD};

/// The sweeps an SVD may take before it is given up: the Golub–Kahan
/// iteration converges in a few per singular value on finite matrices.
pub(crate) const MAX_SVD_ITERATIONS: usize = 1_000;

/// The SVD of `m` (with `U` and `V^T` when `vectors`), or `None` when an
/// entry is not finite or the iteration does not converge within
/// [`MAX_SVD_ITERATIONS`]: an unbounded SVD of a matrix with NaN entries
/// never returns.
pub(crate) fn bounded_svd(m: DMatrix<f64>, vectors: bool) -> Option<SVD<f64, Dyn, Dyn>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    m.try_svd(vectors, vectors, f64::EPSILON, MAX_SVD_ITERATIONS)
}

/// A matrix factored (by its SVD) for repeated minimum-norm
/// least-squares solves, singular values below a relative cutoff treated
/// as zero.
pub(crate) struct MinNorm {
    svd: SVD<f64, Dyn, Dyn>,
    eps: f64,
}

impl MinNorm {
    /// Factors `m`, singular values below `relative_cutoff` times the
    /// largest treated as zero; `None` when the SVD does not return
    /// ([`bounded_svd`]).
    pub(crate) fn new(m: DMatrix<f64>, relative_cutoff: f64) -> Option<MinNorm> {
        let svd = bounded_svd(m, true)?;
        let smax = svd.singular_values.iter().fold(0.0f64, |a, &b| a.max(b));
        Some(MinNorm {
            svd,
            eps: relative_cutoff * smax,
        })
    }

    /// The minimum-norm least-squares solution of `m d = r`.
    pub(crate) fn solve(&self, r: &[f64]) -> Option<Vec<f64>> {
        self.svd
            .solve(&DVector::from_column_slice(r), self.eps)
            .ok()
            .map(|d| d.iter().copied().collect())
    }
}

/// The minimum-norm least-squares solution of `m d = r` ([`MinNorm`]).
pub(crate) fn min_norm_solve(m: DMatrix<f64>, r: &[f64], relative_cutoff: f64) -> Option<Vec<f64>> {
    MinNorm::new(m, relative_cutoff)?.solve(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_matrices_are_refused_and_finite_ones_solved() {
        let bad = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        assert!(bounded_svd(bad.clone(), true).is_none());
        assert!(min_norm_solve(bad, &[1.0, 1.0], 1e-14).is_none());
        let inf = DMatrix::from_row_slice(1, 2, &[f64::INFINITY, 1.0]);
        assert!(bounded_svd(inf, false).is_none());
        // A rank-one system: the minimum-norm solution of x + y = 2.
        let m = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let d = min_norm_solve(m, &[2.0], 1e-14).expect("solvable");
        assert!((d[0] - 1.0).abs() < 1e-14 && (d[1] - 1.0).abs() < 1e-14);
    }
}
