//! Generic ODE integrators over an exact sparse Jacobian.
//!
//! The crate knows nothing about railways or mechanics: a caller implements [`OdeSystem`]
//! (right-hand side, Jacobian values in a fixed CSC pattern, an optional second-order
//! structure) and calls [`integrate`] with a [`Method`], [`Settings`] and the output times.
//! Results stream to an observer at the requested output times, not at the solver's steps, so
//! long runs do not keep every internal step in memory, and a failure keeps what was written.
//!
//! Methods and where they live:
//! - [`Method::Bdf`], [`Method::Esdirk34`], [`Method::TrBdf2`]: diffsol 0.19 with faer sparse
//!   LU, driven step by step with our Jacobian values and our pattern (`diffsol_adapter`);
//! - [`Method::Dopri5`], [`Method::Rk4`]: own explicit Runge–Kutta (`explicit_rk`);
//! - [`Method::GenAlpha`], [`Method::Hht`], [`Method::Newmark`]: own generalized-α on the
//!   second-order layout, Newton on a faer sparse LU of the iteration matrix (`gen_alpha`).
//!
//! What the crate does not do: mass matrices (the caller writes `y' = f(t, y)`), root finding
//! between steps (model events are checked after each accepted step with
//! [`OdeSystem::check_step`]), or storing the solution.

// A `Failure` (with the last state) is returned at most once per run, so its size is irrelevant.
#![allow(
    clippy::result_large_err,
    reason = "Failure is returned once per run; boxing would only obscure the API"
)]

use std::fmt;

mod diffsol_adapter;
mod driver;
mod explicit_rk;
mod gen_alpha;
mod sparse_lu;

pub use gen_alpha::GenAlphaParams;

/// Column-compressed sparsity pattern of a square Jacobian `∂f/∂y` (n × n).
///
/// `col_ptr` has n + 1 entries; the row indices of column j are
/// `row_idx[col_ptr[j]..col_ptr[j + 1]]`, sorted ascending. Jacobian values are always passed
/// in this order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SparsityPattern {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
}

impl SparsityPattern {
    /// Build a pattern from (row, col) pairs (duplicates are merged).
    pub fn from_entries(n: usize, entries: &[(usize, usize)]) -> Self {
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(r, c) in entries {
            assert!(r < n && c < n, "entry ({r}, {c}) outside {n}x{n}");
            cols[c].push(r);
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend(c);
            col_ptr.push(row_idx.len());
        }
        Self {
            n,
            col_ptr,
            row_idx,
        }
    }

    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Position of entry (row, col) in the value array, if it is in the pattern.
    pub fn index_of(&self, row: usize, col: usize) -> Option<usize> {
        let s = &self.row_idx[self.col_ptr[col]..self.col_ptr[col + 1]];
        s.binary_search(&row).ok().map(|k| self.col_ptr[col] + k)
    }
}

/// What an observer or event check tells the integrator.
#[derive(Debug, Clone, PartialEq)]
pub enum Control {
    Continue,
    /// Stop the run cleanly with this reason (a model event such as derailment).
    Stop(String),
}

/// A first-order system `y' = f(t, y)` with an exact sparse Jacobian.
///
/// If [`OdeSystem::second_order_dim`] returns `n2 > 0`, the state is laid out as
/// `y = [q (n2), v (n2), w (rest)]` with `q' = v`; second-order methods (generalized-α) use
/// this structure, first-order methods ignore it.
pub trait OdeSystem {
    /// Number of states.
    fn nstates(&self) -> usize;
    /// Number of second-order coordinates (see the trait documentation); 0 if none.
    fn second_order_dim(&self) -> usize {
        0
    }
    /// Evaluate `dydt = f(t, y)`.
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
    /// The fixed sparsity pattern of `∂f/∂y`.
    fn jacobian_pattern(&self) -> &SparsityPattern;
    /// Evaluate the Jacobian values in pattern order.
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]);
    /// Called after every accepted step: a model event (lift-off, derailment) may stop the run.
    fn check_step(&mut self, _t: f64, _y: &[f64]) -> Control {
        Control::Continue
    }
}

