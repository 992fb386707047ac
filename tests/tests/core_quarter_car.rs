//! Engine core on the shipped quarter car: degrees of freedom, natural frequencies
//! and logarithmic decrement against the analytic 2-DOF solution, energy conservation.
//!
//! The analytic values are computed here from the model's physical parameters (MBV1 data,
//! see models/examples/quarter_car.yaml), independently of the engine's assembly.

use engine::simulate::{sample, static_equilibrium};
use engine_tests::{compile_with, peaks, repo_path, upward_crossings};
use nalgebra::{Complex, DMatrix, Matrix2};
use solvers::{Method, Settings};

const MS: f64 = 32000.0 / 4.0;
const MU: f64 = 2615.0 / 2.0;
const KS: f64 = 430e3;
const CS: f64 = 20e3;
const KP: f64 = 2.0 * 1.22e6;
const CP: f64 = 2.0 * 4e3;

fn model_path() -> std::path::PathBuf {
    repo_path("models/examples/quarter_car.yaml")
}

fn undamped() -> engine::model::Model {
    compile_with(&model_path(), &[("c_secondary", "0"), ("c_primary", "0")])
}

/// Undamped natural angular frequencies and mode shapes (unsprung/sprung amplitude ratio).
fn analytic_modes() -> [(f64, f64); 2] {
    // det(K − ω² M) = 0 with K = [[ks, −ks], [−ks, ks + kp]], M = diag(ms, mu)
    let a = MS * MU;
    let b = -(KS * MU + (KS + KP) * MS);
    let c = KS * KP;
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    w2.map(|w2| (w2.sqrt(), (KS - w2 * MS) / KS))
}

fn tight() -> Settings {
    Settings {
        rtol: 1e-10,
        atol: 1e-13,
        ..Settings::default()
    }
}

#[test]
fn quarter_car_check_reports_two_degrees_of_freedom() {
    let m = compile_with(&model_path(), &[]);
    assert_eq!(m.ndof(), 2);
    assert!(engine::describe::check_text(&m).contains("2 degrees of freedom"));
    assert_eq!(m.bodies[0].mass, MS);
    assert_eq!(m.bodies[1].mass, MU);
}

#[test]
fn quarter_car_undamped_natural_frequencies_match_analytic() {
    let m = undamped();
    let eq = static_equilibrium(&m).unwrap();
    for (omega, ratio) in analytic_modes() {
        let f = omega / (2.0 * std::f64::consts::PI);
        let period = 1.0 / f;
        // initial offset along the mode shape: a single-frequency free vibration
        let mut y0 = eq.state.clone();
        y0[0] += 0.01;
        y0[1] += 0.01 * ratio;
        let n = 4000;
        let times: Vec<f64> = (0..=n)
            .map(|k| k as f64 * 20.0 * period / n as f64)
            .collect();
        let s = sample(&m, &y0, &times, Method::Bdf, &tight()).unwrap();
        let z: Vec<f64> = s.channel(0).iter().map(|v| v - eq.state[0]).collect();
        let c = upward_crossings(&s.times, &z);
        assert!(c.len() >= 18, "{} crossings", c.len());
        let measured = (c.len() - 1) as f64 / (c[c.len() - 1] - c[0]);
        let err = (measured - f).abs() / f;
        println!("mode {f:.5} Hz: measured {measured:.5} Hz, relative error {err:.2e}");
        assert!(err < 0.005, "frequency {measured} vs analytic {f}");
    }
}

