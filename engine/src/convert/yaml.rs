//! A [`Spec`] as a YAML model file.

use std::fmt::Write as _;

use super::fields::{Field, element_fields, is_name, quoted, simulation_fields, track_fields};
use crate::spec::{
    AttachSpec, BodySpec, CoordMotion, ElementKindSpec, ElementSpec, ExprSrc, InertiaSpec,
    InstanceSpec, OutputSpec, OutputTarget, OutputWhat, ParamSpec, Spec, TemplateSpec, Vec3Src,
};

// ------------------------------------------------------------------ YAML

/// A YAML scalar that reads back as the same text.
fn yaml_str(s: &str) -> String {
    let lower = s.to_ascii_lowercase();
    let special = matches!(
        lower.as_str(),
        "true" | "false" | "null" | "yes" | "no" | "on" | "off" | "y" | "n" | "~"
    );
    if is_name(s) && !special {
        s.to_string()
    } else {
        quoted(s)
    }
}

/// An expression as a YAML scalar: numbers plain when YAML reads them back to the same text.
fn yaml_expr(e: &ExprSrc) -> String {
    let t = e.text.as_str();
    let int_same = t.parse::<i64>().is_ok_and(|v| v.to_string() == t);
    let float_same = !int_same && t.parse::<f64>().is_ok_and(|v| format!("{v:?}") == t);
    if int_same || float_same {
        t.to_string()
    } else {
        yaml_str(t)
    }
}

fn yaml_vec3(v: &Vec3Src) -> String {
    format!(
        "[{}, {}, {}]",
        yaml_expr(&v.value[0]),
        yaml_expr(&v.value[1]),
        yaml_expr(&v.value[2])
    )
}

fn yaml_params(out: &mut String, indent: &str, ps: &[ParamSpec]) {
    for p in ps {
        let _ = writeln!(
            out,
            "{indent}{}: {}",
            yaml_str(&p.name.value),
            yaml_expr(&p.value)
        );
    }
}

fn yaml_attach(a: &AttachSpec) -> String {
    match &a.at {
        None => yaml_str(&a.body.value),
        Some(at) => format!(
            "{{body: {}, at: {}}}",
            yaml_str(&a.body.value),
            yaml_vec3(at)
        ),
    }
}

fn yaml_body(out: &mut String, ind: &str, b: &BodySpec) {
    let _ = writeln!(out, "{ind}- name: {}", yaml_str(&b.name.value));
    let _ = writeln!(out, "{ind}  mass: {}", yaml_expr(&b.mass));
    if let Some(i) = &b.inertia {
        match &i.value {
            InertiaSpec::Principal(p) => {
                let _ = writeln!(
                    out,
                    "{ind}  inertia: [{}, {}, {}]",
                    yaml_expr(&p[0]),
                    yaml_expr(&p[1]),
                    yaml_expr(&p[2])
                );
            }
            InertiaSpec::Tensor(t) => {
                let keys = ["xx", "yy", "zz", "xy", "xz", "yz"];
                let parts: Vec<String> = keys
                    .iter()
                    .zip(t)
                    .map(|(k, v)| format!("{k}: {}", yaml_expr(v)))
                    .collect();
                let _ = writeln!(out, "{ind}  inertia: {{{}}}", parts.join(", "));
            }
        }
    }
    if let Some(p) = &b.position {
        let _ = writeln!(out, "{ind}  position: {}", yaml_vec3(p));
    }
    let free: Vec<&str> = b
        .coordinates
        .iter()
        .filter(|c| matches!(c.motion, CoordMotion::Free))
        .map(|c| c.coord.value.name())
        .collect();
    if !free.is_empty() {
        let _ = writeln!(out, "{ind}  free: [{}]", free.join(", "));
    }
    let prescribed: Vec<String> = b
        .coordinates
        .iter()
        .filter_map(|c| match &c.motion {
            CoordMotion::Free => None,
            CoordMotion::Track(_) => Some(format!("{}: track", c.coord.value.name())),
            CoordMotion::Prescribed(e) => {
                Some(format!("{}: {}", c.coord.value.name(), yaml_expr(e)))
            }
        })
        .collect();
    if !prescribed.is_empty() {
        let _ = writeln!(out, "{ind}  prescribed: {{{}}}", prescribed.join(", "));
    }
    if let Some(s) = &b.spin {
        let _ = writeln!(out, "{ind}  spin: {}", yaml_expr(s));
    }
}

