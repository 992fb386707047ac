//! Own explicit Runge–Kutta methods: adaptive Dormand–Prince 5(4) with its 4th-order dense
//! output, and the classical fixed-step Runge–Kutta 4 with cubic Hermite output.
//!
//! Sources:
//! - Dormand, J. R. & Prince, P. J. (1980), "A family of embedded Runge–Kutta formulae",
//!   J. Comput. Appl. Math. 6(1), 19–26: the tableau (also Hairer, Nørsett & Wanner, Solving
//!   Ordinary Differential Equations I, 2nd ed., 1993, Table II.5.2; written "HNW" below).
//! - Dense output: the continuous extension of Shampine (1986), "Some practical Runge–Kutta
//!   formulas", Math. Comp. 46, 135–150, in the form of HNW §II.6 (the `b_i(θ)` below).
//! - Step control: the error norm of HNW eq. (II.4.11), the starting step of HNW §II.4, and the
//!   PI ("stabilized") controller of Gustafsson (1991), ACM TOMS 17(4), 533–554, with the gains
//!   HNW §IV.2 recommends for DOPRI5 (β = 0.04, α = 1/5 − 0.75 β, safety 0.9, factor in
//!   [0.2, 10], no growth right after a rejection).
//!
//! A trial step that produces a NaN or infinity is rejected and retried with a quarter of the
//! step, so an overshoot into an undefined region is survivable; if the step then collapses the
//! failure is reported as [`FailureKind::NonFinite`]. These methods use no Jacobian.

use crate::driver::{self, NonFiniteRecord, Outputs};
use crate::{Control, Failure, FailureKind, OdeSystem, Settings, Stats};

// Dormand–Prince 5(4) nodes and coefficients (Dormand & Prince 1980; HNW Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= row 7 of A: the method is FSAL).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights e_i = b_i − b̂_i with the 4th-order b̂ of HNW Table II.5.2.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Shampine's dense-output weights `b_i(θ)` for the stages 1, 3, 4, 5, 6, 7 (stage 2 has
/// weight 0), HNW §II.6: a cubic Hermite part plus a `θ²(θ−1)²` correction that raises the
/// order of the interpolant to 4.
pub(crate) fn dense_weights(theta: f64) -> [f64; 6] {
    let t = theta;
    let herm = t * t * (3.0 - 2.0 * t);
    let bump = t * t * (t - 1.0) * (t - 1.0);
    [
        herm * B1 + t * (t - 1.0) * (t - 1.0)
            - bump * 5.0 * (2558722523.0 - 31403016.0 * t) / 11282082432.0,
        herm * B3 + bump * 100.0 * (882725551.0 - 15701508.0 * t) / 32700410799.0,
        herm * B4 - bump * 25.0 * (443332067.0 - 31403016.0 * t) / 1880347072.0,
        herm * B5 + bump * 32805.0 * (23143187.0 - 3489224.0 * t) / 199316789632.0,
        herm * B6 - bump * 55.0 * (29972135.0 - 7076736.0 * t) / 822651844.0,
        t * t * (t - 1.0) + bump * 10.0 * (7414447.0 - 829305.0 * t) / 29380423.0,
    ]
}

/// Right-hand side with counting and a record of the first non-finite evaluation.
struct Counted<'s, S: ?Sized> {
    sys: &'s mut S,
    evals: usize,
    nonfinite: NonFiniteRecord,
}

impl<S: OdeSystem + ?Sized> Counted<'_, S> {
    /// Evaluate `f(t, y)` into `out`; false if anything is non-finite.
    fn eval(&mut self, t: f64, y: &[f64], out: &mut [f64]) -> bool {
        self.sys.rhs(t, y, out);
        self.evals += 1;
        self.nonfinite.check(t, y, out)
    }
}

/// `out = y + h Σ a_j k_j`.
fn combine(out: &mut [f64], y: &[f64], h: f64, terms: &[(f64, &[f64])]) {
    out.copy_from_slice(y);
    for &(a, k) in terms {
        if a != 0.0 {
            let ha = h * a;
            for (o, ki) in out.iter_mut().zip(k) {
                *o += ha * ki;
            }
        }
    }
}

fn stats_of(steps: usize, rejected: usize, evals: usize) -> Stats {
    Stats {
        steps,
        rejected_steps: rejected,
        rhs_evaluations: evals,
        ..Stats::default()
    }
}

