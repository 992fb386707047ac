//! The hash-consed expression DAG.
//!
//! Every node is created through [`Graph`], which folds constants, applies a few algebraic
//! identities and returns the existing id when an identical node already exists. Children are
//! always created before their parents, so node ids are a topological order. Each node records
//! the state variables (and whether time) it depends on: that is the structural sparsity of
//! everything built on it.
//!
//! The graph is physics-free: it knows numbers, state variables `y[i]`, time, elementary
//! functions, interpolation tables and external functions with their partial derivatives.

use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

/// Index of a node in a [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of an interpolation table registered in a graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TableId(pub(crate) u32);

/// Index of an external function registered in a graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FuncId(pub(crate) u32);

/// Index of a call site of an external function (function + argument nodes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CallId(pub(crate) u32);

/// Unary operations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UnOp {
    Neg,
    Sqrt,
    Exp,
    Ln,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Abs,
    /// −1, 0 or 1.
    Sign,
    /// Heaviside step: 1 for x > 0, else 0.
    Step,
}

/// Binary operations. Comparisons return 1.0 or 0.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl BinOp {
    fn commutative(self) -> bool {
        matches!(
            self,
            BinOp::Add | BinOp::Mul | BinOp::Min | BinOp::Max | BinOp::Eq | BinOp::Ne
        )
    }
}

/// Which quantity of an interpolation table a node evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TableKind {
    Value,
    D1,
    D2,
    D3,
    /// ∫ from the table's reference abscissa (0 unless stated) to x.
    Integral,
}

/// A one-dimensional function given by data: interpolation tables, splines, track records.
pub trait TableFn: Send + Sync + fmt::Debug {
    fn name(&self) -> &str;
    /// Evaluate the value, a derivative or the integral at `x`.
    fn eval(&self, x: f64, kind: TableKind) -> f64;
    /// Evaluate several quantities at the same `x` (`out[k]` for `kinds[k]`). Tapes call this
    /// when an expression needs more than one of them (a value and its slope, a rail's
    /// position, velocity and acceleration): a table that locates its interval or evaluates
    /// a spline once for all of them overrides it.
    fn eval_kinds(&self, x: f64, kinds: &[TableKind], out: &mut [f64]) {
        for (o, k) in out.iter_mut().zip(kinds) {
            *o = self.eval(x, *k);
        }
    }
}

/// A vector function with known partial derivatives, evaluated by Rust code (contact laws
/// that iterate or use dual numbers). Its outputs and partials appear in the graph as nodes.
pub trait ExternalFn: Send + Sync + fmt::Debug {
    fn name(&self) -> &str;
    fn n_in(&self) -> usize;
    fn n_out(&self) -> usize;
    /// Evaluate outputs, and if `jac` is given the partials, row-major `n_out × n_in`.
    fn eval(&self, x: &[f64], out: &mut [f64], jac: Option<&mut [f64]>);
    /// As [`eval`](Self::eval) with partials, of which only the rows `k` with `rows[k]` are
    /// read: a function may skip the others and leave them as they were.
    fn eval_rows(&self, x: &[f64], out: &mut [f64], jac: &mut [f64], rows: &[bool]) {
        let _ = rows;
        self.eval(x, out, Some(jac));
    }
    /// A name for output `k`, for printed equations (else its index).
    fn output_name(&self, _k: usize) -> Option<String> {
        None
    }
    /// A name for input `k`, for printed partial derivatives (else `x` and its index).
    fn input_name(&self, _k: usize) -> Option<String> {
        None
    }
}

/// A node of the graph.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant, stored as its bit pattern so nodes can be hashed.
    Const(u64),
    /// State variable `y[i]`.
    Var(u32),
    Time,
    Unary(UnOp, NodeId),
    Binary(BinOp, NodeId, NodeId),
    /// `if c > 0 { a } else { b }`.
    Select(NodeId, NodeId, NodeId),
    Table(TableId, TableKind, NodeId),
    /// Output `out` of an external function call.
    CallOut(CallId, u32),
    /// ∂ output `out` / ∂ input `wrt` of an external function call.
    CallDeriv(CallId, u32, u32),
}

/// A call site: an external function applied to argument nodes.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CallSite {
    pub func: FuncId,
    pub args: Vec<NodeId>,
}

