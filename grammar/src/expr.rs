//! The expression language: a pest grammar (`expr.pest`) and its typed AST.
//!
//! Expressions are arithmetic over numbers, identifiers (parameters, variables such as `t`,
//! `d`, `v`) and function calls, with comparisons yielding 1 or 0. The parser only checks
//! syntax; which names and functions exist is decided by the engine when it lowers the AST.

use std::fmt;

use pest::Parser;
use pest::iterators::Pair;
use pest_derive::Parser;

#[derive(Parser)]
#[grammar = "expr.pest"]
struct ExprParser;

/// A node of the expression AST with the byte span `[start, end)` of its source text.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: (usize, usize),
}

/// Binary arithmetic operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

/// Comparison operators (the result is 1.0 when true, 0.0 when false).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompareOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

/// The kinds of expression nodes.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    Number(f64),
    Identifier(String),
    Neg(Box<Expr>),
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    Compare(CompareOp, Box<Expr>, Box<Expr>),
    Call(String, Vec<Expr>),
}

/// A syntax error with the byte offset where it was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// Byte offset into the parsed text.
    pub offset: usize,
    /// What went wrong, in words (e.g. "expected a number, a name or '('").
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for ParseError {}

fn rule_name(r: Rule) -> &'static str {
    match r {
        Rule::number => "a number",
        Rule::identifier | Rule::call => "a name",
        Rule::cmp_op => "a comparison",
        Rule::add_op => "'+' or '-'",
        Rule::mul_op => "'*' or '/'",
        Rule::neg => "'-'",
        Rule::EOI => "end of expression",
        Rule::comparison | Rule::sum | Rule::product | Rule::unary | Rule::power => "an operand",
        _ => "an expression",
    }
}

/// Parse an expression. Spans in the AST are byte offsets into `text`.
pub fn parse_expression(text: &str) -> Result<Expr, ParseError> {
    if text.trim().is_empty() {
        return Err(ParseError {
            offset: 0,
            message: "empty expression".into(),
        });
    }
    let mut pairs = ExprParser::parse(Rule::expression, text).map_err(|e| {
        let offset = match e.location {
            pest::error::InputLocation::Pos(p) | pest::error::InputLocation::Span((p, _)) => p,
        };
        let message = match &e.variant {
            pest::error::ErrorVariant::ParsingError { positives, .. } => {
                let mut names: Vec<&str> = positives.iter().copied().map(rule_name).collect();
                names.sort_unstable();
                names.dedup();
                let found = text[offset..]
                    .chars()
                    .next()
                    .map_or_else(|| "end of text".to_string(), |c| format!("'{c}'"));
                if names.is_empty() {
                    format!("unexpected {found}")
                } else {
                    format!("expected {}, found {found}", names.join(" or "))
                }
            }
            // pest's own guard against deep recursion (brackets nested thousands deep)
            pest::error::ErrorVariant::CustomError { message } if message.contains("limit") => {
                format!("expression nested deeper than the parser allows ({message})")
            }
            pest::error::ErrorVariant::CustomError { message } => message.clone(),
        };
        ParseError { offset, message }
    })?;
    let expression = pairs.next().expect("grammar yields one expression");
    let comparison = expression
        .into_inner()
        .next()
        .expect("expression holds a comparison");
    build(comparison)
}

fn span_of(p: &Pair<'_, Rule>) -> (usize, usize) {
    let s = p.as_span();
    (s.start(), s.end())
}

/// The deepest expression tree accepted: far beyond any force law, and shallow enough that
/// the recursive passes over the tree (lowering, printing, dropping) stay within the stack.
pub const MAX_DEPTH: usize = 500;

fn too_deep(span: (usize, usize)) -> ParseError {
    ParseError {
        offset: span.0,
        message: format!("expression nested deeper than {MAX_DEPTH} levels"),
    }
}

/// A node whose children are `depth` deep, refused beyond [`MAX_DEPTH`].
fn node(kind: ExprKind, span: (usize, usize), depth: usize) -> Result<(Expr, usize), ParseError> {
    if depth + 1 > MAX_DEPTH {
        return Err(too_deep(span));
    }
    Ok((Expr { kind, span }, depth + 1))
}

fn build(pair: Pair<'_, Rule>) -> Result<Expr, ParseError> {
    build_node(pair).map(|(e, _)| e)
}

