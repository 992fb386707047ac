//! Track geometry: synthetic irregularities against their spectra, the spectra against the
//! band SDs computed from their cited coefficients, and the chord measurement transfer
//! function.
//!
//! - `track.spectra.reference_sd`: the band standard deviations σ = √∫S dn of every built-in
//!   spectrum against the band SDs computed from the cited spectra's coefficients
//!   (`validation/data/track/spectrum_band_sd.csv`; docs/sources.md \[ORE B176\],
//!   \[Hamid & Yang 1981\], \[TB/T 3352-2014\]), within the tables' rounding.
//! - `track.spectra.band_sd`: tracks generated from the German high-level spectrum (4000 m,
//!   0.25 m, seeds 1–4): the mean band SD matches √∫S within 5 %, for harmonics
//!   limited to D1 (3–25 m) and for a 1–120 m track band-passed to D1 (reference ∫S·G²).
//! - `track.spectra.welch_third_octave`: the Welch PSD of generated tracks (mean of seeds 1–4)
//!   within ±1 dB of the target in every third-octave band of 3–70 m.
//! - `track.chord.5m_5m`: the chord transfer function H = 1 − [b e^{−i2πa/λ} + a e^{i2πb/λ}]/(a+b)
//!   (versine derivation, docs/sources.md \[EN 13848-2\]): zero at 5 m and 2.5 m, gain 2 at 10 m
//!   for the symmetric 5 m + 5 m chord of Touati et al. 2018 §3.1, and the computed gain/phase table
//!   (`validation/data/track/chord_transfer.csv`).

use engine::diag::Error;
use engine::track::spectra::GermanLevel;
use engine::track::stats::{psd, third_octave_levels};
use engine::track::{BandPass, Chord, Irregularity, Spectrum, SynthesisOptions, WavelengthBand};

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::TextTable;

const D1: WavelengthBand = WavelengthBand {
    min: 3.0,
    max: 25.0,
};
const SEEDS: [u64; 4] = [1, 2, 3, 4];

fn numerical(msg: String) -> Error {
    Error::Numerical(msg)
}

fn opts(seed: u64, band: WavelengthBand) -> SynthesisOptions {
    SynthesisOptions {
        length: 4000.0,
        dx: 0.25,
        band: Some(band),
        seed,
        start: 0.0,
    }
}

