//! Post-processing of simulation results: PSD and peaks, ride comfort, running safety,
//! modal analysis.
//!
//! What it does: reads a results directory's `channels.csv` ([`Channels`]), and runs the
//! analyses that an [`AnalysisConfig`] asks for ([`analyze`]); [`report`] writes the CSV
//! tables, SVG plots and a markdown report section. The building blocks are public for other
//! callers: [`signal`] (filters), [`psd`] (Welch, peaks), [`comfort`] (Sperling, EN 12299),
//! [`safety`] (Nadal, Prud'homme, Y/Q, ΔQ/Q), [`modes`] (eigen-modes, critical speed).
//!
//! What it does not do: run simulations or linearise models; it never knows which body a
//! channel belongs to beyond the names the configuration gives.
//!
//! Processing choices (documented once, here): PSDs of the configured channels are taken
//! after a zero-phase Butterworth low-pass at `lowpass_hz` (10 Hz, as Touati et al. 2018 §4
//! do; they do not name the filter type or order), by Welch with [`psd::WelchConfig`]'s
//! defaults; peaks are local maxima above `peak_min_hz` (Touati et al. 2018 ignore the
//! lowest, curve-induced peak of their measurements). Comfort and safety use unfiltered
//! channels and their own standards' filters.

pub mod comfort;
pub mod modes;
pub mod psd;
pub mod report;
pub mod report_html;
pub mod safety;
pub mod signal;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::diag::{Error, Location, SourceFile, Span};
use crate::textdata::Table;
use comfort::{Direction, MeanComfort, WbVariant};
use psd::{Peak, Psd, WelchConfig};
use safety::{AxleForces, AxleSafety, SafetySettings};
use signal::{Band, butterworth};

/// One PSD figure: its title and the channels it overlays.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PsdPlotConfig {
    /// Title of the figure.
    pub title: String,
    /// File name stem (`psd_<file>.svg`); defaults to a slug of the title.
    #[serde(default)]
    pub file: Option<String>,
    /// Channels overlaid in the figure.
    pub channels: Vec<String>,
}

/// A floor point for ride comfort: the channels of its accelerations [m/s²] along x
/// (longitudinal), y (lateral), z (vertical). Missing axes count as zero in N_MV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComfortPoint {
    /// Name of the floor point in the report.
    pub name: String,
    /// Channel of the longitudinal acceleration [m/s²].
    #[serde(default)]
    pub x: Option<String>,
    /// Channel of the lateral acceleration [m/s²].
    #[serde(default)]
    pub y: Option<String>,
    /// Channel of the vertical acceleration [m/s²].
    #[serde(default)]
    pub z: Option<String>,
}

/// The force channels [N] of one axle: lateral Y and vertical Q at the left and right wheel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AxleChannels {
    /// Name of the axle in the report.
    pub name: String,
    /// Channel of the lateral force Y on the left wheel [N].
    pub y_left: String,
    /// Channel of the vertical force Q on the left wheel [N].
    pub q_left: String,
    /// Channel of the lateral force Y on the right wheel [N].
    pub y_right: String,
    /// Channel of the vertical force Q on the right wheel [N].
    pub q_right: String,
    /// Static wheel load Q0 [N]; by default the mean of each wheel's Q over the run.
    #[serde(default)]
    pub q0: Option<f64>,
    /// The friction coefficient and flange angle [deg] of the axle's wheel–rail element,
    /// found by the compiler from the force channels (not a file key).
    #[serde(skip)]
    #[schemars(skip)]
    pub contact: Option<(f64, f64)>,
}

/// Running-safety evaluation: the axles and the processing settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SafetyConfig {
    /// The axles evaluated.
    pub axles: Vec<AxleChannels>,
    /// Travelled distance along the track [m]: a channel name, …
    #[serde(default)]
    pub distance_channel: Option<String>,
    /// … or a constant running speed [m/s] (distance = speed · time).
    #[serde(default)]
    pub speed: Option<f64>,
    /// Processing settings (EN 14363 / UIC 518).
    #[serde(default)]
    pub settings: SafetySettings,
}

/// Published peak frequencies to compare a channel's strongest PSD peak with (the model file
/// holds the numbers and their source; the engine only compares).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PeakReference {
    /// What the row is called in the report ("wheelset lateral").
    pub label: String,
    /// The channel whose strongest PSD peak is compared.
    pub channel: String,
    /// Reference peak frequencies [Hz] by name ("model (Touati et al. 2018)": 4.38,
    /// "measurement (Touati et al. 2018)": 4.93).
    pub values: BTreeMap<String, f64>,
    /// Where the reference values come from.
    #[serde(default)]
    pub source: Option<String>,
}

