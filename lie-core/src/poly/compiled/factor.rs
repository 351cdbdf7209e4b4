//! The factored program of a polynomial map: multivariate Horner splits
//! `p = x q + r` on a chosen variable, common subexpressions shared through
//! a hashed expression DAG, and the register allocation of the resulting
//! straight-line code (see the docs of the parent module).

use super::{CompiledPolys, FastMap, Instr, NO_STORE, Op, Out, Sums};
use crate::Rational;

/// A polynomial as sorted `(exponents by input position, coefficient)`.
pub(super) type Terms = Vec<(Vec<u32>, Rational)>;

/// Which variable a Horner split prefers.
#[derive(Clone, Copy, Debug)]
pub(super) enum Choice {
    /// The one in the most terms, the first such on ties.
    MostFrequent,
    /// The one in the most terms, the last such on ties.
    MostFrequentLast,
    /// The first that occurs.
    First,
    /// No factoring: a sum of coefficients times shared monomials (best
    /// when many outputs share powers, as `c_j s^(j+1)`).
    Expanded,
}

/// A node of the expression DAG; operands are node ids, constants `f64`
/// bits (so nodes hash).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Node {
    Input,
    Mul(u32, u32),
    Scale(u32, u64),
    Add(u32, u32),
    Sub(u32, u32),
    Neg(u32),
    AddConst(u32, u64),
    MulAdd(u32, u32, u32),
    ScaleAdd(u32, u32, u64),
}

impl Node {
    fn operands(&self) -> ([u32; 3], usize) {
        match *self {
            Node::Input => ([0; 3], 0),
            Node::Scale(a, _) | Node::Neg(a) | Node::AddConst(a, _) => ([a, 0, 0], 1),
            Node::Mul(a, b) | Node::Add(a, b) | Node::Sub(a, b) | Node::ScaleAdd(a, b, _) => {
                ([a, b, 0], 2)
            }
            Node::MulAdd(c, a, b) => ([c, a, b], 3),
        }
    }

    fn flops(&self) -> usize {
        match self {
            Node::Input => 0,
            Node::MulAdd(..) | Node::ScaleAdd(..) => 2,
            _ => 1,
        }
    }
}

/// The value of a sub-polynomial: zero, a constant, or a node.
#[derive(Clone, Debug)]
pub(super) enum Val {
    Zero,
    Const(Rational),
    Node(u32),
}

pub(super) struct Builder {
    n: usize,
    choice: Choice,
    nodes: Vec<Node>,
    dedup: FastMap<Node, u32>,
    polys: FastMap<Terms, Val>,
    monomials: FastMap<Vec<u32>, u32>,
}

impl Builder {
    pub(super) fn new(n: usize, choice: Choice) -> Builder {
        Builder {
            n,
            choice,
            nodes: vec![Node::Input; n],
            dedup: FastMap::default(),
            polys: FastMap::default(),
            monomials: FastMap::default(),
        }
    }

    fn node(&mut self, node: Node) -> u32 {
        // Commutative operations in a canonical operand order.
        let node = match node {
            Node::Mul(a, b) if a > b => Node::Mul(b, a),
            Node::Add(a, b) if a > b => Node::Add(b, a),
            Node::MulAdd(c, a, b) if a > b => Node::MulAdd(c, b, a),
            other => other,
        };
        if let Some(&id) = self.dedup.get(&node) {
            return id;
        }
        let id = self.nodes.len() as u32;
        self.nodes.push(node);
        self.dedup.insert(node, id);
        id
    }

    /// `k * a`.
    fn scaled(&mut self, a: u32, k: &Rational) -> u32 {
        if k.is_one() {
            a
        } else if (-k).is_one() {
            self.node(Node::Neg(a))
        } else {
            self.node(Node::Scale(a, k.to_f64().to_bits()))
        }
    }

