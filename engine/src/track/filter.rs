//! Filters on distance: zero-phase Butterworth band-pass by wavelength (EN 13848-1 bands D1,
//! D2, D3 or any band) and the chord (versine) measurement transfer function, applied to a
//! record and inverted inside a band where its gain is large enough.
//!
//! All filters work in the wavenumber domain on a uniformly sampled signal: the line through
//! the end values is removed (every response here annihilates lines), the rest is extended
//! at both ends by odd reflection (continuous value and slope), brought to an FFT size with a
//! smooth bridge, transformed, multiplied by the response and transformed back. Real, even
//! responses (the band-pass) are exactly zero-phase; the chord response is Hermitian, so the
//! output is real. Two real channels share one complex FFT.
//!
//! End effects: within about twice the longest wavelength of each end, the output depends on
//! the unknown track beyond the record (as for any filter run over a finite record); the
//! tests bound the difference to 2 % of σ beyond that margin.
//!
//! The band-pass is the zero-phase (forward–backward) response of an analog Butterworth
//! high-pass and low-pass of order [`BandPass::order`] per pass, in wavenumber
//! (4th order per pass by default: the order is this module's choice, EN 13848-1's was not
//! available), with the cut-offs placed so that the combined gain is −3 dB at the band edges
//! (EN 13848-1, `docs/sources.md` \[EN 13848-1\]). It does not
//! design digital IIR filters, resample or detrend beyond what the band-pass removes.

use std::f64::consts::{PI, SQRT_2};
use std::fmt;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// A band of wavelengths `min < λ ≤ max` \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavelengthBand {
    pub min: f64,
    pub max: f64,
}

impl WavelengthBand {
    pub fn new(min: f64, max: f64) -> Result<Self, String> {
        if !(min > 0.0 && max > min && max.is_finite()) {
            return Err(format!(
                "a wavelength band needs 0 < min < max, got {min}:{max}"
            ));
        }
        Ok(Self { min, max })
    }
    /// Spatial-frequency range `(1/max, 1/min)` \[1/m\].
    pub fn frequencies(self) -> (f64, f64) {
        (1.0 / self.max, 1.0 / self.min)
    }
    pub fn contains_frequency(self, n: f64) -> bool {
        let (lo, hi) = self.frequencies();
        n >= lo && n <= hi
    }
}

impl fmt::Display for WavelengthBand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}–{} m", self.min, self.max)
    }
}

/// A band as given by a user: an EN 13848-1 band or explicit limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BandSpec {
    /// 3 m < λ ≤ 25 m.
    D1,
    /// 25 m < λ ≤ 70 m.
    D2,
    /// 70 m < λ ≤ 150 m (longitudinal level) or 200 m (alignment).
    D3,
    Custom(WavelengthBand),
}

impl BandSpec {
    /// Parse `D1`, `D2`, `D3` or `min:max` (m).
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_uppercase().as_str() {
            "D1" => return Ok(BandSpec::D1),
            "D2" => return Ok(BandSpec::D2),
            "D3" => return Ok(BandSpec::D3),
            _ => {}
        }
        let (a, b) = s
            .split_once(':')
            .ok_or_else(|| format!("band '{s}': expected D1, D2, D3 or min:max in metres"))?;
        let parse = |t: &str| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("band '{s}': '{t}' is not a number"))
        };
        WavelengthBand::new(parse(a)?, parse(b)?)
            .map(BandSpec::Custom)
            .map_err(|e| format!("band '{s}': {e}"))
    }

    /// The limits for a vertical or a lateral channel (D3 differs; EN 13848-1, `docs/sources.md` \[EN 13848-1\]).
    pub fn limits(self, lateral: bool) -> WavelengthBand {
        match self {
            BandSpec::D1 => WavelengthBand {
                min: 3.0,
                max: 25.0,
            },
            BandSpec::D2 => WavelengthBand {
                min: 25.0,
                max: 70.0,
            },
            BandSpec::D3 => WavelengthBand {
                min: 70.0,
                max: if lateral { 200.0 } else { 150.0 },
            },
            BandSpec::Custom(b) => b,
        }
    }
}