/// What a node depends on.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Deps {
    /// Sorted state-variable indices.
    pub vars: Vec<u32>,
    pub time: bool,
}

impl Deps {
    fn union(a: &Deps, b: &Deps) -> Deps {
        let mut vars = Vec::with_capacity(a.vars.len() + b.vars.len());
        let (mut i, mut j) = (0, 0);
        while i < a.vars.len() || j < b.vars.len() {
            let take = match (a.vars.get(i), b.vars.get(j)) {
                (Some(x), Some(y)) if x == y => {
                    i += 1;
                    j += 1;
                    *x
                }
                (Some(x), Some(y)) if x < y => {
                    i += 1;
                    *x
                }
                (Some(_) | None, Some(y)) => {
                    j += 1;
                    *y
                }
                (Some(x), None) => {
                    i += 1;
                    *x
                }
                (None, None) => unreachable!(),
            };
            vars.push(take);
        }
        Deps {
            vars,
            time: a.time || b.time,
        }
    }
    pub fn contains(&self, var: u32) -> bool {
        self.vars.binary_search(&var).is_ok()
    }
    pub fn is_constant(&self) -> bool {
        self.vars.is_empty() && !self.time
    }
}

/// The expression DAG.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    deps: Vec<Arc<Deps>>,
    lookup: HashMap<Node, NodeId>,
    tables: Vec<Arc<dyn TableFn>>,
    funcs: Vec<Arc<dyn ExternalFn>>,
    calls: Vec<CallSite>,
    call_lookup: HashMap<CallSite, CallId>,
    /// Memo of symbolic derivatives: (node, variable or `TIME_VAR`) → derivative.
    pub(crate) diff_memo: HashMap<(NodeId, u32), NodeId>,
}

/// The variable index used for derivatives with respect to time.
pub const TIME_VAR: u32 = u32::MAX;

