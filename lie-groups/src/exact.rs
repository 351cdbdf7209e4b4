//! Exact polynomial group laws of nilpotent Lie groups.
//!
//! For a nilpotent algebra `g` of step `s`, the connected and simply
//! connected group `G` has global coordinates of the first kind in which
//! the product is the truncated BCH series, `x * y = BCH(x, y)`, a
//! polynomial (Section 4 of the paper writes it for `G_4`). In an adapted
//! order (see [`lie_core::LieAlgebra::malcev_order`]), and in many others, coordinates of the
//! second kind are global too: the map `tau` from second- to first-kind
//! coordinates, `exp(x_(p_1) a_(p_1)) ... exp(x_(p_n) a_(p_n)) =
//! exp(tau(x))`, is computed by `n - 1` BCH products, and its inverse
//! `sigma` by triangular back-substitution (`tau(x) = x + (terms of degree
//! >= 2)`). Then, in the second kind, `x * y = sigma(BCH(tau x, tau y))`
//! and `x^-1 = sigma(-tau x)`. Where the back-substitution is impossible
//! the chart is not global with polynomial inverse and
//! [`ExactGroup::new`] says so, naming an adapted order that works.
//!
//! Also exact, as polynomial matrices in `x`:
//! - `Ad(g)`, column `j` the coefficients of `Ad(g) a_j`: `exp(ad X)` in
//!   the first kind, `prod_k exp(x_(p_k) ad a_(p_k))` in the second;
//! - the right-trivialised derivative `g' g^-1 = R(x) x'`:
//!   `sum_k ad_X^k / (k+1)!` in the first kind, columns
//!   `Ad(exp(x_(p_1) a_(p_1)) ... exp(x_(p_(k-1)) a_(p_(k-1)))) a_(p_k)` in
//!   the second (the paper's `R_(g^-1*g)(g')` for `G_4`);
//! - the left-trivialised derivative `g^-1 g' = L(x) x'`:
//!   `sum_k (-ad_X)^k / (k+1)!`, resp. columns
//!   `Ad(exp(-x_(p_n) a_(p_n)) ... exp(-x_(p_(k+1)) a_(p_(k+1)))) a_(p_k)`.
//!
//! Variables: `x1..xn` for the first argument, `y1..yn` for the second.
//!
//! # Examples
//!
//! The composition law of `G_4` in coordinates of the second kind, as the
//! paper prints it (Section 4.1) with `(a,b,c,d) = (x1,x2,x3,x4)` and
//! `(a',b',c',d') = (y1,y2,y3,y4)`:
//!
//! ```
//! use lie_groups::{Coordinates, ExactGroup};
//! use lie_core::{catalogue, Poly};
//!
//! let g4 = catalogue::rigid_body();
//! let group = ExactGroup::new(&g4, Coordinates::second(4)).unwrap();
//! let p = |s: &str| Poly::parse(s).unwrap();
//! assert_eq!(group.product()[2], p("x3 + y3 - x2*y1"));
//! assert_eq!(
//!     group.product()[3],
//!     p("x4 + y4 - x3*(y1 + y2) + x2*y1*(x2 + 2*y2 + y1)/2")
//! );
//! ```

use std::collections::HashMap;

use lie_core::poly_map::{invert_near_identity, substitute_all};
use lie_core::{CompiledPolys, LieAlgebra, Poly, Rational, Var};

use crate::bch::{BchSeries, ad_series, inv_factorial};
use crate::coordinates::Coordinates;
use crate::error::GroupError;

/// The exact group laws of a nilpotent algebra in coordinates of the first
/// or second kind (see the module docs).
#[derive(Clone, Debug)]
pub struct ExactGroup {
    algebra: LieAlgebra,
    coords: Coordinates,
    step: usize,
    x: Vec<Var>,
    y: Vec<Var>,
    to_first: Vec<Poly>,
    from_first: Vec<Poly>,
    product: Vec<Poly>,
    inverse: Vec<Poly>,
}

