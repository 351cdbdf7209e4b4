//! Exact integration of Wei–Norman systems by quadratures.
//!
//! When each `v_k'` depends only on `v`s found before it (an adapted order
//! always gives this), the system is solved one integral at a time, and for
//! controls that are polynomial on a segment every integral is a
//! polynomial: with `v(s) = v0 + int_0^s v'(σ) dσ` on a segment of local
//! time `s`, the solution is a polynomial in `v0`, the control
//! coefficients and `s`. [`Propagator`] derives that polynomial once per
//! control degree, symbolically and exactly, and compiles it; propagating
//! through a segment is then one evaluation of a straight-line program,
//! with no step size and no error beyond rounding. This is the closed form
//! (sol_vs__rb_two_oscil) of the paper, for every nilpotent system.
//!
//! # Examples
//!
//! ```
//! use lie_reduction::{PiecewisePolynomial, Propagator, WeiNorman};
//! use lie_core::catalogue;
//!
//! let wn = WeiNorman::new(&catalogue::rigid_body(), None, Some(&[0, 1])).unwrap();
//! let prop = Propagator::new(&wn, 0).unwrap();
//! // b = (1, 1) for one unit of time: v1 = v2 = 1, v3 = 1/2, v4 = int s (s/2 + s) = 1/2.
//! let v = prop.propagate(&[0.0; 4], &[vec![1.0], vec![1.0]], 1.0).unwrap();
//! assert_eq!(v, vec![1.0, 1.0, 0.5, 0.5]);
//! let u = PiecewisePolynomial::constant(&[(1.0, vec![1.0, 1.0]), (0.5, vec![-2.0, 0.0])], 2).unwrap();
//! let sol = prop.integrate(&u).unwrap();
//! assert_eq!(sol.final_v()[0], 0.0);
//! ```

use std::collections::HashMap;

use lie_core::{CompiledPolys, Poly, Var};

use crate::controls::PiecewisePolynomial;
use crate::error::ReductionError;
use crate::wei_norman::WeiNorman;

/// The order in which `wn` is integrated one quadrature at a time, or the
/// error naming the first dependency that prevents it (and an adapted order
/// that works, when there is one).
fn integration_order(wn: &WeiNorman) -> Result<Vec<usize>, ReductionError> {
    wn.integration_order().ok_or_else(|| {
        let (k, j) = wn.first_violation(wn.order()).unwrap_or((0, 0));
        let basis = wn.algebra().basis();
        ReductionError::NotByQuadratures {
            order: wn.order_names().join(","),
            var: k + 1,
            depends: j + 1,
            hint: wn
                .algebra()
                .malcev_order()
                .map(|o| {
                    let names: Vec<&str> = o.iter().map(|&i| basis[i].as_str()).collect();
                    format!("; the adapted order [{}] is", names.join(","))
                })
                .unwrap_or_default(),
        }
    })
}

/// The compiled exact solution over one segment of polynomial controls of
/// a fixed degree (see the module docs).
#[derive(Clone, Debug)]
pub struct Propagator {
    degree: usize,
    n: usize,
    inputs: Vec<usize>,
    /// `v(s)` in `(w, c, s)`: `w` the start values, `c[k][d]` the control
    /// coefficients, `s` the local time.
    solution: Vec<Poly>,
    w: Vec<Var>,
    c: Vec<Vec<Var>>,
    s: Var,
    compiled: CompiledPolys,
}

impl Propagator {
    /// Derives the propagator of `wn` for controls of degree at most
    /// `degree` on each segment.
    ///
    /// # Errors
    ///
    /// [`ReductionError::NotByQuadratures`] if no order of integration
    /// exists.
    pub fn new(wn: &WeiNorman, degree: usize) -> Result<Propagator, ReductionError> {
        let n = wn.v_vars().len();
        let seq = integration_order(wn)?;
        let w = Var::indexed("__prop_w", n);
        let s = Var::new("__prop_s");
        let inputs = wn.inputs().to_vec();
        let c: Vec<Vec<Var>> = inputs
            .iter()
            .map(|&k| {
                (0..=degree)
                    .map(|d| Var::new(&format!("__prop_c{k}_{d}")))
                    .collect()
            })
            .collect();
        // b_k(s) as polynomials in (c, s).
        let mut subs: HashMap<Var, Poly> = HashMap::new();
        for (idx, &k) in inputs.iter().enumerate() {
            let mut bk = Poly::zero();
            for (d, &cv) in c[idx].iter().enumerate() {
                bk = &bk + &(&Poly::var(cv) * &Poly::var(s).pow(d as u32));
            }
            subs.insert(wn.b_vars()[k], bk);
        }
        let mut solution: Vec<Poly> = vec![Poly::zero(); n];
        for &k in &seq {
            let integrand = wn.equations()[k].substitute(&subs);
            let vk = &Poly::var(w[k]) + &integrand.integrate(s);
            subs.insert(wn.v_vars()[k], vk.clone());
            solution[k] = vk;
        }
        let inputs_vars: Vec<Var> = w
            .iter()
            .chain(c.iter().flatten())
            .chain(std::iter::once(&s))
            .copied()
            .collect();
        let compiled = CompiledPolys::new(&solution, &inputs_vars)?;
        Ok(Propagator {
            degree,
            n,
            inputs,
            solution,
            w,
            c,
            s,
            compiled,
        })
    }