impl Graph {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }

    pub fn deps(&self, id: NodeId) -> &Deps {
        &self.deps[id.index()]
    }

    pub fn table(&self, id: TableId) -> &Arc<dyn TableFn> {
        &self.tables[id.0 as usize]
    }

    pub fn func(&self, id: FuncId) -> &Arc<dyn ExternalFn> {
        &self.funcs[id.0 as usize]
    }

    pub fn call(&self, id: CallId) -> &CallSite {
        &self.calls[id.0 as usize]
    }

    pub fn ncalls(&self) -> usize {
        self.calls.len()
    }

    /// The constant value of a node, if it is a constant.
    pub fn const_value(&self, id: NodeId) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(*bits)),
            _ => None,
        }
    }

    pub fn is_const(&self, id: NodeId, v: f64) -> bool {
        self.const_value(id) == Some(v)
    }

    fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        let deps = match &node {
            Node::Const(_) => Arc::new(Deps::default()),
            Node::Var(i) => Arc::new(Deps {
                vars: vec![*i],
                time: false,
            }),
            Node::Time => Arc::new(Deps {
                vars: Vec::new(),
                time: true,
            }),
            Node::Unary(_, a) | Node::Table(_, _, a) => Arc::clone(&self.deps[a.index()]),
            Node::Binary(_, a, b) => self.merge_deps(&[*a, *b]),
            Node::Select(c, a, b) => self.merge_deps(&[*c, *a, *b]),
            Node::CallOut(c, _) | Node::CallDeriv(c, _, _) => {
                let args = self.calls[c.0 as usize].args.clone();
                self.merge_deps(&args)
            }
        };
        let id = NodeId(u32::try_from(self.nodes.len()).expect("graph exceeds 2^32 nodes"));
        self.nodes.push(node.clone());
        self.deps.push(deps);
        self.lookup.insert(node, id);
        id
    }

    fn merge_deps(&self, ids: &[NodeId]) -> Arc<Deps> {
        let mut acc: Option<Arc<Deps>> = None;
        for id in ids {
            let d = &self.deps[id.index()];
            acc = Some(match acc {
                None => Arc::clone(d),
                Some(a) if a.is_constant() => Arc::clone(d),
                Some(a) if d.is_constant() || *a == **d => a,
                Some(a) => Arc::new(Deps::union(&a, d)),
            });
        }
        acc.unwrap_or_default()
    }

    // ---- leaves

    pub fn constant(&mut self, v: f64) -> NodeId {
        // normalise −0 so that 0 and −0 share a node
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Const(v.to_bits()))
    }

    pub fn zero(&mut self) -> NodeId {
        self.constant(0.0)
    }

    pub fn one(&mut self) -> NodeId {
        self.constant(1.0)
    }

    pub fn var(&mut self, index: usize) -> NodeId {
        self.intern(Node::Var(
            u32::try_from(index).expect("state index fits u32"),
        ))
    }

    pub fn time(&mut self) -> NodeId {
        self.intern(Node::Time)
    }

    // ---- registration

    /// Replace table `id` by another function of the same argument (the derivatives the
    /// graph holds stay those of table nodes, so the structure is unchanged).
    pub fn replace_table(&mut self, id: TableId, t: Arc<dyn TableFn>) {
        self.tables[id.0 as usize] = t;
    }

    pub fn add_table(&mut self, t: Arc<dyn TableFn>) -> TableId {
        self.tables.push(t);
        TableId(u32::try_from(self.tables.len() - 1).expect("table count fits u32"))
    }

    pub fn add_func(&mut self, f: Arc<dyn ExternalFn>) -> FuncId {
        self.funcs.push(f);
        FuncId(u32::try_from(self.funcs.len() - 1).expect("function count fits u32"))
    }

    // ---- operations

    pub fn unary(&mut self, op: UnOp, a: NodeId) -> NodeId {
        if let Some(x) = self.const_value(a) {
            return self.constant(eval_unary(op, x));
        }
        match (op, self.node(a).clone()) {
            (UnOp::Neg, Node::Unary(UnOp::Neg, inner)) => return inner,
            (UnOp::Neg, Node::Binary(BinOp::Sub, x, y)) => return self.binary(BinOp::Sub, y, x),
            _ => {}
        }
        self.intern(Node::Unary(op, a))
    }

    pub fn binary(&mut self, op: BinOp, a: NodeId, b: NodeId) -> NodeId {
        let (ca, cb) = (self.const_value(a), self.const_value(b));
        if let (Some(x), Some(y)) = (ca, cb) {
            return self.constant(eval_binary(op, x, y));
        }
        match op {
            BinOp::Add => {
                if ca == Some(0.0) {
                    return b;
                }
                if cb == Some(0.0) {
                    return a;
                }
                if let Node::Unary(UnOp::Neg, nb) = *self.node(b) {
                    return self.binary(BinOp::Sub, a, nb);
                }
                if let Node::Unary(UnOp::Neg, na) = *self.node(a) {
                    return self.binary(BinOp::Sub, b, na);
                }
            }
            BinOp::Sub => {
                if cb == Some(0.0) {
                    return a;
                }
                if ca == Some(0.0) {
                    return self.unary(UnOp::Neg, b);
                }
                if a == b {
                    return self.zero();
                }
                if let Node::Unary(UnOp::Neg, nb) = *self.node(b) {
                    return self.binary(BinOp::Add, a, nb);
                }
            }
            BinOp::Mul => {
                if ca == Some(0.0) || cb == Some(0.0) {
                    return self.zero();
                }
                if ca == Some(1.0) {
                    return b;
                }
                if cb == Some(1.0) {
                    return a;
                }
                if ca == Some(-1.0) {
                    return self.unary(UnOp::Neg, b);
                }
                if cb == Some(-1.0) {
                    return self.unary(UnOp::Neg, a);
                }
                // fold constant factors: c1 * (c2 * x) = (c1 c2) * x
                if let Some(x) = ca
                    && let Node::Binary(BinOp::Mul, p, q) = *self.node(b)
                    && let Some(y) = self.const_value(p)
                {
                    let c = self.constant(x * y);
                    return self.binary(BinOp::Mul, c, q);
                }
                if cb.is_some() {
                    return self.binary(BinOp::Mul, b, a);
                }
            }
            BinOp::Div => {
                if ca == Some(0.0) {
                    return self.zero();
                }
                if cb == Some(1.0) {
                    return a;
                }
                if let Some(y) = cb {
                    let r = self.constant(1.0 / y);
                    return self.binary(BinOp::Mul, r, a);
                }
            }
            BinOp::Pow => {
                if cb == Some(1.0) {
                    return a;
                }
                if cb == Some(0.0) {
                    return self.one();
                }
            }
            _ => {}
        }
        let (a, b) = if op.commutative() && b < a {
            (b, a)
        } else {
            (a, b)
        };
        // constants first for commutative ops keeps the folding rules above effective
        let (a, b) = if op.commutative() && self.const_value(b).is_some() {
            (b, a)
        } else {
            (a, b)
        };
        self.intern(Node::Binary(op, a, b))
    }

    /// `if c > 0 { a } else { b }`.
    pub fn select(&mut self, c: NodeId, a: NodeId, b: NodeId) -> NodeId {
        if let Some(x) = self.const_value(c) {
            return if x > 0.0 { a } else { b };
        }
        if a == b {
            return a;
        }
        self.intern(Node::Select(c, a, b))
    }

    pub fn table_eval(&mut self, t: TableId, kind: TableKind, x: NodeId) -> NodeId {
        if let Some(v) = self.const_value(x) {
            let v = self.tables[t.0 as usize].eval(v, kind);
            return self.constant(v);
        }
        self.intern(Node::Table(t, kind, x))
    }

    /// Register a call of an external function; returns the call id whose outputs and
    /// partials are obtained with [`Graph::call_output`] and [`Graph::call_partial`].
    pub fn call_site(&mut self, func: FuncId, args: Vec<NodeId>) -> CallId {
        assert_eq!(
            args.len(),
            self.funcs[func.0 as usize].n_in(),
            "argument count of {}",
            self.funcs[func.0 as usize].name()
        );
        let site = CallSite { func, args };
        if let Some(&c) = self.call_lookup.get(&site) {
            return c;
        }
        let id = CallId(u32::try_from(self.calls.len()).expect("call count fits u32"));
        self.calls.push(site.clone());
        self.call_lookup.insert(site, id);
        id
    }

    pub fn call_output(&mut self, call: CallId, out: usize) -> NodeId {
        self.intern(Node::CallOut(
            call,
            u32::try_from(out).expect("output index"),
        ))
    }

    pub fn call_partial(&mut self, call: CallId, out: usize, wrt: usize) -> NodeId {
        self.intern(Node::CallDeriv(
            call,
            u32::try_from(out).expect("output index"),
            u32::try_from(wrt).expect("input index"),
        ))
    }

    // ---- conveniences

    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.binary(BinOp::Add, a, b)
    }
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.binary(BinOp::Sub, a, b)
    }
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.binary(BinOp::Mul, a, b)
    }
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.binary(BinOp::Div, a, b)
    }
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        self.unary(UnOp::Neg, a)
    }
    pub fn scale(&mut self, c: f64, a: NodeId) -> NodeId {
        let c = self.constant(c);
        self.mul(c, a)
    }
    pub fn square(&mut self, a: NodeId) -> NodeId {
        self.mul(a, a)
    }
    /// Sum of several nodes.
    pub fn sum(&mut self, items: &[NodeId]) -> NodeId {
        let mut acc = self.zero();
        for &i in items {
            acc = self.add(acc, i);
        }
        acc
    }
    /// Σ c_i x_i.
    pub fn linear_combination(&mut self, terms: &[(f64, NodeId)]) -> NodeId {
        let mut acc = self.zero();
        for &(c, x) in terms {
            if c != 0.0 {
                let t = self.scale(c, x);
                acc = self.add(acc, t);
            }
        }
        acc
    }

    /// Evaluate a node directly (slow; for tests, constant folding and one-off values).
    pub fn eval(&self, id: NodeId, y: &[f64], t: f64) -> f64 {
        let mut cache: HashMap<NodeId, f64> = HashMap::new();
        let mut calls: HashMap<CallId, (Vec<f64>, Vec<f64>)> = HashMap::new();
        self.eval_rec(id, y, t, &mut cache, &mut calls)
    }

    fn eval_rec(
        &self,
        id: NodeId,
        y: &[f64],
        t: f64,
        cache: &mut HashMap<NodeId, f64>,
        calls: &mut HashMap<CallId, (Vec<f64>, Vec<f64>)>,
    ) -> f64 {
        if let Some(&v) = cache.get(&id) {
            return v;
        }
        let v = match self.node(id) {
            Node::Const(b) => f64::from_bits(*b),
            Node::Var(i) => y[*i as usize],
            Node::Time => t,
            Node::Unary(op, a) => eval_unary(*op, self.eval_rec(*a, y, t, cache, calls)),
            Node::Binary(op, a, b) => {
                let x = self.eval_rec(*a, y, t, cache, calls);
                let z = self.eval_rec(*b, y, t, cache, calls);
                eval_binary(*op, x, z)
            }
            Node::Select(c, a, b) => {
                if self.eval_rec(*c, y, t, cache, calls) > 0.0 {
                    self.eval_rec(*a, y, t, cache, calls)
                } else {
                    self.eval_rec(*b, y, t, cache, calls)
                }
            }
            Node::Table(tb, k, a) => {
                let x = self.eval_rec(*a, y, t, cache, calls);
                self.tables[tb.0 as usize].eval(x, *k)
            }
            Node::CallOut(c, o) | Node::CallDeriv(c, o, _) => {
                if !calls.contains_key(c) {
                    let site = self.calls[c.0 as usize].clone();
                    let f = &self.funcs[site.func.0 as usize];
                    let x: Vec<f64> = site
                        .args
                        .iter()
                        .map(|a| self.eval_rec(*a, y, t, cache, calls))
                        .collect();
                    let mut out = vec![0.0; f.n_out()];
                    let mut jac = vec![0.0; f.n_out() * f.n_in()];
                    f.eval(&x, &mut out, Some(&mut jac));
                    calls.insert(*c, (out, jac));
                }
                let (out, jac) = &calls[c];
                match self.node(id) {
                    Node::CallDeriv(_, _, w) => {
                        let n_in = self.calls[c.0 as usize].args.len();
                        jac[*o as usize * n_in + *w as usize]
                    }
                    _ => out[*o as usize],
                }
            }
        };
        cache.insert(id, v);
        v
    }
}

