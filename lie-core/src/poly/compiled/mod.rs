//! Compiled `f64` evaluation of polynomial maps for hot loops.
//!
//! [`CompiledPolys`] compiles a list of polynomials `p_1..p_m` in variables
//! `x_1..x_n`, once and exactly, into two straight-line forms:
//!
//! - **The factored program**, for many points at once
//!   ([`CompiledPolys::eval_lanes`]):
//!   - *Horner factoring.* Each polynomial is split on a variable,
//!     `p = x q + r` with `q = (terms of p containing x) / x`, recursively
//!     (multivariate Horner); the split variable is the one occurring in the
//!     most terms. A dense form `sum_ij a_ij x_i y_j` then costs about one
//!     multiply-add per coefficient instead of a product, a scaling and an
//!     addition per term. The program is also derived for other orders of
//!     preference and unfactored, as sums of shared monomials (better when
//!     many outputs share powers, as `c_j s^(j+1)`), and the shortest kept.
//!   - *Common subexpressions.* Every sub-polynomial met while factoring is
//!     remembered, across all outputs, so equal pieces (a linear form shared
//!     by two outputs, a power) are computed once; equal operations on equal
//!     operands are merged too, and monomials are built from shorter ones.
//!   - *Fused instructions* (`a * b`, `c + a * b`, `c + k a`, `k a`,
//!     `a + b`, ...), each leaving its value in an accumulator that the next
//!     can read without a load (Horner chains are such runs); only values
//!     used later are stored, in registers allocated by a linear scan.
//!   - *Lanes.* The program runs on `L` points side by side (each register
//!     an `[f64; L]`), so reading an instruction is shared by `L`
//!     evaluations and the lane-wise arithmetic vectorises;
//!     [`CompiledPolys::eval_lanes_in`] chains programs without copies.
//!     [`CompiledPolys::lane_operation_count`] is what it executes per
//!     point.
//! - **The expanded form**, for one point at a time
//!   ([`CompiledPolys::eval_into`] and the other scalar entry points): every
//!   monomial once, as a product of a shorter monomial by a variable, then
//!   each output a dot product of coefficients with monomials. Its two
//!   branch-free loops beat the factored program on a single point
//!   (measured: up to 2x on Jacobians of closed forms, whose factored
//!   instructions must be dispatched one by one and whose Horner chains are
//!   sequential), although they execute more operations
//!   ([`CompiledPolys::operation_count`]). It is the form, and gives the
//!   values, this evaluator always had.
//!
//! Both run with a caller-owned scratch buffer (or a stack buffer): no
//! allocation and no tree walk per call. They round differently, but
//! nothing is approximated: each computes the exact polynomials in exact
//! arithmetic.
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

mod exprs;
pub use exprs::CompiledExprs;

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::Var;
use crate::{Monomial, Poly};

mod factor;

use factor::{Builder, Choice, Terms, Val};

/// A fast non-cryptographic hasher for the compiler's tables (the
/// multiply-rotate scheme of rustc's `FxHasher`): compiling is dominated by
/// hashing sub-polynomials, and SipHash's resistance to crafted keys is not
/// needed for them.
#[derive(Default)]
struct FastHasher(u64);

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(w));
        }
        for &b in chunks.remainder() {
            self.write_u64(u64::from(b));
        }
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.write_u64(u64::from(i));
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;

/// The largest scratch [`CompiledPolys::eval_to`] keeps on the stack.
pub(crate) const STACK_SCRATCH: usize = 256;

/// One instruction. Every instruction leaves its value in an accumulator
/// (a local of the evaluation loop, so in machine registers); the `Acc*`
/// forms read it back as an operand instead of loading a register. Only
/// values used later than by the next instruction are stored, by
/// [`Instr::store`].
#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    /// `a * b`
    Mul(u32, u32),
    /// `k * a`
    Scale(u32, f64),
    /// `a + b`
    Add(u32, u32),
    /// `a - b`
    Sub(u32, u32),
    /// `-a`
    Neg(u32),
    /// `a + k`
    AddConst(u32, f64),
    /// `c + a * b`
    MulAdd(u32, u32, u32),
    /// `c + k * a`
    ScaleAdd(u32, u32, f64),
    /// `acc * b`
    AccMul(u32),
    /// `k * acc`
    AccScale(f64),
    /// `acc + b`
    AccAdd(u32),
    /// `acc - b`
    AccSub(u32),
    /// `a - acc`
    AccSubFrom(u32),
    /// `-acc`
    AccNeg,
    /// `acc + k`
    AccAddConst(f64),
    /// `acc + a * b`
    AccMulAdd(u32, u32),
    /// `c + acc * b`
    MulAccAdd(u32, u32),
    /// `acc + k * a`
    AccScaleAdd(u32, f64),
    /// `c + k * acc`
    ScaleAccAdd(u32, f64),
}

