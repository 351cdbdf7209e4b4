//! A control system given by a spec file.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;

use lie_core::{
    CompiledNumeric, Expr, LieAlgebra, LieFormSpec, NumericExpr, Progress, Rational, Spec, Var,
};
use lie_homogeneous::{HomogeneousError, VectorField, lie_closure, lie_closure_with};
use nalgebra::{DMatrix, DVector};

use crate::domain::Domain;
use crate::error::SystemError;
use crate::lie_system::LieSystem;
use crate::state::state_distance;
use crate::system::{ControlSystem, Exact, Feedback, RhsError};

/// The largest dimension searched for the closure of a spec's fields.
const MAX_CLOSURE: usize = 64;

/// A control system given by a spec file ([`Spec`]): `x' = sum_i c_i
/// Y_i(x)` with the fields, inputs, domain and parameters of its
/// `[system]`, and optionally the `[lie_form]` that makes it a Lie
/// system.
///
/// # Mathematics
///
/// Every expression is evaluated as the spec writes it
/// ([`CompiledNumeric`]: the fields, the coordinates `F`, a given
/// feedback and the inverse), and a derived one (the feedback when it is
/// not given, the Jacobian `DF` for Newton's method) in the evaluation
/// form of its exact [`Expr`] ([`NumericExpr::from_expr`]); the exact
/// forms serve the exact checks. [`ControlSystem::exact`] is
///
/// - [`Exact::LieSystem`] when the fields are polynomial and close on a
///   nilpotent algebra (solved by Wei–Norman and the action);
/// - [`Exact::Feedback`] through the `lie_form` otherwise: a change of
///   coordinates `z = F(x)` and a feedback `c_i = sum_j beta_ij(x) b_j`
///   with `F_*(sum_i beta_ij Y_i) = Z_j o F` for every new input `j`,
///   where the `Z_j` are polynomial fields on a nilpotent algebra. The
///   identity is **verified exactly** when the system is built: `DF(x)
///   (sum_i beta_ij(x) Y_i(x))` against `Z_j(F(x))`, component by
///   component, as expressions ([`Expr::substitute`]). Without a given
///   `feedback`, `beta` is **derived**: the linear system `(DF Y) beta_j =
///   Z_j o F` is solved exactly over the field of functions (Gauss–Jordan
///   elimination over [`Expr`]), an error when it has no solution. The
///   inverse `x = F^-1(z)` is the spec's `inverse`, checked at every state
///   mapped (`F^-1(F(x)) = x`), or Newton's method on `F(x) = z` from the
///   nearest state already mapped (checked to `1e-12` relative);
/// - [`Exact::None`] otherwise (direct integration only).
///
/// # Examples
///
/// ```
/// use lie_core::Spec;
/// use lie_systems::{ControlSystem, Controls, Method, SimOptions, SpecSystem, simulate};
///
/// let spec = Spec::parse(r#"
/// [system]
/// state = ["x", "y", "z"]
/// fields = [["1", "0", "-y"], ["0", "1", "x"]]
/// "#, "brockett.toml").unwrap();
/// let sys = SpecSystem::new(&spec, &[]).unwrap();
/// assert!(sys.exact().lie_system().is_some());
/// let u = Controls::constant(&[(1.0, vec![1.0, 0.0]), (1.0, vec![0.0, 1.0])]).unwrap();
/// let x = simulate(&sys, &[0.0; 3], &u, &SimOptions::new(Method::Exact)).unwrap();
/// assert!((x.final_state()[2] - 1.0).abs() < 1e-12);
/// ```
pub struct SpecSystem {
    name: String,
    state_names: Vec<&'static str>,
    input_names: Vec<&'static str>,
    domain: Domain,
    n: usize,
    fields: CompiledNumeric,
    exact: SpecExact,
}

enum SpecExact {
    Lie(Box<LieSystem>),
    Feedback(Box<LieForm>),
    /// Why not, and the error of the Lie system's derivation if the
    /// fields are polynomial.
    None(String, Option<SystemError>),
}