fn yaml_field(v: &Field) -> String {
    match v {
        Field::Expr(e) => yaml_expr(e),
        Field::Vec3(v) | Field::Direction(_, Some(v)) => yaml_vec3(v),
        Field::Text(t) => yaml_str(t),
        Field::Bool(b) => b.to_string(),
        Field::Direction(axis, None) => axis.clone(),
        Field::Table(rows) => {
            let rows: Vec<String> = rows
                .iter()
                .map(|r| format!("[{}, {}]", yaml_expr(&r[0]), yaml_expr(&r[1])))
                .collect();
            format!("[{}]", rows.join(", "))
        }
        Field::Pair(p) => format!("[{}, {}]", yaml_expr(&p[0]), yaml_expr(&p[1])),
        Field::Frame(angles) => {
            let parts: Vec<String> = angles
                .iter()
                .map(|(k, v)| format!("{k}: {}", yaml_expr(v)))
                .collect();
            format!("{{{}}}", parts.join(", "))
        }
    }
}

fn yaml_element(out: &mut String, ind: &str, e: &ElementSpec) {
    let _ = writeln!(out, "{ind}- name: {}", yaml_str(&e.name.value));
    let _ = writeln!(out, "{ind}  type: {}", e.kind.type_name());
    if matches!(e.kind, ElementKindSpec::WheelRail(_)) {
        let _ = writeln!(out, "{ind}  wheelset: {}", yaml_str(&e.to.body.value));
    } else {
        let _ = writeln!(out, "{ind}  from: {}", yaml_attach(&e.from));
        let _ = writeln!(out, "{ind}  to: {}", yaml_attach(&e.to));
    }
    for (k, v) in element_fields(e) {
        let _ = writeln!(out, "{ind}  {k}: {}", yaml_field(&v));
    }
}

fn yaml_instance(out: &mut String, ind: &str, i: &InstanceSpec) {
    let _ = write!(
        out,
        "{ind}- {{name: {}, template: {}",
        yaml_str(&i.name.value),
        yaml_str(&i.template.value)
    );
    if let Some(o) = &i.offset {
        let _ = write!(out, ", offset: {}", yaml_vec3(o));
    }
    if !i.parameters.is_empty() {
        let ps: Vec<String> = i
            .parameters
            .iter()
            .map(|p| format!("{}: {}", yaml_str(&p.name.value), yaml_expr(&p.value)))
            .collect();
        let _ = write!(out, ", parameters: {{{}}}", ps.join(", "));
    }
    out.push_str("}\n");
}

fn yaml_group(
    out: &mut String,
    ind: &str,
    bodies: &[BodySpec],
    elements: &[ElementSpec],
    instances: &[InstanceSpec],
) {
    if !bodies.is_empty() {
        let _ = writeln!(out, "{ind}bodies:");
        for b in bodies {
            yaml_body(out, &format!("{ind}  "), b);
        }
    }
    if !elements.is_empty() {
        let _ = writeln!(out, "{ind}elements:");
        for e in elements {
            yaml_element(out, &format!("{ind}  "), e);
        }
    }
    if !instances.is_empty() {
        let _ = writeln!(out, "{ind}instances:");
        for i in instances {
            yaml_instance(out, &format!("{ind}  "), i);
        }
    }
}

fn yaml_template(out: &mut String, t: &TemplateSpec) {
    let _ = writeln!(out, "  {}:", yaml_str(&t.name.value));
    if t.parameters.is_empty()
        && t.bodies.is_empty()
        && t.elements.is_empty()
        && t.instances.is_empty()
    {
        out.pop();
        out.push_str(" {}\n");
        return;
    }
    if !t.parameters.is_empty() {
        out.push_str("    parameters:\n");
        yaml_params(out, "      ", &t.parameters);
    }
    yaml_group(out, "    ", &t.bodies, &t.elements, &t.instances);
}

