//! Exactness of the assembled equations: the tape's Jacobian against central finite
//! differences for every shipped model, and the energy balance d(T + V)/dt = −P_absorbed of
//! every element type at random states, without an integrator.

use engine_tests::{compile_text, compile_with, shipped_models};

/// A small portable generator for reproducible random states (SplitMix64, Steele et al. 2014).
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn random_state(m: &engine::model::Model, rng: &mut SplitMix) -> Vec<f64> {
    let n = m.ndof();
    (0..m.nstates())
        .map(|i| {
            let scale = if i < n {
                0.03
            } else if i < 2 * n {
                0.3
            } else {
                0.01
            };
            scale * rng.next()
        })
        .collect()
}

fn check_jacobian(m: &engine::model::Model, label: &str) {
    let mut rng = SplitMix(42);
    let mut data = m.data();
    let ns = m.nstates();
    let mut jac = vec![0.0; m.jac_pattern.nnz()];
    let mut fp = vec![0.0; ns];
    let mut fm = vec![0.0; ns];
    let mut worst: f64 = 0.0;
    for _ in 0..5 {
        let y = random_state(m, &mut rng);
        let t = 0.37 * rng.next().abs();
        m.eval_jacobian(&mut data, t, &y, &mut jac);
        // dense finite-difference Jacobian, compared entry by entry (entries outside the
        // pattern must be zero)
        for j in 0..ns {
            let h = 1e-6 * (1.0 + y[j].abs());
            let mut yp = y.clone();
            let mut ym = y.clone();
            yp[j] += h;
            ym[j] -= h;
            m.eval_rhs(&mut data, t, &yp, &mut fp);
            m.eval_rhs(&mut data, t, &ym, &mut fm);
            for i in 0..ns {
                let mut fd = (fp[i] - fm[i]) / (2.0 * h);
                let exact = m.jac_pattern.index_of(i, j).map_or(0.0, |k| jac[k]);
                let rel_of = |fd: f64| (fd - exact).abs() / fd.abs().max(exact.abs()).max(1.0);
                let mut rel = rel_of(fd);
                if rel >= 1e-6 {
                    // the central difference's own O(h²) error can reach 1e-6 where contact
                    // tables bend sharply: refine the reference by Richardson extrapolation
                    // (h and h/2, O(h⁴)) before judging the exact entry
                    let mut half = |s: f64, out: &mut Vec<f64>| {
                        let mut yy = y.clone();
                        yy[j] += s * 0.5 * h;
                        m.eval_rhs(&mut data, t, &yy, out);
                    };
                    let (mut gp, mut gm) = (vec![0.0; ns], vec![0.0; ns]);
                    half(1.0, &mut gp);
                    half(-1.0, &mut gm);
                    let fd_half = (gp[i] - gm[i]) / h;
                    let fd_r = (4.0 * fd_half - fd) / 3.0;
                    if rel_of(fd_r) < rel {
                        fd = fd_r;
                        rel = rel_of(fd_r);
                    }
                }
                if rel >= 1e-6 {
                    // where a tabulated contact geometry bends on a scale below h (DYTSI's
                    // RSGEO table on the Cooperrider model, whose elastic contact loads change
                    // over micrometres near the flange), neither h nor Richardson resolves it,
                    // shorter steps do. Measured there, the central difference against the
                    // exact entry: ∂(d/dt front.ws2.y)/∂ front.ws2.y 2e-6, 1.5e-8, 1.7e-10 at
                    // h = 1e-6, 1e-7, 1e-8; ∂(d/dt rear.ws1.z)/∂ rear.ws1.y 1.5e-2, 2e-4,
                    // 2e-6, 2e-8 at h = 1e-6 … 1e-9 (0.5 at 1e-5): the exact Jacobian is right.
                    // Where instead rounding limits h (a large acceleration with a small
                    // derivative, ∂(d/dt rear.ws1.z)/∂(d/dt rear.ws1.z) = −15.57: 5e-6 at
                    // h = 1e-6, 1.2e-8 at 1e-5), a longer step does; with an acceleration of
                    // 2.8e5 m/s² (a random state deep in the contact),
                    // ∂(d/dt rear.ws1.z)/∂ rear.frame.roll = −1.502 is met to 1.2e-6, 1.8e-8 and
                    // 1.5e-7 at h = 1e-5, 1e-4 and 1e-3. The best of these references is taken;
                    // a wrong entry disagrees with all of them.
                    for div in [0.01, 0.1, 10.0, 100.0, 1000.0] {
                        let hs = h / div;
                        let mut yp = y.clone();
                        let mut ym = y.clone();
                        yp[j] += hs;
                        ym[j] -= hs;
                        let (mut gp, mut gm) = (vec![0.0; ns], vec![0.0; ns]);
                        m.eval_rhs(&mut data, t, &yp, &mut gp);
                        m.eval_rhs(&mut data, t, &ym, &mut gm);
                        let fd_s = (gp[i] - gm[i]) / (2.0 * hs);
                        if rel_of(fd_s) < rel {
                            fd = fd_s;
                            rel = rel_of(fd_s);
                        }
                        // the five-point stencil, O(h⁴): where a large rate carries a small
                        // smooth dependence (a stuck friction force's rate k_s v ≈ 1e7 N/s and
                        // its slip force's dependence on the load, ∂/∂ carbody.z ≈ −217 on the
                        // freight wagon), rounding limits short steps and the O(h²)
                        // truncation long ones to about 1e-6 between them
                        let (mut g2p, mut g2m) = (vec![0.0; ns], vec![0.0; ns]);
                        let mut y2 = y.clone();
                        y2[j] += 2.0 * hs;
                        m.eval_rhs(&mut data, t, &y2, &mut g2p);
                        y2[j] = y[j] - 2.0 * hs;
                        m.eval_rhs(&mut data, t, &y2, &mut g2m);
                        let fd_5 = (8.0 * (gp[i] - gm[i]) - (g2p[i] - g2m[i])) / (12.0 * hs);
                        if rel_of(fd_5) < rel {
                            fd = fd_5;
                            rel = rel_of(fd_5);
                        }
                    }
                }
                // below the rounding of the difference quotient itself, ~10 ulp of the
                // right-hand side over the step, no reference is better (a stuck friction
                // force's rate is k_s v ≈ 1e7 N/s at a random state: 3e-2 at h = 1e-6)
                let floor = 10.0 * f64::EPSILON * fp[i].abs().max(fm[i].abs()) / h;
                if (fd - exact).abs() <= floor {
                    rel = 0.0;
                }
                worst = worst.max(rel);
                assert!(
                    rel < 1e-6,
                    "{label}: ∂f{i}/∂y{j} ({} by {}) exact {exact} vs finite difference {fd}",
                    m.state_name(i),
                    m.state_name(j)
                );
            }
        }
    }
    println!("{label}: worst relative difference {worst:.2e}");
}