/// The verified `lie_form` of a [`SpecSystem`].
struct LieForm {
    lie: LieSystem,
    n: usize,
    m: usize,
    coordinates: CompiledNumeric,
    jacobian: CompiledNumeric,
    beta: CompiledNumeric,
    beta_exprs: Vec<Vec<Expr>>,
    /// The inverse, in `z`.
    inverse: Option<CompiledNumeric>,
    /// States already mapped `(z, x)`: Newton starts from the nearest.
    known: Mutex<Vec<(Vec<f64>, Vec<f64>)>>,
    domain: Domain,
    place: (String, usize, usize),
}

fn spec_error(place: &(String, usize, usize), message: String) -> SystemError {
    lie_core::Error::Spec {
        file: place.0.clone(),
        line: place.1,
        column: place.2,
        text: String::new(),
        message,
    }
    .into()
}

fn no_system(spec: &Spec) -> SystemError {
    spec_error(
        &(spec.name.clone(), 1, 1),
        "the spec has no [system] table (state and fields): it defines no control system".into(),
    )
}

impl SpecSystem {
    /// Reads the spec file `path` and builds its system ([`SpecSystem::new`]).
    ///
    /// # Errors
    ///
    /// The errors of [`Spec::from_file`] and of [`SpecSystem::new`].
    pub fn from_file(
        path: &Path,
        params: &[(String, Rational)],
    ) -> Result<SpecSystem, SystemError> {
        SpecSystem::new(&Spec::from_file(path)?, params)
    }

    /// The system of `spec` with the parameter values `params` (name,
    /// value; the spec's own values otherwise).
    ///
    /// # Errors
    ///
    /// [`lie_core::Error::Spec`] for a spec without `[system]`, a
    /// parameter that is not declared or has no value, and a `lie_form`
    /// that fails its exact check (naming the new input `j` and the
    /// component) or has no feedback; the errors of the `lie_form`'s Lie
    /// system (its fields must be polynomial and close on a nilpotent
    /// algebra).
    pub fn new(spec: &Spec, params: &[(String, Rational)]) -> Result<SpecSystem, SystemError> {
        let sys = spec.system.as_ref().ok_or_else(|| no_system(spec))?;
        let values = sys.parameter_values(params)?;
        let fields = sys.fields_with(params)?;
        let state: Vec<Var> = sys.state.iter().map(|s| Var::new(s)).collect();
        let n = state.len();
        let mut domain = Domain::new(&domain_words(sys));
        for &i in &sys.periodic {
            domain = domain.periodic(i);
        }
        for iv in &sys.domain {
            let label = (iv.lower == -iv.upper)
                .then(|| pi_multiple(iv.upper))
                .flatten();
            domain = domain.interval(
                iv.coordinate,
                &sys.state[iv.coordinate],
                iv.lower,
                iv.upper,
                label.as_deref(),
            );
        }
        let constants = constant_values(&values);
        let compiled = CompiledNumeric::new(&sys.written_fields.concat(), &state, &constants)?;
        let lie = if fields.iter().flatten().all(|c| c.as_poly().is_some()) {
            let vfs: Vec<VectorField> = fields
                .iter()
                .map(|f| VectorField::new(&state, f.clone()))
                .collect::<Result<_, _>>()?;
            LieSystem::from_fields(&vfs).map_err(|e| (not_lie_reason(&vfs, &e), Some(e)))
        } else {
            Err((
                "its fields are not polynomial (a Lie system's are)".to_string(),
                None,
            ))
        };
        let form = spec
            .lie_form
            .as_ref()
            .map(|lf| LieForm::new(lf, &state, &fields, &values, &domain))
            .transpose()?;
        let exact = match (lie, form) {
            (Ok(ls), _) => SpecExact::Lie(Box::new(ls)),
            (Err(_), Some(f)) => SpecExact::Feedback(Box::new(f)),
            (Err((why, error)), None) => {
                SpecExact::None(format!("{why}, and the spec has no [lie_form]"), error)
            }
        };
        Ok(SpecSystem {
            name: spec.name.clone(),
            state_names: state.iter().map(|v| v.name()).collect(),
            input_names: sys.inputs.iter().map(|s| Var::new(s).name()).collect(),
            domain,
            n,
            fields: compiled,
            exact,
        })
    }