#[test]
fn quarter_car_logarithmic_decrement_matches_damped_eigenvalue() {
    let m = compile_with(&model_path(), &[]);
    let eq = static_equilibrium(&m).unwrap();
    // first-order form x' = A x, x = [zs, zu, vs, vu]
    let minv = Matrix2::new(1.0 / MS, 0.0, 0.0, 1.0 / MU);
    let k = Matrix2::new(KS, -KS, -KS, KS + KP);
    let c = Matrix2::new(CS, -CS, -CS, CS + CP);
    let mk = -(minv * k);
    let mc = -(minv * c);
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0, //
            mk[(0, 0)],
            mk[(0, 1)],
            mc[(0, 0)],
            mc[(0, 1)], //
            mk[(1, 0)],
            mk[(1, 1)],
            mc[(1, 0)],
            mc[(1, 1)],
        ],
    );
    // the body-bounce mode: the eigenvalue with the smallest positive imaginary part
    let lambda = a
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.im > 0.0)
        .min_by(|p, q| p.im.total_cmp(&q.im))
        .unwrap();
    let sigma = -lambda.re;
    let wd = lambda.im;
    let delta = 2.0 * std::f64::consts::PI * sigma / wd;
    // its eigenvector: the null vector of (A − λI); x0 = Re(v) excites this mode alone
    let ac: DMatrix<Complex<f64>> =
        a.map(|x| Complex::new(x, 0.0)) - DMatrix::identity(4, 4) * lambda;
    let svd = ac.svd(true, true);
    let vt = svd.v_t.unwrap();
    let (imin, _) = svd.singular_values.argmin();
    let v: Vec<Complex<f64>> = (0..4).map(|j| vt[(imin, j)].conj()).collect();
    let scale = 0.01 / v[0].norm();
    let phase = Complex::new(0.0, -v[0].arg()).exp();
    let x0: Vec<f64> = v.iter().map(|z| (z * phase).re * scale).collect();
    let mut y0 = eq.state.clone();
    y0[0] += x0[0];
    y0[1] += x0[1];
    y0[2] += x0[2];
    y0[3] += x0[3];
    let period = 2.0 * std::f64::consts::PI / wd;
    let n = 3000;
    let times: Vec<f64> = (0..=n)
        .map(|k| k as f64 * 6.0 * period / n as f64)
        .collect();
    let s = sample(&m, &y0, &times, Method::Bdf, &tight()).unwrap();
    let z: Vec<f64> = s.channel(0).iter().map(|v| v - eq.state[0]).collect();
    let p = peaks(&s.times, &z);
    assert!(p.len() >= 4, "{} peaks", p.len());
    let measured = (p[0].1 / p[3].1).ln() / 3.0;
    let err = (measured - delta).abs() / delta;
    println!(
        "log decrement: analytic {delta:.6}, measured {measured:.6}, relative error {err:.2e}"
    );
    assert!(err < 0.01, "log decrement {measured} vs {delta}");
}

/// An undamped model without gravity (unforced) keeps its energy to 1e-6 over 100 periods of
/// the body mode (about 700 of the wheel-hop mode) under BDF.
///
/// Measured on this model: BDF's own numerical dissipation
/// gives a drift of 5.0e-5 at rtol 1e-8, 8.8e-6 at 1e-9 and 6.9e-7 at 1e-10; the bound is
/// asserted at 1e-10. The model's energy bookkeeping itself is checked exactly, without an
/// integrator, by `energy_balance_is_exact_for_every_element_type`.
#[test]
fn quarter_car_undamped_unforced_conserves_energy_over_100_periods() {
    let mut spec = engine::load::load_model(&model_path()).unwrap();
    spec.set_parameter("c_secondary", "0").unwrap();
    spec.set_parameter("c_primary", "0").unwrap();
    spec.gravity = Some(engine::spec::ExprSrc::synthetic("0"));
    let m = engine::compile::compile(&spec).unwrap();
    let mut data = m.data();
    let period = 2.0 * std::f64::consts::PI / analytic_modes()[0].0;
    let mut y0 = vec![0.0; 4];
    y0[0] = 0.01;
    let n = 2000;
    let times: Vec<f64> = (0..=n)
        .map(|k| k as f64 * 100.0 * period / n as f64)
        .collect();
    let settings = Settings {
        rtol: 1e-10,
        atol: 1e-14,
        ..Settings::default()
    };
    let s = sample(&m, &y0, &times, Method::Bdf, &settings).unwrap();
    let energy: Vec<f64> = s
        .states
        .iter()
        .map(|y| {
            let [t, v, p] = m.eval_energy(&mut data, 0.0, y);
            assert_eq!(p, 0.0, "an undamped model absorbs no power");
            t + v
        })
        .collect();
    let worst = energy
        .iter()
        .map(|e| ((e - energy[0]) / energy[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "energy {:.6e} J, worst relative drift over 100 periods {worst:.2e}",
        energy[0]
    );
    assert!(worst < 1e-6, "relative energy drift {worst}");
}