/// Population standard deviation.
fn std_dev(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

fn channel(
    irr: &engine::track::synthesis::Irregularities,
    ch: Irregularity,
) -> Result<&[f64], Error> {
    irr.get(ch)
        .ok_or_else(|| numerical(format!("no {} channel generated", ch.name())))
}

fn reference_sd() -> Result<Outcome, Error> {
    let t = TextTable::read("track/spectrum_band_sd.csv")?;
    let (c_s, c_ch, c_lo, c_hi, c_sd, c_r) = (
        t.column("spectrum")?,
        t.column("channel")?,
        t.column("lambda_min_m")?,
        t.column("lambda_max_m")?,
        t.column("sd_mm")?,
        t.column("rounding_mm")?,
    );
    let mut checks = Vec::new();
    for row in 0..t.rows.len() {
        let name = t.text(row, c_s);
        let s = Spectrum::named(name).ok_or_else(|| {
            numerical(format!("unknown spectrum '{name}' in {}", t.path.display()))
        })?;
        let ch_name = t.text(row, c_ch);
        let ch = Irregularity::ALL
            .into_iter()
            .find(|c| c.name() == ch_name)
            .ok_or_else(|| numerical(format!("unknown channel '{ch_name}'")))?;
        let band =
            WavelengthBand::new(t.number(row, c_lo)?, t.number(row, c_hi)?).map_err(numerical)?;
        let rounding = t.number(row, c_r)?;
        checks.push(Check::new(
            format!("σ {name} {ch_name} {band}"),
            // m inside, mm as the table
            1e3 * s.band_variance(ch, band).sqrt(),
            t.number(row, c_sd)?,
            Tolerance::Absolute(0.5 * rounding),
            "mm",
        ));
    }
    Ok(Outcome::from(checks).with_note(
        "the tables are integrals of the cited coefficients computed for this project: a \
         transcription and unit check, not an independent measurement",
    ))
}

/// ∫ S G² dn over `band` (midpoint rule in ln n).
fn filtered_variance(s: &Spectrum, ch: Irregularity, band: WavelengthBand, bp: &BandPass) -> f64 {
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

fn band_sd() -> Result<Outcome, Error> {
    let s = Spectrum::German(GermanLevel::High);
    let mut checks = Vec::new();
    // harmonics limited to D1
    let tracks = SEEDS
        .iter()
        .map(|&seed| engine::track::synthesize(&s, &opts(seed, D1)).map_err(numerical))
        .collect::<Result<Vec<_>, _>>()?;
    for ch in Irregularity::ALL {
        let mut sum = 0.0;
        for irr in &tracks {
            sum += std_dev(channel(irr, ch)?);
        }
        checks.push(Check::new(
            format!("σ {} in D1, harmonics 3–25 m", ch.name()),
            1e3 * sum / tracks.len() as f64,
            1e3 * s.band_variance(ch, D1).sqrt(),
            Tolerance::Relative(0.05),
            "mm",
        ));
    }
    // a broad band, then the zero-phase D1 band-pass
    let broad = WavelengthBand {
        min: 1.0,
        max: 120.0,
    };
    let bp = BandPass::new(D1);
    let ch = Irregularity::Vertical;
    let mut sum = 0.0;
    for &seed in &SEEDS {
        let irr = engine::track::synthesize(&s, &opts(seed, broad)).map_err(numerical)?;
        sum += std_dev(&bp.apply(channel(&irr, ch)?, 0.25));
    }
    checks.push(
        Check::new(
            "σ vertical, 1–120 m band-passed to D1",
            1e3 * sum / SEEDS.len() as f64,
            1e3 * filtered_variance(&s, ch, broad, &bp).sqrt(),
            Tolerance::Relative(0.05),
            "mm",
        )
        .with_note("reference √∫S·G² dn with the band-pass gain G"),
    );
    Ok(Outcome::from(checks)
        .with_note("German high-level spectrum, 4000 m every 0.25 m, mean over seeds 1–4"))
}

fn welch_third_octave() -> Result<Outcome, Error> {
    let band = WavelengthBand {
        min: 3.0,
        max: 70.0,
    };
    let mut checks = Vec::new();
    for spectrum in [
        Spectrum::German(GermanLevel::Low),
        Spectrum::Fra(6),
        Spectrum::ChineseTbt3352,
    ] {
        for ch in [Irregularity::Vertical, Irregularity::Alignment] {
            let mut acc: Vec<f64> = Vec::new();
            let mut freqs = Vec::new();
            for &seed in &SEEDS {
                let irr = engine::track::synthesize(
                    &spectrum,
                    &opts(
                        seed,
                        WavelengthBand {
                            min: 1.0,
                            max: 200.0,
                        },
                    ),
                )
                .map_err(numerical)?;
                // Welch: Hann, 1024 m segments, 50 % overlap (engine::track::stats)
                let p = psd(channel(&irr, ch)?, 0.25, 1024.0);
                if acc.is_empty() {
                    acc = vec![0.0; p.psd.len()];
                    freqs.clone_from(&p.frequency);
                }
                acc.iter_mut().zip(&p.psd).for_each(|(a, v)| *a += v);
            }
            for a in &mut acc {
                *a /= SEEDS.len() as f64;
            }
            let target: Vec<f64> = freqs.iter().map(|&n| spectrum.psd(ch, n)).collect();
            let got = third_octave_levels(&freqs, &acc, band);
            let want = third_octave_levels(&freqs, &target, band);
            for ((fc, g), (_, w)) in got.iter().zip(&want) {
                checks.push(Check::new(
                    format!(
                        "{} {}: level at {:.1} m",
                        spectrum.name(),
                        ch.name(),
                        1.0 / fc
                    ),
                    10.0 * (g / w).log10(),
                    0.0,
                    Tolerance::Absolute(1.0),
                    "dB",
                ));
            }
        }
    }
    Ok(Outcome::from(checks).with_note(
        "third-octave bands (IEC 61260 base 10) wholly inside 3–70 m; 4000 m tracks, seeds 1–4",
    ))
}

fn chord() -> Result<Outcome, Error> {
    let c = Chord::new(5.0, 5.0).map_err(numerical)?;
    let mut checks = vec![
        Check::new(
            "|H| at λ = 5 m (5 m + 5 m)",
            c.response_at_wavelength(5.0).norm(),
            0.0,
            Tolerance::Absolute(1e-12),
            "-",
        ),
        Check::new(
            "|H| at λ = 2.5 m (5 m + 5 m)",
            c.response_at_wavelength(2.5).norm(),
            0.0,
            Tolerance::Absolute(1e-12),
            "-",
        ),
        Check::new(
            "|H| at λ = 10 m (5 m + 5 m)",
            c.response_at_wavelength(10.0).norm(),
            2.0,
            Tolerance::Absolute(1e-12),
            "-",
        ),
    ];
    let t = TextTable::read("track/chord_transfer.csv")?;
    let (c_a, c_b, c_l, c_g, c_p) = (
        t.column("rear_m")?,
        t.column("front_m")?,
        t.column("lambda_m")?,
        t.column("gain")?,
        t.column("phase_deg")?,
    );
    for row in 0..t.rows.len() {
        let (a, b, lambda) = (
            t.number(row, c_a)?,
            t.number(row, c_b)?,
            t.number(row, c_l)?,
        );
        let h = Chord::new(a, b)
            .map_err(numerical)?
            .response_at_wavelength(lambda);
        let gain = t.number(row, c_g)?;
        checks.push(Check::new(
            format!("|H| {a} m + {b} m at λ = {lambda} m"),
            h.norm(),
            gain,
            // gains rounded to 0.01
            Tolerance::Absolute(0.005),
            "-",
        ));
        // the phase is undefined at a zero of H
        if gain > 0.0 {
            checks.push(Check::new(
                format!("arg H {a} m + {b} m at λ = {lambda} m"),
                h.arg().to_degrees(),
                t.number(row, c_p)?,
                // phases rounded to 1°
                Tolerance::Absolute(0.5),
                "°",
            ));
        }
    }
    Ok(Outcome::from(checks).with_note(
        "the 5 m + 5 m chord is the EM120 measuring system of Touati et al. 2018 (§3.1)",
    ))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "track.spectra.reference_sd",
            "Band σ of the built-in spectra against the reference tables",
            "German low/high (ERRI B176-type), FRA classes 1–6, TB/T 3352-2014: σ computed from \
             the spectra's coefficients, docs/sources.md (validation/data/track/spectrum_band_sd.csv)",
            reference_sd,
        ),
        Case::new(
            "track.spectra.band_sd",
            "Generated tracks: band σ against √∫S within 5 %",
            "analytic: σ² = ∫S dn over the band (one-sided PSD); mean σ of four tracks within 5 % of √∫S",
            band_sd,
        ),
        Case::new(
            "track.spectra.welch_third_octave",
            "Generated tracks: Welch PSD within ±1 dB per third octave, 3–70 m",
            "Welch (1967) PSD against the target spectrum; mean level of four tracks within ±1 dB in every third-octave band",
            welch_third_octave,
        ),
        Case::new(
            "track.chord.5m_5m",
            "Chord measurement transfer function: zeros, gain 2, gain/phase table",
            "versine transfer function, docs/sources.md [EN 13848-2] \
             (validation/data/track/chord_transfer.csv); the chord of Touati et al. 2018 §3.1",
            chord,
        ),
    ]
}
