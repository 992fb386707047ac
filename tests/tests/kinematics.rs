//! Exact and first-order rotations differ at second order: on the Corail without gravity (no
//! static loads, so no geometric stiffness), the right-hand sides of the two formulations at
//! the nominal position displaced by δ along every coordinate differ by O(δ²) — halving δ
//! quarters the difference — and agree at δ = 0. With gravity, the springs' static loads make
//! the difference first order (the geometric stiffness), which the validation cases
//! `kinematics.*` and `core.vertical_car.modes` check against hand calculations.

use engine::mechanics::Kinematics;
use engine_tests::repo_path;

fn model(kinematics: Kinematics) -> engine::model::Model {
    let mut spec = engine::load::load_model(&repo_path("models/corail.yaml")).unwrap();
    spec.gravity = Some(engine::spec::ExprSrc::synthetic("0"));
    spec.kinematics = kinematics;
    let m = engine::compile::compile(&spec).unwrap();
    m.on_ideal_track().unwrap_or(m)
}

#[test]
fn exact_and_first_order_rotations_differ_at_second_order_without_static_loads() {
    let (exact, linear) = (model(Kinematics::Exact), model(Kinematics::Linear));
    let n = exact.ndof();
    let ns = exact.nstates();
    // a displacement of every coordinate and velocity, of mixed signs and sizes (rad, m)
    let dir: Vec<f64> = (0..ns)
        .map(|i| {
            let s = if i % 3 == 0 { -1.0 } else { 1.0 };
            s * (1.0 + (i % 7) as f64 / 7.0) * if i < n { 1.0 } else { 0.2 }
        })
        .collect();
    let diff = |delta: f64| -> f64 {
        let y: Vec<f64> = dir.iter().map(|d| delta * d).collect();
        let (mut fe, mut fl) = (vec![0.0; ns], vec![0.0; ns]);
        exact.eval_rhs(&mut exact.data(), 0.0, &y, &mut fe);
        linear.eval_rhs(&mut linear.data(), 0.0, &y, &mut fl);
        fe.iter()
            .zip(&fl)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(diff(0.0) < 1e-12, "{}", diff(0.0));
    let (d1, d2) = (diff(2e-3), diff(1e-3));
    let ratio = d1 / d2;
    println!("largest difference {d1:.3e} at 2 mrad, {d2:.3e} at 1 mrad: ratio {ratio:.3}");
    assert!(d2 > 0.0 && (3.6..4.4).contains(&ratio), "ratio {ratio}");
}
