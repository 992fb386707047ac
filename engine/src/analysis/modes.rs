//! Modal analysis of a linearised system and the linear critical speed.
//!
//! What it does: eigenvalues and eigenvectors of a dense real state matrix A (ẋ = A x, as from
//! linearising the equations of motion at the static equilibrium), each mode's natural and
//! damped frequency, damping ratio and dominant coordinates; and a scan over running speed
//! that finds where the least-damped oscillatory mode's damping ratio crosses zero (the
//! linear critical speed), refined by bisection, with the hunting frequency there.
//!
//! What it does not do: build the state matrix (the compiler's symbolic Jacobian does), or
//! find the nonlinear critical speed (a ramp-down simulation does).
//!
//! Definitions (any vibration text, e.g. Meirovitch, *Fundamentals of Vibrations*, §7.14;
//! for railway use Wickens, *Fundamentals of Rail Vehicle Dynamics*, ch. 4): for an eigenvalue
//! λ = σ + iω_d, natural frequency ω_n = |λ|, damping ratio ζ = −σ/|λ|, damped frequency ω_d.
//! The eigendecomposition is faer 0.24's general real `Mat::eigen` (Hessenberg–QR).

use faer::{Mat, MatRef};
use rustfft::num_complex::Complex64;

use crate::diag::Error;

/// One coordinate's share in a mode shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Participation {
    pub name: String,
    /// |φ_i| / max_j |φ_j| over the coordinates considered.
    pub magnitude: f64,
    /// Phase relative to the largest component [deg].
    pub phase_deg: f64,
}

/// A mode of ẋ = A x. Of each complex-conjugate pair only the member with ω_d > 0 is kept.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub eigenvalue: Complex64,
    /// |λ| / 2π [Hz].
    pub natural_frequency_hz: f64,
    /// |Im λ| / 2π [Hz]; 0 for a real (non-oscillatory) eigenvalue.
    pub damped_frequency_hz: f64,
    /// −Re λ / |λ|; for λ = 0 it is 0.
    pub damping_ratio: f64,
    /// The eigenvector over the coordinates considered, scaled so that its largest component
    /// is 1 (real).
    pub shape: Vec<Complex64>,
    /// Coordinates sorted by decreasing participation.
    pub participation: Vec<Participation>,
}

impl Mode {
    /// Whether the mode oscillates (complex eigenvalue).
    pub fn is_oscillatory(&self) -> bool {
        self.damped_frequency_hz > 0.0
    }

    /// The coordinates whose participation is at least `threshold` (0–1).
    pub fn dominant(&self, threshold: f64) -> impl Iterator<Item = &Participation> {
        self.participation
            .iter()
            .filter(move |p| p.magnitude >= threshold)
    }
}

/// Build the first-order state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] of M q̈ + C q̇ + K q = 0,
/// state x = [q; q̇].
pub fn second_order_state_matrix(
    m: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    k: MatRef<'_, f64>,
) -> Result<Mat<f64>, Error> {
    use faer::linalg::solvers::Solve;
    let n = m.nrows();
    for (name, x) in [("M", m), ("C", c), ("K", k)] {
        if x.nrows() != n || x.ncols() != n {
            return Err(Error::Numerical(format!(
                "{name} is {}×{}, expected {n}×{n}",
                x.nrows(),
                x.ncols()
            )));
        }
    }
    let lu = m.partial_piv_lu();
    let mk = lu.solve(k);
    let mc = lu.solve(c);
    if (0..n).any(|i| (0..n).any(|j| !mk[(i, j)].is_finite() || !mc[(i, j)].is_finite())) {
        return Err(Error::Numerical("the mass matrix is singular".into()));
    }
    Ok(Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    }))
}

/// Eigen-modes of the state matrix `a`.
///
/// `names` names the coordinates used for the shapes and participations: either one name per
/// state (all states are considered), or one per coordinate q when the state is [q; q̇] and
/// has twice as many entries (only the displacement half is considered). Participation mixes
/// units (m and rad), as is usual in railway modal tables.
///
/// Modes are sorted by natural frequency, then by damping ratio.
pub fn compute_modes(a: MatRef<'_, f64>, names: &[String]) -> Result<Vec<Mode>, Error> {
    let n = a.nrows();
    if a.ncols() != n || n == 0 {
        return Err(Error::Numerical(format!(
            "the state matrix must be square and non-empty, got {}×{}",
            a.nrows(),
            a.ncols()
        )));
    }
    if names.len() != n && 2 * names.len() != n {
        return Err(Error::Numerical(format!(
            "{} coordinate names for a state of size {n} (expected {n} or {})",
            names.len(),
            n / 2
        )));
    }
    modes_over_first(a, names)
}