/// A time-history figure: its title and the channels it overlays.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimePlotConfig {
    /// Title of the figure.
    pub title: String,
    /// File name stem (`time_<file>.svg`); defaults to a slug of the title.
    #[serde(default)]
    pub file: Option<String>,
    /// Channels overlaid in the figure.
    pub channels: Vec<String>,
}

/// What to analyse and how. Every field has a default, so `{}` is a valid configuration
/// (PSDs of all channels, one plot each).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct AnalysisConfig {
    /// Channels whose PSD and peaks are computed (names without the unit); empty = all.
    pub channels: Vec<String>,
    /// The first seconds of the run left out of every PSD, comfort and safety figure (the
    /// time plots show them). A model with a track gets, by default, the time until its last
    /// wheelset is past the track's run-in; otherwise 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run_in_s: Option<f64>,
    /// Welch settings of the PSDs.
    pub psd: WelchConfig,
    /// Low-pass cut-off applied before the PSD [Hz] (`None`: no filter). Default 10 Hz.
    pub lowpass_hz: Option<f64>,
    /// Butterworth order of that low-pass (per pass; applied forward and backward).
    pub lowpass_order: usize,
    /// Peaks are searched above this frequency [Hz] …
    pub peak_min_hz: f64,
    /// … with per-channel overrides …
    pub peak_min_hz_by_channel: BTreeMap<String, f64>,
    /// … and below this one (default: the low-pass cut-off, else the Nyquist frequency).
    pub peak_max_hz: Option<f64>,
    /// How many peaks per channel are reported …
    pub peak_count: usize,
    /// … keeping only those at least this fraction of the strongest one (0.01: −20 dB),
    /// so that ripples of the noise floor are not listed as peaks …
    pub peak_min_relative: f64,
    /// … and only those at least this prominent [decades of the PSD]: the rise of a peak
    /// above the higher of the valleys that separate it from higher parts of the spectrum.
    /// Default 0.3 (a factor 2): above the bin-to-bin scatter of a Welch estimate of about
    /// ten segments, so that a broad hump with ripples on it is one peak, not several.
    pub peak_prominence: f64,
    /// PSD figures; empty = one figure per analysed channel.
    pub plots: Vec<PsdPlotConfig>,
    /// Floor points for Sperling and EN 12299.
    pub comfort: Vec<ComfortPoint>,
    /// Parameter set of EN 12299's vertical weighting W_b.
    pub wb_variant: WbVariant,
    /// Running-safety evaluation: Y/Q, ΣY (Prud'homme), ΔQ/Q per axle.
    pub safety: Option<SafetyConfig>,
    /// Time-history figures (written by `engine run` and `engine analyze`).
    pub time_plots: Vec<TimePlotConfig>,
    /// Running speed [m/s]: the time plots get the distance run, V·t, as a second axis.
    /// `engine run` gives the model's speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Flange clearance [m] by channel of a wheelset's lateral displacement: the time plots
    /// showing the channel draw ± the clearance. `engine run` gives it, from each wheel–rail
    /// contact's table, for the lateral displacement of its wheelset and relative to the track.
    pub flange_clearance: BTreeMap<String, f64>,
    /// Published peak frequencies to compare with.
    pub references: Vec<PeakReference>,
    /// Remarks the model's author wants in the report (how the model differs from the
    /// references and why).
    pub report_notes: Vec<String>,
}

impl Default for AnalysisConfig {
    fn default() -> Self {
        Self {
            channels: Vec::new(),
            run_in_s: None,
            psd: WelchConfig::default(),
            lowpass_hz: Some(10.0),
            lowpass_order: 4,
            peak_min_hz: 0.5,
            peak_min_hz_by_channel: BTreeMap::new(),
            peak_max_hz: None,
            peak_count: 3,
            peak_min_relative: 0.01,
            peak_prominence: psd::DEFAULT_PEAK_PROMINENCE,
            plots: Vec::new(),
            comfort: Vec::new(),
            wb_variant: WbVariant::default(),
            safety: None,
            time_plots: Vec::new(),
            speed: None,
            flange_clearance: BTreeMap::new(),
            references: Vec::new(),
            report_notes: Vec::new(),
        }
    }
}

