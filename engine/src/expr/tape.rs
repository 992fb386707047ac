//! Flat evaluation tapes compiled from the graph.
//!
//! A [`Tape`] evaluates a fixed list of output nodes. It holds only the nodes those outputs
//! reach, each writing one slot of a value buffer, in runs of one opcode ([`super::runs`]);
//! constants are written once at creation. Evaluation allocates nothing: the caller owns a
//! [`TapeBuffer`] (one per thread or per run). External function calls are evaluated once
//! per tape run and write their outputs (and partials, if the tape uses any) into a block of
//! slots.

use std::sync::Arc;

use super::graph::{
    BinOp, CallId, ExternalFn, Graph, Node, NodeId, TableFn, TableKind, UnOp, eval_binary,
    eval_unary, sin_cos,
};
use super::runs::{Item, Op, Program};

/// One tape instruction as the tape is built. The arithmetic kinds (most of every tape) are
/// evaluated in runs of one opcode ([`super::runs`]); the rarer ones ([`Other`]) one by one.
/// The variants stay small (argument lists and table quantities live in side arrays).
#[derive(Debug, Clone, Copy)]
enum Instr {
    Var {
        dst: u32,
        index: u32,
    },
    Add {
        dst: u32,
        a: u32,
        b: u32,
    },
    Sub {
        dst: u32,
        a: u32,
        b: u32,
    },
    Mul {
        dst: u32,
        a: u32,
        b: u32,
    },
    Div {
        dst: u32,
        a: u32,
        b: u32,
    },
    Neg {
        dst: u32,
        a: u32,
    },
    /// `a·b + c`, `a·b − c` and `c − a·b`: a product used once, fused into the sum that uses
    /// it (the same two roundings as the separate instructions, one dispatch fewer).
    MulAdd {
        dst: u32,
        a: u32,
        b: u32,
        c: u32,
    },
    MulSub {
        dst: u32,
        a: u32,
        b: u32,
        c: u32,
    },
    SubMul {
        dst: u32,
        a: u32,
        b: u32,
        c: u32,
    },
    /// `a·b + c·d` and `a·b − c·d`: two products used once, fused into their sum or
    /// difference (a cross product's components, a rotation applied to a vector).
    MulMulAdd {
        dst: u32,
        a: u32,
        b: u32,
        c: u32,
        d: u32,
    },
    MulMulSub {
        dst: u32,
        a: u32,
        b: u32,
        c: u32,
        d: u32,
    },
    /// The sine and the cosine of one argument, into `dst` and `dst + 1` (every rotated
    /// body needs both of each of its angles).
    SinCos {
        dst: u32,
        a: u32,
    },
    Select {
        dst: u32,
        c: u32,
        a: u32,
        b: u32,
    },
    /// The rarer kinds, each dispatched on its own.
    Other(Other),
}

/// The instructions not evaluated in runs of one opcode: functions other than the four
/// operators, tables and external calls.
#[derive(Debug, Clone, Copy)]
enum Other {
    Unary {
        op: UnOp,
        dst: u32,
        a: u32,
    },
    Time {
        dst: u32,
    },
    Binary {
        op: BinOp,
        dst: u32,
        a: u32,
        b: u32,
    },
    Table {
        table: u32,
        kind: TableKind,
        dst: u32,
        a: u32,
    },
    /// Several quantities of one table at one argument, into `dst..dst+n`, for the kinds
    /// `kinds[k..k+n]` of the tape (one interval search or spline evaluation for all).
    TableGroup {
        table: u32,
        a: u32,
        dst: u32,
        k: u32,
        n: u32,
    },
    /// Evaluate external function `func` on the slots `call_args[args..args+nargs]`,
    /// writing outputs at `dst..dst+n_out` and (if `jac`) partials row-major after them: of
    /// the rows `call_rows[rows..rows+n_out]` the tape reads (the others may be left as they
    /// were).
    Call {
        func: u32,
        args: u32,
        nargs: u32,
        dst: u32,
        jac: bool,
        rows: u32,
    },
}