    /// The control degree it was derived for.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The compiled closed form (to report its operation count).
    pub fn compiled(&self) -> &CompiledPolys {
        &self.compiled
    }

    /// The closed form `v(s)` in the start values `w`, the coefficients and
    /// `s`, with the variables renamed `w1..wn`, `c<k>_<d>` (input `k`,
    /// 1-based basis index, power `d`) and `s`.
    pub fn closed_form(&self) -> Vec<Poly> {
        let mut map = HashMap::new();
        for (i, &w) in self.w.iter().enumerate() {
            map.insert(w, Var::new(&format!("w{}", i + 1)));
        }
        for (idx, &k) in self.inputs.iter().enumerate() {
            for (d, &cv) in self.c[idx].iter().enumerate() {
                map.insert(cv, Var::new(&format!("c{}_{d}", k + 1)));
            }
        }
        map.insert(self.s, Var::new("s"));
        self.solution.iter().map(|p| p.rename(&map)).collect()
    }

    /// `v` after local time `s` from `v0`, with `coefficients[k]` the
    /// polynomial of input `k` (at most `degree + 1` entries), into `out`;
    /// `scratch` must hold [`Propagator::input_len`] values.
    ///
    /// # Panics
    ///
    /// If a slice is too short (use [`Propagator::propagate`] for checked
    /// input).
    #[inline]
    pub fn propagate_into(
        &self,
        v0: &[f64],
        coefficients: &[Vec<f64>],
        s: f64,
        input: &mut [f64],
        out: &mut [f64],
    ) {
        input[..self.n].copy_from_slice(&v0[..self.n]);
        let mut pos = self.n;
        for c in coefficients {
            for d in 0..=self.degree {
                input[pos] = c.get(d).copied().unwrap_or(0.0);
                pos += 1;
            }
        }
        input[pos] = s;
        self.compiled.eval_to(&input[..pos + 1], out);
    }

    /// The length of the input buffer of [`Propagator::propagate_into`].
    pub fn input_len(&self) -> usize {
        self.n + self.inputs.len() * (self.degree + 1) + 1
    }

    /// `v` after local time `s` from `v0` (checked).
    ///
    /// # Errors
    ///
    /// [`ReductionError::Dimension`] / [`ReductionError::Controls`] for
    /// wrong sizes, too high a degree or non-finite values.
    pub fn propagate(
        &self,
        v0: &[f64],
        coefficients: &[Vec<f64>],
        s: f64,
    ) -> Result<Vec<f64>, ReductionError> {
        if v0.len() != self.n {
            return Err(ReductionError::Dimension {
                what: "v0".into(),
                expected: self.n,
                got: v0.len(),
            });
        }
        if coefficients.len() != self.inputs.len() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "{} inputs given, the system has {}",
                    coefficients.len(),
                    self.inputs.len()
                ),
            });
        }
        if coefficients.iter().any(|c| c.len() > self.degree + 1) {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!("a control has degree above {}", self.degree),
            });
        }
        if !s.is_finite()
            || v0
                .iter()
                .chain(coefficients.iter().flatten())
                .any(|x| !x.is_finite())
        {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: "non-finite value".into(),
            });
        }
        let mut input = vec![0.0; self.input_len()];
        let mut out = vec![0.0; self.n];
        self.propagate_into(v0, coefficients, s, &mut input, &mut out);
        Ok(out)
    }

    /// The exact solution for piecewise-polynomial controls from `v(0) = 0`.
    ///
    /// # Errors
    ///
    /// [`ReductionError::Controls`] if the controls have the wrong arity or
    /// a degree above the propagator's.
    pub fn integrate(
        &self,
        controls: &PiecewisePolynomial,
    ) -> Result<ExactSolution, ReductionError> {
        if controls.inputs() != self.inputs.len() {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "{} inputs given, the system has {}",
                    controls.inputs(),
                    self.inputs.len()
                ),
            });
        }
        if controls.degree() > self.degree {
            return Err(ReductionError::Controls {
                segment: 0,
                detail: format!(
                    "degree {} above the propagator's {}",
                    controls.degree(),
                    self.degree
                ),
            });
        }
        let mut input = vec![0.0; self.input_len()];
        let mut v = vec![0.0; self.n];
        let mut starts = Vec::with_capacity(controls.segments().len());
        let mut next = vec![0.0; self.n];
        for seg in controls.segments() {
            starts.push(v.clone());
            self.propagate_into(&v, &seg.coefficients, seg.duration, &mut input, &mut next);
            std::mem::swap(&mut v, &mut next);
        }
        Ok(ExactSolution {
            propagator: self.clone(),
            controls: controls.clone(),
            starts,
            end: v,
        })
    }
}