impl AnalysisConfig {
    /// Every channel name the configuration refers to, with what refers to it.
    pub fn channel_references(&self) -> Vec<(&str, String)> {
        let mut out: Vec<(&str, String)> = Vec::new();
        for c in &self.channels {
            out.push((c, "channels".into()));
        }
        for c in self.peak_min_hz_by_channel.keys() {
            out.push((c, "peak_min_hz_by_channel".into()));
        }
        for c in self.flange_clearance.keys() {
            out.push((c, "flange_clearance".into()));
        }
        for p in &self.plots {
            for c in &p.channels {
                out.push((c, format!("plot '{}'", p.title)));
            }
        }
        for p in &self.time_plots {
            for c in &p.channels {
                out.push((c, format!("time plot '{}'", p.title)));
            }
        }
        for p in &self.comfort {
            for c in [&p.x, &p.y, &p.z].into_iter().flatten() {
                out.push((c, format!("comfort point '{}'", p.name)));
            }
        }
        if let Some(s) = &self.safety {
            for a in &s.axles {
                for c in [&a.y_left, &a.q_left, &a.y_right, &a.q_right] {
                    out.push((c, format!("safety axle '{}'", a.name)));
                }
            }
            if let Some(c) = &s.distance_channel {
                out.push((c, "safety distance_channel".into()));
            }
        }
        for r in &self.references {
            out.push((&r.channel, format!("reference '{}'", r.label)));
        }
        out
    }

    /// Read a configuration from a JSON or YAML file (by extension; YAML otherwise). Errors
    /// point at the key or value to fix, values out of range included.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let src = SourceFile::new(path, crate::diag::read_text(path)?);
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let cfg: Self = if is_json {
            serde_json::from_str(&src.text).map_err(|e| json_error(&src, &e))?
        } else {
            serde_saphyr::from_str(&src.text)
                .map_err(|e| crate::yaml_error::yaml_error(&src, &e))?
        };
        cfg.check_values().map_err(|(keys, msg)| {
            let loc = value_span(&src.text, &keys)
                .map_or_else(|| Location::file(path), |s| Location::span(&src, s));
            Error::input(loc, msg)
        })?;
        Ok(cfg)
    }

    /// The values the analysis would refuse: the key path of the first and the message.
    pub fn check_values(&self) -> Result<(), (Vec<&'static str>, String)> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if let Some(v) = self.run_in_s
            && !(v >= 0.0 && v.is_finite())
        {
            return Err((
                vec!["run_in_s"],
                format!("run_in_s must be a non-negative time in s (found {v})"),
            ));
        }
        if let Some(f) = self.lowpass_hz
            && !positive(f)
        {
            return Err((
                vec!["lowpass_hz"],
                format!("lowpass_hz must be a positive frequency in Hz (found {f})"),
            ));
        }
        if !(1..=20).contains(&self.lowpass_order) {
            return Err((
                vec!["lowpass_order"],
                format!(
                    "lowpass_order must be between 1 and 20 (found {})",
                    self.lowpass_order
                ),
            ));
        }
        if !positive(self.psd.segment_s) {
            return Err((
                vec!["psd", "segment_s"],
                format!(
                    "psd.segment_s must be a positive time in s (found {})",
                    self.psd.segment_s
                ),
            ));
        }
        if !(0.0..1.0).contains(&self.psd.overlap) {
            return Err((
                vec!["psd", "overlap"],
                format!(
                    "psd.overlap must be at least 0 and below 1 (found {})",
                    self.psd.overlap
                ),
            ));
        }
        if !(self.peak_min_hz >= 0.0 && self.peak_min_hz.is_finite()) {
            return Err((
                vec!["peak_min_hz"],
                format!(
                    "peak_min_hz must be a non-negative frequency in Hz (found {})",
                    self.peak_min_hz
                ),
            ));
        }
        if !(self.peak_prominence >= 0.0 && self.peak_prominence.is_finite()) {
            return Err((
                vec!["peak_prominence"],
                format!(
                    "peak_prominence must be a non-negative number of decades (found {})",
                    self.peak_prominence
                ),
            ));
        }
        if let Some(f) = self.peak_max_hz
            && !positive(f)
        {
            return Err((
                vec!["peak_max_hz"],
                format!("peak_max_hz must be a positive frequency in Hz (found {f})"),
            ));
        }
        if let Some(v) = self.speed
            && !positive(v)
        {
            return Err((
                vec!["speed"],
                format!("speed must be a positive speed in m/s (found {v})"),
            ));
        }
        if let Some((c, v)) = self.flange_clearance.iter().find(|(_, v)| !positive(**v)) {
            return Err((
                vec!["flange_clearance"],
                format!("flange_clearance of '{c}' must be a positive length in m (found {v})"),
            ));
        }
        if let Some(v) = self.safety.as_ref().and_then(|s| s.speed)
            && !positive(v)
        {
            return Err((
                vec!["safety", "speed"],
                format!("safety.speed must be a positive speed in m/s (found {v})"),
            ));
        }
        Ok(())
    }

    /// Every channel the configuration names must be in `ch`: an error at the name in the
    /// configuration file `path`, with the channels there are and the closest one.
    pub fn check_channels(&self, path: &Path, ch: &Channels) -> Result<(), Error> {
        for (name, what) in self.channel_references() {
            if ch.index(name).is_some() {
                continue;
            }
            let known: Vec<&str> = ch.names.iter().map(String::as_str).collect();
            let hint = crate::diag::closest(name, &known)
                .map(|c| format!("; did you mean '{c}'?"))
                .unwrap_or_default();
            let loc = match crate::diag::read_text(path) {
                Ok(text) => {
                    let src = SourceFile::new(path, text);
                    Location::span(&src, Span::new(0, src.text.len())).narrowed_to(name)
                }
                Err(_) => Location::file(path),
            };
            let file = ch.path.file_name().map_or_else(
                || ch.path.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            );
            return Err(Error::input(
                loc,
                format!(
                    "{what} names channel '{name}', which {file} does not hold (its channels: {}){hint}",
                    known.join(", ")
                ),
            ));
        }
        Ok(())
    }
}

