//! The vehicle description language (`.vdl`): a pest grammar (`vehicle.pest`, compiled together
//! with `expr.pest`) and its typed AST with byte spans.
//!
//! The AST says what the text says and nothing more: it knows no physics, does not check which
//! keys an element accepts and does not expand templates or loops. The engine lowers it into
//! its front-end-neutral specification (`engine::load::dsl`). Every node carries the byte span
//! `[start, end)` of its source text.

use pest::Parser;
use pest::iterators::Pair;
use pest_derive::Parser;

use crate::expr::{Expr, ParseError, parse_expression};

#[derive(Parser)]
#[grammar = "expr.pest"]
#[grammar = "vehicle.pest"]
struct VehicleParser;

/// A byte range `[start, end)` of the source text.
pub type Span = (usize, usize);

/// A piece of text with its span: a name, a key, a word or the contents of a string.
#[derive(Debug, Clone, PartialEq)]
pub struct Text {
    pub text: String,
    pub span: Span,
}

/// An expression: its source text (verbatim) and its syntax tree (spans into the file).
#[derive(Debug, Clone, PartialEq)]
pub struct ExprNode {
    pub text: String,
    pub ast: Expr,
    pub span: Span,
}

/// A value of an entry.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueKind {
    Bool(bool),
    /// A quoted string (escapes resolved).
    Str(String),
    /// Unquoted text of a text key (`54E1`, `1:20`, a file path).
    Word(String),
    Expr(ExprNode),
    List(Vec<Value>),
    Map(Vec<Entry>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    pub kind: ValueKind,
    pub span: Span,
}

impl Value {
    /// What kind of value this is, in words (for messages).
    pub fn describe(&self) -> &'static str {
        match self.kind {
            ValueKind::Bool(_) => "a boolean",
            ValueKind::Str(_) => "a string",
            ValueKind::Word(_) => "a word",
            ValueKind::Expr(_) => "an expression",
            ValueKind::List(_) => "a list",
            ValueKind::Map(_) => "a block { ... }",
        }
    }
}

/// `key value` inside a block.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub key: Text,
    pub value: Value,
    pub span: Span,
}

/// `name = expression` (parameters, template arguments, initial conditions).
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: Text,
    pub value: ExprNode,
    pub span: Span,
}

/// A body: `body name { entries }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: Text,
    pub entries: Vec<Entry>,
    pub span: Span,
}

/// One end of an element: `name` or `name at [x, y, z]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Attach {
    pub body: Text,
    pub at: Option<Value>,
    pub span: Span,
}

/// How an element is connected.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Ends {
    /// `from a to b`
    Between { from: Attach, to: Attach },
    /// `on wheelset` (a wheel–rail element between the track and a wheelset)
    On(Text),
}

/// A force element: `kind name from a to b { entries }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub kind: Text,
    pub name: Text,
    pub ends: Ends,
    pub entries: Vec<Entry>,
    pub span: Span,
}

/// A template: `template name(defaults) { items }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Template {
    pub name: Text,
    pub params: Vec<Param>,
    pub items: Vec<Item>,
    pub span: Span,
}

/// A placement: `instance name = template(args) at [dx, dy, dz]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    pub name: Text,
    pub template: Text,
    pub args: Vec<Param>,
    pub at: Option<Value>,
    pub span: Span,
}

/// What an output is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputTarget {
    Body,
    Element,
}

/// What an output measures.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputWhat {
    /// `displacement z`
    Component { quantity: Text, direction: Text },
    /// `channel left.N`
    Channel(Text),
}

/// `output [name:] body|element target [at [x, y, z]] what`.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub name: Option<Text>,
    pub target_kind: OutputTarget,
    pub target: Text,
    pub at: Option<Value>,
    pub what: OutputWhat,
    pub span: Span,
}

/// What a loop runs over.
#[derive(Debug, Clone, PartialEq)]
pub enum LoopOver {
    /// `a..b`, both ends included.
    Range { from: i64, to: i64, span: Span },
    /// `[v1, v2]` or `[(a1, b1), (a2, b2)]`: one tuple of values per pass.
    List(Vec<(Vec<ExprNode>, Span)>),
}

/// `for vars in over { items }`.
#[derive(Debug, Clone, PartialEq)]
pub struct ForLoop {
    pub vars: Vec<Text>,
    pub over: LoopOver,
    pub items: Vec<Item>,
    pub span: Span,
}

