//! Taylor-series integration of polynomial ODEs `z' = F(z)`.
//!
//! The right-hand side is compiled once into a straight-line program of
//! sums and products (monomials shared), so that the Taylor coefficients of
//! the solution follow by the recursion `z_(k+1) = F(z)_k / (k + 1)`, where
//! `F(z)_k`, the `k`-th coefficient of `F` along the series, only needs
//! `z_0..z_k` (Cauchy products). Steps are chosen so that the last two
//! retained terms are below rounding (Jorba–Zou), so the flow is integrated
//! to about `1e-16` relative.

use std::collections::HashMap;

use lie_core::{Poly, Var};

/// Steps beyond which an integration is abandoned (an extremal of a
/// well-posed problem needs a few dozen; a runaway Newton iterate more).
const MAX_STEPS: usize = 300;

/// A node of the program: a variable, a product, or a linear combination
/// (constant first).
#[derive(Clone, Debug)]
enum Node {
    Var,
    Mul(usize, usize),
    Lin(f64, Vec<(f64, usize)>),
}

/// A polynomial of the program: zero, a constant, or a node.
#[derive(Clone, Copy, Debug)]
enum Expr {
    Zero,
    Const(f64),
    Node(usize),
}

/// The compiled program of a [`TaylorOde`]: flat arrays, evaluated in
/// two sweeps over the node slots (the variables come first). Every
/// product multiplies a monomial by a variable and every monomial is a
/// variable or a product, so the products depend only on variables and
/// earlier products, and the linear combinations only on monomials: all
/// products first, then all linear combinations, respects every
/// dependency.
#[derive(Clone, Debug)]
struct Program {
    /// The node slots (variables, products, linear combinations).
    len: usize,
    /// `[dest, a, b]`: `slot[dest] = slot[a] slot[b]`, in dependency order.
    muls: Vec<[usize; 3]>,
    /// `(dest, c0, start, end)`: `slot[dest] = c0 + sum_(q in start..end)
    /// coefs[q] slot[terms[q]]`.
    lins: Vec<(usize, f64, usize, usize)>,
    coefs: Vec<f64>,
    terms: Vec<usize>,
}

impl Program {
    fn of(nodes: &[Node]) -> Program {
        let (mut muls, mut lins, mut coefs, mut terms) = (vec![], vec![], vec![], vec![]);
        for (id, node) in nodes.iter().enumerate() {
            match node {
                Node::Var => {}
                Node::Mul(a, b) => muls.push([id, *a, *b]),
                Node::Lin(c0, ts) => {
                    let start = terms.len();
                    for &(c, t) in ts {
                        coefs.push(c);
                        terms.push(t);
                    }
                    lins.push((id, *c0, start, terms.len()));
                }
            }
        }
        Program {
            len: nodes.len(),
            muls,
            lins,
            coefs,
            terms,
        }
    }
}

/// A polynomial ODE `z' = F(z)` with polynomial outputs `y = G(z)`,
/// compiled for Taylor-series integration of a fixed order.
#[derive(Clone, Debug)]
pub(crate) struct TaylorOde {
    dim: usize,
    /// The leading variables the step control looks at (the rest, e.g.
    /// variational equations, ride along on the same steps).
    controlled: usize,
    /// The relative size of the last two retained terms of a step.
    tolerance: f64,
    /// Steps beyond which an integration is abandoned.
    max_steps: usize,
    order: usize,
    program: Program,
    rhs: Vec<Expr>,
    outputs: Vec<Expr>,
}

/// One Taylor step: its length and the coefficients (in the local time) of
/// every output.
#[derive(Clone, Debug)]
pub(crate) struct TaylorStep {
    /// The step length.
    pub h: f64,
    /// `outputs[j][k]`: coefficient of `s^k` of output `j`.
    pub outputs: Vec<Vec<f64>>,
}

struct Builder {
    dim: usize,
    index: HashMap<Var, usize>,
    nodes: Vec<Node>,
    monomials: HashMap<Vec<u32>, usize>,
}

impl Builder {
    /// The node of the monomial `z^e`, built as the product of the
    /// monomial without its last variable and that variable (so a
    /// variational term `z^a w` costs one node over the shared `z^a`).
    fn monomial(&mut self, e: &[u32]) -> Option<usize> {
        let v = e.iter().rposition(|&a| a > 0)?;
        if let Some(&id) = self.monomials.get(e) {
            return Some(id);
        }
        let mut prev = e.to_vec();
        prev[v] -= 1;
        let id = match self.monomial(&prev) {
            None => v,
            Some(p) => {
                self.nodes.push(Node::Mul(p, v));
                self.nodes.len() - 1
            }
        };
        self.monomials.insert(e.to_vec(), id);
        Some(id)
    }

