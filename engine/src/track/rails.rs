//! Per-rail irregularities as smooth functions of the distance: what the wheel–rail elements
//! and prescribed coordinates read at `s = V·t + x_wheelset`.
//!
//! From a record (or a generated track) the channels are combined per rail at the nominal
//! contact points (common practice, `docs/sources.md` \[Track synthesis\]; y positive to the
//! left, z up):
//! - vertical: `z_v` = mean of the longitudinal levels present; the cross level `c` is the
//!   `cross_level` channel if present (EN 13848-1 measures it directly, including the long
//!   waves the level filters remove), otherwise the level difference; `z_L = z_v + c/2`,
//!   `z_R = z_v − c/2`;
//! - lateral: `y_a` = mean of the alignments present; the gauge deviation `Δg` is the `gauge`
//!   channel if present, otherwise the alignment difference; `y_L = y_a + Δg/2`,
//!   `y_R = y_a − Δg/2`.
//!
//! Each rail coordinate is a natural cubic spline through the samples (C2, so accelerations
//! exist), evaluated with [`crate::interp`] without allocation. Outside the record the
//! irregularity is exactly zero; inside, a taper of a chosen length at each end brings it in
//! and out with the quintic smoothstep `w = 10t³ − 15t⁴ + 6t⁵` (w, w′, w″ vanish at the
//! outer ends), so the input is C2 across the record ends. This module does not know about
//! vehicles: the caller supplies each wheelset's distance.

use std::path::PathBuf;

use crate::diag::{Error, Location};
use crate::interp::{Interp1, Method, Sample};

use super::record::{Channel, TrackRecord};
use super::spectra::Spectrum;
use super::synthesis::{SynthesisOptions, synthesize};

/// How a record becomes rail inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailOptions {
    /// Length \[m\] over which the irregularity is faded in at the record start and out at its
    /// end (0: no taper, the input jumps at the record ends).
    pub taper_length: f64,
}

impl Default for RailOptions {
    /// A 20 m taper: a few D1 wavelengths, short against a record.
    fn default() -> Self {
        Self { taper_length: 20.0 }
    }
}

/// One rail's irregularity at a distance: lateral and vertical position with their first
/// and second derivatives (with respect to s, or to t from [`RailIrregularities::eval_at_time`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailPoint {
    pub y: Sample,
    pub z: Sample,
}

/// Both rails at a distance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailSample {
    pub left: RailPoint,
    pub right: RailPoint,
}

/// Irregularities of the left and right rails as functions of the distance s \[m\].
#[derive(Debug, Clone)]
pub struct RailIrregularities {
    /// y_L, z_L, y_R, z_R; `None` when the record has no lateral (or vertical) channel.
    y_left: Option<Interp1>,
    z_left: Option<Interp1>,
    y_right: Option<Interp1>,
    z_right: Option<Interp1>,
    domain: (f64, f64),
    taper: f64,
}

