//! Printing graph nodes as readable infix expressions.
//!
//! Sub-expressions used more than once are printed once as numbered temporaries
//! (`_1 = …`), so printing stays linear in the size of the DAG.

use std::collections::HashMap;
use std::fmt::Write as _;

use super::graph::{BinOp, Graph, Node, NodeId, TableKind, UnOp};

/// Prints nodes of one graph, sharing temporaries across calls.
pub struct Printer<'a> {
    g: &'a Graph,
    var_name: &'a dyn Fn(u32) -> String,
    uses: HashMap<NodeId, usize>,
    temps: HashMap<NodeId, usize>,
    /// Temporaries defined so far, in order.
    pub definitions: Vec<String>,
}

impl std::fmt::Debug for Printer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Printer")
            .field("temps", &self.temps.len())
            .finish_non_exhaustive()
    }
}

fn fmt_const(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.6e}");
        // prefer plain notation for moderate values
        if (1e-3..1e6).contains(&v.abs()) {
            let p = format!("{v:.6}");
            p.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

impl<'a> Printer<'a> {
    /// A printer for the given roots (used to count shared sub-expressions).
    pub fn new(g: &'a Graph, roots: &[NodeId], var_name: &'a dyn Fn(u32) -> String) -> Self {
        let mut uses: HashMap<NodeId, usize> = HashMap::new();
        let mut stack: Vec<NodeId> = roots.to_vec();
        let mut seen = std::collections::HashSet::new();
        while let Some(n) = stack.pop() {
            for c in children(g, n) {
                *uses.entry(c).or_default() += 1;
                if seen.insert(c) {
                    stack.push(c);
                }
            }
        }
        Self {
            g,
            var_name,
            uses,
            temps: HashMap::new(),
            definitions: Vec::new(),
        }
    }

    /// The infix text of a node.
    pub fn print(&mut self, n: NodeId) -> String {
        self.expr(n, true)
    }

    fn trivial(&self, n: NodeId) -> bool {
        matches!(self.g.node(n), Node::Const(_) | Node::Var(_) | Node::Time)
            || matches!(self.g.node(n), Node::Unary(UnOp::Neg, a) if matches!(self.g.node(*a), Node::Var(_) | Node::Const(_)))
    }

    fn expr(&mut self, n: NodeId, root: bool) -> String {
        if !root && !self.trivial(n) && self.uses.get(&n).copied().unwrap_or(0) > 1 {
            if let Some(k) = self.temps.get(&n) {
                return format!("_{k}");
            }
            let body = self.expr(n, true);
            let k = self.temps.len() + 1;
            self.temps.insert(n, k);
            self.definitions.push(format!("_{k} = {body}"));
            return format!("_{k}");
        }
        let g = self.g;
        match g.node(n).clone() {
            Node::Const(b) => fmt_const(f64::from_bits(b)),
            Node::Var(i) => (self.var_name)(i),
            Node::Time => "t".into(),
            Node::Unary(op, a) => {
                let x = self.expr(a, false);
                match op {
                    UnOp::Neg => format!("-{}", self.paren(a, &x)),
                    _ => format!("{}({x})", unary_name(op)),
                }
            }
            Node::Binary(op, a, b) => {
                let x = self.expr(a, false);
                let y = self.expr(b, false);
                match op {
                    BinOp::Add => format!("{x} + {y}"),
                    BinOp::Sub => format!("{x} - {}", self.paren(b, &y)),
                    BinOp::Mul => format!("{} * {}", self.paren(a, &x), self.paren(b, &y)),
                    BinOp::Div => format!("{} / {}", self.paren(a, &x), self.paren_div(b, &y)),
                    BinOp::Pow => format!("{}^{}", self.paren_div(a, &x), self.paren_div(b, &y)),
                    BinOp::Atan2 => format!("atan2({x}, {y})"),
                    BinOp::Min => format!("min({x}, {y})"),
                    BinOp::Max => format!("max({x}, {y})"),
                    BinOp::Lt => format!("({x} < {y})"),
                    BinOp::Le => format!("({x} <= {y})"),
                    BinOp::Gt => format!("({x} > {y})"),
                    BinOp::Ge => format!("({x} >= {y})"),
                    BinOp::Eq => format!("({x} == {y})"),
                    BinOp::Ne => format!("({x} != {y})"),
                }
            }
            Node::Select(c, a, b) => {
                let (c, a, b) = (
                    self.expr(c, false),
                    self.expr(a, false),
                    self.expr(b, false),
                );
                format!("if({c} > 0, {a}, {b})")
            }
            Node::Table(t, k, a) => {
                let x = self.expr(a, false);
                let name = g.table(t).name().to_string();
                match k {
                    TableKind::Value => format!("{name}({x})"),
                    TableKind::D1 => format!("{name}'({x})"),
                    TableKind::D2 => format!("{name}''({x})"),
                    TableKind::D3 => format!("{name}'''({x})"),
                    TableKind::Integral => format!("∫{name}({x})"),
                }
            }
            Node::CallOut(c, o) => {
                let site = g.call(c).clone();
                let args: Vec<String> = site.args.iter().map(|a| self.expr(*a, false)).collect();
                let f = g.func(site.func);
                format!(
                    "{}({})",
                    output_label(f.as_ref(), o as usize),
                    args.join(", ")
                )
            }
            Node::CallDeriv(c, o, w) => {
                let site = g.call(c).clone();
                let args: Vec<String> = site.args.iter().map(|a| self.expr(*a, false)).collect();
                let f = g.func(site.func);
                let wrt = f.input_name(w as usize).unwrap_or_else(|| format!("x{w}"));
                format!(
                    "∂{}/∂{wrt}({})",
                    output_label(f.as_ref(), o as usize),
                    args.join(", ")
                )
            }
        }
    }

    fn paren(&self, n: NodeId, s: &str) -> String {
        match self.g.node(n) {
            Node::Binary(BinOp::Add | BinOp::Sub, ..) if !self.temps.contains_key(&n) => {
                format!("({s})")
            }
            _ => s.to_string(),
        }
    }

    fn paren_div(&self, n: NodeId, s: &str) -> String {
        match self.g.node(n) {
            Node::Binary(BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Pow, ..)
                if !self.temps.contains_key(&n) =>
            {
                format!("({s})")
            }
            Node::Const(b) if f64::from_bits(*b) < 0.0 => format!("({s})"),
            _ => s.to_string(),
        }
    }
}

fn unary_name(op: UnOp) -> &'static str {
    match op {
        UnOp::Neg => "-",
        UnOp::Sqrt => "sqrt",
        UnOp::Exp => "exp",
        UnOp::Ln => "ln",
        UnOp::Sin => "sin",
        UnOp::Cos => "cos",
        UnOp::Tan => "tan",
        UnOp::Asin => "asin",
        UnOp::Acos => "acos",
        UnOp::Atan => "atan",
        UnOp::Sinh => "sinh",
        UnOp::Cosh => "cosh",
        UnOp::Tanh => "tanh",
        UnOp::Abs => "abs",
        UnOp::Sign => "sign",
        UnOp::Step => "step",
    }
}