    fn poly(&mut self, p: &Poly) -> Expr {
        let mut c0 = 0.0;
        let mut terms = Vec::new();
        for (m, c) in p.sorted_terms() {
            let mut e = vec![0u32; self.dim];
            for &(v, a) in m.pairs() {
                let i = *self
                    .index
                    .get(&v)
                    .expect("the polynomials are in the ODE's variables");
                e[i] += a;
            }
            match self.monomial(&e) {
                None => c0 += c.to_f64(),
                Some(id) => terms.push((c.to_f64(), id)),
            }
        }
        match (terms.len(), c0 == 0.0) {
            (0, true) => Expr::Zero,
            (0, false) => Expr::Const(c0),
            (1, true) if terms[0].0 == 1.0 => Expr::Node(terms[0].1),
            _ => {
                self.nodes.push(Node::Lin(c0, terms));
                Expr::Node(self.nodes.len() - 1)
            }
        }
    }
}

impl TaylorOde {
    /// Compiles `z' = rhs(z)`, `y = outputs(z)` over `vars` for series of
    /// degree `order`, at least 2 (the step length reads the last two
    /// orders; a smaller one is raised to 2).
    pub(crate) fn new(vars: &[Var], rhs: &[Poly], outputs: &[Poly], order: usize) -> TaylorOde {
        let order = order.max(2);
        let dim = vars.len();
        let mut b = Builder {
            dim,
            index: vars.iter().enumerate().map(|(i, &v)| (v, i)).collect(),
            nodes: vec![Node::Var; dim],
            monomials: HashMap::new(),
        };
        let rhs = rhs.iter().map(|p| b.poly(p)).collect();
        let outputs = outputs.iter().map(|p| b.poly(p)).collect();
        TaylorOde {
            dim,
            controlled: dim,
            tolerance: 1e-16,
            max_steps: MAX_STEPS,
            order,
            program: Program::of(&b.nodes),
            rhs,
            outputs,
        }
    }

    /// The same ODE with the step control on the first `m` variables only.
    pub(crate) fn controlled_by(mut self, m: usize) -> TaylorOde {
        self.controlled = m.min(self.dim);
        self
    }

    /// The same ODE with steps of relative accuracy `tolerance`, abandoned
    /// beyond `max_steps` steps.
    pub(crate) fn with_tolerance(mut self, tolerance: f64, max_steps: usize) -> TaylorOde {
        self.tolerance = tolerance;
        self.max_steps = max_steps;
        self
    }

    fn coef(&self, e: Expr, k: usize, buf: &[f64]) -> f64 {
        let k1 = self.order + 1;
        match e {
            Expr::Zero => 0.0,
            Expr::Const(c) => {
                if k == 0 {
                    c
                } else {
                    0.0
                }
            }
            Expr::Node(n) => buf[n * k1 + k],
        }
    }

    /// The program's two sweeps at order `k` over `buf`, each node's
    /// coefficients `stride` apart: first every product (the Cauchy
    /// product of its two factors' coefficients up to `k`), then every
    /// linear combination. Order 0 with stride 1 is the program's value.
    fn sweep(&self, buf: &mut [f64], stride: usize, k: usize) {
        let prog = &self.program;
        for &[d, a, b] in &prog.muls {
            buf[d * stride + k] = if k == 0 {
                buf[a * stride] * buf[b * stride]
            } else {
                let (sa, sb) = (
                    &buf[a * stride..a * stride + k + 1],
                    &buf[b * stride..b * stride + k + 1],
                );
                sa.iter().zip(sb.iter().rev()).map(|(x, y)| x * y).sum()
            };
        }
        for &(d, c0, start, end) in &prog.lins {
            let (cs, ts) = (&prog.coefs[start..end], &prog.terms[start..end]);
            let c = if k == 0 { c0 } else { 0.0 };
            buf[d * stride + k] = cs
                .iter()
                .zip(ts)
                .fold(c, |s, (&c, &t)| s + c * buf[t * stride + k]);
        }
    }

    /// `F(z)` into `out` for the point `z` in the variables' slots
    /// `vals[..dim]` (the program at order 0; `vals` holds the nodes'
    /// values).
    fn derivative(&self, vals: &mut [f64], out: &mut [f64]) {
        self.sweep(vals, 1, 0);
        for (o, e) in out.iter_mut().zip(&self.rhs) {
            *o = match *e {
                Expr::Zero => 0.0,
                Expr::Const(c) => c,
                Expr::Node(n) => vals[n],
            };
        }
    }