/// Solves the Wei–Norman system of `wn` over one segment by numeric
/// polynomial quadratures ([`crate::upoly`]): from `v0`, with input `k`
/// equal to the polynomial `controls[k]` in the local time, returns `v(s)`
/// as polynomials in `s`.
///
/// # Errors
///
/// [`ReductionError::NotByQuadratures`] without an integration order,
/// [`ReductionError::Dimension`] / [`ReductionError::Controls`] for sizes
/// that do not fit.
pub fn quadrature_segment(
    wn: &WeiNorman,
    v0: &[f64],
    controls: &[crate::upoly::UPoly],
) -> Result<Vec<crate::upoly::UPoly>, ReductionError> {
    use crate::upoly::{UPoly, eval_at};
    let n = wn.v_vars().len();
    if v0.len() != n {
        return Err(ReductionError::Dimension {
            what: "v0".into(),
            expected: n,
            got: v0.len(),
        });
    }
    if controls.len() != wn.inputs().len() {
        return Err(ReductionError::Controls {
            segment: 0,
            detail: format!(
                "{} inputs given, the system has {}",
                controls.len(),
                wn.inputs().len()
            ),
        });
    }
    let seq = integration_order(wn)?;
    let vars: Vec<Var> = wn.v_vars().iter().chain(wn.b_vars()).copied().collect();
    let mut values = vec![UPoly::default(); 2 * n];
    for (idx, &k) in wn.inputs().iter().enumerate() {
        values[n + k] = controls[idx].clone();
    }
    for &k in &seq {
        let rate = eval_at(&wn.equations()[k], &vars, &values);
        values[k] = UPoly::constant(v0[k]).add(&rate.integrate());
    }
    values.truncate(n);
    Ok(values)
}

/// The exact Wei–Norman solution for given controls: `v(t)` at any time.
#[derive(Clone, Debug)]
pub struct ExactSolution {
    propagator: Propagator,
    controls: PiecewisePolynomial,
    starts: Vec<Vec<f64>>,
    end: Vec<f64>,
}

impl ExactSolution {
    /// `v` at the final time.
    pub fn final_v(&self) -> &[f64] {
        &self.end
    }

    /// `v` at the start of each segment.
    pub fn segment_starts(&self) -> &[Vec<f64>] {
        &self.starts
    }

    /// `v(t)`, exactly, for `t` in `[0, total time]`.
    pub fn eval(&self, t: f64) -> Option<Vec<f64>> {
        let (j, s) = self.controls.locate(t)?;
        let seg = &self.controls.segments()[j];
        self.propagator
            .propagate(&self.starts[j], &seg.coefficients, s)
            .ok()
    }

    /// The controls.
    pub fn controls(&self) -> &PiecewisePolynomial {
        &self.controls
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::upoly::UPoly;
    use lie_core::catalogue;

    #[test]
    fn numeric_quadratures_agree_with_the_compiled_closed_form() {
        let wn = WeiNorman::new(&catalogue::rigid_body(), None, Some(&[0, 1])).unwrap();
        let prop = Propagator::new(&wn, 2).unwrap();
        let v0 = [0.25, -0.5, 1.0, 2.0];
        let c = [vec![1.0, -0.5, 0.25], vec![-0.75, 0.5, 1.5]];
        let exact = prop.propagate(&v0, &c, 0.8).unwrap();
        let polys = quadrature_segment(
            &wn,
            &v0,
            &[UPoly::new(c[0].clone()), UPoly::new(c[1].clone())],
        )
        .unwrap();
        for (e, p) in exact.iter().zip(&polys) {
            assert!((e - p.eval(0.8)).abs() < 1e-14, "{e} vs {}", p.eval(0.8));
        }
        assert!(quadrature_segment(&wn, &v0, &[UPoly::new(vec![1.0])]).is_err());
    }
}
