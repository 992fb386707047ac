//! Ride comfort: Sperling's ride index W_z and the EN 12299 mean comfort N_MV.
//!
//! What it does:
//! - the frequency weightings of ISO 2631-1 Annex A structure (band limiting high- and
//!   low-pass, acceleration–velocity transition, upward step) with the parameter sets used for
//!   EN 12299 (W_b, W_c, W_d, W_p), as analog responses and as digital filters (bilinear
//!   transform, each section pre-warped at its own corner frequency);
//! - Sperling's W_z for lateral and vertical acceleration from a PSD (spectral form), and the
//!   classic amplitude form for a single sinusoid;
//! - EN 12299's standard (simplified) method: N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²) from the
//!   95th percentiles of consecutive 5-s r.m.s. values of the weighted floor accelerations.
//!
//! What it does not do: the complete methods N_VA / N_VD (they need seat accelerations), P_CT
//! and P_DE, ISO 2631-1 W_k evaluation, or verbal ratings (the scales in the sources disagree;
//! see `docs/sources.md` \[EN 12299\]).
//!
//! Sources (`docs/sources.md`; the formula notes they were built from are kept in
//! `validation/data/comfort/`): \[Sperling 1956\] (classic form textbook; spectral form and B(f)
//! secondary, from comfpy `weighting.py` and SimulinkMatlab `sperling.m`), \[EN 12299\] N_MV
//! (secondary, comfpy `en12299.py`, PyRidy `comfort.py`), the filter structure of
//! \[ISO 2631-1\] Annex A with the EN 12299 parameter sets and the \[BS 6841\] W_b variant.
//! The standards themselves were not available.

use std::f64::consts::PI;

use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::psd::{Psd, WelchConfig, welch};
use super::signal::{AnalogBiquad, Sos};
use crate::diag::Error;

/// Which parameter set to use for EN 12299's vertical weighting W_b. Two public transcriptions
/// disagree and the standard was not available (`docs/sources.md` \[EN 12299\], \[BS 6841\]).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum WbVariant {
    /// Q4 = 0.63, Q5 = Q6 = 0.8, as in the EN 12299 codes comfpy `filters.py` and PyRidy
    /// `comfort.py` (S). The default, because those codes implement EN 12299 itself.
    #[default]
    En12299Codes,
    /// Q4 = 0.55, Q5 = 0.9, Q6 = 0.95, as in the BS 6841:1987 code
    /// `bs6841bandlimit.m` (S); the textbook recollection for ISO 2631-4 (T).
    Bs6841,
}

/// Parameters of one frequency weighting in ISO 2631-1 Annex A form (frequencies in Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weighting {
    pub name: &'static str,
    /// High-pass band limit f1 (`None` for W_p, which has no high-pass).
    pub f1: Option<f64>,
    /// Low-pass band limit f2.
    pub f2: f64,
    /// Q of both band-limiting sections.
    pub q1: f64,
    /// a–v transition: f3 (`None` = ∞, numerator 1), f4, Q4.
    pub f3: Option<f64>,
    pub f4: f64,
    pub q4: f64,
    /// Upward step (f5, Q5, f6, Q6, K), only for W_b.
    pub step: Option<(f64, f64, f64, f64, f64)>,
}

impl Weighting {
    /// EN 12299 W_b (vertical), parameter set chosen by `variant` (`docs/sources.md` \[EN 12299\], secondary).
    pub fn wb(variant: WbVariant) -> Self {
        let (q4, q5, q6) = match variant {
            WbVariant::En12299Codes => (0.63, 0.8, 0.8),
            WbVariant::Bs6841 => (0.55, 0.9, 0.95),
        };
        let q1 = match variant {
            WbVariant::En12299Codes => std::f64::consts::FRAC_1_SQRT_2,
            WbVariant::Bs6841 => 0.71,
        };
        Self {
            name: match variant {
                WbVariant::En12299Codes => "Wb (EN 12299 codes: Q4 0.63, Q5 0.8, Q6 0.8)",
                WbVariant::Bs6841 => "Wb (BS 6841 code: Q4 0.55, Q5 0.9, Q6 0.95)",
            },
            f1: Some(0.4),
            f2: 100.0,
            q1,
            f3: Some(16.0),
            f4: 16.0,
            q4,
            step: Some((2.5, q5, 4.0, q6, 0.4)),
        }
    }

