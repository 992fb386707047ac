//! The `track:` section: rail irregularities from a record file or a spectrum, registered as
//! inputs of the model's graph. A model without a track runs on a perfect track.

use std::path::Path;
use std::sync::Arc;

use crate::diag::{Error, fmt_value};
use crate::expr::Graph;
use crate::mechanics::track_input::TrackNodes;
use crate::spec::{Spec, TrackSourceSpec};
use crate::track::filter::WavelengthBand;
use crate::track::rails::{RailOptions, RunIn, TrackSource};
use crate::track::spectra::{SPECTRUM_NAMES, Spectrum, TableSpectrum};
use crate::track::synthesis::SynthesisOptions;

use super::scope::Scopes;

/// Most samples of a synthetic track: 10⁷ (2500 km at the default 0.25 m). The synthesis
/// holds each channel and its spectrum in memory (about 16 bytes a sample each, several
/// channels), so a length or step typed in the wrong unit is refused before it is allocated.
const MAX_TRACK_SAMPLES: f64 = 1e7;

/// Build the track inputs of a model.
pub(super) fn build(
    spec: &Spec,
    scopes: &Scopes,
    model_dir: &Path,
    speed: f64,
    g: &mut Graph,
) -> Result<TrackNodes, Error> {
    let Some(t) = &spec.track else {
        return Ok(TrackNodes::perfect(speed));
    };
    // the rails are read at s = s0 + V t: a vehicle at rest would sit on one spot of them
    if !(speed > 0.0 && speed.is_finite()) {
        return Err(Error::input(
            t.loc.clone(),
            format!("a track needs a positive running speed (`speed:` is {speed} m/s)"),
        ));
    }
    let root = scopes.root();
    let path = |p: &str| {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            model_dir.join(p)
        }
    };
    let source = match &t.source {
        TrackSourceSpec::Record(p) => TrackSource::Record(path(&p.value)),
        TrackSourceSpec::Spectrum {
            name,
            table,
            seed,
            length,
            dx,
            band,
        } => {
            let spectrum = match (name, table) {
                (Some(n), _) => Spectrum::named(&n.value).ok_or_else(|| {
                    Error::input(
                        n.loc.clone(),
                        format!("unknown spectrum '{}' (known: {SPECTRUM_NAMES})", n.value),
                    )
                })?,
                (None, Some(f)) => Spectrum::Table(Box::new(TableSpectrum::read(&path(&f.value))?)),
                (None, None) => unreachable!("the loader requires a spectrum"),
            };
            let positive = |e: Option<&crate::spec::ExprSrc>, what: &str| -> Result<f64, Error> {
                let Some(e) = e else {
                    return Err(Error::input(
                        t.loc.clone(),
                        format!("a synthetic track needs '{what}'"),
                    ));
                };
                let v = scopes.eval(root, e)?;
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Error::input(
                        e.loc.clone(),
                        format!("{what} must be positive (found {v})"),
                    ));
                }
                Ok(v)
            };
            let seed_v = match seed {
                None => 1.0,
                Some(e) => scopes.eval(root, e)?,
            };
            if !(seed_v >= 0.0 && seed_v.fract() == 0.0 && seed_v < 2f64.powi(53)) {
                let loc = seed.as_ref().map_or(t.loc.clone(), |e| e.loc.clone());
                return Err(Error::input(
                    loc,
                    format!("seed must be a non-negative integer (found {seed_v})"),
                ));
            }
            let band = match band {
                None => None,
                Some(b) => {
                    let lo = scopes.eval(root, &b.value[0])?;
                    let hi = scopes.eval(root, &b.value[1])?;
                    Some(WavelengthBand::new(lo, hi).map_err(|m| Error::input(b.loc.clone(), m))?)
                }
            };
            let length_v = positive(length.as_ref(), "length")?;
            let dx_v = dx.as_ref().map_or(Ok(0.25), |e| positive(Some(e), "dx"))?;
            let samples = length_v / dx_v;
            if !(samples <= MAX_TRACK_SAMPLES) {
                let at = length.as_ref().map_or(t.loc.clone(), |e| e.loc.clone());
                return Err(Error::input(
                    at,
                    format!(
                        "a synthetic track of length {} m at dx {} m has {} samples; at most {MAX_TRACK_SAMPLES:.0e} are allowed (are the units metres?)",
                        fmt_value(length_v),
                        fmt_value(dx_v),
                        fmt_value(samples.round())
                    ),
                ));
            }
            TrackSource::Synthetic {
                spectrum,
                synthesis: SynthesisOptions {
                    length: length_v,
                    dx: dx_v,
                    band,
                    seed: seed_v as u64,
                    start: 0.0,
                },
            }
        }
    };
    let taper = match &t.taper {
        None => RailOptions::default().taper_length,
        Some(e) => scopes.eval(root, e)?,
    };
    let rails = source.rails(
        &RailOptions {
            taper_length: taper,
        },
        &t.loc,
    )?;
    let start = match &t.start {
        None => 0.0,
        Some(e) => scopes.eval(root, e)?,
    };
    let half_base = match &t.half_base {
        None => 0.75,
        Some(e) => {
            let v = scopes.eval(root, e)?;
            if !(v > 0.0) {
                return Err(Error::input(e.loc.clone(), "half_base must be positive"));
            }
            v
        }
    };
    let run_in = match &t.run_in {
        None => RunIn::DEFAULT_LENGTH,
        Some(e) => {
            let v = scopes.eval(root, e)?;
            if !(v >= 0.0 && v.is_finite()) {
                return Err(Error::input(
                    e.loc.clone(),
                    format!(
                        "run_in must be a non-negative length in m (found {v}; 0 starts on the irregular track)"
                    ),
                ));
            }
            v
        }
    };
    Ok(TrackNodes::new(
        g,
        &Arc::new(rails),
        start,
        speed,
        half_base,
        run_in,
    ))
}