/// The items of a file (and of templates and loops).
// Items are built once per file; boxing the larger variants would only add noise.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// `model name`
    Model(Text),
    /// `description "text"`
    Description(Text),
    /// `parameters { name = expr ... }`
    Parameters(Vec<Param>, Span),
    /// `gravity = expr`, `speed = expr`
    Setting {
        key: Text,
        value: ExprNode,
    },
    Template(Template),
    Instance(Instance),
    Body(Body),
    Element(Element),
    Output(Output),
    /// `initial { body.coord = expr }` (positions) or `initial_velocity { ... }`
    Initial {
        velocity: bool,
        entries: Vec<Param>,
        span: Span,
    },
    /// `simulation { ... }`, `track { ... }`, `analysis { ... }`
    Section {
        kind: Text,
        entries: Vec<Entry>,
        span: Span,
    },
    For(ForLoop),
}

impl Item {
    /// The span of the whole item.
    pub fn span(&self) -> Span {
        match self {
            Item::Model(t) | Item::Description(t) => t.span,
            Item::Setting { key, value } => (key.span.0, value.span.1),
            Item::Parameters(_, s)
            | Item::Initial { span: s, .. }
            | Item::Section { span: s, .. } => *s,
            Item::Template(t) => t.span,
            Item::Instance(i) => i.span,
            Item::Body(b) => b.span,
            Item::Element(e) => e.span,
            Item::Output(o) => o.span,
            Item::For(f) => f.span,
        }
    }
}

/// A whole `.vdl` file.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub items: Vec<Item>,
}

// ------------------------------------------------------------------ errors

fn rule_words(r: Rule) -> &'static str {
    match r {
        Rule::EOI => "end of file",
        Rule::model_decl | Rule::kw_model => "'model'",
        Rule::description | Rule::kw_description => "'description'",
        Rule::parameters | Rule::kw_parameters => "'parameters'",
        Rule::setting | Rule::setting_key => "'gravity' or 'speed'",
        Rule::template | Rule::kw_template => "'template'",
        Rule::instance | Rule::kw_instance => "'instance'",
        Rule::body | Rule::kw_body => "'body'",
        Rule::element | Rule::element_kind => "an element type (spring_damper, …)",
        Rule::output | Rule::kw_output => "'output'",
        Rule::initial | Rule::initial_kind => "'initial'",
        Rule::section | Rule::section_kind => "a section (simulation, track, analysis)",
        Rule::for_loop | Rule::kw_for => "'for'",
        Rule::kw_from | Rule::from => "'from'",
        Rule::kw_to | Rule::to => "'to'",
        Rule::kw_on | Rule::wheelset => "'on'",
        Rule::kw_at => "'at'",
        Rule::kw_in => "'in'",
        Rule::kw_channel => "'channel'",
        Rule::kw_element | Rule::output_target => "'body' or 'element'",
        Rule::name
        | Rule::name_piece
        | Rule::output_name
        | Rule::identifier
        | Rule::key
        | Rule::param
        | Rule::initial_entry
        | Rule::call => "a name",
        Rule::entry
        | Rule::text_entry
        | Rule::value_entry
        | Rule::string_entry
        | Rule::text_key => "a key",
        Rule::word => "a word",
        Rule::string | Rule::string_inner => "a string",
        Rule::list | Rule::loop_list => "a list [ ... ]",
        Rule::map => "a block { ... }",
        Rule::boolean => "true or false",
        Rule::value
        | Rule::expr
        | Rule::loop_value
        | Rule::tuple
        | Rule::comparison
        | Rule::sum
        | Rule::product
        | Rule::unary
        | Rule::power => "a value",
        Rule::number => "a number",
        Rule::cmp_op | Rule::add_op | Rule::mul_op => "an operator",
        Rule::range | Rule::integer => "a range a..b",
        Rule::loop_vars => "a loop variable",
        Rule::template_args => "'('",
        _ => "something else",
    }
}

/// The words that start an item, for a suggestion when a misspelt one is found.
const ITEM_WORDS: &[&str] = &[
    "model",
    "description",
    "parameters",
    "gravity",
    "speed",
    "template",
    "instance",
    "body",
    "spring_damper",
    "series_spring_damper",
    "bump_stop",
    "torsion",
    "force_law",
    "friction",
    "tabulated",
    "air_spring",
    "wheel_rail",
    "output",
    "initial",
    "initial_velocity",
    "simulation",
    "track",
    "analysis",
    "for",
];

