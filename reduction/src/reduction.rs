//! The reduction theorem (Theorem 1 of the paper, teor_reduccion).

use std::collections::HashMap;

use nalgebra::DMatrix;

use lie_core::poly_map::substitute_all;
use lie_core::{LieAlgebra, Poly, Progress, Var};
use lie_groups::{Coordinates, MatrixRepresentation};
use lie_homogeneous::Quotient;

use crate::builder::BasisList;
use crate::error::ReductionError;
use crate::wei_norman::{check_inputs, solve_unipotent};

/// The reduction of the Lie system of `G` to `G/H` and `H` (see the module
/// docs).
///
/// Every solution of (tdepvfG) on `G` factorises as `g(t) = g_1(t) h(t)`
/// where `g_1(t) = g_1(y(t))` is the section over a solution `y(t)` of the
/// Lie system on `G/H`,
///
/// ```text
/// y' = sum_a b_a(t) X^H_a(y),   y(0) = 0,
/// ```
///
/// and `h(t)` solves a Lie system on the subgroup `H`,
///
/// ```text
/// h' h^-1 = -Ad(g_1^-1) ( sum_a b_a a_a + g_1' g_1^-1 )  in  T_e H.    (eq:--5)
/// ```
///
/// [`Reduction`] derives both systems exactly for nilpotent algebras:
/// `X^H_a` from [`lie_homogeneous::Quotient`], `g_1' g_1^-1 = R(y~) y~'`
/// with the right-trivialised derivative of the group, `Ad(g_1^-1)` from
/// the exact `Ad` at the inverse of the section, and `z'` from
/// `R_H(z) z' = h' h^-1`. That the right-hand side lies in `h` is checked,
/// not assumed. [`Reduction::reconstruct`] gives `g = g_1(y) h(z)`.
/// For any algebra with a matrix representation, [`reduced_generator`]
/// evaluates (eq:--5) numerically from a given `g_1(t)` and `g_1'(t)`.
///
/// # Methods
///
/// - [`builder`](Self::builder): The builder of the reduction of the Lie system of the nilpotent algebra `g` by a subgroup: [`ReductionBuilder::subgroup`], [`ReductionBuilder::coordinates`], [`ReductionBuilder::inputs`], by basis name or index, [`ReductionBuilder::progress`]
/// - [`quotient`](Self::quotient): The homogeneous space `G/H` (section, factorisation, action)
/// - [`inputs`](Self::inputs): The inputs
/// - [`b_vars`](Self::b_vars): The controls `b1..bn`
/// - [`quotient_system`](Self::quotient_system): `y'` as polynomials in `y` and `b`: the Lie system on `G/H`
/// - [`subgroup_system`](Self::subgroup_system): `z'` as polynomials in `y`, `z` and `b`: the Lie system on `H`
/// - [`reconstruct`](Self::reconstruct): The coordinates on `G` of `g_1(y) h(z)`
/// - [`subgroup_system_along`](Self::subgroup_system_along): Substitutes the closed forms of `y` (polynomials in other variables, e.g. of time) into the subgroup system
///
/// # Examples
///
/// The rigid body reduced by the centre, in coordinates of the first kind
/// (Section 4.1): the system on `G_4/H` is (Lie_sys_H3_hom_sp1).
///
/// ```
/// use lie_reduction::Reduction;
/// use lie_groups::Coordinates;
/// use lie_core::{catalogue, Poly};
///
/// let r = Reduction::builder(&catalogue::rigid_body())
///     .subgroup(&["a4"])
///     .coordinates(Coordinates::First)
///     .inputs(&["a1", "a2"])
///     .build()
///     .unwrap();
/// let p = |s: &str| Poly::parse(s).unwrap();
/// assert_eq!(r.quotient_system()[0], p("-b1"));
/// assert_eq!(r.quotient_system()[2], p("(b2*y1 - b1*y2)/2"));
/// ```
#[derive(Clone, Debug)]
pub struct Reduction {
    quotient: Quotient,
    inputs: Vec<usize>,
    b: Vec<Var>,
    quotient_system: Vec<Poly>,
    subgroup_system: Vec<Poly>,
}

