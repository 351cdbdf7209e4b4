//! Homogeneous spaces `G/H` of a nilpotent group.

use std::collections::HashMap;

use lie_core::poly_map::{invert_near_identity, substitute_all};
use lie_core::{LieAlgebra, Poly, Progress, Subspace, Var};
use lie_groups::{Coordinates, ExactGroup};

use crate::action::PolynomialAction;
use crate::error::HomogeneousError;

/// The homogeneous space `G/H`.
///
/// For a subalgebra `h` spanned by some basis elements, the other basis
/// elements span a complement. In either kind of coordinates on `G`, the
/// *section* `g_1(y)` is the element whose coordinates are `y_1..y_k` on
/// the complement (in basis order) and zero on `h`, and `h(z)` the element
/// with `z_1..z_m` on `h` and zero elsewhere. Every `g` factorises uniquely
/// as `g = g_1(y) h(z)`: the map `(y, z) -> coordinates of g_1(y) h(z)` is
/// the identity plus higher terms and is inverted exactly
/// ([`lie_core::poly_map::invert_near_identity`]). `G` acts on `G/H` by
/// `Phi(g, y) = y(g g_1(y))`, the left action of Section 2 of the paper,
/// and its fundamental fields are those of that action.
///
/// For the rigid body's `G_4` in coordinates of the first kind and the
/// centre `h = <a_4>`, this gives the paper's `Phi((a,b,c,d), y) = (y1 + a,
/// y2 + b, y3 + c + (a y2 - b y1)/2)` and `X^H_1 = -d_y1 - y2/2 d_y3`, ...,
/// `X^H_4 = 0` (Section 4.1).
///
/// # Methods
///
/// - [`new`](Self::new): `G/H` for `h` spanned by the basis elements `subgroup` (indices), in the given coordinates on `G`
/// - [`with_progress`](Self::with_progress): [`Quotient::new`] with progress reports and a cancel flag
/// - [`subgroup`](Self::subgroup): The basis indices of `h`
/// - [`complement`](Self::complement): The basis indices of the complement, on which the section lives
/// - [`quotient_vars`](Self::quotient_vars): The coordinates `y1..yk` of `G/H`
/// - [`subgroup_vars`](Self::subgroup_vars): The coordinates `z1..zm` of `H`
/// - [`factorisation`](Self::factorisation): The factorisation `g = g_1(y) h(z)`: `y` and `z` as polynomials in the coordinates `x1..xn` of `g`
/// - [`section`](Self::section): The coordinates on `G` of the section `g_1(y)`
/// - [`subgroup_element`](Self::subgroup_element): The coordinates on `G` of `h(z)`
/// - [`action`](Self::action): The left action of `G` on `G/H` (group coordinates `x1..xn`, state `y1..yk`)
///
/// # Examples
///
/// ```
/// use lie_homogeneous::Quotient;
/// use lie_groups::Coordinates;
/// use lie_core::{catalogue, Poly};
///
/// let g4 = catalogue::rigid_body();
/// let m = Quotient::new(&g4, &[3], Coordinates::First).unwrap();
/// let p = |s: &str| Poly::parse(s).unwrap();
/// assert_eq!(m.action().formulas()[2], p("y3 + x3 + (x1*y2 - x2*y1)/2"));
/// let f = m.action().fundamental_fields();
/// assert_eq!(f[0].to_string(), "-d_y1 - y2/2*d_y3");
/// assert!(f[3].is_zero());
/// ```
#[derive(Clone, Debug)]
pub struct Quotient {
    subgroup: Vec<usize>,
    complement: Vec<usize>,
    y: Vec<Var>,
    z: Vec<Var>,
    factor_y: Vec<Poly>,
    factor_z: Vec<Poly>,
    action: PolynomialAction,
}