/// The item word closest to `word`, if close enough to be a typo of it.
fn closest_item_word(word: &str) -> Option<&'static str> {
    crate::spelling::closest(word, ITEM_WORDS)
}

fn pest_error(text: &str, e: &pest::error::Error<Rule>) -> ParseError {
    let offset = match e.location {
        pest::error::InputLocation::Pos(p) | pest::error::InputLocation::Span((p, _)) => p,
    };
    let word: String = text[offset.min(text.len())..]
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .take(40)
        .collect();
    let found = match text[offset.min(text.len())..].chars().next() {
        None => "end of file".to_string(),
        Some(_) if !word.is_empty() => format!("'{word}'"),
        Some(c) => format!("'{c}'"),
    };
    // a misspelt item word where an item may start
    let hint = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. }
            if positives.iter().any(|r| {
                matches!(
                    r,
                    Rule::element | Rule::element_kind | Rule::body | Rule::kw_body
                )
            }) =>
        {
            closest_item_word(&word)
                .filter(|w| *w != word)
                .map(|w| format!("; did you mean '{w}'?"))
                .unwrap_or_default()
        }
        _ => String::new(),
    };
    let message = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => {
            let mut names: Vec<&str> = positives.iter().copied().map(rule_words).collect();
            names.sort_unstable();
            names.dedup();
            if names.is_empty() {
                format!("unexpected {found}")
            } else if names.len() == 1 {
                format!("expected {}, found {found}", names[0])
            } else {
                let last = names.pop().unwrap_or_default();
                format!("expected {} or {last}, found {found}", names.join(", "))
            }
        }
        pest::error::ErrorVariant::CustomError { message } => message.clone(),
    };
    ParseError {
        offset,
        message: message + &hint,
    }
}

// ------------------------------------------------------------------ building the AST

/// Parse a `.vdl` file. Spans in the AST are byte offsets into `text`.
pub fn parse_vehicle(text: &str) -> Result<File, ParseError> {
    check_nesting(text)?;
    let mut pairs = VehicleParser::parse(Rule::file, text).map_err(|e| pest_error(text, &e))?;
    let file = pairs.next().expect("the grammar yields one file");
    let mut items = Vec::new();
    for p in file.into_inner() {
        if p.as_rule() == Rule::EOI {
            break;
        }
        items.push(item(p)?);
    }
    Ok(File { items })
}

/// Deepest nesting of brackets a file may have: far beyond any model, well within the stack
/// of the recursive-descent parser.
pub const MAX_NESTING: usize = 64;

