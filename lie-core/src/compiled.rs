//! Compiled `f64` evaluation of polynomial maps for hot loops.
//!
//! [`CompiledPolys`] turns a list of polynomials `p_1..p_m` in variables
//! `x_1..x_n` into a straight-line program: every monomial that occurs in
//! any output is computed once, each as one multiplication of a shorter,
//! already computed monomial by a variable (so `x^2 y`, `x y` and `x^3 y`
//! share work), then each output is a dot product of coefficients with
//! monomials. Evaluation walks a flat instruction list with a caller-owned
//! scratch buffer: no allocation and no tree walk per call.
//!
//! # Examples
//!
//! ```
//! use lie_core::{CompiledPolys, Poly, Var};
//!
//! let vars = Var::indexed("x", 2);
//! let law = [Poly::parse("x1^2*x2 + 1").unwrap(), Poly::parse("x1*x2/2").unwrap()];
//! let c = CompiledPolys::new(&law, &vars).unwrap();
//! let mut scratch = vec![0.0; c.scratch_len()];
//! let mut out = [0.0; 2];
//! c.eval_into(&[2.0, 3.0], &mut scratch, &mut out);
//! assert_eq!(out, [13.0, 3.0]);
//! ```

use std::collections::HashMap;

use crate::poly::{Monomial, Poly};
use crate::var::Var;

/// The largest scratch [`CompiledPolys::eval_to`] keeps on the stack.
pub const STACK_SCRATCH: usize = 256;

/// A compiled polynomial map `R^n -> R^m` (see the module docs).
#[derive(Clone, Debug)]
pub struct CompiledPolys {
    n_inputs: usize,
    /// `scratch[dst] = scratch[a] * scratch[b]`, in order.
    products: Vec<(u32, u32, u32)>,
    /// Per output: constant term and `(coefficient, register)` pairs.
    outputs: Vec<(f64, Vec<(f64, u32)>)>,
    registers: usize,
}

impl CompiledPolys {
    /// Compiles `polys` over the input variables `vars` (in that order).
    ///
    /// # Errors
    ///
    /// [`crate::Error::MissingVariable`] if a polynomial uses a variable not
    /// in `vars`.
    pub fn new(polys: &[Poly], vars: &[Var]) -> Result<CompiledPolys, crate::Error> {
        let index: HashMap<Var, u32> = vars
            .iter()
            .enumerate()
            .map(|(i, &v)| (v, i as u32))
            .collect();
        let mut b = Builder {
            regs: vars.len() as u32,
            monos: HashMap::new(),
            products: Vec::new(),
            index: &index,
        };
        let mut outputs = Vec::with_capacity(polys.len());
        for p in polys {
            if let Some(v) = p.variables().into_iter().find(|v| !index.contains_key(v)) {
                return Err(crate::Error::MissingVariable {
                    name: v.name().to_string(),
                    expression: p.to_string(),
                });
            }
            let mut constant = 0.0;
            let mut terms = Vec::new();
            for (m, c) in p.terms() {
                if m.is_one() {
                    constant = c.to_f64();
                } else {
                    terms.push((c.to_f64(), b.register(m)));
                }
            }
            outputs.push((constant, terms));
        }
        Ok(CompiledPolys {
            n_inputs: vars.len(),
            registers: b.regs as usize,
            products: b.products,
            outputs,
        })
    }

    /// The number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// The number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The length of the scratch buffer [`CompiledPolys::eval_into`] needs.
    pub fn scratch_len(&self) -> usize {
        self.registers
    }

    /// The number of floating-point operations (multiplications and
    /// additions) one evaluation performs; multiplications by `±1` are not
    /// counted.
    pub fn operation_count(&self) -> usize {
        let mut ops = self.products.len();
        for (c0, terms) in &self.outputs {
            for (k, (c, _)) in terms.iter().enumerate() {
                if c.abs() != 1.0 {
                    ops += 1;
                }
                if k > 0 {
                    ops += 1;
                }
            }
            if *c0 != 0.0 && !terms.is_empty() {
                ops += 1;
            }
        }
        ops
    }