/// The modes of `a` with shapes over its first `names.len()` states (0 < len ≤ n): as
/// [`compute_modes`], for a state ordered with the coordinates to show first (positions,
/// then element states, with the velocities last).
pub fn modes_over_first(a: MatRef<'_, f64>, names: &[String]) -> Result<Vec<Mode>, Error> {
    let n = a.nrows();
    if a.ncols() != n || n == 0 || names.is_empty() || names.len() > n {
        return Err(Error::Numerical(format!(
            "{} coordinate names for a {}×{} state matrix",
            names.len(),
            a.nrows(),
            a.ncols()
        )));
    }
    let considered = names.len();
    if let Some((i, j)) = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .find(|&(i, j)| !a[(i, j)].is_finite())
    {
        return Err(Error::Numerical(format!(
            "state matrix entry ({i}, {j}) is not finite"
        )));
    }
    let evd = a
        .eigen()
        .map_err(|e| Error::Numerical(format!("eigendecomposition failed: {e:?}")))?;
    let (u, s) = (evd.U(), evd.S());
    let scale = (0..n).map(|i| s[i].norm()).fold(0.0, f64::max).max(1.0);
    let mut modes = Vec::new();
    for i in 0..n {
        let lambda = s[i];
        // one member of each conjugate pair: keep ω_d ≥ 0 (real eigenvalues have ω_d = 0)
        if lambda.im < -1e-12 * scale {
            continue;
        }
        let oscillatory = lambda.im > 1e-12 * scale;
        let mag = lambda.norm();
        let mut shape: Vec<Complex64> = (0..considered).map(|r| u[(r, i)]).collect();
        let vmax = shape
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(Complex64::new(1.0, 0.0));
        if vmax.norm() > 0.0 {
            for v in &mut shape {
                *v /= vmax;
            }
        }
        let mut participation: Vec<Participation> = shape
            .iter()
            .zip(names)
            .map(|(v, name)| Participation {
                name: name.clone(),
                magnitude: v.norm(),
                phase_deg: v.arg().to_degrees(),
            })
            .collect();
        participation.sort_by(|p, q| q.magnitude.total_cmp(&p.magnitude));
        modes.push(Mode {
            eigenvalue: if oscillatory {
                lambda
            } else {
                Complex64::new(lambda.re, 0.0)
            },
            natural_frequency_hz: mag / (2.0 * std::f64::consts::PI),
            damped_frequency_hz: if oscillatory {
                lambda.im / (2.0 * std::f64::consts::PI)
            } else {
                0.0
            },
            damping_ratio: if mag > 0.0 { -lambda.re / mag } else { 0.0 },
            shape,
            participation,
        });
    }
    modes.sort_by(|p, q| {
        p.natural_frequency_hz
            .total_cmp(&q.natural_frequency_hz)
            .then(p.damping_ratio.total_cmp(&q.damping_ratio))
    });
    Ok(modes)
}

/// The least-damped oscillatory mode with damped frequency ≥ `min_frequency_hz`.
pub fn least_damped(modes: &[Mode], min_frequency_hz: f64) -> Option<&Mode> {
    modes
        .iter()
        .filter(|m| m.is_oscillatory() && m.damped_frequency_hz >= min_frequency_hz)
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
}

/// The oscillatory mode (damped frequency ≥ `min_frequency_hz`) nearest in damped frequency
/// to `frequency_hz`.
pub fn nearest_in_frequency(
    modes: &[Mode],
    min_frequency_hz: f64,
    frequency_hz: f64,
) -> Option<&Mode> {
    modes
        .iter()
        .filter(|m| m.is_oscillatory() && m.damped_frequency_hz >= min_frequency_hz)
        .min_by(|a, b| {
            (a.damped_frequency_hz - frequency_hz)
                .abs()
                .total_cmp(&(b.damped_frequency_hz - frequency_hz).abs())
        })
}