/// A compiled list of output expressions.
#[derive(Debug, Clone)]
pub struct Tape {
    /// Instructions whose values depend on time only (prescribed track inputs): skipped
    /// when the tape runs again at the same time, as an implicit solver's Newton iterations
    /// do.
    time_instrs: Program<Other>,
    instrs: Program<Other>,
    /// Initial slot values (constants filled in).
    init: Vec<f64>,
    outputs: Vec<u32>,
    tables: Vec<Arc<dyn TableFn>>,
    funcs: Vec<Arc<dyn ExternalFn>>,
    /// The quantities of the table groups.
    kinds: Vec<TableKind>,
    /// The argument slots of the external calls.
    call_args: Vec<u32>,
    /// For each call with partials, which of its outputs' rows of partials the tape reads.
    call_rows: Vec<bool>,
    /// Scratch sizes for external calls.
    max_call_in: usize,
}

/// The value buffer a tape writes into.
#[derive(Debug, Clone)]
pub struct TapeBuffer {
    slots: Vec<f64>,
    args: Vec<f64>,
    /// The time the time-only slots hold (NaN: none yet).
    time: f64,
}

impl Tape {
    /// Evaluate table `new` wherever this tape evaluates table `old` (the same `Arc`).
    pub fn replace_table(&mut self, old: &Arc<dyn TableFn>, new: &Arc<dyn TableFn>) {
        for t in &mut self.tables {
            if Arc::ptr_eq(t, old) {
                *t = Arc::clone(new);
            }
        }
    }
    /// Compile the given output nodes of `graph` into a tape.
    pub fn new(graph: &Graph, outputs: &[NodeId]) -> Self {
        // reachable nodes (and the calls whose outputs are used, with or without partials)
        let mut needed = vec![false; graph.len()];
        let mut stack: Vec<NodeId> = outputs.to_vec();
        let mut call_needs_jac: std::collections::HashMap<CallId, bool> =
            std::collections::HashMap::new();
        // the outputs of each call whose partials are read
        let mut deriv_rows: std::collections::HashMap<CallId, Vec<u32>> =
            std::collections::HashMap::new();
        // the sine and the cosine needed of each argument: evaluated together when both are
        let mut trig_uses: std::collections::HashMap<NodeId, [Option<NodeId>; 2]> =
            std::collections::HashMap::new();
        // the table quantities needed at each (table, argument): evaluated together
        let mut table_uses: std::collections::HashMap<(u32, NodeId), Vec<usize>> =
            std::collections::HashMap::new();
        while let Some(n) = stack.pop() {
            if needed[n.index()] {
                continue;
            }
            needed[n.index()] = true;
            match graph.node(n) {
                Node::Const(_) | Node::Var(_) | Node::Time => {}
                Node::Unary(op, a) => {
                    if let UnOp::Sin | UnOp::Cos = op {
                        trig_uses.entry(*a).or_default()[usize::from(*op == UnOp::Cos)] = Some(n);
                    }
                    stack.push(*a);
                }
                Node::Table(t, _, a) => {
                    table_uses.entry((t.0, *a)).or_default().push(n.index());
                    stack.push(*a);
                }
                Node::Binary(_, a, b) => {
                    stack.push(*a);
                    stack.push(*b);
                }
                Node::Select(c, a, b) => stack.extend([*c, *a, *b]),
                Node::CallOut(c, _) => {
                    call_needs_jac.entry(*c).or_insert(false);
                    stack.extend(graph.call(*c).args.iter().copied());
                }
                Node::CallDeriv(c, out, _) => {
                    call_needs_jac.insert(*c, true);
                    deriv_rows.entry(*c).or_default().push(*out);
                    stack.extend(graph.call(*c).args.iter().copied());
                }
            }
        }

        let mut slot_of = vec![u32::MAX; graph.len()];
        let mut init = Vec::new();
        let mut instrs = Vec::new();
        let mut time_instrs = Vec::new();
        let mut kinds = Vec::new();
        let mut call_args = Vec::new();
        let mut call_rows = Vec::new();
        let mut call_block: std::collections::HashMap<CallId, u32> =
            std::collections::HashMap::new();
        let mut tables: Vec<Arc<dyn TableFn>> = Vec::new();
        let mut table_index = std::collections::HashMap::new();
        let mut funcs: Vec<Arc<dyn ExternalFn>> = Vec::new();
        let mut func_index = std::collections::HashMap::new();
        let mut max_call_in = 0;
        let new_slot = |init: &mut Vec<f64>, v: f64| -> u32 {
            init.push(v);
            u32::try_from(init.len() - 1).expect("tape slots fit u32")
        };
        let index = |i: usize| u32::try_from(i).expect("tape index fits u32");

        for (i, is_needed) in needed.iter().enumerate() {
            if !is_needed || slot_of[i] != u32::MAX {
                continue;
            }
            let id = NodeId(index(i));
            let s = |n: &NodeId| slot_of[n.index()];
            let node = graph.node(id);
            // a node of time alone (its arguments, too) goes to the time-only prefix
            let deps = graph.deps(id);
            let target = if deps.vars.is_empty() && deps.time {
                &mut time_instrs
            } else {
                &mut instrs
            };
            let slot = match node {
                Node::Const(b) => new_slot(&mut init, f64::from_bits(*b)),
                Node::Var(index) => {
                    let dst = new_slot(&mut init, 0.0);
                    target.push(Instr::Var { dst, index: *index });
                    dst
                }
                Node::Time => {
                    let dst = new_slot(&mut init, 0.0);
                    target.push(Instr::Other(Other::Time { dst }));
                    dst
                }
                Node::Unary(UnOp::Sin | UnOp::Cos, x)
                    if let [Some(sin), Some(cos)] = trig_uses[x] =>
                {
                    let a = s(x);
                    let dst = new_slot(&mut init, 0.0);
                    target.push(Instr::SinCos { dst, a });
                    slot_of[sin.index()] = dst;
                    slot_of[cos.index()] = new_slot(&mut init, 0.0);
                    slot_of[i]
                }
                Node::Unary(op, a) => {
                    let a = s(a);
                    let dst = new_slot(&mut init, 0.0);
                    target.push(match op {
                        UnOp::Neg => Instr::Neg { dst, a },
                        _ => Instr::Other(Other::Unary { op: *op, dst, a }),
                    });
                    dst
                }
                Node::Binary(op, a, b) => {
                    let (a, b) = (s(a), s(b));
                    let dst = new_slot(&mut init, 0.0);
                    target.push(match op {
                        BinOp::Add => Instr::Add { dst, a, b },
                        BinOp::Sub => Instr::Sub { dst, a, b },
                        BinOp::Mul => Instr::Mul { dst, a, b },
                        BinOp::Div => Instr::Div { dst, a, b },
                        _ => Instr::Other(Other::Binary { op: *op, dst, a, b }),
                    });
                    dst
                }
                Node::Select(c, a, b) => {
                    let (c, a, b) = (s(c), s(a), s(b));
                    let dst = new_slot(&mut init, 0.0);
                    target.push(Instr::Select { dst, c, a, b });
                    dst
                }
                Node::Table(t, kind, a) => {
                    let arg = s(a);
                    let ti = *table_index.entry(t.0).or_insert_with(|| {
                        tables.push(Arc::clone(graph.table(*t)));
                        index(tables.len() - 1)
                    });
                    let uses = &table_uses[&(t.0, *a)];
                    if uses.len() == 1 {
                        let dst = new_slot(&mut init, 0.0);
                        target.push(Instr::Other(Other::Table {
                            table: ti,
                            kind: *kind,
                            dst,
                            a: arg,
                        }));
                        dst
                    } else {
                        // every quantity of this table at this argument, in one instruction
                        let dst = index(init.len());
                        let k = index(kinds.len());
                        for &u in uses {
                            let Node::Table(_, ku, _) = graph.node(NodeId(index(u))) else {
                                unreachable!("table uses hold table nodes")
                            };
                            kinds.push(*ku);
                            slot_of[u] = new_slot(&mut init, 0.0);
                        }
                        target.push(Instr::Other(Other::TableGroup {
                            table: ti,
                            a: arg,
                            dst,
                            k,
                            n: index(uses.len()),
                        }));
                        slot_of[i]
                    }
                }
                Node::CallOut(c, out) | Node::CallDeriv(c, out, _) => {
                    let site = graph.call(*c);
                    let f = graph.func(site.func);
                    let n_in = f.n_in();
                    let n_out = f.n_out();
                    let block = if let Some(&b) = call_block.get(c) {
                        b
                    } else {
                        let jac = call_needs_jac[c];
                        let size = call_block_size(f.as_ref(), jac);
                        let dst = index(init.len());
                        init.extend(std::iter::repeat_n(0.0, size));
                        let fi = *func_index.entry(site.func.0).or_insert_with(|| {
                            funcs.push(Arc::clone(f));
                            index(funcs.len() - 1)
                        });
                        max_call_in = max_call_in.max(n_in);
                        let args = index(call_args.len());
                        call_args.extend(site.args.iter().map(|a| slot_of[a.index()]));
                        let rows = index(call_rows.len());
                        if jac {
                            let mut mask = vec![false; n_out];
                            for &o in &deriv_rows[c] {
                                mask[o as usize] = true;
                            }
                            call_rows.extend(mask);
                        }
                        target.push(Instr::Other(Other::Call {
                            func: fi,
                            args,
                            nargs: index(site.args.len()),
                            dst,
                            jac,
                            rows,
                        }));
                        call_block.insert(*c, dst);
                        dst
                    };
                    match node {
                        Node::CallDeriv(_, _, wrt) => {
                            block + index(n_out) + out * index(n_in) + wrt
                        }
                        _ => block + out,
                    }
                }
            };
            slot_of[i] = slot;
        }
        let outputs: Vec<u32> = outputs.iter().map(|o| slot_of[o.index()]).collect();
        fuse_products(
            &mut time_instrs,
            &mut instrs,
            &call_args,
            &outputs,
            init.len(),
        );
        let schedule = |list: Vec<Instr>| {
            let items = list
                .into_iter()
                .map(|ins| ins.item(&funcs, &call_args))
                .collect();
            Program::schedule(items, init.len())
        };
        let (time_instrs, instrs) = (schedule(time_instrs), schedule(instrs));
        Self {
            time_instrs,
            instrs,
            init,
            outputs,
            tables,
            funcs,
            kinds,
            call_args,
            call_rows,
            max_call_in,
        }
    }