    /// Why the polynomial fields give no [`LieSystem`]: the error of its
    /// derivation (a closure that does not close, an algebra that is not
    /// nilpotent, a derivation limit); `None` when there is one, or the
    /// fields are not polynomial.
    pub(crate) fn lie_system_error(&self) -> Option<&SystemError> {
        match &self.exact {
            SpecExact::None(_, e) => e.as_ref(),
            _ => None,
        }
    }

    /// The field components at `x`: `Y_i^r(x)` at index `i n + r`.
    pub(crate) fn field_values(&self, x: &[f64]) -> Vec<f64> {
        self.fields.eval(x)
    }

    /// The feedback `beta_ij(x)` (physical input `i`, new input `j`) of
    /// the `lie_form`, given or derived; `None` without one.
    pub fn feedback_matrix(&self) -> Option<&[Vec<Expr>]> {
        match &self.exact {
            SpecExact::Feedback(f) => Some(&f.beta_exprs),
            _ => None,
        }
    }

    /// The system's algebra: the closure of the `[system]` fields when
    /// they close (on a nilpotent algebra, if there is a `lie_form`),
    /// otherwise that of the `lie_form` fields, named by the spec.
    ///
    /// # Errors
    ///
    /// [`HomogeneousError::NotClosed`] (naming the bracket) when the fields
    /// do not close and there is no `lie_form`; the spec errors of
    /// [`SpecSystem::new`].
    pub fn algebra(spec: &Spec, params: &[(String, Rational)]) -> Result<LieAlgebra, SystemError> {
        SpecSystem::algebra_with(spec, params, &Progress::new())
    }

    /// [`SpecSystem::algebra`] telling `progress` the brackets of the
    /// closures taken ([`lie_closure_with`]) and stopped with
    /// [`SystemError::Interrupted`] once its cancel flag is set; the
    /// algebra is that of [`SpecSystem::algebra`].
    ///
    /// # Errors
    ///
    /// Those of [`SpecSystem::algebra`], and [`SystemError::Interrupted`].
    ///
    /// # Examples
    ///
    /// ```
    /// use std::sync::Arc;
    /// use std::sync::atomic::AtomicBool;
    /// use lie_core::{Progress, Spec};
    /// use lie_systems::{SpecSystem, SystemError};
    ///
    /// let text = "name = \"u\"\n[system]\nstate = [\"x\", \"y\"]\nfields = [[\"1\", \"0\"], [\"0\", \"x\"]]\n";
    /// let spec = Spec::parse(text, "u.toml").unwrap();
    /// let stop = Progress::new().with_cancel(Arc::new(AtomicBool::new(true)));
    /// let e = SpecSystem::algebra_with(&spec, &[], &stop).unwrap_err();
    /// assert!(matches!(e, SystemError::Interrupted(_)), "{e}");
    /// let g = SpecSystem::algebra_with(&spec, &[], &Progress::new()).unwrap();
    /// assert_eq!(g, SpecSystem::algebra(&spec, &[]).unwrap());
    /// ```
    pub fn algebra_with(
        spec: &Spec,
        params: &[(String, Rational)],
        progress: &Progress,
    ) -> Result<LieAlgebra, SystemError> {
        closure_algebra(spec, params, progress).map_err(|e| match e {
            SystemError::Homogeneous(HomogeneousError::Interrupted(i)) => {
                SystemError::Interrupted(i)
            }
            e => e,
        })
    }
}