    /// Integrates from `z0` over `[0, t]` by `steps` steps of the classical
    /// fourth-order Runge–Kutta method (no step control: a smooth map of
    /// `z0` for the shooting's intermediate stages); `None` on non-finite
    /// values.
    pub(crate) fn runge_kutta(&self, z0: &[f64], t: f64, steps: usize) -> Option<Vec<f64>> {
        let d = self.dim;
        let mut vals = vec![0.0; self.program.len];
        let mut k = vec![0.0; 4 * d];
        let mut z = z0.to_vec();
        let h = t / steps as f64;
        for _ in 0..steps {
            let (k1, rest) = k.split_at_mut(d);
            let (k2, rest) = rest.split_at_mut(d);
            let (k3, k4) = rest.split_at_mut(d);
            // Each stage's point is written into the variables' slots.
            vals[..d].copy_from_slice(&z);
            self.derivative(&mut vals, k1);
            for v in 0..d {
                vals[v] = z[v] + 0.5 * h * k1[v];
            }
            self.derivative(&mut vals, k2);
            for v in 0..d {
                vals[v] = z[v] + 0.5 * h * k2[v];
            }
            self.derivative(&mut vals, k3);
            for v in 0..d {
                vals[v] = z[v] + h * k3[v];
            }
            self.derivative(&mut vals, k4);
            for v in 0..d {
                z[v] += h / 6.0 * (k1[v] + 2.0 * (k2[v] + k3[v]) + k4[v]);
            }
        }
        z.iter().all(|v| v.is_finite()).then_some(z)
    }

    /// The Taylor coefficients of every node at `z0` into `buf`: those of
    /// the variables to the order, those of the other nodes to the order
    /// only if `full` (the outputs need it; the step and the state do
    /// not). Every entry read here is written first, so `buf` is reused as
    /// it is; without `full` the nodes' last-order entries are stale and
    /// must not be read (callers that read the outputs pass `full`).
    fn series(&self, z0: &[f64], buf: &mut Vec<f64>, full: bool) {
        let k1 = self.order + 1;
        let prog = &self.program;
        buf.resize(prog.len * k1, 0.0);
        for (v, &z) in z0.iter().enumerate() {
            buf[v * k1] = z;
        }
        let last = if full {
            self.order
        } else {
            self.order.saturating_sub(1)
        };
        for k in 0..=last {
            self.sweep(buf, k1, k);
            if k < self.order {
                for v in 0..self.dim {
                    buf[v * k1 + k + 1] = self.coef(self.rhs[v], k, buf) / (k + 1) as f64;
                }
            }
        }
    }

    /// The step length of the series in `buf` at `z0`: the last two
    /// retained terms of the controlled variables below
    /// `tolerance (1 + |z0|)` (by default `1e-16`: to rounding).
    fn step_length(&self, z0: &[f64], buf: &[f64]) -> f64 {
        let k1 = self.order + 1;
        let m = self.controlled;
        let scale = 1.0 + z0[..m].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let eps = self.tolerance * scale;
        let mut h = f64::INFINITY;
        for k in [self.order - 1, self.order] {
            let a = (0..m).fold(0.0f64, |m, v| m.max(buf[v * k1 + k].abs()));
            if a > 0.0 {
                h = h.min((eps / a).powf(1.0 / k as f64));
            }
        }
        h
    }

    fn eval(&self, buf: &[f64], var: usize, h: f64) -> f64 {
        let k1 = self.order + 1;
        (0..k1)
            .rev()
            .fold(0.0, |acc, k| acc * h + buf[var * k1 + k])
    }

    /// Steps from `z0` over `[0, t]`, calling `visit(series, start, h)` on
    /// each step before taking it (the series of the outputs complete if
    /// `full`); the final state, or `None` if the
    /// solution blows up (too many steps or non-finite values).
    fn walk<V>(&self, z0: &[f64], t: f64, full: bool, mut visit: V) -> Option<Vec<f64>>
    where
        V: FnMut(&[f64], f64, f64),
    {
        let mut buf = Vec::new();
        let mut z = z0.to_vec();
        let mut done = 0.0;
        let mut count = 0;
        while done < t {
            self.series(&z, &mut buf, full);
            let mut h = self.step_length(&z, &buf);
            if !h.is_finite() || t - done <= h * 1.000_001 {
                h = t - done;
            }
            count += 1;
            if count > self.max_steps || h.is_nan() || h <= 0.0 {
                return None;
            }
            visit(&buf, done, h);
            for (v, zv) in z.iter_mut().enumerate() {
                *zv = self.eval(&buf, v, h);
            }
            if z.iter().any(|v| !v.is_finite()) {
                return None;
            }
            done += h;
        }
        Some(z)
    }

