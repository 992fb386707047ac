//! Touati et al. 2018 (Touati, Lamdouar & Bouyahyaoui 2018, IJMET 9(7); `docs/sources.md`
//! \[Touati 2018\]): its published results beside the engine's.
//!
//! - `touati2018.table2.no_roll`, `touati2018.table2.roll`: Table 2, the equivalent conicity of S1002 on
//!   54E1 (1:20, gauge 1435 mm, flange backs 1360 mm, r0 = 0.445 m), from the engine's contact
//!   table (−15…15 mm every 0.1 mm) by the integration method, without and with wheelset roll
//!   (the paper does not say which it used). Tolerance: the EN 15302 Annex F acceptance
//!   band ±min(0.05, 0.5·tan γe) around the paper's value — the standard's criterion for a
//!   conicity calculation against a reference, applied here to the paper's values. The
//!   differences and their explanation are in `validation/contact_geometry.md` §3.
//!
//! - `touati2018.section2.single_wheelset`: the paper's section-2 experiment (figures 19–20), the
//!   wheelset of Table 1 on S1002/54E1 released from 5 mm on a perfect track. The paper gives
//!   no numbers, only its two findings, which are checked: without creep forces
//!   (`models/examples/wheelset_no_creep.yaml`) the motion is a sustained oscillation — nothing
//!   dissipates energy, so each lateral peak equals the first (relative 1e-4, the integration
//!   allowance at rtol 1e-9 over two periods) and the two half-periods are equal. The troughs
//!   are 0.2 % shallower than the peaks: the free yaw drifts by the spin's gyroscopic moment
//!   (−Iyy Ω φ̇); with the spin inertia divided by 10⁶ the first trough mirrors the release
//!   (relative 1e-4), which is checked too. With Kalker's creep forces
//!   (`models/examples/wheelset.yaml`) the run ends in a derailment event (wheel lift-off or
//!   Y/Q above Nadal's limit).
//!
//! - `touati2018.corail.psd_peaks` (slow): `models/corail.yaml` run over its 1750 m at 114 km/h and
//!   post-processed by its own `analysis:` section; the strongest PSD peak of the wheelset
//!   lateral, bogie lateral, bogie vertical and car-body vertical accelerations against the
//!   paper's measurement (section 4: 4.93, 4.67, 4.78, 1.26 Hz), with the paper's model values
//!   (4.38, 4.30, 4.30, 1.10 Hz) in the notes. Tolerance ±15 %: the paper's own model lies 6–13 %
//!   from its measurement, and this model runs on substitute Y 32 data and a synthetic track
//!   (see the model file), so closer agreement would be chance. A failure here is a finding
//!   to report, not to tune away.

use engine::contact::conicity::{ConicityMethod, en15302_tolerance, equivalent_conicity};
use engine::contact::geometry::{ContactGeometry, ContactSetup};
use engine::contact::table::{ContactTable, LateralGrid};
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::numeric_table;

const SOURCE: &str = "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7):944–956, Table 2 \
     (validation/data/seed/table2_conicity.csv); tolerance of EN 15302 Annex F";

fn table2(roll: bool) -> Result<Outcome, Error> {
    let t = numeric_table("seed/table2_conicity.csv")?;
    // mm on file, m inside
    let amps: Vec<f64> = t
        .column_named("amplitude_mm")?
        .iter()
        .map(|a| a * 1e-3)
        .collect();
    let paper = t.column_named("tan_gamma_e")?;
    // Touati et al. 2018, Table 1 and §2: S1002 on 54E1, rails 1:20, gauge 1435 mm, r0 = 0.445 m; flange-back
    // spacing 1360 mm (EN 13715 / the wheelset standard).
    let mut setup = ContactSetup::s1002_on_54e1_1in20();
    setup.roll = roll;
    let g = ContactGeometry::new(&setup)?;
    let table = ContactTable::compute(&g, &LateralGrid::new(-0.015, 0.015, 1e-4)?)?;
    let ours = equivalent_conicity(&table.delta_r_function()?, &amps, ConicityMethod::Harmonic)?;
    let checks = amps
        .iter()
        .zip(&paper)
        .zip(&ours)
        .map(|((a, s), p)| {
            Check::new(
                format!("tan γe at ŷ = {:.1} mm", a * 1e3),
                p.tan_gamma_e,
                *s,
                Tolerance::Absolute(en15302_tolerance(*s)),
                "-",
            )
        })
        .collect::<Vec<_>>();
    // the largest relative difference on the tread (below 5 mm) and in flange-root contact
    let largest = |tread: bool| {
        checks
            .iter()
            .zip(&amps)
            .filter(|(_, a)| (**a < 5e-3) == tread)
            .map(|(c, a)| ((c.value - c.reference) / c.reference, a * 1e3))
            .max_by(|x, y| x.0.abs().total_cmp(&y.0.abs()))
            .map_or_else(String::new, |(d, a)| {
                format!("{:+.1} % at {a:.1} mm", 100.0 * d)
            })
    };
    let spread = format!(
        "largest relative difference: {} below 5 mm, {} from 5 mm on (flange-root contact); \
         explained in validation/contact_geometry.md §3",
        largest(true),
        largest(false)
    );
    let roll_text = if roll {
        "with wheelset roll (the engine's default for dynamics)"
    } else {
        "without wheelset roll (as the EN 15302 Annex E references)"
    };
    Ok(Outcome::from(checks)
        .with_note(format!(
            "built-in S1002 (EN 13715) and 54E1 (EN 13674-1, variant A), gauge at 14 mm, {roll_text}"
        ))
        .with_note(spread))
}

