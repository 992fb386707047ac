//! Running safety: Nadal's derailment limit, Y/Q per wheel, Prud'homme's track-shift limit on
//! ΣY per axle, and wheel unloading ΔQ/Q0, with the standards' signal processing.
//!
//! What it does: the limit formulas; low-pass filtering (zero-phase Butterworth), the 2 m
//! sliding mean sampled every 0.5 m along the track, and the 0.15 % / 99.85 % percentiles of
//! EN 14363 / UIC 518 as transcribed by a secondary source; an [`AxleSafety`] evaluation of
//! one axle's wheel forces.
//!
//! What it does not do: decide which channel is which wheel's force (the caller passes them),
//! the twisted-track test, quasi-static curve quantities (Y_qst, Q_qst), or the instability
//! criterion on band-passed ΣY.
//!
//! Sources (`docs/sources.md`; formula notes kept in `validation/data/comfort/`):
//! \[Nadal 1908\] (secondary, after the Wikipedia "Nadal formula" article);
//! \[Prud'homme 1967\], EN 14363 / UIC 518 form α (10 kN + 2Q0/3) (textbook); \[EN 14363\]
//! processing: 20 Hz low-pass, 2 m sliding mean every 0.5 m, 0.15 %/99.85 % percentiles, and
//! (Y/Q)_lim = 0.8 for R ≥ 250 m (secondary, \[GENSYS UIC 518\]).
//! The filter order is not given in those sources: a 4th-order Butterworth applied forward
//! and backward (zero phase) is this module's choice.

use serde::{Deserialize, Serialize};

use super::comfort::percentile;
use super::signal::{Band, butterworth};
use crate::diag::{Error, Location};

/// Nadal's limit (Y/Q)_lim = (tan β − μ) / (1 + μ tan β) for flange angle β [rad] and
/// friction coefficient μ (`docs/sources.md` \[Nadal 1908\], secondary).
pub fn nadal_limit(flange_angle: f64, mu: f64) -> f64 {
    let t = flange_angle.tan();
    (t - mu) / (1.0 + mu * t)
}

/// The (Y/Q) limit of UIC 518 / EN 14363 for curve radii R ≥ 250 m (`docs/sources.md`
/// \[EN 14363\], secondary).
pub const YQ_LIMIT_EN14363: f64 = 0.8;

/// Prud'homme's track-shift limit (ΣY)_lim = α (10 kN + P/3) [N] for static axle load
/// P = 2 Q0 [N]; α = 1.0 for locomotives and passenger coaches, 0.85 for freight wagons
/// (and the classic form) (`docs/sources.md` \[Prud'homme 1967\], textbook).
pub fn prudhomme_limit(axle_load: f64, alpha: f64) -> f64 {
    alpha * (10.0e3 + axle_load / 3.0)
}

/// Settings of the EN 14363 / UIC 518 processing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct SafetySettings {
    /// Low-pass cut-off applied to the forces [Hz] (`docs/sources.md` \[EN 14363\]: 20 Hz).
    pub lowpass_hz: f64,
    /// Sliding-mean window along the track [m] (2 m).
    pub window_m: f64,
    /// Spacing of the sliding-mean samples [m] (0.5 m).
    pub step_m: f64,
    /// Upper percentile [%] (99.85); the lower one is 100 − this.
    pub percentile: f64,
    /// Flange angle for Nadal [deg]; by default that of each axle's wheel–rail element (the
    /// largest contact angle of its contact table), else 70° (typical of S1002).
    pub flange_angle_deg: Option<f64>,
    /// Wheel–rail friction coefficient for Nadal; by default that of each axle's wheel–rail
    /// element, else 0.36.
    pub friction: Option<f64>,
    /// Prud'homme factor α (1.0 for passenger coaches).
    pub prudhomme_alpha: f64,
}

impl Default for SafetySettings {
    fn default() -> Self {
        Self {
            lowpass_hz: 20.0,
            window_m: 2.0,
            step_m: 0.5,
            percentile: 99.85,
            flange_angle_deg: None,
            friction: None,
            prudhomme_alpha: 1.0,
        }
    }
}

/// Most sliding-mean windows of one evaluation: 10⁷ (5000 km at the standard 0.5 m step).
pub const MAX_WINDOWS: f64 = 1e7;