fn poly_vector(vars: &[Var]) -> Vec<Poly> {
    vars.iter().map(|&v| Poly::var(v)).collect()
}

fn order_names(g: &LieAlgebra, order: &[usize]) -> String {
    order
        .iter()
        .map(|&i| g.basis()[i].as_str())
        .collect::<Vec<_>>()
        .join(",")
}

impl ExactGroup {
    /// Derives the laws of `g` in the given coordinates.
    ///
    /// # Errors
    ///
    /// [`GroupError::NotNilpotent`] if `g` is not nilpotent,
    /// [`GroupError::BadOrder`] for an order that is not a permutation,
    /// [`GroupError::NonPolynomialChart`] if the second-kind chart in that
    /// order has no polynomial inverse.
    pub fn new(g: &LieAlgebra, coords: Coordinates) -> Result<ExactGroup, GroupError> {
        let step = g.step().ok_or_else(|| GroupError::NotNilpotent {
            algebra: g.name().to_string(),
        })?;
        let n = g.dim();
        if let Coordinates::Second { order } = &coords {
            Coordinates::second_with_order(g, order)?;
        }
        let bch = BchSeries::cached(step);
        let x = Var::indexed("x", n);
        let y = Var::indexed("y", n);
        let xs = poly_vector(&x);
        let ys = poly_vector(&y);
        let (to_first, from_first, product, inverse) = match &coords {
            Coordinates::First => {
                let product = bch.eval(g, &xs, &ys);
                let inverse = xs.iter().map(|p| -p).collect();
                (xs.clone(), xs.clone(), product, inverse)
            }
            Coordinates::Second { order } => {
                let tau = second_to_first(g, &bch, order, &xs);
                let sigma = invert_near_identity(&tau, &x, step).ok_or_else(|| {
                    GroupError::NonPolynomialChart {
                        order: order_names(g, order),
                        suggestion: match g.malcev_order() {
                            Some(o) => order_names(g, &o),
                            None => "none exists for this basis; change the basis".into(),
                        },
                    }
                })?;
                let tau_y: Vec<Poly> = {
                    let rename: HashMap<Var, Var> =
                        x.iter().copied().zip(y.iter().copied()).collect();
                    tau.iter().map(|p| p.rename(&rename)).collect()
                };
                let z = bch.eval(g, &tau, &tau_y);
                let product = substitute_all(&sigma, &x, &z);
                let neg: Vec<Poly> = tau.iter().map(|p| -p).collect();
                let inverse = substitute_all(&sigma, &x, &neg);
                (tau, sigma, product, inverse)
            }
        };
        Ok(ExactGroup {
            algebra: g.clone(),
            coords,
            step,
            x,
            y,
            to_first,
            from_first,
            product,
            inverse,
        })
    }

    /// The algebra.
    pub fn algebra(&self) -> &LieAlgebra {
        &self.algebra
    }

    /// The coordinates.
    pub fn coordinates(&self) -> &Coordinates {
        &self.coords
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.algebra.dim()
    }

    /// The nilpotency step.
    pub fn step(&self) -> usize {
        self.step
    }

    /// The variables `x1..xn` of the first argument.
    pub fn x_vars(&self) -> &[Var] {
        &self.x
    }

    /// The variables `y1..yn` of the second argument.
    pub fn y_vars(&self) -> &[Var] {
        &self.y
    }

    /// The identity, `0` in both kinds.
    pub fn identity(&self) -> Vec<Rational> {
        vec![Rational::ZERO; self.dim()]
    }

    /// The coordinates of `x * y`, polynomials in `x1..xn, y1..yn`.
    pub fn product(&self) -> &[Poly] {
        &self.product
    }

    /// The coordinates of `x^-1`, polynomials in `x1..xn`.
    pub fn inverse(&self) -> &[Poly] {
        &self.inverse
    }

