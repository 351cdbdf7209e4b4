//! Named arguments for the Wei–Norman systems and the reduction.

use std::marker::PhantomData;

use lie_core::{LieAlgebra, Progress};

use crate::closed_form::ClosedFormWeiNorman;
use crate::error::ReductionError;
use crate::wei_norman::{NumericWeiNorman, WeiNorman};

/// A list of basis elements of an algebra, by index (`&[0, 1]`, a
/// `Vec<usize>`) or by name (`&["a1", "a2"]`, a `Vec<String>`).
pub trait BasisList {
    /// The basis indices; `what` names the list in the error.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a name that is not a basis element
    /// (indices are checked where the list is used).
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError>;
}

impl BasisList for &[usize] {
    fn resolve(self, _: &LieAlgebra, _: &str) -> Result<Vec<usize>, ReductionError> {
        Ok(self.to_vec())
    }
}

impl<const N: usize> BasisList for &[usize; N] {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        BasisList::resolve(&self[..], g, what)
    }
}

impl BasisList for &Vec<usize> {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        BasisList::resolve(&self[..], g, what)
    }
}

impl BasisList for Vec<usize> {
    fn resolve(self, _: &LieAlgebra, _: &str) -> Result<Vec<usize>, ReductionError> {
        Ok(self)
    }
}

impl BasisList for &[&str] {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        g.indices_of(what, self).map_err(|e| match e {
            lie_core::Error::NameNotInBasis {
                what,
                name,
                given,
                basis,
            } => ReductionError::BadList {
                what,
                given: given.join(","),
                basis: basis.join(","),
                reason: format!("'{name}' is not a basis element"),
            },
            other => ReductionError::Core(other),
        })
    }
}

impl<const N: usize> BasisList for &[&str; N] {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        BasisList::resolve(&self[..], g, what)
    }
}

impl BasisList for &Vec<&str> {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        BasisList::resolve(&self[..], g, what)
    }
}

impl BasisList for &[String] {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        let names: Vec<&str> = self.iter().map(String::as_str).collect();
        BasisList::resolve(&names[..], g, what)
    }
}

impl BasisList for &Vec<String> {
    fn resolve(self, g: &LieAlgebra, what: &str) -> Result<Vec<usize>, ReductionError> {
        BasisList::resolve(&self[..], g, what)
    }
}

/// The product order a builder uses.
#[derive(Clone, Debug)]
enum OrderChoice {
    /// The basis order.
    Basis,
    /// As given (or the error of resolving it).
    Given(Result<Vec<usize>, ReductionError>),
    /// An adapted (Malcev-type) order.
    Adapted,
}

/// The named arguments of a Wei–Norman system `S` ([`WeiNorman`],
/// [`ClosedFormWeiNorman`] or [`NumericWeiNorman`]): the product order and,
/// for the exact systems, the inputs. Made by `S::builder(&g)`; `build`
/// derives the system.
///
/// The factorisation `g(t) = prod_(a in order) exp(-v_a(t) a_a)` needs a
/// product order (a permutation of the basis) and the inputs, the basis
/// elements `a_a` whose controls `b_a` are not zero. Both are lists of
/// basis elements, given by index (`&[0, 1]`) or by name (`&["a1", "a2"]`)
/// through [`BasisList`]; a [`WeiNormanBuilder`] collects them for
/// [`WeiNorman`], [`ClosedFormWeiNorman`] and [`NumericWeiNorman`].
///
/// # Methods
///
/// - [`order`](Self::order): The order of the factorisation `g = prod_(a in order) exp(-v_a a_a)` (default: the basis order)
/// - [`inputs`](Self::inputs): The basis elements with non-zero controls `b_a` (default: all)
/// - [`adapted_order`](Self::adapted_order): An adapted (Malcev-type) product order, in which the system is integrable by quadratures
/// - [`build`](Self::build): Derives the system
/// - [`inputs`](Self::inputs): The basis elements with non-zero controls `b_a` (default: all)
/// - [`build`](Self::build): Derives the closed-form system
/// - [`build`](Self::build): Assembles the numeric right-hand side
///
/// # Examples
///
/// ```
/// use lie_reduction::{ClosedFormWeiNorman, WeiNorman};
/// use lie_core::catalogue;
///
/// let car = catalogue::kinematic_car();
/// let by_name = WeiNorman::builder(&car).inputs(&["a1", "a2"]).build().unwrap();
/// let by_index = WeiNorman::builder(&car).inputs(&[0, 1]).build().unwrap();
/// assert_eq!(by_name.equations(), by_index.equations());
/// let adapted = WeiNorman::builder(&car).adapted_order().build().unwrap();
/// assert!(adapted.quadratures());
/// let se2 = ClosedFormWeiNorman::builder(&catalogue::se2()).order(&[0, 2, 1]).build().unwrap();
/// assert_eq!(se2.order(), [0, 2, 1]);
/// ```
#[derive(Clone, Debug)]
pub struct WeiNormanBuilder<'a, S> {
    algebra: &'a LieAlgebra,
    order: OrderChoice,
    inputs: Option<Result<Vec<usize>, ReductionError>>,
    progress: Progress,
    system: PhantomData<fn() -> S>,
}

