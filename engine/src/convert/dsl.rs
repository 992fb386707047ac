//! A [`Spec`] in the vehicle description language (`.vdl`).

use std::fmt::Write as _;

use super::fields::{Field, element_fields, is_name, quoted, simulation_fields, track_fields};
use crate::diag::Error;
use crate::spec::{
    AttachSpec, BodySpec, CoordMotion, ElementKindSpec, ElementSpec, ExprSrc, InertiaSpec,
    InstanceSpec, OutputSpec, OutputTarget, OutputWhat, ParamSpec, Spanned, Spec, Vec3Src,
};

/// A JSON value (a serde section such as the analysis configuration) in DSL syntax.
fn dsl_json(v: &serde_json::Value, ind: &str, out: &mut String) {
    use serde_json::Value as J;
    match v {
        J::Null => out.push_str("null"),
        J::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        J::Number(n) => out.push_str(&n.to_string()),
        J::String(s) => out.push_str(&quoted(s)),
        J::Array(items) => {
            out.push('[');
            for (k, i) in items.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                dsl_json(i, ind, out);
            }
            out.push(']');
        }
        J::Object(m) => {
            if m.is_empty() {
                out.push_str("{}");
                return;
            }
            out.push_str("{\n");
            let inner = format!("{ind}  ");
            for (k, v) in m {
                out.push_str(&inner);
                if is_name(k) && !k.contains('.') {
                    out.push_str(k);
                } else {
                    out.push_str(&quoted(k));
                }
                out.push(' ');
                dsl_json(v, &inner, out);
                out.push('\n');
            }
            out.push_str(ind);
            out.push('}');
        }
    }
}

// ------------------------------------------------------------------ DSL

/// Text a `.vdl` word can hold unquoted.
fn is_word(s: &str) -> bool {
    !s.is_empty()
        && !s.chars().any(|c| {
            c.is_whitespace()
                || matches!(c, '#' | '{' | '}' | '[' | ']' | '(' | ')' | ',' | '"' | '=')
        })
        && !s.contains("//")
}

fn dsl_word(s: &str) -> String {
    if is_word(s) { s.to_string() } else { quoted(s) }
}

struct Dsl<'a> {
    spec: &'a Spec,
    out: String,
}