    /// The first-kind coordinates of the element with these coordinates
    /// (`tau`; the identity map for the first kind), in `x1..xn`.
    pub fn to_first_kind(&self) -> &[Poly] {
        &self.to_first
    }

    /// The coordinates, in this kind, of `exp(sum_i x_i a_i)` (`sigma`), in
    /// `x1..xn`; the exponential map of the group in these coordinates.
    pub fn from_first_kind(&self) -> &[Poly] {
        &self.from_first
    }

    fn unit(&self, j: usize) -> Vec<Poly> {
        let mut v = vec![Poly::zero(); self.dim()];
        v[j] = Poly::one();
        v
    }

    /// `exp(t ad a_i) v`.
    fn exp_ad_basis(&self, i: usize, t: &Poly, v: &[Poly]) -> Vec<Poly> {
        let mut e = vec![Poly::zero(); self.dim()];
        e[i] = t.clone();
        ad_series(&self.algebra, &e, v, inv_factorial, self.step)
    }

    fn columns_to_matrix(&self, cols: Vec<Vec<Poly>>) -> Vec<Vec<Poly>> {
        let n = self.dim();
        (0..n)
            .map(|i| (0..n).map(|j| cols[j][i].clone()).collect())
            .collect()
    }

    /// `Ad(x)` as a polynomial matrix: entry `[i][j]` is the coefficient of
    /// `a_i` in `Ad(x) a_j`.
    pub fn adjoint(&self) -> Vec<Vec<Poly>> {
        let n = self.dim();
        let g = &self.algebra;
        let xs = poly_vector(&self.x);
        let cols = (0..n)
            .map(|j| match &self.coords {
                Coordinates::First => ad_series(g, &xs, &self.unit(j), inv_factorial, self.step),
                Coordinates::Second { order } => {
                    let mut v = self.unit(j);
                    for &p in order.iter().rev() {
                        v = self.exp_ad_basis(p, &xs[p], &v);
                    }
                    v
                }
            })
            .collect();
        self.columns_to_matrix(cols)
    }

    /// The right-trivialised derivative: `g' g^-1 = sum_i (R(x) x')_i a_i`,
    /// entry `[i][j]` of `R`.
    pub fn right_trivialized(&self) -> Vec<Vec<Poly>> {
        self.trivialized(true)
    }

    /// The left-trivialised derivative: `g^-1 g' = sum_i (L(x) x')_i a_i`,
    /// entry `[i][j]` of `L`.
    pub fn left_trivialized(&self) -> Vec<Vec<Poly>> {
        self.trivialized(false)
    }

    fn trivialized(&self, right: bool) -> Vec<Vec<Poly>> {
        let n = self.dim();
        let g = &self.algebra;
        let xs = poly_vector(&self.x);
        let mut cols = vec![Vec::new(); n];
        match &self.coords {
            Coordinates::First => {
                let coeff = |k: usize| {
                    let c = inv_factorial(k + 1);
                    if !right && k % 2 == 1 { -c } else { c }
                };
                for (j, col) in cols.iter_mut().enumerate() {
                    *col = ad_series(g, &xs, &self.unit(j), coeff, self.step);
                }
            }
            Coordinates::Second { order } => {
                for (k, &p) in order.iter().enumerate() {
                    let mut v = self.unit(p);
                    if right {
                        for &m in order[..k].iter().rev() {
                            v = self.exp_ad_basis(m, &xs[m], &v);
                        }
                    } else {
                        for &m in &order[k + 1..] {
                            v = self.exp_ad_basis(m, &-&xs[m], &v);
                        }
                    }
                    cols[p] = v;
                }
            }
        }
        self.columns_to_matrix(cols)
    }

