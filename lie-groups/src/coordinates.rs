//! Which coordinates a group element is written in.

use lie_core::LieAlgebra;

use crate::error::{GroupError, OrderDefect};

/// Coordinates of the first or second kind.
///
/// - *First kind*: `g = exp(sum_i x_i a_i)`.
/// - *Second kind* in an order `(p_1, ..., p_n)` of the basis:
///   `g = exp(x_(p_1) a_(p_1)) exp(x_(p_2) a_(p_2)) ... exp(x_(p_n) a_(p_n))`,
///   the product in the written order, left to right, as in the paper
///   (SageMath uses the reverse). The coordinate `x_i` always belongs to the
///   basis element `a_i`, whatever its place in the product — the same
///   convention as the Wei–Norman factorisation (fact_WN_1_rb_two_oscil).
///
/// # Examples
///
/// ```
/// use lie_groups::{Coordinates, GroupError, OrderDefect};
/// use lie_core::catalogue;
///
/// let g4 = catalogue::rigid_body();
/// let c = Coordinates::second_from_names(&g4, &["a3", "a1", "a2", "a4"]).unwrap();
/// assert_eq!(c.order(4), vec![2, 0, 1, 3]);
/// let e = Coordinates::second_from_names(&g4, &["a1", "a1", "a2", "a4"]).unwrap_err();
/// assert!(matches!(
///     e,
///     GroupError::BadOrder { reason: OrderDefect::Repeated(ref a), .. } if a == "a1"
/// ));
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Coordinates {
    /// `g = exp(sum_i x_i a_i)`.
    First,
    /// `g = prod_k exp(x_(order[k]) a_(order[k]))`, in the written order.
    Second {
        /// The basis indices in product order.
        order: Vec<usize>,
    },
}

impl Coordinates {
    /// Second kind in basis order `a_1, ..., a_n`.
    pub fn second(n: usize) -> Coordinates {
        Coordinates::Second {
            order: (0..n).collect(),
        }
    }

    /// Second kind in the order given by basis indices.
    ///
    /// # Errors
    ///
    /// [`GroupError::BadOrder`] if `order` is not a permutation of
    /// `0..g.dim()`.
    pub fn second_with_order(g: &LieAlgebra, order: &[usize]) -> Result<Coordinates, GroupError> {
        let n = g.dim();
        let names: Vec<String> = order
            .iter()
            .map(|&i| g.basis().get(i).cloned().unwrap_or_else(|| format!("#{i}")))
            .collect();
        let bad = |reason: OrderDefect| GroupError::BadOrder {
            given: names.join(","),
            basis: g.basis().join(","),
            reason,
        };
        if let Some(&i) = order.iter().find(|&&i| i >= n) {
            return Err(bad(OrderDefect::OutOfRange(i)));
        }
        for (k, &i) in order.iter().enumerate() {
            if order[..k].contains(&i) {
                return Err(bad(OrderDefect::Repeated(g.basis()[i].clone())));
            }
        }
        if order.len() != n {
            let missing: Vec<String> = (0..n)
                .filter(|i| !order.contains(i))
                .map(|i| g.basis()[i].clone())
                .collect();
            return Err(bad(OrderDefect::Missing(missing)));
        }
        Ok(Coordinates::Second {
            order: order.to_vec(),
        })
    }

    /// Second kind in the order given by basis names.
    ///
    /// # Errors
    ///
    /// [`GroupError::BadOrder`] for unknown, repeated or missing names.
    pub fn second_from_names(g: &LieAlgebra, names: &[&str]) -> Result<Coordinates, GroupError> {
        let mut order = Vec::with_capacity(names.len());
        for name in names {
            match g.basis().iter().position(|b| b == name) {
                Some(i) => order.push(i),
                None => {
                    return Err(GroupError::BadOrder {
                        given: names.join(","),
                        basis: g.basis().join(","),
                        reason: OrderDefect::Unknown((*name).to_string()),
                    });
                }
            }
        }
        Coordinates::second_with_order(g, &order)
    }

    /// The product order (basis order for the first kind, where it is only
    /// used for display).
    pub fn order(&self, n: usize) -> Vec<usize> {
        match self {
            Coordinates::First => (0..n).collect(),
            Coordinates::Second { order } => order.clone(),
        }
    }

    /// `first` or `second`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Coordinates::First => "first",
            Coordinates::Second { .. } => "second",
        }
    }
}

/// The basis names of `order`, joined by commas (as errors print orders).
pub(crate) fn order_names(g: &LieAlgebra, order: &[usize]) -> String {
    order
        .iter()
        .map(|&i| g.basis()[i].as_str())
        .collect::<Vec<_>>()
        .join(",")
}
