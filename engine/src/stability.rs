//! Linear stability of a compiled model: linearisation at the static equilibrium, eigen-modes,
//! the linear critical speed from a speed sweep, and a nonlinear critical speed from a run
//! stepped down in speed.
//!
//! What it does:
//! - [`linearise`]: the static equilibrium at t = 0 (Newton, [`crate::simulate`]) and the
//!   state matrix A = ∂f/∂y of the first-order system y' = f(t, y), y = [q, v, w], evaluated
//!   from the model's Jacobian tape — the exact symbolic derivatives, not finite differences;
//! - [`modes_of`]: eigenvalues and mode shapes of A with the coordinates named from the DOF
//!   table (`ws.y`, `ws.yaw`; [`crate::analysis::modes`]);
//! - [`speed_scan`]: recompiles the model at each speed of a sweep (the running speed enters
//!   the contact creepages, the wheelset spin and the track inputs as constants of the graph),
//!   linearises, and finds the linear critical speed — the least-damped oscillatory mode
//!   crossing zero damping — by bracketing and bisection
//!   ([`crate::analysis::modes::critical_speed_scan`]), with its frequency (hunting);
//! - [`stepped_ramp`]: the nonlinear critical speed — starting above the linear critical
//!   speed with a lateral disturbance, the model runs at decreasing speeds, each step starting
//!   from the last state of the previous one, and the speed where the limit-cycle amplitude
//!   collapses is reported.
//!
//! What it does not do: linearise about a limit cycle or a curving equilibrium; the track
//! inputs (irregularities) are evaluated at t = 0 and enter as constants, so the modes are
//! those of the vehicle on the design track.
//!
//! Definitions (NOTATION.md, "Linearisation"): for an eigenvalue λ = σ + iω of A, the
//! natural frequency |λ|/2π, the damped frequency ω/2π and the damping ratio ζ = −σ/|λ|
//! (Meirovitch, *Fundamentals of Vibrations*, §7; Wickens, *Fundamentals of Rail Vehicle
//! Dynamics*, ch. 4 for the railway use).

use std::fmt::Write as _;

use faer::Mat;

use crate::analysis::modes::{
    Mode, ScanOptions, ScanPoint, StabilityScan, critical_speed_scan, least_damped,
    modes_over_first, nearest_in_frequency,
};
use crate::diag::{Error, Location};
use crate::model::Model;
use crate::spec::{ExprSrc, Spec};

/// A model linearised at a state.
#[derive(Debug, Clone)]
pub struct Linearisation {
    /// Running speed of the model [m/s].
    pub speed: f64,
    /// The state where A is evaluated (the static equilibrium).
    pub state: Vec<f64>,
    /// Newton iterations of the static equilibrium.
    pub iterations: usize,
    /// The dense state matrix A = ∂f/∂y, without the states of stuck friction (substituted
    /// out: [`eliminate_stuck_states`]); with other element states, ordered as [positions,
    /// element states, velocities].
    pub a: Mat<f64>,
    /// The names used for mode shapes: the DOF names when the state is [q; q̇]; the positions'
    /// and element states' names, in the order of `a`, when elements add states.
    pub names: Vec<String>,
}

/// The dense Jacobian ∂f/∂y of the model's right-hand side at (t, y), from its Jacobian tape.
pub fn jacobian_dense(model: &Model, t: f64, y: &[f64]) -> Mat<f64> {
    let n = model.nstates();
    let p = &model.jac_pattern;
    let mut values = vec![0.0; p.row_idx.len()];
    let mut data = model.data();
    model.eval_jacobian(&mut data, t, y, &mut values);
    let mut a = Mat::<f64>::zeros(n, n);
    for c in 0..n {
        for k in p.col_ptr[c]..p.col_ptr[c + 1] {
            a[(p.row_idx[k], c)] += values[k];
        }
    }
    a
}

