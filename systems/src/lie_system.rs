//! A Lie system built from its input fields: closure, action, Wei–Norman,
//! exact solution.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use lie_core::{CompiledPolys, LieAlgebra, Poly, Rational, Var};
use lie_groups::Coordinates;
use lie_homogeneous::{Closure, PolynomialAction, VectorField, action_from_fields, lie_closure};
use lie_reduction::UPoly;
use lie_reduction::{Propagator, Quadratures, ReductionError, WeiNorman};

use crate::Controls;
use crate::error::SystemError;

/// A Lie system from polynomial input fields.
///
/// [`LieSystem::new`] takes polynomial input fields `X_1..X_k` on a state
/// space and composes the whole chain of the workspace: the Lie closure
/// (the algebra, basis `X1..Xd` with the inputs first), the action of the
/// group recovered from the flows in coordinates of the second kind, and
/// the Wei–Norman system with controls on the inputs. Its exact solution
/// is `x(t) = Phi(g(t), x0)` with `g(t) = prod exp(-v_a(t) a_a)`, that is
/// `x(t) = Phi(-v(t), x0)`: for piecewise-polynomial controls `v` comes
/// from the compiled closed form ([`lie_reduction::Propagator`]); Fourier
/// inputs are expanded in Taylor polynomials on subsegments short enough
/// (`omega h <= 0.1`, degree 14: truncation below `1e-16` relative) and
/// integrated by polynomial quadratures.
///
/// # Methods
///
/// - [`new`](Self::new): Builds the chain from the input fields (components as expressions in the state names)
/// - [`from_fields`](Self::from_fields): As [`LieSystem::new`], from fields already built
/// - [`state`](Self::state): The state coordinates
/// - [`state_names`](Self::state_names): The names of the state coordinates
/// - [`is_chained_form`](Self::is_chained_form): Whether the input fields are those of the chained form in `R^N`, `X_1 = d_x1 + x2 d_x3 + ... + x_(N-1) d_xN`, `X_2 = d_x2` (`N >= 3`), which has a faster steering method
/// - [`n_inputs`](Self::n_inputs): The number of inputs
/// - [`algebra`](Self::algebra): The Lie algebra of the closure (basis `X1..Xd`)
/// - [`closure`](Self::closure): The closure: basis fields and origins
/// - [`action`](Self::action): The action in coordinates of the second kind (basis order)
/// - [`wei_norman`](Self::wei_norman): The Wei–Norman system (basis order, controls on the inputs)
/// - [`rhs`](Self::rhs): `x' = sum_a u_a X_a(x)` into `dx`
/// - [`propagator`](Self::propagator): The compiled propagator for controls of degree `degree`, derived on first use
/// - [`point`](Self::point): `x = Phi(-v, x0)`
/// - [`solve_v`](Self::solve_v): The Wei–Norman `v` at the (sorted, within `[0, T]`) `times`
/// - [`solve`](Self::solve): The exact states `x(t) = Phi(-v(t), x0)` at `times`
///
/// # Examples
///
/// ```
/// use lie_systems::{Controls, LieSystem};
///
/// let brockett = LieSystem::new(&["x", "y", "z"], &[&["1", "0", "-y"], &["0", "1", "x"]]).unwrap();
/// assert_eq!(brockett.algebra().dim(), 3);
/// let u = Controls::constant(&[(1.0, vec![1.0, 0.0]), (1.0, vec![0.0, 1.0])]).unwrap();
/// let x = brockett.solve(&[0.0, 0.0, 0.0], &u, &[2.0]).unwrap();
/// // x' = u1, y' = u2, z' = x u2 - y u1: z(2) = int_1^2 1 dt = 1.
/// assert!((x[0][2] - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug)]
pub struct LieSystem {
    state: Vec<Var>,
    names: Vec<&'static str>,
    inputs: usize,
    chained: bool,
    closure: Closure,
    action: PolynomialAction,
    wn: WeiNorman,
    /// The Wei–Norman system prepared for numeric quadratures (high-degree
    /// polynomial segments), or why it cannot be.
    quadratures: Result<Quadratures, ReductionError>,
    input_polys: Vec<Vec<Poly>>,
    fields: CompiledPolys,
    propagators: Mutex<HashMap<usize, Arc<Propagator>>>,
}

impl Clone for LieSystem {
    fn clone(&self) -> Self {
        LieSystem {
            state: self.state.clone(),
            names: self.names.clone(),
            inputs: self.inputs,
            chained: self.chained,
            closure: self.closure.clone(),
            action: self.action.clone(),
            wn: self.wn.clone(),
            quadratures: self.quadratures.clone(),
            input_polys: self.input_polys.clone(),
            fields: self.fields.clone(),
            propagators: Mutex::new(HashMap::new()),
        }
    }
}