/// [`SpecSystem::algebra_with`], the interruption still inside the
/// closure's error.
fn closure_algebra(
    spec: &Spec,
    params: &[(String, Rational)],
    progress: &Progress,
) -> Result<LieAlgebra, SystemError> {
    let sys = spec.system.as_ref().ok_or_else(|| no_system(spec))?;
    let state: Vec<Var> = sys.state.iter().map(|s| Var::new(s)).collect();
    let fields: Vec<VectorField> = sys
        .fields_with(params)?
        .into_iter()
        .map(|f| VectorField::new(&state, f))
        .collect::<Result<_, _>>()?;
    match (
        lie_closure_with(&fields, MAX_CLOSURE, progress),
        &spec.lie_form,
    ) {
        (Ok(c), None) => Ok(c.algebra.renamed(&spec.name)),
        (Ok(c), Some(_)) if c.algebra.is_nilpotent() => Ok(c.algebra.renamed(&spec.name)),
        (Ok(_) | Err(HomogeneousError::NotClosed { .. }), Some(lf)) => {
            let values = sys.parameter_values(params)?;
            let z: Vec<Var> = lf.state.iter().map(|s| Var::new(s)).collect();
            let zf: Vec<VectorField> = lf
                .fields
                .iter()
                .map(|f| Ok(VectorField::new(&z, substitute_all(f, &values)?)?))
                .collect::<Result<_, SystemError>>()?;
            Ok(lie_closure_with(&zf, MAX_CLOSURE, progress)?
                .algebra
                .renamed(&format!("{} (lie_form)", spec.name)))
        }
        (Err(e), _) => Err(e.into()),
    }
}

/// Why polynomial `fields` give no [`LieSystem`] (`e` the error of
/// [`LieSystem::from_fields`]): they do not close within the limit, or
/// close on an algebra that is not nilpotent.
fn not_lie_reason(fields: &[VectorField], e: &SystemError) -> String {
    match lie_closure(fields, MAX_CLOSURE) {
        Err(HomogeneousError::NotClosed { .. }) => {
            format!("its fields do not close within dimension {MAX_CLOSURE} ({e})")
        }
        Ok(c) if !c.algebra.is_nilpotent() => format!(
            "its fields close on a {}-dimensional algebra that is not nilpotent",
            c.algebra.dim()
        ),
        _ => format!("its fields give no Lie system ({e})"),
    }
}

/// The parameter values in `f64`, as [`CompiledNumeric`] takes them.
fn constant_values(values: &HashMap<Var, Rational>) -> Vec<(Var, f64)> {
    values.iter().map(|(v, q)| (*v, q.to_f64())).collect()
}

fn substitute_all(
    exprs: &[Expr],
    values: &HashMap<Var, Rational>,
) -> Result<Vec<Expr>, SystemError> {
    Ok(exprs
        .iter()
        .map(|e| e.substitute_rationals(values))
        .collect::<Result<_, _>>()?)
}

/// The state space in words: `R^k` for a run of lines, `S^1` for an
/// angle, `(lower, upper)` for an interval (bounds that are simple
/// multiples of `pi` written so), then which angles are wrapped.
fn domain_words(sys: &lie_core::SystemSpec) -> String {
    let word = |i: usize| {
        if sys.periodic.contains(&i) {
            "S^1".to_string()
        } else if let Some(iv) = sys.domain.iter().find(|iv| iv.coordinate == i) {
            let bound = |v: f64| match pi_multiple(v.abs()) {
                Some(p) if v < 0.0 => format!("-{p}"),
                Some(p) => p,
                None => v.to_string(),
            };
            format!("({}, {})", bound(iv.lower), bound(iv.upper))
        } else {
            "R".to_string()
        }
    };
    let mut parts: Vec<String> = Vec::new();
    let mut lines = 0;
    for i in 0..=sys.state.len() {
        let w = (i < sys.state.len()).then(|| word(i));
        if w.as_deref() == Some("R") {
            lines += 1;
            continue;
        }
        match lines {
            0 => {}
            1 => parts.push("R".into()),
            k => parts.push(format!("R^{k}")),
        }
        lines = 0;
        parts.extend(w);
    }
    let mut words = parts.join(" x ");
    if !sys.periodic.is_empty() {
        let names: Vec<&str> = sys
            .periodic
            .iter()
            .map(|&i| sys.state[i].as_str())
            .collect();
        words.push_str(&format!(" ({} wrapped to (-pi, pi])", names.join(", ")));
    }
    words
}

/// `v > 0` in words when it is `k pi / d` (to rounding) for small `k`
/// and `d`: `pi/2`, `pi`, `3pi/4`.
fn pi_multiple(v: f64) -> Option<String> {
    for d in [1u32, 2, 3, 4, 6, 8, 12] {
        for k in 1u32..=12 {
            let p = f64::from(k) * std::f64::consts::PI / f64::from(d);
            if v > 0.0 && (v - p).abs() <= 4.0 * f64::EPSILON * p {
                let k = if k == 1 { String::new() } else { k.to_string() };
                return Some(if d == 1 {
                    format!("{k}pi")
                } else {
                    format!("{k}pi/{d}")
                });
            }
        }
    }
    None
}

