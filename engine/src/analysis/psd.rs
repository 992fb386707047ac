//! Power spectral density by Welch's method, and spectral peaks.
//!
//! What it does: splits a uniformly sampled signal into overlapping segments, detrends and
//! windows each, averages the squared FFT magnitudes and scales the result to a **one-sided**
//! PSD in (unit)²/Hz such that Σ S(f_k) Δf equals the mean square of the detrended signal
//! (Parseval). Then finds local maxima above a lower frequency limit that are prominent enough
//! (topographic prominence in decades of the PSD, [`prominence`]), refined between bins by a
//! parabola through the logarithm of the three bins around the maximum.
//!
//! What it does not do: filtering (see [`super::signal`]), cross spectra, or confidence bands.
//!
//! Source: P. D. Welch, "The use of fast Fourier transform for the estimation of power
//! spectra", IEEE Trans. Audio Electroacoust. 15 (1967) 70–73; scaling S = 2 |X_k|² / (fs Σw²)
//! for 0 < f_k < fs/2 (DC and Nyquist not doubled), as in Heinzel, Rüdiger & Schilling,
//! "Spectrum and spectral density estimation by the DFT", MPI Hannover (2002), §9, eq. (24).
//! Parabolic peak interpolation on the log spectrum: Gasior & Gonzalez, "Improving FFT
//! frequency measurement resolution by parabolic and Gaussian interpolation", CERN AB-Note
//! 2004-021 (the Gaussian variant).

use std::f64::consts::PI;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::diag::Error;

/// The taper applied to each segment.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// Periodic Hann window w[n] = 0.5 (1 − cos(2π n / N)), the usual choice for Welch.
    #[default]
    Hann,
    /// Periodic Hamming window w[n] = 0.54 − 0.46 cos(2π n / N) (Matlab's `pwelch` default).
    Hamming,
    /// No taper.
    Rectangular,
}

impl Window {
    /// The window samples for a segment of `n` points.
    pub fn samples(self, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let c = (2.0 * PI * i as f64 / n as f64).cos();
                match self {
                    Window::Hann => 0.5 * (1.0 - c),
                    Window::Hamming => 0.54 - 0.46 * c,
                    Window::Rectangular => 1.0,
                }
            })
            .collect()
    }
}

/// What is removed from each segment before windowing.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Detrend {
    /// Nothing removed.
    None,
    /// Remove the segment mean.
    Mean,
    /// Remove the least-squares straight line.
    #[default]
    Linear,
}

/// Welch settings. The defaults: Hann window, 10 s segments (Δf = 0.1 Hz), 50 % overlap,
/// linear detrending of each segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct WelchConfig {
    /// Segment length [s]; shortened to the signal length if the signal is shorter.
    pub segment_s: f64,
    /// Overlap between segments as a fraction of the segment length, in [0, 1).
    pub overlap: f64,
    /// The taper applied to each segment.
    pub window: Window,
    /// What is removed from each segment before windowing.
    pub detrend: Detrend,
}

impl Default for WelchConfig {
    fn default() -> Self {
        Self {
            segment_s: 10.0,
            overlap: 0.5,
            window: Window::Hann,
            detrend: Detrend::Linear,
        }
    }
}

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Frequencies f_k = k fs / nperseg [Hz], k = 0 ..= nperseg/2.
    pub frequency: Vec<f64>,
    /// S(f_k) in (signal unit)²/Hz.
    pub density: Vec<f64>,
    /// Points per segment.
    pub nperseg: usize,
    /// Number of averaged segments.
    pub nsegments: usize,
    /// Sampling rate [Hz].
    pub fs: f64,
}

impl Psd {
    /// Frequency resolution Δf = fs / nperseg [Hz].
    pub fn resolution(&self) -> f64 {
        self.fs / self.nperseg as f64
    }

    /// ∫ S df over [f_lo, f_hi] by the rectangle rule on the bins (each bin covers Δf).
    pub fn band_power(&self, f_lo: f64, f_hi: f64) -> f64 {
        let df = self.resolution();
        self.frequency
            .iter()
            .zip(&self.density)
            .filter(|(f, _)| **f >= f_lo && **f <= f_hi)
            .map(|(_, s)| s * df)
            .sum()
    }

