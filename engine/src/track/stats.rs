//! Statistics of track records: standard deviation per section (200 m by default, EN 13848-5
//! style), peak values (mean-to-peak) per band, and the PSD of a record on distance.
//!
//! The PSD is Welch's averaged modified periodogram (Welch 1967, IEEE Trans. Audio
//! Electroacoust. 15(2)) with a periodic Hann window, 50 % overlap and per-segment mean
//! removal, one-sided, normalised so that `Σ S Δn` equals the variance: `S_n` in m²/(1/m)
//! against the spatial frequency `n` in cycles/m. A general Welch PSD on time may live in
//! `analysis::psd`; this one is on distance and serves the track tests and plots.
//! EN 13848-5 limits themselves are not checked here (their values are unverified; see
//! `docs/sources.md` \[EN 13848-5\]).

use std::f64::consts::PI;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

use super::filter::{BandPass, BandSpec, WavelengthBand};
use super::record::{Channel, TrackRecord};

/// A one-sided PSD on distance.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Spatial frequency \[1/m\], from 0 to the Nyquist frequency.
    pub frequency: Vec<f64>,
    /// `S_n` \[unit²/(1/m)\].
    pub psd: Vec<f64>,
    /// Number of averaged segments.
    pub segments: usize,
}

/// Welch PSD of `x` sampled every `dx` \[m\] with segments of about `segment_length` \[m\]
/// (shortened to the record if longer).
pub fn psd(x: &[f64], dx: f64, segment_length: f64) -> Psd {
    let n = x.len();
    let m = ((segment_length / dx).round() as usize).clamp(2, n.max(2));
    let hop = (m / 2).max(1);
    // Periodic Hann window.
    let w: Vec<f64> = (0..m)
        .map(|j| 0.5 - 0.5 * (2.0 * PI * j as f64 / m as f64).cos())
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(m);
    let nf = m / 2 + 1;
    let mut acc = vec![0.0; nf];
    let mut buf = vec![Complex64::new(0.0, 0.0); m];
    let mut segments = 0;
    let mut start = 0;
    while start + m <= n {
        let seg = &x[start..start + m];
        let mean = seg.iter().sum::<f64>() / m as f64;
        for ((b, &v), &wj) in buf.iter_mut().zip(seg).zip(&w) {
            *b = Complex64::new((v - mean) * wj, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
        segments += 1;
        start += hop;
    }
    // One-sided density: 2|X|²·dx/Σw² (DC and Nyquist not doubled).
    let scale = dx / (w2 * segments.max(1) as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (m.is_multiple_of(2) && k == m / 2) {
                1.0
            } else {
                2.0
            };
            a * scale * one_sided
        })
        .collect();
    Psd {
        frequency: (0..nf).map(|k| k as f64 / (m as f64 * dx)).collect(),
        psd,
        segments,
    }
}

/// Mean PSD in the base-10 third-octave bands (centres `10^(k/10)` 1/m, edges
/// `×10^(±1/20)`, IEC 61260 base-10 series) that lie wholly inside `band`; bands holding no
/// frequency line are skipped. Returns `(centre frequency, mean PSD)`.
pub fn third_octave_levels(freq: &[f64], psd: &[f64], band: WavelengthBand) -> Vec<(f64, f64)> {
    let (lo, hi) = band.frequencies();
    let k0 = (10.0 * lo.log10() + 0.5).ceil() as i32;
    let k1 = (10.0 * hi.log10() - 0.5).floor() as i32;
    let mut out = Vec::new();
    for k in k0..=k1 {
        let fc = 10f64.powf(f64::from(k) / 10.0);
        let (a, b) = (fc * 10f64.powf(-0.05), fc * 10f64.powf(0.05));
        if a < lo || b > hi {
            continue;
        }
        let (sum, count) = freq
            .iter()
            .zip(psd)
            .filter(|&(&f, _)| f >= a && f < b)
            .fold((0.0, 0usize), |(s, c), (_, &p)| (s + p, c + 1));
        if count > 0 {
            out.push((fc, sum / count as f64));
        }
    }
    out
}

/// Statistics of one section of a channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionStat {
    /// Start and end distance \[m\] (the last section may be shorter).
    pub start: f64,
    pub end: f64,
    /// Standard deviation about the section mean.
    pub std: f64,
    /// The value of largest magnitude (mean-to-peak, signed) and where it occurs.
    pub peak: f64,
    pub peak_at: f64,
}

/// Standard deviation and peak per consecutive section of `length` \[m\], starting at the
/// first sample. The last section is kept if it holds at least half a section.
pub fn sections(distance: &[f64], x: &[f64], length: f64) -> Vec<SectionStat> {
    let mut out = Vec::new();
    let (Some(&s0), Some(&s_end)) = (distance.first(), distance.last()) else {
        return out;
    };
    let mut i = 0;
    let mut k = 0.0;
    while i < x.len() {
        let a = s0 + k * length;
        let b = a + length;
        let j = i + distance[i..].partition_point(|&s| s < b);
        let end = b.min(s_end);
        if end - a >= 0.5 * length || out.is_empty() {
            out.push(section_stat(&distance[i..j], &x[i..j], a, end));
        }
        i = j;
        k += 1.0;
    }
    out
}

