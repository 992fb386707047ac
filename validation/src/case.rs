//! The vocabulary of validation: a [`Case`] (one literature or analytic case, with its id,
//! title and source) runs and returns [`Check`]s — a computed value beside its reference, with
//! the tolerance that decides pass or fail — collected in a [`CaseResult`].
//!
//! Pass or fail is decided here, once, from the tolerance ([`Tolerance::contains`]); a case
//! cannot mark a check as passed by other means. A check outside its tolerance is a failure
//! unless the reviewed list of known discrepancies ([`crate::known`]) names it, which makes it
//! KNOWN; a listed check that passes is FIXED and fails, so that the list stays true.
//!
//! This module knows no mechanics; the cases live in [`crate::cases`].

use std::fmt;
use std::time::Instant;

use engine::diag::Error;
use serde::{Deserialize, Serialize};

use crate::known::{Known, Status};

/// How far a value may lie from its reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// |value − reference| ≤ t (in the check's unit).
    Absolute(f64),
    /// |value − reference| ≤ t·|reference|.
    Relative(f64),
    /// Published limits: lower ≤ value ≤ upper (e.g. EN 15302 Annex F).
    Limits { lower: f64, upper: f64 },
}

impl Tolerance {
    /// The interval of accepted values for `reference`.
    pub fn limits(&self, reference: f64) -> (f64, f64) {
        match *self {
            Tolerance::Absolute(t) => (reference - t, reference + t),
            Tolerance::Relative(t) => {
                let d = t * reference.abs();
                (reference - d, reference + d)
            }
            Tolerance::Limits { lower, upper } => (lower, upper),
        }
    }

    /// Whether `value` is accepted (a non-finite value never is).
    pub fn contains(&self, value: f64, reference: f64) -> bool {
        let (lo, hi) = self.limits(reference);
        value.is_finite() && lo <= value && value <= hi
    }

    /// Distance of `value` to the nearer limit, positive inside (NaN for a non-finite value).
    pub fn margin(&self, value: f64, reference: f64) -> f64 {
        if !value.is_finite() {
            return f64::NAN;
        }
        let (lo, hi) = self.limits(reference);
        (value - lo).min(hi - value)
    }
}

/// Significant digits for values shown to people.
const DIGITS: usize = 4;

/// A number with [`DIGITS`] significant digits, in scientific notation when very small or
/// large.
pub fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let mag = v.abs().log10().floor();
    if !(-3.0..5.0).contains(&mag) {
        return format!("{:.*e}", DIGITS - 1, v);
    }
    let decimals = (DIGITS as i32 - 1 - mag as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

/// [`format_number`] without trailing zeros after the decimal point (for limits).
pub fn format_short(v: f64) -> String {
    let s = format_number(v);
    let (mantissa, exponent) = match s.find('e') {
        Some(k) => s.split_at(k),
        None => (s.as_str(), ""),
    };
    if !mantissa.contains('.') {
        return s;
    }
    let trimmed = mantissa.trim_end_matches('0').trim_end_matches('.');
    format!("{trimmed}{exponent}")
}

impl fmt::Display for Tolerance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Tolerance::Absolute(t) => write!(f, "±{}", format_short(t)),
            Tolerance::Relative(t) => write!(f, "±{} %", format_short(100.0 * t)),
            Tolerance::Limits { lower, upper } => {
                write!(f, "[{}, {}]", format_short(lower), format_short(upper))
            }
        }
    }
}

/// One computed quantity beside its reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// What is compared, with where (e.g. "tan γe at ŷ = 2.5 mm").
    pub quantity: String,
    pub value: f64,
    pub reference: f64,
    pub tolerance: Tolerance,
    /// Unit of value and reference ("-" for dimensionless).
    pub unit: String,
    /// Set by [`Check::new`] from the tolerance.
    pub pass: bool,
    /// [`Status::Pass`] or [`Status::Fail`] from the tolerance, then KNOWN or FIXED by the
    /// list of known discrepancies when the case runs ([`Case::run`]).
    pub status: Status,
    /// Why a value differs, or how the reference was read; empty if nothing to say.
    pub note: String,
}

