//! Left actions `Phi: G x M -> M` and their fundamental vector fields.

use std::collections::{HashMap, HashSet};
use std::sync::OnceLock;

use num_dual::{Dual64, DualNum};

use lie_core::poly_map::substitute_all;
use lie_core::{CompiledPolys, Expr, Monomial, Poly, Var};
use lie_groups::ExactGroup;

use crate::error::{Axiom, HomogeneousError};
use crate::vector_field::{VectorField, format_components};

/// A left action in coordinates, evaluable over any dual-number type (so
/// `f64`, and [`Dual64`] for derivatives).
///
/// An action is written in coordinates: `g` in the coordinates of the first
/// or second kind of a group, `x` in coordinates of `M`. The axioms of a
/// left action are `Phi(e, x) = x` and `Phi(g, Phi(h, x)) = Phi(g h, x)`.
/// The fundamental vector field of `a_a` is (Section 2 of the paper, with
/// the design's sign)
///
/// ```text
/// X_a(x) = d/dt Phi(exp(-t a_a), x) |_(t=0),
/// ```
///
/// and with the bracket `[X,Y]^i = X^j d_j Y^i - Y^j d_j X^i` these satisfy
/// `[X_a, X_b] = X_[a_a, a_b]`. In both kinds of coordinates the
/// one-parameter subgroup `exp(-t a_a)` has coordinates `-t e_a`.
///
/// - [`Action`]: any smooth action, evaluated over dual numbers (num-dual)
///   so that its fundamental fields come by automatic differentiation
///   ([`fundamental_field_at`]);
/// - [`PolynomialAction`]: an action given by polynomial formulas over an
///   [`ExactGroup`], whose axioms, fundamental fields and bracket relations
///   are all checked exactly.
///
/// # Examples
///
/// The action of `G_4` on `R^2 x S^1`, (accion_rb_two_oscil_coord_can_2nd_class):
///
/// ```
/// use lie_homogeneous::PolynomialAction;
/// use lie_groups::{Coordinates, ExactGroup};
/// use lie_core::catalogue;
///
/// let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::second(4)).unwrap();
/// let phi = PolynomialAction::parse(
///     group,
///     &["x1", "x2", "theta"],
///     &["a", "b", "c", "d"],
///     &["x1 - a", "x2 - b", "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d"],
/// )
/// .unwrap(); // the axioms were checked exactly
/// let fields = phi.fundamental_fields();
/// assert_eq!(fields[0].to_string(), "d_x1 - x2^2*d_theta");
/// assert_eq!(fields[2].to_string(), "(2*x1 + 2*x2)*d_theta");
/// phi.check_bracket_relations().unwrap();
/// ```
pub trait Action {
    /// The dimension of the group.
    fn group_dim(&self) -> usize;
    /// The dimension of the space acted on.
    fn space_dim(&self) -> usize;
    /// `Phi(g, x)`.
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D>;
}

/// `X_a(x) = d/dt Phi(exp(-t a_a), x)` at `t = 0`, by forward-mode
/// automatic differentiation.
///
/// # Errors
///
/// [`HomogeneousError::Dimension`] for a bad index or point.
pub fn fundamental_field_at<A: Action>(
    action: &A,
    a: usize,
    x: &[f64],
) -> Result<Vec<f64>, HomogeneousError> {
    if a >= action.group_dim() {
        return Err(HomogeneousError::Dimension {
            what: "basis index".into(),
            expected: action.group_dim(),
            got: a,
        });
    }
    if x.len() != action.space_dim() {
        return Err(HomogeneousError::Dimension {
            what: "point".into(),
            expected: action.space_dim(),
            got: x.len(),
        });
    }
    let mut g = vec![Dual64::from_re(0.0); action.group_dim()];
    g[a] = Dual64::new(0.0, -1.0);
    let xd: Vec<Dual64> = x.iter().map(|&v| Dual64::from_re(v)).collect();
    Ok(action.act(&g, &xd).iter().map(|d| d.eps).collect())
}

