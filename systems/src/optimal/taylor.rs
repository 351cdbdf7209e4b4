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

/// A linear combination of the program: `slot[dest] = c0 + sum_q c_q
/// slot[a_q] slot[b_q]` over its `len` terms, the next ones of the
/// program's terms.
#[derive(Clone, Copy, Debug)]
struct Lin {
    dest: u32,
    len: u32,
    c0: f64,
}

/// A term `c slot[a] slot[b]` of a linear combination: a monomial (`b`
/// the program's slot of the constant 1) or a product used only there.
#[derive(Clone, Copy, Debug)]
struct Term {
    c: f64,
    a: u32,
    b: u32,
}

/// The Cauchy product `sum_(i <= k) a_i b_(k - i)` of `a`, `b` of length
/// `k + 1`.
#[inline(always)]
fn cauchy(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b.iter().rev()).map(|(x, y)| x * y).sum()
}

/// The index of a node slot in the program's compact form.
fn slot(id: usize) -> u32 {
    u32::try_from(id).expect("a program of fewer than 2^32 nodes")
}

/// The compiled program of a [`TaylorOde`]: flat arrays, evaluated in
/// two sweeps over the node slots (the variables come first, the
/// constant 1 last). Every product multiplies a monomial by a variable
/// and every monomial is a variable or a product, so the products depend
/// only on variables and earlier products, and the linear combinations
/// only on monomials and on earlier combinations (a shared factor of a
/// [`Factored`] component times a variable, a product used once and
/// inlined there): all products first, then all linear combinations in
/// the order built, respects every dependency. A product used only once, as a term of a
/// linear combination or as a component of the right-hand side, is
/// computed there as `c a b` from its factors' slots (the same arithmetic,
/// without its own slot); every other term is `c m 1`, `m` a monomial's
/// slot and `1` the constant's. The nodes the right-hand side needs
/// come first (the outputs' own nodes are swept only when the outputs are
/// read), and within each part the products are ordered by depth (a
/// product's factors are of smaller depth), so that consecutive products
/// are independent.
#[derive(Clone, Debug)]
struct Program {
    /// The node slots (variables, products, linear combinations, 1).
    len: usize,
    /// The slot of the constant 1 (the last).
    one: u32,
    /// Whether a slot is constant along the flow (its coefficients of
    /// order 1 and above are zero): a variable of zero derivative, a
    /// product of constants, the 1.
    constant: Vec<bool>,
    /// `[dest, a, b]`: `slot[dest] = slot[a] slot[b]`, in dependency order.
    muls: Vec<[u32; 3]>,
    lins: Vec<Lin>,
    /// The linear combinations' terms, in turn.
    terms: Vec<Term>,
    /// Each component of the right-hand side: `slot[a] slot[b]`.
    rhs: Vec<[u32; 2]>,
    /// The products and linear combinations of the right-hand side:
    /// `muls[..rhs_muls]`, `lins[..rhs_lins]`.
    rhs_muls: usize,
    rhs_lins: usize,
}

