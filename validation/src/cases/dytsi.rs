//! DYTSI's Cooperrider car (`models/cooperrider.yaml`, the vehicle of DYTSI's own input
//! files) checked two ways: its RSGEO contact table against physics, and the engine's
//! transient of the whole car against DYTSI's own output for the same run.
//!
//! DYTSI's RSGEO contact table (`validation/data/dytsi/RSGEO_1o40.dat`, the table of the
//! Cooperrider model) against physics: the interpretation of its columns
//! (`engine::contact::dytsi`, read by position as DYTSI does) is checked with quantities the
//! table does not state together.
//!
//! - `dytsi.rsgeo_table`, at the centred position y = 0:
//!   - rolling radius (column 7) against the nominal wheel radius r0 = 0.425 m of DYTSI's
//!     input (a worn or measured profile pair rolls within a millimetre of it);
//!   - lateral contact position (column 6) against DYTSI's half contact distance a = 0.75 m
//!     (within 10 mm: the contact lies on the tread);
//!   - the vertical components of both wheels' normal forces, 2 N0 cos δ (columns 2, 3, the
//!     other wheel being the mirror image), against the static axle load of DYTSI's
//!     Cooperrider masses, (m_c + 2 m_f + 4 m_w) g/4 with g = 9.81 m/s² (0.5 %);
//!   - Kalker's C11, C22, C23 (columns 8–10) against Kalker's table (the engine's
//!     `contact::kalker`, Kalker 1990 Table E.3) at the tabulated a/b, ν = 0.27 (DYTSI's shear
//!     modulus formula implies it): 3 %, the spread of the table's three digits and its
//!     interpolation in ν;
//!   - the penetration q0 (column 12) against Hertz's approach for the tabulated semi-axes and
//!     normal force (the engine's `contact::hertz`: the curvature ratio that gives the
//!     tabulated a/b, then δ = r_δ α² (A+B) with α from the major semi-axis), E = 2.1e11 Pa,
//!     ν = 0.27: 3 % (the table's material is not documented; ν from 0.25 to 0.3 moves
//!     E* by ±1.5 %).

//! - `dytsi.cooperrider_transient_40ms`: the 10 s transient at 40 m/s from DYTSI's starting
//!   values (`cooperrider_transient_40ms.xml`; leading wheelset 0.1 mm, third wheelset 8 mm to
//!   the left), run by the engine from `models/cooperrider.yaml` with the file's own
//!   integrator settings (BDF, rtol 1e-6, atol 1e-8, as DYTSI's input), against DYTSI's own
//!   output of that run (`cooperrider_transient_40ms_output.csv`, columns extracted from
//!   DYTSI's output file). For every body's lateral displacement and yaw: the largest
//!   difference over the run relative to DYTSI's peak, the dominant frequency (zero crossings
//!   from 1 s to 10 s, interpolated between samples) and the decay rate (the logarithm of the
//!   ratio of the largest amplitudes in 0–2 s and 8–10 s, over 8 s). Tolerances, set from the
//!   listed model differences: 5 % of the peak for the difference (the differences of
//!   `models/cooperrider.yaml`'s header — interpolation of the table by PCHIP against
//!   DYTSI's cubic splines, gravity, the normal direction δ ± φ and the gyroscopic roll
//!   moment — each change the creep forces by well under 1 %, and a phase drift of a few
//!   tenths of a per cent over the 18 cycles adds as much again); 1 % for the frequency; 10 %
//!   for the decay rate (a damping ratio near 0.06 moves by 10 % with a creep coefficient
//!   change of about that order, far above the listed differences).

use engine::contact::dytsi::RsgeoTable;
use engine::contact::hertz::{HertzTable, Material};
use engine::contact::kalker::KalkerTable;
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::{TextTable, data_path, repo_path};
use crate::signals::zero_crossings;

/// DYTSI's Cooperrider masses (CooperriderOrthogonalModel.cpp): car body, frame, wheelset [kg].
const MASSES: [f64; 3] = [44388.0, 2918.9, 1022.0];