impl fmt::Display for BandSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BandSpec::D1 => f.write_str("D1"),
            BandSpec::D2 => f.write_str("D2"),
            BandSpec::D3 => f.write_str("D3"),
            BandSpec::Custom(b) => write!(f, "{}:{}", b.min, b.max),
        }
    }
}

/// Zero-phase Butterworth band-pass in wavenumber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandPass {
    pub band: WavelengthBand,
    /// Butterworth order of each of the two passes (forward, backward).
    pub order: u32,
    /// High-pass and low-pass cut-off frequencies \[1/m\] of one pass.
    n_high: f64,
    n_low: f64,
}

impl BandPass {
    /// The default: 4th order per pass (this module's choice; see the module header).
    pub fn new(band: WavelengthBand) -> Self {
        Self::with_order(band, 4)
    }

    pub fn with_order(band: WavelengthBand, order: u32) -> Self {
        // Forward–backward gain of one Butterworth pass is 1/(1 + (n/nc)^{2N}); placing
        // (n_edge/nc)^{2N} = √2 − 1 gives 1/√2 (−3 dB) at the edge.
        let r = (SQRT_2 - 1.0).powf(1.0 / (2.0 * f64::from(order)));
        let (n_lo_edge, n_hi_edge) = band.frequencies();
        Self {
            band,
            order,
            n_high: n_lo_edge * r,
            n_low: n_hi_edge / r,
        }
    }

    /// Combined (zero-phase) amplitude gain at spatial frequency `n` \[1/m\].
    pub fn gain(&self, n: f64) -> f64 {
        let n = n.abs();
        if n == 0.0 {
            return 0.0;
        }
        let p = 2 * self.order as i32;
        let hp = 1.0 / (1.0 + (self.n_high / n).powi(p));
        let lp = 1.0 / (1.0 + (n / self.n_low).powi(p));
        hp * lp
    }

    /// Filter a signal sampled every `dx` \[m\].
    pub fn apply(&self, x: &[f64], dx: f64) -> Vec<f64> {
        let pad = (3.0 * self.band.max / dx).ceil() as usize;
        apply_response(&[x], dx, pad, |n| Complex64::new(self.gain(n), 0.0))
            .pop()
            .unwrap_or_default()
    }

    /// Filter several signals on the same grid (pairs share one FFT).
    pub fn apply_many(&self, xs: &[&[f64]], dx: f64) -> Vec<Vec<f64>> {
        let pad = (3.0 * self.band.max / dx).ceil() as usize;
        apply_response(xs, dx, pad, |n| Complex64::new(self.gain(n), 0.0))
    }
}

/// A chord (versine) measuring system: rear arm `a` and front arm `b` \[m\] about the
/// measuring point. The 5 m–5 m chord of Touati et al. 2018 (§3.1) is `a = b = 5`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chord {
    pub rear: f64,
    pub front: f64,
}

impl Chord {
    pub fn new(rear: f64, front: f64) -> Result<Self, String> {
        if !(rear > 0.0 && front > 0.0 && rear.is_finite() && front.is_finite()) {
            return Err(format!("chord arms must be positive, got {rear}:{front}"));
        }
        Ok(Self { rear, front })
    }