impl Program {
    /// The program of `nodes`, the first `rhs_nodes` of which hold every
    /// node of the right-hand side `rhs`, with the outputs `outputs`.
    fn of(nodes: &[Node], rhs_nodes: usize, rhs: &[usize], outputs: &[usize]) -> Program {
        let one = slot(nodes.len());
        // The products used once, as a term of a linear combination or as
        // a component of the right-hand side, are inlined there.
        let (mut uses, mut inlined) = (vec![0usize; nodes.len()], vec![0usize; nodes.len()]);
        for node in nodes {
            match node {
                Node::Var => {}
                Node::Mul(a, b) => {
                    uses[*a] += 1;
                    uses[*b] += 1;
                }
                Node::Lin(_, ts) => {
                    for &(_, t) in ts {
                        uses[t] += 1;
                        inlined[t] += 1;
                    }
                }
            }
        }
        for &r in rhs {
            uses[r] += 1;
            inlined[r] += 1;
        }
        for &r in outputs {
            uses[r] += 1;
        }
        // The constant slots: the variables whose derivative is zero, the
        // products and combinations of constants and the 1.
        let mut constant = vec![false; nodes.len() + 1];
        constant[nodes.len()] = true;
        for (v, &r) in rhs.iter().enumerate() {
            constant[v] = matches!(&nodes[r], Node::Lin(c0, ts) if *c0 == 0.0 && ts.is_empty());
        }
        for (id, node) in nodes.iter().enumerate() {
            match node {
                Node::Var => {}
                Node::Mul(a, b) => constant[id] = constant[*a] && constant[*b],
                Node::Lin(_, ts) => constant[id] = ts.iter().all(|&(_, t)| constant[t]),
            }
        }
        // A product's factors, a constant one second.
        let factors = |a: usize, b: usize| {
            if constant[a] && !constant[b] {
                [slot(b), slot(a)]
            } else {
                [slot(a), slot(b)]
            }
        };
        let operands = |t: usize| match nodes[t] {
            Node::Mul(a, b) if uses[t] == 1 && inlined[t] == 1 => factors(a, b),
            _ => [slot(t), one],
        };
        let term = |c: f64, t: usize| {
            let [a, b] = operands(t);
            Term { c, a, b }
        };
        let mut depth = vec![0usize; nodes.len()];
        let (mut muls, mut lins, mut terms) = (vec![], vec![], vec![]);
        for (id, node) in nodes.iter().enumerate() {
            match node {
                Node::Var => {}
                Node::Mul(a, b) => {
                    depth[id] = 1 + depth[*a].max(depth[*b]);
                    if operands(id)[1] == one {
                        let [a, b] = factors(*a, *b);
                        muls.push((id < rhs_nodes, depth[id], [slot(id), a, b]));
                    }
                }
                Node::Lin(c0, ts) => {
                    terms.extend(ts.iter().map(|&(c, t)| term(c, t)));
                    lins.push(Lin {
                        dest: slot(id),
                        len: slot(ts.len()),
                        c0: *c0,
                    });
                }
            }
        }
        // The right-hand side's products first, each part by depth (a
        // stable sort: the nodes were built in dependency order).
        muls.sort_by_key(|&(rhs, depth, _)| (!rhs, depth));
        let rhs = rhs.iter().map(|&r| operands(r)).collect();
        Program {
            len: nodes.len() + 1,
            one,
            constant,
            rhs,
            rhs_muls: muls.iter().take_while(|m| m.0).count(),
            rhs_lins: lins
                .iter()
                .take_while(|l| (l.dest as usize) < rhs_nodes)
                .count(),
            muls: muls.into_iter().map(|m| m.2).collect(),
            lins,
            terms,
        }
    }

    /// The program's two sweeps at order `k` over `buf`, each node's
    /// coefficients `stride` apart: first every product (the Cauchy
    /// product of its two factors' coefficients up to `k`, see
    /// [`Program::product`]), then every linear combination (a term's
    /// product likewise);
    /// only the right-hand side's nodes unless `full`. Order 0 with stride
    /// 1 is the program's value ([`Program::values`], the same sweep for
    /// those constants).
    #[inline(always)]
    fn sweep(&self, buf: &mut [f64], stride: usize, k: usize, full: bool) {
        let (muls, lins) = if full {
            (&self.muls[..], &self.lins[..])
        } else {
            (&self.muls[..self.rhs_muls], &self.lins[..self.rhs_lins])
        };
        let one = self.one;
        buf[one as usize * stride + k] = if k == 0 { 1.0 } else { 0.0 };
        for &[d, a, b] in muls {
            buf[d as usize * stride + k] = self.product(buf, stride, k, a, b);
        }
        let mut terms = &self.terms[..];
        for lin in lins {
            let (ts, rest) = terms.split_at(lin.len as usize);
            terms = rest;
            let mut s = if k == 0 { lin.c0 } else { 0.0 };
            for t in ts {
                s += t.c * self.product(buf, stride, k, t.a, t.b);
            }
            buf[lin.dest as usize * stride + k] = s;
        }
    }