/// An instruction and the register its value is stored in (`NO_STORE`:
/// only the next instruction uses it, through the accumulator).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Instr {
    op: Op,
    store: u32,
}

const NO_STORE: u32 = u32::MAX;

/// Where an output comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Out {
    Reg(u32),
    Const(f64),
}

/// A compiled polynomial map `R^n -> R^m` (see the module docs).
#[derive(Clone, Debug)]
pub struct CompiledPolys {
    n_inputs: usize,
    /// The factored program (lanes).
    program: Vec<Instr>,
    outputs: Vec<Out>,
    registers: usize,
    flops: usize,
    /// The expanded form (one point at a time).
    sums: Sums,
    terms: usize,
}

/// The expanded form, for one point at a time: every monomial once, as one
/// product of a shorter monomial by a variable, then each output a dot
/// product of coefficients with monomials. Two branch-free loops: for a
/// single point they run faster than the factored program, whose
/// instructions must be dispatched one by one and whose Horner chains are
/// sequential, although they execute more operations.
#[derive(Clone, Debug)]
struct Sums {
    /// `r[dst] = r[a] * r[b]`, in order.
    products: Vec<(u32, u32, u32)>,
    /// Per output: constant term and `(coefficient, register)` pairs.
    outputs: Vec<(f64, Vec<(f64, u32)>)>,
    registers: usize,
    ops: usize,
}

impl Sums {
    /// Monomials in the order of the terms, each `m = m' * v` for its
    /// variable of largest exponent (the last such in storage order), so
    /// powers and shorter monomials are reused. (This is the evaluator the
    /// workspace had before the factored one; its values are unchanged.)
    fn new(polys: &[Poly], index: &FastMap<Var, usize>, n: usize) -> Sums {
        fn register(
            m: &Monomial,
            index: &FastMap<Var, usize>,
            regs: &mut u32,
            monos: &mut FastMap<Monomial, u32>,
            products: &mut Vec<(u32, u32, u32)>,
        ) -> u32 {
            if let [(v, 1)] = m.pairs() {
                return index[v] as u32;
            }
            if let Some(&r) = monos.get(m) {
                return r;
            }
            let &(v, _) = m
                .pairs()
                .iter()
                .max_by_key(|&&(_, e)| e)
                .expect("non-constant monomial");
            let rest = m.shift(v, -1).expect("positive exponent");
            let a = register(&rest, index, regs, monos, products);
            let r = *regs;
            *regs += 1;
            products.push((r, a, index[&v] as u32));
            monos.insert(m.clone(), r);
            r
        }
        let mut regs = n as u32;
        let mut monos: FastMap<Monomial, u32> = FastMap::default();
        let mut products = Vec::new();
        let mut outputs = Vec::with_capacity(polys.len());
        let mut ops = 0;
        for p in polys {
            let mut constant = 0.0;
            let mut terms = Vec::new();
            for (m, c) in p.terms() {
                if m.is_one() {
                    constant = c.to_f64();
                } else {
                    let r = register(m, index, &mut regs, &mut monos, &mut products);
                    terms.push((c.to_f64(), r));
                }
            }
            for (k, (c, _)) in terms.iter().enumerate() {
                ops += usize::from(c.abs() != 1.0) + usize::from(k > 0);
            }
            ops += usize::from(constant != 0.0 && !terms.is_empty());
            outputs.push((constant, terms));
        }
        ops += products.len();
        Sums {
            products,
            outputs,
            registers: regs as usize,
            ops,
        }
    }