/// The tree of `pair` and its depth.
fn build_node(pair: Pair<'_, Rule>) -> Result<(Expr, usize), ParseError> {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::comparison => {
            let mut inner = pair.into_inner();
            let (lhs, dl) = build_node(inner.next().expect("comparison has a lhs"))?;
            match inner.next() {
                None => Ok((lhs, dl)),
                Some(op) => {
                    let op = match op.as_str() {
                        "<" => CompareOp::Lt,
                        "<=" => CompareOp::Le,
                        ">" => CompareOp::Gt,
                        ">=" => CompareOp::Ge,
                        "==" => CompareOp::Eq,
                        _ => CompareOp::Ne,
                    };
                    let (rhs, dr) = build_node(inner.next().expect("comparison has a rhs"))?;
                    node(
                        ExprKind::Compare(op, Box::new(lhs), Box::new(rhs)),
                        span,
                        dl.max(dr),
                    )
                }
            }
        }
        Rule::sum | Rule::product => {
            let mut inner = pair.into_inner();
            let (mut acc, mut depth) = build_node(inner.next().expect("operand"))?;
            while let Some(op) = inner.next() {
                let (rhs, dr) = build_node(inner.next().expect("operand after operator"))?;
                let op = match op.as_str() {
                    "+" => BinaryOp::Add,
                    "-" => BinaryOp::Sub,
                    "*" => BinaryOp::Mul,
                    _ => BinaryOp::Div,
                };
                let s = (acc.span.0, rhs.span.1);
                (acc, depth) = node(
                    ExprKind::Binary(op, Box::new(acc), Box::new(rhs)),
                    s,
                    depth.max(dr),
                )?;
            }
            Ok((acc, depth))
        }
        Rule::unary => {
            let mut negs = 0usize;
            let mut operand = None;
            for p in pair.into_inner() {
                if p.as_rule() == Rule::neg {
                    negs += 1;
                } else {
                    operand = Some(build_node(p)?);
                }
            }
            let (e, depth) = operand.expect("unary has an operand");
            // negation is exact, so --x is x: an even run of signs is none, an odd one is one
            if negs.is_multiple_of(2) {
                Ok((e, depth))
            } else {
                node(ExprKind::Neg(Box::new(e)), span, depth)
            }
        }
        Rule::power => {
            let mut inner = pair.into_inner();
            let (base, db) = build_node(inner.next().expect("power has a base"))?;
            match inner.next() {
                None => Ok((base, db)),
                Some(exp) => {
                    let (exp, de) = build_node(exp)?;
                    node(
                        ExprKind::Binary(BinaryOp::Pow, Box::new(base), Box::new(exp)),
                        span,
                        db.max(de),
                    )
                }
            }
        }
        Rule::number => {
            let v: f64 = pair.as_str().parse().map_err(|_| ParseError {
                offset: span.0,
                message: format!("'{}' is not a valid number", pair.as_str()),
            })?;
            node(ExprKind::Number(v), span, 0)
        }
        Rule::identifier => node(ExprKind::Identifier(pair.as_str().to_string()), span, 0),
        Rule::call => {
            let mut inner = pair.into_inner();
            let name = inner.next().expect("call has a name").as_str().to_string();
            let mut args = Vec::new();
            let mut depth = 0;
            for a in inner {
                let (e, d) = build_node(a)?;
                depth = depth.max(d);
                args.push(e);
            }
            node(ExprKind::Call(name, args), span, depth)
        }
        r => unreachable!("rule {r:?} is not an expression node"),
    }
}