    /// ∫ S df over all frequencies: the mean square of the detrended signal.
    pub fn total_power(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.resolution()
    }
}

/// Welch's PSD of `x` sampled at `fs` [Hz].
pub fn welch(x: &[f64], fs: f64, cfg: &WelchConfig) -> Result<Psd, Error> {
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(Error::Numerical(format!(
            "sampling rate must be positive, got {fs}"
        )));
    }
    if !(0.0..1.0).contains(&cfg.overlap) {
        return Err(Error::Numerical(format!(
            "Welch overlap must be in [0, 1), got {}",
            cfg.overlap
        )));
    }
    if cfg.segment_s.is_nan() || cfg.segment_s <= 0.0 {
        return Err(Error::Numerical(format!(
            "Welch segment length must be positive, got {} s",
            cfg.segment_s
        )));
    }
    if x.len() < 8 {
        return Err(Error::Numerical(format!(
            "a PSD needs at least 8 samples, got {}",
            x.len()
        )));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::Numerical(format!(
            "signal sample {i} is not finite ({})",
            x[i]
        )));
    }
    let nperseg = ((cfg.segment_s * fs).round() as usize).clamp(8, x.len());
    let step = ((nperseg as f64 * (1.0 - cfg.overlap)).round() as usize).max(1);
    let nsegments = (x.len() - nperseg) / step + 1;
    let w = cfg.window.samples(nperseg);
    let w_sq: f64 = w.iter().map(|v| v * v).sum();

    let fft = FftPlanner::<f64>::new().plan_fft_forward(nperseg);
    let mut buf = vec![Complex64::new(0.0, 0.0); nperseg];
    let mut scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let nfreq = nperseg / 2 + 1;
    let mut acc = vec![0.0; nfreq];
    let mut seg = vec![0.0; nperseg];
    for k in 0..nsegments {
        seg.copy_from_slice(&x[k * step..k * step + nperseg]);
        detrend(&mut seg, cfg.detrend);
        for ((b, s), wi) in buf.iter_mut().zip(&seg).zip(&w) {
            *b = Complex64::new(s * wi, 0.0);
        }
        fft.process_with_scratch(&mut buf, &mut scratch);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
    }
    // one-sided density: 2 |X|² / (fs Σw²), DC and (even-length) Nyquist bins not doubled
    let scale = 1.0 / (fs * w_sq * nsegments as f64);
    let density: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let single = k == 0 || (nperseg.is_multiple_of(2) && k == nperseg / 2);
            a * scale * if single { 1.0 } else { 2.0 }
        })
        .collect();
    let frequency = (0..nfreq).map(|k| k as f64 * fs / nperseg as f64).collect();
    Ok(Psd {
        frequency,
        density,
        nperseg,
        nsegments,
        fs,
    })
}

/// Remove the mean or the least-squares line from a segment.
fn detrend(x: &mut [f64], how: Detrend) {
    let n = x.len() as f64;
    match how {
        Detrend::None => {}
        Detrend::Mean => {
            let m = x.iter().sum::<f64>() / n;
            for v in x.iter_mut() {
                *v -= m;
            }
        }
        Detrend::Linear => {
            // regress on t centred at zero so slope and mean decouple
            let tc = 0.5 * (n - 1.0);
            let mean = x.iter().sum::<f64>() / n;
            let (mut stt, mut sty) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let t = i as f64 - tc;
                stt += t * t;
                sty += t * v;
            }
            let slope = if stt > 0.0 { sty / stt } else { 0.0 };
            for (i, v) in x.iter_mut().enumerate() {
                *v -= mean + slope * (i as f64 - tc);
            }
        }
    }
}

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Interpolated peak frequency [Hz].
    pub frequency: f64,
    /// Interpolated PSD value at the peak [(unit)²/Hz].
    pub density: f64,
    /// Index of the bin holding the local maximum.
    pub bin: usize,
    /// Topographic prominence [decades of the PSD]: how far the peak rises above the higher
    /// of the two lowest points that separate it from higher parts of the spectrum
    /// ([`prominence`]).
    pub prominence: f64,
}