/// A JSON error at its position: an unknown key at the key, a value of the wrong type or out
/// of its variants at the value. serde_json reports the column (in bytes) of the last
/// character it read: the end of a scalar, or the character before a list or a map.
fn json_error(src: &std::sync::Arc<SourceFile>, e: &serde_json::Error) -> Error {
    let text = &src.text;
    let line_start: usize = text
        .split_inclusive('\n')
        .take(e.line().saturating_sub(1))
        .map(str::len)
        .sum();
    let mut last = (line_start + e.column().saturating_sub(1)).min(text.len());
    while !text.is_char_boundary(last) {
        last -= 1;
    }
    let raw = e.to_string();
    // serde_json's text ends with its own position, which the location already gives
    let msg = raw
        .rsplit_once(" at line ")
        .map_or(raw.as_str(), |(m, _)| m);
    let msg = crate::yaml_error::tidy_serde_message(msg);
    let mut at = last;
    let value = msg.starts_with("wrong type") || msg.starts_with("unknown variant");
    if let Some(key) = msg
        .strip_prefix("unknown field '")
        .and_then(|r| r.split('\'').next())
        && let Some(k) = text[..(last + 1).min(text.len())].rfind(&format!("\"{key}\""))
    {
        at = k;
    } else if value
        && (msg.starts_with("wrong type: sequence") || msg.starts_with("wrong type: map"))
    {
        // the list or map not yet read: the next character that is not a space
        let rest = &text[(last + 1).min(text.len())..];
        at = text.len() - rest.trim_start().len();
    } else if value && text[last..].starts_with('"') {
        // a string read up to its closing quote: its opening quote
        let mut k = last;
        while let Some(i) = text[..k].rfind('"') {
            k = i;
            if !text[..i].ends_with('\\') {
                break;
            }
        }
        at = k;
    } else if value {
        // a number, true, false or null read up to its last character
        at = text[..=last.min(text.len().saturating_sub(1))]
            .rfind(|c: char| c.is_whitespace() || matches!(c, ',' | ':' | '[' | '{'))
            .map_or(0, |i| i + 1);
    }
    let end = text[at..].chars().next().map_or(at, |c| at + c.len_utf8());
    Error::input(Location::span(src, Span::new(at, end)), msg)
}

/// The span of the value of the key path `keys` (`psd`, `overlap`) in a YAML or JSON text.
fn value_span(text: &str, keys: &[&str]) -> Option<Span> {
    let mut from = 0;
    for key in keys {
        let mut found = None;
        let mut search = from;
        while let Some(i) = text[search..].find(key) {
            let at = search + i;
            let before = text[..at].trim_end_matches(['"', '\'']);
            let after = text[at + key.len()..].trim_start_matches(['"', '\'']);
            let before_ok = before
                .chars()
                .next_back()
                .is_none_or(|c| c.is_whitespace() || matches!(c, '{' | ','));
            // past the key and its closing quote, then spaces, a colon
            let past = at + key.len() + (text[at + key.len()..].len() - after.len());
            let gap = text[past..].len() - text[past..].trim_start_matches([' ', '\t']).len();
            if before_ok && text[past + gap..].starts_with(':') {
                found = Some(past + gap + 1);
                break;
            }
            search = at + key.len();
        }
        from = found?;
    }
    let rest = &text[from..];
    let start = from + (rest.len() - rest.trim_start_matches([' ', '\t']).len());
    let len = text[start..]
        .find([',', '}', ']', '\n', '\r', '#'])
        .unwrap_or(text.len() - start);
    Some(Span::new(start, start + len.max(1)))
}

