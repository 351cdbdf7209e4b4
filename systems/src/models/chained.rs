//! The chained form in `R^N`.

use std::sync::{Arc, Mutex};

use lie_core::Spec;

use super::SpecSystem;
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
/// The system is its spec, generated for each `N`
/// ([`Chained::spec_text`]): names, fields and the Lie system come from
/// it.
///
/// # Examples
///
/// ```
/// use lie_systems::{Chained, ControlSystem};
///
/// let c = Chained::new(5).unwrap();
/// assert_eq!(c.lie_system().unwrap().algebra().step(), Some(4));
/// assert!(Chained::new(2).is_err());
/// // Past the exact group law's limit it is still a system (the direct
/// // method needs only its fields), without a Lie system.
/// let big = Chained::new(20).unwrap();
/// assert!(big.lie_system().unwrap_err().to_string().contains("limit"));
/// assert!(Chained::spec_text(4).contains("[\"1\", \"0\", \"x2\", \"x3\"]"));
/// ```
#[derive(Clone, Debug)]
pub struct Chained {
    n: usize,
    spec: Arc<SpecSystem>,
}

/// The chained forms built so far, by `N` (each built once).
static BUILT: Mutex<Vec<(usize, Arc<SpecSystem>)>> = Mutex::new(Vec::new());

impl Chained {
    /// The smallest and the largest `N`.
    const DIMENSIONS: std::ops::RangeInclusive<usize> = 3..=24;

    /// The chained form in `R^n`, `3 <= n <= 24`.
    ///
    /// # Errors
    ///
    /// [`ParameterError::ChainedDimension`] for other `n`. (Past the
    /// exact group law's limits, from `chained:16`, the system has no Lie
    /// system: [`Chained::lie_system`] says why, the exact method is
    /// refused with that reason, and the direct one runs.)
    pub fn new(n: usize) -> Result<Chained, SystemError> {
        if !Chained::DIMENSIONS.contains(&n) {
            return Err(ParameterError::ChainedDimension(n).into());
        }
        let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, spec)) = built.iter().find(|(k, _)| *k == n) {
            return Ok(Chained {
                n,
                spec: spec.clone(),
            });
        }
        let spec = Arc::new(SpecSystem::new(
            &Spec::parse(&Chained::spec_text(n), &format!("chained:{n}"))?,
            &[],
        )?);
        built.push((n, spec.clone()));
        Ok(Chained { n, spec })
    }

    /// The spec file of the chained form in `R^n` (state `x1..xn`, inputs
    /// `b1, b2`).
    pub fn spec_text(n: usize) -> String {
        let quoted = |v: &[String]| {
            v.iter()
                .map(|s| format!("\"{s}\""))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let state: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
        let mut x1: Vec<String> = vec!["1".into(), "0".into()];
        x1.extend((3..=n).map(|k| format!("x{}", k - 1)));
        let mut x2: Vec<String> = vec!["0".into(), "1".into()];
        x2.extend((3..=n).map(|_| "0".to_string()));
        format!(
            "# The chained form in R^{n} (chain_form).\nname = \"chained:{n}\"\n[system]\nstate = [{}]\ninputs = [\"b1\", \"b2\"]\nfields = [[{}],\n          [{}]]\n",
            quoted(&state),
            quoted(&x1),
            quoted(&x2)
        )
    }

    /// `N`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The Lie system.
    ///
    /// # Errors
    ///
    /// The error of its derivation past the exact group law's limits (the
    /// chained fields always close on a nilpotent algebra).
    pub fn lie_system(&self) -> Result<&LieSystem, SystemError> {
        match self.spec.exact().lie_system() {
            Some(ls) => Ok(ls),
            None => Err(self.spec.lie_system_error().cloned().unwrap_or_else(|| {
                SystemError::from(crate::error::NoExact::System {
                    system: self.spec.name().into(),
                    reason: self.spec.no_exact_reason().unwrap_or_default().into(),
                })
            })),
        }
    }
}

impl ControlSystem for Chained {
    fn name(&self) -> &str {
        self.spec.name()
    }
    fn state_names(&self) -> &[&str] {
        self.spec.state_names()
    }
    fn input_names(&self) -> &[&str] {
        self.spec.input_names()
    }
    fn domain(&self) -> &Domain {
        self.spec.domain()
    }
    /// The fields of the spec written out (the direct integrator's hot
    /// path; a property test checks it against the spec's fields).
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        dx[0] = u[0];
        dx[1] = u[1];
        for k in 2..self.n {
            dx[k] = u[0] * x[k - 1];
        }
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        self.spec.exact()
    }
    /// The spec's reason, less what it says of a spec file: a built-in
    /// system has no `[lie_form]` to give.
    fn no_exact_reason(&self) -> Option<&str> {
        self.spec.no_exact_reason().map(|r| {
            r.strip_suffix(", and the spec has no [lie_form]")
                .unwrap_or(r)
        })
    }
    fn inputs_are_chained(&self) -> bool {
        true
    }
}