/// The named arguments of a [`Reduction`]: the subgroup, the coordinates
/// and the inputs. Made by [`Reduction::builder`].
#[derive(Clone, Debug)]
pub struct ReductionBuilder<'a> {
    algebra: &'a LieAlgebra,
    subgroup: Result<Vec<usize>, ReductionError>,
    coords: Coordinates,
    inputs: Option<Result<Vec<usize>, ReductionError>>,
    progress: Progress,
}

impl ReductionBuilder<'_> {
    /// The basis elements spanning the subalgebra `h` of the subgroup `H`
    /// (required).
    pub fn subgroup(mut self, subgroup: impl BasisList) -> Self {
        self.subgroup = subgroup.resolve(self.algebra, "subgroup");
        self
    }

    /// The coordinates on `G` (and on `G/H` and `H`; default: first kind).
    pub fn coordinates(mut self, coords: Coordinates) -> Self {
        self.coords = coords;
        self
    }

    /// The basis elements with non-zero controls `b_a` (default: all).
    pub fn inputs(mut self, inputs: impl BasisList) -> Self {
        self.inputs = Some(inputs.resolve(self.algebra, "inputs"));
        self
    }

    /// Reports the derivation's progress to `progress` and stops it with
    /// [`ReductionError::Interrupted`] once its cancel flag is set, with
    /// nothing partial returned. It is told, in turn, the group's laws
    /// ([`lie_groups::ExactGroup::with_progress`]), the columns of `Ad`
    /// and `R` ([`lie_groups::ExactGroup::derive_adjoint_and_right`]; the
    /// reduction never reads `L`), and the
    /// steps of the reduction (before each: an input's field, a section
    /// coordinate, the inverse at the section, a column of `Ad`, a row of
    /// `R_H`, the solve for `H`; then all of them done). The result does
    /// not depend on it.
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{catalogue, Progress};
    /// use lie_reduction::{Reduction, ReductionError};
    ///
    /// let g = catalogue::rigid_body();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let e = Reduction::builder(&g).subgroup(&["a4"]).progress(&stop).build().unwrap_err();
    /// assert!(matches!(e, ReductionError::Interrupted(_)), "{e}");
    /// let r = Reduction::builder(&g).subgroup(&["a4"]).progress(&Progress::new()).build();
    /// assert!(r.is_ok());
    /// ```
    pub fn progress(mut self, progress: &Progress) -> Self {
        self.progress = progress.clone();
        self
    }

    /// Derives the reduction.
    ///
    /// # Errors
    ///
    /// [`ReductionError::BadList`] for a bad subgroup or inputs list, the
    /// errors of [`Quotient::new`] (not a subalgebra, empty or full, not
    /// nilpotent), [`ReductionError::NotInSubalgebra`] if the reduced
    /// right-hand side leaves `h`, [`ReductionError::NotPolynomial`] if `z'`
    /// is not polynomial, [`ReductionError::Interrupted`] when the
    /// [`ReductionBuilder::progress`] handle is cancelled.
    pub fn build(self) -> Result<Reduction, ReductionError> {
        let g = self.algebra;
        let subgroup = self.subgroup?;
        let inputs = self.inputs.unwrap_or_else(|| Ok((0..g.dim()).collect()))?;
        Reduction::derive(g, &subgroup, self.coords, inputs, &self.progress)
    }
}