    /// The order-`k` coefficient of `slot[a] slot[b]`: the Cauchy product,
    /// its one term `a_k b_0` if `b` is constant (the other terms are
    /// zeros, so for finite coefficients the sum is the same).
    #[inline(always)]
    fn product(&self, buf: &[f64], stride: usize, k: usize, a: u32, b: u32) -> f64 {
        let (i, j) = (a as usize * stride, b as usize * stride);
        if k > 0 && self.constant[b as usize] {
            buf[i + k] * buf[j]
        } else {
            cauchy(&buf[i..=i + k], &buf[j..=j + k])
        }
    }

    /// The products of one evaluation of the right-hand side (each a
    /// Cauchy product of a series step): its products, the products
    /// inlined in its linear combinations and in its components (a
    /// product by a constant counted as one).
    fn products(&self) -> usize {
        let lin_terms: usize = self.lins[..self.rhs_lins]
            .iter()
            .map(|l| l.len as usize)
            .sum();
        let inlined = |b: u32| b != self.one;
        self.rhs_muls
            + self.terms[..lin_terms]
                .iter()
                .filter(|t| inlined(t.b))
                .count()
            + self.rhs.iter().filter(|r| inlined(r[1])).count()
    }

    /// The values of the right-hand side's nodes at the point in
    /// `vals[..dim]` (the sweep at order 0, stride 1).
    fn values(&self, vals: &mut [f64]) {
        self.sweep(vals, 1, 0, false);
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
    /// The node of each output.
    outputs: Vec<usize>,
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

/// A component of a right-hand side as a sum of polynomial factors, each
/// multiplying one of the variables or nothing: `sum_q g_q v_q`. A factor
/// of more than one term is evaluated once, shared by every component and
/// multiplication it appears in, so that a linear system `W' = A(z) W`
/// (the variational equations) costs one product per entry of `A` and
/// column of `W` rather than one per term of `A`'s entries.
pub(crate) type Factored = Vec<(Poly, Option<Var>)>;

struct Builder {
    dim: usize,
    index: HashMap<Var, usize>,
    nodes: Vec<Node>,
    monomials: HashMap<Vec<u32>, usize>,
    /// The node of each factor of more than one term, up to sign (the
    /// factor whose first term, in sorted order, has a positive
    /// coefficient).
    factors: HashMap<Poly, usize>,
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

    /// The exponents of a monomial of the ODE's variables, times `z_v`
    /// if `v` is given.
    fn exponents(&self, m: &lie_core::Monomial, v: Option<usize>) -> Vec<u32> {
        let mut e = vec![0u32; self.dim];
        for &(w, a) in m.pairs() {
            let i = *self
                .index
                .get(&w)
                .expect("the polynomials are in the ODE's variables");
            e[i] += a;
        }
        if let Some(v) = v {
            e[v] += 1;
        }
        e
    }

    /// The node of `sum_q g_q v_q`: a monomial if it is one, else a
    /// linear combination (a constant, zero included, is one without
    /// terms) of monomials and of products of a shared factor by its
    /// variable.
    fn component(&mut self, parts: &[(Poly, Option<Var>)]) -> usize {
        let mut c0 = 0.0;
        let mut terms = Vec::new();
        for (g, v) in parts {
            let v = v.map(|w| {
                *self
                    .index
                    .get(&w)
                    .expect("the factors multiply the ODE's variables")
            });
            if let (Some(v), true) = (v, g.n_terms() > 1) {
                // `-g` is the node of `g` negated (exactly, in floating
                // point): one node for both signs.
                let negative = g.sorted_terms().first().is_some_and(|t| t.1.to_f64() < 0.0);
                let unit = if negative {
                    g.scale(&lie_core::Rational::from_integer(-1))
                } else {
                    g.clone()
                };
                let id = match self.factors.get(&unit) {
                    Some(&id) => id,
                    None => {
                        let id = self.component(&[(unit.clone(), None)]);
                        self.factors.insert(unit, id);
                        id
                    }
                };
                // A product of a factor is used once, so inlined in its
                // combination, evaluated after the factor's node (the
                // program's products come before its combinations).
                self.nodes.push(Node::Mul(id, v));
                terms.push((if negative { -1.0 } else { 1.0 }, self.nodes.len() - 1));
                continue;
            }
            for (m, c) in g.sorted_terms() {
                let e = self.exponents(m, v);
                match self.monomial(&e) {
                    None => c0 += c.to_f64(),
                    Some(id) => terms.push((c.to_f64(), id)),
                }
            }
        }
        if c0 == 0.0 && terms.len() == 1 && terms[0].0 == 1.0 {
            return terms[0].1;
        }
        self.nodes.push(Node::Lin(c0, terms));
        self.nodes.len() - 1
    }
}

impl TaylorOde {
    /// Compiles `z' = rhs(z)`, `y = outputs(z)` over `vars` for series of
    /// degree `order`, at least 2 (the step length reads the last two
    /// orders; a smaller one is raised to 2).
    pub(crate) fn new(vars: &[Var], rhs: &[Poly], outputs: &[Poly], order: usize) -> TaylorOde {
        let rhs: Vec<Factored> = rhs.iter().map(|p| vec![(p.clone(), None)]).collect();
        TaylorOde::factored(vars, &rhs, outputs, order)
    }

    /// [`TaylorOde::new`] with the right-hand side's components given as
    /// sums of factors times variables ([`Factored`]).
    pub(crate) fn factored(
        vars: &[Var],
        rhs: &[Factored],
        outputs: &[Poly],
        order: usize,
    ) -> TaylorOde {
        let order = order.max(2);
        let dim = vars.len();
        let mut b = Builder {
            dim,
            index: vars.iter().enumerate().map(|(i, &v)| (v, i)).collect(),
            nodes: vec![Node::Var; dim],
            monomials: HashMap::new(),
            factors: HashMap::new(),
        };
        let rhs: Vec<usize> = rhs.iter().map(|c| b.component(c)).collect();
        let rhs_nodes = b.nodes.len();
        let outputs: Vec<usize> = outputs
            .iter()
            .map(|p| b.component(&[(p.clone(), None)]))
            .collect();
        TaylorOde {
            dim,
            controlled: dim,
            tolerance: 1e-16,
            max_steps: MAX_STEPS,
            order,
            program: Program::of(&b.nodes, rhs_nodes, &rhs, &outputs),
            outputs,
        }
    }

    /// The products of one evaluation of the right-hand side
    /// ([`Program::products`]): the cost of the ODE's Runge–Kutta stage,
    /// and (each a Cauchy product) of its series.
    pub(crate) fn products(&self) -> usize {
        self.program.products()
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

    /// `F(z)` into `out` for the point `z` in the variables' slots
    /// `vals[..dim]` (the program at order 0; `vals` holds the nodes'
    /// values).
    fn derivative(&self, vals: &mut [f64], out: &mut [f64]) {
        self.program.values(vals);
        for (o, &[a, b]) in out.iter_mut().zip(&self.program.rhs) {
            *o = vals[a as usize] * vals[b as usize];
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
        let (k1, rest) = k.split_at_mut(d);
        let (k2, rest) = rest.split_at_mut(d);
        let (k3, k4) = rest.split_at_mut(d);
        let mut z = z0.to_vec();
        let h = t / steps as f64;
        // Each stage's point `z + c k` is written into the variables' slots.
        let stage = |vals: &mut [f64], z: &[f64], c: f64, k: &[f64]| {
            for ((x, &zv), &kv) in vals.iter_mut().zip(z).zip(k) {
                *x = zv + c * kv;
            }
        };
        for _ in 0..steps {
            vals[..d].copy_from_slice(&z);
            self.derivative(&mut vals, k1);
            stage(&mut vals, &z, 0.5 * h, k1);
            self.derivative(&mut vals, k2);
            stage(&mut vals, &z, 0.5 * h, k2);
            self.derivative(&mut vals, k3);
            stage(&mut vals, &z, h, k3);
            self.derivative(&mut vals, k4);
            let c = h / 6.0;
            for (v, zv) in z.iter_mut().enumerate() {
                *zv += c * (k1[v] + 2.0 * (k2[v] + k3[v]) + k4[v]);
            }
        }
        z.iter().all(|v| v.is_finite()).then_some(z)
    }

    /// The Taylor coefficients of every node at `z0` into `buf`: those of
    /// the variables to the order, those of the right-hand side's other
    /// nodes below it, and those of every node to the order only if
    /// `full` (the outputs need it; the step and the state do not). Every
    /// entry read here is written first, so `buf` is reused as it is;
    /// without `full` the nodes' last-order entries and the outputs' own
    /// nodes are stale and must not be read (callers that read the
    /// outputs pass `full`).
    fn series(&self, z0: &[f64], buf: &mut Vec<f64>, full: bool) {
        let k1 = self.order + 1;
        buf.resize(self.program.len * k1, 0.0);
        for (v, &z) in z0.iter().enumerate() {
            buf[v * k1] = z;
        }
        let last = if full { self.order } else { self.order - 1 };
        for k in 0..=last {
            self.program.sweep(buf, k1, k, full);
            if k < self.order {
                let n = (k + 1) as f64;
                for (v, &[a, b]) in self.program.rhs.iter().enumerate() {
                    let f = self.program.product(buf, k1, k, a, b);
                    buf[v * k1 + k + 1] = f / n;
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
        buf[var * k1..(var + 1) * k1]
            .iter()
            .rev()
            .fold(0.0, |acc, &c| acc * h + c)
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
                        .map(|&n| buf[n * (self.order + 1)..(n + 1) * (self.order + 1)].to_vec())
                        .collect(),
                });
            }
        })
    }

    /// The variables `vars` of the states at `times` (sorted,
    /// non-negative) from `z0` (only those are evaluated from the steps'
    /// series); `None` as for [`TaylorOde::integrate`].
    pub(crate) fn sample(
        &self,
        z0: &[f64],
        times: &[f64],
        vars: std::ops::Range<usize>,
    ) -> Option<Vec<Vec<f64>>> {
        let mut out = Vec::with_capacity(times.len());
        let mut ti = 0;
        while ti < times.len() && times[ti] <= 0.0 {
            out.push(z0[vars.clone()].to_vec());
            ti += 1;
        }
        let t = times.last().copied().unwrap_or(0.0);
        let z = self.walk(z0, t, false, |buf, done, h| {
            let end = done + h;
            while ti < times.len() && times[ti] <= end {
                let s = (times[ti] - done).clamp(0.0, h);
                out.push(vars.clone().map(|v| self.eval(buf, v, s)).collect());
                ti += 1;
            }
        })?;
        while out.len() < times.len() {
            out.push(z[vars.clone()].to_vec());
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lie_core::{Monomial, Rational};
    use proptest::prelude::*;

    /// A polynomial in `vars` from `(coefficient, exponents)` terms.
    fn poly_of(vars: &[Var], terms: &[(i64, Vec<u32>)]) -> Poly {
        let mut p = Poly::zero();
        for (c, e) in terms {
            let m = Monomial::from_pairs(vars.iter().copied().zip(e.iter().copied()));
            p.add_term(m, Rational::from_integer(*c));
        }
        p
    }

    fn polys() -> impl Strategy<Value = Vec<Vec<(i64, Vec<u32>)>>> {
        let term = (-3i64..=3, prop::collection::vec(0u32..=2, 3));
        prop::collection::vec(prop::collection::vec(term, 0..5), 5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// On a random polynomial ODE in three variables with two
        /// outputs (products shared, used once in a combination, or a
        /// component itself): the order-0 evaluator is `F(z)` and the
        /// series' order-0 sweep (the same value, bit for bit: the
        /// variables' first coefficients), and the second coefficients
        /// are `DF F / 2` (the outputs' first `DG F`).
        #[test]
        fn the_program_evaluates_the_polynomials(
            ps in polys(),
            z in prop::collection::vec(-1.0..1.0f64, 3),
        ) {
            let vars = [Var::new("x"), Var::new("y"), Var::new("z")];
            let ps: Vec<Poly> = ps.iter().map(|t| poly_of(&vars, t)).collect();
            let (rhs, outputs) = ps.split_at(3);
            let ode = TaylorOde::new(&vars, rhs, outputs, 4);
            let value = |p: &Poly| p.eval_f64(&vars, &z).unwrap();
            let mut vals = vec![0.0; ode.program.len];
            vals[..3].copy_from_slice(&z);
            let mut f = [0.0; 3];
            ode.derivative(&mut vals, &mut f);
            let mut buf = Vec::new();
            ode.series(&z, &mut buf, true);
            let k1 = ode.order + 1;
            for v in 0..3 {
                prop_assert!((f[v] - value(&rhs[v])).abs() <= 1e-12, "{v}: {f:?}");
                prop_assert_eq!(buf[v * k1 + 1], f[v]);
                let dff: Poly = (0..3)
                    .map(|l| &rhs[v].derivative(vars[l]) * &rhs[l])
                    .sum();
                prop_assert!((buf[v * k1 + 2] - value(&dff) / 2.0).abs() <= 1e-10);
            }
            for (j, g) in outputs.iter().enumerate() {
                let n = ode.outputs[j];
                let dg: Poly = (0..3).map(|l| &g.derivative(vars[l]) * &rhs[l]).sum();
                prop_assert!((buf[n * k1] - value(g)).abs() <= 1e-12);
                prop_assert!((buf[n * k1 + 1] - value(&dg)).abs() <= 1e-10);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A right-hand side given as factors times variables
        /// ([`TaylorOde::factored`]: factors of several terms shared, one
        /// of them repeated across components) has the series of the
        /// same right-hand side expanded into monomials
        /// ([`TaylorOde::new`]), to rounding, at every order.
        #[test]
        fn factored_components_have_the_expanded_series(
            ps in polys(),
            picks in prop::collection::vec((0usize..5, prop::option::of(0usize..3)), 3..7),
            z in prop::collection::vec(-1.0..1.0f64, 3),
        ) {
            let vars = [Var::new("x"), Var::new("y"), Var::new("z")];
            let ps: Vec<Poly> = ps.iter().map(|t| poly_of(&vars, t)).collect();
            // Component `c` takes the picks `c, c + 3, ...`; the picks
            // reuse the five factors, so factors repeat.
            let parts: Vec<(Poly, Option<Var>)> = picks
                .iter()
                .map(|&(g, v)| (ps[g].clone(), v.map(|v| vars[v])))
                .collect();
            let factored: Vec<Factored> = (0..3)
                .map(|c| parts.iter().skip(c).step_by(3).cloned().collect())
                .collect();
            let expanded: Vec<Poly> = factored
                .iter()
                .map(|c| {
                    c.iter()
                        .map(|(g, v)| match v {
                            Some(v) => g * &Poly::var(*v),
                            None => g.clone(),
                        })
                        .sum()
                })
                .collect();
            let a = TaylorOde::factored(&vars, &factored, &[], 6);
            let b = TaylorOde::new(&vars, &expanded, &[], 6);
            let (mut sa, mut sb) = (Vec::new(), Vec::new());
            a.series(&z, &mut sa, false);
            b.series(&z, &mut sb, false);
            let k1 = 7;
            for v in 0..3 {
                for k in 0..k1 {
                    let (x, y) = (sa[v * k1 + k], sb[v * k1 + k]);
                    let scale = 1.0 + y.abs();
                    prop_assert!((x - y).abs() <= 1e-12 * scale, "{v} {k}: {x} vs {y}");
                }
            }
        }
    }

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

    /// `x' = 1, y' = x y, c' = 0, w' = c w` from `(0, 1, 2, 1)`: `y =
    /// exp(t^2 / 2)` (`x` moves at a constant speed), `w = exp(2 t)` (`c`
    /// is constant: its products take the one-term form).
    #[test]
    fn constant_and_moving_factors() {
        let [x, y, c, w] = ["x", "y", "c", "w"].map(Var::new);
        let v = Poly::var;
        let ode = TaylorOde::new(
            &[x, y, c, w],
            &[Poly::one(), &v(x) * &v(y), Poly::zero(), &v(c) * &v(w)],
            &[],
            16,
        );
        let z = ode.integrate(&[0.0, 1.0, 2.0, 1.0], 1.0, None).unwrap();
        assert!((z[1] - 0.5f64.exp()).abs() < 1e-14, "{z:?}");
        assert!((z[3] - 2.0f64.exp()).abs() < 1e-13, "{z:?}");
        assert_eq!((z[0], z[2]), (1.0, 2.0));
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
