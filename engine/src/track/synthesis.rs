//! Synthetic track irregularities from one-sided spectra: random-phase harmonics summed by an
//! inverse FFT, one independent stream per channel, reproducible from a seed on every platform.
//!
//! Method (`docs/sources.md` \[Track synthesis\], the inverse-FFT equivalent of the sum of
//! harmonics `z(x) = Σ √(2 S_n(n_k) Δn) cos(2π n_k x + φ_k)`): on an FFT grid of
//! `N ≥ samples` points,
//! `Δn = 1/(N Δx)`, `Z_k = (N/2)·√(2 S_n(n_k) Δn)·e^{iφ_k}` for the bins inside the band and
//! `Z_{N−k} = conj(Z_k)`; `z = ifft(Z)` with the 1/N convention; the first `samples` points are
//! kept. Two channels share one inverse FFT (their spectra are Hermitian, so they come out as
//! the real and imaginary parts).
//!
//! Random numbers: xoshiro256** (Blackman & Vigna 2018, "Scrambled linear pseudorandom number
//! generators", public-domain reference algorithm) seeded through SplitMix64 (Steele, Lea &
//! Flood 2014), written here so that a seed gives the same track everywhere. Per channel a
//! phase is drawn for every bin `1 ≤ k < N/2`, in order, whether or not it lies in the band,
//! so the same seed with another band keeps the common harmonics.
//!
//! Rails (common practice, `docs/sources.md` \[Track synthesis\]): `z_L = z_v + c/2`, `z_R = z_v − c/2`, `y_L = y_a + Δg/2`,
//! `y_R = y_a − Δg/2`. This module does not filter; a band given here limits the harmonics.

use std::f64::consts::PI;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

use super::filter::{WavelengthBand, fast_fft_len};
use super::record::{Channel, TrackRecord};
use super::spectra::{Irregularity, Spectrum};

/// SplitMix64 (Steele, Lea & Flood 2014): used to expand a seed into generator states.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256** 1.0 (Blackman & Vigna 2018).
#[derive(Debug, Clone)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