impl RailIrregularities {
    /// Rail inputs from a record.
    pub fn from_record(rec: &TrackRecord, opts: &RailOptions) -> Result<Self, String> {
        if !(opts.taper_length >= 0.0 && opts.taper_length.is_finite()) {
            return Err(format!(
                "the taper length must be non-negative, got {}",
                opts.taper_length
            ));
        }
        let d = rec.distance();
        let domain = (d[0], d[d.len() - 1]);
        if 2.0 * opts.taper_length > domain.1 - domain.0 {
            return Err(format!(
                "the record ({} m) is shorter than its two tapers of {} m",
                domain.1 - domain.0,
                opts.taper_length
            ));
        }
        let combine = |l: Channel, r: Channel, diff: Channel| {
            let mean: Option<Vec<f64>> = match (rec.get(l), rec.get(r)) {
                (Some(a), Some(b)) => Some(a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect()),
                (Some(a), None) | (None, Some(a)) => Some(a.to_vec()),
                (None, None) => None,
            };
            let delta: Option<Vec<f64>> = rec.get(diff).map(<[f64]>::to_vec).or_else(|| {
                Some(
                    rec.get(l)?
                        .iter()
                        .zip(rec.get(r)?)
                        .map(|(x, y)| x - y)
                        .collect(),
                )
            });
            if mean.is_none() && delta.is_none() {
                return None;
            }
            let n = d.len();
            let mean = mean.unwrap_or_else(|| vec![0.0; n]);
            let delta = delta.unwrap_or_else(|| vec![0.0; n]);
            let left = mean.iter().zip(&delta).map(|(m, c)| m + 0.5 * c).collect();
            let right = mean.iter().zip(&delta).map(|(m, c)| m - 0.5 * c).collect();
            Some((left, right))
        };
        let spline = |v: Vec<f64>| {
            Interp1::new(d.to_vec(), v, Method::CubicSpline).map_err(|e| e.to_string())
        };
        let (mut y_left, mut y_right, mut z_left, mut z_right) = (None, None, None, None);
        if let Some((l, r)) = combine(
            Channel::AlignmentLeft,
            Channel::AlignmentRight,
            Channel::Gauge,
        ) {
            y_left = Some(spline(l)?);
            y_right = Some(spline(r)?);
        }
        if let Some((l, r)) = combine(Channel::LevelLeft, Channel::LevelRight, Channel::CrossLevel)
        {
            z_left = Some(spline(l)?);
            z_right = Some(spline(r)?);
        }
        Ok(Self {
            y_left,
            z_left,
            y_right,
            z_right,
            domain,
            taper: opts.taper_length,
        })
    }

    /// Rail inputs from a spectrum, seed, band, length and sampling interval.
    pub fn synthetic(
        spectrum: &Spectrum,
        synthesis: &SynthesisOptions,
        opts: &RailOptions,
    ) -> Result<Self, String> {
        Self::from_record(&synthesize(spectrum, synthesis)?.to_record(), opts)
    }

    /// The distances `(first, last)` \[m\] the record covers; outside, the input is zero.
    pub fn domain(&self) -> (f64, f64) {
        self.domain
    }

    /// Both rails at distance `s` \[m\], derivatives with respect to s.
    #[inline]
    pub fn eval(&self, s: f64) -> RailSample {
        let (a, b) = self.domain;
        if s < a || s > b {
            return RailSample::default();
        }
        let w = self.window(s);
        // All four splines share the record's nodes: one interval lookup for all.
        let Some(k) = [&self.y_left, &self.z_left]
            .into_iter()
            .flatten()
            .next()
            .map(|f| f.interval(s))
        else {
            return RailSample::default();
        };
        let f = |i: &Option<Interp1>| {
            i.as_ref()
                .map_or(Sample::ZERO, |f| times(w, f.eval_in(k, s)))
        };
        RailSample {
            left: RailPoint {
                y: f(&self.y_left),
                z: f(&self.z_left),
            },
            right: RailPoint {
                y: f(&self.y_right),
                z: f(&self.z_right),
            },
        }
    }

    /// One rail coordinate at distance `s` (left or right rail, lateral or vertical), the
    /// same as the matching field of [`eval`](Self::eval) at a quarter of the work: a table
    /// node of the model needs one coordinate, and a wheelset has up to twelve such nodes.
    #[inline]
    pub fn eval_one(&self, s: f64, right: bool, vertical: bool) -> Sample {
        let (a, b) = self.domain;
        if s < a || s > b {
            return Sample::ZERO;
        }
        let f = match (right, vertical) {
            (false, false) => &self.y_left,
            (false, true) => &self.z_left,
            (true, false) => &self.y_right,
            (true, true) => &self.z_right,
        };
        let Some(f) = f else {
            return Sample::ZERO;
        };
        times(self.window(s), f.eval_in(f.interval(s), s))
    }

    /// Both rails under a wheelset that is at distance `s_at_t0` at t = 0 and runs at the
    /// constant speed `speed` \[m/s\]: evaluated at `s = s_at_t0 + V·t`, with time derivatives
    /// `d/dt = V·d/ds`, `d²/dt² = V²·d²/ds²`.
    #[inline]
    pub fn eval_at_time(&self, t: f64, speed: f64, s_at_t0: f64) -> RailSample {
        let r = self.eval(s_at_t0 + speed * t);
        let to_t = |x: Sample| Sample {
            value: x.value,
            d1: speed * x.d1,
            d2: speed * speed * x.d2,
        };
        let p = |q: RailPoint| RailPoint {
            y: to_t(q.y),
            z: to_t(q.z),
        };
        RailSample {
            left: p(r.left),
            right: p(r.right),
        }
    }