fn section_stat(d: &[f64], x: &[f64], start: f64, end: f64) -> SectionStat {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let (ip, &peak) = x
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap_or((0, &0.0));
    SectionStat {
        start,
        end,
        std,
        peak,
        peak_at: d.get(ip).copied().unwrap_or(start),
    }
}

/// Statistics of one channel of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelStats {
    pub channel: Channel,
    /// The band the channel was filtered to, if any.
    pub band: Option<WavelengthBand>,
    /// Over the whole record.
    pub overall: SectionStat,
    pub sections: Vec<SectionStat>,
}

/// Section statistics of every channel of a record, band-filtered first if `band` is given
/// (D3 resolves per channel, EN 13848-1 bands: `docs/sources.md` \[EN 13848-1\]).
pub fn record_stats(
    rec: &TrackRecord,
    band: Option<BandSpec>,
    section_length: f64,
) -> Vec<ChannelStats> {
    let d = rec.distance();
    let (s0, s1) = (d[0], d[d.len() - 1]);
    rec.channels()
        .map(|(ch, x)| {
            let limits = band.map(|b| b.limits(ch.is_lateral()));
            let filtered;
            let values = match limits {
                Some(l) => {
                    filtered = BandPass::new(l).apply(x, rec.dx());
                    &filtered[..]
                }
                None => x,
            };
            ChannelStats {
                channel: ch,
                band: limits,
                overall: section_stat(d, values, s0, s1),
                sections: sections(d, values, section_length),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welch_psd_of_a_sine_integrates_to_its_variance_at_its_frequency() {
        // A sine of amplitude 2 mm at 20/256 1/m (a bin of 256 m segments) has variance
        // 2 mm²; the Hann window spreads it over three bins but the integral is kept.
        let dx = 0.25;
        let x: Vec<f64> = (0..8000)
            .map(|i| 2e-3 * (2.0 * PI * f64::from(i) * dx / 12.8).sin())
            .collect();
        let p = psd(&x, dx, 256.0);
        let dn = p.frequency[1];
        let var: f64 = p.psd.iter().sum::<f64>() * dn;
        assert!((var / 2e-6 - 1.0).abs() < 0.01, "{var}");
        let kmax = (0..p.psd.len())
            .max_by(|&a, &b| p.psd[a].total_cmp(&p.psd[b]))
            .unwrap();
        assert!((p.frequency[kmax] - 0.078125).abs() < 1e-12);
        assert_eq!(p.segments, 14);
    }

    #[test]
    fn welch_psd_of_white_noise_is_flat_at_twice_variance_times_dx() {
        // White noise of variance σ² sampled every dx has one-sided S_n = 2σ²dx.
        let mut rng = crate::track::synthesis::Xoshiro256StarStar::seed_from_u64(3);
        let dx = 0.5;
        let x: Vec<f64> = (0..200_000).map(|_| rng.next_f64() - 0.5).collect();
        let p = psd(&x, dx, 64.0);
        let expected = 2.0 * (1.0 / 12.0) * dx;
        let mid = &p.psd[5..p.psd.len() - 5];
        let mean = mid.iter().sum::<f64>() / mid.len() as f64;
        assert!((mean / expected - 1.0).abs() < 0.01, "{mean} vs {expected}");
    }

    #[test]
    fn sections_of_200_m() {
        let d: Vec<f64> = (0..=2000).map(|i| f64::from(i) * 0.25).collect();
        // ±1 square wave in the first section, a single 5 spike at 300 m in the second.
        let x: Vec<f64> = d
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                if s < 200.0 {
                    if i % 2 == 0 { 1.0 } else { -1.0 }
                } else if s == 300.0 {
                    -5.0
                } else {
                    0.0
                }
            })
            .collect();
        let st = sections(&d, &x, 200.0);
        // 0–200, 200–400, and 400–500 (half a section, kept).
        assert_eq!(st.len(), 3);
        assert!((st[0].std - 1.0).abs() < 1e-12);
        assert_eq!((st[1].peak, st[1].peak_at), (-5.0, 300.0));
        assert_eq!((st[2].start, st[2].end), (400.0, 500.0));
    }

    #[test]
    fn third_octaves_inside_the_band() {
        let f: Vec<f64> = (0..1000).map(|k| f64::from(k) * 0.001).collect();
        let p = vec![1.0; 1000];
        let t = third_octave_levels(
            &f,
            &p,
            WavelengthBand {
                min: 3.0,
                max: 70.0,
            },
        );
        // Centres 0.02 … 0.25 1/m: 12 bands wholly inside 1/70 … 1/3.
        assert_eq!(t.len(), 12, "{t:?}");
        assert!((t[0].0 - 10f64.powf(-1.7)).abs() < 1e-12);
        assert!(t.iter().all(|&(_, v)| v == 1.0));
    }
}