/// Whether `fields` are the chained form's (see
/// [`LieSystem::is_chained_form`]).
fn is_chained_form(fields: &[VectorField]) -> bool {
    let [x1, x2] = fields else {
        return false;
    };
    let state = x1.state();
    let n = state.len();
    if n < 3 {
        return false;
    }
    let one = Poly::constant(Rational::ONE);
    let e1 = (0..n).map(|k| match k {
        0 => one.clone(),
        1 => Poly::zero(),
        _ => Poly::var(state[k - 1]),
    });
    let e2 = (0..n).map(|k| if k == 1 { one.clone() } else { Poly::zero() });
    x1.components().iter().cloned().eq(e1) && x2.components().iter().cloned().eq(e2)
}

/// The largest Taylor degree used for Fourier inputs.
const TAYLOR_DEGREE: usize = 14;

/// The largest control degree [`LieSystem::solve_v`] propagates by the
/// compiled closed form ([`LieSystem::propagator`]); segments of a higher
/// degree go by polynomial quadratures ([`Quadratures`]), as exact (only
/// rounding) and without the closed form's derivation, which grows fast
/// with the degree (`chained:4` in a release build: 0.18 s at degree 10,
/// 4.5 s at 16, the degree of the minimum-energy controls).
const MAX_SYMBOLIC_DEGREE: usize = 10;

impl LieSystem {
    /// Builds the chain from the input fields (components as expressions in
    /// the state names).
    ///
    /// # Errors
    ///
    /// Field errors (lengths, names), [`lie_homogeneous::HomogeneousError::NotClosed`]
    /// when the fields do not close within dimension 64, and the errors of
    /// the action and Wei–Norman derivations (the algebra must be nilpotent).
    pub fn new(state: &[&str], fields: &[&[&str]]) -> Result<LieSystem, SystemError> {
        let fields: Vec<VectorField> = fields
            .iter()
            .map(|f| VectorField::parse(state, f))
            .collect::<Result<_, _>>()?;
        LieSystem::from_fields(&fields)
    }

    /// As [`LieSystem::new`], from fields already built.
    ///
    /// # Errors
    ///
    /// As [`LieSystem::new`].
    pub fn from_fields(fields: &[VectorField]) -> Result<LieSystem, SystemError> {
        let closure = lie_closure(fields, 64)?;
        let d = closure.algebra.dim();
        let action = action_from_fields(&closure.fields, &closure.algebra, Coordinates::second(d))?;
        let inputs: Vec<usize> = (0..fields.len()).collect();
        let wn = WeiNorman::builder(&closure.algebra)
            .inputs(&inputs)
            .build()?;
        let state = fields[0].state().to_vec();
        let input_polys: Vec<Vec<Poly>> = fields
            .iter()
            .map(VectorField::polynomials)
            .collect::<Result<_, _>>()?;
        let compiled = CompiledPolys::new(&input_polys.concat(), &state)?;
        Ok(LieSystem {
            names: state.iter().map(|v| v.name()).collect(),
            chained: is_chained_form(fields),
            state,
            inputs: fields.len(),
            closure,
            action,
            quadratures: Quadratures::new(&wn),
            wn,
            input_polys,
            fields: compiled,
            propagators: Mutex::new(HashMap::new()),
        })
    }

    /// The components of the input fields `X_1, ..., X_k`, polynomials in
    /// the state coordinates (a Lie system's fields are polynomial).
    pub fn input_polynomials(&self) -> &[Vec<Poly>] {
        &self.input_polys
    }

    /// The state coordinates.
    pub fn state(&self) -> &[Var] {
        &self.state
    }

    /// The names of the state coordinates.
    pub fn state_names(&self) -> &[&'static str] {
        &self.names
    }

    /// Whether the input fields are those of the chained form in `R^N`,
    /// `X_1 = d_x1 + x2 d_x3 + ... + x_(N-1) d_xN`, `X_2 = d_x2` (`N >= 3`),
    /// which has a faster steering method.
    pub fn is_chained_form(&self) -> bool {
        self.chained
    }