fn children(g: &Graph, n: NodeId) -> Vec<NodeId> {
    match g.node(n) {
        Node::Const(_) | Node::Var(_) | Node::Time => vec![],
        Node::Unary(_, a) | Node::Table(_, _, a) => vec![*a],
        Node::Binary(_, a, b) => vec![*a, *b],
        Node::Select(c, a, b) => vec![*c, *a, *b],
        Node::CallOut(c, _) | Node::CallDeriv(c, _, _) => g.call(*c).args.clone(),
    }
}

/// Print several named equations, with shared temporaries listed first.
pub fn print_equations(
    g: &Graph,
    equations: &[(String, NodeId)],
    var_name: &dyn Fn(u32) -> String,
) -> String {
    let roots: Vec<NodeId> = equations.iter().map(|(_, n)| *n).collect();
    let mut p = Printer::new(g, &roots, var_name);
    let bodies: Vec<String> = equations.iter().map(|(_, n)| p.print(*n)).collect();
    let mut s = String::new();
    for d in &p.definitions {
        let _ = writeln!(s, "  {d}");
    }
    if !p.definitions.is_empty() {
        s.push('\n');
    }
    for ((name, _), b) in equations.iter().zip(bodies) {
        let _ = writeln!(s, "  {name} = {b}");
    }
    s
}

/// `name.output` when the function names its outputs, else `name[k]`.
fn output_label(f: &dyn super::ExternalFn, k: usize) -> String {
    match f.output_name(k) {
        Some(o) => format!("{}.{o}", f.name()),
        None => format!("{}[{k}]", f.name()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prints_infix_with_shared_temporaries() {
        let mut g = Graph::new();
        let x = g.var(0);
        let y = g.var(1);
        let s = g.add(x, y);
        let c = g.unary(UnOp::Sin, s);
        let two = g.constant(2.0);
        let e1 = g.mul(two, c);
        let e2 = g.sub(c, x);
        let names = |i: u32| ["x", "y"][i as usize].to_string();
        let text = print_equations(&g, &[("a".into(), e1), ("b".into(), e2)], &names);
        assert!(text.contains("_1 = sin(x + y)"), "{text}");
        assert!(text.contains("a = 2 * _1"), "{text}");
        assert!(text.contains("b = _1 - x"), "{text}");
    }
}
