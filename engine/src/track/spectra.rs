//! One-sided power spectral densities of track irregularities: German low/high
//! ("ERRI B176-type"), FRA (US) classes 1–6, Chinese TB/T 3352-2014 and user tables.
//!
//! Every spectrum is evaluated as `S_n(n)` in m²/(1/m) against the spatial frequency
//! `n = 1/λ` \[cycles/m\], one-sided: `σ² = ∫₀^∞ S_n dn`. Spectra published in rad/m are
//! converted with `S_n(n) = 2π S_Ω(2πn)` (one-sided in both variables). Four
//! channels: mean vertical level, mean alignment, cross level as a height over the nominal
//! contact base (1500 mm) and gauge deviation.
//!
//! Sources: `docs/sources.md` \[ORE B176\] (German), \[Hamid & Yang 1981\] (FRA) and
//! \[TB/T 3352-2014\]: the coefficients are secondary transcriptions and some (FRA alignment,
//! FRA gauge) textbook values. This module only evaluates and integrates spectra; it does not generate tracks.

use std::f64::consts::PI;
use std::path::Path;

use crate::diag::{Error, Location};
use crate::interp::{Interp1, Method};
use crate::textdata::Table;

use super::filter::WavelengthBand;

/// The irregularity channels described by a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Irregularity {
    /// Mean vertical level of the two rails `(z_L + z_R)/2`.
    Vertical,
    /// Mean alignment of the two rails `(y_L + y_R)/2`.
    Alignment,
    /// Cross level `z_L − z_R` as a height over the nominal contact base.
    CrossLevel,
    /// Gauge deviation `y_L − y_R` (positive wide).
    Gauge,
}

impl Irregularity {
    pub const ALL: [Irregularity; 4] = [
        Irregularity::Vertical,
        Irregularity::Alignment,
        Irregularity::CrossLevel,
        Irregularity::Gauge,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Irregularity::Vertical => "vertical",
            Irregularity::Alignment => "alignment",
            Irregularity::CrossLevel => "cross_level",
            Irregularity::Gauge => "gauge",
        }
    }

    pub fn is_lateral(self) -> bool {
        matches!(self, Irregularity::Alignment | Irregularity::Gauge)
    }

    pub(crate) fn index(self) -> usize {
        match self {
            Irregularity::Vertical => 0,
            Irregularity::Alignment => 1,
            Irregularity::CrossLevel => 2,
            Irregularity::Gauge => 3,
        }
    }
}

/// German spectra quality level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GermanLevel {
    Low,
    High,
}

/// A track irregularity spectrum.
#[derive(Debug, Clone)]
pub enum Spectrum {
    /// German low/high interference spectra (ERRI B176-type), rad/m form.
    German(GermanLevel),
    /// FRA (US) track class 1–6 (Hamid & Yang 1981; Garg & Dukkipati 1984), rad/m form.
    Fra(u8),
    /// Chinese TB/T 3352-2014 spectrum for ballastless high-speed track.
    ChineseTbt3352,
    /// A user-given table.
    Table(Box<TableSpectrum>),
}

/// Names accepted by [`Spectrum::named`].
pub const SPECTRUM_NAMES: &str =
    "german-low, german-high, fra-1 … fra-6, tbt3352 (Chinese TB/T 3352-2014)";

// German spectra, ORE B176 (docs/sources.md); secondary, from VTCM_simulation
// `power_spectrum/German.py`; A in m²·rad/m.
const GERMAN_OMEGA_C: f64 = 0.8246; // rad/m
const GERMAN_OMEGA_R: f64 = 0.0206; // rad/m
const GERMAN_OMEGA_S: f64 = 0.4380; // rad/m
/// Half the contact-point base the German cross-level (angle) spectrum refers to \[m\].
const GERMAN_B: f64 = 0.75;