/// Damping ratios within ±this of zero are neutral, not unstable: an undamped mode (a
/// suspension without dampers, or dry friction linearised stuck) has ζ = 0 up to rounding,
/// ~1e-15, and must not count as the onset of hunting. A mode at ζ = −1e-9 grows by 6e-9 per
/// cycle, far below anything a time simulation would show.
pub const NEUTRAL_DAMPING: f64 = 1e-9;

/// Settings of the critical-speed search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanOptions {
    /// Oscillatory modes below this damped frequency are ignored [Hz] (e.g. slow kinematic
    /// or drift modes that are not hunting).
    pub min_frequency_hz: f64,
    /// Bisection stops when the bracket is narrower than this [m/s].
    pub speed_tolerance: f64,
    /// At most this many bisection steps.
    pub max_bisections: usize,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            min_frequency_hz: 0.1,
            speed_tolerance: 1e-3,
            max_bisections: 60,
        }
    }
}

/// The least-damped mode at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanPoint {
    /// Speed [m/s].
    pub speed: f64,
    pub damping_ratio: f64,
    pub frequency_hz: f64,
}

/// Result of a critical-speed scan.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityScan {
    /// The scanned speeds (in the given order) and their least-damped modes.
    pub points: Vec<ScanPoint>,
    /// The first zero crossing of the least damping ratio from stable to unstable, refined:
    /// speed [m/s], and the damped frequency of that mode there (the hunting frequency).
    pub critical: Option<ScanPoint>,
    /// The least-damped mode is already unstable at the first speed.
    pub unstable_at_first_speed: bool,
}

/// The modes of a state matrix whose coordinates have no names (`x0`, `x1`, …).
fn unnamed_modes(a: &Mat<f64>) -> Result<Vec<Mode>, Error> {
    let names: Vec<String> = (0..a.nrows()).map(|i| format!("x{i}")).collect();
    compute_modes(a.as_ref(), &names)
}

