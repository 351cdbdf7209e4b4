//! Compiled `f64` evaluation of elementary-function expressions.

use crate::transcendental::{Atom, parse_scaled_atom};
use crate::{CompiledPolys, Expr, Poly, Var};

/// Expressions `e_1..e_m` ([`Expr`]) in variables `x_1..x_n`, compiled
/// once for fast `f64` evaluation.
///
/// Each `e_i = N_i / prod_j f_j^(k_ij)`; the numerators and the distinct
/// denominator factors are compiled together as polynomials
/// ([`CompiledPolys`]) in the variables and the atoms. An evaluation
/// computes every atom once from its variable (`sin(x/d)`, `cos(x/d)`,
/// `exp(±x/d)`), runs the compiled program, and divides: no string work,
/// no allocation with a caller-owned scratch buffer.
///
/// # Examples
///
/// ```
/// use lie_core::{CompiledExprs, Expr, Var};
///
/// let vars = [Var::new("x"), Var::new("th")];
/// let e = [Expr::parse("tan(th)").unwrap(), Expr::parse("x*exp(-x/2)/(1 + x^2)").unwrap()];
/// let c = CompiledExprs::new(&e, &vars).unwrap();
/// let mut scratch = vec![0.0; c.scratch_len()];
/// let mut out = [0.0; 2];
/// c.eval_into(&[2.0, 0.5], &mut scratch, &mut out);
/// assert!((out[0] - 0.5f64.tan()).abs() < 1e-15);
/// assert!((out[1] - 2.0 * (-1.0f64).exp() / 5.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct CompiledExprs {
    n_vars: usize,
    /// For each atom (input `n_vars + a`): kind, input index, 1 / d.
    atoms: Vec<(Atom, usize, f64)>,
    program: CompiledPolys,
    n_outputs: usize,
    /// For each output, its denominator factors (program output, power).
    dens: Vec<Vec<(usize, i32)>>,
}

impl CompiledExprs {
    /// Compiles `exprs` over the input variables `vars` (in that order).
    ///
    /// # Errors
    ///
    /// [`crate::Error::MissingVariable`] if an expression uses a variable
    /// (or an atom of a variable) not in `vars`.
    pub fn new(exprs: &[Expr], vars: &[Var]) -> Result<CompiledExprs, crate::Error> {
        let mut inputs: Vec<Var> = vars.to_vec();
        let mut atoms = Vec::new();
        for e in exprs {
            for v in e.variables() {
                if inputs.contains(&v) {
                    continue;
                }
                let missing = || crate::Error::MissingVariable {
                    name: v.name().to_string(),
                    expression: e.to_string(),
                };
                let (kind, x, d) = parse_scaled_atom(v).ok_or_else(missing)?;
                let i = vars.iter().position(|&w| w == x).ok_or_else(missing)?;
                inputs.push(v);
                atoms.push((kind, i, 1.0 / d as f64));
            }
        }
        let mut polys: Vec<Poly> = exprs.iter().map(|e| e.numerator().clone()).collect();
        let mut dens = Vec::with_capacity(exprs.len());
        for e in exprs {
            let mut list = Vec::new();
            for (f, k) in e.denominator_factors() {
                let j = match polys[exprs.len()..].iter().position(|g| g == f) {
                    Some(j) => exprs.len() + j,
                    None => {
                        polys.push(f.clone());
                        polys.len() - 1
                    }
                };
                list.push((j, *k as i32));
            }
            dens.push(list);
        }
        let program = CompiledPolys::new(&polys, &inputs)?;
        Ok(CompiledExprs {
            n_vars: vars.len(),
            atoms,
            program,
            n_outputs: exprs.len(),
            dens,
        })
    }

    /// The number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// The length of the scratch buffer [`CompiledExprs::eval_into`] needs.
    pub fn scratch_len(&self) -> usize {
        let inputs = self.n_vars + self.atoms.len();
        inputs + self.program.scratch_len() + self.program.n_outputs()
    }

    /// Evaluates at `x` into `out`, using `scratch` (of length at least
    /// [`CompiledExprs::scratch_len`]).
    ///
    /// # Panics
    ///
    /// If a slice is shorter than required.
    pub fn eval_into(&self, x: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        let n_in = self.n_vars + self.atoms.len();
        let (input, rest) = scratch.split_at_mut(n_in);
        let (values, registers) = rest.split_at_mut(self.program.n_outputs());
        input[..self.n_vars].copy_from_slice(&x[..self.n_vars]);
        for (a, &(kind, i, inv_d)) in self.atoms.iter().enumerate() {
            let w = x[i] * inv_d;
            input[self.n_vars + a] = match kind {
                Atom::Sin => w.sin(),
                Atom::Cos => w.cos(),
                Atom::Exp => w.exp(),
                Atom::ExpNeg => (-w).exp(),
            };
        }
        self.program.eval_into(input, registers, values);
        for (k, o) in out.iter_mut().enumerate().take(self.n_outputs) {
            let mut v = values[k];
            for &(j, p) in &self.dens[k] {
                v /= values[j].powi(p);
            }
            *o = v;
        }
    }

    /// Evaluates at `x` (allocating).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        let mut scratch = vec![0.0; self.scratch_len()];
        let mut out = vec![0.0; self.n_outputs];
        self.eval_into(x, &mut scratch, &mut out);
        out
    }
}