impl Reduction {
    /// The builder of the reduction of the Lie system of the nilpotent
    /// algebra `g` by a subgroup: [`ReductionBuilder::subgroup`],
    /// [`ReductionBuilder::coordinates`], [`ReductionBuilder::inputs`], by
    /// basis name or index ([`ReductionBuilder::progress`] to report
    /// progress and stop).
    pub fn builder(g: &LieAlgebra) -> ReductionBuilder<'_> {
        ReductionBuilder {
            algebra: g,
            subgroup: Ok(Vec::new()),
            coords: Coordinates::First,
            inputs: None,
            progress: Progress::new(),
        }
    }

    /// Reduces the system of the nilpotent algebra `g` with controls on
    /// `inputs` by the subgroup spanned by the basis elements `subgroup`,
    /// in the given coordinates (see [`ReductionBuilder::build`]).
    fn derive(
        g: &LieAlgebra,
        subgroup: &[usize],
        coords: Coordinates,
        inputs: Vec<usize>,
        progress: &Progress,
    ) -> Result<Reduction, ReductionError> {
        let n = g.dim();
        check_inputs(g, &inputs)?;
        let quotient = Quotient::with_progress(g, subgroup, coords, progress)?;
        let group = quotient.action().group();
        group.derive_adjoint_and_right(progress)?;
        // Before each step, a tick of the steps done: an input's field, a
        // section coordinate, the inverse at the section, a column of Ad, a
        // row of R_H and the solve; then the last, all done.
        let quotient_dim = quotient.complement().len();
        let total = (inputs.len() + quotient_dim + 1 + n + quotient.subgroup().len() + 1) as u64;
        let mut done = 0u64;
        let mut tick = || {
            let r = progress.tick(done, total);
            done += 1;
            r
        };
        let b = Var::indexed("b", n);
        let x = group.x_vars();
        // Every step below runs over the non-zero entries of the laws'
        // sparse columns, with each substitution's map built once.
        let at = |values: &[Poly]| -> HashMap<Var, Poly> {
            x.iter().copied().zip(values.iter().cloned()).collect()
        };
        // y' = sum_a b_a X^H_a(y).
        let fields = quotient.action().fundamental_fields_sparse();
        let mut quotient_system = vec![Poly::zero(); quotient.complement().len()];
        for &a in &inputs {
            tick()?;
            for (i, c) in &fields[a] {
                quotient_system[*i] = &quotient_system[*i] + &(&Poly::var(b[a]) * c);
            }
        }
        drop(fields);
        // W = b + g1' g1^-1, g1' g1^-1 = R(y~) y~' with y~' the quotient
        // system placed on the complement.
        let section = at(&quotient.section());
        let right = group.right_trivialized_columns();
        let mut w = vec![Poly::zero(); n];
        for &i in &inputs {
            w[i] = Poly::var(b[i]);
        }
        for (k, &j) in quotient.complement().iter().enumerate() {
            tick()?;
            let yd = &quotient_system[k];
            if yd.is_zero() {
                continue;
            }
            for (i, r) in &right[j] {
                w[*i] = &w[*i] + &(&r.substitute(&section) * yd);
            }
        }
        // V = -Ad(g1^-1) W.
        tick()?;
        let g1_inv = at(&substitute_all(group.inverse_law(), x, &quotient.section()));
        let adjoint = group.adjoint_columns();
        let mut v = vec![Poly::zero(); n];
        for (j, wj) in w.iter().enumerate() {
            tick()?;
            if wj.is_zero() {
                continue;
            }
            for (i, a) in &adjoint[j] {
                v[*i] = &v[*i] - &(&a.substitute(&g1_inv) * wj);
            }
        }
        drop(w);
        let mut in_h = vec![false; n];
        for &i in quotient.subgroup() {
            in_h[i] = true;
        }
        if let Some(i) = (0..n).find(|&i| !in_h[i] && !v[i].is_zero()) {
            return Err(ReductionError::NotInSubalgebra {
                component: g.basis()[i].clone(),
                value: v[i].to_string(),
            });
        }
        // R_H(z) z' = v_h, R_H the h-block of R at h(z), by sparse rows.
        let hz = at(&quotient.subgroup_element());
        let sub = quotient.subgroup();
        let mut place = vec![usize::MAX; n];
        for (p, &i) in sub.iter().enumerate() {
            place[i] = p;
        }
        let mut r_at_h: Vec<Vec<(usize, Poly)>> = vec![Vec::new(); sub.len()];
        for (q, &j) in sub.iter().enumerate() {
            tick()?;
            for (i, r) in &right[j] {
                if in_h[*i] {
                    let e = r.substitute(&hz);
                    if !e.is_zero() {
                        r_at_h[place[*i]].push((q, e));
                    }
                }
            }
        }
        let rhs: Vec<Poly> = sub.iter().map(|&i| v[i].clone()).collect();
        let sub_order: Vec<usize> = group
            .coordinates()
            .order(n)
            .iter()
            .filter(|&&i| in_h[i])
            .map(|&i| place[i])
            .collect();
        tick()?;
        let subgroup_system = solve_unipotent(&r_at_h, &sub_order, &rhs).ok_or_else(|| {
            ReductionError::NotPolynomial {
                algebra: g.name().to_string(),
                order: sub
                    .iter()
                    .map(|&i| g.basis()[i].as_str())
                    .collect::<Vec<_>>()
                    .join(","),
                hint: " (the reduced system on H)".into(),
            }
        })?;
        tick()?;
        Ok(Reduction {
            quotient,
            inputs,
            b,
            quotient_system,
            subgroup_system,
        })
    }

    /// The homogeneous space `G/H` (section, factorisation, action).
    pub fn quotient(&self) -> &Quotient {
        &self.quotient
    }

    /// The inputs.
    pub fn inputs(&self) -> &[usize] {
        &self.inputs
    }

    /// The controls `b1..bn`.
    pub fn b_vars(&self) -> &[Var] {
        &self.b
    }

    /// `y'` as polynomials in `y` and `b`: the Lie system on `G/H`.
    pub fn quotient_system(&self) -> &[Poly] {
        &self.quotient_system
    }

    /// `z'` as polynomials in `y`, `z` and `b`: the Lie system on `H`.
    pub fn subgroup_system(&self) -> &[Poly] {
        &self.subgroup_system
    }

    /// The coordinates on `G` of `g_1(y) h(z)`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Dimension`] for vectors of the wrong length.
    pub fn reconstruct(&self, y: &[f64], z: &[f64]) -> Result<Vec<f64>, ReductionError> {
        let q = &self.quotient;
        if y.len() != q.complement().len() || z.len() != q.subgroup().len() {
            return Err(ReductionError::Dimension {
                what: "(y, z)".into(),
                expected: q.complement().len() + q.subgroup().len(),
                got: y.len() + z.len(),
            });
        }
        let group = q.action().group();
        let n = group.dim();
        let mut input = vec![0.0; 2 * n];
        for (k, &i) in q.complement().iter().enumerate() {
            input[i] = y[k];
        }
        for (k, &i) in q.subgroup().iter().enumerate() {
            input[n + i] = z[k];
        }
        Ok(group.compiled_compose().eval(&input))
    }

    /// Substitutes the closed forms of `y` (polynomials in other
    /// variables, e.g. of time) into the subgroup system.
    pub fn subgroup_system_along(&self, y: &[Poly]) -> Vec<Poly> {
        let map: HashMap<Var, Poly> = self
            .quotient
            .quotient_vars()
            .iter()
            .copied()
            .zip(y.iter().cloned())
            .collect();
        self.subgroup_system
            .iter()
            .map(|p| p.substitute(&map))
            .collect()
    }
}