/// The integration methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// diffsol's variable-order BDF with sparse LU.
    Bdf,
    /// diffsol's ESDIRK34 with sparse LU.
    Esdirk34,
    /// diffsol's TR-BDF2 with sparse LU.
    TrBdf2,
    /// Explicit adaptive Dormand–Prince 5(4).
    Dopri5,
    /// Classical fixed-step Runge–Kutta 4 (step from [`Settings::fixed_step`]).
    Rk4,
    /// Generalized-α (Chung–Hulbert) on the second-order form, with spectral radius at
    /// infinity `rho_inf` in [0, 1].
    GenAlpha { rho_inf: f64 },
    /// HHT-α (Hilber–Hughes–Taylor), the generalized-α special case α_m = 0, with `rho_inf`
    /// in [1/2, 1].
    Hht { rho_inf: f64 },
    /// Newmark's method with parameters `beta`, `gamma` (the generalized-α special case
    /// α_m = α_f = 0); β = 1/4, γ = 1/2 is the average-acceleration rule.
    Newmark { beta: f64, gamma: f64 },
}

impl Method {
    /// Names accepted on the command line and in model files.
    pub const NAMES: [&'static str; 8] = [
        "bdf",
        "esdirk34",
        "tr-bdf2",
        "dopri5",
        "rk4",
        "gen-alpha",
        "hht",
        "newmark",
    ];

    /// Parse a method name (case-insensitive).
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "bdf" => Some(Method::Bdf),
            "esdirk34" => Some(Method::Esdirk34),
            "tr-bdf2" | "trbdf2" | "tr_bdf2" => Some(Method::TrBdf2),
            "dopri5" | "dormand-prince" => Some(Method::Dopri5),
            "rk4" => Some(Method::Rk4),
            "gen-alpha" | "generalized-alpha" | "genalpha" => {
                Some(Method::GenAlpha { rho_inf: 0.8 })
            }
            "hht" | "hht-alpha" => Some(Method::Hht { rho_inf: 0.8 }),
            "newmark" => Some(Method::Newmark {
                beta: 0.25,
                gamma: 0.5,
            }),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Method::Bdf => "bdf",
            Method::Esdirk34 => "esdirk34",
            Method::TrBdf2 => "tr-bdf2",
            Method::Dopri5 => "dopri5",
            Method::Rk4 => "rk4",
            Method::GenAlpha { .. } => "gen-alpha",
            Method::Hht { .. } => "hht",
            Method::Newmark { .. } => "newmark",
        }
    }

    /// Whether the method uses the second-order layout of [`OdeSystem::second_order_dim`].
    pub fn is_second_order(&self) -> bool {
        matches!(
            self,
            Method::GenAlpha { .. } | Method::Hht { .. } | Method::Newmark { .. }
        )
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Tolerances and limits.
///
/// Which method honours what:
/// - `rtol`, `atol`: every adaptive method (BDF, ESDIRK34, TR-BDF2, DOPRI5, generalized-α
///   without a fixed step); they also set the Newton convergence test of generalized-α.
/// - `max_steps`, `min_step`: every method, the same way: a run stops with
///   [`FailureKind::TooManySteps`] after `max_steps` accepted steps, and with
///   [`FailureKind::StepSizeCollapse`] when an adaptive method needs a step at time t below
///   `min_step · max(1, |t|)` (at least 4 ulp of that scale, so that `t + h` always differs
///   from `t`); diffsol's methods check it on the step diffsol plans next (diffsol's own
///   minimum, `min_step` absolute, also applies), and give up after 40 successive error-test
///   failures or 10 Newton failures within one step, reported as a collapse too.
/// - `initial_step`: DOPRI5 and adaptive generalized-α start with it; diffsol's methods use it
///   as the starting guess of their own initial-step estimate.
/// - `max_step`: DOPRI5 and adaptive generalized-α. diffsol 0.19 has no maximum step, so BDF,
///   ESDIRK34 and TR-BDF2 ignore it.
/// - `fixed_step`: RK4 (default: the spacing of the first two output times) and
///   generalized-α (fixed step when set, error control otherwise).
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    pub rtol: f64,
    pub atol: f64,
    /// Maximum number of steps (diffsol's default of 5000 is far too low for long runs).
    pub max_steps: usize,
    /// Initial step; `None` lets the method choose.
    pub initial_step: Option<f64>,
    /// Upper bound on the step; `None` for no bound.
    pub max_step: Option<f64>,
    /// Step of fixed-step methods (RK4, generalized-α without control).
    pub fixed_step: Option<f64>,
    /// Smallest step, relative to `max(1, |t|)` at the time t of the step, before the run is
    /// declared a step-size collapse (see the struct documentation).
    pub min_step: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            max_steps: 10_000_000,
            initial_step: None,
            max_step: None,
            fixed_step: None,
            min_step: 1e-14,
        }
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts: error-test failures plus Newton convergence failures.
    pub rejected_steps: usize,
    /// Evaluations of [`OdeSystem::rhs`] (including initial-step estimation).
    pub rhs_evaluations: usize,
    /// Evaluations of [`OdeSystem::jacobian`].
    pub jacobian_evaluations: usize,
    /// Numeric LU factorisations of the iteration matrix (diffsol: linear solver setups).
    pub factorisations: usize,
    /// Wall time of [`integrate`], observer and `check_step` included.
    pub wall_time_s: f64,
}