/// Default of the least prominence of a reported peak [decades]: 0.3, a factor 2 in PSD.
///
/// Why 0.3: a Welch estimate averaged over K segments scatters from bin to bin by about
/// 1/√K in relative terms (K ≈ 10 for the 10 s segments of a one-minute record: ±0.14
/// decades), so the ripples on a broad hump rise and fall by up to about 0.25 decades;
/// resonances rise well above that (0.5 to 4 decades on the spectra of a coach's wheelsets,
/// bogies and car body). A factor 2 keeps one peak per hump and every resonance.
pub const DEFAULT_PEAK_PROMINENCE: f64 = 0.3;

/// Topographic prominence of the local maximum at bin `k`, in decades of the PSD.
///
/// From the peak, walk left and right until the spectrum rises above the peak (or the
/// spectrum ends, the DC bin left out); the lowest value passed on each side is that side's
/// base. The prominence is log10(peak / higher base): a ripple on a hump sees the hump's
/// top on one side within a fraction of a decade and has a small prominence; the top of the
/// hump sees the valleys either side and has a large one. Zero bins count as 1e-300.
pub fn prominence(psd: &Psd, k: usize) -> f64 {
    let s = &psd.density;
    let lg = |v: f64| v.max(1e-300).log10();
    let top = lg(s[k]);
    let side = |iter: &mut dyn Iterator<Item = usize>| -> f64 {
        let mut base = top;
        for j in iter {
            let v = lg(s[j]);
            if v > top {
                break;
            }
            base = base.min(v);
        }
        base
    };
    let left = side(&mut (1..k).rev());
    let right = side(&mut (k + 1..s.len()));
    top - left.max(right)
}