    /// W_c (seat back, x) — `docs/sources.md` \[EN 12299\] (secondary).
    pub fn wc() -> Self {
        Self::transition_only("Wc", Some(0.4), 8.0)
    }

    /// W_d (horizontal, x and y) — `docs/sources.md` \[EN 12299\] (secondary).
    pub fn wd() -> Self {
        Self::transition_only("Wd", Some(0.4), 2.0)
    }

    /// W_p (roll velocity, no high-pass) — `docs/sources.md` \[EN 12299\] (secondary).
    pub fn wp() -> Self {
        Self::transition_only("Wp", None, 2.0)
    }

    fn transition_only(name: &'static str, f1: Option<f64>, f34: f64) -> Self {
        Self {
            name,
            f1,
            f2: 100.0,
            q1: std::f64::consts::FRAC_1_SQRT_2,
            f3: Some(f34),
            f4: f34,
            q4: 0.63,
            step: None,
        }
    }

    /// The analog sections H_h, H_l, H_t, (H_s), each with the frequency at which its digital
    /// version is pre-warped.
    fn analog_sections(&self) -> Vec<(AnalogBiquad, f64)> {
        let w = |f: f64| 2.0 * PI * f;
        let mut out = Vec::new();
        // high-pass H_h = s² / (s² + ω1 s / Q1 + ω1²)
        if let Some(f1) = self.f1 {
            let w1 = w(f1);
            out.push((
                AnalogBiquad::new([0.0, 0.0, 1.0], [w1 * w1, w1 / self.q1, 1.0]),
                f1,
            ));
        }
        // low-pass H_l = ω2² / (s² + ω2 s / Q1 + ω2²)
        let w2 = w(self.f2);
        out.push((
            AnalogBiquad::new([w2 * w2, 0.0, 0.0], [w2 * w2, w2 / self.q1, 1.0]),
            self.f2,
        ));
        // a–v transition H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
        let w4 = w(self.f4);
        let b1 = self.f3.map_or(0.0, |f3| 1.0 / w(f3));
        out.push((
            AnalogBiquad::new([1.0, b1, 0.0], [1.0, 1.0 / (self.q4 * w4), 1.0 / (w4 * w4)]),
            self.f4,
        ));
        // upward step H_s = K (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²)
        if let Some((f5, q5, f6, q6, k)) = self.step {
            let (w5, w6) = (w(f5), w(f6));
            out.push((
                AnalogBiquad::new(
                    [k, k / (q5 * w5), k / (w5 * w5)],
                    [1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6)],
                ),
                (f5 * f6).sqrt(),
            ));
        }
        out
    }

    /// The analog (continuous) response W(i 2π f).
    pub fn response(&self, f: f64) -> Complex64 {
        self.analog_sections()
            .iter()
            .fold(Complex64::new(1.0, 0.0), |acc, (s, _)| acc * s.response(f))
    }

    /// The digital filter at sampling rate `fs`: bilinear transform of each section,
    /// pre-warped at its corner frequency when that lies below 0.45 fs (the band-limiting
    /// low-pass at 100 Hz is left un-warped at low sampling rates).
    ///
    /// Accuracy: the bilinear transform maps digital f to analog (fs/π) tan(π f/fs), a relative
    /// shift ≈ (π f/fs)²/3 away from the pre-warp point. Measured |W_digital/W_analog − 1|:
    /// at fs = 200 Hz, W_b ≤ 0.1 % up to 16 Hz and 0.9 % at 20 Hz, W_d 0.8 % at 10 Hz and
    /// 3.3 % at 20 Hz; at fs = 500 Hz, all ≤ 0.5 % up to 20 Hz; at fs = 100 Hz, W_d is 3.2 %
    /// low at 10 Hz. Give comfort channels at ≥ 200 Hz.
    pub fn digital(&self, fs: f64) -> Sos {
        let sections: Vec<(AnalogBiquad, Option<f64>)> = self
            .analog_sections()
            .into_iter()
            .map(|(s, f)| (s, (f < 0.45 * fs).then_some(f)))
            .collect();
        Sos::from_analog(&sections, fs)
    }
}

