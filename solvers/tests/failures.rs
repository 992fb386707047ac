//! Failures end cleanly under every method: a NaN from the right-hand side, the step limit,
//! a stop from the observer and invalid arguments each return a `Failure` of the right kind,
//! and the outputs before the failure have reached the observer.

mod common;
use common::*;
use solvers::{Control, FailureKind, Method, Settings, integrate};

#[test]
fn nan_at_t_1_is_reported_as_non_finite_near_t_1_with_earlier_outputs_delivered() {
    let times = linspace(0.0, 2.0, 41);
    for (method, settings) in every_method() {
        let mut sys = Troubled::new(1.0, false);
        let (r, out) = run(&mut sys, method, &[1.0, 0.0], &times, &settings);
        let f = r.expect_err("must fail");
        assert_eq!(f.kind, FailureKind::NonFinite, "{method}: {f}");
        assert!(f.t <= 1.0 && f.t > 0.99, "{method}: failed at t = {}", f.t);
        assert!(f.nonfinite_t.is_some_and(|t| t >= 1.0), "{method}: {f:?}");
        assert_eq!(f.nonfinite_components, vec![1], "{method}");
        assert!(
            f.y.iter().all(|v| v.is_finite()),
            "{method}: last accepted state"
        );
        // Every output up to the last accepted step was delivered, finite, none later.
        let expected: Vec<f64> = times.iter().copied().filter(|&t| t <= f.t).collect();
        let got: Vec<f64> = out.iter().map(|(t, _)| *t).collect();
        assert_eq!(got, expected, "{method}");
        assert!(got.len() >= 20, "{method}: outputs up to 0.95 s at least");
        for (t, y) in &out {
            assert!((y[0] - t.cos()).abs() < 1e-3, "{method}: q({t}) = {}", y[0]);
        }
        eprintln!("{method}: {f}");
    }
}

#[test]
fn step_limit_is_reported_as_too_many_steps() {
    let times = linspace(0.0, 10.0, 11);
    for (method, settings) in every_method() {
        let s = Settings {
            max_steps: 10,
            ..settings
        };
        let mut sys = Oscillators::new(&[1.0], 0.0);
        let (r, out) = run(&mut sys, method, &[1.0, 0.0], &times, &s);
        let f = r.expect_err("must hit the limit");
        assert_eq!(f.kind, FailureKind::TooManySteps, "{method}: {f}");
        assert!(f.stats.steps <= 10, "{method}: {:?}", f.stats);
        assert!(out.iter().all(|(t, _)| *t <= f.t), "{method}");
        assert_eq!(out[0].0, 0.0, "{method}: the output at t0 is delivered");
    }
}

#[test]
fn observer_stop_ends_the_run_after_that_output() {
    let times = linspace(0.0, 10.0, 101);
    for (method, settings) in every_method() {
        let mut sys = Oscillators::new(&[1.0], 0.0);
        let mut seen = Vec::new();
        let r = integrate(
            &mut sys,
            method,
            0.0,
            &[1.0, 0.0],
            &times,
            &settings,
            &mut |t, _| {
                seen.push(t);
                if seen.len() == 5 {
                    Control::Stop("enough".into())
                } else {
                    Control::Continue
                }
            },
        );
        let f = r.expect_err("stopped");
        assert_eq!(f.kind, FailureKind::Stopped("enough".into()), "{method}");
        assert_eq!(seen, times[..5].to_vec(), "{method}");
    }
}

#[test]
fn invalid_arguments_are_reported_before_any_output() {
    let bad: [(&[f64], Vec<f64>); 4] = [
        (&[1.0, 0.0], vec![0.0, 2.0, 1.0]), // decreasing output times
        (&[1.0, 0.0], vec![-1.0, 1.0]),     // output before t0
        (&[1.0, 0.0], vec![]),              // no output times
        (&[1.0], vec![0.0, 1.0]),           // wrong state length
    ];
    for (method, settings) in every_method() {
        for (y0, times) in &bad {
            let mut sys = Oscillators::new(&[1.0], 0.0);
            let (r, out) = run(&mut sys, method, y0, times, &settings);
            let f = r.expect_err("invalid");
            assert!(
                matches!(f.kind, FailureKind::InvalidInput(_)),
                "{method}: {f}"
            );
            assert!(out.is_empty());
        }
    }
    let mut sys = Oscillators::new(&[1.0], 0.0);
    let (r, _) = run(
        &mut sys,
        Method::GenAlpha { rho_inf: 1.5 },
        &[1.0, 0.0],
        &[0.0, 1.0],
        &Settings::default(),
    );
    assert!(matches!(r.unwrap_err().kind, FailureKind::InvalidInput(_)));
}

#[test]
fn nan_in_the_jacobian_is_reported_as_non_finite_by_implicit_methods() {
    let times = linspace(0.0, 1.0, 11);
    for (method, settings) in every_method() {
        if matches!(method, Method::Dopri5 | Method::Rk4) {
            continue; // explicit methods never evaluate the Jacobian
        }
        let mut sys = Troubled::new(f64::INFINITY, false);
        sys.nan_jacobian = true;
        let (r, _) = run(&mut sys, method, &[1.0, 0.0], &times, &settings);
        let f = r.expect_err("a NaN Newton matrix cannot converge");
        assert_eq!(f.kind, FailureKind::NonFinite, "{method}: {f}");
        assert_eq!(
            f.nonfinite_components,
            vec![1],
            "{method}: row of the NaN entry"
        );
    }
}

/// y' = y², y(t0) = 1: y = 1/(1 − (t − t0)), a finite-time blow-up at t0 + 1.
struct BlowUp(solvers::SparsityPattern);