/// Checks the action axioms numerically at sample points, with `compose`
/// the group law in the action's coordinates.
///
/// # Errors
///
/// [`HomogeneousError::ActionAxiom`] naming the axiom and the point.
pub fn check_axioms_at<A: Action>(
    action: &A,
    compose: impl Fn(&[f64], &[f64]) -> Vec<f64>,
    samples: &[(Vec<f64>, Vec<f64>, Vec<f64>)],
    tol: f64,
) -> Result<(), HomogeneousError> {
    let e = vec![0.0; action.group_dim()];
    for (g, h, x) in samples {
        let ex = action.act(&e, x);
        let d = max_diff(&ex, x);
        if d > tol {
            return Err(HomogeneousError::ActionAxiom {
                axiom: Axiom::Identity,
                detail: format!("at x = {x:?} the defect is {d:.3e}"),
            });
        }
        let left = action.act(g, &action.act(h, x));
        let right = action.act(&compose(g, h), x);
        let d = max_diff(&left, &right);
        if d > tol * (1.0 + right.iter().fold(0.0f64, |a, b| a.max(b.abs()))) {
            return Err(HomogeneousError::ActionAxiom {
                axiom: Axiom::Composition,
                detail: format!("at g = {g:?}, h = {h:?}, x = {x:?} the defect is {d:.3e}"),
            });
        }
    }
    Ok(())
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Evaluates a polynomial over a dual-number type.
pub(crate) fn eval_poly<D: DualNum<Primitive = f64>>(p: &Poly, vars: &[Var], values: &[D]) -> D {
    let mut sum = D::from(0.0);
    for (m, c) in p.terms() {
        let mut t = D::from(c.to_f64());
        for &(v, e) in m.pairs() {
            let i = vars
                .iter()
                .position(|&w| w == v)
                .expect("variable has a value");
            t *= values[i].powi(e as i32);
        }
        sum += t;
    }
    sum
}

/// A polynomial action over an exact group (see [`Action`]).
///
/// # Methods
///
/// - [`new`](Self::new): The action `Phi^i(g, x) = formulas[i]`, polynomials in `group_vars` (the coordinates of `g` in `group`'s kind) and `state`
/// - [`parse`](Self::parse): Parses the formulas; group coordinates are named `group_names`
/// - [`group`](Self::group): The group
/// - [`state`](Self::state): The state coordinates of `M`
/// - [`group_vars`](Self::group_vars): The names of the group coordinates in the formulas
/// - [`formulas`](Self::formulas): The formulas `Phi^i(g, x)`
/// - [`act_f64`](Self::act_f64): `Phi(g, x)` in `f64`, through the compiled formulas
/// - [`check_axioms`](Self::check_axioms): Checks `Phi(e, x) = x` and `Phi(g, Phi(h, x)) = Phi(g h, x)` exactly
/// - [`fundamental_fields`](Self::fundamental_fields): The fundamental fields `X_a(x) = d/dt Phi(exp(-t a_a), x)|_(t=0)`, derived exactly: `X_a^i = -dPhi^i/dg_a` at `g = e`
/// - [`fundamental_fields_sparse`](Self::fundamental_fields_sparse): The fundamental fields by their non-zero components `(i, X_a^i)`
/// - [`check_bracket_relations`](Self::check_bracket_relations): Checks `[X_a, X_b] = X_[a_a, a_b] = sum_k c_ab^k X_k` exactly
#[derive(Clone, Debug)]
pub struct PolynomialAction {
    group: ExactGroup,
    state: Vec<Var>,
    group_vars: Vec<Var>,
    formulas: Vec<Poly>,
    /// The formulas compiled for `f64`, on first use.
    compiled: OnceLock<CompiledPolys>,
}

impl PolynomialAction {
    /// The action `Phi^i(g, x) = formulas[i]`, polynomials in `group_vars`
    /// (the coordinates of `g` in `group`'s kind) and `state`. The axioms
    /// are checked exactly.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::Dimension`] for wrong lengths,
    /// [`HomogeneousError::UnknownName`] for stray variables or names shared
    /// by the group and the state, [`HomogeneousError::ActionAxiom`] when an
    /// axiom fails (the component and the defect are named).
    pub fn new(
        group: ExactGroup,
        state: &[Var],
        group_vars: &[Var],
        formulas: Vec<Poly>,
    ) -> Result<PolynomialAction, HomogeneousError> {
        if group_vars.len() != group.dim() {
            return Err(HomogeneousError::Dimension {
                what: "group coordinate names".into(),
                expected: group.dim(),
                got: group_vars.len(),
            });
        }
        if formulas.len() != state.len() {
            return Err(HomogeneousError::Dimension {
                what: "action formulas (one per state coordinate)".into(),
                expected: state.len(),
                got: formulas.len(),
            });
        }
        let names = state
            .iter()
            .map(|v| v.name())
            .collect::<Vec<_>>()
            .join(", ");
        let state_set: HashSet<Var> = state.iter().copied().collect();
        let group_set: HashSet<Var> = group_vars.iter().copied().collect();
        if let Some(v) = group_vars.iter().find(|v| state_set.contains(v)) {
            return Err(HomogeneousError::NameClash {
                name: v.name().to_string(),
                state: names,
            });
        }
        for (i, f) in formulas.iter().enumerate() {
            if let Some(v) = f
                .variables()
                .into_iter()
                .find(|v| !state_set.contains(v) && !group_set.contains(v))
            {
                return Err(HomogeneousError::UnknownName {
                    index: 0,
                    component: i + 1,
                    name: v.name().to_string(),
                    state: names,
                });
            }
        }
        let action = PolynomialAction {
            group,
            state: state.to_vec(),
            group_vars: group_vars.to_vec(),
            formulas,
            compiled: OnceLock::new(),
        };
        action.check_axioms()?;
        Ok(action)
    }

    /// Parses the formulas; group coordinates are named `group_names`.
    ///
    /// # Errors
    ///
    /// As [`PolynomialAction::new`], and parse errors with the column.
    pub fn parse(
        group: ExactGroup,
        state: &[&str],
        group_names: &[&str],
        formulas: &[&str],
    ) -> Result<PolynomialAction, HomogeneousError> {
        let sv: Vec<Var> = state.iter().map(|s| Var::new(s)).collect();
        let gv: Vec<Var> = group_names.iter().map(|s| Var::new(s)).collect();
        let all: Vec<Var> = sv.iter().chain(&gv).copied().collect();
        let mut polys = Vec::new();
        for (i, f) in formulas.iter().enumerate() {
            let p =
                lie_core::parse_poly(f, Some(&all)).map_err(|source| lie_core::Error::Parse {
                    context: format!("action component {}", i + 1),
                    source,
                })?;
            polys.push(p);
        }
        PolynomialAction::new(group, &sv, &gv, polys)
    }

    /// The group.
    pub fn group(&self) -> &ExactGroup {
        &self.group
    }

    /// The state coordinates of `M`.
    pub fn state(&self) -> &[Var] {
        &self.state
    }

    /// The names of the group coordinates in the formulas.
    pub fn group_vars(&self) -> &[Var] {
        &self.group_vars
    }

    /// The formulas `Phi^i(g, x)`.
    pub fn formulas(&self) -> &[Poly] {
        &self.formulas
    }

    /// `Phi(g, x)` in `f64`, through the compiled formulas.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::Dimension`] for wrong lengths.
    pub fn act_f64(&self, g: &[f64], x: &[f64]) -> Result<Vec<f64>, HomogeneousError> {
        if g.len() != self.group_vars.len() || x.len() != self.state.len() {
            return Err(HomogeneousError::Dimension {
                what: "group element and point".into(),
                expected: self.group_vars.len() + self.state.len(),
                got: g.len() + x.len(),
            });
        }
        let input: Vec<f64> = g.iter().chain(x).copied().collect();
        let compiled = self.compiled.get_or_init(|| {
            let inputs: Vec<Var> = self.group_vars.iter().chain(&self.state).copied().collect();
            CompiledPolys::new(&self.formulas, &inputs)
                .expect("the formulas' variables were checked by PolynomialAction::new")
        });
        Ok(compiled.eval(&input))
    }

    /// Checks `Phi(e, x) = x` and `Phi(g, Phi(h, x)) = Phi(g h, x)` exactly.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::ActionAxiom`] naming the axiom, the component
    /// and the non-zero difference.
    pub fn check_axioms(&self) -> Result<(), HomogeneousError> {
        let n = self.group_vars.len();
        let at_identity: HashMap<Var, Poly> =
            self.group_vars.iter().map(|&g| (g, Poly::zero())).collect();
        for (i, (f, &v)) in self.formulas.iter().zip(&self.state).enumerate() {
            let at_e = f.substitute(&at_identity);
            if at_e != Poly::var(v) {
                return Err(HomogeneousError::ActionAxiom {
                    axiom: Axiom::Identity,
                    detail: format!("component {} is {at_e}, not {v}", i + 1),
                });
            }
        }
        // h-coordinates: fresh names.
        let h: Vec<Var> = (1..=n)
            .map(|i| Var::new(&format!("__action_h{i}")))
            .collect();
        let g_to_h: HashMap<Var, Var> = self
            .group_vars
            .iter()
            .copied()
            .zip(h.iter().copied())
            .collect();
        let phi_h: Vec<Poly> = self.formulas.iter().map(|f| f.rename(&g_to_h)).collect();
        let left = substitute_all(&self.formulas, &self.state, &phi_h);
        let mut rename: HashMap<Var, Var> = HashMap::new();
        for (k, (&x, &y)) in self
            .group
            .x_vars()
            .iter()
            .zip(self.group.y_vars())
            .enumerate()
        {
            rename.insert(x, self.group_vars[k]);
            rename.insert(y, h[k]);
        }
        let gh: Vec<Poly> = self
            .group
            .compose_law()
            .iter()
            .map(|p| p.rename(&rename))
            .collect();
        let right = substitute_all(&self.formulas, &self.group_vars, &gh);
        for (i, (l, r)) in left.iter().zip(&right).enumerate() {
            if l != r {
                return Err(HomogeneousError::ActionAxiom {
                    axiom: Axiom::Composition,
                    detail: format!(
                        "component {} differs by {} (g = {}, h = the __action_h variables)",
                        i + 1,
                        l - r,
                        self.group_vars
                            .iter()
                            .map(|v| v.name())
                            .collect::<Vec<_>>()
                            .join(",")
                    ),
                });
            }
        }
        Ok(())
    }

    /// The fundamental fields `X_a(x) = d/dt Phi(exp(-t a_a), x)|_(t=0)`,
    /// derived exactly: `X_a^i = -dPhi^i/dg_a` at `g = e`.
    pub fn fundamental_fields(&self) -> Vec<VectorField> {
        let k = self.state.len();
        let mut fields = Vec::with_capacity(self.group_vars.len());
        for (a, sparse) in self.fundamental_fields_sparse().into_iter().enumerate() {
            let mut c = vec![Expr::zero(); k];
            for (i, p) in sparse {
                c[i] = Expr::from_poly(p);
            }
            fields.push(if a == 0 {
                VectorField::new(&self.state, c).expect("components are in the state variables")
            } else {
                VectorField::on_checked_state(&self.state, c)
            });
        }
        fields
    }

    /// The fundamental fields written as [`VectorField`]'s `Display`
    /// writes [`PolynomialAction::fundamental_fields`], from their non-zero
    /// components ([`PolynomialAction::fundamental_fields_sparse`]): it
    /// costs what they cost, where the fields hold `n k` components.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_homogeneous::Quotient;
    /// use lie_groups::Coordinates;
    /// use lie_core::catalogue;
    ///
    /// let m = Quotient::new(&catalogue::rigid_body(), &[3], Coordinates::First).unwrap();
    /// let s = m.action().fundamental_field_strings();
    /// assert_eq!(s[0], "-d_y1 - y2/2*d_y3");
    /// assert_eq!(s[3], "0");
    /// ```
    pub fn fundamental_field_strings(&self) -> Vec<String> {
        self.fundamental_fields_sparse()
            .into_iter()
            .map(|col| {
                let exprs: Vec<(Expr, Var)> = col
                    .into_iter()
                    .map(|(i, p)| (Expr::from_poly(p), self.state[i]))
                    .collect();
                format_components(exprs.iter().map(|(e, v)| (e, v)))
            })
            .collect()
    }

    /// [`PolynomialAction::fundamental_fields`] by their non-zero
    /// components: entry `a` lists the `(i, X_a^i)`, sorted by `i`. One
    /// pass over the terms of the formulas (the terms of degree one in the
    /// group coordinates), so it costs what they cost, where the fields
    /// themselves hold `n k` components.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_homogeneous::Quotient;
    /// use lie_groups::Coordinates;
    /// use lie_core::{catalogue, Poly};
    ///
    /// let m = Quotient::new(&catalogue::rigid_body(), &[3], Coordinates::First).unwrap();
    /// let x1 = &m.action().fundamental_fields_sparse()[0];
    /// // X^H_1 = -d_y1 - y2/2 d_y3.
    /// assert_eq!(x1, &vec![(0, Poly::parse("-1").unwrap()), (2, Poly::parse("-y2/2").unwrap())]);
    /// ```
    pub fn fundamental_fields_sparse(&self) -> Vec<Vec<(usize, Poly)>> {
        // -dPhi^i/dg_a at g = e: minus the terms of Phi^i of degree one in
        // the group coordinates, g_a, divided by g_a.
        let position: HashMap<Var, usize> = self
            .group_vars
            .iter()
            .enumerate()
            .map(|(a, &g)| (g, a))
            .collect();
        let mut comps: Vec<Vec<(usize, Poly)>> = vec![Vec::new(); self.group_vars.len()];
        for (i, f) in self.formulas.iter().enumerate() {
            for (m, c) in f.terms() {
                let mut group_degree = 0;
                let mut along = None;
                for &(v, e) in m.pairs() {
                    if let Some(&a) = position.get(&v) {
                        group_degree += e;
                        along = Some((a, v));
                    }
                }
                if let (1, Some((a, v))) = (group_degree, along) {
                    let rest = Monomial::from_pairs(m.pairs().iter().copied().filter(|p| p.0 != v));
                    let col = &mut comps[a];
                    if col.last().is_none_or(|e| e.0 != i) {
                        col.push((i, Poly::zero()));
                    }
                    col.last_mut().expect("pushed").1.add_term(rest, -c);
                }
            }
        }
        for col in &mut comps {
            col.retain(|(_, p)| !p.is_zero());
        }
        comps
    }

    /// Checks `[X_a, X_b] = X_[a_a, a_b] = sum_k c_ab^k X_k` exactly.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::BracketRelation`] with the failing pair.
    pub fn check_bracket_relations(&self) -> Result<(), HomogeneousError> {
        let fields = self.fundamental_fields();
        let g = self.group.algebra();
        for a in 0..fields.len() {
            for b in a + 1..fields.len() {
                let lhs = fields[a].bracket(&fields[b])?;
                let rhs = VectorField::combination(&self.state, &g.bracket_basis(a, b), &fields)?;
                if lhs != rhs {
                    return Err(HomogeneousError::BracketRelation {
                        a: a + 1,
                        b: b + 1,
                        detail: format!("[X_{}, X_{}] = {lhs} but X_[a,b] = {rhs}", a + 1, b + 1),
                    });
                }
            }
        }
        Ok(())
    }
}

impl Action for PolynomialAction {
    fn group_dim(&self) -> usize {
        self.group_vars.len()
    }
    fn space_dim(&self) -> usize {
        self.state.len()
    }
    fn act<D: DualNum<Primitive = f64>>(&self, g: &[D], x: &[D]) -> Vec<D> {
        let vars: Vec<Var> = self.group_vars.iter().chain(&self.state).copied().collect();
        let values: Vec<D> = g.iter().chain(x).cloned().collect();
        self.formulas
            .iter()
            .map(|f| eval_poly(f, &vars, &values))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::catalogue;
    use lie_groups::Coordinates;

    #[test]
    fn a_wrong_action_is_rejected() {
        let group = ExactGroup::new(&catalogue::heisenberg(), Coordinates::First).unwrap();
        // Translations by (a, b) plus a wrong third component.
        let e = PolynomialAction::parse(
            group.clone(),
            &["x", "y", "z"],
            &["a", "b", "c"],
            &["x - a", "y - b", "z - c + a*y"],
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                HomogeneousError::ActionAxiom {
                    axiom: Axiom::Composition,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("Phi(g, Phi(h, x))"), "{e}");
        let e = PolynomialAction::parse(
            group.clone(),
            &["x", "y", "z"],
            &["a", "b", "c"],
            &["x + 1", "y", "z"],
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                HomogeneousError::ActionAxiom {
                    axiom: Axiom::Identity,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("Phi(e, x) = x"), "{e}");
        let e = PolynomialAction::parse(group, &["x", "y"], &["a", "b", "c"], &["x"]).unwrap_err();
        assert!(matches!(e, HomogeneousError::Dimension { .. }), "{e}");
    }

    #[test]
    fn automatic_differentiation_matches_exact_fields() {
        let group = ExactGroup::new(&catalogue::rigid_body(), Coordinates::second(4)).unwrap();
        let phi = PolynomialAction::parse(
            group,
            &["x1", "x2", "theta"],
            &["a", "b", "c", "d"],
            &[
                "x1 - a",
                "x2 - b",
                "theta + a*x2^2 - b*x1^2 - 2*(a*b + c)*x2 - 2*c*x1 + a*b^2 - 2*d",
            ],
        )
        .unwrap();
        let x = [0.3, -0.7, 1.1];
        for (a, f) in phi.fundamental_fields().iter().enumerate() {
            let ad = fundamental_field_at(&phi, a, &x).unwrap();
            let exact = f.eval(&x).unwrap();
            for (p, q) in ad.iter().zip(&exact) {
                assert!((p - q).abs() < 1e-14, "{a}: {ad:?} vs {exact:?}");
            }
        }
        assert!(fundamental_field_at(&phi, 4, &x).is_err());
    }
}