#[test]
fn jacobian_matches_central_differences_for_every_shipped_model() {
    let models = shipped_models();
    assert!(models.len() >= 2, "shipped models found: {models:?}");
    for p in models {
        let m = compile_with(&p, &[]);
        check_jacobian(&m, &p.display().to_string());
    }
}

/// A model with every element type, nonlinear bits (bump stops past their clearance, a cubic
/// force law), rotated element frames, preloads, spin and a series damper.
const ALL_ELEMENTS: &str = r#"
name: all elements
parameters:
  k: 2e5
bodies:
  - name: a
    mass: 1000
    inertia: {xx: 400, yy: 300, zz: 500, xy: 20, xz: -10, yz: 5}
    position: [0, 0, 1]
    free: [x, y, z, roll, pitch, yaw]
    spin: 12
  - name: b
    mass: 200
    inertia: [50, 60, 70]
    position: [1, 0, 0.5]
    free: [y, z, roll, yaw]
elements:
  - {name: s1, type: spring_damper, from: ground, to: {body: a, at: [0.5, 0.4, -0.3]},
     stiffness: [k, 2 * k, 3 * k], damping: [1e3, 2e3, 3e3],
     rotational_stiffness: [1e4, 2e4, 3e4], rotational_damping: [10, 20, 30],
     preload: [10, -20, 5000], frame: {yaw: 0.3, pitch: -0.1, roll: 0.2}}
  - {name: s2, type: spring_damper, from: {body: a, at: [1, 0, -0.5]}, to: {body: b, at: [0, 0.1, 0]},
     stiffness: [k, k, k], damping: [500, 500, 500]}
  - {name: yaw_damper, type: series_spring_damper, from: {body: a, at: [0, 1, 0]}, to: {body: b, at: [0, 1, 0]},
     direction: [1, 0.2, 0], stiffness: 5e6, damping: 2e4}
  - {name: stop, type: bump_stop, from: a, to: b, direction: y, clearance: 0.01,
     table: [[0.005, 600], [0.01, 1760], [0.02, 6870]]}
  - {name: stop2, type: bump_stop, from: ground, to: b, direction: [0, 0.3, 1], clearance: 0.0, stiffness: 1e6}
  - {name: arb, type: torsion, from: a, to: b, axis: roll, stiffness: 9.4e5, damping: 100}
  - {name: law, type: force_law, from: ground, to: {body: b, at: [0, 0, 0.2]}, direction: z,
     force: "k * d + 1e7 * d^3 + 300 * v * abs(v)"}
  - {name: slider, type: friction, from: a, to: b, direction: [0.2, 1, 0], slip_force: 300,
     friction: 0.3, normal_direction: z, normal_stiffness: 1e5, normal_preload: 2000,
     stick_stiffness: 1e6}
  - {name: curves, type: tabulated, from: {body: a, at: [0.2, 0, 0]}, to: b, direction: [0, 1, 1],
     force_deflection: [[-0.1, -2e4], [0, 0], [0.05, 3e3]],
     unloading: [[-0.1, -2.2e4], [0.05, 2e3]], stick_stiffness: 5e5,
     force_velocity: [[-1, -3e3], [0, 0], [1, 2e3]]}
  - {name: air, type: air_spring, from: ground, to: {body: a, at: [-0.5, 0.3, -0.4]},
     area_stiffness: -2e4, bag_stiffness: 3e5, reservoir_stiffness: 2e5, orifice_damping: 1e4,
     shear_stiffness: 1e5, preload: [0, 100, 4000]}
  - {name: air2, type: air_spring, from: {body: a, at: [0, -0.3, 0]}, to: {body: b, at: [0, 0, 0.3]},
     direction: [0, 0.1, 1], bag_stiffness: 2e5}