// FRA spectra, Hamid & Yang 1981 (docs/sources.md): k = 0.25, A in cm²·rad/m, S in cm²/(rad/m).
const FRA_K: f64 = 0.25;
const FRA_OMEGA_C: f64 = 0.8245; // rad/m
const CM2: f64 = 1e-4; // cm² → m²
/// (A_v, A_a, Ω_s) per class 1..=6 (A_v: S; A_a, Ω_s: T).
const FRA_CLASSES: [(f64, f64, f64); 6] = [
    (1.2107, 3.3634, 0.6046),
    (1.0181, 1.2107, 0.9308),
    (0.6816, 0.4128, 0.8520),
    (0.5376, 0.3027, 1.1312),
    (0.2095, 0.0762, 0.8209),
    (0.0339, 0.0339, 0.4380),
];

/// TB/T 3352-2014 piecewise power laws S(n) = A/n^k \[mm²/(1/m)\]
/// (`docs/sources.md` \[TB/T 3352-2014\]; secondary, VTCM_simulation `power_spectrum/china.py`): (breakpoints n \[1/m\], A, k) per channel in
/// the order vertical, alignment, cross level, gauge.
const TBT3352: [(&[f64], &[f64], &[f64]); 4] = [
    (
        &[0.0187, 0.0474, 0.1533],
        &[1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4],
        &[3.3891, 1.9271, 1.3643, 3.4516],
    ),
    (
        &[0.045, 0.1234],
        &[3.9513e-3, 1.1047e-2, 7.5633e-4],
        &[1.867, 1.5354, 2.8171],
    ),
    (
        &[0.0258, 0.1163],
        &[3.6148e-3, 4.3685e-2, 4.5867e-3],
        &[1.7278, 1.0461, 2.0939],
    ),
    (
        &[0.1090, 0.2938],
        &[5.4978e-2, 5.0701e-3, 1.8778e-4],
        &[0.8282, 1.9037, 4.5948],
    ),
];
const MM2: f64 = 1e-6; // mm² → m²

impl Spectrum {
    /// A built-in spectrum by name (case-insensitive), see [`SPECTRUM_NAMES`].
    pub fn named(name: &str) -> Option<Spectrum> {
        let n = name.to_ascii_lowercase();
        match n.as_str() {
            "german-low" => Some(Spectrum::German(GermanLevel::Low)),
            "german-high" => Some(Spectrum::German(GermanLevel::High)),
            "tbt3352" | "tb/t3352" | "tbt-3352" | "chinese-tbt3352" => {
                Some(Spectrum::ChineseTbt3352)
            }
            _ => {
                let class: u8 = n
                    .strip_prefix("fra-")
                    .or_else(|| n.strip_prefix("fra"))?
                    .parse()
                    .ok()?;
                (1..=6).contains(&class).then_some(Spectrum::Fra(class))
            }
        }
    }

    /// A descriptive name.
    pub fn name(&self) -> String {
        match self {
            Spectrum::German(GermanLevel::Low) => "german-low".into(),
            Spectrum::German(GermanLevel::High) => "german-high".into(),
            Spectrum::Fra(c) => format!("fra-{c}"),
            Spectrum::ChineseTbt3352 => "tbt3352".into(),
            Spectrum::Table(t) => format!("table {}", t.source),
        }
    }

    /// Wavelength range \[m\] over which the spectrum is stated to hold.
    pub fn validity(&self) -> WavelengthBand {
        match self {
            // Not stated in the transcribed source; 1–120 m is the range of the band SD
            // computed for it ("1–120 m SD", validation/data/track/spectrum_band_sd.csv).
            Spectrum::German(_) => WavelengthBand {
                min: 1.0,
                max: 120.0,
            },
            // Classical validity 1.524–304.8 m (5–1000 ft), Hamid & Yang 1981 (docs/sources.md).
            Spectrum::Fra(_) => WavelengthBand {
                min: 1.524,
                max: 304.8,
            },
            // Measured band 1.5–120 m, TB/T 3352-2014 (docs/sources.md).
            Spectrum::ChineseTbt3352 => WavelengthBand {
                min: 1.5,
                max: 120.0,
            },
            Spectrum::Table(t) => t.validity,
        }
    }

    /// Whether the spectrum describes `ch`.
    pub fn has(&self, ch: Irregularity) -> bool {
        match self {
            Spectrum::Table(t) => t.channels[ch.index()].is_some(),
            _ => true,
        }
    }

