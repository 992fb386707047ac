//! Parameter scopes and the evaluation of expression sources.
//!
//! The model file has one global scope; each template instance opens a scope whose parent is
//! the scope it was placed in. A scope holds the template's default parameters (evaluated in
//! the instance scope, so they may refer to each other and to outer parameters) and the
//! instance's overrides (evaluated in the parent scope, where they were written). Parameters
//! may be written in any order; cycles are reported.

use std::cell::RefCell;
use std::collections::HashMap;

use crate::diag::{Error, Location};
use crate::expr::{Graph, NodeId, lower};
use crate::spec::{ExprSrc, ParamSpec};

/// Index of a scope in a [`Scopes`] arena.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ScopeId(pub usize);

#[derive(Debug, Clone)]
struct ParamEntry {
    spec: ParamSpec,
    /// Scope in which the value expression is evaluated.
    eval_in: ScopeId,
}

#[derive(Debug)]
struct Scope {
    parent: Option<ScopeId>,
    params: Vec<ParamEntry>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    InProgress,
    Done(f64),
}

/// Resolves names that are variables rather than parameters (time, element variables).
pub type VarScope<'a> = dyn FnMut(&str, &mut Graph) -> Result<Option<NodeId>, Error> + 'a;

/// Names that expressions reserve for variables.
pub const RESERVED: [&str; 3] = ["t", "pi", "speed"];

/// All scopes of a model, with memoised parameter values.
#[derive(Debug, Default)]
pub struct Scopes {
    scopes: Vec<Scope>,
    values: RefCell<HashMap<(usize, String), Slot>>,
}

impl Scopes {
    /// A scope set with the global scope holding `params`.
    pub fn new(params: &[ParamSpec]) -> Result<Self, Error> {
        let mut s = Self::default();
        let root = s.push(None);
        s.add_params(root, params, root)?;
        Ok(s)
    }

    pub fn root(&self) -> ScopeId {
        ScopeId(0)
    }

    pub fn push(&mut self, parent: Option<ScopeId>) -> ScopeId {
        self.scopes.push(Scope {
            parent,
            params: Vec::new(),
        });
        ScopeId(self.scopes.len() - 1)
    }

    /// Add parameters to `scope`, evaluated in `eval_in`; later entries shadow earlier ones
    /// of the same name (instance overrides after template defaults), duplicates within one
    /// list are errors.
    pub fn add_params(
        &mut self,
        scope: ScopeId,
        params: &[ParamSpec],
        eval_in: ScopeId,
    ) -> Result<(), Error> {
        let mut seen: HashMap<&str, &Location> = HashMap::new();
        for p in params {
            let name = p.name.value.as_str();
            if let Some(first) = seen.get(name) {
                return Err(Error::input(
                    p.name.loc.clone(),
                    format!(
                        "parameter '{name}' is defined twice (first at {})",
                        first.prefix().unwrap_or_default()
                    ),
                ));
            }
            if RESERVED.contains(&name) {
                return Err(Error::input(
                    p.name.loc.clone(),
                    format!("'{name}' is reserved and cannot name a parameter"),
                ));
            }
            if !is_identifier(name) {
                return Err(Error::input(
                    p.name.loc.clone(),
                    format!(
                        "'{name}' is not a valid parameter name (letters, digits and _, not starting with a digit)"
                    ),
                ));
            }
            seen.insert(name, &p.name.loc);
        }
        let sc = &mut self.scopes[scope.0];
        for p in params {
            sc.params.retain(|e| e.spec.name.value != p.name.value);
            sc.params.push(ParamEntry {
                spec: p.clone(),
                eval_in,
            });
        }
        Ok(())
    }

    /// Add a parameter the engine defines (not checked against the reserved names).
    pub fn add_builtin(&mut self, scope: ScopeId, p: ParamSpec) {
        self.scopes[scope.0].params.push(ParamEntry {
            spec: p,
            eval_in: scope,
        });
    }

    /// Where parameter `name` is defined, seen from `scope`.
    fn find(&self, scope: ScopeId, name: &str) -> Option<(ScopeId, ParamEntry)> {
        let mut s = Some(scope);
        while let Some(id) = s {
            if let Some(e) = self.scopes[id.0]
                .params
                .iter()
                .find(|e| e.spec.name.value == name)
            {
                return Some((id, e.clone()));
            }
            s = self.scopes[id.0].parent;
        }
        None
    }

    /// The value of parameter `name` seen from `scope`, or `None` if no such parameter.
    pub fn param(&self, scope: ScopeId, name: &str) -> Result<Option<f64>, Error> {
        let Some((owner, entry)) = self.find(scope, name) else {
            return Ok(None);
        };
        let key = (owner.0, name.to_string());
        match self.values.borrow().get(&key) {
            Some(Slot::Done(v)) => return Ok(Some(*v)),
            Some(Slot::InProgress) => {
                return Err(Error::input(
                    entry.spec.name.loc.clone(),
                    format!("parameter '{name}' depends on itself"),
                ));
            }
            None => {}
        }
        self.values
            .borrow_mut()
            .insert(key.clone(), Slot::InProgress);
        let v = self.eval(entry.eval_in, &entry.spec.value);
        match v {
            Ok(v) => {
                self.values.borrow_mut().insert(key, Slot::Done(v));
                Ok(Some(v))
            }
            Err(e) => {
                self.values.borrow_mut().remove(&key);
                Err(e)
            }
        }
    }