/// Sine and cosine of the small angles bodies turn through (milliradians on a rail vehicle),
/// by their Taylor series where it is exact to rounding: a few multiply-adds instead of the
/// general library routine, which the exact rotations call for every angle of every body at
/// every evaluation. Beyond |x| = 1/16 the library routine.
mod small_angle {
    /// |x| below which the series is used: the first term left out, x¹⁵/15! for sine and
    /// x¹⁴/14! for cosine, is below 1e-28 there, far under half an ulp of the result.
    const LIMIT: f64 = 0.0625;

    pub(super) fn sin(x: f64) -> f64 {
        if x.abs() >= LIMIT {
            return x.sin();
        }
        let x2 = x * x;
        // x (1 − x²/3! (1 − x²/(4·5) (1 − x²/(6·7) (1 − x²/(8·9) (1 − x²/(10·11)
        // (1 − x²/(12·13)))))))
        let p = 1.0 - x2 * (1.0 / 156.0);
        let p = 1.0 - x2 * (1.0 / 110.0) * p;
        let p = 1.0 - x2 * (1.0 / 72.0) * p;
        let p = 1.0 - x2 * (1.0 / 42.0) * p;
        let p = 1.0 - x2 * (1.0 / 20.0) * p;
        let p = 1.0 - x2 * (1.0 / 6.0) * p;
        x * p
    }