impl LieForm {
    fn new(
        lf: &LieFormSpec,
        state: &[Var],
        fields: &[Vec<Expr>],
        values: &HashMap<Var, Rational>,
        domain: &Domain,
    ) -> Result<LieForm, SystemError> {
        let place = lf.place.clone();
        let n = state.len();
        let k = fields.len();
        let m = lf.fields.len();
        let z: Vec<Var> = lf.state.iter().map(|s| Var::new(s)).collect();
        let coords = substitute_all(&lf.coordinates, values)?;
        let zfields: Vec<Vec<Expr>> = lf
            .fields
            .iter()
            .map(|f| substitute_all(f, values))
            .collect::<Result<_, _>>()?;
        let zvf: Vec<VectorField> = zfields
            .iter()
            .map(|f| VectorField::new(&z, f.clone()))
            .collect::<Result<_, _>>()?;
        let lie = LieSystem::from_fields(&zvf).map_err(|e| {
            spec_error(
                &place,
                format!(
                    "the lie_form fields must be polynomial and close on a nilpotent algebra: {e}"
                ),
            )
        })?;
        // DF and A = DF Y (n x k), and Z_j o F.
        let jac: Vec<Vec<Expr>> = coords
            .iter()
            .map(|f| state.iter().map(|&x| f.derivative(x)).collect())
            .collect();
        let a: Vec<Vec<Expr>> = (0..n)
            .map(|r| {
                (0..k)
                    .map(|i| {
                        let mut s = Expr::zero();
                        for (c, dfs) in jac[r].iter().enumerate() {
                            s = &s + &(dfs * &fields[i][c]);
                        }
                        s
                    })
                    .collect()
            })
            .collect();
        let zmap: HashMap<Var, Expr> = z.iter().copied().zip(coords.iter().cloned()).collect();
        let rhs: Vec<Vec<Expr>> = zfields
            .iter()
            .map(|f| f.iter().map(|c| c.substitute(&zmap)).collect())
            .collect::<Result<_, _>>()?;
        let beta = match &lf.feedback {
            Some(b) => {
                let b: Vec<Vec<Expr>> = b
                    .iter()
                    .map(|row| substitute_all(row, values))
                    .collect::<Result<_, _>>()?;
                for j in 0..m {
                    for r in 0..n {
                        let mut lhs = Expr::zero();
                        for i in 0..k {
                            lhs = &lhs + &(&a[r][i] * &b[i][j]);
                        }
                        let diff = &lhs - &rhs[j][r];
                        if !diff.is_zero() {
                            return Err(spec_error(
                                &place,
                                format!(
                                    "the lie_form fails for new input j = {}, component {} ({}): F_*(sum_i beta_i{} Y_i) = {lhs} but Z_{}(F(x)) = {}; check coordinates entry {} and the feedback column {}",
                                    j + 1,
                                    r + 1,
                                    lf.state[r],
                                    j + 1,
                                    j + 1,
                                    rhs[j][r],
                                    r + 1,
                                    j + 1
                                ),
                            ));
                        }
                    }
                }
                b
            }
            None => solve(&a, &rhs).map_err(|(j, r)| {
                spec_error(
                    &place,
                    format!(
                        "no feedback turns the system into the lie_form: F_*(sum_i beta_i{} Y_i) = Z_{} o F has no solution beta (component {}, {}, cannot be matched); check the coordinates and the lie_form fields",
                        j + 1,
                        j + 1,
                        r + 1,
                        lf.state[r]
                    ),
                )
            })?,
        };
        let constants = constant_values(values);
        let evaluation = |e: &[Vec<Expr>]| -> Vec<NumericExpr> {
            e.concat().iter().map(NumericExpr::from_expr).collect()
        };
        let beta_numeric = match &lf.written_feedback {
            Some(w) => w.concat(),
            None => evaluation(&beta),
        };
        let inverse = lf
            .inverse
            .as_ref()
            .map(|inv| CompiledNumeric::new(inv, &z, &constants))
            .transpose()?;
        Ok(LieForm {
            lie,
            n,
            m,
            coordinates: CompiledNumeric::new(&lf.written_coordinates, state, &constants)?,
            jacobian: CompiledNumeric::new(&evaluation(&jac), state, &constants)?,
            beta: CompiledNumeric::new(&beta_numeric, state, &constants)?,
            beta_exprs: beta,
            inverse,
            known: Mutex::new(Vec::new()),
            domain: domain.clone(),
            place,
        })
    }