fn check_nesting(text: &str) -> Result<(), ParseError> {
    let mut depth = 0usize;
    let mut in_comment = false;
    let mut in_string = false;
    let mut escaped = false;
    let bytes = text.as_bytes();
    for (i, &c) in bytes.iter().enumerate() {
        if in_comment {
            in_comment = c != b'\n';
            continue;
        }
        if in_string {
            if escaped {
                escaped = false;
            } else if c == b'\\' {
                escaped = true;
            } else if c == b'"' {
                in_string = false;
            }
            continue;
        }
        match c {
            b'#' => in_comment = true,
            b'/' if bytes.get(i + 1) == Some(&b'/') => in_comment = true,
            b'"' => in_string = true,
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(ParseError {
                        offset: i,
                        message: format!("brackets nested deeper than {MAX_NESTING} levels"),
                    });
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

fn span_of(p: &Pair<'_, Rule>) -> Span {
    let s = p.as_span();
    (s.start(), s.end())
}

fn text(p: &Pair<'_, Rule>) -> Text {
    Text {
        text: p.as_str().to_string(),
        span: span_of(p),
    }
}

/// Length of an expression's text without the whitespace and comments pest skipped after it,
/// or the offset of a comment that stands inside the expression.
fn expression_len(src: &str) -> Result<usize, usize> {
    let cut = match (src.find('#'), src.find("//")) {
        (Some(a), Some(b)) => a.min(b),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) => src.len(),
    };
    // what follows the first comment must be comments and whitespace only
    for line in src[cut..].split('\n').skip(1) {
        let t = line.trim();
        if !(t.is_empty() || t.starts_with('#') || t.starts_with("//")) {
            return Err(cut);
        }
    }
    Ok(src[..cut].trim_end().len())
}

fn expr_node(p: &Pair<'_, Rule>) -> Result<ExprNode, ParseError> {
    let (start, _) = span_of(p);
    let src = p.as_str();
    let len = expression_len(src).map_err(|at| ParseError {
        offset: start + at,
        message: "comments cannot stand inside an expression".to_string(),
    })?;
    let src = &src[..len];
    let end = start + len;
    // the combined grammar matched it; the expression parser builds the tree
    let mut ast = parse_expression(src).map_err(|e| ParseError {
        offset: start + e.offset,
        message: e.message,
    })?;
    shift(&mut ast, start);
    Ok(ExprNode {
        text: src.to_string(),
        ast,
        span: (start, end),
    })
}

fn shift(e: &mut Expr, by: usize) {
    use crate::expr::ExprKind;
    e.span = (e.span.0 + by, e.span.1 + by);
    match &mut e.kind {
        ExprKind::Number(_) | ExprKind::Identifier(_) => {}
        ExprKind::Neg(a) => shift(a, by),
        ExprKind::Binary(_, a, b) | ExprKind::Compare(_, a, b) => {
            shift(a, by);
            shift(b, by);
        }
        ExprKind::Call(_, args) => args.iter_mut().for_each(|a| shift(a, by)),
    }
}

fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some(o) => out.push(o),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn string_text(p: &Pair<'_, Rule>) -> Text {
    let inner = p
        .clone()
        .into_inner()
        .next()
        .map_or_else(String::new, |i| unescape(i.as_str()));
    Text {
        text: inner,
        span: span_of(p),
    }
}

fn value(p: Pair<'_, Rule>) -> Result<Value, ParseError> {
    let span = span_of(&p);
    let inner = match p.as_rule() {
        Rule::value => p
            .into_inner()
            .next()
            .expect("a value holds one alternative"),
        _ => p,
    };
    let kind = match inner.as_rule() {
        Rule::boolean => ValueKind::Bool(inner.as_str() == "true"),
        Rule::string => ValueKind::Str(string_text(&inner).text),
        Rule::word => ValueKind::Word(inner.as_str().to_string()),
        Rule::expr => ValueKind::Expr(expr_node(&inner)?),
        Rule::list => ValueKind::List(inner.into_inner().map(value).collect::<Result<_, _>>()?),
        Rule::map => ValueKind::Map(entries(inner)?),
        r => unreachable!("rule {r:?} is not a value"),
    };
    Ok(Value { kind, span })
}

fn entries(map: Pair<'_, Rule>) -> Result<Vec<Entry>, ParseError> {
    map.into_inner().map(entry).collect()
}

fn entry(p: Pair<'_, Rule>) -> Result<Entry, ParseError> {
    let span = span_of(&p);
    let inner = p
        .into_inner()
        .next()
        .expect("an entry holds a key and a value");
    let mut parts = inner.into_inner();
    let k = parts.next().expect("entry key");
    let key = if k.as_rule() == Rule::string {
        string_text(&k)
    } else {
        text(&k)
    };
    let v = parts.next().expect("entry value");
    let value = match v.as_rule() {
        Rule::string | Rule::word => {
            let kind = if v.as_rule() == Rule::string {
                ValueKind::Str(string_text(&v).text)
            } else {
                ValueKind::Word(v.as_str().to_string())
            };
            Value {
                kind,
                span: span_of(&v),
            }
        }
        _ => value(v)?,
    };
    Ok(Entry { key, value, span })
}

fn param(p: Pair<'_, Rule>) -> Result<Param, ParseError> {
    let span = span_of(&p);
    let mut it = p.into_inner();
    let name = text(&it.next().expect("param name"));
    let value = expr_node(&it.next().expect("param value"))?;
    Ok(Param { name, value, span })
}

fn attach(p: Pair<'_, Rule>) -> Result<Attach, ParseError> {
    // `from`/`to` wrap an attach after their keyword
    let a = p
        .into_inner()
        .find(|q| q.as_rule() == Rule::attach)
        .expect("an end holds an attachment");
    let span = span_of(&a);
    let mut body = None;
    let mut at = None;
    for q in a.into_inner() {
        match q.as_rule() {
            Rule::name => body = Some(text(&q)),
            Rule::list => at = Some(value(q)?),
            _ => {}
        }
    }
    Ok(Attach {
        body: body.expect("an attachment names a body"),
        at,
        span,
    })
}

fn item(p: Pair<'_, Rule>) -> Result<Item, ParseError> {
    let span = span_of(&p);
    let rule = p.as_rule();
    let mut it = p.into_inner().peekable();
    Ok(match rule {
        Rule::model_decl => {
            it.next(); // keyword
            let n = it.next().expect("model name");
            Item::Model(if n.as_rule() == Rule::string {
                string_text(&n)
            } else {
                text(&n)
            })
        }
        Rule::description => {
            it.next();
            Item::Description(string_text(&it.next().expect("description text")))
        }
        Rule::parameters => {
            it.next();
            Item::Parameters(it.map(param).collect::<Result<_, _>>()?, span)
        }
        Rule::setting => {
            let key = text(&it.next().expect("setting key"));
            let value = expr_node(&it.next().expect("setting value"))?;
            Item::Setting { key, value }
        }
        Rule::template => {
            it.next();
            let name = text(&it.next().expect("template name"));
            let mut params = Vec::new();
            let mut items = Vec::new();
            for q in it {
                if q.as_rule() == Rule::template_args {
                    params = q.into_inner().map(param).collect::<Result<_, _>>()?;
                } else {
                    items.push(item(q)?);
                }
            }
            Item::Template(Template {
                name,
                params,
                items,
                span,
            })
        }
        Rule::instance => {
            it.next();
            let name = text(&it.next().expect("instance name"));
            let template = text(&it.next().expect("template name"));
            let mut args = Vec::new();
            let mut at = None;
            for q in it {
                match q.as_rule() {
                    Rule::template_args => {
                        args = q.into_inner().map(param).collect::<Result<_, _>>()?;
                    }
                    Rule::list => at = Some(value(q)?),
                    _ => {}
                }
            }
            Item::Instance(Instance {
                name,
                template,
                args,
                at,
                span,
            })
        }
        Rule::body => {
            it.next();
            let name = text(&it.next().expect("body name"));
            let entries = entries(it.next().expect("body block"))?;
            Item::Body(Body {
                name,
                entries,
                span,
            })
        }
        Rule::element => {
            let kind = text(&it.next().expect("element kind"));
            let name = text(&it.next().expect("element name"));
            let mut from = None;
            let mut ends = None;
            let mut list = Vec::new();
            for q in it {
                match q.as_rule() {
                    Rule::wheelset => {
                        let n = q
                            .into_inner()
                            .find(|r| r.as_rule() == Rule::name)
                            .expect("'on' names a wheelset");
                        ends = Some(Ends::On(text(&n)));
                    }
                    Rule::from => from = Some(attach(q)?),
                    Rule::to => {
                        ends = Some(Ends::Between {
                            from: from.take().expect("'from' comes before 'to'"),
                            to: attach(q)?,
                        });
                    }
                    Rule::map => list = entries(q)?,
                    _ => {}
                }
            }
            Item::Element(Element {
                kind,
                name,
                ends: ends.expect("an element has ends"),
                entries: list,
                span,
            })
        }
        Rule::output => {
            it.next();
            let mut name = None;
            let mut target = None;
            let mut what = None;
            for q in it {
                match q.as_rule() {
                    Rule::output_name => {
                        name = Some(text(&q.into_inner().next().expect("output name")));
                    }
                    Rule::output_target => {
                        let mut kind = OutputTarget::Body;
                        let mut t = None;
                        let mut at = None;
                        for r in q.into_inner() {
                            match r.as_rule() {
                                Rule::kw_element => kind = OutputTarget::Element,
                                Rule::name => t = Some(text(&r)),
                                Rule::list => at = Some(value(r)?),
                                _ => {}
                            }
                        }
                        target = Some((kind, t.expect("output target name"), at));
                    }
                    Rule::output_what => {
                        let parts: Vec<_> = q.into_inner().collect();
                        what = Some(match parts.as_slice() {
                            [kw, ch] if kw.as_rule() == Rule::kw_channel => {
                                OutputWhat::Channel(text(ch))
                            }
                            [q, d] => OutputWhat::Component {
                                quantity: text(q),
                                direction: text(d),
                            },
                            _ => unreachable!("output_what has two parts"),
                        });
                    }
                    _ => {}
                }
            }
            let (target_kind, target, at) = target.expect("an output has a target");
            Item::Output(Output {
                name,
                target_kind,
                target,
                at,
                what: what.expect("an output says what it measures"),
                span,
            })
        }
        Rule::initial => {
            let kind = it.next().expect("initial keyword");
            let velocity = kind.as_str() == "initial_velocity";
            let entries = it.map(param).collect::<Result<_, _>>()?;
            Item::Initial {
                velocity,
                entries,
                span,
            }
        }
        Rule::section => {
            let kind = text(&it.next().expect("section kind"));
            let entries = entries(it.next().expect("section block"))?;
            Item::Section {
                kind,
                entries,
                span,
            }
        }
        Rule::for_loop => {
            it.next();
            let vars_pair = it.next().expect("loop variables");
            let vars = vars_pair.into_inner().map(|v| text(&v)).collect();
            it.next(); // 'in'
            let over_pair = it.next().expect("loop range or list");
            let over = match over_pair.as_rule() {
                Rule::range => {
                    let s = span_of(&over_pair);
                    let mut ends = over_pair.into_inner();
                    let parse = |q: Pair<'_, Rule>| {
                        q.as_str().parse::<i64>().map_err(|_| ParseError {
                            offset: q.as_span().start(),
                            message: format!("'{}' is not a valid loop bound", q.as_str()),
                        })
                    };
                    let from = parse(ends.next().expect("range start"))?;
                    let to = parse(ends.next().expect("range end"))?;
                    LoopOver::Range { from, to, span: s }
                }
                _ => {
                    let mut passes = Vec::new();
                    for lv in over_pair.into_inner() {
                        let s = span_of(&lv);
                        let inner = lv.into_inner().next().expect("a loop value");
                        let values = if inner.as_rule() == Rule::tuple {
                            inner
                                .into_inner()
                                .map(|e| expr_node(&e))
                                .collect::<Result<_, _>>()?
                        } else {
                            vec![expr_node(&inner)?]
                        };
                        passes.push((values, s));
                    }
                    LoopOver::List(passes)
                }
            };
            let items = it.map(item).collect::<Result<_, _>>()?;
            Item::For(ForLoop {
                vars,
                over,
                items,
                span,
            })
        }
        r => unreachable!("rule {r:?} is not an item"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = r#"
# a comment
model vertical_car
description "two bogies\nand a body"
parameters { a = 9.5, c = 1.28  k = 2 * a }   // trailing comment
gravity = 9.81
template bogie(x = 0) {
  body frame { mass 2615  inertia [1, 2, 3]  position [x, 0, 0.6]  free [z, pitch] }
  for (w, s) in [(ws1, 1), (ws2, -1)] {
    body {w} { mass 1813 position [x + s * c, 0, 0.46] prescribed {z: track} }
    spring_damper primary_{w} from {w} at [0, 1, 0] to frame at [s * c, 1, -0.14] {
      stiffness [0, 0, k]
      frame {roll: 0.1}
    }
  }
}
instance front = bogie(x = a)
instance rear = bogie(x = -a) at [0, 0, 0]
wheel_rail contact on front.ws1 { wheel S1002 rail 54E1 inclination 1:20 roll false }
bump_stop stop from ground to front.frame { direction z clearance 0.01 table [[0, 0], [0.01, 1e4]] }
output body front.frame displacement z
output az: body front.frame at [0, 0, -0.8] acceleration z
output element contact channel left.N
initial { front.frame.z = 0.01 }
initial_velocity { front.frame.z = 0.1 }
simulation { duration 10 integrator bdf start nominal }
track { spectrum german_high seed 1 band [3, 70] }
for i in 1..3 { output body front.frame velocity z }
"#;

    #[test]
    fn parses_every_item_with_spans() {
        let f = parse_vehicle(SAMPLE).unwrap_or_else(|e| panic!("{} at {}", e, e.offset));
        assert_eq!(f.items.len(), 17, "{:#?}", f.items);
        let Item::Model(m) = &f.items[0] else {
            panic!()
        };
        assert_eq!(m.text, "vertical_car");
        assert_eq!(&SAMPLE[m.span.0..m.span.1], "vertical_car");
        let Item::Description(d) = &f.items[1] else {
            panic!()
        };
        assert_eq!(d.text, "two bogies\nand a body");
        let Item::Parameters(ps, _) = &f.items[2] else {
            panic!()
        };
        assert_eq!(ps.len(), 3);
        assert_eq!(ps[2].value.text, "2 * a");
        assert_eq!(&SAMPLE[ps[2].value.span.0..ps[2].value.span.1], "2 * a");
        let Item::Template(t) = &f.items[4] else {
            panic!()
        };
        assert_eq!(t.params[0].name.text, "x");
        assert_eq!(t.items.len(), 2);
        let Item::For(l) = &t.items[1] else { panic!() };
        assert_eq!(l.vars.len(), 2);
        let LoopOver::List(passes) = &l.over else {
            panic!()
        };
        assert_eq!(passes[1].0[1].text, "-1");
        let Item::Element(e) = &l.items[1] else {
            panic!()
        };
        assert_eq!(e.name.text, "primary_{w}");
        let Ends::Between { from, to } = &e.ends else {
            panic!()
        };
        assert_eq!(from.body.text, "{w}");
        assert!(to.at.is_some());
        let Item::Element(wr) = &f.items[7] else {
            panic!()
        };
        assert!(matches!(&wr.ends, Ends::On(n) if n.text == "front.ws1"));
        let words: Vec<_> = wr
            .entries
            .iter()
            .map(|e| match &e.value.kind {
                ValueKind::Word(w) => w.clone(),
                ValueKind::Expr(x) => x.text.clone(),
                ValueKind::Bool(b) => b.to_string(),
                _ => String::new(),
            })
            .collect();
        assert_eq!(words, ["S1002", "54E1", "1:20", "false"]);
        let Item::Output(o) = &f.items[10] else {
            panic!()
        };
        assert_eq!(o.name.as_ref().unwrap().text, "az");
        assert!(o.at.is_some());
        let Item::Output(o) = &f.items[11] else {
            panic!()
        };
        assert!(matches!(&o.what, OutputWhat::Channel(c) if c.text == "left.N"));
        assert!(matches!(
            &f.items[16],
            Item::For(ForLoop {
                over: LoopOver::Range { from: 1, to: 3, .. },
                ..
            })
        ));
    }

    #[test]
    fn errors_say_what_was_expected() {
        let cases = [
            (
                "model m\nbody b { mass }\n",
                "model m\nbody b { mass ".len(),
                "expected",
            ),
            ("model m\nbod b {}\n", "model m\n".len(), "expected"),
            (
                "model m\nbody b { mass 2 * }\n",
                "model m\nbody b { mass 2 * ".len(),
                "value",
            ),
            (
                "model m\nspring_damper s from a { }\n",
                "model m\nspring_damper s from a ".len(),
                "'to'",
            ),
            (
                "parameters { a = 1 # c\n + }",
                "parameters { a = 1 # c\n + ".len(),
                "",
            ),
            ("model \"unterminated\n", "model ".len(), ""),
        ];
        for (src, offset, words) in cases {
            let e = parse_vehicle(src).unwrap_err();
            assert_eq!(e.offset, offset, "{src:?}: {}", e.message);
            assert!(e.message.contains(words), "{src:?}: {}", e.message);
        }
    }

    #[test]
    fn arbitrary_text_never_panics() {
        // a deterministic mutator over the sample: cut, duplicate and replace characters
        let bytes = SAMPLE.as_bytes();
        let mut state: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let alphabet = b"{}[]()=,:.#\"\\ \n-+*/^<>abz019_";
        for _ in 0..400 {
            let mut v = bytes.to_vec();
            for _ in 0..=(next() % 4) {
                let i = (next() as usize) % v.len().max(1);
                match next() % 3 {
                    0 => {
                        v.remove(i);
                    }
                    1 => v.insert(i, alphabet[(next() as usize) % alphabet.len()]),
                    _ => v[i] = alphabet[(next() as usize) % alphabet.len()],
                }
            }
            let s = String::from_utf8_lossy(&v);
            let _ = parse_vehicle(&s);
        }
        let deep = format!(
            "parameters {{ a = {}1{} }}",
            "(".repeat(100_000),
            ")".repeat(100_000)
        );
        assert!(parse_vehicle(&deep).unwrap_err().message.contains("nested"));
    }
}