/// (eq:--5) numerically, for any algebra with a matrix representation: the
/// coordinates of `h' h^-1 = -g_1^-1 (B + g_1' g_1^-1) g_1` with
/// `B = sum_a b_a A_a`, and the largest coefficient outside `h` (which is
/// zero when `g_1` projects onto a solution on `G/H`).
///
/// # Errors
///
/// [`ReductionError::Dimension`] for sizes that do not fit,
/// [`ReductionError::NotInSubalgebra`] for a singular `g_1`.
pub fn reduced_generator(
    rep: &MatrixRepresentation,
    subgroup: &[usize],
    g1: &DMatrix<f64>,
    g1_dot: &DMatrix<f64>,
    b: &[f64],
) -> Result<(Vec<f64>, f64), ReductionError> {
    let n = rep.algebra().dim();
    if b.len() != n {
        return Err(ReductionError::Dimension {
            what: "b".into(),
            expected: n,
            got: b.len(),
        });
    }
    let m = rep.size();
    if g1.nrows() != m || g1.ncols() != m || g1_dot.nrows() != m || g1_dot.ncols() != m {
        return Err(ReductionError::Dimension {
            what: "g1 and g1' (matrix size)".into(),
            expected: m,
            got: g1.nrows(),
        });
    }
    let inv = g1
        .clone()
        .try_inverse()
        .ok_or_else(|| ReductionError::NotInSubalgebra {
            component: "g1".into(),
            value: "singular matrix".into(),
        })?;
    let big_b = rep.element(b);
    let generator = -(&inv * (big_b + g1_dot * &inv) * g1);
    let (c, _) = rep.coordinates(&generator);
    let outside = (0..n)
        .filter(|i| !subgroup.contains(i))
        .fold(0.0f64, |a, i| a.max(c[i].abs()));
    Ok((c, outside))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;

    #[test]
    fn numeric_generator_is_the_theorem_formula() {
        // For g = exp(-t B) and g1 = exp(t C), h = g1^-1 g satisfies
        // h' h^-1 = -(C + g1^-1 B g1) = -Ad(g1^-1)(B + g1' g1^-1).
        let rep = MatrixRepresentation::builtin("so3").unwrap();
        let (b, c) = ([0.3, -0.7, 1.1], [0.5, 0.2, -0.4]);
        let t = 0.8;
        let cm = rep.element(&c);
        let g1 = (&cm * t).exp();
        let g1_dot = &cm * &g1;
        let (coords, _) = reduced_generator(&rep, &[0, 1, 2], &g1, &g1_dot, &b).unwrap();
        let inv = g1.clone().try_inverse().unwrap();
        let expected = -(&cm + &inv * rep.element(&b) * &g1);
        let (want, _) = rep.coordinates(&expected);
        for (x, y) in coords.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12, "{coords:?} vs {want:?}");
        }
        // Against the subgroup <a3> this generator has components outside.
        let (_, outside) = reduced_generator(&rep, &[2], &g1, &g1_dot, &b).unwrap();
        assert!(outside > 1e-3);
        assert!(reduced_generator(&rep, &[2], &g1, &g1_dot, &b[..2]).is_err());
    }

    #[test]
    fn exact_and_numeric_reductions_agree() {
        // The rigid body by its centre, first kind: along the section over
        // y, the exact subgroup system equals the numeric generator.
        let g = catalogue::rigid_body();
        let r = Reduction::builder(&g)
            .subgroup(&[3])
            .coordinates(Coordinates::First)
            .inputs(&[0, 1])
            .build()
            .unwrap();
        let rep = MatrixRepresentation::builtin("rigid-body").unwrap();
        let group = lie_groups::NumericGroup::new(rep.clone(), Coordinates::First);
        let y = [0.3, -0.2, 0.5];
        let bvals = [0.7, -0.4, 0.0, 0.0];
        // y' from the exact quotient system.
        let yvars = r.quotient().quotient_vars().to_vec();
        let vars: Vec<Var> = yvars.iter().chain(r.b_vars()).copied().collect();
        let vals: Vec<f64> = y.iter().chain(&bvals).copied().collect();
        let ydot: Vec<f64> = r
            .quotient_system()
            .iter()
            .map(|p| p.eval_f64(&vars, &vals).unwrap())
            .collect();
        // g1(y) = exp(y1 a1 + y2 a2 + y3 a3), g1' by a central difference.
        let h = 1e-6;
        let at = |s: f64| {
            let x = [
                y[0] + s * ydot[0],
                y[1] + s * ydot[1],
                y[2] + s * ydot[2],
                0.0,
            ];
            group.matrix(&x).unwrap()
        };
        let g1 = at(0.0);
        let g1_dot = (at(h) - at(-h)) / (2.0 * h);
        let (coords, outside) = reduced_generator(&rep, &[3], &g1, &g1_dot, &bvals).unwrap();
        assert!(outside < 1e-8, "{coords:?}");
        // h' h^-1 = z' a4 for the centre (R_H = 1).
        let zvars: Vec<Var> = yvars
            .iter()
            .chain(r.quotient().subgroup_vars())
            .chain(r.b_vars())
            .copied()
            .collect();
        let zvals: Vec<f64> = y.iter().chain(&[0.0]).chain(&bvals).copied().collect();
        let zdot = r.subgroup_system()[0].eval_f64(&zvars, &zvals).unwrap();
        assert!((coords[3] - zdot).abs() < 1e-8, "{} vs {zdot}", coords[3]);
    }
}