/// Direction of a Sperling evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Lateral,
    Vertical,
}

/// Sperling's weighting B(f) of the spectral form (`docs/sources.md` \[Sperling 1956\],
/// secondary: comfpy and
/// `sperling.m` agree): B_z for vertical, B_y = 1.25 B_z for lateral.
pub fn sperling_weighting(f: f64, dir: Direction) -> f64 {
    let f2 = f * f;
    let num = 1.911 * f2 + (0.25 * f2).powi(2);
    let den = (1.0 - 0.277 * f2).powi(2) + (1.563 * f - 0.0368 * f2 * f).powi(2);
    let bz = 0.588 * (num / den).sqrt();
    match dir {
        Direction::Vertical => bz,
        Direction::Lateral => 1.25 * bz,
    }
}

/// Sperling's frequency factor F(f) of the classic amplitude form (`docs/sources.md`
/// \[Sperling 1956\], textbook).
pub fn sperling_frequency_factor(f: f64, dir: Direction) -> f64 {
    let (c, brk, hi, top) = match dir {
        Direction::Vertical => (0.325, 5.9, 400.0, 20.0),
        Direction::Lateral => (0.8, 5.4, 650.0, 26.0),
    };
    if f <= brk {
        c * f * f
    } else if f <= top {
        hi / (f * f)
    } else {
        1.0
    }
}

/// Classic Sperling index of a single sinusoid of peak acceleration `a_peak` [m/s²] at `f`
/// [Hz]: W_z = 0.896 (a³ F(f) / f)^{1/10} with a in cm/s² (`docs/sources.md` \[Sperling 1956\]).
pub fn sperling_wz_sinusoid(a_peak: f64, f: f64, dir: Direction) -> f64 {
    // Sperling's formula takes cm/s²: the one unit conversion of this module
    let a_cm = 100.0 * a_peak;
    0.896 * (a_cm.powi(3) * sperling_frequency_factor(f, dir) / f).powf(0.1)
}

/// Frequency band of the spectral Sperling integral [Hz] (`docs/sources.md` \[Sperling 1956\]: "about
/// 0.5–30 Hz").
pub const SPERLING_BAND: (f64, f64) = (0.5, 30.0);

/// Sperling's W_z from the one-sided acceleration PSD `psd` in (m/s²)²/Hz:
/// W_z = [∫ B²(f) · 2 G_a(f) df]^{0.15} over [`SPERLING_BAND`], G_a in (cm/s²)²/Hz.
///
/// The factor 2 (which both public codes apply, `docs/sources.md` \[Sperling 1956\]) is kept on
/// purpose: 2 G_a integrates to the squared *peak* amplitude of a sinusoid, so a sinusoid of
/// peak a gives (B a)^{0.3}, which is the classic amplitude form 0.896 (a³F/f)^{0.1} to within
/// the fit of B(f) to F(f) (measured: within 3.5 % in W_z over 0.8–10 Hz, within 2.4 % over
/// 0.8–5 Hz; −3.5 % vertical / −5.7 % lateral at 0.5 Hz, −5.2 % / −3.4 % at 20 Hz, −13.5 % /
/// −7.6 % at 30 Hz; see the tests). Without it W_z would be 2^{0.15} = 1.11 times lower than
/// Sperling's amplitude definition.
pub fn sperling_wz_from_psd(psd: &Psd, dir: Direction) -> f64 {
    let df = psd.resolution();
    let (lo, hi) = SPERLING_BAND;
    // (m/s²)² → (cm/s²)²
    let integral: f64 = psd
        .frequency
        .iter()
        .zip(&psd.density)
        .filter(|(f, _)| **f >= lo && **f <= hi)
        .map(|(f, g)| sperling_weighting(*f, dir).powi(2) * 2.0 * g * 1.0e4 * df)
        .sum();
    integral.powf(0.15)
}

/// Sperling's W_z of an acceleration signal [m/s²] sampled at `fs`, PSD by Welch.
pub fn sperling_wz(
    a: &[f64],
    fs: f64,
    dir: Direction,
    welch_cfg: &WelchConfig,
) -> Result<f64, Error> {
    Ok(sperling_wz_from_psd(&welch(a, fs, welch_cfg)?, dir))
}