impl<'a, S> WeiNormanBuilder<'a, S> {
    pub(crate) fn new(algebra: &'a LieAlgebra) -> WeiNormanBuilder<'a, S> {
        WeiNormanBuilder {
            algebra,
            order: OrderChoice::Basis,
            inputs: None,
            progress: Progress::new(),
            system: PhantomData,
        }
    }

    /// The order of the factorisation `g = prod_(a in order) exp(-v_a a_a)`
    /// (default: the basis order).
    pub fn order(mut self, order: impl BasisList) -> Self {
        self.order = OrderChoice::Given(order.resolve(self.algebra, "order"));
        self
    }

    fn with_inputs(mut self, inputs: impl BasisList) -> Self {
        self.inputs = Some(inputs.resolve(self.algebra, "inputs"));
        self
    }

    /// The algebra, the order and the inputs (the errors of the inputs
    /// first, then those of the order).
    fn resolve(self) -> Result<(&'a LieAlgebra, Vec<usize>, Vec<usize>), ReductionError> {
        let g = self.algebra;
        let all = || (0..g.dim()).collect::<Vec<usize>>();
        let inputs = self.inputs.unwrap_or_else(|| Ok(all()))?;
        let order = match self.order {
            OrderChoice::Basis => all(),
            OrderChoice::Given(order) => order?,
            OrderChoice::Adapted => {
                g.malcev_order()
                    .ok_or_else(|| ReductionError::NotPolynomial {
                        algebra: g.name().to_string(),
                        order: "automatic".into(),
                        hint: " (no adapted order of this basis exists)".into(),
                    })?
            }
        };
        Ok((g, order, inputs))
    }
}

impl WeiNormanBuilder<'_, WeiNorman> {
    /// The basis elements with non-zero controls `b_a` (default: all).
    pub fn inputs(self, inputs: impl BasisList) -> Self {
        self.with_inputs(inputs)
    }

    /// Reports the derivation's progress (columns of `M(v)` done, of
    /// `n`) to `progress` and stops it with
    /// [`ReductionError::Interrupted`] once its cancel flag is set (the
    /// default handle does neither; the result never depends on it).
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{catalogue, Progress};
    /// use lie_reduction::{ReductionError, WeiNorman};
    ///
    /// let g = catalogue::by_name("chained:8").unwrap();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let e = WeiNorman::builder(&g).progress(&stop).build().unwrap_err();
    /// assert!(matches!(e, ReductionError::Interrupted(_)));
    /// assert!(WeiNorman::builder(&g).progress(&Progress::new()).build().is_ok());
    /// ```
    pub fn progress(mut self, progress: &Progress) -> Self {
        self.progress = progress.clone();
        self
    }

    /// An adapted (Malcev-type) product order, in which the system is
    /// integrable by quadratures.
    pub fn adapted_order(mut self) -> Self {
        self.order = OrderChoice::Adapted;
        self
    }

    /// Derives the system.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order or inputs,
    /// [`ReductionError::NotPolynomial`] if the algebra is not nilpotent,
    /// has no adapted order (for [`WeiNormanBuilder::adapted_order`]) or the
    /// system in this order is not polynomial (the message names an order
    /// that works), [`ReductionError::WorkLimit`] past
    /// [`WeiNorman::MAX_WORK`], [`ReductionError::Interrupted`] when the
    /// [`WeiNormanBuilder::progress`] handle is cancelled.
    pub fn build(self) -> Result<WeiNorman, ReductionError> {
        let progress = self.progress.clone();
        let (g, order, inputs) = self.resolve()?;
        WeiNorman::derive(g, order, inputs, &progress)
    }
}

impl WeiNormanBuilder<'_, ClosedFormWeiNorman> {
    /// The basis elements with non-zero controls `b_a` (default: all).
    pub fn inputs(self, inputs: impl BasisList) -> Self {
        self.with_inputs(inputs)
    }

    /// Derives the closed-form system.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order or inputs,
    /// [`ReductionError::NotPolynomial`] when some `ad(a_k)` has eigenvalues
    /// outside `{0, ±1, ±i}` or the algebra is too large for the cofactor
    /// formula (dimension above 4).
    pub fn build(self) -> Result<ClosedFormWeiNorman, ReductionError> {
        let (g, order, inputs) = self.resolve()?;
        ClosedFormWeiNorman::derive(g, order, inputs)
    }
}

impl WeiNormanBuilder<'_, NumericWeiNorman> {
    /// Assembles the numeric right-hand side.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad order.
    pub fn build(self) -> Result<NumericWeiNorman, ReductionError> {
        let (g, order, _) = self.resolve()?;
        NumericWeiNorman::derive(g, order)
    }
}