    /// A fresh buffer for this tape.
    pub fn buffer(&self) -> TapeBuffer {
        TapeBuffer {
            slots: {
                let mut s = self.init.clone();
                s.resize(padded_len(s.len()), 0.0);
                s
            },
            args: vec![0.0; self.max_call_in],
            time: f64::NAN,
        }
    }

    pub fn noutputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of instructions (a measure of evaluation cost).
    pub fn len(&self) -> usize {
        self.time_instrs.len() + self.instrs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of runs of one opcode (the interpreter dispatches once per run).
    pub fn runs(&self) -> usize {
        self.time_instrs.runs.len() + self.instrs.runs.len()
    }

    /// Evaluate all outputs at state `y` and time `t` into `out`.
    pub fn eval(&self, buf: &mut TapeBuffer, y: &[f64], t: f64, out: &mut [f64]) {
        self.run(buf, y, t);
        for (o, &s) in out.iter_mut().zip(&self.outputs) {
            *o = buf.slots[s as usize];
        }
    }

    /// Evaluate, then read outputs one by one with [`Tape::output`].
    pub fn run(&self, buf: &mut TapeBuffer, y: &[f64], t: f64) {
        if t.to_bits() != buf.time.to_bits() && !self.time_instrs.is_empty() {
            exec_sized(&self.time_instrs, self, buf, y, t);
            buf.time = t;
        }
        if !self.instrs.is_empty() {
            exec_sized(&self.instrs, self, buf, y, t);
        }
    }

    fn exec_in<S: Slots + ?Sized>(
        prog: &Program<Other>,
        tape: &Tape,
        v: &mut S,
        call_in: &mut [f64],
        y: &[f64],
        t: f64,
    ) {
        let (mut k1, mut k2, mut k3, mut k4, mut ko) = (0, 0, 0, 0, 0);
        // one run's operands, and the cursor moved past them
        fn take<'p, T>(ops: &'p [T], k: &mut usize, n: usize) -> &'p [T] {
            let run = &ops[*k..*k + n];
            *k += n;
            run
        }
        for &(op, n) in &prog.runs {
            let n = n as usize;
            match op {
                Op::Var => {
                    for &[d, i] in take(&prog.one, &mut k1, n) {
                        v.set(d, y[i as usize]);
                    }
                }
                Op::Neg => {
                    for &[d, a] in take(&prog.one, &mut k1, n) {
                        v.set(d, -v.get(a));
                    }
                }
                Op::SinCos => {
                    for &[d, a] in take(&prog.one, &mut k1, n) {
                        let (sin, cos) = sin_cos(v.get(a));
                        v.set(d, sin);
                        v.set(d + 1, cos);
                    }
                }
                Op::Add => {
                    for &[d, a, b] in take(&prog.two, &mut k2, n) {
                        v.set(d, v.get(a) + v.get(b));
                    }
                }
                Op::Sub => {
                    for &[d, a, b] in take(&prog.two, &mut k2, n) {
                        v.set(d, v.get(a) - v.get(b));
                    }
                }
                Op::Mul => {
                    for &[d, a, b] in take(&prog.two, &mut k2, n) {
                        v.set(d, v.get(a) * v.get(b));
                    }
                }
                Op::Div => {
                    for &[d, a, b] in take(&prog.two, &mut k2, n) {
                        v.set(d, v.get(a) / v.get(b));
                    }
                }
                Op::MulAdd => {
                    for &[d, a, b, c] in take(&prog.three, &mut k3, n) {
                        v.set(d, v.get(a) * v.get(b) + v.get(c));
                    }
                }
                Op::MulSub => {
                    for &[d, a, b, c] in take(&prog.three, &mut k3, n) {
                        v.set(d, v.get(a) * v.get(b) - v.get(c));
                    }
                }
                Op::SubMul => {
                    for &[d, a, b, c] in take(&prog.three, &mut k3, n) {
                        v.set(d, v.get(c) - v.get(a) * v.get(b));
                    }
                }
                Op::MulMulAdd => {
                    for &[d, a, b, c, e] in take(&prog.four, &mut k4, n) {
                        v.set(d, v.get(a) * v.get(b) + v.get(c) * v.get(e));
                    }
                }
                Op::MulMulSub => {
                    for &[d, a, b, c, e] in take(&prog.four, &mut k4, n) {
                        v.set(d, v.get(a) * v.get(b) - v.get(c) * v.get(e));
                    }
                }
                Op::Select => {
                    for &[d, c, a, b] in take(&prog.three, &mut k3, n) {
                        let x = if v.get(c) > 0.0 { v.get(a) } else { v.get(b) };
                        v.set(d, x);
                    }
                }
                Op::Other => {
                    for ins in take(&prog.other, &mut ko, n) {
                        Self::exec_one(ins, tape, v, call_in, t);
                    }
                }
            }
        }
    }

    /// One instruction of any kind (those of [`Op::Other`]).
    fn exec_one<S: Slots + ?Sized>(
        ins: &Other,
        tape: &Tape,
        v: &mut S,
        call_in: &mut [f64],
        t: f64,
    ) {
        match *ins {
            Other::Time { dst } => v.set(dst, t),
            Other::Unary { op, dst, a } => v.set(dst, eval_unary(op, v.get(a))),
            Other::Binary { op, dst, a, b } => {
                v.set(dst, eval_binary(op, v.get(a), v.get(b)));
            }
            Other::Table {
                table,
                kind,
                dst,
                a,
            } => v.set(dst, tape.tables[table as usize].eval(v.get(a), kind)),
            Other::TableGroup {
                table,
                a,
                dst,
                k,
                n,
            } => {
                let x = v.get(a);
                let (d, n, k) = (dst as usize, n as usize, k as usize);
                tape.tables[table as usize].eval_kinds(
                    x,
                    &tape.kinds[k..k + n],
                    &mut v.all()[d..d + n],
                );
            }
            Other::Call {
                func,
                args,
                nargs,
                dst,
                jac,
                rows,
            } => {
                let f = &tape.funcs[func as usize];
                let n_in = nargs as usize;
                let n_out = f.n_out();
                let args = &tape.call_args[args as usize..args as usize + n_in];
                for (x, a) in call_in.iter_mut().zip(args) {
                    *x = v.get(*a);
                }
                let d = dst as usize;
                let (outs, rest) = v.all()[d..].split_at_mut(n_out);
                if jac {
                    let rows = &tape.call_rows[rows as usize..rows as usize + n_out];
                    f.eval_rows(&call_in[..n_in], outs, &mut rest[..n_out * n_in], rows);
                } else {
                    f.eval(&call_in[..n_in], outs, None);
                }
            }
        }
    }

    /// Output `k` after [`Tape::run`].
    pub fn output(&self, buf: &TapeBuffer, k: usize) -> f64 {
        buf.slots[self.outputs[k] as usize]
    }
}