    /// `x * y` at exact points.
    ///
    /// # Errors
    ///
    /// [`GroupError::Dimension`] for vectors of the wrong length.
    pub fn compose_exact(
        &self,
        x: &[Rational],
        y: &[Rational],
    ) -> Result<Vec<Rational>, GroupError> {
        self.check_len("x", x.len())?;
        self.check_len("y", y.len())?;
        let mut map: HashMap<Var, Rational> = HashMap::new();
        for (v, c) in self.x.iter().zip(x).chain(self.y.iter().zip(y)) {
            map.insert(*v, c.clone());
        }
        Ok(eval_all(&self.product, &map))
    }

    /// `x^-1` at an exact point.
    ///
    /// # Errors
    ///
    /// [`GroupError::Dimension`] for a vector of the wrong length.
    pub fn inverse_exact(&self, x: &[Rational]) -> Result<Vec<Rational>, GroupError> {
        self.check_len("x", x.len())?;
        let map: HashMap<Var, Rational> = self.x.iter().copied().zip(x.iter().cloned()).collect();
        Ok(eval_all(&self.inverse, &map))
    }

    fn check_len(&self, what: &str, got: usize) -> Result<(), GroupError> {
        if got == self.dim() {
            Ok(())
        } else {
            Err(GroupError::Dimension {
                what: what.to_string(),
                expected: self.dim(),
                got,
            })
        }
    }

    /// The product compiled for `f64` evaluation, inputs `x1..xn, y1..yn`.
    pub fn compiled_product(&self) -> CompiledPolys {
        let vars: Vec<Var> = self.x.iter().chain(&self.y).copied().collect();
        CompiledPolys::new(&self.product, &vars).expect("the product is a polynomial in x and y")
    }

    /// Compiles polynomials in `x1..xn` (the inverse, the conversions, or
    /// the flattened entries of a matrix) for `f64` evaluation.
    pub fn compile_in_x(&self, polys: &[Poly]) -> CompiledPolys {
        CompiledPolys::new(polys, &self.x).expect("the laws are polynomials in x")
    }
}

fn eval_all(polys: &[Poly], map: &HashMap<Var, Rational>) -> Vec<Rational> {
    polys
        .iter()
        .map(|p| {
            p.eval_exact(map)
                .as_constant()
                .expect("all variables have values")
        })
        .collect()
}

/// First-kind coordinates of `prod_k exp(x_(p_k) a_(p_k))`.
fn second_to_first(g: &LieAlgebra, bch: &BchSeries, order: &[usize], xs: &[Poly]) -> Vec<Poly> {
    let n = g.dim();
    let single = |i: usize| {
        let mut v = vec![Poly::zero(); n];
        v[i] = xs[i].clone();
        v
    };
    let mut w = single(*order.last().expect("non-empty basis"));
    for &p in order[..n - 1].iter().rev() {
        w = bch.eval(g, &single(p), &w);
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    fn p(s: &str) -> Poly {
        Poly::parse(s).unwrap()
    }

    #[test]
    fn heisenberg_first_kind() {
        let g = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
        assert_eq!(g.product()[2], p("x3 + y3 + x1*y2/2 - x2*y1/2"));
        assert_eq!(g.inverse()[2], p("-x3"));
    }

    #[test]
    fn not_nilpotent_is_an_error() {
        let e = ExactGroup::new(&catalogue::sl2(), Coordinates::First).unwrap_err();
        assert!(e.to_string().contains("numeric laws are available"), "{e}");
    }

    #[test]
    fn any_order_of_heisenberg_works() {
        let h = catalogue::heisenberg();
        let c = Coordinates::second_with_order(&h, &[2, 1, 0]).unwrap();
        let g = ExactGroup::new(&h, c).unwrap();
        // exp(x3 a3) exp(x2 a2) exp(x1 a1) = exp(x1 a1 + x2 a2 + (x3 - x1 x2/2) a3)
        assert_eq!(g.to_first_kind()[2], p("x3 - x1*x2/2"));
        assert_eq!(g.from_first_kind()[2], p("x3 + x1*x2/2"));
    }
}