    /// On registers whose first inputs hold the inputs.
    #[inline(always)]
    fn run(&self, r: &mut [f64], out: &mut [f64]) {
        let r = &mut r[..self.registers];
        let out = &mut out[..self.outputs.len()];
        for &(d, a, b) in &self.products {
            r[d as usize] = r[a as usize] * r[b as usize];
        }
        for (o, (c0, terms)) in out.iter_mut().zip(&self.outputs) {
            let mut s = *c0;
            for &(c, i) in terms {
                s += c * r[i as usize];
            }
            *o = s;
        }
    }
}

/// A value a register (or a lane array of registers) can hold.
trait Lane: Copy {
    fn splat(k: f64) -> Self;
    fn mul(self, o: Self) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn neg(self) -> Self;
    fn scale(self, k: f64) -> Self;
    fn add_const(self, k: f64) -> Self;
    fn mul_add(self, a: Self, b: Self) -> Self;
    fn scale_add(self, a: Self, k: f64) -> Self;
}

macro_rules! lanewise {
    ($self:ident, |$i:ident| $e:expr) => {{
        let mut r = $self;
        for $i in 0..L {
            r[$i] = $e;
        }
        r
    }};
}

impl<const L: usize> Lane for [f64; L] {
    #[inline(always)]
    fn splat(k: f64) -> Self {
        [k; L]
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        lanewise!(self, |i| self[i] * o[i])
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        lanewise!(self, |i| self[i] + o[i])
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        lanewise!(self, |i| self[i] - o[i])
    }
    #[inline(always)]
    fn neg(self) -> Self {
        lanewise!(self, |i| -self[i])
    }
    #[inline(always)]
    fn scale(self, k: f64) -> Self {
        lanewise!(self, |i| k * self[i])
    }
    #[inline(always)]
    fn add_const(self, k: f64) -> Self {
        lanewise!(self, |i| self[i] + k)
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        lanewise!(self, |i| self[i] + a[i] * b[i])
    }
    #[inline(always)]
    fn scale_add(self, a: Self, k: f64) -> Self {
        lanewise!(self, |i| self[i] + k * a[i])
    }
}

impl CompiledPolys {
    /// Compiles `polys` over the input variables `vars` (in that order).
    ///
    /// # Errors
    ///
    /// [`crate::Error::MissingVariable`] if a polynomial uses a variable not
    /// in `vars`.
    pub fn new(polys: &[Poly], vars: &[Var]) -> Result<CompiledPolys, crate::Error> {
        let index: FastMap<Var, usize> = vars.iter().enumerate().map(|(i, &v)| (v, i)).collect();
        let n = vars.len();
        let mut dense: Vec<Terms> = Vec::with_capacity(polys.len());
        let mut terms = 0;
        for p in polys {
            terms += p.n_terms();
            let mut t: Terms = Vec::with_capacity(p.n_terms());
            for (m, c) in p.terms() {
                let mut e = vec![0u32; n];
                for &(v, k) in m.pairs() {
                    match index.get(&v) {
                        Some(&i) => e[i] = k,
                        None => {
                            return Err(crate::Error::MissingVariable {
                                name: v.name().to_string(),
                                expression: p.to_string(),
                            });
                        }
                    }
                }
                t.push((e, c.clone()));
            }
            t.sort();
            dense.push(t);
        }
        let best = [
            Choice::MostFrequent,
            Choice::MostFrequentLast,
            Choice::First,
            Choice::Expanded,
        ]
        .into_iter()
        .map(|choice| {
            let mut b = Builder::new(n, choice);
            let outs: Vec<Val> = dense.iter().map(|t| b.horner(t.clone())).collect();
            let flops = b.flops(&outs);
            (flops, b, outs)
        })
        .min_by_key(|(flops, _, _)| *flops)
        .expect("four strategies");
        let (_, b, outs) = best;
        let mut c = b.finish(&outs);
        c.sums = Sums::new(polys, &index, n);
        c.terms = terms;
        Ok(c)
    }

    /// The number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// The number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The length of the scratch buffer [`CompiledPolys::eval_into`] and
    /// [`CompiledPolys::eval_lanes`] need (inputs included).
    pub fn scratch_len(&self) -> usize {
        self.registers.max(self.sums.registers)
    }