/// Mean of `x` over windows of length `window` centred every `step` along the distance `s`
/// (non-decreasing, same length as `x`). Windows are placed from s[0] + window/2 to
/// s[end] − window/2; returns (centres, means).
pub fn sliding_mean_over_distance(
    x: &[f64],
    s: &[f64],
    window: f64,
    step: f64,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    if x.len() != s.len() || x.is_empty() {
        return Err(Error::Numerical(format!(
            "sliding mean: {} values but {} distances",
            x.len(),
            s.len()
        )));
    }
    if !(window > 0.0 && step > 0.0) {
        return Err(Error::Numerical(format!(
            "sliding mean: window ({window} m) and step ({step} m) must be positive"
        )));
    }
    if s.windows(2).any(|w| w[1] < w[0]) {
        return Err(Error::Numerical(
            "sliding mean: distance must not decrease".into(),
        ));
    }
    let (first, last) = (s[0] + 0.5 * window, s[s.len() - 1] - 0.5 * window);
    // the loop below runs once per window: a speed or step in the wrong unit must not make it
    // run (and allocate) for ever
    let windows = (last - first) / step;
    if !(windows <= MAX_WINDOWS) {
        return Err(Error::input(
            Location::None,
            format!(
                "sliding mean: {:.3e} m of track in steps of {step} m are {windows:.3e} windows; at most {MAX_WINDOWS:.0e} are allowed (is the speed in m/s, the step in m?)",
                s[s.len() - 1] - s[0]
            ),
        ));
    }
    let mut centres = Vec::new();
    let mut means = Vec::new();
    // two pointers over [c − w/2, c + w/2], with a prefix sum for the window total
    let mut prefix = Vec::with_capacity(x.len() + 1);
    prefix.push(0.0);
    for v in x {
        prefix.push(prefix.last().unwrap() + v);
    }
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut k = 0usize;
    loop {
        let c = first + k as f64 * step;
        if c > last + 1e-9 * step {
            break;
        }
        while lo < s.len() && s[lo] < c - 0.5 * window {
            lo += 1;
        }
        while hi < s.len() && s[hi] <= c + 0.5 * window {
            hi += 1;
        }
        if hi > lo {
            centres.push(c);
            means.push((prefix[hi] - prefix[lo]) / (hi - lo) as f64);
        }
        k += 1;
    }
    Ok((centres, means))
}

/// Percentile statistics of a processed quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    /// (100 − p)-th percentile.
    pub low: f64,
    /// p-th percentile.
    pub high: f64,
}

impl Extremes {
    fn of(values: &[f64], p: f64) -> Self {
        Self {
            low: percentile(values, 100.0 - p),
            high: percentile(values, p),
        }
    }
    /// The larger magnitude of the two (the assessed value, independent of the sign
    /// convention of the force channels).
    pub fn max_abs(&self) -> f64 {
        self.low.abs().max(self.high.abs())
    }
}

/// Low-pass (zero phase) then 2 m sliding mean then percentiles.
fn process(
    x: &[f64],
    distance: &[f64],
    fs: f64,
    st: &SafetySettings,
) -> Result<(Vec<f64>, Extremes), Error> {
    let filtered = if st.lowpass_hz < 0.5 * fs {
        butterworth(4, Band::LowPass(st.lowpass_hz), fs)?.filtfilt(x)
    } else {
        x.to_vec()
    };
    let (_, m) = sliding_mean_over_distance(&filtered, distance, st.window_m, st.step_m)?;
    if m.is_empty() {
        return Err(Error::Numerical(format!(
            "the run covers less than one {} m sliding-mean window",
            st.window_m
        )));
    }
    let e = Extremes::of(&m, st.percentile);
    Ok((m, e))
}

/// The safety quantities of one axle.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleSafety {
    pub label: String,
    /// (Y/Q)_2m percentiles of the left and right wheel.
    pub yq_left: Extremes,
    pub yq_right: Extremes,
    /// (ΣY)_2m percentiles [N].
    pub sum_y: Extremes,
    /// Static wheel loads Q0 used [N] (left, right).
    pub q0: (f64, f64),
    /// Largest wheel unloading and overloading, min and max of (Q − Q0)/Q0 after the low-pass
    /// and sliding mean, as percentiles (left, right).
    pub dq_left: Extremes,
    pub dq_right: Extremes,
    /// Limits.
    pub nadal: f64,
    pub prudhomme: f64,
    /// The friction coefficient and flange angle [deg] of Nadal's limit.
    pub nadal_inputs: (f64, f64),
    /// The axle's wheel–rail element's friction coefficient and flange angle [deg], when it
    /// has one (they differ from `nadal_inputs` only when the settings override them).
    pub contact: Option<(f64, f64)>,
}

/// Friction coefficient and flange angle [deg] of Nadal's limit when neither the settings
/// nor a wheel–rail element give them: 0.36 is EN 14363's value, 70° is typical of S1002.
pub const NADAL_DEFAULTS: (f64, f64) = (0.36, 70.0);