/// The name of the measured value among a PSD reference's `values` (models/corail.yaml).
const MEASUREMENT: &str = "measurement (Touati et al. 2018)";

const PSD_SOURCE: &str = "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7):944–956, \
     section 4 (figures 28–32): PSD peaks of the measured and simulated accelerations";

fn corail_psd_peaks() -> Result<Outcome, Error> {
    let spec = engine::load::load_model(&crate::data::repo_path("models/corail.yaml"))?;
    let model = engine::compile::compile(&spec)?;
    let dir = std::env::temp_dir().join(format!("engine-validate-corail-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::io(format!("creating {}", dir.display()), e))?;
    let opts = engine::simulate::RunOptions {
        out_dir: dir.clone(),
        duration: None,
        method: None,
        rtol: None,
        atol: None,
        progress: false,
        interrupt: None,
    };
    let run = engine::simulate::run(&model, &opts)?;
    let pp = engine::postprocess::post_process(
        &model,
        engine::postprocess::RunEnd::Completed(&run),
        &dir,
        None,
    )?
    .ok_or_else(|| Error::Numerical("models/corail.yaml has no analysis section".to_string()))?;
    let _ = std::fs::remove_dir_all(&dir);
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    for r in &pp.results.references {
        let value = r.model_hz.unwrap_or(f64::NAN);
        for (name, v) in &r.values {
            if name == MEASUREMENT {
                checks.push(Check::new(
                    format!("{} PSD peak vs measurement (Touati et al. 2018)", r.label),
                    value,
                    *v,
                    Tolerance::Relative(0.15),
                    "Hz",
                ));
            } else {
                notes.push(format!(
                    "{}: {} Hz here, {name} {v} Hz ({:+.1} %)",
                    r.label,
                    crate::case::format_number(value),
                    100.0 * (value - v) / v
                ));
            }
        }
    }
    let mut out = Outcome::from(checks).with_note(format!(
        "{:.1} s simulated in {:.1} s of integration ({} steps); synthetic German-low track and \
         MBV1 substitute suspension (models/corail.yaml)",
        run.simulated_time, run.stats.wall_time_s, run.stats.steps
    ));
    for n in notes {
        out = out.with_note(n);
    }
    Ok(out)
}

const SECTION2_SOURCE: &str = "Touati, Lamdouar & Bouyahyaoui (2018), IJMET 9(7):944–956, \
     section 2 (figures 19–20): released from 5 mm, the wheelset moves sinusoidally without \
     creep forces and may derail with them";

/// Local extrema (time, value) of a sampled signal.
fn extrema(t: &[f64], x: &[f64]) -> Vec<(f64, f64)> {
    (1..x.len().saturating_sub(1))
        .filter(|&k| (x[k] - x[k - 1]) * (x[k + 1] - x[k]) < 0.0)
        .map(|k| (t[k], x[k]))
        .collect()
}

fn single_wheelset() -> Result<Outcome, Error> {
    use engine::simulate::{sample, start_state};
    use solvers::{FailureKind, Method, Settings};
    let numerical = |m: String| Error::Numerical(m);
    let load_spec = |rel: &str| engine::load::load_model(&crate::data::repo_path(rel));
    let settings = Settings {
        rtol: 1e-9,
        atol: 1e-12,
        ..Settings::default()
    };
    let times: Vec<f64> = (0..=6000).map(|k| f64::from(k) * 1e-3).collect();

    // without creep forces: a sustained oscillation
    let no_creep = load_spec("models/examples/wheelset_no_creep.yaml")?;
    let m = engine::compile::compile(&no_creep)?;
    let (y0, _) = start_state(&m)?;
    let iy = (0..m.ndof())
        .find(|&i| m.dofs[i].name == "ws.y")
        .ok_or_else(|| numerical("no ws.y in the wheelset model".into()))?;
    let s = sample(&m, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the run without creep stopped: {f:?}")))?;
    let y: Vec<f64> = s.states.iter().map(|x| x[iy]).collect();
    let ext = extrema(&s.times, &y);
    let maxima: Vec<(f64, f64)> = ext.iter().copied().filter(|e| e.1 > 0.0).collect();
    let minima: Vec<(f64, f64)> = ext.iter().copied().filter(|e| e.1 < 0.0).collect();
    if maxima.len() < 2 || minima.len() < 2 {
        return Err(numerical(format!(
            "{} maxima and {} minima of ws.y in 6 s",
            maxima.len(),
            minima.len()
        )));
    }
    let y_start = y0[iy];
    let mut checks = vec![
        Check::new(
            "no creep: last lateral peak vs the 5 mm release",
            maxima[maxima.len() - 1].1,
            y_start,
            Tolerance::Relative(1e-4),
            "m",
        )
        .with_note(format!(
            "peaks at {}",
            maxima
                .iter()
                .map(|(t, v)| format!("{:.3} s: {:.5} mm", t, v * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        Check::new(
            "no creep: second trough vs the first",
            minima[1].1,
            minima[0].1,
            Tolerance::Relative(1e-4),
            "m",
        ),
        Check::new(
            "no creep: period trough to trough vs peak to peak",
            minima[1].0 - minima[0].0,
            maxima[1].0 - maxima[0].0,
            Tolerance::Absolute(2e-3),
            "s",
        )
        .with_note("sampled every 1 ms: the extrema are located to ±1 ms"),
    ];

    // The troughs fall short of −5 mm by 0.2 %: the spinning wheelset's yaw is free (no creep
    // forces hold it) and the roll rate drives it through the gyroscopic moment,
    // Izz ψ̈ = −Iyy Ω φ̇, so released with ψ̇ = 0 at the 5 mm roll φ0 it drifts at
    // Iyy Ω (φ0 − φ)/Izz on average. With the spin inertia made negligible the drift and the
    // asymmetry vanish: the first trough mirrors the release.
    let trough = minima[0].1;
    let yaw_at_trough = (0..m.ndof())
        .find(|&i| m.dofs[i].name == "ws.yaw")
        .and_then(|iz| {
            let k = s.times.iter().position(|t| *t == minima[0].0)?;
            Some(s.states[k][iz])
        })
        .unwrap_or(f64::NAN);
    let mut spec = no_creep;
    spec.set_parameter("Iwy", "84e-6")?;
    let m_spinless = engine::compile::compile(&spec)?;
    let s = sample(&m_spinless, &y0, &times, Method::Bdf, &settings)
        .map_err(|f| numerical(format!("the run without spin inertia stopped: {f:?}")))?;
    let y: Vec<f64> = s.states.iter().map(|x| x[iy]).collect();
    let first_trough = extrema(&s.times, &y)
        .into_iter()
        .find(|e| e.1 < 0.0)
        .ok_or_else(|| numerical("no trough of ws.y without spin inertia".into()))?;
    checks.push(
        Check::new(
            "no creep, spin inertia ÷10⁶: first trough vs the 5 mm release, mirrored",
            first_trough.1,
            -y_start,
            Tolerance::Relative(1e-4),
            "m",
        )
        .with_note(format!(
            "with the paper's Iyy = 84 kg m² the first trough is {:.5} mm: the free yaw \
             drifts by the gyroscopic moment −Iyy Ω φ̇ ({:.2} mrad at the trough)",
            trough * 1e3,
            yaw_at_trough * 1e3
        )),
    );

    // with Kalker's creep forces: the run ends in a derailment event
    let m = engine::compile::compile(&load_spec("models/examples/wheelset.yaml")?)?;
    let (y0, _) = start_state(&m)?;
    let (stopped, note) = match sample(&m, &y0, &times, Method::Bdf, &settings) {
        Ok(_) => (0.0, "ran 6 s without an event".to_string()),
        Err(f) => match &f.kind {
            FailureKind::Stopped(why)
                if why.contains("lift-off") || why.contains("derailment quotient") =>
            {
                (1.0, format!("stopped at t = {:.3} s: {why}", f.t))
            }
            other => (
                0.0,
                format!("ended at t = {:.3} s otherwise: {other:?}", f.t),
            ),
        },
    };
    checks.push(
        Check::new(
            "with creep: the run ends in a derailment event (1 = yes)",
            stopped,
            1.0,
            Tolerance::Absolute(0.0),
            "-",
        )
        .with_note(note),
    );
    Ok(Outcome::from(checks).with_note(
        "the paper gives its figures without numbers; the amplitudes and periods are the \
         engine's own (the no-creep peaks alternate 5.000 and −4.989 mm: the gyroscopic yaw \
         drift, see the check without spin inertia)",
    ))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "touati2018.corail.psd_peaks",
            "Touati et al. 2018, section 4: PSD peaks of the Corail's accelerations at 114 km/h",
            PSD_SOURCE,
            corail_psd_peaks,
        ),
        Case::new(
            "touati2018.section2.single_wheelset",
            "Touati et al. 2018, section 2: the single wheelset released from 5 mm, without and with creep forces",
            SECTION2_SOURCE,
            single_wheelset,
        ),
        Case::new(
            "touati2018.table2.no_roll",
            "Touati et al. 2018, Table 2: S1002 on 54E1 1:20, equivalent conicity, no wheelset roll",
            SOURCE,
            || table2(false),
        ),
        Case::new(
            "touati2018.table2.roll",
            "Touati et al. 2018, Table 2: S1002 on 54E1 1:20, equivalent conicity, with wheelset roll",
            SOURCE,
            || table2(true),
        ),
    ]
}