/// Adaptive Dormand–Prince 5(4).
pub(crate) fn dopri5<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    out: &mut Outputs<'_>,
    settings: &Settings,
) -> Result<Stats, Failure> {
    let n = y0.len();
    let t_end = out.t_end();
    let mut f = Counted {
        sys,
        evals: 0,
        nonfinite: NonFiniteRecord::default(),
    };
    let (mut steps, mut rejected) = (0usize, 0usize);
    let mut t = t0;
    let mut y = y0.to_vec();
    let mut k = vec![vec![0.0; n]; 7];
    let mut y_new = vec![0.0; n];
    let mut ytmp = vec![0.0; n];
    let mut err_vec = vec![0.0; n];

    if let Err(reason) = out.deliver(t0, y0, |_, _| unreachable!("only t0 itself")) {
        return Err(driver::failure(
            t0,
            y0,
            FailureKind::Stopped(reason),
            Stats::default(),
            None,
        ));
    }
    if out.all_delivered() {
        return Ok(Stats::default());
    }
    if !f.eval(t, &y, &mut k[0]) {
        let seen = f.nonfinite.seen.take();
        return Err(driver::failure(
            t,
            &y,
            FailureKind::NonFinite,
            stats_of(0, 0, f.evals),
            seen,
        ));
    }
    let max_step = settings.max_step.unwrap_or(f64::INFINITY);
    // The state with the largest weighted error in the last rejected attempt.
    let mut worst = None;
    let mut h = if let Some(h0) = settings.initial_step {
        h0
    } else {
        let k0 = k[0].clone();
        let h = driver::starting_step(
            &mut |t, y, out| f.eval(t, y, out),
            t0,
            &y,
            &k0,
            5.0,
            settings,
            t_end - t0,
        );
        f.nonfinite.clear();
        h
    };
    // PI controller (Gustafsson 1991; gains from HNW §IV.2).
    let beta = 0.04;
    let alpha = 0.2 - 0.75 * beta;
    let mut err_old: f64 = 1e-4;
    let mut last_rejected = false;

    loop {
        h = h.min(max_step);
        let last = t + h >= t_end || t + 1.0001 * h >= t_end;
        if last {
            h = t_end - t;
        }
        if steps >= settings.max_steps {
            let seen = f.nonfinite.seen.take();
            return Err(driver::failure(
                t,
                &y,
                FailureKind::TooManySteps,
                stats_of(steps, rejected, f.evals),
                seen,
            ));
        }
        // Stages 2..7.
        let (k1, rest) = k.split_at_mut(1);
        let [k2, k3, k4, k5, k6, k7] = rest else {
            unreachable!()
        };
        let k1 = &k1[0];
        let mut finite = true;
        combine(&mut ytmp, &y, h, &[(A21, k1)]);
        finite &= f.eval(t + C2 * h, &ytmp, k2);
        combine(&mut ytmp, &y, h, &[(A31, k1), (A32, k2)]);
        finite &= f.eval(t + C3 * h, &ytmp, k3);
        combine(&mut ytmp, &y, h, &[(A41, k1), (A42, k2), (A43, k3)]);
        finite &= f.eval(t + C4 * h, &ytmp, k4);
        combine(
            &mut ytmp,
            &y,
            h,
            &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)],
        );
        finite &= f.eval(t + C5 * h, &ytmp, k5);
        combine(
            &mut ytmp,
            &y,
            h,
            &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)],
        );
        finite &= f.eval(t + h, &ytmp, k6);
        combine(
            &mut y_new,
            &y,
            h,
            &[(B1, k1), (B3, k3), (B4, k4), (B5, k5), (B6, k6)],
        );
        let t_new = if last { t_end } else { t + h };
        finite &= f.eval(t_new, &y_new, k7);

        let err = if finite {
            for i in 0..n {
                err_vec[i] = h
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            }
            driver::error_norm(&err_vec, &y, &y_new, settings.rtol, settings.atol)
        } else {
            f64::NAN
        };

        if err.is_finite() && err <= 1.0 {
            // Accepted: outputs inside the step from the dense output, then the event check.
            steps += 1;
            let (y_ref, k_ref) = (&y, &k);
            let delivered = out.deliver(t_new, &y_new, |ti, buf| {
                let theta = (ti - t) / h;
                let w = dense_weights(theta);
                let stages = [0, 2, 3, 4, 5, 6];
                combine(
                    buf,
                    y_ref,
                    h,
                    &[
                        (w[0], &k_ref[stages[0]]),
                        (w[1], &k_ref[stages[1]]),
                        (w[2], &k_ref[stages[2]]),
                        (w[3], &k_ref[stages[3]]),
                        (w[4], &k_ref[stages[4]]),
                        (w[5], &k_ref[stages[5]]),
                    ],
                );
            });
            std::mem::swap(&mut y, &mut y_new);
            t = t_new;
            k.swap(0, 6);
            f.nonfinite.clear();
            if let Err(reason) = delivered {
                return Err(driver::failure(
                    t,
                    &y,
                    FailureKind::Stopped(reason),
                    stats_of(steps, rejected, f.evals),
                    None,
                ));
            }
            if let Control::Stop(reason) = f.sys.check_step(t, &y) {
                return Err(driver::failure(
                    t,
                    &y,
                    FailureKind::Stopped(reason),
                    stats_of(steps, rejected, f.evals),
                    None,
                ));
            }
            if out.all_delivered() {
                return Ok(stats_of(steps, rejected, f.evals));
            }
            let e = err.max(1e-10);
            let mut fac = (0.9 * e.powf(-alpha) * err_old.powf(beta)).clamp(0.2, 10.0);
            if last_rejected {
                fac = fac.min(1.0);
            }
            h *= fac;
            err_old = err.max(1e-4);
            last_rejected = false;
        } else {
            rejected += 1;
            last_rejected = true;
            worst = if err.is_finite() {
                driver::worst_component(&err_vec, &y, &y_new, settings.rtol, settings.atol)
            } else {
                None
            };
            h *= if err.is_finite() {
                (0.9 * err.powf(-alpha)).max(0.2)
            } else {
                0.25
            };
        }
        let h_min = driver::min_step_at(settings, t);
        if h < h_min || t + h == t {
            let seen = f.nonfinite.seen.take();
            let stats = stats_of(steps, rejected, f.evals);
            return Err(if seen.is_some() {
                driver::failure(t, &y, FailureKind::NonFinite, stats, seen)
            } else {
                driver::collapse(t, &y, stats, "error test failed", h, h_min, worst)
            });
        }
    }
}