impl Expr {
    /// Visit every identifier in the expression (not function names).
    pub fn identifiers<'a>(&'a self, out: &mut Vec<(&'a str, (usize, usize))>) {
        match &self.kind {
            ExprKind::Number(_) => {}
            ExprKind::Identifier(n) => out.push((n, self.span)),
            ExprKind::Neg(a) => a.identifiers(out),
            ExprKind::Binary(_, a, b) | ExprKind::Compare(_, a, b) => {
                a.identifiers(out);
                b.identifiers(out);
            }
            ExprKind::Call(_, args) => args.iter().for_each(|a| a.identifiers(out)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(e: &Expr) -> f64 {
        match &e.kind {
            ExprKind::Number(v) => *v,
            ExprKind::Identifier(n) => match n.as_str() {
                "a" => 2.0,
                "b.c" => 10.0,
                _ => panic!("unknown {n}"),
            },
            ExprKind::Neg(a) => -eval(a),
            ExprKind::Binary(op, a, b) => {
                let (a, b) = (eval(a), eval(b));
                match op {
                    BinaryOp::Add => a + b,
                    BinaryOp::Sub => a - b,
                    BinaryOp::Mul => a * b,
                    BinaryOp::Div => a / b,
                    BinaryOp::Pow => a.powf(b),
                }
            }
            ExprKind::Compare(op, a, b) => {
                let (a, b) = (eval(a), eval(b));
                f64::from(u8::from(match op {
                    CompareOp::Lt => a < b,
                    CompareOp::Le => a <= b,
                    CompareOp::Gt => a > b,
                    CompareOp::Ge => a >= b,
                    CompareOp::Eq => a == b,
                    CompareOp::Ne => a != b,
                }))
            }
            ExprKind::Call(f, args) => match f.as_str() {
                "max" => eval(&args[0]).max(eval(&args[1])),
                _ => panic!("unknown fn"),
            },
        }
    }

    #[test]
    fn precedence_and_associativity() {
        let cases = [
            ("1 + 2 * 3", 7.0),
            ("(1 + 2) * 3", 9.0),
            ("2 ^ 3 ^ 2", 512.0),
            ("-2 ^ 2", -4.0),
            ("2 ^ -1", 0.5),
            ("10 - 4 - 3", 3.0),
            ("8 / 4 / 2", 1.0),
            ("1.22e6", 1.22e6),
            (".5 + 1.", 1.5),
            ("2 * a + b.c", 14.0),
            ("max(a, 3) * 2", 6.0),
            ("a > 1", 1.0),
            ("a <= 1", 0.0),
            ("--a", 2.0),
        ];
        for (text, want) in cases {
            let e = parse_expression(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(eval(&e), want, "{text}");
        }
    }

    #[test]
    fn spans_point_into_the_text() {
        let e = parse_expression("2 * k_primary").unwrap();
        let mut ids = Vec::new();
        e.identifiers(&mut ids);
        assert_eq!(ids, vec![("k_primary", (4, 13))]);
        assert_eq!(e.span, (0, 13));
    }

    #[test]
    fn errors_say_where_and_what() {
        let e = parse_expression("2 * ").unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(e.message.starts_with("expected"), "{}", e.message);
        let e = parse_expression("k_primary 2").unwrap_err();
        assert_eq!(e.offset, 10);
        let e = parse_expression("(1 + 2").unwrap_err();
        assert_eq!(e.offset, 6);
        assert!(e.message.contains("end of text"), "{}", e.message);
        assert!(parse_expression("   ").is_err());
        assert!(parse_expression("1 +* 2").is_err());
    }

    /// Input of any depth is an error, never a stack overflow: long sign runs collapse
    /// exactly, long chains and deep nesting are refused with a position.
    #[test]
    fn deep_expressions_are_refused_or_collapsed_without_overflow() {
        let n = 100_000;
        let minus = format!("{}2", "-".repeat(n));
        assert_eq!(eval(&parse_expression(&minus).unwrap()), 2.0);
        let minus = format!("{}2", "-".repeat(n + 1));
        assert_eq!(eval(&parse_expression(&minus).unwrap()), -2.0);
        for text in [
            vec!["1"; n].join(" + "),
            vec!["2"; n].join(" ^ "),
            format!("{}1{}", "(".repeat(n), ")".repeat(n)),
            format!("{}1{}", "sin(".repeat(n), ")".repeat(n)),
            format!("{}1{}", "-(".repeat(n), ")".repeat(n)),
        ] {
            let e = parse_expression(&text).unwrap_err();
            assert!(
                e.message.contains("deeper") || e.message.contains("limit"),
                "{}: {}",
                &text[..20],
                e.message
            );
        }
        // a long but legitimate sum is fine
        let sum = vec!["1"; MAX_DEPTH - 10].join(" + ");
        assert_eq!(
            eval(&parse_expression(&sum).unwrap()),
            (MAX_DEPTH - 10) as f64
        );
    }
}