/// Linearise `model` at its static equilibrium (t = 0, all velocities zero).
pub fn linearise(model: &Model) -> Result<Linearisation, Error> {
    if model.nstates() == 0 {
        return Err(Error::Numerical(
            "the model has no degrees of freedom to linearise".into(),
        ));
    }
    let eq = crate::simulate::static_equilibrium(model)?;
    let a = jacobian_dense(model, 0.0, &eq.state);
    let (a, names) = eliminate_stuck_states(model, a);
    Ok(Linearisation {
        speed: model.speed,
        state: eq.state,
        iterations: eq.iterations,
        a,
        names,
    })
}

/// Remove the internal states that a linearisation at rest turns into pure integrators of
/// the velocities (the force of a stuck friction element: at rest `dF/dt = k_s v`).
///
/// Such a state `w` with `ẇ = G q̇` equals `G q` plus a constant, so substituting it adds
/// `(∂f/∂w) G` to the position columns and drops `w`: the same motions, without the zero
/// eigenvalue per state whose cluster would otherwise blur the eigenvalues near zero. States
/// the equilibrium settles (series dampers, air-spring reservoirs) stay.
fn eliminate_stuck_states(model: &Model, mut a: Mat<f64>) -> (Mat<f64>, Vec<String>) {
    let n = model.ndof();
    let ns = model.nstates();
    let integrator = |s: usize| {
        model.internal[s - 2 * n].held_at_rest && (0..n).chain(2 * n..ns).all(|j| a[(s, j)] == 0.0)
    };
    let removed: Vec<usize> = (2 * n..ns).filter(|&s| integrator(s)).collect();
    for &s in &removed {
        let g: Vec<f64> = (0..n).map(|j| a[(s, n + j)]).collect();
        for r in 0..ns {
            let c = a[(r, s)];
            if c != 0.0 {
                for (j, gj) in g.iter().enumerate() {
                    a[(r, j)] += c * gj;
                }
            }
        }
    }
    let kept: Vec<usize> = (0..ns).filter(|i| !removed.contains(i)).collect();
    let reduced = if removed.is_empty() {
        a
    } else {
        Mat::<f64>::from_fn(kept.len(), kept.len(), |i, j| a[(kept[i], kept[j])])
    };
    if kept.len() == 2 * n {
        return (reduced, model.dofs.iter().map(|d| d.name.clone()).collect());
    }
    order_for_shapes(model, &reduced, &kept)
}

/// With element states left (series dampers, air-spring reservoirs), the state matrix
/// reordered as [positions, element states, velocities], with names for the first two: the
/// mode shapes then compare displacements (m, rad) with element deflections (m), not with
/// velocities, whose size grows with the frequency.
fn order_for_shapes(model: &Model, a: &Mat<f64>, states: &[usize]) -> (Mat<f64>, Vec<String>) {
    let n = model.ndof();
    let order: Vec<usize> = (0..states.len())
        .filter(|&k| states[k] < n)
        .chain((0..states.len()).filter(|&k| states[k] >= 2 * n))
        .chain((0..states.len()).filter(|&k| (n..2 * n).contains(&states[k])))
        .collect();
    let m = Mat::<f64>::from_fn(order.len(), order.len(), |i, j| a[(order[i], order[j])]);
    let names = order
        .iter()
        .take_while(|&&k| !(n..2 * n).contains(&states[k]))
        .map(|&k| model.state_name(states[k]))
        .collect();
    (m, names)
}

/// The linear modes of a model at its running speed, on the ideal tangent track.
#[derive(Debug, Clone)]
pub struct LinearModes {
    pub lin: Linearisation,
    pub modes: Vec<Mode>,
    /// Whether the model's track irregularities were left out (it has a `track:` section).
    pub without_track: bool,
}

/// Linearise `model` at its static equilibrium on the ideal tangent track and compute its
/// modes. The track's irregularities would move the equilibrium off centre, so a model with
/// a `track:` section is linearised as [`Model::on_ideal_track`], not compiled again.
pub fn linear_modes(model: &Model) -> Result<LinearModes, Error> {
    let ideal = model.on_ideal_track();
    let lin = linearise(ideal.as_ref().unwrap_or(model))?;
    let modes = modes_of(&lin)?;
    Ok(LinearModes {
        lin,
        modes,
        without_track: ideal.is_some(),
    })
}