/// Classical Runge–Kutta 4 with a fixed step ([`Settings::fixed_step`], default the output
/// spacing); the last step is shortened to land on the end time. Outputs inside a step come
/// from the cubic Hermite interpolant on `(y, f)` at both ends.
pub(crate) fn rk4<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    out: &mut Outputs<'_>,
    settings: &Settings,
) -> Result<Stats, Failure> {
    let n = y0.len();
    let t_end = out.t_end();
    let h_fixed = settings.fixed_step.unwrap_or_else(|| out.spacing(t0));
    let mut f = Counted {
        sys,
        evals: 0,
        nonfinite: NonFiniteRecord::default(),
    };
    let mut steps = 0usize;
    if let Err(reason) = out.deliver(t0, y0, |_, _| unreachable!("only t0 itself")) {
        return Err(driver::failure(
            t0,
            y0,
            FailureKind::Stopped(reason),
            Stats::default(),
            None,
        ));
    }
    if out.all_delivered() {
        return Ok(Stats::default());
    }
    let mut t = t0;
    let mut y = y0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut ytmp = vec![0.0; n];
    let mut y_new = vec![0.0; n];
    let mut f_new = vec![0.0; n];
    let nonfinite_failure = |f: &mut Counted<'_, S>, t: f64, y: &[f64], steps: usize| {
        let seen = f.nonfinite.seen.take();
        driver::failure(
            t,
            y,
            FailureKind::NonFinite,
            stats_of(steps, 0, f.evals),
            seen,
        )
    };
    if !f.eval(t, &y, &mut k1) {
        return Err(nonfinite_failure(&mut f, t, &y, steps));
    }
    // Step count from the start so the grid is t0 + i h (no accumulated round-off).
    let mut i = 0usize;
    loop {
        if steps >= settings.max_steps {
            return Err(driver::failure(
                t,
                &y,
                FailureKind::TooManySteps,
                stats_of(steps, 0, f.evals),
                None,
            ));
        }
        i += 1;
        let mut t_new = t0 + i as f64 * h_fixed;
        if t_new >= t_end - 1e-9 * h_fixed {
            t_new = t_end;
        }
        let h = t_new - t;
        let mut finite = true;
        combine(&mut ytmp, &y, h, &[(0.5, &k1)]);
        finite &= f.eval(t + 0.5 * h, &ytmp, &mut k2);
        combine(&mut ytmp, &y, h, &[(0.5, &k2)]);
        finite &= f.eval(t + 0.5 * h, &ytmp, &mut k3);
        combine(&mut ytmp, &y, h, &[(1.0, &k3)]);
        finite &= f.eval(t_new, &ytmp, &mut k4);
        combine(
            &mut y_new,
            &y,
            h,
            &[
                (1.0 / 6.0, &k1),
                (1.0 / 3.0, &k2),
                (1.0 / 3.0, &k3),
                (1.0 / 6.0, &k4),
            ],
        );
        finite &= f.eval(t_new, &y_new, &mut f_new);
        if !finite {
            return Err(nonfinite_failure(&mut f, t, &y, steps));
        }
        steps += 1;
        let (y_ref, k1_ref, f_ref, yn_ref) = (&y, &k1, &f_new, &y_new);
        let delivered = out.deliver(t_new, &y_new, |ti, buf| {
            // Cubic Hermite basis on θ ∈ [0, 1].
            let s = (ti - t) / h;
            let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
            let h10 = s * (1.0 - s) * (1.0 - s);
            let h01 = s * s * (3.0 - 2.0 * s);
            let h11 = s * s * (s - 1.0);
            for j in 0..buf.len() {
                buf[j] =
                    h00 * y_ref[j] + h * h10 * k1_ref[j] + h01 * yn_ref[j] + h * h11 * f_ref[j];
            }
        });
        std::mem::swap(&mut y, &mut y_new);
        std::mem::swap(&mut k1, &mut f_new);
        t = t_new;
        if let Err(reason) = delivered {
            return Err(driver::failure(
                t,
                &y,
                FailureKind::Stopped(reason),
                stats_of(steps, 0, f.evals),
                None,
            ));
        }
        if let Control::Stop(reason) = f.sys.check_step(t, &y) {
            return Err(driver::failure(
                t,
                &y,
                FailureKind::Stopped(reason),
                stats_of(steps, 0, f.evals),
                None,
            ));
        }
        if out.all_delivered() {
            return Ok(stats_of(steps, 0, f.evals));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Dormand–Prince tableau as a full matrix, for checking order conditions.
    fn tableau() -> ([[f64; 7]; 7], [f64; 7]) {
        let a = [
            [0.0; 7],
            [A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A31, A32, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A41, A42, A43, 0.0, 0.0, 0.0, 0.0],
            [A51, A52, A53, A54, 0.0, 0.0, 0.0],
            [A61, A62, A63, A64, A65, 0.0, 0.0],
            [B1, 0.0, B3, B4, B5, B6, 0.0],
        ];
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        (a, c)
    }

    /// Shampine's continuous extension satisfies the order conditions up to order 4 for every
    /// θ (HNW §II.6, Theorem 6.1 with the trees of order ≤ 4), and b_i(1) = b_i.
    #[test]
    fn dopri5_dense_output_order_conditions_hnw_ii6() {
        let (a, c) = tableau();
        for &theta in &[0.1, 0.3, 0.5, 0.77, 1.0] {
            let w6 = dense_weights(theta);
            let b = [w6[0], 0.0, w6[1], w6[2], w6[3], w6[4], w6[5]];
            let sum = |f: &dyn Fn(usize) -> f64| (0..7).map(|i| b[i] * f(i)).sum::<f64>();
            let ac = |i: usize| (0..7).map(|j| a[i][j] * c[j]).sum::<f64>();
            let ac2 = |i: usize| (0..7).map(|j| a[i][j] * c[j] * c[j]).sum::<f64>();
            let aac = |i: usize| (0..7).map(|j| a[i][j] * ac(j)).sum::<f64>();
            let th = theta;
            let checks = [
                (sum(&|_| 1.0), th),
                (sum(&|i| c[i]), th.powi(2) / 2.0),
                (sum(&|i| c[i] * c[i]), th.powi(3) / 3.0),
                (sum(&ac), th.powi(3) / 6.0),
                (sum(&|i| c[i].powi(3)), th.powi(4) / 4.0),
                (sum(&|i| c[i] * ac(i)), th.powi(4) / 8.0),
                (sum(&ac2), th.powi(4) / 12.0),
                (sum(&aac), th.powi(4) / 24.0),
            ];
            for (k, (got, want)) in checks.iter().enumerate() {
                assert!(
                    (got - want).abs() < 1e-12,
                    "θ = {theta}, condition {k}: {got} vs {want}"
                );
            }
        }
        let w = dense_weights(1.0);
        let b = [B1, B3, B4, B5, B6, 0.0];
        for i in 0..6 {
            assert!(
                (w[i] - b[i]).abs() < 1e-14,
                "b_{i}(1) = {} vs {}",
                w[i],
                b[i]
            );
        }
    }

    /// The 5th-order weights satisfy the order-5 quadrature conditions Σ b_i c_i^{k−1} = 1/k and
    /// the error weights sum to zero (both formulas are consistent).
    #[test]
    fn dopri5_tableau_quadrature_conditions_dormand_prince_1980() {
        let (_, c) = tableau();
        let b = [B1, 0.0, B3, B4, B5, B6, 0.0];
        for k in 1..=5 {
            let s: f64 = (0..7).map(|i| b[i] * c[i].powi(k - 1)).sum();
            assert!((s - 1.0 / f64::from(k)).abs() < 1e-14, "k = {k}: {s}");
        }
        let e_sum = E1 + E3 + E4 + E5 + E6 + E7;
        assert!(e_sum.abs() < 1e-15, "{e_sum}");
    }
}
