//! Integrators side by side: every method at every tolerance against one reference run.
//!
//! What it does: [`compare`] integrates a compiled model from its start state (static
//! equilibrium plus initial offsets, as `engine run` does) with each requested method at
//! each tolerance, keeps the states at the model's output times, evaluates the chosen output
//! channels from them, and measures the difference to a reference run. [`Comparison`] then
//! renders a text table, `compare.csv`, `compare.json` and the log–log work–precision plot
//! `work_precision.svg` (error against wall time, one line per method, in the spirit of the
//! work–precision diagrams of DifferentialEquations.jl's SciMLBenchmarks).
//!
//! What it does not do: choose a method for the user, or run anything in parallel (runs are
//! timed one after the other so they do not compete for the cores).
//!
//! # What a "tolerance" means for each method
//! - Error-controlled methods (bdf, esdirk34, tr-bdf2, dopri5, gen-alpha, hht, newmark): the
//!   run uses `rtol = tol` and `atol = tol · (atol/rtol of the model's simulation settings)`,
//!   so the model's ratio of absolute to relative tolerance is kept at every tolerance.
//!   gen-alpha runs with its own error control (not with a fixed step).
//! - rk4 (fixed step, order 4): `h = tol^(1/4) · h_stab`, with `h_stab = 2√2 / ρ(J)` the
//!   largest stable RK4 step for the fastest eigenvalue of the Jacobian `J = ∂f/∂y` at the
//!   start state (ρ = spectral radius; RK4's stability region meets the imaginary axis at
//!   ±2√2, Hairer & Wanner, *Solving ODEs II*, §IV.2, Fig. 2.1). Local error ∝ (hλ)^5, so
//!   `tol^(1/4)` scales the error like `tol` while `tol ≤ 1e-3` keeps every `|hλ| ≤ 0.5`. A
//!   step tied to the model's own time scale, not to the output rate, keeps rk4 comparable
//!   with the others across models. If ρ is zero or cannot be computed, `h_stab` is the output
//!   interval. The reported `rtol`/`atol` of an rk4 run are not used by the method.
//!
//! # The reference
//! By default bdf at `rtol = 1e-10`, `atol = 1e-10 · (atol/rtol of the model)`; any method
//! and tolerance can be chosen instead (an rk4 reference takes its step from the same mapping
//! as the compared rk4 runs). As a check of the reference itself, the reference
//! method is also run at ten times the reference tolerance; the difference between the two
//! is the *reference resolution*: errors at or below it are not resolved by this reference
//! and are flagged.
//!
//! # Error measures (at the output times)
//! For each chosen channel c: `max_abs_c = max_t |y_c(t) − y_ref,c(t)|` and
//! `rms_abs_c = sqrt(mean_t (y_c − y_ref,c)²)`, in the channel's unit. To combine channels
//! of different units each is divided by the RMS of the reference channel over time,
//! `s_c = sqrt(mean_t y_ref,c²)` (the static part included, as the integrators' relative
//! tolerance also acts on the whole value; a channel whose reference is identically zero is
//! not divided): `max_error = max_c max_abs_c / s_c`, `rms_error = sqrt(mean_c (rms_abs_c /
//! s_c)²)`. Both are dimensionless.
//!
//! `state_error` measures the whole state vector in the units the tolerances act on:
//! `max_t max_i |y_i(t) − y_ref,i(t)| / (max_t |y_ref,i| + atol/rtol)`, the error of each state
//! relative to its peak magnitude, with the model's `atol/rtol` as the floor of that magnitude
//! (the same floor the integrators' error weights `atol + rtol·|y|` have).
//!
//! # How far apart the methods are
//! Each error-controlled method keeps its local error per step near the tolerance, so its
//! global error is roughly `0.04–0.14 × steps × tol` on the vertical car: the low-order methods
//! (tr-bdf2 and the generalized-α family, order 2) take the most steps and sit furthest from
//! the reference at a given tolerance, and the gap grows as `tol^(−1/(p+1))` towards tight
//! tolerances (see the tests `vertical_car_agreement_*` and
//! `vertical_car_tolerance_proportionality_*`). Compare methods at equal error (the
//! work–precision plot), not at equal tolerance.
//!
//! # Wall time
//! The integration alone is timed (inside `solvers::integrate`; the observer only copies the
//! state at each output time, channels are evaluated afterwards). A run shorter than
//! [`Timing::min_total_s`] is repeated until the repeats add up to it (at most
//! [`Timing::max_repeats`] times) and the median is reported, since the machine is noisy.
//!
//! # The files
//! `options` (what to run: methods, tolerances, the reference, each run's solver settings),
//! `run` ([`compare`] and its results), `measure` (errors against the reference) and `render`
//! (table, CSV, JSON, plots).

mod measure;
mod options;
mod render;
mod run;
#[cfg(test)]
mod tests;

pub use self::measure::{ChannelError, ChannelInfo, Errors};
pub use self::options::{
    CompareOptions, DEFAULT_METHODS, DEFAULT_REFERENCE_TOL, DEFAULT_TOLERANCES, Reference, Timing,
    atol_ratio, default_reference, parse_method, parse_methods, parse_reference, parse_tolerances,
    reference_at, rk4_stability_step, rk4_step, settings_for, spectral_radius,
};
pub use self::render::Written;
pub use self::run::{Comparison, ReferenceRun, RunResult, RunStatus, compare};
