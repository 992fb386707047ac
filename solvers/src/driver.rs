//! Pieces shared by every method: argument checks, the output cursor that feeds the observer
//! at the requested times from a method's dense output, the weighted error norm, and the
//! construction of [`Failure`] values.
//!
//! Nothing here integrates; each method module owns its stepping loop and calls into this.

use crate::{Control, Failure, FailureKind, GenAlphaParams, Method, OdeSystem, Settings, Stats};

/// Check the arguments of [`crate::integrate`] before any evaluation.
pub(crate) fn validate<S: OdeSystem + ?Sized>(
    sys: &S,
    method: Method,
    t0: f64,
    y0: &[f64],
    output_times: &[f64],
    settings: &Settings,
) -> Result<(), String> {
    let n = sys.nstates();
    if y0.len() != n {
        return Err(format!("y0 has {} values, the system {n} states", y0.len()));
    }
    if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
        return Err(format!("y0[{i}] = {} is not finite", y0[i]));
    }
    let pattern = sys.jacobian_pattern();
    if pattern.n != n || pattern.col_ptr.len() != n + 1 {
        return Err(format!(
            "Jacobian pattern is {}x{} for {n} states",
            pattern.n, pattern.n
        ));
    }
    if !t0.is_finite() {
        return Err(format!("t0 = {t0} is not finite"));
    }
    if output_times.is_empty() {
        return Err("no output times".into());
    }
    let mut prev = t0;
    for (i, &t) in output_times.iter().enumerate() {
        if !t.is_finite() || t < prev {
            return Err(format!(
                "output time [{i}] = {t} is not finite, or before t0 or the previous output time"
            ));
        }
        prev = t;
    }
    if !(settings.rtol > 0.0 && settings.atol > 0.0) {
        return Err(format!(
            "tolerances must be positive (rtol = {}, atol = {})",
            settings.rtol, settings.atol
        ));
    }
    if let Some(h) = settings.fixed_step
        && !(h > 0.0 && h.is_finite())
    {
        return Err(format!("fixed step {h} must be positive"));
    }
    if let Some(h) = settings.max_step
        && h.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(format!("maximum step {h} must be positive"));
    }
    if settings.min_step.is_nan() || settings.min_step < 0.0 {
        return Err(format!(
            "minimum step {} must be non-negative",
            settings.min_step
        ));
    }
    let n2 = sys.second_order_dim();
    if 2 * n2 > n {
        return Err(format!(
            "second-order dimension {n2} needs at least {} states, the system has {n}",
            2 * n2
        ));
    }
    match method {
        Method::GenAlpha { rho_inf } if !(0.0..=1.0).contains(&rho_inf) => {
            return Err(format!("generalized-α needs ρ∞ in [0, 1], got {rho_inf}"));
        }
        Method::Hht { rho_inf } if !(0.5..=1.0).contains(&rho_inf) => {
            return Err(format!("HHT-α needs ρ∞ in [1/2, 1], got {rho_inf}"));
        }
        Method::Newmark { beta, gamma } => GenAlphaParams::check_newmark(beta, gamma)?,
        _ => {}
    }
    Ok(())
}

/// The requested output times and the observer, with a cursor on the next time to deliver.
pub(crate) struct Outputs<'a> {
    times: &'a [f64],
    next: usize,
    observer: &'a mut dyn FnMut(f64, &[f64]) -> Control,
    buf: Vec<f64>,
}

impl<'a> Outputs<'a> {
    pub(crate) fn new(
        times: &'a [f64],
        observer: &'a mut dyn FnMut(f64, &[f64]) -> Control,
    ) -> Self {
        Self {
            times,
            next: 0,
            observer,
            buf: Vec::new(),
        }
    }

    /// The end time (the last output time).
    pub(crate) fn t_end(&self) -> f64 {
        *self
            .times
            .last()
            .expect("validated: output times not empty")
    }

    /// Spacing of the first two output times, or the whole span if there is one output.
    pub(crate) fn spacing(&self, t0: f64) -> f64 {
        if self.times.len() >= 2 {
            let d = self.times[1] - self.times[0];
            if d > 0.0 {
                return d;
            }
        }
        self.t_end() - t0
    }

    pub(crate) fn all_delivered(&self) -> bool {
        self.next >= self.times.len()
    }

    /// Deliver every output time `<= t_new` (the end of an accepted step ending in state
    /// `y_new`). Times strictly inside the step are filled by `interpolate(t, out)`; a time equal
    /// to `t_new` gets `y_new` itself, so the end time is honoured exactly.
    pub(crate) fn deliver(
        &mut self,
        t_new: f64,
        y_new: &[f64],
        mut interpolate: impl FnMut(f64, &mut [f64]),
    ) -> Result<(), String> {
        while let Some(&t) = self.times.get(self.next) {
            if t > t_new {
                break;
            }
            self.next += 1;
            let control = if t == t_new {
                (self.observer)(t, y_new)
            } else {
                self.buf.resize(y_new.len(), 0.0);
                interpolate(t, &mut self.buf);
                (self.observer)(t, &self.buf)
            };
            if let Control::Stop(reason) = control {
                return Err(reason);
            }
        }
        Ok(())
    }
}

/// Weighted RMS norm `sqrt(mean((e_i / (atol + rtol * max(|a_i|, |b_i|)))^2))`
/// (Hairer, Nørsett & Wanner, Solving ODEs I, 2nd ed., §II.4, eq. (4.11)).
pub(crate) fn error_norm(e: &[f64], a: &[f64], b: &[f64], rtol: f64, atol: f64) -> f64 {
    if e.is_empty() {
        return 0.0;
    }
    let sum: f64 = e
        .iter()
        .zip(a.iter().zip(b))
        .map(|(&ei, (&ai, &bi))| {
            let sc = atol + rtol * ai.abs().max(bi.abs());
            (ei / sc).powi(2)
        })
        .sum();
    (sum / e.len() as f64).sqrt()
}