/// The channels of a results directory: uniform time base and named columns.
#[derive(Debug, Clone)]
pub struct Channels {
    pub path: PathBuf,
    pub time: Vec<f64>,
    /// Names without the unit, in file order.
    pub names: Vec<String>,
    /// Units from the `[unit]` suffix ("" if none).
    pub units: Vec<String>,
    pub data: Vec<Vec<f64>>,
}

/// Split `name [unit]` into its parts.
fn split_unit(h: &str) -> (String, String) {
    let h = h.trim();
    if let (Some(open), true) = (h.rfind('['), h.ends_with(']')) {
        (
            h[..open].trim().to_string(),
            h[open + 1..h.len() - 1].trim().to_string(),
        )
    } else {
        (h.to_string(), String::new())
    }
}

impl Channels {
    /// Read `channels.csv`: header `time [s], <name> [<unit>], …`, uniform time step.
    pub fn read(path: &Path) -> Result<Self, Error> {
        Self::from_table(&Table::read(path)?)
    }

    /// Build from a parsed table (first column time, uniform step).
    pub fn from_table(t: &Table) -> Result<Self, Error> {
        let Some(header) = &t.header else {
            return Err(Error::input(
                Location::line(&t.path, 1),
                "channels file needs a header line: time [s], <name> [<unit>], …",
            ));
        };
        let (tname, tunit) = split_unit(&header[0]);
        if !tname.eq_ignore_ascii_case("time") || !(tunit.is_empty() || tunit == "s") {
            return Err(Error::input(
                Location::line_col(&t.path, t.header_line, 1),
                format!("the first column must be 'time [s]', found '{}'", header[0]),
            ));
        }
        if t.nrows() < 2 {
            return Err(Error::input(
                Location::file(&t.path),
                "channels file needs at least two samples",
            ));
        }
        t.require_increasing(0, "time")?;
        let time = t.column(0);
        let dt = time[1] - time[0];
        // uniform step: every interval within 0.1 % of the first one
        if let Some(k) = time
            .windows(2)
            .position(|w| ((w[1] - w[0]) - dt).abs() > 1e-3 * dt)
        {
            return Err(Error::input(
                Location::line(&t.path, t.row_lines[k + 1]),
                format!(
                    "time step {} s differs from the first step {dt} s: channels must be uniformly sampled",
                    time[k + 1] - time[k]
                ),
            ));
        }
        let (names, units): (Vec<String>, Vec<String>) =
            header[1..].iter().map(|h| split_unit(h)).unzip();
        let data = (1..t.ncols()).map(|j| t.column(j)).collect();
        Ok(Self {
            path: t.path.clone(),
            time,
            names,
            units,
            data,
        })
    }

    /// Sampling rate [Hz].
    pub fn fs(&self) -> f64 {
        (self.time.len() - 1) as f64 / (self.time[self.time.len() - 1] - self.time[0])
    }

    /// Index of a channel by name (with or without its `[unit]`).
    pub fn index(&self, name: &str) -> Option<usize> {
        let (n, _) = split_unit(name);
        self.names.iter().position(|c| *c == n)
    }

    /// A channel's values, or an input error naming the file and the channels it has.
    pub fn get(&self, name: &str) -> Result<&[f64], Error> {
        self.index(name).map(|i| self.data[i].as_slice()).ok_or_else(|| {
            Error::input(
                Location::line(&self.path, 1),
                format!(
                    "the analysis asks for channel '{name}', which is not in this file (channels: {})",
                    self.names.join(", ")
                ),
            )
        })
    }
}

/// PSD and peaks of one channel.
#[derive(Debug, Clone)]
pub struct ChannelSpectrum {
    pub name: String,
    pub unit: String,
    pub psd: Psd,
    pub peaks: Vec<Peak>,
    /// The lower peak limit used [Hz].
    pub peak_min_hz: f64,
}

/// Comfort results at one floor point.
#[derive(Debug, Clone)]
pub struct ComfortResult {
    pub point: String,
    pub wz_lateral: Option<f64>,
    pub wz_vertical: Option<f64>,
    pub mean: MeanComfort,
}

/// One channel's strongest PSD peak against published values.
#[derive(Debug, Clone)]
pub struct ReferenceComparison {
    pub label: String,
    pub channel: String,
    /// The strongest peak above the channel's lower limit [Hz] (`None`: no peak found).
    pub model_hz: Option<f64>,
    pub peak_min_hz: f64,
    /// (name, frequency [Hz]) of each reference.
    pub values: Vec<(String, f64)>,
    pub source: Option<String>,
}

impl ReferenceComparison {
    /// Relative difference of the model's peak from each reference, (model − ref)/ref.
    pub fn relative_differences(&self) -> Vec<Option<f64>> {
        self.values
            .iter()
            .map(|(_, r)| self.model_hz.map(|m| (m - r) / r))
            .collect()
    }
}

