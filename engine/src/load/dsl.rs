//! The DSL front end: a `.vdl` model file (the vehicle description language of
//! `grammar::vehicle`, documented in `docs/dsl.md`) becomes a [`Spec`].
//!
//! The grammar crate parses the text into a typed AST with byte spans; this module lowers it
//! into the same front-end-neutral specification the YAML front end produces: `for` loops are
//! unrolled (loop variables filled into `{var}` pieces of names and substituted for their
//! names in expressions), every other construct maps one to one onto a `Spec` field. Syntax
//! errors are pest's, rendered as `file:line:col: expected …, found …`; unknown keys, wrong
//! value kinds and missing fields are reported here at their position. Semantic checks (names,
//! values) happen later, in `compile`, as for YAML.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use grammar::vehicle::{
    self, Attach, Body, Element, Ends, Entry, ExprNode, ForLoop, Instance, Item, LoopOver, Output,
    Param, Text, Value, ValueKind,
};

use crate::diag::{Error, Location, SourceFile, Span};
use crate::spec::{
    AirSpringSpec, AttachSpec, BodySpec, Coord, CoordMotion, CoordSpec, DirectionSpec,
    ElementKindSpec, ElementSpec, ExprSrc, FrameSpec, FrictionSpec, InertiaSpec, InitialSpec,
    InstanceSpec, OutputSpec, OutputTarget, OutputWhat, ParamSpec, Quantity, SimulationSpec,
    Spanned, Spec, StartKind, TableSpec, TabulatedSpec, TemplateSpec, TrackSourceSpec, TrackSpec,
    Vec3Src, WheelRailSpec,
};

/// The file extension of DSL model files.
pub const EXTENSION: &str = "vdl";

/// Most passes one loop may make, and most items all loops of a file may produce: far
/// beyond any vehicle, small enough that a typo such as `1..1000000000` fails at once.
const MAX_PASSES: i64 = 10_000;
const MAX_ITEMS: usize = 100_000;

const BODY_KEYS: &[&str] = &["mass", "inertia", "position", "free", "prescribed", "spin"];
const SIMULATION_KEYS: &[&str] = &[
    "duration",
    "output_rate",
    "integrator",
    "rtol",
    "atol",
    "max_step",
    "start",
];
const TRACK_KEYS: &[&str] = &[
    "record",
    "spectrum",
    "spectrum_table",
    "seed",
    "length",
    "dx",
    "band",
    "start",
    "taper",
    "run_in",
    "half_base",
];

/// The bodies, elements and instances of the file or of a template.
#[derive(Default)]
struct Group {
    parameters: Vec<ParamSpec>,
    bodies: Vec<BodySpec>,
    elements: Vec<ElementSpec>,
    instances: Vec<InstanceSpec>,
}

/// What only the file level holds.
#[derive(Default)]
struct TopLevel {
    name: Option<Spanned<String>>,
    description: Option<String>,
    gravity: Option<ExprSrc>,
    speed: Option<ExprSrc>,
    templates: Vec<TemplateSpec>,
    outputs: Vec<OutputSpec>,
    simulation: Option<SimulationSpec>,
    track: Option<TrackSpec>,
    analysis: Option<Spanned<crate::analysis::AnalysisConfig>>,
    /// Initial conditions in file order: (velocity?, entry, loop variables at that point).
    initial: Vec<(bool, Spanned<String>, ExprSrc)>,
}

struct Lower {
    src: Arc<SourceFile>,
    /// Loop variables in scope, innermost last: (name, value text).
    vars: Vec<(String, String)>,
    items: usize,
}

/// Parse DSL text into a [`Spec`].
pub fn parse(src: &Arc<SourceFile>) -> Result<Spec, Error> {
    if src.text.trim().is_empty() {
        return Err(Error::input(
            Location::file(&src.path),
            "the model file is empty",
        ));
    }
    let file = vehicle::parse_vehicle(&src.text).map_err(|e| {
        let at = e.offset.min(src.text.len());
        Error::input(Location::span(src, Span::new(at, at + 1)), e.message)
    })?;
    let mut lw = Lower {
        src: Arc::clone(src),
        vars: Vec::new(),
        items: 0,
    };
    let mut group = Group::default();
    let mut top = TopLevel::default();
    lw.items(&file.items, &mut group, Some(&mut top))?;
    let Some(name) = top.name else {
        return Err(Error::input(
            Location::span(src, Span::new(0, 1)),
            "the model has no name: start the file with 'model NAME'",
        ));
    };
    let initial = Lower::initial(&top.initial)?;
    Ok(Spec {
        path: src.path.clone(),
        name,
        description: top.description,
        parameters: group.parameters,
        gravity: top.gravity,
        speed: top.speed,
        bodies: group.bodies,
        elements: group.elements,
        templates: top.templates,
        instances: group.instances,
        outputs: top.outputs,
        simulation: top.simulation.unwrap_or_default(),
        initial,
        track: top.track,
        analysis: top.analysis,
        kinematics: crate::mechanics::Kinematics::default(),
        loc: Location::file(&src.path),
    })
}

/// Read and parse a DSL model file.
pub fn load(path: &Path) -> Result<Spec, Error> {
    let src = SourceFile::read(path)?;
    parse(&src)
}

/// Keys of a block, each once, checked against the keys the block accepts.
struct Keys<'a> {
    map: HashMap<&'a str, &'a Entry>,
}

impl Lower {
    fn loc(&self, span: (usize, usize)) -> Location {
        Location::span(&self.src, Span::new(span.0, span.1.max(span.0 + 1)))
    }

    fn err(&self, span: (usize, usize), msg: impl Into<String>) -> Error {
        Error::input(self.loc(span), msg)
    }