impl AxleSafety {
    /// Worst (Y/Q) of the two wheels.
    pub fn yq_max(&self) -> f64 {
        self.yq_left.max_abs().max(self.yq_right.max_abs())
    }
    /// Worst wheel unloading −ΔQ/Q0 (positive when a wheel is unloaded).
    pub fn unloading_max(&self) -> f64 {
        (-self.dq_left.low).max(-self.dq_right.low)
    }
}

/// Lateral (Y) and vertical (Q) wheel–rail forces of one axle [N], sampled at `fs`.
#[derive(Debug, Clone, Copy)]
pub struct AxleForces<'a> {
    pub y_left: &'a [f64],
    pub q_left: &'a [f64],
    pub y_right: &'a [f64],
    pub q_right: &'a [f64],
}

/// Evaluate one axle. `distance` [m] is the travelled distance at each sample; `q0` the static
/// wheel loads (left, right) [N], or `None` to take the mean of each Q over the run.
pub fn evaluate_axle(
    label: &str,
    f: AxleForces<'_>,
    distance: &[f64],
    fs: f64,
    q0: Option<(f64, f64)>,
    st: &SafetySettings,
    contact: Option<(f64, f64)>,
) -> Result<AxleSafety, Error> {
    let from_contact = contact.unwrap_or(NADAL_DEFAULTS);
    let nadal_inputs = (
        st.friction.unwrap_or(from_contact.0),
        st.flange_angle_deg.unwrap_or(from_contact.1),
    );
    let n = distance.len();
    for (name, v) in [
        ("Y left", f.y_left),
        ("Q left", f.q_left),
        ("Y right", f.y_right),
        ("Q right", f.q_right),
    ] {
        if v.len() != n {
            return Err(Error::Numerical(format!(
                "axle {label}: {name} has {} samples, distance {n}",
                v.len()
            )));
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let q0 = q0.unwrap_or((mean(f.q_left), mean(f.q_right)));
    if !(q0.0 > 0.0 && q0.1 > 0.0) {
        return Err(Error::Numerical(format!(
            "axle {label}: static wheel loads must be positive, got {} N and {} N",
            q0.0, q0.1
        )));
    }
    // Y/Q sample by sample, guarded against lift-off (Q ≤ 0 gives an infinite ratio)
    let ratio = |y: &[f64], q: &[f64]| -> Vec<f64> {
        y.iter()
            .zip(q)
            .map(|(y, q)| {
                if *q > 0.0 {
                    y / q
                } else {
                    f64::INFINITY.copysign(*y)
                }
            })
            .collect()
    };
    let clamp_inf = |v: Vec<f64>| -> Vec<f64> {
        // a wheel lift-off makes Y/Q unbounded: keep it visible but finite for the filter
        v.into_iter().map(|r| r.clamp(-1e3, 1e3)).collect()
    };
    let (_, yq_left) = process(&clamp_inf(ratio(f.y_left, f.q_left)), distance, fs, st)?;
    let (_, yq_right) = process(&clamp_inf(ratio(f.y_right, f.q_right)), distance, fs, st)?;
    let sum: Vec<f64> = f.y_left.iter().zip(f.y_right).map(|(a, b)| a + b).collect();
    let (_, sum_y) = process(&sum, distance, fs, st)?;
    let dq = |q: &[f64], q0: f64| -> Vec<f64> { q.iter().map(|v| (v - q0) / q0).collect() };
    let (_, dq_left) = process(&dq(f.q_left, q0.0), distance, fs, st)?;
    let (_, dq_right) = process(&dq(f.q_right, q0.1), distance, fs, st)?;
    Ok(AxleSafety {
        label: label.to_string(),
        yq_left,
        yq_right,
        sum_y,
        q0,
        dq_left,
        dq_right,
        nadal: nadal_limit(nadal_inputs.1.to_radians(), nadal_inputs.0),
        prudhomme: prudhomme_limit(q0.0 + q0.1, st.prudhomme_alpha),
        nadal_inputs,
        contact,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Computed from Nadal's formula (`validation/data/safety/nadal_limit.csv`): 70°/0.36 → 1.20, 70°/0.30 → 1.34,
    /// 68°/0.25 → 1.37, 60°/0.36 → 0.85.
    #[test]
    fn nadal_limit_reference_table() {
        for (beta, mu, lim) in [
            (70.0f64, 0.36, 1.20),
            (70.0, 0.30, 1.34),
            (68.0, 0.25, 1.37),
            (60.0, 0.36, 0.85),
        ] {
            let v = nadal_limit(beta.to_radians(), mu);
            assert!((v - lim).abs() < 0.005, "{beta}° μ={mu}: {v} vs {lim}");
        }
        // no friction: the limit is tan β
        assert!((nadal_limit(1.0, 0.0) - 1.0f64.tan()).abs() < 1e-15);
    }

    /// Corail, computed (`docs/sources.md` \[Prud'homme 1967\]): P = 103 kN → 44.3 kN (α = 1) and 37.7 kN (0.85);
    /// "118 kN" → 49.2 kN and 41.8 kN. The second row matches P = 48 t · 9.81 / 4 = 117.7 kN
    /// (with 118.0 kN it would be 49.3 / 41.9 kN), so the axle loads are m g / 4 here.
    #[test]
    fn prudhomme_limit_corail_table() {
        let axle = |tonnes: f64| tonnes * 1e3 * 9.81 / 4.0;
        for (p, a1, a085) in [(axle(42.0), 44.3e3, 37.7e3), (axle(48.0), 49.2e3, 41.8e3)] {
            assert!((prudhomme_limit(p, 1.0) - a1).abs() < 0.06e3, "{p}");
            assert!((prudhomme_limit(p, 0.85) - a085).abs() < 0.06e3, "{p}");
        }
    }

    #[test]
    fn sliding_mean_of_a_ramp_is_the_ramp_at_the_centres() {
        // 0.01 m spacing, value = distance: the mean over a centred window is the centre
        let s: Vec<f64> = (0..=1000).map(|i| f64::from(i) * 0.01).collect();
        let (c, m) = sliding_mean_over_distance(&s, &s, 2.0, 0.5).unwrap();
        assert_eq!(c.len(), 17); // centres 1.0, 1.5, …, 9.0
        for (c, m) in c.iter().zip(&m) {
            assert!((c - m).abs() < 1e-9, "{c} {m}");
        }
        assert!(sliding_mean_over_distance(&s, &s[1..], 2.0, 0.5).is_err());
        assert!(sliding_mean_over_distance(&s, &s, 0.0, 0.5).is_err());
    }

    /// A steady flanging axle: constant forces give the force ratios themselves; a 15 Hz
    /// ripple of ±20 % on Y averages out over the 2 m window at 30 m/s (the window lasts
    /// 1/15 s: exactly one period).
    #[test]
    fn axle_evaluation_of_steady_forces_and_an_averaged_ripple() {
        let fs = 200.0;
        let v = 30.0; // m/s: 2 m window = 1/15 s
        let n = 4000usize;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
        let distance: Vec<f64> = t.iter().map(|t| v * t).collect();
        let q = 50e3;
        let ripple: Vec<f64> = t
            .iter()
            .map(|t| 0.2 * (2.0 * std::f64::consts::PI * 15.0 * t).sin())
            .collect();
        let y_left: Vec<f64> = ripple.iter().map(|r| 30e3 * (1.0 + r)).collect();
        let y_right = vec![-10e3; n];
        let q_left = vec![q; n];
        let q_right = vec![q; n];
        let st = SafetySettings::default();
        let r = evaluate_axle(
            "axle 1",
            AxleForces {
                y_left: &y_left,
                q_left: &q_left,
                y_right: &y_right,
                q_right: &q_right,
            },
            &distance,
            fs,
            None,
            &st,
            None,
        )
        .unwrap();
        // the 15 Hz ripple (reduced by the 20 Hz low-pass) is averaged out by the one-period
        // window to within sampling error
        assert!((r.yq_left.high - 0.6).abs() < 0.01, "{:?}", r.yq_left);
        assert!((r.yq_right.low + 0.2).abs() < 1e-6);
        assert!((r.sum_y.high - 20e3).abs() < 300.0, "{:?}", r.sum_y);
        assert_eq!(r.q0, (q, q));
        assert!(r.unloading_max().abs() < 1e-9);
        assert!((r.nadal - 1.2).abs() < 0.005);
        assert_eq!(r.nadal_inputs, NADAL_DEFAULTS);
        // a contact element's values are taken unless the settings override them
        let forces = AxleForces {
            y_left: &y_left,
            q_left: &q_left,
            y_right: &y_right,
            q_right: &q_right,
        };
        let c = evaluate_axle("a", forces, &distance, fs, None, &st, Some((0.4, 68.0))).unwrap();
        assert_eq!(c.nadal_inputs, (0.4, 68.0));
        assert!((c.nadal - nadal_limit(68f64.to_radians(), 0.4)).abs() < 1e-12);
        let over = SafetySettings {
            friction: Some(0.3),
            ..SafetySettings::default()
        };
        let o = evaluate_axle("a", forces, &distance, fs, None, &over, Some((0.4, 68.0))).unwrap();
        assert_eq!(o.nadal_inputs, (0.3, 68.0));
        assert_eq!(o.contact, Some((0.4, 68.0)));
        assert!((r.prudhomme - (10e3 + 100e3 / 3.0)).abs() < 1e-6);
        assert!((r.yq_max() - 0.6).abs() < 0.01);
    }
}