/// Hertz approach for an ellipse with semi-axes `a` (rolling), `b` under `n`, by finding the
/// relative curvatures that give the ellipse.
fn hertz_approach(a: f64, b: f64, n: f64, mat: &Material) -> Result<f64, Error> {
    let table = HertzTable::global();
    let k = a.min(b) / a.max(b);
    // the major axis along y (a < b) means A > B: A = t, B = 1 − t with t ∈ [0.5, 1)
    let shape = |t: f64| {
        let (ac, bc) = if a < b { (t, 1.0 - t) } else { (1.0 - t, t) };
        table
            .shape(ac, bc)
            .map_err(|e| Error::Numerical(format!("Hertz shape: {e}")))
    };
    let (mut lo, mut hi) = (0.5, 1.0 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if shape(mid)?.ratio > k {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let s = shape(0.5 * (lo + hi))?;
    let alpha = a.max(b) / s.m;
    // α³ = 3N/(4E*(A+B)) fixes the curvature sum; δ = r_δ α² (A+B)
    let sum = 3.0 * n / (4.0 * mat.contact_modulus() * alpha.powi(3));
    Ok(s.r_delta * alpha * alpha * sum)
}

fn rsgeo_table() -> Result<Outcome, Error> {
    let t = RsgeoTable::read(&data_path("dytsi/RSGEO_1o40.dat"))?;
    let i0 =
        t.y.iter()
            .position(|y| y.abs() < 0.5 * t.step)
            .ok_or_else(|| Error::Numerical("no row at y = 0".into()))?;
    let g = 9.81;
    let axle_load = (MASSES[0] + 2.0 * MASSES[1] + 4.0 * MASSES[2]) * g / 4.0;
    let nu = 0.27;
    let kalker = KalkerTable::new(nu).coefficients(t.semi_a[i0], t.semi_b[i0]);
    let mat = Material::new(2.1e11, nu).map_err(|e| Error::Numerical(e.0))?;
    let approach = hertz_approach(t.semi_a[i0], t.semi_b[i0], t.normal[i0], &mat)?;
    let checks = vec![
        Check::new(
            "rolling radius at y = 0 vs r0 of DYTSI's input",
            t.radius[i0],
            0.425,
            Tolerance::Absolute(1e-3),
            "m",
        ),
        Check::new(
            "lateral contact position at y = 0 vs a = 0.75 m",
            t.arm[i0],
            0.75,
            Tolerance::Absolute(0.01),
            "m",
        ),
        Check::new(
            "2 N0 cos δ at y = 0 vs static axle load of DYTSI's masses",
            2.0 * t.normal[i0] * t.gamma[i0].cos(),
            axle_load,
            Tolerance::Relative(0.005),
            "N",
        ),
        Check::new(
            "C11 at y = 0 vs Kalker's table at the tabulated a/b, ν = 0.27",
            t.c11[i0],
            kalker.c11,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "C22 at y = 0 vs Kalker's table",
            t.c22[i0],
            kalker.c22,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "C23 at y = 0 vs Kalker's table",
            t.c23[i0],
            kalker.c23,
            Tolerance::Relative(0.03),
            "-",
        ),
        Check::new(
            "penetration at y = 0 vs Hertz approach of the tabulated ellipse and load",
            t.penetration[i0],
            approach,
            Tolerance::Relative(0.03),
            "m",
        ),
    ];
    Ok(Outcome::from(checks).with_note(format!(
        "table y = {} … {} m in {} m steps; a/b = {:.4} at y = 0",
        t.y[0],
        t.y[t.y.len() - 1],
        t.step,
        t.semi_a[i0] / t.semi_b[i0]
    )))
}

/// The bodies of the Cooperrider car, as the model names them, in DYTSI's order (car body,
/// leading and trailing bogie frame, wheelsets of the leading bogie, of the trailing one).
const BODIES: [&str; 7] = [
    "carbody",
    "front.frame",
    "rear.frame",
    "front.ws1",
    "front.ws2",
    "rear.ws1",
    "rear.ws2",
];

/// The dominant frequency of a decaying oscillation about zero: its zero crossings from 1 s
/// on, located by linear interpolation between samples [Hz].
fn crossing_frequency(t: &[f64], x: &[f64]) -> f64 {
    let from = t.iter().position(|&t| t >= 1.0).unwrap_or(t.len());
    let crossings = zero_crossings(&t[from..], &x[from..]);
    match (crossings.first(), crossings.last()) {
        (Some(a), Some(b)) if crossings.len() > 2 => (crossings.len() - 1) as f64 / (2.0 * (b - a)),
        _ => f64::NAN,
    }
}

/// The decay rate [1/s]: the logarithm of the ratio of the largest amplitudes in 0–2 s and
/// in 8–10 s, over the 8 s between the two windows.
fn decay_rate(t: &[f64], x: &[f64]) -> f64 {
    let peak = |a: f64, b: f64| {
        t.iter()
            .zip(x)
            .filter(|(t, _)| (a..=b).contains(*t))
            .map(|(_, x)| x.abs())
            .fold(0.0, f64::max)
    };
    (peak(0.0, 2.0) / peak(8.0, 10.0)).ln() / 8.0
}

fn cooperrider_transient() -> Result<Outcome, Error> {
    use engine::simulate::{sample, start_state};
    use solvers::Settings;
    let numerical = |m: String| Error::Numerical(m);
    let dytsi = TextTable::read("dytsi/cooperrider_transient_40ms_output.csv")?;
    let column = |name: &str| -> Result<Vec<f64>, Error> {
        let c = dytsi.column(name)?;
        dytsi
            .rows
            .iter()
            .map(|(line, f)| {
                f[c].parse::<f64>()
                    .map_err(|e| numerical(format!("{}:{line}: {name}: {e}", dytsi.path.display())))
            })
            .collect()
    };
    let times = column("t_s")?;
    let times: Vec<f64> = times.into_iter().filter(|t| *t <= 10.0 + 1e-9).collect();
    let spec = engine::load::load_model(&repo_path("models/cooperrider.yaml"))?;
    let model = engine::compile::compile(&spec)?;
    let (y0, _) = start_state(&model)?;
    let settings = Settings {
        rtol: model.settings.rtol,
        atol: model.settings.atol,
        ..Settings::default()
    };
    let run = sample(&model, &y0, &times, model.settings.method, &settings)
        .map_err(|f| numerical(format!("the Cooperrider transient stopped: {f:?}")))?;
    let mut checks = Vec::new();
    for body in BODIES {
        for (coord, dytsi_name, unit) in [("y", "y_m", "m"), ("yaw", "yaw_rad", "rad")] {
            let name = format!("{body}.{coord}");
            let i = model
                .dofs
                .iter()
                .position(|d| d.name == name)
                .ok_or_else(|| numerical(format!("no coordinate {name} in the model")))?;
            let e: Vec<f64> = run.states.iter().map(|s| s[i]).collect();
            let d = column(&format!("{body}.{dytsi_name}"))?;
            let d = &d[..e.len()];
            let peak = d.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let diff = e
                .iter()
                .zip(d)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            checks.push(
                Check::new(
                    format!("{name}: largest difference over 10 s / DYTSI's peak"),
                    diff / peak,
                    0.0,
                    Tolerance::Limits {
                        lower: 0.0,
                        upper: 0.05,
                    },
                    "-",
                )
                .with_note(format!(
                    "DYTSI's peak {peak:.4e} {unit}, the engine's {:.4e} {unit}",
                    e.iter().map(|v| v.abs()).fold(0.0, f64::max)
                )),
            );
            checks.push(Check::new(
                format!("{name}: dominant frequency"),
                crossing_frequency(&run.times, &e),
                crossing_frequency(&run.times, d),
                Tolerance::Relative(0.01),
                "Hz",
            ));
            checks.push(Check::new(
                format!("{name}: decay rate"),
                decay_rate(&run.times, &e),
                decay_rate(&run.times, d),
                Tolerance::Relative(0.10),
                "1/s",
            ));
        }
    }
    Ok(Outcome::from(checks).with_note(format!(
        "{} samples every 0.01 s; the engine's run: {} steps, {} rejected",
        run.times.len(),
        run.stats.steps,
        run.stats.rejected_steps
    )))
}

pub fn cases() -> Vec<Case> {
    vec![
        Case::new(
            "dytsi.cooperrider_transient_40ms",
            "DYTSI's Cooperrider transient at 40 m/s: every body's lateral displacement and yaw \
             against DYTSI's own output",
            "DYTSI (daniele-bigoni/dytsi 8c3d600, LGPL-3.0): inputTransient-Cooperrider.xml \
             and DYTSI's output of that run (validation/data/dytsi/)",
            cooperrider_transient,
        ),
        Case::new(
            "dytsi.rsgeo_table",
            "DYTSI's RSGEO contact table 1o40: columns against physics at y = 0",
            "DYTSI (daniele-bigoni/dytsi 8c3d600, LGPL-3.0) input/RSGEO/1o40/RSGEO.dat and \
         inputTransient-Cooperrider.xml (validation/data/dytsi/); Kalker (1990) Table E.3; \
         Hertz (Johnson 1985, ch. 4)",
            rsgeo_table,
        ),
    ]
}