    pub(super) fn cos(x: f64) -> f64 {
        if x.abs() >= LIMIT {
            return x.cos();
        }
        let x2 = x * x;
        let p = 1.0 - x2 * (1.0 / 132.0);
        let p = 1.0 - x2 * (1.0 / 90.0) * p;
        let p = 1.0 - x2 * (1.0 / 56.0) * p;
        let p = 1.0 - x2 * (1.0 / 30.0) * p;
        let p = 1.0 - x2 * (1.0 / 12.0) * p;
        1.0 - x2 * (1.0 / 2.0) * p
    }

    #[cfg(test)]
    mod tests {
        /// Within one unit in the last place of the library's values over the whole range
        /// of the series, and exact at zero.
        #[test]
        fn series_match_the_library_to_an_ulp() {
            let ulp = |v: f64| f64::EPSILON * v.abs().max(f64::MIN_POSITIVE);
            for k in -20_000..=20_000 {
                let x = f64::from(k) * super::LIMIT / 20_000.0 * 0.999_999;
                for (a, b) in [(super::sin(x), x.sin()), (super::cos(x), x.cos())] {
                    assert!((a - b).abs() <= ulp(b), "{x}: {a} against {b}");
                }
            }
            assert_eq!(super::sin(0.0), 0.0);
            assert_eq!(super::cos(0.0), 1.0);
            assert_eq!(super::sin(1e-300), 1e-300);
        }
    }
}