/// The slots of an external call's block: its outputs, and its partials if the tape reads any.
fn call_block_size(f: &dyn ExternalFn, jac: bool) -> usize {
    f.n_out() * if jac { 1 + f.n_in() } else { 1 }
}

/// The value slots as the interpreter reads and writes them.
trait Slots {
    fn get(&self, i: u32) -> f64;
    fn set(&mut self, i: u32, x: f64);
    fn all(&mut self) -> &mut [f64];
}

/// A power-of-two array, indexed through a mask: never out of bounds, so unchecked.
impl<const N: usize> Slots for [f64; N] {
    #[inline]
    fn get(&self, i: u32) -> f64 {
        self[i as usize & (N - 1)]
    }
    #[inline]
    fn set(&mut self, i: u32, x: f64) {
        self[i as usize & (N - 1)] = x;
    }
    fn all(&mut self) -> &mut [f64] {
        self
    }
}

/// Any length, with bounds checks (tapes beyond the largest fixed size).
impl Slots for [f64] {
    #[inline]
    fn get(&self, i: u32) -> f64 {
        self[i as usize]
    }
    #[inline]
    fn set(&mut self, i: u32, x: f64) {
        self[i as usize] = x;
    }
    fn all(&mut self) -> &mut [f64] {
        self
    }
}