/// Indices where `y` or `f` is NaN or infinite.
pub(crate) fn nonfinite_components(y: &[f64], f: &[f64]) -> Vec<usize> {
    (0..y.len().max(f.len()))
        .filter(|&i| {
            y.get(i).is_some_and(|v| !v.is_finite()) || f.get(i).is_some_and(|v| !v.is_finite())
        })
        .collect()
}

/// The first non-finite evaluation seen since the last accepted step.
#[derive(Debug, Clone, Default)]
pub(crate) struct NonFiniteRecord {
    pub(crate) seen: Option<(f64, Vec<usize>)>,
}

impl NonFiniteRecord {
    /// Check one right-hand-side evaluation; remember the first non-finite one.
    pub(crate) fn check(&mut self, t: f64, y: &[f64], f: &[f64]) -> bool {
        let finite = y.iter().all(|v| v.is_finite()) && f.iter().all(|v| v.is_finite());
        if !finite && self.seen.is_none() {
            self.seen = Some((t, nonfinite_components(y, f)));
        }
        finite
    }

    /// Check Jacobian values (in `pattern` order); remember the rows of non-finite entries.
    pub(crate) fn check_jacobian(
        &mut self,
        t: f64,
        pattern: &crate::SparsityPattern,
        values: &[f64],
    ) -> bool {
        if values.iter().all(|v| v.is_finite()) {
            return true;
        }
        if self.seen.is_none() {
            let mut rows: Vec<usize> = values
                .iter()
                .zip(&pattern.row_idx)
                .filter(|(v, _)| !v.is_finite())
                .map(|(_, &r)| r)
                .collect();
            rows.sort_unstable();
            rows.dedup();
            self.seen = Some((t, rows));
        }
        false
    }

    pub(crate) fn clear(&mut self) {
        self.seen = None;
    }
}

/// Build a failure at the last accepted state.
pub(crate) fn failure(
    t: f64,
    y: &[f64],
    kind: FailureKind,
    stats: Stats,
    nonfinite: Option<(f64, Vec<usize>)>,
) -> Failure {
    let (nonfinite_t, nonfinite_components) = match (&kind, nonfinite) {
        (FailureKind::NonFinite, Some((tn, c))) => (Some(tn), c),
        _ => (None, Vec::new()),
    };
    Failure {
        t,
        y: y.to_vec(),
        kind,
        stats,
        nonfinite_components,
        nonfinite_t,
        detail: None,
        worst_component: None,
    }
}

/// The smallest step at time `t`, the same for every method: [`Settings::min_step`] times
/// `max(1, |t|)`, and at least 4 ulp of that scale so that `t + h != t`.
pub(crate) fn min_step_at(settings: &Settings, t: f64) -> f64 {
    let scale = t.abs().max(1.0);
    (settings.min_step * scale).max(4.0 * f64::EPSILON * scale)
}

/// A step-size collapse at the last accepted state: the step `h` that was needed is below
/// `h_min`; `worst` is the state with the largest weighted error of the last rejected attempt.
pub(crate) fn collapse(
    t: f64,
    y: &[f64],
    stats: Stats,
    why: &str,
    h: f64,
    h_min: f64,
    worst: Option<usize>,
) -> Failure {
    let mut f = failure(t, y, FailureKind::StepSizeCollapse, stats, None);
    f.detail = Some(format!(
        "{why}: step {h:.3e} s below the minimum {h_min:.3e} s"
    ));
    f.worst_component = worst;
    f
}

/// The index of the largest weighted component `|e_i| / (atol + rtol max(|a_i|, |b_i|))`, if
/// the errors are finite.
pub(crate) fn worst_component(
    e: &[f64],
    a: &[f64],
    b: &[f64],
    rtol: f64,
    atol: f64,
) -> Option<usize> {
    let w = |i: usize| e[i].abs() / (atol + rtol * a[i].abs().max(b[i].abs()));
    if !(0..e.len()).all(|i| w(i).is_finite()) {
        return None;
    }
    (0..e.len()).max_by(|&i, &j| w(i).total_cmp(&w(j)))
}

/// A right-hand side `f(t, y, out)` that returns false when `out` is not finite.
pub(crate) type RhsFn<'a> = dyn FnMut(f64, &[f64], &mut [f64]) -> bool + 'a;

/// Starting step of Hairer, Nørsett & Wanner (Solving ODEs I, 2nd ed., §II.4, "Starting Step
/// Size") for a method of order `p`: an explicit Euler trial step estimates the second
/// derivative. `rhs` returns false when its output is not finite.
pub(crate) fn starting_step(
    rhs: &mut RhsFn<'_>,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    p: f64,
    settings: &Settings,
    span: f64,
) -> f64 {
    let n = y0.len();
    let zeros = vec![0.0; n];
    let sc = |v: &[f64]| error_norm(v, y0, &zeros, settings.rtol, settings.atol);
    let (d0, d1) = (sc(y0), sc(f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(span);
    let y1: Vec<f64> = y0.iter().zip(f0).map(|(y, f)| y + h0 * f).collect();
    let mut f1 = vec![0.0; n];
    if !rhs(t0 + h0, &y1, &mut f1) {
        return h0 * 1e-3;
    }
    let df: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let d2 = sc(&df) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (p + 1.0))
    };
    (100.0 * h0).min(h1).min(span)
}