/// Why a run ended early.
#[derive(Debug, Clone, PartialEq)]
pub enum FailureKind {
    /// The state or right-hand side became NaN or infinite.
    NonFinite,
    /// The step size fell below [`Settings::min_step`] or the solver gave up.
    StepSizeCollapse,
    /// [`Settings::max_steps`] was reached.
    TooManySteps,
    /// The system or observer asked to stop ([`Control::Stop`]).
    Stopped(String),
    /// The arguments of [`integrate`] are inconsistent (output times, state length, settings).
    InvalidInput(String),
    /// Any other solver error, with its message.
    Solver(String),
}

/// A run that ended before the final time. Output up to `t` has been delivered.
#[derive(Debug, Clone)]
pub struct Failure {
    /// Time of [`Failure::y`]: the last accepted step (or the stop time).
    pub t: f64,
    /// The last accepted state (finite unless the failure is a non-finite accepted state).
    pub y: Vec<f64>,
    pub kind: FailureKind,
    pub stats: Stats,
    /// For [`FailureKind::NonFinite`]: the indices `i` where `y_i` or `f_i(t, y)` was NaN or
    /// infinite in the first non-finite evaluation of the failing step (so the caller can name
    /// the offending states); empty otherwise.
    pub nonfinite_components: Vec<usize>,
    /// For [`FailureKind::NonFinite`]: the time of that first non-finite evaluation.
    pub nonfinite_t: Option<f64>,
    /// Why the step size collapsed or the solver gave up, in words (the step tried and the
    /// minimum, or diffsol's own message); `None` for other kinds.
    pub detail: Option<String>,
    /// For [`FailureKind::StepSizeCollapse`] after failed error tests (DOPRI5 and
    /// generalized-α): the state with the largest weighted error estimate in the last rejected
    /// attempt, so the caller can name it. diffsol does not expose its error vector: `None`.
    pub worst_component: Option<usize>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            FailureKind::NonFinite => {
                write!(f, "non-finite state at t = {:.6} s", self.t)?;
                if !self.nonfinite_components.is_empty() {
                    write!(f, " (components {:?})", self.nonfinite_components)?;
                }
                Ok(())
            }
            FailureKind::StepSizeCollapse => {
                write!(f, "step size collapsed at t = {:.6} s", self.t)?;
                if let Some(d) = &self.detail {
                    write!(f, " ({d})")?;
                }
                if let Some(i) = self.worst_component {
                    write!(f, ", largest error estimate in state {i}")?;
                }
                Ok(())
            }
            FailureKind::TooManySteps => write!(
                f,
                "step limit reached at t = {:.6} s after {} steps (Settings::max_steps)",
                self.t, self.stats.steps
            ),
            FailureKind::Stopped(r) => write!(f, "stopped at t = {:.6} s: {r}", self.t),
            FailureKind::InvalidInput(m) => write!(f, "invalid integrator input: {m}"),
            FailureKind::Solver(m) => write!(f, "solver error at t = {:.6} s: {m}", self.t),
        }
    }
}