    /// `r + t`.
    fn plus(&mut self, r: Val, t: u32) -> u32 {
        match r {
            Val::Zero => t,
            Val::Const(c) => self.node(Node::AddConst(t, c.to_f64().to_bits())),
            Val::Node(rn) => self.node(Node::Add(rn, t)),
        }
    }

    /// The monomial with exponents `e` (not all zero), sharing shorter
    /// monomials: `m = m' * x` with `m'` already built if there is one,
    /// else splitting off the variable of smallest exponent (so that the
    /// powers of the others, `s^3` in `c s^3`, are built once and shared).
    fn monomial(&mut self, e: &[u32]) -> u32 {
        if let Some(&id) = self.monomials.get(e) {
            return id;
        }
        let used: Vec<usize> = (0..e.len()).filter(|&i| e[i] > 0).collect();
        if let [v] = used[..] {
            if e[v] == 1 {
                return v as u32;
            }
        }
        let less = |v: usize| {
            let mut rest = e.to_vec();
            rest[v] -= 1;
            rest
        };
        let available = |b: &Builder, rest: &[u32]| {
            b.monomials.contains_key(rest) || (rest.iter().sum::<u32>() == 1)
        };
        let v = used
            .iter()
            .copied()
            .find(|&v| available(self, &less(v)))
            .unwrap_or_else(|| *used.iter().min_by_key(|&&i| (e[i], i)).expect("non-empty"));
        let m = self.monomial(&less(v));
        let id = self.node(Node::Mul(m, v as u32));
        self.monomials.insert(e.to_vec(), id);
        id
    }

    /// The split variable of `terms` (some term is not constant).
    fn split_variable(&self, terms: &Terms) -> usize {
        let mut count = vec![0usize; self.n];
        for (e, _) in terms {
            for (i, &k) in e.iter().enumerate() {
                if k > 0 {
                    count[i] += 1;
                }
            }
        }
        let used = (0..self.n).filter(|&i| count[i] > 0);
        match self.choice {
            Choice::MostFrequent => used.max_by_key(|&i| (count[i], std::cmp::Reverse(i))),
            Choice::MostFrequentLast => used.max_by_key(|&i| (count[i], i)),
            Choice::First | Choice::Expanded => used.min(),
        }
        .expect("a non-constant term")
    }

    /// The value of the polynomial `terms` (sorted), factored.
    pub(super) fn horner(&mut self, terms: Terms) -> Val {
        if terms.is_empty() {
            return Val::Zero;
        }
        if let Some(v) = self.polys.get(&terms) {
            return v.clone();
        }
        let constant = terms
            .iter()
            .find(|(e, _)| e.iter().all(|&k| k == 0))
            .map(|(_, c)| c.clone());
        let non_constant = terms.len() - usize::from(constant.is_some());
        let val = if non_constant > 1 && matches!(self.choice, Choice::Expanded) {
            let mut acc = constant.map_or(Val::Zero, Val::Const);
            for (e, c) in terms.iter().filter(|(e, _)| e.iter().any(|&k| k > 0)) {
                let m = self.monomial(e);
                acc = Val::Node(match acc {
                    Val::Node(r) if c.is_one() => self.node(Node::Add(r, m)),
                    Val::Node(r) if (-c).is_one() => self.node(Node::Sub(r, m)),
                    Val::Node(r) => self.node(Node::ScaleAdd(r, m, c.to_f64().to_bits())),
                    other => {
                        let t = self.scaled(m, c);
                        self.plus(other, t)
                    }
                });
            }
            acc
        } else if non_constant == 0 {
            Val::Const(constant.expect("a constant term"))
        } else if non_constant == 1 {
            let (e, c) = terms
                .iter()
                .find(|(e, _)| e.iter().any(|&k| k > 0))
                .expect("one term");
            let m = self.monomial(e);
            let t = self.scaled(m, c);
            Val::Node(self.plus(constant.map_or(Val::Zero, Val::Const), t))
        } else {
            let x = self.split_variable(&terms);
            let mut q: Terms = Vec::new();
            let mut r: Terms = Vec::new();
            for (mut e, c) in terms.iter().cloned() {
                if e[x] > 0 {
                    e[x] -= 1;
                    q.push((e, c));
                } else {
                    r.push((e, c));
                }
            }
            // Decrementing one exponent keeps the order of the terms.
            let qv = self.horner(q);
            let rv = self.horner(r);
            let x = x as u32;
            Val::Node(match (qv, rv) {
                (Val::Node(qn), Val::Node(rn)) => self.node(Node::MulAdd(rn, x, qn)),
                (Val::Node(qn), r) => {
                    let t = self.node(Node::Mul(x, qn));
                    self.plus(r, t)
                }
                (Val::Const(k), Val::Node(rn)) => {
                    if k.is_one() {
                        self.node(Node::Add(rn, x))
                    } else if (-&k).is_one() {
                        self.node(Node::Sub(rn, x))
                    } else {
                        self.node(Node::ScaleAdd(rn, x, k.to_f64().to_bits()))
                    }
                }
                (Val::Const(k), r) => {
                    let t = self.scaled(x, &k);
                    self.plus(r, t)
                }
                (Val::Zero, _) => unreachable!("q has terms with non-zero coefficients"),
            })
        };
        self.polys.insert(terms, val.clone());
        val
    }