/// Combination of several W_z values (directions or sections): (Σ W_z^{10})^{1/10}
/// (`docs/sources.md` \[Sperling 1956\], textbook).
pub fn sperling_combine(values: &[f64]) -> f64 {
    values.iter().map(|w| w.powi(10)).sum::<f64>().powf(0.1)
}

/// Length of the r.m.s. blocks of EN 12299 [s] (`docs/sources.md` \[EN 12299\], secondary).
pub const EN12299_BLOCK_S: f64 = 5.0;

/// The 5-s r.m.s. values of a weighted signal, over consecutive non-overlapping blocks
/// (a trailing partial block is dropped).
pub fn block_rms(x: &[f64], fs: f64, block_s: f64) -> Vec<f64> {
    let n = ((block_s * fs).round() as usize).max(1);
    x.chunks_exact(n)
        .map(|c| (c.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt())
        .collect()
}

/// The `p`-th percentile (0–100) with linear interpolation between order statistics
/// (position p/100·(n − 1), the "linear" rule of Hyndman & Fan 1996, type 7). `NaN` for an
/// empty input.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let pos = (p / 100.0).clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let i = pos.floor() as usize;
    let t = pos - i as f64;
    if i + 1 < v.len() {
        v[i] * (1.0 - t) + v[i + 1] * t
    } else {
        v[i]
    }
}

/// One axis of an EN 12299 evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisComfort {
    /// The weighting applied.
    pub weighting: &'static str,
    /// Consecutive 5-s r.m.s. values of the weighted acceleration [m/s²].
    pub block_rms: Vec<f64>,
    /// Their 95th percentile [m/s²].
    pub p95: f64,
}

/// EN 12299 mean comfort, standard method, at one floor point.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanComfort {
    pub n_mv: f64,
    /// x, y, z axes; `None` where no channel was given (counted as zero in N_MV).
    pub x: Option<AxisComfort>,
    pub y: Option<AxisComfort>,
    pub z: Option<AxisComfort>,
    /// Evaluated duration [s] (whole 5-s blocks); EN 12299 asks for 5 min.
    pub duration_s: f64,
}