impl Quotient {
    /// `G/H` for `h` spanned by the basis elements `subgroup` (indices), in
    /// the given coordinates on `G`.
    ///
    /// # Errors
    ///
    /// [`lie_core::Error::NotSubalgebra`] if they do not span a subalgebra,
    /// [`HomogeneousError::Dimension`] for an empty, full or out-of-range
    /// subgroup, the errors of [`ExactGroup::new`], and
    /// [`HomogeneousError::Factorisation`] if the factorisation is not
    /// polynomial.
    pub fn new(
        g: &LieAlgebra,
        subgroup: &[usize],
        coords: Coordinates,
    ) -> Result<Quotient, HomogeneousError> {
        Quotient::with_progress(g, subgroup, coords, &Progress::new())
    }

    /// [`Quotient::new`], telling `progress` how far the group's laws are
    /// ([`ExactGroup::with_progress`]) and stopping with
    /// [`HomogeneousError::Interrupted`] once its cancel flag is set (it
    /// is checked again after the factorisation and after the action).
    /// The result is that of [`Quotient::new`].
    ///
    /// # Errors
    ///
    /// Those of [`Quotient::new`], and [`HomogeneousError::Interrupted`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{catalogue, Progress};
    /// use lie_groups::Coordinates;
    /// use lie_homogeneous::{HomogeneousError, Quotient};
    ///
    /// let g4 = catalogue::rigid_body();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let e = Quotient::with_progress(&g4, &[3], Coordinates::First, &stop).unwrap_err();
    /// assert!(matches!(e, HomogeneousError::Interrupted(_)), "{e}");
    /// let m = Quotient::with_progress(&g4, &[3], Coordinates::First, &Progress::new()).unwrap();
    /// assert_eq!(m.complement(), &[0, 1, 2]);
    /// ```
    pub fn with_progress(
        g: &LieAlgebra,
        subgroup: &[usize],
        coords: Coordinates,
        progress: &Progress,
    ) -> Result<Quotient, HomogeneousError> {
        progress.check()?;
        let n = g.dim();
        let mut sub: Vec<usize> = subgroup.to_vec();
        sub.sort_unstable();
        sub.dedup();
        if sub.is_empty() || sub.len() >= n || sub.iter().any(|&i| i >= n) {
            return Err(HomogeneousError::Dimension {
                what: "subgroup basis elements (at least one, fewer than all, in range)".into(),
                expected: n,
                got: sub.len(),
            });
        }
        g.check_subalgebra(&Subspace::coordinate(n, &sub))?;
        let mut in_h = vec![false; n];
        for &i in &sub {
            in_h[i] = true;
        }
        let complement: Vec<usize> = (0..n).filter(|&i| !in_h[i]).collect();
        let group = ExactGroup::with_progress(g, coords, progress)?;
        let y = Var::indexed("y", complement.len());
        let z = Var::indexed("z", sub.len());
        let (x, yslots) = (group.x_vars().to_vec(), group.y_vars().to_vec());
        // Coordinates of g1(y) h(z): the product with x-slots <- section(y)
        // and y-slots <- h(z).
        let section: Vec<Poly> = place(n, &complement, &y);
        let hz: Vec<Poly> = place(n, &sub, &z);
        let mut map: HashMap<Var, Poly> = HashMap::new();
        for i in 0..n {
            map.insert(x[i], section[i].clone());
            map.insert(yslots[i], hz[i].clone());
        }
        let f: Vec<Poly> = group
            .compose_law()
            .iter()
            .map(|p| p.substitute(&map))
            .collect();
        // Unknowns w (w_i = y_k on complement slots, z_m on h slots) as x.
        let to_w: HashMap<Var, Var> = complement
            .iter()
            .enumerate()
            .map(|(k, &i)| (y[k], x[i]))
            .chain(sub.iter().enumerate().map(|(m, &i)| (z[m], x[i])))
            .collect();
        let fw: Vec<Poly> = f.iter().map(|p| p.rename(&to_w)).collect();
        let inv =
            invert_near_identity(&fw, &x, group.step()).ok_or(HomogeneousError::Factorisation)?;
        let factor_y: Vec<Poly> = complement.iter().map(|&i| inv[i].clone()).collect();
        let factor_z: Vec<Poly> = sub.iter().map(|&i| inv[i].clone()).collect();
        progress.check()?;
        // The action: y(x * g1(y)).
        let mut map: HashMap<Var, Poly> = HashMap::new();
        for i in 0..n {
            map.insert(yslots[i], section[i].clone());
        }
        let xg1: Vec<Poly> = group
            .compose_law()
            .iter()
            .map(|p| p.substitute(&map))
            .collect();
        let formulas = substitute_all(&factor_y, &x, &xg1);
        let action = PolynomialAction::new(group, &y, &x, formulas)?;
        progress.check()?;
        Ok(Quotient {
            subgroup: sub,
            complement,
            y,
            z,
            factor_y,
            factor_z,
            action,
        })
    }