/// Everything [`analyze`] computed.
#[derive(Debug, Clone)]
pub struct AnalysisResults {
    pub fs: f64,
    pub duration_s: f64,
    pub spectra: Vec<ChannelSpectrum>,
    pub comfort: Vec<ComfortResult>,
    pub safety: Vec<AxleSafety>,
    /// The strongest peaks against the configured references.
    pub references: Vec<ReferenceComparison>,
    /// Remarks a reader of the report needs (short evaluation windows, missing axes…).
    pub notes: Vec<String>,
}

impl Channels {
    /// The samples from `skip` seconds after the first one on (`None` when fewer than two
    /// would be left).
    pub fn after(&self, skip: f64) -> Option<Channels> {
        let t0 = self.time[0] + skip;
        // a sample within a thousandth of a step of the cut belongs to the kept part
        let eps = 1e-3 * (self.time[1] - self.time[0]);
        let k = self.time.partition_point(|&t| t < t0 - eps);
        if self.time.len() - k < 2 {
            return None;
        }
        Some(Channels {
            path: self.path.clone(),
            time: self.time[k..].to_vec(),
            names: self.names.clone(),
            units: self.units.clone(),
            data: self.data.iter().map(|d| d[k..].to_vec()).collect(),
        })
    }
}

/// Run the configured analyses on a set of channels, from the configured run-in on.
pub fn analyze(ch: &Channels, cfg: &AnalysisConfig) -> Result<AnalysisResults, Error> {
    let mut notes = Vec::new();
    let run_in = cfg.run_in_s.unwrap_or(0.0);
    if !(run_in >= 0.0 && run_in.is_finite()) {
        return Err(Error::input(
            Location::None,
            format!("analysis: run_in_s must be a non-negative time in s (found {run_in})"),
        ));
    }
    let trimmed;
    let record = ch.time[ch.time.len() - 1] - ch.time[0];
    let ch = match (run_in > 0.0).then(|| ch.after(run_in)).flatten() {
        Some(c) => {
            trimmed = c;
            notes.push(format!(
                "the first {run_in:.2} s (the run-in) are left out of the spectra, comfort and \
                 safety figures"
            ));
            &trimmed
        }
        None => {
            // a run shorter than its run-in (a quick look with --duration): analyse it whole
            if run_in > 0.0 {
                notes.push(format!(
                    "the record ({record:.2} s) ends before the run-in ({run_in:.2} s) is over: \
                     analysed whole, start transient and faded-in irregularities included"
                ));
            }
            ch
        }
    };
    let fs = ch.fs();
    let duration_s = ch.time[ch.time.len() - 1] - ch.time[0];
    let selected: Vec<String> = if cfg.channels.is_empty() {
        ch.names.clone()
    } else {
        cfg.channels.clone()
    };
    // also analyse every channel a plot names
    let mut wanted = selected.clone();
    for p in &cfg.plots {
        for c in &p.channels {
            if !wanted.contains(c) {
                wanted.push(c.clone());
            }
        }
    }
    for r in &cfg.references {
        if !wanted.contains(&r.channel) {
            wanted.push(r.channel.clone());
        }
    }
    let lowpass = match cfg.lowpass_hz {
        Some(fc) if fc < 0.5 * fs => Some(butterworth(cfg.lowpass_order, Band::LowPass(fc), fs)?),
        Some(fc) => {
            notes.push(format!(
                "low-pass at {fc} Hz not applied: at or above the Nyquist frequency {} Hz",
                0.5 * fs
            ));
            None
        }
        None => None,
    };
    let peak_max = cfg
        .peak_max_hz
        .or(cfg.lowpass_hz)
        .unwrap_or(0.5 * fs)
        .min(0.5 * fs);
    let mut spectra = Vec::new();
    for name in &wanted {
        let x = ch.get(name)?;
        let i = ch.index(name).expect("found by get");
        let filtered = lowpass
            .as_ref()
            .map_or_else(|| x.to_vec(), |f| f.filtfilt(x));
        let psd = psd::welch(&filtered, fs, &cfg.psd)?;
        let fmin = cfg
            .peak_min_hz_by_channel
            .get(&ch.names[i])
            .copied()
            .unwrap_or(cfg.peak_min_hz);
        let mut peaks = psd::find_peaks(&psd, fmin, peak_max, cfg.peak_count, cfg.peak_prominence);
        let strongest = peaks.first().map_or(0.0, |p| p.density);
        peaks.retain(|p| p.density >= cfg.peak_min_relative * strongest);
        spectra.push(ChannelSpectrum {
            name: ch.names[i].clone(),
            unit: ch.units[i].clone(),
            psd,
            peaks,
            peak_min_hz: fmin,
        });
    }

    let mut comfort = Vec::new();
    let record_s = ch.time.last().copied().unwrap_or(0.0) - ch.time.first().copied().unwrap_or(0.0);
    for p in &cfg.comfort {
        // A short (or stopped) run still gets its spectra and safety; comfort needs a block.
        if record_s + 0.5 / fs < comfort::EN12299_BLOCK_S {
            notes.push(format!(
                "{}: ride comfort not evaluated: the record ({record_s:.2} s) is shorter than one \
                 {} s block of EN 12299",
                p.name,
                comfort::EN12299_BLOCK_S
            ));
            continue;
        }
        let get = |c: &Option<String>| c.as_deref().map(|n| ch.get(n)).transpose();
        let (ax, ay, az) = (get(&p.x)?, get(&p.y)?, get(&p.z)?);
        let wz = |a: Option<&[f64]>, d: Direction| -> Result<Option<f64>, Error> {
            a.map(|a| comfort::sperling_wz(a, fs, d, &cfg.psd))
                .transpose()
        };
        let mean = comfort::mean_comfort(ax, ay, az, fs, cfg.wb_variant)?;
        if mean.duration_s < 300.0 {
            notes.push(format!(
                "{}: N_MV evaluated over {} s ({} blocks of 5 s); EN 12299 asks for 5 min",
                p.name,
                mean.duration_s,
                (mean.duration_s / comfort::EN12299_BLOCK_S).round()
            ));
        }
        if ax.is_none() {
            notes.push(format!(
                "{}: no longitudinal (x) acceleration; a_XP95 taken as 0 in N_MV",
                p.name
            ));
        }
        comfort.push(ComfortResult {
            point: p.name.clone(),
            wz_lateral: wz(ay, Direction::Lateral)?,
            wz_vertical: wz(az, Direction::Vertical)?,
            mean,
        });
    }

    let mut safety_out = Vec::new();
    if let Some(sc) = &cfg.safety {
        let distance: Vec<f64> = match (&sc.distance_channel, sc.speed) {
            (Some(c), _) => ch.get(c)?.to_vec(),
            (None, Some(v)) => ch.time.iter().map(|t| v * (t - ch.time[0])).collect(),
            (None, None) => {
                return Err(Error::input(
                    Location::None,
                    "safety evaluation needs the travelled distance: give `distance_channel` or `speed` [m/s]",
                ));
            }
        };
        for a in &sc.axles {
            let forces = AxleForces {
                y_left: ch.get(&a.y_left)?,
                q_left: ch.get(&a.q_left)?,
                y_right: ch.get(&a.y_right)?,
                q_right: ch.get(&a.q_right)?,
            };
            safety_out.push(safety::evaluate_axle(
                &a.name,
                forces,
                &distance,
                fs,
                a.q0.map(|q| (q, q)),
                &sc.settings,
                a.contact,
            )?);
        }
    }
    let references = cfg
        .references
        .iter()
        .map(|r| {
            let s = spectra.iter().find(|s| s.name == r.channel);
            ReferenceComparison {
                label: r.label.clone(),
                channel: r.channel.clone(),
                model_hz: s.and_then(|s| s.peaks.first()).map(|p| p.frequency),
                peak_min_hz: s.map_or(cfg.peak_min_hz, |s| s.peak_min_hz),
                values: r.values.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                source: r.source.clone(),
            }
        })
        .collect();
    Ok(AnalysisResults {
        fs,
        duration_s,
        spectra,
        comfort,
        safety: safety_out,
        references,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn synthetic_results(dir: &Path) -> PathBuf {
        // 60 s at 200 Hz: a "wheelset" at 4.38 Hz with a slow 1 Hz component, a "car body"
        // at 1.1 Hz, and accelerations
        let fs = 200.0;
        let n = 60 * 200 + 1;
        let t: Vec<f64> = (0..n).map(|i| f64::from(i) / fs).collect();
        let ws: Vec<f64> = t
            .iter()
            .map(|t| 2e-3 * (2.0 * PI * 4.38 * t).sin() + 4e-3 * (2.0 * PI * 1.0 * t).sin())
            .collect();
        let cb: Vec<f64> = t
            .iter()
            .map(|t| 5e-3 * (2.0 * PI * 1.1 * t).sin())
            .collect();
        let ay: Vec<f64> = t.iter().map(|t| 0.2 * (2.0 * PI * 1.1 * t).sin()).collect();
        let az: Vec<f64> = t.iter().map(|t| 0.3 * (2.0 * PI * 4.0 * t).sin()).collect();
        let p = dir.join("channels.csv");
        crate::output::write_csv(
            &p,
            &[
                "time [s]".into(),
                "wheelset1.y [m]".into(),
                "carbody.z [m]".into(),
                "floor.ay [m/s^2]".into(),
                "floor.az [m/s^2]".into(),
            ],
            &[&t, &ws, &cb, &ay, &az],
        )
        .unwrap();
        p
    }

    #[test]
    fn analyze_finds_corail_like_peaks_and_comfort_of_a_synthetic_run() {
        let dir = tempfile::tempdir().unwrap();
        let p = synthetic_results(dir.path());
        let ch = Channels::read(&p).unwrap();
        assert!((ch.fs() - 200.0).abs() < 1e-9);
        assert_eq!(ch.units[0], "m");
        let cfg: AnalysisConfig = serde_json::from_str(
            r#"{"channels": ["wheelset1.y", "carbody.z"],
                "peak_min_hz_by_channel": {"wheelset1.y": 2.0},
                "comfort": [{"name": "floor", "y": "floor.ay", "z": "floor.az"}]}"#,
        )
        .unwrap();
        let r = analyze(&ch, &cfg).unwrap();
        // the 1 Hz component is stronger but below the wheelset's 2 Hz peak limit
        assert!((r.spectra[0].peaks[0].frequency - 4.38).abs() < 0.01);
        assert!((r.spectra[1].peaks[0].frequency - 1.1).abs() < 0.01);
        let c = &r.comfort[0];
        let wz_y = (comfort::sperling_weighting(1.1, Direction::Lateral) * 20.0).powf(0.3);
        assert!((c.wz_lateral.unwrap() / wz_y - 1.0).abs() < 3e-3);
        assert!(c.mean.n_mv > 0.0);
        assert!(r.notes.iter().any(|n| n.contains("5 min")));
    }

    #[test]
    fn a_record_shorter_than_one_comfort_block_keeps_its_spectra_and_says_why_no_comfort() {
        let dir = tempfile::tempdir().unwrap();
        let full = Channels::read(&synthetic_results(dir.path())).unwrap();
        // the first 4 s of the synthetic run, as a stopped or short run leaves it
        let n = 4 * 200 + 1;
        let mut ch = full.clone();
        ch.time.truncate(n);
        for c in &mut ch.data {
            c.truncate(n);
        }
        let cfg: AnalysisConfig = serde_json::from_str(
            r#"{"channels": ["carbody.z"],
                "comfort": [{"name": "floor", "y": "floor.ay", "z": "floor.az"}]}"#,
        )
        .unwrap();
        let r = analyze(&ch, &cfg).unwrap();
        assert!(r.comfort.is_empty());
        assert!(
            r.notes
                .iter()
                .any(|n| n.contains("floor: ride comfort not evaluated") && n.contains("4.00 s")),
            "{:?}",
            r.notes
        );
        assert_eq!(r.spectra.len(), 1);
    }

    #[test]
    fn bad_channels_and_configs_are_input_errors_with_locations() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("channels.csv");
        std::fs::write(&p, "time [s],a [m]\n0,1\n0.01,2\n0.03,3\n").unwrap();
        let e = Channels::read(&p).unwrap_err();
        assert!(e.to_string().contains("channels.csv:4:1:"), "{e}");
        std::fs::write(&p, "t [s],a [m]\n0,1\n0.01,2\n").unwrap();
        assert!(
            Channels::read(&p)
                .unwrap_err()
                .to_string()
                .contains(":1:1:")
        );
        let p = synthetic_results(dir.path());
        let ch = Channels::read(&p).unwrap();
        let cfg = AnalysisConfig {
            channels: vec!["nope".into()],
            ..AnalysisConfig::default()
        };
        let e = analyze(&ch, &cfg).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("'nope'"), "{e}");
        let y = dir.path().join("a.yaml");
        std::fs::write(&y, "psd:\n  segment_s: 5\n  windw: hann\n").unwrap();
        let e = AnalysisConfig::read(&y).unwrap_err();
        // the unknown key itself
        assert!(e.to_string().contains("a.yaml:3:3:"), "{e}");
        assert!(e.to_string().contains("windw"), "{e}");
        let j = dir.path().join("a.json");
        std::fs::write(&j, "{\"lowpass_hz\": 8,\n \"peak_count\": -1}").unwrap();
        let e = AnalysisConfig::read(&j).unwrap_err();
        assert!(e.to_string().contains("a.json:2:"), "{e}");
        std::fs::write(&j, "{\"lowpass_hz\": 8}").unwrap();
        assert_eq!(AnalysisConfig::read(&j).unwrap().lowpass_hz, Some(8.0));
    }
}