    /// One-sided PSD `S_n(n)` \[m²/(1/m)\] of `ch` at spatial frequency `n` \[1/m\]; zero for a
    /// channel the spectrum does not describe and for n ≤ 0.
    pub fn psd(&self, ch: Irregularity, n: f64) -> f64 {
        if n <= 0.0 || !n.is_finite() {
            return 0.0;
        }
        match self {
            Spectrum::German(level) => 2.0 * PI * german_omega(*level, ch, 2.0 * PI * n),
            Spectrum::Fra(class) => 2.0 * PI * fra_omega(*class, ch, 2.0 * PI * n),
            Spectrum::ChineseTbt3352 => {
                let (brk, a, k) = TBT3352[ch.index()];
                let seg = brk.iter().take_while(|&&b| n >= b).count();
                MM2 * a[seg] / n.powf(k[seg])
            }
            Spectrum::Table(t) => t.psd(ch, n),
        }
    }

    /// Variance \[m²\] of `ch` over a wavelength band: `∫ S_n dn` for `1/λmax ≤ n ≤ 1/λmin`
    /// (composite Simpson in ln n, 4000 panels: the integrands are smooth power laws).
    pub fn band_variance(&self, ch: Irregularity, band: WavelengthBand) -> f64 {
        let (a, b) = ((1.0 / band.max).ln(), (1.0 / band.min).ln());
        let m = 4000;
        let h = (b - a) / f64::from(m);
        let f = |u: f64| {
            let n = u.exp();
            self.psd(ch, n) * n
        };
        let mut sum = f(a) + f(b);
        for i in 1..m {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * f(a + h * f64::from(i));
        }
        sum * h / 3.0
    }
}

/// German spectra in the rad/m form S_Ω \[m²/(rad/m)\] (`docs/sources.md` \[ORE B176\]).
fn german_omega(level: GermanLevel, ch: Irregularity, w: f64) -> f64 {
    // (A_v, A_a, A_g) in m²·rad/m.
    let (av, aa, ag) = match level {
        GermanLevel::Low => (4.032e-7, 2.119e-7, 5.32e-8),
        GermanLevel::High => (1.080e-6, 6.125e-7, 1.032e-7),
    };
    let (wc2, wr2, ws2) = (
        GERMAN_OMEGA_C * GERMAN_OMEGA_C,
        GERMAN_OMEGA_R * GERMAN_OMEGA_R,
        GERMAN_OMEGA_S * GERMAN_OMEGA_S,
    );
    let w2 = w * w;
    let base = wc2 / ((w2 + wr2) * (w2 + wc2));
    match ch {
        Irregularity::Vertical => av * base,
        Irregularity::Alignment => aa * base,
        // The source gives the cross-level angle θ with b = 0.75 m; as a height over the
        // 1.5 m base, c = 2bθ, so S_c = (2b)² S_θ (docs/sources.md [Track synthesis]).
        Irregularity::CrossLevel => {
            (2.0 * GERMAN_B).powi(2) * (av / (GERMAN_B * GERMAN_B)) * base * w2 / (w2 + ws2)
        }
        Irregularity::Gauge => ag * base * w2 / (w2 + ws2),
    }
}

/// FRA spectra in the rad/m form S_Ω \[m²/(rad/m)\] (`docs/sources.md` \[Hamid & Yang 1981\],
/// cm² converted to m²). The gauge spectrum takes the cross-level form with A_v ("same form
/// for gauge"; textbook, unverified).
fn fra_omega(class: u8, ch: Irregularity, w: f64) -> f64 {
    let (av, aa, ws) = FRA_CLASSES[usize::from(class.clamp(1, 6) - 1)];
    let wc2 = FRA_OMEGA_C * FRA_OMEGA_C;
    let w2 = w * w;
    CM2 * match ch {
        Irregularity::Vertical => FRA_K * av * wc2 / (w2 * (w2 + wc2)),
        Irregularity::Alignment => FRA_K * aa * wc2 / (w2 * (w2 + wc2)),
        Irregularity::CrossLevel | Irregularity::Gauge => {
            4.0 * FRA_K * av * wc2 / ((w2 + wc2) * (w2 + ws * ws))
        }
    }
}