    /// Parse `a:b` (m).
    pub fn parse(s: &str) -> Result<Self, String> {
        let (a, b) = s
            .split_once(':')
            .ok_or_else(|| format!("chord '{s}': expected rear:front arms in metres, e.g. 5:5"))?;
        let p = |t: &str| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("chord '{s}': '{t}' is not a number"))
        };
        Self::new(p(a)?, p(b)?)
    }

    /// Transfer function at spatial frequency `n` \[1/m\] (versine derivation,
    /// `docs/sources.md` \[EN 13848-2\]):
    /// `H = 1 − [b·e^{−i2πna} + a·e^{+i2πnb}]/(a+b)`, for the offset
    /// `m(x) = z(x) − [b·z(x−a) + a·z(x+b)]/(a+b)`. Hermitian in n.
    pub fn response(&self, n: f64) -> Complex64 {
        let (a, b) = (self.rear, self.front);
        let rear = Complex64::from_polar(b, -2.0 * PI * n * a);
        let front = Complex64::from_polar(a, 2.0 * PI * n * b);
        Complex64::new(1.0, 0.0) - (rear + front) / (a + b)
    }

    /// The transfer function against wavelength λ \[m\].
    pub fn response_at_wavelength(&self, lambda: f64) -> Complex64 {
        self.response(1.0 / lambda)
    }

    /// What a chord measuring car records over the profile `x` (sampled every `dx`).
    pub fn apply(&self, x: &[f64], dx: f64) -> Vec<f64> {
        self.apply_many(&[x], dx).pop().unwrap_or_default()
    }

    pub fn apply_many(&self, xs: &[&[f64]], dx: f64) -> Vec<Vec<f64>> {
        let pad = (2.0 * (self.rear + self.front) / dx).ceil() as usize;
        apply_response(xs, dx, pad, |n| self.response(n))
    }

    /// Sub-bands of `band` where `|H| < min_gain` (the inverse would amplify noise there).
    pub fn weak_bands(&self, band: WavelengthBand, min_gain: f64) -> Vec<WavelengthBand> {
        let (n0, n1) = band.frequencies();
        let m = 20_000;
        let mut out: Vec<WavelengthBand> = Vec::new();
        let mut start: Option<f64> = None;
        let mut prev = n0;
        for i in 0..=m {
            let n = n0 * (n1 / n0).powf(f64::from(i) / f64::from(m));
            let weak = self.response(n).norm() < min_gain;
            match (weak, start) {
                (true, None) => start = Some(n),
                (false, Some(s)) => {
                    out.push(WavelengthBand {
                        min: 1.0 / prev,
                        max: 1.0 / s,
                    });
                    start = None;
                }
                _ => {}
            }
            prev = n;
        }
        if let Some(s) = start {
            out.push(WavelengthBand {
                min: 1.0 / n1,
                max: 1.0 / s,
            });
        }
        out
    }

    /// Reconstruct the profile from chord measurements inside `band`: `Z = M·G/H` with `G`
    /// the zero-phase band-pass of `band` (regularised on the skirts outside the band). Refused if `|H| < min_gain` anywhere in the band
    /// (the error names the weak wavelengths), since there the inverse amplifies noise
    /// (about 0.3 is a reasonable threshold: the 10 m chord's inverse already amplifies ×3.4
    /// at 40 m and ×10 at 70 m, computed from the transfer function).
    pub fn invert_many(
        &self,
        ms: &[&[f64]],
        dx: f64,
        band: WavelengthBand,
        min_gain: f64,
    ) -> Result<Vec<Vec<f64>>, String> {
        let weak = self.weak_bands(band, min_gain);
        if !weak.is_empty() {
            let list: Vec<String> = weak
                .iter()
                .map(|b| format!("{:.2}–{:.2} m", b.min, b.max))
                .collect();
            return Err(format!(
                "the {}:{} m chord gain is below {min_gain} in {} inside the band {band}; choose a band that avoids them",
                self.rear,
                self.front,
                list.join(", ")
            ));
        }
        // Inside the band |H| ≥ min_gain and the inverse is exact; on the filter skirts
        // outside it, G·H*/max(|H|², min_gain²) bounds the gain by G/min_gain.
        let bp = BandPass::new(band);
        let pad = (3.0 * band.max / dx).ceil() as usize;
        let h2_min = min_gain * min_gain;
        Ok(apply_response(ms, dx, pad, |n| {
            let h = self.response(n);
            bp.gain(n) * h.conj() / h.norm_sqr().max(h2_min)
        }))
    }
}

/// The smallest 2^a·3^b·5^c ≥ n (fast FFT sizes).
pub fn fast_fft_len(n: usize) -> usize {
    let mut best = usize::MAX;
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut p = p35;
            while p < n {
                p *= 2;
            }
            best = best.min(p);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best.max(1)
}