/// EN 12299 N_MV from floor accelerations [m/s²] (x, y with W_d; z with W_b), sampled at
/// `fs`: N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²) (`docs/sources.md` \[EN 12299\]). Weighting is causal
/// (as a measuring instrument would apply it), starting from rest.
pub fn mean_comfort(
    ax: Option<&[f64]>,
    ay: Option<&[f64]>,
    az: Option<&[f64]>,
    fs: f64,
    wb: WbVariant,
) -> Result<MeanComfort, Error> {
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(Error::Numerical(format!(
            "sampling rate must be positive, got {fs}"
        )));
    }
    let block_n = (EN12299_BLOCK_S * fs).round() as usize;
    let eval = |sig: Option<&[f64]>, w: Weighting| -> Result<Option<AxisComfort>, Error> {
        let Some(x) = sig else { return Ok(None) };
        if x.len() < block_n {
            return Err(Error::Numerical(format!(
                "EN 12299 needs at least one {EN12299_BLOCK_S} s block ({block_n} samples), got {}",
                x.len()
            )));
        }
        let y = w.digital(fs).filter(x);
        let b = block_rms(&y, fs, EN12299_BLOCK_S);
        Ok(Some(AxisComfort {
            weighting: w.name,
            p95: percentile(&b, 95.0),
            block_rms: b,
        }))
    };
    let x = eval(ax, Weighting::wd())?;
    let y = eval(ay, Weighting::wd())?;
    let z = eval(az, Weighting::wb(wb))?;
    let sq = |a: &Option<AxisComfort>| a.as_ref().map_or(0.0, |a| a.p95 * a.p95);
    let blocks = [&x, &y, &z]
        .iter()
        .filter_map(|a| a.as_ref().map(|a| a.block_rms.len()))
        .min()
        .unwrap_or(0);
    Ok(MeanComfort {
        n_mv: 6.0 * (sq(&x) + sq(&y) + sq(&z)).sqrt(),
        x,
        y,
        z,
        duration_s: blocks as f64 * EN12299_BLOCK_S,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(a: f64, f0: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
            .collect()
    }

    /// The two W_b parameter sets (`docs/sources.md` \[EN 12299\]) differ by −8 % at 4 Hz, +3 % at
    /// 8 Hz, +8 % at 10 Hz and +13 % at 16 Hz (EN-code set relative to BS-code set, computed
    /// in the note, C). Rounded to the note's whole percent.
    #[test]
    fn wb_variants_differ_as_computed_in_the_reference_note() {
        let en = Weighting::wb(WbVariant::En12299Codes);
        let bs = Weighting::wb(WbVariant::Bs6841);
        for (f, pct) in [(4.0, -8.0), (8.0, 3.0), (10.0, 8.0), (16.0, 13.0)] {
            let d = 100.0 * (en.response(f).norm() / bs.response(f).norm() - 1.0);
            assert!((d - pct).abs() <= 0.5, "f={f}: {d:.2} % vs {pct} %");
        }
    }

    /// Hand-evaluated points of the Annex A formulas: at f = f4 the a–v transition of W_d is
    /// (1 + i) / (i / Q4), |·| = √2 · 0.63 (the band limits cost < 0.1 % there); the
    /// high-pass is −3 dB at f1 for Q1 = 1/√2; W_b's step section tends to K at low and to
    /// K (f6/f5)² at high frequency.
    #[test]
    fn weighting_formulas_at_hand_computed_points() {
        let wd = Weighting::wd().response(2.0).norm();
        assert!((wd - 2f64.sqrt() * 0.63).abs() < 1e-3 * wd, "{wd}");
        let w = Weighting::wd();
        let hh = w.analog_sections()[0].0.response(0.4).norm();
        assert!((hh - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        // W_p has no high-pass: flat (≈ 1) at very low frequency
        assert!((Weighting::wp().response(0.01).norm() - 1.0).abs() < 1e-3);
        // W_b's upward step: K = 0.4 at low frequency, K (ω6/ω5)² = 0.4·2.56 = 1.024 at high
        // frequency (checked on the step section alone)
        let wb = Weighting::wb(WbVariant::En12299Codes);
        let step = wb.analog_sections()[3].0;
        assert!((step.response(0.01).norm() - 0.4).abs() < 1e-4);
        assert!((step.response(1000.0).norm() - 0.4 * (4.0f64 / 2.5).powi(2)).abs() < 1e-3);
    }

    /// The digital weighting filters follow the analog formulas. The bilinear transform
    /// shifts the frequency axis by at most ≈ (π f / fs)²/3 (relative), and |d ln W / d ln f|
    /// ≤ 2 for these second-order cascades, so |W_d/W_a − 1| ≤ 2 (π f/fs)²/3 (+ 1e-4 for
    /// higher-order terms). Also pinned: ≤ 1 % up to 10 Hz at fs = 500 Hz.
    #[test]
    fn digital_weightings_match_the_analog_formulas() {
        for fs in [200.0, 500.0] {
            for w in [
                Weighting::wb(WbVariant::En12299Codes),
                Weighting::wb(WbVariant::Bs6841),
                Weighting::wc(),
                Weighting::wd(),
                Weighting::wp(),
            ] {
                let d = w.digital(fs);
                for f in [0.2, 0.5, 1.0, 2.0, 4.0, 6.3, 10.0, 16.0, 20.0] {
                    if f > fs / 10.0 {
                        continue;
                    }
                    let (a, g) = (w.response(f).norm(), d.response(f).norm());
                    let bound = 2.0 * (PI * f / fs).powi(2) / 3.0 + 1e-4;
                    let err = (g / a - 1.0).abs();
                    assert!(err < bound, "{} fs={fs} f={f}: {g} vs {a}", w.name);
                    if fs == 500.0 && f <= 10.0 {
                        assert!(err < 0.01, "{} fs={fs} f={f}: {g} vs {a}", w.name);
                    }
                }
            }
        }
    }

    /// Spectral Sperling of a sinusoid of peak a equals the closed form (B(f) a)^{0.3}
    /// (a in cm/s²) to the PSD's integration accuracy.
    #[test]
    fn sperling_spectral_form_of_a_sinusoid_matches_the_closed_formula() {
        let fs = 200.0;
        for (dir, a, f0) in [
            (Direction::Vertical, 0.3, 1.1),
            (Direction::Vertical, 0.5, 4.3),
            (Direction::Lateral, 0.2, 4.38),
            (Direction::Lateral, 0.4, 8.0),
        ] {
            let x = sine(a, f0, fs, 120 * 200);
            let wz = sperling_wz(&x, fs, dir, &WelchConfig::default()).unwrap();
            let closed = (sperling_weighting(f0, dir) * 100.0 * a).powf(0.3);
            // B varies by < 1 % across the ±3 bins that hold the Hann lobe: < 0.3 % in W_z
            assert!(
                (wz / closed - 1.0).abs() < 3e-3,
                "{dir:?} {f0} Hz: {wz} vs {closed}"
            );
        }
    }

    /// The spectral weighting B(f) is a smooth fit of the classic piecewise F(f): the two forms
    /// of W_z for a sinusoid agree to within 3.5 % over 0.8–10 Hz (largest near the break
    /// frequencies 5.4 / 5.9 Hz where F(f) has a kink; measured worst 3.2 %, lateral 5.4 Hz).
    /// Outside that band they part more (see [`sperling_wz_from_psd`]).
    #[test]
    fn sperling_spectral_weighting_agrees_with_the_classic_amplitude_form() {
        let mut worst: f64 = 0.0;
        for dir in [Direction::Vertical, Direction::Lateral] {
            for i in 0..=100 {
                let f = 0.8 * (12.5f64).powf(f64::from(i) / 100.0);
                let a = 0.3;
                let classic = sperling_wz_sinusoid(a, f, dir);
                let spectral = (sperling_weighting(f, dir) * 100.0 * a).powf(0.3);
                worst = worst.max((spectral / classic - 1.0).abs());
            }
        }
        assert!(worst < 0.035, "worst relative difference {worst}");
        // the classic form itself at a hand-computed point: 1 m/s² peak at 1 Hz vertical,
        // W_z = 0.896 (100³ · 0.325)^{0.1} = 0.896 · 10^{0.6} · 0.325^{0.1}
        let expect = 0.896 * 10f64.powf(0.6) * 0.325f64.powf(0.1);
        assert!((sperling_wz_sinusoid(1.0, 1.0, Direction::Vertical) - expect).abs() < 1e-12);
        assert!((sperling_combine(&[2.0, 2.0]) - 2.0 * 2f64.powf(0.1)).abs() < 1e-12);
    }

    /// N_MV of steady sinusoids: after the filter transient each 5-s block has r.m.s.
    /// |W(f)| a/√2, so N_MV = 6 √(Σ (|W| a/√2)²).
    #[test]
    fn en12299_nmv_of_sinusoids_matches_the_weighted_rms() {
        let fs = 200.0;
        let n = 300 * 200;
        let (ay, fy) = (0.3, 1.0);
        let (az, fz) = (0.5, 4.0);
        let y = sine(ay, fy, fs, n);
        let z = sine(az, fz, fs, n);
        let r = mean_comfort(None, Some(&y), Some(&z), fs, WbVariant::En12299Codes).unwrap();
        let wy = Weighting::wd().digital(fs).response(fy).norm() * ay / 2f64.sqrt();
        let wz = Weighting::wb(WbVariant::En12299Codes)
            .digital(fs)
            .response(fz)
            .norm()
            * az
            / 2f64.sqrt();
        let expect = 6.0 * (wy * wy + wz * wz).sqrt();
        assert_eq!(r.duration_s, 300.0);
        assert_eq!(r.y.as_ref().unwrap().block_rms.len(), 60);
        // whole periods per 5-s block: each block rms is exact once the transient has decayed
        assert!(
            (r.n_mv / expect - 1.0).abs() < 1e-3,
            "{} vs {expect}",
            r.n_mv
        );
        assert!(r.x.is_none());
        assert!(mean_comfort(None, Some(&y[..100]), None, fs, WbVariant::En12299Codes).is_err());
    }

    #[test]
    fn percentile_interpolates_linearly() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 50.0), 3.0);
        assert_eq!(percentile(&v, 100.0), 5.0);
        assert!((percentile(&v, 95.0) - 4.8).abs() < 1e-12);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