    fn var(&self, name: &str) -> Option<&str> {
        self.vars
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Fill `{var}` pieces of a name or word with loop variables.
    fn interpolate(&self, t: &Text) -> Result<String, Error> {
        if !t.text.contains('{') {
            return Ok(t.text.clone());
        }
        let mut out = String::new();
        let mut rest = t.text.as_str();
        while let Some(open) = rest.find('{') {
            out.push_str(&rest[..open]);
            let Some(close) = rest[open..].find('}') else {
                return Err(self.err(t.span, format!("unclosed '{{' in '{}'", t.text)));
            };
            let var = &rest[open + 1..open + close];
            match self.var(var) {
                Some(v) => out.push_str(v),
                None => {
                    return Err(self.err(
                        t.span,
                        format!("'{{{var}}}' names no loop variable in scope"),
                    ));
                }
            }
            rest = &rest[open + close + 1..];
        }
        out.push_str(rest);
        Ok(out)
    }

    /// A name, with loop variables filled in; it must read as a name afterwards.
    fn name(&self, t: &Text) -> Result<Spanned<String>, Error> {
        let s = self.interpolate(t)?;
        if s.is_empty()
            || !s
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        {
            return Err(self.err(
                t.span,
                format!(
                    "'{s}' is not a valid name (letters, digits, '_' and '.' only){}",
                    if s == t.text {
                        ""
                    } else {
                        " after filling in loop variables"
                    }
                ),
            ));
        }
        Ok(Spanned::new(s, self.loc(t.span)))
    }

    /// An expression, with loop variables substituted for their names.
    fn expr(&self, e: &ExprNode) -> ExprSrc {
        let loc = self.loc(e.span);
        if self.vars.is_empty() {
            return ExprSrc {
                text: e.text.clone(),
                loc,
            };
        }
        let mut ids = Vec::new();
        e.ast.identifiers(&mut ids);
        let mut text = String::new();
        let mut last = e.span.0;
        for (id, (s, end)) in ids {
            if let Some(v) = self.var(id) {
                text.push_str(&e.text[last - e.span.0..s - e.span.0]);
                let atomic = v
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.');
                if atomic {
                    text.push_str(v);
                } else {
                    text.push('(');
                    text.push_str(v);
                    text.push(')');
                }
                last = end;
            }
        }
        text.push_str(&e.text[last - e.span.0..]);
        ExprSrc { text, loc }
    }

    fn value_expr(&self, v: &Value, what: &str) -> Result<ExprSrc, Error> {
        match &v.kind {
            ValueKind::Expr(e) => Ok(self.expr(e)),
            _ => Err(self.err(
                v.span,
                format!(
                    "{what}: expected a number or an expression, found {}",
                    v.describe()
                ),
            )),
        }
    }

    /// Text of an option: a word, a string, or an expression's text.
    fn value_text(&self, v: &Value, what: &str) -> Result<Spanned<String>, Error> {
        let loc = self.loc(v.span);
        match &v.kind {
            ValueKind::Word(w) => Ok(Spanned::new(
                self.interpolate(&Text {
                    text: w.clone(),
                    span: v.span,
                })?,
                loc,
            )),
            ValueKind::Str(s) => Ok(Spanned::new(s.clone(), loc)),
            ValueKind::Expr(e) => Ok(Spanned::new(self.expr(e).text, loc)),
            _ => Err(self.err(
                v.span,
                format!("{what}: expected a name or text, found {}", v.describe()),
            )),
        }
    }

    fn value_bool(&self, v: &Value, what: &str) -> Result<Spanned<bool>, Error> {
        match v.kind {
            ValueKind::Bool(b) => Ok(Spanned::new(b, self.loc(v.span))),
            _ => Err(self.err(
                v.span,
                format!("{what}: expected true or false, found {}", v.describe()),
            )),
        }
    }

    fn list<'v>(&self, v: &'v Value, what: &str) -> Result<&'v [Value], Error> {
        match &v.kind {
            ValueKind::List(items) => Ok(items),
            _ => Err(self.err(
                v.span,
                format!("{what}: expected a list [ ... ], found {}", v.describe()),
            )),
        }
    }

    fn vec3(&self, v: &Value, what: &str) -> Result<Vec3Src, Error> {
        let items = self.list(v, what)?;
        if items.len() != 3 {
            return Err(self.err(
                v.span,
                format!("{what} needs 3 components [x, y, z], found {}", items.len()),
            ));
        }
        Ok(Spanned::new(
            [
                self.value_expr(&items[0], what)?,
                self.value_expr(&items[1], what)?,
                self.value_expr(&items[2], what)?,
            ],
            self.loc(v.span),
        ))
    }

    fn coord(&self, v: &Value, what: &str) -> Result<Spanned<Coord>, Error> {
        let t = self.value_text(v, what)?;
        match Coord::parse(&t.value) {
            Some(c) => Ok(Spanned::new(c, t.loc)),
            None => Err(Error::input(
                t.loc,
                format!(
                    "unknown coordinate '{}' (expected x, y, z, roll, pitch or yaw)",
                    t.value
                ),
            )),
        }
    }

    fn keys<'a>(
        &self,
        entries: &'a [Entry],
        allowed: &[&str],
        what: &str,
    ) -> Result<Keys<'a>, Error> {
        let mut map: HashMap<&str, &Entry> = HashMap::new();
        for e in entries {
            let k = e.key.text.as_str();
            if !allowed.contains(&k) {
                return Err(self.err(
                    e.key.span,
                    format!(
                        "'{k}' is not a key of {what} (its keys: {})",
                        allowed.join(", ")
                    ),
                ));
            }
            if let Some(first) = map.insert(k, e) {
                return Err(self.err(
                    e.key.span,
                    format!(
                        "'{k}' is given twice (first at {})",
                        self.loc(first.key.span).prefix().unwrap_or_default()
                    ),
                ));
            }
        }
        Ok(Keys { map })
    }

    fn params(&self, ps: &[Param]) -> Result<Vec<ParamSpec>, Error> {
        ps.iter()
            .map(|p| {
                Ok(ParamSpec {
                    name: self.name(&p.name)?,
                    value: self.expr(&p.value),
                })
            })
            .collect()
    }

    // ------------------------------------------------------------------ items

    fn items(
        &mut self,
        items: &[Item],
        group: &mut Group,
        mut top: Option<&mut TopLevel>,
    ) -> Result<(), Error> {
        for it in items {
            self.items += 1;
            if self.items > MAX_ITEMS {
                return Err(self.err(
                    it.span(),
                    format!("the loops of this file produce more than {MAX_ITEMS} items"),
                ));
            }
            match it {
                Item::Parameters(ps, _) => group.parameters.extend(self.params(ps)?),
                Item::Body(b) => group.bodies.push(self.body(b)?),
                Item::Element(e) => group.elements.push(self.element(e)?),
                Item::Instance(i) => group.instances.push(self.instance(i)?),
                Item::For(l) => self.for_loop(l, group, top.as_deref_mut())?,
                other => {
                    let Some(top) = top.as_deref_mut() else {
                        return Err(self.err(
                            other.span(),
                            format!(
                                "{} stands at the top level of a file, not inside a template",
                                item_words(other)
                            ),
                        ));
                    };
                    self.top_item(other, top)?;
                }
            }
        }
        Ok(())
    }

    fn top_item(&mut self, it: &Item, top: &mut TopLevel) -> Result<(), Error> {
        let once = |what: &str, present: bool, span| {
            if present {
                Err(self.err(span, format!("the model has a second {what}")))
            } else {
                Ok(())
            }
        };
        match it {
            Item::Model(n) => {
                once("'model' line", top.name.is_some(), n.span)?;
                top.name = Some(Spanned::new(self.interpolate(n)?, self.loc(n.span)));
            }
            Item::Description(d) => {
                once("description", top.description.is_some(), d.span)?;
                top.description = Some(d.text.clone());
            }
            Item::Setting { key, value } => {
                let slot = if key.text == "gravity" {
                    &mut top.gravity
                } else {
                    &mut top.speed
                };
                once(&format!("'{}'", key.text), slot.is_some(), key.span)?;
                *slot = Some(self.expr(value));
            }
            Item::Template(t) => {
                if !self.vars.is_empty() {
                    return Err(self.err(t.span, "a template cannot stand inside a loop"));
                }
                let mut g = Group {
                    parameters: self.params(&t.params)?,
                    ..Group::default()
                };
                self.items(&t.items, &mut g, None)?;
                top.templates.push(TemplateSpec {
                    name: self.name(&t.name)?,
                    parameters: g.parameters,
                    bodies: g.bodies,
                    elements: g.elements,
                    instances: g.instances,
                    loc: self.loc(t.span),
                });
            }
            Item::Output(o) => top.outputs.push(self.output(o)?),
            Item::Initial {
                velocity, entries, ..
            } => {
                for p in entries {
                    top.initial
                        .push((*velocity, self.name(&p.name)?, self.expr(&p.value)));
                }
            }
            Item::Section {
                kind,
                entries,
                span,
            } => match kind.text.as_str() {
                "simulation" => {
                    once("simulation section", top.simulation.is_some(), kind.span)?;
                    top.simulation = Some(self.simulation(entries, *span)?);
                }
                "track" => {
                    once("track section", top.track.is_some(), kind.span)?;
                    top.track = Some(self.track(entries, *span)?);
                }
                "analysis" => {
                    once("analysis section", top.analysis.is_some(), kind.span)?;
                    let value = self.json_map(entries)?;
                    let cfg = serde_json::from_value(value).map_err(|e| {
                        self.err(
                            *span,
                            format!("analysis section: {}", e.to_string().replace('`', "'")),
                        )
                    })?;
                    top.analysis = Some(Spanned::new(cfg, self.loc(*span)));
                }
                other => {
                    return Err(self.err(
                        kind.span,
                        format!("model files do not hold an '{other}' section yet"),
                    ));
                }
            },
            Item::Parameters(..)
            | Item::Body(_)
            | Item::Element(_)
            | Item::Instance(_)
            | Item::For(_) => {
                unreachable!("group items are lowered by `items`")
            }
        }
        Ok(())
    }

    fn for_loop(
        &mut self,
        l: &ForLoop,
        group: &mut Group,
        mut top: Option<&mut TopLevel>,
    ) -> Result<(), Error> {
        let passes: Vec<(Vec<String>, (usize, usize))> = match &l.over {
            LoopOver::Range { from, to, span } => {
                if to < from {
                    return Err(self.err(*span, format!("empty range {from}..{to}")));
                }
                if to - from >= MAX_PASSES {
                    return Err(
                        self.err(*span, format!("a loop makes at most {MAX_PASSES} passes"))
                    );
                }
                (*from..=*to)
                    .map(|i| (vec![i.to_string()], *span))
                    .collect()
            }
            LoopOver::List(ps) => ps
                .iter()
                .map(|(vals, span)| (vals.iter().map(|v| self.expr(v).text).collect(), *span))
                .collect(),
        };
        for (vals, span) in passes {
            if vals.len() != l.vars.len() {
                return Err(self.err(
                    span,
                    format!(
                        "the loop has {} variable{} but this pass gives {} value{}",
                        l.vars.len(),
                        if l.vars.len() == 1 { "" } else { "s" },
                        vals.len(),
                        if vals.len() == 1 { "" } else { "s" }
                    ),
                ));
            }
            let depth = self.vars.len();
            for (var, v) in l.vars.iter().zip(vals) {
                self.vars.push((var.text.clone(), v));
            }
            let r = self.items(&l.items, group, top.as_deref_mut());
            self.vars.truncate(depth);
            r?;
        }
        Ok(())
    }

    /// A block as a JSON object, for sections that are serde structures (analysis): numbers,
    /// names and strings, lists and blocks; `null` for an absent value.
    fn json_map(&self, entries: &[Entry]) -> Result<serde_json::Value, Error> {
        let mut m = serde_json::Map::new();
        for e in entries {
            let key = self.interpolate(&e.key)?;
            if m.insert(key.clone(), self.json(&e.value)?).is_some() {
                return Err(self.err(e.key.span, format!("'{key}' is given twice")));
            }
        }
        Ok(serde_json::Value::Object(m))
    }

    fn json(&self, v: &Value) -> Result<serde_json::Value, Error> {
        use serde_json::Value as J;
        Ok(match &v.kind {
            ValueKind::Bool(b) => J::Bool(*b),
            ValueKind::Str(s) => J::String(s.clone()),
            ValueKind::Word(w) => J::String(self.interpolate(&Text {
                text: w.clone(),
                span: v.span,
            })?),
            ValueKind::List(items) => J::Array(
                items
                    .iter()
                    .map(|i| self.json(i))
                    .collect::<Result<_, _>>()?,
            ),
            ValueKind::Map(entries) => self.json_map(entries)?,
            ValueKind::Expr(e) => {
                let t = self.expr(e).text;
                if let Ok(i) = t.parse::<i64>() {
                    J::from(i)
                } else if let Some(x) = t.parse::<f64>().ok().and_then(serde_json::Number::from_f64)
                {
                    J::Number(x)
                } else if t == "null" {
                    J::Null
                } else if matches!(e.ast.kind, grammar::ExprKind::Identifier(_)) {
                    J::String(t)
                } else {
                    return Err(self.err(
                        v.span,
                        format!("'{t}': a value here is a number, a name or a quoted string"),
                    ));
                }
            }
        })
    }

    fn body(&self, b: &Body) -> Result<BodySpec, Error> {
        let what = "a body";
        let k = self.keys(&b.entries, BODY_KEYS, what)?;
        let Some(mass) = k.map.get("mass") else {
            return Err(self.err(b.span, format!("body '{}' needs a 'mass'", b.name.text)));
        };
        let mut coordinates = Vec::new();
        for e in &b.entries {
            match e.key.text.as_str() {
                "free" => {
                    let items = match &e.value.kind {
                        ValueKind::List(items) => items.as_slice(),
                        _ => std::slice::from_ref(&e.value),
                    };
                    for c in items {
                        coordinates.push(CoordSpec {
                            coord: self.coord(c, "free")?,
                            motion: CoordMotion::Free,
                        });
                    }
                }
                "prescribed" => {
                    let ValueKind::Map(ms) = &e.value.kind else {
                        return Err(self.err(
                            e.value.span,
                            format!(
                                "prescribed: expected a block {{coordinate: input}}, found {}",
                                e.value.describe()
                            ),
                        ));
                    };
                    for m in ms {
                        let coord = self.coord(
                            &Value {
                                kind: ValueKind::Word(m.key.text.clone()),
                                span: m.key.span,
                            },
                            "prescribed",
                        )?;
                        let input = self.value_expr(&m.value, "prescribed")?;
                        let motion = if input.text.trim() == "track" {
                            CoordMotion::Track(input.loc)
                        } else {
                            CoordMotion::Prescribed(input)
                        };
                        coordinates.push(CoordSpec { coord, motion });
                    }
                }
                _ => {}
            }
        }
        let inertia = match k.map.get("inertia") {
            None => None,
            Some(e) => Some(self.inertia(&e.value)?),
        };
        Ok(BodySpec {
            name: self.name(&b.name)?,
            mass: self.value_expr(&mass.value, "mass")?,
            inertia,
            position: k
                .map
                .get("position")
                .map(|e| self.vec3(&e.value, "position"))
                .transpose()?,
            coordinates,
            spin: k
                .map
                .get("spin")
                .map(|e| self.value_expr(&e.value, "spin"))
                .transpose()?,
            loc: self.loc(b.span),
        })
    }

    fn inertia(&self, v: &Value) -> Result<Spanned<InertiaSpec>, Error> {
        let loc = self.loc(v.span);
        match &v.kind {
            ValueKind::List(items) => {
                if items.len() != 3 {
                    return Err(self.err(
                        v.span,
                        format!(
                            "inertia needs 3 principal moments [Ixx, Iyy, Izz], found {}",
                            items.len()
                        ),
                    ));
                }
                Ok(Spanned::new(
                    InertiaSpec::Principal([
                        self.value_expr(&items[0], "inertia")?,
                        self.value_expr(&items[1], "inertia")?,
                        self.value_expr(&items[2], "inertia")?,
                    ]),
                    loc,
                ))
            }
            ValueKind::Map(entries) => {
                const KEYS: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];
                let k = self.keys(entries, &KEYS, "an inertia tensor")?;
                let mut vals: [Option<ExprSrc>; 6] = Default::default();
                for (j, key) in KEYS.iter().enumerate() {
                    if let Some(e) = k.map.get(key) {
                        vals[j] = Some(self.value_expr(&e.value, "inertia")?);
                    } else if j < 3 {
                        return Err(self.err(
                            v.span,
                            format!("inertia tensor is missing '{key}'"),
                        ));
                    }
                }
                let vals = vals.map(|v| v.unwrap_or_else(|| ExprSrc::synthetic("0")));
                Ok(Spanned::new(InertiaSpec::Tensor(vals), loc))
            }
            _ => Err(self.err(
                v.span,
                format!(
                    "inertia: expected principal moments [Ixx, Iyy, Izz] or a tensor {{xx, yy, zz, xy, xz, yz}}, found {}",
                    v.describe()
                ),
            )),
        }
    }

    fn attach(&self, a: &Attach) -> Result<AttachSpec, Error> {
        Ok(AttachSpec {
            body: self.name(&a.body)?,
            at: a.at.as_ref().map(|v| self.vec3(v, "at")).transpose()?,
            loc: self.loc(a.span),
        })
    }

    fn direction(&self, v: &Value) -> Result<DirectionSpec, Error> {
        if let ValueKind::List(_) = v.kind {
            return Ok(DirectionSpec::Vector(self.vec3(v, "direction")?));
        }
        let t = self.value_text(v, "direction")?;
        match Coord::parse(&t.value) {
            Some(c) if !c.is_rotation() => Ok(DirectionSpec::Axis(Spanned::new(c, t.loc))),
            _ => Err(Error::input(
                t.loc,
                format!(
                    "unknown direction '{}' (expected x, y, z or a vector [ux, uy, uz])",
                    t.value
                ),
            )),
        }
    }

    fn element(&self, e: &Element) -> Result<ElementSpec, Error> {
        let ty = e.kind.text.as_str();
        let allowed = crate::spec::element_type_keys(ty)
            .expect("the grammar admits only known element types");
        let k = self.keys(&e.entries, allowed, &format!("a {ty} element"))?;
        let name = self.name(&e.name)?;
        let loc = self.loc(e.span);
        let missing = |field: &str| {
            Error::input(
                loc.clone(),
                format!("{ty} element '{}' needs '{field}'", name.value),
            )
        };
        let get = |key: &str| k.map.get(key).map(|en| &en.value);
        let ex = |key: &str| get(key).map(|v| self.value_expr(v, key)).transpose();
        let v3 = |key: &str| get(key).map(|v| self.vec3(v, key)).transpose();
        let txt = |key: &str| get(key).map(|v| self.value_text(v, key)).transpose();
        let boo = |key: &str| get(key).map(|v| self.value_bool(v, key)).transpose();
        let tab = |key: &str, row: &str| -> Result<Option<TableSpec>, Error> {
            let Some(v) = get(key) else { return Ok(None) };
            let rows = self.list(v, key)?;
            let mut out = Vec::new();
            for r in rows {
                let pair = self.list(r, "table row")?;
                if pair.len() != 2 {
                    return Err(self.err(
                        r.span,
                        format!("a {key} row is {row}, found {} values", pair.len()),
                    ));
                }
                out.push([
                    self.value_expr(&pair[0], key)?,
                    self.value_expr(&pair[1], key)?,
                ]);
            }
            Ok(Some(Spanned::new(out, self.loc(v.span))))
        };
        let dirn = |key: &str| get(key).map(|v| self.direction(v)).transpose();
        let kind = match ty {
            "spring_damper" => ElementKindSpec::SpringDamper {
                stiffness: v3("stiffness")?,
                damping: v3("damping")?,
                rotational_stiffness: v3("rotational_stiffness")?,
                rotational_damping: v3("rotational_damping")?,
                preload: v3("preload")?,
                frame: match get("frame") {
                    None => None,
                    Some(v) => {
                        let ValueKind::Map(entries) = &v.kind else {
                            return Err(self.err(
                                v.span,
                                format!(
                                    "frame: expected a block {{roll: .., pitch: .., yaw: ..}}, found {}",
                                    v.describe()
                                ),
                            ));
                        };
                        let f = self.keys(entries, &["roll", "pitch", "yaw"], "a frame")?;
                        let angle = |a: &str| {
                            f.map
                                .get(a)
                                .map(|en| self.value_expr(&en.value, a))
                                .transpose()
                        };
                        Some(FrameSpec {
                            roll: angle("roll")?,
                            pitch: angle("pitch")?,
                            yaw: angle("yaw")?,
                            loc: self.loc(v.span),
                        })
                    }
                },
            },
            "series_spring_damper" => ElementKindSpec::SeriesSpringDamper {
                direction: self.direction(get("direction").ok_or_else(|| missing("direction"))?)?,
                stiffness: ex("stiffness")?.ok_or_else(|| missing("stiffness"))?,
                damping: ex("damping")?.ok_or_else(|| missing("damping"))?,
            },
            "bump_stop" => {
                let table = tab("table", "[compression, force]")?;
                let stiffness = ex("stiffness")?;
                if table.is_none() && stiffness.is_none() {
                    return Err(Error::input(
                        loc,
                        format!(
                            "bump_stop element '{}' needs a force 'table' or a 'stiffness'",
                            name.value
                        ),
                    ));
                }
                ElementKindSpec::BumpStop {
                    direction: self
                        .direction(get("direction").ok_or_else(|| missing("direction"))?)?,
                    clearance: ex("clearance")?.ok_or_else(|| missing("clearance"))?,
                    table,
                    stiffness,
                }
            }
            "torsion" => {
                let axis = txt("axis")?.ok_or_else(|| missing("axis"))?;
                let c = match Coord::parse(&axis.value) {
                    Some(c) if c.is_rotation() => c,
                    _ => {
                        return Err(Error::input(
                            axis.loc,
                            format!(
                                "unknown torsion axis '{}' (expected roll, pitch or yaw)",
                                axis.value
                            ),
                        ));
                    }
                };
                ElementKindSpec::Torsion {
                    axis: Spanned::new(c, axis.loc),
                    stiffness: ex("stiffness")?.ok_or_else(|| missing("stiffness"))?,
                    damping: ex("damping")?,
                }
            }
            "friction" => ElementKindSpec::Friction(Box::new(FrictionSpec {
                direction: dirn("direction")?.ok_or_else(|| missing("direction"))?,
                slip_force: ex("slip_force")?,
                friction: ex("friction")?,
                normal_direction: dirn("normal_direction")?,
                normal_stiffness: ex("normal_stiffness")?,
                normal_preload: ex("normal_preload")?,
                stick_stiffness: ex("stick_stiffness")?
                    .ok_or_else(|| missing("stick_stiffness"))?,
            })),
            "tabulated" if get("force_deflection").is_none() && get("force_velocity").is_none() => {
                return Err(Error::input(
                    loc,
                    format!(
                        "tabulated element '{}' needs a 'force_deflection' or a 'force_velocity' table",
                        name.value
                    ),
                ));
            }
            "tabulated" => ElementKindSpec::Tabulated(Box::new(TabulatedSpec {
                direction: dirn("direction")?.ok_or_else(|| missing("direction"))?,
                force_deflection: tab("force_deflection", "[deflection, force]")?,
                unloading: tab("unloading", "[deflection, force]")?,
                force_velocity: tab("force_velocity", "[velocity, force]")?,
                stick_stiffness: ex("stick_stiffness")?,
            })),
            "air_spring" => ElementKindSpec::AirSpring(Box::new(AirSpringSpec {
                direction: dirn("direction")?,
                area_stiffness: ex("area_stiffness")?,
                bag_stiffness: ex("bag_stiffness")?.ok_or_else(|| missing("bag_stiffness"))?,
                reservoir_stiffness: ex("reservoir_stiffness")?,
                orifice_damping: ex("orifice_damping")?,
                shear_stiffness: ex("shear_stiffness")?,
                preload: v3("preload")?,
            })),
            "force_law" => ElementKindSpec::ForceLaw {
                direction: self.direction(get("direction").ok_or_else(|| missing("direction"))?)?,
                force: ex("force")?.ok_or_else(|| missing("force"))?,
            },
            _ => {
                let both =
                    |one: &str, l: &str, r: &str| -> Result<[Option<Spanned<String>>; 2], Error> {
                        let one = txt(one)?;
                        Ok([txt(l)?.or_else(|| one.clone()), txt(r)?.or(one)])
                    };
                let radius = ex("radius")?;
                ElementKindSpec::WheelRail(Box::new(WheelRailSpec {
                    wheel: both("wheel", "wheel_left", "wheel_right")?,
                    rail: both("rail", "rail_left", "rail_right")?,
                    table: txt("contact_table")?,
                    inclination: txt("inclination")?,
                    gauge: ex("gauge")?,
                    flange_back: ex("flange_back")?,
                    radius: [
                        ex("radius_left")?.or_else(|| radius.clone()),
                        ex("radius_right")?.or(radius),
                    ],
                    roll: boo("roll")?,
                    y_max: ex("y_max")?,
                    y_step: ex("y_step")?,
                    creep: txt("creep")?,
                    friction: ex("friction")?,
                    normal: txt("normal")?,
                    young: ex("young")?,
                    poisson: ex("poisson")?,
                    shear: ex("shear")?,
                    derailment: txt("derailment")?,
                    stop_on_lift_off: boo("stop_on_lift_off")?,
                    normal_damping: ex("normal_damping")?,
                    creep_scale: ex("creep_scale")?,
                    loc: loc.clone(),
                }))
            }
        };
        let (from, to) = match (&e.ends, ty == "wheel_rail") {
            (Ends::On(ws), true) => {
                let ws = self.name(ws)?;
                (
                    AttachSpec {
                        body: Spanned::new(
                            crate::compile::flatten::GROUND.to_string(),
                            ws.loc.clone(),
                        ),
                        at: None,
                        loc: ws.loc.clone(),
                    },
                    AttachSpec {
                        loc: ws.loc.clone(),
                        body: ws,
                        at: None,
                    },
                )
            }
            (Ends::Between { from, to }, false) => (self.attach(from)?, self.attach(to)?),
            (Ends::On(ws), false) => {
                return Err(self.err(
                    ws.span,
                    format!("a {ty} element connects two bodies: write 'from A to B'"),
                ));
            }
            (Ends::Between { from, .. }, true) => {
                return Err(self.err(
                    from.span,
                    "a wheel_rail element runs a wheelset on the track: write 'on WHEELSET'",
                ));
            }
        };
        Ok(ElementSpec {
            name,
            from,
            to,
            kind,
            loc,
        })
    }

    fn instance(&self, i: &Instance) -> Result<InstanceSpec, Error> {
        Ok(InstanceSpec {
            name: self.name(&i.name)?,
            template: self.name(&i.template)?,
            offset: i.at.as_ref().map(|v| self.vec3(v, "at")).transpose()?,
            parameters: self.params(&i.args)?,
            loc: self.loc(i.span),
        })
    }

    fn output(&self, o: &Output) -> Result<OutputSpec, Error> {
        let target_name = self.name(&o.target)?;
        let target = match o.target_kind {
            vehicle::OutputTarget::Body => OutputTarget::Body {
                body: target_name,
                at: o.at.as_ref().map(|v| self.vec3(v, "at")).transpose()?,
            },
            vehicle::OutputTarget::Element => {
                if let Some(at) = &o.at {
                    return Err(self.err(at.span, "'at' applies to body outputs only"));
                }
                OutputTarget::Element(target_name)
            }
        };
        let what = match &o.what {
            vehicle::OutputWhat::Channel(c) => {
                if o.target_kind == vehicle::OutputTarget::Body {
                    return Err(self.err(
                        c.span,
                        "'channel' names a channel of an element: write 'output element NAME channel ...'",
                    ));
                }
                OutputWhat::Channel(Spanned::new(self.interpolate(c)?, self.loc(c.span)))
            }
            vehicle::OutputWhat::Component {
                quantity,
                direction,
            } => {
                let q = Quantity::parse(&quantity.text).ok_or_else(|| {
                    self.err(
                        quantity.span,
                        format!(
                            "unknown quantity '{}' (expected displacement, velocity, acceleration, force or deflection)",
                            quantity.text
                        ),
                    )
                })?;
                let d = self.coord(
                    &Value {
                        kind: ValueKind::Word(direction.text.clone()),
                        span: direction.span,
                    },
                    "direction",
                )?;
                OutputWhat::Component {
                    quantity: Spanned::new(q, self.loc(quantity.span)),
                    direction: d,
                }
            }
        };
        Ok(OutputSpec {
            name: o.name.as_ref().map(|n| self.name(n)).transpose()?,
            target,
            what,
            loc: self.loc(o.span),
        })
    }

    /// Initial conditions: positions first, then velocities, merged per coordinate (the order
    /// the YAML front end gives them).
    fn initial(entries: &[(bool, Spanned<String>, ExprSrc)]) -> Result<Vec<InitialSpec>, Error> {
        let mut out: Vec<InitialSpec> = Vec::new();
        for pass_velocity in [false, true] {
            for (is_velocity, key, expr) in entries {
                if *is_velocity != pass_velocity {
                    continue;
                }
                let loc = key.loc.clone();
                let Some((body, coord)) = key.value.rsplit_once('.') else {
                    return Err(Error::input(
                        loc,
                        format!(
                            "initial condition '{}' should read <body>.<coordinate>, e.g. carbody.z",
                            key.value
                        ),
                    ));
                };
                let coord = Coord::parse(coord).ok_or_else(|| {
                    Error::input(
                        loc.clone(),
                        format!(
                            "unknown coordinate '{coord}' (expected x, y, z, roll, pitch or yaw)"
                        ),
                    )
                })?;
                if let Some(existing) = out
                    .iter_mut()
                    .find(|i| i.body.value == body && i.coord.value == coord)
                {
                    if *is_velocity {
                        existing.velocity = Some(expr.clone());
                    } else {
                        existing.value = Some(expr.clone());
                    }
                } else {
                    out.push(InitialSpec {
                        body: Spanned::new(body.to_string(), loc.clone()),
                        coord: Spanned::new(coord, loc.clone()),
                        value: (!is_velocity).then(|| expr.clone()),
                        velocity: is_velocity.then(|| expr.clone()),
                        loc,
                    });
                }
            }
        }
        Ok(out)
    }

    fn simulation(&self, entries: &[Entry], span: (usize, usize)) -> Result<SimulationSpec, Error> {
        let k = self.keys(entries, SIMULATION_KEYS, "the simulation section")?;
        let get = |key: &str| k.map.get(key).map(|en| &en.value);
        let ex = |key: &str| get(key).map(|v| self.value_expr(v, key)).transpose();
        let start = match get("start") {
            None => None,
            Some(v) => {
                let t = self.value_text(v, "start")?;
                let kind = match t.value.as_str() {
                    "equilibrium" => StartKind::Equilibrium,
                    "nominal" => StartKind::Nominal,
                    other => {
                        return Err(Error::input(
                            t.loc,
                            format!("unknown start '{other}' (expected equilibrium or nominal)"),
                        ));
                    }
                };
                Some(Spanned::new(kind, t.loc))
            }
        };
        Ok(SimulationSpec {
            duration: ex("duration")?,
            output_rate: ex("output_rate")?,
            integrator: get("integrator")
                .map(|v| self.value_text(v, "integrator"))
                .transpose()?,
            rtol: ex("rtol")?,
            atol: ex("atol")?,
            max_step: ex("max_step")?,
            start,
            loc: Some(self.loc(span)),
        })
    }

    fn track(&self, entries: &[Entry], span: (usize, usize)) -> Result<TrackSpec, Error> {
        let k = self.keys(entries, TRACK_KEYS, "the track section")?;
        let loc = self.loc(span);
        let get = |key: &str| k.map.get(key).map(|en| &en.value);
        let ex = |key: &str| get(key).map(|v| self.value_expr(v, key)).transpose();
        let txt = |key: &str| get(key).map(|v| self.value_text(v, key)).transpose();
        let source = match (get("record"), get("spectrum"), get("spectrum_table")) {
            (Some(rec), None, None) => {
                for name in ["seed", "length", "dx", "band"] {
                    if let Some(v) = get(name) {
                        return Err(self.err(
                            v.span,
                            format!(
                                "'{name}' applies to a synthetic track (spectrum), not to a record"
                            ),
                        ));
                    }
                }
                TrackSourceSpec::Record(self.value_text(rec, "record")?)
            }
            (None, name, table) if name.is_some() || table.is_some() => {
                if name.is_some() && table.is_some() {
                    return Err(Error::input(
                        loc,
                        "give either 'spectrum' or 'spectrum_table', not both",
                    ));
                }
                let band = match get("band") {
                    None => None,
                    Some(v) => {
                        let items = self.list(v, "band")?;
                        if items.len() != 2 {
                            return Err(self.err(
                                v.span,
                                format!(
                                    "band needs 2 wavelengths [min, max], found {}",
                                    items.len()
                                ),
                            ));
                        }
                        Some(Spanned::new(
                            [
                                self.value_expr(&items[0], "band")?,
                                self.value_expr(&items[1], "band")?,
                            ],
                            self.loc(v.span),
                        ))
                    }
                };
                TrackSourceSpec::Spectrum {
                    name: txt("spectrum")?,
                    table: txt("spectrum_table")?,
                    seed: ex("seed")?,
                    length: ex("length")?,
                    dx: ex("dx")?,
                    band,
                }
            }
            _ => {
                return Err(Error::input(
                    loc,
                    "a track needs either a 'record' file or a 'spectrum' (or 'spectrum_table')",
                ));
            }
        };
        Ok(TrackSpec {
            source,
            start: ex("start")?,
            taper: ex("taper")?,
            run_in: ex("run_in")?,
            half_base: ex("half_base")?,
            loc,
        })
    }
}

