//! Template expansion: the bodies and elements of a model, with templates placed.
//!
//! An instance `front` of template `bogie` contributes the template's bodies and elements
//! named `front.<name>`, shifted by the instance offset, evaluated in a scope that holds the
//! template's parameters and the instance's overrides. Templates may place other templates;
//! a template that places itself (directly or not) is an error. Body references inside a
//! template resolve to the innermost instance that has the body, then outwards, then globally.

pub use crate::diag::closest;
use std::collections::HashMap;

use crate::diag::{Error, Location};
use crate::spec::{
    BodySpec, ElementSpec, ExprSrc, InstanceSpec, ParamSpec, Spanned, Spec, TemplateSpec,
};

use super::scope::{ScopeId, Scopes};

/// A body of the expanded model.
#[derive(Debug, Clone)]
pub struct FlatBody {
    pub name: String,
    pub spec: BodySpec,
    pub scope: ScopeId,
    /// Accumulated offset of the instances it belongs to [m].
    pub offset: [f64; 3],
}

/// An element of the expanded model with its attachment bodies resolved to full names
/// (`None` for the ground).
#[derive(Debug, Clone)]
pub struct FlatElement {
    pub name: String,
    pub spec: ElementSpec,
    pub scope: ScopeId,
    pub offset: [f64; 3],
    pub from: Option<String>,
    pub to: Option<String>,
}

/// The name of the running speed in expressions [m/s].
pub const SPEED: &str = "speed";

/// The name by which elements attach to the track frame.
pub const GROUND: &str = "ground";

/// The expanded model.
#[derive(Debug)]
pub struct Flat {
    pub scopes: Scopes,
    pub bodies: Vec<FlatBody>,
    pub elements: Vec<FlatElement>,
}

struct Pending {
    element: ElementSpec,
    scope: ScopeId,
    offset: [f64; 3],
    prefix: String,
}

struct Expander<'a> {
    spec: &'a Spec,
    templates: HashMap<&'a str, &'a TemplateSpec>,
    scopes: Scopes,
    bodies: Vec<FlatBody>,
    pending: Vec<Pending>,
    stack: Vec<String>,
}

/// Expand the templates of a specification.
pub fn flatten(spec: &Spec) -> Result<Flat, Error> {
    let mut templates = HashMap::new();
    for t in &spec.templates {
        if templates.insert(t.name.value.as_str(), t).is_some() {
            return Err(Error::input(
                t.name.loc.clone(),
                format!("template '{}' is defined twice", t.name.value),
            ));
        }
    }
    let mut scopes = Scopes::new(&spec.parameters)?;
    // the running speed is a name every expression may use (`spin: speed / r0`), so that a
    // speed sweep changes everything that depends on it
    let speed = ParamSpec {
        name: Spanned::new(
            SPEED.to_string(),
            spec.speed
                .as_ref()
                .map_or(Location::None, |s| s.loc.clone()),
        ),
        value: spec
            .speed
            .clone()
            .unwrap_or_else(|| ExprSrc::synthetic("0")),
    };
    let root = scopes.root();
    scopes.add_builtin(root, speed);
    let root = scopes.root();
    let mut x = Expander {
        spec,
        templates,
        scopes,
        bodies: Vec::new(),
        pending: Vec::new(),
        stack: Vec::new(),
    };
    x.add_group(
        &spec.bodies,
        &spec.elements,
        &spec.instances,
        root,
        [0.0; 3],
        "",
    )?;

    // unique body names
    let mut seen: HashMap<&str, &Location> = HashMap::new();
    for b in &x.bodies {
        if b.name == GROUND {
            return Err(Error::input(
                b.spec.name.loc.clone(),
                "'ground' is reserved for the track frame and cannot name a body",
            ));
        }
        if let Some(first) = seen.insert(b.name.as_str(), &b.spec.name.loc) {
            return Err(Error::input(
                b.spec.name.loc.clone(),
                format!(
                    "body '{}' is defined twice (first at {})",
                    b.name,
                    first.prefix().unwrap_or_default()
                ),
            ));
        }
    }

    // resolve attachments
    let mut elements: Vec<FlatElement> = Vec::new();
    let mut element_names: HashMap<String, Location> = HashMap::new();
    for p in std::mem::take(&mut x.pending) {
        let name = format!("{}{}", p.prefix, p.element.name.value);
        if let Some(first) = element_names.get(&name) {
            return Err(Error::input(
                p.element.name.loc.clone(),
                format!(
                    "element '{name}' is defined twice (first at {})",
                    first.prefix().unwrap_or_default()
                ),
            ));
        }
        element_names.insert(name.clone(), p.element.name.loc.clone());
        let from = resolve_body(&seen, &p.prefix, &p.element.from.body.value)
            .map_err(|m| Error::input(p.element.from.body.loc.clone(), m))?;
        let to = resolve_body(&seen, &p.prefix, &p.element.to.body.value)
            .map_err(|m| Error::input(p.element.to.body.loc.clone(), m))?;
        if from.is_none() && to.is_none() {
            return Err(Error::input(
                p.element.loc.clone(),
                format!("element '{name}' connects the ground to itself"),
            ));
        }
        if from.is_some() && from == to {
            return Err(Error::input(
                p.element.to.body.loc.clone(),
                format!(
                    "element '{name}' connects body '{}' to itself",
                    to.unwrap_or_default()
                ),
            ));
        }
        elements.push(FlatElement {
            name,
            spec: p.element,
            scope: p.scope,
            offset: p.offset,
            from,
            to,
        });
    }
    Ok(Flat {
        scopes: x.scopes,
        bodies: x.bodies,
        elements,
    })
}