/// Apply a frequency response to real signals on a common uniform grid (see module header).
/// `pad` samples of odd reflection are added at each end (capped at the signal length − 1).
fn apply_response(
    xs: &[&[f64]],
    dx: f64,
    pad: usize,
    response: impl Fn(f64) -> Complex64,
) -> Vec<Vec<f64>> {
    let Some(n) = xs.first().map(|x| x.len()) else {
        return Vec::new();
    };
    if n < 2 {
        return xs.iter().map(|x| x.to_vec()).collect();
    }
    let pad = pad.clamp(1, n - 1);
    let len = fast_fft_len(n + 2 * pad);
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let h: Vec<Complex64> = (0..len)
        .map(|k| {
            let kk = if k <= len / 2 {
                k as f64
            } else {
                k as f64 - len as f64
            };
            response(kk / (len as f64 * dx)) / len as f64
        })
        .collect();
    let mut out = Vec::with_capacity(xs.len());
    let mut buf = vec![Complex64::new(0.0, 0.0); len];
    for pair in xs.chunks(2) {
        extend(pair[0], pad, &mut buf, |c, v| c.re = v);
        if let Some(y) = pair.get(1) {
            extend(y, pad, &mut buf, |c, v| c.im = v);
        } else {
            for c in &mut buf {
                c.im = 0.0;
            }
        }
        fwd.process(&mut buf);
        for (c, hk) in buf.iter_mut().zip(&h) {
            *c *= hk;
        }
        inv.process(&mut buf);
        out.push(buf[pad..pad + n].iter().map(|c| c.re).collect());
        if pair.len() == 2 {
            out.push(buf[pad..pad + n].iter().map(|c| c.im).collect());
        }
    }
    out
}

