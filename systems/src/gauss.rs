//! The Gauss–Legendre quadrature rule (see [`gauss_legendre`]).

use std::sync::OnceLock;

/// The largest number of points of [`unit_rule`].
const MAX_UNIT_POINTS: usize = 16;

/// The `n`-point Gauss–Legendre rule on `[-1, 1]`: `(nodes, weights)`,
/// the nodes increasing, `int_(-1)^1 f ≈ sum_i w_i f(x_i)`.
///
/// The nodes are the roots of the Legendre polynomial `P_n`, found by
/// Newton's method from `cos(pi (i + 3/4) / (n + 1/2))`, with `P_n` from
/// the three-term recurrence `k P_k = (2k - 1) x P_(k-1) - (k - 1)
/// P_(k-2)` and `(x^2 - 1) P_n' = n (x P_n - P_(n-1))`; the weights are
/// `w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2)`. The rule is exact for the
/// polynomials of degree at most `2n - 1` and not beyond: on `x^(2n)` it
/// falls short by `2^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^2)`.
///
/// A rule on `[a, b]` is the image `(a + (b - a) (1 + x_i) / 2, (b - a)
/// w_i / 2)`; on `[0, 1]` it is [`unit_rule`], derived once.
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    (
        idx.iter().map(|&i| x[i]).collect(),
        idx.iter().map(|&i| w[i]).collect(),
    )
}

/// The `n`-point rule of [`gauss_legendre`] on `[0, 1]` as `(node,
/// weight)` pairs `((1 + x_i) / 2, w_i / 2)`, nodes increasing: derived
/// on the first call for each `n` and kept, so that a quadrature in an
/// inner loop only evaluates. `1 <= n <=` [`MAX_UNIT_POINTS`] (each
/// caller's `n` is a constant).
pub(crate) fn unit_rule(n: usize) -> &'static [(f64, f64)] {
    static RULES: [OnceLock<Vec<(f64, f64)>>; MAX_UNIT_POINTS + 1] =
        [const { OnceLock::new() }; MAX_UNIT_POINTS + 1];
    assert!(
        (1..=MAX_UNIT_POINTS).contains(&n),
        "a unit Gauss–Legendre rule has 1 to {MAX_UNIT_POINTS} points, not {n}"
    );
    RULES[n].get_or_init(|| {
        let (x, w) = gauss_legendre(n);
        x.iter()
            .zip(&w)
            .map(|(x, w)| (0.5 * (1.0 + x), 0.5 * w))
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::{MAX_UNIT_POINTS, gauss_legendre, unit_rule};
    use proptest::prelude::*;

    /// `sum_i w_i p(x_i)` for the coefficients `c` of `p` (increasing
    /// degree), and the exact `int_(-1)^1 p`.
    fn rule_and_integral(n: usize, c: &[f64]) -> (f64, f64) {
        let (x, w) = gauss_legendre(n);
        let p = |t: f64| c.iter().rev().fold(0.0, |acc, ck| acc * t + ck);
        let rule = x.iter().zip(&w).map(|(&xi, wi)| wi * p(xi)).sum();
        let exact = c
            .iter()
            .enumerate()
            .filter(|(k, _)| k % 2 == 0)
            .map(|(k, ck)| 2.0 * ck / (k as f64 + 1.0))
            .sum();
        (rule, exact)
    }

    /// `2^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^2)`, the rule's shortfall on
    /// `x^(2n)`.
    fn shortfall(n: usize) -> f64 {
        let fact = |m: usize| (1..=m).fold(1.0, |acc, j| acc * j as f64);
        2f64.powi(2 * n as i32 + 1) * fact(n).powi(4) / ((2 * n + 1) as f64 * fact(2 * n).powi(2))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The `n`-point rule (nodes increasing in `(-1, 1)`, symmetric,
        /// positive weights summing to 2) integrates every polynomial of
        /// degree `2n - 1` exactly, and one of degree `2n` short by its
        /// leading coefficient times the shortfall on `x^(2n)`.
        #[test]
        fn the_rule_is_exact_to_degree_2n_minus_1_and_not_beyond(
            n in 1usize..=12,
            c in prop::collection::vec(-1.0..1.0f64, 25),
            lead in 0.5..1.0f64,
        ) {
            let (x, w) = gauss_legendre(n);
            prop_assert_eq!(x.len(), n);
            prop_assert!(x.windows(2).all(|p| p[0] < p[1]) && x[0] > -1.0 && x[n - 1] < 1.0);
            for i in 0..n {
                prop_assert!((x[i] + x[n - 1 - i]).abs() < 1e-15 && (w[i] - w[n - 1 - i]).abs() < 1e-15);
            }
            prop_assert!(w.iter().all(|&wi| wi > 0.0));
            prop_assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
            let exact_to = &c[..2 * n];
            let size: f64 = exact_to.iter().map(|ck| ck.abs()).sum();
            let (rule, exact) = rule_and_integral(n, exact_to);
            prop_assert!((rule - exact).abs() <= 1e-13 * (1.0 + size), "n = {n}: {rule} vs {exact}");
            let mut beyond = exact_to.to_vec();
            beyond.push(lead);
            let (rule, exact) = rule_and_integral(n, &beyond);
            let short = lead * shortfall(n);
            prop_assert!(short > 1e4 * 1e-13 * (2.0 + size));
            prop_assert!(
                (exact - rule - short).abs() <= 1e-13 * (2.0 + size) + 1e-12 * short,
                "n = {n}: {exact} - {rule} vs {short}"
            );
        }

        /// The rule on `[0, 1]` is the image of the rule on `[-1, 1]`
        /// (the same on every call) and integrates `t^d`, `d <= 2n - 1`,
        /// to `1 / (d + 1)`.
        #[test]
        fn the_unit_rule_is_the_rule_mapped_to_0_1(n in 1usize..=MAX_UNIT_POINTS) {
            let (x, w) = gauss_legendre(n);
            let unit = unit_rule(n);
            prop_assert!(std::ptr::eq(unit, unit_rule(n)));
            prop_assert_eq!(unit.len(), n);
            for (&(t, v), (xi, wi)) in unit.iter().zip(x.iter().zip(&w)) {
                prop_assert_eq!((t, v), (0.5 * (1.0 + xi), 0.5 * wi));
            }
            for d in 0..2 * n {
                let got: f64 = unit.iter().map(|(t, v)| v * t.powi(d as i32)).sum();
                prop_assert!((got - 1.0 / (d as f64 + 1.0)).abs() < 1e-14, "n = {n}, degree {d}");
            }
        }
    }

    /// A unit rule beyond the kept sizes is a programming error, named.
    #[test]
    #[should_panic(expected = "1 to 16 points, not 17")]
    fn a_unit_rule_beyond_the_kept_sizes_is_refused() {
        unit_rule(MAX_UNIT_POINTS + 1);
    }
}
