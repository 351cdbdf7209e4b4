//! Taylor-series integration of polynomial ODEs `z' = F(z)`.
//!
//! The right-hand side is compiled once into a straight-line program of
//! sums and products (monomials shared), so that the Taylor coefficients of
//! the solution follow by the recursion `z_(k+1) = F(z)_k / (k + 1)`, where
//! `F(z)_k`, the `k`-th coefficient of `F` along the series, only needs
//! `z_0..z_k` (Cauchy products). Steps are chosen so that the last two
//! retained terms are below rounding (Jorba–Zou), so the flow is integrated
//! to about `1e-16` relative.
//!
//! A linear system riding on the flow, `W' = A(z) W` with `W` of `L`
//! columns (the variational equations `W = dz/dp0`), is compiled once for
//! one column `w' = A(z) w` and run on `L` lanes
//! ([`TaylorOde::linear_lanes`]): each instruction of the column's program
//! is read once for every column, and the arithmetic of up to eight lanes
//! at a time is on arrays held in registers, while the flow's own nodes
//! (the entries of `A(z)` among them) are computed once. The values are
//! those of the system spelled out variable by variable, sum for sum.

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
/// program's terms (of a lane combination: lane by lane, `a_q` a scalar
/// slot and `b_q` a lane slot, and `c0 = 0`).
#[derive(Clone, Copy, Debug)]
struct Lin {
    dest: u32,
    len: u32,
    c0: f64,
}

/// A term `c slot[a] slot[b]` of a linear combination: a monomial (`b`
/// the program's slot of the constant 1, or `a` in a lane combination)
/// or a product used only there.
#[derive(Clone, Copy, Debug)]
struct Term {
    c: f64,
    a: u32,
    b: u32,
}

/// The most lanes of a [`Program`] evaluated at a time (each count up to
/// it is compiled on its own, its lanes in registers).
const MAX_CHUNK: usize = 8;