/// The eigen-modes of a linearisation, sorted by natural frequency.
pub fn modes_of(lin: &Linearisation) -> Result<Vec<Mode>, Error> {
    modes_over_first(lin.a.as_ref(), &lin.names)
}

/// A CSV cell, quoted when it holds a comma, a quote or a line break.
pub fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn dominant_text(m: &Mode) -> String {
    m.dominant(0.1)
        .take(4)
        .map(|p| format!("{} {:.2}∠{:.0}°", p.name, p.magnitude, p.phase_deg))
        .collect::<Vec<_>>()
        .join("; ")
}

/// `modes.csv`: one row per mode with its frequencies, damping and dominant coordinates.
pub fn modes_csv(modes: &[Mode]) -> String {
    let mut s = String::from(
        "mode,natural_frequency [Hz],damped_frequency [Hz],damping_ratio [-],re_lambda [1/s],im_lambda [1/s],dominant\n",
    );
    for (i, m) in modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "{},{:e},{:e},{:e},{:e},{:e},{}",
            i + 1,
            m.natural_frequency_hz,
            m.damped_frequency_hz,
            m.damping_ratio,
            m.eigenvalue.re,
            m.eigenvalue.im,
            csv_cell(&dominant_text(m))
        );
    }
    s
}

/// A copy of `spec` running at `speed` [m/s].
///
/// When the model's `speed:` is a single parameter name (`speed: V`), that parameter is set,
/// so everything that depends on it (a wheelset's `spin: V / r0`) follows; otherwise the
/// `speed:` expression itself is replaced.
pub fn spec_at_speed(spec: &Spec, speed: f64) -> Spec {
    let mut s = spec.clone();
    let text = format!("{speed:?}");
    let param = spec.speed.as_ref().and_then(|e| {
        let name = e.text.trim();
        s.parameters.iter().position(|p| p.name.value == name)
    });
    match param {
        Some(k) => s.parameters[k].value.text = text,
        None => {
            s.speed = Some(ExprSrc {
                text,
                loc: Location::None,
            });
        }
    }
    s
}

/// Parse a speed list in km/h: `start:step:end` (both ends included when the step reaches
/// them), `a,b,c`, or a single value. Returns speeds in m/s, increasing.
pub fn parse_speeds_kmh(text: &str) -> Result<Vec<f64>, String> {
    let num = |s: &str| -> Result<f64, String> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| format!("'{}' is not a number", s.trim()))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("speeds must be positive, found {v} km/h"));
        }
        Ok(v)
    };
    let kmh: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(format!(
                "expected start:step:end in km/h (e.g. 50:10:300), found '{text}'"
            ));
        }
        let (a, h, b) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if b < a {
            return Err(format!(
                "the end {b} km/h is below the start {a} km/h (expected start:step:end)"
            ));
        }
        let n = ((b - a) / h + 1e-9).floor() as usize;
        if n > 10_000 {
            return Err(format!("{} speeds is too many: use a larger step", n + 1));
        }
        (0..=n).map(|i| a + h * i as f64).collect()
    } else {
        text.split(',').map(num).collect::<Result<_, _>>()?
    };
    if kmh.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("speeds must increase, found '{text}'"));
    }
    Ok(kmh.iter().map(|v| v / 3.6).collect())
}

/// One speed of a sweep: its least-damped oscillatory mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    pub point: ScanPoint,
    /// The coordinates of that mode with participation ≥ 0.5, largest first.
    pub dominant: Vec<String>,
}