impl Xoshiro256StarStar {
    /// State from four SplitMix64 outputs of `seed` (the authors' recommended seeding).
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        Self {
            s: [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()],
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthesisOptions {
    /// Length of the track \[m\].
    pub length: f64,
    /// Sampling interval \[m\].
    pub dx: f64,
    /// Wavelengths to synthesise; `None`: the spectrum's validity band, limited to
    /// `[4·dx, length]`.
    pub band: Option<WavelengthBand>,
    pub seed: u64,
    /// Distance of the first sample \[m\].
    pub start: f64,
}

impl SynthesisOptions {
    /// The band actually synthesised, or why the options are unusable.
    pub fn effective_band(&self, spectrum: &Spectrum) -> Result<WavelengthBand, String> {
        if !(self.dx > 0.0 && self.dx.is_finite()) {
            return Err(format!(
                "the sampling interval must be positive, got {}",
                self.dx
            ));
        }
        if !(self.length >= 2.0 * self.dx && self.length.is_finite()) {
            return Err(format!(
                "the length must be at least two sampling intervals, got {} m",
                self.length
            ));
        }
        let band = self.band.unwrap_or_else(|| {
            let v = spectrum.validity();
            WavelengthBand {
                min: v.min.max(4.0 * self.dx),
                max: v.max.min(self.length),
            }
        });
        if band.min < 2.0 * self.dx {
            return Err(format!(
                "the shortest wavelength {} m is below the Nyquist limit 2·dx = {} m",
                band.min,
                2.0 * self.dx
            ));
        }
        if band.max > self.length {
            return Err(format!(
                "the longest wavelength {} m exceeds the track length {} m",
                band.max, self.length
            ));
        }
        if band.min >= band.max {
            return Err(format!("empty band {band}"));
        }
        Ok(band)
    }
}

/// The channel seeds drawn from the user seed, in the order vertical, alignment, cross
/// level, gauge.
fn channel_seeds(seed: u64) -> [u64; 4] {
    let mut sm = SplitMix64::new(seed);
    [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()]
}

/// Generated irregularity channels \[m\] on `start + i·dx`.
#[derive(Debug, Clone, PartialEq)]
pub struct Irregularities {
    pub start: f64,
    pub dx: f64,
    pub band: WavelengthBand,
    /// Indexed like [`Irregularity::ALL`]; `None` where the spectrum has no such channel.
    pub channels: [Option<Vec<f64>>; 4],
}

impl Irregularities {
    pub fn get(&self, ch: Irregularity) -> Option<&[f64]> {
        self.channels[ch.index()].as_deref()
    }

    /// The EN 13848-1 record of these irregularities (rails combined as in the module header).
    pub fn to_record(&self) -> TrackRecord {
        let n = self
            .channels
            .iter()
            .flatten()
            .map(Vec::len)
            .next()
            .unwrap_or(0);
        let zero = vec![0.0; n];
        let get = |ch| self.get(ch);
        let mut rec = TrackRecord::on_grid(self.start, self.dx, n);
        let (zv, c) = (get(Irregularity::Vertical), get(Irregularity::CrossLevel));
        if zv.is_some() || c.is_some() {
            let (zv, cc) = (zv.unwrap_or(&zero), c.unwrap_or(&zero));
            rec.set(
                Channel::LevelLeft,
                zv.iter().zip(cc).map(|(z, c)| z + 0.5 * c).collect(),
            );
            rec.set(
                Channel::LevelRight,
                zv.iter().zip(cc).map(|(z, c)| z - 0.5 * c).collect(),
            );
        }
        let (ya, g) = (get(Irregularity::Alignment), get(Irregularity::Gauge));
        if ya.is_some() || g.is_some() {
            let (ya, gg) = (ya.unwrap_or(&zero), g.unwrap_or(&zero));
            rec.set(
                Channel::AlignmentLeft,
                ya.iter().zip(gg).map(|(y, g)| y + 0.5 * g).collect(),
            );
            rec.set(
                Channel::AlignmentRight,
                ya.iter().zip(gg).map(|(y, g)| y - 0.5 * g).collect(),
            );
        }
        if let Some(g) = g {
            rec.set(Channel::Gauge, g.to_vec());
        }
        if let Some(c) = c {
            rec.set(Channel::CrossLevel, c.to_vec());
        }
        rec
    }
}

/// Generate the irregularity channels the spectrum describes.
pub fn synthesize(spectrum: &Spectrum, opts: &SynthesisOptions) -> Result<Irregularities, String> {
    let band = opts.effective_band(spectrum)?;
    let samples = (opts.length / opts.dx).round() as usize + 1;
    let len = fast_fft_len(samples);
    let dn = 1.0 / (len as f64 * opts.dx);
    let (n_lo, n_hi) = band.frequencies();
    let seeds = channel_seeds(opts.seed);
    let present: Vec<Irregularity> = Irregularity::ALL
        .into_iter()
        .filter(|&c| spectrum.has(c))
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    let inv = planner.plan_fft_inverse(len);
    let mut channels: [Option<Vec<f64>>; 4] = Default::default();
    let mut buf = vec![Complex64::new(0.0, 0.0); len];
    // Two channels per inverse FFT: Z = Z1 + i·Z2 gives z1 + i·z2.
    for pair in present.chunks(2) {
        buf.fill(Complex64::new(0.0, 0.0));
        for (slot, &ch) in pair.iter().enumerate() {
            let rot = if slot == 0 {
                Complex64::new(1.0, 0.0)
            } else {
                Complex64::new(0.0, 1.0)
            };
            let mut rng = Xoshiro256StarStar::seed_from_u64(seeds[ch.index()]);
            for k in 1..len.div_ceil(2) {
                let phi = 2.0 * PI * rng.next_f64();
                let n = k as f64 * dn;
                if n < n_lo || n > n_hi {
                    continue;
                }
                // (N/2)·√(2 S Δn) e^{iφ}, and the conjugate at N − k; the 1/N of the inverse
                // transform is folded in here (rustfft does not normalise).
                let amp = 0.5 * (2.0 * spectrum.psd(ch, n) * dn).sqrt();
                let zk = Complex64::from_polar(amp, phi);
                buf[k] += rot * zk;
                buf[len - k] += rot * zk.conj();
            }
        }
        inv.process(&mut buf);
        for (slot, &ch) in pair.iter().enumerate() {
            channels[ch.index()] = Some(
                buf[..samples]
                    .iter()
                    .map(|c| if slot == 0 { c.re } else { c.im })
                    .collect(),
            );
        }
    }
    Ok(Irregularities {
        start: opts.start,
        dx: opts.dx,
        band,
        channels,
    })
}

/// Generate an EN 13848-1 record (all channels the spectrum allows) from a spectrum.
pub fn generate(spectrum: &Spectrum, opts: &SynthesisOptions) -> Result<TrackRecord, String> {
    Ok(synthesize(spectrum, opts)?.to_record())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::filter::BandPass;
    use crate::track::spectra::GermanLevel;
    use crate::track::stats::{psd, third_octave_levels};

    #[test]
    fn xoshiro256starstar_reference_sequence() {
        // Published test vectors of the reference implementations (splitmix64.c and
        // xoshiro256starstar.c by Vigna; the same values are the `reference` tests of the
        // rand_xoshiro crate): SplitMix64 from state 0, xoshiro256** from state {1, 2, 3, 4}.
        let mut sm = SplitMix64::new(0);
        assert_eq!(sm.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(sm.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        let mut x = Xoshiro256StarStar { s: [1, 2, 3, 4] };
        let got: Vec<u64> = (0..4).map(|_| x.next_u64()).collect();
        assert_eq!(got, vec![11520, 0, 1509978240, 1215971899390074240]);
        let mut y = Xoshiro256StarStar::seed_from_u64(7);
        assert!(
            (0..1000)
                .map(|_| y.next_f64())
                .all(|u| (0.0..1.0).contains(&u))
        );
    }

    fn opts(seed: u64, band: Option<WavelengthBand>) -> SynthesisOptions {
        SynthesisOptions {
            length: 4000.0,
            dx: 0.25,
            band,
            seed,
            start: 0.0,
        }
    }

    #[test]
    fn same_seed_same_track_and_different_seeds_differ() {
        let s = Spectrum::German(GermanLevel::Low);
        let a = generate(&s, &opts(1, None)).unwrap();
        let b = generate(&s, &opts(1, None)).unwrap();
        let c = generate(&s, &opts(2, None)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.get(Channel::LevelLeft), c.get(Channel::LevelLeft));
        assert_eq!(a.len(), 16001);
        assert_eq!(a.distance()[16000], 4000.0);
        // Rails recombine to the generated channels (module header, rails).
        let irr = synthesize(&s, &opts(1, None)).unwrap();
        let (l, r) = (
            a.get(Channel::LevelLeft).unwrap(),
            a.get(Channel::LevelRight).unwrap(),
        );
        let c = irr.get(Irregularity::CrossLevel).unwrap();
        assert!((l[10] - r[10] - c[10]).abs() < 1e-15);
    }

    /// Issue 5 point 7: band SDs match the spectrum's integral within 5 % (mean over seeds),
    /// both for harmonics limited to the band and for a broad-band track filtered to the band
    /// (where the reference is the integral of S·G² with the filter gain G).
    #[test]
    fn band_standard_deviations_match_the_spectrum_integral() {
        let s = Spectrum::German(GermanLevel::High);
        let d1 = WavelengthBand {
            min: 3.0,
            max: 25.0,
        };
        for ch in Irregularity::ALL {
            let target = s.band_variance(ch, d1).sqrt();
            let mean_sd = (1..=4)
                .map(|seed| {
                    let irr = synthesize(&s, &opts(seed, Some(d1))).unwrap();
                    std_dev(irr.get(ch).unwrap())
                })
                .sum::<f64>()
                / 4.0;
            assert!(
                (mean_sd / target - 1.0).abs() < 0.05,
                "{ch:?} {mean_sd} vs {target}"
            );
        }
        // Broad band 1–120 m, then the zero-phase D1 band-pass.
        let bp = BandPass::new(d1);
        let ch = Irregularity::Vertical;
        let broad = WavelengthBand {
            min: 1.0,
            max: 120.0,
        };
        let target = filtered_variance(&s, ch, broad, &bp).sqrt();
        let mean_sd = (1..=4)
            .map(|seed| {
                let irr = synthesize(&s, &opts(seed, Some(broad))).unwrap();
                std_dev(&bp.apply(irr.get(ch).unwrap(), 0.25))
            })
            .sum::<f64>()
            / 4.0;
        assert!(
            (mean_sd / target - 1.0).abs() < 0.05,
            "{mean_sd} vs {target}"
        );
    }

    /// The Welch PSD of generated tracks matches the target within ±1 dB in
    /// every third-octave band across the band of interest (mean over seeds).
    #[test]
    fn welch_psd_of_generated_tracks_matches_target_within_1_db_per_third_octave() {
        let band = WavelengthBand {
            min: 3.0,
            max: 70.0,
        };
        for spectrum in [
            Spectrum::German(GermanLevel::Low),
            Spectrum::Fra(6),
            Spectrum::ChineseTbt3352,
        ] {
            for ch in [Irregularity::Vertical, Irregularity::Alignment] {
                let seeds = 1..=4u64;
                let mut acc: Vec<f64> = Vec::new();
                let mut freqs = Vec::new();
                for seed in seeds.clone() {
                    let irr = synthesize(
                        &spectrum,
                        &SynthesisOptions {
                            length: 4000.0,
                            dx: 0.25,
                            band: Some(WavelengthBand {
                                min: 1.0,
                                max: 200.0,
                            }),
                            seed,
                            start: 0.0,
                        },
                    )
                    .unwrap();
                    let p = psd(irr.get(ch).unwrap(), 0.25, 1024.0);
                    if acc.is_empty() {
                        acc = vec![0.0; p.psd.len()];
                        freqs.clone_from(&p.frequency);
                    }
                    acc.iter_mut().zip(&p.psd).for_each(|(a, v)| *a += v);
                }
                let nseeds = seeds.count() as f64;
                for a in &mut acc {
                    *a /= nseeds;
                }
                let target: Vec<f64> = freqs.iter().map(|&n| spectrum.psd(ch, n)).collect();
                let got = third_octave_levels(&freqs, &acc, band);
                let want = third_octave_levels(&freqs, &target, band);
                assert!(got.len() >= 12, "{}", got.len());
                for ((fc, g), (_, w)) in got.iter().zip(&want) {
                    let db = 10.0 * (g / w).log10();
                    assert!(
                        db.abs() < 1.0,
                        "{} {ch:?} at {fc} 1/m: {db} dB",
                        spectrum.name()
                    );
                }
            }
        }
    }

    #[test]
    fn unusable_options_are_refused() {
        let s = Spectrum::German(GermanLevel::Low);
        let mut o = opts(
            1,
            Some(WavelengthBand {
                min: 0.3,
                max: 70.0,
            }),
        );
        assert!(synthesize(&s, &o).unwrap_err().contains("Nyquist"));
        o.band = Some(WavelengthBand {
            min: 3.0,
            max: 7000.0,
        });
        assert!(
            synthesize(&s, &o)
                .unwrap_err()
                .contains("exceeds the track length")
        );
        o.dx = 0.0;
        assert!(synthesize(&s, &o).is_err());
    }

    fn std_dev(x: &[f64]) -> f64 {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    }

    /// ∫ S G² dn over a band (midpoint rule in ln n, fine grid).
    fn filtered_variance(
        s: &Spectrum,
        ch: Irregularity,
        band: WavelengthBand,
        bp: &BandPass,
    ) -> f64 {
        let (a, b) = band.frequencies();
        let m = 20000;
        let h = (b / a).ln() / f64::from(m);
        (0..m)
            .map(|i| {
                let n = a * (h * (f64::from(i) + 0.5)).exp();
                s.psd(ch, n) * bp.gain(n).powi(2) * n * h
            })
            .sum()
    }
}
