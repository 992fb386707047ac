//! A perfect track carries no creep force: every shipped model's wheelsets, at the static
//! equilibrium on the ideal track, roll without longitudinal creepage (their default spin is
//! the rolling radius of the centred contact), and the warning for a spin that does not match
//! is given exactly when the creepage or force is above its limit.

use engine::rolling::{CREEPAGE_LIMIT, static_creep_warnings};
use engine::simulate::static_equilibrium;
use engine_tests::repo_path;

/// Every shipped model with a wheel–rail element.
const MODELS: &[&str] = &[
    "models/corail.yaml",
    "models/manchester_vehicle1.yaml",
    "models/cooperrider.yaml",
    "models/examples/corail_pair.yaml",
    "models/examples/corail_cone.yaml",
    "models/examples/corail_surge.yaml",
    "models/examples/wheelset.yaml",
    "models/examples/wheelset_no_creep.yaml",
    "models/examples/klingel_wheelset.yaml",
    "models/examples/suspended_wheelset_conical.yaml",
    "models/examples/suspended_wheelset_s1002.yaml",
];

#[test]
fn shipped_wheelsets_roll_without_longitudinal_creep_on_the_ideal_track() {
    for file in MODELS {
        let model = engine::pipeline::load_model(&repo_path(file), &[]).unwrap();
        let ideal = model.on_ideal_track();
        let m = ideal.as_ref().unwrap_or(&model);
        let eq = static_equilibrium(m).unwrap();
        let mut wheels = 0;
        for e in &m.elements {
            for ch in &e.emitted.channels {
                if ch.name.ends_with(".xi_x") {
                    let xi = m.graph.eval(ch.node, &eq.state, 0.0);
                    // the DYTSI model keeps DYTSI's spin V / r_tab0, r_tab0 rounded to 0.1 µm
                    assert!(
                        xi.abs() < 1e-6,
                        "{file}: {} {}: ξx = {xi:e}",
                        e.element.name(),
                        ch.name
                    );
                    wheels += 1;
                }
            }
        }
        assert!(wheels >= 2, "{file}: no wheel creepage channels");
        assert!(model.warnings.is_empty(), "{file}: {:?}", model.warnings);
        assert!(static_creep_warnings(&model).is_empty(), "{file}");
    }
}

#[test]
fn a_nominal_spin_on_s1002_gets_one_warning_per_element_with_the_creepage() {
    let spec_text =
        std::fs::read_to_string(repo_path("models/examples/suspended_wheelset_s1002.yaml"))
            .unwrap()
            .replace("spin: rolling", "spin: V / r0");
    let m = engine_tests::compile_text(&spec_text).unwrap();
    let w = static_creep_warnings(&m);
    assert_eq!(w.len(), 1, "{w:?}");
    // S1002/54E1 1:20 rolls 0.23 mm below the taping line: 1 − 0.44477/0.445 ≈ 5.2e-4
    let msg = &w[0].message;
    assert!(
        msg.contains("wheel_rail 'contact'") && msg.contains("creepage 5.1"),
        "{msg}"
    );
    const { assert!(5.1e-4 > CREEPAGE_LIMIT) };
}

/// A wheelset with its pitch free (the spin perturbation) held 4 mm off centre rolls on two
/// different radii: the static equilibrium finds the steady spin rate at which the
/// longitudinal creep forces leave no torque about the axle, where the held spin leaves them
/// a torque.
#[test]
fn a_free_spin_perturbation_settles_at_the_rate_that_balances_the_creep_torque() {
    use engine::simulate::start_state;
    let text = std::fs::read_to_string(repo_path("models/examples/suspended_wheelset_s1002.yaml"))
        .unwrap();
    let free = text.replace("free: [y, roll, yaw]", "free: [y, roll, pitch, yaw]");
    assert_ne!(free, text);
    // Σ Fx r over the two wheels: the creep forces' torque about the axle
    let creep_torque = |m: &engine::model::Model, y: &[f64]| {
        let value = |suffix: &str| -> Vec<f64> {
            m.elements
                .iter()
                .flat_map(|e| &e.emitted.channels)
                .filter(|ch| ch.name.ends_with(suffix))
                .map(|ch| m.graph.eval(ch.node, y, 0.0))
                .collect()
        };
        let (fx, r) = (value(".Fx"), value(".radius"));
        assert_eq!((fx.len(), r.len()), (2, 2));
        fx[0] * r[0] + fx[1] * r[1]
    };
    let held = engine_tests::compile_text(&text).unwrap();
    let (y_held, _) = start_state(&held).unwrap();
    let m = engine_tests::compile_text(&free).unwrap();
    let (y, _) = start_state(&m).unwrap();
    let n = m.ndof();
    let ip = m.dofs.iter().position(|d| d.name == "ws.pitch").unwrap();
    let spin = m.bodies[m.dofs[ip].body.index()].spin;
    let rate = y[n + ip];
    let mut f = vec![0.0; m.nstates()];
    m.eval_rhs(&mut m.data(), 0.0, &y, &mut f);
    // the steady rate is a fraction of the spin of the order of the radius difference
    assert!(
        rate.abs() > 1e-5 * spin && rate.abs() < 1e-2 * spin,
        "{rate} vs Ω {spin}"
    );
    assert!(f[n + ip].abs() < 1e-8, "pitch acceleration {}", f[n + ip]);
    let (t_held, t_free) = (creep_torque(&held, &y_held), creep_torque(&m, &y));
    assert!(t_held.abs() > 1.0, "{t_held} N m");
    assert!(
        t_free.abs() < 1e-3 * t_held.abs(),
        "{t_free} N m vs held {t_held} N m"
    );
}