fn item_words(it: &Item) -> &'static str {
    match it {
        Item::Model(_) => "'model'",
        Item::Description(_) => "'description'",
        Item::Setting { .. } => "'gravity' or 'speed'",
        Item::Template(_) => "a template",
        Item::Output(_) => "an output",
        Item::Initial { .. } => "an initial condition",
        Item::Section { .. } => "a section",
        _ => "this item",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_text(text: &str) -> Result<Spec, Error> {
        parse(&SourceFile::new("m.vdl", text.to_string()))
    }

    const QUARTER: &str = r#"model "quarter car"
parameters {
  m_s = 250
  k_s = 2 * 8000
}
body sprung {
  mass m_s
  inertia [1, 1, 1]
  position [0, 0, 0.5]
  free [z]
}
body wheel { mass 40  prescribed {y: 0.01*sin(t)} }
spring_damper suspension from wheel to sprung at [0, 0, -0.1] {
  stiffness [0, 0, k_s]
}
simulation { duration 2 }
initial { sprung.z = 0.01 }
"#;

    #[test]
    fn lowers_a_model_with_spans() {
        let s = parse_text(QUARTER).unwrap_or_else(|e| panic!("{}", e.render()));
        assert_eq!(s.name.value, "quarter car");
        assert_eq!(s.parameters.len(), 2);
        assert_eq!(s.parameters[1].value.text, "2 * 8000");
        assert_eq!(s.parameters[1].value.loc.prefix().unwrap(), "m.vdl:4:9");
        assert_eq!(s.bodies[0].mass.text, "m_s");
        assert_eq!(s.bodies[0].mass.loc.prefix().unwrap(), "m.vdl:7:8");
        let e = &s.elements[0];
        assert_eq!(e.from.body.value, "wheel");
        assert_eq!(e.to.body.value, "sprung");
        assert!(e.to.at.is_some());
        assert_eq!(s.initial[0].body.value, "sprung");
        assert!(matches!(
            s.bodies[1].coordinates[0].motion,
            CoordMotion::Prescribed(_)
        ));
        // the expression's sub-spans map into the file
        let sub = s.parameters[1].value.sub_location(4, 8);
        assert_eq!(sub.prefix().unwrap(), "m.vdl:4:13");
    }

    #[test]
    fn loops_fill_in_names_and_expressions() {
        let text = "model m
template t(x = 0) {
  for (w, s) in [(a, 1), (b, -1)] {
    body ws_{w} { mass 10  position [x + s * 2, 0, 0] free [z] }
    spring_damper k_{w} from ground to ws_{w} { stiffness [0, 0, 1e5 * s] }
  }
}
for i in 1..2 { instance bogie{i} = t(x = 3 * i) }
";
        let s = parse_text(text).unwrap_or_else(|e| panic!("{}", e.render()));
        let t = &s.templates[0];
        let names: Vec<_> = t.bodies.iter().map(|b| b.name.value.as_str()).collect();
        assert_eq!(names, ["ws_a", "ws_b"]);
        let p = &t.bodies[1].position.as_ref().unwrap().value[0];
        assert_eq!(p.text, "x + (-1) * 2");
        assert_eq!(p.loc.prefix().unwrap(), "m.vdl:4:38");
        assert_eq!(t.elements[1].to.body.value, "ws_b");
        let insts: Vec<_> = s
            .instances
            .iter()
            .map(|i| (i.name.value.as_str(), i.parameters[0].value.text.as_str()))
            .collect();
        assert_eq!(insts, [("bogie1", "3 * 1"), ("bogie2", "3 * 2")]);
    }

    #[test]
    fn errors_point_at_the_offending_text() {
        let cases = [
            (
                "model m\nbody b { mass 1 colour 3 }\n",
                "m.vdl:2:17",
                "'colour' is not a key of a body",
            ),
            ("model m\nbody b { mass }\n", "m.vdl:2:15", "expected"),
            (
                "model m\nbody b { inertia [1, 2, 3] }\n",
                "m.vdl:2:1",
                "needs a 'mass'",
            ),
            (
                "model m\nbody b { mass [1, 2] }\n",
                "m.vdl:2:15",
                "found a list",
            ),
            (
                "model m\nbody b { mass 1 mass 2 }\n",
                "m.vdl:2:17",
                "given twice",
            ),
            ("body b { mass 1 }\n", "m.vdl:1:1", "no name"),
            (
                "model m\nspring_damper s from a to b { clearance 1 }\n",
                "m.vdl:2:31",
                "'clearance' is not a key of a spring_damper",
            ),
            (
                "model m\nwheel_rail c from a to b {}\n",
                "m.vdl:2:19",
                "'on WHEELSET'",
            ),
            (
                "model m\nspring_damper s on a {}\n",
                "m.vdl:2:20",
                "'from A to B'",
            ),
            (
                "model m\nbody b_{i} { mass 1 }\n",
                "m.vdl:2:6",
                "no loop variable",
            ),
            (
                "model m\nfor i in [1, 2] { body b_{i} { mass 1 free [w] } }\n",
                "m.vdl:2:45",
                "unknown coordinate 'w'",
            ),
            (
                "model m\nfor (i, j) in [1, 2] { }\n",
                "m.vdl:2:16",
                "2 variables",
            ),
            (
                "model m\nfor i in 1..100000000 { }\n",
                "m.vdl:2:10",
                "at most",
            ),
            (
                "model m\ntemplate t { output body b displacement z }\n",
                "m.vdl:2:14",
                "expected 'body'",
            ),
            (
                "model m\ntemplate t { for i in 1..2 { output body b displacement z } }\n",
                "m.vdl:2:30",
                "top level",
            ),
            (
                "model m\noutput body b jerk z\n",
                "m.vdl:2:15",
                "unknown quantity 'jerk'",
            ),
            (
                "model m\nsimulation { start hot }\n",
                "m.vdl:2:20",
                "unknown start 'hot'",
            ),
            ("model m\ntrack { seed 1 }\n", "m.vdl:2:1", "a track needs"),
            ("", "m.vdl", "empty"),
        ];
        for (text, prefix, words) in cases {
            let e = parse_text(text).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("{prefix}:")) || e.starts_with(prefix) && prefix == "m.vdl",
                "{text:?}: {e}"
            );
            assert!(e.contains(words), "{text:?}: {e}");
        }
    }
}