    /// Evaluates at `x` into `out`, using `scratch` (of length at least
    /// [`CompiledPolys::scratch_len`]) for intermediate values.
    ///
    /// # Panics
    ///
    /// If a slice is shorter than required.
    #[inline]
    pub fn eval_into(&self, x: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        scratch[..self.n_inputs].copy_from_slice(&x[..self.n_inputs]);
        self.run_program(scratch, out);
    }

    /// Evaluates at `x` into `out` with a scratch buffer on the stack when
    /// [`CompiledPolys::scratch_len`] is at most [`STACK_SCRATCH`] (no
    /// allocation), on the heap otherwise.
    #[inline]
    pub fn eval_to(&self, x: &[f64], out: &mut [f64]) {
        self.eval_parts_to(&[x], out);
    }

    /// As [`CompiledPolys::eval_to`], with the inputs given in consecutive
    /// parts (e.g. the two arguments of a group law), copied straight into
    /// the registers. Small programs use a small stack buffer, so a call
    /// costs little more than its arithmetic.
    #[inline]
    pub fn eval_parts_to(&self, parts: &[&[f64]], out: &mut [f64]) {
        #[inline(always)]
        fn run(c: &CompiledPolys, parts: &[&[f64]], scratch: &mut [f64], out: &mut [f64]) {
            let mut pos = 0;
            for p in parts {
                scratch[pos..pos + p.len()].copy_from_slice(p);
                pos += p.len();
            }
            c.run_program(scratch, out);
        }
        if self.registers <= 32 {
            let mut scratch = [0.0f64; 32];
            run(self, parts, &mut scratch, out);
        } else if self.registers <= STACK_SCRATCH {
            let mut scratch = [0.0f64; STACK_SCRATCH];
            run(self, parts, &mut scratch, out);
        } else {
            let mut scratch = vec![0.0; self.registers];
            run(self, parts, &mut scratch, out);
        }
    }

    /// The program on registers whose first `n_inputs` hold the inputs.
    #[inline(always)]
    fn run_program(&self, scratch: &mut [f64], out: &mut [f64]) {
        for &(d, a, b) in &self.products {
            scratch[d as usize] = scratch[a as usize] * scratch[b as usize];
        }
        for (o, (c0, terms)) in out.iter_mut().zip(&self.outputs) {
            let mut s = *c0;
            for &(c, r) in terms {
                s += c * scratch[r as usize];
            }
            *o = s;
        }
    }

    /// Evaluates at `x`, allocating the scratch and the result (convenient,
    /// not for hot loops).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        let mut scratch = vec![0.0; self.registers];
        let mut out = vec![0.0; self.outputs.len()];
        self.eval_into(x, &mut scratch, &mut out);
        out
    }
}

struct Builder<'a> {
    regs: u32,
    monos: HashMap<Monomial, u32>,
    products: Vec<(u32, u32, u32)>,
    index: &'a HashMap<Var, u32>,
}

impl Builder<'_> {
    fn register(&mut self, m: &Monomial) -> u32 {
        if let [(v, 1)] = m.pairs() {
            return self.index[v];
        }
        if let Some(&r) = self.monos.get(m) {
            return r;
        }
        // m = m' * v for the variable with the largest exponent: reuses
        // powers and shorter monomials.
        let &(v, _) = m
            .pairs()
            .iter()
            .max_by_key(|&&(_, e)| e)
            .expect("non-constant monomial");
        let rest = m.shift(v, -1).expect("positive exponent");
        let a = self.register(&rest);
        let b = self.index[&v];
        let r = self.regs;
        self.regs += 1;
        self.products.push((r, a, b));
        self.monos.insert(m.clone(), r);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_monomials_and_counts_operations() {
        let vars = Var::indexed("x", 2);
        let p = [Poly::parse("x1^3 + x1^2 + x1").unwrap()];
        let c = CompiledPolys::new(&p, &vars).unwrap();
        // x1^2 = x1*x1, x1^3 = x1^2*x1: two products, two additions.
        assert_eq!(c.operation_count(), 4);
        assert_eq!(c.eval(&[2.0, 0.0]), vec![14.0]);
    }

    #[test]
    fn rejects_unknown_variables() {
        let vars = Var::indexed("x", 1);
        let e = CompiledPolys::new(&[Poly::parse("x1*y").unwrap()], &vars).unwrap_err();
        assert!(e.to_string().contains("'y'"), "{e}");
    }
}