    fn eval_inverse(&self, z: &[f64]) -> Option<Vec<f64>> {
        Some(self.inverse.as_ref()?.eval(z))
    }

    fn remember(&self, z: &[f64], x: &[f64]) {
        let mut known = self.known.lock().unwrap_or_else(|e| e.into_inner());
        if known.len() >= 256 {
            known.remove(0);
        }
        known.push((z.to_vec(), x.to_vec()));
    }

    /// Newton's method on `F(x) = z` from the nearest state mapped.
    fn newton(&self, z: &[f64]) -> Option<Vec<f64>> {
        let n = self.n;
        let start = {
            let known = self.known.lock().unwrap_or_else(|e| e.into_inner());
            known
                .iter()
                .min_by(|a, b| {
                    let da = state_distance(&[], &a.0, z);
                    let db = state_distance(&[], &b.0, z);
                    da.total_cmp(&db)
                })
                .map(|p| p.1.clone())
        };
        let mut x = start.unwrap_or_else(|| vec![0.0; n]);
        let scale = 1.0 + z.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let residual = |x: &[f64]| -> Option<(Vec<f64>, f64)> {
            if self.domain.check(x).is_err() {
                return None;
            }
            let r: Vec<f64> = self
                .coordinates
                .eval(x)
                .iter()
                .zip(z)
                .map(|(f, z)| f - z)
                .collect();
            let norm = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            norm.is_finite().then_some((r, norm))
        };
        let (mut r, mut norm) = residual(&x)?;
        for _ in 0..100 {
            if norm <= 1e-13 * scale {
                self.remember(z, &x);
                return Some(x);
            }
            let j = DMatrix::from_row_slice(n, n, &self.jacobian.eval(&x));
            let dx = j.lu().solve(&DVector::from_column_slice(&r))?;
            let mut t = 1.0;
            loop {
                let trial: Vec<f64> = x.iter().zip(dx.iter()).map(|(a, d)| a - t * d).collect();
                match residual(&trial) {
                    Some((r2, n2)) if n2 < norm || t < 1e-12 => {
                        x = trial;
                        r = r2;
                        norm = n2;
                        break;
                    }
                    _ if t < 1e-12 => return None,
                    _ => t *= 0.5,
                }
            }
        }
        (norm <= 1e-10 * scale).then(|| {
            self.remember(z, &x);
            x
        })
    }
}

/// Solves `A beta_j = rhs_j` (`A` is `n x k`, `rhs[j]` of length `n`)
/// exactly over the field of functions by Gauss–Jordan elimination (free
/// unknowns set to zero), or the first `(j, row)` without a solution.
fn solve(a: &[Vec<Expr>], rhs: &[Vec<Expr>]) -> Result<Vec<Vec<Expr>>, (usize, usize)> {
    let n = a.len();
    let k = a.first().map_or(0, Vec::len);
    let m = rhs.len();
    // Augmented rows [A | rhs_1 .. rhs_m], with the original row index.
    let mut rows: Vec<(usize, Vec<Expr>)> = (0..n)
        .map(|r| {
            let mut row = a[r].clone();
            row.extend(rhs.iter().map(|c| c[r].clone()));
            (r, row)
        })
        .collect();
    let mut pivots = Vec::new();
    let mut top = 0;
    for c in 0..k {
        let Some(p) = (top..n).find(|&r| !rows[r].1[c].is_zero()) else {
            continue;
        };
        rows.swap(top, p);
        let piv = rows[top].1[c].clone();
        let scaled: Vec<Expr> = rows[top]
            .1
            .iter()
            .map(|e| e.div(&piv).expect("the pivot is not zero"))
            .collect();
        rows[top].1 = scaled;
        for r in 0..n {
            if r != top && !rows[r].1[c].is_zero() {
                let f = rows[r].1[c].clone();
                let pivot_row = rows[top].1.clone();
                for (e, p) in rows[r].1.iter_mut().zip(&pivot_row) {
                    *e = &*e - &(&f * p);
                }
            }
        }
        pivots.push((top, c));
        top += 1;
    }
    for (orig, row) in &rows[top..] {
        if let Some(j) = (0..m).find(|&j| !row[k + j].is_zero()) {
            return Err((j, *orig));
        }
    }
    let mut beta = vec![vec![Expr::zero(); m]; k];
    for (r, c) in pivots {
        for j in 0..m {
            beta[c][j] = rows[r].1[k + j].clone();
        }
    }
    Ok(beta)
}