/// A speed sweep with the linear critical speed.
#[derive(Debug, Clone)]
pub struct SpeedSweep {
    pub points: Vec<SweepPoint>,
    /// The refined crossing, with the dominant coordinates of the mode there.
    pub critical: Option<SweepPoint>,
    pub unstable_at_first_speed: bool,
    /// Number of compilations and linearisations made (grid + bisection).
    pub evaluations: usize,
}

fn sweep_point(lin: &Linearisation, opts: &ScanOptions) -> Result<SweepPoint, Error> {
    let modes = modes_of(lin)?;
    let m = least_damped(&modes, opts.min_frequency_hz).ok_or_else(|| {
        Error::Numerical(format!(
            "no oscillatory mode above {} Hz at {} m/s",
            opts.min_frequency_hz, lin.speed
        ))
    })?;
    Ok(SweepPoint {
        point: ScanPoint {
            speed: lin.speed,
            damping_ratio: m.damping_ratio,
            frequency_hz: m.damped_frequency_hz,
        },
        dominant: m.dominant(0.5).map(|p| p.name.clone()).collect(),
    })
}

/// Linearise `spec` at each of `speeds` [m/s, increasing] and find the linear critical
/// speed (see the module documentation).
pub fn speed_scan(spec: &Spec, speeds: &[f64], opts: &ScanOptions) -> Result<SpeedSweep, Error> {
    let mut cache: Vec<Linearisation> = Vec::new();
    let scan: StabilityScan = critical_speed_scan(
        |v| {
            let model = crate::compile::compile(&spec_at_speed(spec, v))?;
            let lin = linearise(&model).map_err(|e| match e {
                Error::Numerical(m) => Error::Numerical(format!("at {v} m/s: {m}")),
                other => other,
            })?;
            let a = lin.a.clone();
            cache.push(lin);
            Ok(a)
        },
        speeds,
        opts,
    )?;
    let find = |v: f64| {
        cache
            .iter()
            .rev()
            .find(|l| l.speed == v)
            .ok_or_else(|| Error::Numerical(format!("no linearisation kept at {v} m/s")))
    };
    let points = scan
        .points
        .iter()
        .map(|p| sweep_point(find(p.speed)?, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let critical = scan
        .critical
        .map(|c| -> Result<SweepPoint, Error> {
            // the mode the scan reports there (the one that goes unstable), not necessarily
            // the least-damped one (see `critical_speed_scan`)
            let lin = find(c.speed)?;
            let modes = modes_of(lin)?;
            let m = nearest_in_frequency(&modes, opts.min_frequency_hz, c.frequency_hz)
                .ok_or_else(|| {
                    Error::Numerical(format!("no oscillatory mode at {} m/s", c.speed))
                })?;
            Ok(SweepPoint {
                point: c,
                dominant: m.dominant(0.5).map(|p| p.name.clone()).collect(),
            })
        })
        .transpose()?;
    Ok(SpeedSweep {
        points,
        critical,
        unstable_at_first_speed: scan.unstable_at_first_speed,
        evaluations: cache.len(),
    })
}

/// Settings of a run stepped down in speed (the nonlinear critical speed).
#[derive(Debug, Clone)]
pub struct RampOptions {
    /// Speeds [m/s], decreasing: the first should lie above the linear critical speed.
    pub speeds: Vec<f64>,
    /// Simulated time per speed [s].
    pub dwell: f64,
    /// The coordinate whose oscillation is measured (e.g. `ws.y`).
    pub coordinate: String,
    /// An oscillation with amplitude below this has collapsed [SI].
    pub threshold: f64,
    pub method: solvers::Method,
    pub rtol: f64,
    pub atol: f64,
}

/// One speed of a stepped ramp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampStep {
    pub speed: f64,
    /// Half the peak-to-peak excursion of the coordinate over the last third of the dwell.
    pub amplitude: f64,
    /// That amplitude over the one of the middle third (< 1: decaying).
    pub trend: f64,
}

/// An oscillation that loses more than a fifth of its amplitude from the middle to the last
/// third of a step is collapsing, even while still above the threshold.
pub const MIN_SUSTAINED_TREND: f64 = 0.8;

/// Result of a stepped ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct RampResult {
    pub steps: Vec<RampStep>,
    /// The lowest speed before the first collapse at which the oscillation was sustained
    /// (amplitude ≥ threshold and not decaying, see [`MIN_SUSTAINED_TREND`]): the nonlinear
    /// critical speed lies between it and the next (collapsed) speed.
    pub sustained_down_to: Option<f64>,
    /// The first speed at which the amplitude fell below the threshold.
    pub collapsed_at: Option<f64>,
}