/// `$body` with the const `$w` the chunk `$chunk` (`1..=`[`MAX_CHUNK`]);
/// nothing for 0 (no lanes).
macro_rules! lanes {
    ($chunk:expr, $w:ident => $body:expr) => {
        lanes!(@arms $chunk, $w, $body, [1, 2, 3, 4, 5, 6, 7, 8])
    };
    (@arms $chunk:expr, $w:ident, $body:expr, [$($n:literal),*]) => {
        match $chunk {
            0 => {}
            $($n => {
                const $w: usize = $n;
                $body
            })*
            _ => unreachable!("a chunk of at most MAX_CHUNK lanes"),
        }
    };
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
///
/// **Lanes.** The variables of a [`TaylorOde::linear_lanes`] ODE after
/// its scalar ones are *lane* variables: each holds `lanes` values, and
/// the right-hand side is linear in them (`w' = A(z) w`, as the columns of
/// the variational equations). A node that depends on a lane variable is
/// a lane node, linear in the lanes: its instructions are read once and
/// run on every lane, each a scalar node's value times a lane node's (the
/// scalar nodes, the flow's own, are computed once). Slots are numbered
/// in *units*: a scalar slot takes one, a lane slot `lanes`; at series
/// order `k1 - 1` a slot at unit `u` holds coefficient `k` at `u k1 + k`
/// (scalar) or, lane `l`, at `u k1 + k lanes + l`. At order 0 the units
/// of the variables are the state's indices. The sweep runs the scalar
/// products and combinations, then the lane ones: a lane node depends on
/// scalar nodes and earlier lane nodes only.
#[derive(Clone, Debug)]
struct Program {
    /// The units of the node slots (variables, products, linear
    /// combinations, 1).
    units: usize,
    /// The values of a lane slot.
    lanes: usize,
    /// The lanes evaluated at a time: the largest divisor of `lanes` up
    /// to [`MAX_CHUNK`] (0 without lanes).
    chunk: usize,
    /// The unit of the constant 1 (the last).
    one: u32,
    /// Whether the slot at a unit is constant along the flow (its
    /// coefficients of order 1 and above are zero): a variable of zero
    /// derivative, a product of constants, the 1.
    constant: Vec<bool>,
    /// `[dest, a, b]`: `slot[dest] = slot[a] slot[b]`, in dependency
    /// order: the scalar products.
    muls: Vec<[u32; 3]>,
    /// The lane products likewise (`a` scalar, `b` lane).
    lane_muls: Vec<[u32; 3]>,
    /// The scalar linear combinations.
    lins: Vec<Lin>,
    /// The lane linear combinations.
    lane_lins: Vec<Lin>,
    /// The scalar combinations' terms, in turn.
    terms: Vec<Term>,
    /// The lane combinations' terms, in turn.
    lane_terms: Vec<Term>,
    /// The slot of each output (a scalar node).
    outputs: Vec<u32>,
    /// Each scalar variable's component of the right-hand side: `slot[a]
    /// slot[b]`.
    rhs: Vec<[u32; 2]>,
    /// Each lane variable's: `slot[a] slot[b]`, `a` scalar and `b` lane,
    /// or `None` for zero (the variable is constant).
    lane_rhs: Vec<Option<[u32; 2]>>,
    /// The products and linear combinations of the right-hand side:
    /// `muls[..rhs_muls]`, and so on.
    rhs_muls: usize,
    rhs_lane_muls: usize,
    rhs_lins: usize,
    rhs_lane_lins: usize,
}

/// The instructions of one kind of [`Program`] before they are split by
/// what the right-hand side needs: `(rhs, depth, [dest, a, b])` products,
/// `(rhs, lin)` combinations and their terms.
#[derive(Default)]
struct Part {
    muls: Vec<(bool, usize, [u32; 3])>,
    lins: Vec<(bool, Lin)>,
    terms: Vec<Term>,
}

impl Part {
    /// The products (the right-hand side's first, each part by depth: a
    /// stable sort, the nodes were built in dependency order), the
    /// combinations and terms, and how many of each the right-hand side
    /// needs.
    fn finish(mut self) -> (Vec<[u32; 3]>, usize, Vec<Lin>, usize, Vec<Term>) {
        self.muls.sort_by_key(|&(rhs, depth, _)| (!rhs, depth));
        let rhs_muls = self.muls.iter().take_while(|m| m.0).count();
        let rhs_lins = self.lins.iter().take_while(|l| l.0).count();
        (
            self.muls.into_iter().map(|m| m.2).collect(),
            rhs_muls,
            self.lins.into_iter().map(|l| l.1).collect(),
            rhs_lins,
            self.terms,
        )
    }
}

impl Program {
    /// The program of `nodes`, the first `rhs_nodes` of which hold every
    /// node of the right-hand side `rhs`, with the outputs `outputs`; the
    /// variable nodes from `scalars` on are lane variables of `lanes`
    /// values (see [`Program`]).
    fn of(
        nodes: &[Node],
        rhs_nodes: usize,
        rhs: &[usize],
        outputs: &[usize],
        (scalars, lanes): (usize, usize),
    ) -> Program {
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
        // The lane nodes and the units of every slot (the 1 last).
        let mut lane = vec![false; nodes.len() + 1];
        for (id, node) in nodes.iter().enumerate() {
            lane[id] = match node {
                Node::Var => id >= scalars,
                Node::Mul(a, b) => {
                    assert!(
                        !(lane[*a] && lane[*b]),
                        "a product of two lane nodes: the right-hand side is linear in the lanes"
                    );
                    lane[*a] || lane[*b]
                }
                Node::Lin(c0, ts) => {
                    let any = ts.iter().any(|&(_, t)| lane[t]);
                    assert!(
                        !any || (*c0 == 0.0 && ts.iter().all(|&(_, t)| lane[t])),
                        "a combination of lane and scalar nodes: the right-hand side is linear in the lanes"
                    );
                    any
                }
            };
        }
        let mut unit = Vec::with_capacity(nodes.len() + 1);
        let mut units = 0usize;
        for &l in &lane {
            unit.push(slot(units));
            units += if l { lanes } else { 1 };
        }
        let one = unit[nodes.len()];
        // The constant slots: the variables whose derivative is zero, the
        // products and combinations of constants and the 1.
        let zero = |r: usize| matches!(&nodes[r], Node::Lin(c0, ts) if *c0 == 0.0 && ts.is_empty());
        let mut constant = vec![false; nodes.len() + 1];
        constant[nodes.len()] = true;
        for (v, &r) in rhs.iter().enumerate() {
            constant[v] = zero(r);
        }
        for (id, node) in nodes.iter().enumerate() {
            match node {
                Node::Var => {}
                Node::Mul(a, b) => constant[id] = constant[*a] && constant[*b],
                Node::Lin(_, ts) => constant[id] = ts.iter().all(|&(_, t)| constant[t]),
            }
        }
        // A product's factors as units: a lane one second, else a
        // constant one second.
        let factors = |a: usize, b: usize| {
            if lane[a] || (constant[a] && !constant[b] && !lane[b]) {
                [unit[b], unit[a]]
            } else {
                [unit[a], unit[b]]
            }
        };
        let operands = |t: usize| match nodes[t] {
            Node::Mul(a, b) if uses[t] == 1 && inlined[t] == 1 => factors(a, b),
            _ if lane[t] => [one, unit[t]],
            _ => [unit[t], one],
        };
        let inline =
            |t: usize| matches!(nodes[t], Node::Mul(..) if uses[t] == 1 && inlined[t] == 1);
        let mut depth = vec![0usize; nodes.len()];
        let (mut scalar, mut laned) = (Part::default(), Part::default());
        for (id, node) in nodes.iter().enumerate() {
            let part = if lane[id] { &mut laned } else { &mut scalar };
            match node {
                Node::Var => {}
                Node::Mul(a, b) => {
                    depth[id] = 1 + depth[*a].max(depth[*b]);
                    if !inline(id) {
                        let [a, b] = factors(*a, *b);
                        part.muls
                            .push((id < rhs_nodes, depth[id], [unit[id], a, b]));
                    }
                }
                Node::Lin(c0, ts) => {
                    part.terms.extend(ts.iter().map(|&(c, t)| {
                        let [a, b] = operands(t);
                        Term { c, a, b }
                    }));
                    let lin = Lin {
                        dest: unit[id],
                        len: slot(ts.len()),
                        c0: *c0,
                    };
                    part.lins.push((id < rhs_nodes, lin));
                }
            }
        }
        let (muls, rhs_muls, lins, rhs_lins, terms) = scalar.finish();
        let (lane_muls, rhs_lane_muls, lane_lins, rhs_lane_lins, lane_terms) = laned.finish();
        let mut constant_units = vec![false; units];
        for (id, &c) in constant.iter().enumerate() {
            constant_units[unit[id] as usize] = c;
        }
        let (scalar_rhs, lane_rhs) = rhs.split_at(scalars);
        assert!(
            scalar_rhs.iter().all(|&r| !lane[r]),
            "a scalar variable's derivative depends on the lanes"
        );
        let lane_rhs = lane_rhs
            .iter()
            .map(|&r| {
                assert!(
                    lane[r] || zero(r),
                    "a lane variable's derivative is linear in the lanes"
                );
                lane[r].then(|| operands(r))
            })
            .collect();
        assert!(
            outputs.iter().all(|&r| !lane[r]),
            "an output depends on the lanes"
        );
        Program {
            units,
            lanes,
            chunk: (1..=MAX_CHUNK.min(lanes))
                .rev()
                .find(|w| lanes % w == 0)
                .unwrap_or(0),
            one,
            constant: constant_units,
            outputs: outputs.iter().map(|&r| unit[r]).collect(),
            rhs: scalar_rhs.iter().map(|&r| operands(r)).collect(),
            lane_rhs,
            rhs_muls,
            rhs_lane_muls,
            rhs_lins,
            rhs_lane_lins,
            muls,
            lane_muls,
            lins,
            lane_lins,
            terms,
            lane_terms,
        }
    }

    /// The length of a buffer of the program's coefficients up to order
    /// `k1 - 1`.
    fn buffer_len(&self, k1: usize) -> usize {
        self.units * k1
    }

    /// The program's two sweeps at order `k` over `buf` (see [`Program`]
    /// for its layout, `k1` coefficients per slot): first every product
    /// (the Cauchy product of its two factors' coefficients up to `k`,
    /// see [`Program::product`]), then every linear combination (a
    /// term's product likewise); the scalar slots, then the lane slots
    /// ([`Program::lane_sweep`]); only the right-hand side's nodes unless
    /// `full`. Order 0 with `k1 = 1` is the program's value
    /// ([`Program::values`], the same sweep for those constants).
    #[inline(always)]
    fn sweep(&self, buf: &mut [f64], k1: usize, k: usize, full: bool) {
        let pick = |all: usize, rhs: usize| if full { all } else { rhs };
        buf[self.one as usize * k1 + k] = if k == 0 { 1.0 } else { 0.0 };
        for &[d, a, b] in &self.muls[..pick(self.muls.len(), self.rhs_muls)] {
            buf[d as usize * k1 + k] = self.product(buf, k1, k, a, b);
        }
        let mut terms = &self.terms[..];
        for lin in &self.lins[..pick(self.lins.len(), self.rhs_lins)] {
            let (ts, rest) = terms.split_at(lin.len as usize);
            terms = rest;
            let mut s = if k == 0 { lin.c0 } else { 0.0 };
            for t in ts {
                s += t.c * self.product(buf, k1, k, t.a, t.b);
            }
            buf[lin.dest as usize * k1 + k] = s;
        }
        lanes!(self.chunk, W => self.lane_sweep::<W>(buf, k1, k, full));
    }

    /// The lane part of [`Program::sweep`], `W` lanes at a time (`W`
    /// divides the lanes; the arithmetic of a chunk is on arrays, in
    /// registers).
    #[inline(always)]
    fn lane_sweep<const W: usize>(&self, buf: &mut [f64], k1: usize, k: usize, full: bool) {
        let lanes = self.lanes;
        let pick = |all: usize, rhs: usize| if full { all } else { rhs };
        let muls = &self.lane_muls[..pick(self.lane_muls.len(), self.rhs_lane_muls)];
        let lins = &self.lane_lins[..pick(self.lane_lins.len(), self.rhs_lane_lins)];
        for off in (0..lanes).step_by(W) {
            let at = |d: u32| d as usize * k1 + k * lanes + off;
            for &[d, a, b] in muls {
                let p = self.lane_product::<W>(buf, k1, k, a, b, off);
                buf[at(d)..at(d) + W].copy_from_slice(&p);
            }
            let mut terms = &self.lane_terms[..];
            for lin in lins {
                let (ts, rest) = terms.split_at(lin.len as usize);
                terms = rest;
                let mut acc = [0.0; W];
                for t in ts {
                    let p = self.lane_product::<W>(buf, k1, k, t.a, t.b, off);
                    for (s, p) in acc.iter_mut().zip(p) {
                        *s += t.c * p;
                    }
                }
                buf[at(lin.dest)..at(lin.dest) + W].copy_from_slice(&acc);
            }
        }
    }

    /// The order-`k` coefficient of `slot[a] slot[b]` (scalar slots, `k1`
    /// coefficients each): the Cauchy product, its one term `a_k b_0` if
    /// `b` is constant (the other terms are zeros, so for finite
    /// coefficients the sum is the same).
    #[inline(always)]
    fn product(&self, buf: &[f64], k1: usize, k: usize, a: u32, b: u32) -> f64 {
        let (i, j) = (a as usize * k1, b as usize * k1);
        if k > 0 && self.constant[b as usize] {
            buf[i + k] * buf[j]
        } else {
            cauchy(&buf[i..=i + k], &buf[j..=j + k])
        }
    }

    /// [`Program::product`] of the scalar slot `a` and the lanes from
    /// `off` to `off + W` of the lane slot `b` (the same sums: `a_0 b_k`,
    /// then `a_i b_(k - i)` added in turn; one term if either is
    /// constant).
    #[inline(always)]
    fn lane_product<const W: usize>(
        &self,
        buf: &[f64],
        k1: usize,
        k: usize,
        a: u32,
        b: u32,
        off: usize,
    ) -> [f64; W] {
        let lanes = self.lanes;
        let (i, j) = (a as usize * k1, b as usize * k1 + off);
        let lane = |m: usize| -> [f64; W] {
            let at = j + m * lanes;
            buf[at..at + W].try_into().expect("W lanes")
        };
        let (ca, cb) = (self.constant[a as usize], self.constant[b as usize]);
        let (first, m0) = if k > 0 && cb {
            (buf[i + k], 0)
        } else {
            (buf[i], k)
        };
        let mut out = lane(m0).map(|w| first * w);
        if k > 0 && !ca && !cb {
            for m in 1..=k {
                let am = buf[i + m];
                for (o, w) in out.iter_mut().zip(lane(k - m)) {
                    *o += am * w;
                }
            }
        }
        out
    }

    /// The lane variables' derivatives at order `k`: `write(at, value)`
    /// for each chunk of `W` lanes, `at` the chunk's index among the lane
    /// variables' values (variable `q`, lanes `off..off + W`: `q lanes +
    /// off`).
    #[inline(always)]
    fn lane_derivatives<const W: usize>(
        &self,
        buf: &[f64],
        k1: usize,
        k: usize,
        mut write: impl FnMut(usize, [f64; W]),
    ) {
        let lanes = self.lanes;
        for (q, r) in self.lane_rhs.iter().enumerate() {
            for off in (0..lanes).step_by(W) {
                let value = match *r {
                    Some([a, b]) => self.lane_product::<W>(buf, k1, k, a, b, off),
                    None => [0.0; W],
                };
                write(q * lanes + off, value);
            }
        }
    }

    /// The products of one evaluation of the right-hand side (each a
    /// Cauchy product of a series step): its products, the products
    /// inlined in its linear combinations and in its components (a
    /// product by a constant counted as one, a lane product as one per
    /// lane).
    fn products(&self) -> usize {
        let count = |lins: &[Lin], terms: &[Term], inlined: &dyn Fn(&Term) -> bool| {
            let len: usize = lins.iter().map(|l| l.len as usize).sum();
            terms[..len].iter().filter(|t| inlined(t)).count()
        };
        let one = self.one;
        let scalar = self.rhs_muls
            + count(&self.lins[..self.rhs_lins], &self.terms, &|t| t.b != one)
            + self.rhs.iter().filter(|r| r[1] != one).count();
        let lane = self.rhs_lane_muls
            + count(
                &self.lane_lins[..self.rhs_lane_lins],
                &self.lane_terms,
                &|t| t.a != one,
            )
            + self
                .lane_rhs
                .iter()
                .flatten()
                .filter(|r| r[0] != one)
                .count();
        scalar + self.lanes * lane
    }

    /// The values of the right-hand side's nodes at the point in
    /// `vals[..dim]` (the sweep at order 0, `k1 = 1`).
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
        TaylorOde::compile((vars, rhs), (&[], &[], 0), outputs, order)
    }

    /// The ODE `z' = rhs(z)` over `vars` with `lanes` copies of the lane
    /// variables `w`, `w' = lane_rhs(z, w)`, linear in `w` (each a column
    /// of a linear system `W' = A(z) W`; [`Program`]'s lanes), for series
    /// of degree `order`. The state is `z`, then each lane variable's
    /// values in turn (`W` row-major). The right-hand side of a lane
    /// variable must be linear in `w` (a zero one is allowed); otherwise
    /// this panics, which only a bug in the caller can cause.
    pub(crate) fn linear_lanes(
        (vars, rhs): (&[Var], &[Factored]),
        (lane_vars, lane_rhs): (&[Var], &[Factored]),
        lanes: usize,
        order: usize,
    ) -> TaylorOde {
        assert!(lanes > 0, "at least one lane");
        TaylorOde::compile((vars, rhs), (lane_vars, lane_rhs, lanes), &[], order)
    }

    /// The program of [`TaylorOde::factored`] (no lanes: `lanes` 0) and
    /// of [`TaylorOde::linear_lanes`].
    fn compile(
        (vars, rhs): (&[Var], &[Factored]),
        (lane_vars, lane_rhs, lanes): (&[Var], &[Factored], usize),
        outputs: &[Poly],
        order: usize,
    ) -> TaylorOde {
        let order = order.max(2);
        let nodes = vars.len() + lane_vars.len();
        let mut b = Builder {
            dim: nodes,
            index: vars
                .iter()
                .chain(lane_vars)
                .enumerate()
                .map(|(i, &v)| (v, i))
                .collect(),
            nodes: vec![Node::Var; nodes],
            monomials: HashMap::new(),
            factors: HashMap::new(),
        };
        let rhs: Vec<usize> = rhs.iter().chain(lane_rhs).map(|c| b.component(c)).collect();
        let rhs_nodes = b.nodes.len();
        let outputs: Vec<usize> = outputs
            .iter()
            .map(|p| b.component(&[(p.clone(), None)]))
            .collect();
        let dim = vars.len() + lane_vars.len() * lanes;
        TaylorOde {
            dim,
            controlled: dim,
            tolerance: 1e-16,
            max_steps: MAX_STEPS,
            order,
            program: Program::of(&b.nodes, rhs_nodes, &rhs, &outputs, (vars.len(), lanes)),
        }
    }

    /// The products of one evaluation of the right-hand side
    /// ([`Program::products`]): the cost of the ODE's Runge–Kutta stage,
    /// and (each a Cauchy product) of its series.
    pub(crate) fn products(&self) -> usize {
        self.program.products()
    }

    /// The same ODE with the step control on the first `m` variables only
    /// (scalar ones: the lanes ride along).
    pub(crate) fn controlled_by(mut self, m: usize) -> TaylorOde {
        self.controlled = m.min(self.program.rhs.len());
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
        let p = &self.program;
        p.values(vals);
        let (scalar, laned) = out.split_at_mut(p.rhs.len());
        for (o, &[a, b]) in scalar.iter_mut().zip(&p.rhs) {
            *o = vals[a as usize] * vals[b as usize];
        }
        lanes!(p.chunk, W => p.lane_derivatives::<W>(vals, 1, 0, |at, v| {
            laned[at..at + W].copy_from_slice(&v);
        }));
    }

    /// Integrates from `z0` over `[0, t]` by `steps` steps of the classical
    /// fourth-order Runge–Kutta method (no step control: a smooth map of
    /// `z0` for the shooting's intermediate stages); `None` on non-finite
    /// values.
    pub(crate) fn runge_kutta(&self, z0: &[f64], t: f64, steps: usize) -> Option<Vec<f64>> {
        let d = self.dim;
        let mut vals = vec![0.0; self.program.buffer_len(1)];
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

    /// Where the series of the state's variable `i` sits in a series
    /// buffer: its coefficient `k` is at `base + k step` (see [`Program`]).
    #[inline(always)]
    fn place(&self, i: usize) -> (usize, usize) {
        let k1 = self.order + 1;
        let scalars = self.program.rhs.len();
        if i < scalars {
            (i * k1, 1)
        } else {
            let lanes = self.program.lanes;
            let (q, l) = ((i - scalars) / lanes, (i - scalars) % lanes);
            ((scalars + q * lanes) * k1 + l, lanes)
        }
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
        let p = &self.program;
        let k1 = self.order + 1;
        buf.resize(p.buffer_len(k1) + p.lane_rhs.len() * p.lanes, 0.0);
        for (i, &z) in z0.iter().enumerate() {
            buf[self.place(i).0] = z;
        }
        let last = if full { self.order } else { self.order - 1 };
        let scalars = p.rhs.len();
        let lanes = p.lanes;
        for k in 0..=last {
            p.sweep(buf, k1, k, full);
            if k < self.order {
                let n = (k + 1) as f64;
                for (v, &[a, b]) in p.rhs.iter().enumerate() {
                    let f = p.product(buf, k1, k, a, b);
                    buf[v * k1 + k + 1] = f / n;
                }
                // The lane variables' next coefficients, through the
                // buffer's tail (they are read by no product of order k).
                let (main, tail) = buf.split_at_mut(p.units * k1);
                lanes!(p.chunk, W => p.lane_derivatives::<W>(main, k1, k, |at, v| {
                    for (t, v) in tail[at..at + W].iter_mut().zip(v) {
                        *t = v / n;
                    }
                }));
                for (q, values) in tail.chunks_exact(lanes.max(1)).enumerate() {
                    let at = (scalars + q * lanes) * k1 + (k + 1) * lanes;
                    main[at..at + lanes].copy_from_slice(values);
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

    /// The state's variable `var` at local time `h` of the series in `buf`.
    fn eval(&self, buf: &[f64], var: usize, h: f64) -> f64 {
        let (base, step) = self.place(var);
        (0..=self.order)
            .rev()
            .fold(0.0, |acc, k| acc * h + buf[base + k * step])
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
                        .program
                        .outputs
                        .iter()
                        .map(|&n| {
                            let n = n as usize;
                            buf[n * (self.order + 1)..(n + 1) * (self.order + 1)].to_vec()
                        })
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
            let mut vals = vec![0.0; ode.program.buffer_len(1)];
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
                let n = ode.program.outputs[j] as usize;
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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A linear system `w' = A(z) w` on lanes
        /// ([`TaylorOde::linear_lanes`]: `lanes` copies of two lane
        /// variables, one of them constant, beside a polynomial ODE in
        /// three scalar ones) is the same ODE with every lane its own
        /// pair of variables ([`TaylorOde::factored`]): the same series
        /// at every order and the same Runge–Kutta endpoint, to rounding,
        /// for lane counts evaluated in one chunk (up to 8), in several
        /// (9: three of 3) and one lane at a time (11).
        #[test]
        fn lanes_are_the_system_spelled_out(
            ps in polys(),
            lanes in 1usize..=11,
            z in prop::collection::vec(-1.0..1.0f64, 3),
            w in prop::collection::vec(-1.0..1.0f64, 22),
        ) {
            let vars = [Var::new("x"), Var::new("y"), Var::new("z")];
            let ps: Vec<Poly> = ps.iter().map(|t| poly_of(&vars, t)).collect();
            let rhs: Vec<Factored> = ps[..3].iter().map(|p| vec![(p.clone(), None)]).collect();
            // `w1' = a w1 + b w2`, `w2' = 0`, `a` and `b` shared factors.
            let lane = |q: usize| -> Vec<Var> {
                let w1 = Var::new(&format!("__lane_w1_{q}"));
                let w2 = Var::new(&format!("__lane_w2_{q}"));
                vec![w1, w2]
            };
            let column = |w: &[Var]| -> [Factored; 2] {
                [
                    vec![(ps[3].clone(), Some(w[0])), (ps[4].clone(), Some(w[1]))],
                    Factored::new(),
                ]
            };
            let generic = lane(usize::MAX);
            let laned = TaylorOde::linear_lanes((&vars, &rhs), (&generic, &column(&generic)), lanes, 6);
            // Spelled out: `w1_q` then `w2_q` for each lane, in the
            // lanes' state order (each lane variable's lanes in turn).
            let spelled: Vec<Vec<Var>> = (0..lanes).map(lane).collect();
            let mut all_vars: Vec<Var> = vars.to_vec();
            let mut all_rhs = rhs.clone();
            for v in 0..2 {
                for w in &spelled {
                    all_vars.push(w[v]);
                    all_rhs.push(column(w)[v].clone());
                }
            }
            let plain = TaylorOde::factored(&all_vars, &all_rhs, &[], 6);
            let z0: Vec<f64> = z.iter().chain(&w[..2 * lanes]).copied().collect();
            let (mut sa, mut sb) = (Vec::new(), Vec::new());
            laned.series(&z0, &mut sa, false);
            plain.series(&z0, &mut sb, false);
            for i in 0..z0.len() {
                let ((ba, sta), (bb, stb)) = (laned.place(i), plain.place(i));
                for k in 0..=6 {
                    let (x, y) = (sa[ba + k * sta], sb[bb + k * stb]);
                    prop_assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{i} {k}: {x} vs {y}");
                }
            }
            if let (Some(a), Some(b)) = (laned.runge_kutta(&z0, 0.3, 4), plain.runge_kutta(&z0, 0.3, 4)) {
                for (x, y) in a.iter().zip(&b) {
                    prop_assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
                }
                // The constant lane variable stays where it started.
                prop_assert_eq!(&a[3 + lanes..], &z0[3 + lanes..]);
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