    /// The number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs
    }

    /// The Lie algebra of the closure (basis `X1..Xd`).
    pub fn algebra(&self) -> &LieAlgebra {
        &self.closure.algebra
    }

    /// The closure: basis fields and origins.
    pub fn closure(&self) -> &Closure {
        &self.closure
    }

    /// The action in coordinates of the second kind (basis order).
    pub fn action(&self) -> &PolynomialAction {
        &self.action
    }

    /// The Wei–Norman system (basis order, controls on the inputs).
    pub fn wei_norman(&self) -> &WeiNorman {
        &self.wn
    }

    /// The Wei–Norman system prepared for numeric quadratures over
    /// polynomial segments of any degree.
    ///
    /// # Errors
    ///
    /// [`ReductionError::NotByQuadratures`] (as a [`SystemError`]) when the
    /// system has no integration order.
    pub(crate) fn quadratures(&self) -> Result<&Quadratures, SystemError> {
        self.quadratures.as_ref().map_err(|e| e.clone().into())
    }

    /// `x' = sum_a u_a X_a(x)` into `dx`.
    pub fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.state.len();
        let mut vals = vec![0.0; n * self.inputs];
        self.fields.eval_to(x, &mut vals);
        for (i, d) in dx.iter_mut().enumerate().take(n) {
            *d = (0..self.inputs).map(|a| u[a] * vals[a * n + i]).sum();
        }
    }

    /// The compiled propagator for controls of degree `degree`, derived on
    /// first use.
    ///
    /// # Errors
    ///
    /// As [`Propagator::new`].
    pub fn propagator(&self, degree: usize) -> Result<Arc<Propagator>, SystemError> {
        let mut map = self.propagators.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = map.get(&degree) {
            return Ok(p.clone());
        }
        let p = Arc::new(Propagator::new(&self.wn, degree)?);
        map.insert(degree, p.clone());
        Ok(p)
    }

    /// `x = Phi(-v, x0)`.
    pub fn point(&self, v: &[f64], x0: &[f64]) -> Vec<f64> {
        let g: Vec<f64> = v.iter().map(|a| -a).collect();
        self.action
            .act_f64(&g, x0)
            .expect("v and x0 have the sizes of the system")
    }

    /// The Wei–Norman `v` at the (sorted, within `[0, T]`) `times`:
    /// polynomial segments up to degree 10 by the compiled propagator of
    /// their degree ([`LieSystem::propagator`], derived on first use),
    /// higher ones (the minimum-energy controls are of degree 24) and
    /// Fourier ones
    /// (Taylor-expanded on short pieces) by polynomial quadratures.
    ///
    /// # Errors
    ///
    /// [`SystemError::Controls`] for the wrong arity, and the errors of the
    /// propagators.
    pub fn solve_v(
        &self,
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        controls.check_arity(self.inputs)?;
        let d = self.algebra().dim();
        let mut out = Vec::with_capacity(times.len());
        let mut v = vec![0.0; d];
        let mut start = 0.0;
        let mut ti = 0;
        let total = controls.total_time();
        // Propagators and buffers are fetched and allocated once, not per
        // segment: the loop over polynomial segments does no allocation.
        let mut props: HashMap<usize, Arc<Propagator>> = HashMap::new();
        let mut input: Vec<f64> = Vec::new();
        let mut next = vec![0.0; d];
        let segments = controls.segments();
        for (j, seg) in segments.iter().enumerate() {
            let last = j + 1 == segments.len();
            let end = start + seg.duration();
            let in_seg = |t: f64| t <= end || last;
            if let Some(degree) = seg.degree().filter(|&d| d <= MAX_SYMBOLIC_DEGREE) {
                let prop = match props.get(&degree) {
                    Some(p) => p.clone(),
                    None => {
                        let p = self.propagator(degree)?;
                        props.insert(degree, p.clone());
                        p
                    }
                };
                input.resize(prop.input_len(), 0.0);
                while ti < times.len() && in_seg(times[ti]) {
                    let s = (times[ti].min(total) - start).clamp(0.0, seg.duration());
                    let mut o = vec![0.0; d];
                    prop.propagate_segment_into(&v, seg, s, &mut input, &mut o);
                    out.push(o);
                    ti += 1;
                }
                prop.propagate_segment_into(&v, seg, seg.duration(), &mut input, &mut next);
                std::mem::swap(&mut v, &mut next);
            } else {
                // Fourier: Taylor-expanded subsegments (one, the segment
                // itself, for a polynomial).
                let w = seg
                    .inputs()
                    .iter()
                    .fold(0.0f64, |m, u| m.max(u.max_frequency()));
                let pieces = ((w * seg.duration() / 0.1).ceil() as usize).max(1);
                let h = seg.duration() / pieces as f64;
                for k in 0..pieces {
                    let s0 = k as f64 * h;
                    let b: Vec<UPoly> = seg
                        .inputs()
                        .iter()
                        .map(|u| UPoly::new(u.taylor(s0, TAYLOR_DEGREE)))
                        .collect();
                    let vs = self.quadratures()?.segment(&v, &b)?;
                    let sub_end = start + s0 + h;
                    while ti < times.len() && (times[ti] <= sub_end || (last && k + 1 == pieces)) {
                        let sigma = (times[ti].min(total) - start - s0).clamp(0.0, h);
                        out.push(vs.iter().map(|p| p.eval(sigma)).collect());
                        ti += 1;
                    }
                    v = vs.iter().map(|p| p.eval(h)).collect();
                }
            }
            start = end;
        }
        while out.len() < times.len() {
            out.push(v.clone());
        }
        Ok(out)
    }

    /// The exact states `x(t) = Phi(-v(t), x0)` at `times`.
    ///
    /// # Errors
    ///
    /// [`SystemError::Dimension`] for a wrong `x0`, and those of
    /// [`LieSystem::solve_v`].
    pub fn solve(
        &self,
        x0: &[f64],
        controls: &Controls,
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, SystemError> {
        if x0.len() != self.state.len() {
            return Err(SystemError::Dimension {
                what: "x0".into(),
                expected: self.state.len(),
                found: x0.len(),
            });
        }
        Ok(self
            .solve_v(controls, times)?
            .iter()
            .map(|v| self.point(v, x0))
            .collect())
    }
}