    /// Integrates from `z0` over `[0, t]`; returns the final state and, if
    /// `steps` is given, every step with its output series. `None` if the
    /// solution blows up (steps too small or non-finite values).
    pub(crate) fn integrate(
        &self,
        z0: &[f64],
        t: f64,
        mut steps: Option<&mut Vec<TaylorStep>>,
    ) -> Option<Vec<f64>> {
        self.walk(z0, t, steps.is_some(), |buf, _, h| {
            if let Some(s) = steps.as_deref_mut() {
                s.push(TaylorStep {
                    h,
                    outputs: self
                        .outputs
                        .iter()
                        .map(|&e| (0..=self.order).map(|k| self.coef(e, k, buf)).collect())
                        .collect(),
                });
            }
        })
    }

    /// The states at `times` (sorted, non-negative) from `z0`; `None` as
    /// for [`TaylorOde::integrate`].
    pub(crate) fn sample(&self, z0: &[f64], times: &[f64]) -> Option<Vec<Vec<f64>>> {
        let mut out = Vec::with_capacity(times.len());
        let mut ti = 0;
        while ti < times.len() && times[ti] <= 0.0 {
            out.push(z0.to_vec());
            ti += 1;
        }
        let t = times.last().copied().unwrap_or(0.0);
        let z = self.walk(z0, t, false, |buf, done, h| {
            let end = done + h;
            while ti < times.len() && times[ti] <= end {
                let s = (times[ti] - done).clamp(0.0, h);
                out.push((0..self.dim).map(|v| self.eval(buf, v, s)).collect());
                ti += 1;
            }
        })?;
        while out.len() < times.len() {
            out.push(z.clone());
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_harmonic_oscillator_to_rounding() {
        // x' = y, y' = -x: a circle.
        let (x, y) = (Var::new("x"), Var::new("y"));
        let ode = TaylorOde::new(
            &[x, y],
            &[Poly::var(y), -&Poly::var(x)],
            &[&Poly::var(x) * &Poly::var(x)],
            20,
        );
        let mut steps = Vec::new();
        let z = ode.integrate(&[1.0, 0.0], 3.0, Some(&mut steps)).unwrap();
        assert!((z[0] - 3.0f64.cos()).abs() < 1e-14, "{z:?}");
        assert!((z[1] + 3.0f64.sin()).abs() < 1e-14, "{z:?}");
        // The output x^2 along the first step is cos^2(s).
        let s = steps[0].h / 2.0;
        let y2: f64 = steps[0].outputs[0]
            .iter()
            .enumerate()
            .map(|(k, c)| c * s.powi(k as i32))
            .sum();
        assert!((y2 - s.cos().powi(2)).abs() < 1e-15);
    }

    /// The classical Runge–Kutta method on the harmonic oscillator: its
    /// error falls sixteen-fold when the step is halved (order four).
    #[test]
    fn runge_kutta_is_of_order_four() {
        let (x, y) = (Var::new("x"), Var::new("y"));
        let ode = TaylorOde::new(&[x, y], &[Poly::var(y), -&Poly::var(x)], &[], 8);
        let err = |steps: usize| {
            let z = ode.runge_kutta(&[1.0, 0.0], 3.0, steps).unwrap();
            (z[0] - 3.0f64.cos()).hypot(z[1] + 3.0f64.sin())
        };
        for steps in [16, 32, 64] {
            let ratio = err(steps) / err(2 * steps);
            assert!((ratio - 16.0).abs() < 1.0, "{steps}: {ratio}");
        }
        // A blow-up is reported, not returned.
        let q = Var::new("q");
        let blow = TaylorOde::new(&[q], &[&Poly::var(q) * &Poly::var(q)], &[], 8);
        assert!(blow.runge_kutta(&[1.0], 2.0, 64).is_none());
    }

    #[test]
    fn a_blow_up_is_reported() {
        // x' = x^2 from 1 blows up at t = 1.
        let x = Var::new("x");
        let ode = TaylorOde::new(&[x], &[&Poly::var(x) * &Poly::var(x)], &[], 16);
        assert!(ode.integrate(&[1.0], 2.0, None).is_none());
        let z = ode.integrate(&[1.0], 0.5, None).unwrap();
        assert!((z[0] - 2.0).abs() < 1e-13, "{z:?}");
    }
}