impl Dsl<'_> {
    fn name(n: &Spanned<String>) -> Result<String, Error> {
        if is_name(&n.value) {
            Ok(n.value.clone())
        } else {
            Err(Error::input(
                n.loc.clone(),
                format!(
                    "'{}' cannot be written as a name of the DSL (letters, digits, '_' and '.' only)",
                    n.value
                ),
            ))
        }
    }

    fn expr(e: &ExprSrc) -> Result<String, Error> {
        let t = e.text.trim();
        // an expression parses alone and contains no comment: it then reads back the same
        if t.is_empty()
            || t.contains('#')
            || t.contains("//")
            || grammar::parse_expression(t).is_err()
        {
            return Err(Error::input(
                e.loc.clone(),
                format!("'{}' is not an expression the DSL can hold", e.text),
            ));
        }
        Ok(e.text.clone())
    }

    fn vec3(v: &Vec3Src) -> Result<String, Error> {
        Ok(format!(
            "[{}, {}, {}]",
            Self::expr(&v.value[0])?,
            Self::expr(&v.value[1])?,
            Self::expr(&v.value[2])?
        ))
    }

    fn field(v: &Field) -> Result<String, Error> {
        Ok(match v {
            Field::Expr(e) => Self::expr(e)?,
            Field::Vec3(v) | Field::Direction(_, Some(v)) => Self::vec3(v)?,
            Field::Text(t) => dsl_word(t),
            Field::Bool(b) => b.to_string(),
            Field::Direction(axis, None) => axis.clone(),
            Field::Table(rows) => {
                let rows: Vec<String> = rows
                    .iter()
                    .map(|r| Ok(format!("[{}, {}]", Self::expr(&r[0])?, Self::expr(&r[1])?)))
                    .collect::<Result<_, Error>>()?;
                format!("[{}]", rows.join(", "))
            }
            Field::Pair(p) => format!("[{}, {}]", Self::expr(&p[0])?, Self::expr(&p[1])?),
            Field::Frame(angles) => {
                let parts: Vec<String> = angles
                    .iter()
                    .map(|(k, v)| Ok(format!("{k}: {}", Self::expr(v)?)))
                    .collect::<Result<_, Error>>()?;
                format!("{{{}}}", parts.join(", "))
            }
        })
    }

    fn params(&mut self, ind: &str, ps: &[ParamSpec]) -> Result<(), Error> {
        if ps.is_empty() {
            return Ok(());
        }
        let _ = writeln!(self.out, "{ind}parameters {{");
        let width = ps.iter().map(|p| p.name.value.len()).max().unwrap_or(0);
        for p in ps {
            let n = Self::name(&p.name)?;
            let _ = writeln!(self.out, "{ind}  {n:width$} = {}", Self::expr(&p.value)?);
        }
        let _ = writeln!(self.out, "{ind}}}");
        Ok(())
    }

    fn body(&mut self, ind: &str, b: &BodySpec) -> Result<(), Error> {
        let _ = writeln!(self.out, "{ind}body {} {{", Self::name(&b.name)?);
        let _ = writeln!(self.out, "{ind}  mass {}", Self::expr(&b.mass)?);
        if let Some(i) = &b.inertia {
            match &i.value {
                InertiaSpec::Principal(p) => {
                    let _ = writeln!(
                        self.out,
                        "{ind}  inertia [{}, {}, {}]",
                        Self::expr(&p[0])?,
                        Self::expr(&p[1])?,
                        Self::expr(&p[2])?
                    );
                }
                InertiaSpec::Tensor(t) => {
                    let keys = ["xx", "yy", "zz", "xy", "xz", "yz"];
                    let parts: Vec<String> = keys
                        .iter()
                        .zip(t)
                        .map(|(k, v)| Ok(format!("{k}: {}", Self::expr(v)?)))
                        .collect::<Result<_, Error>>()?;
                    let _ = writeln!(self.out, "{ind}  inertia {{{}}}", parts.join(", "));
                }
            }
        }
        if let Some(p) = &b.position {
            let _ = writeln!(self.out, "{ind}  position {}", Self::vec3(p)?);
        }
        let free: Vec<&str> = b
            .coordinates
            .iter()
            .filter(|c| matches!(c.motion, CoordMotion::Free))
            .map(|c| c.coord.value.name())
            .collect();
        if !free.is_empty() {
            let _ = writeln!(self.out, "{ind}  free [{}]", free.join(", "));
        }
        let mut prescribed = Vec::new();
        for c in &b.coordinates {
            match &c.motion {
                CoordMotion::Free => {}
                CoordMotion::Track(_) => {
                    prescribed.push(format!("{}: track", c.coord.value.name()));
                }
                CoordMotion::Prescribed(e) => {
                    prescribed.push(format!("{}: {}", c.coord.value.name(), Self::expr(e)?));
                }
            }
        }
        if !prescribed.is_empty() {
            let _ = writeln!(self.out, "{ind}  prescribed {{{}}}", prescribed.join(", "));
        }
        if let Some(s) = &b.spin {
            let _ = writeln!(self.out, "{ind}  spin {}", Self::expr(s)?);
        }
        let _ = writeln!(self.out, "{ind}}}");
        Ok(())
    }

    fn attach(a: &AttachSpec) -> Result<String, Error> {
        let n = Self::name(&a.body)?;
        Ok(match &a.at {
            None => n,
            Some(at) => format!("{n} at {}", Self::vec3(at)?),
        })
    }

    fn element(&mut self, ind: &str, e: &ElementSpec) -> Result<(), Error> {
        let ends = if matches!(e.kind, ElementKindSpec::WheelRail(_)) {
            format!("on {}", Self::name(&e.to.body)?)
        } else {
            format!(
                "from {} to {}",
                Self::attach(&e.from)?,
                Self::attach(&e.to)?
            )
        };
        let _ = write!(
            self.out,
            "{ind}{} {} {ends}",
            e.kind.type_name(),
            Self::name(&e.name)?
        );
        let fields = element_fields(e);
        if fields.is_empty() {
            self.out.push('\n');
            return Ok(());
        }
        self.out.push_str(" {\n");
        for (k, v) in &fields {
            let _ = writeln!(self.out, "{ind}  {k} {}", Self::field(v)?);
        }
        let _ = writeln!(self.out, "{ind}}}");
        Ok(())
    }

    fn instance(&mut self, ind: &str, i: &InstanceSpec) -> Result<(), Error> {
        let _ = write!(
            self.out,
            "{ind}instance {} = {}",
            Self::name(&i.name)?,
            Self::name(&i.template)?
        );
        if !i.parameters.is_empty() {
            let ps: Vec<String> = i
                .parameters
                .iter()
                .map(|p| {
                    Ok(format!(
                        "{} = {}",
                        Self::name(&p.name)?,
                        Self::expr(&p.value)?
                    ))
                })
                .collect::<Result<_, Error>>()?;
            let _ = write!(self.out, "({})", ps.join(", "));
        }
        if let Some(o) = &i.offset {
            let _ = write!(self.out, " at {}", Self::vec3(o)?);
        }
        self.out.push('\n');
        Ok(())
    }

    fn group(
        &mut self,
        ind: &str,
        bodies: &[BodySpec],
        elements: &[ElementSpec],
        instances: &[InstanceSpec],
    ) -> Result<(), Error> {
        for b in bodies {
            self.body(ind, b)?;
        }
        for e in elements {
            self.element(ind, e)?;
        }
        for i in instances {
            self.instance(ind, i)?;
        }
        Ok(())
    }

    fn output(&mut self, o: &OutputSpec) -> Result<(), Error> {
        self.out.push_str("output ");
        if let Some(n) = &o.name {
            let _ = write!(self.out, "{}: ", Self::name(n)?);
        }
        match &o.target {
            OutputTarget::Body { body, at } => {
                let _ = write!(self.out, "body {}", Self::name(body)?);
                if let Some(at) = at {
                    let _ = write!(self.out, " at {}", Self::vec3(at)?);
                }
            }
            OutputTarget::Element(e) => {
                let _ = write!(self.out, "element {}", Self::name(e)?);
            }
        }
        match &o.what {
            OutputWhat::Component {
                quantity,
                direction,
            } => {
                let _ = writeln!(
                    self.out,
                    " {} {}",
                    quantity.value.name(),
                    direction.value.name()
                );
            }
            OutputWhat::Channel(c) => {
                if !is_word(&c.value) {
                    return Err(Error::input(
                        c.loc.clone(),
                        format!("channel '{}' cannot be written in the DSL", c.value),
                    ));
                }
                let _ = writeln!(self.out, " channel {}", c.value);
            }
        }
        Ok(())
    }

    fn write(mut self) -> Result<String, Error> {
        let spec = self.spec;
        let _ = writeln!(
            self.out,
            "# Written by `engine convert` from {}.",
            spec.path.display()
        );
        let name = if is_name(&spec.name.value) {
            spec.name.value.clone()
        } else {
            quoted(&spec.name.value)
        };
        let _ = writeln!(self.out, "model {name}");
        if let Some(d) = &spec.description {
            let _ = writeln!(self.out, "description {}", quoted(d));
        }
        if !spec.parameters.is_empty() {
            self.out.push('\n');
            self.params("", &spec.parameters)?;
        }
        if let Some(g) = &spec.gravity {
            let _ = writeln!(self.out, "gravity = {}", Self::expr(g)?);
        }
        if let Some(s) = &spec.speed {
            let _ = writeln!(self.out, "speed = {}", Self::expr(s)?);
        }
        for t in &spec.templates {
            self.out.push('\n');
            let _ = writeln!(self.out, "template {} {{", Self::name(&t.name)?);
            self.params("  ", &t.parameters)?;
            self.group("  ", &t.bodies, &t.elements, &t.instances)?;
            self.out.push_str("}\n");
        }
        self.out.push('\n');
        self.group("", &spec.bodies, &spec.elements, &spec.instances)?;
        if !spec.outputs.is_empty() {
            self.out.push('\n');
            for o in &spec.outputs {
                self.output(o)?;
            }
        }
        for velocity in [false, true] {
            let entries: Vec<String> = spec
                .initial
                .iter()
                .filter_map(|i| {
                    let v = if velocity { &i.velocity } else { &i.value };
                    v.as_ref().map(|v| {
                        Ok(format!(
                            "  {}.{} = {}",
                            Self::name(&i.body)?,
                            i.coord.value.name(),
                            Self::expr(v)?
                        ))
                    })
                })
                .collect::<Result<_, Error>>()?;
            if !entries.is_empty() {
                let _ = writeln!(
                    self.out,
                    "\n{} {{\n{}\n}}",
                    if velocity {
                        "initial_velocity"
                    } else {
                        "initial"
                    },
                    entries.join("\n")
                );
            }
        }
        let sim = simulation_fields(spec);
        if !sim.is_empty() || spec.simulation.loc.is_some() {
            self.out.push_str("\nsimulation {\n");
            for (k, v) in &sim {
                let _ = writeln!(self.out, "  {k} {}", Self::field(v)?);
            }
            self.out.push_str("}\n");
        }
        if let Some(t) = track_fields(spec) {
            self.out.push_str("\ntrack {\n");
            for (k, v) in &t {
                let _ = writeln!(self.out, "  {k} {}", Self::field(v)?);
            }
            self.out.push_str("}\n");
        }
        if let Some(a) = &spec.analysis {
            let v = serde_json::to_value(&a.value)
                .map_err(|e| Error::input(a.loc.clone(), format!("analysis section: {e}")))?;
            self.out.push_str("\nanalysis ");
            dsl_json(&v, "", &mut self.out);
            self.out.push('\n');
        }
        Ok(self.out)
    }
}

/// Write a specification as a DSL (`.vdl`) model file.
pub fn to_dsl(spec: &Spec) -> Result<String, Error> {
    Dsl {
        spec,
        out: String::new(),
    }
    .write()
}