    /// The floating-point operations (multiplications, additions,
    /// negations; multiplications by `±1` are not counted) one evaluation at
    /// a single point ([`CompiledPolys::eval_into`] and the other scalar
    /// entry points) executes: those of the expanded form (see the module
    /// docs).
    pub fn operation_count(&self) -> usize {
        self.sums.ops
    }

    /// The floating-point operations the factored program executes per
    /// point in [`CompiledPolys::eval_lanes`] (a fused `c + a * b` counting
    /// two).
    pub fn lane_operation_count(&self) -> usize {
        self.flops
    }

    /// The number of instructions of the factored program (a fused
    /// multiply-add is one instruction).
    pub fn instruction_count(&self) -> usize {
        self.program.len()
    }

    /// The number of terms of the polynomials compiled, for comparison with
    /// [`CompiledPolys::operation_count`]: term-by-term evaluation costs
    /// about two operations per term plus the monomials.
    pub fn term_count(&self) -> usize {
        self.terms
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
        self.sums.run(scratch, out);
    }

    /// As [`CompiledPolys::eval_into`], with the inputs given in consecutive
    /// parts (e.g. the two arguments of a group law) copied straight into
    /// the registers.
    ///
    /// # Panics
    ///
    /// If a slice is shorter than required.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{CompiledPolys, Poly, Var};
    ///
    /// let vars = Var::indexed("x", 2);
    /// let c = CompiledPolys::new(&[Poly::parse("x1 - x2").unwrap()], &vars).unwrap();
    /// let mut scratch = vec![0.0; c.scratch_len()];
    /// let mut out = [0.0];
    /// c.eval_parts_into(&[&[5.0], &[2.0]], &mut scratch, &mut out);
    /// assert_eq!(out, [3.0]);
    /// ```
    #[inline]
    pub fn eval_parts_into(&self, parts: &[&[f64]], scratch: &mut [f64], out: &mut [f64]) {
        let mut pos = 0;
        for p in parts {
            scratch[pos..pos + p.len()].copy_from_slice(p);
            pos += p.len();
        }
        assert_eq!(pos, self.n_inputs, "the parts must hold every input");
        self.sums.run(scratch, out);
    }