/// Resolve a body reference written inside the instance with `prefix` ("front.ws1.").
fn resolve_body(
    names: &HashMap<&str, &Location>,
    prefix: &str,
    name: &str,
) -> Result<Option<String>, String> {
    if name == GROUND {
        return Ok(None);
    }
    // innermost instance first: "front.ws1.x", "front.x", "x"
    let mut p = prefix;
    loop {
        let candidate = format!("{p}{name}");
        if names.contains_key(candidate.as_str()) {
            return Ok(Some(candidate));
        }
        if p.is_empty() {
            break;
        }
        let trimmed = &p[..p.len() - 1];
        p = match trimmed.rfind('.') {
            Some(i) => &p[..=i],
            None => "",
        };
    }
    let mut known: Vec<&str> = names.keys().copied().collect();
    known.sort_unstable();
    let suggestion = closest(name, &known)
        .map(|s| format!("; did you mean '{s}'?"))
        .unwrap_or_default();
    Err(format!(
        "unknown body '{name}' (use 'ground' for the track){suggestion}"
    ))
}

impl Expander<'_> {
    fn add_group(
        &mut self,
        bodies: &[BodySpec],
        elements: &[ElementSpec],
        instances: &[InstanceSpec],
        scope: ScopeId,
        offset: [f64; 3],
        prefix: &str,
    ) -> Result<(), Error> {
        for b in bodies {
            self.bodies.push(FlatBody {
                name: format!("{prefix}{}", b.name.value),
                spec: b.clone(),
                scope,
                offset,
            });
        }
        for e in elements {
            self.pending.push(Pending {
                element: e.clone(),
                scope,
                offset,
                prefix: prefix.to_string(),
            });
        }
        for inst in instances {
            self.add_instance(inst, scope, offset, prefix)?;
        }
        Ok(())
    }

    fn add_instance(
        &mut self,
        inst: &InstanceSpec,
        parent: ScopeId,
        offset: [f64; 3],
        prefix: &str,
    ) -> Result<(), Error> {
        let tname = inst.template.value.as_str();
        let Some(&template) = self.templates.get(tname) else {
            let known: Vec<&str> = self
                .spec
                .templates
                .iter()
                .map(|t| t.name.value.as_str())
                .collect();
            let hint = closest(tname, &known)
                .map(|s| format!("; did you mean '{s}'?"))
                .unwrap_or_default();
            return Err(Error::input(
                inst.template.loc.clone(),
                format!("unknown template '{tname}'{hint}"),
            ));
        };
        if self.stack.iter().any(|s| s == tname) {
            return Err(Error::input(
                inst.template.loc.clone(),
                format!(
                    "template '{tname}' places itself ({} → {tname})",
                    self.stack.join(" → ")
                ),
            ));
        }
        let name = &inst.name.value;
        if name.is_empty() || name.contains('.') {
            return Err(Error::input(
                inst.name.loc.clone(),
                format!("instance name '{name}' must be non-empty and contain no '.'"),
            ));
        }
        let mut shift = offset;
        if let Some(o) = &inst.offset {
            for (k, e) in o.value.iter().enumerate() {
                shift[k] += self.scopes.eval(parent, e)?;
            }
        }
        let scope = self.scopes.push(Some(parent));
        self.scopes.add_params(scope, &template.parameters, scope)?;
        // overrides must name a parameter of the template
        for p in &inst.parameters {
            if !template
                .parameters
                .iter()
                .any(|t| t.name.value == p.name.value)
            {
                let known: Vec<&str> = template
                    .parameters
                    .iter()
                    .map(|t| t.name.value.as_str())
                    .collect();
                return Err(Error::input(
                    p.name.loc.clone(),
                    format!(
                        "template '{tname}' has no parameter '{}' (its parameters: {})",
                        p.name.value,
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            }
        }
        self.scopes.add_params(scope, &inst.parameters, parent)?;
        self.stack.push(tname.to_string());
        let child_prefix = format!("{prefix}{name}.");
        let r = self.add_group(
            &template.bodies,
            &template.elements,
            &template.instances,
            scope,
            shift,
            &child_prefix,
        );
        self.stack.pop();
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_names() {
        assert_eq!(closest("carbdy", &["carbody", "bogie"]), Some("carbody"));
        assert_eq!(closest("zzz", &["carbody", "bogie"]), None);
    }

    #[test]
    fn resolution_goes_outwards() {
        let l = Location::None;
        let names: HashMap<&str, &Location> =
            [("front.ws1.axle", &l), ("front.frame", &l), ("carbody", &l)]
                .into_iter()
                .collect();
        assert_eq!(
            resolve_body(&names, "front.ws1.", "axle")
                .unwrap()
                .as_deref(),
            Some("front.ws1.axle")
        );
        assert_eq!(
            resolve_body(&names, "front.ws1.", "frame")
                .unwrap()
                .as_deref(),
            Some("front.frame")
        );
        assert_eq!(
            resolve_body(&names, "front.", "carbody")
                .unwrap()
                .as_deref(),
            Some("carbody")
        );
        assert_eq!(
            resolve_body(&names, "front.", "ws1.axle")
                .unwrap()
                .as_deref(),
            Some("front.ws1.axle")
        );
        assert_eq!(resolve_body(&names, "", "ground").unwrap(), None);
        assert!(resolve_body(&names, "", "frame").is_err());
    }
}