/// The buffer lengths with a fixed-size variant of the interpreter (powers of four: a buffer
/// is at most four times its tape's slot count, and few variants are compiled), and the
/// dispatch to them. The interpreter indexes a fixed-size array through a mask, which the
/// compiler knows stays in bounds, so no operand pays a bounds check (every slot index is
/// below the tape's slot count, so the mask changes none).
macro_rules! fixed_lengths {
    ($($n:literal)*) => {
        const FIXED_LENGTHS: &[usize] = &[$($n),*];

        fn exec_sized(prog: &Program<Other>, tape: &Tape, buf: &mut TapeBuffer, y: &[f64], t: f64) {
            let args = &mut buf.args;
            match buf.slots.len() {
                $($n => {
                    let v: &mut [f64; $n] =
                        (&mut buf.slots[..]).try_into().expect("the length matched");
                    Tape::exec_in(prog, tape, v, args, y, t);
                })*
                _ => Tape::exec_in(prog, tape, &mut buf.slots[..], args, y, t),
            }
        }
    };
}
fixed_lengths!(256 1024 4096 16384 65536 262144 1048576 4194304 16777216);

/// The buffer length of a tape with `n` slots: the fixed length at or above it (beyond the
/// largest, `n` itself, evaluated with bounds checks).
fn padded_len(n: usize) -> usize {
    FIXED_LENGTHS.iter().copied().find(|&l| l >= n).unwrap_or(n)
}