/// Lay `x` into `buf` starting at `pad`: the straight line through the two end values is
/// removed (every response used here vanishes to second order at n = 0, so it annihilates
/// lines and the line needs no adding back), the residual, zero at both ends, is
/// odd-reflected for `pad` samples on both sides (continuous value and slope, no step in the
/// local mean), and a raised-cosine bridge joins the two extensions over the rest, so that
/// the periodic signal the FFT sees is continuous.
fn extend(x: &[f64], pad: usize, buf: &mut [Complex64], set: impl Fn(&mut Complex64, f64)) {
    let n = x.len();
    let len = buf.len();
    let (first, last) = (x[0], x[n - 1]);
    let slope = (last - first) / (n - 1) as f64;
    let r = |i: usize| x[i] - first - slope * i as f64;
    for i in 0..n {
        set(&mut buf[pad + i], r(i));
    }
    for k in 1..=pad {
        set(&mut buf[pad - k], -r(k));
        set(&mut buf[pad + n - 1 + k], -r(n - 1 - k));
    }
    let right_end = -r(n - 1 - pad);
    let left_end = -r(pad);
    let start = pad + n + pad;
    let gap = len - start;
    for j in 0..gap {
        let t = (j as f64 + 1.0) / (gap as f64 + 1.0);
        let w = 0.5 - 0.5 * (PI * t).cos();
        set(&mut buf[start + j], right_end * (1.0 - w) + left_end * w);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, dx: f64, lambda: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| (2.0 * PI * i as f64 * dx / lambda + phase).sin())
            .collect()
    }

    #[test]
    fn band_pass_is_minus_3_db_at_the_band_edges() {
        for band in [
            BandSpec::D1.limits(false),
            BandSpec::D2.limits(false),
            WavelengthBand {
                min: 3.0,
                max: 70.0,
            },
        ] {
            let f = BandPass::new(band);
            for edge in [band.min, band.max] {
                let db = 20.0 * f.gain(1.0 / edge).log10();
                // The other filter of the pair takes a little off narrow bands (D2: 0.001 dB).
                assert!((db + 3.0103).abs() < 0.01, "{band} at {edge} m: {db} dB");
            }
            // Mid-band gain: D2 spans only a factor 2.8 in wavelength, so its two skirts
            // leave 0.987 in the middle with 4th-order passes; wider bands reach 0.999.
            let mid = 1.0 / (band.min * band.max).sqrt();
            assert!(f.gain(mid) > 0.98, "{band}: {}", f.gain(mid));
        }
    }

    #[test]
    fn band_pass_is_zero_phase_and_passes_in_band_sines() {
        // A 12 m sine through the 3–70 m band: same phase (no lag) and nearly unit gain.
        let dx = 0.25;
        let n = 8000;
        let x = sine(n, dx, 12.0, 0.3);
        let y = BandPass::new(WavelengthBand {
            min: 3.0,
            max: 70.0,
        })
        .apply(&x, dx);
        // Lag by cross-correlation over the interior (beyond 4·λmax = 280 m from the ends:
        // a pure sine is the slowest case for the end effects of the sharp high-pass).
        let inner = 1120..n - 1120;
        let xc = |lag: i64| -> f64 {
            inner
                .clone()
                .map(|i| x[i] * y[(i as i64 + lag) as usize])
                .sum()
        };
        let best = (-20..=20).max_by(|&a, &b| xc(a).total_cmp(&xc(b))).unwrap();
        assert_eq!(best, 0);
        let err = inner.map(|i| (y[i] - x[i]).abs()).fold(0.0, f64::max);
        let g = BandPass::new(WavelengthBand {
            min: 3.0,
            max: 70.0,
        })
        .gain(1.0 / 12.0);
        assert!(err < 1.0 - g + 1e-3, "max deviation {err}");
        // At a band edge the sine comes out at 1/√2 amplitude, still in phase.
        let x70 = sine(n, dx, 70.0, 0.0);
        let y70 = BandPass::new(WavelengthBand {
            min: 3.0,
            max: 70.0,
        })
        .apply(&x70, dx);
        let ratio: f64 = (1000..3000).map(|i| y70[i] * x70[i]).sum::<f64>()
            / (1000..3000).map(|i| x70[i] * x70[i]).sum::<f64>();
        assert!((ratio - 1.0 / SQRT_2).abs() < 0.01, "{ratio}");
    }

    #[test]
    fn band_pass_end_effects_stay_within_two_longest_wavelengths_of_the_ends() {
        // Filter a 1000 m piece of a track and compare with the same stretch of the filtered
        // 3000 m track: beyond 2·λmax from the piece's ends the two agree to 2 % of σ.
        use crate::track::spectra::{GermanLevel, Irregularity, Spectrum};
        use crate::track::synthesis::{SynthesisOptions, synthesize};
        let dx = 0.25;
        let irr = synthesize(
            &Spectrum::German(GermanLevel::High),
            &SynthesisOptions {
                length: 3000.0,
                dx,
                band: Some(WavelengthBand {
                    min: 1.0,
                    max: 200.0,
                }),
                seed: 3,
                start: 0.0,
            },
        )
        .unwrap();
        let x = irr.get(Irregularity::Vertical).unwrap();
        let band = WavelengthBand {
            min: 3.0,
            max: 70.0,
        };
        let bp = BandPass::new(band);
        let full = bp.apply(x, dx);
        let (a, b) = (4000, 8000);
        let piece = bp.apply(&x[a..b], dx);
        let sd = (full.iter().map(|v| v * v).sum::<f64>() / full.len() as f64).sqrt();
        let margin = (2.0 * band.max / dx) as usize;
        let worst = (margin..b - a - margin)
            .map(|j| (piece[j] - full[a + j]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.02 * sd, "{} of sigma", worst / sd);
    }

    #[test]
    fn band_pass_removes_offsets_and_trends_without_end_effects() {
        let dx = 0.25;
        let n = 2000;
        let x: Vec<f64> = (0..n).map(|i| 0.01 + 1e-5 * f64::from(i) * dx).collect();
        let y = BandPass::new(BandSpec::D1.limits(false)).apply(&x, dx);
        let worst = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst < 1e-6, "{worst}");
    }

    #[test]
    fn chord_5m_5m_transfer_function_is_0_at_5m_and_2_at_10m() {
        // The symmetric 5 m + 5 m chord (Touati et al. 2018, §3.1; docs/sources.md [EN 13848-2]).
        let c = Chord::parse("5:5").unwrap();
        assert!(c.response_at_wavelength(5.0).norm() < 1e-12);
        assert!((c.response_at_wavelength(10.0).norm() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn chord_gain_and_phase_match_reference_table() {
        // validation/data/track/chord_transfer.csv: |H| to 0.01, phase to 1 degree.
        let t = crate::textdata::Table::read(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../validation/data/track/chord_transfer.csv"
        )))
        .unwrap();
        for row in &t.rows {
            let c = Chord::new(row[0], row[1]).unwrap();
            let h = c.response_at_wavelength(row[2]);
            assert!(
                (h.norm() - row[3]).abs() <= 0.005 + 1e-3,
                "{row:?}: {}",
                h.norm()
            );
            if row[3] > 0.0 {
                let ph = h.arg().to_degrees();
                assert!((ph - row[4]).abs() <= 0.5 + 0.1, "{row:?}: {ph}");
            }
            if row[0] == row[1] {
                assert!(h.im.abs() < 1e-12, "a symmetric chord has no phase");
            }
        }
        assert_eq!(t.nrows(), 19);
    }

    #[test]
    fn chord_applied_to_a_sine_scales_it_by_the_gain_and_inverts_inside_the_band() {
        let dx = 0.25;
        let n = 8000;
        let c = Chord::new(5.0, 5.0).unwrap();
        // Direct evaluation of m(x) = z(x) − [z(x−5) + z(x+5)]/2 on a 10 m sine: gain 2.
        let x = sine(n, dx, 10.0, 0.1);
        let m = c.apply(&x, dx);
        for i in 100..n - 100 {
            let direct = x[i] - 0.5 * (x[i - 20] + x[i + 20]);
            assert!((m[i] - direct).abs() < 1e-9, "{i}");
        }
        // Invert inside 6–30 m where |H| ≥ 0.5: recover a 12 m sine.
        let z = sine(n, dx, 12.0, 0.7);
        let mz = c.apply(&z, dx);
        let band = WavelengthBand {
            min: 6.0,
            max: 30.0,
        };
        let back = c.invert_many(&[&mz], dx, band, 0.3).unwrap().pop().unwrap();
        let g = BandPass::new(band).gain(1.0 / 12.0);
        let mut worst: f64 = 0.0;
        for i in 1000..n - 1000 {
            worst = worst.max((back[i] - g * z[i]).abs());
        }
        assert!(worst < 1e-3, "{worst}");
        for i in (1000..n - 1000).step_by(97) {
            assert!(
                (back[i] - g * z[i]).abs() < 1e-3,
                "{i}: {} vs {}",
                back[i],
                z[i]
            );
        }
        // The 3–70 m band contains the 5 m blind spot and the weak long waves.
        let e = c
            .invert_many(
                &[&mz],
                dx,
                WavelengthBand {
                    min: 3.0,
                    max: 70.0,
                },
                0.3,
            )
            .unwrap_err();
        assert!(e.contains("below 0.3"), "{e}");
        let weak = c.weak_bands(
            WavelengthBand {
                min: 3.0,
                max: 70.0,
            },
            0.3,
        );
        assert_eq!(weak.len(), 2, "{weak:?}");
        // In order of increasing frequency: the long waves (|H| ≈ 2π²ab/λ² < 0.3 above
        // ≈ 39.5 m), then the blind spot around 5 m (2 sin²(5π/λ) < 0.3: 4.44–5.72 m).
        assert!(
            weak[0].max == 70.0 && (weak[0].min - 39.5).abs() < 0.1,
            "{weak:?}"
        );
        assert!(
            (weak[1].min - 4.44).abs() < 0.01 && (weak[1].max - 5.72).abs() < 0.01,
            "{weak:?}"
        );
    }

    #[test]
    fn band_parsing() {
        assert_eq!(BandSpec::parse("d1").unwrap(), BandSpec::D1);
        assert_eq!(
            BandSpec::parse("3:70").unwrap().limits(true),
            WavelengthBand {
                min: 3.0,
                max: 70.0
            }
        );
        assert_eq!(BandSpec::D3.limits(true).max, 200.0);
        assert_eq!(BandSpec::D3.limits(false).max, 150.0);
        assert!(BandSpec::parse("70:3").is_err());
        assert!(BandSpec::parse("x").is_err());
        assert!(Chord::parse("5").is_err());
        assert!(Chord::parse("0:5").is_err());
    }

    #[test]
    fn fast_sizes() {
        assert_eq!(fast_fft_len(40001), 40500);
        assert_eq!(fast_fft_len(1024), 1024);
        assert_eq!(fast_fft_len(7), 8);
        assert_eq!(fast_fft_len(1), 1);
    }
}