impl Feedback for LieForm {
    fn lie_system(&self) -> &LieSystem {
        &self.lie
    }
    fn to_new(&self, x: &[f64]) -> Result<Vec<f64>, SystemError> {
        self.domain.check(x).map_err(|v| SystemError::Domain {
            what: "state".into(),
            state: x.to_vec(),
            constraint: v.to_string(),
        })?;
        let z = self.coordinates.eval(x);
        if let Some(back) = self.eval_inverse(&z) {
            let periodic = self.domain.periodic_coordinates();
            let scale = 1.0 + x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let d = state_distance(periodic, &back, x);
            if d.is_nan() || d > 1e-9 * scale {
                return Err(spec_error(
                    &self.place,
                    format!(
                        "the lie_form inverse is not the inverse of coordinates at the state {x:?}: F^-1(F(x)) = {back:?}"
                    ),
                ));
            }
        }
        self.remember(&z, x);
        Ok(z)
    }
    fn from_new(&self, z: &[f64]) -> Result<Vec<f64>, SystemError> {
        self.eval_inverse(z)
            .or_else(|| self.newton(z))
            .ok_or_else(|| SystemError::InverseFailed {
                z: z.to_vec(),
                t: None,
            })
    }
    fn physical_inputs(&self, x: &[f64], b: &[f64]) -> Vec<f64> {
        let beta = self.beta.eval(x);
        (0..beta.len() / self.m.max(1))
            .map(|i| (0..self.m).map(|j| beta[i * self.m + j] * b[j]).sum())
            .collect()
    }
    fn domain(&self) -> &Domain {
        &self.domain
    }
}

impl std::fmt::Debug for SpecSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let exact = match &self.exact {
            SpecExact::Lie(_) => "Lie system",
            SpecExact::Feedback(_) => "lie_form",
            SpecExact::None(..) => "none",
        };
        f.debug_struct("SpecSystem")
            .field("name", &self.name)
            .field("state", &self.state_names)
            .field("inputs", &self.input_names)
            .field("domain", &self.domain.to_string())
            .field("exact", &exact)
            .finish()
    }
}

impl ControlSystem for SpecSystem {
    fn name(&self) -> &str {
        &self.name
    }
    fn state_names(&self) -> &[&str] {
        &self.state_names
    }
    fn input_names(&self) -> &[&str] {
        &self.input_names
    }
    fn domain(&self) -> &Domain {
        &self.domain
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        self.domain.check(x)?;
        if let Some((a, v)) = u.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RhsError::Input {
                name: self.input_names.get(a).copied().unwrap_or("u").into(),
                value: *v,
            });
        }
        let f = self.fields.eval(x);
        for (s, d) in dx.iter_mut().enumerate().take(self.n) {
            *d = u
                .iter()
                .enumerate()
                .map(|(a, ua)| ua * f[a * self.n + s])
                .sum();
        }
        Ok(())
    }
    fn exact(&self) -> Exact<'_> {
        match &self.exact {
            SpecExact::Lie(ls) => Exact::LieSystem(ls),
            SpecExact::Feedback(f) => Exact::Feedback(f.as_ref()),
            SpecExact::None(..) => Exact::None,
        }
    }
    fn no_exact_reason(&self) -> Option<&str> {
        match &self.exact {
            SpecExact::None(why, _) => Some(why),
            _ => None,
        }
    }
}
