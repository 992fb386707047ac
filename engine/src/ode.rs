//! The model as an ODE system for the `solvers` crate.
//!
//! The state is `y = [q (ndof), v (ndof), w (internal)]` with `q' = v`; the right-hand side
//! and the Jacobian (values in the model's fixed sparsity pattern, from the symbolic
//! derivatives) are evaluated by the model's tapes into this run's [`Data`]. The mass matrix
//! is constant and already inverted into the right-hand side (see `NOTATION.md`), so no mass
//! matrix is passed to the solvers.

use solvers::{Control, OdeSystem, SparsityPattern};

use crate::model::{Data, Model};

/// A model bound to a workspace.
#[derive(Debug)]
pub struct ModelOde<'a> {
    pub model: &'a Model,
    pub data: Data,
}

impl<'a> ModelOde<'a> {
    pub fn new(model: &'a Model) -> Self {
        Self {
            model,
            data: model.data(),
        }
    }
}

impl OdeSystem for ModelOde<'_> {
    fn nstates(&self) -> usize {
        self.model.nstates()
    }

    fn second_order_dim(&self) -> usize {
        self.model.ndof()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.model.eval_rhs(&mut self.data, t, y, dydt);
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.model.jac_pattern
    }

    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        self.model.eval_jacobian(&mut self.data, t, y, values);
    }

    fn check_step(&mut self, t: f64, y: &[f64]) -> Control {
        match self.model.triggered_event(&mut self.data, t, y) {
            None => Control::Continue,
            Some((k, value)) => {
                let e = &self.model.events[k];
                Control::Stop(format!(
                    "{}: {} (event value {value:.4})",
                    e.element, e.name
                ))
            }
        }
    }
}

/// Parse an integrator name (see [`Method::NAMES`]); an unknown one is an input error listing
/// the known names and the closest.
pub fn parse_method(name: &str) -> Result<solvers::Method, crate::diag::Error> {
    use solvers::Method;
    Method::parse(name).ok_or_else(|| {
        crate::diag::Error::input(
            crate::diag::Location::None,
            format!(
                "unknown integrator '{name}' (expected one of {}){}",
                Method::NAMES.join(", "),
                crate::diag::closest(name, &Method::NAMES)
                    .map(|m| format!("; did you mean '{m}'?"))
                    .unwrap_or_default()
            ),
        )
    })
}