"#;

#[test]
fn jacobian_matches_central_differences_with_every_element_type() {
    let m = compile_text(ALL_ELEMENTS).unwrap_or_else(|e| panic!("{}", e.render()));
    check_jacobian(&m, "all elements");
}

#[test]
fn energy_balance_is_exact_for_every_element_type() {
    let m = compile_text(ALL_ELEMENTS).unwrap_or_else(|e| panic!("{}", e.render()));
    let mut g = m.graph.clone();
    let e = g.add(m.energy.kinetic, m.energy.potential);
    let grad: Vec<_> = (0..m.nstates()).map(|i| g.diff(e, i).unwrap()).collect();
    let mut rng = SplitMix(7);
    let mut data = m.data();
    let mut f = vec![0.0; m.nstates()];
    for _ in 0..20 {
        let y = random_state(&m, &mut rng);
        m.eval_rhs(&mut data, 0.0, &y, &mut f);
        let de_dt: f64 = grad
            .iter()
            .zip(&f)
            .map(|(gi, fi)| g.eval(*gi, &y, 0.0) * fi)
            .sum();
        let [_, _, p] = m.eval_energy(&mut data, 0.0, &y);
        let scale = de_dt.abs().max(p.abs()).max(1e-9);
        assert!(
            (de_dt + p).abs() < 1e-9 * scale,
            "dE/dt = {de_dt} but absorbed power = {p}"
        );
        assert!(p.is_finite());
    }
}