    /// Fill `out[i]` for wheelsets at `s_at_t0[i]` (leading wheelset first, by convention).
    pub fn eval_wheelsets(&self, t: f64, speed: f64, s_at_t0: &[f64], out: &mut [RailSample]) {
        for (o, &s) in out.iter_mut().zip(s_at_t0) {
            *o = self.eval_at_time(t, speed, s);
        }
    }

    /// The taper factor and its derivatives at `s` (inside the domain).
    fn window(&self, s: f64) -> Sample {
        let l = self.taper;
        let (a, b) = self.domain;
        if l <= 0.0 {
            return Sample {
                value: 1.0,
                d1: 0.0,
                d2: 0.0,
            };
        }
        let (t, sign) = if s < a + l {
            ((s - a) / l, 1.0)
        } else if s > b - l {
            ((b - s) / l, -1.0)
        } else {
            return Sample {
                value: 1.0,
                d1: 0.0,
                d2: 0.0,
            };
        };
        // Quintic smoothstep and its derivatives in t, chained to s (dt/ds = ±1/l).
        let w = t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
        let dw = 30.0 * t * t * (1.0 - t) * (1.0 - t);
        let d2w = 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
        Sample {
            value: w,
            d1: sign * dw / l,
            d2: d2w / (l * l),
        }
    }
}

/// Where a model's track comes from: what a `track:` section of a model file lowers to.
#[derive(Debug, Clone)]
pub enum TrackSource {
    /// A record file in the format of [`super::record`].
    Record(PathBuf),
    /// A synthetic track.
    Synthetic {
        spectrum: Spectrum,
        synthesis: SynthesisOptions,
    },
}

impl TrackSource {
    /// Build the rail inputs. Problems with the record file point into it; problems with the
    /// options (bad band, taper too long) are reported at `at` (the model-file span).
    pub fn rails(&self, opts: &RailOptions, at: &Location) -> Result<RailIrregularities, Error> {
        match self {
            TrackSource::Record(path) => {
                let rec = TrackRecord::read(path)?;
                RailIrregularities::from_record(&rec, opts)
                    .map_err(|e| Error::input(Location::file(path), e))
            }
            TrackSource::Synthetic {
                spectrum,
                synthesis,
            } => RailIrregularities::synthetic(spectrum, synthesis, opts)
                .map_err(|e| Error::input(at.clone(), e)),
        }
    }
}

/// The run-in: the irregularities faded in over a length ahead of where the vehicle starts,
/// so that every wheelset starts on the ideal track and the static equilibrium there is the
/// start state. The factor is the quintic smoothstep of the record tapers, zero up to
/// `begin` and one from `begin + length`: it is C2, as the prescribed vertical coordinates
/// need (their accelerations are second derivatives of the input; a raised cosine would put
/// a jump of π²/(2L²) times the irregularity into them at both ends).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunIn {
    /// Distance where the fade-in starts \[m\].
    pub begin: f64,
    /// Length of the fade-in \[m\] (0: none).
    pub length: f64,
}

impl RunIn {
    /// The default run-in length \[m\]: a few wavelengths of the D1 band (3–25 m, EN 13848-1)
    /// and about 1.5 s at 120 km/h, short against a measured section of a kilometre or more.
    pub const DEFAULT_LENGTH: f64 = 50.0;

    /// The factor and its derivatives with respect to s at `s`.
    #[inline]
    pub fn window(&self, s: f64) -> Sample {
        if s >= self.begin + self.length {
            return Sample {
                value: 1.0,
                d1: 0.0,
                d2: 0.0,
            };
        }
        if s <= self.begin {
            return Sample::ZERO;
        }
        let l = self.length;
        let t = (s - self.begin) / l;
        Sample {
            value: t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
            d1: 30.0 * t * t * (1.0 - t) * (1.0 - t) / l,
            d2: 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t) / (l * l),
        }
    }

    /// `f` (a rail coordinate at `s`) faded in: the product w·f with its derivatives.
    #[inline]
    pub fn apply(&self, s: f64, f: Sample) -> Sample {
        if s >= self.begin + self.length {
            return f;
        }
        times(self.window(s), f)
    }
}