/// Column names of a user spectrum table.
pub const TABLE_FREQUENCY_COLUMN: &str = "spatial_frequency_per_m";
/// Channel columns of a user spectrum table, one-sided PSD in mm²/(1/m).
pub const TABLE_CHANNEL_COLUMNS: [&str; 4] = [
    "vertical_mm2_m",
    "alignment_mm2_m",
    "cross_level_mm2_m",
    "gauge_mm2_m",
];

/// A user-given spectrum: one-sided `S_n` against `n`, interpolated linearly in log–log and
/// zero outside the tabulated range.
#[derive(Debug, Clone)]
pub struct TableSpectrum {
    pub source: String,
    /// ln S against ln n, per channel.
    channels: [Option<Interp1>; 4],
    validity: WavelengthBand,
}

impl TableSpectrum {
    /// Read a table with columns `spatial_frequency_per_m` and any of
    /// `vertical_mm2_m, alignment_mm2_m, cross_level_mm2_m, gauge_mm2_m` (mm²/(1/m),
    /// converted to m²/(1/m) at load); frequencies positive and increasing, PSD positive.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let table = Table::read(path)?;
        Self::from_table(&table)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Self, Error> {
        Self::from_table(&Table::parse(path, text)?)
    }

    fn from_table(table: &Table) -> Result<Self, Error> {
        let path = &table.path;
        let hline = table.header_line.max(1);
        let header = table.header.clone().ok_or_else(|| {
            Error::input(
                Location::line(path, 1),
                format!(
                    "a spectrum table needs a header: {TABLE_FREQUENCY_COLUMN} and any of {}",
                    TABLE_CHANNEL_COLUMNS.join(", ")
                ),
            )
        })?;
        for h in &header {
            if !h.eq_ignore_ascii_case(TABLE_FREQUENCY_COLUMN)
                && !TABLE_CHANNEL_COLUMNS
                    .iter()
                    .any(|c| c.eq_ignore_ascii_case(h))
            {
                return Err(Error::input(
                    Location::line(path, hline),
                    format!(
                        "unknown column '{h}' (expected {TABLE_FREQUENCY_COLUMN} and any of {})",
                        TABLE_CHANNEL_COLUMNS.join(", ")
                    ),
                ));
            }
        }
        let n = table.column_named(TABLE_FREQUENCY_COLUMN)?;
        let jn = table.find_column(TABLE_FREQUENCY_COLUMN).unwrap_or(0);
        table.require_increasing(jn, "spatial frequency")?;
        if let Some(k) = n.iter().position(|&v| v <= 0.0) {
            return Err(Error::input(
                Location::line(path, table.row_lines[k]),
                "spatial frequency must be positive",
            ));
        }
        let ln_n: Vec<f64> = n.iter().map(|v| v.ln()).collect();
        let mut channels: [Option<Interp1>; 4] = Default::default();
        for (i, name) in TABLE_CHANNEL_COLUMNS.iter().enumerate() {
            let Some(j) = table.find_column(name) else {
                continue;
            };
            let s = table.column(j);
            if let Some(k) = s.iter().position(|&v| v <= 0.0) {
                return Err(Error::input(
                    Location::line(path, table.row_lines[k]),
                    format!("{name} must be positive (interpolated in log–log)"),
                ));
            }
            let ln_s = s.iter().map(|v| (v * MM2).ln()).collect();
            channels[i] = Some(
                Interp1::new(ln_n.clone(), ln_s, Method::Linear)
                    .map_err(|e| Error::input(Location::line(path, hline), e.to_string()))?,
            );
        }
        if channels.iter().all(Option::is_none) {
            return Err(Error::input(
                Location::line(path, hline),
                format!(
                    "no spectrum column: expected any of {}",
                    TABLE_CHANNEL_COLUMNS.join(", ")
                ),
            ));
        }
        Ok(Self {
            source: path.display().to_string(),
            channels,
            validity: WavelengthBand {
                min: 1.0 / n[n.len() - 1],
                max: 1.0 / n[0],
            },
        })
    }