    /// The global parameters no expression has used so far, each evaluated once more so that
    /// a broken definition is an error even where nothing refers to it.
    pub fn unused_globals(&self) -> Result<Vec<ParamSpec>, Error> {
        let root = self.root();
        let unused: Vec<ParamSpec> = self.scopes[root.0]
            .params
            .iter()
            .filter(|e| {
                !self
                    .values
                    .borrow()
                    .contains_key(&(root.0, e.spec.name.value.clone()))
            })
            .map(|e| e.spec.clone())
            .collect();
        for p in &unused {
            self.param(root, &p.name.value)?;
        }
        Ok(unused)
    }

    /// Evaluate a constant expression (numbers and parameters) in `scope`.
    pub fn eval(&self, scope: ScopeId, src: &ExprSrc) -> Result<f64, Error> {
        let mut g = Graph::new();
        let node = self.lower_with(&mut g, scope, src, &mut |_, _| Ok(None))?;
        match g.const_value(node) {
            Some(v) if v.is_finite() => Ok(v),
            Some(v) => Err(Error::input(
                src.loc.clone(),
                format!("'{}' evaluates to {v}", src.text),
            )),
            None => Err(Error::input(
                src.loc.clone(),
                format!(
                    "'{}' must be a constant here (it depends on time or on the state)",
                    src.text
                ),
            )),
        }
    }

    /// Evaluate an optional expression, with a default.
    pub fn eval_or(
        &self,
        scope: ScopeId,
        src: Option<&ExprSrc>,
        default: f64,
    ) -> Result<f64, Error> {
        src.map_or(Ok(default), |s| self.eval(scope, s))
    }

    /// Lower an expression into `g`. Names are resolved by `vars` first (element variables,
    /// time), then as parameters of `scope`.
    pub fn lower_with(
        &self,
        g: &mut Graph,
        scope: ScopeId,
        src: &ExprSrc,
        vars: &mut VarScope,
    ) -> Result<NodeId, Error> {
        let ast = grammar::parse_expression(&src.text).map_err(|e| {
            Error::input(
                src.sub_location(e.offset, e.offset + 1),
                format!("in expression '{}': {}", excerpt(&src.text, 60), e.message),
            )
        })?;
        let mut failure: Option<Error> = None;
        let result = lower(g, &ast, &mut |name, g| {
            if failure.is_some() {
                return None;
            }
            match vars(name, g) {
                Ok(Some(n)) => return Some(n),
                Ok(None) => {}
                Err(e) => {
                    failure = Some(e);
                    return None;
                }
            }
            match self.param(scope, name) {
                Ok(Some(v)) => Some(g.constant(v)),
                Ok(None) => None,
                Err(e) => {
                    failure = Some(e);
                    None
                }
            }
        });
        if let Some(e) = failure {
            return Err(e);
        }
        result.map_err(|e| {
            let hint = if e.message.starts_with("unknown name") {
                " (not a parameter in scope)"
            } else {
                ""
            };
            Error::input(
                src.sub_location(e.span.0, e.span.1),
                format!("{}{hint}", e.message),
            )
        })
    }
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// `text` as quoted in a message: whole if short, else its first `max` characters and an
/// ellipsis (the location already points into the file).
fn excerpt(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        format!("{}…", text.chars().take(max).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spanned;

    fn p(name: &str, v: &str) -> ParamSpec {
        ParamSpec {
            name: Spanned::new(name.into(), Location::None),
            value: ExprSrc::synthetic(v),
        }
    }

    #[test]
    fn parameters_in_any_order_with_shadowing() {
        let mut s = Scopes::new(&[p("k", "2 * k0"), p("k0", "1.5e6"), p("a", "1")]).unwrap();
        assert_eq!(s.param(s.root(), "k").unwrap(), Some(3e6));
        let inst = s.push(Some(s.root()));
        s.add_params(inst, &[p("a", "10"), p("b", "a + k0")], inst)
            .unwrap();
        // an override evaluated in the parent scope
        s.add_params(inst, &[p("a", "a + 1")], s.root()).unwrap();
        assert_eq!(s.param(inst, "a").unwrap(), Some(2.0));
        assert_eq!(s.param(inst, "b").unwrap(), Some(2.0 + 1.5e6));
        assert_eq!(s.param(s.root(), "a").unwrap(), Some(1.0));
        assert_eq!(s.param(inst, "zz").unwrap(), None);
    }

    #[test]
    fn cycles_unknown_names_and_reserved_names() {
        let s = Scopes::new(&[p("a", "b + 1"), p("b", "2 * a")]).unwrap();
        let e = s.param(s.root(), "a").unwrap_err().to_string();
        assert!(e.contains("depends on itself"), "{e}");
        let s = Scopes::new(&[p("a", "2 * k_primary")]).unwrap();
        let e = s.param(s.root(), "a").unwrap_err().to_string();
        assert!(e.contains("unknown name 'k_primary'"), "{e}");
        assert!(Scopes::new(&[p("t", "1")]).is_err());
        assert!(Scopes::new(&[p("a", "1"), p("a", "2")]).is_err());
        let s = Scopes::new(&[p("a", "1 / 0")]).unwrap();
        assert!(s.param(s.root(), "a").is_err());
    }
}