impl Instr {
    /// The instruction as the scheduler of runs sees it.
    fn item(self, funcs: &[Arc<dyn ExternalFn>], call_args: &[u32]) -> Item<Other> {
        let (r, nr) = self.reads();
        let mut reads = r[..nr].to_vec();
        let arith = |op: Op, operands: [u32; 5], dst: u32| Item {
            op,
            operands,
            other: None,
            reads: r[..nr].to_vec(),
            writes: dst..dst + 1,
        };
        match self {
            Instr::Var { dst, index } => arith(Op::Var, [dst, index, 0, 0, 0], dst),
            Instr::Neg { dst, a } => arith(Op::Neg, [dst, a, 0, 0, 0], dst),
            Instr::SinCos { dst, a } => Item {
                writes: dst..dst + 2,
                ..arith(Op::SinCos, [dst, a, 0, 0, 0], dst)
            },
            Instr::Add { dst, a, b } => arith(Op::Add, [dst, a, b, 0, 0], dst),
            Instr::Sub { dst, a, b } => arith(Op::Sub, [dst, a, b, 0, 0], dst),
            Instr::Mul { dst, a, b } => arith(Op::Mul, [dst, a, b, 0, 0], dst),
            Instr::Div { dst, a, b } => arith(Op::Div, [dst, a, b, 0, 0], dst),
            Instr::MulAdd { dst, a, b, c } => arith(Op::MulAdd, [dst, a, b, c, 0], dst),
            Instr::MulSub { dst, a, b, c } => arith(Op::MulSub, [dst, a, b, c, 0], dst),
            Instr::SubMul { dst, a, b, c } => arith(Op::SubMul, [dst, a, b, c, 0], dst),
            Instr::Select { dst, c, a, b } => arith(Op::Select, [dst, c, a, b, 0], dst),
            Instr::MulMulAdd { dst, a, b, c, d } => arith(Op::MulMulAdd, [dst, a, b, c, d], dst),
            Instr::MulMulSub { dst, a, b, c, d } => arith(Op::MulMulSub, [dst, a, b, c, d], dst),
            Instr::Other(o) => {
                let (dst, size) = match o {
                    Other::Time { dst }
                    | Other::Unary { dst, .. }
                    | Other::Binary { dst, .. }
                    | Other::Table { dst, .. } => (dst, 1),
                    Other::TableGroup { dst, n, .. } => (dst, n),
                    Other::Call {
                        func,
                        args,
                        nargs,
                        dst,
                        jac,
                        ..
                    } => {
                        let size = call_block_size(funcs[func as usize].as_ref(), jac);
                        reads.extend_from_slice(&call_args[args as usize..(args + nargs) as usize]);
                        (dst, u32::try_from(size).expect("call block fits u32"))
                    }
                };
                Item {
                    op: Op::Other,
                    operands: [0; 5],
                    other: Some(o),
                    reads,
                    writes: dst..dst + size,
                }
            }
        }
    }