impl Check {
    /// A check whose pass/fail follows from `tolerance`.
    pub fn new(
        quantity: impl Into<String>,
        value: f64,
        reference: f64,
        tolerance: Tolerance,
        unit: impl Into<String>,
    ) -> Self {
        let pass = tolerance.contains(value, reference);
        Self {
            quantity: quantity.into(),
            value,
            reference,
            tolerance,
            unit: unit.into(),
            pass,
            status: if pass { Status::Pass } else { Status::Fail },
            note: String::new(),
        }
    }

    /// The same check with a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// Distance to the nearer limit in the check's unit, positive inside.
    pub fn margin(&self) -> f64 {
        self.tolerance.margin(self.value, self.reference)
    }

    /// The margin as a fraction of the half-width of the accepted interval: 1 at its centre,
    /// 0 on a limit, negative outside. Makes checks of different units comparable.
    pub fn relative_margin(&self) -> f64 {
        let (lo, hi) = self.tolerance.limits(self.reference);
        let half = 0.5 * (hi - lo);
        let m = self.margin();
        if half > 0.0 {
            m / half
        } else if m >= 0.0 {
            0.0
        } else {
            f64::NEG_INFINITY
        }
    }
}

/// What a case's computation returns: its checks and remarks on the case as a whole (what
/// was covered, modelling choices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outcome {
    pub checks: Vec<Check>,
    pub notes: Vec<String>,
}

impl From<Vec<Check>> for Outcome {
    fn from(checks: Vec<Check>) -> Self {
        Self {
            checks,
            notes: Vec::new(),
        }
    }
}

impl Outcome {
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
}

type RunFn = dyn Fn() -> Result<Outcome, Error> + Send + Sync;

/// One validation case: a literature or analytic case with its source, and the computation
/// that compares the engine with it.
pub struct Case {
    /// Dotted id, family first (e.g. `en15302.annex_e.E1`); filters match its prefix.
    pub id: String,
    pub title: String,
    /// Citation of the reference (standard, paper, data file).
    pub source: String,
    /// Long-running: skipped unless asked for.
    pub slow: bool,
    run: Box<RunFn>,
}

impl fmt::Debug for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Case")
            .field("id", &self.id)
            .field("title", &self.title)
            .field("source", &self.source)
            .field("slow", &self.slow)
            .finish_non_exhaustive()
    }
}

impl Case {
    pub fn new(
        id: impl Into<String>,
        title: impl Into<String>,
        source: impl Into<String>,
        run: impl Fn() -> Result<Outcome, Error> + Send + Sync + 'static,
    ) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            source: source.into(),
            slow: false,
            run: Box::new(run),
        }
    }

    /// Mark the case as long-running.
    pub fn slow(mut self) -> Self {
        self.slow = true;
        self
    }

    /// Run the computation, with each check's status against the shipped list of known
    /// discrepancies. An error or a panic inside it becomes a failed result with the message,
    /// so that one broken case does not hide the others.
    pub fn run(&self) -> CaseResult {
        self.run_with(crate::known::shipped())
    }

    /// [`Case::run`] against a given list of known discrepancies.
    pub fn run_with(&self, known: &Known) -> CaseResult {
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (self.run)()));
        let (outcome, error) = match outcome {
            Ok(Ok(o)) => (o, None),
            Ok(Err(e)) => (Outcome::default(), Some(e.to_string())),
            Err(payload) => {
                let msg = payload
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown panic".to_string());
                (Outcome::default(), Some(format!("panicked: {msg}")))
            }
        };
        // A case that returns nothing has checked nothing: that is a failure too.
        let error = error.or_else(|| {
            outcome
                .checks
                .is_empty()
                .then(|| "the case returned no checks".to_string())
        });
        let mut checks = outcome.checks;
        for c in &mut checks {
            c.status = known.status(&self.id, &c.quantity, c.pass);
        }
        CaseResult {
            id: self.id.clone(),
            title: self.title.clone(),
            source: self.source.clone(),
            checks,
            notes: outcome.notes,
            error,
            elapsed_s: start.elapsed().as_secs_f64(),
        }
    }
}

/// The result of running one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseResult {
    pub id: String,
    pub title: String,
    pub source: String,
    pub checks: Vec<Check>,
    pub notes: Vec<String>,
    /// Why the case could not be evaluated (bad data file, numerical failure, no checks).
    pub error: Option<String>,
    /// Wall time of the run [s].
    pub elapsed_s: f64,
}

impl CaseResult {
    /// The case ran and no check failed (known discrepancies allowed).
    pub fn passed(&self) -> bool {
        self.error.is_none() && !self.checks.iter().any(|c| c.status.is_failure())
    }