impl solvers::OdeSystem for BlowUp {
    fn nstates(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[0] * y[0];
    }
    fn jacobian_pattern(&self) -> &solvers::SparsityPattern {
        &self.0
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], v: &mut [f64]) {
        v[0] = 2.0 * y[0];
    }
}

/// The second-order form of the same blow-up: q̈ = 2q³, q(t0) = q̇(t0) = 1, q = 1/(1 − (t − t0)).
struct BlowUp2(solvers::SparsityPattern);

impl solvers::OdeSystem for BlowUp2 {
    fn nstates(&self) -> usize {
        2
    }
    fn second_order_dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = 2.0 * y[0].powi(3);
    }
    fn jacobian_pattern(&self) -> &solvers::SparsityPattern {
        &self.0
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], v: &mut [f64]) {
        // pattern order: column 0 (row 1: ∂q̈/∂q), column 1 (row 0: ∂q̇/∂v)
        v[0] = 6.0 * y[0] * y[0];
        v[1] = 1.0;
    }
}

/// Check a run into the blow-up at `t0 + 1`: it fails before the pole with a clean error,
/// every output up to the failure reached the observer and is accurate, none after it.
fn check_blow_up(
    label: &str,
    r: Result<solvers::Stats, solvers::Failure>,
    out: &[(f64, Vec<f64>)],
    t0: f64,
    times: &[f64],
    adaptive: bool,
) {
    let f = r.expect_err("the solution blows up at t0 + 1");
    let msg = f.to_string();
    eprintln!("{label}: {msg} ({} steps)", f.stats.steps);
    // A fixed step cannot see the pole coming and may step past it before overflowing; an
    // error-controlled method may accept one step across it too (ESDIRK34 ends at
    // t0 + 1 + 5e-7) before its steps collapse.
    let t_max = if adaptive { t0 + 1.0 + 1e-3 } else { t0 + 1.1 };
    assert!(
        f.t < t_max && f.t > t0 + 0.99,
        "{label}: failed at t = {}",
        f.t
    );
    if adaptive {
        assert_eq!(f.kind, FailureKind::StepSizeCollapse, "{label}: {msg}");
        assert!(
            msg.starts_with("step size collapsed at t = ")
                && f.detail.as_deref().is_some_and(|d| !d.is_empty()),
            "{label}: {msg}"
        );
    } else {
        // a fixed step cannot shrink: the method overflows or its Newton iteration fails
        assert!(
            matches!(f.kind, FailureKind::NonFinite | FailureKind::Solver(_)),
            "{label}: {msg}"
        );
    }
    assert!(f.y.iter().all(|v| v.is_finite()), "{label}: last state");
    let expected: Vec<f64> = times.iter().copied().filter(|&t| t <= f.t).collect();
    let got: Vec<f64> = out.iter().map(|(t, _)| *t).collect();
    assert_eq!(got, expected, "{label}: the outputs before the failure");
    for (t, y) in out.iter().filter(|(t, _)| *t <= t0 + 0.9) {
        let exact = 1.0 / (1.0 - (t - t0));
        assert!(
            (y[0] / exact - 1.0).abs() < 1e-3,
            "{label}: y({t}) = {}, exact {exact}",
            y[0]
        );
    }
}

#[test]
fn finite_time_blow_up_stops_every_method_cleanly_before_the_pole() {
    let times = linspace(0.0, 2.0, 201);
    for (method, settings) in every_method() {
        let mut sys = BlowUp(solvers::SparsityPattern::from_entries(1, &[(0, 0)]));
        let (r, out) = run(&mut sys, method, &[1.0], &times, &settings);
        let adaptive = settings.fixed_step.is_none() && method != Method::Rk4;
        check_blow_up(&format!("{method}"), r, &out, 0.0, &times, adaptive);
    }
}

#[test]
fn finite_time_blow_up_of_a_second_order_system_stops_generalized_alpha_cleanly() {
    let times = linspace(0.0, 2.0, 201);
    let adaptive = Settings {
        rtol: 1e-8,
        atol: 1e-10,
        ..Settings::default()
    };
    for method in [
        Method::GenAlpha { rho_inf: 0.8 },
        Method::Hht { rho_inf: 0.9 },
        Method::Newmark {
            beta: 0.25,
            gamma: 0.5,
        },
    ] {
        let mut sys = BlowUp2(solvers::SparsityPattern::from_entries(2, &[(1, 0), (0, 1)]));
        let (r, out) = run(&mut sys, method, &[1.0, 1.0], &times, &adaptive);
        check_blow_up(&format!("{method}"), r, &out, 0.0, &times, true);
    }
}

/// Far from t = 0 a fixed minimum step of 1e-14 s would be below the spacing of the floating
/// point times (1.1e-13 s at t = 1000 s), so a step could leave t unchanged: the minimum
/// scales with |t|, and the blow-up at t = 1001 s is still a clean collapse, not a run that
/// spins until the step limit.
#[test]
fn the_minimum_step_scales_with_the_time_so_late_blow_ups_collapse_too() {
    let t0 = 1000.0;
    let times: Vec<f64> = linspace(0.0, 2.0, 201).iter().map(|t| t0 + t).collect();
    for (method, settings) in every_method() {
        if settings.fixed_step.is_some() || method == Method::Rk4 {
            continue;
        }
        let s = Settings {
            max_steps: 100_000,
            ..settings
        };
        let mut sys = BlowUp(solvers::SparsityPattern::from_entries(1, &[(0, 0)]));
        let mut out = Vec::new();
        let r = integrate(&mut sys, method, t0, &[1.0], &times, &s, &mut |t, y| {
            out.push((t, y.to_vec()));
            Control::Continue
        });
        check_blow_up(
            &format!("{method} from t0 = {t0}"),
            r,
            &out,
            t0,
            &times,
            true,
        );
    }
}