    fn psd(&self, ch: Irregularity, n: f64) -> f64 {
        let Some(f) = &self.channels[ch.index()] else {
            return 0.0;
        };
        let u = n.ln();
        let (a, b) = f.domain();
        if u < a || u > b {
            return 0.0;
        }
        f.value(u).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D1: WavelengthBand = WavelengthBand {
        min: 3.0,
        max: 25.0,
    };

    fn sd_mm(s: &Spectrum, ch: Irregularity, band: WavelengthBand) -> f64 {
        1e3 * s.band_variance(ch, band).sqrt()
    }

    /// The unit check: band SDs of every built-in spectrum match the band SDs computed from
    /// the cited coefficients (`docs/sources.md` \[ORE B176\], \[Hamid & Yang 1981\],
    /// \[TB/T 3352-2014\]) within the tables' rounding.
    #[test]
    fn band_sd_of_published_spectra_match_reference_tables() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../validation/data/track/spectrum_band_sd.csv"
        ))
        .unwrap();
        let mut checked = 0;
        for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let s = Spectrum::named(f[0]).unwrap();
            let ch = Irregularity::ALL
                .into_iter()
                .find(|c| c.name() == f[1])
                .unwrap();
            let num = |k: usize| f[k].parse::<f64>().unwrap();
            let band = WavelengthBand::new(num(2), num(3)).unwrap();
            let (expected, rounding) = (num(4), num(5));
            let got = sd_mm(&s, ch, band);
            assert!(
                (got - expected).abs() <= 0.5 * rounding + 1e-3,
                "{} {ch:?} {band}: {got:.4} mm vs {expected} mm",
                s.name()
            );
            checked += 1;
        }
        assert_eq!(checked, 26);
    }

    #[test]
    fn rad_per_metre_conversion_preserves_variance() {
        // ∫ S_Ω dΩ over the band equals ∫ S_n dn (S_n = 2π S_Ω(2πn)).
        let (w0, w1) = (2.0 * PI / 25.0, 2.0 * PI / 3.0);
        let m = 20000;
        let h = (w1 - w0) / f64::from(m);
        let var_omega: f64 = (0..m)
            .map(|i| {
                german_omega(
                    GermanLevel::Low,
                    Irregularity::Vertical,
                    w0 + h * (f64::from(i) + 0.5),
                ) * h
            })
            .sum();
        let var_n = Spectrum::German(GermanLevel::Low).band_variance(Irregularity::Vertical, D1);
        assert!((var_omega / var_n - 1.0).abs() < 1e-6);
    }

    #[test]
    fn user_table_interpolates_log_log_and_reports_bad_rows() {
        // A pure power law S = 1e-3 n^-3 mm² m is reproduced exactly between nodes.
        let text = "spatial_frequency_per_m,vertical_mm2_m\n0.01,1000\n0.1,1\n1,0.001\n";
        let t = Spectrum::Table(Box::new(
            TableSpectrum::parse(Path::new("s.csv"), text).unwrap(),
        ));
        let n = 0.0316;
        assert!((t.psd(Irregularity::Vertical, n) / (1e-9 * n.powi(-3)) - 1.0).abs() < 1e-12);
        assert_eq!(t.psd(Irregularity::Alignment, n), 0.0);
        assert_eq!(t.psd(Irregularity::Vertical, 2.0), 0.0);
        assert_eq!(t.validity().max, 100.0);
        let e = TableSpectrum::parse(
            Path::new("s.csv"),
            "spatial_frequency_per_m,vertical_mm2_m\n0.1,1\n0.05,2\n",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.csv:3:1: spatial frequency must increase"),
            "{e}"
        );
        let e = TableSpectrum::parse(Path::new("s.csv"), "spatial_frequency_per_m,v\n0.1,1\n")
            .unwrap_err();
        assert!(
            e.to_string().starts_with("s.csv:1:1: unknown column 'v'"),
            "{e}"
        );
        let e = TableSpectrum::parse(
            Path::new("s.csv"),
            "spatial_frequency_per_m,gauge_mm2_m\n0.1,1\n0.2,0\n",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.csv:3:1: gauge_mm2_m must be positive"),
            "{e}"
        );
    }

    #[test]
    fn names() {
        assert!(matches!(Spectrum::named("FRA-6"), Some(Spectrum::Fra(6))));
        assert!(matches!(Spectrum::named("fra3"), Some(Spectrum::Fra(3))));
        assert!(Spectrum::named("fra-7").is_none());
        assert!(Spectrum::named("sncf").is_none());
    }
}