fn yaml_output(o: &OutputSpec) -> String {
    let mut parts = Vec::new();
    if let Some(n) = &o.name {
        parts.push(format!("name: {}", yaml_str(&n.value)));
    }
    match &o.target {
        OutputTarget::Body { body, at } => {
            parts.push(format!("body: {}", yaml_str(&body.value)));
            if let Some(at) = at {
                parts.push(format!("at: {}", yaml_vec3(at)));
            }
        }
        OutputTarget::Element(e) => parts.push(format!("element: {}", yaml_str(&e.value))),
    }
    match &o.what {
        OutputWhat::Component {
            quantity,
            direction,
        } => {
            parts.push(format!("quantity: {}", quantity.value.name()));
            parts.push(format!("direction: {}", direction.value.name()));
        }
        OutputWhat::Channel(c) => parts.push(format!("channel: {}", yaml_str(&c.value))),
    }
    format!("{{{}}}", parts.join(", "))
}

/// Write a specification as a YAML model file.
pub fn to_yaml(spec: &Spec) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Written by `engine convert` from {}.",
        spec.path.display()
    );
    let _ = writeln!(out, "name: {}", yaml_str(&spec.name.value));
    if let Some(d) = &spec.description {
        let _ = writeln!(out, "description: {}", quoted(d));
    }
    if !spec.parameters.is_empty() {
        out.push_str("\nparameters:\n");
        yaml_params(&mut out, "  ", &spec.parameters);
    }
    if let Some(g) = &spec.gravity {
        let _ = writeln!(out, "gravity: {}", yaml_expr(g));
    }
    if let Some(s) = &spec.speed {
        let _ = writeln!(out, "speed: {}", yaml_expr(s));
    }
    if !spec.templates.is_empty() {
        out.push_str("\ntemplates:\n");
        for t in &spec.templates {
            yaml_template(&mut out, t);
        }
    }
    if !(spec.bodies.is_empty() && spec.elements.is_empty() && spec.instances.is_empty()) {
        out.push('\n');
    }
    yaml_group(&mut out, "", &spec.bodies, &spec.elements, &spec.instances);
    if !spec.outputs.is_empty() {
        out.push_str("\noutputs:\n");
        for o in &spec.outputs {
            let _ = writeln!(out, "  - {}", yaml_output(o));
        }
    }
    let values: Vec<_> = spec.initial.iter().filter(|i| i.value.is_some()).collect();
    if !values.is_empty() {
        out.push_str("\ninitial:\n");
        for i in values {
            let key = format!("{}.{}", i.body.value, i.coord.value.name());
            let _ = writeln!(
                out,
                "  {}: {}",
                yaml_str(&key),
                yaml_expr(i.value.as_ref().expect("filtered"))
            );
        }
    }
    let velocities: Vec<_> = spec
        .initial
        .iter()
        .filter(|i| i.velocity.is_some())
        .collect();
    if !velocities.is_empty() {
        out.push_str("\ninitial_velocity:\n");
        for i in velocities {
            let key = format!("{}.{}", i.body.value, i.coord.value.name());
            let _ = writeln!(
                out,
                "  {}: {}",
                yaml_str(&key),
                yaml_expr(i.velocity.as_ref().expect("filtered"))
            );
        }
    }
    let sim = simulation_fields(spec);
    if !sim.is_empty() || spec.simulation.loc.is_some() {
        if sim.is_empty() {
            out.push_str("\nsimulation: {}\n");
        } else {
            out.push_str("\nsimulation:\n");
            for (k, v) in &sim {
                let _ = writeln!(out, "  {k}: {}", yaml_field(v));
            }
        }
    }
    if let Some(t) = track_fields(spec) {
        out.push_str("\ntrack:\n");
        for (k, v) in &t {
            let _ = writeln!(out, "  {k}: {}", yaml_field(v));
        }
    }
    if let Some(a) = &spec.analysis {
        // JSON is YAML's flow style: the configuration as serde writes it
        let json = serde_json::to_string(&a.value).unwrap_or_else(|_| "{}".to_string());
        let _ = writeln!(out, "\nanalysis: {json}");
    }
    out
}