/// Scan `speeds` (increasing), evaluate the least-damped oscillatory mode of
/// `state_matrix(speed)`, and refine the first stable → unstable crossing by bisection on the
/// sign of its damping ratio.
pub fn critical_speed_scan<F>(
    mut state_matrix: F,
    speeds: &[f64],
    opts: &ScanOptions,
) -> Result<StabilityScan, Error>
where
    F: FnMut(f64) -> Result<Mat<f64>, Error>,
{
    if speeds.windows(2).any(|w| w[1] <= w[0]) || speeds.is_empty() {
        return Err(Error::Numerical(
            "critical-speed scan: speeds must be given in increasing order".into(),
        ));
    }
    let mut eval = |v: f64| -> Result<ScanPoint, Error> {
        let modes = unnamed_modes(&state_matrix(v)?)?;
        let m = least_damped(&modes, opts.min_frequency_hz).ok_or_else(|| {
            Error::Numerical(format!(
                "no oscillatory mode above {} Hz at {v} m/s",
                opts.min_frequency_hz
            ))
        })?;
        Ok(ScanPoint {
            speed: v,
            damping_ratio: m.damping_ratio,
            frequency_hz: m.damped_frequency_hz,
        })
    };
    let mut points = Vec::with_capacity(speeds.len());
    for &v in speeds {
        points.push(eval(v)?);
    }
    let unstable = |p: &ScanPoint| p.damping_ratio < -NEUTRAL_DAMPING;
    let unstable_at_first_speed = unstable(&points[0]);
    let mut critical = None;
    let crossing = points
        .windows(2)
        .position(|w| !unstable(&w[0]) && unstable(&w[1]));
    if let (false, Some(k)) = (unstable_at_first_speed, crossing) {
        let (mut lo, mut hi) = (points[k], points[k + 1]);
        for _ in 0..opts.max_bisections {
            if hi.speed - lo.speed <= opts.speed_tolerance {
                break;
            }
            let mid = eval(0.5 * (lo.speed + hi.speed))?;
            if unstable(&mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        // The mode that goes unstable is the least-damped one at the bracket's upper end (its
        // ζ ≤ 0). Below the crossing an undamped mode (ζ ≈ 0 at every speed, e.g. a structural
        // mode without dampers) can be less damped than it, so the interpolation and the report
        // follow the unstable mode, found by its frequency.
        let mut unstable_mode = |v: f64| -> Result<Mode, Error> {
            let modes = unnamed_modes(&state_matrix(v)?)?;
            nearest_in_frequency(&modes, opts.min_frequency_hz, hi.frequency_hz)
                .cloned()
                .ok_or_else(|| {
                    Error::Numerical(format!(
                        "no oscillatory mode above {} Hz at {v} m/s",
                        opts.min_frequency_hz
                    ))
                })
        };
        // linear interpolation of that mode's ζ inside the final bracket
        let z_lo = unstable_mode(lo.speed)?.damping_ratio;
        let t = z_lo / (z_lo - hi.damping_ratio);
        let speed = lo.speed + t * (hi.speed - lo.speed);
        let m = unstable_mode(speed)?;
        critical = Some(ScanPoint {
            speed,
            damping_ratio: m.damping_ratio,
            frequency_hz: m.damped_frequency_hz,
        });
    }
    Ok(StabilityScan {
        points,
        critical,
        unstable_at_first_speed,
    })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    /// Two masses in a chain, m1 –k1– ground, m1 –k2– m2, with proportional (Rayleigh)
    /// damping C = αM + βK: the modes are the undamped ones with ζ_i = α/(2ω_i) + βω_i/2 and
    /// ω² the roots of m1 m2 ω⁴ − (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0 (Meirovitch §7).
    #[test]
    fn damped_two_dof_oscillator_matches_analytic_eigenvalues() {
        let (m1, m2, k1, k2) = (2.0, 1.0, 400.0, 200.0);
        let (alpha, beta) = (0.4, 0.002);
        let m = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => m1,
            (1, 1) => m2,
            _ => 0.0,
        });
        let k = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => k1 + k2,
            (1, 1) => k2,
            _ => -k2,
        });
        let c = Mat::from_fn(2, 2, |i, j| alpha * m[(i, j)] + beta * k[(i, j)]);
        let a = second_order_state_matrix(m.as_ref(), c.as_ref(), k.as_ref()).unwrap();
        let names = vec!["q1".to_string(), "q2".to_string()];
        let modes = compute_modes(a.as_ref(), &names).unwrap();
        assert_eq!(modes.len(), 2);
        let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let w2 = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
        for (mode, w2) in modes.iter().zip(w2) {
            let w = w2.sqrt();
            let zeta = alpha / (2.0 * w) + beta * w / 2.0;
            assert!((mode.natural_frequency_hz - w / (2.0 * PI)).abs() < 1e-9 * w);
            assert!((mode.damping_ratio - zeta).abs() < 1e-9, "{mode:?}");
            let wd = w * (1.0 - zeta * zeta).sqrt();
            assert!((mode.damped_frequency_hz - wd / (2.0 * PI)).abs() < 1e-9 * w);
            // shape ratio φ2/φ1 = (k1 + k2 − ω² m1)/k2, real for proportional damping
            let ratio = (k1 + k2 - w2 * m1) / k2;
            let got = mode.shape[1] / mode.shape[0];
            assert!(
                (got - Complex64::new(ratio, 0.0)).norm() < 1e-8,
                "{got} vs {ratio}"
            );
        }
        // in the first (in-phase) mode m2 moves most
        assert_eq!(modes[0].participation[0].name, "q2");
        assert!(modes[0].participation[1].phase_deg.abs() < 1e-6);
        assert!(modes[1].participation[1].phase_deg.abs() > 179.0);
    }

    /// A dense synthetic family: a 5 Hz oscillator with ζ(v) = 0.1 − 0.001 v (crossing at
    /// v = 100 m/s, where its frequency is exactly 5 Hz), a 1 Hz oscillator with ζ = 0.05, a
    /// decaying real mode and a zero (kinematic) eigenvalue, mixed by a Householder similarity
    /// so that the matrix is dense.
    #[test]
    fn critical_speed_scan_finds_the_crossing_of_a_synthetic_family() {
        let family = |v: f64| -> Result<Mat<f64>, Error> {
            let osc = |f: f64, z: f64| {
                let w = 2.0 * PI * f;
                [[0.0, 1.0], [-w * w, -2.0 * z * w]]
            };
            let mut d = Mat::<f64>::zeros(6, 6);
            let blocks = [osc(5.0, 0.1 - 0.001 * v), osc(1.0, 0.05)];
            for (b, blk) in blocks.iter().enumerate() {
                for i in 0..2 {
                    for j in 0..2 {
                        d[(2 * b + i, 2 * b + j)] = blk[i][j];
                    }
                }
            }
            d[(4, 4)] = -3.0;
            d[(5, 5)] = 0.0;
            let u = [1.0, -2.0, 0.5, 3.0, 1.5, -1.0];
            let uu: f64 = u.iter().map(|x| x * x).sum();
            let h = Mat::from_fn(6, 6, |i, j| {
                f64::from(u8::from(i == j)) - 2.0 * u[i] * u[j] / uu
            });
            Ok(&h * &d * &h)
        };
        let speeds: Vec<f64> = (0..=15).map(|i| 20.0 * f64::from(i)).collect();
        let scan = critical_speed_scan(family, &speeds, &ScanOptions::default()).unwrap();
        let crit = scan.critical.unwrap();
        assert!((crit.speed - 100.0).abs() < 1e-3, "{crit:?}");
        assert!((crit.frequency_hz - 5.0).abs() < 1e-6, "{crit:?}");
        assert!(!scan.unstable_at_first_speed);
        // the least-damped mode is the 1 Hz one below v = 50 m/s and the 5 Hz one above
        assert!((scan.points[0].frequency_hz - 1.0).abs() < 0.01);
        assert!(scan.points[4].frequency_hz > 4.9);
        // a family that never goes unstable has no critical speed
        let stable = critical_speed_scan(family, &speeds[..4], &ScanOptions::default()).unwrap();
        assert!(stable.critical.is_none());
        assert!(critical_speed_scan(family, &[2.0, 1.0], &ScanOptions::default()).is_err());
    }

    /// An undamped mode (ζ ≈ 0 at every speed, like a bogie frame's pitch without dampers)
    /// beside the mode that goes unstable: the crossing is the latter's, and so is the
    /// reported frequency (the least-damped mode at the crossing would be either).
    #[test]
    fn critical_speed_reports_the_mode_that_goes_unstable_beside_an_undamped_one() {
        let family = |v: f64| -> Result<Mat<f64>, Error> {
            let osc = |f: f64, z: f64| {
                let w = 2.0 * PI * f;
                [[0.0, 1.0], [-w * w, -2.0 * z * w]]
            };
            let mut d = Mat::<f64>::zeros(4, 4);
            // ζ = 1e-9: the Cooperrider's frame pitch has 1.5e-9 (eigen-solver rounding); the
            // unstable mode's ζ is concave in v, so at the interpolated crossing of a coarse
            // final bracket it is still ≈ +1e-6, above the undamped one's
            let zeta = 0.05 * (1.0 - (v / 97.3).powi(2));
            let blocks = [osc(4.7, zeta), osc(7.9, 1e-9)];
            for (b, blk) in blocks.iter().enumerate() {
                for i in 0..2 {
                    for j in 0..2 {
                        d[(2 * b + i, 2 * b + j)] = blk[i][j];
                    }
                }
            }
            Ok(d)
        };
        let speeds: Vec<f64> = (0..=15).map(|i| 20.0 * f64::from(i)).collect();
        let opts = ScanOptions {
            speed_tolerance: 1.0,
            ..ScanOptions::default()
        };
        let crit = critical_speed_scan(family, &speeds, &opts)
            .unwrap()
            .critical
            .unwrap();
        assert!((crit.speed - 97.3).abs() < 1e-2, "{crit:?}");
        assert!((crit.frequency_hz - 4.7).abs() < 1e-6, "{crit:?}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let a = Mat::<f64>::zeros(3, 2);
        assert!(compute_modes(a.as_ref(), &[]).is_err());
        let a = Mat::<f64>::identity(4, 4);
        assert!(compute_modes(a.as_ref(), &["a".into()]).is_err());
        let mut a = Mat::<f64>::identity(2, 2);
        a[(0, 1)] = f64::NAN;
        assert!(compute_modes(a.as_ref(), &["a".into(), "b".into()]).is_err());
    }
}