    /// Evaluates at `x` into `out` with a scratch buffer on the stack when
    /// [`CompiledPolys::scratch_len`] is at most 256 (no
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
        let registers = self.sums.registers;
        if registers <= 16 {
            let mut scratch = [0.0f64; 16];
            self.eval_parts_into(parts, &mut scratch, out);
        } else if registers <= 32 {
            let mut scratch = [0.0f64; 32];
            self.eval_parts_into(parts, &mut scratch, out);
        } else if registers <= 64 {
            let mut scratch = [0.0f64; 64];
            self.eval_parts_into(parts, &mut scratch, out);
        } else if registers <= STACK_SCRATCH {
            let mut scratch = [0.0f64; STACK_SCRATCH];
            self.eval_parts_into(parts, &mut scratch, out);
        } else {
            let mut scratch = vec![0.0; registers];
            self.eval_parts_into(parts, &mut scratch, out);
        }
    }

    /// Evaluates at `L` points at once: lane `l` of `x[i]` is input `i` of
    /// point `l`, and lane `l` of `out[j]` receives output `j` there.
    /// `scratch` needs [`CompiledPolys::scratch_len`] entries. The lanes run
    /// the factored program (the same polynomials as
    /// [`CompiledPolys::eval_into`], with fewer operations and so other
    /// roundings); its instructions are read once for all lanes, and the
    /// lane-wise arithmetic vectorises.
    ///
    /// # Panics
    ///
    /// If a slice is shorter than required.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{CompiledPolys, Poly, Var};
    ///
    /// let vars = Var::indexed("x", 2);
    /// let c = CompiledPolys::new(&[Poly::parse("x1^2*x2 + 1").unwrap()], &vars).unwrap();
    /// let mut scratch = vec![[0.0; 4]; c.scratch_len()];
    /// let x = [[1.0, 2.0, 3.0, 4.0], [1.0, 1.0, 2.0, 0.5]];
    /// let mut out = [[0.0; 4]];
    /// c.eval_lanes(&x, &mut scratch, &mut out);
    /// assert_eq!(out, [[2.0, 5.0, 19.0, 9.0]]);
    /// ```
    #[inline]
    pub fn eval_lanes<const L: usize>(
        &self,
        x: &[[f64; L]],
        scratch: &mut [[f64; L]],
        out: &mut [[f64; L]],
    ) {
        scratch[..self.n_inputs].copy_from_slice(&x[..self.n_inputs]);
        self.run(scratch, out);
    }

    /// As [`CompiledPolys::eval_lanes`], with the inputs already in
    /// `registers[..n_inputs]` (they are overwritten): no copy in, so the
    /// outputs of one program can be written straight into the input
    /// registers of the next. `registers` needs
    /// [`CompiledPolys::scratch_len`] entries.
    ///
    /// # Panics
    ///
    /// If a slice is shorter than required.
    ///
    /// # Examples
    ///
    /// ```
    /// use lie_core::{CompiledPolys, Poly, Var};
    ///
    /// let x = Var::indexed("x", 2);
    /// let square = CompiledPolys::new(&[Poly::parse("x1^2 - x2").unwrap()], &x).unwrap();
    /// let halve = CompiledPolys::new(&[Poly::parse("x1/2").unwrap()], &x[..1]).unwrap();
    /// let mut r1 = vec![[0.0; 2]; square.scratch_len()];
    /// let mut r2 = vec![[0.0; 2]; halve.scratch_len()];
    /// r1[0] = [3.0, 4.0];
    /// r1[1] = [1.0, 2.0];
    /// square.eval_lanes_in(&mut r1, &mut r2[..1]);
    /// let mut out = [[0.0; 2]];
    /// halve.eval_lanes_in(&mut r2, &mut out);
    /// assert_eq!(out, [[4.0, 7.0]]);
    /// ```
    #[inline]
    pub fn eval_lanes_in<const L: usize>(&self, registers: &mut [[f64; L]], out: &mut [[f64; L]]) {
        self.run(registers, out);
    }

    /// The factored program on registers whose first `n_inputs` hold the
    /// inputs.
    #[inline(always)]
    fn run<T: Lane>(&self, r: &mut [T], out: &mut [T]) {
        let r = &mut r[..self.registers];
        let mut acc = T::splat(0.0);
        for ins in &self.program {
            let g = |i: u32| r[i as usize];
            acc = match ins.op {
                Op::Mul(a, b) => g(a).mul(g(b)),
                Op::Scale(a, k) => g(a).scale(k),
                Op::Add(a, b) => g(a).add(g(b)),
                Op::Sub(a, b) => g(a).sub(g(b)),
                Op::Neg(a) => g(a).neg(),
                Op::AddConst(a, k) => g(a).add_const(k),
                Op::MulAdd(c, a, b) => g(c).mul_add(g(a), g(b)),
                Op::ScaleAdd(c, a, k) => g(c).scale_add(g(a), k),
                Op::AccMul(b) => acc.mul(g(b)),
                Op::AccScale(k) => acc.scale(k),
                Op::AccAdd(b) => acc.add(g(b)),
                Op::AccSub(b) => acc.sub(g(b)),
                Op::AccSubFrom(a) => g(a).sub(acc),
                Op::AccNeg => acc.neg(),
                Op::AccAddConst(k) => acc.add_const(k),
                Op::AccMulAdd(a, b) => acc.mul_add(g(a), g(b)),
                Op::MulAccAdd(c, b) => g(c).mul_add(acc, g(b)),
                Op::AccScaleAdd(a, k) => acc.scale_add(g(a), k),
                Op::ScaleAccAdd(c, k) => g(c).scale_add(acc, k),
            };
            if ins.store != NO_STORE {
                r[ins.store as usize] = acc;
            }
        }
        let out = &mut out[..self.outputs.len()];
        for (o, w) in out.iter_mut().zip(&self.outputs) {
            *o = match *w {
                Out::Reg(i) => r[i as usize],
                Out::Const(k) => T::splat(k),
            };
        }
    }

    /// Evaluates at `x`, allocating the scratch and the result (convenient,
    /// not for hot loops).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        let mut scratch = vec![0.0; self.sums.registers];
        let mut out = vec![0.0; self.outputs.len()];
        self.eval_into(x, &mut scratch, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horner_factors_and_counts_operations() {
        let vars = Var::indexed("x", 2);
        let p = [Poly::parse("x1^3 + x1^2 + x1").unwrap()];
        let c = CompiledPolys::new(&p, &vars).unwrap();
        // x1 (x1 (x1 + 1) + 1): two additions of a constant, two products;
        // expanded: x1^2, x1^3 and two additions.
        assert_eq!(c.lane_operation_count(), 4);
        assert_eq!(c.operation_count(), 4);
        assert_eq!(c.eval(&[2.0, 0.0]), vec![14.0]);
    }

    #[test]
    fn a_bilinear_form_costs_a_multiply_add_per_coefficient() {
        let vars = Var::indexed("x", 4);
        let p = [Poly::parse("x1*x3/2 + x1*x4/3 + x2*x3/5 + x2*x4/7").unwrap()];
        let c = CompiledPolys::new(&p, &vars).unwrap();
        // x1 (x3/2 + x4/3) + x2 (x3/5 + x4/7): 4 scalings (2 fused), 2
        // products (1 fused): 9 operations instead of 4 products, 4 scalings
        // and 3 additions.
        assert_eq!(c.lane_operation_count(), 9);
        assert_eq!(c.operation_count(), 11);
        let x = [0.5, -1.5, 2.0, 3.0];
        let want = p[0].eval_f64(&vars, &x).unwrap();
        assert!((c.eval(&x)[0] - want).abs() < 1e-15);
    }

    #[test]
    fn shared_pieces_are_computed_once_and_registers_reused() {
        let vars = Var::indexed("x", 3);
        let l = "(x2 + 2*x3)";
        let p = [
            Poly::parse(&format!("x1*{l}")).unwrap(),
            Poly::parse(&format!("x1^2*{l} + 1")).unwrap(),
        ];
        let c = CompiledPolys::new(&p, &vars).unwrap();
        let x = [1.5, -0.25, 0.75];
        let got = c.eval(&x);
        for (g, q) in got.iter().zip(&p) {
            assert!((g - q.eval_f64(&vars, &x).unwrap()).abs() < 1e-15);
        }
        // x2 + 2 x3 once (1 fused op), times x1, times x1 again plus 1.
        assert!(
            c.lane_operation_count() <= 5,
            "{}",
            c.lane_operation_count()
        );
        assert!(c.instruction_count() <= 5, "{}", c.instruction_count());
    }

    #[test]
    fn lanes_agree_with_scalar_evaluation() {
        let vars = Var::indexed("x", 3);
        let p = [
            Poly::parse("x1^2*x2 - 3*x3 + x1*x2*x3/7 - 2").unwrap(),
            Poly::parse("-x1").unwrap(),
            Poly::zero(),
            Poly::parse("5/3").unwrap(),
        ];
        let c = CompiledPolys::new(&p, &vars).unwrap();
        let pts = [[0.5, 1.0, -2.0], [3.0, -0.125, 0.25], [1e3, 2.0, 1e-3]];
        let mut x = [[0.0; 3]; 3];
        for (l, pt) in pts.iter().enumerate() {
            for i in 0..3 {
                x[i][l] = pt[i];
            }
        }
        let mut scratch = vec![[0.0; 3]; c.scratch_len()];
        let mut out = [[0.0; 3]; 4];
        c.eval_lanes(&x, &mut scratch, &mut out);
        for (l, pt) in pts.iter().enumerate() {
            let s = c.eval(pt);
            for j in 0..4 {
                assert!((out[j][l] - s[j]).abs() <= 1e-15 * s[j].abs().max(1.0));
            }
        }
    }

    #[test]
    fn rejects_unknown_variables() {
        let vars = Var::indexed("x", 1);
        let e = CompiledPolys::new(&[Poly::parse("x1*y").unwrap()], &vars).unwrap_err();
        assert!(e.to_string().contains("'y'"), "{e}");
    }
}