    /// Nodes reachable from the outputs.
    fn live(&self, outs: &[Val]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        let mut stack: Vec<u32> = outs
            .iter()
            .filter_map(|v| match v {
                Val::Node(id) => Some(*id),
                _ => None,
            })
            .collect();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut live[id as usize], true) {
                continue;
            }
            let (ops, k) = self.nodes[id as usize].operands();
            stack.extend_from_slice(&ops[..k]);
        }
        live
    }

    pub(super) fn flops(&self, outs: &[Val]) -> usize {
        let live = self.live(outs);
        self.nodes
            .iter()
            .zip(&live)
            .filter(|(_, l)| **l)
            .map(|(n, _)| n.flops())
            .sum()
    }

    /// Dead code removed, the accumulator forwarded, registers allocated
    /// by a linear scan (nodes are created children first, so creation
    /// order is an evaluation order).
    pub(super) fn finish(self, outs: &[Val]) -> CompiledPolys {
        let live = self.live(outs);
        let order: Vec<u32> = (self.n as u32..self.nodes.len() as u32)
            .filter(|&i| live[i as usize])
            .collect();
        // Which operand slot of each instruction reads the accumulator (the
        // previous instruction's value), if any: the one slot holding it.
        let mut from_acc: Vec<Option<usize>> = vec![None; order.len()];
        for p in 1..order.len() {
            let (ops, k) = self.nodes[order[p] as usize].operands();
            let mut slots = (0..k).filter(|&j| ops[j] == order[p - 1]);
            if let (Some(j), None) = (slots.next(), slots.next()) {
                from_acc[p] = Some(j);
            }
        }
        let mut uses = vec![0usize; self.nodes.len()];
        for &i in &order {
            let (ops, k) = self.nodes[i as usize].operands();
            for &o in &ops[..k] {
                uses[o as usize] += 1;
            }
        }
        let mut is_output = vec![false; self.nodes.len()];
        for o in outs {
            if let Val::Node(id) = o {
                is_output[*id as usize] = true;
            }
        }
        // A value is stored unless its one use is the next instruction's,
        // through the accumulator.
        let stored: Vec<bool> = (0..order.len())
            .map(|p| {
                let i = order[p] as usize;
                let via_acc = from_acc.get(p + 1).is_some_and(Option::is_some);
                is_output[i] || !(via_acc && uses[i] == 1)
            })
            .collect();
        // The last register read of each value.
        let mut last_read = vec![0usize; self.nodes.len()];
        for (p, &i) in order.iter().enumerate() {
            let (ops, k) = self.nodes[i as usize].operands();
            for j in (0..k).filter(|&j| from_acc[p] != Some(j)) {
                last_read[ops[j] as usize] = p;
            }
        }
        for (o, &out) in is_output.iter().enumerate() {
            if out {
                last_read[o] = usize::MAX;
            }
        }
        let mut reg: Vec<u32> = (0..self.nodes.len() as u32).collect();
        let mut registers = self.n as u32;
        let mut free: Vec<u32> = Vec::new();
        let mut program = Vec::with_capacity(order.len());
        let mut flops = 0;
        for (p, &i) in order.iter().enumerate() {
            let node = self.nodes[i as usize];
            flops += node.flops();
            let (ops, k) = node.operands();
            for j in 0..k {
                let o = ops[j];
                if from_acc[p] != Some(j) && last_read[o as usize] == p && !ops[..j].contains(&o) {
                    free.push(reg[o as usize]);
                }
            }
            let store = if stored[p] {
                let d = free.pop().unwrap_or_else(|| {
                    registers += 1;
                    registers - 1
                });
                reg[i as usize] = d;
                d
            } else {
                NO_STORE
            };
            let r = |o: u32| reg[o as usize];
            let f = f64::from_bits;
            let op = match (node, from_acc[p]) {
                (Node::Input, _) => unreachable!("inputs come first"),
                (Node::Mul(a, b), None) => Op::Mul(r(a), r(b)),
                (Node::Mul(_, b), Some(0)) => Op::AccMul(r(b)),
                (Node::Mul(a, _), Some(_)) => Op::AccMul(r(a)),
                (Node::Scale(a, k), None) => Op::Scale(r(a), f(k)),
                (Node::Scale(_, k), Some(_)) => Op::AccScale(f(k)),
                (Node::Add(a, b), None) => Op::Add(r(a), r(b)),
                (Node::Add(_, b), Some(0)) => Op::AccAdd(r(b)),
                (Node::Add(a, _), Some(_)) => Op::AccAdd(r(a)),
                (Node::Sub(a, b), None) => Op::Sub(r(a), r(b)),
                (Node::Sub(_, b), Some(0)) => Op::AccSub(r(b)),
                (Node::Sub(a, _), Some(_)) => Op::AccSubFrom(r(a)),
                (Node::Neg(a), None) => Op::Neg(r(a)),
                (Node::Neg(_), Some(_)) => Op::AccNeg,
                (Node::AddConst(a, k), None) => Op::AddConst(r(a), f(k)),
                (Node::AddConst(_, k), Some(_)) => Op::AccAddConst(f(k)),
                (Node::MulAdd(c, a, b), None) => Op::MulAdd(r(c), r(a), r(b)),
                (Node::MulAdd(_, a, b), Some(0)) => Op::AccMulAdd(r(a), r(b)),
                (Node::MulAdd(c, _, b), Some(1)) => Op::MulAccAdd(r(c), r(b)),
                (Node::MulAdd(c, a, _), Some(_)) => Op::MulAccAdd(r(c), r(a)),
                (Node::ScaleAdd(c, a, k), None) => Op::ScaleAdd(r(c), r(a), f(k)),
                (Node::ScaleAdd(_, a, k), Some(0)) => Op::AccScaleAdd(r(a), f(k)),
                (Node::ScaleAdd(c, _, k), Some(_)) => Op::ScaleAccAdd(r(c), f(k)),
            };
            program.push(Instr { op, store });
        }
        let outputs = outs
            .iter()
            .map(|v| match v {
                Val::Zero => Out::Const(0.0),
                Val::Const(c) => Out::Const(c.to_f64()),
                Val::Node(id) => Out::Reg(reg[*id as usize]),
            })
            .collect();
        CompiledPolys {
            n_inputs: self.n,
            program,
            outputs,
            registers: (registers as usize).max(self.n),
            flops,
            sums: Sums {
                products: Vec::new(),
                outputs: Vec::new(),
                registers: 0,
                ops: 0,
            },
            terms: 0,
        }
    }
}