    /// The case ran and every check is inside its tolerance.
    pub fn all_inside(&self) -> bool {
        self.error.is_none() && self.checks.iter().all(|c| c.pass)
    }

    /// Checks that fail: outside their tolerance and not listed, or listed but passing.
    pub fn failed_checks(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| c.status.is_failure())
    }

    /// Checks outside their tolerance that the list of known discrepancies names.
    pub fn known_checks(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| c.status == Status::Known)
    }

    /// The check closest to (or furthest beyond) its limits, by [`Check::relative_margin`]
    /// (a non-finite value counts as the worst).
    pub fn worst(&self) -> Option<&Check> {
        let key = |c: &Check| {
            let m = c.relative_margin();
            if m.is_nan() { f64::NEG_INFINITY } else { m }
        };
        self.checks.iter().min_by(|a, b| key(a).total_cmp(&key(b)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_accept_their_interval_and_nothing_else() {
        let abs = Tolerance::Absolute(0.05);
        assert!(abs.contains(1.05, 1.0) && abs.contains(0.95, 1.0));
        assert!(!abs.contains(1.0501, 1.0) && !abs.contains(f64::NAN, 1.0));
        let rel = Tolerance::Relative(0.01);
        assert!(rel.contains(-2.019, -2.0) && !rel.contains(-2.021, -2.0));
        let lim = Tolerance::Limits {
            lower: 0.012,
            upper: 0.037,
        };
        assert!(lim.contains(0.012, 0.025) && !lim.contains(0.0371, 0.025));
        assert!((lim.margin(0.030, 0.025) - 0.007).abs() < 1e-15);
        assert!(lim.margin(0.078, 0.025) < 0.0);
    }

    #[test]
    fn a_check_passes_only_inside_its_tolerance() {
        let c = Check::new("x", 0.078, 0.025, Tolerance::Absolute(0.0125), "-");
        assert!(!c.pass);
        assert!((c.margin() - (0.0125 - 0.053)).abs() < 1e-15);
        assert!(c.relative_margin() < -3.0);
        let c = Check::new("x", 0.0251, 0.025, Tolerance::Absolute(0.0125), "-");
        assert!(c.pass && c.relative_margin() > 0.99);
    }

    #[test]
    fn errors_panics_and_empty_cases_fail() {
        let e = Case::new("t.err", "", "", || Err(Error::Numerical("diverged".into()))).run();
        assert!(!e.passed() && e.error.as_deref() == Some("diverged"));
        let p = Case::new("t.panic", "", "", || panic!("boom")).run();
        assert_eq!(p.error.as_deref(), Some("panicked: boom"));
        let n = Case::new("t.none", "", "", || Ok(Outcome::default())).run();
        assert!(!n.passed());
        let ok = Case::new("t.ok", "", "", || {
            Ok(vec![Check::new("x", 1.0, 1.0, Tolerance::Relative(1e-9), "m")].into())
        })
        .run();
        assert!(ok.passed());
    }

    #[test]
    fn worst_check_is_the_smallest_relative_margin() {
        let r = Case::new("t", "", "", || {
            Ok(vec![
                Check::new("a", 1.0, 1.0, Tolerance::Absolute(0.1), "m"),
                Check::new("b", 10.8, 10.0, Tolerance::Absolute(1.0), "m"),
                Check::new("c", 1.05, 1.0, Tolerance::Absolute(0.1), "m"),
            ]
            .into())
        })
        .run();
        assert_eq!(r.worst().unwrap().quantity, "b");
    }

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(format_number(0.009791), "0.009791");
        assert_eq!(format_number(0.30451), "0.3045");
        assert_eq!(format_number(4.3812), "4.381");
        assert_eq!(format_number(1234.4), "1234");
        assert_eq!(format_number(2.5e-12), "2.500e-12");
        assert_eq!(format_number(1.15e9), "1.150e9");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_short(0.0120), "0.012");
        assert_eq!(format_short(1e-12), "1e-12");
        assert_eq!(format_short(2.0), "2");
        assert_eq!(Tolerance::Relative(0.005).to_string(), "±0.5 %");
        assert_eq!(
            Tolerance::Limits {
                lower: 0.0,
                upper: 0.01
            }
            .to_string(),
            "[0, 0.01]"
        );
    }
}