/// The nonlinear critical speed by a run stepped down in speed: the first speed starts from
/// the model's start state (the static equilibrium with its `initial:` offsets, the
/// disturbance); each further speed
/// recompiles the model and continues from the last state of the previous one (the state
/// layout does not depend on the speed), so a limit cycle is carried down until it collapses.
pub fn stepped_ramp(spec: &Spec, opts: &RampOptions) -> Result<RampResult, Error> {
    if opts.speeds.is_empty() || opts.speeds.windows(2).any(|w| w[1] >= w[0]) {
        return Err(Error::Numerical(
            "stepped ramp: speeds must be given in decreasing order".into(),
        ));
    }
    let mut y: Option<Vec<f64>> = None;
    let mut steps = Vec::new();
    let mut sustained_down_to = None;
    let mut collapsed_at = None;
    let n_out = ((opts.dwell * 200.0).ceil() as usize).max(30);
    let times: Vec<f64> = (0..=n_out)
        .map(|k| opts.dwell * k as f64 / n_out as f64)
        .collect();
    for &v in &opts.speeds {
        let model = crate::compile::compile(&spec_at_speed(spec, v))?;
        let idx = (0..model.ndof())
            .find(|&i| model.dofs[i].name == opts.coordinate)
            .ok_or_else(|| {
                Error::input(
                    Location::None,
                    format!(
                        "no coordinate '{}' to measure (coordinates: {})",
                        opts.coordinate,
                        model
                            .dofs
                            .iter()
                            .map(|d| d.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
        let y0 = match y.take() {
            Some(y) => y,
            // the model's own start state: its `initial:` offsets displace and hold
            // coordinates while the others settle (a wheelset moved sideways with its yaw held
            // rolls onto its contact geometry)
            None => crate::simulate::start_state(&model)?.0,
        };
        let settings = solvers::Settings {
            rtol: opts.rtol,
            atol: opts.atol,
            ..solvers::Settings::default()
        };
        let s = crate::simulate::sample(&model, &y0, &times, opts.method, &settings)
            .map_err(|f| Error::Numerical(format!("stepped ramp at {v} m/s: {f}")))?;
        let n = s.states.len();
        let half_range = |part: &[Vec<f64>]| {
            let (lo, hi) = part
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x[idx]), hi.max(x[idx]))
                });
            0.5 * (hi - lo)
        };
        let amplitude = half_range(&s.states[(2 * n) / 3..]);
        let middle = half_range(&s.states[n / 3..(2 * n) / 3]);
        let trend = if middle > 0.0 {
            amplitude / middle
        } else {
            1.0
        };
        steps.push(RampStep {
            speed: v,
            amplitude,
            trend,
        });
        if collapsed_at.is_none() {
            if amplitude >= opts.threshold && trend >= MIN_SUSTAINED_TREND {
                sustained_down_to = Some(v);
            } else {
                collapsed_at = Some(v);
            }
        }
        y = s.states.last().cloned();
    }
    Ok(RampResult {
        steps,
        sustained_down_to,
        collapsed_at,
    })
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;

    fn shipped(name: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../models/examples")
            .join(name)
    }

    /// The Jacobian from the tapes against central finite differences of the right-hand side
    /// at the static equilibrium of the wheelset of Touati et al. 2018 (contact tables, Hertz, Kalker creep,
    /// gyroscopic terms): the linearisation is exact up to the difference quotient's error.
    #[test]
    fn jacobian_of_the_wheelset_matches_finite_differences_at_equilibrium() {
        jacobian_matches_finite_differences("wheelset.yaml");
    }

    /// The same with every creep coefficient ×1000 (`creep_scale`, the chain-rule factor of
    /// the scaled creepages in the creep law's Jacobian block) on cones.
    #[test]
    fn jacobian_of_the_klingel_wheelset_matches_finite_differences_at_equilibrium() {
        jacobian_matches_finite_differences("klingel_wheelset.yaml");
    }

    fn jacobian_matches_finite_differences(file: &str) {
        let spec = crate::load::load_model(&shipped(file)).unwrap();
        let model = crate::compile::compile(&spec).unwrap();
        let lin = linearise(&model).unwrap();
        let n = model.nstates();
        let mut data = model.data();
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for c in 0..n {
            let h = if c < model.ndof() { 1e-7 } else { 1e-6 };
            let mut y = lin.state.clone();
            y[c] += h;
            model.eval_rhs(&mut data, 0.0, &y, &mut fp);
            y[c] -= 2.0 * h;
            model.eval_rhs(&mut data, 0.0, &y, &mut fm);
            let scale = (0..n)
                .map(|r| lin.a[(r, c)].abs())
                .fold(0.0, f64::max)
                .max(1.0);
            for r in 0..n {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                assert!(
                    (fd - lin.a[(r, c)]).abs() <= 1e-5 * scale,
                    "∂f{r}/∂y{c}: tape {} vs FD {fd}",
                    lin.a[(r, c)]
                );
            }
        }
        // q' = v: the upper right block is the identity
        let nd = model.ndof();
        for i in 0..nd {
            assert_eq!(lin.a[(i, nd + i)], 1.0);
        }
        assert_eq!(lin.names, vec!["ws.y", "ws.roll", "ws.yaw"]);
    }

    #[test]
    fn speed_lists_parse_and_bad_ones_are_explained() {
        let v = parse_speeds_kmh("50:10:300").unwrap();
        assert_eq!(v.len(), 26);
        assert!((v[0] - 50.0 / 3.6).abs() < 1e-12 && (v[25] - 300.0 / 3.6).abs() < 1e-9);
        assert_eq!(parse_speeds_kmh("100").unwrap(), vec![100.0 / 3.6]);
        assert_eq!(parse_speeds_kmh("36, 72").unwrap(), vec![10.0, 20.0]);
        for (bad, what) in [
            ("50:10", "start:step:end"),
            ("50:0:300", "positive"),
            ("300:10:50", "below the start"),
            ("fast", "not a number"),
            ("100,50", "increase"),
            ("1:1e-6:1e6", "too many"),
        ] {
            let e = parse_speeds_kmh(bad).unwrap_err();
            assert!(e.contains(what), "{bad}: {e}");
        }
    }

    #[test]
    fn speed_override_follows_a_speed_parameter_or_replaces_the_expression() {
        let spec = crate::load::load_model(&shipped("wheelset.yaml")).unwrap();
        // `speed: V` and the rolling spin V / r_c: the parameter V is set, so the spin follows
        let m = crate::compile::compile(&spec_at_speed(&spec, 20.0)).unwrap();
        assert_eq!(m.speed, 20.0);
        let m40 = crate::compile::compile(&spec_at_speed(&spec, 40.0)).unwrap();
        assert!((m40.bodies[0].spin / m.bodies[0].spin - 2.0).abs() < 1e-12);
        // r_c: the centred S1002/54E1 contact, within a millimetre of the taping-line 0.445 m
        assert!((20.0 / m.bodies[0].spin - 0.445).abs() < 1e-3);
        let mut s2 = spec.clone();
        s2.speed = Some(ExprSrc {
            text: "2 * V".into(),
            loc: Location::None,
        });
        let m = crate::compile::compile(&spec_at_speed(&s2, 30.0)).unwrap();
        assert_eq!(m.speed, 30.0);
    }
}
