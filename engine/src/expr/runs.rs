//! A tape's instructions as runs of one opcode each.
//!
//! The interpreter's cost per instruction is mostly its dispatch: reading the opcode and
//! jumping to its code. A [`Program`] orders the instructions (any order their dependencies
//! allow) so that long runs share one opcode, and keeps the operands of the arithmetic
//! opcodes in plain arrays: the interpreter dispatches once per run and loops over the run's
//! operands. Every instruction computes what it computed in the original order, with the
//! same roundings, so the values are the same to the bit.

use std::collections::VecDeque;

/// The opcode of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Op {
    /// `v[d] = y[i]`, operands `[d, i]`.
    Var,
    /// `v[d] = −v[a]`, operands `[d, a]`.
    Neg,
    /// `v[d], v[d + 1] = sin v[a], cos v[a]`, operands `[d, a]`.
    SinCos,
    /// Operands `[d, a, b]`.
    Add,
    Sub,
    Mul,
    Div,
    /// Operands `[d, a, b, c]`: `a·b + c`, `a·b − c`, `c − a·b`.
    MulAdd,
    MulSub,
    SubMul,
    /// Operands `[d, a, b, c, e]`: `a·b + c·e`, `a·b − c·e`.
    MulMulAdd,
    MulMulSub,
    /// `v[d] = if v[c] > 0 { v[a] } else { v[b] }`, operands `[d, c, a, b]`.
    Select,
    /// Instructions of any other kind (tables, external calls, rarer functions), each
    /// dispatched on its own.
    Other,
}

const NOPS: usize = 14;

impl Op {
    fn index(self) -> usize {
        self as usize
    }
}

/// How the scheduler sees one instruction: its opcode and operands, the slots it reads
/// and the slots it writes.
#[derive(Debug, Clone)]
pub(super) struct Item<I> {
    pub op: Op,
    /// The operands of an arithmetic opcode (unused entries zero), or the instruction itself
    /// for [`Op::Other`].
    pub operands: [u32; 5],
    pub other: Option<I>,
    pub reads: Vec<u32>,
    pub writes: std::ops::Range<u32>,
}

/// Instructions as runs of one opcode, operands by arity.
#[derive(Debug, Clone)]
pub(super) struct Program<I> {
    pub runs: Vec<(Op, u32)>,
    pub one: Vec<[u32; 2]>,
    pub two: Vec<[u32; 3]>,
    pub three: Vec<[u32; 4]>,
    pub four: Vec<[u32; 5]>,
    pub other: Vec<I>,
}

impl<I> Default for Program<I> {
    fn default() -> Self {
        Self {
            runs: Vec::new(),
            one: Vec::new(),
            two: Vec::new(),
            three: Vec::new(),
            four: Vec::new(),
            other: Vec::new(),
        }
    }
}

impl<I> Program<I> {
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.one.len() + self.two.len() + self.three.len() + self.four.len() + self.other.len()
    }

    /// Schedule `items` (given in an order their dependencies allow; a slot no item writes
    /// is an input) into runs: list scheduling that goes on with the current opcode while an
    /// instruction of it is ready, and otherwise starts the opcode with the most ready.
    pub fn schedule(items: Vec<Item<I>>, nslots: usize) -> Self {
        let n = items.len();
        let mut writer = vec![u32::MAX; nslots];
        for (i, it) in items.iter().enumerate() {
            let i = u32::try_from(i).expect("instruction count fits u32");
            for s in it.writes.clone() {
                writer[s as usize] = i;
            }
        }
        let mut pending = vec![0u32; n];
        let mut users: Vec<Vec<u32>> = vec![Vec::new(); n];
        for (i, it) in items.iter().enumerate() {
            let mut deps: Vec<u32> = it
                .reads
                .iter()
                .map(|&s| writer[s as usize])
                .filter(|&w| w != u32::MAX)
                .collect();
            deps.sort_unstable();
            deps.dedup();
            pending[i] = u32::try_from(deps.len()).expect("fits u32");
            for w in deps {
                users[w as usize].push(u32::try_from(i).expect("fits u32"));
            }
        }
        let mut ready: Vec<VecDeque<u32>> = vec![VecDeque::new(); NOPS];
        for (i, it) in items.iter().enumerate() {
            if pending[i] == 0 {
                ready[it.op.index()].push_back(u32::try_from(i).expect("fits u32"));
            }
        }
        let mut items: Vec<Option<Item<I>>> = items.into_iter().map(Some).collect();
        let mut prog = Self::default();
        let mut current: Option<usize> = None;
        for _ in 0..n {
            let op = match current {
                Some(c) if !ready[c].is_empty() => c,
                _ => {
                    let c = (0..NOPS)
                        .max_by_key(|&c| (ready[c].len(), std::cmp::Reverse(c)))
                        .expect("there are opcodes");
                    current = Some(c);
                    c
                }
            };
            let i = ready[op]
                .pop_front()
                .expect("a dependency-free instruction is ready");
            let it = items[i as usize].take().expect("scheduled once");
            match prog.runs.last_mut() {
                Some((o, k)) if *o == it.op => *k += 1,
                _ => prog.runs.push((it.op, 1)),
            }
            let [a, b, c, d, e] = it.operands;
            match it.op {
                Op::Var | Op::Neg | Op::SinCos => prog.one.push([a, b]),
                Op::Add | Op::Sub | Op::Mul | Op::Div => prog.two.push([a, b, c]),
                Op::MulAdd | Op::MulSub | Op::SubMul | Op::Select => {
                    prog.three.push([a, b, c, d]);
                }
                Op::MulMulAdd | Op::MulMulSub => prog.four.push([a, b, c, d, e]),
                Op::Other => prog.other.push(it.other.expect("an other instruction")),
            }
            for &u in &users[i as usize] {
                pending[u as usize] -= 1;
                if pending[u as usize] == 0 {
                    let uop = items[u as usize].as_ref().expect("not yet scheduled").op;
                    ready[uop.index()].push_back(u);
                }
            }
        }
        prog
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(op: Op, operands: [u32; 5], reads: &[u32], dst: u32) -> Item<()> {
        Item {
            op,
            operands,
            other: None,
            reads: reads.to_vec(),
            writes: dst..dst + 1,
        }
    }

    /// Independent instructions of one opcode end up in one run, and every instruction
    /// comes after those it reads from.
    #[test]
    fn runs_group_opcodes_and_keep_dependencies() {
        // slots 0, 1 inputs; 2 = 0+1, 3 = 0·1, 4 = 0+0, 5 = 2·3, 6 = 4+5
        let items = vec![
            item(Op::Add, [2, 0, 1, 0, 0], &[0, 1], 2),
            item(Op::Mul, [3, 0, 1, 0, 0], &[0, 1], 3),
            item(Op::Add, [4, 0, 0, 0, 0], &[0, 0], 4),
            item(Op::Mul, [5, 2, 3, 0, 0], &[2, 3], 5),
            item(Op::Add, [6, 4, 5, 0, 0], &[4, 5], 6),
        ];
        let p = Program::schedule(items, 7);
        assert_eq!(p.runs, vec![(Op::Add, 2), (Op::Mul, 2), (Op::Add, 1)]);
        let order: Vec<u32> = p.two.iter().map(|o| o[0]).collect();
        assert_eq!(order, vec![2, 4, 3, 5, 6]);
        assert_eq!(p.len(), 5);
    }
}
