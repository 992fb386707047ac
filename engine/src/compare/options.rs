//! What [`compare`](super::compare) runs: the methods, the tolerances, the reference, and the
//! solver settings of each run (the mapping of a tolerance to each method, see the module
//! documentation of [`super`]).

use solvers::{Method, Settings as SolverSettings};

use crate::diag::{Error, Location};
use crate::model::Model;

/// The methods compared by default: the three diffsol methods, then the project's own.
pub const DEFAULT_METHODS: [&str; 6] = ["bdf", "esdirk34", "tr-bdf2", "dopri5", "rk4", "gen-alpha"];
/// The default tolerances: every decade from 1e-3 to 1e-8.
pub const DEFAULT_TOLERANCES: &str = "1e-3:1e-8";
/// The default reference tolerance (bdf).
pub const DEFAULT_REFERENCE_TOL: f64 = 1e-10;

/// The reference run: a method and its tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
}

/// How runs are timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Repeat a run until its repeats add up to this much wall time [s].
    pub min_total_s: f64,
    /// Upper bound on the number of repeats of one run.
    pub max_repeats: usize,
}

impl Default for Timing {
    fn default() -> Self {
        Self {
            min_total_s: 0.05,
            max_repeats: 1000,
        }
    }
}

/// What to compare.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    pub methods: Vec<Method>,
    /// Tolerances, in the order they are run (usually loose to tight).
    pub tolerances: Vec<f64>,
    /// Channel names to measure; empty for all channels.
    pub channels: Vec<String>,
    /// `None` for the default reference ([`default_reference`]).
    pub reference: Option<Reference>,
    /// Simulated duration [s]; `None` for the model's.
    pub duration: Option<f64>,
    /// Step limit of each compared run (not of the reference); `None` for the solvers' default.
    pub max_steps: Option<usize>,
    pub timing: Timing,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            methods: DEFAULT_METHODS
                .iter()
                .map(|n| Method::parse(n).expect("default method names parse"))
                .collect(),
            tolerances: parse_tolerances(DEFAULT_TOLERANCES).expect("default tolerances parse"),
            channels: Vec::new(),
            reference: None,
            duration: None,
            max_steps: None,
            timing: Timing::default(),
        }
    }
}

/// The model's ratio atol/rtol, kept at every tolerance of a comparison.
pub fn atol_ratio(model: &Model) -> f64 {
    model.settings.atol / model.settings.rtol
}

/// The default reference: bdf at rtol 1e-10 with the model's atol/rtol ratio.
pub fn default_reference(model: &Model) -> Reference {
    reference_at(model, Method::Bdf, DEFAULT_REFERENCE_TOL)
}

/// A reference with `method` at relative tolerance `tol` and the model's atol/rtol ratio.
pub fn reference_at(model: &Model, method: Method, tol: f64) -> Reference {
    Reference {
        method,
        rtol: tol,
        atol: tol * atol_ratio(model),
    }
}

pub(super) fn arg_error(msg: impl Into<String>) -> Error {
    Error::input(Location::None, msg)
}

/// Parse one tolerance: a finite number in (0, 1).
pub(super) fn parse_tolerance(s: &str) -> Result<f64, Error> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| arg_error(format!("tolerance '{}' is not a number", s.trim())))?;
    if !(v > 0.0 && v < 1.0) {
        return Err(arg_error(format!(
            "tolerance {v} must be between 0 and 1 (exclusive)"
        )));
    }
    Ok(v)
}

/// Parse a tolerance list: `A:B` for every decade from A to B (both included, a whole
/// number of decades apart, either direction), or a comma-separated list `1e-3,1e-5`.
pub fn parse_tolerances(s: &str) -> Result<Vec<f64>, Error> {
    if let Some((a, b)) = s.split_once(':') {
        let (a, b) = (parse_tolerance(a)?, parse_tolerance(b)?);
        let decades = (a / b).log10();
        let n = decades.round();
        if (decades - n).abs() > 1e-9 {
            return Err(arg_error(format!(
                "tolerance range {a:e}:{b:e} must span a whole number of decades"
            )));
        }
        let n = n as i32;
        // Decimal mantissa and exponent of `a`, so every value is the double nearest to the
        // decimal `m e(k)` (1e-3/10 would not be).
        let text = format!("{a:e}");
        let (m, e) = text.split_once('e').expect("{:e} has an exponent");
        let e: i32 = e.parse().expect("{:e} exponent is an integer");
        let step = if n >= 0 { -1 } else { 1 };
        (0..=n.abs())
            .map(|k| {
                format!("{m}e{}", e + step * k)
                    .parse::<f64>()
                    .map_err(|_| arg_error(format!("bad tolerance range '{s}'")))
            })
            .collect()
    } else {
        let v: Vec<f64> = s
            .split(',')
            .filter(|p| !p.trim().is_empty())
            .map(parse_tolerance)
            .collect::<Result<_, _>>()?;
        if v.is_empty() {
            return Err(arg_error("no tolerances given"));
        }
        Ok(v)
    }
}