/// Product rule: (w·f), (w·f)′, (w·f)″.
#[inline]
fn times(w: Sample, f: Sample) -> Sample {
    Sample {
        value: w.value * f.value,
        d1: w.d1 * f.value + w.value * f.d1,
        d2: w.d2 * f.value + 2.0 * w.d1 * f.d1 + w.value * f.d2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::spectra::GermanLevel;
    use crate::track::synthesis::generate;

    #[test]
    fn rails_combine_levels_cross_level_alignment_and_gauge() {
        let n = 400;
        let mut rec = TrackRecord::on_grid(0.0, 0.25, n);
        rec.set(Channel::LevelLeft, vec![0.003; n]);
        rec.set(Channel::LevelRight, vec![0.001; n]);
        // Cross level present: it wins over the level difference.
        rec.set(Channel::CrossLevel, vec![0.004; n]);
        rec.set(Channel::AlignmentLeft, vec![-0.002; n]);
        rec.set(Channel::Gauge, vec![0.006; n]);
        let r = RailIrregularities::from_record(&rec, &RailOptions { taper_length: 0.0 }).unwrap();
        let s = r.eval(50.0);
        assert!((s.left.z.value - 0.004).abs() < 1e-15);
        assert!((s.right.z.value - 0.0).abs() < 1e-15);
        assert!((s.left.y.value - 0.001).abs() < 1e-15);
        assert!((s.right.y.value + 0.005).abs() < 1e-15);
        // Outside the record: zero.
        assert_eq!(r.eval(-1.0), RailSample::default());
        assert_eq!(r.eval(1000.0), RailSample::default());
    }

    #[test]
    fn rails_of_a_generated_track_reproduce_its_levels_and_derivatives() {
        let spectrum = Spectrum::German(GermanLevel::Low);
        let syn = SynthesisOptions {
            length: 500.0,
            dx: 0.25,
            band: Some(crate::track::filter::WavelengthBand {
                min: 3.0,
                max: 70.0,
            }),
            seed: 5,
            start: 100.0,
        };
        let rec = generate(&spectrum, &syn).unwrap();
        let r = RailIrregularities::from_record(&rec, &RailOptions::default()).unwrap();
        assert_eq!(r.domain(), (100.0, 600.0));
        let (ll, ar) = (
            rec.get(Channel::LevelLeft).unwrap(),
            rec.get(Channel::AlignmentRight).unwrap(),
        );
        // At the nodes, away from the tapers, the splines return the record exactly.
        for i in [200, 1000, 1700] {
            let s = r.eval(rec.distance()[i]);
            assert!((s.left.z.value - ll[i]).abs() < 1e-15);
            assert!((s.right.y.value - ar[i]).abs() < 1e-15);
        }
        // Derivatives agree with central differences of the evaluated input.
        let h = 1e-3;
        for s in [130.1, 350.37, 590.0] {
            let (a, b, c) = (r.eval(s - h), r.eval(s), r.eval(s + h));
            let d1 = (c.left.z.value - a.left.z.value) / (2.0 * h);
            let d2 = (c.left.z.value - 2.0 * b.left.z.value + a.left.z.value) / (h * h);
            assert!(
                (d1 - b.left.z.d1).abs() < 1e-7 * (1.0 + b.left.z.d1.abs()),
                "{s}"
            );
            assert!(
                (d2 - b.left.z.d2).abs() < 1e-4 * (1.0 + b.left.z.d2.abs()),
                "{s}: {d2} vs {}",
                b.left.z.d2
            );
        }
        // The taper makes the input C2 at the record ends: value, slope, curvature → 0.
        let end = r.eval(100.0 + 1e-9);
        assert!(end.left.z.value.abs() < 1e-12 && end.left.z.d1.abs() < 1e-9);
        assert!(end.left.z.d2.abs() < 1e-6);
        // Time derivatives at speed V.
        let v = 31.7;
        let st = r.eval_at_time(2.0, v, 300.0);
        let ss = r.eval(300.0 + 2.0 * v);
        assert_eq!(st.left.y.d1, v * ss.left.y.d1);
        assert_eq!(st.left.y.d2, v * v * ss.left.y.d2);
        let mut out = [RailSample::default(); 2];
        r.eval_wheelsets(2.0, v, &[300.0, 297.5], &mut out);
        assert_eq!(out[0], st);
        // One coordinate at a time gives the same numbers as all four (tapers and outside
        // the record included).
        for s in [
            50.0,
            100.0 + 1e-9,
            101.3,
            130.1,
            350.37,
            599.9,
            600.0,
            700.0,
        ] {
            let all = r.eval(s);
            assert_eq!(r.eval_one(s, false, false), all.left.y, "{s}");
            assert_eq!(r.eval_one(s, false, true), all.left.z, "{s}");
            assert_eq!(r.eval_one(s, true, false), all.right.y, "{s}");
            assert_eq!(r.eval_one(s, true, true), all.right.z, "{s}");
        }
    }

    #[test]
    fn track_sources_build_rails_or_report_where() {
        let src = TrackSource::Synthetic {
            spectrum: Spectrum::Fra(6),
            synthesis: SynthesisOptions {
                length: 300.0,
                dx: 0.25,
                band: None,
                seed: 1,
                start: 0.0,
            },
        };
        let r = src.rails(&RailOptions::default(), &Location::None).unwrap();
        assert_eq!(r.domain(), (0.0, 300.0));
        let bad = TrackSource::Synthetic {
            spectrum: Spectrum::Fra(6),
            synthesis: SynthesisOptions {
                length: 30.0,
                dx: 0.25,
                band: None,
                seed: 1,
                start: 0.0,
            },
        };
        let e = bad
            .rails(&RailOptions::default(), &Location::line("m.yaml", 7))
            .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("m.yaml:7:1: the record (30 m) is shorter"),
            "{e}"
        );
        let e = TrackSource::Record(PathBuf::from("/nonexistent/t.csv"))
            .rails(&RailOptions::default(), &Location::None)
            .unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn a_taper_longer_than_half_the_record_is_refused() {
        let rec = TrackRecord::on_grid(0.0, 1.0, 11).with(Channel::Gauge, vec![0.0; 11]);
        assert!(RailIrregularities::from_record(&rec, &RailOptions { taper_length: 6.0 }).is_err());
    }

    #[test]
    fn the_run_in_is_zero_before_one_after_and_c2_across_both_ends() {
        let r = RunIn {
            begin: 10.0,
            length: 50.0,
        };
        let f = Sample {
            value: 0.004,
            d1: 1e-3,
            d2: 1e-4,
        };
        assert_eq!(r.apply(9.0, f), Sample::ZERO);
        assert_eq!(r.apply(10.0, f), Sample::ZERO);
        assert_eq!(r.apply(60.0, f), f);
        assert_eq!(r.apply(75.0, f), f);
        // value, slope and curvature continuous at both ends (limits from inside)
        let h = 1e-6;
        for (s, w) in [(10.0 + h, 0.0), (60.0 - h, 1.0)] {
            let x = r.window(s);
            assert!((x.value - w).abs() < 1e-9, "{s}: {x:?}");
            assert!(x.d1.abs() < 1e-9 && x.d2.abs() < 1e-6, "{s}: {x:?}");
        }
        // the derivatives are those of the value (central differences in the middle)
        for s in [20.0, 35.0, 52.0] {
            let (a, b, c) = (r.window(s - 1e-4), r.window(s), r.window(s + 1e-4));
            assert!(((c.value - a.value) / 2e-4 - b.d1).abs() < 1e-8);
            assert!(((c.d1 - a.d1) / 2e-4 - b.d2).abs() < 1e-8);
        }
        // the product rule on a faded rail coordinate
        let p = r.apply(35.0, f);
        let w = r.window(35.0);
        assert!((p.value - w.value * f.value).abs() < 1e-15);
        assert!((p.d1 - (w.d1 * f.value + w.value * f.d1)).abs() < 1e-15);
    }
}