    /// The slots this instruction reads (call arguments are in the tape's side array).
    fn reads(&self) -> ([u32; 4], usize) {
        match *self {
            Instr::Var { .. } | Instr::Other(Other::Time { .. } | Other::Call { .. }) => {
                ([0; 4], 0)
            }
            Instr::Neg { a, .. }
            | Instr::SinCos { a, .. }
            | Instr::Other(
                Other::Unary { a, .. } | Other::Table { a, .. } | Other::TableGroup { a, .. },
            ) => ([a, 0, 0, 0], 1),
            Instr::Add { a, b, .. }
            | Instr::Sub { a, b, .. }
            | Instr::Mul { a, b, .. }
            | Instr::Div { a, b, .. }
            | Instr::Other(Other::Binary { a, b, .. }) => ([a, b, 0, 0], 2),
            Instr::MulAdd { a, b, c, .. }
            | Instr::MulSub { a, b, c, .. }
            | Instr::SubMul { a, b, c, .. } => ([a, b, c, 0], 3),
            Instr::Select { c, a, b, .. } => ([c, a, b, 0], 3),
            Instr::MulMulAdd { a, b, c, d, .. } | Instr::MulMulSub { a, b, c, d, .. } => {
                ([a, b, c, d], 4)
            }
        }
    }
}