/// Local maxima of the PSD with f_min < f ≤ f_max, the strongest first, at most `count`,
/// each at least `min_prominence` decades prominent ([`prominence`]; 0 keeps every local
/// maximum, [`DEFAULT_PEAK_PROMINENCE`] is the analysis' default).
///
/// A bin is a local maximum when it exceeds both neighbours; bins at the edges of the
/// [f_min, f_max] window are not peaks (a spectrum falling from f_min has no peak there —
/// this is how the lowest, curve-induced peak of the measurements of Touati et al. 2018 is ignored). The
/// frequency is refined by a parabola through ln S at the three bins (exact for a Gaussian
/// lobe, a close model of the Hann main lobe).
pub fn find_peaks(
    psd: &Psd,
    f_min: f64,
    f_max: f64,
    count: usize,
    min_prominence: f64,
) -> Vec<Peak> {
    let s = &psd.density;
    let f = &psd.frequency;
    let df = psd.resolution();
    let mut peaks: Vec<Peak> = (1..s.len().saturating_sub(1))
        .filter(|&k| f[k] > f_min && f[k] <= f_max)
        // a bin within rounding of the limit (0.49999999999999994 for 0.5) is on it
        .filter(|&k| f[k - 1] >= f_min - 1e-6 * df || f_min <= 0.0)
        .filter(|&k| s[k] > s[k - 1] && s[k] >= s[k + 1] && s[k] > 0.0)
        .map(|k| (k, prominence(psd, k)))
        .filter(|&(_, p)| p >= min_prominence)
        .map(|(k, prominence)| {
            let (a, b, c) = (s[k - 1], s[k], s[k + 1]);
            if a > 0.0 && c > 0.0 {
                let (la, lb, lc) = (a.ln(), b.ln(), c.ln());
                let denom = la - 2.0 * lb + lc;
                let delta = if denom < 0.0 {
                    (0.5 * (la - lc) / denom).clamp(-0.5, 0.5)
                } else {
                    0.0
                };
                Peak {
                    frequency: f[k] + delta * df,
                    density: (lb - 0.25 * (la - lc) * delta).exp(),
                    bin: k,
                    prominence,
                }
            } else {
                Peak {
                    frequency: f[k],
                    density: b,
                    bin: k,
                    prominence,
                }
            }
        })
        .collect();
    peaks.sort_by(|p, q| q.density.total_cmp(&p.density));
    peaks.truncate(count);
    peaks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(a: f64, f0: f64, fs: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a * (2.0 * PI * f0 * i as f64 / fs).sin())
            .collect()
    }

    /// Parseval: a sinusoid of amplitude A has mean square A²/2; the PSD integrates to it,
    /// and the peak sits at its frequency to a small fraction of a bin.
    #[test]
    fn welch_sinusoid_peak_frequency_and_power_parseval() {
        let (fs, a, f0) = (200.0, 0.03, 4.38);
        let x = sine(a, f0, fs, 60 * 200);
        let cfg = WelchConfig::default();
        let psd = welch(&x, fs, &cfg).unwrap();
        assert_eq!(psd.nperseg, 2000);
        assert_eq!(psd.nsegments, 11);
        let power = psd.total_power();
        let expect = a * a / 2.0;
        // a Hann window leaks < 1e-4 of the power outside ± 3 bins; the total is exact to the
        // end effects of whole-segment averaging (a non-integer number of periods per segment)
        assert!((power / expect - 1.0).abs() < 5e-3, "{power} vs {expect}");
        let band = psd.band_power(f0 - 0.5, f0 + 0.5);
        assert!((band / expect - 1.0).abs() < 5e-3, "{band} vs {expect}");
        let peaks = find_peaks(&psd, 1.0, 10.0, 3, 0.0);
        // Gaussian interpolation on a Hann lobe: error well under 0.05 bins (0.005 Hz)
        assert!((peaks[0].frequency - f0).abs() < 0.005, "{:?}", peaks[0]);
    }

    /// White noise of variance σ² sampled at fs has the flat one-sided level 2σ²/fs.
    #[test]
    fn welch_white_noise_level() {
        let (fs, sigma) = (100.0, 0.5);
        let n = 200_000;
        // xorshift64* + Box–Muller: deterministic Gaussian noise without a dependency
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut uniform = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            ((state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut x = Vec::with_capacity(n);
        while x.len() < n {
            let (u1, u2) = (uniform(), uniform());
            let r = (-2.0 * u1.ln()).sqrt();
            x.push(sigma * r * (2.0 * PI * u2).cos());
            x.push(sigma * r * (2.0 * PI * u2).sin());
        }
        let cfg = WelchConfig {
            segment_s: 10.24,
            ..WelchConfig::default()
        };
        let psd = welch(&x, fs, &cfg).unwrap();
        let level = 2.0 * sigma * sigma / fs;
        let inner = &psd.density[5..psd.density.len() - 5];
        let mean = inner.iter().sum::<f64>() / inner.len() as f64;
        // ~390 segments, ~500 bins: the mean over bins is within 1 % (the per-bin scatter
        // is ≈ 1/√(390·0.5) ≈ 7 %, averaged over 500 bins)
        assert!((mean / level - 1.0).abs() < 0.01, "{mean} vs {level}");
        // total power equals the sample variance to within the detrending loss
        let var = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
        assert!((psd.total_power() / var - 1.0).abs() < 0.01);
    }

    #[test]
    fn peaks_ignore_a_spectrum_falling_from_the_lower_limit_and_sort_by_power() {
        let fs = 100.0;
        let n = 100 * 100;
        let x: Vec<f64> = sine(1.0, 0.6, fs, n)
            .iter()
            .zip(sine(0.2, 4.3, fs, n))
            .zip(sine(0.4, 1.2, fs, n))
            .map(|((a, b), c)| a + b + c)
            .collect();
        let psd = welch(&x, fs, &WelchConfig::default()).unwrap();
        let all = find_peaks(&psd, 0.0, 10.0, 10, DEFAULT_PEAK_PROMINENCE);
        assert!((all[0].frequency - 0.6).abs() < 0.01);
        let above = find_peaks(&psd, 1.0, 10.0, 2, DEFAULT_PEAK_PROMINENCE);
        assert_eq!(above.len(), 2);
        assert!((above[0].frequency - 1.2).abs() < 0.01, "{above:?}");
        assert!((above[1].frequency - 4.3).abs() < 0.01, "{above:?}");
    }

    /// A PSD given bin by bin, at 0.1 Hz resolution.
    fn spectrum(f: impl Fn(f64) -> f64) -> Psd {
        let frequency: Vec<f64> = (0..=200).map(|k| 0.1 * f64::from(k)).collect();
        Psd {
            density: frequency.iter().map(|&x| f(x)).collect(),
            frequency,
            nperseg: 2000,
            nsegments: 10,
            fs: 200.0,
        }
    }

    /// One broad hump (a resonance at 8 Hz, 2 Hz wide) with ripples of ±20 % every 0.3 Hz
    /// on it, over a floor: one peak, near the hump's top. Without the prominence criterion
    /// the ripples are several peaks.
    #[test]
    fn a_broad_hump_with_ripples_is_one_peak() {
        let psd = spectrum(|f| {
            let hump = 1e-2 / (1.0 + ((f - 8.0) / 1.0).powi(2));
            hump * (1.0 + 0.2 * (2.0 * PI * f / 0.3).sin()) + 1e-6
        });
        let all = find_peaks(&psd, 0.5, 20.0, 10, 0.0);
        assert!(all.len() >= 3, "{all:?}");
        let peaks = find_peaks(&psd, 0.5, 20.0, 10, DEFAULT_PEAK_PROMINENCE);
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        assert!((peaks[0].frequency - 8.0).abs() < 0.4, "{peaks:?}");
        assert!(peaks[0].prominence > 1.5, "{peaks:?}");
        // every ripple but the top is less prominent than the default
        assert!(
            all.iter()
                .filter(|p| p.bin != peaks[0].bin)
                .all(|p| p.prominence < DEFAULT_PEAK_PROMINENCE),
            "{all:?}"
        );
    }

    /// Two resonances a decade apart in frequency, with a valley between them, are two
    /// peaks, each with its prominence above its own valley; the weaker is still found.
    #[test]
    fn two_separated_peaks_are_two_peaks() {
        let psd = spectrum(|f| {
            1e-2 / (1.0 + ((f - 1.2) / 0.15).powi(2))
                + 2e-4 / (1.0 + ((f - 9.0) / 0.5).powi(2))
                + 1e-6
        });
        let peaks = find_peaks(&psd, 0.5, 20.0, 10, DEFAULT_PEAK_PROMINENCE);
        assert_eq!(peaks.len(), 2, "{peaks:?}");
        assert!((peaks[0].frequency - 1.2).abs() < 0.05, "{peaks:?}");
        assert!((peaks[1].frequency - 9.0).abs() < 0.05, "{peaks:?}");
        // the weaker peak rises about log10(2e-4 / valley) above the valley before it
        let valley = (20..85)
            .map(|k| psd.density[k])
            .fold(f64::INFINITY, f64::min);
        let expect = (psd.density[peaks[1].bin] / valley).log10();
        assert!(
            (peaks[1].prominence - expect).abs() < 1e-9,
            "{peaks:?} {expect}"
        );
        // a criterion above that prominence drops it, and keeps the strong one
        let strict = find_peaks(&psd, 0.5, 20.0, 10, expect + 0.01);
        assert_eq!(strict.len(), 1, "{strict:?}");
    }

    /// The bin next to the lower limit, computed a rounding error below it (k fs / n with a
    /// sampling rate read from a file), still counts as inside: the peak just above the
    /// limit is found.
    #[test]
    fn a_peak_next_to_the_lower_limit_is_found_despite_rounding() {
        let mut psd = spectrum(|f| 1e-2 / (1.0 + ((f - 0.6) / 0.1).powi(2)) + 1e-5);
        psd.frequency[5] = 0.49999999999999994;
        let peaks = find_peaks(&psd, 0.5, 10.0, 3, DEFAULT_PEAK_PROMINENCE);
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        assert_eq!(peaks[0].bin, 6);
        // a bin a tenth of a bin below the limit is outside: no peak at the edge
        psd.frequency[5] = 0.49;
        assert!(find_peaks(&psd, 0.5, 10.0, 3, 0.0).is_empty());
    }

    #[test]
    fn detrend_linear_removes_a_ramp_and_bad_input_is_an_error() {
        let mut x: Vec<f64> = (0..10).map(|i| 3.0 + 0.5 * f64::from(i)).collect();
        detrend(&mut x, Detrend::Linear);
        assert!(x.iter().all(|v| v.abs() < 1e-12));
        assert!(welch(&[1.0; 4], 10.0, &WelchConfig::default()).is_err());
        assert!(welch(&[f64::NAN; 40], 10.0, &WelchConfig::default()).is_err());
        let bad = WelchConfig {
            overlap: 1.0,
            ..WelchConfig::default()
        };
        assert!(welch(&[1.0; 40], 10.0, &bad).is_err());
    }
}