/// Parse an integrator name (see [`Method::NAMES`]).
pub fn parse_method(name: &str) -> Result<Method, Error> {
    Method::parse(name.trim()).ok_or_else(|| {
        arg_error(format!(
            "unknown integrator '{}' (expected one of {})",
            name.trim(),
            Method::NAMES.join(", ")
        ))
    })
}

/// Parse a comma-separated list of integrator names.
pub fn parse_methods(s: &str) -> Result<Vec<Method>, Error> {
    let v: Vec<Method> = s
        .split(',')
        .filter(|p| !p.trim().is_empty())
        .map(parse_method)
        .collect::<Result<_, _>>()?;
    if v.is_empty() {
        return Err(arg_error("no integrators given"));
    }
    Ok(v)
}

/// Parse `METHOD:TOL` (e.g. `bdf:1e-10`) into a reference with the model's atol/rtol ratio.
pub fn parse_reference(model: &Model, s: &str) -> Result<Reference, Error> {
    let Some((m, t)) = s.split_once(':') else {
        return Err(arg_error(format!(
            "--reference expects METHOD:TOL (e.g. bdf:1e-10), found '{s}'"
        )));
    };
    Ok(reference_at(model, parse_method(m)?, parse_tolerance(t)?))
}

/// Solver settings of one compared run (see the module documentation for the mapping of a
/// tolerance to each method); `stability_step` is [`rk4_stability_step`]'s value.
pub fn settings_for(
    model: &Model,
    method: Method,
    tol: f64,
    stability_step: f64,
) -> SolverSettings {
    let mut s = SolverSettings {
        rtol: tol,
        atol: tol * atol_ratio(model),
        max_step: model.settings.max_step,
        ..SolverSettings::default()
    };
    if matches!(method, Method::Rk4) {
        s.fixed_step = Some(rk4_step(tol, stability_step));
    }
    s
}

/// The rk4 step for a "tolerance": `tol^(1/4) · h_stab` (classical RK4 has order 4).
pub fn rk4_step(tol: f64, stability_step: f64) -> f64 {
    tol.powf(0.25) * stability_step
}

/// Spectral radius of the Jacobian `∂f/∂y` at `(t, y)`: the largest |λ| of its dense
/// eigenvalues (faer's real `eigenvalues`, Hessenberg–QR; O(n³), done once per comparison).
pub fn spectral_radius(model: &Model, t: f64, y: &[f64]) -> Result<f64, Error> {
    let n = model.nstates();
    let p = &model.jac_pattern;
    let mut values = vec![0.0; p.nnz()];
    model.eval_jacobian(&mut model.data(), t, y, &mut values);
    let mut a = faer::Mat::<f64>::zeros(n, n);
    for c in 0..n {
        for k in p.col_ptr[c]..p.col_ptr[c + 1] {
            a[(p.row_idx[k], c)] = values[k];
        }
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "the Jacobian at the start state is not finite".into(),
        ));
    }
    let ev = a
        .eigenvalues()
        .map_err(|e| Error::Numerical(format!("eigenvalues of the Jacobian: {e:?}")))?;
    Ok(ev.iter().map(|l| l.norm()).fold(0.0, f64::max))
}

/// RK4's largest stable step for the Jacobian's fastest eigenvalue, `2√2 / ρ(J)` (Hairer &
/// Wanner II, §IV.2), or `fallback` if ρ is zero or not computable.
pub fn rk4_stability_step(model: &Model, y0: &[f64], fallback: f64) -> f64 {
    match spectral_radius(model, 0.0, y0) {
        Ok(rho) if rho > 0.0 && rho.is_finite() => 2.0 * std::f64::consts::SQRT_2 / rho,
        _ => fallback,
    }
}