impl std::error::Error for Failure {}

/// Integrate `sys` from `(t0, y0)` with `method`, calling `observer` at each of
/// `output_times` (non-decreasing, all `>= t0`; the last one is the end time) in order.
///
/// Outputs come from each method's dense output (interpolation inside the step), never from
/// stored steps, and the method lands exactly on the last output time. After every accepted
/// step [`OdeSystem::check_step`] may stop the run (after the outputs inside that step were
/// delivered). A stop from the observer or `check_step` returns
/// `Err(Failure { kind: FailureKind::Stopped(reason), .. })`; every other failure also keeps
/// the output delivered so far.
///
/// ```
/// use solvers::{Control, Method, OdeSystem, Settings, SparsityPattern, integrate};
///
/// /// y' = −2 y
/// struct Decay(SparsityPattern);
/// impl OdeSystem for Decay {
///     fn nstates(&self) -> usize { 1 }
///     fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) { f[0] = -2.0 * y[0]; }
///     fn jacobian_pattern(&self) -> &SparsityPattern { &self.0 }
///     fn jacobian(&mut self, _t: f64, _y: &[f64], v: &mut [f64]) { v[0] = -2.0; }
/// }
///
/// let mut sys = Decay(SparsityPattern::from_entries(1, &[(0, 0)]));
/// let times = [0.0, 0.5, 1.0];
/// let mut rows = Vec::new();
/// let stats = integrate(&mut sys, Method::Bdf, 0.0, &[1.0], &times, &Settings::default(),
///     &mut |t, y| { rows.push((t, y[0])); Control::Continue }).unwrap();
/// assert_eq!(rows.len(), 3);
/// assert!((rows[2].1 - (-2.0f64).exp()).abs() < 1e-5);
/// assert!(stats.steps > 0 && stats.jacobian_evaluations > 0);
/// ```
pub fn integrate<S: OdeSystem + ?Sized>(
    sys: &mut S,
    method: Method,
    t0: f64,
    y0: &[f64],
    output_times: &[f64],
    settings: &Settings,
    observer: &mut dyn FnMut(f64, &[f64]) -> Control,
) -> Result<Stats, Failure> {
    let start = std::time::Instant::now();
    let result = if let Err(msg) = driver::validate(sys, method, t0, y0, output_times, settings) {
        Err(Failure {
            t: t0,
            y: y0.to_vec(),
            kind: FailureKind::InvalidInput(msg),
            stats: Stats::default(),
            nonfinite_components: Vec::new(),
            nonfinite_t: None,
            detail: None,
            worst_component: None,
        })
    } else {
        {
            let mut out = driver::Outputs::new(output_times, observer);
            match method {
                Method::Bdf | Method::Esdirk34 | Method::TrBdf2 => {
                    diffsol_adapter::integrate(sys, method, t0, y0, &mut out, settings)
                }
                Method::Dopri5 => explicit_rk::dopri5(sys, t0, y0, &mut out, settings),
                Method::Rk4 => explicit_rk::rk4(sys, t0, y0, &mut out, settings),
                Method::GenAlpha { rho_inf } => gen_alpha::integrate(
                    sys,
                    GenAlphaParams::chung_hulbert(rho_inf),
                    t0,
                    y0,
                    &mut out,
                    settings,
                ),
                Method::Hht { rho_inf } => gen_alpha::integrate(
                    sys,
                    GenAlphaParams::hht(rho_inf),
                    t0,
                    y0,
                    &mut out,
                    settings,
                ),
                Method::Newmark { beta, gamma } => gen_alpha::integrate(
                    sys,
                    GenAlphaParams::newmark(beta, gamma),
                    t0,
                    y0,
                    &mut out,
                    settings,
                ),
            }
        }
    };
    let wall = start.elapsed().as_secs_f64();
    match result {
        Ok(mut stats) => {
            stats.wall_time_s = wall;
            Ok(stats)
        }
        Err(mut failure) => {
            failure.stats.wall_time_s = wall;
            Err(failure)
        }
    }
}
