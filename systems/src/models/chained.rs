//! The chained form in `R^N`.

use crate::domain::Domain;
use crate::error::{ParameterError, SystemError};
use crate::lie_system::LieSystem;
use crate::system::{ControlSystem, Exact, RhsError};

/// The chained form in `R^N`.
///
/// `x1' = b1, x2' = b2, x_k' = b1 x_(k-1)` for `k >= 3` — (chain_form) of
/// the paper for `N = 4`. The input fields `X_1 = d_x1 + x2 d_x3 + ... +
/// x_(N-1) d_xN`, `X_2 = d_x2` close on the `N`-dimensional algebra
/// `chained:N` of step `N - 1`.
///
/// # Examples
///
/// ```
/// use lie_systems::{Chained, ControlSystem};
///
/// let c = Chained::new(5).unwrap();
/// assert_eq!(c.lie_system().algebra().step(), Some(4));
/// assert!(Chained::new(2).is_err());
/// ```
#[derive(Clone, Debug)]
pub struct Chained {
    n: usize,
    name: String,
    domain: Domain,
    lie: LieSystem,
}

impl Chained {
    /// The chained form in `R^n`, `3 <= n <= 24`.
    ///
    /// # Errors
    ///
    /// [`ParameterError::ChainedDimension`] for other `n`.
    pub fn new(n: usize) -> Result<Chained, SystemError> {
        if !(3..=24).contains(&n) {
            return Err(ParameterError::ChainedDimension(n).into());
        }
        let state: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
        let refs: Vec<&str> = state.iter().map(String::as_str).collect();
        let mut x1: Vec<String> = vec!["1".into(), "0".into()];
        x1.extend((3..=n).map(|k| format!("x{}", k - 1)));
        let mut x2: Vec<String> = vec!["0".into(), "1".into()];
        x2.extend((3..=n).map(|_| "0".to_string()));
        let f1: Vec<&str> = x1.iter().map(String::as_str).collect();
        let f2: Vec<&str> = x2.iter().map(String::as_str).collect();
        Ok(Chained {
            n,
            name: format!("chained:{n}"),
            domain: Domain::new(&format!("R^{n}")),
            lie: LieSystem::new(&refs, &[&f1, &f2])?,
        })
    }

    /// `N`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The Lie system.
    pub fn lie_system(&self) -> &LieSystem {
        &self.lie
    }
}

impl ControlSystem for Chained {
    fn name(&self) -> &str {
        &self.name
    }
    fn state_names(&self) -> &[&str] {
        self.lie.state_names()
    }
    fn input_names(&self) -> &[&str] {
        &["b1", "b2"]
    }
    fn domain(&self) -> &Domain {
        &self.domain
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0];
        dx[1] = u[1];
        for k in 2..self.n {
            dx[k] = u[0] * x[k - 1];
        }
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        Exact::LieSystem(&self.lie)
    }
}