/// The sine and the cosine of `x`, each the same to the bit as [`eval_unary`]'s.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    (small_angle::sin(x), small_angle::cos(x))
}

pub(crate) fn eval_unary(op: UnOp, x: f64) -> f64 {
    match op {
        UnOp::Neg => -x,
        UnOp::Sqrt => x.sqrt(),
        UnOp::Exp => x.exp(),
        UnOp::Ln => x.ln(),
        UnOp::Sin => small_angle::sin(x),
        UnOp::Cos => small_angle::cos(x),
        UnOp::Tan => x.tan(),
        UnOp::Asin => x.asin(),
        UnOp::Acos => x.acos(),
        UnOp::Atan => x.atan(),
        UnOp::Sinh => x.sinh(),
        UnOp::Cosh => x.cosh(),
        UnOp::Tanh => x.tanh(),
        UnOp::Abs => x.abs(),
        UnOp::Sign => {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
        UnOp::Step => {
            if x > 0.0 {
                1.0
            } else {
                0.0
            }
        }
    }
}

pub(crate) fn eval_binary(op: BinOp, a: f64, b: f64) -> f64 {
    let t = |c: bool| if c { 1.0 } else { 0.0 };
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => {
            // integer powers are exact and defined for negative bases
            if b.fract() == 0.0 && b.abs() < 64.0 {
                a.powi(b as i32)
            } else if b == 0.5 {
                a.sqrt()
            } else if b == 1.5 {
                // Hertz's N ∝ δ^{3/2}: a √a is several times cheaper than powf
                a * a.sqrt()
            } else {
                a.powf(b)
            }
        }
        BinOp::Atan2 => a.atan2(b),
        BinOp::Min => a.min(b),
        BinOp::Max => a.max(b),
        BinOp::Lt => t(a < b),
        BinOp::Le => t(a <= b),
        BinOp::Gt => t(a > b),
        BinOp::Ge => t(a >= b),
        BinOp::Eq => t(a == b),
        BinOp::Ne => t(a != b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_identical_nodes() {
        let mut g = Graph::new();
        let x = g.var(0);
        let y = g.var(1);
        let a = g.add(x, y);
        let b = g.add(y, x);
        assert_eq!(a, b, "commutative operands are ordered");
        let n = g.len();
        let _ = g.add(x, y);
        assert_eq!(g.len(), n);
    }

    #[test]
    fn constant_folding_and_identities() {
        let mut g = Graph::new();
        let x = g.var(0);
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let six = g.mul(two, three);
        assert_eq!(g.const_value(six), Some(6.0));
        let zero = g.zero();
        let one = g.one();
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.add(x, zero), x);
        assert_eq!(g.sub(x, x), zero);
        let nx = g.neg(x);
        assert_eq!(g.neg(nx), x);
        let tx = g.mul(two, x);
        let sx = g.mul(three, tx);
        assert_eq!(g.eval(sx, &[1.5], 0.0), 9.0);
        assert!(
            matches!(g.node(sx), Node::Binary(BinOp::Mul, c, _) if g.const_value(*c) == Some(6.0))
        );
    }

    #[test]
    fn dependencies_are_tracked() {
        let mut g = Graph::new();
        let x = g.var(3);
        let y = g.var(1);
        let t = g.time();
        let s = g.unary(UnOp::Sin, t);
        let a = g.mul(x, s);
        let b = g.add(a, y);
        assert_eq!(g.deps(b).vars, vec![1, 3]);
        assert!(g.deps(b).time);
        assert!(g.deps(y).vars == vec![1] && !g.deps(y).time);
    }

    #[test]
    fn integer_powers_of_negative_bases() {
        assert_eq!(eval_binary(BinOp::Pow, -2.0, 3.0), -8.0);
        assert!((eval_binary(BinOp::Pow, 2.0, 0.5) - 2f64.sqrt()).abs() < 1e-15);
    }
}