    /// The basis indices of `h`.
    pub fn subgroup(&self) -> &[usize] {
        &self.subgroup
    }

    /// The basis indices of the complement, on which the section lives.
    pub fn complement(&self) -> &[usize] {
        &self.complement
    }

    /// The coordinates `y1..yk` of `G/H`.
    pub fn quotient_vars(&self) -> &[Var] {
        &self.y
    }

    /// The coordinates `z1..zm` of `H`.
    pub fn subgroup_vars(&self) -> &[Var] {
        &self.z
    }

    /// The factorisation `g = g_1(y) h(z)`: `y` and `z` as polynomials in
    /// the coordinates `x1..xn` of `g`.
    pub fn factorisation(&self) -> (&[Poly], &[Poly]) {
        (&self.factor_y, &self.factor_z)
    }

    /// The coordinates on `G` of the section `g_1(y)`.
    pub fn section(&self) -> Vec<Poly> {
        place(self.action.group().dim(), &self.complement, &self.y)
    }

    /// The coordinates on `G` of `h(z)`.
    pub fn subgroup_element(&self) -> Vec<Poly> {
        place(self.action.group().dim(), &self.subgroup, &self.z)
    }

    /// The left action of `G` on `G/H` (group coordinates `x1..xn`, state
    /// `y1..yk`).
    pub fn action(&self) -> &PolynomialAction {
        &self.action
    }
}

fn place(n: usize, slots: &[usize], vars: &[Var]) -> Vec<Poly> {
    let mut v = vec![Poly::zero(); n];
    for (&i, &var) in slots.iter().zip(vars) {
        v[i] = Poly::var(var);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    #[test]
    fn not_a_subalgebra() {
        let g4 = catalogue::rigid_body();
        let e = Quotient::new(&g4, &[0, 1], Coordinates::First).unwrap_err();
        assert!(e.to_string().contains("not a subalgebra"), "{e}");
        assert!(Quotient::new(&g4, &[], Coordinates::First).is_err());
        assert!(Quotient::new(&g4, &[9], Coordinates::First).is_err());
    }

    #[test]
    fn factorisation_reconstructs_g() {
        let g4 = catalogue::rigid_body();
        for coords in [Coordinates::First, Coordinates::second(4)] {
            let m = Quotient::new(&g4, &[2, 3], coords).unwrap();
            let group = m.action().group();
            let (fy, fz) = m.factorisation();
            // g1(y(x)) h(z(x)) = x.
            let mut map = HashMap::new();
            for (k, &i) in m.complement().iter().enumerate() {
                map.insert(group.x_vars()[i], fy[k].clone());
            }
            for (k, &i) in m.subgroup().iter().enumerate() {
                map.insert(group.y_vars()[i], fz[k].clone());
            }
            for &i in m.subgroup() {
                map.entry(group.x_vars()[i]).or_insert_with(Poly::zero);
            }
            for &i in m.complement() {
                map.entry(group.y_vars()[i]).or_insert_with(Poly::zero);
            }
            for (i, p) in group.compose_law().iter().enumerate() {
                assert_eq!(p.substitute(&map), Poly::var(group.x_vars()[i]));
            }
        }
    }
}