/// Fuse every product whose only use is a sum or difference into that instruction.
fn fuse_products(
    time_instrs: &mut Vec<Instr>,
    instrs: &mut Vec<Instr>,
    call_args: &[u32],
    outputs: &[u32],
    nslots: usize,
) {
    let mut uses = vec![0u32; nslots];
    for ins in time_instrs.iter().chain(instrs.iter()) {
        let (r, n) = ins.reads();
        for &x in &r[..n] {
            uses[x as usize] += 1;
        }
    }
    for &x in call_args.iter().chain(outputs) {
        uses[x as usize] += 1;
    }
    // the single-use products, by the slot they write
    let mut product: std::collections::HashMap<u32, (u32, u32)> = std::collections::HashMap::new();
    for ins in time_instrs.iter().chain(instrs.iter()) {
        if let Instr::Mul { dst, a, b } = *ins
            && uses[dst as usize] == 1
        {
            product.insert(dst, (a, b));
        }
    }
    // A sum in the time-only prefix reads only prefix slots, so it never takes a product from
    // after the prefix; a sum after it may take one from the prefix (the prefix runs first).
    let mut fused = std::collections::HashSet::new();
    for ins in time_instrs.iter_mut().chain(instrs.iter_mut()) {
        let both = match *ins {
            Instr::Add { a, b, .. } | Instr::Sub { a, b, .. } => {
                a != b && product.contains_key(&a) && product.contains_key(&b)
            }
            _ => false,
        };
        // the single-use product written to slot x, taken (it has no other use)
        let mut take = |x: u32| -> Option<(u32, u32)> {
            let pq = product.remove(&x)?;
            fused.insert(x);
            Some(pq)
        };
        let new = match *ins {
            // both terms products: one instruction for the two and their sum
            Instr::Add { dst, a, b } | Instr::Sub { dst, a, b } if both => {
                let ((a, b), (c, d)) = (take(a).unwrap_or_default(), take(b).unwrap_or_default());
                Some(if matches!(*ins, Instr::Add { .. }) {
                    Instr::MulMulAdd { dst, a, b, c, d }
                } else {
                    Instr::MulMulSub { dst, a, b, c, d }
                })
            }
            Instr::Add { dst, a, b } => take(a)
                .map(|(p, q)| (p, q, b))
                .or_else(|| take(b).map(|(p, q)| (p, q, a)))
                .map(|(a, b, c)| Instr::MulAdd { dst, a, b, c }),
            Instr::Sub { dst, a, b } => take(a)
                .map(|(a, q)| Instr::MulSub { dst, a, b: q, c: b })
                .or_else(|| {
                    take(b).map(|(p, q)| Instr::SubMul {
                        dst,
                        a: p,
                        b: q,
                        c: a,
                    })
                }),
            _ => None,
        };
        if let Some(n) = new {
            *ins = n;
        }
    }
    for list in [time_instrs, instrs] {
        list.retain(|i| !matches!(*i, Instr::Mul { dst, .. } if fused.contains(&dst)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tape_matches_graph_evaluation() {
        let mut g = Graph::new();
        let x = g.var(0);
        let y = g.var(2);
        let t = g.time();
        let s = g.unary(UnOp::Sin, t);
        let a = g.mul(x, s);
        let b = g.binary(BinOp::Max, a, y);
        let c = g.select(a, b, x);
        let k = g.constant(4.0);
        // products used once, in sums and differences (fused), one of them of time alone
        let xy = g.mul(x, y);
        let fused_add = g.add(t, xy);
        let ys = g.mul(y, s);
        let fused_sub = g.sub(k, ys);
        let st = g.mul(s, t);
        let fused_time = g.sub(st, x);
        let outs = [c, b, k, x, fused_add, fused_sub, fused_time];
        let tape = Tape::new(&g, &outs);
        // x, y, t, sin, a, b, c and the three fused sums: the products x·y, y·s, s·t are gone
        assert_eq!(tape.len(), 10);
        let mut buf = tape.buffer();
        let mut out = [0.0; 7];
        // the third point repeats the second's time (time-only slots reused), the fourth
        // goes back to the first's
        for (yy, tt) in [
            ([1.0, 9.0, 0.2], 0.5),
            ([-1.0, 0.0, -3.0], 2.0),
            ([2.0, 1.0, 0.5], 2.0),
            ([0.3, 1.0, -0.5], 0.5),
        ] {
            tape.eval(&mut buf, &yy, tt, &mut out);
            for (o, n) in out.iter().zip(outs) {
                assert_eq!(*o, g.eval(n, &yy, tt));
            }
        }
    }

    /// A sine and a cosine of one argument become one instruction, two single-use products
    /// in a sum or a difference one more each; the values stay the graph's to the bit, in a
    /// fixed-length buffer (masked indices) and in one of any length (checked indices).
    #[test]
    fn fused_instructions_keep_the_graph_values() {
        let mut g = Graph::new();
        let (x, y, z) = (g.var(0), g.var(1), g.var(2));
        let (s, c) = (g.unary(UnOp::Sin, x), g.unary(UnOp::Cos, x));
        let (p1, p2) = (g.mul(s, y), g.mul(c, z));
        let cross = g.sub(p1, p2);
        let (q1, q2) = (g.mul(c, y), g.mul(s, z));
        let dot = g.add(q1, q2);
        let outs = [s, c, cross, dot];
        let tape = Tape::new(&g, &outs);
        // x, y, z, one sine–cosine, two fused sums
        assert_eq!(tape.len(), 6);
        let mut fixed = tape.buffer();
        assert!(FIXED_LENGTHS.contains(&fixed.slots.len()));
        let mut checked = TapeBuffer {
            slots: tape.init.clone(),
            args: vec![0.0; tape.max_call_in],
            time: f64::NAN,
        };
        assert!(!FIXED_LENGTHS.contains(&checked.slots.len()));
        let mut out = [0.0; 4];
        // the sine's series and the library's range
        for yy in [[0.01, 2.0, -3.0], [1.3, -0.5, 0.25], [-0.06, 1e-3, 7.0]] {
            for buf in [&mut fixed, &mut checked] {
                tape.eval(buf, &yy, 0.0, &mut out);
                for (o, n) in out.iter().zip(outs) {
                    assert_eq!(o.to_bits(), g.eval(n, &yy, 0.0).to_bits());
                }
            }
        }
    }
}
